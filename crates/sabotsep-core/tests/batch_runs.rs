//! Batch runner: every run independent, order and thread count irrelevant,
//! failures recorded per run, and the summaries agree with single runs.

use sabotsep_core::batch::{self, BatchOptions, RunSummary};
use sabotsep_core::sim::{self, summary};

/// The resolved built-in case, as the case layer writes it (guarded by
/// tests/test_fixtures.py).
const HVP_009: &str = include_str!("data/hvp_009.json");

/// hvp_009 in asymmetric discard, one petal let go 10 µs late and another
/// pitching at 30 rad/s, so that the petals differ.
fn asymmetric() -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(HVP_009).unwrap();
    v["simulation"]["discard"] = "asymmetric".into();
    v["initial"]["release_delay"] = serde_json::json!([1e-5, 0.0, 0.0, 0.0]);
    v["initial"]["pitch_rates"] = serde_json::json!([0.0, 0.0, 30.0, 0.0]);
    v
}

fn with_pressure(p: f64) -> String {
    let mut v: serde_json::Value = serde_json::from_str(HVP_009).unwrap();
    v["freestream"]["pressure"] = p.into();
    v.to_string()
}

/// Bitwise identity, NaN included (NaN != NaN under PartialEq).
fn same(a: &RunSummary, b: &RunSummary) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

#[test]
fn batch_is_independent_of_thread_count_and_matches_single_runs() {
    let problems = vec![
        with_pressure(50662.5),
        "{ not json".to_string(),
        with_pressure(-1.0),
        with_pressure(60000.0),
    ];
    let opts = |threads| BatchOptions {
        stations_m: vec![1.0, 3.0, 100.0],
        threads: Some(threads),
        ..BatchOptions::default()
    };
    let one = batch::run_json(&problems, &opts(1)).unwrap();
    let two = batch::run_json(&problems, &opts(2)).unwrap();
    assert_eq!(one.len(), 4);
    for (a, b) in one.iter().zip(&two) {
        assert!(same(a, b), "1 thread {a:?}\n2 threads {b:?}");
    }
    // Reversed input gives the reversed output: no run sees another.
    let reversed: Vec<String> = problems.iter().rev().cloned().collect();
    let back = batch::run_json(&reversed, &opts(2)).unwrap();
    for (a, b) in one.iter().zip(back.iter().rev()) {
        assert!(same(a, b));
    }
    // Failures are recorded and named; the good runs carry on.
    assert!(one[1].error.as_deref().unwrap().contains("problem JSON"));
    let bad = one[2].error.as_deref().unwrap();
    assert!(
        bad.contains("freestream.pressure") && bad.contains("-1"),
        "{bad}"
    );
    // Each good run against the single-run path: the located event and counts.
    for (i, s) in [(0, &one[0]), (3, &one[3])] {
        let single = sim::simulate_json(&problems[i]).unwrap();
        assert_eq!(s.error, single.error);
        let ev = single
            .trajectory
            .events
            .iter()
            .find(|e| e.name == "free_flight")
            .expect("hvp_009 reaches free flight");
        assert_eq!(s.free_flight_first_t_s, ev.t);
        assert_eq!(s.free_flight_last_t_s, ev.t);
        assert_eq!(s.n_steps, single.trajectory.n_steps);
        assert_eq!(s.n_fevals, single.trajectory.n_fevals);
        // The station beyond the run is not reported; those within are.
        assert!(s.stations[2].dr_min_m.is_nan());
        assert!(s.stations[0].dr_min_m.is_finite());
        // Symmetric discard: every petal alike, the rod undisturbed.
        assert_eq!(s.stations[1].dr_min_m, s.stations[1].dr_max_m);
        assert_eq!(s.rod.transverse_speed(), 0.0);
        assert_eq!(s.rod.transverse_rate(), 0.0);
        assert_eq!(s.rod.jump_angle_rad, 0.0);
        // hvp_009's petals pivot on the rod until the end: no lift-off, so
        // no clearance off the rod to report.
        let lifted = single
            .trajectory
            .events
            .iter()
            .any(|e| e.name == "lift_off");
        assert_eq!(s.lift_off_first_t_s.is_nan(), !lifted);
        assert_eq!(s.min_clearance_m.is_nan(), !lifted);
    }
    // Lower range pressure, lower loads: the petal lifts off no earlier.
    assert!(one[3].free_flight_last_t_s != one[0].free_flight_last_t_s);
}

