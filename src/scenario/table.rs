//! The parameter tables: every `[body]`, `[[axle]]` and `[axle.suspension]` field of a vehicle and
//! every `[initial]`, `[speed]`, `[maneuver]`, `[road]`, `[rollover]`, `[curb]`, `[simulation]`
//! and `[[sampling.param]]` field of a scenario declared once, as one line, and the generators
//! that turn a table into the code that used to be written by hand in four to six places.
//!
//! A table is a callback macro in the style of [`crate::model::tire`]'s `pac2002_table!`:
//! `body_table! { GENERATOR [HEAD] }` calls `GENERATOR! { [HEAD] LINES }`. Each line is
//!
//! ```text
//! /// Doc of the TOML field (its unit, rule and default in words; `docs/scenario.md` says the same).
//! name: TYPE, "unit", RULE, KIND => SLOT, SWEEP;
//! ```
//!
//! - `name`: the TOML key (and the Rust field of the raw and the checked struct).
//! - `TYPE`: the value's type, one token (`f64` for every number the generators check; `u8`,
//!   `bool`, an enum, a nested table or `SteeringRows` for `by_hand` fields).
//! - `"unit"`, `RULE`: the unit shown in sweep errors and the [`Rule`] the value must satisfy.
//! - `KIND`: `required` (a missing value is an error), `default(EXPR)` (absent = `EXPR`),
//!   `derived` (absent = a value computed from other fields, by hand in `vehicle.rs`, or in
//!   `validate.rs` for the `[speed]` gains and force limit that follow the vehicle's mass; the
//!   checked field is an `Option`), `off` (absent = 0, a feature that is off unless given: the checked
//!   field is an `Option`, `assign` writes 0 when absent, and the `check` echo shows the field only
//!   where the file gives it, so vehicles without the feature resolve as before), `by_hand`
//!   (checked and resolved by hand, at this field's place in the
//!   message order; used for the fields that are not one number with one rule: `tires_per_side`,
//!   `steered`, `ackermann_ratio`, `drive_share`, the spring kind and its variant fields,
//!   `speed.mode`, `simulation.seed`, `curb.y_m` with its "≠ 0", the `kind`s, `road.friction_scale`,
//!   `rollover.angle_deg` and `rollover.follow`), or `by_kind(|k| …)` in a table with kinds (below).
//! - `SLOT`: the `Params`/`AxleParams` field the value is written to, `SLOT * FACTOR` when the word
//!   is `FACTOR × value` (`FACTOR` one token: `0.5` for the half track from `track_m`, `DEG` =
//!   π/180 of `fields.rs` for a `_deg`/`_dps` field, the product `f64::to_radians` computes), or
//!   `none` (no word of its own, or a word
//!   written by hand: `cg_x_m` shifts every axle's `x_m`, `swa_max_deg` becomes radians).
//!   `required` and `default` fields with a slot are assigned by the generated `assign`; `derived`
//!   and `by_hand` ones by hand.
//! - `SWEEP`: `sweep` if a grid axis or a sampled parameter may vary it by path (the slot and the
//!   factor then make its [`crate::scenario::fields::Field`]), else `no_sweep`.
//!
//! The generators:
//!
//! - [`raw_struct!`] (in `file.rs`): the serde struct, every field `Option<TYPE>` with its doc,
//!   and `number(name)`, an `f64` field by name (the nominal values of sweep paths);
//! - [`checked_struct!`] (in `vehicle.rs`, and in `validate.rs` for the scenario tables): the
//!   checked struct (`TYPE` for `required`/`default`,
//!   `Option<TYPE>` for `derived`/`by_hand`), its `check` (the messages of `Ck::req`/`opt`/`check`,
//!   in declaration order, with a hook that runs the `by_hand` checks at their place), its
//!   `assign` into `Params`, and `resolved` (the raw struct with the defaults filled in, for the
//!   `check` echo and the sweep nominals);
//! - [`kinded_struct!`] (in `validate.rs`, `sweep_spec.rs`): the same for a table with kinds;
//! - [`field_list!`] (in `fields.rs`): the sweepable fields (name, unit, rule, slot offset, factor),
//!   the vehicle tables' and those of `scenario_fields()`.
//!
//! The sweep nominals of a table's paths are its resolved values, read with `number`
//! (`param_path.rs`): the resolved vehicle's tables, and the resolved scenario's.
//!
//! # Tables with kinds
//!
//! In `[maneuver]`, `[road]` and `[[sampling.param]]` a kind (`kind`, `dist`; by hand, before the
//! table: every other field depends on it) decides which fields are used and their defaults.
//! Such a line's `KIND` is `by_kind(|k| match k { … })`, a closure from the kind to a [`Use`]:
//! `Unused` (a value given is refused: "not used by maneuver kind "…"; remove it"; the checked
//! field is `None`, the word 0), `Default(x)`, `Required` or `Derived` (a number checked against
//! the line's rule; absent = `x`, an error, or `None` to be computed by hand) or `Hand` (checked
//! by the hook at its place). [`kinded_struct!`] checks the refused fields first, then the used ones
//! in declaration order, calling the hook after each (with the checked struct so far) for the
//! `Hand` fields and the rules across fields: `maneuver.start_s` before `t_end_s`, `rate_dps`
//! exclusive with `ramp_time_s` (`j_turn`: rate default 1000; `ramp_hold` needs one), the steering
//! `table` rows, `road.class` exclusive with `gd_n0_m3`, the enums' defaults, and
//! `coherence_track_m`, used only with `coherence = "coherent"` (a kind within the kind).
//!
//! What is not one line, and why:
//!
//! - `road.friction_scale` is a line (`by_hand`), but it is checked before the kind's fields, so
//!   its message comes first as it always has, and its message gets a hint appended.
//! - The `[road]` spec fields are not `Params` words (slot `none`): they make the road spec
//!   (`model::road::RoadSpec`), validated once the vehicle's track is known and resolved from it.
//! - The steering `table` (`maneuver`): rows `[t_s, swa_deg]`, checked row by row by the hook
//!   (`validate.rs` `steering_table`) and written into several words (`table_len`, `table_t_s`,
//!   `table_swa_rad`) by hand; the maneuver `kind`'s word is its code, also by hand.
//! - `rollover.angle_deg`: 0 (the default, the static tip angle) is allowed besides the rule's
//!   range (0, 180], which no [`Rule`] says in its message: `by_hand`.
//! - `[grid]` is not a table in this form: it holds no `Params` words and no sweep paths. Its
//!   values are lists (or ranges) that make the cells, and a `[[grid.axis]]` names its
//!   parameter by path and takes its rule and unit from it (`validate.rs` `grid`,
//!   `sweep_spec.rs`).
//! - `[sampling]`'s `samples` is one integer with its own message (`sweep_spec.rs`). Each
//!   `[[sampling.param]]` is a table with kinds (`sampled_param_table!`, the kind its `dist`):
//!   its numbers are in the units of the parameter its `param` path names, not `Params` words
//!   (slot `none`, `no_sweep`), checked against that parameter's rule over the distribution's
//!   support and against each other (lower ≤ upper, the truncated mass) by hand; `param`,
//!   `mode` and `name` are checked around the table, since they need the scenario.
//!
//! Adding a number with a single rule to a table is one line here plus its
//! `Params`/`AxleParams` field (and WGSL twin); see CONTRIBUTING.md.
//!
//! [`Rule`]: crate::scenario::check::Rule
//! [`Use`]: crate::scenario::table::Use

