//! Running chunks on the device: upload, dispatch `integrate` until every vehicle has run its
//! steps, read the states (and the trace) back, and turn every wgpu failure into a [`GpuError`].

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

use wgpu::util::DeviceExt;

use crate::backend::{Batch, Job};
use crate::model::params::{Params, MAX_AXLES};
use crate::model::road::RoadProfile;
use crate::model::run::{Outcome, TraceRow};
use crate::model::state::State;

use super::chunk::{pack, plan, ChunkLimits, Packed};
use super::device::{Gpu, GpuOptions, Kernel};
use super::error::GpuError;
use super::layout::{Control, Counter, Outcome32, NO_TRACE, PROBE_LEN};
use super::shader::TRACE_ROW_LEN;

/// Most axles of a vehicle the lifted kernel steps: its build grows with the axle count (its tire
/// forces written out per axle at three loads), and for the 8-axle heavy-duty vehicle it took
/// lavapipe 11–21 s more than the other two kernels together, longer than the lifted steps of a
/// typical sweep gain; above this count the whole kernel steps the lifted vehicles.
pub const LIFTED_KERNEL_MAX_AXLES: u32 = 4;

/// What one chunk brings back.
struct ChunkOut {
    /// The outcome fields of every vehicle (all that a sweep reads back).
    outcomes: Vec<Outcome32>,
    /// The whole final states, when asked for (`Gpu::run_states`).
    states: Option<Vec<State<f32>>>,
    counters: Vec<Counter>,
    trace: Vec<f32>,
}

/// Dispatches recorded per submission (bounds the work of one submission on a real GPU).
fn dispatches_per_submit(k_steps: u32) -> u32 {
    (2000 / k_steps).max(1)
}

impl Gpu {
    /// Outcomes of every job, in job order, with `options`.
    pub(super) fn run_with(
        &self,
        batch: &Batch,
        options: GpuOptions,
        finished: Option<&AtomicU64>,
    ) -> Result<Vec<Outcome>, GpuError> {
        let out = self.run_jobs(batch, options, finished, false)?;
        Ok(batch
            .jobs
            .iter()
            .zip(&out)
            .map(|(job, (o, _))| Outcome::from_state(&job.params.cast::<f32>(), &o.to_state()))
            .collect())
    }

    /// The final f32 state of every job (what the outcomes are read from), in job order. Reads
    /// the whole states back (1.7 kB a vehicle, where a sweep reads 64 B).
    pub fn run_states(&self, batch: &Batch) -> Result<Vec<State<f32>>, GpuError> {
        self.states_with(batch, self.options)
    }

    pub(super) fn states_with(
        &self,
        batch: &Batch,
        options: GpuOptions,
    ) -> Result<Vec<State<f32>>, GpuError> {
        Ok(self
            .run_jobs(batch, options, None, true)?
            .into_iter()
            .map(|(_, st)| st.expect("states were read back"))
            .collect())
    }

    /// Runs every job, adding to `finished` the vehicles done after each round; per job its
    /// outcome fields and (with `read_states`) its final state, in job order.
    ///
    /// Chunks are packed one ahead: chunk k + 1's parameters, initial states (the static
    /// equilibrium, the costly part) and roads are prepared on another thread while chunk k
    /// runs on the device. Packing is pure, so this changes no result.
    fn run_jobs(
        &self,
        batch: &Batch,
        options: GpuOptions,
        finished: Option<&AtomicU64>,
        read_states: bool,
    ) -> Result<Vec<(Outcome32, Option<State<f32>>)>, GpuError> {
        let lim = ChunkLimits::new(
            &self.limits,
            options.memory_budget_bytes,
            options.workgroup_size,
            read_states,
        );
        let mut out: Vec<Option<(Outcome32, Option<State<f32>>)>> = vec![None; batch.jobs.len()];
        // One kernel per axle count (see `Gpu::pipeline`); job order is kept within each group and
        // restored at the end.
        let mut groups: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
        for (i, job) in batch.jobs.iter().enumerate() {
            let axles = job.params.cast::<f32>().axle_count().min(MAX_AXLES) as u32;
            groups.entry(axles).or_default().push(i);
        }
        let mut chunks: Vec<(u32, Vec<usize>)> = Vec::new();
        for (axles, order) in &groups {
            for range in plan(batch, order, &lim)? {
                chunks.push((*axles, order[range].to_vec()));
            }
        }
        std::thread::scope(|scope| -> Result<(), GpuError> {
            let mut next = chunks.first().map(|(_, idx)| pack(batch, idx));
            for (c, (axles, idx)) in chunks.iter().enumerate() {
                let packed = next.take().expect("packed ahead")?;
                let ahead = chunks
                    .get(c + 1)
                    .map(|(_, idx)| scope.spawn(move || pack(batch, idx)));
                let kernels = self.kernels(*axles, options.workgroup_size, false)?;
                let res =
                    self.run_chunk(&kernels, &packed, options, None, finished, read_states)?;
                drop(packed);
                let mut states = res.states.map(Vec::into_iter);
                for (&i, o) in idx.iter().zip(res.outcomes) {
                    out[i] = Some((o, states.as_mut().and_then(|s| s.next())));
                }
                next = ahead.map(|h| h.join().expect("packing a chunk panicked"));
            }
            Ok(())
        })?;
        Ok(out
            .into_iter()
            .map(|s| s.expect("every job runs in exactly one chunk"))
            .collect())
    }

