//! Splitting a batch into chunks that fit the device and the memory budget, and packing one chunk
//! into the kernel's buffers (f32 parameters, initial states, step counters, the road table and
//! the concatenated road heights).
//!
//! Chunks never change a result: every vehicle only reads its own parameters and road and writes
//! its own state, so a vehicle computes the same bits in any chunk.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use crate::backend::{Batch, Job};
use crate::model::contact::RoadView;
use crate::model::params::Params;
use crate::model::run::{step_count, step_limit};
use crate::model::state::State;
use crate::model::step::initial_state_on_road;
use rayon::prelude::*;

use super::error::GpuError;
use super::layout::{Counter, Outcome32, RoadEntry};

/// What bounds a chunk: the device limits and the memory budget.
#[derive(Clone, Copy, Debug)]
pub struct ChunkLimits {
    /// Largest storage binding (and buffer), bytes.
    pub max_binding_bytes: u64,
    /// Memory budget of one chunk (all its buffers, staging included), bytes.
    pub budget_bytes: u64,
    /// Largest vehicle count one dispatch can cover.
    pub max_vehicles: u64,
    /// Device memory per vehicle, roads aside: [`BYTES_PER_VEHICLE`], or
    /// [`BYTES_PER_VEHICLE_READING_STATES`] when the whole states are read back.
    pub per_vehicle_bytes: u64,
}

impl ChunkLimits {
    /// From the device limits, the budget, the workgroup size and whether the whole states are
    /// read back.
    pub fn new(
        limits: &wgpu::Limits,
        budget_bytes: u64,
        workgroup_size: u32,
        read_states: bool,
    ) -> Self {
        ChunkLimits {
            max_binding_bytes: limits
                .max_storage_buffer_binding_size
                .min(limits.max_buffer_size),
            budget_bytes,
            max_vehicles: limits.max_compute_workgroups_per_dimension as u64
                * workgroup_size as u64,
            per_vehicle_bytes: if read_states {
                BYTES_PER_VEHICLE_READING_STATES
            } else {
                BYTES_PER_VEHICLE
            },
        }
    }
}

const PARAMS_BYTES: u64 = std::mem::size_of::<Params<f32>>() as u64;
const STATE_BYTES: u64 = std::mem::size_of::<State<f32>>() as u64;
const COUNTER_BYTES: u64 = std::mem::size_of::<Counter>() as u64;
const ENTRY_BYTES: u64 = std::mem::size_of::<RoadEntry>() as u64;
const OUTCOME_BYTES: u64 = std::mem::size_of::<Outcome32>() as u64;

/// Device memory of a chunk per vehicle, roads aside: parameters, state, counter and its staging
/// copy, road entry, outcome fields and their staging copy (only outcomes are read back), and its
/// slots in the lifted and the whole kernel's lists (8 B).
pub const BYTES_PER_VEHICLE: u64 =
    PARAMS_BYTES + STATE_BYTES + 2 * COUNTER_BYTES + ENTRY_BYTES + 2 * OUTCOME_BYTES + 8;

/// [`BYTES_PER_VEHICLE`] plus the staging copy of the state, for a run that reads the whole
/// final states back (`Gpu::run_states`).
pub const BYTES_PER_VEHICLE_READING_STATES: u64 = BYTES_PER_VEHICLE + STATE_BYTES;

/// Bytes of both tracks of road `k` of the batch.
fn road_bytes(batch: &Batch, k: usize) -> u64 {
    let r = &batch.roads[k];
    4 * (r.left.len() + r.right.len()) as u64
}

/// Splits the jobs `order` (indices into `batch.jobs`) into consecutive ranges of `order`, each
/// within `lim` (greedy, in the given order).
pub fn plan(
    batch: &Batch,
    order: &[usize],
    lim: &ChunkLimits,
) -> Result<Vec<Range<usize>>, GpuError> {
    let mut chunks = Vec::new();
    let mut start = 0;
    let (mut n, mut heights) = (0u64, 0u64);
    let mut seen: HashSet<usize> = HashSet::new();
    for (pos, &i) in order.iter().enumerate() {
        let job = &batch.jobs[i];
        loop {
            let new_road = match job.road {
                Some(k) if !seen.contains(&k) => road_bytes(batch, k),
                _ => 0,
            };
            let (n1, h1) = (n + 1, heights + new_road);
            let in_budget = n1 * lim.per_vehicle_bytes + h1 <= lim.budget_bytes;
            let in_binding = n1 * PARAMS_BYTES.max(STATE_BYTES) <= lim.max_binding_bytes
                && h1 <= lim.max_binding_bytes;
            if in_budget && in_binding && n1 <= lim.max_vehicles {
                n = n1;
                heights = h1;
                if let Some(k) = job.road {
                    seen.insert(k);
                }
                break;
            }
            if n == 0 {
                let bytes = lim.per_vehicle_bytes + new_road;
                let (limit, which) = if in_budget {
                    (lim.max_binding_bytes, "max_storage_buffer_binding_size")
                } else {
                    (lim.budget_bytes, "memory budget")
                };
                return Err(GpuError::TooLarge {
                    job: i,
                    bytes,
                    limit,
                    which,
                });
            }
            chunks.push(start..pos);
            start = pos;
            (n, heights) = (0, 0);
            seen.clear();
        }
    }
    if n > 0 {
        chunks.push(start..order.len());
    }
    Ok(chunks)
}

