//! What a fit reads from the sweep's `summary.json`: the scenario echo — its name, path,
//! hash and resolved TOML text, from which the vehicle's maximum steering-wheel angle
//! (`swa_max_deg` under `[vehicle.body]`) is taken — and the run counts and backend for the report.

use std::path::Path;

/// The parts of `summary.json` a fit uses; every field is optional.
#[derive(Clone, Debug, Default)]
pub struct SweepSummary {
    pub scenario_name: Option<String>,
    pub scenario_path: Option<String>,
    pub scenario_hash: Option<String>,
    pub description: Option<String>,
    /// The vehicle's maximum steering-wheel angle, deg.
    pub swa_max_deg: Option<f64>,
    /// `(key, value)` pairs for the report: backend, device, seed, samples, cells, runs, ….
    pub facts: Vec<(String, String)>,
}

/// Reads `summary.json` if it exists and parses; `None` otherwise.
pub fn read(path: &Path) -> Option<SweepSummary> {
    let text = crate::fsio::read_text(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let scn = v.get("scenario");
    let s = |key: &str| {
        scn.and_then(|o| o.get(key))
            .and_then(|x| x.as_str())
            .map(String::from)
    };
    let resolved = s("resolved");
    let parsed = resolved
        .as_deref()
        .and_then(|t| toml::from_str::<toml::Value>(t).ok());
    let swa_max_deg = parsed
        .as_ref()
        .and_then(|t| {
            t.get("vehicle")
                .and_then(|x| x.get("body"))
                .and_then(|x| x.get("swa_max_deg"))
                .and_then(number)
                .or_else(|| find_key(t, "swa_max_deg"))
        })
        .or_else(|| resolved.as_deref().and_then(scan_line));
    let description = parsed
        .as_ref()
        .and_then(|t| t.get("description"))
        .and_then(|x| x.as_str())
        .map(String::from);
    let mut facts = Vec::new();
    for key in [
        "backend",
        "device",
        "seed",
        "samples",
        "cells",
        "runs",
        "rollovers",
        "non_finite_runs",
    ] {
        if let Some(x) = v.get(key) {
            let text = match x {
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            facts.push((key.to_string(), text));
        }
    }
    if let Some(t) = v.get("timings_s").and_then(|t| t.get("integrate")) {
        if let Some(t) = t.as_f64() {
            facts.push(("integration time".into(), format!("{t:.1} s")));
        }
    }
    Some(SweepSummary {
        scenario_name: s("name"),
        scenario_path: s("path"),
        scenario_hash: s("hash"),
        description,
        swa_max_deg,
        facts,
    })
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn find_key(v: &toml::Value, key: &str) -> Option<f64> {
    match v {
        toml::Value::Table(t) => t
            .get(key)
            .and_then(number)
            .or_else(|| t.values().find_map(|x| find_key(x, key))),
        _ => None,
    }
}

/// Fallback for a text that does not parse: the first `swa_max_deg = NUMBER` line.
fn scan_line(text: &str) -> Option<f64> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once('=')?;
        (k.trim() == "swa_max_deg")
            .then(|| v.split('#').next()?.trim().parse().ok())
            .flatten()
    })
}
