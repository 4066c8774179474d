//! Interaction-region loads (model.md §6.4): the petal close to its
//! neighbours and the rod, pressures from 2-D gas dynamics along its plane of
//! symmetry (paper §2.2 and §3.3).
//!
//! All pressures here are gauge pressures p − p∞: a closed petal surface at
//! uniform p∞ carries no load, so faces the model does not load (outer
//! surface, base) are at p∞ and drop out; `reference_pressure = "absolute"`
//! gives them their own level (model.md §6.4.4, [`super::leeward`]).

use nalgebra::Vector3;

use super::branch::{pulse_pieces, HeldPieces, LoadBranch};
use super::flow::FlowState;
use super::leeward::{leeward_piece, LeewardFaces, LeewardPiece};
pub use super::pitch::Pitch;
use super::scoop::{PreparedStrip, RadialPressure};
use super::underside::{
    CornerExpansion, UndersideInputs, UndersideModel, UndersidePressure, UndersideRegime,
    UndersideSolution,
};
use super::{AeroError, Load};
use crate::gas::{self, ShockBranch, Turn};
use crate::geometry::{ConicalStrip, SideFace};
use crate::models::{AttachedCorner, ReferencePressure, ScoopLoading};
use std::f64::consts::{FRAC_PI_2, PI};

/// Pressure over a scoop behind a detached shock (model.md §6.4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DetachedShape {
    /// Linear in r from stagnation at the outer radius to sonic at the inner
    /// radius (the modified code, paper §3.3).
    Linear,
    /// Parabolic, zero slope at the stagnation point (the original code, §2.2).
    Parabolic,
}

/// How the scoop is loaded in the interaction region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScoopFlow {
    /// Attached shock on the outer segment (pressure behind the oblique shock).
    Attached,
    /// One detached shock ahead of the whole scoop.
    Detached,
    /// Three segments: every segment at the pitot pressure (paper §3.3).
    Stagnation,
}

/// Most scoop segments a petal may have (paper §3.3).
pub const MAX_SEGMENTS: usize = 3;

/// The scoop's gauge pressures, one per segment (the first `count` entries),
/// and the stagnation pressure of the flow that turns the corner onto the
/// underside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoopPressures {
    pub segments: [RadialPressure; MAX_SEGMENTS],
    pub count: usize,
    pub flow: ScoopFlow,
    /// Absolute stagnation pressure feeding the inner corner, Pa.
    pub corner_stagnation: f64,
}

/// Flow deflection at a segment of angle θ for a petal pitched by α (front
/// out): the angle between the oncoming flow and the surface in the plane of
/// symmetry, positive when the flow runs into the face (model.md §6.4.1).
pub fn deflection(theta: f64, alpha: f64) -> f64 {
    // asin(sin x), reduced without the round trip: x on [−π/2, π/2],
    // ±π − x beyond (a face turned past the normal to the flow).
    let turn = theta - alpha;
    if turn.abs() <= FRAC_PI_2 {
        turn
    } else if turn > FRAC_PI_2 && turn <= 3.0 * FRAC_PI_2 {
        PI - turn
    } else if (-3.0 * FRAC_PI_2..-FRAC_PI_2).contains(&turn) {
        -PI - turn
    } else {
        turn.sin().asin()
    }
}

/// The sine, cosine and squared sine of the deflection at a prepared
/// segment, from the segment's and the pitch's (no trigonometric call):
/// δ = asin(sin(θ − α)), so sin δ = sin(θ − α) and cos δ = |cos(θ − α)|;
/// sin²δ from the unnormalised wind (`Pitch::sin2_turn`). δ lies in [−π/2, π/2],
/// where sin δ is increasing: comparing sin δ decides what comparing δ would
/// (model.md §6.4.1).
fn deflection_trig(strip: &PreparedStrip, pitch: &Pitch) -> Turn {
    let sin_d = strip.sin_theta * pitch.cos - strip.cos_theta * pitch.sin;
    let cos_d = (strip.cos_theta * pitch.cos + strip.sin_theta * pitch.sin).abs();
    Turn {
        sin: sin_d,
        cos: cos_d,
        sin2: pitch.sin2_turn((strip.sin_theta, strip.cos_theta)),
    }
}

