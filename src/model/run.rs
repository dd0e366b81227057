//! One whole vehicle run: integrate from the initial state to `t_end` and report its outcomes
//! ([`Outcome`]: the `runs.csv` columns), or the time history (`trace`).

use crate::model::contact::RoadView;
use crate::model::params::Params;
use crate::model::state::{phase, slot, status, State};
use crate::model::step::{body_roll, initial_state_on_road, roll_rate, step};
use crate::model::Real;

/// Per-run outcomes. Times are `None` when the event never happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Maximum |LTR|.
    pub ltr_max: f64,
    /// Maximum |body roll|, deg.
    pub roll_max_deg: f64,
    /// Maximum |lateral acceleration|, m/s².
    pub ay_max_mps2: f64,
    /// Time of the first wheel lift-off (any tire unloaded), s.
    pub lift_off_s: Option<f64>,
    /// Whether the vehicle rolled over.
    pub rollover: bool,
    /// Rollover time, s.
    pub rollover_s: Option<f64>,
    /// First time the state was beyond Eger's stability boundary, s.
    pub boundary_s: Option<f64>,
    /// Quarter turns reached (only when the rollover is followed).
    pub quarter_turns: Option<u32>,
    /// Final phase (`state::phase`).
    pub phase: u32,
    /// `ok`, `non_finite` or `diverged` (`state::status`).
    pub status: u32,
    /// Time the run went non-finite or diverged, s.
    pub non_finite_s: Option<f64>,
    /// Undecided: neither rolled over nor settled (calm for `settle_hold_s`, see
    /// [`update_calm`]) by the end of its continuation; no verdict, never counted as safe.
    pub undecided: bool,
    /// The run's time step, s (times are multiples of it).
    pub dt_s: f64,
    /// First time the predicted time to rollover fell below `ttr_warning_s`, s.
    pub ttr_warning_s: Option<f64>,
    /// The run's vehicle: static stability factor T/(2h) and static tip angle, deg — set by the
    /// sweep when runs' vehicles differ (sampled or swept parameters), else `None`.
    pub vehicle_ssf: Option<(f64, f64)>,
    /// First wheel–road contact after a flight (an airborne release or a take-off): the first
    /// landing, s.
    pub wheel_contact_s: Option<f64>,
    /// First body-corner or roof / roll-cage contact with the road, s.
    pub body_contact_s: Option<f64>,
    /// First roof / roll-cage contact with the road, s.
    pub cage_contact_s: Option<f64>,
}

/// Decimals of a time step: the fewest (up to 9) that write `dt` exactly, up to f32 rounding
/// (0.001 s, f64 or f32: 3); `None` for a step with no short decimal form.
pub fn dt_decimals(dt: f64) -> Option<i32> {
    (0..=9).find(|&d| {
        let x = dt * 10f64.powi(d);
        x.round() >= 1.0 && (x - x.round()).abs() <= 1e-6 * x
    })
}

/// The clock at step `k`: `k · dt` as the number with `dt`'s decimals (23 304 steps of 0.001 s
/// are 23.304, not the 23.304000000000002 of the product, nor f32's 23.30400085449219); the
/// product itself for a step with no short decimal form.
pub fn clock_s(k: f64, dt: f64) -> f64 {
    match dt_decimals(dt) {
        Some(d) => {
            let scale = 10f64.powi(d);
            k * (dt * scale).round() / scale
        }
        None => k * dt,
    }
}

/// A run's time `t` (`steps · dt` in the run's real type) written as [`clock_s`] of its step.
pub fn snap_time(t: f64, dt: f64) -> f64 {
    clock_s((t / dt).round(), dt)
}

