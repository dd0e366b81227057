//! Phases 3 and 4 (airborne, followed rollover): the vehicle as one rigid body in the roll plane
//! whose wheel lines, body corners and roof / roll-cage corners touch the road through
//! Lankarani–Nikravesh contact forces with Coulomb friction (Ambrósio 2005, §3–4).
//!
//! State: CG lateral and vertical position `(y, z)`, body roll `Φ` (absolute) and their rates. A
//! contact point at `(y_k, z_k)` from the CG (static body frame) sits at
//! `(y + y_k cos Φ − z_k sin Φ, z + y_k sin Φ + z_k cos Φ)`; a wheel line touches with the lowest
//! point of its toroidal tires, `r_c (−sin Φ, cos Φ − 1)` beyond that ([`offset`]). The normal force is
//! `K δ^n (1 + 3(1 − e²)/4 · δ̇/δ̇⁻)` with δ̇⁻ the approach speed stored when the contact closed;
//! the friction force is `−μ F_n c_d(v_t) sign(v_t)` with Ambrósio's dynamic correction `c_d` ramping
//! from 0 at `v0` to 1 at `v1` (no friction at rest, full Coulomb above `v1`).

use crate::model::contact::{lankarani_nikravesh, lateral_capacity, SLIP_SPEED_MIN};
use crate::model::lifted::{axle_share, contact_offset};
use crate::model::params::{Params, N_BODY_POINTS};
use crate::model::state::slot::*;
use crate::model::state::State;
use crate::model::Real;

/// Friction correction speeds of Ambrósio's Coulomb model, m/s.
const FRICTION_V0: f64 = 0.01;
const FRICTION_V1: f64 = 0.1;

/// Offset `(y, z)` from the CG of contact point `k` at the free body's roll `phi`. Body and roof
/// corners: the static body point, rotated. Wheel lines: the lowest point of the side's tires,
/// taken as a torus (tube radius `r_c` = `Params::wheel_shoulder_radius_m`, its crown through the static contact
/// point): the tread centre rotated, plus `r_c (e_z,body − e_z,road) = r_c (−sin Φ, cos Φ − 1)`,
/// i.e. the contact moves `r_c sin Φ` towards the low side and `r_c (1 − cos Φ)` down (0 upright).
#[inline(always)]
pub fn offset<R: Real>(p: &Params<R>, phi: R, k: usize) -> (R, R) {
    let bp = &p.body_points[k];
    let (s, c) = (phi.sin(), phi.cos());
    let rc = R::select(
        bp.is_wheel > R::zero(),
        p.wheel_shoulder_radius_m,
        R::zero(),
    );
    (
        bp.y_m * c - bp.z_m * s - rc * s,
        bp.y_m * s + bp.z_m * c + rc * (c - R::one()),
    )
}

/// Position and velocity (y, z, vy, vz) of the body-fixed point at offset `(yk, zk)` from the CG.
#[inline(always)]
fn at_offset<R: Real>(y: &[R; N_DYN], yk: R, zk: R) -> (R, R, R, R) {
    let w = y[FB_W];
    (
        y[FB_Y] + yk,
        y[FB_Z] + zk,
        y[FB_VY] - w * zk,
        y[FB_VZ] + w * yk,
    )
}

/// Position and velocity of contact point `k`: (y, z, vy, vz) — for a wheel line its tires'
/// lowest point ([`offset`]) and the velocity of the body's material point there (the rate of the
/// lowest point's height, the envelope of the tire surface, equals that point's vertical speed).
#[inline(always)]
pub fn point<R: Real>(p: &Params<R>, y: &[R; N_DYN], k: usize) -> (R, R, R, R) {
    let (yk, zk) = offset(p, y[FB_PHI], k);
    at_offset(y, yk, zk)
}

/// Vertical acceleration of wheel line `k`'s lowest point (the second rate of its height, given
/// the state's rates `dy`): `v̇_z + ω̇ y_k − ω² (z_k + r_c)` — the material point's acceleration
/// plus `−ω² r_c` from the contact moving over the torus.
#[inline]
pub fn wheel_accel_z<R: Real>(p: &Params<R>, y: &[R; N_DYN], dy: &[R; N_DYN], k: usize) -> R {
    let (yk, zk) = offset(p, y[FB_PHI], k);
    let w = y[FB_W];
    dy[FB_VZ] + dy[FB_W] * yk - w * w * (zk + p.wheel_shoulder_radius_m)
}

