//! The rollover threshold read off a fitted surface: the curve `f(x1, x2) = level` as the largest
//! safe `x2` (steering-wheel angle) per `x1` (speed), and the safe `x1` at a given `x2` (the
//! vehicle's maximum steering-wheel angle) — Dong et al. (2018), eq. 21 and the two numbers after
//! it, but solved on the surface by a bracketing root solver rather than read off the grid.
//!
//! "Safe" means `f < level`. Along each line the search covers the swept range of the factor only
//! (a verdict never reaches beyond the data) and takes the first upward crossing of `level`: a
//! polynomial extrapolates poorly, so nothing is solved beyond the sampled box. A line outside
//! the box (a maximum steering-wheel angle beyond the swept angles) gets no verdict at all
//! ([`safe_x1`] is not called for it; the report says "outside the swept region").

use serde::Serialize;

use super::root::{first_crossing, Crossing};

/// Scan resolution of the search interval before the Brent refinement.
pub const SCAN_STEPS: usize = 400;

/// The sampled factor box: per factor the smallest and largest value among the runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Region {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
}

impl Region {
    /// Whether a point lies in the sampled box (with a 1e-9 relative tolerance).
    pub fn contains(&self, x: [f64; 2]) -> bool {
        (0..2).all(|k| {
            let tol = 1e-9 * (self.hi[k] - self.lo[k]).abs().max(1e-300);
            x[k] >= self.lo[k] - tol && x[k] <= self.hi[k] + tol
        })
    }

    /// The root-search interval of factor `k`: its sampled range.
    pub fn search(&self, k: usize) -> (f64, f64) {
        (self.lo[k], self.hi[k])
    }

    /// Whether value `v` of factor `k` lies in its sampled range (1e-9 relative tolerance).
    pub fn covers(&self, k: usize, v: f64) -> bool {
        let tol = 1e-9 * (self.hi[k] - self.lo[k]).abs().max(1e-300);
        v >= self.lo[k] - tol && v <= self.hi[k] + tol
    }

    /// `n` equally spaced values of factor `k` over its sampled range.
    pub fn abscissae(&self, k: usize, n: usize) -> Vec<f64> {
        let n = n.max(2);
        (0..n)
            .map(|i| self.lo[k] + (self.hi[k] - self.lo[k]) * i as f64 / (n - 1) as f64)
            .collect()
    }
}

/// One point of a threshold curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// The abscissa (speed).
    pub x1: f64,
    /// What the search along x2 found.
    pub crossing: Crossing,
    /// Whether the root lies in the sampled box (false where there is none).
    pub in_region: bool,
}

impl CurvePoint {
    /// The largest safe x2, if the search found a crossing.
    pub fn x2(&self) -> Option<f64> {
        self.crossing.root()
    }
}

fn tol(lo: f64, hi: f64) -> f64 {
    1e-10 * (hi - lo).abs().max(1e-300)
}

/// The largest safe x2 at `x1`: the first upward crossing of `level` along x2.
pub fn safe_x2(f: &dyn Fn([f64; 2]) -> f64, level: f64, x1: f64, region: &Region) -> Crossing {
    let (lo, hi) = region.search(1);
    first_crossing(|s| f([x1, s]) - level, lo, hi, SCAN_STEPS, tol(lo, hi))
}

/// The safe x1 at `x2`: the first upward crossing of `level` along x1.
pub fn safe_x1(f: &dyn Fn([f64; 2]) -> f64, level: f64, x2: f64, region: &Region) -> Crossing {
    let (lo, hi) = region.search(0);
    first_crossing(|v| f([v, x2]) - level, lo, hi, SCAN_STEPS, tol(lo, hi))
}

/// The threshold curve at the abscissae `x1s`.
pub fn curve(
    f: &dyn Fn([f64; 2]) -> f64,
    level: f64,
    region: &Region,
    x1s: &[f64],
) -> Vec<CurvePoint> {
    x1s.iter()
        .map(|&x1| {
            let crossing = safe_x2(f, level, x1, region);
            let in_region = crossing.root().is_some_and(|s| region.contains([x1, s]));
            CurvePoint {
                x1,
                crossing,
                in_region,
            }
        })
        .collect()
}

/// A crossing as a number for ordering: the root, +∞ when safe over the whole search interval,
/// −∞ when unsafe from its start.
pub fn as_extended(c: Crossing) -> f64 {
    match c {
        Crossing::Root(x) => x,
        Crossing::Never => f64::INFINITY,
        Crossing::AtStart => f64::NEG_INFINITY,
    }
}
