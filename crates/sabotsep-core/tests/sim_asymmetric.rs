//! Verification of asymmetric discard (model.md §7.6): it reproduces the
//! symmetric run when nothing breaks the symmetry, the contact and channel
//! forces are internal (momentum changes only by the aerodynamic loads), a
//! delayed petal pushes the rod the way the contact forces say, and bad
//! input is refused by field name.

mod geometry_common;

use nalgebra::Vector3;
use sabotsep_core::dynamics::state::BodyState;
use sabotsep_core::dynamics::{ContactModel, ContactSprings};
use sabotsep_core::integrate::{self, OdeSystem};
use sabotsep_core::models::{
    Attitude, Choice, Contact, Controller, Discard, Preset, Propagate, ReferencePressure,
    ScoopLoading,
};
use sabotsep_core::sim::asymmetric::{
    initial_state, run_apart_from, AsymmetricSystem, Hold, PetalMode,
};
use sabotsep_core::sim::spec::*;
use sabotsep_core::sim::summary::{summarise, RodSummary};
use sabotsep_core::sim::trajectory::rest_to_inertial;
use sabotsep_core::sim::{simulate, Problem, Regime, Trajectory};

use geometry_common::FT;

/// The rod's disturbance at the end of a run, from the run's summary.
fn rod_at_end(spec: &ProblemSpec, tr: &Trajectory) -> RodSummary {
    summarise(&Problem::from_spec(spec).unwrap(), tr, &[]).rod
}

const TUNGSTEN: f64 = 17_600.0;
const ROD_LENGTH: f64 = 0.1;

/// HVP_009 (Table 2, the modified deck) with the assumed tungsten rod of the
/// case file, in SI.
fn hvp_009(discard: &str, tol: f64, end_time: f64) -> ProblemSpec {
    let mut petal = geometry_common::hvp_009();
    // ZBAR is the cg forward of the aft end (model.md §5), as the case file.
    petal.cg_axial = Some(-(0.3125 - 0.190992) * FT);
    petal.mass = Some(3.125173e-3 * geometry_common::SLUG);
    let r1 = 0.009875 * FT;
    let rod_mass = TUNGSTEN * std::f64::consts::PI * r1 * r1 * ROD_LENGTH;
    ProblemSpec {
        name: "hvp_009".into(),
        projectile: ProjectileSpec {
            velocity: 8530.1 * FT,
            rod_radius: r1,
            rod_mass: Some(rod_mass),
            rod_inertia: Some(rod_mass * (3.0 * r1 * r1 + ROD_LENGTH * ROD_LENGTH) / 12.0),
            rod_axial_inertia: Some(rod_mass * r1 * r1 / 2.0),
            petal_station: Some(0.0),
        },
        freestream: FreestreamSpec {
            pressure: 380.0 * 101_325.0 / 760.0,
            density: 1.18305e-3 * geometry_common::SLUG / FT.powi(3),
            gamma: 1.4,
            speed_of_sound: 1120.0 * FT,
        },
        petal,
        initial: InitialSpec {
            pitch_rate: 0.0,
            spin: 0.0,
            release_delay: None,
            pitch_rates: None,
        },
        solver: SolverSpec {
            method: Some("rkf78".into()),
            controller: Some(Controller::Standard),
            propagate: Some(Propagate::Higher),
            rtol: tol,
            atol: tol,
            first_step: Some(5e-5),
            max_step: None,
            output_interval: 1e-5,
            end_time,
            max_steps: 100_000,
        },
        models: ModelSpec {
            preset: Preset::Modified,
            attitude: Some(Attitude::Quaternion),
            ..ModelSpec::default()
        },
        simulation: SimulationSpec {
            discard: Discard::parse(discard).expect("a discard"),
        },
    }
}

/// The rod a million times heavier (mass and inertias).
fn massive_rod(spec: &mut ProblemSpec) {
    let pr = &mut spec.projectile;
    for v in [
        &mut pr.rod_mass,
        &mut pr.rod_inertia,
        &mut pr.rod_axial_inertia,
    ] {
        *v = v.map(|x| x * 1e6);
    }
}

fn run(spec: &ProblemSpec) -> Trajectory {
    let out = simulate(&Problem::from_spec(spec).expect("valid problem"));
    assert!(out.error.is_none(), "run failed: {:?}", out.error);
    out.trajectory
}

/// Rows of one body: (t, column).
fn series(tr: &Trajectory, body: &str, col: &str) -> Vec<(f64, f64)> {
    let t = tr.column("t_s").unwrap();
    let c = tr.column(col).unwrap();
    (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == body)
        .map(|i| (t[i], c[i]))
        .collect()
}

