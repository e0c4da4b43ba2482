//! `padsim run [FILE] [-o DIR]`: the main job — a scenario's platform designs on its site with
//! its instrument under its procedures, each metric beside its frequency-domain prediction.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use padsim_testbench::{RunReport, RunSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};

/// Arguments of `padsim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (TOML, see docs/scenarios.md). Without it, the default scenario built
    /// into padsim (identical to scenarios/default.toml): one day of the MIT level-vial platform
    /// and of the bare floor on the note's reference site, with a gyro under a 10-s drift test.
    pub file: Option<PathBuf>,
    /// Write DIR/report.json (the full report: every metric with its standard error and
    /// prediction, band tables, the resolved scenario). The folder is created if needed.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Override run.duration_s (s), e.g. for a shortened run of a shipped scenario.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
    /// Run for the shortest duration the scenario accepts (its warm-up and the longest record
    /// its procedures need, plus 1 %), e.g. to check a shipped scenario quickly.
    #[arg(long, conflicts_with = "duration_s")]
    pub shortest: bool,
    /// Override `[log]`'s rate_hz and every channel's rate (Hz), e.g. a coarser log for a quick
    /// check of a long scenario.
    #[arg(long, value_name = "HZ")]
    pub log_rate_hz: Option<f64>,
    /// Beside each run log, also write its signal messages' values as logged, one JSON line
    /// each (`DIR/run.values.jsonl`), for `tools/check-mcap` to compare with what Foxglove's
    /// decoders read from the file.
    #[arg(long)]
    pub log_values: bool,
    /// The figures written beside the report.
    #[command(flatten)]
    pub plots: crate::plot::RunPlotArgs,
}

/// What `report.json` holds: the resolved scenario and one report per run (the platform, then
/// each `[[compare]]` design). `padsim run -o` and `padsim batch` (one per expanded run) write
/// the same format ([`write_report`]).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioReport {
    /// padsim's version.
    pub padsim_version: String,
    /// The scenario file, if any.
    pub scenario_file: Option<String>,
    /// The fingerprint of `scenario` ([`padsim_scenario::spec_hash`]): a batch redoes a run
    /// whose report does not carry its spec's hash.
    pub spec_hash: String,
    /// Which run of a batch this is (absent for `padsim run`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<BatchRunInfo>,
    /// The resolved scenario, every default written out.
    pub scenario: RunSpec,
    /// One report per run.
    pub runs: Vec<RunReport>,
}

/// A batch run's place in its sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchRunInfo {
    /// The run id (also its folder under the batch's output folder).
    pub id: String,
    /// Its parameter point's id (the id without `/seed=K`).
    pub point_id: String,
    /// The Monte-Carlo replica `K`, for a sweep with `seeds`.
    pub replica: Option<u64>,
    /// The swept keys' values, in axis order.
    pub values: Vec<SweptValue>,
}

/// One swept key's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweptValue {
    /// The key path set in the scenario.
    pub key: String,
    /// The value set there.
    pub value: serde_json::Value,
}

impl ScenarioReport {
    /// The report of `spec`'s runs, with its hash.
    pub fn new(
        scenario_file: Option<String>,
        batch: Option<BatchRunInfo>,
        spec: RunSpec,
        runs: Vec<RunReport>,
    ) -> ScenarioReport {
        ScenarioReport {
            padsim_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario_file,
            spec_hash: padsim_scenario::spec_hash(&spec),
            batch,
            scenario: spec,
            runs,
        }
    }
}

