//! The vectorized CPU path (`--backend cpu-simd`): vehicles in sixteen `f32` lanes ([`Group`]:
//! two AVX2 registers per value, so every operation is two independent instructions side by
//! side — the lane step is paced by its dependent chains, and a second chain beside each keeps
//! the pipelines fuller; README *Vectorized CPU path* for what it bought), structure-of-arrays
//! parameters and state, the road-contact phase — almost every step of a run — and the
//! one-side-lifted phase in masked lockstep (`model::contact_lanes`, `model::lifted_lanes`: a
//! group step runs each phase's step on the lanes in that phase, the others held). A vehicle
//! leaves its lane as soon as a step needs the scalar path (a phase switch or a step that could
//! take one: every tire of one side without load, a touch-down, a take-off, a tip over, a
//! sticking impact; a fixed rollover angle reached; a non-finite or diverged state): it goes on
//! from the exact `f32` state before that step on the scalar `f32` path (`run::run_until`) until
//! its run ends — then the lane takes the next vehicle — or it is back in road contact or in the
//! lifted phase, never rolled, no status (and no side fully unloaded, or its pivot pressed onto
//! the road), where the lane takes it again. Vehicles lift in step with their group's (similar
//! runs share a lane group): on the car's fishhook nine lanes of sixteen on average were lifted
//! at once whenever one was. Runs with a curb, or starting outside road contact (an initial roll,
//! an airborne release), take the scalar `f32` path from the start.
//!
//! Runtime dispatch: the lane loop is compiled twice, inside a `#[target_feature(enable =
//! "avx2,fma")]` function (used where `is_x86_feature_detected!` finds AVX2 and FMA) and for the
//! build's baseline; both give the same bits — the only fused operations are the explicit
//! `Lane::madd`s, `vfmadd…ps` in the AVX2 loop and libm's correctly rounded `fmaf` per lane in the
//! baseline one (no other contraction) — so results do not depend on the machine's SIMD width
//! either.
//!
//! Determinism: a lane computes only from its own vehicle, and when a vehicle leaves depends only
//! on its own state, so every run's outcome is the same whichever lane, chunk or thread it lands
//! in. No allocation inside the step loop (lanes, parameters and state are fixed-size arrays).

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::backend::{Backend, BackendError, Batch, ChunkHint};
use crate::model::contact::{RoadLookup, RoadView, Shape};
use crate::model::contact_lanes::{self, lane_shape, Inputs, Limits, Scratch};
use crate::model::lane::{F32xN, Lane, M32xN};
use crate::model::lifted::LiftedShape;
use crate::model::lifted_lanes;
use crate::model::maneuver;
use crate::model::params::Params;
use crate::model::run::{hold_steps, run_from, run_until, step_count, step_limit, Outcome};
use crate::model::state::{phase, State};
use crate::model::step::initial_state_on_road;

/// Lanes per batch of lockstep vehicles.
pub const LANES: usize = 16;

/// The lockstep number: [`LANES`] `f32` vehicles.
pub type Group = F32xN<LANES>;

/// Most vehicles one rayon task integrates through its lanes.
const CHUNK: usize = 64;

/// The rayon tasks of a group of `n` runs of one shape on `threads` threads, as lengths in job
/// order: whole lane groups of [`LANES`] (the last one may be partial), at most [`CHUNK`]
/// vehicles each, a multiple of `threads` tasks where the group has that many lane groups
/// (at least two per thread), and the lane groups spread evenly over them — so the threads
/// finish a call together. Tasks of at most `CHUNK` rounded up to lane groups had left one
/// thread idle for a task's length at the end of every sweep chunk: the heavy-duty study's
/// chunk of 133 runs at 2 ms went as 40 + 40 + 40 + 13 runs, one thread 80 and the other 53.
fn task_lengths(n: usize, threads: usize) -> Vec<usize> {
    let groups = n.div_ceil(LANES);
    let threads = threads.max(1);
    let by_size = groups.div_ceil(CHUNK / LANES);
    let tasks = by_size
        .max(2 * threads)
        .next_multiple_of(threads)
        .min(groups)
        .max(1);
    let mut start = 0;
    (0..tasks)
        .map(|t| {
            // Lane groups of task t: the first `groups % tasks` tasks get one more.
            let g = groups / tasks + usize::from(t < groups % tasks);
            let len = (g * LANES).min(n - start);
            start += len;
            len
        })
        .collect()
}

/// What the lanes did, summed over the calls that were given it (relaxed atomics, added once
/// per rayon task: nothing is counted inside the step loop but two local integers).
#[derive(Debug, Default)]
pub struct LaneStats {
    /// Runs given to the backend.
    pub runs: AtomicU64,
    /// Runs that took the scalar `f32` path from the start (a curb, not in road contact).
    pub scalar_from_start: AtomicU64,
    /// Runs that left their lane for the scalar `f32` path during the run.
    pub left_lanes: AtomicU64,
    /// Vehicle-steps integrated in lanes (live lanes only).
    pub lane_steps: AtomicU64,
    /// Lane-group steps × [`LANES`]: the lane slots stepped, live or padding.
    pub lane_slots: AtomicU64,
}

