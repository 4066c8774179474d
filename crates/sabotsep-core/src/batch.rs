//! Batch runs (model.md §12): many independent problems over a rayon pool,
//! each reported by the run's one summary (`sim::summary`). A failed run
//! records its error and never stops the batch.

use std::panic::{self, AssertUnwindSafe};

use rayon::prelude::*;
use thiserror::Error;

use crate::sim::error::ErrorKind;
pub use crate::sim::summary::{RunSummary, StationSummary};
use crate::sim::{self, summary, Problem, ProblemSpec};

#[derive(Debug, Error, Clone, PartialEq)]
pub enum BatchError {
    #[error("threads = {0}: expected at least 1 thread")]
    Threads(usize),
    #[error("station x = {0} m: expected a finite downrange distance ≥ 0")]
    Station(f64),
    #[error("thread pool: {0}")]
    Pool(String),
}

/// What every run reports besides its fixed outputs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchOptions {
    /// Downrange distances x = V t (m) at which the petals' radial and
    /// angular displacement are reported.
    pub stations_m: Vec<f64>,
    /// Worker threads; `None` uses rayon's global pool.
    pub threads: Option<usize>,
    /// Output each run only at the stations' times and its end, not on the
    /// grid: the station values, events and final states are those of the
    /// full run (the same steps), read from the steps' dense output at the
    /// station instead of between grid rows; `min_clearance_m` is NaN. The
    /// output table a run builds (loads at every row) is most of a
    /// symmetric run's cost.
    pub stations_only: bool,
}

fn check(options: &BatchOptions) -> Result<(), BatchError> {
    if let Some(&x) = options
        .stations_m
        .iter()
        .find(|x| !(x.is_finite() && **x >= 0.0))
    {
        return Err(BatchError::Station(x));
    }
    match options.threads {
        Some(0) => Err(BatchError::Threads(0)),
        _ => Ok(()),
    }
}

/// Run `n` jobs in order over the pool the options ask for.
fn run_pool<T: Sync, F>(
    items: &[T],
    options: &BatchOptions,
    f: F,
) -> Result<Vec<RunSummary>, BatchError>
where
    F: Fn(&T) -> RunSummary + Sync + Send,
{
    check(options)?;
    let work = || items.par_iter().map(&f).collect::<Vec<_>>();
    match options.threads {
        None => Ok(work()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(work))
            .map_err(|e| BatchError::Pool(e.to_string())),
    }
}

/// Run validated-on-the-way specs; results in input order.
pub fn run_specs(
    specs: &[ProblemSpec],
    options: &BatchOptions,
) -> Result<Vec<RunSummary>, BatchError> {
    run_pool(specs, options, |s| {
        guarded(&options.stations_m, || match Problem::from_spec(s) {
            Ok(p) => run_with(p, options),
            Err(e) => RunSummary::failed(e.kind(), e.to_string(), &options.stations_m),
        })
    })
}

/// Run problems given as the case layer's JSON; results in input order.
pub fn run_json(
    problems: &[String],
    options: &BatchOptions,
) -> Result<Vec<RunSummary>, BatchError> {
    run_pool(problems, options, |text| {
        guarded(&options.stations_m, || match Problem::from_json(text) {
            Ok(p) => run_with(p, options),
            Err(e) => RunSummary::failed(e.kind(), e.to_string(), &options.stations_m),
        })
    })
}

/// A panic inside one run is that run's error, not the batch's end.
fn guarded(stations: &[f64], f: impl FnOnce() -> RunSummary) -> RunSummary {
    panic::catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|cause| {
        let why = cause
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| cause.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "unknown".into());
        let message = format!("internal error (panic): {why}");
        RunSummary::failed(ErrorKind::Internal, message, stations)
    })
}

/// One run of a batch, with the outputs the options ask for.
fn run_with(mut problem: Problem, options: &BatchOptions) -> RunSummary {
    if options.stations_only {
        problem.output_at = Some(station_times(&options.stations_m, problem.flow.velocity));
    }
    run_problem(&problem, &options.stations_m)
}

/// t = x / V of each station (x = V t, model.md §1.2), increasing.
fn station_times(stations_m: &[f64], velocity: f64) -> Vec<f64> {
    let mut times: Vec<f64> = stations_m.iter().map(|x| x / velocity).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// Simulate one problem and summarise it (model.md §7.5.1).
pub fn run_problem(problem: &Problem, stations: &[f64]) -> RunSummary {
    summary::of_outcome(problem, &sim::simulate(problem), stations)
}
