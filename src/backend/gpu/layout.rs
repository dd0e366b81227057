//! The small host↔kernel structs of `shaders/integrate.wgsl` and `shaders/road.wgsl`, `#[repr(C)]`
//! and Pod like the model's `Params`/`State` (checked against naga's reflection of the WGSL in
//! `tests/gpu/shader_layout.rs`).

use bytemuck::{Pod, Zeroable};

use crate::model::state::State;

/// Per-dispatch control (WGSL `Control`, uniform binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct Control {
    /// Step budget of one dispatch: each vehicle runs at most this many steps.
    pub k_steps: u32,
    /// Trace: a row every this many steps.
    pub trace_every: u32,
    /// Index of the traced vehicle in the chunk, or [`NO_TRACE`].
    pub trace_vehicle: u32,
    /// Trace rows the trace buffer holds.
    pub trace_capacity: u32,
    /// Trip count of the kernel's loop-budget probe ([`PROBE_LEN`]).
    pub probe_len: u32,
    /// 1: the contact kernel lists the lifted and the whole kernel's vehicles of each dispatch
    /// (WGSL `lists`, binding 8) and those kernels step only theirs; 0 (no contact kernel): the
    /// whole kernel's invocation `i` steps vehicle `i`.
    pub whole_listed: u32,
    /// 1: the lifted kernel runs (`LIFTED_ONLY`): the whole kernel hands it the lifted vehicles.
    pub lifted_kernel: u32,
    pub _pad2: u32,
}

/// `Control::probe_len`: the kernel's probe loop must run this many iterations after a step for
/// the step to count (see `loop_budget_left` in `shaders/integrate.wgsl`).
pub const PROBE_LEN: u32 = 2;

/// `Control::trace_vehicle` when no vehicle is traced.
pub const NO_TRACE: u32 = u32::MAX;

/// Per-vehicle step counter (WGSL `Counter`, storage binding 3). A finished (frozen) vehicle has
/// `done == total`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct Counter {
    /// Steps (loop iterations of `run_one` / `trace`) done.
    pub done: u32,
    /// Most steps of the run, `model::run::step_limit` (to `t_end` and the longest continuation).
    pub total: u32,
    /// Trace rows written.
    pub rows: u32,
    /// Steps to `t_end`, `model::run::step_count`: from there a settled run stops.
    pub base: u32,
    /// Which kernel steps the vehicle: [`MODE_CONTACT`] the contact kernel, [`MODE_WHOLE`] the
    /// whole one (`shaders/integrate.wgsl`).
    pub mode: u32,
    /// The whole kernel keeps the vehicle until this step (`done`), then hands it back to the
    /// contact kernel at the first step it starts in road contact; `u32::MAX`: never.
    pub hold: u32,
    /// Hand-overs between the kernels so far (the host leaves a vehicle that changed kernel in a
    /// round out of that round's step-budget measure).
    pub handovers: u32,
    pub _pad: u32,
}

/// `Counter::mode`: stepped by the contact kernel (the pipelines with `CONTACT_ONLY`).
pub const MODE_CONTACT: u32 = 0;
/// `Counter::mode`: stepped by the whole kernel.
pub const MODE_WHOLE: u32 = 1;
/// `Counter::mode`: stepped by the lifted kernel (the pipelines with `LIFTED_ONLY`).
pub const MODE_LIFTED: u32 = 2;
/// Steps the whole kernel keeps a vehicle after a hand-over to it, after a phase switch, and after
/// its last step in a phase neither other kernel takes, before handing it back: a vehicle that
/// lifts, lands and lifts again within this many steps stays with one kernel, so a hand-over never
/// costs a round per step.
pub const WHOLE_KERNEL_HOLD: u32 = 2;

impl Counter {
    /// The counter of a run of `total` steps at most, `base` to `t_end`; `contact_kernel`: the
    /// contact kernel takes it first, else the whole kernel keeps it throughout.
    pub fn new(total: u32, base: u32, contact_kernel: bool) -> Counter {
        Counter {
            done: 0,
            total,
            rows: 0,
            base,
            mode: if contact_kernel {
                MODE_CONTACT
            } else {
                MODE_WHOLE
            },
            hold: if contact_kernel { 0 } else { u32::MAX },
            handovers: 0,
            _pad: 0,
        }
    }
}

