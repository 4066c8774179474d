//! A validated, SI problem built from a [`ProblemSpec`] (model.md §7.1), one
//! section at a time.

use nalgebra::Vector3;

use super::spec::{ProblemSpec, RunChoices};
pub use super::SimError;
use crate::aero::analytic_pressures::{AnalyticPressures, InteractionVariant};
use crate::aero::flow::{FlowState, Freestream};
use crate::aero::freeflight::FreeFlightSurfaces;
use crate::aero::interaction::{DetachedShape, InteractionModel, InteractionSurfaces};
use crate::aero::leeward::LeewardFaces;
use crate::aero::newtonian::NewtonianModel;
use crate::aero::underside::{ChokingJudgement, PlateauCorrelation, UndersideModel};
use crate::aero::AeroError;
use crate::dynamics::state::AttitudeForm;
use crate::dynamics::{ContactModel, ContactSprings, MassProperties};
use crate::geometry::{ConicalStrip, PetalGeometry};
use crate::integrate::{self, Atol, BlindGuard, Options, Tableau};
pub use crate::models::Discard;
use crate::models::{self, Attitude, ModelSet};

fn bad(field: &str, value: impl std::fmt::Display, expected: &str) -> SimError {
    SimError::invalid(field, value, expected)
}

fn positive(field: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(field, v, "a positive finite number"))
    }
}

/// The rod as a rigid body (asymmetric discard, model.md §7.6): body x along
/// its axis, so Ixx is the axial and Iyy = Izz the transverse inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodBody {
    pub mass_properties: MassProperties,
    /// Axial station of the petals' origin O forward of the rod cg, m.
    pub petal_station: f64,
}

/// What asymmetric discard adds to a problem, validated by field name.
#[derive(Debug, Clone, PartialEq)]
pub struct AsymmetricInputs {
    pub rod: RodBody,
    /// Per petal: time it stays held rigidly to the rod, s (≥ 0).
    pub release_delays: Vec<f64>,
    /// Per petal: initial pitch rate, rad/s.
    pub pitch_rates: Vec<f64>,
}

/// Everything a run needs, validated and in SI.
#[derive(Debug, Clone)]
pub struct Problem {
    pub name: String,
    pub flow: FlowState,
    pub rod_radius: f64,
    pub geometry: PetalGeometry,
    /// Scoop as the interaction and free-flight models see it: the case's
    /// segments, or one cone for the original code (model.md §7.1).
    pub scoop: Vec<ConicalStrip>,
    /// The paper's code or the analytical model's pressures (model.md §10.1).
    pub interaction: InteractionVariant,
    pub newtonian: NewtonianModel,
    pub free_surfaces: FreeFlightSurfaces,
    /// What the interaction model loads: `scoop`, the underside and the
    /// side faces (always the actual ones), prepared once.
    pub interaction_surfaces: InteractionSurfaces,
    /// Aft contact about which the petal pivots while on the rod, about O.
    pub pivot: Vector3<f64>,
    /// How the petal is held while on the rod (model.md §4.4).
    pub contact: ContactModel,
    /// Spin of the whole package about the rod axis at t = 0, rad/s (model.md §7.3.1).
    pub spin: f64,
    pub attitude: AttitudeForm,
    pub tableau: Tableau,
    pub options: Options,
    /// Dimensionless absolute tolerance, applied to scaled states.
    pub atol: f64,
    pub output_interval: f64,
    /// Output only at these times (increasing) and at the end, instead of
    /// the grid: a station-only batch run (batch.rs, model.md §12).
    pub output_at: Option<Vec<f64>>,
    pub end_time: f64,
    pub initial_pitch_rate: f64,
    pub discard: Discard,
    /// The rod and per-petal data; present for asymmetric discard only.
    pub asymmetric: Option<AsymmetricInputs>,
    /// Every model and solver choice the run uses, resolved from the preset.
    pub choices: RunChoices,
}

/// The flow-model section: what the interaction and free-flight models load.
struct FlowModels {
    scoop: Vec<ConicalStrip>,
    interaction: InteractionVariant,
    newtonian: NewtonianModel,
    interaction_surfaces: InteractionSurfaces,
    free_surfaces: FreeFlightSurfaces,
    pivot: Vector3<f64>,
}

/// The solver section: the table, its step control and the output grid.
struct SolverSection {
    tableau: Tableau,
    options: Options,
    output_interval: f64,
    end_time: f64,
}

impl Problem {
    /// Parse and validate the case layer's JSON.
    pub fn from_json(text: &str) -> Result<Self, SimError> {
        Self::from_spec(&ProblemSpec::from_json(text)?)
    }

