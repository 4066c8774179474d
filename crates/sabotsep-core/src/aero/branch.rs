//! Which smooth piece of the interaction load's formulas a pose is on
//! (model.md §3.9). Inside one piece the load is a smooth function of the
//! state; where the piece changes the load has a kink or a jump, which an
//! integration step must not straddle. The integrator asks for this as a
//! token and ends a step where it changes.

use super::interaction::{InteractionSurfaces, ScoopFlow};
use super::leeward::LeewardPiece;
use super::underside::{pulse_piece, UndersidePressure, UndersideRegime};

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

/// Bits of a token whose change a held evaluation does not continue: the
/// scoop's flow (a jump of its pressure when the shock detaches), the outer
/// segment's sign (an oblique shock has no continuation to δ < 0), the
/// channel's regime, and the gaps at their floor (the channel's formulas
/// have no continuation to a gap below it, which soon is negative).
const UNHELD_BITS: u64 = 0b11_1111;
const PULSE_SHIFT: u32 = 8;

/// The pieces a held evaluation keeps (model.md §3.9), read back from the
/// token of the step's start: the outer surface's level formula and the
/// pulse's piece at each of its stations. A state the loads refused
/// (`u64::MAX`) holds none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeldPieces {
    pub leeward: Option<LeewardPiece>,
    /// The pulse's pieces as `LoadBranch::pulse_pieces` (`None`: no pulse).
    pub pulse_pieces: Option<u64>,
}

impl HeldPieces {
    pub fn of_token(token: u64) -> Option<Self> {
        if token == u64::MAX {
            return None;
        }
        let leeward = match (token >> 6) & 3 {
            1 => Some(LeewardPiece::Unpitched),
            2 => Some(LeewardPiece::Expanding),
            3 => Some(LeewardPiece::AtBase),
            _ => None,
        };
        let pulse = token >> PULSE_SHIFT;
        Some(Self {
            leeward,
            pulse_pieces: (pulse != 0).then(|| pulse - 1),
        })
    }

    /// The held piece of the pulse at station `index` of `count` (the
    /// order of `pulse_pieces`: s = 0, s = L, then the side faces').
    pub fn pulse_piece(&self, index: usize, count: usize) -> Option<u64> {
        self.pulse_pieces
            .map(|p| (p >> (2 * (count - 1 - index))) & 3)
    }
}

/// Whether a held evaluation continues the interaction load smoothly from
/// branch `from` across the switch to `to` (model.md §3.9): the kinks of
/// the leeward level and of the pulse's pieces are continued; a change of
/// any other piece (`UNHELD_BITS`) or of the pulse's presence is not (the
/// step is taken again up to it), nor is a state the loads refused
/// (`u64::MAX`).
pub fn holds_across(from: u64, to: u64) -> bool {
    let pulsed = |token: u64| token >> PULSE_SHIFT != 0;
    from != u64::MAX
        && to != u64::MAX
        && (from ^ to) & UNHELD_BITS == 0
        && pulsed(from) == pulsed(to)
}

/// Whether a state on branch `actual` is off the pieces a held evaluation
/// keeps from branch `held` (model.md §3.9): the pulse's and the leeward
/// level's. The other pieces follow the state in every evaluation anyway,
/// and a refused state (`u64::MAX`) holds none.
pub fn leaves_held(held: u64, actual: u64) -> bool {
    held != u64::MAX && (held ^ actual) & !UNHELD_BITS != 0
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
            | pulse << PULSE_SHIFT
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
    let piece = |s: f64| pulse_piece(start, end, s);
    // `surfaces.pulse_stations()` of them, in this order.
    let stations = [0.0, surfaces.underside_length]
        .into_iter()
        .chain(surfaces.side_faces.iter().map(|f| f.station));
    Some(stations.fold(0, |code: u64, s| code.wrapping_mul(4) + piece(s)))
}
