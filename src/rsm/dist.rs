//! The distribution functions behind the p-values: Student's t, Fisher's F, the normal and χ².
//!
//! All go through two special functions: the regularized incomplete beta `I_x(a, b)` (continued
//! fraction, modified Lentz — Press et al., *Numerical Recipes* 3rd ed. §6.4) and the regularized
//! incomplete gamma `P(a, x)`, `Q(a, x)` (series and continued fraction, §6.2), with `ln Γ` by
//! Lanczos' approximation (g = 7, 9 terms; relative error ~1e-15).

use std::f64::consts::PI;

/// ln Γ(x) for x > 0.
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (k, g) in G.iter().enumerate().skip(1) {
        a += g / (x + k as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized incomplete beta function `I_x(a, b)`, a, b > 0, 0 ≤ x ≤ 1.
pub fn beta_reg(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// The continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-15;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..10_000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// Regularized lower incomplete gamma `P(a, x)`, a > 0, x ≥ 0.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    1.0 - gamma_q(a, x)
}

/// Regularized upper incomplete gamma `Q(a, x) = 1 − P(a, x)`, a > 0, x ≥ 0.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let ln_front = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // Series for P.
        let mut ap = a;
        let mut del = 1.0 / a;
        let mut sum = del;
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * ln_front.exp()
    } else {
        // Continued fraction for Q (modified Lentz).
        let h = gamma_q_fraction(a, x);
        ln_front.exp() * h
    }
}

/// The continued fraction of `Q(a, x) = e^{−x} x^a / Γ(a) · h` (modified Lentz, Numerical Recipes
/// §6.2), for x > a + 1 where it converges fast: returns `h`. Shared with the normal CDF of the
/// sampling code (`sweep::dist`, a = 1/2).
pub fn gamma_q_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..10_000 {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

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

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol * b.abs().max(1e-300), "{a} vs {b}");
    }

    #[test]
    fn ln_gamma_matches_factorials() {
        assert!(ln_gamma(1.0).abs() < 1e-14);
        close(ln_gamma(5.0), 24f64.ln(), 1e-14);
        close(ln_gamma(0.5), PI.sqrt().ln(), 1e-14);
        close(ln_gamma(101.0), 363.739_375_555_563_5, 1e-14);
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
        close(gamma_p(1.0, 2.0), 1.0 - (-2.0f64).exp(), 1e-13);
        close(beta_reg(2.0, 3.0, 0.4), 0.5248, 1e-12);
    }
}
