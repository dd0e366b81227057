//! The integrator and Eger's state machine: one fixed RK4 step of one vehicle, with the phase
//! switches (lift-off, touch-down, take-off, landing, rollover) checked between steps and the
//! per-run outcomes updated on the way. A pure function of `(params, road, state)`; the CPU and GPU
//! paths run exactly this sequence.

use crate::model::boundary::critical_roll_rate;
use crate::model::contact::{self, Aux, RoadView};
use crate::model::freebody;
use crate::model::lifted::{self, LiftedAux};
use crate::model::maneuver;
use crate::model::params::{maneuver_kind, Params};
use crate::model::state::slot::*;
use crate::model::state::{phase, status, State, N_DYN};
use crate::model::Real;

/// The initial state of a run: static equilibrium at the initial speeds, or — when an initial roll
/// is given — a rigid rotation about the outer tire contact line with the inner wheels lifted, or
/// — with a release height — the vehicle in the air ([`release_airborne`]).
pub fn initial_state<R: Real>(p: &Params<R>) -> State<R> {
    let mut st = State::<R>::default();
    st.y[U] = p.init_speed_mps;
    st.y[V] = p.init_lateral_speed_mps;
    let roll0 = p.init_roll_rad;
    let rate0 = p.init_roll_rate_rps;
    if p.init_height_m > R::zero() {
        release_airborne(p, &mut st);
    } else if roll0 != R::zero() {
        let s = roll0.signum();
        let y_p = -s * p.mean_half_track_m;
        let y_g = p.total_cg_lateral_m;
        let h = p.total_cg_height_m;
        let dy = s * (y_g - y_p);
        let alpha_static = dy.atan2(h);
        st.phase = R::c(phase::LIFTED as f64);
        st.pivot_side = s;
        st.pivot_radius_m = (dy * dy + h * h).sqrt();
        st.pivot_inertia = p.rigid_roll_inertia_kgm2;
        st.pivot_alpha0 = alpha_static;
        st.pivot_alpha_touch = alpha_static;
        st.pivot_body_roll0 = R::zero();
        st.y[ALPHA] = alpha_static - s * roll0;
        st.y[ALPHA_D] = -s * rate0;
        st.y[Y] = y_p;
        st.lift_off_t = R::zero();
    } else if rate0 != R::zero() {
        st.y[PHI_D] = rate0;
        for i in 0..p.axle_count() {
            st.y[phiu_d(i)] = rate0;
        }
    }
    st
}

/// Airborne release (the dolly rollover of SAE J2114, Ambrósio's jeep test): the
/// vehicle as a free rigid body (suspension locked at its static configuration) at the initial
/// roll `Φ0`, its lowest wheel contact point `P` `init_height_m` above the road, the CG moving
/// laterally at the initial lateral speed (the speed *of the CG*), the body turning at the initial
/// roll rate `ω0`. The vertical speed is that of a rigid rotation about `P` with `P` moving
/// horizontally: the lowest tires leave the cart's flange, which moves horizontally with the cart,
/// so `v_Gz = −ω0·(y_P − y_G)` (`P`'s vertical speed zero; with `ω0 = 0` the CG moves
/// horizontally). Every contact is open, so the run starts in flight (`flight_t = 0`, and no tire
/// carries load: `lift_off_t = 0`).
pub fn release_airborne<R: Real>(p: &Params<R>, st: &mut State<R>) {
    st.phase = R::c(phase::AIRBORNE as f64);
    st.y[FB_PHI] = p.init_roll_rad;
    st.y[FB_W] = p.init_roll_rate_rps;
    st.y[FB_VY] = p.init_lateral_speed_mps;
    st.y[FB_VZ] = R::zero();
    st.y[FB_Y] = p.total_cg_lateral_m;
    st.y[FB_Z] = R::zero();
    // Lowest wheel point P with the CG at z = 0 (and no vertical speed yet).
    let mut lowest = R::zero();
    let mut lowest_dy = R::zero();
    for k in 0..crate::model::params::N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.is_wheel > R::zero() && bp.active > R::zero() {
            let (py, pz, _, _) = freebody::point(p, &st.y, k);
            if pz < lowest {
                lowest = pz;
                lowest_dy = py - st.y[FB_Y];
            }
        }
    }
    st.y[FB_Z] = p.init_height_m - lowest;
    // P's vertical speed v_Gz + ω·(y_P − y_G) is zero.
    st.y[FB_VZ] = -p.init_roll_rate_rps * lowest_dy;
    st.pivot_side = if p.init_roll_rad >= R::zero() {
        R::one()
    } else {
        -R::one()
    };
    st.lift_off_t = R::zero();
    st.flight_t = R::zero();
}

/// The initial state of a run on its road: [`initial_state`], then — in road contact on a road
/// profile — the vertical configuration moved to static equilibrium on the heights under the tires
/// at t = 0 ([`crate::model::settle`]). On a flat road this is [`initial_state`] exactly. Every
/// backend starts a run from this state (the GPU host computes it too).
pub fn initial_state_on_road<R: Real>(p: &Params<R>, road: &RoadView<R>) -> State<R> {
    let mut st = initial_state(p);
    crate::model::settle::settle_on_road(p, road, &mut st);
    st
}

/// Rigid-body view of the phase-1 configuration about the outer contact line `P` of pivot side
/// `s`. Lateral positions are relative to the link line, heights absolute.
#[derive(Clone, Copy, Debug)]
pub struct RigidView<R> {
    /// |PG|, m.
    pub r: R,
    /// Angle of P→G from the vertical, positive inboard, rad.
    pub alpha: R,
    /// Its rate from the angular momentum about P (exact for a rigid rotation), rad/s.
    pub alpha_d: R,
    /// Roll inertia of the (locked) configuration about G, kg·m².
    pub theta: R,
    /// Lateral position of P (static-load-weighted outer contact points), m.
    pub y_p: R,
    /// Lateral speed of P (the contact material points), m/s.
    pub v_p: R,
    /// CG lateral position and height, m.
    pub y_g: R,
    pub z_g: R,
    /// CG velocity, m/s.
    pub vy_g: R,
    pub vz_g: R,
    /// Roll rate of the configuration about its own CG, `L_G / Θ`, rad/s.
    pub omega_g: R,
}

