//! Newtonian surface loads in free flight (model.md §6.2; paper §3.2 and
//! eqs. 39–43 re-derived, with the shadow boundary treated exactly).
//!
//! On an element whose face the air moves into (V·n̂ < 0, V the air velocity
//! relative to the petal, body axes) the gauge pressure is
//! P − p∞ = ½ ρ∞ Cp_max (V·n̂)²  (= q∞ Cp_max (V̂·n̂)²);
//! shadowed elements carry P = p∞ (gauge 0). Every load returned here is
//! the gauge-pressure load, about the geometry origin O.
//!
//! On a conical strip or a cylindrical band V·n̂ = a + b sin φ + c cos φ
//! does not depend on r (or z), so the wetted azimuths form at most two
//! arcs found in closed form, and the integrals separate into a power of r
//! times trigonometric polynomials in φ integrated exactly.

use nalgebra::Vector3;
use thiserror::Error;

use super::scoop::{validate_half_angle, PreparedStrip, SurfaceError};
use super::Load;
use crate::geometry::{ConicalStrip, CylinderBand, SideFace};

/// Straight (Cp_max = 2) or modified Newtonian (Cp_max from the pitot
/// pressure, computed by the caller: (p0₂ − p∞)/q∞).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonianModel {
    Straight,
    Modified { cp_max: f64 },
}

impl NewtonianModel {
    /// The stagnation pressure coefficient of the model.
    pub fn cp_max(&self) -> f64 {
        match *self {
            NewtonianModel::Straight => 2.0,
            NewtonianModel::Modified { cp_max } => cp_max,
        }
    }
}

#[derive(Debug, Error, Clone, PartialEq)]
pub enum NewtonianError {
    #[error("Newtonian Cp_max must be positive and finite, got {0}")]
    CpMax(f64),
    #[error("freestream density must be non-negative and finite, got {0} kg/m³")]
    Density(f64),
    #[error("air velocity must be finite, got ({0}, {1}, {2}) m/s")]
    Wind(f64, f64, f64),
    #[error(
        "cylinder band needs r > 0 and z0 < z1 (finite), got r = {r} m, z0 = {z0} m, z1 = {z1} m"
    )]
    Cylinder { r: f64, z0: f64, z1: f64 },
    #[error("flat face needs a finite area ≥ 0 and a finite centroid, got area {area} m²")]
    FlatFace { area: f64 },
    #[error("flat-face normal must be a unit vector, got length {0}")]
    FaceNormal(f64),
    #[error("side face needs area ≥ 0, r ≥ 0 and finite z, got area {area} m², r {r} m, z {z} m")]
    SideFace { area: f64, r: f64, z: f64 },
    #[error(transparent)]
    Surface(#[from] SurfaceError),
}

/// The free-flight state a Newtonian load needs, validated once so the load
/// functions stay cheap in the integrator's inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonianFlow {
    /// Air velocity relative to the petal, body axes, m/s.
    wind: Vector3<f64>,
    /// ½ ρ∞ Cp_max, so that P − p∞ = k (V·n̂)², kg/m³.
    k: f64,
}

/// ∫ g² {1, sin φ, cos φ} dφ over the wetted part of an azimuth range.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ArcMoments {
    one: f64,
    sin: f64,
    cos: f64,
}

impl NewtonianFlow {
    pub fn new(
        model: NewtonianModel,
        rho_inf: f64,
        wind: Vector3<f64>,
    ) -> Result<Self, NewtonianError> {
        let cp = model.cp_max();
        if !(cp.is_finite() && cp > 0.0) {
            return Err(NewtonianError::CpMax(cp));
        }
        if !(rho_inf.is_finite() && rho_inf >= 0.0) {
            return Err(NewtonianError::Density(rho_inf));
        }
        if !wind.iter().all(|v| v.is_finite()) {
            return Err(NewtonianError::Wind(wind.x, wind.y, wind.z));
        }
        Ok(Self {
            wind,
            k: 0.5 * rho_inf * cp,
        })
    }

    /// Gauge pressure P − p∞ on a face with outward unit normal `n`, Pa.
    pub fn gauge_pressure(&self, n: &Vector3<f64>) -> f64 {
        let g = self.wind.dot(n);
        if g < 0.0 {
            self.k * g * g
        } else {
            0.0
        }
    }

    /// Load on a conical strip (scoop segment or base cone), φ ∈ [−φo, φo]
    /// (model.md §6.2, eqs. 39–43 re-derived).
    pub fn conical_strip(&self, strip: &ConicalStrip, phi_o: f64) -> Result<Load, NewtonianError> {
        let prepared = PreparedStrip::new(strip, phi_o)?;
        Ok(self.prepared_strip(&prepared, &Azimuths::new(phi_o)?))
    }

