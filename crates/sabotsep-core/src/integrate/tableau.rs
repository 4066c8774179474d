//! Butcher tableau of an explicit embedded pair, read and validated
//! (model.md §3.1, eqs. 23-27).

use std::path::Path;

use serde::Deserialize;
use thiserror::Error;

use super::number::Coefficient;
use super::order_conditions::{order_of, MAX_TREE_ORDER};

/// Relative tolerance of the row-sum and weight-sum checks: coefficients are
/// read as doubles, so exact identities hold only to rounding.
const SUM_TOL: f64 = 1e-12;

/// Why a tableau was refused; every variant names the offending entry.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableauError {
    #[error("cannot read tableau file {path}: {message}")]
    Io { path: String, message: String },
    #[error("tableau is not valid {format}: {message}")]
    Parse {
        format: &'static str,
        message: String,
    },
    #[error("unknown tableau file type \"{extension}\", expected .toml or .json")]
    FileType { extension: String },
    #[error("{entry} has {found} entries, expected {expected}")]
    Shape {
        entry: String,
        found: usize,
        expected: usize,
    },
    #[error("{entry}: {message}")]
    NotANumber { entry: String, message: String },
    #[error("{entry} = {value} is not finite")]
    NotFinite { entry: String, value: f64 },
    #[error("{entry} = {value} lies on or above the diagonal; an explicit tableau is strictly lower triangular")]
    NotLowerTriangular { entry: String, value: f64 },
    #[error("c[{index}] = {c} but row {index} of A sums to {row_sum}, expected equal")]
    RowSum { index: usize, c: f64, row_sum: f64 },
    #[error("{weights} sums to {sum}, expected 1")]
    WeightSum { weights: &'static str, sum: f64 },
    #[error(
        "orders b = {order_b}, bhat = {order_bhat}: expected two different orders from 1 to {max}"
    )]
    Orders {
        order_b: u32,
        order_bhat: u32,
        max: usize,
    },
    #[error("declared orders {declared} but the coefficients satisfy the order conditions to {found} (model.md §3.2)")]
    OrderConditions { declared: String, found: String },
    #[error("dense_output.rule = \"{rule}\": expected \"dop853\"")]
    DenseRule { rule: String },
    #[error("order_embedded_bhat2 = {order}: expected an order of at least 1 below the pair's lower order {lower}")]
    SecondOrder { order: u32, lower: u32 },
    #[error("error_rule = \"{rule}\": expected \"difference\" or \"combined_853\" (the latter with bhat2 and order_embedded_bhat2)")]
    ErrorRule { rule: String },
    #[error("tableau declares fsal but its last stage is not at c = 1 with A's last row equal to b or bhat")]
    Fsal,
    #[error("unknown built-in tableau \"{name}\", expected one of {known}")]
    UnknownBuiltin { name: String, known: String },
}

/// Keys of a tableau file (TOML or JSON), as in `data/tableaus/*.json`.
#[derive(Debug, Deserialize)]
struct TableauFile {
    name: String,
    key: Option<String>,
    order_main_b: u32,
    order_embedded_bhat: u32,
    fsal: Option<bool>,
    c: Vec<Coefficient>,
    #[serde(rename = "A")]
    a: Vec<Vec<Coefficient>>,
    b: Vec<Coefficient>,
    bhat: Vec<Coefficient>,
    /// A second embedded solution, for `error_rule = "combined_853"`.
    bhat2: Option<Vec<Coefficient>>,
    order_embedded_bhat2: Option<u32>,
    error_rule: Option<String>,
    dense_output: Option<DenseFile>,
    #[serde(default)]
    sources: Vec<String>,
}

/// The `dense_output` table of a file.
#[derive(Debug, Deserialize)]
struct DenseFile {
    rule: String,
    c: Vec<Coefficient>,
    #[serde(rename = "A")]
    a: Vec<Vec<Coefficient>>,
    d: Vec<Vec<Coefficient>>,
}

