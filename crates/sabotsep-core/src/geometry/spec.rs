//! The petal specification as the case layer writes it (SI, radians).

use super::error::GeometryError;
use serde::{Deserialize, Serialize};

/// One side-face area of Tables 2–4 (one side of the petal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SideFaceSpec {
    /// A_i, m².
    pub area: f64,
    /// X_i: axial position of the centroid in B about O, m.
    pub axial: f64,
    /// Y_i: radial position of the centroid, m.
    pub radial: f64,
}

/// Plain data describing one petal (model.md §5). Validated by
/// `PetalGeometry::new`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PetalSpec {
    /// Number of petals n ≥ 2 (or give `half_angle`; if both, φo = π/n).
    pub count: Option<usize>,
    /// φo, rad.
    pub half_angle: Option<f64>,
    /// θf of each scoop segment, inner to outer, rad, each in (0, π).
    pub scoop_angles: Vec<f64>,
    /// R1 < R2 < … < R(n+1), m: R1 the underside radius, the last the bore radius.
    pub scoop_radii: Vec<f64>,
    /// θb of the base cone, rad, in (0, π), same convention as θf.
    pub base_angle: f64,
    /// From O aft to the aft end of the underside (at R1), m.
    pub underside_length: f64,
    /// From the front lip aft to the outer surface's aft end, m.
    pub outer_length: f64,
    /// The given mass properties (model.md §5.7): each required when
    /// `mass_properties` is "given", each refused when it is "computed".
    /// kg.
    #[serde(default)]
    pub mass: Option<f64>,
    /// cg at (0, cg_radius, cg_axial) in B, m.
    #[serde(default)]
    pub cg_radius: Option<f64>,
    #[serde(default)]
    pub cg_axial: Option<f64>,
    /// kg·m² about the cg, body axes, eq. 7 tensor (model.md §1.4).
    #[serde(default)]
    pub ixx: Option<f64>,
    #[serde(default)]
    pub iyy: Option<f64>,
    #[serde(default)]
    pub izz: Option<f64>,
    #[serde(default)]
    pub iyz: Option<f64>,
    /// XOFF: the pivot lies this far aft of the cg, on the underside, m.
    pub pivot_offset: f64,
    /// ZSEP, m, carried unchanged (its meaning is not given by the paper).
    pub zsep: f64,
    /// The side faces A1..An; none given: computed from the profile
    /// (model.md §5.5.1).
    #[serde(default)]
    pub side_faces: Vec<SideFaceSpec>,
    /// Optional meridional polygon [r, z], m, closed implicitly.
    pub profile: Option<Vec<[f64; 2]>>,
    /// Material density for computed mass properties, kg/m³.
    pub density: Option<f64>,
    /// "given" or "computed".
    pub mass_properties: String,
}

/// The given mass-property fields, in `PetalSpec` order.
pub const GIVEN_MASS_FIELDS: [&str; 7] =
    ["mass", "cg_radius", "cg_axial", "ixx", "iyy", "izz", "iyz"];

impl PetalSpec {
    /// The given mass-property values, in `GIVEN_MASS_FIELDS` order.
    pub fn given_mass_values(&self) -> [Option<f64>; 7] {
        [
            self.mass,
            self.cg_radius,
            self.cg_axial,
            self.ixx,
            self.iyy,
            self.izz,
            self.iyz,
        ]
    }
}

/// Where the mass properties come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassPropertiesSource {
    /// The spec's mass, cg and inertia.
    Given,
    /// The solid of the profile at the spec's density (model.md §5.4).
    Computed,
}

/// Where the side faces come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SideFacesSource {
    /// The spec's list (the tables' A_i, X_i, Y_i).
    Given,
    /// Equal-length axial pieces of the profile (model.md §5.5.1).
    Computed,
}

impl MassPropertiesSource {
    pub fn parse(name: &str) -> Result<Self, GeometryError> {
        match name {
            "given" => Ok(Self::Given),
            "computed" => Ok(Self::Computed),
            other => Err(GeometryError::UnknownMassSource(other.to_string())),
        }
    }
}
