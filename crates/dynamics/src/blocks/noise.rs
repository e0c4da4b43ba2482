//! Noise processes: source blocks whose realisation is a pure function of (run seed, block
//! name, step index) and whose exact one-sided PSD is known, so the same process is a seeded
//! stream in the time domain and a PSD-weighted input in the linear analysis (a
//! [`Disturbance`](crate::Disturbance)).
//!
//! Every process holds one value over each step `h` (the simulator's discrete-state update at
//! `t_n`), so its PSD as a continuous-time signal is the discrete sequence's PSD times the hold's
//! `h·sinc²(πfh)`; each [`NoiseProcess::psd`] below is that exact product.
//!
//! - [`HeldWhiteNoise`]: one-sided level `S₀`; samples of variance `S₀/(2h)`;
//!   PSD `S₀·sinc²(πfh)`.
//! - [`RandomWalkNoise`]: coefficient `K` (value unit·s^-½); `b[n+1] = b[n] + K√h·w[n]`, `b[0] = 0`;
//!   PSD `K²/(2π²f²)` exactly (the hold's `sinc²` cancels the discrete integrator's
//!   `1/(4 sin²(πfh))`).
//! - [`GaussMarkovNoise`]: a bank of independent first-order Gauss–Markov states (correlation
//!   time `T_i`, standard deviation `σ_i`), updated exactly (`x ← φx + σ√(1−φ²)w`,
//!   `φ = e^{−h/T}`), started from their stationary law; output the sum;
//!   PSD `Σ 2h·sinc²(πfh)·σ²(1−φ²)/(1 − 2φcos 2πfh + φ²)` (→ `4σ²T/(1+(2πfT)²)` as `h → 0`).

use std::f64::consts::PI;
use std::fmt::Debug;

use padsim_random::normal_at;

use crate::block::{Block, Ctx, Outputs, PortSpec};
use crate::error::{DynamicsError, check_finite, invalid};

/// Index of the initial (stationary) draw of a Gauss–Markov state: never a step index.
const INIT_INDEX: u64 = u64::MAX / 4;

/// A noise process: a source block (no inputs, one scalar output `y`, discrete state only,
/// drawing from its own stream `Ctx::seed`) with a known, exact PSD.
pub trait NoiseProcess: Block + Debug {
    /// One-sided PSD (unit²/Hz) at `f_hz` of the process as realised by a simulator stepping at
    /// `step_s` (the held samples included).
    fn psd(&self, f_hz: f64, step_s: f64) -> f64;
    /// One-sided PSD (unit²/Hz, on `[0, 1/(2h)]`) of the held *sequence* of samples (one per
    /// step): [`NoiseProcess::psd`] is this times the hold's `sinc²(πfh)`. What a diagram's
    /// step-end samples see of the process is this through the diagram's ZOH discretisation.
    fn sequence_psd(&self, f_hz: f64, step_s: f64) -> f64;
    /// SI unit of the output.
    fn unit(&self) -> &str;
    /// A boxed copy, to add to a diagram.
    fn to_block(&self) -> Box<dyn Block>;
    /// Whether the process is identically zero (every coefficient 0): such a disturbance need
    /// not be added at all.
    fn is_zero(&self) -> bool;
}

/// `sinc²(x)`, with its series near 0.
#[inline]
fn sinc2(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 3.0
    } else {
        let s = x.sin() / x;
        s * s
    }
}

fn check_nonneg(block: &str, param: &str, v: f64) -> Result<(), DynamicsError> {
    check_finite(block, param, v)?;
    if v < 0.0 {
        return Err(invalid(block, param, format!("must be >= 0, got {v}")));
    }
    Ok(())
}

/// White noise held over each step: one-sided PSD `S₀` below the step rate.
///
/// - Inputs: none. Output: `y` (1, unit settable). Discrete state: the held sample.
/// - Sample `n`: `√(S₀/(2h))·normal_at(seed, n)`. PSD: `S₀·sinc²(πfh)`.
/// - Parameter: `psd` `S₀` (unit²/Hz, one-sided). An IEEE Std 952 random-walk coefficient `N`
///   (Allan deviation `N/√τ`) is `S₀ = 2N²`.
#[derive(Clone, Debug, PartialEq)]
pub struct HeldWhiteNoise {
    psd: f64,
    unit: String,
}

impl HeldWhiteNoise {
    /// One-sided level `psd` (unit²/Hz) in `unit`.
    ///
    /// # Errors
    /// Negative or non-finite `psd`.
    pub fn new(psd: f64, unit: &str) -> Result<Self, DynamicsError> {
        check_nonneg("HeldWhiteNoise", "psd", psd)?;
        Ok(HeldWhiteNoise {
            psd,
            unit: unit.to_string(),
        })
    }
    /// From the IEEE random-walk coefficient `N` (unit·√s): `S₀ = 2N²`.
    ///
    /// # Errors
    /// Negative or non-finite `n`.
    pub fn from_ieee_coefficient(n: f64, unit: &str) -> Result<Self, DynamicsError> {
        check_nonneg("HeldWhiteNoise", "coefficient", n)?;
        Self::new(2.0 * n * n, unit)
    }
    /// The one-sided level `S₀`.
    pub fn level(&self) -> f64 {
        self.psd
    }
}

