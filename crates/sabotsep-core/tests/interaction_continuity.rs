//! The interaction scoop model across the attached/detached boundary
//! (model.md §6.4.1): continuous on each side, with the documented jump where
//! the outer segment's shock detaches.

use proptest::prelude::*;
use sabotsep_core::aero::interaction::{
    deflection, scoop_pressures, DetachedShape, Pitch, ScoopFlow,
};
use sabotsep_core::aero::scoop::strip_load;
use sabotsep_core::aero::Load;
use sabotsep_core::sim::{Problem, ProblemSpec};

const HVP_009: &str = include_str!("data/hvp_009.json");

fn problem() -> Problem {
    let spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
    Problem::from_spec(&spec).unwrap()
}

fn scoop_load(p: &Problem, alpha: f64) -> (Load, ScoopFlow) {
    let scoop = &p.interaction_surfaces.scoop;
    let sp = scoop_pressures(scoop, &p.flow, &Pitch::new(alpha), DetachedShape::Linear).unwrap();
    let mut load = Load::ZERO;
    for (strip, law) in p.scoop.iter().zip(&sp.segments[..sp.count]) {
        load += strip_load(strip, p.geometry.half_angle, law).unwrap();
    }
    (load, sp.flow)
}

#[test]
fn continuous_on_each_side_with_a_jump_at_detachment() {
    let p = problem();
    let outer = p.scoop[p.scoop.len() - 1].theta;
    // The pitch at which the outer segment's deflection reaches δ_max:
    // δ = θ − α measured from the flow (model.md §6.4.1), θ > 90° here.
    let alpha_d = outer - (std::f64::consts::PI - p.flow.max_deflection());
    assert!((deflection(outer, alpha_d) - p.flow.max_deflection()).abs() < 1e-9);
    let eps = 1e-7;
    let (below, flow_below) = scoop_load(&p, alpha_d - eps);
    let (above, flow_above) = scoop_load(&p, alpha_d + eps);
    assert_eq!(flow_below, ScoopFlow::Attached);
    assert_eq!(flow_above, ScoopFlow::Detached);
    let scale = below.force.norm();
    let jump = (above.force - below.force).norm();
    // The documented jump: the strongest attached shock's pressure is not the
    // pitot pressure, so the load changes by a finite fraction.
    assert!(jump > 1e-3 * scale, "jump {jump} N against {scale} N");
    // Away from the boundary, a small change of pitch changes the load little
    // (Lipschitz-like: per radian, bounded by a few times the load).
    for (a, side) in [
        (alpha_d - 0.05, ScoopFlow::Attached),
        (alpha_d + 0.05, ScoopFlow::Detached),
    ] {
        let (l0, f0) = scoop_load(&p, a);
        let (l1, f1) = scoop_load(&p, a + eps);
        assert_eq!((f0, f1), (side, side));
        let rate = (l1.force - l0.force).norm() / eps;
        assert!(
            rate < 10.0 * l0.force.norm(),
            "{side:?}: dF/dα = {rate} N/rad"
        );
    }
}

proptest! {
    #[test]
    fn deflection_is_asin_of_sin(theta in -4.5f64..4.5, alpha in -1.5f64..1.5) {
        // asin(sin x) is the angle in [−π/2, π/2] with the sine of x (the
        // round trip itself is ill-conditioned near ±π/2, so test the property).
        let d = deflection(theta, alpha);
        prop_assert!(d.abs() <= std::f64::consts::FRAC_PI_2);
        prop_assert!((d.sin() - (theta - alpha).sin()).abs() < 1e-15);
    }
}

#[test]
fn a_poses_branch_without_the_load_is_the_loads_branch() {
    // The integrator's probes read `branch`; the steps read `load`'s. Over
    // pitches either side of α = 0, the leeward floor and detachment, gaps
    // open and closed, every reading of the scoop and the reference
    // pressure, and the analytical pressures, the two agree.
    use sabotsep_core::aero::interaction::InteractionPose;
    use sabotsep_core::models::{Interaction, ReferencePressure, ScoopLoading};
    let mut checked = 0;
    for scoop in [ScoopLoading::Literal, ScoopLoading::Cavity] {
        for reference in [ReferencePressure::Gauge, ReferencePressure::Absolute] {
            for interaction in [Interaction::Paper, Interaction::Analytic] {
                let mut spec: ProblemSpec = serde_json::from_str(HVP_009).unwrap();
                spec.models.scoop_loading = Some(scoop);
                spec.models.reference_pressure = Some(reference);
                spec.models.interaction = Some(interaction);
                let p = Problem::from_spec(&spec).unwrap();
                let mut tokens = std::collections::BTreeSet::new();
                for i in 0..=60 {
                    let alpha = -0.2 + 0.02 * f64::from(i);
                    for (corner_gap, aft_gap) in [(0.0, 0.0), (1e-4, 3e-4), (2e-3, 1e-3)] {
                        let pose = InteractionPose {
                            pitch: Pitch::new(alpha),
                            corner_gap,
                            aft_gap,
                        };
                        let s = &p.interaction_surfaces;
                        let load = p.interaction.load(s, &p.flow, &pose, None);
                        let branch = p.interaction.branch(s, &p.flow, &pose);
                        match (load, branch) {
                            (Ok(l), Ok(b)) => {
                                assert_eq!(l.branch, b, "{scoop:?} {reference:?} {alpha}");
                                tokens.insert(b.token());
                                checked += 1;
                            }
                            (Err(_), Err(_)) => {}
                            (l, b) => panic!("{alpha}: load {l:?}, branch {b:?}"),
                        }
                    }
                }
                // The sweep crosses switches (one branch for the analytical).
                let want = if interaction == Interaction::Analytic {
                    1
                } else {
                    4
                };
                assert!(tokens.len() >= want, "{scoop:?} {reference:?}: {tokens:?}");
            }
        }
    }
    assert!(checked > 1000);
}
