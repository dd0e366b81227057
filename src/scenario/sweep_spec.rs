//! The sweep sections of a scenario: further grid axes (`[[grid.axis]]`) and Monte Carlo sampling
//! (`[sampling]`, `[[sampling.param]]`), checked into [`SweepAxis`] and [`SampledParam`] lists.
//!
//! Besides the field rules, every distribution's support (a closed interval: normals are cut at
//! ±6 sd, see [`crate::num::dist`]) and every axis value must satisfy the varied parameter's own
//! rule for every word it sets (e.g. a scale factor on `body.sprung_mass_kg` must keep the mass
//! positive over the whole support); the cross-field rules a combination of values can break are
//! checked per run by [`crate::scenario::param_path::check_run_params`] before a sweep starts.

use crate::model::params::Params;
use crate::num::dist::{Dist, MIN_TRUNCATED_MASS, NORMAL_CUT_SD};
use crate::num::normal::normal_interval_mass;
use crate::scenario::check::{Ck, Rule};
use crate::scenario::common::axis;
use crate::scenario::file::{
    DistKind, GridAxis, GridAxisFile, SampledParamFile, SamplingFile, ScenarioFile, ValueMode,
};
use crate::scenario::param_path::{resolve, Context, ParamTarget};
use crate::scenario::table::{kinded_struct, sampled_param_table, Use};

/// Most runs per cell (the per-cell buffer of max |LTR| values for `ltr_p95` is 8 bytes a run).
pub const MAX_SAMPLES: u64 = 10_000_000;
/// Most cells a grid may have.
pub const MAX_CELLS: u64 = 1_000_000_000;

pub use crate::report::runs_csv::RESERVED_COLUMNS;

/// A further grid axis.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepAxis {
    /// Its column in `runs.csv` and `cells.csv`.
    pub column: String,
    /// The parameter it sets.
    pub target: ParamTarget,
    /// Whether the values are file values or factors on the nominal.
    pub mode: ValueMode,
    /// The values, in order.
    pub values: Vec<f64>,
}

/// A sampled parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledParam {
    /// Its column in `runs.csv`.
    pub column: String,
    /// The parameter it sets.
    pub target: ParamTarget,
    /// Whether draws are file values or factors on the nominal.
    pub mode: ValueMode,
    /// The distribution of the draws (of the factor in scale mode).
    pub dist: Dist,
}

/// The checked sweep sections and their resolved file form.
pub(crate) struct SweepSpec {
    pub(crate) axes: Vec<SweepAxis>,
    pub(crate) sampled: Vec<SampledParam>,
    pub(crate) samples: u64,
    pub(crate) resolved_axes: Option<Vec<GridAxisFile>>,
    pub(crate) resolved_sampling: Option<SamplingFile>,
}

