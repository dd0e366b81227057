//! The cross-field rules on a vehicle's finalized parameters, run on the scenario's template and
//! on every sampled run: positive static loads, gas springs that do not bottom out, the wheel-hop
//! mode against the time step, and the per-run rules of [`check_run_params`]. The rules that the
//! vehicle file is also checked against (roll centre below the CG, roof above the sills, the
//! road-wheel angle, the rim inside the wheel) are each one function here returning a
//! [`RuleViolation`], called by `vehicle.rs` on the file and by [`check_run_params`] on every run.

use std::f64::consts::PI;

use crate::model::params::{spring_kind, AxleParams, Params};
use crate::scenario::check::Ck;
use crate::scenario::common::DT_OMEGA_LIMIT;

/// Per-run values that do not live in `Params`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunExtras {
    /// The road's `Gd(n0)`, m³ (`None` for a flat road).
    pub road_gd_n0_m3: Option<f64>,
    /// The vehicle's `body.swa_max_deg` as given (it cannot vary per run): the road-wheel angle
    /// rule compares in degrees, as on the file, because `Params::swa_max_rad` converted back
    /// can flip a decision at exactly 90°.
    pub swa_max_deg: f64,
}

/// A cross-field rule that a vehicle's parameters break: the field to change and why (the
/// `Display` text is the reason).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RuleViolation {
    /// An axle's roll centre is not below the sprung CG.
    #[error("{roll_centre_m} m is not below the sprung CG (body.cg_height_m = {cg_height_m} m)")]
    RollCentreNotBelowCg {
        axle: usize,
        roll_centre_m: f64,
        cg_height_m: f64,
    },
    /// An axle's rim (plus the bottoming offset) reaches the wheel radius.
    #[error(
        "rim_radius_m + tire_bottom_offset_m must be below wheel_radius_m ({wheel_radius_m}), got {rim_radius_m}"
    )]
    RimNotInsideWheel {
        axle: usize,
        rim_radius_m: f64,
        wheel_radius_m: f64,
    },
    /// An axle has a rim but no bottoming stiffness.
    #[error("required > 0 with a rim (rim_radius_m > 0)")]
    RimWithoutBottomStiffness { axle: usize },
    /// The roof is not above the sills.
    #[error("{roof_m} m is not above body.sill_height_m = {sill_m} m")]
    RoofNotAboveSill { roof_m: f64, sill_m: f64 },
    /// The road-wheel angle at full steer is 90° or more.
    #[error(
        "steering_ratio {steering_ratio} with swa_max_deg {swa_max_deg}° gives a road-wheel angle of {road_wheel_deg:.1}° at full steer (must be < 90°)"
    )]
    RoadWheelAngle {
        swa_max_deg: f64,
        steering_ratio: f64,
        road_wheel_deg: f64,
    },
}

impl RuleViolation {
    /// The field named with the violation on a run. (On the vehicle file the road-wheel angle
    /// names `body.swa_max_deg` instead, see `vehicle.rs`: a run cannot vary `swa_max_deg`, so
    /// there the ratio is the field that made the angle too large.)
    pub fn field(&self) -> String {
        match self {
            RuleViolation::RollCentreNotBelowCg { axle, .. } => {
                format!("axle[{axle}].roll_centre_height_m")
            }
            RuleViolation::RimNotInsideWheel { axle, .. } => format!("axle[{axle}].rim_radius_m"),
            RuleViolation::RimWithoutBottomStiffness { axle } => {
                format!("axle[{axle}].tire_bottom_stiffness_npm")
            }
            RuleViolation::RoofNotAboveSill { .. } => "body.roof_height_m".into(),
            RuleViolation::RoadWheelAngle { .. } => "body.steering_ratio".into(),
        }
    }
}

/// Axle `i`'s roll centre below the sprung CG at height `cg_height_m`.
pub(crate) fn roll_centre_rule(
    i: usize,
    a: &AxleParams<f64>,
    cg_height_m: f64,
) -> Option<RuleViolation> {
    (a.roll_centre_height_m >= cg_height_m).then_some(RuleViolation::RollCentreNotBelowCg {
        axle: i,
        roll_centre_m: a.roll_centre_height_m,
        cg_height_m,
    })
}

/// Axle `i`'s rim rules (a rim radius of 0 is no rim): the rim plus the bottoming offset below
/// the wheel radius, and a bottoming stiffness > 0.
pub(crate) fn rim_rules(i: usize, a: &AxleParams<f64>) -> Vec<RuleViolation> {
    let mut out = Vec::new();
    if a.rim_radius_m > 0.0 {
        if a.rim_radius_m + a.tire_bottom_offset_m >= a.wheel_radius_m {
            out.push(RuleViolation::RimNotInsideWheel {
                axle: i,
                rim_radius_m: a.rim_radius_m,
                wheel_radius_m: a.wheel_radius_m,
            });
        }
        if a.tire_bottom_stiffness_npm <= 0.0 {
            out.push(RuleViolation::RimWithoutBottomStiffness { axle: i });
        }
    }
    out
}

