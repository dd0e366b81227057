//! Reader for ADAMS / MF-Tyre `.tir` tire property files: the PAC2002 (MF 5.x) subset that
//! [`TireCoeffs`] holds.
//!
//! The format (MSC Adams/Tire, TNO MF-Tyre): `[SECTION]` header lines, `KEY = value` lines, comments
//! from `$` or `!` to the end of a line (outside quotes), values that are numbers (Fortran `D`
//! exponents accepted) or quoted strings. Section names and keys are case-insensitive. Lines without
//! `=` (the tables of `[SHAPE]`, `[DEFLECTION_LOAD_CURVE]`, …) are skipped outside the sections read.
//!
//! Read: `[DIMENSION]` `UNLOADED_RADIUS`; `[VERTICAL]` `FNOMIN`, `VERTICAL_STIFFNESS`,
//! `VERTICAL_DAMPING`; the pure-slip keys of `[LATERAL_COEFFICIENTS]` and
//! `[LONGITUDINAL_COEFFICIENTS]`; `[SCALING_COEFFICIENTS]`; the validity ranges `[LONG_SLIP_RANGE]`
//! `KPUMIN`/`KPUMAX`, `[SLIP_ANGLE_RANGE]` `ALPMIN`/`ALPMAX`, `[INCLINATION_ANGLE_RANGE]`
//! `CAMMIN`/`CAMMAX`, `[VERTICAL_FORCE_RANGE]` `FZMIN`/`FZMAX` (how they limit the inputs:
//! [`crate::model::tire::limit_inputs`]; an absent range is 0, 0: no limit; a range is refused
//! when only one of its keys is given, when its maximum is not above its minimum, or when `FZMIN`
//! is negative). Every other key is ignored. A missing
//! coefficient is 0 and a missing scaling factor 1, except `FNOMIN`, `UNLOADED_RADIUS`, `PCY1`, `PDY1`,
//! `PKY1`, `PKY2`, which are required. Refused, with the file, line and key named: values that are not
//! finite numbers, a key given twice in a section, a malformed line inside a section read,
//! non-positive `FNOMIN`, `UNLOADED_RADIUS`, `LFZO`, `PCY1`, `PKY2`, negative vertical stiffness or
//! damping, camber scaling `LGAX`/`LGAY` other than 1 (not modelled), `[UNITS]` other than
//! meter/newton/radian/second, and MF 6.1/6.2 files (`FITTYP` 61/62: different equations). All
//! problems of a file are reported, not only the first.

use crate::model::tire::{TireCoeffs, TIRE_COEFFS};
use std::collections::HashMap;
use thiserror::Error;

/// Why a `.tir` file was refused. Every message starts with the file path.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TirError {
    /// A line that is not a comment, a section header or `KEY = value`.
    #[error("{path}: line {line}: {reason}")]
    Syntax {
        path: String,
        line: usize,
        reason: String,
    },
    /// A numeric key whose value does not parse as a number.
    #[error("{path}: line {line}: {key}: not a number '{value}'")]
    NotANumber {
        path: String,
        line: usize,
        key: String,
        value: String,
    },
    /// A numeric key whose value is infinite or NaN.
    #[error("{path}: line {line}: {key}: not finite '{value}'")]
    NotFinite {
        path: String,
        line: usize,
        key: String,
        value: String,
    },
    /// A number outside the range the model can use.
    #[error("{path}: line {line}: {key}: {value} {reason}")]
    OutOfRange {
        path: String,
        line: usize,
        key: String,
        value: f64,
        reason: &'static str,
    },
    /// A required key absent from its section.
    #[error("{path}: [{section}] {key} missing")]
    Missing {
        path: String,
        section: &'static str,
        key: &'static str,
    },
    /// A key given twice in one section.
    #[error("{path}: line {line}: [{section}] {key} given twice (first on line {first_line})")]
    Duplicate {
        path: String,
        line: usize,
        section: String,
        key: String,
        first_line: usize,
    },
    /// A setting this reader does not model.
    #[error("{path}: line {line}: {key}: {reason}")]
    Unsupported {
        path: String,
        line: usize,
        key: String,
        reason: String,
    },
    /// More than one of the above, in file order (missing keys last).
    #[error("{path}: {count} problems:\n{list}", count = errors.len(), list = join_lines(errors))]
    Several { path: String, errors: Vec<TirError> },
}

