//! The commands behind the `rollsweep` binary (SPEC §6), as library functions so tests can drive
//! them. Each returns the process exit code, or a [`CliError`] that knows its own.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::backend::cpu::Cpu;
use crate::backend::gpu::{self, Gpu, GpuOptions};
use crate::backend::Backend;
use crate::model::contact::RoadView;
use crate::model::params::Params;
use crate::model::road::{generate, try_generate, RoadClass, RoadSpec};
use crate::model::run::{trace as run_trace, Outcome};
use crate::model::tire::{lateral_force_pure, TireCoeffs};
use crate::report::csv_out::{self, num};
use crate::report::write_atomic;
use crate::scenario::{self, Scenario};
use crate::sweep::execute;
use crate::sweep::plan::Plan;
use crate::sweep::progress::count;
use crate::sweep::sample::road_seed;
use crate::sweep::shard::{Shard, ShardSource};
use crate::sweep::SweepError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input (scenario, arguments, files): exit 2.
    #[error("{0}")]
    Input(String),
    /// The command itself failed (I/O, device): exit 1.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

/// `--backend` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendChoice {
    Auto,
    Gpu,
    Cpu,
    /// The vectorized CPU path (`backend::cpu_simd`): f32 in eight lanes.
    CpuSimd,
}

fn load(path: &Path) -> Result<Scenario, CliError> {
    scenario::load(path).map_err(|e| CliError::Input(e.to_string()))
}

/// GPU tuning flags (`--gpu-memory-mib`, `--steps-per-dispatch`, `--workgroup-size`); none
/// changes any result.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GpuFlags {
    /// Device memory one chunk of a batch may use, MiB (default 256).
    pub memory_mib: Option<u64>,
    /// RK4 steps each vehicle runs per dispatch (default 500).
    pub steps_per_dispatch: Option<u32>,
    /// Invocations per workgroup (default 64).
    pub workgroup_size: Option<u32>,
}

impl GpuFlags {
    fn options(self) -> Result<GpuOptions, CliError> {
        let mut o = GpuOptions::default();
        if let Some(m) = self.memory_mib {
            if m == 0 {
                return Err(CliError::Input(
                    "--gpu-memory-mib: must be at least 1".into(),
                ));
            }
            o.memory_budget_bytes = m.saturating_mul(1 << 20);
        }
        if let Some(k) = self.steps_per_dispatch {
            if k == 0 {
                return Err(CliError::Input(
                    "--steps-per-dispatch: must be at least 1".into(),
                ));
            }
            o.steps_per_dispatch = k;
        }
        if let Some(w) = self.workgroup_size {
            if w == 0 {
                return Err(CliError::Input(
                    "--workgroup-size: must be at least 1".into(),
                ));
            }
            o.workgroup_size = w;
        }
        Ok(o)
    }
}

/// The backend a `--backend` choice resolved to.
pub enum Picked {
    Cpu(Cpu),
    CpuSimd(crate::backend::cpu_simd::CpuSimd),
    Gpu(Box<Gpu>),
}

impl Picked {
    /// As a [`Backend`].
    pub fn backend(&self) -> &(dyn Backend + Sync) {
        match self {
            Picked::Cpu(c) => c,
            Picked::CpuSimd(c) => c,
            Picked::Gpu(g) => g.as_ref(),
        }
    }
}

/// Resolves `--backend`: `cpu` → the CPU path (f64); `gpu` → the wgpu device (a hardware GPU,
/// else a software Vulkan adapter such as lavapipe; `WGPU_BACKEND`, `WGPU_ADAPTER_NAME`
/// respected), bad input with wgpu's reason and the fix when there is none; `auto` → the GPU if
/// there is one, else the CPU. Returns the backend and a line saying which it took and why.
pub fn pick_backend(choice: BackendChoice, flags: GpuFlags) -> Result<(Picked, String), CliError> {
    let options = flags.options()?;
    // A workgroup size the device cannot run is bad input (exit 2), said before any work starts.
    let fits = |g: &Gpu| -> Result<(), CliError> {
        let l = g.limits();
        let most = l
            .max_compute_invocations_per_workgroup
            .min(l.max_compute_workgroup_size_x);
        match flags.workgroup_size {
            Some(w) if w > most => Err(CliError::Input(format!(
                "--workgroup-size {w}: the device `{}` allows 1 to {most} invocations per workgroup",
                gpu::describe(g.adapter_info())
            ))),
            _ => Ok(()),
        }
    };
    let cpu = || Picked::Cpu(Cpu::default());
    match choice {
        BackendChoice::Cpu => Ok((cpu(), "backend: cpu".into())),
        BackendChoice::CpuSimd => {
            let c = crate::backend::cpu_simd::CpuSimd;
            let line = format!("backend: cpu-simd, {}", c.device());
            Ok((Picked::CpuSimd(c), line))
        }
        BackendChoice::Gpu => match Gpu::new(options) {
            Ok(g) => {
                fits(&g)?;
                let line = format!("backend: gpu, adapter {}", gpu::describe(g.adapter_info()));
                Ok((Picked::Gpu(Box::new(g)), line))
            }
            Err(e) => Err(CliError::Input(format!("--backend gpu: {e}"))),
        },
        BackendChoice::Auto => match Gpu::new(options) {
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
                Ok((Picked::Gpu(Box::new(g)), line))
            }
            Err(e) => Ok((cpu(), format!("backend: auto → cpu, because {e}"))),
        },
    }
}

