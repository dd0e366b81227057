//! The one-side-lifted phase with friction: the stick/slip pivot of `lifted.rs`
//! (`docs/model.md` §3) on a near-rigid car in quasi-static cornering at several friction levels.

use crate::support::vehicles as common;

use rollsweep::model::contact::{energy, RoadView};
use rollsweep::model::freebody;
use rollsweep::model::params::{maneuver_kind, Params, N_BODY_POINTS};
use rollsweep::model::state::{phase, slot, State};
use rollsweep::model::step::{curb_force, evaluate_and_switch, initial_state, step};

const G: f64 = 9.81;

/// The test car made near-rigid: springs and bar ×1000, tires ×100.
fn near_rigid(friction: f64) -> Params<f64> {
    let mut p = common::car();
    for a in p.axles.iter_mut() {
        a.spring_rate_npm *= 1000.0;
        a.arb_nmprad *= 1000.0;
        a.tire_vertical_stiffness_npm *= 100.0;
        a.tire_vertical_damping_nspm *= 100.0;
        a.damper_bump_nspm *= 30.0;
        a.damper_rebound_nspm *= 30.0;
    }
    p.road_friction_scale = friction;
    p.maneuver_kind = maneuver_kind::RAMP_HOLD as f64;
    p.swa_amplitude_rad = 600f64.to_radians();
    p.swa_max_rad = 700f64.to_radians();
    p.steer_rate_rps = 5f64.to_radians();
    p.steer_start_s = 0.5;
    p.init_speed_mps = 20.0;
    p.speed_target_mps = 20.0;
    p.speed_mode = 0.0;
    p.drive_force_max_n = 20_000.0;
    p.dt_s = 2.5e-4;
    p.finalize();
    p
}

#[derive(Debug, Default)]
struct Cornering {
    /// a_y/g of the last road-contact step before the lift-off, if any.
    lift_off_ay: Option<f64>,
    /// Max over the lifted phase of N / (M (g + |u r|/2)) (the rigid-body bound, §3.5).
    n_bound_ratio: f64,
    /// Max pivot normal force over the lifted phase, / M g.
    n_max: f64,
    /// Min forward speed over the run, m/s.
    u_min: f64,
    /// Max |a_y| over the run, m/s².
    ay_max: f64,
    rolled: bool,
    lifted_steps: usize,
}

fn corner(friction: f64) -> Cornering {
    let p = near_rigid(friction);
    let road = RoadView::flat();
    let mut st = initial_state(&p);
    let m = p.total_mass_kg;
    let mut out = Cornering {
        u_min: f64::INFINITY,
        ..Default::default()
    };
    let mut last_contact_ay = 0.0;
    let mut t_lift = None;
    for _ in 0..(60.0 / p.dt_s) as usize {
        step(&p, &road, &mut st);
        if t_lift.is_some() || st.phase() != phase::CONTACT {
            out.u_min = out.u_min.min(st.y[slot::U]);
            out.ay_max = out.ay_max.max(st.ay.abs());
        }
        match st.phase() {
            phase::CONTACT => last_contact_ay = st.ay,
            phase::LIFTED => {
                if out.lift_off_ay.is_none() {
                    out.lift_off_ay = Some(last_contact_ay / G);
                    t_lift = Some(st.t);
                }
                out.lifted_steps += 1;
                let n = st.pivot_normal();
                let ur = (st.y[slot::U] * st.y[slot::R]).abs();
                out.n_bound_ratio = out.n_bound_ratio.max(n / (m * (G + 0.5 * ur)));
                out.n_max = out.n_max.max(n / (m * G));
            }
            _ => {}
        }
        if st.phase() == phase::ROLLED {
            out.rolled = true;
            break;
        }
        if let Some(t0) = t_lift {
            if st.t > t0 + 5.0 {
                break;
            }
        }
    }
    out
}

#[test]
fn quasi_static_cornering_of_a_near_rigid_car_stays_bounded_at_every_friction_level() {
    let probe = near_rigid(1.0);
    let ssf = probe.mean_half_track_m / probe.total_cg_height_m;
    for friction in [1.0, 2.0, 3.0, 5.0] {
        let c = corner(friction);
        println!("friction ×{friction}: {c:?} (SSF {ssf:.4})");
        // μ: the tire's nominal peak |PDY1·LMUY| × the friction scale (it falls with load).
        let mu = (probe.tire.pdy1 * probe.tire.lmuy).abs() * friction;
        let Some(lift) = c.lift_off_ay else {
            // ×1: the peak friction at the outer tires' load (0.85 at twice the nominal load)
            // is below T/(2h) = 1.19: the car slides out and never lifts.
            assert!(mu < ssf, "×{friction}: no lift-off although μ > T/(2h)");
            continue;
        };
        assert!(c.u_min > 0.0, "×{friction}: forward speed changed sign");
        // The rigid-body bound (docs/model.md §3.5): N ≤ N_hinge ≤ M (g + |u r|/2).
        assert!(
            c.n_bound_ratio <= 1.0 + 1e-9,
            "×{friction}: N above M(g + |u r|/2)"
        );
        assert!(
            c.ay_max < mu * G,
            "×{friction}: |a_y| {} above μ g = {}",
            c.ay_max,
            mu * G
        );
        assert!(
            (lift - ssf).abs() < 0.03 * ssf,
            "×{friction}: lift-off at a_y/g = {lift}, T/(2h) = {ssf}"
        );
        assert!(
            c.rolled,
            "×{friction}: beyond its tip limit the car must roll over"
        );
    }
}

// ---- energy through every switch map -------------------------------------------------------

/// Static tip angle and radius of pivot side `s` (the rigid, static configuration).
fn static_tip(p: &Params<f64>, s: f64) -> (f64, f64) {
    let dy = s * p.total_cg_lateral_m + p.mean_half_track_m;
    let h = p.total_cg_height_m;
    (dy.atan2(h), (dy * dy + h * h).sqrt())
}

/// The frozen phase-1 configuration's energy at rest (what touch-down restores at α = α_td).
fn locked_energy(p: &Params<f64>, st: &State<f64>) -> f64 {
    let mut y = st.y;
    for k in [slot::V, slot::R, slot::PHI_D, slot::ZS_D, slot::TH_D] {
        y[k] = 0.0;
    }
    for i in 0..p.axle_count() {
        y[slot::zu_d(i)] = 0.0;
        y[slot::phiu_d(i)] = 0.0;
    }
    energy(p, &y)
}

/// Mechanical energy of the state in its phase (forward speed 0, no yaw), J, relative to static
/// equilibrium: road contact `contact::energy`; lifted and free body: the frozen configuration's
/// energy + gravity of the rigid motion since the pose α_td + kinetic + contact springs.
fn phase_energy(p: &Params<f64>, st: &State<f64>) -> f64 {
    let m = p.total_mass_kg;
    let y = &st.y;
    match st.phase() {
        phase::CONTACT => energy(p, y),
        phase::LIFTED => {
            let (s, r, th) = (st.pivot_side, st.pivot_radius_m, st.pivot_inertia);
            let (al, ald) = (y[slot::ALPHA], y[slot::ALPHA_D]);
            let vgy = y[slot::V] + s * r * al.cos() * ald;
            let vgz = -r * al.sin() * ald;
            locked_energy(p, st)
                + m * G * r * (al.cos() - st.pivot_alpha_touch.cos())
                + 0.5 * m * (vgy * vgy + vgz * vgz)
                + 0.5 * th * ald * ald
        }
        _ => {
            let s = st.pivot_side;
            let (_, r_st) = static_tip(p, s);
            let z_ref = r_st * st.pivot_alpha_touch.cos();
            let e = locked_energy(p, st)
                + m * G * (y[slot::FB_Z] - z_ref)
                + 0.5 * m * (y[slot::FB_VY].powi(2) + y[slot::FB_VZ].powi(2))
                + 0.5 * p.rigid_roll_inertia_kgm2 * y[slot::FB_W].powi(2);
            e + contact_spring_energy(p, y)
        }
    }
}

