//! `gyro-accel-servo` (Figure 29): |δ/θ₀| and |δ/(a/g)| simulated with a sine on one ground
//! channel equal the linear analysis of the same diagram (within 0.5 %; the measured worst is
//! printed), and the linear analysis equals the design's closed form.

use super::sine_response::{Linear, Timing, log_spaced, measure};
use padsim_platforms::frame::{ARCSEC_RAD, LevelingAxis, STANDARD_GRAVITY_M_S2};
use padsim_platforms::{ATTITUDE_OUTPUT, Design, GyroAccelServoParams};

/// The design with its control gyros' drift off (a sine test measures the loop, not the noise).
pub fn quiet() -> GyroAccelServoParams {
    let mut p = GyroAccelServoParams::default();
    p.gyro.bias_instability_deg_per_hr = 0.0;
    p
}

/// The servo's slowest pole is the erection's, −0.0093 1/s: 1000 s leaves e^−9.3 of the
/// transient. Its fastest mode is the control gyro's float (5 rad/s): a 0.05-s step.
pub const TIMING: Timing = Timing {
    settle_s: 1000.0,
    measure_s: 200.0,
    max_step_s: 0.05,
};

/// Which transfer function a sine test measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// δ/θ₀: a sine on the axis's tilt channel.
    Tilt,
    /// δ/(a/g): a sine on the horizontal acceleration that reads as the axis's tilt.
    Accel,
}

/// For each frequency, on alternating axes, |δ/θ₀| or |δ/(a/g)| simulated against the linear
/// analysis (and, given `closed`, the linear analysis against the closed form); returns the
/// worst relative difference of the magnitudes (the phases are checked too).
pub fn check_against_linear(
    design: &Design,
    path: Path,
    freqs: &[f64],
    closed: Option<&GyroAccelServoParams>,
) -> f64 {
    let lin = Linear::of(design);
    let mut worst: f64 = 0.0;
    for (k, &f) in freqs.iter().enumerate() {
        let axis = LevelingAxis::BOTH[k % 2];
        let i = axis.index();
        let (channel, amplitude, scale) = match path {
            Path::Tilt => (axis.tilt_channel(), ARCSEC_RAD, 1.0),
            Path::Accel => (
                axis.tilt_accel().0,
                STANDARD_GRAVITY_M_S2 * ARCSEC_RAD,
                STANDARD_GRAVITY_M_S2,
            ),
        };
        let m = measure(design, channel, amplitude, f, ATTITUDE_OUTPUT, i, TIMING);
        let want = lin.gain(channel, ATTITUDE_OUTPUT, i, f) * scale;
        let got = m.gain * scale;
        if let Some(p) = closed {
            let c = match path {
                Path::Tilt => p.delta_over_theta(
                    axis,
                    padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
                    f,
                ),
                Path::Accel => p.delta_over_accel_g(
                    axis,
                    padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
                    f,
                ),
            };
            // Within the default latitude's Earth-rate cross-couplings (~3e-5).
            assert!(
                (c - want).norm() < 1e-4 * c.norm(),
                "{f} Hz: closed {c} vs linear {want}"
            );
        }
        let rel = (got.norm() - want.norm()).abs() / want.norm();
        assert!(
            rel < 0.005,
            "{f} Hz, {path:?} (axis {axis:?}): simulated |H| {} vs linear {} ({rel:.2e}, {} steps of {} s)",
            got.norm(),
            want.norm(),
            m.steps,
            m.step_s
        );
        assert!(
            (got - want).norm() < 0.005 * want.norm(),
            "{f} Hz, {path:?}: phase: {got} vs {want}"
        );
        worst = worst.max(rel);
    }
    worst
}

/// A dozen frequencies over the design's band: from below the transition (0.0015 Hz) to a
/// decade above the gyro loop's cutoff (0.047 Hz), where the platform is back on the floor.
/// (Higher, |δ/(a/g)| falls below 1e-6 and the control gyros' start-up transient — the float
/// catching up with the Earth rate about its output axis, 3e-8 rad through the erection's
/// 107-s mode — would need a longer settling to stay negligible.)
pub fn band() -> Vec<f64> {
    log_spaced(3e-4, 0.5, 12)
}

#[test]
fn simulated_delta_over_theta_equals_the_linear_analysis() {
    let p = quiet();
    let worst = check_against_linear(
        &Design::GyroAccelServo(p.clone()),
        Path::Tilt,
        &band(),
        Some(&p),
    );
    println!("gyro-accel-servo: worst |δ/θ₀| difference, simulated vs linear: {worst:.2e}");
}

#[test]
fn simulated_delta_over_accel_equals_the_linear_analysis() {
    let p = quiet();
    let worst = check_against_linear(
        &Design::GyroAccelServo(p.clone()),
        Path::Accel,
        &band(),
        Some(&p),
    );
    println!("gyro-accel-servo: worst |δ/(a/g)| difference, simulated vs linear: {worst:.2e}");
}
