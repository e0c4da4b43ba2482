//! `accel-threshold`: the accelerometer threshold test (eqs. 45–49). The accelerometer reads a
//! test input `b₀` (`instrument.params.applied_input_ug`) while the platform's vibration `b₁`
//! acts on it; with a threshold `a₀` (Figure 18's dead zone) the mean reading is not `b₀`: it is
//! the dead zone's average over the vibration. The note works it for a sinusoid
//! (eqs. 46–49: 0.31831, 0.10900, 0, 1.0000 × c₁a₀ for b₁ = a₀); for the Gaussian vibration of
//! a site it is, with `u ~ N(μ, σ²)` the input the threshold acts on,
//!
//! ```text
//! E[F(u)] = c₁ [ (μ − a₀)Φ((μ − a₀)/σ) + σφ((μ − a₀)/σ) − (−μ − a₀)Φ((−μ − a₀)/σ) − σφ((μ + a₀)/σ) ]
//! ```
//!
//! (`F(u) = c₁(u − a₀ sgn u)` outside the dead zone, 0 inside; the full-scale clip is never
//! reached by ground motion). `σ²` is the variance of the accelerometer's input as the run sees
//! it (the linear analysis of `instrument_input`, plus the variance of the sensor's own noise
//! terms that act before the threshold); `μ` gravity's component along the input axis plus the
//! test input plus the bias. The reading is the indicated acceleration minus gravity's
//! component.

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::{Instrument, InstrumentKind};
use crate::predict::RunSpectra;
use crate::procedure::{Estimate, Estimator, ProcedureDef, RunGeometry, Signal, needs_kind};
use crate::stats::{BatchedMoments, erfc};

/// Parameters of `accel-threshold`: none (the test input is the instrument's
/// `applied_input_ug`, the threshold its `sensor.threshold_ug`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThresholdParams {}

/// The dead-zone model of an accelerometer, for [`dead_zone_mean`]: what an instrument
/// provides ([`crate::instrument::InstrumentDef::threshold_model`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThresholdModel {
    /// Linear-range gain `c₁`.
    pub gain: f64,
    /// Threshold `a₀` (m/s²).
    pub threshold_m_s2: f64,
    /// Gravity's component along the input axis at the nominal orientation (m/s²).
    pub gravity_m_s2: f64,
    /// The applied test input `b₀` (m/s²).
    pub applied_m_s2: f64,
    /// The instrument's constant bias (m/s²), acting before the threshold.
    pub bias_m_s2: f64,
    /// Variance of the sensor's own noise terms acting before the threshold (m²/s⁴), at the
    /// run's step.
    pub noise_variance: f64,
}