/// [`near_rigid_conservative`] with the tires' own damping back on (friction still off), so a
/// landing's bounce decays and the rigid pivot can take over.
fn near_rigid_damped_tires() -> Params<f64> {
    let mut p = near_rigid_conservative();
    for a in p.axles.iter_mut() {
        a.tire_vertical_damping_nspm = near_rigid(0.0).axles[0].tire_vertical_damping_nspm;
    }
    p
}

/// The near-rigid car with every dissipation off: no dampers, tire damping, friction, rolling
/// resistance or curb; elastic body contacts; standing (u = 0).
fn near_rigid_conservative() -> Params<f64> {
    let mut p = near_rigid(0.0);
    for a in p.axles.iter_mut() {
        a.damper_bump_nspm = 0.0;
        a.damper_rebound_nspm = 0.0;
        a.tire_vertical_damping_nspm = 0.0;
    }
    p.rolling_resistance = 0.0;
    p.curb_active = 0.0;
    p.body_contact_restitution = 1.0;
    p.maneuver_kind = maneuver_kind::NONE as f64;
    p.init_speed_mps = 0.0;
    p.speed_target_mps = 0.0;
    p.speed_mode = 1.0;
    p.dt_s = 1e-4;
    p.finalize();
    p
}

/// Runs `st` for `t` s; returns every switch "from→to" with its energy change across the map and
/// the worst drift within a phase, both relative to `e_ref`.
fn energy_through_switches(
    p: &Params<f64>,
    mut st: State<f64>,
    t: f64,
    e_ref: f64,
) -> (Vec<(String, f64)>, f64) {
    let road = RoadView::flat();
    let mut maps: Vec<(String, f64)> = Vec::new();
    let mut drift: f64 = 0.0;
    let mut e_start = phase_energy(p, &st);
    for _ in 0..(t / p.dt_s) as usize {
        let mut probe = st;
        let before = phase_energy(p, &probe);
        let from = probe.phase();
        if evaluate_and_switch(p, &road, &mut probe) {
            let after = phase_energy(p, &probe);
            let name = format!("{}→{}", phase::name(from), phase::name(probe.phase()));
            maps.push((name, (after - before) / e_ref));
            e_start = after;
        } else {
            drift = drift.max((before - e_start).abs() / e_ref);
        }
        step(p, &road, &mut st);
        if st.phase() == phase::ROLLED {
            break;
        }
    }
    (maps, drift)
}

/// Road contact moving as a rigid rotation `omega` about the right contact line (the test car's
/// roll centres share one height, so the phase-1 coordinates represent it exactly).
fn rigid_rotation_start(p: &Params<f64>, omega: f64) -> State<f64> {
    rolling_towards(p, 1.0, omega)
}

#[test]
fn energy_is_conserved_through_lift_off_touch_down_and_take_off() {
    // Lift-off and touch-down: a rigid roll rotation about the right wheels, below the tip
    // boundary, so the car lifts, falls back and touches down.
    let p = near_rigid_conservative();
    let st = rigid_rotation_start(&p, 1.0);
    let e0 = phase_energy(&p, &st);
    let (maps, drift) = energy_through_switches(&p, st, 1.5, e0);
    println!(
        "lift-off/touch-down: E0 = {e0:.2} J, drift within phases {drift:.2e}, maps: {maps:?}"
    );
    assert!(drift < 1e-3, "energy drift within a phase {drift:.2e}");
    assert_eq!(maps[0].0, "contact→lifted");
    assert_eq!(maps[1].0, "lifted→contact");
    for (n, de) in &maps[..2] {
        assert!(
            de.abs() < 5e-3,
            "{n}: energy changed by {:.3} %",
            100.0 * de
        );
    }
    // Take-off: falling back so fast that the pivot unloads (N < 0) — lifted → airborne; with
    // the free body's wheel lines at the tread centre and on the shoulder of 205 mm wide tires
    // (a 205/60R15's section width; docs/model.md §4.1).
    for width in [0.0, 0.205] {
        let p = falling_back_fast(width);
        let st = initial_state(&p);
        let e0 = phase_energy(&p, &st);
        let (maps, _) = energy_through_switches(&p, st, 1.0, e0);
        println!("take-off (tire width {width} m): E0 = {e0:.2} J, maps: {maps:?}");
        assert_eq!(maps[0].0, "lifted→airborne");
        assert!(
            maps[0].1.abs() < 5e-3,
            "take-off (tire width {width} m): {:.3} %",
            100.0 * maps[0].1
        );
    }
}

/// The conservative near-rigid car lifted 10° and falling back at 4.5 rad/s, so fast that the
/// pivot unloads (a take-off), with tires `width` m wide (0: wheel lines at the tread centre).
fn falling_back_fast(width: f64) -> Params<f64> {
    let mut p = near_rigid_conservative();
    p.init_roll_rad = 10f64.to_radians();
    p.init_roll_rate_rps = -4.5;
    for a in p.axles.iter_mut() {
        a.tire_section_width_m = width;
    }
    p.finalize();
    p
}

/// Energy of the side's wheel-line tire spring pressed `d` into the road (stiffness only), J.
fn wheel_spring_energy(p: &Params<f64>, d: f64) -> f64 {
    let k: f64 = p.axles[..p.axle_count()]
        .iter()
        .map(|a| a.tire_vertical_stiffness_npm * a.tires_per_side)
        .sum();
    0.5 * k * d * d
}

/// Energy stored in the free body's ground contacts, J: the wheel lines' tire springs and the
/// body corners' Lankarani–Nikravesh potential.
fn contact_spring_energy(p: &Params<f64>, y: &[f64; slot::N_DYN]) -> f64 {
    let mut e = 0.0;
    for k in 0..N_BODY_POINTS {
        let bp = &p.body_points[k];
        if bp.active <= 0.0 {
            continue;
        }
        let d = (-freebody::point(p, y, k).1).max(0.0);
        if bp.is_wheel > 0.0 {
            e += wheel_spring_energy(p, d);
        } else {
            let n = p.body_contact_exponent;
            e += p.body_contact_stiffness * d.powf(n + 1.0) / (n + 1.0);
        }
    }
    e
}

/// Deepest wheel-line penetration of a free-body state, m (0 when no wheel line touches).
fn wheel_depth(p: &Params<f64>, st: &State<f64>) -> f64 {
    (0..N_BODY_POINTS)
        .filter(|&k| p.body_points[k].is_wheel > 0.0 && p.body_points[k].active > 0.0)
        .map(|k| -freebody::point(p, &st.y, k).1)
        .fold(0.0, f64::max)
}

