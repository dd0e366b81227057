//! Phase 2, one side lifted (Eger & Kiencke 2000, eq. 11–24; `shared/notes/tipping-about-the-outer-contact.md`).
//!
//! The vehicle, its suspension locked as it was at lift-off, is one rigid body of mass `M` and roll
//! inertia `Θ` (about its CG `G`) that rotates about the outer tire contact line `P` on the road.
//! `α` is the angle of the line P→G from the vertical, positive when G is inboard of P, and
//! `r = |PG|`. With `s` the pivot side (+1: right wheels, positive roll), `F` the lateral force of
//! the outer tires at P, `N` the normal force at P and `a_P = v̇_P + u r` the lateral acceleration of
//! P in the turning frame, Newton–Euler in the roll plane gives (derivation in `docs/model.md` §3):
//!
//! ```text
//! y_G − y_P = s r sin α,   z_G = r cos α
//! M (a_P + ÿ_rel) = F,     M (g + z̈_G) = N,     Θ (−s α̈) = −(y_G − y_P) N + z_G F
//! ⇒ (Θ + M r² sin²α) α̈ = M g r sin α − M r² sin α cos α α̇² − r cos α · sF
//! ```
//!
//! With `F = 0` (frictionless road) this is Eger's eq. 18 and its first integral is the stability
//! boundary of eq. 24 ([`crate::model::boundary`]); with P held (`a_P = 0`) it becomes
//! `(Θ + M r²) α̈ = M g r sin α − M a_y r cos α`, the no-slip limit.

use crate::model::contact::{
    lankarani_nikravesh, lateral_capacity, tire_forces_and_rising, SLIP_SPEED_MIN,
};
use crate::model::lane::Lane;
use crate::model::maneuver;
use crate::model::params::{Params, MAX_AXLES};
use crate::model::state::slot::phiu;
use crate::model::state::slot::*;
use crate::model::state::State;
use crate::model::Real;

/// Outputs of one lifted-phase evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub struct LiftedAux<R> {
    /// Normal force at the pivot, N.
    pub normal: R,
    /// Lateral acceleration of the CG, m/s².
    pub ay: R,
    /// Per-axle loads of the pivot side, N.
    pub fz_axle: [R; crate::model::params::MAX_AXLES],
    /// Curb penetration, m.
    pub curb_depth: R,
    /// Curb penetration rate, m/s.
    pub curb_rate: R,
    /// 1 when the pivot sticks (hinge), 0 when it slides with the Magic-Formula force.
    pub stick: R,
    /// 1 when sliding has no consistent solution (Painlevé), else 0.
    pub painleve: R,
}

/// The loaded side's per-axle slip kinematics, which do not depend on the pivot load: taken once
/// per evaluation for the two or three loads [`outer_tires`] is called at.
#[derive(Clone, Copy)]
struct OuterKinematics<L> {
    /// Sine and cosine of the axle's steer angle.
    sd: [L; MAX_AXLES],
    cd: [L; MAX_AXLES],
    /// Longitudinal wheel-frame speed, m/s.
    vxw: [L; MAX_AXLES],
    /// Slip angle, rad.
    alpha: [L; MAX_AXLES],
    /// Camber of the loaded tires (the body's roll relative to the road), rad.
    gamma: [L; MAX_AXLES],
}

#[inline(always)]
fn outer_kinematics<L: Lane>(
    p: &Params<L>,
    sh: &LiftedShape,
    st: &State<L>,
    y: &[L; N_DYN],
    delta1: L,
) -> OuterKinematics<L> {
    let s = st.pivot_side;
    let j = -s; // the side that carries the load: right (j = −1) when s = +1
    let (u, vp, yaw) = (y[U], y[V], y[R]);
    let z = [L::zero(); MAX_AXLES];
    let mut k = OuterKinematics {
        sd: z,
        cd: z,
        vxw: z,
        alpha: z,
        gamma: z,
    };
    for i in 0..sh.n_axles {
        let a = &p.axles[i];
        let steer = if sh.steered[i] {
            maneuver::axle_steer(a.ackermann_ratio, delta1)
        } else {
            L::zero()
        };
        let (sd, cd) = (steer.sin(), steer.cos());
        let t = a.half_track_m;
        let vx = u - j * t * yaw;
        let vy = vp + a.x_m * yaw;
        let vxw = vx * cd + vy * sd;
        let vyw = -vx * sd + vy * cd;
        k.sd[i] = sd;
        k.cd[i] = cd;
        k.vxw[i] = vxw;
        k.alpha[i] = vyw.atan2(vxw.abs().max(L::c(SLIP_SPEED_MIN)));
        k.gamma[i] = y[phiu(i)] + s * (st.pivot_alpha_touch - y[ALPHA]);
    }
    k
}

