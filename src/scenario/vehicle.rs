//! Vehicle validation: body, tire (`.tir` file, preset or inline coefficients), axles, the
//! cross-axle rules (order, Ackermann geometry from the unsteered axles, drive shares) and the
//! static-equilibrium checks on the finalized parameters.

use std::path::{Path, PathBuf};

use crate::model::params::{spring_kind, AxleParams, Params, MAX_AXLES};
use crate::model::tire::TireCoeffs;
use crate::scenario::check::{Ck, Rule};
use crate::scenario::common::join_clean;
use crate::scenario::file::{
    defaults, AxleFile, BodyFile, SpringKind, SuspensionFile, TireFile, VehicleFile,
};
use crate::scenario::run_rules::{
    rim_rules, road_wheel_angle_rule, roll_centre_rule, roof_rule, static_checks, wheel_hop_omega,
};
use crate::scenario::table::{axle_table, body_table, checked_struct, suspension_table};
use crate::scenario::tir::{parse_tir, TirError};

/// A checked vehicle: its part of the parameters (not finalized) and its resolved file.
pub(crate) struct Vehicle {
    pub(crate) file: String,
    pub(crate) prefix: String,
    pub(crate) name: String,
    pub(crate) path: Option<PathBuf>,
    pub(crate) tire_path: Option<PathBuf>,
    pub(crate) p: Params<f64>,
    pub(crate) resolved: VehicleFile,
    pub(crate) swa_max_deg: f64,
    pub(crate) total_mass_kg: f64,
    /// Stiffest wheel-hop mode: (ω rad/s, axle index).
    pub(crate) wheel_hop: (f64, usize),
    pub(crate) max_half_track_m: f64,
}

