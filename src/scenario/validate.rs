//! From files to a [`Scenario`]: read the scenario TOML, its vehicle file and the vehicle's `.tir`
//! file, check every field (reporting every violation, not only the first), fill the defaults of
//! [`defaults`], and build the finalized [`Params`] template.
//!
//! Paths in a scenario are relative to the scenario file's folder; the tire `file` of a vehicle is
//! relative to the vehicle file's folder. Field rules are those documented on the types of
//! [`crate::scenario::file`] and in `docs/scenario.md`; the checks that involve several fields are:
//! the axle order and the Ackermann geometry, drive shares summing to 1, the grid within the
//! vehicle's steering range, the time step against the stiffest wheel-hop mode, positive static
//! loads (the CG between the axles), a gas spring that does not bottom out within its travel limit,
//! and a curb outside the wheels.

use std::path::Path;

use crate::model::params::{maneuver_kind, Params, MAX_TABLE};
use crate::model::road::{
    Amplitudes, Coherence, RoadClass, RoadSpec, RoadSpecError, DEFAULT_N_MAX, DEFAULT_N_MIN,
    ISO_WAVINESS,
};
use crate::scenario::check::{Ck, Rule};
use crate::scenario::common::{INITIAL_LATERAL_SPEED_RULE, INITIAL_ROLL_RATE_RULE};
use crate::scenario::error::ScenarioError;
use crate::scenario::fields::DEG;
use crate::scenario::file::{
    defaults, AmplitudesKind, CoherenceKind, CurbFile, GridAxis, GridFile, InitialFile,
    ManeuverFile, ManeuverKind, RoadFile, RoadKind, RolloverFile, ScenarioFile, SimulationFile,
    SpeedFile, SpeedMode, SteeringRows, VehicleFile, VehicleRef,
};
use crate::scenario::run_rules::static_checks;
use crate::scenario::table::{
    checked_struct, curb_table, initial_table, kinded_struct, maneuver_table, road_table,
    rollover_table, simulation_table, speed_table, Use,
};
use crate::scenario::toml_path;
use crate::scenario::validated::Scenario;
use crate::scenario::vehicle::{vehicle, Vehicle};
use crate::scenario::{param_path, sweep_spec};

use crate::scenario::common::{axis, join_clean, ROLLOVER_ANGLE_RULE};
pub use crate::scenario::common::{
    DT_OMEGA_LIMIT, MAX_GRID_VALUES, MAX_INITIAL_SPEED_MPS, MAX_STEPS,
};

/// Reads, checks and resolves the scenario file at `path`.
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let text = crate::fsio::read_text(path).map_err(|e| {
        ScenarioError::single(&file, "", format!("cannot read the scenario file: {e}"))
    })?;
    from_toml_str(&text, path)
}

