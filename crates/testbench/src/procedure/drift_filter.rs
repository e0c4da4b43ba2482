//! `gyro-drift-filter`: the gyro drift test through a first-order filter (eq. 9, Table I).

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::{Instrument, InstrumentKind};
use crate::predict::RunSpectra;
use crate::procedure::{
    Estimate, Estimator, ProcedureDef, RunGeometry, Signal, check_times, needs_kind, time_label,
};
use crate::stats::BatchedMoments;

/// Parameters of `gyro-drift-filter`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriftFilterParams {
    /// Filter time constants τ (s), each finite and > 0; one metric each
    /// (`gyro-drift-filter/tau_<τ>s`). Default `[10]` (Table I's first column; the note's
    /// columns are 10 s, 30 s, 10 min and 30 min).
    pub time_constants_s: Vec<f64>,
}

impl Default for DriftFilterParams {
    fn default() -> Self {
        DriftFilterParams {
            time_constants_s: vec![10.0],
        }
    }
}

/// Time constants of settling the warm-up must allow (the transient is then `e⁻⁵` ≈ 0.7 %).
const SETTLING_TIME_CONSTANTS: f64 = 5.0;
/// Time constants a measured record must span, at least.
const MIN_RECORD_TIME_CONSTANTS: f64 = 10.0;

impl ProcedureDef for DriftFilterParams {
    fn validate(&self, instrument: &Instrument, _step_s: f64) -> Result<(), TestbenchError> {
        needs_kind(instrument, InstrumentKind::Gyro, "gyro-drift-filter")?;
        check_times("time_constants_s", &self.time_constants_s)
    }
    fn settling_time_s(&self) -> f64 {
        SETTLING_TIME_CONSTANTS * self.time_constants_s.iter().cloned().fold(0.0, f64::max)
    }
    fn min_measured_s(&self) -> f64 {
        MIN_RECORD_TIME_CONSTANTS * self.time_constants_s.iter().cloned().fold(0.0, f64::max)
    }
    fn estimators(&self, run: &RunGeometry, instrument: &Instrument) -> Vec<Box<dyn Estimator>> {
        let unit = instrument.def().report_unit();
        self.time_constants_s
            .iter()
            .map(|&tau| Box::new(DriftFilterEstimator::new(tau, run, unit)) as Box<dyn Estimator>)
            .collect()
    }
}

