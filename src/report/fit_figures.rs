//! The plot inputs of a fit, built from an [`Analysis`]: the rollover-probability map with the
//! threshold curve, its band and the logistic contours; the fitted surface's contours with the
//! design points; the residuals against fitted values.

use super::fit_text::{axis_label, pretty, short, unit_suffix};
use super::plot::{ContourPlot, Line, LineStyle, MapCell, ProbabilityMap, ResidualPlot};
use crate::rsm::analysis::{Analysis, Method};
use crate::rsm::contour::{contour_lines, sample};
use crate::rsm::runs::CellProbability;
use crate::rsm::threshold::CurvePoint;

/// Points per axis of the grid the contours are traced on.
const CONTOUR_GRID: usize = 121;

/// Cell edges around sorted distinct values: midpoints between neighbours, the end cells as wide
/// as their neighbour gap.
fn edges(values: &[f64]) -> Vec<(f64, f64)> {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v.dedup();
    if v.len() == 1 {
        return vec![(v[0] - 0.5, v[0] + 0.5)];
    }
    (0..v.len())
        .map(|i| {
            let lo = if i == 0 {
                v[0] - 0.5 * (v[1] - v[0])
            } else {
                0.5 * (v[i - 1] + v[i])
            };
            let hi = if i + 1 == v.len() {
                v[i] + 0.5 * (v[i] - v[i - 1])
            } else {
                0.5 * (v[i] + v[i + 1])
            };
            (lo, hi)
        })
        .collect()
}

fn cell_of(values: &[f64], edges: &[(f64, f64)], x: f64) -> (f64, f64) {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v.dedup();
    let i = v
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - x)
                .abs()
                .partial_cmp(&(b.1 - x).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map(|(i, _)| i)
        .unwrap_or(0);
    edges[i]
}

/// The chart range around the sampled points: half a grid cell beyond the outermost ones.
pub fn chart_ranges(a: &Analysis) -> ((f64, f64), (f64, f64)) {
    let xs: Vec<f64> = a.selection.all_x.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = a.selection.all_x.iter().map(|p| p[1]).collect();
    let ex = edges(&xs);
    let ey = edges(&ys);
    ((ex[0].0, ex[ex.len() - 1].1), (ey[0].0, ey[ey.len() - 1].1))
}

