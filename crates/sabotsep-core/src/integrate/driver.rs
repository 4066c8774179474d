//! The adaptive driver `solve` and the fixed-step `solve_fixed`
//! (model.md §3.3-§3.6).

use thiserror::Error;

use super::controller::{Controller, ExponentRule, StepControl};
use super::events::{crossed, locate, EventHit};
use super::norm::{scaled_error, Atol, ErrorNorm};
use super::stepper::{rk_step, Workspace};
use super::system::{OdeSystem, RhsError};
use super::tableau::Tableau;
use crate::finite::first_non_finite;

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

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Finished,
    /// Stopped at a terminal event (index into `event_specs()`).
    Terminated {
        event: usize,
    },
}

/// One attempted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    pub t: f64,
    pub dt: f64,
    pub err_norm: f64,
    pub accepted: bool,
}

/// The computed trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub t: Vec<f64>,
    /// Row-major, `t.len()` × `dim`.
    pub y: Vec<f64>,
    pub dim: usize,
    pub events: Vec<EventHit>,
    pub status: Status,
    pub n_steps: usize,
    pub n_rejected: usize,
    pub n_fevals: usize,
    pub step_log: Vec<StepRecord>,
}

impl Solution {
    fn empty(dim: usize) -> Self {
        Self {
            t: Vec::new(),
            y: Vec::new(),
            dim,
            events: Vec::new(),
            status: Status::Finished,
            n_steps: 0,
            n_rejected: 0,
            n_fevals: 0,
            step_log: Vec::new(),
        }
    }
    /// The state at output row i.
    pub fn y_at(&self, i: usize) -> &[f64] {
        &self.y[i * self.dim..(i + 1) * self.dim]
    }
    pub fn y_last(&self) -> Option<&[f64]> {
        self.t.len().checked_sub(1).map(|i| self.y_at(i))
    }
    fn push(&mut self, t: f64, y: &[f64]) {
        self.t.push(t);
        self.y.extend_from_slice(y);
    }
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    #[error("invalid {quantity} = {value}: expected {expected}")]
    InvalidInput {
        quantity: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error("step size {h:e} at t = {t} fell below the minimum {h_min:e}; component {component} failed the error test")]
    StepTooSmall {
        t: f64,
        h: f64,
        h_min: f64,
        component: usize,
    },
    #[error("maximum of {max_steps} step attempts reached at t = {t} (step size {h:e})")]
    MaxSteps { t: f64, h: f64, max_steps: usize },
    #[error("non-finite stage or error estimate at t = {t} persists down to step size {h:e} (component {component})")]
    NonFinite { t: f64, h: f64, component: usize },
    #[error("at t = {t}: {source}")]
    Rhs { t: f64, source: RhsError },
}

/// An error together with everything computed up to it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{error}")]
pub struct SolveFailure {
    pub error: SolveError,
    pub partial: Solution,
}

fn invalid(quantity: &'static str, value: impl ToString, expected: &'static str) -> SolveError {
    SolveError::InvalidInput {
        quantity,
        value: value.to_string(),
        expected,
    }
}

