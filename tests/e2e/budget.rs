//! The noise budget: each source's predicted share, and the time-domain runs with one source on
//! (`run.sources`), whose shares add in quadrature to the full run within statistical error.

use padsim_platforms::Design;
use padsim_testbench::{Instrument, Procedure, RunSpec, budget, run};

/// An hour of the MIT platform with a gyro whose ARW and RRW are on.
fn spec() -> RunSpec {
    let mut s = RunSpec {
        platform: Design::named("mit-level-vial").unwrap(),
        procedure: vec![
            Procedure::GyroDriftFilter(Default::default()),
            Procedure::PlatformError(Default::default()),
        ],
        ..Default::default()
    };
    let Instrument::Gyro(g) = &mut s.instrument else {
        unreachable!("the default instrument")
    };
    g.sensor.arw_deg_per_sqrt_hr = 0.003;
    g.sensor.rrw_deg_per_hr_per_sqrt_hr = 0.01;
    s.run.duration_s = 3600.0 + 300.0;
    s.run.warmup_s = 300.0;
    s
}

#[test]
fn predicted_shares_add_in_quadrature_to_the_prediction() {
    let b = budget(&spec()).unwrap();
    assert_eq!(b.sources.len(), 8, "{:?}", b.sources);
    for m in &b.metrics {
        let frac: f64 = m.shares.iter().map(|s| s.fraction).sum();
        println!(
            "{}: {} {} = rss {}",
            m.metric, m.predicted, m.unit, m.shares_rss
        );
        for s in &m.shares {
            println!(
                "  {:<20} {:>10.4} ({:5.1} %)",
                s.source,
                s.value,
                100.0 * s.fraction
            );
        }
        // Independent sources add their mean squares: to the grid's rounding.
        assert!((m.shares_rss / m.predicted - 1.0).abs() < 1e-9, "{m:?}");
        assert!((frac - 1.0).abs() < 1e-9);
    }
    // The gyro's noise is in the indicated error and not in the platform's angle.
    let ie = b
        .metrics
        .iter()
        .find(|m| m.metric == "gyro-drift-filter/tau_10s")
        .unwrap();
    assert!(
        ie.shares
            .iter()
            .any(|s| s.source == "gyro/arw" && s.fraction > 0.05)
    );
    let dx = b
        .metrics
        .iter()
        .find(|m| m.metric == "platform-error/delta_x")
        .unwrap();
    // (the numerical linearisation of the gyro leaves couplings at rounding level)
    assert!(
        dx.shares
            .iter()
            .all(|s| !s.source.starts_with("gyro/") || s.fraction < 1e-12)
    );
}

#[test]
fn one_source_runs_give_the_predicted_shares_and_add_to_the_whole() {
    let base = spec();
    let full = run(&base).unwrap();
    let b = budget(&base).unwrap();
    let metric = "gyro-drift-filter/tau_10s";
    let m_full = full.metric(metric).unwrap();
    let (mut sum2, mut var_sum2) = (0.0, 0.0);
    for src in &b.sources {
        let mut one = base.clone();
        one.run.sources = vec![src.clone()];
        let r = run(&one).unwrap();
        let m = r.metric(metric).unwrap();
        let share = b
            .metrics
            .iter()
            .find(|x| x.metric == metric)
            .unwrap()
            .shares
            .iter()
            .find(|s| &s.source == src)
            .map_or(0.0, |s| s.value);
        println!(
            "{src:<20} simulated {:.4} ± {:.4}, predicted share {share:.4}",
            m.simulated, m.std_error
        );
        assert!(
            (m.simulated - share).abs() <= 4.0 * m.std_error + 1e-12,
            "{src}: {m:?} vs {share}"
        );
        // mean square and its standard error: d(x²) = 2x·dx
        sum2 += m.simulated * m.simulated;
        var_sum2 += (2.0 * m.simulated * m.std_error).powi(2);
    }
    // The one-source runs realise each source exactly as the full run does (same seed, same
    // stream per source), but their sum of squares differs from the full run's by the cross
    // terms, which vanish in expectation: compare within the combined standard error.
    let full2 = m_full.simulated * m_full.simulated;
    let se = (var_sum2 + (2.0 * m_full.simulated * m_full.std_error).powi(2)).sqrt();
    println!("Σ shares² = {sum2:.3}, full² = {full2:.3} ± {se:.3}");
    assert!((sum2 - full2).abs() <= 4.0 * se, "{sum2} vs {full2} ± {se}");
    // A source that does not exist is refused, naming the known ones.
    let mut bad = base.clone();
    bad.run.sources = vec!["gyro/arv".into()];
    let e = run(&bad).unwrap_err().to_string();
    assert!(
        e.contains("run.sources[0]") && e.contains("gyro/arw"),
        "{e}"
    );
}