/// Checks and resolves scenario `text` as if read from `path` (which names it in messages and
/// anchors its relative paths; it need not exist).
pub fn from_toml_str(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    let file = path.display().to_string();
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let raw: ScenarioFile = toml_path::parse(text, &file).map_err(|v| ScenarioError {
        violations: vec![v],
    })?;

    let mut sc = Ck::new(&file, "");
    let mut vehicle_errors = Vec::new();
    let vehicle = match &raw.vehicle {
        None => {
            sc.push(
                "vehicle",
                "required: a vehicle file path or an inline [vehicle] table",
            );
            None
        }
        Some(VehicleRef::Path(rel)) => {
            let vpath = join_clean(&dir, rel);
            let vfile = vpath.display().to_string();
            match crate::fsio::read_text(&vpath) {
                Err(e) => {
                    sc.push("vehicle", format!("cannot read vehicle file {vfile}: {e}"));
                    None
                }
                Ok(vtext) => match toml_path::parse::<VehicleFile>(&vtext, &vfile) {
                    Err(v) => {
                        vehicle_errors.push(v);
                        None
                    }
                    Ok(vraw) => {
                        let vdir = vpath.parent().map(Path::to_path_buf).unwrap_or_default();
                        let mut vc = Ck::new(&vfile, "");
                        let v = vehicle(&vraw, &mut vc, &vdir, &stem(&vpath), Some(vpath.clone()));
                        vehicle_errors.extend(vc.errs);
                        v
                    }
                },
            }
        }
        Some(VehicleRef::Inline(vraw)) => {
            let mut vc = Ck::new(&file, "vehicle");
            let v = vehicle(vraw, &mut vc, &dir, "vehicle", None);
            vehicle_errors.extend(vc.errs);
            v
        }
    };
    let scenario = scenario(&raw, &mut sc, vehicle.as_ref(), path);
    let mut violations = sc.errs;
    violations.extend(vehicle_errors);
    match scenario {
        Some(s) if violations.is_empty() => Ok(s),
        _ => Err(ScenarioError { violations }),
    }
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

// ---------------------------------------------------------------------------------------------
// Scenario
// ---------------------------------------------------------------------------------------------

fn scenario(raw: &ScenarioFile, ck: &mut Ck, v: Option<&Vehicle>, path: &Path) -> Option<Scenario> {
    let start = ck.count();
    let sim = simulation(raw.simulation.as_ref(), ck);
    let kind = match raw.maneuver.as_ref().map(|m| m.kind) {
        None => {
            ck.push("maneuver", "required field missing: a [maneuver] table");
            None
        }
        Some(None) => {
            ck.push("maneuver.kind", "required field missing");
            None
        }
        Some(Some(k)) => Some(k),
    };
    let man = match (raw.maneuver.as_ref(), kind) {
        (Some(m), Some(k)) => maneuver(
            m,
            k,
            ck,
            v.map(|v| v.swa_max_deg),
            sim.as_ref().map(|s| s.t_end_s),
        ),
        _ => None,
    };
    let grid = grid(raw.grid.as_ref(), kind, ck, v.map(|v| v.swa_max_deg));
    let speed = speed(
        raw.speed.as_ref(),
        ck,
        v.map(|v| v.total_mass_kg),
        sim.as_ref().map(|s| s.gravity_mps2),
    );
    let initial = initial(raw.initial.as_ref(), ck);
    let road = road(raw.road.as_ref(), ck);
    let rollover = rollover(raw.rollover.as_ref(), ck);
    let curb = raw
        .curb
        .as_ref()
        .and_then(|c| curb(c, ck, v.map(|v| v.max_half_track_m)));
    let curb_ok = raw.curb.is_none() || curb.is_some();
    if let (Some(s), Some(v)) = (&sim, v) {
        let (w, i) = v.wheel_hop;
        let dt_max = DT_OMEGA_LIMIT / w;
        if s.dt_s > dt_max {
            ck.push(
                "simulation.dt_s",
                format!(
                    "{} s too large for the tire vertical (wheel-hop) mode of axle[{i}] of the vehicle \
                     (f = {:.1} Hz); use ≤ {} s",
                    s.dt_s,
                    w / (2.0 * std::f64::consts::PI),
                    round_down(dt_max)
                ),
            );
        }
    }
    let (
        Some(sim),
        Some(man),
        Some(grid),
        Some(speed),
        Some(initial),
        Some(road),
        Some(rollover),
        Some(v),
    ) = (sim, man, grid, speed, initial, road, rollover, v)
    else {
        return None;
    };
    if ck.count() > start || !curb_ok {
        return None;
    }

    // Fill the parameters.
    let mut p = v.p;
    sim.assign(&mut p);
    man.assign(&mut p);
    if let Some(k) = man.kind {
        p.maneuver_kind = kind_code(k) as f64;
    }
    let rows = man.table.as_deref().unwrap_or(&[]);
    p.table_len = rows.len() as f64;
    for (k, row) in rows.iter().enumerate() {
        p.table_t_s[k] = row[0];
        p.table_swa_rad[k] = row[1].to_radians();
    }
    p.speed_mode = match speed.mode {
        SpeedMode::Pid => 0.0,
        SpeedMode::Free => 1.0,
    };
    speed.table.assign(&mut p);
    p.pid_kp = speed.kp;
    p.pid_ki = speed.ki;
    p.drive_force_max_n = speed.force_max_n;
    initial.assign(&mut p);
    rollover.assign(&mut p);
    if let (Some(angle), Some(follow)) = (rollover.angle_deg, rollover.follow) {
        p.rollover_angle_rad = DEG * angle;
        p.follow_rollover = if follow { 1.0 } else { 0.0 };
    }
    if let Some(c) = &curb {
        p.curb_active = 1.0;
        c.table.assign(&mut p);
        p.curb_y_m = c.y_m;
    }
    p.road_friction_scale = road.friction_scale;
    if let Err((field, why)) = crate::scenario::overflow::check_finalize(&p) {
        // A vehicle field is the vehicle file's; a scenario field (gravity, curb, …) this file's.
        let vehicle_field = field.starts_with("body.") || field.starts_with("axle[");
        if vehicle_field {
            let mut vk = Ck::new(&v.file, &v.prefix);
            vk.push(&field, why);
            ck.errs.extend(vk.errs);
        } else {
            ck.push(&field, why);
        }
        return None;
    }
    p.finalize();

    let mut vk = Ck::new(&v.file, &v.prefix);
    static_checks(&p, &mut vk);
    if !vk.errs.is_empty() {
        ck.errs.extend(vk.errs);
        return None;
    }
    // Body and curb contact stiffness against dt, as the tire's vertical mode above.
    for (field, why) in crate::scenario::stiffness::contact_violations(&p) {
        if field.starts_with("body.") || field.starts_with("axle[") {
            vk.push(&field, why);
        } else {
            ck.push(&field, why);
        }
    }
    if !vk.errs.is_empty() || ck.count() > start {
        ck.errs.extend(vk.errs);
        return None;
    }

    // The road, now that the load-weighted track is known.
    let road_spec = match &road.spec {
        None => None,
        Some(r) => {
            let mut spec = *r;
            if let Coherence::Coherent { track_width_m } = &mut spec.coherence {
                if *track_width_m == 0.0 {
                    *track_width_m = 2.0 * p.mean_half_track_m;
                }
            }
            if let Err(errors) = spec.validate() {
                for e in errors {
                    ck.push(&format!("road.{}", road_spec_field(&e)), e.to_string());
                }
                return None;
            }
            Some(spec)
        }
    };
    if let Some(spec) = &road_spec {
        p.road_length_m = spec.length_m;
        p.road_dx_m = spec.length_m / spec.points() as f64;
    }
    if !p_is_finite(&p) {
        let mut raw = p;
        raw.finalize();
        let bad = |q: &Params<f64>| {
            let mut t = *q;
            t.finalize();
            !p_is_finite(&t)
        };
        let (field, why) = crate::scenario::overflow::blame(&raw, &bad, "the resolved parameters");
        ck.push(&field, why);
        return None;
    }

    let name = raw.name.clone().unwrap_or_else(|| stem(path));
    let mut resolved = ScenarioFile {
        name: Some(name.clone()),
        description: Some(raw.description.clone().unwrap_or_default()),
        source: Some(raw.source.clone().unwrap_or_default()),
        vehicle: Some(VehicleRef::Inline(Box::new(v.resolved.clone()))),
        grid: Some(GridFile {
            speed_mps: Some(GridAxis::List(grid.0.clone())),
            swa_deg: Some(GridAxis::List(grid.1.clone())),
            axis: None,
        }),
        maneuver: Some(man.resolved()),
        speed: Some(speed.table.resolved()),
        initial: Some(initial.resolved()),
        road: Some(resolved_road(&road, road_spec.as_ref())),
        rollover: Some(rollover.resolved()),
        curb: curb.as_ref().map(|c| c.table.resolved()),
        simulation: Some(sim.resolved()),
        sampling: None,
    };
    // Grid axes over further parameters and Monte Carlo sampling (they resolve against the rest).
    let cx = param_path::Context {
        template: &p,
        vehicle: &v.resolved,
        scenario: &resolved,
        road_gd_n0_m3: road_spec.as_ref().map(|r| r.gd_n0_m3),
    };
    let base_cells = (grid.0.len() * grid.1.len()) as u64;
    let sweep = sweep_spec::sweep_spec(raw, ck, &cx, base_cells)?;
    if let Some(g) = resolved.grid.as_mut() {
        g.axis = sweep.resolved_axes;
    }
    resolved.sampling = sweep.resolved_sampling;
    Some(Scenario {
        name,
        path: path.to_path_buf(),
        description: raw.description.clone().unwrap_or_default(),
        source: raw.source.clone().unwrap_or_default(),
        vehicle_name: v.name.clone(),
        vehicle_path: v.path.clone(),
        tire_path: v.tire_path.clone(),
        template: p,
        swa_max_deg: v.swa_max_deg,
        speeds_mps: grid.0,
        swa_deg: grid.1,
        road: road_spec,
        seed: sim.seed.unwrap_or(defaults::SEED),
        ramp_time_s: man.ramp_time_s,
        axes: sweep.axes,
        sampled: sweep.sampled,
        samples: sweep.samples,
        resolved,
    })
}

/// `x` rounded down to two significant digits (for "use ≤ …" advice).
fn round_down(x: f64) -> f64 {
    let e = 10f64.powf(x.log10().floor() - 1.0);
    (x / e).floor() * e
}

fn p_is_finite(p: &Params<f64>) -> bool {
    let words: &[f64] = bytemuck::cast_slice(std::slice::from_ref(p));
    words.iter().all(|x| x.is_finite())
}

simulation_table! { checked_struct [
    /// The checked `[simulation]` (`seed` with its default filled in).
    struct Simulation: SimulationFile => Params<f64>;
] }

fn simulation(s: Option<&SimulationFile>, ck: &mut Ck) -> Option<Simulation> {
    let Some(s) = s else {
        ck.push(
            "simulation",
            "required field missing: a [simulation] table with t_end_s",
        );
        return None;
    };
    let mut sim = Simulation::check(s, ck, &|n| format!("simulation.{n}"), &mut |_, _| {}).ok()?;
    sim.seed = Some(s.seed.unwrap_or(defaults::SEED));
    let (dt, t_end, settle_max) = (sim.dt_s, sim.t_end_s, sim.settle_max_s);
    if (t_end + settle_max) / dt > MAX_STEPS {
        ck.push(
            "simulation.settle_max_s",
            format!(
                "(t_end_s + settle_max_s) / dt_s = {:.3e} steps; at most {MAX_STEPS:.0e}",
                (t_end + settle_max) / dt
            ),
        );
        return None;
    }
    if t_end <= dt {
        ck.push(
            "simulation.t_end_s",
            format!("must be longer than dt_s = {dt} s, got {t_end}"),
        );
        return None;
    }
    if t_end / dt > MAX_STEPS {
        ck.push(
            "simulation.t_end_s",
            format!(
                "t_end_s / dt_s = {:.3e} steps; at most {MAX_STEPS:.0e}",
                t_end / dt
            ),
        );
        return None;
    }
    Some(sim)
}

maneuver_table! { kinded_struct [
    /// The checked `[maneuver]`: the fields its kind uses (`None`: not used).
    struct Maneuver: ManeuverFile => Params<f64>; kind ManeuverKind;
] }

fn maneuver(
    m: &ManeuverFile,
    kind: ManeuverKind,
    ck: &mut Ck,
    swa_max_deg: Option<f64>,
    t_end_s: Option<f64>,
) -> Option<Maneuver> {
    use ManeuverKind as K;
    let why = format!("by maneuver kind \"{}\"", kind.name());
    let at = |n: &str| format!("maneuver.{n}");
    let mut c = Maneuver::check(m, kind, ck, &at, &why, &mut |name, c, ck| match name {
        "start_s" => {
            if let (Some(s), Some(t)) = (c.start_s, t_end_s) {
                if s >= t {
                    ck.push(
                        "maneuver.start_s",
                        format!("{s} s is not before the end of the simulation (t_end_s = {t} s)"),
                    );
                }
            }
        }
        // `ramp_hold`, `j_turn`: the rate or the ramp time (`fishhook` has its default).
        "rate_dps" if matches!(kind, K::RampHold | K::JTurn) => match (m.rate_dps, m.ramp_time_s) {
            (Some(_), Some(_)) => ck.push(
                "maneuver.ramp_time_s",
                "give either rate_dps or ramp_time_s, not both",
            ),
            (Some(r), None) => {
                c.rate_dps = ck.check("maneuver.rate_dps", r, Maneuver::rule("rate_dps"))
            }
            (None, Some(t)) => {
                c.ramp_time_s = ck.check("maneuver.ramp_time_s", t, Maneuver::rule("ramp_time_s"))
            }
            (None, None) if kind == K::JTurn => c.rate_dps = Some(defaults::J_TURN_RATE_DPS),
            (None, None) => ck.push(
                "maneuver.rate_dps",
                "required field missing: ramp_hold needs rate_dps or ramp_time_s",
            ),
        },
        "table" => match &m.table {
            None => ck.push(
                "maneuver.table",
                "required field missing: rows [t_s, swa_deg]",
            ),
            Some(rows) => {
                let rows = steering_table(rows, ck, swa_max_deg);
                c.table = Some(rows.iter().map(|r| r.to_vec()).collect());
            }
        },
        _ => {}
    })?;
    c.kind = Some(kind);
    Some(c)
}

/// The code of a maneuver kind (`Params::maneuver_kind`).
fn kind_code(kind: ManeuverKind) -> u32 {
    use ManeuverKind as K;
    match kind {
        K::RampHold => maneuver_kind::RAMP_HOLD,
        K::JTurn => maneuver_kind::J_TURN,
        K::Fishhook => maneuver_kind::FISHHOOK,
        K::SineDwell => maneuver_kind::SINE_DWELL,
        K::Table => maneuver_kind::TABLE,
        K::None => maneuver_kind::NONE,
    }
}

fn steering_table(rows: &[Vec<f64>], ck: &mut Ck, swa_max_deg: Option<f64>) -> Vec<[f64; 2]> {
    if !(2..=MAX_TABLE).contains(&rows.len()) {
        ck.push(
            "maneuver.table",
            format!(
                "{} rows given: a table has 2 to {MAX_TABLE} rows",
                rows.len()
            ),
        );
    }
    let mut out = Vec::new();
    let mut prev: Option<f64> = None;
    for (k, row) in rows.iter().enumerate() {
        let at = format!("maneuver.table[{k}]");
        if row.len() != 2 {
            ck.push(
                &at,
                format!("must be [t_s, swa_deg], got {} numbers", row.len()),
            );
            continue;
        }
        let t = ck.check(&format!("{at}[0]"), row[0], Rule::NonNegative);
        let a = ck.check(&format!("{at}[1]"), row[1], Rule::Any);
        if let (Some(t), Some(p)) = (t, prev) {
            if t <= p {
                ck.push(
                    &format!("{at}[0]"),
                    format!("times must be strictly increasing: {t} s after {p} s"),
                );
            }
        }
        if let (Some(a), Some(max)) = (a, swa_max_deg) {
            if a.abs() > max {
                ck.push(
                    &format!("{at}[1]"),
                    format!("{a}° is steering beyond the vehicle's maximum (swa_max_deg = {max})"),
                );
            }
        }
        if let Some(t) = t {
            prev = Some(t);
        }
        if let (Some(t), Some(a)) = (t, a) {
            out.push([t, a]);
        }
    }
    out
}

/// The grid axes: (speeds, steering-wheel angles).
fn grid(
    g: Option<&GridFile>,
    kind: Option<ManeuverKind>,
    ck: &mut Ck,
    swa_max_deg: Option<f64>,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let Some(g) = g else {
        ck.push(
            "grid",
            "required field missing: a [grid] table with speed_mps and swa_deg",
        );
        return None;
    };
    let start = ck.count();
    let launch = kind == Some(ManeuverKind::None);
    // At most half the state sanity bound (`model::sanity`), so a run starts well inside it.
    let v_max = MAX_INITIAL_SPEED_MPS;
    let speed_rule = if launch {
        Rule::Closed(0.0, v_max)
    } else {
        Rule::OpenClosed(0.0, v_max)
    };
    let speeds = match &g.speed_mps {
        None => {
            ck.push("grid.speed_mps", "required field missing");
            None
        }
        Some(a) => axis(a, "grid.speed_mps", ck),
    };
    if let Some(v) = &speeds {
        for x in v {
            if !speed_rule.holds(*x) {
                let why = if launch {
                    String::new()
                } else {
                    " (speed 0 only with maneuver kind \"none\")".to_string()
                };
                ck.push(
                    "grid.speed_mps",
                    format!("must be {}, got {x}{why}", speed_rule.text()),
                );
                break;
            }
        }
    }
    let no_steer = matches!(kind, Some(ManeuverKind::None) | Some(ManeuverKind::Table));
    let swa = match (&g.swa_deg, no_steer) {
        (None, true) => Some(vec![0.0]),
        (None, false) => {
            ck.push("grid.swa_deg", "required field missing");
            None
        }
        (Some(a), _) => axis(a, "grid.swa_deg", ck),
    };
    if let Some(v) = &swa {
        if no_steer && v.iter().any(|x| *x != 0.0) {
            let k = kind.map(|k| k.name()).unwrap_or("");
            ck.push(
                "grid.swa_deg",
                format!(
                    "must be 0 or absent with maneuver kind \"{k}\" (it does not use an amplitude)"
                ),
            );
        }
        if let Some(max) = swa_max_deg {
            let beyond: Vec<String> = v
                .iter()
                .filter(|x| x.abs() > max)
                .map(|x| format!("{x}"))
                .collect();
            if !beyond.is_empty() {
                ck.push(
                    "grid.swa_deg",
                    format!(
                        "{}° is steering beyond the vehicle's maximum (swa_max_deg = {max})",
                        beyond.join("°, ")
                    ),
                );
            }
        }
    }
    if ck.count() > start {
        return None;
    }
    Some((speeds?, swa?))
}

speed_table! { checked_struct [
    /// The checked `[speed]` (the vehicle-dependent defaults: [`SpeedOut`]).
    struct Speed: SpeedFile => Params<f64>;
] }

/// The checked `[speed]` and its values with the defaults that depend on the vehicle.
struct SpeedOut {
    table: Speed,
    mode: SpeedMode,
    kp: f64,
    ki: f64,
    force_max_n: f64,
}

fn speed(
    s: Option<&SpeedFile>,
    ck: &mut Ck,
    mass: Option<f64>,
    g: Option<f64>,
) -> Option<SpeedOut> {
    let empty = SpeedFile::default();
    let s = s.unwrap_or(&empty);
    let mut table = Speed::check(s, ck, &|n| format!("speed.{n}"), &mut |_, _| {}).ok()?;
    // The defaults that depend on the vehicle's mass and the gravity.
    let m = mass?;
    let mode = *table.mode.get_or_insert(SpeedMode::Pid);
    let kp = *table.kp_nspm.get_or_insert(defaults::PID_KP_PER_KG * m);
    let ki = *table.ki_npm.get_or_insert(defaults::PID_KI_PER_KP * kp);
    let force_max_n = *table
        .force_max_n
        .get_or_insert(defaults::FORCE_MAX_PER_WEIGHT * m * g.unwrap_or(defaults::GRAVITY_MPS2));
    Some(SpeedOut {
        table,
        mode,
        kp,
        ki,
        force_max_n,
    })
}

initial_table! { checked_struct [
    /// The checked `[initial]` (every field has a default).
    struct Initial: InitialFile => Params<f64>;
] }

fn initial(i: Option<&InitialFile>, ck: &mut Ck) -> Option<Initial> {
    let empty = InitialFile::default();
    let i = i.unwrap_or(&empty);
    Initial::check(i, ck, &|n| format!("initial.{n}"), &mut |_, _| {}).ok()
}

road_table! { kinded_struct [
    /// The checked `[road]`: the fields its kind uses (`None`: not used).
    struct RoadTable: RoadFile => Params<f64>; kind RoadKind;
] }

struct Road {
    friction_scale: f64,
    /// The generated road (coherent track 0 = to be filled with the vehicle's track).
    spec: Option<RoadSpec>,
    class: Option<RoadClass>,
}

fn road(r: Option<&RoadFile>, ck: &mut Ck) -> Option<Road> {
    let Some(r) = r else {
        return Some(Road {
            friction_scale: defaults::FRICTION_SCALE,
            spec: None,
            class: None,
        });
    };
    // Before the kind's fields, so its message comes first.
    let friction = ck.opt(
        "road.friction_scale",
        r.friction_scale,
        defaults::FRICTION_SCALE,
        RoadTable::rule("friction_scale"),
    );
    if friction.is_none() {
        if let Some(last) = ck.errs.last_mut() {
            last.reason.push_str(
                " (road friction must be > 0; a frictionless road is an API-only setting)",
            );
        }
    }
    let kind = r.kind.unwrap_or(RoadKind::Flat);
    // Only `flat` leaves fields unused.
    let why = "by road kind \"flat\" (set kind = \"iso8608\")";
    let at = |n: &str| format!("road.{n}");
    let c = RoadTable::check(r, kind, ck, &at, why, &mut |name, c, ck| match name {
        // `class` and `gd_n0_m3` (at the place of the second): one of them, or class C.
        "gd_n0_m3" => {
            c.gd_n0_m3 = match (r.class, r.gd_n0_m3) {
                (Some(_), Some(_)) => {
                    ck.push("road.gd_n0_m3", "give either class or gd_n0_m3, not both");
                    None
                }
                (Some(cl), None) => Some(cl.gd_n0()),
                (None, Some(g)) => ck.check("road.gd_n0_m3", g, RoadTable::rule("gd_n0_m3")),
                (None, None) => Some(RoadClass::C.gd_n0()),
            };
            c.class = match (r.class, r.gd_n0_m3) {
                (Some(cl), _) => Some(cl),
                (None, None) => Some(RoadClass::C),
                _ => None,
            };
        }
        "coherence" => c.coherence = Some(r.coherence.unwrap_or(CoherenceKind::Independent)),
        "coherence_track_m" => {
            if c.coherence != Some(CoherenceKind::Coherent) {
                ck.unused(
                    "road.coherence_track_m",
                    &r.coherence_track_m,
                    "unless coherence = \"coherent\"",
                );
            }
            c.coherence_track_m = r.coherence_track_m.and_then(|t| {
                ck.check(
                    "road.coherence_track_m",
                    t,
                    RoadTable::rule("coherence_track_m"),
                )
            });
        }
        "amplitudes" => c.amplitudes = Some(r.amplitudes.unwrap_or(AmplitudesKind::Random)),
        _ => {}
    });
    let (Some(c), Some(friction_scale)) = (c, friction) else {
        return None;
    };
    if kind == RoadKind::Flat {
        return Some(Road {
            friction_scale,
            spec: None,
            class: None,
        });
    }
    let (Some(gd), Some(len), Some(dx), Some(w), Some(n_min), Some(n_max)) = (
        c.gd_n0_m3,
        c.length_m,
        c.dx_m,
        c.waviness,
        c.n_min_cycles_per_m,
        c.n_max_cycles_per_m,
    ) else {
        return None;
    };
    let mut spec = RoadSpec::from_gd(gd, len, dx);
    spec.waviness = w;
    spec.n_min = n_min;
    spec.n_max = n_max;
    spec.coherence = match c.coherence {
        Some(CoherenceKind::Coherent) => Coherence::Coherent {
            track_width_m: c.coherence_track_m.unwrap_or(0.0),
        },
        Some(CoherenceKind::Identical) => Coherence::Identical,
        _ => Coherence::Independent,
    };
    spec.amplitudes = match c.amplitudes {
        Some(AmplitudesKind::Deterministic) => Amplitudes::Deterministic,
        _ => Amplitudes::Random,
    };
    Some(Road {
        friction_scale,
        spec: Some(spec),
        class: c.class,
    })
}

fn road_spec_field(e: &RoadSpecError) -> &'static str {
    match e {
        RoadSpecError::NotPositive { field, .. } => match *field {
            "waviness" => "waviness",
            "length_m" => "length_m",
            "dx_m" => "dx_m",
            "n_min" => "n_min_cycles_per_m",
            "n_max" => "n_max_cycles_per_m",
            "coherence.track_width_m" => "coherence_track_m",
            _ => "kind",
        },
        RoadSpecError::BadGd { .. } => "gd_n0_m3",
        RoadSpecError::EmptyBand { .. } => "n_min_cycles_per_m",
        RoadSpecError::AboveNyquist { .. } => "dx_m",
        RoadSpecError::PointCount { .. } => "length_m",
    }
}