impl Block for HeldWhiteNoise {
    fn input_ports(&self) -> Vec<PortSpec> {
        Vec::new()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("y", self.unit.clone())]
    }
    fn discrete_states(&self) -> usize {
        1
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.data[0] = cx.xd[0];
    }
    fn update_discrete(&self, cx: &Ctx, xd_next: &mut [f64]) {
        xd_next[0] = (self.psd / (2.0 * cx.h_s)).sqrt() * normal_at(cx.seed, cx.step);
    }
}

impl NoiseProcess for HeldWhiteNoise {
    fn psd(&self, f_hz: f64, step_s: f64) -> f64 {
        self.psd * sinc2(PI * f_hz * step_s)
    }
    fn sequence_psd(&self, _f_hz: f64, _step_s: f64) -> f64 {
        self.psd
    }
    fn unit(&self) -> &str {
        &self.unit
    }
    fn to_block(&self) -> Box<dyn Block> {
        Box::new(self.clone())
    }
    fn is_zero(&self) -> bool {
        self.psd == 0.0
    }
}

/// A random walk, started at 0: `b[n+1] = b[n] + K√h·normal_at(seed, n)`, held over the step.
///
/// - Inputs: none. Output: `y` (1). Discrete state: `b`.
/// - Parameter: `K` (unit/√s; the IEEE rate-random-walk coefficient when the value is a rate).
/// - PSD (one-sided, exact for the held walk): `K²/(2π²f²)`. The process has stationary
///   increments only; a run's variance about its mean is finite (`K²T/6`).
#[derive(Clone, Debug, PartialEq)]
pub struct RandomWalkNoise {
    coef: f64,
    unit: String,
}

impl RandomWalkNoise {
    /// Coefficient `coef` (unit/√s).
    ///
    /// # Errors
    /// Negative or non-finite `coef`.
    pub fn new(coef: f64, unit: &str) -> Result<Self, DynamicsError> {
        check_nonneg("RandomWalkNoise", "coefficient", coef)?;
        Ok(RandomWalkNoise {
            coef,
            unit: unit.to_string(),
        })
    }
    /// The coefficient `K`.
    pub fn coefficient(&self) -> f64 {
        self.coef
    }
}

impl Block for RandomWalkNoise {
    fn input_ports(&self) -> Vec<PortSpec> {
        Vec::new()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("y", self.unit.clone())]
    }
    fn discrete_states(&self) -> usize {
        1
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.data[0] = cx.xd[0];
    }
    fn update_discrete(&self, cx: &Ctx, xd_next: &mut [f64]) {
        // The walk's value over step n is b[n]: step 0 holds b[0] = 0.
        if cx.step > 0 {
            xd_next[0] += self.coef * cx.h_s.sqrt() * normal_at(cx.seed, cx.step - 1);
        }
    }
}

impl NoiseProcess for RandomWalkNoise {
    fn psd(&self, f_hz: f64, _step_s: f64) -> f64 {
        if f_hz <= 0.0 {
            return f64::INFINITY;
        }
        self.coef * self.coef / (2.0 * PI * PI * f_hz * f_hz)
    }
    fn sequence_psd(&self, f_hz: f64, step_s: f64) -> f64 {
        // increments of variance K²h: 2h·K²h/|1 − e^{−j2πfh}|² = K²h²/(2 sin²(πfh))
        let s = (PI * f_hz * step_s).sin();
        if s == 0.0 {
            return f64::INFINITY;
        }
        self.coef * self.coef * step_s * step_s / (2.0 * s * s)
    }
    fn unit(&self) -> &str {
        &self.unit
    }
    fn to_block(&self) -> Box<dyn Block> {
        Box::new(self.clone())
    }
    fn is_zero(&self) -> bool {
        self.coef == 0.0
    }
}

/// A sum of independent first-order Gauss–Markov states, each started from its stationary law.
///
/// - Inputs: none. Output: `y` (1), the sum. Discrete state: one per Gauss–Markov state.
/// - State `i` (correlation time `T_i`, standard deviation `σ_i`) draws from
///   `seed.child_index(i)`: initial value `σ_i·normal_at(·, INIT)`, then
///   `x ← φx + σ√(1−φ²)·normal_at(·, n)`, `φ = e^{−h/T_i}` (exact in discrete time).
/// - PSD: `Σ_i 2h·sinc²(πfh)·σ_i²(1−φ_i²)/(1 − 2φ_i cos 2πfh + φ_i²)`.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussMarkovNoise {
    times_s: Vec<f64>,
    sigmas: Vec<f64>,
    unit: String,
}

