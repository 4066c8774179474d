//! One petal's loads from its rigid-body state (model.md §7.2): where it is
//! relative to the rod, the wind it sees, and both regimes' loads.

use nalgebra::{UnitQuaternion, Vector3};

use super::problem::Problem;
use super::trajectory::Regime;
use crate::aero::branch::{self as interaction_branch, HeldPieces};
use crate::aero::interaction::{InteractionLoad, InteractionPose, Pitch};
use crate::aero::{AeroError, Load};
use crate::dynamics::state::{BodyState, Placement};

/// Both models' loads about the petal's cg, body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PetalLoads {
    pub interaction: InteractionLoad,
    /// Interaction load moved to the cg.
    pub interaction_cg: Load,
    /// Newtonian load about the cg.
    pub newtonian_cg: Load,
}

impl PetalLoads {
    /// The free-flight switch function: interaction radial (body y) force
    /// minus the Newtonian one; the petal enters free flight when it falls
    /// through zero (model.md §7.4).
    pub fn switch_margin(&self) -> f64 {
        self.interaction_cg.force.y - self.newtonian_cg.force.y
    }
}

/// A petal at rest on the rod in its rest frame (O on the axis at station 0,
/// body axes = rest axes), turning outward at `pitch_rate` about its aft
/// contact C while the whole package spins at `problem.spin` about the rod
/// axis: ω = (−pitch_rate, 0, Ω) and v_cg = ω_pitch × (cg − C) + Ω ẑ × cg,
/// so C moves with the spinning rod (model.md §7.3.1).
pub fn rest_motion(problem: &Problem, pitch_rate: f64) -> BodyState {
    let g = &problem.geometry;
    let pitch = Vector3::new(-pitch_rate, 0.0, 0.0);
    let c = problem.pivot - g.cg;
    let mut velocity = -pitch.cross(&c);
    let mut omega = pitch;
    if problem.spin != 0.0 {
        let spin = Vector3::new(0.0, 0.0, problem.spin);
        velocity += spin.cross(&g.cg);
        omega += spin;
    }
    BodyState {
        position: g.cg,
        velocity,
        attitude: UnitQuaternion::identity(),
        h_body: g.mass_properties.tensor() * omega,
    }
}

/// Distance from the rod surface of a body point given about O (rest frame,
/// the rod along z; the cg sits at `cg` from O in body axes).
pub fn gap_of(problem: &Problem, s: &impl Placement, point_o: &Vector3<f64>) -> f64 {
    let p = s.position() + s.to_inertial(&(point_o - problem.geometry.cg));
    radius_of(&p) - problem.rod_radius
}

/// Distance of a rest-frame point from the rod axis. A point in the plane
/// x = 0 (every point of a planar-form petal's meridian) needs no square
/// root; positions are centimetres, so no need for hypot's overflow care.
pub fn radius_of(p: &Vector3<f64>) -> f64 {
    if p.x == 0.0 {
        p.y.abs()
    } else {
        (p.x * p.x + p.y * p.y).sqrt()
    }
}

/// The rod's outward normal at a rest-frame point: the radial unit vector
/// (+y on the axis itself).
pub fn rod_normal_at(p: &Vector3<f64>) -> Vector3<f64> {
    let r = radius_of(p);
    if r > 0.0 {
        Vector3::new(p.x / r, p.y / r, 0.0)
    } else {
        Vector3::y()
    }
}

/// Smallest gap between the underside and the rod: the underside's meridian
/// in the plane of symmetry is a straight segment, so the ends bound it.
pub fn clearance(problem: &Problem, s: &BodyState) -> f64 {
    let u = &problem.geometry.underside;
    let front = Vector3::new(0.0, u.r, u.z1);
    let aft = Vector3::new(0.0, u.r, u.z0);
    gap_of(problem, s, &front).min(gap_of(problem, s, &aft))
}

/// The air's velocity relative to the petal, body axes: the freestream −V ẑ
/// of the rest frame less the cg's velocity (rotation-induced velocities,
/// ~10 m/s against V ~ 2600 m/s, are neglected; model.md §7.2).
pub fn wind_body(problem: &Problem, s: &impl Placement) -> Vector3<f64> {
    let wind = Vector3::new(0.0, 0.0, -problem.flow.velocity) - s.velocity();
    s.to_body(&wind)
}

/// Outward pitch α: the angle between body z and the rod axis, positive when
/// the front has turned away from the rod (model.md §1.5).
pub fn pitch_outward(s: &BodyState) -> f64 {
    let z_body = s.to_inertial(&Vector3::z());
    let outward = rod_normal_at(&s.position);
    z_body.dot(&outward).atan2(z_body.z)
}