fn resolved_road(r: &Road, spec: Option<&RoadSpec>) -> RoadFile {
    let Some(s) = spec else {
        return RoadFile {
            kind: Some(RoadKind::Flat),
            class: None,
            gd_n0_m3: None,
            waviness: None,
            length_m: None,
            dx_m: None,
            n_min_cycles_per_m: None,
            n_max_cycles_per_m: None,
            coherence: None,
            coherence_track_m: None,
            amplitudes: None,
            friction_scale: Some(r.friction_scale),
        };
    };
    let (coherence, track) = match s.coherence {
        Coherence::Independent => (CoherenceKind::Independent, None),
        Coherence::Identical => (CoherenceKind::Identical, None),
        Coherence::Coherent { track_width_m } => (CoherenceKind::Coherent, Some(track_width_m)),
    };
    RoadFile {
        kind: Some(RoadKind::Iso8608),
        class: r.class,
        gd_n0_m3: if r.class.is_some() {
            None
        } else {
            Some(s.gd_n0_m3)
        },
        waviness: Some(s.waviness),
        length_m: Some(s.length_m),
        dx_m: Some(s.dx_m),
        n_min_cycles_per_m: Some(s.n_min),
        n_max_cycles_per_m: Some(s.n_max),
        coherence: Some(coherence),
        coherence_track_m: track,
        amplitudes: Some(match s.amplitudes {
            Amplitudes::Random => AmplitudesKind::Random,
            Amplitudes::Deterministic => AmplitudesKind::Deterministic,
        }),
        friction_scale: Some(r.friction_scale),
    }
}

