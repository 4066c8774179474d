//! Perfect-gas relations (model.md §2): isentropic ratios, normal and
//! oblique shocks, Prandtl–Meyer expansion, the Rayleigh pitot formula.
//!
//! Calorically perfect gas, γ explicit in every call, angles in radians.
//! Free functions returning `Result<_, GasError>`: out-of-range input is a
//! typed error carrying the offending value, never a NaN.

use std::f64::consts::{FRAC_PI_2, PI};
use thiserror::Error;

/// Invalid input to a gas-dynamic relation, or a shock that cannot attach.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum GasError {
    #[error("ratio of specific heats gamma = {gamma} is invalid: expected a finite value > 1")]
    InvalidGamma { gamma: f64 },
    #[error("Mach number {mach} is invalid: expected a finite value >= 0")]
    InvalidMach { mach: f64 },
    #[error("Mach number {mach} is subsonic: this relation needs a supersonic Mach number >= 1")]
    SubsonicMach { mach: f64 },
    #[error("deflection angle {deflection} rad is invalid: expected a finite value >= 0")]
    InvalidDeflection { deflection: f64 },
    #[error(
        "shock detached: deflection {deflection} rad exceeds the maximum {max_deflection} rad \
         for an attached shock at Mach {mach}"
    )]
    Detached {
        mach: f64,
        deflection: f64,
        max_deflection: f64,
    },
    #[error("shock angle {beta} rad is invalid: expected asin(1/M) <= beta <= pi/2 (here asin(1/M) = {mach_angle} rad)")]
    InvalidShockAngle { beta: f64, mach_angle: f64 },
    #[error(
        "Prandtl-Meyer angle {nu} rad is out of range: expected 0 <= nu < nu_max = {nu_max} rad"
    )]
    PrandtlMeyerOutOfRange { nu: f64, nu_max: f64 },
    #[error("area ratio A/A* = {area_ratio} is invalid: expected a finite value >= 1")]
    InvalidAreaRatio { area_ratio: f64 },
    #[error("stagnation pressure ratio p0/p = {ratio} is invalid: expected a finite value >= 1")]
    InvalidStagnationRatio { ratio: f64 },
}

/// Which root of a two-valued relation is wanted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlowBranch {
    Subsonic,
    Supersonic,
}

/// The two attached oblique-shock solutions at one deflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShockBranch {
    /// Smaller wave angle, usually supersonic downstream: the one seen on ramps.
    #[default]
    Weak,
    /// Larger wave angle, subsonic downstream.
    Strong,
}

fn check_gamma(gamma: f64) -> Result<(), GasError> {
    if gamma.is_finite() && gamma > 1.0 {
        Ok(())
    } else {
        Err(GasError::InvalidGamma { gamma })
    }
}

fn check_mach(mach: f64, gamma: f64) -> Result<(), GasError> {
    check_gamma(gamma)?;
    if mach.is_finite() && mach >= 0.0 {
        Ok(())
    } else {
        Err(GasError::InvalidMach { mach })
    }
}

fn check_supersonic(mach: f64, gamma: f64) -> Result<(), GasError> {
    check_mach(mach, gamma)?;
    if mach >= 1.0 {
        Ok(())
    } else {
        Err(GasError::SubsonicMach { mach })
    }
}

// ---------------------------------------------------------------- isentropic
// model.md §2.1 (NACA Report 1135, isentropic relations).

/// T0/T = 1 + (γ−1)/2 M².
pub fn stagnation_temperature_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    check_mach(mach, gamma)?;
    Ok(1.0 + 0.5 * (gamma - 1.0) * mach * mach)
}

/// p0/p = (T0/T)^(γ/(γ−1)).
pub fn stagnation_pressure_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    Ok(stagnation_temperature_ratio(mach, gamma)?.powf(gamma / (gamma - 1.0)))
}

