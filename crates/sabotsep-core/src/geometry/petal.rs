//! The validated petal: its surfaces, side faces, cg, pivot and mass
//! properties, built from a `PetalSpec` (model.md §5.1–§5.2).

use super::error::{finite, positive, GeometryError};
use super::polygon::Polygon;
use super::side_faces::{profile_side_faces, COMPUTED_SIDE_FACE_COUNT};
use super::solid::SweptSolid;
use super::spec::{MassPropertiesSource, PetalSpec, SideFacesSource, GIVEN_MASS_FIELDS};
use super::{ConicalStrip, CylinderBand, SideFace};
use crate::dynamics::mass::MassProperties;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Relative tolerance for φo = π/n.
const HALF_ANGLE_TOLERANCE: f64 = 1e-9;

/// Largest gap between the base cone's outer edge and the outer surface's
/// aft end, as a fraction of the underside length (model.md §5.1): the
/// paper's data close to 0.63 % at worst (the original-layout deck of
/// HVP_009, 0.60 mm of 95 mm).
pub const CLOSURE_TOLERANCE: f64 = 0.01;

#[derive(Debug, Clone, PartialEq)]
pub struct PetalGeometry {
    /// Number of petals n.
    pub count: usize,
    /// φo = π/n, rad.
    pub half_angle: f64,
    /// Front-scoop segments inner to outer, contiguous, z of the first inner edge 0.
    pub scoop: Vec<ConicalStrip>,
    /// r = R1, z ∈ [−underside_length, 0], facing the rod.
    pub underside: CylinderBand,
    /// r = R_last, z ∈ [z_lip − outer_length, z_lip].
    pub outer: CylinderBand,
    /// θb cone from (R1, −underside_length) out to R_last.
    pub base: ConicalStrip,
    /// z of the base cone's outer edge minus z of the outer surface's aft
    /// end, m: zero when the two lengths and θb close the profile.
    pub base_closure_mismatch: f64,
    /// The side faces (one side): the spec's, or cut from the profile.
    pub side_faces: Vec<SideFace>,
    pub side_faces_source: SideFacesSource,
    /// The meridional profile: the spec's, or the simple one (model.md §5.2).
    pub profile: Polygon,
    /// Centre of gravity in B, m.
    pub cg: Vector3<f64>,
    /// Aft contact with the rod, (0, R1, cg_z − XOFF) in B, m.
    pub pivot: Vector3<f64>,
    pub mass_source: MassPropertiesSource,
    pub mass_properties: MassProperties,
    /// ZSEP, m, carried.
    pub zsep: f64,
}

