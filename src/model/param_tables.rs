//! The parameter tables: every `[body]`, `[[axle]]` and `[axle.suspension]` field of a vehicle and
//! every `[initial]`, `[speed]`, `[curb]` and `[simulation]` field of a scenario declared once, as
//! one line. From the lines come the `Params`/`AxleParams` words they write
//! ([`crate::model::params`]'s `table_struct!`, and so the WGSL structs), and, through the
//! generators of `scenario::table`, the raw serde structs, their checks, defaults and assignment,
//! the `check` echo, the sweep paths and the parameter reference `docs/parameters.md`.
//!
//! The tables live here, below the scenario layer, because the model's parameter block is
//! generated from them; their lines name scenario items (`Rule`, `defaults::…`, `DEG`) only as
//! tokens, which resolve where the scenario generators expand them. So a line names no `crate::`
//! path: a constant it needs is imported where the generators run (`fields.rs`, `validate.rs`,
//! `vehicle.rs`).
//!
//! A table is a callback macro in the style of [`crate::model::tire`]'s `pac2002_table!`:
//! `body_table! { GENERATOR [HEAD] }` calls `GENERATOR! { [HEAD] LINES }`. Each line is
//!
//! ```text
//! /// Doc of the TOML field (its unit, rule and default in words).
//! #[word = "what the word holds, where it is not the file value"]   (optional)
//! name: TYPE, "unit", RULE, KIND => SLOT, SWEEP;
//! ```
//!
//! - `name`: the TOML key (and the Rust field of the raw and the checked struct).
//! - `TYPE`: the value's type, one token (`f64` for every number the generators check; `u8`,
//!   `bool`, an enum or a nested table for `by_hand` fields).
//! - `"unit"`, `RULE`: the unit shown in sweep errors and the reference, and the `Rule`
//!   (`scenario::check`) the value must satisfy.
//! - `KIND`: `required` (a missing value is an error), `default(EXPR)` (absent = `EXPR`),
//!   `derived` (absent = a value computed from other fields, by hand in `vehicle.rs`, or in
//!   `validate.rs` for the `[speed]` gains and force limit that follow the vehicle's mass; the
//!   checked field is an `Option`), `off` (absent = 0, a feature that is off unless given: the checked
//!   field is an `Option`, `assign` writes 0 when absent, and the `check` echo shows the field only
//!   where the file gives it, so vehicles without the feature resolve as before), or `by_hand`
//!   (checked and resolved by hand, at this field's place in the
//!   message order; used for the fields that are not one number with one rule: `tires_per_side`,
//!   `steered`, `ackermann_ratio`, `drive_share`, the spring kind and its variant fields,
//!   `speed.mode`, `simulation.seed`, `curb.y_m` with its "≠ 0").
//! - `SLOT`: the `Params`/`AxleParams` word the value is written to — declared by this line:
//!   the struct's field is generated from it, with a doc that names the file field, the factor
//!   and the kind, then the `#[word]` text and the line's doc. `SLOT * FACTOR` when the word
//!   is `FACTOR × value` (`FACTOR` one token: `0.5` for the half track from `track_m`, `DEG` =
//!   π/180 of `fields.rs` for a `_deg`/`_dps` field, the product `f64::to_radians` computes), or
//!   `none` (no word of its own, or a word declared and written by hand: `cg_x_m` shifts every
//!   axle's `x_m`, `swa_max_deg` becomes `swa_max_rad`; the line's `#[word]` says which, for the
//!   parameter reference).
//!   `required` and `default` fields with a slot are assigned by the generated `assign`; `derived`
//!   and `by_hand` ones by hand.
//! - `SWEEP`: `sweep` if a grid axis or a sampled parameter may vary it by path (the slot and the
//!   factor then make its `scenario::fields::Field`), else `no_sweep`.
//!
//! [`all_tables!`] lists the tables with their TOML path and the struct their slots belong to: a
//! new table joins the generated struct, the parameter reference and its consistency tests by
//! one line there.
//!
//! `[maneuver]` and `[road]` are tables with kinds: a line's `KIND` may be
//! `by_kind(|k| match k { … })`, a closure from the section's kind to a `scenario::table::Use`
//! (the kind's use and default of the field; `scenario::table`'s docs). Not declared here (they
//! hold no `Params` words): the lists `[grid]` and `[sampling]`.