/// The rigid-body view (see [`RigidView`]).
pub fn rigid_view<R: Real>(p: &Params<R>, y: &[R; N_DYN], s: R) -> RigidView<R> {
    let n = p.axle_count();
    let m_tot = p.total_mass_kg;
    let j = -s;
    // Bodies: (mass, roll inertia, y, z, vy, vz, roll rate).
    let ms = p.sprung_mass_kg;
    let es = p.sprung_arm_m;
    let psi = y[PHI] + p.sprung_arm_angle_rad;
    let mut bodies = [(
        R::zero(),
        R::zero(),
        R::zero(),
        R::zero(),
        R::zero(),
        R::zero(),
        R::zero(),
    ); crate::model::params::MAX_AXLES + 1];
    bodies[0] = (
        ms,
        p.sprung_roll_inertia_kgm2,
        -es * psi.sin(),
        p.roll_axis_height_m + y[ZS] + es * psi.cos(),
        y[V] - es * psi.cos() * y[PHI_D],
        y[ZS_D] - es * psi.sin() * y[PHI_D],
        y[PHI_D],
    );
    let mut y_p = R::zero();
    let mut v_p = y[V];
    let w_tot = p.total_weight_n;
    for i in 0..n {
        let a = &p.axles[i];
        let (phu, phud) = (y[phiu(i)], y[phiu_d(i)]);
        let eu = a.unsprung_arm_m;
        bodies[i + 1] = (
            a.unsprung_mass_kg,
            a.unsprung_roll_inertia_kgm2,
            -eu * phu.sin(),
            a.roll_centre_height_m + y[zu(i)] + eu * phu.cos(),
            y[V] - eu * phu.cos() * phud,
            y[zu_d(i)] - eu * phu.sin() * phud,
            phud,
        );
        let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w_tot;
        let hrc = a.roll_centre_height_m;
        let t = a.half_track_m;
        y_p = y_p + share * (j * t * phu.cos() + hrc * phu.sin());
        v_p = v_p + share * (hrc * phu.cos() - j * t * phu.sin()) * phud;
    }
    let (mut yg, mut zg, mut vyg, mut vzg) = (R::zero(), R::zero(), R::zero(), R::zero());
    for b in &bodies[..n + 1] {
        yg = yg + b.0 * b.2;
        zg = zg + b.0 * b.3;
        vyg = vyg + b.0 * b.4;
        vzg = vzg + b.0 * b.5;
    }
    yg = yg / m_tot;
    zg = zg / m_tot;
    vyg = vyg / m_tot;
    vzg = vzg / m_tot;
    let mut theta = R::zero();
    let mut h_p = R::zero();
    let mut h_g = R::zero();
    for b in &bodies[..n + 1] {
        let (dyg, dzg) = (b.2 - yg, b.3 - zg);
        theta = theta + b.1 + b.0 * (dyg * dyg + dzg * dzg);
        // Angular momentum about P (on the road), velocities relative to P's lateral motion.
        h_p = h_p + b.1 * b.6 + b.0 * ((b.2 - y_p) * b.5 - b.3 * (b.4 - v_p));
        // Angular momentum about G.
        h_g = h_g + b.1 * b.6 + b.0 * (dyg * (b.5 - vzg) - dzg * (b.4 - vyg));
    }
    let dyp = yg - y_p;
    let r = (dyp * dyp + zg * zg).sqrt();
    let alpha = (s * dyp).atan2(zg);
    let omega = h_p / (theta + m_tot * r * r);
    RigidView {
        r,
        alpha,
        alpha_d: -s * omega,
        theta,
        y_p,
        v_p,
        y_g: yg,
        z_g: zg,
        vy_g: vyg,
        vz_g: vzg,
        omega_g: h_g / theta,
    }
}

/// Static angle of the pivot→CG line for pivot side `s` (the rigid, static configuration).
#[inline]
fn static_alpha<R: Real>(p: &Params<R>, s: R) -> R {
    (s * p.total_cg_lateral_m + p.mean_half_track_m).atan2(p.total_cg_height_m)
}

/// Static distance from the outer contact line of side `s` to the CG (the rigid, static
/// configuration), m.
#[inline]
fn static_radius<R: Real>(p: &Params<R>, s: R) -> R {
    let dy = s * p.total_cg_lateral_m + p.mean_half_track_m;
    (dy * dy + p.total_cg_height_m * p.total_cg_height_m).sqrt()
}

/// Places the free body (static contact geometry) so that its wheel line of side `-s` sits at
/// lateral `y_wheel` on the road, with the rigid-equivalent roll `Φ = s (α_static − α)`.
fn place_free_body<R: Real>(p: &Params<R>, st: &mut State<R>, s: R, alpha: R, y_wheel: R) {
    let phi = s * (static_alpha(p, s) - alpha);
    let mut k_wheel = 0;
    for k in 0..crate::model::params::N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.is_wheel > R::zero() && bp.active > R::zero() && bp.y_m.signum() == -s {
            k_wheel = k;
        }
    }
    let (yk, zk) = freebody::tread_offset(p, phi, k_wheel);
    st.y[FB_PHI] = phi;
    st.y[FB_Y] = y_wheel - yk;
    st.y[FB_Z] = -zk;
    st.contact_v0[..7].iter_mut().for_each(|v| *v = R::zero());
}