/// The Mach number with p0/p = `ratio` ≥ 1, the closed-form inverse of
/// [`stagnation_pressure_ratio`]: M² = (2/(γ−1)) (ratio^((γ−1)/γ) − 1).
pub fn mach_from_stagnation_pressure_ratio(ratio: f64, gamma: f64) -> Result<f64, GasError> {
    check_gamma(gamma)?;
    if !(ratio.is_finite() && ratio >= 1.0) {
        return Err(GasError::InvalidStagnationRatio { ratio });
    }
    Ok((2.0 / (gamma - 1.0) * (ratio.powf((gamma - 1.0) / gamma) - 1.0)).sqrt())
}

/// ρ0/ρ = (T0/T)^(1/(γ−1)).
pub fn stagnation_density_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    Ok(stagnation_temperature_ratio(mach, gamma)?.powf(1.0 / (gamma - 1.0)))
}

/// A/A* = (1/M) [2/(γ+1) (1 + (γ−1)/2 M²)]^((γ+1)/(2(γ−1))); infinite at M = 0.
pub fn area_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    let t0_t = stagnation_temperature_ratio(mach, gamma)?;
    let e = (gamma + 1.0) / (2.0 * (gamma - 1.0));
    Ok((2.0 * t0_t / (gamma + 1.0)).powf(e) / mach)
}

/// A/A* and its derivative d(A/A*)/dM = (A/A*)(M² − 1)/(M (1 + (γ−1)/2 M²)),
/// for an already validated M > 0 and γ > 1.
fn area_ratio_and_slope(mach: f64, gamma: f64) -> (f64, f64) {
    let t0_t = 1.0 + 0.5 * (gamma - 1.0) * mach * mach;
    let e = (gamma + 1.0) / (2.0 * (gamma - 1.0));
    let r = (2.0 * t0_t / (gamma + 1.0)).powf(e) / mach;
    (r, r * (mach * mach - 1.0) / (mach * t0_t))
}

/// The Mach number with A/A* = `area_ratio` on the chosen branch.
///
/// A/A* is monotone on each branch, so a bracketed, safeguarded Newton
/// iteration always converges.
pub fn mach_from_area_ratio(
    area_ratio_value: f64,
    gamma: f64,
    branch: FlowBranch,
) -> Result<f64, GasError> {
    check_gamma(gamma)?;
    let target = area_ratio_value;
    if !(target.is_finite() && target >= 1.0) {
        return Err(GasError::InvalidAreaRatio { area_ratio: target });
    }
    let f = |m: f64| {
        let (r, slope) = area_ratio_and_slope(m, gamma);
        (r - target, slope)
    };
    Ok(match branch {
        // A/A* decreases on (0, 1]: solve −f, which increases.
        FlowBranch::Subsonic => solve_increasing(
            |m| {
                let (v, d) = f(m);
                (-v, -d)
            },
            f64::MIN_POSITIVE,
            1.0,
        ),
        FlowBranch::Supersonic => {
            let mut hi = 2.0;
            while f(hi).0 < 0.0 {
                hi *= 2.0;
            }
            solve_increasing(f, 1.0, hi)
        }
    })
}

/// The root of an increasing `f` on [lo, hi] with f(lo) <= 0 <= f(hi);
/// `f` returns (value, slope). Newton steps that would leave the bracket
/// (or a zero slope) fall back to bisection, so the iteration cannot diverge.
fn solve_increasing(f: impl Fn(f64) -> (f64, f64), lo: f64, hi: f64) -> f64 {
    solve_increasing_from(f, lo, hi, 0.5 * (lo + hi))
}

