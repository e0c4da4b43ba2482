//! Shared construction of the benchmark systems (included by the perf example and the bench).
//!
//! For each n: a seeded random stable LTI system with n states, 1 input and 2 outputs, like
//! the shared baseline `../shared/perf/peers.py`: n/2 complex pole pairs with natural
//! frequency log-uniform in [0.5, 30] Hz and ζ uniform in [0.05, 0.7], made dense by a
//! well-conditioned similarity `A = T J T⁻¹` (T = I + 0.3·G/√n, G standard normal); B, C
//! standard normal, D = 0.01.

use nalgebra::DMatrix;
use padsim_random::{StreamSeed, normal_at, uniform_at};

/// `(A, B, C, D)` of the n-state test system.
pub fn test_system(
    n: usize,
    seed: u64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let s = StreamSeed::new(seed, &format!("perf-system-{n}"));
    let mut k = 0u64;
    let mut uni = || {
        k += 1;
        uniform_at(s, k)
    };
    let mut j = DMatrix::<f64>::zeros(n, n);
    for p in 0..n / 2 {
        let f = (0.5f64.ln() + uni() * (30.0f64.ln() - 0.5f64.ln())).exp();
        let zeta = 0.05 + 0.65 * uni();
        let w = 2.0 * std::f64::consts::PI * f;
        let (re, im) = (-zeta * w, w * (1.0 - zeta * zeta).sqrt());
        let i = 2 * p;
        j[(i, i)] = re;
        j[(i + 1, i + 1)] = re;
        j[(i, i + 1)] = im;
        j[(i + 1, i)] = -im;
    }
    let g = s.child("g");
    let scale = 0.3 / (n as f64).sqrt();
    let t = DMatrix::<f64>::from_fn(n, n, |r, c| {
        (if r == c { 1.0 } else { 0.0 }) + scale * normal_at(g, (r * n + c) as u64)
    });
    let tinv = t.clone().try_inverse().expect("T is invertible");
    let a = &t * j * tinv;
    let bs = s.child("b");
    let b = DMatrix::<f64>::from_fn(n, 1, |r, _| normal_at(bs, r as u64));
    let cs = s.child("c");
    let c = DMatrix::<f64>::from_fn(2, n, |r, cc| normal_at(cs, (r * n + cc) as u64));
    let d = DMatrix::<f64>::from_element(2, 1, 0.01);
    (a, b, c, d)
}

/// The seeded unit white-noise input sequence.
pub fn test_input(len: usize, seed: u64) -> Vec<f64> {
    let s = StreamSeed::new(seed, "perf-input");
    (0..len as u64).map(|k| normal_at(s, k)).collect()
}

#[allow(dead_code)]
fn main() {}
