//! The two decks of Table 1 (Guillot & Reinecke 1995): field map against the
//! paper's Table 2, layout detection, lossless round trip, clean errors.

use std::collections::BTreeMap;

use sabotsep_core::deck::{Deck, DeckError, Layout};

fn fixture(name: &str) -> String {
    let path = format!(
        "{}/../../python/sabotsep/examples/{name}.deck",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("fixture deck")
}

/// Replace line `line` (1-based) of a deck text.
fn with_line(text: &str, line: usize, new: &str) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    lines[line - 1] = new;
    lines.join("\n") + "\n"
}

#[test]
fn layouts_are_detected() {
    assert_eq!(
        Deck::parse(&fixture("original"), None).unwrap().layout,
        Layout::Original
    );
    assert_eq!(
        Deck::parse(&fixture("modified"), None).unwrap().layout,
        Layout::Modified
    );
}

#[test]
fn modified_deck_fields_match_table_2() {
    // Reference: Table 2 (HVP_009) and READING-THE-PAPER §3, typed from the paper.
    let d = Deck::parse(&fixture("modified"), None).unwrap();
    let table2 = [
        ("em", 0.003125, 1e-3),
        ("ixx", 3.877387e-5, 1e-9),
        ("iyy", 3.928597e-5, 1e-9),
        ("izz", 1.417677e-6, 1e-9),
        ("iyz", 8.879214e-7, 1e-9),
        ("ebar", 0.0353, 1e-9),
        ("spin", 0.0, 0.0),
        ("phiz", 45.0, 0.0),
        ("thetb", 137.0, 0.0),
        ("r1", 0.009875, 1e-12),
        ("outer_radius", 0.057083, 1e-12),
        ("zbar", 0.190992, 1e-5),
        ("xoff", 0.083875, 0.0),
        ("zsep", 0.108333, 1e-9),
        ("zbase", -0.190992, 1e-5),
        ("gamma", 1.4, 0.0),
        ("p_inf", 1058.0, 0.0),
        ("rho_inf", 1.18305e-3, 1e-12),
        ("a_inf", 1120.0, 0.0),
    ];
    for (name, want, rtol) in table2 {
        let got = d.value(name).unwrap_or_else(|| panic!("{name} missing"));
        assert!(
            (got - want).abs() <= rtol * want.abs(),
            "{name}: deck {got}, Table 2 {want}"
        );
    }
    assert_eq!(d.scoop_angles(), vec![90.0, 160.0]); // THETF1, THETF2
    assert_eq!(d.scoop_radii(), vec![0.009875, 0.028267, 0.057083]); // R1..R3
                                                                     // 380 torr in lbf/ft²: 380/760 atm * 2116.2166 lbf/ft² = 1058.108
    assert!((d.value("p_inf").unwrap() - 380.0 / 760.0 * 2116.2166).abs() < 0.2);
}

#[test]
fn original_deck_holds_one_cone_at_370_torr() {
    let d = Deck::parse(&fixture("original"), None).unwrap();
    assert_eq!(d.value("thetf"), Some(150.0)); // "the front scoop angle (150.0)", §6
    assert_eq!(d.scoop_angles(), vec![150.0]);
    assert_eq!(d.scoop_radii(), vec![0.009875, 0.057083]);
    // 370 torr = 1030.15 lbf/ft² (READING-THE-PAPER §1)
    assert!((d.value("p_inf").unwrap() - 370.0 / 760.0 * 2116.2166).abs() < 0.2);
    assert_eq!(d.value("rk_order"), Some(5.0));
    assert!(d.carried_lines().is_empty());
}

#[test]
fn both_decks_round_trip_byte_for_byte() {
    for name in ["original", "modified"] {
        let text = fixture(name);
        let deck = Deck::parse(&text, None).unwrap();
        assert_eq!(deck.to_text(), text, "{name}");
    }
}

#[test]
fn compose_over_a_deck_with_its_own_values_reproduces_it() {
    for name in ["original", "modified"] {
        let deck = Deck::parse(&fixture(name), None).unwrap();
        // Values perturbed by one ulp-level conversion error keep their text.
        let values: BTreeMap<String, f64> = deck
            .values()
            .into_iter()
            .map(|(k, v)| (k, v * (1.0 + 1e-15)))
            .collect();
        let out = Deck::compose(
            deck.layout,
            &values,
            (&deck.scoop_angles(), &deck.scoop_radii()),
            &deck,
        )
        .unwrap();
        assert_eq!(out.to_text(), fixture(name), "{name}");
    }
}

#[test]
fn compose_changes_only_what_changed() {
    let base = Deck::parse(&fixture("modified"), None).unwrap();
    let values = BTreeMap::from([("p_inf".to_string(), 1202.0)]);
    let out = Deck::compose(
        Layout::Modified,
        &values,
        (&[10.0, 90.0, 160.0], &[0.0142, 0.02105, 0.03092, 0.05567]),
        &base,
    )
    .unwrap();
    assert_eq!(out.value("p_inf"), Some(1202.0));
    assert_eq!(out.value("n_segments"), Some(3.0));
    assert_eq!(out.scoop_radii(), vec![0.0142, 0.02105, 0.03092, 0.05567]);
    assert_eq!(out.text("em"), base.text("em"));
    let changed: usize = out
        .lines
        .iter()
        .zip(&base.lines)
        .take(17)
        .map(|(a, b)| a.iter().zip(b).filter(|(x, y)| x != y).count())
        .sum();
    assert_eq!(changed, 1, "only p_inf differs on lines 1..17");
}