    /// [`conical_strip`](Self::conical_strip) on a strip prepared (validated,
    /// its trigonometry and power integrals computed) once.
    pub fn prepared_strip(&self, strip: &PreparedStrip, az: &Azimuths) -> Load {
        let (sin_t, cos_t) = (strip.sin_theta, strip.cos_theta);
        let s = strip.strip.outward_sign;
        let (a, b, c) = self.strip_incidence(strip);
        let j = wetted_arc_moments(a, b, c, az);
        let (r2, r3) = (strip.power(1), strip.power(2));
        // ∫ r (r sin θ − z cos θ) dr = ∫ r (r/sin θ − ζ cos θ) dr.
        let arm = r3 / sin_t - strip.zeta * cos_t * r2;
        let f = -self.k * s / sin_t;
        Load {
            force: f * Vector3::new(cos_t * r2 * j.sin, cos_t * r2 * j.cos, sin_t * r2 * j.one),
            moment: f * Vector3::new(arm * j.cos, -arm * j.sin, 0.0),
        }
    }

    /// V·n̂ = a + b sin φ + c cos φ on a strip, n̂ = s(cos θ sin φ, cos θ cos φ, sin θ).
    fn strip_incidence(&self, strip: &PreparedStrip) -> (f64, f64, f64) {
        let (sin_t, cos_t) = (strip.sin_theta, strip.cos_theta);
        let s = strip.strip.outward_sign;
        let v = &self.wind;
        (s * v.z * sin_t, s * v.x * cos_t, s * v.y * cos_t)
    }

    /// V·n̂ = σ(Vx sin φ + Vy cos φ) on a band, as (a, b, c).
    fn band_incidence(&self, band: &CylinderBand) -> (f64, f64, f64) {
        let sigma = if band.outward { 1.0 } else { -1.0 };
        (0.0, sigma * self.wind.x, sigma * self.wind.y)
    }

    /// Which piece of the shadowing formulas the load is on (model.md §3.9):
    /// one base-16 digit per strip and band ([`wetted_arc_piece`]), then one
    /// bit per side plane, set when the plane faces the wind.
    pub fn branch(
        &self,
        strips: &[&PreparedStrip],
        bands: &[&CylinderBand],
        faces: &[SideFace],
        az: &Azimuths,
    ) -> u64 {
        let arcs = strips
            .iter()
            .map(|s| self.strip_incidence(s))
            .chain(bands.iter().map(|b| self.band_incidence(b)));
        let code = arcs.fold(0u64, |code, (a, b, c)| {
            code.wrapping_mul(16) + wetted_arc_piece(a, b, c, az)
        });
        if faces.is_empty() {
            return code;
        }
        // The side planes' normals, as in `checked_side_faces`.
        let wet = |n: Vector3<f64>| u64::from(self.wind.dot(&n) < 0.0);
        let planes =
            wet(Vector3::new(az.cos, -az.sin, 0.0)) + 2 * wet(Vector3::new(-az.cos, -az.sin, 0.0));
        code.wrapping_mul(4) + planes
    }

    /// Load on a cylindrical band (outer surface, normal ρ̂; underside,
    /// normal −ρ̂), φ ∈ [−φo, φo] (model.md §6.2).
    pub fn cylinder_band(&self, band: &CylinderBand, phi_o: f64) -> Result<Load, NewtonianError> {
        validate_band(band)?;
        Ok(self.checked_band(band, &Azimuths::new(phi_o)?))
    }

    /// [`cylinder_band`](Self::cylinder_band) on a band already validated.
    pub fn checked_band(&self, band: &CylinderBand, az: &Azimuths) -> Load {
        let CylinderBand { r, z0, z1, outward } = *band;
        let sigma = if outward { 1.0 } else { -1.0 };
        let (a, b, c) = self.band_incidence(band);
        let j = wetted_arc_moments(a, b, c, az);
        let length = z1 - z0;
        let z_moment = 0.5 * (z1 - z0) * (z1 + z0);
        let f = -self.k * sigma * r;
        Load {
            force: f * length * Vector3::new(j.sin, j.cos, 0.0),
            // x × n̂ = σ(−z cos φ, z sin φ, 0).
            moment: f * z_moment * Vector3::new(-j.cos, j.sin, 0.0),
        }
    }

    /// Load on a flat face of area `area`, centroid `centroid` (about O) and
    /// outward unit normal `normal`: the Newtonian pressure is uniform on a
    /// plane, so the load acts at the centroid exactly.
    pub fn flat_face(
        &self,
        area: f64,
        centroid: &Vector3<f64>,
        normal: &Vector3<f64>,
    ) -> Result<Load, NewtonianError> {
        if !(area.is_finite() && area >= 0.0 && centroid.iter().all(|c| c.is_finite())) {
            return Err(NewtonianError::FlatFace { area });
        }
        let len = normal.norm();
        if !len.is_finite() || (len - 1.0).abs() > 1e-9 {
            return Err(NewtonianError::FaceNormal(len));
        }
        Ok(self.flat_face_unchecked(area, centroid, normal))
    }

