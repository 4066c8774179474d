//! The adaptive driver `solve` and the fixed-step `solve_fixed`
//! (model.md §3.3-§3.6): the stepping loop; events and output have their
//! own modules.

use super::branches::{BranchWatch, Verdict};
use super::builtin::short_step_pair;
use super::controller::StepControl;
use super::estimate::ErrorRows;
use super::events::{refine_terminal, EventTracker, Step};
use super::options::{invalid, validate, BlindGuard, Options, Propagate};
use super::output::Output;
use super::solution::{Solution, SolveError, SolveFailure, Status, StepRecord};
use super::stepper::{rk_step, Workspace};
use super::system::{OdeSystem, RhsError};
use super::tableau::Tableau;
use crate::finite::first_non_finite;

/// How a step whose stage the right-hand side refused is shortened.
const STAGE_FAILURE_SHRINK: f64 = 0.25;

/// A step to the next switch predicted inside the last long step, or the
/// retake that ends before a cut, is taken with the short-step pair when it
/// is at most this fraction of the long step (model.md §3.9, *Short steps*).
const SHORT_RATIO: f64 = 0.02;
/// How far past its predicted switch a short step ends, as a fraction of
/// its length: the prediction holds the earlier switch's part on its old
/// piece.
const SHORT_MARGIN: f64 = 0.1;

/// An embedded pair as a solve steps with it: the table, the weights of
/// the solution carried, the error rows, and whether the last stage is f at
/// the step's end (the run's method, and the short-step pair of §3.9).
struct Pair<'a> {
    tab: &'a Tableau,
    w: Vec<f64>,
    e: ErrorRows,
    fsal_reuse: bool,
}

impl<'a> Pair<'a> {
    fn new(tab: &'a Tableau, propagate: Propagate) -> Self {
        let w = propagated(tab, propagate).to_vec();
        Self {
            tab,
            e: ErrorRows::new(tab, propagate),
            fsal_reuse: tab.last_stage_is_end(&w),
            w,
        }
    }
}

/// The weights of the solution carried forward.
fn propagated(tab: &Tableau, propagate: Propagate) -> &[f64] {
    match propagate {
        Propagate::Lower => tab.lower_weights(),
        Propagate::Higher => tab.higher_weights(),
    }
}

/// The largest step: `h_max`, the span, and the blind-estimate guard.
fn step_cap(tab: &Tableau, opts: &Options, (t0, t_end): (f64, f64)) -> f64 {
    let mut h_max = opts.h_max.min((t_end - t0).abs());
    if let BlindGuard::MaxStepFraction(f) = opts.blind_guard {
        if tab.quadrature_blind() {
            h_max = h_max.min(f * (t_end - t0).abs());
        }
    }
    h_max
}

/// Integrate `sys` over `t_span` from `y0` with the embedded pair `tab`.
pub fn solve<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    t_span: (f64, f64),
    y0: &[f64],
    opts: &Options,
) -> Result<Solution, Box<SolveFailure>> {
    let fail = |error: SolveError, partial: Solution| Box::new(SolveFailure { error, partial });
    let mut run = Run::start(sys, tab, t_span, y0, opts)?;
    let mut outcome = Ok(());
    while run.remains() {
        let stopped = match run.attempt(sys) {
            Ok(Tried::Again) => Ok(false),
            Ok(Tried::Passed(step)) => run.take(sys, step),
            Err(error) => Err(error),
        };
        match stopped {
            Ok(false) => {}
            Ok(true) => break,
            Err(error) => {
                outcome = Err(error);
                break;
            }
        }
    }
    // What the caller evaluates next (outputs, events) follows the state.
    sys.hold_branches(None);
    match outcome {
        Ok(()) => Ok(run.finish()),
        Err(error) => Err(fail(error, run.finish())),
    }
}

/// How a step attempt ended.
enum Tried {
    /// Rejected, or cut at a branch switch: try again with the new `h`.
    Again,
    /// Passed its error test: to be taken.
    Passed(Passed),
}

