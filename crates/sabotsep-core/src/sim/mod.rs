//! The trajectory simulation (model.md §7): a case's petals from rest on the
//! rod, through the interaction region, into Newtonian free flight.

pub mod asymmetric;
pub mod error;
pub mod petal;
pub mod problem;
pub mod spec;
pub mod summary;
pub mod symmetric;
pub mod trajectory;

use crate::geometry::{compare_mass_properties, MassComparison, PetalGeometry};

pub use crate::models::Discard;
pub use error::SimError;
pub use problem::Problem;
pub use spec::{ProblemSpec, RunChoices};
pub use summary::RunSummary;
pub use trajectory::{Regime, Trajectory};

/// A simulation's result: everything computed, and the error that stopped it
/// early, if any (the trajectory then ends where the failure happened).
#[derive(Debug, Clone)]
pub struct Outcome {
    pub trajectory: Trajectory,
    pub error: Option<String>,
}

/// Run a validated problem.
pub fn simulate(problem: &Problem) -> Outcome {
    match problem.discard {
        Discard::Symmetric => symmetric::run(problem),
        Discard::Asymmetric => asymmetric::run(problem),
    }
}

/// How far the given mass properties and side faces are from those computed
/// from the petal's geometry at the case's material density (model.md §5.6);
/// `None` when the case gives no density or uses the computed ones.
pub fn mass_check(text: &str) -> Result<Option<MassComparison>, SimError> {
    let spec = ProblemSpec::from_json(text)?;
    let petal = &spec.petal;
    match petal.density {
        Some(density) if petal.mass_properties == "given" => {
            Ok(Some(compare_mass_properties(petal, density)?))
        }
        _ => Ok(None),
    }
}

/// The petal of a problem given as the case layer's JSON, as the run builds
/// it (model.md §5): what the viewer and the case's notes draw and print.
pub fn petal_geometry(text: &str) -> Result<PetalGeometry, SimError> {
    Ok(PetalGeometry::new(&ProblemSpec::from_json(text)?.petal)?)
}

/// Parse, validate and run a problem given as the case layer's JSON.
pub fn simulate_json(text: &str) -> Result<Outcome, SimError> {
    Ok(simulate(&Problem::from_json(text)?))
}
