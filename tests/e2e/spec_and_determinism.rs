//! The library entry point: strict specs, errors naming the key, bit-identical reruns.

use padsim_platforms::Design;
use padsim_testbench::{RunSpec, required_warmup_s, run};

fn short(design: &str) -> RunSpec {
    let mut spec = RunSpec {
        platform: Design::named(design).unwrap(),
        ..Default::default()
    };
    // The warm-up each design needs (nortronics-blend's slowest mode: 300 s), at least 300 s.
    spec.run.warmup_s = required_warmup_s(&spec).unwrap().max(300.0);
    spec.run.duration_s = spec.run.warmup_s + 1200.0;
    spec
}

#[test]
fn same_spec_and_seed_give_bit_identical_metrics() {
    for &d in Design::NAMES {
        let spec = short(d);
        let a = run(&spec).unwrap();
        let b = run(&spec).unwrap();
        for (x, y) in a.metrics.iter().zip(&b.metrics) {
            assert_eq!(
                x.simulated.to_bits(),
                y.simulated.to_bits(),
                "{d}: {}",
                x.name
            );
            assert_eq!(
                x.std_error.to_bits(),
                y.std_error.to_bits(),
                "{d}: {}",
                x.name
            );
            assert_eq!(
                x.predicted.map(f64::to_bits),
                y.predicted.map(f64::to_bits),
                "{d}: {}",
                x.name
            );
        }
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
        // Another seed is another realisation.
        let mut other = spec.clone();
        other.run.seed += 1;
        let c = run(&other).unwrap();
        assert_ne!(a.metrics[0].simulated, c.metrics[0].simulated);
    }
}

#[test]
fn report_round_trips_and_records_the_full_spec() {
    let spec = short("bare-floor");
    let r = run(&spec).unwrap();
    let j = serde_json::to_string_pretty(&r).unwrap();
    let back: padsim_testbench::RunReport = serde_json::from_str(&j).unwrap();
    // (serde_json's default float parser may differ from the printed value in the last bit.)
    assert_eq!(back.metrics.len(), r.metrics.len());
    for (a, b) in back.metrics.iter().zip(&r.metrics) {
        assert_eq!(a.name, b.name);
        assert!((a.simulated - b.simulated).abs() <= 1e-15 * b.simulated.abs());
        assert!((a.std_error - b.std_error).abs() <= 1e-15 * b.std_error.abs());
    }
    assert_eq!(back.metadata, r.metadata);
    let recorded: RunSpec = serde_json::from_value(r.metadata.spec.clone()).unwrap();
    assert_eq!(recorded, spec);
    assert_eq!(r.metadata.design, "bare-floor");
    // One sample per step after the warm-up.
    let s = &spec.run;
    let samples = ((s.duration_s - s.warmup_s) / s.step_s).round() as u64;
    assert_eq!(r.metadata.samples, samples);
    assert_eq!(r.metadata.steps, (s.duration_s / s.step_s).round() as u64);
    for m in &r.metrics {
        assert!(
            m.simulated.is_finite() && m.std_error > 0.0 && m.predicted.is_some(),
            "{m:?}"
        );
    }
}