/// Advances one vehicle by one time step `p.dt_s`. Frozen runs (rolled and not followed, or
/// non-finite) return at once.
pub fn step<R: Real>(p: &Params<R>, road: &RoadView<R>, st: &mut State<R>) {
    let ph = st.phase();
    if st.status != R::zero() || (ph == phase::ROLLED && p.follow_rollover <= R::zero()) {
        return;
    }
    let dt = p.dt_s;
    let t = st.t;
    update_maneuver(p, st);
    let mut k1 = [R::zero(); N_DYN];
    let recorded = evaluate(p, road, st, t, &st.y.clone(), &mut k1, true);
    if switch_phase(p, road, st, recorded) {
        evaluate(p, road, st, t, &st.y.clone(), &mut k1, true);
    }
    if st.status != R::zero() || (st.phase() == phase::ROLLED && p.follow_rollover <= R::zero()) {
        return;
    }
    let half = R::c(0.5);
    let y0 = st.y;
    let mut yt = [R::zero(); N_DYN];
    let mut k2 = [R::zero(); N_DYN];
    let mut k3 = [R::zero(); N_DYN];
    let mut k4 = [R::zero(); N_DYN];
    for i in 0..N_DYN {
        yt[i] = y0[i] + half * dt * k1[i];
    }
    evaluate(p, road, st, t + half * dt, &yt, &mut k2, false);
    for i in 0..N_DYN {
        yt[i] = y0[i] + half * dt * k2[i];
    }
    evaluate(p, road, st, t + half * dt, &yt, &mut k3, false);
    for i in 0..N_DYN {
        yt[i] = y0[i] + dt * k3[i];
    }
    evaluate(p, road, st, t + dt, &yt, &mut k4, false);
    let sixth = dt / R::c(6.0);
    let mut finite = true;
    for i in 0..N_DYN {
        let v = y0[i] + sixth * (k1[i] + R::c(2.0) * (k2[i] + k3[i]) + k4[i]);
        finite &= v.is_finite();
        st.y[i] = v;
    }
    st.steps = st.steps + R::one();
    st.t = st.steps * dt;
    if !finite {
        st.status = R::c(status::NON_FINITE as f64);
        st.non_finite_t = st.t;
    } else if crate::model::sanity::diverged(&st.y) {
        st.status = R::c(status::DIVERGED as f64);
        st.non_finite_t = st.t;
    }
    if st.phase() == phase::AIRBORNE || st.phase() == phase::ROLLED {
        freebody::update_contacts(p, st);
        record_ground_contacts(p, st);
    }
}

/// Free-body contact events at the end of a step (launches and trips): the first flight
/// (no point of the vehicle on the road), the first wheel–road contact after a flight (the first
/// landing), the first body-corner or roof / roll-cage contact and the first roof / roll-cage
/// contact.
fn record_ground_contacts<R: Real>(p: &Params<R>, st: &mut State<R>) {
    let mut wheel = false;
    let mut body = false;
    let mut cage = false;
    for k in 0..crate::model::params::N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.active <= R::zero() {
            continue;
        }
        let touching = freebody::point(p, &st.y, k).1 < R::zero();
        if bp.is_wheel > R::zero() {
            wheel |= touching;
        } else {
            body |= touching;
            cage |= touching && k >= crate::model::params::FIRST_ROOF_POINT;
        }
    }
    let t = st.t;
    if st.flight_t < R::zero() && !wheel && !body {
        st.flight_t = t;
    }
    if st.flight_t >= R::zero() && st.wheel_contact_t < R::zero() && wheel {
        st.wheel_contact_t = t;
    }
    if st.body_contact_t < R::zero() && body {
        st.body_contact_t = t;
    }
    if st.cage_contact_t < R::zero() && cage {
        st.cage_contact_t = t;
    }
}

/// The start of [`step`] without the integration: the recording evaluation, then at most one
/// phase switch applied to `st`; true if it switched. For tests that compare a quantity across a
/// switch map at the same instant.
pub fn evaluate_and_switch<R: Real>(p: &Params<R>, road: &RoadView<R>, st: &mut State<R>) -> bool {
    update_maneuver(p, st);
    let mut k1 = [R::zero(); N_DYN];
    let recorded = evaluate(p, road, st, st.t, &st.y.clone(), &mut k1, true);
    switch_phase(p, road, st, recorded)
}

/// Fishhook: start the reversal once the first steer is held and the roll rate has fallen under
/// the threshold (the roll-angle peak).
fn update_maneuver<R: Real>(p: &Params<R>, st: &mut State<R>) {
    if p.maneuver_kind.f64() as u32 != maneuver_kind::FISHHOOK || st.maneuver_stage != R::zero() {
        return;
    }
    let t_held = p.steer_start_s + p.swa_amplitude_rad.abs() / p.steer_rate_rps;
    if st.t < t_held {
        return;
    }
    let rate = roll_rate(p, st) * p.swa_amplitude_rad.signum();
    if rate < p.fishhook_reversal_roll_rate_rps {
        st.maneuver_stage = R::one();
        st.maneuver_t_rev = st.t;
    }
}

/// Total lateral curb force (N) on the current state in any phase (the curb law of each phase).
pub fn curb_force<R: Real>(p: &Params<R>, road: &RoadView<R>, st: &State<R>) -> R {
    let delta1 = maneuver::road_wheel_angle(
        p,
        maneuver::steering_wheel_angle(p, st.t, st.maneuver_stage, st.maneuver_t_rev),
    );
    let mut dy = [R::zero(); N_DYN];
    match st.phase() {
        phase::CONTACT => {
            let mut aux = Aux::default();
            contact::derivs(p, &st.y, delta1, road, st.contact_v0[7], &mut dy, &mut aux);
            aux.curb_force
        }
        phase::LIFTED => lifted::curb(p, st, &st.y, st.contact_v0[7]).0,
        _ => freebody::curb_wheels(p, st, &st.y).0,
    }
}

/// Body roll (rad) of the current state in any phase.
pub fn body_roll<R: Real>(st: &State<R>) -> R {
    match st.phase() {
        phase::CONTACT => st.y[PHI],
        phase::LIFTED => lifted::body_roll(st, &st.y),
        _ => freebody::body_roll(st, &st.y),
    }
}

/// Body roll rate (rad/s) of the current state in any phase.
pub fn roll_rate<R: Real>(_p: &Params<R>, st: &State<R>) -> R {
    match st.phase() {
        phase::CONTACT => st.y[PHI_D],
        phase::LIFTED => lifted::roll_rate(st, &st.y),
        _ => st.y[FB_W],
    }
}

/// What a start-of-step evaluation in the lifted phase found that [`switch_phase`] needs: whether
/// sliding had no consistent solution (Painlevé, [`LiftedAux::painleve`]), and the curb approach
/// speed it was evaluated with. The switch reads it instead of evaluating the same derivatives of
/// the same state again (a fifth lifted evaluation per step) — where the recording has not changed
/// that speed (a curb contact closing in this evaluation), else it evaluates them anew.
#[derive(Clone, Copy, Debug)]
struct LiftedRecord<R> {
    painleve: bool,
    curb_v0: R,
}

