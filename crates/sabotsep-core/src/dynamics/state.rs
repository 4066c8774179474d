//! The state of one rigid body and its packing into an integrator vector
//! (model.md §4.2).

use super::attitude::{self, EulerAngles313};
use super::error::{check_finite, DynamicsError};
use super::mass::MassProperties;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// How the attitude is carried in the integrator state (model.md §4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AttitudeForm {
    /// 13 states: [X, Y, Z, Ẋ, Ẏ, Ż, q_w, q_x, q_y, q_z, h_x, h_y, h_z].
    Quaternion,
    /// 12 states: [X, Y, Z, Ẋ, Ẏ, Ż, ψ, θ, φ, h_x, h_y, h_z]; singular at sin θ = 0.
    Euler313,
    /// 7 states: [Y, Z, Ẏ, Ż, q_w, q_x, h_x]: a body moving in its plane of
    /// symmetry x = 0, turned about x by the quaternion (q_w, q_x, 0, 0)
    /// (model.md §4.5).
    Planar,
}

impl AttitudeForm {
    pub fn state_len(self) -> usize {
        match self {
            AttitudeForm::Quaternion => 13,
            AttitudeForm::Euler313 => 12,
            AttitudeForm::Planar => 7,
        }
    }

    /// Index of h_x in the state vector.
    pub(crate) fn h_index(self) -> usize {
        self.state_len() - 3
    }

    pub(crate) fn check_len(self, what: &'static str, len: usize) -> Result<(), DynamicsError> {
        if len == self.state_len() {
            Ok(())
        } else {
            Err(DynamicsError::Length {
                what,
                form: self,
                expected: self.state_len(),
                got: len,
            })
        }
    }
}

/// One rigid body: centre-of-gravity position and velocity (inertial frame, m
/// and m/s), attitude R (body → inertial) and angular momentum about the cg in
/// body components (kg·m²/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub attitude: UnitQuaternion<f64>,
    pub h_body: Vector3<f64>,
}

impl BodyState {
    /// Write the state into `out` (length `form.state_len()`).
    pub fn pack(&self, form: AttitudeForm, out: &mut [f64]) -> Result<(), DynamicsError> {
        form.check_len("packed state", out.len())?;
        if form == AttitudeForm::Planar {
            return self.pack_planar(out);
        }
        out[0..3].copy_from_slice(self.position.as_slice());
        out[3..6].copy_from_slice(self.velocity.as_slice());
        match form {
            AttitudeForm::Quaternion => {
                let q = self.attitude.quaternion();
                out[6..10].copy_from_slice(&[q.w, q.i, q.j, q.k]);
            }
            AttitudeForm::Euler313 => {
                let e = self.euler313();
                out[6..9].copy_from_slice(&[e.psi, e.theta, e.phi]);
            }
            AttitudeForm::Planar => unreachable!("packed by pack_planar"),
        }
        let hi = form.h_index();
        out[hi..hi + 3].copy_from_slice(self.h_body.as_slice());
        Ok(())
    }

    /// The planar form's 7 states; refused unless the state lies in the
    /// plane x = 0 and turns about x only (model.md §4.5).
    fn pack_planar(&self, out: &mut [f64]) -> Result<(), DynamicsError> {
        let q = self.attitude.quaternion();
        for (component, value) in [
            ("position.x", self.position.x),
            ("velocity.x", self.velocity.x),
            ("attitude quaternion y", q.j),
            ("attitude quaternion z", q.k),
            ("h_body.y", self.h_body.y),
            ("h_body.z", self.h_body.z),
        ] {
            if value != 0.0 {
                return Err(DynamicsError::NotPlanar { component, value });
            }
        }
        out.copy_from_slice(&[
            self.position.y,
            self.position.z,
            self.velocity.y,
            self.velocity.z,
            q.w,
            q.i,
            self.h_body.x,
        ]);
        Ok(())
    }

    /// Read a state vector; a quaternion is normalised (model.md §4.2).
    pub fn unpack(form: AttitudeForm, y: &[f64]) -> Result<Self, DynamicsError> {
        form.check_len("state vector", y.len())?;
        check_finite("state vector", y)?;
        let attitude = match form {
            AttitudeForm::Quaternion => unit_quaternion(&y[6..10])?,
            AttitudeForm::Euler313 => EulerAngles313::new(y[6], y[7], y[8]).quaternion(),
            AttitudeForm::Planar => {
                return Ok(Self {
                    position: Vector3::new(0.0, y[0], y[1]),
                    velocity: Vector3::new(0.0, y[2], y[3]),
                    attitude: unit_quaternion(&[y[4], y[5], 0.0, 0.0])?,
                    h_body: Vector3::new(y[6], 0.0, 0.0),
                })
            }
        };
        let hi = form.h_index();
        Ok(Self {
            position: Vector3::new(y[0], y[1], y[2]),
            velocity: Vector3::new(y[3], y[4], y[5]),
            attitude,
            h_body: Vector3::new(y[hi], y[hi + 1], y[hi + 2]),
        })
    }

