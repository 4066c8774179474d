//! The built-in tables (model.md §3.2): Fehlberg's pairs from
//! `data/tableaus`, Dormand-Prince 5(4), Verner 6(5) and DOP853 8(5,3)
//! from `tables/`; and the driver's own pair for short steps between
//! switches, Bogacki-Shampine 3(2) (model.md §3.9).

use super::tableau::{Tableau, TableauError};
use std::sync::OnceLock;

const BUILTIN_JSON: [(&str, &str); 10] = [
    ("rkf12", include_str!("../../data/tableaus/rkf12.json")),
    ("rkf23", include_str!("../../data/tableaus/rkf23.json")),
    ("rkf45", include_str!("../../data/tableaus/rkf45.json")),
    ("rkf56", include_str!("../../data/tableaus/rkf56.json")),
    ("rkf67", include_str!("../../data/tableaus/rkf67.json")),
    ("rkf78", include_str!("../../data/tableaus/rkf78.json")),
    ("rkf89", include_str!("../../data/tableaus/rkf89.json")),
    ("dopri54", include_str!("tables/dopri54.json")),
    ("vern65", include_str!("tables/vern65.json")),
    ("dop853", include_str!("tables/dop853.json")),
];

/// Names of the built-in tables, lowest order first.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN_JSON.iter().map(|(name, _)| *name).collect()
}

/// A built-in table by its short name ("rkf78", "dopri54", ...). Each is
/// parsed and validated on its first use in a process (its order check
/// costs more than a whole trajectory, and a run needs one table), then
/// cloned.
pub fn builtin(name: &str) -> Result<Tableau, TableauError> {
    static PARSED: [OnceLock<Result<Tableau, TableauError>>; BUILTIN_JSON.len()] =
        [const { OnceLock::new() }; BUILTIN_JSON.len()];
    match BUILTIN_JSON.iter().position(|(key, _)| *key == name) {
        Some(i) => PARSED[i]
            .get_or_init(|| Tableau::from_json_str(BUILTIN_JSON[i].1))
            .clone(),
        None => Err(TableauError::UnknownBuiltin {
            name: name.to_string(),
            known: builtin_names().join(", "),
        }),
    }
}

/// The pair the driver takes a short step between two nearby switches
/// with (model.md §3.9, *Short steps*): not a method a case names.
pub(crate) fn short_step_pair() -> &'static Tableau {
    static PARSED: OnceLock<Tableau> = OnceLock::new();
    PARSED.get_or_init(|| {
        Tableau::from_json_str(include_str!("tables/bs32.json"))
            .expect("the shipped Bogacki-Shampine table is valid")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_and_validates() {
        for name in builtin_names() {
            let t = builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(t.key(), name);
        }
        let short = short_step_pair();
        assert_eq!((short.stages(), short.fsal()), (4, true));
        assert!(matches!(
            builtin("rk4"),
            Err(TableauError::UnknownBuiltin { .. })
        ));
    }
}