/// Evaluates the derivatives of the current phase at `(t, y)`; with `record`, also updates the
/// run's outcomes and trace fields from this (start-of-step) evaluation, and returns what the
/// phase switch of the lifted phase reads from it.
fn evaluate<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    st: &mut State<R>,
    t: R,
    y: &[R; N_DYN],
    dy: &mut [R; N_DYN],
    record: bool,
) -> Option<LiftedRecord<R>> {
    *dy = [R::zero(); N_DYN];
    let swa = maneuver::steering_wheel_angle(p, t, st.maneuver_stage, st.maneuver_t_rev);
    let delta1 = maneuver::road_wheel_angle(p, swa);
    let curb_v0 = st.contact_v0[7];
    let mut recorded = None;
    match st.phase() {
        phase::CONTACT => {
            let mut aux = Aux::default();
            contact::derivs(p, y, delta1, road, curb_v0, dy, &mut aux);
            if record {
                st.swa = swa;
                st.ay = aux.ay;
                st.ltr = aux.ltr;
                st.fz = aux.fz;
                store_curb_approach(st, aux.curb_depth, aux.curb_rate);
                let n = p.axle_count();
                if st.lift_off_t < R::zero() && aux.fz[..2 * n].iter().any(|f| *f <= R::zero()) {
                    st.lift_off_t = t;
                }
                let s = if y[PHI] >= R::zero() {
                    R::one()
                } else {
                    -R::one()
                };
                let rv = rigid_view(p, y, s);
                let wc =
                    critical_roll_rate(p.total_mass_kg, rv.theta, rv.r, p.gravity_mps2, rv.alpha);
                record_common(st, t, y[PHI], wc + rv.alpha_d);
            }
        }
        phase::LIFTED => {
            let mut aux = LiftedAux::default();
            lifted::derivs(p, st, y, delta1, curb_v0, dy, &mut aux);
            if record {
                st.swa = swa;
                st.ay = aux.ay;
                // All load on the pivot side: right side (s = +1) ⇒ LTR = +1.
                st.ltr = st.pivot_side;
                let n = p.axle_count();
                for i in 0..n {
                    let (l, r) = if st.pivot_side > R::zero() {
                        (R::zero(), aux.fz_axle[i])
                    } else {
                        (aux.fz_axle[i], R::zero())
                    };
                    st.fz[2 * i] = l;
                    st.fz[2 * i + 1] = r;
                }
                store_curb_approach(st, aux.curb_depth, aux.curb_rate);
                st.y_normal_store(aux.normal);
                let wc = critical_roll_rate(
                    p.total_mass_kg,
                    st.pivot_inertia,
                    st.pivot_radius_m,
                    p.gravity_mps2,
                    y[ALPHA],
                );
                record_common(st, t, lifted::body_roll(st, y), wc + y[ALPHA_D]);
                recorded = Some(LiftedRecord {
                    painleve: aux.painleve > R::zero(),
                    curb_v0,
                });
            }
        }
        _ => {
            let ay = freebody::derivs(p, st, y, dy);
            if record {
                let (depth, rate) = freebody::curb_contact(p, st, y);
                store_curb_approach(st, depth, rate);
                st.swa = swa;
                st.ay = ay;
                st.fz = [R::zero(); 2 * crate::model::params::MAX_AXLES];
                let phi = y[FB_PHI];
                let roll = freebody::body_roll(st, y);
                st.fb_roll_max = st.fb_roll_max.max(roll.abs());
                // Side-specific: the static tip angle and radius of the side the body leans to.
                let s = if phi >= R::zero() {
                    R::one()
                } else {
                    -R::one()
                };
                let alpha = static_alpha(p, s) - s * phi;
                let wc = critical_roll_rate(
                    p.total_mass_kg,
                    p.rigid_roll_inertia_kgm2,
                    static_radius(p, s),
                    p.gravity_mps2,
                    alpha,
                );
                record_common(st, t, roll, wc - s * y[FB_W]);
            }
        }
    }
    recorded
}

/// Keeps the curb's approach speed while it is in contact (Lankarani–Nikravesh needs it), and
/// forgets it when the contact opens.
#[inline]
fn store_curb_approach<R: Real>(st: &mut State<R>, depth: R, rate: R) {
    if depth <= R::zero() {
        st.contact_v0[7] = R::zero();
    } else if st.contact_v0[7] == R::zero() {
        st.contact_v0[7] = rate.abs().max(R::c(0.01));
    }
}

/// Outcome bookkeeping shared by every phase.
#[inline]
fn record_common<R: Real>(st: &mut State<R>, t: R, roll: R, margin: R) {
    st.margin = margin;
    st.ltr_max = st.ltr_max.max(st.ltr.abs());
    st.roll_max = st.roll_max.max(roll.abs());
    st.ay_max = st.ay_max.max(st.ay.abs());
    if st.boundary_t < R::zero() && margin < R::zero() {
        st.boundary_t = t;
    }
}

impl<R: Real> State<R> {
    /// Keeps the pivot normal force of the last start-of-step evaluation (phase switching).
    #[inline(always)]
    fn y_normal_store(&mut self, normal: R) {
        self._pad[0] = normal;
    }
    /// Free body: the roll of the frozen phase-1 configuration relative to the free body's
    /// rigid-equivalent roll, less the frozen sprung roll (`_pad[1]`; [`freebody::body_roll`]).
    #[inline(always)]
    pub fn fb_roll_offset(&self) -> R {
        self._pad[1]
    }
    #[inline(always)]
    fn fb_roll_offset_store(&mut self, v: R) {
        self._pad[1] = v;
    }
    /// The pivot normal force of the last start-of-step evaluation in the lifted phase, N.
    #[inline(always)]
    pub fn pivot_normal(&self) -> R {
        self._pad[0]
    }
}

