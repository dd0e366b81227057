//! What a bench measures: the backends ([`BenchBackend`]), the options ([`BenchOptions`]) with
//! their defaults and checks, and why a bench could not run ([`BenchError`]). Options are named by
//! their field; the command line says which flag each one is.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::backend::BackendError;
use crate::scenario::ScenarioError;
use crate::sweep::plan::{PlanError, RunRuleError};

/// The bundled scenario a bench runs when none is given (the paper's 8-axle vehicle).
pub const DEFAULT_SCENARIO: &str = "scenarios/heavy_duty_ramp.toml";

/// Default vehicle counts.
pub const DEFAULT_VEHICLES: [usize; 3] = [64, 256, 1024];

/// Default simulated time per run, s.
pub const DEFAULT_SIM_TIME_S: f64 = 0.5;

/// Default number of timed calls per measurement (the best counts).
pub const DEFAULT_REPEATS: usize = 3;

/// Most vehicles one measurement may have.
pub const MAX_VEHICLES: usize = 1 << 24;

/// A backend configuration a bench measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum BenchBackend {
    /// The rayon CPU path in f64 (the reference).
    #[serde(rename = "cpu-f64")]
    CpuF64,
    /// The rayon CPU path in f32 (the GPU's twin).
    #[serde(rename = "cpu-f32")]
    CpuF32,
    /// The vectorized CPU path: f32 in sixteen lanes (`backend::cpu_simd`).
    #[serde(rename = "cpu-simd")]
    CpuSimd,
    /// The wgpu GPU path.
    #[serde(rename = "gpu")]
    Gpu,
}

impl BenchBackend {
    /// Every backend, in report order.
    pub const ALL: [BenchBackend; 4] = [
        BenchBackend::CpuF64,
        BenchBackend::CpuF32,
        BenchBackend::CpuSimd,
        BenchBackend::Gpu,
    ];

    /// The name used in reports (and on the command line): `cpu-f64`, `cpu-f32`, `cpu-simd`, `gpu`.
    pub fn name(self) -> &'static str {
        match self {
            BenchBackend::CpuF64 => "cpu-f64",
            BenchBackend::CpuF32 => "cpu-f32",
            BenchBackend::CpuSimd => "cpu-simd",
            BenchBackend::Gpu => "gpu",
        }
    }
}

/// A bench backend name that is none of the known ones.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown backend {name:?}: expected cpu-f64, cpu-f32, cpu-simd, gpu, cpu or all")]
pub struct UnknownBackend {
    pub name: String,
}

impl std::str::FromStr for BenchBackend {
    type Err = UnknownBackend;

    fn from_str(s: &str) -> Result<Self, UnknownBackend> {
        match s.trim() {
            "cpu-f64" => Ok(BenchBackend::CpuF64),
            "cpu-f32" => Ok(BenchBackend::CpuF32),
            "cpu-simd" => Ok(BenchBackend::CpuSimd),
            "gpu" => Ok(BenchBackend::Gpu),
            other => Err(UnknownBackend {
                name: other.to_string(),
            }),
        }
    }
}

impl fmt::Display for BenchBackend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What to measure.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchOptions {
    /// The scenario; `None`: [`DEFAULT_SCENARIO`] (see [`BenchOptions::scenario_path`]).
    pub scenario: Option<PathBuf>,
    /// Vehicle counts, one measurement each (default [`DEFAULT_VEHICLES`]).
    pub vehicles: Vec<usize>,
    /// Simulated time per run, s (default [`DEFAULT_SIM_TIME_S`]); `None`: the scenario's own
    /// `t_end_s`. At most the scenario's `t_end_s`.
    pub sim_time_s: Option<f64>,
    /// Backends to measure, in any order (default all). `Gpu` without a [`Gpu`] passed to
    /// [`bench`] is skipped and listed in [`BenchReport::skipped`].
    pub backends: Vec<BenchBackend>,
    /// GPU steps per dispatch to measure, one row each; empty: the [`Gpu`]'s own setting.
    pub gpu_steps_per_dispatch: Vec<u32>,
    /// GPU workgroup sizes to measure, one row each (with every steps-per-dispatch setting);
    /// empty: the [`Gpu`]'s own setting.
    pub gpu_workgroup_sizes: Vec<u32>,
    /// Timed calls per measurement, ≥ 1 (default [`DEFAULT_REPEATS`]); the best counts.
    pub repeats: usize,
    /// Master seed of the runs' sampled parameters and roads; `None`: the scenario's.
    pub seed: Option<u64>,
}

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions {
            scenario: None,
            vehicles: DEFAULT_VEHICLES.to_vec(),
            sim_time_s: Some(DEFAULT_SIM_TIME_S),
            backends: BenchBackend::ALL.to_vec(),
            gpu_steps_per_dispatch: Vec::new(),
            gpu_workgroup_sizes: Vec::new(),
            repeats: DEFAULT_REPEATS,
            seed: None,
        }
    }
}