/// [`solve_increasing`] with the first iterate `start` (clamped into the
/// bracket).
fn solve_increasing_from(f: impl Fn(f64) -> (f64, f64), lo: f64, hi: f64, start: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut x = start.clamp(lo, hi);
    // The previous iteration's Newton step, if it was one.
    let mut last_step: Option<f64> = None;
    for _ in 0..200 {
        let (v, slope) = f(x);
        if v == 0.0 {
            return x;
        }
        if v < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - v / slope;
        let step = (newton - x).abs();
        let rounding = 2.0 * f64::EPSILON * x.abs();
        // Converged: the Newton step is at rounding level, or quadratic
        // convergence (error after a step δₙ ≈ C δₙ², C ≈ δₙ/δₙ₋₁²) puts
        // the next iterate's error there (model.md §2.5). (Tested before
        // the bracket, which a step rounding to x itself would fail, sending
        // a converged iterate back to bisection.)
        let predicted = last_step.map_or(f64::INFINITY, |d| step * step * step / (d * d));
        if slope > 0.0 && (step <= rounding || (step < 1e-6 * x.abs() && predicted <= rounding)) {
            return newton;
        }
        let is_newton = slope > 0.0 && newton > lo && newton < hi;
        last_step = is_newton.then_some(step);
        let next = if is_newton { newton } else { 0.5 * (lo + hi) };
        let tol = 2.0 * f64::EPSILON * next.abs();
        if (next - x).abs() <= tol || hi - lo <= tol {
            return next;
        }
        x = next;
    }
    x
}

/// Ratios of the sonic (starred) state to the stagnation state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonicRatios {
    /// p*/p0 = (2/(γ+1))^(γ/(γ−1)).
    pub pressure: f64,
    /// T*/T0 = 2/(γ+1).
    pub temperature: f64,
    /// ρ*/ρ0 = (2/(γ+1))^(1/(γ−1)).
    pub density: f64,
}

/// The sonic state relative to stagnation (model.md §2.1).
pub fn sonic_ratios(gamma: f64) -> Result<SonicRatios, GasError> {
    check_gamma(gamma)?;
    let t = 2.0 / (gamma + 1.0);
    Ok(SonicRatios {
        pressure: t.powf(gamma / (gamma - 1.0)),
        temperature: t,
        density: t.powf(1.0 / (gamma - 1.0)),
    })
}

/// p*/p at Mach M — the paper's eq. 45 (there p*/P2):
/// [(1 + (γ−1)/2 M²)/(1 + (γ−1)/2)]^(γ/(γ−1)).
pub fn sonic_to_static_pressure_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    Ok(stagnation_pressure_ratio(mach, gamma)? * sonic_ratios(gamma)?.pressure)
}

// ---------------------------------------------------------------- normal shock
// model.md §2.2 (Rankine–Hugoniot, NACA Report 1135).

/// Conditions behind a shock, relative to those ahead of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShockJump {
    /// Downstream Mach number (for an oblique shock: the full downstream Mach).
    pub mach2: f64,
    pub p2_p1: f64,
    pub rho2_rho1: f64,
    pub t2_t1: f64,
    /// Stagnation-pressure ratio across the shock (≤ 1).
    pub p02_p01: f64,
}

/// The Rankine–Hugoniot jump for normal Mach number `mn` >= 1.
fn normal_jump(mn: f64, gamma: f64) -> ShockJump {
    let m2 = mn * mn;
    let g = gamma;
    // Written so that every ratio is exactly 1 at M = 1 (model.md §2.2: the
    // cautionary precedence bug gave ρ2/ρ1 = 1.6 there).
    let p2_p1 = 1.0 + 2.0 * g / (g + 1.0) * (m2 - 1.0);
    let mach2 = (((g - 1.0) * m2 + 2.0) / (2.0 * g * m2 - (g - 1.0))).sqrt();
    let rho2_rho1 = (g + 1.0) * m2 / ((g - 1.0) * m2 + 2.0);
    let t2_t1 = p2_p1 / rho2_rho1;
    // p02/p01 = (ρ2/ρ1)^(γ/(γ−1)) (p1/p2)^(1/(γ−1)).
    let p02_p01 = rho2_rho1.powf(g / (g - 1.0)) * p2_p1.powf(-1.0 / (g - 1.0));
    ShockJump {
        mach2,
        p2_p1,
        rho2_rho1,
        t2_t1,
        p02_p01,
    }
}

