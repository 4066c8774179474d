//! Binding of the core's simulation: JSON problem in, columns out.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sabotsep_core::integrate::{self, OdeSystem};
use sabotsep_core::sim::symmetric::{free_scales, rest_state, solve_plain, FreePhase};
use sabotsep_core::sim::{self, summary, Outcome, Problem, Regime, RunSummary};

use crate::errors::problem_error;

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A text column as codes into its list of names (first appearance order):
/// Python turns it into a string array in one indexing step, instead of one
/// string object per row.
fn coded<'a>(names: impl Iterator<Item = &'a str>) -> (Vec<&'a str>, Vec<i64>) {
    let mut table: Vec<&str> = Vec::new();
    let codes = names
        .map(|name| {
            let at = table.iter().position(|&n| n == name).unwrap_or_else(|| {
                table.push(name);
                table.len() - 1
            });
            at as i64
        })
        .collect();
    (table, codes)
}

fn outcome_to_dict<'py>(py: Python<'py>, out: Outcome) -> PyResult<Bound<'py, PyDict>> {
    let tr = out.trajectory;
    let d = PyDict::new(py);
    let cols = PyDict::new(py);
    let text = PyDict::new(py);
    let body = tr.body.iter().map(|&b| b as i64).collect::<Vec<_>>();
    cols.set_item("body", body.into_pyarray(py))?;
    text.set_item("body", PyList::new(py, &tr.bodies)?)?;
    let (regimes, codes) = coded(tr.regime.iter().copied());
    cols.set_item("regime", codes.into_pyarray(py))?;
    text.set_item("regime", PyList::new(py, regimes)?)?;
    d.set_item("text_columns", text)?;
    for (name, values) in tr.columns {
        cols.set_item(name, array(py, values))?;
    }
    d.set_item("columns", cols)?;
    d.set_item("bodies", PyList::new(py, &tr.bodies)?)?;
    let steps = PyDict::new(py);
    steps.set_item("t_s", array(py, tr.steps.iter().map(|s| s.t).collect()))?;
    steps.set_item("dt_s", array(py, tr.steps.iter().map(|s| s.dt).collect()))?;
    steps.set_item(
        "error",
        array(py, tr.steps.iter().map(|s| s.error).collect()),
    )?;
    steps.set_item(
        "accepted",
        PyList::new(py, tr.steps.iter().map(|s| s.accepted))?,
    )?;
    steps.set_item(
        "regime",
        PyList::new(py, tr.steps.iter().map(|s| s.regime.name()))?,
    )?;
    d.set_item("step_log", steps)?;
    let events = PyList::empty(py);
    for e in &tr.events {
        let ev = PyDict::new(py);
        ev.set_item("name", &e.name)?;
        ev.set_item("t_s", e.t)?;
        events.append(ev)?;
    }
    d.set_item("events", events)?;
    d.set_item("n_steps", tr.n_steps)?;
    d.set_item("n_rejected", tr.n_rejected)?;
    d.set_item("n_cut", tr.n_cut)?;
    d.set_item("n_fevals", tr.n_fevals)?;
    d.set_item("n_branch_evals", tr.n_branch_evals)?;
    d.set_item("error", out.error)?;
    Ok(d)
}

