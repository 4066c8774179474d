//! Underside pressure of a petal (model.md §6.3; paper §2.2, eqs. 10, 45).
//!
//! The flow over the innermost scoop segment reaches the inner corner sonic
//! and either expands round the corner (Prandtl–Meyer) into a supersonic
//! underside flow carrying a triangular pressure pulse, or, when the channel
//! between petal and rod narrows aft, chokes and fills the channel with a
//! uniform subsonic pressure. Plain numbers in and out: no petal geometry
//! types, so every piece is testable on its own.
//!
//! Coordinate s: distance along the underside, aft from the corner, m.

use super::pitch::Pitch;
use crate::gas::{self, FlowBranch, GasError};
use crate::models::PulseBase;
use std::f64::consts::{FRAC_PI_2, PI};
use thiserror::Error;

/// Invalid input to the underside model.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum UndersideError {
    #[error("{quantity} = {value} is invalid: expected {expected}")]
    InvalidInput {
        quantity: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error(
        "corner turning pi - theta_f = {turning} rad reaches nu_max = {nu_max} rad: \
         the expansion ends in vacuum (choose a Mach cap to continue)"
    )]
    TurningBeyondMax { turning: f64, nu_max: f64 },
    #[error(transparent)]
    Gas(#[from] GasError),
}

fn require(
    ok: bool,
    quantity: &'static str,
    value: f64,
    expected: &'static str,
) -> Result<(), UndersideError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(UndersideError::InvalidInput {
            quantity,
            value,
            expected,
        })
    }
}

// ---------------------------------------------------------------- base level

/// What to do when the corner turning π − θf exceeds what a Prandtl–Meyer
/// expansion can reach (model.md §6.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ExpansionLimit {
    /// Turning ≥ ν_max is an error.
    Strict,
    /// The underside Mach number is capped at the freestream Mach number:
    /// the expansion never goes further than ν(M∞).
    #[default]
    CapAtFreestreamMach,
    /// The underside Mach number is capped at this value (>= 1).
    CapMach(f64),
}

/// The supersonic base level on the underside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseLevel {
    /// Underside Mach number M2 after the corner expansion.
    pub mach: f64,
    /// Static pressure P2, Pa.
    pub pressure: f64,
    /// The turning actually applied, ν(M2), rad (less than π − θf if capped).
    pub turning: f64,
    /// Whether the expansion limit cut the turning short.
    pub capped: bool,
}

/// Sonic corner, then a Prandtl–Meyer turn of π − θf: ν(M2) = π − θf,
/// P2 = p0'·(p/p0)(M2) (model.md §6.3.1; paper eq. 45).
pub fn base_level(
    scoop_stagnation_pressure: f64,
    theta_f_inner: f64,
    gamma: f64,
    freestream_mach: f64,
    limit: ExpansionLimit,
) -> Result<BaseLevel, UndersideError> {
    base_level_from(
        scoop_stagnation_pressure,
        1.0,
        theta_f_inner,
        gamma,
        freestream_mach,
        limit,
    )
}

/// A stream at Mach `mach_in` ≥ 1 and total pressure p0 turned round the
/// corner by π − θf: ν(M2) = ν(M_in) + π − θf, P2 = p0·(p/p0)(M2)
/// (model.md §6.3.1, §6.4.1: M_in = 1 for a sonic corner, the scoop's own
/// post-shock Mach number for `attached_corner = "scoop_state"`).
pub fn base_level_from(
    scoop_stagnation_pressure: f64,
    mach_in: f64,
    theta_f_inner: f64,
    gamma: f64,
    freestream_mach: f64,
    limit: ExpansionLimit,
) -> Result<BaseLevel, UndersideError> {
    let p0 = scoop_stagnation_pressure;
    require(
        mach_in.is_finite() && mach_in >= 1.0,
        "Mach number at the corner",
        mach_in,
        ">= 1",
    )?;
    require(p0 > 0.0, "scoop stagnation pressure (Pa)", p0, "> 0")?;
    let tf = theta_f_inner;
    require(
        tf > 0.0 && tf <= PI,
        "inner scoop angle theta_f (rad)",
        tf,
        "0 < theta_f <= pi",
    )?;
    let nu_in = gas::prandtl_meyer(mach_in, gamma)?;
    // The Prandtl–Meyer angle to reach: the corner's own plus the turn.
    let turning = nu_in + PI - tf;
    let nu_max = gas::prandtl_meyer_max(gamma)?;
    let cap = match limit {
        ExpansionLimit::Strict => None,
        ExpansionLimit::CapAtFreestreamMach => Some(freestream_mach),
        ExpansionLimit::CapMach(m) => Some(m),
    };
    let (mach, capped) = match cap {
        None if turning >= nu_max => {
            return Err(UndersideError::TurningBeyondMax { turning, nu_max });
        }
        None => (gas::mach_from_prandtl_meyer(turning, gamma)?, false),
        Some(m_cap) => {
            require(m_cap >= 1.0, "underside Mach cap", m_cap, ">= 1")?;
            if turning >= gas::prandtl_meyer(m_cap, gamma)? {
                (m_cap, true)
            } else {
                (gas::mach_from_prandtl_meyer(turning, gamma)?, false)
            }
        }
    };
    Ok(BaseLevel {
        mach,
        pressure: p0 / gas::stagnation_pressure_ratio(mach, gamma)?,
        turning: gas::prandtl_meyer(mach, gamma)? - nu_in,
        capped,
    })
}

