//! `padsim validate` and `padsim dump` through the library: a batch failure is already
//! reported (no second line), a bad scenario is one line naming the file, a dump is a scenario.

use std::path::PathBuf;

use clap::Parser;
use padsim_cli::{Cli, Reported, dispatch, one_line};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-cli-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn cli(args: &[&str]) -> Cli {
    Cli::try_parse_from(std::iter::once("padsim").chain(args.iter().copied())).unwrap()
}

#[test]
fn validate_reports_each_failure_itself_and_counts_them() {
    let good = tmp("good.toml");
    std::fs::write(&good, "[run]\nseed = 3\n").unwrap();
    let bad = tmp("bad.toml");
    std::fs::write(&bad, "[run]\nstep_s = 0\n").unwrap();
    let (g, b) = (good.to_str().unwrap(), bad.to_str().unwrap());
    assert!(dispatch(cli(&["validate", g, g])).is_ok());
    let e = dispatch(cli(&["validate", g, b, b])).unwrap_err();
    let r = e
        .downcast_ref::<Reported>()
        .expect("a Reported error: printed already");
    assert_eq!((r.failed, r.total), (2, 3));
    assert_eq!(e.to_string(), "2 of 3 scenarios failed");
}

#[test]
fn validate_needs_a_file() {
    assert!(Cli::try_parse_from(["padsim", "validate"]).is_err());
}

#[test]
fn dump_of_a_bad_scenario_is_its_one_line_error() {
    let bad = tmp("misspelt.toml");
    std::fs::write(&bad, "[site]\nlatitude = 10.0\n").unwrap();
    let e = one_line(&dispatch(cli(&["dump", bad.to_str().unwrap()])).unwrap_err());
    assert!(
        e.starts_with(&format!(
            "{}:2:1: site.latitude: unknown key",
            bad.display()
        )),
        "{e}"
    );
    assert!(e.ends_with("did you mean `latitude_deg`?"), "{e}");
    let e = one_line(&dispatch(cli(&["dump", tmp("absent.toml").to_str().unwrap()])).unwrap_err());
    assert!(e.ends_with("absent.toml: no such file"), "{e}");
}

#[test]
fn dump_of_a_good_scenario_succeeds() {
    let good = tmp("dump-me.toml");
    std::fs::write(&good, "[platform]\nname = \"bare-floor\"\n").unwrap();
    dispatch(cli(&["dump", good.to_str().unwrap()])).unwrap();
}
