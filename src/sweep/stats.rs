//! Per-cell statistics of a sweep: rollover probability with its Wilson 95 % interval,
//! lift-off probability, mean and 95th percentile of max |LTR|, mean max roll. Non-finite runs are
//! counted apart and left out of every probability and mean. Undecided runs (neither rolled nor
//! settled by the end of their continuation, `model::run`) are counted apart too and left out of
//! the rollover probability and its interval (neither rollovers nor safe runs); their LTR, roll
//! and lift-off still count.
//!
//! Distinct observations: runs of a cell whose `runs.csv` rows are equal in every column but
//! `cell` and `sample` (a scenario with nothing random repeats the same run for every sample) are
//! one observation. `distinct_runs` counts them, and the Wilson interval is computed on the
//! distinct decided runs (rollovers among them over their number), so identical samples do not
//! narrow it; `p_rollover` stays rollovers/decided runs (the same value when the samples are
//! identical).

use crate::model::run::Outcome;

/// z of the two-sided 95 % normal interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval for `k` successes in `n` trials at normal quantile `z`.
pub fn wilson(k: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n_f = n as f64;
    let p = k as f64 / n_f;
    let z2 = z * z;
    let den = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / den;
    let half = z * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt() / den;
    // At k = 0 (k = n) the lower (upper) end is exactly 0 (1); rounding would leave ~1e-17.
    let lo = if k == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// Statistics of one cell.
#[derive(Clone, Debug, PartialEq)]
pub struct CellStats {
    pub runs: u64,
    /// Distinct finite runs (identical rows but for cell and sample counted once).
    pub distinct_runs: u64,
    pub non_finite: u64,
    pub rollovers: u64,
    /// Finite runs without a verdict (left out of `p_rollover`, `p_low`, `p_high`).
    pub undecided: u64,
    pub p_rollover: f64,
    pub p_low: f64,
    pub p_high: f64,
    pub p_lift_off: f64,
    pub ltr_mean: f64,
    pub ltr_p95: f64,
    pub roll_mean_deg: f64,
}

/// Linear-interpolated quantile (type 7, as R and numpy default) of sorted data.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Aggregates the outcomes of one cell (a fold of [`CellAcc`]).
pub fn cell_stats(outcomes: &[Outcome]) -> CellStats {
    let mut acc = CellAcc::default();
    for o in outcomes {
        acc.push_outcome(o);
    }
    acc.finish()
}

/// What the statistics of a cell need from one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary {
    /// Whether the run stayed finite (`status` ok).
    pub ok: bool,
    /// Whether it rolled over.
    pub rollover: bool,
    /// Whether it is undecided (no verdict).
    pub undecided: bool,
    /// Whether a wheel lifted off.
    pub lift_off: bool,
    /// Max |LTR|.
    pub ltr_max: f64,
    /// Max |roll|, deg.
    pub roll_max_deg: f64,
}

impl RunSummary {
    /// The summary of an outcome.
    pub fn of(o: &Outcome) -> Self {
        RunSummary {
            ok: o.status == 0,
            rollover: o.rollover,
            undecided: o.undecided,
            lift_off: o.lift_off_s.is_some(),
            ltr_max: o.ltr_max,
            roll_max_deg: o.roll_max_deg,
        }
    }
}

/// Streaming accumulator of one cell's statistics: counts, the running sum of max roll and the
/// cell's max |LTR| values (8 bytes per run, kept while the cell is open, for the exact `ltr_p95`;
/// runs of a cell are contiguous in a sweep, so one open cell at a time suffices). Feeding the
/// runs in run order gives bit-identical statistics whatever the chunking.
#[derive(Clone, Debug, Default)]
pub struct CellAcc {
    runs: u64,
    ok: u64,
    rollovers: u64,
    undecided: u64,
    lifts: u64,
    roll_sum: f64,
    ltr: Vec<f64>,
    /// (row hash, rolled, undecided) of the finite runs whose row was noted.
    rows: Vec<(u64, bool, bool)>,
    /// Whether the run added last is undecided (for [`CellAcc::note_row`]).
    last_undecided: bool,
}

impl CellAcc {
    /// Adds an outcome.
    pub fn push_outcome(&mut self, o: &Outcome) {
        self.push(&RunSummary::of(o));
    }

    /// Adds a run.
    pub fn push(&mut self, r: &RunSummary) {
        self.runs += 1;
        if !r.ok {
            return;
        }
        self.ok += 1;
        self.rollovers += u64::from(r.rollover);
        self.undecided += u64::from(r.undecided && !r.rollover);
        self.last_undecided = r.undecided && !r.rollover;
        self.lifts += u64::from(r.lift_off);
        self.roll_sum += r.roll_max_deg;
        self.ltr.push(r.ltr_max);
    }

    /// Notes the `runs.csv` row of the finite run just added, without its `cell` and `sample`
    /// columns, for the count of distinct runs. A cell whose rows are not noted counts every
    /// finite run as distinct.
    pub fn note_row(&mut self, row_tail: &str, rollover: bool) {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        row_tail.hash(&mut h);
        self.rows.push((h.finish(), rollover, self.last_undecided));
    }

    /// Runs added since the last [`CellAcc::finish`].
    pub fn len(&self) -> u64 {
        self.runs
    }

    /// Whether no run was added since the last [`CellAcc::finish`].
    pub fn is_empty(&self) -> bool {
        self.runs == 0
    }

