//! Test procedures, one file each, and their one registry ([`Procedure`]).
//!
//! A procedure (a parameter struct implementing [`ProcedureDef`]) reduces signals of one run
//! into metrics, several procedures on the same run. Each metric is one [`Estimator`]: an
//! object that provides both its streaming time-domain reduction ([`Estimator::observe`], fed
//! every step's sample of its [`Signal`], no allocation) and its spectral weighting
//! ([`Estimator::predict`], from the spectrum the run sees of that signal), so `predicted` is
//! always the same estimator on the same run:
//!
//! - `gyro-drift-filter` ([`drift_filter`]): the indicated error through `1/(1 + τs)` (eq. 9),
//!   a list of τ; metric: rms about the run mean.
//! - `block-average` ([`block_average`]): means of consecutive blocks of `T` (eqs. 10–11, 44),
//!   a list of T; metric: rms of the block means about their mean.
//! - `allan-deviation` ([`allan`]): overlapping Allan deviation of the indicated error at listed
//!   τ (IEEE Std 952).
//! - `platform-error` ([`platform_error`]): δ rms per axis.
//! - `accel-threshold` ([`threshold`]): the accelerometer threshold test (eqs. 45–49): the mean
//!   reading with its test input applied, against the dead-zone average for the vibration the
//!   instrument sees.
//!
//! Adding one is a new file plus one registry row.

pub mod allan;
pub mod block_average;
pub mod drift_filter;
pub mod platform_error;
pub mod threshold;

use padsim_platforms::ATTITUDE_OUTPUT;

use crate::TestbenchError;
use crate::instrument::{INDICATED_ERROR_OUTPUT, INSTRUMENT_INPUT_OUTPUT, Instrument};
use crate::predict::RunSpectra;

pub use allan::AllanParams;
pub use block_average::BlockAverageParams;
pub use drift_filter::DriftFilterParams;
pub use platform_error::PlatformErrorParams;
pub use threshold::ThresholdParams;

/// A signal of the run that estimators reduce.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// The instrument's indicated error (SI).
    IndicatedError,
    /// The platform error angle about north, δx (rad).
    DeltaX,
    /// The platform error angle about east, δy (rad).
    DeltaY,
    /// The accelerometer's input before the instrument (m/s²).
    InstrumentInput,
}

impl Signal {
    /// Every signal, in a fixed order.
    pub const ALL: [Signal; 4] = [
        Signal::IndicatedError,
        Signal::DeltaX,
        Signal::DeltaY,
        Signal::InstrumentInput,
    ];

    /// The exported output and element that carry the signal.
    pub fn output(self) -> (&'static str, usize) {
        match self {
            Signal::IndicatedError => (INDICATED_ERROR_OUTPUT, 0),
            Signal::DeltaX => (ATTITUDE_OUTPUT, 0),
            Signal::DeltaY => (ATTITUDE_OUTPUT, 1),
            Signal::InstrumentInput => (INSTRUMENT_INPUT_OUTPUT, 0),
        }
    }

    /// Short name (used in metric names).
    pub fn name(self) -> &'static str {
        match self {
            Signal::IndicatedError => "indicated_error",
            Signal::DeltaX => "delta_x",
            Signal::DeltaY => "delta_y",
            Signal::InstrumentInput => "instrument_input",
        }
    }

    /// Index in [`Signal::ALL`].
    pub fn index(self) -> usize {
        Signal::ALL.iter().position(|&s| s == self).expect("listed")
    }
}

/// The run's sampling, as the estimators see it: a sample of every signal at the end of each
/// step, `warmup_steps` unobserved ones first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunGeometry {
    /// Integrator step `h` (s).
    pub step_s: f64,
    /// Steps of warm-up (their samples only settle the estimators' filters).
    pub warmup_steps: u64,
    /// Steps measured after the warm-up.
    pub measured_steps: u64,
}

impl RunGeometry {
    /// Measured time (s).
    pub fn measured_s(&self) -> f64 {
        self.measured_steps as f64 * self.step_s
    }
}

/// What an estimator reports: `(value, std_error)` in SI.
pub type Estimate = (f64, f64);