pub(crate) fn vehicle(
    raw: &VehicleFile,
    ck: &mut Ck,
    dir: &Path,
    default_name: &str,
    path: Option<PathBuf>,
) -> Option<Vehicle> {
    let start = ck.count();
    let mut p = Params::<f64>::default();
    let mut resolved = VehicleFile {
        name: Some(raw.name.clone().unwrap_or_else(|| default_name.to_string())),
        description: Some(raw.description.clone().unwrap_or_default()),
        source: Some(raw.source.clone().unwrap_or_default()),
        body: None,
        tire: None,
        axle: None,
    };

    let (tire, tire_path) = match &raw.tire {
        None => {
            ck.push(
                "tire",
                "required field missing: a [tire] table (file, preset or coefficients)",
            );
            (None, None)
        }
        Some(t) => tire_coeffs(t, ck, dir),
    };
    if let Some(t) = &tire {
        resolved.tire = Some(TireFile::from_coeffs(t));
    }

    let body = match &raw.body {
        None => {
            ck.push("body", "required field missing: a [body] table");
            None
        }
        Some(b) => Some(body_fields(b, ck)),
    };

    let axles_raw: &[AxleFile] = raw.axle.as_deref().unwrap_or(&[]);
    let count_ok = match raw.axle.as_ref().map(Vec::len) {
        None => {
            ck.push("axle", "required field missing: 2 to 8 [[axle]] tables");
            false
        }
        Some(n) if !(2..=MAX_AXLES).contains(&n) => {
            ck.push(
                "axle",
                format!(
                    "{n} axle{} given: a vehicle has 2 to {MAX_AXLES} axles",
                    if n == 1 { "" } else { "s" }
                ),
            );
            false
        }
        _ => true,
    };
    let tire_k = tire.map(|t| t.vertical_stiffness).unwrap_or(0.0);
    let tire_c = tire.map(|t| t.vertical_damping).unwrap_or(0.0);
    let axles: Vec<Option<AxleOut>> = axles_raw
        .iter()
        .enumerate()
        .map(|(i, a)| axle_fields(a, i, ck, tire.is_some(), tire_k, tire_c))
        .collect();

    // Cross-axle rules (with a valid axle count only: they would repeat that error).
    let all_axles: Option<Vec<AxleOut>> = if count_ok {
        axles.iter().cloned().collect()
    } else {
        None
    };
    let mut ordered = true;
    if let Some(ax) = &all_axles {
        for i in 1..ax.len() {
            if ax[i].a.x_m >= ax[i - 1].a.x_m {
                ordered = false;
                ck.push(
                    &format!("axle[{i}].x_m"),
                    format!(
                        "axles must be listed front to rear: x_m = {} is not behind axle[{}] (x_m = {})",
                        ax[i].a.x_m,
                        i - 1,
                        ax[i - 1].a.x_m
                    ),
                );
            }
        }
        if let Some(first) = ax.first() {
            if !first.steered {
                ck.push(
                    "axle[0].steered",
                    "the first axle must be steered (the steering ratio refers to its road-wheel angle)",
                );
            }
        }
    }
    // The CG height as checked so far (also when another body field failed).
    let cg_height_so_far = match &body {
        Some(Ok(b)) => Some(b.cg_height_m),
        Some(Err(partial)) => partial.cg_height_m,
        None => None,
    };
    if let (Some(ax), Some(h)) = (&all_axles, cg_height_so_far) {
        for (i, a) in ax.iter().enumerate() {
            if let Some(v) = roll_centre_rule(i, &a.a, h) {
                ck.push(&v.field(), v.to_string());
            }
        }
    }
    let mut ackermann = vec![0.0; axles_raw.len()];
    let mut shares = vec![0.0; axles_raw.len()];
    if let (Some(ax), true) = (&all_axles, ordered) {
        ackermann_ratios(ax, ck, &mut ackermann);
        drive_shares(ax, ck, &mut shares);
    }

    if ck.count() > start {
        return None;
    }
    let (Some(ax), Some(Ok(b)), Some(tire)) = (all_axles, body, tire) else {
        unreachable!("a vehicle without violations has its body, tire and axles");
    };
    let n = ax.len();

    let max_half_track = ax.iter().map(|a| a.a.half_track_m).fold(0.0, f64::max);
    let max_wheel_radius = ax.iter().map(|a| a.a.wheel_radius_m).fold(0.0, f64::max);
    let cg_height = b.cg_height_m;
    let half_width = b.half_width_m.unwrap_or(max_half_track);
    let sill = b.sill_height_m.unwrap_or(max_wheel_radius);
    let roof = b.roof_height_m.unwrap_or(2.0 * cg_height);
    let roof_half_width = b.roof_half_width_m.unwrap_or(half_width);
    p.body_bottom_height_m = sill;
    p.body_roof_height_m = roof;
    if let Some(v) = roof_rule(&p) {
        ck.push(&v.field(), v.to_string());
    }
    let swa_max = b.swa_max_deg;
    if let Some(v) = road_wheel_angle_rule(swa_max, b.steering_ratio) {
        // On the file the steering-wheel angle is named (either field may be changed here; a
        // run, which cannot vary `swa_max_deg`, names `body.steering_ratio`).
        ck.push("body.swa_max_deg", v.to_string());
    }
    if ck.count() > start {
        return None;
    }

    p.n_axles = n as f64;
    b.assign(&mut p);
    // The body fields the table marks `none` or `derived`.
    p.swa_max_rad = swa_max.to_radians();
    p.body_half_width_m = half_width;
    p.roof_half_width_m = roof_half_width;
    p.tire = tire;
    let cg_x = b.cg_x_m;
    let mut total_mass = p.sprung_mass_kg;
    let mut wheel_hop = (0.0, 0);
    let mut resolved_axles = Vec::with_capacity(n);
    for (i, a) in ax.iter().enumerate() {
        let mut ap = a.a;
        ap.x_m = a.a.x_m - cg_x;
        ap.ackermann_ratio = ackermann[i];
        ap.drive_share = shares[i];
        p.axles[i] = ap;
        total_mass += ap.unsprung_mass_kg;
        let w = wheel_hop_omega(&ap);
        if w > wheel_hop.0 {
            wheel_hop = (w, i);
        }
        resolved_axles.push(resolved_axle(a, ackermann[i], shares[i]));
    }
    resolved.body = Some(BodyFile {
        half_width_m: Some(half_width),
        sill_height_m: Some(sill),
        roof_height_m: Some(roof),
        roof_half_width_m: Some(roof_half_width),
        ..b.resolved()
    });
    resolved.axle = Some(resolved_axles);

    // Static loads and gas-spring equilibrium, with standard gravity (the scenario's gravity is
    // checked again once known; it scales the loads and cannot change their signs).
    let mut trial = p;
    trial.gravity_mps2 = defaults::GRAVITY_MPS2;
    // Every derived value finite, else the input that overflowed it is named.
    for i in 0..n {
        let bad = |q: &Params<f64>| !wheel_hop_omega(&q.axles[i]).is_finite();
        if bad(&trial) {
            let (field, why) = crate::scenario::overflow::blame(
                &trial,
                &bad,
                &format!("the wheel-hop frequency of axle[{i}]"),
            );
            ck.push(&field, why);
        }
    }
    if ck.count() > start {
        return None;
    }
    if let Err((field, why)) = crate::scenario::overflow::check_finalize(&trial) {
        ck.push(&field, why);
        return None;
    }
    trial.finalize();
    static_checks(&trial, ck);
    if ck.count() > start {
        return None;
    }

    Some(Vehicle {
        file: ck.file.clone(),
        prefix: ck.prefix.clone(),
        name: resolved.name.clone().unwrap_or_default(),
        path,
        tire_path,
        p,
        resolved,
        swa_max_deg: swa_max,
        total_mass_kg: total_mass,
        wheel_hop,
        max_half_track_m: max_half_track,
    })
}

