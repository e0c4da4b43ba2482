//! Refusing up front: before any work, each command's output size, memory and run time are
//! estimated from its arguments ([`Estimate`], [`estimate`]) and compared with the free space
//! of the file system each output goes to (always) and with the documented [`Limits`] (lifted
//! by `--allow-large`). [`crate::dispatch`] calls [`preflight`] for every command before it
//! runs, so a command added later is checked as soon as it has a row in [`estimate`].
//!
//! The throughputs behind the time estimates are this machine class's measured rates
//! (`docs/hardening.md`), rounded down: the estimate is the order of magnitude, to refuse a
//! request that would run for days, not a promise.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use padsim_testbench::RunSpec;

use crate::Command;
use crate::output::{fmt_sig, free_space};

/// The documented limits a command may not exceed without `--allow-large`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Bytes written by one command (all its outputs).
    pub output_bytes: u64,
    /// Memory a command may need.
    pub memory_bytes: u64,
    /// Estimated wall time (s).
    pub run_time_s: f64,
}

/// The limits without `--allow-large`: 4 GiB written, 4 GiB of memory, 2 hours.
pub const LIMITS: Limits = Limits {
    output_bytes: 4 << 30,
    memory_bytes: 4 << 30,
    run_time_s: 7200.0,
};

/// Simulation steps per second of one design on one core (measured ~4e5 for the shipped
/// designs in release; taken lower).
pub const STEPS_PER_S: f64 = 2.5e5;
/// CSV values (time or signal) written per second by `padsim synth`.
pub const SYNTH_VALUES_PER_S: f64 = 4e6;
/// Bytes of signal CSV read per second by `padsim psd`.
pub const PSD_BYTES_PER_S: f64 = 1e8;
/// Bytes of one signal value in a CSV row: `-3.520757602559006e-4` and its comma.
pub const CSV_VALUE_BYTES: u64 = 23;

/// What a command will cost, from its arguments.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Estimate {
    /// Each output file or folder and the bytes written to it.
    pub outputs: Vec<(PathBuf, u64)>,
    /// Memory needed (bytes).
    pub memory_bytes: u64,
    /// Wall time (s).
    pub run_time_s: f64,
    /// What the estimate counts ("1.0e9 rows of 31 bytes"), for the message.
    pub basis: String,
}

