//! `models.reference_pressure` and `models.pulse_base` (model.md §6.4.4,
//! §6.3.3) against independent computations: the band's unit load against
//! surface quadrature; a uniform pressure over the whole closed petal against
//! zero; the absolute reading's load against a direct sum of absolute
//! pressures over every face; the leeward level against a Prandtl–Meyer
//! expansion and the base-pressure rule written here from NACA Report 1135's
//! formulas; and the stagnation pulse's peak against P2 and the Rayleigh
//! pitot formula composed by hand.

use std::f64::consts::PI;

use nalgebra::Vector3;
use sabotsep_core::aero::interaction::{InteractionPose, Pitch, PreparedSideFace};
use sabotsep_core::aero::leeward::{band_unit_load, leeward_levels};
use sabotsep_core::aero::scoop::{PreparedStrip, RadialPressure};
use sabotsep_core::aero::underside::{UndersideInputs, UndersideModel};
use sabotsep_core::aero::Load;
use sabotsep_core::geometry::CylinderBand;
use sabotsep_core::models::{PulseBase, ReferencePressure, ScoopLoading};
use sabotsep_core::sim::{Problem, ProblemSpec};

const G: f64 = 1.4;
const HVP_009: &str = include_str!("data/hvp_009.json");

fn problem(reference: ReferencePressure) -> Problem {
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    spec.models.reference_pressure = Some(reference);
    // A load that does not depend on the pose's shock branches.
    spec.models.scoop_loading = Some(ScoopLoading::Cavity);
    Problem::from_spec(&spec).unwrap()
}

// ------------------------------------------------------------ independent gas

/// NACA 1135 eq. 171.
fn nu(m: f64) -> f64 {
    let k = ((G + 1.0) / (G - 1.0)).sqrt();
    k * ((m * m - 1.0) / (k * k)).sqrt().atan() - (m * m - 1.0).sqrt().atan()
}

/// NACA 1135 eq. 44.
fn p_over_p0(m: f64) -> f64 {
    (1.0 + 0.5 * (G - 1.0) * m * m).powf(-G / (G - 1.0))
}

/// NACA 1135 eq. 100 (Rayleigh pitot formula): p0'/p of a stream at M > 1.
fn pitot_over_static(m: f64) -> f64 {
    let a = ((G + 1.0) * m * m / 2.0).powf(G / (G - 1.0));
    let b = ((G + 1.0) / (2.0 * G * m * m - (G - 1.0))).powf(1.0 / (G - 1.0));
    a * b
}