#[test]
fn unperturbed_asymmetric_run_reproduces_the_symmetric_one() {
    reproduces_the_symmetric_run(Contact::Frictionless);
}

#[test]
fn with_the_hinge_the_unperturbed_asymmetric_run_reproduces_the_symmetric_one() {
    // Two formulations of the pin (model.md §4.4.2 on a fixed rod, §7.6.4's
    // 3×3 blocks in the rod's coupled solve), and its release to the
    // frictionless surface.
    reproduces_the_symmetric_run(Contact::Hinge);
}

#[test]
fn with_the_springs_the_unperturbed_asymmetric_run_reproduces_the_symmetric_one() {
    // The springs as explicit internal pairs between a petal and the free
    // rod (model.md §7.6.3) against the same springs on a fixed rod (§4.4.3).
    reproduces_the_symmetric_run(Contact::Springs);
}

fn reproduces_the_symmetric_run(contact: Contact) {
    // The same step sequence for both: steps capped at 2 µs, far inside the
    // tolerance, so none is rejected. (With the step size left to the
    // controller the RMS error norm over 5 bodies differs from the one over
    // 1, the steps differ, and the loads' discontinuities (model.md §6.4.1)
    // make runs with different steps differ at ~5e-6 of r even at rtol 1e-12.)
    let mut sym_spec = hvp_009("symmetric", 1e-6, 2.25e-3);
    sym_spec.solver.first_step = Some(2e-6);
    sym_spec.solver.max_step = Some(2e-6);
    sym_spec.models.contact = Some(contact);
    let mut asym_spec = sym_spec.clone();
    asym_spec.simulation.discard = Discard::Asymmetric;
    if contact != Contact::Frictionless {
        // Symmetric discard holds the rod on its path; an axial hold lets
        // the petals' drag decelerate a free rod (HVP_009's petals weigh
        // about as much as its rod), so the comparison is in the limit of
        // a massive rod.
        massive_rod(&mut asym_spec);
    }
    let sym = run(&sym_spec);
    let asym = run(&asym_spec);
    assert_eq!(sym.n_rejected, 0);
    // Against a massive rod, the free rod's share of the motion, ~1e-6.
    let tol = if contact == Contact::Frictionless {
        // The same steps, but for cuts a rounding error after a step's
        // start: the four petals' copies of one switch, computed in frames
        // turned by 90°, can fall 1e-17 s apart (model.md §3.9).
        // Once every petal flies free each flies apart with the rod, on the
        // symmetric run's steps (model.md §7.6.8).
        let steps = |tr: &Trajectory, apart: bool| {
            tr.steps
                .iter()
                .filter(|s| s.dt.abs() > 1e-12)
                .filter(|s| (s.regime == Regime::FreeFlight && !s.on_rod) == apart)
                .count()
        };
        assert_eq!(steps(&asym, false), steps(&sym, false));
        assert!(steps(&sym, true) > 0);
        assert_eq!(steps(&asym, true), 4 * steps(&sym, true));
        1e-9
    } else {
        2e-5
    };
    let names: Vec<String> = asym.events.iter().map(|e| e.name.clone()).collect();
    println!("events: {names:?} / symmetric {:?}", sym.events);
    // Every petal goes through the symmetric run's events at its times.
    for e in &sym.events {
        for k in 1..=4 {
            let name = format!("{}:petal{k}", e.name);
            let hit = asym.events.iter().find(|a| a.name == name);
            assert!(
                hit.is_some_and(|a| (a.t - e.t).abs() <= tol * e.t.max(1e-6)),
                "{name}: symmetric at {}, asymmetric {hit:?}",
                e.t
            );
        }
    }
    let mut worst: f64 = 0.0;
    for k in 1..=4 {
        let body = format!("petal{k}");
        for col in ["r_m", "alpha_deg"] {
            let a = series(&asym, &body, col);
            let s = series(&sym, &body, col);
            // Both grids hold the output times; compare where they coincide.
            let mut compared = 0;
            let scale = s.iter().map(|v| v.1.abs()).fold(0.0, f64::max);
            for (t, v) in &a {
                if let Some((_, w)) = s.iter().find(|(ts, _)| ts == t) {
                    assert!(
                        (v - w).abs() <= tol * scale,
                        "{body} {col} at t = {t}: asymmetric {v}, symmetric {w}"
                    );
                    worst = worst.max((v - w).abs() / scale);
                    compared += 1;
                }
            }
            assert!(compared > 90, "{body}: only {compared} common rows");
        }
    }
    println!("largest relative difference in r, α: {worst:e}");
    // The rod stays on its path: transverse velocity at round-off against
    // the petals' radial speeds (~10 m/s).
    let d = rod_at_end(&asym_spec, &asym);
    println!("rod disturbance {d:?}");
    assert!(
        d.transverse_speed() < 1e-9,
        "rod |v_t| = {}",
        d.transverse_speed()
    );
    assert!(
        d.transverse_rate() < 1e-6,
        "rod |ω_t| = {}",
        d.transverse_rate()
    );
}

