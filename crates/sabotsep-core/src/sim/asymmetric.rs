//! Asymmetric discard (model.md §7.6): every petal its own rigid body in its
//! rest frame, the rod a free rigid body in N reacting to the contact forces,
//! to the underside channel's pressure and to the petals held on it. All
//! bodies share one state vector; a terminal event of any petal changes that
//! petal's mode and the integration restarts from the event state.

use nalgebra::{Matrix3, Vector3};

use super::petal;
use super::problem::{AsymmetricInputs, Problem};
use super::symmetric::{free_scales, options, spring_stations};
use super::trajectory::{rest_to_inertial, EventRecord, Regime, RunLog, Sample, Trajectory};
use super::Outcome;
use crate::aero::branch::HeldPieces;
use crate::aero::interaction::{rod_underside_load, InteractionPose, Pitch};
use crate::aero::{AeroError, Load};
use crate::dynamics::contact::{ContactModel, ContactSprings};
use crate::dynamics::coupled::{contact_terms, solve_rod, Part, RodSolution};
use crate::dynamics::rigid_body::{derivative, renormalise};
use crate::dynamics::state::{AttitudeForm, BodyState};
use crate::integrate::{self, Direction, EventSpec, OdeSystem, RhsError, Status};

/// An event function this close to zero at a phase's start is not a
/// crossing (the gaps, m), as in symmetric discard.
const START_SLACK: f64 = 1e-6;
/// At a restart, a petal whose lift-off or free-flight function is within
/// this fraction of its aerodynamic force of zero has crossed with the petal
/// whose event stopped the integration (simultaneous events, model.md §7.6).
const SIMULTANEOUS: f64 = 1e-9;

/// How a petal is attached to the rod.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// Rigidly held until its release delay (moves with the rod).
    Held,
    /// Pinned to the rod at its aft contact (`models.contact = "hinge"`,
    /// model.md §4.4.2, §7.6.3).
    Pinned,
    /// Resting on the rod at its aft contact, frictionless (model.md §4.4).
    OnRod,
    /// Held by the contact springs at the underside's two ends
    /// (`models.contact = "springs"`, model.md §4.4.3, §7.6.3).
    Sprung,
    /// Free of the rod.
    Free,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PetalMode {
    pub regime: Regime,
    pub hold: Hold,
}

