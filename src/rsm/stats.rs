//! The response-surface fit and the statistics an RSM user expects — what R's `summary(rsm)` and
//! statsmodels' `OLS.summary()` print.
//!
//! - coefficients with standard errors `σ̂ √diag((XᵀX)⁻¹)`, t values and two-sided p-values
//!   (Student's t on n − p degrees of freedom), in coded units and — through `β_nat = T β` and
//!   `Σ_nat = T Σ Tᵀ` — in natural units;
//! - R² = 1 − RSS/TSS, adjusted R² = 1 − (RSS/(n − p))/(TSS/(n − 1)), PRESS = Σ (e_i/(1 − h_ii))²
//!   from the hat-matrix diagonal (the leave-one-out residuals without n refits), predicted
//!   R² = 1 − PRESS/TSS, residual standard error σ̂ = √(RSS/(n − p));
//! - the model F test, a sequential (type I) ANOVA by total degree, and lack of fit against pure
//!   error: replicates are runs at identical factor settings, SS_pe = Σ (y − ȳ_setting)² on n − m
//!   degrees of freedom (m distinct settings), SS_lof = RSS − SS_pe on m − p, F = MS_lof/MS_pe
//!   (Montgomery, *Design and Analysis of Experiments*, §10.4).

use std::collections::BTreeMap;

use nalgebra::DVector;
use serde::Serialize;

use super::design::{Coding, Polynomial, Terms};
use super::error::RsmError;
use super::lsq::{self, LeastSquares};
use crate::num::tails::{f_upper, t_two_sided};

/// One coefficient row.
#[derive(Clone, Debug, Serialize)]
pub struct Coefficient {
    pub term: String,
    pub estimate: f64,
    pub std_error: f64,
    pub t_value: f64,
    pub p_value: f64,
}

/// One ANOVA row; mean square, F and p are absent where they do not apply.
#[derive(Clone, Debug, Serialize)]
pub struct AnovaRow {
    pub source: String,
    pub df: usize,
    pub sum_sq: f64,
    pub mean_sq: Option<f64>,
    pub f_value: Option<f64>,
    pub p_value: Option<f64>,
}

/// Lack of fit against pure error.
#[derive(Clone, Debug, Serialize)]
pub struct LackOfFit {
    pub df_lack_of_fit: usize,
    pub ss_lack_of_fit: f64,
    pub df_pure_error: usize,
    pub ss_pure_error: f64,
    /// `MS_lof / MS_pe`; absent when pure error is zero or has no degrees of freedom.
    pub f_value: Option<f64>,
    pub p_value: Option<f64>,
}

/// A fitted response surface with its statistics.
#[derive(Clone, Debug)]
pub struct SurfaceFit {
    /// The fitted polynomial (coded coefficients).
    pub poly: Polynomial,
    /// The least-squares solution (fitted values, residuals, leverages, `(XᵀX)⁻¹`).
    pub ls: LeastSquares,
    /// Runs used.
    pub n: usize,
    /// Distinct factor settings among them.
    pub distinct_points: usize,
    /// Residual degrees of freedom n − p.
    pub df_resid: usize,
    /// Coefficients in coded units.
    pub coded: Vec<Coefficient>,
    /// Coefficients in natural units.
    pub natural: Vec<Coefficient>,
    pub rss: f64,
    pub tss: f64,
    pub r2: f64,
    pub adj_r2: f64,
    /// PRESS; infinite when a run has leverage 1.
    pub press: f64,
    pub pred_r2: f64,
    /// Residual standard error σ̂.
    pub sigma: f64,
    /// Model F test against the intercept-only model: (F, p).
    pub model_f: f64,
    pub model_p: f64,
    /// Sequential ANOVA by degree, then Residuals, Lack of fit, Pure error.
    pub anova: Vec<AnovaRow>,
    pub lack_of_fit: Option<LackOfFit>,
}

