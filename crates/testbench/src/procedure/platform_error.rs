//! `platform-error`: the platform error angle δ (platform normal to the true vertical) about
//! north and east, rms over the measured part — what the platform itself achieves.

use padsim_platforms::frame::ARCSEC_RAD;
use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::Instrument;
use crate::predict::RunSpectra;
use crate::procedure::{Estimate, Estimator, ProcedureDef, RunGeometry, Signal};
use crate::stats::BatchedMoments;

/// Parameters of `platform-error`: none.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformErrorParams {}

impl ProcedureDef for PlatformErrorParams {
    fn validate(&self, _instrument: &Instrument, _step_s: f64) -> Result<(), TestbenchError> {
        Ok(())
    }
    fn estimators(&self, run: &RunGeometry, _instrument: &Instrument) -> Vec<Box<dyn Estimator>> {
        [Signal::DeltaX, Signal::DeltaY]
            .into_iter()
            .map(|s| Box::new(RmsEstimator::new(s, run)) as Box<dyn Estimator>)
            .collect()
    }
}

/// The rms about the run mean of one axis of δ over the measured samples (arcsec).
/// Spectral weight 1; the finite run's `1 − sinc²(πfT)`.
#[derive(Clone, Debug)]
pub struct RmsEstimator {
    signal: Signal,
    seen: u64,
    run: RunGeometry,
    moments: BatchedMoments,
}

impl RmsEstimator {
    /// For `signal` (δx or δy) on a run of geometry `run`.
    pub fn new(signal: Signal, run: &RunGeometry) -> Self {
        RmsEstimator {
            signal,
            seen: 0,
            run: *run,
            moments: BatchedMoments::new(run.measured_steps),
        }
    }
}

impl Estimator for RmsEstimator {
    fn name(&self) -> String {
        format!("platform-error/{}", self.signal.name())
    }
    fn signal(&self) -> Signal {
        self.signal
    }
    fn unit(&self) -> (String, f64) {
        ("arcsec".to_string(), ARCSEC_RAD)
    }
    #[inline]
    fn observe(&mut self, x: f64) {
        if self.seen >= self.run.warmup_steps {
            self.moments.push(x);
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
        Some(seen.rms_about_mean(|_| 1.0, self.run.measured_s(), self.run.step_s))
    }
    fn weight(&self, _f_hz: f64) -> Option<f64> {
        Some(1.0)
    }
}
