//! The vectorized CPU path (`backend::cpu_simd`, f32 in sixteen lanes with the polynomial
//! elementary functions) against the scalar f64 reference: per-run outcomes within the CPU-f32
//! tolerances of the GPU tests (`gpu_cases::agrees`, through `agreement::compare`) and the same
//! verdicts, on the CPU≈GPU case set and on every bundled scenario; and the same bytes whichever
//! lane, chunk, thread count or instruction set a run lands on.

use crate::support::gpu_cases;
use crate::support::scenario_cases;

use std::sync::atomic::AtomicU64;

use gpu_cases::{assert_agreement, cases, Case};
use rollsweep::backend::agreement::{compare, Agreement};
use rollsweep::backend::cpu_simd::{has_avx2, CpuSimd, Isa};
use rollsweep::backend::Batch;
use rollsweep::model::run::Outcome;

fn simd_vs_cpu(batch: &Batch, cases: &[Case], what: &str) -> Agreement {
    let drives: Vec<_> = cases.iter().map(|c| c.drive).collect();
    let labels: Vec<String> = cases.iter().map(|c| c.label.clone()).collect();
    let t0 = std::time::Instant::now();
    let a = compare(&CpuSimd, batch, &drives, &labels).unwrap();
    eprintln!("{what} ({:.2?}): {}", t0.elapsed(), a.report());
    a
}

#[test]
fn simd_matches_the_f64_reference_on_the_case_set() {
    let (batch, cases) = cases();
    let a = simd_vs_cpu(&batch, &cases, "case set");
    assert_agreement(&a, "cpu-simd on the case set");
}

#[test]
fn simd_matches_the_f64_reference_on_every_bundled_scenario() {
    let mut bad = Vec::new();
    for path in scenario_cases::files() {
        let (batch, cases) = scenario_cases::scenario_batch(&path);
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let a = simd_vs_cpu(&batch, &cases, &name);
        assert!(
            a.verdicts_equal() == a.runs,
            "{name}: rollover verdicts differ from CPU-f64 on {} of {} runs",
            a.runs - a.verdicts_equal(),
            a.runs
        );
        if !(a.failures.is_empty() && gpu_cases::agrees(&a)) {
            bad.push(name);
        }
    }
    assert!(
        bad.is_empty(),
        "cpu-simd disagrees on {bad:?} (details above)"
    );
}

fn bytes(o: &[Outcome]) -> Vec<String> {
    o.iter().map(|o| format!("{o:?}")).collect()
}

/// The same outcomes, to the bit, with the jobs in another order (other lane mates, other
/// chunks), on one thread and on the default pool, and on both lane loops.
#[test]
fn simd_outcomes_do_not_depend_on_lane_thread_or_instruction_set() {
    let (batch, _) = cases();
    let reference = bytes(&CpuSimd.outcomes(&batch));
    let mut rev = batch.clone();
    rev.jobs.reverse();
    let mut back = bytes(&CpuSimd.outcomes(&rev));
    back.reverse();
    assert_eq!(
        reference, back,
        "job order (lane placement) changed an outcome"
    );
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let single = one.install(|| bytes(&CpuSimd.outcomes(&batch)));
    assert_eq!(reference, single, "thread count changed an outcome");
    let base = bytes(&CpuSimd.outcomes_with(&batch, Isa::Baseline, &AtomicU64::new(0)));
    assert_eq!(
        reference, base,
        "the baseline lane loop differs from the detected one"
    );
    if has_avx2() {
        let avx = bytes(&CpuSimd.outcomes_with(&batch, Isa::Avx2, &AtomicU64::new(0)));
        assert_eq!(reference, avx);
    } else {
        eprintln!("no AVX2 + FMA on this CPU: only the baseline lane loop was run");
    }
}

/// The hand-back the lanes use (`run::run_until`): a run handed back after every step in road
/// contact and continued from the state it was handed back with ends with exactly `run_from`'s
/// outcome (f64, to the bit) — on the bundled scenarios whose runs lift, take off and land
/// (`jeep_launch`, `suv_fishhook`), so runs go back into road contact after other phases.
/// The batch of the bundled scenario file `name` (one run per cell).
fn bundled_batch(name: &str) -> Batch {
    let path = scenario_cases::files()
        .into_iter()
        .find(|p| p.file_name().unwrap() == name)
        .unwrap();
    scenario_cases::scenario_batch(&path).0
}

/// The road a job of `batch` runs on, as the scalar path reads it.
fn road_of<'a>(
    batch: &'a Batch,
    job: &rollsweep::backend::Job,
) -> rollsweep::model::contact::RoadView<'a, f64> {
    use rollsweep::model::contact::RoadView;
    match job.road {
        Some(k) => RoadView {
            left: &batch.roads[k].left,
            right: &batch.roads[k].right,
            dx: batch.roads[k].dx_m,
        },
        None => RoadView::flat(),
    }
}

#[test]
fn handing_a_run_back_in_road_contact_changes_nothing() {
    use rollsweep::model::run::{run_from, run_until};
    use rollsweep::model::state::phase;
    use rollsweep::model::step::initial_state_on_road;
    let (mut runs, mut back_after_other_phase) = (0, 0);
    for name in ["jeep_launch.toml", "suv_fishhook.toml"] {
        let batch = bundled_batch(name);
        for (j, job) in batch.jobs.iter().enumerate() {
            let road = road_of(&batch, job);
            let p = &job.params;
            let start = initial_state_on_road(p, &road);
            let want = format!("{:?}", run_from(p, &road, start, 0));
            let mut st = start;
            let got = loop {
                let k = st.steps as usize;
                match run_until(p, &road, &mut st, k, |s| s.phase() == phase::CONTACT) {
                    Some(o) => break o,
                    // More than one step before the hand-back: the run was out of road
                    // contact in between and came back.
                    None => back_after_other_phase += usize::from(st.steps as usize > k + 1),
                }
            };
            assert_eq!(format!("{got:?}"), want, "{name}: job {j}");
            runs += 1;
        }
    }
    assert!(
        back_after_other_phase > 0,
        "no run came back into road contact after another phase ({runs} runs)"
    );
}

