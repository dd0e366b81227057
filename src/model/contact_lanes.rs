//! The road-contact phase in lanes: the RK4 step of `step::step` with the start-of-step recording
//! of `step::evaluate` and the per-step bookkeeping of `run::run_one` (calm count,
//! time-to-rollover warning, end of run), for a vehicle in road contact that stays there for the
//! step, over the phase-1 equations written once in [`contact::equations`]. Branches on a
//! vehicle's state are [`Lane::select`]s, so the same source runs one vehicle in `f64` or `f32`
//! and sixteen vehicles in lockstep in [`crate::model::lane::F32xN`] (`backend::cpu_simd`).
//!
//! Evaluated in `f64` the step is the reference's arithmetic operation for operation: tested to
//! give the same bits as `step::step` on contact steps (the unit tests below). What it leaves out
//! is never silently wrong: a step in which every tire of one side carries no load (a possible
//! lift-off, whose rules are the scalar path's), a fixed rollover angle reached, a non-finite or
//! diverged state, is reported in [`StepFlags::leave`], the lane's state is left as it was before
//! that step, and the vehicle continues on the scalar path from there (back into its lane once it
//! is in road contact or the lifted phase again, `model::lifted_lanes`: `backend::cpu_simd`). A
//! run with a curb takes the scalar path.

use crate::model::contact::{self, Aux, RoadLookup, Shape};
use crate::model::lane::Lane;
use crate::model::params::{Params, MAX_AXLES};
use crate::model::sanity::BOUNDS;
use crate::model::state::slot::*;
use crate::model::state::{State, N_DYN};

/// Per-vehicle inputs that are lookups, not arithmetic: the road under a tire
/// ([`RoadLookup`]) and the driver's steering-wheel angle (one lane at a time for
/// [`crate::model::lane::F32xN`]).
pub trait Inputs<L: Lane>: RoadLookup<L> {
    /// Steering-wheel angle at time `t` with fishhook stage `stage` and reversal time `t_rev`.
    fn swa(&self, t: L, stage: L, t_rev: L) -> L;
}

/// The [`Shape`] of one vehicle's lane group, or `None` when its run must take the scalar path
/// from the start (a curb, or an initial state outside road contact).
pub fn lane_shape(p: &Params<f64>, road: bool) -> Option<Shape> {
    if p.curb_active > 0.0 || p.init_height_m > 0.0 || p.init_roll_rad != 0.0 {
        return None;
    }
    Some(Shape::of(p, road))
}

/// What a lane did in a step.
#[derive(Clone, Copy, Debug)]
pub struct StepFlags<M> {
    /// The step needs the scalar path: the lane's state is still the one before the step, redo
    /// the step there.
    pub leave: M,
    /// The run is over (after this step): its outcome is in the state.
    pub done: M,
}

/// Per-run step limits, as reals: steps to `t_end`, most steps, calm steps to count as settled
/// (`run::step_count`, `run::step_limit`, `run::hold_steps`).
#[derive(Clone, Copy, Debug)]
pub struct Limits<L> {
    pub base: L,
    pub limit: L,
    pub hold: L,
}

/// The step's working memory (the four RK4 slopes, the stage state, the derivatives' side
/// outputs `A`: this phase's [`Aux`], the lifted phase's in `model::lifted_lanes`), kept by the
/// caller across steps: a step neither allocates nor clears it (every slot it reads it has
/// written first, or — the lifted phase's — left at the zero it starts as).
#[derive(Clone, Copy, Debug)]
pub struct Scratch<L, A = Aux<L>> {
    pub(crate) k: [[L; N_DYN]; 4],
    pub(crate) yt: [L; N_DYN],
    pub(crate) aux: A,
}

impl<L: Lane, A> Scratch<L, A> {
    /// Zero slopes and stage state, with the side outputs `aux`.
    pub(crate) fn with_aux(aux: A) -> Self {
        let z = L::zero();
        Scratch {
            k: [[z; N_DYN]; 4],
            yt: [z; N_DYN],
            aux,
        }
    }
}

impl<L: Lane> Scratch<L> {
    pub fn new() -> Self {
        let z = L::zero();
        Scratch::with_aux(Aux {
            fz: [z; 2 * MAX_AXLES],
            ay: z,
            ltr: z,
            curb_depth: z,
            curb_rate: z,
            curb_force: z,
            sc_body: (z, z),
            sc_axle: [(z, z); MAX_AXLES],
        })
    }
}

