//! Steps end where the right-hand side changes branch (model.md §3.9): a
//! kink and a jump of f at a known time, against the closed-form integral,
//! with and without the branch named.

use sabotsep_core::integrate::{builtin, solve, Atol, OdeSystem, Options, Propagate, RhsError};

/// y' = max(0, sin t) (a kink of f at t = π) or, with `jump`, y' = 1 before
/// t = 1.3 and 2 after. `named`: the system reports its branch.
struct Switching {
    jump: bool,
    named: bool,
}

impl Switching {
    fn on_second_piece(&self, t: f64) -> bool {
        if self.jump {
            t >= 1.3
        } else {
            t.sin() < 0.0
        }
    }
}

impl OdeSystem for Switching {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        dydt[0] = match (self.jump, self.on_second_piece(t)) {
            (false, false) => t.sin(),
            (false, true) => 0.0,
            (true, false) => 1.0,
            (true, true) => 2.0,
        };
        Ok(())
    }
    fn branch(&mut self, t: f64, _y: &[f64], _part: usize) -> Option<u64> {
        self.named.then(|| u64::from(self.on_second_piece(t)))
    }
}

/// DOP853's tests here: rtol = atol = `tol`, the higher solution carried.
fn options(tol: f64) -> Options {
    Options {
        rtol: tol,
        atol: Atol::Scalar(tol),
        propagate: Propagate::Higher,
        ..Options::default()
    }
}

/// (error at the end, steps cut at a switch).
fn run(jump: bool, named: bool, tol: f64) -> (f64, usize) {
    // ∫₀⁵ max(0, sin t) dt = 2; ∫₀³ y' dt = 1.3 + 2·1.7.
    let (t_end, exact) = if jump { (3.0, 4.7) } else { (5.0, 2.0) };
    let opts = options(tol);
    let mut sys = Switching { jump, named };
    let tab = builtin("dop853").unwrap();
    let sol = solve(&mut sys, &tab, (0.0, t_end), &[0.0], &opts).unwrap();
    ((sol.y_last().unwrap()[0] - exact).abs(), sol.n_cut)
}

#[test]
fn a_named_kink_is_stepped_to_and_not_across() {
    for tol in [1e-6, 1e-8, 1e-10] {
        let (named, cuts) = run(false, true, tol);
        let (unnamed, _) = run(false, false, tol);
        println!("kink, tol {tol:e}: named {named:.1e} ({cuts} cut), unnamed {unnamed:.1e}");
        assert!(cuts >= 1);
        assert!(named <= 10.0 * tol, "tol {tol:e}: error {named:e}");
    }
}

#[test]
fn a_named_jump_is_stepped_to_and_not_across() {
    for tol in [1e-6, 1e-8, 1e-10] {
        let (named, cuts) = run(true, true, tol);
        let (unnamed, _) = run(true, false, tol);
        println!("jump, tol {tol:e}: named {named:.1e} ({cuts} cut), unnamed {unnamed:.1e}");
        assert!(cuts >= 1);
        assert!(named <= 10.0 * tol, "tol {tol:e}: error {named:e}");
        // What the cut buys: a step across the jump misses by its share of it.
        assert!(
            unnamed > 10.0 * tol,
            "tol {tol:e}: unnamed error {unnamed:e}"
        );
    }
}

/// model.md §3.9: a jump is located to 10⁻³·rtol of the step (never finer
/// than 10⁻¹²), so the state carried across the bracket on the old branch
/// misses by at most that share of the jump (Δf = 1 here, steps ≤ 3), and a
/// looser tolerance takes fewer probes.
#[test]
fn a_jump_is_located_to_a_thousandth_of_the_tolerance() {
    let tab = builtin("dop853").unwrap();
    let mut probes = Vec::new();
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let mut sys = Switching {
            jump: true,
            named: true,
        };
        let sol = solve(&mut sys, &tab, (0.0, 3.0), &[0.0], &options(tol)).unwrap();
        let error = (sol.y_last().unwrap()[0] - 4.7).abs();
        let bound = 3.0 * (1e-3 * tol).max(1e-12) + 1e-14;
        println!(
            "tol {tol:e}: error {error:.1e} (bound {bound:.1e}), {} probes",
            sol.n_branch_evals
        );
        assert!(error <= bound, "tol {tol:e}: error {error:e} > {bound:e}");
        probes.push(sol.n_branch_evals);
    }
    assert!(probes.windows(2).all(|p| p[0] < p[1]), "{probes:?}");
}

