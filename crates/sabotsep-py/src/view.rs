//! Binding for the viewer: the validated petal geometry the core uses, so
//! that the pictures are drawn from the same profile, cg and pivot.

use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sabotsep_core::geometry::{
    MassPropertiesSource, PetalGeometry, PetalSpec, SideFaceSpec, SideFacesSource,
    GIVEN_MASS_FIELDS,
};

fn field<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    let value = d
        .get_item(key)?
        .ok_or_else(|| PyKeyError::new_err(format!("petal: missing field {key:?}")))?;
    value.extract::<T>().map_err(|e| {
        let e: PyErr = e.into();
        PyValueError::new_err(format!("petal.{key}: {e}"))
    })
}

fn side_face(d: &Bound<'_, PyDict>) -> PyResult<SideFaceSpec> {
    Ok(SideFaceSpec {
        area: field(d, "area")?,
        axial: field(d, "axial")?,
        radial: field(d, "radial")?,
    })
}

fn petal_spec(d: &Bound<'_, PyDict>) -> PyResult<PetalSpec> {
    let faces: Vec<Bound<'_, PyDict>> = field(d, "side_faces")?;
    Ok(PetalSpec {
        count: field(d, "count")?,
        half_angle: field(d, "half_angle")?,
        scoop_angles: field(d, "scoop_angles")?,
        scoop_radii: field(d, "scoop_radii")?,
        base_angle: field(d, "base_angle")?,
        underside_length: field(d, "underside_length")?,
        outer_length: field(d, "outer_length")?,
        mass: field(d, "mass")?,
        cg_radius: field(d, "cg_radius")?,
        cg_axial: field(d, "cg_axial")?,
        ixx: field(d, "ixx")?,
        iyy: field(d, "iyy")?,
        izz: field(d, "izz")?,
        iyz: field(d, "iyz")?,
        pivot_offset: field(d, "pivot_offset")?,
        zsep: field(d, "zsep")?,
        side_faces: faces.iter().map(side_face).collect::<PyResult<_>>()?,
        profile: field(d, "profile")?,
        density: field(d, "density")?,
        mass_properties: field(d, "mass_properties")?,
    })
}

/// The petal of a problem's `petal` section (SI, as `Case.core_dict()` gives
/// it), as the core validates it, in the body frame B about O: the
/// meridional profile [r, z] (counter-clockwise) and the front view's
/// outline [x, y]; each surface's ends; cg and aft pivot; the mass
/// properties and side faces the run uses, each with its source
/// ("given" or "computed").
#[pyfunction]
fn petal_outline<'py>(py: Python<'py>, petal: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    let spec = petal_spec(petal)?;
    let g = PetalGeometry::new(&spec).map_err(|e| PyValueError::new_err(e.to_string()))?;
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