/// Scoop pressures by the 1-, 2- and 3-segment logic of paper §3.3
/// (model.md §6.4.1).
pub fn scoop_pressures(
    strips: &[PreparedStrip],
    flow: &FlowState,
    pitch: &Pitch,
    shape: DetachedShape,
) -> Result<ScoopPressures, AeroError> {
    let p_inf = flow.free.pressure;
    let sonic = flow.sonic_pressure_ratio;
    let n = strips.len();
    // Either law is proportional to its stagnation pressure: the law at unit
    // pressure is formed apart from it (no division waits on the shock).
    let detached = |r_in: f64, r_out: f64, p_stag: f64| -> Result<RadialPressure, AeroError> {
        let unit = match shape {
            DetachedShape::Linear => RadialPressure::linear(r_in, sonic, r_out, 1.0)?,
            DetachedShape::Parabolic => {
                RadialPressure::stagnation_to_sonic(r_in, r_out, 1.0, sonic)?
            }
        };
        let [a0, a1, a2] = unit.coeffs;
        Ok(RadialPressure::polynomial([
            a0 * p_stag - p_inf,
            a1 * p_stag,
            a2 * p_stag,
        ])?)
    };
    let constant = |p: f64| RadialPressure::constant(p - p_inf);
    let whole_detached = || -> Result<ScoopPressures, AeroError> {
        let law = detached(strips[0].strip.r0, strips[n - 1].strip.r1, flow.pitot)?;
        Ok(ScoopPressures {
            segments: [law; MAX_SEGMENTS],
            count: n,
            flow: ScoopFlow::Detached,
            corner_stagnation: flow.pitot,
        })
    };
    match n {
        1 | 2 => {
            let turn = deflection_trig(&strips[n - 1], pitch);
            if turn.sin > flow.shocks.sin_max_deflection() {
                return whole_detached();
            }
            // Attached on the outer segment, or an expansion (δ ≤ 0) which we
            // load at p∞ (model.md §6.4.1).
            let (p_outer, p0_corner) = if turn.sin > 0.0 {
                let (p2_p1, p0_p1) = flow
                    .shocks
                    .pressure_and_stagnation(turn, ShockBranch::Weak)?;
                (p_inf * p2_p1, p_inf * p0_p1)
            } else {
                (p_inf, flow.pitot)
            };
            let outer_law = constant(p_outer)?;
            let mut segments = [outer_law; MAX_SEGMENTS];
            if n == 2 {
                let inner = &strips[0].strip;
                segments[0] = detached(inner.r0, inner.r1, p0_corner)?;
            }
            Ok(ScoopPressures {
                segments,
                count: n,
                flow: ScoopFlow::Attached,
                corner_stagnation: p0_corner,
            })
        }
        _ => cavity_pressures(n, flow),
    }
}

/// Where the petal is relative to the rod, as the interaction model needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteractionPose {
    /// Aerodynamic pitch α, front out positive.
    pub pitch: Pitch,
    /// Gap between the scoop's inner corner and the rod surface, m.
    pub corner_gap: f64,
    /// Gap between the underside's aft end and the rod surface, m.
    pub aft_gap: f64,
}

/// The interaction-region model's named choices (model.md §6.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteractionModel {
    pub detached: DetachedShape,
    pub underside: UndersideModel,
    /// The underside model's corner expansion for this scoop and flow,
    /// computed once per problem.
    pub corner: CornerExpansion,
    /// Scales the underside and side-face gauge pressures (1 = the model).
    pub underside_factor: f64,
    /// The state that turns the corner behind an attached single cone
    /// (model.md §6.4.1).
    pub attached_corner: AttachedCorner,
    /// How the scoop is loaded while the petals are closed (model.md §6.4.1).
    pub scoop_loading: ScoopLoading,
    /// Whether the outer surface and base carry their own level (model.md §6.4.4).
    pub reference_pressure: ReferencePressure,
}

/// The interaction load and what produced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteractionLoad {
    /// About O, body axes.
    pub load: Load,
    pub scoop_flow: ScoopFlow,
    pub underside_regime: UndersideRegime,
    /// The underside band's part of `load` (about O, body axes): the channel
    /// pressure the rod shares (model.md §7.6, [`rod_underside_load`]).
    pub underside: Load,
    /// The smooth piece of the formulas this load came from (model.md §3.9).
    pub branch: LoadBranch,
}