/// Applies at most one phase switch from the start-of-step evaluation (`recorded`: what it left
/// for the switch); true if it switched.
fn switch_phase<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    st: &mut State<R>,
    recorded: Option<LiftedRecord<R>>,
) -> bool {
    let t = st.t;
    let fixed_angle = p.rollover_angle_rad > R::zero();
    let mark_rolled = |st: &mut State<R>| {
        st.phase = R::c(phase::ROLLED as f64);
        if st.rollover_t < R::zero() {
            st.rollover_t = t;
        }
    };
    match st.phase() {
        phase::CONTACT => {
            let n = p.axle_count();
            // A side is off when every tire of it carries no load *and* is geometrically clear of
            // the road (deflection ≤ 0): a tire whose damper alone pulls its load to zero while it
            // is still compressed stays in road contact (the anti-chatter rule, docs/model.md §1.3).
            let off = |i: usize, left: bool| {
                let k = 2 * i + if left { 0 } else { 1 };
                st.fz[k] <= R::zero()
                    && contact::tire_deflection(p, &st.y, road, i, left) <= R::zero()
            };
            let left_up = (0..n).all(|i| off(i, true));
            let right_up = (0..n).all(|i| off(i, false));
            if fixed_angle && st.y[PHI].abs() >= p.rollover_angle_rad {
                to_free_body_from_contact(p, st);
                mark_rolled(st);
                return true;
            }
            // The curb holds the vehicle in road contact: the rigid reductions below
            // project the multibody velocities onto one rigid motion, which would change the curb
            // point's speed — and so the curb force — at the switch. They wait until the curb
            // contact opens; meanwhile the multibody model carries the lifted wheels (the tires
            // are unilateral) and the tip criterion is judged on its rigid view.
            if (left_up || right_up) && st.contact_v0[7] > R::zero() {
                let s = if st.y[PHI] >= R::zero() {
                    R::one()
                } else {
                    -R::one()
                };
                if !fixed_angle && rigid_view(p, &st.y, s).alpha <= R::zero() {
                    to_free_body_from_contact(p, st);
                    mark_rolled(st);
                    return true;
                }
                return false;
            }
            if left_up && right_up {
                to_free_body_from_contact(p, st);
                st.phase = R::c(phase::AIRBORNE as f64);
                return true;
            }
            if left_up || right_up {
                let s = if left_up { R::one() } else { -R::one() };
                let rv = rigid_view(p, &st.y, s);
                if rv.alpha_d > R::zero() {
                    // Falling back onto the side that is off: the lifted phase would start at
                    // α = α_td with α̇ > 0, which is its own touch-down condition, so it would
                    // touch down at the next step (a one-step chatter). Road contact, whose tires
                    // are unilateral, carries the fall until the wheels land (anti-chatter rule
                    // (iii), docs/model.md §1.3, in every run).
                    return false;
                }
                st.pivot_side = s;
                st.pivot_radius_m = rv.r;
                st.pivot_inertia = rv.theta;
                st.pivot_alpha0 = rv.alpha;
                st.pivot_alpha_touch = rv.alpha;
                st.pivot_body_roll0 = st.y[PHI];
                st.y[ALPHA] = rv.alpha;
                st.y[ALPHA_D] = rv.alpha_d;
                st.y[Y] = st.y[Y] + rv.y_p;
                st.y[V] = rv.v_p;
                st.phase = R::c(phase::LIFTED as f64);
                return true;
            }
            false
        }
        phase::LIFTED => {
            let roll = lifted::body_roll(st, &st.y);
            let tipped = if fixed_angle {
                roll.abs() >= p.rollover_angle_rad
            } else {
                st.y[ALPHA] <= R::zero()
            };
            if tipped {
                to_free_body_from_lifted(p, st);
                mark_rolled(st);
                return true;
            }
            // Sliding without a consistent solution: the impact of the rigid limit sticks P.
            let painleve = match recorded {
                Some(r) if r.curb_v0 == st.contact_v0[7] => r.painleve,
                _ => {
                    let swa =
                        maneuver::steering_wheel_angle(p, t, st.maneuver_stage, st.maneuver_t_rev);
                    let mut dy = [R::zero(); N_DYN];
                    let mut aux = LiftedAux::default();
                    let y = st.y;
                    lifted::derivs(
                        p,
                        st,
                        &y,
                        maneuver::road_wheel_angle(p, swa),
                        st.contact_v0[7],
                        &mut dy,
                        &mut aux,
                    );
                    aux.painleve > R::zero()
                }
            };
            if painleve && st.y[V] != R::zero() {
                lifted::sticking_impact(p, st);
                return true;
            }
            // Take-off: the pivot would pull (N < 0) and, mapped to the free body, the pivot wheel
            // line accelerates away from the road (else the contact would close at once: the
            // rigid-body models differ slightly, and a take-off there is a chatter).
            if st.pivot_normal() < R::zero() {
                let mut fb = *st;
                to_free_body_from_lifted(p, &mut fb);
                if wheel_leaves(p, &fb, st.pivot_side) {
                    *st = fb;
                    st.phase = R::c(phase::AIRBORNE as f64);
                    return true;
                }
            }
            if st.y[ALPHA] >= st.pivot_alpha_touch && st.y[ALPHA_D] > R::zero() {
                touch_down(p, road, st);
                return true;
            }
            false
        }
        phase::AIRBORNE => {
            let phi = st.y[FB_PHI];
            let s = if phi >= R::zero() {
                R::one()
            } else {
                -R::one()
            };
            let tipped = if fixed_angle {
                freebody::body_roll(st, &st.y).abs() >= p.rollover_angle_rad
            } else {
                s * phi >= static_alpha(p, s)
            };
            if tipped {
                mark_rolled(st);
                return true;
            }
            // Compliant landing: a wheel line in contact is the side's tires (the free body's
            // spring-damper wheel line) for the impact's duration; the rigid pivot takes over
            // only once that contact has settled onto the load the pivot would carry.
            let side = freebody::wheel_contact(p, &st.y);
            if side != R::zero() {
                if let Some(lf) = landing_settled(p, road, st, -side) {
                    *st = lf;
                    return true;
                }
            }
            false
        }
        _ => false,
    }
}

