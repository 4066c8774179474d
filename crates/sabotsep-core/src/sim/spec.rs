//! The problem as the case layer hands it over: plain SI numbers and named
//! model choices, deserialised from JSON (docs/case.md describes the case file
//! these come from).

use serde::{Deserialize, Serialize};

use super::SimError;
use crate::geometry::PetalSpec;
use crate::models::{
    check_names, AttachedCorner, Attitude, Contact, Controller, DetachedScoop, Discard,
    Interaction, ModelSet, Newtonian, Pivot, Preset, Propagate, Pulse, PulseBase,
    ReferencePressure, ScoopGeometry, ScoopLoading, SideFaces, UndersideChoking,
};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemSpec {
    pub name: String,
    pub projectile: ProjectileSpec,
    pub freestream: FreestreamSpec,
    pub petal: PetalSpec,
    pub initial: InitialSpec,
    pub solver: SolverSpec,
    #[serde(default)]
    pub models: ModelSpec,
    #[serde(default)]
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
    /// A built-in table's name or a table file; unset, the preset's.
    #[serde(default)]
    pub method: Option<String>,
    /// Unset, the preset's.
    #[serde(default)]
    pub controller: Option<Controller>,
    /// Unset, the lower-order solution (model.md §3.2).
    #[serde(default)]
    pub propagate: Option<Propagate>,
    pub rtol: f64,
    pub atol: f64,
    pub first_step: Option<f64>,
    pub max_step: Option<f64>,
    pub output_interval: f64,
    pub end_time: f64,
    pub max_steps: usize,
}

/// The preset and the choices written over it; every unset choice is the
/// preset's (model.md §7.1), so changing the preset changes them.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    #[serde(default)]
    pub preset: Preset,
    pub scoop_geometry: Option<ScoopGeometry>,
    pub detached_scoop: Option<DetachedScoop>,
    pub newtonian: Option<Newtonian>,
    pub side_faces: Option<SideFaces>,
    pub pulse: Option<Pulse>,
    pub pulse_factor: Option<f64>,
    pub underside_factor: Option<f64>,
    pub underside_choking: Option<UndersideChoking>,
    pub attached_corner: Option<AttachedCorner>,
    pub scoop_loading: Option<ScoopLoading>,
    pub reference_pressure: Option<ReferencePressure>,
    pub pulse_base: Option<PulseBase>,
    pub interaction: Option<Interaction>,
    pub pivot: Option<Pivot>,
    pub contact: Option<Contact>,
    /// Unset, it follows the discard and the spin ([`Attitude::default_for`]).
    pub attitude: Option<Attitude>,
}

impl ModelSpec {
    /// The preset's model set with the explicit choices over it.
    pub fn resolve(&self) -> ModelSet {
        let p = self.preset.models();
        ModelSet {
            scoop_geometry: self.scoop_geometry.unwrap_or(p.scoop_geometry),
            detached_scoop: self.detached_scoop.unwrap_or(p.detached_scoop),
            newtonian: self.newtonian.unwrap_or(p.newtonian),
            side_faces: self.side_faces.unwrap_or(p.side_faces),
            pulse: self.pulse.unwrap_or(p.pulse),
            pulse_factor: self.pulse_factor.unwrap_or(p.pulse_factor),
            underside_factor: self.underside_factor.unwrap_or(p.underside_factor),
            underside_choking: self.underside_choking.unwrap_or(p.underside_choking),
            attached_corner: self.attached_corner.unwrap_or(p.attached_corner),
            scoop_loading: self.scoop_loading.unwrap_or(p.scoop_loading),
            reference_pressure: self.reference_pressure.unwrap_or(p.reference_pressure),
            pulse_base: self.pulse_base.unwrap_or(p.pulse_base),
            interaction: self.interaction.unwrap_or(p.interaction),
            pivot: self.pivot.unwrap_or(p.pivot),
            contact: self.contact.unwrap_or(p.contact),
        }
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    #[serde(default)]
    pub discard: Discard,
}

/// The choices a run uses, every one resolved: reported with its results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunChoices {
    pub preset: Preset,
    pub models: ModelSet,
    pub attitude: Attitude,
    pub method: String,
    pub controller: Controller,
    pub propagate: Propagate,
    pub discard: Discard,
}

impl ProblemSpec {
    /// Parse the case layer's JSON; a wrong choice name is refused by field.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| SimError::Json(e.to_string()))?;
        check_names(&value)?;
        serde_json::from_value(value).map_err(|e| SimError::Json(e.to_string()))
    }

    /// Every choice this problem runs with: the preset expanded under the
    /// explicit choices, the attitude following the discard when unset.
    pub fn choices(&self) -> RunChoices {
        let preset = self.models.preset;
        let solver = preset.solver();
        let discard = self.simulation.discard;
        RunChoices {
            preset,
            models: self.models.resolve(),
            attitude: self
                .models
                .attitude
                .unwrap_or(Attitude::default_for(discard, self.initial.spin)),
            method: self
                .solver
                .method
                .clone()
                .unwrap_or_else(|| solver.method.to_string()),
            controller: self.solver.controller.unwrap_or(solver.controller),
            propagate: self.solver.propagate.unwrap_or(solver.propagate),
            discard,
        }
    }
}