    /// The time history of one run, computed by the kernel itself: the initial state, a row every
    /// `every` steps and the final state, exactly as `model::run::trace` records them (the clock
    /// `t = steps · dt` with the scenario's f64 `dt`), plus the outcome.
    pub fn trace(
        &self,
        params: &Params<f64>,
        road: Option<&RoadProfile>,
        every: usize,
    ) -> Result<(Vec<TraceRow>, Outcome), GpuError> {
        let batch = Batch {
            jobs: vec![Job {
                params: *params,
                road: road.map(|_| 0),
            }],
            roads: road.into_iter().cloned().collect(),
        };
        let lim = ChunkLimits::new(
            &self.limits,
            self.options.memory_budget_bytes,
            self.options.workgroup_size,
            false,
        );
        plan(&batch, &[0], &lim)?;
        let packed = pack(&batch, &[0])?;
        let kernels = self.kernels(
            packed.params[0].axle_count() as u32,
            self.options.workgroup_size,
            true,
        )?;
        let every = every.max(1) as u32;
        let total = packed.counters[0].total;
        let capacity = total / every + 2;
        let res = self.run_chunk(
            &kernels,
            &packed,
            self.options,
            Some((every, capacity)),
            None,
            false,
        )?;
        let p32 = &packed.params[0];
        let n = p32.axle_count();
        let rows_written = res.counters[0].rows.min(capacity) as usize;
        let rows = res.trace[..rows_written * TRACE_ROW_LEN]
            .chunks_exact(TRACE_ROW_LEN)
            .map(|r| TraceRow {
                step: r[0] as u64,
                t_s: crate::model::run::clock_s(r[0] as f64, params.dt_s),
                speed_mps: r[1] as f64,
                swa_deg: (r[2] as f64).to_degrees(),
                ay_mps2: r[3] as f64,
                yaw_rate_rps: r[4] as f64,
                roll_deg: (r[5] as f64).to_degrees(),
                roll_rate_dps: (r[6] as f64).to_degrees(),
                ltr: r[7] as f64,
                boundary_margin: r[8] as f64,
                ttr_s: crate::model::run::ttr_of(
                    r[5] as f64,
                    r[6] as f64,
                    crate::model::run::rollover_threshold(p32) as f64,
                ),
                phase: r[9] as u32,
                fz_n: r[10..10 + 2 * n].iter().map(|&f| f as f64).collect(),
            })
            .collect();
        Ok((rows, Outcome::from_state(p32, &res.outcomes[0].to_state())))
    }

    /// The pipelines a sweep's chunk of vehicles with `axles` axles runs, in dispatch order: the
    /// contact kernel and the whole kernel, or the whole kernel alone when there is no contact
    /// kernel (see `shaders/integrate.wgsl`); with `tracing` the kernels that write a trace (a
    /// trace steps a run as a sweep does, so its outcome is the sweep's). Those not built yet
    /// build at once, one thread each (a software driver compiles on the calling thread: on
    /// lavapipe the contact kernel's build then hides under the whole kernel's).
    fn kernels(
        &self,
        axles: u32,
        workgroup_size: u32,
        tracing: bool,
    ) -> Result<Vec<wgpu::ComputePipeline>, GpuError> {
        // In dispatch order: each kernel lists the vehicles it hands over for the later ones.
        let mut wanted = Vec::with_capacity(3);
        if self.has_contact_kernel() {
            wanted.push(Kernel::Contact);
        }
        if self.has_lifted_kernel() && (1..=LIFTED_KERNEL_MAX_AXLES).contains(&axles) {
            wanted.push(Kernel::Lifted);
        }
        wanted.push(Kernel::Whole);
        std::thread::scope(|scope| {
            let builds: Vec<_> = wanted
                .iter()
                .map(|&kernel| {
                    scope.spawn(move || self.pipeline(axles, workgroup_size, kernel, tracing))
                })
                .collect();
            builds
                .into_iter()
                .map(|b| b.join().expect("building a pipeline panicked"))
                .collect()
        })
    }