/// Up to this many runs, `check` applies the per-run rules to every run of the sweep.
pub const CHECK_ALL_RUNS: u64 = 1_000_000;

/// `rollsweep check SCENARIO`.
pub fn check(path: &Path) -> Result<ExitCode, CliError> {
    let scn = load(path)?;
    // The per-run rules `run` applies: every run when there are at most CHECK_ALL_RUNS (so a
    // scenario `check` passes, `run` with its samples accepts), and always the nominal values
    // and the extremes of the bounded distributions.
    let plan = Plan::new(&scn, scn.samples, scn.seed).map_err(CliError::Input)?;
    let per_run = if plan.runs() <= CHECK_ALL_RUNS {
        plan.validate()
    } else {
        Ok(())
    };
    per_run
        .and_then(|_| plan.validate_extremes())
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    print!("{}", vehicle_metrics_comment(&scn.template));
    print!("{}", scn.resolved_toml());
    Ok(ExitCode::SUCCESS)
}

/// The static rollover metrics of a vehicle as TOML comment lines (`check` prints them first).
pub fn vehicle_metrics_comment(p: &Params<f64>) -> String {
    format!(
        "# static stability factor SSF = T/(2h) = {:.4} (load-weighted track T = {:.4} m, total CG \
         height h = {:.4} m)\n# static tip angle atan(T/(2h)) = {:.2}°\n",
        p.static_stability_factor(),
        2.0 * p.mean_half_track_m,
        p.total_cg_height_m,
        p.static_tip_angle_deg()
    )
}

/// Options of `rollsweep run`.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub scenario: PathBuf,
    pub backend: BackendChoice,
    pub out: PathBuf,
    /// Runs per cell (default: the scenario's `sampling.samples`, else 1).
    pub samples: Option<usize>,
    pub seed: Option<u64>,
    pub allow_non_finite: bool,
    pub quiet: bool,
    /// `--shard I/N` (0-based).
    pub shard: Option<String>,
    /// `--shard-count N`: the shard count for `JOB_COMPLETION_INDEX` (Kubernetes Indexed Jobs).
    pub shard_count: Option<u64>,
    /// `--chunk-runs N`: runs per chunk (default: about 2e6 vehicle-steps, see
    /// `sweep::execute::default_chunk_runs`).
    pub chunk_runs: Option<u64>,
    /// `--resume`: continue from `OUT/.rollsweep-partial`.
    pub resume: bool,
    /// GPU tuning.
    pub gpu: GpuFlags,
}

/// Environment variable of the interrupt test hook: stop as if signalled after this many chunks.
pub const STOP_AFTER_CHUNKS_ENV: &str = "ROLLSWEEP_STOP_AFTER_CHUNKS";

fn sweep_err(e: SweepError) -> CliError {
    match e {
        SweepError::Input(m) => CliError::Input(m),
        SweepError::Failed(m) | SweepError::Interrupted(m) => CliError::Failed(m),
    }
}

/// `rollsweep run`: every cell × sample of the grid (or of one shard), chunk by chunk, outputs
/// written atomically; exit 130 when interrupted (the journal keeps the chunks done).
pub fn run(o: &RunOptions) -> Result<ExitCode, CliError> {
    let t0 = Instant::now();
    let scn = load(&o.scenario)?;
    let samples = match o.samples {
        Some(0) => return Err(CliError::Input("--samples: must be at least 1".into())),
        Some(n) => n as u64,
        None => scn.samples,
    };
    let seed = o.seed.unwrap_or(scn.seed);
    let plan = Plan::new(&scn, samples, seed).map_err(CliError::Input)?;
    let (shard, source) =
        Shard::resolve(o.shard.as_deref(), o.shard_count, |k| std::env::var(k).ok())
            .map_err(CliError::Input)?;
    // Only this shard's runs: a shard's setup costs what its own runs cost.
    plan.validate_runs(shard.runs(plan.cells(), plan.samples))
        .map_err(|e| CliError::Input(format!("{}: {e}", o.scenario.display())))?;
    if let Some(w) = plan.replicates_warning() {
        // Said even with --quiet: it is about the results, not the progress.
        eprintln!("rollsweep: warning: {}: {w}", o.scenario.display());
    }
    if o.chunk_runs == Some(0) {
        return Err(CliError::Input("--chunk-runs: must be at least 1".into()));
    }
    let stop_after_chunks = match std::env::var(STOP_AFTER_CHUNKS_ENV) {
        Err(_) => None,
        Ok(v) => Some(v.trim().parse::<u64>().map_err(|_| {
            CliError::Input(format!("{STOP_AFTER_CHUNKS_ENV}={v}: not a whole number"))
        })?),
    };
    let (picked, msg) = pick_backend(o.backend, o.gpu)?;
    let backend = picked.backend();
    if !o.quiet {
        eprintln!("rollsweep: {msg}; device {}", backend.device());
        match source {
            ShardSource::Slurm => eprintln!(
                "rollsweep: shard {shard} from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT"
            ),
            ShardSource::Kubernetes => {
                eprintln!("rollsweep: shard {shard} from JOB_COMPLETION_INDEX and --shard-count")
            }
            _ => {}
        }
    }
    crate::fsio::prepare_output_dir("--out", &o.out, &execute::OUTPUT_FILES)
        .map_err(CliError::Input)?;
    let opts = execute::Options {
        out: o.out.clone(),
        scenario_path: o.scenario.display().to_string(),
        shard,
        chunk_runs: o.chunk_runs,
        resume: o.resume,
        quiet: o.quiet,
        stop_after_chunks,
        setup_s: t0.elapsed().as_secs_f64(),
    };
    let summary = match execute::execute(&plan, backend, &opts) {
        Ok(s) => s,
        Err(SweepError::Interrupted(m)) => {
            eprintln!("rollsweep: {m}");
            return Ok(ExitCode::from(130));
        }
        Err(e) => return Err(sweep_err(e)),
    };
    if !o.quiet {
        eprintln!(
            "rollsweep: {}, {}, {} undecided, {:.2} s integrating, {:.3e} vehicle-steps/s → {}",
            count(summary.runs, "run"),
            count(summary.rollovers, "rollover"),
            summary.undecided_runs,
            summary.timings_s.integrate,
            summary.vehicle_steps_per_s,
            o.out.display()
        );
    }
    finish_non_finite(summary.non_finite_runs, o.allow_non_finite)
}

