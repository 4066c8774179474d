//! Binding of the core's model choices: their names, the presets, and the
//! choices a problem resolves to, so the case layer repeats none of them.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sabotsep_core::models::{all_choices, Choice, Preset};
use sabotsep_core::sim::ProblemSpec;

use crate::errors::problem_error;

fn from_json<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).expect("the core's model types serialise");
    py.import("json")?.call_method1("loads", (text,))
}

/// {"models.newtonian": ["modified", "straight"], ...}: every choice's valid names.
#[pyfunction]
fn model_choices(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (field, names) in all_choices() {
        d.set_item(field, names)?;
    }
    Ok(d)
}

/// {"modified": {"models": {...}, "solver": {"method", "controller"}}, ...}:
/// each preset's complete model set.
#[pyfunction]
fn presets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for &p in Preset::ALL {
        let set = PyDict::new(py);
        set.set_item("models", from_json(py, &p.models())?)?;
        set.set_item("solver", from_json(py, &p.solver())?)?;
        d.set_item(p.name(), set)?;
    }
    Ok(d)
}

/// Every choice a problem (the case layer's JSON) runs with, the preset expanded.
#[pyfunction]
fn run_choices<'py>(py: Python<'py>, problem_json: &str) -> PyResult<Bound<'py, PyAny>> {
    let spec = ProblemSpec::from_json(problem_json).map_err(problem_error)?;
    from_json(py, &spec.choices())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(model_choices, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(run_choices, m)?)?;
    Ok(())
}
