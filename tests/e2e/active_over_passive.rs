//! `active-over-passive` (Figure 31): simulated |δ/θ₀| and |δ/(a/g)| equal the linear analysis of
//! the same diagram (within 0.5 %; the measured worst is printed), and with a very stiff
//! passive stage the design is Figure 29's in the time domain (within 0.1 %).

use super::gyro_accel_servo::{Path, check_against_linear, quiet};
use super::sine_response::log_spaced;
use padsim_dynamics::{Integrator, SignalView, SimOptions};
use padsim_platforms::designs::passive_inertia::SpringDamperParams;
use padsim_platforms::frame::{ACCEL_X, ARCSEC_RAD, STANDARD_GRAVITY_M_S2, TILT_X};
use padsim_platforms::{
    ATTITUDE_OUTPUT, ActiveOverPassiveParams, Design, GROUND_BLOCK, GroundEntry,
    PassiveInertiaParams, SignalStream,
};

fn design() -> Design {
    Design::ActiveOverPassive(ActiveOverPassiveParams {
        active: quiet(),
        ..Default::default()
    })
}

#[test]
fn simulated_delta_over_theta_equals_the_linear_analysis() {
    // From the accelerometer's band through the gyro's to the passive isolation above 1 Hz.
    let worst = check_against_linear(&design(), Path::Tilt, &log_spaced(3e-4, 3.0, 12), None);
    println!("active-over-passive: worst |δ/θ₀| difference, simulated vs linear: {worst:.2e}");
}

#[test]
fn simulated_delta_over_accel_equals_the_linear_analysis() {
    // (Above 0.5 Hz |δ/(a/g)| is below 1e-6: see `gyro_accel_servo::band`.)
    let worst = check_against_linear(&design(), Path::Accel, &log_spaced(3e-4, 0.5, 12), None);
    println!("active-over-passive: worst |δ/(a/g)| difference, simulated vs linear: {worst:.2e}");
}

/// δ (both axes) at every step of a run of `design` with a 1-arcsec tilt about north and a
/// 1-arcsec-equivalent acceleration along north, both at `f_hz`.
fn record(design: &Design, f_hz: f64, step_s: f64, steps: u64) -> Vec<[f64; 2]> {
    let pd = design
        .build(
            GroundEntry::Stream,
            padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
        )
        .unwrap()
        .build()
        .unwrap();
    let opts = SimOptions {
        step_s,
        method: Integrator::Rk4,
        seed: 1,
        t0_s: 0.0,
    };
    let mut sim = pd.simulator(opts).unwrap();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    sim.attach_stream(
        GROUND_BLOCK,
        Box::new(SignalStream::new(20.0, move |t, fr| {
            fr[TILT_X] = ARCSEC_RAD * (w * t).sin();
            fr[ACCEL_X] = STANDARD_GRAVITY_M_S2 * ARCSEC_RAD * (w * t).sin();
        })),
    )
    .unwrap();
    let out = pd.diagram.output_index(ATTITUDE_OUTPUT).unwrap();
    let mut rec = Vec::with_capacity(steps as usize);
    sim.run_steps(steps, &mut |_t: f64, _k: u64, v: &SignalView| {
        let d = v.output(out);
        rec.push([d[0], d[1]]);
    })
    .unwrap();
    rec
}

#[test]
fn with_a_very_stiff_passive_stage_the_time_domain_is_figure_29s() {
    // "If the natural frequency ω_θ is infinite, the passive isolation disappears and Figures
    // 29 and 31 become equivalent": a 20-Hz, ζ = 0.7 suspension (transmissibility 1 within
    // (f/f_n)² = 2.5e-7 at 0.01 Hz), the same sines on both, δ compared step by step.
    let sd = SpringDamperParams {
        natural_freq_hz: 20.0,
        damping_ratio: 0.7,
    };
    let mut passive = PassiveInertiaParams {
        vertical: sd.clone(),
        ..Default::default()
    };
    for a in [&mut passive.axis_x, &mut passive.axis_y] {
        a.translation = sd.clone();
        a.rotation = sd.clone();
    }
    let fig31 = Design::ActiveOverPassive(ActiveOverPassiveParams {
        passive,
        active: quiet(),
    });
    let fig29 = Design::GyroAccelServo(quiet());
    // The 20-Hz suspension's poles (|λ| = 126 1/s) set the step.
    let (h, n) = (0.005, 60_000); // 300 s: through the servo's transient into the steady state
    let a = record(&fig29, 0.01, h, n);
    let b = record(&fig31, 0.01, h, n);
    // The first 10 s are left out: when the sines start, the stiff stage lags its base by
    // 2ζ/ω_n = 11 ms (|Δδ| ~ 7e-4 of the tilt for a few tens of ms, decaying as e^(−88 t)); the
    // servo's slow transient that follows is common to both designs and stays in.
    let skip = (10.0 / h) as usize;
    let mut worst = [0.0f64; 2];
    for axis in 0..2 {
        let peak = a.iter().map(|d| d[axis].abs()).fold(0.0, f64::max);
        let diff = a[skip..]
            .iter()
            .zip(&b[skip..])
            .map(|(x, y)| (x[axis] - y[axis]).abs())
            .fold(0.0, f64::max);
        assert!(peak > 0.1 * ARCSEC_RAD, "axis {axis}: peak {peak}");
        worst[axis] = diff / peak;
        assert!(
            diff < 1e-3 * peak,
            "axis {axis}: max |Δδ| {diff} vs peak {peak}"
        );
    }
    println!(
        "stiff active-over-passive vs gyro-accel-servo, time domain: max |Δδ|/max |δ| = {:.2e} (x), {:.2e} (y)",
        worst[0], worst[1]
    );
}
