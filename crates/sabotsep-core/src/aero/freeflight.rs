//! Free-flight loads (model.md §6.5): Newtonian impact pressure on every face
//! of the petal, shadowed faces at p∞ (paper §2.2 and §3.2).

use nalgebra::Vector3;

use super::newtonian::{
    validate_band, validate_side_face, Azimuths, NewtonianFlow, NewtonianModel,
};
use super::scoop::PreparedStrip;
use super::{AeroError, Load};
use crate::geometry::{ConicalStrip, CylinderBand, SideFace};

/// The faces a free-flying petal presents, in body axes about O, validated
/// and prepared once (model.md §6.5).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlightSurfaces {
    scoop: Vec<PreparedStrip>,
    base: PreparedStrip,
    outer: CylinderBand,
    underside: CylinderBand,
    /// The actual side faces (modified code) or the plain cylindrical
    /// petal's (original code).
    side_faces: Vec<SideFace>,
    azimuths: Azimuths,
}

impl FreeFlightSurfaces {
    pub fn new(
        scoop: &[ConicalStrip],
        base: &ConicalStrip,
        outer: &CylinderBand,
        underside: &CylinderBand,
        side_faces: &[SideFace],
        phi_o: f64,
    ) -> Result<Self, AeroError> {
        let prepare = |s: &ConicalStrip| PreparedStrip::new(s, phi_o);
        validate_band(outer)?;
        validate_band(underside)?;
        side_faces.iter().try_for_each(validate_side_face)?;
        Ok(Self {
            scoop: scoop.iter().map(prepare).collect::<Result<_, _>>()?,
            base: prepare(base)?,
            outer: *outer,
            underside: *underside,
            side_faces: side_faces.to_vec(),
            azimuths: Azimuths::new(phi_o)?,
        })
    }

    /// The shadowing piece the Newtonian load of `wind` is on (model.md §3.9).
    pub fn branch(
        &self,
        model: NewtonianModel,
        density: f64,
        wind: &Vector3<f64>,
    ) -> Result<u64, AeroError> {
        let flow = NewtonianFlow::new(model, density, *wind)?;
        let strips: Vec<&PreparedStrip> = std::iter::once(&self.base).chain(&self.scoop).collect();
        let bands = [&self.outer, &self.underside];
        Ok(flow.branch(&strips, &bands, &self.side_faces, &self.azimuths))
    }

    /// Newtonian load about O for the air moving at `wind` relative to the
    /// petal (body axes, m/s).
    pub fn load(
        &self,
        model: NewtonianModel,
        density: f64,
        wind: &Vector3<f64>,
    ) -> Result<Load, AeroError> {
        let flow = NewtonianFlow::new(model, density, *wind)?;
        let az = &self.azimuths;
        let mut load = flow.prepared_strip(&self.base, az);
        for strip in &self.scoop {
            load += flow.prepared_strip(strip, az);
        }
        load += flow.checked_band(&self.outer, az);
        load += flow.checked_band(&self.underside, az);
        load += flow.checked_side_faces(&self.side_faces, az);
        Ok(load)
    }
}