/// Every table: `TABLE "TOML path" => STRUCT;` with `STRUCT` the struct of its slots (`Params` or
/// `AxleParams`), in the order of the parameter reference. `all_tables! { GENERATOR [HEAD] }`
/// calls `GENERATOR! { [HEAD] LINES }`.
macro_rules! all_tables {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            body_table "body" => Params;
            axle_table "axle[i]" => AxleParams;
            suspension_table "axle[i].suspension" => AxleParams;
            initial_table "initial" => Params;
            speed_table "speed" => Params;
            maneuver_table "maneuver" => Params;
            road_table "road" => Params;
            rollover_table "rollover" => Params;
            curb_table "curb" => Params;
            simulation_table "simulation" => Params;
        }
    };
}
pub(crate) use all_tables;

/// The `[body]` table: the sprung body, steering and body contact.
macro_rules! body_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Sprung mass, kg, > 0. Required.
            sprung_mass_kg: f64, "kg", Rule::Positive, required => sprung_mass_kg, sweep;
            /// Sprung CG height above the road at static equilibrium, m, > 0. Required.
            cg_height_m: f64, "m", Rule::Positive, required => sprung_cg_height_m, sweep;
            /// Sprung CG lateral offset, m (positive left; payload offset); must stay within the
            /// track. Default 0.
            cg_lateral_m: f64, "m", Rule::Any, default(0.0) => sprung_cg_lateral_m, sweep;
            /// Longitudinal position of the sprung CG in the frame of the axles' `x_m`, m (forward
            /// positive); must lie between the first and the last axle. Default 0 (axle positions are
            /// measured from the sprung CG).
            // No word of its own: it shifts every axle's `x_m` (vehicle.rs; its sweep path is
            // special-cased in param_path.rs).
            #[word = " Shifts every axle's `AxleParams.x_m` (written by hand)."]
            cg_x_m: f64, "m", Rule::Any, default(0.0) => none, no_sweep;
            /// Sprung roll inertia about its CG, kg·m², > 0. Required.
            roll_inertia_kgm2: f64, "kg·m²", Rule::Positive, required => sprung_roll_inertia_kgm2, sweep;
            /// Sprung pitch inertia about its CG, kg·m², > 0. Required.
            pitch_inertia_kgm2: f64, "kg·m²", Rule::Positive, required => sprung_pitch_inertia_kgm2, sweep;
            /// Yaw inertia of the whole vehicle about its CG, kg·m², > 0. Required.
            yaw_inertia_kgm2: f64, "kg·m²", Rule::Positive, required => yaw_inertia_kgm2, sweep;
            /// Steering ratio: steering-wheel angle / first-axle road-wheel angle, > 0. Required.
            steering_ratio: f64, "-", Rule::Positive, required => steering_ratio, sweep;
            /// Largest steering-wheel angle, deg, > 0; swa_max_deg / steering_ratio < 90°. Required.
            #[word = " `Params.swa_max_rad`, its value in radians (written by hand)."]
            swa_max_deg: f64, "deg", Rule::Positive, required => none, no_sweep;
            /// Rolling-resistance coefficient (force / vertical load), 0 ≤ · < 1. Default 0.01.
            rolling_resistance: f64, "-", Rule::ClosedOpen(0.0, 1.0), default(defaults::ROLLING_RESISTANCE) => rolling_resistance, sweep;
            /// Half width of the body side walls (sill corners), m, > 0. Default: the largest half track.
            half_width_m: f64, "m", Rule::Positive, derived => body_half_width_m, sweep;
            /// Height of the sill corners above the road at static equilibrium, m, ≥ 0. Default: the
            /// largest wheel radius.
            sill_height_m: f64, "m", Rule::NonNegative, derived => body_bottom_height_m, sweep;
            /// Height of the roof / roll-cage corners above the road at static equilibrium, m,
            /// > sill_height_m. Default: 2 × cg_height_m.
            roof_height_m: f64, "m", Rule::Positive, derived => body_roof_height_m, sweep;
            /// Half width of the roof / roll cage, m, > 0. Default: half_width_m.
            roof_half_width_m: f64, "m", Rule::Positive, derived => roof_half_width_m, sweep;
            /// Lankarani–Nikravesh stiffness of body/roll-cage ground contact, N/m^n, > 0, and stiff no
            /// more than `simulation.dt_s` allows (README *Hardening*). Default 1e6.
            contact_stiffness: f64, "N/m^n", Rule::Positive, default(defaults::BODY_CONTACT_STIFFNESS) => body_contact_stiffness, sweep;
            /// Lankarani–Nikravesh exponent n of body contact, > 0. Default 1.5.
            contact_exponent: f64, "-", Rule::Positive, default(defaults::BODY_CONTACT_EXPONENT) => body_contact_exponent, sweep;
            /// Coefficient of restitution of body contact, 0 < e ≤ 1. Default 0.3.
            contact_restitution: f64, "-", Rule::OpenClosed(0.0, 1.0), default(defaults::BODY_CONTACT_RESTITUTION) => body_contact_restitution, sweep;
            /// Coulomb friction coefficient of body contact, ≥ 0. Default 0.5.
            contact_friction: f64, "-", Rule::NonNegative, default(defaults::BODY_CONTACT_FRICTION) => body_contact_friction, sweep;
        }
    };
}
pub(crate) use body_table;

