//! The one summary of a run (model.md §7.5.1), computed from its trajectory:
//! per-petal lift-off and free flight, the first and last over the petals,
//! every body's final state, the rod's disturbance, the least clearance and
//! the petals at downrange stations. summary.json, the command line's
//! printout, `SimulationResult.summary` and the study tables all read it.

use nalgebra::Vector3;

use super::error::ErrorKind;
use super::petal;
use super::trajectory::{rest_to_inertial, Trajectory};
use super::{Outcome, Problem};
use crate::dynamics::attitude::EulerAngles313;
use crate::dynamics::state::BodyState;

/// One located event: its name as the run gives it ("lift_off", or
/// "lift_off:petal2" for asymmetric discard), its time and x = V t.
#[derive(Debug, Clone, PartialEq)]
pub struct EventSummary {
    pub name: String,
    pub t_s: f64,
    pub x_m: f64,
}

/// When one petal left the rod and reached free flight (NaN: never).
#[derive(Debug, Clone, PartialEq)]
pub struct PetalSummary {
    pub body: String,
    pub lift_off_t_s: f64,
    pub free_flight_t_s: f64,
    /// x = V t at free flight, m.
    pub free_flight_x_m: f64,
}

/// A body's last output.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalState {
    pub body: String,
    pub t_s: f64,
    pub x_m: f64,
    pub r_m: f64,
    pub dr_m: f64,
    pub alpha_deg: f64,
    pub vr_m_s: f64,
}

/// The discard disturbance at the rod's last output (model.md §7.6.6):
/// transverse velocity and angular rate in N, and the jump angle.
#[derive(Debug, Clone, PartialEq)]
pub struct RodSummary {
    /// (Y, Z) velocity of the rod cg, m/s.
    pub transverse_velocity_m_s: [f64; 2],
    /// (Y, Z) components in N of the rod's angular velocity, rad/s.
    pub angular_rate_rad_s: [f64; 2],
    /// atan(v_T / (V + v_X)), rad.
    pub jump_angle_rad: f64,
}

