//! The legacy AVCO input deck (paper §6, Table 1): reader and writer.
//!
//! A deck is lines of numbers in the paper's units (ft, slug, s, lbf/ft², deg).
//! The reader keeps every token's text by line and position, so nothing is lost,
//! and names the fields the paper confirms or lets us infer (docs/deck.md holds
//! the field map). Two layouts: the original code's (one front-scoop angle on
//! line 5) and the modified code's (line 5 without it, then the segment count,
//! the segment angles and the radii R1..R(n+1) appended after line 17).
//! Lines after the known part (the side-face data the paper does not show) are
//! carried verbatim.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which code the deck was written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    Original,
    Modified,
}

impl Layout {
    pub fn name(self) -> &'static str {
        match self {
            Layout::Original => "original",
            Layout::Modified => "modified",
        }
    }

    /// Values on line 5: PHIZ, THETB, [THETF], underside length.
    fn line5_count(self) -> usize {
        match self {
            Layout::Original => 4,
            Layout::Modified => 3,
        }
    }
}

/// How sure the field map is of a field's meaning (docs/deck.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Named by the paper (READING-THE-PAPER §3, Tables 1–2).
    Confirmed,
    /// A careful reading of the numbers, not stated by the paper.
    Inferred,
    /// Meaning not given: carried by position only.
    Unknown,
}

/// What a field's token must look like and where its value may lie.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Check {
    Any,
    Positive,
    /// Half-open degrees interval (lo, hi].
    AngleUpTo(f64, f64),
    /// Open degrees interval (lo, hi).
    AngleOpen(f64, f64),
    GreaterThanOne,
    /// An integer token (no decimal point) within [lo, hi].
    Integer(i64, i64),
}

impl Check {
    fn expected(self) -> String {
        match self {
            Check::Any => "a finite number".into(),
            Check::Positive => "a positive number".into(),
            Check::AngleUpTo(lo, hi) => format!("an angle in ({lo}, {hi}] deg"),
            Check::AngleOpen(lo, hi) => format!("an angle in ({lo}, {hi}) deg"),
            Check::GreaterThanOne => "a number greater than 1".into(),
            Check::Integer(lo, hi) => format!("an integer from {lo} to {hi}"),
        }
    }

    fn admits(self, v: f64) -> bool {
        match self {
            Check::Any => true,
            Check::Positive => v > 0.0,
            Check::AngleUpTo(lo, hi) => v > lo && v <= hi,
            Check::AngleOpen(lo, hi) => v > lo && v < hi,
            Check::GreaterThanOne => v > 1.0,
            Check::Integer(lo, hi) => v >= lo as f64 && v <= hi as f64,
        }
    }
}

/// One field of the map: its name, place, status and unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldSpec {
    pub name: String,
    /// 1-based line of the deck.
    pub line: usize,
    /// 1-based position on the line.
    pub position: usize,
    pub status: Status,
    pub unit: &'static str,
    pub meaning: &'static str,
    #[serde(skip)]
    check: Check,
}

pub use crate::geometry::MAX_SCOOP_SEGMENTS;
/// Lines 1..17 are common to both layouts (with line 5 differing).
pub const COMMON_LINES: usize = 17;
/// Two values agree when within this relative distance; the writer then keeps
/// the original token text (unit conversions in a case cost a few ulp).
pub const SAME_VALUE_RTOL: f64 = 1e-12;

const ANY: Check = Check::Any;
const POS: Check = Check::Positive;
const FLAG: Check = Check::Integer(-999_999, 999_999);

