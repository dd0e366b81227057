//! Phase 1, road contact: the multibody yaw–roll–heave–pitch model with per-axle unsprung bodies on
//! compliant unilateral tires (derivation in `docs/model.md` §2).
//!
//! Generalized coordinates (in the frame that moves forward at `u` and yaws at `r`): the lateral
//! position `Y` of the lateral-link line shared by all bodies; the sprung body's roll `φ` about its
//! roll axis, heave `z_s` of the roll-axis point and pitch `θ`; each axle's heave `z_u` and roll
//! `φ_u` about its roll centre. A body whose CG sits at arm `e` and angle `ψ = φ + φ0` above its link
//! point has CG `y = Y − e·sin ψ`, `z = z + e·cos ψ`; Lagrange's equations then give, per body,
//!
//! ```text
//! (I + m e²) φ̈ − m e cos ψ · a − m e sin ψ · z̈ = Q_φ + m g e sin ψ
//! m z̈ − m e sin ψ · φ̈ − m e cos ψ · φ̇² = Q_z − m g
//! Σ m (a − e cos ψ · φ̈ + e sin ψ · φ̇²) = Q_Y          (a = v̇ + u r)
//! ```
//!
//! solved exactly each evaluation by eliminating each body's (φ̈, z̈) in terms of `a` (a 2×2 block
//! per body, then one scalar equation for `a`). Suspension, anti-roll bar, tire and curb forces enter
//! as generalized forces from their virtual work, so with damping and friction off the total energy
//! ([`energy`]) is conserved.

use crate::model::lane;
use crate::model::maneuver;
use crate::model::params::{AxleParams, Params, MAX_AXLES};
use crate::model::road::interp_periodic;
use crate::model::state::slot::*;
use crate::model::suspension;
use crate::model::tire;
use crate::model::Real;

/// The road under one run: left and right track profiles (empty: flat) with their spacing.
#[derive(Clone, Copy, Debug)]
pub struct RoadView<'a, R> {
    pub left: &'a [R],
    pub right: &'a [R],
    pub dx: R,
}

impl<'a, R: Real> RoadView<'a, R> {
    /// A flat road.
    pub fn flat() -> Self {
        RoadView {
            left: &[],
            right: &[],
            dx: R::one(),
        }
    }
    /// Height and slope of the track of side `j` (+1 left, −1 right) at path position `x`.
    #[inline(always)]
    pub fn sample(&self, left: bool, x: R) -> (R, R) {
        let buf = if left { self.left } else { self.right };
        interp_periodic(buf, self.dx, x)
    }
}

/// The road under a vehicle (or under the vehicles of a lane group): track heights and slopes.
pub trait RoadLookup<L> {
    /// Height and slope of the left (`left`) or right track at path position `x`, per lane.
    fn height_slope(&self, left: bool, x: L) -> (L, L);
}

impl<R: Real> RoadLookup<R> for RoadView<'_, R> {
    #[inline(always)]
    fn height_slope(&self, left: bool, x: R) -> (R, R) {
        self.sample(left, x)
    }
}

/// What [`equations`] branches on that every lane of a lane group shares: the loop bounds and the
/// branches on parameters (for one scalar vehicle, its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shape {
    pub n_axles: usize,
    /// Fishhook reversal logic on (the step's, not the derivatives').
    pub fishhook: bool,
    /// Gas spring per axle ([`suspension::is_gas`]).
    pub gas: [bool; MAX_AXLES],
    /// Axle steered by Ackermann geometry (`ackermann_ratio ≠ 0`).
    pub steered: [bool; MAX_AXLES],
    /// A road profile (not flat).
    pub road: bool,
    /// A curb (`curb_active > 0`).
    pub curb: bool,
}

