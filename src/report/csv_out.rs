//! The CSV tables: traces, tire curves, roads, and the number formatting that `runs.csv` and
//! `cells.csv` share.

use std::fmt::Write as _;

use crate::model::run::TraceRow;
use crate::model::state::phase;

/// Formats an optional time: empty means "never".
pub fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

/// Shortest round-trip representation of a float (the same bits always give the same text).
pub fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else if x.is_nan() {
        "nan".into()
    } else if x > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

/// The trace table, with per-tire loads `fz_axle{i}_{left,right}_n`: one row
/// per instant (`t_s` = steps × dt with dt's decimals); `ttr_s` the predicted time to rollover
/// (empty while the roll does not grow, `model::run::time_to_rollover`).
pub fn trace_table(rows: &[TraceRow], n_axles: usize) -> String {
    let mut s = String::from(
        "t_s,speed_mps,swa_deg,ay_mps2,yaw_rate_rps,roll_deg,roll_rate_dps,ltr,boundary_margin,phase",
    );
    for i in 0..n_axles {
        let _ = write!(s, ",fz_axle{}_left_n,fz_axle{}_right_n", i + 1, i + 1);
    }
    s.push_str(",ttr_s\n");
    for r in rows {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            num(r.t_s),
            num(r.speed_mps),
            num(r.swa_deg),
            num(r.ay_mps2),
            num(r.yaw_rate_rps),
            num(r.roll_deg),
            num(r.roll_rate_dps),
            num(r.ltr),
            num(r.boundary_margin),
            phase::name(r.phase)
        );
        for f in &r.fz_n {
            let _ = write!(s, ",{}", num(*f));
        }
        let _ = writeln!(s, ",{}", opt(r.ttr_s));
    }
    s
}
