//! Order conditions (model.md §3.2). The library's rooted trees are checked
//! against the published counts (OEIS A000081) and known densities; every
//! shipped table satisfies its declared orders (the load-time check) and
//! misses the next order by far more than rounding (checked here with plain
//! residuals); a table whose declared orders its coefficients do not have
//! is refused with the orders found.

use sabotsep_core::integrate::order_conditions::{rooted_trees, Tree};
use sabotsep_core::integrate::{builtin, builtin_names, ErrorEstimate, Tableau, TableauError};

#[test]
fn tree_counts_match_oeis_a000081() {
    let trees = rooted_trees();
    let counts: Vec<usize> = (1..=12)
        .map(|n| trees.iter().filter(|t| t.order == n).count())
        .collect();
    assert_eq!(
        counts,
        vec![1, 1, 2, 4, 9, 20, 48, 115, 286, 719, 1842, 4766]
    );
    let gammas = |n: usize| -> Vec<f64> {
        let mut g: Vec<f64> = trees
            .iter()
            .filter(|t| t.order == n)
            .map(|t| t.gamma)
            .collect();
        g.sort_by(f64::total_cmp);
        g
    };
    // order 4 (HNW I Table II.2.2): bushy 4, 8, 12, tall 24
    assert_eq!(gammas(4), vec![4.0, 8.0, 12.0, 24.0]);
    // the tall tree of order n has γ = n!
    assert_eq!(gammas(5).last(), Some(&120.0));
}

/// |Σ w Φ(t) − 1/γ(t)| largest over the trees of each order up to `max`.
fn plain_residuals(tab: &Tableau, w: &[f64], trees: &[Tree], max: usize) -> Vec<f64> {
    let s = tab.stages();
    let mut a_phi: Vec<Vec<f64>> = Vec::new();
    let mut worst = vec![0.0f64; max + 1];
    for tree in trees.iter().take_while(|t| t.order <= max) {
        let mut phi = vec![1.0; s];
        for &c in &tree.children {
            for (p, x) in phi.iter_mut().zip(&a_phi[c]) {
                *p *= x;
            }
        }
        let sum: f64 = w.iter().zip(&phi).map(|(a, b)| a * b).sum();
        let o = tree.order;
        worst[o] = worst[o].max((sum - 1.0 / tree.gamma).abs());
        a_phi.push(
            (0..s)
                .map(|i| (0..i).map(|j| tab.a(i, j) * phi[j]).sum())
                .collect(),
        );
    }
    worst
}

#[test]
fn every_shipped_table_has_its_orders_and_no_more() {
    let trees = rooted_trees();
    // The driver's short-step pair (model.md §3.9) is shipped beside them.
    let short = include_str!("../src/integrate/tables/bs32.json");
    let tables = builtin_names()
        .into_iter()
        .map(|name| (name, builtin(name).unwrap()))
        .chain([("bs32", Tableau::from_json_str(short).unwrap())]);
    for (name, tab) in tables {
        let mut rows = vec![
            ("b", tab.b().to_vec(), tab.order_b() as usize),
            ("bhat", tab.bhat().to_vec(), tab.order_bhat() as usize),
        ];
        if let ErrorEstimate::Combined853 { bhat2, order_bhat2 } = tab.estimate() {
            rows.push(("bhat2", bhat2.clone(), *order_bhat2 as usize));
        }
        for (label, w, p) in rows {
            let r = plain_residuals(&tab, &w, trees, p + 1);
            for (order, res) in r.iter().enumerate().take(p + 1).skip(1) {
                assert!(
                    *res < 1e-10,
                    "{name} {label}: order-{order} trees violated by {res:e} (order {p})"
                );
            }
            assert!(
                r[p + 1] > 1e-8,
                "{name} {label}: satisfies order {} too ({:e}); declared {p}",
                p + 1,
                r[p + 1]
            );
        }
    }
}

/// rkf23's coefficients with other declared orders, as a user's file.
fn rkf23_declared(b: u32, bhat: u32) -> Result<Tableau, TableauError> {
    let text = include_str!("../data/tableaus/rkf23.json")
        .replacen("\"order_main_b\": 2", &format!("\"order_main_b\": {b}"), 1)
        .replacen(
            "\"order_embedded_bhat\": 3",
            &format!("\"order_embedded_bhat\": {bhat}"),
            1,
        );
    Tableau::from_json_str(&text)
}

#[test]
fn declared_orders_the_coefficients_lack_are_refused_with_the_orders_found() {
    assert!(rkf23_declared(2, 3).is_ok());
    let err = rkf23_declared(7, 8).unwrap_err();
    assert_eq!(
        err,
        TableauError::OrderConditions {
            declared: "b = 7, bhat = 8".into(),
            found: "b = 2, bhat = 3".into(),
        }
    );
    assert!(err.to_string().contains("b = 2, bhat = 3"), "{err}");
    // declaring less than the coefficients have is refused too: the step
    // controller's exponent comes from the declared orders
    assert!(matches!(
        rkf23_declared(1, 3),
        Err(TableauError::OrderConditions { .. })
    ));
    // orders beyond the generated trees cannot be checked
    assert!(matches!(
        rkf23_declared(2, 12),
        Err(TableauError::Orders { .. })
    ));
}

#[test]
fn dop853_second_embedded_order_is_checked() {
    let text = include_str!("../src/integrate/tables/dop853.json");
    assert!(Tableau::from_json_str(text).is_ok());
    let wrong = text.replacen(
        "\"order_embedded_bhat2\": 3",
        "\"order_embedded_bhat2\": 4",
        1,
    );
    assert_eq!(
        Tableau::from_json_str(&wrong).unwrap_err(),
        TableauError::OrderConditions {
            declared: "bhat2 = 4".into(),
            found: "bhat2 = 3".into(),
        }
    );
    let no_rule = text.replacen("\"error_rule\": \"combined_853\",", "", 1);
    assert!(matches!(
        Tableau::from_json_str(&no_rule),
        Err(TableauError::ErrorRule { .. })
    ));
}
