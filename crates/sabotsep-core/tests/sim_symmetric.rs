//! The symmetric-discard simulation (model.md §7) on the paper's HVP_009.

use sabotsep_core::models::ScoopGeometry;
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, SimError, Trajectory};

const HVP_009: &str = include_str!("data/hvp_009.json");

fn spec() -> ProblemSpec {
    serde_json::from_str(HVP_009).expect("fixture parses")
}

fn last(tr: &Trajectory, body: &str, column: &str) -> f64 {
    let values = tr.column(column).expect("column exists");
    let i = (0..tr.body.len())
        .rev()
        .find(|&i| tr.body_of(i) == body)
        .unwrap();
    values[i]
}

#[test]
fn two_integrators_and_tolerances_agree() {
    // rkf78 with the former 1e-4 s cap: without it its estimate misses most
    // of its global error here (model.md §3.8).
    let mut coarse = spec();
    coarse.solver.max_step = Some(1e-4);
    let coarse = simulate(&Problem::from_spec(&coarse).unwrap());
    let mut fine = spec();
    fine.solver.method = Some("dopri54".into());
    fine.solver.rtol = 1e-10;
    fine.solver.atol = 1e-12;
    fine.solver.max_step = Some(2e-5);
    let fine = simulate(&Problem::from_spec(&fine).unwrap());
    assert!(coarse.error.is_none() && fine.error.is_none());
    for column in ["r_m", "alpha_deg", "vr_m_s"] {
        let (a, b) = (
            last(&coarse.trajectory, "petal1", column),
            last(&fine.trajectory, "petal1", column),
        );
        assert!(
            (a - b).abs() <= 1e-5 * b.abs(),
            "{column}: rkf78 {a} against dopri54 {b}"
        );
    }
    // The petal moved: r grew by millimetres, α by degrees.
    assert!(last(&fine.trajectory, "petal1", "dr_m") > 5e-3);
    assert!(last(&fine.trajectory, "petal1", "alpha_deg") > 5.0);
}

#[test]
fn the_switch_is_located_where_the_margin_crosses_zero() {
    let out = simulate(&Problem::from_spec(&spec()).unwrap());
    let tr = &out.trajectory;
    let switch = tr
        .events
        .iter()
        .find(|e| e.name == "free_flight")
        .expect("switches");
    let t = tr.column("t_s").unwrap();
    let margin = tr.column("switch_margin_N").unwrap();
    // The last interaction row before the switch, and the first row (at the
    // event) afterwards: the margin there is ~0 against its range.
    let i = (0..t.len())
        .find(|&i| {
            tr.body_of(i) == "petal1"
                && (t[i] - switch.t).abs() < 1e-15
                && tr.regime[i] == "interaction"
        })
        .or_else(|| {
            (0..t.len())
                .rev()
                .find(|&i| tr.body_of(i) == "petal1" && tr.regime[i] == "interaction")
        })
        .unwrap();
    let range = margin
        .iter()
        .filter(|m| m.is_finite())
        .fold(0.0f64, |a, m| a.max(m.abs()));
    let before = margin[i];
    assert!(
        before.abs() < 1e-6 * range,
        "margin {before} N at the switch, range {range} N"
    );
    // Latched: no interaction row after it.
    assert!((0..t.len())
        .all(|k| tr.body_of(k) != "petal1" || t[k] <= switch.t || tr.regime[k] == "free_flight"));
}

#[test]
fn the_original_codes_single_cone_is_the_decks_150_degrees() {
    // Paper Table 1: the original deck's THETF is 150°; the single cone
    // through the modified deck's end points is 149.2° (model.md §7.1).
    let mut s = spec();
    s.models.scoop_geometry = Some(ScoopGeometry::SingleCone);
    let p = Problem::from_spec(&s).unwrap();
    assert_eq!(p.scoop.len(), 1);
    let theta = p.scoop[0].theta.to_degrees();
    assert!((theta - 150.0).abs() < 1.0, "single cone at {theta}°");
}

/// A field path, a bad value for it, and the expectation the error must state.
type Spoiler = (&'static str, serde_json::Value, &'static str);

#[test]
fn bad_fields_are_refused_by_name() {
    let cases: [Spoiler; 6] = [
        (
            "models.newtonian",
            "curved".into(),
            r#"one of "modified", "straight""#,
        ),
        (
            "solver.controller",
            "bang-bang".into(),
            r#"one of "standard", "pi", "halving""#,
        ),
        (
            "simulation.discard",
            3.into(),
            r#"one of "symmetric", "asymmetric""#,
        ),
        (
            "models.preset",
            "new".into(),
            r#"one of "modified", "original""#,
        ),
        ("projectile.velocity", 100.0.into(), "a supersonic speed"),
        ("freestream.gamma", 0.9.into(), "a number > 1"),
    ];
    for (path, value, expectation) in cases {
        let mut v: serde_json::Value = serde_json::from_str(HVP_009).unwrap();
        let (section, key) = path.split_once('.').unwrap();
        v[section][key] = value.clone();
        match Problem::from_json(&v.to_string()) {
            Err(SimError::InvalidField {
                field,
                value: shown,
                expected,
            }) => {
                assert_eq!(field, path);
                // A name is shown quoted, a number as Rust prints it.
                let as_given = match value.as_f64() {
                    Some(x) => x.to_string(),
                    None => value.to_string(),
                };
                assert_eq!(shown, as_given);
                assert!(expected.contains(expectation), "{expected}");
            }
            other => panic!("{path}: expected an invalid-field error, got {other:?}"),
        }
    }
}

#[test]
fn a_failed_integration_keeps_what_it_computed() {
    let mut s = spec();
    s.solver.max_steps = 6;
    s.solver.max_step = Some(1e-4);
    let out = simulate(&Problem::from_spec(&s).unwrap());
    let msg = out.error.expect("fails");
    assert!(msg.contains("step"), "{msg}");
    let t = out.trajectory.column("t_s").unwrap();
    let reached = t.iter().cloned().fold(0.0, f64::max);
    assert!(
        reached > 0.0 && reached < 2.25e-3,
        "kept rows up to {reached} s"
    );
}
