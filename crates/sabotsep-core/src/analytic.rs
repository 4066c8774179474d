//! The paper's analytical model (model.md §10; paper §4, eqs. 44–49): constant
//! pressures P0 and P2, rotation about the petal's aft end, translation under
//! the whole force. α(x) = M_t x²/(2 I V²) (eq. 47) and r(x) by the series
//! of eq. 49 (both re-derived in model.md §10.3–§10.4).

use nalgebra::Vector3;
use thiserror::Error;

use crate::aero::analytic_pressures::{AnalyticLoads, AnalyticPressures};
use crate::aero::underside::ExpansionLimit;
use crate::aero::AeroError;
use crate::sim::{Problem, ProblemSpec, SimError};

/// Terms of each series beyond which the sum is abandoned.
const MAX_TERMS: usize = 400;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalyticError {
    #[error(transparent)]
    Problem(#[from] SimError),
    #[error("analytical model pressures: {0}")]
    Aero(#[from] AeroError),
    #[error("station x[{index}] = {value} m: expected a finite distance ≥ 0")]
    Station { index: usize, value: f64 },
    #[error("initial.pitch_rate = {0} rad/s: the analytical model starts from rest (expected 0)")]
    PitchRate(f64),
    #[error("moment of inertia about the pivot = {0} kg·m²: expected a positive number")]
    Inertia(f64),
    #[error(
        "the series for r did not converge at x = {x} m (alpha = {alpha} rad) in {terms} terms"
    )]
    NoConvergence { x: f64, alpha: f64, terms: usize },
}

/// Every constant of the model, SI, body axes (x tangential, y radial
/// outward, z axial forward), moments about the pivot, outward positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticConstants {
    pub pressures: AnalyticPressures,
    pub velocity: f64,
    pub mass: f64,
    /// The point the petal turns about, body axes about O, m.
    pub pivot: Vector3<f64>,
    /// Moment of inertia about the tangential axis through the pivot, kg·m².
    pub inertia: f64,
    /// Total outward moment M_t about the pivot, N·m (eq. 46 re-derived).
    pub moment: f64,
    /// Its parts: scoop, underside, side faces, N·m.
    pub moment_scoop: f64,
    pub moment_underside: f64,
    pub moment_side_faces: f64,
    /// Radial (body y) forces: total and parts, N.
    pub force_radial: f64,
    pub force_radial_scoop: f64,
    pub force_radial_underside: f64,
    pub force_radial_side_faces: f64,
    /// Axial (body z) force, all on the scoop, N.
    pub force_axial: f64,
    /// α(x) = k x², k = M_t/(2 I V²), rad/m².
    pub alpha_rate: f64,
}

/// α and r at the requested stations, with the series' truncation bound.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticSolution {
    pub constants: AnalyticConstants,
    /// Downrange distance x = V t, m.
    pub x: Vec<f64>,
    /// Angular displacement, rad (eq. 47).
    pub alpha: Vec<f64>,
    /// Radial displacement of the centre of gravity, m (eq. 49).
    pub dr: Vec<f64>,
    /// Bound on |r − partial sum| at each station, m.
    pub truncation: Vec<f64>,
    /// Terms summed at each station (per series).
    pub terms: Vec<usize>,
    /// The largest truncation bound, m.
    pub truncation_error: f64,
}

/// The model's constants for a problem, turning about `pivot` (body axes
/// about O): the aft end for the paper's model (model.md §10.2).
pub fn constants_about(
    problem: &Problem,
    pivot: Vector3<f64>,
) -> Result<AnalyticConstants, AnalyticError> {
    let g = &problem.geometry;
    let pressures = AnalyticPressures::new(
        &problem.flow,
        problem.scoop[0].theta,
        ExpansionLimit::default(),
    )?;
    let l: AnalyticLoads = pressures.loads(&problem.interaction_surfaces)?;
    let o = Vector3::zeros();
    // Outward pitch is rotation about −x (model.md §1.5), so M_t = −M_x.
    let outward = |load: &crate::aero::Load| -load.moved(&o, &pivot).moment.x;
    let mp = &g.mass_properties;
    let d = g.cg - pivot;
    let inertia = mp.ixx + mp.mass * (d.y * d.y + d.z * d.z);
    if !(inertia.is_finite() && inertia > 0.0) {
        return Err(AnalyticError::Inertia(inertia));
    }
    let total = l.total();
    let moment = outward(&total);
    let v = problem.flow.velocity;
    Ok(AnalyticConstants {
        pressures,
        velocity: v,
        mass: mp.mass,
        pivot,
        inertia,
        moment,
        moment_scoop: outward(&l.scoop),
        moment_underside: outward(&l.underside),
        moment_side_faces: outward(&l.side_faces),
        force_radial: total.force.y,
        force_radial_scoop: l.scoop.force.y,
        force_radial_underside: l.underside.force.y,
        force_radial_side_faces: l.side_faces.force.y,
        force_axial: total.force.z,
        alpha_rate: moment / (2.0 * inertia * v * v),
    })
}

