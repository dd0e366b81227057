//! Lumped suspension of one axle side: linear or hydro-pneumatic gas spring, bump/rebound damper and
//! Eger & Kiencke's exponential travel limit (Eger 2000, §2: beyond `x0` stiffness and damping grow
//! as `exp((|x| − x0)/x_c)` and `exp((|x| − x0)/x_d)`).
//!
//! `x` is the compression from the static position (positive: wheel moves up towards the body).

use crate::model::lane;
use crate::model::params::{spring_kind, AxleParams};
use crate::model::Real;

/// Suspension force of one side, N (positive pushes body up / axle down).
#[inline]
pub fn force<R: Real>(a: &AxleParams<R>, x: R, xd: R, static_force: R, gas_x0: R) -> R {
    force_of_kind(a, is_gas(a), x, xd, static_force, gas_x0)
}

/// Whether the axle's spring is the gas spring.
#[inline(always)]
pub fn is_gas<R: Real>(a: &AxleParams<R>) -> bool {
    a.spring_kind.f64() as u32 == spring_kind::GAS
}

/// [`force`] with the spring kind given (`gas`: the axle's [`is_gas`]), in lanes: every vehicle of
/// a lane group has the same spring kind.
#[inline(always)]
pub fn force_of_kind<L: lane::Lane>(
    a: &AxleParams<L>,
    gas: bool,
    x: L,
    xd: L,
    static_force: L,
    gas_x0: L,
) -> L {
    let spring = spring_force(a, gas, x, static_force, gas_x0);
    let over = (x.abs() - a.travel_limit_m).max(L::zero());
    // exp(0) = 1 exactly, in std and in fastmath: skipping the two exponentials while no lane is
    // beyond its travel limit changes no bit.
    let (el, ed) = if L::any(over.gt(L::zero())) {
        (
            (over / a.limit_stiffness_length_m).exp(),
            (over / a.limit_damping_length_m).exp(),
        )
    } else {
        (L::one(), L::one())
    };
    let c = L::select(xd.gt(L::zero()), a.damper_bump_nspm, a.damper_rebound_nspm);
    // spring + limit + damp, `Lane::madd` (fused in lanes, the reference's `a·b + c` in a scalar).
    (c * xd).madd(ed, (a.spring_rate_npm * x).madd(el - L::one(), spring))
}

#[inline(always)]
fn spring_force<L: lane::Lane>(
    a: &AxleParams<L>,
    gas: bool,
    x: L,
    static_force: L,
    gas_x0: L,
) -> L {
    if gas {
        let vol = (-a.gas_area_m2)
            .madd(gas_x0 + x, a.gas_volume_m3)
            .max(a.gas_volume_m3 * L::c(1e-3));
        a.gas_p0_pa * a.gas_area_m2 * (a.gas_volume_m3 / vol).powf(a.gas_exponent)
    } else {
        a.spring_rate_npm.madd(x, static_force)
    }
}

/// Potential energy stored from the static position to compression `x`, J (springs and limit law;
/// used by the energy-conservation check).
pub fn potential<R: Real>(a: &AxleParams<R>, x: R, static_force: R, gas_x0: R) -> R {
    let spring = if a.spring_kind.f64() as u32 == spring_kind::GAS {
        let k = a.gas_exponent;
        let v1 = a.gas_volume_m3 - a.gas_area_m2 * (gas_x0 + x);
        let v0 = a.gas_volume_m3 - a.gas_area_m2 * gas_x0;
        if (k - R::one()).abs() < R::c(1e-9) {
            // Isothermal: ∫ p0 V0 A/(V0 − A x) dx = p0 V0 ln(V_static / V).
            a.gas_p0_pa * a.gas_volume_m3 * (v0 / v1).ln()
        } else {
            let c0 = a.gas_p0_pa * a.gas_volume_m3.powf(k) / (k - R::one());
            c0 * (v1.powf(R::one() - k) - v0.powf(R::one() - k))
        }
    } else {
        static_force * x + R::c(0.5) * a.spring_rate_npm * x * x
    };
    let ax = x.abs();
    let x0 = a.travel_limit_m;
    let limit = if ax > x0 {
        let xc = a.limit_stiffness_length_m;
        let e = ((ax - x0) / xc).exp();
        a.spring_rate_npm * (xc * e * (ax - xc) - xc * (x0 - xc) - R::c(0.5) * (ax * ax - x0 * x0))
    } else {
        R::zero()
    };
    spring + limit
}
