//! Each sensor noise term is a disturbance with a known PSD: the term's `process.psd()` carried to
//! the sensor's output through the sensor's linear model (the gyro's small-angle model, the
//! accelerometer's small-signal model, the vial's exact model) is what the simulator realises,
//! each term fed to its port by its own source through `add_noisy`, one run per term.
//!
//! Method: the output is estimated with `padsim_spectra`'s log-frequency PSD estimator over
//! 1/3-decade bands from `100/T` (T the run length) to `fs/100`, each band with its standard error
//! `σ = √(2/dof)` from the band's degrees of freedom (`Spectrum::band`, from the run length).
//! Two predictions of each band's mean square, both from `process.psd(f, h)` and the model:
//! - `P = ∫|H(j2πf)|²·S(f) df` (`padsim_dynamics::mean_square_through`): what the linear
//!   analysis predicts for the continuous output;
//! - `P_s`, the exact PSD of the *recorded* sequence: the simulator reports the output at the step
//!   ends with each noise sample held over its step, so the samples' PSD is
//!   `|C·z(zI − Φ)⁻¹Γ + D|²·S(f)/sinc²(πfh)` (`z = e^{j2πfh}`, `(Φ, Γ)` the ZOH discretisation of
//!   the same model).
//!
//! Each band must match `P_s` within 4σ, and `P` within 4σ plus the band's computed sampling
//! effect `|P_s/P − 1|`; over all bands the normalised errors against `P_s` must have a mean
//! square of 1. The sampling effect is below 3e-4 for every term that reaches the output through
//! the state or directly alone, but a few per cent for the gyro's `pickoff` in `indicated_rate`:
//! there the direct path `(1+sf)·K_p·n` and the loop's response to `n` cancel at low frequency,
//! and the held sample reaches them half a step apart, so the small difference left is sensitive
//! to the step: 3–6 % here (`h = 2 ms`, `ωn = 2π·2 Hz`), but at the default 10 Hz loop and
//! `h = 1 ms` the recorded level below 1 Hz is 0.37 of the continuous prediction (0.92 at
//! `h = 0.1 ms`; computed with the same `P_s`). The pickoff term's contribution there is tiny
//! (the loop rejects it), but a prediction of a run with only pickoff noise should use `P_s`.

mod common;

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};
use padsim_dynamics::{
    Block, Integrator, LinearModel, SignalView, Simulator, mean_square_through, zoh_discretize,
};
use padsim_sensors::units::{ARCSEC_RAD, MICRO_G_M_PER_S2};
use padsim_sensors::*;
use padsim_spectra::estimate::{LogPsdAccumulator, third_decade_bands};
use padsim_spectra::integrate::log_integral;

/// Column of input port `name` in the block's stacked inputs (its linear model's `u`).
fn input_column(sensor: &impl NoisySensor, name: &str) -> usize {
    let ports = sensor.input_ports();
    let k = ports.iter().position(|p| p.name == name).unwrap();
    ports[..k].iter().map(|p| p.size).sum()
}

/// One-sided PSD at `f_hz` of output `out` of `model` as recorded at the step ends when input
/// `input` carries a held process of PSD `psd` (its samples' PSD `psd/sinc²(πfh)`):
/// `y[n] = C·x[n+1] + D·w[n]`, `x[n+1] = Φ·x[n] + Γ·w[n]`.
fn recorded_psd(
    lm: &LinearModel,
    (phi, gamma): (&DMatrix<f64>, &DMatrix<f64>),
    (input, out): (usize, usize),
    h: f64,
    f_hz: f64,
    psd: f64,
) -> f64 {
    let n = phi.nrows();
    let z = Complex::from_polar(1.0, 2.0 * PI * f_hz * h);
    let m = DMatrix::from_fn(n, n, |i, j| {
        let d = if i == j { z } else { Complex::new(0.0, 0.0) };
        d - Complex::new(phi[(i, j)], 0.0)
    });
    let g = DVector::from_fn(n, |i, _| Complex::new(gamma[(i, input)], 0.0));
    let x = m.lu().solve(&g).unwrap();
    let mut y = Complex::new(lm.d[(out, input)], 0.0);
    for i in 0..n {
        y += z * x[i] * lm.c[(out, i)];
    }
    let s = (PI * f_hz * h).sin() / (PI * f_hz * h);
    y.norm_sqr() * psd / (s * s)
}