#[test]
fn a_compliant_landing_conserves_energy() {
    // Take-off, flight and landing with every dissipation off: the landing wheel line is the
    // side's tires (an undamped spring here), so the landing stores and returns the impact energy
    // (docs/model.md §1.3, compliant landing) — no map removes it. With the wheel lines at the
    // tread centre and on the shoulder of 205 mm wide tires (docs/model.md §4.1).
    for width in [0.0, 0.205] {
        compliant_landing_conserves_energy(width);
    }
}

fn compliant_landing_conserves_energy(width: f64) {
    let p = falling_back_fast(width);
    let road = RoadView::flat();
    let st0 = initial_state(&p);
    let e0 = phase_energy(&p, &st0);
    let (maps, drift) = energy_through_switches(&p, st0, 1.0, e0);
    // The same run again for the landing itself: how deep the tires went while airborne.
    let mut st = st0;
    let (mut depth_max, mut spring_max) = (0.0f64, 0.0f64);
    for _ in 0..(1.0 / p.dt_s) as usize {
        step(&p, &road, &mut st);
        if st.phase() == phase::AIRBORNE {
            let d = wheel_depth(&p, &st);
            depth_max = depth_max.max(d);
            spring_max = spring_max.max(wheel_spring_energy(&p, d));
        }
    }
    println!(
        "compliant landing (tire width {width} m): E0 = {e0:.1} J, maps {maps:?}, drift \
         {drift:.2e}, deepest wheel line {:.2} mm storing {spring_max:.1} J",
        1e3 * depth_max
    );
    assert_eq!(maps[0].0, "lifted→airborne");
    assert!(depth_max > 0.0, "the wheels never touched the road");
    assert!(
        spring_max > 0.01 * e0,
        "the landing stored only {spring_max} J of {e0} J"
    );
    assert!(drift < 5e-3, "energy drift {:.3} %", 100.0 * drift);
    for (n, de) in &maps {
        assert!(
            de.abs() < 5e-3,
            "{n}: energy changed by {:.3} %",
            100.0 * de
        );
    }
}

#[test]
fn a_settled_landing_hands_over_to_the_pivot_without_a_jump() {
    // The same take-off and landing with the tires' damping on (friction still off): the bounce
    // decays and the rigid pivot takes over at a turning point of the wheel line whose tire force
    // matches the pivot's normal force (step::landing_settled). The map then changes neither the
    // kinetic energy (the pivot's normal speed is ~0) nor the contact force beyond the stated
    // tolerance; the only energy change is the exchange of the tire's stored ½Kδ² for the rigid
    // pivot's CG rise M g δ.
    let mut p = near_rigid_damped_tires();
    p.init_roll_rad = 10f64.to_radians();
    p.init_roll_rate_rps = -4.5;
    p.finalize();
    let road = RoadView::flat();
    let mut st = initial_state(&p);
    let e0 = phase_energy(&p, &st);
    let m = p.total_mass_kg;
    for _ in 0..(3.0 / p.dt_s) as usize {
        let mut probe = st;
        let before = phase_energy(&p, &probe);
        if probe.phase() == phase::AIRBORNE && evaluate_and_switch(&p, &road, &mut probe) {
            if probe.phase() != phase::LIFTED {
                break;
            }
            let d = wheel_depth(&p, &st);
            let after = phase_energy(&p, &probe);
            let expected = m * G * d - wheel_spring_energy(&p, d);
            let k = (0..N_BODY_POINTS)
                .filter(|&k| {
                    let bp = &p.body_points[k];
                    bp.is_wheel > 0.0 && bp.active > 0.0 && bp.y_m.signum() == -probe.pivot_side
                })
                .last()
                .unwrap();
            let (_, pz, _, vz) = freebody::point(&p, &st.y, k);
            let f_wheel = freebody::wheel_line_normal(&p, -pz, -vz);
            let mut next = probe;
            step(&p, &road, &mut next);
            println!(
                "hand-over at t {:.4} s: δ {:.3} mm, v_n {vz:.4} m/s, tire {f_wheel:.0} N, \
                 pivot {:.0} N; E {before:.2} → {after:.2} J (ΔE {:.3} J, M g δ − ½Kδ² {expected:.3} J, \
                 E0 {e0:.1} J)",
                st.t,
                1e3 * d,
                next.pivot_normal(),
                after - before,
            );
            assert!(
                ((after - before) - expected).abs() < 1e-3 * e0,
                "hand-over changed the energy by {} J, expected {expected} J",
                after - before
            );
            assert!((after - before).abs() < 5e-3 * e0);
            assert!(
                (next.pivot_normal() - f_wheel).abs()
                    <= (rollsweep::model::step::LANDING_FORCE_TOLERANCE + 0.01) * f_wheel,
                "contact force {f_wheel} N → {} N",
                next.pivot_normal()
            );
            return;
        }
        step(&p, &road, &mut st);
    }
    panic!("the landing never handed over to the pivot");
}

// ---- chatter and the curb law across the switches -----------------------------------------

/// Phase switches of a run, as (time, from, to).
fn switches(p: &Params<f64>, road: &RoadView<f64>, t_end: f64) -> Vec<(f64, u32, u32)> {
    crate::support::phase_switches(p, road, initial_state(p), (t_end / p.dt_s) as usize)
}

#[test]
fn a_near_threshold_run_switches_phase_at_most_five_times_without_chatter() {
    // The test car (dampers and tire damping on) released lifted just below and just above its
    // boundary — Eger's eq. 24 on a frictionless road, the hinge boundary with a gripping tire —
    // at several angles. A fall-back is one touch-down plus at most one wheel hop (lift-off and
    // touch-down again); a rollover is one switch.
    let mut min_contact = f64::INFINITY;
    let mut max_switches = 0;
    for grip in [false, true] {
        let mut p = common::car();
        if grip {
            p.road_friction_scale = 5.0;
            p.tire.lky = 20.0;
            p.init_speed_mps = 2.0;
            p.dt_s = 2.5e-4;
        } else {
            p.road_friction_scale = 0.0;
        }
        for phi0 in [5.0f64, 20.0, 35.0] {
            let alpha = p.tip_angle_rad - phi0.to_radians();
            let args = (
                p.total_mass_kg,
                p.rigid_roll_inertia_kgm2,
                p.tip_radius_m,
                G,
                alpha,
            );
            let wc = if grip {
                rollsweep::model::boundary::critical_roll_rate_no_slip(
                    args.0, args.1, args.2, args.3, args.4,
                )
            } else {
                rollsweep::model::boundary::critical_roll_rate(
                    args.0, args.1, args.2, args.3, args.4,
                )
            };
            // ±1 % around Eger's boundary; ±3 % around the hinge one (a gripping tire is a hinge
            // only once its slip has built up: tipping_boundary_without_slip_is_the_hinge_boundary
            // holds it to ±2 %).
            let factors: &[f64] = if grip {
                &[0.9, 0.97, 1.03]
            } else {
                &[0.9, 0.97, 0.99, 1.01, 1.03]
            };
            for &f in factors {
                p.init_roll_rad = phi0.to_radians();
                p.init_roll_rate_rps = f * wc;
                p.finalize();
                let sw = switches(&p, &RoadView::flat(), 4.0);
                let rolled = sw.iter().any(|s| s.2 == phase::ROLLED);
                println!(
                    "grip {grip} φ0 {phi0}°, ω0 = {f}·ω_crit: rolled {rolled}, {} switches {sw:?}",
                    sw.len()
                );
                // No chatter: after a touch-down the wheels stay down for at least 60 ms (the
                // issue's lifted → contact → lifted within 60 ms), and a run switches at most 5
                // times in 4 s (a fall-back with two rebounds of the lightly damped tires).
                for w in sw.windows(2) {
                    if w[0].2 == phase::CONTACT {
                        min_contact = min_contact.min(w[1].0 - w[0].0);
                    }
                }
                max_switches = max_switches.max(sw.len());
                assert!(sw.len() <= 5, "φ0 {phi0}, {f}: {} phase switches", sw.len());
                assert_eq!(
                    rolled,
                    f > 1.0,
                    "φ0 {phi0}, {f}: wrong side of the boundary"
                );
            }
        }
    }
    println!("shortest stay in road contact after a touch-down {min_contact:.3} s, most switches {max_switches}");
    assert!(
        min_contact >= 0.06,
        "chatter: back to lifted {min_contact} s after a touch-down"
    );
}

