//! Every shipped scenario (`scenarios/*.toml`) loads (a sweep: every run it expands into passes
//! the checks before a run), and runs for the shortest duration it accepts, every predicted
//! metric within 5 standard errors of its prediction (a shortened run: its standard errors come
//! from few degrees of freedom). Of a sweep only the first run is run here; the batch tests
//! (`tests/e2e/batch.rs`) run sweeps whole.

use padsim_testbench::{check_before_run, run};

fn shipped() -> Vec<(String, padsim_scenario::Expansion)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    entries.sort();
    entries
        .into_iter()
        .map(|p| {
            let e = padsim_scenario::expand(&p).unwrap_or_else(|e| panic!("{e}"));
            (p.file_name().unwrap().to_string_lossy().into_owned(), e)
        })
        .collect()
}

#[test]
fn every_shipped_scenario_validates_and_runs_shortened() {
    let all = shipped();
    assert!(all.len() >= 9, "{} scenarios", all.len());
    for (name, expansion) in all {
        for r in &expansion.runs {
            check_before_run(&r.spec).unwrap_or_else(|e| panic!("{name} {}: {e}", r.id));
        }
        let spec = &expansion.runs[0].spec;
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

#[test]
fn the_design_sweep_covers_every_registered_design() {
    let (_, e) = shipped()
        .into_iter()
        .find(|(n, _)| n == "sweep-designs.toml")
        .expect("scenarios/sweep-designs.toml");
    let designs: Vec<&str> = e.runs.iter().map(|r| r.spec.platform.name()).collect();
    assert_eq!(designs, padsim_platforms::Design::NAMES);
}
