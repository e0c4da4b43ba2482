//! Reproducible, named random streams for padsim.
//!
//! Every random source in padsim (a ground channel, a gyro's angle random walk, a level vial's
//! noise) draws from its own stream, named by the scenario seed and the source's name. Adding a
//! source therefore changes nobody else's noise, and the same scenario and seed give
//! bit-identical samples on every machine and for every thread count.
//!
//! Main types and functions:
//! - [`StreamSeed`]: the 64-bit key of one stream, derived from `(seed, name)` with
//!   [`StreamSeed::new`] and refined with [`StreamSeed::child`] (for example one child per
//!   multirate level of a ground channel).
//! - [`StreamSeed::rng`]: a sequential generator ([`rand::rngs::ChaCha8Rng`], portable and
//!   seekable) for consumers that draw samples in order, such as ground synthesis.
//! - [`normal_at`] / [`uniform_at`]: *counter-based* samples, a pure function of
//!   `(stream, index)`. A block that needs the k-th white-noise sample computes it without
//!   holding any generator state, so blocks stay `&self` and the simulator holds no RNG.
//!
//! ```
//! use padsim_random::{StreamSeed, normal_at};
//! let s = StreamSeed::new(42, "gyro/arw");
//! let a = normal_at(s, 7);
//! assert_eq!(a, normal_at(StreamSeed::new(42, "gyro/arw"), 7)); // reproducible
//! assert_ne!(a, normal_at(StreamSeed::new(42, "vial/noise"), 7)); // independent by name
//! ```

use rand::SeedableRng;
pub use rand::rngs::ChaCha8Rng;

/// The key of one named random stream: a pure function of the scenario seed and the name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StreamSeed(pub u64);

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
#[inline]
pub const fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a over `bytes` (offset basis `0xcbf29ce484222325`, prime `0x100000001b3`):
/// stable across platforms and Rust versions. Names streams here; padsim's batch runs also
/// use it to fingerprint a run's canonical spec.
///
/// ```
/// assert_eq!(padsim_random::fnv1a(b""), 0xcbf2_9ce4_8422_2325);
/// assert_eq!(padsim_random::fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
/// ```
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

impl StreamSeed {
    /// The stream of source `name` in a run with scenario seed `seed`.
    pub fn new(seed: u64, name: &str) -> Self {
        StreamSeed(mix64(mix64(seed ^ GOLDEN) ^ fnv1a(name.as_bytes())))
    }

    /// A sub-stream of this one, named (for example `"level3"`).
    pub fn child(self, name: &str) -> Self {
        StreamSeed(mix64(self.0.wrapping_add(GOLDEN) ^ fnv1a(name.as_bytes())))
    }

    /// A numbered sub-stream of this one.
    pub fn child_index(self, index: u64) -> Self {
        StreamSeed(mix64(
            self.0 ^ mix64(index.wrapping_mul(GOLDEN).wrapping_add(1)),
        ))
    }

    /// A sequential, portable generator for this stream.
    pub fn rng(self) -> ChaCha8Rng {
        let mut key = [0u8; 32];
        for (i, chunk) in key.chunks_exact_mut(8).enumerate() {
            chunk.copy_from_slice(
                &mix64(self.0.wrapping_add(GOLDEN.wrapping_mul(i as u64 + 1))).to_le_bytes(),
            );
        }
        ChaCha8Rng::from_seed(key)
    }
}

/// The `index`-th raw 64-bit value of a stream (counter-based SplitMix64).
#[inline]
pub fn u64_at(stream: StreamSeed, index: u64) -> u64 {
    mix64(stream.0 ^ mix64(index.wrapping_add(1).wrapping_mul(GOLDEN)))
}

