//! Symmetric discard (model.md §7.3): one petal is computed, the others
//! follow by symmetry and the rod is undisturbed. The run is a chain of
//! phases, each integrated until a terminal event changes the model:
//! contact (pivoting on the rod) → interaction (free body) → free flight.

use nalgebra::Vector3;

use super::petal;
use super::problem::Problem;
use super::trajectory::{EventRecord, Regime, RunLog, Sample, Trajectory};
use super::Outcome;
use crate::aero::branch::HeldPieces;
use crate::dynamics::contact::{hinge_reaction, ContactModel};
use crate::dynamics::planar::PlanarBody;
use crate::dynamics::rigid_body::{derivative_of_checked, renormalise};
use crate::dynamics::state::{AttitudeForm, BodyState, Placement};
use crate::integrate::{
    self, Direction, EventSpec, OdeSystem, Options, RhsError, Solution, Status,
};

/// An event function this close to zero at a phase's start is not a crossing
/// (contact: the pivot angle; clearance: the gap), rad or m.
const START_SLACK: f64 = 1e-6;

fn rhs_err(e: impl std::fmt::Display) -> RhsError {
    RhsError::new(e.to_string())
}

// ------------------------------------------------------------------ events

const LIFT_OFF: EventSpec = EventSpec {
    name: "lift_off",
    direction: Direction::Falling,
    terminal: true,
};
const FREE_FLIGHT: EventSpec = EventSpec {
    name: "free_flight",
    direction: Direction::Falling,
    terminal: true,
};
const HINGE_RELEASED: EventSpec = EventSpec {
    name: "hinge_released",
    direction: Direction::Falling,
    terminal: true,
};
const PRESSED: EventSpec = EventSpec {
    name: "pressed_onto_rod",
    direction: Direction::Falling,
    terminal: true,
};
const ROD_CONTACT: EventSpec = EventSpec {
    name: "rod_contact",
    direction: Direction::Falling,
    terminal: true,
};

/// The event list of a phase: the free-flight switch only while the petal is
/// still in the interaction region (it latches). The springs hold the front
/// end too, so only the exact contacts can be pressed onto the rod.
fn phase_events(regime: Regime, contact: Option<ContactModel>) -> Vec<EventSpec> {
    let mut v = Vec::with_capacity(3);
    if regime == Regime::Interaction {
        v.push(FREE_FLIGHT);
    }
    match contact {
        Some(ContactModel::Frictionless) => v.extend([LIFT_OFF, PRESSED]),
        Some(ContactModel::Hinge) => v.extend([HINGE_RELEASED, PRESSED]),
        Some(ContactModel::Springs(_)) => v.push(LIFT_OFF),
        None => v.push(ROD_CONTACT),
    }
    v
}

/// What holds the petal once `contact` has let go: a released hinge leaves
/// it on the rod's surface, the frictionless contact (model.md §4.4.2).
fn next_hold(contact: ContactModel) -> Option<ContactModel> {
    match contact {
        ContactModel::Hinge => Some(ContactModel::Frictionless),
        _ => None,
    }
}

/// The hold at (t, y) starting from `contact`: each hold whose function is
/// already ≤ 0 lets go at once, recorded as its event.
fn settle_hold(
    p: &Problem,
    regime: Regime,
    mut contact: Option<ContactModel>,
    t: f64,
    y: &[f64],
    events: &mut Vec<EventRecord>,
) -> Result<Option<ContactModel>, String> {
    while let Some(c) = contact {
        let hold = FreePhase::held(p, regime, contact)
            .applied(y)
            .map_err(|e| e.message)?
            .2;
        if hold > 0.0 {
            break;
        }
        let name = match c {
            ContactModel::Hinge => HINGE_RELEASED.name,
            _ => LIFT_OFF.name,
        };
        events.push(EventRecord {
            name: name.into(),
            t,
        });
        contact = next_hold(c);
    }
    Ok(contact)
}

// ------------------------------------------------------------------ free body

/// The petal as a rigid body, in the interaction region or in free flight,
/// resting on the rod at its aft contact or free of it (model.md §7.3).
pub struct FreePhase<'a> {
    p: &'a Problem,
    regime: Regime,
    /// What holds the petal on the rod; `None` off it.
    contact: Option<ContactModel>,
    specs: Vec<EventSpec>,
    /// Report the load's branch to the solver (model.md §3.9).
    branches: bool,
    /// The branch token held through the current step (§3.9), and the
    /// earliest time an evaluation found the state off its pieces.
    held: Option<u64>,
    left_held: Option<f64>,
}

