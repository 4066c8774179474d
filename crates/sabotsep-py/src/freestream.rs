//! Binding of `sabotsep_core::freestream`: the range air's derived state.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sabotsep_core::freestream::{self as core, FreestreamError};

fn to_py(e: FreestreamError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// ρ = p / (R T), kg/m³ (SI in and out).
#[pyfunction]
fn freestream_density(pressure: f64, gas_constant: f64, temperature: f64) -> PyResult<f64> {
    core::density(pressure, gas_constant, temperature).map_err(to_py)
}

/// T = p / (ρ R), K.
#[pyfunction]
fn freestream_temperature(pressure: f64, gas_constant: f64, density: f64) -> PyResult<f64> {
    core::temperature(pressure, gas_constant, density).map_err(to_py)
}

/// a = √(γ p / ρ), m/s.
#[pyfunction]
fn freestream_speed_of_sound(gamma: f64, pressure: f64, density: f64) -> PyResult<f64> {
    core::speed_of_sound(gamma, pressure, density).map_err(to_py)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(freestream_density, m)?)?;
    m.add_function(wrap_pyfunction!(freestream_temperature, m)?)?;
    m.add_function(wrap_pyfunction!(freestream_speed_of_sound, m)?)?;
    Ok(())
}