impl LaneStats {
    /// `(runs, scalar_from_start, left_lanes, lane_steps, lane_slots)`.
    pub fn get(&self) -> [u64; 5] {
        [
            &self.runs,
            &self.scalar_from_start,
            &self.left_lanes,
            &self.lane_steps,
            &self.lane_slots,
        ]
        .map(|a| a.load(Ordering::Relaxed))
    }
}

/// The SIMD CPU backend.
#[derive(Clone, Copy, Debug, Default)]
pub struct CpuSimd;

/// Whether this CPU runs the AVX2 version of the lane loop.
pub fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Which version of the lane loop to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// AVX2 + FMA (two registers per [`Group`]).
    Avx2,
    /// The build's baseline (SSE2 on x86-64: four registers per [`Group`]).
    Baseline,
}

impl Isa {
    /// The best version this CPU runs.
    pub fn detect() -> Isa {
        if has_avx2() {
            Isa::Avx2
        } else {
            Isa::Baseline
        }
    }
}

/// One vehicle of a chunk, as the lanes see it.
struct Run<'a> {
    job: usize,
    p: Params<f32>,
    road: RoadView<'a, f32>,
    /// Where `road.left` and `road.right` start in the call's [`RoadStore`] (its flat-road
    /// sentinel for a flat road).
    off: [i32; 2],
    st: State<f32>,
}

/// Every road of a call in one `f32` buffer, each profile's left then right track, and two zero
/// samples at the end: the sentinel a flat road's lanes read (and discard). The scalar path's
/// views are slices of `buf`; the lanes' road lookup indexes `pairs`, at the same offsets, with
/// per-lane offsets computed in lanes, instead of a per-lane slice.
struct RoadStore {
    buf: Vec<f32>,
    /// Per sample `k` of `buf`, `[z_k, z_next − z_k]` with `z_next` the track's next sample (its
    /// first after its last: the profile is periodic), the difference in `f32` as
    /// `road::interp_periodic` forms it: one 8-byte load per lane gives a lookup both numbers it
    /// reads (two loads and a wrap-around test per lane were a seventh of the lane loop).
    pairs: Vec<[f32; 2]>,
    /// Per road of the batch, the offsets of its left and right tracks.
    off: Vec<[i32; 2]>,
}

impl RoadStore {
    fn new(roads: &[crate::model::road::RoadProfile]) -> RoadStore {
        let n: usize = roads.iter().map(|r| r.left.len() + r.right.len()).sum();
        // The lane lookup turns a sample index into an integer through `i + 2²³`.
        assert!(
            roads
                .iter()
                .all(|r| r.left.len().max(r.right.len()) < (1 << 23)),
            "a road track of 2²³ samples or more"
        );
        assert!(
            n + 2 <= i32::MAX as usize,
            "roads too long for 32-bit lane offsets"
        );
        let mut buf = Vec::with_capacity(n + 2);
        let mut off = Vec::with_capacity(roads.len());
        for r in roads {
            let l = buf.len() as i32;
            buf.extend(r.left.iter().map(|&z| z as f32));
            let rr = buf.len() as i32;
            buf.extend(r.right.iter().map(|&z| z as f32));
            off.push([l, rr]);
        }
        buf.extend([0.0, 0.0]);
        let mut pairs = Vec::with_capacity(buf.len());
        let mut start = 0;
        for r in roads {
            for n in [r.left.len(), r.right.len()] {
                let z = &buf[start..start + n];
                for (k, &a) in z.iter().enumerate() {
                    let b = if k + 1 == n { z[0] } else { z[k + 1] };
                    pairs.push([a, b - a]);
                }
                start += n;
            }
        }
        pairs.extend([[0.0, 0.0], [0.0, 0.0]]);
        debug_assert_eq!(pairs.len(), buf.len());
        RoadStore { buf, pairs, off }
    }

    /// The flat road's offset: the two zero samples at the end.
    fn sentinel(&self) -> i32 {
        (self.buf.len() - 2) as i32
    }

    /// Road `k` of the batch (`f32` samples, the dx of `roads[k]`) and its offsets.
    fn view(
        &self,
        roads: &[crate::model::road::RoadProfile],
        k: usize,
    ) -> (RoadView<'_, f32>, [i32; 2]) {
        let [l, r] = self.off[k];
        let (nl, nr) = (roads[k].left.len(), roads[k].right.len());
        let (l0, r0) = (l as usize, r as usize);
        let s = self.sentinel();
        (
            RoadView {
                left: &self.buf[l0..l0 + nl],
                right: &self.buf[r0..r0 + nr],
                dx: roads[k].dx_m as f32,
            },
            [if nl == 0 { s } else { l }, if nr == 0 { s } else { r }],
        )
    }
}

