//! Failures are typed, name the quantity, and keep the partial solution
//! (model.md §3.3); invalid tableau files are refused entry by entry.

mod common_problems;

use common_problems::{Exponential, Kepler};
use sabotsep_core::integrate::{
    builtin, solve, Atol, OdeSystem, Options, RhsError, SolveError, Tableau, TableauError,
};

/// y' = 1/(1 − t): blows up at t = 1.
struct Blowup;

impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        f[0] = 1.0 / (1.0 - t).powi(2);
        Ok(())
    }
}

/// Returns NaN beyond t_bad, or once `nan_once` is set, a single NaN.
struct NanRhs {
    t_bad: f64,
    nan_once: bool,
    calls_nan: usize,
}

impl OdeSystem for NanRhs {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
        f[0] = -y[0];
        if self.nan_once && t > 0.5 && self.calls_nan == 0 {
            self.calls_nan += 1;
            f[0] = f64::NAN;
        }
        if t > self.t_bad {
            f[0] = f64::NAN;
        }
        Ok(())
    }
}

#[test]
fn h_min_hit_gives_typed_error_and_partial_solution() {
    let tab = builtin("rkf45").unwrap();
    let opts = Options {
        h_min: 1e-6,
        ..Options::default()
    };
    let fail = solve(&mut Blowup, &tab, (0.0, 2.0), &[1.0], &opts).unwrap_err();
    match fail.error {
        SolveError::StepTooSmall {
            t,
            h,
            h_min,
            component,
        } => {
            assert!(t < 1.0 && t > 0.9, "t = {t}");
            assert!(h < h_min && h_min == 1e-6);
            assert_eq!(component, 0);
        }
        e => panic!("unexpected {e}"),
    }
    assert!(fail.partial.t.len() > 5);
    assert_eq!(fail.partial.t.len(), fail.partial.y.len());
    assert!(fail.to_string().contains("below the minimum"));
}

#[test]
fn max_steps_hit_gives_typed_error_and_partial_solution() {
    let tab = builtin("rkf45").unwrap();
    let opts = Options {
        max_steps: 20,
        rtol: 1e-10,
        atol: Atol::Scalar(1e-10),
        ..Options::default()
    };
    let y0 = [0.4, 0.0, 0.0, 2.0];
    let fail = solve(&mut Kepler, &tab, (0.0, 100.0), &y0, &opts).unwrap_err();
    assert!(matches!(
        fail.error,
        SolveError::MaxSteps { max_steps: 20, .. }
    ));
    let n = fail.partial.n_steps + fail.partial.n_rejected;
    assert_eq!(n, 20);
    assert_eq!(fail.partial.t.len(), fail.partial.n_steps + 1);
    let t_last = *fail.partial.t.last().unwrap();
    assert!(t_last > 0.0 && t_last < 100.0);
}

#[test]
fn a_single_nan_stage_is_rejected_and_retried() {
    let tab = builtin("rkf45").unwrap();
    let mut sys = NanRhs {
        t_bad: f64::INFINITY,
        nan_once: true,
        calls_nan: 0,
    };
    let sol = solve(&mut sys, &tab, (0.0, 2.0), &[1.0], &Options::default()).unwrap();
    assert_eq!(sys.calls_nan, 1);
    assert!(sol.n_rejected >= 1);
    assert!((sol.y_last().unwrap()[0] - (-2f64).exp()).abs() < 1e-5);
}

#[test]
fn persistent_nan_is_reported_with_time_and_component() {
    let tab = builtin("rkf78").unwrap();
    let mut sys = NanRhs {
        t_bad: 1.0,
        nan_once: false,
        calls_nan: 0,
    };
    let fail = solve(&mut sys, &tab, (0.0, 2.0), &[1.0], &Options::default()).unwrap_err();
    match fail.error {
        SolveError::NonFinite { t, component, .. } => {
            assert!((t - 1.0).abs() < 1e-6 && t <= 1.0, "t = {t}");
            assert_eq!(component, 0);
        }
        e => panic!("unexpected {e}"),
    }
    assert!(*fail.partial.t.last().unwrap() <= 1.0);
}

#[test]
fn rhs_error_is_reported() {
    struct Failing;
    impl OdeSystem for Failing {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _y: &[f64], f: &mut [f64]) -> Result<(), RhsError> {
            if t > 0.25 {
                return Err(RhsError::new("density table exhausted"));
            }
            f[0] = 1.0;
            Ok(())
        }
    }
    let tab = builtin("rkf45").unwrap();
    let fail = solve(&mut Failing, &tab, (0.0, 1.0), &[0.0], &Options::default()).unwrap_err();
    assert!(matches!(fail.error, SolveError::Rhs { .. }));
    assert!(fail.to_string().contains("density table exhausted"));
}