    pub fn from_spec(spec: &ProblemSpec) -> Result<Self, SimError> {
        let choices = spec.choices();
        let flow = flow_of(spec)?;
        let rod_radius = positive("projectile.rod_radius", spec.projectile.rod_radius)?;
        let geometry = PetalGeometry::new(&spec.petal)?;
        let models = flow_models(&choices.models, &geometry, &flow)?;
        let attitude = attitude_of(&choices)?;
        let asymmetric = asymmetric_inputs(spec, choices.discard, geometry.count)?;
        let solver = solver_of(spec, &choices)?;
        let contact = contact_model(choices.models.contact);
        let spin = initial_spin(spec.initial.spin, attitude)?;
        if !spec.initial.pitch_rate.is_finite() {
            return Err(bad(
                "initial.pitch_rate",
                spec.initial.pitch_rate,
                "a finite rate",
            ));
        }
        Ok(Problem {
            name: spec.name.clone(),
            flow,
            rod_radius,
            geometry,
            scoop: models.scoop,
            interaction: models.interaction,
            newtonian: models.newtonian,
            free_surfaces: models.free_surfaces,
            interaction_surfaces: models.interaction_surfaces,
            pivot: models.pivot,
            contact,
            spin,
            attitude,
            tableau: solver.tableau,
            options: solver.options,
            atol: spec.solver.atol,
            output_interval: solver.output_interval,
            output_at: None,
            end_time: solver.end_time,
            initial_pitch_rate: spec.initial.pitch_rate,
            discard: choices.discard,
            asymmetric,
            choices,
        })
    }
}

/// The freestream and the flight speed (model.md §1).
fn flow_of(spec: &ProblemSpec) -> Result<FlowState, SimError> {
    let fs = &spec.freestream;
    let free = Freestream {
        pressure: positive("freestream.pressure", fs.pressure)?,
        density: positive("freestream.density", fs.density)?,
        gamma: fs.gamma,
        speed_of_sound: positive("freestream.speed_of_sound", fs.speed_of_sound)?,
    };
    if !(free.gamma.is_finite() && free.gamma > 1.0) {
        return Err(bad("freestream.gamma", free.gamma, "a number > 1"));
    }
    let velocity = positive("projectile.velocity", spec.projectile.velocity)?;
    if velocity <= free.speed_of_sound {
        return Err(bad(
            "projectile.velocity",
            velocity,
            "a supersonic speed (greater than freestream.speed_of_sound)",
        ));
    }
    Ok(FlowState::new(free, velocity).map_err(AeroError::from)?)
}

/// The `[models]` section: every flow model, formed once for this geometry
/// and flow (model.md §6, §7.1).
fn flow_models(
    m: &ModelSet,
    geometry: &PetalGeometry,
    flow: &FlowState,
) -> Result<FlowModels, SimError> {
    let scoop = match m.scoop_geometry {
        models::ScoopGeometry::Segments => geometry.scoop.clone(),
        models::ScoopGeometry::SingleCone => vec![single_cone(&geometry.scoop)],
    };
    let detached = match m.detached_scoop {
        models::DetachedScoop::Linear => DetachedShape::Linear,
        models::DetachedScoop::Parabolic => DetachedShape::Parabolic,
    };
    let pulse_factor = match m.pulse {
        models::Pulse::Zukoski => m.pulse_factor,
        models::Pulse::None => 0.0,
    };
    if !(pulse_factor.is_finite() && pulse_factor >= 0.0) {
        return Err(bad("models.pulse_factor", m.pulse_factor, "a number ≥ 0"));
    }
    if !(m.underside_factor.is_finite() && m.underside_factor >= 0.0) {
        return Err(bad(
            "models.underside_factor",
            m.underside_factor,
            "a number ≥ 0",
        ));
    }
    let choking = match m.underside_choking {
        models::UndersideChoking::Never => ChokingJudgement::Never,
        models::UndersideChoking::ExitNarrower => ChokingJudgement::ExitNarrowerThanInlet,
    };
    let underside = UndersideModel {
        plateau: PlateauCorrelation::default(),
        pulse_factor,
        pulse_base: m.pulse_base,
        choking,
        ..UndersideModel::default()
    };
    let gamma = flow.free.gamma;
    let paper = InteractionModel {
        detached,
        underside,
        corner: underside
            .expansion(scoop[0].theta, gamma, flow.mach)
            .map_err(AeroError::from)?,
        underside_factor: m.underside_factor,
        attached_corner: m.attached_corner,
        scoop_loading: m.scoop_loading,
        reference_pressure: m.reference_pressure,
    };
    let analytic = match m.interaction {
        models::Interaction::Paper => None,
        models::Interaction::Analytic => Some(AnalyticPressures::new(
            flow,
            scoop[0].theta,
            paper.underside.expansion_limit,
        )?),
    };
    let newtonian = match m.newtonian {
        models::Newtonian::Modified => NewtonianModel::Modified {
            cp_max: flow.cp_max_modified,
        },
        models::Newtonian::Straight => NewtonianModel::Straight,
    };
    let free_side_faces = match m.side_faces {
        models::SideFaces::Actual => geometry.side_faces.clone(),
        models::SideFaces::Cylinder => geometry.cylinder_side_faces(),
    };
    let u = &geometry.underside;
    let interaction_surfaces = InteractionSurfaces::new(
        &scoop,
        u.z1 - u.z0,
        u.r,
        &geometry.side_faces,
        LeewardFaces::new(&geometry.outer, &geometry.base, geometry.half_angle)
            .map_err(AeroError::from)?,
        geometry.half_angle,
    )?;
    let free_surfaces = FreeFlightSurfaces::new(
        &scoop,
        &geometry.base,
        &geometry.outer,
        &geometry.underside,
        &free_side_faces,
        geometry.half_angle,
    )?;
    // model.md §7.3: the aft end of the underside is the contact.
    let pivot = match m.pivot {
        models::Pivot::AftEnd => Vector3::new(0.0, u.r, u.z0),
    };
    Ok(FlowModels {
        scoop,
        interaction: InteractionVariant { paper, analytic },
        newtonian,
        interaction_surfaces,
        free_surfaces,
        pivot,
    })
}

