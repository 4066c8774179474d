//! Underside pressure model (model.md §6.3) against independent
//! constructions: vector geometry for eq. 10, quadrature for the integrals,
//! the gas relations composed by hand for the base level, and the limits of
//! the choking judgement.

use proptest::prelude::*;
use sabotsep_core::aero::pitch::Pitch;
use sabotsep_core::aero::underside::*;
use sabotsep_core::gas;
use std::f64::consts::PI;

const G: f64 = 1.4;

type V2 = (f64, f64);

fn sub(a: V2, b: V2) -> V2 {
    (a.0 - b.0, a.1 - b.1)
}
fn dot(a: V2, b: V2) -> f64 {
    a.0 * b.0 + a.1 * b.1
}
fn cross(a: V2, b: V2) -> f64 {
    a.0 * b.1 - a.1 * b.0
}
/// Intersection of lines p + t d and q + u e: returns t.
fn meet(p: V2, d: V2, q: V2, e: V2) -> f64 {
    cross(sub(q, p), e) / cross(d, e)
}
fn rotate(v: V2, angle: f64) -> V2 {
    let (s, c) = angle.sin_cos();
    (c * v.0 - s * v.1, s * v.0 + c * v.1)
}

/// Figure 4 built with vectors in the meridional plane: u axial (aft
/// positive), y radial from the rod surface. The petal at rest has its
/// underside along +u at height δ and its scoop face with normal
/// n = cos θf ŷ − sin θf û (model.md §1.2 with u = −z); pitching the front
/// out by α rotates both by −α about the corner.
fn pulse_by_construction(delta: f64, tf: f64, alpha: f64, mu: f64) -> Option<(f64, f64)> {
    let corner = (0.0, delta);
    let underside = rotate((1.0, 0.0), -alpha);
    let normal = rotate((-tf.sin(), tf.cos()), -alpha);
    // The scoop runs outward from the corner along o = n turned by −90°;
    // its extension past the corner is −o. It must head for the rod.
    let scoop = (-normal.1, normal.0);
    if scoop.1 >= 0.0 {
        return None;
    }
    let t = meet(corner, scoop, (0.0, 0.0), (1.0, 0.0));
    let pb = (corner.0 + t * scoop.0, corner.1 + t * scoop.1);
    let s_b = dot(sub(pb, corner), underside);
    // Mach wave from P_b, aft and up at μ to the rod axis.
    let wave = (mu.cos(), mu.sin());
    let k = meet(pb, wave, corner, underside);
    if k <= 0.0 {
        return None;
    }
    let pe = (pb.0 + k * wave.0, pb.1 + k * wave.1);
    let s_e = dot(sub(pe, corner), underside);
    Some((s_b, s_e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn eq10_matches_vector_construction(
        delta in 1e-4f64..0.05,
        tf in 0.1f64..3.0,
        alpha in -0.3f64..0.6,
        mu in 0.1f64..1.4,
    ) {
        let closed = pulse_location(delta, tf, alpha, mu).unwrap();
        let built = pulse_by_construction(delta, tf, alpha, mu);
        match (closed, built) {
            (Some(span), Some((sb, se))) if se > sb => {
                let scale = delta * (1.0 + sb.abs() / delta + se.abs() / delta);
                prop_assert!((span.start - sb).abs() < 1e-9 * scale, "S_b {} vs {}", span.start, sb);
                prop_assert!((span.end - se).abs() < 1e-9 * scale, "S_e {} vs {}", span.end, se);
                // The lead's form: S_e = (u_b + δ cot μ)/(cos α + sin α cot μ).
                let u_b = -delta / (tf - alpha).tan();
                let cot = 1.0 / mu.tan();
                let lead = (u_b + delta * cot) / (alpha.cos() + alpha.sin() * cot);
                prop_assert!((span.end - lead).abs() < 1e-9 * scale);
            }
            (None, Some((sb, se))) => prop_assert!(se <= sb + 1e-12 * delta, "missed pulse {} {}", sb, se),
            (None, None) => {}
            (c, b) => prop_assert!(false, "closed {:?} vs construction {:?}", c, b),
        }
    }
}

#[test]
fn printed_denominator_is_wrong_unless_alpha_is_45_degrees() {
    // As printed (sin α cot μ + sin α) eq. 10 disagrees with the geometry;
    // at α = 0 it even divides by zero while the construction is finite.
    let (delta, tf, alpha, mu) = (0.01, 1.9, 0.1, 0.4);
    let span = pulse_location(delta, tf, alpha, mu).unwrap().unwrap();
    let (sa, ca, cot) = (alpha.sin(), alpha.cos(), 1.0 / mu.tan());
    let k = delta * tf.sin() / (tf - alpha).sin();
    let printed = span.start + k * (ca * cot - sa) / (sa * cot + sa);
    let built = pulse_by_construction(delta, tf, alpha, mu).unwrap().1;
    assert!((span.end - built).abs() < 1e-12);
    assert!((printed - built).abs() > 1e-3);
}

#[test]
fn flat_face_at_rest_puts_the_pulse_at_delta_cot_mu() {
    // θf = 90°, α = 0: P_b right under the corner; S_e = δ cot μ.
    let span = pulse_location(0.01, PI / 2.0, 0.0, 0.3).unwrap().unwrap();
    assert!(span.start.abs() < 1e-15);
    assert!((span.end - 0.01 / 0.3f64.tan()).abs() < 1e-15);
}

#[test]
fn base_level_is_prandtl_meyer_from_a_sonic_corner() {
    let p0 = 2.0e6;
    for tf in [PI / 2.0, 160f64.to_radians(), 2.0] {
        let b = base_level(p0, tf, G, 7.6, ExpansionLimit::Strict).unwrap();
        assert!(!b.capped);
        assert!((gas::prandtl_meyer(b.mach, G).unwrap() - (PI - tf)).abs() < 1e-12);
        // Eq. 45 route: P2 = p*/(p*/P2), p* = p0'·(2/(γ+1))^(γ/(γ−1)).
        let p_star = p0 * (2.0 / (G + 1.0)).powf(G / (G - 1.0));
        let eq45 = ((1.0 + 0.2 * b.mach * b.mach) / 1.2).powf(3.5);
        assert!((b.pressure / (p_star / eq45) - 1.0).abs() < 1e-12);
    }
    // No turning (θf = π): the underside is at the sonic pressure.
    let b = base_level(p0, PI, G, 7.6, ExpansionLimit::Strict).unwrap();
    assert!((b.mach - 1.0).abs() < 1e-12);
    assert!((b.pressure / (p0 * gas::sonic_ratios(G).unwrap().pressure) - 1.0).abs() < 1e-12);
}

#[test]
fn turning_beyond_nu_max_is_an_error_or_a_documented_cap() {
    // θf = 10° asks for a 170° turn; ν_max(1.4) = 130.45°.
    let tf = 10f64.to_radians();
    match base_level(1e6, tf, G, 7.6, ExpansionLimit::Strict) {
        Err(UndersideError::TurningBeyondMax { turning, nu_max }) => {
            assert!((turning - (PI - tf)).abs() < 1e-15);
            assert!((nu_max.to_degrees() - 130.454).abs() < 1e-3);
        }
        other => panic!("expected TurningBeyondMax, got {other:?}"),
    }
    let b = base_level(1e6, tf, G, 7.6, ExpansionLimit::CapAtFreestreamMach).unwrap();
    assert!(b.capped && b.mach == 7.6);
    assert!((b.pressure - 1e6 / gas::stagnation_pressure_ratio(7.6, G).unwrap()).abs() < 1e-9);
    let c = base_level(1e6, tf, G, 7.6, ExpansionLimit::CapMach(4.0)).unwrap();
    assert!(c.capped && c.mach == 4.0 && c.pressure > b.pressure);
    // The cap is continuous: just below the cap's turning, the uncapped answer.
    let nu4 = gas::prandtl_meyer(4.0, G).unwrap();
    let d = base_level(1e6, PI - nu4 + 1e-9, G, 7.6, ExpansionLimit::CapMach(4.0)).unwrap();
    assert!(!d.capped && (d.mach - 4.0).abs() < 1e-6);
}

fn inputs() -> UndersideInputs {
    UndersideInputs {
        freestream_mach: 7.6,
        gamma: G,
        scoop_stagnation_pressure: 3.8e6,
        theta_f_inner: 160f64.to_radians(),
        corner_height: 0.003,
        pitch: Pitch::new(0.05),
        length: 0.08,
        inlet_gap: 0.003,
        exit_gap: 0.004,
    }
}

#[test]
fn pulse_peak_is_zukoski_plateau_scaled_by_factor() {
    let inp = inputs();
    let sol = UndersideModel::default().solve(&inp).unwrap();
    assert_eq!(sol.regime, UndersideRegime::Supersonic);
    let base = sol.base.unwrap();
    let span = sol.pulse.unwrap();
    // Zukoski: p_plateau = p1 (1 + M1/2), M1 the underside Mach.
    let want_peak = base.pressure * (1.0 + 0.5 * base.mach);
    assert!((sol.pressure.pressure_at(span.peak_at()) / want_peak - 1.0).abs() < 1e-12);
    assert_eq!(sol.pressure.pressure_at(span.start - 1e-9), base.pressure);
    assert_eq!(sol.pressure.pressure_at(span.end + 1e-9), base.pressure);
    // μ of the underside Mach places the pulse.
    let mu = (1.0 / base.mach).asin();
    let expect = pulse_location(inp.corner_height, inp.theta_f_inner, 0.05, mu)
        .unwrap()
        .unwrap();
    assert_eq!(span, expect);
    for factor in [0.0, 0.5, 2.0] {
        let model = UndersideModel {
            pulse_factor: factor,
            ..UndersideModel::default()
        };
        let s = model.solve(&inp).unwrap();
        let excess = s.pressure.pressure_at(span.peak_at()) - base.pressure;
        let want = factor * 0.5 * base.mach * base.pressure;
        assert!((excess - want).abs() < 1e-9 * base.pressure);
    }
}

#[test]
fn choking_limits() {
    let inp = inputs();
    let model = UndersideModel::default();
    let p0 = inp.scoop_stagnation_pressure;
    let p_star = p0 * gas::sonic_ratios(G).unwrap().pressure;
    let choked_at = |ratio: f64| {
        let s = model
            .solve(&UndersideInputs {
                exit_gap: inp.inlet_gap * ratio,
                ..inp
            })
            .unwrap();
        assert_eq!(s.regime, UndersideRegime::Choked);
        assert!(matches!(s.pressure, UndersidePressure::Uniform { .. }));
        s.pressure.pressure_at(0.0)
    };
    // Exit just narrower than the inlet: the channel is barely subsonic, p → p*.
    let near = choked_at(1.0 - 1e-10);
    assert!((near / p_star - 1.0).abs() < 1e-4, "{near} vs p* {p_star}");
    // Exit nearly shut: the channel is at rest, p → p0'.
    assert!((choked_at(1e-6) / p0 - 1.0).abs() < 1e-6);
    // In between: monotone, narrower exit means higher pressure.
    let ps: Vec<f64> = [0.9, 0.7, 0.5, 0.3].iter().map(|&r| choked_at(r)).collect();
    assert!(ps.windows(2).all(|w| w[0] < w[1]), "{ps:?}");
    // Direct check at one point: A/A* = 2 → subsonic M = 0.30590 (NACA 1135 table).
    let (m, _) = choked_pressure(p0, 2.0, 1.0, G).unwrap();
    assert!((m - 0.30590).abs() < 5e-5, "{m}");
    // At equal gaps the channel is not choked; the documented jump at the
    // boundary is from p* (choked side) down to the expanded base level.
    let open = model
        .solve(&UndersideInputs {
            exit_gap: inp.inlet_gap,
            ..inp
        })
        .unwrap();
    assert_eq!(open.regime, UndersideRegime::Supersonic);
    assert!(open.base.unwrap().pressure < near);
    // `Never` keeps the supersonic model whatever the gaps.
    let never = UndersideModel {
        choking: ChokingJudgement::Never,
        ..model
    };
    let s = never
        .solve(&UndersideInputs {
            exit_gap: inp.inlet_gap * 0.5,
            ..inp
        })
        .unwrap();
    assert_eq!(s.regime, UndersideRegime::Supersonic);
}

/// Composite trapezoid on a fine grid (kinks cost O(h²)).
fn trapezoid(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| f(a + i as f64 * h)).sum();
    h * (0.5 * (f(a) + f(b)) + inner)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn integrals_match_quadrature(
        start in -0.05f64..0.05,
        width in 1e-3f64..0.1,
        base in 1e2f64..1e5,
        rise in 0.0f64..5.0,
        s0 in -0.1f64..0.15,
        s1 in -0.1f64..0.15,
    ) {
        let p = UndersidePressure::Triangular { base, peak: base * (1.0 + rise), start, end: start + width };
        let n = 40_000;
        let q0 = trapezoid(|s| p.pressure_at(s), s0, s1, n);
        let q1 = trapezoid(|s| p.pressure_at(s) * s, s0, s1, n);
        let scale = base * (1.0 + rise) * 0.25;
        prop_assert!((p.integral(s0, s1) - q0).abs() < 1e-6 * scale, "{} vs {}", p.integral(s0, s1), q0);
        prop_assert!((p.first_moment(s0, s1) - q1).abs() < 1e-6 * scale * 0.15);
        // Orientation and additivity.
        prop_assert!((p.integral(s1, s0) + p.integral(s0, s1)).abs() < 1e-12 * scale);
        let mid = 0.5 * (s0 + s1);
        prop_assert!((p.integral(s0, mid) + p.integral(mid, s1) - p.integral(s0, s1)).abs() < 1e-9 * scale);
    }
}

#[test]
fn uniform_integrals_are_exact() {
    let p = UndersidePressure::Uniform { pressure: 7.0 };
    assert!((p.integral(1.0, 3.0) - 14.0).abs() < 1e-14);
    assert!((p.first_moment(1.0, 3.0) - 28.0).abs() < 1e-14);
}

#[test]
fn bad_inputs_name_the_quantity_and_value() {
    let inp = inputs();
    let err = |i: UndersideInputs| UndersideModel::default().solve(&i).unwrap_err().to_string();
    let e = err(UndersideInputs {
        exit_gap: -1.0,
        ..inp
    });
    assert!(e.contains("exit gap") && e.contains("-1"), "{e}");
    let e = err(UndersideInputs {
        theta_f_inner: 4.0,
        ..inp
    });
    assert!(e.contains("theta_f") && e.contains('4'), "{e}");
    let e = err(UndersideInputs { gamma: 0.9, ..inp });
    assert!(e.contains("gamma") && e.contains("0.9"), "{e}");
    let e = err(UndersideInputs {
        scoop_stagnation_pressure: f64::NAN,
        ..inp
    });
    assert!(
        e.contains("stagnation pressure") && e.contains("NaN"),
        "{e}"
    );
}