/// Checks `[[grid.axis]]` and `[sampling]` of `raw`; `base_cells` is speeds × angles.
pub(crate) fn sweep_spec(
    raw: &ScenarioFile,
    ck: &mut Ck,
    cx: &Context,
    base_cells: u64,
) -> Option<SweepSpec> {
    let start = ck.count();
    let mut taken: Vec<(String, ParamTarget)> = Vec::new();
    let mut columns: Vec<String> = Vec::new();

    let raw_axes = raw.grid.as_ref().and_then(|g| g.axis.as_ref());
    let mut axes = Vec::new();
    let mut cells = base_cells;
    for (k, a) in raw_axes
        .map(|v| v.as_slice())
        .unwrap_or(&[])
        .iter()
        .enumerate()
    {
        let at = format!("grid.axis[{k}]");
        let target = param(a.param.as_deref(), &at, ck, cx, &taken);
        let mode = a.mode.unwrap_or(ValueMode::Absolute);
        let values = match &a.values {
            None => {
                ck.push(&format!("{at}.values"), "required field missing");
                None
            }
            Some(v) => axis(v, &format!("{at}.values"), ck),
        };
        let column = column_name(a.name.as_deref(), target.as_ref(), mode, &at, ck, &columns);
        let (Some(target), Some(values), Some(column)) = (target, values, column) else {
            continue;
        };
        for (j, v) in values.iter().enumerate() {
            if let Some((label, x)) = target.violation(*v, mode) {
                ck.push(
                    &format!("{at}.values[{j}]"),
                    format!(
                        "{label} must be {}, got {x}{}",
                        target.rule_text(),
                        scale_note(mode, *v)
                    ),
                );
            }
        }
        cells = cells.saturating_mul(values.len() as u64);
        taken.push((at, target.clone()));
        columns.push(column.clone());
        axes.push(SweepAxis {
            column,
            target,
            mode,
            values,
        });
    }
    if cells > MAX_CELLS {
        ck.push(
            "grid",
            format!("{cells} cells (the product of the axis lengths); at most {MAX_CELLS}"),
        );
    }

    let s = raw.sampling.as_ref();
    let samples = match s.and_then(|s| s.samples) {
        None => 1,
        Some(n) if (1..=MAX_SAMPLES).contains(&n) => n,
        Some(n) => {
            ck.push(
                "sampling.samples",
                format!("must be in 1..={MAX_SAMPLES}, got {n}"),
            );
            1
        }
    };
    let mut sampled = Vec::new();
    let mut resolved_params = Vec::new();
    for (k, d) in s
        .and_then(|s| s.param.as_ref())
        .map(|v| v.as_slice())
        .unwrap_or(&[])
        .iter()
        .enumerate()
    {
        let at = format!("sampling.param[{k}]");
        let target = param(d.param.as_deref(), &at, ck, cx, &taken);
        let mode = d.mode.unwrap_or(ValueMode::Absolute);
        let dist = distribution(d, &at, ck);
        let column = column_name(d.name.as_deref(), target.as_ref(), mode, &at, ck, &columns);
        let (Some(target), Some((dist, resolved)), Some(column)) = (target, dist, column) else {
            continue;
        };
        support_check(&target, mode, &dist, d, &at, ck);
        taken.push((at, target.clone()));
        columns.push(column.clone());
        resolved_params.push(SampledParamFile {
            param: Some(target.path.clone()),
            mode: Some(mode),
            name: Some(column.clone()),
            ..resolved
        });
        sampled.push(SampledParam {
            column,
            target,
            mode,
            dist,
        });
    }
    if ck.count() > start {
        return None;
    }
    let resolved_axes = raw_axes.map(|_| {
        axes.iter()
            .map(|a| GridAxisFile {
                param: Some(a.target.path.clone()),
                values: Some(GridAxis::List(a.values.clone())),
                mode: Some(a.mode),
                name: Some(a.column.clone()),
            })
            .collect()
    });
    let resolved_sampling = s.map(|_| SamplingFile {
        samples: Some(samples),
        param: Some(resolved_params),
    });
    Some(SweepSpec {
        axes,
        sampled,
        samples,
        resolved_axes,
        resolved_sampling,
    })
}

fn scale_note(mode: ValueMode, v: f64) -> String {
    match mode {
        ValueMode::Absolute => String::new(),
        ValueMode::Scale => format!(" (factor {v} × the nominal value)"),
    }
}

/// The target of `param`, refused when unknown or already varied.
fn param(
    path: Option<&str>,
    at: &str,
    ck: &mut Ck,
    cx: &Context,
    taken: &[(String, ParamTarget)],
) -> Option<ParamTarget> {
    let field = format!("{at}.param");
    let Some(path) = path else {
        ck.push(
            &field,
            "required field missing: the parameter's path, e.g. \"body.cg_height_m\"",
        );
        return None;
    };
    match resolve(path, cx) {
        Err(why) => {
            ck.push(&field, why.to_string());
            None
        }
        Ok(t) => {
            if let Some((other, o)) = taken.iter().find(|(_, o)| o.overlaps(&t)) {
                ck.push(
                    &field,
                    format!(
                        "{} is already varied by {other} ({}); a parameter may vary in one place only",
                        t.path, o.path
                    ),
                );
                return None;
            }
            Some(t)
        }
    }
}

fn column_name(
    name: Option<&str>,
    target: Option<&ParamTarget>,
    mode: ValueMode,
    at: &str,
    ck: &mut Ck,
    columns: &[String],
) -> Option<String> {
    let field = format!("{at}.name");
    let name = match (name, target) {
        (Some(n), _) => n.to_string(),
        (None, Some(t)) => match mode {
            ValueMode::Absolute => t.path.clone(),
            ValueMode::Scale => format!("{}:scale", t.path),
        },
        (None, None) => return None,
    };
    let ok_char = |c: char| c.is_ascii_alphanumeric() || "_.:[]*-".contains(c);
    if name.is_empty() || !name.chars().all(ok_char) {
        ck.push(
            &field,
            format!("\"{name}\": a column name uses only letters, digits and _ . : [ ] * -"),
        );
        return None;
    }
    if RESERVED_COLUMNS.contains(&name.as_str()) {
        ck.push(
            &field,
            format!("\"{name}\" is a column rollsweep writes itself; choose another name"),
        );
        return None;
    }
    if columns.contains(&name) {
        ck.push(
            &field,
            format!("column \"{name}\" is used twice; give a distinct name"),
        );
        return None;
    }
    Some(name)
}

sampled_param_table! { kinded_struct [
    /// The checked numbers of a `[[sampling.param]]` (`None`: not used by its `dist`).
    struct DistTable: SampledParamFile => Params<f64>; kind DistKind;
] }

