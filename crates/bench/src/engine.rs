//! Running the bench: every design (or the ones asked for) under both setups of a [`Length`],
//! on a pool of threads, one task per (design, run), the results in registry order
//! ([`BenchReport`]); bit-identical whatever the thread count.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use padsim_platforms::Design;
use padsim_testbench::{BandTable, Metric, RunSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::BenchError;
use crate::setup::{DesignSetup, Length, Override, RunRecord, SEED, design_setup, run_spec};

/// What to run.
#[derive(Clone, Debug)]
pub struct BenchConfig {
    /// Full or short.
    pub length: Length,
    /// The folder of the designs' shipped scenarios (`<design>.toml` each).
    pub scenarios_dir: PathBuf,
    /// `--set` overrides of the designs' scenarios.
    pub overrides: Vec<Override>,
    /// The designs to run, by name; empty: every registered design (`Design::NAMES`).
    pub designs: Vec<String>,
    /// Threads of the pool (0: one per core).
    pub threads: usize,
}

impl BenchConfig {
    /// The bench of `length` on the scenarios in `scenarios_dir`, every design, no override.
    pub fn new(length: Length, scenarios_dir: impl Into<PathBuf>) -> BenchConfig {
        BenchConfig {
            length,
            scenarios_dir: scenarios_dir.into(),
            overrides: Vec::new(),
            designs: Vec::new(),
            threads: 0,
        }
    }

    /// The designs this config runs, in registry order.
    ///
    /// # Errors
    /// An unknown name (listing the registered ones).
    pub fn design_names(&self) -> Result<Vec<&'static str>, BenchError> {
        for n in &self.designs {
            Design::named(n).map_err(|e| BenchError::UnknownDesign(e.to_string()))?;
        }
        Ok(Design::NAMES
            .iter()
            .copied()
            .filter(|n| self.designs.is_empty() || self.designs.iter().any(|d| d == n))
            .collect())
    }

    /// Whether every registered design runs.
    pub fn all_designs(&self) -> bool {
        self.designs.is_empty()
    }
}

/// How long one run took (not part of the results: it varies from run to run).
#[derive(Clone, Debug, PartialEq)]
pub struct RunTiming {
    /// The run's label (`gyro`, `accelerometer`).
    pub label: String,
    /// Simulated time, warm-up included (s).
    pub simulated_s: f64,
    /// Wall-clock time of the whole run, its prediction included (s).
    pub wall_s: f64,
}

/// One design's results: both runs' metrics and band tables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignResult {
    /// The design, with every parameter written out.
    pub design: Design,
    /// The scenario its parameters and numerics came from (as given).
    pub scenario: String,
    /// Integrator step (s).
    pub step_s: f64,
    /// Integrator.
    pub integrator: String,
    /// Ground stream rate (Hz).
    pub ground_rate_hz: f64,
    /// The metrics of both runs (the gyro run's first), each simulated ± std_error beside its
    /// prediction.
    pub metrics: Vec<Metric>,
    /// The Table I band tables of both runs' metrics: the ground's share over its whole
    /// spectrum through each metric's weight (as the note's Table I).
    pub bands: Vec<BandTable>,
    /// Wall-clock time of each run (not serialised).
    #[serde(skip)]
    pub timing: Vec<RunTiming>,
}

impl DesignResult {
    /// The design's name.
    pub fn name(&self) -> &'static str {
        self.design.name()
    }
    /// The metric called `name`.
    pub fn metric(&self, name: &str) -> Option<&Metric> {
        self.metrics.iter().find(|m| m.name == name)
    }
    /// The band table of metric `name`.
    pub fn band_table(&self, name: &str) -> Option<&BandTable> {
        self.bands.iter().find(|b| b.signal == name)
    }
}

/// The bench's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BenchReport {
    /// `full` or `short` ([`Length::section`]).
    pub length: Length,
    /// padsim's version.
    pub padsim_version: String,
    /// The git revision of the scenarios' checkout (`-dirty` with uncommitted changes), when
    /// known.
    pub git_revision: Option<String>,
    /// The seed of every run.
    pub seed: u64,
    /// The two runs of each design.
    pub runs: Vec<RunRecord>,
    /// Per design, in registry order.
    pub designs: Vec<DesignResult>,
}

