//! `rollsweep converge`: the time step from evidence.
//!
//! Every run of a scenario's sweep (one sample per cell by default, the scenario's seed and
//! roads) is integrated on the CPU in f64 — the reference path — at each time step of a list
//! (default 0.25, 0.5, 1, 2, 4 ms), with the continuation of unfinished runs as `run` does it.
//! Each step is compared with the next finer one of the list (normally its half):
//!
//! - **|LTR| change**: per run, |Δ max|LTR|| as a percentage of that run's max |LTR| at the finer
//!   step; the worst run is reported.
//! - **verdict changes**: runs whose verdict (rolled — with its quarter turns when the rollover
//!   is followed —, not rolled, undecided, non-finite or diverged) differs between the two steps.
//! - **rollover time change**: the largest |Δ rollover time| over the runs that rolled at both.
//!
//! A step **qualifies** when its |LTR| change is below [`LTR_CHANGE_LIMIT_PCT`] and no verdict
//! changed, and every finer step of the list (but the finest, which has nothing to be compared
//! with) qualifies too; the recommended step is the largest that qualifies. A step the scenario
//! checks refuse (a body or curb contact too stiff for it, `scenario::stiffness`) is reported as
//! refused and does not qualify, nor does anything coarser.

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::model::contact::RoadView;
use crate::model::run::{run_one, Outcome};
use crate::model::state::status;
use crate::scenario::Scenario;
use crate::sweep::plan::{Plan, PlanError, RunRuleError};

/// Why a time-step study could not run.
#[derive(Debug, thiserror::Error)]
pub enum DtStudyError {
    /// The scenario does not load.
    #[error(transparent)]
    Load(#[from] crate::scenario::ScenarioError),
    /// Its sweep cannot be planned.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// Its runs break a per-run rule.
    #[error(transparent)]
    Rules(#[from] RunRuleError),
}

/// The largest |LTR| change of a qualifying step, % of the run's max |LTR| at half the step.
pub const LTR_CHANGE_LIMIT_PCT: f64 = 0.5;

/// The default list of time steps, s.
pub const DEFAULT_DTS_S: [f64; 5] = [0.00025, 0.0005, 0.001, 0.002, 0.004];

/// A run's verdict, as the sweep counts it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    /// Rolled over, with the quarter turns reached when the rollover is followed.
    Rolled(Option<u32>),
    NotRolled,
    Undecided,
    Failed,
}

fn verdict(o: &Outcome) -> Verdict {
    if o.status != status::OK {
        Verdict::Failed
    } else if o.rollover {
        Verdict::Rolled(o.quarter_turns)
    } else if o.undecided {
        Verdict::Undecided
    } else {
        Verdict::NotRolled
    }
}

/// One step's comparison with the next finer one.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Change {
    /// The finer step it is compared with, s.
    pub finer_dt_s: f64,
    /// Worst per-run |Δ max|LTR|| as % of the run's max |LTR| at the finer step.
    pub ltr_change_pct: f64,
    /// Runs whose verdict differs.
    pub verdict_changes: usize,
    /// Largest |Δ rollover time| over runs rolled at both steps, s (`None`: no such run).
    pub rollover_time_change_s: Option<f64>,
    /// The runs whose verdict changed (up to [`CHANGED_LISTED`] of them), with their cells.
    pub changed: Vec<ChangedRun>,
}

/// Most changed runs listed per comparison.
pub const CHANGED_LISTED: usize = 10;

/// A run whose verdict differs between two steps.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ChangedRun {
    /// Run index (cell · samples + sample).
    pub run: usize,
    /// The cell's speed, m/s.
    pub speed_mps: f64,
    /// The cell's steering-wheel amplitude, deg.
    pub swa_deg: f64,
    /// The cell's further axes, in file order.
    pub axes: Vec<f64>,
    /// The verdict at the finer step.
    pub finer: String,
    /// The verdict at this step.
    pub this: String,
}

fn verdict_text(o: &Outcome) -> String {
    match verdict(o) {
        Verdict::Rolled(q) => match (o.rollover_s, q) {
            (Some(t), Some(q)) => format!("rolled at {t} s, {q} quarter turns"),
            (Some(t), None) => format!("rolled at {t} s"),
            _ => "rolled".into(),
        },
        Verdict::NotRolled => "not rolled".into(),
        Verdict::Undecided => "undecided".into(),
        Verdict::Failed => "non-finite or diverged".into(),
    }
}

