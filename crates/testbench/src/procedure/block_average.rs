//! `block-average`: means of consecutive blocks of `T` seconds of the indicated error (the
//! note's averaging test, eqs. 10–11 and 44 for a sinusoid, eqs. 72–75 for a spectrum).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::Instrument;
use crate::predict::{RunSpectra, fold_to_baseband, run_variance_std_error_split};
use crate::procedure::{
    Estimate, Estimator, ProcedureDef, RunGeometry, Signal, check_times, oscillation_breakpoints,
    sin2_resolved, time_label, whole_steps,
};
use crate::stats::BatchedMoments;

/// Parameters of `block-average`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BlockAverageParams {
    /// Averaging times T (s), each a whole number of steps; one metric each
    /// (`block-average/T_<T>s`). Default `[5, 50]` (the note's eq. 75 cases).
    pub averaging_times_s: Vec<f64>,
}

impl Default for BlockAverageParams {
    fn default() -> Self {
        BlockAverageParams {
            averaging_times_s: vec![5.0, 50.0],
        }
    }
}

/// Blocks a measured record must hold, at least (so the rms of the block means has a few
/// degrees of freedom per statistics batch).
const MIN_BLOCKS: f64 = 64.0;

impl ProcedureDef for BlockAverageParams {
    fn validate(&self, _instrument: &Instrument, step_s: f64) -> Result<(), TestbenchError> {
        check_times("averaging_times_s", &self.averaging_times_s)?;
        for (i, &t) in self.averaging_times_s.iter().enumerate() {
            if step_s.is_finite() && step_s > 0.0 && whole_steps(t, step_s).is_none() {
                return Err(TestbenchError::InvalidParameter {
                    param: format!("params.averaging_times_s[{i}]"),
                    reason: format!(
                        "{t} s is not a whole number of steps of run.step_s = {step_s} s"
                    ),
                });
            }
        }
        Ok(())
    }
    fn min_measured_s(&self) -> f64 {
        MIN_BLOCKS * self.averaging_times_s.iter().cloned().fold(0.0, f64::max)
    }
    fn estimators(&self, run: &RunGeometry, instrument: &Instrument) -> Vec<Box<dyn Estimator>> {
        let unit = instrument.def().report_unit();
        self.averaging_times_s
            .iter()
            .map(|&t| Box::new(BlockAverageEstimator::new(t, run, unit)) as Box<dyn Estimator>)
            .collect()
    }
}

