//! The core's problem errors as Python exceptions: one class per kind, each a
//! `ProblemError` (so `except ProblemError` keeps catching all of them),
//! carrying the field, value and expectation where the core names them.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sabotsep_core::sim::SimError;

pyo3::create_exception!(
    _core,
    ProblemError,
    PyValueError,
    "The problem handed to the core is invalid."
);
pyo3::create_exception!(
    _core,
    InvalidFieldError,
    ProblemError,
    "A problem field refused: attributes field, value (None when missing) and expected."
);
pyo3::create_exception!(
    _core,
    ProblemJsonError,
    ProblemError,
    "Text that is not a problem (not JSON, or the wrong shape or types)."
);
pyo3::create_exception!(
    _core,
    PetalGeometryError,
    ProblemError,
    "A petal geometry that cannot be built."
);
pyo3::create_exception!(
    _core,
    FlowModelError,
    ProblemError,
    "A flow model that cannot be formed for the problem's inputs."
);

fn invalid_field(field: &str, value: Option<&str>, expected: &str, message: String) -> PyErr {
    let err = InvalidFieldError::new_err(message);
    Python::attach(|py| {
        let v = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail in practice;
        // if it did, the message still says everything.
        let _ = v.setattr("field", field);
        let _ = v.setattr("value", value);
        let _ = v.setattr("expected", expected);
    });
    err
}

/// The Python exception for a core problem error.
pub fn problem_error(e: SimError) -> PyErr {
    let message = e.to_string();
    match &e {
        SimError::InvalidField {
            field,
            value,
            expected,
        } => invalid_field(field, Some(value), expected, message),
        SimError::MissingField { field, expected } => invalid_field(field, None, expected, message),
        SimError::Tableau(t) => invalid_field("solver.method", None, &t.to_string(), message),
        SimError::Json(_) => ProblemJsonError::new_err(message),
        SimError::Geometry(_) => PetalGeometryError::new_err(message),
        SimError::Model(_) => FlowModelError::new_err(message),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ProblemError", py.get_type::<ProblemError>())?;
    m.add("InvalidFieldError", py.get_type::<InvalidFieldError>())?;
    m.add("ProblemJsonError", py.get_type::<ProblemJsonError>())?;
    m.add("PetalGeometryError", py.get_type::<PetalGeometryError>())?;
    m.add("FlowModelError", py.get_type::<FlowModelError>())?;
    Ok(())
}