/// A perturbed HVP_009 held by `contact`: petals turning at different
/// rates, one held.
fn perturbed(contact: Contact) -> Problem {
    let mut spec = hvp_009("asymmetric", 1e-8, 2.25e-3);
    spec.initial.pitch_rates = Some(vec![0.0, 20.0, 50.0, 0.0]);
    spec.initial.release_delay = Some(vec![0.0, 0.0, 0.0, 1e-4]);
    spec.models.contact = Some(contact);
    Problem::from_spec(&spec).expect("valid problem")
}

fn mode(regime: Regime, hold: Hold) -> PetalMode {
    PetalMode { regime, hold }
}

#[test]
fn contact_and_channel_forces_are_internal() {
    // Every attachment present at once: resting, free, held, in both regimes.
    momentum_balance(
        &perturbed(Contact::Frictionless),
        vec![
            mode(Regime::Interaction, Hold::OnRod),
            mode(Regime::FreeFlight, Hold::OnRod),
            mode(Regime::Interaction, Hold::Free),
            mode(Regime::Interaction, Hold::Held),
        ],
    );
}

#[test]
fn hinge_reactions_are_internal() {
    // Pinned petals beside a released hinge (on the surface) and a held one.
    momentum_balance(
        &perturbed(Contact::Hinge),
        vec![
            mode(Regime::Interaction, Hold::Pinned),
            mode(Regime::FreeFlight, Hold::Pinned),
            mode(Regime::Interaction, Hold::OnRod),
            mode(Regime::Interaction, Hold::Held),
        ],
    );
}

#[test]
fn spring_forces_are_internal() {
    momentum_balance(
        &perturbed(Contact::Springs),
        vec![
            mode(Regime::Interaction, Hold::Sprung),
            mode(Regime::FreeFlight, Hold::Sprung),
            mode(Regime::Interaction, Hold::Free),
            mode(Regime::Interaction, Hold::Held),
        ],
    );
}

/// d/dt Σ m v = Σ F_ext and d/dt Σ (x × m v + R h) = Σ (x × F_ext + M_ext)
/// about N's origin (F_ext: the aerodynamic loads less the underside
/// channel's, whose reaction the rod carries; the contact reactions and
/// springs are internal pairs), at disturbed states, to 1e-12 relative.
fn momentum_balance(p: &Problem, modes: Vec<PetalMode>) {
    let mut sys = AsymmetricSystem::new(p, modes).unwrap();
    let y0 = initial_state(p, p.asymmetric.as_ref().unwrap()).unwrap();
    // The balance holds for any state: take the initial one, disturbed
    // deterministically in every component (positions by ~10 µm, velocities
    // by ~1 m/s, attitudes by ~1 mrad, rates by ~1–50 rad/s).
    let amplitude = [
        1e-5, 1e-5, 1e-5, 1.0, 1.0, 1.0, 0.0, 1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-5,
    ];
    let states: Vec<Vec<f64>> = (0..12)
        .map(|i| {
            y0.iter()
                .enumerate()
                .map(|(j, v)| v + amplitude[j % 13] * (0.7 * i as f64 + 1.3 * j as f64).sin())
                .collect()
        })
        .collect();
    let mp = p.geometry.mass_properties;
    let rod_mp = p.asymmetric.as_ref().unwrap().rod.mass_properties;
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut rod_moved = 0.0_f64;
    for y in &states {
        let (t, y) = (0.0, y.as_slice());
        let mut dydt = vec![0.0; y.len()];
        sys.rhs(t, y, &mut dydt).unwrap();
        let aero = sys.external_loads(t, y).unwrap();
        let (mut dp, mut dl) = (Vector3::zeros(), Vector3::zeros());
        let (mut f_ext, mut m_ext) = (Vector3::zeros(), Vector3::zeros());
        let (mut p_scale, mut l_scale) = (0.0, 0.0);
        // (mass, mass properties, body → N, position in N, state, its dydt).
        let mut add = |m: f64,
                       props: &sabotsep_core::dynamics::MassProperties,
                       rot: nalgebra::Matrix3<f64>,
                       s: &BodyState,
                       d: &[f64],
                       x: Vector3<f64>,
                       frame: nalgebra::Matrix3<f64>| {
            let ma = m * (frame * Vector3::new(d[3], d[4], d[5]));
            let h = s.h_body;
            let h_dot = Vector3::new(d[10], d[11], d[12]) + props.omega_from_h(&h).cross(&h);
            let spin = rot * h_dot;
            dp += ma;
            dl += x.cross(&ma) + spin;
            p_scale += ma.norm();
            l_scale += x.cross(&ma).norm() + spin.norm();
        };
        for (k, load) in aero.iter().enumerate() {
            let s = sys.petal_state(y, k).unwrap();
            let rk = rest_to_inertial(std::f64::consts::FRAC_PI_2 * k as f64);
            let o = sys.petal_offset(k);
            let rot = rk * s.attitude.to_rotation_matrix().into_inner();
            add(mp.mass, &mp, rot, &s, &dydt[o..o + 13], rk * s.position, rk);
            f_ext += load.0;
            m_ext += (rk * s.position).cross(&load.0) + load.1;
        }
        let rod = sys.rod_state(y).unwrap();
        let o = sys.rod_offset();
        rod_moved = rod_moved.max(rod.velocity.norm());
        let rot = rod.attitude.to_rotation_matrix().into_inner();
        let eye = nalgebra::Matrix3::identity();
        add(
            rod_mp.mass,
            &rod_mp,
            rot,
            &rod,
            &dydt[o..o + 13],
            rod.position,
            eye,
        );
        worst.0 = worst.0.max((dp - f_ext).norm() / p_scale);
        worst.1 = worst.1.max((dl - m_ext).norm() / l_scale);
    }
    println!(
        "relative momentum residuals: linear {:e}, angular {:e}",
        worst.0, worst.1
    );
    assert!(
        rod_moved > 1e-3,
        "the perturbation must move the rod: |v| = {rod_moved}"
    );
    assert!(worst.0 < 1e-12, "linear momentum residual {:e}", worst.0);
    assert!(worst.1 < 1e-12, "angular momentum residual {:e}", worst.1);
}

