//! What a simulation produces (model.md §7.5): per-body time histories in
//! long format, the step log, events and counts.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::aero::Load;
use crate::dynamics::attitude::EulerAngles313;
use crate::dynamics::state::BodyState;
use crate::integrate::Solution;

/// A petal's aerodynamic regime at an output time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Interaction-region loads (model.md §6.4).
    Interaction,
    /// Newtonian free flight, latched (model.md §6.5).
    FreeFlight,
}

impl Regime {
    pub fn name(self) -> &'static str {
        match self {
            Regime::Interaction => "interaction",
            Regime::FreeFlight => "free_flight",
        }
    }
}

/// One output time of one petal, in its rest frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub state: BodyState,
    pub regime: Regime,
    /// Still pivoting on the rod (model.md §7.3).
    pub on_rod: bool,
    /// The load acting (the regime's), about the cg, body axes.
    pub load: Load,
    /// Interaction minus Newtonian radial force, N (model.md §7.4).
    pub switch_margin: f64,
    /// Outward pitch α, rad (model.md §1.5).
    pub pitch: f64,
    /// Body-axis angular velocity, rad/s.
    pub omega: Vector3<f64>,
}

/// One step attempt in the log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEntry {
    pub t: f64,
    pub dt: f64,
    pub error: f64,
    pub accepted: bool,
    pub regime: Regime,
    pub on_rod: bool,
}

/// A located event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    pub name: String,
    pub t: f64,
}

/// The integrator's record of a run across its phases: every step attempt,
/// the located events and the counts (both discard modes keep one).
#[derive(Debug, Clone, Default)]
pub struct RunLog {
    pub steps: Vec<StepEntry>,
    pub events: Vec<EventRecord>,
    pub n_steps: usize,
    pub n_rejected: usize,
    /// Steps ended at a switch of the loads' formulas (model.md §3.9).
    pub n_cut: usize,
    pub n_fevals: usize,
    /// Load-branch evaluations of the switch checks (model.md §3.9).
    pub n_branch_evals: usize,
}

impl RunLog {
    /// Add another log of the same run (a petal's flight apart, model.md
    /// §7.6.8): its steps, events and counts.
    pub fn merge(&mut self, other: RunLog) {
        self.steps.extend(other.steps);
        self.events.extend(other.events);
        self.n_steps += other.n_steps;
        self.n_rejected += other.n_rejected;
        self.n_cut += other.n_cut;
        self.n_fevals += other.n_fevals;
        self.n_branch_evals += other.n_branch_evals;
    }

    /// Add one phase's step attempts and counts; its events are named by the
    /// caller, who knows the phase's event list.
    pub fn absorb(&mut self, sol: &Solution, regime: Regime, on_rod: bool) {
        self.n_steps += sol.n_steps;
        self.n_rejected += sol.n_rejected;
        self.n_cut += sol.n_cut;
        self.n_fevals += sol.n_fevals;
        self.n_branch_evals += sol.n_branch_evals;
        self.steps.extend(sol.step_log.iter().map(|s| StepEntry {
            t: s.t,
            dt: s.dt,
            error: s.err_norm,
            accepted: s.accepted,
            regime,
            on_rod,
        }));
    }
}

/// Named numeric columns plus the two text columns, one row per body and
/// output time.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    pub bodies: Vec<String>,
    /// Each row's body, as an index into `bodies` (`body_of` gives the name).
    pub body: Vec<usize>,
    pub regime: Vec<&'static str>,
    pub columns: Vec<(&'static str, Vec<f64>)>,
    pub steps: Vec<StepEntry>,
    pub events: Vec<EventRecord>,
    pub n_steps: usize,
    pub n_rejected: usize,
    /// Steps ended at a switch of the loads' formulas (model.md §3.9).
    pub n_cut: usize,
    pub n_fevals: usize,
    /// Load-branch evaluations of the switch checks (model.md §3.9).
    pub n_branch_evals: usize,
}

/// Column names, in order, with their units in the names.
pub const COLUMNS: [&str; 28] = [
    "t_s",
    "x_m",
    "X_m",
    "Y_m",
    "Z_m",
    "r_m",
    "dr_m",
    "alpha_deg",
    "psi_deg",
    "theta_deg",
    "phi_deg",
    "vX_m_s",
    "vY_m_s",
    "vZ_m_s",
    "vr_m_s",
    "wx_rad_s",
    "wy_rad_s",
    "wz_rad_s",
    "FX_N",
    "FY_N",
    "FZ_N",
    "Mx_Nm",
    "My_Nm",
    "Mz_Nm",
    "Fx_body_N",
    "Fy_body_N",
    "switch_margin_N",
    "on_rod",
];

/// Takes components in petal k's rest frame to the inertial frame N
/// (model.md §1.2): x₁ = −Z, y₁ = Y, z₁ = X, then a turn ψₖ about X.
pub fn rest_to_inertial(psi: f64) -> Matrix3<f64> {
    let m1 = Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
    Rotation3::from_axis_angle(&Vector3::x_axis(), psi).into_inner() * m1
}

/// Long-format rows as they are built, one column per name of `COLUMNS`.
struct Rows {
    cols: Vec<Vec<f64>>,
    body: Vec<usize>,
    regime: Vec<&'static str>,
}

impl Rows {
    fn with_capacity(rows: usize) -> Self {
        Self {
            // (vec![v; n] would clone `v` without its capacity.)
            cols: (0..COLUMNS.len())
                .map(|_| Vec::with_capacity(rows))
                .collect(),
            body: Vec::with_capacity(rows),
            regime: Vec::with_capacity(rows),
        }
    }

