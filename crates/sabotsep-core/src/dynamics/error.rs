//! Errors of the rigid-body dynamics (model.md §4).

use super::state::AttitudeForm;
use crate::finite::first_non_finite;
use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    #[error("{what} for the {form:?} form must have {expected} entries, got {got}")]
    Length {
        what: &'static str,
        form: AttitudeForm,
        expected: usize,
        got: usize,
    },
    #[error("{quantity} must be finite, got {value} at component {index}")]
    NonFinite {
        quantity: &'static str,
        index: usize,
        value: f64,
    },
    #[error("attitude quaternion norm must be positive and finite, got {norm}")]
    QuaternionNorm { norm: f64 },
    #[error(
        "3-1-3 Euler angles are singular: θ = {theta} rad gives |sin θ| = {sin_theta:e}, \
         expected at least {limit:e}; use the quaternion form near θ = 0 or π"
    )]
    EulerSingular {
        theta: f64,
        sin_theta: f64,
        limit: f64,
    },
    #[error(
        "the planar form holds motion in the body's plane of symmetry (x = 0) only: \
         {component} is {value}, expected 0"
    )]
    NotPlanar { component: &'static str, value: f64 },
    #[error("pivot contact normal must be a non-zero finite vector, got norm {norm}")]
    ContactNormal { norm: f64 },
}

/// Error unless every component of `values` is finite.
pub(crate) fn check_finite(quantity: &'static str, values: &[f64]) -> Result<(), DynamicsError> {
    match first_non_finite(values) {
        None => Ok(()),
        Some(index) => Err(DynamicsError::NonFinite {
            quantity,
            index,
            value: values[index],
        }),
    }
}
