//! `padsim merge DIR... -o OUT`: the shards of one batch (each `padsim batch --shard K/N` into
//! its own folder) combined into the folder the unsharded batch would have written — the same
//! summary files, byte for byte, and every run's report.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;

use crate::summary::Summary;

/// Arguments of `padsim merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output folders (each with its summary.json and run folders).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// The merged folder (may be one of the shards' folders).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// No closing line.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Run `padsim merge`: read every shard's `summary.json`, check they are shards of one batch
/// that together list every run, copy each successful run's `report.json` (and its run logs,
/// `run*.mcap`) into `OUT/<run id>/`,
/// and write `OUT/summary.{csv,json,md}`. Fails, like the batch would have, if a run failed.
///
/// # Errors
/// A folder without a summary, shards of different batches, runs no shard lists, a missing
/// report; [`crate::Reported`] when the merged batch has failed runs.
pub fn run(a: MergeArgs) -> Result<()> {
    let out = crate::output::prepare_dir(&a.output)?;
    let mut parts = Vec::new();
    for d in &a.dirs {
        parts.push((d.display().to_string(), Summary::read(d)?));
    }
    // Where each run's report is.
    let mut sources: Vec<(usize, PathBuf, String, String)> = Vec::new();
    for (d, (_, s)) in a.dirs.iter().zip(&parts) {
        for r in s.runs.iter().filter(|r| r.error.is_none()) {
            sources.push((r.index, d.join(&r.id), r.id.clone(), r.spec_hash.clone()));
        }
    }
    // A failed run's log (it ends with its failure) is copied too.
    let mut failed: Vec<(PathBuf, String)> = Vec::new();
    for (d, (_, s)) in a.dirs.iter().zip(&parts) {
        for r in s.runs.iter().filter(|r| r.error.is_some()) {
            failed.push((d.join(&r.id), r.id.clone()));
        }
    }
    for (from, id) in &failed {
        let to = out.join(id);
        let same = match (std::fs::canonicalize(from), std::fs::canonicalize(&to)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        if !same && from.is_dir() {
            std::fs::create_dir_all(&to)
                .with_context(|| format!("cannot create folder {}", to.display()))?;
            crate::runlog::copy_logs(from, &to).with_context(|| format!("run `{id}`"))?;
        }
    }
    let merged = Summary::merge(parts)?;
    sources.sort_by_key(|s| s.0);
    sources.dedup_by_key(|s| s.0);
    for (_, from, id, hash) in &sources {
        let to = out.join(id);
        let src = from.join("report.json");
        let dst = to.join("report.json");
        let same = match (std::fs::canonicalize(&src), std::fs::canonicalize(&dst)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        let bytes = std::fs::read(&src)
            .with_context(|| format!("run `{id}`: cannot read {}", src.display()))?;
        let report: crate::run::ScenarioReport = serde_json::from_slice(&bytes)
            .with_context(|| format!("run `{id}`: {} is not a run report", src.display()))?;
        if &report.spec_hash != hash {
            bail!(
                "run `{id}`: {} is of another spec than its summary says ({} ≠ {hash})",
                src.display(),
                report.spec_hash
            );
        }
        if same {
            continue;
        }
        std::fs::create_dir_all(&to)
            .with_context(|| format!("cannot create folder {}", to.display()))?;
        crate::runlog::copy_logs(from, &to).with_context(|| format!("run `{id}`"))?;
        if std::fs::read(&dst).is_ok_and(|b| b == bytes) {
            continue;
        }
        crate::output::write_atomic(&dst, &bytes)?;
    }
    merged.write(&out)?;
    if !a.quiet {
        eprintln!(
            "merged {} summaries: {} runs ({} ok, {} failed) into {}",
            a.dirs.len(),
            merged.listed,
            merged.ok,
            merged.failed,
            out.display()
        );
    }
    merged.failures(&out)
}
