//! `allan-deviation`: the overlapping Allan deviation of the indicated error at listed
//! averaging times (IEEE Std 952; the gyro's N, B and K terms read off its slopes).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::Instrument;
use crate::predict::{RunSpectra, fold_to_baseband};
use crate::procedure::{
    Estimate, Estimator, ProcedureDef, RunGeometry, Signal, check_times, oscillation_breakpoints,
    sin4_resolved, time_label, whole_steps,
};
use crate::stats::BatchedMoments;

/// Parameters of `allan-deviation`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllanParams {
    /// Averaging times τ (s), each a whole number of steps and at most 1e7 steps (the estimator
    /// keeps `2τ/h` running sums); one metric each (`allan-deviation/tau_<τ>s`). Default
    /// `[1, 10, 100]`.
    pub taus_s: Vec<f64>,
}

impl Default for AllanParams {
    fn default() -> Self {
        AllanParams {
            taus_s: vec![1.0, 10.0, 100.0],
        }
    }
}

/// Averaging times a measured record must span, at least.
const MIN_RECORD_TAUS: f64 = 20.0;
/// The maximum of `2 sin⁴x/x²` (at x = 1.1656), a bound of the discrete transfer too.
const TRANSFER_MAX: f64 = 1.0497;
/// The longest τ, in steps (memory: two sums per step of 2τ).
const MAX_TAU_STEPS: u64 = 10_000_000;

impl ProcedureDef for AllanParams {
    fn validate(&self, _instrument: &Instrument, step_s: f64) -> Result<(), TestbenchError> {
        check_times("taus_s", &self.taus_s)?;
        for (i, &t) in self.taus_s.iter().enumerate() {
            if !(step_s.is_finite() && step_s > 0.0) {
                continue;
            }
            match whole_steps(t, step_s) {
                None => {
                    return Err(TestbenchError::InvalidParameter {
                        param: format!("params.taus_s[{i}]"),
                        reason: format!(
                            "{t} s is not a whole number of steps of run.step_s = {step_s} s"
                        ),
                    });
                }
                Some(m) if m > MAX_TAU_STEPS => {
                    return Err(TestbenchError::InvalidParameter {
                        param: format!("params.taus_s[{i}]"),
                        reason: format!(
                            "{t} s is {m} steps, more than the {MAX_TAU_STEPS} the estimator holds"
                        ),
                    });
                }
                Some(_) => {}
            }
        }
        Ok(())
    }
    fn min_measured_s(&self) -> f64 {
        MIN_RECORD_TAUS * self.taus_s.iter().cloned().fold(0.0, f64::max)
    }
    fn estimators(&self, run: &RunGeometry, instrument: &Instrument) -> Vec<Box<dyn Estimator>> {
        let unit = instrument.def().report_unit();
        self.taus_s
            .iter()
            .map(|&t| Box::new(AllanEstimator::new(t, run, unit)) as Box<dyn Estimator>)
            .collect()
    }
}

