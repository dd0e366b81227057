//! Why a sweep or a merge did not complete.

use std::ops::Range;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::backend::BackendError;

/// A sweep or merge failure, by kind (the command line maps them to exit codes 2, 1 and 130).
#[derive(Debug, Error)]
pub enum SweepError {
    /// Bad input: arguments, scenario, a journal or shard that does not match.
    #[error("{0}")]
    Input(String),
    /// The work itself failed (I/O, backend).
    #[error("{0}")]
    Failed(String),
    /// Stopped by a signal (or the test hook) between chunks; the journal holds what was done.
    #[error("{0}")]
    Interrupted(String),
    /// A file or folder could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The backend failed in a chunk; the chunks before it are in the journal.
    #[error(
        "backend {backend} failed in chunk {chunk} (runs {}..{}): {source}; the chunks done are \
         kept in {} for --resume",
        runs.start,
        runs.end,
        journal.display()
    )]
    Backend {
        backend: &'static str,
        chunk: u64,
        runs: Range<u64>,
        journal: PathBuf,
        #[source]
        source: BackendError,
    },
    /// A batch failed, or the backend returned another number of outcomes than it has runs.
    #[error(transparent)]
    Batch(#[from] BackendError),
    /// The resume journal could not be read back.
    #[error(
        "the resume journal in {} is damaged: {source}; delete it and run again",
        journal.display()
    )]
    JournalDamaged {
        journal: PathBuf,
        #[source]
        source: Box<SweepError>,
    },
}

impl SweepError {
    /// Whether the input was at fault (arguments, scenario, a journal or shard that does not
    /// match) rather than the work.
    pub fn is_input(&self) -> bool {
        matches!(self, SweepError::Input(_))
    }
}

/// An I/O error on `what`.
pub(crate) fn io(what: &Path, e: std::io::Error) -> SweepError {
    SweepError::Io {
        path: what.to_path_buf(),
        source: e,
    }
}