type Row = (&'static str, Status, &'static str, Check, &'static str);

fn row(
    name: &'static str,
    status: Status,
    unit: &'static str,
    check: Check,
    meaning: &'static str,
) -> Row {
    (name, status, unit, check, meaning)
}

fn unknown() -> Row {
    row("", Status::Unknown, "", ANY, "not given by the paper")
}

fn flag() -> Row {
    row(
        "",
        Status::Unknown,
        "",
        FLAG,
        "integer flag, not given by the paper",
    )
}

/// The rows of lines 1..17 for a layout (READING-THE-PAPER §3, counted on Table 1).
fn common_rows(layout: Layout) -> Vec<Vec<Row>> {
    use Status::{Confirmed as C, Inferred as I};
    let mut line5 = vec![
        row(
            "phiz",
            C,
            "deg",
            Check::AngleUpTo(0.0, 90.0),
            "PHIZ, half-angle of one petal",
        ),
        row(
            "thetb",
            C,
            "deg",
            Check::AngleOpen(0.0, 180.0),
            "THETB, base-cone angle",
        ),
    ];
    if layout == Layout::Original {
        line5.push(row(
            "thetf",
            C,
            "deg",
            Check::AngleOpen(0.0, 180.0),
            "THETF, front-scoop angle",
        ));
    }
    line5.push(row(
        "underside_length",
        I,
        "ft",
        POS,
        "length of the petal underside",
    ));
    vec![
        vec![
            row("em", C, "slug", POS, "EM, petal mass"),
            row("ixx", C, "slug*ft**2", POS, "Ixx"),
            row("iyy", C, "slug*ft**2", POS, "Iyy"),
        ],
        vec![
            row("izz", C, "slug*ft**2", POS, "Izz"),
            row("iyz", C, "slug*ft**2", ANY, "Iyz, product of inertia"),
            row("ermax", I, "", POS, "ERMAX, error tolerance"),
        ],
        vec![
            row("first_step", I, "s", POS, "initial time step"),
            row("ebar", C, "ft", POS, "EBAR, radial position of the cg"),
            row("spin", C, "rad/s", ANY, "SPIN"),
        ],
        vec![
            row("start_time", I, "s", ANY, "start time"),
            row("end_time", I, "s", POS, "end time"),
            row("output_interval", I, "s", POS, "output interval"),
        ],
        line5,
        vec![row(
            "outer_length",
            I,
            "ft",
            POS,
            "length of the petal outer surface",
        )],
        vec![
            row("r1", C, "ft", POS, "R1, rod (underside) radius"),
            row("outer_radius", C, "ft", POS, "outer (bore) radius"),
            unknown(),
        ],
        vec![
            row("velocity", I, "ft/s", POS, "projectile velocity"),
            row("zbar", C, "ft", ANY, "ZBAR, cg forward of the aft end"),
            unknown(),
        ],
        vec![unknown(), unknown(), row("xoff", C, "ft", ANY, "XOFF")],
        vec![unknown(), unknown(), unknown()],
        vec![unknown(), unknown(), unknown()],
        vec![unknown(), unknown(), row("zsep", C, "ft", ANY, "ZSEP")],
        vec![
            row("zbase", C, "ft", ANY, "ZBASE"),
            row(
                "gamma",
                C,
                "",
                Check::GreaterThanOne,
                "ratio of specific heats",
            ),
            row("p_inf", C, "lbf/ft**2", POS, "range static pressure"),
        ],
        vec![
            row("rho_inf", C, "slug/ft**3", POS, "range density"),
            row("a_inf", C, "ft/s", POS, "range speed of sound"),
            unknown(),
        ],
        vec![
            flag(),
            flag(),
            flag(),
            flag(),
            flag(),
            row("rk_order", I, "", Check::Integer(1, 9), "Runge-Kutta order"),
        ],
        vec![flag(), flag(), flag(), flag(), flag(), flag()],
        vec![flag()],
    ]
}

fn to_specs(rows: Vec<Vec<Row>>, first_line: usize) -> Vec<Vec<FieldSpec>> {
    rows.into_iter()
        .enumerate()
        .map(|(i, line)| {
            let line_no = first_line + i;
            line.into_iter()
                .enumerate()
                .map(|(j, (name, status, unit, check, meaning))| FieldSpec {
                    name: if name.is_empty() {
                        format!("unknown_{line_no}_{}", j + 1)
                    } else {
                        name.to_string()
                    },
                    line: line_no,
                    position: j + 1,
                    status,
                    unit,
                    meaning,
                    check,
                })
                .collect()
        })
        .collect()
}

/// The field map of a layout: lines 1..17 and, for the modified layout with
/// `segments` scoop segments, lines 18..20.
pub fn field_map(layout: Layout, segments: usize) -> Vec<Vec<FieldSpec>> {
    let mut specs = to_specs(common_rows(layout), 1);
    if layout == Layout::Modified {
        use Status::Confirmed as C;
        let count = row(
            "n_segments",
            C,
            "",
            Check::Integer(1, MAX_SCOOP_SEGMENTS as i64),
            "number of scoop segments",
        );
        let angles = (0..segments)
            .map(|_| {
                row(
                    "",
                    C,
                    "deg",
                    Check::AngleOpen(0.0, 180.0),
                    "THETF of a segment, inner to outer",
                )
            })
            .collect();
        let radii = (0..=segments)
            .map(|_| row("", C, "ft", POS, "scoop radius R1..R(n+1)"))
            .collect();
        let mut tail = to_specs(vec![vec![count], angles, radii], COMMON_LINES + 1);
        for (j, spec) in tail[1].iter_mut().enumerate() {
            spec.name = format!("thetf_{}", j + 1);
        }
        for (j, spec) in tail[2].iter_mut().enumerate() {
            spec.name = format!("r_{}", j + 1);
        }
        specs.append(&mut tail);
    }
    specs
}

/// A bad deck: each variant names the line, the field and what was expected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeckError {
    #[error("deck line {line} ({what}) is missing: the deck has {got} lines")]
    MissingLine {
        line: usize,
        what: String,
        got: usize,
    },
    #[error("deck line {line} ({what}): expected {expected} values, got {got}")]
    WrongCount {
        line: usize,
        what: String,
        expected: usize,
        got: usize,
    },
    #[error("deck line {line}, value {position} ({field}): expected a number, got {text:?}")]
    NotANumber {
        line: usize,
        position: usize,
        field: String,
        text: String,
    },
    #[error("deck line {line}, value {position} ({field}): expected {expected}, got {text:?}")]
    OutOfRange {
        line: usize,
        position: usize,
        field: String,
        text: String,
        expected: String,
    },
    #[error(
        "deck line 5 has {got} values: the {layout} layout expects {expected} \
         (original: PHIZ THETB THETF length; modified: PHIZ THETB length)"
    )]
    LayoutMismatch {
        layout: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("deck line {line}: {message}")]
    Inconsistent { line: usize, message: String },
    #[error("deck is not text: byte {offset} is not valid UTF-8")]
    NotText { offset: usize },
    #[error("deck value {field}: {message}")]
    BadValue { field: String, message: String },
}