/// Tire forces of the loaded side at pivot load `normal`: (ΣF_x, ΣF_y, M_z, capacity, adhesion),
/// with the per-axle loads written to `fz_axle`. `adhesion` is 1 when every tire's slip lies on the
/// rising branch of its Magic-Formula curve (|F_y| grows with |α|, before the peak: the contact
/// patch mostly adheres; [`crate::model::tire::lateral_rising`], read from the force's own
/// curve), else 0. The hinge's test reads the capacity and the adhesion at the hinge's load only:
/// with `HINGE` false (the other loads) both are left out and returned as 0 and 1.
#[inline(always)]
fn outer_tires<L: Lane, const HINGE: bool>(
    p: &Params<L>,
    sh: &LiftedShape,
    st: &State<L>,
    kin: &OuterKinematics<L>,
    fdrive: L,
    normal: L,
    fz_axle: &mut [L; MAX_AXLES],
) -> (L, L, L, L, L) {
    let j = -st.pivot_side; // the side that carries the load
    let nn = normal.max(L::zero());
    let (mut fx_sum, mut fy_sum, mut mz, mut cap) = (L::zero(), L::zero(), L::zero(), L::zero());
    let mut adhesion = L::one();
    for i in 0..sh.n_axles {
        let a = &p.axles[i];
        let fz = nn * axle_share(p, i);
        fz_axle[i] = fz;
        let (sd, cd) = (kin.sd[i], kin.cd[i]);
        let t = a.half_track_m;
        let roll_res = p.rolling_resistance * fz * kin.vxw[i].signum();
        let fxw_cmd = L::c(0.5) * a.drive_share * fdrive - roll_res;
        let (fxw, fyw, rising) = tire_forces_and_rising::<L, HINGE>(
            p,
            j,
            a.tires_per_side,
            fz,
            kin.alpha[i],
            kin.gamma[i],
            fxw_cmd,
        );
        if HINGE {
            cap = cap + lateral_capacity(p, a.tires_per_side, fz, fxw_cmd);
            adhesion = L::select(rising, adhesion, L::zero());
        }
        let fx = fxw * cd - fyw * sd;
        let fy = fxw * sd + fyw * cd;
        fx_sum = fx_sum + fx;
        fy_sum = fy_sum + fy;
        mz = mz + a.x_m * fy - j * t * fx;
    }
    (fx_sum, fy_sum, mz, cap, adhesion)
}

/// Axle `i`'s share of the static weight (the lifted phase's load split).
#[inline(always)]
pub fn axle_share<L: Lane>(p: &Params<L>, i: usize) -> L {
    let a = &p.axles[i];
    (a.static_tire_load_left_n + a.static_tire_load_right_n) / p.total_weight_n
}

/// What [`equations`] branches on that every lane of a lane group shares (for one vehicle, its
/// own): the axle count and which axles are steered (`contact::Shape`'s fields of the same names).
#[derive(Clone, Copy, Debug)]
pub struct LiftedShape {
    pub n_axles: usize,
    pub steered: [bool; MAX_AXLES],
}

impl LiftedShape {
    #[inline(always)]
    pub fn of<R: Real>(p: &Params<R>) -> LiftedShape {
        let n_axles = p.axle_count();
        let mut steered = [false; MAX_AXLES];
        for i in 0..n_axles {
            steered[i] = p.axles[i].ackermann_ratio != R::zero();
        }
        LiftedShape { n_axles, steered }
    }
}

