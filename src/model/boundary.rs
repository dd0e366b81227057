//! Eger & Kiencke's rollover stability boundary (Eger 2000, eq. 24).
//!
//! For the one-side-lifted rigid body with no further support force, the state leads to rollover
//! when the kinetic energy exceeds the potential energy still needed to lift the CG over the pivot:
//!
//! ```text
//! ω_crit² = 2 M g r (1 − cos α) / (Θ + M r² sin² α),   α = κ − φ_x
//! ```
//!
//! and, with friction large enough that the pivot does not slide (a fixed hinge),
//! `ω_crit² = 2 M g r (1 − cos α) / (Θ + M r²)`.

use crate::model::Real;

/// Critical roll rate (rad/s) on a frictionless road at angle `alpha` of the pivot→CG line from the
/// vertical (`alpha ≤ 0`: already past the tip angle, so 0).
#[inline]
pub fn critical_roll_rate<R: Real>(mass: R, inertia: R, radius: R, g: R, alpha: R) -> R {
    if alpha <= R::zero() {
        return R::zero();
    }
    let s = alpha.sin();
    let num = R::c(2.0) * mass * g * radius * (R::one() - alpha.cos());
    (num / (inertia + mass * radius * radius * s * s)).sqrt()
}

/// Critical roll rate (rad/s) when the pivot cannot slide (hinge).
#[inline]
pub fn critical_roll_rate_no_slip<R: Real>(mass: R, inertia: R, radius: R, g: R, alpha: R) -> R {
    if alpha <= R::zero() {
        return R::zero();
    }
    let num = R::c(2.0) * mass * g * radius * (R::one() - alpha.cos());
    (num / (inertia + mass * radius * radius)).sqrt()
}

/// Boundary in Eger's variables: critical ω_x at roll `phi_x` for tip angle `kappa`.
#[inline]
pub fn eger_eq24<R: Real>(mass: R, inertia: R, radius: R, g: R, kappa: R, phi_x: R) -> R {
    critical_roll_rate(mass, inertia, radius, g, kappa - phi_x)
}
