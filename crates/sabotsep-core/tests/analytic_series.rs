//! The analytical model's series (eq. 49 re-derived, model.md §10.4) against
//! a direct numerical integration of eq. 48 with eq. 47 substituted, and its
//! constants against independent quadratures (model.md §10.2).

mod analytic_common;

use analytic_common::hvp_009;
use sabotsep_core::analytic::{self, radial_series, AnalyticConstants, AnalyticError};
use sabotsep_core::integrate::{self, Atol, OdeSystem, Options, RhsError};
use sabotsep_core::models::ScoopGeometry;

/// r̈ = (F_y cos α + F_z sin α)/m with α = k (V t)², state (r, ṙ).
struct Eq48 {
    c: AnalyticConstants,
}

impl OdeSystem for Eq48 {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        let x = self.c.velocity * t;
        let a = self.c.alpha_rate * x * x;
        dydt[0] = y[1];
        dydt[1] = (self.c.force_radial * a.cos() + self.c.force_axial * a.sin()) / self.c.mass;
        Ok(())
    }
}

/// r at each station, integrating to the station itself (no dense output).
fn integrate_eq48(c: AnalyticConstants, xs: &[f64]) -> Vec<f64> {
    let tab = integrate::builtin("rkf78").unwrap();
    let opts = Options {
        rtol: 1e-12,
        atol: Atol::Scalar(1e-16),
        ..Options::default()
    };
    xs.iter()
        .map(|x| {
            let span = (0.0, x / c.velocity);
            let sol = integrate::solve(&mut Eq48 { c }, &tab, span, &[0.0, 0.0], &opts).unwrap();
            sol.y_at(sol.t.len() - 1)[0]
        })
        .collect()
}

#[test]
fn series_matches_direct_integration_of_eq_48_for_hvp_009() {
    let p = hvp_009("paper");
    let c = analytic::constants(&p).unwrap();
    let xs: Vec<f64> = (1..=40).map(|i| 0.15 * i as f64).collect();
    let sol = analytic::solve(&p, &xs).unwrap();
    let ode = integrate_eq48(c, &xs);
    let scale = sol.dr.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    for ((x, r), q) in xs.iter().zip(&sol.dr).zip(&ode) {
        assert!((r - q).abs() < 1e-9 * scale, "x = {x}: series {r}, ODE {q}");
    }
    assert!(sol.truncation_error < 1e-12 * scale);
}

#[test]
fn series_holds_at_large_angles_where_many_terms_are_needed() {
    // Ten times the moment: α reaches several radians; the cos/sin split
    // then matters at every order and the series needs many terms.
    let p = hvp_009("paper");
    let mut c = analytic::constants(&p).unwrap();
    c.alpha_rate *= 10.0;
    let xs: Vec<f64> = (1..=20).map(|i| 0.3 * i as f64).collect();
    let ode = integrate_eq48(c, &xs);
    let scale = ode.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let alpha_end = c.alpha_rate * 36.0;
    assert!(alpha_end > 3.0, "alpha reaches {alpha_end} rad");
    for (x, q) in xs.iter().zip(&ode) {
        let (r, bound, n) = radial_series(&c, *x).unwrap();
        assert!(
            (r - q).abs() < 1e-8 * scale,
            "x = {x}: series {r}, ODE {q}, {n} terms"
        );
        assert!(bound <= 1e-14 * scale);
    }
}

#[test]
fn small_x_limit_is_uniform_acceleration() {
    // α → 0: r = F_y t²/(2m) + F_z k x⁴/(12 m V²) + O(x⁶).
    let p = hvp_009("paper");
    let c = analytic::constants(&p).unwrap();
    let x = 1e-3;
    let (r, _, _) = radial_series(&c, x).unwrap();
    let v2 = c.velocity * c.velocity;
    let expected = c.force_radial * x * x / (2.0 * c.mass * v2)
        + c.force_axial * c.alpha_rate * x.powi(4) / (12.0 * c.mass * v2);
    assert!((r - expected).abs() < 1e-12 * r.abs());
}

/// Midpoint quadrature over one scoop segment of the outward moment about
/// the pivot of the gauge pressure g, dA = r dφ dr / sin θ.
fn scoop_moment_quadrature(
    theta: f64,
    r0: f64,
    r1: f64,
    z0: f64,
    phi_o: f64,
    g: f64,
    pivot: (f64, f64),
) -> (f64, f64, f64) {
    let (nr, nphi) = (400, 200);
    let (mut my, mut fy, mut fz) = (0.0, 0.0, 0.0);
    for i in 0..nr {
        let r = r0 + (i as f64 + 0.5) * (r1 - r0) / nr as f64;
        let z = z0 - (r - r0) / theta.tan();
        for j in 0..nphi {
            let phi = -phi_o + (j as f64 + 0.5) * 2.0 * phi_o / nphi as f64;
            let da = r * (2.0 * phi_o / nphi as f64) * ((r1 - r0) / nr as f64) / theta.sin();
            // Force −g n̂ dA with n̂ = (cos θ sin φ, cos θ cos φ, sin θ).
            let (f_y, f_z) = (-g * theta.cos() * phi.cos() * da, -g * theta.sin() * da);
            let (y, zz) = (r * phi.cos() - pivot.0, z - pivot.1);
            // Outward = about −x: −(y F_z − z F_y).
            my += -(y * f_z - zz * f_y);
            fy += f_y;
            fz += f_z;
        }
    }
    (my, fy, fz)
}

