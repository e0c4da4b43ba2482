//! The design regression bench (`padsim bench designs`, `padsim_bench`) and the ranking it
//! makes, on the shortened bench CI runs:
//!
//! - it passes on its committed baseline (`benches/baselines/designs.json`, section `short`);
//! - a design parameter perturbed by more than its tolerance implies fails it, simulated
//!   values and predictions both — the perturbation sized from the design's closed form, not
//!   guessed — and a parameter moved by a millionth fails on its predictions alone (through the
//!   real binary, with the table of old, new, change and tolerance);
//! - the ranking's per-band predictions keep the orderings the designs' closed forms imply, and
//!   the simulated drift test one of them within its statistical error.

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use nalgebra::Complex;
use padsim_bench::{
    BaselineFile, BenchConfig, BenchReport, Length, NoProgress, Override, Quantity, Ranking,
    Section, Tolerances, Verdict, compare, summary,
};
use padsim_ground::{Channel, Site};
use padsim_platforms::frame::STANDARD_GRAVITY_M_S2;
use padsim_platforms::{Design, designs::passive_inertia::transmissibility};
use padsim_spectra::reference::TABLE_I_BAND_EDGES_HZ;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The short bench of every design, run once for every test here.
fn short() -> &'static BenchReport {
    static REPORT: OnceLock<BenchReport> = OnceLock::new();
    REPORT.get_or_init(|| {
        let config = BenchConfig::new(Length::Short, root().join("scenarios"));
        padsim_bench::run(&config, &NoProgress).unwrap_or_else(|e| panic!("{e}"))
    })
}

fn baseline() -> Section {
    let path = root().join("benches/baselines/designs.json");
    let file = BaselineFile::load(&path)
        .unwrap_or_else(|e| panic!("{e}"))
        .unwrap_or_else(|| panic!("{}: missing", path.display()));
    file.section(Length::Short)
        .unwrap_or_else(|| panic!("{}: no short section", path.display()))
        .clone()
}

#[test]
fn the_short_design_bench_passes_on_its_committed_baseline() {
    let report = short();
    let names: Vec<&str> = report.designs.iter().map(|d| d.name()).collect();
    assert_eq!(
        names,
        Design::NAMES,
        "every registered design, in registry order"
    );
    let c = compare(report, &baseline(), true);
    println!("{}", summary(&c));
    assert!(c.passed(), "{}", summary(&c));
    // δ per axis, the drift test at 10 s and 30 s, the block average at 5 s and 50 s.
    assert_eq!(c.tolerances.simulated_compared, 6 * Design::NAMES.len());
    assert!(
        c.checks
            .iter()
            .filter(|x| x.quantity == Quantity::Predicted)
            .count()
            == 6 * Design::NAMES.len(),
        "every metric of these linear designs has a prediction"
    );
    // Same seed, same code: nothing moved at all.
    assert!(c.moved().is_empty(), "{:?}", c.moved());
}

/// One design on one thread gives the same bits as the whole bench on the default pool.
#[test]
fn the_bench_is_bit_identical_whatever_the_thread_count() {
    let mut config = BenchConfig::new(Length::Short, root().join("scenarios"));
    config.designs = vec!["bare-floor".into()];
    config.threads = 1;
    let one = padsim_bench::run(&config, &NoProgress).unwrap();
    let all = short().design("bare-floor").unwrap();
    assert_eq!(one.designs[0].metrics, all.metrics);
    assert_eq!(one.designs[0].bands, all.bands);
}

/// `∫ g(f) df` over `[f1, f2]` (`f1` may be 0: from 1e-12 Hz) by the trapezoid rule in `ln f`,
/// 400 points per decade.
fn log_integral(f1: f64, f2: f64, g: impl Fn(f64) -> f64) -> f64 {
    let a = f1.max(1e-12).ln();
    let b = f2.ln();
    let n = ((b - a) / std::f64::consts::LN_10 * 400.0).ceil().max(2.0) as usize;
    let h = (b - a) / n as f64;
    (0..=n)
        .map(|i| {
            let f = (a + i as f64 * h).exp();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * g(f) * f * h
        })
        .sum()
}

