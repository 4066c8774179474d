//! Equations of motion of one free rigid body (model.md §4.2; paper eqs. 1, 2
//! and 11–22 corrected): translation in the inertial frame, rotation in body
//! axes with the angular momentum h as state.

use super::attitude::EulerAngles313;
use super::error::{check_finite, DynamicsError};
use super::mass::MassProperties;
use super::state::{quaternion_norm, unit_quaternion, AttitudeForm};
use nalgebra::Vector3;

/// dy/dt of the state `y` of `form` under a force (inertial components, N,
/// through the cg) and a moment about the cg (body components, N·m).
///
/// Ẍ = F/m (eq. 1); ḣ = M − ω × h with ω = J⁻¹h (eq. 2 in body axes, eq. 7);
/// quaternion: q̇ = ½ q ⊗ (0, ω); Euler: eqs. 4–6 corrected. Allocation-free.
pub fn derivative(
    form: AttitudeForm,
    mp: &MassProperties,
    y: &[f64],
    force_inertial: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    dydt: &mut [f64],
) -> Result<(), DynamicsError> {
    form.check_len("state vector", y.len())?;
    form.check_len("derivative buffer", dydt.len())?;
    check_finite("state vector", y)?;
    check_finite("force_inertial", force_inertial.as_slice())?;
    check_finite("moment_body", moment_body.as_slice())?;

    let hi = form.h_index();
    let h = Vector3::new(y[hi], y[hi + 1], y[hi + 2]);
    let omega = mp.omega_from_h(&h);

    match form {
        AttitudeForm::Quaternion => {
            // Validates |q| > 0. The raw q (not q/|q|) enters q̇: q̇ is then
            // orthogonal to q, so |q| is a first integral, and q/|q| follows
            // the exact kinematics whatever |q| has drifted to (model.md §4.2).
            quaternion_norm(&y[6..10])?;
            let (w, v) = (y[6], Vector3::new(y[7], y[8], y[9]));
            let v_dot = 0.5 * (w * omega + v.cross(&omega));
            dydt[6] = -0.5 * v.dot(&omega);
            dydt[7..10].copy_from_slice(v_dot.as_slice());
        }
        AttitudeForm::Euler313 => {
            let rates = EulerAngles313::new(y[6], y[7], y[8]).rates(&omega)?;
            dydt[6..9].copy_from_slice(rates.as_slice());
        }
    }

    dydt[0..3].copy_from_slice(&y[3..6]);
    let accel = force_inertial * mp.inv_mass();
    dydt[3..6].copy_from_slice(accel.as_slice());
    let h_dot = moment_body - omega.cross(&h);
    dydt[hi..hi + 3].copy_from_slice(h_dot.as_slice());
    Ok(())
}

/// Rescale the quaternion of a state vector to unit norm (no-op for the Euler
/// form). For use between accepted integrator steps, never inside a step
/// (model.md §4.2).
pub fn renormalise(form: AttitudeForm, y: &mut [f64]) -> Result<(), DynamicsError> {
    form.check_len("state vector", y.len())?;
    if form == AttitudeForm::Quaternion {
        let q = unit_quaternion(&y[6..10])?;
        let q = q.quaternion();
        y[6..10].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    }
    Ok(())
}
