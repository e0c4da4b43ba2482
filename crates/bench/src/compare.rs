//! A bench run against its baseline section: one [`Check`] per metric's simulated value and
//! per metric's prediction, with their tolerances ([`Tolerances`]), and the table of what
//! failed or moved.
//!
//! # The tolerances
//!
//! - **Simulated values** are estimates from a finite run; each carries its standard error
//!   (computed from the run length and the predicted spectrum of its signal). A change that
//!   leaves a design's physics alone but draws the run's randomness anew (a noise source
//!   added, the synthesis reorganised) makes the new value an estimate independent of the
//!   baseline's with the same expectation, so `z = (new − old)/√(se² + se_old²)` is about a
//!   standard normal. With `N` such comparisons in a bench, a bound `|z| ≤ k` with
//!   `P(|Z| > k) = α/N` keeps the chance that *any* of them fails by chance at most `α`
//!   (Bonferroni; no independence between the metrics needed): `α` = 0.01
//!   ([`FAMILY_FALSE_ALARM`]), so for the full bench's 56 comparisons `k` = 3.75 and for the
//!   short bench's 42, `k` = 3.67. With the realisation unchanged (same seed, same streams)
//!   the two values are strongly correlated and the difference much smaller: the bound is
//!   then conservative, and a change of the physics is caught once it moves a metric's
//!   expectation by more than about `k·√(se² + se_old²)`.
//! - **Predictions** are deterministic: the frequency-domain value of the same estimator on
//!   a fixed quadrature grid, with no random input, no adaptive step and no threads. On one
//!   build they repeat bit for bit; between builds or machines only rounding can differ — a
//!   libm's last bit, a summation order — which moves a value by a few ulps times the
//!   conditioning of the complex solves of `(jωI − A)` at each node (at most ~1e6 for these
//!   diagrams, whose modes span 1e-4 to 1e2 rad/s, so ~1e-10 relative). A relative tolerance of
//!   1e-9 ([`PREDICTION_REL_TOL`]) clears that and still catches any change of a parameter, a
//!   model or the prediction code that matters (a parameter changed by 1e-8 of itself moves the
//!   predictions by about as much).

use padsim_testbench::stats::normal_two_sided_quantile;
use serde::{Deserialize, Serialize};

use crate::baseline::Section;
use crate::engine::BenchReport;
use crate::text::{percent, plain, sig};

/// The chance that a bench whose designs did not change fails anyway (family-wise, over all
/// its simulated comparisons).
pub const FAMILY_FALSE_ALARM: f64 = 0.01;

/// The relative tolerance of a prediction.
pub const PREDICTION_REL_TOL: f64 = 1e-9;

/// The tolerances of one comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Family-wise false-alarm probability α.
    pub family_false_alarm: f64,
    /// Simulated values compared, N.
    pub simulated_compared: usize,
    /// `k` with `P(|Z| > k) = α/N`.
    pub k: f64,
    /// Relative tolerance of the predictions.
    pub prediction_rel_tol: f64,
}

impl Tolerances {
    /// For `n` simulated comparisons.
    pub fn for_count(n: usize) -> Tolerances {
        let k = if n == 0 {
            f64::INFINITY
        } else {
            normal_two_sided_quantile(FAMILY_FALSE_ALARM / n as f64)
        };
        Tolerances {
            family_false_alarm: FAMILY_FALSE_ALARM,
            simulated_compared: n,
            k,
            prediction_rel_tol: PREDICTION_REL_TOL,
        }
    }
}

/// What a check compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantity {
    /// The metric's simulated value.
    Simulated,
    /// The metric's prediction.
    Predicted,
}

impl Quantity {
    /// `simulated` or `predicted`.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Simulated => "simulated",
            Quantity::Predicted => "predicted",
        }
    }
}