/// Lane inputs: per-lane road and steering lookups on the lanes' own `f32` parameters, with the
/// per-vehicle constants they need already in lanes (set as a lane is filled).
struct LaneInputs<'a, const ROUND: bool> {
    p: [Params<f32>; LANES],
    road: [RoadView<'a, f32>; LANES],
    /// Every road of the call as sample pairs ([`RoadStore::pairs`]).
    store: &'a [[f32; 2]],
    /// Per lane, where its left and right tracks start in `store`.
    off_left: [i32; LANES],
    off_right: [i32; LANES],
    /// Samples of the left and right tracks, and their spacing, per lane.
    n_left: Group,
    n_right: Group,
    dx: Group,
    /// The steering inputs of `maneuver::steering_wheel_angle`, per lane.
    amp: Group,
    start: Group,
    rate: Group,
    dwell: Group,
    /// The maneuver kind every lane has, if they all have the same one.
    kind: Option<u32>,
}

impl<const ROUND: bool> LaneInputs<'_, ROUND> {
    /// Takes lane `l`'s constants from `p[l]` and `road[l]`, and the group's common kind.
    fn refresh(&mut self, l: usize) {
        let (p, r) = (&self.p[l], &self.road[l]);
        self.n_left.0[l] = r.left.len() as f32;
        self.n_right.0[l] = r.right.len() as f32;
        self.dx.0[l] = r.dx;
        self.amp.0[l] = p.swa_amplitude_rad;
        self.start.0[l] = p.steer_start_s;
        self.rate.0[l] = p.steer_rate_rps;
        self.dwell.0[l] = p.dwell_s;
        let k0 = self.p[0].maneuver_kind as u32;
        self.kind = self
            .p
            .iter()
            .all(|p| p.maneuver_kind as u32 == k0)
            .then_some(k0);
    }
}

impl<const ROUND: bool> RoadLookup<Group> for LaneInputs<'_, ROUND> {
    /// `road::interp_periodic` per lane, its arithmetic in lanes (the same operations, so the
    /// same bits), the sample indices too (32-bit lanes into [`RoadStore::pairs`]), and only the
    /// one load of a sample pair one lane at a time. A flat lane (no samples) reads the store's
    /// zero pair (its `i0f` is 0: `floor(NaN).min(−1).max(0)`) and its result is replaced by zero.
    #[inline(always)]
    fn height_slope(&self, left: bool, x: Group) -> (Group, Group) {
        let (nf, off) = if left {
            (self.n_left, &self.off_left)
        } else {
            (self.n_right, &self.off_right)
        };
        let dx = self.dx;
        let period = dx * nf;
        let xw = x - period * floor::<ROUND>(x / period);
        let s = xw / dx;
        // An integer in [0, n − 1] for a lane with samples, 0 for a flat lane; never NaN (`min`
        // gives the bound for a NaN).
        let i0f = floor::<ROUND>(s).min(nf - Group::one()).max(Group::zero());
        let f = s - i0f;
        // The indices in 32-bit lanes: for an integer 0 ≤ i < 2²³ (`RoadStore` holds tracks
        // shorter than that), `i + 2²³` is exact and its mantissa bits are `i` — a vector add
        // and integer subtract where `as i32` (saturating, NaN-checked) went lane by lane.
        let mut j0 = [0i32; LANES];
        for l in 0..LANES {
            let i0 = ((i0f.0[l] + TWO_23).to_bits() as i32).wrapping_sub(TWO_23.to_bits() as i32);
            j0[l] = off[l].wrapping_add(i0);
        }
        // One check of all the lanes' indices, then the loads without a check per load.
        let n_store = self.store.len() as u32;
        let mut inside = true;
        for j in j0 {
            inside &= (j as u32) < n_store;
        }
        assert!(inside, "road lookup outside the road store");
        let mut a = [0.0f32; LANES];
        let mut d = [0.0f32; LANES];
        for l in 0..LANES {
            // SAFETY: the index was checked against the store's length above.
            let [al, dl] = unsafe { *self.store.get_unchecked(j0[l] as usize) };
            a[l] = al;
            d[l] = dl;
        }
        let (a, d) = (F32xN(a), F32xN(d));
        let flat = nf.eq(Group::zero());
        (
            Group::select(flat, Group::zero(), a + f * d),
            Group::select(flat, Group::zero(), d / dx),
        )
    }
}

