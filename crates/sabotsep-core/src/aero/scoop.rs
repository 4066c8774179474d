//! Closed-form loads on a conical strip carrying a pressure that depends on
//! the radius only: the front-scoop segments and base cones in the
//! interaction regime (model.md §6.1; paper eqs. 29–38 re-derived).
//!
//! One closed form serves every case: a polynomial pressure
//! P(r) = a0 + a1 r + a2 r² integrated over the strip
//! r ∈ [r0, r1], φ ∈ [−φo, φo]. Constant, linear and the original code's
//! parabolic (stagnation-to-sonic) distributions are constructors of
//! [`RadialPressure`]. The loads are linear in P, so gauge or absolute
//! pressure is the caller's choice.

use nalgebra::Vector3;
use thiserror::Error;

use super::Load;
use crate::geometry::ConicalStrip;

/// A surface that cannot carry a load as given.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SurfaceError {
    #[error("scoop angle θ must lie in (0, π) rad, got {0} rad")]
    ScoopAngle(f64),
    #[error("strip radii must satisfy 0 ≤ r0 < r1 (finite), got r0 = {r0} m, r1 = {r1} m")]
    StripRadii { r0: f64, r1: f64 },
    #[error("axial position z0 must be finite, got {0} m")]
    AxialPosition(f64),
    #[error("outward_sign must be +1 or −1, got {0}")]
    OutwardSign(f64),
    #[error("petal half-angle φo must lie in (0, π] rad, got {0} rad")]
    HalfAngle(f64),
    #[error("pressure coefficient a{index} must be finite, got {value} (Pa/m^{index})")]
    PressureCoefficient { index: usize, value: f64 },
    #[error("a pressure profile needs r_start < r_end (finite), got {r_start} m and {r_end} m")]
    ProfileRadii { r_start: f64, r_end: f64 },
}

/// Check a strip and the petal half-angle it spans.
pub fn validate_strip(strip: &ConicalStrip, phi_o: f64) -> Result<(), SurfaceError> {
    let ConicalStrip {
        theta,
        r0,
        r1,
        z0,
        outward_sign,
    } = *strip;
    if !(theta > 0.0 && theta < std::f64::consts::PI) {
        return Err(SurfaceError::ScoopAngle(theta));
    }
    if !(r0.is_finite() && r1.is_finite() && r0 >= 0.0 && r1 > r0) {
        return Err(SurfaceError::StripRadii { r0, r1 });
    }
    if !z0.is_finite() {
        return Err(SurfaceError::AxialPosition(z0));
    }
    if outward_sign != 1.0 && outward_sign != -1.0 {
        return Err(SurfaceError::OutwardSign(outward_sign));
    }
    validate_half_angle(phi_o)
}

/// Check the petal half-angle φo ∈ (0, π].
pub fn validate_half_angle(phi_o: f64) -> Result<(), SurfaceError> {
    if phi_o > 0.0 && phi_o <= std::f64::consts::PI {
        Ok(())
    } else {
        Err(SurfaceError::HalfAngle(phi_o))
    }
}

/// ∫_{r0}^{r1} r^n dr, written as (r1 − r0)·Σ r1^i r0^(n−i)/(n+1) so a thin
/// strip does not lose digits to r1^(n+1) − r0^(n+1) (model.md §6.1).
pub(crate) fn power_integral(n: u32, r0: f64, r1: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..=n {
        sum += r1.powi(i as i32) * r0.powi((n - i) as i32);
    }
    (r1 - r0) * sum / f64::from(n + 1)
}

/// A pressure depending on the radius only, P(r) = a0 + a1 r + a2 r², Pa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialPressure {
    /// [a0 (Pa), a1 (Pa/m), a2 (Pa/m²)].
    pub coeffs: [f64; 3],
}

impl RadialPressure {
    /// P(r) = a0 + a1 r + a2 r².
    pub fn polynomial(coeffs: [f64; 3]) -> Result<Self, SurfaceError> {
        for (index, &value) in coeffs.iter().enumerate() {
            if !value.is_finite() {
                return Err(SurfaceError::PressureCoefficient { index, value });
            }
        }
        Ok(Self { coeffs })
    }

