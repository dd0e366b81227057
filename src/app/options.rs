//! Options several commands share: `--backend` and the GPU's tuning flags.

use clap::ValueEnum;

#[cfg(feature = "gpu")]
use rollsweep::backend::gpu::GpuOptions;
use rollsweep::backend::{Choice, Request};

use super::Error;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum BackendArg {
    Auto,
    Gpu,
    Cpu,
    /// The CPU in sixteen f32 lanes (AVX2 where the CPU has it).
    CpuSimd,
}

impl From<BackendArg> for Choice {
    fn from(b: BackendArg) -> Choice {
        match b {
            BackendArg::Auto => Choice::Auto,
            BackendArg::Gpu => Choice::Gpu,
            BackendArg::Cpu => Choice::Cpu,
            BackendArg::CpuSimd => Choice::CpuSimd,
        }
    }
}

/// GPU tuning flags; none changes any result.
#[derive(clap::Args, Clone, Copy, Debug, Default)]
pub struct GpuFlags {
    /// GPU: device memory one chunk may use, MiB (larger batches are split; results do not change).
    #[arg(long, value_name = "MIB")]
    pub gpu_memory_mib: Option<u64>,
    /// GPU: RK4 steps per vehicle per dispatch (results do not change).
    #[arg(long, value_name = "N")]
    pub steps_per_dispatch: Option<u32>,
    /// GPU: invocations per workgroup (default 64; results do not change).
    #[arg(long, value_name = "N")]
    pub workgroup_size: Option<u32>,
}

impl GpuFlags {
    /// The backend request of `--backend` with these flags (each at least 1; checked in a build
    /// without the `gpu` feature too, where they have nothing to tune).
    #[cfg_attr(not(feature = "gpu"), allow(unused_variables, unused_assignments))]
    pub fn request(self, backend: BackendArg) -> Result<Request, Error> {
        #[cfg(not(feature = "gpu"))]
        let mut o = NoGpuOptions::default();
        #[cfg(feature = "gpu")]
        let mut o = GpuOptions::default();
        if let Some(m) = self.gpu_memory_mib {
            if m == 0 {
                return Err(Error::Input("--gpu-memory-mib: must be at least 1".into()));
            }
            o.memory_budget_bytes = m.saturating_mul(1 << 20);
        }
        if let Some(k) = self.steps_per_dispatch {
            if k == 0 {
                return Err(Error::Input(
                    "--steps-per-dispatch: must be at least 1".into(),
                ));
            }
            o.steps_per_dispatch = k;
        }
        if let Some(w) = self.workgroup_size {
            if w == 0 {
                return Err(Error::Input("--workgroup-size: must be at least 1".into()));
            }
            o.workgroup_size = w;
        }
        Ok(Request {
            choice: backend.into(),
            #[cfg(feature = "gpu")]
            gpu: o,
        })
    }
}

/// Where the flags' values go in a build without the `gpu` feature (checked, then unused).
#[cfg(not(feature = "gpu"))]
#[derive(Default)]
struct NoGpuOptions {
    memory_budget_bytes: u64,
    steps_per_dispatch: u32,
    workgroup_size: u32,
}