/// A step that passed: its end, signed size, the next step's size, what
/// the branch check said and whether it was a short step.
#[derive(Clone, Copy)]
struct Passed {
    t_new: f64,
    hs: f64,
    h_next: f64,
    verdict: Verdict,
    short: bool,
}

/// An adaptive solve in progress: the stepping state, the controller, and
/// the watchers (events, branches, output) that act on accepted steps.
struct Run<'a> {
    /// The run's method.
    main: Pair<'a>,
    opts: &'a Options,
    h_max: f64,
    t_end: f64,
    dir: f64,
    ctl: StepControl,
    ws: Workspace,
    t: f64,
    y: Vec<f64>,
    h: f64,
    attempts: usize,
    /// The state past a branch switch a step restarts from.
    y_past: Vec<f64>,
    /// A truncated step's state at its end (model.md §3.9).
    y_end: Vec<f64>,
    /// The size of the step that found the pending switch: the first step
    /// past it starts from this (model.md §3.9).
    h_resume: f64,
    events: EventTracker,
    branches: BranchWatch,
    /// Accepted steps need dense output (events, `t_eval` or branches).
    interpolates: bool,
    /// The short-step pair, where steps end at switches on the method's
    /// continuous extension (model.md §3.9, *Short steps*).
    short: Option<Pair<'a>>,
    /// The last short attempt failed its error test: the long method
    /// takes the step.
    short_refused: bool,
    out: Output<'a>,
    sol: Solution,
}

impl<'a> Run<'a> {
    /// Check the inputs, evaluate f at the start, record the initial point
    /// and choose the first step.
    fn start<S: OdeSystem>(
        sys: &mut S,
        tab: &'a Tableau,
        t_span: (f64, f64),
        y0: &[f64],
        opts: &'a Options,
    ) -> Result<Self, Box<SolveFailure>> {
        let fail = |error: SolveError, partial: Solution| Box::new(SolveFailure { error, partial });
        let n = sys.dim();
        let mut sol = Solution::empty(n);
        if let Err(e) = validate(n, t_span, y0, opts) {
            return Err(fail(e, sol));
        }
        let (t0, t_end) = t_span;
        let dir = (t_end - t0).signum();
        let main = Pair::new(tab, opts.propagate);
        let ctl = StepControl::new(
            opts.controller,
            opts.exponent,
            main.e.order(tab),
            opts.safety,
            opts.fac_min,
            opts.fac_max,
        );
        let mut ws = Workspace::for_tableau(tab, n, opts.propagate == Propagate::Higher);
        let mut events = EventTracker::new(sys);
        let branches = BranchWatch::start(sys, t0, y0, opts.rtol);
        if branches.active() {
            sys.hold_branches(Some(branches.at_start()));
        }
        let interpolates =
            !sys.event_specs().is_empty() || opts.t_eval.is_some() || branches.active();
        let short = (branches.active() && ws.has_extension())
            .then(|| Pair::new(short_step_pair(), Propagate::Higher));
        let mut out = Output::new(opts.t_eval.as_deref(), n, &mut sol);

        if let Err(source) = sys.rhs(t0, y0, &mut ws.k[..n]) {
            return Err(fail(SolveError::Rhs { t: t0, source }, sol));
        }
        sol.n_fevals += 1;
        if let Some(i) = first_non_finite(&ws.k[..n]) {
            let error = SolveError::NonFinite {
                t: t0,
                h: 0.0,
                component: i,
            };
            return Err(fail(error, sol));
        }
        events.start(sys, t0, y0);
        out.start(&mut sol, t0, y0);

        let h_max = step_cap(tab, opts, t_span);
        let h = match opts.h0 {
            Some(h0) => h0,
            None => match initial_step(sys, main.e.order(tab), t0, dir, y0, opts, &mut ws) {
                Ok(h) => {
                    sol.n_fevals += 1;
                    h
                }
                Err(source) => return Err(fail(SolveError::Rhs { t: t0, source }, sol)),
            },
        }
        .min(h_max);
        Ok(Self {
            main,
            opts,
            h_max,
            t_end,
            dir,
            ctl,
            ws,
            t: t0,
            y: y0.to_vec(),
            h,
            attempts: 0,
            y_past: vec![0.0; n],
            y_end: vec![0.0; n],
            h_resume: 0.0,
            events,
            branches,
            interpolates,
            short,
            short_refused: false,
            out,
            sol,
        })
    }

