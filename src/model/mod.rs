//! The vehicle model: parameters, state, tires, suspension, road, maneuvers, the four
//! phases of Eger's state machine, the stability boundary, and the integrator.
//!
//! Everything here is generic over [`Real`] (f64 reference, f32 GPU twin) and works on flat
//! `#[repr(C)]` data: [`params::Params`] in, [`state::State`] integrated by [`step::step`].

pub mod boundary;
pub mod contact;
pub mod contact_lanes;
pub mod fastmath;
pub mod freebody;
pub mod lane;
pub mod lifted;
pub mod lifted_lanes;
pub mod maneuver;
pub(crate) mod param_tables;
pub mod params;
pub mod real;
pub mod road;
pub mod run;
pub mod sanity;
pub mod settle;
pub mod state;
pub mod step;
pub mod suspension;
pub mod tire;

pub use real::Real;
