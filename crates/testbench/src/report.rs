//! The serialisable result of a run: [`RunReport`], its [`Metric`]s, the per-band prediction
//! table and the run metadata.

use serde::{Deserialize, Serialize};

/// The git revision padsim was built from: the `PADSIM_GIT_REVISION` variable at build time,
/// if set (reports and run logs carry it).
pub fn git_revision() -> Option<&'static str> {
    option_env!("PADSIM_GIT_REVISION")
}

/// One figure of merit of a run, the shape every later stage reads (docs/ARCHITECTURE.md, "A metric").
///
/// - `simulated`: the value measured on the time-domain run.
/// - `std_error`: the standard error of `simulated` from the finite run, computed from the run
///   length and the signal's (predicted) spectrum, so `|simulated − predicted|` can be judged
///   in units of it.
/// - `predicted`: the frequency-domain value *of the same estimator on the same run length*
///   (band-limited to the ground stream's Nyquist frequency and with the content slower than
///   the run removed, as the run itself cannot show it), wherever the diagram is linear;
///   `None` (JSON `null`) otherwise. The full-spectrum value is in [`RunReport::predictions`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metric {
    /// Metric name, snake_case, e.g. `"indicated_error_rms"`.
    pub name: String,
    /// Unit of `simulated`, `std_error` and `predicted`, e.g. `"millideg/hr"`, `"arcsec"`.
    pub unit: String,
    /// Value measured on the run.
    pub simulated: f64,
    /// Standard error of `simulated` (same unit).
    pub std_error: f64,
    /// Frequency-domain prediction of the same estimator, if the diagram is linear.
    pub predicted: Option<f64>,
}

impl Metric {
    /// `(simulated − predicted) / std_error`, if there is a prediction and a positive error.
    pub fn z_score(&self) -> Option<f64> {
        match self.predicted {
            Some(p) if self.std_error > 0.0 => Some((self.simulated - p) / self.std_error),
            _ => None,
        }
    }
}

/// A frequency-domain value without a time-domain counterpart (for example the error over the
/// whole spectrum, including content the run is too short or too coarsely sampled to show).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prediction {
    /// Name, snake_case, e.g. `"indicated_error_rms_full_spectrum"`.
    pub name: String,
    /// Unit of `value`.
    pub unit: String,
    /// The predicted value.
    pub value: f64,
    /// What the value covers (band, assumptions).
    pub description: String,
}

/// The predicted rms of one metric's signal in one frequency band.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandRow {
    /// Lower band edge (Hz; 0 for the first band).
    pub f_lo_hz: f64,
    /// Upper band edge (Hz).
    pub f_hi_hz: f64,
    /// Predicted rms in the band (unit of the table).
    pub rms: f64,
}

/// A per-band table of the predicted rms of one signal (root-sum-square of the rows is the
/// total, as in the note's Table I).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandTable {
    /// The signal, e.g. `"indicated_error"`.
    pub signal: String,
    /// Unit of the rms values.
    pub unit: String,
    /// The rows, in increasing frequency.
    pub rows: Vec<BandRow>,
    /// Root-sum-square of the rows.
    pub total_rms: f64,
}

/// How a run was made: enough to reproduce it (the full spec with every default written out)
/// and to judge its statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunMetadata {
    /// padsim version (the testbench crate's version).
    pub padsim_version: String,
    /// The git revision padsim was built from, when known.
    pub git_revision: Option<String>,
    /// Design name (kebab-case).
    pub design: String,
    /// Site name.
    pub site: String,
    /// Run seed.
    pub seed: u64,
    /// Simulated duration, warm-up included (s).
    pub duration_s: f64,
    /// Warm-up discarded before the statistics start (s).
    pub warmup_s: f64,
    /// Length of the measured part of the run (s).
    pub measured_s: f64,
    /// Integrator step (s).
    pub step_s: f64,
    /// Ground stream sample rate (Hz).
    pub ground_rate_hz: f64,
    /// Integrator name.
    pub integrator: String,
    /// Steps taken.
    pub steps: u64,
    /// Samples that entered the statistics.
    pub samples: u64,
    /// Whether the diagram is linear (every metric then has a prediction).
    pub linear: bool,
    /// The run's sources: the ground channels, then every disturbance.
    pub sources: Vec<String>,
    /// The run spec with every default written out.
    pub spec: serde_json::Value,
}

/// The result of [`crate::run`]: metrics (simulated, standard error, prediction), predictions
/// without a time-domain counterpart, per-band tables and the metadata.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunReport {
    /// The metrics, in a fixed order.
    pub metrics: Vec<Metric>,
    /// Frequency-domain-only values.
    pub predictions: Vec<Prediction>,
    /// Per-band prediction tables (the note's Table I bands).
    pub bands: Vec<BandTable>,
    /// Run metadata.
    pub metadata: RunMetadata,
}

impl RunReport {
    /// The metric called `name`, if present.
    pub fn metric(&self, name: &str) -> Option<&Metric> {
        self.metrics.iter().find(|m| m.name == name)
    }
    /// The prediction called `name`, if present.
    pub fn prediction(&self, name: &str) -> Option<&Prediction> {
        self.predictions.iter().find(|p| p.name == name)
    }
    /// The band table of `signal`, if present.
    pub fn band_table(&self, signal: &str) -> Option<&BandTable> {
        self.bands.iter().find(|b| b.signal == signal)
    }
}