/// Write `report` as `dir/report.json` (pretty JSON, atomically); returns the file's path.
///
/// # Errors
/// The report cannot be serialised or the file written.
pub fn write_report(dir: &Path, report: &ScenarioReport) -> Result<PathBuf> {
    let mut text = serde_json::to_string_pretty(report).context("cannot serialise the report")?;
    text.push('\n');
    let path = dir.join("report.json");
    crate::output::write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

/// Load the scenario (strictly, checked before any run: `padsim_scenario::load`): `file`, or the
/// built-in default. A file with a `[sweep]` is refused (it is many runs: `padsim batch`).
pub fn load(file: Option<&Path>) -> Result<RunSpec> {
    Ok(match file {
        Some(p) => padsim_scenario::load(p)?.spec,
        None => padsim_scenario::default_scenario().spec,
    })
}

/// Run `padsim run`: every run of the scenario in parallel (rayon across runs), then the
/// summary tables; the report written atomically.
pub fn run(a: RunArgs) -> Result<()> {
    let mut spec = load(a.file.as_deref())?;
    if let Some(d) = a.duration_s {
        spec.run.duration_s = d;
    }
    if a.shortest {
        spec.run.duration_s = spec.min_duration_s() * 1.01;
    }
    if let Some(r) = a.log_rate_hz {
        spec.log.rate_hz = r;
        spec.log.scene_rate_hz = spec.log.scene_rate_hz.min(r);
        for c in spec.log.channels.values_mut() {
            c.rate_hz = c.rate_hz.map(|_| r);
        }
    }
    padsim_testbench::check_before_run(&spec).context(match &a.file {
        Some(f) => format!("{}", f.display()),
        None => "the default scenario".to_string(),
    })?;
    let out = match &a.output {
        Some(dir) => Some(crate::output::prepare_dir(dir)?),
        None => None,
    };
    let runs = spec.runs();
    let source = crate::runlog::Source {
        file: a.file.as_deref(),
        run_id: None,
    };
    let logs = match &out {
        Some(dir) => {
            let logs = crate::runlog::plan(&spec, &source, dir)?;
            let bytes: u64 = logs.iter().map(|l| l.bytes).sum();
            if !logs.is_empty() {
                crate::runlog::check_space(dir, bytes, "the run log(s)")?;
            }
            logs
        }
        None => Vec::new(),
    };
    let signals = if logs.is_empty() {
        None
    } else {
        // The logged runs stop by themselves on SIGINT/SIGTERM and finish their logs.
        Some(crate::interrupt::StopGuard::begin())
    };
    let names: Vec<&str> = runs.iter().map(|r| r.platform.name()).collect();
    let s = &spec.run;
    eprintln!(
        "running {} on site `{}` ({} s simulated at step {} s, ground at {} Hz, seed {})...",
        names.join(", "),
        spec.site.name,
        s.duration_s,
        s.step_s,
        s.ground_rate_hz,
        s.seed
    );
    let started = std::time::Instant::now();
    let total_steps: u64 = runs
        .iter()
        .map(|r| (r.run.duration_s / r.run.step_s).round() as u64)
        .sum();
    let bar = crate::progress_bar(total_steps, "simulating");
    let reports: Result<Vec<RunReport>> =
        runs.par_iter()
            .enumerate()
            .map(|(k, r)| {
                let reported = AtomicU64::new(0);
                let progress = |done: u64, _total: u64| {
                    bar.inc(done - reported.swap(done, Ordering::Relaxed));
                };
                match (logs.get(k), &signals) {
                    (Some(target), Some(sig)) => {
                        let values = a
                            .log_values
                            .then(|| target.path.with_extension("values.jsonl"));
                        crate::runlog::run_logged(
                            r,
                            target,
                            &progress,
                            &sig.flag(),
                            &|| sig.reason(),
                            values.as_deref(),
                        )
                    }
                    (None, Some(sig)) => padsim_testbench::run_stoppable(r, &progress, &sig.flag())
                        .map_err(Into::into),
                    _ => padsim_testbench::run_with_progress(r, &progress).map_err(Into::into),
                }
                .with_context(|| format!("design `{}`", r.platform.name()))
            })
            .collect::<Result<_>>();
    bar.finish_and_clear();
    if signals.is_some() && crate::interrupt::requested() {
        // Where the runs stopped and that their logs were finished; then what was not written.
        if let Err(e) = &reports {
            eprintln!("error: {e:#}");
        }
        crate::interrupt::exit_if_requested();
    }
    let reports = reports?;
    drop(signals);
    for l in &logs {
        eprintln!("run log written to {}", l.path.display());
    }
    let wall_s = started.elapsed().as_secs_f64();
    print_reports(&reports);
    for w in crate::agreement::disagreements(&reports) {
        eprintln!("warning: {w}");
    }
    eprintln!(
        "{} run(s) of {} s simulated in {wall_s:.2} s wall ({:.0} simulated s per wall s, all runs together)",
        reports.len(),
        s.duration_s,
        s.duration_s * reports.len() as f64 / wall_s
    );
    if let Some(dir) = out {
        let report = ScenarioReport::new(
            a.file.as_ref().map(|f| f.display().to_string()),
            None,
            spec.clone(),
            reports,
        );
        let path = write_report(&dir, &report)?;
        eprintln!("report written to {}", path.display());
        crate::plot::write_run_plots(&spec, a.file.as_deref(), &dir, &a.plots)?;
    }
    Ok(())
}

/// Print the metric table (simulated ± standard error beside the prediction, and z) and the
/// Table I band tables of the drift-filter metrics side by side, with the note's Table I column
/// where the note printed one for the filter used.
pub fn print_reports(reports: &[RunReport]) {
    println!(
        "\n{:<16} {:<36} {:>14} {:>12} {:>14} {:>8}",
        "design", "metric", "simulated", "std_error", "predicted", "z"
    );
    for r in reports {
        for m in &r.metrics {
            let (pred, z) = match (m.predicted, m.z_score()) {
                (Some(p), Some(z)) => (format!("{p:.4}"), format!("{z:+.2}")),
                (Some(p), None) => (format!("{p:.4}"), String::new()),
                _ => ("-".to_string(), String::new()),
            };
            println!(
                "{:<16} {:<36} {:>14.4} {:>12.4} {:>14} {:>8}  {}",
                r.metadata.design, m.name, m.simulated, m.std_error, pred, z, m.unit
            );
        }
    }
    let Some(first) = reports.first() else { return };
    for table in first
        .bands
        .iter()
        .filter(|t| t.signal.starts_with("gyro-drift-filter/"))
    {
        let note = table
            .signal
            .strip_prefix("gyro-drift-filter/tau_")
            .and_then(|t| t.strip_suffix('s'))
            .and_then(|t| t.parse::<f64>().ok())
            .and_then(padsim_spectra::reference::table_i_column);
        println!(
            "\npredicted rms of {} per band ({}, the ground's share over its whole spectrum), Table I bands:",
            table.signal, table.unit
        );
        print!("{:>10} {:>10}", "f_lo_hz", "f_hi_hz");
        for r in reports {
            print!(" {:>16}", r.metadata.design);
        }
        if note.is_some() {
            print!(" {:>16}", "note Table I");
        }
        println!();
        if note.is_some() {
            println!(
                "  (Table I assumes the worst-case geometry, full Earth rate on the tilt; the runs use the site's latitude)"
            );
        }
        for (i, row) in table.rows.iter().enumerate() {
            print!("{:>10.0e} {:>10.0e}", row.f_lo_hz, row.f_hi_hz);
            for r in reports {
                match r.band_table(&table.signal).and_then(|t| t.rows.get(i)) {
                    Some(x) => print!(" {:>16.3}", x.rms),
                    None => print!(" {:>16}", "-"),
                }
            }
            if let Some(c) = note {
                match c.band_millideg_per_hr.get(i) {
                    Some(v) => print!(" {v:>16.2}"),
                    None => print!(" {:>16}", "-"),
                }
            }
            println!();
        }
        print!("{:>21}", "total (rss)");
        for r in reports {
            match r.band_table(&table.signal) {
                Some(t) => print!(" {:>16.3}", t.total_rms),
                None => print!(" {:>16}", "-"),
            }
        }
        if let Some(c) = note {
            print!(" {:>16.2}", c.total_millideg_per_hr);
        }
        println!();
    }
}