fn tire_coeffs(
    t: &TireFile,
    ck: &mut Ck,
    dir: &Path,
) -> (Option<TireCoeffs<f64>>, Option<PathBuf>) {
    let start = ck.count();
    let mut tire_path = None;
    let base = match (&t.file, &t.preset) {
        (Some(_), Some(_)) => {
            ck.push("tire", "give either `file` or `preset`, not both");
            None
        }
        (Some(rel), None) => {
            let path = join_clean(dir, rel);
            let shown = path.display().to_string();
            match crate::fsio::read_text(&path) {
                Err(e) => {
                    ck.push("tire.file", format!("cannot read tire file {shown}: {e}"));
                    None
                }
                Ok(text) => match parse_tir(&text, &shown) {
                    Ok(c) => {
                        tire_path = Some(path);
                        Some(c)
                    }
                    Err(TirError::Several { errors, .. }) => {
                        for e in errors {
                            ck.push("tire.file", e.to_string());
                        }
                        None
                    }
                    Err(e) => {
                        ck.push("tire.file", e.to_string());
                        None
                    }
                },
            }
        }
        (None, Some(name)) => match name.as_str() {
            "pac2002_example" => Some(TireCoeffs::<f64>::pac2002_example()),
            other => {
                ck.push(
                    "tire.preset",
                    format!(
                        "unknown preset `{other}` (known: {})",
                        defaults::TIRE_PRESETS.join(", ")
                    ),
                );
                None
            }
        },
        (None, None) => {
            for (name, given, default) in t.coefficients() {
                if given.is_none() && default.is_none() {
                    ck.push(
                        &format!("tire.{name}"),
                        "required field missing (the tire has no `file` or `preset`)",
                    );
                }
            }
            Some(TireFile::base_coeffs())
        }
    };
    for (name, given, _) in t.coefficients() {
        if let Some(x) = given {
            ck.check(&format!("tire.{name}"), x, Rule::Any);
        }
    }
    // No base without a message above.
    let Some(mut c) = base.filter(|_| ck.count() == start) else {
        return (None, None);
    };
    t.apply_to(&mut c);
    // Ranges the Magic Formula needs (as the `.tir` reader checks them).
    let given = |name: &str| {
        t.coefficients()
            .iter()
            .any(|(n, g, _)| *n == name && g.is_some())
    };
    let ranges: [(&str, f64, Rule); 7] = [
        ("fnomin", c.fnomin, Rule::Positive),
        ("unloaded_radius", c.unloaded_radius, Rule::Positive),
        ("lfzo", c.lfzo, Rule::Positive),
        ("pcy1", c.pcy1, Rule::Positive),
        ("pky2", c.pky2, Rule::Positive),
        (
            "vertical_stiffness",
            c.vertical_stiffness,
            Rule::NonNegative,
        ),
        ("vertical_damping", c.vertical_damping, Rule::NonNegative),
    ];
    for (name, x, rule) in ranges {
        if !rule.holds(x) {
            let from = if given(name) {
                ""
            } else {
                " (from the tire file)"
            };
            ck.push(
                &format!("tire.{name}"),
                format!("must be {}, got {x}{from}", rule.text()),
            );
        }
    }
    if ck.count() > start {
        return (None, None);
    }
    (Some(c), tire_path)
}