impl From<&crate::model::contact::Shape> for LiftedShape {
    fn from(sh: &crate::model::contact::Shape) -> LiftedShape {
        LiftedShape {
            n_axles: sh.n_axles,
            steered: sh.steered,
        }
    }
}

/// The curb's terms in the lifted equations ([`curb`]): ΣF_c, Σ h_c cos a_i F_c,i (the α
/// equation's moment arm), Σ x_i F_c,i.
#[derive(Clone, Copy, Debug)]
pub struct CurbTerms<L> {
    pub fc: L,
    pub hc_fc: L,
    pub mz: L,
}

/// Time derivatives of the lifted-phase slots.
///
/// Two modes (`docs/model.md` §3.3–3.5), chosen from the state alone. The pivot **slides** with the
/// Magic-Formula force at its slip, N from (3.3)+(3.5). It **sticks** (a hinge, `v̇_P = 0`, eq. 3.9)
/// when (a) the tires adhere (their slip on the rising branch of the curve), (b) the sliding
/// force would push the pivot in the tipping direction beyond the force that holds it, and (c) that
/// holding force lies strictly inside the tires' friction cone at the hinge's normal force — so a
/// force beyond the hinge's, which feeds its own normal force (`N = N₀ + c·sF`, c > 0) towards
/// Painlevé's inconsistency, is never applied and `N ≤ N_hinge ≤ M (g + |u r|/2)`. Where sliding
/// has no consistent solution at all (`1 − c·F/N ≤ 0`, Painlevé), the hinge is taken (the
/// tangential impact of the rigid limit ends in sticking). No denominator is floored. The
/// [`equations`] of one vehicle, with its curb.
#[inline]
pub fn derivs<R: Real>(
    p: &Params<R>,
    st: &State<R>,
    y: &[R; N_DYN],
    delta1: R,
    curb_v0: R,
    dy: &mut [R; N_DYN],
    aux: &mut LiftedAux<R>,
) {
    // Curb on the pivot side: one Lankarani–Nikravesh contact per axle at the wheel point at curb
    // height, with yaw — the points of road contact moved by the rigid rotation (`curb`).
    let (fc, hc_fc, mz_c, curb_depth, curb_rate) = curb(p, st, y, curb_v0);
    if curb_depth > R::zero() {
        aux.curb_rate = curb_rate;
    }
    let cb = CurbTerms {
        fc,
        hc_fc,
        mz: mz_c,
    };
    equations(p, &LiftedShape::of(p), st, y, delta1, cb, dy, aux);
    aux.curb_depth = curb_depth;
}