/// A parsed deck: layout, every line's tokens as written, and the field map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Deck {
    pub layout: Layout,
    /// Every line's tokens, as text, including carried trailing lines.
    pub lines: Vec<Vec<String>>,
    /// Lines 1..17 (and 18..20 for the modified layout) with their field names.
    pub fields: Vec<Vec<FieldSpec>>,
}

/// A number as Fortran list-directed input writes it (a `D` exponent allowed).
fn parse_number(text: &str) -> Option<f64> {
    let normal = text.replace(['D', 'd'], "E");
    let looks_numeric = normal
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'E' | 'e'));
    if !looks_numeric {
        return None; // rejects inf, NaN and the like, which f64::from_str accepts
    }
    normal.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn is_integer_text(text: &str) -> bool {
    let digits = text.strip_prefix(['+', '-']).unwrap_or(text);
    !digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit())
}

fn check_token(spec: &FieldSpec, text: &str) -> Result<f64, DeckError> {
    let value = parse_number(text).ok_or_else(|| DeckError::NotANumber {
        line: spec.line,
        position: spec.position,
        field: spec.name.clone(),
        text: text.to_string(),
    })?;
    let integer_ok = !matches!(spec.check, Check::Integer(..)) || is_integer_text(text);
    if !integer_ok || !spec.check.admits(value) {
        return Err(DeckError::OutOfRange {
            line: spec.line,
            position: spec.position,
            field: spec.name.clone(),
            text: text.to_string(),
            expected: spec.check.expected(),
        });
    }
    Ok(value)
}