/// One value against its baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Design name.
    pub design: String,
    /// Metric name.
    pub metric: String,
    /// The metric's unit.
    pub unit: String,
    /// What is compared.
    pub quantity: Quantity,
    /// The baseline's value (`None`: the baseline has none).
    pub old: Option<f64>,
    /// The new value (`None`: the run has none).
    pub new: Option<f64>,
    /// The baseline's standard error (simulated values).
    pub old_std_error: Option<f64>,
    /// The new standard error (simulated values).
    pub new_std_error: Option<f64>,
    /// The largest allowed `|new − old|`.
    pub tolerance: f64,
    /// Whether it passed.
    pub passed: bool,
}

impl Check {
    /// `new − old`, where both exist.
    pub fn change(&self) -> Option<f64> {
        Some(self.new? - self.old?)
    }
    /// Whether the value moved at all (any bit; a value appearing or vanishing too).
    pub fn moved(&self) -> bool {
        match (self.old, self.new) {
            (Some(a), Some(b)) => a.to_bits() != b.to_bits(),
            (None, None) => false,
            _ => true,
        }
    }
    /// `(new − old)/√(se² + se_old²)` of a simulated value.
    pub fn z(&self) -> Option<f64> {
        let s = (self.new_std_error?.powi(2) + self.old_std_error?.powi(2)).sqrt();
        (s > 0.0).then(|| self.change().map(|c| c / s)).flatten()
    }
}

/// A bench run against a baseline section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The tolerances.
    pub tolerances: Tolerances,
    /// Every check, design by design in registry order, each metric's simulated value then its
    /// prediction.
    pub checks: Vec<Check>,
    /// What makes the comparison fail besides the checks (another setup, a design without a
    /// baseline or a baseline without a design).
    pub problems: Vec<String>,
    /// What differs in how a design was run (its parameters, step): not failures in
    /// themselves, the reason to look at its checks.
    pub notes: Vec<String>,
}

impl Comparison {
    /// Whether the bench passes: no problem, every check within tolerance.
    pub fn passed(&self) -> bool {
        self.problems.is_empty() && self.checks.iter().all(|c| c.passed)
    }
    /// The checks that failed.
    pub fn failures(&self) -> Vec<&Check> {
        self.checks.iter().filter(|c| !c.passed).collect()
    }
    /// The checks whose value moved at all.
    pub fn moved(&self) -> Vec<&Check> {
        self.checks.iter().filter(|c| c.moved()).collect()
    }
}

/// Leaf values of `a` and `b` (JSON) that differ, as `path: a → b`.
fn json_differences(
    prefix: &str,
    a: &serde_json::Value,
    b: &serde_json::Value,
    out: &mut Vec<String>,
) {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => json_differences(&p, u, v, out),
                    (u, v) => out.push(format!(
                        "{p}: {} → {}",
                        u.map_or("(none)".into(), Value::to_string),
                        v.map_or("(none)".into(), Value::to_string)
                    )),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                json_differences(&format!("{prefix}[{i}]"), u, v, out);
            }
        }
        _ if a != b => out.push(format!("{prefix}: {a} → {b}")),
        _ => {}
    }
}

