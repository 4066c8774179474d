//! Event detection and root finding on the dense output, and the terminal
//! event's refinement with real steps (model.md §3.5).

use super::estimate::ErrorRows;
use super::stepper::{rk_step, Workspace};
use super::system::{Direction, EventSpec, OdeSystem, RhsError};
use super::tableau::Tableau;

/// An event located by the solver.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index into the system's `event_specs()`.
    pub index: usize,
    pub t: f64,
    pub y: Vec<f64>,
}

/// The event functions at the ends of the current step, and the search for
/// their sign changes on each accepted step.
pub(crate) struct EventTracker {
    specs: Vec<EventSpec>,
    /// g at the step's start and end.
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    g_tmp: Vec<f64>,
    y_dense: Vec<f64>,
}

/// One accepted step from (t, y) to t_new of signed size hs; its stages and
/// dense output are in the workspace, its state at t_new is `y_end` (the
/// workspace's end values, or the dense output's where a step is truncated
/// at a switch, model.md §3.9).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<'a> {
    pub(crate) t: f64,
    pub(crate) t_new: f64,
    pub(crate) hs: f64,
    pub(crate) y: &'a [f64],
    pub(crate) y_end: &'a [f64],
}

impl EventTracker {
    pub(crate) fn new<S: OdeSystem>(sys: &S) -> Self {
        let specs = sys.event_specs().to_vec();
        let m = specs.len();
        Self {
            specs,
            g_old: vec![0.0; m],
            g_new: vec![0.0; m],
            g_tmp: vec![0.0; m],
            y_dense: vec![0.0; sys.dim()],
        }
    }

    /// g at the initial point.
    pub(crate) fn start<S: OdeSystem>(&mut self, sys: &mut S, t: f64, y: &[f64]) {
        if !self.specs.is_empty() {
            sys.events(t, y, &mut self.g_old);
        }
    }

    /// g at the end of an accepted step, read before its dense output's
    /// extra stages (the system's latest evaluation is then the end's).
    /// Returns whether any event changed sign over the step (its search
    /// needs the dense output).
    pub(crate) fn at_end<S: OdeSystem>(&mut self, sys: &mut S, t_new: f64, y_end: &[f64]) -> bool {
        if self.specs.is_empty() {
            return false;
        }
        sys.events(t_new, y_end, &mut self.g_new);
        self.specs
            .iter()
            .enumerate()
            .any(|(i, spec)| crossed(spec.direction, self.g_old[i], self.g_new[i]))
    }

    /// Locate, on the step's dense output, every event whose g changed sign
    /// over the step (g at its end from `at_end`); record them in the order
    /// met up to and including the first terminal one, which is returned
    /// (index, time).
    pub(crate) fn scan<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &Workspace,
        step: Step,
        found: &mut Vec<EventHit>,
    ) -> Option<(usize, f64)> {
        if self.specs.is_empty() {
            return None;
        }
        let Step {
            t, t_new, hs, y, ..
        } = step;
        let (dir, h) = (hs.signum(), hs.abs());
        let tol = 4.0 * f64::EPSILON * (t.abs() + h) + 1e-15 * h;
        let mut hits: Vec<(f64, usize)> = Vec::new();
        for (i, spec) in self.specs.iter().enumerate() {
            if !crossed(spec.direction, self.g_old[i], self.g_new[i]) {
                continue;
            }
            let (y_dense, g_tmp) = (&mut self.y_dense, &mut self.g_tmp);
            let mut g_at = |tt: f64| {
                ws.dense(t, hs, y, tt, y_dense);
                sys.event(tt, y_dense, i, g_tmp)
            };
            let root = locate(&mut g_at, t, t_new, self.g_old[i], self.g_new[i], tol);
            hits.push((root, i));
        }
        hits.sort_by(|a, b| ((a.0 - b.0) * dir).total_cmp(&0.0));
        let mut stop: Option<(usize, f64)> = None;
        for &(tr, i) in &hits {
            if let Some((_, t_stop)) = stop {
                if (tr - t_stop) * dir > 0.0 {
                    break;
                }
            }
            ws.dense(t, hs, y, tr, &mut self.y_dense);
            found.push(EventHit {
                index: i,
                t: tr,
                y: self.y_dense.clone(),
            });
            if self.specs[i].terminal && stop.is_none() {
                stop = Some((i, tr));
            }
        }
        stop
    }

    /// g of event `i` at the step's start and end.
    pub(crate) fn bracket(&self, i: usize) -> (f64, f64) {
        (self.g_old[i], self.g_new[i])
    }

    /// The step is taken: its end is the next step's start.
    pub(crate) fn advance(&mut self) {
        std::mem::swap(&mut self.g_old, &mut self.g_new);
    }
}

