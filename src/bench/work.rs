//! What a bench's numbers are measured against: the FLOPs of a vehicle step counted from the
//! model's own code ([`count_batch`], with [`Counted`]), the machine's peak ([`Peak`]) and the
//! memory per vehicle ([`Memory`]).

use std::mem::size_of;

use rayon::prelude::*;
use serde::Serialize;

use super::flops::{count, Counted, Counts};
use crate::backend::{Batch, Job};
use crate::model::contact::{self, Aux, RoadView};
use crate::model::maneuver;
use crate::model::params::Params;
use crate::model::run::{finished, step_count, Outcome};
use crate::model::settle::settle_on_road;
use crate::model::state::{phase, State, N_DYN};
use crate::model::step::{initial_state, step};

/// Most runs of a batch whose work is counted (spread evenly over the batch).
pub const COUNTED_RUNS: usize = 16;

/// Work of the steps taken in one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PhaseWork {
    /// Steps that started in this phase.
    pub steps: u64,
    /// Their FLOPs, summed.
    pub flops: u64,
    /// Their non-FLOP operations (comparisons, abs, min/max, …), summed.
    pub other_ops: u64,
    /// Operation calls by kind, summed.
    pub ops: Counts,
}

impl PhaseWork {
    fn add(&mut self, c: Counts) {
        self.steps += 1;
        self.flops += c.flops();
        self.other_ops += c.other_ops();
        self.ops = self.ops + c;
    }
    fn merge(&mut self, o: &PhaseWork) {
        self.steps += o.steps;
        self.flops += o.flops;
        self.other_ops += o.other_ops;
        self.ops = self.ops + o.ops;
    }
    /// Mean FLOPs per step (0 without steps).
    pub fn flops_per_step(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.flops as f64 / self.steps as f64
        }
    }
}

/// The counted work of a batch's sampled runs ([`count_batch`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Work {
    /// Vehicles of the batch (set by the bench; 0 from [`count_batch`] itself).
    pub vehicles: usize,
    /// Runs counted (at most [`COUNTED_RUNS`], spread over the batch).
    pub counted_runs: usize,
    /// Mean FLOPs per vehicle-step over every counted step, all phases.
    pub flops_per_step: f64,
    /// Mean FLOPs per step by the phase the step started in.
    pub contact_flops_per_step: f64,
    pub lifted_flops_per_step: f64,
    pub airborne_flops_per_step: f64,
    pub rolled_flops_per_step: f64,
    /// One evaluation of the road-contact derivatives (`contact::derivs`, with the maneuver's
    /// steering at that time), mean over the contact steps; an RK4 step evaluates it 4 times.
    pub contact_derivs_flops: f64,
    /// Per phase, the summed counts (`contact`, `lifted`, `airborne`, `rolled`). The settle
    /// before each run is not counted: it computes in f64 whatever the run's real type
    /// ([`crate::model::settle`]), so the bench times it instead ([`super::BenchRow::fixed_s`]).
    pub contact: PhaseWork,
    pub lifted: PhaseWork,
    pub airborne: PhaseWork,
    pub rolled: PhaseWork,
}

