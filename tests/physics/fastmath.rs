//! The lanes' elementary functions (`model::fastmath`) against `std` in f64 at the same f32
//! input: the maximum errors stated in the module docs, over their stated ranges (a dense sweep
//! plus random samples, log-spaced where the range spans decades).

use rollsweep::model::fastmath;

/// A deterministic stream of uniforms in [0, 1) (SplitMix64).
fn uniforms(seed: u64) -> impl Iterator<Item = f64> {
    let mut s = seed;
    std::iter::repeat_with(move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    })
}

/// Points of [lo, hi]: a dense uniform sweep and random samples, as f32.
fn linear(lo: f64, hi: f64, seed: u64) -> Vec<f32> {
    let n = 200_000;
    let mut v: Vec<f32> = (0..=n)
        .map(|i| (lo + (hi - lo) * i as f64 / n as f64) as f32)
        .collect();
    v.extend(
        uniforms(seed)
            .take(200_000)
            .map(|u| (lo + (hi - lo) * u) as f32),
    );
    v
}

/// ± log-spaced points of [lo, hi] (lo > 0), both signs, plus zero.
fn logspaced(lo: f64, hi: f64, seed: u64) -> Vec<f32> {
    let (a, b) = (lo.ln(), hi.ln());
    let mut v = vec![0.0f32];
    for u in uniforms(seed).take(300_000) {
        let x = (a + (b - a) * u).exp() as f32;
        v.push(x);
        v.push(-x);
    }
    v
}

fn worst(xs: &[f32], f: impl Fn(f32) -> f32, g: impl Fn(f64) -> f64, rel: bool) -> (f64, f32) {
    let mut w = (0.0, 0.0);
    for &x in xs {
        let (a, b) = (f(x) as f64, g(x as f64));
        let e = if rel {
            ((a - b) / b).abs()
        } else {
            (a - b).abs()
        };
        assert!(!e.is_nan(), "NaN error at {x}: {a} vs {b}");
        if e > w.0 {
            w = (e, x);
        }
    }
    w
}

#[test]
fn sin_cos_within_stated_error() {
    for (range, bound) in [(100.0, 1e-7), (1e4, 1e-7)] {
        let xs = linear(-range, range, 1);
        let (es, xs_) = worst(&xs, |x| fastmath::sin_cos(x).0, f64::sin, false);
        let (ec, xc_) = worst(&xs, |x| fastmath::sin_cos(x).1, f64::cos, false);
        eprintln!("|x| ≤ {range}: sin {es:.3e} at {xs_}, cos {ec:.3e} at {xc_}");
        assert!(
            es <= bound && ec <= bound,
            "|x| ≤ {range}: sin {es:e}, cos {ec:e}"
        );
    }
    assert_eq!(fastmath::sin_cos(0.0), (0.0, 1.0));
    assert!(fastmath::sin_cos(f32::NAN).0.is_nan());
}

#[test]
fn atan_within_stated_error() {
    let mut xs = logspaced(1e-30, 1e30, 2);
    xs.extend(linear(-5.0, 5.0, 3));
    let (ea, xa) = worst(&xs, fastmath::atan, f64::atan, false);
    let xs_rel: Vec<f32> = xs.iter().copied().filter(|x| *x != 0.0).collect();
    let (er, xr) = worst(&xs_rel, fastmath::atan, f64::atan, true);
    eprintln!("atan: abs {ea:.3e} at {xa}, rel {er:.3e} at {xr}");
    assert!(ea <= 1.5e-7 && er <= 2.2e-7, "atan abs {ea:e} rel {er:e}");
    assert_eq!(fastmath::atan(f32::INFINITY), std::f32::consts::FRAC_PI_2);
    assert!(fastmath::atan(f32::NAN).is_nan());
}

