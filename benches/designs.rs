//! The design regression bench as a cargo bench: `cargo bench --bench designs [-- ARGS]` runs
//! `padsim bench designs ARGS` (the same engine, `padsim_bench`, through the same command,
//! `padsim_cli::bench`) from the repository root, so the baseline and scenarios are found
//! wherever cargo is started. ARGS are the command's (`--short`, `--update-baseline`,
//! `--set DESIGN:KEY=VALUE`, `--json OUT`, …). Exits non-zero when the bench fails.
//!
//! ```sh
//! cargo bench --bench designs                       # the full bench (a few minutes)
//! cargo bench --bench designs -- --short            # the shortened one CI runs in a test
//! cargo bench --bench designs -- --update-baseline  # after an intended change
//! ```

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // cargo passes `--bench` to a harness-less bench; `cargo test --benches` passes no
    // `--bench` and expects a quick exit.
    let args: Vec<String> = std::env::args().skip(1).collect();
    if !args.iter().any(|a| a == "--bench") {
        println!("designs bench: run it with `cargo bench --bench designs`");
        return ExitCode::SUCCESS;
    }
    if let Err(e) = std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")) {
        eprintln!("error: cannot enter the repository root: {e}");
        return ExitCode::FAILURE;
    }
    let argv = ["padsim", "bench", "designs"]
        .into_iter()
        .map(String::from)
        .chain(args.into_iter().filter(|a| a != "--bench"));
    let cli = match padsim_cli::Cli::try_parse_from(argv) {
        Ok(c) => c,
        Err(e) => e.exit(),
    };
    match padsim_cli::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", padsim_cli::one_line(&e));
            ExitCode::FAILURE
        }
    }
}