    /// Body angular velocity ω = J⁻¹ h, body components (rad/s).
    pub fn omega_body(&self, mp: &MassProperties) -> Vector3<f64> {
        mp.omega_from_h(&self.h_body)
    }

    /// Angular velocity in inertial components.
    pub fn omega_inertial(&self, mp: &MassProperties) -> Vector3<f64> {
        self.to_inertial(&self.omega_body(mp))
    }

    /// Angular momentum about the cg in inertial components, R h.
    pub fn h_inertial(&self) -> Vector3<f64> {
        self.to_inertial(&self.h_body)
    }

    /// Rotational kinetic energy ½ h·ω (J).
    pub fn rotational_energy(&self, mp: &MassProperties) -> f64 {
        0.5 * self.h_body.dot(&self.omega_body(mp))
    }

    /// Total kinetic energy ½ m v² + ½ h·ω (J).
    pub fn kinetic_energy(&self, mp: &MassProperties) -> f64 {
        0.5 * mp.mass * self.velocity.norm_squared() + self.rotational_energy(mp)
    }

    pub fn euler313(&self) -> EulerAngles313 {
        EulerAngles313::from_quaternion(&self.attitude)
    }

    /// Angle between body z and inertial z (rad), θ of the 3-1-3 set.
    pub fn pitch(&self) -> f64 {
        attitude::pitch(&self.attitude)
    }

    /// v_N = R v_B.
    pub fn to_inertial(&self, v_body: &Vector3<f64>) -> Vector3<f64> {
        self.attitude * v_body
    }

    /// v_B = Rᵀ v_N.
    pub fn to_body(&self, v_inertial: &Vector3<f64>) -> Vector3<f64> {
        self.attitude.inverse_transform_vector(v_inertial)
    }
}

/// What the loads and the contact need of a body: where its cg is, how it
/// moves, how it is turned and its angular momentum (model.md §7.2). A
/// full [`BodyState`] and a [`super::planar::PlanarBody`] both provide it, so
/// one code path serves both formulations.
pub trait Placement {
    /// cg position, inertial frame, m.
    fn position(&self) -> Vector3<f64>;
    /// cg velocity, inertial frame, m/s.
    fn velocity(&self) -> Vector3<f64>;
    /// v_N = R v_B.
    fn to_inertial(&self, v_body: &Vector3<f64>) -> Vector3<f64>;
    /// v_B = Rᵀ v_N.
    fn to_body(&self, v_inertial: &Vector3<f64>) -> Vector3<f64>;
    /// Angular momentum about the cg, body components.
    fn h_body(&self) -> Vector3<f64>;

    /// The normal force of a contact at body point `contact_body` (from the
    /// cg) with unit normal `normal_body`, under a force through the cg and a
    /// moment about it, all body axes (model.md §4.4).
    fn contact_normal_force(
        &self,
        mp: &MassProperties,
        force_body: &Vector3<f64>,
        moment_body: &Vector3<f64>,
        contact_body: &Vector3<f64>,
        normal_body: &Vector3<f64>,
    ) -> f64 {
        super::contact::normal_force(
            mp,
            &self.h_body(),
            force_body,
            moment_body,
            contact_body,
            normal_body,
        )
    }
}

impl Placement for BodyState {
    fn position(&self) -> Vector3<f64> {
        self.position
    }
    fn velocity(&self) -> Vector3<f64> {
        self.velocity
    }
    fn to_inertial(&self, v_body: &Vector3<f64>) -> Vector3<f64> {
        BodyState::to_inertial(self, v_body)
    }
    fn to_body(&self, v_inertial: &Vector3<f64>) -> Vector3<f64> {
        BodyState::to_body(self, v_inertial)
    }
    fn h_body(&self) -> Vector3<f64> {
        self.h_body
    }
}

/// A unit quaternion from (w, x, y, z) that may have drifted off unit norm.
pub(crate) fn unit_quaternion(wxyz: &[f64]) -> Result<UnitQuaternion<f64>, DynamicsError> {
    let norm = quaternion_norm(wxyz)?;
    let q = Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    Ok(UnitQuaternion::new_unchecked(q * (1.0 / norm)))
}

/// |q| of (w, x, y, z), which must be finite and positive.
pub(crate) fn quaternion_norm(wxyz: &[f64]) -> Result<f64, DynamicsError> {
    let norm = wxyz[..4].iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm.is_finite() && norm > 0.0 {
        Ok(norm)
    } else {
        Err(DynamicsError::QuaternionNorm { norm })
    }
}