impl Outcome {
    /// The outcome recorded in a state (times snapped to their steps, [`snap_time`]).
    pub fn from_state<R: Real>(p: &Params<R>, st: &State<R>) -> Self {
        let dt = p.dt_s.f64();
        let time = |x: R| {
            if x < R::zero() {
                None
            } else {
                Some(snap_time(x.f64(), dt))
            }
        };
        let follow = p.follow_rollover > R::zero();
        let rolled = st.rollover_t >= R::zero();
        Outcome {
            ltr_max: st.ltr_max.f64(),
            roll_max_deg: st.roll_max.f64().to_degrees(),
            ay_max_mps2: st.ay_max.f64(),
            lift_off_s: time(st.lift_off_t),
            rollover: rolled,
            rollover_s: time(st.rollover_t),
            boundary_s: time(st.boundary_t),
            quarter_turns: if follow {
                Some((st.fb_roll_max.f64() / std::f64::consts::FRAC_PI_2).floor() as u32)
            } else {
                None
            },
            phase: st.phase(),
            status: st.status.f64() as u32,
            non_finite_s: time(st.non_finite_t),
            undecided: !decided(p, st),
            dt_s: dt,
            ttr_warning_s: time(st.ttr_warning_t),
            vehicle_ssf: None,
            wheel_contact_s: time(st.wheel_contact_t),
            body_contact_s: time(st.body_contact_t),
            cage_contact_s: time(st.cage_contact_t),
        }
    }

    /// Warning lead time: rollover time minus the first boundary crossing, s.
    pub fn warning_lead_s(&self) -> Option<f64> {
        match (self.rollover_s, self.boundary_s) {
            (Some(r), Some(b)) => Some(snap_time(r - b, self.dt_s)),
            _ => None,
        }
    }

    /// TTR warning lead time: rollover time minus the first TTR warning, s.
    pub fn ttr_lead_s(&self) -> Option<f64> {
        match (self.rollover_s, self.ttr_warning_s) {
            (Some(r), Some(w)) => Some(snap_time(r - w, self.dt_s)),
            _ => None,
        }
    }

    /// `ok` / `non_finite` / `diverged` (beyond the state sanity bound, `model::sanity`).
    pub fn status_name(&self) -> &'static str {
        match self.status {
            status::OK => "ok",
            status::DIVERGED => "diverged",
            _ => "non_finite",
        }
    }
}

/// Number of steps of a run to `t_end`.
pub fn step_count<R: Real>(p: &Params<R>) -> usize {
    (p.t_end_s.f64() / p.dt_s.f64()).round() as usize
}

/// Most steps of a run: to `t_end` and the longest continuation after it (`settle_max_s`).
pub fn step_limit<R: Real>(p: &Params<R>) -> usize {
    step_count(p) + (p.settle_max_s.f64() / p.dt_s.f64()).round() as usize
}

/// Consecutive calm steps a run needs to count as settled (`settle_hold_s / dt`, rounded half up
/// as `floor(x + 0.5)`, the same in WGSL, whose `round` rounds half to even).
#[inline]
pub fn hold_steps<R: Real>(p: &Params<R>) -> R {
    (p.settle_hold_s / p.dt_s + R::c(0.5)).floor()
}

/// Whether a run no longer changes (rolled and frozen, or non-finite).
#[inline]
pub fn finished<R: Real>(p: &Params<R>, st: &State<R>) -> bool {
    st.status != R::zero() || (st.phase() == phase::ROLLED && p.follow_rollover <= R::zero())
}

/// Counts the calm steps after a step: calm is road contact (phase 0: both sides on the road),
/// inside Eger's stability boundary (the margin of the step's start-of-step evaluation ≥ 0) and
/// |body roll rate| below `settle_roll_rate_rps` at the step's end. Any other step resets the
/// count. Mirrored by `update_calm` in `shaders/integrate.wgsl`.
#[inline]
pub fn update_calm<R: Real>(p: &Params<R>, st: &mut State<R>) {
    let calm = st.phase() == phase::CONTACT
        && st.margin >= R::zero()
        && roll_rate(p, st).abs() < p.settle_roll_rate_rps;
    st.calm_steps = if calm {
        st.calm_steps + R::one()
    } else {
        R::zero()
    };
}

/// Roll angle at which a run counts as rolled over: `rollover_angle_rad`, or the static tip
/// angle when that is 0.
#[inline]
pub fn rollover_threshold<R: Real>(p: &Params<R>) -> R {
    if p.rollover_angle_rad > R::zero() {
        p.rollover_angle_rad
    } else {
        p.tip_angle_rad
    }
}