/// Normal shock at upstream Mach `mach` >= 1.
pub fn normal_shock(mach: f64, gamma: f64) -> Result<ShockJump, GasError> {
    check_supersonic(mach, gamma)?;
    Ok(normal_jump(mach, gamma))
}

/// Rayleigh pitot formula p02/p1: the stagnation pressure behind a normal
/// shock over the static pressure ahead (paper eq. 44, which prints it
/// correctly; model.md §2.3):
/// [(γ+1)M²/2]^(γ/(γ−1)) [(γ+1)/(2γM² − (γ−1))]^(1/(γ−1)).
pub fn pitot_pressure_ratio(mach: f64, gamma: f64) -> Result<f64, GasError> {
    check_supersonic(mach, gamma)?;
    let g = gamma;
    let m2 = mach * mach;
    let a = 0.5 * (g + 1.0) * m2;
    let b = (g + 1.0) / (2.0 * g * m2 - (g - 1.0));
    // a^(γ/(γ−1)) b^(1/(γ−1)) = a (a b)^(1/(γ−1)): one power instead of two.
    Ok(a * (a * b).powf(1.0 / (g - 1.0)))
}

/// Modified-Newtonian Cp_max = (p02/p∞ − 1)/(γM²/2) (model.md §2.3).
pub fn newtonian_cp_max(mach: f64, gamma: f64) -> Result<f64, GasError> {
    let p02_p1 = pitot_pressure_ratio(mach, gamma)?;
    Ok((p02_p1 - 1.0) / (0.5 * gamma * mach * mach))
}

// ---------------------------------------------------------------- oblique shock
// model.md §2.4 (NACA Report 1135, oblique shocks).

/// Mach angle μ = asin(1/M), M >= 1.
pub fn mach_angle(mach: f64, gamma: f64) -> Result<f64, GasError> {
    check_supersonic(mach, gamma)?;
    Ok((1.0 / mach).asin())
}

/// Flow deflection θ for wave angle β (the θ–β–M relation):
/// tan θ = 2 cot β (M² sin²β − 1)/(M²(γ + cos 2β) + 2).
pub fn deflection_from_wave_angle(mach: f64, beta: f64, gamma: f64) -> Result<f64, GasError> {
    let mu = mach_angle(mach, gamma)?;
    if !(beta.is_finite() && beta >= mu - 1e-14 && beta <= FRAC_PI_2 + 1e-14) {
        return Err(GasError::InvalidShockAngle {
            beta,
            mach_angle: mu,
        });
    }
    let m2 = mach * mach;
    let s = beta.sin();
    let num = 2.0 * beta.cos() / s * (m2 * s * s - 1.0);
    let den = m2 * (gamma + (2.0 * beta).cos()) + 2.0;
    Ok((num / den).atan().max(0.0))
}

/// The largest deflection with an attached shock, and the wave angle at it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxDeflection {
    pub deflection: f64,
    pub beta: f64,
}

/// Maximum deflection; sin²β at θ_max in closed form (model.md §2.4).
pub fn max_deflection(mach: f64, gamma: f64) -> Result<MaxDeflection, GasError> {
    check_supersonic(mach, gamma)?;
    let g = gamma;
    let m2 = mach * mach;
    let root = ((g + 1.0) * ((g + 1.0) * m2 * m2 + 8.0 * (g - 1.0) * m2 + 16.0)).sqrt();
    let sin2 = (((g + 1.0) * m2 - 4.0 + root) / (4.0 * g * m2)).clamp(0.0, 1.0);
    let beta = sin2.sqrt().asin();
    Ok(MaxDeflection {
        deflection: deflection_from_wave_angle(mach, beta, gamma)?,
        beta,
    })
}