/// A band's normalised error against the exact recorded prediction: `(simulated/P_s − 1)/σ`.
struct BandZ {
    f_lo_hz: f64,
    z: f64,
}

/// Simulate `sensor` (exactly one noise term enabled) through `add_noisy` for `steps` RK4 steps
/// of `h`, estimate the PSD of output port `out` (row `out_row` of `lm`) and check every band
/// against the term's PSD through `lm`. Returns each band's normalised error.
fn term_psd_is_realised<S: NoisySensor + 'static>(
    sensor: S,
    lm: &LinearModel,
    (out, out_row): (&str, usize),
    h: f64,
    steps: u64,
    seed: u64,
) -> Vec<BandZ> {
    let terms = sensor.noise_terms();
    assert_eq!(terms.len(), 1, "one term per run");
    let term = terms[0].clone();
    let col = input_column(&sensor, term.term);
    assert_eq!(lm.b.ncols(), input_column(&sensor, term.term) + 1);
    let d = common::single("sensor", sensor, out);
    let fs = 1.0 / h;
    let duration = steps as f64 * h;
    let (f_lo, f_hi) = (100.0 / duration, fs / 100.0);
    let mut acc = LogPsdAccumulator::new(fs, f_lo).unwrap();
    let mut sim = Simulator::new(&d, common::opts(h, Integrator::Rk4, seed)).unwrap();
    let mut obs = |_: f64, _: u64, v: &SignalView| acc.push(v.get("y").unwrap());
    sim.run_steps(steps, &mut obs).unwrap();
    let spectrum = acc.spectrum();
    let zoh = zoh_discretize(&lm.a, &lm.b, h);
    let psd = |f: f64| term.process.psd(f, h);
    let bands = third_decade_bands(f_lo, f_hi);
    assert!(bands.len() >= 6, "{} bands", bands.len());
    let mut checks = Vec::new();
    for (f1, f2) in bands {
        let est = spectrum.band(f1, f2);
        assert!((est.covered_hz / (f2 - f1) - 1.0).abs() < 1e-9);
        let predicted = mean_square_through(lm, col, out_row, &psd, f1, f2).unwrap();
        let recorded = log_integral(
            |f| recorded_psd(lm, (&zoh.0, &zoh.1), (col, out_row), h, f, psd(f)),
            f1,
            f2,
        );
        let sampling = (recorded / predicted - 1.0).abs();
        let se = est.relative_std_error();
        eprintln!(
            "{:>16} {f1:9.3e}–{f2:9.3e} Hz: simulated/recorded {:.4}, simulated/predicted \
             {:.4} (σ {se:.4}, sampling {sampling:.1e})",
            term.term,
            est.mean_square / recorded,
            est.mean_square / predicted,
        );
        assert!(
            (est.mean_square / recorded - 1.0).abs() < 4.0 * se,
            "{}: band {f1:e}–{f2:e} Hz: simulated/recorded {} (σ {se})",
            term.term,
            est.mean_square / recorded,
        );
        assert!(
            (est.mean_square / predicted - 1.0).abs() < 4.0 * se + sampling,
            "{}: band {f1:e}–{f2:e} Hz: simulated/predicted {} (σ {se}, sampling {sampling})",
            term.term,
            est.mean_square / predicted,
        );
        checks.push(BandZ {
            f_lo_hz: f1,
            z: (est.mean_square / recorded - 1.0) / se,
        });
    }
    checks
}

