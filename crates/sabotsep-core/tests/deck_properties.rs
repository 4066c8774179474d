//! Property tests of the deck reader and writer: random valid decks round-trip
//! value for value, and random byte mutations of the Table 1 decks give a deck
//! or a clean error, never a panic.

use std::collections::BTreeMap;

use proptest::prelude::*;
use sabotsep_core::deck::{field_map, Deck, Layout, COMMON_LINES};

fn fixture(name: &str) -> Vec<u8> {
    let path = format!(
        "{}/../../python/sabotsep/examples/{name}.deck",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(path).expect("fixture deck")
}

/// A value a field of this name accepts, drawn from `u` in [0, 1).
fn value_for(name: &str, u: f64) -> f64 {
    match name {
        "phiz" => 1.0 + 89.0 * u,
        "thetb" | "thetf" => 1.0 + 178.0 * u,
        n if n.starts_with("thetf_") => 1.0 + 178.0 * u,
        "gamma" => 1.01 + u,
        "iyz" | "spin" | "zbar" | "xoff" | "zsep" | "zbase" | "start_time" => (u - 0.5) * 1e-2,
        "rk_order" => (1.0 + 8.0 * u).floor(),
        n if n.starts_with("unknown_") => (u - 0.5) * 1e4,
        _ => 1e-6 + u, // positive quantities
    }
}

/// Text for a value in one of the forms decks use.
fn render(v: f64, style: u8, integer: bool) -> String {
    if integer {
        return format!("{}", v as i64);
    }
    match style % 4 {
        0 => format!("{v:.16E}"),
        1 => format!("{v}"),
        2 => format!("{v:e}").replace('e', "D"),
        _ => format!("{v:.6}"),
    }
}

fn random_deck(layout: Layout, segments: usize, us: &[f64], styles: &[u8]) -> String {
    let specs = field_map(layout, segments);
    let mut k = 0;
    let mut next = || {
        k += 1;
        (us[k % us.len()], styles[k % styles.len()])
    };
    let mut lines = Vec::new();
    for (i, line) in specs.iter().enumerate() {
        let mut tokens = Vec::new();
        for (j, spec) in line.iter().enumerate() {
            let (u, style) = next();
            let integer = (14..=COMMON_LINES).contains(&i);
            let v = match spec.name.as_str() {
                "n_segments" => segments as f64,
                "r1" => 0.01,
                "outer_radius" => 0.05 + 0.01 * u,
                "end_time" => 1e-2 + u, // after any start_time drawn (|t0| ≤ 5e-3)
                "rk_order" => value_for("rk_order", u),
                "iyy" | "izz" => 1e-3 + u,
                "iyz" => (u - 0.5) * 1e-3, // |Iyz| ≤ 5e-4 keeps Iyy Izz > Iyz²
                _ if i == COMMON_LINES + 2 => 0.01 * (j as f64 + 1.0) + 0.005 * u,
                _ if integer => (u * 10.0).floor(),
                name => value_for(name, u),
            };
            tokens.push(render(v, style, integer));
        }
        lines.push(tokens.join(if styles[i % styles.len()].is_multiple_of(2) {
            "\t"
        } else {
            "  "
        }));
    }
    lines.join("\n") + "\n"
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn random_valid_decks_round_trip(
        original in any::<bool>(),
        segments in 1usize..=3,
        us in prop::collection::vec(0.0f64..1.0, 64),
        styles in prop::collection::vec(any::<u8>(), 64),
    ) {
        let layout = if original { Layout::Original } else { Layout::Modified };
        let segments = if original { 1 } else { segments };
        let text = random_deck(layout, segments, &us, &styles);
        let deck = Deck::parse(&text, None).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(deck.layout, layout);
        // Writer then reader: every token and value survives.
        let again = Deck::parse(&deck.to_text(), None).unwrap();
        prop_assert_eq!(&again.lines, &deck.lines);
        // Composing from the named values alone (over Table 1) gives the same values.
        let composed = Deck::compose(
            layout,
            &deck.values(),
            (&deck.scoop_angles(), &deck.scoop_radii()),
            &Deck::table1_modified(),
        ).unwrap();
        let want: BTreeMap<String, f64> = deck.values();
        prop_assert_eq!(composed.values(), want);
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Bytes biased to those that matter to the reader.
    let byte = prop_oneof![
        any::<u8>(),
        prop::sample::select(b"0123456789.-+eEdD\t\n ,".to_vec()),
    ];
    prop_oneof![
        (any::<usize>(), byte.clone()).prop_map(|(i, b)| Mutation::Replace(i, b)),
        (any::<usize>(), byte).prop_map(|(i, b)| Mutation::Insert(i, b)),
        any::<usize>().prop_map(Mutation::Delete),
    ]
}

fn apply(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let n = bytes.len().max(1);
        match *m {
            Mutation::Replace(i, b) if !bytes.is_empty() => bytes[i % n] = b,
            Mutation::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Mutation::Delete(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            _ => {}
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn mutated_decks_never_panic(
        modified in any::<bool>(),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let base = fixture(if modified { "modified" } else { "original" });
        let bytes = apply(base, &mutations);
        // Ok or a clean error; when Ok, the deck writes and reads back.
        if let Ok(deck) = Deck::parse_bytes(&bytes, None) {
            let again = Deck::parse(&deck.to_text(), Some(deck.layout));
            prop_assert!(again.is_ok(), "{:?}", again);
        } else if let Err(e) = Deck::parse_bytes(&bytes, None) {
            prop_assert!(!e.to_string().is_empty());
        }
    }
}
