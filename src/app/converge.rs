//! `rollsweep converge`: the time-step convergence study of a scenario
//! (`rollsweep::bench::dt_study`).

use std::path::PathBuf;
use std::process::ExitCode;

use rollsweep::bench::dt_study::{self, DtStudy};
use rollsweep::report::csv_out::num;
use rollsweep::sweep::progress::count;

use super::{load, Error};

#[derive(clap::Args)]
pub struct Args {
    scenario: PathBuf,
    /// Time steps, ms (comma-separated).
    #[arg(
        long = "dt-ms",
        value_delimiter = ',',
        default_value = "0.25,0.5,1,2,4"
    )]
    dt_ms: Vec<f64>,
    /// Runs per grid cell.
    #[arg(long, default_value_t = 1)]
    samples: u64,
    /// JSON instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<ExitCode, Error> {
    let (path, samples) = (&a.scenario, a.samples);
    if let Some(bad) = a
        .dt_ms
        .iter()
        .find(|d| !(d.is_finite() && **d > 0.0 && **d <= 100.0))
    {
        return Err(Error::Input(format!(
            "--dt-ms: {bad} is not a time step in (0, 100] ms"
        )));
    }
    if samples == 0 || samples > 1_000_000 {
        return Err(Error::Input(format!(
            "--samples: {samples} is not a run count in 1..=1000000"
        )));
    }
    let scn = load(path)?;
    let dts: Vec<f64> = a.dt_ms.iter().map(|d| d * 1e-3).collect();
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
    .map_err(Error::in_file(path))?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&study).map_err(|e| Error::Failed(e.to_string()))?
        );
    } else {
        print!("{}", table(&study));
    }
    Ok(ExitCode::SUCCESS)
}

/// A time step in ms, to the ns.
fn ms(dt_s: f64) -> String {
    num((dt_s * 1e3 * 1e6).round() / 1e6)
}

/// The study as the table `converge` prints.
fn table(s: &DtStudy) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} runs per step, CPU f64, shipped dt {} ms",
        s.scenario,
        s.runs,
        ms(s.shipped_dt_s)
    );
    let _ = writeln!(
        out,
        "{:>8}  {:>9}  {:>5}  {:>5}  {:>5}  {:>11}  {:>8}  {:>10}  {:>7}",
        "dt_ms", "max|LTR|", "roll", "undec", "fail", "ΔLTR_%", "Δverdict", "Δt_roll_s", "ok"
    );
    for r in &s.rows {
        if let Some(why) = &r.refused {
            let _ = writeln!(out, "{:>8}  refused: {why}", ms(r.dt_s));
            continue;
        }
        let (dl, dv, dt) = match &r.vs_finer {
            Some(c) => (
                format!("{:.4}", c.ltr_change_pct),
                c.verdict_changes.to_string(),
                c.rollover_time_change_s
                    .map_or("-".to_string(), |t| format!("{t:.4}")),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        let _ = writeln!(
            out,
            "{:>8}  {:>9.5}  {:>5}  {:>5}  {:>5}  {:>11}  {:>8}  {:>10}  {:>7}",
            ms(r.dt_s),
            r.ltr_max,
            r.rollovers,
            r.undecided,
            r.failed,
            dl,
            dv,
            dt,
            if r.qualifies { "yes" } else { "-" }
        );
    }
    for r in &s.rows {
        let Some(c) = &r.vs_finer else { continue };
        for x in &c.changed {
            let axes: String = x.axes.iter().map(|v| format!(", {v}")).collect();
            let _ = writeln!(
                out,
                "  verdict changed at {} ms (vs {} ms): run {} ({} m/s, {}°{axes}): {} → {}",
                ms(r.dt_s),
                ms(c.finer_dt_s),
                x.run,
                x.speed_mps,
                x.swa_deg,
                x.finer,
                x.this
            );
        }
    }
    let _ = writeln!(out, "rule: {}", s.rule);
    match s.recommended_dt_s {
        Some(dt) => {
            let _ = writeln!(out, "recommended dt: {} ms", ms(dt));
        }
        None => {
            let _ = writeln!(out, "recommended dt: none of the steps qualifies");
        }
    }
    out
}
