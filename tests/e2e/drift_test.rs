//! The gyro drift test (τ = 10 s, east input axis, 42.4° N) on the reference site: the
//! time-domain run against the frequency-domain prediction of the same diagram, and the
//! prediction against the note's Table I.

use padsim_platforms::Design;
use padsim_testbench::{RunReport, RunSpec, run};

/// Table I, τ = 10 s column (millideg/hr), bands 0–1e-5, …, 10–100 Hz; total 51.
const TABLE_I_10S: [f64; 8] = padsim_spectra::reference::TABLE_I[0].band_millideg_per_hr;
const TABLE_I_10S_TOTAL: f64 = padsim_spectra::reference::TABLE_I[0].total_millideg_per_hr;
/// The metric of the default drift test.
const TAU_10S: &str = "gyro-drift-filter/tau_10s";

/// Six hours of `design` after a 10-min warm-up, the default gyro and drift test.
fn six_hours_spec(design: &str) -> RunSpec {
    let mut spec = RunSpec {
        platform: Design::named(design).unwrap(),
        ..Default::default()
    };
    spec.run.duration_s = 6.0 * 3600.0 + 600.0;
    spec.run.warmup_s = 600.0;
    spec
}

fn six_hours(design: &str) -> RunReport {
    run(&six_hours_spec(design)).unwrap()
}

/// `|simulated − predicted| ≤ 3 σ`, σ the run's computed standard error (a 3-σ acceptance:
/// the seed is fixed, so the test is deterministic; a failing seed would be a 0.3 % event).
fn check_within_statistical_error(r: &RunReport) {
    for m in &r.metrics {
        let z = m.z_score().unwrap();
        println!(
            "{}: {} = {:.4} ± {:.4} {}, predicted {:.4} (z = {z:+.2})",
            r.metadata.design,
            m.name,
            m.simulated,
            m.std_error,
            m.unit,
            m.predicted.unwrap()
        );
        assert!(z.abs() <= 3.0, "{}: {} z = {z}", r.metadata.design, m.name);
    }
    // For the indicated error the standard error is small enough for the comparison to mean
    // something (the tilts' red spectra leave them uncertain by tens of percent in 6 h).
    let m = r.metric(TAU_10S).unwrap();
    assert!(m.std_error < 0.03 * m.predicted.unwrap(), "{m:?}");
}

#[test]
fn bare_floor_indicated_error_equals_prediction_within_statistical_error() {
    let r = six_hours("bare-floor");
    check_within_statistical_error(&r);
    // The full-spectrum prediction against Table I's 51 millideg/hr (±35 %, NOTES.md).
    let full = r
        .prediction(&format!("{TAU_10S}/ground_full_spectrum"))
        .unwrap()
        .value;
    println!(
        "bare-floor full-spectrum prediction {full:.2} millideg/hr = {:.3} × Table I",
        full / TABLE_I_10S_TOTAL
    );
    assert!((full / TABLE_I_10S_TOTAL - 1.0).abs() <= 0.35, "{full}");
    // Per band, each cell within ±35 % of Table I.
    let bands = r.band_table(TAU_10S).unwrap();
    for (row, t1) in bands.rows.iter().zip(TABLE_I_10S) {
        assert!(
            (row.rms / t1 - 1.0).abs() <= 0.35,
            "band {}–{} Hz: {} vs {t1}",
            row.f_lo_hz,
            row.f_hi_hz,
            row.rms
        );
    }
    // The bands stop at the last Table I edge (100 Hz); the whole spectrum also holds the
    // digital filter's aliases at the multiples of the step rate above it: the bands' total is
    // the full spectrum's integral to that edge, the rest lies beyond it.
    let fs = padsim_testbench::ground_full_spectra(&six_hours_spec("bare-floor")).unwrap();
    let f = fs.iter().find(|s| s.metric == TAU_10S).unwrap();
    let edge = *padsim_spectra::reference::TABLE_I_BAND_EDGES_HZ
        .last()
        .unwrap();
    let (below, beyond) = (f.mean_square(0.0, edge), f.mean_square(edge, f64::INFINITY));
    println!(
        "whole spectrum beyond the Table I bands: {:.3} % of the mean square",
        100.0 * beyond / (full * full)
    );
    assert!((bands.total_rms.powi(2) / below - 1.0).abs() < 1e-12);
    assert!(((below + beyond) / (full * full) - 1.0).abs() < 1e-12);
}

#[test]
fn mit_platform_indicated_error_equals_prediction_within_statistical_error() {
    let r = six_hours("mit-level-vial");
    check_within_statistical_error(&r);
}