/// Gaps below this are treated as this (the channel is never quite closed,
/// which keeps the 1-D relations defined), m.
const MIN_GAP: f64 = 1e-9;

/// The surfaces the interaction model loads, with everything about them
/// that stays fixed along a trajectory computed once (model.md §6.4).
#[derive(Debug, Clone, PartialEq)]
pub struct InteractionSurfaces {
    /// Scoop segments, innermost first.
    pub scoop: Vec<PreparedStrip>,
    pub underside_length: f64,
    pub side_faces: Vec<PreparedSideFace>,
    /// 2 R1 sin φo (R1 the underside band radius): the underside band's load per unit of ∫p ds.
    pub band_width: f64,
    /// The outer surface and the base, loaded only by the absolute reading.
    pub leeward: LeewardFaces,
}

impl InteractionSurfaces {
    /// The stations the pulse's pieces are read at (model.md §3.9): the
    /// band's two ends and each side face's.
    pub fn pulse_stations(&self) -> usize {
        2 + self.side_faces.len()
    }

    pub fn new(
        scoop: &[ConicalStrip],
        underside_length: f64,
        underside_radius: f64,
        side_faces: &[SideFace],
        leeward: LeewardFaces,
        phi_o: f64,
    ) -> Result<Self, AeroError> {
        let scoop = scoop
            .iter()
            .map(|strip| PreparedStrip::new(strip, phi_o))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            scoop,
            underside_length,
            side_faces: side_faces
                .iter()
                .map(|f| PreparedSideFace::new(f, underside_length, phi_o))
                .collect(),
            band_width: 2.0 * underside_radius * phi_o.sin(),
            leeward,
        })
    }
}

/// A side face with its load per unit gauge pressure, both sides summed
/// (model.md §6.4.3), and the underside station whose pressure it carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedSideFace {
    pub face: SideFace,
    /// s = −z, clamped to the underside, m.
    pub station: f64,
    /// Load of 1 Pa gauge on the face and its mirror, about O.
    pub unit: Load,
}

impl PreparedSideFace {
    pub fn new(face: &SideFace, underside_length: f64, phi_o: f64) -> Self {
        let (s, c) = phi_o.sin_cos();
        let mut unit = Load::ZERO;
        for side in [1.0, -1.0] {
            let normal = Vector3::new(side * c, -s, 0.0);
            let centroid = Vector3::new(side * face.r * s, face.r * c, face.z);
            let force = -face.area * normal;
            unit += Load {
                force,
                moment: centroid.cross(&force),
            };
        }
        Self {
            face: *face,
            station: (-face.z).clamp(0.0, underside_length),
            unit,
        }
    }
}

impl InteractionModel {
    /// Gauge-pressure load of the interaction region about O (model.md
    /// §6.4), with the pieces `held` keeps in place of those the pose is on
    /// (§3.9: each held piece's formula continued past its switch; `None`:
    /// the pose's own). The branch returned is the one the pose is on.
    pub fn load(
        &self,
        surfaces: &InteractionSurfaces,
        flow: &FlowState,
        pose: &InteractionPose,
        held: Option<&HeldPieces>,
    ) -> Result<InteractionLoad, AeroError> {
        let (sp, under) = self.flows(surfaces, flow, pose)?;
        let mut load = Load::ZERO;
        for (strip, law) in surfaces.scoop.iter().zip(&sp.segments[..sp.count]) {
            load += strip.load(law);
        }
        let p_inf = flow.free.pressure;
        let factor = self.underside_factor;
        let underside = underside_load(&under.pressure, p_inf, factor, surfaces, held);
        load += underside;
        load += side_face_load(&under.pressure, p_inf, factor, surfaces, held);
        let leeward = if self.reference_pressure == ReferencePressure::Absolute {
            let held_piece = held.and_then(|h| h.leeward);
            let (extra, piece) = surfaces.leeward.load(flow, &pose.pitch, held_piece)?;
            load += extra;
            Some(piece)
        } else {
            None
        };
        Ok(InteractionLoad {
            load,
            scoop_flow: sp.flow,
            underside_regime: under.regime,
            underside,
            branch: self.branch_of(surfaces, pose, &sp, &under, leeward),
        })
    }

