//! padsim-testbench: the instrument under test on a platform, the test procedures that reduce
//! its output, streaming metrics, and the frequency-domain prediction of the same diagram.
//!
//! Main types and functions:
//! - [`RunSpec`] — the scenario schema: `[run]` ([`RunSettings`]), `[site]` ([`SiteSpec`]),
//!   `[platform]` (a `padsim_platforms::Design`), `[[compare]]`, `[instrument]`
//!   ([`Instrument`]), `[[procedure]]` ([`Procedure`]), `[log]` ([`LogSpec`]): plain serde
//!   structs with documented defaults; unknown keys are errors. [`RunSpec::validate`] checks
//!   every value, [`check_before_run`] what needs the diagram (step stability and accuracy).
//! - [`instrument`]: the instruments under test (one registry, [`Instrument`]; a gyro and an
//!   accelerometer, each mounted at an input-axis azimuth and elevation, exporting its indicated
//!   error).
//! - [`procedure`]: the test procedures (one registry, [`Procedure`]); each metric is an
//!   [`Estimator`] with its streaming reduction and its spectral weighting, so `predicted` is
//!   the same estimator on the same run.
//! - [`run`]`(&RunSpec) -> Result<`[`RunReport`]`, `[`TestbenchError`]`>`: builds the design's
//!   diagram (`padsim_platforms`), mounts the instrument on its top stage, runs it on the site's
//!   synthesised ground with every disturbance's seeded stream, feeds every estimator, and puts
//!   every [`Metric`] (`simulated`, `std_error`, `predicted`) beside the frequency-domain
//!   prediction ([`predict()`], [`DesignPrediction`]) of the same diagram, linearised with its
//!   ground and disturbances as exported inputs.
//! - [`budget()`] ([`Budget`]): each source's share of each metric, per Table I band and in
//!   total, from the frequency domain; `run.sources` runs the time-domain side.
//!   [`budget_with_spectra`] adds each share's spectrum ([`BudgetSpectra`]).
//! - Run logs: [`run_logged`] feeds a [`RunLog`] sink every channel of the run's
//!   [`LogLayout`] ([`runlog`]: topics named by stage and port, fields with units, frames) at
//!   its rate, and the run's events; the MCAP encoding is `padsim-log`'s.
//! - For figures and other consumers: [`run_observed`] hands a [`SignalObserver`] the signals
//!   it names after every measured step (the report unchanged); [`ground_response`] is the
//!   linearised diagram's response from a ground channel to a signal; [`predicted_bands`] the
//!   Table I bands a run would report, without the run.
//! - [`predict`](mod@predict): error spectra of a linear diagram driven by independent sources,
//!   what a finite, sampled run can show of them, and the standard error of a run's rms;
//!   [`linear_view`] (the linearised diagram as the prediction sees it) and
//!   [`ground_full_spectra`] (every metric over the site models' whole spectrum, no run).
//! - [`paper`]: the note's quantitative results reproduced, one [`paper::PaperRow`] per printed
//!   value (`padsim paper`, docs/paper.md).
//!
//! ```
//! use padsim_testbench::{RunSpec, run};
//! use padsim_platforms::Design;
//!
//! // Twenty minutes on the bare floor of the reference site (a short run: large std_error).
//! let mut spec = RunSpec { platform: Design::named("bare-floor")?, ..Default::default() };
//! spec.run.duration_s = 1200.0;
//! spec.run.warmup_s = 100.0;
//! spec.run.ground_rate_hz = 50.0;
//! spec.run.step_s = 0.01;
//! let report = run(&spec)?;
//! let m = report.metric("gyro-drift-filter/tau_10s").unwrap();
//! assert_eq!(m.unit, "millideg/hr");
//! assert!(m.simulated > 0.0 && m.std_error > 0.0 && m.predicted.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod budget;
pub mod instrument;
pub mod paper;
pub mod predict;
pub mod procedure;
pub mod report;
mod run;
pub mod runlog;
pub mod spec;
pub mod stats;

pub use budget::{Budget, BudgetSpectra, MetricBudget, Share, budget, budget_with_spectra};
pub use instrument::{
    AccelUnderTest, CaseAxes, GyroUnderTest, INDICATED_ERROR_OUTPUT, INSTRUMENT_INPUT_OUTPUT,
    Instrument, InstrumentDef, MILLIDEG_PER_HR_RAD_S, quiet_gyro,
};
pub use procedure::{Estimator, Procedure, ProcedureDef, RunGeometry, Signal};
pub use report::{BandRow, BandTable, Metric, Prediction, RunMetadata, RunReport, git_revision};
pub use run::{
    DesignPrediction, FullSpectrum, LinearView, PROGRESS_INTERVAL_STEPS, Prepared, SignalObserver,
    Source, WARMUP_TIME_CONSTANTS, band_table, build_diagram, check_before_run,
    ground_full_spectra, ground_response, is_linear, linear_view, predict, predicted_bands,
    prepare, required_warmup_s, run, run_logged, run_observed, run_stoppable, run_with_progress,
};
pub use runlog::{
    EventLevel, LogChannel, LogField, LogFrame, LogKind, LogLayout, RunLog, log_diagram, log_layout,
};
pub use spec::{
    ChannelOverride, ChannelOverrides, IntegratorName, LogChannelSpec, LogSpec, MCAP_MAX_SPAN_NS,
    RunSettings, RunSpec, SiteSpec,
};
pub use stats::{BatchedMoments, RunningMoments};

use thiserror::Error;

/// Errors of the testbench; each names the parameter, key or block concerned.
///
/// A message includes its cause's message, so the cause is not also offered as
/// `Error::source` (a chain printer such as `anyhow`'s `{:#}` would repeat it).
#[derive(Debug, Error)]
pub enum TestbenchError {
    /// A spec value out of its domain (the key path is named).
    #[error("`{param}` {reason}")]
    InvalidParameter {
        /// Dotted key path, e.g. `settings.step_s`.
        param: String,
        /// What was expected and what was given.
        reason: String,
    },
    /// The design rejected its parameters.
    #[error(transparent)]
    Platform(#[from] padsim_platforms::PlatformError),
    /// The instrument's sensor rejected its parameters.
    #[error("{what}: {error}")]
    Sensor {
        /// Which sensor, as a key path.
        what: &'static str,
        /// The sensor's error.
        error: padsim_sensors::SensorError,
    },
    /// Building, simulating or analysing the diagram failed.
    #[error(transparent)]
    Dynamics(#[from] padsim_dynamics::DynamicsError),
    /// The site or its ground synthesis.
    #[error("site: {0}")]
    Ground(padsim_ground::GroundError),
    /// The run was stopped before its end (a signal, or its log could not be written).
    #[error("stopped at t = {t_s} s (step {step}) before the end of the run")]
    Interrupted {
        /// Steps done.
        step: u64,
        /// Simulated time reached (s).
        t_s: f64,
    },
}

impl From<padsim_ground::GroundError> for TestbenchError {
    fn from(e: padsim_ground::GroundError) -> Self {
        TestbenchError::Ground(e)
    }
}