/// The `[[axle]]` table (per-side quantities are for one side of the axle).
macro_rules! axle_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Longitudinal position, m (forward positive), in the frame of `body.cg_x_m`. Axles are listed
            /// front to rear (strictly decreasing `x_m`). Required.
            #[word = " Relative to the sprung CG: `x_m − body.cg_x_m` (vehicle.rs subtracts it)."]
            x_m: f64, "m", Rule::Any, required => x_m, no_sweep;
            /// Track width (full, between the tire or dual-pair centres), m, > 0. Required.
            track_m: f64, "m", Rule::Positive, required => half_track_m * 0.5, sweep;
            /// Lateral distance from the centreline to each side's spring/damper, m, > 0. Default: half
            /// the track.
            spring_half_spacing_m: f64, "m", Rule::Positive, derived => spring_half_spacing_m, sweep;
            /// Static loaded radius (wheel-centre height at static equilibrium), m, > 0. Required.
            wheel_radius_m: f64, "m", Rule::Positive, required => wheel_radius_m, sweep;
            /// Unsprung mass of the whole axle (both sides, wheels included), kg, > 0. Required.
            unsprung_mass_kg: f64, "kg", Rule::Positive, required => unsprung_mass_kg, sweep;
            /// Roll inertia of the unsprung axle about its own CG, kg·m², > 0. Required.
            unsprung_roll_inertia_kgm2: f64, "kg·m²", Rule::Positive, required => unsprung_roll_inertia_kgm2, sweep;
            /// Roll-centre height above the road, m, 0 ≤ · < body.cg_height_m. Required.
            roll_centre_height_m: f64, "m", Rule::NonNegative, required => roll_centre_height_m, sweep;
            /// Tires per side: 1 (single) or 2 (dual, lumped at the pair centre). Default 1.
            // An integer with its own message (vehicle.rs).
            #[word = " The count as a real (1.0 or 2.0)."]
            tires_per_side: u8, "-", Rule::Any, by_hand => tires_per_side, no_sweep;
            /// Vertical stiffness of one tire, N/m, > 0. Default: the tire's `VERTICAL_STIFFNESS`
            /// (required if that is 0).
            // By hand: "required" only when the tire gives none (vehicle.rs).
            tire_vertical_stiffness_npm: f64, "N/m", Rule::Positive, by_hand => tire_vertical_stiffness_npm, sweep;
            /// Vertical damping of one tire, N·s/m, ≥ 0. Default: the tire's `VERTICAL_DAMPING`.
            tire_vertical_damping_nspm: f64, "N·s/m", Rule::NonNegative, derived => tire_vertical_damping_nspm, sweep;
            /// Section width of one tire, m, ≥ 0: in the free body (airborne, followed rollover) the
            /// wheel lines touch the road with the lowest point of a toroidal tire of this
            /// cross-section diameter — the shoulder of a tilted tire (docs/model.md §4.1). Default 0
            /// (a point at the tread centre).
            tire_section_width_m: f64, "m", Rule::NonNegative, default(0.0) => tire_section_width_m, sweep;
            /// Nominal rim radius (MF-Tyre `RIM_RADIUS`), m, 0 ≤ · and rim_radius_m +
            /// tire_bottom_offset_m < wheel_radius_m: in the free body the tires bottom on the rim —
            /// the low-side corner of the rim's section, `rim_width_m` wide, lowered by
            /// `tire_bottom_offset_m`, pressed into the road gives
            /// `tires_per_side · tire_bottom_stiffness_npm · δ` with the tires' friction
            /// (docs/model.md §4.2). Default 0 (no bottoming).
            rim_radius_m: f64, "m", Rule::NonNegative, off => rim_radius_m, sweep;
            /// Rim width (MF-Tyre `RIM_WIDTH`), m, ≥ 0. Default 0.
            rim_width_m: f64, "m", Rule::NonNegative, off => rim_width_m, sweep;
            /// Distance to the rim at which bottoming starts (MF-Tyre `BOTTOM_OFFST`), m, ≥ 0. Default 0.
            tire_bottom_offset_m: f64, "m", Rule::NonNegative, off => tire_bottom_offset_m, sweep;
            /// Vertical stiffness of one bottomed tire (MF-Tyre `BOTTOM_STIFF`), N/m, ≥ 0; required > 0
            /// with a rim; the bottomed wheel line (the side's tires and rims in parallel on the wheel
            /// point's effective mass) must satisfy ω·dt ≤ 0.5, as every contact. Default 0.
            tire_bottom_stiffness_npm: f64, "N/m", Rule::NonNegative, off => tire_bottom_stiffness_npm, sweep;
            /// Whether the axle is steered. The first axle must be. Default false.
            steered: bool, "-", Rule::Any, by_hand => none, no_sweep;
            /// Ackermann lever ratio L_i/L_1 (`tan δ_i = ratio·tan δ_1`), ≠ 0; only on steered axles, 1 on
            /// the first. Default: from the geometry, L_i = x_i − x_c, x_c the mean `x_m` of the
            /// unsteered axles (negative behind it); required when every axle is steered.
            // By hand: rules that depend on `steered` and the axle index, default from all axles.
            #[word = " 0 on an unsteered axle."]
            ackermann_ratio: f64, "-", Rule::Any, by_hand => ackermann_ratio, no_sweep;
            /// Anti-roll bar stiffness, N·m/rad, ≥ 0 (body roll relative to axle roll). Default 0.
            arb_nmprad: f64, "N·m/rad", Rule::NonNegative, default(0.0) => arb_nmprad, sweep;
            /// Fraction of the drive force on this axle, 0…1; all axles sum to 1. Default: equal shares
            /// when no axle gives one, else 0.
            // By hand: the default and the sum rule are over all axles.
            drive_share: f64, "-", Rule::Closed(0.0, 1.0), by_hand => drive_share, no_sweep;
            /// The lumped suspension of each side. Required.
            // A table of its own: `suspension_table!`.
            suspension: SuspensionFile, "-", Rule::Any, by_hand => none, no_sweep;
        }
    };
}
pub(crate) use axle_table;