/// Lifted → contact (docs/model.md §1.3, touch-down; §1.4 (g)): the locked configuration is still
/// in the phase-1 slots. It is first moved rigidly ([`freeze_landed_configuration`]: every roll by
/// `Δφ`, every heave by `Δz`, springs and bars keep their state) so that the loaded side's tires
/// carry the pivot's normal force `N` of this start-of-step evaluation while the lifted side's
/// deepest tire keeps the deflection it has in the lifted pose (≈ 0 after a lift-off: it just
/// touches) — the loaded side's load continues the pivot's instead of stepping to the loads of the
/// lift-off or landing that froze the configuration, every tire starts from its actual deflection,
/// and the pose moves only by what the load change needs. (With `N ≤ 0` the pivot carries nothing
/// the tires could take over, and the configuration is kept.) Then the velocities of the rigid
/// rotation about the pivot of the moved configuration (the inverse of the lift-off map).
fn touch_down<R: Real>(p: &Params<R>, road: &RoadView<R>, st: &mut State<R>) {
    let s = st.pivot_side;
    let n_pivot = st.pivot_normal();
    if n_pivot > R::zero() {
        // The lifted side keeps the deflection its deepest tire has on the road under it now: a
        // tire pressed in (> 0: a landing handed over while that side's wheel line still
        // touched, or the road rose under it) keeps it, a clear one (≤ 0) its gap closed by the
        // pose's overshoot past α_td (turned about P, the tire `t_i + t̄` away; to first order)
        // up to touching — the overshoot is the step's late detection of the touching pose, not a
        // penetration. So every tire starts from its actual deflection.
        let lifted_left = s > R::zero();
        let over = st.y[ALPHA] - st.pivot_alpha_touch;
        let gap_of = |i: usize| {
            let d = contact::tire_deflection(p, &st.y, road, i, lifted_left);
            let lever = p.axles[i].half_track_m + p.mean_half_track_m;
            d.max((d + over * lever).min(R::zero()))
        };
        let mut gap = gap_of(0);
        for i in 1..p.axle_count() {
            gap = gap.max(gap_of(i));
        }
        freeze_landed_configuration(p, road, &mut st.y, s, n_pivot, R::zero(), gap);
    }
    let omega = -s * st.y[ALPHA_D];
    let j = -s;
    let w_tot = p.total_weight_n;
    let mut y_p = R::zero();
    let mut lever = R::zero();
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let phu = st.y[phiu(i)];
        let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w_tot;
        let (hrc, t) = (a.roll_centre_height_m, a.half_track_m);
        y_p = y_p + share * (j * t * phu.cos() + hrc * phu.sin());
        lever = lever + share * (hrc * phu.cos() - j * t * phu.sin());
    }
    let vp = st.y[V];
    st.y[Y] = st.y[Y] - y_p;
    st.y[V] = vp - omega * lever;
    st.y[PHI_D] = omega;
    st.y[ZS_D] = -omega * y_p;
    st.y[TH_D] = R::zero();
    for i in 0..p.axle_count() {
        st.y[phiu_d(i)] = omega;
        st.y[zu_d(i)] = -omega * y_p;
    }
    st.phase = R::c(phase::CONTACT as f64);
}

/// Contact → free body (both sides off, or a fixed rollover angle reached in contact): nothing
/// impulsive acts, so the CG keeps its velocity and the body its angular momentum about the CG.
fn to_free_body_from_contact<R: Real>(p: &Params<R>, st: &mut State<R>) {
    let s = if st.y[PHI] >= R::zero() {
        R::one()
    } else {
        -R::one()
    };
    let rv = rigid_view(p, &st.y, s);
    let y_link = st.y[Y];
    place_free_body(p, st, s, rv.alpha, y_link + rv.y_p);
    st.fb_roll_offset_store(s * (rv.alpha - static_alpha(p, s)));
    st.y[FB_Y] = y_link + rv.y_g;
    st.y[FB_Z] = rv.z_g;
    st.y[FB_VY] = rv.vy_g;
    st.y[FB_VZ] = rv.vz_g;
    st.y[FB_W] = rv.omega_g;
}

/// Whether the free body's wheel line of side `-s` (on the road, no contact force) accelerates up.
fn wheel_leaves<R: Real>(p: &Params<R>, st: &State<R>, s: R) -> bool {
    let mut dy = [R::zero(); N_DYN];
    freebody::derivs(p, st, &st.y, &mut dy);
    freebody::wheel_accel_z(p, &st.y, &dy, wheel_point(p, s)) > R::zero()
}

/// The (last) active wheel line of side `-s` among the body points.
fn wheel_point<R: Real>(p: &Params<R>, s: R) -> usize {
    let mut k_wheel = 0;
    for k in 0..crate::model::params::N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.is_wheel > R::zero() && bp.active > R::zero() && bp.y_m.signum() == -s {
            k_wheel = k;
        }
    }
    k_wheel
}

/// Lifted → free body (take-off or rollover): the body at its rigid-equivalent roll with the pivot
/// wheel line where the pivot was, moving as the pivot did (lateral speed `V_P`, no vertical
/// speed) and turning at the lifted roll rate. The free body's static geometry puts its CG at the
/// static radius from the wheel line, not at the lifted `r`; its velocity is the rigid motion of
/// *that* placement, so the wheel line's and the curb points' speeds are continuous.
fn to_free_body_from_lifted<R: Real>(p: &Params<R>, st: &mut State<R>) {
    let s = st.pivot_side;
    let (al, ald) = (st.y[ALPHA], st.y[ALPHA_D]);
    let y_pivot = st.y[Y];
    let vp = st.y[V];
    place_free_body(p, st, s, al, y_pivot);
    st.fb_roll_offset_store(s * (st.pivot_alpha_touch - static_alpha(p, s)));
    // The wheel point sits at (y_k, z_k) from the CG (place_free_body); its velocity
    // (v_y − w z_k, v_z + w y_k) is (V_P, 0).
    let (yk, zk) = freebody::tread_offset(p, st.y[FB_PHI], wheel_point(p, s));
    let w = -s * ald;
    st.y[FB_VY] = vp + w * zk;
    st.y[FB_VZ] = -w * yk;
    st.y[FB_W] = w;
}

/// Relative mismatch between the wheel line's tire force and the rigid pivot's normal force up to
/// which a settled landing hands over to the lifted phase (the force step at the hand-over).
pub const LANDING_FORCE_TOLERANCE: f64 = 0.05;

/// Normal speed of the wheel line (m/s) below which its contact counts as at rest: the speed
/// below which the free body's Coulomb friction fades out (Ambrósio's `v₀`).
pub const LANDING_REST_SPEED: f64 = 0.01;