impl PetalGeometry {
    pub fn new(spec: &PetalSpec) -> Result<Self, GeometryError> {
        let (count, half_angle) = petal_count(spec.count, spec.half_angle)?;
        let radii = scoop_radii(&spec.scoop_angles, &spec.scoop_radii)?;
        let base_angle = angle("base_angle", 0, spec.base_angle)?;
        let underside_length = positive("underside_length", spec.underside_length)?;
        let outer_length = positive("outer_length", spec.outer_length)?;
        let (r_in, r_out) = (radii[0], radii[radii.len() - 1]);

        // model.md §5.1: segments contiguous, z_{j+1} = z_j − cot θ_j (R_{j+1} − R_j).
        let mut scoop = Vec::with_capacity(spec.scoop_angles.len());
        let mut z = 0.0;
        for (j, &theta) in spec.scoop_angles.iter().enumerate() {
            let strip = ConicalStrip {
                theta,
                r0: radii[j],
                r1: radii[j + 1],
                z0: z,
                outward_sign: 1.0,
            };
            z = strip.z1();
            scoop.push(strip);
        }
        let z_lip = z;
        let underside = CylinderBand {
            r: r_in,
            z0: -underside_length,
            z1: 0.0,
            outward: false,
        };
        let outer = CylinderBand {
            r: r_out,
            z0: z_lip - outer_length,
            z1: z_lip,
            outward: true,
        };
        let base = ConicalStrip {
            theta: base_angle,
            r0: r_in,
            r1: r_out,
            z0: -underside_length,
            outward_sign: -1.0,
        };
        let base_closure_mismatch = base.z1() - outer.z0;
        let allowed = CLOSURE_TOLERANCE * underside_length;
        if base_closure_mismatch.abs() > allowed {
            return Err(GeometryError::ProfileNotClosed {
                gap: base_closure_mismatch,
                allowed,
                base_end: base.z1(),
                outer_end: outer.z0,
                closing_outer_length: z_lip - base.z1(),
            });
        }

        let simple = Polygon::new("simple", &simple_profile(&scoop, &outer, &underside))?;
        let profile = match &spec.profile {
            Some(vs) => Polygon::new("given", vs)?,
            None => simple,
        };

        // model.md §5.5.1: no side faces given, the profile's own, in pieces.
        let (side_faces, side_faces_source) = if spec.side_faces.is_empty() {
            let computed = profile_side_faces(&profile, COMPUTED_SIDE_FACE_COUNT);
            (computed, SideFacesSource::Computed)
        } else {
            (given_side_faces(spec)?, SideFacesSource::Given)
        };

        let mass_source = MassPropertiesSource::parse(&spec.mass_properties)?;
        let (mass_properties, cg_radius, cg_axial) = match mass_source {
            MassPropertiesSource::Given => {
                let [mass, cg_radius, cg_axial, ixx, iyy, izz, iyz] = given_mass_values(spec)?;
                positive("mass", mass)?;
                let mp = MassProperties::new(mass, ixx, iyy, izz, iyz)?;
                (
                    mp,
                    finite("cg_radius", cg_radius)?,
                    finite("cg_axial", cg_axial)?,
                )
            }
            MassPropertiesSource::Computed => {
                // model.md §5.7: every input does something or is refused.
                let given = GIVEN_MASS_FIELDS.iter().zip(spec.given_mass_values());
                if let Some((field, _)) = given.into_iter().find(|(_, v)| v.is_some()) {
                    return Err(GeometryError::GivenWithComputed(field));
                }
                let density = spec.density.ok_or(GeometryError::ComputedWithoutDensity)?;
                let solid = SweptSolid::new(&profile, half_angle)?.at_density(density)?;
                (solid.mass_properties, solid.cg_radius, solid.cg_axial)
            }
        };

        // The petal's extent: y = r cos φ over the sector, z over all surfaces.
        let y_min = (r_in * half_angle.cos()).min(r_out * half_angle.cos());
        let z_min = outer.z0.min(base.z0).min(base.z1());
        let z_max = scoop.iter().map(|s| s.z1()).fold(0.0, f64::max);
        inside("cg_radius", cg_radius, y_min, r_out)?;
        inside("cg_axial", cg_axial, z_min, z_max)?;
        let pivot_offset = finite("pivot_offset", spec.pivot_offset)?;
        let pivot_z = cg_axial - pivot_offset;
        inside(
            "pivot axial position (cg_axial − pivot_offset)",
            pivot_z,
            underside.z0,
            underside.z1,
        )?;

        Ok(Self {
            count,
            half_angle,
            scoop,
            underside,
            outer,
            base,
            base_closure_mismatch,
            side_faces,
            side_faces_source,
            profile,
            cg: Vector3::new(0.0, cg_radius, cg_axial),
            pivot: Vector3::new(0.0, r_in, pivot_z),
            mass_source,
            mass_properties,
            zsep: finite("zsep", spec.zsep)?,
        })
    }

    /// z of the front lip, the outer end of the last scoop segment, m.
    pub fn z_lip(&self) -> f64 {
        self.outer.z1
    }

    /// Axial extent (aft, front) of the petal's surfaces, m.
    pub fn axial_extent(&self) -> (f64, f64) {
        let aft = self.outer.z0.min(self.base.z0).min(self.base.z1());
        let front = self.scoop.iter().map(|s| s.z1()).fold(0.0, f64::max);
        (aft, front)
    }

    /// The side face of the original code's plain cylindrical petal
    /// (model.md §5.5): the full meridional rectangle r ∈ [R1, R_last] ×
    /// z ∈ [aft, front] as one face at its centre.
    pub fn cylinder_side_faces(&self) -> Vec<SideFace> {
        let (aft, front) = self.axial_extent();
        let (r0, r1) = (self.underside.r, self.outer.r);
        vec![SideFace {
            area: (r1 - r0) * (front - aft),
            z: 0.5 * (aft + front),
            r: 0.5 * (r0 + r1),
        }]
    }

    /// The side face of the profile polygon: its area and centroid.
    pub fn profile_side_face(&self) -> SideFace {
        let (r, z) = self.profile.centroid();
        SideFace {
            area: self.profile.area(),
            z,
            r,
        }
    }

    /// The petal seen from the front, looking aft: the annular sector
    /// r ∈ [R1, R_last], φ ∈ [−φo, φo] as closed (x, y) = (r sin φ, r cos φ)
    /// points, `per_arc` (≥ 2) along each arc, outer arc first.
    pub fn front_outline(&self, per_arc: usize) -> Vec<[f64; 2]> {
        let n = per_arc.max(2);
        let phi = |i: usize| -self.half_angle + 2.0 * self.half_angle * i as f64 / (n - 1) as f64;
        let point = |r: f64, p: f64| [r * p.sin(), r * p.cos()];
        let outer = (0..n).map(|i| point(self.outer.r, phi(i)));
        let inner = (0..n).rev().map(|i| point(self.underside.r, phi(i)));
        outer.chain(inner).collect()
    }