/// Root of event `i` on the step with g evaluated on real RK steps of size
/// τ − t from (t, y) (Illinois). The search starts from `t_dense`, the root
/// the dense output gave: one real step there splits the step's bracket
/// into the part that holds the root, already within the dense output's
/// error of it, so a few steps finish the search instead of the dozen a
/// search across the whole step takes (model.md §3.5). Leaves y(root) in
/// `ws.y_new`; returns the root (None if a step was not finite, so the
/// caller keeps the dense output's answer) and the evaluations used.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_terminal<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    step: Step,
    w: &[f64],
    e: &ErrorRows,
    ws: &mut Workspace,
    i: usize,
    (g0, g1): (f64, f64),
    t_dense: f64,
) -> Result<(Option<f64>, usize), (f64, RhsError)> {
    let Step { t, t_new, y, .. } = step;
    let mut search = RealSteps {
        g: vec![0.0; sys.event_specs().len()],
        evals: 0,
        failure: None,
        finite: true,
        far: None,
    };
    let mut g_at = |sys: &mut S, ws: &mut Workspace, tau: f64| -> f64 {
        search.g_at(sys, ws, tau, (tab, t, y, w, e), i, g1)
    };
    let tol = 4.0 * f64::EPSILON * (t.abs() + (t_new - t).abs());
    let inside = t_dense != t_new && (t_dense - t) * (t_new - t_dense) > 0.0;
    let (mut ta, mut tb, mut ga, mut gb) = (t, t_new, g0, g1);
    if inside {
        let gd = g_at(sys, ws, t_dense);
        if gd == 0.0 || (gd > 0.0) != (g0 > 0.0) {
            (tb, gb) = (t_dense, gd);
        } else {
            (ta, ga) = (t_dense, gd);
        }
    }
    let root = locate(|tau| g_at(sys, ws, tau), ta, tb, ga, gb, tol);
    match &search.far {
        Some((t_far, y_far)) if *t_far == root && search.finite => ws.y_new.copy_from_slice(y_far),
        _ => {
            search.g_at(sys, ws, root, (tab, t, y, w, e), i, g1);
        }
    }
    if let Some(f) = search.failure {
        return Err(f);
    }
    Ok((search.finite.then_some(root), search.evals))
}

/// The terminal event's search on real steps: g after a step to τ, the
/// evaluations spent, the first failure, and the latest point on the
/// root's far side (where `locate`'s answer lies) with y there, so that
/// answer needs no step of its own.
struct RealSteps {
    g: Vec<f64>,
    evals: usize,
    failure: Option<(f64, RhsError)>,
    finite: bool,
    far: Option<(f64, Vec<f64>)>,
}

impl RealSteps {
    /// g_i after a real step from (t, y) to τ; once a step has failed, g1
    /// (the bracket stops moving; the result is discarded).
    #[allow(clippy::type_complexity)]
    fn g_at<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        ws: &mut Workspace,
        tau: f64,
        (tab, t, y, w, e): (&Tableau, f64, &[f64], &[f64], &ErrorRows),
        i: usize,
        g1: f64,
    ) -> f64 {
        if !self.finite {
            return g1;
        }
        self.evals += tab.stages() - 1;
        match rk_step(sys, tab, t, tau - t, y, w, e, ws) {
            Ok(None) => {}
            Ok(Some(_)) => self.finite = false,
            Err(err) => {
                self.failure.get_or_insert((tau, err));
                self.finite = false;
            }
        }
        if !self.finite {
            return g1;
        }
        let gi = sys.event(tau, &ws.y_new, i, &mut self.g);
        if gi == 0.0 || (gi > 0.0) == (g1 > 0.0) {
            let far = self.far.get_or_insert_with(|| (tau, ws.y_new.clone()));
            far.0 = tau;
            far.1.copy_from_slice(&ws.y_new);
        }
        gi
    }
}

