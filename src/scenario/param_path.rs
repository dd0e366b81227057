//! Scalar scenario parameters named by path, for grid axes and sampled distributions (README *Sweeps*):
//! `body.sprung_mass_kg`, `axle[2].suspension.spring_rate_npm`, `axle[*].arb_nmprad` (every
//! axle), `tire.lmuy`, `road.friction_scale`, `road.roughness_scale`, ….
//!
//! A path resolves to a [`ParamTarget`]: the `f64` words of the finalized [`Params`] block it sets
//! (each as `word = a·value + b`, e.g. `a = π/180` for a `_deg` field, `a = 0.5` for a track width
//! stored as a half track) with each word's nominal value, taken from the resolved scenario. A run's
//! parameters are then the cell's template with the targets written and [`Params::finalize`]
//! called again (static loads, roll axis, tip angle, … follow the new mass and CG), and checked by
//! [`check_run_params`] — the cross-field rules of the scenario validation that a sampled value can
//! break.
//!
//! Values derived from the nominal vehicle when the scenario was resolved (default PID gains 3·m,
//! drive-force limit 0.5·m·g, default roof height 2·h, default spring spacing T/2, Ackermann
//! ratios from the axle positions, the gas springs' travel-limit base rate) stay as resolved: a
//! sampled vehicle keeps them unless they are themselves varied.

use std::mem::offset_of;

use crate::model::params::{spring_kind, AxleParams, Params};
use crate::model::tire::TIRE_COEFFS;
use crate::scenario::check::Rule;
use crate::scenario::fields::{
    axle_fields, axle_word, body_fields, scenario_fields, suspension_fields, Field, WORD,
};
use crate::scenario::file::{AxleFile, ScenarioFile, ValueMode, VehicleFile};
pub use crate::scenario::run_rules::{check_run_params, RunExtras};

/// Where a target word lives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Slot {
    /// The `f64` word at this index of `Params<f64>`.
    Param(usize),
    /// The road's `Gd(n0)`, m³ (a per-run road spec).
    RoadGd,
}

/// One word a target writes: `word = a·value + b`; `nominal` is the file value it has in the
/// scenario, `label` the path of that word (`axle[3].arb_nmprad` for an `axle[*]` target).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Word {
    pub(crate) slot: Slot,
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) nominal: f64,
    pub(crate) label: String,
}

/// A resolved scalar parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamTarget {
    /// The canonical path (`axle[*].suspension.spring_rate_npm`, `body.cg_height_m`, …).
    pub path: String,
    /// Unit of the file value (`kg`, `m`, `-`, …).
    pub unit: &'static str,
    pub(crate) rule: Rule,
    pub(crate) words: Vec<Word>,
}

impl ParamTarget {
    /// What the file value must satisfy, in words (`> 0`, `in [0, 1)`, …).
    pub fn rule_text(&self) -> String {
        self.rule.text()
    }

    /// The nominal file values, one per word written (several for `axle[*]`).
    pub fn nominals(&self) -> Vec<f64> {
        self.words.iter().map(|w| w.nominal).collect()
    }

    /// The file values `v` gives each word (`v` itself, or `v × nominal` in scale mode), with the
    /// word's label.
    pub fn file_values(&self, v: f64, mode: ValueMode) -> Vec<(String, f64)> {
        self.words
            .iter()
            .map(|w| (w.label.clone(), file_value(w, v, mode)))
            .collect()
    }

    /// The first word whose file value breaks the parameter's rule: `(label, value)`.
    pub fn violation(&self, v: f64, mode: ValueMode) -> Option<(String, f64)> {
        self.words.iter().find_map(|w| {
            let x = file_value(w, v, mode);
            (!x.is_finite() || !self.rule.holds(x)).then(|| (w.label.clone(), x))
        })
    }

    /// Writes `v` into a run's parameters (not finalized: call [`Params::finalize`] after the
    /// last target).
    pub fn apply(&self, p: &mut Params<f64>, extras: &mut RunExtras, v: f64, mode: ValueMode) {
        let words: &mut [f64] = bytemuck::cast_slice_mut(std::slice::from_mut(p));
        for w in &self.words {
            let x = w.a * file_value(w, v, mode) + w.b;
            match w.slot {
                Slot::Param(i) => words[i] = x,
                Slot::RoadGd => extras.road_gd_n0_m3 = Some(x),
            }
        }
    }

