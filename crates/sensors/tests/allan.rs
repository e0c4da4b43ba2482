//! The overlapping Allan deviation of a simulated static gyro recovers the IEEE Std 952 terms
//! N (at τ = 1 s), B (the flat floor / 0.664) and K (at τ = 3 s) set in its parameters, one run
//! per term, through the `padsim-dynamics` simulator, each term fed to its port by its own noise
//! source (`padsim_sensors::add_noisy`).
//!
//! Tolerances are computed from the run length: the estimate's relative standard deviation is
//! `1/√(2·edf)` with the equivalent degrees of freedom of the overlapping estimator (Howe, Allan &
//! Barnes 1981, for `N` rate samples at averaging factor `m`): white FM `edf ≈ 3(N−1)/(2m) −
//! 2(N−2)/N` (conservatively `(N−1)/m` here), flicker FM `edf ≈ 5N²/(4m(N+3m))`, random-walk FM
//! `edf ≈ (N−2)/m·((N−1)² − 3m(N−1) + 4m²)/(N−3)²`. Each test checks 4σ and that the brief's
//! 10 % is several σ.

mod common;

use padsim_dynamics::Integrator;
use padsim_sensors::units::{
    DEG_PER_HR_PER_SQRT_HR_RAD_PER_S_PER_SQRT_S, DEG_PER_HR_RAD_PER_S,
    DEG_PER_SQRT_HR_RAD_PER_SQRT_S,
};
use padsim_sensors::{GyroLoop, RateIntegratingGyro, RateIntegratingGyroParams};

/// Static, open-loop gyro with only the named noise terms, each fed by its source through
/// `add_noisy`; returns `n` RK4 samples of `sensed_rate`.
fn static_gyro_rate(p: RateIntegratingGyroParams, h_s: f64, n: u64, seed: u64) -> Vec<f64> {
    let d = common::single("gyro", RateIntegratingGyro::new(p).unwrap(), "sensed_rate");
    common::record(&d, "y", common::opts(h_s, Integrator::Rk4, seed), n)
}

fn quiet() -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        loop_mode: GyroLoop::OpenLoop,
        bias_instability_deg_per_hr: 0.0,
        g_sensitivity_ia_deg_per_hr_per_g: 0.0,
        g_sensitivity_sra_deg_per_hr_per_g: 0.0,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        ..Default::default()
    }
}

/// Overlapping Allan deviation of rate samples `y` (interval `h_s`) at `τ = m·h_s`, by
/// `padsim_spectra::allan::overlapping_adev` (the workspace's one estimator).
fn overlapping_adev(y: &[f64], h_s: f64, m: usize) -> f64 {
    let fs = 1.0 / h_s;
    padsim_spectra::allan::overlapping_adev(y, fs, &[m as f64 / fs]).unwrap()[0].adev
}

fn rel_sigma(edf: f64) -> f64 {
    1.0 / (2.0 * edf).sqrt()
}

#[test]
fn arw_n_is_read_at_one_second() {
    let n_dph = 0.02; // deg/√hr
    let h = 0.1;
    let steps = 40_000u64; // 4000 s
    let y = static_gyro_rate(
        RateIntegratingGyroParams {
            arw_deg_per_sqrt_hr: n_dph,
            ..quiet()
        },
        h,
        steps,
        11,
    );
    let m = 10;
    let adev = overlapping_adev(&y, h, m);
    let want = n_dph * DEG_PER_SQRT_HR_RAD_PER_SQRT_S / 1.0f64.sqrt();
    let s = rel_sigma((steps as f64 - 1.0) / m as f64);
    let err = adev / want - 1.0;
    eprintln!("N: adev(1 s)/N = {:.4} (σ = {:.4})", adev / want, s);
    assert!(
        4.0 * s < 0.1 / 2.0,
        "run too short for the 10 % read-out: σ = {s}"
    );
    assert!(err.abs() < 4.0 * s, "N read-out off by {err} (σ {s})");
}

#[test]
fn bias_instability_b_is_the_flat_floor_over_0664() {
    let b_dph = 0.003;
    let h = 0.1;
    let steps = 400_000u64; // 4e4 s
    let p = RateIntegratingGyroParams {
        bias_instability_deg_per_hr: b_dph,
        flicker_min_time_s: 1.0,
        flicker_max_time_s: 1e3,
        ..quiet()
    };
    let y = static_gyro_rate(p, h, steps, 12);
    let floor = (2.0 * std::f64::consts::LN_2 / std::f64::consts::PI).sqrt(); // 0.664
    // The floor is read at the middle of the flat range (τ ≈ √(1·1e3) s ≈ 32 s), where the
    // realisation is within 2 % of 0.664·B (see padsim_sensors::noise).
    let m = 316;
    let adev = overlapping_adev(&y, h, m);
    let b_read = adev / floor;
    let want = b_dph * DEG_PER_HR_RAD_PER_S;
    let nn = steps as f64;
    let edf = 5.0 * nn * nn / (4.0 * m as f64 * (nn + 3.0 * m as f64));
    let s = rel_sigma(edf);
    let err = b_read / want - 1.0;
    eprintln!("B: floor/0.664/B = {:.4} (σ = {:.4})", b_read / want, s);
    assert!(
        0.02 + 4.0 * s < 0.1,
        "run too short for the 10 % read-out: σ = {s}"
    );
    assert!(
        err.abs() < 0.02 + 4.0 * s,
        "B read-out off by {err} (σ {s})"
    );
    // It is a floor: flat within the statistical error over a decade around the read-out point.
    for mm in [100usize, 1000] {
        let a = overlapping_adev(&y, h, mm) / floor / want;
        let edf = 5.0 * nn * nn / (4.0 * mm as f64 * (nn + 3.0 * mm as f64));
        assert!(
            (a - 1.0).abs() < 0.02 + 4.0 * rel_sigma(edf),
            "τ = {} s: {a}",
            mm as f64 * h
        );
    }
}

