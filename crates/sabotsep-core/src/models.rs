//! Every model choice a problem names, as a typed enum, and the paper's two
//! codes as complete model sets (model.md §7.1). This is the one home of the
//! choices' names: the problem's parser, its error messages and the Python
//! case layer (through the binding) all read them from here.

use serde::{Deserialize, Serialize};

use crate::sim::SimError;

/// A named model choice: the problem field it fills and its valid names.
pub trait Choice: Sized + Copy + 'static {
    /// The problem field, e.g. `"models.newtonian"`.
    const FIELD: &'static str;
    /// Every variant, in the order the names are listed.
    const ALL: &'static [Self];

    /// The name as written in a case file (serde's snake_case).
    fn name(self) -> &'static str;

    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|c| c.name()).collect()
    }

    /// The choice of that name, or an error naming the field and the valid names.
    fn parse(value: &str) -> Result<Self, SimError> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.name() == value)
            .ok_or_else(|| SimError::invalid(Self::FIELD, format!("{value:?}"), one_of::<Self>()))
    }
}

/// "one of \"a\", \"b\"" for an error message.
pub fn one_of<C: Choice>() -> String {
    let quoted: Vec<String> = C::names().iter().map(|n| format!("{n:?}")).collect();
    format!("one of {}", quoted.join(", "))
}

macro_rules! choice {
    ($(#[$doc:meta])* $name:ident = $field:literal $(: $extra:ident)? {
        $($(#[$vdoc:meta])* $variant:ident = $text:literal),+ $(,)?
    }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize $(, $extra)?)]
        #[serde(rename_all = "snake_case")]
        pub enum $name {
            $($(#[$vdoc])* $variant),+
        }

        impl Choice for $name {
            const FIELD: &'static str = $field;
            const ALL: &'static [Self] = &[$(Self::$variant),+];

            fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $text),+
                }
            }
        }
    };
}