impl PetalMode {
    /// In free flight and off the rod: nothing couples it to the other
    /// bodies but through the rod, which it no longer touches (model.md
    /// §7.6.8).
    fn flies_free(&self) -> bool {
        self.hold == Hold::Free && self.regime == Regime::FreeFlight
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    FreeFlight,
    Release,
    LiftOff,
    HingeReleased,
    Pressed,
    RodContact,
}

impl Kind {
    fn spec(self) -> EventSpec {
        let (name, direction) = match self {
            Kind::FreeFlight => ("free_flight", Direction::Falling),
            Kind::Release => ("release", Direction::Rising),
            Kind::LiftOff => ("lift_off", Direction::Falling),
            Kind::HingeReleased => ("hinge_released", Direction::Falling),
            Kind::Pressed => ("pressed_onto_rod", Direction::Falling),
            Kind::RodContact => ("rod_contact", Direction::Falling),
        };
        EventSpec {
            name,
            direction,
            terminal: true,
        }
    }
}

impl Hold {
    /// How a petal that leaves the welded hold is held by the problem's
    /// contact model (model.md §4.4.1).
    pub fn attached(contact: ContactModel) -> Self {
        match contact {
            ContactModel::Frictionless => Hold::OnRod,
            ContactModel::Hinge => Hold::Pinned,
            ContactModel::Springs(_) => Hold::Sprung,
        }
    }
}

/// A force and a moment, N frame.
pub type ForceMoment = (Vector3<f64>, Vector3<f64>);

fn rhs_err(e: impl std::fmt::Display) -> RhsError {
    RhsError::new(e.to_string())
}

fn singular() -> RhsError {
    RhsError::new("the rod's coupled contact equations are singular")
}

// ---------------------------------------------------------------- geometry

/// The rod's axis seen in a petal's rest frame: a point on it and its unit
/// direction (model.md §7.6: the contact geometry follows the rod's pose).
#[derive(Debug, Clone, Copy)]
struct RodAxis {
    point: Vector3<f64>,
    axis: Vector3<f64>,
}

impl RodAxis {
    /// Gap of a point from the rod surface and the outward normal there.
    fn gap(&self, x: &Vector3<f64>, radius: f64) -> (f64, Vector3<f64>) {
        let d = x - self.point;
        let radial = d - d.dot(&self.axis) * self.axis;
        let r = radial.norm();
        let n = if r > 0.0 { radial / r } else { Vector3::y() };
        (r - radius, n)
    }
}

/// The position of a body point (about O, body axes) in the rest frame.
fn point_of(p: &Problem, s: &BodyState, q: &Vector3<f64>) -> Vector3<f64> {
    s.position + s.to_inertial(&(q - p.geometry.cg))
}

/// A petal's loads in its regime, with the gaps measured from the rod's
/// actual surface (as `petal::loads`, which assumes the rod on its path).
/// Once latched in free flight the interaction model is not evaluated (it
/// need not be valid away from the rod), as in symmetric discard.
#[derive(Debug, Clone, Copy)]
struct RegimeLoads {
    /// The regime's load about the cg, body axes.
    acting: Load,
    /// The underside band's load about O (interaction regime only).
    underside: Option<Load>,
    /// Interaction minus Newtonian radial force (NaN in free flight), and
    /// the interaction radial force, N (model.md §7.4). The margin is only
    /// the event function's and the output's: it is filled in by
    /// `with_margins`, not at every stage (NaN until then).
    switch_margin: f64,
    interaction_fy: f64,
    /// The smooth piece of the regime's load formulas (model.md §3.9).
    branch: u64,
}

/// `held`: the token of the pieces kept through a step (model.md §3.9);
/// `gaps`: the petal's channel gaps to the rod (`channel_gaps`).
fn petal_loads(
    p: &Problem,
    s: &BodyState,
    gaps: ChannelGaps,
    regime: Regime,
    held: Option<u64>,
) -> Result<RegimeLoads, AeroError> {
    if regime == Regime::FreeFlight {
        let (acting, actual) = petal::acting(p, regime, s, held)?;
        return Ok(RegimeLoads {
            acting,
            underside: None,
            switch_margin: f64::NAN,
            interaction_fy: f64::NAN,
            branch: actual.map_or_else(|| petal::branch(p, regime, s), Ok)?,
        });
    }
    let pieces = held.and_then(HeldPieces::of_token);
    let interaction = p.interaction.load(
        &p.interaction_surfaces,
        &p.flow,
        &interaction_pose(p, s, gaps),
        pieces.as_ref(),
    )?;
    let acting = interaction.load.moved(&Vector3::zeros(), &p.geometry.cg);
    Ok(RegimeLoads {
        acting,
        underside: Some(interaction.underside),
        switch_margin: f64::NAN,
        interaction_fy: acting.force.y,
        branch: interaction.branch.token(),
    })
}

/// The gaps of a petal's channel to the moving rod's surface, m: at the
/// scoop's inner corner (the underside's front end) and at its aft end
/// (model.md §7.6). One home for the interaction model's pose and the
/// petal's clearance.
#[derive(Debug, Clone, Copy)]
struct ChannelGaps {
    corner: f64,
    aft: f64,
}

fn channel_gaps(p: &Problem, s: &BodyState, rod: &RodAxis) -> ChannelGaps {
    let u = &p.geometry.underside;
    let gap = |q: Vector3<f64>| rod.gap(&point_of(p, s, &q), p.rod_radius).0;
    ChannelGaps {
        corner: gap(Vector3::new(0.0, u.r, u.z1)),
        aft: gap(Vector3::new(0.0, u.r, u.z0)),
    }
}

/// The interaction model's pose of petal `s` beside the moving rod: its
/// pitch in the wind and its channel's gaps (model.md §7.6).
fn interaction_pose(p: &Problem, s: &BodyState, gaps: ChannelGaps) -> InteractionPose {
    InteractionPose {
        pitch: Pitch::of_wind(&petal::wind_body(p, s)),
        corner_gap: gaps.corner,
        aft_gap: gaps.aft,
    }
}

/// Interaction minus Newtonian radial force on a petal in the interaction
/// region, N: the free-flight event's function (model.md §7.4).
fn switch_margin(p: &Problem, s: &BodyState, interaction: &Load) -> Result<f64, RhsError> {
    let newtonian = petal::newtonian_cg(p, s).map_err(rhs_err)?;
    Ok(interaction.force.y - newtonian.force.y)
}

// ---------------------------------------------------------------- the system

/// One petal at one evaluation.
#[derive(Debug, Clone)]
struct PetalEval {
    state: BodyState,
    loads: RegimeLoads,
    /// The regime's load about the cg, body axes.
    acting: Load,
    /// The hold's function, whose fall through zero lets the petal go
    /// (NaN when neither resting, pinned nor sprung): the contact's radial
    /// reaction with every resting petal in contact, N, or the springs'
    /// g + slack − lowest station gap, m.
    hold: f64,
    front_gap: f64,
    clearance: f64,
}

/// Everything one evaluation of the coupled system gives.
#[derive(Debug, Clone)]
struct Eval {
    petals: Vec<PetalEval>,
    rod: BodyState,
    /// The rod's acceleration and angular acceleration, N frame.
    rod_accel: (Vector3<f64>, Vector3<f64>),
    dydt: Vec<f64>,
    /// Whether the petals' switch margins have been filled in.
    margins: bool,
}

/// The coupled rod-and-petals system in one mode assignment
/// (model.md §7.6). State: petal k's rigid-body state (rest frame k,
/// the problem's attitude form) at `k·m`, then the rod's 13 states in N.
pub struct AsymmetricSystem<'a> {
    p: &'a Problem,
    rod: &'a AsymmetricInputs,
    /// The petals carried, by number: all of them, or one flying apart with
    /// the rod (model.md §7.6.8). Everything per petal below is in this order.
    ids: Vec<usize>,
    modes: Vec<PetalMode>,
    rest: Vec<Matrix3<f64>>,
    specs: Vec<EventSpec>,
    owners: Vec<(usize, Kind)>,
    /// The branch token each petal is held on through the current step
    /// (model.md §3.9); `None` for a petal that follows its state.
    held_tokens: Vec<Option<u64>>,
    /// The earliest time an evaluation found a petal off its held branch.
    left_held: Option<f64>,
    /// The latest evaluation and the (t, y) it is of.
    cache: Option<(f64, Vec<f64>, Eval)>,
    scratch: Scratch,
}