    /// Whether two targets write a common word.
    pub fn overlaps(&self, other: &ParamTarget) -> bool {
        self.words
            .iter()
            .any(|w| other.words.iter().any(|o| o.slot == w.slot))
    }
}

#[inline]
fn file_value(w: &Word, v: f64, mode: ValueMode) -> f64 {
    match mode {
        ValueMode::Absolute => v,
        ValueMode::Scale => v * w.nominal,
    }
}

/// Tire coefficients that may not vary, with the reason.
const TIRE_FIXED: &[(&str, &str)] = &[
    (
        "vertical_stiffness",
        "the model uses each axle's own value: vary axle[*].tire_vertical_stiffness_npm",
    ),
    (
        "vertical_damping",
        "the model uses each axle's own value: vary axle[*].tire_vertical_damping_nspm",
    ),
];

/// Every path that may vary, for `docs/scenario.md` and error messages.
pub fn known_paths() -> Vec<String> {
    let mut out: Vec<String> = body_fields()
        .iter()
        .map(|f| format!("body.{}", f.name))
        .collect();
    out.push("body.cg_x_m".into());
    out.extend(axle_fields().iter().map(|f| format!("axle[*].{}", f.name)));
    out.extend(
        suspension_fields()
            .iter()
            .map(|f| format!("axle[*].suspension.{}", f.name)),
    );
    out.push("tire.<coefficient> (any PAC2002 coefficient or L* scaling factor)".into());
    for (t, fs) in scenario_fields() {
        out.extend(fs.iter().map(|f| format!("{t}.{}", f.name)));
        if t == "road" {
            out.push("road.roughness_scale".into());
            out.push("road.gd_n0_m3".into());
        }
    }
    out
}

/// What a path resolves against: the finalized template, the resolved vehicle (the nominals of
/// `body.`, `axle[i].` and `tire.` paths, read from its typed tables), the resolved scenario (the
/// nominals of the `road.`, `initial.`, `speed.`, `maneuver.`, `curb.` and `simulation.` paths,
/// read from its typed tables) and the road's nominal `Gd(n0)`.
pub(crate) struct Context<'a> {
    pub(crate) template: &'a Params<f64>,
    pub(crate) vehicle: &'a VehicleFile,
    /// The resolved scenario: the nominals of the scenario tables.
    pub(crate) scenario: &'a ScenarioFile,
    pub(crate) road_gd_n0_m3: Option<f64>,
}

/// Why a parameter path cannot vary (the `Display` text is the reason under `…param`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PathError {
    /// Not a parameter path; `hint` says what is.
    #[error("unknown parameter \"{path}\" ({hint})")]
    Unknown { path: String, hint: String },
    /// A tire coefficient the model does not read from the tire.
    #[error("{path} cannot vary: {why}")]
    Fixed { path: String, why: &'static str },
    /// An axle index beyond the vehicle's axles.
    #[error(
        "{path}: the vehicle has {n_axles} axles, axle[0] to axle[{}]; there is no axle[{index}]",
        n_axles - 1
    )]
    NoSuchAxle {
        path: String,
        n_axles: usize,
        index: usize,
    },
    /// An axle field this vehicle does not set (`why`: e.g. " (a linear spring)").
    #[error("{label} is not set on this vehicle{why}: nothing to vary")]
    NotOnVehicle { label: String, why: &'static str },
    /// A roughness path on a flat road.
    #[error("{path}: the road is flat; roughness applies to road.kind = \"iso8608\"")]
    FlatRoad { path: String },
    /// A scenario-table field this scenario does not set.
    #[error(
        "{path} is not set in this scenario (no [{table}] value to vary{})",
        if table == "maneuver" { ", or the maneuver kind does not use it" } else { "" }
    )]
    NotInTable { path: String, table: String },
    /// A field without a nominal value.
    #[error("{label} is not set in this scenario: nothing to vary")]
    NotSet { label: String },
}

