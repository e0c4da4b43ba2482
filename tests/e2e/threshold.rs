//! The accelerometer threshold test (eqs. 45–49): an accelerometer with a 1-µg dead zone, a
//! 1-µg test input and a vibration of about its threshold along its input axis. Its mean
//! reading is not the test input; it is the dead zone's average over the vibration, which for
//! the Gaussian vibration of a site has the closed form of `procedure::threshold` — and the
//! time domain agrees with it within the run's statistical error, while a threshold-free
//! instrument reads the test input.

use padsim_platforms::Design;
use padsim_testbench::instrument::AccelUnderTest;
use padsim_testbench::procedure::ThresholdParams;
use padsim_testbench::{ChannelOverride, Instrument, Procedure, RunSpec, run};

/// A bare floor whose only motion is a weak eq. 71 acceleration along north (×`scale` in
/// power), with an accelerometer along north (threshold `threshold_ug`, test input 1 µg).
fn spec(scale: f64, threshold_ug: f64) -> RunSpec {
    let mut s = RunSpec {
        platform: Design::named("bare-floor").unwrap(),
        procedure: vec![Procedure::AccelThreshold(ThresholdParams {})],
        ..Default::default()
    };
    let off = || {
        Some(ChannelOverride {
            off: true,
            ..Default::default()
        })
    };
    let ch = &mut s.site.channels;
    ch.tilt_x = off();
    ch.tilt_y = off();
    ch.azimuth_z = off();
    ch.accel_y = off();
    ch.accel_z = off();
    ch.accel_x = Some(ChannelOverride {
        psd: Some("weinstock-accel".into()),
        scale,
        ..Default::default()
    });
    let mut a = AccelUnderTest {
        input_axis_azimuth_deg: 0.0,
        input_axis_elevation_deg: 0.0,
        applied_input_ug: 1.0,
        ..Default::default()
    };
    a.sensor.threshold_ug = threshold_ug;
    // A 16-Hz loop: the mean reading does not depend on it, and the step can be 2 ms.
    a.sensor.time_constant_s = 0.01;
    s.instrument = Instrument::Accelerometer(a);
    s.run.step_s = 0.002;
    s.run.ground_rate_hz = 500.0;
    s.run.duration_s = 1800.0;
    s.run.warmup_s = 10.0;
    s
}

#[test]
fn mean_reading_is_the_dead_zone_average_over_the_vibration() {
    // eq. 71 × 3e-6 in power: 580 µg × 1.73e-3 ≈ 1.0 µg rms, of the order of the threshold.
    let r = run(&spec(3e-6, 1.0)).unwrap();
    let rms = r.metric("accel-threshold/input_rms").unwrap();
    let mean = r.metric("accel-threshold/mean_reading").unwrap();
    println!("input {rms:?}\nmean reading {mean:?}");
    assert!(rms.simulated > 0.5 && rms.simulated < 2.0, "{rms:?}");
    let p = mean.predicted.unwrap();
    assert!(
        (mean.simulated - p).abs() <= 3.0 * mean.std_error,
        "{} vs {p} ± {}",
        mean.simulated,
        mean.std_error
    );
    // The dead zone swallows part of the 1-µg input: the reading is well below it and above 0.
    assert!(p > 0.05 && p < 0.9, "{p}");
    // eq. 48's case: no test input, no mean reading (odd dead zone, zero-mean vibration).
    let mut s = spec(3e-6, 1.0);
    let Instrument::Accelerometer(a) = &mut s.instrument else {
        unreachable!()
    };
    a.applied_input_ug = 0.0;
    let r0 = run(&s).unwrap();
    let m0 = r0.metric("accel-threshold/mean_reading").unwrap();
    assert!(m0.predicted.unwrap().abs() < 1e-12);
    assert!(m0.simulated.abs() <= 3.0 * m0.std_error, "{m0:?}");
}

#[test]
fn threshold_free_instrument_reads_its_test_input() {
    let r = run(&spec(3e-6, 0.0)).unwrap();
    let mean = r.metric("accel-threshold/mean_reading").unwrap();
    assert!((mean.predicted.unwrap() - 1.0).abs() < 1e-9, "{mean:?}");
    assert!(
        (mean.simulated - 1.0).abs() <= 3.0 * mean.std_error,
        "{mean:?}"
    );
}