body_table! { checked_struct [
    /// The checked `[body]`: every number known after checking (`required` and `default`), the
    /// geometry `None` where it defaults from the axles.
    #[derive(Clone)]
    struct Body: BodyFile => Params<f64>;
] }

axle_table! { checked_struct [
    /// One checked `[[axle]]` (the `by_hand` fields as given; their checked values are in
    /// [`AxleOut`]).
    #[derive(Clone)]
    struct Axle: AxleFile => AxleParams<f64>;
] }

suspension_table! { checked_struct [
    /// One checked `[axle.suspension]` (the spring kind and its variant fields by hand).
    #[derive(Clone)]
    struct Suspension: SuspensionFile => AxleParams<f64>;
] }

/// The `[body]` table checked (`Err`: the values that passed, for the cross-field messages).
fn body_fields(b: &BodyFile, ck: &mut Ck) -> Result<Body, BodyFile> {
    Body::check(b, ck, &|n| format!("body.{n}"), &mut |_, _| {})
}

/// One checked axle: its parameters (x in the file's frame; Ackermann ratio and drive share not
/// yet set), its resolved file table (Ackermann ratio and drive share not yet set) and what the
/// cross-axle rules need.
#[derive(Clone)]
struct AxleOut {
    a: AxleParams<f64>,
    resolved: AxleFile,
    steered: bool,
    ackermann_given: Option<f64>,
    drive_share_given: Option<f64>,
}

fn axle_fields(
    a: &AxleFile,
    i: usize,
    ck: &mut Ck,
    have_tire: bool,
    tire_k: f64,
    tire_c: f64,
) -> Option<AxleOut> {
    let start = ck.count();
    let f = |n: &str| format!("axle[{i}].{n}");
    let steered = a.steered.unwrap_or(false);
    let mut tires = defaults::TIRES_PER_SIDE;
    let mut kt = None;
    let mut susp = None;
    // The `by_hand` fields of the axle table, each checked at its place in the message order.
    let checked = Axle::check(a, ck, &f, &mut |name, ck| match name {
        "tires_per_side" => {
            tires = a.tires_per_side.unwrap_or(defaults::TIRES_PER_SIDE);
            if !(1..=2).contains(&tires) {
                ck.push(
                    &f("tires_per_side"),
                    format!("must be 1 (single) or 2 (dual), got {tires}"),
                );
            }
        }
        "tire_vertical_stiffness_npm" => {
            kt = match a.tire_vertical_stiffness_npm {
                Some(k) => ck.check(&f("tire_vertical_stiffness_npm"), k, Rule::Positive),
                None if !have_tire => None,
                None if tire_k > 0.0 => Some(tire_k),
                None => {
                    ck.push(
                        &f("tire_vertical_stiffness_npm"),
                        "required field missing: the tire gives no VERTICAL_STIFFNESS",
                    );
                    None
                }
            };
        }
        "steered" => {}
        "ackermann_ratio" => {
            if let Some(r) = a.ackermann_ratio {
                if !steered {
                    ck.push(
                        &f("ackermann_ratio"),
                        "only for steered axles (set steered = true)",
                    );
                } else if let Some(r) = ck.check(&f("ackermann_ratio"), r, Rule::Any) {
                    if r == 0.0 {
                        ck.push(&f("ackermann_ratio"), "must be ≠ 0 on a steered axle");
                    } else if i == 0 && r != 1.0 {
                        ck.push(
                            &f("ackermann_ratio"),
                            format!(
                                "must be 1 on the first axle (it defines the road-wheel angle), got {r}"
                            ),
                        );
                    }
                }
            }
        }
        "drive_share" => {
            if let Some(s) = a.drive_share {
                ck.check(&f("drive_share"), s, Rule::Closed(0.0, 1.0));
            }
        }
        "suspension" => {
            susp = match &a.suspension {
                None => {
                    ck.push(
                        &f("suspension"),
                        "required field missing: an [axle.suspension] table",
                    );
                    None
                }
                Some(s) => suspension(s, &f("suspension"), ck),
            };
        }
        other => unreachable!("axle field {other} is not checked by hand"),
    });
    // The rim's cross-field rules (fields `off` unless given), on the values as given.
    if let (Some(r), Some(w)) = (a.rim_radius_m, a.wheel_radius_m) {
        let words = AxleParams::<f64> {
            rim_radius_m: r,
            wheel_radius_m: w,
            tire_bottom_offset_m: a.tire_bottom_offset_m.unwrap_or(0.0),
            tire_bottom_stiffness_npm: a.tire_bottom_stiffness_npm.unwrap_or(0.0),
            ..AxleParams::default()
        };
        for v in rim_rules(i, &words) {
            ck.push(&v.field(), v.to_string());
        }
    }
    // (Without a usable tire the stiffness may be unknown with nothing to report here.)
    if ck.count() > start {
        return None;
    }
    let (Ok(c), Some((mut ap, susp_resolved)), Some(kt)) = (checked, susp, kt) else {
        return None;
    };
    c.assign(&mut ap);
    // The axle fields the table marks `derived` or `by_hand`.
    ap.spring_half_spacing_m = c.spring_half_spacing_m.unwrap_or(0.5 * c.track_m);
    ap.tires_per_side = tires as f64;
    ap.tire_vertical_stiffness_npm = kt;
    ap.tire_vertical_damping_nspm = c.tire_vertical_damping_nspm.unwrap_or(tire_c);
    let resolved = AxleFile {
        spring_half_spacing_m: Some(ap.spring_half_spacing_m),
        tires_per_side: Some(tires),
        tire_vertical_stiffness_npm: Some(kt),
        tire_vertical_damping_nspm: Some(ap.tire_vertical_damping_nspm),
        steered: Some(steered),
        suspension: Some(susp_resolved),
        ..c.resolved()
    };
    Some(AxleOut {
        a: ap,
        resolved,
        steered,
        ackermann_given: a.ackermann_ratio,
        drive_share_given: a.drive_share,
    })
}

