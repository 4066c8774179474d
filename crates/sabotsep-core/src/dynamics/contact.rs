//! A unilateral, frictionless point contact (model.md §4.4): a body point C
//! rests on a fixed surface of normal n̂; the surface can push along n̂ only.
//!
//! The normal force N is the Lagrange multiplier that keeps C's normal
//! acceleration zero: with a_C = a_cg + ω̇ × c + ω × (ω × c) (c = C − cg),
//! a_cg = (F + N n̂)/m and J ω̇ = M + c × N n̂ − ω × h (body axes), the
//! condition n̂·a_C = 0 is linear in N:
//!
//! ```text
//! N = −n̂·a_C(N = 0) / (1/m + n̂·[(J⁻¹(c × n̂)) × c])
//! ```
//!
//! The contact holds while N > 0 and releases when N falls through zero; it
//! does no work (C does not move along n̂ and the force has no tangential part).

use nalgebra::{Matrix3, Vector3};

use super::mass::MassProperties;

/// The acceleration of body point C (`contact_body` = C − cg, body axes)
/// per unit force e applied at C: A e = e/m + (J⁻¹(c × e)) × c. Independent
/// of the loads.
pub fn accel_per_unit_force(
    mp: &MassProperties,
    contact_body: &Vector3<f64>,
    e: &Vector3<f64>,
) -> Vector3<f64> {
    let c = contact_body;
    e * mp.inv_mass() + mp.omega_from_h(&c.cross(e)).cross(c)
}

/// A of [`accel_per_unit_force`] as a matrix (its columns A x̂, A ŷ, A ẑ):
/// A = I/m − [c]× J⁻¹ [c]×, symmetric positive definite (a kinetic-energy
/// form).
pub fn accel_per_unit_force_matrix(
    mp: &MassProperties,
    contact_body: &Vector3<f64>,
) -> Matrix3<f64> {
    let per = |e: Vector3<f64>| accel_per_unit_force(mp, contact_body, &e);
    Matrix3::from_columns(&[per(Vector3::x()), per(Vector3::y()), per(Vector3::z())])
}

/// The acceleration of body point C without a force at C (body axes):
/// a_cg + ω̇ × c + ω × (ω × c), with a_cg = F/m and J ω̇ = M − ω × h, under
/// `force_body` through the cg and `moment_body` about it.
pub fn free_accel(
    mp: &MassProperties,
    h_body: &Vector3<f64>,
    force_body: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    contact_body: &Vector3<f64>,
) -> Vector3<f64> {
    let c = contact_body;
    let omega = mp.omega_from_h(h_body);
    let omega_dot = mp.omega_from_h(&(moment_body - omega.cross(h_body)));
    force_body * mp.inv_mass() + omega_dot.cross(c) + omega.cross(&omega.cross(c))
}

/// The normal force the contact must exert, N (negative: the contact
/// pulls; it acts so until its located lift-off, model.md §4.4). All in
/// body axes: the body's angular momentum `h_body` about the cg,
/// `force_body` through the cg, `moment_body` about the cg, `contact_body`
/// = C − cg, `normal_body` a unit vector (the caller has them there
/// already).
pub fn normal_force(
    mp: &MassProperties,
    h_body: &Vector3<f64>,
    force_body: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    contact_body: &Vector3<f64>,
    normal_body: &Vector3<f64>,
) -> f64 {
    let n_b = normal_body;
    let compliance = n_b.dot(&accel_per_unit_force(mp, contact_body, n_b));
    let a_c = free_accel(mp, h_body, force_body, moment_body, contact_body);
    -n_b.dot(&a_c) / compliance
}

/// How a petal resting on the rod is held (model.md §4.4, `models.contact`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// The unilateral frictionless contact above: C may slide along the rod.
    Frictionless,
    /// C pinned to the rod (all three reaction components), released when
    /// the radial reaction falls through zero (model.md §4.4.2).
    Hinge,
    /// Stiff penalty springs at the underside's two ends (model.md §4.4.3).
    Springs(ContactSprings),
}

/// The spring contact's constants, one set for each of its two stations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSprings {
    /// Radial stiffness, N/m: pushes the station out of the rod.
    pub radial: f64,
    /// Axial stiffness, N/m: holds the station at its rest axial station
    /// while the station is engaged.
    pub axial: f64,
    /// Radial lift over which the axial spring disengages, m (≥ 0).
    pub gap: f64,
}

impl ContactSprings {
    /// The springs' force on the body at one station (model.md §4.4.3), in
    /// the frame of `normal` and `axis`: `gap` is the station's distance
    /// from the rod surface (negative inside it), `normal` the rod's outward
    /// normal there, `axial_shift` the station's displacement along the
    /// rod's `axis` from its rest station.
    pub fn force(
        &self,
        gap: f64,
        normal: &Vector3<f64>,
        axial_shift: f64,
        axis: &Vector3<f64>,
    ) -> Vector3<f64> {
        let radial = self.radial * (-gap).max(0.0);
        normal * radial - axis * (self.axial * axial_shift * self.engagement(gap))
    }

    /// 1 while the station touches the rod, falling linearly to 0 as it
    /// lifts through `gap`, so the axial force stays continuous.
    pub fn engagement(&self, gap: f64) -> f64 {
        if gap <= 0.0 {
            1.0
        } else if gap < self.gap {
            1.0 - gap / self.gap
        } else {
            0.0
        }
    }
}

/// The reaction R (body axes) of a pin at body point C (`contact_body` =
/// C − cg) that gives C the acceleration `anchor_accel_body` of the rod's
/// point it is pinned to (model.md §4.4.2). With a_cg = (F + R)/m and
/// J ω̇ = M + c × R − ω × h, a_C = a_C(R = 0) + A R where
/// A R = R/m + (J⁻¹(c × R)) × c; A = I/m − [c]× J⁻¹ [c]× is symmetric
/// positive definite (a kinetic-energy form); `None` only if rounding made
/// it otherwise.
pub fn hinge_reaction(
    mp: &MassProperties,
    h_body: &Vector3<f64>,
    force_body: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    contact_body: &Vector3<f64>,
    anchor_accel_body: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let a = accel_per_unit_force_matrix(mp, contact_body);
    let a_free = free_accel(mp, h_body, force_body, moment_body, contact_body);
    Some(a.cholesky()?.solve(&(anchor_accel_body - a_free)))
}