/// The interaction model's pose of a petal state.
fn interaction_pose(problem: &Problem, s: &impl Placement, wind: &Vector3<f64>) -> InteractionPose {
    let u = &problem.geometry.underside;
    InteractionPose {
        pitch: Pitch::of_wind(wind),
        corner_gap: gap_of(problem, s, &Vector3::new(0.0, u.r, u.z1)),
        aft_gap: gap_of(problem, s, &Vector3::new(0.0, u.r, u.z0)),
    }
}

/// The interaction-region load (model.md §6.4), and the same moved to the
/// cg; `held`: its pieces kept through a step (§3.9).
pub fn interaction_cg(
    problem: &Problem,
    s: &impl Placement,
    held: Option<&HeldPieces>,
) -> Result<(InteractionLoad, Load), AeroError> {
    let wind = wind_body(problem, s);
    let interaction = problem.interaction.load(
        &problem.interaction_surfaces,
        &problem.flow,
        &interaction_pose(problem, s, &wind),
        held,
    )?;
    let moved = interaction
        .load
        .moved(&Vector3::zeros(), &problem.geometry.cg);
    Ok((interaction, moved))
}

/// The free-flight (Newtonian) load about the cg (model.md §6.5).
pub fn newtonian_cg(problem: &Problem, s: &impl Placement) -> Result<Load, AeroError> {
    newtonian_cg_on(problem, s, None)
}

/// [`newtonian_cg`] on the shadowing pieces of the token `held` where
/// given, continued past their switches (model.md §3.9).
fn newtonian_cg_on(
    problem: &Problem,
    s: &impl Placement,
    held: Option<u64>,
) -> Result<Load, AeroError> {
    let wind = wind_body(problem, s);
    let load =
        problem
            .free_surfaces
            .load(problem.newtonian, problem.flow.free.density, &wind, held)?;
    Ok(load.moved(&Vector3::zeros(), &problem.geometry.cg))
}

/// Whether a held evaluation continues a regime's load smoothly from
/// branch `from` across the switch to `to` (model.md §3.9): the interaction
/// load's kinks (`aero::branch::holds_across`) or the Newtonian shadowing's
/// (`FreeFlightSurfaces::holds_across`).
pub fn holds_across(problem: &Problem, regime: Regime, from: u64, to: u64) -> bool {
    match regime {
        Regime::Interaction => interaction_branch::holds_across(from, to),
        Regime::FreeFlight => problem.free_surfaces.holds_across(from, to),
    }
}

/// Whether a state on branch `actual` is off the pieces a held evaluation
/// keeps from branch `held` (model.md §3.9): some of the interaction
/// load's (`aero::branch::leaves_held`), any of the Newtonian load's.
pub fn leaves_held(regime: Regime, held: u64, actual: u64) -> bool {
    match regime {
        Regime::Interaction => interaction_branch::leaves_held(held, actual),
        Regime::FreeFlight => held != u64::MAX && held != actual,
    }
}

/// Which smooth piece of a regime's load formulas the petal is on
/// (model.md §3.9): the interaction load's switches, or the Newtonian
/// shadowing's.
pub fn branch(problem: &Problem, regime: Regime, s: &impl Placement) -> Result<u64, AeroError> {
    match regime {
        Regime::Interaction => {
            let wind = wind_body(problem, s);
            let pose = interaction_pose(problem, s, &wind);
            let surfaces = &problem.interaction_surfaces;
            Ok(problem
                .interaction
                .branch(surfaces, &problem.flow, &pose)?
                .token())
        }
        Regime::FreeFlight => problem.free_surfaces.branch(
            problem.newtonian,
            problem.flow.free.density,
            &wind_body(problem, s),
        ),
    }
}

/// The load of one regime about the cg, on the pieces of the token `held`
/// where given (model.md §3.9): only that model is evaluated; in the
/// interaction region also the token of the branch the state is on (free
/// flight's is read only where a hold needs it, `branch`).
pub fn acting(
    problem: &Problem,
    regime: Regime,
    s: &impl Placement,
    held: Option<u64>,
) -> Result<(Load, Option<u64>), AeroError> {
    match regime {
        Regime::Interaction => {
            let pieces = held.and_then(HeldPieces::of_token);
            let (interaction, load) = interaction_cg(problem, s, pieces.as_ref())?;
            Ok((load, Some(interaction.branch.token())))
        }
        Regime::FreeFlight => {
            let load = newtonian_cg_on(problem, s, held)?;
            let actual = held.map(|_| branch(problem, regime, s)).transpose()?;
            Ok((load, actual))
        }
    }
}

/// Evaluate both regimes' loads for a petal state (`held`: as `acting`).
pub fn loads(
    problem: &Problem,
    s: &BodyState,
    held: Option<&HeldPieces>,
) -> Result<PetalLoads, AeroError> {
    let (interaction, interaction_cg) = interaction_cg(problem, s, held)?;
    Ok(PetalLoads {
        interaction,
        interaction_cg,
        newtonian_cg: newtonian_cg(problem, s)?,
    })
}