impl Shape {
    /// The shape of one vehicle on a road (`road`: not flat).
    pub fn of<R: Real>(p: &Params<R>, road: bool) -> Shape {
        let n = p.axle_count();
        let mut gas = [false; MAX_AXLES];
        let mut steered = [false; MAX_AXLES];
        for i in 0..n {
            gas[i] = suspension::is_gas(&p.axles[i]);
            steered[i] = p.axles[i].ackermann_ratio != R::zero();
        }
        Shape {
            n_axles: n,
            fishhook: p.maneuver_kind.f64() as u32 == crate::model::params::maneuver_kind::FISHHOOK,
            gas,
            steered,
            road,
            curb: p.curb_active.f64() > 0.0,
        }
    }
}

/// Quantities computed alongside the derivatives (for outcomes, traces and phase switching).
#[derive(Clone, Copy, Debug, Default)]
pub struct Aux<R> {
    /// Vertical load of each axle side, N: `[left0, right0, left1, right1, …]`.
    pub fz: [R; 2 * MAX_AXLES],
    /// Lateral acceleration of the total CG (total lateral force / total mass), m/s².
    pub ay: R,
    /// Load transfer ratio (ΣFz_right − ΣFz_left)/ΣFz.
    pub ltr: R,
    /// Curb penetration (positive when in contact), m.
    pub curb_depth: R,
    /// Penetration rate of the deepest curb contact, m/s.
    pub curb_rate: R,
    /// Total lateral curb force, N.
    pub curb_force: R,
    /// `(sin, cos)` of the sprung body's arm angle `φ + sprung_arm_angle_rad` and of each axle's
    /// roll angle `φ_u` in the state evaluated: the boundary margin of that state reuses them
    /// (`model::contact_lanes`).
    pub sc_body: (R, R),
    pub sc_axle: [(R, R); MAX_AXLES],
}

/// Smallest forward speed used in slip angles, m/s (slip stays finite at standstill).
pub const SLIP_SPEED_MIN: f64 = 0.5;

/// Lateral tire force in the wheel frame of one lumped axle side with the drive force `fx_w`
/// limited by the friction ellipse. Returns (Fx_w, Fy_w).
///
/// The coefficient set describes a left-hand tire (`TYRESIDE = LEFT`); right-hand tires are its
/// mirror image, `Fy_R(α, γ) = −Fy_L(−α, −γ)`, so ply-steer and conicity offsets cancel across the
/// axle as they do on a car (`left = j > 0`).
#[inline(always)]
pub fn tire_forces<L: lane::Lane>(
    p: &Params<L>,
    j: L,
    n_t: L,
    fz: L,
    alpha: L,
    gamma: L,
    fx_w: L,
) -> (L, L) {
    let (fx, fy, _) = tire_forces_and_rising::<L, false>(p, j, n_t, fz, alpha, gamma, fx_w);
    (fx, fy)
}

/// [`tire_forces`] and, with `RISING`, whether one tire's slip lies on the rising branch of its
/// side-slip curve at this load (`tire::lateral_rising` at `(fz / n_t, j·α, j·γ)`, the road's
/// friction) — read from the force's own evaluation of the curve (the lifted pivot's adhesion
/// test). Without `RISING` the mask is every lane's `true` and costs nothing.
#[inline(always)]
pub fn tire_forces_and_rising<L: lane::Lane, const RISING: bool>(
    p: &Params<L>,
    j: L,
    n_t: L,
    fz: L,
    alpha: L,
    gamma: L,
    fx_w: L,
) -> (L, L, L::Mask) {
    let z = L::zero();
    let unloaded = fz.le(z);
    let fz1 = fz / n_t;
    let mu = p.road_friction_scale;
    // The shortcuts are for one vehicle (the lifted phase has unloaded tires): in lanes they would
    // split the lane loop for a case that almost never holds for all the lanes.
    if L::LANES == 1 && L::all(unloaded) {
        let rising = if RISING {
            tire::lateral_force_pure_rising(&p.tire, fz1, j * alpha, j * gamma, mu).1
        } else {
            L::mask(true)
        };
        return (z, z, rising);
    }
    let (fy1, rising) = tire::lateral_force_pure_rising(&p.tire, fz1, j * alpha, j * gamma, mu);
    let rising = if RISING { rising } else { L::mask(true) };
    let fy = j * n_t * fy1;
    let fx_max = n_t * longitudinal_peak(&p.tire, fz1, mu);
    let no_peak = fx_max.le(z);
    if L::LANES == 1 && L::all(no_peak) {
        return (z, L::select(unloaded, z, fy * z), rising);
    }
    let fx = fx_w.max(-fx_max).min(fx_max);
    let ratio = fx / fx_max;
    let scale = (-ratio).madd(ratio, L::one()).max(z).sqrt();
    (
        L::select(unloaded | no_peak, z, fx),
        L::select(unloaded, z, L::select(no_peak, fy * z, fy * scale)),
        rising,
    )
}