    /// The branch `load` would return at this pose, without its integrals
    /// (the integrator's probes of where a switch lies, model.md §3.9).
    pub fn branch(
        &self,
        surfaces: &InteractionSurfaces,
        flow: &FlowState,
        pose: &InteractionPose,
    ) -> Result<LoadBranch, AeroError> {
        let (sp, under) = self.flows(surfaces, flow, pose)?;
        let leeward = (self.reference_pressure == ReferencePressure::Absolute)
            .then(|| leeward_piece(flow, &pose.pitch));
        Ok(self.branch_of(surfaces, pose, &sp, &under, leeward))
    }

    /// The pose's scoop pressures and underside flow: what both the load
    /// and its branch are read from.
    fn flows(
        &self,
        surfaces: &InteractionSurfaces,
        flow: &FlowState,
        pose: &InteractionPose,
    ) -> Result<(ScoopPressures, UndersideSolution), AeroError> {
        let scoop = &surfaces.scoop;
        let sp = match self.scoop_loading {
            ScoopLoading::Literal => scoop_pressures(scoop, flow, &pose.pitch, self.detached)?,
            ScoopLoading::Cavity => cavity_pressures(scoop.len(), flow)?,
        };
        let theta_f = scoop[0].strip.theta;
        let scoop_state = match (self.attached_corner, sp.flow, sp.count) {
            (AttachedCorner::ScoopState, ScoopFlow::Attached, 1) => {
                self.scoop_state_corner(&scoop[0], flow, &pose.pitch)?
            }
            _ => None,
        };
        let (corner_stagnation, corner) =
            scoop_state.unwrap_or((sp.corner_stagnation, self.corner));
        // A closed channel: the gaps at their floor.
        let corner_gap = pose.corner_gap.max(MIN_GAP);
        let aft_gap = pose.aft_gap.max(MIN_GAP);
        let inputs = UndersideInputs {
            freestream_mach: flow.mach,
            gamma: flow.free.gamma,
            scoop_stagnation_pressure: corner_stagnation,
            theta_f_inner: theta_f,
            corner_height: corner_gap,
            pitch: pose.pitch,
            length: surfaces.underside_length,
            inlet_gap: corner_gap,
            exit_gap: aft_gap,
        };
        let under = self.underside.solve_with(&inputs, Some(&corner))?;
        Ok((sp, under))
    }

    fn branch_of(
        &self,
        surfaces: &InteractionSurfaces,
        pose: &InteractionPose,
        sp: &ScoopPressures,
        under: &UndersideSolution,
        leeward: Option<LeewardPiece>,
    ) -> LoadBranch {
        let outer = &surfaces.scoop[surfaces.scoop.len() - 1];
        LoadBranch {
            scoop: sp.flow,
            outer_compressed: sp.flow == ScoopFlow::Attached
                && deflection_trig(outer, &pose.pitch).sin > 0.0,
            underside: under.regime,
            pulse_pieces: pulse_pieces(&under.pressure, surfaces),
            corner_closed: pose.corner_gap < MIN_GAP,
            aft_closed: pose.aft_gap < MIN_GAP,
            leeward,
        }
    }
}

impl InteractionModel {
    /// `attached_corner = "scoop_state"` (model.md §6.4.1): the supersonic
    /// stream behind the single cone's attached shock (M_s, p_s) turns the
    /// corner by π − θf itself. Returns its total pressure
    /// p_s·(p0/p)(M_s) and the corner expansion from max(M_s, 1); `None` when the
    /// cone is in expansion (δ ≤ 0, loaded at p∞, the sonic corner kept).
    pub fn scoop_state_corner(
        &self,
        cone: &PreparedStrip,
        flow: &FlowState,
        pitch: &Pitch,
    ) -> Result<Option<(f64, CornerExpansion)>, AeroError> {
        let turn = deflection_trig(cone, pitch);
        if turn.sin <= 0.0 {
            return Ok(None);
        }
        let gamma = flow.free.gamma;
        let shock = flow
            .shocks
            .shock(turn.sin.atan2(turn.cos), ShockBranch::Weak)?;
        let mach = shock.jump.mach2;
        let total =
            flow.free.pressure * shock.jump.p2_p1 * gas::stagnation_pressure_ratio(mach, gamma)?;
        // Near detachment the weak shock leaves the stream subsonic; a
        // subsonic stream reaches a convex corner sonic (model.md §6.4.1).
        let corner =
            self.underside
                .expansion_from(mach.max(1.0), cone.strip.theta, gamma, flow.mach)?;
        Ok(Some((total, corner)))
    }
}

