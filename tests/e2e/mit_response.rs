//! `mit-level-vial`: the simulated |δ/θ₀| against the linear analysis of the same diagram (to
//! the computed interpolation and integration error) and the closed form of the cubic loop
//! (eqs. 1–3 corrected per NOTES.md).

use padsim_dynamics::{Integrator, NoObserver, SimOptions, frequency_response, linearize, poles};
use padsim_platforms::blocks::catmull_rom_spectrum;
use padsim_platforms::frame::{ARCSEC_RAD, NOTE_SITE_LATITUDE_DEG, TILT_X, TILT_Y};
use padsim_platforms::{
    ATTITUDE_OUTPUT, Design, GROUND_ATTITUDE_INPUT, GROUND_BLOCK, GroundEntry, MitLevelVialParams,
    SignalStream,
};

/// Offset of exported input / output `name` in the stacked vectors of the linear model.
fn offset(names: &[&str], size: impl Fn(&str) -> Option<usize>, name: &str) -> usize {
    names
        .iter()
        .take_while(|n| **n != name)
        .map(|n| size(n).unwrap())
        .sum()
}

/// Frame rate of the ground stream playing the test sine (Hz).
const FRAME_RATE_HZ: f64 = 20.0;

/// Simulate a 1-arcsec sine of frequency `f_hz` on the ground's tilt about `axis` and return
/// the amplitude of δ on the same axis over an integer number of periods after the transient
/// has died out (projection on sin and cos, a rectangle rule over whole periods, exact for
/// sinusoids), and the step used.
fn simulated_gain(p: &MitLevelVialParams, axis: usize, f_hz: f64) -> (f64, f64) {
    let period = 1.0 / f_hz;
    // a step that divides the period, near 0.05 s
    let steps_per_period = (period / 0.05).round();
    let h = period / steps_per_period;
    let pd = Design::MitLevelVial(p.clone())
        .build(GroundEntry::Stream, NOTE_SITE_LATITUDE_DEG.to_radians())
        .unwrap()
        .build()
        .unwrap();
    let opts = SimOptions {
        step_s: h,
        method: Integrator::Rk4,
        seed: 0,
        t0_s: 0.0,
    };
    let mut sim = pd.simulator(opts).unwrap();
    let channel = if axis == 0 { TILT_X } else { TILT_Y };
    sim.attach_stream(
        GROUND_BLOCK,
        Box::new(SignalStream::sine(FRAME_RATE_HZ, channel, ARCSEC_RAD, f_hz).unwrap()),
    )
    .unwrap();
    // Settle: the slowest mode decays as e^(−0.042 t); 600 s is 25 time constants.
    let settle_periods = (600.0 / period).ceil();
    sim.run_steps((settle_periods * steps_per_period) as u64, &mut NoObserver)
        .unwrap();
    let periods = (1200.0 / period).ceil().max(2.0);
    let n = (periods * steps_per_period) as u64;
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let out = pd.diagram.output_index(ATTITUDE_OUTPUT).unwrap();
    let (mut a, mut b) = (0.0, 0.0);
    sim.run_steps(
        n,
        &mut |t: f64, _k: u64, v: &padsim_dynamics::SignalView| {
            let d = v.output(out)[axis];
            a += d * (w * t).sin();
            b += d * (w * t).cos();
        },
    )
    .unwrap();
    let (a, b) = (2.0 * a / n as f64, 2.0 * b / n as f64);
    (a.hypot(b) / ARCSEC_RAD, h)
}

