//! `padsim validate`: check scenario files without running them.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use crate::Reported;

/// Arguments of `padsim validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Scenario files (TOML) to check; each is reported on its own line.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
}

/// Checks every file as `padsim run` (or, for a `[sweep]`, `padsim batch`) would before
/// running it (`padsim_scenario::expand`: every run of a sweep): prints `FILE: ok` (`FILE: ok
/// (N runs)` for a sweep) on stdout for a good one and the one-line error on stderr for a bad
/// one, goes on to the next either way, and fails if any failed.
///
/// # Errors
/// [`Reported`] when at least one file failed (every failure is already printed).
pub fn run(args: ValidateArgs) -> Result<()> {
    let mut failed = 0;
    for file in &args.files {
        match padsim_scenario::expand(file) {
            Ok(e) if e.swept => println!("{}: ok ({} runs)", file.display(), e.runs.len()),
            Ok(_) => println!("{}: ok", file.display()),
            Err(e) => {
                failed += 1;
                eprintln!("error: {}", crate::one_line(&anyhow::Error::new(e)));
            }
        }
    }
    if failed > 0 {
        return Err(Reported {
            failed,
            total: args.files.len(),
            what: "scenario",
        }
        .into());
    }
    Ok(())
}
