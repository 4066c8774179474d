//! The three sabots of the paper's Tables 2–4 as SI `PetalSpec`s.
//!
//! Paper units: ft, slug, slug·ft², degrees. The underside and outer lengths
//! of HVP_015 and HVP_016 are not in the paper: they were inferred from the
//! side-face centroids and the base angle. HVP_016's outer length is set to
//! 0.40113 ft (inferred 0.401) so that the base cone closes the profile
//! (model.md §5.2).
#![allow(dead_code)]

use sabotsep_core::geometry::{PetalSpec, SideFaceSpec};

pub const FT: f64 = 0.3048;
pub const SLUG: f64 = 14.593_902_94;
pub const SLUG_FT2: f64 = 1.355_817_948_331_4;

/// Paper data of one sabot in paper units.
struct Table {
    theta_f_deg: &'static [f64],
    radii_ft: &'static [f64],
    theta_b_deg: f64,
    underside_ft: f64,
    outer_ft: f64,
    em_slug: f64,
    ebar_ft: f64,
    zbar_ft: f64,
    inertia_slug_ft2: [f64; 4],
    xoff_ft: f64,
    zsep_ft: f64,
    /// (A ft², X ft, Y ft)
    faces: [[f64; 3]; 5],
}

fn spec(t: Table) -> PetalSpec {
    let [ixx, iyy, izz, iyz] = t.inertia_slug_ft2.map(|v| v * SLUG_FT2);
    PetalSpec {
        count: Some(4),
        half_angle: Some(45f64.to_radians()),
        scoop_angles: t.theta_f_deg.iter().map(|d| d.to_radians()).collect(),
        scoop_radii: t.radii_ft.iter().map(|r| r * FT).collect(),
        base_angle: t.theta_b_deg.to_radians(),
        underside_length: t.underside_ft * FT,
        outer_length: t.outer_ft * FT,
        mass: Some(t.em_slug * SLUG),
        cg_radius: Some(t.ebar_ft * FT),
        cg_axial: Some(-t.zbar_ft * FT),
        ixx: Some(ixx),
        iyy: Some(iyy),
        izz: Some(izz),
        iyz: Some(iyz),
        pivot_offset: t.xoff_ft * FT,
        zsep: t.zsep_ft * FT,
        side_faces: t
            .faces
            .iter()
            .map(|[a, x, y]| SideFaceSpec {
                area: a * FT * FT,
                axial: x * FT,
                radial: y * FT,
            })
            .collect(),
        profile: None,
        density: None,
        mass_properties: "given".to_string(),
    }
}

/// Table 2.
pub fn hvp_009() -> PetalSpec {
    spec(Table {
        theta_f_deg: &[90.0, 160.0],
        radii_ft: &[0.009875, 0.028267, 0.057083],
        theta_b_deg: 137.0,
        underside_ft: 0.3125,
        outer_ft: 0.34167,
        em_slug: 0.003125,
        ebar_ft: 0.0353,
        zbar_ft: 0.190992,
        inertia_slug_ft2: [3.877387e-5, 3.928597e-5, 1.417677e-6, 8.879214e-7],
        xoff_ft: 0.083875,
        zsep_ft: 0.108333,
        faces: [
            [0.0029034, 0.0065799, 0.0420632],
            [0.0011944, -0.0475498, 0.0249896],
            [0.0014009, -0.1061320, 0.0268358],
            [0.0015603, -0.1687210, 0.0301209],
            [0.0039566, -0.2426124, 0.0358399],
        ],
    })
}

/// Table 3 (lengths inferred).
pub fn hvp_015() -> PetalSpec {
    spec(Table {
        theta_f_deg: &[90.0, 160.0],
        radii_ft: &[0.00988, 0.02827, 0.05708],
        theta_b_deg: 131.0,
        underside_ft: 0.3103,
        outer_ft: 0.3485,
        em_slug: 0.0034,
        ebar_ft: 0.0359,
        zbar_ft: 0.18570,
        inertia_slug_ft2: [4.4202127e-5, 4.261402e-5, 1.567513e-6, 7.822864e-7],
        xoff_ft: 0.0793,
        zsep_ft: 0.10833,
        faces: [
            [0.0031140, 0.0040216, 0.0415954],
            [0.0011181, -0.0500422, 0.0254548],
            [0.0014265, -0.1049998, 0.0273330],
            [0.0013050, -0.1161451, 0.0304434],
            [0.0047971, -0.2390058, 0.0365371],
        ],
    })
}

/// Table 4 (lengths inferred; outer length adjusted to close the profile).
pub fn hvp_016() -> PetalSpec {
    spec(Table {
        theta_f_deg: &[10.0, 90.0, 160.0],
        radii_ft: &[0.01420, 0.02105, 0.03092, 0.05567],
        theta_b_deg: 154.0,
        underside_ft: 0.457,
        outer_ft: 0.40113,
        em_slug: 0.00427,
        ebar_ft: 0.03420,
        zbar_ft: 0.23173,
        inertia_slug_ft2: [6.41473e-5, 6.472449e-5, 1.959655e-6, 1.016722e-6],
        xoff_ft: 0.01572,
        zsep_ft: 0.21491,
        faces: [
            [0.0032944, -0.0382089, 0.0384661],
            [0.0028290, -0.0128333, 0.0245161],
            [0.0040538, -0.2237487, 0.0310484],
            [0.0041887, -0.3100515, 0.0359374],
            [0.0021168, -0.3927413, 0.0224234],
        ],
    })
}

pub fn paper_sabots() -> [(&'static str, PetalSpec); 3] {
    [
        ("HVP_009", hvp_009()),
        ("HVP_015", hvp_015()),
        ("HVP_016", hvp_016()),
    ]
}
