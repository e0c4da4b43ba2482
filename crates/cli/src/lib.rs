//! padsim-cli: the `padsim` command line.
//!
//! Two stages, as in ripgrep: [`Cli`] holds the raw arguments parsed by clap; each command then
//! validates them into built objects (PSD models, synthesisers, run specifications) and runs.
//! Every error reaches [`main`] once, which prints it on one line (`error: …`) and returns a
//! non-zero exit code; nothing here panics on bad input.
//!
//! Rules every command follows, whatever it is (`docs/hardening.md`): its arguments pass the
//! checks of [`args::harden`] (negative numbers are values; floats finite, durations and
//! frequencies positive; errors on one line, exit code 2); before any work its cost is
//! estimated and refused beyond the free space or [`limits::LIMITS`] ([`limits::preflight`],
//! `--allow-large` lifts the limits); every output is written whole or not at all
//! ([`output::AtomicFile`]); SIGINT/SIGTERM stop it promptly, say what was not written and exit
//! with 128 + the signal ([`interrupt`]).
//!
//! Commands:
//! - `padsim run`: the main job — a platform design on a site with an instrument under test,
//!   reduced by a test procedure ([`run`]).
//! - `padsim batch`: every run of many scenarios and sweeps, in parallel, resumable, sharded
//!   for a cluster, with summaries ([`batch`], [`summary`]); `padsim merge` joins the shards
//!   ([`merge`]).
//! - `padsim bench designs`: the design regression bench against committed baselines, and
//!   the designs' ranking ([`bench`]).
//! - `padsim analyze`: predictions and the noise budget of a scenario ([`analyze`]).
//! - `padsim plot`: a scenario's figures as PNG or SVG: δ PSD, Bode, noise budget, Allan
//!   deviation, Table I ([`plot`]).
//! - `padsim paper`: the note's quantitative results reproduced, row by row ([`paper`]).
//! - `padsim synth`: ground-motion synthesis to CSV ([`synth`]).
//! - `padsim psd`: PSD estimate of a CSV signal per 1/3-decade band beside a model ([`psd`]).
//! - `padsim validate`: check scenario files ([`validate`]).
//! - `padsim dump`: a scenario with every default written out, or the runs a sweep expands
//!   into ([`dump`]).
//! - `padsim list-psds`: the built-in PSD models.
//! - `padsim list designs|instruments|procedures|sites|psds`: what a scenario can name, from the
//!   registries.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod agreement;
pub mod analyze;
pub mod args;
pub mod batch;
pub mod bench;
pub mod csv;
pub mod dump;
pub mod interrupt;
pub mod limits;
pub mod merge;
pub mod output;
pub mod paper;
pub mod plot;
pub mod psd;
pub mod run;
pub mod runlog;
pub mod summary;
pub mod synth;
pub mod validate;

/// padsim: time-domain simulator of inertial-sensor test platforms (Weinstock 1966).
#[derive(Debug, Parser)]
#[command(name = "padsim", version, long_about = None)]
pub struct Cli {
    /// Lift the documented limits on a command's output size (4 GiB), memory (4 GiB) and
    /// estimated run time (2 h); the free space of the output's file system still applies.
    #[arg(long, global = true)]
    pub allow_large: bool,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// The command line as padsim parses it: clap's, with every command's arguments under the
    /// rules of [`args::harden`].
    pub fn hardened() -> clap::Command {
        args::harden(<Cli as clap::CommandFactory>::command())
    }