#[test]
fn simulated_delta_over_theta_equals_linear_analysis_to_the_integration_error() {
    let p = MitLevelVialParams::default();
    let pd = Design::MitLevelVial(p.clone())
        .build(GroundEntry::Exported, NOTE_SITE_LATITUDE_DEG.to_radians())
        .unwrap()
        .build()
        .unwrap();
    let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
    let d = &pd.diagram;
    let att_in = offset(&d.input_names(), |n| d.input_size(n), GROUND_ATTITUDE_INPUT);
    let att_out = offset(&d.output_names(), |n| d.output_size(n), ATTITUDE_OUTPUT);
    // The fastest mode of the loop, |λ|max (1/s), sets RK4's error.
    let lambda_max = poles(&lm)
        .unwrap()
        .iter()
        .fold(0.0f64, |m, s| m.max(s.norm()));
    // A dozen frequencies from 0.1 to 10 cycle/min, log-spaced, plus the crossing and the peak
    // of NOTES.md.
    let mut cpm: Vec<f64> = (0..12)
        .map(|k| 0.1 * 100f64.powf(k as f64 / 11.0))
        .collect();
    cpm.push(0.381);
    cpm.push(0.71);
    let mut worst: f64 = 0.0;
    for (i, &c) in cpm.iter().enumerate() {
        let f = c / 60.0;
        let axis = i % 2; // alternate the two leveling axes
        let (sim, h) = simulated_gain(&p, axis, f);
        let lin = frequency_response(&lm, att_in + axis, att_out + axis, f)
            .unwrap()
            .norm();
        // What separates the run from the linear analysis: the Catmull–Rom interpolation of the
        // sampled sine scales its amplitude by k̂(f/rate) (images are suppressed by k̂'s zeros),
        // and RK4's global error per unit amplitude is below (|λ|max·h)⁴ (local (λh)⁵/120).
        let tol = (1.0 - catmull_rom_spectrum(f / FRAME_RATE_HZ)).abs() + (lambda_max * h).powi(4);
        // The acceptance bound is 0.5 %; the computed bound must be inside it.
        assert!(
            tol < 0.005,
            "{c} cycle/min: computed tolerance {tol:.2e} exceeds 0.5 %"
        );
        let (re, im) = p.delta_over_theta(f);
        let closed = re.hypot(im);
        assert!(
            (lin - closed).abs() < 1e-9 * closed,
            "{c} cycle/min: linearised {lin} vs closed form {closed}"
        );
        let rel = (sim - lin).abs() / lin;
        worst = worst.max(rel / tol);
        assert!(
            rel < tol,
            "{c} cycle/min (axis {axis}): simulated {sim} vs linear {lin} ({rel:.2e} > {tol:.2e})"
        );
        if c == 0.381 {
            assert!(
                (sim - 1.0).abs() < 0.005,
                "crossing: |δ/θ₀| = {sim} at 0.381 cycle/min"
            );
        }
        if c == 0.71 {
            assert!(
                (sim - 1.373).abs() < 0.005 * 1.373,
                "peak: |δ/θ₀| = {sim} at 0.71 cycle/min"
            );
        }
    }
    println!("worst relative difference simulated vs linear, over its tolerance: {worst:.2e}");
}

#[test]
fn closed_form_of_the_cubic_loop_crosses_one_and_peaks_as_in_the_notes() {
    let p = MitLevelVialParams::default();
    let mag = |c: f64| {
        let (re, im) = p.delta_over_theta(c / 60.0);
        re.hypot(im)
    };
    // Scan 0.05 .. 3 cycle/min finely.
    let grid: Vec<f64> = (0..=30_000).map(|k| 0.05 + k as f64 * 1e-4).collect();
    let (mut peak, mut at) = (0.0, 0.0);
    for &c in &grid {
        if mag(c) > peak {
            peak = mag(c);
            at = c;
        }
    }
    let cross = grid
        .windows(2)
        .find(|w| mag(w[0]) < 1.0 && mag(w[1]) >= 1.0)
        .unwrap()[1];
    assert!((peak - 1.373).abs() < 0.001, "peak {peak}");
    assert!((at - 0.71).abs() < 0.005, "peak at {at} cycle/min");
    assert!(
        (cross - 0.381).abs() < 0.001,
        "crossing at {cross} cycle/min"
    );
    // At high frequency the platform follows the ground: |δ/θ₀| → 1; at low frequency it holds
    // the vertical: |δ/θ₀| ≈ ω/K.
    assert!((mag(600.0) - 1.0).abs() < 1e-3);
    let w = 2.0 * std::f64::consts::PI * 1e-3 / 60.0;
    assert!((mag(1e-3) - w / p.loop_gain_per_s).abs() < 1e-3 * w / p.loop_gain_per_s);
}
