//! The aft contact models (model.md §4.4): the hinge holds its point fixed
//! while attached and lets go where its radial reaction vanishes; the
//! springs converge to the exact contacts as they stiffen; bad names and
//! unsupported combinations are refused by name.

use sabotsep_core::dynamics::{ContactModel, ContactSprings, EulerAngles313};
use sabotsep_core::models::{Choice, Contact, ReferencePressure, ScoopLoading};
use sabotsep_core::sim::trajectory::rest_to_inertial;
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, SimError, Trajectory};

use nalgebra::Vector3;

const HVP_009: &str = include_str!("data/hvp_009.json");

fn spec(contact: &str, tol: f64, end_time: f64) -> ProblemSpec {
    let mut s: ProblemSpec = serde_json::from_str(HVP_009).expect("fixture parses");
    s.models.contact = Some(Contact::parse(contact).expect("a contact name"));
    // The loading these tests were derived under: literal, gauge, where the
    // hinge holds to 1.94 ms, past the 1 ms the springs are compared over.
    // (Under cavity loading it releases at 0.92 ms and hands the petal to
    // the frictionless contact, which the springs' axial hold does not
    // follow; model.md §4.4.3.)
    s.models.scoop_loading = Some(ScoopLoading::Literal);
    s.models.reference_pressure = Some(ReferencePressure::Gauge);
    s.solver.rtol = tol;
    s.solver.atol = tol;
    s.solver.end_time = end_time;
    s
}

fn run(p: &Problem) -> Trajectory {
    let out = simulate(p);
    assert!(out.error.is_none(), "run failed: {:?}", out.error);
    out.trajectory
}

fn rows(tr: &Trajectory) -> Vec<usize> {
    (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == "petal1")
        .collect()
}

fn col(tr: &Trajectory, name: &str, i: usize) -> f64 {
    tr.column(name).expect("column exists")[i]
}

/// Petal 1's body point `q` (about O, body axes) in N at row i.
fn point_at(p: &Problem, tr: &Trajectory, i: usize, q: &Vector3<f64>) -> Vector3<f64> {
    let deg = |name| col(tr, name, i).to_radians();
    let r = EulerAngles313::new(deg("psi_deg"), deg("theta_deg"), deg("phi_deg")).quaternion();
    let cg = Vector3::new(col(tr, "X_m", i), col(tr, "Y_m", i), col(tr, "Z_m", i));
    cg + rest_to_inertial(0.0) * (r * (q - p.geometry.cg))
}

#[test]
fn the_hinge_keeps_its_point_fixed_while_attached() {
    let mut s = spec("hinge", 1e-11, 2.25e-3);
    // Short steps: the rows between steps come from the dense output, whose
    // interpolation error (1e-8 m at 0.1 ms steps) would otherwise show.
    s.solver.max_step = Some(2e-6);
    let p = Problem::from_spec(&s).unwrap();
    let tr = run(&p);
    let release = tr
        .events
        .iter()
        .find(|e| e.name == "hinge_released")
        .expect("the hinge releases")
        .t;
    let attached: Vec<usize> = rows(&tr)
        .into_iter()
        .filter(|&i| col(&tr, "t_s", i) <= release)
        .collect();
    assert!(attached.len() > 20, "{} rows attached", attached.len());
    let c0 = point_at(&p, &tr, attached[0], &p.pivot);
    let worst = attached
        .iter()
        .map(|&i| (point_at(&p, &tr, i, &p.pivot) - c0).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "the hinge point moved {worst:e} m");
    // The frictionless contact lets the same point slide aft meanwhile.
    let free = run(&Problem::from_spec(&spec("frictionless", 1e-11, release)).unwrap());
    let end = *rows(&free).last().unwrap();
    let slide = (point_at(&p, &free, end, &p.pivot) - c0).x;
    assert!(slide < -1e-6, "frictionless slide {slide:e} m");
    println!("hinge released at t = {release:e} s; frictionless slid {slide:e} m by then");
}

/// Petal 1's (r, α) at the end of a run.
fn end_state(p: &Problem) -> (f64, f64) {
    let tr = run(p);
    let i = *rows(&tr).last().unwrap();
    (col(&tr, "r_m", i), col(&tr, "alpha_deg", i))
}

