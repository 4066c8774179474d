//! Why a problem cannot be built, by kind, so callers (the Python binding, a
//! Monte Carlo table) can classify a failure without reading its text.

use thiserror::Error;

use crate::aero::AeroError;
use crate::geometry::GeometryError;
use crate::integrate::TableauError;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// A field whose value is refused: the field path, the value as given
    /// and what was expected.
    #[error("{field} = {value}: expected {expected}")]
    InvalidField {
        field: String,
        value: String,
        expected: String,
    },
    /// A field the problem needs but does not give.
    #[error("{field} is missing: expected {expected}")]
    MissingField { field: String, expected: String },
    /// Text that is not a problem at all (not JSON, wrong shape or types).
    #[error("problem JSON: {0}")]
    Json(String),
    #[error("petal geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// A flow model that cannot be formed for these inputs.
    #[error("flow model: {0}")]
    Model(#[from] AeroError),
    #[error("solver.method: {0}")]
    Tableau(#[from] TableauError),
}

impl SimError {
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        SimError::InvalidField {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}
