//! Shards: `--shard I/N` (0-based) runs a deterministic, contiguous block of the run
//! list, so shards can run on different machines and `rollsweep merge` joins them.
//!
//! With `N ≤ cells`, shard I holds the whole cells `[⌊I·C/N⌋, ⌊(I+1)·C/N⌋)` — its `cells.csv` is
//! then complete for its cells. With more shards than cells, shard I holds the runs
//! `[⌊I·R/N⌋, ⌊(I+1)·R/N⌋)` (R = C × samples) and a cell may be split; its `cells.csv` then covers
//! only its own runs of such a cell. Either way `merge` recomputes `cells.csv` from the joined runs.
//!
//! The shard may also come from the environment: `SLURM_ARRAY_TASK_ID` with
//! `SLURM_ARRAY_TASK_COUNT` (an array submitted as `--array=0-(N-1)`), or Kubernetes'
//! `JOB_COMPLETION_INDEX` with the count given as `--shard-count N`. `--shard` wins over both.

use std::ops::Range;

/// One shard of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Where a shard came from, for the message that says so.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShardSource {
    /// The whole sweep.
    Whole,
    /// `--shard`.
    Flag,
    /// `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT`.
    Slurm,
    /// `JOB_COMPLETION_INDEX` and `--shard-count`.
    Kubernetes,
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard: \"{text}\" is not I/N with 0 ≤ I < N (e.g. 0/3)");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        Shard::new(index, count).ok_or_else(bad)
    }

    /// `index/count` if `index < count`.
    pub fn new(index: u64, count: u64) -> Option<Shard> {
        (count >= 1 && index < count).then_some(Shard { index, count })
    }

    /// The shard from `--shard`, else the environment (`env` looks a variable up), else the
    /// whole sweep.
    pub fn resolve(
        flag: Option<&str>,
        shard_count: Option<u64>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<(Shard, ShardSource), String> {
        if let Some(f) = flag {
            return Ok((Shard::parse(f)?, ShardSource::Flag));
        }
        let num = |name: &str| -> Result<Option<u64>, String> {
            match env(name) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v
                    .trim()
                    .parse::<u64>()
                    .map(Some)
                    .map_err(|_| format!("{name}={v} is not a whole number")),
            }
        };
        // A partial environment is an error naming the missing variable, never the whole sweep.
        match (num("SLURM_ARRAY_TASK_ID")?, num("SLURM_ARRAY_TASK_COUNT")?) {
            (Some(id), None) => {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id} is set but SLURM_ARRAY_TASK_COUNT is not: set it (an \
                     array submitted as --array=0-(N-1) has both) or pass --shard {id}/N"
                ))
            }
            (None, Some(count)) => {
                return Err(format!(
                    "SLURM_ARRAY_TASK_COUNT={count} is set but SLURM_ARRAY_TASK_ID is not: set it \
                     or pass --shard I/{count}"
                ))
            }
            _ => {}
        }
        if let (Some(id), Some(count)) =
            (num("SLURM_ARRAY_TASK_ID")?, num("SLURM_ARRAY_TASK_COUNT")?)
        {
            if let Some(min) = num("SLURM_ARRAY_TASK_MIN")? {
                if min != 0 {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_MIN={min}: shards are 0-based; submit the array as \
                         --array=0-{} or pass --shard I/N",
                        count.saturating_sub(1)
                    ));
                }
            }
            return Shard::new(id, count)
                .map(|s| (s, ShardSource::Slurm))
                .ok_or_else(|| {
                    format!(
                        "SLURM_ARRAY_TASK_ID={id} is not a shard of SLURM_ARRAY_TASK_COUNT={count} \
                         (a resubmitted task is an array of one: pass --shard {id}/N)"
                    )
                });
        }
        match (num("JOB_COMPLETION_INDEX")?, shard_count) {
            (Some(i), Some(n)) => Shard::new(i, n)
                .map(|s| (s, ShardSource::Kubernetes))
                .ok_or_else(|| {
                    format!("JOB_COMPLETION_INDEX={i} is not a shard of --shard-count {n}")
                }),
            (None, Some(n)) => Err(format!(
                "--shard-count {n}: needs JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) in the \
                 environment; elsewhere pass --shard I/{n}"
            )),
            (Some(i), None) => Err(format!(
                "JOB_COMPLETION_INDEX={i} is set but --shard-count is not: give the Indexed Job's \
                 completion count as --shard-count N (or pass --shard {i}/N)"
            )),
            _ => Ok((Shard::default(), ShardSource::Whole)),
        }
    }

    /// The runs of this shard, for `cells` cells of `samples` runs.
    pub fn runs(&self, cells: u64, samples: u64) -> Range<u64> {
        let (i, n) = (self.index as u128, self.count as u128);
        if self.count <= cells {
            let c = cells as u128;
            let lo = (i * c / n) as u64;
            let hi = ((i + 1) * c / n) as u64;
            lo * samples..hi * samples
        } else {
            let r = cells as u128 * samples as u128;
            ((i * r / n) as u64)..(((i + 1) * r / n) as u64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_runs_and_keep_cells_whole_when_they_can() {
        for (cells, samples, count) in [(7, 3, 3), (5, 2, 5), (2, 4, 3), (3, 1, 10), (1, 1, 1)] {
            let mut next = 0;
            for index in 0..count {
                let r = Shard { index, count }.runs(cells, samples);
                assert_eq!(r.start, next, "{cells}x{samples} / {count}");
                if count <= cells {
                    assert_eq!(r.start % samples, 0);
                    assert_eq!(r.end % samples, 0);
                }
                next = r.end;
            }
            assert_eq!(next, cells * samples);
        }
    }

    #[test]
    fn parses_flag_and_environment() {
        assert_eq!(Shard::parse("1/3"), Ok(Shard { index: 1, count: 3 }));
        for bad in ["3/3", "1", "a/3", "0/0", "-1/2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Shard::resolve(None, None, slurm),
            Ok((Shard { index: 2, count: 4 }, ShardSource::Slurm))
        );
        assert_eq!(
            Shard::resolve(Some("0/1"), None, slurm).unwrap().1,
            ShardSource::Flag
        );
        let resubmitted = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ]);
        assert!(Shard::resolve(None, None, resubmitted).is_err());
        let k8s = env(&[("JOB_COMPLETION_INDEX", "1")]);
        assert_eq!(
            Shard::resolve(None, Some(3), k8s),
            Ok((Shard { index: 1, count: 3 }, ShardSource::Kubernetes))
        );
        assert!(Shard::resolve(None, None, k8s)
            .unwrap_err()
            .contains("--shard-count"));
        let half = env(&[("SLURM_ARRAY_TASK_ID", "2")]);
        assert!(Shard::resolve(None, None, half)
            .unwrap_err()
            .contains("SLURM_ARRAY_TASK_COUNT is not"));
        let half = env(&[("SLURM_ARRAY_TASK_COUNT", "4")]);
        assert!(Shard::resolve(None, None, half)
            .unwrap_err()
            .contains("SLURM_ARRAY_TASK_ID is not"));
        assert_eq!(
            Shard::resolve(None, None, env(&[])).unwrap().1,
            ShardSource::Whole
        );
        assert!(Shard::resolve(None, Some(3), env(&[])).is_err());
    }
}
