//! `padsim bench designs [--short] [--update-baseline] [--set DESIGN:KEY=VALUE]... [--json OUT]
//! [--markdown OUT]`: the design regression bench (`padsim_bench`) — every registered design
//! on the reference site with one seed, under the standard procedures, compared with the
//! committed baselines (`benches/baselines/designs.json`), and the designs' ranking on that
//! same run.
//!
//! Prints the ranking (every metric per design, simulated ± std_error (predicted), the bare
//! floor first; per design its Table I bands against the bare floor), the comparison with the
//! baseline (the values beyond their tolerance as a table of old, new, change and tolerance,
//! then one line of counts), and the run times (simulated seconds per wall second). Exits
//! non-zero if a value moved beyond its tolerance. `--update-baseline` rewrites the length's
//! section of the baseline file atomically and lists what moved instead of failing.
//! `cargo bench --bench designs [-- ARGS]` runs the same command.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use padsim_bench::{
    BaselineFile, BenchConfig, BenchProgress, BenchReport, Comparison, Length, Override, Ranking,
    check_table, compare, summary,
};
use serde::Serialize;

use crate::output::{check_file_writable, print_stdout, write_atomic};

/// Arguments of `padsim bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// What to bench.
    #[command(subcommand)]
    pub what: BenchWhat,
}

/// The benches.
#[derive(Debug, Subcommand)]
pub enum BenchWhat {
    /// Every registered design on the reference site with one seed (the same ground for all), at
    /// its shipped scenario's step: the gyro drift test (tau = 10 s, 30 s, 10 min, 30 min), the
    /// accelerometer block average (T = 5 s, 50 s) and the platform error per axis, compared
    /// with the committed baseline; prints the designs' ranking on the same run.
    Designs(DesignsArgs),
}

/// Arguments of `padsim bench designs`.
#[derive(Debug, Args)]
pub struct DesignsArgs {
    /// The shortened bench (well under a minute; what CI runs): 3000 s of warm-up, then 1000 s
    /// of the gyro (drift test at tau = 10 s and 30 s only) and 3300 s of the accelerometer;
    /// compared with the baseline's `short` section.
    #[arg(long)]
    pub short: bool,
    /// Rewrite this length's section of the baseline file from this run (atomically) and list
    /// what moved, instead of failing on it. Not with --set or --design.
    #[arg(long)]
    pub update_baseline: bool,
    /// The baseline file.
    #[arg(
        long,
        value_name = "FILE",
        default_value = "benches/baselines/designs.json"
    )]
    pub baseline: PathBuf,
    /// The folder of the designs' shipped scenarios (`<design>.toml` each: its parameters and
    /// step).
    #[arg(long, value_name = "DIR", default_value = "scenarios")]
    pub scenarios: PathBuf,
    /// Change a key of one design's scenario before it is loaded, e.g.
    /// `mit-level-vial:platform.params.loop_gain_per_s=0.2` (the value in TOML). Only the
    /// design (`platform.…`) and its numerics (`run.step_s`, `run.integrator`,
    /// `run.ground_rate_hz`, `run.max_pole_error`) are taken from a scenario. Repeatable.
    #[arg(long = "set", value_name = "DESIGN:KEY=VALUE")]
    pub set: Vec<String>,
    /// Run only this design (repeatable); its baseline entries are compared, the others not.
    #[arg(long = "design", value_name = "NAME")]
    pub designs: Vec<String>,
    /// Also write the results, the ranking and the comparison as JSON to this file.
    #[arg(long, value_name = "OUT")]
    pub json: Option<PathBuf>,
    /// Also write the ranking as Markdown (with the command that made it) to this file.
    #[arg(long, value_name = "OUT")]
    pub markdown: Option<PathBuf>,
    /// Runs at once (threads). Default: the machine's cores.
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// No progress bar (it is also off when stderr is not a terminal).
    #[arg(short, long)]
    pub quiet: bool,
}

/// Run `padsim bench`.
pub fn run(a: BenchArgs) -> Result<()> {
    match a.what {
        BenchWhat::Designs(d) => designs(d),
    }
}

/// A progress bar over the bench's integrator steps.
struct Bar(indicatif::ProgressBar);

impl BenchProgress for Bar {
    fn total(&self, steps: u64) {
        self.0.set_length(steps);
    }
    fn advance(&self, steps: u64) {
        self.0.inc(steps);
    }
}

/// What `--json` writes.
#[derive(Serialize)]
struct JsonOut<'a> {
    report: &'a BenchReport,
    ranking: &'a Ranking,
    comparison: Option<&'a Comparison>,
}

/// The command line that reproduces this run (for the Markdown).
fn command_line(a: &DesignsArgs) -> String {
    let mut s = String::from("padsim bench designs");
    if a.short {
        s.push_str(" --short");
    }
    for d in &a.designs {
        s.push_str(&format!(" --design {d}"));
    }
    for o in &a.set {
        s.push_str(&format!(" --set {o}"));
    }
    if let Some(m) = &a.markdown {
        s.push_str(&format!(" --markdown {}", m.display()));
    }
    s
}

