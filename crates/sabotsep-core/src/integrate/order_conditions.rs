//! Butcher's order conditions from rooted trees (model.md §3.2): the order a
//! tableau's weights actually have, so that a declared order is checked.

use std::sync::OnceLock;

/// Highest tree order generated: declared orders up to one less are
/// checkable (the next order must be shown to fail). 7,813 trees.
pub const MAX_TREE_ORDER: usize = 12;

/// A residual counts as zero within this many ulps of its rounding bound
/// (model.md §3.2).
const ROUNDING_ULPS: f64 = 64.0;

/// A rooted tree: its order |t|, density γ(t) and its subtrees (indices into
/// the list of all trees, which holds every subtree before its parents).
#[derive(Debug, Clone)]
pub struct Tree {
    pub order: usize,
    pub gamma: f64,
    pub children: Vec<usize>,
}

/// Every rooted tree up to [`MAX_TREE_ORDER`], each once, in non-decreasing
/// order (generated once per process).
pub fn rooted_trees() -> &'static [Tree] {
    static TREES: OnceLock<Vec<Tree>> = OnceLock::new();
    TREES.get_or_init(|| generate(MAX_TREE_ORDER))
}

/// A tree of order n is a multiset of subtrees whose orders sum to n − 1,
/// enumerated with non-decreasing subtree indices; γ = n Π γ(subtrees).
fn generate(max_order: usize) -> Vec<Tree> {
    let mut trees = vec![Tree {
        order: 1,
        gamma: 1.0,
        children: vec![],
    }];
    for n in 2..=max_order {
        let mut found = Vec::new();
        multisets(&trees, n - 1, 0, &mut Vec::new(), &mut found);
        for children in found {
            let gamma = n as f64 * children.iter().map(|&c| trees[c].gamma).product::<f64>();
            trees.push(Tree {
                order: n,
                gamma,
                children,
            });
        }
    }
    trees
}

fn multisets(
    trees: &[Tree],
    remaining: usize,
    min_index: usize,
    stack: &mut Vec<usize>,
    out: &mut Vec<Vec<usize>>,
) {
    if remaining == 0 {
        out.push(stack.clone());
        return;
    }
    // The trees are in non-decreasing order: none past the first too large fits.
    for (i, tree) in trees.iter().enumerate().skip(min_index) {
        if tree.order > remaining {
            break;
        }
        stack.push(i);
        multisets(trees, remaining - tree.order, i, stack, out);
        stack.pop();
    }
}

/// Elementary weights Φ(t) (a vector over the stages) of every tree up to
/// `max_order` for the s-stage A (row-major s×s, strictly lower):
/// Φ(leaf) = 1, Φ(t) = Π_subtrees A·Φ(subtree). With `magnitude`, |A|
/// replaces A: Σ|w|Φ_{|A|} bounds the residual's rounding.
fn elementary_weights(s: usize, a: &[f64], max_order: usize, magnitude: bool) -> Vec<Vec<f64>> {
    let coef = |i: usize, j: usize| {
        let v = a[i * s + j];
        if magnitude {
            v.abs()
        } else {
            v
        }
    };
    let trees = rooted_trees();
    let count = trees.iter().take_while(|t| t.order <= max_order).count();
    let mut phi: Vec<Vec<f64>> = Vec::with_capacity(count);
    let mut a_phi: Vec<Vec<f64>> = Vec::with_capacity(count);
    for tree in &trees[..count] {
        let mut v = vec![1.0; s];
        for &c in &tree.children {
            for (vi, ai) in v.iter_mut().zip(&a_phi[c]) {
                *vi *= ai;
            }
        }
        let av = (0..s)
            .map(|i| (0..i).map(|j| coef(i, j) * v[j]).sum())
            .collect();
        phi.push(v);
        a_phi.push(av);
    }
    phi
}

/// Per order 1..=max_order: the largest |Σ w Φ(t) − 1/γ(t)| over the trees
/// of that order, in units of the rounding bound
/// 64 ε (1 + Σ|w| Φ_{|A|}(t)); index 0 is unused. Below 1 the order's
/// conditions hold.
pub fn scaled_residuals(s: usize, a: &[f64], w: &[f64], max_order: usize) -> Vec<f64> {
    let phi = elementary_weights(s, a, max_order, false);
    let phi_abs = elementary_weights(s, a, max_order, true);
    let mut scaled = vec![0.0f64; max_order + 1];
    for ((tree, p), pa) in rooted_trees().iter().zip(&phi).zip(&phi_abs) {
        let sum: f64 = w.iter().zip(p).map(|(x, y)| x * y).sum();
        let bound: f64 = w.iter().zip(pa).map(|(x, y)| x.abs() * y).sum();
        let res = (sum - 1.0 / tree.gamma).abs();
        let o = tree.order;
        scaled[o] = scaled[o].max(res / (ROUNDING_ULPS * f64::EPSILON * (1.0 + bound)));
    }
    scaled
}

/// The order of the weights `w` on the stages `a` (row-major s×s): the
/// largest p ≤ `max_order` such that every tree up to order p is satisfied
/// (0 when even Σ w = 1 fails).
pub fn order_of(s: usize, a: &[f64], w: &[f64], max_order: usize) -> u32 {
    let scaled = scaled_residuals(s, a, w, max_order);
    (1..=max_order).take_while(|&o| scaled[o] < 1.0).count() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classical_rk4_has_order_four() {
        // Kutta 1901: c = (0, 1/2, 1/2, 1), b = (1, 2, 2, 1)/6
        let mut a = vec![0.0; 16];
        a[4] = 0.5;
        a[2 * 4 + 1] = 0.5;
        a[3 * 4 + 2] = 1.0;
        let b = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];
        assert_eq!(order_of(4, &a, &b, 8), 4);
        // the midpoint rule's weights on the same stages: order 2
        let mid = [0.0, 1.0, 0.0, 0.0];
        assert_eq!(order_of(4, &a, &mid, 8), 2);
    }
}
