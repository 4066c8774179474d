//! The interface a simulation implements to be integrated (model.md §3.1).

use thiserror::Error;

/// A failure reported by a right-hand side; the solver stops and reports it
/// with the time at which it happened.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("right-hand side failed: {message}")]
pub struct RhsError {
    pub message: String,
}

impl RhsError {
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// Which sign changes of an event function count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to positive.
    Rising,
    /// g goes from positive to negative.
    Falling,
    /// Either.
    Both,
}

/// Description of one event function g_i(t, y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSpec {
    pub name: &'static str,
    pub direction: Direction,
    /// Stop the integration at the first such event.
    pub terminal: bool,
}

/// A first-order system y' = f(t, y) with optional event functions.
///
/// Events are methods of the system so that they see the same model state as
/// the right-hand side.
pub trait OdeSystem {
    fn dim(&self) -> usize;
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError>;
    /// Event specifications; `events` writes one value per spec.
    fn event_specs(&self) -> &[EventSpec] {
        &[]
    }
    fn events(&mut self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
    /// Event `i`'s function alone at (t, y), what a root search reads; `g`
    /// has room for every event's. The default evaluates them all; a system
    /// whose functions cost differently may compute only this one (the same
    /// value `events` gives).
    fn event(&mut self, t: f64, y: &[f64], i: usize, g: &mut [f64]) -> f64 {
        self.events(t, y, g);
        g[i]
    }
    /// How many parts of the right-hand side switch branch on their own
    /// (the petals of a coupled discard, say): a probe while a switch is
    /// located evaluates only the parts that switched (model.md §3.9).
    fn branch_parts(&self) -> usize {
        1
    }
    /// Which smooth branch of its formulas part `part` of the right-hand
    /// side takes at (t, y), as a token; `None` (the default) for one smooth
    /// everywhere. The solver ends a step where a token changes, so that no
    /// step straddles a kink or a jump of f (model.md §3.9).
    fn branch(&mut self, _t: f64, _y: &[f64], _part: usize) -> Option<u64> {
        None
    }
    /// Hold each part on the branch its token names (`None`: each follows
    /// its state again): f then continues that piece's formulas smoothly
    /// past its switches, so a step is smooth across them (model.md §3.9).
    /// The solver holds the branches of each step's start; `branch` still
    /// names the branch the state is on. The default holds nothing.
    fn hold_branches(&mut self, _tokens: Option<&[u64]>) {}
    /// Whether a held f continues part `part` smoothly from branch `from`
    /// across the switch to `to`: a step over that switch is then ended at
    /// it on its own dense output, not taken again (model.md §3.9).
    fn holds_across(&self, _part: usize, _from: u64, _to: u64) -> bool {
        false
    }
    /// The earliest time since the last call at which an evaluation found
    /// a part's state off the branch it was held on, if any (the solver asks
    /// after each step: a held f would otherwise carry a step across two
    /// switches unseen, model.md §3.9). The default holds nothing.
    fn left_held_branch(&mut self) -> Option<f64> {
        None
    }
}
