//! Run logs on the command line: where each run's MCAP goes (`DIR/run.mcap`, a `[[compare]]`
//! design's `DIR/run-<k>-<design>.mcap`), its metadata (the resolved scenario, seed, version,
//! git revision) and attachment (the scenario file), the size estimate checked against the
//! free space before any run, SIGINT/SIGTERM handling (the run stops, its log is finished
//! cleanly), and a run through [`padsim_testbench::run_logged`] into a [`McapFile`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result, bail};
use padsim_log::{McapFile, Outcome, RunMeta};
use padsim_testbench::{LogLayout, RunReport, RunSpec, TestbenchError};

/// File name of the log of run `k` of a scenario (0: its platform; `k ≥ 1`: its `k`-th
/// `[[compare]]` design).
pub fn file_name(k: usize, design: &str) -> String {
    if k == 0 {
        "run.mcap".to_string()
    } else {
        format!("run-{k}-{design}.mcap")
    }
}

/// Where one run's log goes and what it holds.
#[derive(Debug, Clone)]
pub struct LogTarget {
    /// The final path.
    pub path: PathBuf,
    /// The run's log layout.
    pub layout: LogLayout,
    /// Its metadata and attachments.
    pub meta: RunMeta,
    /// The upper bound of its size (bytes).
    pub bytes: u64,
}

/// The scenario as a log records it: where it came from and its text.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    /// The scenario file as given (`None`: the built-in default).
    pub file: Option<&'a Path>,
    /// The batch run id, if a batch run.
    pub run_id: Option<&'a str>,
}

/// The log of each run of `spec` (platform, then each `[[compare]]` design) in `dir`, or
/// nothing when `[log]` turns logging off.
///
/// # Errors
/// A run whose layout fails (its one-line error); the scenario file cannot be read.
pub fn plan(spec: &RunSpec, source: &Source, dir: &Path) -> Result<Vec<LogTarget>> {
    if !spec.log.enabled {
        return Ok(Vec::new());
    }
    let (attachment_name, attachment) = match source.file {
        Some(f) => (
            f.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario.toml".into()),
            std::fs::read(f).with_context(|| format!("cannot read {}", f.display()))?,
        ),
        None => (
            "default.toml".to_string(),
            padsim_scenario::DEFAULT_SCENARIO.as_bytes().to_vec(),
        ),
    };
    let mut out = Vec::new();
    for (k, r) in spec.runs().iter().enumerate() {
        let layout = padsim_testbench::log_layout(r)
            .with_context(|| format!("design `{}`", r.platform.name()))?;
        let mut info = BTreeMap::new();
        info.insert(
            "padsim_version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        );
        info.insert(
            "git_revision".to_string(),
            padsim_testbench::git_revision()
                .unwrap_or("unknown")
                .to_string(),
        );
        info.insert("seed".to_string(), r.run.seed.to_string());
        info.insert("design".to_string(), r.platform.name().to_string());
        info.insert("instrument".to_string(), r.instrument.name().to_string());
        info.insert("site".to_string(), r.site.name.clone());
        info.insert(
            "scenario_file".to_string(),
            match source.file {
                Some(f) => f.display().to_string(),
                None => padsim_scenario::DEFAULT_SCENARIO_NAME.to_string(),
            },
        );
        info.insert("spec_hash".to_string(), padsim_scenario::spec_hash(spec));
        info.insert("run_index".to_string(), k.to_string());
        if let Some(id) = source.run_id {
            info.insert("batch_run_id".to_string(), id.to_string());
        }
        let mut resolved = BTreeMap::new();
        resolved.insert(
            "resolved.toml".to_string(),
            padsim_scenario::dump(r).context("cannot write the resolved scenario")?,
        );
        let meta = RunMeta {
            records: vec![
                ("padsim".to_string(), info),
                ("padsim.scenario".to_string(), resolved),
            ],
            attachments: vec![(
                attachment_name.clone(),
                "application/toml".to_string(),
                attachment.clone(),
            )],
        };
        let bytes = padsim_log::estimate_bytes(&layout, &r.log, &meta);
        out.push(LogTarget {
            path: dir.join(file_name(k, r.platform.name())),
            layout,
            meta,
            bytes,
        });
    }
    Ok(out)
}

/// Free space of the file system holding `dir` (bytes).
///
/// # Errors
/// The file system cannot be asked.
pub fn free_space(dir: &Path) -> Result<u64> {
    fs4::available_space(dir)
        .with_context(|| format!("cannot tell the free space of {}", dir.display()))
}

/// Refuse, before any run, logs of `bytes` in all that do not fit in `dir`'s free space.
///
/// # Errors
/// Not enough space (naming the folder, the estimate and what is free).
pub fn check_space(dir: &Path, bytes: u64, what: &str) -> Result<()> {
    let free = free_space(dir)?;
    if bytes > free {
        bail!(
            "{}: not enough free space for {what}: up to {} (estimated before compression), {} free \
             (lower [log] rate_hz or a channel's, turn channels off, or set log.enabled = false)",
            dir.display(),
            human_bytes(bytes),
            human_bytes(free)
        );
    }
    Ok(())
}

/// `bytes` as B/kB/MB/GB.
pub fn human_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b < 1e3 {
        format!("{bytes} B")
    } else if b < 1e6 {
        format!("{:.1} kB", b / 1e3)
    } else if b < 1e9 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{:.2} GB", b / 1e9)
    }
}

