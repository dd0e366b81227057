//! Branch-free `f32` elementary functions for the lockstep lanes (`model::lane::F32xN`): every
//! function is straight-line arithmetic, bit operations and selects, so a loop of calls over
//! the lanes becomes vector code (`std`'s functions are library calls, one lane at a time).
//!
//! Range reduction and polynomials are those of Moshier's Cephes single-precision library
//! (`sinf`, `cosf`, `atanf`, `expf`, `logf`; S. L. Moshier, *Methods and Programs for
//! Mathematical Functions*, 1989), written here without branches, every polynomial step and
//! range-reduction step a fused multiply-add (`f32::mul_add`, one rounding: `vfmadd…ps` in the
//! lanes' AVX2 loop, libm's correctly rounded `fmaf` elsewhere, the same bits). Stated maximum
//! errors, against `f64` `std` evaluated at the same `f32` input (tested in
//! `tests/physics/fastmath.rs` over the ranges given, dense sweeps plus random samples; the
//! measured maximum in brackets):
//!
//! | function | range | max error |
//! | --- | --- | --- |
//! | [`sin_cos`] | \|x\| ≤ 10⁴ | 1·10⁻⁷ absolute (9.1·10⁻⁸) |
//! | [`atan`] | every finite x | 1.5·10⁻⁷ absolute (1.4·10⁻⁷), 2.2·10⁻⁷ relative (2.0·10⁻⁷) |
//! | [`atan2`] | finite (y, x), not both 0 | 3·10⁻⁷ absolute (2.7·10⁻⁷) |
//! | [`exp`] | −87 ≤ x ≤ 88 | 1·10⁻⁷ relative (8.1·10⁻⁸) |
//! | [`ln`] | 10⁻³⁰ ≤ x ≤ 10³⁰ | 1·10⁻⁷·max(1, \|ln x\|) absolute (7.5·10⁻⁸), 1·10⁻⁷ relative for \|ln x\| ≥ 0.1 (7.5·10⁻⁸) |
//! | [`powf`] | 10⁻³ ≤ x ≤ 10³, 0 ≤ y ≤ 4 | 2.5·10⁻⁶ relative (2.0·10⁻⁶; \|y ln x\| ≤ 28 amplifies `ln`'s error) |
//! | [`sin_2atan`] (`sin(2·atan x)` as `2x/(1 + x²)`) | \|x\| ≤ 1.8·10¹⁹ | 1.5·10⁻⁷ relative (1.2·10⁻⁷) |
//!
//! [`powf_normal`] is [`powf`] without its special cases (the same bits over its domain, NaN
//! outside): the lanes' `powf` evaluates it and takes [`powf`] only for a call in which a lane
//! falls outside (`lane::F32xN::powf`).
//!
//! (`f32`'s own rounding is 6·10⁻⁸ relative.) Outside the ranges: `sin_cos` loses accuracy as
//! \|x\| grows (the three-part π/2 reduction), `exp` saturates to 0 below −87.3 and to ∞ above
//! 88.72, `ln` of a subnormal is wrong (the model never takes one). NaN in gives NaN out.

/// 1.5·2²³: adding and subtracting it rounds an f32 of magnitude < 2²² to the nearest integer.
const MAGIC: f32 = 12_582_912.0;

/// `x` rounded to the nearest integer (ties to even), as f32 and as i32, for |x| < 2²².
#[inline(always)]
fn round_i(x: f32) -> (f32, i32) {
    let m = x + MAGIC;
    (m - MAGIC, m.to_bits().wrapping_sub(MAGIC.to_bits()) as i32)
}

#[inline(always)]
fn sel(c: bool, a: f32, b: f32) -> f32 {
    // Bit blend: compiles to a vector blend in a lane loop.
    let m = (c as u32).wrapping_neg();
    f32::from_bits((m & a.to_bits()) | (!m & b.to_bits()))
}

/// `f32::min` (a NaN operand gives the other).
#[inline(always)]
pub fn min(a: f32, b: f32) -> f32 {
    a.min(b)
}

/// `f32::max` (a NaN operand gives the other).
#[inline(always)]
pub fn max(a: f32, b: f32) -> f32 {
    a.max(b)
}

