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
#[test]
fn handing_a_run_back_in_road_contact_changes_nothing() {
    use rollsweep::model::contact::RoadView;
    use rollsweep::model::run::{run_from, run_until};
    use rollsweep::model::state::phase;
    use rollsweep::model::step::initial_state_on_road;
    let (mut runs, mut back_after_other_phase) = (0, 0);
    for name in ["jeep_launch.toml", "suv_fishhook.toml"] {
        let path = scenario_cases::files()
            .into_iter()
            .find(|p| p.file_name().unwrap() == name)
            .unwrap();
        let (batch, _) = scenario_cases::scenario_batch(&path);
        for (j, job) in batch.jobs.iter().enumerate() {
            let road = match job.road {
                Some(k) => RoadView {
                    left: &batch.roads[k].left,
                    right: &batch.roads[k].right,
                    dx: batch.roads[k].dx_m,
                },
                None => RoadView::flat(),
            };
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