fn designs(a: DesignsArgs) -> Result<()> {
    let length = if a.short { Length::Short } else { Length::Full };
    let overrides: Vec<Override> = a
        .set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<_, _>>()?;
    if a.update_baseline && !(overrides.is_empty() && a.designs.is_empty()) {
        bail!(
            "--update-baseline rewrites the baseline of every design as shipped: not with --set \
             or --design"
        );
    }
    if a.jobs == Some(0) {
        bail!("-j/--jobs: expected at least 1 thread, got 0");
    }
    let config = BenchConfig {
        length,
        scenarios_dir: a.scenarios.clone(),
        overrides,
        designs: a.designs.clone(),
        threads: a.jobs.unwrap_or(0),
    };
    config.design_names()?;
    for out in [&a.json, &a.markdown].into_iter().flatten() {
        check_file_writable(out)?;
    }
    let file = BaselineFile::load(&a.baseline)?;
    if a.update_baseline {
        check_file_writable(&a.baseline)?;
    } else {
        let Some(f) = &file else {
            bail!(
                "{}: no such file: make the baseline with `padsim bench designs{} \
                 --update-baseline`",
                a.baseline.display(),
                if a.short { " --short" } else { "" }
            );
        };
        if f.section(length).is_none() {
            bail!(
                "{}: has no `{}` section: make it with `padsim bench designs{} --update-baseline`",
                a.baseline.display(),
                length.section(),
                if a.short { " --short" } else { "" }
            );
        }
    }

    let bar = crate::progress_bar(0, &format!("bench designs ({})", length.section()));
    if a.quiet {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let report = padsim_bench::run(&config, &Bar(bar.clone()));
    bar.finish_and_clear();
    let report = report?;
    let ranking = Ranking::of(&report);
    let section = file.as_ref().and_then(|f| f.section(length));
    let comparison = section.map(|s| compare(&report, s, config.all_designs()));

    let mut out = format!(
        "padsim bench designs ({}): {} design(s), seed {}, padsim {}{}\n",
        length.section(),
        report.designs.len(),
        report.seed,
        report.padsim_version,
        report
            .git_revision
            .as_deref()
            .map_or(String::new(), |r| format!(" at {r}"))
    );
    for r in &report.runs {
        out.push_str(&format!(
            "  {} run: {} s ({} s warm-up)\n",
            r.label, r.duration_s, r.warmup_s
        ));
    }
    out.push('\n');
    out.push_str(&ranking.to_text());
    out.push_str("\nrun times (all runs on a pool of threads: each is one core's time):\n");
    let headers: Vec<String> = [
        "design",
        "run",
        "simulated s",
        "wall s",
        "simulated s / wall s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = report
        .designs
        .iter()
        .flat_map(|d| {
            d.timing.iter().map(move |t| {
                vec![
                    d.name().to_string(),
                    t.label.clone(),
                    format!("{:.0}", t.simulated_s),
                    format!("{:.2}", t.wall_s),
                    format!("{:.0}", t.simulated_s / t.wall_s),
                ]
            })
        })
        .collect();
    out.push_str(&padsim_bench::text::plain(&headers, &rows));
    out.push('\n');
    match &comparison {
        Some(c) => {
            out.push_str(&format!(
                "against {} (section `{}`, made at {}):\n",
                a.baseline.display(),
                length.section(),
                section
                    .and_then(|s| s.git_revision.clone())
                    .unwrap_or_else(|| "an unknown revision".into())
            ));
            out.push_str(&summary(c));
        }
        None => out.push_str(&format!(
            "no `{}` section in {} yet: nothing to compare with\n",
            length.section(),
            a.baseline.display()
        )),
    }

    if let Some(path) = &a.json {
        let json = JsonOut {
            report: &report,
            ranking: &ranking,
            comparison: comparison.as_ref(),
        };
        let mut text =
            serde_json::to_string_pretty(&json).context("cannot serialise the results")?;
        text.push('\n');
        write_atomic(path, text.as_bytes())?;
    }
    if let Some(path) = &a.markdown {
        let text = format!(
            "<!-- made by `{}` (padsim {}{}, seed {}; {}) -->\n\n{}",
            command_line(&a),
            report.padsim_version,
            report
                .git_revision
                .as_deref()
                .map_or(String::new(), |r| format!(" at {r}")),
            report.seed,
            report
                .runs
                .iter()
                .map(|r| format!(
                    "{} run {} s, {} s warm-up",
                    r.label, r.duration_s, r.warmup_s
                ))
                .collect::<Vec<_>>()
                .join(", "),
            ranking.to_markdown()
        );
        write_atomic(path, text.as_bytes())?;
    }

    if a.update_baseline {
        let mut f = file.unwrap_or_default();
        f.update(&report);
        write_atomic(&a.baseline, f.to_text().as_bytes())?;
        match &comparison {
            Some(c) => {
                let moved = c.moved();
                if moved.is_empty() {
                    out.push_str("\nnothing moved.\n");
                } else {
                    out.push_str(&format!("\nwhat moved ({} value(s)):\n", moved.len()));
                    out.push_str(&check_table(&moved));
                }
            }
            None => out.push_str("\na new section.\n"),
        }
        out.push_str(&format!(
            "wrote section `{}` of {}\n",
            length.section(),
            a.baseline.display()
        ));
        return print_stdout(&out);
    }
    print_stdout(&out)?;
    let c = comparison.expect("a baseline section was checked to exist");
    if !c.passed() {
        bail!(
            "the design bench failed: {} value(s) beyond their tolerance, {} problem(s) (the \
             table above; --update-baseline after an intended change)",
            c.failures().len(),
            c.problems.len()
        );
    }
    Ok(())
}
