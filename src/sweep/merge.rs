//! Merging shards: joins the output folders of the shards of a sweep into the `runs.csv`,
//! `cells.csv` and `summary.json` one run of the whole sweep writes.
//!
//! Before anything is written it checks that every folder holds a finished shard
//! (`summary.json`), that all come from the same scenario (hash), seed, samples, grid, columns,
//! backend and shard count, that every index `0..N` is given exactly once, and that each shard
//! holds the runs its index says. While joining (streaming, in shard order) it checks that every
//! run (cell × sample) is present exactly once, and it recomputes `cells.csv` from the joined
//! runs. Any problem is a bad-input error naming the folder or shard, and no file is left.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::report::runs_csv::RunRecord;
use crate::sweep::assemble::Assembler;
use crate::sweep::error::{io, MergeProblem, SweepError};
use crate::sweep::execute::write_summary;
use crate::sweep::shard::Shard;
use crate::sweep::summary::{ShardEcho, Summary, Timings};
use crate::sweep::table::RowLayout;

/// The problems found so far, in the order found.
#[derive(Default)]
struct Problems(Vec<MergeProblem>);

impl Problems {
    fn push(&mut self, p: MergeProblem) {
        self.0.push(p);
    }
    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Joins the shards in `dirs` into `out`.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> Result<Summary, SweepError> {
    let t0 = Instant::now();
    if dirs.is_empty() {
        return Err(SweepError::NoShards);
    }
    let mut problems = Problems::default();
    let mut shards: Vec<(PathBuf, Summary)> = Vec::new();
    for d in dirs {
        let p = d.join("summary.json");
        match crate::fsio::read_text(&p) {
            Err(_) if !d.is_dir() => problems.push(MergeProblem::NoFolder(d.clone())),
            Err(e) if !e.is_not_found() => problems.push(MergeProblem::Unreadable {
                path: p.clone(),
                source: e,
            }),
            Err(_) => problems.push(MergeProblem::Unfinished(d.clone())),
            Ok(text) => match serde_json::from_str::<Summary>(&text) {
                Err(source) => problems.push(MergeProblem::NotSummary {
                    path: p.clone(),
                    source,
                }),
                Ok(s) => shards.push((d.clone(), s)),
            },
        }
    }
    let Some((ref_dir, reference)) = shards.first().cloned() else {
        return Err(SweepError::Merge(problems.0));
    };
    let count = reference.shard.count;
    for (d, s) in &shards[1..] {
        let same: [(&str, String, String); 9] = [
            (
                "scenario hash",
                s.scenario.hash.clone(),
                reference.scenario.hash.clone(),
            ),
            ("seed", s.seed.to_string(), reference.seed.to_string()),
            (
                "samples",
                s.samples.to_string(),
                reference.samples.to_string(),
            ),
            ("cells", s.cells.to_string(), reference.cells.to_string()),
            (
                "shard count",
                s.shard.count.to_string(),
                reference.shard.count.to_string(),
            ),
            (
                "columns",
                format!("{:?}", s.columns),
                format!("{:?}", reference.columns),
            ),
            ("backend", s.backend.clone(), reference.backend.clone()),
            (
                "rollsweep version",
                s.rollsweep_version.clone(),
                reference.rollsweep_version.clone(),
            ),
            (
                "grid runs",
                s.grid_runs.to_string(),
                reference.grid_runs.to_string(),
            ),
        ];
        for (what, a, b) in same {
            if a != b {
                problems.push(MergeProblem::Differs {
                    dir: d.clone(),
                    shard: s.shard.shard(),
                    what,
                    value: a,
                    reference_value: b,
                    reference: ref_dir.clone(),
                });
            }
        }
    }
    // Every index exactly once, each with the runs its index says.
    let mut by_index: Vec<Vec<&PathBuf>> = vec![Vec::new(); count as usize];
    for (d, s) in &shards {
        if s.shard.count != count {
            continue;
        }
        let want = s.shard.shard().runs(s.cells, s.samples);
        if s.shard.runs != [want.start, want.end] {
            problems.push(MergeProblem::WrongRuns {
                dir: d.to_path_buf(),
                shard: s.shard.shard(),
                want,
                says: s.shard.runs,
            });
        }
        if let Some(v) = by_index.get_mut(s.shard.index as usize) {
            v.push(d);
        }
    }
    for (i, v) in by_index.iter().enumerate() {
        match v.len() {
            0 => problems.push(MergeProblem::Missing(Shard {
                index: i as u64,
                count,
            })),
            1 => {}
            _ => problems.push(MergeProblem::Repeated {
                shard: Shard {
                    index: i as u64,
                    count,
                },
                dirs: v.iter().map(|d| d.to_path_buf()).collect(),
            }),
        }
    }
    let out_c = out.canonicalize().ok();
    for (d, _) in &shards {
        if out_c.is_some() && d.canonicalize().ok() == out_c {
            problems.push(MergeProblem::OutIsShard(out.to_path_buf()));
        }
    }
    if !problems.is_empty() {
        return Err(SweepError::Merge(problems.0));
    }

    // Join, streaming, in shard order.
    shards.sort_by_key(|(_, s)| s.shard.index);
    let created = crate::fsio::prepare_output_folder(out, &crate::sweep::execute::OUTPUT_FILES)
        .map_err(|source| SweepError::Output {
            dir: out.to_path_buf(),
            source,
        })?;
    let result = join(out, &shards, &reference);
    match result {
        Ok(counts) => {
            let sum = |f: &dyn Fn(&Summary) -> f64| shards.iter().map(|(_, s)| f(s)).sum::<f64>();
            let integrate = sum(&|s| s.timings_s.integrate);
            let steps: u64 = shards.iter().map(|(_, s)| s.vehicle_steps).sum();
            let mut devices: Vec<String> = Vec::new();
            for (_, s) in &shards {
                if !devices.contains(&s.device) {
                    devices.push(s.device.clone());
                }
            }
            let summary = Summary {
                device: devices.join(" | "),
                runs: reference.grid_runs,
                shard: ShardEcho {
                    index: 0,
                    count: 1,
                    runs: [0, reference.grid_runs],
                },
                rollovers: counts.rollovers,
                undecided_runs: counts.undecided,
                non_finite_runs: counts.non_finite,
                chunks: shards.iter().map(|(_, s)| s.chunks).sum(),
                resumed_chunks: shards.iter().map(|(_, s)| s.resumed_chunks).sum(),
                timings_s: Timings {
                    setup: sum(&|s| s.timings_s.setup),
                    integrate,
                    write: t0.elapsed().as_secs_f64(),
                    total: sum(&|s| s.timings_s.total) + t0.elapsed().as_secs_f64(),
                },
                vehicle_steps: steps,
                vehicle_steps_per_s: if integrate > 0.0 {
                    steps as f64 / integrate
                } else {
                    0.0
                },
                peak_rss_bytes: None,
                merged_from: shards
                    .iter()
                    .map(|(d, _)| d.display().to_string())
                    .collect(),
                ..reference.clone()
            };
            write_summary(out, &summary)?;
            Ok(summary)
        }
        Err(e) => {
            if created {
                let _ = std::fs::remove_dir(out);
            }
            Err(e)
        }
    }
}

fn join(
    out: &Path,
    shards: &[(PathBuf, Summary)],
    reference: &Summary,
) -> Result<crate::sweep::assemble::Counts, SweepError> {
    let mut extra = reference.columns.axes.clone();
    extra.extend(reference.columns.sampled.iter().cloned());
    let header = RunRecord::header(&extra);
    let layout = RowLayout {
        n_axes: reference.columns.axes.len(),
        n_extra: extra.len(),
    };
    let mut asm = Assembler::new(
        out,
        &header,
        &reference.columns.axes,
        layout,
        reference.samples,
        0,
        reference.grid_runs,
    )?;
    for (d, s) in shards {
        if asm.next_run() != s.shard.runs[0] {
            return Err(SweepError::ShardGap {
                dir: d.clone(),
                shard: s.shard.shard(),
                starts: s.shard.runs[0],
                before: asm.next_run(),
            });
        }
        asm.push_file(&d.join("runs.csv"), Some(&header))
            .map_err(|e| match e {
                e @ (SweepError::Unreadable { .. } | SweepError::Header { .. }) => {
                    SweepError::InShard {
                        shard: s.shard.shard(),
                        source: Box::new(e),
                    }
                }
                SweepError::Table { name, line, source } => SweepError::Table {
                    name: format!("shard {}/{}: {name}", s.shard.index, s.shard.count),
                    line,
                    source,
                },
                other => other,
            })?;
        if asm.next_run() != s.shard.runs[1] {
            return Err(SweepError::ShardEnd {
                dir: d.clone(),
                shard: s.shard.shard(),
                should: s.shard.runs[1],
                ends: asm.next_run(),
            });
        }
    }
    let (runs, cells, counts) = asm.finish().map_err(SweepError::Assemble)?;
    let rp = out.join("runs.csv");
    runs.commit().map_err(|e| io(&rp, e))?;
    let cp = out.join("cells.csv");
    cells.commit().map_err(|e| io(&cp, e))?;
    Ok(counts)
}