/// The lifted-phase equations, written once: evaluated in `f64` (the reference), in `f32` and in
/// sixteen `f32` lanes in lockstep (`model::lifted_lanes`), where the choice between sticking and
/// sliding is a [`Lane::select`] per lane (the loads the lanes need, evaluated where any lane
/// needs them). Writes the lifted-phase slots of `dy` (no other) and `normal`, `ay`, `fz_axle`
/// (its axles), `stick`, `painleve` of `aux`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn equations<L: Lane>(
    p: &Params<L>,
    sh: &LiftedShape,
    st: &State<L>,
    y: &[L; N_DYN],
    delta1: L,
    cb: CurbTerms<L>,
    dy: &mut [L; N_DYN],
    aux: &mut LiftedAux<L>,
) {
    let z = L::zero();
    let g = p.gravity_mps2;
    let m = p.total_mass_kg;
    let s = st.pivot_side;
    let rr = st.pivot_radius_m;
    let theta = st.pivot_inertia;
    let (u, vp, yaw) = (y[U], y[V], y[R]);
    let (al, ald) = (y[ALPHA], y[ALPHA_D]);
    let (sa, ca) = (al.sin(), al.cos());
    let (fdrive, pid_i, pid_f) = maneuver::pid(p, u, y[PID_I], y[PID_F]);
    let (fc, hc_fc) = (cb.fc, cb.hc_fc);
    let fcs = s * fc;
    let om2 = ald * ald;

    // Hinge: a_P = u r (P keeps its lateral speed in the turning frame), eq. (3.9).
    let a_p = u * yaw;
    let add_h = (m * g * rr * sa - s * m * a_p * rr * ca + s * hc_fc) / (theta + m * rr * rr);
    let n_h = m * (g - rr * sa * add_h - rr * ca * om2);
    let f_h = m * (a_p + s * (rr * ca * add_h - rr * sa * om2)) - fc;
    let kin = outer_kinematics(p, sh, st, y, delta1);
    let mut fz_h = [z; MAX_AXLES];
    let (fx_h, fy_h, mz_h, cap_h, adh_h) =
        outer_tires::<L, true>(p, sh, st, &kin, fdrive, n_h, &mut fz_h);

    // Slide: F = Magic-Formula force, N from (3.3)+(3.5) with F linear in N to first order
    // (F = k N at the hinge's load), then the tires once more at that load.
    let den = theta + m * rr * rr * sa * sa;
    let a0 = m * g * rr * sa - m * rr * rr * sa * ca * om2 - rr * ca * fcs + s * hc_fc;
    let b = m * (g - rr * ca * om2);
    let n_ref = n_h.max(m * g * L::c(1e-3));
    // The force at a reference load where the hinge carries none (`!(n_h > 0)`: NaN too).
    let at_ref = !n_h.gt(z);
    let mut fy0 = fy_h;
    if L::any(at_ref) {
        let mut fz_r = [z; MAX_AXLES];
        let fy_r = outer_tires::<L, false>(p, sh, st, &kin, fdrive, n_ref, &mut fz_r).1;
        fy0 = L::select(at_ref, fy_r, fy_h);
    }
    let lin = L::one() - m * rr * rr * sa * ca * (s * fy0 / n_ref) / den;
    let consistent = lin.gt(z);
    // Sliding, where it has a consistent solution.
    let (mut fx1, mut fy1, mut mz1) = (z, z, z);
    let mut fz_s = [z; MAX_AXLES];
    let mut stick = !consistent;
    if L::any(consistent) {
        let n_s = (b - m * rr * sa * a0 / den) / lin;
        (fx1, fy1, mz1, _, _) = outer_tires::<L, false>(p, sh, st, &kin, fdrive, n_s, &mut fz_s);
        // The hinge holds the pivot instead when the tires adhere (rising branch), their force
        // would push the pivot in the tipping direction beyond the holding force, and that
        // force lies inside the friction cone.
        let holds = n_h.gt(z) & adh_h.gt(z) & (s * fy1).gt(s * f_h) & f_h.abs().lt(cap_h);
        stick = stick | holds;
    }
    let alpha_dd_s = (a0 - rr * ca * s * fy1) / den;
    let normal_s = b - m * rr * sa * alpha_dd_s;
    // Sticking: the hinge force replaces the Magic-Formula sum; the difference is spread over
    // the axles by their load share (yaw moment of the correction about the reference station).
    let df = f_h - fy_h;
    let mut mz_st = mz_h;
    for i in 0..sh.n_axles {
        mz_st = mz_st + p.axles[i].x_m * axle_share(p, i) * df;
    }
    let fx_sum = L::select(stick, fx_h, fx1);
    let fy_sum = L::select(stick, f_h, fy1);
    let mz = L::select(stick, mz_st, mz1);
    let alpha_dd = L::select(stick, add_h, alpha_dd_s);
    let normal = L::select(stick, n_h, normal_s);
    for i in 0..sh.n_axles {
        aux.fz_axle[i] = L::select(stick, n_h.max(z) * axle_share(p, i), fz_s[i]);
    }
    let yrel_dd = s * (rr * ca * alpha_dd - rr * sa * om2);
    dy[X] = u;
    dy[Y] = vp;
    dy[PSI] = yaw;
    dy[U] = fx_sum / m + vp * yaw;
    dy[V] = L::select(stick, z, (fy_sum + fc) / m - u * yaw - yrel_dd);
    dy[R] = (mz + cb.mz) / p.yaw_inertia_kgm2;
    dy[ALPHA] = ald;
    dy[ALPHA_D] = alpha_dd;
    dy[PID_I] = pid_i;
    dy[PID_F] = pid_f;
    aux.normal = normal;
    aux.ay = (fy_sum + fc) / m;
    aux.stick = L::select(stick, L::one(), z);
    aux.painleve = L::select(consistent, z, L::one());
}

