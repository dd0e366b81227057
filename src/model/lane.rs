//! Numbers evaluated in lockstep: the [`Lane`] trait, under which the road-contact equations are
//! written once (`model::contact::equations`, with the tire, suspension and controller functions
//! they call, and the lane step of `model::contact_lanes`) and evaluated both as plain scalars
//! (every [`Real`]: `f64`, `f32`, the bench's counting type; every lane one vehicle, comparisons
//! are `bool`) and as [`F32xN`], `N` vehicles side by side, where a comparison is a per-lane mask
//! and a branch is a [`Lane::select`].
//!
//! The scalar implementation (one for every [`Real`]) calls `std`'s functions (so an `f64`
//! evaluation is the reference's arithmetic); [`F32xN`] uses the branch-free polynomial
//! approximations of [`crate::model::fastmath`], whose maximum errors are stated there and tested
//! against `std`.
//!
//! [`F32xN`] is `N` `f32` in a 32-byte aligned array whose every operation is a loop over the
//! lanes, written so that LLVM turns each into `N / 8` AVX2 instructions ([`F32x8`]: one
//! register; the CPU backend's [`F32x16`]: two, independent, which is what the lane step gains
//! from — its time is its dependent chains', and a second chain beside each keeps the pipelines
//! busy). Every lane's arithmetic is the same whatever `N`: the lane count changes no bits. It is
//! not `wide::f32x8` on purpose: `wide` chooses its instruction set when it is compiled
//! (`cfg(target_feature)`), so a binary built for baseline x86-64 would only ever use SSE halves.
//! Plain lane loops, compiled once inside a `#[target_feature(enable = "avx2,fma")]` function and
//! once without it (`backend::cpu_simd`), give AVX2 where the CPU has it and the same binary still
//! runs on a CPU that has not. Neither contracts `a·b + c` into an FMA on its own (Rust never
//! does); the fused operations are the explicit [`Lane::madd`]s, which [`F32xN`] evaluates as
//! `f32::mul_add` per lane: one `vfmadd…ps` per register in the AVX2 loop, a call of libm's
//! correctly rounded `fmaf` per lane in the baseline loop — the same bits, so both loops still
//! agree bit for bit (a scalar `madd` is the unfused `a·b + c`: the scalar paths keep the
//! reference's arithmetic).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use num_traits::Float;

use crate::model::fastmath;
use crate::model::Real;

/// A number the road-contact phase can be evaluated in: one vehicle (`f64`, `f32`) or several in
/// lockstep ([`F32x8`]). Comparisons give a [`Lane::Mask`]; `select` picks per lane.
pub trait Lane:
    Copy
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Per-lane truth value (`bool` for a scalar).
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Lanes in one value.
    const LANES: usize;

    /// A constant written in f64 in the source, in every lane.
    fn c(x: f64) -> Self;
    #[inline(always)]
    fn zero() -> Self {
        Self::c(0.0)
    }
    #[inline(always)]
    fn one() -> Self {
        Self::c(1.0)
    }

    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    #[inline(always)]
    fn ne(self, o: Self) -> Self::Mask {
        !self.eq(o)
    }
    /// `if m { a } else { b }`, per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether any / every lane of the mask is set.
    fn any(m: Self::Mask) -> bool;
    fn all(m: Self::Mask) -> bool;
    /// A mask with every lane `b`.
    fn mask(b: bool) -> Self::Mask;

    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    /// `f32::min`/`f32::max` semantics per lane (a NaN operand gives the other).
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    /// `f32::signum`: ±1 by the sign bit (`+0` → 1), NaN stays NaN.
    fn signum(self) -> Self;
    /// Per-lane finiteness.
    fn is_finite(self) -> Self::Mask;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn tan(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    /// `sin(2·atan x)`: for a scalar exactly that (the reference's two calls); [`F32x8`]
    /// evaluates the identity `2x / (1 + x²)` instead (no polynomial: a few roundings, ≤ 1.5·10⁻⁷
    /// relative for |x| ≤ 1.8·10¹⁹, ±0 beyond, where the true value is below 1.1·10⁻¹⁹, up to
    /// 1.7·10³⁸; `fastmath::sin_2atan`).
    #[inline(always)]
    fn sin_2atan(self) -> Self {
        (Self::c(2.0) * self.atan()).sin()
    }
    fn exp(self) -> Self;
    fn powf(self, e: Self) -> Self;
    /// `self·b + c`. For a scalar ([`Real`]) the plain multiply and add, two roundings (so a
    /// scalar evaluation keeps the reference's arithmetic); for [`F32x8`] fused, one rounding per
    /// lane (`f32::mul_add`). Written `c + a·b` or `c − a·b` in the reference, it is
    /// `a.madd(b, c)` or `(−a).madd(b, c)`: IEEE addition commutes and `x − y` is `x + (−y)`, so
    /// the scalar bits are the same. (Not named `mul_add`: on a concrete `f32`/`f64` the inherent
    /// `mul_add`, which is fused, would be called instead.)
    fn madd(self, b: Self, c: Self) -> Self;
}