/// Number of distinct settings and the pure-error sum of squares and degrees of freedom.
///
/// The groups are summed in the order of their settings' bits (an ordered map), so the same runs
/// give the same bytes on every call: a hash map's order, new on every call, changed the last
/// digits of the sum from one `fit` to the next.
pub fn pure_error(xs: &[[f64; 2]], y: &[f64]) -> (usize, f64, usize) {
    let mut groups: BTreeMap<[u64; 2], Vec<f64>> = BTreeMap::new();
    for (x, v) in xs.iter().zip(y) {
        groups
            .entry([x[0].to_bits(), x[1].to_bits()])
            .or_default()
            .push(*v);
    }
    let mut ss = 0.0;
    for g in groups.values() {
        let m = g.iter().sum::<f64>() / g.len() as f64;
        ss += g.iter().map(|v| (v - m) * (v - m)).sum::<f64>();
    }
    (groups.len(), ss, xs.len() - groups.len())
}

/// Number of distinct factor settings.
pub fn distinct_points(xs: &[[f64; 2]]) -> usize {
    pure_error(xs, &vec![0.0; xs.len()]).0
}

/// Fits the polynomial `terms` to `(xs, y)` in the coding `coding` and computes its statistics.
///
/// Refused: fewer distinct design points than terms, a rank-deficient design, a constant response,
/// no residual degrees of freedom.
pub fn fit_surface(
    xs: &[[f64; 2]],
    y: &[f64],
    terms: &Terms,
    coding: &Coding,
    names: [&str; 2],
) -> Result<SurfaceFit, RsmError> {
    let n = xs.len();
    let p = terms.len();
    let (m, ss_pe, df_pe) = pure_error(xs, y);
    if m < p {
        return Err(RsmError::TooFewPoints {
            distinct: m,
            terms: p,
        });
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let tss: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
    if !(tss > 1e-24 * (1.0 + mean * mean) * n as f64) {
        return Err(RsmError::ConstantResponse {
            value: mean,
            runs: n,
        });
    }
    if n <= p {
        return Err(RsmError::NoResidualDf { runs: n, terms: p });
    }
    let x = terms.design(coding, xs);
    let ls = lsq::solve(&x, y)?;
    let rss = ls.rss();
    let df_resid = n - p;
    let sigma2 = rss / df_resid as f64;
    let sigma = sigma2.sqrt();

    let t = terms.to_natural(coding);
    let coef_nat = &t * DVector::from_column_slice(&ls.coef);
    let cov_nat = &t * &ls.cov_unscaled * t.transpose();
    let table = |est: &[f64], cov: &nalgebra::DMatrix<f64>, vars: [&str; 2]| -> Vec<Coefficient> {
        est.iter()
            .enumerate()
            .map(|(k, b)| {
                let se = (sigma2 * cov[(k, k)]).max(0.0).sqrt();
                let tv = b / se;
                Coefficient {
                    term: terms.name(k, vars),
                    estimate: *b,
                    std_error: se,
                    t_value: tv,
                    p_value: t_two_sided(tv, df_resid as f64),
                }
            })
            .collect()
    };
    let coded = table(&ls.coef, &ls.cov_unscaled, ["x1", "x2"]);
    let natural = table(coef_nat.as_slice(), &cov_nat, names);

    let r2 = 1.0 - rss / tss;
    let adj_r2 = 1.0 - (rss / df_resid as f64) / (tss / (n - 1) as f64);
    let press: f64 = ls
        .residuals
        .iter()
        .zip(&ls.leverage)
        .map(|(e, h)| {
            let d = 1.0 - h;
            if d > 1e-12 {
                (e / d) * (e / d)
            } else {
                f64::INFINITY
            }
        })
        .sum();
    let pred_r2 = 1.0 - press / tss;

    let df_model = p - 1;
    let ms_model = (tss - rss) / df_model.max(1) as f64;
    let model_f = ms_model / sigma2;
    let model_p = f_upper(model_f, df_model as f64, df_resid as f64);

    // Sequential sums of squares by total degree.
    let mut anova = Vec::new();
    let mut prev_rss = tss;
    let mut prev_cols = 1;
    for d in 1..=terms.order {
        let cols = terms.count_up_to_degree(d);
        let rss_d = if cols == p {
            rss
        } else {
            let sub = x.columns(0, cols).into_owned();
            lsq::solve(&sub, y)?.rss()
        };
        let df = cols - prev_cols;
        let ss = (prev_rss - rss_d).max(0.0);
        let ms = ss / df as f64;
        let f = ms / sigma2;
        anova.push(AnovaRow {
            source: degree_name(d),
            df,
            sum_sq: ss,
            mean_sq: Some(ms),
            f_value: Some(f),
            p_value: Some(f_upper(f, df as f64, df_resid as f64)),
        });
        prev_rss = rss_d;
        prev_cols = cols;
    }
    anova.push(AnovaRow {
        source: "Residuals".into(),
        df: df_resid,
        sum_sq: rss,
        mean_sq: Some(sigma2),
        f_value: None,
        p_value: None,
    });
    let lack_of_fit = if df_pe > 0 && m > p {
        let df_lof = m - p;
        let ss_lof = (rss - ss_pe).max(0.0);
        let ms_lof = ss_lof / df_lof as f64;
        let ms_pe = ss_pe / df_pe as f64;
        let (f, pv) = if ms_pe > 0.0 {
            let f = ms_lof / ms_pe;
            (Some(f), Some(f_upper(f, df_lof as f64, df_pe as f64)))
        } else {
            (None, None)
        };
        anova.push(AnovaRow {
            source: "Lack of fit".into(),
            df: df_lof,
            sum_sq: ss_lof,
            mean_sq: Some(ms_lof),
            f_value: f,
            p_value: pv,
        });
        anova.push(AnovaRow {
            source: "Pure error".into(),
            df: df_pe,
            sum_sq: ss_pe,
            mean_sq: Some(ms_pe),
            f_value: None,
            p_value: None,
        });
        Some(LackOfFit {
            df_lack_of_fit: df_lof,
            ss_lack_of_fit: ss_lof,
            df_pure_error: df_pe,
            ss_pure_error: ss_pe,
            f_value: f,
            p_value: pv,
        })
    } else {
        None
    };

    Ok(SurfaceFit {
        poly: Polynomial {
            terms: terms.clone(),
            coding: *coding,
            coef: ls.coef.clone(),
        },
        n,
        distinct_points: m,
        df_resid,
        coded,
        natural,
        rss,
        tss,
        r2,
        adj_r2,
        press,
        pred_r2,
        sigma,
        model_f,
        model_p,
        anova,
        lack_of_fit,
        ls,
    })
}

fn degree_name(d: u32) -> String {
    match d {
        1 => "Linear (degree 1)".into(),
        2 => "Degree 2 terms".into(),
        3 => "Degree 3 terms".into(),
        _ => format!("Degree {d} terms"),
    }
}

#[cfg(test)]
mod tests {
    use super::pure_error;

    #[test]
    fn pure_error_gives_the_same_bits_on_every_call() {
        // 40 settings × 3 replicates with responses of very different sizes, so that the order
        // in which the groups are added changes the last bits of the sum.
        let mut xs = Vec::new();
        let mut y = Vec::new();
        for i in 0..40 {
            for r in 0..3 {
                xs.push([i as f64 * 0.37, (i % 7) as f64]);
                y.push(10f64.powi(i % 9 - 4) * (1.0 + 0.1 * r as f64) + 0.01 * i as f64);
            }
        }
        let first = pure_error(&xs, &y);
        assert_eq!((first.0, first.2), (40, 80));
        for _ in 0..50 {
            let again = pure_error(&xs, &y);
            assert_eq!(
                again.1.to_bits(),
                first.1.to_bits(),
                "{} vs {}",
                again.1,
                first.1
            );
        }
    }
}
