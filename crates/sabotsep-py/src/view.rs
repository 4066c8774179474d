//! Binding for the viewer: the validated petal geometry the core uses, so
//! that the pictures are drawn from the same profile, cg and pivot.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sabotsep_core::geometry::{MassPropertiesSource, SideFacesSource, GIVEN_MASS_FIELDS};
use sabotsep_core::sim;

use crate::errors::problem_error;

/// The petal of a problem (the case layer's JSON, as every entry point takes
/// it), as the core validates it, in the body frame B about O: the
/// meridional profile [r, z] (counter-clockwise) and the front view's
/// outline [x, y]; each surface's ends; cg and aft pivot; the mass
/// properties and side faces the run uses, each with its source
/// ("given" or "computed").
#[pyfunction]
fn petal_outline<'py>(py: Python<'py>, problem_json: &str) -> PyResult<Bound<'py, PyDict>> {
    let g = sim::petal_geometry(problem_json).map_err(problem_error)?;
    let d = PyDict::new(py);
    d.set_item("profile", g.profile.vertices().to_vec())?;
    d.set_item("front", g.front_outline(FRONT_ARC_POINTS))?;
    d.set_item("half_angle", g.half_angle)?;
    d.set_item("count", g.count)?;
    d.set_item("cg", [g.cg.x, g.cg.y, g.cg.z])?;
    d.set_item("pivot", [g.pivot.x, g.pivot.y, g.pivot.z])?;
    let strip = |s: &sabotsep_core::geometry::ConicalStrip| [s.r0, s.z0, s.r1, s.z1()];
    d.set_item("scoop", g.scoop.iter().map(strip).collect::<Vec<_>>())?;
    d.set_item("base", strip(&g.base))?;
    d.set_item("underside", [g.underside.r, g.underside.z0, g.underside.z1])?;
    d.set_item("outer", [g.outer.r, g.outer.z0, g.outer.z1])?;
    let mp = &g.mass_properties;
    let mass = PyDict::new(py);
    let source = match g.mass_source {
        MassPropertiesSource::Given => "given",
        MassPropertiesSource::Computed => "computed",
    };
    mass.set_item("source", source)?;
    for (key, value) in [
        ("mass", mp.mass),
        ("cg_radius", g.cg.y),
        ("cg_axial", g.cg.z),
        ("ixx", mp.ixx),
        ("iyy", mp.iyy),
        ("izz", mp.izz),
        ("iyz", mp.iyz),
    ] {
        mass.set_item(key, value)?;
    }
    d.set_item("mass_properties", mass)?;
    let faces = g
        .side_faces
        .iter()
        .map(|f| {
            let face = PyDict::new(py);
            face.set_item("area", f.area)?;
            face.set_item("axial", f.z)?;
            face.set_item("radial", f.r)?;
            Ok(face)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("side_faces", faces)?;
    let source = match g.side_faces_source {
        SideFacesSource::Given => "given",
        SideFacesSource::Computed => "computed",
    };
    d.set_item("side_faces_source", source)?;
    Ok(d)
}

/// Points along each arc of the front view's outline.
const FRONT_ARC_POINTS: usize = 49;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(petal_outline, m)?)?;
    m.add("GIVEN_MASS_FIELDS", GIVEN_MASS_FIELDS.to_vec())?;
    Ok(())
}