/// The distribution of a `[[sampling.param]]` and its resolved file form (dist fields only).
fn distribution(d: &SampledParamFile, at: &str, ck: &mut Ck) -> Option<(Dist, SampledParamFile)> {
    let f = |n: &str| format!("{at}.{n}");
    let Some(kind) = d.dist else {
        ck.push(
            &f("dist"),
            "required field missing: fixed, normal, truncated_normal, uniform or log_normal",
        );
        return None;
    };
    let why = format!("by dist \"{}\"", kind.name());
    // `param`, `mode` and `name` are checked around it (their resolved form is the caller's).
    let mut c = DistTable::check(d, kind, ck, &f, &why, &mut |_, _, _| {})?;
    c.dist = Some(kind);
    let out = match kind {
        DistKind::Fixed => Dist::Fixed { value: c.value? },
        DistKind::Normal => Dist::Normal {
            mean: c.mean?,
            sd: c.sd?,
        },
        DistKind::TruncatedNormal => {
            let (mean, sd) = (c.mean?, c.sd?);
            let lower = *c.lower.get_or_insert(mean - NORMAL_CUT_SD * sd);
            let upper = *c.upper.get_or_insert(mean + NORMAL_CUT_SD * sd);
            if lower > upper {
                ck.push(
                    &f("upper"),
                    format!("must be ≥ lower = {lower}, got {upper}"),
                );
                return None;
            }
            if sd == 0.0 {
                if !(lower..=upper).contains(&mean) {
                    ck.push(
                        &f("mean"),
                        format!("with sd = 0 the mean {mean} must lie in [{lower}, {upper}]"),
                    );
                    return None;
                }
            } else {
                let mass = normal_interval_mass((lower - mean) / sd, (upper - mean) / sd);
                // NaN fails too.
                if mass.is_nan() || mass < MIN_TRUNCATED_MASS {
                    ck.push(
                        &f("lower"),
                        format!(
                            "[{lower}, {upper}] holds only {mass:.3e} of the normal ({mean}, {sd})'s \
                             probability (at least {MIN_TRUNCATED_MASS:e})"
                        ),
                    );
                    return None;
                }
            }
            Dist::TruncatedNormal {
                mean,
                sd,
                lower,
                upper,
            }
        }
        DistKind::Uniform => {
            let (lower, upper) = (c.lower?, c.upper?);
            if lower > upper {
                ck.push(
                    &f("upper"),
                    format!("must be ≥ lower = {lower}, got {upper}"),
                );
                return None;
            }
            Dist::Uniform { lower, upper }
        }
        DistKind::LogNormal => {
            let (log_mean, log_sd) = (c.log_mean?, c.log_sd?);
            let (lo, hi) = (
                (log_mean - NORMAL_CUT_SD * log_sd).exp(),
                (log_mean + NORMAL_CUT_SD * log_sd).exp(),
            );
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0) {
                ck.push(
                    &f("log_sd"),
                    format!(
                        "exp(log_mean ± 6 log_sd) = [{lo:e}, {hi:e}] leaves the finite positive numbers"
                    ),
                );
                return None;
            }
            Dist::LogNormal { log_mean, log_sd }
        }
    };
    Some((out, c.resolved()))
}

/// The distribution's support must keep every word the target sets within the parameter's rule.
fn support_check(
    t: &ParamTarget,
    mode: ValueMode,
    dist: &Dist,
    d: &SampledParamFile,
    at: &str,
    ck: &mut Ck,
) {
    let (lo, hi) = dist.support();
    for (end, x) in [("lower", lo), ("upper", hi)] {
        let Some((label, value)) = t.violation(x, mode) else {
            continue;
        };
        let (field, hint) = match dist {
            Dist::Fixed { .. } => ("value", String::new()),
            Dist::Normal { .. } => (
                "sd",
                format!(
                    " (a normal reaches mean {} 6 sd); truncate it (dist = \"truncated_normal\" \
                     with lower/upper) or reduce sd",
                    if end == "lower" { "−" } else { "+" }
                ),
            ),
            Dist::TruncatedNormal { .. } => {
                let given = if end == "lower" { d.lower } else { d.upper };
                if given.is_some() {
                    (end, String::new())
                } else {
                    (
                        "sd",
                        format!(" (the missing {end} bound is mean ∓ 6 sd); give {end}"),
                    )
                }
            }
            Dist::Uniform { .. } => (end, String::new()),
            Dist::LogNormal { .. } => (
                "log_sd",
                " (a log-normal reaches exp(log_mean ± 6 log_sd))".into(),
            ),
        };
        ck.push(
            &format!("{at}.{field}"),
            format!(
                "this distribution reaches {label} = {value}{}, but {label} must be {}{hint}",
                scale_note(mode, x),
                t.rule_text()
            ),
        );
        return;
    }
}
