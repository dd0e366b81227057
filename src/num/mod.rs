//! Numerics that the sampling and the statistics share, with no knowledge of vehicles or files:
//! special functions, the standard normal, the distribution tails behind p-values, the
//! distributions of sampled parameters, and counter-based random numbers.

pub mod dist;
pub mod normal;
pub mod rng;
pub mod special;
pub mod tails;