    /// The statistics of the runs added, and a reset (the LTR buffer keeps its capacity).
    pub fn finish(&mut self) -> CellStats {
        self.ltr.sort_by(|a, b| a.total_cmp(b));
        let n = self.ok;
        let nf = n as f64;
        let decided = n - self.undecided;
        let (distinct, distinct_decided, distinct_rolled) = if self.rows.is_empty() {
            (n, decided, self.rollovers)
        } else {
            self.rows.sort_unstable();
            self.rows.dedup();
            let d = self.rows.len() as u64;
            let dd = self.rows.iter().filter(|r| !r.2).count() as u64;
            (d, dd, self.rows.iter().filter(|r| r.1).count() as u64)
        };
        let (p_low, p_high) = wilson(distinct_rolled, distinct_decided, Z95);
        let ltr_sum = self.ltr.iter().fold(0.0, |s, x| s + x);
        let st = CellStats {
            runs: n,
            distinct_runs: distinct,
            non_finite: self.runs - n,
            rollovers: self.rollovers,
            undecided: self.undecided,
            p_rollover: if decided > 0 {
                self.rollovers as f64 / decided as f64
            } else {
                f64::NAN
            },
            p_low,
            p_high,
            p_lift_off: if n > 0 {
                self.lifts as f64 / nf
            } else {
                f64::NAN
            },
            ltr_mean: if n > 0 { ltr_sum / nf } else { f64::NAN },
            ltr_p95: quantile_sorted(&self.ltr, 0.95),
            roll_mean_deg: if n > 0 { self.roll_sum / nf } else { f64::NAN },
        };
        self.runs = 0;
        self.ok = 0;
        self.rollovers = 0;
        self.undecided = 0;
        self.lifts = 0;
        self.roll_sum = 0.0;
        self.ltr.clear();
        self.rows.clear();
        st
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_its_formula_on_known_counts() {
        // Values from the closed form (Wilson 1927), computed independently:
        // k = 0, n = 10: (0, 0.27753); k = 5, n = 10: (0.23659, 0.76341); k = 10, n = 10: (0.72247, 1).
        let cases = [
            (0, 10, 0.0, 0.277_532),
            (5, 10, 0.236_593, 0.763_407),
            (10, 10, 0.722_468, 1.0),
            (1, 100, 0.001_767, 0.054_486),
        ];
        for (k, n, lo, hi) in cases {
            let (a, b) = wilson(k, n, Z95);
            assert!(
                (a - lo).abs() < 1e-5 && (b - hi).abs() < 1e-5,
                "{k}/{n}: {a} {b}"
            );
        }
    }

    #[test]
    fn wilson_equals_the_closed_form_on_known_counts() {
        // (p̂ + z²/2n ± z·sqrt(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n), written out independently.
        for (k, n) in [
            (0u64, 1u64),
            (1, 1),
            (3, 7),
            (17, 40),
            (250, 1000),
            (999, 1000),
        ] {
            let (nf, p, z) = (n as f64, k as f64 / n as f64, Z95);
            let c = (p + z * z / (2.0 * nf)) / (1.0 + z * z / nf);
            let h = z / (1.0 + z * z / nf) * (p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt();
            let (lo, hi) = wilson(k, n, Z95);
            assert!((lo - (c - h).max(0.0)).abs() < 1e-15, "{k}/{n}");
            assert!((hi - (c + h).min(1.0)).abs() < 1e-15, "{k}/{n}");
            assert!(lo <= p && p <= hi);
        }
        assert_eq!(wilson(0, 0, Z95), (0.0, 1.0));
    }

    #[test]
    fn accumulator_leaves_non_finite_runs_out() {
        let run = |ok, rollover, ltr| RunSummary {
            ok,
            rollover,
            undecided: false,
            lift_off: rollover,
            ltr_max: ltr,
            roll_max_deg: 2.0 * ltr,
        };
        let mut acc = CellAcc::default();
        for r in [
            run(true, true, 1.0),
            run(false, true, f64::NAN),
            run(true, false, 0.5),
        ] {
            acc.push(&r);
        }
        let st = acc.finish();
        assert_eq!((st.runs, st.non_finite, st.rollovers), (2, 1, 1));
        assert_eq!(st.p_rollover, 0.5);
        assert_eq!(st.ltr_mean, 0.75);
        assert_eq!(st.roll_mean_deg, 1.5);
        assert!(acc.is_empty(), "finish resets");
    }

    #[test]
    fn identical_runs_are_one_observation_in_the_interval() {
        let run = RunSummary {
            ok: true,
            rollover: true,
            undecided: false,
            lift_off: true,
            ltr_max: 1.0,
            roll_max_deg: 80.0,
        };
        let mut acc = CellAcc::default();
        for _ in 0..4 {
            acc.push(&run);
            acc.note_row("10,630,1,80,...", true);
        }
        let st = acc.finish();
        assert_eq!((st.runs, st.distinct_runs, st.rollovers), (4, 1, 4));
        assert_eq!(st.p_rollover, 1.0);
        // One observation: Wilson's interval for 1 of 1, not 4 of 4.
        assert_eq!((st.p_low, st.p_high), wilson(1, 1, Z95));
        assert!(st.p_low < wilson(4, 4, Z95).0);
    }

    #[test]
    fn quantile_is_type_7() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile_sorted(&v, 0.5), 3.0);
        assert!((quantile_sorted(&v, 0.95) - 4.8).abs() < 1e-12);
    }
}
