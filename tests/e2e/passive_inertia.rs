//! `passive-inertia` (Figures 2, 30): simulated with a sine on one ground channel, the
//! transmissibilities of the spring–damper stages and the pendulum's coupling of acceleration
//! into tilt equal the linear analysis of the same diagram (within 0.5 %; the measured worst is
//! printed), which equals the closed forms: the single-degree-of-freedom
//! `|T|² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²)` for an uncoupled suspension, and the
//! two-degree-of-freedom forms for the Heath pendulum.

use super::sine_response::{Linear, Timing, log_spaced, measure};
use padsim_dynamics::Complex;
use padsim_platforms::designs::passive_inertia::transmissibility;
use padsim_platforms::frame::{ARCSEC_RAD, LevelingAxis, MICRO_G_M_S2, STANDARD_GRAVITY_M_S2};
use padsim_platforms::{ATTITUDE_OUTPUT, Design, PassiveInertiaParams, SPECIFIC_FORCE_OUTPUT};
use padsim_testbench::RunSpec;

/// One comparison: simulated against the linear analysis (magnitude and phase within 0.5 %)
/// and the linear analysis against `closed`; returns the relative magnitude difference.
fn compare(got: Complex<f64>, want: Complex<f64>, closed: Complex<f64>, what: &str) -> f64 {
    assert!(
        (want - closed).norm() < 1e-9 * closed.norm(),
        "{what}: linear {want} vs closed form {closed}"
    );
    let rel = (got.norm() - want.norm()).abs() / want.norm();
    assert!(
        rel < 0.005,
        "{what}: simulated {got} vs linear {want} ({rel:.2e})"
    );
    assert!(
        (got - want).norm() < 0.005 * want.norm(),
        "{what}: phase {got} vs {want}"
    );
    rel
}

#[test]
fn uncoupled_suspension_transmits_tilt_and_acceleration_as_a_single_degree_of_freedom() {
    let p = PassiveInertiaParams::default();
    let design = Design::PassiveInertia(p.clone());
    let lin = Linear::of(&design);
    // The 1-Hz modes decay as e^(−0.63 t): 40 s leaves e^−25.
    let timing = Timing {
        settle_s: 40.0,
        measure_s: 10.0,
        max_step_s: 0.01,
    };
    let (mut worst_tilt, mut worst_accel) = (0.0f64, 0.0f64);
    for (k, f) in log_spaced(0.1, 10.0, 12).into_iter().enumerate() {
        let axis = LevelingAxis::BOTH[k % 2];
        let a = p.axis(axis);
        let i = axis.index();
        let ch = axis.tilt_channel();
        let m = measure(&design, ch, ARCSEC_RAD, f, ATTITUDE_OUTPUT, i, timing);
        let t = transmissibility(&a.rotation, f);
        let want = lin.gain(ch, ATTITUDE_OUTPUT, i, f);
        worst_tilt = worst_tilt.max(compare(m.gain, want, t, &format!("δ/θ₀ {f} Hz")));
        // The platform's acceleration: with ℓ = 0 no tilt follows, so the specific force along
        // the axis's horizontal is the acceleration itself.
        let (c, _) = axis.tilt_accel();
        let m = measure(
            &design,
            c,
            MICRO_G_M_S2,
            f,
            SPECIFIC_FORCE_OUTPUT,
            c,
            timing,
        );
        let t = transmissibility(&a.translation, f);
        let want = lin.gain(c, SPECIFIC_FORCE_OUTPUT, c, f);
        worst_accel = worst_accel.max(compare(m.gain, want, t, &format!("a/a_b {f} Hz")));
        // |T|² in the note's form (r = f/f_n).
        let (r, z) = (f / a.rotation.natural_freq_hz, a.rotation.damping_ratio);
        let mag2 = (1.0 + (2.0 * z * r).powi(2)) / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2));
        assert!((lin.gain(ch, ATTITUDE_OUTPUT, i, f).norm_sqr() / mag2 - 1.0).abs() < 1e-9);
    }
    println!(
        "passive-inertia (default): worst |δ/θ₀| difference {worst_tilt:.2e}, |a/a_b| {worst_accel:.2e}"
    );
}

#[test]
fn the_heath_pendulum_tilts_with_the_base_acceleration_as_the_linear_analysis_says() {
    let p = PassiveInertiaParams::heath_pendulum();
    let design = Design::PassiveInertia(p.clone());
    let lin = Linear::of(&design);
    // The slowest coupled mode decays at ~0.05 1/s: 500 s leaves e^−25.
    let timing = Timing {
        settle_s: 500.0,
        measure_s: 20.0,
        max_step_s: 0.02,
    };
    let (mut worst_tilt, mut worst_accel) = (0.0f64, 0.0f64);
    for (k, f) in log_spaced(0.02, 2.0, 12).into_iter().enumerate() {
        let axis = LevelingAxis::BOTH[k % 2];
        let i = axis.index();
        let ch = axis.tilt_channel();
        let m = measure(&design, ch, ARCSEC_RAD, f, ATTITUDE_OUTPUT, i, timing);
        let want = lin.gain(ch, ATTITUDE_OUTPUT, i, f);
        let closed = p.delta_over_theta(axis, f);
        worst_tilt = worst_tilt.max(compare(m.gain, want, closed, &format!("δ/θ₀ {f} Hz")));
        let (c, _) = axis.tilt_accel();
        let g = STANDARD_GRAVITY_M_S2;
        let m = measure(&design, c, g * ARCSEC_RAD, f, ATTITUDE_OUTPUT, i, timing);
        let want = lin.gain(c, ATTITUDE_OUTPUT, i, f) * g;
        let closed = p.delta_over_accel_g(axis, f);
        worst_accel = worst_accel.max(compare(
            m.gain * g,
            want,
            closed,
            &format!("δ/(a/g) {f} Hz"),
        ));
    }
    println!(
        "heath pendulum: worst |δ/θ₀| difference {worst_tilt:.2e}, |δ/(a/g)| {worst_accel:.2e}"
    );
}

#[test]
fn the_heath_pendulum_scenario_is_the_documented_parameter_set() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/heath-pendulum.toml");
    let spec: RunSpec = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let Design::PassiveInertia(p) = &spec.platform else {
        panic!("{:?}", spec.platform)
    };
    let mut want = PassiveInertiaParams::heath_pendulum();
    // The scenario rounds √(g/L)/2π to 6 digits and switches the convection force on.
    for a in [&mut want.axis_x, &mut want.axis_y] {
        assert!((a.translation.natural_freq_hz - 0.184275).abs() < 1e-6);
        a.translation.natural_freq_hz = 0.184275;
    }
    assert!((want.mass_kg - p.mass_kg).abs() < 1e-3);
    want.mass_kg = p.mass_kg;
    want.disturbance_force.rms_fraction_of_weight = 1.5e-5;
    assert_eq!(*p, want);
}
