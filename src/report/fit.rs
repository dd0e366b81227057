//! A fit of a sweep folder or `runs.csv` file: reads the sweep, runs the [`analyse`] of it, prints the
//! report and writes `rsm.json`, `threshold.csv`, the plots (`p_rollover_map.svg`,
//! `surface_contours.svg`, `residuals.svg`) and `report.html` into the output folder (default:
//! the input's folder).
//!
//! Bad input — a missing file or column, an empty file, fewer distinct design points than terms,
//! a constant response, bad options — is reported as `FILE: FIELD: REASON` (exit 2) before
//! anything is written; every file is written atomically.
//!
//! `threshold.csv` has one row per speed (51 over the sampled range): `speed_mps`,
//! `swa_max_safe_deg` (the largest safe angle on the fitted surface, response = level), `in_region`
//! (1 when that root lies in the sampled box — always, as the search covers the swept range only),
//! `swa_band_low_deg`, `swa_band_high_deg` (the 95 % bootstrap band), then per logistic contour
//! P = 50 %, 10 %, 1 %: `p50_swa_deg`, `p50_in_region`, …, `p01_swa_deg`, `p01_in_region`, then
//! `crossing` (`root`; `below_level_throughout`: the surface stays below the level over the whole
//! swept range, the angle is empty; `at_level_from_start`: at or above it from the start, empty)
//! and `rolled_below` (runs at that speed that rolled where the surface says safe: only at swept
//! speeds, empty between them). Other factor names give the same columns with their names
//! (`{x2 stem}_max_safe_{unit}`, …).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde_json::{json, Value};

use crate::report::csv_out::num;
use crate::report::fit_figures as figures;
use crate::report::fit_text::{self as text, g};
use crate::report::html::{self, Figure, Page};
use crate::report::plot;
use crate::report::write_atomic;

use crate::rsm::analysis::{analyse, Analysis, Method, SafeAt, Settings, Verdicts};
use crate::rsm::root::Crossing;
use crate::rsm::runs::{cells_from_file, cells_from_runs, select, Table};
use crate::rsm::summary::{self, SweepSummary};
use crate::rsm::verdict::LineCheck;
use crate::rsm::RsmError;

use super::fit_error::{FitError, OptionProblem};

/// Options of `rollsweep fit`.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// A sweep folder (with `runs.csv`) or a `runs.csv` file.
    pub input: PathBuf,
    /// Response column (default `ltr_max`).
    pub response: String,
    /// The two factor columns: abscissa (speed), ordinate (steering-wheel angle).
    pub factors: [String; 2],
    /// Polynomial order 1–4 (default 2).
    pub order: u32,
    /// Mixed terms (default true).
    pub interactions: bool,
    /// Threshold level of the response (default 1.0).
    pub level: f64,
    /// Keep the runs with saturated |LTR| in the least-squares LTR surface (and make it the
    /// primary one).
    pub include_saturated: bool,
    /// How saturated runs enter the primary LTR surface (default: censored).
    pub method: Method,
    /// Bootstrap replicates (default 200; 0: none).
    pub bootstrap: usize,
    /// Bootstrap seed (default 1).
    pub seed: u64,
    /// Output folder (default: the input's folder).
    pub out: Option<PathBuf>,
    /// Maximum steering-wheel angle, deg (default: `swa_max_deg` from `summary.json`).
    pub swa_max: Option<f64>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            input: PathBuf::from("out"),
            response: "ltr_max".into(),
            factors: ["speed_mps".into(), "swa_deg".into()],
            order: 2,
            interactions: true,
            level: 1.0,
            include_saturated: false,
            method: Method::Censored,
            bootstrap: 200,
            seed: 1,
            out: None,
            swa_max: None,
        }
    }
}

/// Names of the files `fit` writes (every file it may write in its output folder).
pub const FILES: [&str; 6] = [
    "rsm.json",
    "threshold.csv",
    "p_rollover_map.svg",
    "surface_contours.svg",
    "residuals.svg",
    "report.html",
];

