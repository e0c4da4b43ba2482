//! `padsim batch FILES|DIRS... -o DIR [-j N] [--shard K/N | --shard-count N] [--quiet]`: every
//! run of every scenario (sweeps expanded, `padsim_scenario::expand`) in parallel on a local
//! pool of N threads (rayon across runs, never inside a step), each run's `report.json` under
//! `DIR/<run id>/` ([`crate::run::write_report`]), then `DIR/summary.{json,csv,md}`
//! ([`Summary`]).
//!
//! - Every expanded run passes `check_before_run` before any run starts, and the output
//!   folder is checked writable.
//! - A failed run is reported once, on one line, and the others go on; the exit code is
//!   non-zero if any failed, and the summaries list it with its error.
//! - Resumable: a run whose `DIR/<id>/report.json` is there, parses, and carries the run's spec
//!   hash (and this padsim's version) is not run again ([`finished_report`]); reports are
//!   written atomically as each run ends, so a killed batch goes on where it stopped.
//! - Deterministic: the summaries are a function of the runs in index order, whatever `-j`.
//! - Shards: `--shard K/N` takes the runs whose index `i` has `i mod N = K − 1`; without it the
//!   shard comes from a Slurm array (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`, and
//!   `SLURM_ARRAY_TASK_MIN`/`_STEP`) or, with `--shard-count N`, from a Kubernetes indexed
//!   Job's `JOB_COMPLETION_INDEX`. `padsim merge` combines the shards' folders.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use anyhow::{Context, Result, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use padsim_scenario::ExpandedRun;
use rayon::prelude::*;

use crate::Reported;
use crate::run::{BatchRunInfo, ScenarioReport, SweptValue};
use crate::summary::{RunRow, SUMMARY_FILES, ShardInfo, Summary, batch_hash};

/// Arguments of `padsim batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Scenario files, or folders whose `*.toml` files (sorted by name) are each a scenario. A
    /// file with a `[sweep]` is all its runs; one without is one run.
    #[arg(required = true, value_name = "FILE|DIR")]
    pub inputs: Vec<PathBuf>,
    /// The output folder: `<run id>/report.json` per run, `summary.{csv,json,md}`. Created if
    /// needed; a batch run again into it skips the runs already done.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: PathBuf,
    /// Runs at once (threads of the local pool). Default: the machine's cores.
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only shard K of N (from 1): the runs whose index i has i mod N = K - 1. Default:
    /// from a Slurm array job's SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, if set.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "shard_count")]
    pub shard: Option<ShardInfo>,
    /// The number of shards of a Kubernetes indexed Job: this one is JOB_COMPLETION_INDEX + 1.
    #[arg(long, value_name = "N")]
    pub shard_count: Option<usize>,
    /// No progress bar and no summary table (errors are still printed). The bar is also off
    /// when stderr is not a terminal.
    #[arg(short, long)]
    pub quiet: bool,
    /// Override run.duration_s (s) of every run (checked again).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
}

/// `K/N` with 1 ≤ K ≤ N.
pub fn parse_shard(text: &str) -> Result<ShardInfo, String> {
    let bad = || format!("`{text}`: expected K/N with 1 <= K <= N (e.g. 2/3)");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let index: usize = k.trim().parse().map_err(|_| bad())?;
    let count: usize = n.trim().parse().map_err(|_| bad())?;
    if index == 0 || index > count {
        return Err(bad());
    }
    Ok(ShardInfo { index, count })
}