/// One chunk, ready to upload.
pub struct Packed {
    /// f32 parameters (`Params::cast`, as the CPU's f32 path).
    pub params: Vec<Params<f32>>,
    /// Initial states (`model::step::initial_state_on_road` of the f32 parameters and heights, as
    /// the CPU's f32 path starts).
    pub states: Vec<State<f32>>,
    /// Step counters (`total` = `model::run::step_count`).
    pub counters: Vec<Counter>,
    /// The outcome fields of the initial states (what a vehicle that runs no step reads back).
    pub outcomes: Vec<Outcome32>,
    /// Per-vehicle road entries.
    pub table: Vec<RoadEntry>,
    /// All road heights of the chunk (at least one value, so the binding is never empty).
    pub heights: Vec<f32>,
}

/// Packs the jobs `idx` of the batch.
pub fn pack(batch: &Batch, idx: &[usize]) -> Result<Packed, GpuError> {
    let jobs: Vec<&Job> = idx.iter().map(|&i| &batch.jobs[i]).collect();
    let mut heights: Vec<f32> = Vec::new();
    let mut placed: HashMap<usize, RoadEntry> = HashMap::new();
    let mut table = Vec::with_capacity(jobs.len());
    for job in &jobs {
        let entry = match job.road {
            None => RoadEntry::FLAT,
            Some(k) => match placed.get(&k) {
                Some(e) => *e,
                None => {
                    let r = batch.roads.get(k).ok_or_else(|| GpuError::BadRoad {
                        road: k,
                        reason: format!("the batch has only {} roads", batch.roads.len()),
                    })?;
                    if r.left.len() != r.right.len() {
                        return Err(GpuError::BadRoad {
                            road: k,
                            reason: format!(
                                "left and right tracks differ in length ({} vs {})",
                                r.left.len(),
                                r.right.len()
                            ),
                        });
                    }
                    let e = if r.left.is_empty() {
                        RoadEntry::FLAT
                    } else {
                        let offset_left = heights.len() as u32;
                        heights.extend(r.left.iter().map(|&z| z as f32));
                        let offset_right = heights.len() as u32;
                        heights.extend(r.right.iter().map(|&z| z as f32));
                        RoadEntry {
                            offset_left,
                            offset_right,
                            len: r.left.len() as u32,
                            dx: r.dx_m as f32,
                        }
                    };
                    placed.insert(k, e);
                    e
                }
            },
        };
        table.push(entry);
    }
    if heights.is_empty() {
        heights.push(0.0);
    }
    let params: Vec<Params<f32>> = jobs.iter().map(|j| j.params.cast::<f32>()).collect();
    // The CPU's f32 start: static equilibrium on the f32 heights under the tires at t = 0.
    let states: Vec<State<f32>> = params
        .par_iter()
        .zip(&table)
        .map(|(p, e)| {
            if e.len == 0 {
                return initial_state_on_road(p, &RoadView::flat());
            }
            let (l, r, n) = (
                e.offset_left as usize,
                e.offset_right as usize,
                e.len as usize,
            );
            let road = RoadView {
                left: &heights[l..l + n],
                right: &heights[r..r + n],
                dx: e.dx,
            };
            initial_state_on_road(p, &road)
        })
        .collect();
    let counters = params
        .iter()
        .map(|p| {
            Counter::new(
                step_limit(p).min(u32::MAX as usize) as u32,
                step_count(p).min(u32::MAX as usize) as u32,
                true,
            )
        })
        .collect();
    let outcomes = states.iter().map(Outcome32::of).collect();
    Ok(Packed {
        params,
        states,
        counters,
        outcomes,
        table,
        heights,
    })
}