/// An attached oblique shock: its wave angle and the jump across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObliqueShock {
    /// Wave angle β from the upstream flow direction, rad.
    pub beta: f64,
    pub jump: ShockJump,
}

/// Oblique shock turning a flow at Mach `mach` by `deflection` rad.
///
/// sin²β is a root of the cubic of NACA Report 1135 (model.md §2.4), solved in closed
/// (trigonometric) form: the largest root is the strong solution, the middle
/// one the weak, the smallest is the entropy-decreasing spurious root.
/// Past θ_max the error `Detached` is returned.
pub fn oblique_shock(
    mach: f64,
    deflection: f64,
    gamma: f64,
    branch: ShockBranch,
) -> Result<ObliqueShock, GasError> {
    ShockStream::new(mach, gamma)?.shock(deflection, branch)
}

/// A flow deflection θ by sin θ, cos θ and sin²θ. The square comes with them
/// because a caller may have a shorter route to it than squaring the sine
/// (the scoop's, from the unnormalised wind; model.md §6.4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    pub sin: f64,
    pub cos: f64,
    pub sin2: f64,
}

impl Turn {
    pub fn new(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self {
            sin,
            cos,
            sin2: sin * sin,
        }
    }
}

/// Attached oblique shocks in one stream. M and γ are fixed, so the cubic
/// in x = sin²β, x³ + b x² + c x + d = 0, has coefficients affine in
/// s = sin²θ (b = b0 + b1 s, c = c0 + c1 s, d = d0 (1 − s)) and a maximum
/// deflection that are computed once, for callers that solve many shocks in
/// the same stream (model.md §2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShockStream {
    pub mach: f64,
    pub gamma: f64,
    pub max: MaxDeflection,
    b0: f64,
    b1: f64,
    c0: f64,
    c1: f64,
    d0: f64,
    /// sin²β at θ_max, where the weak and strong roots merge.
    x_max: f64,
    /// sin²μ = 1/M², the Mach wave.
    x_min: f64,
    /// sin θ_max.
    sin_max: f64,
    /// 1/(γ−1) and γ/(γ−1), the pitot and isentropic stagnation powers.
    pitot_power: f64,
    isentropic_power: f64,
}

impl ShockStream {
    pub fn new(mach: f64, gamma: f64) -> Result<Self, GasError> {
        check_supersonic(mach, gamma)?;
        let (g, m2) = (gamma, mach * mach);
        let max = max_deflection(mach, gamma)?;
        Ok(Self {
            mach,
            gamma,
            max,
            b0: -(m2 + 2.0) / m2,
            b1: -g,
            c0: (2.0 * m2 + 1.0) / (m2 * m2),
            c1: (g + 1.0).powi(2) / 4.0 + (g - 1.0) / m2,
            d0: -1.0 / (m2 * m2),
            x_max: max.beta.sin().powi(2),
            x_min: 1.0 / m2,
            sin_max: max.deflection.sin(),
            pitot_power: 1.0 / (g - 1.0),
            isentropic_power: g / (g - 1.0),
        })
    }

    /// The shock turning the stream by `deflection` rad: wave angle and jump.
    pub fn shock(&self, deflection: f64, branch: ShockBranch) -> Result<ObliqueShock, GasError> {
        let (sin_d, cos_d) = self.checked(deflection)?.sin_cos();
        let x = self.sin2_beta(sin_d * sin_d, branch);
        let normal = normal_jump(self.normal_mach_sq(x).sqrt(), self.gamma);
        Ok(ObliqueShock {
            beta: x.sqrt().asin(),
            jump: ShockJump {
                mach2: downstream_mach(normal.mach2, x, sin_d, cos_d),
                ..normal
            },
        })
    }

