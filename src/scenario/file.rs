//! Raw scenario and vehicle files: the serde types a TOML file is read into, before validation.
//!
//! Every struct rejects unknown fields. Nothing here is checked beyond its TOML type: optional
//! fields are `Option`s and the defaults live in [`defaults`]; [`crate::scenario::validate`] turns
//! these types into a [`crate::scenario::Scenario`] and reports every violation. Units are in the
//! field names (`_m`, `_kg`, `_deg`, `_npm` = N/m, `_nspm` = N·s/m, `_nmprad` = N·m/rad, `_dps` =
//! deg/s); angles are in degrees where the name says `_deg`/`_dps`, otherwise SI. The user-facing
//! description of every field, with the same units and defaults, is `docs/scenario.md`.
//!
//! Frames and signs follow ISO 8855 (docs/model.md §1.1): x forward, y left, z up, roll positive right side
//! down.
//!
//! The same types serialize back (with every default filled in) for `rollsweep check`; see
//! [`crate::scenario::Scenario::resolved_toml`].

use std::fmt;

use serde::de::value::MapAccessDeserializer;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::model::road::RoadClass;
use crate::model::tire::{pac2002_table, TireCoeffs};
use crate::scenario::table::{
    axle_table, body_table, curb_table, initial_table, maneuver_table, raw_struct, road_table,
    rollover_table, sampled_param_table, simulation_table, speed_table, suspension_table,
};

/// Default values of optional fields (documented on each field and in `docs/scenario.md`).
pub mod defaults {
    /// `simulation.dt_s`: RK4 time step, s.
    pub const DT_S: f64 = 0.001;
    /// `simulation.gravity_mps2`, m/s².
    pub const GRAVITY_MPS2: f64 = 9.81;
    /// `simulation.seed`.
    pub const SEED: u64 = 0;
    /// `simulation.settle_max_s`: longest continuation after `t_end_s` of a run that has not
    /// settled there (lifted, airborne, past the stability boundary or still rolling), s.
    pub const SETTLE_MAX_S: f64 = 10.0;
    /// `simulation.settle_roll_rate_dps`: a settled run's |body roll rate| is below this, deg/s.
    pub const SETTLE_ROLL_RATE_DPS: f64 = 5.0;
    /// `simulation.settle_hold_s`: how long a run must have been calm to count as settled, s.
    pub const SETTLE_HOLD_S: f64 = 0.5;
    /// `rollover.ttr_warning_s`: time-to-rollover warning level, s.
    pub const TTR_WARNING_S: f64 = 1.0;
    /// `body.rolling_resistance`: rolling-resistance coefficient (force / vertical load).
    pub const ROLLING_RESISTANCE: f64 = 0.01;
    /// `body.contact_stiffness`: Lankarani–Nikravesh stiffness of body ground contact, N/m^n.
    pub const BODY_CONTACT_STIFFNESS: f64 = 1.0e6;
    /// `body.contact_exponent`: Lankarani–Nikravesh exponent (Hertz).
    pub const BODY_CONTACT_EXPONENT: f64 = 1.5;
    /// `body.contact_restitution`: coefficient of restitution of body contact.
    pub const BODY_CONTACT_RESTITUTION: f64 = 0.3;
    /// `body.contact_friction`: Coulomb friction coefficient of body contact.
    pub const BODY_CONTACT_FRICTION: f64 = 0.5;
    /// `axle.tires_per_side`.
    pub const TIRES_PER_SIDE: u8 = 1;
    /// `maneuver.start_s`: time the steering input starts, s.
    pub const STEER_START_S: f64 = 1.0;
    /// `maneuver.rate_dps` of a J-turn, deg/s (NHTSA J-turn: 1000 °/s).
    pub const J_TURN_RATE_DPS: f64 = 1000.0;
    /// `maneuver.rate_dps` of a fishhook, deg/s (NHTSA fishhook: 720 °/s).
    pub const FISHHOOK_RATE_DPS: f64 = 720.0;
    /// `maneuver.reversal_roll_rate_dps` of a fishhook, deg/s: the reversal starts when the roll
    /// rate falls under it (the roll-angle peak).
    pub const FISHHOOK_REVERSAL_ROLL_RATE_DPS: f64 = 1.5;
    /// `maneuver.dwell_s` of a fishhook: the counter-steer hold, s (NHTSA: 3 s).
    pub const FISHHOOK_DWELL_S: f64 = 3.0;
    /// `maneuver.frequency_hz` of a sine-with-dwell (FMVSS 126: 0.7 Hz).
    pub const SINE_FREQUENCY_HZ: f64 = 0.7;
    /// `maneuver.dwell_s` of a sine-with-dwell, s (FMVSS 126: 0.5 s).
    pub const SINE_DWELL_S: f64 = 0.5;
    /// `speed.kp_nspm` per kg of total vehicle mass: `kp = 3·m` N/(m/s) (speed error time constant
    /// m/kp ≈ 0.33 s).
    pub const PID_KP_PER_KG: f64 = 3.0;
    /// `speed.ki_npm` per unit `kp`: `ki = 0.5·kp` N/m (integral time 2 s).
    pub const PID_KI_PER_KP: f64 = 0.5;
    /// `speed.kd_ns2pm`, N·s²/m.
    pub const PID_KD: f64 = 0.0;
    /// `speed.filter_s`: derivative filter time constant, s.
    pub const PID_FILTER_S: f64 = 0.05;
    /// `speed.force_max_n` per unit total weight: `force_max = 0.5·m·g` N.
    pub const FORCE_MAX_PER_WEIGHT: f64 = 0.5;
    /// `road.length_m`: period of a generated road, m (the heavy-duty paper's 409.6 m).
    pub const ROAD_LENGTH_M: f64 = 409.6;
    /// `road.dx_m`: road grid spacing, m.
    pub const ROAD_DX_M: f64 = 0.1;
    /// `road.friction_scale`: μ_road / μ_tire.
    pub const FRICTION_SCALE: f64 = 1.0;
    /// `curb.stiffness`: Lankarani–Nikravesh stiffness of tire-on-curb contact, N/m^n (sized for a
    /// passenger car: ≈ 0.1 m penetration at 6 m/s, docs/vehicle-sources.md §4.2; an estimate).
    pub const CURB_STIFFNESS: f64 = 1.5e7;
    /// `curb.exponent`.
    pub const CURB_EXPONENT: f64 = 1.5;
    /// `curb.restitution`.
    pub const CURB_RESTITUTION: f64 = 0.3;
    /// The tire presets `tire.preset` accepts.
    pub const TIRE_PRESETS: &[&str] = &["pac2002_example"];
}

