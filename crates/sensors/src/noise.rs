//! The crate's noise conventions, and the Gauss–Markov banks that realise bias instability and
//! tabulated drift PSDs.
//!
//! Every noise term of a sensor is a disturbance (see [`crate::disturbance`]): a noise source
//! block of [`padsim_dynamics::blocks`] feeding an input port of the sensor, realised in the time
//! domain from its own stream and weighted by its exact PSD ([`NoiseProcess::psd`]) in the linear
//! analysis. Conventions (one for the whole crate):
//! - PSDs are **one-sided** (unit²/Hz over `f ≥ 0`) everywhere in padsim: [`NoiseProcess::psd`],
//!   the `drift_psd` tables, [`GaussMarkovBank::psd_one_sided`].
//! - A white-noise coefficient `N` named `*_per_sqrt_hz` (or `*_per_sqrt_hr`) is the IEEE Std
//!   952/1293 random-walk coefficient: `N²` is the *two-sided* PSD, so the one-sided PSD is `2N²`
//!   and the Allan deviation is `σ(τ) = N/√τ`. Its process is
//!   [`HeldWhiteNoise::from_ieee_coefficient`]`(N)`: one sample of variance `N²/h` held per step
//!   `h` (= one-sided PSD / (2h)), PSD `2N²·sinc²(πfh)`, Allan variance at `τ = m·h` exactly
//!   `N²/τ`.
//! - A random walk of coefficient `K` (rate random walk) is [`RandomWalkNoise`]`(K)`:
//!   `b[n+1] = b[n] + K·√h·w[n]`, one-sided PSD `K²/(2π²f²)`, Allan variance
//!   `K²τ/3 + K²h²/(6τ)` (→ `K²τ/3`).
//! - A first-order Gauss–Markov state (variance `σ²`, correlation time `T`) is updated exactly:
//!   `x[n+1] = φ·x[n] + σ·√(1−φ²)·w[n]` with `φ = exp(−h/T)`; its one-sided PSD is
//!   `4σ²T / (1 + (2πfT)²)` in the continuous-time limit. A [`GaussMarkovBank`] (correlation
//!   times and standard deviations) is realised by one [`GaussMarkovNoise`] (the sum of
//!   independent states, each started from its stationary law): [`GaussMarkovBank::noise`].
//! - Bias instability `B` (flicker; IEEE Std 952's `S(f) = B²/(2πf)` is, like `N²`, the two-sided
//!   PSD, so the one-sided PSD is `B²/(πf)` and the Allan floor `√(2 ln 2/π)·B = 0.664·B`) is a sum
//!   of Gauss–Markov states with correlation times spaced [`FLICKER_POLES_PER_DECADE`] per decade
//!   over a chosen range `[T_min, T_max]`, all with the same variance `σ² = B²·Δ/π` (`Δ` the spacing
//!   in ln T): in the continuum limit the sum of Lorentzians `Σ 4σ²T/(1+(2πfT)²)` is exactly
//!   `B²/(πf)` for `1/(2πT_max) ≪ f ≪ 1/(2πT_min)` (the missing poles cost a fraction ≈ `4fT_min`
//!   at the top of the band and ≈ `1/(π²fT_max)` at the bottom), and the Allan deviation is within
//!   2 % of `0.664·B` for `30·T_min ≤ τ ≤ T_max/10`, falling off outside. The parameters name that
//!   flat range of τ; the poles are placed accordingly (see [`GaussMarkovBank::flicker`]).
//!
//! Each term's source block is named `"{sensor}/{term}"` ([`crate::add_noisy`]) and draws sample
//! `n` from the stream of (run seed, that name), so its realisation depends only on (run seed,
//! sensor name, term, step index).
//!
//! [`NoiseProcess::psd`]: padsim_dynamics::NoiseProcess::psd
//! [`HeldWhiteNoise::from_ieee_coefficient`]: padsim_dynamics::blocks::HeldWhiteNoise::from_ieee_coefficient
//! [`RandomWalkNoise`]: padsim_dynamics::blocks::RandomWalkNoise

use padsim_dynamics::DynamicsError;
use padsim_dynamics::blocks::GaussMarkovNoise;

/// Number of Gauss–Markov poles per decade of correlation time used to build flicker noise.
pub const FLICKER_POLES_PER_DECADE: f64 = 3.0;

/// A bank of independent first-order Gauss–Markov states, each with its own correlation time and
/// standard deviation: the design of a noise term, realised by [`GaussMarkovBank::noise`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GaussMarkovBank {
    /// Correlation time of each state (s).
    pub times_s: Vec<f64>,
    /// Standard deviation of each state (value unit).
    pub sigmas: Vec<f64>,
}