fn join_lines(errors: &[TirError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
    lines.join("\n")
}

const DIMENSION: &str = "DIMENSION";
const VERTICAL: &str = "VERTICAL";
const LATERAL: &str = "LATERAL_COEFFICIENTS";
const LONGITUDINAL: &str = "LONGITUDINAL_COEFFICIENTS";
const SCALING: &str = "SCALING_COEFFICIENTS";
const LONG_SLIP_RANGE: &str = "LONG_SLIP_RANGE";
const SLIP_ANGLE_RANGE: &str = "SLIP_ANGLE_RANGE";
const INCLINATION_RANGE: &str = "INCLINATION_ANGLE_RANGE";
const VERTICAL_FORCE_RANGE: &str = "VERTICAL_FORCE_RANGE";
/// The sections whose every line must be `KEY = value`.
const READ_SECTIONS: [&str; 9] = [
    DIMENSION,
    VERTICAL,
    LATERAL,
    LONGITUDINAL,
    SCALING,
    LONG_SLIP_RANGE,
    SLIP_ANGLE_RANGE,
    INCLINATION_RANGE,
    VERTICAL_FORCE_RANGE,
];
/// The `[*_RANGE]` pairs: (section, minimum key, maximum key, "must be > MIN" reason).
const RANGES: [(&str, &str, &str, &str); 4] = [
    (LONG_SLIP_RANGE, "KPUMIN", "KPUMAX", "must be > KPUMIN"),
    (SLIP_ANGLE_RANGE, "ALPMIN", "ALPMAX", "must be > ALPMIN"),
    (INCLINATION_RANGE, "CAMMIN", "CAMMAX", "must be > CAMMIN"),
    (VERTICAL_FORCE_RANGE, "FZMIN", "FZMAX", "must be > FZMIN"),
];

/// One `KEY = value` line: its line number and the raw value text (comment removed, trimmed).
#[derive(Debug)]
struct Entry {
    line: usize,
    value: String,
}

/// How a key is read when it is absent.
#[derive(Clone, Copy)]
enum Absent {
    Required,
    Or(f64),
}

/// Parses the text of a `.tir` file; `path` names it in error messages.
pub fn parse_tir(text: &str, path: &str) -> Result<TireCoeffs<f64>, TirError> {
    let mut errors = Vec::new();
    let entries = scan(text, path, &mut errors);
    let mut missing = Vec::new();

    let mut get = |section: &'static str, key: &'static str, absent: Absent| -> f64 {
        match (entries.get(&(section, key)), absent) {
            (Some(e), _) => number(path, e, key).unwrap_or_else(|err| {
                errors.push(err);
                0.0
            }),
            (None, Absent::Or(x)) => x,
            (None, Absent::Required) => {
                missing.push(TirError::Missing {
                    path: path.to_string(),
                    section,
                    key,
                });
                0.0
            }
        }
    };
    // Every coefficient from its (section, key) of the table, in field order (so missing keys are
    // reported in that order).
    let c = TireCoeffs::from_fn(|line| {
        let absent = line.default.map_or(Absent::Required, Absent::Or);
        get(line.section, line.key, absent)
    });
    // A range is given whole (both keys) and not empty; a wheel load range is not negative.
    let range_values = [
        (c.kpumin, c.kpumax),
        (c.alpmin, c.alpmax),
        (c.cammin, c.cammax),
        (c.fzmin, c.fzmax),
    ];
    for ((section, lo_key, hi_key, reason), (lo, hi)) in RANGES.into_iter().zip(range_values) {
        let (has_lo, has_hi) = (
            entries.contains_key(&(section, lo_key)),
            entries.contains_key(&(section, hi_key)),
        );
        match (has_lo, has_hi) {
            (true, false) => missing.push(TirError::Missing {
                path: path.to_string(),
                section,
                key: hi_key,
            }),
            (false, true) => missing.push(TirError::Missing {
                path: path.to_string(),
                section,
                key: lo_key,
            }),
            _ => {}
        }
        if has_lo && has_hi {
            range_check(
                path,
                &entries,
                section,
                hi_key,
                hi,
                hi > lo,
                reason,
                &mut errors,
            );
        }
    }
    range_check(
        path,
        &entries,
        VERTICAL_FORCE_RANGE,
        "FZMIN",
        c.fzmin,
        c.fzmin >= 0.0,
        "must be ≥ 0",
        &mut errors,
    );
    // Camber scaling is not a field: only the neutral value is accepted.
    for key in ["LGAX", "LGAY"] {
        if let Some(e) = entries.get(&(SCALING, key)) {
            match number(path, e, key) {
                Ok(x) if x != 1.0 => errors.push(unsupported(
                    path,
                    e,
                    key,
                    format!("{x}: camber scaling other than 1 is not modelled"),
                )),
                Ok(_) => {}
                Err(err) => errors.push(err),
            }
        }
    }

    // Ranges the equations need (divisions by Fz0', PKY2; C > 0 by the MF definition).
    let positive: [(&'static str, &'static str, f64); 5] = [
        (VERTICAL, "FNOMIN", c.fnomin),
        (DIMENSION, "UNLOADED_RADIUS", c.unloaded_radius),
        (SCALING, "LFZO", c.lfzo),
        (LATERAL, "PCY1", c.pcy1),
        (LATERAL, "PKY2", c.pky2),
    ];
    for (section, key, value) in positive {
        range_check(
            path,
            &entries,
            section,
            key,
            value,
            value > 0.0,
            "must be > 0",
            &mut errors,
        );
    }
    let non_negative: [(&'static str, &'static str, f64); 2] = [
        (VERTICAL, "VERTICAL_STIFFNESS", c.vertical_stiffness),
        (VERTICAL, "VERTICAL_DAMPING", c.vertical_damping),
    ];
    for (section, key, value) in non_negative {
        range_check(
            path,
            &entries,
            section,
            key,
            value,
            value >= 0.0,
            "must be ≥ 0",
            &mut errors,
        );
    }

    check_model_and_units(path, &entries, &mut errors);

    errors.sort_by_key(error_line);
    errors.extend(missing);
    match errors.len() {
        0 => Ok(c),
        1 => Err(errors.pop().expect("one error")),
        _ => Err(TirError::Several {
            path: path.to_string(),
            errors,
        }),
    }
}

/// Reads every `KEY = value` line into a map keyed by (SECTION, KEY) of the sections this reader
/// knows (plus `[MODEL]` and `[UNITS]`), reporting malformed lines and duplicates.
fn scan(
    text: &str,
    path: &str,
    errors: &mut Vec<TirError>,
) -> HashMap<(&'static str, &'static str), Entry> {
    let mut entries: HashMap<(&'static str, &'static str), Entry> = HashMap::new();
    let mut section = String::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let syntax = |reason: &str| TirError::Syntax {
            path: path.to_string(),
            line,
            reason: reason.to_string(),
        };
        let content = match strip_comment(raw) {
            Ok(s) => s.trim(),
            Err(reason) => {
                errors.push(syntax(reason));
                continue;
            }
        };
        if content.is_empty() {
            continue;
        }
        if let Some(rest) = content.strip_prefix('[') {
            match rest.strip_suffix(']') {
                Some(name) => section = name.trim().to_ascii_uppercase(),
                None => errors.push(syntax("section header without closing ']'")),
            }
            continue;
        }
        let read_here = READ_SECTIONS.contains(&section.as_str());
        let Some((key, value)) = content.split_once('=') else {
            if read_here {
                errors.push(syntax(&format!("expected KEY = value in [{section}]")));
            }
            continue;
        };
        let key = key.trim().to_ascii_uppercase();
        if key.is_empty() {
            if read_here {
                errors.push(syntax("missing key before '='"));
            }
            continue;
        }
        // Only keys this reader looks at are kept (as static names, so lookups need no allocation).
        let Some((sec, k)) = known_key(&section, &key) else {
            continue;
        };
        let entry = Entry {
            line,
            value: value.trim().to_string(),
        };
        if let Some(first) = entries.get(&(sec, k)) {
            errors.push(TirError::Duplicate {
                path: path.to_string(),
                line,
                section: sec.to_string(),
                key: k.to_string(),
                first_line: first.line,
            });
        } else {
            entries.insert((sec, k), entry);
        }
    }
    entries
}