// ---------------------------------------------------------------------------------------------
// Scenario file
// ---------------------------------------------------------------------------------------------

/// A scenario file: one vehicle, one maneuver, a grid of speeds × steering-wheel angles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name. Default: the file name without `.toml`.
    pub name: Option<String>,
    /// What the scenario is for. Default empty.
    pub description: Option<String>,
    /// Where its numbers come from (papers, standards, data sets; estimates marked). Default empty.
    pub source: Option<String>,
    /// The vehicle: a path to a vehicle file, relative to this file's folder, or the vehicle's
    /// tables inline (`[vehicle.body]`, `[[vehicle.axle]]`, …). Required.
    pub vehicle: Option<VehicleRef>,
    /// The swept grid. Required.
    pub grid: Option<GridFile>,
    /// The steering input. Required.
    pub maneuver: Option<ManeuverFile>,
    /// Speed control. Default: PID to the grid speed with the default gains.
    pub speed: Option<SpeedFile>,
    /// Initial conditions besides the speed (which is the grid speed). Default: at rest in roll.
    pub initial: Option<InitialFile>,
    /// The road. Default: flat, friction scale 1.
    pub road: Option<RoadFile>,
    /// When a run counts as rolled over. Default: at the static tip angle, frozen.
    pub rollover: Option<RolloverFile>,
    /// A curb (lateral obstacle) for trip cases. Default: none.
    pub curb: Option<CurbFile>,
    /// Integration settings. Required (`t_end_s` has no default).
    pub simulation: Option<SimulationFile>,
    /// Monte Carlo sampling: runs per cell and sampled parameters. Default: 1 run per cell, no
    /// sampled parameters.
    pub sampling: Option<SamplingFile>,
}