    /// The solution, with the branch evaluations counted.
    fn finish(mut self) -> Solution {
        self.sol.n_branch_evals = self.branches.n_evals;
        self.sol
    }

    fn remains(&self) -> bool {
        (self.t_end - self.t) * self.dir > 0.0
    }

    /// One step attempt from (t, y) with the current h: its error test, the
    /// branch check and the controller's decision (model.md §3.3, §3.4, §3.9).
    fn attempt<S: OdeSystem>(&mut self, sys: &mut S) -> Result<Tried, SolveError> {
        let (t, opts) = (self.t, self.opts);
        let h_floor = opts.h_min.max(16.0 * f64::EPSILON * t.abs());
        if self.attempts >= opts.max_steps {
            return Err(SolveError::MaxSteps {
                t,
                h: self.h,
                max_steps: opts.max_steps,
            });
        }
        self.attempts += 1;
        let mut h = self.h.min(self.h_max).max(h_floor);
        let short_h = self.short_size(t, h).map(|hs| hs.max(h_floor));
        self.short_refused = false;
        let short = short_h.is_some();
        if let Some(hs) = short_h {
            h = hs;
        }
        let remaining = (self.t_end - t).abs();
        let last = h >= remaining;
        if last {
            h = remaining;
        }
        let hs = self.dir * h; // signed step
        let t_new = if last { self.t_end } else { t + hs };
        let pair = match (&self.short, short) {
            (Some(pair), true) => {
                // The extension formed for an earlier attempt from t is not
                // this step's.
                self.ws.forget_extension();
                pair
            }
            _ => &self.main,
        };
        let attempt = Attempt { pair, opts };
        // Only this step's stages may report leaving a held branch.
        sys.left_held_branch();
        let tried = attempt.run(sys, &mut self.ws, t, hs, t_new, &self.y, &mut self.sol);
        let (err, worst) = match tried {
            Ok(r) => r,
            // A stage outside the model's domain (a trial state a shorter
            // step would not reach) rejects the step; at the smallest step
            // the right-hand side's own error is reported (model.md §3.3).
            // A short step's refused stage leaves the step to the long method.
            Err(SolveError::Rhs { .. }) if short => return Ok(self.leave_to_long()),
            Err(SolveError::Rhs { .. }) if h * STAGE_FAILURE_SHRINK >= h_floor => {
                self.sol.n_rejected += 1;
                self.h = h * STAGE_FAILURE_SHRINK;
                return Ok(Tried::Again);
            }
            Err(error) => return Err(error),
        };
        if short && err > 1.0 {
            return Ok(self.leave_to_long());
        }
        let mut verdict = Verdict::Take;
        if err <= 1.0 && self.branches.active() {
            let step = Step {
                t,
                t_new,
                hs,
                y: &self.y,
                y_end: &self.ws.y_new,
            };
            // The ends' branches first, while the system's latest
            // evaluation is the step's end; the dense output only for a
            // switch between them.
            verdict = match self.branches.check_ends(sys, step) {
                Some(v) => v,
                None => {
                    // A short step's cubic is its own continuous extension.
                    if !short {
                        self.extend_dense(sys, hs)?;
                    }
                    let step = Step {
                        t,
                        t_new,
                        hs,
                        y: &self.y,
                        y_end: &self.ws.y_new,
                    };
                    let extended = self.dense_is_final(short, t, hs);
                    // Only a long step predicts the switches after this
                    // one, as far as a short step could reach.
                    let predict = (!short && self.short.is_some()).then_some(SHORT_RATIO * h);
                    self.branches.locate(sys, &self.ws, step, extended, predict)
                }
            };
            // A long step's located switch predicts anew (`locate`).
            if short {
                self.branches.reached_predictions(t_new, self.dir);
            } else if !matches!(verdict, Verdict::CutAt(_) | Verdict::TruncateAt { .. }) {
                self.branches.forget_predictions();
            }
            // A stage that left its held branch before the switch located
            // between the step's ends (or with none located) saw a switch the
            // ends cannot: the step is taken again, ending at that stage.
            let located = match verdict {
                Verdict::TruncateAt { end, .. } => Some(end),
                Verdict::Take => Some(t_new),
                Verdict::CutAt(_) | Verdict::TakeAndRestartAt(_) => None,
            };
            if let (Some(end), Some(left)) = (located, sys.left_held_branch()) {
                if (end - left) * self.dir > 0.0 && (left - t) * self.dir > 0.0 {
                    self.sol.n_rejected += 1;
                    self.h = (left - t).abs();
                    return Ok(Tried::Again);
                }
            }
            match verdict {
                Verdict::CutAt(t_cut) => {
                    self.sol.n_cut += 1;
                    // Past the cut, the long method resumes its own size.
                    self.h_resume = if short { self.h } else { h };
                    self.h = (t_cut - t).abs();
                    return Ok(Tried::Again);
                }
                Verdict::TruncateAt { end, .. } => {
                    // The step's end moves to the switch, on its dense output.
                    self.sol.n_cut += 1;
                    self.ws.dense(t, hs, &self.y, end, &mut self.y_end);
                }
                Verdict::Take | Verdict::TakeAndRestartAt(_) => {}
            }
        }
        let (t_new, dt) = match verdict {
            Verdict::TruncateAt { end, .. } => (end, end - t),
            _ => (t_new, hs),
        };
        // A short step leaves the long method's next size as it was.
        let (accepted, h_next) = if short {
            (true, self.h)
        } else {
            self.ctl.decide(h, err)
        };
        if opts.record_steps {
            self.sol.step_log.push(StepRecord {
                t,
                dt,
                err_norm: err,
                accepted,
            });
        }
        if accepted {
            return Ok(Tried::Passed(Passed {
                t_new,
                hs,
                h_next,
                verdict,
                short,
            }));
        }
        self.sol.n_rejected += 1;
        if h_next < h_floor {
            return Err(if err.is_finite() {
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
            });
        }
        self.h = h_next;
        Ok(Tried::Again)
    }