/// HVP_009 with the petals turning outward at different rates, so that the
/// rod moves and turns under the contact reactions.
fn uneven(contact: Contact, tol: f64, end_time: f64) -> ProblemSpec {
    let mut spec = hvp_009("asymmetric", tol, end_time);
    spec.initial.pitch_rates = Some(vec![0.0, 20.0, 50.0, 10.0]);
    spec.models.contact = Some(contact);
    spec
}

#[test]
fn a_pinned_point_stays_on_its_point_of_the_moving_rod() {
    // model.md §7.6.4: each hinge keeps its petal's aft contact on the rod's
    // material point it started on, while the rod is pushed off its path.
    let p = Problem::from_spec(&uneven(Contact::Hinge, 1e-11, 2.25e-3)).unwrap();
    let modes = vec![mode(Regime::Interaction, Hold::Pinned); 4];
    let mut sys = AsymmetricSystem::new(&p, modes).unwrap();
    let y0 = initial_state(&p, p.asymmetric.as_ref().unwrap()).unwrap();
    let mut opts = p.options.clone();
    // At the steps themselves, not through the dense output's interpolant.
    opts.t_eval = None;
    let sol = integrate::solve(&mut sys, &p.tableau, (0.0, p.end_time), &y0, &opts)
        .expect("the attached phase integrates");
    let pin = |y: &[f64], k: usize| {
        let s = sys.petal_state(y, k).unwrap();
        let c = s.position + s.to_inertial(&(p.pivot - p.geometry.cg));
        rest_to_inertial(std::f64::consts::FRAC_PI_2 * k as f64) * c
    };
    let start: Vec<_> = (0..4).map(|k| pin(&y0, k)).collect();
    let (mut worst, mut rod_moved, mut slid) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..sol.t.len() {
        let y = sol.y_at(i);
        let rod = sys.rod_state(y).unwrap();
        rod_moved = rod_moved.max(rod.position.norm());
        for (k, c0) in start.iter().enumerate() {
            // The rod started at N's origin, unturned.
            let anchor = rod.position + rod.to_inertial(c0);
            worst = worst.max((pin(y, k) - anchor).norm());
            slid = slid.max((pin(y, k) - c0).norm());
        }
    }
    let end = sol.t.last().copied().unwrap_or(0.0);
    println!(
        "to t = {end:e} s ({:?}): pin off its rod point by {worst:e} m; \
         rod moved {rod_moved:e} m, pins moved {slid:e} m in N",
        sol.status
    );
    assert!(end > 1e-3, "the hinges held only to {end:e} s");
    assert!(rod_moved > 1e-7, "the rod must move: {rod_moved:e} m");
    assert!(worst < 1e-9, "pin drifted {worst:e} m from the rod");
}

