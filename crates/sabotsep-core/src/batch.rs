//! Batch runs (model.md, batch studies): many independent problems over a
//! rayon pool, one compact summary per run computed from its trajectory.
//! A failed run records its error and never stops the batch.

use std::panic::{self, AssertUnwindSafe};

use nalgebra::Vector3;
use rayon::prelude::*;
use thiserror::Error;

use crate::dynamics::attitude::EulerAngles313;
use crate::dynamics::state::BodyState;
use crate::sim::petal;
use crate::sim::trajectory::rest_to_inertial;
use crate::sim::{self, Problem, ProblemSpec, Trajectory};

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
}

/// Petal displacement at one downrange station: the least and the greatest
/// over the petals (equal for a symmetric discard); NaN beyond the run.
/// Where the bodies cross the station: the rod's cg (Y, Z) in N at
/// t = x / V, and each petal's cg (Y, Z) in N where its x = V t reaches the
/// station, in petal order (petal1 first).
#[derive(Debug, Clone, PartialEq)]
pub struct StationSummary {
    pub x_m: f64,
    pub dr_min_m: f64,
    pub dr_max_m: f64,
    pub alpha_min_deg: f64,
    pub alpha_max_deg: f64,
    pub rod_y_m: f64,
    pub rod_z_m: f64,
    pub petal_y_m: Vec<f64>,
    pub petal_z_m: Vec<f64>,
}

/// The fixed set of outputs of one run (NaN where not reached or not defined).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Why the run stopped early or could not start, if it did.
    pub error: Option<String>,
    /// Time the last petal left the rod, s.
    pub lift_off_t_s: f64,
    /// Time every petal was in free flight, s, and the distance V t, m.
    pub free_flight_t_s: f64,
    pub free_flight_x_m: f64,
    /// Last computed time, s.
    pub end_t_s: f64,
    pub stations: Vec<StationSummary>,
    /// The rod at the last computed time: transverse speed √(vY² + vZ²),
    /// transverse angular rate √(ωy² + ωz²), and the jump angle
    /// atan(v_T / (V + vX)).
    pub rod_transverse_velocity_m_s: f64,
    pub rod_angular_rate_rad_s: f64,
    pub rod_jump_angle_rad: f64,
    /// Least gap between a petal's underside and the rod surface while the
    /// petal is off the rod, m.
    pub min_clearance_m: f64,
    pub n_steps: usize,
    pub n_rejected: usize,
    pub n_fevals: usize,
}

impl RunSummary {
    /// A run that never started.
    pub fn failed(error: String, stations: &[f64]) -> Self {
        Self {
            error: Some(error),
            lift_off_t_s: f64::NAN,
            free_flight_t_s: f64::NAN,
            free_flight_x_m: f64::NAN,
            end_t_s: f64::NAN,
            stations: stations.iter().map(|&x| station_nan(x)).collect(),
            rod_transverse_velocity_m_s: f64::NAN,
            rod_angular_rate_rad_s: f64::NAN,
            rod_jump_angle_rad: f64::NAN,
            min_clearance_m: f64::NAN,
            n_steps: 0,
            n_rejected: 0,
            n_fevals: 0,
        }
    }
}

fn station_nan(x: f64) -> StationSummary {
    StationSummary {
        x_m: x,
        dr_min_m: f64::NAN,
        dr_max_m: f64::NAN,
        alpha_min_deg: f64::NAN,
        alpha_max_deg: f64::NAN,
        rod_y_m: f64::NAN,
        rod_z_m: f64::NAN,
        petal_y_m: Vec::new(),
        petal_z_m: Vec::new(),
    }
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
            Ok(p) => run_problem(&p, &options.stations_m),
            Err(e) => RunSummary::failed(e.to_string(), &options.stations_m),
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
            Ok(p) => run_problem(&p, &options.stations_m),
            Err(e) => RunSummary::failed(e.to_string(), &options.stations_m),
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
        RunSummary::failed(format!("internal error (panic): {why}"), stations)
    })
}

/// Simulate one problem and summarise it.
pub fn run_problem(problem: &Problem, stations: &[f64]) -> RunSummary {
    let out = sim::simulate(problem);
    let mut s = summarise(problem, &out.trajectory, stations);
    s.error = out.error;
    s
}

