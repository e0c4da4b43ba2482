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
    assert_eq!(names, Design::NAMES, "every registered design, in registry order");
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

/// δx rms of the MIT loop on the reference site, from its closed form (δ/θ₀ = H on the tilt
/// about north, δ/(a/g) = H − 1 on the acceleration the vial reads as that tilt, −a_y), over
/// what a run of `measured_s` shows (`1 − sinc²(πfT)`), up to the ground stream's 50 Hz.
fn mit_delta_rms_closed_form(p: &padsim_platforms::MitLevelVialParams, measured_s: f64) -> f64 {
    let tilt = site_psd(Channel::TiltX);
    let accel = site_psd(Channel::AccelY);
    let g2 = STANDARD_GRAVITY_M_S2 * STANDARD_GRAVITY_M_S2;
    log_integral(0.0, 50.0, |f| {
        let h = mit_h(p, f);
        let x = PI * f * measured_s;
        let run = 1.0 - (x.sin() / x).powi(2);
        (h.norm_sqr() * tilt(f) + (h - 1.0).norm_sqr() * accel(f) / g2) * run
    })
    .sqrt()
}

/// A perturbation of `mit-level-vial`'s loop gain K sized from its closed form: the smallest
/// factor of a ladder that moves δx's expectation on the short bench by more than twice the
/// bench's tolerance for it (k for the six metrics one design compares, and the standard errors
/// of the baseline and of the perturbed run, which scale with δ). The loop stays stable
/// (K < (τ₁ + I/C)/(τ₁·I/C)).
#[test]
fn a_loop_gain_perturbed_beyond_its_tolerance_fails_the_bench() {
    let base = baseline();
    let b = base.design("mit-level-vial").expect("a baseline for mit-level-vial");
    let Design::MitLevelVial(p0) = &b.design else {
        panic!("the mit-level-vial entry holds another design");
    };
    let old = b
        .metrics
        .iter()
        .find(|m| m.name == "platform-error/delta_x")
        .unwrap();
    let measured_s = {
        let r = &base.runs[0];
        r.duration_s - r.warmup_s
    };
    let k6 = Tolerances::for_count(6).k;
    let rms0 = mit_delta_rms_closed_form(p0, measured_s);
    let k_max = (p0.vial.time_constant_s + p0.inertia_over_damping_s)
        / (p0.vial.time_constant_s * p0.inertia_over_damping_s);
    let (factor, ratio) = [1.25, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0]
        .into_iter()
        .map(|x| {
            let mut p = p0.clone();
            p.loop_gain_per_s *= x;
            (x, mit_delta_rms_closed_form(&p, measured_s) / rms0)
        })
        .find(|&(x, r)| {
            let tol = k6 * old.std_error * (1.0 + r * r).sqrt();
            p0.loop_gain_per_s * x < k_max && (old.simulated * (r - 1.0)).abs() > 2.0 * tol
        })
        .expect("a stable gain moving δ beyond twice its tolerance");
    let gain = p0.loop_gain_per_s * factor;
    println!(
        "K = {} → {gain} 1/s (×{factor}): closed-form δx ratio {ratio:.4} (δx {} ± {} arcsec, \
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
        c.notes.iter().any(|n| n.contains("platform.params.loop_gain_per_s")),
        "{:?}",
        c.notes
    );
    let failed = |metric: &str, q: Quantity| {
        c.failures()
            .iter()
            .any(|x| x.metric == metric && x.quantity == q)
    };
    assert!(failed("platform-error/delta_x", Quantity::Simulated));
    assert!(failed("platform-error/delta_x", Quantity::Predicted));
    // The bench's prediction moved as the closed form says (an independent check of the
    // perturbed run's δ), and its simulated value within its statistical error of that.
    let new = report.designs[0].metric("platform-error/delta_x").unwrap();
    let pred_ratio = new.predicted.unwrap() / old.predicted.unwrap();
    assert!(
        (pred_ratio / ratio - 1.0).abs() < 0.01,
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
        .args(["bench", "designs", "--short", "--quiet", "--design", "mit-level-vial"])
        .arg("--set")
        .arg(format!("mit-level-vial:platform.params.loop_gain_per_s={gain}"))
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
        .args(["bench", "designs", "--short", "--quiet", "--design", "bare-floor"])
        .arg("--json")
        .arg(&json)
        .arg("--markdown")
        .arg(&md)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("\nPASS: 6 of 6 simulated values"), "{stdout}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["report"]["designs"][0]["design"]["name"], "bare-floor");
    assert_eq!(v["comparison"]["tolerances"]["simulated_compared"], 6);
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(
        text.starts_with("<!-- made by `padsim bench designs --short --design bare-floor --markdown "),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // Bad input: one line naming the argument.
    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .current_dir(root())
        .args(["bench", "designs", "--short", "--set", "mit-level-vial:platform.params.loop_gain=0.1"])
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
    let f_iso = stages
        .iter()
        .map(|s| s.natural_freq_hz)
        .fold(0.0, f64::max)
        * 2f64.sqrt();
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
            let bound = if tilt_and_translation_only(&m) { t_max } else { 1.0 };
            println!(
                "{design} vs {reference}, {m}, band {f1}–{} Hz: ratio {:.4} (bound {bound:.4})",
                band(i).1,
                a / b
            );
            assert!(a <= bound * b * (1.0 + 1e-9), "{design} {m} band {i}: {a} vs {b}");
            judged += 1;
        }
    }
    judged
}

