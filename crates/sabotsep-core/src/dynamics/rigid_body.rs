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
    match form {
        AttitudeForm::Quaternion => {
            quaternion_norm(&y[6..10])?;
        }
        AttitudeForm::Planar => {
            quaternion_norm(&[y[4], y[5], 0.0, 0.0])?;
        }
        AttitudeForm::Euler313 => {}
    }
    derivative_of_checked(form, mp, y, force_inertial, moment_body, dydt)
}

/// [`derivative`] for a state already read by `BodyState::unpack` or
/// `PlanarBody::from_state` (length, finiteness and |q| > 0 checked there)
/// and buffers of the form's length.
/// A non-finite load shows as a non-finite derivative, which the integrator
/// refuses at every stage (model.md §3.3).
pub(crate) fn derivative_of_checked(
    form: AttitudeForm,
    mp: &MassProperties,
    y: &[f64],
    force_inertial: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    dydt: &mut [f64],
) -> Result<(), DynamicsError> {
    if form == AttitudeForm::Planar {
        planar_derivative(mp, y, force_inertial, moment_body, dydt);
        return Ok(());
    }
    let hi = form.h_index();
    let h = Vector3::new(y[hi], y[hi + 1], y[hi + 2]);
    let omega = mp.omega_from_h(&h);

    match form {
        AttitudeForm::Quaternion => {
            // The raw q (not q/|q|) enters q̇: q̇ is then orthogonal to q, so
            // |q| is a first integral, and q/|q| follows the exact kinematics
            // whatever |q| has drifted to (model.md §4.2).
            let (w, v) = (y[6], Vector3::new(y[7], y[8], y[9]));
            let v_dot = 0.5 * (w * omega + v.cross(&omega));
            dydt[6] = -0.5 * v.dot(&omega);
            dydt[7..10].copy_from_slice(v_dot.as_slice());
        }
        AttitudeForm::Euler313 => {
            let rates = EulerAngles313::new(y[6], y[7], y[8]).rates(&omega)?;
            dydt[6..9].copy_from_slice(rates.as_slice());
        }
        AttitudeForm::Planar => unreachable!("handled by planar_derivative"),
    }

    dydt[0..3].copy_from_slice(&y[3..6]);
    let accel = force_inertial * mp.inv_mass();
    dydt[3..6].copy_from_slice(accel.as_slice());
    let h_dot = moment_body - omega.cross(&h);
    dydt[hi..hi + 3].copy_from_slice(h_dot.as_slice());
    Ok(())
}

/// The planar form's dy/dt (model.md §4.5): the in-plane components of the
/// same equations. With ω = (ω_x, 0, 0) and h = (h_x, 0, 0), ω × h = 0, so
/// ḣ_x = M_x; q̇ = ½ q ⊗ (0, ω) keeps q = (q_w, q_x, 0, 0). F_x, M_y and
/// M_z vanish by the body's mirror symmetry and are not used.
fn planar_derivative(
    mp: &MassProperties,
    y: &[f64],
    force_inertial: &Vector3<f64>,
    moment_body: &Vector3<f64>,
    dydt: &mut [f64],
) {
    let omega_x = mp.omega_from_h(&Vector3::new(y[6], 0.0, 0.0)).x;
    let inv_m = mp.inv_mass();
    dydt[0] = y[2];
    dydt[1] = y[3];
    dydt[2] = force_inertial.y * inv_m;
    dydt[3] = force_inertial.z * inv_m;
    dydt[4] = -0.5 * y[5] * omega_x;
    dydt[5] = 0.5 * y[4] * omega_x;
    dydt[6] = moment_body.x;
}

/// Rescale the quaternion of a state vector to unit norm (no-op for the Euler
/// form). For use between accepted integrator steps, never inside a step
/// (model.md §4.2).
pub fn renormalise(form: AttitudeForm, y: &mut [f64]) -> Result<(), DynamicsError> {
    form.check_len("state vector", y.len())?;
    match form {
        AttitudeForm::Quaternion => {
            let q = unit_quaternion(&y[6..10])?;
            let q = q.quaternion();
            y[6..10].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        }
        AttitudeForm::Planar => {
            let q = unit_quaternion(&[y[4], y[5], 0.0, 0.0])?;
            let q = q.quaternion();
            y[4..6].copy_from_slice(&[q.w, q.i]);
        }
        AttitudeForm::Euler313 => {}
    }
    Ok(())
}