fn finish_non_finite(non_finite: u64, allow: bool) -> Result<ExitCode, CliError> {
    if non_finite > 0 {
        eprintln!(
            "rollsweep: {non_finite} runs went non-finite or diverged (status non_finite or \
             diverged in runs.csv; counted in cells.csv's non_finite and left out of its \
             probabilities)"
        );
        if !allow {
            return Ok(ExitCode::from(1));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `rollsweep merge --out DIR SHARD_DIR…`: joins shard outputs into the files one run writes.
pub fn merge(
    out: &Path,
    dirs: &[PathBuf],
    allow_non_finite: bool,
    quiet: bool,
) -> Result<ExitCode, CliError> {
    let summary = crate::sweep::merge::merge(out, dirs).map_err(sweep_err)?;
    if !quiet {
        eprintln!(
            "rollsweep: merged {}: {}, {}, {} → {}",
            count(dirs.len() as u64, "shard"),
            count(summary.runs, "run"),
            count(summary.cells, "cell"),
            count(summary.rollovers, "rollover"),
            out.display()
        );
    }
    finish_non_finite(summary.non_finite_runs, allow_non_finite)
}

/// `rollsweep trace`.
pub fn trace(
    path: &Path,
    speed: f64,
    swa: f64,
    sample: usize,
    backend: BackendChoice,
    out: Option<&Path>,
    every: Option<usize>,
    plot: Option<&Path>,
) -> Result<ExitCode, CliError> {
    if let Some(f) = out {
        crate::fsio::check_output_file("--out", f).map_err(CliError::Input)?;
    }
    if let Some(f) = plot {
        crate::fsio::check_output_file("--plot", f).map_err(CliError::Input)?;
    }
    let scn = load(path)?;
    if sample as u64 >= scn.samples {
        return Err(CliError::Input(format!(
            "--sample: {sample} is beyond the scenario's samples: {} has {} sample{} per cell \
             (0..{}); to trace a sample of a sweep run with `--samples N`, set \
             sampling.samples = N in the scenario",
            path.display(),
            scn.samples,
            if scn.samples == 1 { "" } else { "s" },
            scn.samples
        )));
    }
    let (p, profile) = trace_run(&scn, speed, swa, sample as u64);
    eprint!(
        "rollsweep: {}",
        vehicle_metrics_comment(&p)
            .replace("\n# ", "; ")
            .replacen("# ", "", 1)
    );
    let swa_max = p.swa_max_rad.to_degrees();
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(CliError::Input(format!(
            "--speed: {speed} m/s must be finite and ≥ 0"
        )));
    }
    if !swa.is_finite() || swa.abs() > swa_max + 1e-9 {
        return Err(CliError::Input(format!(
            "--swa: {swa}° is beyond the vehicle's maximum steering-wheel angle {swa_max}°"
        )));
    }
    let road = match &profile {
        Some(r) => RoadView {
            left: &r.left,
            right: &r.right,
            dx: r.dx_m,
        },
        None => RoadView::flat(),
    };
    let every = every.unwrap_or(((0.01_f64 / p.dt_s).round() as usize).max(1));
    let (picked, msg) = pick_backend(backend, GpuFlags::default())?;
    eprintln!("rollsweep: {msg}");
    let (rows, outcome) = match &picked {
        Picked::Cpu(_) | Picked::CpuSimd(_) => run_trace(&p, &road, every),
        // The kernel's own history (f32), not a CPU replay.
        Picked::Gpu(g) => {
            let (mut rows, o) = g
                .trace(&p, profile.as_ref(), every)
                .map_err(|e| CliError::Failed(format!("trace on the GPU failed: {e}")))?;
            rows.iter_mut().for_each(shortest_f32);
            (rows, o)
        }
    };
    let text = csv_out::trace_table(&rows, p.axle_count());
    emit(out, &text)?;
    if let Some(f) = plot {
        crate::report::plot::write_trace_svg(f, &rows, &outcome, &scn.name, speed, swa)
            .map_err(|e| CliError::Failed(format!("--plot {}: {e}", f.display())))?;
    }
    eprintln!("rollsweep: {}", describe(&outcome));
    Ok(ExitCode::SUCCESS)
}

/// A trace row of f32 numbers printed as f32s: each value replaced by the f64 with its shortest
/// f32 decimal form (`0.01`, not `0.010000000707805157`).
fn shortest_f32(r: &mut crate::model::run::TraceRow) {
    let w = |x: &mut f64| *x = (*x as f32).to_string().parse().unwrap_or(*x);
    for x in [
        &mut r.speed_mps,
        &mut r.swa_deg,
        &mut r.ay_mps2,
        &mut r.yaw_rate_rps,
        &mut r.roll_deg,
        &mut r.roll_rate_dps,
        &mut r.ltr,
        &mut r.boundary_margin,
    ] {
        w(x);
    }
    if let Some(t) = r.ttr_s.as_mut() {
        w(t);
    }
    r.fz_n.iter_mut().for_each(w);
}

/// The parameters and road `trace` runs: on the grid, exactly run (cell, `sample`) of
/// `rollsweep run` (its sampled parameters and its road; with further grid axes, the first cell
/// at this speed and angle, said on stderr); off the grid, the nominal vehicle on the road of no
/// cell.
fn trace_run(
    scn: &Scenario,
    speed: f64,
    swa: f64,
    sample: u64,
) -> (Params<f64>, Option<crate::model::road::RoadProfile>) {
    if let Ok(plan) = Plan::new(scn, scn.samples.max(sample + 1), scn.seed) {
        if let Some(c) = (0..plan.cells()).find(|c| {
            let v = plan.cell(*c);
            v.speed_mps == speed && v.swa_deg == swa
        }) {
            let run = plan.run(c, sample);
            if !scn.axes.is_empty() {
                let v = plan.cell(c);
                let axes: Vec<String> = plan
                    .axis_columns()
                    .iter()
                    .zip(&v.axes)
                    .map(|(n, x)| format!("{n} = {x}"))
                    .collect();
                eprintln!("rollsweep: cell {c} ({}), sample {sample}", axes.join(", "));
            }
            let road = run
                .road
                .map(|spec| generate(&spec, road_seed(scn.seed, c as usize, sample as usize)));
            return (run.params, road);
        }
    }
    let road = scn
        .road
        .as_ref()
        .map(|spec| generate(spec, road_seed(scn.seed, usize::MAX, sample as usize)));
    (scn.params_for(speed, swa), road)
}

/// One-line account of an outcome.
pub fn describe(o: &Outcome) -> String {
    let mut s = format!(
        "max |LTR| {:.3}, max roll {:.1}°, max |a_y| {:.2} m/s²",
        o.ltr_max, o.roll_max_deg, o.ay_max_mps2
    );
    // `lift_off_s` is the first time any one tire carried no load, not a lifted side (issue 11).
    if let Some(t) = o.lift_off_s {
        let _ = write!(s, ", first tire unloaded at {t:.3} s");
    }
    match o.rollover_s {
        Some(t) => {
            let _ = write!(s, ", ROLLOVER at {t:.3} s");
        }
        None if o.undecided => s.push_str(
            ", UNDECIDED (neither rolled over nor settled by the end of the continuation, \
             simulation.settle_max_s)",
        ),
        None => s.push_str(", no rollover"),
    }
    if let Some(b) = o.boundary_s {
        let _ = write!(s, ", stability boundary crossed at {b:.3} s");
    }
    if let Some(w) = o.warning_lead_s() {
        let _ = write!(s, " (warning lead {w:.3} s)");
    }
    if let Some(w) = o.ttr_warning_s {
        let _ = write!(s, ", time-to-rollover warning at {w:.3} s");
        if let Some(l) = o.ttr_lead_s() {
            let _ = write!(s, " (lead {l:.3} s)");
        }
    }
    if let Some(t) = o.wheel_contact_s {
        let _ = write!(s, ", wheels touch the road at {t:.3} s");
    }
    if let Some(t) = o.body_contact_s {
        let _ = write!(s, ", body / roll cage touches at {t:.3} s");
    }
    if let Some(q) = o.quarter_turns {
        let _ = write!(s, ", {q} quarter turns");
    }
    if let Some(t) = o.non_finite_s {
        if o.status == crate::model::state::status::DIVERGED {
            let _ = write!(
                s,
                ", DIVERGED at {t:.3} s (beyond the state sanity bound: a rate, speed or heave no \
                 vehicle reaches)"
            );
        } else {
            let _ = write!(s, ", NON-FINITE at {t:.3} s");
        }
    }
    s
}

fn emit(out: Option<&Path>, text: &str) -> Result<(), CliError> {
    match out {
        Some(path) => write_atomic(path, text.as_bytes()).map_err(|e| {
            let msg = format!("--out {}: {e}", path.display());
            if e.kind() == std::io::ErrorKind::InvalidInput {
                CliError::Input(msg)
            } else {
                CliError::Failed(msg)
            }
        }),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Most points `tire-curve` prints (slip angles × loads).
pub const MAX_CURVE_POINTS: usize = 1_000_000;

/// `rollsweep tire-curve`.
pub fn tire_curve(
    tire: &Path,
    fz: &[f64],
    from: f64,
    to: f64,
    step: f64,
    mu: f64,
) -> Result<ExitCode, CliError> {
    let name = tire.display().to_string();
    let coeffs: TireCoeffs<f64> = if tire
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tir"))
    {
        let text = crate::fsio::read_text(tire)
            .map_err(|e| CliError::Input(format!("{name}: cannot read: {e}")))?;
        scenario::tir::parse_tir(&text, &name).map_err(|e| CliError::Input(e.to_string()))?
    } else {
        load(tire)?.template.tire
    };
    let mut bad = Vec::new();
    if fz.iter().any(|f| !f.is_finite() || *f < 0.0) {
        bad.push("--fz: loads must be finite and ≥ 0 N".to_string());
    }
    if !(step.is_finite() && step > 0.0) {
        bad.push("--step: must be > 0".into());
    }
    if !(from.is_finite() && to.is_finite() && to >= from) {
        bad.push("--from/--to: need finite from ≤ to".into());
    }
    if !(mu.is_finite() && mu >= 0.0) {
        bad.push("--mu: must be ≥ 0".into());
    }
    if bad.is_empty() {
        // Points per load, counted in f64 so that a huge range cannot overflow the count.
        let per_load = ((to - from) / step).floor() + 1.0;
        let points = per_load * fz.len() as f64;
        if !(points.is_finite() && points <= MAX_CURVE_POINTS as f64) {
            bad.push(format!(
                "--from/--to/--step: {} slip angles × {} loads = {points:.3e} points; at most \
                 {MAX_CURVE_POINTS} (a larger --step or a narrower range)",
                per_load,
                fz.len()
            ));
        }
    }
    if !bad.is_empty() {
        return Err(CliError::Input(bad.join("\n")));
    }
    let mut s = String::from("fz_n,slip_angle_deg,fy_n\n");
    let n = ((to - from) / step).floor() as usize;
    for &f in fz {
        for k in 0..=n {
            let a = from + k as f64 * step;
            let fy = lateral_force_pure(&coeffs, f, a.to_radians(), 0.0, mu);
            let _ = writeln!(s, "{},{},{}", num(f), num(a), num(fy));
        }
    }
    print!("{s}");
    Ok(ExitCode::SUCCESS)
}

/// `rollsweep road`.
pub fn road(
    class: &str,
    length: f64,
    dx: f64,
    seed: u64,
    out: Option<&Path>,
) -> Result<ExitCode, CliError> {
    if let Some(f) = out {
        crate::fsio::check_output_file("--out", f).map_err(CliError::Input)?;
    }
    let class: RoadClass = class
        .parse()
        .map_err(|e| CliError::Input(format!("--class: {e}")))?;
    let mut spec = RoadSpec::new(class, length, dx);
    if dx.is_finite() && dx > 0.0 && spec.n_max > 0.5 / dx {
        // A coarse grid cannot carry the full band: keep what it can (below Nyquist) and say so.
        spec.n_max = 0.5 / dx;
        eprintln!(
            "rollsweep: dx = {dx} m resolves wavenumbers only up to {:.4} cycles/m; the profile is band-limited there",
            spec.n_max
        );
    }
    let profile = try_generate(&spec, seed).map_err(|errs| {
        CliError::Input(
            errs.iter()
                .map(|e| format!("--length/--dx: {e}"))
                .collect::<Vec<_>>()
                .join("\n"),
        )
    })?;
    let mut s = String::from("x_m,z_left_m,z_right_m\n");
    for (k, (l, r)) in profile.left.iter().zip(&profile.right).enumerate() {
        let _ = writeln!(
            s,
            "{},{},{}",
            num(k as f64 * profile.dx_m),
            num(*l),
            num(*r)
        );
    }
    emit(out, &s)?;
    Ok(ExitCode::SUCCESS)
}

/// Options of `rollsweep validate`.
#[derive(Clone, Debug)]
pub struct ValidateOptions {
    pub scenario: PathBuf,
    pub backend: BackendChoice,
    /// Runs per cell (default 1).
    pub samples: Option<usize>,
    pub seed: Option<u64>,
    pub gpu: GpuFlags,
}

/// `rollsweep validate SCENARIO`: every cell × `samples` of the scenario on the chosen backend and
/// on the CPU in f32 and f64 (`validate::compare`); prints the agreement on stdout. Exit 0 within
/// tolerance, 1 not.
pub fn validate(o: &ValidateOptions) -> Result<ExitCode, CliError> {
    let scn = load(&o.scenario)?;
    let samples = match o.samples {
        Some(0) => return Err(CliError::Input("--samples: must be at least 1".into())),
        Some(n) => n as u64,
        None => 1,
    };
    let seed = o.seed.unwrap_or(scn.seed);
    let plan = Plan::new(&scn, samples, seed).map_err(CliError::Input)?;
    plan.validate()
        .map_err(|e| CliError::Input(format!("{}: {e}", o.scenario.display())))?;
    let (picked, msg) = pick_backend(o.backend, o.gpu)?;
    eprintln!("rollsweep: {msg}");
    let f32_cpu;
    let tested: &dyn Backend = match &picked {
        Picked::Gpu(g) => g.as_ref(),
        Picked::CpuSimd(c) => c,
        Picked::Cpu(_) => {
            eprintln!(
                "rollsweep: no GPU: validating the CPU's f32 path against its f64 path instead"
            );
            f32_cpu = Cpu {
                precision: crate::backend::Precision::F32,
            };
            &f32_cpu
        }
    };
    let (batch, _) = plan.batch(0..plan.runs());
    let labels: Vec<String> = (0..plan.runs())
        .map(|r| {
            let (c, k) = (r / samples, r % samples);
            let v = plan.cell(c);
            let mut l = format!("cell {c} ({} m/s, {}°", num(v.speed_mps), num(v.swa_deg));
            for (n, x) in plan.axis_columns().iter().zip(&v.axes) {
                let _ = write!(l, ", {n} = {}", num(*x));
            }
            let _ = write!(l, ") sample {k}");
            l
        })
        .collect();
    let drives: Vec<crate::validate::Drive> = batch
        .jobs
        .iter()
        .map(|j| crate::validate::Drive::of(&j.params))
        .collect();
    eprintln!(
        "rollsweep: {} runs ({} cells × {samples}) on the tested path, CPU f32 and CPU f64",
        batch.jobs.len(),
        plan.cells()
    );
    let t0 = Instant::now();
    let a = crate::validate::compare(tested, &batch, &drives, &labels)
        .map_err(|e| CliError::Failed(format!("validate: {e}")))?;
    print!("{}", a.report());
    eprintln!(
        "rollsweep: validate took {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    Ok(if a.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `rollsweep bench`: vehicle-steps per second per backend and vehicle count (`bench::bench`),
/// printed as a table or JSON. The GPU rows need an adapter: asked for explicitly (`--backend
/// gpu`), its absence is bad input (exit 2); in `all`, its rows are left out with the reason.
#[allow(clippy::too_many_arguments)]
pub fn bench(
    scenario: Option<PathBuf>,
    vehicles: Vec<usize>,
    time_s: Option<f64>,
    backends: &str,
    steps_per_dispatch: Vec<u32>,
    workgroup_size: Vec<u32>,
    repeats: usize,
    json: bool,
) -> Result<ExitCode, CliError> {
    use crate::bench::{BenchBackend, BenchOptions};
    let list = BenchBackend::parse_list(backends).map_err(CliError::Input)?;
    let explicit_gpu = backends
        .split(',')
        .any(|b| b.trim().eq_ignore_ascii_case("gpu"));
    let defaults = BenchOptions::default();
    let opts = BenchOptions {
        scenario,
        vehicles,
        sim_time_s: time_s.or(defaults.sim_time_s),
        backends: list.clone(),
        gpu_steps_per_dispatch: steps_per_dispatch,
        gpu_workgroup_sizes: workgroup_size,
        repeats,
        ..defaults
    };
    let t_device = Instant::now();
    let gpu = if list.contains(&BenchBackend::Gpu) {
        match Gpu::new(GpuOptions::default()) {
            Ok(g) => {
                eprintln!("rollsweep: GPU adapter {}", gpu::describe(g.adapter_info()));
                Some(g)
            }
            Err(e) if explicit_gpu => return Err(CliError::Input(format!("--backend gpu: {e}"))),
            Err(e) => {
                eprintln!("rollsweep: no GPU rows: {e}");
                None
            }
        }
    } else {
        None
    };
    let device_s = gpu.as_ref().map(|_| t_device.elapsed().as_secs_f64());
    let mut report = crate::bench::bench(&opts, gpu.as_ref()).map_err(|e| {
        if e.is_input() {
            CliError::Input(e.to_string())
        } else {
            CliError::Failed(e.to_string())
        }
    })?;
    report.fixed.gpu_device_s = device_s;
    if json {
        println!("{}", report.to_json());
    } else {
        print!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}

/// `rollsweep converge`: the time-step convergence study of a scenario
/// ([`crate::bench::dt_study`]).
pub fn converge(
    path: &Path,
    dt_ms: &[f64],
    samples: u64,
    json: bool,
) -> Result<ExitCode, CliError> {
    use crate::bench::dt_study;
    if let Some(bad) = dt_ms
        .iter()
        .find(|d| !(d.is_finite() && **d > 0.0 && **d <= 100.0))
    {
        return Err(CliError::Input(format!(
            "--dt-ms: {bad} is not a time step in (0, 100] ms"
        )));
    }
    if samples == 0 || samples > 1_000_000 {
        return Err(CliError::Input(format!(
            "--samples: {samples} is not a run count in 1..=1000000"
        )));
    }
    let scn = scenario::load(path).map_err(|e| CliError::Input(e.to_string()))?;
    let dts: Vec<f64> = dt_ms.iter().map(|d| d * 1e-3).collect();
    let study = dt_study::study(&scn, samples, &dts, |row| {
        eprintln!(
            "rollsweep: dt {} ms: {} in {:.1} s",
            num(row.dt_s * 1e3),
            if row.refused.is_some() {
                "refused".to_string()
            } else {
                count(row.runs as u64, "run")
            },
            row.wall_s
        );
    })
    .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&study).map_err(|e| CliError::Failed(e.to_string()))?
        );
    } else {
        print!("{}", dt_study::table(&study));
    }
    Ok(ExitCode::SUCCESS)
}

/// The fishhook test result `rate` rates with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TipUp {
    /// Said by the user (`--tip-up yes`): the vehicle tipped up in an NHTSA fishhook test.
    Yes,
    /// Said by the user (`--tip-up no`): it did not.
    No,
    /// Not said: taken from the scenario's own fishhook runs (only for a fishhook scenario).
    FromScenario,
}

/// What the scenario's fishhook runs showed.
struct FishhookRuns {
    runs: usize,
    /// Runs that lifted a whole side (|LTR| saturated at 1), rolled over or ended undecided.
    lifted: usize,
    /// The first of them: speed, m/s, and amplitude, deg.
    first_lifted: Option<(f64, f64)>,
    ltr_max: f64,
}

/// Whether a value of a further grid axis gives the scenario's own (nominal) vehicle: every word
/// it writes equals the word's nominal value (to 10⁻⁹ relative, the file's decimals).
fn axis_value_is_nominal(axis: &crate::scenario::sweep_spec::SweepAxis, v: f64) -> bool {
    axis.target
        .file_values(v, axis.mode)
        .iter()
        .zip(axis.target.nominals())
        .all(|((_, x), n)| (x - n).abs() <= 1e-9 * n.abs().max(1e-300))
}

/// Runs every cell × sample of a fishhook scenario on the CPU (f64) — of its nominal vehicle: where
/// the grid has further axes, only the cells on the layer of each axis that is the vehicle's own
/// value — and counts the runs in which a whole side lifted: NHTSA's tip-up (both inside wheels at
/// least 2 in off the ground at once) needs a lifted side, so a grid where no side lifts did not
/// tip up. The rating is of one vehicle, the one whose SSF it prints; a layer with another CG
/// height or load is another vehicle.
fn fishhook_runs(scn: &Scenario, path: &Path) -> Result<FishhookRuns, CliError> {
    let plan = Plan::new(scn, scn.samples, scn.seed).map_err(CliError::Input)?;
    plan.validate()
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    for axis in &scn.axes {
        if !axis.values.iter().any(|&v| axis_value_is_nominal(axis, v)) {
            return Err(CliError::Input(format!(
                "{}: its grid axis `{}` has no value that is the vehicle's own ({}), so its \
                 fishhook runs are of other vehicles than the one rated; give the test result \
                 with --tip-up no or --tip-up yes",
                path.display(),
                axis.column,
                axis.target
                    .nominals()
                    .iter()
                    .map(|&n| num(n))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    let nominal: Vec<u64> = (0..plan.runs())
        .filter(|&r| {
            let cell = plan.cell(r / plan.samples);
            scn.axes
                .iter()
                .zip(&cell.axes)
                .all(|(axis, &v)| axis_value_is_nominal(axis, v))
        })
        .collect();
    let (mut batch, _) = plan.batch(0..plan.runs());
    let mut keep = vec![false; batch.jobs.len()];
    for &r in &nominal {
        keep[r as usize] = true;
    }
    let mut flags = keep.into_iter();
    batch.jobs.retain(|_| flags.next().unwrap_or(false));
    let outcomes = Cpu::default()
        .run(&batch)
        .map_err(|e| CliError::Failed(format!("the fishhook runs failed: {e}")))?;
    let bad = outcomes
        .iter()
        .filter(|o| o.status != crate::model::state::status::OK)
        .count();
    if bad > 0 {
        return Err(CliError::Failed(format!(
            "{} of the scenario's {} fishhook runs went non-finite or diverged: no tip-up result, \
             no rating",
            bad,
            outcomes.len()
        )));
    }
    let mut r = FishhookRuns {
        runs: outcomes.len(),
        lifted: 0,
        first_lifted: None,
        ltr_max: 0.0,
    };
    for (&run, o) in nominal.iter().zip(&outcomes) {
        r.ltr_max = r.ltr_max.max(o.ltr_max);
        if o.ltr_max >= crate::rsm::runs::SATURATED_LTR || o.rollover || o.undecided {
            r.lifted += 1;
            if r.first_lifted.is_none() {
                let v = plan.cell(run / plan.samples);
                r.first_lifted = Some((v.speed_mps, v.swa_deg));
            }
        }
    }
    Ok(r)
}

/// `rollsweep rate SCENARIO`: NHTSA's rollover resistance rating of the scenario's vehicle (see
/// [`crate::rating`]): the SSF of its nominal vehicle and the tip-up result (`--tip-up`, else the
/// scenario's own fishhook runs) give the risk of rollover in a single-vehicle crash and the
/// stars. Exit 0 rated; 1 not rated (a tip-up, possible or said: the tip-up model is not
/// available; or an SSF outside the model); 2 bad input (no tip-up result for a scenario that is
/// not a fishhook).
pub fn rate(path: &Path, tip_up: TipUp, json: bool) -> Result<ExitCode, CliError> {
    use crate::model::params::maneuver_kind as mk;
    use crate::rating;
    let scn = load(path)?;
    let p = &scn.template;
    let ssf = p.static_stability_factor();
    let kind = p.maneuver_kind as u32;
    let (tipped, test) = match tip_up {
        TipUp::Yes => (true, "tip-up (as given by --tip-up yes)".to_string()),
        TipUp::No => (false, "no tip-up (as given by --tip-up no)".to_string()),
        TipUp::FromScenario if kind != mk::FISHHOOK => {
            return Err(CliError::Input(format!(
                "{}: its maneuver is not a fishhook, so it gives no result of NHTSA's dynamic \
                 test; give it with --tip-up no (the vehicle did not tip up in a fishhook test) or \
                 --tip-up yes",
                path.display()
            )))
        }
        TipUp::FromScenario => {
            let r = fishhook_runs(&scn, path)?;
            let layer: String = scn
                .axes
                .iter()
                .map(|a| format!(", {} at the vehicle's own value", a.column))
                .collect();
            let grid =
                format!(
                "the scenario's {} fishhook runs of the nominal vehicle ({}-{} m/s × {}-{}°{layer}, \
                 the scenario's grid, not NHTSA's test speeds and amplitudes)",
                r.runs,
                num(scn.speeds_mps.iter().cloned().fold(f64::INFINITY, f64::min)),
                num(scn.speeds_mps.iter().cloned().fold(f64::NEG_INFINITY, f64::max)),
                num(scn.swa_deg.iter().cloned().fold(f64::INFINITY, f64::min)),
                num(scn.swa_deg.iter().cloned().fold(f64::NEG_INFINITY, f64::max)),
            );
            if r.lifted == 0 {
                (
                    false,
                    format!(
                        "no tip-up: no side lifted in any of {grid} (max |LTR| {:.3})",
                        r.ltr_max
                    ),
                )
            } else {
                let (v, a) = r.first_lifted.unwrap_or_default();
                (
                    true,
                    format!(
                        "possible tip-up: a whole side lifted (|LTR| 1, or rolled over or \
                         undecided) in {} of {grid}, first at {} m/s, {}°; NHTSA counts a \
                         tip-up at 2 in (50.8 mm) of simultaneous lift of both inside wheels, a \
                         height the model does not report",
                        r.lifted,
                        num(v),
                        num(a)
                    ),
                )
            }
        }
    };
    let risk = if tipped {
        None
    } else {
        rating::no_tip_up_risk(ssf)
    };
    let stars = risk.map(rating::stars);
    let why_not = if tipped {
        Some(
            "the risk model for vehicles that tip up is not available here: its coefficients \
             (68 FR 59250, Appendix II) were not found in the sources searched, and none are \
             guessed",
        )
    } else if risk.is_none() {
        Some("the SSF is outside the risk model, which is defined for SSF > 0.90")
    } else {
        None
    };
    if json {
        let v = serde_json::json!({
            "scenario": scn.name,
            "vehicle": scn.vehicle_name,
            "ssf": ssf,
            "track_m": 2.0 * p.mean_half_track_m,
            "cg_height_m": p.total_cg_height_m,
            "tip_up": tipped,
            "dynamic_test": test,
            "rated": risk.is_some(),
            "risk": risk,
            "risk_percent": risk.map(|r| 100.0 * r),
            "stars": stars,
            "band": stars.map(rating::band),
            "not_rated_because": why_not,
            "model": if tipped { serde_json::Value::Null } else { rating::FORMULA.into() },
            "source": rating::SOURCE,
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        let mut s = format!(
            "NHTSA rollover resistance rating: {} (vehicle {})\n",
            scn.name, scn.vehicle_name
        );
        let _ = writeln!(
            s,
            "static stability factor SSF = T/(2h) = {:.4} (load-weighted track T = {:.4} m, total \
             CG height h = {:.4} m, nominal vehicle)",
            ssf,
            2.0 * p.mean_half_track_m,
            p.total_cg_height_m
        );
        let _ = writeln!(s, "dynamic test (fishhook): {test}");
        match (risk, stars) {
            (Some(r), Some(n)) => {
                let _ = writeln!(
                    s,
                    "risk of rollover in a single-vehicle crash: {:.1} % ({:.3})",
                    100.0 * r,
                    r
                );
                let _ = writeln!(
                    s,
                    "rating: {} {} ({})",
                    n,
                    if n == 1 { "star" } else { "stars" },
                    rating::band(n)
                );
                let _ = writeln!(s, "model (no tip-up): {}", rating::FORMULA);
            }
            _ => {
                let _ = writeln!(s, "rating: NOT RATED: {}", why_not.unwrap_or_default());
            }
        }
        let _ = writeln!(s, "source: {}", rating::SOURCE);
        print!("{s}");
    }
    Ok(if risk.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