choice! {
    /// The paper's two codes, each a complete model set (model.md §7.1).
    Preset = "models.preset": Default { #[default] Modified = "modified", Original = "original" }
}

choice! {
    /// The scoop as the flow models see it: the case's segments (modified
    /// code) or one cone through their end points (original code, model.md §7.1).
    ScoopGeometry = "models.scoop_geometry" { Segments = "segments", SingleCone = "single_cone" }
}

choice! {
    /// Detached-shock scoop pressure law (model.md §6.2).
    DetachedScoop = "models.detached_scoop" { Linear = "linear", Parabolic = "parabolic" }
}

choice! {
    /// Free-flight Newtonian pressure (model.md §6.5).
    Newtonian = "models.newtonian" { Modified = "modified", Straight = "straight" }
}

choice! {
    /// Side faces in free flight: the actual faces or the original code's
    /// cylinder faces (model.md §5.4).
    SideFaces = "models.side_faces" { Actual = "actual", Cylinder = "cylinder" }
}

choice! {
    /// The underside pressure pulse (model.md §6.3.3).
    Pulse = "models.pulse" { Zukoski = "zukoski", None = "none" }
}

choice! {
    /// Underside channel choking judgement (model.md §6.3.4).
    UndersideChoking = "models.underside_choking" {
        /// The paper's supersonic underside.
        Never = "never",
        /// 1-D judgement: choked when the exit is narrower than the inlet.
        ExitNarrower = "exit_narrower",
    }
}

choice! {
    /// The state that turns the inner corner onto the underside behind an
    /// attached single cone (model.md §6.4.1).
    AttachedCorner = "models.attached_corner" {
        /// The cone's own supersonic post-shock stream, turned by π − θf.
        ScoopState = "scoop_state",
        /// A sonic corner fed by the pitot pressure of the turned stream.
        SonicPitot = "sonic_pitot",
    }
}

choice! {
    /// How the scoop is loaded in the interaction region (model.md §6.4.1).
    ScoopLoading = "models.scoop_loading" {
        /// Paper §3.3's attached/detached/three-segment logic.
        Literal = "literal",
        /// The closed petals' annular cavity at the pitot pressure (eq. 44).
        Cavity = "cavity",
    }
}

choice! {
    /// The pressure the loads are taken against (model.md §6.4.4).
    ReferencePressure = "models.reference_pressure" {
        /// Every loaded face at p − p∞; the faces the flow model does not
        /// load (outer surface, base) at p∞, which cancels.
        Gauge = "gauge",
        /// Absolute pressures: the outer surface at its leeward level once
        /// pitched, the base at the base-pressure level.
        Absolute = "absolute",
    }
}

choice! {
    /// The level the underside pulse is scaled on (model.md §6.3.3).
    PulseBase = "models.pulse_base" {
        /// Zukoski's separation plateau over P2 behind the corner.
        Corner = "corner",
        /// The underside stream brought to rest behind a normal shock (its pitot level).
        Stagnation = "stagnation",
    }
}

choice! {
    /// The attitude states (model.md §4.5); unset, it follows the discard.
    Attitude = "models.attitude" {
        Planar = "planar",
        Quaternion = "quaternion",
        Euler313 = "euler313",
    }
}

choice! {
    /// Interaction-region pressures: the paper's code or its analytical
    /// model's constant P0 and P2 (model.md §10.1).
    Interaction = "models.interaction" { Paper = "paper", Analytic = "analytic" }
}

choice! {
    /// Where the petal rests on the rod (model.md §7.3).
    Pivot = "models.pivot" { AftEnd = "aft_end" }
}

choice! {
    /// How the petal is held on the rod before it lifts off (model.md §4.4).
    Contact = "models.contact" {
        /// Unilateral, frictionless: the petal may slide along the rod.
        Frictionless = "frictionless",
        /// Pinned at the aft contact until its radial reaction falls through zero.
        Hinge = "hinge",
        /// Stiff penalty springs with the deck's stiffnesses and gaps.
        Springs = "springs",
    }
}

choice! {
    /// Step-size controller (model.md §3.4).
    Controller = "solver.controller" { Standard = "standard", Pi = "pi", Halving = "halving" }
}

choice! {
    /// Which solution of the pair is carried on (model.md §3.2).
    Propagate = "solver.propagate": Default { #[default] Lower = "lower", Higher = "higher" }
}

choice! {
    /// Symmetric: one petal computed, the others by symmetry, the rod
    /// undisturbed. Asymmetric: every petal its own body, the rod a free body
    /// reacting to them (model.md §7.6).
    Discard = "simulation.discard": Default {
        #[default]
        Symmetric = "symmetric",
        Asymmetric = "asymmetric",
    }
}

/// Every choice's field and names, in one list (errors, the binding).
pub fn all_choices() -> Vec<(&'static str, Vec<&'static str>)> {
    fn entry<C: Choice>() -> (&'static str, Vec<&'static str>) {
        (C::FIELD, C::names())
    }
    vec![
        entry::<Preset>(),
        entry::<ScoopGeometry>(),
        entry::<DetachedScoop>(),
        entry::<Newtonian>(),
        entry::<SideFaces>(),
        entry::<Pulse>(),
        entry::<UndersideChoking>(),
        entry::<AttachedCorner>(),
        entry::<ScoopLoading>(),
        entry::<ReferencePressure>(),
        entry::<PulseBase>(),
        entry::<Attitude>(),
        entry::<Interaction>(),
        entry::<Pivot>(),
        entry::<Contact>(),
        entry::<Controller>(),
        entry::<Propagate>(),
        entry::<Discard>(),
    ]
}

/// Check every named choice in a problem's JSON before it is deserialised,
/// so a wrong name is refused by field with the valid names listed.
pub fn check_names(problem: &serde_json::Value) -> Result<(), SimError> {
    for (field, names) in all_choices() {
        let (section, key) = field
            .split_once('.')
            .expect("a choice field is section.key");
        let value = match problem.get(section).and_then(|s| s.get(key)) {
            None | Some(serde_json::Value::Null) => continue,
            Some(v) => v,
        };
        if !value.as_str().is_some_and(|v| names.contains(&v)) {
            let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
            return Err(SimError::invalid(
                field,
                value.to_string(),
                format!("one of {}", quoted.join(", ")),
            ));
        }
    }
    Ok(())
}

impl Attitude {
    /// Symmetric discard keeps a non-spinning petal in its plane of symmetry,
    /// so the 7 planar states are exact (model.md §4.5); asymmetric discard or
    /// a spinning package needs six degrees of freedom, carried as a
    /// quaternion (the 3-1-3 angles are singular at θ = 0, where every
    /// petal starts in this project's rest frame — the paper's frame has
    /// θ = 90° at rest; model.md §7.3.1, §8.9).
    pub fn default_for(discard: Discard, spin: f64) -> Self {
        match discard {
            Discard::Symmetric if spin == 0.0 => Attitude::Planar,
            _ => Attitude::Quaternion,
        }
    }
}

/// A complete set of flow-model choices: what a preset gives and a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelSet {
    pub scoop_geometry: ScoopGeometry,
    pub detached_scoop: DetachedScoop,
    pub newtonian: Newtonian,
    pub side_faces: SideFaces,
    pub pulse: Pulse,
    /// Multiplies the pulse's amplitude (model.md §6.3.3).
    pub pulse_factor: f64,
    /// Multiplies the underside and side-face pressures (model.md §6.3).
    pub underside_factor: f64,
    pub underside_choking: UndersideChoking,
    pub attached_corner: AttachedCorner,
    pub scoop_loading: ScoopLoading,
    pub reference_pressure: ReferencePressure,
    pub pulse_base: PulseBase,
    pub interaction: Interaction,
    pub pivot: Pivot,
    pub contact: Contact,
}

/// The integrator a preset names: a built-in table, its controller and the
/// solution of the pair that is carried on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverSet {
    pub method: &'static str,
    pub controller: Controller,
    pub propagate: Propagate,
}