fn mach_of_nu(target: f64) -> f64 {
    let (mut a, mut b) = (1.0, 200.0);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if nu(c) < target {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

// ------------------------------------------------------------ geometry

/// −∫ n̂ dA and −∫ r × n̂ dA over a band by midpoint quadrature.
fn band_by_quadrature(band: &CylinderBand, phi_o: f64) -> Load {
    let (nz, nphi) = (200, 400);
    let s = if band.outward { 1.0 } else { -1.0 };
    let (dz, dphi) = ((band.z1 - band.z0) / nz as f64, 2.0 * phi_o / nphi as f64);
    let mut load = Load::ZERO;
    for i in 0..nz {
        let z = band.z0 + (i as f64 + 0.5) * dz;
        for j in 0..nphi {
            let phi = -phi_o + (j as f64 + 0.5) * dphi;
            let n = s * Vector3::new(phi.sin(), phi.cos(), 0.0);
            let point = Vector3::new(band.r * phi.sin(), band.r * phi.cos(), z);
            let force = -n * band.r * dz * dphi;
            load.force += force;
            load.moment += point.cross(&force);
        }
    }
    load
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol * b.norm().max(1e-300)
}

#[test]
fn band_unit_load_matches_quadrature() {
    for outward in [true, false] {
        let band = CylinderBand {
            r: 0.021,
            z0: -0.07,
            z1: 0.013,
            outward,
        };
        let phi_o = 0.61;
        let exact = band_unit_load(&band, phi_o);
        let quad = band_by_quadrature(&band, phi_o);
        assert!(close(&exact.force, &quad.force, 1e-5), "{exact:?} {quad:?}");
        assert!(
            close(&exact.moment, &quad.moment, 1e-5),
            "{exact:?} {quad:?}"
        );
    }
}

/// Every face of hvp_009's petal, with the side face its profile implies,
/// at 1 Pa.
fn closed_petal_unit_loads(p: &Problem) -> Vec<Load> {
    let g = &p.geometry;
    let phi_o = g.half_angle;
    let unit = RadialPressure::constant(1.0).unwrap();
    let mut loads: Vec<Load> = g
        .scoop
        .iter()
        .map(|s| PreparedStrip::new(s, phi_o).unwrap().load(&unit))
        .collect();
    loads.push(PreparedStrip::new(&g.base, phi_o).unwrap().load(&unit));
    loads.push(band_unit_load(&g.outer, phi_o));
    loads.push(band_unit_load(&g.underside, phi_o));
    let side = PreparedSideFace::new(
        &g.profile_side_face(),
        g.underside.z1 - g.underside.z0,
        phi_o,
    );
    loads.push(side.unit);
    loads
}

#[test]
fn a_uniform_pressure_on_the_closed_petal_carries_no_load() {
    let p = problem(ReferencePressure::Gauge);
    let loads = closed_petal_unit_loads(&p);
    let scale: f64 = loads.iter().map(|l| l.force.norm()).sum();
    let total = loads.iter().fold(Load::ZERO, |a, &l| a + l);
    // The deck's profile closes to 0.2 % of the underside length.
    assert!(total.force.norm() < 5e-3 * scale, "{total:?} of {scale}");
    // The outer surface and base alone do not cancel: the absolute reading
    // has something to add.
    let lee = p.interaction_surfaces.leeward;
    assert!((lee.outer.force + lee.base.force).norm() > 0.1 * scale / loads.len() as f64);
}

#[test]
fn absolute_reading_is_the_gauge_load_plus_the_leeward_faces() {
    let gauge = problem(ReferencePressure::Gauge);
    let absolute = problem(ReferencePressure::Absolute);
    let p_inf = gauge.flow.free.pressure;
    for alpha in [-0.05_f64, 0.0, 0.02, 0.1, 0.3] {
        let pose = InteractionPose {
            pitch: Pitch::new(alpha),
            corner_gap: 1e-4,
            aft_gap: 2e-4,
        };
        let g = gauge
            .interaction
            .load(&gauge.interaction_surfaces, &gauge.flow, &pose, None)
            .unwrap()
            .load;
        let a = absolute
            .interaction
            .load(&absolute.interaction_surfaces, &absolute.flow, &pose, None)
            .unwrap()
            .load;
        // The leeward levels written here (NACA 1135 eqs. 171, 44; Cp_b = −1/M∞²).
        let m = gauge.flow.mach;
        let q = gauge.flow.q;
        let p_base = p_inf - q / (m * m);
        let p_outer = if alpha > 0.0 {
            (p_inf * p_over_p0(mach_of_nu(nu(m) + alpha)) / p_over_p0(m)).max(p_base)
        } else {
            p_inf
        };
        let levels = leeward_levels(&gauge.flow, &Pitch::new(alpha)).unwrap();
        assert!((levels.outer / p_outer - 1.0).abs() < 1e-9, "{alpha}");
        assert!((levels.base / p_base - 1.0).abs() < 1e-12);
        let lee = absolute.interaction_surfaces.leeward;
        let outer = band_by_quadrature(&absolute.geometry.outer, absolute.geometry.half_angle);
        let want_force =
            g.force + (p_outer - p_inf) * outer.force + (p_base - p_inf) * lee.base.force;
        let want_moment =
            g.moment + (p_outer - p_inf) * outer.moment + (p_base - p_inf) * lee.base.moment;
        assert!(close(&a.force, &want_force, 1e-5), "{alpha}: {a:?}");
        assert!(close(&a.moment, &want_moment, 1e-5), "{alpha}: {a:?}");
    }
}

#[test]
fn the_outer_surface_is_at_the_freestream_until_pitched() {
    // Unpitched or pitched front in, the outer surface carries p∞ under both
    // readings; only the base term separates them there.
    let p = problem(ReferencePressure::Absolute);
    for alpha in [-0.1, 0.0] {
        let levels = leeward_levels(&p.flow, &Pitch::new(alpha)).unwrap();
        assert_eq!(levels.outer, p.flow.free.pressure);
    }
    let pb = p.flow.base_pressure;
    assert!(pb > 0.0 && pb < p.flow.free.pressure);
}

#[test]
fn the_leeward_level_falls_with_pitch_to_the_base_level() {
    let p = problem(ReferencePressure::Absolute);
    let base = p.flow.base_pressure;
    let mut last = p.flow.free.pressure;
    for i in 1..60 {
        let alpha = 0.01 * f64::from(i);
        let outer = leeward_levels(&p.flow, &Pitch::new(alpha)).unwrap().outer;
        assert!(outer <= last && outer >= base);
        last = outer;
    }
    assert_eq!(last, base);
}

#[test]
fn the_leeward_level_is_floored_where_the_expansion_reaches_the_base_level() {
    // The floor's turn found here by bisection on the independent expansion
    // (NACA 1135 eqs. 171, 44) against the flow's closed-form threshold:
    // just short of it the level expands (above the base), just past it the
    // level is the base, and the two meet there.
    use sabotsep_core::aero::leeward::LeewardPiece;
    let p = problem(ReferencePressure::Absolute);
    let (p_inf, m) = (p.flow.free.pressure, p.flow.mach);
    let p_base = p_inf - p.flow.q / (m * m);
    let expanded = |alpha: f64| p_inf * p_over_p0(mach_of_nu(nu(m) + alpha)) / p_over_p0(m);
    let (mut lo, mut hi) = (0.0, 0.5);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if expanded(mid) > p_base {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let turn = p.flow.prandtl_meyer_at_base - p.flow.prandtl_meyer;
    assert!((turn - lo).abs() < 1e-9, "{turn} vs {lo}");
    let below = leeward_levels(&p.flow, &Pitch::new(lo - 1e-6)).unwrap();
    let above = leeward_levels(&p.flow, &Pitch::new(lo + 1e-6)).unwrap();
    assert_eq!(below.piece, LeewardPiece::Expanding);
    assert_eq!(above.piece, LeewardPiece::AtBase);
    assert!(below.outer > p_base && (below.outer / p_base - 1.0) < 1e-4);
    assert_eq!(above.outer, p_base);
}

// ------------------------------------------------------------ pulse base

fn underside_inputs() -> UndersideInputs {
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
fn stagnation_pulse_peaks_at_the_underside_streams_pitot_pressure() {
    let inp = underside_inputs();
    // Sonic corner, ν(M2) = π − θf, P2 = p0'(p/p0)(M2) (NACA 1135 eqs. 171, 44).
    let m2 = mach_of_nu(PI - inp.theta_f_inner);
    let p2 = inp.scoop_stagnation_pressure * p_over_p0(m2);
    for (base, want_peak) in [
        (PulseBase::Corner, p2 * (1.0 + 0.5 * m2)),
        (PulseBase::Stagnation, p2 * pitot_over_static(m2)),
    ] {
        let model = UndersideModel {
            pulse_base: base,
            ..UndersideModel::default()
        };
        let s = model.solve(&inp).unwrap();
        let span = s.pulse.unwrap();
        let peak = s.pressure.pressure_at(span.peak_at());
        assert!(
            (peak / want_peak - 1.0).abs() < 1e-8,
            "{base:?}: {peak} vs {want_peak}"
        );
        assert!((s.base.unwrap().pressure / p2 - 1.0).abs() < 1e-8);
    }
}

#[test]
fn the_stagnation_pulse_lifts_hvp_009s_underside_above_the_freestream() {
    // model.md §6.3.3: scaled on P2 the pulse's peak stays below p∞ behind
    // hvp_009's corner; scaled on the stagnation level it exceeds p∞.
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    let p_inf = spec.freestream.pressure;
    let peak_of = |spec: &ProblemSpec| {
        let p = Problem::from_spec(spec).unwrap();
        let inp = UndersideInputs {
            freestream_mach: p.flow.mach,
            gamma: G,
            scoop_stagnation_pressure: p.flow.pitot,
            theta_f_inner: p.scoop[0].theta,
            corner_height: 1e-3,
            pitch: Pitch::new(0.02),
            length: p.interaction_surfaces.underside_length,
            inlet_gap: 1e-3,
            exit_gap: 1e-3,
        };
        let s = p.interaction.underside.solve(&inp).unwrap();
        s.pressure.pressure_at(s.pulse.unwrap().peak_at())
    };
    spec.models.pulse_base = Some(PulseBase::Corner);
    assert!(peak_of(&spec) < p_inf);
    spec.models.pulse_base = Some(PulseBase::Stagnation);
    assert!(peak_of(&spec) > p_inf);
}
