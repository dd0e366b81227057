//! Naming the input that made a derived value overflow: the static loads, roll-axis height, tip
//! angle, wheel-hop frequency, … are computed from the file's numbers, and an absurd one
//! (`spring_rate_npm = 1e308`, `unsprung_mass_kg = 5e-324`) can make them infinite or NaN while
//! every input is itself finite. The check then names the input field, not a derived one.
//!
//! The culprit is found by trial: each input field in turn is set to 1 (in its file unit), and the
//! first whose change makes the derived values finite is named; if no single field does (two
//! absurd values at once), the field whose value is farthest from 1 in orders of magnitude is.

use crate::model::params::Params;
use crate::scenario::fields::input_words;

fn words(p: &Params<f64>) -> &[f64] {
    bytemuck::cast_slice(std::slice::from_ref(p))
}

/// Whether every word of `p` is finite.
pub(crate) fn all_finite(p: &Params<f64>) -> bool {
    words(p).iter().all(|x| x.is_finite())
}

/// The input field (path, file value) to blame for `bad(p)`, where `p` holds the file's values.
pub(crate) fn culprit(
    p: &Params<f64>,
    bad: &dyn Fn(&Params<f64>) -> bool,
) -> Option<(String, f64)> {
    let fields = input_words(p.axle_count());
    for (label, w, a) in &fields {
        let mut q = *p;
        let ws: &mut [f64] = bytemuck::cast_slice_mut(std::slice::from_mut(&mut q));
        ws[*w] = *a;
        if !bad(&q) {
            return Some((label.clone(), words(p)[*w] / a));
        }
    }
    fields
        .iter()
        .map(|(label, w, a)| (label.clone(), words(p)[*w] / a))
        .filter(|(_, v)| *v != 0.0 && v.is_finite())
        .max_by(|x, y| x.1.abs().ln().abs().total_cmp(&y.1.abs().ln().abs()))
}

/// `Err((field, reason))` when finalizing `p` (the file's values, gravity set) gives a non-finite
/// derived value; `what` says what is being derived.
pub(crate) fn check_finalize(p: &Params<f64>) -> Result<(), (String, String)> {
    let bad = |q: &Params<f64>| {
        let mut t = *q;
        t.finalize();
        !all_finite(&t)
    };
    if !bad(p) {
        return Ok(());
    }
    Err(blame(
        p,
        &bad,
        "the static loads and geometry derived from it",
    ))
}

/// `v` as written in a file: plain for ordinary magnitudes, else in exponent form (`1e308`).
fn short(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `(field, reason)` naming the culprit of `bad(p)`.
pub(crate) fn blame(
    p: &Params<f64>,
    bad: &dyn Fn(&Params<f64>) -> bool,
    what: &str,
) -> (String, String) {
    match culprit(p, bad) {
        Some((field, v)) => (
            field,
            format!(
                "{} makes {what} overflow (not finite); give a physical value",
                short(v)
            ),
        ),
        None => (
            String::new(),
            format!("{what} are not all finite; check the magnitudes of the inputs"),
        ),
    }
}
