//! Logistic surface of the rollover probability, `P(rollover) = 1/(1 + e^{−η})` with `η` the same
//! polynomial in coded variables as the response surface, fitted to the individual runs by
//! iteratively reweighted least squares (McCullagh & Nelder, *Generalized Linear Models* §4.4):
//! each step solves the weighted least-squares problem `√W X β ≈ √W z`, `z = η + (y − μ)/w`,
//! `w = μ(1 − μ)`, by the SVD (never the normal equations), with step halving when the deviance
//! does not fall.
//!
//! Separation: when the outcomes are (quasi-)completely split by the polynomial — rollover on one
//! side of a curve, none on the other, as a deterministic simulator tends to give — the maximum
//! likelihood estimate does not exist (|β| → ∞; Albert & Anderson 1984) and IRLS does not
//! converge. That is detected (no convergence in [`MAX_ITER_PLAIN`] iterations) and the fit is
//! redone with a ridge penalty `λ Σ_{k≥1} β_k²` added to the deviance, on the coded
//! non-intercept coefficients (augmented rows `√λ e_k` in the least-squares problem), and the
//! result says so. λ = 0.1 is a normal prior of standard deviation √10 ≈ 3.2 on each coded
//! coefficient — weakly informative for predictors spanning −1..1, in the spirit of Gelman et al.
//! (2008, Ann. Appl. Stat. 2(4), "A weakly informative default prior distribution for logistic
//! and other regression models"), whose default is a scale of 2.5 for predictors of s.d. 0.5. The
//! 50 % contour then follows the boundary between rolled and not-rolled runs; the spacing of the
//! 10 % and 1 % contours reflects the prior as much as the data.

use nalgebra::DMatrix;
use serde::Serialize;

use super::design::{Coding, Polynomial, Terms};
use super::error::RsmError;
use super::lsq;
use crate::num::tails::{chi2_upper, normal_two_sided};

/// Iterations allowed to the unpenalized fit before separation is declared.
pub const MAX_ITER_PLAIN: usize = 50;
/// Ridge strength used when separation is detected (coded units).
pub const SEPARATION_RIDGE: f64 = 0.1;

/// One logistic coefficient (coded units) with its Wald statistics.
#[derive(Clone, Debug, Serialize)]
pub struct LogisticCoefficient {
    pub term: String,
    pub estimate: f64,
    pub std_error: f64,
    pub z_value: f64,
    pub p_value: f64,
}

/// A fitted logistic surface.
#[derive(Clone, Debug)]
pub struct LogisticFit {
    /// The linear predictor η (coded coefficients).
    pub poly: Polynomial,
    pub coefficients: Vec<LogisticCoefficient>,
    /// Runs and rollovers among them.
    pub n: usize,
    pub events: usize,
    /// Residual deviance −2 ln L (without the penalty) and the intercept-only deviance.
    pub deviance: f64,
    pub null_deviance: f64,
    /// p-value of the likelihood-ratio test against the intercept-only model (χ², p − 1 df).
    pub lr_p_value: f64,
    pub iterations: usize,
    pub converged: bool,
    /// The ridge strength λ used (0 for the plain maximum-likelihood fit).
    pub ridge: f64,
    /// Whether separation was detected (the plain fit did not converge).
    pub separation: bool,
}

impl LogisticFit {
    /// P(rollover) at a natural-unit point.
    pub fn probability(&self, x: [f64; 2]) -> f64 {
        sigmoid(self.poly.eval(x))
    }
}

/// The logistic function.
pub fn sigmoid(eta: f64) -> f64 {
    if eta >= 0.0 {
        1.0 / (1.0 + (-eta).exp())
    } else {
        let e = eta.exp();
        e / (1.0 + e)
    }
}

/// ln(1 + e^x) without overflow.
fn softplus(x: f64) -> f64 {
    if x > 0.0 {
        x + (-x).exp().ln_1p()
    } else {
        x.exp().ln_1p()
    }
}

/// The probability's logit, `ln(p/(1 − p))`.
pub fn logit(p: f64) -> f64 {
    (p / (1.0 - p)).ln()
}

/// −2 ln L of outcomes `y` at linear predictors `eta`.
fn deviance(eta: &[f64], y: &[bool]) -> f64 {
    2.0 * eta
        .iter()
        .zip(y)
        .map(|(e, &yi)| if yi { softplus(-e) } else { softplus(*e) })
        .sum::<f64>()
}

/// Fits the logistic surface, detecting separation and falling back to the ridge
/// [`SEPARATION_RIDGE`] when it occurs.
pub fn fit_logistic_auto(
    xs: &[[f64; 2]],
    y: &[bool],
    terms: &Terms,
    coding: &Coding,
) -> Result<LogisticFit, RsmError> {
    let plain = fit_logistic(xs, y, terms, coding, 0.0, MAX_ITER_PLAIN)?;
    if plain.converged {
        return Ok(plain);
    }
    let mut fit = fit_logistic(xs, y, terms, coding, SEPARATION_RIDGE, 200)?;
    fit.separation = true;
    Ok(fit)
}

