//! The hooks that figures and other consumers read a run through: an observed run reports what
//! a plain run reports, the frequency response and the predicted bands are the run's own, and
//! the budget's spectra integrate to its band shares.

use padsim_ground::Channel;
use padsim_platforms::Design;
use padsim_testbench::{
    RunSpec, Signal, SignalObserver, budget_with_spectra, ground_response, predicted_bands, run,
    run_observed,
};

fn short(design: &str) -> RunSpec {
    let mut spec = RunSpec {
        platform: Design::named(design).unwrap(),
        ..Default::default()
    };
    spec.run.duration_s = 500.0;
    spec.run.warmup_s = 200.0;
    spec.run.ground_rate_hz = 50.0;
    spec.run.step_s = 0.01;
    spec
}

/// Counts the steps it sees and keeps the first time and the last δ.
#[derive(Default)]
struct Count {
    steps: u64,
    first_t_s: Option<f64>,
    last: Vec<f64>,
}

impl SignalObserver for Count {
    fn signals(&self) -> Vec<Signal> {
        vec![Signal::DeltaX, Signal::IndicatedError]
    }
    fn observe(&mut self, t_s: f64, values: &[f64]) {
        self.steps += 1;
        self.first_t_s.get_or_insert(t_s);
        self.last = values.to_vec();
    }
}

#[test]
fn an_observed_run_reports_what_a_plain_run_reports_and_shows_every_measured_step() {
    let spec = short("mit-level-vial");
    let plain = run(&spec).unwrap();
    let mut count = Count::default();
    let observed = run_observed(&spec, &|_, _| {}, &mut count).unwrap();
    assert_eq!(plain, observed);
    assert_eq!(count.steps, 30_000);
    assert!((count.first_t_s.unwrap() - 200.01).abs() < 1e-9);
    assert_eq!(count.last.len(), 2);
    assert!(count.last.iter().all(|v| v.is_finite() && *v != 0.0));
}

#[test]
fn the_bare_floors_platform_error_is_the_ground_tilt_itself() {
    let spec = short("bare-floor");
    let f = [1e-4, 0.01, 1.0, 20.0];
    let tilt = ground_response(&spec, Signal::DeltaX, Channel::TiltX, &f).unwrap();
    let accel = ground_response(&spec, Signal::DeltaX, Channel::AccelY, &f).unwrap();
    for (t, a) in tilt.iter().zip(&accel) {
        assert!(
            (t.norm() - 1.0).abs() < 1e-12 && a.norm() < 1e-15,
            "{t} {a}"
        );
    }
    let mit = short("mit-level-vial");
    let low = ground_response(&mit, Signal::DeltaX, Channel::TiltX, &[1e-4]).unwrap();
    assert!(
        low[0].norm() < 0.1,
        "the loop levels the platform below its bandwidth"
    );
}

#[test]
fn predicted_bands_are_the_bands_a_run_reports() {
    let spec = short("mit-level-vial");
    assert_eq!(predicted_bands(&spec).unwrap(), run(&spec).unwrap().bands);
}

#[test]
fn budget_spectra_integrate_to_the_shares_band_values() {
    let spec = short("mit-level-vial");
    let (budget, spectra) = budget_with_spectra(&spec).unwrap();
    assert_eq!(budget, padsim_testbench::budget(&spec).unwrap());
    assert_eq!(budget.metrics.len(), spectra.len());
    for (m, sp) in budget.metrics.iter().zip(&spectra) {
        assert_eq!(m.metric, sp.metric);
        assert_eq!(m.shares.len(), sp.sources.len());
        for (share, (source, v)) in m.shares.iter().zip(&sp.sources) {
            assert_eq!(&share.source, source);
            for (i, w) in budget.band_edges_hz.windows(2).enumerate() {
                let ms: f64 = sp
                    .f_hz
                    .iter()
                    .zip(&sp.weight_hz)
                    .zip(v)
                    .filter(|((f, _), _)| **f > w[0] && **f < w[1])
                    .map(|((_, wt), x)| wt * x)
                    .sum();
                let want = share.bands[i];
                assert!(
                    (ms.max(0.0).sqrt() - want).abs() <= 1e-9 * want.max(1e-30),
                    "{} {source} band {i}: {} vs {want}",
                    m.metric,
                    ms.sqrt()
                );
            }
        }
    }
}
