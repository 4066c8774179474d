//! sabotsep-core: the physics and numerics of sabot separation.
//!
//! Every equation lives here; see `docs/model.md` for each model's source,
//! assumptions and where it differs from the printed paper (Guillot &
//! Reinecke 1995). SI units throughout, angles in radians.

pub mod aero;
pub mod analytic;
pub mod batch;
pub mod deck;
pub mod dynamics;
mod finite;
pub mod freestream;
pub mod gas;
pub mod geometry;
pub mod integrate;
pub mod models;
pub mod sim;
