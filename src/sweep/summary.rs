//! `summary.json`: the scenario echo, backend and device, the sweep's counts, the shard,
//! timings and throughput. A shard writes the same document for its part; `merge` reads the
//! shards' and writes the whole sweep's.
//!
//! Keys in which a merged (or resumed) summary may differ from a single uninterrupted run's:
//! `device`, `timings_s`, `vehicle_steps_per_s`, `chunk_runs`, `chunks`, `resumed_chunks`,
//! `peak_rss_bytes`, `scenario.path` and `merged_from` (present only after a merge). Every other
//! key is equal.

use serde::{Deserialize, Serialize};

/// The scenario a sweep ran.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioEcho {
    /// Its name.
    pub name: String,
    /// The path it was read from.
    pub path: String,
    /// `Scenario::hash` of the resolved scenario (shards must agree on it).
    pub hash: String,
    /// The resolved scenario (`rollsweep check` output).
    pub resolved: String,
}

/// Which part of the sweep this output holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardEcho {
    /// 0-based shard index (0 for a whole sweep).
    pub index: u64,
    /// Number of shards (1 for a whole sweep).
    pub count: u64,
    /// The global run indices `[first, end)` of this output.
    pub runs: [u64; 2],
}

impl ShardEcho {
    /// The shard this output says it is.
    pub fn shard(&self) -> crate::sweep::shard::Shard {
        crate::sweep::shard::Shard {
            index: self.index,
            count: self.count,
        }
    }
}

/// The extra columns of `runs.csv`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Columns {
    /// Further grid axes (also in `cells.csv`).
    pub axes: Vec<String>,
    /// Sampled parameters.
    pub sampled: Vec<String>,
}

/// Wall times, s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Loading, planning and checking every run's parameters.
    pub setup: f64,
    /// Building batches (parameters, roads) and integrating them, summed over chunks (over every
    /// session of a resumed run; over every shard after a merge).
    pub integrate: f64,
    /// Joining the chunks into `runs.csv` and `cells.csv`.
    pub write: f64,
    /// The whole command (this session).
    pub total: f64,
}

/// Static rollover metrics of the scenario's nominal vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleMetrics {
    /// Load-weighted mean track T, m.
    pub track_m: f64,
    /// Total CG height h at static equilibrium, m.
    pub cg_height_m: f64,
    /// Static stability factor T/(2h).
    pub ssf: f64,
    /// Static tip angle atan(T/(2h)), deg.
    pub tip_angle_deg: f64,
}

impl VehicleMetrics {
    /// The metrics of finalized parameters.
    pub fn of(p: &crate::model::params::Params<f64>) -> Self {
        VehicleMetrics {
            track_m: 2.0 * p.mean_half_track_m,
            cg_height_m: p.total_cg_height_m,
            ssf: p.static_stability_factor(),
            tip_angle_deg: p.static_tip_angle_deg(),
        }
    }
}

/// The whole of `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The rollsweep version that wrote it.
    pub rollsweep_version: String,
    pub scenario: ScenarioEcho,
    /// SSF and static tip angle of the nominal vehicle (sampled or swept vehicle parameters:
    /// each run's are in `runs.csv`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleMetrics>,
    /// Backend name (`cpu`, `gpu`).
    pub backend: String,
    /// The device in words.
    pub device: String,
    /// Master seed.
    pub seed: u64,
    /// Runs per cell.
    pub samples: u64,
    /// Cells of the whole grid.
    pub cells: u64,
    /// Runs of the whole sweep (cells × samples).
    pub grid_runs: u64,
    /// Runs in this output.
    pub runs: u64,
    pub shard: ShardEcho,
    pub columns: Columns,
    /// Runs that rolled over (finite runs).
    pub rollovers: u64,
    /// Finite runs without a verdict: neither rolled over nor settled by the end of their
    /// continuation (`simulation.settle_max_s`); never counted as safe.
    #[serde(default)]
    pub undecided_runs: u64,
    /// Runs that went non-finite.
    pub non_finite_runs: u64,
    /// Runs per chunk.
    pub chunk_runs: u64,
    /// Chunks of this output.
    pub chunks: u64,
    /// Chunks taken from the resume journal instead of being run in this session.
    pub resumed_chunks: u64,
    pub timings_s: Timings,
    /// Planned vehicle-steps of this output's runs: Σ t_end/dt (a rolled-over, frozen vehicle
    /// counts its remaining steps too).
    pub vehicle_steps: u64,
    /// `vehicle_steps / timings_s.integrate`.
    pub vehicle_steps_per_s: f64,
    /// Peak resident memory of the process (`VmHWM`, Linux), bytes; `null` elsewhere or after a
    /// merge.
    pub peak_rss_bytes: Option<u64>,
    /// Warnings about the sweep (e.g. samples that are not replicates); absent when none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The shard folders a merge joined.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
}

impl Summary {
    /// Pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary serializes") + "\n"
    }
}

/// Peak resident set size of this process (`VmHWM` of `/proc/self/status`), bytes.
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
