//! Throughput of the backends (SPEC §6 `bench`): vehicle-steps per second of a fixed small batch
//! of the 8-axle heavy-duty scenario and of the passenger-car fishhook, on the CPU in f64 and f32
//! and on the GPU where an adapter exists (else the GPU group is skipped with a printed reason).
//!
//! Criterion reports `Throughput::Elements` = the vehicle-steps the batch integrates (runs that
//! roll over stop early; see `rollsweep::bench::steps_integrated`).
//!
//! Sizes shrink (or grow) by environment variable:
//! - `ROLLSWEEP_BENCH_VEHICLES`: comma-separated vehicle counts (default `16,64`);
//! - `ROLLSWEEP_BENCH_TIME_S`: simulated seconds per run (default `0.5`).
//!
//! `cargo bench --bench throughput`; `cargo bench --bench throughput -- gpu` for one group.

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rollsweep::backend::cpu::Cpu;
use rollsweep::backend::gpu::{Gpu, GpuOptions};
use rollsweep::backend::{Batch, Precision};
use rollsweep::bench::{batch_steps, bench_batch};

const SCENARIOS: [&str; 2] = ["heavy_duty_ramp", "passenger_car_fishhook"];

fn vehicle_counts() -> Vec<usize> {
    std::env::var("ROLLSWEEP_BENCH_VEHICLES")
        .ok()
        .map(|s| {
            s.split(',')
                .map(|v| {
                    v.trim()
                        .parse()
                        .expect("ROLLSWEEP_BENCH_VEHICLES: counts, e.g. 16,64")
                })
                .collect()
        })
        .unwrap_or_else(|| vec![16, 64])
}

fn sim_time_s() -> f64 {
    std::env::var("ROLLSWEEP_BENCH_TIME_S")
        .ok()
        .map(|s| {
            s.trim()
                .parse()
                .expect("ROLLSWEEP_BENCH_TIME_S: seconds, e.g. 0.5")
        })
        .unwrap_or(0.5)
}

/// (scenario name, vehicles, batch) for every scenario and vehicle count.
fn batches() -> Vec<(&'static str, usize, Batch)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let t = sim_time_s();
    let mut out = Vec::new();
    for name in SCENARIOS {
        let scn = rollsweep::scenario::load(&dir.join(format!("{name}.toml")))
            .unwrap_or_else(|e| panic!("{e}"));
        for n in vehicle_counts() {
            let batch = bench_batch(&scn, n, t, scn.seed).unwrap_or_else(|e| panic!("{e}"));
            out.push((name, n, batch));
        }
    }
    out
}

fn cpu(c: &mut Criterion) {
    let batches = batches();
    for (group, precision) in [("cpu-f64", Precision::F64), ("cpu-f32", Precision::F32)] {
        let cpu = Cpu { precision };
        let mut g = c.benchmark_group(group);
        for (name, n, batch) in &batches {
            let steps = batch_steps(batch, &cpu.outcomes(batch), precision);
            g.throughput(Throughput::Elements(steps));
            g.bench_with_input(BenchmarkId::new(*name, n), batch, |b, batch| {
                b.iter(|| cpu.outcomes(batch))
            });
        }
        g.finish();
    }
}

fn gpu(c: &mut Criterion) {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // wgpu's Vulkan loader wants a private runtime dir.
        let dir = std::env::temp_dir().join(format!("rollsweep-xdg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a runtime dir");
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700))
            .expect("a private runtime dir");
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
    let gpu = match Gpu::new(GpuOptions::default()) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("gpu benches skipped: {e}");
            return;
        }
    };
    let mut g = c.benchmark_group("gpu");
    for (name, n, batch) in &batches() {
        // The first run also builds the pipeline of this axle count (untimed here).
        let out = gpu.try_run(batch).unwrap_or_else(|e| panic!("{e}"));
        g.throughput(Throughput::Elements(batch_steps(
            batch,
            &out,
            Precision::F32,
        )));
        g.bench_with_input(BenchmarkId::new(*name, n), batch, |b, batch| {
            b.iter(|| gpu.try_run(batch).unwrap_or_else(|e| panic!("{e}")))
        });
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5))
}

criterion_group! {
    name = benches;
    config = config();
    targets = cpu, gpu
}
criterion_main!(benches);