#[test]
fn mit_platform_is_better_below_the_loop_and_worse_near_its_resonance() {
    // Frequency domain only: the per-band predicted error of both designs.
    let mit = six_hours_prediction("mit-level-vial");
    let bare = six_hours_prediction("bare-floor");
    let (m, b) = (
        mit.band_table(TAU_10S).unwrap(),
        bare.band_table(TAU_10S).unwrap(),
    );
    for (rm, rb) in m.rows.iter().zip(&b.rows) {
        println!(
            "{:>8.0e}–{:<8.0e} Hz: mit {:8.3}  bare {:8.3} millideg/hr",
            rm.f_lo_hz, rm.f_hi_hz, rm.rms, rb.rms
        );
    }
    // Below 1e-2 Hz the loop holds the vertical: better (the azimuth still follows the ground,
    // so the Earth-rate term of ψ·cos λ remains).
    for k in 0..4 {
        assert!(m.rows[k].rms < 0.9 * b.rows[k].rms, "band {k}");
    }
    // 1e-2–1e-1 Hz holds the servo's resonance (0.6–0.71 cycle/min = 0.010–0.012 Hz and the
    // amplification up to ~0.03 Hz): worse.
    assert!(m.rows[4].rms > 1.1 * b.rows[4].rms);
    // Above 0.1 Hz the platform follows its base: the same.
    for k in 5..8 {
        assert!(
            (m.rows[k].rms / b.rows[k].rms - 1.0).abs() < 0.01,
            "band {k}"
        );
    }
}

/// A report whose run is negligible (the band tables are predictions of the full spectrum).
fn six_hours_prediction(design: &str) -> RunReport {
    let mut spec = RunSpec {
        platform: Design::named(design).unwrap(),
        procedure: vec![padsim_testbench::Procedure::GyroDriftFilter(
            Default::default(),
        )],
        ..Default::default()
    };
    spec.run.duration_s = 250.0;
    spec.run.warmup_s = 120.0;
    run(&spec).unwrap()
}

#[test]
fn coarse_ground_stream_is_predicted_through_its_interpolation_and_images() {
    // Ground at 10 Hz: the Catmull–Rom interpolation of the ground block and the cut at 5 Hz
    // change what a run sees by several percent; the prediction accounts for both
    // (DesignPrediction::seen), a naive band-limited integral of the model does not. Six
    // independent realisations (seeds 1–6) of 6 h each, so that the mean's standard error,
    // σ/√6, resolves the difference.
    use padsim_ground::{GroundSynth, Site};
    use padsim_testbench::predict::finite_run_weight;
    use padsim_testbench::{Signal, predict};
    const SEEDS: u64 = 6;
    let mut spec = RunSpec {
        platform: Design::named("bare-floor").unwrap(),
        procedure: vec![padsim_testbench::Procedure::GyroDriftFilter(
            Default::default(),
        )],
        ..Default::default()
    };
    spec.run.duration_s = 6.0 * 3600.0 + 600.0;
    spec.run.ground_rate_hz = 10.0;
    let (mut sum, mut predicted, mut se, mut measured_s) = (0.0, 0.0, 0.0, 0.0);
    for seed in 1..=SEEDS {
        spec.run.seed = seed;
        let r = run(&spec).unwrap();
        let m = r.metric(TAU_10S).unwrap();
        println!(
            "seed {seed}: {:.3} ± {:.3} millideg/hr (z {:+.2})",
            m.simulated,
            m.std_error,
            m.z_score().unwrap()
        );
        sum += m.simulated;
        predicted = m.predicted.unwrap();
        se = m.std_error;
        measured_s = r.metadata.measured_s;
    }
    let mean = sum / SEEDS as f64;
    let se_mean = se / (SEEDS as f64).sqrt();
    let site = Site::reference();
    let synth = GroundSynth::new(&site, 10.0, 1).unwrap();
    let pred = predict(&spec, &site, &synth, &[]).unwrap();
    let full = pred.ground_full(Signal::IndicatedError).unwrap();
    let tau = 10.0;
    let naive: Vec<f64> = pred
        .grid
        .f_hz
        .iter()
        .zip(&full)
        .map(|(f, s)| {
            if *f <= 5.0 {
                s * finite_run_weight(*f, measured_s)
                    / (1.0 + (2.0 * std::f64::consts::PI * f * tau).powi(2))
            } else {
                0.0
            }
        })
        .collect();
    let naive = pred.grid.integrate_all(&naive).sqrt() / padsim_testbench::MILLIDEG_PER_HR_RAD_S;
    let (z, z_naive) = ((mean - predicted) / se_mean, (mean - naive) / se_mean);
    println!(
        "ground at 10 Hz, mean of {SEEDS} runs {mean:.3} ± {se_mean:.3}: predicted {predicted:.3} (z {z:+.2}); \
         naive band-limited {naive:.3} (z {z_naive:+.2}) millideg/hr"
    );
    assert!(z.abs() <= 3.0, "z = {z}");
    assert!(
        z_naive.abs() > 3.0,
        "the naive prediction should be distinguishable: z = {z_naive}"
    );
}