    fn flat_face_unchecked(
        &self,
        area: f64,
        centroid: &Vector3<f64>,
        normal: &Vector3<f64>,
    ) -> Load {
        let force = -self.gauge_pressure(normal) * area * normal;
        Load {
            force,
            moment: centroid.cross(&force),
        }
    }

    /// Load on both side planes of a petal: each face at +φo (normal
    /// (cos φo, −sin φo, 0), centroid (r sin φo, r cos φo, z)) and its mirror
    /// at −φo (normal (−cos φo, −sin φo, 0), centroid (−r sin φo, r cos φo, z)).
    pub fn side_faces(&self, faces: &[SideFace], phi_o: f64) -> Result<Load, NewtonianError> {
        let az = Azimuths::new(phi_o)?;
        faces.iter().try_for_each(validate_side_face)?;
        Ok(self.checked_side_faces(faces, &az))
    }

    /// [`side_faces`](Self::side_faces) on faces already validated.
    pub fn checked_side_faces(&self, faces: &[SideFace], az: &Azimuths) -> Load {
        let (sin_o, cos_o) = (az.sin, az.cos);
        let n_plus = Vector3::new(cos_o, -sin_o, 0.0);
        let n_minus = Vector3::new(-cos_o, -sin_o, 0.0);
        let mut total = Load::ZERO;
        for &SideFace { area, z, r } in faces {
            let c_plus = Vector3::new(r * sin_o, r * cos_o, z);
            let c_minus = Vector3::new(-r * sin_o, r * cos_o, z);
            total += self.flat_face_unchecked(area, &c_plus, &n_plus);
            total += self.flat_face_unchecked(area, &c_minus, &n_minus);
        }
        total
    }
}

/// The azimuth range [−φo, φo] of a petal with the sine and cosine of its
/// ends, which bound most wetted arcs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Azimuths {
    pub phi_o: f64,
    sin: f64,
    cos: f64,
}

impl Azimuths {
    pub fn new(phi_o: f64) -> Result<Self, SurfaceError> {
        validate_half_angle(phi_o)?;
        let (sin, cos) = phi_o.sin_cos();
        Ok(Self { phi_o, sin, cos })
    }

    /// (sin φ, cos φ), without a call at the ends ±φo.
    fn sin_cos(&self, phi: f64) -> (f64, f64) {
        if phi == self.phi_o {
            (self.sin, self.cos)
        } else if phi == -self.phi_o {
            (-self.sin, self.cos)
        } else {
            phi.sin_cos()
        }
    }
}

/// A cylinder band's geometry: r > 0, z0 < z1, finite.
pub fn validate_band(band: &CylinderBand) -> Result<(), NewtonianError> {
    let CylinderBand { r, z0, z1, .. } = *band;
    if r.is_finite() && z0.is_finite() && z1.is_finite() && r > 0.0 && z1 > z0 {
        Ok(())
    } else {
        Err(NewtonianError::Cylinder { r, z0, z1 })
    }
}

/// A side face's geometry: area ≥ 0, r ≥ 0, finite z.
pub fn validate_side_face(face: &SideFace) -> Result<(), NewtonianError> {
    let SideFace { area, z, r } = *face;
    if area.is_finite() && r.is_finite() && z.is_finite() && area >= 0.0 && r >= 0.0 {
        Ok(())
    } else {
        Err(NewtonianError::SideFace { area, r, z })
    }
}

/// ∫ g² {1, sin φ, cos φ} dφ over {φ ∈ [−φo, φo] : g(φ) < 0} for
/// g = a + b sin φ + c cos φ (model.md §6.2, "wetted arcs").
fn wetted_arc_moments(a: f64, b: f64, c: f64, az: &Azimuths) -> ArcMoments {
    let phi_o = az.phi_o;
    // Air speeds are far from overflow: no need for hypot's care.
    let amp = (b * b + c * c).sqrt();
    let mut total = ArcMoments::default();
    if amp <= a.abs() {
        // g keeps the sign of a (touching zero at most at one point).
        if a < 0.0 {
            add_interval(&mut total, a, b, c, -phi_o, phi_o, az);
        }
        return total;
    }
    // g = a + amp cos(φ − φ*) < 0 on an arc of half-width w about the
    // direction opposite to φ* = atan2(b, c).
    let centre = (-b).atan2(-c);
    let half_width = std::f64::consts::PI - (-a / amp).acos();
    let two_pi = std::f64::consts::TAU;
    for shift in [-two_pi, 0.0, two_pi] {
        let lo = (centre - half_width + shift).max(-phi_o);
        let hi = (centre + half_width + shift).min(phi_o);
        if lo < hi {
            add_interval(&mut total, a, b, c, lo, hi, az);
        }
    }
    total
}

