//! Limits and helpers shared by the validation modules (`validate`, `vehicle`, `sweep_spec`,
//! `param_path`, `stiffness`): a leaf of `scenario/`, so those modules import it and not each
//! other.

use std::path::{Path, PathBuf};

use crate::scenario::check::{Ck, Rule};
use crate::scenario::file::{GridAxis, GridRange};

/// Most values a grid axis may have.
pub const MAX_GRID_VALUES: usize = 10_000;
/// Largest grid speed and |initial lateral speed|, m/s: half the state sanity bound
/// ([`crate::model::sanity::MAX_SPEED_MPS`]).
pub const MAX_INITIAL_SPEED_MPS: f64 = 0.5 * crate::model::sanity::MAX_SPEED_MPS;
/// `initial.lateral_speed_mps`: within ±[`MAX_INITIAL_SPEED_MPS`].
pub(crate) const INITIAL_LATERAL_SPEED_RULE: Rule =
    Rule::Closed(-MAX_INITIAL_SPEED_MPS, MAX_INITIAL_SPEED_MPS);
/// `initial.roll_rate_dps`: within ±5000 °/s (≈ 87 rad/s, under half the sanity bound on rates).
pub(crate) const INITIAL_ROLL_RATE_RULE: Rule = Rule::Closed(-5000.0, 5000.0);
/// `rollover.angle_deg` when not 0 (0 selects the static tip angle).
pub(crate) const ROLLOVER_ANGLE_RULE: Rule = Rule::OpenClosed(0.0, 180.0);

/// Most time steps a run may have.
pub const MAX_STEPS: f64 = 1e9;
/// `dt_s` must satisfy `ω·dt ≤ DT_OMEGA_LIMIT` for the stiffest wheel-hop mode ω (RK4 is stable to
/// ω·dt ≈ 2.8; 0.5 keeps its error in that mode small).
pub const DT_OMEGA_LIMIT: f64 = 0.5;

/// `dir/rel` with `name/..` pairs removed lexically (so messages show `scenarios/tires/x.tir`,
/// not `scenarios/vehicles/../tires/x.tir`). An absolute `rel` stands alone.
pub(crate) fn join_clean(dir: &Path, rel: &str) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in dir.join(rel).components() {
        match c {
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                _ => out.push(".."),
            },
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    out
}

pub(crate) fn axis(a: &GridAxis, field: &str, ck: &mut Ck) -> Option<Vec<f64>> {
    let start = ck.count();
    let values = match a {
        GridAxis::List(v) => {
            for (k, x) in v.iter().enumerate() {
                ck.check(&format!("{field}[{k}]"), *x, Rule::Any);
            }
            v.clone()
        }
        GridAxis::Range(r) => range(r, field, ck)?,
    };
    if ck.count() > start {
        return None;
    }
    if values.is_empty() {
        ck.push(field, "the grid axis is empty: give at least one value");
        return None;
    }
    if values.len() > MAX_GRID_VALUES {
        ck.push(
            field,
            format!("{} values; at most {MAX_GRID_VALUES}", values.len()),
        );
        return None;
    }
    for (k, x) in values.iter().enumerate() {
        if values[..k].contains(x) {
            ck.push(field, format!("value {x} is listed twice"));
            return None;
        }
    }
    Some(values)
}

/// The fewest decimals (up to 9) that write `x` exactly; `None` for a number with no short
/// decimal form.
fn decimals(x: f64) -> Option<i32> {
    (0..=9).find(|&d| {
        let y = x.abs() * 10f64.powi(d);
        (y - y.round()).abs() <= 1e-9 * y.max(1.0)
    })
}

fn range(r: &GridRange, field: &str, ck: &mut Ck) -> Option<Vec<f64>> {
    let from = ck.req(&format!("{field}.from"), r.from, Rule::Any);
    let to = ck.req(&format!("{field}.to"), r.to, Rule::Any);
    let step = ck.req(&format!("{field}.step"), r.step, Rule::Positive);
    let (from, to, step) = (from?, to?, step?);
    if to < from {
        ck.push(
            &format!("{field}.to"),
            format!("must be ≥ from = {from}, got {to}"),
        );
        return None;
    }
    let n = ((to - from) / step + 1e-9).floor() + 1.0;
    if n > MAX_GRID_VALUES as f64 {
        ck.push(field, format!("{n} values; at most {MAX_GRID_VALUES}"));
        return None;
    }
    let n = n as usize;
    // `from + k·step` carries binary rounding (−6 + 41·0.05 = −3.9499999999999997): written with
    // the decimals of `from` and `step`, the values are the decimals the file meant.
    let snap = match (decimals(from), decimals(step)) {
        (Some(a), Some(b)) => Some(10f64.powi(a.max(b))),
        _ => None,
    };
    let mut v: Vec<f64> = (0..n)
        .map(|k| {
            let x = from + k as f64 * step;
            snap.map_or(x, |m| (x * m).round() / m)
        })
        .collect();
    if let Some(last) = v.last_mut() {
        if (*last - to).abs() <= 1e-9 * step {
            *last = to;
        }
    }
    Some(v)
}
