// The lockstep kernel: one invocation per vehicle, up to `control.k_steps` RK4 steps per dispatch.
//
// Each invocation copies its vehicle's parameters, road entry and state from the storage buffers
// into private memory, steps (`step.wgsl`) and stores the state, its step counter and its outcome
// fields (`Outcome32`, all the host reads back) back. A
// vehicle that is finished (rolled over and not followed, or non-finite), decided after t_end, or
// has run all its steps returns at once, so it costs nothing. The host (`src/backend/gpu.rs`)
// dispatches until every vehicle is done (`model::run::run_one`'s loop: `round(t_end/dt)` steps,
// continued up to `settle_max_s` while undecided); the result does not depend on `k_steps` nor on
// how a batch is split into chunks.
//
// Tracing: the vehicle `control.trace_vehicle` (none: 0xffffffff) also writes one row of
// TRACE_ROW_LEN floats every `control.trace_every` steps and at the end, as `model::run::trace`
// does: (step, u, swa, ay, yaw rate, body roll, roll rate, ltr, margin, phase, fz[N_FZ]).

struct Control {
    k_steps: u32,
    trace_every: u32,
    trace_vehicle: u32,
    trace_capacity: u32,
    // Trip count of the loop-budget probe (the host sets 2; a uniform, so no compiler can unroll
    // the probe away).
    probe_len: u32,
    // 1: the contact kernel lists the other kernels' vehicles (`lists`) and those kernels step
    // only their lists; 0 (no contact kernel): the whole kernel's invocation i steps vehicle i.
    whole_listed: u32,
    // 1: the lifted kernel runs (the whole kernel hands it lifted vehicles).
    lifted_kernel: u32,
    _pad2: u32,
}