/// The shard to run: `--shard`, else `--shard-count` with `JOB_COMPLETION_INDEX`, else a Slurm
/// array's variables (`env` looks a variable up); with where it came from.
///
/// # Errors
/// A variable that is not a number, an index outside the count, `--shard-count` without
/// `JOB_COMPLETION_INDEX`.
pub fn resolve_shard(
    shard: Option<ShardInfo>,
    shard_count: Option<usize>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<(ShardInfo, String)>> {
    if let Some(s) = shard {
        return Ok(Some((s, "--shard".into())));
    }
    let number = |name: &str| -> Result<Option<u64>> {
        match env(name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .with_context(|| format!("{name}={v:?} is not a non-negative integer")),
        }
    };
    if let Some(count) = shard_count {
        if count == 0 {
            bail!("--shard-count must be at least 1");
        }
        let Some(i) = number("JOB_COMPLETION_INDEX")? else {
            bail!(
                "--shard-count {count} takes this shard's index from JOB_COMPLETION_INDEX (set in \
                 a Kubernetes indexed Job), which is not set: give --shard K/N instead"
            );
        };
        if i >= count as u64 {
            bail!("JOB_COMPLETION_INDEX={i} is not below --shard-count {count}");
        }
        let s = ShardInfo {
            index: i as usize + 1,
            count,
        };
        return Ok(Some((s, format!("JOB_COMPLETION_INDEX={i}"))));
    }
    let (Some(id), Some(count)) = (
        number("SLURM_ARRAY_TASK_ID")?,
        number("SLURM_ARRAY_TASK_COUNT")?,
    ) else {
        return Ok(None);
    };
    let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
    let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
    let k = id
        .checked_sub(min)
        .filter(|d| d % step == 0)
        .map(|d| d / step)
        .filter(|&k| k < count);
    let Some(k) = k else {
        bail!(
            "SLURM_ARRAY_TASK_ID={id} is not one of the {count} tasks from \
             SLURM_ARRAY_TASK_MIN={min} in steps of {step}"
        );
    };
    let s = ShardInfo {
        index: k as usize + 1,
        count: count as usize,
    };
    Ok(Some((s, format!("SLURM_ARRAY_TASK_ID={id}"))))
}

/// One run of a batch, planned: its place, its expanded run, its spec's hash.
#[derive(Clone, Debug)]
pub struct PlannedRun {
    /// Index in the whole batch.
    pub index: usize,
    /// The scenario file it comes from.
    pub file: PathBuf,
    /// The scenario's name (the file stem).
    pub scenario: String,
    /// The run.
    pub run: ExpandedRun,
    /// [`padsim_scenario::spec_hash`] of its spec.
    pub spec_hash: String,
}

impl PlannedRun {
    /// Its place in its sweep, as its report records it.
    pub fn info(&self) -> BatchRunInfo {
        BatchRunInfo {
            id: self.run.id.clone(),
            point_id: self.run.point_id.clone(),
            replica: self.run.replica,
            values: self
                .run
                .values
                .iter()
                .map(|v| SweptValue {
                    key: v.key.clone(),
                    value: serde_json::to_value(&v.value).unwrap_or(serde_json::Value::Null),
                })
                .collect(),
        }
    }

    /// Simulated milliseconds of all its designs' runs (progress units).
    pub fn simulated_ms(&self) -> u64 {
        self.run
            .spec
            .runs()
            .iter()
            .map(|r| {
                let steps = (r.run.duration_s / r.run.step_s).round();
                (steps * r.run.step_s * 1000.0).round() as u64
            })
            .sum()
    }
}

/// The scenario files named by `inputs`: files as given, folders' `*.toml` sorted by name.
///
/// # Errors
/// An input that does not exist, a folder without scenarios.
pub fn scenario_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(input)
                .with_context(|| format!("cannot read folder {}", input.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "toml"))
                .collect();
            found.sort();
            if found.is_empty() {
                bail!("{}: a folder without .toml scenario files", input.display());
            }
            files.extend(found);
        } else {
            files.push(input.clone());
        }
    }
    Ok(files)
}

/// Expands every file and numbers the runs (files in order, each file's runs in order), with
/// `duration_s` overriding `run.duration_s`. Each file that fails is reported on its own line.
///
/// # Errors
/// [`Reported`] if any file failed (each printed), or two files share a name.
pub fn plan(files: &[PathBuf], duration_s: Option<f64>) -> Result<Vec<PlannedRun>> {
    let mut runs = Vec::new();
    let mut names: Vec<(String, &Path)> = Vec::new();
    let mut failed = 0;
    for file in files {
        let e = match padsim_scenario::expand(file) {
            Ok(e) => e,
            Err(err) => {
                failed += 1;
                eprintln!("error: {}", crate::one_line(&anyhow::Error::new(err)));
                continue;
            }
        };
        if let Some((_, other)) = names.iter().find(|(n, _)| *n == e.name) {
            bail!(
                "{} and {} are both named `{}` (a run id starts with its file's stem): rename one",
                other.display(),
                file.display(),
                e.name
            );
        }
        if SUMMARY_FILES.contains(&e.name.as_str()) {
            bail!(
                "{}: a scenario may not be named `{}` (the batch's own file)",
                file.display(),
                e.name
            );
        }
        names.push((e.name.clone(), file));
        for mut run in e.runs {
            if let Some(d) = duration_s {
                run.spec.run.duration_s = d;
            }
            runs.push(PlannedRun {
                index: runs.len(),
                file: file.clone(),
                scenario: e.name.clone(),
                spec_hash: padsim_scenario::spec_hash(&run.spec),
                run,
            });
        }
    }
    if failed > 0 {
        return Err(Reported {
            failed,
            total: files.len(),
            what: "scenario",
        }
        .into());
    }
    Ok(runs)
}

