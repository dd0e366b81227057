//! The parameter reference `docs/parameters.md`, generated from the parameter tables
//! (`model::param_tables`, through [`all_tables!`]) and the tire coefficient table
//! (`pac2002_table!`): every TOML path with its unit, rule, default, sweep path and doc, and the
//! `Params`/`AxleParams` word it writes. The test below fails when the file is stale;
//! `ROLLSWEEP_BLESS=1 cargo test --release --lib parameter_reference` rewrites it.

use std::fmt::Write;

use crate::model::param_tables::all_tables;
use crate::model::tire::{pac2002_table, TireCoeff, TIRE_COEFFS};
use crate::scenario::check::Rule;
use crate::scenario::common::{
    INITIAL_LATERAL_SPEED_RULE, INITIAL_ROLL_RATE_RULE, ROLLOVER_ANGLE_RULE,
};
use crate::scenario::file::defaults;
use crate::scenario::param_path::known_paths;
use crate::scenario::table::{
    axle_table, body_table, curb_table, initial_table, maneuver_table, reference_rows, road_table,
    rollover_table, simulation_table, speed_table, suspension_table,
};

/// One table line, as the reference shows it.
struct RefRow {
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    rule: Rule,
    kind: &'static str,
    default: Option<f64>,
    slot: &'static str,
    factor: &'static str,
    sweep: bool,
    doc: &'static [&'static str],
    word_doc: &'static [&'static str],
}

/// `(TOML path, struct of the slots, rows)` of every table, in the order of `all_tables!`.
macro_rules! reference_tables {
    ([] $($t:ident $p:literal => $s:ident;)*) => {
        fn tables() -> Vec<(&'static str, &'static str, Vec<RefRow>)> {
            vec![ $( ($p, stringify!($s), $t! { reference_rows [] }), )* ]
        }
    };
}
all_tables! { reference_tables [] }

