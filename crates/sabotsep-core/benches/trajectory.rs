//! One full hvp_009 trajectory (symmetric discard, modified preset, the
//! default integrator; the default and the literal scoop loading),
//! and the cost of its pieces: one stage evaluation of the petal's
//! right-hand side, and each model's loads (model.md §6–§7).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3};
use sabotsep_core::dynamics::state::BodyState;
use sabotsep_core::integrate::OdeSystem;
use sabotsep_core::sim::symmetric::{solve_plain, FreePhase};
use sabotsep_core::sim::{petal, simulate, Problem, ProblemSpec, Regime};
use std::hint::black_box;

/// The resolved built-in case hvp_009 as the case layer hands it over.
const HVP_009: &str = include_str!("../tests/data/hvp_009.json");

fn problem() -> Problem {
    problem_with(&[])
}

/// hvp_009 with these `[models]` choices written out.
fn problem_with(models: &[(&str, &str)]) -> Problem {
    let mut v: serde_json::Value = serde_json::from_str(HVP_009).expect("valid problem JSON");
    for &(name, value) in models {
        v["models"][name] = value.into();
    }
    let spec: ProblemSpec = serde_json::from_value(v).expect("valid problem JSON");
    Problem::from_spec(&spec).expect("valid problem")
}

fn pitched_state(p: &Problem) -> BodyState {
    BodyState {
        position: p.geometry.cg + Vector3::new(0.0, 0.005, 0.0),
        velocity: Vector3::new(0.0, 5.0, -1.0),
        attitude: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -0.1),
        h_body: Vector3::new(-1e-4, 0.0, 0.0),
    }
}

fn bench(c: &mut Criterion) {
    let p = problem();
    c.bench_function("trajectory hvp_009 symmetric modified", |b| {
        b.iter(|| black_box(simulate(black_box(&p))))
    });
    // The literal scoop loading solves an oblique shock on the scoop at
    // every stage (model.md §6.4.1), which the default cavity loading does not.
    let literal = problem_with(&[("scoop_loading", "literal")]);
    c.bench_function(
        "trajectory hvp_009 symmetric modified, literal scoop",
        |b| b.iter(|| black_box(simulate(black_box(&literal)))),
    );
    // The ODE the SciPy comparison integrates (benchmarks/trajectory.py).
    let rkf78 = sabotsep_core::integrate::builtin("rkf78").expect("built-in tableau");
    c.bench_function(
        "phase: on the rod, interaction, no events, rkf78 1e-8",
        |b| {
            b.iter(|| {
                let sys = FreePhase::without_events(&p, Regime::Interaction, true);
                black_box(solve_plain(
                    sys,
                    &rkf78,
                    p.end_time,
                    1e-8,
                    1e-8,
                    p.options.h_max,
                ))
            })
        },
    );
    let s = pitched_state(&p);
    c.bench_function("loads: interaction + Newtonian", |b| {
        b.iter(|| black_box(petal::loads(&p, black_box(&s), None)))
    });
    for (name, regime, on_rod) in [
        ("stage: on the rod, interaction", Regime::Interaction, true),
        ("stage: free flight", Regime::FreeFlight, false),
    ] {
        let mut sys = FreePhase::new(&p, regime, on_rod);
        let mut y = vec![0.0; sys.dim()];
        s.pack(p.attitude, &mut y).unwrap();
        let mut dy = vec![0.0; sys.dim()];
        let mut t = 0.0;
        c.bench_function(name, |b| {
            b.iter(|| {
                // A new t each time defeats the load cache, as a new stage does.
                t += 1e-9;
                sys.rhs(t, black_box(&y), &mut dy).unwrap();
                black_box(&dy);
            })
        });
    }
}

criterion_group!(benches, bench);

fn pieces(c: &mut Criterion) {
    use sabotsep_core::aero::interaction::{scoop_pressures, DetachedShape, Pitch};
    use sabotsep_core::aero::underside::UndersideInputs;
    let p = problem();
    let wind = Vector3::new(0.0, 200.0, -2590.0);
    c.bench_function("piece: free-flight surfaces", |b| {
        b.iter(|| {
            black_box(
                p.free_surfaces
                    .load(p.newtonian, 0.6, black_box(&wind), None),
            )
        })
    });
    c.bench_function("piece: scoop pressures", |b| {
        b.iter(|| {
            black_box(scoop_pressures(
                &p.interaction_surfaces.scoop,
                &p.flow,
                black_box(&Pitch::new(0.05)),
                DetachedShape::Linear,
            ))
        })
    });
    let inp = UndersideInputs {
        freestream_mach: p.flow.mach,
        gamma: 1.4,
        scoop_stagnation_pressure: 3e6,
        theta_f_inner: p.scoop[0].theta,
        corner_height: 1e-3,
        pitch: Pitch::new(0.05),
        length: 0.095,
        inlet_gap: 1e-3,
        exit_gap: 1e-9,
    };
    // The paper's interaction model carries the underside model.
    let interaction = &p.interaction.paper;
    c.bench_function("piece: underside model", |b| {
        b.iter(|| black_box(interaction.underside.solve(black_box(&inp))))
    });
}

/// The integrator's own cost on the same schedule (rkf78, 23 steps of the
/// case's 0.1 ms maximum over 2.25 ms, 13 states) with a trivial f: what a
/// trajectory costs beyond its stage evaluations.
fn integrator_alone(c: &mut Criterion) {
    use sabotsep_core::integrate::{self, BlindGuard, Options, RhsError};
    struct Linear;
    impl OdeSystem for Linear {
        fn dim(&self) -> usize {
            13
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
            for (d, v) in dy.iter_mut().zip(y) {
                *d = 1e-3 * v;
            }
            Ok(())
        }
    }
    let tab = integrate::builtin("rkf78").expect("built-in tableau");
    let opts = Options {
        rtol: 1e-8,
        h_max: 1e-4,
        blind_guard: BlindGuard::Off,
        ..Options::default()
    };
    let y0 = vec![1.0; 13];
    c.bench_function("piece: integrator alone, rkf78, 23 steps", |b| {
        b.iter(|| {
            black_box(integrate::solve(
                &mut Linear,
                &tab,
                (0.0, 2.25e-3),
                &y0,
                &opts,
            ))
        })
    });
}

criterion_group!(piece_benches, pieces, integrator_alone);
criterion_main!(benches, piece_benches);