/// The overlapping Allan deviation at `τ = m·h` of the measured samples: with `C` the running
/// sum, `d_n = (C_n − 2C_{n−m} + C_{n−2m})/m` (the difference of two adjacent `m`-sample means)
/// at every sample `n ≥ 2m`, `σ²(τ) = mean(d²)/2`.
///
/// Spectral weight: `E[σ²] = ∫ S(f)·2 sin⁴(πfτ)/(m² sin²(πfh)) df` (→ `2 sin⁴(πfτ)/(πfτ)²`, the
/// IEEE transfer function, for `f ≪ 1/h`). Standard error: `Var[mean d²] ≈ (1/T)∫P_d² df` with
/// `P_d` the spectrum of `d` folded to `1/(2h)` (asymptotic: `T ≫ τ`).
#[derive(Clone, Debug)]
pub struct AllanEstimator {
    tau_s: f64,
    m: usize,
    /// Ring of the last `2m + 1` running sums `C_n` (sum of the first `n` measured samples),
    /// `C_n` at `n mod (2m + 1)`; `C_0 = 0`.
    ring: Vec<f64>,
    sum: f64,
    count: u64,
    seen: u64,
    run: RunGeometry,
    moments: BatchedMoments,
    unit: (&'static str, f64),
}

impl AllanEstimator {
    /// At `tau_s` (a whole number of steps of `run.step_s`; rounded otherwise).
    pub fn new(tau_s: f64, run: &RunGeometry, unit: (&'static str, f64)) -> Self {
        let m = (tau_s / run.step_s).round().max(1.0) as usize;
        let samples = (run.measured_steps + 1).saturating_sub(2 * m as u64);
        AllanEstimator {
            tau_s,
            m,
            ring: vec![0.0; 2 * m + 1],
            sum: 0.0,
            count: 0,
            seen: 0,
            run: *run,
            moments: BatchedMoments::new(samples),
            unit,
        }
    }

    /// `2 sin⁴(πfτ)/(m² sin²(πfh))` (bounded by the IEEE transfer's maximum 1.0497, at
    /// πfτ = 1.166; the numerator's oscillation averaged where the grid cannot resolve it,
    /// [`sin4_resolved`]).
    fn transfer(&self, f_hz: f64) -> f64 {
        let h = self.run.step_s;
        let m = self.m as f64;
        let s = (PI * f_hz * h).sin();
        if s.abs() < 1e-12 {
            return 0.0;
        }
        (2.0 * sin4_resolved(f_hz, m * h) / (m * m * s * s)).min(TRANSFER_MAX)
    }
}

impl Estimator for AllanEstimator {
    fn name(&self) -> String {
        format!("allan-deviation/tau_{}", time_label(self.tau_s))
    }
    fn signal(&self) -> Signal {
        Signal::IndicatedError
    }
    fn unit(&self) -> (String, f64) {
        (self.unit.0.to_string(), self.unit.1)
    }
    #[inline]
    fn observe(&mut self, x: f64) {
        if self.seen >= self.run.warmup_steps {
            let len = self.ring.len() as u64;
            let m = self.m as u64;
            self.sum += x;
            self.count += 1;
            let n = self.count;
            self.ring[(n % len) as usize] = self.sum;
            if n >= 2 * m {
                let c_m = self.ring[((n - m) % len) as usize];
                let c_2m = self.ring[((n - 2 * m) % len) as usize];
                let d = (self.sum - 2.0 * c_m + c_2m) / self.m as f64;
                self.moments.push(d * d);
            }
        }
        self.seen += 1;
    }
    fn simulated(&self) -> Estimate {
        let avar = 0.5 * self.moments.total().mean();
        let adev = avar.max(0.0).sqrt();
        let se_avar = 0.5 * self.moments.std_error_of_mean();
        (
            adev,
            if adev > 0.0 {
                se_avar / (2.0 * adev)
            } else {
                0.0
            },
        )
    }
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate> {
        let seen = spectra.seen(self.signal())?;
        let avar = seen.integrate(|f| self.transfer(f));
        // d = 2·(Allan increment); its spectrum is 2·transfer·S.
        let v = seen.weighted(|f| 2.0 * self.transfer(f));
        let (_, ww, pp) = fold_to_baseband(seen.f_hz, seen.weight, &v, self.run.step_s);
        let t = self.run.measured_s();
        let var_mean_d2 = ww.iter().zip(&pp).map(|(w, p)| w * p * p).sum::<f64>() / t;
        let se_avar = 0.5 * var_mean_d2.sqrt();
        let adev = avar.max(0.0).sqrt();
        Some((
            adev,
            if adev > 0.0 {
                se_avar / (2.0 * adev)
            } else {
                0.0
            },
        ))
    }
    fn weight(&self, f_hz: f64) -> Option<f64> {
        Some(self.transfer(f_hz))
    }
    fn breakpoints_hz(&self) -> Vec<f64> {
        oscillation_breakpoints(self.m as f64 * self.run.step_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use padsim_random::{StreamSeed, normal_at};

    #[test]
    fn streaming_estimate_equals_the_direct_formula() {
        let run = RunGeometry {
            step_s: 0.1,
            warmup_steps: 5,
            measured_steps: 400,
        };
        let xs: Vec<f64> = (0..405)
            .map(|k| normal_at(StreamSeed::new(9, "allan"), k) + 0.01 * k as f64)
            .collect();
        let mut e = AllanEstimator::new(0.7, &run, ("1", 1.0));
        for &x in &xs {
            e.observe(x);
        }
        let y = &xs[5..];
        let m = 7;
        let mut acc = 0.0;
        let mut n = 0;
        for k in 0..=(y.len() - 2 * m) {
            let a: f64 = y[k..k + m].iter().sum::<f64>() / m as f64;
            let b: f64 = y[k + m..k + 2 * m].iter().sum::<f64>() / m as f64;
            acc += (b - a).powi(2);
            n += 1;
        }
        let want = (0.5 * acc / n as f64).sqrt();
        assert!(
            (e.simulated().0 - want).abs() < 1e-12 * want,
            "{} vs {want}",
            e.simulated().0
        );
    }

    #[test]
    fn transfer_tends_to_the_ieee_form_and_white_noise_gives_n_over_root_tau() {
        let run = RunGeometry {
            step_s: 0.01,
            warmup_steps: 0,
            measured_steps: 1,
        };
        let e = AllanEstimator::new(2.0, &run, ("1", 1.0));
        for f in [0.01, 0.3, 1.7] {
            let x = PI * f * 2.0;
            let ieee = 2.0 * x.sin().powi(4) / (x * x);
            assert!((e.transfer(f) - ieee).abs() < 1e-3 * ieee.max(1e-9) + 1e-12);
        }
        // White noise of one-sided level 2N² (held samples, variance N²/h): the sum over all
        // images of sinc²·transfer is the discrete sum, whose Allan variance is N²/τ exactly.
        let n2 = 3.0;
        // The grid reaches 1e5 Hz: the held samples' sinc² beyond it holds 2/(π²hF) = 2e-4 of
        // the variance.
        let mut breaks = oscillation_breakpoints(2.0);
        breaks.extend((1..2000).map(|k| 50.0 * k as f64));
        let grid = crate::predict::SpectralGrid::new(1e-6, 1e5, &breaks);
        let psd: Vec<f64> = grid
            .f_hz
            .iter()
            .map(|&f| {
                let x = PI * f * 0.01;
                2.0 * n2 * if x == 0.0 { 1.0 } else { (x.sin() / x).powi(2) }
            })
            .collect();
        let seen = crate::predict::SeenSpectrum {
            f_hz: &grid.f_hz,
            weight: &grid.weight,
            psd: &psd,
        };
        let avar = seen.integrate(|f| e.transfer(f));
        assert!((avar / (n2 / 2.0) - 1.0).abs() < 1e-3, "{avar}");
    }
}