/// The coupled solve's inputs and outputs per petal, kept between
/// evaluations so that an evaluation allocates nothing.
#[derive(Default)]
struct Scratch {
    parts: Vec<Part>,
    held: Vec<bool>,
    active: Vec<bool>,
    reaction: Vec<Vector3<f64>>,
    /// The springs' force on each petal (N) and moment about its cg (body).
    springs: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl<'a> AsymmetricSystem<'a> {
    /// The system of a problem with `simulation.discard = "asymmetric"`.
    pub fn new(p: &'a Problem, modes: Vec<PetalMode>) -> Result<Self, String> {
        let n = p.geometry.count;
        if modes.len() != n {
            return Err(format!("{} petal modes for {n} petals", modes.len()));
        }
        Self::carrying(p, (0..n).collect(), modes)
    }

    /// Petal `k` (from 0) alone with the rod, in `mode`: once every petal
    /// flies free nothing else acts on either (model.md §7.6.8). State:
    /// petal k's states, then the rod's.
    pub fn apart(p: &'a Problem, k: usize, mode: PetalMode) -> Result<Self, String> {
        if k >= p.geometry.count {
            return Err(format!("petal {} of {}", k + 1, p.geometry.count));
        }
        Self::carrying(p, vec![k], vec![mode])
    }

    fn carrying(p: &'a Problem, ids: Vec<usize>, modes: Vec<PetalMode>) -> Result<Self, String> {
        let rod = p
            .asymmetric
            .as_ref()
            .ok_or("the problem has no rod data (simulation.discard is not \"asymmetric\")")?;
        let (n, count) = (ids.len(), p.geometry.count);
        let rest = ids
            .iter()
            .map(|&k| rest_to_inertial(2.0 * std::f64::consts::PI * k as f64 / count as f64))
            .collect();
        let mut owners = Vec::new();
        for (k, m) in modes.iter().enumerate() {
            if m.regime == Regime::Interaction {
                owners.push((k, Kind::FreeFlight));
            }
            match m.hold {
                Hold::Held => owners.push((k, Kind::Release)),
                Hold::OnRod => owners.extend([(k, Kind::LiftOff), (k, Kind::Pressed)]),
                Hold::Pinned => owners.extend([(k, Kind::HingeReleased), (k, Kind::Pressed)]),
                // The springs hold the front end too (as symmetric discard).
                Hold::Sprung => owners.push((k, Kind::LiftOff)),
                Hold::Free => owners.push((k, Kind::RodContact)),
            }
        }
        Ok(Self {
            p,
            rod,
            ids,
            modes,
            rest,
            specs: owners.iter().map(|(_, kind)| kind.spec()).collect(),
            owners,
            held_tokens: vec![None; n],
            left_held: None,
            cache: None,
            scratch: Scratch::default(),
        })
    }

    fn petal_len(&self) -> usize {
        self.p.attitude.state_len()
    }

    /// Offset of petal k's states in the state vector.
    pub fn petal_offset(&self, k: usize) -> usize {
        k * self.petal_len()
    }

    /// Offset of the rod's 13 states (position, velocity, quaternion, h).
    pub fn rod_offset(&self) -> usize {
        self.ids.len() * self.petal_len()
    }

    /// Petal k's state in its rest frame.
    pub fn petal_state(&self, y: &[f64], k: usize) -> Result<BodyState, String> {
        let o = self.petal_offset(k);
        BodyState::unpack(self.p.attitude, &y[o..o + self.petal_len()]).map_err(|e| e.to_string())
    }

    /// The rod's state in N.
    pub fn rod_state(&self, y: &[f64]) -> Result<BodyState, String> {
        let o = self.rod_offset();
        BodyState::unpack(AttitudeForm::Quaternion, &y[o..o + 13]).map_err(|e| e.to_string())
    }

    /// The external loads at (t, y), per petal: its aerodynamic load less
    /// the underside channel's (which the rod shares, an internal pair),
    /// force and moment about the petal's cg, both in N (model.md §7.6).
    pub fn external_loads(&mut self, t: f64, y: &[f64]) -> Result<Vec<ForceMoment>, String> {
        let cg = self.p.geometry.cg;
        self.evaluate(t, y).map_err(|e| e.message)?;
        let (rest, e) = (&self.rest, self.last());
        Ok(e.petals
            .iter()
            .enumerate()
            .map(|(k, pe)| {
                let a = rest[k] * pe.state.attitude.to_rotation_matrix().into_inner();
                let mut load = pe.acting;
                if let Some(under) = pe.loads.underside {
                    let under = under.moved(&Vector3::zeros(), &cg);
                    load.force -= under.force;
                    load.moment -= under.moment;
                }
                (a * load.force, a * load.moment)
            })
            .collect())
    }

    /// Origin of rest frame k in N: O's rest position, `petal_station`
    /// forward of the rod cg's nominal path (model.md §7.6).
    fn station(&self) -> Vector3<f64> {
        Vector3::new(self.rod.rod.petal_station, 0.0, 0.0)
    }

    /// Petal `k`'s load branch at y, from its loads alone (model.md §3.9).
    fn petal_branch(&self, y: &[f64], k: usize) -> Result<u64, RhsError> {
        let p = self.p;
        let s = self.petal_state(y, k).map_err(rhs_err)?;
        let regime = self.modes[k].regime;
        if regime == Regime::FreeFlight {
            return petal::branch(p, regime, &s).map_err(rhs_err);
        }
        let rod = self.rod_state(y).map_err(rhs_err)?;
        let pose = interaction_pose(p, &s, channel_gaps(p, &s, &self.rod_axis(&rod, k)));
        let branch = p
            .interaction
            .branch(&p.interaction_surfaces, &p.flow, &pose);
        Ok(branch.map_err(rhs_err)?.token())
    }

    /// The rod's axis in petal `k`'s rest frame.
    fn rod_axis(&self, rod: &BodyState, k: usize) -> RodAxis {
        let rk = self.rest[k];
        RodAxis {
            point: rk.transpose() * (rod.position - self.station()),
            axis: rk.transpose() * rod.to_inertial(&Vector3::x()),
        }
    }

    fn evaluate(&mut self, t: f64, y: &[f64]) -> Result<&Eval, RhsError> {
        let hit = matches!(&self.cache, Some((tc, yc, _)) if *tc == t && yc.as_slice() == y);
        if !hit {
            // The previous evaluation's vectors are reused.
            let (mut key, reuse) = match self.cache.take() {
                Some((_, key, e)) => (key, Some(e)),
                None => (Vec::with_capacity(y.len()), None),
            };
            let e = self.compute(y, reuse)?;
            let left = (e.petals.iter().zip(&self.held_tokens).zip(&self.modes)).any(
                |((pe, held), mode)| {
                    held.is_some_and(|token| {
                        petal::leaves_held(mode.regime, token, pe.loads.branch)
                    })
                },
            );
            if left && self.left_held.is_none_or(|l| t < l) {
                self.left_held = Some(t);
            }
            key.clear();
            key.extend_from_slice(y);
            self.cache = Some((t, key, e));
        }
        Ok(&self.cache.as_ref().expect("just filled").2)
    }

    /// `evaluate` with the switch margins of the petals in the interaction
    /// region filled in (model.md §7.4): what events and outputs read.
    fn with_margins(&mut self, t: f64, y: &[f64]) -> Result<&Eval, RhsError> {
        self.evaluate(t, y)?;
        let (p, modes) = (self.p, &self.modes);
        let e = &mut self.cache.as_mut().expect("just evaluated").2;
        if !e.margins {
            for (pe, mode) in e.petals.iter_mut().zip(modes) {
                if mode.regime == Regime::Interaction {
                    pe.loads.switch_margin = switch_margin(p, &pe.state, &pe.acting)?;
                }
            }
            e.margins = true;
        }
        Ok(e)
    }

    /// Petal `k`'s switch margin at y from its own loads alone (no other
    /// petal's, no coupled solve): what `with_margins` gives it.
    fn margin_alone(&self, y: &[f64], k: usize) -> Result<f64, RhsError> {
        let s = self.petal_state(y, k).map_err(rhs_err)?;
        let rod = self.rod_state(y).map_err(rhs_err)?;
        let gaps = channel_gaps(self.p, &s, &self.rod_axis(&rod, k));
        let loads = petal_loads(self.p, &s, gaps, Regime::Interaction, self.held_tokens[k])
            .map_err(rhs_err)?;
        switch_margin(self.p, &s, &loads.acting)
    }

    /// The release event's function of carried petal `k`: t − its delay.
    fn release_function(&self, t: f64, k: usize) -> f64 {
        t - self.rod.release_delays[self.ids[k]]
    }

    /// The latest evaluation (after a successful `evaluate`).
    fn last(&self) -> &Eval {
        &self.cache.as_ref().expect("evaluated").2
    }

    fn compute(&mut self, y: &[f64], reuse: Option<Eval>) -> Result<Eval, RhsError> {
        let rod = self.rod_state(y).map_err(rhs_err)?;
        let (mut petals, mut dydt) = match reuse {
            Some(e) => (e.petals, e.dydt),
            None => (Vec::with_capacity(self.ids.len()), vec![0.0; y.len()]),
        };
        petals.clear();
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.parts.clear();
        scratch.springs.clear();
        for k in 0..self.ids.len() {
            let (part, pe, springs) = self.petal_part(y, k, &rod)?;
            scratch.parts.push(part);
            scratch.springs.push(springs);
            petals.push(pe);
        }
        let sol = self.coupled_solve(&rod, &mut scratch, &mut petals)?;
        self.derivatives(y, &rod, &sol, &scratch, &petals, &mut dydt)?;
        self.scratch = scratch;
        Ok(Eval {
            petals,
            rod,
            rod_accel: (sol.accel, sol.alpha),
            dydt,
            margins: false,
        })
    }

    /// Petal `k`'s loads, and everything the coupled solve needs of it, in
    /// N; its evaluation (the hold's function of a contact is filled in by
    /// the solve); and the springs' load on it (force N, moment about its
    /// cg, body axes; zero unless sprung).
    fn petal_part(
        &self,
        y: &[f64],
        k: usize,
        rod: &BodyState,
    ) -> Result<(Part, PetalEval, ForceMoment), RhsError> {
        let p = self.p;
        let mp = p.geometry.mass_properties;
        let station = self.station();
        let s = self.petal_state(y, k).map_err(rhs_err)?;
        let rk = self.rest[k];
        let axis = self.rod_axis(rod, k);
        let mode = self.modes[k];
        let gaps = channel_gaps(p, &s, &axis);
        let loads = petal_loads(p, &s, gaps, mode.regime, self.held_tokens[k]).map_err(rhs_err)?;
        let act = loads.acting;
        let att = rk * s.attitude.to_rotation_matrix().into_inner();
        let x_n = rk * s.position + station;
        let mut part = Part {
            att,
            x: x_n,
            force: att * act.force,
            moment: att * act.moment,
            omega: att * s.omega_body(&mp),
            h: att * s.h_body,
            share: None,
            contact: None,
        };
        if let Some(underside) = loads.underside {
            // model.md §7.6: the rod carries the channel's reaction.
            let share = rod_underside_load(&underside);
            let o_n = x_n - att * p.geometry.cg;
            let f = att * share.force;
            part.share = Some((f, att * share.moment + (o_n - rod.position).cross(&f)));
        }
        if matches!(mode.hold, Hold::OnRod | Hold::Pinned) {
            let c_rest = point_of(p, &s, &p.pivot);
            let (_, normal_rest) = axis.gap(&c_rest, p.rod_radius);
            let terms = contact_terms(
                &mp,
                &s,
                &part,
                &(p.pivot - p.geometry.cg),
                rk * normal_rest,
                rk * c_rest + station - rod.position,
                mode.hold == Hold::Pinned,
            );
            part.contact = Some(terms.ok_or_else(singular)?);
        }
        let mut hold = f64::NAN;
        let mut springs_load = (Vector3::zeros(), Vector3::zeros());
        if let (Hold::Sprung, ContactModel::Springs(springs)) = (mode.hold, p.contact) {
            let sprung = self.sprung(k, &s, &att, rod, &axis, &springs);
            hold = sprung.hold;
            springs_load = sprung.on_petal;
            let (f, m) = part.share.unwrap_or_default();
            part.share = Some((f + sprung.on_rod.0, m + sprung.on_rod.1));
        }
        let pe = PetalEval {
            state: s,
            loads,
            acting: act,
            hold,
            front_gap: gaps.corner,
            clearance: gaps.corner.min(gaps.aft),
        };
        Ok((part, pe, springs_load))
    }

    /// The contact springs of sprung petal `k` (model.md §7.6.3): an
    /// internal pair at each station, the petal's force f and the rod's −f
    /// at the same point.
    fn sprung(
        &self,
        k: usize,
        s: &BodyState,
        att: &Matrix3<f64>,
        rod: &BodyState,
        axis: &RodAxis,
        springs: &ContactSprings,
    ) -> Sprung {
        let p = self.p;
        let (rk, station) = (self.rest[k], self.station());
        let rod_axis_n = rod.to_inertial(&Vector3::x());
        let mut lowest = f64::INFINITY;
        let mut on_petal = (Vector3::zeros(), Vector3::zeros());
        let mut on_rod = (Vector3::zeros(), Vector3::zeros());
        for q in spring_stations(p) {
            let at = point_of(p, s, &q);
            let (gap, normal) = axis.gap(&at, p.rod_radius);
            let at_n = rk * at + station;
            // The rod's material point that held the station at t = 0 (the
            // rod starts at N's origin, unturned).
            let anchor = rod.position + rod.to_inertial(&(rk * q + station));
            let shift = (at_n - anchor).dot(&rod_axis_n);
            let f = springs.force(gap, &(rk * normal), shift, &rod_axis_n);
            on_petal.0 += f;
            on_petal.1 += (q - p.geometry.cg).cross(&(att.transpose() * f));
            on_rod.0 -= f;
            on_rod.1 += (at_n - rod.position).cross(&(-f));
            lowest = lowest.min(gap);
        }
        Sprung {
            hold: springs.gap + START_SLACK - lowest,
            on_petal,
            on_rod,
        }
    }

    /// The coupled solve with every resting petal in contact (model.md
    /// §7.6.4): the rod's motion, each contact's reaction and, from it,
    /// the contact's lift-off function (its radial reaction). Each
    /// contact, sliding or pinned, acts pulling or not until its located
    /// release (every one pushes at a phase start, `settle`): the stages
    /// past the event keep its formula, so f is smooth across the step
    /// that locates it.
    fn coupled_solve(
        &self,
        rod: &BodyState,
        scratch: &mut Scratch,
        petals: &mut [PetalEval],
    ) -> Result<RodSolution, RhsError> {
        let Scratch {
            parts,
            held,
            active,
            reaction,
            ..
        } = scratch;
        active.clear();
        active.extend(
            self.modes
                .iter()
                .map(|m| matches!(m.hold, Hold::OnRod | Hold::Pinned)),
        );
        held.clear();
        held.extend(self.modes.iter().map(|m| m.hold == Hold::Held));
        reaction.resize(parts.len(), Vector3::zeros());
        let mp = self.p.geometry.mass_properties;
        let sol = solve_rod(
            rod,
            &self.rod.rod.mass_properties,
            &mp,
            parts,
            held,
            active,
            reaction,
        )
        .ok_or_else(singular)?;
        for (k, pe) in petals.iter_mut().enumerate() {
            if let (true, Some(c)) = (active[k], parts[k].contact.as_ref()) {
                pe.hold = reaction[k].dot(&c.normal);
            }
        }
        Ok(sol)
    }

    /// Every body's state derivative from its loads and the coupled solve.
    fn derivatives(
        &self,
        y: &[f64],
        rod: &BodyState,
        sol: &RodSolution,
        scratch: &Scratch,
        petals: &[PetalEval],
        dydt: &mut [f64],
    ) -> Result<(), RhsError> {
        let p = self.p;
        let mp = p.geometry.mass_properties;
        let rod_mp = self.rod.rod.mass_properties;
        let c_body = p.pivot - p.geometry.cg;
        let m = self.petal_len();
        let omega_rod = rod.omega_inertial(&rod_mp);
        for (k, (part, pe)) in scratch.parts.iter().zip(petals).enumerate() {
            let o = k * m;
            let (force_n, moment_b) = match self.modes[k].hold {
                Hold::Held => {
                    // Rigidly with the rod: a = a_R + α × r + ω × (ω × r),
                    // and ḣ = J Rᵀα (model.md §7.6).
                    let r = part.x - rod.position;
                    let a = sol.accel + sol.alpha.cross(&r) + omega_rod.cross(&omega_rod.cross(&r));
                    let w = pe.state.omega_body(&mp);
                    let h_dot = mp.tensor() * (part.att.transpose() * sol.alpha);
                    (mp.mass * a, h_dot + w.cross(&pe.state.h_body))
                }
                _ => {
                    let (spring_f, spring_m) = scratch.springs[k];
                    let mut f = part.force + spring_f;
                    let mut mo = pe.acting.moment + spring_m;
                    if scratch.active[k] {
                        f += scratch.reaction[k];
                        mo += c_body.cross(&(part.att.transpose() * scratch.reaction[k]));
                    }
                    (f, mo)
                }
            };
            derivative(
                p.attitude,
                &mp,
                &y[o..o + m],
                &(self.rest[k].transpose() * force_n),
                &moment_b,
                &mut dydt[o..o + m],
            )
            .map_err(rhs_err)?;
        }
        let o = self.rod_offset();
        let w_b = rod.omega_body(&rod_mp);
        let r_t = rod.attitude.to_rotation_matrix().into_inner().transpose();
        let h_dot = rod_mp.tensor() * (r_t * sol.alpha);
        derivative(
            AttitudeForm::Quaternion,
            &rod_mp,
            &y[o..o + 13],
            &(rod_mp.mass * sol.accel),
            &(h_dot + w_b.cross(&rod.h_body)),
            &mut dydt[o..o + 13],
        )
        .map_err(rhs_err)
    }
}

/// A sprung petal's springs at one evaluation (`AsymmetricSystem::sprung`).
struct Sprung {
    /// The hold's function: g + slack − the lowest station's gap, m.
    hold: f64,
    /// Force (N) and moment about the cg (body axes) on the petal.
    on_petal: ForceMoment,
    /// Force and moment about the rod's cg on the rod, N.
    on_rod: ForceMoment,
}

impl OdeSystem for AsymmetricSystem<'_> {
    fn dim(&self) -> usize {
        self.rod_offset() + 13
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        let e = self.evaluate(t, y)?;
        dydt.copy_from_slice(&e.dydt);
        Ok(())
    }

