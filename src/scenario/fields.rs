//! The scenario fields that land in one `Params<f64>` word each: per table (`body`, `axle[i]`,
//! `axle[i].suspension`, `road`, `initial`, `speed`, `maneuver`, `curb`, `simulation`) the file
//! name, unit, rule, `Params` slot and the factor from file units. Read by the parameter paths of
//! sweeps ([`crate::scenario::param_path`]) and by the overflow blame (`overflow`).

use std::f64::consts::PI;
use std::mem::{offset_of, size_of};

use crate::model::params::{AxleParams, Params};
use crate::scenario::check::Rule;
use crate::scenario::common::{INITIAL_LATERAL_SPEED_RULE, INITIAL_ROLL_RATE_RULE};
use crate::scenario::table::{
    axle_table, body_table, curb_table, field_list, initial_table, maneuver_table, road_table,
    simulation_table, speed_table, suspension_table,
};

/// Bytes of one `Params<f64>` word.
pub(crate) const WORD: usize = size_of::<f64>();

/// A field of a table: name, unit, rule, the Params word (offset in bytes within the table's
/// struct) and the factor `a` from file units.
pub(crate) struct Field {
    pub(crate) name: &'static str,
    pub(crate) unit: &'static str,
    pub(crate) rule: Rule,
    pub(crate) offset: usize,
    pub(crate) a: f64,
}

/// Degrees to radians: the factor of the `_deg`/`_dps` fields' words (the same product as `f64::to_radians`).
pub(crate) const DEG: f64 = PI / 180.0;

// The vehicle tables' sweepable fields, from their declarations in `scenario::table`.
body_table! { field_list [fn body_fields -> Params<f64>;] }
axle_table! { field_list [fn axle_fields -> AxleParams<f64>;] }
suspension_table! { field_list [fn suspension_fields -> AxleParams<f64>;] }
// The scenario tables' (`[rollover]` has none that may vary).
road_table! { field_list [fn road_fields -> Params<f64>;] }
maneuver_table! { field_list [fn maneuver_fields -> Params<f64>;] }
initial_table! { field_list [fn initial_fields -> Params<f64>;] }
curb_table! { field_list [fn curb_fields -> Params<f64>;] }
simulation_table! { field_list [fn simulation_fields -> Params<f64>;] }
speed_table! { field_list [fn speed_fields -> Params<f64>;] }

/// Scenario-level tables (not the vehicle): `(table, fields)`.
pub(crate) fn scenario_fields() -> Vec<(&'static str, Vec<Field>)> {
    vec![
        ("road", road_fields()),
        ("initial", initial_fields()),
        ("speed", speed_fields()),
        ("maneuver", maneuver_fields()),
        ("curb", curb_fields()),
        ("simulation", simulation_fields()),
    ]
}

/// Every vehicle and scenario input field that lands in one `Params<f64>` word, for `n_axles`
/// axles: `(path, word index, a)` with `word = a · file value`. For naming the field that makes
/// a derived value overflow (`scenario::overflow`).
pub(crate) fn input_words(n_axles: usize) -> Vec<(String, usize, f64)> {
    let mut out: Vec<(String, usize, f64)> = body_fields()
        .iter()
        .map(|f| (format!("body.{}", f.name), f.offset / WORD, f.a))
        .collect();
    for i in 0..n_axles {
        for f in axle_fields() {
            out.push((format!("axle[{i}].{}", f.name), axle_word(i, f.offset), f.a));
        }
        for f in suspension_fields() {
            out.push((
                format!("axle[{i}].suspension.{}", f.name),
                axle_word(i, f.offset),
                f.a,
            ));
        }
    }
    for (t, fs) in scenario_fields() {
        out.extend(
            fs.iter()
                .map(|f| (format!("{t}.{}", f.name), f.offset / WORD, f.a)),
        );
    }
    out
}

pub(crate) fn axle_word(i: usize, field_offset: usize) -> usize {
    (offset_of!(Params<f64>, axles) + i * size_of::<AxleParams<f64>>() + field_offset) / WORD
}