    fn push(&mut self, body: usize, regime: &'static str, row: [f64; 28]) {
        for (c, v) in self.cols.iter_mut().zip(row) {
            c.push(v);
        }
        self.body.push(body);
        self.regime.push(regime);
    }

    fn into_trajectory(self, bodies: Vec<String>) -> Trajectory {
        Trajectory {
            bodies,
            body: self.body,
            regime: self.regime,
            columns: COLUMNS.iter().copied().zip(self.cols).collect(),
            ..Trajectory::default()
        }
    }
}

/// "petal1" … "petalN", "rod".
fn body_names(n: usize) -> Vec<String> {
    (1..=n)
        .map(|k| format!("petal{k}"))
        .chain(["rod".to_string()])
        .collect()
}

impl Trajectory {
    /// Long-format rows for `n` petals related by symmetry, plus the rod at
    /// rest (symmetric discard, model.md §7.3).
    pub fn from_symmetric(samples: &[Sample], n: usize, velocity: f64) -> Self {
        let mut rows = Rows::with_capacity(samples.len() * (n + 1));
        // The rest-frame Euler angles are every petal's: computed once.
        let euler: Vec<EulerAngles313> = samples.iter().map(|s| s.state.euler313()).collect();
        for k in 0..n {
            let rot = rest_to_inertial(2.0 * std::f64::consts::PI * k as f64 / n as f64);
            let r0 = first_radius(samples, &rot);
            for (s, e) in samples.iter().zip(&euler) {
                rows.push(k, s.regime.name(), body_row(s, e, &rot, 0.0, r0, velocity));
            }
        }
        for s in samples {
            let mut z = [0.0; 28];
            z[0] = s.t;
            z[1] = velocity * s.t;
            rows.push(n, "rod", z);
        }
        rows.into_trajectory(body_names(n))
    }

    /// Long-format rows for independent bodies (asymmetric discard, model.md
    /// §7.6): `petals[k]` in petal k's rest frame, whose origin sits
    /// `station` forward of N's origin; `rod` in N, with `rod.pitch` the
    /// angle of its axis from X and `rod.state.attitude` its attitude.
    pub fn from_bodies(
        petals: &[Vec<Sample>],
        rod: &[Sample],
        station: f64,
        velocity: f64,
    ) -> Self {
        let n = petals.len();
        let mut rows = Rows::with_capacity(petals.iter().map(Vec::len).sum::<usize>() + rod.len());
        for (k, samples) in petals.iter().enumerate() {
            let rot = rest_to_inertial(2.0 * std::f64::consts::PI * k as f64 / n as f64);
            let r0 = first_radius(samples, &rot);
            for s in samples {
                let row = body_row(s, &s.state.euler313(), &rot, station, r0, velocity);
                rows.push(k, s.regime.name(), row);
            }
        }
        // The rod's rows: its state is already in N; r is the cg's distance
        // from the X axis (its transverse displacement), α its axis from X.
        let identity = Matrix3::identity();
        let r0 = first_radius(rod, &identity);
        for s in rod {
            let row = body_row(s, &s.state.euler313(), &identity, 0.0, r0, velocity);
            rows.push(n, "rod", row);
        }
        rows.into_trajectory(body_names(n))
    }

    /// This trajectory with the run's step log, events and counts.
    pub fn with_log(self, log: RunLog) -> Self {
        Trajectory {
            steps: log.steps,
            events: log.events,
            n_steps: log.n_steps,
            n_rejected: log.n_rejected,
            n_cut: log.n_cut,
            n_fevals: log.n_fevals,
            n_branch_evals: log.n_branch_evals,
            ..self
        }
    }

    /// The body of a row.
    pub fn body_of(&self, row: usize) -> &str {
        &self.bodies[self.body[row]]
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// One body's row: the sample's state turned into N by `rot` (a petal's rest
/// frame, or the identity for a body already in N), its origin `station`
/// forward of N's (model.md §1.2, §7.5). r and v_r are about the X axis.
fn body_row(
    s: &Sample,
    e: &EulerAngles313,
    rot: &Matrix3<f64>,
    station: f64,
    r0: f64,
    velocity: f64,
) -> [f64; 28] {
    let st = &s.state;
    let pos = rot * st.position + Vector3::new(station, 0.0, 0.0);
    let vel = rot * st.velocity;
    let force = rot * st.to_inertial(&s.load.force);
    let r = transverse(&pos);
    let vr = if r > 0.0 {
        (pos.y * vel.y + pos.z * vel.z) / r
    } else {
        0.0
    };
    let w = s.omega;
    [
        s.t,
        velocity * s.t,
        pos.x,
        pos.y,
        pos.z,
        r,
        r - r0,
        s.pitch.to_degrees(),
        e.psi.to_degrees(),
        e.theta.to_degrees(),
        e.phi.to_degrees(),
        vel.x,
        vel.y,
        vel.z,
        vr,
        w.x,
        w.y,
        w.z,
        force.x,
        force.y,
        force.z,
        s.load.moment.x,
        s.load.moment.y,
        s.load.moment.z,
        s.load.force.x,
        s.load.force.y,
        s.switch_margin,
        f64::from(u8::from(s.on_rod)),
    ]
}

/// Distance from the X axis of a point given in N.
fn transverse(p: &Vector3<f64>) -> f64 {
    (p.y * p.y + p.z * p.z).sqrt()
}

/// r(0) of a body's samples: the first cg's distance from the X axis.
fn first_radius(samples: &[Sample], rot: &Matrix3<f64>) -> f64 {
    samples
        .first()
        .map_or(0.0, |s| transverse(&(rot * s.state.position)))
}
