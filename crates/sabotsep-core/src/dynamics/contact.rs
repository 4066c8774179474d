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

use nalgebra::Vector3;

use super::mass::MassProperties;

/// J⁻¹ v in body axes (the eq. 7 tensor).
fn inverse_inertia(mp: &MassProperties, v: &Vector3<f64>) -> Vector3<f64> {
    mp.omega_from_h(v)
}

/// The normal force the contact must exert, N (negative: the contact would
/// have to pull, so it has released). All in body axes: the body's angular
/// momentum `h_body` about the cg, `force_body` through the cg,
/// `moment_body` about the cg, `contact_body` = C − cg, `normal_body` a unit
/// vector (the caller has them there already).
pub fn normal_force(
    mp: &MassProperties,
    h_body: &Vector3<f64>,
    force_body: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    contact_body: &Vector3<f64>,
    normal_body: &Vector3<f64>,
) -> f64 {
    let (c, n_b) = (contact_body, normal_body);
    // Acceleration of C per unit normal force: independent of the loads, so
    // its reciprocal is ready before they are.
    let per_unit = n_b * mp.inv_mass() + inverse_inertia(mp, &c.cross(n_b)).cross(c);
    let compliance_inv = 1.0 / n_b.dot(&per_unit);
    let omega = mp.omega_from_h(h_body);
    // Body-axis acceleration of C without the contact force.
    let a_cg = force_body * mp.inv_mass();
    let omega_dot = inverse_inertia(mp, &(moment_body - omega.cross(h_body)));
    let a_c = a_cg + omega_dot.cross(c) + omega.cross(&omega.cross(c));
    -n_b.dot(&a_c) * compliance_inv
}