/// The fixed outputs of a trajectory (error left `None`).
pub fn summarise(problem: &Problem, tr: &Trajectory, stations: &[f64]) -> RunSummary {
    let velocity = problem.flow.velocity;
    let petals = petal_rows(tr);
    let t = tr.column("t_s").unwrap_or(&[]);
    let regime = &tr.regime;

    // Free flight of all petals: each must have reached it; the last event
    // (exact, located) gives the time, else the first output in free flight.
    let mut free_each = Vec::new();
    for (_, rows) in &petals {
        free_each.push(
            rows.iter()
                .find(|&&i| regime[i] == "free_flight")
                .map(|&i| t[i]),
        );
    }
    let free_flight_t_s = if !free_each.is_empty() && free_each.iter().all(Option::is_some) {
        last_event(tr, "free_flight")
            .unwrap_or_else(|| free_each.iter().flatten().fold(f64::NAN, |a, &b| a.max(b)))
    } else {
        f64::NAN
    };
    let lift_off_t_s = last_event(tr, "lift_off").unwrap_or(f64::NAN);

    let rod = rod_rows(tr);
    let stations = stations
        .iter()
        .map(|&x| station(tr, &petals, &rod, velocity, x))
        .collect();
    let (rod_v, rod_w, rod_jump) = rod_disturbance(tr, velocity);
    RunSummary {
        error: None,
        lift_off_t_s,
        free_flight_t_s,
        free_flight_x_m: velocity * free_flight_t_s,
        end_t_s: t.iter().copied().fold(f64::NAN, f64::max),
        stations,
        rod_transverse_velocity_m_s: rod_v,
        rod_angular_rate_rad_s: rod_w,
        rod_jump_angle_rad: rod_jump,
        min_clearance_m: min_clearance(problem, tr, &petals),
        n_steps: tr.n_steps,
        n_rejected: tr.n_rejected,
        n_fevals: tr.n_fevals,
    }
}

/// Latest time of an event whose name starts with `prefix` (per-petal
/// events may carry a suffix).
fn last_event(tr: &Trajectory, prefix: &str) -> Option<f64> {
    tr.events
        .iter()
        .filter(|e| e.name.starts_with(prefix))
        .map(|e| e.t)
        .reduce(f64::max)
}

/// Row indices of each petal (named `petalK`, K = 1..n), in time order.
fn petal_rows(tr: &Trajectory) -> Vec<(usize, Vec<usize>)> {
    let t = tr.column("t_s").unwrap_or(&[]);
    let mut out: Vec<(usize, Vec<usize>)> = Vec::new();
    for name in &tr.bodies {
        let Some(k) = name
            .strip_prefix("petal")
            .and_then(|k| k.parse::<usize>().ok())
        else {
            continue;
        };
        let mut rows: Vec<usize> = (0..tr.body.len())
            .filter(|&i| tr.body_of(i) == name.as_str())
            .collect();
        rows.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
        out.push((k, rows));
    }
    out.sort_by_key(|(k, _)| *k);
    out
}

/// Linear interpolation of `y` over increasing `x` on the given rows.
fn interp(rows: &[usize], x: &[f64], y: &[f64], at: f64) -> f64 {
    let first = rows.first().map_or(f64::NAN, |&i| x[i]);
    let last = rows.last().map_or(f64::NAN, |&i| x[i]);
    if !(first <= at && at <= last) {
        return f64::NAN;
    }
    for w in rows.windows(2) {
        let (a, b) = (w[0], w[1]);
        if x[a] <= at && at <= x[b] {
            if x[b] == x[a] {
                return y[b];
            }
            let f = (at - x[a]) / (x[b] - x[a]);
            return y[a] + f * (y[b] - y[a]);
        }
    }
    y[rows[rows.len() - 1]]
}

/// Row indices of the rod, in time order.
fn rod_rows(tr: &Trajectory) -> Vec<usize> {
    let t = tr.column("t_s").unwrap_or(&[]);
    let mut rows: Vec<usize> = (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == "rod")
        .collect();
    rows.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
    rows
}

fn station(
    tr: &Trajectory,
    petals: &[(usize, Vec<usize>)],
    rod: &[usize],
    velocity: f64,
    at: f64,
) -> StationSummary {
    let names = ["t_s", "x_m", "Y_m", "Z_m", "dr_m", "alpha_deg"];
    let [Some(t), Some(x), Some(y), Some(z), Some(dr), Some(alpha)] = names.map(|c| tr.column(c))
    else {
        return station_nan(at);
    };
    let along =
        |col: &[f64]| -> Vec<f64> { petals.iter().map(|(_, r)| interp(r, x, col, at)).collect() };
    let (drs, alphas) = (along(dr), along(alpha));
    let t_at = at / velocity;
    // NaN propagates: a station any petal did not reach is unreported.
    StationSummary {
        x_m: at,
        dr_min_m: extreme(&drs, f64::min),
        dr_max_m: extreme(&drs, f64::max),
        alpha_min_deg: extreme(&alphas, f64::min),
        alpha_max_deg: extreme(&alphas, f64::max),
        rod_y_m: interp(rod, t, y, t_at),
        rod_z_m: interp(rod, t, z, t_at),
        petal_y_m: along(y),
        petal_z_m: along(z),
    }
}

