//! Every bundled scenario, at its shipped values, has cells that roll over and
//! cells that do not. Cheap: per grid scenario the fastest speed at four amplitudes spread over the
//! grid (at the last value of any further axis) and the slowest speed at the smallest amplitude (at
//! the first value of any further axis), one sample each, on the CPU (f64); per scenario with one
//! speed and one angle (the curb trip, the jeep launch) its first and last cell over its axes.
//! Runs are built as the sweep builds them ([`Plan::run`]: axis values written, then finalized).
//! `passenger_car_fishhook` shows both through its road-friction axis (the car does not tip up
//! with its tire as measured; see the scenario file).

use std::path::Path;

use rollsweep::model::contact::RoadView;
use rollsweep::model::road::generate;
use rollsweep::model::run::run_one;
use rollsweep::sweep::plan::Plan;

fn scenarios() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .collect();
    v.sort();
    v
}

/// (rolled, not rolled) counts over the cheap cell choice of one scenario.
fn outcomes(path: &Path) -> (usize, usize) {
    let sc = rollsweep::scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let plan = Plan::new(&sc, 1, sc.seed).unwrap();
    let (n_u, n_a) = (sc.speeds_mps.len() as u64, sc.swa_deg.len() as u64);
    // Cells per (speed, angle): the product of the further axes' lengths.
    let layer = plan.cells() / (n_u * n_a);
    let cell = |i: u64, j: u64, k: u64| (i * n_a + j) * layer + k;
    let cells: Vec<u64> = if n_u == 1 && n_a == 1 {
        // One speed and one angle: the first and last values of the further axes.
        vec![0, plan.cells() - 1]
    } else {
        // Four amplitudes of the fastest row, spread over the grid (first, ⅓, ⅔, last), at the
        // further axes' last values; the slowest speed and smallest amplitude at their first.
        let mut picks: Vec<u64> = (0..4).map(|k| k * (n_a - 1) / 3).collect();
        picks.dedup();
        let mut v: Vec<u64> = picks
            .into_iter()
            .map(|j| cell(n_u - 1, j, layer - 1))
            .collect();
        v.push(cell(0, 0, 0));
        v
    };
    let runs: Vec<_> = cells.iter().map(|c| plan.run(*c, 0)).collect();
    let p0 = &runs[0].params;
    println!(
        "{}: SSF {:.3} (h {:.3} m, T {:.3} m)",
        sc.name,
        p0.mean_half_track_m / p0.total_cg_height_m,
        p0.total_cg_height_m,
        2.0 * p0.mean_half_track_m
    );
    let mut rolled = 0;
    for (c, run) in cells.iter().zip(&runs) {
        let road = run.road.as_ref().map(|spec| generate(spec, sc.seed));
        let view = match &road {
            Some(r) => RoadView {
                left: &r.left,
                right: &r.right,
                dx: r.dx_m,
            },
            None => RoadView::flat(),
        };
        let o = run_one(&run.params, &view);
        let cv = plan.cell(*c);
        println!(
            "  cell {c}: {} m/s, {}°, axes {:?}: rollover {}",
            cv.speed_mps, cv.swa_deg, cv.axes, o.rollover
        );
        rolled += o.rollover as usize;
    }
    (rolled, runs.len() - rolled)
}

#[test]
fn every_bundled_scenario_has_cells_that_roll_and_cells_that_do_not() {
    let mut checked = 0;
    for path in scenarios() {
        let name = path.file_name().unwrap().to_str().unwrap();
        if name == "heavy_duty_study.toml" {
            // heavy_duty_study: the heavy_duty_ramp grid as a 30 s Monte Carlo (too long here).
            continue;
        }
        let (r, n) = outcomes(&path);
        println!("  {name}: {r} cells roll, {n} do not");
        assert!(r > 0 && n > 0, "{name}: {r} cells roll, {n} do not");
        checked += 1;
    }
    // The curb trip, heavy_duty_ramp, jeep_launch, passenger_car_fishhook, suv_fishhook,
    // suv_jturn, suv_van_jturn and van_fishhook.
    assert!(checked >= 8, "only {checked} scenarios checked");
}
