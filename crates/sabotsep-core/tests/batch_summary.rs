//! The per-run summary against closed forms on hand-built trajectories.

use nalgebra::{Rotation3, Vector3};
use sabotsep_core::sim::summary::summarise;
use sabotsep_core::sim::trajectory::{rest_to_inertial, COLUMNS};
use sabotsep_core::sim::{Problem, ProblemSpec, Trajectory};

fn problem() -> Problem {
    let spec: ProblemSpec = serde_json::from_str(include_str!("data/hvp_009.json")).unwrap();
    Problem::from_spec(&spec).unwrap()
}

/// One row per (body, time): named values, the rest zero.
fn trajectory(rows: &[(&str, Vec<(&str, f64)>)]) -> Trajectory {
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); COLUMNS.len()];
    let mut tr = Trajectory::default();
    for (body, values) in rows {
        for (j, name) in COLUMNS.iter().enumerate() {
            let v = values.iter().find(|(n, _)| n == name).map_or(0.0, |p| p.1);
            cols[j].push(v);
        }
        tr.regime.push("interaction");
        if !tr.bodies.iter().any(|b| b == body) {
            tr.bodies.push(body.to_string());
        }
        tr.body
            .push(tr.bodies.iter().position(|b| b == body).unwrap());
    }
    tr.columns = COLUMNS.iter().copied().zip(cols).collect();
    tr
}

/// Petal k's row at time t: rest-frame cg `rest`, 3-1-3 angles (deg).
fn petal_row(
    k: usize,
    n: usize,
    t: f64,
    rest: Vector3<f64>,
    psi_deg: f64,
) -> Vec<(&'static str, f64)> {
    let rot = rest_to_inertial(2.0 * std::f64::consts::PI * (k - 1) as f64 / n as f64);
    let p = rot * rest;
    vec![
        ("t_s", t),
        ("X_m", p.x),
        ("Y_m", p.y),
        ("Z_m", p.z),
        ("psi_deg", psi_deg),
    ]
}

#[test]
fn clearance_of_a_lifted_petal_is_its_radial_offset() {
    let p = problem();
    let g = &p.geometry;
    let at_rest = g.underside.r - p.rod_radius;
    let d = 2.5e-3;
    let lifted = g.cg + Vector3::new(0.0, d, 0.0);
    // Turned about the rod axis by 30°: cg and underside turn alike, the gap
    // to the rod stays the same (tests the rebuilt 3-1-3 attitude).
    let turned = Rotation3::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians()) * lifted;
    let mut rows = Vec::new();
    for k in 1..=4 {
        rows.push((
            "petal".to_string() + &k.to_string(),
            petal_row(k, 4, 0.0, lifted, 0.0),
        ));
        rows.push((
            "petal".to_string() + &k.to_string(),
            petal_row(k, 4, 1e-3, turned, 30.0),
        ));
    }
    let rows: Vec<(&str, Vec<(&str, f64)>)> =
        rows.iter().map(|(b, v)| (b.as_str(), v.clone())).collect();
    let s = summarise(&p, &trajectory(&rows), &[]);
    approx::assert_relative_eq!(s.min_clearance_m, at_rest + d, max_relative = 1e-12);
}

#[test]
fn stations_interpolate_linearly_and_bracket_the_petals() {
    let p = problem();
    let row = |t: f64, x: f64, dr: f64, a: f64| {
        vec![
            ("t_s", t),
            ("x_m", x),
            ("dr_m", dr),
            ("alpha_deg", a),
            ("on_rod", 1.0),
        ]
    };
    let rows = vec![
        ("petal1", row(0.0, 0.0, 0.0, 0.0)),
        ("petal1", row(1e-3, 2.0, 0.010, 20.0)),
        ("petal2", row(0.0, 0.0, 0.0, 0.0)),
        ("petal2", row(1e-3, 2.0, 0.030, 10.0)),
    ];
    let s = summarise(&p, &trajectory(&rows), &[0.5, 2.5]);
    let st = &s.stations[0];
    approx::assert_relative_eq!(st.dr_min_m, 0.0025, max_relative = 1e-12);
    approx::assert_relative_eq!(st.dr_max_m, 0.0075, max_relative = 1e-12);
    approx::assert_relative_eq!(st.alpha_min_deg, 2.5, max_relative = 1e-12);
    approx::assert_relative_eq!(st.alpha_max_deg, 5.0, max_relative = 1e-12);
    assert!(s.stations[1].dr_min_m.is_nan(), "beyond the run");
    assert!(s.min_clearance_m.is_nan(), "never off the rod");
    assert!(s.free_flight_first_t_s.is_nan(), "never in free flight");
    assert!(s.free_flight_last_t_s.is_nan());
    assert!(s.lift_off_first_t_s.is_nan(), "never off the rod");
}

#[test]
fn rod_disturbance_is_read_at_the_last_output() {
    let p = problem();
    let v = p.flow.velocity;
    let rod = |t: f64, vy: f64| {
        vec![
            ("t_s", t),
            ("vX_m_s", -10.0),
            ("vY_m_s", vy),
            ("vZ_m_s", 4.0),
            ("wy_rad_s", 5.0),
            ("wz_rad_s", 12.0),
        ]
    };
    let rows = vec![("rod", rod(2e-3, 3.0)), ("rod", rod(1e-3, 100.0))];
    let s = summarise(&p, &trajectory(&rows), &[]);
    assert_eq!(s.rod.transverse_speed(), 5.0);
    assert_eq!(s.rod.transverse_rate(), 13.0);
    approx::assert_relative_eq!(
        s.rod.jump_angle_rad,
        (5.0 / (v - 10.0)).atan(),
        max_relative = 1e-14
    );
}