#[test]
fn atan2_within_stated_error() {
    let mut w: f64 = 0.0;
    let u: Vec<f64> = uniforms(4).take(400_000).collect();
    for pair in u.chunks(2) {
        // Random angles and radii over many decades, every quadrant.
        let ang = (pair[0] * 2.0 - 1.0) * std::f64::consts::PI;
        let r = (pair[1] * 40.0 - 20.0).exp();
        let (y, x) = ((r * ang.sin()) as f32, (r * ang.cos()) as f32);
        let e = (fastmath::atan2(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
        w = w.max(e);
    }
    for (y, x) in [
        (1.0f32, 0.0f32),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (-3.0, 0.5),
    ] {
        let e = (fastmath::atan2(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
        w = w.max(e);
    }
    eprintln!("atan2: abs {w:.3e}");
    assert!(w <= 3e-7, "atan2 abs {w:e}");
    for (y, x) in [(0.0f32, 0.0f32), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
        assert_eq!(
            fastmath::atan2(y, x).to_bits(),
            y.atan2(x).to_bits(),
            "atan2({y}, {x})"
        );
    }
}

#[test]
fn exp_within_stated_error() {
    let xs = linear(-87.0, 88.0, 5);
    let (e, x) = worst(&xs, fastmath::exp, f64::exp, true);
    eprintln!("exp: rel {e:.3e} at {x}");
    assert!(e <= 1e-7, "exp rel {e:e}");
    assert_eq!(
        fastmath::exp(0.0),
        1.0,
        "exp(0) must be exactly 1 (the travel-limit law)"
    );
    assert_eq!(fastmath::exp(100.0), f32::INFINITY);
    assert_eq!(fastmath::exp(-100.0), 0.0);
    assert!(fastmath::exp(f32::NAN).is_nan());
}

#[test]
fn ln_and_powf_within_stated_error() {
    let xs: Vec<f32> = logspaced(1e-30, 1e30, 6)
        .into_iter()
        .filter(|x| *x > 0.0)
        .collect();
    // Absolute error over max(1, |ln x|).
    let mut ea = (0.0f64, 0.0f32);
    for &x in &xs {
        let b = (x as f64).ln();
        let e = (fastmath::ln(x) as f64 - b).abs() / b.abs().max(1.0);
        if e > ea.0 {
            ea = (e, x);
        }
    }
    let (ea, xa) = ea;
    let far: Vec<f32> = xs
        .iter()
        .copied()
        .filter(|x| (*x as f64).ln().abs() >= 0.1)
        .collect();
    let (er, xr) = worst(&far, fastmath::ln, f64::ln, true);
    eprintln!("ln: abs {ea:.3e} at {xa}, rel {er:.3e} at {xr}");
    assert!(ea <= 1e-7 && er <= 1e-7, "ln abs {ea:e} rel {er:e}");
    let mut w: f64 = 0.0;
    let u: Vec<f64> = uniforms(7).take(400_000).collect();
    for pair in u.chunks(2) {
        let x = (1e-3f64.ln() + pair[0] * (1e6f64).ln()).exp() as f32;
        let y = (pair[1] * 4.0) as f32;
        let e = ((fastmath::powf(x, y) as f64 - (x as f64).powf(y as f64))
            / (x as f64).powf(y as f64))
        .abs();
        w = w.max(e);
    }
    eprintln!("powf: rel {w:.3e}");
    assert!(w <= 2.5e-6, "powf rel {w:e}");
    assert_eq!(fastmath::powf(3.0, 0.0), 1.0);
    assert_eq!(fastmath::powf(1.0, 1.3), 1.0);
}

#[test]
fn sin_2atan_within_stated_error() {
    // Relative error (the value is 0 only at x = 0, checked apart).
    let mut xs = logspaced(1e-30, 1.8e19, 7);
    xs.retain(|x| *x != 0.0);
    xs.extend(linear(-20.0, 20.0, 8).into_iter().filter(|x| *x != 0.0));
    // The reference: the identity in f64 (`sin(2 atan x)` in f64 loses all its digits for
    // |x| ≳ 10¹⁶, where 2 atan x rounds to f64's π), checked against the two calls where they
    // are good.
    let exact = |x: f64| 2.0 * x / (1.0 + x * x);
    for x in [-1e3, -2.5, -0.3, 1e-6, 0.7, 1.0, 40.0, 900.0] {
        let two_calls = (2.0 * f64::atan(x)).sin();
        assert!(((exact(x) - two_calls) / two_calls).abs() < 1e-12, "{x}");
    }
    let (e, at) = worst(&xs, fastmath::sin_2atan, exact, true);
    eprintln!("sin(2 atan x), |x| ≤ 1.8e19: {e:.3e} relative at {at}");
    assert!(e <= 1.5e-7, "sin_2atan: {e:e} at {at}");
    assert_eq!(fastmath::sin_2atan(0.0), 0.0);
    // Beyond 1.8e19, x² overflows: ±0 where the true value is below 1.1e-19, up to 1.7e38,
    // where 2x overflows too (NaN, as stated).
    assert!(fastmath::sin_2atan(f32::MAX).is_nan());
    for x in [1e20f32, -3e25, 1.7e38] {
        let v = fastmath::sin_2atan(x);
        assert!(v == 0.0 && exact(x as f64).abs() < 1.1e-19, "{x}: {v}");
    }
    assert!(fastmath::sin_2atan(f32::NAN).is_nan());
}