/// The drift filter `1/(1 + τs)` applied to the sampled indicated error, and the rms of its
/// output about the run mean over the measured part.
///
/// Time domain: the exact discretisation for an input linear between samples (first-order
/// hold), `y[n] = a·y[n−1] + b₀·x[n] + b₁·x[n−1]`, `a = e^{−h/τ}`, `b₀ = 1 − (τ/h)(1 − a)`,
/// `b₁ = (1 − a) − b₀`, from `y = 0` at the start of the run (the warm-up lets it settle).
/// Spectral weight: the same recursion's response at every frequency,
/// `|G(f)|² = |b₀ + b₁z⁻¹|²/|1 − a z⁻¹|²`, `z = e^{j2πfh}` (exact for the samples, images
/// included; `→ 1/(1 + (2πfτ)²)` for `f ≪ 1/h`); the finite run's `1 − sinc²(πfT)`.
#[derive(Clone, Debug)]
pub struct DriftFilterEstimator {
    tau_s: f64,
    a: f64,
    one_minus_a: f64,
    b0: f64,
    b1: f64,
    y: f64,
    x_prev: f64,
    seen: u64,
    run: RunGeometry,
    moments: BatchedMoments,
    unit: (&'static str, f64),
}

impl DriftFilterEstimator {
    /// A filter of time constant `tau_s` on a run of geometry `run`, reported in `unit`.
    pub fn new(tau_s: f64, run: &RunGeometry, unit: (&'static str, f64)) -> Self {
        let x = run.step_s / tau_s;
        let one_minus_a = -(-x).exp_m1();
        // b₀ = 1 − (1 − a)/x = x/2 − x²/6 + x³/24 − …, by its series where it cancels.
        let b0 = if x < 1e-3 {
            x / 2.0 - x * x / 6.0 + x * x * x / 24.0
        } else {
            1.0 - one_minus_a / x
        };
        DriftFilterEstimator {
            tau_s,
            a: 1.0 - one_minus_a,
            one_minus_a,
            b0,
            b1: one_minus_a - b0,
            y: 0.0,
            x_prev: 0.0,
            seen: 0,
            run: *run,
            moments: BatchedMoments::new(run.measured_steps),
            unit,
        }
    }

    /// The filter's current output `y[n]` (SI), after the last [`Estimator::observe`].
    pub fn output(&self) -> f64 {
        self.y
    }

    /// `|G(f)|²`, the recursion's power response at `f_hz`.
    pub fn power_response(&self, f_hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f_hz * self.run.step_s;
        let (c, s) = (w.cos(), w.sin());
        // numerator b₀ + b₁e^{−jw}, denominator 1 − a e^{−jw}
        let (nr, ni) = (self.b0 + self.b1 * c, -self.b1 * s);
        // |1 − a e^{−jw}|² = (1 − a)² + 2a(1 − cos w) = (1 − a)² + 4a sin²(w/2)
        let den = self.one_minus_a.powi(2) + 4.0 * self.a * (0.5 * w).sin().powi(2);
        (nr * nr + ni * ni) / den
    }
}

impl Estimator for DriftFilterEstimator {
    fn name(&self) -> String {
        format!("gyro-drift-filter/tau_{}", time_label(self.tau_s))
    }
    fn signal(&self) -> Signal {
        Signal::IndicatedError
    }
    fn unit(&self) -> (String, f64) {
        (self.unit.0.to_string(), self.unit.1)
    }
    #[inline]
    fn observe(&mut self, x: f64) {
        self.y = self.a * self.y + self.b0 * x + self.b1 * self.x_prev;
        self.x_prev = x;
        if self.seen >= self.run.warmup_steps {
            self.moments.push(self.y);
        }
        self.seen += 1;
    }
    fn simulated(&self) -> Estimate {
        (
            self.moments.total().std_dev(),
            self.moments.std_error_of_std_dev(),
        )
    }
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate> {
        let seen = spectra.seen(self.signal())?;
        Some(seen.rms_about_mean(
            |f| self.power_response(f),
            self.run.measured_s(),
            self.run.step_s,
        ))
    }
    fn weight(&self, f_hz: f64) -> Option<f64> {
        Some(self.power_response(f_hz))
    }
    fn breakpoints_hz(&self) -> Vec<f64> {
        alias_breakpoints(self.tau_s, self.run.step_s)
    }
    fn trace(&self) -> Option<f64> {
        Some(self.y)
    }
    fn trace_what(&self) -> &'static str {
        "the drift-test filter's output (the filtered indicated error)"
    }
}

/// Aliases of the pass band resolved by [`alias_breakpoints`]: the recursion's response repeats
/// every `1/h`, so ground content near each multiple `k/h` (an image of the ground stream's
/// interpolation, or a continuous ground's own content) folds into the pass band through a peak
/// of width `1/(2πτ)`. The ground falls steeply above its stream's Nyquist frequency (the site
/// spectra as `f^−5.33` above 100 Hz, the interpolation's images as `sinc⁸`), so the first
/// aliases hold all of it that matters.
pub const RESOLVED_ALIASES: usize = 8;

/// Quadrature breakpoints that resolve the digital filter's alias peaks at `k/h`,
/// `k = 1 … RESOLVED_ALIASES`: the peak itself and offsets `±w·4^j` from it, `w = 1/(2πτ)` the
/// peak's half width, from `w/4` out to a quarter of the step rate. Without them a grid of 1/20
/// decade panels sees the peak (0.016 Hz wide at τ = 10 s) at one node or none, and the
/// whole-spectrum prediction of the Table I study lost 0.3–0.9 % of its mean square against
/// the script that integrates each peak (`tools/pins/pins.py`).
pub fn alias_breakpoints(tau_s: f64, step_s: f64) -> Vec<f64> {
    let rate_hz = 1.0 / step_s;
    let w_hz = 1.0 / (2.0 * std::f64::consts::PI * tau_s);
    let mut offsets = Vec::new();
    let mut d = 0.25 * w_hz;
    while d < 0.25 * rate_hz {
        offsets.push(d);
        d *= 4.0;
    }
    let mut out = Vec::new();
    for k in 1..=RESOLVED_ALIASES {
        let c = k as f64 * rate_hz;
        out.push(c);
        for &d in &offsets {
            out.push(c - d);
            out.push(c + d);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry(h: f64) -> RunGeometry {
        RunGeometry {
            step_s: h,
            warmup_steps: 0,
            measured_steps: 1000,
        }
    }

    #[test]
    fn power_response_is_the_first_order_filter_below_the_step_rate() {
        for (tau, h) in [(10.0, 0.01), (1800.0, 0.01), (0.5, 0.01)] {
            let e = DriftFilterEstimator::new(tau, &geometry(h), ("1", 1.0));
            assert!((e.power_response(0.0) - 1.0).abs() < 1e-12);
            for f in [1e-4, 1e-2, 0.1, 1.0] {
                let c = 1.0 / (1.0 + (2.0 * std::f64::consts::PI * f * tau).powi(2));
                // FOH: |G|² = |H(j2πf)|²·(1 + O((2πfh)²))
                let tol = (2.0 * std::f64::consts::PI * f * h).powi(2);
                assert!(
                    (e.power_response(f) / c - 1.0).abs() < tol.max(1e-9),
                    "τ {tau}, f {f}: {} vs {c}",
                    e.power_response(f)
                );
            }
        }
    }

    #[test]
    fn recursion_is_exact_for_a_ramp() {
        // x(t) = t (linear between samples: FOH exact): τẏ = t − y, y(0) = 0 →
        // y = t − τ(1 − e^{−t/τ}).
        let (tau, h) = (3.0, 0.1);
        let mut e = DriftFilterEstimator::new(tau, &geometry(h), ("1", 1.0));
        for n in 0..=200 {
            e.observe(n as f64 * h);
        }
        let t = 200.0 * h;
        let want = t - tau * (1.0 - (-t / tau).exp());
        assert!((e.y - want).abs() < 1e-10, "{} vs {want}", e.y);
    }
}