/// The reference's inputs for one vehicle, as the lane steps read them.
struct ScalarInputs<'a> {
    p: &'a rollsweep::model::params::Params<f64>,
    road: rollsweep::model::contact::RoadView<'a, f64>,
}

impl rollsweep::model::contact::RoadLookup<f64> for ScalarInputs<'_> {
    fn height_slope(&self, left: bool, x: f64) -> (f64, f64) {
        self.road.sample(left, x)
    }
}

impl rollsweep::model::contact_lanes::Inputs<f64> for ScalarInputs<'_> {
    fn swa(&self, t: f64, stage: f64, t_rev: f64) -> f64 {
        rollsweep::model::maneuver::steering_wheel_angle(self.p, t, stage, t_rev)
    }
}

/// In `f64` the lifted phase's lane step is the reference's step to the bit: on every step of the
/// bundled fishhook scenarios' runs that starts in the lifted phase (and could enter a lane), the
/// lane step either leaves the state untouched for the scalar path or writes the reference's
/// state after its step and bookkeeping, with the same end of run. Both kinds occur, with the
/// pivot sticking and sliding.
#[test]
fn f64_lifted_lane_step_is_the_reference_step_bit_for_bit() {
    use rollsweep::model::contact::Shape;
    use rollsweep::model::contact_lanes::Limits;
    use rollsweep::model::lifted::{derivs, LiftedAux, LiftedShape};
    use rollsweep::model::lifted_lanes;
    use rollsweep::model::maneuver;
    use rollsweep::model::run::{
        decided, finished, hold_steps, step_count, step_limit, update_calm, update_ttr,
    };
    use rollsweep::model::state::N_DYN;
    use rollsweep::model::state::{phase, State};
    use rollsweep::model::step::{initial_state_on_road, step};
    let words = |s: &State<f64>| -> Vec<f64> {
        bytemuck::cast_slice::<State<f64>, f64>(std::slice::from_ref(s)).to_vec()
    };
    let (mut compared, mut left, mut sliding, mut sticking) = (0usize, 0usize, 0usize, 0usize);
    for name in [
        "suv_fishhook.toml",
        "passenger_car_fishhook.toml",
        "van_fishhook.toml",
    ] {
        let batch = bundled_batch(name);
        for (j, job) in batch.jobs.iter().enumerate() {
            let road = road_of(&batch, job);
            let p = &job.params;
            if p.curb_active > 0.0 {
                continue;
            }
            let sh = Shape::of(p, !road.left.is_empty());
            let lsh = LiftedShape::from(&sh);
            let inp = ScalarInputs { p, road };
            let (base, limit) = (step_count(p), step_limit(p));
            let lim = Limits {
                base: base as f64,
                limit: limit as f64,
                hold: hold_steps(p),
            };
            let mut w = lifted_lanes::Scratch::<f64>::new();
            let mut st = initial_state_on_road(p, &road);
            for k in 0..limit {
                let mut reference = st;
                step(p, &road, &mut reference);
                update_calm(p, &mut reference);
                update_ttr(p, &mut reference);
                let end = finished(p, &reference) || (k + 1 >= base && decided(p, &reference));
                if st.phase() == phase::LIFTED && st.status == 0.0 && st.rollover_t < 0.0 {
                    let mut lane = st;
                    let flags = lifted_lanes::step(
                        p,
                        &lsh,
                        &inp,
                        &lim,
                        &mut lane,
                        &mut w,
                        false,
                        sh.fishhook,
                    );
                    if flags.leave {
                        assert!(
                            words(&st)
                                .iter()
                                .zip(words(&lane))
                                .all(|(a, b)| a.to_bits() == b.to_bits()),
                            "{name}: job {j}, step {k}: a leaving lane's state was changed"
                        );
                        left += 1;
                    } else {
                        assert_eq!(
                            reference.phase(),
                            phase::LIFTED,
                            "{name}: job {j}, step {k}"
                        );
                        for (i, (a, b)) in words(&reference).iter().zip(&words(&lane)).enumerate() {
                            assert!(
                                a.to_bits() == b.to_bits() || (*a == 0.0 && *b == 0.0),
                                "{name}: job {j}, step {k}: state word {i}: {a} vs {b}"
                            );
                        }
                        assert_eq!(flags.done, end, "{name}: job {j}, step {k}: end of run");
                        compared += 1;
                        // The pivot's mode at the step's start (the hinge or sliding).
                        let swa = maneuver::steering_wheel_angle(
                            p,
                            st.t,
                            st.maneuver_stage,
                            st.maneuver_t_rev,
                        );
                        let mut aux = LiftedAux::default();
                        let mut dy = [0.0; N_DYN];
                        let delta1 = maneuver::road_wheel_angle(p, swa);
                        derivs(p, &st, &st.y, delta1, st.contact_v0[7], &mut dy, &mut aux);
                        if aux.stick > 0.0 {
                            sticking += 1;
                        } else {
                            sliding += 1;
                        }
                    }
                }
                st = reference;
                if end {
                    break;
                }
            }
        }
    }
    eprintln!(
        "{compared} lifted lane steps equal ({sticking} sticking, {sliding} sliding), {left} left"
    );
    assert!(
        compared > 1000 && left > 0,
        "{compared} compared, {left} left"
    );
    assert!(
        sticking > 0 && sliding > 0,
        "{sticking} sticking, {sliding} sliding"
    );
}