/// DOP853's continuous extension of order 7 (HNW I §II.6 and the code of
/// §II.10; model.md §3.5): after an accepted step of s stages, stage s is
/// f(t+h, y_new) and the extra stages s+1.. are formed like any other; the
/// four rows `d` weight all of them.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtendedDense {
    /// c of the extra stages.
    pub c: Vec<f64>,
    /// Row m lists the coefficients on stages 0..s+m (s + 1 + m entries).
    pub a: Vec<Vec<f64>>,
    /// Four rows over all s + 1 + extra stages.
    pub d: Vec<Vec<f64>>,
}

/// How a step's local error is estimated from the pair's solutions
/// (model.md §3.3).
#[derive(Debug, Clone, PartialEq)]
pub enum ErrorEstimate {
    /// The norm of h Σ (b_i − b̂_i) k_i (eq. 27).
    Difference,
    /// DOP853's estimate of the higher solution's error from two embedded
    /// ones: with E₁ = ‖h Σ (b − b̂) k‖ and E₂ = ‖h Σ (b − b̂₂) k‖, err =
    /// E₁² / √(E₁² + 0.01 E₂²), of order 2(p̂+1) − (p̂₂+1) (HNW I §II.10).
    Combined853 { bhat2: Vec<f64>, order_bhat2: u32 },
}

/// The weight given to E₂² in [`ErrorEstimate::Combined853`] (Hairer's code).
pub(crate) const COMBINED_853_WEIGHT: f64 = 0.01;

/// A validated explicit embedded Runge-Kutta pair.
///
/// `b` has order `order_b`, `bhat` order `order_bhat`; either may be the
/// higher one. The error estimate is h Σ (b_i − b̂_i) k_i (eq. 27).
#[derive(Debug, Clone, PartialEq)]
pub struct Tableau {
    name: String,
    key: String,
    source: String,
    stages: usize,
    c: Vec<f64>,
    /// Row-major s×s, zero on and above the diagonal.
    a: Vec<f64>,
    b: Vec<f64>,
    bhat: Vec<f64>,
    order_b: u32,
    order_bhat: u32,
    fsal: bool,
    estimate: ErrorEstimate,
    dense: Option<ExtendedDense>,
    /// Σ (b−b̂)_i c_i^k = 0 for every k < stages: blind to t-only components.
    quadrature_blind: bool,
}

