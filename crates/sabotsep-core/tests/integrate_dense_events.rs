//! Dense output and event location against closed forms (model.md §3.5).

mod common_problems;

use common_problems::{
    kepler_exact, kepler_pericentre, max_diff, Ball, Exponential, Kepler, Oscillator,
};
use sabotsep_core::integrate::{
    builtin, solve, Atol, Direction, EventSpec, Options, Propagate, Status,
};

fn tight(tol: f64) -> Options {
    Options {
        rtol: tol,
        atol: Atol::Scalar(tol),
        ..Options::default()
    }
}

#[test]
fn dense_output_matches_exact_solution_and_converges() {
    // y' = y: the interpolant between steps against e^t; its error shrinks
    // like h^4 (cubic Hermite) as the tolerance tightens.
    let tab = builtin("rkf45").unwrap();
    let t_eval: Vec<f64> = (0..=200).map(|i| i as f64 * 0.01).collect();
    let mut errs = Vec::new();
    let mut steps = Vec::new();
    for tol in [1e-6, 1e-9] {
        let opts = Options {
            t_eval: Some(t_eval.clone()),
            ..tight(tol)
        };
        let sol = solve(&mut Exponential::new(1.0), &tab, (0.0, 2.0), &[1.0], &opts).unwrap();
        assert_eq!(sol.t, t_eval);
        assert_eq!(sol.y.len(), t_eval.len());
        let err = sol
            .t
            .iter()
            .zip(&sol.y)
            .map(|(t, y)| (y - t.exp()).abs() / t.exp())
            .fold(0.0, f64::max);
        errs.push(err);
        steps.push(sol.n_steps as f64);
    }
    println!("dense errors {errs:?} with steps {steps:?}");
    assert!(errs[0] < 5e-5, "dense error {:e}", errs[0]);
    // observed interpolation order from the two runs (h ∝ 1/steps)
    let order = (errs[0] / errs[1]).ln() / (steps[1] / steps[0]).ln();
    assert!(
        order > 3.5,
        "dense-output order {order:.2}, errors {errs:?}, steps {steps:?}"
    );
}

#[test]
fn dense_output_on_kepler_stays_on_the_energy_surface() {
    let tab = builtin("dopri54").unwrap();
    let y0 = [0.4, 0.0, 0.0, 2.0];
    let t_eval: Vec<f64> = (0..=500).map(|i| i as f64 * 0.01).collect();
    let opts = Options {
        t_eval: Some(t_eval),
        ..tight(1e-10)
    };
    let sol = solve(&mut Kepler, &tab, (0.0, 5.0), &y0, &opts).unwrap();
    for i in 0..sol.t.len() {
        let (h, _) = common_problems::kepler_invariants(sol.y_at(i));
        assert!((h + 0.5).abs() < 1e-5, "t = {}: H = {h}", sol.t[i]);
    }
}

#[test]
fn level_crossing_of_exponential_is_located() {
    // y' = y, y(0) = 1 crosses 10 at t = ln 10
    let tab = builtin("rkf78").unwrap();
    let mut sys = Exponential::with_level(1.0, 10.0, Direction::Rising, false);
    let sol = solve(&mut sys, &tab, (0.0, 3.0), &[1.0], &tight(1e-12)).unwrap();
    assert_eq!(sol.events.len(), 1);
    let hit = &sol.events[0];
    assert_eq!(hit.index, 0);
    assert!((hit.t - 10f64.ln()).abs() < 1e-6, "t = {}", hit.t);
    assert!((hit.y[0] - 10.0).abs() < 1e-5);
    assert_eq!(sol.status, Status::Finished);
    assert_eq!(*sol.t.last().unwrap(), 3.0);
}

