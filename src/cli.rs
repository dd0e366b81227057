//! The commands behind the `rollsweep` binary (SPEC §6), as library functions so tests can drive
//! them. Each returns the process exit code, or a [`CliError`] that knows its own.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::backend::cpu::Cpu;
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
use crate::sweep::grid;
use crate::sweep::plan::Plan;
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

fn io_err(what: &Path, e: std::io::Error) -> CliError {
    CliError::Failed(format!("{}: {e}", what.display()))
}

/// `--backend` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendChoice {
    Auto,
    Gpu,
    Cpu,
}

fn load(path: &Path) -> Result<Scenario, CliError> {
    scenario::load(path).map_err(|e| CliError::Input(e.to_string()))
}

/// The backend a choice resolves to, with the message saying which it took.
fn pick_backend(choice: BackendChoice) -> Result<(Box<dyn Backend + Sync>, String), CliError> {
    match choice {
        BackendChoice::Cpu => Ok((Box::new(Cpu::default()), "backend: cpu".into())),
        BackendChoice::Auto => Ok((
            Box::new(Cpu::default()),
            "backend: auto → cpu (this build has no GPU path yet)".into(),
        )),
        BackendChoice::Gpu => Err(CliError::Input(
            "--backend gpu: this build has no GPU path yet; use --backend cpu".into(),
        )),
    }
}

/// `rollsweep check SCENARIO`.
pub fn check(path: &Path) -> Result<ExitCode, CliError> {
    let scn = load(path)?;
    print!("{}", scn.resolved_toml());
    Ok(ExitCode::SUCCESS)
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
    plan.validate()
        .map_err(|e| CliError::Input(format!("{}: {e}", o.scenario.display())))?;
    if o.chunk_runs == Some(0) {
        return Err(CliError::Input("--chunk-runs: must be at least 1".into()));
    }
    let stop_after_chunks = match std::env::var(STOP_AFTER_CHUNKS_ENV) {
        Err(_) => None,
        Ok(v) => Some(v.trim().parse::<u64>().map_err(|_| {
            CliError::Input(format!("{STOP_AFTER_CHUNKS_ENV}={v}: not a whole number"))
        })?),
    };
    let (backend, msg) = pick_backend(o.backend)?;
    if !o.quiet {
        eprintln!("rollsweep: {msg} ({})", backend.device());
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
    std::fs::create_dir_all(&o.out).map_err(|e| io_err(&o.out, e))?;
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
    let summary = match execute::execute(&plan, backend.as_ref(), &opts) {
        Ok(s) => s,
        Err(SweepError::Interrupted(m)) => {
            eprintln!("rollsweep: {m}");
            return Ok(ExitCode::from(130));
        }
        Err(e) => return Err(sweep_err(e)),
    };
    if !o.quiet {
        eprintln!(
            "rollsweep: {} runs, {} rollovers, {:.2} s integrating, {:.3e} vehicle-steps/s → {}",
            summary.runs,
            summary.rollovers,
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
            "rollsweep: {non_finite} runs went non-finite (status non_finite in runs.csv; counted \
             in cells.csv's non_finite and left out of its probabilities)"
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
            "rollsweep: merged {} shards: {} runs, {} cells, {} rollovers → {}",
            dirs.len(),
            summary.runs,
            summary.cells,
            summary.rollovers,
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
    let scn = load(path)?;
    if backend == BackendChoice::Gpu {
        return Err(CliError::Input(
            "--backend gpu: this build has no GPU path yet; use --backend cpu".into(),
        ));
    }
    let (p, profile) = trace_run(&scn, speed, swa, sample as u64);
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
    let (rows, outcome) = run_trace(&p, &road, every);
    let text = csv_out::trace_table(&rows, p.axle_count());
    emit(out, &text)?;
    if let Some(f) = plot {
        crate::report::plot::write_trace_svg(f, &rows, &outcome, &scn.name, speed, swa)
            .map_err(|e| CliError::Failed(format!("{}: {e}", f.display())))?;
    }
    eprintln!("rollsweep: {}", describe(&outcome));
    Ok(ExitCode::SUCCESS)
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
            let road = run.road.map(|spec| {
                generate(
                    &spec,
                    grid::road_seed(scn.seed, c as usize, sample as usize),
                )
            });
            return (run.params, road);
        }
    }
    let road = scn
        .road
        .as_ref()
        .map(|spec| generate(spec, grid::road_seed(scn.seed, usize::MAX, sample as usize)));
    (scn.params_for(speed, swa), road)
}

/// One-line account of an outcome.
pub fn describe(o: &Outcome) -> String {
    let mut s = format!(
        "max |LTR| {:.3}, max roll {:.1}°, max |a_y| {:.2} m/s²",
        o.ltr_max, o.roll_max_deg, o.ay_max_mps2
    );
    if let Some(t) = o.lift_off_s {
        let _ = write!(s, ", lift-off at {t:.3} s");
    }
    match o.rollover_s {
        Some(t) => {
            let _ = write!(s, ", ROLLOVER at {t:.3} s");
        }
        None => s.push_str(", no rollover"),
    }
    if let Some(b) = o.boundary_s {
        let _ = write!(s, ", stability boundary crossed at {b:.3} s");
    }
    if let Some(w) = o.warning_lead_s() {
        let _ = write!(s, " (warning lead {w:.3} s)");
    }
    if let Some(q) = o.quarter_turns {
        let _ = write!(s, ", {q} quarter turns");
    }
    if let Some(t) = o.non_finite_s {
        let _ = write!(s, ", NON-FINITE at {t:.3} s");
    }
    s
}

fn emit(out: Option<&Path>, text: &str) -> Result<(), CliError> {
    match out {
        Some(path) => write_atomic(path, text.as_bytes()).map_err(|e| io_err(path, e)),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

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
        let text = std::fs::read_to_string(tire)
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