fn tokenize(text: &str) -> Vec<Vec<String>> {
    let mut lines: Vec<Vec<String>> = text
        .lines()
        .map(|l| {
            l.split(|c: char| c.is_whitespace() || c == ',')
                .filter(|t| !t.is_empty())
                .map(str::to_string)
                .collect()
        })
        .collect();
    while lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop(); // blank lines at the end of the file
    }
    lines
}

fn line_what(line: &[FieldSpec]) -> String {
    let names: Vec<&str> = line.iter().map(|s| s.name.as_str()).collect();
    names.join(" ")
}

/// Each spec'd line is present, has its count of values, and each value passes.
fn check_lines(lines: &[Vec<String>], specs: &[Vec<FieldSpec>]) -> Result<(), DeckError> {
    for spec_line in specs {
        let line_no = spec_line[0].line;
        let tokens = lines
            .get(line_no - 1)
            .ok_or_else(|| DeckError::MissingLine {
                line: line_no,
                what: line_what(spec_line),
                got: lines.len(),
            })?;
        if tokens.len() != spec_line.len() {
            return Err(DeckError::WrongCount {
                line: line_no,
                what: line_what(spec_line),
                expected: spec_line.len(),
                got: tokens.len(),
            });
        }
        for (spec, text) in spec_line.iter().zip(tokens) {
            check_token(spec, text)?;
        }
    }
    Ok(())
}

impl Deck {
    /// Read a deck from bytes (any byte string gives a deck or a clean error).
    pub fn parse_bytes(bytes: &[u8], layout: Option<Layout>) -> Result<Deck, DeckError> {
        let text = std::str::from_utf8(bytes).map_err(|e| DeckError::NotText {
            offset: e.valid_up_to(),
        })?;
        Deck::parse(text, layout)
    }

    /// Read a deck; `layout` None detects it from the count of values on line 5.
    pub fn parse(text: &str, layout: Option<Layout>) -> Result<Deck, DeckError> {
        let lines = tokenize(text);
        let got5 = lines.get(4).map_or(0, Vec::len);
        let detected = if got5 == Layout::Original.line5_count() {
            Layout::Original
        } else {
            Layout::Modified
        };
        let layout = layout.unwrap_or(detected);
        if lines.len() >= 5 && got5 != layout.line5_count() {
            return Err(DeckError::LayoutMismatch {
                layout: layout.name(),
                expected: layout.line5_count(),
                got: got5,
            });
        }
        let common = field_map(layout, 0);
        check_lines(&lines, &common[..COMMON_LINES])?;
        let segments = Self::segment_count(&lines, layout)?;
        let fields = field_map(layout, segments);
        check_lines(&lines, &fields[COMMON_LINES..])?;
        for (i, tokens) in lines.iter().enumerate().skip(fields.len()) {
            for (j, text) in tokens.iter().enumerate() {
                if parse_number(text).is_none() {
                    return Err(DeckError::NotANumber {
                        line: i + 1,
                        position: j + 1,
                        field: "carried value".into(),
                        text: text.clone(),
                    });
                }
            }
        }
        let deck = Deck {
            layout,
            lines,
            fields,
        };
        deck.check_consistency()?;
        Ok(deck)
    }

    /// The segment count on line 18 (modified) or 1 (original).
    fn segment_count(lines: &[Vec<String>], layout: Layout) -> Result<usize, DeckError> {
        if layout == Layout::Original {
            return Ok(1);
        }
        let spec = &field_map(Layout::Modified, 0)[COMMON_LINES][0];
        let Some(tokens) = lines.get(COMMON_LINES) else {
            return Err(DeckError::MissingLine {
                line: COMMON_LINES + 1,
                what: "n_segments".into(),
                got: lines.len(),
            });
        };
        if tokens.len() != 1 {
            return Err(DeckError::WrongCount {
                line: COMMON_LINES + 1,
                what: "n_segments".into(),
                expected: 1,
                got: tokens.len(),
            });
        }
        Ok(check_token(spec, &tokens[0])? as usize)
    }

