//! `rollsweep merge --out DIR SHARD_DIR…`: joins shard outputs into the files one run writes.

use std::path::PathBuf;
use std::process::ExitCode;

use rollsweep::sweep::progress::count;

use super::{finish_non_finite, Error};

#[derive(clap::Args)]
pub struct Args {
    /// Output folder of the joined runs.csv, cells.csv, summary.json.
    #[arg(long)]
    out: PathBuf,
    /// The shard output folders (every shard exactly once, any order).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Exit 0 even when some runs went non-finite.
    #[arg(long)]
    allow_non_finite: bool,
    /// No summary line.
    #[arg(long)]
    quiet: bool,
}

pub fn run(a: Args) -> Result<ExitCode, Error> {
    let summary = rollsweep::sweep::merge::merge(&a.out, &a.shards)?;
    if !a.quiet {
        eprintln!(
            "rollsweep: merged {}: {}, {}, {} → {}",
            count(a.shards.len() as u64, "shard"),
            count(summary.runs, "run"),
            count(summary.cells, "cell"),
            count(summary.rollovers, "rollover"),
            a.out.display()
        );
    }
    finish_non_finite(summary.non_finite_runs, a.allow_non_finite)
}
