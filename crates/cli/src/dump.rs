//! `padsim dump`: a scenario as it will run, every default written out.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

/// Arguments of `padsim dump`.
#[derive(Debug, Args)]
pub struct DumpArgs {
    /// The scenario file (TOML).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
}

/// Loads and checks the scenario (`padsim_scenario::load`) and prints it as TOML with every
/// key written, defaults included and table paths resolved (`padsim_scenario::dump`): the
/// file that reproduces the run whatever the defaults become.
///
/// # Errors
/// The scenario's one-line error.
pub fn run(args: DumpArgs) -> Result<()> {
    let scenario = padsim_scenario::load(&args.file)?;
    print!("{}", padsim_scenario::dump(&scenario.spec)?);
    Ok(())
}