/// The attitude states, checked against the discard: each petal of an
/// asymmetric discard moves out of its plane (model.md §4.5).
fn attitude_of(choices: &RunChoices) -> Result<AttitudeForm, SimError> {
    let form = match choices.attitude {
        Attitude::Quaternion => AttitudeForm::Quaternion,
        Attitude::Euler313 => AttitudeForm::Euler313,
        Attitude::Planar => AttitudeForm::Planar,
    };
    if choices.discard == Discard::Asymmetric && form == AttitudeForm::Planar {
        return Err(bad(
            "models.attitude",
            "\"planar\"",
            "\"quaternion\" or \"euler313\" for simulation.discard = \"asymmetric\" \
             (planar holds each petal in its plane of symmetry, which asymmetric discard does not)",
        ));
    }
    Ok(form)
}

/// The `[solver]` section (model.md §3).
fn solver_of(spec: &ProblemSpec, choices: &RunChoices) -> Result<SolverSection, SimError> {
    let s = &spec.solver;
    let method = &choices.method;
    // A built-in table by name, or a user's table file (model.md §3.2).
    let tableau = if method.ends_with(".json") || method.ends_with(".toml") {
        Tableau::from_file(method)?
    } else {
        integrate::builtin(method)?
    };
    let controller = match choices.controller {
        models::Controller::Standard => integrate::Controller::Standard,
        models::Controller::Pi => integrate::Controller::Pi,
        models::Controller::Halving => integrate::Controller::Halving,
    };
    let propagate = match choices.propagate {
        models::Propagate::Lower => integrate::Propagate::Lower,
        models::Propagate::Higher => integrate::Propagate::Higher,
    };
    let end_time = positive("solver.end_time", s.end_time)?;
    let output_interval = positive("solver.output_interval", s.output_interval)?;
    positive("solver.rtol", s.rtol)?;
    positive("solver.atol", s.atol)?;
    if s.max_steps == 0 {
        return Err(bad("solver.max_steps", 0, "at least 1"));
    }
    let options = Options {
        rtol: s.rtol,
        atol: Atol::Scalar(s.atol),
        controller,
        propagate,
        h0: s
            .first_step
            .map(|h| positive("solver.first_step", h))
            .transpose()?,
        h_max: s
            .max_step
            .map(|h| positive("solver.max_step", h))
            .transpose()?
            .unwrap_or(f64::INFINITY),
        max_steps: s.max_steps,
        record_steps: true,
        // No state of a petal has a derivative that depends on t alone,
        // so the Fehlberg pairs' blind estimate cannot bite (model.md §3.6, §7.3.3).
        blind_guard: BlindGuard::Off,
        ..Options::default()
    };
    Ok(SolverSection {
        tableau,
        options,
        output_interval,
        end_time,
    })
}

/// lbf/ft and ft in SI (the deck's units, model.md §1.1).
const LBF_PER_FT: f64 = 4.4482216152605 / 0.3048;
const FT: f64 = 0.3048;

/// `models.contact` (model.md §4.4). The springs carry the deck's constants
/// (paper Table 1, lines 9–11: four stiffnesses of 1.0E+07 lbf/ft, gaps of
/// 1.0E-04 ft; an inference, model.md §4.4.3). Both discards have all three
/// (model.md §7.6.3).
fn contact_model(choice: models::Contact) -> ContactModel {
    match choice {
        models::Contact::Frictionless => ContactModel::Frictionless,
        models::Contact::Hinge => ContactModel::Hinge,
        models::Contact::Springs => ContactModel::Springs(ContactSprings {
            radial: 1.0e7 * LBF_PER_FT,
            axial: 1.0e7 * LBF_PER_FT,
            gap: 1.0e-4 * FT,
        }),
    }
}