fn validate(dim: usize, t_span: (f64, f64), y0: &[f64], o: &Options) -> Result<(), SolveError> {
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

/// Integrate `sys` over `t_span` from `y0` with the embedded pair `tab`.
pub fn solve<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    t_span: (f64, f64),
    y0: &[f64],
    opts: &Options,
) -> Result<Solution, Box<SolveFailure>> {
    let n = sys.dim();
    let mut sol = Solution::empty(n);
    let fail = |error: SolveError, partial: Solution| Box::new(SolveFailure { error, partial });
    if let Err(e) = validate(n, t_span, y0, opts) {
        return Err(fail(e, sol));
    }
    let (t0, t_end) = t_span;
    let dir = (t_end - t0).signum();
    let s = tab.stages();
    let w: Vec<f64> = match opts.propagate {
        Propagate::Lower => tab.lower_weights().to_vec(),
        Propagate::Higher => tab.higher_weights().to_vec(),
    };
    let e: Vec<f64> = tab
        .b()
        .iter()
        .zip(tab.bhat())
        .map(|(b, bh)| b - bh)
        .collect();
    let fsal_reuse = tab.last_stage_is_end(&w);
    let mut h_max = opts.h_max.min((t_end - t0).abs());
    if let BlindGuard::MaxStepFraction(f) = opts.blind_guard {
        if tab.quadrature_blind() {
            h_max = h_max.min(f * (t_end - t0).abs());
        }
    }
    let mut ctl = StepControl::new(
        opts.controller,
        opts.exponent,
        tab.lower_order(),
        opts.safety,
        opts.fac_min,
        opts.fac_max,
    );

    let mut ws = Workspace::new(s, n);
    let mut y = y0.to_vec();
    let mut y_dense = vec![0.0; n];
    let n_ev = sys.event_specs().len();
    let specs = sys.event_specs().to_vec();
    let mut g_old = vec![0.0; n_ev];
    let mut g_new = vec![0.0; n_ev];
    let mut g_tmp = vec![0.0; n_ev];
    let t_eval = opts.t_eval.as_deref();
    let mut next_eval = 0usize;
    if let Some(te) = t_eval {
        sol.t.reserve(te.len());
        sol.y.reserve(te.len() * n);
    }

    let mut t = t0;
    if let Err(source) = sys.rhs(t, &y, &mut ws.k[..n]) {
        return Err(fail(SolveError::Rhs { t, source }, sol));
    }
    sol.n_fevals += 1;
    if let Some(i) = first_non_finite(&ws.k[..n]) {
        let error = SolveError::NonFinite {
            t,
            h: 0.0,
            component: i,
        };
        return Err(fail(error, sol));
    }
    if n_ev > 0 {
        sys.events(t, &y, &mut g_old);
    }
    match t_eval {
        None => sol.push(t, &y),
        Some(te) => {
            while next_eval < te.len() && te[next_eval] == t0 {
                sol.push(t0, &y);
                next_eval += 1;
            }
        }
    }

    let mut h = match opts.h0 {
        Some(h0) => h0,
        None => match initial_step(sys, tab, t0, dir, &y, opts, &mut ws) {
            Ok(h) => {
                sol.n_fevals += 1;
                h
            }
            Err(source) => return Err(fail(SolveError::Rhs { t, source }, sol)),
        },
    }
    .min(h_max);
    let mut attempts = 0usize;

    while (t_end - t) * dir > 0.0 {
        let h_floor = opts.h_min.max(16.0 * f64::EPSILON * t.abs());
        if attempts >= opts.max_steps {
            let error = SolveError::MaxSteps {
                t,
                h,
                max_steps: opts.max_steps,
            };
            return Err(fail(error, sol));
        }
        attempts += 1;
        h = h.min(h_max).max(h_floor);
        let remaining = (t_end - t).abs();
        let last = h >= remaining;
        if last {
            h = remaining;
        }
        let hs = dir * h; // signed step
        let bad_stage = match rk_step(sys, tab, t, hs, &y, &w, &e, &mut ws) {
            Ok(bad) => bad,
            Err(source) => return Err(fail(SolveError::Rhs { t, source }, sol)),
        };
        sol.n_fevals += s - 1;
        let t_new = if last { t_end } else { t + hs };
        let (mut err, mut worst) = match bad_stage {
            None => scaled_error(opts.norm, &ws.err, &y, &ws.y_new, opts.rtol, &opts.atol),
            Some(m) => (f64::INFINITY, m),
        };
        // f at the new point: the dense output's end slope and the next k_0
        if err <= 1.0 {
            if fsal_reuse {
                let (_, last_k) = ws.k.split_at((s - 1) * n);
                ws.f_new.copy_from_slice(last_k);
            } else {
                if let Err(source) = sys.rhs(t_new, &ws.y_new, &mut ws.f_new) {
                    return Err(fail(SolveError::Rhs { t: t_new, source }, sol));
                }
                sol.n_fevals += 1;
            }
            if let Some(i) = first_non_finite(&ws.f_new) {
                err = f64::INFINITY;
                worst = i;
            }
        }
        let (accepted, h_next) = ctl.decide(h, err);
        if opts.record_steps {
            sol.step_log.push(StepRecord {
                t,
                dt: hs,
                err_norm: err,
                accepted,
            });
        }
        if !accepted {
            sol.n_rejected += 1;
            if h_next < h_floor {
                let error = if err.is_finite() {
                    SolveError::StepTooSmall {
                        t,
                        h: h_next,
                        h_min: h_floor,
                        component: worst,
                    }
                } else {
                    SolveError::NonFinite {
                        t,
                        h: h_next,
                        component: worst,
                    }
                };
                return Err(fail(error, sol));
            }
            h = h_next;
            continue;
        }
        sol.n_steps += 1;

        // events on the dense output of [t, t_new]
        let mut stop: Option<(usize, f64)> = None;
        if n_ev > 0 {
            sys.events(t_new, &ws.y_new, &mut g_new);
            let tol = 4.0 * f64::EPSILON * (t.abs() + h) + 1e-15 * h;
            let mut hits: Vec<(f64, usize)> = Vec::new();
            for (i, spec) in specs.iter().enumerate() {
                if !crossed(spec.direction, g_old[i], g_new[i]) {
                    continue;
                }
                let mut g_at = |tt: f64| {
                    ws.dense(t, hs, &y, tt, &mut y_dense);
                    sys.events(tt, &y_dense, &mut g_tmp);
                    g_tmp[i]
                };
                let root = locate(&mut g_at, t, t_new, g_old[i], g_new[i], tol);
                hits.push((root, i));
            }
            hits.sort_by(|a, b| ((a.0 - b.0) * dir).total_cmp(&0.0));
            for &(tr, i) in &hits {
                if let Some((_, t_stop)) = stop {
                    if (tr - t_stop) * dir > 0.0 {
                        break;
                    }
                }
                ws.dense(t, hs, &y, tr, &mut y_dense);
                sol.events.push(EventHit {
                    index: i,
                    t: tr,
                    y: y_dense.clone(),
                });
                if specs[i].terminal && stop.is_none() {
                    stop = Some((i, tr));
                }
            }
        }
        let t_out_end = stop.map_or(t_new, |(_, ts)| ts);

        if let Some(te) = t_eval {
            while next_eval < te.len() && (t_out_end - te[next_eval]) * dir >= 0.0 {
                let tt = te[next_eval];
                if tt == t_new {
                    sol.push(tt, &ws.y_new);
                } else {
                    ws.dense(t, hs, &y, tt, &mut y_dense);
                    sol.push(tt, &y_dense);
                }
                next_eval += 1;
            }
        }
        if let Some((i, _)) = stop {
            // model.md §3.5: re-locate the terminal event with real RK steps
            // from t so the state a caller restarts from has the method's
            // accuracy, not the cubic's.
            let (g0, g1) = (g_old[i], g_new[i]);
            let refined = refine_terminal(sys, tab, (t, t_new), &y, &w, &e, &mut ws, i, (g0, g1));
            let (t_ev, evals) = match refined {
                Ok(r) => r,
                Err((t_bad, source)) => {
                    return Err(fail(SolveError::Rhs { t: t_bad, source }, sol));
                }
            };
            sol.n_fevals += evals;
            // The refinement's steps overwrite the step's end values, so a
            // failed refinement keeps the hit as the cubic located it above.
            let hit = sol
                .events
                .iter_mut()
                .rev()
                .find(|h| h.index == i)
                .expect("a terminal event is recorded before it stops the run");
            if let Some(t_ev) = t_ev {
                hit.t = t_ev;
                hit.y.copy_from_slice(&ws.y_new);
            }
            let (t_ev, y_ev) = (hit.t, hit.y.clone());
            if t_eval.is_none() {
                sol.push(t_ev, &y_ev);
            }
            sol.status = Status::Terminated { event: i };
            return Ok(sol);
        }
        if t_eval.is_none() {
            sol.push(t_new, &ws.y_new);
        }
        t = t_new;
        y.copy_from_slice(&ws.y_new);
        ws.k[..n].copy_from_slice(&ws.f_new);
        std::mem::swap(&mut g_old, &mut g_new);
        h = h_next;
    }
    Ok(sol)
}

