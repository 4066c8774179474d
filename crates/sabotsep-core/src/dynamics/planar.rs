//! A body moving in its plane of symmetry (model.md §4.5): the planar form's
//! state read for the loads and the contact, with its rotation about body x
//! taken from the quaternion (q_w, q_x, 0, 0) without a square root.

use nalgebra::Vector3;

use super::error::{check_finite, DynamicsError};
use super::mass::MassProperties;
use super::state::{AttitudeForm, Placement};

/// The cg in the plane x = 0 and the turn θ about x, by cos θ and sin θ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarBody {
    pub y: f64,
    pub z: f64,
    pub vy: f64,
    pub vz: f64,
    pub cos: f64,
    pub sin: f64,
    pub h_x: f64,
}

impl PlanarBody {
    /// From the planar form's [Y, Z, Ẏ, Ż, q_w, q_x, h_x]. The quaternion
    /// need not be unit: cos θ = (q_w² − q_x²)/|q|², sin θ = 2 q_w q_x/|q|².
    pub fn from_state(y: &[f64]) -> Result<Self, DynamicsError> {
        AttitudeForm::Planar.check_len("state vector", y.len())?;
        check_finite("state vector", y)?;
        let (w, x) = (y[4], y[5]);
        let norm2 = w * w + x * x;
        if !(norm2 > 0.0 && norm2.is_finite()) {
            return Err(DynamicsError::QuaternionNorm { norm: norm2.sqrt() });
        }
        let inv = 1.0 / norm2;
        Ok(Self {
            y: y[0],
            z: y[1],
            vy: y[2],
            vz: y[3],
            cos: (w * w - x * x) * inv,
            sin: 2.0 * w * x * inv,
            h_x: y[6],
        })
    }
}

impl Placement for PlanarBody {
    fn position(&self) -> Vector3<f64> {
        Vector3::new(0.0, self.y, self.z)
    }
    fn velocity(&self) -> Vector3<f64> {
        Vector3::new(0.0, self.vy, self.vz)
    }
    /// R = R_x(θ): (v_x, cos θ v_y − sin θ v_z, sin θ v_y + cos θ v_z).
    fn to_inertial(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (c, s) = (self.cos, self.sin);
        Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z)
    }
    fn to_body(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (c, s) = (self.cos, self.sin);
        Vector3::new(v.x, c * v.y + s * v.z, -s * v.y + c * v.z)
    }
    fn h_body(&self) -> Vector3<f64> {
        Vector3::new(self.h_x, 0.0, 0.0)
    }

    /// §4.4's formula in the plane (model.md §4.5): with c and n̂ in the y–z
    /// plane, k = (c × n̂)_x and ω = (ω_x, 0, 0),
    /// N = −(n̂·F/m + k M_x/Ixx − ω_x² n̂·c) / (1/m + k²/Ixx).
    fn contact_normal_force(
        &self,
        mp: &MassProperties,
        force_body: &Vector3<f64>,
        moment_body: &Vector3<f64>,
        contact_body: &Vector3<f64>,
        normal_body: &Vector3<f64>,
    ) -> f64 {
        let (c, n) = (contact_body, normal_body);
        let (inv_m, inv_ixx) = (mp.inv_mass(), mp.inv_ixx());
        let k = c.y * n.z - c.z * n.y;
        let omega_x = self.h_x * inv_ixx;
        let compliance_inv = 1.0 / (inv_m + k * k * inv_ixx);
        let free = (n.y * force_body.y + n.z * force_body.z) * inv_m + k * moment_body.x * inv_ixx
            - omega_x * omega_x * (n.y * c.y + n.z * c.z);
        -free * compliance_inv
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::state::BodyState;
    use nalgebra::UnitQuaternion;

    #[test]
    fn the_planar_body_turns_vectors_as_the_full_state_does() {
        for (i, theta) in [-2.9, -0.4, 0.0, 0.3, 1.7].into_iter().enumerate() {
            let full = BodyState {
                position: Vector3::new(0.0, 0.01, -0.03),
                velocity: Vector3::new(0.0, 4.0, -1.5),
                attitude: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta),
                h_body: Vector3::new(-2e-4, 0.0, 0.0),
            };
            let mut y = [0.0; 7];
            full.pack(AttitudeForm::Planar, &mut y).unwrap();
            // an off-unit quaternion turns the same way
            let scale = 1.0 + 0.1 * i as f64;
            y[4] *= scale;
            y[5] *= scale;
            let planar = PlanarBody::from_state(&y).unwrap();
            let v = Vector3::new(0.3, -1.2, 2.5);
            assert!((planar.to_inertial(&v) - full.to_inertial(&v)).norm() < 1e-15 * 4.0);
            assert!((planar.to_body(&v) - full.to_body(&v)).norm() < 1e-15 * 4.0);
            assert_eq!(Placement::position(&planar), full.position);
            assert_eq!(Placement::velocity(&planar), full.velocity);
            assert_eq!(Placement::h_body(&planar), full.h_body);
        }
    }

    #[test]
    fn the_planar_contact_force_is_the_general_one_in_the_plane() {
        let mp = MassProperties::new(0.0456, 5.26e-5, 5.33e-5, 1.92e-6, 1.2e-6).unwrap();
        for (i, theta) in [-0.3f64, 0.0, 0.2].into_iter().enumerate() {
            let h_x = -1e-4 * (1.0 + i as f64);
            let (w, x) = ((0.5 * theta).cos(), (0.5 * theta).sin());
            let body = PlanarBody::from_state(&[0.01, -0.02, 3.0, -1.0, w, x, h_x]).unwrap();
            let force = Vector3::new(0.0, 40.0 - 30.0 * i as f64, -15.0);
            let moment = Vector3::new(-0.8 + 0.5 * i as f64, 0.0, 0.0);
            let c = Vector3::new(0.0, -0.006, -0.04);
            let n = Vector3::new(0.0, theta.cos(), -theta.sin());
            let planar = body.contact_normal_force(&mp, &force, &moment, &c, &n);
            let general = crate::dynamics::contact::normal_force(
                &mp,
                &Placement::h_body(&body),
                &force,
                &moment,
                &c,
                &n,
            );
            assert!(
                (planar - general).abs() <= 1e-13 * general.abs(),
                "{planar} {general}"
            );
        }
    }

    #[test]
    fn a_state_out_of_the_plane_is_refused_by_name() {
        let s = BodyState {
            position: Vector3::new(1e-3, 0.01, 0.0),
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            h_body: Vector3::zeros(),
        };
        let e = s.pack(AttitudeForm::Planar, &mut [0.0; 7]).unwrap_err();
        assert_eq!(
            e,
            DynamicsError::NotPlanar {
                component: "position.x",
                value: 1e-3
            }
        );
        let yawed = BodyState {
            position: Vector3::zeros(),
            attitude: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1),
            ..s
        };
        assert!(matches!(
            yawed.pack(AttitudeForm::Planar, &mut [0.0; 7]),
            Err(DynamicsError::NotPlanar {
                component: "attitude quaternion z",
                ..
            })
        ));
        assert!(PlanarBody::from_state(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
        assert!(PlanarBody::from_state(&[0.0; 6]).is_err());
    }
}