/// Predictive time to rollover (TTR, the warning metric of Chen & Peng 1999), s: the time until
/// |roll| reaches `threshold` predicted from the current roll angle and roll rate with the roll
/// rate held (the kinematic, first-order prediction): `(φ_th − |φ|)/|φ̇|` while the roll grows,
/// 0 at or past the threshold, and −1 ("none": no rollover predicted) while it shrinks or stands
/// still.
#[inline]
pub fn time_to_rollover<R: Real>(roll: R, rate: R, threshold: R) -> R {
    let a = roll.abs();
    if a >= threshold {
        return R::zero();
    }
    let toward = if roll >= R::zero() { rate } else { -rate };
    if toward > R::zero() {
        (threshold - a) / toward
    } else {
        R::c(-1.0)
    }
}

/// Records the first time the run's TTR fell below `ttr_warning_s` (after each step; mirrored by
/// `update_ttr` in `shaders/integrate.wgsl`).
#[inline]
pub fn update_ttr<R: Real>(p: &Params<R>, st: &mut State<R>) {
    if st.ttr_warning_t >= R::zero() || st.phase() == phase::ROLLED {
        return;
    }
    let ttr = time_to_rollover(body_roll(st), roll_rate(p, st), rollover_threshold(p));
    if ttr >= R::zero() && ttr < p.ttr_warning_s {
        st.ttr_warning_t = st.t;
    }
}

/// Whether a run that has reached `t_end` has its verdict: it rolled over, went non-finite, or has
/// been calm for the last `settle_hold_s` (see [`update_calm`]).
#[inline]
pub fn decided<R: Real>(p: &Params<R>, st: &State<R>) -> bool {
    st.status != R::zero() || st.rollover_t >= R::zero() || st.calm_steps >= hold_steps(p)
}

/// Runs one vehicle and returns its outcome. The run ends at `t_end` when it is decided there
/// ([`decided`]); otherwise it is continued until it is, for at most `settle_max_s` more; a run
/// still undecided then has [`Outcome::undecided`] set (never a verdict of "safe").
pub fn run_one<R: Real>(p: &Params<R>, road: &RoadView<R>) -> Outcome {
    run_from(p, road, initial_state_on_road(p, road), 0)
}

/// Continues a run from its state `st` after `k0` steps, exactly as [`run_one`] would have from
/// there (the SIMD path hands a vehicle over with the state before the step it cannot take).
pub fn run_from<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    mut st: State<R>,
    k0: usize,
) -> Outcome {
    match run_until(p, road, &mut st, k0, |_| false) {
        Some(o) => o,
        None => unreachable!("a run that is never handed back ends with an outcome"),
    }
}

/// [`run_from`]'s loop, which also hands the run back after any step at which `resume(st)` holds
/// and the run goes on (not finished, not decided at or after `t_end`, not at its step limit):
/// `None` then, `st` the state after that step, from which the caller continues the run exactly
/// as this loop would have (the SIMD path takes a vehicle back into its lane once it is in road
/// contact again). `Some(outcome)` when the run ended first.
pub fn run_until<R: Real>(
    p: &Params<R>,
    road: &RoadView<R>,
    st: &mut State<R>,
    k0: usize,
    resume: impl Fn(&State<R>) -> bool,
) -> Option<Outcome> {
    let base = step_count(p);
    let limit = step_limit(p);
    for k in k0..limit {
        step(p, road, st);
        update_calm(p, st);
        update_ttr(p, st);
        if finished(p, st) || (k + 1 >= base && decided(p, st)) {
            break;
        }
        if k + 1 < limit && resume(st) {
            return None;
        }
    }
    Some(Outcome::from_state(p, st))
}

