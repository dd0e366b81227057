//! Sweeps and what is computed from them: bad sweep specifications, determinism across threads,
//! chunks and shards, sampled distributions, bounded memory, non-finite runs, progress, resume,
//! merge, hardening (bounded inputs, safe output paths, truncated shards), and the response surface (least squares, logistic,
//! censored, threshold solver, replicates, the heavy-duty study end to end).
//!
//! One module per former test binary (`tests/sweep/NAME.rs`); a test keeps its name, as
//! `NAME::test`, so `cargo test --release --test sweep TEST` finds it.

#[path = "../support/mod.rs"]
mod support;

mod hardening;
mod merge;
mod rsm_censored;
mod rsm_fit;
mod rsm_heavy_duty;
mod rsm_logistic;
mod rsm_replicates;
mod rsm_threshold;
mod sweep_bad_input;
mod sweep_determinism;
mod sweep_distributions;
mod sweep_memory;
mod sweep_non_finite;
mod sweep_progress;
mod sweep_resume;