/// `f32::signum`: 1 with the sign of `x` (`±0` included), NaN for NaN.
#[inline(always)]
pub fn signum(x: f32) -> f32 {
    let s = f32::from_bits(0x3f80_0000 | (x.to_bits() & 0x8000_0000));
    sel(x.is_nan(), x, s)
}

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f32) -> (f32, f32) {
    // π/2 in three parts, the first two with few enough bits that n·P exactly.
    const P1: f32 = 1.570_312_5;
    const P2: f32 = 4.837_512_969_970_703e-4;
    const P3: f32 = 7.549_789_954_891_882e-8;
    let (n, ni) = round_i(x * std::f32::consts::FRAC_2_PI);
    let r = (-n).mul_add(P3, (-n).mul_add(P2, (-n).mul_add(P1, x)));
    let z = r * r;
    let ps = z
        .mul_add(-1.951_529_6e-4, 8.332_161e-3)
        .mul_add(z, -1.666_665_5e-1);
    let s = (r * z).mul_add(ps, r);
    let pc = z
        .mul_add(2.443_315_7e-5, -1.388_731_6e-3)
        .mul_add(z, 4.166_664_6e-2);
    let c = (z * z).mul_add(pc, (-0.5f32).mul_add(z, 1.0));
    let swap = ni & 1 != 0;
    let (sv, cv) = (sel(swap, c, s), sel(swap, s, c));
    let s_neg = ((ni as u32) & 2) << 30;
    let c_neg = ((ni.wrapping_add(1) as u32) & 2) << 30;
    (
        f32::from_bits(sv.to_bits() ^ s_neg),
        f32::from_bits(cv.to_bits() ^ c_neg),
    )
}

/// `atan x`.
#[inline(always)]
pub fn atan(x: f32) -> f32 {
    let a = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    let sign = x.to_bits() & 0x8000_0000;
    let big = a > 2.414_213_6; // tan 3π/8
    let mid = a > 0.414_213_57; // tan π/8
                                // One division for the three ranges: `−1/a`, `(a − 1)/(a + 1)` or `a/1` (exact), the same
                                // bits as dividing in each branch (for every input but a signalling NaN, which comes out quiet).
    let num = sel(big, -1.0, sel(mid, a - 1.0, a));
    let den = sel(big, a, sel(mid, a + 1.0, 1.0));
    let xr = num / den;
    let y0 = sel(
        big,
        std::f32::consts::FRAC_PI_2,
        sel(mid, std::f32::consts::FRAC_PI_4, 0.0),
    );
    let z = xr * xr;
    let p = z
        .mul_add(8.053_744_5e-2, -1.387_768_6e-1)
        .mul_add(z, 1.997_771_1e-1)
        .mul_add(z, -3.333_295e-1);
    let y = y0 + (p * z).mul_add(xr, xr);
    f32::from_bits(y.to_bits() ^ sign)
}

/// `sin(2·atan x)` by the identity `2x / (1 + x²)`: three roundings (`1 + x²` fused), at most
/// 1.5·10⁻⁷ relative (tested in `tests/physics/fastmath.rs`); for 1.8·10¹⁹ < |x| ≤ 1.7·10³⁸ `x²` overflows and
/// the result is ±0 (the true value is below 1.1·10⁻¹⁹ there), above that `2x` overflows too
/// and it is NaN (the model's argument, a load ratio, stays below 10²). NaN gives NaN.
#[inline(always)]
pub fn sin_2atan(x: f32) -> f32 {
    (x + x) / x.mul_add(x, 1.0)
}

/// `atan2(y, x)`, the angle of `(x, y)` in (−π, π] (signed zeros as `std` for `y = x = 0`).
#[inline(always)]
pub fn atan2(y: f32, x: f32) -> f32 {
    let ysign = y.to_bits() & 0x8000_0000;
    let pi_y = f32::from_bits(std::f32::consts::PI.to_bits() | ysign);
    let x_neg = x.to_bits() >> 31 != 0;
    let t = atan(y / x) + sel(x_neg, pi_y, 0.0);
    let both_zero = x == 0.0 && y == 0.0;
    sel(both_zero, sel(x_neg, pi_y, f32::from_bits(ysign)), t)
}

/// `eˣ`.
#[inline(always)]
pub fn exp(x: f32) -> f32 {
    const HI: f32 = 88.722_83; // ln(f32::MAX)
    const LO: f32 = -87.336_55; // ln(f32::MIN_POSITIVE)
    let xc = sel(x > HI, HI, sel(x < LO, LO, x));
    let (p, ni) = exp_reduced(xc);
    // 2ⁿ as two normal factors 2^(n/2)·2^(n − n/2): n runs from −126 to 128 over the range, past
    // what one exponent field holds at either end.
    let n1 = ni >> 1;
    let s1 = f32::from_bits(((n1 + 127) as u32) << 23);
    let s2 = f32::from_bits(((ni - n1 + 127) as u32) << 23);
    let e = p * s1 * s2;
    sel(x > HI, f32::INFINITY, sel(x < LO, 0.0, e))
}