/// `E[F(u)]` for `u ~ N(μ, σ²)` with the dead zone of gain `c₁` and threshold `a₀` (the module
/// formula); `σ = 0` gives `F(μ)`.
pub fn dead_zone_mean(c1: f64, a0: f64, mu: f64, sigma: f64) -> f64 {
    if sigma <= 0.0 {
        return if mu.abs() <= a0 {
            0.0
        } else {
            c1 * (mu - a0.copysign(mu))
        };
    }
    let phi = |z: f64| (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let zp = (mu - a0) / sigma;
    let zm = (-mu - a0) / sigma;
    let upper = (mu - a0) * normal_cdf(zp) + sigma * phi(zp);
    let lower = (-mu - a0) * normal_cdf(zm) + sigma * phi(zm);
    c1 * (upper - lower)
}

impl ProcedureDef for ThresholdParams {
    fn validate(&self, instrument: &Instrument, _step_s: f64) -> Result<(), TestbenchError> {
        needs_kind(instrument, InstrumentKind::Accelerometer, "accel-threshold")
    }
    fn estimators(&self, run: &RunGeometry, instrument: &Instrument) -> Vec<Box<dyn Estimator>> {
        let model = instrument
            .def()
            .threshold_model(run.step_s)
            .expect("validated: an accelerometer");
        vec![
            Box::new(MeanReadingEstimator::new(
                run,
                instrument.def().report_unit(),
                model,
            )),
            Box::new(InputRmsEstimator::new(run, instrument.def().report_unit())),
        ]
    }
}

/// The mean reading over the measured part: the indicated error's mean plus the applied input
/// (what the test reports for `b₀`), against [`dead_zone_mean`].
#[derive(Clone, Debug)]
pub struct MeanReadingEstimator {
    seen: u64,
    run: RunGeometry,
    moments: BatchedMoments,
    unit: (&'static str, f64),
    model: ThresholdModel,
}

impl MeanReadingEstimator {
    fn new(run: &RunGeometry, unit: (&'static str, f64), model: ThresholdModel) -> Self {
        MeanReadingEstimator {
            seen: 0,
            run: *run,
            moments: BatchedMoments::new(run.measured_steps),
            unit,
            model,
        }
    }
}

impl Estimator for MeanReadingEstimator {
    fn name(&self) -> String {
        "accel-threshold/mean_reading".into()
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
            self.moments.push(x);
        }
        self.seen += 1;
    }
    fn simulated(&self) -> Estimate {
        // indicated error = indicated − (gravity + applied): reading = indicated − gravity.
        (
            self.moments.total().mean() + self.model.applied_m_s2,
            self.moments.std_error_of_mean(),
        )
    }
    /// The dead-zone average [`predict_mean_reading`] for the variance of the input the run
    /// sees (its linear part: the input is taken before the instrument, so the diagram up to it
    /// is linear even when the instrument has a threshold).
    ///
    /// The standard error: the run's own batch estimate (the instrument's noise, the dead
    /// zone's) together with what its batches cannot see — the input's content below their
    /// rate, the mean of a record of `T` seconds moving as `∫ S_in sinc²(πfT) df` through the
    /// dead zone's slope `∂E[F]/∂μ` ([`mean_reading_slope`]). A platform whose tilt wanders
    /// slowly (a control gyro's bias instability) offsets a half-hour mean by more than the
    /// batches' scatter shows: on `gyro-accel-servo` 0.93 µg against a batch estimate of
    /// 0.08 µg. The two parts are added in quadrature; the input's content above the batches'
    /// rate is in both, so the figure errs high by at most √2.
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate> {
        let input = spectra.seen(Signal::InstrumentInput)?;
        let var = input.integrate(|_| 1.0);
        let t = self.run.measured_s();
        let mean_var = input.integrate(|f| crate::predict::sinc2(std::f64::consts::PI * f * t));
        let slope = mean_reading_slope(&self.model, var);
        let (_, batch_se) = self.simulated();
        let se = (batch_se * batch_se + slope * slope * mean_var).sqrt();
        Some((predict_mean_reading(&self.model, var), se))
    }
    fn needs_linear(&self) -> bool {
        false
    }
    fn weight(&self, _f_hz: f64) -> Option<f64> {
        None
    }
}

/// The predicted mean reading of `model` for an input of variance `input_variance` (from the
/// run's seen spectrum of `instrument_input`): `E[F(u)] − g_IA` with
/// `u ~ N(g_IA + b₀ + bias, σ²)`.
pub fn predict_mean_reading(model: &ThresholdModel, input_variance: f64) -> f64 {
    let (mu, sigma) = model.input_mean_and_sigma(input_variance);
    dead_zone_mean(model.gain, model.threshold_m_s2, mu, sigma) - model.gravity_m_s2
}

/// `Φ(z)`, the standard normal distribution function.
fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

impl ThresholdModel {
    /// `(μ, σ)` of the input `u` the threshold acts on, for an input of variance
    /// `input_variance` from the run's spectrum: gravity's component plus the test input plus
    /// the bias, and the input's and the sensor's own noise together.
    fn input_mean_and_sigma(&self, input_variance: f64) -> (f64, f64) {
        let sigma = (input_variance + self.noise_variance).max(0.0).sqrt();
        (
            self.gravity_m_s2 + self.applied_m_s2 + self.bias_m_s2,
            sigma,
        )
    }
}

/// `∂E[F(u)]/∂μ = c₁[Φ((μ − a₀)/σ) + Φ((−μ − a₀)/σ)]`, the probability of being outside the
/// dead zone times the gain: how a slow offset of the input moves the mean reading (the
/// quantities of [`predict_mean_reading`]).
pub fn mean_reading_slope(model: &ThresholdModel, input_variance: f64) -> f64 {
    let (mu, sigma) = model.input_mean_and_sigma(input_variance);
    let a0 = model.threshold_m_s2;
    if sigma <= 0.0 {
        return if mu.abs() > a0 { model.gain } else { 0.0 };
    }
    model.gain * (normal_cdf((mu - a0) / sigma) + normal_cdf((-mu - a0) / sigma))
}

/// The rms of the accelerometer's input about its mean (`b₁`, what masks the threshold).
#[derive(Clone, Debug)]
pub struct InputRmsEstimator {
    inner: crate::procedure::platform_error::RmsEstimator,
    unit: (&'static str, f64),
}

impl InputRmsEstimator {
    fn new(run: &RunGeometry, unit: (&'static str, f64)) -> Self {
        InputRmsEstimator {
            inner: crate::procedure::platform_error::RmsEstimator::new(
                Signal::InstrumentInput,
                run,
            ),
            unit,
        }
    }
}

impl Estimator for InputRmsEstimator {
    fn name(&self) -> String {
        "accel-threshold/input_rms".into()
    }
    fn signal(&self) -> Signal {
        Signal::InstrumentInput
    }
    fn unit(&self) -> (String, f64) {
        (self.unit.0.to_string(), self.unit.1)
    }
    fn observe(&mut self, x: f64) {
        self.inner.observe(x);
    }
    fn simulated(&self) -> Estimate {
        self.inner.simulated()
    }
    fn needs_linear(&self) -> bool {
        // the input is taken before the instrument: linear whatever its threshold
        false
    }
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate> {
        self.inner.predict(spectra)
    }
    fn weight(&self, f_hz: f64) -> Option<f64> {
        self.inner.weight(f_hz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_is_the_derivative_of_the_dead_zone_mean() {
        let model = ThresholdModel {
            gain: 1.1,
            threshold_m_s2: 1.0,
            gravity_m_s2: 0.2,
            applied_m_s2: 0.3,
            bias_m_s2: 0.0,
            noise_variance: 0.0,
        };
        let var = 0.49;
        let h = 1e-6;
        let at = |d: f64| {
            predict_mean_reading(
                &ThresholdModel {
                    applied_m_s2: model.applied_m_s2 + d,
                    ..model
                },
                var,
            )
        };
        let numeric = (at(h) - at(-h)) / (2.0 * h);
        let slope = mean_reading_slope(&model, var);
        // `erfc`'s fit is good to 1.2e-7 relative, in both the slope's Φ and the mean's.
        assert!((slope / numeric - 1.0).abs() < 1e-6, "{slope} vs {numeric}");
    }

    #[test]
    fn gaussian_dead_zone_mean_limits() {
        let (c1, a0) = (1.0, 1.0);
        // σ → 0: the dead zone itself.
        assert_eq!(dead_zone_mean(c1, a0, 0.5, 0.0), 0.0);
        assert!((dead_zone_mean(c1, a0, 2.0, 1e-9) - 1.0).abs() < 1e-9);
        // odd in μ, zero at μ = 0
        assert!(dead_zone_mean(c1, a0, 0.0, 0.7).abs() < 1e-12);
        let (p, m) = (
            dead_zone_mean(c1, a0, 0.3, 0.7),
            dead_zone_mean(c1, a0, -0.3, 0.7),
        );
        assert!((p + m).abs() < 1e-12);
        // σ ≫ a0: the dead zone is smeared out: E → c1·μ·(1 − a0·√(2/π)/σ … ) → c1 μ.
        let big = dead_zone_mean(c1, a0, 0.5, 1e3);
        assert!((big - 0.5).abs() < 2e-3, "{big}");
        // Against a direct quadrature of E[F(μ + σZ)].
        let (mu, sigma) = (0.8, 0.6);
        let n = 200_000;
        let mut acc = 0.0;
        for k in 0..n {
            let z = -10.0 + 20.0 * (k as f64 + 0.5) / n as f64;
            let u: f64 = mu + sigma * z;
            let f = if u.abs() <= a0 {
                0.0
            } else {
                u - a0.copysign(u)
            };
            acc += f * (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt() * 20.0 / n as f64;
        }
        let got = dead_zone_mean(c1, a0, mu, sigma);
        assert!((got - acc).abs() < 1e-6, "{got} vs {acc}");
    }
}