/// The spring, damper and travel-limit parameters of an axle, and the resolved table.
fn suspension(
    s: &SuspensionFile,
    at: &str,
    ck: &mut Ck,
) -> Option<(AxleParams<f64>, SuspensionFile)> {
    let start = ck.count();
    let f = |n: &str| format!("{at}.{n}");
    let mut ap = AxleParams::<f64>::default();
    let mut kind = None;
    // The spring kind and its variant fields, at the place of `spring` (the table's other
    // `by_hand` fields are the variant fields, checked here).
    let checked = Suspension::check(s, ck, &f, &mut |name, ck| {
        if name != "spring" {
            return;
        }
        kind = match s.spring {
            None => {
                ck.push(
                    &f("spring"),
                    "required field missing: \"linear\" or \"gas\"",
                );
                None
            }
            Some(k) => Some(k),
        };
        match kind {
            Some(SpringKind::Linear) => {
                let why = "by spring = \"linear\"";
                ck.unused(&f("gas_p0_pa"), &s.gas_p0_pa, why);
                ck.unused(&f("gas_area_m2"), &s.gas_area_m2, why);
                ck.unused(&f("gas_volume_m3"), &s.gas_volume_m3, why);
                ck.unused(&f("gas_exponent"), &s.gas_exponent, why);
                if let Some(k) = ck.req(&f("spring_rate_npm"), s.spring_rate_npm, Rule::Positive) {
                    ap.spring_kind = spring_kind::LINEAR as f64;
                    ap.spring_rate_npm = k;
                }
            }
            Some(SpringKind::Gas) => {
                let p0 = ck.req(&f("gas_p0_pa"), s.gas_p0_pa, Rule::Positive);
                let area = ck.req(&f("gas_area_m2"), s.gas_area_m2, Rule::Positive);
                let vol = ck.req(&f("gas_volume_m3"), s.gas_volume_m3, Rule::Positive);
                let kappa = ck.req(&f("gas_exponent"), s.gas_exponent, Rule::Closed(1.0, 2.0));
                let rate = s
                    .spring_rate_npm
                    .and_then(|k| ck.check(&f("spring_rate_npm"), k, Rule::Positive));
                if let (Some(p0), Some(area), Some(vol), Some(kappa)) = (p0, area, vol, kappa) {
                    ap.spring_kind = spring_kind::GAS as f64;
                    ap.gas_p0_pa = p0;
                    ap.gas_area_m2 = area;
                    ap.gas_volume_m3 = vol;
                    ap.gas_exponent = kappa;
                    ap.spring_rate_npm = rate.unwrap_or(kappa * p0 * area * area / vol);
                }
            }
            None => {}
        }
    });
    if ck.count() > start {
        return None;
    }
    let (Ok(c), Some(kind)) = (checked, kind) else {
        return None;
    };
    c.assign(&mut ap);
    // The suspension fields the table marks `derived` (the `by_hand` ones are set above).
    ap.damper_rebound_nspm = c.damper_rebound_nspm.unwrap_or(c.damper_bump_nspm);
    ap.limit_damping_length_m = c
        .limit_damping_length_m
        .unwrap_or(c.limit_stiffness_length_m);
    // A linear spring has no gas fields (they are refused), a gas spring has them as given.
    let resolved = SuspensionFile {
        spring: Some(kind),
        spring_rate_npm: Some(ap.spring_rate_npm),
        damper_rebound_nspm: Some(ap.damper_rebound_nspm),
        limit_damping_length_m: Some(ap.limit_damping_length_m),
        ..c.resolved()
    };
    Some((ap, resolved))
}

