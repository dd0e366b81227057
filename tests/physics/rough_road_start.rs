//! A run on a rough road starts in static equilibrium on that road (`model::settle`).
//!
//! Before this, every run started from the flat-road equilibrium (all displacements zero) whatever
//! road lay under its tires: on the heavy-duty study's class C roads (independent tracks, left and
//! right heights a few centimetres apart) the first evaluation pressed one side's tires into the
//! road and held the other's above it, so `ltr_max` of the slow cells was the t = 0 value — up to
//! 0.83 at 5 m/s, where the cornering itself reaches 0.2–0.5 — and differed from one road
//! realization to the next. These tests pin the law (equilibrium, loads that stay put) and the
//! consequence (a straight run's |LTR| in its first seconds is the road's, not the start's).

use rollsweep::model::contact::RoadView;
use rollsweep::model::params::Params;
use rollsweep::model::road::{generate, RoadProfile};
use rollsweep::model::run::trace;
use rollsweep::model::settle::settle_on_road;
use rollsweep::model::step::{initial_state, initial_state_on_road, step};
use rollsweep::scenario;
use rollsweep::sweep::plan::Plan;
use rollsweep::sweep::sample::road_seed;

/// Run (cell, sample) of the heavy-duty study: its parameters and road.
fn study_run(cell: u64, sample: u64) -> (Params<f64>, RoadProfile) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/heavy_duty_study.toml");
    let scn = scenario::load(&path).unwrap();
    let plan = Plan::new(&scn, 2, scn.seed).unwrap();
    let run = plan.run(cell, sample);
    let spec = run.road.expect("the study drives a class C road");
    let road = generate(&spec, road_seed(scn.seed, cell as usize, sample as usize));
    (run.params, road)
}

fn view(r: &RoadProfile) -> RoadView<'_, f64> {
    RoadView {
        left: &r.left,
        right: &r.right,
        dx: r.dx_m,
    }
}

/// The runs whose `ltr_max` came from the start (5 m/s, 270–330°, and 6 m/s, 330°).
const SPIKED: [(u64, u64); 5] = [(3, 0), (4, 0), (5, 0), (25, 0), (25, 1)];

#[test]
fn the_start_is_static_equilibrium_on_the_rough_road_and_stays_put() {
    for (cell, sample) in SPIKED {
        let (mut p, profile) = study_run(cell, sample);
        // Standing still with no horizontal tire force: the vertical statics the solve targets.
        p.init_speed_mps = 0.0;
        p.speed_target_mps = 0.0;
        p.speed_mode = 0.0;
        p.swa_amplitude_rad = 0.0;
        p.road_friction_scale = 0.0;
        let road = view(&profile);
        let mut st = initial_state(&p);
        let s = settle_on_road(&p, &road, &mut st).expect("road contact on a road profile");
        println!(
            "cell {cell} sample {sample}: {} Newton iterations, {} Jacobians, {} model evaluations, \
             largest acceleration left {:.1e}",
            s.iterations, s.jacobians, s.evaluations, s.residual
        );
        // The cost of the settle, counted (not timed): the chord method keeps a Jacobian while it
        // converges. Central-difference Newton needed 24 iterations × (2·19 + 1) ≈ 940 evaluations
        // on this road; a step of the run is 4.
        assert!(s.evaluations <= 200, "{} evaluations", s.evaluations);
        assert!(s.converged, "{s:?}");
        assert!(s.residual < 1e-9);
        assert_eq!(st.y, initial_state_on_road(&p, &road).y);
        // Loads: the first evaluation's, and 2 s later (standing, nothing moves).
        let loads = |st: &rollsweep::model::state::State<f64>| st.fz[..2 * p.axle_count()].to_vec();
        let mut st2 = st;
        step(&p, &road, &mut st2);
        let f0 = loads(&st2);
        let total: f64 = f0.iter().sum();
        let weight = p.total_mass_kg * p.gravity_mps2;
        assert!(
            (total - weight).abs() < 1e-6 * weight,
            "Σ Fz {total} N vs m g {weight} N"
        );
        assert!(f0.iter().all(|f| *f > 0.1 * weight / f0.len() as f64));
        for _ in 0..2000 {
            step(&p, &road, &mut st2);
        }
        let drift = f0
            .iter()
            .zip(loads(&st2))
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "  Σ Fz − m g = {:.2e} N, largest load change over 2 s {drift:.2e} N",
            total - weight
        );
        assert!(drift < 1e-3, "a tire load moved by {drift} N");
        // The unsettled start, for the record: loads centimetres off the road's.
        let mut flat = initial_state(&p);
        step(&p, &road, &mut flat);
        let worst = loads(&flat)
            .iter()
            .zip(&f0)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "  flat-road start: LTR {:+.3}, a tire load off by {worst:.0} N",
            flat.ltr
        );
    }
}

