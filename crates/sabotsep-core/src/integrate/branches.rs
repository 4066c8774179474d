//! Steps end where the right-hand side changes branch (model.md §3.9).
//!
//! A right-hand side built from `if`s, `max`es and clamps is smooth only
//! piecewise. A step that straddles a switch between pieces sees a kink (or
//! a jump) of f: its error estimate is no longer that of the method's order,
//! and the controller answers with rejections and a run of small steps. The
//! system names the piece it is on (`OdeSystem::branch`); when the piece at
//! an accepted step's end differs from the one at its start, the switch is
//! located by bisection on the step's dense output and the step is cut there
//! (taken again, shorter), so the next step restarts on the new piece. A
//! system that holds its pieces through a step (`OdeSystem::hold_branches`)
//! has its step end at such a switch on the dense output instead.

use super::events::Step;
use super::stepper::Workspace;
use super::system::OdeSystem;

/// The fraction of the step the next switches are predicted to (model.md
/// §3.9, *Short steps*): a short step ends `SHORT_MARGIN` past its prediction.
const PREDICT_FRACTION: f64 = 1e-4;

/// The fractions of the step a switch's bracket is narrowed to (model.md
/// §3.9), for the relative tolerance `rtol`: (jump, held kink). Carried
/// across a bracket δ on the old branch, the state errs by δ·|Δf| at a jump
/// and ½δ²·|Δf′| at a kink, so δ/h = 10⁻³·rtol (its square root at a kink)
/// errs by 10⁻³ of the tolerance on a step whose own change h·|Δf| is of
/// the state's size; never finer than 10⁻¹² of the step (10⁻⁶ at a kink).
fn locate_fractions(rtol: f64) -> (f64, f64) {
    let jump = (1e-3 * rtol).max(1e-12);
    (jump, jump.sqrt())
}

/// What to do with a step that passed its error test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    /// Take it: it stays on one branch (or meets a switch at an end).
    Take,
    /// Take it again, ending at this time, the last located on the old
    /// branch: no stage of the shorter step sees the new one.
    CutAt(f64),
    /// It is the cut step: take it, and start the next step at this time,
    /// the first located past the switch, on the dense output's state there,
    /// with f evaluated afresh (a jump of f must not reach the next step
    /// through its first stage).
    TakeAndRestartAt(f64),
    /// Its stages held the start's branches across the switch, so its dense
    /// output is the solution up to it: take it as far as `end`, the last
    /// time located on the old branch, and start the next step at `restart`
    /// (as `TakeAndRestartAt`).
    TruncateAt { end: f64, restart: f64 },
}

pub(crate) struct BranchWatch {
    /// `locate_fractions` of the run's tolerance.
    jump_fraction: f64,
    kink_fraction: f64,
    /// Each part's branch at the current step's start (empty: the system
    /// has none).
    at_start: Vec<u64>,
    /// Each part's branch at the last checked step's end.
    at_end: Vec<u64>,
    /// The parts whose branch differs between the checked step's ends: the
    /// only ones a probe evaluates.
    changed: Vec<usize>,
    /// The pending cut: the located bracket [before, after] of the switch;
    /// the branches past it are in `past`.
    cut: Option<(f64, f64)>,
    past: Vec<u64>,
    /// The switches after the located one on the same dense output, each as
    /// the first time located past it: where short steps end (model.md
    /// §3.9, *Short steps*).
    predicted: Vec<f64>,
    y_dense: Vec<f64>,
    /// Branch evaluations made (one part each), for the run's counts.
    pub(crate) n_evals: usize,
}

impl BranchWatch {
    pub(crate) fn start<S: OdeSystem>(sys: &mut S, t: f64, y: &[f64], rtol: f64) -> Self {
        let parts = sys.branch_parts();
        let mut at_start = Vec::with_capacity(parts);
        for part in 0..parts {
            match sys.branch(t, y, part) {
                Some(b) => at_start.push(b),
                None => {
                    at_start.clear();
                    break;
                }
            }
        }
        let (jump_fraction, kink_fraction) = locate_fractions(rtol);
        Self {
            jump_fraction,
            kink_fraction,
            at_end: at_start.clone(),
            past: at_start.clone(),
            n_evals: at_start.len(),
            at_start,
            changed: Vec::with_capacity(parts),
            cut: None,
            predicted: Vec::new(),
            y_dense: vec![0.0; y.len()],
        }
    }

    /// The location tolerance of a jump on the step (t, signed hs).
    fn tol(&self, t: f64, hs: f64) -> f64 {
        self.jump_fraction * hs.abs() + 16.0 * f64::EPSILON * t.abs()
    }

    /// Does the system have branches (so its steps need dense output)?
    pub(crate) fn active(&self) -> bool {
        !self.at_start.is_empty()
    }