/// `eˣ = p·2ⁿ` for `LO ≤ x ≤ HI`: `(p, n)`, `p` in about [0.7, 1.42].
#[inline(always)]
fn exp_reduced(xc: f32) -> (f32, i32) {
    let (n, ni) = round_i(xc * std::f32::consts::LOG2_E);
    let r = n.mul_add(2.121_944_4e-4, (-n).mul_add(0.693_359_4, xc));
    let q = r
        .mul_add(1.987_569_1e-4, 1.398_2e-3)
        .mul_add(r, 8.333_452e-3)
        .mul_add(r, 4.166_579_6e-2)
        .mul_add(r, 1.666_666_5e-1)
        .mul_add(r, 5.000_000_1e-1);
    (q.mul_add(r * r, r) + 1.0, ni)
}

/// Natural logarithm (NaN for x < 0, −∞ for 0, ∞ for ∞).
#[inline(always)]
pub fn ln(x: f32) -> f32 {
    let r = ln_normal(x);
    let r = sel(x == f32::INFINITY, f32::INFINITY, r);
    let r = sel(x == 0.0, f32::NEG_INFINITY, r);
    sel(x < 0.0 || x.is_nan(), f32::NAN, r)
}

/// [`ln`] of a positive normal finite `x` (meaningless for any other).
#[inline(always)]
fn ln_normal(x: f32) -> f32 {
    const SQRTHF: f32 = std::f32::consts::FRAC_1_SQRT_2;
    let bits = x.to_bits();
    let e0 = ((bits >> 23) & 0xff) as i32 - 126;
    let m0 = f32::from_bits((bits & 0x007f_ffff) | 0x3f00_0000); // in [0.5, 1)
    let small = m0 < SQRTHF;
    let e = (e0 - small as i32) as f32;
    let m = sel(small, m0 + m0 - 1.0, m0 - 1.0);
    let z = m * m;
    let q = m
        .mul_add(7.037_683_6e-2, -1.151_461e-1)
        .mul_add(m, 1.167_699_9e-1)
        .mul_add(m, -1.242_014_1e-1)
        .mul_add(m, 1.424_932_3e-1)
        .mul_add(m, -1.666_805_8e-1)
        .mul_add(m, 2.000_071_4e-1)
        .mul_add(m, -2.499_999_4e-1)
        .mul_add(m, 3.333_333_1e-1);
    let y = q * (m * z);
    let y = e.mul_add(-2.121_944_4e-4, y);
    let y = (-0.5f32).mul_add(z, y);
    e.mul_add(0.693_359_4, m + y)
}

/// `xʸ` for x ≥ 0 (`eʸ ˡⁿ ˣ`; 1 for y = 0 as `std`).
#[inline(always)]
pub fn powf(x: f32, y: f32) -> f32 {
    let r = exp(y * ln(x));
    sel(y == 0.0, 1.0, r)
}

/// [`powf`] where its special cases cannot arise, NaN elsewhere: for a positive normal finite
/// `x` and `|y ln x| ≤ 87`, the same bits as `powf(x, y)` — `ln`'s and `exp`'s range selects do
/// not fire there, `y = 0` gives `e⁰ = 1` exactly, and `p·2ⁿ` in one multiplication rounds the
/// same exact product as `exp`'s `p·2^(n/2)·2^(n − n/2)` (its first product is exact) — in fewer
/// operations. For every other input (zero, subnormal, infinite or NaN `x`, NaN `y`, a result
/// beyond f32's normal range) it returns NaN, and the caller takes [`powf`] (`lane::F32xN::powf`:
/// one test for all the lanes).
#[inline(always)]
pub fn powf_normal(x: f32, y: f32) -> f32 {
    let t = y * ln_normal(x);
    let (p, ni) = exp_reduced(t);
    let r = p * f32::from_bits(((ni + 127) as u32) << 23);
    let ok = x >= f32::MIN_POSITIVE && x <= f32::MAX && t.abs() <= 87.0;
    sel(ok, r, f32::NAN)
}