/// The springs' distance from an exact contact at stiffness multiples of
/// the deck's value: each tenfold stiffening must shrink it.
fn converges(exact: &str, springs: impl Fn(f64) -> ContactSprings) -> Vec<f64> {
    let end = 1e-3;
    let reference = end_state(&Problem::from_spec(&spec(exact, 1e-10, end)).unwrap());
    let mut errors = Vec::new();
    for scale in [1.0, 10.0, 100.0] {
        let mut s = spec("springs", 1e-10, end);
        // A first step the stiffest springs can follow.
        s.solver.first_step = Some(1e-8);
        let mut p = Problem::from_spec(&s).unwrap();
        p.contact = ContactModel::Springs(springs(scale));
        let (r, alpha) = end_state(&p);
        let error = ((r - reference.0) / reference.0)
            .abs()
            .max(((alpha - reference.1) / reference.1).abs());
        println!("{exact}: springs ×{scale}: r {r} α {alpha}° relative error {error:e}");
        errors.push(error);
    }
    errors
}

fn deck_springs() -> ContactSprings {
    let p = Problem::from_spec(&spec("springs", 1e-5, 1e-3)).unwrap();
    match p.contact {
        ContactModel::Springs(s) => s,
        other => panic!("springs expected, got {other:?}"),
    }
}

#[test]
fn radial_springs_converge_to_the_frictionless_contact() {
    let deck = deck_springs();
    let errors = converges("frictionless", |scale| ContactSprings {
        radial: deck.radial * scale,
        axial: 0.0,
        gap: 0.0,
    });
    for w in errors.windows(2) {
        assert!(w[1] < 0.3 * w[0], "no convergence: {errors:?}");
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn radial_and_axial_springs_converge_to_the_hinge() {
    let deck = deck_springs();
    let errors = converges("hinge", |scale| ContactSprings {
        radial: deck.radial * scale,
        axial: deck.axial * scale,
        gap: deck.gap / scale,
    });
    for w in errors.windows(2) {
        assert!(w[1] < 0.3 * w[0], "no convergence: {errors:?}");
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn the_deck_springs_are_its_values_in_si() {
    // Paper Table 1: 1.0E+07 lbf/ft and 1.0E-04 ft (model.md §4.4.3).
    let s = deck_springs();
    let lbf_per_ft = 4.4482216152605 / 0.3048;
    assert!((s.radial / (1e7 * lbf_per_ft) - 1.0).abs() < 1e-15);
    assert!((s.axial / (1e7 * lbf_per_ft) - 1.0).abs() < 1e-15);
    assert!((s.gap / 3.048e-5 - 1.0).abs() < 1e-15);
}

#[test]
fn contact_choices_are_refused_by_name() {
    let mut value: serde_json::Value = serde_json::from_str(HVP_009).expect("fixture parses");
    value["models"]["contact"] = "glue".into();
    match ProblemSpec::from_json(&value.to_string()) {
        Err(SimError::InvalidField {
            field,
            value,
            expected,
        }) => assert!(
            field == "models.contact"
                && value.contains("glue")
                && ["frictionless", "hinge", "springs"]
                    .iter()
                    .all(|n| expected.contains(n)),
            "{field} = {value}: {expected}"
        ),
        other => panic!("expected an invalid-field error, got {other:?}"),
    }
}

#[test]
fn a_petal_marked_on_the_rod_has_its_contact_on_the_rod() {
    // Under cavity loading the free-flight switch puts the contact's normal
    // force below zero at once: the petal must be released there, not carried
    // as "on the rod" with its aft end lifting (model.md §7.3).
    for contact in ["hinge", "frictionless"] {
        let mut s = spec(contact, 1e-8, 2.25e-3);
        s.models.scoop_loading = Some(ScoopLoading::Cavity);
        s.models.reference_pressure = Some(ReferencePressure::Absolute);
        let p = Problem::from_spec(&s).unwrap();
        let tr = run(&p);
        let (mut held, mut lifted) = (0, 0.0_f64);
        for i in rows(&tr) {
            let at = point_at(&p, &tr, i, &p.pivot);
            let gap = at.y.hypot(at.z) - p.rod_radius;
            if col(&tr, "on_rod", i) > 0.5 {
                assert!(
                    gap.abs() < 1e-8,
                    "{contact}: gap {gap:e} m while on the rod"
                );
                held += 1;
            } else {
                lifted = lifted.max(gap);
            }
        }
        assert!(
            held > 10 && lifted > 1e-2,
            "{contact}: {held} rows held, lifted {lifted}"
        );
        assert!(tr.events.iter().any(|e| e.name == "lift_off"), "{contact}");
    }
}
