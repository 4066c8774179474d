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

/// The kind of a run's failure, so that a table of many runs can be
/// classified without reading the messages: the `SimError` variant of a
/// problem the core refused, a run that stopped early, or an internal error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    InvalidField,
    MissingField,
    ProblemJson,
    PetalGeometry,
    FlowModel,
    Tableau,
    /// The problem was valid; the run stopped before its end (a petal
    /// struck the rod, a model failed at some t, the integration failed).
    Run,
    /// A panic caught at the batch boundary.
    Internal,
}

impl ErrorKind {
    /// The kind's name in tables (`error_kind`).
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::InvalidField => "invalid_field",
            ErrorKind::MissingField => "missing_field",
            ErrorKind::ProblemJson => "problem_json",
            ErrorKind::PetalGeometry => "petal_geometry",
            ErrorKind::FlowModel => "flow_model",
            ErrorKind::Tableau => "tableau",
            ErrorKind::Run => "run",
            ErrorKind::Internal => "internal",
        }
    }
}

impl SimError {
    pub fn kind(&self) -> ErrorKind {
        match self {
            SimError::InvalidField { .. } => ErrorKind::InvalidField,
            SimError::MissingField { .. } => ErrorKind::MissingField,
            SimError::Json(_) => ErrorKind::ProblemJson,
            SimError::Geometry(_) => ErrorKind::PetalGeometry,
            SimError::Model(_) => ErrorKind::FlowModel,
            SimError::Tableau(_) => ErrorKind::Tableau,
        }
    }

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