/// The `[axle.suspension]` table: spring, damper, Eger's exponential travel limit of one side.
macro_rules! suspension_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `linear` (F = F_static + k·x) or `gas` (hydro-pneumatic, F = p0·A·(V0/(V0 − A·x))^κ, x the
            /// compression from the state of volume V0 at pressure p0). Required.
            // By hand, with the variant fields below (vehicle.rs `suspension`).
            spring: SpringKind, "-", Rule::Any, by_hand => none, no_sweep;
            /// Linear spring rate of one side, N/m, > 0: required for `linear`; for `gas` the base
            /// stiffness of the travel-limit law, default the linearised rate κ·p0·A²/V0.
            spring_rate_npm: f64, "N/m", Rule::Positive, by_hand => spring_rate_npm, sweep;
            /// Gas spring: pressure at zero compression, Pa, > 0 (`gas`, required).
            gas_p0_pa: f64, "Pa", Rule::Positive, by_hand => gas_p0_pa, sweep;
            /// Gas spring: piston area, m², > 0 (`gas`, required).
            gas_area_m2: f64, "m²", Rule::Positive, by_hand => gas_area_m2, sweep;
            /// Gas spring: gas volume at zero compression, m³, > 0 (`gas`, required).
            gas_volume_m3: f64, "m³", Rule::Positive, by_hand => gas_volume_m3, sweep;
            /// Gas spring: polytropic exponent κ, 1 ≤ κ ≤ 2 (`gas`, required).
            gas_exponent: f64, "-", Rule::Closed(1.0, 2.0), by_hand => gas_exponent, sweep;
            /// Damper coefficient in bump (compression), N·s/m, ≥ 0. Required.
            damper_bump_nspm: f64, "N·s/m", Rule::NonNegative, required => damper_bump_nspm, sweep;
            /// Damper coefficient in rebound (extension), N·s/m, ≥ 0. Default: damper_bump_nspm.
            damper_rebound_nspm: f64, "N·s/m", Rule::NonNegative, derived => damper_rebound_nspm, sweep;
            /// Travel x0 from static beyond which Eger's exponential limit law acts, m, > 0. Required.
            travel_limit_m: f64, "m", Rule::Positive, required => travel_limit_m, sweep;
            /// Length x_c of the exponential stiffness growth exp((|x| − x0)/x_c) beyond the limit, m,
            /// > 0. Required.
            limit_stiffness_length_m: f64, "m", Rule::Positive, required => limit_stiffness_length_m, sweep;
            /// Length x_d of the exponential damping growth beyond the limit, m, > 0. Default:
            /// limit_stiffness_length_m.
            limit_damping_length_m: f64, "m", Rule::Positive, derived => limit_damping_length_m, sweep;
        }
    };
}
pub(crate) use suspension_table;