impl GaussMarkovBank {
    /// The flicker (bias-instability) bank of coefficient `b` (value unit; one-sided
    /// `S(f) = b²/(πf)`) whose Allan deviation is within 2 % of `0.664·b` for averaging times
    /// `tau_lo_s ≤ τ ≤ tau_hi_s` (for a step `h ≤ tau_lo_s/10`): the poles span correlation times
    /// `[tau_lo_s/30, 10·tau_hi_s]`. Empty when `b == 0`.
    pub fn flicker(b: f64, tau_lo_s: f64, tau_hi_s: f64) -> Self {
        if b == 0.0 {
            return Self::default();
        }
        let (t_min_s, t_max_s) = (tau_lo_s / 30.0, tau_hi_s * 10.0);
        let span = (t_max_s / t_min_s).ln();
        let n = ((FLICKER_POLES_PER_DECADE * span / std::f64::consts::LN_10).ceil() as usize)
            .max(1)
            + 1;
        let delta = span / (n - 1) as f64;
        let sigma = (b * b * delta / std::f64::consts::PI).sqrt();
        let times_s = (0..n).map(|i| t_min_s * (delta * i as f64).exp()).collect();
        GaussMarkovBank {
            times_s,
            sigmas: vec![sigma; n],
        }
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// Whether the bank has no states.
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// The bank's one-sided PSD at `f_hz` (value unit² / Hz), in the continuous-time limit
    /// (the realisation's exact PSD at a step `h` is its [`GaussMarkovNoise`]'s `psd(f, h)`).
    pub fn psd_one_sided(&self, f_hz: f64) -> f64 {
        self.times_s
            .iter()
            .zip(&self.sigmas)
            .map(|(&t, &s)| {
                let x = 2.0 * std::f64::consts::PI * f_hz * t;
                4.0 * s * s * t / (1.0 + x * x)
            })
            .sum()
    }

    /// The realisation: one [`GaussMarkovNoise`] source of these states, output in `unit`
    /// (identically zero for an empty bank).
    ///
    /// # Errors
    /// A non-positive or non-finite correlation time, a negative or non-finite sigma.
    pub fn noise(&self, unit: &str) -> Result<GaussMarkovNoise, DynamicsError> {
        GaussMarkovNoise::new(self.times_s.clone(), self.sigmas.clone(), unit)
    }
}

/// Allan variance of a process of one-sided PSD `psd(f)` at averaging time `tau_s`:
/// `σ²(τ) = 2∫ S(f)·sin⁴(πfτ)/(πfτ)² df` from `f_lo` to `f_hi` (Simpson's rule on a log grid up
/// to `1/τ`, then on a linear grid of 32 points per `1/τ`, so the oscillating kernel is resolved).
/// Used to check noise designs (for example the flicker bank's Allan floor).
pub fn allan_variance_from_psd(psd: impl Fn(f64) -> f64, tau_s: f64, f_lo: f64, f_hi: f64) -> f64 {
    let kernel = |f: f64| {
        let x = std::f64::consts::PI * f * tau_s;
        let s = x.sin();
        2.0 * psd(f) * s.powi(4) / (x * x)
    };
    let simpson = |g: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize| {
        let n = n + n % 2;
        let dx = (b - a) / n as f64;
        let mut acc = g(a) + g(b);
        for i in 1..n {
            acc += g(a + dx * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        acc * dx / 3.0
    };
    let f_c = (1.0 / tau_s).clamp(f_lo, f_hi);
    let mut total = 0.0;
    if f_c > f_lo {
        let g = |u: f64| {
            let f = u.exp();
            kernel(f) * f
        };
        total += simpson(&g, f_lo.ln(), f_c.ln(), 4000);
    }
    if f_hi > f_c {
        let n = ((f_hi - f_c) * tau_s * 32.0).ceil() as usize;
        total += simpson(&kernel, f_c, f_hi, n.max(2));
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flicker_bank_psd_is_one_over_f_in_band() {
        let b = 1.0;
        let bank = GaussMarkovBank::flicker(b, 30.0, 1e4); // poles T = 1 … 1e5 s
        // Inside the band the edge losses are ≈ 4·f·T_min + 1/(π²·f·T_max) ≤ 1.3 % here, and the
        // ripple of 3 poles/decade is far smaller.
        for &f in &[1e-3, 3e-3] {
            let want = b * b / (std::f64::consts::PI * f);
            let got = bank.psd_one_sided(f);
            assert!((got / want - 1.0).abs() < 0.02, "f {f}: {got} vs {want}");
        }
    }

    #[test]
    fn flicker_bank_allan_floor_is_0664_b_over_the_named_range() {
        let b = 1.0;
        let bank = GaussMarkovBank::flicker(b, 1.0, 1e4);
        let floor = (2.0 * std::f64::consts::LN_2 / std::f64::consts::PI).sqrt() * b;
        for k in 0..=16 {
            let tau = 10f64.powf(k as f64 * 0.25);
            let adev =
                allan_variance_from_psd(|f| bank.psd_one_sided(f), tau, 1e-12, 100.0 / tau).sqrt();
            assert!(
                (adev / floor - 1.0).abs() < 0.02,
                "tau {tau}: {adev} vs {floor}"
            );
        }
    }

    #[test]
    fn allan_of_white_psd_is_n_over_sqrt_tau() {
        // One-sided PSD 2N² → σ² = N²/τ.
        let n = 0.3;
        for &tau in &[1.0, 10.0] {
            let v = allan_variance_from_psd(|_| 2.0 * n * n, tau, 1e-7, 1e3 / tau);
            assert!((v / (n * n / tau) - 1.0).abs() < 2e-3, "tau {tau}: {v}");
        }
    }
}