/// Offset `(y, z)` from the CG of body point `k` itself at roll `phi` (for a wheel line its tread
/// centre, the static contact point): the lifted phase's pivot, which the take-off map places
/// where the pivot was, so that the body's pose and velocity are continuous at take-off.
#[inline(always)]
pub fn tread_offset<R: Real>(p: &Params<R>, phi: R, k: usize) -> (R, R) {
    let bp = &p.body_points[k];
    let (s, c) = (phi.sin(), phi.cos());
    (bp.y_m * c - bp.z_m * s, bp.y_m * s + bp.z_m * c)
}

/// Position and velocity of wheel line `k`'s tread centre (the static contact point, rotated): the
/// base of the curb points, as in road contact and the lifted phase.
#[inline(always)]
fn tread_point<R: Real>(p: &Params<R>, y: &[R; N_DYN], k: usize) -> (R, R, R, R) {
    let (yk, zk) = tread_offset(p, y[FB_PHI], k);
    at_offset(y, yk, zk)
}

/// Whether axle `i`'s tires bottom on a rim (`rim_radius_m > 0`).
#[inline(always)]
fn has_rim<R: Real>(p: &Params<R>, i: usize) -> bool {
    p.axles[i].rim_radius_m > R::zero()
}

/// Offset `(y, z)` from the CG of axle `i`'s bottoming point on wheel line `k` at roll Φ, given
/// `(sin Φ, cos Φ)` (taken once for every rim of a wheel line). In
/// the roll plane the rim is a rectangle `w` wide (`rim_width_m`) whose lower edge is the rim
/// radius below the wheel centre; the tire bottoms when that edge comes within the bottoming
/// offset of the road (MF-Tyre's `RIM_RADIUS + BOTTOM_OFFST`), so the edge lowered by the offset,
/// `d = wheel_radius − rim_radius − offset` above the tread centre upright, is what touches.
/// Tilted, its lowest point is the corner on the low side, `(σ w/2, d)` from the tread centre in
/// the body frame with `σ = −sign(sin Φ)` (both corners are equally low at Φ = 0: continuous).
/// A material point of the body, as a body corner is.
#[inline(always)]
fn rim_offset<R: Real>(p: &Params<R>, (s, c): (R, R), k: usize, i: usize) -> (R, R) {
    let bp = &p.body_points[k];
    let a = &p.axles[i];
    let sigma = R::select(s > R::zero(), -R::one(), R::one());
    let yb = bp.y_m + sigma * R::c(0.5) * a.rim_width_m;
    let zb = bp.z_m + a.wheel_radius_m - a.rim_radius_m - a.tire_bottom_offset_m;
    (yb * c - zb * s, yb * s + zb * c)
}

/// Position and velocity (y, z, vy, vz) of axle `i`'s bottoming point on wheel line `k`
/// ([`rim_offset`]).
#[inline(always)]
pub fn rim_point<R: Real>(p: &Params<R>, y: &[R; N_DYN], k: usize, i: usize) -> (R, R, R, R) {
    rim_point_at(p, y, (y[FB_PHI].sin(), y[FB_PHI].cos()), k, i)
}

/// [`rim_point`] at the roll's `(sin Φ, cos Φ)`.
#[inline(always)]
fn rim_point_at<R: Real>(
    p: &Params<R>,
    y: &[R; N_DYN],
    sc: (R, R),
    k: usize,
    i: usize,
) -> (R, R, R, R) {
    let (yk, zk) = rim_offset(p, sc, k, i);
    at_offset(y, yk, zk)
}

/// Bottoming force of axle `i`'s tires on one side, pressed `depth` past the bottoming point, N:
/// MF-Tyre's bottomed-tire spring, `n_t K_b δ` (`tire_bottom_stiffness_npm`), 0 for δ ≤ 0. Elastic
/// (MF-Tyre gives the bottomed tire no damping of its own; the tire's damping acts in parallel).
#[inline(always)]
pub fn rim_normal<R: Real>(p: &Params<R>, i: usize, depth: R) -> R {
    let a = &p.axles[i];
    R::select(
        depth > R::zero(),
        a.tires_per_side * a.tire_bottom_stiffness_npm * depth,
        R::zero(),
    )
}