/// `scoop_loading = "cavity"` (model.md §6.4.1): while the petals are closed
/// the scoop is a forward-facing annular cavity, every segment at the pitot
/// pressure behind the bow shock (paper eq. 44), which also feeds the corner.
pub fn cavity_pressures(count: usize, flow: &FlowState) -> Result<ScoopPressures, AeroError> {
    Ok(ScoopPressures {
        segments: [RadialPressure::constant(flow.pitot - flow.free.pressure)?; MAX_SEGMENTS],
        count,
        flow: ScoopFlow::Stagnation,
        corner_stagnation: flow.pitot,
    })
}

/// Load of the underside pressure p(s), s = −z aft of the corner, on the
/// band r = R1, normal −ρ̂ (model.md §6.4.2):
/// F_y = 2 R1 sin φo ∫(p − p∞) ds, M_x = 2 R1 sin φo ∫(p − p∞) s ds.
/// `held`: the pulse's pieces at the band's ends kept (model.md §3.9).
pub fn underside_load(
    p: &UndersidePressure,
    p_inf: f64,
    factor: f64,
    surfaces: &InteractionSurfaces,
    held: Option<&HeldPieces>,
) -> Load {
    let length = surfaces.underside_length;
    let k = surfaces.band_width * factor;
    let stations = surfaces.pulse_stations();
    let pieces =
        held.and_then(|h| Some((h.pulse_piece(0, stations)?, h.pulse_piece(1, stations)?)));
    let (integral, first_moment) = p.moments_on(0.0, length, pieces);
    let force = integral - p_inf * length;
    let moment = first_moment - p_inf * 0.5 * length * length;
    Load {
        force: Vector3::new(0.0, k * force, 0.0),
        moment: Vector3::new(k * moment, 0.0, 0.0),
    }
}

/// The rod's share of the underside channel (model.md §7.6): the channel's
/// gauge pressure pushes the rod surface under the petal as hard as it pushes
/// the petal's underside, the other way. Taken at the same stations (the gap,
/// microns to a millimetre, is neglected against the band's length), so the
/// pair is internal: equal and opposite, on one line of action. About O, in
/// the petal's body axes, like `underside`.
pub fn rod_underside_load(underside: &Load) -> Load {
    Load {
        force: -underside.force,
        moment: -underside.moment,
    }
}

/// Side faces A_i loaded with the underside pressure at their axial station
/// (paper §7: the pulse acts on the underside and side faces), both sides
/// (model.md §6.4.3).
pub fn side_face_load(
    p: &UndersidePressure,
    p_inf: f64,
    factor: f64,
    surfaces: &InteractionSurfaces,
    held: Option<&HeldPieces>,
) -> Load {
    let mut load = Load::ZERO;
    let stations = surfaces.pulse_stations();
    for (i, face) in surfaces.side_faces.iter().enumerate() {
        let piece = held.and_then(|h| h.pulse_piece(2 + i, stations));
        let gauge = factor * (p.pressure_on(face.station, piece) - p_inf);
        load.force += gauge * face.unit.force;
        load.moment += gauge * face.unit.moment;
    }
    load
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deflection_trig_is_the_sine_and_cosine_of_the_deflection() {
        for i in 1..40 {
            let theta = std::f64::consts::PI * f64::from(i) / 40.0;
            let strip = ConicalStrip {
                theta,
                r0: 0.01,
                r1: 0.02,
                z0: 0.0,
                outward_sign: 1.0,
            };
            let prepared = PreparedStrip::new(&strip, 0.7).unwrap();
            for j in -9..=9 {
                let pitch = Pitch::new(0.17 * f64::from(j));
                let t = deflection_trig(&prepared, &pitch);
                let (s_ref, c_ref) = deflection(theta, 0.17 * f64::from(j)).sin_cos();
                assert!((t.sin - s_ref).abs() < 1e-14 && (t.cos - c_ref).abs() < 1e-14);
                assert!((t.sin2 - s_ref * s_ref).abs() < 1e-14);
            }
        }
    }
}