impl BenchOptions {
    /// The scenario file: the given one, else [`DEFAULT_SCENARIO`] under the working directory,
    /// else under the crate's source directory (a binary run from its build tree).
    pub fn scenario_path(&self) -> PathBuf {
        if let Some(p) = &self.scenario {
            return p.clone();
        }
        let here = PathBuf::from(DEFAULT_SCENARIO);
        if here.is_file() {
            return here;
        }
        let built = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
        if built.is_file() {
            built
        } else {
            here
        }
    }

    /// Every bad option, each with its [`BenchOptions`] field.
    pub(super) fn check(&self) -> Result<(), BenchError> {
        let mut bad = Vec::new();
        let mut push = |option, reason: String| bad.push(OptionProblem { option, reason });
        if self.vehicles.is_empty() {
            push("vehicles", "give at least one vehicle count".to_string());
        }
        for &n in &self.vehicles {
            if !(1..=MAX_VEHICLES).contains(&n) {
                push(
                    "vehicles",
                    format!("must be in 1..={MAX_VEHICLES}, got {n}"),
                );
            }
        }
        if let Some(t) = self.sim_time_s {
            if !(t.is_finite() && t > 0.0) {
                push(
                    "sim_time_s",
                    format!("must be a positive number of seconds, got {t}"),
                );
            }
        }
        if self.backends.is_empty() {
            push("backends", "give at least one backend".to_string());
        }
        if self.gpu_steps_per_dispatch.contains(&0) {
            push("gpu_steps_per_dispatch", "must be ≥ 1, got 0".to_string());
        }
        if self.gpu_workgroup_sizes.contains(&0) {
            push("gpu_workgroup_sizes", "must be ≥ 1, got 0".to_string());
        }
        if self.repeats == 0 {
            push("repeats", "must be ≥ 1, got 0".to_string());
        }
        if bad.is_empty() {
            Ok(())
        } else {
            Err(BenchError::Options(bad))
        }
    }
}

/// One bad option: its [`BenchOptions`] field (`vehicles`, `sim_time_s`, …) and why.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{option}: {reason}")]
pub struct OptionProblem {
    pub option: &'static str,
    pub reason: String,
}

/// Why a bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// Bad options, every one found (each names its [`BenchOptions`] field).
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Options(Vec<OptionProblem>),
    /// The scenario does not load.
    #[error("{0}")]
    Load(#[from] ScenarioError),
    /// The scenario's sweep cannot be planned.
    #[error("{}: {source}", path.display())]
    Plan {
        path: PathBuf,
        #[source]
        source: PlanError,
    },
    /// The scenario's runs break a rule.
    #[error("{}: {source}", path.display())]
    Rules {
        path: PathBuf,
        #[source]
        source: RunRuleError,
    },
    /// A backend failed a batch.
    #[error("bench on {backend} ({device}), {vehicles} vehicles: {source}")]
    Backend {
        backend: BenchBackend,
        device: String,
        vehicles: usize,
        #[source]
        source: BackendError,
    },
}

impl BenchError {
    /// Whether the input (options, scenario) is at fault, rather than a device: exit 2, not 1.
    pub fn is_input(&self) -> bool {
        !matches!(self, BenchError::Backend { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_options_are_all_reported() {
        let opts = BenchOptions {
            vehicles: vec![0],
            sim_time_s: Some(-1.0),
            backends: vec![],
            gpu_steps_per_dispatch: vec![0],
            gpu_workgroup_sizes: vec![0],
            repeats: 0,
            ..BenchOptions::default()
        };
        let e = opts.check().unwrap_err();
        assert!(e.is_input());
        let BenchError::Options(problems) = &e else {
            panic!("{e:?}")
        };
        let fields: Vec<&str> = problems.iter().map(|p| p.option).collect();
        assert_eq!(
            fields,
            [
                "vehicles",
                "sim_time_s",
                "backends",
                "gpu_steps_per_dispatch",
                "gpu_workgroup_sizes",
                "repeats"
            ]
        );
        assert_eq!(
            e.to_string(),
            "vehicles: must be in 1..=16777216, got 0; sim_time_s: must be a positive number of \
             seconds, got -1; backends: give at least one backend; gpu_steps_per_dispatch: must \
             be ≥ 1, got 0; gpu_workgroup_sizes: must be ≥ 1, got 0; repeats: must be ≥ 1, got 0"
        );
        assert_eq!(
            "cuda".parse::<BenchBackend>().unwrap_err().to_string(),
            "unknown backend \"cuda\": expected cpu-f64, cpu-f32, cpu-simd, gpu, cpu or all"
        );
    }
}
