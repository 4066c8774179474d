//! Spin about the rod axis (model.md §7.3.1): a spinning petal with no
//! aerodynamic load leaves the rod at once and flies on a straight line,
//! r(t) = √(r₀² + (Ω r₀ t)²), conserving its angular momentum about the
//! axis; the rod of an asymmetric discard spins with it; the planar form
//! is refused.

use sabotsep_core::dynamics::EulerAngles313;
use sabotsep_core::models::{Attitude, Discard};
use sabotsep_core::sim::trajectory::rest_to_inertial;
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, SimError, Trajectory};

use nalgebra::Vector3;

const HVP_009: &str = include_str!("data/hvp_009.json");
const SPIN: f64 = 500.0;

/// HVP_009 spinning in a near vacuum: the freestream's pressure and density
/// scaled by 1e-30 at the same speed of sound (same Mach number), so every
/// load is 1e-30 of the real one — far below what these tests resolve — while
/// the case stays valid (a zero pressure is refused).
fn spinning_in_vacuum() -> ProblemSpec {
    let mut s: ProblemSpec = serde_json::from_str(HVP_009).expect("fixture parses");
    s.freestream.pressure *= 1e-30;
    s.freestream.density *= 1e-30;
    s.initial.spin = SPIN;
    s.models.attitude = Some(Attitude::Quaternion);
    s.solver.rtol = 1e-13;
    s.solver.atol = 1e-13;
    // Short steps: the rows between steps come from the dense output, whose
    // interpolation error (3e-11 at 0.1 ms steps) would otherwise show.
    s.solver.max_step = Some(1e-6);
    s
}

fn run(s: &ProblemSpec) -> (Problem, Trajectory) {
    let p = Problem::from_spec(s).expect("valid problem");
    let out = simulate(&p);
    assert!(out.error.is_none(), "run failed: {:?}", out.error);
    (p, out.trajectory)
}

fn rows(tr: &Trajectory, body: &str) -> Vec<usize> {
    (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == body)
        .collect()
}

fn col(tr: &Trajectory, name: &str, i: usize) -> f64 {
    tr.column(name).expect("column exists")[i]
}

#[test]
fn a_spinning_petal_without_loads_leaves_on_a_straight_line() {
    let (p, tr) = run(&spinning_in_vacuum());
    assert!(
        tr.events.iter().any(|e| e.name == "lift_off" && e.t == 0.0),
        "the spinning petal must leave the rod at t = 0: {:?}",
        tr.events
    );
    let r0 = p.geometry.cg.y;
    let rows = rows(&tr, "petal1");
    assert!(rows.len() > 100);
    let mut worst = 0.0f64;
    for &i in &rows {
        let t = col(&tr, "t_s", i);
        let exact = r0.hypot(SPIN * r0 * t);
        worst = worst.max((col(&tr, "r_m", i) - exact).abs() / exact);
    }
    assert!(worst < 1e-12, "r(t) off the straight line by {worst:e}");
    // It went somewhere: Ω r₀ T = 12 mm sideways.
    let last = *rows.last().unwrap();
    assert!(col(&tr, "r_m", last) - r0 > 5e-3);
}

#[test]
fn angular_momentum_about_the_axis_is_conserved() {
    let (p, tr) = run(&spinning_in_vacuum());
    let mp = p.geometry.mass_properties;
    let rot = rest_to_inertial(0.0);
    // L_X = m (Y v_Z − Z v_Y) + X̂ · (R J ω), R the body → N rotation.
    let l_axis = |i: usize| {
        let deg = |name| col(&tr, name, i).to_radians();
        let r = rot
            * EulerAngles313::new(deg("psi_deg"), deg("theta_deg"), deg("phi_deg"))
                .quaternion()
                .to_rotation_matrix()
                .into_inner();
        let w = Vector3::new(
            col(&tr, "wx_rad_s", i),
            col(&tr, "wy_rad_s", i),
            col(&tr, "wz_rad_s", i),
        );
        let orbital = mp.mass
            * (col(&tr, "Y_m", i) * col(&tr, "vZ_m_s", i)
                - col(&tr, "Z_m", i) * col(&tr, "vY_m_s", i));
        orbital + (r * (mp.tensor() * w)).x
    };
    let rows = rows(&tr, "petal1");
    let l0 = l_axis(rows[0]);
    // The closed form at t = 0: m r₀² Ω + (J Ω ẑ)_z = (m r₀² + Izz) Ω.
    let r0 = p.geometry.cg.y;
    let expected = (mp.mass * r0 * r0 + mp.izz) * SPIN;
    assert!((l0 - expected).abs() < 1e-14 * expected, "{l0} {expected}");
    let drift = rows
        .iter()
        .map(|&i| (l_axis(i) - l0).abs() / l0)
        .fold(0.0, f64::max);
    assert!(drift < 1e-12, "L about the axis drifted {drift:e}");
    // The petal tumbles (its axis of spin is not principal: Iyz ≠ 0), so the
    // conservation is not trivial: its body rates change.
    let last = *rows.last().unwrap();
    assert!(col(&tr, "wx_rad_s", last).abs() > 1.0);
}

#[test]
fn the_rod_of_an_asymmetric_discard_spins_with_the_petals() {
    let mut s = spinning_in_vacuum();
    s.simulation.discard = Discard::Asymmetric;
    s.projectile.rod_mass = Some(0.05);
    s.projectile.rod_inertia = Some(4.2e-5);
    s.projectile.rod_axial_inertia = Some(2.3e-7);
    s.solver.end_time = 1e-3;
    let (p, tr) = run(&s);
    let r0 = p.geometry.cg.y;
    for k in 1..=p.geometry.count {
        for i in rows(&tr, &format!("petal{k}")) {
            let exact = r0.hypot(SPIN * r0 * col(&tr, "t_s", i));
            let r = col(&tr, "r_m", i);
            assert!((r - exact).abs() < 1e-12 * exact, "petal{k}: {r} {exact}");
        }
    }
    for i in rows(&tr, "rod") {
        let wx = col(&tr, "wx_rad_s", i);
        assert!((wx - SPIN).abs() < 1e-12 * SPIN, "rod spin {wx}");
    }
}

#[test]
fn spin_is_refused_for_the_planar_form_by_name() {
    let mut s = spinning_in_vacuum();
    s.models.attitude = Some(Attitude::Planar);
    match Problem::from_spec(&s) {
        Err(SimError::InvalidField {
            field, expected, ..
        }) => assert!(
            field == "models.attitude" && expected.contains("initial.spin"),
            "{field}: {expected}"
        ),
        other => panic!("expected an invalid-field error, got {other:?}"),
    }
    s.models.attitude = Some(Attitude::Quaternion);
    s.initial.spin = f64::NAN;
    assert!(matches!(
        Problem::from_spec(&s),
        Err(SimError::InvalidField { field, .. }) if field == "initial.spin"
    ));
}

#[test]
fn spin_changes_the_run() {
    // The input does something with loads on: the petal leaves its plane.
    let mut s: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    s.models.attitude = Some(Attitude::Quaternion);
    s.solver.end_time = 5e-4;
    let (_, still) = run(&s);
    s.initial.spin = 300.0;
    let (_, spun) = run(&s);
    let last = |tr: &Trajectory, c: &str| col(tr, c, *rows(tr, "petal1").last().unwrap());
    assert_eq!(last(&still, "Z_m"), 0.0);
    assert!(last(&spun, "Z_m").abs() > 1e-4, "{}", last(&spun, "Z_m"));
}