/// The end of a compliant landing (docs/model.md §1.3): the free body's wheel line of side `-s`,
/// pressed `δ > 0` into the road, is at a turning point of its deflection (its normal speed
/// `|v_n| ≤ max(v₀, |a_n| Δt)`: it reverses within the step, or rests) and its tire force
/// `K δ + C δ̇` lies within [`LANDING_FORCE_TOLERANCE`] of the normal force `N` the rigid pivot
/// carries after the map [`land`]. Then the landed state; else `None` (the tires keep carrying the
/// impact). At such a point the plastic map removes no kinetic energy (v_n ≈ 0), the contact force
/// steps by at most the tolerance, and the tire's stored energy `½Kδ²` is replaced by the rise
/// `M g δ` of the rigid pivot's CG (both `O(N²/K)`).
fn landing_settled<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    st: &State<R>,
    s: R,
) -> Option<State<R>> {
    let k = wheel_point(p, s);
    let (_, pz, _, vz) = freebody::point(p, &st.y, k);
    let depth = -pz;
    if depth <= R::zero() {
        return None;
    }
    let mut dy = [R::zero(); N_DYN];
    freebody::derivs(p, st, &st.y, &mut dy);
    let az = freebody::wheel_accel_z(p, &st.y, &dy, k);
    if vz.abs() > (az.abs() * p.dt_s).max(R::c(LANDING_REST_SPEED)) {
        return None;
    }
    let f_wheel = freebody::wheel_line_normal(p, depth, -vz);
    let mut lf = *st;
    land(p, road, &mut lf, s);
    let swa = maneuver::steering_wheel_angle(p, lf.t, lf.maneuver_stage, lf.maneuver_t_rev);
    let mut dyl = [R::zero(); N_DYN];
    let mut aux = LiftedAux::default();
    let yl = lf.y;
    lifted::derivs(
        p,
        &lf,
        &yl,
        maneuver::road_wheel_angle(p, swa),
        lf.contact_v0[7],
        &mut dyl,
        &mut aux,
    );
    let n = aux.normal;
    if n > R::zero() && (f_wheel - n).abs() <= R::c(LANDING_FORCE_TOLERANCE) * n {
        Some(lf)
    } else {
        None
    }
}

/// Free body → lifted: wheel line `-s` has landed and settled ([`landing_settled`]). The impulse
/// at the contact P is vertical:
/// the CG keeps its lateral speed and the angular momentum about P is conserved with P's vertical
/// speed brought to zero, `ω' = (Θ ω + M ρ_y v_Gz) / (Θ + M ρ_y²)`, `v_P' = v_Gy + ω' ρ_z`
/// (ρ = G − P; docs/model.md (1.7); applied at P's normal speed ≈ 0, it removes no kinetic energy).
/// The frozen phase-1 configuration is then moved rigidly to the one the landing actually has
/// ([`freeze_landed_configuration`]: the loaded side's tires carrying the wheel line's spring
/// force `K δ`, the other side's the other wheel line's — just touching while it is clear of the
/// road), and `α_td` is set so that the lifted pose at
/// `α_td` has that configuration's roll (and so its camber and curb points): touch-down restores
/// it with every tire at its actual deflection, as after a lift-off.
fn land<R: Real>(p: &Params<R>, road: &RoadView<R>, st: &mut State<R>, s: R) {
    let m = p.total_mass_kg;
    let theta = p.rigid_roll_inertia_kgm2;
    let mut k_touch = 0;
    for k in 0..crate::model::params::N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.is_wheel > R::zero() && bp.active > R::zero() && bp.y_m.signum() == -s {
            k_touch = k;
        }
    }
    let (py, pz, _, _) = freebody::point(p, &st.y, k_touch);
    let (yg, zg) = (st.y[FB_Y], st.y[FB_Z]);
    let (vy, vz, w) = (st.y[FB_VY], st.y[FB_VZ], st.y[FB_W]);
    let rho_y = yg - py;
    let rho_z = zg - pz;
    let r = (rho_y * rho_y + rho_z * rho_z).sqrt();
    let alpha = (s * rho_y).atan2(rho_z);
    let omega = (theta * w + m * rho_y * vz) / (theta + m * rho_y * rho_y);
    let v_p = vy + omega * rho_z;
    let offset = st.fb_roll_offset();
    let roll = freebody::body_roll(st, &st.y);
    // The other wheel line's spring force (0 while it is clear of the road).
    let (_, pz_other, _, _) = freebody::point(p, &st.y, wheel_point(p, -s));
    let d_phi = freeze_landed_configuration(
        p,
        road,
        &mut st.y,
        s,
        freebody::wheel_line_normal(p, -pz, R::zero()),
        freebody::wheel_line_normal(p, -pz_other, R::zero()),
        R::zero(),
    );
    st.pivot_side = s;
    st.pivot_radius_m = r;
    st.pivot_inertia = theta;
    st.pivot_alpha_touch = alpha + s * (st.y[FB_PHI] + offset - d_phi);
    st.pivot_alpha0 = alpha;
    st.pivot_body_roll0 = roll;
    st.y[ALPHA] = alpha;
    st.y[ALPHA_D] = -s * omega;
    st.y[Y] = py;
    st.y[V] = v_p;
    st.phase = R::c(phase::LIFTED as f64);
}

/// Newton iterations of [`freeze_landed_configuration`] (the residual is piecewise smooth and
/// nearly linear in the roll: 3–4 reach f64 rounding on the bundled vehicles).
const LANDING_CONFIG_ITERATIONS: usize = 6;

