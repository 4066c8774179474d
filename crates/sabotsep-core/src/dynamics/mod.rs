//! Rigid-body dynamics (model.md §4): attitude, equations of motion of a free
//! body in three attitude formulations, and rotation about a fixed contact point.

pub mod attitude;
pub mod contact;
pub mod coupled;
pub mod error;
pub mod mass;
pub mod pivot;
pub mod planar;
pub mod rigid_body;
pub mod state;

pub use attitude::EulerAngles313;
pub use contact::{ContactModel, ContactSprings};
pub use error::DynamicsError;
pub use mass::MassProperties;
pub use pivot::{Pivot, PivotLoads, PivotState};
pub use planar::PlanarBody;
pub use rigid_body::{derivative, renormalise};
pub use state::{AttitudeForm, BodyState, Placement};
