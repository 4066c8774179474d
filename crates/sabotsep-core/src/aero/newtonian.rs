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
        self.strip_on(strip, az, None)
    }

    /// [`prepared_strip`](Self::prepared_strip) on the held piece `held`
    /// of [`wetted_arc_piece`] where given (model.md §3.9).
    pub(crate) fn strip_on(&self, strip: &PreparedStrip, az: &Azimuths, held: Option<u64>) -> Load {
        let (sin_t, cos_t) = (strip.sin_theta, strip.cos_theta);
        let s = strip.strip.outward_sign;
        let (a, b, c) = self.strip_incidence(strip);
        let j = wetted_arc_moments(a, b, c, az, held);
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
        let (plus, minus) = side_normals(az);
        let wet = |n: Vector3<f64>| u64::from(self.wind.dot(&n) < 0.0);
        code.wrapping_mul(4) + wet(plus) + 2 * wet(minus)
    }

    /// Load on a cylindrical band (outer surface, normal ρ̂; underside,
    /// normal −ρ̂), φ ∈ [−φo, φo] (model.md §6.2).
    pub fn cylinder_band(&self, band: &CylinderBand, phi_o: f64) -> Result<Load, NewtonianError> {
        validate_band(band)?;
        Ok(self.checked_band(band, &Azimuths::new(phi_o)?))
    }

    /// [`cylinder_band`](Self::cylinder_band) on a band already validated.
    pub fn checked_band(&self, band: &CylinderBand, az: &Azimuths) -> Load {
        self.band_on(band, az, None)
    }

    /// [`checked_band`](Self::checked_band) on the held piece `held` of
    /// [`wetted_arc_piece`] where given (model.md §3.9).
    pub(crate) fn band_on(&self, band: &CylinderBand, az: &Azimuths, held: Option<u64>) -> Load {
        let CylinderBand { r, z0, z1, outward } = *band;
        let sigma = if outward { 1.0 } else { -1.0 };
        let (a, b, c) = self.band_incidence(band);
        let j = wetted_arc_moments(a, b, c, az, held);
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
        Ok(face_load(
            self.gauge_pressure(normal),
            area,
            centroid,
            normal,
        ))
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
        self.side_faces_on(faces, az, None)
    }

    /// [`checked_side_faces`](Self::checked_side_faces) with each plane held
    /// facing the wind or not (bit 1: the plane at +φo, bit 2: at −φo) where
    /// `held` is given (model.md §3.9): a plane held facing it keeps
    /// k (V·n̂)² past the wind's turning away from it (a polynomial in the
    /// wind, continued smoothly), one held in its shadow keeps p∞.
    pub(crate) fn side_faces_on(
        &self,
        faces: &[SideFace],
        az: &Azimuths,
        held: Option<u64>,
    ) -> Load {
        let (sin_o, cos_o) = (az.sin, az.cos);
        let (n_plus, n_minus) = side_normals(az);
        let pressure = |n: &Vector3<f64>, bit: u64| match held {
            None => self.gauge_pressure(n),
            Some(h) if h & bit != 0 => self.k * self.wind.dot(n).powi(2),
            Some(_) => 0.0,
        };
        let (p_plus, p_minus) = (pressure(&n_plus, 1), pressure(&n_minus, 2));
        let mut total = Load::ZERO;
        for &SideFace { area, z, r } in faces {
            let c_plus = Vector3::new(r * sin_o, r * cos_o, z);
            let c_minus = Vector3::new(-r * sin_o, r * cos_o, z);
            total += face_load(p_plus, area, &c_plus, &n_plus);
            total += face_load(p_minus, area, &c_minus, &n_minus);
        }
        total
    }
}

/// The load about O of a gauge pressure `pressure` uniform on a flat face
/// (area, centroid about O, outward unit normal): it acts at the centroid.
fn face_load(pressure: f64, area: f64, centroid: &Vector3<f64>, normal: &Vector3<f64>) -> Load {
    let force = -pressure * area * normal;
    Load {
        force,
        moment: centroid.cross(&force),
    }
}