    fn event_specs(&self) -> &[EventSpec] {
        &self.specs
    }

    /// Each petal's load switches on its own (model.md §3.9).
    fn branch_parts(&self) -> usize {
        self.ids.len()
    }

    /// Petal `part`'s load branch (model.md §3.9): from the evaluation at
    /// (t, y) if there is one, else from that petal's loads alone (no other
    /// petal's, no coupled solve). A state the loads refuse is a branch of
    /// its own.
    fn branch(&mut self, t: f64, y: &[f64], part: usize) -> Option<u64> {
        if let Some((tc, yc, e)) = &self.cache {
            if *tc == t && yc.as_slice() == y {
                return Some(e.petals[part].loads.branch);
            }
        }
        Some(self.petal_branch(y, part).unwrap_or(u64::MAX))
    }

    /// Each petal holds its load's pieces through a step (model.md §3.9).
    fn hold_branches(&mut self, tokens: Option<&[u64]>) {
        for (k, held) in self.held_tokens.iter_mut().enumerate() {
            *held = tokens.map(|t| t[k]);
        }
        // An evaluation on other pieces is not this one's.
        self.cache = None;
    }

    fn holds_across(&self, part: usize, from: u64, to: u64) -> bool {
        petal::holds_across(self.p, self.modes[part].regime, from, to)
    }

