//! Steps end where the right-hand side changes branch (model.md §3.9).
//!
//! A right-hand side built from `if`s, `max`es and clamps is smooth only
//! piecewise. A step that straddles a switch between pieces sees a kink (or
//! a jump) of f: its error estimate is no longer that of the method's order,
//! and the controller answers with rejections and a run of small steps. The
//! system names the piece it is on (`OdeSystem::branch`); when the piece at
//! an accepted step's end differs from the one at its start, the switch is
//! located by bisection on the step's dense output and the step is cut there
//! (taken again, shorter), so the next step restarts on the new piece.

use super::events::Step;
use super::stepper::Workspace;
use super::system::OdeSystem;

/// Bisection stops when the bracket is this fraction of the step: a step
/// that straddles a kink by δ errs by O(δ²·|Δf'|), one across a jump by
/// O(δ·|Δf|).
const LOCATE_FRACTION: f64 = 1e-12;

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
}

pub(crate) struct BranchWatch {
    /// The branch at the current step's start (`None`: the system has none).
    at_start: Option<u64>,
    /// The branch at the last checked step's end.
    at_end: Option<u64>,
    /// The pending cut: the located bracket [before, after] of the switch
    /// and the branch found past it.
    cut: Option<(f64, f64, Option<u64>)>,
    y_dense: Vec<f64>,
}

impl BranchWatch {
    pub(crate) fn start<S: OdeSystem>(sys: &mut S, t: f64, y: &[f64]) -> Self {
        let at_start = sys.branch(t, y);
        Self {
            at_start,
            at_end: at_start,
            cut: None,
            y_dense: vec![0.0; y.len()],
        }
    }

    /// Does the system have branches (so its steps need dense output)?
    pub(crate) fn active(&self) -> bool {
        self.at_start.is_some()
    }

    /// The verdict on a step that passed its error test, its dense output
    /// formed. A change of branch between its ends is located by bisection
    /// on the dense output and the step cut before it; a change at either
    /// end (within the location tolerance) is taken as it is. The step that
    /// ends at a cut is not checked again: the next one starts on the branch
    /// found past the switch (chasing the switch on the shorter step's own
    /// dense output, a rounding error away, would take steps of ~1e-15 s).
    pub(crate) fn check<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &Workspace,
        step: Step,
    ) -> Verdict {
        let Some(start) = self.at_start else {
            return Verdict::Take;
        };
        let Step { t, t_new, hs, y } = step;
        let tol = LOCATE_FRACTION * hs.abs() + 16.0 * f64::EPSILON * t.abs();
        if let Some((before, after, past)) = self.cut.take() {
            if (t_new - before).abs() <= tol {
                self.at_end = past;
                return Verdict::TakeAndRestartAt(after);
            }
        }
        self.at_end = sys.branch(t_new, &ws.y_new);
        if self.at_end == Some(start) {
            return Verdict::Take;
        }
        let (mut before, mut after, mut past) = (t, t_new, self.at_end);
        while (after - before).abs() > tol {
            let mid = 0.5 * (before + after);
            ws.dense(t, hs, y, mid, &mut self.y_dense);
            let branch = sys.branch(mid, &self.y_dense);
            if branch == Some(start) {
                before = mid;
            } else {
                (after, past) = (mid, branch);
            }
        }
        if (before - t).abs() <= tol || (t_new - after).abs() <= tol {
            return Verdict::Take;
        }
        self.cut = Some((before, after, past));
        Verdict::CutAt(before)
    }

    /// The checked step is taken: its end's branch is the next step's start.
    pub(crate) fn advance(&mut self) {
        self.at_start = self.at_end;
    }
}
