//! The CPU≈GPU case set: runs of the test car (`common::car`) spread over maneuvers, speeds,
//! amplitudes, road friction, rough roads and tipping launches so that some lift a wheel, some
//! roll over (frozen or followed with the free-body contact model) and some do neither.
#![allow(dead_code)]

use rollsweep::backend::{Batch, Job};
use rollsweep::model::params::{maneuver_kind, Params};
use rollsweep::model::road::{generate, RoadClass, RoadSpec};

/// What drives a run towards its thresholds; `scaled` multiplies it to probe how close a run is
/// to a lift-off or rollover threshold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drive {
    /// The steering-wheel amplitude.
    Steering,
    /// The initial roll rate of a tipping launch.
    RollRate,
    /// The initial lateral speed of a curb trip.
    LateralSpeed,
}

/// One case: its job and a label for messages.
#[derive(Clone, Debug)]
pub struct Case {
    pub label: String,
    pub drive: Drive,
}

/// Simulated time of every case, s (short: lavapipe on two cores).
pub const T_END_S: f64 = 3.0;

fn base() -> Params<f64> {
    let mut p = crate::common::car();
    p.t_end_s = T_END_S;
    p.dt_s = 1e-3;
    p
}

fn steered(kind: u32, speed: f64, swa_deg: f64, mu: f64) -> Params<f64> {
    let mut p = base();
    p.maneuver_kind = kind as f64;
    p.swa_amplitude_rad = swa_deg.to_radians();
    p.steer_start_s = 0.2;
    p.steer_rate_rps = 720f64.to_radians();
    p.init_speed_mps = speed;
    p.speed_target_mps = speed;
    p.speed_mode = 0.0;
    p.road_friction_scale = mu;
    p.fishhook_reversal_roll_rate_rps = 1.5f64.to_radians();
    p.dwell_s = 0.5;
    p.sine_frequency_hz = 0.7;
    p
}

