//! The interaction-region readings of model.md §6.4.1 against independent
//! computations: `attached_corner` (the corner state behind an attached
//! single cone) against NACA Report 1135's Prandtl–Meyer table and a
//! bisection solution of the θ-β-M relation written here; `scoop_loading =
//! "cavity"` (uniform pitot pressure) against surface quadrature and the
//! boundary form of a uniform pressure's load.

use std::f64::consts::PI;

use nalgebra::Vector3;
use sabotsep_core::aero::interaction::Pitch;
use sabotsep_core::aero::scoop::RadialPressure;
use sabotsep_core::aero::underside::{base_level_from, ExpansionLimit};
use sabotsep_core::geometry::ConicalStrip;
use sabotsep_core::models::{AttachedCorner, ScoopGeometry};
use sabotsep_core::sim::{Problem, ProblemSpec};

const G: f64 = 1.4;
const HVP_009: &str = include_str!("data/hvp_009.json");

fn problem(scoop: ScoopGeometry) -> Problem {
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    spec.models.scoop_geometry = Some(scoop);
    spec.models.attached_corner = Some(AttachedCorner::ScoopState);
    Problem::from_spec(&spec).unwrap()
}

// ------------------------------------------------------------ independent gas

fn nu(m: f64) -> f64 {
    let k = ((G + 1.0) / (G - 1.0)).sqrt();
    k * ((m * m - 1.0) / (k * k)).sqrt().atan() - (m * m - 1.0).sqrt().atan()
}

fn p_over_p0(m: f64) -> f64 {
    (1.0 + 0.5 * (G - 1.0) * m * m).powf(-G / (G - 1.0))
}

fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if (f(c) > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

/// Weak oblique shock turning Mach `m` by `d`: (p2/p1, M2), from
/// tan δ = 2 cot β (M² sin²β − 1)/(M²(γ + cos 2β) + 2) by bisection between
/// the Mach angle and the wave angle of maximum deflection.
fn weak_shock(m: f64, d: f64) -> (f64, f64) {
    let turn = |b: f64| {
        2.0 / b.tan() * (m * m * b.sin().powi(2) - 1.0) / (m * m * (G + (2.0 * b).cos()) + 2.0)
    };
    let mu = (1.0 / m).asin();
    // The deflection's maximum over β, found on a fine grid.
    let b_max = (1..4000)
        .map(|i| mu + (0.5 * PI - mu) * i as f64 / 4000.0)
        .fold(mu, |best, b| if turn(b) > turn(best) { b } else { best });
    let beta = bisect(|b| turn(b) - d.tan(), mu + 1e-12, b_max);
    let mn = m * beta.sin();
    let p21 = 1.0 + 2.0 * G / (G + 1.0) * (mn * mn - 1.0);
    let mn2 = ((1.0 + 0.5 * (G - 1.0) * mn * mn) / (G * mn * mn - 0.5 * (G - 1.0))).sqrt();
    (p21, mn2 / (beta - d).sin())
}

// ------------------------------------------------------------- attached corner

#[test]
fn a_supersonic_corner_turns_as_naca_1135s_prandtl_meyer_table() {
    // NACA Report 1135, Table II (γ = 1.4): ν(2) = 26.380°, ν(3) = 49.757°;
    // p/p0(2) = 0.1278, p/p0(3) = 0.02722. A stream at M = 2 turned by their
    // difference leaves at M = 3, its total pressure kept.
    let turn = (49.757f64 - 26.380).to_radians();
    let b = base_level_from(1.0, 2.0, PI - turn, G, 7.6, ExpansionLimit::Strict).unwrap();
    assert!((b.mach - 3.0).abs() < 2e-4, "M2 = {}", b.mach);
    assert!((b.pressure - 0.02722).abs() < 2e-5, "p/p0 = {}", b.pressure);
    assert!((b.turning - turn).abs() < 1e-12);
    // From a sonic corner, ν(2) brings the stream to M = 2.
    let s = base_level_from(
        1.0,
        1.0,
        PI - 26.380f64.to_radians(),
        G,
        7.6,
        ExpansionLimit::Strict,
    )
    .unwrap();
    assert!((s.mach - 2.0).abs() < 2e-4 && (s.pressure - 0.1278).abs() < 1e-4);
}

#[test]
fn hvp_009s_single_cone_turns_its_own_post_shock_stream() {
    // model.md §6.4.1: behind the single cone's attached shock at α = 0 the
    // stream is at M_s ≈ 2.46 and p_s ≈ 28.4 p∞; turned by π − θf it reaches
    // the underside at P2 ≈ 2.2 p∞ (the sonic/pitot reading gives ≈ 23 p∞).
    let p = problem(ScoopGeometry::SingleCone);
    let cone = &p.interaction_surfaces.scoop[0];
    let theta = cone.strip.theta;
    let (total, corner) = p
        .interaction
        .scoop_state_corner(cone, &p.flow, &Pitch::new(0.0))
        .unwrap()
        .expect("the cone's shock is attached at rest");
    let p_inf = p.flow.free.pressure;
    let (p21, m_s) = weak_shock(p.flow.mach, PI - theta);
    let m2 = bisect(|m| nu(m) - (nu(m_s) + PI - theta), 1.0 + 1e-12, 50.0);
    let p2 = p21 * p_over_p0(m2) / p_over_p0(m_s);
    let ours = total * corner.pressure_ratio / p_inf;
    assert!(
        (corner.mach - m2).abs() < 1e-9 * m2,
        "{} vs {m2}",
        corner.mach
    );
    assert!((ours - p2).abs() < 1e-9 * p2, "P2/p∞ = {ours} vs {p2}");
    assert!(
        (m_s - 2.46).abs() < 0.01 && (p21 - 28.4).abs() < 0.1,
        "{m_s} {p21}"
    );
    assert!((p2 - 2.16).abs() < 0.01, "P2/p∞ = {p2}");
    // The sonic corner fed by the turned stream's pitot pressure, for contrast.
    let sonic = p.interaction.corner.pressure_ratio;
    let pitot = p21
        * ((G + 1.0) / 2.0 * m_s * m_s).powf(G / (G - 1.0))
        * ((G + 1.0) / (2.0 * G * m_s * m_s - (G - 1.0))).powf(1.0 / (G - 1.0));
    assert!((pitot * sonic - 23.2).abs() < 0.1, "{}", pitot * sonic);
}

#[test]
fn a_subsonic_post_shock_stream_reaches_the_corner_sonic() {
    // Between the sonic and the maximum deflection the weak shock leaves
    // the stream subsonic (M_s < 1): it keeps its total pressure and turns
    // the corner from M = 1. Found here by bisection on the pitch with the
    // θ-β-M relation written above.
    let p = problem(ScoopGeometry::SingleCone);
    let cone = &p.interaction_surfaces.scoop[0];
    let theta = cone.strip.theta;
    let m = p.flow.mach;
    let d_max = p.flow.max_deflection();
    // The deflection where the weak branch turns subsonic, then one beyond it.
    let d_sonic = bisect(|d| weak_shock(m, d).1 - 1.0, 0.3 * d_max, d_max - 1e-9);
    let d = 0.5 * (d_sonic + d_max);
    let (p21, m_s) = weak_shock(m, d);
    assert!(m_s < 1.0, "{m_s}");
    // A cone of θ > π/2 pitched by α deflects the flow by π − θ + α (model.md §6.4.1).
    let alpha = d - (PI - theta);
    let (total, corner) = p
        .interaction
        .scoop_state_corner(cone, &p.flow, &Pitch::new(alpha))
        .unwrap()
        .expect("attached");
    let want_total = p.flow.free.pressure * p21 / p_over_p0(m_s);
    let m2 = bisect(|x| nu(x) - (PI - theta), 1.0 + 1e-12, 50.0);
    assert!(
        (total / want_total - 1.0).abs() < 1e-6,
        "{total} vs {want_total}"
    );
    assert!(
        (corner.mach - m2).abs() < 1e-6 * m2,
        "{} vs {m2}",
        corner.mach
    );
}

// ------------------------------------------------------------- cavity loading

/// −p ∫ n̂ dA and −p ∫ r × n̂ dA over a strip by the midpoint rule
/// (n̂ = s (cos θ ρ̂ + sin θ ẑ), dA = r dφ dr / sin θ).
fn quadrature(s: &ConicalStrip, phi_o: f64, p: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (n_r, n_phi) = (400, 400);
    let (st, ct) = s.theta.sin_cos();
    let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..n_r {
        let r = s.r0 + (s.r1 - s.r0) * (i as f64 + 0.5) / n_r as f64;
        let z = s.z0 - (r - s.r0) * ct / st;
        for j in 0..n_phi {
            let phi = -phi_o + 2.0 * phi_o * (j as f64 + 0.5) / n_phi as f64;
            let (sp, cp) = phi.sin_cos();
            let n = s.outward_sign * Vector3::new(ct * sp, ct * cp, st);
            let da = r * (2.0 * phi_o / n_phi as f64) * ((s.r1 - s.r0) / n_r as f64) / st;
            let df = -p * da * n;
            f += df;
            m += Vector3::new(r * sp, r * cp, z).cross(&df);
        }
    }
    (f, m)
}

#[test]
fn a_uniform_pressure_loads_each_segment_as_its_quadrature() {
    let p = problem(ScoopGeometry::Segments);
    let phi_o = p.geometry.half_angle;
    let law = RadialPressure::constant(1.0e5).unwrap();
    for strip in &p.interaction_surfaces.scoop {
        let load = strip.load(&law);
        let (f, m) = quadrature(&strip.strip, phi_o, 1.0e5);
        assert!(
            (load.force - f).norm() < 1e-5 * f.norm(),
            "{} vs {f}",
            load.force
        );
        assert!(
            (load.moment - m).norm() < 1e-5 * m.norm(),
            "{} vs {m}",
            load.moment
        );
    }
}

#[test]
fn cavity_loading_depends_on_the_scoops_edges_as_the_boundary_form_says() {
    // A uniform pressure on an open surface: ∫ n̂ dA = ½∮ r × dl, so the
    // axial force sees only the inner and outer arcs, which the single cone
    // and the segments share; ∫ r × n̂ dA = −½∮ |r|² dl, whose pitching
    // component also sees the side edges at ±φo through ∫ z² dr, where the
    // two meridians differ (model.md §6.4.1).
    let (seg, cone) = (
        problem(ScoopGeometry::Segments),
        problem(ScoopGeometry::SingleCone),
    );
    let phi_o = seg.geometry.half_angle;
    let gauge = seg.flow.pitot - seg.flow.free.pressure;
    let total = |p: &Problem| {
        let law = RadialPressure::constant(gauge).unwrap();
        p.interaction_surfaces.scoop.iter().fold(
            (Vector3::zeros(), Vector3::zeros()),
            |(f, m), s| {
                let l = s.load(&law);
                (f + l.force, m + l.moment)
            },
        )
    };
    let ((f_seg, m_seg), (f_cone, m_cone)) = (total(&seg), total(&cone));
    let (r_i, r_o) = (seg.scoop[0].r0, seg.scoop[seg.scoop.len() - 1].r1);
    // Axial: −p · φo (r_o² − r_i²) (the arcs' projected area), both scoops.
    let axial = -gauge * phi_o * (r_o * r_o - r_i * r_i);
    assert!(
        (f_seg.z - axial).abs() < 1e-12 * axial.abs(),
        "{} vs {axial}",
        f_seg.z
    );
    assert!(
        (f_cone.z - axial).abs() < 1e-12 * axial.abs(),
        "{} vs {axial}",
        f_cone.z
    );
    // M = −p ∫ r × n̂ dA = (p/2)∮|r|² dl with the edge at +φo run inner to
    // outer and the one at −φo back: their x parts add to 2 sin φo ∫ (r² + z²) dr,
    // so the pitching moments differ by p sin φo ∫ (z_a² − z_b²) dr.
    let z_sq = |p: &Problem| -> f64 {
        p.scoop
            .iter()
            .map(|s| {
                let k = -s.theta.cos() / s.theta.sin();
                let z = |r: f64| s.z0 + k * (r - s.r0);
                // Simpson's rule is exact for the quadratic z².
                (s.r1 - s.r0) / 6.0
                    * (z(s.r0).powi(2) + 4.0 * z(0.5 * (s.r0 + s.r1)).powi(2) + z(s.r1).powi(2))
            })
            .sum()
    };
    let side = gauge * phi_o.sin() * (z_sq(&seg) - z_sq(&cone));
    let diff = m_seg.x - m_cone.x;
    assert!(
        (diff - side).abs() < 1e-9 * m_seg.x.abs(),
        "{diff} vs {side}"
    );
}