/// Resolves `path` (see the module docs), or says why it cannot vary.
pub(crate) fn resolve(path: &str, cx: &Context) -> Result<ParamTarget, PathError> {
    let path = path.trim();
    let path = path.strip_prefix("vehicle.").unwrap_or(path);
    let (head, rest) = match path.split_once('.') {
        Some(x) => x,
        None => return Err(unknown(path, "give a dotted path such as body.cg_height_m")),
    };
    let vehicle = cx.vehicle;
    let body = vehicle.body.as_ref();
    let axle_tables: &[AxleFile] = vehicle.axle.as_deref().unwrap_or(&[]);
    let n_axles = cx.template.axle_count();
    match head {
        "body" => {
            if rest == "cg_x_m" {
                let cg_x = set(body.and_then(|b| b.number("cg_x_m")), path)?;
                let mut words = Vec::new();
                for (i, a) in axle_tables.iter().enumerate().take(n_axles) {
                    let x_file = set(a.number("x_m"), &format!("axle[{i}].x_m"))?;
                    words.push(Word {
                        slot: Slot::Param(axle_word(i, offset_of!(AxleParams<f64>, x_m))),
                        a: -1.0,
                        b: x_file,
                        nominal: cg_x,
                        label: path.to_string(),
                    });
                }
                return Ok(ParamTarget {
                    path: path.to_string(),
                    unit: "m",
                    rule: Rule::Any,
                    words,
                });
            }
            let bf = body_fields();
            let f = find(&bf, rest).ok_or_else(|| {
                unknown(
                    path,
                    &format!(
                        "body fields that can vary: {}, cg_x_m",
                        names(&body_fields())
                    ),
                )
            })?;
            let nominal = set(body.and_then(|b| b.number(f.name)), path)?;
            Ok(single(path, f, f.offset, nominal))
        }
        "tire" => {
            if let Some((_, why)) = TIRE_FIXED.iter().find(|(n, _)| *n == rest) {
                return Err(PathError::Fixed {
                    path: path.to_string(),
                    why,
                });
            }
            let coefficient = vehicle.tire.as_ref().and_then(|t| {
                t.coefficients()
                    .into_iter()
                    .find(|(name, _, _)| *name == rest)
            });
            let nominal = match coefficient {
                Some((_, v, _)) => set(v, path)?,
                // The tire table's other fields (never set in a resolved vehicle).
                None if rest == "file" || rest == "preset" => set(None, path)?,
                None => return Err(unknown(
                    path,
                    "tire coefficients are the .tir keys in lower case (tire.lmuy, tire.pdy1, …)",
                )),
            };
            let word = tire_word(rest).ok_or_else(|| unknown(path, "not a tire coefficient"))?;
            let rule = match rest {
                "fnomin" | "unloaded_radius" | "lfzo" | "pcy1" | "pky2" => Rule::Positive,
                r if r.starts_with('l') => Rule::NonNegative,
                _ => Rule::Any,
            };
            Ok(ParamTarget {
                path: path.to_string(),
                unit: "-",
                rule,
                words: vec![Word {
                    slot: Slot::Param(word),
                    a: 1.0,
                    b: 0.0,
                    nominal,
                    label: path.to_string(),
                }],
            })
        }
        h if h.starts_with("axle[") => {
            let close = h
                .find(']')
                .ok_or_else(|| unknown(path, "write axle[i] or axle[*]"))?;
            if close != h.len() - 1 {
                return Err(unknown(path, "write axle[i] or axle[*]"));
            }
            let idx = &h[5..close];
            let axles: Vec<usize> = if idx == "*" {
                (0..n_axles).collect()
            } else {
                match idx.parse::<usize>() {
                    Ok(i) if i < n_axles => vec![i],
                    Ok(i) => {
                        return Err(PathError::NoSuchAxle {
                            path: path.to_string(),
                            n_axles,
                            index: i,
                        })
                    }
                    Err(_) => return Err(unknown(path, "write axle[i] (0-based) or axle[*]")),
                }
            };
            let (af, sf) = (axle_fields(), suspension_fields());
            let (field, table, canon_rest) = if let Some(f) = find(&af, rest) {
                (f, None, rest.to_string())
            } else {
                let s = rest.strip_prefix("suspension.").unwrap_or(rest);
                match find(&sf, s) {
                    Some(f) => (f, Some("suspension"), format!("suspension.{s}")),
                    None => {
                        return Err(unknown(
                            path,
                            &format!(
                                "axle fields that can vary: {}; suspension.{{{}}}",
                                names(&axle_fields()),
                                names(&suspension_fields())
                            ),
                        ))
                    }
                }
            };
            let canon = format!("{h}.{canon_rest}");
            let mut words = Vec::new();
            for i in axles {
                let a = axle_tables.get(i);
                let v = match table {
                    Some(_) => a
                        .and_then(|a| a.suspension.as_ref())
                        .and_then(|s| s.number(field.name)),
                    None => a.and_then(|a| a.number(field.name)),
                };
                let label = format!("axle[{i}].{canon_rest}");
                let Some(nominal) = v else {
                    let why = if cx.template.axles[i].spring_kind as u32 == spring_kind::LINEAR
                        && field.name.starts_with("gas_")
                    {
                        " (a linear spring)"
                    } else {
                        ""
                    };
                    return Err(PathError::NotOnVehicle { label, why });
                };
                words.push(Word {
                    slot: Slot::Param(axle_word(i, field.offset)),
                    a: field.a,
                    b: 0.0,
                    nominal,
                    label,
                });
            }
            Ok(ParamTarget {
                path: canon,
                unit: field.unit,
                rule: field.rule,
                words,
            })
        }
        "road" if rest == "roughness_scale" || rest == "gd_n0_m3" => {
            let Some(gd) = cx.road_gd_n0_m3 else {
                return Err(PathError::FlatRoad {
                    path: path.to_string(),
                });
            };
            let (a, nominal, unit) = if rest == "roughness_scale" {
                (gd, 1.0, "-")
            } else {
                (1.0, gd, "m³")
            };
            Ok(ParamTarget {
                path: path.to_string(),
                unit,
                rule: Rule::NonNegative,
                words: vec![Word {
                    slot: Slot::RoadGd,
                    a,
                    b: 0.0,
                    nominal,
                    label: path.to_string(),
                }],
            })
        }
        table => {
            let tables = scenario_fields();
            let Some((_, fs)) = tables.iter().find(|(t, _)| *t == table) else {
                return Err(unknown(
                    path,
                    "paths start with body., axle[i]., axle[*]., tire., road., initial., speed., \
                     maneuver., curb. or simulation.",
                ));
            };
            let f = find(fs, rest).ok_or_else(|| {
                let extra = if table == "road" {
                    ", roughness_scale, gd_n0_m3"
                } else {
                    ""
                };
                unknown(
                    path,
                    &format!("{table} fields that can vary: {}{extra}", names(fs)),
                )
            })?;
            // The nominal: the table's resolved value (`None`: the table is absent, or does
            // not use the field).
            let sc = cx.scenario;
            let nominal = match table {
                "road" => sc.road.as_ref().and_then(|t| t.number(f.name)),
                "initial" => sc.initial.as_ref().and_then(|t| t.number(f.name)),
                "speed" => sc.speed.as_ref().and_then(|t| t.number(f.name)),
                "maneuver" => sc.maneuver.as_ref().and_then(|t| t.number(f.name)),
                "curb" => sc.curb.as_ref().and_then(|t| t.number(f.name)),
                "simulation" => sc.simulation.as_ref().and_then(|t| t.number(f.name)),
                _ => None,
            };
            let Some(nominal) = nominal else {
                return Err(PathError::NotInTable {
                    path: path.to_string(),
                    table: table.to_string(),
                });
            };
            Ok(single(path, f, f.offset, nominal))
        }
    }
}