/// One row of a time history: every column at one instant `t_s` (the state there and the
/// quantities of the model evaluated at that state).
#[derive(Clone, Debug)]
pub struct TraceRow {
    /// Steps from the start (`t_s = step · dt`).
    pub step: u64,
    pub t_s: f64,
    pub speed_mps: f64,
    pub swa_deg: f64,
    pub ay_mps2: f64,
    pub yaw_rate_rps: f64,
    pub roll_deg: f64,
    pub roll_rate_dps: f64,
    pub ltr: f64,
    pub boundary_margin: f64,
    /// Predicted time to rollover ([`time_to_rollover`]), s; `None` while the roll does not grow.
    pub ttr_s: Option<f64>,
    pub phase: u32,
    /// Vertical load per axle side, N: `[left0, right0, left1, …]` for the axles in use.
    pub fz_n: Vec<f64>,
}

/// Longest time to rollover `trace` writes, s: beyond it the prediction (a roll rate held that
/// long) means nothing, and the column is empty.
pub const TTR_HORIZON_S: f64 = 10.0;

/// [`time_to_rollover`] as an option (`None`: the roll does not grow, or not within
/// [`TTR_HORIZON_S`]).
pub fn ttr_of(roll_rad: f64, rate_rps: f64, threshold_rad: f64) -> Option<f64> {
    let t = time_to_rollover(roll_rad, rate_rps, threshold_rad);
    (0.0..=TTR_HORIZON_S).contains(&t).then_some(t)
}

/// The row of the instant `before` is at: its kinematics, and the quantities that the step
/// starting there evaluated (`after` is the state after that step: its `ay`, `ltr`, `margin`,
/// `fz`, `swa` and phase are those of the start-of-step evaluation, after any phase switch).
fn row_at<R: Real>(p: &Params<R>, before: &State<R>, after: &State<R>) -> TraceRow {
    let n = p.axle_count();
    TraceRow {
        step: before.steps.f64() as u64,
        t_s: clock_s(before.steps.f64(), p.dt_s.f64()),
        speed_mps: before.y[slot::U].f64(),
        swa_deg: after.swa.f64().to_degrees(),
        ay_mps2: after.ay.f64(),
        yaw_rate_rps: before.y[slot::R].f64(),
        roll_deg: body_roll(before).f64().to_degrees(),
        roll_rate_dps: roll_rate(p, before).f64().to_degrees(),
        ltr: after.ltr.f64(),
        boundary_margin: after.margin.f64(),
        ttr_s: ttr_of(
            body_roll(before).f64(),
            roll_rate(p, before).f64(),
            rollover_threshold(p).f64(),
        ),
        phase: after.phase(),
        fz_n: after.fz[..2 * n].iter().map(|f| f.f64()).collect(),
    }
}

/// Runs one vehicle as [`run_one`] does and records its history: the initial state as the first
/// row, then the state every `every` steps, and the final state (once: it replaces the row of its
/// instant when that is already there — a multiple of `every`, or a frozen run whose last step did
/// not advance the clock). Each row is one instant: the quantities of the final row come from one
/// more evaluation of the final state (a step on a copy, discarded).
pub fn trace<R: Real>(p: &Params<R>, road: &RoadView<R>, every: usize) -> (Vec<TraceRow>, Outcome) {
    let mut st = initial_state_on_road(p, road);
    let mut rows: Vec<TraceRow> = Vec::new();
    let every = every.max(1) as u64;
    let base = step_count(p);
    for k in 0..step_limit(p) {
        let before = st;
        step(p, road, &mut st);
        if (before.steps.f64() as u64) % every == 0 {
            rows.push(row_at(p, &before, &st));
        }
        update_calm(p, &mut st);
        update_ttr(p, &mut st);
        if finished(p, &st) || (k + 1 >= base && decided(p, &st)) {
            break;
        }
    }
    let mut probe = st;
    step(p, road, &mut probe);
    let last = row_at(p, &st, &probe);
    match rows.last_mut() {
        // A frozen run's last step did not advance the clock: its final state (after the switch
        // to `rolled`) is that instant's row.
        Some(r) if r.step == last.step => *r = last,
        _ => rows.push(last),
    }
    (rows, Outcome::from_state(p, &st))
}