/// One phase switch of a run with the curb force just before it and just after its map, at the same
/// instant: (t, from, to, before N, after N).
type CurbSwitch = (f64, u32, u32, f64, f64);

/// Every phase switch of `p`'s run (flat road, until rolled or `t_end`), with the curb force
/// across it.
fn curb_switches(p: &Params<f64>, t_end: f64) -> Vec<CurbSwitch> {
    let road = RoadView::flat();
    let mut st = initial_state(p);
    let mut out = Vec::new();
    for _ in 0..(t_end / p.dt_s) as usize {
        let mut probe = st;
        let before = curb_force(p, &road, &probe);
        let from = probe.phase();
        if evaluate_and_switch(p, &road, &mut probe) {
            let after = curb_force(p, &road, &probe);
            out.push((st.t, from, probe.phase(), before, after));
        }
        step(p, &road, &mut st);
        if st.phase() == phase::ROLLED {
            break;
        }
    }
    out
}

/// Relative change of the curb force across a switch, `|after − before| / max(|before|, |after|)`
/// (0 when no curb force acts on either side).
fn curb_change(sw: &CurbSwitch) -> f64 {
    let scale = sw.3.abs().max(sw.4.abs());
    if scale > 0.0 {
        (sw.4 - sw.3).abs() / scale
    } else {
        0.0
    }
}

fn curb_trip(v_lat: f64) -> Params<f64> {
    let sc = rollsweep::scenario::load(std::path::Path::new("scenarios/eger_curb_trip.toml"))
        .expect("scenario");
    let mut p = sc.params_for(0.0, 0.0);
    p.init_lateral_speed_mps = v_lat;
    p.finalize();
    p
}

#[test]
fn curb_force_is_continuous_across_every_switch_of_the_curb_trip() {
    // The bundled curb trip over its severity grid (3.0–6.0 m/s), its nominal 6.5 m/s and 8 m/s:
    // the curb force changes by at most 1 % across every phase switch (docs/model.md §3.6).
    // Measured before the one-curb-law fix: 2.0 % (4.5 m/s) to 6.8 % (8 m/s) at lift-off,
    // 3.7–4.4 % at take-off, 1.9–2.1 % at landing.
    let mut speeds: Vec<f64> = (0..=60).map(|k| 3.0 + 0.05 * k as f64).collect();
    speeds.extend([6.5, 8.0]);
    let mut switches = 0;
    for v in speeds {
        let p = curb_trip(-v);
        let sw = curb_switches(&p, p.t_end_s);
        assert!(!sw.is_empty(), "{v} m/s: no phase switch");
        switches += sw.len();
        let worst = sw.iter().map(curb_change).fold(0.0, f64::max);
        let loaded = sw.iter().filter(|s| s.3 != 0.0 || s.4 != 0.0).count();
        println!(
            "{v:.2} m/s: {} switches, {loaded} with the curb loaded, worst curb-force change {:.3} %",
            sw.len(),
            100.0 * worst
        );
        for s in &sw {
            assert!(
                curb_change(s) <= 0.01,
                "{v} m/s, t {:.3} {}→{}: curb {:.1} N → {:.1} N",
                s.0,
                phase::name(s.1),
                phase::name(s.2),
                s.3,
                s.4
            );
        }
    }
    assert!(switches > 0);
}

/// The curb trip's car released lifted at `phi0_deg` of roll, rolling at `f` times the critical
/// rate, sliding at `v` m/s, its curb 3 mm inside the deepest curb point of the lifted start
/// (y_P + e_i − h_c sin φ0 = −t_i − h_c sin φ0).
fn lifted_against_the_curb(v: f64, phi0_deg: f64, f: f64) -> Params<f64> {
    let mut p = curb_trip(v);
    p.init_roll_rad = phi0_deg.to_radians();
    p.finalize();
    let alpha = p.tip_angle_rad - p.init_roll_rad;
    p.init_roll_rate_rps = f * rollsweep::model::boundary::critical_roll_rate(
        p.total_mass_kg,
        p.rigid_roll_inertia_kgm2,
        p.tip_radius_m,
        G,
        alpha,
    );
    let deepest = (0..p.axle_count())
        .map(|i| -p.axles[i].half_track_m - p.curb_height_m * p.init_roll_rad.sin())
        .fold(f64::INFINITY, f64::min);
    p.curb_y_m = deepest - 0.003;
    p.finalize();
    p
}

#[test]
fn curb_force_is_continuous_when_the_car_tips_against_the_curb() {
    // The curb trip's car released lifted (φ0, ω0 around Eger's boundary), its loaded wheels 3 mm
    // from the curb and sliding into it: the lifted → free-body maps (take-off, rollover) and the
    // landings act with the curb loaded. At most 1 % change across every switch.
    let mut loaded = 0;
    let mut worst: f64 = 0.0;
    for phi0 in [5.0f64, 15.0, 30.0] {
        for f in [0.8, 0.95, 1.05, 1.2] {
            for v in [-0.3, -1.0] {
                let p = lifted_against_the_curb(v, phi0, f);
                for s in curb_switches(&p, 3.0) {
                    let what = format!(
                        "φ0 {phi0}°, ω0 {f}·ω_c, {v} m/s: t {:.3} {}→{}: curb {:.1} N → {:.1} N",
                        s.0,
                        phase::name(s.1),
                        phase::name(s.2),
                        s.3,
                        s.4
                    );
                    if s.3 != 0.0 || s.4 != 0.0 {
                        loaded += 1;
                        worst = worst.max(curb_change(&s));
                        println!("{what}");
                    }
                    assert!(curb_change(&s) <= 0.01, "{what}");
                }
            }
        }
    }
    println!(
        "{loaded} switches with the curb loaded, worst change {:.3} %",
        100.0 * worst
    );
    assert!(loaded >= 10, "only {loaded} switches with the curb loaded");
}