/// Two components that switch on their own: y₀′ = max(0, sin t) (a kink at
/// π) and y₁′ = max(0, cos t) (kinks at π/2 and 3π/2), each its own part.
struct TwoParts;

impl OdeSystem for TwoParts {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, _y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        dydt[0] = t.sin().max(0.0);
        dydt[1] = t.cos().max(0.0);
        Ok(())
    }
    fn branch_parts(&self) -> usize {
        2
    }
    fn branch(&mut self, t: f64, _y: &[f64], part: usize) -> Option<u64> {
        let value = if part == 0 { t.sin() } else { t.cos() };
        Some(u64::from(value < 0.0))
    }
}

#[test]
fn parts_switching_at_their_own_times_are_each_stepped_to() {
    // ∫₀⁵ max(0, sin t) dt = 2; ∫₀⁵ max(0, cos t) dt = 1 + (sin 5 + 1).
    let exact = [2.0, 2.0 + 5f64.sin()];
    for tol in [1e-6, 1e-8, 1e-10] {
        let opts = options(tol);
        let tab = builtin("dop853").unwrap();
        let sol = solve(&mut TwoParts, &tab, (0.0, 5.0), &[0.0, 0.0], &opts).unwrap();
        let y = sol.y_last().unwrap();
        let err = (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
        println!(
            "two parts, tol {tol:e}: error {err:.1e}, {} steps, {} rejected, {} cut, {} branch evaluations",
            sol.n_steps, sol.n_rejected, sol.n_cut, sol.n_branch_evals
        );
        // One cut per switch: π/2, π, 3π/2.
        assert_eq!(sol.n_cut, 3, "tol {tol:e}");
        assert!(err <= 10.0 * tol, "tol {tol:e}: error {err:e}");
        // A probe evaluates the switching part alone: per cut, the ~40
        // bisection probes of one part, not of both.
        let end_checks = 2 * (sol.n_steps + 1);
        assert!(
            sol.n_branch_evals <= end_checks + 3 * 45,
            "{} branch evaluations",
            sol.n_branch_evals
        );
    }
}

/// y' = 1 throughout, with a switch named at `at`: the token changes, f
/// does not (two formulas that agree there), so no step is rejected for it
/// and every step's error is zero.
struct NamedAt {
    at: f64,
}

impl OdeSystem for NamedAt {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, _y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        dydt[0] = 1.0;
        Ok(())
    }
    fn branch(&mut self, t: f64, _y: &[f64], _part: usize) -> Option<u64> {
        Some(u64::from(t >= self.at))
    }
}

#[test]
fn the_step_past_a_cut_resumes_the_size_that_found_the_switch() {
    // model.md §3.9: the cut step is short by where the switch fell; the
    // next starts at the size of the attempt that found the switch, not at
    // the controller's proposal from the cut step (at most 5 times it,
    // which made a switch near a step's start a regrowth from ~0).
    let tab = builtin("dop853").unwrap();
    let opts = Options {
        record_steps: true,
        ..options(1e-8)
    };
    let t_end = 3.0;
    // Switches just after a step's start (the cut step 1e-6 of the attempt)
    // and across it: the steps of a run that meets none before 3.
    let plain = solve(&mut NamedAt { at: 10.0 }, &tab, (0.0, t_end), &[0.0], &opts).unwrap();
    let start = plain.step_log.iter().rev().find(|s| s.t < 1.0).unwrap();
    let fractions = [1e-6, 1e-3, 0.1, 0.5, 0.9];
    for at in fractions.map(|f| start.t + f * start.dt) {
        let sol = solve(&mut NamedAt { at }, &tab, (0.0, t_end), &[0.0], &opts).unwrap();
        assert_eq!((sol.n_cut, sol.n_rejected), (1, 0), "switch at {at}");
        let steps = &sol.step_log;
        let cut = steps
            .iter()
            .position(|s| (s.t + s.dt - at).abs() < 1e-9)
            .expect("a step ends at the switch");
        let (before, after) = (&steps[cut - 1], &steps[cut + 1]);
        // The attempt that found the switch was 5 times the step before.
        assert!(
            after.dt >= (5.0 * before.dt).min(t_end - after.t) * (1.0 - 1e-12),
            "switch at {at}: step before the cut {:e}, cut {:e}, after {:e}",
            before.dt,
            steps[cut].dt,
            after.dt
        );
    }
}