impl<L: Lane> Default for Scratch<L> {
    fn default() -> Self {
        Self::new()
    }
}

#[inline(always)]
fn sgn1<L: Lane>(x: L) -> L {
    // `if x >= 0 { 1 } else { -1 }`
    L::select(x.ge(L::zero()), L::one(), -L::one())
}

/// Eger's critical roll rate (`boundary::critical_roll_rate`).
#[inline(always)]
pub(crate) fn critical_roll_rate<L: Lane>(mass: L, inertia: L, radius: L, g: L, alpha: L) -> L {
    let (s, c) = alpha.sin_cos();
    let num = L::c(2.0) * mass * g * radius * (L::one() - c);
    let w = (num / (inertia + mass * radius * radius * s * s)).sqrt();
    L::select(alpha.le(L::zero()), L::zero(), w)
}

/// The boundary margin of the start-of-step evaluation: Eger's critical roll rate of the rigid
/// view about the outer contact line of side `sign(φ)` plus that view's `α̇`
/// (`step::rigid_view`, the parts the margin needs). `aux` is that of the evaluation of `y`: its
/// sines and cosines of the body's and axles' angles are the ones the margin needs.
#[inline(always)]
fn boundary_margin<L: Lane>(p: &Params<L>, n: usize, y: &[L; N_DYN], aux: &Aux<L>) -> L {
    let z = L::zero();
    let s = sgn1(y[PHI]);
    let m_tot = p.total_mass_kg;
    let j = -s;
    let ms = p.sprung_mass_kg;
    let es = p.sprung_arm_m;
    let (spsi, cpsi) = aux.sc_body;
    let mut bodies = [[z; 7]; MAX_AXLES + 1];
    bodies[0] = [
        ms,
        p.sprung_roll_inertia_kgm2,
        -es * spsi,
        p.roll_axis_height_m + y[ZS] + es * cpsi,
        y[V] - es * cpsi * y[PHI_D],
        y[ZS_D] - es * spsi * y[PHI_D],
        y[PHI_D],
    ];
    let mut y_p = z;
    let mut v_p = y[V];
    let w_tot = p.total_weight_n;
    for i in 0..n {
        let a = &p.axles[i];
        let phud = y[phiu_d(i)];
        let (su, cu) = aux.sc_axle[i];
        let eu = a.unsprung_arm_m;
        bodies[i + 1] = [
            a.unsprung_mass_kg,
            a.unsprung_roll_inertia_kgm2,
            -eu * su,
            a.roll_centre_height_m + y[zu(i)] + eu * cu,
            y[V] - eu * cu * phud,
            y[zu_d(i)] - eu * su * phud,
            phud,
        ];
        let share = (a.static_tire_load_left_n + a.static_tire_load_right_n) / w_tot;
        let hrc = a.roll_centre_height_m;
        let t = a.half_track_m;
        y_p = y_p + share * (j * t * cu + hrc * su);
        v_p = v_p + share * (hrc * cu - j * t * su) * phud;
    }
    let (mut yg, mut zg) = (z, z);
    for b in &bodies[..n + 1] {
        yg = yg + b[0] * b[2];
        zg = zg + b[0] * b[3];
    }
    yg = yg / m_tot;
    zg = zg / m_tot;
    let mut theta = z;
    let mut h_p = z;
    for b in &bodies[..n + 1] {
        let (dyg, dzg) = (b[2] - yg, b[3] - zg);
        theta = theta + b[1] + b[0] * (dyg * dyg + dzg * dzg);
        h_p = h_p + b[1] * b[6] + b[0] * ((b[2] - y_p) * b[5] - b[3] * (b[4] - v_p));
    }
    let dyp = yg - y_p;
    let r = (dyp * dyp + zg * zg).sqrt();
    let alpha = (s * dyp).atan2(zg);
    let omega = h_p / (theta + m_tot * r * r);
    let wc = critical_roll_rate(m_tot, theta, r, p.gravity_mps2, alpha);
    wc + -s * omega
}

/// The slots the road-contact phase integrates (the others stay as they are).
#[inline(always)]
fn contact_slots(n: usize) -> impl Iterator<Item = usize> {
    (X..=PID_F).chain(AXLE0..AXLE0 + PER_AXLE * n)
}

/// Whether `slot` is one of [`contact_slots`]`(n)`.
#[inline(always)]
fn is_contact_slot(slot: usize, n: usize) -> bool {
    slot <= PID_F || (AXLE0..AXLE0 + PER_AXLE * n).contains(&slot)
}