// The landing is compliant: the wheel line touches the road as the free body's tire contact, with no
// map, and the hand-over to the pivot (if any) happens at P's normal speed ≈ 0. With the plastic
// landing this case jumped 0 N → 1969 N at 1.05·ω_c, 0 → 1345 N at 1.2·ω_c. (Within the landing the
// curb force follows the contact dynamics: up to 5.4 kN per 1 ms step at 0.95·ω_c, no map.)
#[test]
fn curb_force_is_continuous_across_a_landing_against_the_curb() {
    let road = RoadView::flat();
    let mut landed_loaded = 0;
    for f in [0.95, 1.05, 1.2] {
        let p = lifted_against_the_curb(-2.0, 15.0, f);
        let sw = curb_switches(&p, 3.0);
        // The landing itself: steps in the air with a wheel line pressed into the road while the
        // curb is loaded, and the largest step-to-step change of the curb force there.
        let mut st = initial_state(&p);
        let (mut loaded_landing_steps, mut prev, mut worst_step) = (0, None::<f64>, 0.0f64);
        for _ in 0..(3.0 / p.dt_s) as usize {
            step(&p, &road, &mut st);
            if st.phase() == phase::ROLLED {
                break;
            }
            let fc = curb_force(&p, &road, &st);
            if st.phase() == phase::AIRBORNE && freebody::wheel_contact(&p, &st.y) != 0.0 {
                if fc != 0.0 {
                    loaded_landing_steps += 1;
                }
                if let Some(f0) = prev {
                    worst_step = worst_step.max((fc - f0).abs());
                }
                prev = Some(fc);
            } else {
                prev = None;
            }
        }
        println!(
            "{f}·ω_c: {loaded_landing_steps} steps landed on the wheels with the curb loaded, \
             largest step-to-step curb change there {worst_step:.1} N; switches {:?}",
            sw.iter()
                .map(|s| format!(
                    "{:.3} {}→{} {:.1}→{:.1} N",
                    s.0,
                    phase::name(s.1),
                    phase::name(s.2),
                    s.3,
                    s.4
                ))
                .collect::<Vec<_>>()
        );
        landed_loaded += loaded_landing_steps;
        for s in sw {
            assert!(
                curb_change(&s) <= 0.01,
                "{f}: t {:.3} {}→{}: curb {:.1} N → {:.1} N",
                s.0,
                phase::name(s.1),
                phase::name(s.2),
                s.3,
                s.4
            );
        }
    }
    // Measured: at 0.95·ω_c the wheels land with the curb loaded (6 steps) and the car then tips
    // in the air; at 1.05 and 1.2·ω_c it tips before the wheels touch with the curb loaded.
    assert!(landed_loaded > 0, "no landing with the curb loaded");
}

#[test]
fn the_curb_trip_near_its_critical_severity_switches_phase_at_most_four_times() {
    // Near the critical impact (4.0–4.8 m/s, the critical one lies at 4.35–4.40 m/s) a run lifts
    // off once the curb contact has opened and then either falls back (touch-down, at most one
    // rebound lift-off and touch-down: 4 switches) or rolls (lift-off, possibly take-off,
    // rollover: ≤ 3). No chatter: after a touch-down the wheels stay down at least 60 ms.
    // Measured: at most 4 switches, the shortest stay in road contact after a touch-down 0.328 s
    // (4.35 m/s; 0.422 s while touch-down restored the frozen configuration); before the rule that a side falling back onto the road does not lift off,
    // 6–8 switches 1 ms apart at 3.0–4.35 m/s.
    let mut most = 0;
    let mut shortest = f64::INFINITY;
    for k in 0..=16 {
        let v = 4.0 + 0.05 * k as f64;
        let p = curb_trip(-v);
        let sw = curb_switches(&p, p.t_end_s);
        most = most.max(sw.len());
        for w in sw.windows(2) {
            if w[0].2 == phase::CONTACT {
                shortest = shortest.min(w[1].0 - w[0].0);
            }
        }
        let names: Vec<_> = sw
            .iter()
            .map(|s| format!("{:.3} {}→{}", s.0, phase::name(s.1), phase::name(s.2)))
            .collect();
        println!("{v:.2} m/s: {names:?}");
        assert!(sw.len() <= 4, "{v} m/s: {} switches", sw.len());
    }
    println!(
        "most switches {most}, shortest stay in road contact after a touch-down {shortest:.3} s"
    );
    assert!(
        shortest >= 0.06,
        "chatter: back to lifted {shortest} s after a touch-down"
    );
}

// ---- a landing from the air into road contact ---------------------------------------------

/// Absolute mechanical energy of a standing run (u = 0), J: gravity of the absolute CG height,
/// each model's own tire law (road contact: `½ k d²` of its tires; free body: `½ K δ²` of its wheel
/// lines), the springs relative to static, kinetic energy. Lifted: the frozen configuration's
/// stored energy (its tires and springs, locked) plus gravity and kinetic energy of the rigid
/// body. Road contact and the frozen configuration via `contact::energy` (relative to static),
/// shifted by its static value `M g h + Σ ½ k d₀²`.
fn absolute_energy(p: &Params<f64>, st: &State<f64>) -> f64 {
    let m = p.total_mass_kg;
    let mut c = m * G * p.total_cg_height_m;
    for a in &p.axles[..p.axle_count()] {
        let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
        for load in [a.static_tire_load_left_n, a.static_tire_load_right_n] {
            c += 0.5 * load * load / k;
        }
    }
    let y = &st.y;
    // The frozen configuration at rest: its stored energy less its gravity, and its CG height.
    let rv = rollsweep::model::step::rigid_view(p, y, st.pivot_side);
    let stored = locked_energy(p, st) - m * G * rv.z_g + c;
    match st.phase() {
        phase::CONTACT => energy(p, y) + c,
        phase::LIFTED => {
            let (s, r, th) = (st.pivot_side, st.pivot_radius_m, st.pivot_inertia);
            let (al, ald) = (y[slot::ALPHA], y[slot::ALPHA_D]);
            let vgy = y[slot::V] + s * r * al.cos() * ald;
            let vgz = -r * al.sin() * ald;
            stored + m * G * r * al.cos() + 0.5 * m * (vgy * vgy + vgz * vgz) + 0.5 * th * ald * ald
        }
        _ => {
            // The locked configuration's springs (its tires are the wheel lines here).
            let mut tires = 0.0;
            let road = RoadView::flat();
            for i in 0..p.axle_count() {
                let a = &p.axles[i];
                let k = a.tire_vertical_stiffness_npm * a.tires_per_side;
                for left in [true, false] {
                    let d = rollsweep::model::contact::tire_deflection(p, y, &road, i, left);
                    tires += 0.5 * k * d.max(0.0).powi(2);
                }
            }
            let e = stored - tires
                + m * G * y[slot::FB_Z]
                + 0.5 * m * (y[slot::FB_VY].powi(2) + y[slot::FB_VZ].powi(2))
                + 0.5 * p.rigid_roll_inertia_kgm2 * y[slot::FB_W].powi(2);
            e + contact_spring_energy(p, y)
        }
    }
}

/// Total tire load of the state's start-of-step evaluation, N: the recorded tire loads (road
/// contact, lifted) or the wheel lines' normal forces (free body).
fn total_tire_load(p: &Params<f64>, st: &State<f64>) -> f64 {
    let mut probe = *st;
    let road = RoadView::flat();
    evaluate_and_switch(p, &road, &mut probe);
    st_load(p, st, &probe)
}