/// Fits the logistic surface with ridge strength `ridge` (0: maximum likelihood) by IRLS, at most
/// `max_iter` iterations.
pub fn fit_logistic(
    xs: &[[f64; 2]],
    y: &[bool],
    terms: &Terms,
    coding: &Coding,
    ridge: f64,
    max_iter: usize,
) -> Result<LogisticFit, RsmError> {
    let n = xs.len();
    let p = terms.len();
    let events = y.iter().filter(|v| **v).count();
    if events == 0 || events == n {
        return Err(RsmError::ConstantResponse {
            value: if events == 0 { 0.0 } else { 1.0 },
            runs: n,
        });
    }
    let x = terms.design(coding, xs);
    if lsq::rank(&x) < p {
        return Err(RsmError::RankDeficient {
            rank: lsq::rank(&x),
            terms: p,
        });
    }
    let penalized = |beta: &[f64]| -> f64 {
        let eta: Vec<f64> = (0..n)
            .map(|i| (0..p).map(|k| x[(i, k)] * beta[k]).sum())
            .collect();
        deviance(&eta, y) + ridge * beta[1..].iter().map(|b| b * b).sum::<f64>()
    };
    // Start from the intercept-only estimate.
    let p0 = events as f64 / n as f64;
    let mut beta = vec![0.0; p];
    beta[0] = logit(p0);
    let mut dev = penalized(&beta);
    let rows = if ridge > 0.0 { n + p - 1 } else { n };
    let mut converged = false;
    let mut iterations = 0;
    let mut cov = DMatrix::zeros(p, p);
    for it in 1..=max_iter {
        iterations = it;
        let mut a = DMatrix::zeros(rows, p);
        let mut rhs = vec![0.0; rows];
        for i in 0..n {
            let eta: f64 = (0..p).map(|k| x[(i, k)] * beta[k]).sum();
            let mu = sigmoid(eta);
            let w = (mu * (1.0 - mu)).max(1e-12);
            let yi = if y[i] { 1.0 } else { 0.0 };
            let z = eta + (yi - mu) / w;
            let sw = w.sqrt();
            for k in 0..p {
                a[(i, k)] = sw * x[(i, k)];
            }
            rhs[i] = sw * z;
        }
        if ridge > 0.0 {
            for k in 1..p {
                a[(n + k - 1, k)] = ridge.sqrt();
            }
        }
        let ls = lsq::solve(&a, &rhs)?;
        cov = ls.cov_unscaled.clone();
        // Step halving until the penalized deviance does not increase.
        let mut step = 1.0;
        let mut next: Vec<f64>;
        let mut next_dev;
        loop {
            next = beta
                .iter()
                .zip(&ls.coef)
                .map(|(b, nb)| b + step * (nb - b))
                .collect();
            next_dev = penalized(&next);
            if next_dev <= dev * (1.0 + 1e-12) + 1e-300 || step < 1e-6 {
                break;
            }
            step *= 0.5;
        }
        let change = beta
            .iter()
            .zip(&next)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let size = next.iter().map(|b| b.abs()).fold(0.0, f64::max);
        beta = next;
        let dev_change = (dev - next_dev).abs();
        dev = next_dev;
        if change < 1e-8 * (1.0 + size) || (step < 1e-6 && dev_change < 1e-12 * (1.0 + dev)) {
            converged = change < 1e-8 * (1.0 + size);
            break;
        }
    }
    let poly = Polynomial {
        terms: terms.clone(),
        coding: *coding,
        coef: beta.clone(),
    };
    let eta: Vec<f64> = xs.iter().map(|xi| poly.eval(*xi)).collect();
    let dev_plain = deviance(&eta, y);
    let null_deviance = deviance(&vec![logit(p0); n], y);
    let coefficients = beta
        .iter()
        .enumerate()
        .map(|(k, b)| {
            let se = cov[(k, k)].max(0.0).sqrt();
            let z = b / se;
            LogisticCoefficient {
                term: terms.name(k, ["x1", "x2"]),
                estimate: *b,
                std_error: se,
                z_value: z,
                p_value: normal_two_sided(z),
            }
        })
        .collect();
    Ok(LogisticFit {
        poly,
        coefficients,
        n,
        events,
        deviance: dev_plain,
        null_deviance,
        lr_p_value: chi2_upper(null_deviance - dev_plain, (p - 1) as f64),
        iterations,
        converged,
        ridge,
        separation: false,
    })
}
