//! HVP_009 (paper Table 2, the Table 1 deck) as a core problem, converted to
//! SI here by hand so the analytic tests do not depend on the case layer.

#![allow(dead_code)]

use sabotsep_core::sim::{Problem, ProblemSpec};
use serde_json::json;

const FT: f64 = 0.3048;
const SLUG: f64 = 14.593_902_937;
const SLUG_FT2: f64 = SLUG * FT * FT;
const TORR: f64 = 101_325.0 / 760.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// HVP_009 with the given interaction model ("paper" or "analytic").
/// The HVP_009 problem as the case layer's JSON.
pub fn hvp_009_json(interaction: &str) -> serde_json::Value {
    let faces = [
        (0.0029034, 0.0065799, 0.0420632),
        (0.0011944, -0.0475498, 0.0249896),
        (0.0014009, -0.1061320, 0.0268358),
        (0.0015603, -0.1687210, 0.0301209),
        (0.0039566, -0.2426124, 0.0358399),
    ]
    .iter()
    .map(|&(a, x, y)| json!({"area": a * FT * FT, "axial": x * FT, "radial": y * FT}))
    .collect::<Vec<_>>();
    let v = json!({
        "name": "hvp_009",
        "projectile": {"velocity": 8530.1 * FT, "rod_radius": 0.009875 * FT},
        "freestream": {
            "pressure": 380.0 * TORR,
            "density": 1.18305e-3 * SLUG / (FT * FT * FT),
            "gamma": 1.4,
            "speed_of_sound": 1120.0 * FT
        },
        "petal": {
            "count": 4, "half_angle": 45.0 * DEG,
            "scoop_angles": [90.0 * DEG, 160.0 * DEG],
            "scoop_radii": [0.009875 * FT, 0.028267 * FT, 0.057083 * FT],
            "base_angle": 137.0 * DEG,
            "underside_length": 0.3125 * FT, "outer_length": 0.34167 * FT,
            "mass": 3.125173e-3 * SLUG,
            "cg_radius": 0.0353 * FT, "cg_axial": -0.121508 * FT,
            "ixx": 3.877387e-5 * SLUG_FT2, "iyy": 3.928597e-5 * SLUG_FT2,
            "izz": 1.417677e-6 * SLUG_FT2, "iyz": 8.879214e-7 * SLUG_FT2,
            "pivot_offset": 0.083875 * FT, "zsep": 0.108333 * FT,
            "side_faces": faces, "profile": null, "density": null,
            "mass_properties": "given"
        },
        "initial": {"pitch_rate": 0.0, "spin": 0.0},
        "solver": {
            "method": "rkf78", "controller": "standard", "propagate": "lower",
            "rtol": 1e-10, "atol": 1e-12, "first_step": 1e-7, "max_step": 1e-4,
            "output_interval": 1e-5, "end_time": 2.25e-3, "max_steps": 100000
        },
        "models": {
            "scoop_geometry": "segments", "detached_scoop": "linear",
            "newtonian": "modified", "side_faces": "actual", "pulse": "zukoski",
            "pulse_factor": 1.0, "underside_factor": 1.0, "attitude": "quaternion",
            "interaction": interaction,
            // The readings these tests were derived for (model.md §10.5: a
            // frictionless aft contact; §14: the literal, gauge reading).
            "contact": "frictionless", "attached_corner": "sonic_pitot",
            "scoop_loading": "literal", "reference_pressure": "gauge",
            "pulse_base": "corner"
        },
        "simulation": {"discard": "symmetric"}
    });
    v
}

pub fn hvp_009_spec(interaction: &str) -> ProblemSpec {
    serde_json::from_value(hvp_009_json(interaction)).expect("the HVP_009 spec deserialises")
}

pub fn hvp_009(interaction: &str) -> Problem {
    Problem::from_spec(&hvp_009_spec(interaction)).expect("HVP_009 validates")
}