/// Root of event `i` on [t, t_new] with g evaluated on real RK steps of size
/// τ − t from (t, y) (Illinois on the same bracket as the cubic search).
/// Leaves y(root) in `ws.y_new`; returns the root (None if a step was not
/// finite, so the caller keeps the cubic's answer) and the evaluations used.
#[allow(clippy::too_many_arguments)]
fn refine_terminal<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    (t, t_new): (f64, f64),
    y: &[f64],
    w: &[f64],
    e: &[f64],
    ws: &mut Workspace,
    i: usize,
    (g0, g1): (f64, f64),
) -> Result<(Option<f64>, usize), (f64, RhsError)> {
    let n_ev = sys.event_specs().len();
    let mut g = vec![0.0; n_ev];
    let mut evals = 0usize;
    let mut failure: Option<(f64, RhsError)> = None;
    let mut finite = true;
    let mut step_to = |sys: &mut S, ws: &mut Workspace, tau: f64| -> bool {
        evals += tab.stages() - 1;
        match rk_step(sys, tab, t, tau - t, y, w, e, ws) {
            Ok(None) => true,
            Ok(Some(_)) => false,
            Err(err) => {
                failure.get_or_insert((tau, err));
                false
            }
        }
    };
    let tol = 4.0 * f64::EPSILON * (t.abs() + (t_new - t).abs());
    let root = locate(
        |tau| {
            if !finite || !step_to(sys, ws, tau) {
                finite = false;
                return g1; // stop moving the bracket; the result is discarded
            }
            sys.events(tau, &ws.y_new, &mut g);
            g[i]
        },
        t,
        t_new,
        g0,
        g1,
        tol,
    );
    let ok = finite && step_to(sys, ws, root);
    if let Some(f) = failure {
        return Err(f);
    }
    Ok((ok.then_some(root), evals))
}

