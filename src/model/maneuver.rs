//! Driver inputs: steering-wheel angle vs time and the PID speed controller of the
//! heavy-duty paper.
//!
//! Maneuvers: ramp-and-hold (heavy-duty paper fig. 13), J-turn, NHTSA fishhook (steer at a fixed
//! rate to the amplitude, hold until the roll rate falls under a threshold — the roll-angle peak —,
//! reverse at the same rate to the negative amplitude, hold, return to zero), sine-with-dwell
//! (FMVSS 126: 0.7 Hz, dwell at the second peak) and a piecewise-linear table.

use crate::model::lane;
use crate::model::params::{maneuver_kind as mk, Params, MAX_TABLE};
use crate::model::Real;

/// Steering-wheel angle (rad) at time `t` for the given fishhook stage / reversal time.
#[inline]
pub fn steering_wheel_angle<R: Real>(p: &Params<R>, t: R, stage: R, t_rev: R) -> R {
    let kind = p.maneuver_kind.f64() as u32;
    let a = p.swa_amplitude_rad;
    let tau = t - p.steer_start_s;
    if tau <= R::zero() && kind != mk::TABLE {
        return R::zero();
    }
    let rate = p.steer_rate_rps;
    match kind {
        mk::RAMP_HOLD | mk::J_TURN => {
            let ramp = rate * tau;
            if a >= R::zero() {
                ramp.min(a)
            } else {
                (-ramp).max(a)
            }
        }
        mk::FISHHOOK => {
            let sgn = a.signum();
            let amp = a.abs();
            if stage < R::c(0.5) {
                sgn * (rate * tau).min(amp)
            } else {
                // Reversal from +amp to -amp at `rate`, hold `dwell_s`, then back to zero at `rate`.
                let tr = t - t_rev;
                let swing = R::c(2.0) * amp / rate;
                let hold_end = swing + p.dwell_s;
                let v = if tr < swing {
                    amp - rate * tr
                } else if tr < hold_end {
                    -amp
                } else {
                    (-amp + rate * (tr - hold_end)).min(R::zero())
                };
                sgn * v
            }
        }
        mk::SINE_DWELL => {
            let w = R::c(2.0) * R::PI() * p.sine_frequency_hz;
            let period = R::one() / p.sine_frequency_hz;
            let t_peak2 = R::c(0.75) * period;
            if tau < t_peak2 {
                a * (w * tau).sin()
            } else if tau < t_peak2 + p.dwell_s {
                -a
            } else if tau < period + p.dwell_s {
                a * (w * (tau - p.dwell_s)).sin()
            } else {
                R::zero()
            }
        }
        mk::TABLE => table(p, t),
        _ => R::zero(),
    }
}

/// Piecewise-linear interpolation of the steering table (held constant outside its range).
fn table<R: Real>(p: &Params<R>, t: R) -> R {
    let n = (p.table_len.f64() as usize).min(MAX_TABLE);
    if n == 0 {
        return R::zero();
    }
    if t <= p.table_t_s[0] {
        return p.table_swa_rad[0];
    }
    for k in 1..n {
        if t <= p.table_t_s[k] {
            let (t0, t1) = (p.table_t_s[k - 1], p.table_t_s[k]);
            let (a0, a1) = (p.table_swa_rad[k - 1], p.table_swa_rad[k]);
            let w = (t - t0) / (t1 - t0).max(R::c(1e-9));
            return a0 + (a1 - a0) * w;
        }
    }
    p.table_swa_rad[n - 1]
}

/// First-axle road-wheel angle, rad, from the steering-wheel angle.
#[inline(always)]
pub fn road_wheel_angle<R: Real>(p: &Params<R>, swa: R) -> R {
    swa / p.steering_ratio
}

/// Road-wheel angle of axle `i` by Ackermann geometry: `tan δ_i = ratio_i · tan δ_1`.
#[inline(always)]
pub fn axle_steer<L: lane::Lane>(ratio: L, delta1: L) -> L {
    (ratio * delta1.tan()).atan()
}

/// PID drive force, N, and the time derivatives of the controller's two states
/// (integral of the error, filtered error). The derivative acts on the filtered error.
#[inline(always)]
pub fn pid<L: lane::Lane>(p: &Params<L>, u: L, integ: L, filt: L) -> (L, L, L) {
    let z = L::zero();
    let off = p.speed_mode.gt(L::c(0.5));
    if L::all(off) {
        return (z, z, z);
    }
    let e = p.speed_target_mps - u;
    let tf = p.pid_filter_s.max(L::c(1e-4));
    let filt_d = (e - filt) / tf;
    let f = p.pid_kp * e + p.pid_ki * integ + p.pid_kd * filt_d;
    let fmax = p.drive_force_max_n;
    (
        L::select(off, z, f.max(-fmax).min(fmax)),
        L::select(off, z, e),
        L::select(off, z, filt_d),
    )
}
