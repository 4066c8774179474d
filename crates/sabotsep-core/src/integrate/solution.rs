//! What a solve returns: the trajectory, its events and counts, or an error
//! with the partial trajectory (model.md §3.3).

use thiserror::Error;

use super::events::EventHit;
use super::system::RhsError;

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
    /// Steps that passed their error test but were cut short at a change of
    /// the right-hand side's branch and taken again (model.md §3.9).
    pub n_cut: usize,
    pub n_fevals: usize,
    /// Branch evaluations (one part's load each) of the switch checks and
    /// their location (model.md §3.9), not in `n_fevals`.
    pub n_branch_evals: usize,
    /// Steps (of `n_steps`) taken with the short-step pair between nearby
    /// switches (model.md §3.9, *Short steps*).
    pub n_short: usize,
    pub step_log: Vec<StepRecord>,
}

impl Solution {
    pub(crate) fn empty(dim: usize) -> Self {
        Self {
            t: Vec::new(),
            y: Vec::new(),
            dim,
            events: Vec::new(),
            status: Status::Finished,
            n_steps: 0,
            n_rejected: 0,
            n_cut: 0,
            n_fevals: 0,
            n_branch_evals: 0,
            n_short: 0,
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
    pub(crate) fn push(&mut self, t: f64, y: &[f64]) {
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

impl SolveError {
    /// Where the integration stopped (none for an input refused before it
    /// started).
    pub fn t(&self) -> Option<f64> {
        match self {
            SolveError::InvalidInput { .. } => None,
            SolveError::StepTooSmall { t, .. }
            | SolveError::MaxSteps { t, .. }
            | SolveError::NonFinite { t, .. }
            | SolveError::Rhs { t, .. } => Some(*t),
        }
    }
}

/// An error together with everything computed up to it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{error}")]
pub struct SolveFailure {
    pub error: SolveError,
    pub partial: Solution,
}
