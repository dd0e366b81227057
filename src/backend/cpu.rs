//! The CPU backend: every run of a batch integrated independently on all cores with rayon. Each
//! run depends only on its own job, so results are identical for any thread count.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::backend::{Backend, Batch, Precision};
use crate::model::contact::RoadView;
use crate::model::run::{run_one, Outcome};

/// The rayon CPU backend.
#[derive(Clone, Copy, Debug)]
pub struct Cpu {
    pub precision: Precision,
}

impl Default for Cpu {
    fn default() -> Self {
        Cpu {
            precision: Precision::F64,
        }
    }
}

impl Cpu {
    /// Runs every job of the batch (the CPU path cannot fail: a blow-up is an outcome with a
    /// non-finite status).
    pub fn outcomes(&self, batch: &Batch) -> Vec<Outcome> {
        self.outcomes_counting(batch, &AtomicU64::new(0))
    }

    /// [`Cpu::outcomes`], adding 1 to `finished` as each run ends.
    pub fn outcomes_counting(&self, batch: &Batch, finished: &AtomicU64) -> Vec<Outcome> {
        let done = |o: Outcome| {
            finished.fetch_add(1, Ordering::Relaxed);
            o
        };
        match self.precision {
            Precision::F64 => batch
                .jobs
                .par_iter()
                .map(|job| {
                    let road = match job.road {
                        Some(k) => {
                            let r = &batch.roads[k];
                            RoadView {
                                left: &r.left,
                                right: &r.right,
                                dx: r.dx_m,
                            }
                        }
                        None => RoadView::flat(),
                    };
                    done(run_one(&job.params, &road))
                })
                .collect(),
            Precision::F32 => {
                let roads: Vec<_> = batch.roads.iter().map(|r| r.to_f32()).collect();
                batch
                    .jobs
                    .par_iter()
                    .map(|job| {
                        let p = job.params.cast::<f32>();
                        let road = match job.road {
                            Some(k) => RoadView {
                                left: &roads[k].left,
                                right: &roads[k].right,
                                dx: roads[k].dx_m,
                            },
                            None => RoadView::flat(),
                        };
                        done(run_one(&p, &road))
                    })
                    .collect()
            }
        }
    }
}

impl Backend for Cpu {
    fn name(&self) -> &'static str {
        "cpu"
    }

    fn device(&self) -> String {
        format!(
            "CPU, {} rayon threads, {}",
            rayon::current_num_threads(),
            match self.precision {
                Precision::F64 => "f64",
                Precision::F32 => "f32",
            }
        )
    }

    fn run(&self, batch: &Batch) -> Result<Vec<Outcome>, crate::backend::BackendError> {
        Ok(self.outcomes(batch))
    }

    fn is_reference(&self) -> bool {
        self.precision == Precision::F64
    }

    fn run_counting(
        &self,
        batch: &Batch,
        finished: &AtomicU64,
    ) -> Result<Vec<Outcome>, crate::backend::BackendError> {
        Ok(self.outcomes_counting(batch, finished))
    }
}