/// `*old = new` in the lanes not in `hold`. A plain function, not a closure: a closure was
/// compiled out of line (outside the AVX2 function, its vectors passed through memory) and
/// called once per slot per step.
#[inline(always)]
pub(crate) fn keep_if<L: Lane>(hold: L::Mask, old: &mut L, new: L) {
    *old = L::select(hold, *old, new);
}

/// What a lane step of either phase (this module's, `model::lifted_lanes`) hands to the
/// bookkeeping they share.
pub(crate) struct Record<L> {
    /// The fishhook's stage and reversal time after `step::update_maneuver`.
    pub stage: L,
    pub t_rev: L,
    /// The start-of-step evaluation's steering-wheel angle, lateral acceleration, LTR, boundary
    /// margin and body roll (`step::evaluate` with `record`).
    pub swa: L,
    pub ay: L,
    pub ltr: L,
    pub margin: L,
    pub roll: L,
    /// Calm steps after this step (`run::update_calm`).
    pub calm_steps: L,
    /// Body roll and roll rate of the new state (`run::update_ttr`).
    pub roll_new: L,
    pub rate_new: L,
}

/// The bookkeeping of a lane step that both phases share: `step::record_common`, the step count
/// and clock, `run::update_ttr` (the time to rollover with the roll rate held,
/// `run::time_to_rollover`) and `run::run_one`'s end (decided at or after t_end — calm long
/// enough — or the step limit), written to the lanes not in `hold`. Returns whether the run is
/// over after this step.
#[inline(always)]
pub(crate) fn record_and_count<L: Lane>(
    p: &Params<L>,
    lim: &Limits<L>,
    st: &mut State<L>,
    r: &Record<L>,
    hold: L::Mask,
) -> L::Mask {
    let z = L::zero();
    let t = st.t;
    let ltr_max = st.ltr_max.max(r.ltr.abs());
    let roll_max = st.roll_max.max(r.roll.abs());
    let ay_max = st.ay_max.max(r.ay.abs());
    let boundary_t = L::select(st.boundary_t.lt(z) & r.margin.lt(z), t, st.boundary_t);
    let steps = st.steps + L::one();
    let t_new = steps * p.dt_s;
    let threshold = L::select(
        p.rollover_angle_rad.gt(z),
        p.rollover_angle_rad,
        p.tip_angle_rad,
    );
    let (roll, rate) = (r.roll_new, r.rate_new);
    let a = roll.abs();
    let toward = L::select(roll.ge(z), rate, -rate);
    let ttr = L::select(
        a.ge(threshold),
        z,
        L::select(toward.gt(z), (threshold - a) / toward, L::c(-1.0)),
    );
    let warn = st.ttr_warning_t.lt(z) & ttr.ge(z) & ttr.lt(p.ttr_warning_s);
    let ttr_warning_t = L::select(warn, t_new, st.ttr_warning_t);
    let done = (steps.ge(lim.base) & r.calm_steps.ge(lim.hold)) | steps.ge(lim.limit);
    keep_if(hold, &mut st.maneuver_stage, r.stage);
    keep_if(hold, &mut st.maneuver_t_rev, r.t_rev);
    keep_if(hold, &mut st.swa, r.swa);
    keep_if(hold, &mut st.ay, r.ay);
    keep_if(hold, &mut st.ltr, r.ltr);
    keep_if(hold, &mut st.margin, r.margin);
    keep_if(hold, &mut st.ltr_max, ltr_max);
    keep_if(hold, &mut st.roll_max, roll_max);
    keep_if(hold, &mut st.ay_max, ay_max);
    keep_if(hold, &mut st.boundary_t, boundary_t);
    keep_if(hold, &mut st.steps, steps);
    keep_if(hold, &mut st.t, t_new);
    keep_if(hold, &mut st.calm_steps, r.calm_steps);
    keep_if(hold, &mut st.ttr_warning_t, ttr_warning_t);
    done
}