/// A byte count for a message: `31.0 GB`.
pub fn human_bytes(b: f64) -> String {
    let units = ["bytes", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut x = b;
    let mut k = 0;
    while x >= 1000.0 && k + 1 < units.len() {
        x /= 1000.0;
        k += 1;
    }
    if k == 0 {
        format!("{} bytes", x.round())
    } else if x < 1e4 {
        format!("{x:.1} {}", units[k])
    } else {
        format!("{} {}", fmt_sig(x, 3), units[k])
    }
}

/// A duration for a message: `3.2 h`, `41 s`.
pub fn human_duration(s: f64) -> String {
    if !s.is_finite() {
        "forever".into()
    } else if s < 120.0 {
        format!("{} s", fmt_sig(s, 2))
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 3.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s < 1e4 * 86400.0 {
        format!("{:.0} days", s / 86400.0)
    } else {
        format!("{} years", fmt_sig(s / (365.25 * 86400.0), 2))
    }
}

/// Refuse `e` if an output exceeds its file system's free space, or (unless `allow_large`)
/// the estimate exceeds [`LIMITS`]. `what` names the command (`padsim synth`).
///
/// # Errors
/// The one-line refusal, with the estimate, the limit and how to lift it.
pub fn check(what: &str, e: &Estimate, limits: &Limits, allow_large: bool) -> Result<()> {
    let basis = if e.basis.is_empty() {
        String::new()
    } else {
        format!(" ({})", e.basis)
    };
    for (path, bytes) in &e.outputs {
        // Everything this command writes to the same file system counts against its space.
        if let Some(free) = free_space(path)
            && *bytes > free
        {
            bail!(
                "{what}: {} would take about {}{basis}, but its file system has {} free",
                path.display(),
                human_bytes(*bytes as f64),
                human_bytes(free as f64)
            );
        }
    }
    if allow_large {
        return Ok(());
    }
    let total: u64 = e.outputs.iter().map(|(_, b)| *b).sum();
    if total > limits.output_bytes {
        let names: Vec<String> = e
            .outputs
            .iter()
            .map(|(p, _)| p.display().to_string())
            .collect();
        bail!(
            "{what}: {} would take about {}{basis}, more than the {} limit (--allow-large lifts it)",
            names.join(", "),
            human_bytes(total as f64),
            human_bytes(limits.output_bytes as f64)
        );
    }
    if e.memory_bytes > limits.memory_bytes {
        bail!(
            "{what}: would need about {} of memory{basis}, more than the {} limit (--allow-large \
             lifts it)",
            human_bytes(e.memory_bytes as f64),
            human_bytes(limits.memory_bytes as f64)
        );
    }
    if e.run_time_s > limits.run_time_s || e.run_time_s.is_nan() {
        bail!(
            "{what}: would run for about {}{basis}, more than the {} limit (--allow-large lifts it)",
            human_duration(e.run_time_s),
            human_duration(limits.run_time_s)
        );
    }
    Ok(())
}

/// Estimate `cmd` and [`check`] it against [`LIMITS`]. A command whose arguments cannot be
/// estimated (a scenario that does not load, say) is let through: it reports its own error.
///
/// # Errors
/// The refusal of [`check`].
pub fn preflight(cmd: &Command, allow_large: bool) -> Result<()> {
    if let Some((what, e)) = estimate(cmd) {
        check(what, &e, &LIMITS, allow_large)?;
    }
    Ok(())
}

fn cores() -> f64 {
    std::thread::available_parallelism().map_or(1, |n| n.get()) as f64
}

/// Steps of every design of `spec` (its platform and `[[compare]]` designs).
fn spec_steps(spec: &RunSpec) -> Vec<f64> {
    spec.runs()
        .iter()
        .map(|r| (r.run.duration_s / r.run.step_s).max(0.0))
        .collect()
}

/// Wall time of independent runs of `steps` each on the machine's cores.
fn runs_time_s(steps: &[f64], per_run_factor: f64) -> f64 {
    let total: f64 = steps.iter().sum::<f64>() * per_run_factor;
    let parallel = cores().min(steps.len().max(1) as f64);
    total / (STEPS_PER_S * parallel)
}

fn load_with(file: Option<&Path>, duration_s: Option<f64>) -> Option<RunSpec> {
    let mut spec = crate::run::load(file).ok()?;
    if let Some(d) = duration_s {
        spec.run.duration_s = d;
    }
    Some(spec)
}

/// The estimate of each command that can take long or write much; `None` for the others.
pub fn estimate(cmd: &Command) -> Option<(&'static str, Estimate)> {
    const REPORT_BYTES: u64 = 1 << 20;
    const FIGURE_BYTES: u64 = 1 << 19;
    const RUN_MEMORY: u64 = 64 << 20;
    match cmd {
        Command::Run(a) => {
            let spec = load_with(a.file.as_deref(), a.duration_s)?;
            let steps = spec_steps(&spec);
            let plots = if a.plots.plots { 2.0 } else { 1.0 };
            let mut e = Estimate {
                memory_bytes: RUN_MEMORY * steps.len() as u64,
                run_time_s: runs_time_s(&steps, 1.0)
                    + if a.plots.plots {
                        steps.first().copied().unwrap_or(0.0) / STEPS_PER_S
                    } else {
                        0.0
                    },
                basis: format!(
                    "{} design(s) of {} steps{}",
                    steps.len(),
                    fmt_sig(steps.iter().cloned().fold(0.0, f64::max), 3),
                    if plots > 1.0 {
                        ", one run again for the figures"
                    } else {
                        ""
                    }
                ),
                ..Estimate::default()
            };
            if let Some(dir) = &a.output {
                e.outputs
                    .push((dir.clone(), REPORT_BYTES + 8 * FIGURE_BYTES));
            }
            Some(("padsim run", e))
        }
        Command::Batch(a) => {
            let files = crate::batch::scenario_files(&a.inputs).ok()?;
            let mut steps = Vec::new();
            let mut runs = 0u64;
            for f in &files {
                let Ok(ex) = padsim_scenario::expand(f) else {
                    continue;
                };
                for r in ex.runs {
                    let mut spec = r.spec.clone();
                    if let Some(d) = a.duration_s {
                        spec.run.duration_s = d;
                    }
                    runs += 1;
                    let done = a.output.join(&r.id).join("report.json").is_file();
                    if !done {
                        steps.push(spec_steps(&spec).iter().sum::<f64>());
                    }
                }
            }
            let threads = a.jobs.map_or(cores(), |j| (j.max(1) as f64).min(cores()));
            let total: f64 = steps.iter().sum();
            let e = Estimate {
                outputs: vec![(a.output.clone(), (runs + 3) * REPORT_BYTES)],
                memory_bytes: RUN_MEMORY * threads as u64 + runs * (256 << 10),
                run_time_s: total / (STEPS_PER_S * threads.min(steps.len().max(1) as f64)),
                basis: format!(
                    "{runs} runs, {} to do, {} steps in all",
                    steps.len(),
                    fmt_sig(total, 3)
                ),
            };
            Some(("padsim batch", e))
        }
        Command::Analyze(a) => {
            let spec = load_with(a.file.as_deref(), a.duration_s)?;
            let steps = spec_steps(&spec);
            // One run per source: the six ground channels and a few disturbances per design.
            let per_design_runs = if a.simulate { 12.0 } else { 0.0 };
            let e = Estimate {
                outputs: a.json.iter().map(|p| (p.clone(), REPORT_BYTES)).collect(),
                memory_bytes: RUN_MEMORY * steps.len() as u64,
                run_time_s: runs_time_s(&steps, per_design_runs),
                basis: if a.simulate {
                    format!(
                        "--simulate: about {} one-source runs of {} steps",
                        12 * steps.len(),
                        fmt_sig(steps.iter().cloned().fold(0.0, f64::max), 3)
                    )
                } else {
                    String::new()
                },
            };
            Some(("padsim analyze", e))
        }
        Command::Plot(a) => {
            let spec = load_with(Some(&a.file), a.duration_s)?;
            let runs = matches!(
                a.kind,
                crate::plot::PlotKind::DeltaPsd | crate::plot::PlotKind::Allan
            );
            let steps = spec.run.duration_s / spec.run.step_s;
            let e = Estimate {
                outputs: vec![(a.output.clone(), FIGURE_BYTES)],
                memory_bytes: RUN_MEMORY,
                run_time_s: if runs { steps / STEPS_PER_S } else { 0.0 },
                basis: if runs {
                    format!("one run of {} steps", fmt_sig(steps, 3))
                } else {
                    String::new()
                },
            };
            Some(("padsim plot", e))
        }
        Command::Synth(a) => crate::synth::estimate(a).map(|e| ("padsim synth", e)),
        Command::Psd(a) => crate::psd::estimate(a).map(|e| ("padsim psd", e)),
        Command::Paper(a) => Some((
            "padsim paper",
            Estimate {
                outputs: a.json.iter().map(|p| (p.clone(), REPORT_BYTES)).collect(),
                memory_bytes: RUN_MEMORY * 8,
                run_time_s: 120.0,
                basis: String::new(),
            },
        )),
        Command::Merge(a) => Some((
            "padsim merge",
            Estimate {
                outputs: vec![(
                    a.output.clone(),
                    a.dirs.iter().map(|d| dir_bytes(d)).sum::<u64>(),
                )],
                ..Estimate::default()
            },
        )),
        Command::Bench(a) => match &a.what {
            crate::bench::BenchWhat::Designs(d) => Some((
                "padsim bench designs",
                Estimate {
                    outputs: [&d.json, &d.markdown]
                        .into_iter()
                        .flatten()
                        .map(|p| (p.clone(), REPORT_BYTES))
                        .chain(
                            d.update_baseline
                                .then(|| (d.baseline.clone(), REPORT_BYTES)),
                        )
                        .collect(),
                    memory_bytes: RUN_MEMORY * 8,
                    // The full bench: fourteen runs of up to 12 simulated hours.
                    run_time_s: if d.short { 60.0 } else { 600.0 },
                    basis: String::new(),
                },
            )),
        },
        Command::Validate(_) | Command::Dump(_) | Command::ListPsds | Command::List { .. } => None,
    }
}

/// Bytes of the files in `dir` and its immediate subfolders (a batch's output folder).
fn dir_bytes(dir: &Path) -> u64 {
    let mut total = 0;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    for e in entries.flatten() {
        match e.metadata() {
            Ok(m) if m.is_file() => total += m.len(),
            Ok(m) if m.is_dir() => {
                if let Ok(sub) = std::fs::read_dir(e.path()) {
                    total += sub
                        .flatten()
                        .filter_map(|s| s.metadata().ok())
                        .filter(|m| m.is_file())
                        .map(|m| m.len())
                        .sum::<u64>();
                }
            }
            _ => {}
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refusals_name_the_estimate_and_the_override() {
        let e = Estimate {
            outputs: vec![(PathBuf::from("x.csv"), 5 << 30)],
            basis: "2.0e8 rows".into(),
            ..Estimate::default()
        };
        let m = check("padsim synth", &e, &LIMITS, false)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("x.csv would take about 5.4 GB (2.0e8 rows)"),
            "{m}"
        );
        assert!(m.contains("--allow-large"), "{m}");
        check("padsim synth", &e, &LIMITS, true).unwrap();
        let huge = Estimate {
            outputs: vec![(PathBuf::from("x.csv"), u64::MAX / 2)],
            ..Estimate::default()
        };
        let m = check("padsim synth", &huge, &LIMITS, true)
            .unwrap_err()
            .to_string();
        assert!(m.contains("free"), "{m}");
        let slow = Estimate {
            run_time_s: 1e9,
            ..Estimate::default()
        };
        let m = check("padsim run", &slow, &LIMITS, false)
            .unwrap_err()
            .to_string();
        assert!(m.contains("about 32 years"), "{m}");
    }

    #[test]
    fn human_units() {
        assert_eq!(human_bytes(31.0), "31 bytes");
        assert_eq!(human_bytes(3.1e10), "31.0 GB");
        assert_eq!(human_duration(41.0), "41 s");
        assert_eq!(human_duration(3.0 * 3600.0), "3.0 h");
    }
}