/// Lateral friction capacity of one lumped axle side, N: `n_t` tires at the Magic-Formula peak
/// `|D_y| = |μ_y|·F_z` at zero camber (the load limited to FZMAX as the force's is) (PAC2002 `lateral_curve`: `μ_y = (PDY1 + PDY2·dfz)·LMUY·scale`),
/// reduced by the friction ellipse of the commanded drive force as in [`tire_forces`]. This is the
/// friction cone of the lifted phase's pivot and the wheel-line friction of the free body: the
/// friction level of the road, which the rigid tilt of a lifted or airborne body does not raise.
#[inline(always)]
pub fn lateral_capacity<L: lane::Lane>(p: &Params<L>, n_t: L, fz: L, fx_w: L) -> L {
    let z = L::zero();
    let unloaded = fz.le(z);
    // One vehicle returns early (as the lifted phase's unloaded tires allow); lanes select.
    if L::LANES == 1 && L::all(unloaded) {
        return z;
    }
    let c = &p.tire;
    let (fz1, _, _, _) = tire::limit_inputs(c, fz / n_t, z, z, z);
    let fz0 = c.fnomin * c.lfzo;
    let dfz = (fz1 - fz0) / fz0;
    let mu = p.road_friction_scale;
    let dy = ((c.pdy1 + c.pdy2 * dfz) * c.lmuy * mu * fz1).abs();
    let fx_max = n_t * longitudinal_peak(c, fz1, mu);
    let no_peak = fx_max.le(z);
    if L::LANES == 1 && L::all(no_peak) {
        return z;
    }
    let ratio = fx_w.max(-fx_max).min(fx_max) / fx_max;
    let cap = n_t * dy * (L::one() - ratio * ratio).max(z).sqrt();
    L::select(unloaded | no_peak, z, cap)
}

/// Peak longitudinal force `Dx = μx·Fz` of one tire (PAC2002, γ = 0), N: the friction-ellipse axis,
/// at the load limited to the file's `FZMAX` as every Magic Formula input is
/// ([`tire::limit_inputs`]).
#[inline(always)]
fn longitudinal_peak<L: lane::Lane>(c: &tire::TireCoeffs<L>, fz: L, mu: L) -> L {
    let (fz, _, _, _) = tire::limit_inputs(c, fz, L::zero(), L::zero(), L::zero());
    let fz0 = c.fnomin * c.lfzo;
    let dfz = (fz - fz0) / fz0;
    (c.pdx2.madd(dfz, c.pdx1) * c.lmux * mu * fz).abs()
}