/// One time step of the study.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct DtRow {
    /// The time step, s.
    pub dt_s: f64,
    /// Why the scenario's checks refuse this step (then nothing ran).
    pub refused: Option<String>,
    /// Runs integrated.
    pub runs: usize,
    /// Largest max |LTR| over the runs.
    pub ltr_max: f64,
    /// Runs that rolled over.
    pub rollovers: usize,
    /// Runs still undecided at the end of their continuation.
    pub undecided: usize,
    /// Runs that went non-finite or diverged.
    pub failed: usize,
    /// Against the next finer step (`None` for the finest, or next to a refused one).
    pub vs_finer: Option<Change>,
    /// Whether this step qualifies (module header).
    pub qualifies: bool,
    /// Wall-clock seconds of this step's runs.
    pub wall_s: f64,
}

/// The whole study.
#[derive(Clone, Debug, Serialize)]
pub struct DtStudy {
    /// Scenario name.
    pub scenario: String,
    /// The step the scenario file sets, s.
    pub shipped_dt_s: f64,
    /// Runs per step.
    pub runs: usize,
    /// The rule a step must meet.
    pub rule: String,
    /// Per step, finest first.
    pub rows: Vec<DtRow>,
    /// The largest qualifying step, s (`None`: none qualifies).
    pub recommended_dt_s: Option<f64>,
}

fn compare(
    coarse: &[Outcome],
    fine: &[Outcome],
    finer_dt_s: f64,
    cell_of: impl Fn(usize) -> (f64, f64, Vec<f64>),
) -> Change {
    let mut ltr_change_pct: f64 = 0.0;
    let mut verdict_changes = 0;
    let mut rollover_time_change_s: Option<f64> = None;
    let mut changed = Vec::new();
    for (run, (c, f)) in coarse.iter().zip(fine).enumerate() {
        if verdict(c) != verdict(f) {
            verdict_changes += 1;
            if changed.len() < CHANGED_LISTED {
                let (speed_mps, swa_deg, axes) = cell_of(run);
                changed.push(ChangedRun {
                    run,
                    speed_mps,
                    swa_deg,
                    axes,
                    finer: verdict_text(f),
                    this: verdict_text(c),
                });
            }
        }
        if f.ltr_max > 0.0 {
            let d = 100.0 * (c.ltr_max - f.ltr_max).abs() / f.ltr_max;
            ltr_change_pct = ltr_change_pct.max(if d.is_finite() { d } else { f64::INFINITY });
        }
        if let (Some(a), Some(b)) = (c.rollover_s, f.rollover_s) {
            let d = (a - b).abs();
            rollover_time_change_s = Some(rollover_time_change_s.map_or(d, |m| m.max(d)));
        }
    }
    Change {
        finer_dt_s,
        ltr_change_pct,
        verdict_changes,
        rollover_time_change_s,
        changed,
    }
}

/// Marks the qualifying rows (finest first in `rows`) and returns the largest qualifying step.
fn qualify(rows: &mut [DtRow]) -> Option<f64> {
    let mut chain_ok = true;
    let mut best = None;
    for (k, row) in rows.iter_mut().enumerate() {
        if k == 0 {
            // The finest step: nothing to compare with; it neither qualifies nor breaks the chain,
            // unless it could not run at all.
            chain_ok = row.refused.is_none();
            continue;
        }
        let ok = chain_ok
            && row.refused.is_none()
            && row
                .vs_finer
                .as_ref()
                .is_some_and(|c| c.ltr_change_pct < LTR_CHANGE_LIMIT_PCT && c.verdict_changes == 0);
        row.qualifies = ok;
        chain_ok = ok;
        if ok {
            best = Some(row.dt_s);
        }
    }
    best
}

