//! padsim-cli: the `padsim` command line.
//!
//! Two stages, as in ripgrep: [`Cli`] holds the raw arguments parsed by clap; each command then
//! validates them into built objects (PSD models, synthesisers, run specifications) and runs.
//! Every error reaches [`main`] once, which prints it on one line (`error: …`) and returns a
//! non-zero exit code; nothing here panics on bad input.
//!
//! Commands:
//! - `padsim run`: the main job — a platform design on a site with an instrument under test,
//!   reduced by a test procedure ([`run`]).
//! - `padsim analyze`: predictions and the noise budget of a scenario ([`analyze`]).
//! - `padsim paper`: the note's quantitative results reproduced, row by row ([`paper`]).
//! - `padsim synth`: ground-motion synthesis to CSV ([`synth`]).
//! - `padsim psd`: PSD estimate of a CSV signal per 1/3-decade band beside a model ([`psd`]).
//! - `padsim list-psds`: the built-in PSD models.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod analyze;
pub mod csv;
pub mod output;
pub mod paper;
pub mod psd;
pub mod run;
pub mod synth;

/// padsim: time-domain simulator of inertial-sensor test platforms (Weinstock 1966).
#[derive(Debug, Parser)]
#[command(name = "padsim", version, long_about = None)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run platform designs on a site with a gyro under a drift test, and report the error each
    /// platform adds beside its frequency-domain prediction (the main job).
    Run(run::RunArgs),
    /// Predict a scenario's metrics and its noise budget (each source's share of each metric, per
    /// Table I band and in total) without a time-domain run; --simulate adds the one-source runs.
    Analyze(analyze::AnalyzeArgs),
    /// Reproduce the note's quantitative results (Table I, eqs. 3, 7-11, 22, 32-33, 46-49,
    /// 71-75, Figures 8, 14, 15, 17, 19): the printed value, padsim's prediction and its
    /// simulation, a verdict; and which weighting gives which Table I. Prints Markdown.
    Paper(paper::PaperArgs),
    /// Synthesise ground motion (one channel from a PSD model, or the six channels of a site) to CSV.
    Synth(synth::SynthArgs),
    /// Estimate the PSD of a CSV signal per 1/3-decade band, optionally beside a model.
    Psd(psd::PsdArgs),
    /// List the built-in PSD models.
    ListPsds,
}

/// Parse the process arguments, run the command, print any error on one line.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

/// Run one parsed command.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Analyze(a) => analyze::run(a),
        Command::Paper(a) => paper::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Psd(a) => psd::run(a),
        Command::ListPsds => {
            list_psds();
            Ok(())
        }
    }
}

/// An error and its causes on a single line: `outer: cause: root cause`.
pub fn one_line(e: &anyhow::Error) -> String {
    let s = format!("{e:#}");
    s.replace('\n', " ")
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

/// A progress bar on stderr for `total` units of work (hidden when stderr is not a terminal).
pub fn progress_bar(total: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({eta} left)")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}