    /// The branch of `part` at (t, y), counted; a system that stops naming
    /// its branch mid-run is read as one more branch.
    fn probe<S: OdeSystem>(&mut self, sys: &mut S, t: f64, y: &[f64], part: usize) -> u64 {
        self.n_evals += 1;
        sys.branch(t, y, part).unwrap_or(u64::MAX)
    }

    /// The verdict on a step that passed its error test from its ends alone,
    /// read before the dense output's extra stages (the system's latest
    /// evaluation is then the step's end): `None` when the branch changed
    /// between them and the switch must be located on the dense output
    /// (`locate`).
    pub(crate) fn check_ends<S: OdeSystem>(&mut self, sys: &mut S, step: Step) -> Option<Verdict> {
        if !self.active() {
            return Some(Verdict::Take);
        }
        let Step { t, t_new, hs, .. } = step;
        if let Some((before, after)) = self.cut.take() {
            if (t_new - before).abs() <= self.tol(t, hs) {
                self.at_end.clone_from(&self.past);
                return Some(Verdict::TakeAndRestartAt(after));
            }
        }
        self.changed.clear();
        for part in 0..self.at_start.len() {
            self.at_end[part] = self.probe(sys, t_new, step.y_end, part);
            if self.at_end[part] != self.at_start[part] {
                self.changed.push(part);
            }
        }
        self.changed.is_empty().then_some(Verdict::Take)
    }