fn passive_stages(p: &padsim_platforms::PassiveInertiaParams) -> Vec<padsim_platforms::designs::passive_inertia::SpringDamperParams> {
    assert_eq!(p.suspension_height_m, 0.0, "the orderings below assume uncoupled stages");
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
    let n = assert_passive_stage_isolates(report, "passive-inertia", "bare-floor", &passive_stages(p));
    assert!(n > 0, "no Table I band lies above √2·f_n");
    let Design::ActiveOverPassive(q) = &report.design("active-over-passive").unwrap().design
    else {
        panic!()
    };
    let Design::GyroAccelServo(gas) = &report.design("gyro-accel-servo").unwrap().design else {
        panic!()
    };
    assert_eq!(&q.active, gas, "the same servo in both, so the passive stage is the difference");
    let n = assert_passive_stage_isolates(
        report,
        "active-over-passive",
        "gyro-accel-servo",
        &passive_stages(&q.passive),
    );
    assert!(n > 0);
    // The ranking says so too: better only in bands reaching above √2·f_n.
    let r = Ranking::of(report);
    let f_iso = 2f64.sqrt() * passive_stages(p).iter().map(|s| s.natural_freq_hz).fold(0.0, f64::max);
    for proc_name in ["platform-error", "gyro-drift-filter", "block-average"] {
        let better = r.bands_with("passive-inertia", proc_name, Verdict::Better);
        assert!(better.iter().all(|&i| band(i).1 > f_iso), "{proc_name}: {better:?}");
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
    let (mut lo, mut hi) = (1e-4, 1e-1);
    for _ in 0..100 {
        let mid: f64 = (lo * hi as f64).sqrt();
        if mit_h(p, mid).norm() < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let f_c = lo;
    println!("mit-level-vial: |δ/θ₀| = 1 at {f_c:.5} Hz ({:.3} cycle/min)", 60.0 * f_c);
    assert!((60.0 * f_c - 0.381).abs() < 0.002, "NOTES.md: crossing 1 at 0.381 cycle/min");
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
            let a_over_t =
                log_integral(f1, f2, |f| accel(f) / g2) / log_integral(f1, f2, |f| tilt(f));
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
    assert!(below >= 3 && above >= 4, "{below} bands below, {above} above");
    let r = Ranking::of(report);
    assert!(r
        .bands_with("mit-level-vial", "platform-error", Verdict::Better)
        .iter()
        .all(|&i| band(i).1 <= f_c));
    assert_eq!(
        r.bands_with("mit-level-vial", "platform-error", Verdict::Worse),
        vec![4],
        "the 0.01–0.1 Hz band holds the loop's resonance (|H| peaks at 1.37 near 0.012 Hz)"
    );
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
        let setup = padsim_bench::setup::design_setup(&root().join("scenarios"), design, &[])
            .unwrap();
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
                println!("{}: band {f1}–{f2} Hz, a/g share: blend {b:.3e} < vial {m:.3e}", ma.signal);
                assert!(b < m, "{} band {i}: blend {b} vs vial {m}", ma.signal);
                judged += 1;
            }
            if ma.rows[i].rms >= mt.rows[i].rms {
                dominated += 1;
                let (m, b) = (
                    band_rms(report, "mit-level-vial", &ma.signal, i),
                    band_rms(report, "nortronics-blend", &ma.signal, i),
                );
                println!("{}: band {f1}–{f2} Hz is a/g-dominated for the vial: blend {b:.3e} vs vial {m:.3e}", ma.signal);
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
/// 10 Hz (Table I's first column), where the blend's gyro loop holds the platform in inertial
/// space (0.0015 Hz to its 2-Hz bandwidth: its band ratios to the bare floor there are
/// 0.002–0.3) while the level vial's acts only below ~0.01 Hz and amplifies around it; the
/// pendulum and the Figure 29 servo, with loops of ~0.03–0.05 Hz, lie between. The simulated
/// values, on the same ground, keep that order beyond their statistical errors.
#[test]
fn the_simulated_drift_test_ranks_the_active_loops_by_bandwidth() {
    let report = short();
    let m = |d: &str| report.design(d).unwrap().metric("gyro-drift-filter/tau_10s").unwrap().clone();
    let k = 3.0;
    for (better, worse) in [
        ("nortronics-blend", "gyro-accel-servo"),
        ("nortronics-blend", "pendulum-controlled"),
        ("gyro-accel-servo", "mit-level-vial"),
        ("pendulum-controlled", "mit-level-vial"),
    ] {
        let (a, b) = (m(better), m(worse));
        let z = (b.simulated - a.simulated) / (a.std_error.powi(2) + b.std_error.powi(2)).sqrt();
        println!("{better} {:.3} ± {:.3} < {worse} {:.3} ± {:.3}: z = {z:.1}", a.simulated, a.std_error, b.simulated, b.std_error);
        assert!(z > k, "{better} vs {worse}: z = {z}");
        assert!(a.predicted.unwrap() < b.predicted.unwrap());
    }
}