/// y′ = max(0, sin ωt), its kinks at multiples of π/ω named, and with
/// `held` each step's stages kept on the piece of its start: sin ωt
/// continued below zero, or 0 continued above it (model.md §3.9).
struct Lobes {
    omega: f64,
    held: bool,
    hold: Option<u64>,
    /// The earliest evaluation off the held piece since the solver asked.
    left: Option<f64>,
}

impl Lobes {
    fn piece(&self, t: f64) -> u64 {
        u64::from((self.omega * t).sin() < 0.0)
    }
}

impl OdeSystem for Lobes {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        let piece = self.hold.unwrap_or_else(|| self.piece(t));
        if piece != self.piece(t) && self.left.is_none_or(|l| t < l) {
            self.left = Some(t);
        }
        dydt[0] = if piece == 0 {
            (self.omega * t).sin()
        } else {
            0.0
        };
        Ok(())
    }
    fn branch(&mut self, t: f64, _y: &[f64], _part: usize) -> Option<u64> {
        Some(self.piece(t))
    }
    fn hold_branches(&mut self, tokens: Option<&[u64]>) {
        self.hold = tokens.filter(|_| self.held).map(|t| t[0]);
    }
    fn holds_across(&self, _part: usize, _from: u64, _to: u64) -> bool {
        self.held
    }
    fn left_held_branch(&mut self) -> Option<f64> {
        self.left.take()
    }
}

#[test]
fn a_held_kink_ends_the_step_on_its_dense_output_and_keeps_the_accuracy() {
    // Eight positive lobes of sin 5t on [0, 10], each ∫ = 2/5.
    let exact = 3.2;
    let tab = builtin("dop853").unwrap();
    for tol in [1e-6, 1e-8, 1e-10] {
        let run = |held: bool| {
            let mut sys = Lobes {
                omega: 5.0,
                held,
                hold: None,
                left: None,
            };
            let sol = solve(&mut sys, &tab, (0.0, 10.0), &[0.0], &options(tol)).unwrap();
            assert!(
                sys.hold.is_none(),
                "the solver lets go of the branches at its end"
            );
            (
                (sol.y_last().unwrap()[0] - exact).abs(),
                sol.n_fevals,
                sol.n_cut,
                sol.n_rejected,
            )
        };
        let (held, held_evals, held_cuts, held_rejected) = run(true);
        let (cut, cut_evals, cuts, rejected) = run(false);
        println!(
            "tol {tol:e}: held {held:.1e} ({held_evals} evaluations, {held_cuts} at a switch, \
             {held_rejected} rejected); taken again {cut:.1e} ({cut_evals}, {cuts}, {rejected})"
        );
        // Every switch of the 15 in (0, 10) ends a step either way.
        assert!(held_cuts >= 15 && cuts >= 15, "{held_cuts} {cuts}");
        assert!(held <= 10.0 * tol, "tol {tol:e}: held error {held:e}");
        // Holding takes no step twice and does not reject a step for its kink.
        assert!(held_evals < cut_evals, "{held_evals} >= {cut_evals}");
    }
}