/// Every petal's (r, α) at the end of an asymmetric run.
fn petal_ends(p: &Problem) -> Vec<(f64, f64)> {
    let tr = simulate(p).trajectory;
    assert!(tr.events.is_empty(), "held throughout: {:?}", tr.events);
    (1..=4)
        .map(|k| {
            let body = format!("petal{k}");
            let r = series(&tr, &body, "r_m");
            let a = series(&tr, &body, "alpha_deg");
            (r.last().unwrap().1, a.last().unwrap().1)
        })
        .collect()
}

/// HVP_009 on its free rod held by `contact` to `end`, in the loading the
/// hinge holds under past 1 ms (literal scoop loading, gauge pressure;
/// under cavity loading it releases at 0.92 ms to the frictionless
/// surface, which the springs' axial hold does not follow, model.md
/// §4.4.3). The petals turn alike, so the rod moves only axially: the
/// springs restrain no circumferential slip, the pin does (§7.6.3).
fn sprung_or_pinned(contact: Contact, end: f64) -> ProblemSpec {
    let mut spec = hvp_009("asymmetric", 1e-10, end);
    // The convergence in 1/k is measured against the integration error:
    // rkf78's estimate, drawn from 4 of its 13 stages (model.md §3.6), lets
    // it reach 4e-6 of r here, DOP853's stays below the 1/k terms.
    spec.solver.method = Some("dop853".into());
    spec.models.contact = Some(contact);
    spec.models.scoop_loading = Some(ScoopLoading::Literal);
    spec.models.reference_pressure = Some(ReferencePressure::Gauge);
    spec
}