/// `initial.spin`: a spinning petal leaves its plane of symmetry, which the
/// planar form cannot carry (model.md §4.5, §7.3.1).
fn initial_spin(spin: f64, attitude: AttitudeForm) -> Result<f64, SimError> {
    if !spin.is_finite() {
        return Err(bad("initial.spin", spin, "a finite rate"));
    }
    if spin != 0.0 && attitude == AttitudeForm::Planar {
        return Err(bad(
            "models.attitude",
            "\"planar\"",
            &format!("\"quaternion\" or \"euler313\" for initial.spin = {spin} rad/s (≠ 0)"),
        ));
    }
    Ok(spin)
}

/// The original code's scoop: one cone from the inner end of the first
/// segment to the outer end of the last (model.md §7.1).
fn single_cone(segments: &[ConicalStrip]) -> ConicalStrip {
    let first = segments[0];
    let last = segments[segments.len() - 1];
    let (dr, dz) = (last.r1 - first.r0, last.z1() - first.z0);
    ConicalStrip {
        // dz/dr = −cot θ  ⇒  θ = atan2(dr, −dz).
        theta: dr.atan2(-dz),
        r0: first.r0,
        r1: last.r1,
        z0: first.z0,
        outward_sign: 1.0,
    }
}

/// The rod's mass properties and the per-petal lists (model.md §7.6):
/// required for asymmetric discard, refused for symmetric discard.
fn asymmetric_inputs(
    spec: &ProblemSpec,
    discard: Discard,
    count: usize,
) -> Result<Option<AsymmetricInputs>, SimError> {
    let pr = &spec.projectile;
    let ini = &spec.initial;
    let lists = [
        ("initial.release_delay", &ini.release_delay),
        ("initial.pitch_rates", &ini.pitch_rates),
    ];
    if discard == Discard::Symmetric {
        if let Some((field, _)) = lists.iter().find(|(_, v)| v.is_some()) {
            return Err(bad(
                field,
                "a list",
                "no per-petal list for simulation.discard = \"symmetric\"",
            ));
        }
        return Ok(None);
    }
    let required = |field: &str, v: Option<f64>| -> Result<f64, SimError> {
        let v = v.ok_or_else(|| SimError::MissingField {
            field: field.to_string(),
            expected: "a value for simulation.discard = \"asymmetric\"".to_string(),
        })?;
        positive(field, v)
    };
    let mass = required("projectile.rod_mass", pr.rod_mass)?;
    let transverse = required("projectile.rod_inertia", pr.rod_inertia)?;
    let axial = required("projectile.rod_axial_inertia", pr.rod_axial_inertia)?;
    let station = pr.petal_station.unwrap_or(0.0);
    if !station.is_finite() {
        return Err(bad("projectile.petal_station", station, "a finite length"));
    }
    let mass_properties =
        MassProperties::new(mass, axial, transverse, transverse, 0.0).map_err(|e| {
            bad(
                "projectile.rod_axial_inertia",
                axial,
                &format!("a rigid body: {e}"),
            )
        })?;
    let per_petal = |field: &str, v: &Option<Vec<f64>>, default: f64| {
        let v = v.clone().unwrap_or_else(|| vec![default; count]);
        if v.len() != count {
            return Err(bad(
                field,
                format!("a list of {}", v.len()),
                &format!("one value per petal ({count})"),
            ));
        }
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(bad(field, x, "finite values"));
        }
        Ok(v)
    };
    let release_delays = per_petal("initial.release_delay", &ini.release_delay, 0.0)?;
    if let Some(d) = release_delays.iter().find(|d| **d < 0.0) {
        return Err(bad("initial.release_delay", d, "delays ≥ 0 s"));
    }
    let pitch_rates = per_petal("initial.pitch_rates", &ini.pitch_rates, ini.pitch_rate)?;
    // A held petal moves with the rod: it cannot start turning.
    for (k, (d, w)) in release_delays.iter().zip(&pitch_rates).enumerate() {
        if *d > 0.0 && *w != 0.0 {
            return Err(bad(
                &format!("initial.pitch_rates[{k}]"),
                w,
                "0 rad/s for a petal held by initial.release_delay > 0",
            ));
        }
    }
    Ok(Some(AsymmetricInputs {
        rod: RodBody {
            mass_properties,
            petal_station: station,
        },
        release_delays,
        pitch_rates,
    }))
}