impl GaussMarkovNoise {
    /// States of correlation times `times_s` (s, > 0) and standard deviations `sigmas` (≥ 0).
    ///
    /// # Errors
    /// Lengths differ, a non-positive or non-finite time, a negative or non-finite sigma.
    pub fn new(times_s: Vec<f64>, sigmas: Vec<f64>, unit: &str) -> Result<Self, DynamicsError> {
        if times_s.len() != sigmas.len() {
            return Err(invalid(
                "GaussMarkovNoise",
                "sigmas",
                format!(
                    "needs one value per correlation time ({}), got {}",
                    times_s.len(),
                    sigmas.len()
                ),
            ));
        }
        for &t in &times_s {
            check_finite("GaussMarkovNoise", "times_s", t)?;
            if t <= 0.0 {
                return Err(invalid(
                    "GaussMarkovNoise",
                    "times_s",
                    format!("must be > 0 (s), got {t}"),
                ));
            }
        }
        for &s in &sigmas {
            check_nonneg("GaussMarkovNoise", "sigmas", s)?;
        }
        Ok(GaussMarkovNoise {
            times_s,
            sigmas,
            unit: unit.to_string(),
        })
    }
    /// Correlation times (s).
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }
    /// Standard deviations.
    pub fn sigmas(&self) -> &[f64] {
        &self.sigmas
    }
}

impl Block for GaussMarkovNoise {
    fn input_ports(&self) -> Vec<PortSpec> {
        Vec::new()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("y", self.unit.clone())]
    }
    fn discrete_states(&self) -> usize {
        self.times_s.len()
    }
    fn initial_state(&self, _xc: &mut [f64], xd: &mut [f64], seed: padsim_random::StreamSeed) {
        for (i, (x, s)) in xd.iter_mut().zip(&self.sigmas).enumerate() {
            *x = s * normal_at(seed.child_index(i as u64), INIT_INDEX);
        }
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.data[0] = cx.xd.iter().sum();
    }
    fn update_discrete(&self, cx: &Ctx, xd_next: &mut [f64]) {
        // The value over step n is the state after n updates; step 0 holds the initial draw.
        if cx.step == 0 {
            return;
        }
        for (i, x) in xd_next.iter_mut().enumerate() {
            let phi = (-cx.h_s / self.times_s[i]).exp();
            let w = normal_at(cx.seed.child_index(i as u64), cx.step - 1);
            *x = phi * *x + self.sigmas[i] * (1.0 - phi * phi).sqrt() * w;
        }
    }
}

impl NoiseProcess for GaussMarkovNoise {
    fn psd(&self, f_hz: f64, step_s: f64) -> f64 {
        self.sequence_psd(f_hz, step_s) * sinc2(PI * f_hz * step_s)
    }
    fn sequence_psd(&self, f_hz: f64, step_s: f64) -> f64 {
        let h = step_s;
        let hold = 2.0 * h;
        self.times_s
            .iter()
            .zip(&self.sigmas)
            .map(|(&t, &s)| {
                let phi = (-h / t).exp();
                // 1 − 2φ cos + φ² = (1 − φ)² + 2φ(1 − cos), kept in that form near f = 0.
                let one_minus_cos = 2.0 * (PI * f_hz * h).sin().powi(2);
                let den = (1.0 - phi).powi(2) + 2.0 * phi * one_minus_cos;
                hold * s * s * (1.0 - phi * phi) / den
            })
            .sum()
    }
    fn unit(&self) -> &str {
        &self.unit
    }
    fn to_block(&self) -> Box<dyn Block> {
        Box::new(self.clone())
    }
    fn is_zero(&self) -> bool {
        self.sigmas.iter().all(|&s| s == 0.0)
    }
}