/// The landing hand-over's road-contact configuration (docs/model.md §1.3, landing; (1.8)): moves
/// the frozen phase-1 configuration in `y` rigidly — every roll (`φ`, `φ_u,i`) by `Δφ`, every heave
/// (`z_s`, `z_u,i`) by `Δz`, so springs and bars keep their state — to the pose in which the loaded
/// side's tires carry `force` in total and the tires of the other side `s` (left for s = +1) carry
/// `force_other`: that side's wheel line's spring force, 0 while it is clear of the road, when its
/// deepest tire has the deflection `gap` (0: it just touches, the others clear; at a touch-down the
/// lifted pose's, of either sign). At a landing the forces are the wheel lines' `K δ` and `gap` is
/// 0: the tires start from the landing's actual deflections; at a touch-down `force` is the pivot's
/// normal force and `gap` the lifted side's ([`touch_down`]). Newton on `Δφ`, with `Δz(Δφ)` in
/// closed form (the other side clear) or by Newton on the convex, piecewise linear load of that
/// side (from where every tire is pressed in: monotone). Returns `Δφ`.
pub fn freeze_landed_configuration<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    y: &mut [R; N_DYN],
    s: R,
    force: R,
    force_other: R,
    gap: R,
) -> R {
    let n = p.axle_count();
    let lifted_left = s > R::zero();
    let j_in = s;
    let j_out = -s;
    let moved = |y: &[R; N_DYN], d_phi: R, d_z: R| {
        let mut m = *y;
        m[PHI] = m[PHI] + d_phi;
        m[ZS] = m[ZS] + d_z;
        for i in 0..n {
            m[phiu(i)] = m[phiu(i)] + d_phi;
            m[zu(i)] = m[zu(i)] + d_z;
        }
        m
    };
    // ∂(deflection)/∂Δφ of axle i's tires on side j: −(j t cos φ_u − e_u sin φ_u).
    let slope = |y: &[R; N_DYN], i: usize, j: R| {
        let a = &p.axles[i];
        let phu = y[phiu(i)];
        -(j * a.half_track_m * phu.cos() - a.unsprung_arm_m * phu.sin())
    };
    let mut k_side = R::zero();
    for a in &p.axles[..n] {
        k_side = k_side + a.tire_vertical_stiffness_npm * a.tires_per_side;
    }
    // Δz that gives the other side its load `force_other` (0: its deepest tire at deflection
    // `gap`), and its rate in Δφ.
    let heave = |yr: &[R; N_DYN]| {
        let mut dz = contact::tire_deflection(p, yr, road, 0, lifted_left);
        let mut ddz = slope(yr, 0, j_in);
        let mut d_min = dz;
        for i in 1..n {
            let d = contact::tire_deflection(p, yr, road, i, lifted_left);
            if d > dz {
                dz = d;
                ddz = slope(yr, i, j_in);
            }
            d_min = d_min.min(d);
        }
        dz = dz - gap;
        if force_other > R::zero() {
            // Σ_i k_i max(d_i − Δz, 0) = force_other: from every tire pressed in (the load there
            // is ≥ force_other), Newton moves monotonically onto the root of this convex function.
            dz = d_min - force_other / k_side;
            for _ in 0..LANDING_CONFIG_ITERATIONS {
                let (mut f, mut k_act, mut ks) = (-force_other, R::zero(), R::zero());
                for i in 0..n {
                    let a = &p.axles[i];
                    let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
                    let d = contact::tire_deflection(p, yr, road, i, lifted_left) - dz;
                    if d > R::zero() {
                        f = f + k * d;
                        k_act = k_act + k;
                        ks = ks + k * slope(yr, i, j_in);
                    }
                }
                if k_act > R::zero() {
                    dz = dz + f / k_act;
                    ddz = ks / k_act;
                }
            }
        }
        (dz, ddz)
    };
    let mut d_phi = R::zero();
    for _ in 0..LANDING_CONFIG_ITERATIONS {
        let yr = moved(y, d_phi, R::zero());
        let (dz, ddz) = heave(&yr);
        let yz = moved(y, d_phi, dz);
        let (mut g, mut gp) = (-force, R::zero());
        for i in 0..n {
            let a = &p.axles[i];
            let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
            let d = contact::tire_deflection(p, &yz, road, i, !lifted_left);
            if d > R::zero() {
                g = g + k * d;
                gp = gp + k * (slope(&yz, i, j_out) - ddz);
            }
        }
        // No loaded tire yet: the small-angle slope of the whole side, s·2t̄·K.
        if gp == R::zero() {
            gp = s * R::c(2.0) * p.mean_half_track_m * k_side;
        }
        d_phi = d_phi - g / gp;
    }
    let (dz, _) = heave(&moved(y, d_phi, R::zero()));
    *y = moved(y, d_phi, dz);
    d_phi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::AxleParams;

    fn car() -> Params<f64> {
        let mut p = Params::<f64>::default();
        p.n_axles = 2.0;
        p.sprung_mass_kg = 1000.0;
        p.sprung_cg_height_m = 0.6;
        p.sprung_roll_inertia_kgm2 = 250.0;
        p.sprung_pitch_inertia_kgm2 = 1400.0;
        p.yaw_inertia_kgm2 = 1600.0;
        p.gravity_mps2 = 9.81;
        for (i, x) in [1.2f64, -1.4].into_iter().enumerate() {
            p.axles[i] = AxleParams {
                x_m: x,
                half_track_m: 0.7,
                spring_half_spacing_m: 0.6,
                wheel_radius_m: 0.3,
                unsprung_mass_kg: 60.0,
                unsprung_roll_inertia_kgm2: 30.0,
                roll_centre_height_m: 0.1, // equal: one link height, so a rigid rotation is representable
                tires_per_side: 1.0,
                tire_vertical_stiffness_npm: 2e5,
                spring_rate_npm: 25_000.0,
                ..Default::default()
            };
        }
        p.finalize();
        p
    }

    #[test]
    fn lift_off_map_keeps_a_rigid_rotation_about_the_pivot() {
        // A phase-1 state moving as a rigid rotation ω about the right contact line (s = +1),
        // the contact points sliding at v_P, must map to α̇ = −s ω and the same v_P.
        let p = car();
        let s = 1.0;
        let (omega, v_p) = (1.3, -0.4);
        let mut y = [0.0; N_DYN];
        let w = p.total_weight_n;
        let (mut y_p, mut lever) = (0.0, 0.0);
        for a in &p.axles[..2] {
            let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w;
            y_p += share * (-s * a.half_track_m);
            lever += share * a.roll_centre_height_m;
        }
        y[V] = v_p - omega * lever;
        y[PHI_D] = omega;
        y[ZS_D] = -omega * y_p;
        for i in 0..2 {
            y[phiu_d(i)] = omega;
            y[zu_d(i)] = -omega * y_p;
        }
        let rv = rigid_view(&p, &y, s);
        assert!(
            (rv.alpha_d + s * omega).abs() < 1e-9 * omega,
            "α̇ = {}",
            rv.alpha_d
        );
        assert!((rv.v_p - v_p).abs() < 1e-12);
        assert!((rv.y_p - y_p).abs() < 1e-12);
        // Static geometry: r and α are the static tip radius and angle.
        assert!((rv.r - p.tip_radius_m).abs() < 1e-9);
        assert!((rv.alpha - p.tip_angle_rad).abs() < 1e-9);
    }
}