/// Every scalar the model is evaluated in (`f64`, `f32`, and the bench's FLOP-counting type) is
/// one lane: comparisons are `bool`, a select is an `if`, and every function is the [`Real`]
/// (`num_traits::Float`, i.e. `std`) one, so lane code evaluated in a scalar is the scalar code's
/// arithmetic operation for operation.
impl<T: Real> Lane for T {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn c(x: f64) -> Self {
        <T as Real>::c(x)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn mask(b: bool) -> bool {
        b
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Float::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Float::sqrt(self)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Float::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Float::max(self, o)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        Float::signum(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        Float::is_finite(self)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        Float::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        Float::cos(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        (Float::sin(self), Float::cos(self))
    }
    #[inline(always)]
    fn tan(self) -> Self {
        Float::tan(self)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        Float::atan(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        Float::atan2(self, x)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        Float::exp(self)
    }
    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        Float::powf(self, e)
    }
    #[inline(always)]
    fn madd(self, b: Self, c: Self) -> Self {
        self * b + c
    }
}

/// `N` `f32` lanes: `N / 8` AVX2 registers, whose operations LLVM emits side by side.
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F32xN<const N: usize>(pub [f32; N]);

/// `N` lane masks: all bits set (true) or clear (false) per lane (`N` ≤ 32).
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct M32xN<const N: usize>(pub [u32; N]);

/// Eight `f32` lanes: one AVX2 register.
pub type F32x8 = F32xN<8>;
/// Sixteen `f32` lanes: two AVX2 registers, two independent chains of every operation.
pub type F32x16 = F32xN<16>;
/// The masks of [`F32x8`].
pub type M32x8 = M32xN<8>;

impl<const N: usize> Default for F32xN<N> {
    fn default() -> Self {
        F32xN([0.0; N])
    }
}

impl<const N: usize> Default for M32xN<N> {
    fn default() -> Self {
        M32xN([0; N])
    }
}

impl<const N: usize> F32xN<N> {
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        F32xN([x; N])
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = f(self.0[i]);
        }
        F32xN(r)
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = f(self.0[i], o.0[i]);
        }
        F32xN(r)
    }
    #[inline(always)]
    fn cmp(self, o: Self, f: impl Fn(f32, f32) -> bool) -> M32xN<N> {
        let mut r = [0u32; N];
        for i in 0..N {
            r[i] = if f(self.0[i], o.0[i]) { !0 } else { 0 };
        }
        M32xN(r)
    }
}

impl<const N: usize> M32xN<N> {
    /// Bit `i` set when lane `i` is.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        let mut b = 0;
        for i in 0..N {
            b |= (self.0[i] & 1) << i;
        }
        b
    }
    /// The mask with lane `i` set where bit `i` of `b` is ([`M32xN::bits`]' inverse).
    #[inline(always)]
    pub fn from_bits(b: u32) -> Self {
        let mut r = [0u32; N];
        for i in 0..N {
            r[i] = if (b >> i) & 1 != 0 { !0 } else { 0 };
        }
        M32xN(r)
    }
    /// Lane `i`.
    #[inline(always)]
    pub fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for F32xN<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