#[test]
fn a_straight_run_on_the_rough_road_starts_at_the_roads_load_transfer() {
    for (cell, sample) in SPIKED {
        let (mut p, profile) = study_run(cell, sample);
        p.t_end_s = 5.0; // straight driving: the ramp starts at 20 s
        let road = view(&profile);
        let (rows, _) = trace(&p, &road, 1);
        let max_in = |a: f64, b: f64| {
            rows.iter()
                .filter(|r| r.t_s >= a && r.t_s < b)
                .fold(0.0_f64, |m, r| m.max(r.ltr.abs()))
        };
        let (first, later) = (max_in(0.0, 1.0), max_in(1.0, 5.0));
        println!(
            "cell {cell} sample {sample} ({} m/s): max |LTR| {first:.3} in the first second, \
             {later:.3} over 1–5 s, {:.3} at t = 0",
            p.init_speed_mps,
            rows[0].ltr.abs()
        );
        // The start adds nothing the road does not: the first second's maximum is of the size
        // of the later seconds' (straight driving on the same road), far below the 0.3–0.8 the
        // flat-road start gave these runs.
        assert!(first < 0.15, "{first}");
        assert!(first < 2.0 * later.max(0.03), "{first} vs {later}");
    }
}

#[test]
fn a_flat_road_start_is_unchanged() {
    let (p, _) = study_run(4, 0);
    let flat = RoadView::flat();
    let a = initial_state(&p);
    let b = initial_state_on_road(&p, &flat);
    assert_eq!(a.y, b.y);
}

/// The settle follows the physical equilibrium and never jumps to a spurious one. On a rougher
/// road (class C with twice the PSD, a 51.2 m period) and the light BMW 320i, a plain Newton
/// solve from the flat start converged — residual 2e-12 — to the body rolled 70° and lifted
/// 0.66 m onto its travel limits, and that run "rolled over" at t = 0.001 s; the continuation
/// from the flat road (8 stages, steps of at most 1 cm or 0.01 rad) finds the vehicle standing on
/// the road. Every run of that sweep settles within 8° of body roll (its road's cross slopes reach a few
/// degrees) and 10 cm of heave, and none lifts a side at t = 0.
use crate::support as sweep_support;

#[test]
fn the_settle_finds_the_physical_equilibrium_on_a_rougher_road() {
    use rollsweep::model::state::slot::{PHI, ZS};
    let dir = tempfile::tempdir().unwrap();
    let path = sweep_support::write(dir.path(), "mc.toml", &sweep_support::mc_scenario());
    let scn = scenario::load(&path).unwrap();
    let plan = Plan::new(&scn, 3, scn.seed).unwrap();
    let (batch, _) = plan.batch(0..plan.runs());
    let mut worst = (0.0f64, 0.0f64);
    for (i, job) in batch.jobs.iter().enumerate() {
        let r = &batch.roads[job.road.unwrap()];
        let mut st = initial_state(&job.params);
        let s = settle_on_road(&job.params, &view(r), &mut st).unwrap();
        assert!(s.converged, "run {i}: {s:?}");
        worst.0 = worst.0.max(st.y[PHI].abs().to_degrees());
        worst.1 = worst.1.max(st.y[ZS].abs());
        assert!(
            st.y[PHI].abs() < 8f64.to_radians(),
            "run {i}: roll {}",
            st.y[PHI]
        );
        assert!(st.y[ZS].abs() < 0.1, "run {i}: heave {}", st.y[ZS]);
    }
    eprintln!(
        "largest settled body roll {:.2}°, heave {:.1} mm over {} runs",
        worst.0,
        1e3 * worst.1,
        batch.jobs.len()
    );
    let outcomes = rollsweep::backend::cpu::Cpu::default().outcomes(&batch);
    for (i, o) in outcomes.iter().enumerate() {
        assert!(o.lift_off_s != Some(0.0) && !o.rollover, "run {i}: {o:?}");
    }
}

/// The settle's cost per run on every bundled scenario (it must be cheap), counted, not timed:
/// one run per cell, each started as a sweep starts it (`settle_on_road` on the run's own
/// parameters and road). Flat roads need no settle; on the rough roads a settle must stay a
/// few steps' worth of model evaluations (a step is 4), not the ≈ 250 steps of the old Newton.
#[test]
fn the_settle_costs_a_few_steps_per_run_on_every_bundled_scenario() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    let mut settled_scenarios = 0;
    for path in names {
        let scn = scenario::load(&path).unwrap();
        let plan = Plan::new(&scn, 1, scn.seed).unwrap();
        let (mut runs, mut evals, mut most) = (0u64, 0usize, 0usize);
        for cell in 0..plan.cells() {
            let run = plan.run(cell, 0);
            let Some(spec) = run.road else {
                let mut st = initial_state(&run.params);
                assert!(settle_on_road(&run.params, &RoadView::flat(), &mut st).is_none());
                continue;
            };
            let road = generate(&spec, road_seed(scn.seed, cell as usize, 0));
            let mut st = initial_state(&run.params);
            if let Some(s) = settle_on_road(&run.params, &view(&road), &mut st) {
                assert!(s.converged, "{}: cell {cell}: {s:?}", path.display());
                runs += 1;
                evals += s.evaluations;
                most = most.max(s.evaluations);
            }
        }
        let name = path.file_stem().unwrap().to_string_lossy();
        if runs == 0 {
            println!("{name}: flat road, no settle ({} runs)", plan.cells());
            continue;
        }
        settled_scenarios += 1;
        println!(
            "{name}: {runs} settles, {:.1} model evaluations per run on average (≈ {:.1} steps), \
             at most {most} (≈ {:.1} steps); a run is {} steps",
            evals as f64 / runs as f64,
            evals as f64 / runs as f64 / 4.0,
            most as f64 / 4.0,
            plan.steps_per_run()
        );
        assert!(most <= 200, "{name}: a settle took {most} evaluations");
    }
    assert!(
        settled_scenarios >= 2,
        "the heavy-duty ramp and study settle"
    );
}
