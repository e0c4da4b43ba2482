//! The help text says what padsim is (the doc comment of `Cli`, not the crate's description).

use clap::CommandFactory;
use padsim_cli::Cli;

#[test]
fn top_level_help_names_the_simulator() {
    let about = Cli::command()
        .get_about()
        .map(|s| s.to_string())
        .unwrap_or_default();
    assert!(
        about.contains("time-domain simulator of inertial-sensor test platforms"),
        "{about}"
    );
}

#[test]
fn default_scenario_is_the_testbench_default_with_the_bare_floor_beside() {
    let spec = padsim_cli::run::load(None).unwrap();
    let want = padsim_testbench::RunSpec {
        compare: vec![padsim_platforms::Design::named("bare-floor").unwrap()],
        ..Default::default()
    };
    assert_eq!(spec, want);
    let names: Vec<&str> = spec.runs().iter().map(|s| s.platform.name()).collect();
    assert_eq!(names, ["mit-level-vial", "bare-floor"]);
}

#[test]
fn list_commands_come_from_the_registries() {
    use clap::Parser;
    for what in ["designs", "instruments", "procedures", "sites", "psds"] {
        let cli = Cli::try_parse_from(["padsim", "list", what]).unwrap();
        padsim_cli::dispatch(cli).unwrap();
    }
    assert!(Cli::try_parse_from(["padsim", "list", "platforms"]).is_err());
    assert_eq!(
        padsim_platforms::Design::NAMES.len(),
        padsim_platforms::Design::ENTRIES.len()
    );
}
