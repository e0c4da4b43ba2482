//! `pendulum-controlled`: |δ/θ₀| and |δ/(a/g)| from the time domain against the linear
//! analysis of the same diagram (to the computed interpolation and integration error, inside
//! the 0.5 %), and the linear analysis against the closed form of Figure 13's loop.

use padsim_platforms::frame::{
    ACCEL_X, ACCEL_Y, ARCSEC_RAD, NOTE_SITE_LATITUDE_DEG, STANDARD_GRAVITY_M_S2, TILT_X, TILT_Y,
};
use padsim_platforms::{Design, PendulumControlledParams};

use super::sine_run::{Linear, SineRun};

#[test]
fn simulated_responses_equal_linear_analysis_and_closed_form() {
    let p = PendulumControlledParams::default();
    let design = Design::PendulumControlled(p.clone());
    let lin = Linear::new(&design, NOTE_SITE_LATITUDE_DEG);
    // A dozen frequencies over the design's band, log-spaced from 0.003 to 3 Hz, plus the
    // slow pair's natural frequency (0.0384 Hz) and the pendulum's (1 Hz).
    let mut freqs: Vec<f64> = (0..12)
        .map(|k| 0.003 * 1000f64.powf(k as f64 / 11.0))
        .collect();
    freqs.extend([0.0384, 1.0]);
    let g = STANDARD_GRAVITY_M_S2;
    let mut worst: f64 = 0.0;
    for (i, &f) in freqs.iter().enumerate() {
        let axis = i % 2; // alternate the two leveling axes
        // The tilt about the axis, and the acceleration its pendulum reads as tilt (about
        // north: −a_y; about east: +a_x), each worth one arcsec.
        let (tilt, accel, sign) = if axis == 0 {
            (TILT_X, ACCEL_Y, -1.0)
        } else {
            (TILT_Y, ACCEL_X, 1.0)
        };
        let (dt, da) = p.responses(f);
        for (channel, amplitude, closed) in [
            (tilt, ARCSEC_RAD, dt.norm()),
            (accel, g * ARCSEC_RAD, da.norm() / g),
        ] {
            let run = SineRun {
                channel,
                amplitude,
                axis,
                f_hz: f,
                step_near_s: 0.02,
                settle_s: 100.0, // the slow pair decays as e^(−0.16 t): 16 time constants
                measure_s: 100.0,
                frame_rate_hz: 100.0,
                latitude_deg: NOTE_SITE_LATITUDE_DEG,
            };
            let linear = lin.response(channel, axis, f);
            assert!(
                (linear.norm() - closed).abs() < 1e-9 * closed,
                "{f} Hz, channel {channel}: linearised {linear} vs closed form {closed}"
            );
            if channel == accel {
                // the sign of the pendulum's reading of the acceleration
                assert!((linear * g - da * sign).norm() < 1e-9 * da.norm());
            }
            let (sim, h) = run.simulated_gain(&design, None);
            let tol = run.tolerance(lin.lambda_max, h);
            assert!(
                tol < 0.005,
                "{f} Hz: computed tolerance {tol:.2e} exceeds 0.5 %"
            );
            let rel = (sim - closed).abs() / closed;
            worst = worst.max(rel);
            assert!(
                rel < tol,
                "{f} Hz, channel {channel} (axis {axis}): simulated {sim} vs linear {closed} \
                 ({rel:.2e} > {tol:.2e})"
            );
        }
    }
    println!("pendulum-controlled: worst relative difference simulated vs linear {worst:.2e}");
}