impl<const ROUND: bool> Inputs<Group> for LaneInputs<'_, ROUND> {
    #[inline(always)]
    fn swa(&self, t: Group, stage: Group, t_rev: Group) -> Group {
        use crate::model::params::maneuver_kind as mk;
        // The kinds every bundled scenario drives, in lanes: `maneuver::steering_wheel_angle`'s
        // operations on each lane (every branch evaluated, one selected), so the same bits.
        let z = Group::zero();
        match self.kind {
            Some(mk::RAMP_HOLD | mk::J_TURN) => {
                let tau = t - self.start;
                let ramp = self.rate * tau;
                let v = Group::select(self.amp.ge(z), ramp.min(self.amp), (-ramp).max(self.amp));
                return Group::select(tau.le(z), z, v);
            }
            Some(mk::FISHHOOK) => {
                let tau = t - self.start;
                let (a, rate) = (self.amp, self.rate);
                let sgn = a.signum();
                let amp = a.abs();
                let first = sgn * (rate * tau).min(amp);
                let tr = t - t_rev;
                let swing = Group::c(2.0) * amp / rate;
                let hold_end = swing + self.dwell;
                let back = (-amp + rate * (tr - hold_end)).min(z);
                let v = Group::select(
                    tr.lt(swing),
                    amp - rate * tr,
                    Group::select(tr.lt(hold_end), -amp, back),
                );
                let v = Group::select(stage.lt(Group::c(0.5)), first, sgn * v);
                return Group::select(tau.le(z), z, v);
            }
            _ => {}
        }
        let mut a = [0.0; LANES];
        for l in 0..LANES {
            a[l] = maneuver::steering_wheel_angle(&self.p[l], t.0[l], stage.0[l], t_rev.0[l]);
        }
        F32xN(a)
    }
}

/// 2²³: below it, `i + 2²³` holds the integer `i` in its mantissa bits.
const TWO_23: f32 = 8_388_608.0;

/// `f32::floor` per lane. With `ROUND` (the AVX2 loop, where SSE4.1's `roundps` exists) `std`'s
/// floor, one `vroundps`; without it (the baseline loop: x86-64's SSE2 has no rounding
/// instruction, and `f32::floor` is a library call per lane) the 1.5·2²³ rounding trick, exact
/// for |x| < 2²² and for |x| ≥ 2²³ (already integers): the same bits, as the road lookup's
/// arguments (a path position over the profile's period, and in samples) stay far below 2²².
#[inline(always)]
fn floor<const ROUND: bool>(x: Group) -> Group {
    if ROUND {
        return F32xN(x.0.map(f32::floor));
    }
    // In lane operations (compares and blends), the same arithmetic per lane.
    let m = Group::splat(12_582_912.0);
    let t = Group::select(x.ge(Group::zero()), (x + m) - m, (x - m) + m);
    let fl = Group::select(t.gt(x), t - Group::one(), t);
    let keep = x.abs().ge(Group::splat(8_388_608.0)) | x.ne(x);
    Group::select(keep, x, fl)
}

/// Whether a run the scalar path carries can go back into a lane after this step: in road
/// contact, never rolled, no status, and no side of which every tire carried no load at the
/// step's start (the lane would hand it straight back).
fn back_in_contact(n_axles: usize, st: &State<f32>) -> bool {
    let side_off = |side: usize| (0..n_axles).all(|i| st.fz[2 * i + side] <= 0.0);
    st.phase() == phase::CONTACT
        && st.status == 0.0
        && st.rollover_t < 0.0
        && !side_off(0)
        && !side_off(1)
}

/// Whether a run the scalar path carries can go back into a lane in the lifted phase
/// (`model::lifted_lanes`) after this step: lifted, never rolled, no status, and its pivot
/// pressed onto the road at the step's start (a pivot that pulls is a possible take-off, which
/// the lane would hand straight back).
fn back_lifted(st: &State<f32>) -> bool {
    st.phase() == phase::LIFTED
        && st.status == 0.0
        && st.rollover_t < 0.0
        && st.pivot_normal() >= 0.0
}

/// The `f32` words of a plain-float struct (`Params<f32>`, `State<f32>`).
fn words<T: bytemuck::Pod>(x: &T) -> &[f32] {
    bytemuck::cast_slice(std::slice::from_ref(x))
}

/// Writes `src` (a struct of `f32`) into lane `lane` of `dst`, the same struct of [`Group`].
fn set_lane<T: bytemuck::Pod, V: Copy>(dst: &mut V, lane: usize, src: &T) {
    let n = std::mem::size_of::<T>() / 4;
    assert_eq!(std::mem::size_of::<V>(), n * std::mem::size_of::<Group>());
    // SAFETY: `V` is the same repr(C) struct as `T` with every f32 field a Group (the size
    // check above), so it is `n` consecutive Group and any bit pattern is valid.
    let d = unsafe { std::slice::from_raw_parts_mut(dst as *mut V as *mut Group, n) };
    for (k, v) in words(src).iter().enumerate() {
        d[k].0[lane] = *v;
    }
}