/// The roof above the sills (`body_roof_height_m` > `body_bottom_height_m`).
pub(crate) fn roof_rule(p: &Params<f64>) -> Option<RuleViolation> {
    (p.body_roof_height_m <= p.body_bottom_height_m).then_some(RuleViolation::RoofNotAboveSill {
        roof_m: p.body_roof_height_m,
        sill_m: p.body_bottom_height_m,
    })
}

/// The road-wheel angle at full steer, `swa_max_deg / steering_ratio`, below 90°, compared in
/// degrees (the unit of the file's `swa_max_deg`).
pub(crate) fn road_wheel_angle_rule(
    swa_max_deg: f64,
    steering_ratio: f64,
) -> Option<RuleViolation> {
    let road_wheel_deg = swa_max_deg / steering_ratio;
    (road_wheel_deg >= 90.0).then_some(RuleViolation::RoadWheelAngle {
        swa_max_deg,
        steering_ratio,
        road_wheel_deg,
    })
}

/// The highest natural frequency of an axle on its tires and springs, rad/s: the larger of the
/// unsprung heave `2(n·k_t + k_s)/m_u` and roll `(2n·k_t·t² + 2k_s·b² + k_arb)/I_u` modes.
pub(crate) fn wheel_hop_omega(a: &AxleParams<f64>) -> f64 {
    let kt = a.tires_per_side * a.tire_vertical_stiffness_npm;
    let ks = a.spring_rate_npm;
    let heave = 2.0 * (kt + ks) / a.unsprung_mass_kg;
    let t = a.half_track_m;
    let bs = a.spring_half_spacing_m;
    let roll =
        (2.0 * kt * t * t + 2.0 * ks * bs * bs + a.arb_nmprad) / a.unsprung_roll_inertia_kgm2;
    heave.max(roll).sqrt()
}

/// Checks on the finalized parameters: positive static loads and gas springs that do not bottom
/// out within their travel limit.
pub(crate) fn static_checks(p: &Params<f64>, ck: &mut Ck) {
    for i in 0..p.axle_count() {
        let a = &p.axles[i];
        let sides = [
            a.static_tire_load_left_n,
            a.static_tire_load_right_n,
            a.static_spring_left_n,
            a.static_spring_right_n,
        ];
        if !sides.iter().all(|f| *f > 0.0) {
            let total = a.static_tire_load_left_n + a.static_tire_load_right_n;
            let (field, why) = if total - a.unsprung_mass_kg * p.gravity_mps2 <= 0.0 {
                (
                    "body.cg_x_m",
                    "the sprung CG must lie between the first and the last axle",
                )
            } else {
                (
                    "body.cg_lateral_m",
                    "the sprung CG must lie within the track",
                )
            };
            ck.push(
                field,
                format!(
                    "axle[{i}] would carry a static load ≤ 0 (tires left {:.1} N, right {:.1} N; \
                     springs left {:.1} N, right {:.1} N): {why}",
                    sides[0], sides[1], sides[2], sides[3]
                ),
            );
        }
        if a.spring_kind as u32 == spring_kind::GAS {
            let x_max = a.gas_volume_m3 / a.gas_area_m2;
            for x_s in [a.gas_static_x_left_m, a.gas_static_x_right_m] {
                if x_s.is_finite() && x_s + a.travel_limit_m >= x_max {
                    ck.push(
                        &format!("axle[{i}].suspension.gas_p0_pa"),
                        format!(
                            "the gas spring bottoms out within its travel limit: static compression \
                             {x_s:.4} m + travel_limit_m {} m ≥ V0/A = {x_max:.4} m (raise gas_p0_pa \
                             or gas_volume_m3)",
                            a.travel_limit_m
                        ),
                    );
                    break;
                }
            }
        }
    }
}