/// Compares `report` with `baseline` (the section of its length). `all_designs`: the report
/// ran every registered design, so a baseline design it lacks is a problem.
pub fn compare(report: &BenchReport, baseline: &Section, all_designs: bool) -> Comparison {
    let mut problems = Vec::new();
    let mut notes = Vec::new();
    if report.seed != baseline.seed {
        problems.push(format!(
            "the bench's seed is {}, the baseline's {}",
            report.seed, baseline.seed
        ));
    }
    if report.runs != baseline.runs {
        let mut diffs = Vec::new();
        json_differences(
            "runs",
            &serde_json::to_value(&baseline.runs).unwrap_or_default(),
            &serde_json::to_value(&report.runs).unwrap_or_default(),
            &mut diffs,
        );
        problems.push(format!(
            "the bench's runs differ from the baseline's ({}): remake the baseline with \
             --update-baseline after an intended change",
            diffs.join("; ")
        ));
    }
    // Pairs present in both, to count the simulated comparisons first.
    let mut pairs = Vec::new();
    for d in &report.designs {
        let Some(b) = baseline.design(d.name()) else {
            problems.push(format!(
                "design `{}` has no baseline (a new design? --update-baseline adds it)",
                d.name()
            ));
            continue;
        };
        let mut diffs = Vec::new();
        json_differences(
            "platform",
            &serde_json::to_value(&b.design).unwrap_or_default(),
            &serde_json::to_value(&d.design).unwrap_or_default(),
            &mut diffs,
        );
        for (what, old, new) in [
            ("run.step_s", b.step_s, d.step_s),
            ("run.ground_rate_hz", b.ground_rate_hz, d.ground_rate_hz),
        ] {
            if old != new {
                diffs.push(format!("{what}: {old} → {new}"));
            }
        }
        if b.integrator != d.integrator {
            diffs.push(format!(
                "run.integrator: {} → {}",
                b.integrator, d.integrator
            ));
        }
        if !diffs.is_empty() {
            notes.push(format!(
                "design `{}` runs other than its baseline: {}",
                d.name(),
                diffs.join("; ")
            ));
        }
        pairs.push((d, b));
    }
    if all_designs {
        for b in &baseline.designs {
            if report.design(b.name()).is_none() {
                problems.push(format!(
                    "the baseline has design `{}`, which the bench did not run (not registered \
                     any more? --update-baseline drops it)",
                    b.name()
                ));
            }
        }
    }
    let n_sim = pairs
        .iter()
        .map(|(d, b)| {
            d.metrics
                .iter()
                .filter(|m| b.metrics.iter().any(|o| o.name == m.name))
                .count()
        })
        .sum();
    let tolerances = Tolerances::for_count(n_sim);
    let mut checks = Vec::new();
    for (d, b) in pairs {
        let mut names: Vec<&str> = d.metrics.iter().map(|m| m.name.as_str()).collect();
        for m in &b.metrics {
            if !names.contains(&m.name.as_str()) {
                names.push(&m.name);
            }
        }
        for name in names {
            let new = d.metric(name);
            let old = b.metrics.iter().find(|m| m.name == name);
            let unit = new.or(old).map(|m| m.unit.clone()).unwrap_or_default();
            let base = |quantity| Check {
                design: d.name().to_string(),
                metric: name.to_string(),
                unit: unit.clone(),
                quantity,
                old: None,
                new: None,
                old_std_error: None,
                new_std_error: None,
                tolerance: f64::NAN,
                passed: false,
            };
            // Simulated.
            let mut c = base(Quantity::Simulated);
            c.old = old.map(|m| m.simulated);
            c.new = new.map(|m| m.simulated);
            c.old_std_error = old.map(|m| m.std_error);
            c.new_std_error = new.map(|m| m.std_error);
            if let (Some(o), Some(n)) = (old, new) {
                c.tolerance = tolerances.k * (n.std_error.powi(2) + o.std_error.powi(2)).sqrt();
                c.passed = (n.simulated - o.simulated).abs() <= c.tolerance;
            }
            checks.push(c);
            // Predicted.
            let (po, pn) = (old.and_then(|m| m.predicted), new.and_then(|m| m.predicted));
            if po.is_none() && pn.is_none() && old.is_some() && new.is_some() {
                continue;
            }
            let mut c = base(Quantity::Predicted);
            c.old = po;
            c.new = pn;
            if let (Some(o), Some(n)) = (po, pn) {
                c.tolerance = PREDICTION_REL_TOL * o.abs().max(n.abs());
                c.passed = (n - o).abs() <= c.tolerance;
            }
            checks.push(c);
        }
    }
    Comparison {
        tolerances,
        checks,
        problems,
        notes,
    }
}