#[test]
fn rrw_k_is_read_at_three_seconds() {
    let k = 0.05; // deg/hr/√hr
    let h = 0.1;
    let steps = 120_000u64; // 1.2e4 s
    let y = static_gyro_rate(
        RateIntegratingGyroParams {
            rrw_deg_per_hr_per_sqrt_hr: k,
            ..quiet()
        },
        h,
        steps,
        13,
    );
    let m = 30;
    let tau = m as f64 * h;
    let adev = overlapping_adev(&y, h, m);
    let k_si = k * DEG_PER_HR_PER_SQRT_HR_RAD_PER_S_PER_SQRT_S;
    // Exact for a random walk updated every h: K²(τ/3 + h²/(6τ)) (→ K at τ = 3 s).
    let want = (k_si * k_si * (tau / 3.0 + h * h / (6.0 * tau))).sqrt();
    let nn = steps as f64;
    let mf = m as f64;
    let edf = (nn - 2.0) / mf * ((nn - 1.0).powi(2) - 3.0 * mf * (nn - 1.0) + 4.0 * mf * mf)
        / (nn - 3.0).powi(2);
    let s = rel_sigma(edf);
    let err = adev / want - 1.0;
    eprintln!("K: adev(3 s)/K = {:.4} (σ = {:.4})", adev / k_si, s);
    assert!(
        4.0 * s < 0.1,
        "run too short for the 10 % read-out: σ = {s}"
    );
    assert!(err.abs() < 4.0 * s, "K read-out off by {err} (σ {s})");
}

/// Static force-rebalance accelerometer, its noise terms fed through `add_noisy`:
/// `indicated_accel` samples.
fn static_accel(
    p: padsim_sensors::ForceRebalanceAccelParams,
    h_s: f64,
    n: u64,
    seed: u64,
) -> Vec<f64> {
    let acc = padsim_sensors::ForceRebalanceAccel::new(p).unwrap();
    let d = common::single("acc", acc, "indicated_accel");
    common::record(&d, "y", common::opts(h_s, Integrator::Rk4, seed), n)
}

#[test]
fn accelerometer_vrw_and_bias_instability_read_out_through_the_lag() {
    use padsim_sensors::noise::allan_variance_from_psd;
    use padsim_sensors::units::MICRO_G_M_PER_S2;
    let tau_a = 0.05;
    let h = 0.02;
    // VRW N at τ = 1 s; the reference includes the lag: one-sided PSD 2N²/(1 + (2πfτa)²).
    let n_ug = 2.0;
    let steps = 200_000u64; // 4000 s
    let p = padsim_sensors::ForceRebalanceAccelParams {
        time_constant_s: tau_a,
        vrw_ug_per_sqrt_hz: n_ug,
        ..Default::default()
    };
    let y = static_accel(p, h, steps, 31);
    let m = 50;
    let n_si = n_ug * MICRO_G_M_PER_S2;
    let lag = |f: f64| 1.0 / (1.0 + (2.0 * std::f64::consts::PI * f * tau_a).powi(2));
    let want = allan_variance_from_psd(|f| 2.0 * n_si * n_si * lag(f), 1.0, 1e-8, 0.5 / h).sqrt();
    let s = rel_sigma((steps as f64 - 1.0) / m as f64);
    let got = overlapping_adev(&y, h, m);
    eprintln!(
        "accel VRW: adev(1 s)/reference = {:.4} (σ {s:.4}; lag factor {:.4})",
        got / want,
        want / n_si
    );
    assert!((got / want - 1.0).abs() < 4.0 * s);
    // Bias instability B: the floor at the middle of a [1, 1e3] s range.
    let b_ug = 1.0;
    let steps = 2_000_000u64; // 4e4 s
    let p = padsim_sensors::ForceRebalanceAccelParams {
        time_constant_s: tau_a,
        bias_instability_ug: b_ug,
        flicker_min_time_s: 1.0,
        flicker_max_time_s: 1e3,
        ..Default::default()
    };
    let y = static_accel(p, h, steps, 32);
    let m = 1581; // τ ≈ 31.6 s
    let floor = (2.0 * std::f64::consts::LN_2 / std::f64::consts::PI).sqrt();
    let got = overlapping_adev(&y, h, m) / floor / (b_ug * MICRO_G_M_PER_S2);
    let nn = steps as f64;
    let edf = 5.0 * nn * nn / (4.0 * m as f64 * (nn + 3.0 * m as f64));
    let s = rel_sigma(edf);
    eprintln!("accel B: floor/0.664/B = {got:.4} (σ {s:.4})");
    assert!((got - 1.0).abs() < 0.02 + 4.0 * s);
}