/// A number of the summary: None where it is not reached or not defined.
fn reached(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The run's one summary (core `sim::summary`, model.md §7.5.1) as the
/// nested dict summary.json holds.
pub fn summary_to_dict<'py>(py: Python<'py>, s: &RunSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "status",
        if s.error.is_some() {
            "failed"
        } else {
            "finished"
        },
    )?;
    d.set_item("error", s.error.clone())?;
    d.set_item("n_steps", s.n_steps)?;
    d.set_item("n_rejected", s.n_rejected)?;
    d.set_item("n_cut", s.n_cut)?;
    d.set_item("n_fevals", s.n_fevals)?;
    d.set_item("n_branch_evals", s.n_branch_evals)?;
    let events = PyList::empty(py);
    for e in &s.events {
        let ev = PyDict::new(py);
        ev.set_item("name", &e.name)?;
        ev.set_item("t_s", e.t_s)?;
        ev.set_item("x_m", e.x_m)?;
        events.append(ev)?;
    }
    d.set_item("events", events)?;
    let petals = PyDict::new(py);
    for p in &s.petals {
        let e = PyDict::new(py);
        e.set_item("lift_off_t_s", reached(p.lift_off_t_s))?;
        e.set_item("free_flight_t_s", reached(p.free_flight_t_s))?;
        e.set_item("free_flight_x_m", reached(p.free_flight_x_m))?;
        petals.set_item(&p.body, e)?;
    }
    d.set_item("petals", petals)?;
    for (name, value) in [
        ("lift_off_first_t_s", s.lift_off_first_t_s),
        ("lift_off_last_t_s", s.lift_off_last_t_s),
        ("free_flight_first_t_s", s.free_flight_first_t_s),
        ("free_flight_last_t_s", s.free_flight_last_t_s),
        ("free_flight_first_x_m", s.free_flight_first_x_m),
        ("free_flight_last_x_m", s.free_flight_last_x_m),
        ("end_t_s", s.end_t_s),
        ("min_clearance_m", s.min_clearance_m),
    ] {
        d.set_item(name, reached(value))?;
    }
    let finals = PyDict::new(py);
    for f in &s.finals {
        let e = PyDict::new(py);
        for (name, value) in [
            ("t_s", f.t_s),
            ("x_m", f.x_m),
            ("r_m", f.r_m),
            ("dr_m", f.dr_m),
            ("alpha_deg", f.alpha_deg),
            ("vr_m_s", f.vr_m_s),
        ] {
            e.set_item(name, value)?;
        }
        finals.set_item(&f.body, e)?;
    }
    d.set_item("final", finals)?;
    let rod = &s.rod;
    let [vy, vz] = rod.transverse_velocity_m_s;
    let [wy, wz] = rod.angular_rate_rad_s;
    for (name, magnitude, y, z) in [
        (
            "rod_transverse_velocity_m_s",
            rod.transverse_speed(),
            vy,
            vz,
        ),
        ("rod_angular_rate_rad_s", rod.transverse_rate(), wy, wz),
    ] {
        let e = PyDict::new(py);
        e.set_item("magnitude", magnitude)?;
        e.set_item("Y", y)?;
        e.set_item("Z", z)?;
        d.set_item(name, e)?;
    }
    d.set_item("rod_jump_angle_rad", rod.jump_angle_rad)?;
    Ok(d)
}

/// Run a problem given as the case layer's JSON; returns the columns (the
/// text columns `body` and `regime` as codes into `text_columns`), step log,
/// events, counts and the run's summary. The GIL is released while the core runs.
#[pyfunction]
fn simulate<'py>(py: Python<'py>, problem_json: &str) -> PyResult<Bound<'py, PyDict>> {
    let problem = Problem::from_json(problem_json).map_err(problem_error)?;
    let (outcome, summary) = py.detach(|| {
        let outcome = sim::simulate(&problem);
        let summary = summary::of_outcome(&problem, &outcome, &[]);
        (outcome, summary)
    });
    let d = outcome_to_dict(py, outcome)?;
    d.set_item("summary", summary_to_dict(py, &summary)?)?;
    Ok(d)
}

/// Times, row-major states and the evaluation count of an integration.
type Trace<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, usize);

/// One phase of a petal's motion as a plain ODE y' = f(t, y), so that any
/// integrator (SciPy's, for the benchmark) can drive the core's right-hand
/// side; `solve` integrates the same ODE with the core's integrator.
#[pyclass(module = "sabotsep._core", name = "PetalOde")]
struct PetalOde {
    problem: Problem,
    regime: Regime,
    on_rod: bool,
}