/// The table of `checks`: design, metric, quantity, old, new, change (absolute and relative),
/// tolerance and, for simulated values, `z` against the combined standard error.
pub fn check_table(checks: &[&Check]) -> String {
    let headers: Vec<String> = [
        "design",
        "metric",
        "quantity",
        "old",
        "new",
        "change",
        "change %",
        "tolerance",
        "z",
        "unit",
        "",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let opt = |x: Option<f64>| x.map_or("—".to_string(), |v| sig(v, 6));
    let rows: Vec<Vec<String>> = checks
        .iter()
        .map(|c| {
            vec![
                c.design.clone(),
                c.metric.clone(),
                c.quantity.label().to_string(),
                opt(c.old),
                opt(c.new),
                c.change().map_or("—".into(), |v| sig(v, 3)),
                match (c.change(), c.old) {
                    (Some(ch), Some(o)) => percent(ch, o),
                    _ => "—".into(),
                },
                if c.tolerance.is_finite() {
                    sig(c.tolerance, 3)
                } else {
                    "—".into()
                },
                c.z().map_or(String::new(), |z| format!("{z:+.2}")),
                c.unit.clone(),
                if c.passed { "ok" } else { "FAIL" }.to_string(),
            ]
        })
        .collect();
    plain(&headers, &rows)
}

/// The comparison's verdict in a few lines: problems and notes, then the failures' table (if
/// any), then one line of counts and tolerances.
pub fn summary(c: &Comparison) -> String {
    let mut out = String::new();
    for p in &c.problems {
        out.push_str(&format!("problem: {p}\n"));
    }
    for n in &c.notes {
        out.push_str(&format!("note: {n}\n"));
    }
    let failures = c.failures();
    if !failures.is_empty() {
        out.push_str(&format!(
            "\n{} value(s) beyond their tolerance:\n",
            failures.len()
        ));
        out.push_str(&check_table(&failures));
    }
    let t = &c.tolerances;
    let n_pred = c
        .checks
        .iter()
        .filter(|x| x.quantity == Quantity::Predicted)
        .count();
    out.push_str(&format!(
        "\n{}: {} of {} simulated values within k·√(se² + se_base²), k = {:.3} (family-wise \
         false-alarm {} over {} comparisons); {} of {} predictions within {:e} relative; {} \
         value(s) moved at all\n",
        if c.passed() { "PASS" } else { "FAIL" },
        c.checks
            .iter()
            .filter(|x| x.quantity == Quantity::Simulated && x.passed)
            .count(),
        t.simulated_compared,
        t.k,
        t.family_false_alarm,
        t.simulated_compared,
        c.checks
            .iter()
            .filter(|x| x.quantity == Quantity::Predicted && x.passed)
            .count(),
        n_pred,
        t.prediction_rel_tol,
        c.moved().len()
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baseline::BaselineFile;
    use crate::engine::DesignResult;
    use crate::setup::{Length, SEED};
    use padsim_platforms::Design;
    use padsim_testbench::Metric;

    fn metric(name: &str, simulated: f64, std_error: f64, predicted: f64) -> Metric {
        Metric {
            name: name.into(),
            unit: "arcsec".into(),
            simulated,
            std_error,
            predicted: Some(predicted),
        }
    }

    fn report(metrics: Vec<Metric>) -> BenchReport {
        BenchReport {
            length: Length::Short,
            padsim_version: "0".into(),
            git_revision: None,
            seed: SEED,
            runs: Length::Short.runs(),
            designs: vec![DesignResult {
                design: Design::default(),
                scenario: "x.toml".into(),
                step_s: 0.01,
                integrator: "rk4".into(),
                ground_rate_hz: 100.0,
                metrics,
                bands: Vec::new(),
                timing: Vec::new(),
            }],
        }
    }

    fn two() -> Vec<Metric> {
        vec![metric("a", 1.0, 0.1, 1.0), metric("b", 2.0, 0.2, 2.0)]
    }

    #[test]
    fn an_identical_run_passes_and_nothing_moves() {
        let r = report(two());
        let c = compare(&r, &Section::of(&r), true);
        assert!(c.passed(), "{}", summary(&c));
        assert!(c.moved().is_empty());
        assert_eq!(c.tolerances.simulated_compared, 2);
        assert_eq!(c.checks.len(), 4);
    }

    #[test]
    fn a_value_beyond_k_combined_errors_fails_and_one_within_passes() {
        let base = Section::of(&report(two()));
        let k = Tolerances::for_count(2).k;
        // |Δ| = k·√(0.1² + 0.1²) ± a little.
        let edge = k * (0.02f64).sqrt();
        for (delta, pass) in [(0.99 * edge, true), (1.01 * edge, false)] {
            let mut m = two();
            m[0].simulated += delta;
            let c = compare(&report(m), &base, true);
            assert_eq!(c.passed(), pass, "{delta}: {}", summary(&c));
            assert_eq!(c.moved().len(), 1);
        }
    }

    #[test]
    fn predictions_are_held_to_1e_9_relative() {
        let base = Section::of(&report(two()));
        for (rel, pass) in [(5e-10, true), (2e-9, false)] {
            let mut m = two();
            m[1].predicted = Some(2.0 * (1.0 + rel));
            let c = compare(&report(m), &base, true);
            assert_eq!(c.passed(), pass, "{rel}: {}", summary(&c));
            let f = c.failures();
            assert!(
                f.iter()
                    .all(|x| x.quantity == Quantity::Predicted && x.metric == "b")
            );
        }
    }

    #[test]
    fn missing_metrics_designs_and_other_setups_fail() {
        let full = report(two());
        let base = Section::of(&full);
        let c = compare(&report(vec![two().remove(0)]), &base, true);
        assert!(!c.passed());
        assert!(
            c.failures()
                .iter()
                .any(|x| x.metric == "b" && x.new.is_none())
        );
        let mut other = full.clone();
        other.designs[0].design = Design::named("bare-floor").unwrap();
        let c = compare(&other, &base, true);
        assert!(
            c.problems
                .iter()
                .any(|p| p.contains("`bare-floor` has no baseline"))
        );
        assert!(
            c.problems
                .iter()
                .any(|p| p.contains("`mit-level-vial`, which the bench did not run"))
        );
        assert!(compare(&other, &base, false).problems.len() == 1);
        let mut longer = full.clone();
        longer.runs[0].duration_s += 1.0;
        let c = compare(&longer, &base, true);
        assert!(
            c.problems
                .iter()
                .any(|p| p.contains("runs[0].duration_s: 4000.0 → 4001.0")),
            "{:?}",
            c.problems
        );
    }

    #[test]
    fn a_changed_parameter_is_noted() {
        let base = Section::of(&report(two()));
        let mut r = report(two());
        if let Design::MitLevelVial(p) = &mut r.designs[0].design {
            p.loop_gain_per_s = 0.05;
        }
        let c = compare(&r, &base, true);
        assert!(c.passed());
        assert!(
            c.notes[0].contains("platform.params.loop_gain_per_s: 0.04135 → 0.05"),
            "{:?}",
            c.notes
        );
    }

    #[test]
    fn the_baseline_file_round_trips_exactly() {
        let r = report(vec![metric(
            "a",
            0.1 + 0.2,
            1.0 / 3.0,
            std::f64::consts::PI,
        )]);
        let mut f = BaselineFile::new();
        f.update(&r);
        let path =
            std::env::temp_dir().join(format!("padsim-bench-rt-{}.json", std::process::id()));
        std::fs::write(&path, f.to_text()).unwrap();
        let back = BaselineFile::load(&path).unwrap().unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(back, f);
        assert!(
            compare(&r, back.section(Length::Short).unwrap(), true)
                .moved()
                .is_empty()
        );
        assert!(back.section(Length::Full).is_none());
    }

    #[test]
    fn k_follows_the_number_of_comparisons() {
        // P(|Z| > k) = 0.01/N (scipy.stats.norm.isf(0.01/N/2)): N = 1 → 2.5758, 56 → 3.7475,
        // 42 → 3.6747.
        assert!((Tolerances::for_count(1).k - 2.575_829).abs() < 1e-5);
        let k56 = Tolerances::for_count(56).k;
        let k42 = Tolerances::for_count(42).k;
        assert!((k56 - 3.747_548).abs() < 1e-5, "{k56}");
        assert!((k42 - 3.674_736).abs() < 1e-5, "{k42}");
    }
}