    fn left_held_branch(&mut self) -> Option<f64> {
        self.left_held.take()
    }

    /// A release's function is the clock's, a free-flight one its petal's
    /// loads alone; a hold's needs the coupled solve but no margins.
    fn event(&mut self, t: f64, y: &[f64], i: usize, g: &mut [f64]) -> f64 {
        let (k, kind) = self.owners[i];
        match kind {
            Kind::Release => self.release_function(t, k),
            Kind::FreeFlight => self.margin_alone(y, k).unwrap_or(f64::NAN),
            Kind::LiftOff | Kind::HingeReleased => {
                self.evaluate(t, y).map_or(f64::NAN, |e| e.petals[k].hold)
            }
            Kind::Pressed | Kind::RodContact => {
                self.events(t, y, g);
                g[i]
            }
        }
    }

    fn events(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let ok = self.with_margins(t, y).is_ok();
        let e = ok.then(|| self.last());
        for (gi, &(k, kind)) in g.iter_mut().zip(&self.owners) {
            *gi = match (e, kind) {
                (None, _) => f64::NAN,
                (_, Kind::Release) => self.release_function(t, k),
                (Some(e), Kind::FreeFlight) => e.petals[k].loads.switch_margin,
                (Some(e), Kind::LiftOff | Kind::HingeReleased) => e.petals[k].hold,
                (Some(e), Kind::Pressed) => e.petals[k].front_gap + START_SLACK,
                (Some(e), Kind::RodContact) => e.petals[k].clearance + START_SLACK,
            };
        }
    }
}