rollover_table! { checked_struct [
    /// The checked `[rollover]` (`angle_deg` and `follow` with their defaults filled in).
    struct Rollover: RolloverFile => Params<f64>;
] }

fn rollover(r: Option<&RolloverFile>, ck: &mut Ck) -> Option<Rollover> {
    let empty = RolloverFile {
        angle_deg: None,
        follow: None,
        ttr_warning_s: None,
    };
    let r = r.unwrap_or(&empty);
    let mut angle = None;
    let mut c = Rollover::check(r, ck, &|n| format!("rollover.{n}"), &mut |name, ck| {
        if name == "angle_deg" {
            // 0 (the default) selects the static tip angle.
            let a = r.angle_deg.unwrap_or(0.0);
            angle = if a == 0.0 {
                Some(0.0)
            } else {
                ck.check("rollover.angle_deg", a, ROLLOVER_ANGLE_RULE)
            };
        }
    })
    .ok()?;
    c.angle_deg = Some(angle?);
    c.follow = Some(r.follow.unwrap_or(false));
    Some(c)
}

curb_table! { checked_struct [
    /// The checked `[curb]` (`y_m` checked by hand: [`CheckedCurb`]).
    struct Curb: CurbFile => Params<f64>;
] }

/// A checked curb and its face position.
struct CheckedCurb {
    table: Curb,
    y_m: f64,
}

fn curb(c: &CurbFile, ck: &mut Ck, max_half_track: Option<f64>) -> Option<CheckedCurb> {
    let start = ck.count();
    let mut y = None;
    let table = Curb::check(c, ck, &|n| format!("curb.{n}"), &mut |name, ck| {
        debug_assert_eq!(name, "y_m");
        y = ck.req("curb.y_m", c.y_m, Rule::Any);
        if y == Some(0.0) {
            ck.push(
                "curb.y_m",
                "must be ≠ 0 (negative: a curb on the right, positive: on the left)",
            );
        }
    });
    if let (Some(y), Some(t)) = (y, max_half_track) {
        if y != 0.0 && y.abs() <= t {
            ck.push(
                "curb.y_m",
                format!("the curb at {y} m is inside the wheels (half track {t} m); it must lie outside them"),
            );
        }
    }
    if ck.count() > start {
        return None;
    }
    Some(CheckedCurb {
        table: table.ok()?,
        y_m: y?,
    })
}
