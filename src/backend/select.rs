//! Choosing a backend at run time: the CPU (f64, the reference), the CPU in sixteen f32 lanes, the
//! GPU, or `auto` (the GPU where there is an adapter, else the CPU). [`select`] returns the
//! backend and a line saying which it took and why. Built without the `gpu` feature there is no
//! GPU: `auto` takes the CPU and says so, `gpu` is refused.

use super::cpu::Cpu;
use super::cpu_simd::CpuSimd;
#[cfg(feature = "gpu")]
use super::gpu::{self, Gpu, GpuError, GpuOptions};
use super::Backend;

/// Why `auto` takes the CPU and `gpu` is refused in a build without the `gpu` feature.
#[cfg(not(feature = "gpu"))]
pub const NOT_BUILT: &str = "built without the gpu feature";

/// Which backend is asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Choice {
    /// The GPU if there is an adapter (hardware, else software Vulkan), else the CPU.
    #[default]
    Auto,
    /// The GPU; its absence is an error.
    Gpu,
    /// The CPU in f64.
    Cpu,
    /// The CPU in sixteen f32 lanes (`backend::cpu_simd`).
    CpuSimd,
}

/// A backend request: the choice and the GPU's options (used where a GPU is opened).
#[derive(Clone, Copy, Debug, Default)]
pub struct Request {
    pub choice: Choice,
    #[cfg(feature = "gpu")]
    pub gpu: GpuOptions,
}

/// Why the backend asked for cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum SelectError {
    /// `Choice::Gpu` and no GPU could be opened (wgpu's reason and the fix).
    #[cfg(feature = "gpu")]
    #[error(transparent)]
    NoGpu(#[from] GpuError),
    /// `Choice::Gpu` in a build without the `gpu` feature.
    #[cfg(not(feature = "gpu"))]
    #[error("this rollsweep was {NOT_BUILT} (build it with `--features gpu`, the default)")]
    NotBuilt,
    /// The workgroup size asked for is beyond what the device runs.
    #[error("the device `{device}` allows 1 to {most} invocations per workgroup")]
    WorkgroupSize {
        asked: u32,
        device: String,
        most: u32,
    },
}

/// The backend `request` resolves to, and a line saying which and why (`backend: cpu`, `backend:
/// auto → gpu, adapter …`, `backend: auto → cpu, because …`). `Gpu` uses a hardware GPU, else a
/// software Vulkan adapter such as lavapipe (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME` respected). A
/// workgroup size the opened device cannot run is refused before any work starts.
pub fn select(request: &Request) -> Result<(Box<dyn Backend + Sync>, String), SelectError> {
    #[cfg(feature = "gpu")]
    let fits = |g: &Gpu| -> Result<(), SelectError> {
        let l = g.limits();
        let most = l
            .max_compute_invocations_per_workgroup
            .min(l.max_compute_workgroup_size_x);
        let asked = request.gpu.workgroup_size;
        if asked > most {
            return Err(SelectError::WorkgroupSize {
                asked,
                device: gpu::describe(g.adapter_info()),
                most,
            });
        }
        Ok(())
    };
    match request.choice {
        Choice::Cpu => Ok((Box::new(Cpu::default()), "backend: cpu".into())),
        Choice::CpuSimd => {
            let c = CpuSimd;
            let line = format!("backend: cpu-simd, {}", c.device());
            Ok((Box::new(c), line))
        }
        #[cfg(not(feature = "gpu"))]
        Choice::Gpu => Err(SelectError::NotBuilt),
        #[cfg(not(feature = "gpu"))]
        Choice::Auto => Ok((
            Box::new(Cpu::default()),
            format!("backend: auto → cpu, because {NOT_BUILT}"),
        )),
        #[cfg(feature = "gpu")]
        Choice::Gpu => {
            let g = Gpu::new(request.gpu)?;
            fits(&g)?;
            let line = format!("backend: gpu, adapter {}", gpu::describe(g.adapter_info()));
            Ok((Box::new(g), line))
        }
        #[cfg(feature = "gpu")]
        Choice::Auto => match Gpu::new(request.gpu) {
            Ok(g) => {
                fits(&g)?;
                let info = g.adapter_info();
                let line = format!(
                    "backend: auto → gpu, adapter {}{}",
                    gpu::describe(info),
                    if gpu::is_software(info) {
                        " (software Vulkan: no hardware GPU adapter found)"
                    } else {
                        ""
                    }
                );
                Ok((Box::new(g), line))
            }
            Err(e) => Ok((
                Box::new(Cpu::default()),
                format!("backend: auto → cpu, because {e}"),
            )),
        },
    }
}
