//! The problem as the case layer hands it over: plain SI numbers and named
//! model choices, deserialised from JSON (docs/case.md describes the case file
//! these come from).

use serde::Deserialize;

use crate::geometry::PetalSpec;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemSpec {
    pub name: String,
    pub projectile: ProjectileSpec,
    pub freestream: FreestreamSpec,
    pub petal: PetalSpec,
    pub initial: InitialSpec,
    pub solver: SolverSpec,
    pub models: ModelSpec,
    pub simulation: SimulationSpec,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectileSpec {
    /// Launch velocity, m/s.
    pub velocity: f64,
    /// Radius of the rod under the petals, m.
    pub rod_radius: f64,
    /// Rod mass, kg (asymmetric discard only).
    #[serde(default)]
    pub rod_mass: Option<f64>,
    /// Rod transverse moment of inertia about its cg, kg·m² (asymmetric discard only).
    #[serde(default)]
    pub rod_inertia: Option<f64>,
    /// Rod axial (roll) moment of inertia, kg·m² (asymmetric discard only).
    #[serde(default)]
    pub rod_axial_inertia: Option<f64>,
    /// Axial position of the petals' origin O relative to the rod cg, m.
    #[serde(default)]
    pub petal_station: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreestreamSpec {
    /// Static pressure, Pa.
    pub pressure: f64,
    /// Density, kg/m³.
    pub density: f64,
    pub gamma: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Initial pitch rate of every petal, rad/s (front outward positive).
    #[serde(default)]
    pub pitch_rate: f64,
    /// Spin rate of the whole package about the rod axis, rad/s.
    #[serde(default)]
    pub spin: f64,
    /// Asymmetric discard: per-petal delay before the petal may leave the rod, s.
    #[serde(default)]
    pub release_delay: Option<Vec<f64>>,
    /// Asymmetric discard: per-petal initial pitch rates, rad/s.
    #[serde(default)]
    pub pitch_rates: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    pub method: String,
    pub controller: String,
    pub propagate: String,
    pub rtol: f64,
    pub atol: f64,
    pub first_step: Option<f64>,
    pub max_step: Option<f64>,
    pub output_interval: f64,
    pub end_time: f64,
    pub max_steps: usize,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// "segments" (modified code) or "single_cone" (original code).
    pub scoop_geometry: String,
    /// Detached-shock scoop pressure: "linear" (modified) or "parabolic" (original).
    pub detached_scoop: String,
    /// "modified" or "straight" Newtonian.
    pub newtonian: String,
    /// Side faces in free flight: "actual" (modified) or "cylinder" (original).
    pub side_faces: String,
    /// Underside pressure pulse: "zukoski" or "none".
    pub pulse: String,
    pub pulse_factor: f64,
    pub underside_factor: f64,
    /// Underside channel choking: "never" (the paper's supersonic underside,
    /// default) or "exit_narrower" (1-D judgement, model.md §6.3.4).
    #[serde(default = "default_choking")]
    pub underside_choking: String,
    /// "quaternion" or "euler313".
    pub attitude: String,
    /// Interaction-region pressures: "paper" (the code's model, default) or
    /// "analytic" (paper §4's constant P0 and P2, model.md §10.1).
    #[serde(default = "default_interaction")]
    pub interaction: String,
    /// Where the petal rests on the rod: "aft_end" (the only choice so far).
    #[serde(default = "default_pivot")]
    pub pivot: String,
    /// How the petal is held on the rod: "frictionless" (default), "hinge"
    /// or "springs" (model.md §4.4).
    #[serde(default = "default_contact")]
    pub contact: String,
}

fn default_choking() -> String {
    "never".to_string()
}

fn default_interaction() -> String {
    "paper".to_string()
}

fn default_pivot() -> String {
    "aft_end".to_string()
}

fn default_contact() -> String {
    "frictionless".to_string()
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// "symmetric" or "asymmetric".
    pub discard: String,
}