/// Options, time span, initial state, and the quantity the error must name.
type InputCase = (Options, (f64, f64), Vec<f64>, &'static str);

#[test]
fn invalid_inputs_name_the_quantity() {
    let tab = builtin("rkf45").unwrap();
    let mut sys = Exponential::new(1.0);
    let cases: Vec<InputCase> = vec![
        (Options::default(), (0.0, 1.0), vec![1.0, 2.0], "y0 length"),
        (
            Options::default(),
            (0.0, 1.0),
            vec![f64::NAN],
            "y0 component",
        ),
        (Options::default(), (1.0, 1.0), vec![1.0], "t_span"),
        (
            Options {
                rtol: -1.0,
                ..Options::default()
            },
            (0.0, 1.0),
            vec![1.0],
            "rtol",
        ),
        (
            Options {
                atol: Atol::PerComponent(vec![1.0, 1.0]),
                ..Options::default()
            },
            (0.0, 1.0),
            vec![1.0],
            "atol length",
        ),
        (
            Options {
                h_max: 0.0,
                ..Options::default()
            },
            (0.0, 1.0),
            vec![1.0],
            "h_max",
        ),
        (
            Options {
                t_eval: Some(vec![0.5, 2.0]),
                ..Options::default()
            },
            (0.0, 1.0),
            vec![1.0],
            "t_eval",
        ),
    ];
    for (opts, span, y0, quantity) in cases {
        let fail = solve(&mut sys, &tab, span, &y0, &opts).unwrap_err();
        match &fail.error {
            SolveError::InvalidInput { quantity: q, .. } => assert_eq!(*q, quantity),
            e => panic!("{quantity}: unexpected {e}"),
        }
    }
}

const GOOD_TOML: &str = r#"
name = "Heun-Euler 2(1)"
key = "heun21"
order_main_b = 2
order_embedded_bhat = 1
c = ["0", "1"]
A = [[], ["1"]]
b = ["1/2", "1/2"]
bhat = ["1", "0"]
sources = ["HNW I, Table II.4.1"]
"#;

#[test]
fn user_table_from_toml_and_json_files() {
    let dir = std::env::temp_dir().join(format!("sabotsep-integrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml_path = dir.join("heun.toml");
    std::fs::write(&toml_path, GOOD_TOML).unwrap();
    let t = Tableau::from_file(&toml_path).unwrap();
    assert_eq!(
        (t.key(), t.stages(), t.order_b(), t.order_bhat()),
        ("heun21", 2, 2, 1)
    );
    // it integrates y' = y to second order
    let sol = solve(
        &mut Exponential::new(1.0),
        &t,
        (0.0, 1.0),
        &[1.0],
        &Options {
            propagate: sabotsep_core::integrate::Propagate::Higher,
            ..Options::default()
        },
    )
    .unwrap();
    assert!((sol.y_last().unwrap()[0] - 1f64.exp()).abs() < 1e-4);

    let json_path = dir.join("rkf45.json");
    std::fs::write(&json_path, include_str!("../data/tableaus/rkf45.json")).unwrap();
    assert_eq!(
        Tableau::from_file(&json_path).unwrap(),
        builtin("rkf45").unwrap()
    );
    // a byte-order mark in front of either format is accepted
    let bom_toml = dir.join("heun_bom.toml");
    std::fs::write(&bom_toml, format!("\u{feff}{GOOD_TOML}")).unwrap();
    assert_eq!(Tableau::from_file(&bom_toml).unwrap(), t);
    let bom_json = dir.join("rkf45_bom.json");
    let json = include_str!("../data/tableaus/rkf45.json");
    std::fs::write(&bom_json, format!("\u{feff}{json}")).unwrap();
    assert_eq!(
        Tableau::from_file(&bom_json).unwrap(),
        builtin("rkf45").unwrap()
    );
    let bad_ext = dir.join("table.txt");
    std::fs::write(&bad_ext, GOOD_TOML).unwrap();
    assert!(matches!(
        Tableau::from_file(&bad_ext),
        Err(TableauError::FileType { .. })
    ));
    assert!(matches!(
        Tableau::from_file(dir.join("missing.toml")),
        Err(TableauError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

fn edited(from: &str, to: &str) -> Result<Tableau, TableauError> {
    assert!(GOOD_TOML.contains(from), "test edit {from}");
    Tableau::from_toml_str(&GOOD_TOML.replacen(from, to, 1))
}

#[test]
fn each_validation_rule_names_the_entry() {
    use TableauError::*;
    let cases: Vec<(Result<Tableau, TableauError>, &str)> = vec![
        (
            edited("c = [\"0\", \"1\"]", "c = [\"0\", \"1\", \"1\"]"),
            "A has 2 entries, expected 3",
        ),
        (
            edited("b = [\"1/2\", \"1/2\"]", "b = [\"1/2\"]"),
            "b has 1 entries, expected 2",
        ),
        (
            edited("A = [[], [\"1\"]]", "A = [[], [\"1\", \"0.5\"]]"),
            "A[1][1] = 0.5 lies on or above",
        ),
        (
            edited("A = [[], [\"1\"]]", "A = [[], [\"0.9\"]]"),
            "row 1 of A sums to 0.9",
        ),
        (
            edited("b = [\"1/2\", \"1/2\"]", "b = [\"1/2\", \"0.4998\"]"),
            "b sums to 0.9998, expected 1",
        ),
        (
            edited("bhat = [\"1\", \"0\"]", "bhat = [\"1\", \"x\"]"),
            "bhat[1]",
        ),
        (
            edited("A = [[], [\"1\"]]", "A = [[], [\"1/0\"]]"),
            "A[1][0]",
        ),
        (
            edited("b = [\"1/2\", \"1/2\"]", "b = [\"1/2\", \"1e999\"]"),
            "b[1] = inf is not finite",
        ),
        (
            edited("order_embedded_bhat = 1", "order_embedded_bhat = 2"),
            "two different orders",
        ),
        (
            Tableau::from_json_str(&include_str!("../data/tableaus/rkf45.json").replacen(
                "\"fsal\": false",
                "\"fsal\": true",
                1,
            )),
            "declares fsal",
        ),
        (Tableau::from_toml_str("name = 3"), "not valid TOML"),
        (
            Tableau::from_json_str("{\"name\": \"x\"}"),
            "not valid JSON",
        ),
    ];
    for (result, needle) in cases {
        let err = result.expect_err(needle);
        let msg = err.to_string();
        assert!(
            msg.contains(needle),
            "message {msg:?} should contain {needle:?}"
        );
        assert!(!matches!(err, UnknownBuiltin { .. }));
    }
    assert!(matches!(builtin("rk99"), Err(UnknownBuiltin { .. })));
}