/// Runs the study of `scn` (`samples` runs per cell, the scenario's seed) at each of `dts_s`.
/// `progress` is told about each step as it finishes.
pub fn study(
    scn: &Scenario,
    samples: u64,
    dts_s: &[f64],
    mut progress: impl FnMut(&DtRow),
) -> Result<DtStudy, DtStudyError> {
    let plan = Plan::new(scn, samples, scn.seed)?;
    plan.validate()?;
    let n = plan.runs();
    // Parameters and roads once (the sweep's own batch); only the step changes between passes.
    let (batch, _) = plan.batch(0..n);
    let mut dts: Vec<f64> = dts_s.to_vec();
    dts.sort_by(|a, b| a.total_cmp(b));
    dts.dedup();
    let mut rows: Vec<DtRow> = Vec::with_capacity(dts.len());
    let mut previous: Option<Vec<Outcome>> = None;
    for &dt in &dts {
        let t0 = Instant::now();
        let refused = batch.jobs.iter().find_map(|job| {
            let mut q = job.params;
            q.dt_s = dt;
            crate::scenario::stiffness::contact_violations(&q)
                .first()
                .map(|(field, why)| format!("{field}: {why}"))
        });
        let outcomes: Option<Vec<Outcome>> = refused.is_none().then(|| {
            batch
                .jobs
                .par_iter()
                .map(|job| {
                    let mut q = job.params;
                    q.dt_s = dt;
                    let view = match job.road.map(|k| &batch.roads[k]) {
                        Some(r) => RoadView {
                            left: &r.left,
                            right: &r.right,
                            dx: r.dx_m,
                        },
                        None => RoadView::flat(),
                    };
                    run_one(&q, &view)
                })
                .collect()
        });
        let vs_finer = match (&outcomes, &previous, rows.last()) {
            (Some(o), Some(prev), Some(last)) => Some(compare(o, prev, last.dt_s, |r| {
                let cv = plan.cell(r as u64 / samples);
                (cv.speed_mps, cv.swa_deg, cv.axes)
            })),
            _ => None,
        };
        let row = match &outcomes {
            Some(o) => DtRow {
                dt_s: dt,
                refused: None,
                runs: o.len(),
                ltr_max: o.iter().map(|x| x.ltr_max).fold(0.0, f64::max),
                rollovers: o
                    .iter()
                    .filter(|x| matches!(verdict(x), Verdict::Rolled(_)))
                    .count(),
                undecided: o
                    .iter()
                    .filter(|x| verdict(x) == Verdict::Undecided)
                    .count(),
                failed: o.iter().filter(|x| verdict(x) == Verdict::Failed).count(),
                vs_finer,
                qualifies: false,
                wall_s: t0.elapsed().as_secs_f64(),
            },
            None => DtRow {
                dt_s: dt,
                refused,
                runs: 0,
                ltr_max: f64::NAN,
                rollovers: 0,
                undecided: 0,
                failed: 0,
                vs_finer: None,
                qualifies: false,
                wall_s: t0.elapsed().as_secs_f64(),
            },
        };
        progress(&row);
        rows.push(row);
        previous = outcomes;
    }
    let recommended_dt_s = qualify(&mut rows);
    Ok(DtStudy {
        scenario: scn.name.clone(),
        shipped_dt_s: scn.template.dt_s,
        runs: n as usize,
        rule: format!(
            "the largest step whose change against the next finer one is below {LTR_CHANGE_LIMIT_PCT} % \
             of max |LTR| (worst run) with no verdict changed, and every finer step likewise"
        ),
        rows,
        recommended_dt_s,
    })
}

/// Loads `path` and runs [`study`], for the command line.
pub fn study_file(
    path: &Path,
    samples: u64,
    dts_s: &[f64],
    progress: impl FnMut(&DtRow),
) -> Result<DtStudy, DtStudyError> {
    let scn = crate::scenario::load(path)?;
    study(&scn, samples, dts_s, progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(dt_s: f64, ltr: Option<f64>, verdicts: usize) -> DtRow {
        DtRow {
            dt_s,
            refused: None,
            runs: 1,
            ltr_max: 1.0,
            rollovers: 0,
            undecided: 0,
            failed: 0,
            vs_finer: ltr.map(|l| Change {
                finer_dt_s: dt_s / 2.0,
                ltr_change_pct: l,
                verdict_changes: verdicts,
                rollover_time_change_s: None,
                changed: Vec::new(),
            }),
            qualifies: false,
            wall_s: 0.0,
        }
    }

    #[test]
    fn the_recommended_step_is_the_largest_of_an_unbroken_chain() {
        let mut rows = vec![
            row(0.00025, None, 0),
            row(0.0005, Some(0.1), 0),
            row(0.001, Some(0.4), 0),
            row(0.002, Some(0.6), 0),
            row(0.004, Some(0.2), 0),
        ];
        assert_eq!(qualify(&mut rows), Some(0.001));
        let q: Vec<bool> = rows.iter().map(|r| r.qualifies).collect();
        assert_eq!(q, [false, true, true, false, false]);
    }

    #[test]
    fn a_verdict_change_or_a_refused_step_breaks_the_chain() {
        let mut rows = vec![
            row(0.0005, None, 0),
            row(0.001, Some(0.01), 1),
            row(0.002, Some(0.01), 0),
        ];
        assert_eq!(qualify(&mut rows), None);
        let mut rows = vec![row(0.0005, None, 0), row(0.001, Some(0.01), 0), {
            let mut r = row(0.002, None, 0);
            r.refused = Some("body contact too stiff".into());
            r
        }];
        assert_eq!(qualify(&mut rows), Some(0.001));
    }
}