    /// Uniform pressure (the attached-shock case, paper eqs. 33–35).
    pub fn constant(p: f64) -> Result<Self, SurfaceError> {
        Self::polynomial([p, 0.0, 0.0])
    }

    /// Linear from `p_start` at `r_start` to `p_end` at `r_end` (paper
    /// eqs. 36–38, where the profile spans the strip: r_start = r_j).
    pub fn linear(
        r_start: f64,
        p_start: f64,
        r_end: f64,
        p_end: f64,
    ) -> Result<Self, SurfaceError> {
        check_profile_radii(r_start, r_end)?;
        let slope = (p_end - p_start) / (r_end - r_start);
        Self::polynomial([p_start - slope * r_start, slope, 0.0])
    }

    /// The original code's detached-shock distribution: stagnation `p_stag`
    /// at the outer radius `r_outer` with zero slope (the stagnation point),
    /// falling parabolically to sonic `p_sonic` at `r_inner`:
    /// P(r) = Ps − (Ps − P*)((r_outer − r)/(r_outer − r_inner))².
    pub fn stagnation_to_sonic(
        r_inner: f64,
        r_outer: f64,
        p_stag: f64,
        p_sonic: f64,
    ) -> Result<Self, SurfaceError> {
        check_profile_radii(r_inner, r_outer)?;
        let k = (p_stag - p_sonic) / ((r_outer - r_inner) * (r_outer - r_inner));
        Self::polynomial([p_stag - k * r_outer * r_outer, 2.0 * k * r_outer, -k])
    }

    /// The pressure at radius r, Pa.
    pub fn at(&self, r: f64) -> f64 {
        let [a0, a1, a2] = self.coeffs;
        a0 + r * (a1 + r * a2)
    }
}

fn check_profile_radii(r_start: f64, r_end: f64) -> Result<(), SurfaceError> {
    if r_start.is_finite() && r_end.is_finite() && r_start < r_end {
        Ok(())
    } else {
        Err(SurfaceError::ProfileRadii { r_start, r_end })
    }
}

/// Force and moment about O of the pressure P(r) on the strip
/// r ∈ [r0, r1], φ ∈ [−φo, φo]: F = −∫P n̂ dA, M = ∫ x × (−P n̂) dA
/// (model.md §6.1, eqs. 33–38 re-derived; the cone's normals all meet the
/// axis, so Mz vanishes identically).
pub fn strip_load(
    strip: &ConicalStrip,
    phi_o: f64,
    pressure: &RadialPressure,
) -> Result<Load, SurfaceError> {
    Ok(PreparedStrip::new(strip, phi_o)?.load(pressure))
}

/// A validated strip with the parts of [`strip_load`] that do not depend on
/// the pressure computed once: the load is linear in the coefficients of
/// P(r), through ∫P r dr = Σ a_k I_(k+1) and ∫P r² dr = Σ a_k I_(k+2) with
/// I_n = ∫ r^n dr over the strip (model.md §6.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedStrip {
    pub strip: ConicalStrip,
    pub sin_theta: f64,
    pub cos_theta: f64,
    /// I_1 … I_4.
    powers: [f64; 4],
    /// Axial station where the cone's meridian meets r = 0, m.
    pub zeta: f64,
    /// F per unit ∫P r dr.
    force_per_pr1: Vector3<f64>,
    /// The moment's lever: arm = ∫P r² dr / sin²θ − ζ cot θ ∫P r dr.
    inv_sin2: f64,
    zeta_cot: f64,
    /// M per unit arm.
    moment_per_arm: Vector3<f64>,
}

impl PreparedStrip {
    pub fn new(strip: &ConicalStrip, phi_o: f64) -> Result<Self, SurfaceError> {
        validate_strip(strip, phi_o)?;
        let (sin_t, cos_t) = strip.theta.sin_cos();
        let cot_t = cos_t / sin_t;
        let s = strip.outward_sign;
        // Azimuthal integrals of sin φ, cos φ, 1 over [−φo, φo].
        let (phi_a, phi_b) = (-phi_o, phi_o);
        let int_sin = phi_a.cos() - phi_b.cos();
        let int_cos = phi_b.sin() - phi_a.sin();
        let int_one = phi_b - phi_a;
        // Axial station where the cone's meridian meets r = 0: z(r) = ζ − r cot θ.
        let zeta = strip.z0 + strip.r0 * cot_t;
        let powers = [1, 2, 3, 4].map(|n| power_integral(n, strip.r0, strip.r1));
        Ok(Self {
            strip: *strip,
            sin_theta: sin_t,
            cos_theta: cos_t,
            powers,
            zeta,
            force_per_pr1: -s * Vector3::new(cot_t * int_sin, cot_t * int_cos, int_one),
            inv_sin2: 1.0 / (sin_t * sin_t),
            zeta_cot: zeta * cot_t,
            moment_per_arm: -s * Vector3::new(int_cos, -int_sin, 0.0),
        })
    }

