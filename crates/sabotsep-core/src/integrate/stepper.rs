//! One explicit Runge-Kutta step with preallocated buffers (model.md §3.1,
//! eqs. 23-27).

use super::dense::hermite_cubic;
use super::estimate::ErrorRows;
use super::system::{OdeSystem, RhsError};
use super::tableau::{ExtendedDense, Tableau};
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
    /// DOP853's continuous extension, when the higher solution is carried.
    extended: Option<Extended>,
}

/// Buffers of the continuous extension (model.md §3.5).
#[derive(Debug, Clone)]
pub(crate) struct Extended {
    table: ExtendedDense,
    /// All stages of the step, stage-major: the s stages, f(t+h, y_new), the extras.
    k: Vec<f64>,
    /// h Σ_j d_qj k_j for the four rows q.
    r: Vec<f64>,
    /// The step whose extension `r` holds (t, signed h); None: use the cubic.
    ready: Option<(f64, f64)>,
}

impl Workspace {
    /// The step's dense output (model.md §3.5) at `tt`, for the step of
    /// signed size `hs` from (t, y) whose end values this workspace holds.
    pub(crate) fn dense(&self, t: f64, hs: f64, y: &[f64], tt: f64, out: &mut [f64]) {
        let theta = (tt - t) / hs;
        if let Some(ext) = &self.extended {
            if ext.ready == Some((t, hs)) {
                return self.dense_extended(ext, theta, hs, y, out);
            }
        }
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

    /// Whether this workspace forms DOP853's continuous extension.
    pub(crate) fn has_extension(&self) -> bool {
        self.extended.is_some()
    }

    /// Drop the extension formed for an earlier step attempt.
    pub(crate) fn forget_extension(&mut self) {
        if let Some(ext) = self.extended.as_mut() {
            ext.ready = None;
        }
    }

    /// Whether the dense output of the step (t, signed hs) is the method's
    /// continuous extension (not the cubic Hermite of §3.5).
    pub(crate) fn dense_is_extended(&self, t: f64, hs: f64) -> bool {
        self.extended
            .as_ref()
            .is_some_and(|ext| ext.ready == Some((t, hs)))
    }

    /// DOP853's interpolant (HNW I §II.10, the code's CONTD8): with
    /// r₁ = y, r₂ = y₁ − y, r₃ = h f₀ − r₂, r₄ = r₂ − h f₁ − r₃ and r₅..r₈
    /// the d rows, u(θ) = r₁ + θ(r₂ + θ'(r₃ + θ(r₄ + θ'(r₅ + θ(r₆ + θ'(r₇ + θ r₈)))))),
    /// θ' = 1 − θ.
    fn dense_extended(&self, ext: &Extended, theta: f64, hs: f64, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        let th1 = 1.0 - theta;
        let r = |q: usize, i: usize| ext.r[q * n + i];
        for i in 0..n {
            let r2 = self.y_new[i] - y[i];
            let r3 = hs * self.k[i] - r2;
            let r4 = r2 - hs * self.f_new[i] - r3;
            let tail = r(2, i) + theta * r(3, i);
            let tail = r(1, i) + th1 * tail;
            let tail = r(0, i) + theta * tail;
            let tail = r4 + th1 * tail;
            let tail = r3 + theta * tail;
            out[i] = y[i] + theta * (r2 + th1 * tail);
        }
    }

    /// Form the continuous extension of the accepted step (t, signed hs)
    /// from y, whose stages and f(t+h, y_new) this workspace holds: the
    /// extra stages, then the d rows. A non-finite extra stage leaves the
    /// step on the cubic. Returns the evaluations used.
    pub(crate) fn extend<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        hs: f64,
        y: &[f64],
    ) -> Result<usize, RhsError> {
        let n = self.n;
        let Some(ext) = self.extended.as_mut() else {
            return Ok(0);
        };
        ext.ready = None;
        let s = self.k.len() / n;
        ext.k[..s * n].copy_from_slice(&self.k);
        ext.k[s * n..(s + 1) * n].copy_from_slice(&self.f_new);
        let mut evals = 0;
        for (m, (&cm, row)) in ext.table.c.iter().zip(&ext.table.a).enumerate() {
            self.y_stage.copy_from_slice(y);
            self.terms.clear();
            self.terms.extend(
                row.iter()
                    .enumerate()
                    .filter(|(_, &a)| a != 0.0)
                    .map(|(j, &a)| (j, hs * a)),
            );
            add_terms(&mut self.y_stage, &ext.k, &self.terms);
            let j = s + 1 + m;
            let (_, rest) = ext.k.split_at_mut(j * n);
            let kj = &mut rest[..n];
            sys.rhs(t + cm * hs, &self.y_stage, kj)?;
            evals += 1;
            if first_non_finite(kj).is_some() {
                return Ok(evals);
            }
        }
        for (q, d) in ext.table.d.iter().enumerate() {
            let rq = &mut ext.r[q * n..(q + 1) * n];
            combine(rq, &ext.k, hs, d, &mut self.terms);
        }
        ext.ready = Some((t, hs));
        Ok(evals)
    }

    /// With the continuous extension of `tab` when it has one and `higher`
    /// (the solution it interpolates) is carried.
    pub(crate) fn for_tableau(tab: &Tableau, n: usize, higher: bool) -> Self {
        let mut ws = Self::new(tab.stages(), n);
        if let (Some(table), true) = (tab.extended_dense(), higher) {
            let all = tab.stages() + 1 + table.c.len();
            ws.extended = Some(Extended {
                table: table.clone(),
                k: vec![0.0; all * n],
                r: vec![0.0; 4 * n],
                ready: None,
            });
        }
        ws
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
            extended: None,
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
/// rows of out's length, the terms added in order (model.md §3.1).
fn add_terms(out: &mut [f64], k: &[f64], terms: &[(usize, f64)]) {
    let n = out.len();
    for &(j, c) in terms {
        for (o, kj) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
            *o += c * kj;
        }
    }
}
