//! Free-flight loads (model.md §6.5): Newtonian impact pressure on every face
//! of the petal, shadowed faces at p∞ (paper §2.2 and §3.2).

use nalgebra::Vector3;

use super::newtonian::{
    arc_holds_across, validate_band, validate_side_face, Azimuths, NewtonianFlow, NewtonianModel,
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
    /// petal (body axes, m/s); on the pieces of `held` (a token of
    /// [`branch`](Self::branch)) continued past their switches where given
    /// (model.md §3.9).
    pub fn load(
        &self,
        model: NewtonianModel,
        density: f64,
        wind: &Vector3<f64>,
        held: Option<u64>,
    ) -> Result<Load, AeroError> {
        let flow = NewtonianFlow::new(model, density, *wind)?;
        let az = &self.azimuths;
        let held = held.filter(|&token| token != u64::MAX);
        let arc = |i: usize| held.map(|token| self.arc_piece(token, i));
        let mut load = flow.strip_on(&self.base, az, arc(0));
        for (i, strip) in self.scoop.iter().enumerate() {
            load += flow.strip_on(strip, az, arc(1 + i));
        }
        let n = self.scoop.len();
        load += flow.band_on(&self.outer, az, arc(1 + n));
        load += flow.band_on(&self.underside, az, arc(2 + n));
        let planes = held.map(|token| self.planes(token));
        load += flow.side_faces_on(&self.side_faces, az, planes);
        Ok(load)
    }

    /// Whether a held load continues smoothly from branch `from` across the
    /// switch to `to` (model.md §3.9): every arc whose held piece is bounded
    /// by roots of V·n̂ must still have them; the side planes always
    /// continue. A state the load refused (`u64::MAX`) holds nothing.
    pub fn holds_across(&self, from: u64, to: u64) -> bool {
        if from == u64::MAX || to == u64::MAX {
            return false;
        }
        (0..self.arc_count())
            .all(|i| arc_holds_across(self.arc_piece(from, i), self.arc_piece(to, i)))
    }

    /// The strips and bands a token names: the base, the scoop segments,
    /// the outer and underside bands, in this order.
    fn arc_count(&self) -> usize {
        self.scoop.len() + 3
    }

    /// Arc `i`'s piece in a token of [`branch`](Self::branch): one base-16
    /// digit per arc, then (with side faces) the planes' two bits.
    fn arc_piece(&self, token: u64, i: usize) -> u64 {
        let code = if self.side_faces.is_empty() {
            token
        } else {
            token >> 2
        };
        let shift = 4 * (self.arc_count() - 1 - i);
        code.checked_shr(shift as u32).unwrap_or(0) & 15
    }

    /// The side planes' bits in a token of [`branch`](Self::branch).
    fn planes(&self, token: u64) -> u64 {
        if self.side_faces.is_empty() {
            0
        } else {
            token & 3
        }
    }
}
