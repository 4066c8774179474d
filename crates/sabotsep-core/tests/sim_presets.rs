//! The presets (model.md §7.1): a problem that names only its preset runs
//! exactly as one that writes every choice out, with the paper's two codes
//! written here independently of `models.rs`; explicit choices win over the
//! preset; changing the preset changes every choice left unset.

use sabotsep_core::models::{Controller, Newtonian, Preset, ScoopGeometry};
use sabotsep_core::sim::{simulate, Problem, ProblemSpec, Trajectory};
use serde_json::{json, Value};

const HVP_009: &str = include_str!("data/hvp_009.json");

/// The paper's two codes as the case layer used to write them out in full
/// (paper §5; the reading notes' table of the two codes).
fn written_out(preset: &str) -> (Value, Value) {
    let models = match preset {
        "modified" => json!({
            "scoop_geometry": "segments", "detached_scoop": "linear",
            "newtonian": "modified", "side_faces": "actual", "pulse": "zukoski",
            "pulse_factor": 1.0, "underside_factor": 1.0, "underside_choking": "never",
            "interaction": "paper", "pivot": "aft_end",
        }),
        _ => json!({
            "scoop_geometry": "single_cone", "detached_scoop": "parabolic",
            "newtonian": "straight", "side_faces": "cylinder", "pulse": "zukoski",
            "pulse_factor": 1.0, "underside_factor": 1.0, "underside_choking": "never",
            "interaction": "paper", "pivot": "aft_end",
        }),
    };
    let solver = match preset {
        "modified" => json!({"method": "dop853", "controller": "standard", "propagate": "higher"}),
        _ => json!({"method": "rkf56", "controller": "halving", "propagate": "lower"}),
    };
    (models, solver)
}

fn problem(models: Value, solver: Option<Value>) -> Problem {
    let mut v: Value = serde_json::from_str(HVP_009).unwrap();
    v["models"] = models;
    let fixture_solver = v["solver"].as_object_mut().unwrap();
    fixture_solver.remove("method");
    fixture_solver.remove("controller");
    for (k, x) in solver.iter().flat_map(|s| s.as_object().unwrap()) {
        v["solver"][k] = x.clone();
    }
    Problem::from_json(&v.to_string()).expect("a valid problem")
}

fn run(p: &Problem) -> Trajectory {
    let out = simulate(p);
    assert!(out.error.is_none(), "{:?}", out.error);
    out.trajectory
}

#[test]
fn a_preset_alone_runs_as_its_choices_written_out() {
    for preset in ["modified", "original"] {
        let (models, solver) = written_out(preset);
        let by_preset = run(&problem(json!({ "preset": preset }), None));
        // Written out over the *other* preset: every choice explicit.
        let other = if preset == "modified" {
            "original"
        } else {
            "modified"
        };
        let mut explicit = models.clone();
        explicit["preset"] = other.into();
        let by_choices = run(&problem(explicit, Some(solver)));
        assert_eq!(by_preset.n_steps, by_choices.n_steps, "{preset}");
        for col in ["t_s", "r_m", "dr_m", "alpha_deg", "vr_m_s"] {
            assert_eq!(
                by_preset.column(col).unwrap(),
                by_choices.column(col).unwrap(),
                "{preset}: {col}"
            );
        }
    }
}

#[test]
fn explicit_choices_win_and_the_rest_follow_the_preset() {
    let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    spec.models = Default::default();
    spec.models.preset = Preset::Original;
    spec.models.newtonian = Some(Newtonian::Modified);
    spec.solver.method = None;
    spec.solver.controller = None;
    let c = spec.choices();
    assert_eq!(c.models.newtonian, Newtonian::Modified);
    assert_eq!(c.models.scoop_geometry, ScoopGeometry::SingleCone);
    assert_eq!(
        (c.method.as_str(), c.controller),
        ("rkf56", Controller::Halving)
    );
    spec.models.preset = Preset::Modified;
    let c = spec.choices();
    assert_eq!(c.models.scoop_geometry, ScoopGeometry::Segments);
    assert_eq!(
        (c.method.as_str(), c.controller),
        ("dop853", Controller::Standard)
    );
}