/// Where one vehicle's road lies in the concatenated height buffer (WGSL `RoadEntry`, storage
/// binding 4; the heights are binding 5).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct RoadEntry {
    /// First left-track sample.
    pub offset_left: u32,
    /// First right-track sample.
    pub offset_right: u32,
    /// Samples per track; 0 is the flat road.
    pub len: u32,
    /// Sample spacing, m (f32, as `RoadProfile::to_f32`).
    pub dx: f32,
}

impl RoadEntry {
    /// The flat road (as `RoadView::flat`: no samples, dx = 1).
    pub const FLAT: RoadEntry = RoadEntry {
        offset_left: 0,
        offset_right: 0,
        len: 0,
        dx: 1.0,
    };
}

/// What the host reads back of one vehicle (WGSL `Outcome32`, storage binding 7): the fields of
/// `State<f32>` that [`Outcome::from_state`](crate::model::run::Outcome::from_state) reads, plus
/// the step count and the first flight time. The kernel writes it at the end of every dispatch,
/// so a chunk's readback is 68 bytes a vehicle instead of its whole state.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Outcome32 {
    pub ltr_max: f32,
    pub roll_max: f32,
    pub ay_max: f32,
    pub lift_off_t: f32,
    pub rollover_t: f32,
    pub boundary_t: f32,
    pub fb_roll_max: f32,
    pub phase: f32,
    pub status: f32,
    pub non_finite_t: f32,
    pub calm_steps: f32,
    pub ttr_warning_t: f32,
    pub wheel_contact_t: f32,
    pub body_contact_t: f32,
    pub steps: f32,
    pub flight_t: f32,
    pub cage_contact_t: f32,
}

impl Outcome32 {
    /// The outcome fields of `st` (as the kernel's `outcome_of`).
    pub fn of(st: &State<f32>) -> Outcome32 {
        Outcome32 {
            ltr_max: st.ltr_max,
            roll_max: st.roll_max,
            ay_max: st.ay_max,
            lift_off_t: st.lift_off_t,
            rollover_t: st.rollover_t,
            boundary_t: st.boundary_t,
            fb_roll_max: st.fb_roll_max,
            phase: st.phase,
            status: st.status,
            non_finite_t: st.non_finite_t,
            calm_steps: st.calm_steps,
            ttr_warning_t: st.ttr_warning_t,
            wheel_contact_t: st.wheel_contact_t,
            body_contact_t: st.body_contact_t,
            steps: st.steps,
            flight_t: st.flight_t,
            cage_contact_t: st.cage_contact_t,
        }
    }

    /// A `State<f32>` holding these fields (every other field its default): what
    /// [`Outcome::from_state`](crate::model::run::Outcome::from_state) needs, no more.
    pub fn to_state(&self) -> State<f32> {
        State {
            ltr_max: self.ltr_max,
            roll_max: self.roll_max,
            ay_max: self.ay_max,
            lift_off_t: self.lift_off_t,
            rollover_t: self.rollover_t,
            boundary_t: self.boundary_t,
            fb_roll_max: self.fb_roll_max,
            phase: self.phase,
            status: self.status,
            non_finite_t: self.non_finite_t,
            calm_steps: self.calm_steps,
            ttr_warning_t: self.ttr_warning_t,
            wheel_contact_t: self.wheel_contact_t,
            body_contact_t: self.body_contact_t,
            steps: self.steps,
            flight_t: self.flight_t,
            cage_contact_t: self.cage_contact_t,
            ..State::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::model::run::Outcome;

    /// `Outcome::from_state` reads nothing but the fields `Outcome32` carries: a state with every
    /// float set (none the default) gives the same outcome as its `Outcome32`.
    #[test]
    fn the_outcome_fields_are_all_that_from_state_reads() {
        let n = std::mem::size_of::<State<f32>>() / 4;
        for variant in 0..4u32 {
            let floats: Vec<f32> = (0..n)
                .map(|i| match (i as u32 + variant) % 4 {
                    0 => -1.0,
                    1 => 0.25 + i as f32 * 0.125,
                    2 => 1.0,
                    _ => 3.0 + i as f32,
                })
                .collect();
            let st: State<f32> = bytemuck::pod_read_unaligned(bytemuck::cast_slice(&floats));
            for follow in [0.0, 1.0] {
                let p = Params::<f32> {
                    follow_rollover: follow,
                    dt_s: 0.001,
                    settle_hold_s: 0.5,
                    ..Params::default()
                };
                let a = Outcome::from_state(&p, &st);
                let b = Outcome::from_state(&p, &Outcome32::of(&st).to_state());
                assert_eq!(a, b, "variant {variant}, follow {follow}");
            }
        }
    }
}