impl RodSummary {
    fn nan() -> Self {
        Self {
            transverse_velocity_m_s: [f64::NAN; 2],
            angular_rate_rad_s: [f64::NAN; 2],
            jump_angle_rad: f64::NAN,
        }
    }
    /// √(v_Y² + v_Z²).
    pub fn transverse_speed(&self) -> f64 {
        self.transverse_velocity_m_s[0].hypot(self.transverse_velocity_m_s[1])
    }
    /// √(ω_Y² + ω_Z²).
    pub fn transverse_rate(&self) -> f64 {
        self.angular_rate_rad_s[0].hypot(self.angular_rate_rad_s[1])
    }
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

impl StationSummary {
    fn nan(x: f64) -> Self {
        Self {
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
}

/// The summary of one run (NaN where not reached or not defined).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Why the run stopped early or could not start, if it did, and the
    /// kind of that failure.
    pub error: Option<String>,
    pub error_kind: Option<ErrorKind>,
    pub events: Vec<EventSummary>,
    /// In petal order.
    pub petals: Vec<PetalSummary>,
    /// The first petal off the rod / the last (NaN unless every petal left).
    pub lift_off_first_t_s: f64,
    pub lift_off_last_t_s: f64,
    /// The first petal in free flight / the last (every petal in free
    /// flight; NaN unless all reached it), and their distances x = V t.
    pub free_flight_first_t_s: f64,
    pub free_flight_last_t_s: f64,
    pub free_flight_first_x_m: f64,
    pub free_flight_last_x_m: f64,
    /// Last computed time, s.
    pub end_t_s: f64,
    /// Every body's last output, petals first, then the rod.
    pub finals: Vec<FinalState>,
    pub rod: RodSummary,
    /// Least gap between a petal's underside and the rod surface while the
    /// petal is off the rod, over the output grid, m (NaN for station-only
    /// outputs, which have no grid).
    pub min_clearance_m: f64,
    pub stations: Vec<StationSummary>,
    pub n_steps: usize,
    pub n_rejected: usize,
    /// Steps ended at a switch of the loads' formulas (model.md §3.9).
    pub n_cut: usize,
    pub n_fevals: usize,
    /// Load-branch evaluations of the switch checks (model.md §3.9).
    pub n_branch_evals: usize,
}

impl RunSummary {
    /// A run that never started.
    pub fn failed(kind: ErrorKind, error: String, stations: &[f64]) -> Self {
        Self {
            error: Some(error),
            error_kind: Some(kind),
            events: Vec::new(),
            petals: Vec::new(),
            lift_off_first_t_s: f64::NAN,
            lift_off_last_t_s: f64::NAN,
            free_flight_first_t_s: f64::NAN,
            free_flight_last_t_s: f64::NAN,
            free_flight_first_x_m: f64::NAN,
            free_flight_last_x_m: f64::NAN,
            end_t_s: f64::NAN,
            finals: Vec::new(),
            rod: RodSummary::nan(),
            min_clearance_m: f64::NAN,
            stations: stations.iter().map(|&x| StationSummary::nan(x)).collect(),
            n_steps: 0,
            n_rejected: 0,
            n_cut: 0,
            n_fevals: 0,
            n_branch_evals: 0,
        }
    }
}

/// The summary of a simulation's outcome, with its error.
pub fn of_outcome(problem: &Problem, out: &Outcome, stations: &[f64]) -> RunSummary {
    RunSummary {
        error: out.error.clone(),
        error_kind: out.error.as_ref().map(|_| ErrorKind::Run),
        ..summarise(problem, &out.trajectory, stations)
    }
}

/// The summary of a trajectory (error left `None`).
pub fn summarise(problem: &Problem, tr: &Trajectory, stations: &[f64]) -> RunSummary {
    let velocity = problem.flow.velocity;
    let petals = petal_rows(tr);
    let t = tr.column("t_s").unwrap_or(&[]);
    let on_rod = tr.column("on_rod").unwrap_or(&[]);

    // A located event's state is an output row, so the first row off the
    // rod / in free flight is the event's time, or t = 0 when the petal
    // starts there (model.md §7.5.1).
    let first_row = |rows: &[usize], pred: &dyn Fn(usize) -> bool| {
        rows.iter().find(|&&i| pred(i)).map_or(f64::NAN, |&i| t[i])
    };
    let per_petal: Vec<PetalSummary> = petals
        .iter()
        .map(|(k, rows)| {
            let free = first_row(rows, &|i| tr.regime[i] == "free_flight");
            PetalSummary {
                body: format!("petal{k}"),
                lift_off_t_s: first_row(rows, &|i| on_rod.get(i) == Some(&0.0)),
                free_flight_t_s: free,
                free_flight_x_m: velocity * free,
            }
        })
        .collect();
    let lift: Vec<f64> = per_petal.iter().map(|p| p.lift_off_t_s).collect();
    let free: Vec<f64> = per_petal.iter().map(|p| p.free_flight_t_s).collect();
    let (free_first, free_last) = (first_of(&free), last_of(&free));

    let rod = rod_rows(tr);
    let station_rows = stations
        .iter()
        .map(|&x| station(tr, &petals, &rod, velocity, x))
        .collect();
    RunSummary {
        error: None,
        error_kind: None,
        events: tr
            .events
            .iter()
            .map(|e| EventSummary {
                name: e.name.clone(),
                t_s: e.t,
                x_m: velocity * e.t,
            })
            .collect(),
        petals: per_petal,
        lift_off_first_t_s: first_of(&lift),
        lift_off_last_t_s: last_of(&lift),
        free_flight_first_t_s: free_first,
        free_flight_last_t_s: free_last,
        free_flight_first_x_m: velocity * free_first,
        free_flight_last_x_m: velocity * free_last,
        end_t_s: t.iter().copied().fold(f64::NAN, f64::max),
        finals: finals(tr),
        rod: rod_disturbance(tr, &rod, velocity),
        // It reads the output grid: not defined for station-only outputs.
        min_clearance_m: match problem.output_at {
            None => min_clearance(problem, tr, &petals),
            Some(_) => f64::NAN,
        },
        stations: station_rows,
        n_steps: tr.n_steps,
        n_rejected: tr.n_rejected,
        n_cut: tr.n_cut,
        n_fevals: tr.n_fevals,
        n_branch_evals: tr.n_branch_evals,
    }
}

/// The earliest of the times some petal reached (NaN if none did).
fn first_of(times: &[f64]) -> f64 {
    times.iter().copied().fold(f64::NAN, f64::min)
}

/// The time every petal had reached it: NaN if any never did.
fn last_of(times: &[f64]) -> f64 {
    if times.is_empty() || times.iter().any(|t| t.is_nan()) {
        return f64::NAN;
    }
    times.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Row indices of one body, in time order.
fn body_rows(tr: &Trajectory, body: usize) -> Vec<usize> {
    let t = tr.column("t_s").unwrap_or(&[]);
    let mut rows: Vec<usize> = (0..tr.body.len()).filter(|&i| tr.body[i] == body).collect();
    rows.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
    rows
}

/// Row indices of each petal (named `petalK`, K = 1..n), in time order.
fn petal_rows(tr: &Trajectory) -> Vec<(usize, Vec<usize>)> {
    let mut out: Vec<(usize, Vec<usize>)> = tr
        .bodies
        .iter()
        .enumerate()
        .filter_map(|(b, name)| {
            let k = name.strip_prefix("petal")?.parse::<usize>().ok()?;
            Some((k, body_rows(tr, b)))
        })
        .collect();
    out.sort_by_key(|(k, _)| *k);
    out
}

/// Row indices of the rod, in time order.
fn rod_rows(tr: &Trajectory) -> Vec<usize> {
    tr.bodies
        .iter()
        .position(|b| b == "rod")
        .map_or_else(Vec::new, |b| body_rows(tr, b))
}

/// Each body's last output, in the trajectory's body order.
fn finals(tr: &Trajectory) -> Vec<FinalState> {
    let names = ["t_s", "x_m", "r_m", "dr_m", "alpha_deg", "vr_m_s"];
    let Some(cols) = names
        .iter()
        .map(|c| tr.column(c))
        .collect::<Option<Vec<_>>>()
    else {
        return Vec::new();
    };
    (0..tr.bodies.len())
        .filter_map(|b| {
            let &i = body_rows(tr, b).last()?;
            Some(FinalState {
                body: tr.bodies[b].clone(),
                t_s: cols[0][i],
                x_m: cols[1][i],
                r_m: cols[2][i],
                dr_m: cols[3][i],
                alpha_deg: cols[4][i],
                vr_m_s: cols[5][i],
            })
        })
        .collect()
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
        return StationSummary::nan(at);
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

/// The rod's transverse velocity and angular rate in N and its jump angle
/// at its last output (zero for a symmetric discard, whose rod rows are at
/// rest: the petals' loads cancel on it, §7.3). The body rates are turned
/// into N with the row's 3-1-3 angles (§1.3).
fn rod_disturbance(tr: &Trajectory, rod: &[usize], velocity: f64) -> RodSummary {
    let names = [
        "vX_m_s",
        "vY_m_s",
        "vZ_m_s",
        "wx_rad_s",
        "wy_rad_s",
        "wz_rad_s",
        "psi_deg",
        "theta_deg",
        "phi_deg",
    ];
    let (Some(cols), Some(&i)) = (
        names
            .iter()
            .map(|c| tr.column(c))
            .collect::<Option<Vec<_>>>(),
        rod.last(),
    ) else {
        return RodSummary::nan();
    };
    let at = |j: usize| cols[j][i];
    let attitude = EulerAngles313::new(at(6).to_radians(), at(7).to_radians(), at(8).to_radians())
        .quaternion();
    let w = attitude * Vector3::new(at(3), at(4), at(5));
    let (vx, vy, vz) = (at(0), at(1), at(2));
    RodSummary {
        transverse_velocity_m_s: [vy, vz],
        angular_rate_rad_s: [w.y, w.z],
        // model.md §7.5.1: the angle of the rod cg's velocity from the axis.
        jump_angle_rad: vy.hypot(vz).atan2(velocity + vx),
    }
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
    rod_rows(tr)
        .into_iter()
        .map(|i| (t[i], Vector3::new(x[i], y[i], z[i])))
        .collect()
}
