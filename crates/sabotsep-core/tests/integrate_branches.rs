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
    fn branch(&mut self, t: f64, _y: &[f64]) -> Option<u64> {
        self.named.then(|| u64::from(self.on_second_piece(t)))
    }
}

/// (error at the end, steps cut at a switch).
fn run(jump: bool, named: bool, tol: f64) -> (f64, usize) {
    // ∫₀⁵ max(0, sin t) dt = 2; ∫₀³ y' dt = 1.3 + 2·1.7.
    let (t_end, exact) = if jump { (3.0, 4.7) } else { (5.0, 2.0) };
    let opts = Options {
        rtol: tol,
        atol: Atol::Scalar(tol),
        propagate: Propagate::Higher,
        ..Options::default()
    };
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