/// The paper's constants: rotation about the aft end of the underside.
pub fn constants(problem: &Problem) -> Result<AnalyticConstants, AnalyticError> {
    let u = &problem.geometry.underside;
    constants_about(problem, Vector3::new(0.0, u.r, u.z0))
}

/// r(x) by eq. 49 re-derived (model.md §10.4): returns (r, truncation bound,
/// terms per series). Both series alternate; once their terms decrease, the
/// error is bounded by the first term left out.
pub fn radial_series(c: &AnalyticConstants, x: f64) -> Result<(f64, f64, usize), AnalyticError> {
    let a = c.alpha_rate * x * x;
    let scale = x * x / (c.mass * c.velocity * c.velocity);
    let (fy, fz) = (c.force_radial * scale, c.force_axial * scale);
    // t_n = (−1)^n a^{2n}/(2n)! /((4n+1)(4n+2)), u_n = (−1)^n a^{2n+1}/(2n+1)! /((4n+3)(4n+4)).
    let mut pow = 1.0; // (−1)^n a^{2n}/(2n)!
    let (mut sum, mut n) = (0.0, 0usize);
    loop {
        let nf = n as f64;
        let cos_term = fy * pow / ((4.0 * nf + 1.0) * (4.0 * nf + 2.0));
        let sin_pow = pow * a / (2.0 * nf + 1.0);
        let sin_term = fz * sin_pow / ((4.0 * nf + 3.0) * (4.0 * nf + 4.0));
        sum += cos_term + sin_term;
        pow = -sin_pow * a / (2.0 * nf + 2.0);
        n += 1;
        let nf = n as f64;
        let next = (fy * pow / ((4.0 * nf + 1.0) * (4.0 * nf + 2.0))).abs()
            + (fz * pow * a / (2.0 * nf + 1.0) / ((4.0 * nf + 3.0) * (4.0 * nf + 4.0))).abs();
        // Terms decrease from here on once a² < (2n+1)(2n+2).
        let decreasing = a * a < (2.0 * nf + 1.0) * (2.0 * nf + 2.0);
        if decreasing && next <= f64::EPSILON * sum.abs().max(f64::MIN_POSITIVE) {
            return Ok((sum, next, n));
        }
        if n >= MAX_TERMS || !sum.is_finite() {
            return Err(AnalyticError::NoConvergence {
                x,
                alpha: a,
                terms: n,
            });
        }
    }
}

/// α(x) and r(x) at the stations (model.md §10).
pub fn solve(problem: &Problem, stations: &[f64]) -> Result<AnalyticSolution, AnalyticError> {
    if problem.initial_pitch_rate != 0.0 {
        return Err(AnalyticError::PitchRate(problem.initial_pitch_rate));
    }
    for (index, &value) in stations.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0) {
            return Err(AnalyticError::Station { index, value });
        }
    }
    let c = constants(problem)?;
    let mut sol = AnalyticSolution {
        constants: c,
        x: stations.to_vec(),
        alpha: Vec::with_capacity(stations.len()),
        dr: Vec::with_capacity(stations.len()),
        truncation: Vec::with_capacity(stations.len()),
        terms: Vec::with_capacity(stations.len()),
        truncation_error: 0.0,
    };
    for &x in stations {
        let (r, err, n) = radial_series(&c, x)?;
        sol.alpha.push(c.alpha_rate * x * x);
        sol.dr.push(r);
        sol.truncation.push(err);
        sol.terms.push(n);
        sol.truncation_error = sol.truncation_error.max(err);
    }
    Ok(sol)
}

/// [`solve`] for a problem given as a spec.
pub fn solve_spec(spec: &ProblemSpec, stations: &[f64]) -> Result<AnalyticSolution, AnalyticError> {
    solve(&Problem::from_spec(spec)?, stations)
}

/// [`solve`] for the case layer's JSON problem.
pub fn solve_json(text: &str, stations: &[f64]) -> Result<AnalyticSolution, AnalyticError> {
    let spec = ProblemSpec::from_json(text)?;
    solve_spec(&spec, stations)
}