/// The (section, key) pairs the reader looks at besides the coefficients of [`TIRE_COEFFS`]:
/// the model and units it checks and the camber scaling it accepts only as 1.
const OTHER_KEYS: [(&str, &str); 7] = [
    ("MODEL", "FITTYP"),
    ("UNITS", "LENGTH"),
    ("UNITS", "FORCE"),
    ("UNITS", "ANGLE"),
    ("UNITS", "TIME"),
    (SCALING, "LGAX"),
    (SCALING, "LGAY"),
];

/// The static (section, key) of a key this reader looks at.
fn known_key(section: &str, key: &str) -> Option<(&'static str, &'static str)> {
    let coeffs = TIRE_COEFFS.iter().map(|c| (c.section, c.key));
    OTHER_KEYS
        .into_iter()
        .chain(coeffs)
        .find(|(s, k)| *s == section && *k == key)
}

/// The line without its `$` / `!` comment; quotes (`'…'`, `"…"`) protect those characters.
fn strip_comment(line: &str) -> Result<&str, &'static str> {
    let mut quote: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match (quote, ch) {
            (None, '$' | '!') => return Ok(&line[..i]),
            (None, '\'' | '"') => quote = Some(ch),
            (Some(q), _) if ch == q => quote = None,
            _ => {}
        }
    }
    match quote {
        None => Ok(line),
        Some(_) => Err("unterminated quoted string"),
    }
}