    /// Parse `argv` (the program name first) under [`Cli::hardened`].
    ///
    /// # Errors
    /// clap's error (a bad value, an unknown option; or a help request).
    pub fn try_parse_args<I, T>(argv: I) -> Result<Cli, clap::Error>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let matches = Cli::hardened().try_get_matches_from(argv)?;
        <Cli as clap::FromArgMatches>::from_arg_matches(&matches)
    }
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run platform designs on a site with a gyro under a drift test, and report the error each
    /// platform adds beside its frequency-domain prediction (the main job).
    Run(run::RunArgs),
    /// Run many scenarios and every run of their sweeps in parallel (resumable, shardable for
    /// Slurm arrays and Kubernetes indexed Jobs), each run's report under DIR/<run id>/, and
    /// DIR/summary.{csv,json,md}.
    Batch(batch::BatchArgs),
    /// Combine the output folders of a batch's shards into the folder the whole batch would
    /// have written (the same summaries, byte for byte).
    Merge(merge::MergeArgs),
    /// Regression benches: `padsim bench designs` runs every design under the standard
    /// procedures against committed baselines, and ranks the designs on the same run.
    Bench(bench::BenchArgs),
    /// Predict a scenario's metrics and its noise budget (each source's share of each metric, per
    /// Table I band and in total) without a time-domain run; --simulate adds the one-source runs.
    Analyze(analyze::AnalyzeArgs),
    /// Draw a scenario's figure as PNG or SVG (by OUT's extension): delta-psd, bode, budget,
    /// allan, table-one.
    Plot(plot::PlotArgs),
    /// Reproduce the note's quantitative results (Table I, eqs. 3, 7-11, 22, 32-33, 46-49,
    /// 71-75, Figures 8, 14, 15, 17, 19): the printed value, padsim's prediction and its
    /// simulation, a verdict; and which weighting gives which Table I. Prints Markdown.
    Paper(paper::PaperArgs),
    /// Synthesise ground motion (one channel from a PSD model, or the six channels of a site) to CSV.
    Synth(synth::SynthArgs),
    /// Estimate the PSD of a CSV signal per 1/3-decade band, optionally beside a model.
    Psd(psd::PsdArgs),
    /// Check scenario files (strictly: unknown keys, bad values, the run's numerics) without
    /// running them; prints `FILE: ok` or the file's one-line error for each.
    Validate(validate::ValidateArgs),
    /// Print a scenario as it will run: TOML with every default written out (--expand: the
    /// runs of its sweep; --run ID: one of them).
    Dump(dump::DumpArgs),
    /// List the built-in PSD models.
    ListPsds,
    /// List what a scenario can name: the platform designs, instruments, procedures and sites,
    /// each with its one-line description (from their registries).
    List {
        /// What to list.
        #[arg(value_enum)]
        what: ListWhat,
    },
}

/// What `padsim list` lists.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ListWhat {
    /// Platform designs (`[platform] name = …`).
    Designs,
    /// Instruments under test (`[instrument] name = …`).
    Instruments,
    /// Test procedures (`[[procedure]] name = …`).
    Procedures,
    /// Built-in sites (`[site] name = …`).
    Sites,
    /// Built-in PSD models (`[site.channels.*] psd = …`).
    Psds,
}

/// Parse the process arguments, run the command, print any error on one line. Exit codes: 0
/// done, 1 refused or failed, 2 bad arguments, 128 + N stopped by signal N.
pub fn main() -> ExitCode {
    if let Err(e) = interrupt::install() {
        eprintln!("error: cannot install the SIGINT/SIGTERM handlers: {e}");
        return ExitCode::FAILURE;
    }
    let cli = match Cli::try_parse_args(std::env::args_os()) {
        Ok(cli) => cli,
        Err(e) => match args::one_line_clap_error(&e) {
            Some(line) => {
                eprintln!("{line}");
                return ExitCode::from(2);
            }
            None => {
                // Help and version (0); help shown for a missing command (2).
                let _ = e.print();
                return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
            }
        },
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(i) = e.downcast_ref::<interrupt::Interrupted>() {
                interrupt::exit_now(i.signal);
            }
            if let Err(i) = interrupt::check() {
                interrupt::exit_now(i.signal);
            }
            if e.downcast_ref::<Reported>().is_none() {
                eprintln!("error: {}", one_line(&e));
            }
            ExitCode::FAILURE
        }
    }
}

/// Run one parsed command, after its [`limits::preflight`].
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    limits::preflight(&cli.command, cli.allow_large)?;
    match cli.command {
        Command::Run(a) => {
            let d = a.duration_s;
            duration_context(run::run(a), d)
        }
        Command::Batch(a) => batch::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Analyze(a) => {
            let d = a.duration_s;
            duration_context(analyze::run(a), d)
        }
        Command::Plot(a) => {
            let d = a.duration_s;
            duration_context(plot::run(a), d)
        }
        Command::Paper(a) => paper::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Psd(a) => psd::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Dump(a) => dump::run(a),
        Command::List { what } => {
            match what {
                ListWhat::Designs => list_entries(padsim_platforms::Design::ENTRIES),
                ListWhat::Instruments => list_entries(padsim_testbench::Instrument::ENTRIES),
                ListWhat::Procedures => list_entries(padsim_testbench::Procedure::ENTRIES),
                ListWhat::Sites => {
                    for name in padsim_ground::Site::builtin_names() {
                        println!("{name}");
                    }
                }
                ListWhat::Psds => list_psds(),
            }
            Ok(())
        }
        Command::ListPsds => {
            list_psds();
            Ok(())
        }
    }
}