fn st_load(p: &Params<f64>, st: &State<f64>, recorded: &State<f64>) -> f64 {
    if st.phase() == phase::AIRBORNE {
        return (0..N_BODY_POINTS)
            .filter(|&k| p.body_points[k].is_wheel > 0.0 && p.body_points[k].active > 0.0)
            .map(|k| {
                let (_, pz, _, vz) = freebody::point(p, &st.y, k);
                freebody::wheel_line_normal(p, -pz, -vz)
            })
            .sum();
    }
    recorded.fz[..2 * p.axle_count()].iter().sum()
}

/// Elastic tire load of a road-contact state, N: `Σ k max(d, 0)` over its tires (the part of the
/// load the deflections set; the tire dampers add `c ḋ`).
fn elastic_tire_load(p: &Params<f64>, y: &[f64; slot::N_DYN]) -> f64 {
    let road = RoadView::flat();
    let mut f = 0.0;
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        for left in [true, false] {
            let d = rollsweep::model::contact::tire_deflection(p, y, &road, i, left);
            f += a.tire_vertical_stiffness_npm * a.tires_per_side * d.max(0.0);
        }
    }
    f
}

#[test]
fn a_landing_from_the_air_hands_over_to_road_contact_without_a_jump() {
    // The near-rigid car with every dissipation off but the tires' damping (without it the
    // landing bounces on and never settles onto the pivot), released 10 mm above the road at 20°
    // of roll turning at 1 rad/s towards its right wheels: it lands on the right wheel line,
    // settles onto the pivot, falls back and touches down into road contact. The landing freezes
    // the actual configuration (step::freeze_landed_configuration) and touch-down moves it to the
    // pivot's normal force: the inner tires just touch and the outer tires carry N, so the
    // elastic tire load starts where the lifted pivot's normal force was.
    let mut p = near_rigid_damped_tires();
    p.init_roll_rad = 20f64.to_radians();
    p.init_roll_rate_rps = 1.0;
    p.init_height_m = 0.01;
    p.finalize();
    let road = RoadView::flat();
    let mut st = initial_state(&p);
    // Energy above the static rest state (road contact at rest: all slots zero).
    let rest = absolute_energy(&p, &State::default());
    let e0 = absolute_energy(&p, &st) - rest;
    let mut maps = Vec::new();
    let mut k_delta = 0.0;
    for _ in 0..(1.0 / p.dt_s) as usize {
        let mut probe = st;
        let from = probe.phase();
        let before = absolute_energy(&p, &probe);
        let load_before = total_tire_load(&p, &probe);
        if evaluate_and_switch(&p, &road, &mut probe) {
            let after = absolute_energy(&p, &probe);
            let to = probe.phase();
            if to == phase::CONTACT {
                // The lifted side's (left, s = +1) deepest tire just touches.
                let road = RoadView::flat();
                let deepest = (0..p.axle_count())
                    .map(|i| {
                        rollsweep::model::contact::tire_deflection(
                            &p,
                            &probe.y,
                            &road,
                            i,
                            probe.pivot_side > 0.0,
                        )
                    })
                    .fold(f64::MIN, f64::max);
                println!("touch-down: deepest inner tire deflection {deepest:.3e} m");
                assert!(deepest.abs() < 1e-9, "inner tire deflection {deepest} m");
            }
            let load_after = if to == phase::CONTACT {
                elastic_tire_load(&p, &probe.y)
            } else {
                total_tire_load(&p, &probe)
            };
            println!(
                "t {:.4} s {}→{}: E {before:.3} → {after:.3} J (ΔE {:.3} J = {:.2e} E0), tire \
                 load {load_before:.1} → {load_after:.1} N (elastic after a touch-down)",
                st.t,
                phase::name(from),
                phase::name(to),
                after - before,
                (after - before) / e0
            );
            if to == phase::LIFTED {
                k_delta = freebody::wheel_line_normal(&p, wheel_depth(&p, &st), 0.0);
            }
            maps.push((from, to, (after - before) / e0, load_before, load_after));
            if to == phase::CONTACT {
                break;
            }
        }
        step(&p, &road, &mut st);
    }
    println!(
        "E0 (above static rest) {e0:.1} J, weight {:.0} N",
        p.total_weight_n
    );
    let n = maps.len();
    assert!(n >= 2, "no landing into road contact: {maps:?}");
    assert_eq!(
        (maps[n - 2].0, maps[n - 2].1),
        (phase::AIRBORNE, phase::LIFTED)
    );
    assert_eq!(
        (maps[n - 1].0, maps[n - 1].1),
        (phase::LIFTED, phase::CONTACT)
    );
    for m in &maps[n - 2..] {
        assert!(
            m.2.abs() < 5e-3,
            "energy changed by {:.3} % at {m:?}",
            100.0 * m.2
        );
    }
    // The landing: the wheel line's load → the pivot's, within the hand-over's tolerance.
    let (f_wheel, n_land) = (maps[n - 2].3, maps[n - 2].4);
    assert!(
        (f_wheel - n_land).abs()
            <= (rollsweep::model::step::LANDING_FORCE_TOLERANCE + 0.01) * n_land,
        "landing: wheel line {f_wheel} N, pivot {n_land} N"
    );
    // Touch-down: the landing's configuration moved rigidly to the pivot's normal force at
    // touch-down (docs/model.md §1.4 (g)) — the inner tires just touching, the outer ones
    // carrying N, not the wheel line's K δ of the hand-over 67 ms earlier (nor, as the frozen
    // static configuration did, the whole weight on both sides).
    let (n_td, elastic) = (maps[n - 1].3, maps[n - 1].4);
    println!(
        "touch-down: tires {elastic:.1} N, landing's K δ {k_delta:.1} N, pivot at touch-down \
         {n_td:.1} N, weight {:.1} N",
        p.total_weight_n
    );
    assert!(
        (elastic - n_td).abs() <= 1e-6 * n_td,
        "touch-down: tires {elastic} N, the pivot's N {n_td} N"
    );
}

#[test]
fn the_landing_configuration_meets_its_two_conditions_on_every_bundled_vehicle_kind() {
    // docs/model.md (1.8): from the static configuration, the rigid move leaves the lifted side's
    // deepest tire at deflection 0 and the loaded side's tires carrying the requested force — on
    // the two-axle test car and on the three-axle heavy-duty truck (different stiffness and static
    // deflection per axle), both pivot sides, loads from half to twice the weight.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let truck = rollsweep::scenario::load(&root.join("heavy_duty_ramp.toml"))
        .unwrap()
        .params_for(10.0, 500.0);
    let road = RoadView::flat();
    for (name, p) in [
        ("car", near_rigid(1.0)),
        ("car, soft tires", common::car()),
        ("truck", truck),
    ] {
        for s in [1.0, -1.0] {
            for (share, other) in [(0.5, 0.0), (1.0, 0.0), (2.0, 0.0), (0.7, 0.3), (1.2, 0.1)] {
                let force = share * p.total_weight_n;
                let force_other = other * p.total_weight_n;
                let mut y = initial_state(&p).y;
                let d_phi = rollsweep::model::step::freeze_landed_configuration(
                    &p,
                    &road,
                    &mut y,
                    s,
                    force,
                    force_other,
                    0.0,
                );
                let defl = |i: usize, left: bool| {
                    rollsweep::model::contact::tire_deflection(&p, &y, &road, i, left)
                };
                let n = p.axle_count();
                let deepest = (0..n).map(|i| defl(i, s > 0.0)).fold(f64::MIN, f64::max);
                let side_load = |left: bool| -> f64 {
                    (0..n)
                        .map(|i| {
                            let a = &p.axles[i];
                            a.tire_vertical_stiffness_npm
                                * a.tires_per_side
                                * defl(i, left).max(0.0)
                        })
                        .sum()
                };
                let (loaded, other_load) = (side_load(s < 0.0), side_load(s > 0.0));
                println!(
                    "{name}, s {s}, {share} W / {other} W: Δφ {:.4}°, deepest inner {deepest:.2e} \
                     m, loaded side {loaded:.1} N of {force:.1} N, other {other_load:.1} N of \
                     {force_other:.1} N",
                    d_phi.to_degrees()
                );
                assert!(s * d_phi > 0.0, "rolls towards the loaded side");
                if other == 0.0 {
                    assert!(deepest.abs() < 1e-9, "{name}: inner tire at {deepest} m");
                } else {
                    assert!(
                        (other_load - force_other).abs() < 1e-6 * force_other,
                        "{name}: other side {other_load} N, wanted {force_other} N"
                    );
                }
                assert!(
                    (loaded - force).abs() < 1e-6 * force,
                    "{name}: {loaded} N, wanted {force} N"
                );
            }
        }
    }
}