impl Tableau {
    /// Build and validate from plain numbers; `a_rows[i]` lists A[i][0..i]
    /// (or a full row whose entries on and above the diagonal are zero).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &str,
        key: &str,
        source: &str,
        c: Vec<f64>,
        a_rows: Vec<Vec<f64>>,
        b: Vec<f64>,
        bhat: Vec<f64>,
        order_b: u32,
        order_bhat: u32,
        declared_fsal: Option<bool>,
    ) -> Result<Self, TableauError> {
        let s = c.len();
        if s == 0 {
            return Err(TableauError::Shape {
                entry: "c".to_string(),
                found: 0,
                expected: 1,
            });
        }
        check_len("A", a_rows.len(), s)?;
        check_len("b", b.len(), s)?;
        check_len("bhat", bhat.len(), s)?;
        check_orders(order_b, order_bhat)?;
        check_finite("c", &c)?;
        check_finite("b", &b)?;
        check_finite("bhat", &bhat)?;
        let mut a = vec![0.0; s * s];
        for (i, row) in a_rows.iter().enumerate() {
            if row.len() != i && row.len() != s {
                return Err(TableauError::Shape {
                    entry: format!("A[{i}]"),
                    found: row.len(),
                    expected: i,
                });
            }
            for (j, &v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(TableauError::NotFinite {
                        entry: format!("A[{i}][{j}]"),
                        value: v,
                    });
                }
                if j >= i && v != 0.0 {
                    return Err(TableauError::NotLowerTriangular {
                        entry: format!("A[{i}][{j}]"),
                        value: v,
                    });
                }
                if j < i {
                    a[i * s + j] = v;
                }
            }
            let row_sum: f64 = row.iter().take(i).sum();
            let scale: f64 = 1.0 + row.iter().map(|v| v.abs()).sum::<f64>();
            if (row_sum - c[i]).abs() > SUM_TOL * scale {
                return Err(TableauError::RowSum {
                    index: i,
                    c: c[i],
                    row_sum,
                });
            }
        }
        check_weight_sum("b", &b)?;
        check_weight_sum("bhat", &bhat)?;
        let last_row = &a[(s - 1) * s..];
        let row_is = |w: &[f64]| c[s - 1] == 1.0 && last_row.iter().zip(w).all(|(x, y)| x == y);
        let fsal = row_is(&b) || row_is(&bhat);
        if declared_fsal == Some(true) && !fsal {
            return Err(TableauError::Fsal);
        }
        let quadrature_blind = (0..s as i32).all(|k| {
            let dot: f64 = (0..s).map(|i| (b[i] - bhat[i]) * c[i].powi(k)).sum();
            dot.abs() < 1e-14
        });
        let found = |w: &[f64], declared: u32| order_of(s, &a, w, declared as usize + 1);
        let (found_b, found_bhat) = (found(&b, order_b), found(&bhat, order_bhat));
        if (found_b, found_bhat) != (order_b, order_bhat) {
            return Err(TableauError::OrderConditions {
                declared: format!("b = {order_b}, bhat = {order_bhat}"),
                found: format!("b = {found_b}, bhat = {found_bhat}"),
            });
        }
        Ok(Self {
            name: name.to_string(),
            key: key.to_string(),
            source: source.to_string(),
            stages: s,
            c,
            a,
            b,
            bhat,
            order_b,
            order_bhat,
            fsal,
            estimate: ErrorEstimate::Difference,
            dense: None,
            quadrature_blind,
        })
    }

    /// Add DOP853's continuous extension (model.md §3.5); checked for
    /// shapes, finiteness and row sums like the main stages.
    pub fn with_extended_dense(mut self, dense: ExtendedDense) -> Result<Self, TableauError> {
        let s = self.stages;
        let extra = dense.c.len();
        check_finite("dense_output.c", &dense.c)?;
        check_len("dense_output.A", dense.a.len(), extra)?;
        for (m, row) in dense.a.iter().enumerate() {
            check_len(&format!("dense_output.A[{m}]"), row.len(), s + 1 + m)?;
            check_finite("dense_output.A", row)?;
            let row_sum: f64 = row.iter().sum();
            let scale: f64 = 1.0 + row.iter().map(|v| v.abs()).sum::<f64>();
            if (row_sum - dense.c[m]).abs() > SUM_TOL * scale {
                return Err(TableauError::RowSum {
                    index: s + 1 + m,
                    c: dense.c[m],
                    row_sum,
                });
            }
        }
        check_len("dense_output.d", dense.d.len(), 4)?;
        for (q, row) in dense.d.iter().enumerate() {
            check_len(&format!("dense_output.d[{q}]"), row.len(), s + 1 + extra)?;
            check_finite("dense_output.d", row)?;
        }
        self.dense = Some(dense);
        Ok(self)
    }

    /// Use DOP853's combined estimate with a second embedded solution `bhat2`
    /// of order `order_bhat2`, below both orders of the pair (model.md §3.3).
    pub fn with_combined_estimate(
        mut self,
        bhat2: Vec<f64>,
        order_bhat2: u32,
    ) -> Result<Self, TableauError> {
        check_len("bhat2", bhat2.len(), self.stages)?;
        check_finite("bhat2", &bhat2)?;
        check_weight_sum("bhat2", &bhat2)?;
        if order_bhat2 == 0 || order_bhat2 >= self.lower_order() {
            return Err(TableauError::SecondOrder {
                order: order_bhat2,
                lower: self.lower_order(),
            });
        }
        let found = order_of(self.stages, &self.a, &bhat2, order_bhat2 as usize + 1);
        if found != order_bhat2 {
            return Err(TableauError::OrderConditions {
                declared: format!("bhat2 = {order_bhat2}"),
                found: format!("bhat2 = {found}"),
            });
        }
        self.estimate = ErrorEstimate::Combined853 { bhat2, order_bhat2 };
        Ok(self)
    }

    /// Parse a JSON table with the keys of the shipped files.
    pub fn from_json_str(text: &str) -> Result<Self, TableauError> {
        let file: TableauFile = serde_json::from_str(text).map_err(|e| TableauError::Parse {
            format: "JSON",
            message: e.to_string(),
        })?;
        Self::from_file_data(file)
    }

    /// Parse a TOML table with the same keys as the JSON files.
    pub fn from_toml_str(text: &str) -> Result<Self, TableauError> {
        let file: TableauFile = toml::from_str(text).map_err(|e| TableauError::Parse {
            format: "TOML",
            message: e.to_string(),
        })?;
        Self::from_file_data(file)
    }

    /// Read a `.toml` or `.json` tableau file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, TableauError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| TableauError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        // A UTF-8 byte-order mark (some editors write one) is not part of the data.
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Self::from_json_str(text),
            Some("toml") => Self::from_toml_str(text),
            other => Err(TableauError::FileType {
                extension: other.unwrap_or("").to_string(),
            }),
        }
    }

    fn from_file_data(f: TableauFile) -> Result<Self, TableauError> {
        let values = |name: &str, list: &[Coefficient]| -> Result<Vec<f64>, TableauError> {
            list.iter()
                .enumerate()
                .map(|(i, x)| {
                    x.value().map_err(|message| TableauError::NotANumber {
                        entry: format!("{name}[{i}]"),
                        message,
                    })
                })
                .collect()
        };
        let c = values("c", &f.c)?;
        let b = values("b", &f.b)?;
        let bhat = values("bhat", &f.bhat)?;
        let a_rows =
            f.a.iter()
                .enumerate()
                .map(|(i, row)| values(&format!("A[{i}]"), row))
                .collect::<Result<Vec<_>, _>>()?;
        let key = f.key.unwrap_or_else(|| f.name.clone());
        let tableau = Self::new(
            &f.name,
            &key,
            &f.sources.join("; "),
            c,
            a_rows,
            b,
            bhat,
            f.order_main_b,
            f.order_embedded_bhat,
            f.fsal,
        )?;
        let tableau = match (f.error_rule.as_deref(), f.bhat2, f.order_embedded_bhat2) {
            (None | Some("difference"), None, None) => tableau,
            (Some("combined_853"), Some(bhat2), Some(order)) => {
                tableau.with_combined_estimate(values("bhat2", &bhat2)?, order)?
            }
            (rule, _, _) => {
                return Err(TableauError::ErrorRule {
                    rule: rule.unwrap_or("difference").to_string(),
                })
            }
        };
        let Some(dense) = f.dense_output else {
            return Ok(tableau);
        };
        if dense.rule != "dop853" {
            return Err(TableauError::DenseRule { rule: dense.rule });
        }
        let rows = |name: &str, list: &[Vec<Coefficient>]| -> Result<Vec<Vec<f64>>, TableauError> {
            list.iter()
                .enumerate()
                .map(|(i, row)| values(&format!("dense_output.{name}[{i}]"), row))
                .collect()
        };
        tableau.with_extended_dense(ExtendedDense {
            c: values("dense_output.c", &dense.c)?,
            a: rows("A", &dense.a)?,
            d: rows("d", &dense.d)?,
        })
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    /// Short name, e.g. "rkf78".
    pub fn key(&self) -> &str {
        &self.key
    }
    pub fn source(&self) -> &str {
        &self.source
    }
    pub fn stages(&self) -> usize {
        self.stages
    }
    pub fn c(&self) -> &[f64] {
        &self.c
    }
    /// A[i][j] (zero for j ≥ i).
    pub fn a(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.stages + j]
    }
    pub fn b(&self) -> &[f64] {
        &self.b
    }
    pub fn bhat(&self) -> &[f64] {
        &self.bhat
    }
    pub fn order_b(&self) -> u32 {
        self.order_b
    }
    pub fn order_bhat(&self) -> u32 {
        self.order_bhat
    }
    /// The lower of the two orders, q; the error estimate is O(h^(q+1)).
    pub fn lower_order(&self) -> u32 {
        self.order_b.min(self.order_bhat)
    }
    pub fn higher_order(&self) -> u32 {
        self.order_b.max(self.order_bhat)
    }
    /// Weights of the lower- and of the higher-order solution.
    pub fn lower_weights(&self) -> &[f64] {
        if self.order_b < self.order_bhat {
            &self.b
        } else {
            &self.bhat
        }
    }
    pub fn higher_weights(&self) -> &[f64] {
        if self.order_b < self.order_bhat {
            &self.bhat
        } else {
            &self.b
        }
    }
    /// The continuous extension, if the table has one beyond the cubic.
    pub fn extended_dense(&self) -> Option<&ExtendedDense> {
        self.dense.as_ref()
    }
    pub fn estimate(&self) -> &ErrorEstimate {
        &self.estimate
    }
    /// The order k of the local error estimate used with the higher
    /// solution propagated: err = O(h^k), so the controller's exponent is
    /// 1/k (q + 1 for a plain difference; 8 for DOP853's combination).
    pub fn estimate_order(&self) -> u32 {
        match &self.estimate {
            ErrorEstimate::Difference => self.lower_order() + 1,
            ErrorEstimate::Combined853 { order_bhat2, .. } => {
                2 * (self.lower_order() + 1) - (order_bhat2 + 1)
            }
        }
    }
    /// Last stage is at c = 1 with A's last row equal to b or to b̂.
    pub fn fsal(&self) -> bool {
        self.fsal
    }
    /// True when the last stage is f(t+h, y_new) for the solution with weights `w`.
    pub(crate) fn last_stage_is_end(&self, w: &[f64]) -> bool {
        let s = self.stages;
        self.c[s - 1] == 1.0 && self.a[(s - 1) * s..].iter().zip(w).all(|(x, y)| x == y)
    }
    /// The error estimate vanishes for components whose derivative depends on
    /// t alone (model.md §3.6): Fehlberg 5(6) and up.
    pub fn quadrature_blind(&self) -> bool {
        self.quadrature_blind
    }
}