    // Every value is finite here (check_token), so plain comparisons are safe.
    /// Relations between fields: radii increase, end after start, Iyy Izz > Iyz².
    fn check_consistency(&self) -> Result<(), DeckError> {
        let v = |name: &str| self.value(name).unwrap_or(f64::NAN);
        if v("outer_radius") <= v("r1") {
            return Err(DeckError::Inconsistent {
                line: 7,
                message: format!(
                    "outer_radius {} must exceed r1 {}",
                    v("outer_radius"),
                    v("r1")
                ),
            });
        }
        if v("end_time") <= v("start_time") {
            return Err(DeckError::Inconsistent {
                line: 4,
                message: format!(
                    "end_time {} must exceed start_time {}",
                    v("end_time"),
                    v("start_time")
                ),
            });
        }
        let det = v("iyy") * v("izz") - v("iyz").powi(2);
        if det <= 0.0 {
            return Err(DeckError::Inconsistent {
                line: 2,
                message: format!("Iyy Izz - Iyz^2 = {det:e} slug^2 ft^4, expected > 0"),
            });
        }
        let radii = self.scoop_radii();
        for (i, pair) in radii.windows(2).enumerate() {
            if pair[1] <= pair[0] {
                return Err(DeckError::Inconsistent {
                    line: COMMON_LINES + 3,
                    message: format!(
                        "scoop radii must increase: r_{} = {} is not above r_{} = {}",
                        i + 2,
                        pair[1],
                        i + 1,
                        pair[0]
                    ),
                });
            }
        }
        Ok(())
    }

    /// The value of a named field (e.g. "em", "unknown_7_3", "r_2").
    pub fn value(&self, name: &str) -> Option<f64> {
        self.spec(name)
            .and_then(|s| self.lines[s.line - 1].get(s.position - 1))
            .and_then(|t| parse_number(t))
    }