/// Deflection of the tires of axle `i`, side `left`, m (positive: pressed into the road): the free
/// radius less the wheel centre's height above the road, as in [`derivs`].
pub fn tire_deflection<R: Real>(
    p: &Params<R>,
    y: &[R; N_DYN],
    road: &RoadView<R>,
    i: usize,
    left: bool,
) -> R {
    let a = &p.axles[i];
    let j = if left { R::one() } else { -R::one() };
    let (z_u, phu) = (y[zu(i)], y[phiu(i)]);
    let (su, cu) = (phu.sin(), phu.cos());
    let z_wc = a.roll_centre_height_m + z_u + j * a.half_track_m * su + a.unsprung_arm_m * cu;
    let (h, _) = road.sample(left, y[X] + a.x_m);
    let static_load = if left {
        a.static_tire_load_left_n
    } else {
        a.static_tire_load_right_n
    };
    let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
    let free_radius = a.wheel_radius_m + static_load / k;
    free_radius - (z_wc - h)
}

/// Lankarani–Nikravesh contact force `K δ^n (1 + 3(1 − e²)/4 · δ̇/δ̇⁻)`, clipped at zero.
#[inline(always)]
pub fn lankarani_nikravesh<L: lane::Lane>(
    k: L,
    n: L,
    e: L,
    depth: L,
    depth_rate: L,
    v_impact: L,
) -> L {
    let open = depth.le(L::zero());
    if L::all(open) {
        return L::zero();
    }
    // The approach speed stored when the contact closed; in the step it closes, the current one.
    let v0 = L::select(v_impact.gt(L::zero()), v_impact, depth_rate.abs()).max(L::c(1e-2));
    let f = k * depth.powf(n) * (L::one() + L::c(0.75) * (L::one() - e * e) * depth_rate / v0);
    L::select(open, L::zero(), f.max(L::zero()))
}

/// Time derivatives of the phase-1 slots. `delta1` is the first-axle road-wheel angle, `curb_v0`
/// the curb impact velocity stored at first contact. The [`equations`] of one vehicle.
#[inline]
pub fn derivs<R: Real>(
    p: &Params<R>,
    y: &[R; N_DYN],
    delta1: R,
    road: &RoadView<R>,
    curb_v0: R,
    dy: &mut [R; N_DYN],
    aux: &mut Aux<R>,
) {
    let sh = Shape::of(p, !road.left.is_empty());
    equations(p, &sh, y, delta1, road, curb_v0, dy, aux);
}

