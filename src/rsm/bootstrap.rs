//! Bootstrap over runs (Efron & Tibshirani, *An Introduction to the Bootstrap*, ch. 6 and 13):
//! resample the fitted runs with replacement, refit the same surface (least squares, or the
//! censored likelihood with each run's censoring flag), solve the threshold again;
//! the 2.5 % and 97.5 % percentiles over the replicates give a 95 % band on the threshold curve
//! and on the safe speed.
//!
//! A replicate whose design is refused (too few distinct points, rank-deficient) is skipped and
//! counted. Along a line, "safe over the whole search interval" counts as +∞ and "unsafe from its
//! start" as −∞, so percentiles stay defined; a band end can be ±∞ (beyond the search). The
//! resampling stream is SplitMix64 (Steele, Lea & Flood 2014) from `--seed`, so a band is
//! reproducible on every platform and version.

use serde::Serialize;

use super::design::Polynomial;
use super::threshold::{as_extended, curve, safe_x1, Region};
use crate::num::rng::SplitMix64;

/// The 95 % band of a threshold curve and of the safe x1.
#[derive(Clone, Debug, Serialize)]
pub struct Band {
    /// Replicates asked for, and those whose refit was refused.
    pub replicates: usize,
    pub refused: usize,
    /// The abscissae of the curve.
    pub x1: Vec<f64>,
    /// 2.5 % and 97.5 % percentiles of the largest safe x2 per abscissa (±∞: beyond the search
    /// interval on that side; NaN: no replicate).
    pub low: Vec<f64>,
    pub high: Vec<f64>,
    /// 2.5 % and 97.5 % percentiles of the safe x1 at the given x2, if one was given.
    pub safe_x1_low: Option<f64>,
    pub safe_x1_high: Option<f64>,
}

/// Percentile (linear interpolation between order statistics, R's type 7) of sorted values.
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = q * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let frac = h - lo as f64;
    if hi == lo || frac == 0.0 || sorted[lo] == sorted[hi] {
        sorted[lo]
    } else if !(sorted[lo].is_finite() && sorted[hi].is_finite()) {
        // Between an infinite end (beyond the search) and a value, interpolation is undefined:
        // the nearer order statistic.
        if frac < 0.5 {
            sorted[lo]
        } else {
            sorted[hi]
        }
    } else {
        sorted[lo] + frac * (sorted[hi] - sorted[lo])
    }
}

fn sort(v: &mut [f64]) {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
}

/// Bootstraps the `level` threshold of a surface refitted by `refit` to resamples of its `n`
/// observations (given as indices; `None`: the resample's design is refused).
#[allow(clippy::too_many_arguments)]
pub fn threshold_band(
    n: usize,
    refit: &dyn Fn(&[usize]) -> Option<Polynomial>,
    level: f64,
    region: &Region,
    x1s: &[f64],
    x2_max: Option<f64>,
    replicates: usize,
    seed: u64,
) -> Band {
    let mut rng = SplitMix64::new(seed);
    let mut per_x1: Vec<Vec<f64>> = vec![Vec::with_capacity(replicates); x1s.len()];
    let mut safe: Vec<f64> = Vec::new();
    let mut refused = 0;
    let mut idx = Vec::with_capacity(n);
    for _ in 0..replicates {
        idx.clear();
        for _ in 0..n {
            idx.push(rng.below(n));
        }
        let Some(poly) = refit(&idx) else {
            refused += 1;
            continue;
        };
        let f = |x: [f64; 2]| poly.eval(x);
        for (k, pt) in curve(&f, level, region, x1s).iter().enumerate() {
            per_x1[k].push(as_extended(pt.crossing));
        }
        if let Some(x2) = x2_max {
            safe.push(as_extended(safe_x1(&f, level, x2, region)));
        }
    }
    let mut low = Vec::with_capacity(x1s.len());
    let mut high = Vec::with_capacity(x1s.len());
    for v in per_x1.iter_mut() {
        sort(v);
        low.push(percentile(v, 0.025));
        high.push(percentile(v, 0.975));
    }
    sort(&mut safe);
    let (safe_x1_low, safe_x1_high) = if x2_max.is_some() && !safe.is_empty() {
        (
            Some(percentile(&safe, 0.025)),
            Some(percentile(&safe, 0.975)),
        )
    } else {
        (None, None)
    };
    Band {
        replicates,
        refused,
        x1: x1s.to_vec(),
        low,
        high,
        safe_x1_low,
        safe_x1_high,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_follow_type_7() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert!((percentile(&v, 0.1) - 1.4).abs() < 1e-12);
        assert_eq!(percentile(&[1.0, f64::INFINITY], 1.0), f64::INFINITY);
        // Never NaN between an infinite end and a value.
        assert_eq!(
            percentile(&[f64::NEG_INFINITY, 2.0], 0.25),
            f64::NEG_INFINITY
        );
        assert_eq!(percentile(&[f64::NEG_INFINITY, 2.0], 0.75), 2.0);
    }
}