/// One step of a vehicle in road contact, then the per-step bookkeeping of `run::run_one`. The
/// new state is written only to the lanes that neither leave nor are in `held` (lanes of the
/// group in another phase, `model::lifted_lanes`: their state is left as it is and their flags
/// are meaningless): lanes in `leave` keep the state from before the step, from which the caller
/// continues them on the scalar path.
#[inline(always)]
pub fn step<L: Lane, I: Inputs<L>>(
    p: &Params<L>,
    sh: &Shape,
    inp: &I,
    lim: &Limits<L>,
    st: &mut State<L>,
    w: &mut Scratch<L>,
    held: L::Mask,
) -> StepFlags<L::Mask> {
    let z = L::zero();
    let n = sh.n_axles;
    let dt = p.dt_s;
    let t = st.t;
    // Fishhook: the reversal starts at the roll-angle peak once the first steer is held.
    let (mut stage, mut t_rev) = (st.maneuver_stage, st.maneuver_t_rev);
    if sh.fishhook {
        let t_held = p.steer_start_s + p.swa_amplitude_rad.abs() / p.steer_rate_rps;
        let rate = st.y[PHI_D] * p.swa_amplitude_rad.signum();
        let go = stage.eq(z) & t.ge(t_held) & rate.lt(p.fishhook_reversal_roll_rate_rps);
        stage = L::select(go, L::one(), stage);
        t_rev = L::select(go, t, t_rev);
    }
    let half = L::c(0.5);
    let mut leave = L::mask(false);
    let (mut swa0, mut ay0, mut ltr0, mut margin) = (z, z, z, z);
    let mut lift_off_t = st.lift_off_t;
    let mut fz0 = [z; 2 * MAX_AXLES];
    for s in 0..4 {
        let ts = match s {
            0 => t,
            1 | 2 => t + half * dt,
            _ => t + dt,
        };
        let swa = inp.swa(ts, stage, t_rev);
        let delta1 = swa / p.steering_ratio;
        let y = if s == 0 { &st.y } else { &w.yt };
        contact::equations(
            p,
            sh,
            y,
            delta1,
            inp,
            st.contact_v0[7],
            &mut w.k[s],
            &mut w.aux,
        );
        if s == 0 {
            // The recording evaluation (`step::evaluate` with `record`), and the switches of
            // `step::switch_phase` that this path leaves to the scalar one.
            // A side of which every tire carries no load may be off the road: `switch_phase`
            // judges it (with the tires' deflections) on the scalar path. A lone unloaded tire
            // stays in road contact, here as there; its run's lift-off time is recorded.
            let (mut left_off, mut right_off) = (L::mask(true), L::mask(true));
            let mut any_off = L::mask(false);
            for i in 0..n {
                let (l, r) = (w.aux.fz[2 * i].le(z), w.aux.fz[2 * i + 1].le(z));
                left_off = left_off & l;
                right_off = right_off & r;
                any_off = any_off | l | r;
            }
            leave = leave | left_off | right_off;
            lift_off_t = L::select(st.lift_off_t.lt(z) & any_off, t, st.lift_off_t);
            let fixed = p.rollover_angle_rad.gt(z);
            leave = leave | (fixed & st.y[PHI].abs().ge(p.rollover_angle_rad));
            swa0 = swa;
            ay0 = w.aux.ay;
            ltr0 = w.aux.ltr;
            fz0 = w.aux.fz;
            margin = boundary_margin(p, n, &st.y, &w.aux);
        }
        if s < 3 {
            let c = if s < 2 { half * dt } else { dt };
            for i in contact_slots(n) {
                w.yt[i] = c.madd(w.k[s][i], st.y[i]);
            }
        }
    }
    // The new state of the integrated slots, in `w.yt`.
    let sixth = dt / L::c(6.0);
    let two = L::c(2.0);
    let mut finite = L::mask(true);
    let k = &w.k;
    for i in contact_slots(n) {
        let v = sixth.madd(two.madd(k[1][i] + k[2][i], k[0][i]) + k[3][i], st.y[i]);
        finite = finite & v.is_finite();
        w.yt[i] = v;
    }
    let mut diverged = L::mask(false);
    for (slot, bound) in BOUNDS {
        let v = if is_contact_slot(slot, n) {
            w.yt[slot]
        } else {
            st.y[slot]
        };
        diverged = diverged | v.abs().gt(L::c(bound));
    }
    leave = leave | !finite | diverged;
    // run::update_calm (phase: contact)
    let (roll, rate) = (w.yt[PHI], w.yt[PHI_D]);
    let calm = margin.ge(z) & rate.abs().lt(p.settle_roll_rate_rps);
    let calm_steps = L::select(calm, st.calm_steps + L::one(), z);
    let rec = Record {
        stage,
        t_rev,
        swa: swa0,
        ay: ay0,
        ltr: ltr0,
        margin,
        roll: st.y[PHI],
        calm_steps,
        roll_new: roll,
        rate_new: rate,
    };
    // The lanes that stay take the new state.
    let hold = leave | held;
    let done = record_and_count(p, lim, st, &rec, hold);
    for i in contact_slots(n) {
        keep_if(hold, &mut st.y[i], w.yt[i]);
    }
    for (old, new) in st.fz.iter_mut().zip(fz0) {
        keep_if(hold, old, new);
    }
    keep_if(hold, &mut st.lift_off_t, lift_off_t);
    StepFlags { leave, done }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::RoadView;
    use crate::model::maneuver;
    use crate::model::params::{maneuver_kind, spring_kind};
    use crate::model::state::phase;
    use crate::model::tire::TireCoeffs;

    /// Scalar inputs: the reference's own lookups.
    struct Scalar<'a> {
        p: &'a Params<f64>,
        road: RoadView<'a, f64>,
    }

    impl RoadLookup<f64> for Scalar<'_> {
        fn height_slope(&self, left: bool, x: f64) -> (f64, f64) {
            self.road.sample(left, x)
        }
    }

    impl Inputs<f64> for Scalar<'_> {
        fn swa(&self, t: f64, stage: f64, t_rev: f64) -> f64 {
            maneuver::steering_wheel_angle(self.p, t, stage, t_rev)
        }
    }

    fn car() -> Params<f64> {
        use crate::model::params::AxleParams;
        let mut p = Params::<f64>::default();
        p.n_axles = 3.0;
        p.sprung_mass_kg = 1400.0;
        p.sprung_cg_height_m = 0.62;
        p.sprung_roll_inertia_kgm2 = 400.0;
        p.sprung_pitch_inertia_kgm2 = 2000.0;
        p.yaw_inertia_kgm2 = 2500.0;
        p.gravity_mps2 = 9.81;
        p.road_friction_scale = 1.1;
        p.rolling_resistance = 0.01;
        p.steering_ratio = 16.0;
        p.maneuver_kind = maneuver_kind::FISHHOOK as f64;
        p.swa_amplitude_rad = 60f64.to_radians();
        p.steer_start_s = 0.1;
        p.steer_rate_rps = 720f64.to_radians();
        p.fishhook_reversal_roll_rate_rps = 1.5f64.to_radians();
        p.dwell_s = 0.5;
        p.speed_mode = 0.0;
        p.speed_target_mps = 22.0;
        p.init_speed_mps = 22.0;
        p.pid_kp = 3000.0;
        p.pid_ki = 1500.0;
        p.pid_filter_s = 0.05;
        p.drive_force_max_n = 5000.0;
        p.dt_s = 1e-3;
        p.t_end_s = 3.0;
        p.settle_roll_rate_rps = 0.01;
        p.settle_hold_s = 0.5;
        p.ttr_warning_s = 1.0;
        p.tire = TireCoeffs::pac2002_example();
        for (i, x) in [1.2f64, -0.3, -1.4].into_iter().enumerate() {
            p.axles[i] = AxleParams {
                x_m: x,
                half_track_m: 0.75,
                spring_half_spacing_m: 0.6,
                wheel_radius_m: 0.31,
                unsprung_mass_kg: 50.0,
                unsprung_roll_inertia_kgm2: 25.0,
                roll_centre_height_m: 0.1 + 0.02 * i as f64,
                tires_per_side: 1.0,
                tire_vertical_stiffness_npm: 2e5,
                tire_vertical_damping_nspm: 300.0,
                spring_rate_npm: 30_000.0,
                damper_bump_nspm: 2500.0,
                damper_rebound_nspm: 3500.0,
                travel_limit_m: 0.01,
                limit_stiffness_length_m: 0.02,
                limit_damping_length_m: 0.03,
                arb_nmprad: 20_000.0,
                drive_share: 0.5,
                ackermann_ratio: if i == 1 { 0.3 } else { 0.0 },
                ..Default::default()
            };
        }
        p.axles[2].spring_kind = spring_kind::GAS as f64;
        p.axles[2].gas_p0_pa = 0.5e6;
        p.axles[2].gas_area_m2 = 0.004;
        p.axles[2].gas_volume_m3 = 0.002;
        p.axles[2].gas_exponent = 1.3;
        p.finalize();
        p
    }

    fn words_equal(a: &State<f64>, b: &State<f64>) -> bool {
        let (a, b): (&[f64], &[f64]) = (
            bytemuck::cast_slice(std::slice::from_ref(a)),
            bytemuck::cast_slice(std::slice::from_ref(b)),
        );
        a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// In f64, the lane step is the reference's step bit for bit, for every contact step up to the
    /// first one it hands to the scalar path (a rough road, a steered middle axle, a gas spring,
    /// the travel limit, the fishhook reversal, the PID and tires unloaded on the way).
    #[test]
    fn f64_lane_step_is_the_reference_step_bit_for_bit() {
        let p = car();
        let road_prof = crate::model::road::generate(
            &crate::model::road::RoadSpec::new(crate::model::road::RoadClass::C, 204.8, 0.1),
            7,
        );
        for rough in [false, true] {
            let road = if rough {
                RoadView {
                    left: &road_prof.left,
                    right: &road_prof.right,
                    dx: road_prof.dx_m,
                }
            } else {
                RoadView::flat()
            };
            let sh = lane_shape(&p, rough).unwrap();
            let mut w = Scratch::<f64>::new();
            let inp = Scalar { p: &p, road };
            let lim = Limits {
                base: crate::model::run::step_count(&p) as f64,
                limit: crate::model::run::step_limit(&p) as f64,
                hold: crate::model::run::hold_steps(&p),
            };
            let mut st = crate::model::step::initial_state_on_road(&p, &road);
            let (mut steps, mut left_lanes, mut partial) = (0, 0, 0);
            let mut over_limit = false;
            loop {
                let mut reference = st;
                crate::model::step::step(&p, &road, &mut reference);
                crate::model::run::update_calm(&p, &mut reference);
                crate::model::run::update_ttr(&p, &mut reference);
                let mut lane = st;
                let flags = step(&p, &sh, &inp, &lim, &mut lane, &mut w, false);
                if flags.leave {
                    assert!(
                        words_equal(&st, &lane),
                        "rough {rough}, step {steps}: a leaving lane's state was changed"
                    );
                    // As the backend does: this step on the scalar path, then back.
                    left_lanes += 1;
                    if reference.phase() != phase::CONTACT || reference.steps >= lim.limit {
                        break;
                    }
                    st = reference;
                    continue;
                }
                assert_eq!(reference.phase(), phase::CONTACT);
                let (a, b): (&[f64], &[f64]) = (
                    bytemuck::cast_slice(std::slice::from_ref(&reference)),
                    bytemuck::cast_slice(std::slice::from_ref(&lane)),
                );
                for (k, (x, y)) in a.iter().zip(b).enumerate() {
                    assert!(
                        x.to_bits() == y.to_bits() || (*x == 0.0 && *y == 0.0),
                        "rough {rough}, step {steps}: state word {k}: {x} vs {y}"
                    );
                }
                over_limit |= (0..3).any(|i| {
                    let a = &p.axles[i];
                    (0..2).any(|side| {
                        let j = if side == 0 { 1.0 } else { -1.0 };
                        let b = a.spring_half_spacing_m;
                        let top = lane.y[ZS] - a.x_m * lane.y[TH] + j * b * lane.y[PHI].sin();
                        let bot = lane.y[zu(i)] + j * b * lane.y[phiu(i)].sin();
                        (bot - top).abs() > a.travel_limit_m
                    })
                });
                let n = p.axle_count();
                partial += usize::from(lane.fz[..2 * n].iter().any(|f| *f <= 0.0));
                st = lane;
                steps += 1;
                if flags.done {
                    break;
                }
            }
            eprintln!(
                "rough {rough}: {steps} lane steps equal ({partial} with a tire unloaded), \
                 {left_lanes} on the scalar path"
            );
            // (This light test car hops on the rough road: many steps have a tire unloaded — they
            // stay in the lane, lift-off time included — and some a whole side, which go to the
            // scalar path; the steps that stay are compared.)
            if rough {
                assert!(
                    partial > 0 && st.lift_off_t >= 0.0,
                    "no lane step with a tire unloaded was compared"
                );
            }
            assert!(
                steps > 300,
                "rough {rough}: only {steps} lane steps compared ({left_lanes} left)"
            );
            assert!(
                over_limit,
                "rough {rough}: the travel limit was never reached"
            );
            assert!(
                st.maneuver_stage > 0.0,
                "rough {rough}: no fishhook reversal"
            );
        }
    }
}
