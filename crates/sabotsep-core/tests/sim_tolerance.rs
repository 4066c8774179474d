//! The tolerance governs the global error (model.md §3.8): DOP853 with its
//! higher solution propagated and no max step, on the Kepler problem
//! (exact solution) and on a whole hvp_009 run (symmetric discard) against
//! a reference with a tight tolerance and a small step cap.

mod common_problems;

use common_problems::{kepler_exact, kepler_pericentre, max_diff, Kepler};
use sabotsep_core::integrate::{builtin, solve, Atol, Options, Propagate};
use sabotsep_core::sim::symmetric::free_scales;
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, Trajectory};

const HVP_009: &str = include_str!("data/hvp_009.json");

#[test]
fn kepler_global_error_follows_the_tolerance() {
    let tab = builtin("dop853").unwrap();
    let y0 = kepler_pericentre(0.5);
    let exact = kepler_exact(0.5, 3.0);
    for tol in [1e-6, 1e-8, 1e-10] {
        let opts = Options {
            rtol: tol,
            atol: Atol::Scalar(tol),
            propagate: Propagate::Higher,
            ..Options::default()
        };
        let sol = solve(&mut Kepler, &tab, (0.0, 3.0), &y0, &opts).unwrap();
        let err = max_diff(sol.y_last().unwrap(), &exact);
        assert!(err <= 10.0 * tol, "tol {tol:e}: error {err:e}");
    }
}

/// Every model choice named, so the test does not follow the presets'
/// defaults: the modified code's literal reading (segments, attached scoop,
/// sonic corner, frictionless contact) and the cavity reading with the
/// hinge and the scoop-state corner (model.md §14).
const LITERAL: &str = r#"{"preset": "modified", "scoop_geometry": "segments",
    "detached_scoop": "linear", "newtonian": "modified", "side_faces": "actual",
    "pulse": "zukoski", "pulse_factor": 1.0, "underside_factor": 1.0,
    "underside_choking": "never", "attached_corner": "sonic_pitot",
    "scoop_loading": "literal", "interaction": "paper", "pivot": "aft_end",
    "contact": "frictionless", "attitude": "planar"}"#;
const CAVITY_HINGE: &str = r#"{"preset": "modified", "scoop_geometry": "segments",
    "detached_scoop": "linear", "newtonian": "modified", "side_faces": "actual",
    "pulse": "zukoski", "pulse_factor": 1.0, "underside_factor": 1.0,
    "underside_choking": "never", "attached_corner": "scoop_state",
    "scoop_loading": "cavity", "interaction": "paper", "pivot": "aft_end",
    "contact": "hinge", "attitude": "planar"}"#;

/// hvp_009 with `models`, changed by `edit`, under DOP853 at `rtol`.
fn problem_with(
    models: &str,
    rtol: f64,
    max_step: Option<f64>,
    edit: impl Fn(&mut ProblemSpec),
) -> Problem {
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    edit(&mut spec);
    spec.models = serde_json::from_str(models).unwrap();
    spec.solver.method = Some("dop853".into());
    spec.solver.controller = Some(sabotsep_core::models::Controller::Standard);
    spec.solver.propagate = Some(sabotsep_core::models::Propagate::Higher);
    spec.solver.rtol = rtol;
    spec.solver.atol = rtol; // per unit of each state's scale (model.md §7.3.3)
    spec.solver.max_step = max_step;
    spec.solver.first_step = None;
    Problem::from_spec(&spec).unwrap()
}

fn column<'a>(t: &'a Trajectory, name: &str) -> &'a [f64] {
    &t.columns.iter().find(|(n, _)| *n == name).unwrap().1
}

/// Largest |y − y_ref| / (rtol (scale + |y_ref|)) over position, velocity
/// and outward pitch: at the end time, where every body's row is a step's
/// end, and over all output rows (between steps: DOP853's continuous
/// extension).
fn error_over_tolerance(models: &str, rtol: f64, edit: impl Fn(&mut ProblemSpec)) -> (f64, f64) {
    let reference = simulate(&problem_with(models, 1e-13, Some(2e-6), &edit));
    let p = problem_with(models, rtol, None, &edit);
    let run = simulate(&p);
    assert!(
        run.error.is_none() && reference.error.is_none(),
        "{:?} {:?}",
        run.error,
        reference.error
    );
    let (tr, rf) = (&run.trajectory, &reference.trajectory);
    assert_eq!(tr.body, rf.body);
    let s = free_scales(&p);
    let deg = std::f64::consts::PI / 180.0;
    let states = [
        ("X_m", s[0], 1.0),
        ("Z_m", s[0], 1.0),
        ("vX_m_s", s[2], 1.0),
        ("vZ_m_s", s[2], 1.0),
        ("alpha_deg", 1.0, deg),
    ];
    let t = column(tr, "t_s");
    let (mut at_end, mut anywhere) = (0.0f64, 0.0f64);
    for (name, scale, si) in states {
        let (y, yr) = (column(tr, name), column(rf, name));
        for i in 0..t.len() {
            let e = (y[i] - yr[i]).abs() * si / (rtol * (scale + (yr[i] * si).abs()));
            anywhere = anywhere.max(e);
            if t[i] == p.end_time {
                at_end = at_end.max(e);
            }
        }
    }
    println!(
        "rtol {rtol:e}: end {at_end:.2}x, all rows {anywhere:.2}x, {} steps ({} rejected)",
        tr.n_steps, tr.n_rejected
    );
    (at_end, anywhere)
}

/// Each reading at each tolerance: the error at the end time and on every
/// output row within 10× the tolerance. Without the load's switches located
/// (model.md §3.9) the literal reading gave 3.8×, 14× and 330× at the end.
fn assert_within_ten_times(models: &str) {
    assert_within_ten_times_with(models, |_| {});
}

fn assert_within_ten_times_with(models: &str, edit: impl Fn(&mut ProblemSpec)) {
    for rtol in [1e-6, 1e-8, 1e-10] {
        let (at_end, anywhere) = error_over_tolerance(models, rtol, &edit);
        assert!(
            at_end <= 10.0,
            "rtol {rtol:e}: {at_end:.1} × rtol at the end"
        );
        assert!(
            anywhere <= 10.0,
            "rtol {rtol:e}: {anywhere:.1} × rtol on the output rows"
        );
    }
}

#[test]
fn hvp_009_literal_reading_global_error_within_ten_times_the_tolerance() {
    assert_within_ten_times(LITERAL);
}

#[test]
fn hvp_009_cavity_hinge_reading_global_error_within_ten_times_the_tolerance() {
    assert_within_ten_times(CAVITY_HINGE);
}

/// The first scoop segment at 88° instead of 90°: a nearly flat conical
/// strip, whose wetted arc runs through its pieces (dry, an arc, clamped at
/// an end, wet all over) within a small turn of the wind. Each is a C²
/// switch of the Newtonian load; straddled rather than located, they gave
/// 18× the tolerance at 10⁻⁸ and 176× at 10⁻¹⁰ under the cavity–hinge
/// reading (docs/performance.md §1.0.8).
fn nearly_flat_scoop(spec: &mut ProblemSpec) {
    spec.petal.scoop_angles[0] = 88f64.to_radians();
}

#[test]
fn a_nearly_flat_scoop_segment_keeps_the_global_error_within_ten_times_the_tolerance() {
    assert_within_ten_times_with(LITERAL, nearly_flat_scoop);
    assert_within_ten_times_with(CAVITY_HINGE, nearly_flat_scoop);
}
