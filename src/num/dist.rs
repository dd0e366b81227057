//! Distributions of sampled parameters: fixed, normal, truncated normal, uniform and
//! log-normal, each drawn by inversion from one uniform number, so a draw is a pure, monotone
//! function of its counter-based uniform ([`crate::sweep::sample`]).
//!
//! Normals are cut at ±[`NORMAL_CUT_SD`] standard deviations (log-normals at ±6 in log space): the
//! support of every distribution is a closed, finite interval, which the scenario layer checks
//! against the parameter's rule before anything runs. The cut removes 2·Φ(−6) ≈ 2.0e-9 of the
//! probability; it changes the mean by nothing (symmetry) and the variance by a relative 1.2e-7
//! ([`Dist::mean`] and [`Dist::variance`] are the exact moments of the cut distributions).
//!
//! The normal functions are those of [`super::normal`].

use super::normal::{normal_interval_mass, std_truncated_moments, std_truncated_quantile};

/// Where a normal (or, in log space, a log-normal) is cut, in standard deviations.
pub const NORMAL_CUT_SD: f64 = 6.0;

/// Least probability mass a truncated normal's interval may hold (below it the inversion loses
/// its accuracy; such an interval is almost certainly a typo).
pub const MIN_TRUNCATED_MASS: f64 = 1e-12;

/// A distribution of one scalar parameter (in the parameter's file units, or as a factor on the
/// nominal value: that is the caller's business).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dist {
    /// Always `value`.
    Fixed { value: f64 },
    /// Normal with `mean` and standard deviation `sd ≥ 0`, cut at `mean ± 6·sd`.
    Normal { mean: f64, sd: f64 },
    /// The normal (`mean`, `sd`) restricted to `[lower, upper]` (bounds of the parent normal, not
    /// of the result's mean); a missing bound is `mean ∓ 6·sd`.
    TruncatedNormal {
        mean: f64,
        sd: f64,
        lower: f64,
        upper: f64,
    },
    /// Uniform on `[lower, upper]`.
    Uniform { lower: f64, upper: f64 },
    /// `exp(N(log_mean, log_sd²))`, the normal cut at ±6 `log_sd`.
    LogNormal { log_mean: f64, log_sd: f64 },
}

impl Dist {
    /// The closed interval every draw lies in.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Dist::Fixed { value } => (value, value),
            Dist::Normal { mean, sd } => (mean - NORMAL_CUT_SD * sd, mean + NORMAL_CUT_SD * sd),
            Dist::TruncatedNormal {
                mean,
                sd,
                lower,
                upper,
            } => {
                if sd == 0.0 {
                    (mean, mean)
                } else {
                    (lower, upper)
                }
            }
            Dist::Uniform { lower, upper } => (lower, upper),
            Dist::LogNormal { log_mean, log_sd } => (
                (log_mean - NORMAL_CUT_SD * log_sd).exp(),
                (log_mean + NORMAL_CUT_SD * log_sd).exp(),
            ),
        }
    }

    /// The draw for a uniform `u` in (0, 1): the inverse CDF at `u` (monotone non-decreasing in
    /// `u`), clamped into [`Dist::support`].
    pub fn sample(&self, u: f64) -> f64 {
        let (lo, hi) = self.support();
        let x = match *self {
            Dist::Fixed { value } => value,
            Dist::Normal { mean, sd } => {
                if sd == 0.0 {
                    mean
                } else {
                    mean + sd * std_truncated_quantile(-NORMAL_CUT_SD, NORMAL_CUT_SD, u)
                }
            }
            Dist::TruncatedNormal {
                mean,
                sd,
                lower,
                upper,
            } => {
                if sd == 0.0 {
                    mean
                } else {
                    let a = (lower - mean) / sd;
                    let b = (upper - mean) / sd;
                    mean + sd * std_truncated_quantile(a, b, u)
                }
            }
            Dist::Uniform { lower, upper } => lower + u * (upper - lower),
            Dist::LogNormal { log_mean, log_sd } => {
                if log_sd == 0.0 {
                    log_mean.exp()
                } else {
                    (log_mean + log_sd * std_truncated_quantile(-NORMAL_CUT_SD, NORMAL_CUT_SD, u))
                        .exp()
                }
            }
        };
        x.clamp(lo, hi)
    }

    /// The exact mean of the (cut) distribution.
    pub fn mean(&self) -> f64 {
        match *self {
            Dist::Fixed { value } => value,
            Dist::Normal { mean, .. } => mean,
            Dist::TruncatedNormal {
                mean,
                sd,
                lower,
                upper,
            } => {
                if sd == 0.0 {
                    return mean;
                }
                let (m, _) = std_truncated_moments((lower - mean) / sd, (upper - mean) / sd);
                mean + sd * m
            }
            Dist::Uniform { lower, upper } => 0.5 * (lower + upper),
            Dist::LogNormal { log_mean, log_sd } => lognormal_raw_moment(log_mean, log_sd, 1.0),
        }
    }

    /// The exact variance of the (cut) distribution.
    pub fn variance(&self) -> f64 {
        match *self {
            Dist::Fixed { .. } => 0.0,
            Dist::Normal { sd, .. } => {
                let (_, v) = std_truncated_moments(-NORMAL_CUT_SD, NORMAL_CUT_SD);
                sd * sd * v
            }
            Dist::TruncatedNormal {
                mean,
                sd,
                lower,
                upper,
            } => {
                if sd == 0.0 {
                    return 0.0;
                }
                let (_, v) = std_truncated_moments((lower - mean) / sd, (upper - mean) / sd);
                sd * sd * v
            }
            Dist::Uniform { lower, upper } => (upper - lower).powi(2) / 12.0,
            Dist::LogNormal { log_mean, log_sd } => {
                let m1 = lognormal_raw_moment(log_mean, log_sd, 1.0);
                let m2 = lognormal_raw_moment(log_mean, log_sd, 2.0);
                m2 - m1 * m1
            }
        }
    }
}

/// `E[X^k]` of `exp(μ + σZ)`, `Z` standard normal cut at ±6: `exp(kμ + k²σ²/2)` times the mass
/// of the shifted interval over the mass of the cut.
fn lognormal_raw_moment(mu: f64, sigma: f64, k: f64) -> f64 {
    let c = NORMAL_CUT_SD;
    let shift = k * sigma;
    let mass = normal_interval_mass(-c - shift, c - shift) / normal_interval_mass(-c, c);
    (k * mu + 0.5 * k * k * sigma * sigma).exp() * mass
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_normal_moments_are_those_of_the_normal_to_1e_7() {
        let d = Dist::Normal { mean: 2.0, sd: 0.5 };
        assert_eq!(d.mean(), 2.0);
        assert!((d.variance() / 0.25 - 1.0).abs() < 2e-7);
    }
}
