//! What a bench found: one [`BenchRow`] per measurement and the [`BenchReport`] around them, with
//! what the numbers depend on (counted work, peak, memory, fixed costs) and the vectorized CPU
//! path's targets judged on them.

use std::path::PathBuf;

use serde::Serialize;

use super::options::BenchBackend;
use super::work::{Memory, Peak, Work};

/// One measurement: one backend (and steps-per-dispatch setting) on one batch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchRow {
    /// The backend.
    pub backend: BenchBackend,
    /// Its device in words ([`Backend::device`]).
    pub device: String,
    /// Vehicles in the batch.
    pub vehicles: usize,
    /// GPU steps per dispatch (`None` for the CPU).
    pub steps_per_dispatch: Option<u32>,
    /// GPU invocations per workgroup (`None` for the CPU).
    pub workgroup_size: Option<u32>,
    /// Steps the runs integrated, summed over the batch ([`steps_integrated`]).
    pub vehicle_steps: u64,
    /// Steps the runs would take without stopping early (`vehicles × round(t/dt)`).
    pub planned_steps: u64,
    /// Runs that stopped before the end (rolled over and not followed, or non-finite).
    pub stopped: usize,
    /// Wall time of the best call, s.
    pub wall_s: f64,
    /// Wall time of every timed call, s, in order.
    pub wall_s_all: Vec<f64>,
    /// `vehicle_steps / wall_s`.
    pub vehicle_steps_per_s: f64,
    /// Median wall time of the timed calls, s, and `vehicle_steps` over it.
    pub wall_s_median: f64,
    pub vehicle_steps_per_s_median: f64,
    /// FLOPs per vehicle-step of this batch ([`Work::flops_per_step`], counted in the code).
    pub flops_per_step: f64,
    /// `vehicle_steps_per_s × flops_per_step`, GFLOP/s (best call).
    pub gflops: f64,
    /// The peak the row is measured against, GFLOP/s: the CPU's f64 peak for `cpu-f64`, its f32
    /// peak for `cpu-f32` and for a software GPU adapter (lavapipe runs on the same cores); none
    /// for a hardware GPU (its peak is not known here).
    pub peak_gflops: Option<f64>,
    /// `gflops / peak_gflops`.
    pub fraction_of_peak: Option<f64>,
    /// The fixed cost inside each call, s (median of `repeats` separate calls): CPU, the settle
    /// of the batch's runs on their roads in the row's precision; GPU, a call of the same batch
    /// that integrates one step (the settle on the host, chunk set-up, upload, one dispatch,
    /// readback).
    pub fixed_s: f64,
    /// Vehicle-steps per second with the fixed cost taken out: `vehicle_steps / (wall_s −
    /// fixed_s)`; none when the fixed cost is not below the wall time.
    pub steady_vehicle_steps_per_s: Option<f64>,
    /// `vehicle_steps_per_s` over the `cpu-f64` row's of the same vehicle count in the same run
    /// (none without one).
    pub vs_cpu_f64: Option<f64>,
}

/// The result of [`bench`]: one row per backend (and GPU steps-per-dispatch setting) and vehicle
/// count, plus what the numbers depend on. Serializes to JSON ([`BenchReport::to_json`]); the
/// command line also prints it as a table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// Scenario name.
    pub scenario: String,
    /// Scenario file.
    pub scenario_path: PathBuf,
    /// Grid cells the runs are spread over.
    pub cells: u64,
    /// Simulated time per run, s.
    pub sim_time_s: f64,
    /// The scenario's own simulated time, s.
    pub scenario_t_end_s: f64,
    /// Time step, s.
    pub dt_s: f64,
    /// Master seed of the runs.
    pub seed: u64,
    /// Timed calls per measurement.
    pub repeats: usize,
    /// Rayon threads of the CPU backend.
    pub cpu_threads: usize,
    /// `/proc/loadavg` (1, 5, 15 min) before and after the bench, where there is one: on a
    /// shared machine the numbers depend on it.
    pub load_avg_before: Option<[f64; 3]>,
    pub load_avg_after: Option<[f64; 3]>,
    /// The measurements, by backend, then steps per dispatch, then vehicle count.
    pub rows: Vec<BenchRow>,
    /// Backends asked for but not measured, with the reason.
    pub skipped: Vec<(BenchBackend, String)>,
    /// The counted work of each vehicle count's batch ([`count_batch`]).
    pub work: Vec<Work>,
    /// This machine's documented peak.
    pub peak: Peak,
    /// Memory per vehicle of this build.
    pub memory: Memory,
    /// Fixed costs outside the per-call measurement.
    pub fixed: FixedCosts,
    /// What cpu-simd's lanes did in its timed calls, per vehicle count (empty without cpu-simd).
    pub simd_lanes: Vec<SimdLanes>,
    /// The bench targets of the vectorized CPU path, judged on this run's rows.
    pub targets: Targets,
}