/// The `[initial]` table: initial conditions besides the forward speed (the grid speed).
macro_rules! initial_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Lateral speed, m/s (positive left). Default 0.
            lateral_speed_mps: f64, "m/s", INITIAL_LATERAL_SPEED_RULE, default(0.0) => init_lateral_speed_mps, sweep;
            /// Roll angle, deg, |·| < 90 (positive right side down): a rigid rotation about the outer tire
            /// contact line, inner wheels lifted. Default 0.
            roll_deg: f64, "deg", Rule::Open(-90.0, 90.0), default(0.0) => init_roll_rad * DEG, sweep;
            /// Roll rate, deg/s. Default 0.
            roll_rate_dps: f64, "deg/s", INITIAL_ROLL_RATE_RULE, default(0.0) => init_roll_rate_rps * DEG, sweep;
            /// Release height, m, ≥ 0: 0 starts on the road; > 0 releases the vehicle airborne (a free
            /// rigid body at `roll_deg`, suspension static) with its lowest wheel contact point this
            /// high above the road, the CG moving laterally at `lateral_speed_mps`, rolling at
            /// `roll_rate_dps`, and the lowest wheel point without vertical speed (it leaves the
            /// cart's flange, which moves horizontally: SAE J2114 dolly rollover). Default 0.
            height_m: f64, "m", Rule::NonNegative, default(0.0) => init_height_m, sweep;
        }
    };
}
pub(crate) use initial_table;

/// The `[speed]` table: speed control, a PID on `target − speed` giving the total drive force.
macro_rules! speed_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `pid` or `free` (free rolling: no drive force, rolling resistance only). Default `pid`.
            // An enum; validate.rs fills the default and writes its code.
            mode: SpeedMode, "-", Rule::Any, by_hand => none, no_sweep;
            /// Proportional gain, N/(m/s), ≥ 0. Default 3·m (m = total vehicle mass, kg; time constant
            /// m/kp ≈ 0.33 s).
            // The defaults of kp, ki and force_max_n need the vehicle (validate.rs `speed`).
            kp_nspm: f64, "N/(m/s)", Rule::NonNegative, derived => pid_kp, sweep;
            /// Integral gain, N/m, ≥ 0. Default 0.5·kp.
            ki_npm: f64, "N/m", Rule::NonNegative, derived => pid_ki, sweep;
            /// Derivative gain (on the filtered error), N·s²/m, ≥ 0. Default 0.
            kd_ns2pm: f64, "N·s²/m", Rule::NonNegative, default(defaults::PID_KD) => pid_kd, sweep;
            /// Derivative filter time constant, s, > 0. Default 0.05.
            filter_s: f64, "s", Rule::Positive, default(defaults::PID_FILTER_S) => pid_filter_s, sweep;
            /// Drive/brake force limit (absolute), N, > 0. Default 0.5·m·g.
            force_max_n: f64, "N", Rule::Positive, derived => drive_force_max_n, sweep;
        }
    };
}
pub(crate) use speed_table;