    /// Only p2/p1 and p0'/p1, the stagnation pressure of the turned stream
    /// (the pitot pressure behind a normal shock if M2 > 1, isentropic if
    /// not), per unit upstream static pressure: what the scoop model needs at
    /// every stage (model.md §2.4). The deflection comes as its sine, cosine
    /// and squared sine, which the caller has (0 ≤ θ ≤ θ_max, so
    /// sin θ ≤ sin θ_max decides attachment). Written with M2² = P/Q from
    /// continuity, so that one division and no square root gives the pitot
    /// pressure's power base.
    pub fn pressure_and_stagnation(
        &self,
        turn: Turn,
        branch: ShockBranch,
    ) -> Result<(f64, f64), GasError> {
        let (sin_d, cos_d) = (turn.sin, turn.cos);
        if !(sin_d.is_finite() && sin_d >= 0.0 && cos_d.is_finite() && cos_d >= 0.0) {
            return Err(GasError::InvalidDeflection {
                deflection: sin_d.atan2(cos_d),
            });
        }
        if sin_d > self.sin_max {
            return Err(GasError::Detached {
                mach: self.mach,
                deflection: sin_d.atan2(cos_d),
                max_deflection: self.max.deflection,
            });
        }
        let g = self.gamma;
        let s2 = turn.sin2;
        let x = self.sin2_beta(s2, branch);
        let mn2 = self.normal_mach_sq(x);
        let p2_p1 = 1.0 + 2.0 * g / (g + 1.0) * (mn2 - 1.0);
        // M2² = P/Q without a square root (model.md §2.4): M2n² = n/d, and
        // continuity gives sin²(β − θ) through tan(β − θ) = (ρ1/ρ2) tan β.
        let n = (g - 1.0) * mn2 + 2.0;
        let d = 2.0 * g * mn2 - (g - 1.0);
        let big_g = (g + 1.0) * (g + 1.0) * self.mach * self.mach * mn2;
        let (p, q) = (big_g * (1.0 - x) + n * n, d * n);
        let p0_p2 = if p > q {
            // Rayleigh pitot: a (a b)^(1/(γ−1)) with a = (γ+1)M2²/2,
            // b = (γ+1)/(2γM2² − (γ−1)), so a b = (γ+1)²/2 · P/(2γP − (γ−1)Q).
            let a = 0.5 * (g + 1.0) * p / q;
            let ab = 0.5 * (g + 1.0) * (g + 1.0) * p / (2.0 * g * p - (g - 1.0) * q);
            a * ab.powf(self.pitot_power)
        } else {
            // Isentropic: (1 + (γ−1)/2 M2²)^(γ/(γ−1)).
            (1.0 + 0.5 * (g - 1.0) * p / q).powf(self.isentropic_power)
        };
        Ok((p2_p1, p2_p1 * p0_p2))
    }

    /// sin θ_max: a deflection of larger sine (and non-negative cosine)
    /// detaches the shock.
    pub fn sin_max_deflection(&self) -> f64 {
        self.sin_max
    }

    fn checked(&self, deflection: f64) -> Result<f64, GasError> {
        if !(deflection.is_finite() && deflection >= 0.0) {
            return Err(GasError::InvalidDeflection { deflection });
        }
        if deflection > self.max.deflection {
            return Err(GasError::Detached {
                mach: self.mach,
                deflection,
                max_deflection: self.max.deflection,
            });
        }
        Ok(deflection)
    }

    /// (M sin β)², at least 1.
    fn normal_mach_sq(&self, x: f64) -> f64 {
        (self.mach * self.mach * x).max(1.0)
    }

