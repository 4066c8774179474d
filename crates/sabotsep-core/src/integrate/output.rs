//! Where a solve reports its solution: at every step's end, or at the
//! requested times `t_eval` on the steps' dense output (model.md §3.5).

use super::events::Step;
use super::solution::Solution;
use super::stepper::Workspace;

pub(crate) struct Output<'a> {
    t_eval: Option<&'a [f64]>,
    /// Index of the next requested time.
    next: usize,
    y_dense: Vec<f64>,
}

impl<'a> Output<'a> {
    pub(crate) fn new(t_eval: Option<&'a [f64]>, n: usize, sol: &mut Solution) -> Self {
        if let Some(te) = t_eval {
            sol.t.reserve(te.len());
            sol.y.reserve(te.len() * n);
        }
        Self {
            t_eval,
            next: 0,
            y_dense: vec![0.0; n],
        }
    }

    /// The initial point (and every requested time equal to it).
    pub(crate) fn start(&mut self, sol: &mut Solution, t0: f64, y0: &[f64]) {
        match self.t_eval {
            None => sol.push(t0, y0),
            Some(te) => {
                while self.next < te.len() && te[self.next] == t0 {
                    sol.push(t0, y0);
                    self.next += 1;
                }
            }
        }
    }

    /// Whether a requested time falls inside the step (t, t_new) of
    /// direction `dir`: its row needs the dense output.
    pub(crate) fn wants_inside(&self, t_new: f64, dir: f64) -> bool {
        self.t_eval
            .and_then(|te| te.get(self.next))
            .is_some_and(|&tt| (t_new - tt) * dir > 0.0)
    }

    /// The requested times of an accepted step up to `t_out_end` (its end, or
    /// a terminal event inside it), from the step's dense output; a time at
    /// the step's end takes the step's own value.
    pub(crate) fn within_step(
        &mut self,
        sol: &mut Solution,
        ws: &Workspace,
        step: Step,
        t_out_end: f64,
    ) {
        let Some(te) = self.t_eval else { return };
        let Step {
            t,
            t_new,
            hs,
            y,
            y_end,
        } = step;
        let dir = hs.signum();
        while self.next < te.len() && (t_out_end - te[self.next]) * dir >= 0.0 {
            let tt = te[self.next];
            if tt == t_new {
                sol.push(tt, y_end);
            } else {
                ws.dense(t, hs, y, tt, &mut self.y_dense);
                sol.push(tt, &self.y_dense);
            }
            self.next += 1;
        }
    }

    /// A point the integration reached (a step's end, or the terminal
    /// event's): reported when no times were requested.
    pub(crate) fn reached(&self, sol: &mut Solution, t: f64, y: &[f64]) {
        if self.t_eval.is_none() {
            sol.push(t, y);
        }
    }
}
