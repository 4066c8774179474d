//! Solver settings and their validation (model.md §3.3-§3.6).

use super::controller::{Controller, ExponentRule};
use super::norm::{Atol, ErrorNorm};
use super::solution::SolveError;

/// Which of the pair's two solutions is carried forward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Propagate {
    /// The lower-order solution (Fehlberg's choice, the paper's eq. 25).
    #[default]
    Lower,
    /// The higher-order solution (local extrapolation).
    Higher,
}

/// Guard for tables whose error estimate cannot see t-only components
/// (Fehlberg 5(6) and up, model.md §3.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BlindGuard {
    Off,
    /// For such tables, cap the step at this fraction of |t_end − t0|.
    MaxStepFraction(f64),
}

/// Solver settings; `Options::default()` is the documented baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub rtol: f64,
    pub atol: Atol,
    pub norm: ErrorNorm,
    pub controller: Controller,
    pub exponent: ExponentRule,
    pub propagate: Propagate,
    /// Safety factor of the error-based rules.
    pub safety: f64,
    /// Largest shrink (fac_min) and growth (fac_max) of one step.
    pub fac_min: f64,
    pub fac_max: f64,
    /// First step; `None` picks one from the right-hand side (HNW I §II.4).
    pub h0: Option<f64>,
    /// Smallest step allowed (the floor is also 16 ulp of t).
    pub h_min: f64,
    pub h_max: f64,
    /// Most step attempts (accepted plus rejected).
    pub max_steps: usize,
    /// Report the solution at these times (dense output) instead of the steps.
    pub t_eval: Option<Vec<f64>>,
    pub record_steps: bool,
    pub blind_guard: BlindGuard,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: Atol::Scalar(1e-9),
            norm: ErrorNorm::Rms,
            controller: Controller::Standard,
            exponent: ExponentRule::LowerOrderPlusOne,
            propagate: Propagate::Lower,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 5.0,
            h0: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            t_eval: None,
            record_steps: false,
            blind_guard: BlindGuard::MaxStepFraction(1.0 / 64.0),
        }
    }
}

pub(crate) fn invalid(
    quantity: &'static str,
    value: impl ToString,
    expected: &'static str,
) -> SolveError {
    SolveError::InvalidInput {
        quantity,
        value: value.to_string(),
        expected,
    }
}

pub(crate) fn validate(
    dim: usize,
    t_span: (f64, f64),
    y0: &[f64],
    o: &Options,
) -> Result<(), SolveError> {
    if y0.len() != dim {
        return Err(invalid("y0 length", y0.len(), "the system dimension"));
    }
    if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            "y0 component",
            format!("{} at {i}", y0[i]),
            "a finite number",
        ));
    }
    let (t0, t1) = t_span;
    if !t0.is_finite() || !t1.is_finite() || t0 == t1 {
        return Err(invalid(
            "t_span",
            format!("({t0}, {t1})"),
            "two different finite times",
        ));
    }
    if !(o.rtol.is_finite() && o.rtol >= 0.0) {
        return Err(invalid("rtol", o.rtol, "a finite number >= 0"));
    }
    match &o.atol {
        Atol::Scalar(a) if !(a.is_finite() && *a >= 0.0) => {
            return Err(invalid("atol", a, "a finite number >= 0"))
        }
        Atol::PerComponent(v) if v.len() != dim => {
            return Err(invalid("atol length", v.len(), "the system dimension"))
        }
        Atol::PerComponent(v) if v.iter().any(|a| !(a.is_finite() && *a >= 0.0)) => {
            return Err(invalid("atol", format!("{v:?}"), "finite numbers >= 0"))
        }
        _ => {}
    }
    if (0..dim).any(|i| o.atol.get(i) == 0.0) && o.rtol == 0.0 {
        return Err(invalid("rtol", o.rtol, "> 0 where atol is zero"));
    }
    if !(o.safety > 0.0 && o.safety < 1.0) {
        return Err(invalid("safety", o.safety, "a number in (0, 1)"));
    }
    if !(o.fac_min > 0.0 && o.fac_min < 1.0) {
        return Err(invalid("fac_min", o.fac_min, "a number in (0, 1)"));
    }
    if !(o.fac_max > 1.0 && o.fac_max.is_finite()) {
        return Err(invalid("fac_max", o.fac_max, "a finite number > 1"));
    }
    if !(o.h_min >= 0.0 && o.h_min.is_finite()) {
        return Err(invalid("h_min", o.h_min, "a finite number >= 0"));
    }
    if !(o.h_max > 0.0 && o.h_max >= o.h_min) {
        return Err(invalid("h_max", o.h_max, "a number > 0 and >= h_min"));
    }
    if let Some(h0) = o.h0 {
        if !(h0 > 0.0 && h0.is_finite()) {
            return Err(invalid("h0", h0, "a finite number > 0"));
        }
    }
    if let BlindGuard::MaxStepFraction(f) = o.blind_guard {
        if !(f > 0.0 && f <= 1.0) {
            return Err(invalid("blind_guard fraction", f, "a number in (0, 1]"));
        }
    }
    if let Some(te) = &o.t_eval {
        let dir = (t1 - t0).signum();
        let inside = te
            .iter()
            .all(|&t| (t - t0) * dir >= 0.0 && (t1 - t) * dir >= 0.0);
        let ordered = te.windows(2).all(|w| (w[1] - w[0]) * dir >= 0.0);
        if !inside || !ordered {
            return Err(invalid(
                "t_eval",
                format!("{te:?}"),
                "times inside t_span, ordered in the direction of integration",
            ));
        }
    }
    Ok(())
}