#[test]
fn springs_on_the_free_rod_converge_to_the_hinge() {
    // model.md §7.6.3: radial and axial springs (gap scaled as 1/k) against
    // the pin of the coupled solve, first order in 1/k, while the petals'
    // drag decelerates the rod through them.
    let end = 1e-3;
    let hinge = petal_ends(&Problem::from_spec(&sprung_or_pinned(Contact::Hinge, end)).unwrap());
    let mut spec = sprung_or_pinned(Contact::Springs, end);
    // A first step the stiffest springs can follow.
    spec.solver.first_step = Some(1e-8);
    let base = Problem::from_spec(&spec).unwrap();
    let ContactModel::Springs(deck) = base.contact else {
        panic!("springs expected")
    };
    let mut errors = Vec::new();
    for scale in [1.0, 10.0, 100.0] {
        let mut p = base.clone();
        p.contact = ContactModel::Springs(ContactSprings {
            radial: deck.radial * scale,
            axial: deck.axial * scale,
            gap: deck.gap / scale,
        });
        let ends = petal_ends(&p);
        let error = ends
            .iter()
            .zip(&hinge)
            .map(|(s, h)| ((s.0 - h.0) / h.0).abs().max(((s.1 - h.1) / h.1).abs()))
            .fold(0.0, f64::max);
        println!("springs ×{scale}: worst relative difference of r, α {error:e}");
        errors.push(error);
    }
    for w in errors.windows(2) {
        assert!(
            w[1] < 0.3 * w[0] && w[1] > 0.03 * w[0],
            "not first order: {errors:?}"
        );
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn a_delayed_petal_pushes_the_rod_towards_itself() {
    // model.md §7.6: while petal 2 (ψ = 90°, +Z) is held, petal 4 (−Z) rests on
    // the rod pushing it with N₄ + its channel pressure towards +Z, petals 1
    // and 3 cancel, and the held petal's own outward load also acts in +Z:
    // the rod gains a +Z transverse velocity.
    let delay = 1e-4;
    let mut spec = hvp_009("asymmetric", 1e-8, 3e-4);
    spec.initial.release_delay = Some(vec![0.0, delay, 0.0, 0.0]);
    let tr = run(&spec);
    let vy = series(&tr, "rod", "vY_m_s");
    let vz = series(&tr, "rod", "vZ_m_s");
    let at = |s: &[(f64, f64)], t: f64| {
        s.iter()
            .find(|(ts, _)| (ts - t).abs() < 1e-12)
            .map(|v| v.1)
            .unwrap()
    };
    let (y_rel, z_rel) = (at(&vy, delay), at(&vz, delay));
    println!("rod velocity at release: Y {y_rel:e}, Z {z_rel:e} m/s");
    let events: Vec<_> = tr.events.iter().map(|e| (e.name.clone(), e.t)).collect();
    let d = rod_at_end(&spec, &tr);
    println!("events {events:?}; end {d:?}");
    assert!(z_rel > 1e-3, "rod v_Z at release {z_rel}");
    assert!(y_rel.abs() < 1e-9 * z_rel, "rod v_Y at release {y_rel}");
    assert!(events
        .iter()
        .any(|(n, t)| n == "release:petal2" && (t - delay).abs() < 1e-12));
    assert!(d.transverse_velocity_m_s[1] > 0.0 && d.jump_angle_rad > 0.0);
}

#[test]
fn missing_rod_data_and_wrong_list_lengths_are_refused_by_name() {
    let mut spec = hvp_009("asymmetric", 1e-8, 1e-4);
    spec.projectile.rod_mass = None;
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(
        e.contains("projectile.rod_mass") && e.contains("asymmetric"),
        "{e}"
    );

    let mut spec = hvp_009("asymmetric", 1e-8, 1e-4);
    spec.initial.release_delay = Some(vec![0.0, 1e-5, 0.0]);
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(
        e.contains("initial.release_delay") && e.contains("3") && e.contains("(4)"),
        "{e}"
    );

    // Each petal of an asymmetric discard leaves its plane: no planar form.
    let mut spec = hvp_009("asymmetric", 1e-8, 1e-4);
    spec.models.attitude = Some(Attitude::Planar);
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(
        e.contains(r#"models.attitude = "planar""#) && e.contains("asymmetric"),
        "{e}"
    );

    let mut spec = hvp_009("asymmetric", 1e-8, 1e-4);
    spec.initial.pitch_rates = Some(vec![1.0; 5]);
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(e.contains("initial.pitch_rates") && e.contains("5"), "{e}");

    let mut spec = hvp_009("asymmetric", 1e-8, 1e-4);
    spec.initial.release_delay = Some(vec![-1e-5, 0.0, 0.0, 0.0]);
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(
        e.contains("initial.release_delay") && e.contains("-0.00001"),
        "{e}"
    );

    let mut spec = hvp_009("symmetric", 1e-8, 1e-4);
    spec.initial.pitch_rates = Some(vec![1.0; 4]);
    let e = Problem::from_spec(&spec).unwrap_err().to_string();
    assert!(
        e.contains("initial.pitch_rates") && e.contains("symmetric"),
        "{e}"
    );
}

#[test]
fn each_petal_is_released_at_its_own_delay() {
    // model.md §7.6: a held petal lets go when t reaches its own release
    // delay: each release at its petal's delay (the first release once let
    // every petal still held go with it), and two equal delays together.
    for delays in [[0.0, 2e-6, 5e-6, 9e-6], [0.0, 2e-6, 5e-6, 5e-6]] {
        let mut spec = hvp_009("asymmetric", 1e-8, 2e-5);
        spec.initial.release_delay = Some(delays.to_vec());
        let tr = run(&spec);
        for (k, &delay) in delays.iter().enumerate().skip(1) {
            let name = format!("release:petal{}", k + 1);
            let at: Vec<f64> = tr
                .events
                .iter()
                .filter(|e| e.name == name)
                .map(|e| e.t)
                .collect();
            assert!(
                at.len() == 1 && (at[0] - delay).abs() <= 1e-12 * delay,
                "delays {delays:?}: {name} at {at:?}, its delay {delay:e} s"
            );
        }
    }
}

#[test]
fn mirror_image_pins_let_go_together() {
    // Petal 2 (+Z) held for 10 µs: petals 1 and 3 are mirror images about
    // the XZ plane. When one pin lets go the other pins' coupled reactions
    // jump, so the simultaneous release must be judged before the change
    // (model.md §7.6.3); otherwise petal 3 stays pinned 1.3 µs longer and
    // the rod gains a Y velocity of 1.7e-3 of its Z velocity.
    let mut spec = hvp_009("asymmetric", 1e-5, 1.1e-3);
    spec.initial.release_delay = Some(vec![0.0, 1e-5, 0.0, 0.0]);
    spec.models.contact = Some(Contact::Hinge);
    let tr = run(&spec);
    let time = |name: &str| tr.events.iter().find(|e| e.name == name).map(|e| e.t);
    for kind in ["hinge_released", "lift_off", "free_flight"] {
        let (one, three) = (
            time(&format!("{kind}:petal1")),
            time(&format!("{kind}:petal3")),
        );
        assert!(one.is_some() && one == three, "{kind}: {one:?} / {three:?}");
    }
    let d = rod_at_end(&spec, &tr);
    let [vy, vz] = d.transverse_velocity_m_s;
    println!("rod v_Y {vy:e}, v_Z {vz:e} m/s");
    assert!(
        vz > 1e-3 && vy.abs() < 1e-9 * vz,
        "rod v_Y {vy:e}, v_Z {vz:e}"
    );
}

#[test]
fn a_petals_branch_alone_is_the_one_of_the_whole_evaluation() {
    // model.md §3.9: a switch-location probe reads one petal's branch from
    // its loads alone; it must be the token the full evaluation (all
    // petals, the coupled solve) gives that petal at the same state.
    let p = perturbed(Contact::Hinge);
    let modes = vec![
        mode(Regime::Interaction, Hold::Pinned),
        mode(Regime::Interaction, Hold::Free),
        mode(Regime::FreeFlight, Hold::Free),
        mode(Regime::Interaction, Hold::Free),
    ];
    let mut whole = AsymmetricSystem::new(&p, modes.clone()).unwrap();
    let mut alone = AsymmetricSystem::new(&p, modes).unwrap();
    let y0 = initial_state(&p, p.asymmetric.as_ref().unwrap()).unwrap();
    let amplitude = [
        1e-5, 1e-5, 1e-5, 1.0, 1.0, 1.0, 0.0, 3e-2, 3e-2, 3e-2, 1e-4, 1e-4, 1e-5,
    ];
    let mut tokens = std::collections::HashSet::new();
    for i in 0..40 {
        let y: Vec<f64> = y0
            .iter()
            .enumerate()
            .map(|(j, v)| v + amplitude[j % 13] * (0.7 * i as f64 + 1.3 * j as f64).sin())
            .collect();
        let t = 1e-6 * i as f64;
        let mut dydt = vec![0.0; y.len()];
        whole.rhs(t, &y, &mut dydt).unwrap();
        for k in 0..whole.branch_parts() {
            let from_whole = whole.branch(t, &y, k).unwrap();
            assert_eq!(
                alone.branch(t, &y, k).unwrap(),
                from_whole,
                "state {i}, petal {k}"
            );
            tokens.insert((k, from_whole));
        }
    }
    // The states reach more than one branch of some petal.
    assert!(tokens.len() > 4, "{tokens:?}");
}

/// Every petal free of the rod in free flight, 1 mm off it and moving out
/// at 5 m/s, turning at its own rate (model.md §7.6.8).
fn flying_free() -> (Problem, Vec<PetalMode>, Vec<f64>) {
    let p = perturbed(Contact::Frictionless);
    let modes = vec![mode(Regime::FreeFlight, Hold::Free); 4];
    let mut y = initial_state(&p, p.asymmetric.as_ref().unwrap()).unwrap();
    for k in 0..4 {
        y[13 * k + 1] += 1e-3;
        y[13 * k + 4] += 5.0;
    }
    (p, modes, y)
}

/// Petal k's states and the rod's, out of the whole system's.
fn apart_state(y: &[f64], k: usize) -> Vec<f64> {
    let mut y_k = y[13 * k..13 * (k + 1)].to_vec();
    y_k.extend_from_slice(&y[52..65]);
    y_k
}

#[test]
fn once_every_petal_flies_free_no_body_moves_another() {
    // The premise of flying apart (model.md §7.6.8): the whole system's
    // derivative of petal k and of the rod is the one of petal k alone with
    // the rod, whatever the other petals' states, and the rod's is force-
    // and torque-free.
    let (p, modes, y0) = flying_free();
    let mut whole = AsymmetricSystem::new(&p, modes.clone()).unwrap();
    let mut f = vec![0.0; 65];
    whole.rhs(0.0, &y0, &mut f).unwrap();
    for k in 0..4 {
        // The other petals moved by a millimetre and turned by 10 mrad.
        let mut y = y0.clone();
        for j in (0..4).filter(|&j| j != k) {
            y[13 * j + 2] += 1e-3;
            y[13 * j + 8] += 1e-2;
        }
        let mut f_moved = vec![0.0; 65];
        whole.rhs(0.0, &y, &mut f_moved).unwrap();
        let mut alone = AsymmetricSystem::apart(&p, k, modes[k]).unwrap();
        let mut f_k = vec![0.0; 26];
        alone.rhs(0.0, &apart_state(&y0, k), &mut f_k).unwrap();
        assert_eq!(
            &f_moved[13 * k..13 * (k + 1)],
            &f[13 * k..13 * (k + 1)],
            "petal {k}"
        );
        assert_eq!(&f_k[..13], &f[13 * k..13 * (k + 1)], "petal {k} alone");
        assert_eq!(&f_k[13..], &f[52..], "the rod with petal {k}");
    }
    // The rod at rest on its path stays so: no force, no torque.
    assert!(f[52..65].iter().all(|v| *v == 0.0), "{:?}", &f[52..65]);
}

#[test]
fn flying_apart_gives_the_whole_systems_motion() {
    // Two formulations: the whole system on shared steps against each petal
    // with the rod on its own steps, 1 ms from the same state at rtol
    // 1e-10. The motion must agree to the tolerance, not to rounding: the
    // steps differ.
    let (p, modes, y0) = flying_free();
    let opts = integrate::Options {
        rtol: 1e-10,
        atol: integrate::Atol::Scalar(1e-13),
        ..p.options.clone()
    };
    let span = (0.0, 1e-3);
    let mut whole = AsymmetricSystem::new(&p, modes.clone()).unwrap();
    let joint = integrate::solve(&mut whole, &p.tableau, span, &y0, &opts).unwrap();
    let y_joint = joint.y_last().unwrap();
    let mut steps_apart = 0;
    for k in 0..4 {
        let mut alone = AsymmetricSystem::apart(&p, k, modes[k]).unwrap();
        let sol =
            integrate::solve(&mut alone, &p.tableau, span, &apart_state(&y0, k), &opts).unwrap();
        steps_apart += sol.n_steps;
        let y_k = sol.y_last().unwrap();
        let moved = |i: usize| (y_joint[13 * k + i] - y0[13 * k + i]).abs();
        for i in 0..6 {
            let d = (y_k[i] - y_joint[13 * k + i]).abs();
            assert!(
                d <= 1e-7 * moved(i) + 1e-12,
                "petal {k} state {i}: {d:e} of {:e}",
                moved(i)
            );
        }
        assert_eq!(&y_k[13..], &y_joint[52..], "the rod with petal {k}");
    }
    println!("steps: whole {}, apart {steps_apart} in all", joint.n_steps);
}

#[test]
fn a_petal_that_strikes_the_rod_flying_apart_ends_every_bodys_run_there() {
    // model.md §7.6.8: petal 2 half a millimetre off the rod moving in at
    // 5 m/s strikes it; the others, flown on their own steps, are flown
    // again to the strike and end there, as a shared integration would.
    let (p, modes, mut y) = flying_free();
    y[13 + 1] -= 0.5e-3;
    y[13 + 4] -= 10.0;
    let out = run_apart_from(&p, &modes, 0.0, &y);
    let error = out.error.expect("a strike");
    assert!(error.contains("petal2 struck the rod"), "{error}");
    let tr = &out.trajectory;
    let t = tr.column("t_s").unwrap();
    let last = |body: &str| {
        (0..t.len())
            .filter(|&i| tr.body_of(i) == body)
            .map(|i| t[i])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let t_strike = last("petal2");
    assert!(
        t_strike > 2e-5 && t_strike < 2e-4,
        "strike at {t_strike:e} s"
    );
    for body in ["petal1", "petal3", "petal4", "rod"] {
        assert_eq!(last(body), t_strike, "{body}");
    }
    // Refused unless every petal flies free.
    let mut held = modes.clone();
    held[0] = mode(Regime::Interaction, Hold::OnRod);
    let refused = run_apart_from(&p, &held, 0.0, &y).error.expect("refused");
    assert!(refused.contains("free flight off the rod"), "{refused}");
}

#[test]
fn an_hvp_015_monte_carlo_sample_runs_to_its_end() {
    // One of the default Monte Carlo draws of hvp_015 (release delays of
    // 0–10 µs, petal 1 turning at 36 rad/s), as the case layer writes it.
    // Capping the step after a truncated one at that step's attempt held
    // a run of tiny attempts at a switch 2–4 µs in: 100,000 cut steps and
    // no end, in 141 of 300 such samples (docs/performance.md §1.0.2).
    let text = include_str!("data/hvp_015_asymmetric_sample.json");
    let out = sabotsep_core::sim::simulate_json(text).unwrap();
    assert_eq!(out.error, None);
    let tr = &out.trajectory;
    assert!(tr.n_steps < 500, "{} steps, {} cut", tr.n_steps, tr.n_cut);
}

#[test]
fn a_monte_carlo_samples_rod_jump_follows_the_tolerance_across_its_lift_offs() {
    // One of the default Monte Carlo draws of hvp_009 (release delays of
    // 0–9 µs, petal 1 turning at 11 rad/s), as the case layer writes it,
    // at its rtol 10⁻⁵ against itself at 10⁻¹¹. Its four lift-offs and hinge
    // releases fall within 15 µs. With a contact dropped from the dynamics
    // once it would pull, the stages of the step that locates each release
    // met a kink there, and the rod's jump angle erred by 31× the tolerance
    // (model.md §7.6.4).
    let text = include_str!("data/hvp_009_asymmetric_sample.json");
    let mut spec: ProblemSpec = serde_json::from_str(text).unwrap();
    let jump = |spec: &ProblemSpec| {
        let p = Problem::from_spec(spec).unwrap();
        let out = simulate(&p);
        assert_eq!(out.error, None);
        summarise(&p, &out.trajectory, &[]).rod.jump_angle_rad
    };
    let run = jump(&spec);
    spec.solver.rtol = 1e-11;
    spec.solver.atol = 1e-13;
    let reference = jump(&spec);
    let error = (run - reference).abs() / reference.abs();
    assert!(
        error <= 10.0 * 1e-5,
        "jump angle {run:e} vs {reference:e}: {error:.1e}"
    );
}
