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
//! - [`field_list!`] (in `fields.rs`): the sweepable fields (name, unit, rule, slot offset, factor),
//!   the vehicle tables' and those of `scenario_fields()`;
//! - [`reference_rows!`] (in `reference.rs`, with `all_tables!`): one row per line for the
//!   parameter reference `docs/parameters.md`.
//!
//! The `Params`/`AxleParams` words themselves are generated in `model::params` (`table_struct!`).
//!
//! The sweep nominals of a declared table's paths are its resolved values, read with `number`
//! (`param_path.rs`): the resolved vehicle's tables, and the resolved scenario's `[initial]`,
//! `[speed]`, `[curb]` and `[simulation]`.
//!
//! Adding a number with a single rule to a declared table is one line in its table; see
//! CONTRIBUTING.md.

pub(crate) use crate::model::param_tables::{
    axle_table, body_table, curb_table, initial_table, simulation_table, speed_table,
    suspension_table,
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