/// The cases and their batch (roads: a few class-C realizations).
pub fn cases() -> (Batch, Vec<Case>) {
    let mut jobs = Vec::new();
    let mut info = Vec::new();
    let mut push = |p: Params<f64>, road: Option<usize>, label: String, drive: Drive| {
        jobs.push(Job { params: p, road });
        info.push(Case { label, drive });
    };
    // J-turns: speed × amplitude × friction (96).
    for (si, speed) in [15.0, 20.0, 25.0, 30.0].into_iter().enumerate() {
        for (ai, swa) in [90.0, 160.0, 240.0, 330.0].into_iter().enumerate() {
            for mu in [0.9, 1.2, 1.5, 1.8, 2.1, 2.4] {
                let p = steered(
                    maneuver_kind::J_TURN,
                    speed,
                    swa + 7.0 * si as f64 + 3.0 * ai as f64,
                    mu,
                );
                push(
                    p,
                    None,
                    format!("J-turn {speed} m/s {swa}° mu {mu}"),
                    Drive::Steering,
                );
            }
        }
    }
    // Fishhooks (64), one tenth with a raised CG.
    for speed in [18.0, 22.0, 26.0, 30.0] {
        for swa in [120.0, 200.0, 280.0, 360.0] {
            for mu in [1.0, 1.4, 1.8, 2.2] {
                let mut p = steered(maneuver_kind::FISHHOOK, speed, swa, mu);
                if (speed as i32 + swa as i32) % 3 == 0 {
                    p.sprung_cg_height_m *= 1.15;
                    p.finalize();
                }
                push(
                    p,
                    None,
                    format!("fishhook {speed} m/s {swa}° mu {mu}"),
                    Drive::Steering,
                );
            }
        }
    }
    // Sine with dwell (16).
    for speed in [20.0, 30.0] {
        for swa in [100.0, 180.0, 260.0, 340.0] {
            for mu in [1.2, 2.0] {
                let p = steered(maneuver_kind::SINE_DWELL, speed, swa, mu);
                push(
                    p,
                    None,
                    format!("sine-dwell {speed} m/s {swa}° mu {mu}"),
                    Drive::Steering,
                );
            }
        }
    }
    // Ramp-and-hold on class-C roads (48): 4 realizations.
    let roads: Vec<_> = (0..4)
        .map(|seed| generate(&RoadSpec::new(RoadClass::C, 204.8, 0.1), 1000 + seed))
        .collect();
    for (k, speed) in [12.0, 16.0, 20.0, 24.0].into_iter().enumerate() {
        for swa in [60.0, 120.0, 180.0, 240.0] {
            for mu in [1.0, 1.6, 2.2] {
                let mut p = steered(maneuver_kind::RAMP_HOLD, speed, swa, mu);
                p.steer_rate_rps = 120f64.to_radians();
                let road = (k + swa as usize / 60) % roads.len();
                push(
                    p,
                    Some(road),
                    format!("ramp on class C #{road} {speed} m/s {swa}° mu {mu}"),
                    Drive::Steering,
                );
            }
        }
    }
    // Curb trips (16): sliding sideways into a curb on the right, half followed.
    for (fi, follow) in [false, true].into_iter().enumerate() {
        for v_lat in [2.0, 3.5, 5.0, 6.5] {
            for height in [0.1, 0.2] {
                let mut p = base();
                p.init_speed_mps = 2.0;
                p.init_lateral_speed_mps = -v_lat;
                p.road_friction_scale = 0.6;
                p.curb_active = 1.0;
                p.curb_y_m = -1.0;
                p.curb_height_m = height;
                p.curb_stiffness = 2e7;
                p.curb_exponent = 1.5;
                p.curb_restitution = 0.3;
                p.follow_rollover = if follow { 1.0 } else { 0.0 };
                p.t_end_s = 2.0 + 0.1 * fi as f64;
                push(
                    p,
                    None,
                    format!("curb trip {v_lat} m/s height {height} follow {follow}"),
                    Drive::LateralSpeed,
                );
            }
        }
    }
    // Three axles, the rear two on gas springs, Ackermann on the middle axle (16).
    for speed in [15.0, 25.0] {
        for swa in [120.0, 220.0, 320.0, 420.0] {
            for kind in [maneuver_kind::J_TURN, maneuver_kind::TABLE] {
                let mut p = steered(kind, speed, swa, 1.6);
                p.n_axles = 3.0;
                p.axles[2] = p.axles[1];
                p.axles[1].x_m = -0.4;
                p.axles[1].ackermann_ratio = 0.3;
                for a in &mut p.axles[1..3] {
                    a.spring_kind = 1.0;
                    a.gas_p0_pa = 0.5e6;
                    a.gas_area_m2 = 0.002;
                    a.gas_volume_m3 = 0.0006;
                    a.gas_exponent = 1.3;
                    a.drive_share = 0.5;
                }
                if kind == maneuver_kind::TABLE {
                    // A lane change by table: left, right, back.
                    let a = swa.to_radians();
                    let pts = [(0.0, 0.0), (0.3, 0.0), (0.8, a), (1.3, -a), (1.8, 0.0)];
                    p.table_len = pts.len() as f64;
                    for (k, (t, v)) in pts.into_iter().enumerate() {
                        p.table_t_s[k] = t;
                        p.table_swa_rad[k] = v;
                    }
                }
                p.finalize();
                push(
                    p,
                    None,
                    format!("3-axle gas {kind} {speed} m/s {swa}°"),
                    Drive::Steering,
                );
            }
        }
    }
    // Tipping launches (48): initial roll × roll rate; half followed through the rollover.
    for (fi, follow) in [false, true].into_iter().enumerate() {
        for roll_deg in [4.0f64, 10.0, 16.0, 22.0] {
            for rate in [0.3, 0.8, 1.3, 1.8, 2.3, 2.8] {
                let mut p = base();
                p.init_roll_rad = roll_deg.to_radians();
                p.init_roll_rate_rps = rate + 0.05 * fi as f64;
                p.init_speed_mps = 5.0;
                p.road_friction_scale = if follow { 0.8 } else { 0.0 };
                p.follow_rollover = if follow { 1.0 } else { 0.0 };
                p.t_end_s = 2.0;
                push(
                    p,
                    None,
                    format!("tipping {roll_deg}° {rate} rad/s follow {follow}"),
                    Drive::RollRate,
                );
            }
        }
    }
    (Batch { jobs, roads }, info)
}

/// The batch with every case's drive multiplied by `factor`.
pub fn scaled(batch: &Batch, cases: &[Case], factor: f64) -> Batch {
    let mut b = batch.clone();
    for (job, case) in b.jobs.iter_mut().zip(cases) {
        match case.drive {
            Drive::Steering => {
                job.params.swa_amplitude_rad *= factor;
                let n = job.params.table_len as usize;
                for v in &mut job.params.table_swa_rad[..n] {
                    *v *= factor;
                }
            }
            Drive::RollRate => job.params.init_roll_rate_rps *= factor,
            Drive::LateralSpeed => job.params.init_lateral_speed_mps *= factor,
        }
    }
    b
}