/// The piece of [`wetted_arc_moments`] for g = a + b sin φ + c cos φ: 0 dry,
/// 1 wet all over, or an arc with its own ends inside (−φo, φo), 2 plus a
/// bit for each end of the range where g < 0 (the arc reaches it, clamped).
fn wetted_arc_piece(a: f64, b: f64, c: f64, az: &Azimuths) -> u64 {
    if (b * b + c * c).sqrt() <= a.abs() {
        return u64::from(a < 0.0);
    }
    let wet_at = |(sin, cos): (f64, f64)| u64::from(a + b * sin + c * cos < 0.0);
    2 + 4 * wet_at((-az.sin, az.cos)) + 8 * wet_at((az.sin, az.cos))
}

fn add_interval(total: &mut ArcMoments, a: f64, b: f64, c: f64, lo: f64, hi: f64, az: &Azimuths) {
    let upper = arc_antiderivative(a, b, c, hi, az.sin_cos(hi));
    let lower = arc_antiderivative(a, b, c, lo, az.sin_cos(lo));
    total.one += upper.one - lower.one;
    total.sin += upper.sin - lower.sin;
    total.cos += upper.cos - lower.cos;
}

/// Antiderivatives of g², g² sin φ, g² cos φ with
/// g² = a² + b² s² + c² k² + 2ab s + 2ac k + 2bc s k (s = sin φ, k = cos φ).
fn arc_antiderivative(a: f64, b: f64, c: f64, phi: f64, (s, k): (f64, f64)) -> ArcMoments {
    let (s2, k2) = (s * s, k * k);
    let (s3, k3) = (s2 * s, k2 * k);
    let sk = s * k;
    ArcMoments {
        one: a * a * phi + b * b * 0.5 * (phi - sk) + c * c * 0.5 * (phi + sk) - 2.0 * a * b * k
            + 2.0 * a * c * s
            + b * c * s2,
        sin: -a * a * k + b * b * (k3 / 3.0 - k) - c * c * k3 / 3.0
            + a * b * (phi - sk)
            + a * c * s2
            + 2.0 * b * c * s3 / 3.0,
        cos: a * a * s
            + b * b * s3 / 3.0
            + c * c * (s - s3 / 3.0)
            + a * b * s2
            + a * c * (phi + sk)
            - 2.0 * b * c * k3 / 3.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn antiderivative_differentiates_back() {
        let (a, b, c) = (0.3, -1.1, 0.7);
        let h = 1e-5;
        for &phi in &[-2.9, -1.0, 0.0, 0.4, 2.2] {
            let d = |f: fn(&ArcMoments) -> f64| {
                (f(&arc_antiderivative(a, b, c, phi + h, (phi + h).sin_cos()))
                    - f(&arc_antiderivative(a, b, c, phi - h, (phi - h).sin_cos())))
                    / (2.0 * h)
            };
            let g = a + b * f64::sin(phi) + c * f64::cos(phi);
            assert!((d(|m| m.one) - g * g).abs() < 1e-8);
            assert!((d(|m| m.sin) - g * g * phi.sin()).abs() < 1e-8);
            assert!((d(|m| m.cos) - g * g * phi.cos()).abs() < 1e-8);
        }
    }

    #[test]
    fn bad_input_is_named() {
        let v = Vector3::new(0.0, 0.0, -1000.0);
        assert_eq!(
            NewtonianFlow::new(NewtonianModel::Modified { cp_max: -1.0 }, 1.0, v),
            Err(NewtonianError::CpMax(-1.0))
        );
        assert!(matches!(
            NewtonianFlow::new(NewtonianModel::Straight, f64::NAN, v),
            Err(NewtonianError::Density(d)) if d.is_nan()
        ));
        let flow = NewtonianFlow::new(NewtonianModel::Straight, 1.0, v).unwrap();
        let n = Vector3::new(0.0, 0.0, 2.0);
        assert_eq!(
            flow.flat_face(1.0, &Vector3::zeros(), &n),
            Err(NewtonianError::FaceNormal(2.0))
        );
        let band = CylinderBand {
            r: 0.0,
            z0: 0.0,
            z1: 1.0,
            outward: true,
        };
        assert!(matches!(
            flow.cylinder_band(&band, 0.5),
            Err(NewtonianError::Cylinder { .. })
        ));
    }
}