    /// The token text of a named field, as written in the deck.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.spec(name)
            .and_then(|s| self.lines[s.line - 1].get(s.position - 1))
            .map(String::as_str)
    }

    fn spec(&self, name: &str) -> Option<&FieldSpec> {
        self.fields.iter().flatten().find(|s| s.name == name)
    }

    /// Every named field's value.
    pub fn values(&self) -> BTreeMap<String, f64> {
        self.fields
            .iter()
            .flatten()
            .filter_map(|s| self.value(&s.name).map(|v| (s.name.clone(), v)))
            .collect()
    }

    /// The scoop segment angles (deg), inner to outer.
    pub fn scoop_angles(&self) -> Vec<f64> {
        match self.layout {
            Layout::Original => self.value("thetf").into_iter().collect(),
            Layout::Modified => self.numbers(COMMON_LINES + 1),
        }
    }

    /// The scoop radii R1..R(n+1) (ft); the original layout's one cone runs
    /// from R1 to the outer radius of line 7.
    pub fn scoop_radii(&self) -> Vec<f64> {
        match self.layout {
            Layout::Original => [self.value("r1"), self.value("outer_radius")]
                .into_iter()
                .flatten()
                .collect(),
            Layout::Modified => self.numbers(COMMON_LINES + 2),
        }
    }

    /// Lines after the known part, carried verbatim (side-face data).
    pub fn carried_lines(&self) -> &[Vec<String>] {
        &self.lines[self.fields.len()..]
    }

    fn numbers(&self, index: usize) -> Vec<f64> {
        self.lines
            .get(index)
            .map(|l| l.iter().filter_map(|t| parse_number(t)).collect())
            .unwrap_or_default()
    }

    /// The deck as text in Table 1's layout: tab-separated, each line padded
    /// to six fields (the sheet the paper printed).
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for tokens in &self.lines {
            let mut cells: Vec<&str> = tokens.iter().map(String::as_str).collect();
            while cells.len() < TABLE_COLUMNS {
                cells.push("");
            }
            out.push_str(&cells.join("\t"));
            out.push('\n');
        }
        out
    }

    /// Build a deck from named values, over a base deck (its tokens supply
    /// every value not given and keep their text where a value is unchanged).
    /// `scoop` is (angles deg, radii ft); `layout` may differ from the base's.
    pub fn compose(
        layout: Layout,
        values: &BTreeMap<String, f64>,
        scoop: (&[f64], &[f64]),
        base: &Deck,
    ) -> Result<Deck, DeckError> {
        let (angles, radii) = scoop;
        if layout == Layout::Original && angles.len() != 1 {
            return Err(DeckError::BadValue {
                field: "scoop_angles".into(),
                message: format!(
                    "the original layout holds one scoop segment, got {}",
                    angles.len()
                ),
            });
        }
        if radii.len() != angles.len() + 1 {
            return Err(DeckError::BadValue {
                field: "scoop_radii".into(),
                message: format!("expected {} radii, got {}", angles.len() + 1, radii.len()),
            });
        }
        let mut merged = base.values();
        if base.layout == Layout::Original && layout == Layout::Modified {
            merged.remove("thetf");
        }
        for (name, v) in values {
            merged.insert(name.clone(), *v);
        }
        let scoop_names = |prefix: &str, xs: &[f64]| -> Vec<(String, f64)> {
            xs.iter()
                .enumerate()
                .map(|(i, x)| (format!("{prefix}_{}", i + 1), *x))
                .collect()
        };
        match layout {
            Layout::Original => {
                merged.insert("thetf".into(), angles[0]);
                merged.insert("r1".into(), radii[0]);
                merged.insert("outer_radius".into(), radii[1]);
            }
            Layout::Modified => {
                merged.insert("n_segments".into(), angles.len() as f64);
                merged.extend(scoop_names("thetf", angles));
                merged.extend(scoop_names("r", radii));
            }
        }
        let fields = field_map(layout, angles.len());
        let mut lines = Vec::with_capacity(fields.len());
        for spec_line in &fields {
            let mut tokens = Vec::with_capacity(spec_line.len());
            for spec in spec_line {
                let v = *merged.get(&spec.name).ok_or_else(|| DeckError::BadValue {
                    field: spec.name.clone(),
                    message: "no value given and none in the base deck".into(),
                })?;
                if !v.is_finite() {
                    return Err(DeckError::BadValue {
                        field: spec.name.clone(),
                        message: format!("expected a finite number, got {v}"),
                    });
                }
                tokens.push(match base.text(&spec.name) {
                    Some(t) if same_value(parse_number(t).unwrap_or(f64::NAN), v) => t.to_string(),
                    _ => format_value(spec, v),
                });
            }
            lines.push(tokens);
        }
        lines.extend(base.carried_lines().iter().cloned());
        // What is written must read back: the reader's checks apply to it too.
        Deck::parse(
            &Deck {
                layout,
                lines,
                fields,
            }
            .to_text(),
            Some(layout),
        )
    }

    /// Table 1's modified deck: the base for values a case does not hold.
    pub fn table1_modified() -> Deck {
        Deck::parse(TABLE1_MODIFIED, Some(Layout::Modified)).expect("Table 1 deck is valid")
    }
}

const TABLE_COLUMNS: usize = 6;

fn same_value(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= SAME_VALUE_RTOL * a.abs().max(b.abs())
}

/// A new value's text: integers as integers, others in the shortest form that
/// reads back to the same f64.
fn format_value(spec: &FieldSpec, v: f64) -> String {
    if matches!(spec.check, Check::Integer(..)) {
        return format!("{}", v.round() as i64);
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:E}")
    } else {
        let s = format!("{v}");
        if s.contains('.') {
            s
        } else {
            format!("{s}.0")
        }
    }
}