#[test]
fn scoop_moment_and_forces_match_direct_quadrature() {
    let p = hvp_009("paper");
    let c = analytic::constants(&p).unwrap();
    let g = c.pressures.p0 - c.pressures.p_ref;
    let (mut m, mut fy, mut fz) = (0.0, 0.0, 0.0);
    for s in &p.scoop {
        let q = scoop_moment_quadrature(
            s.theta,
            s.r0,
            s.r1,
            s.z0,
            p.geometry.half_angle,
            g,
            (c.pivot.y, c.pivot.z),
        );
        m += q.0;
        fy += q.1;
        fz += q.2;
    }
    assert!(
        (c.moment_scoop - m).abs() < 1e-5 * m.abs(),
        "{} vs {m}",
        c.moment_scoop
    );
    assert!((c.force_radial_scoop - fy).abs() < 1e-5 * fy.abs());
    assert!((c.force_axial - fz).abs() < 1e-5 * fz.abs());
}

#[test]
fn single_cone_constants_match_eq_46_re_derived() {
    // One cone θf on [r_i, r_o] (the original code's scoop): eq. 46 as
    // re-derived in model.md §10.3, written out term by term.
    let mut spec = analytic_common::hvp_009_spec("paper");
    spec.models.scoop_geometry = Some(ScoopGeometry::SingleCone);
    let p = sabotsep_core::sim::Problem::from_spec(&spec).unwrap();
    let c = analytic::constants(&p).unwrap();
    let s = p.scoop[0];
    let (ri, ro, tf) = (s.r0, s.r1, s.theta);
    let phi = p.geometry.half_angle;
    let li = p.geometry.underside.z1 - p.geometry.underside.z0;
    let g0 = c.pressures.p0 - c.pressures.p_ref;
    let g2 = c.pressures.p2 - c.pressures.p_ref;
    let fyf = -2.0 * g0 * phi.sin() * (ro * ro - ri * ri) / 2.0 / tf.tan();
    let fzf = -2.0 * g0 * phi * (ro * ro - ri * ri) / 2.0;
    let m_scoop = 2.0 * g0 * phi.sin() / tf.sin().powi(2) * (ro.powi(3) - ri.powi(3)) / 3.0
        + (ri / tf.tan() + li) * fyf
        + ri * fzf;
    let m_under = g2 * phi.sin() * ri * li * li;
    let m_sides: f64 = p
        .interaction_surfaces
        .side_faces
        .iter()
        .map(|f| f.face)
        .map(|f| 2.0 * g2 * phi.sin() * f.area * (f.z + li))
        .sum();
    let a_s: f64 = p
        .interaction_surfaces
        .side_faces
        .iter()
        .map(|f| f.face.area)
        .sum();
    let f_radial =
        2.0 * phi.sin() * ((ri * li + a_s) * g2 - g0 * (ro * ro - ri * ri) / 2.0 / tf.tan());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-30);
    assert!(
        close(c.moment_scoop, m_scoop),
        "{} vs {m_scoop}",
        c.moment_scoop
    );
    assert!(close(c.moment_underside, m_under));
    assert!(close(c.moment_side_faces, m_sides));
    assert!(close(c.force_radial, f_radial));
    assert!(close(c.force_axial, fzf));
    let d = p.geometry.cg - c.pivot;
    let i = p.geometry.mass_properties.ixx + p.geometry.mass_properties.mass * d.norm_squared();
    assert!(close(c.inertia, i));
}

#[test]
fn bad_input_is_named() {
    let p = hvp_009("paper");
    match analytic::solve(&p, &[0.1, f64::NAN]) {
        Err(AnalyticError::Station { index: 1, value }) => assert!(value.is_nan()),
        other => panic!("expected a station error, got {other:?}"),
    }
    match analytic::solve(&p, &[0.1, -1.0]) {
        Err(AnalyticError::Station { index: 1, value }) => assert_eq!(value, -1.0),
        other => panic!("expected a station error, got {other:?}"),
    }
    let mut spec = analytic_common::hvp_009_spec("paper");
    spec.initial.pitch_rate = 2.0;
    let err = analytic::solve_spec(&spec, &[0.1]).unwrap_err();
    assert_eq!(err, AnalyticError::PitchRate(2.0));
    assert!(err.to_string().contains("initial.pitch_rate = 2"));
    let mut v = serde_json::to_value(analytic_common::hvp_009_json("paper")).unwrap();
    v["models"]["interaction"] = "other".into();
    let err = sabotsep_core::sim::Problem::from_json(&v.to_string()).unwrap_err();
    assert!(
        err.to_string()
            .contains(r#"models.interaction = "other": expected one of "paper", "analytic""#),
        "{err}"
    );
}

#[test]
fn hvp_009_numbers() {
    let p = hvp_009("paper");
    let c = analytic::constants(&p).unwrap();
    // P0/p∞ at M∞ = 7.616 (Rayleigh pitot formula, eq. 44): 75.1; ν = 90° gives M2 = 6.82.
    let ratio = c.pressures.p0 / c.pressures.p_ref;
    assert!((ratio - 75.1).abs() < 0.1, "P0/p∞ = {ratio}");
    assert!(
        (c.pressures.mach2 - 6.83).abs() < 0.05,
        "M2 = {}",
        c.pressures.mach2
    );
    println!("{c:#?}");
}