binop!(Add, add, +);
binop!(Sub, sub, -);
binop!(Mul, mul, *);
binop!(Div, div, /);

impl<const N: usize> Neg for F32xN<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

macro_rules! maskop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for M32xN<N> {
            type Output = M32xN<N>;
            #[inline(always)]
            fn $f(self, o: M32xN<N>) -> M32xN<N> {
                let mut r = [0u32; N];
                for i in 0..N {
                    r[i] = self.0[i] $op o.0[i];
                }
                M32xN(r)
            }
        }
    };
}
maskop!(BitAnd, bitand, &);
maskop!(BitOr, bitor, |);

impl<const N: usize> Not for M32xN<N> {
    type Output = M32xN<N>;
    #[inline(always)]
    fn not(self) -> M32xN<N> {
        let mut r = [0u32; N];
        for i in 0..N {
            r[i] = !self.0[i];
        }
        M32xN(r)
    }
}

impl<const N: usize> Lane for F32xN<N> {
    type Mask = M32xN<N>;
    const LANES: usize = N;
    #[inline(always)]
    fn c(x: f64) -> Self {
        Self::splat(x as f32)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M32xN<N> {
        self.cmp(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M32xN<N> {
        self.cmp(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M32xN<N> {
        self.cmp(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M32xN<N> {
        self.cmp(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M32xN<N> {
        self.cmp(o, |a, b| a == b)
    }
    #[inline(always)]
    fn select(m: M32xN<N>, a: Self, b: Self) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = f32::from_bits((m.0[i] & a.0[i].to_bits()) | (!m.0[i] & b.0[i].to_bits()));
        }
        F32xN(r)
    }
    #[inline(always)]
    fn any(m: M32xN<N>) -> bool {
        let mut o = 0;
        for i in 0..N {
            o |= m.0[i];
        }
        o != 0
    }
    #[inline(always)]
    fn all(m: M32xN<N>) -> bool {
        let mut a = !0u32;
        for i in 0..N {
            a &= m.0[i];
        }
        a != 0
    }
    #[inline(always)]
    fn mask(b: bool) -> M32xN<N> {
        M32xN([if b { !0 } else { 0 }; N])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(|a| f32::from_bits(a.to_bits() & 0x7fff_ffff))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, fastmath::min)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, fastmath::max)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        self.map(fastmath::signum)
    }
    #[inline(always)]
    fn is_finite(self) -> M32xN<N> {
        let mut r = [0u32; N];
        for i in 0..N {
            r[i] = if (self.0[i].to_bits() & 0x7f80_0000) != 0x7f80_0000 {
                !0
            } else {
                0
            };
        }
        M32xN(r)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.map(|x| fastmath::sin_cos(x).0)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.map(|x| fastmath::sin_cos(x).1)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..N {
            let (a, b) = fastmath::sin_cos(self.0[i]);
            s[i] = a;
            c[i] = b;
        }
        (F32xN(s), F32xN(c))
    }
    #[inline(always)]
    fn tan(self) -> Self {
        let (s, c) = self.sin_cos();
        s / c
    }
    #[inline(always)]
    fn atan(self) -> Self {
        self.map(fastmath::atan)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        self.zip(x, fastmath::atan2)
    }
    #[inline(always)]
    fn sin_2atan(self) -> Self {
        self.map(fastmath::sin_2atan)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        self.map(fastmath::exp)
    }
    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        // `fastmath::powf`'s bits: its common case without the special cases' selects, and the
        // whole function for all the lanes in the rare call where a lane needs them.
        let r = self.zip(e, fastmath::powf_normal);
        if Self::any(r.ne(r)) {
            powf_lanes_cold(self, e)
        } else {
            r
        }
    }
    #[inline(always)]
    fn madd(self, b: Self, c: Self) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = self.0[i].mul_add(b.0[i], c.0[i]);
        }
        F32xN(r)
    }
}

/// [`fastmath::powf`] in every lane, out of line: the rare call of [`F32xN::powf`] in which a lane
/// needs its special cases (inline, its code cost the lane loop registers on every call).
#[cold]
#[inline(never)]
fn powf_lanes_cold<const N: usize>(x: F32xN<N>, y: F32xN<N>) -> F32xN<N> {
    x.zip(y, fastmath::powf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_and_select_pick_per_lane() {
        let a = F32xN([0.0, 1.0, 2.0, 3.0, -1.0, f32::NAN, 5.0, -0.0]);
        let b = F32x8::splat(1.0);
        let m = a.lt(b);
        assert_eq!(m.bits(), 0b1001_0001);
        let s = F32x8::select(m, a, b);
        assert_eq!(s.0[0], 0.0);
        assert_eq!(s.0[1], 1.0);
        assert_eq!(s.0[2], 1.0);
        assert!(F32x8::any(m) && !F32x8::all(m));
        assert!(F32x8::all(F32x8::mask(true)));
        assert_eq!(a.is_finite().bits(), 0b1101_1111);
        assert_eq!(a.abs().0[7].to_bits(), 0);
        assert_eq!(a.signum().0[7], -1.0);
        assert_eq!(
            a.max(b).0[5],
            1.0,
            "max with NaN gives the other operand, as f32::max"
        );
    }

    /// `F32x8::powf` (the special-case-free `fastmath::powf_normal`, the whole `fastmath::powf`
    /// when a lane needs it) gives `fastmath::powf`'s bits in every lane: over the normal range
    /// and through every special case, mixed in one vector with ordinary lanes.
    #[test]
    fn lane_powf_is_fastmath_powf_bit_for_bit() {
        let xs = [
            0.0,
            -0.0,
            1e-45,
            1e-39,
            f32::MIN_POSITIVE,
            1e-30,
            1e-3,
            0.37,
            1.0,
            1.7,
            1e3,
            3e38,
            f32::MAX,
            f32::INFINITY,
            -2.0,
            f32::NAN,
        ];
        let ys = [
            0.0,
            -0.0,
            0.5,
            1.0,
            1.35,
            2.0,
            4.0,
            -1.3,
            40.0,
            -40.0,
            f32::NAN,
        ];
        let mut checked = 0;
        let mut fast = 0;
        for &x in &xs {
            for &y in &ys {
                // The case in lane 3, ordinary lanes around it (the slow path for all then).
                let xv = F32xN([1.2, 0.8, 2.0, x, 1.1, 0.5, 3.0, 1.0]);
                let yv = F32xN([1.35, 1.35, 0.0, y, 2.0, 1.3, 1.4, 1.35]);
                let r = xv.powf(yv);
                for l in 0..8 {
                    let want = fastmath::powf(xv.0[l], yv.0[l]);
                    assert!(
                        r.0[l].to_bits() == want.to_bits() || (r.0[l].is_nan() && want.is_nan()),
                        "powf({}, {}) = {} in lanes, {want} in fastmath",
                        xv.0[l],
                        yv.0[l],
                        r.0[l]
                    );
                    checked += 1;
                }
                let direct = fastmath::powf_normal(x, y);
                if !direct.is_nan() {
                    assert_eq!(
                        direct.to_bits(),
                        fastmath::powf(x, y).to_bits(),
                        "({x}, {y})"
                    );
                    fast += 1;
                }
            }
        }
        assert_eq!(checked, xs.len() * ys.len() * 8);
        // Dense: every lane on the fast path, against fastmath::powf lane by lane, in the CPU
        // backend's sixteen lanes.
        let mut u = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            u ^= u << 13;
            u ^= u >> 7;
            u ^= u << 17;
            (u >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..100_000 {
            let x = F32xN::<16>(std::array::from_fn(|_| {
                (next() * 60.0 - 30.0).exp2() as f32
            }));
            let y = F32xN::<16>(std::array::from_fn(|_| (next() * 4.0) as f32));
            let r = x.powf(y);
            for l in 0..16 {
                assert_eq!(
                    r.0[l].to_bits(),
                    fastmath::powf(x.0[l], y.0[l]).to_bits(),
                    "powf({}, {})",
                    x.0[l],
                    y.0[l]
                );
            }
            fast += usize::from(!fastmath::powf_normal(x.0[0], y.0[0]).is_nan());
        }
        assert!(fast > 100_000, "the fast path was taken {fast} times");
    }
}