    /// I_n = ∫ r^n dr over the strip, n = 1..4.
    pub fn power(&self, n: usize) -> f64 {
        self.powers[n - 1]
    }

    /// The load of P(r) about O (the closed form of [`strip_load`]).
    pub fn load(&self, pressure: &RadialPressure) -> Load {
        let [a0, a1, a2] = pressure.coeffs;
        let i = &self.powers;
        // ∫P r dr and ∫P r² dr.
        let p_r1 = a0 * i[0] + a1 * i[1] + a2 * i[2];
        let p_r2 = a0 * i[1] + a1 * i[2] + a2 * i[3];
        // ∫P r (r sin θ − z cos θ) dr / sin θ = ∫P r² dr / sin²θ − ζ cot θ ∫P r dr.
        let arm = p_r2 * self.inv_sin2 - self.zeta_cot * p_r1;
        Load {
            force: p_r1 * self.force_per_pr1,
            moment: arm * self.moment_per_arm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_integral_matches_difference_of_powers() {
        let (r0, r1): (f64, f64) = (0.3, 1.7);
        for n in 0..5i32 {
            let direct = (r1.powi(n + 1) - r0.powi(n + 1)) / f64::from(n + 1);
            assert!((power_integral(n as u32, r0, r1) - direct).abs() < 1e-14);
        }
    }

    #[test]
    fn profiles_hit_their_end_values() {
        let lin = RadialPressure::linear(0.01, 5.0e5, 0.05, 1.0e5).unwrap();
        assert!((lin.at(0.01) - 5.0e5).abs() < 1e-6 && (lin.at(0.05) - 1.0e5).abs() < 1e-6);
        let par = RadialPressure::stagnation_to_sonic(0.01, 0.05, 7.0e5, 3.7e5).unwrap();
        assert!((par.at(0.05) - 7.0e5).abs() < 1e-6 && (par.at(0.01) - 3.7e5).abs() < 1e-6);
        // Zero slope at the stagnation point: P(r1 − h) − P(r1) = O(h²).
        let h = 1e-4;
        let drop = par.at(0.05) - par.at(0.05 - h);
        assert!(drop > 0.0 && drop < 3.4e5 * (h / 0.04).powi(2) * 1.000001);
    }

    #[test]
    fn bad_input_is_named() {
        let strip = ConicalStrip {
            theta: 0.0,
            r0: 0.01,
            r1: 0.02,
            z0: 0.0,
            outward_sign: 1.0,
        };
        let p = RadialPressure::constant(1.0).unwrap();
        assert_eq!(
            strip_load(&strip, 0.5, &p),
            Err(SurfaceError::ScoopAngle(0.0))
        );
        let strip = ConicalStrip {
            theta: 1.0,
            r1: 0.01,
            ..strip
        };
        assert!(matches!(
            strip_load(&strip, 0.5, &p),
            Err(SurfaceError::StripRadii { .. })
        ));
        let strip = ConicalStrip {
            r1: 0.02,
            outward_sign: 0.5,
            ..strip
        };
        assert_eq!(
            strip_load(&strip, 0.5, &p),
            Err(SurfaceError::OutwardSign(0.5))
        );
        let strip = ConicalStrip {
            outward_sign: -1.0,
            ..strip
        };
        assert_eq!(
            strip_load(&strip, 4.0, &p),
            Err(SurfaceError::HalfAngle(4.0))
        );
        assert!(RadialPressure::constant(f64::NAN).is_err());
        assert!(matches!(
            RadialPressure::linear(0.02, 1.0, 0.02, 2.0),
            Err(SurfaceError::ProfileRadii { .. })
        ));
    }
}
