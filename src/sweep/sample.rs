//! Counter-based seeding of sampled parameters: every random number of a run is a pure
//! function of (master seed, cell index, sample index, purpose), never the state of a sequential
//! generator, so a run is the same vehicle on any backend, thread count, chunking or shard.
//!
//! The scheme, with `hash_u64(seed, stream, index) = counter_u64(counter_u64(seed, stream), index)`
//! and `counter_u64` the SplitMix64 output at a counter ([`crate::num::rng`]):
//!
//! * road realization of run (cell c, sample s): `road_seed = hash_u64(hash_u64(master, ROAD, c),
//!   ROAD, s)` with `ROAD = 0x524f4144` ([`road_seed`]); the road's spectral
//!   lines then draw from `hash_u64(road_seed, ROAD, track)` at counters `2k, 2k+1`;
//! * run key: `run_key = hash_u64(hash_u64(master, SAMP, c), SAMP, s)` with `SAMP = 0x53414d50`;
//! * parameter with canonical path `P`: `u = (counter_u64(hash_u64(run_key, PARAM, fnv1a64(P)), 0)
//!   >> 11) + ½) · 2⁻⁵³`, a uniform in (0, 1) (never 0 or 1), with `PARAM = 0x5041524d`; the value
//!   is the distribution's inverse CDF at `u` ([`crate::num::dist::Dist::sample`]).
//!
//! The purpose is the FNV-1a 64 hash of the parameter's path, not its position in the file, so
//! adding, removing or reordering other sampled parameters leaves a parameter's draws unchanged.

use crate::model::road::ROAD_STREAM;
use crate::num::dist::Dist;
use crate::num::rng::{counter_u64, hash_u64};

/// Stream id of run keys (`"SAMP"`).
pub const SAMPLE_STREAM: u64 = 0x5341_4d50;
/// Stream id of per-parameter keys (`"PARM"`).
pub const PARAM_STREAM: u64 = 0x5041_524d;

/// FNV-1a, 64 bit, of `text`.
pub fn fnv1a64(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The key of run (cell, sample).
#[inline]
pub fn run_key(master: u64, cell: u64, sample: u64) -> u64 {
    hash_u64(hash_u64(master, SAMPLE_STREAM, cell), SAMPLE_STREAM, sample)
}

/// Seed of the road realization of run (cell, sample); the same stream number as the road's
/// spectral lines (`ROAD_STREAM`), applied twice.
pub fn road_seed(master: u64, cell: usize, sample: usize) -> u64 {
    hash_u64(
        hash_u64(master, ROAD_STREAM, cell as u64),
        ROAD_STREAM,
        sample as u64,
    )
}

/// The uniform in (0, 1) of `purpose` in the run with key `run_key`.
#[inline]
pub fn uniform(run_key: u64, purpose: u64) -> f64 {
    let bits = counter_u64(hash_u64(run_key, PARAM_STREAM, purpose), 0) >> 11;
    (bits as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The draw of `dist` for the parameter with canonical path `path` in run (cell, sample).
pub fn draw(master: u64, cell: u64, sample: u64, path: &str, dist: &Dist) -> f64 {
    dist.sample(uniform(run_key(master, cell, sample), fnv1a64(path)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniforms_are_open_and_depend_on_every_input() {
        let k = run_key(1, 2, 3);
        let u = uniform(k, 4);
        assert!(u > 0.0 && u < 1.0);
        assert_ne!(u, uniform(run_key(0, 2, 3), 4));
        assert_ne!(u, uniform(run_key(1, 3, 3), 4));
        assert_ne!(u, uniform(run_key(1, 2, 4), 4));
        assert_ne!(u, uniform(k, 5));
        assert_eq!(u, uniform(run_key(1, 2, 3), 4), "a pure function");
        assert_eq!(fnv1a64("a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn uniforms_have_the_mean_and_variance_of_u01() {
        // 16 streams (seed, purpose) of 50 000 runs: every stream's mean within 5 standard errors
        // of 1/2, and the streams' z scores centred (no common bias).
        let n = 50_000u64;
        let mut zs = Vec::new();
        for stream in 0..16u64 {
            let purpose = fnv1a64(&format!("p{stream}"));
            let (mut s, mut s2) = (0.0, 0.0);
            for k in 0..n {
                let u = uniform(run_key(stream / 4, k / 100, k % 100), purpose);
                s += u;
                s2 += u * u;
            }
            let m = s / n as f64;
            let v = s2 / n as f64 - m * m;
            let z = (m - 0.5) / (1.0 / 12.0 / n as f64).sqrt();
            assert!(z.abs() < 5.0, "stream {stream}: z = {z}");
            assert!((v - 1.0 / 12.0).abs() < 0.002, "stream {stream}: var {v}");
            zs.push(z);
        }
        let zbar = zs.iter().sum::<f64>() / zs.len() as f64;
        assert!(
            zbar.abs() < 5.0 / 4.0,
            "mean z over 16 streams {zbar} ({zs:?})"
        );
    }
}