// ---------------------------------------------------------------- pulse location

/// Where the underside pressure pulse starts (S_b) and ends (S_e), m along s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseSpan {
    pub start: f64,
    pub end: f64,
}

impl PulseSpan {
    /// The peak of the triangular pulse: halfway between S_b and S_e.
    pub fn peak_at(&self) -> f64 {
        0.5 * (self.start + self.end)
    }
}

/// Eq. 10 re-derived (model.md §6.3.2):
/// S_b = −δ cos θf / sin(θf − α),
/// S_e = S_b + δ sin θf / sin(θf − α) · (cos α cot μ − sin α)/(sin α cot μ + cos α).
///
/// `None` when the construction has no pulse: the scoop line does not reach
/// the rod (sin(θf − α) <= 0), or the reflected Mach wave does not reach the
/// underside aft of S_b (cot μ <= tan α).
pub fn pulse_location(
    corner_height: f64,
    theta_f: f64,
    pitch: f64,
    mach_angle: f64,
) -> Result<Option<PulseSpan>, UndersideError> {
    let (delta, tf, alpha, mu) = (corner_height, theta_f, pitch, mach_angle);
    require(delta > 0.0, "corner height delta (m)", delta, "> 0")?;
    require(
        tf > 0.0 && tf <= PI,
        "scoop angle theta_f (rad)",
        tf,
        "0 < theta_f <= pi",
    )?;
    require(
        alpha.abs() < FRAC_PI_2,
        "petal pitch alpha (rad)",
        alpha,
        "|alpha| < pi/2",
    )?;
    require(
        mu > 0.0 && mu <= FRAC_PI_2,
        "Mach angle mu (rad)",
        mu,
        "0 < mu <= pi/2",
    )?;
    Ok(pulse_span(
        delta,
        tf.sin_cos(),
        alpha.sin_cos(),
        mu.cos() / mu.sin(),
    ))
}

/// Eq. 10 from the sines and cosines of θf and α and cot μ, inputs already
/// checked (the closed form of [`pulse_location`]).
fn pulse_span(
    delta: f64,
    (sin_tf, cos_tf): (f64, f64),
    (sa, ca): (f64, f64),
    cot_mu: f64,
) -> Option<PulseSpan> {
    // sin(θf − α)
    let sin_ta = sin_tf * ca - cos_tf * sa;
    let spread = ca * cot_mu - sa;
    if sin_ta <= 0.0 || spread <= 0.0 {
        return None;
    }
    let start = -delta * cos_tf / sin_ta;
    let end = start + delta * sin_tf / sin_ta * spread / (sa * cot_mu + ca);
    // θf = π (a flat underside continuation) leaves a pulse of zero width.
    (end > start).then_some(PulseSpan { start, end })
}

// ---------------------------------------------------------------- pulse magnitude

/// Plateau-pressure correlation for turbulent separation (model.md §6.3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlateauCorrelation {
    /// Zukoski (1967): p_plateau/p1 = 1 + M1/2.
    #[default]
    Zukoski,
}

