//! Thin PyO3 binding of sabotsep-core: converts types, maps errors, releases the GIL.
//! No physics here: one file per core module, each with a `register` function.

use pyo3::prelude::*;

mod analytic;
mod batch;
mod deck;
mod errors;
mod freestream;
mod gas;
mod integrate;
mod models;
mod sim;
mod view;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    analytic::register(m)?;
    batch::register(m)?;
    deck::register(m)?;
    errors::register(m)?;
    freestream::register(m)?;
    gas::register(m)?;
    integrate::register(m)?;
    models::register(m)?;
    sim::register(m)?;
    view::register(m)?;
    Ok(())
}
