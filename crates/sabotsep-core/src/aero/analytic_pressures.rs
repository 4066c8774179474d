//! The paper's analytical-model pressures as an interaction-region variant
//! (model.md §10.1; paper §4, eqs. 44–45): the whole front scoop at the pitot
//! pressure P0, a sonic corner and a Prandtl–Meyer turn of π − θf onto the
//! underside, where P2 acts uniformly on the underside and the side faces.
//! No oblique shocks, no pulse, no choking, no dependence on the pose.
//!
//! Pressures are gauge (p − p∞), like the paper's interaction model in this
//! crate (model.md §6.4): the outer cylinder and the base are at p∞.

use nalgebra::Vector3;

use super::branch::{HeldPieces, LoadBranch};
use super::flow::FlowState;
use super::interaction::{
    side_face_load, InteractionLoad, InteractionModel, InteractionPose, InteractionSurfaces,
    ScoopFlow,
};
use super::scoop::RadialPressure;
use super::underside::{base_level, ExpansionLimit, UndersidePressure, UndersideRegime};
use super::{AeroError, Load};

/// The two constant pressures of paper §4, absolute and gauge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticPressures {
    /// Pitot pressure P0 on the scoop (eq. 44), absolute, Pa.
    pub p0: f64,
    /// Underside Mach number M2 after the corner expansion (ν(M2) = π − θf).
    pub mach2: f64,
    /// Underside and side-face pressure P2 (eq. 45), absolute, Pa.
    pub p2: f64,
    /// Whether the expansion limit cut the corner turning short.
    pub capped: bool,
    /// The reference pressure the loads are taken against (p∞), Pa.
    pub p_ref: f64,
}

/// The pieces of the analytical model's load, each about O in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticLoads {
    pub scoop: Load,
    pub underside: Load,
    pub side_faces: Load,
}

impl AnalyticLoads {
    pub fn total(&self) -> Load {
        self.scoop + self.underside + self.side_faces
    }
}

impl AnalyticPressures {
    /// P0 from the freestream, P2 by the turn round the innermost segment's
    /// corner (π − θf), capped as the interaction model caps it (model.md §6.3.1).
    pub fn new(
        flow: &FlowState,
        theta_f_inner: f64,
        limit: ExpansionLimit,
    ) -> Result<Self, AeroError> {
        let base = base_level(flow.pitot, theta_f_inner, flow.free.gamma, flow.mach, limit)?;
        Ok(Self {
            p0: flow.pitot,
            mach2: base.mach,
            p2: base.pressure,
            capped: base.capped,
            p_ref: flow.free.pressure,
        })
    }

    /// The loads of the constant pressures about O (model.md §10.2): P0 − p∞
    /// on every scoop segment (closed form of §6.1), P2 − p∞ on the underside
    /// band r = R1 and on both sides of each side face.
    pub fn loads(&self, surfaces: &InteractionSurfaces) -> Result<AnalyticLoads, AeroError> {
        let p_scoop = RadialPressure::constant(self.p0 - self.p_ref)?;
        let mut scoop_load = Load::ZERO;
        for strip in &surfaces.scoop {
            scoop_load += strip.load(&p_scoop);
        }
        let g2 = self.p2 - self.p_ref;
        let length = surfaces.underside_length;
        // −∫(P2 − p∞)(−ρ̂) dA over r = R1, z ∈ [−L_u, 0] (model.md §6.4.2).
        let k = surfaces.band_width * g2;
        let underside = Load {
            force: Vector3::new(0.0, k * length, 0.0),
            moment: Vector3::new(0.5 * k * length * length, 0.0, 0.0),
        };
        let uniform = UndersidePressure::Uniform { pressure: self.p2 };
        Ok(AnalyticLoads {
            scoop: scoop_load,
            underside,
            side_faces: side_face_load(&uniform, self.p_ref, 1.0, surfaces, None),
        })
    }
}

/// The interaction-region model a simulation runs: the paper's code
/// (model.md §6.4), or, when `analytic` is set, the analytical model's
/// constant pressures (§10.1) in its place. Derefs to the paper's model, so
/// code that reads its configured pieces keeps working whichever is selected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteractionVariant {
    /// The paper's code as the case configures it (always built).
    pub paper: InteractionModel,
    /// The analytical model's pressures, used instead when present.
    pub analytic: Option<AnalyticPressures>,
}

impl std::ops::Deref for InteractionVariant {
    type Target = InteractionModel;
    fn deref(&self) -> &InteractionModel {
        &self.paper
    }
}

impl InteractionVariant {
    /// The interaction load about O, whichever model is selected, with the
    /// paper model's pieces `held` kept (model.md §3.9; `None`: the pose's
    /// own); the analytical pressures have none.
    pub fn load(
        &self,
        surfaces: &InteractionSurfaces,
        flow: &FlowState,
        pose: &InteractionPose,
        held: Option<&HeldPieces>,
    ) -> Result<InteractionLoad, AeroError> {
        let Some(a) = &self.analytic else {
            return self.paper.load(surfaces, flow, pose, held);
        };
        let loads = a.loads(surfaces)?;
        Ok(InteractionLoad {
            load: loads.total(),
            scoop_flow: ScoopFlow::Stagnation,
            underside_regime: UndersideRegime::Supersonic,
            underside: loads.underside,
            branch: ANALYTIC_BRANCH,
        })
    }

    /// The branch `load` returns at the pose, without its integrals.
    pub fn branch(
        &self,
        surfaces: &InteractionSurfaces,
        flow: &FlowState,
        pose: &InteractionPose,
    ) -> Result<LoadBranch, AeroError> {
        match &self.analytic {
            None => self.paper.branch(surfaces, flow, pose),
            Some(_) => Ok(ANALYTIC_BRANCH),
        }
    }
}

/// Smooth in the pose: the analytical pressures have no switch.
const ANALYTIC_BRANCH: LoadBranch = LoadBranch {
    scoop: ScoopFlow::Stagnation,
    outer_compressed: false,
    underside: UndersideRegime::Supersonic,
    pulse_pieces: None,
    corner_closed: false,
    aft_closed: false,
    leeward: None,
};