    /// The verdict on a step whose branch changed between its ends
    /// (`check_ends`), its dense output formed. The change is located by
    /// bisection on the dense output, each probe evaluating only the parts
    /// that changed. A switch the step's held stages continued across ends the
    /// step there on its dense output (`TruncateAt`); any other is cut
    /// before (`CutAt`, the step taken again shorter). A change at the end
    /// (within the location tolerance) is taken as it is, one at the start
    /// ends the step there. The step that ends at a cut is not checked
    /// again: the next one starts on the branch found past the switch
    /// (chasing the switch on the shorter step's own dense output, a
    /// rounding error away, would take steps of ~1e-15 s).
    ///
    /// `extended`: the dense output is the method's own continuous
    /// extension, accurate enough to end the step on. `predict`: also
    /// locate the switches after this one on the same dense output, up to
    /// this time past it.
    pub(crate) fn locate<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &Workspace,
        step: Step,
        extended: bool,
        predict: Option<f64>,
    ) -> Verdict {
        let Step {
            t, t_new, hs, y, ..
        } = step;
        let tol = self.tol(t, hs);
        // Did the step's stages hold every part past the switch on its
        // start's branch across it? Then the dense output is the solution up
        // to the switch, if it is the method's continuous extension (the
        // cubic Hermite's O(h⁴) is not accurate enough to end a step on: the
        // step is cut and taken again).
        let held_across = |sys: &S, at_start: &[u64], past: &[u64]| {
            extended
                && (0..past.len())
                    .filter(|&k| past[k] != at_start[k])
                    .all(|k| sys.holds_across(k, at_start[k], past[k]))
        };
        // The first switch is located as loosely as a kink; should the
        // branches past it not be held across, the bracket is narrowed on to
        // a jump's. That first switch may be a held kink even where the
        // step's end is past switches that are not, so this is skipped only
        // when no changed part holds any switch.
        let kink_tol = self.kink_fraction * hs.abs() + tol;
        // A part holds across some switch only if it holds its own branch
        // (the system's regime; the default holds none).
        let may_hold = extended
            && self
                .changed
                .iter()
                .any(|&k| sys.holds_across(k, self.at_start[k], self.at_start[k]));
        let mut bracket = (t, t_new);
        let mut y_dense = std::mem::take(&mut self.y_dense);
        let mut changed = std::mem::take(&mut self.changed);
        let mut past = std::mem::take(&mut self.past);
        let mut held = false;
        // Lent to `bisect`, which borrows the watch.
        let at_start = std::mem::take(&mut self.at_start);
        for width in [kink_tol, tol] {
            if width > tol && !may_hold {
                continue;
            }
            bracket = self.bisect(
                sys,
                ws,
                step,
                (bracket, width),
                &at_start,
                &mut changed,
                &mut y_dense,
            );
            past.clone_from(&self.at_end);
            if bracket.1 != t_new {
                // The branches at `after`: the unchanged parts on their
                // start's, the changed ones as found there.
                ws.dense(t, hs, y, bracket.1, &mut y_dense);
                past.clone_from(&at_start);
                for &k in &changed {
                    past[k] = self.probe(sys, bracket.1, &y_dense, k);
                }
            }
            held = held_across(sys, &at_start, &past);
            if held {
                break;
            }
        }
        let (before, after) = bracket;
        self.at_start = at_start;
        self.past = past;
        self.changed = changed;
        self.y_dense = y_dense;
        if (t_new - after).abs() <= tol {
            return Verdict::Take;
        }
        if let Some(window) = predict {
            self.predict(sys, ws, step, after, window);
        }
        // A switch at the step's start ends the step there, to start again
        // past it: a part held across it kept the old branch in every stage.
        let truncate = (before - t).abs() <= tol || held;
        if truncate {
            self.at_end.clone_from(&self.past);
            return Verdict::TruncateAt {
                end: before,
                restart: after,
            };
        }
        self.cut = Some((before, after));
        Verdict::CutAt(before)
    }

    /// Narrow the bracket of the first switch of the `changed` parts on the
    /// step's dense output to `width`. Past the switch once any changed part
    /// has left its branch. The parts asked before the one found to have
    /// left were still on theirs at that probe, which becomes the bracket's
    /// end: their switches lie past it, so they are asked no more (and
    /// `changed` keeps only the parts that may switch inside the bracket).
    /// `from`: each part's branch before the switch.
    #[allow(clippy::too_many_arguments)]
    fn bisect<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &Workspace,
        step: Step,
        ((mut before, mut after), width): ((f64, f64), f64),
        from: &[u64],
        changed: &mut Vec<usize>,
        y_dense: &mut [f64],
    ) -> (f64, f64) {
        while (after - before).abs() > width {
            let mid = 0.5 * (before + after);
            ws.dense(step.t, step.hs, step.y, mid, y_dense);
            let moved = changed
                .iter()
                .position(|&k| self.probe(sys, mid, y_dense, k) != from[k]);
            if let Some(i) = moved {
                changed.drain(..i);
                after = mid;
            } else {
                before = mid;
            }
        }
        (before, after)
    }

    /// The switches after the one located at `after` on the step's dense
    /// output (model.md §3.9, *Short steps*): from the branches past it, the
    /// first time each next switch is located past, to `PREDICT_FRACTION`
    /// of the step, each within `window` of the one before, until the
    /// step's end. Past the first switch this dense output holds that part
    /// on its old piece, so these are predictions: the short steps they
    /// size are checked like any other. They replace the last step's.
    fn predict<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &Workspace,
        step: Step,
        after: f64,
        window: f64,
    ) {
        let Step {
            t, t_new, hs, y, ..
        } = step;
        self.predicted.clear();
        let width = PREDICT_FRACTION * hs.abs() + self.tol(t, hs);
        let dir = hs.signum();
        let mut y_dense = std::mem::take(&mut self.y_dense);
        let mut from = self.past.clone();
        let mut start = after;
        for _ in 0..2 * from.len() {
            // Only a switch a short step from the last one could reach.
            let end = if (start + dir * window - t_new) * dir < 0.0 {
                start + dir * window
            } else {
                t_new
            };
            let mut changed: Vec<usize> = if end == t_new {
                (0..from.len())
                    .filter(|&k| self.at_end[k] != from[k])
                    .collect()
            } else {
                ws.dense(t, hs, y, end, &mut y_dense);
                (0..from.len())
                    .filter(|&k| self.probe(sys, end, &y_dense, k) != from[k])
                    .collect()
            };
            if changed.is_empty() {
                break;
            }
            let bracket = ((start, end), width);
            let (_, next) = self.bisect(sys, ws, step, bracket, &from, &mut changed, &mut y_dense);
            if (t_new - next).abs() <= width {
                break;
            }
            self.predicted.push(next);
            ws.dense(t, hs, y, next, &mut y_dense);
            for &k in &changed {
                from[k] = self.probe(sys, next, &y_dense, k);
            }
            start = next;
        }
        self.y_dense = y_dense;
    }

    /// The first predicted switch ahead of `t` in the direction `dir`.
    pub(crate) fn next_predicted(&self, t: f64, dir: f64) -> Option<f64> {
        self.predicted
            .iter()
            .copied()
            .find(|&ts| (ts - t) * dir > 0.0)
    }

    /// Drop the predictions a short step to `t_end` reached: it found
    /// their switch, or none was there.
    pub(crate) fn reached_predictions(&mut self, t_end: f64, dir: f64) {
        self.predicted.retain(|&ts| (ts - t_end) * dir > 0.0);
    }

    /// Forget the predictions (a long step was taken past them).
    pub(crate) fn forget_predictions(&mut self) {
        self.predicted.clear();
    }

    /// Is a cut pending: is the next step the retake that ends before it?
    pub(crate) fn cut_pending(&self) -> bool {
        self.cut.is_some()
    }

    /// The checked step is taken: its end's branch is the next step's
    /// start. Returns whether that branch differs from this step's start.
    pub(crate) fn advance(&mut self) -> bool {
        let changed = self.at_start != self.at_end;
        self.at_start.clone_from(&self.at_end);
        changed
    }

    /// The branches of the current step's start.
    pub(crate) fn at_start(&self) -> &[u64] {
        &self.at_start
    }
}
