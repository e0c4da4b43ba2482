//! Every registered design on the reference site (eq. 71 on the three accelerations, Figure 22
//! on the tilts and azimuth), with every noise source on — the design's own sensors' (as
//! disturbances) and the instrument's: each metric's simulated value equals its
//! frequency-domain prediction within the run's statistical error, for every procedure: the
//! gyro drift test at τ = 10 s and 30 min, the Allan deviation at τ = 1 s and 100 s and the
//! platform error δ per axis (one gyro run), the accelerometer block average at T = 5 s and
//! 50 s (one accelerometer run), and the threshold test (eqs. 45–49: the input's rms and the
//! mean reading of an accelerometer with a 1-µg dead zone under a 1-µg test input).
//!
//! The bound on `|z| = |simulated − predicted| / std_error` is the two-sided Gaussian quantile
//! at a family-wise level of 1 % over all the metrics compared (Bonferroni), computed here from
//! the count, not chosen. The warm-up is what `check_before_run` demands of each design
//! (five time constants of its slowest mode and of the slowest procedure filter:
//! [`required_warmup_s`]); the measured length is `RunSpec::min_duration_s` with margin.

use padsim_platforms::Design;
use padsim_testbench::{Instrument, Procedure, RunSpec, required_warmup_s, run};

/// The gyro under test with every noise term on (the values of `scenarios/gyro-noise.toml`;
/// its g-sensitive terms off, so that the diagram stays linear and every metric is predicted).
fn noisy_gyro() -> Instrument {
    toml::from_str(
        "name = \"gyro\"\n[params]\ninput_axis_azimuth_deg = 90.0\n[params.sensor]\n\
         arw_deg_per_sqrt_hr = 0.005\nbias_instability_deg_per_hr = 0.01\n\
         rrw_deg_per_hr_per_sqrt_hr = 0.002\npickoff_noise_rad_per_sqrt_hz = 1e-6\n\
         g_sensitivity_ia_deg_per_hr_per_g = 0.0\ng_sensitivity_sra_deg_per_hr_per_g = 0.0\n\
         anisoelastic_deg_per_hr_per_g2 = 0.0\n",
    )
    .unwrap()
}

/// A force-rebalance accelerometer with its input axis north and horizontal (it reads the
/// platform's tilt as g·δ beside the north acceleration), velocity random walk and bias
/// instability on. Its loop is 32 Hz (τa = 5 ms, assumed: the note's 1-ms instrument needs a
/// 0.5-ms step; 5 ms keeps eq. 71's 3–25 Hz power and allows a 4-ms step).
fn noisy_accelerometer() -> Instrument {
    toml::from_str(
        "name = \"accelerometer\"\n[params]\ninput_axis_azimuth_deg = 0.0\n\
         input_axis_elevation_deg = 0.0\n[params.sensor]\ntime_constant_s = 0.005\n\
         vrw_ug_per_sqrt_hz = 0.05\nbias_instability_ug = 0.05\n",
    )
    .unwrap()
}

/// [`noisy_accelerometer`] with a 1-µg dead zone under a 1-µg test input (the threshold test;
/// the instrument is then nonlinear, its input still linear in the ground and noise).
fn threshold_accelerometer() -> Instrument {
    let Instrument::Accelerometer(mut a) = noisy_accelerometer() else {
        unreachable!()
    };
    a.sensor.threshold_ug = 1.0;
    a.applied_input_ug = 1.0;
    Instrument::Accelerometer(a)
}

fn spec(design: &str, instrument: Instrument, procedures: &[&str], step_s: f64) -> RunSpec {
    let mut spec = RunSpec {
        platform: Design::named(design).unwrap(),
        instrument,
        procedure: procedures
            .iter()
            .map(|p| toml::from_str::<Procedure>(p).unwrap())
            .collect(),
        ..Default::default()
    };
    spec.run.step_s = step_s;
    spec.run.ground_rate_hz = 100.0;
    spec.run.seed = 11;
    spec.run.warmup_s = required_warmup_s(&spec).unwrap();
    spec.run.duration_s = spec.min_duration_s() * 1.5;
    spec
}

/// The threshold test's run: its procedure asks for no record length of its own (a mean
/// over whatever is measured), so 1800 s are measured after the design's warm-up, as the
/// threshold test of `threshold.rs`.
fn threshold_spec(design: &str, procedures: &[&str]) -> RunSpec {
    let mut s = spec(design, threshold_accelerometer(), procedures, 0.004);
    s.run.duration_s = s.run.warmup_s + 1800.0;
    s
}

/// `P(|N(0,1)| > z)`, from `erfc` (Numerical Recipes' Chebyshev fit, relative error < 1.2e-7).
fn two_sided_tail(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * x);
    let poly = -x * x - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    t * poly.exp()
}

/// The `z` whose two-sided tail is `alpha`, by bisection.
fn two_sided_quantile(alpha: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 40.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if two_sided_tail(mid) > alpha {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_tail_function_is_right() {
    assert!((two_sided_tail(1.959_963_985) - 0.05).abs() < 1e-8);
    assert!((two_sided_quantile(0.01) - 2.575_829_3).abs() < 1e-5);
}

#[test]
fn every_design_with_every_noise_on_agrees_with_its_prediction() {
    let gyro = [
        "name = \"gyro-drift-filter\"\nparams = { time_constants_s = [10.0, 1800.0] }\n",
        "name = \"allan-deviation\"\nparams = { taus_s = [1.0, 100.0] }\n",
        "name = \"platform-error\"\n",
    ];
    let accel = ["name = \"block-average\"\nparams = { averaging_times_s = [5.0, 50.0] }\n"];
    let threshold = ["name = \"accel-threshold\"\n"];
    let mut rows = Vec::new();
    for &design in Design::NAMES {
        for (s, linear) in [
            (spec(design, noisy_gyro(), &gyro, 0.01), true),
            (spec(design, noisy_accelerometer(), &accel, 0.004), true),
            (threshold_spec(design, &threshold), false),
        ] {
            let report = run(&s).unwrap_or_else(|e| panic!("{design}: {e}"));
            assert_eq!(
                report.metadata.linear, linear,
                "{design}: linear diagram expected {linear}"
            );
            for m in &report.metrics {
                let z = m
                    .z_score()
                    .unwrap_or_else(|| panic!("{design} {}: no prediction", m.name));
                rows.push((
                    design,
                    m.name.clone(),
                    m.simulated,
                    m.std_error,
                    m.unit.clone(),
                    z,
                ));
            }
            println!(
                "{design}: warm-up {:.0} s, {:.0} s simulated",
                s.run.warmup_s, s.run.duration_s
            );
        }
    }
    // 2 drift, 2 Allan, 2 δ; 2 block averages; the threshold test's input rms and mean reading.
    assert_eq!(rows.len(), 10 * Design::NAMES.len());
    let bound = two_sided_quantile(0.01 / rows.len() as f64);
    println!(
        "|z| bound over {} metrics at 1 % family-wise: {bound:.3}",
        rows.len()
    );
    let mut failed = Vec::new();
    for (design, name, sim, se, unit, z) in &rows {
        println!("{design:20} {name:32} {sim:12.5} ± {se:10.5} {unit:12} z {z:+.2}");
        if z.abs() > bound {
            failed.push(format!("{design} {name}: z {z:+.2}"));
        }
    }
    assert!(
        failed.is_empty(),
        "beyond |z| ≤ {bound:.3}: {}",
        failed.join("; ")
    );
}