/// The `[curb]` table: a lateral obstacle the sliding vehicle's wheels strike.
macro_rules! curb_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Lateral position of the curb face in the initial vehicle frame, m, ≠ 0 (negative: on the
            /// right). Must lie outside the wheels. Required.
            // By hand: "required" and "≠ 0" at its place (validate.rs `curb`); `assign` leaves it.
            y_m: f64, "m", Rule::Any, by_hand => curb_y_m, sweep;
            /// Curb height, m, > 0. Required.
            height_m: f64, "m", Rule::Positive, required => curb_height_m, sweep;
            /// Contact stiffness K, N/m^exponent, > 0, and stiff no more than `simulation.dt_s` allows
            /// (README *Hardening*: ω·dt ≤ 0.5 at a 10 m/s impact). Default 1.5e7 (≈ 0.1 m
            /// penetration of a passenger car at 6 m/s; estimate).
            stiffness: f64, "N/m^n", Rule::Positive, default(defaults::CURB_STIFFNESS) => curb_stiffness, sweep;
            /// Contact exponent n, > 0. Default 1.5.
            exponent: f64, "-", Rule::Positive, default(defaults::CURB_EXPONENT) => curb_exponent, sweep;
            /// Coefficient of restitution e, 0 < e ≤ 1. Default 0.3.
            restitution: f64, "-", Rule::OpenClosed(0.0, 1.0), default(defaults::CURB_RESTITUTION) => curb_restitution, sweep;
        }
    };
}
pub(crate) use curb_table;

/// The `[simulation]` table: integration settings.
macro_rules! simulation_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// RK4 time step, s, > 0 and ≤ 0.5/ω_max, ω_max the stiffest wheel-hop mode of the vehicle
            /// (per axle the larger of heave √(2(n·k_t + k_s)/m_u) and roll
            /// √((2n·k_t·t² + 2k_s·b² + k_arb)/I_u)). Default 0.001.
            // The wheel-hop bound needs the vehicle (validate.rs `scenario`).
            dt_s: f64, "s", Rule::Positive, default(defaults::DT_S) => dt_s, no_sweep;
            /// Simulated time, s, > dt_s (at most 1e9 steps). Required.
            t_end_s: f64, "s", Rule::Positive, required => t_end_s, no_sweep;
            /// Master seed of the random numbers (road realizations, later sampling). Default 0.
            // An integer, unchecked; validate.rs fills the default.
            seed: u64, "-", Rule::Any, by_hand => none, no_sweep;
            /// Gravity, m/s², > 0. Default 9.81.
            gravity_mps2: f64, "m/s²", Rule::Positive, default(defaults::GRAVITY_MPS2) => gravity_mps2, sweep;
            /// Longest continuation after `t_end_s` of a run not settled there (lifted, airborne, past
            /// the stability boundary or still rolling), s, ≥ 0 (0: none). A run neither rolled over
            /// nor settled at its end is `undecided`. Default 10.
            settle_max_s: f64, "s", Rule::NonNegative, default(defaults::SETTLE_MAX_S) => settle_max_s, no_sweep;
            /// Settled: |body roll rate| below this, deg/s, > 0. Default 5.
            settle_roll_rate_dps: f64, "deg/s", Rule::Positive, default(defaults::SETTLE_ROLL_RATE_DPS) => settle_roll_rate_rps * DEG, no_sweep;
            /// Settled: calm (road contact, inside the stability boundary, |roll rate| below the level)
            /// for this long without a break, s, ≥ 0. Default 0.5.
            settle_hold_s: f64, "s", Rule::NonNegative, default(defaults::SETTLE_HOLD_S) => settle_hold_s, no_sweep;
        }
    };
}
pub(crate) use simulation_table;

