//! `rollsweep bench` as a library (`rollsweep::bench`): the report has one row per backend and
//! vehicle count, and its vehicle-steps are the steps the runs integrated — counted here with
//! the model's own step loop, so a run that rolls over and stops costs only the steps it took.
//! No timing is asserted.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rollsweep::backend::cpu::Cpu;
use rollsweep::backend::gpu::{Gpu, GpuOptions};
use rollsweep::backend::{Batch, Precision};
use rollsweep::bench::{
    batch_steps, bench, bench_batch, steps_integrated, BenchBackend, BenchOptions, BenchReport,
};
use rollsweep::model::contact::RoadView;
use rollsweep::model::params::Params;
use rollsweep::model::run::{finished, step_count};
use rollsweep::model::step::{initial_state, step};
use rollsweep::model::Real;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// The process's GPU backend, or `None` with the reason printed.
fn gpu() -> Option<&'static Gpu> {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    let g = GPU.get_or_init(|| {
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            let dir = std::env::temp_dir().join(format!("rollsweep-xdg-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
        Gpu::new(GpuOptions::default()).map_err(|e| e.to_string())
    });
    match g {
        Ok(g) => Some(g),
        Err(reason) => {
            eprintln!("GPU part skipped: {reason}");
            None
        }
    }
}