/// One metric of a procedure: its streaming reduction and its spectral weighting.
pub trait Estimator: Send {
    /// Stable metric name, `procedure/quantity` (e.g. `gyro-drift-filter/tau_10s`).
    fn name(&self) -> String;
    /// The signal it reduces.
    fn signal(&self) -> Signal;
    /// The reported unit and SI units per reported unit.
    fn unit(&self) -> (String, f64);
    /// Feed the sample `x` (SI) at the end of the next step (every step of the run, warm-up
    /// included). Never allocates.
    fn observe(&mut self, x: f64);
    /// The simulated value and its standard error from the run itself (batch means) (SI).
    fn simulated(&self) -> Estimate;
    /// The value this estimator has in expectation on this run, and the standard error of its
    /// simulated value (NaN: use the run's own), from the spectra the run sees (SI); `None`
    /// where there is no prediction.
    fn predict(&self, spectra: &RunSpectra) -> Option<Estimate>;
    /// Whether [`Estimator::predict`] holds only for a linear diagram (true for every estimator
    /// weighting a spectrum; false for one built for a nonlinearity, like the threshold test's
    /// dead-zone average).
    fn needs_linear(&self) -> bool {
        true
    }
    /// Whether the metric's square is additive over independent sources (an rms, an Allan
    /// deviation: a noise budget splits it; not a mean reading).
    fn additive(&self) -> bool {
        true
    }
    /// What a run log shows of the estimator after each step (SI), `None` while it has
    /// nothing to show: by default the metric so far (its value over the measured steps up to
    /// this one, once it is finite); a filter shows its output.
    fn trace(&self) -> Option<f64> {
        let (v, _) = self.simulated();
        v.is_finite().then_some(v)
    }
    /// What [`Estimator::trace`] is, for a log channel's description.
    fn trace_what(&self) -> &'static str {
        "the metric so far (over the measured steps up to this one)"
    }
    /// The estimator's spectral weight `w(f)` on its signal, without the finite-run part, for
    /// full-spectrum predictions and band tables: the metric's mean square over an infinitely
    /// long run is `∫ S(f) w(f) df`. `None` where there is none.
    fn weight(&self, f_hz: f64) -> Option<f64>;
    /// Frequencies (Hz) the prediction's quadrature grid should break at to resolve the
    /// weight's oscillations ([`oscillation_breakpoints`]); none by default.
    fn breakpoints_hz(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// Above `f·T` = this, an oscillating factor `sin²(πfT)` (or `sin⁴`) of a weight is replaced by
/// its average over a period (1/2, resp. 3/8): the prediction's grid resolves the oscillation
/// below ([`oscillation_breakpoints`]), and above it the other factors (the signal's spectrum,
/// `1/sin²(πfh)`) change little over one period, so the average is the integral's value to a
/// relative `O(1/(fT)²)`.
pub const AVERAGE_ABOVE: f64 = 100.0;

/// `sin²(πfT)`, or its period average `1/2` above [`AVERAGE_ABOVE`].
#[inline]
pub(crate) fn sin2_resolved(f_hz: f64, t_s: f64) -> f64 {
    if f_hz * t_s > AVERAGE_ABOVE {
        0.5
    } else {
        (std::f64::consts::PI * f_hz * t_s).sin().powi(2)
    }
}

/// `sin⁴(πfT)`, or its period average `3/8` above [`AVERAGE_ABOVE`].
#[inline]
pub(crate) fn sin4_resolved(f_hz: f64, t_s: f64) -> f64 {
    if f_hz * t_s > AVERAGE_ABOVE {
        0.375
    } else {
        (std::f64::consts::PI * f_hz * t_s).sin().powi(4)
    }
}

/// Breakpoints every half period `1/(2T)` up to [`AVERAGE_ABOVE`]`/T`: the panels of the
/// prediction's grid then each hold half an oscillation of `sin²(πfT)` at most.
pub fn oscillation_breakpoints(t_s: f64) -> Vec<f64> {
    let n = (2.0 * AVERAGE_ABOVE) as usize;
    (1..=n).map(|k| k as f64 * 0.5 / t_s).collect()
}

/// A procedure, as its parameter struct.
pub trait ProcedureDef: std::fmt::Debug + Send + Sync {
    /// Check the parameters against the instrument, naming the first bad one (`params.…`).
    fn validate(&self, instrument: &Instrument, step_s: f64) -> Result<(), TestbenchError>;
    /// The warm-up the procedure's filters need to settle (s).
    fn settling_time_s(&self) -> f64 {
        0.0
    }
    /// The shortest measured time (after the warm-up) the procedure can reduce (s).
    fn min_measured_s(&self) -> f64 {
        0.0
    }
    /// The metrics' estimators for a run of geometry `run` with instrument `instrument`.
    fn estimators(&self, run: &RunGeometry, instrument: &Instrument) -> Vec<Box<dyn Estimator>>;
}

padsim_platforms::registry! {
    /// A test procedure, named, with its parameters (`[[procedure]]`, `name` then `params`).
    pub enum Procedure: ProcedureDef, "procedure" {
        "gyro-drift-filter" => GyroDriftFilter(DriftFilterParams), "the indicated error through a first-order filter of time constant tau (eq. 9, Table I), rms";
        "block-average" => BlockAverage(BlockAverageParams), "means of consecutive blocks of T seconds (eqs. 10-11, 44, 73), rms";
        "allan-deviation" => AllanDeviation(AllanParams), "overlapping Allan deviation of the indicated error at listed tau (IEEE Std 952)";
        "platform-error" => PlatformError(PlatformErrorParams), "the platform error angle delta about north and east, rms";
        "accel-threshold" => AccelThreshold(ThresholdParams), "accelerometer threshold test (eqs. 45-49): mean reading with the test input applied";
    }
}

impl Procedure {
    /// The default procedures of a run: the gyro drift filter τ = 10 s and the platform error.
    pub fn default_list() -> Vec<Procedure> {
        vec![
            Procedure::GyroDriftFilter(DriftFilterParams::default()),
            Procedure::PlatformError(PlatformErrorParams::default()),
        ]
    }
}

/// A positive, finite time list's check: non-empty, each finite and > 0, strictly increasing
/// not required; each a whole number of steps where `step_s` is given later (checked at run).
pub(crate) fn check_times(param: &str, values: &[f64]) -> Result<(), TestbenchError> {
    if values.is_empty() {
        return Err(TestbenchError::InvalidParameter {
            param: format!("params.{param}"),
            reason: "must list at least one value (s)".into(),
        });
    }
    for (i, &v) in values.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(TestbenchError::InvalidParameter {
                param: format!("params.{param}[{i}]"),
                reason: format!("must be finite and > 0 (s), got {v}"),
            });
        }
    }
    for (i, w) in values.windows(2).enumerate() {
        if w[0] == w[1] {
            return Err(TestbenchError::InvalidParameter {
                param: format!("params.{param}[{}]", i + 1),
                reason: format!("repeats {} s (each value gives one metric)", w[0]),
            });
        }
    }
    Ok(())
}

/// A time's label in metric names: `10s`, `0.5s`, `1800s` (shortest round-trip decimal).
pub(crate) fn time_label(t_s: f64) -> String {
    format!("{t_s}s")
}

/// The number of steps in `t_s` when it is a whole number of steps `step_s` (to 1e-9), else
/// `None`.
pub(crate) fn whole_steps(t_s: f64, step_s: f64) -> Option<u64> {
    let m = (t_s / step_s).round();
    (m >= 1.0 && ((m * step_s - t_s).abs() <= 1e-9 * t_s)).then_some(m as u64)
}

/// An instrument-kind check: `what` needs `kind`.
pub(crate) fn needs_kind(
    instrument: &Instrument,
    kind: crate::instrument::InstrumentKind,
    procedure: &str,
) -> Result<(), TestbenchError> {
    if instrument.def().kind() != kind {
        return Err(TestbenchError::InvalidParameter {
            param: "name".into(),
            reason: format!(
                "`{procedure}` needs an instrument of kind {kind:?}, but [instrument] is `{}`",
                instrument.name()
            ),
        });
    }
    Ok(())
}