/// Lane `lane` of `src` (a struct of [`Group`]) written into `dst`.
fn get_lane<T: bytemuck::Pod, V: Copy>(src: &V, lane: usize, dst: &mut T) {
    let n = std::mem::size_of::<T>() / 4;
    assert_eq!(std::mem::size_of::<V>(), n * std::mem::size_of::<Group>());
    // SAFETY: as in `set_lane`.
    let s = unsafe { std::slice::from_raw_parts(src as *const V as *const Group, n) };
    let d: &mut [f32] = bytemuck::cast_slice_mut(std::slice::from_mut(dst));
    for k in 0..n {
        d[k] = s[k].0[lane];
    }
}

/// A zeroed struct of [`Group`] (every field a float: zero is a valid value).
fn zeroed<V: Copy>() -> V {
    // SAFETY: only instantiated with `Params<Group>` and `State<Group>`, plain floats.
    unsafe { std::mem::zeroed() }
}

/// Integrates the runs of one chunk (same [`Shape`]); returns `(job, outcome)` pairs.
#[inline(always)]
fn lanes_chunk<'a, const ROUND: bool>(
    sh: &Shape,
    store: &'a RoadStore,
    runs: &mut dyn Iterator<Item = Run<'a>>,
    out: &mut Vec<(usize, Outcome)>,
    finished: &AtomicU64,
    stats: &LaneStats,
) {
    let mut pg: Params<Group> = zeroed();
    let mut sg: State<Group> = zeroed();
    let mut lim = Limits {
        base: Group::zero(),
        limit: Group::zero(),
        hold: Group::zero(),
    };
    let flat = RoadView::<f32>::flat();
    let blank = Params::<f32>::default();
    let z = Group::zero();
    let mut inp = LaneInputs {
        p: [blank; LANES],
        road: [flat; LANES],
        store: &store.pairs,
        off_left: [store.sentinel(); LANES],
        off_right: [store.sentinel(); LANES],
        n_left: z,
        n_right: z,
        dx: Group::one(),
        amp: z,
        start: z,
        rate: z,
        dwell: z,
        kind: None,
    };
    let mut job = [usize::MAX; LANES];
    let mut scratch = Scratch::<Group>::new();
    let mut lifted_scratch = lifted_lanes::Scratch::<Group>::new();
    let lsh = LiftedShape::from(sh);
    let finish = |out: &mut Vec<(usize, Outcome)>, j: usize, o: Outcome| {
        finished.fetch_add(1, Ordering::Relaxed);
        out.push((j, o));
    };
    // Fills lane `l` with the next run still in road contact; runs that are not go straight to
    // the scalar path. Returns whether the lane holds a run.
    let mut fill = |l: usize,
                    pg: &mut Params<Group>,
                    sg: &mut State<Group>,
                    lim: &mut Limits<Group>,
                    inp: &mut LaneInputs<'a, ROUND>,
                    job: &mut [usize; LANES],
                    out: &mut Vec<(usize, Outcome)>|
     -> bool {
        for r in &mut *runs {
            if r.st.phase() != phase::CONTACT || r.st.status != 0.0 {
                stats.scalar_from_start.fetch_add(1, Ordering::Relaxed);
                let o = run_from(&r.p, &r.road, r.st, 0);
                finish(out, r.job, o);
                continue;
            }
            set_lane(pg, l, &r.p);
            set_lane(sg, l, &r.st);
            lim.base.0[l] = step_count(&r.p) as f32;
            lim.limit.0[l] = step_limit(&r.p) as f32;
            lim.hold.0[l] = hold_steps(&r.p);
            inp.p[l] = r.p;
            inp.road[l] = r.road;
            [inp.off_left[l], inp.off_right[l]] = r.off;
            inp.refresh(l);
            job[l] = r.job;
            return true;
        }
        job[l] = usize::MAX;
        false
    };
    let mut live = 0u32;
    for l in 0..LANES {
        if fill(l, &mut pg, &mut sg, &mut lim, &mut inp, &mut job, out) {
            live |= 1 << l;
        }
    }
    if live == 0 {
        return;
    }
    // Empty lanes repeat a live lane's vehicle (its result is never read).
    let pad = |pg: &mut Params<Group>,
               sg: &mut State<Group>,
               inp: &mut LaneInputs<'a, ROUND>,
               lim: &mut Limits<Group>,
               live: u32,
               l: usize| {
        let src = live.trailing_zeros() as usize;
        let mut p = Params::<f32>::default();
        get_lane(pg, src, &mut p);
        let mut s = State::<f32>::default();
        get_lane(sg, src, &mut s);
        set_lane(pg, l, &p);
        set_lane(sg, l, &s);
        lim.base.0[l] = lim.base.0[src];
        lim.limit.0[l] = lim.limit.0[src];
        lim.hold.0[l] = lim.hold.0[src];
        inp.p[l] = inp.p[src];
        inp.road[l] = inp.road[src];
        inp.off_left[l] = inp.off_left[src];
        inp.off_right[l] = inp.off_right[src];
        inp.refresh(l);
    };
    for l in 0..LANES {
        if live & (1 << l) == 0 {
            pad(&mut pg, &mut sg, &mut inp, &mut lim, live, l);
        }
    }
    let (mut group_steps, mut live_steps, mut left) = (0u64, 0u64, 0u64);
    // Lanes whose run has been on the scalar path (it is counted once in `left`).
    let mut been_out = 0u32;
    // Live lanes whose vehicle is in the lifted phase (the others are in road contact).
    let mut lifted = 0u32;
    while live != 0 {
        group_steps += 1;
        live_steps += live.count_ones() as u64;
        // Each phase's step on its own lanes, the other lanes held.
        let (mut leave, mut done) = (0u32, 0u32);
        let in_contact = live & !lifted;
        if in_contact != 0 {
            let held = M32xN::from_bits(!in_contact);
            let flags = contact_lanes::step(&pg, sh, &inp, &lim, &mut sg, &mut scratch, held);
            leave |= flags.leave.bits() & in_contact;
            done |= flags.done.bits() & in_contact;
        }
        let in_lifted = live & lifted;
        if in_lifted != 0 {
            let held = M32xN::from_bits(!in_lifted);
            let flags = lifted_lanes::step(
                &pg,
                &lsh,
                &inp,
                &lim,
                &mut sg,
                &mut lifted_scratch,
                held,
                sh.fishhook,
            );
            leave |= flags.leave.bits() & in_lifted;
            done |= flags.done.bits() & in_lifted;
        }
        let done = done & !leave;
        let mut events = leave | done;
        while events != 0 {
            let l = events.trailing_zeros() as usize;
            events &= events - 1;
            let mut st = State::<f32>::default();
            let o = if leave & (1 << l) != 0 {
                // The lane kept the state from before the step: the scalar path goes on from
                // there until the run ends or is back in road contact, where the lane takes it
                // again.
                left += u64::from(been_out & (1 << l) == 0);
                been_out |= 1 << l;
                live_steps -= 1;
                get_lane(&sg, l, &mut st);
                let k0 = st.steps as usize;
                match run_until(&inp.p[l], &inp.road[l], &mut st, k0, |s| {
                    back_in_contact(sh.n_axles, s) || back_lifted(s)
                }) {
                    Some(o) => o,
                    None => {
                        set_lane(&mut sg, l, &st);
                        if st.phase() == phase::LIFTED {
                            lifted |= 1 << l;
                        } else {
                            lifted &= !(1 << l);
                        }
                        continue;
                    }
                }
            } else {
                get_lane(&sg, l, &mut st);
                Outcome::from_state(&inp.p[l], &st)
            };
            finish(out, job[l], o);
            been_out &= !(1 << l);
            lifted &= !(1 << l);
            if !fill(l, &mut pg, &mut sg, &mut lim, &mut inp, &mut job, out) {
                live &= !(1 << l);
                if live != 0 {
                    pad(&mut pg, &mut sg, &mut inp, &mut lim, live, l);
                }
            }
        }
    }
    stats.left_lanes.fetch_add(left, Ordering::Relaxed);
    stats.lane_steps.fetch_add(live_steps, Ordering::Relaxed);
    stats
        .lane_slots
        .fetch_add(group_steps * LANES as u64, Ordering::Relaxed);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn lanes_chunk_avx2<'a>(
    sh: &Shape,
    store: &'a RoadStore,
    runs: &mut dyn Iterator<Item = Run<'a>>,
    out: &mut Vec<(usize, Outcome)>,
    finished: &AtomicU64,
    stats: &LaneStats,
) {
    lanes_chunk::<true>(sh, store, runs, out, finished, stats)
}