/// The vehicle of a scenario: a file path or the vehicle inline.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum VehicleRef {
    /// Path of a vehicle file, relative to the scenario file's folder.
    Path(String),
    /// The vehicle's tables written inside the scenario.
    Inline(Box<VehicleFile>),
}

impl<'de> Deserialize<'de> for VehicleRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = VehicleRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a path to a vehicle file or an inline vehicle table")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<VehicleRef, E> {
                Ok(VehicleRef::Path(s.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<VehicleRef, A::Error> {
                VehicleFile::deserialize(MapAccessDeserializer::new(map))
                    .map(|v| VehicleRef::Inline(Box::new(v)))
            }
        }
        d.deserialize_any(V)
    }
}

/// The swept grid: every speed × every steering-wheel angle is one cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridFile {
    /// Forward speeds, m/s: the initial speed and the PID target of each cell. > 0, or ≥ 0 when
    /// the maneuver kind is `none` (launches, trips). Required.
    pub speed_mps: Option<GridAxis>,
    /// Steering-wheel amplitudes, deg (sign = direction, positive left), |·| ≤ the vehicle's
    /// `swa_max_deg`. Required for steering maneuvers; for `none` and `table` absent (= `[0]`) or 0.
    pub swa_deg: Option<GridAxis>,
    /// Further axes over any scalar parameter (`[[grid.axis]]`), after speed and angle in the cell
    /// order (the last axis varies fastest). Default none.
    pub axis: Option<Vec<GridAxisFile>>,
}

/// How a swept or sampled number sets its parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ValueMode {
    /// The number is the parameter's value, in its file units.
    Absolute,
    /// The number multiplies the parameter's nominal (scenario) value.
    Scale,
}

/// A further grid axis (`[[grid.axis]]`): every value is one layer of cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxisFile {
    /// The parameter, by path: `body.sprung_mass_kg`, `axle[2].suspension.spring_rate_npm`,
    /// `axle[*].arb_nmprad` (every axle), `tire.lmuy`, `road.friction_scale`, … (the list is in
    /// `docs/scenario.md`). Required.
    pub param: Option<String>,
    /// The values: a list, one number, or a range `{ from, to, step }`, in the parameter's units
    /// (`mode = "absolute"`) or as factors on its nominal value (`mode = "scale"`). Required.
    pub values: Option<GridAxis>,
    /// `absolute` or `scale`. Default `absolute`.
    pub mode: Option<ValueMode>,
    /// Column name in `runs.csv` and `cells.csv`. Default: the path, with `:scale` appended in
    /// scale mode.
    pub name: Option<String>,
}

/// Distribution kinds of sampled parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DistKind {
    /// Always `value`.
    Fixed,
    /// Normal (`mean`, `sd`), cut at mean ± 6 sd.
    Normal,
    /// The normal (`mean`, `sd`) restricted to [`lower`, `upper`].
    TruncatedNormal,
    /// Uniform on [`lower`, `upper`].
    Uniform,
    /// `exp(N(log_mean, log_sd²))`, cut at ±6 `log_sd` in log space.
    LogNormal,
}

impl DistKind {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            DistKind::Fixed => "fixed",
            DistKind::Normal => "normal",
            DistKind::TruncatedNormal => "truncated_normal",
            DistKind::Uniform => "uniform",
            DistKind::LogNormal => "log_normal",
        }
    }
}

/// Monte Carlo sampling (`[sampling]`): how many randomized vehicles per cell and which
/// parameters vary between them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingFile {
    /// Runs per grid cell, ≥ 1 (`rollsweep run --samples` overrides it). Default 1.
    pub samples: Option<u64>,
    /// The sampled parameters (`[[sampling.param]]`). Default none (every run of a cell has the
    /// nominal vehicle; only the road realization differs).
    pub param: Option<Vec<SampledParamFile>>,
}

// Its fields are declared once, in `scenario::table`.
sampled_param_table! { raw_struct [
    /// One sampled parameter: its path, its distribution and the distribution's numbers. Fields a
    /// `dist` does not use are refused.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SampledParamFile
] }