#[test]
fn bad_batch_options_are_named() {
    let e = batch::run_json(
        &[],
        &BatchOptions {
            stations_m: vec![f64::NAN],
            ..BatchOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("station x = NaN"), "{e}");
    let e = batch::run_json(
        &[],
        &BatchOptions {
            stations_m: vec![],
            threads: Some(0),
            ..BatchOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("threads = 0"), "{e}");
}

/// Asymmetric discard (one petal let go 10 µs late, another pitching): the
/// batch reports the single run's own summary, the rod is disturbed, and
/// the petals differ, so first and last over the petals differ too.
#[test]
fn asymmetric_batch_summary_is_the_single_runs() {
    // The deck's 2.25 ms run past every petal's free flight.
    let text = asymmetric().to_string();
    let opts = BatchOptions {
        stations_m: vec![2.0],
        threads: Some(2),
        ..BatchOptions::default()
    };
    let s = &batch::run_json(std::slice::from_ref(&text), &opts).unwrap()[0];
    assert_eq!(s.error, None);
    let problem = sim::Problem::from_json(&text).unwrap();
    let single = summary::of_outcome(&problem, &sim::simulate(&problem), &[2.0]);
    assert!(same(s, &single), "batch {s:?}\nsingle {single:?}");
    assert!(s.rod.transverse_speed() > 0.0);
    assert!(s.stations[0].dr_max_m > s.stations[0].dr_min_m);
    assert!(
        s.free_flight_last_t_s > s.free_flight_first_t_s,
        "{:?}",
        s.petals
    );
    // Each petal's free flight is its own located event.
    for petal in &s.petals {
        let name = format!("free_flight:{}", petal.body);
        let event = s.events.iter().find(|e| e.name == name).unwrap();
        assert_eq!(petal.free_flight_t_s, event.t_s, "{name}");
    }
}

/// Station-only outputs: the same steps as the full run, so the events,
/// counts and final states are bitwise the full run's; the station values
/// come from the steps' dense output at the station, which the full run's
/// linear interpolation between its 10 µs grid rows approaches to second
/// order in the grid spacing. Symmetric and asymmetric discard.
#[test]
fn station_only_runs_report_the_full_runs_stations_without_the_grid() {
    let problems = vec![with_pressure(50662.5), asymmetric().to_string()];
    let stations = vec![3.0, 1.0, 2.5, 100.0];
    let opts = |stations_only| BatchOptions {
        stations_m: stations.clone(),
        threads: Some(2),
        stations_only,
    };
    const GRID_S: f64 = 1e-5; // the problems' output_interval
    let v = sim::Problem::from_json(&problems[0]).unwrap().flow.velocity;
    let full = batch::run_json(&problems, &opts(false)).unwrap();
    let only = batch::run_json(&problems, &opts(true)).unwrap();
    for (f, o) in full.iter().zip(&only) {
        assert_eq!(f.error, None);
        assert_eq!(o.error, None);
        assert_eq!((f.n_steps, f.n_rejected), (o.n_steps, o.n_rejected));
        // The grid's rows read the dense output's extra stages, which a
        // station-only run forms only where it reads them (model.md §12).
        assert!(o.n_fevals <= f.n_fevals);
        assert!(format!("{:?}", f.events) == format!("{:?}", o.events));
        assert!(format!("{:?}", f.petals) == format!("{:?}", o.petals));
        assert!(format!("{:?}", f.finals) == format!("{:?}", o.finals));
        assert!(format!("{:?}", f.rod) == format!("{:?}", o.rod));
        assert!(o.min_clearance_m.is_nan(), "the clearance reads the grid");
        for (a, b) in f.stations.iter().zip(&o.stations) {
            if a.x_m == 100.0 {
                // beyond the run: unreported either way
                assert!(a.dr_max_m.is_nan() && b.dr_max_m.is_nan());
                continue;
            }
            let pairs = [
                (a.dr_min_m, b.dr_min_m),
                (a.dr_max_m, b.dr_max_m),
                (a.alpha_min_deg, b.alpha_min_deg),
                (a.alpha_max_deg, b.alpha_max_deg),
            ];
            // Linear interpolation of f ∝ t² over Δt errs by at most
            // Δt² f'' / 8 = f Δt² / (4 t²); twice that bounds these runs'
            // growth, plus the dense output's own error.
            let t = a.x_m / v;
            let tol = 2.0 * GRID_S * GRID_S / (4.0 * t * t) + 1e-6;
            for (grid, dense) in pairs {
                assert!(dense.is_finite() && dense != 0.0);
                assert!(
                    (grid - dense).abs() <= tol * dense.abs(),
                    "x = {} m: grid {grid}, dense {dense}",
                    a.x_m
                );
            }
        }
    }
}