fn lanes_chunk_baseline<'a>(
    sh: &Shape,
    store: &'a RoadStore,
    runs: &mut dyn Iterator<Item = Run<'a>>,
    out: &mut Vec<(usize, Outcome)>,
    finished: &AtomicU64,
    stats: &LaneStats,
) {
    lanes_chunk::<false>(sh, store, runs, out, finished, stats)
}

impl CpuSimd {
    /// Runs every job of the batch with the best lane loop this CPU has.
    pub fn outcomes(&self, batch: &Batch) -> Vec<Outcome> {
        self.outcomes_with(batch, Isa::detect(), &AtomicU64::new(0))
    }

    /// [`CpuSimd::outcomes`] with a chosen lane loop (`Isa::Avx2` only where the CPU has it:
    /// panics otherwise), adding 1 to `finished` as each run ends.
    pub fn outcomes_with(&self, batch: &Batch, isa: Isa, finished: &AtomicU64) -> Vec<Outcome> {
        self.outcomes_counted(batch, isa, finished, &LaneStats::default())
    }

    /// [`CpuSimd::outcomes_with`], adding what the lanes did to `stats`.
    pub fn outcomes_counted(
        &self,
        batch: &Batch,
        isa: Isa,
        finished: &AtomicU64,
        stats: &LaneStats,
    ) -> Vec<Outcome> {
        assert!(
            isa == Isa::Baseline || has_avx2(),
            "this CPU has no AVX2 + FMA"
        );
        let store = RoadStore::new(&batch.roads);
        // Group by shape (runs for the scalar path apart), in job order within a group.
        let mut groups: std::collections::BTreeMap<Option<Shape>, Vec<usize>> = Default::default();
        for (i, job) in batch.jobs.iter().enumerate() {
            groups
                .entry(lane_shape(&job.params, job.road.is_some()))
                .or_default()
                .push(i);
        }
        let threads = rayon::current_num_threads();
        let tasks: Vec<(Option<Shape>, &[usize])> = groups
            .iter()
            .flat_map(|(sh, jobs)| {
                let mut rest: &[usize] = jobs;
                task_lengths(jobs.len(), threads)
                    .into_iter()
                    .map(move |len| {
                        let (task, tail) = rest.split_at(len);
                        rest = tail;
                        (*sh, task)
                    })
            })
            .collect();
        stats
            .runs
            .fetch_add(batch.jobs.len() as u64, Ordering::Relaxed);
        let parts: Vec<Vec<(usize, Outcome)>> = tasks
            .par_iter()
            .map(|(sh, jobs)| {
                // Set-up (parameters in f32, the settle on the road) before the lanes start:
                // nothing is allocated inside the step loop.
                let runs: Vec<Run> = jobs
                    .iter()
                    .map(|&i| {
                        let job = &batch.jobs[i];
                        let p = job.params.cast::<f32>();
                        let (road, off) = match job.road {
                            Some(k) => store.view(&batch.roads, k),
                            None => (RoadView::flat(), [store.sentinel(); 2]),
                        };
                        let st = initial_state_on_road(&p, &road);
                        Run {
                            job: i,
                            p,
                            road,
                            off,
                            st,
                        }
                    })
                    .collect();
                let mut runs = runs.into_iter();
                let mut out = Vec::with_capacity(jobs.len());
                match sh {
                    None => {
                        stats
                            .scalar_from_start
                            .fetch_add(jobs.len() as u64, Ordering::Relaxed);
                        for r in runs {
                            out.push((r.job, run_from(&r.p, &r.road, r.st, 0)));
                            finished.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                    Some(sh) => match isa {
                        #[cfg(target_arch = "x86_64")]
                        // SAFETY: AVX2 and FMA are present (asserted above).
                        Isa::Avx2 => unsafe {
                            lanes_chunk_avx2(sh, &store, &mut runs, &mut out, finished, stats)
                        },
                        _ => lanes_chunk_baseline(sh, &store, &mut runs, &mut out, finished, stats),
                    },
                }
                out
            })
            .collect();
        let mut outcomes: Vec<Option<Outcome>> = vec![None; batch.jobs.len()];
        for (i, o) in parts.into_iter().flatten() {
            outcomes[i] = Some(o);
        }
        outcomes
            .into_iter()
            .map(|o| o.expect("every job has an outcome"))
            .collect()
    }
}

impl Backend for CpuSimd {
    fn name(&self) -> &'static str {
        "cpu-simd"
    }

    fn device(&self) -> String {
        format!(
            "CPU, {} rayon threads, f32 × {LANES} lanes ({})",
            rayon::current_num_threads(),
            match Isa::detect() {
                Isa::Avx2 => "AVX2",
                Isa::Baseline => "baseline SIMD, no AVX2",
            }
        )
    }

    fn run(&self, batch: &Batch) -> Result<Vec<Outcome>, BackendError> {
        Ok(self.outcomes(batch))
    }

    /// The CPU's hint with at least four tasks of [`CHUNK`] runs per thread in a chunk: a
    /// sweep's chunk is one backend call, ended by the slowest thread, and then formatted and
    /// journaled on one. A chunk of long runs (the heavy-duty study's 60 000 steps at 0.5 ms gave
    /// 33 runs by work) left a thread idle and most lanes of the last group empty; with one
    /// task of `CHUNK` per thread (133 runs at 2 ms) the threads still spent ≈ 15 % of the
    /// study idle (`run --shard 0/100`: 1.69 of 2 cores, 1.94 in a single chunk of 1200 runs).
    fn chunk_hint(&self) -> ChunkHint {
        let min = (4 * CHUNK * rayon::current_num_threads()) as u64;
        ChunkHint {
            min_runs: min.min(ChunkHint::CPU.max_runs),
            ..ChunkHint::CPU
        }
    }

    fn run_counting(
        &self,
        batch: &Batch,
        finished: &AtomicU64,
    ) -> Result<Vec<Outcome>, BackendError> {
        Ok(self.outcomes_with(batch, Isa::detect(), finished))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::road::{self, RoadClass, RoadProfile, RoadSpec};

    /// Tasks cover the group in order, in whole lane groups (only the last may be partial), at
    /// most `CHUNK` each, the lane groups spread within one of each other, and a multiple of the
    /// thread count where there are enough lane groups.
    #[test]
    fn tasks_spread_the_lane_groups_evenly_over_the_threads() {
        for threads in 1..=5 {
            for n in 1..=700 {
                let t = task_lengths(n, threads);
                assert_eq!(
                    t.iter().sum::<usize>(),
                    n,
                    "n {n}, threads {threads}: {t:?}"
                );
                assert!(t.iter().all(|&l| l > 0 && l <= CHUNK), "{t:?}");
                assert!(t[..t.len() - 1].iter().all(|&l| l % LANES == 0), "{t:?}");
                let g: Vec<usize> = t.iter().map(|l| l.div_ceil(LANES)).collect();
                assert!(
                    g.iter().max().unwrap() - g.iter().min().unwrap() <= 1,
                    "{t:?}"
                );
                let groups = n.div_ceil(LANES);
                if groups >= 2 * threads {
                    assert_eq!(t.len() % threads, 0, "n {n}, threads {threads}: {t:?}");
                    assert!(t.len() >= 2 * threads);
                } else {
                    assert_eq!(t.len(), groups, "n {n}, threads {threads}: {t:?}");
                }
            }
        }
        // A chunk of 133 runs on two threads: nine lane groups as 3 + 2 + 2 + 2 (in lanes of
        // eight, before the spread, it had gone as 40 + 40 + 40 + 13 runs).
        assert_eq!(task_lengths(133, 2), vec![48, 32, 32, 21]);
    }

    /// The lanes' road lookup is `road::interp_periodic` bit for bit, lane by lane: roads of
    /// different lengths and a flat road side by side in one group, positions before, inside and
    /// many periods beyond the profile, on the nodes and at the wrap-around.
    #[test]
    fn lane_road_lookup_is_interp_periodic_bit_for_bit() {
        // Both floors: `vroundps`'s (the AVX2 loop) and the rounding trick's (the baseline).
        road_lookup_matches::<true>();
        road_lookup_matches::<false>();
    }

    fn road_lookup_matches<const ROUND: bool>() {
        let roads = vec![
            road::generate(&RoadSpec::new(RoadClass::C, 409.6, 0.1), 3),
            road::generate(&RoadSpec::new(RoadClass::B, 51.2, 0.05), 4),
            RoadProfile {
                dx_m: 0.25,
                left: vec![0.01, -0.02, 0.03],
                right: vec![0.005],
            },
        ];
        let store = RoadStore::new(&roads);
        let flat = RoadView::<f32>::flat();
        let s = store.sentinel();
        let mut inp = LaneInputs::<ROUND> {
            p: [Params::<f32>::default(); LANES],
            road: [flat; LANES],
            store: &store.pairs,
            off_left: [s; LANES],
            off_right: [s; LANES],
            n_left: Group::zero(),
            n_right: Group::zero(),
            dx: Group::one(),
            amp: Group::zero(),
            start: Group::zero(),
            rate: Group::zero(),
            dwell: Group::zero(),
            kind: None,
        };
        // Lanes 0–5 take the three roads twice, the others stay flat.
        for l in 0..6 {
            let (view, off) = store.view(&roads, l % 3);
            inp.road[l] = view;
            [inp.off_left[l], inp.off_right[l]] = off;
            inp.refresh(l);
        }
        let mut checked = 0;
        for k in -4000..40_000 {
            // Irregular positions, nodes and far periods included.
            let base = k as f32 * 0.0371 - 60.0;
            let x = F32xN(std::array::from_fn(|l| match l % 4 {
                0 => base,
                1 => (k as f32 * 0.1).round() * 0.1,
                2 => base * 9.7,
                _ => -base,
            }));
            for left in [true, false] {
                let (h, slope) = inp.height_slope(left, x);
                for l in 0..LANES {
                    let r = &inp.road[l];
                    let buf = if left { r.left } else { r.right };
                    let (h0, s0) = road::interp_periodic(buf, r.dx, x.0[l]);
                    assert_eq!(
                        (h.0[l].to_bits(), slope.0[l].to_bits()),
                        (h0.to_bits(), s0.to_bits()),
                        "lane {l}, left {left}, x = {}: ({}, {}) against ({h0}, {s0})",
                        x.0[l],
                        h.0[l],
                        slope.0[l]
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 44_000 * 2 * LANES);
    }
}