/// The bottomed rims of wheel line `k` given the tires' normal force `fn_tire`. The wheel line
/// stays one rubber contact (the pinched tire lies between rim and road): its friction limit is
/// the tires' lateral capacity at the total normal force (tires + bottoming,
/// [`wheel_line_friction`]), shared by the tire point and each rim point in proportion to their
/// normal forces. Adds the rims' lateral and normal forces and roll moment about the CG to
/// `f = (ΣF_y, ΣF_z, M_x)` and returns the tire point's friction limit
/// (`wheel_line_friction(fn_tire)`, `f` untouched, when no rim bottoms).
#[inline]
fn rim_forces<R: Real>(
    p: &Params<R>,
    y: &[R; N_DYN],
    k: usize,
    fn_tire: R,
    f: (&mut R, &mut R, &mut R),
) -> R {
    let mut fn_rim = [R::zero(); crate::model::params::MAX_AXLES];
    let mut fn_rims = R::zero();
    // sin/cos of the roll, taken at the first rim (vehicles without rims take none).
    let mut sc = None;
    for i in 0..p.axle_count() {
        if has_rim(p, i) {
            let sc = *sc.get_or_insert_with(|| (y[FB_PHI].sin(), y[FB_PHI].cos()));
            let (_, pz, _, _) = rim_point_at(p, y, sc, k, i);
            fn_rim[i] = rim_normal(p, i, -pz);
            fn_rims = fn_rims + fn_rim[i];
        }
    }
    if fn_rims <= R::zero() {
        return wheel_line_friction(p, fn_tire);
    }
    let sc = sc.expect("a rim bottoms");
    let total = fn_tire + fn_rims;
    let per_n = wheel_line_friction(p, total) / total;
    let (fy, fz, mx) = f;
    for i in 0..p.axle_count() {
        if fn_rim[i] > R::zero() {
            let (py, pz, vy, _) = rim_point_at(p, y, sc, k, i);
            let ft = -per_n * fn_rim[i] * friction_correction(vy);
            *fy = *fy + ft;
            *fz = *fz + fn_rim[i];
            *mx = *mx + (py - y[FB_Y]) * fn_rim[i] - (pz - y[FB_Z]) * ft;
        }
    }
    per_n * fn_tire
}

/// Normal force of contact point `k` pressed `depth` into the road at penetration rate `rate`, N.
/// Body and roof / roll-cage corners: Lankarani–Nikravesh with the body's stiffness, exponent and
/// restitution. Wheel lines: the side's tires in parallel with their own vertical stiffness and
/// damping, `max(0, K δ + C δ̇)` for δ > 0 — the tire law of road contact ([`wheel_line_normal`]),
/// not the body's restitution (a tire is a lightly damped spring: e ≈ 0.96 for the jeep's, where
/// the body's e = 0.3 and the hysteresis `∝ 1/δ̇⁻` of a slowly closing contact made it plastic).
#[inline(always)]
fn contact_normal<R: Real>(p: &Params<R>, st: &State<R>, k: usize, depth: R, rate: R) -> R {
    if p.body_points[k].is_wheel > R::zero() {
        wheel_line_normal(p, depth, rate)
    } else {
        lankarani_nikravesh(
            p.body_contact_stiffness,
            p.body_contact_exponent,
            p.body_contact_restitution,
            depth,
            rate,
            st.contact_v0[k],
        )
    }
}

/// Normal force of a wheel line pressed `depth` (m) into the road at `rate` (m/s): the tires of
/// one side in parallel, `max(0, K δ + C δ̇)` with `K = Σ k_t n_t`, `C = Σ c_t n_t`; 0 for δ ≤ 0.
#[inline]
pub fn wheel_line_normal<R: Real>(p: &Params<R>, depth: R, rate: R) -> R {
    let (mut k_side, mut c_side) = (R::zero(), R::zero());
    for a in &p.axles[..p.axle_count()] {
        k_side = k_side + a.tire_vertical_stiffness_npm * a.tires_per_side;
        c_side = c_side + a.tire_vertical_damping_nspm * a.tires_per_side;
    }
    let f = (k_side * depth + c_side * rate).max(R::zero());
    R::select(depth > R::zero(), f, R::zero())
}