fn input_err(e: RsmError, file: &str, opts: &FitOptions) -> FitError {
    match e {
        RsmError::Order { .. } => FitError::Options(vec![OptionProblem {
            file: file.into(),
            option: "order",
            reason: e.to_string(),
        }]),
        RsmError::ConstantFactor { factor, value } => FitError::ConstantFactor {
            file: file.into(),
            factor: opts.factors[factor].clone(),
            value,
        },
        source => FitError::Data {
            file: file.into(),
            response: opts.response.clone(),
            source,
        },
    }
}

/// `rollsweep fit`.
pub fn fit(opts: &FitOptions) -> Result<ExitCode, FitError> {
    let runs_path = if opts.input.is_dir() {
        opts.input.join("runs.csv")
    } else {
        opts.input.clone()
    };
    let file = runs_path.display().to_string();
    if !runs_path.is_file() {
        return Err(FitError::NoRuns { file });
    }
    let mut bad = Vec::new();
    let mut problem = |option, reason: String| {
        bad.push(OptionProblem {
            file: file.clone(),
            option,
            reason,
        })
    };
    if !(1..=4).contains(&opts.order) {
        problem(
            "order",
            format!("{} is not supported (use 1 to 4)", opts.order),
        );
    }
    if !opts.level.is_finite() {
        problem("level", "must be finite".into());
    }
    if opts.bootstrap > 100_000 {
        problem("bootstrap", "at most 100000 replicates".into());
    }
    if let Some(m) = opts.swa_max {
        if !m.is_finite() {
            problem("swa_max", "must be finite".into());
        }
    }
    if !bad.is_empty() {
        return Err(FitError::Options(bad));
    }
    let dir = runs_path
        .parent()
        .map(Path::to_path_buf)
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or_else(|| PathBuf::from("."));
    let out = opts.out.clone().unwrap_or_else(|| dir.clone());
    let table = Table::read(&runs_path).map_err(|e| input_err(e, &file, opts))?;
    let factors = [opts.factors[0].as_str(), opts.factors[1].as_str()];
    let include = opts.include_saturated || opts.method == Method::Include;
    let sel =
        select(&table, &opts.response, factors, include).map_err(|e| input_err(e, &file, opts))?;
    let sweep = summary::read(&dir.join("summary.json"));
    let x2_max = opts.swa_max.or_else(|| {
        (opts.factors[1] == "swa_deg")
            .then(|| sweep.as_ref().and_then(|s| s.swa_max_deg))
            .flatten()
    });
    let settings = Settings {
        order: opts.order,
        interactions: opts.interactions,
        level: opts.level,
        bootstrap: opts.bootstrap,
        seed: opts.seed,
        x2_max,
        method: if opts.include_saturated {
            Method::Include
        } else {
            opts.method
        },
    };
    let a = analyse(sel, settings).map_err(|e| input_err(e, &file, opts))?;

    // Everything is computed: now the outputs.
    let report = text::report(&a, &file);
    let cells = cells_from_file(&dir.join("cells.csv"), factors).or_else(|| {
        a.selection
            .rollover
            .as_ref()
            .map(|r| cells_from_runs(&a.selection.all_x, r))
    });
    let map_svg = match &cells {
        Some(c) => Some(plot::probability_map(&figures::probability_map(&a, c))?),
        None => None,
    };
    let contour_svg = plot::contour_plot(&figures::contour_plot(&a))?;
    let resid_svg = plot::residual_plot(&figures::residual_plot(&a))?;
    let csv = threshold_csv(&a);
    let mut written: Vec<&str> = vec!["rsm.json", "threshold.csv"];
    if map_svg.is_some() {
        written.push("p_rollover_map.svg");
    }
    written.extend(["surface_contours.svg", "residuals.svg", "report.html"]);
    let json = rsm_json(&a, &file, sweep.as_ref(), &written);
    let page = html_page(
        &a,
        sweep.as_ref(),
        &report,
        map_svg.as_deref(),
        &contour_svg,
        &resid_svg,
    );

    // Checked (and created) only now, so that a fit refused above leaves no folder behind.
    crate::fsio::prepare_output_folder(&out, &FILES).map_err(|source| FitError::Output {
        dir: out.clone(),
        source,
    })?;
    let put = |name: &str, bytes: &[u8]| {
        let p = out.join(name);
        write_atomic(&p, bytes).map_err(|source| FitError::Write { path: p, source })
    };
    put(
        "rsm.json",
        (serde_json::to_string_pretty(&json).expect("json") + "\n").as_bytes(),
    )?;
    put("threshold.csv", csv.as_bytes())?;
    if let Some(svg) = &map_svg {
        put("p_rollover_map.svg", svg.as_bytes())?;
    }
    put("surface_contours.svg", contour_svg.as_bytes())?;
    put("residuals.svg", resid_svg.as_bytes())?;
    put("report.html", html::render(&page).as_bytes())?;
    print!("{report}");
    eprintln!(
        "rollsweep: wrote {} → {}",
        written.join(", "),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// A column name with an infix before the unit suffix: `swa_deg` + `max_safe` → `swa_max_safe_deg`.
pub fn infix(name: &str, infix: &str) -> String {
    match name.rsplit_once('_') {
        Some((stem, unit)) if !text::unit_of(name).is_empty() => format!("{stem}_{infix}_{unit}"),
        _ => format!("{name}_{infix}"),
    }
}

fn contour_tag(p: f64) -> String {
    format!("p{:02}", (p * 100.0).round() as u32)
}

/// `threshold.csv` (columns: see the module documentation).
pub fn threshold_csv(a: &Analysis) -> String {
    let [f1, f2] = [
        a.selection.factors[0].as_str(),
        a.selection.factors[1].as_str(),
    ];
    let mut s = format!(
        "{f1},{},in_region,{},{}",
        infix(f2, "max_safe"),
        infix(f2, "band_low"),
        infix(f2, "band_high")
    );
    for pc in &a.probability_curves {
        let t = contour_tag(pc.p);
        let _ = write!(s, ",{t}_{f2},{t}_in_region");
    }
    s.push_str(",crossing,rolled_below\n");
    let opt = |x: Option<f64>| x.map(num).unwrap_or_default();
    for (k, pt) in a.curve.iter().enumerate() {
        let (lo, hi) = a
            .band
            .as_ref()
            .map(|b| (finite(b.low[k]), finite(b.high[k])))
            .unwrap_or((None, None));
        let _ = write!(
            s,
            "{},{},{},{},{}",
            num(pt.x1),
            opt(pt.x2()),
            u8::from(pt.in_region),
            opt(lo),
            opt(hi)
        );
        for pc in &a.probability_curves {
            let q = &pc.points[k];
            let _ = write!(s, ",{},{}", opt(q.x2()), u8::from(q.in_region));
        }
        let at_grid = a.selection.all_x.iter().any(|x| x[0] == pt.x1);
        let rolled = at_grid.then(|| {
            crate::rsm::verdict::check_line(&a.selection, 1, pt.x1, pt.crossing, a.settings.level)
                .rolled_where_safe
        });
        let _ = writeln!(
            s,
            ",{},{}",
            crossing_tag(pt.crossing),
            rolled.map(|r| r.to_string()).unwrap_or_default()
        );
    }
    s
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// A band end in JSON: the number, or "+inf"/"-inf" (beyond the search interval), null (none).
fn extended_json(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else if x == f64::INFINITY {
        json!("+inf")
    } else if x == f64::NEG_INFINITY {
        json!("-inf")
    } else {
        Value::Null
    }
}

fn crossing_tag(c: Crossing) -> &'static str {
    match c {
        Crossing::Root(_) => "root",
        Crossing::Never => "below_level_throughout",
        Crossing::AtStart => "at_level_from_start",
    }
}

fn crossing_json(c: Crossing) -> Value {
    match c {
        Crossing::Root(x) => json!({"kind": "root", "value": x}),
        Crossing::Never => {
            json!({"kind": "none: below the level over the whole swept range", "value": null})
        }
        Crossing::AtStart => {
            json!({"kind": "none: at or above the level from the start of the swept range", "value": null})
        }
    }
}

fn check_json(c: &LineCheck) -> Value {
    json!({
        "runs": c.runs,
        "rolled": c.rolled,
        "contradicting": c.total(),
        "rolled_where_safe": c.rolled_where_safe,
        "at_level_where_safe": c.at_level_where_safe,
        "below_level_where_unsafe": c.below_where_unsafe,
        "lowest_rolled": c.first_rolled,
        "lowest_at_level": c.first_at_level,
    })
}

/// The verdict at the top x1: the crossing, and `safe_throughout_refused` when the surface stays
/// below the level but runs on the line rolled.
fn top_json(v: &Verdicts, f1: &str) -> Value {
    let (top, c) = v.at_top_x1;
    json!({
        f1: top,
        "crossing": crossing_json(c),
        "check": check_json(&v.top_check),
        "safe_throughout_refused": c == Crossing::Never && v.top_check.rolled > 0,
    })
}

fn safe_json(sa: &SafeAt, f2: &str) -> Value {
    match (sa.crossing, sa.check) {
        (Some(c), Some(check)) => json!({
            f2: sa.x2,
            "outside_swept_region": false,
            "crossing": crossing_json(c),
            "value": c.root(),
            "check": check_json(&check),
            "safe_throughout_refused": c == Crossing::Never && check.rolled > 0,
        }),
        _ => json!({
            f2: sa.x2,
            "outside_swept_region": true,
            "crossing": null,
            "value": null,
            "check": null,
        }),
    }
}

fn contradictions_json(v: &Verdicts) -> Value {
    serde_json::to_value(v.contradictions).expect("json")
}

/// The contents of `rsm.json`.
pub fn rsm_json(a: &Analysis, input: &str, sweep: Option<&SweepSummary>, files: &[&str]) -> Value {
    let s = &a.surface;
    let [f1, f2] = [
        a.selection.factors[0].as_str(),
        a.selection.factors[1].as_str(),
    ];
    let curve: Vec<Value> = a
        .curve
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let mut v = json!({
                f1: p.x1,
                "crossing": crossing_json(p.crossing),
                "in_region": p.in_region,
            });
            if let Some(b) = &a.band {
                v["band_low"] = extended_json(b.low[k]);
                v["band_high"] = extended_json(b.high[k]);
            }
            v
        })
        .collect();
    let logistic = match &a.logistic {
        Ok(l) => json!({
            "runs": l.n,
            "rollovers": l.events,
            "deviance": l.deviance,
            "null_deviance": l.null_deviance,
            "lr_p_value": l.lr_p_value,
            "iterations": l.iterations,
            "converged": l.converged,
            "separation": l.separation,
            "ridge_lambda": l.ridge,
            "coefficients_coded": l.coefficients,
            "contours": a.probability_curves.iter().map(|pc| json!({
                "p": pc.p,
                "curve": pc.points.iter().map(|q| json!({
                    f1: q.x1,
                    "crossing": crossing_json(q.crossing),
                    "in_region": q.in_region,
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        }),
        Err(why) => json!({"not_fitted": why.to_string()}),
    };
    json!({
        "input": input,
        "scenario": sweep.and_then(|s| s.scenario_name.clone()),
        "response": a.selection.response,
        "factors": [f1, f2],
        "order": a.terms.order,
        "interactions": a.terms.interactions,
        "level": a.settings.level,
        "method": a.method.name(),
        "method_requested": a.settings.method.name(),
        "counts": a.selection.counts,
        "censored": match &a.censored {
            None => Value::Null,
            Some(Err(why)) => json!({"not_fitted": why.to_string()}),
            Some(Ok(c)) => json!({
                "runs": c.n,
                "censored": c.censored,
                "distinct_points": c.distinct_points,
                "sigma": c.sigma,
                "sigma_std_error": c.sigma_se,
                "log_likelihood": c.log_likelihood,
                "iterations": c.iterations,
                "converged": c.converged,
                "coefficients": {"coded": c.coded, "natural": c.natural},
            }),
        },
        "coding": {
            f1: {"center": a.coding.center[0], "half_range": a.coding.half_range[0]},
            f2: {"center": a.coding.center[1], "half_range": a.coding.half_range[1]},
        },
        "region": {
            f1: [a.region.lo[0], a.region.hi[0]],
            f2: [a.region.lo[1], a.region.hi[1]],
        },
        "coefficients": {"coded": s.coded, "natural": s.natural},
        "fit": {
            "runs": s.n,
            "distinct_points": s.distinct_points,
            "terms": a.terms.len(),
            "df_residual": s.df_resid,
            "r2": s.r2,
            "adj_r2": s.adj_r2,
            "press": s.press,
            "pred_r2": s.pred_r2,
            "residual_standard_error": s.sigma,
            "rss": s.rss,
            "tss": s.tss,
            "model_f": s.model_f,
            "model_p": s.model_p,
        },
        "anova": s.anova,
        "lack_of_fit": s.lack_of_fit,
        "canonical": a.canonical,
        "threshold": {
            "search": {f2: a.region.search(1), f1: a.region.search(0)},
            "curve": curve,
            "at_max_sampled": top_json(&a.verdicts[0], f1),
            "safe_at_max": a.safe_x1.map(|sa| {
                let mut v = safe_json(&sa, f2);
                if sa.crossing.is_some() {
                    v["band_low"] = a.band.as_ref().and_then(|b| b.safe_x1_low).map(extended_json).into();
                    v["band_high"] = a.band.as_ref().and_then(|b| b.safe_x1_high).map(extended_json).into();
                }
                v
            }),
            "contradictions": contradictions_json(&a.verdicts[0]),
        },
        "methods": a.verdicts.iter().map(|v| json!({
            "method": v.method.name(),
            "primary": v.method == a.method,
            "at_max_sampled": top_json(v, f1),
            "safe_at_max": v.safe_x1.map(|sa| safe_json(&sa, f2)),
            "contradictions": contradictions_json(v),
        })).collect::<Vec<_>>(),
        "bootstrap": a.band.as_ref().map(|b| json!({
            "replicates": b.replicates,
            "refused": b.refused,
            "seed": a.settings.seed,
        })),
        "logistic": logistic,
        "files": files,
    })
}

fn html_page(
    a: &Analysis,
    sweep: Option<&SweepSummary>,
    report: &str,
    map: Option<&str>,
    contours: &str,
    residuals: &str,
) -> Page {
    let [f1, f2] = [
        a.selection.factors[0].as_str(),
        a.selection.factors[1].as_str(),
    ];
    let name = sweep
        .and_then(|s| s.scenario_name.clone())
        .unwrap_or_else(|| "sweep".into());
    let mut facts = Vec::new();
    if let Some(s) = sweep {
        if let Some(d) = &s.description {
            facts.push(("scenario".to_string(), d.clone()));
        }
        if let Some(p) = &s.scenario_path {
            facts.push(("scenario file".into(), p.clone()));
        }
        if let Some(h) = &s.scenario_hash {
            facts.push(("scenario hash".into(), h.clone()));
        }
        facts.extend(s.facts.iter().cloned());
    }
    let c = &a.selection.counts;
    facts.push((
        "runs in the least-squares surface".into(),
        format!(
            "{} of {} ({} status ≠ ok, {} saturated left out, {} empty response, {} duplicates)",
            c.used, c.rows, c.not_ok, c.saturated_excluded, c.no_response, c.duplicates
        ),
    ));
    if let Some(Ok(cf)) = &a.censored {
        facts.push((
            "runs in the censored surface".into(),
            format!("{} ({} censored at 1)", cf.n, cf.censored),
        ));
    }
    facts.push(("primary surface".into(), a.method.describe().to_string()));
    facts.push((
        "surface".into(),
        format!(
            "{} over {} × {}, order {}, R² = {:.4}, adjusted {:.4}, predicted {:.4}",
            a.selection.response,
            f1,
            f2,
            a.terms.order,
            a.surface.r2,
            a.surface.adj_r2,
            a.surface.pred_r2
        ),
    ));
    let mut numbers = Vec::new();
    let band_at = |k: usize| {
        a.band
            .as_ref()
            .map(|b| format!(" (95 % band {})", text::band_text(b.low[k], b.high[k], f2)))
    };
    let (top, c_top) = a.at_top_x1;
    let at_top = format!("at {}", text::short_unit(top, f1));
    numbers.push((
        format!(
            "largest safe {} at {} ({})",
            text::pretty(f2),
            text::short_unit(top, f1),
            a.method.name()
        ),
        format!(
            "{}{}",
            text::verdict_text(
                c_top,
                &a.verdicts[0].top_check,
                f2,
                a.region.search(1),
                &at_top
            ),
            if c_top.root().is_some() {
                band_at(a.curve.len() - 1).unwrap_or_default()
            } else {
                String::new()
            }
        ),
    ));
    if let Some(sa) = a.safe_x1 {
        let value = match (sa.crossing, sa.check) {
            (Some(cr), Some(check)) => format!(
                "{}{}",
                text::verdict_text(
                    cr,
                    &check,
                    f1,
                    a.region.search(0),
                    &format!("at {}", text::short_unit(sa.x2, f2))
                ),
                a.band
                    .as_ref()
                    .filter(|_| cr.root().is_some())
                    .and_then(|b| Some(format!(
                        " (95 % band {})",
                        text::band_text(b.safe_x1_low?, b.safe_x1_high?, f1)
                    )))
                    .unwrap_or_default()
            ),
            _ => "outside the swept region".to_string(),
        };
        numbers.push((
            format!(
                "safe {} at {}",
                text::pretty(f1),
                text::short_unit(sa.x2, f2)
            ),
            value,
        ));
    }
    let k = &a.verdicts[0].contradictions;
    numbers.push((
        "runs contradicting the surface".into(),
        format!(
            "{} of {} ({} rolled where it says safe)",
            k.total, k.checked, k.rolled_where_safe
        ),
    ));
    let mut notes = Vec::new();
    if let Ok(l) = &a.logistic {
        if l.separation {
            notes.push(format!(
                "Logistic surface: the rollover outcomes are separated by the polynomial (no finite maximum-likelihood fit); it was refitted with a ridge penalty λ = {} on the coded coefficients (a normal prior of s.d. {} on each), so the spacing of its 10 % and 1 % contours from the 50 % one reflects the penalty as much as the data.",
                g(l.ridge, 3),
                g((1.0 / l.ridge).sqrt(), 2)
            ));
        }
    }
    let mut figures = Vec::new();
    if let Some(svg) = map {
        figures.push(Figure {
            caption: format!(
                "Rollover probability per grid cell (cells.csv), with the threshold {} = {} solved on the fitted surface, its 95 % bootstrap band and the logistic 50/10/1 % contours.",
                a.selection.response,
                text::short(a.settings.level)
            ),
            svg: svg.to_string(),
        });
    }
    figures.push(Figure {
        caption: "Contours of the fitted response surface with the design points; the bold red line is the threshold level.".into(),
        svg: contours.to_string(),
    });
    figures.push(Figure {
        caption: "Residuals against fitted values, with ±2 residual standard errors.".into(),
        svg: residuals.to_string(),
    });
    Page {
        title: format!("rollsweep fit — {name}"),
        facts,
        numbers,
        figures,
        report_text: report.to_string(),
        notes,
    }
}