/// The work of one run, as `model::run::run_one` integrates it, in [`Counted`]. Returns the
/// per-phase work and the summed work of one contact-derivative evaluation per contact step.
fn count_run(job: &Job, batch: &Batch) -> (Work, PhaseWork) {
    let p: Params<Counted> = job.params.cast();
    let road_buf: Option<(Vec<Counted>, Vec<Counted>, Counted)> = job.road.map(|k| {
        let r = &batch.roads[k];
        (
            r.left.iter().map(|&h| Counted(h)).collect(),
            r.right.iter().map(|&h| Counted(h)).collect(),
            Counted(r.dx_m),
        )
    });
    let road = match &road_buf {
        Some((l, r, dx)) => RoadView {
            left: l,
            right: r,
            dx: *dx,
        },
        None => RoadView::flat(),
    };
    let mut w = Work::default();
    let mut st: State<Counted> = initial_state(&p);
    settle_on_road(&p, &road, &mut st);
    let mut derivs = PhaseWork::default();
    for _ in 0..step_count(&p) {
        let ph = st.phase();
        if ph == phase::CONTACT {
            // One extra evaluation at the start of the step, on a copy: the derivative's share.
            let ((), c) = count(|| {
                let swa =
                    maneuver::steering_wheel_angle(&p, st.t, st.maneuver_stage, st.maneuver_t_rev);
                let delta1 = maneuver::road_wheel_angle(&p, swa);
                let mut dy = [Counted(0.0); N_DYN];
                let mut aux = Aux::default();
                contact::derivs(
                    &p,
                    &st.y,
                    delta1,
                    &road,
                    st.contact_v0[7],
                    &mut dy,
                    &mut aux,
                );
            });
            derivs.add(c);
        }
        let ((), c) = count(|| step(&p, &road, &mut st));
        match ph {
            phase::CONTACT => w.contact.add(c),
            phase::LIFTED => w.lifted.add(c),
            phase::AIRBORNE => w.airborne.add(c),
            _ => w.rolled.add(c),
        }
        if finished(&p, &st) {
            break;
        }
    }
    (w, derivs)
}

/// Counts the work of up to [`COUNTED_RUNS`] runs of `batch` (run `⌊i·n/k⌋` for `i < k`), each
/// integrated as the bench integrates it, in [`Counted`] on the f64 values (so the steps and
/// branches are the f64 reference's).
pub fn count_batch(batch: &Batch) -> Work {
    let n = batch.jobs.len();
    let k = n.min(COUNTED_RUNS);
    let picks: Vec<usize> = (0..k).map(|i| i * n / k).collect();
    let parts: Vec<(Work, PhaseWork)> = picks
        .par_iter()
        .map(|&i| count_run(&batch.jobs[i], batch))
        .collect();
    let mut w = Work {
        counted_runs: k,
        ..Work::default()
    };
    let mut derivs = PhaseWork::default();
    for (p, d) in &parts {
        w.contact.merge(&p.contact);
        w.lifted.merge(&p.lifted);
        w.airborne.merge(&p.airborne);
        w.rolled.merge(&p.rolled);
        derivs.merge(d);
    }
    let steps = w.contact.steps + w.lifted.steps + w.airborne.steps + w.rolled.steps;
    let flops = w.contact.flops + w.lifted.flops + w.airborne.flops + w.rolled.flops;
    w.flops_per_step = if steps == 0 {
        0.0
    } else {
        flops as f64 / steps as f64
    };
    w.contact_flops_per_step = w.contact.flops_per_step();
    w.lifted_flops_per_step = w.lifted.flops_per_step();
    w.airborne_flops_per_step = w.airborne.flops_per_step();
    w.rolled_flops_per_step = w.rolled.flops_per_step();
    w.contact_derivs_flops = derivs.flops_per_step();
    w
}

/// The machine's documented peak: `cores × clock × SIMD lanes × FMA pipes × 2` FLOP/s.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// CPU model name (`/proc/cpuinfo`), with family and model numbers.
    pub cpu_model: String,
    /// Cores the process may use (`std::thread::available_parallelism`).
    pub cores: usize,
    /// Clock, GHz (`/proc/cpuinfo`'s `cpu MHz` of the first processor; the nominal clock under a
    /// hypervisor, no boost assumed).
    pub clock_ghz: f64,
    /// The widest SIMD the CPU has (`avx512f`, `avx2`+`fma`, else SSE2), bits.
    pub simd_bits: u32,
    /// Lanes per SIMD register: `simd_bits / 32` (f32) and `/ 64` (f64).
    pub lanes_f32: u32,
    pub lanes_f64: u32,
    /// FMA pipes per core ([`FMA_PIPES`]).
    pub fma_pipes: u32,
    /// Peaks, GFLOP/s.
    pub f32_gflops: f64,
    pub f64_gflops: f64,
    /// Where the pipe count comes from.
    pub source: String,
}