/// Friction force limit of a wheel line carrying `fn_`, N: the tires' lateral capacity
/// ([`lateral_capacity`]) with the load split by the axles' static shares —
/// the friction cone of the lifted phase's pivot, so the friction level is continuous at take-off
/// and landing.
#[inline]
pub fn wheel_line_friction<R: Real>(p: &Params<R>, fn_: R) -> R {
    let mut cap = R::zero();
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        cap = cap + lateral_capacity(p, a.tires_per_side, fn_ * axle_share(p, i), R::zero());
    }
    cap
}

/// Time derivatives of the free-body slots; returns the total lateral force / mass (m/s²).
#[inline]
pub fn derivs<R: Real>(p: &Params<R>, st: &State<R>, y: &[R; N_DYN], dy: &mut [R; N_DYN]) -> R {
    let m = p.total_mass_kg;
    let mut fy = R::zero();
    let mut fz = -m * p.gravity_mps2;
    let mut mx = R::zero();
    for k in 0..N_BODY_POINTS {
        if p.body_points[k].active <= R::zero() {
            continue;
        }
        let (py, pz, vy, vz) = point(p, y, k);
        let depth = -pz;
        let fn_ = contact_normal(p, st, k, depth, -vz);
        let limit = if p.body_points[k].is_wheel > R::zero() {
            rim_forces(p, y, k, fn_, (&mut fy, &mut fz, &mut mx))
        } else {
            p.body_contact_friction * fn_
        };
        let ft = -limit * friction_correction(vy);
        let mut f_y = ft;
        // Curb face: lateral contact for body points below the curb top (the wheels' curb points
        // are the per-axle ones of `curb_wheels`).
        if p.curb_active > R::zero()
            && pz < p.curb_height_m
            && p.body_points[k].is_wheel <= R::zero()
        {
            let j = p.curb_y_m.signum();
            let cd = j * (py - p.curb_y_m);
            let fc = lankarani_nikravesh(
                p.curb_stiffness,
                p.curb_exponent,
                p.curb_restitution,
                cd,
                j * vy,
                st.contact_v0[7],
            );
            f_y = f_y - j * fc;
        }
        let ry = py - y[FB_Y];
        let rz = pz - y[FB_Z];
        fy = fy + f_y;
        fz = fz + fn_;
        mx = mx + ry * fn_ - rz * f_y;
    }
    let (fc, mx_c) = curb_wheels(p, st, y);
    fy = fy + fc;
    mx = mx + mx_c;
    dy[X] = y[U];
    dy[PSI] = y[R];
    dy[FB_Y] = y[FB_VY];
    dy[FB_Z] = y[FB_VZ];
    dy[FB_PHI] = y[FB_W];
    dy[FB_VY] = fy / m;
    dy[FB_VZ] = fz / m;
    dy[FB_W] = mx / p.rigid_roll_inertia_kgm2;
    fy / m
}

/// The curb law of road contact and the lifted phase on the free body: per axle, the wheel point
/// at curb height above that axle's contact point of the curb-side wheel line, at
/// `p_wheel + e_i + x_i ψ − h_c sin a_i` with `a_i = Φ + φ_u,i + offset` (the angle road contact and
/// the lifted phase use), in contact while it is below the curb top. Returns (ΣF_c, roll moment
/// about the CG).
#[inline]
pub fn curb_wheels<R: Real>(p: &Params<R>, st: &State<R>, y: &[R; N_DYN]) -> (R, R) {
    let (fc, mx, _, _) = curb_wheel_points(p, st, y);
    (fc, mx)
}

/// The deepest curb penetration of the free body — its wheels' curb points and the body points
/// below the curb top — and its rate: the contact whose approach speed `contact_v0[7]` keeps, as
/// in road contact and the lifted phase (0 when nothing touches the curb).
pub fn curb_contact<R: Real>(p: &Params<R>, st: &State<R>, y: &[R; N_DYN]) -> (R, R) {
    let (_, _, mut depth, mut rate) = curb_wheel_points(p, st, y);
    if p.curb_active <= R::zero() {
        return (depth, rate);
    }
    let j = p.curb_y_m.signum();
    for k in 0..N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.active <= R::zero() || bp.is_wheel > R::zero() {
            continue;
        }
        let (py, pz, vy, _) = point(p, y, k);
        let cd = j * (py - p.curb_y_m);
        if pz < p.curb_height_m && cd > depth {
            depth = cd;
            rate = j * vy;
        }
    }
    (depth, rate)
}

