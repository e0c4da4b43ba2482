//! `nortronics-blend`: |δ/θ₀| and |δ/(a/g)| from the time domain against the linear analysis of
//! the same diagram (to the computed interpolation and integration error, inside the issue's
//! 0.5 %).

use padsim_platforms::frame::{
    ACCEL_X, ACCEL_Y, ARCSEC_RAD, STANDARD_GRAVITY_M_S2, TILT_X, TILT_Y,
};
use padsim_platforms::{Design, NortronicsBlendParams};

use super::sine_run::{Linear, SineRun};

/// At the equator the linearisation's operating point is an equilibrium (no Earth rate along
/// the control gyros' output axes, which point down), so a run started in the steady state of
/// the sine has no transient to wait for; at 42.4° N the floats' inertial rate about their
/// output axes would first have to catch up with the Earth's vertical rate (a few-milliarcsec
/// transient that dies with the erection loop's 300-s mode). The Earth-rate couplings are
/// there at any latitude (the east gyro's spin axis then carries the whole Earth rate).
const LATITUDE_DEG: f64 = 0.0;

#[test]
fn simulated_responses_equal_linear_analysis() {
    let mut p = NortronicsBlendParams::default();
    // Quiet sensors: a sine's response is what is measured.
    p.gyro.bias_instability_deg_per_hr = 0.0;
    p.gyro.rrw_deg_per_hr_per_sqrt_hr = 0.0;
    p.accelerometer.bias_instability_ug = 0.0;
    p.accelerometer.vrw_ug_per_sqrt_hz = 0.0;
    let design = Design::NortronicsBlend(p.clone());
    let lin = Linear::new(&design, LATITUDE_DEG);
    // The transition, ten log-spaced frequencies from 0.005 Hz (3.3 f_t) to 10 Hz, the
    // bandwidth and the peak of |δ/θ₀|.
    let mut freqs = vec![p.transition_freq_hz];
    freqs.extend((0..10).map(|k| 0.005 * 2000f64.powf(k as f64 / 9.0)));
    freqs.extend([p.servo_bandwidth_hz, 5.0]);
    let g = STANDARD_GRAVITY_M_S2;
    let (mut worst_tilt, mut worst_accel): (f64, f64) = (0.0, 0.0);
    for (i, &f) in freqs.iter().enumerate() {
        let axis = i % 2; // alternate the two leveling axes
        let (tilt, accel) = if axis == 0 {
            (TILT_X, ACCEL_Y)
        } else {
            (TILT_Y, ACCEL_X)
        };
        let period = 1.0 / f;
        // The acceleration up to 5 Hz, where |δ/(a/g)| is already 1e-8: at 10 Hz (1e-9) the
        // δ of a 1-arcsec-equivalent sine, 5e-15 rad, is below what the stream's first
        // interpolation interval (frame −1 is missing) leaves in the slow erection loop, whose
        // gain to acceleration is 1.
        let channels: &[(usize, f64)] = if f <= 5.0 {
            &[(tilt, ARCSEC_RAD), (accel, g * ARCSEC_RAD)]
        } else {
            &[(tilt, ARCSEC_RAD)]
        };
        for &(channel, amplitude) in channels {
            let run = SineRun {
                channel,
                amplitude,
                axis,
                f_hz: f,
                step_near_s: 0.003, // (|λ|max·h)⁴ = 1.8e-3 with the fastest mode, 69 rad/s
                settle_s: 10.0, // the run starts in the steady state: only the start glitch to wait out
                measure_s: period.max(20.0),
                frame_rate_hz: 200.0,
                latitude_deg: LATITUDE_DEG,
            };
            let linear = lin.response(channel, axis, f).norm();
            let k = padsim_platforms::blocks::catmull_rom_spectrum(f / run.frame_rate_hz);
            let start = lin.steady_state_start(channel, amplitude * k, f);
            let (sim, h) = run.simulated_gain(&design, Some(&start));
            let tol = run.tolerance(lin.lambda_max, h);
            assert!(
                tol < 0.005,
                "{f} Hz: computed tolerance {tol:.2e} exceeds 0.5 %"
            );
            let rel = (sim - linear).abs() / linear;
            if channel == tilt {
                worst_tilt = worst_tilt.max(rel);
            } else {
                worst_accel = worst_accel.max(rel);
            }
            assert!(
                rel < tol,
                "{f} Hz, channel {channel} (axis {axis}): simulated {sim:e} vs linear {linear:e} \
                 ({rel:.2e} > {tol:.2e})"
            );
        }
    }
    println!(
        "nortronics-blend: worst relative difference simulated vs linear: δ/θ₀ {worst_tilt:.2e}, \
         δ/(a/g) {worst_accel:.2e}"
    );
}