    /// A short step failed its error test or had a stage refused: it is
    /// counted as a rejection and the long method takes the step, at the
    /// size it had (model.md §3.9, *Short steps*).
    fn leave_to_long(&mut self) -> Tried {
        self.sol.n_rejected += 1;
        self.short_refused = true;
        Tried::Again
    }

    /// Whether the dense output of the step (t, signed hs) is the method's
    /// own continuous extension: DOP853's once formed, or a short step's
    /// cubic (model.md §3.5, §3.9). Events and switches located on it
    /// stand, and the step may end on it.
    fn dense_is_final(&self, short: bool, t: f64, hs: f64) -> bool {
        short || self.ws.dense_is_extended(t, hs)
    }

    /// The size of a short step from `t` whose long step would be `h`
    /// (model.md §3.9, *Short steps*): the retake that ends before a cut,
    /// or a step to just past the next switch predicted inside the last
    /// long step, when it is at most `SHORT_RATIO` of the long one.
    fn short_size(&self, t: f64, h: f64) -> Option<f64> {
        if self.short.is_none() || self.short_refused {
            return None;
        }
        let (size, long) = if self.branches.cut_pending() {
            // `h` is the retake; h_resume is the long step that met the cut.
            (h, self.h_resume)
        } else {
            let ts = self.branches.next_predicted(t, self.dir)?;
            ((ts - t).abs() * (1.0 + SHORT_MARGIN), h)
        };
        (size <= SHORT_RATIO * long).then_some(size)
    }