/// The `[maneuver]` table: the steering input. Its fields depend on the `kind`.
macro_rules! maneuver_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `ramp_hold` (heavy-duty paper fig. 13), `j_turn` (NHTSA), `fishhook` (NHTSA), `sine_dwell`
            /// (FMVSS 126), `table` or `none`. Required.
            // By hand before the table: every other field depends on it, and its absence has
            // its own messages (validate.rs `scenario`); the word is the kind's code.
            #[word = " The kind's code (`params::maneuver_kind`)."]
            kind: ManeuverKind, "-", Rule::Any, by_hand => maneuver_kind, no_sweep;
            /// Time the steering input starts, s, ≥ 0, before `simulation.t_end_s` (not for `table`,
            /// `none`). Default 1.0.
            // The hook adds: before the end of the simulation.
            start_s: f64, "s", Rule::NonNegative, by_kind(|k| match k {
                ManeuverKind::Table | ManeuverKind::None => Use::Unused,
                _ => Use::Default(defaults::STEER_START_S),
            }) => steer_start_s, sweep;
            /// Steering-wheel rate, deg/s, > 0 (`ramp_hold`, `j_turn`, `fishhook`). Default: J-turn 1000,
            /// fishhook 720; `ramp_hold` needs `rate_dps` or `ramp_time_s`.
            // By hand for ramp_hold and j_turn: exclusive with ramp_time_s (word 0 with it).
            rate_dps: f64, "deg/s", Rule::Positive, by_kind(|k| match k {
                ManeuverKind::RampHold | ManeuverKind::JTurn => Use::Hand,
                ManeuverKind::Fishhook => Use::Default(defaults::FISHHOOK_RATE_DPS),
                _ => Use::Unused,
            }) => steer_rate_rps * DEG, sweep;
            /// Ramp duration, s, > 0 (`ramp_hold`, `j_turn`): the rate is |amplitude| / `ramp_time_s`, so
            /// every cell ramps over the same time. Exclusive with `rate_dps`.
            // Checked with rate_dps, at its place; no word (the rate of each cell follows from it).
            ramp_time_s: f64, "s", Rule::Positive, by_kind(|k| match k {
                ManeuverKind::RampHold | ManeuverKind::JTurn => Use::Hand,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// Sine-with-dwell frequency, Hz, > 0 (`sine_dwell`). Default 0.7.
            frequency_hz: f64, "Hz", Rule::Positive, by_kind(|k| match k {
                ManeuverKind::SineDwell => Use::Default(defaults::SINE_FREQUENCY_HZ),
                _ => Use::Unused,
            }) => sine_frequency_hz, sweep;
            /// Hold time, s, ≥ 0: sine-with-dwell dwell (default 0.5) or fishhook counter-steer hold
            /// (default 3.0).
            dwell_s: f64, "s", Rule::NonNegative, by_kind(|k| match k {
                ManeuverKind::SineDwell => Use::Default(defaults::SINE_DWELL_S),
                ManeuverKind::Fishhook => Use::Default(defaults::FISHHOOK_DWELL_S),
                _ => Use::Unused,
            }) => dwell_s, sweep;
            /// Fishhook: roll rate, deg/s, > 0, under which the reversal starts once the first steer is
            /// held (the roll-angle peak). Default 1.5.
            reversal_roll_rate_dps: f64, "deg/s", Rule::Positive, by_kind(|k| match k {
                ManeuverKind::Fishhook => Use::Default(defaults::FISHHOOK_REVERSAL_ROLL_RATE_DPS),
                _ => Use::Unused,
            }) => fishhook_reversal_roll_rate_rps * DEG, sweep;
            /// `table`: rows `[t_s, swa_deg]`, 2 to 16 rows, times ≥ 0 and strictly increasing, angles
            /// within the vehicle's `swa_max_deg`; linear between rows, held outside. Required for `table`.
            // Rows, not a number: checked by the hook (validate.rs `steering_table`), written into
            // the table words (`table_len`, `table_t_s`, `table_swa_rad`) by hand.
            table: SteeringRows, "-", Rule::Any, by_kind(|k| match k {
                ManeuverKind::Table => Use::Hand,
                _ => Use::Unused,
            }) => none, no_sweep;
        }
    };
}
pub(crate) use maneuver_table;