impl<'a> FreePhase<'a> {
    /// The petal on the rod (held by the problem's contact) or off it.
    pub fn new(p: &'a Problem, regime: Regime, on_rod: bool) -> Self {
        Self::held(p, regime, on_rod.then_some(p.contact))
    }

    fn held(p: &'a Problem, regime: Regime, contact: Option<ContactModel>) -> Self {
        Self {
            p,
            regime,
            contact,
            specs: phase_events(regime, contact),
            branches: true,
            held: None,
            left_held: None,
        }
    }

    /// The same right-hand side as a plain ODE, without the phase's events
    /// or its branches: what an outside integrator (SciPy, for the
    /// benchmark) is handed.
    pub fn without_events(p: &'a Problem, regime: Regime, on_rod: bool) -> Self {
        Self {
            specs: Vec::new(),
            branches: false,
            ..Self::new(p, regime, on_rod)
        }
    }

    /// The aerodynamic load and, on the rod, the contact's (model.md §4.4):
    /// force in the rest frame, moment about the cg (body), the hold
    /// function whose fall through zero is the lift-off (NaN off the rod),
    /// and whether the state is off the pieces the load holds (§3.9).
    fn applied(&self, y: &[f64]) -> Result<(Vector3<f64>, Vector3<f64>, f64, bool), RhsError> {
        match self.p.attitude {
            AttitudeForm::Planar => self.applied_to(&PlanarBody::from_state(y).map_err(rhs_err)?),
            _ => self.applied_to(&self.body(y)?),
        }
    }

    /// `applied` for a body in either formulation (model.md §4.5).
    fn applied_to(
        &self,
        body: &impl Placement,
    ) -> Result<(Vector3<f64>, Vector3<f64>, f64, bool), RhsError> {
        let (load, branch) =
            petal::acting(self.p, self.regime, body, self.held).map_err(rhs_err)?;
        let off_held = match (self.held, branch) {
            (Some(token), Some(actual)) => petal::leaves_held(self.regime, token, actual),
            _ => false,
        };
        let force = body.to_inertial(&load.force);
        let Some(contact) = self.contact else {
            return Ok((force, load.moment, f64::NAN, off_held));
        };
        let mp = &self.p.geometry.mass_properties;
        match contact {
            ContactModel::Frictionless => {
                let (c, n) = contact_geometry(self.p, body);
                let n_body = body.to_body(&n);
                let normal = body.contact_normal_force(mp, &load.force, &load.moment, &c, &n_body);
                // Pulling or not, the contact acts until its located lift-off
                // (N > 0 at every phase start, `settle_hold`): the stages
                // past the event keep its formula, so f is smooth across the
                // step that locates it (model.md §4.4).
                let moment = load.moment + normal * c.cross(&n_body);
                Ok((force + normal * n, moment, normal, off_held))
            }
            ContactModel::Hinge => {
                let (c, n) = contact_geometry(self.p, body);
                // The pin turns with the rod: its centripetal acceleration.
                let at = body.position() + body.to_inertial(&c);
                let spin2 = self.p.spin * self.p.spin;
                let anchor = body.to_body(&Vector3::new(-spin2 * at.x, -spin2 * at.y, 0.0));
                let reaction =
                    hinge_reaction(mp, &body.h_body(), &load.force, &load.moment, &c, &anchor)
                        .ok_or_else(|| {
                            RhsError::new("the hinge's equations are singular".to_string())
                        })?;
                let reaction_n = body.to_inertial(&reaction);
                let moment = load.moment + c.cross(&reaction);
                Ok((force + reaction_n, moment, reaction_n.dot(&n), off_held))
            }
            ContactModel::Springs(springs) => {
                let (mut force, mut moment) = (force, load.moment);
                let mut lowest = f64::INFINITY;
                for station in spring_stations(self.p) {
                    let c = station - self.p.geometry.cg;
                    let at = body.position() + body.to_inertial(&c);
                    let gap = petal::radius_of(&at) - self.p.rod_radius;
                    // At rest the body point `station` (about O) sits at `station`.
                    let f = springs.force(
                        gap,
                        &petal::rod_normal_at(&at),
                        at.z - station.z,
                        &Vector3::z(),
                    );
                    force += f;
                    moment += c.cross(&body.to_body(&f));
                    lowest = lowest.min(gap);
                }
                // Held until both stations have lifted clear of the springs.
                Ok((force, moment, springs.gap + START_SLACK - lowest, off_held))
            }
        }
    }

