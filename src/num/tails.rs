//! The distribution tails behind the p-values: Student's t, Fisher's F, the normal and χ², all
//! through the incomplete beta and gamma functions of [`super::special`].

use super::special::{beta_reg, gamma_q};

/// Two-sided p-value of Student's t with `df` degrees of freedom: `P(|T| > |t|)`.
pub fn t_two_sided(t: f64, df: f64) -> f64 {
    if t.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    if t.is_infinite() {
        return 0.0;
    }
    beta_reg(0.5 * df, 0.5, df / (df + t * t))
}

/// Cumulative distribution of Student's t.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    let p = 0.5 * t_two_sided(t, df);
    if t >= 0.0 {
        1.0 - p
    } else {
        p
    }
}

/// Upper tail of Fisher's F with `(d1, d2)` degrees of freedom: `P(F > f)`.
pub fn f_upper(f: f64, d1: f64, d2: f64) -> f64 {
    if f.is_nan() || d1 <= 0.0 || d2 <= 0.0 {
        return f64::NAN;
    }
    if f <= 0.0 {
        return 1.0;
    }
    if f.is_infinite() {
        return 0.0;
    }
    beta_reg(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f))
}

/// Two-sided p-value of a standard normal z: `P(|Z| > |z|) = erfc(|z|/√2) = Q(1/2, z²/2)`.
pub fn normal_two_sided(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    gamma_q(0.5, 0.5 * z * z)
}

/// Upper tail of χ² with `k` degrees of freedom.
pub fn chi2_upper(x: f64, k: f64) -> f64 {
    if x.is_nan() || k <= 0.0 {
        return f64::NAN;
    }
    gamma_q(0.5 * k, 0.5 * x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol * b.abs().max(1e-300), "{a} vs {b}");
    }

    /// Table values (R: `qt(0.975, 10)`, `qf(0.95, 3, 10)`, `qnorm(0.975)`, `qchisq(0.95, 1)`),
    /// quoted to about 10 digits.
    #[test]
    fn tail_probabilities_match_tables() {
        close(t_two_sided(2.228_138_852, 10.0), 0.05, 1e-8);
        close(f_upper(3.708_264_819, 3.0, 10.0), 0.05, 1e-8);
        close(normal_two_sided(1.959_963_985), 0.05, 1e-8);
        close(chi2_upper(3.841_458_821, 1.0), 0.05, 1e-8);
        close(t_two_sided(1.959_963_985, 1e7), 0.05, 1e-6);
    }

    /// Closed forms: t₁ is Cauchy, t₂ has P(|T| > t) = 1 − t/√(2 + t²), F(2, d) has
    /// P(F > f) = (1 + 2f/d)^(−d/2), F(d, 2) has 1 − (d f/(2 + d f))^(d/2), χ²₂ is exponential,
    /// P(|Z| > √2) = erfc(1).
    #[test]
    fn tail_probabilities_match_closed_forms() {
        for t in [0.1, 0.7, 1.0, 3.0, 25.0] {
            close(t_two_sided(t, 1.0), 1.0 - 2.0 / PI * f64::atan(t), 1e-12);
            close(t_two_sided(t, 2.0), 1.0 - t / (2.0 + t * t).sqrt(), 1e-12);
        }
        close(t_cdf(-1.0, 1.0), 0.25, 1e-12);
        for f in [0.2, 1.0, 4.5, 30.0] {
            for d in [3.0, 7.0, 40.0] {
                close(
                    f_upper(f, 2.0, d),
                    (1.0 + 2.0 * f / d).powf(-0.5 * d),
                    1e-11,
                );
                close(
                    f_upper(f, d, 2.0),
                    1.0 - (d * f / (2.0 + d * f)).powf(0.5 * d),
                    1e-10,
                );
            }
        }
        close(
            normal_two_sided(2f64.sqrt()),
            0.157_299_207_050_285_13,
            1e-13,
        );
        close(normal_two_sided(6.0), 1.973_175_290_075_74e-9, 1e-9);
        close(chi2_upper(2.0, 2.0), (-1.0f64).exp(), 1e-13);
    }
}