/// The doc lines of a tire coefficient, by field name.
macro_rules! tire_docs {
    ($( $(#[doc = $doc:literal])* $name:ident: $section:literal $key:literal => $default:expr, )*) => {
        fn tire_doc(name: &str) -> String {
            match name {
                $( stringify!($name) => one_line(&[$($doc),*]), )*
                _ => String::new(),
            }
        }
    };
}
pac2002_table!(tire_docs);

/// Doc lines as one table cell.
fn one_line(doc: &[&str]) -> String {
    let text: Vec<&str> = doc
        .iter()
        .map(|l| l.trim())
        .filter(|l| !l.is_empty())
        .collect();
    text.join(" ").replace('|', "\\|")
}

/// A default value as a file would write it.
fn number(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn row_text(path: &str, strukt: &str, r: &RefRow) -> String {
    let rule = if r.ty == "f64" {
        r.rule.text()
    } else {
        format!("({})", r.ty)
    };
    let default = match (r.kind, r.default) {
        ("default", Some(v)) => number(v),
        ("required", _) => "required".into(),
        ("derived", _) => "derived".into(),
        ("off", _) => "0 (off)".into(),
        ("by_kind", _) => "by kind".into(),
        _ => "by hand".into(),
    };
    let sweep = match sweep_path(path, r.name) {
        Some(p) if p.starts_with("axle[*]") => format!("`{p}`"),
        Some(_) => "yes".into(),
        None => "–".into(),
    };
    let mut word = match (r.slot, r.factor) {
        ("none", _) => "–".to_string(),
        (s, "") => format!("`{strukt}.{s}`"),
        (s, "DEG") => format!("`{strukt}.{s}` (× π/180)"),
        (s, a) => format!("`{strukt}.{s}` (× {a})"),
    };
    if !r.word_doc.is_empty() {
        word = format!("{word}: {}", one_line(r.word_doc));
    }
    format!(
        "| `{path}.{}` | {} | {rule} | {default} | {sweep} | {word} | {} |\n",
        r.name,
        r.unit,
        one_line(r.doc)
    )
}

/// The sweep path of field `name` of table `path` (`axle[*].…` for an axle field), if it is one
/// of `param_path::known_paths` (the table lines' `sweep` fields and the special cases such as
/// `body.cg_x_m`).
fn sweep_path(path: &str, name: &str) -> Option<String> {
    let p = format!("{}.{name}", path.replace("axle[i]", "axle[*]"));
    known_paths().contains(&p).then_some(p)
}

/// The text of `docs/parameters.md`.
fn parameter_reference() -> String {
    let mut s = String::from(
        "# Parameter reference\n\n\
         <!-- Generated from src/model/param_tables.rs and src/model/tire.rs by the test \
         `scenario::reference::tests::parameter_reference_is_current`; do not edit. \
         `ROLLSWEEP_BLESS=1 cargo test --release --lib parameter_reference` rewrites it. -->\n\n\
         Every field of the tables declared in `src/model/param_tables.rs` (one line each; \
         CONTRIBUTING.md *Adding a parameter*), in file order: its TOML path (`axle[i]` is any \
         `[[axle]]`, 0-based), unit, rule (every number must also be finite), default \
         (`required`; a number; `derived`: computed from other fields when absent, as the \
         meaning says; `0 (off)`: a feature that is off unless given; `by kind`: as the section's `kind` says in \
         the meaning; `by hand`: see the \
         meaning), whether it is a sweep path (grid axes, sampled parameters; `axle[*]` for \
         every axle), and the `Params`/`AxleParams` word it writes (`–`: none of its own). \
         The sections without a table — the top level, `[grid]`, \
         `[[grid.axis]]`, `[sampling]` and the `[tire]` file/preset choice — are \
         in [scenario.md](scenario.md), with the rules across fields and the parameter paths.\n",
    );
    for (path, strukt, rows) in tables() {
        let title = match path {
            "axle[i]" => "[[axle]]".to_string(),
            p => format!("[{}]", p.replace("axle[i].", "axle.")),
        };
        let _ = write!(
            s,
            "\n## `{title}`\n\n| field | unit | rule | default | sweep | word | meaning |\n|---|---|---|---|---|---|---|\n"
        );
        for r in &rows {
            s.push_str(&row_text(path, strukt, r));
        }
    }
    s.push_str(
        "\n## `[tire]` coefficients\n\n\
         Inline in a vehicle's `[tire]` (or read from its `.tir` file, section and key as \
         shown); each is the word `TireCoeffs.NAME` of `Params.tire` and the sweep path \
         `tire.NAME`, but for `vertical_stiffness` and `vertical_damping` (the model uses each \
         axle's own value: vary `axle[*].tire_vertical_…`). Without a file or preset the coefficients without a default are \
         required.\n\n\
         | field | `.tir` key | default | meaning |\n|---|---|---|---|\n",
    );
    for c in &TIRE_COEFFS {
        let TireCoeff {
            name,
            section,
            key,
            default,
        } = c;
        let d = default.map_or("required".into(), number);
        let _ = writeln!(
            s,
            "| `tire.{name}` | `[{section}]` `{key}` | {d} | {} |",
            tire_doc(name)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_reference_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/parameters.md");
        let want = parameter_reference();
        if std::env::var_os("ROLLSWEEP_BLESS").is_some() {
            std::fs::write(path, &want).expect("write docs/parameters.md");
            return;
        }
        let got = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            got == want,
            "docs/parameters.md is stale: rewrite it with \
             ROLLSWEEP_BLESS=1 cargo test --release --lib parameter_reference"
        );
    }

    #[test]
    fn the_reference_has_every_table_line_once() {
        let text = parameter_reference();
        let mut n = 0;
        for (path, _, rows) in tables() {
            for r in &rows {
                let cell = format!("| `{path}.{}` |", r.name);
                assert_eq!(text.matches(&cell).count(), 1, "{cell}");
                n += 1;
            }
        }
        assert!(n > 60, "only {n} table lines");
        for c in &TIRE_COEFFS {
            assert_eq!(text.matches(&format!("| `tire.{}` |", c.name)).count(), 1);
        }
    }

    #[test]
    fn the_sweep_lines_are_the_known_paths_and_the_special_cases() {
        for (path, _, rows) in tables() {
            for r in &rows {
                // Sweep paths of lines without a word of their own, special-cased in
                // param_path.rs: the CG shift, and the road's PSD level (the per-run road spec).
                let special = (path == "body" && r.name == "cg_x_m")
                    || (path == "road" && r.name == "gd_n0_m3");
                assert_eq!(
                    sweep_path(path, r.name).is_some(),
                    r.sweep || special,
                    "{path}.{}",
                    r.name
                );
            }
        }
    }
}