    fn body(&self, y: &[f64]) -> Result<BodyState, RhsError> {
        BodyState::unpack(self.p.attitude, y).map_err(rhs_err)
    }
}

impl OdeSystem for FreePhase<'_> {
    fn dim(&self) -> usize {
        self.p.attitude.state_len()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        // `applied` read y through `BodyState::unpack` or
        // `PlanarBody::from_state`, which checked it.
        let (force, moment, _, off_held) = self.applied(y)?;
        if off_held && self.left_held.is_none_or(|l| t < l) {
            self.left_held = Some(t);
        }
        derivative_of_checked(
            self.p.attitude,
            &self.p.geometry.mass_properties,
            y,
            &force,
            &moment,
            dydt,
        )
        .map_err(rhs_err)
    }

    fn event_specs(&self) -> &[EventSpec] {
        &self.specs
    }

    /// The acting load's branch (model.md §3.9); a state the loads refuse
    /// is a branch of its own.
    fn branch(&mut self, _t: f64, y: &[f64], _part: usize) -> Option<u64> {
        if !self.branches {
            return None;
        }
        let branch = match self.p.attitude {
            AttitudeForm::Planar => PlanarBody::from_state(y)
                .map_err(rhs_err)
                .and_then(|b| petal::branch(self.p, self.regime, &b).map_err(rhs_err)),
            _ => self
                .body(y)
                .and_then(|b| petal::branch(self.p, self.regime, &b).map_err(rhs_err)),
        };
        Some(branch.unwrap_or(u64::MAX))
    }

    /// The load holds its pieces through a step (model.md §3.9).
    fn hold_branches(&mut self, tokens: Option<&[u64]>) {
        self.held = tokens.map(|t| t[0]);
    }

    fn holds_across(&self, _part: usize, from: u64, to: u64) -> bool {
        petal::holds_across(self.p, self.regime, from, to)
    }

    fn left_held_branch(&mut self) -> Option<f64> {
        self.left_held.take()
    }

    fn events(&mut self, _t: f64, y: &[f64], g: &mut [f64]) {
        let body = self.body(y);
        let clearance = body
            .as_ref()
            .map_or(f64::NAN, |b| petal::clearance(self.p, b) + START_SLACK);
        let front = body.as_ref().map_or(f64::NAN, |b| {
            let u = &self.p.geometry.underside;
            petal::gap_of(self.p, b, &Vector3::new(0.0, u.r, u.z1)) + START_SLACK
        });
        let margin = if self.regime == Regime::Interaction {
            body.as_ref()
                .ok()
                .and_then(|b| {
                    let pieces = self.held.and_then(HeldPieces::of_token);
                    petal::loads(self.p, b, pieces.as_ref()).ok()
                })
                .map_or(f64::NAN, |l| l.switch_margin())
        } else {
            f64::NAN
        };
        let normal = if self.contact.is_some() {
            self.applied(y).map_or(f64::NAN, |a| a.2)
        } else {
            f64::NAN
        };
        for (gi, spec) in g.iter_mut().zip(&self.specs) {
            *gi = match spec.name {
                "free_flight" => margin,
                "lift_off" | "hinge_released" => normal,
                "pressed_onto_rod" => front,
                _ => clearance,
            };
        }
    }
}

// ------------------------------------------------------------------ driver

/// The contact point C − cg (body axes) and the rod's outward normal there
/// (rest frame), model.md §7.3.
fn contact_geometry(p: &Problem, body: &impl Placement) -> (Vector3<f64>, Vector3<f64>) {
    let c = p.pivot - p.geometry.cg;
    let at = body.position() + body.to_inertial(&c);
    (c, petal::rod_normal_at(&at))
}

/// The spring contact's stations, about O: the underside's two ends, where
/// it rests on the rod (model.md §4.4.3).
pub(super) fn spring_stations(p: &Problem) -> [Vector3<f64>; 2] {
    let u = &p.geometry.underside;
    [Vector3::new(0.0, u.r, u.z0), Vector3::new(0.0, u.r, u.z1)]
}

/// Collects samples, steps and events across phases.
struct Recorder<'a> {
    p: &'a Problem,
    samples: Vec<Sample>,
    log: RunLog,
}

