//! Embedded Runge-Kutta engine of any order (model.md §3).
//!
//! A [`Tableau`] (built-in or read from a TOML/JSON file) is stepped by
//! [`solve`] with an error-based step controller, dense output and event
//! location; [`solve_fixed`] takes constant steps for convergence studies.

mod branches;
mod builtin;
mod controller;
mod dense;
mod driver;
mod estimate;
mod events;
mod norm;
mod number;
mod options;
pub mod order_conditions;
mod output;
mod solution;
mod stepper;
mod system;
mod tableau;

pub use builtin::{builtin, builtin_names};
pub use controller::{Controller, ExponentRule};
pub use dense::hermite_cubic;
pub use driver::{solve, solve_fixed};
pub use events::EventHit;
pub use norm::{Atol, ErrorNorm};
pub use options::{BlindGuard, Options, Propagate};
pub use solution::{Solution, SolveError, SolveFailure, Status, StepRecord};
pub use system::{Direction, EventSpec, OdeSystem, RhsError};
pub use tableau::{ErrorEstimate, Tableau, TableauError};