/// Run `spec` (one design) with its log in `target.path`: the file written as
/// `PATH.partial`, renamed when finished; `stop` ends the run early, its log finished
/// cleanly. `values`: also write each signal message's values there (JSON lines).
///
/// # Errors
/// The run's error; the log's (naming the file); a stopped run: one line saying where it
/// stopped and that the log was finished.
pub fn run_logged(
    spec: &RunSpec,
    target: &LogTarget,
    progress: &(dyn Fn(u64, u64) + Sync),
    stop: &Arc<AtomicBool>,
    reason: &dyn Fn() -> String,
    values: Option<&Path>,
) -> Result<RunReport> {
    let mut file = McapFile::create(&target.path, &spec.log, spec.run.step_s, &target.meta)?
        .with_stop(stop.clone());
    if let Some(v) = values {
        let f =
            std::fs::File::create(v).with_context(|| format!("cannot write {}", v.display()))?;
        file = file.with_value_dump(Box::new(std::io::BufWriter::new(f)));
    }
    let result = padsim_testbench::run_logged(spec, progress, file.log(), stop);
    let write_error = file.log().error().map(|e| e.to_string());
    match result {
        Ok(report) => {
            let summary = file.finish(Outcome::Completed(&report))?;
            if summary.wall_closed_chunks > 0 {
                eprintln!(
                    "note: {}: {} chunk(s) closed by the wall-time guard (log.flush_wall_s): the \
                     file's chunk boundaries depend on this machine's speed (its messages do not)",
                    target.path.display(),
                    summary.wall_closed_chunks
                );
            }
            Ok(report)
        }
        Err(TestbenchError::Interrupted { t_s, .. }) => {
            if let Some(e) = write_error {
                drop(file);
                bail!("{e} (the run stopped at t = {t_s} s)");
            }
            let why = reason();
            let summary = file.finish(Outcome::Stopped(&format!("{why} at t = {t_s} s")))?;
            bail!(
                "{why} at t = {t_s} s: {} finished cleanly ({} messages to t = {} s); no report written",
                target.path.display(),
                summary.messages,
                summary.last_log_time_ns as f64 * 1e-9
            );
        }
        Err(e) => {
            if let Some(w) = write_error {
                drop(file);
                bail!("{w}");
            }
            let text = e.to_string();
            let _ = file.finish(Outcome::Stopped(&format!("failed: {text}")));
            Err(e.into())
        }
    }
}

/// Copy the finished run logs (`run*.mcap`) of folder `from` into `to` (each through a
/// temporary file renamed when complete), skipping those already there with the same size and
/// bytes; returns how many were copied.
///
/// # Errors
/// A log that cannot be read or written (naming it).
pub fn copy_logs(from: &Path, to: &Path) -> Result<usize> {
    let Ok(entries) = std::fs::read_dir(from) else {
        return Ok(0);
    };
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("run") && n.ends_with(".mcap"))
        .collect();
    names.sort();
    let mut copied = 0;
    for n in names {
        let src = from.join(&n);
        let dst = to.join(&n);
        let same = std::fs::metadata(&dst).is_ok_and(|d| {
            std::fs::metadata(&src).is_ok_and(|s| s.len() == d.len())
                && std::fs::read(&src).ok() == std::fs::read(&dst).ok()
        });
        if same {
            continue;
        }
        let tmp = to.join(format!(".{n}.tmp-{}", std::process::id()));
        std::fs::copy(&src, &tmp)
            .and_then(|_| std::fs::rename(&tmp, &dst))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                anyhow::anyhow!("cannot copy {} to {}: {e}", src.display(), dst.display())
            })?;
        copied += 1;
    }
    Ok(copied)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_larger_than_the_free_space_is_refused_before_the_run() {
        let dir = std::env::temp_dir();
        let free = free_space(&dir).unwrap();
        check_space(&dir, free / 2, "a log").unwrap();
        let e = check_space(&dir, free.saturating_add(1 << 30), "the run log(s)")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("not enough free space for the run log(s)"),
            "{e}"
        );
        assert!(e.contains("estimated before compression"), "{e}");
    }

    #[test]
    fn each_run_of_a_scenario_has_its_log_and_metadata() {
        let spec = padsim_scenario::default_scenario().spec;
        let dir = Path::new("out");
        let logs = plan(
            &spec,
            &Source {
                file: None,
                run_id: None,
            },
            dir,
        )
        .unwrap();
        let names: Vec<String> = logs.iter().map(|l| l.path.display().to_string()).collect();
        assert_eq!(names, ["out/run.mcap", "out/run-1-bare-floor.mcap"]);
        let info = &logs[0].meta.records[0].1;
        assert_eq!(info["seed"], "1");
        assert_eq!(info["padsim_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(
            info["scenario_file"],
            padsim_scenario::DEFAULT_SCENARIO_NAME
        );
        let resolved = &logs[1].meta.records[1].1["resolved.toml"];
        assert!(resolved.contains("name = \"bare-floor\""), "{resolved}");
        assert_eq!(logs[0].meta.attachments[0].0, "default.toml");
        assert!(logs.iter().all(|l| l.bytes > 0));
        let mut off = spec.clone();
        off.log.enabled = false;
        assert!(
            plan(
                &off,
                &Source {
                    file: None,
                    run_id: None
                },
                dir
            )
            .unwrap()
            .is_empty()
        );
    }
}