#[test]
fn original_to_modified_layout_moves_the_scoop_angle() {
    let base = Deck::parse(&fixture("original"), None).unwrap();
    let out = Deck::compose(
        Layout::Modified,
        &BTreeMap::new(),
        (&[150.0], &[0.009875, 0.057083]),
        &base,
    )
    .unwrap();
    assert_eq!(out.lines[4].len(), 3);
    assert_eq!(out.lines[17], vec!["1"]);
    assert_eq!(out.scoop_angles(), vec![150.0]);
    let err = Deck::compose(
        Layout::Original,
        &BTreeMap::new(),
        (&[90.0, 160.0], &[0.01, 0.02, 0.05]),
        &base,
    )
    .unwrap_err();
    assert!(err.to_string().contains("one scoop segment"), "{err}");
}

fn expect_err(text: &str, layout: Option<Layout>) -> DeckError {
    Deck::parse(text, layout).expect_err("malformed deck must be rejected")
}

#[test]
fn malformed_decks_name_line_and_field() {
    let good = fixture("modified");
    let lines: Vec<&str> = good.lines().collect();

    let missing = lines[..12].join("\n");
    let e = expect_err(&missing, None);
    assert!(matches!(e, DeckError::MissingLine { line: 13, .. }), "{e}");
    assert!(e.to_string().contains("zbase gamma p_inf"), "{e}");

    let e = expect_err(&with_line(&good, 1, "3.125E-03 abc 3.9E-05"), None);
    assert_eq!(
        e,
        DeckError::NotANumber {
            line: 1,
            position: 2,
            field: "ixx".into(),
            text: "abc".into()
        }
    );

    let e = expect_err(&with_line(&good, 19, "90.0 160.0 170.0"), None);
    assert!(
        matches!(
            e,
            DeckError::WrongCount {
                line: 19,
                expected: 2,
                got: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = expect_err(&with_line(&good, 20, "0.009875 0.057083"), None);
    assert!(
        matches!(
            e,
            DeckError::WrongCount {
                line: 20,
                expected: 3,
                got: 2,
                ..
            }
        ),
        "{e}"
    );

    let e = expect_err(&with_line(&good, 5, "45.0 190.0 0.3125"), None);
    assert!(e.to_string().contains("thetb"), "{e}");
    assert!(
        matches!(
            e,
            DeckError::OutOfRange {
                line: 5,
                position: 2,
                ..
            }
        ),
        "{e}"
    );

    let e = expect_err(&with_line(&good, 1, "-3.125E-03 3.8E-05 3.9E-05"), None);
    assert!(
        e.to_string().contains("em") && e.to_string().contains("positive"),
        "{e}"
    );

    let e = expect_err(&with_line(&good, 18, "4"), None);
    assert!(e.to_string().contains("n_segments"), "{e}");
    let e = expect_err(&with_line(&good, 18, "2.0"), None);
    assert!(e.to_string().contains("integer"), "{e}");

    let e = expect_err(&with_line(&good, 20, "0.009875 0.06 0.057083"), None);
    assert!(matches!(e, DeckError::Inconsistent { line: 20, .. }), "{e}");

    let e = expect_err(&with_line(&good, 14, "1.18305E-03 NaN 1.0"), None);
    assert!(
        matches!(
            e,
            DeckError::NotANumber {
                line: 14,
                position: 2,
                ..
            }
        ),
        "{e}"
    );

    let e = expect_err(&good, Some(Layout::Original));
    assert!(
        matches!(
            e,
            DeckError::LayoutMismatch {
                got: 3,
                expected: 4,
                ..
            }
        ),
        "{e}"
    );

    let short = lines[..17].join("\n");
    let e = expect_err(&short, None);
    assert!(matches!(e, DeckError::MissingLine { line: 18, .. }), "{e}");

    let e = Deck::parse_bytes(&[0x33, 0xff, 0x0a], None).unwrap_err();
    assert_eq!(e, DeckError::NotText { offset: 1 });
}

#[test]
fn trailing_lines_are_carried() {
    let text = fixture("original") + "2.9034E-03\t6.5799E-03\t4.20632E-02\n";
    let deck = Deck::parse(&text, None).unwrap();
    assert_eq!(deck.carried_lines().len(), 1);
    let out = Deck::compose(
        Layout::Original,
        &BTreeMap::new(),
        (&[150.0], &[0.009875, 0.057083]),
        &deck,
    )
    .unwrap();
    assert_eq!(
        out.to_text().lines().last(),
        Some("2.9034E-03\t6.5799E-03\t4.20632E-02\t\t\t")
    );
}