/// The `[body]` table: the sprung body, steering and body contact.
macro_rules! body_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// Sprung mass, kg, > 0. Required.
            sprung_mass_kg: f64, "kg", Rule::Positive, required => sprung_mass_kg, sweep;
            /// Sprung CG height above the road at static equilibrium, m, > 0. Required.
            cg_height_m: f64, "m", Rule::Positive, required => sprung_cg_height_m, sweep;
            /// Sprung CG lateral offset, m (positive left; payload offset). Default 0.
            cg_lateral_m: f64, "m", Rule::Any, default(0.0) => sprung_cg_lateral_m, sweep;
            /// Longitudinal position of the sprung CG in the frame of the axles' `x_m`, m (forward
            /// positive). Default 0 (axle positions are measured from the sprung CG).
            // No word of its own: it shifts every axle's `x_m` (vehicle.rs; its sweep path is
            // special-cased in param_path.rs).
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
            // `Params::swa_max_rad` is its value in radians (vehicle.rs).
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
            /// Lankarani–Nikravesh stiffness of body/roll-cage ground contact, N/m^n, > 0. Default 1e6.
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
            // The word is x_m − body.cg_x_m (vehicle.rs subtracts the CG position).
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
            tires_per_side: u8, "-", Rule::Any, by_hand => tires_per_side, no_sweep;
            /// Vertical stiffness of one tire, N/m, > 0. Default: the tire's `VERTICAL_STIFFNESS`.
            // By hand: "required" only when the tire gives none (vehicle.rs).
            tire_vertical_stiffness_npm: f64, "N/m", Rule::Positive, by_hand => tire_vertical_stiffness_npm, sweep;
            /// Vertical damping of one tire, N·s/m, ≥ 0. Default: the tire's `VERTICAL_DAMPING`.
            tire_vertical_damping_nspm: f64, "N·s/m", Rule::NonNegative, derived => tire_vertical_damping_nspm, sweep;
            /// Section width of one tire, m, ≥ 0: the free body's wheel lines touch the road with the
            /// lowest point of a toroidal tire of this cross-section diameter (its shoulder when tilted).
            /// Default 0 (a point at the tread centre).
            tire_section_width_m: f64, "m", Rule::NonNegative, default(0.0) => tire_section_width_m, sweep;
            /// Nominal rim radius (MF-Tyre `RIM_RADIUS`), m, 0 ≤ · and rim_radius_m +
            /// tire_bottom_offset_m < wheel_radius_m: in the free body a wheel line bottoms on its
            /// rim (docs/model.md §4.2). Default 0 (no bottoming).
            rim_radius_m: f64, "m", Rule::NonNegative, off => rim_radius_m, sweep;
            /// Rim width (MF-Tyre `RIM_WIDTH`), m, ≥ 0. Default 0.
            rim_width_m: f64, "m", Rule::NonNegative, off => rim_width_m, sweep;
            /// Distance to the rim at which bottoming starts (MF-Tyre `BOTTOM_OFFST`), m, ≥ 0. Default 0.
            tire_bottom_offset_m: f64, "m", Rule::NonNegative, off => tire_bottom_offset_m, sweep;
            /// Vertical stiffness of one bottomed tire (MF-Tyre `BOTTOM_STIFF`), N/m, ≥ 0; required > 0
            /// with a rim. Default 0.
            tire_bottom_stiffness_npm: f64, "N/m", Rule::NonNegative, off => tire_bottom_stiffness_npm, sweep;
            /// Whether the axle is steered. The first axle must be. Default false.
            steered: bool, "-", Rule::Any, by_hand => none, no_sweep;
            /// Ackermann lever ratio L_i/L_1 (`tan δ_i = ratio·tan δ_1`), ≠ 0; only on steered axles, 1 on
            /// the first. Default: from the geometry, L_i = x_i − (mean x of the unsteered axles).
            // By hand: rules that depend on `steered` and the axle index, default from all axles.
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
            /// `linear` or `gas`. Required.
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
            /// Length x_c of the exponential stiffness growth beyond the limit, m, > 0. Required.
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
            lateral_speed_mps: f64, "m/s", crate::scenario::common::INITIAL_LATERAL_SPEED_RULE, default(0.0) => init_lateral_speed_mps, sweep;
            /// Roll angle, deg, |·| < 90 (positive right side down): a rigid rotation about the outer tire
            /// contact line, inner wheels lifted. Default 0.
            roll_deg: f64, "deg", Rule::Open(-90.0, 90.0), default(0.0) => init_roll_rad * DEG, sweep;
            /// Roll rate, deg/s. Default 0.
            roll_rate_dps: f64, "deg/s", crate::scenario::common::INITIAL_ROLL_RATE_RULE, default(0.0) => init_roll_rate_rps * DEG, sweep;
            /// Release height, m, ≥ 0: 0 starts on the road; > 0 releases the vehicle airborne at
            /// `roll_deg`, with its lowest wheel contact point this high above the road and the lateral
            /// speed (of the CG) and roll rate given (SAE J2114 dolly rollover). Default 0.
            height_m: f64, "m", Rule::NonNegative, default(0.0) => init_height_m, sweep;
        }
    };
}
pub(crate) use initial_table;