/// Ackermann ratios `L_i / L_1`, `L_i = x_i − x_c`, `x_c` the mean x of the unsteered axles.
fn ackermann_ratios(ax: &[AxleOut], ck: &mut Ck, out: &mut [f64]) {
    let unsteered: Vec<f64> = ax.iter().filter(|a| !a.steered).map(|a| a.a.x_m).collect();
    let x_c = if unsteered.is_empty() {
        None
    } else {
        Some(unsteered.iter().sum::<f64>() / unsteered.len() as f64)
    };
    let l1 = x_c.map(|c| ax[0].a.x_m - c);
    for (i, a) in ax.iter().enumerate() {
        if !a.steered {
            continue;
        }
        out[i] = match (a.ackermann_given, x_c, l1) {
            (Some(r), _, _) => r,
            (None, None, _) => {
                ck.push(
                    &format!("axle[{i}].ackermann_ratio"),
                    "required field missing: every axle is steered, so no unsteered axle defines \
                     the turning-centre line",
                );
                continue;
            }
            (None, Some(c), Some(l1)) => {
                if l1 <= 0.0 {
                    ck.push(
                        "axle[0].x_m",
                        "the first axle must lie ahead of the turning-centre line (the mean x of \
                         the unsteered axles)",
                    );
                    return;
                }
                let r = (a.a.x_m - c) / l1;
                if r == 0.0 {
                    ck.push(
                        &format!("axle[{i}].steered"),
                        "a steered axle on the turning-centre line has no Ackermann angle; give \
                         ackermann_ratio or set steered = false",
                    );
                    continue;
                }
                r
            }
            (None, Some(_), None) => unreachable!("l1 exists with x_c"),
        };
    }
}

/// Drive shares: equal when none is given, otherwise the given ones (missing = 0) summing to 1.
fn drive_shares(ax: &[AxleOut], ck: &mut Ck, out: &mut [f64]) {
    if ax.iter().all(|a| a.drive_share_given.is_none()) {
        out.fill(1.0 / ax.len() as f64);
        return;
    }
    for (o, a) in out.iter_mut().zip(ax) {
        *o = a.drive_share_given.unwrap_or(0.0);
    }
    let sum: f64 = out.iter().sum();
    if (sum - 1.0).abs() > 1e-6 {
        ck.push(
            "axle",
            format!("drive_share values sum to {sum}; they must sum to 1 (absent = 0)"),
        );
    }
}

/// The resolved `[[axle]]` table: the checked one with its Ackermann ratio and drive share.
fn resolved_axle(a: &AxleOut, ackermann: f64, share: f64) -> AxleFile {
    AxleFile {
        ackermann_ratio: a.steered.then_some(ackermann),
        drive_share: Some(share),
        ..a.resolved.clone()
    }
}