/// Lateral offset of axle `i`'s contact point of side `j` from the pivot (their load-weighted mean)
/// in the frozen phase-1 configuration, m.
#[inline]
pub fn contact_offset<R: Real>(p: &Params<R>, y: &[R; N_DYN], j: R, i: usize) -> R {
    let point = |k: usize| {
        let a = &p.axles[k];
        let phu = y[phiu(k)];
        j * a.half_track_m * phu.cos() + a.roll_centre_height_m * phu.sin()
    };
    let mut mean = R::zero();
    for k in 0..p.axle_count() {
        mean = mean + axle_share(p, k) * point(k);
    }
    point(i) - mean
}

/// The curb law of the lifted phase: per axle, the wheel point at curb height `h_c` above that
/// axle's contact point, rotated with the body (`a_i = φ_u,i + s (α_td − α)`, the angle whose sine
/// road contact uses), at `y_P + e_i + x_i ψ − h_c sin a_i`. Returns (ΣF_c, Σ h_c cos a_i F_c,i
/// (the moment arm of the α equation), Σ x_i F_c,i, deepest depth, its rate).
#[inline]
pub fn curb<R: Real>(p: &Params<R>, st: &State<R>, y: &[R; N_DYN], curb_v0: R) -> (R, R, R, R, R) {
    let s = st.pivot_side;
    let j = -s;
    let (mut fc, mut hc_fc, mut mz, mut depth_max, mut rate) =
        (R::zero(), R::zero(), R::zero(), R::zero(), R::zero());
    if p.curb_active <= R::zero() || p.curb_y_m.signum() != j {
        return (fc, hc_fc, mz, depth_max, rate);
    }
    let hc = p.curb_height_m;
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let ang = y[phiu(i)] + s * (st.pivot_alpha_touch - y[ALPHA]);
        let (sn, cs) = (ang.sin(), ang.cos());
        let y_q = y[Y] + contact_offset(p, y, j, i) + a.x_m * y[PSI] - hc * sn;
        let v_q = y[V] + a.x_m * y[R] + s * hc * cs * y[ALPHA_D];
        let depth = j * (y_q - p.curb_y_m);
        let depth_d = j * v_q;
        let f = -j
            * lankarani_nikravesh(
                p.curb_stiffness,
                p.curb_exponent,
                p.curb_restitution,
                depth,
                depth_d,
                curb_v0,
            );
        if depth > depth_max {
            depth_max = depth;
            rate = depth_d;
        }
        fc = fc + f;
        hc_fc = hc_fc + hc * cs * f;
        mz = mz + a.x_m * f;
    }
    (fc, hc_fc, mz, depth_max, rate)
}

/// Painlevé's inconsistency resolved as in the rigid limit: a tangential impact at P that sticks the
/// pivot (`docs/model.md` (1.4c)): the angular momentum about the contact point is kept,
/// `(Θ + M r²) ω' = (Θ + M r²) ω − M r cos α · V_P`, and `V_P' = 0`.
pub fn sticking_impact<R: Real>(p: &Params<R>, st: &mut State<R>) {
    let s = st.pivot_side;
    let (m, r, th) = (p.total_mass_kg, st.pivot_radius_m, st.pivot_inertia);
    let omega = -s * st.y[ALPHA_D];
    let omega2 = omega - m * r * st.y[ALPHA].cos() * st.y[V] / (th + m * r * r);
    st.y[ALPHA_D] = -s * omega2;
    st.y[V] = R::zero();
}

/// Body roll angle (rad) in the lifted phase: roll at lift-off plus the rigid rotation since.
#[inline(always)]
pub fn body_roll<L: Lane>(st: &State<L>, y: &[L; N_DYN]) -> L {
    st.pivot_body_roll0 + st.pivot_side * (st.pivot_alpha0 - y[ALPHA])
}

/// Roll rate (rad/s, positive right side down) in the lifted phase.
#[inline(always)]
pub fn roll_rate<R: Real>(st: &State<R>, y: &[R; N_DYN]) -> R {
    -st.pivot_side * y[ALPHA_D]
}
