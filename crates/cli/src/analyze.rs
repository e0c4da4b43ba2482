//! `padsim analyze FILE [--json OUT] [--simulate]`: a scenario's predictions and noise budget —
//! each source's share of each metric, per Table I band and in total — in seconds, without a
//! time-domain run; with `--simulate`, beside the time-domain shares (one run per source with
//! only that source on, `run.sources`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use padsim_testbench::{Budget, RunSpec};
use rayon::prelude::*;
use serde::Serialize;

use crate::output::fmt_sig;

/// Arguments of `padsim analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// The scenario file (without it, the default scenario).
    pub file: Option<PathBuf>,
    /// Also write the budgets (and simulated shares) as JSON to this file.
    #[arg(long, value_name = "OUT")]
    pub json: Option<PathBuf>,
    /// Also run the time domain once per source with only that source on, and print each
    /// simulated share (± its standard error) beside the predicted one.
    #[arg(long)]
    pub simulate: bool,
    /// Override run.duration_s (s) for the --simulate runs and the run-length weighting.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
}

/// A simulated share: one run with only `source` on.
#[derive(Debug, Serialize)]
pub struct SimulatedShare {
    /// Design.
    pub design: String,
    /// The source on.
    pub source: String,
    /// Metric.
    pub metric: String,
    /// Simulated value.
    pub simulated: f64,
    /// Its standard error.
    pub std_error: f64,
}

/// What `--json` writes.
#[derive(Debug, Serialize)]
pub struct AnalyzeReport {
    /// One budget per run of the scenario.
    pub budgets: Vec<Budget>,
    /// With `--simulate`: every one-source run's metrics.
    pub simulated: Vec<SimulatedShare>,
}

/// Run `padsim analyze`.
pub fn run(a: AnalyzeArgs) -> Result<()> {
    let mut spec: RunSpec = crate::run::load(a.file.as_deref())?;
    if let Some(d) = a.duration_s {
        spec.run.duration_s = d;
    }
    let what = match &a.file {
        Some(f) => f.display().to_string(),
        None => "the default scenario".to_string(),
    };
    padsim_testbench::check_before_run(&spec).context(what.clone())?;
    if let Some(p) = &a.json {
        crate::output::check_file_writable(p)?;
    }
    let started = std::time::Instant::now();
    let budgets: Vec<Budget> = spec
        .runs()
        .par_iter()
        .map(|r| {
            padsim_testbench::budget(r).with_context(|| format!("design `{}`", r.platform.name()))
        })
        .collect::<Result<_>>()?;
    eprintln!(
        "predicted in {:.2} s (no time-domain run)",
        started.elapsed().as_secs_f64()
    );
    let mut simulated = Vec::new();
    if a.simulate {
        let jobs: Vec<(RunSpec, String)> = spec
            .runs()
            .into_iter()
            .zip(&budgets)
            .flat_map(|(r, b)| {
                b.sources.iter().map(move |s| {
                    let mut one = r.clone();
                    one.run.sources = vec![s.clone()];
                    (one, s.clone())
                })
            })
            .collect();
        let bar = crate::progress_bar(jobs.len() as u64, "one-source runs");
        let results: Vec<Vec<SimulatedShare>> = jobs
            .par_iter()
            .map(|(one, src)| {
                let rep = padsim_testbench::run(one)
                    .with_context(|| format!("design `{}`, source `{src}`", one.platform.name()))?;
                bar.inc(1);
                Ok(rep
                    .metrics
                    .iter()
                    .map(|m| SimulatedShare {
                        design: rep.metadata.design.clone(),
                        source: src.clone(),
                        metric: m.name.clone(),
                        simulated: m.simulated,
                        std_error: m.std_error,
                    })
                    .collect())
            })
            .collect::<Result<_>>()?;
        bar.finish_and_clear();
        simulated = results.into_iter().flatten().collect();
    }
    print_budgets(&budgets, &simulated);
    if let Some(p) = &a.json {
        let text = serde_json::to_string_pretty(&AnalyzeReport { budgets, simulated })
            .context("cannot serialise the budget")?;
        crate::output::write_atomic(p, text.as_bytes())?;
        eprintln!("budget written to {}", p.display());
    }
    Ok(())
}

fn print_budgets(budgets: &[Budget], simulated: &[SimulatedShare]) {
    for b in budgets {
        println!("\n== {}: noise budget (frequency domain)", b.design);
        for m in &b.metrics {
            println!(
                "\n{} = {} {} predicted (shares' rss {})",
                m.metric,
                fmt_sig(m.predicted, 5),
                m.unit,
                fmt_sig(m.shares_rss, 5)
            );
            print!("  {:<22} {:>12} {:>7}", "source", "share", "%ms");
            if !simulated.is_empty() {
                print!(" {:>22}", "simulated alone");
            }
            for w in b.band_edges_hz.windows(2) {
                print!(" {:>9}", format!("{:.0e}-{:.0e}", w[0], w[1]));
            }
            println!();
            for s in m.shares.iter().filter(|s| s.fraction >= 1e-6) {
                print!(
                    "  {:<22} {:>12} {:>7.2}",
                    s.source,
                    fmt_sig(s.value, 5),
                    100.0 * s.fraction
                );
                if !simulated.is_empty() {
                    match simulated.iter().find(|x| {
                        x.design == b.design && x.source == s.source && x.metric == m.metric
                    }) {
                        Some(x) => print!(
                            " {:>12} ± {:<7}",
                            fmt_sig(x.simulated, 5),
                            fmt_sig(x.std_error, 3)
                        ),
                        None => print!(" {:>22}", "-"),
                    }
                }
                for v in &s.bands {
                    print!(" {:>9}", fmt_sig(*v, 4));
                }
                println!();
            }
        }
    }
}