/// The report of `run` already in `dir`, if it is complete and of the same spec: it parses,
/// carries the run's spec hash and this padsim's version, and has every design's report.
pub fn finished_report(dir: &Path, run: &PlannedRun) -> Option<ScenarioReport> {
    let path = dir.join(&run.run.id).join("report.json");
    let text = std::fs::read_to_string(path).ok()?;
    let rep: ScenarioReport = serde_json::from_str(&text).ok()?;
    let complete = rep.spec_hash == run.spec_hash
        && rep.padsim_version == env!("CARGO_PKG_VERSION")
        && rep.runs.len() == run.run.spec.runs().len()
        && rep.scenario == run.run.spec;
    complete.then_some(rep)
}

/// The batch's one progress bar (runs done, simulated time, ETA), on stderr; hidden when
/// quiet or when stderr is not a terminal.
pub struct BatchProgress {
    bar: ProgressBar,
    runs_total: usize,
    runs_done: AtomicUsize,
}

impl BatchProgress {
    /// A bar for `runs_total` runs of which `runs_done` are done already, `simulated_ms` of
    /// simulation to go.
    pub fn new(runs_total: usize, runs_done: usize, simulated_ms: u64, quiet: bool) -> Self {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(simulated_ms)
        };
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:30}] {percent}% ({eta} left)")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        let p = BatchProgress {
            bar,
            runs_total,
            runs_done: AtomicUsize::new(runs_done),
        };
        p.refresh();
        // Not a terminal (a Slurm or Kubernetes log): a line every 30 s instead of the bar.
        if !quiet {
            crate::lines_when_not_a_terminal(&p.bar, false);
        }
        p
    }

    fn refresh(&self) {
        let done = self.runs_done.load(Ordering::Relaxed);
        let simulated = self.bar.position() as f64 / 1000.0;
        self.bar.set_message(format!(
            "{done}/{} runs, {} simulated",
            self.runs_total,
            human_time(simulated)
        ));
    }

    /// `ms` more simulated.
    pub fn simulated(&self, ms: u64) {
        self.bar.inc(ms);
        self.refresh();
    }

    /// One more run done.
    pub fn run_done(&self) {
        self.runs_done.fetch_add(1, Ordering::Relaxed);
        self.refresh();
    }

    /// Print a line on stderr without garbling the bar (printed even when the bar is hidden).
    pub fn println(&self, line: &str) {
        self.bar.suspend(|| eprintln!("{line}"));
    }

    /// Remove the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

fn human_time(s: f64) -> String {
    let label = |x: f64| padsim_scenario::doc::float_label(x, 3);
    if s >= 86_400.0 {
        format!("{} d", label(s / 86_400.0))
    } else if s >= 3600.0 {
        format!("{} h", label(s / 3600.0))
    } else {
        format!("{} s", label(s))
    }
}

/// Where a batch's run logs go: `DIR/<run id>/` (each run's `run.mcap`, where its `[log]`
/// is on), and the stop flag of the batch's signal handlers.
#[derive(Debug)]
pub struct BatchLogs<'a> {
    /// The batch's output folder.
    pub out: &'a Path,
    /// The signal handlers (SIGINT, SIGTERM: runs in progress stop, their logs finished).
    pub signals: &'a crate::interrupt::StopGuard,
}

/// Run one planned run: each of its designs in turn ([`padsim_testbench::run_with_progress`],
/// or with its run log under `logs.out/<run id>/` where its `[log]` is on), into its report;
/// an error is one line naming the design.
pub fn run_one(
    r: &PlannedRun,
    progress: &BatchProgress,
    logs: Option<&BatchLogs>,
) -> Result<ScenarioReport, String> {
    let planned = r.simulated_ms();
    let added = AtomicU64::new(0);
    let mut reports = Vec::new();
    let mut result = Ok(());
    let targets = match logs {
        Some(l) if r.run.spec.log.enabled => {
            let dir = l.out.join(&r.run.id);
            let source = crate::runlog::Source {
                file: Some(&r.file),
                run_id: Some(&r.run.id),
            };
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create folder {}", dir.display()))
                .and_then(|()| crate::runlog::plan(&r.run.spec, &source, &dir))
                .map_err(|e| crate::one_line(&e))?
        }
        _ => Vec::new(),
    };
    for (k, sub) in r.run.spec.runs().into_iter().enumerate() {
        let step_ms = sub.run.step_s * 1000.0;
        let reported = AtomicU64::new(0);
        let cb = |done: u64, _total: u64| {
            let ms = (done as f64 * step_ms).round() as u64;
            let prev = reported.swap(ms, Ordering::Relaxed);
            let inc = ms.saturating_sub(prev);
            added.fetch_add(inc, Ordering::Relaxed);
            progress.simulated(inc);
        };
        let outcome = match (targets.get(k), logs) {
            (Some(target), Some(l)) => crate::runlog::run_logged(
                &sub,
                target,
                &cb,
                &l.signals.flag(),
                &|| l.signals.reason(),
                None,
            )
            .map_err(|e| crate::one_line(&e)),
            // Without a log the run still stops on the guard's flag: the guard defers the
            // signal's exit until every run has stopped.
            (None, Some(l)) => padsim_testbench::run_stoppable(&sub, &cb, &l.signals.flag())
                .map_err(|e| e.to_string()),
            _ => padsim_testbench::run_with_progress(&sub, &cb).map_err(|e| e.to_string()),
        };
        match outcome {
            Ok(rep) => reports.push(rep),
            Err(e) => {
                result = Err(format!("design `{}`: {}", sub.platform.name(), e).replace('\n', " "));
                break;
            }
        }
    }
    // What a failed run did not simulate still counts as done for the bar.
    progress.simulated(planned.saturating_sub(added.load(Ordering::Relaxed)));
    result?;
    Ok(ScenarioReport::new(
        Some(r.file.display().to_string()),
        Some(r.info()),
        r.run.spec.clone(),
        reports,
    ))
}