/// The phase-1 equations, written once: evaluated in `f64` (the reference), in `f32` (the GPU's
/// twin) and in sixteen `f32` lanes in lockstep (`model::contact_lanes`, `backend::cpu_simd`), where
/// a branch on a vehicle's state is a [`lane::Lane::select`] and the branches on its parameters
/// come from the [`Shape`] its lane group shares. Writes every phase-1 slot of `dy` and every field
/// of `aux` for its axles (neither is read).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn equations<L: lane::Lane, Q: RoadLookup<L>>(
    p: &Params<L>,
    sh: &Shape,
    y: &[L; N_DYN],
    delta1: L,
    road: &Q,
    curb_v0: L,
    dy: &mut [L; N_DYN],
    aux: &mut Aux<L>,
) {
    let z = L::zero();
    let g = p.gravity_mps2;
    let (u, v, r) = (y[U], y[V], y[R]);
    let (phi, phid) = (y[PHI], y[PHI_D]);
    let (zs, zsd, th, thd) = (y[ZS], y[ZS_D], y[TH], y[TH_D]);
    let (fdrive, pid_i, pid_f) = maneuver::pid(p, u, y[PID_I], y[PID_F]);

    let (sphi, cphi) = phi.sin_cos();
    let mut q_y = z;
    let mut fx_sum = z;
    let mut mz = z;
    let mut q_phis = z;
    let mut q_zs = z;
    let mut q_th = z;
    let mut fz_left = z;
    let mut fz_right = z;

    // Block-elimination accumulators of the lateral and yaw equations: each body j has lateral
    // acceleration a_j = a + x_j ṙ and m_j ÿ_j = μ_j a_j + κ_j once its (φ̈, z̈) are eliminated.
    let mut mu_sum = z; // Σ μ_j
    let mut mux_sum = z; // Σ μ_j x_j
    let mut mux2_sum = z; // Σ μ_j x_j²
    let mut kap_sum = z; // Σ κ_j
    let mut kapx_sum = z; // Σ κ_j x_j

    let n = sh.n_axles;
    let curb_side = p.curb_y_m.signum();
    let mut curb_depth = z;
    aux.curb_rate = z;
    aux.curb_force = z;
    // Each axle's (sin φ_u, cos φ_u), kept for the second pass below (the same values).
    let mut sc_u = [(z, z); MAX_AXLES];
    for i in 0..n {
        let a: &AxleParams<L> = &p.axles[i];
        let (z_u, zud, phu, phud) = (y[zu(i)], y[zu_d(i)], y[phiu(i)], y[phiu_d(i)]);
        let (su, cu) = phu.sin_cos();
        sc_u[i] = (su, cu);
        let mut q_zu = z;
        let mut q_phu = z;
        let b = a.spring_half_spacing_m;
        let t = a.half_track_m;
        let eu = a.unsprung_arm_m;
        let hrc = a.roll_centre_height_m;
        let n_t = a.tires_per_side;
        // An axle that is not steered: (sin 0, cos 0) = (0, 1) exactly, as every sin_cos gives.
        let (sd, cd) = if sh.steered[i] {
            maneuver::axle_steer(a.ackermann_ratio, delta1).sin_cos()
        } else {
            (z, L::one())
        };
        // The two sides written out, `left` and `j = ±1` constants in each: the compiler folds
        // them (`x·(±1)` is exact, so the same bits), where a loop over the sides kept their
        // selects and its loop-carried values in registers (a seventh of the lane loop's
        // instructions, docs/performance.md).
        macro_rules! side {
            ($side:expr) => {{
                let side: usize = $side;
                let left = side == 0;
                let j = if left { L::one() } else { -L::one() };
                // Suspension.
                // `Lane::madd`: fused in lanes, the reference's `a·b + c` in a scalar.
                let jb = j * b;
                let top = jb.madd(sphi, (-a.x_m).madd(th, zs));
                let top_d = (jb * cphi).madd(phid, (-a.x_m).madd(thd, zsd));
                let bot = jb.madd(su, z_u);
                let bot_d = (jb * cu).madd(phud, zud);
                let (f0, gx0) = if left {
                    (a.static_spring_left_n, a.gas_static_x_left_m)
                } else {
                    (a.static_spring_right_n, a.gas_static_x_right_m)
                };
                let fs = suspension::force_of_kind(a, sh.gas[i], bot - top, bot_d - top_d, f0, gx0);
                q_zs = q_zs + fs;
                q_th = (-a.x_m).madd(fs, q_th);
                let fjb = fs * j * b;
                q_phis = fjb.madd(cphi, q_phis);
                q_zu = q_zu - fs;
                q_phu = (-fjb).madd(cu, q_phu);

                // Tire vertical force: wheel centre height vs road, unilateral.
                let jt = j * t;
                let lever_z = jt.madd(cu, -(eu * su)); // ∂z_wc/∂φ_u (= lateral offset of the wheel centre)
                let z_wc = eu.madd(cu, jt.madd(su, hrc + z_u));
                let (h, slope) = if sh.road {
                    road.height_slope(left, y[X] + a.x_m)
                } else {
                    (z, z)
                };
                let static_load = if left {
                    a.static_tire_load_left_n
                } else {
                    a.static_tire_load_right_n
                };
                let k = a.tire_vertical_stiffness_npm * n_t;
                let c = a.tire_vertical_damping_nspm * n_t;
                let free_radius = a.wheel_radius_m + static_load / k;
                let defl = free_radius - (z_wc - h);
                let defl_d = slope.madd(u, -lever_z.madd(phud, zud));
                let fz = k.madd(defl, c * defl_d).max(z);
                q_zu = q_zu + fz;
                q_phu = fz.madd(lever_z, q_phu);
                aux.fz[2 * i + side] = fz;
                if left {
                    fz_left = fz_left + fz;
                } else {
                    fz_right = fz_right + fz;
                }

                // Tire horizontal forces at the contact material point (j t, −h_rc) from the roll centre.
                let lever_y = hrc.madd(cu, -(jt * su)); // ∂y_contact/∂φ_u
                let vx = (-jt).madd(r, u);
                let vy = lever_y.madd(phud, a.x_m.madd(r, v));
                let vxw = vx.madd(cd, vy * sd);
                let vyw = vy.madd(cd, -vx * sd);
                let alpha = vyw.atan2(vxw.abs().max(L::c(SLIP_SPEED_MIN)));
                let roll_res = p.rolling_resistance * fz * vxw.signum();
                let fxw_cmd = (L::c(0.5) * a.drive_share).madd(fdrive, -roll_res);
                let (fxw, fyw) = tire_forces(p, j, n_t, fz, alpha, phu, fxw_cmd);
                let fx = fxw.madd(cd, -(fyw * sd));
                let fy = fxw.madd(sd, fyw * cd);
                fx_sum = fx_sum + fx;
                q_y = q_y + fy;
                mz = (-jt).madd(fx, a.x_m.madd(fy, mz));
                q_phu = fy.madd(lever_y, q_phu);

                // Curb: lateral Lankarani–Nikravesh force on the wheel of the side facing the curb
                // (`on`, per lane; the updates below are the ones of the lanes that are on).
                let on = if sh.curb {
                    p.curb_active.gt(z) & j.eq(curb_side)
                } else {
                    L::mask(false)
                };
                if L::any(on) {
                    // The wheel point at curb height carries the force: depth, rate and virtual work
                    // all at that point (small yaw: lateral offset x_i ψ).
                    let dh = p.curb_height_m - hrc;
                    let lever_c = -j * t * su - dh * cu;
                    let y_k = y[Y] + a.x_m * y[PSI] + j * t * cu - dh * su;
                    let depth = j * (y_k - p.curb_y_m);
                    let depth_d = j * (v + a.x_m * r + lever_c * phud);
                    let fc = lankarani_nikravesh(
                        p.curb_stiffness,
                        p.curb_exponent,
                        p.curb_restitution,
                        depth,
                        depth_d,
                        curb_v0,
                    );
                    let deeper = on & depth.gt(curb_depth);
                    curb_depth = L::select(deeper, depth, curb_depth);
                    aux.curb_rate = L::select(deeper, depth_d, aux.curb_rate);
                    let f = -j * fc; // pushes away from the curb
                    aux.curb_force = L::select(on, aux.curb_force + f, aux.curb_force);
                    q_y = L::select(on, q_y + f, q_y);
                    mz = L::select(on, mz + a.x_m * f, mz);
                    q_phu = L::select(on, q_phu + f * lever_c, q_phu);
                }
            }};
        }
        side!(0);
        side!(1);
        // Anti-roll bar.
        let m_arb = a.arb_nmprad * (phi - phu);
        q_phis = q_phis - m_arb;
        q_phu = q_phu + m_arb;

        // Axle body block.
        let (alpha_i, beta_i, rhs2, d) = body_block(
            a.unsprung_mass_kg,
            eu,
            a.unsprung_roll_inertia_kgm2,
            su,
            cu,
            phud,
            q_phu,
            q_zu,
            g,
        );
        let mu_i = (-(a.unsprung_mass_kg * eu * cu)).madd(beta_i, a.unsprung_mass_kg);
        let kap_i = a.unsprung_mass_kg * eu * (su * phud).madd(phud, -(cu * alpha_i));
        mu_sum = mu_sum + mu_i;
        mux_sum = mu_i.madd(a.x_m, mux_sum);
        mux2_sum = (mu_i * a.x_m).madd(a.x_m, mux2_sum);
        kap_sum = kap_sum + kap_i;
        kapx_sum = kap_i.madd(a.x_m, kapx_sum);
        // Store partial results; finish once `a` is known.
        dy[zu(i)] = zud;
        dy[phiu(i)] = phud;
        dy[phiu_d(i)] = alpha_i; // + beta_i * a below
        dy[zu_d(i)] = rhs2; // (rhs2 + m e s φ̈)/m below
        let _ = d;
    }

    // Sprung block.
    let ms = p.sprung_mass_kg;
    let es = p.sprung_arm_m;
    let psi = phi + p.sprung_arm_angle_rad;
    let (ss, cs) = psi.sin_cos();
    aux.sc_body = (ss, cs);
    aux.sc_axle = sc_u;
    let (alpha_s, beta_s, rhs2_s, _) = body_block(
        ms,
        es,
        p.sprung_roll_inertia_kgm2,
        ss,
        cs,
        phid,
        q_phis,
        q_zs,
        g,
    );
    mu_sum = (-(ms * es * cs)).madd(beta_s, mu_sum + ms);
    kap_sum = (ms * es).madd((ss * phid).madd(phid, -(cs * alpha_s)), kap_sum);

    // Lateral and yaw about the reference point (x = 0 at the sprung CG):
    //   Σμ a + Σμx ṙ = Q_Y − Σκ,   Σμx a + (I' + Σμx²) ṙ = M_z − Σκx,
    // with I' the yaw inertia not carried by the bodies' point masses (`yaw_inertia_own_kgm2`).
    let a11 = mu_sum;
    let a12 = mux_sum;
    let a22 = p.yaw_inertia_own_kgm2 + mux2_sum;
    let b1 = q_y - kap_sum;
    let b2 = mz - kapx_sum;
    let det = a11.madd(a22, -(a12 * a12));
    let acc = b1.madd(a22, -(a12 * b2)) / det;
    let yaw_acc = a11.madd(b2, -(a12 * b1)) / det;

    let phidd = beta_s.madd(acc, alpha_s);
    dy[PHI] = phid;
    dy[PHI_D] = phidd;
    dy[ZS] = zsd;
    dy[ZS_D] = (ms * es * ss).madd(phidd, rhs2_s) / ms;
    dy[TH] = thd;
    dy[TH_D] = q_th / p.sprung_pitch_inertia_kgm2;
    for i in 0..n {
        let a = &p.axles[i];
        let (sn, c) = sc_u[i];
        let pdd = mec_beta(a, c).madd(a.x_m.madd(yaw_acc, acc), dy[phiu_d(i)]);
        dy[phiu_d(i)] = pdd;
        dy[zu_d(i)] = (a.unsprung_mass_kg * a.unsprung_arm_m * sn).madd(pdd, dy[zu_d(i)])
            / a.unsprung_mass_kg;
    }
    dy[X] = u;
    dy[Y] = v;
    dy[PSI] = r;
    dy[U] = v.madd(r, fx_sum / p.total_mass_kg);
    dy[V] = (-u).madd(r, acc);
    dy[R] = yaw_acc;
    dy[PID_I] = pid_i;
    dy[PID_F] = pid_f;

    let fz_tot = fz_left + fz_right;
    aux.ay = q_y / p.total_mass_kg;
    aux.ltr = L::select(fz_tot.gt(z), (fz_right - fz_left) / fz_tot, z);
    aux.curb_depth = curb_depth;
}

