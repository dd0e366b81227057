//! The generators of the scenario layer: from each parameter table of
//! [`crate::model::param_tables`] (the line grammar is in its docs) the code that used to be
//! written by hand in four to six places. The tables are re-exported here, so the scenario
//! modules name them as `scenario::table::body_table` and so on.
//!
//! The generators (`TABLE! { GENERATOR [HEAD] }`):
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
//!   the vehicle tables' and those of `scenario_fields()`;
//! - [`reference_rows!`] (in `reference.rs`, with `all_tables!`): one row per line for the
//!   parameter reference `docs/parameters.md`.
//!
//! The `Params`/`AxleParams` words themselves are generated in `model::params` (`table_struct!`).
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
//! Adding a number with a single rule to a declared table is one line in its table; see
//! CONTRIBUTING.md.
//!
//! [`Use`]: crate::scenario::table::Use
//! [`Rule`]: crate::scenario::check::Rule

pub(crate) use crate::model::param_tables::{
    axle_table, body_table, curb_table, initial_table, maneuver_table, road_table, rollover_table,
    simulation_table, speed_table, suspension_table,
};

// ---------------------------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------------------------

/// `TABLE! { raw_struct [ATTRS struct Name] }`: the serde struct of a table, every field
/// `Option<TYPE>` with the line's doc.
macro_rules! raw_struct {
    ([$(#[$m:meta])* struct $raw:ident]
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        $(#[$m])*
        pub struct $raw {
            $( $(#[doc = $doc])* pub $name: Option<$ty>, )*
        }

        impl Default for $raw {
            /// Every field absent.
            fn default() -> Self {
                $raw { $( $name: None, )* }
            }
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
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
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
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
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

/// `TABLE! { reference_rows [] }`: the table's lines as a `Vec<RefRow>`, for the parameter
/// reference (`scenario::reference`). Needs `RefRow`, `Rule`, `defaults` and the rule constants
/// of the lines in scope.
#[cfg(test)]
macro_rules! reference_rows {
    ([]
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal, $rule:expr,
        $kind:ident $(($dflt:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
        vec![ $( RefRow {
            name: stringify!($name),
            ty: stringify!($ty),
            unit: $unit,
            rule: $rule,
            kind: stringify!($kind),
            default: $crate::scenario::table::ref_default!($kind $(($dflt))?),
            slot: stringify!($slot),
            factor: stringify!($($a)?),
            sweep: stringify!($sweep) == "sweep",
            doc: &[$($doc),*],
            word_doc: &[$($w),*],
        }, )* ]
    };
}
#[cfg(test)]
pub(crate) use reference_rows;

/// A line's fixed default for the reference (`None`: required, derived, by hand or by kind).
#[cfg(test)]
macro_rules! ref_default {
    (default($d:expr)) => {
        Some($d)
    };
    ($kind:ident $(($x:expr))?) => {
        None
    };
}
#[cfg(test)]
pub(crate) use ref_default;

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
            roll_inertia_kgm2: Some(400.0),
            pitch_inertia_kgm2: Some(1400.0),
            yaw_inertia_kgm2: Some(1600.0),
            steering_ratio: Some(16.0),
            swa_max_deg: Some(540.0),
            sill_height_m: Some(0.25),
            ..Default::default()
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
            tires_per_side: Some(2),
            steered: Some(true),
            ..Default::default()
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
     $( $(#[doc = $doc:literal])* $(#[word = $w:literal])* $name:ident : $ty:tt, $unit:literal,
        $rule:expr, $kind:ident $(($use:expr))? => $slot:ident $(* $a:tt)?, $sweep:ident; )*) => {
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