impl Recorder<'_> {
    fn sample(
        &mut self,
        t: f64,
        state: BodyState,
        regime: Regime,
        on_rod: bool,
    ) -> Result<(), String> {
        let at = |e: crate::aero::AeroError| format!("at t = {t:.6e} s: {e}");
        // Once latched in free flight the interaction model is not evaluated
        // (it need not be valid there): the margin is undefined, NaN.
        let (load, switch_margin) = match regime {
            Regime::Interaction => {
                let l = petal::loads(self.p, &state, None).map_err(at)?;
                (l.interaction_cg, l.switch_margin())
            }
            Regime::FreeFlight => (petal::newtonian_cg(self.p, &state).map_err(at)?, f64::NAN),
        };
        self.samples.push(Sample {
            t,
            state,
            regime,
            on_rod,
            load,
            switch_margin,
            pitch: petal::pitch_outward(&state),
            omega: state.omega_body(&self.p.geometry.mass_properties),
        });
        Ok(())
    }

    fn absorb(&mut self, sol: &Solution, regime: Regime, on_rod: bool, specs: &[EventSpec]) {
        self.log.absorb(sol, regime, on_rod);
        self.log
            .events
            .extend(sol.events.iter().map(|e| EventRecord {
                name: specs[e.index].name.to_string(),
                t: e.t,
            }));
    }
}

/// Output times of (t0, t1], on the grid k·Δt (both discard modes).
pub(super) fn output_times(t0: f64, t1: f64, dt: f64) -> Vec<f64> {
    let k0 = (t0 / dt).floor() as i64 + 1;
    (k0..)
        .map(|k| k as f64 * dt)
        .take_while(|&t| t <= t1 * (1.0 + 1e-12))
        .map(|t| t.min(t1))
        .collect()
}

/// The run's output times after t0: the grid, or only the times the problem
/// asks for (`Problem::output_at`) and the end (both discard modes).
pub(super) fn outputs_after(p: &Problem, t0: f64) -> Vec<f64> {
    match &p.output_at {
        None => output_times(t0, p.end_time, p.output_interval),
        Some(times) => times
            .iter()
            .copied()
            .filter(|&t| t > t0 && t < p.end_time)
            .chain([p.end_time])
            .collect(),
    }
}

/// A phase's solver options from t0: the output times after it, the
/// absolute tolerance on each state's scale.
pub(super) fn options(p: &Problem, t0: f64, scale: &[f64]) -> Options {
    let mut o = p.options.clone();
    o.t_eval = Some(outputs_after(p, t0));
    o.atol = integrate::Atol::PerComponent(scale.iter().map(|s| s * p.atol).collect());
    o
}

/// Absolute-error scales of the free body's states (model.md §7.3.3).
pub fn free_scales(p: &Problem) -> Vec<f64> {
    let l = p.geometry.underside.z1 - p.geometry.underside.z0;
    let v = l / p.end_time;
    let h = p.geometry.mass_properties.ixx / p.end_time;
    if p.attitude == AttitudeForm::Planar {
        return vec![l, l, v, v, 1.0, 1.0, h];
    }
    let mut s = vec![l, l, l, v, v, v];
    s.extend(std::iter::repeat_n(1.0, p.attitude.state_len() - 9));
    s.extend([h, h, h]);
    s
}

/// A phase's ODE (build it `without_events` for the plain ODE) integrated
/// from the rest state to `t_end` without its events, tolerances as the
/// simulation scales them (`atol` per unit of `free_scales`): the core's
/// side of the SciPy benchmark.
pub fn solve_plain(
    mut sys: FreePhase,
    tab: &integrate::Tableau,
    t_end: f64,
    rtol: f64,
    atol: f64,
    h_max: f64,
) -> Result<Solution, Box<integrate::SolveFailure>> {
    let p = sys.p;
    let mut y0 = vec![0.0; p.attitude.state_len()];
    rest_state(p)
        .pack(p.attitude, &mut y0)
        .expect("the state vector has the attitude form's length");
    let opts = Options {
        rtol,
        atol: integrate::Atol::PerComponent(free_scales(p).iter().map(|s| s * atol).collect()),
        h_max,
        blind_guard: integrate::BlindGuard::Off,
        ..Options::default()
    };
    integrate::solve(&mut sys, tab, (0.0, t_end), &y0, &opts)
}

/// Run the symmetric discard of `p`.
pub fn run(p: &Problem) -> Outcome {
    let mut rec = Recorder {
        p,
        samples: Vec::new(),
        log: RunLog::default(),
    };
    let error = run_phases(p, &mut rec).err();
    Outcome {
        trajectory: Trajectory::from_symmetric(&rec.samples, p.geometry.count, p.flow.velocity)
            .with_log(rec.log),
        error,
    }
}

/// What one phase's integration ended with.
enum PhaseEnd {
    Finished,
    Event {
        name: &'static str,
        t: f64,
        y: Vec<f64>,
    },
}