impl PlateauCorrelation {
    /// p_plateau/p1 for an undisturbed flow at Mach `mach` (>= 1).
    pub fn pressure_ratio(&self, mach: f64) -> f64 {
        match self {
            PlateauCorrelation::Zukoski => 1.0 + 0.5 * mach,
        }
    }
}

// ---------------------------------------------------------------- distribution

/// Pressure along the underside coordinate s (model.md §6.3.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UndersidePressure {
    /// The same pressure everywhere (choked channel, or no pulse).
    Uniform { pressure: f64 },
    /// `base` everywhere except a triangle rising linearly from `base` at
    /// `start` to `peak` halfway to `end`, and falling back to `base` at `end`.
    Triangular {
        base: f64,
        peak: f64,
        start: f64,
        end: f64,
    },
}

impl UndersidePressure {
    /// p(s), Pa.
    pub fn pressure_at(&self, s: f64) -> f64 {
        self.pressure_on(s, None)
    }

    /// p(s) on the pulse's piece `piece` (`None`: the piece s is on), Pa:
    /// a held piece's formula continued past its ends (model.md §3.9).
    pub fn pressure_on(&self, s: f64, piece: Option<u64>) -> f64 {
        match *self {
            UndersidePressure::Uniform { pressure } => pressure,
            UndersidePressure::Triangular {
                base,
                peak,
                start,
                end,
            } => {
                let piece = piece.unwrap_or_else(|| pulse_piece(start, end, s));
                base + (peak - base) * unit_triangle_on(s, start, end, piece)
            }
        }
    }

    /// ∫ p ds from s0 to s1 (negative if s1 < s0), N/m.
    pub fn integral(&self, s0: f64, s1: f64) -> f64 {
        self.moments(s0, s1).0
    }

    /// ∫ p s ds from s0 to s1 (negative if s1 < s0), N.
    pub fn first_moment(&self, s0: f64, s1: f64) -> f64 {
        self.moments(s0, s1).1
    }

    /// (∫ p ds, ∫ p s ds) from s0 to s1 in closed form: the base level over
    /// the interval plus the pulse's height times the unit triangle's
    /// moments. Those depend on the span only, so they are ready before the
    /// pressures are (model.md §6.3.5).
    pub fn moments(&self, s0: f64, s1: f64) -> (f64, f64) {
        if s1 < s0 {
            let (a, b) = self.moments(s1, s0);
            return (-a, -b);
        }
        self.moments_on(s0, s1, None)
    }

    /// `moments` over s0 ≤ s1 with the pulse's pieces at s0 and s1 given
    /// (`None`: the pieces they are on): the held pieces' formulas
    /// continued past their ends (model.md §3.9).
    pub fn moments_on(&self, s0: f64, s1: f64, pieces: Option<(u64, u64)>) -> (f64, f64) {
        let (w0, w1) = (s1 - s0, 0.5 * (s1 * s1 - s0 * s0));
        match *self {
            UndersidePressure::Uniform { pressure } => (pressure * w0, pressure * w1),
            UndersidePressure::Triangular {
                base,
                peak,
                start,
                end,
            } => {
                let pieces = pieces
                    .unwrap_or_else(|| (pulse_piece(start, end, s0), pulse_piece(start, end, s1)));
                let (a, b) = unit_triangle_moments(start, end, s0, s1, pieces);
                let height = peak - base;
                (base * w0 + height * a, base * w1 + height * b)
            }
        }
    }
}

/// The triangle's piece at s: 0 before its start, 1 rising, 2 falling, 3
/// past its end (model.md §3.9).
pub fn pulse_piece(start: f64, end: f64, s: f64) -> u64 {
    let mid = 0.5 * (start + end);
    u64::from(s > start) + u64::from(s > mid) + u64::from(s > end)
}

/// The unit triangle on [start, end] (1 at the midpoint, 0 at the ends and
/// beyond) at s, by the formula of piece `piece`: 0 off the pulse, the
/// rising or the falling line on it.
fn unit_triangle_on(s: f64, start: f64, end: f64, piece: u64) -> f64 {
    let half = 0.5 * (end - start);
    match piece {
        1 if half > 0.0 => (s - start) / half,
        2 if half > 0.0 => (end - s) / half,
        _ => 0.0,
    }
}