    /// sin²β of an attached shock at sin²θ = `s2` (θ ≤ θ_max checked).
    fn sin2_beta(&self, s2: f64, branch: ShockBranch) -> f64 {
        const THIRD: f64 = 1.0 / 3.0;
        let b = self.b0 + self.b1 * s2;
        let c = self.c0 + self.c1 * s2;
        let d = self.d0 * (1.0 - s2);
        // Depressed cubic t³ + p t + q = 0 with x = t − b/3.
        let b3 = b * THIRD;
        let p = c - b * b3;
        let q = 2.0 * b3 * b3 * b3 - b3 * c + d;
        if p >= 0.0 {
            return self.x_max; // only at a triple root; unreachable for γ > 1
        }
        let r = 2.0 * (-p * THIRD).sqrt();
        // Rounding near θ_max can push the argument just past ±1: the roots merge.
        let arg = (3.0 * q / (p * r)).clamp(-1.0, 1.0);
        let phi = arg.acos() * THIRD;
        let shift = match branch {
            ShockBranch::Strong => 0.0,
            ShockBranch::Weak => 2.0 * PI * THIRD,
        };
        let x = (r * (phi - shift).cos() - b3).clamp(self.x_min, 1.0);
        // Keep each branch on its side of the merge despite rounding.
        match branch {
            ShockBranch::Weak => x.min(self.x_max),
            ShockBranch::Strong => x.max(self.x_max),
        }
    }
}

/// Full downstream Mach number from the normal component's: M2 = M2n / sin(β − θ),
/// with sin β = √x (M2n itself if the shock does not turn past the flow).
fn downstream_mach(mach2_normal: f64, x: f64, sin_d: f64, cos_d: f64) -> f64 {
    let turned = x.sqrt() * cos_d - (1.0 - x).sqrt() * sin_d;
    if turned > 0.0 {
        mach2_normal / turned
    } else {
        mach2_normal
    }
}

// ---------------------------------------------------------------- Prandtl–Meyer
// model.md §2.5.

/// ν_max = (π/2)(√((γ+1)/(γ−1)) − 1), the turn from M = 1 to M = ∞.
pub fn prandtl_meyer_max(gamma: f64) -> Result<f64, GasError> {
    check_gamma(gamma)?;
    Ok(FRAC_PI_2 * (((gamma + 1.0) / (gamma - 1.0)).sqrt() - 1.0))
}

/// ν(a) with a = atan √(M²−1) = π/2 − μ: ν = k atan(tan a / k) − a, k = √((γ+1)/(γ−1)).
/// ν(a) = k atan(tan a / k) − a and dν/da = (k² − 1) tan²a/(k² + tan²a),
/// both from tan a (model.md §2.5).
fn prandtl_meyer_of_angle(a: f64, k: f64) -> (f64, f64) {
    if a >= FRAC_PI_2 {
        return (FRAC_PI_2 * (k - 1.0), k * k - 1.0);
    }
    let t = a.tan();
    (
        k * (t / k).atan() - a,
        (k * k - 1.0) * t * t / (k * k + t * t),
    )
}

/// Prandtl–Meyer function ν(M), M >= 1, ν(1) = 0.
pub fn prandtl_meyer(mach: f64, gamma: f64) -> Result<f64, GasError> {
    check_supersonic(mach, gamma)?;
    let k = ((gamma + 1.0) / (gamma - 1.0)).sqrt();
    let s = (mach * mach - 1.0).sqrt();
    Ok(k * (s / k).atan() - s.atan())
}

/// The Mach number with ν(M) = `nu`, 0 <= ν < ν_max.
///
/// Solved in a = π/2 − μ ∈ [0, π/2), where ν is smooth, increasing and
/// bounded (dν/da = (k²−1) sin²a/(k² cos²a + sin²a)); bracketed Newton.
pub fn mach_from_prandtl_meyer(nu: f64, gamma: f64) -> Result<f64, GasError> {
    let nu_max = prandtl_meyer_max(gamma)?;
    if !(nu.is_finite() && nu >= 0.0 && nu < nu_max) {
        return Err(GasError::PrandtlMeyerOutOfRange { nu, nu_max });
    }
    let k = ((gamma + 1.0) / (gamma - 1.0)).sqrt();
    let start = (1.0 / hall_mach(nu / nu_max)).acos();
    let a = solve_increasing_from(
        |a| {
            let (v, slope) = prandtl_meyer_of_angle(a, k);
            (v - nu, slope)
        },
        0.0,
        FRAC_PI_2,
        start,
    );
    Ok(1.0 / a.cos())
}