/// A run's outcome: its report, or its error on one line.
pub type Outcome = Result<ScenarioReport, String>;

/// What [`execute`] hands each run's outcome to as the run ends (to write its report); it
/// returns the outcome to keep.
pub type Finish<'a> = dyn Fn(&PlannedRun, Outcome) -> Outcome + Sync + 'a;

/// Runs `runs` on a local pool of `jobs` threads (rayon across runs), each result handed to
/// `finish` as it ends (which writes its report); the results in the order of `runs`.
///
/// # Errors
/// The pool cannot be built.
pub fn execute(
    runs: &[&PlannedRun],
    jobs: usize,
    progress: &BatchProgress,
    logs: Option<&BatchLogs>,
    finish: &Finish<'_>,
) -> Result<Vec<Outcome>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .thread_name(|i| format!("padsim-batch-{i}"))
        .build()
        .context("cannot start the batch's threads")?;
    Ok(pool.install(|| {
        runs.par_iter()
            .with_max_len(1)
            .map(|r| finish(r, run_one(r, progress, logs)))
            .collect()
    }))
}

/// The default `-j`: the machine's cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Run `padsim batch`.
pub fn run(a: BatchArgs) -> Result<()> {
    let started = std::time::Instant::now();
    let files = scenario_files(&a.inputs)?;
    let jobs = a.jobs.unwrap_or_else(default_jobs);
    if jobs == 0 {
        bail!("-j must be at least 1");
    }
    let shard = resolve_shard(a.shard, a.shard_count, &|k| std::env::var(k).ok())?;
    let planned = plan(&files, a.duration_s)?;
    let out = crate::output::prepare_dir(&a.output)?;

    // Every run checked before any starts.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the batch's threads")?;
    let failures: Vec<String> = pool.install(|| {
        planned
            .par_iter()
            .filter_map(|r| {
                padsim_testbench::check_before_run(&r.run.spec)
                    .err()
                    .map(|e| format!("error: run `{}`: {}", r.run.id, e))
            })
            .collect()
    });
    drop(pool);
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("{f}");
        }
        return Err(Reported {
            failed: failures.len(),
            total: planned.len(),
            what: "run",
        }
        .into());
    }

    let hash = batch_hash(
        planned
            .iter()
            .map(|r| (r.run.id.as_str(), r.spec_hash.as_str())),
    );
    let selected: Vec<&PlannedRun> = planned
        .iter()
        .filter(|r| {
            shard
                .as_ref()
                .is_none_or(|(s, _)| r.index % s.count == s.index - 1)
        })
        .collect();
    let done: Vec<Option<ScenarioReport>> =
        selected.iter().map(|r| finished_report(&out, r)).collect();
    let pending: Vec<&PlannedRun> = selected
        .iter()
        .zip(&done)
        .filter(|(_, d)| d.is_none())
        .map(|(r, _)| *r)
        .collect();
    let resumed = selected.len() - pending.len();
    // The logs of the runs to do must fit, before any starts.
    let mut log_bytes = 0u64;
    for r in pending.iter().filter(|r| r.run.spec.log.enabled) {
        let source = crate::runlog::Source {
            file: Some(&r.file),
            run_id: Some(&r.run.id),
        };
        let targets = crate::runlog::plan(&r.run.spec, &source, &out.join(&r.run.id))
            .with_context(|| format!("run `{}`", r.run.id))?;
        log_bytes = log_bytes.saturating_add(targets.iter().map(|t| t.bytes).sum());
    }
    if log_bytes > 0 {
        crate::runlog::check_space(&out, log_bytes, "the runs' logs")?;
    }
    if !a.quiet {
        let shard_text = match &shard {
            Some((s, from)) => format!(", shard {}/{} ({from})", s.index, s.count),
            None => String::new(),
        };
        eprintln!(
            "batch: {} runs from {} file(s){shard_text}: {} to run on {jobs} thread(s), {resumed} done already in {}",
            selected.len(),
            files.len(),
            pending.len(),
            out.display()
        );
    }
    let progress = BatchProgress::new(
        selected.len(),
        resumed,
        pending.iter().map(|r| r.simulated_ms()).sum(),
        a.quiet,
    );
    let finish = |r: &PlannedRun, outcome: Result<ScenarioReport, String>| {
        let dir = out.join(&r.run.id);
        let outcome = match outcome {
            Ok(rep) => std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create folder {}", dir.display()))
                .and_then(|()| crate::run::write_report(&dir, &rep))
                .map(|_| rep)
                .map_err(|e| format!("cannot write its report: {}", crate::one_line(&e))),
            Err(e) => {
                // A report left from an earlier spec is not this run's.
                let _ = std::fs::remove_file(dir.join("report.json"));
                Err(e)
            }
        };
        if let Err(e) = &outcome {
            progress.println(&format!("error: run `{}`: {e}", r.run.id));
        }
        progress.run_done();
        outcome
    };
    let signals = crate::interrupt::StopGuard::begin();
    let logs = BatchLogs {
        out: &out,
        signals: &signals,
    };
    let results = execute(&pending, jobs, &progress, Some(&logs), &finish);
    progress.finish();
    // Stopped by a signal: the runs finished so far have their reports and logs (a rerun
    // resumes from them); no summary of a partial batch is written.
    crate::interrupt::exit_if_requested();
    drop(signals);
    let results = results?;

    let mut results = results.into_iter();
    let rows: Vec<RunRow> = selected
        .iter()
        .zip(done)
        .map(|(r, d)| {
            let outcome = match d {
                Some(rep) => Ok(rep),
                None => results.next().expect("one result per pending run"),
            };
            RunRow::new(
                r.index,
                &r.scenario,
                r.info(),
                r.run.spec.run.seed,
                r.spec_hash.clone(),
                &outcome,
            )
        })
        .collect();
    let summary = Summary::build(hash, planned.len(), shard.map(|(s, _)| s), rows);
    summary.write(&out)?;
    if !a.quiet {
        print!("{}", summary.to_markdown());
        eprintln!(
            "batch: {} runs ({} ok, {} failed, {resumed} resumed) in {:.1} s wall; summaries in {}",
            summary.listed,
            summary.ok,
            summary.failed,
            started.elapsed().as_secs_f64(),
            out.join("summary.{csv,json,md}").display()
        );
    }
    summary.failures(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_of(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k: &str| vars.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone())
    }

    #[test]
    fn shards_from_flags_slurm_and_kubernetes() {
        assert_eq!(parse_shard("2/3"), Ok(ShardInfo { index: 2, count: 3 }));
        assert!(
            parse_shard("0/3").is_err() && parse_shard("4/3").is_err() && parse_shard("x").is_err()
        );
        let none = env_of(&[]);
        assert!(resolve_shard(None, None, &none).unwrap().is_none());
        let slurm = env_of(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
        ]);
        let (s, from) = resolve_shard(None, None, &slurm).unwrap().unwrap();
        assert_eq!(s, ShardInfo { index: 3, count: 3 });
        assert_eq!(from, "SLURM_ARRAY_TASK_ID=7");
        // The flag wins.
        let (s, _) = resolve_shard(Some(ShardInfo { index: 1, count: 2 }), None, &slurm)
            .unwrap()
            .unwrap();
        assert_eq!(s, ShardInfo { index: 1, count: 2 });
        let k8s = env_of(&[("JOB_COMPLETION_INDEX", "0")]);
        let (s, _) = resolve_shard(None, Some(4), &k8s).unwrap().unwrap();
        assert_eq!(s, ShardInfo { index: 1, count: 4 });
        assert!(resolve_shard(None, Some(4), &none).is_err());
        let past = env_of(&[("JOB_COMPLETION_INDEX", "4")]);
        assert!(resolve_shard(None, Some(4), &past).is_err());
        let bad = env_of(&[
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert!(resolve_shard(None, None, &bad).is_err());
    }
}