/// FMA pipes per core: AMD Zen 2, Zen 3 (this machine: family 25 model 1, EPYC "Milan") and
/// Zen 4 have two 256-bit FMA pipes (FP0, FP1), plus two FP adders not counted here; Intel
/// Haswell to Ice Lake have two FMA ports (0 and 1). WikiChip, "FLOPS" (Zen 2: 2 × 256-bit FMA +
/// 2 × 256-bit add), and vfpbench on Zen 3 (2 × 256-bit FMA + 2 add, as Zen 2).
pub const FMA_PIPES: u32 = 2;

fn cpuinfo_field(text: &str, key: &str) -> Option<String> {
    text.lines()
        .find(|l| l.split(':').next().map(str::trim) == Some(key))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

impl Peak {
    /// This machine's peak (see [`Peak`]).
    pub fn this_machine() -> Peak {
        let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let name = cpuinfo_field(&info, "model name").unwrap_or_else(|| "unknown CPU".into());
        let fam = cpuinfo_field(&info, "cpu family").unwrap_or_default();
        let model = cpuinfo_field(&info, "model").unwrap_or_default();
        let mhz: f64 = cpuinfo_field(&info, "cpu MHz")
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        let flags = cpuinfo_field(&info, "flags").unwrap_or_default();
        let has = |f: &str| flags.split_whitespace().any(|x| x == f);
        let simd_bits = if has("avx512f") {
            512
        } else if has("avx2") && has("fma") {
            256
        } else {
            128
        };
        Peak::new(
            format!("{name} (family {fam}, model {model})"),
            std::thread::available_parallelism().map_or(1, |n| n.get()),
            mhz / 1000.0,
            simd_bits,
        )
    }

    /// The peak of `cores` at `clock_ghz` with `simd_bits`-wide FMA ([`FMA_PIPES`] per core).
    pub fn new(cpu_model: String, cores: usize, clock_ghz: f64, simd_bits: u32) -> Peak {
        let (lanes_f32, lanes_f64) = (simd_bits / 32, simd_bits / 64);
        let peak = |lanes: u32| cores as f64 * clock_ghz * lanes as f64 * FMA_PIPES as f64 * 2.0;
        Peak {
            cpu_model,
            cores,
            clock_ghz,
            simd_bits,
            lanes_f32,
            lanes_f64,
            fma_pipes: FMA_PIPES,
            f32_gflops: peak(lanes_f32),
            f64_gflops: peak(lanes_f64),
            source: "cores × clock × lanes × FMA pipes × 2; 2 FMA pipes per core (AMD Zen 2/3/4, \
                     Intel Haswell–Ice Lake: WikiChip \"FLOPS\"; vfpbench on Zen 3)"
                .into(),
        }
    }
}

/// Memory per vehicle, bytes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Memory {
    /// `Params<f64>` / `Params<f32>`.
    pub params_f64: usize,
    pub params_f32: usize,
    /// `State<f64>` / `State<f32>`.
    pub state_f64: usize,
    pub state_f32: usize,
    /// One run's outcomes (`model::run::Outcome`).
    pub outcome: usize,
    /// A batch's job (`Params<f64>` and its road index).
    pub job: usize,
    /// CPU, per vehicle in a batch: its job and its outcome (the state lives on the stack of the
    /// thread running it, one at a time per thread; the f32 path's `Params<f32>` likewise).
    pub cpu_per_vehicle: usize,
    /// CPU, per thread while a run is integrated, f64 / f32: params cast (f32 only), state and
    /// the RK4 stage vectors (y0, stage state, k1–k4: 6 × N_DYN reals).
    pub cpu_per_thread_f64: usize,
    pub cpu_per_thread_f32: usize,
    /// GPU device memory per vehicle of a chunk (`backend::gpu::BYTES_PER_VEHICLE`: params,
    /// state, counter and its readback copy, road entry, outcome fields and their readback copy),
    /// roads aside.
    #[cfg(feature = "gpu")]
    pub gpu_device_per_vehicle: u64,
    /// GPU host memory per vehicle: the job, the packed params/state/counter/road entry/outcome
    /// fields, the readback (counter, outcome fields) and the outcome.
    #[cfg(feature = "gpu")]
    pub gpu_host_per_vehicle: u64,
    /// GPU private memory per invocation, counted from naga's IR of the kernel
    /// (`backend::gpu::private_mem`): the module-scope `var<private>` variables the entry point
    /// reaches (`Params`, `State`, the road entry) …
    #[cfg(feature = "gpu")]
    pub gpu_private_module_per_invocation: usize,
    /// … and the largest sum of function-local `var`s along one call chain from the entry point
    /// (the RK4 stage vectors among them); the compiler may keep fewer.
    #[cfg(feature = "gpu")]
    pub gpu_private_function_per_invocation: usize,
    /// The whole count: variables, call chain, totals.
    #[cfg(feature = "gpu")]
    pub gpu_private: crate::backend::gpu::private_mem::PrivateMemory,
    /// Device memory of 10⁶ vehicles in flight, GiB (roads aside).
    #[cfg(feature = "gpu")]
    pub gpu_device_gib_per_million: f64,
}