    /// The dense output's extra stages for the step of size `hs` from the
    /// current state (counted as evaluations).
    fn extend_dense<S: OdeSystem>(&mut self, sys: &mut S, hs: f64) -> Result<(), SolveError> {
        let t = self.t;
        self.sol.n_fevals += self
            .ws
            .extend(sys, t, hs, &self.y)
            .map_err(|source| SolveError::Rhs { t, source })?;
        Ok(())
    }

    /// Take a step that passed: its events and output rows on the dense
    /// output, then move to its end (or past a branch switch). Returns
    /// whether a terminal event ended the solve.
    fn take<S: OdeSystem>(&mut self, sys: &mut S, p: Passed) -> Result<bool, SolveError> {
        let (t, n) = (self.t, self.ws.n);
        let Passed {
            t_new,
            hs,
            h_next,
            verdict,
            short,
        } = p;
        self.sol.n_steps += 1;
        self.sol.n_short += usize::from(short);
        let truncated = matches!(verdict, Verdict::TruncateAt { .. });
        let y_end = if truncated {
            &self.y_end
        } else {
            &self.ws.y_new
        };
        // The events' values at the end before any extra stage; the dense
        // output only where an event's search, an output row or a restart
        // past a switch reads it (a located switch has formed it already).
        let crossed = self.events.at_end(sys, t_new, y_end);
        let restarts = matches!(
            verdict,
            Verdict::TakeAndRestartAt(_) | Verdict::TruncateAt { .. }
        );
        let needs_dense = crossed || restarts || self.out.wants_inside(t_new, self.dir);
        if self.interpolates && needs_dense && !self.dense_is_final(short, t, hs) {
            self.extend_dense(sys, hs)?;
        }
        let step = Step {
            t,
            t_new,
            hs,
            y: &self.y,
            y_end: if truncated {
                &self.y_end
            } else {
                &self.ws.y_new
            },
        };
        let stop = self.events.scan(sys, &self.ws, step, &mut self.sol.events);
        let t_out_end = stop.map_or(t_new, |(_, ts)| ts);
        self.out
            .within_step(&mut self.sol, &self.ws, step, t_out_end);
        if let Some((i, t_dense)) = stop {
            // The continuous extension is as accurate as the step's end: the
            // event stands where it put it (model.md §3.5).
            if self.dense_is_final(short, t, hs) {
                stop_at_terminal(&mut self.sol, &self.out, i, None, &[]);
                return Ok(true);
            }
            let bracket = self.events.bracket(i);
            let (tab, w, e) = (self.main.tab, &self.main.w, &self.main.e);
            // The refinement takes real steps from the start; not the end.
            let step = Step {
                t,
                t_new,
                hs,
                y: &self.y,
                y_end: &[],
            };
            let refined = refine_terminal(sys, tab, step, w, e, &mut self.ws, i, bracket, t_dense);
            let (t_ev, evals) = refined.map_err(|(t, source)| SolveError::Rhs { t, source })?;
            self.sol.n_fevals += evals;
            stop_at_terminal(&mut self.sol, &self.out, i, t_ev, &self.ws.y_new);
            return Ok(true);
        }
        self.out.reached(&mut self.sol, t_new, step.y_end);
        self.h = h_next;
        self.events.advance();
        // The next step's stages hold its start's branches, f there too.
        if self.branches.advance() {
            sys.hold_branches(Some(self.branches.at_start()));
        }
        let restart = match verdict {
            Verdict::TakeAndRestartAt(t_past) => {
                // The cut step is short by where the switch fell, not by
                // what the error asked: the next piece starts at the size
                // that reached the switch (model.md §3.9).
                self.h = h_next.max(self.h_resume);
                Some(t_past)
            }
            // The truncated step's own size passed on the old piece.
            Verdict::TruncateAt { restart, .. } => Some(restart),
            Verdict::Take | Verdict::CutAt(_) => None,
        };
        if let Some(t_past) = restart {
            self.ws.dense(t, hs, &self.y, t_past, &mut self.y_past);
            self.t = t_past;
            self.y.copy_from_slice(&self.y_past);
            sys.rhs(self.t, &self.y, &mut self.ws.k[..n])
                .map_err(|source| SolveError::Rhs { t: t_past, source })?;
            self.sol.n_fevals += 1;
        } else {
            self.t = t_new;
            self.y.copy_from_slice(&self.ws.y_new);
            self.ws.k[..n].copy_from_slice(&self.ws.f_new);
        }
        Ok(false)
    }
}