// ---------------------------------------------------------------- driver

struct Recorder {
    petals: Vec<Vec<Sample>>,
    rod: Vec<Sample>,
    log: RunLog,
}

impl Recorder {
    fn new(petals: usize) -> Self {
        Self {
            petals: vec![Vec::new(); petals],
            rod: Vec::new(),
            log: RunLog::default(),
        }
    }

    /// The rows at (t, y) of the system's petals and, if `with_rod`, the rod.
    fn sample(
        &mut self,
        sys: &mut AsymmetricSystem,
        t: f64,
        y: &[f64],
        with_rod: bool,
    ) -> Result<(), String> {
        let mp = sys.p.geometry.mass_properties;
        let rod_mp = sys.rod.rod.mass_properties;
        sys.with_margins(t, y)
            .map_err(|e| format!("at t = {t:.6e} s: {}", e.message))?;
        let (e, modes) = (sys.last(), &sys.modes);
        for (j, pe) in e.petals.iter().enumerate() {
            self.petals[sys.ids[j]].push(Sample {
                t,
                state: pe.state,
                regime: modes[j].regime,
                on_rod: modes[j].hold != Hold::Free,
                load: pe.acting,
                switch_margin: pe.loads.switch_margin,
                pitch: petal::pitch_outward(&pe.state),
                omega: pe.state.omega_body(&mp),
            });
        }
        if !with_rod {
            return Ok(());
        }
        // The rod's row carries the resultant on it (contacts, channel,
        // held petals), force in body axes, moment about its cg.
        let (accel, alpha) = e.rod_accel;
        let rod = e.rod;
        let w = rod.omega_body(&rod_mp);
        let axis = rod.to_inertial(&Vector3::x());
        self.rod.push(Sample {
            t,
            state: rod,
            regime: Regime::Interaction,
            on_rod: false,
            load: Load {
                force: rod.to_body(&(rod_mp.mass * accel)),
                moment: rod_mp.tensor() * rod.to_body(&alpha) + w.cross(&rod.h_body),
            },
            switch_margin: 0.0,
            pitch: axis.y.hypot(axis.z).atan2(axis.x),
            omega: w,
        });
        Ok(())
    }
}

/// Absolute-error scales: each petal's as in symmetric discard; the rod's
/// positions and velocities on the same length scale, its angular momentum
/// on its transverse inertia (model.md §7.6), for a system of `petals`
/// petals and the rod.
fn scales(p: &Problem, rod: &AsymmetricInputs, petals: usize) -> Vec<f64> {
    let petal = free_scales(p);
    let l = p.geometry.underside.z1 - p.geometry.underside.z0;
    let v = l / p.end_time;
    let h = rod.rod.mass_properties.iyy / p.end_time;
    let mut s: Vec<f64> = (0..petals).flat_map(|_| petal.clone()).collect();
    s.extend([l, l, l, v, v, v, 1.0, 1.0, 1.0, 1.0, h, h, h]);
    s
}

/// The initial state: every petal at rest on the rod turning outward at its
/// own pitch rate about its aft contact, the rod on its path, all spinning
/// with the package (model.md §7.6.1).
pub fn initial_state(p: &Problem, rod: &AsymmetricInputs) -> Result<Vec<f64>, String> {
    let g = &p.geometry;
    let m = p.attitude.state_len();
    let mut y = vec![0.0; g.count * m + 13];
    for (k, &rate) in rod.pitch_rates.iter().enumerate() {
        petal::rest_motion(p, rate)
            .pack(p.attitude, &mut y[k * m..(k + 1) * m])
            .map_err(|e| e.to_string())?;
    }
    y[g.count * m + 6] = 1.0;
    // The rod spins with the package about its axis, body x (model.md §7.6.1).
    y[g.count * m + 10] = rod.rod.mass_properties.ixx * p.spin;
    Ok(y)
}