/// The value of a numeric key: finite, Fortran `1.0D+3` accepted.
fn number(path: &str, e: &Entry, key: &str) -> Result<f64, TirError> {
    let text = e.value.as_str();
    let parsed = text.replace(['D', 'd'], "e").parse::<f64>();
    match parsed {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(TirError::NotFinite {
            path: path.to_string(),
            line: e.line,
            key: key.to_string(),
            value: text.to_string(),
        }),
        Err(_) => Err(TirError::NotANumber {
            path: path.to_string(),
            line: e.line,
            key: key.to_string(),
            value: text.to_string(),
        }),
    }
}

fn unsupported(path: &str, e: &Entry, key: &str, reason: String) -> TirError {
    TirError::Unsupported {
        path: path.to_string(),
        line: e.line,
        key: key.to_string(),
        reason,
    }
}

#[allow(clippy::too_many_arguments)]
fn range_check(
    path: &str,
    entries: &HashMap<(&'static str, &'static str), Entry>,
    section: &'static str,
    key: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
    errors: &mut Vec<TirError>,
) {
    // Only values read from the file: a missing key is already reported, a default is in range, a
    // value that failed to parse is already reported.
    if let Some(e) = entries.get(&(section, key)) {
        if !ok && number(path, e, key).is_ok() {
            errors.push(TirError::OutOfRange {
                path: path.to_string(),
                line: e.line,
                key: key.to_string(),
                value,
                reason,
            });
        }
    }
}

/// `[MODEL] FITTYP` must not be MF 6.x; `[UNITS]` must be SI (the coefficients are read as such).
fn check_model_and_units(
    path: &str,
    entries: &HashMap<(&'static str, &'static str), Entry>,
    errors: &mut Vec<TirError>,
) {
    if let Some(e) = entries.get(&("MODEL", "FITTYP")) {
        if let Ok(fittyp) = e.value.parse::<f64>() {
            if fittyp == 61.0 || fittyp == 62.0 {
                errors.push(unsupported(
                    path,
                    e,
                    "FITTYP",
                    format!("{fittyp}: an MF 6.1/6.2 file; only PAC2002 (MF 5.x) equations are modelled"),
                ));
            }
        }
    }
    let si: [(&str, &[&str]); 4] = [
        ("LENGTH", &["meter", "meters", "metre", "metres", "m"]),
        ("FORCE", &["newton", "newtons", "n"]),
        ("ANGLE", &["radian", "radians", "rad"]),
        ("TIME", &["second", "seconds", "sec", "s"]),
    ];
    for (key, accepted) in si {
        if let Some(e) = entries.get(&("UNITS", key)) {
            let unit = e
                .value
                .trim_matches(|c| c == '\'' || c == '"')
                .trim()
                .to_ascii_lowercase();
            if !accepted.contains(&unit.as_str()) {
                errors.push(unsupported(
                    path,
                    e,
                    key,
                    format!(
                        "unit '{unit}' is not supported (expected '{}')",
                        accepted[0]
                    ),
                ));
            }
        }
    }
}

