//! Aerodynamic loads on a petal (model.md §6).

use nalgebra::Vector3;
use std::ops::{Add, AddAssign};

pub mod analytic_pressures;
pub mod branch;
pub mod flow;
pub mod freeflight;
pub mod interaction;
pub mod leeward;
pub mod newtonian;
pub mod pitch;
pub mod scoop;
pub mod underside;

/// Any failure of a pressure model, with the model's own message.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum AeroError {
    #[error(transparent)]
    Gas(#[from] crate::gas::GasError),
    #[error(transparent)]
    Surface(#[from] scoop::SurfaceError),
    #[error(transparent)]
    Newtonian(#[from] newtonian::NewtonianError),
    #[error(transparent)]
    Underside(#[from] underside::UndersideError),
}

/// A force and its moment about a stated reference point, both in the petal
/// frame (x tangential, y radial outward through the petal's plane of
/// symmetry, z axial toward the rod tip).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

impl Load {
    pub const ZERO: Load = Load {
        force: Vector3::new(0.0, 0.0, 0.0),
        moment: Vector3::new(0.0, 0.0, 0.0),
    };

    /// The same load with its moment taken about `new_ref` instead of `old_ref`.
    pub fn moved(&self, old_ref: &Vector3<f64>, new_ref: &Vector3<f64>) -> Load {
        Load {
            force: self.force,
            moment: self.moment + (old_ref - new_ref).cross(&self.force),
        }
    }
}

impl Add for Load {
    type Output = Load;
    fn add(self, o: Load) -> Load {
        Load {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl AddAssign for Load {
    fn add_assign(&mut self, o: Load) {
        self.force += o.force;
        self.moment += o.moment;
    }
}