/// The `[speed]` table: speed control, a PID on `target − speed` giving the total drive force.
macro_rules! speed_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `pid` or `free`. Default `pid`.
            // An enum; validate.rs fills the default and writes its code.
            mode: SpeedMode, "-", Rule::Any, by_hand => none, no_sweep;
            /// Proportional gain, N/(m/s), ≥ 0. Default 3·m (m = total vehicle mass, kg).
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
            /// Contact stiffness K, N/m^exponent, > 0. Default 1.5e7.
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
            /// RK4 time step, s, > 0 and ≤ 0.5/ω of the stiffest wheel-hop mode. Default 0.001.
            // The wheel-hop bound needs the vehicle (validate.rs `scenario`).
            dt_s: f64, "s", Rule::Positive, default(defaults::DT_S) => dt_s, no_sweep;
            /// Simulated time, s, > dt_s. Required.
            t_end_s: f64, "s", Rule::Positive, required => t_end_s, no_sweep;
            /// Master seed of the random numbers (road realizations, later sampling). Default 0.
            // An integer, unchecked; validate.rs fills the default.
            seed: u64, "-", Rule::Any, by_hand => none, no_sweep;
            /// Gravity, m/s², > 0. Default 9.81.
            gravity_mps2: f64, "m/s²", Rule::Positive, default(defaults::GRAVITY_MPS2) => gravity_mps2, sweep;
            /// Longest continuation after `t_end_s` of a run not settled there, s, ≥ 0 (0: none; runs
            /// not settled at `t_end_s` are then `undecided`). Default 10.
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

// ---------------------------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------------------------