// ---------------------------------------------------------------------------------------------
// The comparison (shared by the case set and the bundled scenarios)
// ---------------------------------------------------------------------------------------------

use std::io::Write;
use std::sync::OnceLock;

use rollsweep::backend::cpu::Cpu;
use rollsweep::backend::gpu::{describe, Gpu, GpuOptions};
use rollsweep::backend::{Backend, Precision};
use rollsweep::model::run::Outcome;

/// The process's GPU backend (built once: compiling the kernel takes seconds on lavapipe), or
/// why there is none.
pub fn gpu() -> Option<&'static Gpu> {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    let g = GPU.get_or_init(|| {
        // wgpu's Vulkan loader wants a private runtime dir; CI containers often have none.
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            let dir = std::env::temp_dir().join(format!("rollsweep-xdg-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
        let gpu = Gpu::new(GpuOptions::default()).map_err(|e| e.to_string())?;
        // Straight to stderr, past the test harness's capture, so the CI log always shows it.
        let _ = writeln!(
            std::io::stderr(),
            "GPU tests run on: {}",
            describe(gpu.adapter_info())
        );
        Ok(gpu)
    });
    match g {
        Ok(g) => Some(g),
        Err(reason) => {
            if std::env::var_os("ROLLSWEEP_REQUIRE_GPU").is_some_and(|v| v != "0") {
                panic!("ROLLSWEEP_REQUIRE_GPU is set but there is no adapter: {reason}");
            }
            let _ = writeln!(std::io::stderr(), "SKIPPED: no adapter: {reason}");
            None
        }
    }
}

/// `|x − y| ≤ max(1e-3·|x|, 1e-4)`.
pub fn close(x: f64, y: f64) -> bool {
    (x - y).abs() <= (1e-3 * x.abs()).max(1e-4)
}

fn rel(x: f64, y: f64) -> f64 {
    (x - y).abs() / x.abs().max(1e-12)
}

fn maxima(o: &Outcome) -> [f64; 3] {
    [o.ltr_max, o.roll_max_deg, o.ay_max_mps2]
}

const MAXIMA: [&str; 3] = ["ltr_max", "roll_max_deg", "ay_max_mps2"];

/// What a comparison found.
pub struct Agreement {
    pub runs: usize,
    /// Rollover verdicts equal between the GPU and CPU-f64.
    pub verdicts_equal: usize,
    /// Runs with a rollover in CPU-f64.
    pub rolled: usize,
    /// Everything that is out of tolerance, one line each.
    pub failures: Vec<String>,
}

/// The CPU-f32 outcomes of `jobs` with one input moved by one f32 ulp: initial speed up and down,
/// drive up and down.
fn ulp_variants(batch: &Batch, cases: &[Case], jobs: &[usize]) -> Vec<Vec<Outcome>> {
    let sub = Batch {
        jobs: jobs.iter().map(|&i| batch.jobs[i].clone()).collect(),
        roads: batch.roads.clone(),
    };
    [(true, 1i32), (true, -1), (false, 1), (false, -1)]
        .into_iter()
        .map(|(speed, d)| {
            let mut b = sub.clone();
            for (j, &i) in b.jobs.iter_mut().zip(jobs) {
                let x = if speed {
                    &mut j.params.init_speed_mps
                } else {
                    match cases[i].drive {
                        Drive::Steering => &mut j.params.swa_amplitude_rad,
                        Drive::RollRate => &mut j.params.init_roll_rate_rps,
                        Drive::LateralSpeed => &mut j.params.init_lateral_speed_mps,
                    }
                };
                *x = f32::from_bits(((*x as f32).to_bits() as i32 + d) as u32) as f64;
            }
            Cpu {
                precision: Precision::F32,
            }
            .run(&b)
        })
        .collect()
}