/// Road contact moving as a rigid rotation `omega` (> 0 towards side `s`: right side down for
/// s = +1) about the contact line of side `s`, standing, no maneuver.
fn rolling_towards(p: &Params<f64>, s: f64, omega: f64) -> State<f64> {
    let mut st = initial_state(p);
    let (mut y_p, mut lever) = (0.0, 0.0);
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let share = rollsweep::model::lifted::axle_share(p, i);
        y_p += share * (-s * a.half_track_m);
        lever += share * a.roll_centre_height_m;
    }
    let w = s * omega;
    st.y[slot::V] = -w * lever;
    st.y[slot::PHI_D] = w;
    st.y[slot::ZS_D] = -w * y_p;
    for i in 0..p.axle_count() {
        st.y[slot::phiu_d(i)] = w;
        st.y[slot::zu_d(i)] = -w * y_p;
    }
    st
}

/// One touch-down (lifted → road contact) as the map leaves it.
#[derive(Debug)]
struct TouchDown {
    t: f64,
    /// Pivot side s.
    s: f64,
    /// The pivot's normal force of the lifted start-of-step evaluation, N.
    n: f64,
    /// The frozen configuration's loaded-side elastic load (what touch-down restored before), N.
    frozen: f64,
    /// After the map: loaded side's recorded tire load (elastic + damping), its elastic load, the
    /// lifted side's recorded and elastic load, N.
    loaded: f64,
    loaded_elastic: f64,
    lifted: f64,
    lifted_elastic: f64,
    /// The lifted side's deepest tire deflection after the map and the one the map keeps (the
    /// frozen configuration's, a clear one closed by the overshoot past α_td up to 0), m.
    deepest: f64,
    gap_lifted: f64,
    /// The rigid move Δφ (rad) and the roll and CG jumps lifted pose → restored pose (rad, m).
    d_phi: f64,
    roll_jump: f64,
    cg_jump: (f64, f64),
    /// The lifted pose's overshoot past α_td within the step, rad.
    overshoot: f64,
    /// Energy change across the map (`phase_energy`), J.
    d_e: f64,
}

/// Side loads of a road-contact state: (recorded by its start-of-step evaluation, elastic) for the
/// left and the right side, N.
fn side_loads(p: &Params<f64>, st: &State<f64>) -> [(f64, f64); 2] {
    let road = RoadView::flat();
    let mut probe = *st;
    evaluate_and_switch(p, &road, &mut probe);
    let mut out = [(0.0, 0.0); 2];
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        for (side, left) in [(0, true), (1, false)] {
            let d = rollsweep::model::contact::tire_deflection(p, &st.y, &road, i, left);
            out[side].0 += probe.fz[2 * i + side];
            out[side].1 += a.tire_vertical_stiffness_npm * a.tires_per_side * d.max(0.0);
        }
    }
    out
}

/// Runs `st` for `t_end` s and returns its touch-downs, and for each lift-off the total tire load
/// of the last road-contact evaluation and the pivot's normal force of the first lifted one, N.
fn touch_downs(
    p: &Params<f64>,
    mut st: State<f64>,
    t_end: f64,
) -> (Vec<TouchDown>, Vec<(f64, f64)>) {
    let road = RoadView::flat();
    let (mut tds, mut lifts) = (Vec::new(), Vec::new());
    for _ in 0..(t_end / p.dt_s) as usize {
        let mut probe = st;
        let from = probe.phase();
        let before = phase_energy(p, &probe);
        if evaluate_and_switch(p, &road, &mut probe) {
            let to = probe.phase();
            if from == phase::LIFTED && to == phase::CONTACT {
                let s = st.pivot_side;
                let (al, r) = (st.y[slot::ALPHA], st.pivot_radius_m);
                let (yg_l, zg_l) = (st.y[slot::Y] + s * r * al.sin(), r * al.cos());
                let roll_l = rollsweep::model::lifted::body_roll(&st, &st.y);
                let rv = rollsweep::model::step::rigid_view(p, &probe.y, s);
                let loads = side_loads(p, &probe);
                // s = +1: the left side is lifted.
                let (ld, lf) = if s > 0.0 {
                    (loads[1], loads[0])
                } else {
                    (loads[0], loads[1])
                };
                let frozen = side_loads(p, &{
                    let mut c = st;
                    c.phase = phase::CONTACT as f64;
                    c
                })[if s > 0.0 { 1 } else { 0 }]
                .1;
                let deepest_of = |y: &[f64; slot::N_DYN]| {
                    (0..p.axle_count())
                        .map(|i| {
                            rollsweep::model::contact::tire_deflection(p, y, &road, i, s > 0.0)
                        })
                        .fold(f64::MIN, f64::max)
                };
                // The move is rigid: every roll by Δφ, every heave by one Δz.
                let (dphi, dz) = (
                    probe.y[slot::PHI] - st.y[slot::PHI],
                    probe.y[slot::ZS] - st.y[slot::ZS],
                );
                for i in 0..p.axle_count() {
                    assert!((probe.y[slot::phiu(i)] - st.y[slot::phiu(i)] - dphi).abs() < 1e-12);
                    assert!((probe.y[slot::zu(i)] - st.y[slot::zu(i)] - dz).abs() < 1e-12);
                }
                tds.push(TouchDown {
                    t: st.t,
                    s,
                    n: probe.pivot_normal(),
                    frozen,
                    loaded: ld.0,
                    loaded_elastic: ld.1,
                    lifted: lf.0,
                    lifted_elastic: lf.1,
                    deepest: deepest_of(&probe.y),
                    gap_lifted: (0..p.axle_count())
                        .map(|i| {
                            let d = rollsweep::model::contact::tire_deflection(
                                p,
                                &st.y,
                                &road,
                                i,
                                s > 0.0,
                            );
                            let lever = p.axles[i].half_track_m + p.mean_half_track_m;
                            d.max((d + (al - st.pivot_alpha_touch) * lever).min(0.0))
                        })
                        .fold(f64::MIN, f64::max),
                    d_phi: probe.y[slot::PHI] - st.y[slot::PHI],
                    roll_jump: probe.y[slot::PHI] - roll_l,
                    cg_jump: (probe.y[slot::Y] + rv.y_g - yg_l, rv.z_g - zg_l),
                    overshoot: s * (st.pivot_alpha_touch - al),
                    d_e: phase_energy(p, &probe) - before,
                });
            } else if from == phase::CONTACT && to == phase::LIFTED {
                let l = side_loads(p, &st);
                let mut q = probe;
                evaluate_and_switch(p, &road, &mut q);
                lifts.push((l[0].0 + l[1].0, q.pivot_normal()));
            }
        }
        step(p, &road, &mut st);
        if st.phase() == phase::ROLLED {
            break;
        }
    }
    (tds, lifts)
}