/// β of an axle body: `m e cos φ / (I + m e² cos² φ)`, from `c = cos φ`.
#[inline(always)]
fn mec_beta<L: lane::Lane>(a: &AxleParams<L>, c: L) -> L {
    let (m, e) = (a.unsprung_mass_kg, a.unsprung_arm_m);
    m * e * c / (m * e * e * c).madd(c, a.unsprung_roll_inertia_kgm2)
}

/// Eliminates one body's (φ̈, z̈): returns (α, β, rhs2, D) with `φ̈ = α + β a` and
/// `z̈ = (rhs2 + m e sin ψ φ̈)/m`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn body_block<L: lane::Lane>(
    m: L,
    e: L,
    inertia: L,
    s: L,
    c: L,
    phid: L,
    q_phi: L,
    q_z: L,
    g: L,
) -> (L, L, L, L) {
    let d = (m * e * e * c).madd(c, inertia);
    let rhs2 = (m * e * c * phid).madd(phid, (-m).madd(g, q_z));
    let a_phi = (m * g * e).madd(s, q_phi);
    ((e * s).madd(rhs2, a_phi) / d, m * e * c / d, rhs2, d)
}

/// Total mechanical energy of the phase-1 state, J, relative to static equilibrium on a flat road:
/// kinetic (translation, roll, heave, pitch, yaw — each body's lateral speed `v + x r − e cos ψ φ̇`,
/// the yaw inertia not carried by the bodies' point masses) + gravity + springs + tires +
/// anti-roll bars.
pub fn energy<R: Real>(p: &Params<R>, y: &[R; N_DYN]) -> R {
    let g = p.gravity_mps2;
    let half = R::c(0.5);
    let (u, v, r) = (y[U], y[V], y[R]);
    let (phi, phid) = (y[PHI], y[PHI_D]);
    let ms = p.sprung_mass_kg;
    let es = p.sprung_arm_m;
    let psi = phi + p.sprung_arm_angle_rad;
    let psi0 = p.sprung_arm_angle_rad;
    let vy = v - es * psi.cos() * phid;
    let vz = y[ZS_D] - es * psi.sin() * phid;
    let mut e = half * ms * (vy * vy + vz * vz)
        + half * p.sprung_roll_inertia_kgm2 * phid * phid
        + half * p.sprung_pitch_inertia_kgm2 * y[TH_D] * y[TH_D]
        + half * p.yaw_inertia_own_kgm2 * r * r
        + half * p.total_mass_kg * u * u
        + ms * g * (y[ZS] + es * (psi.cos() - psi0.cos()));
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let (z_u, zud, phu, phud) = (y[zu(i)], y[zu_d(i)], y[phiu(i)], y[phiu_d(i)]);
        let m = a.unsprung_mass_kg;
        let eu = a.unsprung_arm_m;
        let vy = v + a.x_m * r - eu * phu.cos() * phud;
        let vz = zud - eu * phu.sin() * phud;
        e = e + half * m * (vy * vy + vz * vz) + half * a.unsprung_roll_inertia_kgm2 * phud * phud;
        e = e + m * g * (z_u + eu * (phu.cos() - R::one()));
        let m_arb = phi - phu;
        e = e + half * a.arb_nmprad * m_arb * m_arb;
        for side in 0..2 {
            let left = side == 0;
            let j = if left { R::one() } else { -R::one() };
            let b = a.spring_half_spacing_m;
            let top = y[ZS] - a.x_m * y[TH] + j * b * phi.sin();
            let bot = z_u + j * b * phu.sin();
            let (f0, gx0) = if left {
                (a.static_spring_left_n, a.gas_static_x_left_m)
            } else {
                (a.static_spring_right_n, a.gas_static_x_right_m)
            };
            e = e + suspension::potential(a, bot - top, f0, gx0);
            let static_load = if left {
                a.static_tire_load_left_n
            } else {
                a.static_tire_load_right_n
            };
            let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
            let d0 = static_load / k;
            let z_wc =
                a.roll_centre_height_m + z_u + j * a.half_track_m * phu.sin() + eu * phu.cos();
            let defl = a.wheel_radius_m + d0 - z_wc;
            let dpos = defl.max(R::zero());
            e = e + half * k * (dpos * dpos - d0 * d0);
        }
    }
    e
}