#[test]
fn terminal_event_stops_the_ball_at_the_ground() {
    // h(t) = v0 t − g t²/2 hits 0 at t = 2 v0 / g
    let v0 = 12.0;
    let t_hit = 2.0 * v0 / Ball::G;
    for name in ["rkf45", "rkf78", "dopri54"] {
        let tab = builtin(name).unwrap();
        let sol = solve(
            &mut Ball::new(true),
            &tab,
            (0.0, 10.0),
            &[0.0, v0],
            &tight(1e-9),
        )
        .unwrap();
        assert_eq!(sol.status, Status::Terminated { event: 0 }, "{name}");
        let t_end = *sol.t.last().unwrap();
        // the ball's trajectory is a polynomial of degree 2: dense output exact
        assert!((t_end - t_hit).abs() < 1e-10, "{name}: {t_end} vs {t_hit}");
        assert!((sol.events[0].t - t_hit).abs() < 1e-10);
        assert!(sol.y_last().unwrap()[0].abs() < 1e-9);
        assert!(sol.t.iter().all(|&t| t <= t_hit + 1e-10));
    }
}

#[test]
fn restart_from_event_state_does_not_refire() {
    let v0 = 12.0;
    let tab = builtin("rkf45").unwrap();
    let opts = tight(1e-9);
    let first = solve(&mut Ball::new(true), &tab, (0.0, 10.0), &[0.0, v0], &opts).unwrap();
    let t1 = *first.t.last().unwrap();
    // bounce: reverse the velocity and continue
    let y = first.y_last().unwrap();
    let y_bounce = [y[0], -y[1]];
    let second = solve(&mut Ball::new(true), &tab, (t1, 10.0), &y_bounce, &opts).unwrap();
    assert_eq!(second.status, Status::Terminated { event: 0 });
    let t2 = *second.t.last().unwrap();
    assert!(
        (t2 - 2.0 * t1).abs() < 1e-8,
        "second landing at {t2}, expected {}",
        2.0 * t1
    );
}

#[test]
fn direction_is_honoured() {
    // x = cos t: zeros at π/2 (falling), 3π/2 (rising), 5π/2 (falling)
    let pi = std::f64::consts::PI;
    let specs = vec![
        EventSpec {
            name: "rising",
            direction: Direction::Rising,
            terminal: false,
        },
        EventSpec {
            name: "falling",
            direction: Direction::Falling,
            terminal: false,
        },
        EventSpec {
            name: "both",
            direction: Direction::Both,
            terminal: false,
        },
    ];
    let mut sys = Oscillator { omega: 1.0, specs };
    let tab = builtin("rkf78").unwrap();
    let sol = solve(&mut sys, &tab, (0.0, 8.0), &[1.0, 0.0], &tight(1e-12)).unwrap();
    let times = |idx: usize| -> Vec<f64> {
        sol.events
            .iter()
            .filter(|e| e.index == idx)
            .map(|e| e.t)
            .collect()
    };
    let (rising, falling, both) = (times(0), times(1), times(2));
    assert_eq!(rising.len(), 1);
    assert_eq!(falling.len(), 2);
    assert_eq!(both.len(), 3);
    assert!((rising[0] - 1.5 * pi).abs() < 1e-7);
    assert!((falling[0] - 0.5 * pi).abs() < 1e-7 && (falling[1] - 2.5 * pi).abs() < 1e-7);
    // reported in time order
    assert!(sol.events.windows(2).all(|w| w[0].t <= w[1].t));
}

#[test]
fn first_terminal_event_wins_and_later_ones_are_dropped() {
    let specs = vec![
        EventSpec {
            name: "late",
            direction: Direction::Both,
            terminal: true,
        },
        EventSpec {
            name: "early",
            direction: Direction::Both,
            terminal: true,
        },
    ];
    // both are x = cos t; give the solver one huge step so both fall in it
    struct Two(Oscillator);
    impl sabotsep_core::integrate::OdeSystem for Two {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(
            &mut self,
            t: f64,
            y: &[f64],
            f: &mut [f64],
        ) -> Result<(), sabotsep_core::integrate::RhsError> {
            self.0.rhs(t, y, f)
        }
        fn event_specs(&self) -> &[EventSpec] {
            &self.0.specs
        }
        fn events(&mut self, t: f64, _y: &[f64], g: &mut [f64]) {
            g[0] = t - 0.7;
            g[1] = t - 0.3;
        }
    }
    let mut sys = Two(Oscillator { omega: 1.0, specs });
    let tab = builtin("rkf45").unwrap();
    let sol = solve(&mut sys, &tab, (0.0, 1.0), &[1.0, 0.0], &tight(1e-3)).unwrap();
    assert_eq!(sol.status, Status::Terminated { event: 1 });
    assert_eq!(sol.events.len(), 1);
    assert!((sol.events[0].t - 0.3).abs() < 1e-12);
}

