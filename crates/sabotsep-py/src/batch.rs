//! Binding of the core's batch runner: JSON problems in, the runs' summaries
//! (core `sim::summary`) out as columns.

use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sabotsep_core::batch::{self, BatchOptions, RunSummary, StationSummary};

fn column<'py>(
    py: Python<'py>,
    runs: &[RunSummary],
    f: impl Fn(&RunSummary) -> f64,
) -> Bound<'py, PyArray1<f64>> {
    runs.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
}

/// The scalar per-station outputs, by column name.
type StationValue = fn(&StationSummary) -> f64;
const STATION_COLUMNS: [(&str, StationValue); 6] = [
    ("dr_min_m", |s| s.dr_min_m),
    ("dr_max_m", |s| s.dr_max_m),
    ("alpha_min_deg", |s| s.alpha_min_deg),
    ("alpha_max_deg", |s| s.alpha_max_deg),
    ("rod_y_m", |s| s.rod_y_m),
    ("rod_z_m", |s| s.rod_z_m),
];

fn station_name(quantity: &str, x: f64) -> String {
    format!("{quantity}@{x}m")
}

/// The summaries as columns: one entry per run, in input order (without
/// the least clearance, which station-only runs do not compute).
fn to_columns<'py>(
    py: Python<'py>,
    runs: &[RunSummary],
    stations: &[f64],
    stations_only: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "error",
        PyList::new(py, runs.iter().map(|r| r.error.clone()))?,
    )?;
    d.set_item(
        "error_kind",
        PyList::new(py, runs.iter().map(|r| r.error_kind.map(|k| k.name())))?,
    )?;
    type RunValue = fn(&RunSummary) -> f64;
    const RUN_COLUMNS: [(&str, RunValue); 7] = [
        ("lift_off_first_t_s", |r| r.lift_off_first_t_s),
        ("lift_off_last_t_s", |r| r.lift_off_last_t_s),
        ("free_flight_first_t_s", |r| r.free_flight_first_t_s),
        ("free_flight_last_t_s", |r| r.free_flight_last_t_s),
        ("free_flight_first_x_m", |r| r.free_flight_first_x_m),
        ("free_flight_last_x_m", |r| r.free_flight_last_x_m),
        ("end_t_s", |r| r.end_t_s),
    ];
    for (name, value) in RUN_COLUMNS {
        d.set_item(name, column(py, runs, value))?;
    }
    for (j, &x) in stations.iter().enumerate() {
        for (quantity, value) in STATION_COLUMNS {
            d.set_item(
                station_name(quantity, x),
                column(py, runs, |r| value(&r.stations[j])),
            )?;
        }
        // One column per petal (petal1 first); NaN for a run with fewer
        // petals or none computed.
        let petals = runs
            .iter()
            .map(|r| r.stations[j].petal_y_m.len())
            .max()
            .unwrap_or(0);
        for k in 0..petals {
            let pick = |v: &[f64]| v.get(k).copied().unwrap_or(f64::NAN);
            d.set_item(
                station_name(&format!("petal{}_y_m", k + 1), x),
                column(py, runs, |r| pick(&r.stations[j].petal_y_m)),
            )?;
            d.set_item(
                station_name(&format!("petal{}_z_m", k + 1), x),
                column(py, runs, |r| pick(&r.stations[j].petal_z_m)),
            )?;
        }
    }
    d.set_item(
        "rod_transverse_velocity_m_s",
        column(py, runs, |r| r.rod.transverse_speed()),
    )?;
    d.set_item(
        "rod_angular_rate_rad_s",
        column(py, runs, |r| r.rod.transverse_rate()),
    )?;
    d.set_item(
        "rod_jump_angle_rad",
        column(py, runs, |r| r.rod.jump_angle_rad),
    )?;
    if !stations_only {
        d.set_item("min_clearance_m", column(py, runs, |r| r.min_clearance_m))?;
    }
    d.set_item("n_steps", column(py, runs, |r| r.n_steps as f64))?;
    d.set_item("n_rejected", column(py, runs, |r| r.n_rejected as f64))?;
    d.set_item("n_cut", column(py, runs, |r| r.n_cut as f64))?;
    d.set_item("n_fevals", column(py, runs, |r| r.n_fevals as f64))?;
    d.set_item(
        "n_branch_evals",
        column(py, runs, |r| r.n_branch_evals as f64),
    )?;
    Ok(d)
}

/// Run many problems (the case layer's JSON) over a thread pool, each
/// independent; a failed run carries its error. The GIL is released for the
/// whole batch. `stations_only`: each run outputs only at the stations and
/// its end, not on the grid (core `BatchOptions::stations_only`).
#[pyfunction]
#[pyo3(signature = (problems, stations_m = Vec::new(), threads = None, stations_only = false))]
fn simulate_batch<'py>(
    py: Python<'py>,
    problems: Vec<String>,
    stations_m: Vec<f64>,
    threads: Option<usize>,
    stations_only: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let options = BatchOptions {
        stations_m: stations_m.clone(),
        threads,
        stations_only,
    };
    let runs = py
        .detach(move || batch::run_json(&problems, &options))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    to_columns(py, &runs, &stations_m, stations_only)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_batch, m)?)?;
    Ok(())
}