/// Runs `batch` on the GPU and on the CPU in f32 and in f64, prints the agreement and returns it.
/// The rules are those of `tests/gpu_vs_cpu.rs`; the runs that meet the strict tolerance need no
/// more, the others are classified with further CPU runs (drive ×0.98 and ×1.02 in f64; one-ulp
/// input changes in f32).
pub fn compare(gpu: &Gpu, batch: &Batch, cases: &[Case], what: &str) -> Agreement {
    let n = batch.jobs.len();
    let t0 = std::time::Instant::now();
    let g = gpu.try_run(batch).expect("GPU run");
    let t_gpu = t0.elapsed();
    let f64_run = |b: &Batch| {
        Cpu {
            precision: Precision::F64,
        }
        .run(b)
    };
    let c32 = Cpu {
        precision: Precision::F32,
    }
    .run(batch);
    let c64 = f64_run(batch);
    eprintln!("{what}: {n} runs on {} in {t_gpu:.2?}", gpu.device());

    // The strict checks; only the runs that miss one need the costlier classification below.
    let times_ok = |i: usize| {
        let dt = batch.jobs[i].params.dt_s;
        [
            (c32[i].lift_off_s, g[i].lift_off_s),
            (c32[i].rollover_s, g[i].rollover_s),
            (c64[i].lift_off_s, g[i].lift_off_s),
            (c64[i].rollover_s, g[i].rollover_s),
        ]
        .iter()
        .all(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() <= 2.0 * dt + 1e-9,
            _ => true,
        })
    };
    let maxima_ok = |i: usize| {
        maxima(&c32[i])
            .iter()
            .zip(maxima(&g[i]))
            .all(|(x, y)| close(*x, y))
    };
    let suspects: Vec<usize> = (0..n)
        .filter(|&i| g[i].rollover != c64[i].rollover || !maxima_ok(i) || !times_ok(i))
        .collect();
    // Near a threshold: the CPU-f64 verdicts change with the drive ×0.98 or ×1.02.
    let sub = |idx: &[usize], factor: f64| {
        let b = Batch {
            jobs: idx.iter().map(|&i| batch.jobs[i].clone()).collect(),
            roads: batch.roads.clone(),
        };
        let c: Vec<Case> = idx.iter().map(|&i| cases[i].clone()).collect();
        f64_run(&scaled(&b, &c, factor))
    };
    let (lo_s, hi_s) = (sub(&suspects, 0.98), sub(&suspects, 1.02));
    let mut near = vec![false; n];
    for (k, &i) in suspects.iter().enumerate() {
        near[i] = [&lo_s[k], &hi_s[k]].iter().any(|o| {
            o.rollover != c64[i].rollover || o.lift_off_s.is_some() != c64[i].lift_off_s.is_some()
        });
    }
    let lo_of = |i: usize| {
        suspects
            .iter()
            .position(|&m| m == i)
            .map(|k| lo_s[k].rollover)
    };
    let hi_of = |i: usize| {
        suspects
            .iter()
            .position(|&m| m == i)
            .map(|k| hi_s[k].rollover)
    };
    // Runs whose maxima miss the tolerance; for them, the CPU's own one-ulp spread decides.
    let missing: Vec<usize> = suspects
        .iter()
        .copied()
        .filter(|&i| !near[i] && !maxima_ok(i))
        .collect();
    let variants = ulp_variants(batch, cases, &missing);

    let mut failures = Vec::new();
    let (mut verdicts_equal, mut disagree_near, mut rolled, mut lifted) = (0, 0, 0, 0);
    let mut sensitive_n = 0;
    let mut worst = [(0.0f64, 0usize); 3];
    let mut worst_sensitive = 0.0f64;
    let mut worst_dt = [0.0f64; 4];
    for i in 0..n {
        let (go, fo, ro) = (&g[i], &c32[i], &c64[i]);
        let label = &cases[i].label;
        let dt = batch.jobs[i].params.dt_s;
        rolled += ro.rollover as usize;
        lifted += ro.lift_off_s.is_some() as usize;
        if go.status != 0 && fo.status == 0 {
            failures.push(format!(
                "{label}: the GPU run went non-finite, the CPU-f32 run did not"
            ));
        }
        // Verdicts against the f64 truth.
        if go.rollover == ro.rollover {
            verdicts_equal += 1;
        } else if near[i] {
            disagree_near += 1;
            eprintln!(
                "  near-threshold disagreement: {label}: GPU {} CPU-f32 {} CPU-f64 {} \
                 (x0.98 {:?}, x1.02 {:?})",
                go.rollover,
                fo.rollover,
                ro.rollover,
                lo_of(i),
                hi_of(i)
            );
        } else {
            failures.push(format!(
                "{label}: rollover GPU {} vs CPU-f64 {} and not near a threshold",
                go.rollover, ro.rollover
            ));
        }
        if near[i] {
            continue;
        }
        // Maxima against the f32 twin.
        let spreads = match missing.iter().position(|&m| m == i) {
            Some(k) => {
                let mut s = [0.0f64; 3];
                for v in &variants {
                    for (q, (a, b)) in maxima(&v[k]).iter().zip(maxima(fo)).enumerate() {
                        s[q] = s[q].max((a - b).abs());
                    }
                }
                Some(s)
            }
            None => None,
        };
        let sensitive =
            spreads.is_some_and(|s| maxima(fo).iter().zip(s).any(|(x, d)| !close(*x, x + d)));
        sensitive_n += sensitive as usize;
        for (q, (x, y)) in maxima(fo).into_iter().zip(maxima(go)).enumerate() {
            if sensitive {
                // Rounding-sensitive: within three times the CPU's own one-ulp spread.
                let s = spreads.unwrap()[q];
                worst_sensitive = worst_sensitive.max((x - y).abs() / s.max(1e-12));
                if !close(x, y) && (x - y).abs() > 3.0 * s {
                    failures.push(format!(
                        "{label}: {} CPU-f32 {x} vs GPU {y}, beyond 3x the CPU's one-ulp \
                         spread {s}",
                        MAXIMA[q]
                    ));
                }
                continue;
            }
            if rel(x, y) > worst[q].0 {
                worst[q] = (rel(x, y), i);
            }
            if !close(x, y) {
                failures.push(format!("{label}: {} CPU-f32 {x} vs GPU {y}", MAXIMA[q]));
            }
        }
        // Event times, within two time steps, against both CPU paths.
        for (k, (name, a, b)) in [
            ("lift-off vs f32", fo.lift_off_s, go.lift_off_s),
            ("rollover vs f32", fo.rollover_s, go.rollover_s),
            ("lift-off vs f64", ro.lift_off_s, go.lift_off_s),
            ("rollover vs f64", ro.rollover_s, go.rollover_s),
        ]
        .into_iter()
        .enumerate()
        {
            if let (Some(a), Some(b)) = (a, b) {
                worst_dt[k] = worst_dt[k].max((a - b).abs() / dt);
                if (a - b).abs() > 2.0 * dt + 1e-9 {
                    failures.push(format!("{label}: {name}: CPU {a} s vs GPU {b} s"));
                }
            }
        }
    }
    let near_n = near.iter().filter(|x| **x).count();
    eprintln!(
        "  {lifted} lift off, {rolled} roll over (CPU-f64); {} runs outside the strict \
         tolerance: {near_n} of them near a threshold, {sensitive_n} with rounding-sensitive \
         maxima",
        suspects.len()
    );
    eprintln!(
        "  rollover verdicts GPU vs CPU-f64: {verdicts_equal}/{n} equal ({:.2} %), \
         {disagree_near} differ near a threshold",
        100.0 * verdicts_equal as f64 / n as f64
    );
    for (q, name) in MAXIMA.iter().enumerate() {
        eprintln!(
            "  largest relative GPU vs CPU-f32 difference of {name}: {:.2e} ({})",
            worst[q].0, cases[worst[q].1].label
        );
    }
    if sensitive_n > 0 {
        eprintln!(
            "  rounding-sensitive runs: largest GPU vs CPU-f32 difference {worst_sensitive:.2} \
             times the CPU's own one-ulp spread"
        );
    }
    eprintln!(
        "  largest event-time differences, in time steps: lift-off {:.1} / rollover {:.1} vs \
         f32, lift-off {:.1} / rollover {:.1} vs f64",
        worst_dt[0], worst_dt[1], worst_dt[2], worst_dt[3]
    );
    for f in &failures {
        eprintln!("  FAIL {f}");
    }
    Agreement {
        runs: n,
        verdicts_equal,
        rolled,
        failures,
    }
}

/// The agreement the issue asks for: verdicts equal on ≥ 99.5 % of runs, nothing else failing.
pub fn assert_agreement(a: &Agreement, what: &str) {
    assert!(
        a.verdicts_equal as f64 >= 0.995 * a.runs as f64,
        "{what}: rollover verdicts agree on only {} of {} runs",
        a.verdicts_equal,
        a.runs
    );
    assert!(
        a.failures.is_empty(),
        "{what}: {} failures:\n{}",
        a.failures.len(),
        a.failures.join("\n")
    );
}
