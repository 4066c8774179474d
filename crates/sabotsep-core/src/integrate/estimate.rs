//! The step's scaled local error from the tableau's error rows (model.md §3.3).

use super::norm::{scaled_error, Atol, ErrorNorm};
use super::options::Propagate;
use super::tableau::{ErrorEstimate, Tableau, COMBINED_853_WEIGHT};

/// The weights whose stage sums are the error vectors, and how their norms
/// combine into one.
#[derive(Debug, Clone)]
pub(crate) struct ErrorRows {
    /// b − b̂: the step's `err` vector.
    pub(crate) first: Vec<f64>,
    /// b − b̂₂ for DOP853's combination: the step's `err2` vector.
    pub(crate) second: Option<Vec<f64>>,
}

impl ErrorRows {
    /// The rows for a solve propagating `propagate`. DOP853's combination
    /// estimates the error of the higher solution; carrying the lower one,
    /// its own estimate b − b̂ is used alone.
    pub(crate) fn new(tab: &Tableau, propagate: Propagate) -> Self {
        let diff = |w: &[f64]| -> Vec<f64> { tab.b().iter().zip(w).map(|(b, x)| b - x).collect() };
        let second = match (tab.estimate(), propagate) {
            (ErrorEstimate::Combined853 { bhat2, .. }, Propagate::Higher) => Some(diff(bhat2)),
            _ => None,
        };
        Self {
            first: diff(tab.bhat()),
            second,
        }
    }

    /// Zero weights: fixed steps estimate nothing.
    pub(crate) fn none(stages: usize) -> Self {
        Self {
            first: vec![0.0; stages],
            second: None,
        }
    }

    /// The order k of the estimate, err = O(h^k) (the controller's 1/k).
    pub(crate) fn order(&self, tab: &Tableau) -> u32 {
        if self.second.is_some() {
            tab.estimate_order()
        } else {
            tab.lower_order() + 1
        }
    }

    /// The scaled error of a step from y to y_new and the component that
    /// dominates it; E₁²/√(E₁² + 0.01 E₂²) for the combination.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn scaled(
        &self,
        norm: ErrorNorm,
        err: &[f64],
        err2: &[f64],
        y: &[f64],
        y_new: &[f64],
        rtol: f64,
        atol: &Atol,
    ) -> (f64, usize) {
        let (e1, worst) = scaled_error(norm, err, y, y_new, rtol, atol);
        if self.second.is_none() || !e1.is_finite() {
            return (e1, worst);
        }
        let (e2, worst2) = scaled_error(norm, err2, y, y_new, rtol, atol);
        if !e2.is_finite() {
            return (e2, worst2);
        }
        let denominator = (e1 * e1 + COMBINED_853_WEIGHT * e2 * e2).sqrt();
        let combined = if denominator > 0.0 {
            e1 * e1 / denominator
        } else {
            0.0
        };
        (combined, worst)
    }
}