/// Splits a curve into polylines at the points without a root.
pub fn curve_parts(points: &[CurvePoint]) -> Vec<Vec<(f64, f64)>> {
    let mut parts = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        match p.x2() {
            Some(y) => cur.push((p.x1, y)),
            None => {
                if !cur.is_empty() {
                    parts.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        parts.push(cur);
    }
    parts
}

fn threshold_label(a: &Analysis) -> String {
    format!(
        "fitted threshold {} = {}",
        pretty(&a.selection.response),
        short(a.settings.level)
    )
}

const THRESHOLD_STYLE: LineStyle = LineStyle::solid((0, 0, 0), 3);

/// The probability map: `cells` coloured by P(rollover), with the curves of the analysis.
pub fn probability_map(a: &Analysis, cells: &[CellProbability]) -> ProbabilityMap {
    let [f1, f2] = [
        a.selection.factors[0].as_str(),
        a.selection.factors[1].as_str(),
    ];
    let xs: Vec<f64> = cells.iter().map(|c| c.x[0]).collect();
    let ys: Vec<f64> = cells.iter().map(|c| c.x[1]).collect();
    let (ex, ey) = (edges(&xs), edges(&ys));
    let map_cells = cells
        .iter()
        .map(|c| MapCell {
            x: cell_of(&xs, &ex, c.x[0]),
            y: cell_of(&ys, &ey, c.x[1]),
            p: c.p_rollover,
            undecided: c.undecided,
        })
        .collect();
    let x_range = (ex[0].0, ex[ex.len() - 1].1);
    let y_range = (ey[0].0, ey[ey.len() - 1].1);
    let mut lines = vec![Line {
        label: threshold_label(a),
        style: THRESHOLD_STYLE,
        parts: curve_parts(&a.curve),
    }];
    let blue = (31, 119, 180);
    for pc in &a.probability_curves {
        let style = if pc.p >= 0.5 {
            LineStyle::solid(blue, 2)
        } else if pc.p >= 0.1 {
            LineStyle::dashed(blue, 2, 9, 5)
        } else {
            LineStyle::dashed(blue, 2, 3, 4)
        };
        lines.push(Line {
            label: format!("logistic P(rollover) = {} %", short(pc.p * 100.0)),
            style,
            parts: curve_parts(&pc.points),
        });
    }
    let band = a.band.as_ref().map(|b| {
        (
            "95 % bootstrap band of the threshold".to_string(),
            b.x1.iter()
                .enumerate()
                .map(|(k, x)| (*x, b.low[k], b.high[k]))
                .collect(),
        )
    });
    let sep = match &a.logistic {
        Ok(l) if l.separation => " (logistic: separation, ridge-penalized)",
        _ => "",
    };
    ProbabilityMap {
        title: format!("Rollover probability per grid cell{sep}"),
        x_label: axis_label(f1),
        y_label: axis_label(f2),
        x_range,
        y_range,
        cells: map_cells,
        band,
        lines,
    }
}

/// A "nice" step (1, 2 or 5 × 10^k) near `raw`.
pub fn nice_step(raw: f64) -> f64 {
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let m = raw / base;
    let n = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    n * base
}

/// The contour plot of the fitted surface with the design points.
pub fn contour_plot(a: &Analysis) -> ContourPlot {
    let [f1, f2] = [
        a.selection.factors[0].as_str(),
        a.selection.factors[1].as_str(),
    ];
    let (x_range, y_range) = chart_ranges(a);
    let gx: Vec<f64> = (0..CONTOUR_GRID)
        .map(|k| x_range.0 + (x_range.1 - x_range.0) * k as f64 / (CONTOUR_GRID - 1) as f64)
        .collect();
    let gy: Vec<f64> = (0..CONTOUR_GRID)
        .map(|k| y_range.0 + (y_range.1 - y_range.0) * k as f64 / (CONTOUR_GRID - 1) as f64)
        .collect();
    let poly = &a.verdicts[0].poly;
    let f = |x: [f64; 2]| poly.eval(x);
    let z = sample(&f, &gx, &gy);
    let (zmin, zmax) = z
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let step = nice_step((zmax - zmin) / 9.0);
    let level = a.settings.level;
    let mut contours = Vec::new();
    let mut l = (zmin / step).ceil() * step;
    while l <= zmax && contours.len() < 40 {
        if (l - level).abs() > 1e-9 * step {
            let parts: Vec<Vec<(f64, f64)>> = contour_lines(&gx, &gy, &z, l)
                .into_iter()
                .map(|p| p.into_iter().map(|q| (q[0], q[1])).collect())
                .collect();
            if !parts.is_empty() {
                contours.push((l, parts));
            }
        }
        l += step;
    }
    let threshold_parts: Vec<Vec<(f64, f64)>> = contour_lines(&gx, &gy, &z, level)
        .into_iter()
        .map(|p| p.into_iter().map(|q| (q[0], q[1])).collect())
        .collect();
    let threshold = (!threshold_parts.is_empty()).then(|| Line {
        label: threshold_label(a),
        style: LineStyle::solid((200, 30, 30), 4),
        parts: threshold_parts,
    });
    let censored = a.method == Method::Censored;
    let used = distinct(a.selection.fit_x.iter().map(|p| (p[0], p[1])).collect());
    let left_out = distinct(
        a.selection
            .saturated_x
            .iter()
            .map(|p| (p[0], p[1]))
            .filter(|p| !used.contains(p))
            .collect(),
    );
    let what = if censored {
        "censored fit".to_string()
    } else {
        format!("R² = {:.3}", a.surface.r2)
    };
    ContourPlot {
        title: format!(
            "Fitted {} surface (order {}, {what})",
            pretty(&a.selection.response),
            a.terms.order,
        ),
        x_label: axis_label(f1),
        y_label: axis_label(f2),
        x_range,
        y_range,
        contours,
        threshold,
        used,
        used_label: "design points fitted".into(),
        left_out,
        left_out_label: if censored {
            "every run saturated (|LTR| = 1): censored at 1".into()
        } else {
            "left out: every run saturated (|LTR| = 1)".into()
        },
    }
}

fn distinct(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v.dedup();
    v
}

/// Residuals against fitted values.
pub fn residual_plot(a: &Analysis) -> ResidualPlot {
    let resp = pretty(&a.selection.response);
    ResidualPlot {
        title: format!("Residuals of the {resp} surface"),
        x_label: format!("fitted {}", axis_label(&a.selection.response)),
        y_label: format!("residual {}", unit_suffix(&a.selection.response)),
        points: a
            .surface
            .ls
            .fitted
            .iter()
            .zip(&a.surface.ls.residuals)
            .map(|(f, r)| (*f, *r))
            .collect(),
        sigma: a.surface.sigma,
    }
}