fn check_orders(order_b: u32, order_bhat: u32) -> Result<(), TableauError> {
    // The next order must be checkable too (model.md §3.2).
    let max = MAX_TREE_ORDER - 1;
    let in_range = |o: u32| o >= 1 && o as usize <= max;
    if in_range(order_b) && in_range(order_bhat) && order_b != order_bhat {
        Ok(())
    } else {
        Err(TableauError::Orders {
            order_b,
            order_bhat,
            max,
        })
    }
}

fn check_len(entry: &str, found: usize, expected: usize) -> Result<(), TableauError> {
    if found == expected {
        Ok(())
    } else {
        Err(TableauError::Shape {
            entry: entry.to_string(),
            found,
            expected,
        })
    }
}

fn check_finite(name: &str, v: &[f64]) -> Result<(), TableauError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(TableauError::NotFinite {
            entry: format!("{name}[{i}]"),
            value: v[i],
        }),
        None => Ok(()),
    }
}

fn check_weight_sum(weights: &'static str, w: &[f64]) -> Result<(), TableauError> {
    let sum: f64 = w.iter().sum();
    let scale: f64 = w.iter().map(|x| x.abs()).sum::<f64>();
    if (sum - 1.0).abs() > SUM_TOL * scale.max(1.0) {
        Err(TableauError::WeightSum { weights, sum })
    } else {
        Ok(())
    }
}