/// Over all bands of all terms the normalised errors have mean square 1: no systematic bias
/// hides inside the per-band 4σ, and the bands' standard errors are right.
fn mean_z2_is_one(checks: &[BandZ]) {
    let z2: f64 = checks.iter().map(|c| c.z * c.z).sum::<f64>() / checks.len() as f64;
    // Mean of n independent χ²₁: σ = √(2/n).
    let tol = 4.0 * (2.0 / checks.len() as f64).sqrt();
    let lowest = checks
        .iter()
        .map(|c| c.f_lo_hz)
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "mean z² over {} bands (from {lowest:.3e} Hz): {z2:.3} (1 ± {tol:.3})",
        checks.len()
    );
    assert!((z2 - 1.0).abs() < tol, "mean z² {z2}");
}

#[test]
fn gyro_noise_psds_reach_the_indicated_rate_through_the_small_angle_model() {
    // A 2 Hz rate loop (h = 2 ms is 1/250 of its period), 2^21 steps = 4194 s.
    let base = RateIntegratingGyroParams {
        loop_natural_freq_hz: 2.0,
        bias_instability_deg_per_hr: 0.0,
        ..Default::default()
    };
    let cases = [
        RateIntegratingGyroParams {
            arw_deg_per_sqrt_hr: 0.01,
            ..base.clone()
        },
        RateIntegratingGyroParams {
            bias_instability_deg_per_hr: 0.01,
            ..base.clone()
        },
        RateIntegratingGyroParams {
            rrw_deg_per_hr_per_sqrt_hr: 0.01,
            ..base.clone()
        },
        RateIntegratingGyroParams {
            drift_psd: vec![[0.01, 1e-2], [0.1, 1e-4], [1.0, 1e-5]],
            ..base.clone()
        },
        RateIntegratingGyroParams {
            pickoff_noise_rad_per_sqrt_hz: 1e-7,
            ..base.clone()
        },
    ];
    let mut checks = Vec::new();
    for (seed, p) in cases.into_iter().enumerate() {
        let gyro = RateIntegratingGyro::new(p).unwrap();
        let lm = gyro.small_angle_linear_model();
        checks.extend(term_psd_is_realised(
            gyro,
            &lm,
            ("indicated_rate", 1),
            2e-3,
            1 << 21,
            40 + seed as u64,
        ));
    }
    mean_z2_is_one(&checks);
}

#[test]
fn accelerometer_noise_psds_reach_the_output_through_the_small_signal_model() {
    // τa = 50 ms (corner 3.2 Hz), h = 1 ms, 2^21 steps = 2097 s.
    let base = ForceRebalanceAccelParams {
        time_constant_s: 0.05,
        scale_factor_error_ppm: 500.0,
        ..Default::default()
    };
    let cases = [
        ForceRebalanceAccelParams {
            vrw_ug_per_sqrt_hz: 2.0,
            ..base.clone()
        },
        ForceRebalanceAccelParams {
            bias_instability_ug: 1.0,
            ..base.clone()
        },
    ];
    let mut checks = Vec::new();
    for (seed, p) in cases.into_iter().enumerate() {
        let acc = ForceRebalanceAccel::new(p).unwrap();
        let lm = acc.small_signal_linear_model();
        checks.extend(term_psd_is_realised(
            acc,
            &lm,
            ("indicated_accel", 0),
            1e-3,
            1 << 21,
            50 + seed as u64,
        ));
    }
    mean_z2_is_one(&checks);
}

#[test]
fn vial_noise_psd_reaches_the_reading_through_its_linear_model() {
    let vial = LevelVial::new(LevelVialParams {
        noise_arcsec_per_sqrt_hz: 0.3,
        ..Default::default()
    })
    .unwrap();
    let lm = vial.linear_model().unwrap();
    let checks = term_psd_is_realised(vial, &lm, ("indicated_tilt", 0), 0.01, 1 << 21, 60);
    mean_z2_is_one(&checks);
}

