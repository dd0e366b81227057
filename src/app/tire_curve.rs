//! `rollsweep tire-curve`: a Magic-Formula lateral force curve, `fz_n,slip_angle_deg,fy_n`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use rollsweep::model::tire::{lateral_force_pure, TireCoeffs};
use rollsweep::report::csv_out::num;
use rollsweep::scenario;

use super::{load, Error};

#[derive(clap::Args)]
pub struct Args {
    /// A .tir file or a scenario (its vehicle's tire).
    tire: PathBuf,
    /// Vertical loads, N (comma-separated).
    #[arg(long, value_delimiter = ',', required = true)]
    fz: Vec<f64>,
    #[arg(long, default_value_t = -15.0, allow_hyphen_values = true)]
    from: f64,
    #[arg(long, default_value_t = 15.0, allow_hyphen_values = true)]
    to: f64,
    #[arg(long, default_value_t = 1.0)]
    step: f64,
    /// Road friction scaling μ_road/μ_nominal.
    #[arg(long, default_value_t = 1.0)]
    mu: f64,
}

/// Most points `tire-curve` prints (slip angles × loads).
const MAX_CURVE_POINTS: usize = 1_000_000;

pub fn run(a: Args) -> Result<ExitCode, Error> {
    let Args {
        tire,
        fz,
        from,
        to,
        step,
        mu,
    } = a;
    let name = tire.display().to_string();
    let coeffs: TireCoeffs<f64> = if tire
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tir"))
    {
        let text = rollsweep::fsio::read_text(&tire)
            .map_err(|e| Error::Input(format!("{name}: cannot read: {e}")))?;
        scenario::tir::parse_tir(&text, &name).map_err(|e| Error::Input(e.to_string()))?
    } else {
        load(&tire)?.template.tire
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
        return Err(Error::Input(bad.join("\n")));
    }
    let mut s = String::from("fz_n,slip_angle_deg,fy_n\n");
    let n = ((to - from) / step).floor() as usize;
    for &f in &fz {
        for k in 0..=n {
            let a = from + k as f64 * step;
            let fy = lateral_force_pure(&coeffs, f, a.to_radians(), 0.0, mu);
            let _ = writeln!(s, "{},{},{}", num(f), num(a), num(fy));
        }
    }
    print!("{s}");
    Ok(ExitCode::SUCCESS)
}
