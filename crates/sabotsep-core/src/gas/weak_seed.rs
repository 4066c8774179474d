//! Seeds for the weak oblique shock (model.md §2.4): sin²β tabulated against
//! sin²θ once per stream, read by cubic Hermite interpolation and finished by
//! one Newton step on the θ–β–M cubic. The closed form's acos and cos form a
//! long chain of dependent operations at every stage; a table read and a
//! Newton step form a short one. Each interval is checked against the closed
//! form when the table is built and left unused where they disagree (near
//! θ = 0 and θ_max, where two roots merge and Newton's step loses accuracy).

/// Intervals of the table over 0 ≤ sin²θ ≤ sin²θ_max.
pub(super) const INTERVALS: usize = 64;

/// Cubic Hermite table of one function on an even grid, with a flag per
/// interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SeedTable {
    inv_h: f64,
    h: f64,
    /// (value, slope) at the nodes k·h, k = 0..=INTERVALS.
    nodes: [[f64; 2]; INTERVALS + 1],
    usable: [bool; INTERVALS],
}

impl SeedTable {
    /// A table that is never used (every read falls back to the closed form).
    pub(super) fn unused() -> Self {
        Self {
            inv_h: 0.0,
            h: 0.0,
            nodes: [[0.0; 2]; INTERVALS + 1],
            usable: [false; INTERVALS],
        }
    }

    /// Nodes over [0, hi] from `f(s) = (value, slope)`; every interval
    /// starts unused.
    pub(super) fn tabulate(hi: f64, f: impl Fn(f64) -> (f64, f64)) -> Self {
        let h = hi / INTERVALS as f64;
        let mut nodes = [[0.0; 2]; INTERVALS + 1];
        for (k, node) in nodes.iter_mut().enumerate() {
            let (v, dv) = f(k as f64 * h);
            *node = [v, dv];
        }
        Self {
            inv_h: 1.0 / h,
            h,
            nodes,
            usable: [false; INTERVALS],
        }
    }

    /// Interval k's left end and width.
    pub(super) fn interval(&self, k: usize) -> (f64, f64) {
        (k as f64 * self.h, self.h)
    }

    pub(super) fn allow(&mut self, k: usize) {
        self.usable[k] = true;
    }

    /// Fraction of the intervals in use.
    pub(super) fn coverage(&self) -> f64 {
        self.usable.iter().filter(|&&u| u).count() as f64 / INTERVALS as f64
    }

    /// The interpolated value at s, or None outside the usable intervals.
    #[inline]
    pub(super) fn at(&self, s: f64) -> Option<f64> {
        let u = s * self.inv_h;
        // Refuses NaN and negative s (the cast below would take both to 0).
        if u.is_nan() || u < 0.0 {
            return None;
        }
        let k = u as usize;
        if k >= INTERVALS || !self.usable[k] {
            return None;
        }
        Some(self.hermite(k, u - k as f64))
    }

    /// The cubic Hermite interpolant on interval k at local t ∈ [0, 1]
    /// (value and slope matched at both ends).
    pub(super) fn hermite(&self, k: usize, t: f64) -> f64 {
        let ([y0, d0], [y1, d1]) = (self.nodes[k], self.nodes[k + 1]);
        let (m0, m1) = (d0 * self.h, d1 * self.h);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = 3.0 * t2 - 2.0 * t3;
        let h11 = t3 - t2;
        h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_is_exact_for_cubics_and_refuses_what_is_not_allowed() {
        let f = |s: f64| {
            (
                1.0 + s - 2.0 * s * s + 0.5 * s * s * s,
                1.0 - 4.0 * s + 1.5 * s * s,
            )
        };
        let mut t = SeedTable::tabulate(2.0, f);
        assert_eq!(t.at(0.7), None);
        for k in 0..INTERVALS {
            t.allow(k);
        }
        for s in [0.0, 0.013, 0.7, 1.234, 1.999] {
            assert!((t.at(s).unwrap() - f(s).0).abs() < 1e-14, "{s}");
        }
        assert_eq!(t.at(2.0), None);
        assert_eq!(t.at(-0.1), None);
        assert_eq!(t.at(f64::NAN), None);
        assert_eq!(SeedTable::unused().at(0.5), None);
    }
}