/// Modes at a (re)start: events that have already happened at (t, y) —
/// at t = 0 the conditions themselves, later any petal within
/// `SIMULTANEOUS` of its threshold — are applied and recorded.
fn settle(
    p: &Problem,
    modes: &mut [PetalMode],
    t: f64,
    y: &[f64],
    events: &mut Vec<EventRecord>,
) -> Result<(), String> {
    let rod = p.asymmetric.as_ref().expect("asymmetric problem");
    let tol = if t == 0.0 { 0.0 } else { SIMULTANEOUS };
    for _ in 0..=3 * modes.len() {
        let mut sys = AsymmetricSystem::new(p, modes.to_vec())?;
        let e = sys
            .with_margins(t, y)
            .map_err(|e| format!("at t = {t:.6e} s: {}", e.message))?
            .clone();
        let mut changed = false;
        for (k, pe) in e.petals.iter().enumerate() {
            let scale = tol * pe.acting.force.norm();
            let m = &mut modes[k];
            let mut record = |name: &str| {
                events.push(EventRecord {
                    name: format!("{name}:petal{}", k + 1),
                    t,
                })
            };
            if m.regime == Regime::Interaction
                && pe.loads.switch_margin <= tol * pe.loads.interaction_fy.abs()
            {
                m.regime = Regime::FreeFlight;
                if t > 0.0 {
                    record("free_flight");
                }
                changed = true;
            } else if m.hold == Hold::Held && t >= rod.release_delays[k] * (1.0 - 1e-12) {
                m.hold = Hold::attached(p.contact);
                record("release");
                changed = true;
            } else if m.hold == Hold::Pinned && pe.hold <= scale {
                // A released hinge leaves the petal on the rod's surface
                // (model.md §4.4.2).
                m.hold = Hold::OnRod;
                record("hinge_released");
                changed = true;
            } else if (m.hold == Hold::OnRod && pe.hold <= scale)
                || (m.hold == Hold::Sprung && pe.hold <= 0.0)
            {
                m.hold = Hold::Free;
                record("lift_off");
                changed = true;
            }
            if changed {
                break;
            }
        }
        if !changed {
            return Ok(());
        }
    }
    Ok(())
}

/// Run the asymmetric discard of `p`.
pub fn run(p: &Problem) -> Outcome {
    let mut rec = Recorder::new(p.geometry.count);
    let error = run_phases(p, &mut rec).err();
    outcome(p, rec, error)
}

/// The rest of an asymmetric run from (t0, y) once every petal flies free
/// (model.md §7.6.8), as `run` goes on from there: each petal apart with
/// the rod. Refused unless every mode is free flight off the rod.
pub fn run_apart_from(p: &Problem, modes: &[PetalMode], t0: f64, y: &[f64]) -> Outcome {
    let mut rec = Recorder::new(p.geometry.count);
    let error = if modes.len() != p.geometry.count || !modes.iter().all(PetalMode::flies_free) {
        Some(format!(
            "{} petal modes for {} petals: flying apart needs every petal in free flight off the rod",
            modes.len(),
            p.geometry.count
        ))
    } else {
        fly_apart(p, modes, t0, y, &mut rec).err()
    };
    outcome(p, rec, error)
}

fn outcome(p: &Problem, rec: Recorder, error: Option<String>) -> Outcome {
    let station = p.asymmetric.as_ref().map_or(0.0, |a| a.rod.petal_station);
    let traj = Trajectory::from_bodies(&rec.petals, &rec.rod, station, p.flow.velocity);
    Outcome {
        trajectory: traj.with_log(rec.log),
        error,
    }
}

fn run_phases(p: &Problem, rec: &mut Recorder) -> Result<(), String> {
    let rod = p
        .asymmetric
        .as_ref()
        .ok_or("asymmetric discard needs the rod data")?;
    let mut y = initial_state(p, rod)?;
    let mut modes: Vec<PetalMode> = rod
        .release_delays
        .iter()
        .map(|&d| PetalMode {
            regime: Regime::Interaction,
            hold: if d > 0.0 {
                Hold::Held
            } else {
                Hold::attached(p.contact)
            },
        })
        .collect();
    let mut t = 0.0;
    settle(p, &mut modes, t, &y, &mut rec.log.events)?;
    rec.sample(&mut AsymmetricSystem::new(p, modes.clone())?, t, &y, true)?;
    let scale = scales(p, rod, p.geometry.count);
    while t < p.end_time {
        if modes.iter().all(PetalMode::flies_free) {
            return fly_apart(p, &modes, t, &y, rec);
        }
        let mut sys = AsymmetricSystem::new(p, modes.clone())?;
        let opts = options(p, t, &scale);
        let (sol, failure) =
            match integrate::solve(&mut sys, &p.tableau, (t, p.end_time), &y, &opts) {
                Ok(s) => (s, None),
                Err(f) => (f.partial.clone(), Some(f.error.to_string())),
            };
        let on_rod = modes.iter().any(|m| m.hold != Hold::Free);
        let regime = if modes.iter().all(|m| m.regime == Regime::FreeFlight) {
            Regime::FreeFlight
        } else {
            Regime::Interaction
        };
        rec.log.absorb(&sol, regime, on_rod);
        for (i, &ti) in sol.t.iter().enumerate() {
            rec.sample(&mut sys, ti, sol.y_at(i), true)?;
        }
        if let Some(msg) = failure {
            return Err(format!("asymmetric discard: {msg}"));
        }
        let event = match sol.status {
            Status::Finished => return Ok(()),
            Status::Terminated { event } => event,
        };
        let hit = sol.events.last().expect("a terminal event is recorded");
        t = hit.t;
        y.clone_from(&hit.y);
        let (k, kind) = sys.owners[event];
        let body = format!("petal{}", k + 1);
        if matches!(kind, Kind::Pressed | Kind::RodContact) {
            // The run ends here: its last output is the stop, whatever the
            // output times (model.md §12).
            rec.sample(&mut sys, t, &y, true)?;
        }
        match kind {
            Kind::Pressed => {
                return Err(format!(
                    "at t = {t:.6e} s the front of {body} turned onto the rod"
                ))
            }
            Kind::RodContact => return Err(struck(p, t, k)),
            _ => {}
        }
        // The petals whose function of the same kind is at its threshold in
        // the state that stopped the integration, judged with the modes
        // before the change: once one pin lets go the coupled reactions of
        // the others jump, so a mirror-image petal judged after the change
        // would stay pinned (model.md §7.6.3). These functions fall through
        // zero; a release's (t − delay) rises, and the petals whose delay is
        // also due now are released by `settle` below, not here.
        let mut g = vec![0.0; sys.owners.len()];
        sys.events(t, &y, &mut g);
        let forces: Vec<f64> = sys
            .last()
            .petals
            .iter()
            .map(|pe| pe.acting.force.norm())
            .collect();
        let together: Vec<usize> = sys
            .owners
            .iter()
            .zip(&g)
            .enumerate()
            .filter(|&(i, (&(j, kj), &gi))| {
                i == event
                    || (kj == kind && kind != Kind::Release && gi <= SIMULTANEOUS * forces[j])
            })
            .map(|(_, (&(j, _), _))| j)
            .collect();
        for j in together {
            match kind {
                Kind::FreeFlight => modes[j].regime = Regime::FreeFlight,
                Kind::Release => modes[j].hold = Hold::attached(p.contact),
                Kind::HingeReleased => modes[j].hold = Hold::OnRod,
                _ => modes[j].hold = Hold::Free,
            }
            rec.log.events.push(EventRecord {
                name: format!("{}:petal{}", kind.spec().name, j + 1),
                t,
            });
        }
        settle(p, &mut modes, t, &y, &mut rec.log.events)?;
        let m = p.attitude.state_len();
        for k in 0..p.geometry.count {
            renormalise(p.attitude, &mut y[k * m..(k + 1) * m]).map_err(|e| e.to_string())?;
        }
        let o = p.geometry.count * m;
        renormalise(AttitudeForm::Quaternion, &mut y[o..o + 13]).map_err(|e| e.to_string())?;
        rec.sample(&mut AsymmetricSystem::new(p, modes.clone())?, t, &y, true)?;
    }
    Ok(())
}