impl Memory {
    /// The sizes of this build, the GPU kernel reading the parameters from `params_in` (the GPU's
    /// sizes only with the `gpu` feature).
    pub fn this_build(
        #[cfg(feature = "gpu")] params_in: crate::backend::gpu::shader::ParamsIn,
    ) -> Memory {
        #[cfg(feature = "gpu")]
        use crate::backend::gpu::layout::{Counter, Outcome32, RoadEntry};
        #[cfg(feature = "gpu")]
        let gpu_dev = crate::backend::gpu::BYTES_PER_VEHICLE;
        let rk4 = 6 * N_DYN;
        #[cfg(feature = "gpu")]
        let private = crate::backend::gpu::private_mem::of_kernel(params_in);
        Memory {
            params_f64: size_of::<Params<f64>>(),
            params_f32: size_of::<Params<f32>>(),
            state_f64: size_of::<State<f64>>(),
            state_f32: size_of::<State<f32>>(),
            outcome: size_of::<Outcome>(),
            job: size_of::<Job>(),
            cpu_per_vehicle: size_of::<Job>() + size_of::<Outcome>(),
            cpu_per_thread_f64: size_of::<State<f64>>() + rk4 * 8,
            cpu_per_thread_f32: size_of::<Params<f32>>() + size_of::<State<f32>>() + rk4 * 4,
            #[cfg(feature = "gpu")]
            gpu_device_per_vehicle: gpu_dev,
            #[cfg(feature = "gpu")]
            gpu_host_per_vehicle: (size_of::<Job>()
                + size_of::<Params<f32>>()
                + size_of::<State<f32>>()
                + 2 * size_of::<Counter>()
                + size_of::<RoadEntry>()
                + 2 * size_of::<Outcome32>()
                + size_of::<Outcome>()) as u64,
            #[cfg(feature = "gpu")]
            gpu_private_module_per_invocation: private.module_bytes,
            #[cfg(feature = "gpu")]
            gpu_private_function_per_invocation: private.function_bytes_deepest,
            #[cfg(feature = "gpu")]
            gpu_private: private,
            #[cfg(feature = "gpu")]
            gpu_device_gib_per_million: gpu_dev as f64 * 1e6 / (1u64 << 30) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_is_the_documented_product() {
        let p = Peak::new("test".into(), 2, 2.45, 256);
        assert_eq!((p.lanes_f32, p.lanes_f64), (8, 4));
        assert!((p.f32_gflops - 2.0 * 2.45 * 8.0 * 2.0 * 2.0).abs() < 1e-9);
        assert!((p.f64_gflops - p.f32_gflops / 2.0).abs() < 1e-9);
    }

    #[test]
    fn cpuinfo_fields_are_read() {
        let text = "processor\t: 0\nmodel\t\t: 1\nmodel name\t: AMD EPYC\ncpu MHz\t\t: 2445.4\n";
        assert_eq!(cpuinfo_field(text, "model").as_deref(), Some("1"));
        assert_eq!(
            cpuinfo_field(text, "model name").as_deref(),
            Some("AMD EPYC")
        );
        assert_eq!(cpuinfo_field(text, "cpu MHz").as_deref(), Some("2445.4"));
    }
}