/// The phase's right-hand side without its events: the same ODE SciPy sees.
fn phase(p: &Problem, regime: Regime, on_rod: bool) -> FreePhase<'_> {
    FreePhase::without_events(p, regime, on_rod)
}

#[pymethods]
impl PetalOde {
    #[new]
    #[pyo3(signature = (problem_json, regime = "interaction", on_rod = true))]
    fn new(problem_json: &str, regime: &str, on_rod: bool) -> PyResult<Self> {
        let problem = Problem::from_json(problem_json).map_err(problem_error)?;
        let regime = match regime {
            "interaction" => Regime::Interaction,
            "free_flight" => Regime::FreeFlight,
            other => {
                return Err(PyValueError::new_err(format!(
                    "regime = {other:?}: expected \"interaction\" or \"free_flight\""
                )))
            }
        };
        Ok(Self {
            problem,
            regime,
            on_rod,
        })
    }

    /// The state at rest on the rod, t = 0.
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut y = vec![0.0; self.problem.attitude.state_len()];
        rest_state(&self.problem)
            .pack(self.problem.attitude, &mut y)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(array(py, y))
    }

    /// Absolute-tolerance scale of each state component (model.md §7.3.3).
    fn scales<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, free_scales(&self.problem))
    }

    /// f(t, y).
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = y.as_slice()?;
        let mut sys = phase(&self.problem, self.regime, self.on_rod);
        if y.len() != sys.dim() {
            return Err(PyValueError::new_err(format!(
                "y has {} components, expected {}",
                y.len(),
                sys.dim()
            )));
        }
        let mut dy = vec![0.0; y.len()];
        sys.rhs(t, y, &mut dy)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(array(py, dy))
    }

    /// Integrate this ODE (without the phase's events) from the rest state to `t_end` with a
    /// built-in tableau; returns (t, y, n_fevals). The GIL is released.
    #[pyo3(signature = (t_end, method = "rkf78", rtol = 1e-8, atol = 1e-8, max_step = f64::INFINITY))]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        method: &str,
        rtol: f64,
        atol: f64,
        max_step: f64,
    ) -> PyResult<Trace<'py>> {
        let tab = integrate::builtin(method).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let (p, regime, on_rod) = (&self.problem, self.regime, self.on_rod);
        let sol = py
            .detach(move || {
                solve_plain(phase(p, regime, on_rod), &tab, t_end, rtol, atol, max_step)
            })
            .map_err(|f| PyRuntimeError::new_err(f.error.to_string()))?;
        Ok((array(py, sol.t), array(py, sol.y), sol.n_fevals))
    }
}

/// Relative differences of the given mass properties from those of the
/// petal's geometry at the case's density, or None (core `sim::mass_check`).
#[pyfunction]
fn mass_check<'py>(py: Python<'py>, problem_json: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
    let Some(c) = sim::mass_check(problem_json).map_err(problem_error)? else {
        return Ok(None);
    };
    let d = PyDict::new(py);
    d.set_item("density_kg_m3", c.density)?;
    d.set_item("matching_density_kg_m3", c.matching_density)?;
    for (name, value) in [
        ("mass", c.mass),
        ("cg_radius", c.ebar),
        ("cg_axial", c.zbar),
        ("ixx", c.ixx),
        ("iyy", c.iyy),
        ("izz", c.izz),
        ("iyz", c.iyz),
    ] {
        d.set_item(name, value)?;
    }
    d.set_item("side_face_area", c.side_area)?;
    Ok(Some(d))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(mass_check, m)?)?;
    m.add_class::<PetalOde>()?;
    // The one home of the limit, for the case layer's own check.
    m.add(
        "MAX_SCOOP_SEGMENTS",
        sabotsep_core::geometry::MAX_SCOOP_SEGMENTS,
    )?;
    Ok(())
}
