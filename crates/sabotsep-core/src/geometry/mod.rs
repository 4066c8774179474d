//! Petal geometry: the surfaces a petal presents to the air, in the petal
//! body frame B about the geometry origin O (model.md §1.2, §5).
//!
//! A point of the petal is (r sin φ, r cos φ, z) with φ ∈ [−φo, φo].
//!
//! Submodules, one concern each: `spec` (the input data), `error`,
//! `polygon` (meridional polygons and their area moments), `solid` (mass
//! properties of a polygon swept over φ), `petal` (the validated petal),
//! `side_faces` (side faces cut from the profile), `compare` (computed
//! against given mass properties).

use nalgebra::Vector3;

pub mod compare;
pub mod error;
pub mod petal;
pub mod polygon;
pub mod side_faces;
pub mod solid;
pub mod spec;

pub use compare::{compare_mass_properties, MassComparison};
pub use error::GeometryError;
pub use petal::{PetalGeometry, MAX_SCOOP_SEGMENTS};
pub use polygon::Polygon;
pub use side_faces::{profile_side_faces, COMPUTED_SIDE_FACE_COUNT};
pub use solid::{SolidProperties, SweptSolid};
pub use spec::{MassPropertiesSource, PetalSpec, SideFaceSpec, SideFacesSource, GIVEN_MASS_FIELDS};

/// A conical strip (frustum band) r ∈ [r0, r1], φ ∈ [−φo, φo], whose meridian
/// makes the paper's front-scoop angle θ: its normal, before `outward_sign`,
/// is n̂ = cos θ ρ̂ + sin θ ẑ (paper eq. 31), so the meridian runs
/// dz/dr = −cot θ and dA = r dφ dr / sin θ (model.md §5.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicalStrip {
    /// Angle θ of the normal from the radial direction, in (0, π), rad.
    pub theta: f64,
    /// Inner radius, m.
    pub r0: f64,
    /// Outer radius, m (r1 > r0).
    pub r1: f64,
    /// Axial position of the inner edge (at r0), m.
    pub z0: f64,
    /// +1: the air is on the side of cos θ ρ̂ + sin θ ẑ (a front-scoop
    /// segment); −1: on the opposite side (the base cone).
    pub outward_sign: f64,
}

impl ConicalStrip {
    /// Axial position of the outer edge (at r1).
    pub fn z1(&self) -> f64 {
        self.z0 - (self.r1 - self.r0) / self.theta.tan()
    }

    /// Axial position on the meridian at radius r.
    pub fn z_at(&self, r: f64) -> f64 {
        self.z0 - (r - self.r0) / self.theta.tan()
    }

    /// Outward unit normal at azimuth φ.
    pub fn normal(&self, phi: f64) -> Vector3<f64> {
        let (c, s) = (self.theta.cos(), self.theta.sin());
        self.outward_sign * Vector3::new(c * phi.sin(), c * phi.cos(), s)
    }
}

/// A cylindrical band r = const, z ∈ [z0, z1], φ ∈ [−φo, φo]: the petal's
/// outer surface (air outside, `outward` true) or its underside facing the
/// rod (air inside, `outward` false).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderBand {
    pub r: f64,
    /// Aft end, m (z0 < z1).
    pub z0: f64,
    /// Front end, m.
    pub z1: f64,
    pub outward: bool,
}

/// One of the side-face areas A1..A5 of the paper's Tables 2–4: a planar
/// piece of the petal's side at φ = +φo (its mirror at −φo is implied),
/// loaded as a whole at its centroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideFace {
    /// Area of one side, m².
    pub area: f64,
    /// Axial position of the centroid, m.
    pub z: f64,
    /// Radial position of the centroid, m.
    pub r: f64,
}