/// The least or greatest of `v`; NaN if any is NaN (a station some petal
/// did not reach is not reported) or `v` is empty.
fn extreme(v: &[f64], pick: fn(f64, f64) -> f64) -> f64 {
    v.iter()
        .copied()
        .reduce(|a, b| {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                pick(a, b)
            }
        })
        .unwrap_or(f64::NAN)
}

/// The rod's transverse velocity, angular rate and jump angle at its last
/// output (zero for a symmetric discard, whose rod is undisturbed).
fn rod_disturbance(tr: &Trajectory, velocity: f64) -> (f64, f64, f64) {
    let cols = ["t_s", "vX_m_s", "vY_m_s", "vZ_m_s", "wy_rad_s", "wz_rad_s"].map(|c| tr.column(c));
    let [Some(t), Some(vx), Some(vy), Some(vz), Some(wy), Some(wz)] = cols else {
        return (f64::NAN, f64::NAN, f64::NAN);
    };
    let last = (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == "rod")
        .max_by(|&a, &b| t[a].total_cmp(&t[b]));
    let Some(i) = last else {
        return (f64::NAN, f64::NAN, f64::NAN);
    };
    let v_t = vy[i].hypot(vz[i]);
    (v_t, wy[i].hypot(wz[i]), v_t.atan2(velocity + vx[i]))
}

/// The least underside–rod gap over the outputs at which a petal is off the
/// rod. Each petal's rest-frame pose is rebuilt from its inertial position
/// and 3-1-3 angles (model.md §1.2–1.3), relative to the rod's position.
fn min_clearance(problem: &Problem, tr: &Trajectory, petals: &[(usize, Vec<usize>)]) -> f64 {
    let names = [
        "X_m",
        "Y_m",
        "Z_m",
        "psi_deg",
        "theta_deg",
        "phi_deg",
        "on_rod",
        "t_s",
    ];
    let cols: Vec<&[f64]> = match names.iter().map(|c| tr.column(c)).collect() {
        Some(c) => c,
        None => return f64::NAN,
    };
    let n = petals.len().max(1);
    let rod = rod_positions(tr);
    let mut least = f64::NAN;
    for (k, rows) in petals {
        let rot = rest_to_inertial(2.0 * std::f64::consts::PI * (k - 1) as f64 / n as f64);
        for &i in rows.iter().filter(|&&i| cols[6][i] == 0.0) {
            let rod_at = rod_at(&rod, cols[7][i]);
            let pos_n = Vector3::new(cols[0][i], cols[1][i], cols[2][i]) - rod_at;
            let angles = EulerAngles313::new(
                cols[3][i].to_radians(),
                cols[4][i].to_radians(),
                cols[5][i].to_radians(),
            );
            let state = BodyState {
                position: rot.transpose() * pos_n,
                velocity: Vector3::zeros(),
                attitude: angles.quaternion(),
                h_body: Vector3::zeros(),
            };
            let gap = petal::clearance(problem, &state);
            least = if least.is_nan() { gap } else { least.min(gap) };
        }
    }
    least
}

/// The rod's position at an output time (the rod shares the petals' output
/// times; the origin when the trajectory has no rod rows).
fn rod_at(rod: &[(f64, Vector3<f64>)], t: f64) -> Vector3<f64> {
    let i = rod.partition_point(|(ti, _)| *ti < t);
    rod.get(i)
        .filter(|(ti, _)| *ti == t)
        .map_or(Vector3::zeros(), |(_, p)| *p)
}

/// (t, inertial position) of the rod's outputs, in time order.
fn rod_positions(tr: &Trajectory) -> Vec<(f64, Vector3<f64>)> {
    let cols = ["t_s", "X_m", "Y_m", "Z_m"].map(|c| tr.column(c));
    let [Some(t), Some(x), Some(y), Some(z)] = cols else {
        return Vec::new();
    };
    let mut out: Vec<(f64, Vector3<f64>)> = (0..tr.body.len())
        .filter(|&i| tr.body_of(i) == "rod")
        .map(|i| (t[i], Vector3::new(x[i], y[i], z[i])))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}
