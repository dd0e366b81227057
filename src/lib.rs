//! rollsweep: finds where vehicles roll over.
//!
//! Data flow: a scenario file (`scenario`) is validated into per-run parameter blocks
//! (`model::params`); a backend (`backend`: CPU with rayon, or GPU) integrates batches of them with
//! the vehicle model (`model`: road contact, one side lifted, airborne, rolled over) into per-run
//! outcomes; a sweep (`sweep`) aggregates them per grid cell; `report` writes CSV, JSON and plots;
//! `rating` gives NHTSA's rollover resistance rating from the static stability factor.

pub mod backend;
pub mod bench;
pub mod cli;
pub mod fsio;
pub mod model;
pub mod num;
pub mod rating;
pub mod report;
pub mod rsm;
pub mod scenario;
pub mod sweep;
pub mod validate;