/// A named disturbance: a noise source of a run, with its process. The name is unique in a
/// run (`<block>/<term>`, e.g. `gyro/arw`); in the time domain the process is a source block of
/// that name (so its stream comes from (run seed, name)), in the linear analysis an exported
/// input of that name weighted by [`NoiseProcess::psd`].
#[derive(Clone, Debug)]
pub struct Disturbance {
    /// Unique name, `<block>/<term>`.
    pub name: String,
    /// The process.
    pub process: std::sync::Arc<dyn NoiseProcess>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DiagramBuilder, Integrator, Recorder, SimOptions, Simulator};

    fn record(block: impl Block + 'static, h: f64, n: u64, seed: u64) -> Vec<f64> {
        let mut b = DiagramBuilder::new();
        let id = b.add("noise", block);
        b.export_output("y", id, "y");
        let d = b.build().unwrap();
        let mut sim = Simulator::new(
            &d,
            SimOptions {
                step_s: h,
                method: Integrator::Rk4,
                seed,
                t0_s: 0.0,
            },
        )
        .unwrap();
        let mut rec = Recorder::new(&d, &["y"], 1).unwrap();
        sim.run_steps(n, &mut rec).unwrap();
        rec.column(0)
    }

    /// `∫ g df` over `[a, b]` by Simpson's rule in `ln f` (200 000 panels).
    fn log_integral(g: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let n = 200_000;
        let (la, lb) = (a.ln(), b.ln());
        let w = (lb - la) / n as f64;
        let mut acc = 0.0;
        for k in 0..=n {
            let f = (la + k as f64 * w).exp();
            let c = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += c * g(f) * f;
        }
        acc * w / 3.0
    }

    #[test]
    fn held_white_variance_is_level_over_two_h() {
        let (s0, h, n) = (4.0, 0.01, 200_000u64);
        let x = record(HeldWhiteNoise::new(s0, "1").unwrap(), h, n, 3);
        let var = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        let want = s0 / (2.0 * h);
        // σ of a sample variance of n independent Gaussians: √(2/n)·σ².
        let tol = 4.0 * (2.0 / x.len() as f64).sqrt() * want;
        assert!((var - want).abs() < tol, "{var} vs {want} ± {tol}");
        // ∫ S₀ sinc²(πfh) df over [0, ∞) = S₀/(2h): the PSD integrates to the variance.
        let p = HeldWhiteNoise::new(s0, "1").unwrap();
        let integral = log_integral(|f| p.psd(f, h), 1e-6, 1e6);
        assert!((integral / want - 1.0).abs() < 2e-3, "{integral} vs {want}");
    }

    #[test]
    fn random_walk_variance_grows_as_k2_t() {
        // Over many seeds: Var b(t) = K² t at t = n·h (the value held over step n is b[n]).
        let (k, h, n) = (0.5, 0.1, 400u64);
        let seeds = 400;
        let mut sum2 = 0.0;
        for s in 0..seeds {
            let x = record(RandomWalkNoise::new(k, "1").unwrap(), h, n, s);
            let last = *x.last().unwrap(); // the value held over step n − 1: b[n − 1]
            sum2 += last * last;
        }
        let var = sum2 / seeds as f64;
        let want = k * k * (n - 1) as f64 * h;
        let tol = 4.0 * (2.0 / seeds as f64).sqrt() * want;
        assert!((var - want).abs() < tol, "{var} vs {want} ± {tol}");
    }

    #[test]
    fn gauss_markov_is_stationary_and_its_psd_integrates_to_its_variance() {
        let (t, sigma, h) = (2.0, 3.0, 0.05);
        let p = GaussMarkovNoise::new(vec![t], vec![sigma], "1").unwrap();
        // The held process's variance is σ² exactly; its PSD integrates to it over [0, ∞).
        let integral = log_integral(|f| p.psd(f, h), 1e-9, 1e6);
        assert!(
            (integral / (sigma * sigma) - 1.0).abs() < 2e-3,
            "{integral}"
        );
        // h → 0: the Lorentzian 4σ²T/(1+(2πfT)²).
        for f in [1e-3, 0.1, 1.0] {
            let lor = 4.0 * sigma * sigma * t / (1.0 + (2.0 * PI * f * t).powi(2));
            assert!((p.psd(f, 1e-6) / lor - 1.0).abs() < 1e-4, "f {f}");
        }
        // Stationary from step 0: the variance over seeds at steps 0 and 100.
        let seeds = 400;
        let (mut v0, mut v100) = (0.0, 0.0);
        for s in 0..seeds {
            let x = record(p.clone(), h, 101, s);
            v0 += x[0] * x[0];
            v100 += x[100] * x[100];
        }
        let tol = 4.0 * (2.0 / seeds as f64).sqrt() * sigma * sigma;
        for v in [v0 / seeds as f64, v100 / seeds as f64] {
            assert!((v - sigma * sigma).abs() < tol, "{v}");
        }
    }

    #[test]
    fn bad_parameters_name_the_parameter() {
        assert!(
            HeldWhiteNoise::new(-1.0, "1")
                .unwrap_err()
                .to_string()
                .contains("psd")
        );
        assert!(
            RandomWalkNoise::new(f64::NAN, "1")
                .unwrap_err()
                .to_string()
                .contains("coefficient")
        );
        assert!(
            GaussMarkovNoise::new(vec![0.0], vec![1.0], "1")
                .unwrap_err()
                .to_string()
                .contains("times_s")
        );
        assert!(
            GaussMarkovNoise::new(vec![1.0], vec![], "1")
                .unwrap_err()
                .to_string()
                .contains("sigmas")
        );
    }
}