/// What cpu-simd's lanes did in one row's timed calls (summed over the `repeats` calls;
/// `backend::cpu_simd::LaneStats`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimdLanes {
    pub vehicles: usize,
    /// Runs given to the backend.
    pub runs: u64,
    /// Runs on the scalar f32 path from the start (a curb; not starting in road contact).
    pub scalar_from_start: u64,
    /// Runs that left their lane for the scalar f32 path during the run.
    pub left_lanes: u64,
    /// Vehicle-steps integrated in lanes, and that over the row's vehicle-steps (the rest ran
    /// on the scalar f32 path).
    pub lane_steps: u64,
    pub lane_fraction_of_steps: f64,
    /// Live lanes over lane slots stepped (the rest were padding: a group with fewer than eight
    /// vehicles left).
    pub lane_occupancy: f64,
}

/// The bench targets for the vectorized CPU path (README *Benchmarks*), judged on this run
/// (benchmarks, not timed tests: the numbers depend on the machine and its load, printed beside
/// them).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Targets {
    /// Wanted: cpu-simd vehicle-steps/s over cpu-f64's in the same run.
    pub simd_vs_cpu_f64_wanted: f64,
    /// Wanted: cpu-simd's fraction of the f32 peak (judged on the car model).
    pub simd_fraction_of_peak_wanted: f64,
    /// Per vehicle count with a cpu-simd row.
    pub rows: Vec<TargetRow>,
}

/// The targets at one vehicle count.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TargetRow {
    pub vehicles: usize,
    /// cpu-simd / cpu-f64 (best calls), none without a cpu-f64 row; and whether it meets the wanted ratio.
    pub simd_vs_cpu_f64: Option<f64>,
    pub simd_vs_cpu_f64_met: Option<bool>,
    /// cpu-simd's fraction of the f32 peak, and whether it meets the wanted fraction.
    pub simd_fraction_of_peak: f64,
    pub simd_fraction_of_peak_met: bool,
}

/// cpu-simd at least 10× the f64 reference (a bench target: README *Benchmarks*).
pub const TARGET_SIMD_VS_F64: f64 = 10.0;
/// cpu-simd at least 25 % of the f32 peak on the car (a bench target: README *Benchmarks*).
pub const TARGET_SIMD_FRACTION_OF_PEAK: f64 = 0.25;

impl Targets {
    /// The targets judged on `rows`.
    pub fn of(rows: &[BenchRow]) -> Targets {
        Targets {
            simd_vs_cpu_f64_wanted: TARGET_SIMD_VS_F64,
            simd_fraction_of_peak_wanted: TARGET_SIMD_FRACTION_OF_PEAK,
            rows: rows
                .iter()
                .filter(|r| r.backend == BenchBackend::CpuSimd)
                .map(|r| {
                    let frac = r.fraction_of_peak.unwrap_or(0.0);
                    TargetRow {
                        vehicles: r.vehicles,
                        simd_vs_cpu_f64: r.vs_cpu_f64,
                        simd_vs_cpu_f64_met: r.vs_cpu_f64.map(|x| x >= TARGET_SIMD_VS_F64),
                        simd_fraction_of_peak: frac,
                        simd_fraction_of_peak_met: frac >= TARGET_SIMD_FRACTION_OF_PEAK,
                    }
                })
                .collect(),
        }
    }
}

/// Costs paid once, not per call, s.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FixedCosts {
    /// GPU device creation (`Gpu::new`: adapter, device, shader module, layouts), s; measured by
    /// the caller that creates the device (the command line does), else none.
    pub gpu_device_s: Option<f64>,
    /// GPU pipeline builds, one per axle count, s (each with a 4-step run of one vehicle); none
    /// without GPU rows.
    pub gpu_pipeline_s: Option<f64>,
}

impl BenchReport {
    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a bench report serializes")
    }
}