    /// Takes the first error any scope, the device-lost callback or the uncaptured-error handler
    /// saw.
    fn check_device(&self, during: &'static str) -> Result<(), GpuError> {
        if let Some(reason) = self.lost.lock().unwrap().clone() {
            return Err(GpuError::DeviceLost { reason });
        }
        let mut errs = self.uncaptured.lock().unwrap();
        if !errs.is_empty() {
            let reason = errs.join("; ");
            errs.clear();
            return Err(GpuError::Device { during, reason });
        }
        Ok(())
    }

    /// Maps `bufs` for reading, waits for the device, and returns their bytes; every wgpu error
    /// seen meanwhile becomes a [`GpuError`].
    fn read_back(
        &self,
        bufs: &[&wgpu::Buffer],
        during: &'static str,
    ) -> Result<Vec<Vec<u8>>, GpuError> {
        let (tx, rx) = std::sync::mpsc::channel();
        for (i, b) in bufs.iter().enumerate() {
            let tx = tx.clone();
            b.slice(..).map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send((i, r));
            });
        }
        drop(tx);
        let polled = self.device.poll(wgpu::PollType::wait_indefinitely());
        self.check_device(during)?;
        if let Err(e) = polled {
            return Err(GpuError::Device {
                during,
                reason: e.to_string(),
            });
        }
        let mut mapped = 0;
        for (_, r) in rx.iter() {
            r.map_err(|e| GpuError::Readback {
                reason: e.to_string(),
            })?;
            mapped += 1;
        }
        if mapped != bufs.len() {
            return Err(GpuError::Readback {
                reason: format!("{mapped} of {} buffers mapped", bufs.len()),
            });
        }
        let mut out = Vec::with_capacity(bufs.len());
        for b in bufs {
            let view = b
                .slice(..)
                .get_mapped_range()
                .map_err(|e| GpuError::Readback {
                    reason: e.to_string(),
                })?;
            out.push(view.to_vec());
            drop(view);
            b.unmap();
        }
        Ok(out)
    }

    /// Uploads one chunk, integrates it to the end and reads its outcome fields (with
    /// `read_states`, also its states) back. `kernels` run in turn in every dispatch: the contact
    /// kernel and the whole kernel, or the whole kernel alone (which then keeps every vehicle).
    ///
    /// Dispatches run in rounds: a round submits enough dispatches for the longest remaining run
    /// at the current step budget (at most one submission's worth), then reads the step counters
    /// back. A dispatch may do fewer
    /// steps than its budget (lavapipe's loop limit, see `shaders/integrate.wgsl`); the next round
    /// continues where it stopped, with the budget lowered to what one dispatch achieved, so the
    /// numbers never depend on where a dispatch ended.
    fn run_chunk(
        &self,
        kernels: &[wgpu::ComputePipeline],
        pk: &Packed,
        options: GpuOptions,
        trace: Option<(u32, u32)>,
        finished: Option<&AtomicU64>,
        read_states: bool,
    ) -> Result<ChunkOut, GpuError> {
        self.check_device("starting a batch")?;
        let device = &self.device;
        let n = pk.params.len();
        if n == 0 {
            return Ok(ChunkOut {
                outcomes: Vec::new(),
                states: read_states.then(Vec::new),
                counters: Vec::new(),
                trace: Vec::new(),
            });
        }
        let (trace_every, trace_capacity) = trace.unwrap_or((1, 0));
        let mut control = Control {
            k_steps: options.steps_per_dispatch,
            trace_every,
            trace_vehicle: if trace.is_some() { 0 } else { NO_TRACE },
            trace_capacity,
            probe_len: PROBE_LEN,
            ..Default::default()
        };
        let trace_len = (trace_capacity as usize * TRACE_ROW_LEN).max(TRACE_ROW_LEN);

        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let invalid = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = self.run_chunk_scoped(
            kernels,
            pk,
            &mut control,
            options.workgroup_size,
            trace_len,
            trace.is_some(),
            finished,
            read_states,
        );
        let invalid = pollster::block_on(invalid.pop());
        let oom = pollster::block_on(oom.pop());
        if let Some(e) = oom {
            return Err(GpuError::OutOfMemory {
                during: "integrating a chunk",
                reason: e.to_string(),
            });
        }
        if let Some(e) = invalid {
            return Err(GpuError::Device {
                during: "integrating a chunk",
                reason: e.to_string(),
            });
        }
        result
    }

    fn run_chunk_scoped(
        &self,
        kernels: &[wgpu::ComputePipeline],
        pk: &Packed,
        control: &mut Control,
        workgroup_size: u32,
        trace_len: usize,
        tracing: bool,
        finished: Option<&AtomicU64>,
        read_states: bool,
    ) -> Result<ChunkOut, GpuError> {
        let device = &self.device;
        let n = pk.params.len();
        let init = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        use wgpu::BufferUsages as U;
        let params_buf = init("params", bytemuck::cast_slice(&pk.params), U::STORAGE);
        let states_buf = init(
            "states",
            bytemuck::cast_slice(&pk.states),
            U::STORAGE | U::COPY_SRC,
        );
        // Without the contact kernel the whole kernel keeps every vehicle throughout.
        let mut counters: Vec<Counter> = if kernels.len() > 1 {
            pk.counters.clone()
        } else {
            pk.counters
                .iter()
                .map(|c| Counter::new(c.total, c.base, false))
                .collect()
        };
        let counters_buf = init(
            "counters",
            bytemuck::cast_slice(&counters),
            U::STORAGE | U::COPY_SRC,
        );
        let table_buf = init("road table", bytemuck::cast_slice(&pk.table), U::STORAGE);
        let heights_buf = init(
            "road heights",
            bytemuck::cast_slice(&pk.heights),
            U::STORAGE,
        );
        let outcomes_buf = init(
            "outcomes",
            bytemuck::cast_slice(&pk.outcomes),
            U::STORAGE | U::COPY_SRC,
        );
        // The lifted and whole kernels' vehicles of a dispatch, listed by the kernels before them
        // (two counts, two pads, then n slots for each list; the host zeroes the counts before
        // each contact pass).
        let contact = kernels.len() > 1;
        control.whole_listed = u32::from(contact);
        control.lifted_kernel = u32::from(kernels.len() > 2);
        let lists_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lifted and whole kernels' vehicles"),
            size: ((4 + 2 * n) * 4) as u64,
            usage: U::STORAGE | U::COPY_DST,
            mapped_at_creation: false,
        });
        // Their indirect dispatches' workgroup counts, written from the lists' lengths by
        // `shaders/groups.wgsl` (whole kernel's at byte 0, lifted kernel's at 12): a SIMD driver
        // runs a lane group whose every invocation returns at once through the whole kernel body
        // under an empty mask, so a direct dispatch over every vehicle cost as much as no list.
        let groups_args = if contact {
            let pipeline = self.groups_pipeline(workgroup_size)?;
            let args = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("lifted and whole kernels' workgroups"),
                size: 24,
                usage: U::STORAGE | U::INDIRECT,
                mapped_at_creation: false,
            });
            let bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("rollsweep workgroup counts"),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: lists_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: args.as_entire_binding(),
                    },
                ],
            });
            Some((pipeline, bg, args))
        } else {
            None
        };
        let control_buf = init(
            "control",
            bytemuck::bytes_of(control),
            U::UNIFORM | U::COPY_DST,
        );
        let trace_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("trace"),
            size: (trace_len * 4) as u64,
            usage: U::STORAGE | U::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = |label: &str, size: u64| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: U::MAP_READ | U::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let states_read = read_states.then(|| staging("states readback", states_buf.size()));
        let outcomes_read = staging("outcomes readback", outcomes_buf.size());
        let counters_read = staging("counters readback", counters_buf.size());
        let trace_read = tracing.then(|| staging("trace readback", trace_buf.size()));

        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("rollsweep chunk"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: control_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: params_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: states_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: counters_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: table_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: heights_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: trace_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: outcomes_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: lists_buf.as_entire_binding(),
                },
            ],
        });
        let groups = (n as u32).div_ceil(workgroup_size);

        let mut rounds = 0u32;
        loop {
            let remaining: Vec<u32> = counters
                .iter()
                .map(|c| c.total - c.done.min(c.total))
                .collect();
            let longest = remaining.iter().copied().max().unwrap_or(0);
            if longest == 0 {
                break;
            }
            rounds += 1;
            // One submission per round, then the counters are read back: the vehicles finished
            // so far are reported (`finished`, the progress bar) within a chunk.
            let per_submit = dispatches_per_submit(control.k_steps);
            let dispatches = longest.div_ceil(control.k_steps).min(per_submit);
            let mut left = dispatches;
            while left > 0 {
                let now = left.min(per_submit);
                let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("integrate"),
                });
                if let Some((groups_pipeline, groups_bind_group, args)) = &groups_args {
                    // Each dispatch: the contact kernel over every vehicle, listing the others'
                    // vehicles; then the lifted kernel and the whole kernel, each over its list
                    // (its workgroups counted just before it).
                    let (contact_kernel, rest) = kernels.split_first().expect("a kernel");
                    for _ in 0..now {
                        enc.clear_buffer(&lists_buf, 0, Some(8));
                        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                            label: Some("integrate"),
                            timestamp_writes: None,
                        });
                        pass.set_pipeline(contact_kernel);
                        pass.set_bind_group(0, &bind_group, &[]);
                        pass.dispatch_workgroups(groups, 1, 1);
                        for (k, kernel) in rest.iter().enumerate() {
                            let whole = k + 1 == rest.len();
                            pass.set_pipeline(groups_pipeline);
                            pass.set_bind_group(0, groups_bind_group, &[]);
                            pass.dispatch_workgroups(1, 1, 1);
                            pass.set_pipeline(kernel);
                            pass.set_bind_group(0, &bind_group, &[]);
                            pass.dispatch_workgroups_indirect(args, if whole { 0 } else { 12 });
                        }
                    }
                } else {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("integrate"),
                        timestamp_writes: None,
                    });
                    pass.set_bind_group(0, &bind_group, &[]);
                    for _ in 0..now {
                        for kernel in kernels {
                            pass.set_pipeline(kernel);
                            pass.dispatch_workgroups(groups, 1, 1);
                        }
                    }
                }
                self.queue.submit([enc.finish()]);
                left -= now;
            }
            let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("counters"),
            });
            enc.copy_buffer_to_buffer(&counters_buf, 0, &counters_read, 0, counters_buf.size());
            self.queue.submit([enc.finish()]);
            let bytes = self.read_back(&[&counters_read], "integrating a chunk")?;
            let next: Vec<Counter> = bytemuck::pod_collect_to_vec(&bytes[0]);
            // Steps one dispatch achieved for the vehicles still running that one kernel stepped
            // all round: the budget of the next round (a dispatch never does more than its
            // budget, so this only ever shrinks it). A vehicle that changed kernel stopped early
            // for that, not for the loop limit.
            let mut least = u32::MAX;
            let mut progressed = false;
            for (old, new) in counters.iter().zip(&next) {
                if new.done > old.done {
                    progressed = true;
                }
                if new.done < new.total && new.handovers == old.handovers {
                    least = least.min((new.done - old.done) / dispatches);
                }
            }
            if !progressed {
                return Err(GpuError::Device {
                    during: "integrating a chunk",
                    reason: format!(
                        "no vehicle advanced in round {rounds} ({dispatches} dispatches of {} steps)",
                        control.k_steps
                    ),
                });
            }
            if least != u32::MAX && least < control.k_steps {
                control.k_steps = least.max(1);
                self.queue
                    .write_buffer(&control_buf, 0, bytemuck::bytes_of(control));
            }
            if let Some(f) = finished {
                let newly = counters
                    .iter()
                    .zip(&next)
                    .filter(|(o, n)| o.done < o.total && n.done >= n.total)
                    .count();
                f.fetch_add(newly as u64, Ordering::Relaxed);
            }
            counters = next;
        }

        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        enc.copy_buffer_to_buffer(&outcomes_buf, 0, &outcomes_read, 0, outcomes_buf.size());
        if let Some(sr) = &states_read {
            enc.copy_buffer_to_buffer(&states_buf, 0, sr, 0, states_buf.size());
        }
        if let Some(tr) = &trace_read {
            enc.copy_buffer_to_buffer(&trace_buf, 0, tr, 0, trace_buf.size());
        }
        self.queue.submit([enc.finish()]);
        let mut reads: Vec<&wgpu::Buffer> = vec![&outcomes_read];
        reads.extend(&states_read);
        reads.extend(&trace_read);
        let mut bytes = self.read_back(&reads, "reading a chunk back")?.into_iter();
        let outcomes: Vec<Outcome32> =
            bytemuck::pod_collect_to_vec(&bytes.next().expect("outcomes read"));
        let states: Option<Vec<State<f32>>> = states_read
            .as_ref()
            .map(|_| bytemuck::pod_collect_to_vec(&bytes.next().expect("states read")));
        let trace = if tracing {
            bytemuck::pod_collect_to_vec(&bytes.next().expect("trace read"))
        } else {
            Vec::new()
        };
        Ok(ChunkOut {
            outcomes,
            states,
            counters,
            trace,
        })
    }
}
