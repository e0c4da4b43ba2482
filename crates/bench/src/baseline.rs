//! The committed baselines (`benches/baselines/designs.json`): one [`Section`] per bench
//! [`Length`] (`full`, `short`), each what a run of it gave — how it was made (padsim version,
//! git revision, seed, both runs' setups and lengths) and, per design, its parameters, numerics
//! and every metric's value, standard error and prediction.
//!
//! The file is plain JSON (floats written so that they read back exactly); this module reads
//! it and makes the new text of it. Writing it (atomically) is the caller's.

use std::collections::BTreeMap;
use std::path::Path;

use padsim_platforms::Design;
use padsim_testbench::Metric;
use serde::{Deserialize, Serialize};

use crate::BenchError;
use crate::engine::BenchReport;
use crate::setup::{Length, RunRecord};

/// The `format` of the file this version reads and writes.
pub const FORMAT: &str = "padsim-design-bench/1";

/// What the file says of itself (kept at its top).
const ABOUT: &str = "Baselines of `padsim bench designs` (and `cargo bench --bench designs`): \
                     per bench length, every registered design on the reference site with the \
                     same seed, each metric simulated (with its standard error) and predicted. \
                     Rewritten by `padsim bench designs --update-baseline [--short]`.";

/// The baseline file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineFile {
    /// [`FORMAT`].
    pub format: String,
    /// What the file is.
    pub about: String,
    /// One section per bench length, by [`Length::section`] name.
    pub sections: BTreeMap<String, Section>,
}

/// One bench length's baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// padsim's version when it was made.
    pub padsim_version: String,
    /// The git revision it was made at (`-dirty`: with uncommitted changes), when known.
    pub git_revision: Option<String>,
    /// The seed of every run.
    pub seed: u64,
    /// Both runs of each design: label, length, instrument and procedures.
    pub runs: Vec<RunRecord>,
    /// Per design, in registry order.
    pub designs: Vec<BaselineDesign>,
}

/// One design's baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineDesign {
    /// The design and every parameter.
    pub design: Design,
    /// Integrator step (s).
    pub step_s: f64,
    /// Integrator.
    pub integrator: String,
    /// Ground stream rate (Hz).
    pub ground_rate_hz: f64,
    /// Every metric of both runs: value, standard error, prediction.
    pub metrics: Vec<Metric>,
}

impl BaselineDesign {
    /// The design's name.
    pub fn name(&self) -> &'static str {
        self.design.name()
    }
}

impl Section {
    /// The section a report would be.
    pub fn of(report: &BenchReport) -> Section {
        Section {
            padsim_version: report.padsim_version.clone(),
            git_revision: report.git_revision.clone(),
            seed: report.seed,
            runs: report.runs.clone(),
            designs: report
                .designs
                .iter()
                .map(|d| BaselineDesign {
                    design: d.design.clone(),
                    step_s: d.step_s,
                    integrator: d.integrator.clone(),
                    ground_rate_hz: d.ground_rate_hz,
                    metrics: d.metrics.clone(),
                })
                .collect(),
        }
    }

    /// The design called `name`.
    pub fn design(&self, name: &str) -> Option<&BaselineDesign> {
        self.designs.iter().find(|d| d.name() == name)
    }
}

impl BaselineFile {
    /// An empty file.
    pub fn new() -> BaselineFile {
        BaselineFile {
            format: FORMAT.to_string(),
            about: ABOUT.to_string(),
            sections: BTreeMap::new(),
        }
    }

    /// Reads the file at `path`; `Ok(None)` if there is none.
    ///
    /// # Errors
    /// [`BenchError::Baseline`] naming the file (and line and column for bad JSON, the
    /// offending key for a wrong shape, the format for another version's file).
    pub fn load(path: &Path) -> Result<Option<BaselineFile>, BenchError> {
        let bad = |reason: String| BenchError::Baseline {
            path: path.to_path_buf(),
            reason,
        };
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(bad(format!("cannot read: {e}"))),
        };
        let file: BaselineFile = serde_json::from_str(&text).map_err(|e| BenchError::Baseline {
            path: path.to_path_buf(),
            reason: format!("line {} column {}: {e}", e.line(), e.column()),
        })?;
        if file.format != FORMAT {
            return Err(bad(format!(
                "format `{}`, this padsim reads `{FORMAT}` (delete it and remake it with \
                 --update-baseline)",
                file.format
            )));
        }
        Ok(Some(file))
    }

    /// The section of `length`.
    pub fn section(&self, length: Length) -> Option<&Section> {
        self.sections.get(length.section())
    }

    /// Sets the section of the report's length from the report (the other sections kept).
    pub fn update(&mut self, report: &BenchReport) {
        self.sections
            .insert(report.length.section().to_string(), Section::of(report));
    }

    /// The file's text: pretty JSON, a newline at the end.
    pub fn to_text(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a baseline serialises");
        s.push('\n');
        s
    }
}

impl Default for BaselineFile {
    fn default() -> Self {
        BaselineFile::new()
    }
}
