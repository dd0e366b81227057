//! Scenario files (docs/scenario.md): the raw serde types of scenario and vehicle TOML files ([`mod@file`]),
//! their validation into a [`Scenario`] ([`validate`]) with every violation reported
//! ([`ScenarioError`]), and the `.tir` tire property reader ([`tir`]).
//!
//! Data flow: `scenario.toml` → [`file::ScenarioFile`], its vehicle file → [`file::VehicleFile`]
//! and the vehicle's `.tir` → `TireCoeffs`; then checks and defaults → [`Scenario`], which holds a
//! finalized `Params<f64>` template; [`Scenario::params_for`] gives the parameters of one grid
//! cell; [`Scenario::axes`] and [`Scenario::sampled`] are the further grid axes and sampled
//! parameters of a Monte Carlo sweep ([`sweep_spec`], resolved by path in [`param_path`]).

mod check;
mod common;
pub mod error;
mod fields;
pub mod file;
mod overflow;
pub mod param_path;
#[cfg(test)]
mod reference;
mod run_rules;
pub mod stiffness;
pub mod sweep_spec;
mod table;
pub mod tir;
mod toml_path;
pub mod validate;
pub mod validated;
mod vehicle;

pub use error::{ScenarioError, Violation};
pub use validate::{from_toml_str, load};
pub use validated::Scenario;