fn integrate_phase<S: OdeSystem>(
    rec: &mut Recorder,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    scale: &[f64],
    label: (Regime, bool),
    state_of: impl Fn(&S, &[f64]) -> Result<BodyState, String>,
) -> Result<PhaseEnd, String> {
    let p = rec.p;
    let opts = options(p, t0, scale);
    let specs = sys.event_specs().to_vec();
    let (sol, failure) = match integrate::solve(sys, &p.tableau, (t0, p.end_time), y0, &opts) {
        Ok(s) => (s, None),
        Err(f) => (f.partial.clone(), Some(f.error.to_string())),
    };
    rec.absorb(&sol, label.0, label.1, &specs);
    for (i, &ti) in sol.t.iter().enumerate() {
        let b = state_of(sys, sol.y_at(i))?;
        rec.sample(ti, b, label.0, label.1)?;
    }
    if let Some(msg) = failure {
        let phase = if label.1 { "contact" } else { label.0.name() };
        return Err(format!("{phase} phase: {msg}"));
    }
    Ok(match sol.status {
        Status::Finished => PhaseEnd::Finished,
        Status::Terminated { event } => {
            let hit = sol.events.last().expect("a terminal event is recorded");
            PhaseEnd::Event {
                name: specs[event].name,
                t: hit.t,
                y: hit.y.clone(),
            }
        }
    })
}

/// The petal at rest on the rod at the initial pitch rate and spin
/// (model.md §7.3.1).
pub fn rest_state(p: &Problem) -> BodyState {
    petal::rest_motion(p, p.initial_pitch_rate)
}

fn run_phases(p: &Problem, rec: &mut Recorder) -> Result<(), String> {
    let mut state = rest_state(p);
    let loads0 = petal::loads(p, &state, None).map_err(|e| format!("at t = 0: {e}"))?;
    let mut regime = if loads0.switch_margin() <= 0.0 {
        Regime::FreeFlight
    } else {
        Regime::Interaction
    };
    let mut y = vec![0.0; p.attitude.state_len()];
    state
        .pack(p.attitude, &mut y)
        .map_err(|e| format!("at t = 0: {e}"))?;
    let mut contact = settle_hold(p, regime, Some(p.contact), 0.0, &y, &mut rec.log.events)?;
    let mut on_rod = contact.is_some();
    rec.sample(0.0, state, regime, on_rod)?;

    let mut t = 0.0;
    let scale = free_scales(p);
    while t < p.end_time {
        state
            .pack(p.attitude, &mut y)
            .map_err(|e| format!("at t = {t:.6e} s: {e}"))?;
        renormalise(p.attitude, &mut y).map_err(|e| e.to_string())?;
        let mut sys = FreePhase::held(p, regime, contact);
        let end = integrate_phase(rec, &mut sys, t, &y, &scale, (regime, on_rod), |s, y| {
            s.body(y).map_err(|e| e.message)
        })?;
        match end {
            PhaseEnd::Finished => return Ok(()),
            PhaseEnd::Event { name, t: te, y: ye } => {
                t = te;
                state = sys.body(&ye).map_err(|e| e.message)?;
                match name {
                    "free_flight" => {
                        // The switch row twice: the last interaction state
                        // (margin ≈ 0, model.md §7.4) and the first free one.
                        rec.sample(t, state, regime, on_rod)?;
                        regime = Regime::FreeFlight;
                        // The loads change model at the switch: a hold whose
                        // function the new loads put at or below zero lets go
                        // here (its event could not fall through zero later).
                        contact = settle_hold(p, regime, contact, t, &ye, &mut rec.log.events)?;
                        on_rod = contact.is_some();
                    }
                    "lift_off" | "hinge_released" => {
                        let next = contact.and_then(next_hold);
                        contact = settle_hold(p, regime, next, t, &ye, &mut rec.log.events)?;
                        on_rod = contact.is_some();
                    }
                    // The run ends at either strike: its last output is
                    // the stop, whatever the output times (model.md §12).
                    "pressed_onto_rod" => {
                        rec.sample(t, state, regime, on_rod)?;
                        return Err(format!(
                            "at t = {t:.6e} s the petal's front turned onto the rod"
                        ));
                    }
                    _ => {
                        rec.sample(t, state, regime, on_rod)?;
                        return Err(format!(
                            "at t = {t:.6e} s (x = {:.4} m) the petal struck the rod",
                            t * p.flow.velocity
                        ));
                    }
                }
                rec.sample(t, state, regime, on_rod)?;
            }
        }
    }
    Ok(())
}