/// The outward normals of a petal's side planes at +φo and −φo.
fn side_normals(az: &Azimuths) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(az.cos, -az.sin, 0.0),
        Vector3::new(-az.cos, -az.sin, 0.0),
    )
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
/// g = a + b sin φ + c cos φ (model.md §6.2, "wetted arcs"); on the piece
/// `held` of [`wetted_arc_piece`] continued where given and continuable
/// ([`held_arc_moments`], model.md §3.9).
fn wetted_arc_moments(a: f64, b: f64, c: f64, az: &Azimuths, held: Option<u64>) -> ArcMoments {
    if let Some(moments) = held.and_then(|piece| held_arc_moments(a, b, c, az, piece)) {
        return moments;
    }
    let phi_o = az.phi_o;
    let mut total = ArcMoments::default();
    let Some((centre, half_width)) = wetted_arc(a, b, c) else {
        // g keeps the sign of a (touching zero at most at one point).
        if a < 0.0 {
            add_interval(&mut total, a, b, c, -phi_o, phi_o, az);
        }
        return total;
    };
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

/// Where g = a + b sin φ + c cos φ has roots (A = √(b² + c²) > |a|): the
/// arc g < 0 of g = a + A cos(φ − φ*), its centre opposite φ* = atan2(b, c)
/// and its half-width.
fn wetted_arc(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let amp = amplitude(b, c);
    changes_sign(a, amp).then(|| {
        let centre = (-b).atan2(-c);
        (centre, std::f64::consts::PI - (-a / amp).acos())
    })
}

/// A = √(b² + c²), the amplitude of b sin φ + c cos φ. Air speeds are far
/// from overflow: no need for hypot's care.
fn amplitude(b: f64, c: f64) -> f64 {
    (b * b + c * c).sqrt()
}

/// Whether g = a + A cos(φ − φ*) has roots: A > |a| (`amp` = A).
fn changes_sign(a: f64, amp: f64) -> bool {
    amp > a.abs()
}

/// The pieces of [`wetted_arc_piece`] (model.md §3.9).
const DRY: u64 = 0;
const WET: u64 = 1;
/// Both ends dry, the wetted arc inside the range.
const ARC: u64 = 2;
/// Both ends dry, the wetted arc outside the range: dry, as `DRY`.
const ARC_OUTSIDE: u64 = 3;
const WET_AT_LOW_END: u64 = 4;
const WET_AT_HIGH_END: u64 = 8;
/// One end wet: the wetted arc clamped at −φo, or at +φo.
const AT_LOW_END: u64 = ARC + WET_AT_LOW_END;
const AT_HIGH_END: u64 = ARC + WET_AT_HIGH_END;
/// Both ends wet, the dry arc outside the range: wetted all over, as `WET`.
const BOTH_ENDS: u64 = ARC + WET_AT_LOW_END + WET_AT_HIGH_END;
/// Both ends wet, the dry arc inside the range: two wetted intervals.
const SPLIT: u64 = BOTH_ENDS + 1;

/// The piece of [`wetted_arc_moments`] for g = a + b sin φ + c cos φ: 0 dry,
/// 1 wet all over, or, where g has roots, 2 plus a bit for each end of the
/// range where g < 0 (the wetted arc reaches it, clamped). With both ends
/// dry, 3 where the wetted arc (centred on atan2(−b, −c), where g is least)
/// lies outside the range; with both ends wet, 15 where the dry arc
/// (centred on atan2(b, c)) lies inside it, splitting the wetted part in two.
fn wetted_arc_piece(a: f64, b: f64, c: f64, az: &Azimuths) -> u64 {
    if !changes_sign(a, amplitude(b, c)) {
        return if a < 0.0 { WET } else { DRY };
    }
    let wet_at = |(sin, cos): (f64, f64)| u64::from(a + b * sin + c * cos < 0.0);
    let piece = ARC
        + WET_AT_LOW_END * wet_at((-az.sin, az.cos))
        + WET_AT_HIGH_END * wet_at((az.sin, az.cos));
    match piece {
        ARC if (-b).atan2(-c).abs() >= az.phi_o => ARC_OUTSIDE,
        BOTH_ENDS if b.atan2(c).abs() < az.phi_o => SPLIT,
        _ => piece,
    }
}

/// The moments of [`wetted_arc_moments`] on piece `piece`, continued past
/// its switches (model.md §3.9): each interval keeps its ends, a range end
/// ±φo or a root of g (the one nearest the range, so that a root moving out
/// of it continues), and ∫ g² runs between them whatever the sign of g
/// there. `None` where the piece's ends are roots and g has none (A ≤ |a|):
/// nothing continues such a piece.
fn held_arc_moments(a: f64, b: f64, c: f64, az: &Azimuths, piece: u64) -> Option<ArcMoments> {
    let phi_o = az.phi_o;
    let mut total = ArcMoments::default();
    match piece {
        DRY | ARC_OUTSIDE => return Some(total),
        WET | BOTH_ENDS => {
            add_interval(&mut total, a, b, c, -phi_o, phi_o, az);
            return Some(total);
        }
        _ => {}
    }
    let (centre, half_width) = wetted_arc(a, b, c)?;
    let lo = nearest_to_range(centre - half_width, phi_o);
    let hi = nearest_to_range(centre + half_width, phi_o);
    let ends = match piece {
        ARC => [(lo, hi), (0.0, 0.0)],
        AT_LOW_END => [(-phi_o, hi), (0.0, 0.0)],
        AT_HIGH_END => [(lo, phi_o), (0.0, 0.0)],
        SPLIT => [(-phi_o, hi), (lo, phi_o)],
        _ => return None,
    };
    for (from, to) in ends.into_iter().filter(|(from, to)| from != to) {
        add_interval(&mut total, a, b, c, from, to, az);
    }
    Some(total)
}

/// The angle φ + 2πk nearest the range [−φo, φo].
fn nearest_to_range(phi: f64, phi_o: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let distance = |x: f64| (x.abs() - phi_o).max(0.0);
    [phi - two_pi, phi, phi + two_pi]
        .into_iter()
        .min_by(|x, y| distance(*x).total_cmp(&distance(*y)))
        .expect("three candidates")
}

/// Whether a held evaluation continues arc piece `from` to the state on
/// `to` (model.md §3.9): a piece bounded by roots of g needs them, and a
/// dry or wet-all-over arc at `to` may have none.
pub(crate) fn arc_holds_across(from: u64, to: u64) -> bool {
    let bounded_by_roots = !matches!(from, DRY | WET | ARC_OUTSIDE | BOTH_ENDS);
    !(bounded_by_roots && matches!(to, DRY | WET))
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
    use std::f64::consts::PI;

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

    /// g = a + b sin φ + c cos φ's roots where it enters (−) and leaves (+)
    /// its wetted part, found by bisection on a grid over [−2π, 2π]: not the
    /// closed form's acos and atan2.
    fn roots_by_bisection(a: f64, b: f64, c: f64) -> (Vec<f64>, Vec<f64>) {
        let g = |phi: f64| a + b * phi.sin() + c * phi.cos();
        let (mut entering, mut leaving) = (Vec::new(), Vec::new());
        let n = 40_000;
        let at = |i: usize| -2.0 * PI + 4.0 * PI * i as f64 / n as f64;
        for i in 0..n {
            let (mut lo, mut hi) = (at(i), at(i + 1));
            let (g_lo, g_hi) = (g(lo), g(hi));
            if (g_lo < 0.0) == (g_hi < 0.0) {
                continue;
            }
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if (g(mid) < 0.0) == (g_lo < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let root = 0.5 * (lo + hi);
            if g_lo >= 0.0 {
                entering.push(root)
            } else {
                leaving.push(root)
            }
        }
        (entering, leaving)
    }

    /// ∫ g² {1, sin, cos} from `lo` to `hi` (signed) by composite Simpson.
    fn simpson(a: f64, b: f64, c: f64, lo: f64, hi: f64) -> [f64; 3] {
        let n = 20_000;
        let h = (hi - lo) / n as f64;
        let mut sum = [0.0; 3];
        for i in 0..=n {
            let phi = lo + h * i as f64;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let g = a + b * phi.sin() + c * phi.cos();
            let f = [g * g, g * g * phi.sin(), g * g * phi.cos()];
            for k in 0..3 {
                sum[k] += w * f[k] * h / 3.0;
            }
        }
        sum
    }

    #[test]
    fn a_held_arc_is_its_pieces_integral_continued_past_the_switch() {
        // Pairs of nearby (a, b, c) on different pieces, for petals of four
        // to two per sabot and narrower: the held moments at the second are
        // ∫ g² over the first piece's intervals, each end kept as it was (a
        // range end, or the root of g nearest the range), by quadrature with
        // roots found by bisection. Where the rule says the piece does not
        // continue, the held formula has no roots. Every piece is held once.
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut checked, mut refused) = (0, 0);
        let mut held_pieces = std::collections::BTreeSet::new();
        for phi_o in [0.3, 0.7, 1.2, std::f64::consts::FRAC_PI_2] {
            let az = Azimuths::new(phi_o).unwrap();
            let distance = |x: f64| (x.abs() - phi_o).max(0.0);
            let nearest = |roots: &[f64]| {
                roots
                    .iter()
                    .copied()
                    .min_by(|x, y| distance(*x).total_cmp(&distance(*y)))
            };
            for _ in 0..8_000 {
                let (a0, b0, c0) = (uniform(), uniform(), uniform());
                let step = 0.05;
                let (a1, b1, c1) = (
                    a0 + step * uniform(),
                    b0 + step * uniform(),
                    c0 + step * uniform(),
                );
                let (from, to) = (
                    wetted_arc_piece(a0, b0, c0, &az),
                    wetted_arc_piece(a1, b1, c1, &az),
                );
                if from == to {
                    continue;
                }
                let held = held_arc_moments(a1, b1, c1, &az, from);
                if !arc_holds_across(from, to) {
                    refused += 1;
                    assert!(held.is_none(), "{from} -> {to}: continued without roots");
                    continue;
                }
                let held = held.unwrap_or_else(|| panic!("{from} -> {to}: not continued"));
                let (entering, leaving) = roots_by_bisection(a1, b1, c1);
                let (lo, hi) = (nearest(&entering), nearest(&leaving));
                let o = phi_o;
                let intervals = match from {
                    DRY | ARC_OUTSIDE => vec![],
                    WET | BOTH_ENDS => vec![(-o, o)],
                    ARC => vec![(lo.unwrap(), hi.unwrap())],
                    AT_LOW_END => vec![(-o, hi.unwrap())],
                    AT_HIGH_END => vec![(lo.unwrap(), o)],
                    SPLIT => vec![(-o, hi.unwrap()), (lo.unwrap(), o)],
                    other => panic!("piece {other}"),
                };
                let mut want = [0.0; 3];
                for (x, y) in intervals {
                    let q = simpson(a1, b1, c1, x, y);
                    for k in 0..3 {
                        want[k] += q[k];
                    }
                }
                let got = [held.one, held.sin, held.cos];
                let scale = want.iter().map(|w| w.abs()).fold(1e-3, f64::max);
                for k in 0..3 {
                    assert!(
                        (got[k] - want[k]).abs() <= 1e-9 * scale,
                        "φo {phi_o}, {from} -> {to} at ({a1}, {b1}, {c1}): {got:?} vs {want:?}"
                    );
                }
                held_pieces.insert(from);
                checked += 1;
            }
        }
        assert!(
            checked > 1000 && refused > 20,
            "checked {checked}, refused {refused}"
        );
        let every = [
            DRY,
            WET,
            ARC,
            ARC_OUTSIDE,
            AT_LOW_END,
            AT_HIGH_END,
            BOTH_ENDS,
            SPLIT,
        ];
        assert_eq!(held_pieces, every.into_iter().collect(), "pieces held");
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