/// An error about `run.duration_s` when `--duration-s` set it names the option typed:
/// `--duration-s 1 (sets run.duration_s): …`.
fn duration_context(r: anyhow::Result<()>, duration_s: Option<f64>) -> anyhow::Result<()> {
    match (r, duration_s) {
        (Err(e), Some(d)) if format!("{e:#}").contains("run.duration_s") => {
            Err(e.context(format!(
                "--duration-s {} (sets run.duration_s)",
                output::fmt_sig(d, 6)
            )))
        }
        (r, _) => r,
    }
}

/// A batch command's failure whose every item was already reported on its own line: [`main`]
/// prints nothing more, only the exit code says so.
#[derive(Debug)]
pub struct Reported {
    /// How many items failed.
    pub failed: usize,
    /// How many there were.
    pub total: usize,
    /// What an item is (e.g. "scenario").
    pub what: &'static str,
}

impl std::fmt::Display for Reported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} of {} {}s failed", self.failed, self.total, self.what)
    }
}

impl std::error::Error for Reported {}

/// An error and its causes on a single line: `outer: cause: root cause`.
pub fn one_line(e: &anyhow::Error) -> String {
    let s = format!("{e:#}");
    s.replace('\n', " ")
}

fn list_entries(entries: &[(&str, &str)]) {
    let w = entries.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, desc) in entries {
        println!("{name:<w$}  {desc}");
    }
}

fn list_psds() {
    println!("{:<28} {:<10} description", "name", "unit");
    for name in padsim_spectra::builtin_names() {
        let unit = padsim_spectra::builtin(name)
            .map(|p| p.unit().symbol)
            .unwrap_or_default();
        let desc = padsim_spectra::builtin_description(name).unwrap_or("");
        println!("{name:<28} {unit:<10} {desc}");
    }
}

/// How often a command whose stderr is not a terminal prints its one-line progress.
pub const PROGRESS_LINE_INTERVAL: std::time::Duration = std::time::Duration::from_secs(30);

/// A progress bar on stderr for `total` units of work. On a terminal, a bar with the ETA; when
/// stderr is not a terminal (a log, a batch job), one line every [`PROGRESS_LINE_INTERVAL`]:
/// `simulating: 42 % (3.6e6 of 8.6e6), 1.2e5 per s, about 31 s left`, until the bar is
/// finished or dropped.
pub fn progress_bar(total: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({eta} left)")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    lines_when_not_a_terminal(&bar, true);
    bar
}

/// Where stderr is not a terminal (a log, a batch job), a thread prints one line about `bar`
/// every [`PROGRESS_LINE_INTERVAL`] until it is finished or dropped: its message, the percentage
/// done, with `counts` the position and length and their rate, and the time left.
pub fn lines_when_not_a_terminal(bar: &indicatif::ProgressBar, counts: bool) {
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return;
    }
    let weak = bar.downgrade();
    let started = std::time::Instant::now();
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(PROGRESS_LINE_INTERVAL);
            let Some(b) = weak.upgrade() else { return };
            if b.is_finished() {
                return;
            }
            let (pos, len) = (b.position(), b.length().unwrap_or(0).max(1));
            let rate = pos as f64 / started.elapsed().as_secs_f64().max(1e-9);
            let left = if rate > 0.0 {
                limits::human_duration((len.saturating_sub(pos)) as f64 / rate)
            } else {
                "unknown time".into()
            };
            let pct = 100.0 * pos as f64 / len as f64;
            if counts {
                eprintln!(
                    "{}: {pct:.0} % ({} of {}), {} per s, about {left} left",
                    b.message(),
                    output::fmt_sig(pos as f64, 3),
                    output::fmt_sig(len as f64, 3),
                    output::fmt_sig(rate, 3)
                );
            } else {
                eprintln!("{}: {pct:.0} %, about {left} left", b.message());
            }
        }
    });
}