    /// The volume integrals of the profile swept over ±φo.
    pub fn solid(&self) -> SweptSolid {
        SweptSolid::new(&self.profile, self.half_angle)
            .expect("half_angle was validated as π/n with n ≥ 2")
    }
}

/// The simple profile (model.md §5.2): O, the scoop vertices out to the lip,
/// the outer surface's aft end, the base cone's inner end (R1, −underside),
/// closed along the underside back to O.
pub fn simple_profile(
    scoop: &[ConicalStrip],
    outer: &CylinderBand,
    underside: &CylinderBand,
) -> Vec<[f64; 2]> {
    let mut vs = vec![[scoop[0].r0, scoop[0].z0]];
    vs.extend(scoop.iter().map(|s| [s.r1, s.z1()]));
    vs.push([outer.r, outer.z0]);
    vs.push([underside.r, underside.z0]);
    vs
}

/// The spec's side faces, each area positive and each centroid finite.
fn given_side_faces(spec: &PetalSpec) -> Result<Vec<SideFace>, GeometryError> {
    spec.side_faces
        .iter()
        .enumerate()
        .map(|(index, f)| {
            if !(f.area.is_finite() && f.area > 0.0) {
                return Err(GeometryError::SideFaceArea {
                    index,
                    value: f.area,
                });
            }
            Ok(SideFace {
                area: f.area,
                z: finite("side_faces.axial", f.axial)?,
                r: finite("side_faces.radial", f.radial)?,
            })
        })
        .collect()
}

/// The given mass properties, each required (mass_properties = "given").
fn given_mass_values(spec: &PetalSpec) -> Result<[f64; 7], GeometryError> {
    let mut out = [0.0; 7];
    for ((slot, value), field) in out
        .iter_mut()
        .zip(spec.given_mass_values())
        .zip(GIVEN_MASS_FIELDS)
    {
        *slot = value.ok_or(GeometryError::GivenMassMissing(field))?;
    }
    Ok(out)
}

fn petal_count(
    count: Option<usize>,
    half_angle: Option<f64>,
) -> Result<(usize, f64), GeometryError> {
    let n = match (count, half_angle) {
        (None, None) => return Err(GeometryError::NoPetalCount),
        (Some(n), _) => n,
        (None, Some(phi)) => {
            let phi = positive("half_angle", phi)?;
            let n = (PI / phi).round();
            if n < 2.0 || (n * phi - PI).abs() > HALF_ANGLE_TOLERANCE * PI {
                return Err(GeometryError::HalfAngleNotDivision(phi));
            }
            n as usize
        }
    };
    if n < 2 {
        return Err(GeometryError::TooFewPetals(n));
    }
    let expected = PI / n as f64;
    if let Some(phi) = half_angle {
        let agrees = phi.is_finite() && (phi - expected).abs() <= HALF_ANGLE_TOLERANCE * expected;
        if !agrees {
            return Err(GeometryError::CountHalfAngleMismatch {
                count: n,
                half_angle: phi,
                expected,
            });
        }
    }
    Ok((n, expected))
}

/// The most segments a scoop may have (Tables 2–4: THETF1..3, R1..R4); the
/// case layer and the deck reader read this one limit.
pub const MAX_SCOOP_SEGMENTS: usize = 3;

/// Validates the segment angles and radii; returns the radii.
fn scoop_radii<'a>(angles: &[f64], radii: &'a [f64]) -> Result<&'a [f64], GeometryError> {
    if angles.is_empty() || angles.len() > MAX_SCOOP_SEGMENTS {
        return Err(GeometryError::ScoopSegmentCount(angles.len()));
    }
    if radii.len() != angles.len() + 1 {
        return Err(GeometryError::ScoopRadiiCount {
            expected: angles.len() + 1,
            found: radii.len(),
        });
    }
    for (index, &theta) in angles.iter().enumerate() {
        angle("scoop_angles", index, theta)?;
    }
    positive("scoop_radii[0]", radii[0])?;
    for index in 1..radii.len() {
        let (previous, value) = (radii[index - 1], finite("scoop_radii", radii[index])?);
        if value == previous {
            return Err(GeometryError::ZeroLengthSegment {
                index: index - 1,
                radius: value,
            });
        }
        if value < previous {
            return Err(GeometryError::RadiiNotIncreasing {
                index,
                previous,
                value,
            });
        }
    }
    Ok(radii)
}

fn angle(field: &'static str, index: usize, value: f64) -> Result<f64, GeometryError> {
    if value > 0.0 && value < PI {
        Ok(value)
    } else {
        Err(GeometryError::AngleOutOfRange {
            field,
            index,
            value,
        })
    }
}

fn inside(field: &'static str, value: f64, min: f64, max: f64) -> Result<f64, GeometryError> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(GeometryError::OutsidePetal {
            field,
            value,
            min,
            max,
        })
    }
}