/// Means of consecutive blocks of `M = T/h` samples over the measured part, and the rms of those
/// means about their mean (`K` blocks, `1/(K − 1)` normalisation; a trailing partial block is
/// dropped).
///
/// Spectral weight of one block mean: `|G_M(f)|² = sin²(πfMh)/(M² sin²(πfh))` (the discrete
/// average of the samples, `→ sinc²(πfT)`); the spread about the mean of `K` of them keeps
/// `1 − D_K(f)`, `D_K = sin²(πfKT)/(K² sin²(πfT))`, and `E[s²] = K/(K−1)·∫S|G_M|²(1 − D_K)df`.
/// Standard error: the block means' spectrum folded to `1/(2T)` ([`fold_to_baseband`]).
#[derive(Clone, Debug)]
pub struct BlockAverageEstimator {
    t_s: f64,
    m: u64,
    k: u64,
    sum: f64,
    in_block: u64,
    seen: u64,
    run: RunGeometry,
    moments: BatchedMoments,
    unit: (&'static str, f64),
}

impl BlockAverageEstimator {
    /// Blocks of `t_s` (a whole number of steps of `run.step_s`; rounded otherwise).
    pub fn new(t_s: f64, run: &RunGeometry, unit: (&'static str, f64)) -> Self {
        let m = (t_s / run.step_s).round().max(1.0) as u64;
        let k = run.measured_steps / m;
        BlockAverageEstimator {
            t_s,
            m,
            k,
            sum: 0.0,
            in_block: 0,
            seen: 0,
            run: *run,
            moments: BatchedMoments::new(k),
            unit,
        }
    }

    /// `sin²(πfN·d)/(N² sin²(πf·d))`: the power response of a mean of `N` samples `d` apart
    /// (at most 1; the numerator's oscillation averaged where the grid cannot resolve it,
    /// [`sin2_resolved`]).
    fn dirichlet(f_hz: f64, n: u64, d: f64) -> f64 {
        let s = (PI * f_hz * d).sin();
        let nf = n as f64;
        if s.abs() < 1e-12 {
            return 1.0;
        }
        (sin2_resolved(f_hz, nf * d) / (nf * nf * s * s)).min(1.0)
    }

    fn block_weight(&self, f_hz: f64) -> f64 {
        Self::dirichlet(f_hz, self.m, self.run.step_s)
    }
}

impl Estimator for BlockAverageEstimator {
    fn name(&self) -> String {
        format!("block-average/T_{}", time_label(self.t_s))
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
            self.sum += x;
            self.in_block += 1;
            if self.in_block == self.m {
                if self.moments.total().count() < self.k {
                    self.moments.push(self.sum / self.m as f64);
                }
                self.sum = 0.0;
                self.in_block = 0;
            }
        }
        self.seen += 1;
    }
    fn simulated(&self) -> Estimate {
        let n = self.moments.total().count() as f64;
        let c = if n > 1.0 {
            (n / (n - 1.0)).sqrt()
        } else {
            f64::NAN
        };
        (
            self.moments.total().std_dev() * c,
            self.moments.std_error_of_std_dev() * c,
        )
    }
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate> {
        let seen = spectra.seen(self.signal())?;
        let k = self.k.max(2);
        let t = self.m as f64 * self.run.step_s;
        let kf = k as f64;
        let var = kf / (kf - 1.0)
            * seen.integrate(|f| self.block_weight(f) * (1.0 - Self::dirichlet(f, k, t)));
        let v = seen.weighted(|f| self.block_weight(f));
        let (ff, ww, pp) = fold_to_baseband(seen.f_hz, seen.weight, &v, t);
        let var_se = kf / (kf - 1.0) * run_variance_std_error_split(&ff, &ww, &pp, kf * t);
        let rms = var.max(0.0).sqrt();
        Some((rms, if rms > 0.0 { var_se / (2.0 * rms) } else { 0.0 }))
    }
    fn weight(&self, f_hz: f64) -> Option<f64> {
        Some(self.block_weight(f_hz))
    }
    fn breakpoints_hz(&self) -> Vec<f64> {
        oscillation_breakpoints(self.m as f64 * self.run.step_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_means_of_a_ramp_and_their_count() {
        let run = RunGeometry {
            step_s: 0.5,
            warmup_steps: 3,
            measured_steps: 25,
        };
        let mut e = BlockAverageEstimator::new(2.0, &run, ("1", 1.0));
        assert_eq!((e.m, e.k), (4, 6));
        for n in 0..28 {
            e.observe(n as f64);
        }
        // blocks of samples 3..7, 7..11, …: means 4.5, 8.5, …, 24.5 (six of them, the partial
        // block dropped): spread with 1/(K−1) of an arithmetic sequence of step 4.
        let means: Vec<f64> = (0..6).map(|k| 4.5 + 4.0 * k as f64).collect();
        let mu = means.iter().sum::<f64>() / 6.0;
        let s2 = means.iter().map(|m| (m - mu).powi(2)).sum::<f64>() / 5.0;
        assert!((e.simulated().0 - s2.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn block_weight_tends_to_sinc_squared() {
        let run = RunGeometry {
            step_s: 0.01,
            warmup_steps: 0,
            measured_steps: 100_000,
        };
        let e = BlockAverageEstimator::new(5.0, &run, ("1", 1.0));
        for f in [0.01, 0.13, 1.0, 7.0, 19.9] {
            let x = PI * f * 5.0;
            let sinc2 = (x.sin() / x).powi(2);
            let w = e.block_weight(f);
            // the discrete mean differs from the continuous one by O((πfh)²)
            let tol = (PI * f * 0.01).powi(2) + 1e-9;
            assert!((w / sinc2 - 1.0).abs() < tol, "f {f}: {w} vs {sinc2}");
        }
    }
}