impl BenchReport {
    /// The result of design `name`.
    pub fn design(&self, name: &str) -> Option<&DesignResult> {
        self.designs.iter().find(|d| d.name() == name)
    }
}

/// What the bench tells of its progress (from any thread). Both default to nothing.
pub trait BenchProgress: Sync {
    /// The total number of integrator steps of the bench, once, before the first.
    fn total(&self, _steps: u64) {}
    /// `steps` more integrator steps are done.
    fn advance(&self, _steps: u64) {}
}

/// No progress reports.
pub struct NoProgress;

impl BenchProgress for NoProgress {}

/// Runs the bench, telling `progress` how far it is.
///
/// # Errors
/// A design's scenario or override that does not load, a run the testbench refuses (its
/// message names the design, the run and the key).
pub fn run(config: &BenchConfig, progress: &dyn BenchProgress) -> Result<BenchReport, BenchError> {
    let names = config.design_names()?;
    for o in &config.overrides {
        if !names.contains(&o.design.as_str()) {
            return Err(BenchError::Override {
                arg: o.arg.clone(),
                reason: format!("design `{}` is not among the designs run", o.design),
            });
        }
    }
    let setups: Vec<DesignSetup> = names
        .iter()
        .map(|n| design_setup(&config.scenarios_dir, n, &config.overrides))
        .collect::<Result<_, _>>()?;
    let runs = config.length.runs();
    let tasks: Vec<(usize, usize, RunSpec)> = setups
        .iter()
        .enumerate()
        .flat_map(|(d, s)| {
            runs.iter()
                .enumerate()
                .map(move |(r, rr)| (d, r, run_spec(s, rr)))
        })
        .collect();
    progress.total(
        tasks
            .iter()
            .map(|(_, _, s)| (s.run.duration_s / s.run.step_s).round() as u64)
            .sum(),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads)
        .build()
        .map_err(|e| BenchError::Threads(e.to_string()))?;
    let results: Vec<Result<(padsim_testbench::RunReport, f64), BenchError>> = pool.install(|| {
        tasks
            .par_iter()
            .with_max_len(1)
            .map(|(d, r, spec)| {
                let last = AtomicU64::new(0);
                let started = Instant::now();
                let report = padsim_testbench::run_with_progress(spec, &|done, _| {
                    let before = last.swap(done, Ordering::Relaxed);
                    progress.advance(done.saturating_sub(before));
                })
                .map_err(|e| BenchError::Run {
                    design: names[*d].to_string(),
                    run: runs[*r].label.clone(),
                    message: e.to_string(),
                })?;
                Ok((report, started.elapsed().as_secs_f64()))
            })
            .collect()
    });
    let mut designs: Vec<DesignResult> = setups
        .iter()
        .map(|s| DesignResult {
            design: s.design.clone(),
            scenario: s.scenario.display().to_string(),
            step_s: s.run.step_s,
            integrator: s.run.integrator.integrator().name().to_string(),
            ground_rate_hz: s.run.ground_rate_hz,
            metrics: Vec::new(),
            bands: Vec::new(),
            timing: Vec::new(),
        })
        .collect();
    for ((d, r, _), result) in tasks.iter().zip(results) {
        let (report, wall_s) = result?;
        let out = &mut designs[*d];
        out.metrics.extend(report.metrics);
        out.bands.extend(report.bands);
        out.timing.push(RunTiming {
            label: runs[*r].label.clone(),
            simulated_s: report.metadata.duration_s,
            wall_s,
        });
    }
    Ok(BenchReport {
        length: config.length,
        padsim_version: env!("CARGO_PKG_VERSION").to_string(),
        git_revision: git_revision(&config.scenarios_dir),
        seed: SEED,
        runs,
        designs,
    })
}

/// The git revision of the checkout holding `dir` (12 hex digits, `-dirty` if tracked files
/// have uncommitted changes), or `None` where git or the checkout is not there.
pub fn git_revision(dir: &Path) -> Option<String> {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let rev = git(&["rev-parse", "--short=12", "HEAD"])?;
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    Some(if dirty { format!("{rev}-dirty") } else { rev })
}