// Steps done and most steps to do (to t_end and the longest continuation), trace rows written,
// and the steps to t_end (from there a decided run stops) of one vehicle. A finished vehicle has
// `done = total`. `mode`: which kernel steps it (MODE_CONTACT, MODE_WHOLE, MODE_LIFTED); `hold`: the whole
// kernel keeps it until that step; `handovers`: changes of kernel so far (`layout::Counter`).
struct Counter {
    done: u32,
    total: u32,
    rows: u32,
    base: u32,
    mode: u32,
    hold: u32,
    handovers: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> control: Control;
@group(0) @binding(1) var<storage, read> params: array<Params>;
@group(0) @binding(2) var<storage, read_write> states: array<State>;
@group(0) @binding(3) var<storage, read_write> counters: array<Counter>;
// (bindings 4 and 5, the roads, are declared in road.wgsl)
@group(0) @binding(6) var<storage, read_write> trace_rows: array<f32>;

// What the host reads back of a vehicle (`layout::Outcome32`): the fields of the state that
// `Outcome::from_state` reads, the step count and the first flight time; written at the end of
// every dispatch, so the host never copies the whole state back.
struct Outcome32 {
    ltr_max: f32,
    roll_max: f32,
    ay_max: f32,
    lift_off_t: f32,
    rollover_t: f32,
    boundary_t: f32,
    fb_roll_max: f32,
    phase: f32,
    status: f32,
    non_finite_t: f32,
    calm_steps: f32,
    ttr_warning_t: f32,
    wheel_contact_t: f32,
    body_contact_t: f32,
    steps: f32,
    flight_t: f32,
    cage_contact_t: f32,
}

@group(0) @binding(7) var<storage, read_write> outcomes: array<Outcome32>;

// The vehicles the lifted and the whole kernel step in this dispatch, listed by the kernels before
// them (the contact kernel, then the lifted kernel for its hand-overs): element 0 counts the whole
// kernel's, element 1 the lifted kernel's; the whole kernel's i-th is element 4 + i, the lifted
// kernel's 4 + n + i (n vehicles in the chunk), in no fixed order (which invocation steps a vehicle
// changes no bit of it). Their lanes stay full: a SIMD driver runs a kernel pass for every lane
// group with one vehicle of it. The host zeroes the counts before each contact pass.
@group(0) @binding(8) var<storage, read_write> lists: array<atomic<u32>>;

const LIST_WHOLE: u32 = 0u;
const LIST_LIFTED: u32 = 1u;

// Lists vehicle `vid` for this dispatch's pass of the kernel of `mode` (MODE_WHOLE or MODE_LIFTED).
fn list_for(mode: u32, vid: u32) {
    let lifted = mode == MODE_LIFTED;
    let slot = atomicAdd(&lists[select(LIST_WHOLE, LIST_LIFTED, lifted)], 1u);
    atomicStore(&lists[4u + select(0u, arrayLength(&states), lifted) + slot], vid);
}

// This kernel's `Counter::mode`.
fn own_mode() -> u32 {
    if CONTACT_ONLY {
        return MODE_CONTACT;
    }
    if LIFTED_ONLY {
        return MODE_LIFTED;
    }
    return MODE_WHOLE;
}

fn outcome_of() -> Outcome32 {
    return Outcome32(st.ltr_max, st.roll_max, st.ay_max, st.lift_off_t, st.rollover_t,
        st.boundary_t, st.fb_roll_max, st.phase, st.status, st.non_finite_t, st.calm_steps,
        st.ttr_warning_t, st.wheel_contact_t, st.body_contact_t, st.steps, st.flight_t,
        st.cage_contact_t);
}

// Kinematics of the current state for a trace row: step index, speed, yaw rate, body roll, roll
// rate.
struct Kin {
    steps: f32,
    u: f32,
    r: f32,
    roll: f32,
    roll_rate: f32,
}

fn kinematics() -> Kin {
    return Kin(st.steps, st.y[S_U], st.y[S_R], body_roll(), roll_rate());
}

// Appends the trace row of the instant `kin` was taken at: its kinematics and the quantities of the
// step that started there (now in `st`), as `row_at` in `model::run`. The first float is the step
// index (the host writes t = steps * dt).
fn write_trace_row(row: u32, kin: Kin) {
    if row >= control.trace_capacity {
        return;
    }
    let o = row * TRACE_ROW_LEN;
    trace_rows[o] = kin.steps;
    trace_rows[o + 1u] = kin.u;
    trace_rows[o + 2u] = st.swa;
    trace_rows[o + 3u] = st.ay;
    trace_rows[o + 4u] = kin.r;
    trace_rows[o + 5u] = kin.roll;
    trace_rows[o + 6u] = kin.roll_rate;
    trace_rows[o + 7u] = st.ltr;
    trace_rows[o + 8u] = st.margin;
    trace_rows[o + 9u] = st.phase;
    for (var k = 0u; k < N_FZ; k++) {
        trace_rows[o + 10u + k] = st.fz[k];
    }
}

// `update_calm` of `model::run`: counts consecutive calm steps (road contact, inside the stability
// boundary, |roll rate| below `settle_roll_rate_rps`).
fn update_calm() {
    let calm = st_phase() == PHASE_CONTACT && st.margin >= 0.0
        && abs(roll_rate()) < P.settle_roll_rate_rps;
    if calm {
        st.calm_steps = st.calm_steps + 1.0;
    } else {
        st.calm_steps = 0.0;
    }
}

// `update_ttr` of `model::run`: the first time the predicted time to rollover (roll rate held)
// fell below `ttr_warning_s`.
fn update_ttr() {
    if st.ttr_warning_t >= 0.0 || st_phase() == PHASE_ROLLED {
        return;
    }
    var threshold = P.tip_angle_rad;
    if P.rollover_angle_rad > 0.0 {
        threshold = P.rollover_angle_rad;
    }
    let roll = body_roll();
    let a = abs(roll);
    var ttr = -1.0;
    if a >= threshold {
        ttr = 0.0;
    } else {
        var toward = roll_rate();
        if roll < 0.0 {
            toward = -toward;
        }
        if toward > 0.0 {
            ttr = (threshold - a) / toward;
        }
    }
    if ttr >= 0.0 && ttr < P.ttr_warning_s {
        st.ttr_warning_t = st.t;
    }
}

// `decided` of `model::run`: rolled over, non-finite, or calm for `settle_hold_s`.
fn decided() -> bool {
    return st.status != 0.0 || st.rollover_t >= 0.0
        || st.calm_steps >= floor(P.settle_hold_s / P.dt_s + 0.5);
}

// False once the loop budget of this invocation is spent. Mesa's llvmpipe (lavapipe) ends every
// loop of a shader invocation, silently, after 65535 loop iterations in total; a step that ran
// into that limit has been cut short and must not be kept. The probe loop runs its full
// `control.probe_len` iterations only while the budget lasts, and the budget only shrinks, so a
// full probe after a step proves that no loop of that step was cut. On other devices it always
// passes.
fn loop_budget_left() -> bool {
    var n = 0u;
    for (var q = 0u; q < control.probe_len; q++) {
        n = n + 1u;
    }
    return n == control.probe_len;
}

// Whether this pipeline can trace (a pipeline override; the host builds the tracing pipeline only
// for `trace`). Without it the trace code is constant-false and compiled out: the driver loop
// holds one inlined copy of `step`, not two (the final row's extra evaluation is a second call
// site, and a SIMD software driver such as lavapipe runs every branch of a kernel under a lane
// mask, taken or not, so the untaken copy cost as much as the step itself).
override TRACING: bool = false;

// Gives the vehicle to another kernel from step `k` on: the contact or the lifted kernel's to the
// whole kernel, which keeps it at least WHOLE_KERNEL_HOLD steps; the whole kernel's back to the
// kernel of its phase.
fn hand_over(c: ptr<function, Counter>, k: u32) {
    if CONTACT_ONLY || LIFTED_ONLY {
        (*c).mode = MODE_WHOLE;
        (*c).hold = k + WHOLE_KERNEL_HOLD;
    } else {
        (*c).mode = select(MODE_CONTACT, MODE_LIFTED, st_phase() == PHASE_LIFTED);
    }
    (*c).handovers = (*c).handovers + 1u;
}

// Three kernels share a batch, dispatched in turn (contact, lifted, whole) in every dispatch: the
// contact kernel (`CONTACT_ONLY`) steps the vehicles in road contact — almost all steps of a sweep
// — and the lifted kernel (`LIFTED_ONLY`) those with one side lifted, each with nothing else live
// in it (both built from the module with every marked loop written out); the whole kernel steps
// the rest. A SIMD software driver (lavapipe) runs every branch of a kernel under a lane mask and
// keeps in memory every private array some code indexes with a variable, so the phases left out
// cost a kernel's steps nothing. A step that may switch out of the contact or the lifted phase is
// undone by its kernel and redone by the whole one, which keeps the vehicle WHOLE_KERNEL_HOLD
// steps after that, after every phase switch and after every step in a phase no other kernel
// takes, then hands it back at the first step it starts in road contact or lifted. The contact
// kernel lists the vehicles of the other two for the same dispatch, the lifted kernel its
// hand-overs for the whole kernel (`lists`), so those kernels' lanes are all their own. Which
// kernel takes a step depends only on the run's own states, never on dispatch or chunk
// boundaries. A vehicle the host gives the whole kernel throughout (a trace,
// `ROLLSWEEP_GPU_CONTACT=off`) has `hold` = 0xffffffff.
@compute @workgroup_size(WORKGROUP_SIZE)
fn integrate(@builtin(global_invocation_id) gid: vec3<u32>) {
    var vid = gid.x;
    if !CONTACT_ONLY && control.whole_listed != 0u {
        let list = select(LIST_WHOLE, LIST_LIFTED, LIFTED_ONLY);
        if gid.x >= atomicLoad(&lists[list]) {
            return;
        }
        vid = atomicLoad(&lists[4u + select(0u, arrayLength(&states), LIFTED_ONLY) + gid.x]);
    }
    if vid >= arrayLength(&states) {
        return;
    }
    var c = counters[vid];
    if c.done >= c.total {
        return;
    }
    if c.mode != own_mode() {
        if CONTACT_ONLY {
            list_for(c.mode, vid);
        }
        return;
    }
    let tracing = TRACING && vid == control.trace_vehicle;
    P = params[vid];
    ROAD = road_table[vid];
    st = states[vid];
    let end = c.done + min(control.k_steps, c.total - c.done);
    let every = max(control.trace_every, 1u);
    for (var k = c.done; k < end; k++) {
        let phase = st_phase();
        let cheap = phase == PHASE_CONTACT
            || (phase == PHASE_LIFTED && control.lifted_kernel != 0u);
        var other: bool;
        if CONTACT_ONLY {
            other = phase != PHASE_CONTACT;
        } else if LIFTED_ONLY {
            other = phase != PHASE_LIFTED;
        } else {
            other = cheap && k >= c.hold;
        }
        if other {
            // Another kernel's step (the contact and the lifted kernel only ever hold vehicles
            // in their phase; the check keeps it so).
            hand_over(&c, k);
            break;
        }
        let before = st;
        let rows_before = c.rows;
        let kin = kinematics();
        HANDED_OVER = false;
        step();
        if tracing && u32(before.steps) % every == 0u {
            write_trace_row(c.rows, kin);
            c.rows = c.rows + 1u;
        }
        update_calm();
        update_ttr();
        // `run_one` and `trace` stop after the step that finishes a run, after a step past
        // t_end that leaves it decided, and at the end of the continuation.
        let ends = is_finished() || (k + 1u >= c.base && decided()) || k + 1u >= c.total;
        if tracing && ends {
            // The final state's row, from one more evaluation on a copy (as `trace`).
            let fin = st;
            let kin_fin = kinematics();
            step();
            if fin.steps == before.steps && u32(before.steps) % every == 0u {
                // That instant's row is there already: the final state's replaces it.
                write_trace_row(c.rows - 1u, kin_fin);
            } else {
                write_trace_row(c.rows, kin_fin);
                c.rows = c.rows + 1u;
            }
            st = fin;
        }
        if (CONTACT_ONLY || LIFTED_ONLY) && HANDED_OVER {
            // The step (or a trace's final-row evaluation) may switch out of the kernel's phase:
            // undone, the whole kernel's.
            st = before;
            c.rows = rows_before;
            hand_over(&c, k);
            break;
        }
        if !loop_budget_left() {
            // Cut short by the loop limit: undo this step; the next dispatch redoes it.
            st = before;
            c.rows = rows_before;
            break;
        }
        if !CONTACT_ONLY && !LIFTED_ONLY {
            let now = st_phase();
            let taken = now == PHASE_CONTACT
                || (now == PHASE_LIFTED && control.lifted_kernel != 0u);
            // A lifted step that began with a negative pivot force (`_pad[0]`, recorded by the
            // start-of-step evaluation) and did not take off: the lifted kernel would hand the
            // next such step straight back, so the whole kernel keeps the vehicle while it lasts
            // (else each hand-back would wait for the next dispatch, 2 steps a dispatch).
            let force_off = now == PHASE_LIFTED && phase == PHASE_LIFTED && st._pad[0] < 0.0;
            if !taken || force_off {
                c.hold = max(c.hold, k + 1u + WHOLE_KERNEL_HOLD);
            } else if now != phase {
                c.hold = max(c.hold, k + WHOLE_KERNEL_HOLD);
            }
        }
        c.done = k + 1u;
        if ends {
            c.done = c.total;
            break;
        }
    }
    states[vid] = st;
    counters[vid] = c;
    outcomes[vid] = outcome_of();
    if (CONTACT_ONLY || LIFTED_ONLY) && c.mode != own_mode() && c.done < c.total {
        // Handed over: the kernel of its mode goes on from here in this dispatch (the contact
        // kernel's to the lifted kernel or the whole one, the lifted kernel's to the whole one).
        list_for(c.mode, vid);
    }
}
