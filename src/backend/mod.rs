//! Backends: where a batch of vehicle runs is integrated. The CPU backends (rayon; f64/f32 and
//! sixteen f32 lanes) are always there; the GPU backend (wgpu, WGSL) is the `gpu` cargo feature.

pub mod agreement;
pub mod cpu;
pub mod cpu_simd;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod select;

pub use cpu::Cpu;
#[cfg(feature = "gpu")]
pub use gpu::Gpu;
pub use select::{select, Choice, Request, SelectError};

use crate::model::params::Params;
use crate::model::run::Outcome;

/// One vehicle run of a batch: its parameters and the road realization it drives on.
#[derive(Clone, Debug)]
pub struct Job {
    /// Parameters (f64 reference; backends cast as they need).
    pub params: Params<f64>,
    /// Index into the batch's road list, or `None` for a flat road.
    pub road: Option<usize>,
}

/// A batch: jobs plus the distinct road profiles they use.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    pub jobs: Vec<Job>,
    pub roads: Vec<crate::model::road::RoadProfile>,
}

/// Which number type a CPU batch is integrated in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// f64: the reference.
    F64,
    /// f32: the GPU's twin.
    F32,
}

/// Why a backend could not finish a batch (a GPU device lost, out of memory, …). A failed batch is
/// an error, never a batch of wrong numbers.
#[derive(Debug, thiserror::Error)]
pub enum BackendError {
    /// The GPU failed (wgpu's reason).
    #[cfg(feature = "gpu")]
    #[error(transparent)]
    Gpu(#[from] gpu::GpuError),
    /// A backend returned another number of outcomes than the batch has jobs.
    #[error("backend {backend} returned {got} outcomes for {runs} runs")]
    OutcomeCount {
        backend: &'static str,
        got: usize,
        runs: usize,
    },
}

/// Checks that `backend` gave one outcome per job of `batch` (a failed batch is an error, never a
/// batch of wrong length that would shift every later run's outcome onto another run).
pub fn check_outcome_count(
    backend: &dyn Backend,
    got: &[Outcome],
    batch: &Batch,
) -> Result<(), BackendError> {
    if got.len() == batch.jobs.len() {
        return Ok(());
    }
    Err(BackendError::OutcomeCount {
        backend: backend.name(),
        got: got.len(),
        runs: batch.jobs.len(),
    })
}

/// How a backend wants a sweep cut into chunks by default (the outputs never depend on it): at
/// least `min_runs` and at most `max_runs` runs per chunk, at most `road_budget_bytes` of road
/// profiles per chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChunkHint {
    pub min_runs: u64,
    pub max_runs: u64,
    pub road_budget_bytes: u64,
}

impl ChunkHint {
    /// The CPU backends: any chunk size from 1, at most 4096 runs and 64 MiB of roads.
    pub const CPU: ChunkHint = ChunkHint {
        min_runs: 1,
        max_runs: 4096,
        road_budget_bytes: 64 << 20,
    };
    /// The GPU: lockstep batches want many vehicles (4096 to 16384) and may hold 128 MiB of roads.
    pub const GPU: ChunkHint = ChunkHint {
        min_runs: 4096,
        max_runs: 16384,
        road_budget_bytes: 2 * (64 << 20),
    };
}

/// A backend integrates batches into per-run outcomes, in job order.
pub trait Backend {
    /// Short name (`cpu`, `gpu`).
    fn name(&self) -> &'static str;
    /// The device in words (CPU model and thread count, or the adapter).
    fn device(&self) -> String;
    /// Runs every job of the batch; one outcome per job, in job order.
    fn run(&self, batch: &Batch) -> Result<Vec<Outcome>, BackendError>;

    /// How a sweep's default chunks are sized for this backend. Default: [`ChunkHint::CPU`].
    fn chunk_hint(&self) -> ChunkHint {
        ChunkHint::CPU
    }

    /// Whether this backend is the f64 reference the others are compared with (`validate` then
    /// tests the CPU's f32 path instead). Default: no.
    fn is_reference(&self) -> bool {
        false
    }

    /// The time history of one run as this backend computes it, where it has its own (the GPU
    /// kernel's f32 history); `None`: the backend has none, and the f64 reference
    /// (`model::run::trace`) stands for it.
    fn own_trace(
        &self,
        _params: &Params<f64>,
        _road: Option<&crate::model::road::RoadProfile>,
        _every: usize,
    ) -> Option<Result<(Vec<crate::model::run::TraceRow>, Outcome), BackendError>> {
        None
    }

    /// [`Backend::run`], adding to `finished` the jobs done while the batch runs (the progress
    /// bar reads it from another thread). Default: all at once at the end.
    fn run_counting(
        &self,
        batch: &Batch,
        finished: &std::sync::atomic::AtomicU64,
    ) -> Result<Vec<Outcome>, BackendError> {
        let out = self.run(batch)?;
        finished.fetch_add(out.len() as u64, std::sync::atomic::Ordering::Relaxed);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Short;
    impl Backend for Short {
        fn name(&self) -> &'static str {
            "short"
        }
        fn device(&self) -> String {
            "none".into()
        }
        fn run(&self, _batch: &Batch) -> Result<Vec<Outcome>, BackendError> {
            Ok(Vec::new())
        }
    }

    #[test]
    fn a_batch_answered_with_too_few_outcomes_is_an_error() {
        let job = Job {
            params: Params::<f64>::default(),
            road: None,
        };
        let batch = Batch {
            jobs: vec![job.clone(), job],
            roads: Vec::new(),
        };
        let got = Short.run(&batch).unwrap();
        let e = check_outcome_count(&Short, &got, &batch).unwrap_err();
        assert_eq!(
            e.to_string(),
            "backend short returned 0 outcomes for 2 runs"
        );
        assert!(check_outcome_count(&Short, &got, &Batch::default()).is_ok());
    }
}