/// The reference site's PSD of `ch` in SI²/Hz.
fn site_psd(ch: Channel) -> impl Fn(f64) -> f64 {
    let site = Site::builtin("reference").unwrap();
    let spec = site.channel(ch).clone();
    move |f| spec.psd.value(f) * spec.si_per_unit * spec.si_per_unit
}

/// The MIT loop's δ/θ₀ (its closed form, `MitLevelVialParams::delta_over_theta`).
fn mit_h(p: &padsim_platforms::MitLevelVialParams, f: f64) -> Complex<f64> {
    let (re, im) = p.delta_over_theta(f);
    Complex::new(re, im)
}

/// `sinc²(x)`, its oscillation averaged (`1/(2x²)`) where a 400-per-decade grid cannot
/// resolve it.
fn sinc2(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0
    } else if x.abs() > 50.0 {
        0.5 / (x * x)
    } else {
        (x.sin() / x).powi(2)
    }
}

/// The horizontal accelerometer's block average (T) on the MIT platform, from its closed form.
/// The accelerometer along north reads the specific force the east-axis vial reads,
/// `g·δy + a_x`, and the loop makes `δy = H·θy + (H − 1)·a_x/g`, so it reads `H·(g·θy + a_x)`:
/// `H` times what it reads on the bare floor. Through its lag `1/(1 + τa s)` and the spread of
/// `K` block means of `T` about their mean (`sinc²(πfT) − sinc²(πfKT)`), up to the ground
/// stream's 50 Hz: the rms.
fn mit_block_average_closed_form(
    p: &padsim_platforms::MitLevelVialParams,
    tau_a: f64,
    t: f64,
    measured_s: f64,
) -> f64 {
    let tilt = site_psd(Channel::TiltY);
    let accel = site_psd(Channel::AccelX);
    let g2 = STANDARD_GRAVITY_M_S2 * STANDARD_GRAVITY_M_S2;
    log_integral(1e-9, 50.0, |f| {
        let lag = 1.0 / (1.0 + (2.0 * PI * f * tau_a).powi(2));
        let w = sinc2(PI * f * t) - sinc2(PI * f * measured_s);
        mit_h(p, f).norm_sqr() * (g2 * tilt(f) + accel(f)) * lag * w.max(0.0)
    })
    .sqrt()
}