#[test]
fn stations_give_the_rod_and_petal_crossing_points() {
    let p = problem();
    let v = p.flow.velocity;
    // Linear in time, so the interpolation is exact.
    let rod = |t: f64| {
        vec![
            ("t_s", t),
            ("x_m", v * t),
            ("Y_m", 1e-3 + 3.0 * t),
            ("Z_m", -2.0 * t),
        ]
    };
    let petal = |k: f64, t: f64| {
        vec![
            ("t_s", t),
            ("x_m", v * t),
            ("Y_m", 0.01 * k + 5.0 * t),
            ("Z_m", -0.01 * k + 7.0 * t),
        ]
    };
    // petal2 listed first: the crossing points still come in petal order.
    let rows = vec![
        ("petal2", petal(2.0, 0.0)),
        ("petal2", petal(2.0, 1e-3)),
        ("rod", rod(1e-3)),
        ("rod", rod(0.0)),
        ("petal1", petal(1.0, 0.0)),
        ("petal1", petal(1.0, 1e-3)),
    ];
    let t_at = 0.25e-3;
    let s = summarise(&p, &trajectory(&rows), &[v * t_at, 2.0 * v * 1e-3]);
    let st = &s.stations[0];
    approx::assert_relative_eq!(st.rod_y_m, 1e-3 + 3.0 * t_at, max_relative = 1e-12);
    approx::assert_relative_eq!(st.rod_z_m, -2.0 * t_at, max_relative = 1e-12);
    assert_eq!(st.petal_y_m.len(), 2);
    for (j, k) in [1.0, 2.0].into_iter().enumerate() {
        approx::assert_relative_eq!(st.petal_y_m[j], 0.01 * k + 5.0 * t_at, max_relative = 1e-12);
        approx::assert_relative_eq!(
            st.petal_z_m[j],
            -0.01 * k + 7.0 * t_at,
            max_relative = 1e-12
        );
    }
    let beyond = &s.stations[1];
    assert!(
        beyond.rod_y_m.is_nan() && beyond.rod_z_m.is_nan(),
        "beyond the run"
    );
    assert!(beyond.petal_y_m.iter().all(|y| y.is_nan()));
}

#[test]
fn rod_rates_are_turned_into_the_inertial_frame() {
    let p = problem();
    // The rod turned 90° about X̂... as ψ of its 3-1-3 angles about its own
    // z = Z: body x lies along +Y, so a body rate about x is one about Y.
    let rows = vec![(
        "rod",
        vec![("t_s", 1e-3), ("wx_rad_s", 2.0), ("psi_deg", 90.0)],
    )];
    let s = summarise(&p, &trajectory(&rows), &[]);
    approx::assert_relative_eq!(s.rod.angular_rate_rad_s[0], 2.0, max_relative = 1e-12);
    assert!(s.rod.angular_rate_rad_s[1].abs() < 1e-15);
}

#[test]
fn petal_events_give_first_and_last_over_the_petals() {
    let p = problem();
    let row = |t: f64, on_rod: f64| vec![("t_s", t), ("on_rod", on_rod)];
    // petal1: off the rod at 1 ms, free at 2 ms; petal2: off at 0.5 ms,
    // free at 3 ms; petal3 free from the start, never off the rod.
    let rows = vec![
        ("petal1", row(0.0, 1.0)),
        ("petal1", row(1e-3, 0.0)),
        ("petal1", row(2e-3, 0.0)),
        ("petal2", row(0.0, 1.0)),
        ("petal2", row(0.5e-3, 0.0)),
        ("petal2", row(3e-3, 0.0)),
        ("petal3", row(0.0, 1.0)),
        ("petal3", row(3e-3, 1.0)),
    ];
    let mut tr = trajectory(&rows);
    for i in [2, 5, 6, 7] {
        tr.regime[i] = "free_flight";
    }
    let s = summarise(&p, &tr, &[]);
    let lift: Vec<f64> = s.petals.iter().map(|e| e.lift_off_t_s).collect();
    let free: Vec<f64> = s.petals.iter().map(|e| e.free_flight_t_s).collect();
    assert_eq!(lift[..2], [1e-3, 0.5e-3]);
    assert!(lift[2].is_nan());
    assert_eq!(free, [2e-3, 3e-3, 0.0]);
    assert_eq!(s.lift_off_first_t_s, 0.5e-3);
    assert!(s.lift_off_last_t_s.is_nan(), "petal3 never left the rod");
    assert_eq!(s.free_flight_first_t_s, 0.0);
    assert_eq!(s.free_flight_last_t_s, 3e-3);
    assert_eq!(s.free_flight_last_x_m, p.flow.velocity * 3e-3);
    let last: Vec<(&str, f64)> = s.finals.iter().map(|f| (f.body.as_str(), f.t_s)).collect();
    assert_eq!(last, [("petal1", 2e-3), ("petal2", 3e-3), ("petal3", 3e-3)]);
}
