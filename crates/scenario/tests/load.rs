//! Loading scenarios: the embedded default, the shipped files, table paths, the dump.

use std::path::{Path, PathBuf};

use padsim_platforms::Design;
use padsim_scenario::{
    DEFAULT_SCENARIO, RunSpec, ScenarioError, default_scenario, dump, load, parse,
};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-scenario-load-{}", std::process::id()));
    let d = dir.join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_embedded_default_is_the_file_and_the_default_job() {
    let file = std::fs::read_to_string(repo().join("scenarios/default.toml")).unwrap();
    assert_eq!(DEFAULT_SCENARIO, file);
    let want = RunSpec {
        compare: vec![Design::by_name("bare-floor").unwrap()],
        ..RunSpec::default()
    };
    let s = default_scenario();
    assert_eq!(s.spec, want);
    assert_eq!(s.source_path, None);
    assert_eq!(s.text, DEFAULT_SCENARIO);
    assert_eq!(
        load(repo().join("scenarios/default.toml")).unwrap().spec,
        want
    );
}

#[test]
fn every_shipped_scenario_loads_and_its_dump_is_a_fixed_point() {
    let mut n = 0;
    for entry in std::fs::read_dir(repo().join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        n += 1;
        // A sweep is refused by `load` and taken by `expand`: each of its runs dumps to a
        // scenario of its own.
        let e = padsim_scenario::expand(&path).unwrap_or_else(|e| panic!("{e}"));
        if e.swept {
            let refused = load(&path).unwrap_err().to_string();
            assert!(
                refused.contains(": sweep: this scenario has a [sweep]"),
                "{refused}"
            );
        } else {
            assert_eq!(load(&path).unwrap().spec, e.runs[0].spec);
        }
        for r in &e.runs {
            let once = dump(&r.spec).unwrap();
            let back = parse(&once, &path).unwrap_or_else(|e| panic!("{e}\n{once}"));
            assert_eq!(back.spec, r.spec, "{} {}", path.display(), r.id);
            assert_eq!(
                dump(&back.spec).unwrap(),
                once,
                "{} {}",
                path.display(),
                r.id
            );
        }
    }
    assert!(n >= 1);
}

#[test]
fn the_dump_writes_every_default_in_schema_order() {
    let s = parse("[run]\nseed = 2\n", Path::new("x.toml")).unwrap();
    let text = dump(&s.spec).unwrap();
    for key in [
        "duration_s = 86400.0",
        "warmup_s = 600.0",
        "step_s = 0.01",
        "integrator = \"rk4\"",
        "seed = 2",
        "ground_rate_hz = 100.0",
        "max_pole_error = 0.01",
        "latitude_deg = 42.4",
        "enabled = true",
        "exaggeration = 3600.0",
    ] {
        assert!(text.contains(key), "`{key}` missing from:\n{text}");
    }
    let order: Vec<usize> = [
        "[run]",
        "[site]",
        "[platform]",
        "[instrument]",
        "[[procedure]]",
        "[log]",
    ]
    .iter()
    .map(|h| {
        text.find(&format!("\n{h}\n"))
            .or_else(|| text.starts_with(&format!("{h}\n")).then_some(0))
            .unwrap_or_else(|| panic!("{h} missing:\n{text}"))
    })
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}\n{text}");
    // Deterministic.
    assert_eq!(dump(&s.spec).unwrap(), text);
}

#[test]
fn table_paths_are_relative_to_the_scenario_file() {
    let dir = scratch("tables");
    std::fs::write(
        dir.join("tilt.csv"),
        "frequency_hz,value\n1e-6,1e-9\n10,1e-20\n",
    )
    .unwrap();
    let text = "[site]\nname = \"reference\"\n\n[site.channels.tilt_x]\ntable = \"tilt.csv\"\nunit = \"rad\"\n";
    let file = dir.join("s.toml");
    std::fs::write(&file, text).unwrap();
    let s = load(&file).unwrap();
    let resolved = s
        .spec
        .site
        .channels
        .tilt_x
        .as_ref()
        .unwrap()
        .table
        .clone()
        .unwrap();
    assert_eq!(
        resolved,
        std::fs::canonicalize(dir.join("tilt.csv")).unwrap()
    );

    // The same text elsewhere: the table is looked for beside that file.
    let elsewhere = scratch("elsewhere").join("s.toml");
    let e = parse(text, &elsewhere).unwrap_err().to_string();
    let want = format!(
        "{}:5:1: site.channels.tilt_x.table: PSD table file ",
        elsewhere.display()
    );
    assert!(e.starts_with(&want), "{e}");
    assert!(e.contains("tilt.csv not found"), "{e}");

    // A broken table is named with its own line.
    std::fs::write(
        dir.join("tilt.csv"),
        "frequency_hz,value\n1,1e-9\n0.5,1e-9\n",
    )
    .unwrap();
    let e = load(&file).unwrap_err().to_string();
    assert!(
        e.contains("s.toml:5:1: site.channels.tilt_x.table: PSD table"),
        "{e}"
    );
    assert!(e.contains("line 3"), "{e}");
}

#[test]
fn check_errors_point_at_the_key_or_its_table() {
    // Written key: its line.
    let e = parse("[site]\n\nlatitude_deg = 100.0\n", Path::new("a.toml")).unwrap_err();
    let at = e.located().unwrap();
    assert_eq!(
        (at.line, at.col, at.key.as_deref()),
        (3, 1, Some("site.latitude_deg"))
    );
    // A check on a key left at its default: the table's header.
    let e = parse("# x\n[run]\nwarmup_s = 90000.0\n", Path::new("a.toml")).unwrap_err();
    let at = e.located().unwrap();
    assert_eq!(at.key.as_deref(), Some("run.duration_s"), "{e}");
    assert_eq!((at.line, at.col), (2, 1), "{e}");
}

#[test]
fn error_kinds_are_distinguished() {
    assert!(matches!(
        parse("", Path::new("e.toml")),
        Err(ScenarioError::Empty { .. })
    ));
    assert!(matches!(
        parse("[run\n", Path::new("e.toml")),
        Err(ScenarioError::At(_))
    ));
    assert!(matches!(
        load(repo().join("no-such-scenario.toml")),
        Err(ScenarioError::NotFound { .. })
    ));
}

#[test]
fn every_u64_seed_round_trips() {
    let mut spec = RunSpec::default();
    for seed in [0, 1, i64::MAX as u64, u64::MAX] {
        spec.run.seed = seed;
        let text = dump(&spec).unwrap();
        assert_eq!(parse(&text, Path::new("s.toml")).unwrap().spec, spec);
    }
}