/// A perturbation of `mit-level-vial`'s loop gain K sized from its closed form: the first
/// factor of a ladder (either side of 1) that moves the block average's expectation (T = 5 s,
/// the metric of smallest relative standard error) on the short bench by more than twice the
/// bench's tolerance for it — k for the six metrics one design compares, and the standard
/// errors of the baseline and of the perturbed run (taken to scale with the value). The loop
/// stays stable (K < (τ₁ + I/C)/(τ₁·I/C)).
#[test]
fn a_loop_gain_perturbed_beyond_its_tolerance_fails_the_bench() {
    const METRIC: &str = "block-average/T_5s";
    let base = baseline();
    let b = base
        .design("mit-level-vial")
        .expect("a baseline for mit-level-vial");
    let Design::MitLevelVial(p0) = &b.design else {
        panic!("the mit-level-vial entry holds another design");
    };
    let old = b.metrics.iter().find(|m| m.name == METRIC).unwrap();
    let accel_run = &base.runs[1];
    let padsim_testbench::Instrument::Accelerometer(acc) = &accel_run.setup.instrument else {
        panic!("the second run is the accelerometer's");
    };
    let measured_s = accel_run.duration_s - accel_run.warmup_s;
    let blocks = (measured_s / 5.0).floor();
    let tau_a = acc.sensor.time_constant_s;
    let at = |p: &padsim_platforms::MitLevelVialParams| {
        mit_block_average_closed_form(p, tau_a, 5.0, blocks * 5.0)
    };
    let v0 = at(p0);
    println!(
        "closed form {:.4} µg against the baseline's prediction {:.4} µg",
        v0 / padsim_platforms::frame::MICRO_G_M_S2,
        old.predicted.unwrap()
    );
    // The closed form leaves out the samples' aliasing and the ground stream's interpolation,
    // which the prediction keeps: 0.1 % here.
    assert!(
        (v0 / padsim_platforms::frame::MICRO_G_M_S2 / old.predicted.unwrap() - 1.0).abs() < 0.01
    );
    let k6 = Tolerances::for_count(6).k;
    let k_max = (p0.vial.time_constant_s + p0.inertia_over_damping_s)
        / (p0.vial.time_constant_s * p0.inertia_over_damping_s);
    let (factor, ratio) = [
        0.8,
        1.25,
        2.0 / 3.0,
        1.5,
        0.5,
        2.0,
        1.0 / 3.0,
        3.0,
        0.25,
        4.0,
    ]
    .into_iter()
    .map(|x| {
        let mut p = p0.clone();
        p.loop_gain_per_s *= x;
        (x, at(&p) / v0)
    })
    .find(|&(x, r)| {
        let tol = k6 * old.std_error * (1.0 + r * r).sqrt();
        p0.loop_gain_per_s * x < k_max && (old.simulated * (r - 1.0)).abs() > 2.0 * tol
    })
    .expect("a stable gain moving the metric beyond twice its tolerance");
    let gain = p0.loop_gain_per_s * factor;
    println!(
        "K = {} → {gain} 1/s (×{factor:.4}): closed-form {METRIC} ratio {ratio:.4} ({} ± {} µg; \
         tolerance k = {k6:.3} × √(se² + se'²))",
        p0.loop_gain_per_s, old.simulated, old.std_error
    );

    let mut config = BenchConfig::new(Length::Short, root().join("scenarios"));
    config.designs = vec!["mit-level-vial".into()];
    config.overrides = vec![
        Override::parse(&format!(
            "mit-level-vial:platform.params.loop_gain_per_s={gain}"
        ))
        .unwrap(),
    ];
    let report = padsim_bench::run(&config, &NoProgress).unwrap();
    let c = compare(&report, &base, false);
    println!("{}", summary(&c));
    assert!(!c.passed());
    assert_eq!(c.tolerances.simulated_compared, 6);
    assert!(
        c.notes
            .iter()
            .any(|n| n.contains("platform.params.loop_gain_per_s")),
        "{:?}",
        c.notes
    );
    let failed = |metric: &str, q: Quantity| {
        c.failures()
            .iter()
            .any(|x| x.metric == metric && x.quantity == q)
    };
    assert!(failed(METRIC, Quantity::Simulated), "{}", summary(&c));
    assert!(failed(METRIC, Quantity::Predicted));
    // The bench's prediction moved as the closed form says (an independent check of the
    // perturbed run), and its simulated value lies within its statistical error of it.
    let new = report.designs[0].metric(METRIC).unwrap();
    let pred_ratio = new.predicted.unwrap() / old.predicted.unwrap();
    assert!(
        (pred_ratio / ratio - 1.0).abs() < 0.02,
        "prediction ratio {pred_ratio} vs closed form {ratio}"
    );
    let z = (new.simulated - new.predicted.unwrap()) / new.std_error;
    assert!(z.abs() < 5.0, "{new:?}");
}