/// File order for reporting (0 for errors without a line).
fn error_line(e: &TirError) -> usize {
    match e {
        TirError::Syntax { line, .. }
        | TirError::NotANumber { line, .. }
        | TirError::NotFinite { line, .. }
        | TirError::OutOfRange { line, .. }
        | TirError::Duplicate { line, .. }
        | TirError::Unsupported { line, .. } => *line,
        TirError::Missing { .. } | TirError::Several { .. } => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The six required keys and nothing else.
    const MINIMAL: &str = "\
[DIMENSION]
UNLOADED_RADIUS = 0.3
[VERTICAL]
FNOMIN = 4000
[LATERAL_COEFFICIENTS]
PCY1 = 1.3
PDY1 = 1.0
PKY1 = -15
PKY2 = 2
";

    fn err(text: &str) -> TirError {
        parse_tir(text, "t.tir").expect_err("should be refused")
    }

    fn msg(text: &str) -> String {
        err(text).to_string()
    }

    #[test]
    fn minimal_file_defaults_coefficients_to_zero_and_scaling_to_one() {
        let c = parse_tir(MINIMAL, "t.tir").unwrap();
        assert_eq!(
            (c.fnomin, c.unloaded_radius, c.pcy1, c.pdy1, c.pky1, c.pky2),
            (4000.0, 0.3, 1.3, 1.0, -15.0, 2.0)
        );
        assert_eq!(
            (
                c.pdy2,
                c.pey1,
                c.phy3,
                c.pvy4,
                c.pcx1,
                c.pkx1,
                c.vertical_damping
            ),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        );
        let scaling = [
            c.lfzo, c.lcx, c.lmux, c.lex, c.lkx, c.lhx, c.lvx, c.lcy, c.lmuy, c.ley, c.lky, c.lhy,
            c.lvy,
        ];
        assert!(scaling.iter().all(|&x| x == 1.0), "{scaling:?}");
    }

    #[test]
    fn comments_quotes_case_and_fortran_exponents() {
        let text = "\
$---------------------------------------------- header
! : COMMENT : a tire's comment with 'quotes
[MDI_HEADER]
FILE_TYPE = 'tir'   $ trailing comment
COMMENT = 'price $ 5 ! not a comment'
[units]
length = 'meter'
[Dimension]
  unloaded_radius=0.313D+0 ! Fortran exponent
[SHAPE]
{radial width}
 1.0    0.0
 0.9    1.0
[VERTICAL]
FNOMIN                   = 4.0e+003          $Nominal wheel load
Vertical_Stiffness       = 2.1d5
[LATERAL_COEFFICIENTS]
PCY1 = 1.193
pdy1 = -0.990 $ ISO sign
PKY1 = -14.95
PKY2 = 2.130
PHY1 = .003
[SCALING_COEFFICIENTS]
LMUY = 0.8
LGAY = 1
";
        let c = parse_tir(text, "t.tir").unwrap();
        assert_eq!(c.unloaded_radius, 0.313);
        assert_eq!(c.fnomin, 4000.0);
        assert_eq!(c.vertical_stiffness, 2.1e5);
        assert_eq!(
            (c.pcy1, c.pdy1, c.pky1, c.pky2, c.phy1),
            (1.193, -0.990, -14.95, 2.13, 0.003)
        );
        assert_eq!(c.lmuy, 0.8);
    }

    /// Every field is read from its own key: give each key a distinct value and find it back in the
    /// field of the same position.
    #[test]
    fn every_field_comes_from_its_key() {
        let keys: Vec<(&str, &str)> = TIRE_COEFFS.iter().map(|c| (c.section, c.key)).collect();
        let mut text = String::new();
        for (i, (section, key)) in keys.iter().enumerate() {
            text.push_str(&format!("[{section}]\n{key} = {}\n", i + 1));
        }
        let c = parse_tir(&text, "t.tir").unwrap();
        let words: &[f64] = bytemuck::cast_slice(std::slice::from_ref(&c));
        for (i, w) in words.iter().enumerate() {
            assert_eq!(
                *w,
                (i + 1) as f64,
                "field {i} should come from {:?}",
                keys[i]
            );
        }
    }

    /// The table's keys are the field names in upper case, each (section, key) once, each in a
    /// section this reader reads; the required ones are the six the module docs name.
    #[test]
    fn the_coefficient_table_is_consistent() {
        let mut seen = std::collections::HashSet::new();
        for c in &TIRE_COEFFS {
            assert_eq!(c.key.to_ascii_lowercase(), c.name, "{c:?}");
            assert!(READ_SECTIONS.contains(&c.section), "{c:?}");
            assert!(seen.insert((c.section, c.key)), "{c:?} twice");
            assert!(!OTHER_KEYS.contains(&(c.section, c.key)), "{c:?}");
        }
        let required: Vec<&str> = TIRE_COEFFS
            .iter()
            .filter(|c| c.default.is_none())
            .map(|c| c.key)
            .collect();
        assert_eq!(
            required,
            ["FNOMIN", "UNLOADED_RADIUS", "PCY1", "PDY1", "PKY1", "PKY2"]
        );
    }

    #[test]
    fn ranges_are_read_and_checked() {
        let c = parse_tir(MINIMAL, "t.tir").unwrap();
        assert_eq!(
            (c.kpumin, c.kpumax, c.alpmin, c.alpmax, c.cammin, c.cammax, c.fzmin, c.fzmax),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            "absent ranges are (0, 0): no limit"
        );
        let text = format!(
            "{MINIMAL}[INCLINATION_ANGLE_RANGE]\nCAMMIN = -0.26181\nCAMMAX = 0.26181\n\
             [VERTICAL_FORCE_RANGE]\nFZMIN = 200\nFZMAX = 9000\n"
        );
        let c = parse_tir(&text, "t.tir").unwrap();
        assert_eq!(
            (c.cammin, c.cammax, c.fzmin, c.fzmax),
            (-0.26181, 0.26181, 200.0, 9000.0)
        );
        // Half a range.
        let text = format!("{MINIMAL}[SLIP_ANGLE_RANGE]\nALPMIN = -1\n");
        assert_eq!(msg(&text), "t.tir: [SLIP_ANGLE_RANGE] ALPMAX missing");
        // An empty or inverted range.
        let text = format!("{MINIMAL}[LONG_SLIP_RANGE]\nKPUMIN = 1.5\nKPUMAX = -1.5\n");
        assert_eq!(msg(&text), "t.tir: line 12: KPUMAX: -1.5 must be > KPUMIN");
        let text = format!("{MINIMAL}[VERTICAL_FORCE_RANGE]\nFZMIN = -1\nFZMAX = 100\n");
        assert!(msg(&text).ends_with("must be ≥ 0"), "{}", msg(&text));
    }

    #[test]
    fn not_a_number_names_file_line_and_key() {
        let text = MINIMAL.replace("PDY1 = 1.0", "PDY1 = abc");
        assert_eq!(msg(&text), "t.tir: line 7: PDY1: not a number 'abc'");
        for bad in ["'1.0'", "1.0 2.0", "1,0", "", "--1", "1e"] {
            let text = MINIMAL.replace("PDY1 = 1.0", &format!("PDY1 = {bad}"));
            assert!(
                matches!(err(&text), TirError::NotANumber { line: 7, .. }),
                "{bad}"
            );
        }
    }

    #[test]
    fn non_finite_values_are_refused() {
        for bad in ["inf", "-inf", "NaN", "1e999", "-1D999", "infinity"] {
            let text = MINIMAL.replace("PKY1 = -15", &format!("PKY1 = {bad}"));
            assert_eq!(
                msg(&text),
                format!("t.tir: line 8: PKY1: not finite '{bad}'")
            );
        }
    }

    #[test]
    fn missing_required_keys_name_section_and_key() {
        let text = MINIMAL.replace("PKY1 = -15\n", "");
        assert_eq!(msg(&text), "t.tir: [LATERAL_COEFFICIENTS] PKY1 missing");
        // All of them at once, each reported.
        let e = err("[MODEL]\nUSE_MODE = 4\n");
        let TirError::Several { errors, .. } = &e else {
            panic!("{e}")
        };
        assert_eq!(errors.len(), 6, "{e}");
        let text = e.to_string();
        for key in ["FNOMIN", "UNLOADED_RADIUS", "PCY1", "PDY1", "PKY1", "PKY2"] {
            assert!(text.contains(&format!("{key} missing")), "{text}");
        }
        // A key in the wrong section is not found.
        let text = MINIMAL
            .replace("[VERTICAL]\nFNOMIN = 4000\n", "")
            .replace("PKY2 = 2", "PKY2 = 2\nFNOMIN = 4000");
        assert_eq!(msg(&text), "t.tir: [VERTICAL] FNOMIN missing");
    }

    #[test]
    fn out_of_range_values_are_refused() {
        for bad in ["0", "-1", "-4000", "-2.2e-16"] {
            let text = MINIMAL.replace("FNOMIN = 4000", &format!("FNOMIN = {bad}"));
            assert!(
                msg(&text).starts_with("t.tir: line 4: FNOMIN: ")
                    && msg(&text).ends_with("must be > 0"),
                "{bad}: {}",
                msg(&text)
            );
            for (old, key) in [
                ("UNLOADED_RADIUS = 0.3", "UNLOADED_RADIUS"),
                ("PCY1 = 1.3", "PCY1"),
                ("PKY2 = 2", "PKY2"),
            ] {
                let text = MINIMAL.replace(old, &format!("{key} = {bad}"));
                assert!(
                    matches!(err(&text), TirError::OutOfRange { .. }),
                    "{key} = {bad}"
                );
            }
            let text = format!("{MINIMAL}[SCALING_COEFFICIENTS]\nLFZO = {bad}\n");
            assert!(
                matches!(err(&text), TirError::OutOfRange { line: 11, .. }),
                "LFZO = {bad}"
            );
        }
        for bad in ["-1", "-1e-9"] {
            let text = format!("{MINIMAL}[VERTICAL]\nVERTICAL_DAMPING = {bad}\n");
            assert!(msg(&text).ends_with("must be ≥ 0"), "{}", msg(&text));
        }
    }

    #[test]
    fn malformed_lines_in_read_sections_are_refused() {
        let text = MINIMAL.replace("PCY1 = 1.3", "PCY1 1.3");
        assert!(
            msg(&text).contains("t.tir: line 6: expected KEY = value in [LATERAL_COEFFICIENTS]")
        );
        let text = MINIMAL.replace("[VERTICAL]", "[VERTICAL");
        assert!(msg(&text).lines().next().unwrap().contains("problems"));
        assert!(msg(&text).contains("t.tir: line 3: section header without closing ']'"));
        let text = MINIMAL.replace("PCY1 = 1.3", "= 1.3");
        assert!(msg(&text).contains("t.tir: line 6: missing key before '='"));
        let text = format!("{MINIMAL}[MODEL]\nCOMMENT = 'open\n");
        assert_eq!(msg(&text), "t.tir: line 11: unterminated quoted string");
    }

    #[test]
    fn duplicate_keys_are_refused() {
        let text = MINIMAL.replace("PKY2 = 2", "PKY2 = 2\npky2 = 3");
        assert_eq!(
            msg(&text),
            "t.tir: line 10: [LATERAL_COEFFICIENTS] PKY2 given twice (first on line 9)"
        );
    }

    #[test]
    fn unsupported_settings_are_refused() {
        let text = format!("{MINIMAL}[SCALING_COEFFICIENTS]\nLGAY = 0.5\n");
        assert_eq!(
            msg(&text),
            "t.tir: line 11: LGAY: 0.5: camber scaling other than 1 is not modelled"
        );
        let text = format!("[MODEL]\nFITTYP = 61\n{MINIMAL}");
        assert!(
            msg(&text).starts_with("t.tir: line 2: FITTYP: 61: an MF 6.1/6.2 file"),
            "{}",
            msg(&text)
        );
        let text = format!("[MODEL]\nFITTYP = 5\n{MINIMAL}");
        assert!(parse_tir(&text, "t.tir").is_ok());
        let text = format!("[UNITS]\nLENGTH = 'mm'\nFORCE = 'newton'\n{MINIMAL}");
        assert_eq!(
            msg(&text),
            "t.tir: line 2: LENGTH: unit 'mm' is not supported (expected 'meter')"
        );
        let text =
            format!("[UNITS]\nLENGTH = 'METER'\nANGLE = 'radians'\nTIME = 'second'\n{MINIMAL}");
        assert!(parse_tir(&text, "t.tir").is_ok());
    }

    #[test]
    fn several_problems_are_all_reported_in_file_order() {
        let text = MINIMAL
            .replace("PDY1 = 1.0", "PDY1 = x")
            .replace("FNOMIN = 4000", "FNOMIN = -1")
            .replace("PKY2 = 2\n", "");
        let e = err(&text);
        let TirError::Several { path, errors } = &e else {
            panic!("{e}")
        };
        assert_eq!(path, "t.tir");
        let lines: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
        assert_eq!(
            lines,
            [
                "t.tir: line 4: FNOMIN: -1 must be > 0",
                "t.tir: line 7: PDY1: not a number 'x'",
                "t.tir: [LATERAL_COEFFICIENTS] PKY2 missing",
            ]
        );
        assert!(e
            .to_string()
            .starts_with("t.tir: 3 problems:\n  t.tir: line 4"));
    }
}