/// The `[road]` table: the road under the tires. Its fields but `friction_scale` are `iso8608`'s.
macro_rules! road_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `flat` or `iso8608` (a random road per run, by inverse FFT). Default `flat`.
            // By hand before the table (the other fields depend on it); no word of its own.
            kind: RoadKind, "-", Rule::Any, by_hand => none, no_sweep;
            // The iso8608 fields below are the road spec's (`model::road::RoadSpec`, validated
            // once the vehicle's track is known), not `Params` words: slot `none`.
            /// ISO 8608 class `A`…`H` (`iso8608`; exclusive with `gd_n0_m3`). Default `C`.
            // An enum, exclusive with gd_n0_m3: both by the hook at gd_n0_m3's place.
            class: RoadClass, "-", Rule::Any, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Displacement PSD at n0 = 0.1 cycles/m, m³, ≥ 0 (`iso8608`; exclusive with `class`).
            // Its sweep paths (road.gd_n0_m3, road.roughness_scale) set the per-run road spec
            // (param_path.rs).
            gd_n0_m3: f64, "m³", Rule::NonNegative, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// PSD slope w, > 0 (`iso8608`). Default 2.
            waviness: f64, "-", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(ISO_WAVINESS),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Road period, m, > 0 (`iso8608`; a longer run wraps). Default 409.6.
            length_m: f64, "m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(defaults::ROAD_LENGTH_M),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Grid spacing, m, > 0, with `n_max_cycles_per_m` ≤ 1/(2·dx) (`iso8608`). Default 0.1.
            dx_m: f64, "m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(defaults::ROAD_DX_M),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Lowest spatial frequency with roughness, cycles/m (`iso8608`). Default 0.011.
            n_min_cycles_per_m: f64, "cycles/m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(DEFAULT_N_MIN),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Highest spatial frequency with roughness, cycles/m, > `n_min_cycles_per_m`, ≤ 1/(2·dx)
            /// (`iso8608`). Default 2.83.
            n_max_cycles_per_m: f64, "cycles/m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(DEFAULT_N_MAX),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// `independent`, `identical` (the same profile on both sides) or `coherent` (an isotropic
            /// surface) (`iso8608`). Default `independent`.
            // An enum: the hook fills its default.
            coherence: CoherenceKind, "-", Rule::Any, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Track distance of `coherent` tracks, m, > 0. Default: the vehicle's load-weighted track.
            // By the hook: used only with coherence = "coherent" (a kind within the kind).
            coherence_track_m: f64, "m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// `random` (complex Gaussian, like a measured road) or `deterministic` (the exact PSD, random
            /// phase) (`iso8608`). Default `random`.
            // An enum: the hook fills its default.
            amplitudes: AmplitudesKind, "-", Rule::Any, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Road friction scaling μ_road / μ_tire applied to the tire's friction, > 0 (a frictionless
            /// road is an API-only setting). Default 1.
            // By hand before the table, so its message comes first, with a hint appended
            // (validate.rs `road`); every kind uses it.
            friction_scale: f64, "-", Rule::Positive, by_hand => road_friction_scale, sweep;
        }
    };
}
pub(crate) use road_table;

/// The `[rollover]` table: when a run counts as rolled over.
macro_rules! rollover_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Rollover roll angle, deg, 0 < · ≤ 180; 0 selects the vehicle's static tip angle
            /// atan(T/(2h)). Default 0.
            // By hand: 0 is allowed besides the rule's range (it means the static tip angle),
            // which no `Rule` says in its message.
            #[word = " 0 selects the static tip angle (the CG over the outer contact line)."]
            angle_deg: f64, "deg", ROLLOVER_ANGLE_RULE, by_hand => rollover_angle_rad * DEG, no_sweep;
            /// Follow the rollover with the free-body contact model (quarter turns counted) instead of
            /// freezing the run. Default false.
            // A bool: its word is 1 or 0, by hand.
            #[word = " 1: follow the rollover with the free-body contact model; 0: freeze at rollover."]
            follow: bool, "-", Rule::Any, by_hand => follow_rollover, no_sweep;
            /// Time-to-rollover warning level, s, > 0: a run's TTR warning (`runs.csv` `ttr_lead_s`) is
            /// the first time its predicted time to rollover (roll rate held) falls below it. Default 1.
            ttr_warning_s: f64, "s", Rule::Positive, default(defaults::TTR_WARNING_S) => ttr_warning_s, no_sweep;
        }
    };
}
pub(crate) use rollover_table;