/// A millionth of the loop gain moves no simulated value beyond its tolerance but every δ
/// prediction beyond 1e-9: the bench fails on the predictions alone, through the real binary,
/// with the table of old, new, change and tolerance and the parameter named.
#[test]
fn a_loop_gain_moved_by_a_millionth_fails_on_its_predictions_alone() {
    let base = baseline();
    let Design::MitLevelVial(p0) = &base.design("mit-level-vial").unwrap().design else {
        panic!("the mit-level-vial entry holds another design");
    };
    let gain = p0.loop_gain_per_s * (1.0 + 1e-6);
    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .current_dir(root())
        .args([
            "bench",
            "designs",
            "--short",
            "--quiet",
            "--design",
            "mit-level-vial",
        ])
        .arg("--set")
        .arg(format!(
            "mit-level-vial:platform.params.loop_gain_per_s={gain}"
        ))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(!out.status.success());
    assert!(
        stderr.starts_with("error: the design bench failed: ") && stderr.lines().count() == 1,
        "{stderr}"
    );
    assert!(
        stdout.contains("note: design `mit-level-vial` runs other than its baseline: platform.params.loop_gain_per_s: 0.04135 →"),
        "{stdout}"
    );
    let header = stdout
        .lines()
        .find(|l| l.starts_with("design ") && l.contains(" old "))
        .expect("the failures' table");
    for col in ["metric", "quantity", "old", "new", "change", "tolerance"] {
        assert!(header.contains(col), "{header}");
    }
    let fails: Vec<&str> = stdout.lines().filter(|l| l.ends_with("FAIL")).collect();
    assert!(
        fails
            .iter()
            .any(|l| l.contains("platform-error/delta_x") && l.contains("predicted")),
        "{stdout}"
    );
    assert!(
        fails.iter().all(|l| l.contains(" predicted ")),
        "only predictions fail: {fails:?}"
    );
}