/// The cross-field rules of the scenario validation that a varied parameter can break, on a run's
/// finalized parameters: every word finite, the static checks (positive static loads, gas springs
/// not bottoming out), roll centres below the sprung CG, roof above the sills, the road-wheel
/// angle at full steer below 90°, the time step against the stiffest wheel-hop mode, the curb
/// outside the wheels, the steering start before the end and a road `Gd(n0)` ≥ 0. Returns the
/// violations as `(field, reason)`.
pub fn check_run_params(p: &Params<f64>, extras: &RunExtras) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let words: &[f64] = bytemuck::cast_slice(std::slice::from_ref(p));
    if let Some(k) = words.iter().position(|w| !w.is_finite()) {
        out.push((
            String::new(),
            format!(
                "the run's parameters are not all finite (`{}`)",
                crate::model::params::word_name(k)
            ),
        ));
        return out;
    }
    let mut ck = Ck::new("", "");
    static_checks(p, &mut ck);
    out.extend(ck.errs.into_iter().map(|v| (v.field, v.reason)));
    let n = p.axle_count();
    for (i, a) in p.axles[..n].iter().enumerate() {
        let rules = roll_centre_rule(i, a, p.sprung_cg_height_m)
            .into_iter()
            .chain(rim_rules(i, a));
        out.extend(rules.map(|v| (v.field(), v.to_string())));
        let w = wheel_hop_omega(a);
        if w * p.dt_s > DT_OMEGA_LIMIT {
            out.push((
                format!("axle[{i}]"),
                format!(
                    "its wheel-hop mode ({:.1} Hz) is too stiff for simulation.dt_s = {} s",
                    w / (2.0 * PI),
                    p.dt_s
                ),
            ));
        }
    }
    out.extend(crate::scenario::stiffness::contact_violations(p));
    let rules = roof_rule(p)
        .into_iter()
        .chain(road_wheel_angle_rule(extras.swa_max_deg, p.steering_ratio));
    out.extend(rules.map(|v| (v.field(), v.to_string())));
    if p.curb_active > 0.0 {
        let t = p.axles[..n]
            .iter()
            .map(|a| a.half_track_m)
            .fold(0.0, f64::max);
        if p.curb_y_m == 0.0 || p.curb_y_m.abs() <= t {
            out.push((
                "curb.y_m".into(),
                format!(
                    "the curb at {} m is inside the wheels (half track {t} m)",
                    p.curb_y_m
                ),
            ));
        }
    }
    if p.maneuver_kind as u32 != crate::model::params::maneuver_kind::TABLE
        && p.maneuver_kind as u32 != crate::model::params::maneuver_kind::NONE
        && p.steer_start_s >= p.t_end_s
    {
        out.push((
            "maneuver.start_s".into(),
            format!(
                "{} s is not before the end of the simulation (t_end_s = {} s)",
                p.steer_start_s, p.t_end_s
            ),
        ));
    }
    if let Some(gd) = extras.road_gd_n0_m3 {
        if !(gd.is_finite() && gd >= 0.0) {
            out.push(("road.gd_n0_m3".into(), format!("must be ≥ 0 m³, got {gd}")));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The BMW 320i's `swa_max_deg = 601` with the largest ratio that still gives 90°: the rule
    /// refuses it in degrees (as on the file), while the earlier per-run form through radians,
    /// `(swa_max_rad / ratio).to_degrees()`, gave 89.99…° and let it pass.
    #[test]
    fn road_wheel_angle_at_90_degrees_is_refused_on_runs_as_on_files() {
        let swa = 601.0_f64;
        let at_90 = 6.677777777777778_f64;
        let above = 6.677777777777779_f64;
        assert_eq!(swa / at_90, 90.0);
        assert!(
            (swa.to_radians() / at_90).to_degrees() < 90.0,
            "no flip to guard"
        );
        assert!(road_wheel_angle_rule(swa, at_90).is_some());
        assert!(road_wheel_angle_rule(swa, above).is_none());
        assert!(road_wheel_angle_rule(540.0, 6.0).is_some());

        let mut p = Params::<f64>::default();
        p.swa_max_rad = swa.to_radians();
        let extras = RunExtras {
            road_gd_n0_m3: None,
            swa_max_deg: swa,
        };
        let named = |p: &Params<f64>| {
            check_run_params(p, &extras)
                .into_iter()
                .filter(|(f, _)| f == "body.steering_ratio")
                .map(|(_, why)| why)
                .collect::<Vec<_>>()
        };
        p.steering_ratio = at_90;
        let why = named(&p);
        assert_eq!(why.len(), 1, "{why:?}");
        assert!(
            why[0].contains("90.0° at full steer (must be < 90°)"),
            "{}",
            why[0]
        );
        p.steering_ratio = above;
        assert!(named(&p).is_empty());
    }

    /// Each file rule's field and reason, as the file check and every run report them.
    #[test]
    fn rule_violations_name_their_field() {
        let mut a = AxleParams::<f64> {
            roll_centre_height_m: 0.7,
            wheel_radius_m: 0.3,
            rim_radius_m: 0.3,
            ..AxleParams::default()
        };
        let v = roll_centre_rule(1, &a, 0.6).unwrap();
        assert_eq!(v.field(), "axle[1].roll_centre_height_m");
        assert_eq!(
            v.to_string(),
            "0.7 m is not below the sprung CG (body.cg_height_m = 0.6 m)"
        );
        a.roll_centre_height_m = 0.6;
        assert!(roll_centre_rule(1, &a, 0.6).is_some());
        a.roll_centre_height_m = 0.59;
        assert!(roll_centre_rule(1, &a, 0.6).is_none());
        let fields: Vec<String> = rim_rules(2, &a).iter().map(|v| v.field()).collect();
        assert_eq!(
            fields,
            ["axle[2].rim_radius_m", "axle[2].tire_bottom_stiffness_npm"]
        );
        a.rim_radius_m = 0.0;
        assert!(rim_rules(2, &a).is_empty());
        let mut p = Params::<f64>::default();
        p.body_roof_height_m = 0.4;
        p.body_bottom_height_m = 0.4;
        let v = roof_rule(&p).unwrap();
        assert_eq!(v.field(), "body.roof_height_m");
        assert_eq!(
            v.to_string(),
            "0.4 m is not above body.sill_height_m = 0.4 m"
        );
    }
}
