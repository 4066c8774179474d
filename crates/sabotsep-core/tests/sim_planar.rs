//! The planar form of symmetric discard (model.md §4.5) against the full
//! six-degree-of-freedom one: the same petal, the same models, two
//! formulations of its motion.

use nalgebra::{UnitQuaternion, Vector3};
use sabotsep_core::dynamics::{derivative, AttitudeForm, BodyState};
use sabotsep_core::integrate::OdeSystem;
use sabotsep_core::models::{Attitude, Choice};
use sabotsep_core::sim::symmetric::{rest_state, FreePhase};
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, Regime, Trajectory};

const HVP_009: &str = include_str!("data/hvp_009.json");

fn problem(attitude: &str) -> Problem {
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).expect("fixture parses");
    spec.models.attitude = Some(Attitude::parse(attitude).expect("an attitude form"));
    // rkf78's estimate misses much of its global error without a step cap
    // (model.md §3.8); the cap keeps both forms' errors below the comparison's.
    spec.solver.max_step = Some(1e-4);
    spec.solver.rtol = 1e-10;
    spec.solver.atol = 1e-10;
    Problem::from_spec(&spec).expect("valid problem")
}

/// States of the petal in its plane: lifted, drifting and pitched about x.
fn planar_states(p: &Problem) -> Vec<BodyState> {
    let rest = rest_state(p);
    [
        (-0.02, 0.0, 0.0),
        (0.05, 4e-4, 2.0),
        (-0.15, 2e-3, 8.0),
        (-0.35, 6e-3, 15.0),
    ]
    .into_iter()
    .map(|(theta, lift, vr)| BodyState {
        position: rest.position + Vector3::new(0.0, lift, -3.0 * lift),
        velocity: rest.velocity + Vector3::new(0.0, vr, -0.3 * vr),
        attitude: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta),
        h_body: rest.h_body * (1.0 + 10.0 * theta.abs()),
    })
    .collect()
}

/// Rows of the 13 quaternion states that the planar form's 7 are.
const IN_PLANE: [usize; 7] = [1, 2, 4, 5, 6, 7, 10];
const OUT_OF_PLANE: [usize; 6] = [0, 3, 8, 9, 11, 12];

#[test]
fn planar_right_hand_side_is_the_in_plane_rows_of_the_full_one() {
    let (planar, full) = (problem("planar"), problem("quaternion"));
    for state in planar_states(&planar) {
        let (mut y7, mut y13) = ([0.0; 7], [0.0; 13]);
        state.pack(AttitudeForm::Planar, &mut y7).unwrap();
        state.pack(AttitudeForm::Quaternion, &mut y13).unwrap();
        for (regime, on_rod) in [
            (Regime::Interaction, true),
            (Regime::Interaction, false),
            (Regime::FreeFlight, false),
        ] {
            let (mut d7, mut d13) = ([0.0; 7], [0.0; 13]);
            FreePhase::without_events(&planar, regime, on_rod)
                .rhs(0.0, &y7, &mut d7)
                .unwrap();
            FreePhase::without_events(&full, regime, on_rod)
                .rhs(0.0, &y13, &mut d13)
                .unwrap();
            for (k, &row) in IN_PLANE.iter().enumerate() {
                let scale = d13[row].abs().max(1e-300);
                assert!(
                    (d7[k] - d13[row]).abs() <= 1e-12 * scale,
                    "{regime:?} on_rod={on_rod} state {k}: planar {} full {}",
                    d7[k],
                    d13[row]
                );
            }
            // The full model's loads keep the petal in its plane (the mirror
            // symmetry the planar form rests on): out-of-plane rates vanish
            // against the in-plane ones of the same kind.
            let accel = d13[4].abs().max(d13[5].abs());
            let spin = d13[10].abs();
            for row in OUT_OF_PLANE {
                let scale = match row {
                    3 => accel,
                    11 | 12 => spin,
                    _ => d13[1].abs() + d13[2].abs() + d13[6].abs() + d13[7].abs(),
                };
                assert!(
                    d13[row].abs() <= 1e-12 * scale,
                    "{regime:?} on_rod={on_rod}: out-of-plane row {row} = {}",
                    d13[row]
                );
            }
        }
    }
}

#[test]
fn planar_equations_of_motion_are_the_in_plane_rows_of_the_full_ones() {
    let p = problem("quaternion");
    let mp = &p.geometry.mass_properties;
    let force = Vector3::new(0.0, 120.0, -35.0);
    let moment = Vector3::new(-1.7, 0.0, 0.0);
    for state in planar_states(&p) {
        let (mut y7, mut y13) = ([0.0; 7], [0.0; 13]);
        state.pack(AttitudeForm::Planar, &mut y7).unwrap();
        state.pack(AttitudeForm::Quaternion, &mut y13).unwrap();
        let (mut d7, mut d13) = ([0.0; 7], [0.0; 13]);
        derivative(AttitudeForm::Planar, mp, &y7, &force, &moment, &mut d7).unwrap();
        derivative(
            AttitudeForm::Quaternion,
            mp,
            &y13,
            &force,
            &moment,
            &mut d13,
        )
        .unwrap();
        for (k, &row) in IN_PLANE.iter().enumerate() {
            assert!((d7[k] - d13[row]).abs() <= 1e-14 * d13[row].abs().max(1e-300));
        }
        for row in OUT_OF_PLANE {
            assert_eq!(d13[row], 0.0, "row {row}");
        }
    }
}

fn last(tr: &Trajectory, column: &str) -> f64 {
    let values = tr.column(column).expect("column exists");
    let i = (0..tr.body.len())
        .rev()
        .find(|&i| tr.body_of(i) == "petal1")
        .unwrap();
    values[i]
}

#[test]
fn planar_and_full_trajectories_agree() {
    let a = simulate(&problem("planar"));
    let b = simulate(&problem("quaternion"));
    assert!(a.error.is_none() && b.error.is_none());
    // Both at rtol 1e-10 with different error norms (7 against 13 states):
    // the step sequences differ a little, the answers to the tolerance.
    for column in ["r_m", "dr_m", "alpha_deg", "vr_m_s", "X_m", "Y_m", "Z_m"] {
        let (x, y) = (last(&a.trajectory, column), last(&b.trajectory, column));
        // (The out-of-plane Z is 0 in one form and round-off, ~1e-21 m, in the other.)
        assert!(
            (x - y).abs() <= 1e-7 * y.abs() + 1e-15,
            "{column}: {x} against {y}"
        );
    }
    let switch = |tr: &Trajectory| {
        tr.events
            .iter()
            .find(|e| e.name == "free_flight")
            .expect("switches")
            .t
    };
    assert!((switch(&a.trajectory) - switch(&b.trajectory)).abs() < 1e-9);
}
