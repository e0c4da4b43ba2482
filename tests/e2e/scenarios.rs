//! Every shipped scenario (`scenarios/*.toml`) parses, passes the checks before a run, and runs
//! for the shortest duration it accepts, every predicted metric within 5 standard errors of its
//! prediction (a shortened run: its standard errors come from few degrees of freedom).

use padsim_testbench::{RunSpec, check_before_run, run};

fn shipped() -> Vec<(String, RunSpec)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut out = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    entries.sort();
    for p in entries {
        let text = std::fs::read_to_string(&p).unwrap();
        let spec: RunSpec =
            toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        out.push((p.file_name().unwrap().to_string_lossy().into_owned(), spec));
    }
    out
}

#[test]
fn every_shipped_scenario_validates_and_runs_shortened() {
    let all = shipped();
    assert!(all.len() >= 7, "{} scenarios", all.len());
    for (name, spec) in all {
        check_before_run(&spec).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut short = spec.clone();
        short.run.duration_s = spec.min_duration_s() * 1.01;
        for r in short.runs() {
            let report = run(&r).unwrap_or_else(|e| panic!("{name}: {e}"));
            for m in &report.metrics {
                assert!(m.simulated.is_finite(), "{name}: {m:?}");
                if let Some(z) = m.z_score() {
                    println!("{name} {}: {} z {z:+.2}", report.metadata.design, m.name);
                    assert!(z.abs() <= 5.0, "{name} {}: {m:?}", report.metadata.design);
                }
            }
        }
    }
}