#[test]
fn terminal_event_state_has_the_steps_accuracy_not_the_cubics() {
    // y' = y crosses 1e6 at t = ln 1e6 ≈ 13.8; rkf78 takes long steps here.
    let tab = builtin("rkf78").unwrap();
    let t_exact = 1e6f64.ln();
    let run = |terminal: bool| {
        let mut sys = Exponential::with_level(1.0, 1e6, Direction::Rising, terminal);
        let sol = solve(&mut sys, &tab, (0.0, 30.0), &[1.0], &tight(1e-11)).unwrap();
        let hit = sol.events[0].clone();
        // the state must be the solution at the reported time: y = e^t
        (
            (hit.t - t_exact).abs(),
            (hit.y[0] / hit.t.exp() - 1.0).abs(),
            sol,
        )
    };
    let (dt_cubic, dy_cubic, _) = run(false);
    let (dt_step, dy_step, sol) = run(true);
    println!("event on cubic: dt {dt_cubic:.1e} dy {dy_cubic:.1e}; refined: dt {dt_step:.1e} dy {dy_step:.1e}");
    assert!(
        dt_step < 1e-9 && dy_step < 1e-8,
        "refined dt {dt_step:e}, dy {dy_step:e}"
    );
    assert!(
        dt_cubic > 100.0 * dt_step,
        "cubic {dt_cubic:e} vs refined {dt_step:e}"
    );
    assert!(
        dy_cubic > 100.0 * dy_step,
        "cubic {dy_cubic:e} vs refined {dy_step:e}"
    );
    assert_eq!(sol.y_last().unwrap()[0], sol.events[0].y[0]);
}

#[test]
fn a_terminal_event_on_dop853s_extension_has_the_steps_accuracy_unrefined() {
    // model.md §3.5: on DOP853's continuous extension (order 7 inside the
    // step) the dense output's event stands; no real step refines it, and
    // it is as accurate as the steps' ends. y' = y crossing 1e6 again.
    let tab = builtin("dop853").unwrap();
    let t_exact = 1e6f64.ln();
    for tol in [1e-7, 1e-9, 1e-11] {
        let mut sys = Exponential::with_level(1.0, 1e6, Direction::Rising, true);
        let opts = Options {
            propagate: Propagate::Higher,
            ..tight(tol)
        };
        let sol = solve(&mut sys, &tab, (0.0, 30.0), &[1.0], &opts).unwrap();
        let hit = &sol.events[0];
        // The event's error against the global error the steps carry
        // (relative: y = e^t grows, so an error in t is one in y).
        let dt = (hit.t - t_exact).abs();
        let dy = (hit.y[0] / hit.t.exp() - 1.0).abs();
        let prior = sol.t.len() - 2;
        let dy_step = (sol.y_at(prior)[0] / sol.t[prior].exp() - 1.0).abs();
        println!("tol {tol:e}: event dt {dt:.1e} dy {dy:.1e}; last step end dy {dy_step:.1e}");
        assert!(
            dy <= 2.0 * dy_step + 1e-14 && dt <= 2.0 * dy_step + 1e-14,
            "tol {tol:e}: dt {dt:e}, dy {dy:e}, the steps' {dy_step:e}"
        );
        assert_eq!(sol.y_last().unwrap()[0], hit.y[0]);
    }
}

/// y' = (1, 2t): exact under any Runge-Kutta step. An event on t² = 0.36 is
/// terminal; the right-hand side turns non-finite at one chosen call, which
/// falls inside the second refinement step of the terminal event.
struct FailsOnCall {
    calls: usize,
    bad_call: usize,
}

const AT_0_6: [EventSpec; 1] = [EventSpec {
    name: "t_sq",
    direction: Direction::Rising,
    terminal: true,
}];

