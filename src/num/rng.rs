//! Counter-based random numbers: every number is a pure function of `(key, counter)` —
//! SplitMix64 (Steele, Lea & Flood 2014) evaluated at position `counter` of the stream seeded with
//! `key` — so a road or a sampled parameter is the same for any thread count, any order of
//! generation and on any machine, and does not depend on `rand`'s versioned generators. Also the
//! sequential SplitMix64 of the bootstrap.

const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Steele, Lea & Flood 2014; Stafford's "Mix13"): a bijection on u64.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The `counter`-th output (from 0) of SplitMix64 seeded with `mix64(key)`:
/// `mix64(mix64(key) + (counter + 1)·γ)`, `γ = 0x9E3779B97F4A7C15`, all wrapping. For a fixed key,
/// distinct counters give distinct outputs; `counter_u64(0, 0)` is SplitMix64's first output from
/// seed 0, `0xE220A8397B1DCDAF`. Pure integer arithmetic: identical on every platform.
#[inline]
pub fn counter_u64(key: u64, counter: u64) -> u64 {
    mix64(mix64(key).wrapping_add(counter.wrapping_add(1).wrapping_mul(GOLDEN_GAMMA)))
}

/// A key derived from `(seed, stream, index)`: `counter_u64(counter_u64(seed, stream), index)`.
/// Use it to give every independent consumer its own key, e.g. `(master seed, cell, sample)` or
/// `(realization seed, road stream, track)`.
#[inline]
pub fn hash_u64(seed: u64, stream: u64, index: u64) -> u64 {
    counter_u64(counter_u64(seed, stream), index)
}

/// A uniform number in `[0, 1)` on the 2⁻⁵³ grid: the top 53 bits of `counter_u64(key, counter)`.
#[inline]
pub fn counter_uniform(key: u64, counter: u64) -> f64 {
    (counter_u64(key, counter) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Two independent standard normals by Box–Muller from uniforms `u1 = counter_uniform(key, 2c)`
/// and `u2 = counter_uniform(key, 2c + 1)`, `c = counter`:
/// `r = sqrt(−2·ln(1 − u1))`, returns `(r·cos 2πu2, r·sin 2πu2)`.
#[inline]
pub fn counter_normal_pair(key: u64, counter: u64) -> (f64, f64) {
    let u1 = counter_uniform(key, counter.wrapping_mul(2));
    let u2 = counter_uniform(key, counter.wrapping_mul(2).wrapping_add(1));
    let r = (-2.0 * (1.0 - u1).ln()).sqrt();
    let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
    (r * c, r * s)
}

/// A standard normal: the first of [`counter_normal_pair`]`(key, counter)`.
#[inline]
pub fn counter_normal(key: u64, counter: u64) -> f64 {
    counter_normal_pair(key, counter).0
}

/// SplitMix64 as a sequential generator (state advanced by γ, output [`mix64`]): small, fast and
/// reproducible on every platform; the bootstrap's resampling stream.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GOLDEN_GAMMA);
        mix64(self.0)
    }

    /// Uniform in `0..n` (Lemire's multiply-shift; bias < n/2⁶⁴).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_reference_and_is_a_pure_function() {
        // Reference SplitMix64 (Vigna's splitmix64.c) from state 0: first two outputs.
        assert_eq!(counter_u64(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(counter_u64(0, 1), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(hash_u64(7, 3, 11), counter_u64(counter_u64(7, 3), 11));
        assert_ne!(hash_u64(1, 2, 3), hash_u64(1, 3, 2));
        assert_ne!(hash_u64(0, 0, 0), hash_u64(0, 0, 1));
        let mut seen = std::collections::HashSet::new();
        for c in 0..10_000 {
            assert!(seen.insert(counter_u64(42, c)));
        }
    }

    #[test]
    fn counter_uniform_and_normal_have_the_right_moments() {
        let key = hash_u64(2024, 1, 0);
        let n = 200_000u64;
        let (mut s1, mut s2) = (0.0, 0.0);
        for c in 0..n {
            let u = counter_uniform(key, c);
            assert!((0.0..1.0).contains(&u));
            s1 += u;
            s2 += u * u;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 0.002, "{var}");

        let (mut m1, mut m2, mut m4, mut cross) = (0.0, 0.0, 0.0, 0.0);
        let pairs = 100_000u64;
        for c in 0..pairs {
            let (a, b) = counter_normal_pair(key, c);
            assert_eq!(a, counter_normal(key, c));
            for g in [a, b] {
                m1 += g;
                m2 += g * g;
                m4 += g.powi(4);
            }
            cross += a * b;
        }
        let k = 2.0 * pairs as f64;
        assert!((m1 / k).abs() < 0.01);
        assert!((m2 / k - 1.0).abs() < 0.02);
        assert!((m4 / k - 3.0).abs() < 0.1);
        assert!((cross / pairs as f64).abs() < 0.02);
    }

    #[test]
    fn splitmix_is_reproducible_and_uniform_enough() {
        let mut a = SplitMix64::new(7);
        let mut b = SplitMix64::new(7);
        let mut counts = [0usize; 10];
        for _ in 0..10_000 {
            let x = a.below(10);
            assert_eq!(x, b.below(10));
            counts[x] += 1;
        }
        assert!(counts.iter().all(|c| (900..1100).contains(c)), "{counts:?}");
    }
}
