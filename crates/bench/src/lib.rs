//! padsim-bench: the design regression bench and the designs' ranking.
//!
//! Every registered design (`padsim_platforms::Design::NAMES`) runs on the reference site with
//! one seed — the same ground realisation for all — at the step of its shipped scenario
//! (`scenarios/<design>.toml`, which also gives its parameters), under two setups: the gyro
//! under test with the platform error angle and the drift test at τ = 10 s, 30 s, 10 min,
//! 30 min, and the accelerometer (input axis horizontal) under the block average at T = 5 s,
//! 50 s ([`setup`]). Each metric, simulated ± std_error beside its prediction, is compared with
//! the committed baseline ([`baseline`]) within a tolerance derived from the two standard
//! errors and the number of comparisons, and each prediction within 1e-9 relative
//! ([`compare`]). The same run ranks the designs ([`ranking`]).
//!
//! Main types and functions:
//! - [`BenchConfig`] (a [`Length`]: `Full` or `Short`; `--set` [`Override`]s; designs; threads)
//!   → [`run`] → [`BenchReport`] (per design a [`DesignResult`]: its metrics and band tables).
//! - [`BaselineFile`] (one [`Section`] per length) → [`compare()`] → [`Comparison`] of
//!   [`Check`]s under [`Tolerances`]; [`check_table`] and [`summary`] print it.
//! - [`Ranking::of`] a report: the metrics table with the bare floor first, and per design the
//!   Table I bands it makes better and worse than the bare floor ([`BandComparison`]).
//!
//! Nothing here reads arguments or writes files but the scenarios and the baseline it reads:
//! `padsim bench designs` (`padsim_cli::bench`) and `cargo bench --bench designs` drive it.
//!
//! ```no_run
//! use padsim_bench::{BaselineFile, BenchConfig, Length, NoProgress, Ranking, compare, run};
//! let config = BenchConfig::new(Length::Short, "scenarios");
//! let report = run(&config, &NoProgress)?;
//! let file = BaselineFile::load("benches/baselines/designs.json".as_ref())?.expect("a baseline");
//! let c = compare(&report, file.section(Length::Short).expect("a short section"), true);
//! println!("{}{}", Ranking::of(&report).to_text(), padsim_bench::summary(&c));
//! assert!(c.passed());
//! # Ok::<(), padsim_bench::BenchError>(())
//! ```

pub mod baseline;
pub mod compare;
pub mod engine;
pub mod ranking;
pub mod setup;
pub mod text;

use std::path::PathBuf;

pub use baseline::{BaselineDesign, BaselineFile, FORMAT, Section};
pub use compare::{
    Check, Comparison, FAMILY_FALSE_ALARM, PREDICTION_REL_TOL, Quantity, Tolerances, check_table,
    compare, summary,
};
pub use engine::{
    BenchConfig, BenchProgress, BenchReport, DesignResult, NoProgress, RunTiming, git_revision, run,
};
pub use ranking::{BandComparison, MetricBands, ProcedureBands, Ranking, Verdict};
pub use setup::{DesignSetup, Length, Override, RunRecord, SEED, TestSetup};

use thiserror::Error;

/// Errors of the bench; each names the design, file, argument or key concerned, on one line.
#[derive(Debug, Error)]
pub enum BenchError {
    /// A design's shipped scenario does not load (file, line, key).
    #[error(transparent)]
    Scenario(padsim_scenario::ScenarioError),
    /// A registered design has no shipped scenario.
    #[error(
        "{}: no such file: every registered design needs a shipped scenario (design `{design}`)",
        path.display()
    )]
    MissingScenario {
        /// The design.
        design: String,
        /// Where its scenario should be.
        path: PathBuf,
    },
    /// A design's scenario runs another design.
    #[error("{}: runs design `{found}`, expected `{design}` (the file is named after it)", path.display())]
    WrongDesign {
        /// The scenario.
        path: PathBuf,
        /// The design it is named after.
        design: String,
        /// The design it runs.
        found: String,
    },
    /// A `--set` that does not apply.
    #[error("--set {arg}: {reason}")]
    Override {
        /// The argument(s) as given.
        arg: String,
        /// What is wrong.
        reason: String,
    },
    /// An unknown design asked for.
    #[error("{0}")]
    UnknownDesign(String),
    /// A run the testbench refused or that failed.
    #[error("design `{design}`, {run} run: {message}")]
    Run {
        /// The design.
        design: String,
        /// The run's label.
        run: String,
        /// The testbench's message.
        message: String,
    },
    /// The baseline file.
    #[error("{}: {reason}", path.display())]
    Baseline {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The thread pool.
    #[error("cannot start the bench's threads: {0}")]
    Threads(String),
}