#[test]
fn spec_is_strict_and_errors_name_the_key() {
    let e = serde_json::from_str::<RunSpec>(r#"{"run": {"duraton_s": 10}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("duraton_s"), "{e}");
    let e = serde_json::from_str::<RunSpec>(
        r#"{"platform": {"name": "mit-level-vial", "params": {"vial": {"tau": 1}}}}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("tau"), "{e}");
    let e = serde_json::from_str::<RunSpec>(r#"{"platform": {"name": "granite-block"}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("granite-block"), "{e}");
    let spec: RunSpec = serde_json::from_str(r#"{"site": {"latitude_deg": 90}}"#).unwrap();
    assert_eq!(spec.site.name, "reference");

    let mut spec = short("bare-floor");
    spec.run.step_s = -1.0;
    assert!(run(&spec).unwrap_err().to_string().contains("run.step_s"));
    let mut spec = short("bare-floor");
    spec.site.latitude_deg = 91.0;
    assert!(
        run(&spec)
            .unwrap_err()
            .to_string()
            .contains("site.latitude_deg")
    );
    let mut spec = short("bare-floor");
    spec.site.name = "atlantis".into();
    let e = run(&spec).unwrap_err().to_string();
    assert!(e.contains("atlantis") && e.contains("reference"), "{e}");
    let mut spec = short("bare-floor");
    spec.run.step_s = 0.1; // the gyro's 10-Hz rate loop needs RK4 steps below ~0.044 s
    let e = run(&spec).unwrap_err().to_string();
    assert!(e.contains("step_s"), "{e}");
    let mut spec = short("bare-floor");
    let padsim_testbench::Instrument::Gyro(g) = &mut spec.instrument else {
        unreachable!("the default instrument")
    };
    g.sensor.time_constant_s = 0.0;
    let e = run(&spec).unwrap_err().to_string();
    assert!(
        e.contains("instrument.params.sensor") && e.contains("time_constant_s"),
        "{e}"
    );
    let mut spec = short("bare-floor");
    spec.run.duration_s = 100.0;
    assert!(
        run(&spec)
            .unwrap_err()
            .to_string()
            .contains("run.duration_s")
    );
}

#[test]
fn stable_but_inaccurate_step_is_refused_with_the_largest_accurate_step() {
    // 0.03 s passes the RK4 stability check of the gyro's 10-Hz rate loop (limit ~0.044 s)
    // but misplaces its pole by ~10 % (stage 1 reported an error three times its prediction).
    let mut spec = short("bare-floor");
    spec.run.step_s = 0.03;
    spec.run.ground_rate_hz = 25.0;
    let e = padsim_testbench::check_before_run(&spec)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("run.step_s") && e.contains("too coarse") && e.contains("largest accurate step"),
        "{e}"
    );
    // The step it names passes, a slightly longer one does not.
    let h: f64 = e
        .rsplit("largest accurate step is ")
        .next()
        .and_then(|t| t.trim_end_matches(" s").parse().ok())
        .unwrap();
    assert!(h > 0.01 && h < 0.03, "{h}");
    spec.run.step_s = h * 0.999;
    spec.run.ground_rate_hz = 1.0 / spec.run.step_s;
    padsim_testbench::check_before_run(&spec).unwrap();
    spec.run.step_s = h * 1.01;
    spec.run.ground_rate_hz = 1.0 / spec.run.step_s;
    assert!(padsim_testbench::check_before_run(&spec).is_err());
    // A looser bound, explicitly asked for, accepts 0.03 s.
    spec.run.step_s = 0.03;
    spec.run.ground_rate_hz = 25.0;
    spec.run.max_pole_error = 0.5;
    padsim_testbench::check_before_run(&spec).unwrap();
}

#[test]
fn quantised_vial_has_no_prediction_and_a_batch_means_error() {
    // A quantising vial makes the diagram nonlinear: `predicted` is null and `std_error` comes
    // from the run's own batches.
    let mut spec = short("mit-level-vial");
    let Design::MitLevelVial(p) = &mut spec.platform else {
        unreachable!("asked for")
    };
    p.vial.resolution_arcsec = 0.1;
    assert!(!padsim_testbench::is_linear(&spec));
    let r = run(&spec).unwrap();
    let m = r.metric("gyro-drift-filter/tau_10s").unwrap();
    assert!(m.predicted.is_none());
    assert!(m.std_error.is_finite() && m.std_error > 0.0, "{m:?}");
    let j = serde_json::to_value(m).unwrap();
    assert!(j["predicted"].is_null());
}

#[test]
fn noisy_gyro_is_still_predicted() {
    // Every noise term is a disturbance the linear analysis sees.
    let mut spec = short("bare-floor");
    let padsim_testbench::Instrument::Gyro(g) = &mut spec.instrument else {
        unreachable!("the default instrument")
    };
    g.sensor.arw_deg_per_sqrt_hr = 1e-3;
    g.sensor.rrw_deg_per_hr_per_sqrt_hr = 1e-3;
    g.sensor.pickoff_noise_rad_per_sqrt_hz = 1e-6;
    g.sensor.bias_instability_deg_per_hr = 1e-3;
    assert!(padsim_testbench::is_linear(&spec));
    let r = run(&spec).unwrap();
    for m in &r.metrics {
        assert!(m.predicted.is_some(), "{m:?}");
    }
    for d in [
        "gyro/arw",
        "gyro/rrw",
        "gyro/pickoff",
        "gyro/bias_instability",
    ] {
        assert!(r.metadata.sources.iter().any(|s| s == d), "{d}");
    }
}
