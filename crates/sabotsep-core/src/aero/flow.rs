//! Freestream conditions and the quantities every pressure model derives
//! from them (model.md §6.0).

use crate::gas::{self, GasError};

/// Undisturbed air seen by the rod, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freestream {
    /// Static pressure p∞, Pa.
    pub pressure: f64,
    /// Density ρ∞, kg/m³.
    pub density: f64,
    /// Ratio of specific heats γ.
    pub gamma: f64,
    /// Speed of sound a∞, m/s.
    pub speed_of_sound: f64,
}

/// What the pressure models need, computed once per trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowState {
    pub free: Freestream,
    /// Flight speed V of the rod, m/s.
    pub velocity: f64,
    /// M∞ = V / a∞.
    pub mach: f64,
    /// Dynamic pressure q∞ = ½ ρ∞ V², Pa.
    pub q: f64,
    /// Pitot (normal-shock stagnation) pressure p0', Pa (paper eq. 44).
    pub pitot: f64,
    /// Modified-Newtonian Cp_max = (p0' − p∞)/q∞ (model.md §6.2).
    pub cp_max_modified: f64,
    /// Attached oblique shocks in this stream (θ_max and the cubic's
    /// coefficients prepared).
    pub shocks: gas::ShockStream,
    /// p*/p0 of the gas: the sonic pressure of a stagnation pressure (§2.1).
    pub sonic_pressure_ratio: f64,
    /// ν(M∞), rad, and p0/p at M∞: where a Prandtl–Meyer expansion of the
    /// freestream starts (§2.1, §2.5; model.md §6.4.4).
    pub prandtl_meyer: f64,
    pub stagnation_ratio: f64,
    /// The base level p_b = p∞ + q∞ Cp_b, Cp_b = −1/M∞², Pa (model.md §6.4.4).
    pub base_pressure: f64,
    /// ν where the expansion of the freestream reaches the base level
    /// (ν_max if it never does): the outer surface's level is floored there
    /// (model.md §6.4.4).
    pub prandtl_meyer_at_base: f64,
}

impl FlowState {
    pub fn new(free: Freestream, velocity: f64) -> Result<Self, GasError> {
        let g = free.gamma;
        let mach = velocity / free.speed_of_sound;
        let q = 0.5 * free.density * velocity * velocity;
        let pitot = free.pressure * gas::pitot_pressure_ratio(mach, g)?;
        let shocks = gas::ShockStream::new(mach, g)?;
        let stagnation_ratio = gas::stagnation_pressure_ratio(mach, g)?;
        let base_pressure = free.pressure - q / (mach * mach);
        // p_L = p_b where p0/p(M_L) = (p∞/p_b) p0/p(M∞): closed form in M_L.
        let prandtl_meyer_at_base = if base_pressure > 0.0 {
            let ratio = stagnation_ratio * free.pressure / base_pressure;
            gas::prandtl_meyer(gas::mach_from_stagnation_pressure_ratio(ratio, g)?, g)?
        } else {
            gas::prandtl_meyer_max(g)?
        };
        Ok(Self {
            free,
            velocity,
            mach,
            q,
            pitot,
            cp_max_modified: (pitot - free.pressure) / q,
            shocks,
            sonic_pressure_ratio: gas::sonic_ratios(g)?.pressure,
            prandtl_meyer: gas::prandtl_meyer(mach, g)?,
            stagnation_ratio,
            base_pressure,
            prandtl_meyer_at_base,
        })
    }

    /// Largest deflection an attached oblique shock turns at M∞, rad.
    pub fn max_deflection(&self) -> f64 {
        self.shocks.max.deflection
    }
}