impl Preset {
    /// The preset's flow models, the same for both discards (paper §5;
    /// model.md §7.1, §14.2).
    pub fn models(self) -> ModelSet {
        let shared = ModelSet {
            scoop_geometry: ScoopGeometry::Segments,
            detached_scoop: DetachedScoop::Linear,
            newtonian: Newtonian::Modified,
            side_faces: SideFaces::Actual,
            pulse: Pulse::Zukoski,
            pulse_factor: 1.0,
            underside_factor: 1.0,
            underside_choking: UndersideChoking::Never,
            // The readings the paper leaves open, chosen by physics
            // (model.md §14.2), the same in both codes.
            attached_corner: AttachedCorner::ScoopState,
            scoop_loading: ScoopLoading::Cavity,
            reference_pressure: ReferencePressure::Absolute,
            pulse_base: PulseBase::Corner,
            interaction: Interaction::Paper,
            pivot: Pivot::AftEnd,
            // A grooved petal on a grooved rod does not slide: the aft
            // hinge, in both discards (model.md §4.4.1, §7.6.4, §14.2).
            contact: Contact::Hinge,
        };
        match self {
            Preset::Modified => shared,
            Preset::Original => ModelSet {
                scoop_geometry: ScoopGeometry::SingleCone,
                detached_scoop: DetachedScoop::Parabolic,
                newtonian: Newtonian::Straight,
                side_faces: SideFaces::Cylinder,
                ..shared
            },
        }
    }

    /// The preset's integrator (model.md §3, §8.9). The modified code's
    /// error-controlled stepping with DOP853 carrying its 8th-order solution:
    /// its combined estimate sees every stage, so the tolerance governs the
    /// step with no step cap (rkf78's estimate sees 4 of 13 stages, §3.8);
    /// the paper's Fehlberg pairs stay selectable for Figure 9. The original
    /// code's 5(6) pair (eqs. 25–26) with step doubling and halving.
    pub fn solver(self) -> SolverSet {
        match self {
            Preset::Modified => SolverSet {
                method: "dop853",
                controller: Controller::Standard,
                propagate: Propagate::Higher,
            },
            Preset::Original => SolverSet {
                method: "rkf56",
                controller: Controller::Halving,
                propagate: Propagate::Lower,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn serde_name<C: Choice + Serialize>(c: C) -> String {
        serde_json::to_value(c)
            .unwrap()
            .as_str()
            .unwrap()
            .to_string()
    }

    fn round_trips<
        C: Choice + Serialize + for<'de> Deserialize<'de> + PartialEq + std::fmt::Debug,
    >() {
        for &c in C::ALL {
            assert_eq!(serde_name(c), c.name(), "{}", C::FIELD);
            let back: C = serde_json::from_value(serde_json::json!(c.name())).unwrap();
            assert_eq!(back, c);
            assert_eq!(C::parse(c.name()).unwrap(), c);
        }
    }

    #[test]
    fn every_name_is_serdes_name_and_parses_back() {
        round_trips::<Preset>();
        round_trips::<ScoopGeometry>();
        round_trips::<DetachedScoop>();
        round_trips::<Newtonian>();
        round_trips::<SideFaces>();
        round_trips::<Pulse>();
        round_trips::<UndersideChoking>();
        round_trips::<AttachedCorner>();
        round_trips::<ScoopLoading>();
        round_trips::<ReferencePressure>();
        round_trips::<PulseBase>();
        round_trips::<Attitude>();
        round_trips::<Interaction>();
        round_trips::<Pivot>();
        round_trips::<Contact>();
        round_trips::<Controller>();
        round_trips::<Propagate>();
        round_trips::<Discard>();
        assert_eq!(all_choices().len(), 18);
    }

    #[test]
    fn a_wrong_name_lists_the_valid_ones() {
        match Newtonian::parse("curved") {
            Err(SimError::InvalidField {
                field,
                value,
                expected,
            }) => {
                assert_eq!(field, "models.newtonian");
                assert_eq!(value, "\"curved\"");
                assert_eq!(expected, "one of \"modified\", \"straight\"");
            }
            other => panic!("{other:?}"),
        }
    }
}