/// `TABLE! { raw_struct [ATTRS struct Name] }`: the serde struct of a table, every field
/// `Option<TYPE>` with the line's doc.
macro_rules! raw_struct {
    ([$(#[$m:meta])* struct $raw:ident]
     $( $(#[doc = $doc:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        $(#[$m])*
        pub struct $raw {
            $( $(#[doc = $doc])* pub $name: Option<$ty>, )*
        }

        impl $raw {
            /// The value of the `f64` field `name` (`None`: not set, or not an `f64` field):
            /// the nominal of a sweep path, read from the resolved table.
            #[allow(dead_code)]
            pub(crate) fn number(&self, name: &str) -> Option<f64> {
                match name {
                    $( stringify!($name) => $crate::scenario::table::number_of!($ty, self.$name), )*
                    _ => None,
                }
            }
        }
    };
}
pub(crate) use raw_struct;

/// `TABLE! { checked_struct [ATTRS struct Checked: Raw => Params;] }`: the checked struct and its
/// `check`, `assign` and `resolved` (see the module docs). Needs `Ck` and `Rule` in scope.
macro_rules! checked_struct {
    ([$(#[$m:meta])* struct $checked:ident: $raw:ident => $params:ty;]
     $( $(#[doc = $doc:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        $(#[$m])*
        pub(crate) struct $checked {
            $( $(#[doc = $doc])* pub(crate) $name: $crate::scenario::table::checked_ty!($kind, $ty), )*
        }

        impl $checked {
            /// Checks every field in declaration order (the path of field `n` is `at(n)`); a
            /// `by_hand` field calls `hand(name, ck)` at its place. On a violation, the raw
            /// struct with the values that passed (defaults filled in).
            #[allow(unused_variables)]
            pub(crate) fn check(
                raw: &$raw,
                ck: &mut Ck,
                at: &dyn Fn(&str) -> String,
                hand: &mut dyn FnMut(&'static str, &mut Ck),
            ) -> Result<$checked, $raw> {
                let start = ck.count();
                $(
                    let $name = $crate::scenario::table::check_one!(
                        raw.$name, ck, at(stringify!($name)), $rule, hand, $name, $kind $(($dflt))?
                    );
                )*
                let all = || -> Option<$checked> {
                    Some($checked {
                        $( $name: $crate::scenario::table::lift!($kind, $name)?, )*
                    })
                };
                match all() {
                    Some(c) if ck.count() == start => Ok(c),
                    _ => Err($raw { $( $name: $crate::scenario::table::lower!($kind, $name), )* }),
                }
            }

            /// Writes the `required` and `default` fields that have a slot into `p` (the
            /// `derived` and `by_hand` ones are written by hand).
            #[allow(unused_variables)]
            pub(crate) fn assign(&self, p: &mut $params) {
                $( $crate::scenario::table::assign_one!(p, self.$name, $kind, $slot $(* $a)?); )*
            }

            /// The raw struct with every checked value (defaults filled in); `derived` and
            /// `by_hand` fields as given.
            pub(crate) fn resolved(&self) -> $raw {
                $raw { $( $name: $crate::scenario::table::resolved_one!($kind, self.$name), )* }
            }
        }
    };
}
pub(crate) use checked_struct;

/// `TABLE! { field_list [fn name -> Params;] }`: `fn name() -> Vec<Field>` with the `sweep`
/// fields. Needs `Field`, `Rule` and `offset_of` in scope.
macro_rules! field_list {
    ([fn $f:ident -> $params:ty;]
     $( $(#[doc = $doc:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        pub(crate) fn $f() -> Vec<Field> {
            #[allow(unused_mut)]
            let mut v = Vec::new();
            $( $crate::scenario::table::field_entry!(v, $params, $name, $unit, $rule, $sweep, $slot $(* $a)?); )*
            v
        }
    };
}
pub(crate) use field_list;

// Per-line helpers of the generators.

/// An `f64` field's value as a number; fields of other types are not numbers.
macro_rules! number_of {
    (f64, $v:expr) => {
        $v
    };
    ($ty:tt, $v:expr) => {
        None
    };
}
pub(crate) use number_of;

macro_rules! checked_ty {
    (required, $ty:ty) => { $ty };
    (default, $ty:ty) => { $ty };
    (derived, $ty:ty) => { Option<$ty> };
    (off, $ty:ty) => { Option<$ty> };
    (by_hand, $ty:ty) => { Option<$ty> };
}
pub(crate) use checked_ty;

macro_rules! check_one {
    ($v:expr, $ck:ident, $path:expr, $rule:expr, $hand:ident, $name:ident, required) => {
        $ck.req(&$path, $v, $rule)
    };
    ($v:expr, $ck:ident, $path:expr, $rule:expr, $hand:ident, $name:ident, default($d:expr)) => {
        $ck.opt(&$path, $v, $d, $rule)
    };
    ($v:expr, $ck:ident, $path:expr, $rule:expr, $hand:ident, $name:ident, derived) => {
        $v.and_then(|x| $ck.check(&$path, x, $rule))
    };
    ($v:expr, $ck:ident, $path:expr, $rule:expr, $hand:ident, $name:ident, off) => {
        $v.and_then(|x| $ck.check(&$path, x, $rule))
    };
    ($v:expr, $ck:ident, $path:expr, $rule:expr, $hand:ident, $name:ident, by_hand) => {{
        $hand(stringify!($name), $ck);
        $v.clone()
    }};
}
pub(crate) use check_one;

/// The checked value as `Option<checked type>` (`None`: it failed).
macro_rules! lift {
    (required, $x:ident) => {
        $x
    };
    (default, $x:ident) => {
        $x
    };
    (derived, $x:ident) => {
        Some($x)
    };
    (off, $x:ident) => {
        Some($x)
    };
    (by_hand, $x:ident) => {
        Some($x.clone())
    };
}
pub(crate) use lift;

/// The checked value as the raw field (`None`: absent or failed).
macro_rules! lower {
    ($kind:ident, $x:ident) => {
        $x
    };
}
pub(crate) use lower;

macro_rules! assign_one {
    ($p:ident, $v:expr, derived, $($slot:tt)*) => {};
    ($p:ident, $v:expr, by_hand, $($slot:tt)*) => {};
    ($p:ident, $v:expr, off, $slot:ident) => {
        $p.$slot = $v.unwrap_or(0.0);
    };
    ($p:ident, $v:expr, $kind:ident, none) => {};
    ($p:ident, $v:expr, $kind:ident, $slot:ident) => {
        $p.$slot = $v;
    };
    ($p:ident, $v:expr, $kind:ident, $slot:ident * $a:tt) => {
        $p.$slot = $a * $v;
    };
}
pub(crate) use assign_one;

macro_rules! resolved_one {
    (required, $v:expr) => {
        Some($v)
    };
    (default, $v:expr) => {
        Some($v)
    };
    (derived, $v:expr) => {
        $v
    };
    (off, $v:expr) => {
        $v
    };
    (by_hand, $v:expr) => {
        $v.clone()
    };
}
pub(crate) use resolved_one;

macro_rules! field_entry {
    ($v:ident, $params:ty, $name:ident, $unit:literal, $rule:expr, no_sweep, $($slot:tt)*) => {};
    ($v:ident, $params:ty, $name:ident, $unit:literal, $rule:expr, sweep, $slot:ident) => {
        $v.push(Field {
            name: stringify!($name),
            unit: $unit,
            rule: $rule,
            offset: offset_of!($params, $slot),
            a: 1.0,
        });
    };
    ($v:ident, $params:ty, $name:ident, $unit:literal, $rule:expr, sweep, $slot:ident * $a:tt) => {
        $v.push(Field {
            name: stringify!($name),
            unit: $unit,
            rule: $rule,
            offset: offset_of!($params, $slot),
            a: $a,
        });
    };
}
pub(crate) use field_entry;

#[cfg(test)]
mod tests {
    use crate::model::params::Params;
    use crate::scenario::check::Ck;
    use crate::scenario::file::{AxleFile, BodyFile};
    use crate::scenario::vehicle::Body;

    fn body() -> BodyFile {
        BodyFile {
            sprung_mass_kg: Some(1200.0),
            cg_height_m: Some(0.6),
            cg_lateral_m: None,
            cg_x_m: None,
            roll_inertia_kgm2: Some(400.0),
            pitch_inertia_kgm2: Some(1400.0),
            yaw_inertia_kgm2: Some(1600.0),
            steering_ratio: Some(16.0),
            swa_max_deg: Some(540.0),
            rolling_resistance: None,
            half_width_m: None,
            sill_height_m: Some(0.25),
            roof_height_m: None,
            roof_half_width_m: None,
            contact_stiffness: None,
            contact_exponent: None,
            contact_restitution: None,
            contact_friction: None,
        }
    }

    #[test]
    fn a_checked_body_has_its_defaults_and_writes_its_slots() {
        let mut ck = Ck::new("v.toml", "");
        let b = Body::check(&body(), &mut ck, &|n| format!("body.{n}"), &mut |_, _| {})
            .unwrap_or_else(|_| panic!("valid body refused: {:?}", ck.errs));
        assert_eq!(b.rolling_resistance, 0.01);
        assert_eq!(b.sill_height_m, Some(0.25));
        assert_eq!(b.half_width_m, None);
        let mut p = Params::<f64>::default();
        b.assign(&mut p);
        assert_eq!(p.sprung_mass_kg, 1200.0);
        assert_eq!(p.body_contact_stiffness, 1.0e6);
        // `derived` and `none` fields are written by hand.
        assert_eq!(p.body_bottom_height_m, 0.0);
        assert_eq!(p.swa_max_rad, 0.0);
        let r = b.resolved();
        assert_eq!(r.number("rolling_resistance"), Some(0.01));
        assert_eq!(r.number("roof_height_m"), None);
        assert_eq!(r.number("no_such_field"), None);
    }

    #[test]
    fn body_violations_come_in_declaration_order_with_what_passed() {
        let mut raw = body();
        raw.contact_friction = Some(-1.0);
        raw.sprung_mass_kg = None;
        raw.steering_ratio = Some(f64::NAN);
        let mut ck = Ck::new("v.toml", "");
        let partial = match Body::check(&raw, &mut ck, &|n| format!("body.{n}"), &mut |_, _| {}) {
            Ok(_) => panic!("an invalid body passed"),
            Err(p) => p,
        };
        let got: Vec<(&str, &str)> = ck
            .errs
            .iter()
            .map(|v| (v.field.as_str(), v.reason.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                ("body.sprung_mass_kg", "required field missing"),
                ("body.steering_ratio", "must be finite, got NaN"),
                ("body.contact_friction", "must be ≥ 0, got -1"),
            ]
        );
        assert_eq!(partial.cg_height_m, Some(0.6));
        assert_eq!(partial.cg_lateral_m, Some(0.0));
        assert_eq!(partial.sprung_mass_kg, None);
    }

    #[test]
    fn number_reads_only_f64_fields() {
        let a = AxleFile {
            x_m: Some(1.2),
            track_m: None,
            spring_half_spacing_m: None,
            wheel_radius_m: None,
            unsprung_mass_kg: None,
            unsprung_roll_inertia_kgm2: None,
            roll_centre_height_m: None,
            tires_per_side: Some(2),
            tire_vertical_stiffness_npm: None,
            tire_vertical_damping_nspm: None,
            tire_section_width_m: None,
            rim_radius_m: None,
            rim_width_m: None,
            tire_bottom_offset_m: None,
            tire_bottom_stiffness_npm: None,
            steered: Some(true),
            ackermann_ratio: None,
            arb_nmprad: None,
            drive_share: None,
            suspension: None,
        };
        assert_eq!(a.number("x_m"), Some(1.2));
        assert_eq!(a.number("tires_per_side"), None);
        assert_eq!(a.number("steered"), None);
    }

    #[test]
    fn the_scenario_tables_sweep_fields_are_declared_in_order_with_their_factors() {
        use crate::scenario::fields::{scenario_fields, DEG};
        macro_rules! o {
            ($slot:ident) => {
                std::mem::offset_of!(Params<f64>, $slot)
            };
        }
        let got: Vec<(&str, &str, &str, usize, f64)> = scenario_fields()
            .iter()
            .flat_map(|(t, fs)| fs.iter().map(move |f| (*t, f.name, f.unit, f.offset, f.a)))
            .filter(|(t, ..)| matches!(*t, "initial" | "speed" | "curb" | "simulation"))
            .collect();
        assert_eq!(
            got,
            [
                (
                    "initial",
                    "lateral_speed_mps",
                    "m/s",
                    o!(init_lateral_speed_mps),
                    1.0
                ),
                ("initial", "roll_deg", "deg", o!(init_roll_rad), DEG),
                (
                    "initial",
                    "roll_rate_dps",
                    "deg/s",
                    o!(init_roll_rate_rps),
                    DEG
                ),
                ("initial", "height_m", "m", o!(init_height_m), 1.0),
                ("speed", "kp_nspm", "N/(m/s)", o!(pid_kp), 1.0),
                ("speed", "ki_npm", "N/m", o!(pid_ki), 1.0),
                ("speed", "kd_ns2pm", "N·s²/m", o!(pid_kd), 1.0),
                ("speed", "filter_s", "s", o!(pid_filter_s), 1.0),
                ("speed", "force_max_n", "N", o!(drive_force_max_n), 1.0),
                ("curb", "y_m", "m", o!(curb_y_m), 1.0),
                ("curb", "height_m", "m", o!(curb_height_m), 1.0),
                ("curb", "stiffness", "N/m^n", o!(curb_stiffness), 1.0),
                ("curb", "exponent", "-", o!(curb_exponent), 1.0),
                ("curb", "restitution", "-", o!(curb_restitution), 1.0),
                ("simulation", "gravity_mps2", "m/s²", o!(gravity_mps2), 1.0),
            ]
        );
        // `DEG · x` is the word `f64::to_radians` wrote before, bit for bit.
        for x in [0.0, 1.0, -37.5, 89.999, 1.5, 5.0, 1000.0] {
            assert_eq!((DEG * x).to_bits(), x.to_radians().to_bits());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tables with kinds: `[maneuver]`, `[road]`; and `[rollover]`
// ---------------------------------------------------------------------------------------------

/// How one kind of a table with kinds (`[maneuver]`'s `kind`, `[road]`'s `kind`) uses a field:
/// the value of a line's `by_kind(|k| …)` column for kind `k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Use {
    /// Not used: a value given is refused (`not used by … kind "…"; remove it`), the checked
    /// field is `None` and its word 0.
    Unused,
    /// Used; absent = this value; checked against the line's rule (numbers only).
    Default(f64),
    /// Used and required; checked against the line's rule (numbers only).
    Required,
    /// Used; absent = `None`, a value computed by hand after the check (as `derived`); a value
    /// given is checked against the line's rule (numbers only).
    Derived,
    /// Used; checked by the hook at the field's place.
    Hand,
}

/// The `[maneuver]` table: the steering input. Its fields depend on the `kind`.
macro_rules! maneuver_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// `ramp_hold`, `j_turn`, `fishhook`, `sine_dwell`, `table` or `none`. Required.
            // By hand before the table: every other field depends on it, and its absence has
            // its own messages (validate.rs `scenario`); the word is the kind's code.
            kind: ManeuverKind, "-", Rule::Any, by_hand => maneuver_kind, no_sweep;
            /// Time the steering input starts, s, ≥ 0 (not for `table`, `none`). Default 1.0.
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
            /// held. Default 1.5.
            reversal_roll_rate_dps: f64, "deg/s", Rule::Positive, by_kind(|k| match k {
                ManeuverKind::Fishhook => Use::Default(defaults::FISHHOOK_REVERSAL_ROLL_RATE_DPS),
                _ => Use::Unused,
            }) => fishhook_reversal_roll_rate_rps * DEG, sweep;
            /// `table`: rows `[t_s, swa_deg]`, 2 to 16 rows, times ≥ 0 and strictly increasing, angles
            /// within the vehicle's `swa_max_deg`. Required for `table`.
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
            /// `flat` or `iso8608`. Default `flat`.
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
            /// Grid spacing, m, > 0 (`iso8608`). Default 0.1.
            dx_m: f64, "m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(defaults::ROAD_DX_M),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Lowest spatial frequency with roughness, cycles/m (`iso8608`). Default 0.011.
            n_min_cycles_per_m: f64, "cycles/m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(DEFAULT_N_MIN),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Highest spatial frequency with roughness, cycles/m, ≤ 1/(2·dx) (`iso8608`). Default 2.83.
            n_max_cycles_per_m: f64, "cycles/m", Rule::Positive, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Default(DEFAULT_N_MAX),
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// `independent`, `identical` or `coherent` (`iso8608`). Default `independent`.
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
            /// `random` or `deterministic` (`iso8608`). Default `random`.
            // An enum: the hook fills its default.
            amplitudes: AmplitudesKind, "-", Rule::Any, by_kind(|k| match k {
                RoadKind::Iso8608 => Use::Hand,
                RoadKind::Flat => Use::Unused,
            }) => none, no_sweep;
            /// Road friction scaling μ_road / μ_tire applied to the tire's friction, > 0. Default 1.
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
            angle_deg: f64, "deg", crate::scenario::common::ROLLOVER_ANGLE_RULE, by_hand => rollover_angle_rad * DEG, no_sweep;
            /// Follow the rollover with the free-body contact model (quarter turns counted) instead of
            /// freezing the run. Default false.
            // A bool: its word is 1 or 0, by hand.
            follow: bool, "-", Rule::Any, by_hand => follow_rollover, no_sweep;
            /// Time-to-rollover warning level, s, > 0: a run's TTR warning (`runs.csv` `ttr_lead_s`) is
            /// the first time its predicted time to rollover falls below it. Default 1.
            ttr_warning_s: f64, "s", Rule::Positive, default(defaults::TTR_WARNING_S) => ttr_warning_s, no_sweep;
        }
    };
}
pub(crate) use rollover_table;

/// The `[[sampling.param]]` table: one sampled parameter; its `dist` picks its numbers.
macro_rules! sampled_param_table {
    ($then:ident [$($head:tt)*]) => {
        $then! { [$($head)*]
            /// The parameter, by path (as `[[grid.axis]]`'s `param`). Required.
            // By hand before the table: it resolves against the scenario (sweep_spec.rs `param`).
            param: String, "-", Rule::Any, by_hand => none, no_sweep;
            /// `fixed`, `normal`, `truncated_normal`, `uniform` or `log_normal`. Required.
            // By hand before the table: the kind.
            dist: DistKind, "-", Rule::Any, by_hand => none, no_sweep;
            /// `absolute` (the numbers are values) or `scale` (factors on the nominal). Default `absolute`.
            // By hand (sweep_spec.rs `sweep_spec`).
            mode: ValueMode, "-", Rule::Any, by_hand => none, no_sweep;
            /// Column name in `runs.csv`. Default: the path, with `:scale` appended in scale mode.
            // By hand after the table: it needs the resolved path (sweep_spec.rs `column_name`).
            name: String, "-", Rule::Any, by_hand => none, no_sweep;
            // The numbers below are in the units of `param` (unit "-" here), not `Params` words;
            // the parameter's own rule is checked over the distribution's support, and the rules
            // across them (lower ≤ upper, the truncated mass, …) by hand (sweep_spec.rs).
            /// `fixed`: the value. Required there.
            value: f64, "-", Rule::Any, by_kind(|k| match k {
                DistKind::Fixed => Use::Required,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `normal`, `truncated_normal`: mean of the (parent) normal. Required there.
            mean: f64, "-", Rule::Any, by_kind(|k| match k {
                DistKind::Normal | DistKind::TruncatedNormal => Use::Required,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `normal`, `truncated_normal`: standard deviation of the (parent) normal, ≥ 0. Required there.
            sd: f64, "-", Rule::NonNegative, by_kind(|k| match k {
                DistKind::Normal | DistKind::TruncatedNormal => Use::Required,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `uniform` (required), `truncated_normal` (default mean − 6 sd): lower bound.
            lower: f64, "-", Rule::Any, by_kind(|k| match k {
                DistKind::Uniform => Use::Required,
                DistKind::TruncatedNormal => Use::Derived,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `uniform` (required), `truncated_normal` (default mean + 6 sd): upper bound, ≥ lower.
            upper: f64, "-", Rule::Any, by_kind(|k| match k {
                DistKind::Uniform => Use::Required,
                DistKind::TruncatedNormal => Use::Derived,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `log_normal`: mean of ln X. Required there.
            log_mean: f64, "-", Rule::Any, by_kind(|k| match k {
                DistKind::LogNormal => Use::Required,
                _ => Use::Unused,
            }) => none, no_sweep;
            /// `log_normal`: standard deviation of ln X, ≥ 0. Required there.
            log_sd: f64, "-", Rule::NonNegative, by_kind(|k| match k {
                DistKind::LogNormal => Use::Required,
                _ => Use::Unused,
            }) => none, no_sweep;
        }
    };
}
pub(crate) use sampled_param_table;

/// `TABLE! { kinded_struct [ATTRS struct Checked: Raw => Params; kind KindType;] }`: the checked
/// struct of a table whose fields depend on a kind (every line `by_kind(|k| …)` or `by_hand`;
/// every checked field an `Option`, `None` where the kind does not use it), with
///
/// - `check(raw, kind, ck, at, why, hook)`: first every field the kind does not use but the
///   file gives (`not used {why}; remove it`), then, in declaration order, every used field:
///   its default and rule for `Use::Default`, then `hook(name, &mut checked, ck)`, which checks
///   the `Use::Hand` and `by_hand` fields (and fills them in) and adds rules across fields;
///   `None` if a message was added;
/// - `rule(name)`: the line's rule, for the hook;
/// - `assign`: the words of the `by_kind` fields with a slot (0 where the kind does not use
///   them); `resolved`: the raw struct with the checked values.
///
/// Needs `Ck`, `Rule` and `Use` in scope.
macro_rules! kinded_struct {
    ([$(#[$m:meta])* struct $checked:ident: $raw:ident => $params:ty; kind $kty:ty;]
     $( $(#[doc = $doc:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($use:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        $(#[$m])*
        pub(crate) struct $checked {
            $( $(#[doc = $doc])* pub(crate) $name: Option<$ty>, )*
        }

        impl $checked {
            /// The rule of field `name` (`Rule::Any` for an unknown name).
            #[allow(dead_code)]
            pub(crate) fn rule(name: &str) -> Rule {
                match name {
                    $( stringify!($name) => $rule, )*
                    _ => Rule::Any,
                }
            }

            /// Checks `raw` for `kind` (see [`kinded_struct!`]); the path of field `n` is `at(n)`.
            pub(crate) fn check(
                raw: &$raw,
                kind: $kty,
                ck: &mut Ck,
                at: &dyn Fn(&str) -> String,
                why: &str,
                hook: &mut dyn FnMut(&'static str, &mut $checked, &mut Ck),
            ) -> Option<$checked> {
                let start = ck.count();
                $( $crate::scenario::table::kind_unused!(
                    raw.$name, ck, at(stringify!($name)), why, kind, $kind $(($use))?
                ); )*
                let mut out = $checked { $( $name: None, )* };
                $( $crate::scenario::table::kind_check!(
                    $ty, out, $name, raw.$name, ck, at(stringify!($name)), $rule, kind, hook,
                    $kind $(($use))?
                ); )*
                (ck.count() == start).then_some(out)
            }

            /// Writes the `by_kind` fields that have a slot into `p` (0 where not used).
            #[allow(dead_code, unused_variables)]
            pub(crate) fn assign(&self, p: &mut $params) {
                $( $crate::scenario::table::kind_assign!(p, self.$name, $kind, $slot $(* $a)?); )*
            }

            /// The raw struct with the checked values.
            #[allow(dead_code)]
            pub(crate) fn resolved(&self) -> $raw {
                $raw { $( $name: self.$name.clone(), )* }
            }
        }
    };
}
pub(crate) use kinded_struct;

macro_rules! kind_unused {
    ($v:expr, $ck:ident, $path:expr, $why:ident, $k:ident, by_kind($use:expr)) => {
        if ($use)($k) == $crate::scenario::table::Use::Unused {
            $ck.unused(&$path, &$v, $why);
        }
    };
    ($v:expr, $ck:ident, $path:expr, $why:ident, $k:ident, by_hand) => {};
}
pub(crate) use kind_unused;

macro_rules! kind_check {
    (f64, $out:ident, $name:ident, $v:expr, $ck:ident, $path:expr, $rule:expr, $k:ident,
     $hook:ident, by_kind($use:expr)) => {
        match ($use)($k) {
            $crate::scenario::table::Use::Unused => {}
            u => {
                use $crate::scenario::table::Use as U;
                match u {
                    U::Default(d) => $out.$name = $ck.opt(&$path, $v, d, $rule),
                    U::Required => $out.$name = $ck.req(&$path, $v, $rule),
                    U::Derived => $out.$name = $v.and_then(|x| $ck.check(&$path, x, $rule)),
                    U::Unused | U::Hand => {}
                }
                $hook(stringify!($name), &mut $out, $ck);
            }
        }
    };
    ($ty:tt, $out:ident, $name:ident, $v:expr, $ck:ident, $path:expr, $rule:expr, $k:ident,
     $hook:ident, by_kind($use:expr)) => {
        // Not a number: used means checked by the hook.
        match ($use)($k) {
            $crate::scenario::table::Use::Unused => {}
            u => {
                debug_assert_eq!(
                    u,
                    $crate::scenario::table::Use::Hand,
                    "{} is not a number",
                    stringify!($name)
                );
                $hook(stringify!($name), &mut $out, $ck);
            }
        }
    };
    ($ty:tt, $out:ident, $name:ident, $v:expr, $ck:ident, $path:expr, $rule:expr, $k:ident,
     $hook:ident, by_hand) => {
        $hook(stringify!($name), &mut $out, $ck);
    };
}
pub(crate) use kind_check;

macro_rules! kind_assign {
    ($p:ident, $v:expr, by_hand, $($slot:tt)*) => {};
    ($p:ident, $v:expr, by_kind, none) => {};
    ($p:ident, $v:expr, by_kind, $slot:ident) => {
        $p.$slot = $v.unwrap_or(0.0);
    };
    ($p:ident, $v:expr, by_kind, $slot:ident * $a:tt) => {
        $p.$slot = $a * $v.unwrap_or(0.0);
    };
}
pub(crate) use kind_assign;

#[cfg(test)]
mod kinded_tests {
    use crate::model::params::Params;
    use crate::scenario::check::{Ck, Rule};
    use crate::scenario::file::{ManeuverFile, ManeuverKind, RoadFile, RoadKind};
    use crate::scenario::validate::{Maneuver, RoadTable};

    fn maneuver() -> ManeuverFile {
        ManeuverFile {
            kind: None,
            start_s: None,
            rate_dps: None,
            ramp_time_s: None,
            frequency_hz: None,
            dwell_s: None,
            reversal_roll_rate_dps: None,
            table: None,
        }
    }

    fn messages(ck: &Ck) -> Vec<(&str, &str)> {
        ck.errs
            .iter()
            .map(|v| (v.field.as_str(), v.reason.as_str()))
            .collect()
    }

    #[test]
    fn a_kind_gets_its_defaults_and_leaves_the_other_fields_unset() {
        let mut ck = Ck::new("s.toml", "");
        let mut hooked = Vec::new();
        let m = Maneuver::check(
            &maneuver(),
            ManeuverKind::Fishhook,
            &mut ck,
            &|n| format!("maneuver.{n}"),
            "by maneuver kind \"fishhook\"",
            &mut |name, _, _| hooked.push(name),
        )
        .unwrap_or_else(|| panic!("a valid fishhook refused: {:?}", ck.errs));
        assert_eq!(m.start_s, Some(1.0));
        assert_eq!(m.rate_dps, Some(720.0));
        assert_eq!(m.dwell_s, Some(3.0));
        assert_eq!(m.reversal_roll_rate_dps, Some(1.5));
        assert_eq!(
            (m.ramp_time_s, m.frequency_hz, &m.table),
            (None, None, &None)
        );
        // The hook runs at the place of every field the kind uses, and of the `by_hand` kind.
        assert_eq!(
            hooked,
            [
                "kind",
                "start_s",
                "rate_dps",
                "dwell_s",
                "reversal_roll_rate_dps"
            ]
        );
        let mut p = Params::<f64>::default();
        p.sine_frequency_hz = 9.0;
        m.assign(&mut p);
        assert_eq!(p.steer_start_s, 1.0);
        assert_eq!(p.steer_rate_rps.to_bits(), 720f64.to_radians().to_bits());
        // Not used by the kind: its word is 0.
        assert_eq!(p.sine_frequency_hz, 0.0);
        let r = m.resolved();
        assert_eq!(r.number("dwell_s"), Some(3.0));
        assert_eq!(r.number("frequency_hz"), None);
    }

    #[test]
    fn refused_fields_come_first_then_the_used_ones_in_declaration_order() {
        let mut raw = maneuver();
        raw.reversal_roll_rate_dps = Some(-2.0);
        raw.dwell_s = Some(f64::NAN);
        raw.frequency_hz = Some(0.7);
        raw.table = Some(vec![vec![0.0, 1.0]]);
        let mut ck = Ck::new("s.toml", "");
        let m = Maneuver::check(
            &raw,
            ManeuverKind::Fishhook,
            &mut ck,
            &|n| format!("maneuver.{n}"),
            "by maneuver kind \"fishhook\"",
            &mut |_, _, _| {},
        );
        assert!(m.is_none());
        assert_eq!(
            messages(&ck),
            [
                (
                    "maneuver.frequency_hz",
                    "not used by maneuver kind \"fishhook\"; remove it"
                ),
                (
                    "maneuver.table",
                    "not used by maneuver kind \"fishhook\"; remove it"
                ),
                ("maneuver.dwell_s", "must be finite, got NaN"),
                ("maneuver.reversal_roll_rate_dps", "must be > 0, got -2"),
            ]
        );
    }

    #[test]
    fn a_flat_road_refuses_the_iso8608_fields() {
        let raw = RoadFile {
            kind: Some(RoadKind::Flat),
            class: None,
            gd_n0_m3: None,
            waviness: Some(2.0),
            length_m: None,
            dx_m: Some(0.1),
            n_min_cycles_per_m: None,
            n_max_cycles_per_m: None,
            coherence: None,
            coherence_track_m: None,
            amplitudes: None,
            friction_scale: Some(0.8),
        };
        let why = "by road kind \"flat\"";
        let at = |n: &str| format!("road.{n}");
        let mut ck = Ck::new("s.toml", "");
        assert!(
            RoadTable::check(&raw, RoadKind::Flat, &mut ck, &at, why, &mut |_, _, _| {}).is_none()
        );
        assert_eq!(
            messages(&ck),
            [
                ("road.waviness", "not used by road kind \"flat\"; remove it"),
                ("road.dx_m", "not used by road kind \"flat\"; remove it"),
            ]
        );
        let mut ck = Ck::new("s.toml", "");
        let c = RoadTable::check(
            &raw,
            RoadKind::Iso8608,
            &mut ck,
            &at,
            why,
            &mut |_, _, _| {},
        )
        .unwrap_or_else(|| panic!("refused: {:?}", ck.errs));
        assert_eq!(
            (c.waviness, c.length_m, c.dx_m),
            (Some(2.0), Some(409.6), Some(0.1))
        );
        assert_eq!(RoadTable::rule("gd_n0_m3"), Rule::NonNegative);
    }

    #[test]
    fn a_dist_requires_its_numbers_and_leaves_derived_bounds_to_the_caller() {
        use crate::scenario::file::{DistKind, SampledParamFile};
        use crate::scenario::sweep_spec::DistTable;
        let mut raw = SampledParamFile {
            param: Some("body.sprung_mass_kg".into()),
            dist: Some(DistKind::Uniform),
            mode: None,
            name: None,
            value: None,
            mean: Some(1.0),
            sd: None,
            lower: None,
            upper: Some(2.0),
            log_mean: None,
            log_sd: None,
        };
        let at = |n: &str| format!("sampling.param[0].{n}");
        let why = "by dist \"uniform\"";
        let mut ck = Ck::new("s.toml", "");
        assert!(DistTable::check(
            &raw,
            DistKind::Uniform,
            &mut ck,
            &at,
            why,
            &mut |_, _, _| {}
        )
        .is_none());
        assert_eq!(
            messages(&ck),
            [
                (
                    "sampling.param[0].mean",
                    "not used by dist \"uniform\"; remove it"
                ),
                ("sampling.param[0].lower", "required field missing"),
            ]
        );
        raw.sd = Some(0.5);
        let mut ck = Ck::new("s.toml", "");
        let c = DistTable::check(
            &raw,
            DistKind::TruncatedNormal,
            &mut ck,
            &at,
            why,
            &mut |_, _, _| {},
        )
        .unwrap_or_else(|| panic!("refused: {:?}", ck.errs));
        // `lower` absent: computed by the caller; the table leaves it unset.
        assert_eq!(
            (c.mean, c.sd, c.lower, c.upper),
            (Some(1.0), Some(0.5), None, Some(2.0))
        );
        assert_eq!(c.param, None);
    }

    #[test]
    fn the_kinded_tables_sweep_fields_are_declared_in_order_with_their_factors() {
        use crate::scenario::fields::{scenario_fields, DEG};
        macro_rules! o {
            ($slot:ident) => {
                std::mem::offset_of!(Params<f64>, $slot)
            };
        }
        let got: Vec<(&str, &str, &str, Rule, usize, f64)> = scenario_fields()
            .iter()
            .flat_map(|(t, fs)| {
                fs.iter()
                    .map(move |f| (*t, f.name, f.unit, f.rule, f.offset, f.a))
            })
            .filter(|(t, ..)| matches!(*t, "road" | "maneuver"))
            .collect();
        let (pos, nonneg) = (Rule::Positive, Rule::NonNegative);
        assert_eq!(
            got,
            [
                (
                    "road",
                    "friction_scale",
                    "-",
                    pos,
                    o!(road_friction_scale),
                    1.0
                ),
                ("maneuver", "start_s", "s", nonneg, o!(steer_start_s), 1.0),
                (
                    "maneuver",
                    "rate_dps",
                    "deg/s",
                    pos,
                    o!(steer_rate_rps),
                    DEG
                ),
                (
                    "maneuver",
                    "frequency_hz",
                    "Hz",
                    pos,
                    o!(sine_frequency_hz),
                    1.0
                ),
                ("maneuver", "dwell_s", "s", nonneg, o!(dwell_s), 1.0),
                (
                    "maneuver",
                    "reversal_roll_rate_dps",
                    "deg/s",
                    pos,
                    o!(fishhook_reversal_roll_rate_rps),
                    DEG
                ),
            ]
        );
    }
}