/// The `index`-th sample of a stream, uniform on the open interval (0, 1).
#[inline]
pub fn uniform_at(stream: StreamSeed, index: u64) -> f64 {
    // 53 random bits, offset by half an ulp so that 0 and 1 are never returned.
    ((u64_at(stream, index) >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The `index`-th sample of a stream, standard normal (mean 0, variance 1).
///
/// Box–Muller on two counter-based uniforms (indices `2·index` and `2·index + 1` of the stream's
/// raw values), so each index below 2⁶³ is an independent exact N(0, 1) draw (index `k + 2⁶³`
/// wraps onto index `k`).
#[inline]
pub fn normal_at(stream: StreamSeed, index: u64) -> f64 {
    let u1 = uniform_at(stream, index.wrapping_mul(2));
    let u2 = uniform_at(stream, index.wrapping_mul(2).wrapping_add(1));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn normal_moments_match_within_statistical_error() {
        let s = StreamSeed::new(1, "moments");
        let n = 400_000u64;
        let (mut m1, mut m2, mut m4) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let x = normal_at(s, k);
            m1 += x;
            m2 += x * x;
            m4 += x.powi(4);
        }
        let nf = n as f64;
        let (m1, m2, m4) = (m1 / nf, m2 / nf, m4 / nf);
        // Standard errors of the sample moments of N(0,1): 1/sqrt(n), sqrt(2/n), sqrt(96/n).
        assert!(m1.abs() < 4.0 / nf.sqrt(), "mean {m1}");
        assert!((m2 - 1.0).abs() < 4.0 * (2.0 / nf).sqrt(), "var {m2}");
        assert!((m4 - 3.0).abs() < 4.0 * (96.0 / nf).sqrt(), "kurt {m4}");
    }

    #[test]
    fn adjacent_samples_are_uncorrelated() {
        let s = StreamSeed::new(2, "corr");
        let n = 200_000u64;
        let mut c = 0.0;
        for k in 0..n {
            c += normal_at(s, k) * normal_at(s, k + 1);
        }
        let r = c / n as f64;
        assert!(r.abs() < 4.0 / (n as f64).sqrt(), "lag-1 correlation {r}");
    }

    #[test]
    fn named_and_child_streams_are_uncorrelated() {
        let base = StreamSeed::new(3, "ground/accel_x");
        let others = [
            StreamSeed::new(3, "ground/accel_y"),
            StreamSeed::new(4, "ground/accel_x"),
            base.child_index(0),
            base.child_index(1),
            base.child("level3"),
        ];
        let n = 200_000u64;
        let tol = 4.0 / (n as f64).sqrt();
        for (i, &s) in others.iter().enumerate() {
            assert_ne!(s, base);
            let r = (0..n)
                .map(|k| normal_at(base, k) * normal_at(s, k))
                .sum::<f64>()
                / n as f64;
            assert!(
                r.abs() < tol,
                "stream {i}: correlation {r} with the base stream"
            );
            // the sequential generators of the two streams differ too
            let (mut a, mut b) = (base.rng(), s.rng());
            assert_ne!(a.next_u64(), b.next_u64());
        }
        assert_ne!(base.child_index(0), base.child_index(1));
        // the documented wrap of the counter
        assert_eq!(normal_at(base, 5), normal_at(base, 5 + (1 << 63)));
    }

    #[test]
    fn streams_are_named_and_stable() {
        assert_eq!(StreamSeed::new(5, "a"), StreamSeed::new(5, "a"));
        assert_ne!(StreamSeed::new(5, "a"), StreamSeed::new(5, "b"));
        assert_ne!(StreamSeed::new(5, "a"), StreamSeed::new(6, "a"));
        assert_ne!(
            StreamSeed::new(5, "a").child("x"),
            StreamSeed::new(5, "a").child("y")
        );
        let mut r1 = StreamSeed::new(5, "a").rng();
        let mut r2 = StreamSeed::new(5, "a").rng();
        assert_eq!(r1.next_u64(), r2.next_u64());
        // Pinned values: a change here changes every padsim realisation, so it must be deliberate.
        assert_eq!(StreamSeed::new(0, "pin").0, 0xaef4_f265_42c4_393d);
        assert_eq!(normal_at(StreamSeed::new(0, "pin"), 3), -0.3663823199055907);
    }
}
