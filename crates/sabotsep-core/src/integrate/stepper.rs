//! One explicit Runge-Kutta step with preallocated buffers (model.md §3.1,
//! eqs. 23-27).

use super::dense::hermite_cubic;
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
        }
    }
}

/// Compute stages 1..s (stage 0 must be in `ws.k[0..n]`), the propagated
/// solution with weights `w` and the error estimate with weights `e`.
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
    e: &[f64],
    ws: &mut Workspace,
) -> Result<Option<usize>, RhsError> {
    let n = ws.n;
    let s = tab.stages();
    let c = tab.c();
    for (i, &ci) in c.iter().enumerate().skip(1) {
        ws.y_stage.copy_from_slice(y);
        for j in 0..i {
            let a = tab.a(i, j);
            if a != 0.0 {
                let ha = h * a;
                let kj = &ws.k[j * n..(j + 1) * n];
                for (ys, kv) in ws.y_stage.iter_mut().zip(kj) {
                    *ys += ha * kv;
                }
            }
        }
        let (_, rest) = ws.k.split_at_mut(i * n);
        let ki = &mut rest[..n];
        sys.rhs(t + ci * h, &ws.y_stage, ki)?;
        if let Some(m) = first_non_finite(ki) {
            return Ok(Some(m));
        }
    }
    ws.y_new.copy_from_slice(y);
    ws.err.fill(0.0);
    for i in 0..s {
        let (hw, he) = (h * w[i], h * e[i]);
        if hw == 0.0 && he == 0.0 {
            continue;
        }
        let ki = &ws.k[i * n..(i + 1) * n];
        for ((yn, er), kv) in ws.y_new.iter_mut().zip(ws.err.iter_mut()).zip(ki) {
            *yn += hw * kv;
            *er += he * kv;
        }
    }
    Ok(None)
}
