//! What can be wrong with a petal specification: each variant names the
//! quantity, the value found and what was expected.

use crate::dynamics::mass::MassError;
use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum GeometryError {
    #[error("{field} must be finite, got {value}")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} must be positive, got {value}")]
    NotPositive { field: &'static str, value: f64 },
    #[error(
        "the petal profile does not close: the base cone (base_angle, from underside_length at \
         scoop_radii[0] out to the last scoop radius) ends at z = {base_end} m but the outer \
         surface (outer_length aft of the lip) ends at z = {outer_end} m, a gap of {gap} m \
         beyond the {allowed} m allowed (1 % of underside_length); outer_length = \
         {closing_outer_length} m would close it"
    )]
    ProfileNotClosed {
        gap: f64,
        allowed: f64,
        base_end: f64,
        outer_end: f64,
        closing_outer_length: f64,
    },
    #[error("petal count must be at least 2, got {0}")]
    TooFewPetals(usize),
    #[error("give the petal count or the half-angle (or both), got neither")]
    NoPetalCount,
    #[error("half_angle must be π/n for a whole number n ≥ 2 of petals, got {0} rad")]
    HalfAngleNotDivision(f64),
    #[error("count {count} and half_angle {half_angle} rad disagree: π/count = {expected} rad")]
    CountHalfAngleMismatch {
        count: usize,
        half_angle: f64,
        expected: f64,
    },
    #[error("scoop_angles must hold 1 to {max} segments, got {0}", max = super::petal::MAX_SCOOP_SEGMENTS)]
    ScoopSegmentCount(usize),
    #[error("scoop_radii must hold one more entry than scoop_angles ({expected}), got {found}")]
    ScoopRadiiCount { expected: usize, found: usize },
    #[error("{field}[{index}] must lie in (0, π) rad, got {value} rad")]
    AngleOutOfRange {
        field: &'static str,
        index: usize,
        value: f64,
    },
    #[error("scoop segment {index} has zero length: scoop_radii[{index}] = scoop_radii[{next}] = {radius} m", next = index + 1)]
    ZeroLengthSegment { index: usize, radius: f64 },
    #[error(
        "scoop_radii must increase strictly: scoop_radii[{index}] = {value} m after {previous} m"
    )]
    RadiiNotIncreasing {
        index: usize,
        previous: f64,
        value: f64,
    },
    #[error("side_faces[{index}].area must be positive, got {value} m²")]
    SideFaceArea { index: usize, value: f64 },
    #[error("{which} profile needs at least 3 distinct vertices, got {count}")]
    ProfileTooFewVertices { which: &'static str, count: usize },
    #[error("{which} profile vertex {index} has radius {value} m, expected r ≥ 0")]
    ProfileNegativeRadius {
        which: &'static str,
        index: usize,
        value: f64,
    },
    #[error("{which} profile edges {first} and {second} intersect: the polygon must be simple")]
    ProfileSelfIntersecting {
        which: &'static str,
        first: usize,
        second: usize,
    },
    #[error("{which} profile encloses area {area} m², expected a positive area")]
    ProfileArea { which: &'static str, area: f64 },
    #[error("{field} = {value} m lies outside the petal's extent [{min}, {max}] m")]
    OutsidePetal {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("mass_properties must be \"given\" or \"computed\", got {0:?}")]
    UnknownMassSource(String),
    #[error("mass_properties = \"computed\" needs a density, none given")]
    ComputedWithoutDensity,
    #[error("mass_properties = \"given\" needs {0}, none given")]
    GivenMassMissing(&'static str),
    #[error(
        "{0} is given but mass_properties = \"computed\" computes it from the profile and \
         density: remove it, or set mass_properties = \"given\""
    )]
    GivenWithComputed(&'static str),
    #[error(transparent)]
    Mass(#[from] MassError),
}

/// `value` if finite and > 0, else the error naming `field`.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, GeometryError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::NotPositive { field, value })
    }
}

/// `value` if finite, else the error naming `field`.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, GeometryError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeometryError::NotFinite { field, value })
    }
}
