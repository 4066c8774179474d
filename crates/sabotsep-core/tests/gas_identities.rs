//! Gas relations against identities, limits, independent formulations and
//! numerical quadrature (model.md §2).

use proptest::prelude::*;
use sabotsep_core::gas::*;
use std::f64::consts::FRAC_PI_2;

const G: f64 = 1.4;

/// θ(β) solved for β by bisection on one monotone side of β_max: a second
/// formulation of the oblique shock, independent of the cubic.
fn beta_by_bisection(mach: f64, theta: f64, gamma: f64, weak: bool) -> f64 {
    let mu = (1.0 / mach).asin();
    let bmax = max_deflection(mach, gamma).unwrap().beta;
    let (mut lo, mut hi) = if weak { (mu, bmax) } else { (bmax, FRAC_PI_2) };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let t = deflection_from_wave_angle(mach, mid, gamma).unwrap();
        // θ rises on the weak side and falls on the strong side.
        if (t < theta) == weak {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn normal_shock_is_identity_at_mach_one() {
    // The cautionary bug: (γ+1)M²/((γ−1)M² + 2) must give ρ2/ρ1 = 1 at M = 1.
    for g in [1.1, 1.4, 5.0 / 3.0] {
        let s = normal_shock(1.0, g).unwrap();
        for (v, what) in [
            (s.mach2, "M2"),
            (s.p2_p1, "p2/p1"),
            (s.rho2_rho1, "rho2/rho1"),
            (s.t2_t1, "T2/T1"),
            (s.p02_p01, "p02/p01"),
        ] {
            assert!((v - 1.0).abs() < 1e-14, "{what} at M=1, gamma={g}: {v}");
        }
    }
}

#[test]
fn inverses_at_the_sonic_point() {
    assert!((mach_from_prandtl_meyer(0.0, G).unwrap() - 1.0).abs() < 1e-12);
    for branch in [FlowBranch::Subsonic, FlowBranch::Supersonic] {
        let m = mach_from_area_ratio(1.0, G, branch).unwrap();
        assert!((m - 1.0).abs() < 1e-7, "{branch:?}: {m}");
    }
    // Near ν_max the Mach number grows without bound but stays finite.
    let nu_max = prandtl_meyer_max(G).unwrap();
    let m = mach_from_prandtl_meyer(nu_max * (1.0 - 1e-9), G).unwrap();
    assert!(m.is_finite() && m > 1e3, "{m}");
    assert!((prandtl_meyer(m, G).unwrap() / (nu_max * (1.0 - 1e-9)) - 1.0).abs() < 1e-12);
}

#[test]
fn normal_shock_strong_limit() {
    // M → ∞: ρ2/ρ1 → (γ+1)/(γ−1), M2 → √((γ−1)/(2γ)).
    let s = normal_shock(1e5, G).unwrap();
    assert!((s.rho2_rho1 - 6.0).abs() < 1e-8);
    assert!((s.mach2 - (0.4f64 / 2.8).sqrt()).abs() < 1e-8);
}

#[test]
fn pitot_equals_shock_then_isentropic_compression() {
    // p02/p1 = (p2/p1)·(p02/p2), the latter isentropic at the downstream Mach.
    for m in [1.0, 1.3, 2.0, 4.5, 7.6, 20.0] {
        let s = normal_shock(m, G).unwrap();
        let composed = s.p2_p1 * stagnation_pressure_ratio(s.mach2, G).unwrap();
        let rayleigh = pitot_pressure_ratio(m, G).unwrap();
        assert!(
            (rayleigh / composed - 1.0).abs() < 1e-12,
            "M={m}: {rayleigh} vs {composed}"
        );
        // and p02/p01 = (p02/p1)/(p01/p1)
        let loss = rayleigh / stagnation_pressure_ratio(m, G).unwrap();
        assert!((loss / s.p02_p01 - 1.0).abs() < 1e-12);
    }
}

#[test]
fn eq45_is_sonic_over_static() {
    // Eq. 45: p*/P2 = [(1 + (γ−1)/2 M²)/(1 + (γ−1)/2)]^(γ/(γ−1)), written out here.
    for m in [1.0, 1.7, 3.0, 6.9] {
        let g = G;
        let printed =
            ((1.0 + 0.5 * (g - 1.0) * m * m) / (1.0 + 0.5 * (g - 1.0))).powf(g / (g - 1.0));
        let ours = sonic_to_static_pressure_ratio(m, g).unwrap();
        assert!((printed / ours - 1.0).abs() < 1e-13);
    }
}

#[test]
fn oblique_reduces_to_normal_at_90_degrees() {
    for m in [1.2, 2.0, 5.0] {
        assert!(deflection_from_wave_angle(m, FRAC_PI_2, G).unwrap().abs() < 1e-15);
        let o = oblique_shock(m, 0.0, G, ShockBranch::Strong).unwrap();
        let n = normal_shock(m, G).unwrap();
        assert!((o.beta - FRAC_PI_2).abs() < 1e-7, "M={m}: beta={}", o.beta);
        assert!((o.jump.p2_p1 / n.p2_p1 - 1.0).abs() < 1e-12);
        assert!((o.jump.mach2 / n.mach2 - 1.0).abs() < 1e-12);
    }
}

#[test]
fn weak_shock_tends_to_mach_wave() {
    for m in [1.1, 2.0, 8.0] {
        let mu = mach_angle(m, G).unwrap();
        let mut previous = f64::INFINITY;
        for th in [1e-2, 1e-3, 1e-4, 1e-5] {
            let b = oblique_shock(m, th, G, ShockBranch::Weak).unwrap().beta;
            let gap = b - mu;
            assert!(gap > -1e-7 && gap < previous, "M={m}, th={th}: gap {gap}");
            previous = gap;
        }
        assert!(
            previous < 1e-4,
            "M={m}: beta - mu = {previous} at th = 1e-5"
        );
        let w0 = oblique_shock(m, 0.0, G, ShockBranch::Weak).unwrap();
        assert!((w0.beta - mu).abs() < 1e-7);
        // Unit normal Mach: no jump at all (the cautionary precedence bug gave 1.6).
        assert!(
            (w0.jump.rho2_rho1 - 1.0).abs() < 1e-6,
            "{}",
            w0.jump.rho2_rho1
        );
        assert!((w0.jump.p2_p1 - 1.0).abs() < 1e-6);
    }
}

#[test]
fn weak_and_strong_meet_at_max_deflection() {
    for m in [1.3, 2.0, 3.0, 7.6] {
        let d = max_deflection(m, G).unwrap();
        let th = d.deflection * (1.0 - 1e-12);
        let w = oblique_shock(m, th, G, ShockBranch::Weak).unwrap().beta;
        let s = oblique_shock(m, th, G, ShockBranch::Strong).unwrap().beta;
        assert!(w <= s && s - w < 1e-4, "M={m}: weak {w}, strong {s}");
        assert!((w - d.beta).abs() < 1e-4 && (s - d.beta).abs() < 1e-4);
    }
}

#[test]
fn max_deflection_is_the_maximum_of_theta_beta() {
    // Independent: scan θ(β) on a fine grid.
    for m in [1.5, 2.5, 6.0] {
        let d = max_deflection(m, G).unwrap();
        let mu = (1.0 / m).asin();
        let n = 20_000;
        let best = (0..=n)
            .map(|i| mu + (FRAC_PI_2 - mu) * i as f64 / n as f64)
            .map(|b| deflection_from_wave_angle(m, b, G).unwrap())
            .fold(0.0, f64::max);
        assert!(best <= d.deflection + 1e-14);
        assert!(
            d.deflection - best < 1e-8,
            "M={m}: {} vs grid {best}",
            d.deflection
        );
    }
}

#[test]
fn detachment_is_a_distinct_error() {
    let d = max_deflection(2.0, G).unwrap();
    match oblique_shock(2.0, 0.5, G, ShockBranch::Weak) {
        Err(GasError::Detached {
            mach,
            deflection,
            max_deflection,
        }) => {
            assert_eq!(mach, 2.0);
            assert_eq!(deflection, 0.5);
            assert_eq!(max_deflection, d.deflection);
        }
        other => panic!("expected Detached, got {other:?}"),
    }
}

#[test]
fn invalid_input_is_a_typed_error_naming_the_value() {
    assert_eq!(
        normal_shock(0.8, G),
        Err(GasError::SubsonicMach { mach: 0.8 })
    );
    assert_eq!(
        prandtl_meyer(2.0, 1.0),
        Err(GasError::InvalidGamma { gamma: 1.0 })
    );
    assert_eq!(
        oblique_shock(2.0, -0.1, G, ShockBranch::Weak),
        Err(GasError::InvalidDeflection { deflection: -0.1 })
    );
    assert!(matches!(
        mach_from_prandtl_meyer(3.0, G),
        Err(GasError::PrandtlMeyerOutOfRange { nu, .. }) if nu == 3.0
    ));
    assert!(matches!(
        mach_from_prandtl_meyer(-0.1, G),
        Err(GasError::PrandtlMeyerOutOfRange { .. })
    ));
    assert_eq!(
        area_ratio(f64::NAN, G)
            .map_err(|e| e.to_string())
            .unwrap_err(),
        "Mach number NaN is invalid: expected a finite value >= 0"
    );
    assert!(matches!(
        mach_from_area_ratio(0.5, G, FlowBranch::Subsonic),
        Err(GasError::InvalidAreaRatio { area_ratio }) if area_ratio == 0.5
    ));
    let msg = pitot_pressure_ratio(0.5, G).unwrap_err().to_string();
    assert!(msg.contains("0.5") && msg.contains("supersonic"), "{msg}");
}

/// Composite Simpson rule on [a, b] with n (even) panels.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn prandtl_meyer_matches_its_defining_integral() {
    // ν(M) = ∫₁^M √(m²−1)/(1 + (γ−1)/2 m²) dm/m. Substitute m = cosh u to
    // remove the square-root singularity at m = 1.
    for g in [1.2, 1.4, 5.0 / 3.0] {
        for m in [1.05_f64, 2.0, 4.0, 9.0] {
            let integrand = |u: f64| {
                let c = u.cosh();
                let s = u.sinh();
                s * s / (c * (1.0 + 0.5 * (g - 1.0) * c * c))
            };
            let quad = simpson(integrand, 0.0, m.acosh(), 2000);
            let nu = prandtl_meyer(m, g).unwrap();
            assert!((quad - nu).abs() < 1e-10, "g={g}, M={m}: {quad} vs {nu}");
        }
    }
}

#[test]
fn oblique_density_ratio_obeys_continuity() {
    // Mass across the shock: ρ2/ρ1 = tan β / tan(β − θ).
    for (m, th) in [(2.0, 0.2), (3.0, 0.349), (7.6, 0.5), (1.5, 0.1)] {
        for branch in [ShockBranch::Weak, ShockBranch::Strong] {
            let o = oblique_shock(m, th, G, branch).unwrap();
            let cont = o.beta.tan() / (o.beta - th).tan();
            assert!((o.jump.rho2_rho1 / cont - 1.0).abs() < 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn cubic_matches_bisection(m in 1.05f64..20.0, frac in 0.0f64..0.999, g in 1.05f64..1.7) {
        let th = frac * max_deflection(m, g).unwrap().deflection;
        for (branch, weak) in [(ShockBranch::Weak, true), (ShockBranch::Strong, false)] {
            let b = oblique_shock(m, th, g, branch).unwrap().beta;
            let reference = beta_by_bisection(m, th, g, weak);
            prop_assert!((b - reference).abs() < 1e-6, "M={} th={} {:?}: {} vs {}", m, th, branch, b, reference);
            // and the β found really turns the flow by θ
            let back = deflection_from_wave_angle(m, b, g).unwrap();
            prop_assert!((back - th).abs() < 1e-9);
        }
    }

    #[test]
    fn lean_shock_route_matches_bisection(m in 1.05f64..20.0, frac in 0.0f64..0.999, g in 1.05f64..1.7) {
        // The per-stage route (p2/p1 and the turned stream's stagnation
        // pressure) against β found by bisection and the textbook jump, pitot
        // and isentropic relations written out here with powf (NACA 1135 eqs.
        // 44, 128, 132).
        let stream = ShockStream::new(m, g).unwrap();
        let th = frac * stream.max.deflection;
        let (p2_p1, p0_p1) = stream.pressure_and_stagnation(Turn::new(th), ShockBranch::Weak).unwrap();
        let b = beta_by_bisection(m, th, g, true);
        let mn2 = (m * b.sin()).powi(2);
        let p_ref = (2.0 * g * mn2 - (g - 1.0)) / (g + 1.0);
        let m2n_ref = (((g - 1.0) * mn2 + 2.0) / (2.0 * g * mn2 - (g - 1.0))).sqrt();
        let m2 = (m2n_ref / (b - th).sin()).powi(2);
        let p0_p2 = if m2 > 1.0 {
            (0.5 * (g + 1.0) * m2).powf(g / (g - 1.0))
                * ((g + 1.0) / (2.0 * g * m2 - (g - 1.0))).powf(1.0 / (g - 1.0))
        } else {
            (1.0 + 0.5 * (g - 1.0) * m2).powf(g / (g - 1.0))
        };
        prop_assert!((p2_p1 / p_ref - 1.0).abs() < 1e-6, "{} vs {}", p2_p1, p_ref);
        prop_assert!((p0_p1 / (p_ref * p0_p2) - 1.0).abs() < 1e-5, "{} vs {}", p0_p1, p_ref * p0_p2);
        // and it is the full route's jump, with the crate's own pitot ratio
        let full = stream.shock(th, ShockBranch::Weak).unwrap().jump;
        prop_assert!((full.p2_p1 - p2_p1).abs() <= 1e-13 * p2_p1);
        let p0_full = full.p2_p1 * if full.mach2 > 1.0 {
            pitot_pressure_ratio(full.mach2, g).unwrap()
        } else {
            stagnation_pressure_ratio(full.mach2, g).unwrap()
        };
        // The two take M2 by different formulas (continuity against
        // sin(β − θ) by square roots), so they feel the error of sin²β
        // differently. Near θ = 0 the weak root meets the Mach wave's double
        // root and sin²β itself is ill-conditioned (1e-8 at θ = 3e-6 rad, in
        // both routes alike); away from it a scan of 4e5 points found 2.5e-12.
        if frac >= 0.05 {
            prop_assert!((p0_full - p0_p1).abs() <= 1e-11 * p0_p1, "{} vs {}", p0_full, p0_p1);
        }
    }

    #[test]
    fn pitot_matches_powf_for_any_gamma(m in 1.0f64..30.0, pick in 0usize..5) {
        // Gases whose exponents are multiples of ½ (γ = 1.4, 5/3, 1.2) and
        // others, against eq. 44 written as its two powers.
        let g = [1.4, 5.0 / 3.0, 1.2, 1.3, 1.37][pick];
        let m2 = m * m;
        let reference = (0.5 * (g + 1.0) * m2).powf(g / (g - 1.0))
            * ((g + 1.0) / (2.0 * g * m2 - (g - 1.0))).powf(1.0 / (g - 1.0));
        let got = pitot_pressure_ratio(m, g).unwrap();
        prop_assert!((got / reference - 1.0).abs() < 1e-13, "g={} M={}: {} vs {}", g, m, got, reference);
    }

    #[test]
    fn prandtl_meyer_round_trip(m in 1.0f64..50.0, g in 1.05f64..1.7) {
        let nu = prandtl_meyer(m, g).unwrap();
        let back = mach_from_prandtl_meyer(nu, g).unwrap();
        prop_assert!((back - m).abs() <= 1e-9 * m, "M={} back={}", m, back);
    }

    #[test]
    fn area_ratio_round_trip(m in 0.01f64..20.0, g in 1.05f64..1.7) {
        let r = area_ratio(m, g).unwrap();
        let branch = if m < 1.0 { FlowBranch::Subsonic } else { FlowBranch::Supersonic };
        let back = mach_from_area_ratio(r, g, branch).unwrap();
        // A/A* is flat at M = 1: the round trip is only √ε-conditioned there.
        prop_assert!((back - m).abs() < 1e-7 + 1e-10 * m, "M={} back={}", m, back);
    }

    #[test]
    fn shock_loses_stagnation_pressure(m in 1.0f64..30.0, g in 1.05f64..1.7) {
        let s = normal_shock(m, g).unwrap();
        prop_assert!(s.p02_p01 <= 1.0 + 1e-15 && s.p02_p01 > 0.0);
        prop_assert!(s.mach2 <= 1.0 + 1e-15);
    }
}
