//! The one-side-lifted phase in lanes: the RK4 step of `step::step` with the start-of-step
//! recording of `step::evaluate` and the per-step bookkeeping of `run::run_one`, for a vehicle in
//! the lifted phase that stays there for the step, over the lifted equations written once in
//! [`lifted::equations`]. The companion of [`crate::model::contact_lanes`]: a lane group holds
//! vehicles in either phase (`backend::cpu_simd`), and a step of the group runs each phase's step
//! on its own lanes, the other lanes held.
//!
//! Evaluated in `f64` the step is the reference's arithmetic operation for operation (tested to
//! give its bits on lifted steps: `tests/gpu/cpu_simd.rs`). Every switch of
//! `step::switch_phase` out of the lifted phase, and every step that could take one, is left to
//! the scalar path, reported in [`StepFlags::leave`] with the lane's state as it was before the
//! step: a tip over (α ≤ 0, or the fixed rollover angle), Painlevé's sticking impact, a pivot
//! that pulls (N < 0: a possible take-off), a touch-down (α ≥ α_td while falling back), a
//! non-finite or diverged state. Runs with a curb never reach the lanes.

use crate::model::contact_lanes::{
    self, critical_roll_rate, keep_if, record_and_count, Inputs, Limits, Record, StepFlags,
};
use crate::model::lane::Lane;
use crate::model::lifted::{self, CurbTerms, LiftedAux, LiftedShape};
use crate::model::params::{Params, MAX_AXLES};
use crate::model::sanity::BOUNDS;
use crate::model::state::slot::*;
use crate::model::state::{State, N_DYN};

/// The step's working memory ([`contact_lanes::Scratch`] with the lifted phase's side outputs).
/// The lifted equations write the lifted slots of a slope and no other, so the other slots stay
/// the zeros they start as — the reference's zeroed derivative (`step::evaluate`) — and every
/// slot is integrated as the reference integrates it.
pub type Scratch<L> = contact_lanes::Scratch<L, LiftedAux<L>>;

impl<L: Lane> Scratch<L> {
    pub fn new() -> Self {
        let z = L::zero();
        Scratch::with_aux(LiftedAux {
            normal: z,
            ay: z,
            fz_axle: [z; MAX_AXLES],
            curb_depth: z,
            curb_rate: z,
            stick: z,
            painleve: z,
        })
    }
}

impl<L: Lane> Default for Scratch<L> {
    fn default() -> Self {
        Self::new()
    }
}