/// (∫ τ ds, ∫ τ s ds) over [s0, s1] (s0 ≤ s1) of the unit triangle τ on
/// [start, end], s0 on piece `pieces.0` and s1 on `pieces.1`: each piece's
/// line integrated between its breakpoints, clipped to the interval
/// (trapezoid rule, exact for a linear integrand). On the pieces the ends
/// are on this is the triangle's clipped area and moment; on held pieces it
/// continues their lines past the breakpoints they have crossed.
fn unit_triangle_moments(
    start: f64,
    end: f64,
    s0: f64,
    s1: f64,
    (p0, p1): (u64, u64),
) -> (f64, f64) {
    let breaks = [start, 0.5 * (start + end), end];
    let (mut a, mut b) = (0.0, 0.0);
    for piece in p0..=p1 {
        if piece == 0 || piece == 3 {
            continue;
        }
        let x0 = if piece == p0 {
            s0
        } else {
            breaks[piece as usize - 1]
        };
        let x1 = if piece == p1 {
            s1
        } else {
            breaks[piece as usize]
        };
        let (e0, e1) = (
            unit_triangle_on(x0, start, end, piece),
            unit_triangle_on(x1, start, end, piece),
        );
        let w = x1 - x0;
        a += 0.5 * w * (e0 + e1);
        b += w / 6.0 * (e0 * (2.0 * x0 + x1) + e1 * (x0 + 2.0 * x1));
    }
    (a, b)
}

// ---------------------------------------------------------------- choking

/// How choking of the petal–rod channel is judged (model.md §6.3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChokingJudgement {
    /// 1-D inviscid: the flow enters sonic through the inlet gap, so an exit
    /// gap smaller than the inlet gap chokes the channel.
    #[default]
    ExitNarrowerThanInlet,
    /// Never choked (the paper's original supersonic model).
    Never,
}

/// Flow regime in the underside channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UndersideRegime {
    /// Corner expansion, base level and pulse.
    Supersonic,
    /// Sonic throat at the exit; uniform subsonic pressure.
    Choked,
}

/// Subsonic pressure in a choked channel: inlet Mach from A/A* = h_in/h_exit
/// on the subsonic branch, p = p0'·(p/p0)(M_in). Returns (M_in, p).
pub fn choked_pressure(
    scoop_stagnation_pressure: f64,
    inlet_gap: f64,
    exit_gap: f64,
    gamma: f64,
) -> Result<(f64, f64), UndersideError> {
    let p0 = scoop_stagnation_pressure;
    require(p0 > 0.0, "scoop stagnation pressure (Pa)", p0, "> 0")?;
    require(inlet_gap > 0.0, "inlet gap height (m)", inlet_gap, "> 0")?;
    require(exit_gap > 0.0, "exit gap height (m)", exit_gap, "> 0")?;
    require(
        exit_gap <= inlet_gap,
        "exit gap height (m)",
        exit_gap,
        "<= the inlet gap for a choked channel",
    )?;
    let mach = gas::mach_from_area_ratio(inlet_gap / exit_gap, gamma, FlowBranch::Subsonic)?;
    Ok((mach, p0 / gas::stagnation_pressure_ratio(mach, gamma)?))
}

// ---------------------------------------------------------------- whole model

/// The replaceable choices of the underside model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UndersideModel {
    pub expansion_limit: ExpansionLimit,
    pub plateau: PlateauCorrelation,
    /// Scales the pulse's excess over the base level (1 = the correlation).
    pub pulse_factor: f64,
    /// The level the pulse's peak is scaled on (model.md §6.3.3).
    pub pulse_base: PulseBase,
    pub choking: ChokingJudgement,
}

impl Default for UndersideModel {
    fn default() -> Self {
        UndersideModel {
            expansion_limit: ExpansionLimit::default(),
            plateau: PlateauCorrelation::default(),
            pulse_factor: 1.0,
            pulse_base: PulseBase::Corner,
            choking: ChokingJudgement::default(),
        }
    }
}