/// The bench through the binary for one design: passes, writes its JSON and Markdown.
#[test]
fn the_bench_runs_through_the_binary_and_writes_its_outputs() {
    let dir = std::env::temp_dir().join(format!("padsim-bench-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (json, md) = (dir.join("bench.json"), dir.join("ranking.md"));
    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .current_dir(root())
        .args([
            "bench",
            "designs",
            "--short",
            "--quiet",
            "--design",
            "bare-floor",
        ])
        .arg("--json")
        .arg(&json)
        .arg("--markdown")
        .arg(&md)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("\nPASS: 6 of 6 simulated values"),
        "{stdout}"
    );
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["report"]["designs"][0]["design"]["name"], "bare-floor");
    assert_eq!(v["comparison"]["tolerances"]["simulated_compared"], 6);
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(
        text.starts_with(
            "<!-- made by `padsim bench designs --short --design bare-floor --markdown "
        ),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // Bad input: one line naming the argument.
    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .current_dir(root())
        .args([
            "bench",
            "designs",
            "--short",
            "--set",
            "mit-level-vial:platform.params.loop_gain=0.1",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.starts_with("error: --set mit-level-vial:platform.params.loop_gain=0.1: ")
            && stderr.contains("loop_gain")
            && stderr.lines().count() == 1,
        "{stderr}"
    );
}

// ---------------------------------------------------------------------------------------------
// Orderings
// ---------------------------------------------------------------------------------------------

/// `(f_lo, f_hi)` of Table I band `i`.
fn band(i: usize) -> (f64, f64) {
    (TABLE_I_BAND_EDGES_HZ[i], TABLE_I_BAND_EDGES_HZ[i + 1])
}

/// Band `i`'s rms of metric `metric` (the ground's share over its whole spectrum) for `design`.
fn band_rms(report: &BenchReport, design: &str, metric: &str, i: usize) -> f64 {
    report
        .design(design)
        .and_then(|d| d.band_table(metric))
        .unwrap_or_else(|| panic!("{design}: no band table of {metric}"))
        .rows[i]
        .rms
}

/// Every metric with a band table (the same for every design).
fn band_metrics(report: &BenchReport) -> Vec<String> {
    report.designs[0]
        .bands
        .iter()
        .map(|b| b.signal.clone())
        .collect()
}

/// Whether a metric reads only the platform's tilt and translation — δ, and the horizontal
/// accelerometer's block average — and not its azimuth, which no design isolates (the passive
/// stage's yaw is rigid; the levelling loops do not act on it). The gyro under test also
/// senses the case's angular acceleration about its output axis (vertical for a horizontal
/// input axis), so the drift test reads the azimuth.
fn tilt_and_translation_only(metric: &str) -> bool {
    metric.starts_with("platform-error/") || metric.starts_with("block-average/")
}

/// Above `√2·f_n` a spring–damper stage transmits `|T| < 1`, falling with frequency
/// (`|T|² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²)`). A design that puts such a stage (with
/// `suspension_height_m = 0`: tilt and translation uncoupled) under what another design
/// carries responds to each ground channel as that design times `T` of the channel's stage
/// (tilts: the rotation stage, accelerations: the translation or vertical stage), the azimuth
/// times 1. The channels are independent, so in a band `[f1, f2]` with `f1 ≥ √2·f_n` of every
/// stage the band's mean square is at most the other's — and at most `max |T(f1)|²` times it
/// for a metric that does not read the azimuth; in a band with `f2 ≤ √2·f_n` of every stage
/// (`|T| ≥ 1`) it is at least the other's.
fn assert_passive_stage_isolates(
    report: &BenchReport,
    design: &str,
    reference: &str,
    stages: &[padsim_platforms::designs::passive_inertia::SpringDamperParams],
) -> usize {
    let f_iso = stages.iter().map(|s| s.natural_freq_hz).fold(0.0, f64::max) * 2f64.sqrt();
    let f_amp = stages
        .iter()
        .map(|s| s.natural_freq_hz)
        .fold(f64::INFINITY, f64::min)
        * 2f64.sqrt();
    let mut judged = 0;
    for i in 0..TABLE_I_BAND_EDGES_HZ.len() - 1 {
        let (f1, f2) = band(i);
        if f2 <= f_amp {
            // Below √2·f_n every stage transmits |T| ≥ 1: no band there can be better.
            for m in band_metrics(report) {
                let (a, b) = (
                    band_rms(report, design, &m, i),
                    band_rms(report, reference, &m, i),
                );
                assert!(a >= b * (1.0 - 1e-9), "{design} {m} band {i}: {a} vs {b}");
            }
            judged += 1;
            continue;
        }
        if f1 < f_iso {
            continue;
        }
        let t_max = stages
            .iter()
            .map(|s| transmissibility(s, f1).norm())
            .fold(0.0, f64::max);
        assert!(t_max < 1.0);
        for m in band_metrics(report) {
            let (a, b) = (
                band_rms(report, design, &m, i),
                band_rms(report, reference, &m, i),
            );
            let bound = if tilt_and_translation_only(&m) {
                t_max
            } else {
                1.0
            };
            println!(
                "{design} vs {reference}, {m}, band {f1}–{} Hz: ratio {:.4} (bound {bound:.4})",
                band(i).1,
                a / b
            );
            assert!(
                a <= bound * b * (1.0 + 1e-9),
                "{design} {m} band {i}: {a} vs {b}"
            );
            judged += 1;
        }
    }
    judged
}

fn passive_stages(
    p: &padsim_platforms::PassiveInertiaParams,
) -> Vec<padsim_platforms::designs::passive_inertia::SpringDamperParams> {
    assert_eq!(
        p.suspension_height_m, 0.0,
        "the orderings below assume uncoupled stages"
    );
    vec![
        p.axis_x.translation.clone(),
        p.axis_x.rotation.clone(),
        p.axis_y.translation.clone(),
        p.axis_y.rotation.clone(),
        p.vertical.clone(),
    ]
}

#[test]
fn passive_isolation_beats_what_it_carries_above_its_natural_frequencies() {
    let report = short();
    let Design::PassiveInertia(p) = &report.design("passive-inertia").unwrap().design else {
        panic!()
    };
    let n =
        assert_passive_stage_isolates(report, "passive-inertia", "bare-floor", &passive_stages(p));
    assert!(n > 0, "no Table I band lies above √2·f_n");
    let Design::ActiveOverPassive(q) = &report.design("active-over-passive").unwrap().design else {
        panic!()
    };
    let Design::GyroAccelServo(gas) = &report.design("gyro-accel-servo").unwrap().design else {
        panic!()
    };
    assert_eq!(
        &q.active, gas,
        "the same servo in both, so the passive stage is the difference"
    );
    let n = assert_passive_stage_isolates(
        report,
        "active-over-passive",
        "gyro-accel-servo",
        &passive_stages(&q.passive),
    );
    assert!(n > 0);
    // The ranking says so too: better only in bands reaching above √2·f_n.
    let r = Ranking::of(report);
    let f_iso = 2f64.sqrt()
        * passive_stages(p)
            .iter()
            .map(|s| s.natural_freq_hz)
            .fold(0.0, f64::max);
    for proc_name in ["platform-error", "gyro-drift-filter", "block-average"] {
        let better = r.bands_with("passive-inertia", proc_name, Verdict::Better);
        assert!(
            better.iter().all(|&i| band(i).1 > f_iso),
            "{proc_name}: {better:?}"
        );
    }
}

/// `mit-level-vial` against the bare floor, from its closed form `H = δ/θ₀`: the bare floor's
/// δ is the ground's tilt, the MIT platform's is `H·θ + (H − 1)·a/g`, so per band
/// `ratio² = (∫|H|²S_θ + ∫|H − 1|²S_a/g²)/∫S_θ`. Below the frequency where |H| = 1 the ratio is
/// at most `√(max|H|² + max|H − 1|²·∫S_a/g²/∫S_θ)`; above it, at least `min |H| ≥ 1` — the
/// loop amplifies what it cannot follow ("over short periods … the system appears to act as an
/// amplifier").
#[test]
fn the_level_vial_loop_rejects_slow_tilt_and_amplifies_near_its_natural_frequency() {
    let report = short();
    let Design::MitLevelVial(p) = &report.design("mit-level-vial").unwrap().design else {
        panic!()
    };
    // |H(f_c)| = 1, by bisection on [1e-4, 1e-1] Hz (|H| grows through 1 there).
    let (mut lo, mut hi) = (1e-4f64, 1e-1f64);
    for _ in 0..100 {
        let mid: f64 = (lo * hi).sqrt();
        if mit_h(p, mid).norm() < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let f_c = lo;
    println!(
        "mit-level-vial: |δ/θ₀| = 1 at {f_c:.5} Hz ({:.3} cycle/min)",
        60.0 * f_c
    );
    assert!(
        (60.0 * f_c - 0.381).abs() < 0.002,
        "NOTES.md: crossing 1 at 0.381 cycle/min"
    );
    let tilt = site_psd(Channel::TiltX);
    let accel = site_psd(Channel::AccelY);
    let g2 = STANDARD_GRAVITY_M_S2 * STANDARD_GRAVITY_M_S2;
    let (mut below, mut above) = (0, 0);
    for i in 0..TABLE_I_BAND_EDGES_HZ.len() - 1 {
        let (f1, f2) = band(i);
        let grid: Vec<f64> = (0..=400)
            .map(|k| (f1.max(1e-12).ln() + (f2.ln() - f1.max(1e-12).ln()) * k as f64 / 400.0).exp())
            .collect();
        let h: Vec<f64> = grid.iter().map(|&f| mit_h(p, f).norm()).collect();
        let h1: Vec<f64> = grid.iter().map(|&f| (mit_h(p, f) - 1.0).norm()).collect();
        let ratio = band_rms(report, "mit-level-vial", "platform-error/delta_x", i)
            / band_rms(report, "bare-floor", "platform-error/delta_x", i);
        if f2 <= f_c {
            let a_over_t = log_integral(f1, f2, |f| accel(f) / g2) / log_integral(f1, f2, &tilt);
            let hmax = h.iter().cloned().fold(0.0, f64::max);
            let h1max = h1.iter().cloned().fold(0.0, f64::max);
            let bound = (hmax * hmax + h1max * h1max * a_over_t).sqrt();
            println!("band {f1}–{f2} Hz: ratio {ratio:.3e} ≤ {bound:.3e}");
            assert!(bound < 1.0 && ratio <= bound * (1.0 + 1e-3), "band {i}");
            below += 1;
        } else if f1 >= f_c {
            let hmin = h.iter().cloned().fold(f64::INFINITY, f64::min);
            println!("band {f1}–{f2} Hz: ratio {ratio:.4} ≥ {hmin:.4}");
            assert!(hmin >= 1.0 && ratio >= hmin * (1.0 - 1e-3), "band {i}");
            above += 1;
        }
    }
    assert!(
        below >= 3 && above >= 4,
        "{below} bands below, {above} above"
    );
    // The ranking's verdicts: better only in bands reaching below the crossing, worse only in
    // bands reaching above it — and worse in the 0.01–0.1 Hz band, which holds the loop's
    // resonance (|H| peaks at 1.37 near 0.012 Hz).
    let r = Ranking::of(report);
    let better = r.bands_with("mit-level-vial", "platform-error", Verdict::Better);
    let worse = r.bands_with("mit-level-vial", "platform-error", Verdict::Worse);
    assert!(better.iter().all(|&i| band(i).0 < f_c), "{better:?}");
    assert!(worse.iter().all(|&i| band(i).1 > f_c), "{worse:?}");
    assert!(worse.contains(&4), "{worse:?}");
}

/// The Nortronics blend against the level vial on the path the vial cannot tell from tilt,
/// the horizontal acceleration. The vial loop's `δ/(a/g) = H − 1` is ≈ −1 up to its ~0.006-Hz
/// crossing and falls as `K/(τ₁·(I/C)·ω³)` above; the blend's accelerometer erection
/// (`NortronicsBlendParams::responses`) is ≈ −1 only below its 0.0015-Hz transition and falls as
/// `K_a/ω` above it (plus the control gyros' g-sensitivity, which the per-axis closed form
/// leaves out: its docs put it 5–200 times below the vial's above 0.5 Hz). So in every band
/// wholly above the transition the blend's share of δ and of the drift test from the ground's
/// accelerations is smaller — checked here on the closed forms and on the predictions with
/// only the acceleration channels on. Where the vial loop's own error is dominated by a/g (its
/// acceleration share at least its tilt share) the blend beats it outright.
#[test]
fn the_blend_beats_the_level_vial_where_the_vial_sees_acceleration() {
    let report = short();
    let Design::MitLevelVial(mit) = &report.design("mit-level-vial").unwrap().design else {
        panic!()
    };
    let Design::NortronicsBlend(blend) = &report.design("nortronics-blend").unwrap().design else {
        panic!()
    };
    let f_t = blend.transition_freq_hz;
    let shares = |design: &str, sources: &[&str]| -> Vec<padsim_testbench::BandTable> {
        let setup =
            padsim_bench::setup::design_setup(&root().join("scenarios"), design, &[]).unwrap();
        let mut spec = padsim_bench::setup::run_spec(&setup, &Length::Short.runs()[0]);
        spec.run.sources = sources.iter().map(|s| s.to_string()).collect();
        padsim_testbench::ground_full_spectra(&spec)
            .unwrap()
            .iter()
            .map(|s| s.bands())
            .collect()
    };
    let accel = ["ground/accel_x", "ground/accel_y", "ground/accel_z"];
    let tilt = ["ground/tilt_x", "ground/tilt_y", "ground/azimuth_z"];
    let (mit_a, blend_a, mit_t) = (
        shares("mit-level-vial", &accel),
        shares("nortronics-blend", &accel),
        shares("mit-level-vial", &tilt),
    );
    let mut judged = 0;
    let mut dominated = 0;
    for (ma, (ba, mt)) in mit_a.iter().zip(blend_a.iter().zip(&mit_t)) {
        for i in 0..TABLE_I_BAND_EDGES_HZ.len() - 1 {
            let (f1, f2) = band(i);
            if f1 >= f_t {
                // The closed forms first: the blend's |δ/(a/g)| under the vial's across the band.
                for k in 0..=50 {
                    let f = (f1.ln() + (f2.ln() - f1.ln()) * k as f64 / 50.0).exp();
                    let vial = (mit_h(mit, f) - 1.0).norm();
                    let ours = blend.responses(f).1.norm();
                    assert!(ours < vial, "{f} Hz: blend {ours} vs vial {vial}");
                }
                let (m, b) = (ma.rows[i].rms, ba.rows[i].rms);
                println!(
                    "{}: band {f1}–{f2} Hz, a/g share: blend {b:.3e} < vial {m:.3e}",
                    ma.signal
                );
                assert!(b < m, "{} band {i}: blend {b} vs vial {m}", ma.signal);
                judged += 1;
            }
            if ma.rows[i].rms >= mt.rows[i].rms {
                dominated += 1;
                let (m, b) = (
                    band_rms(report, "mit-level-vial", &ma.signal, i),
                    band_rms(report, "nortronics-blend", &ma.signal, i),
                );
                println!(
                    "{}: band {f1}–{f2} Hz is a/g-dominated for the vial: blend {b:.3e} vs vial {m:.3e}",
                    ma.signal
                );
                assert!(b < m, "{} band {i}", ma.signal);
            }
        }
    }
    println!("{judged} band comparisons above the transition; {dominated} a/g-dominated bands");
    let above = (0..TABLE_I_BAND_EDGES_HZ.len() - 1)
        .filter(|&i| band(i).0 >= f_t)
        .count();
    assert_eq!(judged, above * mit_a.len());
}

/// From the simulation: the drift test at τ = 10 s holds most of its error between 1e-3 and
/// 10 Hz (Table I's first column). There the blend's gyro loop holds the platform in inertial
/// space (from its 0.0015-Hz transition to its 2-Hz bandwidth: its band ratios to the bare
/// floor are 0.002–0.3), where the Figure 29 servo's holds it only to its 0.047-Hz cutoff and
/// the pendulum's loop (0.038 Hz) and the level vial's (0.01 Hz, amplifying around it) less
/// still: the predictions order them blend < servo, pendulum < vial. On one ground realisation
/// the simulated differences must equal the predicted ones within k·√(se_a² + se_b²) (k for the
/// four pairs at α = 0.01, as the bench's own tolerance), and where the predicted gap is at
/// least 2k such errors — the run can show it — the simulated order must be the predicted one
/// beyond k errors.
#[test]
fn the_simulated_drift_test_ranks_the_active_loops_by_bandwidth() {
    let report = short();
    let m = |d: &str| {
        report
            .design(d)
            .unwrap()
            .metric("gyro-drift-filter/tau_10s")
            .unwrap()
            .clone()
    };
    let pairs = [
        ("nortronics-blend", "gyro-accel-servo"),
        ("nortronics-blend", "pendulum-controlled"),
        ("gyro-accel-servo", "mit-level-vial"),
        ("pendulum-controlled", "mit-level-vial"),
    ];
    let k = Tolerances::for_count(pairs.len()).k;
    let mut shown = 0;
    for (better, worse) in pairs {
        let (a, b) = (m(better), m(worse));
        let sigma = (a.std_error.powi(2) + b.std_error.powi(2)).sqrt();
        let gap_pred = b.predicted.unwrap() - a.predicted.unwrap();
        let gap_sim = b.simulated - a.simulated;
        println!(
            "{better} {:.3} ± {:.3} ({:.3}) < {worse} {:.3} ± {:.3} ({:.3}): simulated gap \
             {:.1} σ, predicted {:.1} σ",
            a.simulated,
            a.std_error,
            a.predicted.unwrap(),
            b.simulated,
            b.std_error,
            b.predicted.unwrap(),
            gap_sim / sigma,
            gap_pred / sigma
        );
        assert!(
            gap_pred > 0.0,
            "{better} vs {worse}: the predictions' order"
        );
        assert!(
            ((gap_sim - gap_pred) / sigma).abs() <= k,
            "{better} vs {worse}: simulated gap {gap_sim} vs predicted {gap_pred} (σ {sigma})"
        );
        if gap_pred >= 2.0 * k * sigma {
            assert!(gap_sim > k * sigma, "{better} vs {worse}");
            shown += 1;
        }
    }
    assert!(
        shown >= 2,
        "the blend's lead is shown by the short run itself"
    );
}
