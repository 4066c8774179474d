//! One explicit Runge-Kutta step with preallocated buffers (model.md §3.1,
//! eqs. 23-27).

use super::dense::hermite_cubic;
use super::estimate::ErrorRows;
use super::system::{OdeSystem, RhsError};
use super::tableau::Tableau;
use crate::finite::first_non_finite;

/// Stage and solution buffers, allocated once per solve.
#[derive(Debug, Clone)]
pub(crate) struct Workspace {
    pub(crate) n: usize,
    /// k_i = f(t + c_i h, Y_i), stage-major: k[i*n..(i+1)*n]; k[0] is f(t, y).
    pub(crate) k: Vec<f64>,
    pub(crate) y_stage: Vec<f64>,
    pub(crate) y_new: Vec<f64>,
    /// f(t + h, y_new), the next step's first stage.
    pub(crate) f_new: Vec<f64>,
    /// h Σ (b_i − b̂_i) k_i, eq. 27.
    pub(crate) err: Vec<f64>,
    /// h Σ (b_i − b̂₂_i) k_i, for DOP853's combined estimate only.
    pub(crate) err2: Vec<f64>,
    /// One combination's non-zero terms (stage j, coefficient).
    terms: Vec<(usize, f64)>,
}

impl Workspace {
    /// The step's dense output (model.md §3.5) at `tt`, for the step of
    /// signed size `hs` from (t, y) whose end values this workspace holds.
    pub(crate) fn dense(&self, t: f64, hs: f64, y: &[f64], tt: f64, out: &mut [f64]) {
        let theta = (tt - t) / hs;
        hermite_cubic(
            theta,
            hs,
            y,
            &self.k[..self.n],
            &self.y_new,
            &self.f_new,
            out,
        );
    }

    pub(crate) fn new(stages: usize, n: usize) -> Self {
        Self {
            n,
            k: vec![0.0; stages * n],
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            f_new: vec![0.0; n],
            err: vec![0.0; n],
            err2: vec![0.0; n],
            terms: Vec::with_capacity(stages),
        }
    }
}

/// Compute stages 1..s (stage 0 must be in `ws.k[0..n]`), the propagated
/// solution with weights `w` and the error vectors of the rows `e`.
/// Returns the first non-finite component of a stage, if any (the step is
/// then abandoned).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn rk_step<S: OdeSystem>(
    sys: &mut S,
    tab: &Tableau,
    t: f64,
    h: f64,
    y: &[f64],
    w: &[f64],
    e: &ErrorRows,
    ws: &mut Workspace,
) -> Result<Option<usize>, RhsError> {
    let n = ws.n;
    let s = tab.stages();
    let c = tab.c();
    for (i, &ci) in c.iter().enumerate().skip(1) {
        ws.y_stage.copy_from_slice(y);
        ws.terms.clear();
        ws.terms.extend((0..i).filter_map(|j| {
            let a = tab.a(i, j);
            (a != 0.0).then_some((j, h * a))
        }));
        add_terms(&mut ws.y_stage, &ws.k, &ws.terms);
        let (_, rest) = ws.k.split_at_mut(i * n);
        let ki = &mut rest[..n];
        sys.rhs(t + ci * h, &ws.y_stage, ki)?;
        if let Some(m) = first_non_finite(ki) {
            return Ok(Some(m));
        }
    }
    ws.y_new.copy_from_slice(y);
    ws.terms.clear();
    ws.terms
        .extend((0..s).filter(|&i| w[i] != 0.0).map(|i| (i, h * w[i])));
    add_terms(&mut ws.y_new, &ws.k, &ws.terms);
    combine(&mut ws.err, &ws.k, h, &e.first, &mut ws.terms);
    if let Some(second) = &e.second {
        combine(&mut ws.err2, &ws.k, h, second, &mut ws.terms);
    }
    Ok(None)
}

/// out = h Σ_i e_i k_i over the non-zero e_i.
fn combine(out: &mut [f64], k: &[f64], h: f64, e: &[f64], terms: &mut Vec<(usize, f64)>) {
    out.fill(0.0);
    terms.clear();
    terms.extend(
        e.iter()
            .enumerate()
            .filter(|(_, &ei)| ei != 0.0)
            .map(|(i, &ei)| (i, h * ei)),
    );
    add_terms(out, k, terms);
}

/// out += Σ_t c_t k_{j_t} for `terms` = [(j_t, c_t)], k stage-major with
/// rows of out's length. The terms are added in order, so each component is
/// rounded exactly as adding them one at a time; taking up to four per pass
/// over the vector saves the passes' overhead (model.md §3.1).
fn add_terms(out: &mut [f64], k: &[f64], terms: &[(usize, f64)]) {
    let n = out.len();
    let row = |j: usize| &k[j * n..(j + 1) * n];
    for chunk in terms.chunks(4) {
        match *chunk {
            [(j0, c0), (j1, c1), (j2, c2), (j3, c3)] => {
                let rows = row(j0).iter().zip(row(j1)).zip(row(j2)).zip(row(j3));
                for (o, (((a, b), c), d)) in out.iter_mut().zip(rows) {
                    *o = *o + c0 * a + c1 * b + c2 * c + c3 * d;
                }
            }
            [(j0, c0), (j1, c1), (j2, c2)] => {
                let rows = row(j0).iter().zip(row(j1)).zip(row(j2));
                for (o, ((a, b), c)) in out.iter_mut().zip(rows) {
                    *o = *o + c0 * a + c1 * b + c2 * c;
                }
            }
            [(j0, c0), (j1, c1)] => {
                for (o, (a, b)) in out.iter_mut().zip(row(j0).iter().zip(row(j1))) {
                    *o = *o + c0 * a + c1 * b;
                }
            }
            [(j0, c0)] => {
                for (o, a) in out.iter_mut().zip(row(j0)) {
                    *o += c0 * a;
                }
            }
            _ => unreachable!("chunks of one to four"),
        }
    }
}