/// Hall's rational approximation of the inverse (Aeronautical Journal 79,
/// 1975, pp. 417–418), within 0.06 % of M for γ = 1.4, a starting value
/// only (model.md §2.5): M ≈ (1 + A y + B y² + C y³)/(1 + D y + E y²),
/// y = (ν/ν_max)^(2/3).
fn hall_mach(nu_fraction: f64) -> f64 {
    const A: f64 = 1.3604;
    const B: f64 = 0.0962;
    const C: f64 = -0.5127;
    const D: f64 = -0.6722;
    const E: f64 = -0.3278;
    let y = nu_fraction.cbrt().powi(2);
    (1.0 + y * (A + y * (B + y * C))) / (1.0 + y * (D + y * E))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_halls_start_the_inverse_stops_once_quadratic_convergence_reaches_rounding() {
        // model.md §2.5: from Hall's 0.06 % the iteration stops after 2
        // evaluations over 1 < M < 20 (waiting for a step at rounding level
        // took up to 6), with ν's residual at rounding.
        let g = 1.4;
        let k = 6f64.sqrt();
        let nu_max = prandtl_meyer_max(g).unwrap();
        let mut most = 0;
        for i in 1..400 {
            let mach = 1.0 + 19.0 * f64::from(i) / 400.0;
            let nu = prandtl_meyer(mach, g).unwrap();
            let calls = std::cell::Cell::new(0);
            let f = |a: f64| {
                calls.set(calls.get() + 1);
                let (v, slope) = prandtl_meyer_of_angle(a, k);
                (v - nu, slope)
            };
            let start = (1.0 / hall_mach(nu / nu_max)).acos();
            let a = solve_increasing_from(f, 0.0, FRAC_PI_2, start);
            let residual = (prandtl_meyer_of_angle(a, k).0 - nu).abs();
            assert!(
                residual <= 4.0 * f64::EPSILON * nu.max(1.0),
                "M = {mach}: ν off by {residual:e}"
            );
            most = most.max(calls.get());
        }
        assert!(most <= 3, "{most} evaluations");
    }

    #[test]
    fn halls_start_is_within_its_published_accuracy() {
        // Against the forward function, for γ = 1.4 over 1 < M < 21: the
        // 0.05 % Hall states (model.md §2.5), here 5.5e-4 at worst.
        let nu_max = prandtl_meyer_max(1.4).unwrap();
        for i in 1..2000 {
            let m = 1.0 + 0.01 * f64::from(i);
            let start = hall_mach(prandtl_meyer(m, 1.4).unwrap() / nu_max);
            assert!((start / m - 1.0).abs() < 5.5e-4, "M = {m}: start {start}");
        }
    }

    #[test]
    fn newton_stops_once_converged() {
        // From the bracket's middle, the inverse Prandtl–Meyer iteration
        // converges quadratically in a handful of steps. A converged
        // iterate whose step rounds to itself used to fall back to
        // bisection and run on, 50 evaluations for 2 values of ν in 3.
        let k = 6f64.sqrt();
        let nu_max = prandtl_meyer_max(1.4).unwrap();
        for i in 1..1000 {
            let nu = nu_max * f64::from(i) / 1000.0;
            let calls = std::cell::Cell::new(0);
            let f = |a: f64| {
                calls.set(calls.get() + 1);
                let (v, slope) = prandtl_meyer_of_angle(a, k);
                (v - nu, slope)
            };
            let a = solve_increasing(f, 0.0, FRAC_PI_2);
            assert!(
                (prandtl_meyer_of_angle(a, k).0 - nu).abs() < 1e-14,
                "ν = {nu}"
            );
            assert!(calls.get() <= 20, "ν = {nu}: {} evaluations", calls.get());
        }
    }
}