/// Inputs of the underside model, SI and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UndersideInputs {
    pub freestream_mach: f64,
    pub gamma: f64,
    /// Stagnation pressure p0' of the flow over the innermost scoop segment, Pa.
    pub scoop_stagnation_pressure: f64,
    /// θf of the innermost scoop segment, rad.
    pub theta_f_inner: f64,
    /// δ: height of the inner corner above the rod surface, m.
    pub corner_height: f64,
    /// α: petal pitch, front out positive.
    pub pitch: Pitch,
    /// Length of the underside, m.
    pub length: f64,
    /// Gap between underside and rod at the corner and at the aft end, m.
    pub inlet_gap: f64,
    pub exit_gap: f64,
}

/// The underside solution: regime, flow state and pressure distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UndersideSolution {
    pub regime: UndersideRegime,
    /// Underside Mach number: M2 (supersonic) or the inlet Mach (choked).
    pub mach: f64,
    /// The supersonic base level (`None` when choked).
    pub base: Option<BaseLevel>,
    /// The pulse location (`None` when choked or when there is no pulse).
    pub pulse: Option<PulseSpan>,
    pub pressure: UndersidePressure,
    pub length: f64,
}

/// The parts of the supersonic underside that depend only on the inner scoop
/// angle, γ and M∞: the corner expansion as a pressure ratio, the Mach angle
/// of the underside flow and the plateau excess. A trajectory computes them
/// once (`UndersideModel::expansion`) instead of at every stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerExpansion {
    /// Underside Mach number M2.
    pub mach: f64,
    /// P2 / p0'.
    pub pressure_ratio: f64,
    pub turning: f64,
    pub capped: bool,
    /// Mach angle of the underside flow, rad.
    pub mu: f64,
    /// The pulse peak's excess over P2, p_peak/P2 − 1: the plateau
    /// correlation's at M2 (`pulse_base = "corner"`) or the M2 stream's
    /// pitot ratio's (`"stagnation"`, model.md §6.3.3).
    pub pulse_excess: f64,
    /// sin θf, cos θf of the inner scoop angle and cot μ, for eq. 10.
    pub sin_cos_theta_f: (f64, f64),
    pub cot_mu: f64,
}

impl CornerExpansion {
    /// The base level for a stagnation pressure p0' (it scales with p0').
    pub fn base_level(&self, scoop_stagnation_pressure: f64) -> BaseLevel {
        BaseLevel {
            mach: self.mach,
            pressure: scoop_stagnation_pressure * self.pressure_ratio,
            turning: self.turning,
            capped: self.capped,
        }
    }
}

impl UndersideModel {
    /// The corner expansion for an inner scoop angle (model.md §6.3.1–6.3.3).
    pub fn expansion(
        &self,
        theta_f_inner: f64,
        gamma: f64,
        freestream_mach: f64,
    ) -> Result<CornerExpansion, UndersideError> {
        self.expansion_from(1.0, theta_f_inner, gamma, freestream_mach)
    }

    /// The corner expansion of a stream reaching the corner at Mach
    /// `mach_in` ≥ 1 ([`base_level_from`]); its pressure ratio is P2 over
    /// that stream's total pressure.
    pub fn expansion_from(
        &self,
        mach_in: f64,
        theta_f_inner: f64,
        gamma: f64,
        freestream_mach: f64,
    ) -> Result<CornerExpansion, UndersideError> {
        // base_level is linear in p0': evaluate it at p0' = 1.
        let unit = base_level_from(
            1.0,
            mach_in,
            theta_f_inner,
            gamma,
            freestream_mach,
            self.expansion_limit,
        )?;
        let mu = gas::mach_angle(unit.mach, gamma)?;
        Ok(CornerExpansion {
            mach: unit.mach,
            pressure_ratio: unit.pressure,
            turning: unit.turning,
            capped: unit.capped,
            mu,
            pulse_excess: match self.pulse_base {
                PulseBase::Corner => self.plateau.pressure_ratio(unit.mach) - 1.0,
                PulseBase::Stagnation => gas::pitot_pressure_ratio(unit.mach, gamma)? - 1.0,
            },
            sin_cos_theta_f: theta_f_inner.sin_cos(),
            cot_mu: mu.cos() / mu.sin(),
        })
    }

    /// Solve the underside model (model.md §6.3).
    pub fn solve(&self, inp: &UndersideInputs) -> Result<UndersideSolution, UndersideError> {
        self.solve_with(inp, None)
    }