/// Starting step from the size of y, f and f' (Hairer-Nørsett-Wanner I,
/// §II.4, "starting step size"); uses one evaluation. `ws.k[0..n]` holds f(t0, y0).
fn initial_step<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    t0: f64,
    dir: f64,
    y0: &[f64],
    o: &Options,
    ws: &mut Workspace,
) -> Result<f64, RhsError> {
    let n = ws.n;
    let scale = |i: usize| o.atol.get(i) + o.rtol * y0[i].abs();
    let rms = |v: &dyn Fn(usize) -> f64| {
        ((0..n).map(|i| (v(i) / scale(i)).powi(2)).sum::<f64>() / n as f64).sqrt()
    };
    let f0 = ws.k[..n].to_vec();
    let d0 = rms(&|i| y0[i]);
    let d1 = rms(&|i| f0[i]);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    for i in 0..n {
        ws.y_stage[i] = y0[i] + dir * h0 * f0[i];
    }
    sys.rhs(t0 + dir * h0, &ws.y_stage, &mut ws.f_new)?;
    let f1 = &ws.f_new;
    let d2 = rms(&|i| f1[i] - f0[i]) / h0;
    let k = tab.lower_order() as f64 + 1.0;
    let big = d1.max(d2);
    let h1 = if big <= 1e-15 || !big.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / big).powf(1.0 / k)
    };
    Ok((100.0 * h0).min(h1))
}

/// Take `n_steps` equal steps with the solution selected by `propagate`;
/// returns the final state (for convergence studies).
pub fn solve_fixed<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    t_span: (f64, f64),
    y0: &[f64],
    n_steps: usize,
    propagate: Propagate,
) -> Result<Vec<f64>, SolveError> {
    let n = sys.dim();
    validate(n, t_span, y0, &Options::default())?;
    if n_steps == 0 {
        return Err(invalid("n_steps", 0, "at least 1"));
    }
    let w = match propagate {
        Propagate::Lower => tab.lower_weights(),
        Propagate::Higher => tab.higher_weights(),
    };
    let e = vec![0.0; tab.stages()];
    let mut ws = Workspace::new(tab.stages(), n);
    let mut y = y0.to_vec();
    let h = (t_span.1 - t_span.0) / n_steps as f64;
    for step in 0..n_steps {
        let t = t_span.0 + step as f64 * h;
        sys.rhs(t, &y, &mut ws.k[..n])
            .map_err(|source| SolveError::Rhs { t, source })?;
        let bad_stage = rk_step(sys, tab, t, h, &y, w, &e, &mut ws)
            .map_err(|source| SolveError::Rhs { t, source })?;
        if let Some(component) = bad_stage {
            return Err(SolveError::NonFinite { t, h, component });
        }
        y.copy_from_slice(&ws.y_new);
    }
    Ok(y)
}