impl sabotsep_core::integrate::OdeSystem for FailsOnCall {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(
        &mut self,
        t: f64,
        _y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), sabotsep_core::integrate::RhsError> {
        self.calls += 1;
        dy[0] = if self.calls == self.bad_call {
            f64::NAN
        } else {
            1.0
        };
        dy[1] = 2.0 * t;
        Ok(())
    }
    fn event_specs(&self) -> &[EventSpec] {
        &AT_0_6
    }
    fn events(&mut self, t: f64, _y: &[f64], g: &mut [f64]) {
        g[0] = t * t - 0.36;
    }
}

#[test]
fn failed_refinement_keeps_the_steps_own_cubic() {
    // One step of h = 1 over [0, 1]: calls 1 (f(0)) + 6 stages + f(1) = 8;
    // the refinement's first step (to the cubic's root) is calls 9..14.
    let tab = builtin("rkf45").unwrap();
    let opts = Options {
        h0: Some(1.0),
        ..tight(1e-6)
    };
    let mut sys = FailsOnCall {
        calls: 0,
        bad_call: 11,
    };
    let sol = solve(&mut sys, &tab, (0.0, 1.0), &[0.0, 0.0], &opts).unwrap();
    assert_eq!(sol.status, Status::Terminated { event: 0 });
    let hit = &sol.events[0];
    assert!(sys.calls >= 11, "the refinement reached the failing call");
    // The cubic through y(0) = (0, 0), y(1) = (1, 1) with the exact slopes is
    // exact here (y1 = t²): the event state is (t, t²) at the cubic's root.
    assert!((hit.t - 0.6).abs() < 1e-9, "t = {}", hit.t);
    assert!(
        (hit.y[0] - hit.t).abs() < 1e-12,
        "y0 = {} at t = {}",
        hit.y[0],
        hit.t
    );
    assert!(
        (hit.y[1] - hit.t * hit.t).abs() < 1e-12,
        "y1 = {}",
        hit.y[1]
    );
    let last = &sol.y[sol.y.len() - 2..];
    assert_eq!(last, hit.y.as_slice());
}

/// Largest dense-output error on Kepler (e = 0.5, t ∈ [0, 3]) with steps of
/// exactly h (loose tolerance, h_max = h), sampled at 10 points per step
/// inside each step.
fn kepler_dense_error(propagate: Propagate, h: f64) -> f64 {
    let tab = builtin("dop853").unwrap();
    let steps = (3.0 / h).round() as usize;
    let t_eval: Vec<f64> = (0..steps * 10)
        .map(|i| (i as f64 + 0.5) * h / 10.0)
        .collect();
    let opts = Options {
        rtol: 1.0,
        atol: Atol::Scalar(1.0),
        h0: Some(h),
        h_max: h,
        propagate,
        t_eval: Some(t_eval.clone()),
        ..Options::default()
    };
    let y0 = kepler_pericentre(0.5);
    let sol = solve(&mut Kepler, &tab, (0.0, 3.0), &y0, &opts).unwrap();
    assert!(
        sol.n_rejected == 0 && sol.n_steps <= steps + 1,
        "{} steps",
        sol.n_steps
    );
    t_eval
        .iter()
        .enumerate()
        .map(|(i, &t)| max_diff(sol.y_at(i), &kepler_exact(0.5, t)))
        .fold(0.0, f64::max)
}

#[test]
fn dop853_continuous_extension_has_order_seven() {
    // Carrying the order-8 solution, DOP853's own interpolant (local error
    // O(h^8)) is used; carrying the order-5 one, the cubic Hermite (O(h^4)).
    let order = |p: Propagate| {
        let (coarse, fine) = (kepler_dense_error(p, 0.1), kepler_dense_error(p, 0.05));
        ((coarse / fine).log2(), fine)
    };
    let (extended, e_ext) = order(Propagate::Higher);
    let (cubic, e_cubic) = order(Propagate::Lower);
    println!("extended {extended:.2} ({e_ext:.1e}), cubic {cubic:.2} ({e_cubic:.1e})");
    assert!(extended > 6.5, "continuous extension order {extended:.2}");
    assert!(cubic > 3.5 && cubic < 5.0, "cubic order {cubic:.2}");
    assert!(e_ext < 1e-3 * e_cubic);
}
