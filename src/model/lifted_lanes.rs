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

use crate::model::contact_lanes::{critical_roll_rate, Inputs, Limits, StepFlags};
use crate::model::lane::Lane;
use crate::model::lifted::{self, CurbTerms, LiftedAux, LiftedShape};
use crate::model::params::{Params, MAX_AXLES};
use crate::model::sanity::BOUNDS;
use crate::model::state::slot::*;
use crate::model::state::{State, N_DYN};

/// The step's working memory (the four RK4 slopes, the stage state, the derivatives' side
/// outputs), kept by the caller across steps. The lifted equations write the lifted slots of a
/// slope and no other, so the other slots stay the zeros they start as — the reference's zeroed
/// derivative (`step::evaluate`) — and every slot is integrated as the reference integrates it.
#[derive(Clone, Copy, Debug)]
pub struct Scratch<L> {
    k: [[L; N_DYN]; 4],
    yt: [L; N_DYN],
    aux: LiftedAux<L>,
}

impl<L: Lane> Scratch<L> {
    pub fn new() -> Self {
        let z = L::zero();
        Scratch {
            k: [[z; N_DYN]; 4],
            yt: [z; N_DYN],
            aux: LiftedAux {
                normal: z,
                ay: z,
                fz_axle: [z; MAX_AXLES],
                curb_depth: z,
                curb_rate: z,
                stick: z,
                painleve: z,
            },
        }
    }
}

impl<L: Lane> Default for Scratch<L> {
    fn default() -> Self {
        Self::new()
    }
}

#[inline(always)]
fn keep_if<L: Lane>(hold: L::Mask, old: &mut L, new: L) {
    *old = L::select(hold, *old, new);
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
    // The record's bookkeeping (`step::record_common`): the LTR of a lifted vehicle is ±1.
    let ltr0 = s;
    let ltr_max = st.ltr_max.max(ltr0.abs());
    let roll_max = st.roll_max.max(roll0.abs());
    let ay_max = st.ay_max.max(ay0.abs());
    let boundary_t = L::select(st.boundary_t.lt(z) & margin.lt(z), t, st.boundary_t);
    let steps = st.steps + L::one();
    let t_new = steps * dt;
    // run::update_calm: never calm out of road contact.
    let calm_steps = z;
    // run::update_ttr at the new state.
    let roll = st.pivot_body_roll0 + s * (st.pivot_alpha0 - w.yt[ALPHA]);
    let rate = -s * w.yt[ALPHA_D];
    let threshold = L::select(
        p.rollover_angle_rad.gt(z),
        p.rollover_angle_rad,
        p.tip_angle_rad,
    );
    let a = roll.abs();
    let toward = L::select(roll.ge(z), rate, -rate);
    let ttr = L::select(
        a.ge(threshold),
        z,
        L::select(toward.gt(z), (threshold - a) / toward, L::c(-1.0)),
    );
    let warn = st.ttr_warning_t.lt(z) & ttr.ge(z) & ttr.lt(p.ttr_warning_s);
    let ttr_warning_t = L::select(warn, t_new, st.ttr_warning_t);
    // run::run_one's end: at or after t_end only when calm (never here), or the step limit.
    let done = (steps.ge(lim.base) & calm_steps.ge(lim.hold)) | steps.ge(lim.limit);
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
    keep_if(hold, &mut st.maneuver_stage, stage);
    keep_if(hold, &mut st.maneuver_t_rev, t_rev);
    keep_if(hold, &mut st.swa, swa0);
    keep_if(hold, &mut st.ay, ay0);
    keep_if(hold, &mut st.ltr, ltr0);
    keep_if(hold, &mut st.margin, margin);
    // `y_normal_store`, and `store_curb_approach` without a curb.
    keep_if(hold, &mut st._pad[0], normal0);
    keep_if(hold, &mut st.contact_v0[7], z);
    keep_if(hold, &mut st.ltr_max, ltr_max);
    keep_if(hold, &mut st.roll_max, roll_max);
    keep_if(hold, &mut st.ay_max, ay_max);
    keep_if(hold, &mut st.boundary_t, boundary_t);
    keep_if(hold, &mut st.steps, steps);
    keep_if(hold, &mut st.t, t_new);
    keep_if(hold, &mut st.calm_steps, calm_steps);
    keep_if(hold, &mut st.ttr_warning_t, ttr_warning_t);
    StepFlags { leave, done }
}