fn single(path: &str, f: &Field, offset: usize, nominal: f64) -> ParamTarget {
    ParamTarget {
        path: path.to_string(),
        unit: f.unit,
        rule: f.rule,
        words: vec![Word {
            slot: Slot::Param(offset / WORD),
            a: f.a,
            b: 0.0,
            nominal,
            label: path.to_string(),
        }],
    }
}

/// The word of tire coefficient `name` in `Params<f64>`: its place in the coefficient table.
fn tire_word(name: &str) -> Option<usize> {
    let i = TIRE_COEFFS.iter().position(|c| c.name == name)?;
    Some(offset_of!(Params<f64>, tire) / WORD + i)
}

fn find<'a>(fs: &'a [Field], name: &str) -> Option<&'a Field> {
    fs.iter().find(|f| f.name == name)
}

fn names(fs: &[Field]) -> String {
    fs.iter().map(|f| f.name).collect::<Vec<_>>().join(", ")
}

fn unknown(path: &str, hint: &str) -> PathError {
    PathError::Unknown {
        path: path.to_string(),
        hint: hint.to_string(),
    }
}

/// A nominal value from a typed table, or why there is none.
fn set(v: Option<f64>, label: &str) -> Result<f64, PathError> {
    v.ok_or_else(|| PathError::NotSet {
        label: label.to_string(),
    })
}