/// The curb trip of `scenarios/eger_curb_trip.toml` over four lateral speeds, so that some runs
/// roll over (and stop) within the simulated time and some do not.
fn curb_trip(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(scenarios().join("eger_curb_trip.toml"))
        .unwrap()
        .replace(
            "vehicle = \"vehicles/",
            &format!("vehicle = \"{}/vehicles/", scenarios().display()),
        )
        .replace(
            "[maneuver]",
            "[[grid.axis]]\nparam = \"initial.lateral_speed_mps\"\nvalues = [-2.0, -4.0, -6.5, -9.0]\n\n[maneuver]",
        );
    let path = dir.join("curb_trip_axis.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Steps of one run, counted by stepping it as `model::run::run_one` does.
fn counted<R: Real>(p: &Params<R>) -> u64 {
    let road = RoadView::flat();
    let mut st = initial_state(p);
    let mut n = 0;
    for _ in 0..step_count(p) {
        step(p, &road, &mut st);
        n += 1;
        if finished(p, &st) {
            break;
        }
    }
    n
}

fn counted_batch(batch: &Batch, precision: Precision) -> Vec<u64> {
    assert!(batch.roads.is_empty(), "the counter runs flat roads only");
    batch
        .jobs
        .iter()
        .map(|j| match precision {
            Precision::F64 => counted(&j.params),
            Precision::F32 => counted(&j.params.cast::<f32>()),
        })
        .collect()
}

fn row(r: &BenchReport, b: BenchBackend, n: usize) -> &rollsweep::bench::BenchRow {
    r.rows
        .iter()
        .find(|x| x.backend == b && x.vehicles == n)
        .unwrap_or_else(|| panic!("no row for {b} × {n}"))
}

#[test]
fn report_has_a_row_per_backend_and_vehicle_count() {
    let g = gpu();
    let opts = BenchOptions {
        scenario: Some(scenarios().join("passenger_car_fishhook.toml")),
        vehicles: vec![8, 3],
        sim_time_s: Some(0.2),
        backends: BenchBackend::ALL.to_vec(),
        repeats: 2,
        ..BenchOptions::default()
    };
    let r = bench(&opts, g).unwrap();
    let backends: Vec<BenchBackend> = if g.is_some() {
        BenchBackend::ALL.to_vec()
    } else {
        assert_eq!(r.skipped.len(), 1);
        assert_eq!(r.skipped[0].0, BenchBackend::Gpu);
        vec![BenchBackend::CpuF64, BenchBackend::CpuF32]
    };
    assert_eq!(r.rows.len(), 2 * backends.len());
    assert_eq!(r.scenario, "passenger_car_fishhook");
    assert_eq!(r.sim_time_s, 0.2);
    assert_eq!(r.scenario_t_end_s, 8.0);
    assert_eq!(r.cells, 7 * 7);
    for b in &backends {
        for n in [3, 8] {
            let x = row(&r, *b, n);
            // The fishhook steers from 1 s: nothing stops in 0.2 s.
            assert_eq!(x.planned_steps, n as u64 * 200, "{b} × {n}");
            assert_eq!(x.vehicle_steps, x.planned_steps, "{b} × {n}");
            assert_eq!(x.stopped, 0);
            assert_eq!(x.wall_s_all.len(), 2);
            assert!(x.wall_s > 0.0 && x.wall_s_all.iter().all(|w| *w >= x.wall_s));
            assert!((x.vehicle_steps_per_s * x.wall_s / x.vehicle_steps as f64 - 1.0).abs() < 1e-9);
            assert_eq!(x.steps_per_dispatch.is_some(), *b == BenchBackend::Gpu);
            assert!(!x.device.is_empty());
        }
    }
    // Rows by backend, then vehicle count.
    let keys: Vec<_> = r.rows.iter().map(|x| (x.backend, x.vehicles)).collect();
    let mut sorted = keys.clone();
    sorted.sort();
    assert_eq!(keys, sorted);

    let table = r.to_string();
    for b in &backends {
        assert!(table.contains(b.name()), "{table}");
    }
    assert!(table.contains("vehicle-steps/s"), "{table}");
    let json: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
    assert_eq!(json["rows"].as_array().unwrap().len(), r.rows.len());
    assert_eq!(json["rows"][0]["backend"], "cpu-f64");
    assert_eq!(json["rows"][0]["vehicle_steps"], 600);
}

#[test]
fn vehicle_steps_are_the_steps_the_runs_integrated() {
    let dir = tempfile::tempdir().unwrap();
    let path = curb_trip(dir.path());
    let scn = rollsweep::scenario::load(&path).unwrap();
    let (n, t) = (8, 1.0);
    let batch = bench_batch(&scn, n, t, scn.seed).unwrap();
    assert_eq!(batch.jobs.len(), n);
    // Spread over the four cells, two runs each.
    let mut speeds: Vec<f64> = batch
        .jobs
        .iter()
        .map(|j| j.params.init_lateral_speed_mps)
        .collect();
    speeds.dedup();
    assert_eq!(speeds, [-2.0, -4.0, -6.5, -9.0]);

    let opts = BenchOptions {
        scenario: Some(path),
        vehicles: vec![n],
        sim_time_s: Some(t),
        backends: vec![
            BenchBackend::CpuF64,
            BenchBackend::CpuF32,
            BenchBackend::Gpu,
        ],
        repeats: 1,
        ..BenchOptions::default()
    };
    let g = gpu();
    let r = bench(&opts, g).unwrap();
    let planned = n as u64 * 1000;
    let mut cpu_f32_steps = Vec::new();
    for (b, precision) in [
        (BenchBackend::CpuF64, Precision::F64),
        (BenchBackend::CpuF32, Precision::F32),
    ] {
        let want = counted_batch(&batch, precision);
        let out = Cpu { precision }.outcomes(&batch);
        for (k, (j, o)) in batch.jobs.iter().zip(&out).enumerate() {
            assert_eq!(
                steps_integrated(&j.params, o, precision),
                want[k],
                "{b} run {k}: {o:?}"
            );
        }
        let x = row(&r, b, n);
        assert_eq!(x.vehicle_steps, want.iter().sum::<u64>(), "{b}");
        assert_eq!(x.vehicle_steps, batch_steps(&batch, &out, precision));
        assert_eq!(x.planned_steps, planned);
        let stopped = want.iter().filter(|s| **s < 1000).count();
        assert_eq!(x.stopped, stopped, "{b}");
        assert!(
            (1..n).contains(&stopped),
            "{b}: the test wants some runs to stop and some not, {stopped} of {n} stopped"
        );
        if precision == Precision::F32 {
            cpu_f32_steps = want;
        }
    }
    if let Some(g) = g {
        // The GPU rolls the same runs over within two steps of the CPU's f32 path.
        let out = g.try_run(&batch).unwrap();
        for (k, (j, o)) in batch.jobs.iter().zip(&out).enumerate() {
            let s = steps_integrated(&j.params, o, Precision::F32);
            assert!(
                s.abs_diff(cpu_f32_steps[k]) <= 2,
                "gpu run {k}: {s} vs {}",
                cpu_f32_steps[k]
            );
        }
        let x = row(&r, BenchBackend::Gpu, n);
        assert_eq!(x.vehicle_steps, batch_steps(&batch, &out, Precision::F32));
        assert_eq!(x.planned_steps, planned);
    }
}

#[test]
fn bad_inputs_name_their_flag() {
    let base = BenchOptions {
        scenario: Some(scenarios().join("passenger_car_fishhook.toml")),
        vehicles: vec![2],
        sim_time_s: Some(0.05),
        backends: vec![BenchBackend::CpuF64],
        repeats: 1,
        ..BenchOptions::default()
    };
    let cases = [
        (
            BenchOptions {
                vehicles: vec![],
                ..base.clone()
            },
            "--vehicles",
        ),
        (
            BenchOptions {
                vehicles: vec![4, 0],
                ..base.clone()
            },
            "--vehicles",
        ),
        (
            BenchOptions {
                sim_time_s: Some(0.0),
                ..base.clone()
            },
            "--time",
        ),
        (
            BenchOptions {
                sim_time_s: Some(f64::NAN),
                ..base.clone()
            },
            "--time",
        ),
        (
            BenchOptions {
                sim_time_s: Some(9.0),
                ..base.clone()
            },
            "--time",
        ),
        (
            BenchOptions {
                sim_time_s: Some(1e-4),
                ..base.clone()
            },
            "--time",
        ),
        (
            BenchOptions {
                repeats: 0,
                ..base.clone()
            },
            "--repeats",
        ),
        (
            BenchOptions {
                backends: vec![],
                ..base.clone()
            },
            "--backend",
        ),
        (
            BenchOptions {
                scenario: Some("no/such/scenario.toml".into()),
                ..base.clone()
            },
            "no/such/scenario.toml",
        ),
    ];
    for (opts, needle) in cases {
        let e = bench(&opts, None).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(e.to_string().contains(needle), "{needle} not in {e}");
    }
}