/// Did g change sign from g0 to g1 in the requested direction? A start
/// exactly at zero does not count (the solver restarts from event states).
#[inline]
pub(crate) fn crossed(direction: Direction, g0: f64, g1: f64) -> bool {
    let rising = g0 < 0.0 && g1 >= 0.0;
    let falling = g0 > 0.0 && g1 <= 0.0;
    match direction {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Both => rising || falling,
    }
}

const MAX_ITER: usize = 200;

/// Illinois (modified regula falsi) root of g on [ta, tb] with g(ta), g(tb) of
/// opposite sign (Dowell & Jarratt 1971). Returns a time on the tb side of the
/// bracket (g has already changed sign there), within `tol` of the root.
pub(crate) fn locate(
    mut g: impl FnMut(f64) -> f64,
    mut ta: f64,
    mut tb: f64,
    mut ga: f64,
    mut gb: f64,
    tol: f64,
) -> f64 {
    if gb == 0.0 {
        return tb;
    }
    let mut side = 0i8;
    for _ in 0..MAX_ITER {
        if (tb - ta).abs() <= tol {
            break;
        }
        let secant = (ta * gb - tb * ga) / (gb - ga);
        // A secant point within the tolerance of an end (or rounded onto
        // it: one end's g is down to rounding noise) is moved the tolerance
        // in from that end; bisecting instead would close the bracket one
        // bit at a time, ~40 evaluations (model.md §3.5). Otherwise the
        // point stays strictly inside, or the step falls back to bisection.
        let inward = tol.min(0.5 * (tb - ta).abs()).copysign(tb - ta);
        let tm = if !secant.is_finite() {
            0.5 * (ta + tb)
        } else if (secant - ta).abs() < tol {
            ta + inward
        } else if (secant - tb).abs() < tol {
            tb - inward
        } else if (secant - ta) * (secant - tb) >= 0.0 {
            0.5 * (ta + tb)
        } else {
            secant
        };
        let gm = g(tm);
        if gm == 0.0 {
            return tm;
        }
        if (gm > 0.0) == (gb > 0.0) {
            tb = tm;
            gb = gm;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            ta = tm;
            ga = gm;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    tb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_known_roots() {
        let r = locate(|t| t * t - 2.0, 0.0, 2.0, -2.0, 2.0, 1e-14);
        assert!((r - 2f64.sqrt()).abs() < 1e-13);
        assert!(
            r * r - 2.0 >= 0.0,
            "returned point must be past the crossing"
        );
        let r = locate(|t: f64| t.cos(), 3.0, 1.0, 3f64.cos(), 1f64.cos(), 1e-14);
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-13);
    }

    #[test]
    fn a_root_at_an_end_whose_g_is_rounding_noise_takes_few_evaluations() {
        // A terminal event's bracket after the real step to the dense
        // output's root, as in an hvp_009 Monte Carlo sample (a hinge's
        // reaction, N, over 3.3e-7 s): g(ta) = 1.5 and, at the root tb,
        // g = -1e-30, so the secant point rounds onto tb. Bisecting from
        // there took 37 evaluations.
        let (ta, tb) = (1.070_377_648_456_025_8e-3, 1.070_709_089_125_503_2e-3);
        let slope = 1.5 / (tb - ta);
        let mut n = 0;
        let g = |t: f64| {
            n += 1;
            if t >= tb {
                -1e-30
            } else {
                slope * (tb - t)
            }
        };
        let tol = 4.0 * f64::EPSILON * (ta.abs() + 5e-5);
        let r = locate(g, ta, tb, 1.5, -1e-30, tol);
        assert!(r == tb, "root {r:e}, expected {tb:e}");
        assert!(n <= 2, "{n} evaluations");
    }

    #[test]
    fn direction_filter() {
        assert!(crossed(Direction::Rising, -1.0, 1.0));
        assert!(!crossed(Direction::Rising, 1.0, -1.0));
        assert!(crossed(Direction::Falling, 1.0, 0.0));
        assert!(!crossed(Direction::Both, 0.0, 1.0));
        assert!(crossed(Direction::Both, 1.0, -1.0));
    }
}