/// [`curb_wheels`] with the deepest penetration of the wheels' curb points and its rate.
#[inline]
fn curb_wheel_points<R: Real>(p: &Params<R>, st: &State<R>, y: &[R; N_DYN]) -> (R, R, R, R) {
    let (mut fc, mut mx) = (R::zero(), R::zero());
    let (mut depth_max, mut rate) = (R::zero(), R::zero());
    if p.curb_active <= R::zero() {
        return (fc, mx, depth_max, rate);
    }
    let j = p.curb_y_m.signum();
    let mut k_wheel = N_BODY_POINTS;
    for k in 0..N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.is_wheel > R::zero() && bp.active > R::zero() && bp.y_m.signum() == j {
            k_wheel = k;
        }
    }
    if k_wheel == N_BODY_POINTS {
        return (fc, mx, depth_max, rate);
    }
    let (py, pz, vy, _) = tread_point(p, y, k_wheel);
    let hc = p.curb_height_m;
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let ang = y[FB_PHI] + y[phiu(i)] + st.fb_roll_offset();
        let (sn, cs) = (ang.sin(), ang.cos());
        let z_q = pz + hc * cs;
        if z_q >= hc {
            continue;
        }
        let y_q = py + contact_offset(p, y, j, i) + a.x_m * y[PSI] - hc * sn;
        let v_q = vy + a.x_m * y[R] - hc * cs * y[FB_W];
        let (depth, depth_d) = (j * (y_q - p.curb_y_m), j * v_q);
        let f = -j
            * lankarani_nikravesh(
                p.curb_stiffness,
                p.curb_exponent,
                p.curb_restitution,
                depth,
                depth_d,
                st.contact_v0[7],
            );
        if depth > depth_max {
            depth_max = depth;
            rate = depth_d;
        }
        fc = fc + f;
        mx = mx - (z_q - y[FB_Z]) * f;
    }
    (fc, mx, depth_max, rate)
}

/// Ambrósio's dynamic friction correction times the sign of the sliding speed.
#[inline(always)]
fn friction_correction<R: Real>(v: R) -> R {
    let av = v.abs();
    let (v0, v1) = (R::c(FRICTION_V0), R::c(FRICTION_V1));
    let cd = ((av - v0) / (v1 - v0)).max(R::zero()).min(R::one());
    cd * v.signum()
}

/// Body roll (rad) in the free body: the rigid-equivalent roll `Φ` plus the roll the frozen phase-1
/// configuration had beyond it at the switch (its sprung roll `φ` and the stored offset), so that
/// the roll measure is continuous with the lifted phase's and road contact's.
#[inline(always)]
pub fn body_roll<R: Real>(st: &State<R>, y: &[R; N_DYN]) -> R {
    y[FB_PHI] + y[PHI] + st.fb_roll_offset()
}

/// Whether any wheel line is pressed into the road; returns the side (+1 left, −1 right) of the
/// deeper one, or 0.
pub fn wheel_contact<R: Real>(p: &Params<R>, y: &[R; N_DYN]) -> R {
    let mut best = R::zero();
    let mut side = R::zero();
    for k in 0..N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.active <= R::zero() || bp.is_wheel <= R::zero() {
            continue;
        }
        let (_, pz, _, _) = point(p, y, k);
        if -pz > best {
            best = -pz;
            side = bp.y_m.signum();
        }
    }
    side
}

/// Records the approach speed of contacts that just closed and clears those that opened.
pub fn update_contacts<R: Real>(p: &Params<R>, st: &mut State<R>) {
    for k in 0..N_BODY_POINTS.min(7) {
        if p.body_points[k].active <= R::zero() {
            continue;
        }
        let (_, pz, _, vz) = point(p, &st.y, k);
        if pz < R::zero() {
            if st.contact_v0[k] == R::zero() {
                st.contact_v0[k] = (-vz).max(R::c(SLIP_SPEED_MIN * 0.02));
            }
        } else {
            st.contact_v0[k] = R::zero();
        }
    }
}