/// One step of a vehicle in the lifted phase, then the per-step bookkeeping of `run::run_one`.
/// The new state is written only to the lanes that neither leave nor are in `held` (the lanes of
/// the group in another phase, whose state this step leaves as it is and whose flags are
/// meaningless); lanes in `leave` keep the state from before the step, from which the caller
/// continues them on the scalar path.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn step<L: Lane, I: Inputs<L>>(
    p: &Params<L>,
    sh: &LiftedShape,
    inp: &I,
    lim: &Limits<L>,
    st: &mut State<L>,
    w: &mut Scratch<L>,
    held: L::Mask,
    fishhook: bool,
) -> StepFlags<L::Mask> {
    let z = L::zero();
    let dt = p.dt_s;
    let t = st.t;
    let s = st.pivot_side;
    // Fishhook (`step::update_maneuver`): the reversal starts at the roll-angle peak, the roll
    // rate being the rigid rotation's (`lifted::roll_rate`).
    let (mut stage, mut t_rev) = (st.maneuver_stage, st.maneuver_t_rev);
    if fishhook {
        let t_held = p.steer_start_s + p.swa_amplitude_rad.abs() / p.steer_rate_rps;
        let rate = -s * st.y[ALPHA_D] * p.swa_amplitude_rad.signum();
        let go = stage.eq(z) & t.ge(t_held) & rate.lt(p.fishhook_reversal_roll_rate_rps);
        stage = L::select(go, L::one(), stage);
        t_rev = L::select(go, t, t_rev);
    }
    let half = L::c(0.5);
    let no_curb = CurbTerms {
        fc: z,
        hc_fc: z,
        mz: z,
    };
    let mut leave = L::mask(false);
    let (mut swa0, mut ay0, mut normal0, mut margin, mut roll0) = (z, z, z, z, z);
    let mut fz0 = [z; MAX_AXLES];
    for k in 0..4 {
        let ts = match k {
            0 => t,
            1 | 2 => t + half * dt,
            _ => t + dt,
        };
        let swa = inp.swa(ts, stage, t_rev);
        let delta1 = swa / p.steering_ratio;
        let y = if k == 0 { &st.y } else { &w.yt };
        lifted::equations(p, sh, st, y, delta1, no_curb, &mut w.k[k], &mut w.aux);
        if k == 0 {
            // The recording evaluation (`step::evaluate` with `record`), then the switches of
            // `step::switch_phase` (lifted), each left to the scalar path.
            let y = &st.y;
            swa0 = swa;
            ay0 = w.aux.ay;
            normal0 = w.aux.normal;
            fz0 = w.aux.fz_axle;
            roll0 = lifted::body_roll(st, y);
            let wc = critical_roll_rate(
                p.total_mass_kg,
                st.pivot_inertia,
                st.pivot_radius_m,
                p.gravity_mps2,
                y[ALPHA],
            );
            margin = wc + y[ALPHA_D];
            let fixed = p.rollover_angle_rad.gt(z);
            let tipped = (fixed & roll0.abs().ge(p.rollover_angle_rad)) | (!fixed & y[ALPHA].le(z));
            let painleve = w.aux.painleve.gt(z) & y[V].ne(z);
            let pulls = normal0.lt(z);
            let touches = y[ALPHA].ge(st.pivot_alpha_touch) & y[ALPHA_D].gt(z);
            leave = tipped | painleve | pulls | touches;
        }
        if k < 3 {
            let c = if k < 2 { half * dt } else { dt };
            for i in 0..N_DYN {
                w.yt[i] = c.madd(w.k[k][i], st.y[i]);
            }
        }
    }
    // The new state, every slot (those the phase does not integrate keep their value, as in the
    // reference's RK4 over a zero slope).
    let sixth = dt / L::c(6.0);
    let two = L::c(2.0);
    let mut finite = L::mask(true);
    let kk = &w.k;
    for i in 0..N_DYN {
        let v = sixth.madd(two.madd(kk[1][i] + kk[2][i], kk[0][i]) + kk[3][i], st.y[i]);
        finite = finite & v.is_finite();
        w.yt[i] = v;
    }
    let mut diverged = L::mask(false);
    for (slot, bound) in BOUNDS {
        diverged = diverged | w.yt[slot].abs().gt(L::c(bound));
    }
    leave = leave | !finite | diverged;
    // The lanes that stay take the new state.
    let hold = leave | held;
    for i in 0..N_DYN {
        keep_if(hold, &mut st.y[i], w.yt[i]);
    }
    // All load on the pivot side: right (s = +1) carries it, the left side none.
    let right = s.gt(z);
    for i in 0..sh.n_axles {
        let (l, r) = (L::select(right, z, fz0[i]), L::select(right, fz0[i], z));
        keep_if(hold, &mut st.fz[2 * i], l);
        keep_if(hold, &mut st.fz[2 * i + 1], r);
    }
    // `y_normal_store`, and `store_curb_approach` without a curb.
    keep_if(hold, &mut st._pad[0], normal0);
    keep_if(hold, &mut st.contact_v0[7], z);
    // The LTR of a lifted vehicle is ±1; never calm out of road contact (`run::update_calm`);
    // the time to rollover from the rigid rotation's roll and rate at the new state.
    let rec = Record {
        stage,
        t_rev,
        swa: swa0,
        ay: ay0,
        ltr: s,
        margin,
        roll: roll0,
        calm_steps: z,
        roll_new: st.pivot_body_roll0 + s * (st.pivot_alpha0 - w.yt[ALPHA]),
        rate_new: -s * w.yt[ALPHA_D],
    };
    let done = record_and_count(p, lim, st, &rec, hold);
    StepFlags { leave, done }
}
