//! Which smooth piece of the interaction load's formulas a pose is on
//! (model.md §3.9). Inside one piece the load is a smooth function of the
//! state; where the piece changes the load has a kink or a jump, which an
//! integration step must not straddle. The integrator asks for this as a
//! token and ends a step where it changes.

use super::interaction::{InteractionSurfaces, ScoopFlow};
use super::leeward::LeewardPiece;
use super::underside::{UndersidePressure, UndersideRegime};

/// The switches of the interaction load (model.md §3.9, one line each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadBranch {
    /// Scoop: attached oblique shock, detached bow shock, or stagnation
    /// (three segments or the cavity reading). Attached to detached is a jump.
    pub scoop: ScoopFlow,
    /// Attached scoop: the outer segment turns the flow into itself (oblique
    /// shock) rather than away (expansion, loaded at p∞).
    pub outer_compressed: bool,
    /// Underside channel supersonic or choked (exit gap below inlet gap).
    pub underside: UndersideRegime,
    /// Where the pressure pulse's three breakpoints (start, peak, end) lie
    /// relative to the underside's ends and the side faces' stations, two
    /// digits per station; `None` without a pulse.
    pub pulse_pieces: Option<u64>,
    /// The corner and aft gaps held at their floor (closed channel).
    pub corner_closed: bool,
    pub aft_closed: bool,
    /// Absolute reference pressure: the outer surface's level formula
    /// (unpitched, expanding, floored at the base level); `None` for gauge.
    pub leeward: Option<LeewardPiece>,
}

impl LoadBranch {
    /// The branch as one number, for the integrator's comparison.
    pub fn token(&self) -> u64 {
        let scoop = match self.scoop {
            ScoopFlow::Attached => 0,
            ScoopFlow::Detached => 1,
            ScoopFlow::Stagnation => 2,
        };
        let underside = match self.underside {
            UndersideRegime::Supersonic => 0,
            UndersideRegime::Choked => 1,
        };
        let leeward = match self.leeward {
            None => 0,
            Some(LeewardPiece::Unpitched) => 1,
            Some(LeewardPiece::Expanding) => 2,
            Some(LeewardPiece::AtBase) => 3,
        };
        let pulse = self.pulse_pieces.map_or(0, |p| 1 + p);
        scoop
            | u64::from(self.outer_compressed) << 2
            | underside << 3
            | u64::from(self.corner_closed) << 4
            | u64::from(self.aft_closed) << 5
            | leeward << 6
            | pulse << 8
    }
}

/// The pulse's piece at each station its pressure is read or integrated to:
/// s = 0 and s = L (the band's ends) and each side face's station. Each gets
/// 0 (before the start), 1 (rising), 2 (falling) or 3 (past the end), one
/// base-4 digit per station.
pub fn pulse_pieces(p: &UndersidePressure, surfaces: &InteractionSurfaces) -> Option<u64> {
    let UndersidePressure::Triangular { start, end, .. } = *p else {
        return None;
    };
    let mid = 0.5 * (start + end);
    let piece = |s: f64| u64::from(s > start) + u64::from(s > mid) + u64::from(s > end);
    let stations = [0.0, surfaces.underside_length]
        .into_iter()
        .chain(surfaces.side_faces.iter().map(|f| f.station));
    Some(stations.fold(0, |code: u64, s| code.wrapping_mul(4) + piece(s)))
}