/// One grid axis: a list `[5.0, 6.0]`, a single number, or a range `{ from, to, step }` (both ends
/// included when `to − from` is a multiple of `step`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GridAxis {
    /// The values, in order.
    List(Vec<f64>),
    /// `from, from + step, …` up to `to`.
    Range(GridRange),
}

/// An evenly spaced grid axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridRange {
    /// First value.
    pub from: Option<f64>,
    /// Last value (included when reached within 1e-9 of a step).
    pub to: Option<f64>,
    /// Spacing, > 0.
    pub step: Option<f64>,
}

impl<'de> Deserialize<'de> for GridAxis {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GridAxis;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a list of numbers, a number, or a table { from, to, step }")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<GridAxis, E> {
                Ok(GridAxis::List(vec![x]))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<GridAxis, E> {
                Ok(GridAxis::List(vec![x as f64]))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<GridAxis, E> {
                Ok(GridAxis::List(vec![x as f64]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<GridAxis, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(GridAxis::List(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<GridAxis, A::Error> {
                GridRange::deserialize(MapAccessDeserializer::new(map)).map(GridAxis::Range)
            }
        }
        d.deserialize_any(V)
    }
}

/// Steering input kinds (docs/scenario.md `[maneuver]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ManeuverKind {
    /// Ramp to the grid amplitude at `rate_dps` (or over `ramp_time_s`) and hold (heavy-duty paper,
    /// fig. 13).
    RampHold,
    /// Steer at `rate_dps` to the amplitude and hold (NHTSA J-turn).
    JTurn,
    /// NHTSA fishhook: steer at `rate_dps` to the amplitude, hold until the roll rate falls under
    /// `reversal_roll_rate_dps`, reverse at `rate_dps` to −amplitude, hold `dwell_s`, return to 0.
    Fishhook,
    /// Sine with dwell (FMVSS 126): one sine period at `frequency_hz` with a `dwell_s` hold at the
    /// second peak.
    SineDwell,
    /// Piecewise-linear `table` of (t_s, swa_deg), held constant outside its range.
    Table,
    /// No steering (launches, trips).
    None,
}

impl ManeuverKind {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            ManeuverKind::RampHold => "ramp_hold",
            ManeuverKind::JTurn => "j_turn",
            ManeuverKind::Fishhook => "fishhook",
            ManeuverKind::SineDwell => "sine_dwell",
            ManeuverKind::Table => "table",
            ManeuverKind::None => "none",
        }
    }
}

/// The rows of a steering `table`: `[t_s, swa_deg]` each.
pub type SteeringRows = Vec<Vec<f64>>;

// Its fields are declared once, in `scenario::table`.
maneuver_table! { raw_struct [
    /// The steering input. Fields not used by the chosen `kind` are refused.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct ManeuverFile
] }

/// Speed control modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedMode {
    /// PID drive-force controller on the error to the grid speed (heavy-duty paper).
    Pid,
    /// Free rolling (no drive force; rolling resistance only).
    Free,
}

// Its fields are declared once, in `scenario::table`.
speed_table! { raw_struct [
    /// Speed control: a PID on `target − speed` gives the total drive force (split between the
    /// axles by their `drive_share`), limited to ±`force_max_n`.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SpeedFile
] }

// Its fields are declared once, in `scenario::table`.
initial_table! { raw_struct [
    /// Initial conditions (the forward speed is the grid speed).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct InitialFile
] }

/// Road kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoadKind {
    /// A flat road.
    Flat,
    /// An ISO 8608 random road, one realization per run.
    Iso8608,
}

/// How the right wheel track relates to the left (ISO 8608 roads).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoherenceKind {
    /// Two independent realizations.
    Independent,
    /// The same profile under both tracks (no roll excitation).
    Identical,
    /// Tracks of an isotropic surface `coherence_track_m` apart.
    Coherent,
}

/// How spectral amplitudes of a generated road are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AmplitudesKind {
    /// Complex Gaussian coefficients (like a measured road).
    Random,
    /// Fixed modulus, random phase (the PSD is exact in every realization).
    Deterministic,
}

// Its fields are declared once, in `scenario::table`.
road_table! { raw_struct [
    /// The road under the tires.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct RoadFile
] }