/// What one step attempt needs besides the state: the pair it steps with.
struct Attempt<'a> {
    pair: &'a Pair<'a>,
    opts: &'a Options,
}

impl Attempt<'_> {
    /// The stages, the scaled error and, if the step passes, f at its end
    /// (the dense output's end slope and the next k_0). A non-finite stage
    /// or end slope gives an infinite error. Returns (error, worst component).
    #[allow(clippy::too_many_arguments)]
    fn run<S: OdeSystem>(
        &self,
        sys: &mut S,
        ws: &mut Workspace,
        t: f64,
        hs: f64,
        t_new: f64,
        y: &[f64],
        sol: &mut Solution,
    ) -> Result<(f64, usize), SolveError> {
        let Pair { tab, w, e, .. } = self.pair;
        let (o, s, n) = (self.opts, tab.stages(), ws.n);
        let bad_stage = rk_step(sys, tab, t, hs, y, w, e, ws)
            .map_err(|source| SolveError::Rhs { t, source })?;
        sol.n_fevals += s - 1;
        let (mut err, mut worst) = match bad_stage {
            None => {
                let (err, err2) = (&ws.err, &ws.err2);
                e.scaled(o.norm, err, err2, y, &ws.y_new, o.rtol, &o.atol)
            }
            Some(m) => (f64::INFINITY, m),
        };
        if err <= 1.0 {
            if self.pair.fsal_reuse {
                // The workspace may hold more stages than this pair's.
                ws.f_new.copy_from_slice(&ws.k[(s - 1) * n..s * n]);
            } else {
                sys.rhs(t_new, &ws.y_new, &mut ws.f_new)
                    .map_err(|source| SolveError::Rhs { t: t_new, source })?;
                sol.n_fevals += 1;
            }
            if let Some(i) = first_non_finite(&ws.f_new) {
                err = f64::INFINITY;
                worst = i;
            }
        }
        Ok((err, worst))
    }
}

/// End the solution at terminal event `i` (model.md §3.5): the refinement
/// re-located it with real RK steps from the step's start (root `t_ev`,
/// state `y_ev`), so the state a caller restarts from has the method's
/// accuracy, not the cubic's. A failed refinement (`None`) keeps the hit as
/// the cubic located it.
fn stop_at_terminal(sol: &mut Solution, out: &Output, i: usize, t_ev: Option<f64>, y_ev: &[f64]) {
    let hit = sol
        .events
        .iter_mut()
        .rev()
        .find(|h| h.index == i)
        .expect("a terminal event is recorded before it stops the run");
    if let Some(t_ev) = t_ev {
        hit.t = t_ev;
        hit.y.copy_from_slice(y_ev);
    }
    let (t_ev, y_ev) = (hit.t, hit.y.clone());
    out.reached(sol, t_ev, &y_ev);
    sol.status = Status::Terminated { event: i };
}

/// Starting step from the size of y, f and f' (Hairer-Nørsett-Wanner I,
/// §II.4, "starting step size"); uses one evaluation. `ws.k[0..n]` holds f(t0, y0).
fn initial_step<S: OdeSystem>(
    sys: &mut S,
    estimate_order: u32,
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
    let k = estimate_order as f64;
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
    let w = propagated(tab, propagate);
    let e = ErrorRows::none(tab.stages());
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