#[test]
fn vial_noise_has_the_held_variance() {
    // With no tilt the reading is the held noise sample itself: variance N²/h.
    let p = LevelVialParams {
        noise_arcsec_per_sqrt_hz: 2.0,
        ..Default::default()
    };
    let h = 0.04;
    let m = 50_000u64;
    let d = common::single("vial", LevelVial::new(p).unwrap(), "indicated_tilt");
    let y = common::record(&d, "y", common::opts(h, Integrator::Rk4, 11), m);
    let var = y.iter().map(|v| v * v).sum::<f64>() / m as f64;
    let want = (2.0 * ARCSEC_RAD).powi(2) / h;
    // Standard error of a variance estimate from m normal samples: √(2/m).
    let s = (2.0 / m as f64).sqrt();
    eprintln!("vial noise: variance/(N²/h) = {:.4} (σ {s:.4})", var / want);
    assert!((var / want - 1.0).abs() < 4.0 * s, "{var} vs {want}");
}

#[test]
fn accelerometer_vrw_has_the_held_variance_through_the_lag_and_bias_adds() {
    // The held VRW sample (variance N²/h) through RK4 on τa·ẋ = c1·(bias + n) − x: RK4 is
    // affine-invariant, so with the input held over a step x[n+1] − c1·u = R·(x[n] − c1·u),
    // R = 1 − r + r²/2 − r³/6 + r⁴/24 (r = h/τa): an AR(1) of mean c1·bias and variance
    // c1²·(N²/h)·(1 − R)/(1 + R).
    let (n_ug, bias_ug, sf_ppm) = (5.0, 3.0, 1000.0);
    let p = ForceRebalanceAccelParams {
        time_constant_s: 0.02,
        vrw_ug_per_sqrt_hz: n_ug,
        bias_ug,
        scale_factor_error_ppm: sf_ppm,
        ..Default::default()
    };
    let h = 0.01;
    let r = h / p.time_constant_s;
    let rk4 = 1.0 - r + r * r / 2.0 - r.powi(3) / 6.0 + r.powi(4) / 24.0;
    let c1 = 1.0 + sf_ppm * 1e-6;
    let d = common::single(
        "acc",
        ForceRebalanceAccel::new(p).unwrap(),
        "indicated_accel",
    );
    let skip = 1000usize; // R^1000 ≈ 1e-220: the start from x = 0 is forgotten
    let m = 400_000usize;
    let y = common::record(
        &d,
        "y",
        common::opts(h, Integrator::Rk4, 4),
        (skip + m) as u64,
    );
    let y = &y[skip..];
    let mean_want = c1 * bias_ug * MICRO_G_M_PER_S2;
    let var_want = c1 * c1 * (n_ug * MICRO_G_M_PER_S2).powi(2) / h * (1.0 - rk4) / (1.0 + rk4);
    let mean = y.iter().sum::<f64>() / m as f64;
    let var = y.iter().map(|v| (v - mean_want).powi(2)).sum::<f64>() / m as f64;
    // AR(1) of coefficient R: Var(mean) = σ²(1 + R)/((1 − R)m), Var(s²) = 2σ⁴(1 + R²)/((1 − R²)m).
    let se_mean = (var_want * (1.0 + rk4) / ((1.0 - rk4) * m as f64)).sqrt();
    let se_var = (2.0 * (1.0 + rk4 * rk4) / ((1.0 - rk4 * rk4) * m as f64)).sqrt();
    eprintln!(
        "accel VRW: variance/reference = {:.4} (σ {se_var:.4}), (mean − c1·bias)/σ = {:.2}",
        var / var_want,
        (mean - mean_want) / se_mean
    );
    assert!((var / var_want - 1.0).abs() < 4.0 * se_var);
    assert!((mean - mean_want).abs() < 4.0 * se_mean);
}