/// Four parts y_k′ = max(0, sin ω(t − φ_k)) whose kinks come in clusters
/// (the φ_k a few 10⁻⁴ apart, like the petals of a Monte Carlo sample),
/// each part held on the piece of its step's start (model.md §3.9).
struct ClusteredLobes {
    omega: f64,
    phases: [f64; 4],
    hold: Option<[u64; 4]>,
    left: Option<f64>,
}

impl ClusteredLobes {
    fn piece(&self, t: f64, k: usize) -> u64 {
        u64::from((self.omega * (t - self.phases[k])).sin() < 0.0)
    }

    /// ∫₀ᵀ max(0, sin ω(t − φ)) dt in closed form: 2 per whole period of
    /// u = ω(t − φ), and 1 − cos u over the positive half of a part one.
    fn exact(&self, t_end: f64, k: usize) -> f64 {
        let antiderivative = |u: f64| {
            let period = std::f64::consts::TAU;
            let (whole, v) = ((u / period).floor(), u.rem_euclid(period));
            2.0 * whole
                + if v < std::f64::consts::PI {
                    1.0 - v.cos()
                } else {
                    2.0
                }
        };
        let phase = self.phases[k];
        (antiderivative(self.omega * (t_end - phase)) - antiderivative(-self.omega * phase))
            / self.omega
    }
}

impl OdeSystem for ClusteredLobes {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, t: f64, _y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        for (k, d) in dydt.iter_mut().enumerate() {
            let own = self.piece(t, k);
            let piece = self.hold.map_or(own, |h| h[k]);
            if piece != own && self.left.is_none_or(|l| t < l) {
                self.left = Some(t);
            }
            *d = if piece == 0 {
                (self.omega * (t - self.phases[k])).sin()
            } else {
                0.0
            };
        }
        Ok(())
    }
    fn branch_parts(&self) -> usize {
        4
    }
    fn branch(&mut self, t: f64, _y: &[f64], part: usize) -> Option<u64> {
        Some(self.piece(t, part))
    }
    fn hold_branches(&mut self, tokens: Option<&[u64]>) {
        self.hold = tokens.map(|t| [t[0], t[1], t[2], t[3]]);
    }
    fn holds_across(&self, _part: usize, _from: u64, _to: u64) -> bool {
        true
    }
    fn left_held_branch(&mut self) -> Option<f64> {
        self.left.take()
    }
}

#[test]
fn clustered_switches_are_reached_by_short_steps_and_keep_the_accuracy() {
    // Each part has 15 kinks in (0, 10), at t = φ_k + jπ/5; the four parts'
    // kinks of one j lie within 9·10⁻⁴ of each other.
    let phases = [0.0, 2e-4, 5e-4, 9e-4];
    let tab = builtin("dop853").unwrap();
    for tol in [1e-6, 1e-8, 1e-10] {
        let mut sys = ClusteredLobes {
            omega: 5.0,
            phases,
            hold: None,
            left: None,
        };
        let sol = solve(&mut sys, &tab, (0.0, 10.0), &[0.0; 4], &options(tol)).unwrap();
        let worst = (0..4)
            .map(|k| (sol.y_last().unwrap()[k] - sys.exact(10.0, k)).abs())
            .fold(0.0, f64::max);
        println!(
            "tol {tol:e}: error {worst:.1e}, {} steps ({} short, {} at a switch, {} rejected), \
             {} evaluations",
            sol.n_steps, sol.n_short, sol.n_cut, sol.n_rejected, sol.n_fevals
        );
        assert!(worst <= 10.0 * tol, "tol {tol:e}: error {worst:e}");
        // Every one of the 60 kinks ends a step.
        assert!(sol.n_cut >= 60, "{} steps ended at a switch", sol.n_cut);
        // The long step meets each cluster's first kink; the three after it
        // are each within 2 % of that step and are reached by short steps.
        assert!(
            sol.n_short >= 3 * 15,
            "tol {tol:e}: {} short steps",
            sol.n_short
        );
    }
}