fn struck(p: &Problem, t: f64, k: usize) -> String {
    format!(
        "at t = {t:.6e} s (x = {:.4} m) petal{} struck the rod",
        t * p.flow.velocity,
        k + 1
    )
}

/// One petal's flight apart with the rod (model.md §7.6.8): its rows (and
/// the rod's), its solve's counts, and where it stopped before its end, if
/// it did, and why.
struct Flight {
    rows: Recorder,
    stop: Option<Stop>,
}

#[derive(Debug, Clone)]
struct Stop {
    t: f64,
    why: String,
    /// A strike ends the run with a row of every body there; a failed
    /// integration with the rows before it.
    struck: bool,
}

/// Petal `k` in `mode` flown with the rod alone from (t0, y), the whole
/// system's state, to `end`: its last row at `end` when that is before the
/// problem's end; the rod's rows with the first petal's. A strike on the
/// rod stops it with a row there; a failed integration keeps the rows
/// before it.
fn fly(
    p: &Problem,
    k: usize,
    mode: PetalMode,
    t0: f64,
    y: &[f64],
    end: f64,
) -> Result<Flight, String> {
    let rod = p.asymmetric.as_ref().expect("asymmetric problem");
    let (n, m) = (p.geometry.count, p.attitude.state_len());
    let mut y_k = y[k * m..(k + 1) * m].to_vec();
    y_k.extend_from_slice(&y[n * m..n * m + 13]);
    let mut sys = AsymmetricSystem::apart(p, k, mode)?;
    let mut opts = options(p, t0, &scales(p, rod, 1));
    if let (true, Some(times)) = (end < p.end_time, opts.t_eval.as_mut()) {
        times.retain(|&t| t < end);
        times.push(end);
    }
    let (sol, failure) = match integrate::solve(&mut sys, &p.tableau, (t0, end), &y_k, &opts) {
        Ok(s) => (s, None),
        Err(f) => (f.partial.clone(), Some((f.error.t(), f.error.to_string()))),
    };
    // The rod's rows come from the first petal's flight.
    let with_rod = k == 0;
    let mut rows = Recorder::new(n);
    rows.log.absorb(&sol, Regime::FreeFlight, false);
    for (i, &ti) in sol.t.iter().enumerate() {
        rows.sample(&mut sys, ti, sol.y_at(i), with_rod)?;
    }
    let stop = match (failure, sol.status) {
        (Some((t, msg)), _) => Some(Stop {
            t: t.unwrap_or(t0),
            why: format!("asymmetric discard: {msg}"),
            struck: false,
        }),
        (None, Status::Terminated { event }) => {
            let hit = sol.events.last().expect("a terminal event is recorded");
            debug_assert!(sys.owners[event].1 == Kind::RodContact);
            rows.sample(&mut sys, hit.t, &hit.y, with_rod)?;
            Some(Stop {
                t: hit.t,
                why: struck(p, hit.t, k),
                struck: true,
            })
        }
        (None, Status::Finished) => None,
    };
    Ok(Flight { rows, stop })
}

/// Every petal free of the rod and in free flight: nothing couples the
/// bodies any more (no contact, no channel; the rod carries no load), so
/// each petal flies with the rod alone, on its own steps, and one petal's
/// switches no longer cut the others' (model.md §7.6.8). The rod's rows are
/// the first petal's flight's. A stop of one flight (a strike, a failure)
/// ends every body's run there.
fn fly_apart(
    p: &Problem,
    modes: &[PetalMode],
    t0: f64,
    y: &[f64],
    rec: &mut Recorder,
) -> Result<(), String> {
    let flights = (0..modes.len())
        .map(|k| fly(p, k, modes[k], t0, y, p.end_time))
        .collect::<Result<Vec<_>, _>>()?;
    let first_stop = flights
        .iter()
        .filter_map(|f| f.stop.clone())
        .min_by(|a, b| a.t.total_cmp(&b.t));
    let mut flights = match &first_stop {
        // The others are flown again to a strike, to end there with it.
        Some(stop) if stop.struck => flights
            .into_iter()
            .enumerate()
            .map(|(k, f)| match &f.stop {
                Some(own) if own.t <= stop.t => Ok(f),
                _ => fly(p, k, modes[k], t0, y, stop.t),
            })
            .collect::<Result<Vec<_>, _>>()?,
        _ => flights,
    };
    for (k, f) in flights.iter_mut().enumerate() {
        if let Some(stop) = first_stop.as_ref().filter(|s| !s.struck) {
            // A failure: the rows before it.
            f.rows.petals[k].retain(|s| s.t < stop.t);
            f.rows.rod.retain(|s| s.t < stop.t);
        }
        rec.petals[k].append(&mut f.rows.petals[k]);
        rec.rod.append(&mut f.rows.rod);
        rec.log.merge(std::mem::take(&mut f.rows.log));
    }
    first_stop.map_or(Ok(()), |stop| Err(stop.why))
}
