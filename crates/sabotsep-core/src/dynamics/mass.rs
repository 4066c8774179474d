//! Mass properties of a rigid body in its body axes at the centre of gravity
//! (model.md §1.4).

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum MassError {
    #[error("mass must be positive and finite, got {0} kg")]
    Mass(f64),
    #[error("inertia tensor is not positive definite (Ixx={ixx}, Iyy={iyy}, Izz={izz}, Iyz={iyz} kg·m²): {why}")]
    Inertia {
        ixx: f64,
        iyy: f64,
        izz: f64,
        iyz: f64,
        why: &'static str,
    },
}

/// Mass and the inertia tensor J = [[Ixx,0,0],[0,Iyy,−Iyz],[0,−Iyz,Izz]]
/// (paper eq. 7; model.md §1.4), kg and kg·m².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub iyz: f64,
    /// 1/m, 1/Ixx and 1/(Iyy Izz − Iyz²), computed once: the equations of
    /// motion need J⁻¹ and 1/m several times per stage (model.md §1.4).
    inv_mass: f64,
    inv_ixx: f64,
    inv_det: f64,
}

impl MassProperties {
    /// Validated construction: positive mass, positive-definite tensor.
    pub fn new(mass: f64, ixx: f64, iyy: f64, izz: f64, iyz: f64) -> Result<Self, MassError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(MassError::Mass(mass));
        }
        let bad = |why| MassError::Inertia {
            ixx,
            iyy,
            izz,
            iyz,
            why,
        };
        if ![ixx, iyy, izz, iyz].iter().all(|v| v.is_finite()) {
            return Err(bad("a component is not finite"));
        }
        if ixx <= 0.0 || iyy <= 0.0 || izz <= 0.0 {
            return Err(bad("a principal moment is not positive"));
        }
        if iyy * izz - iyz * iyz <= 0.0 {
            return Err(bad("Iyy·Izz − Iyz² is not positive"));
        }
        Ok(Self {
            mass,
            ixx,
            iyy,
            izz,
            iyz,
            inv_mass: 1.0 / mass,
            inv_ixx: 1.0 / ixx,
            inv_det: 1.0 / (iyy * izz - iyz * iyz),
        })
    }

    /// 1/m, kg⁻¹.
    pub fn inv_mass(&self) -> f64 {
        self.inv_mass
    }

    /// 1/Ixx, (kg·m²)⁻¹.
    pub fn inv_ixx(&self) -> f64 {
        self.inv_ixx
    }

    /// The body-axis inertia tensor J (eq. 7).
    pub fn tensor(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ixx, 0.0, 0.0, //
            0.0, self.iyy, -self.iyz, //
            0.0, -self.iyz, self.izz,
        )
    }

    /// ω = J⁻¹ h in closed form (model.md §1.4).
    pub fn omega_from_h(&self, h: &Vector3<f64>) -> Vector3<f64> {
        let inv_det = self.inv_det;
        Vector3::new(
            h.x * self.inv_ixx,
            (self.izz * h.y + self.iyz * h.z) * inv_det,
            (self.iyy * h.z + self.iyz * h.y) * inv_det,
        )
    }
}