// Its fields are declared once, in `scenario::table`.
rollover_table! { raw_struct [
    /// When a run counts as rolled over (docs/model.md §1.3: the followed rollover phase).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct RolloverFile
] }

// Its fields are declared once, in `scenario::table`.
curb_table! { raw_struct [
    /// A curb: a lateral obstacle the sliding vehicle's wheels strike (Lankarani–Nikravesh contact).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct CurbFile
] }

// Its fields are declared once, in `scenario::table`.
simulation_table! { raw_struct [
    /// Integration settings.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SimulationFile
] }

// ---------------------------------------------------------------------------------------------
// Vehicle file
// ---------------------------------------------------------------------------------------------

/// A vehicle file: body, tires and 2 to 8 axles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// Short name. Default: the file name without `.toml`.
    pub name: Option<String>,
    /// What the vehicle is. Default empty.
    pub description: Option<String>,
    /// Where its numbers come from (estimates marked). Default empty.
    pub source: Option<String>,
    /// The sprung body, steering and body contact. Required.
    pub body: Option<BodyFile>,
    /// The tire (one set for all axles). Required.
    pub tire: Option<TireFile>,
    /// The axles, front to rear (2 to 8). Required.
    pub axle: Option<Vec<AxleFile>>,
}

// The body, axle and suspension tables: their fields are declared once, in `scenario::table`.
body_table! { raw_struct [
    /// The sprung body.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct BodyFile
] }

axle_table! { raw_struct [
    /// One axle. Per-side quantities are for one side (left or right) of the axle.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct AxleFile
] }

/// Spring laws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpringKind {
    /// Linear spring `F = F_static + k·x`.
    Linear,
    /// Hydro-pneumatic gas spring `F = p0·A·(V0/(V0 − A·x))^κ` (heavy-duty paper).
    Gas,
}

suspension_table! { raw_struct [
    /// The suspension of one axle side: spring, damper, Eger's exponential travel limit.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SuspensionFile
] }

macro_rules! tire_file {
    ($( $(#[doc = $doc:literal])* $name:ident: $section:literal $key:literal => $default:expr, )*) => {
        /// The tire: a `.tir` property `file`, a built-in `preset`, or inline coefficients; inline
        /// coefficients also override those of a file or preset. Names are the `.tir` keys in
        /// snake case (see [`TireCoeffs`]). Without a file or preset, `fnomin`, `unloaded_radius`,
        /// `pcy1`, `pdy1`, `pky1` and `pky2` are required, other coefficients default to 0 and
        /// scaling factors (`l…`) to 1, as in a `.tir` file.
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct TireFile {
            /// Path of a PAC2002 `.tir` file, relative to the vehicle file's folder.
            pub file: Option<String>,
            /// A built-in set: `pac2002_example` (Pacejka 2006, Table A3.1, 205/60R15).
            pub preset: Option<String>,
            $( $(#[doc = $doc])* pub $name: Option<f64>, )*
        }

        impl TireFile {
            /// Every coefficient: (name, value given here, default without a file or preset —
            /// `None` where the coefficient is required).
            pub fn coefficients(&self) -> Vec<(&'static str, Option<f64>, Option<f64>)> {
                vec![$( (stringify!($name), self.$name, $default), )*]
            }

            /// Writes the coefficients given here into `c`.
            pub fn apply_to(&self, c: &mut TireCoeffs<f64>) {
                $( if let Some(x) = self.$name { c.$name = x; } )*
            }

            /// Every coefficient of `c`, inline (no file, no preset).
            pub fn from_coeffs(c: &TireCoeffs<f64>) -> Self {
                TireFile { file: None, preset: None, $( $name: Some(c.$name), )* }
            }

            /// The coefficient set a tire table without file or preset starts from: the defaults
            /// (0, scaling factors 1; required ones 0 until given).
            pub fn base_coeffs() -> TireCoeffs<f64> {
                let mut c = TireCoeffs::<f64>::default();
                $( c.$name = $default.unwrap_or(0.0); )*
                c
            }
        }
    };
}

// The fields and their defaults: the PAC2002 table of `model::tire`.
pac2002_table!(tire_file);
