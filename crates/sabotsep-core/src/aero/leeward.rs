//! The faces the interaction model does not load from the flow — the outer
//! surface and the base — and the level they carry under
//! `reference_pressure = "absolute"` (model.md §6.4.4).
//!
//! Over a closed petal a uniform pressure integrates to no load, so gauge
//! loads (p − p∞ on the loaded faces) are absolute loads with every unloaded
//! face at p∞. The absolute reading gives those faces their own level p_L:
//! its load is the gauge load plus (p_L − p∞) times the face's load per
//! pascal, which is all this module adds.

use nalgebra::Vector3;

use super::flow::FlowState;
use super::pitch::Pitch;
use super::scoop::{PreparedStrip, RadialPressure, SurfaceError};
use super::{AeroError, Load};
use crate::gas;
use crate::geometry::{ConicalStrip, CylinderBand};

/// Load of a uniform 1 Pa on a cylindrical band r = const, z ∈ [z0, z1],
/// φ ∈ [−φo, φo], about O (model.md §6.4.4): with n̂ = s ρ̂,
/// F = −∫ n̂ dA = (0, −2 s r (z1 − z0) sin φo, 0),
/// M_x = s r sin φo (z1² − z0²).
pub fn band_unit_load(band: &CylinderBand, phi_o: f64) -> Load {
    let s = if band.outward { 1.0 } else { -1.0 };
    let sin_o = phi_o.sin();
    Load {
        force: Vector3::new(0.0, -2.0 * s * band.r * (band.z1 - band.z0) * sin_o, 0.0),
        moment: Vector3::new(
            s * band.r * sin_o * (band.z1 * band.z1 - band.z0 * band.z0),
            0.0,
            0.0,
        ),
    }
}

/// The outer surface's and the base's loads per pascal, about O, prepared
/// once per problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeewardFaces {
    pub outer: Load,
    pub base: Load,
}

impl LeewardFaces {
    pub fn new(
        outer: &CylinderBand,
        base: &ConicalStrip,
        phi_o: f64,
    ) -> Result<Self, SurfaceError> {
        let base = PreparedStrip::new(base, phi_o)?.load(&RadialPressure::constant(1.0)?);
        Ok(Self {
            outer: band_unit_load(outer, phi_o),
            base,
        })
    }

    /// What the absolute reading adds to the gauge load:
    /// (p_outer − p∞) U_outer + (p_base − p∞) U_base (model.md §6.4.4),
    /// and the piece of the outer level's formula it used (model.md §3.9).
    /// `held`: the outer level's formula kept in place of the one the pitch
    /// is on (model.md §3.9).
    pub fn load(
        &self,
        flow: &FlowState,
        pitch: &Pitch,
        held: Option<LeewardPiece>,
    ) -> Result<(Load, LeewardPiece), AeroError> {
        let p_inf = flow.free.pressure;
        let levels = leeward_levels_on(flow, pitch, held)?;
        let (g_outer, g_base) = (levels.outer - p_inf, levels.base - p_inf);
        let load = Load {
            force: g_outer * self.outer.force + g_base * self.base.force,
            moment: g_outer * self.outer.moment + g_base * self.base.moment,
        };
        Ok((load, levels.piece))
    }
}

/// The absolute pressures of the unloaded faces, Pa (model.md §6.4.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeewardLevels {
    pub outer: f64,
    pub base: f64,
    pub piece: LeewardPiece,
}

/// The outer level's three formulas: p∞ (α ≤ 0), the Prandtl–Meyer
/// expansion, and the base level that floors it. The load has a kink where
/// the piece changes (model.md §3.9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LeewardPiece {
    Unpitched,
    Expanding,
    AtBase,
}

/// The outer surface at pitch α (front out positive) turns away from the
/// freestream by α: for α > 0 the freestream expands through α
/// (ν(M_L) = ν(M∞) + α, p_L = p∞ (p/p0)(M_L)/(p/p0)(M∞)), never below the
/// base level; for α ≤ 0 it stays at p∞ (unpitched: parallel to the flow,
/// Newtonian shadow). The base is at the base level (model.md §6.4.4).
pub fn leeward_levels(flow: &FlowState, pitch: &Pitch) -> Result<LeewardLevels, AeroError> {
    leeward_levels_on(flow, pitch, None)
}

/// ν of the freestream expanded through the pitch α (model.md §6.4.4).
fn expanded_turn(flow: &FlowState, pitch: &Pitch) -> f64 {
    flow.prandtl_meyer + pitch.sin.atan2(pitch.cos)
}

/// The outer level's piece the pitch is on (model.md §6.4.4): p_L falls
/// with ν, so past the turn that reaches the base level (a property of the
/// flow) the level is floored, with no Prandtl–Meyer inversion.
pub fn leeward_piece(flow: &FlowState, pitch: &Pitch) -> LeewardPiece {
    piece_at(flow, pitch, expanded_turn(flow, pitch))
}

/// `leeward_piece` with the pitch's `expanded_turn` ν given.
fn piece_at(flow: &FlowState, pitch: &Pitch, nu: f64) -> LeewardPiece {
    if pitch.sin <= 0.0 {
        LeewardPiece::Unpitched
    } else if nu >= flow.prandtl_meyer_at_base {
        LeewardPiece::AtBase
    } else {
        LeewardPiece::Expanding
    }
}

/// `leeward_levels` by the formula of piece `held` (`None`: the piece the
/// pitch is on), continued past its switch (model.md §3.9): p∞, the
/// Prandtl–Meyer level (a compression for α < 0, below the base level past
/// the floor), or the base level. The piece returned is the one the pitch is on.
pub fn leeward_levels_on(
    flow: &FlowState,
    pitch: &Pitch,
    held: Option<LeewardPiece>,
) -> Result<LeewardLevels, AeroError> {
    let p_inf = flow.free.pressure;
    let g = flow.free.gamma;
    let base = flow.base_pressure;
    let nu = expanded_turn(flow, pitch);
    let actual = piece_at(flow, pitch, nu);
    let outer = match held.unwrap_or(actual) {
        LeewardPiece::Unpitched => p_inf,
        LeewardPiece::AtBase => base,
        LeewardPiece::Expanding => {
            let m_l = gas::mach_from_prandtl_meyer(nu, g)?;
            p_inf * flow.stagnation_ratio / gas::stagnation_pressure_ratio(m_l, g)?
        }
    };
    Ok(LeewardLevels {
        outer,
        base,
        piece: actual,
    })
}