    /// The inputs' checks, each with its message (model.md §6.3).
    fn check_inputs(&self, inp: &UndersideInputs) -> Result<(), UndersideError> {
        require(
            inp.freestream_mach >= 1.0,
            "freestream Mach number",
            inp.freestream_mach,
            ">= 1",
        )?;
        require(inp.length > 0.0, "underside length (m)", inp.length, "> 0")?;
        require(
            inp.scoop_stagnation_pressure > 0.0,
            "scoop stagnation pressure (Pa)",
            inp.scoop_stagnation_pressure,
            "> 0",
        )?;
        // Checked in every regime, although only the supersonic one uses them.
        require(
            inp.corner_height > 0.0,
            "corner height delta (m)",
            inp.corner_height,
            "> 0",
        )?;
        // |α| < π/2 is cos α > 0 (NaN fails it too); the angle itself is
        // computed only for the message.
        if !(inp.pitch.cos > 0.0 && inp.pitch.sin.is_finite()) {
            return Err(UndersideError::InvalidInput {
                quantity: "petal pitch alpha (rad)",
                value: inp.pitch.angle(),
                expected: "|alpha| < pi/2",
            });
        }
        require(
            inp.inlet_gap > 0.0,
            "inlet gap height (m)",
            inp.inlet_gap,
            "> 0",
        )?;
        require(
            inp.exit_gap > 0.0,
            "exit gap height (m)",
            inp.exit_gap,
            "> 0",
        )?;
        require(
            self.pulse_factor >= 0.0,
            "pulse magnitude factor",
            self.pulse_factor,
            ">= 0",
        )?;
        Ok(())
    }

    /// `solve` with the corner expansion computed beforehand for the same
    /// θf, γ and M∞ (the result is the same; only the cost differs).
    pub fn solve_with(
        &self,
        inp: &UndersideInputs,
        prepared: Option<&CornerExpansion>,
    ) -> Result<UndersideSolution, UndersideError> {
        self.check_inputs(inp)?;
        let choked = match self.choking {
            ChokingJudgement::ExitNarrowerThanInlet => inp.exit_gap < inp.inlet_gap,
            ChokingJudgement::Never => false,
        };
        if choked {
            let (mach, p) = choked_pressure(
                inp.scoop_stagnation_pressure,
                inp.inlet_gap,
                inp.exit_gap,
                inp.gamma,
            )?;
            return Ok(UndersideSolution {
                regime: UndersideRegime::Choked,
                mach,
                base: None,
                pulse: None,
                pressure: UndersidePressure::Uniform { pressure: p },
                length: inp.length,
            });
        }
        let expansion = match prepared {
            Some(e) => *e,
            None => self.expansion(inp.theta_f_inner, inp.gamma, inp.freestream_mach)?,
        };
        let base = expansion.base_level(inp.scoop_stagnation_pressure);
        // θf and μ were checked when the expansion was made; δ and α above.
        let pulse = pulse_span(
            inp.corner_height,
            expansion.sin_cos_theta_f,
            (inp.pitch.sin, inp.pitch.cos),
            expansion.cot_mu,
        );
        let pressure = match pulse {
            Some(span) => UndersidePressure::Triangular {
                base: base.pressure,
                peak: base.pressure * (1.0 + self.pulse_factor * expansion.pulse_excess),
                start: span.start,
                end: span.end,
            },
            None => UndersidePressure::Uniform {
                pressure: base.pressure,
            },
        };
        Ok(UndersideSolution {
            regime: UndersideRegime::Supersonic,
            mach: base.mach,
            base: Some(base),
            pulse,
            pressure,
            length: inp.length,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_peaks_halfway() {
        let p = UndersidePressure::Triangular {
            base: 1.0,
            peak: 3.0,
            start: 0.0,
            end: 2.0,
        };
        assert_eq!(p.pressure_at(1.0), 3.0);
        assert_eq!(p.pressure_at(0.5), 2.0);
        assert_eq!(p.pressure_at(-1.0), 1.0);
        assert_eq!(p.pressure_at(5.0), 1.0);
    }

    #[test]
    fn bad_corner_height_names_the_value() {
        let e = pulse_location(-1.0, 1.5, 0.0, 0.3).unwrap_err();
        assert!(e.to_string().contains("corner height"));
        assert!(e.to_string().contains("-1"));
    }
}