/// Table 1, modified code input (Guillot & Reinecke 1995), value for value.
const TABLE1_MODIFIED: &str = "\
3.1251730000000002E-03 3.8773870000000003E-05 3.9285970000000001E-05
1.4176770000000000E-06 8.8792139999999992E-07 1.0000000000000001E-05
5.0000000000000002E-05 3.5299999999999998E-02 0.0000000000000000E+00
0.0000000000000000E+00 2.2500000000000000E-03 1.0000000000000000E-05
45.0000000000000000 137.00000000000000 0.3125000000000000
0.3416700000000000
9.8750000000000001E-03 5.7083000000000002E-02 0.15
8530.100000000000 0.1909916700000000 -2000.000000000000
1.0000000000000001E-04 1.0000000000000000E-04 0.083875
0.0000000000000000E+00 10000000.00000000 10000000.00000000
10000000.00000000 10000000.00000000 1.0000000000000000E-04
0.0000000000000000E+00 7.9000000000000006E-06 0.1083330000000000
-0.1909916700000000 1.4000000000000000 1058.000000000000
1.1830500000000000E-03 1120.000000000000 1.0000000000000000
0 1 1 0 0 5
0 0 1 0 0 0
0
2
90.00000000000000 160.00000000000000
9.8750000000000001E-03 2.8267000000000000E-02 5.7083000000000002E-02
";

// ------------------------------------------------------------------ JSON edge

/// What the binding hands to `compose_json`.
#[derive(Debug, Deserialize)]
struct ComposeRequest {
    layout: Layout,
    #[serde(default)]
    values: BTreeMap<String, f64>,
    scoop_angles: Vec<f64>,
    scoop_radii: Vec<f64>,
    /// The base deck's token lines (a case's [legacy] table), or none for Table 1.
    #[serde(default)]
    base_lines: Option<Vec<Vec<String>>>,
    #[serde(default)]
    base_layout: Option<Layout>,
}

/// A deck as JSON: layout, lines, field map, named values, scoop.
pub fn deck_to_json(deck: &Deck) -> String {
    serde_json::json!({
        "layout": deck.layout,
        "lines": deck.lines,
        "fields": deck.fields,
        "values": deck.values(),
        "scoop_angles": deck.scoop_angles(),
        "scoop_radii": deck.scoop_radii(),
        "carried_lines": deck.carried_lines(),
    })
    .to_string()
}

/// Compose a deck from a JSON request (see `ComposeRequest`) and return its text.
pub fn compose_json(request: &str) -> Result<String, DeckError> {
    let req: ComposeRequest = serde_json::from_str(request).map_err(|e| DeckError::BadValue {
        field: "request".into(),
        message: e.to_string(),
    })?;
    let base = match &req.base_lines {
        Some(lines) => {
            let text = Deck {
                layout: req.layout,
                lines: lines.clone(),
                fields: vec![],
            }
            .to_text();
            Deck::parse(&text, req.base_layout)?
        }
        None => Deck::table1_modified(),
    };
    let deck = Deck::compose(
        req.layout,
        &req.values,
        (&req.scoop_angles, &req.scoop_radii),
        &base,
    )?;
    Ok(deck.to_text())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_deck_names_its_fields() {
        let deck = Deck::table1_modified();
        assert_eq!(deck.value("em"), Some(3.125_173e-3));
        assert_eq!(deck.value("zsep"), Some(0.108333));
        assert_eq!(deck.value("p_inf"), Some(1058.0));
        assert_eq!(deck.scoop_angles(), vec![90.0, 160.0]);
        assert_eq!(deck.text("velocity"), Some("8530.100000000000"));
    }

    #[test]
    fn fortran_d_exponent_and_specials() {
        assert_eq!(parse_number("1.0D-05"), Some(1.0e-5));
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number("NaN"), None);
        assert_eq!(parse_number("1e999"), None);
    }
}