/// A vehicle standing, no maneuver, on a flat road.
fn standing(mut p: Params<f64>) -> Params<f64> {
    p.maneuver_kind = maneuver_kind::NONE as f64;
    p.init_speed_mps = 0.0;
    p.speed_target_mps = 0.0;
    p.speed_mode = 1.0;
    p.curb_active = 0.0;
    p.finalize();
    p
}

#[test]
fn touch_down_hands_the_pivots_normal_force_to_the_tires() {
    // docs/model.md §1.4 (g): at touch-down the frozen configuration is moved rigidly so that the
    // loaded side's tires carry the pivot's normal force N and the lifted side's deepest tire just
    // touches. Each vehicle starts in road contact rolling towards one side at a fraction of its
    // critical roll rate, lifts off, falls back and touches down (both sides).
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let scenario = |f: &str| {
        rollsweep::scenario::load(&root.join(f))
            .unwrap()
            .params_for(0.0, 0.0)
    };
    let vehicles = [
        ("near-rigid car", standing(near_rigid(1.0)), 0.0),
        (
            "BMW 320i",
            standing(scenario("passenger_car_fishhook.toml")),
            0.0,
        ),
        (
            "8-axle truck",
            standing(scenario("heavy_duty_ramp.toml")),
            0.0,
        ),
    ];
    for (name, p, _) in &vehicles {
        let wc = rollsweep::model::boundary::critical_roll_rate(
            p.total_mass_kg,
            p.rigid_roll_inertia_kgm2,
            p.tip_radius_m,
            p.gravity_mps2,
            p.tip_angle_rad,
        );
        for s in [1.0, -1.0] {
            let mut seen = 0;
            let mut worst = (0.0f64, 0.0f64, 0.0f64);
            for f in [0.6, 0.8, 0.9, 1.0, 1.1, 1.2] {
                let (tds, lifts) = touch_downs(p, rolling_towards(p, s, f * wc), 4.0);
                for (load, n) in &lifts {
                    println!(
                        "{name} s {s} {f}·ω_c: lift-off tire load {load:.1} N → pivot N {n:.1} N"
                    );
                }
                for td in &tds {
                    // Small-angle move (1.9): outer deflections + s t̄ Δφ − Δz, inner − s t̄ Δφ − Δz;
                    // the inner deepest keeps its gap (≤ 0), the outer load goes to N.
                    let k_out: f64 = p.axles[..p.axle_count()]
                        .iter()
                        .map(|a| a.tire_vertical_stiffness_npm * a.tires_per_side)
                        .sum();
                    let pred = td.s * (td.n - td.frozen) / k_out / (2.0 * p.mean_half_track_m);
                    println!(
                        "{name} s {s} {f}·ω_c: t {:.4} N {:.1} frozen {:.1} loaded {:.1} \
                         (elastic {:.1}) lifted side {:.1} (elastic {:.1e}) deepest {:.1e} \
                         lifted pose's gap {:.2} mm; Δφ {:.3} mrad, overshoot {:.3} mrad, roll \
                         jump {:.3} mrad (small-angle {:.3}), CG jump ({:.2}, {:.2}) mm, \
                         ΔE {:.3} J",
                        td.t,
                        td.n,
                        td.frozen,
                        td.loaded,
                        td.loaded_elastic,
                        td.lifted,
                        td.lifted_elastic,
                        td.deepest,
                        1e3 * td.gap_lifted,
                        1e3 * td.d_phi,
                        1e3 * td.overshoot,
                        1e3 * td.roll_jump,
                        1e3 * pred,
                        1e3 * td.cg_jump.0,
                        1e3 * td.cg_jump.1,
                        td.d_e
                    );
                    // The loaded side's elastic load is the pivot's N (the Newton solve converged);
                    // the lifted side's deepest tire keeps its deflection (clear after these
                    // lift-offs, its gap closed by the overshoot past α_td up to touching), so
                    // that side starts unloaded.
                    assert!(
                        (td.loaded_elastic - td.n).abs() <= 1e-6 * td.n,
                        "{name}: tires {} N, pivot {} N",
                        td.loaded_elastic,
                        td.n
                    );
                    assert!(
                        (td.deepest - td.gap_lifted).abs() < 1e-9,
                        "{name}: inner tire at {} m, lifted pose {} m",
                        td.deepest,
                        td.gap_lifted
                    );
                    assert!(
                        td.gap_lifted <= 0.0 && td.lifted_elastic < 1e-6 * td.n,
                        "{name}: {td:?}"
                    );
                    // The loaded side's recorded load adds its tire dampers at the rigid
                    // rotation's speeds (the contact points near P barely move): within 2 %.
                    assert!(
                        (td.loaded - td.n).abs() <= 0.02 * td.n,
                        "{name}: loaded side {} N, pivot {} N",
                        td.loaded,
                        td.n
                    );
                    // The residual pose jump (lifted pose → restored configuration) is the rigid
                    // turn about the lifted side's deepest tire that takes the loaded side from its
                    // frozen load to N: at most the load change over the softest axle's tires, over
                    // the track, up to second order in the overshoot past α_td (0.01 mrad).
                    let (k_min, t_min) =
                        p.axles[..p.axle_count()]
                            .iter()
                            .fold((f64::MAX, f64::MAX), |(k, t), a| {
                                (
                                    k.min(a.tire_vertical_stiffness_npm * a.tires_per_side),
                                    t.min(a.half_track_m),
                                )
                            });
                    let move_bound = (td.n - td.frozen).abs() / k_min / (2.0 * t_min);
                    assert!((td.roll_jump - (td.d_phi - td.overshoot)).abs() < 1e-9);
                    assert!(
                        td.roll_jump.abs() <= move_bound + 1e-5,
                        "{name}: roll jump {} rad, bound {move_bound}",
                        td.roll_jump
                    );
                    let r = p.tip_radius_m + p.mean_half_track_m;
                    let cg = td.cg_jump.0.hypot(td.cg_jump.1);
                    let cg_bound = r * (move_bound + 1e-5);
                    assert!(cg <= cg_bound, "{name}: CG jump {cg} m, bound {cg_bound} m");
                    worst.0 = worst.0.max((td.loaded - td.n).abs() / td.n);
                    worst.1 = worst.1.max(td.roll_jump.abs());
                    worst.2 = worst.2.max(cg);
                    seen += 1;
                }
            }
            println!(
                "{name} s {s}: {seen} touch-downs, loaded side's recorded load within {:.2} % of N, \
                 roll jump ≤ {:.3} mrad, CG jump ≤ {:.2} mm",
                100.0 * worst.0,
                1e3 * worst.1,
                1e3 * worst.2
            );
            assert!(seen > 0, "{name} s {s}: no touch-down");
        }
    }
}
