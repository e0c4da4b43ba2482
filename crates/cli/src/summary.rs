//! A batch's summary: [`Summary`] — one [`RunRow`] per run (its id, swept values, seed, and
//! every design's metrics, or its error), and for Monte-Carlo sweeps the statistics across
//! seeds of each parameter point ([`PointStats`]) — written as `summary.json`, `summary.csv`
//! and `summary.md` ([`Summary::write`]).
//!
//! Everything in a summary is a function of its rows in run-index order: no timestamps, no
//! wall times, no paths as typed. So a batch run with any `-j`, resumed or not, and the merge
//! of its shards ([`Summary::merge`]) write the same bytes.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};
use padsim_scenario::doc::float_label;
use serde::{Deserialize, Serialize};

use crate::run::{ScenarioReport, SweptValue};

/// The summary files, as written in the output folder.
pub const SUMMARY_FILES: [&str; 3] = ["summary.csv", "summary.json", "summary.md"];

/// Which shard of a batch a summary covers: runs whose index `i` has `i mod count ==
/// index − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// From 1.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
}

/// One metric of one design in one run. A value that is not a finite number is `null`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricRow {
    /// Metric name (`gyro-drift-filter/tau_10s`).
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Simulated value.
    pub simulated: Option<f64>,
    /// Its standard error (from the run length and the predicted spectrum).
    pub std_error: Option<f64>,
    /// The frequency-domain prediction of the same estimator on the same run.
    pub predicted: Option<f64>,
}

/// One design's metrics in one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRow {
    /// Design name.
    pub design: String,
    /// Its metrics, in the report's order.
    pub metrics: Vec<MetricRow>,
}

/// One run of the batch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRow {
    /// Run index in the whole batch (files in the order given, each file's runs in expansion
    /// order).
    pub index: usize,
    /// Run id (its report is `<id>/report.json`).
    pub id: String,
    /// Its parameter point (the id without `/seed=K`).
    pub point_id: String,
    /// The scenario's name (the file stem).
    pub scenario: String,
    /// The Monte-Carlo replica `K`, for a sweep with `seeds`.
    pub replica: Option<u64>,
    /// The run's seed.
    pub seed: u64,
    /// The swept keys' values.
    pub values: Vec<SweptValue>,
    /// The fingerprint of the run's resolved spec.
    pub spec_hash: String,
    /// Why the run failed (`null`: it did not).
    pub error: Option<String>,
    /// Each design's metrics (empty for a failed run).
    pub designs: Vec<DesignRow>,
}

impl RunRow {
    /// The row of a run, from its report or its error.
    pub fn new(
        index: usize,
        scenario: &str,
        info: crate::run::BatchRunInfo,
        seed: u64,
        spec_hash: String,
        outcome: &Result<ScenarioReport, String>,
    ) -> RunRow {
        let finite = |x: f64| x.is_finite().then_some(x);
        let (error, designs) = match outcome {
            Ok(rep) => (
                None,
                rep.runs
                    .iter()
                    .map(|r| DesignRow {
                        design: r.metadata.design.clone(),
                        metrics: r
                            .metrics
                            .iter()
                            .map(|m| MetricRow {
                                name: m.name.clone(),
                                unit: m.unit.clone(),
                                simulated: finite(m.simulated),
                                std_error: finite(m.std_error),
                                predicted: m.predicted.and_then(finite),
                            })
                            .collect(),
                    })
                    .collect(),
            ),
            Err(e) => (Some(e.clone()), Vec::new()),
        };
        RunRow {
            index,
            id: info.id,
            point_id: info.point_id,
            scenario: scenario.to_string(),
            replica: info.replica,
            seed,
            values: info.values,
            spec_hash,
            error,
            designs,
        }
    }
}

/// One metric's statistics across the seeds of a parameter point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricStats {
    /// Metric name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Seeds with a finite simulated value.
    pub n: usize,
    /// Mean over those seeds.
    pub mean: Option<f64>,
    /// Standard error of the mean: sample standard deviation / √n (`null` for n < 2).
    pub std_error: Option<f64>,
    /// Spread: the sample standard deviation across seeds (n − 1 in the denominator).
    pub spread: Option<f64>,
    /// Smallest value over the seeds.
    pub min: Option<f64>,
    /// Largest value over the seeds.
    pub max: Option<f64>,
    /// Mean of the runs' own standard errors (what `spread` should be near).
    pub mean_run_std_error: Option<f64>,
    /// The prediction (the same for every seed of the point; `null` if it is not, or none).
    pub predicted: Option<f64>,
    /// `(mean − predicted) / std_error`.
    pub z: Option<f64>,
}

/// The statistics across seeds of one design at one parameter point of a Monte-Carlo sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointStats {
    /// The point's id.
    pub point_id: String,
    /// The scenario's name.
    pub scenario: String,
    /// The swept keys' values at the point.
    pub values: Vec<SweptValue>,
    /// Design.
    pub design: String,
    /// Runs of the point (its seeds).
    pub runs: usize,
    /// How many of them failed.
    pub failed: usize,
    /// Per metric.
    pub metrics: Vec<MetricStats>,
}

/// A batch's summary (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// padsim's version.
    pub padsim_version: String,
    /// Fingerprint of the whole batch (every run's id and spec hash, in order): the shards of
    /// one batch carry the same.
    pub batch_hash: String,
    /// Runs in the whole batch.
    pub runs_total: usize,
    /// The shard this summary covers (`null`: the whole batch).
    pub shard: Option<ShardInfo>,
    /// Runs listed here.
    pub listed: usize,
    /// Of which succeeded.
    pub ok: usize,
    /// Of which failed.
    pub failed: usize,
    /// Every swept key path, in the order of first appearance.
    pub swept_keys: Vec<String>,
    /// The runs, by index.
    pub runs: Vec<RunRow>,
    /// Monte-Carlo statistics per parameter point and design.
    pub seed_statistics: Vec<PointStats>,
}

/// The fingerprint of a batch: FNV-1a over every run's `id TAB spec_hash NEWLINE`, in order.
pub fn batch_hash<'a>(runs: impl IntoIterator<Item = (&'a str, &'a str)>) -> String {
    let mut bytes = Vec::new();
    for (id, hash) in runs {
        bytes.extend_from_slice(id.as_bytes());
        bytes.push(b'\t');
        bytes.extend_from_slice(hash.as_bytes());
        bytes.push(b'\n');
    }
    format!("fnv1a64:{:016x}", padsim_random::fnv1a(&bytes))
}

impl Summary {
    /// `Ok` when no run failed; else says how many, on one line naming `out`'s `summary.md`,
    /// and returns [`crate::Reported`] (the exit code says so) — for `batch` and `merge`.
    ///
    /// # Errors
    /// [`crate::Reported`] when any run failed.
    pub fn failures(&self, out: &std::path::Path) -> anyhow::Result<()> {
        if self.failed == 0 {
            return Ok(());
        }
        eprintln!(
            "error: {} of {} runs failed (listed in {})",
            self.failed,
            self.listed,
            out.join("summary.md").display()
        );
        Err(crate::Reported {
            failed: self.failed,
            total: self.listed,
            what: "run",
        }
        .into())
    }

    /// The summary of `rows` (any order; sorted by index here) of a batch of `runs_total` runs.
    pub fn build(
        batch_hash: String,
        runs_total: usize,
        shard: Option<ShardInfo>,
        mut rows: Vec<RunRow>,
    ) -> Summary {
        rows.sort_by_key(|r| r.index);
        let mut swept_keys: Vec<String> = Vec::new();
        for r in &rows {
            for v in &r.values {
                if !swept_keys.contains(&v.key) {
                    swept_keys.push(v.key.clone());
                }
            }
        }
        let failed = rows.iter().filter(|r| r.error.is_some()).count();
        Summary {
            padsim_version: env!("CARGO_PKG_VERSION").to_string(),
            batch_hash,
            runs_total,
            shard,
            listed: rows.len(),
            ok: rows.len() - failed,
            failed,
            swept_keys,
            seed_statistics: seed_statistics(&rows),
            runs: rows,
        }
    }

    /// The summary the whole batch would have written, from its shards' summaries.
    ///
    /// # Errors
    /// Shards of different batches or padsim versions, a run listed twice with different
    /// results, runs that no shard lists.
    pub fn merge(parts: Vec<(String, Summary)>) -> Result<Summary> {
        let Some((first_name, first)) = parts.first() else {
            bail!("nothing to merge");
        };
        let (hash, total, version) = (
            first.batch_hash.clone(),
            first.runs_total,
            first.padsim_version.clone(),
        );
        let mut by_index: Vec<Option<RunRow>> = vec![None; total];
        for (name, s) in &parts {
            if s.batch_hash != hash || s.runs_total != total {
                bail!(
                    "{name} is from another batch than {first_name} (batch {} of {} runs, not {hash} of {total}): \
                     merge the shards of one batch",
                    s.batch_hash,
                    s.runs_total
                );
            }
            if s.padsim_version != version {
                bail!(
                    "{name} was written by padsim {}, {first_name} by {version}",
                    s.padsim_version
                );
            }
            for r in &s.runs {
                let Some(slot) = by_index.get_mut(r.index) else {
                    bail!(
                        "{name}: run index {} is past the batch's {total} runs",
                        r.index
                    );
                };
                match slot {
                    Some(old) if old != r => {
                        bail!(
                            "run {} (`{}`) differs between two of the shards",
                            r.index,
                            r.id
                        )
                    }
                    _ => *slot = Some(r.clone()),
                }
            }
        }
        let missing: Vec<usize> = (0..total).filter(|&i| by_index[i].is_none()).collect();
        if let Some(&m) = missing.first() {
            bail!(
                "{} of the batch's {total} runs are in none of the summaries given (the first is \
                 run index {m}): merge every shard",
                missing.len()
            );
        }
        Ok(Summary::build(
            hash,
            total,
            None,
            by_index.into_iter().flatten().collect(),
        ))
    }

    /// Reads `dir/summary.json`.
    ///
    /// # Errors
    /// No such file, or not a summary.
    pub fn read(dir: &Path) -> Result<Summary> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text)
            .with_context(|| format!("{}: not a padsim batch summary", path.display()))
    }

    /// Writes `summary.json`, `summary.csv` and `summary.md` in `dir`, each atomically.
    ///
    /// # Errors
    /// A file cannot be written.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut json =
            serde_json::to_string_pretty(self).context("cannot serialise the summary")?;
        json.push('\n');
        crate::output::write_atomic(&dir.join("summary.json"), json.as_bytes())?;
        crate::output::write_atomic(&dir.join("summary.csv"), self.to_csv().as_bytes())?;
        crate::output::write_atomic(&dir.join("summary.md"), self.to_markdown().as_bytes())?;
        Ok(())
    }

    /// The CSV: one row per run, design and metric (`kind = run`; a failed run has one row
    /// with its error), then one per parameter point, design and metric of a Monte-Carlo sweep
    /// (`kind = seeds`: `simulated` is the mean over the seeds, `std_error` its standard
    /// error, `spread` the sample standard deviation, `n` the seeds).
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let mut header: Vec<String> = ["kind", "index", "run_id", "scenario", "design", "seed"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        header.extend(self.swept_keys.iter().cloned());
        header.extend(
            [
                "metric",
                "unit",
                "simulated",
                "std_error",
                "predicted",
                "z",
                "n",
                "spread",
                "error",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        csv_line(&mut out, &header);
        let swept = |values: &[SweptValue]| -> Vec<String> {
            self.swept_keys
                .iter()
                .map(|k| {
                    values
                        .iter()
                        .find(|v| &v.key == k)
                        .map(|v| value_text(&v.value))
                        .unwrap_or_default()
                })
                .collect()
        };
        for r in &self.runs {
            let lead = |design: &str| -> Vec<String> {
                let mut v = vec![
                    "run".to_string(),
                    r.index.to_string(),
                    r.id.clone(),
                    r.scenario.clone(),
                    design.to_string(),
                    r.seed.to_string(),
                ];
                v.extend(swept(&r.values));
                v
            };
            if let Some(e) = &r.error {
                let mut line = lead("");
                line.extend(["", "", "", "", "", "", "", ""].map(String::from));
                line.push(e.clone());
                csv_line(&mut out, &line);
                continue;
            }
            for d in &r.designs {
                for m in &d.metrics {
                    let mut line = lead(&d.design);
                    line.extend([
                        m.name.clone(),
                        m.unit.clone(),
                        num(m.simulated),
                        num(m.std_error),
                        num(m.predicted),
                        num(z_of(m.simulated, m.predicted, m.std_error)),
                        String::new(),
                        String::new(),
                        String::new(),
                    ]);
                    csv_line(&mut out, &line);
                }
            }
        }
        for p in &self.seed_statistics {
            for m in &p.metrics {
                let mut line = vec![
                    "seeds".to_string(),
                    String::new(),
                    p.point_id.clone(),
                    p.scenario.clone(),
                    p.design.clone(),
                    String::new(),
                ];
                line.extend(swept(&p.values));
                line.extend([
                    m.name.clone(),
                    m.unit.clone(),
                    num(m.mean),
                    num(m.std_error),
                    num(m.predicted),
                    num(m.z),
                    m.n.to_string(),
                    num(m.spread),
                    if p.failed > 0 {
                        format!("{} of {} runs failed", p.failed, p.runs)
                    } else {
                        String::new()
                    },
                ]);
                csv_line(&mut out, &line);
            }
        }
        out
    }

    /// The Markdown report: counts, the failed runs, a table per scenario of every run's
    /// metrics (simulated ± standard error, and the prediction), and the statistics across
    /// seeds.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from("# padsim batch summary\n\n");
        let _ = write!(
            out,
            "Batch `{}`: {} runs in all",
            self.batch_hash, self.runs_total
        );
        if let Some(s) = self.shard {
            let _ = write!(
                out,
                "; this is shard {}/{} ({} runs)",
                s.index, s.count, self.listed
            );
        }
        let _ = writeln!(
            out,
            ". {} ok, {} failed. Cells read `simulated ± std_error (predicted)`.\n",
            self.ok, self.failed
        );
        if self.failed > 0 {
            out.push_str("## Failed runs\n\n");
            for r in self.runs.iter().filter(|r| r.error.is_some()) {
                let _ = writeln!(
                    out,
                    "- `{}`: {}",
                    r.id,
                    md_cell(r.error.as_deref().unwrap_or(""))
                );
            }
            out.push('\n');
        }
        let mut scenarios: Vec<&str> = Vec::new();
        for r in &self.runs {
            if !scenarios.contains(&r.scenario.as_str()) {
                scenarios.push(&r.scenario);
            }
        }
        for sc in scenarios {
            let rows: Vec<&RunRow> = self.runs.iter().filter(|r| r.scenario == sc).collect();
            let keys: Vec<&str> = self
                .swept_keys
                .iter()
                .map(String::as_str)
                .filter(|k| rows.iter().any(|r| r.values.iter().any(|v| v.key == *k)))
                .collect();
            let mut metrics: Vec<(String, String)> = Vec::new();
            for r in &rows {
                for d in &r.designs {
                    for m in &d.metrics {
                        if !metrics.iter().any(|(n, _)| n == &m.name) {
                            metrics.push((m.name.clone(), m.unit.clone()));
                        }
                    }
                }
            }
            let _ = writeln!(out, "## {sc}\n");
            let mut head = vec!["run".to_string(), "design".to_string(), "seed".to_string()];
            head.extend(keys.iter().map(|k| format!("`{k}`")));
            head.extend(metrics.iter().map(|(n, u)| format!("{n} [{u}]")));
            md_row(&mut out, &head);
            md_row(&mut out, &vec!["---".to_string(); head.len()]);
            for r in &rows {
                let lead = |design: &str| {
                    let mut v = vec![
                        format!("`{}`", r.id),
                        design.to_string(),
                        r.seed.to_string(),
                    ];
                    v.extend(keys.iter().map(|k| {
                        r.values
                            .iter()
                            .find(|v| v.key == *k)
                            .map(|v| md_cell(&value_text(&v.value)))
                            .unwrap_or_default()
                    }));
                    v
                };
                if let Some(e) = &r.error {
                    let mut line = lead("failed");
                    line.push(md_cell(e));
                    line.extend(std::iter::repeat_n(
                        String::new(),
                        metrics.len().saturating_sub(1),
                    ));
                    md_row(&mut out, &line);
                    continue;
                }
                for d in &r.designs {
                    let mut line = lead(&d.design);
                    for (name, _) in &metrics {
                        line.push(match d.metrics.iter().find(|m| &m.name == name) {
                            Some(m) => cell(m.simulated, m.std_error, m.predicted),
                            None => String::new(),
                        });
                    }
                    md_row(&mut out, &line);
                }
            }
            out.push('\n');
            let stats: Vec<&PointStats> = self
                .seed_statistics
                .iter()
                .filter(|p| p.scenario == sc)
                .collect();
            if stats.is_empty() {
                continue;
            }
            let _ = writeln!(
                out,
                "### {sc}: across seeds\n\nCells read `mean ± std_error of the mean (predicted)`, then \
                 the spread (sample standard deviation) across the seeds beside the runs' mean \
                 std_error, and z = (mean − predicted) / std_error.\n"
            );
            let mut head = vec![
                "point".to_string(),
                "design".to_string(),
                "seeds".to_string(),
            ];
            for (n, u) in &metrics {
                head.push(format!("{n} [{u}]"));
                head.push("spread / run std_error".to_string());
                head.push("z".to_string());
            }
            md_row(&mut out, &head);
            md_row(&mut out, &vec!["---".to_string(); head.len()]);
            for p in stats {
                let seeds = if p.failed > 0 {
                    format!("{} ({} failed)", p.runs - p.failed, p.failed)
                } else {
                    p.runs.to_string()
                };
                let mut line = vec![format!("`{}`", p.point_id), p.design.clone(), seeds];
                for (name, _) in &metrics {
                    match p.metrics.iter().find(|m| &m.name == name) {
                        Some(m) => {
                            line.push(cell(m.mean, m.std_error, m.predicted));
                            line.push(format!("{} / {}", sig(m.spread), sig(m.mean_run_std_error)));
                            line.push(m.z.map(|z| format!("{z:+.2}")).unwrap_or_default());
                        }
                        None => line.extend([String::new(), String::new(), String::new()]),
                    }
                }
                md_row(&mut out, &line);
            }
            out.push('\n');
        }
        out
    }
}

/// The statistics across seeds of every parameter point (runs with a replica), per design
/// and metric, in order of first appearance.
fn seed_statistics(rows: &[RunRow]) -> Vec<PointStats> {
    let mut points: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| r.replica.is_some()) {
        if !points.contains(&r.point_id.as_str()) {
            points.push(&r.point_id);
        }
    }
    let mut out = Vec::new();
    for point in points {
        let runs: Vec<&RunRow> = rows
            .iter()
            .filter(|r| r.point_id == point && r.replica.is_some())
            .collect();
        let failed = runs.iter().filter(|r| r.error.is_some()).count();
        let mut designs: Vec<&str> = Vec::new();
        for r in &runs {
            for d in &r.designs {
                if !designs.contains(&d.design.as_str()) {
                    designs.push(&d.design);
                }
            }
        }
        if designs.is_empty() {
            // Every seed failed: the point is still listed.
            designs.push("");
        }
        for design in designs {
            let metrics_of = |r: &RunRow| {
                r.designs
                    .iter()
                    .find(|d| d.design == design)
                    .map(|d| d.metrics.clone())
                    .unwrap_or_default()
            };
            let mut names: Vec<(String, String)> = Vec::new();
            for r in &runs {
                for m in metrics_of(r) {
                    if !names.iter().any(|(n, _)| n == &m.name) {
                        names.push((m.name.clone(), m.unit.clone()));
                    }
                }
            }
            let metrics = names
                .into_iter()
                .map(|(name, unit)| {
                    let ms: Vec<MetricRow> = runs
                        .iter()
                        .filter_map(|r| metrics_of(r).into_iter().find(|m| m.name == name))
                        .collect();
                    stats_of(name, unit, &ms)
                })
                .collect();
            out.push(PointStats {
                point_id: point.to_string(),
                scenario: runs[0].scenario.clone(),
                values: runs[0].values.clone(),
                design: design.to_string(),
                runs: runs.len(),
                failed,
                metrics,
            });
        }
    }
    out
}

fn stats_of(name: String, unit: String, ms: &[MetricRow]) -> MetricStats {
    let xs: Vec<f64> = ms.iter().filter_map(|m| m.simulated).collect();
    let n = xs.len();
    let mean = (n > 0).then(|| xs.iter().sum::<f64>() / n as f64);
    let spread = mean
        .filter(|_| n > 1)
        .map(|mu| (xs.iter().map(|x| (x - mu) * (x - mu)).sum::<f64>() / (n - 1) as f64).sqrt());
    let std_error = spread.map(|s| s / (n as f64).sqrt());
    let min = xs.iter().copied().reduce(f64::min);
    let max = xs.iter().copied().reduce(f64::max);
    let ses: Vec<f64> = ms.iter().filter_map(|m| m.std_error).collect();
    let mean_run_std_error = (!ses.is_empty()).then(|| ses.iter().sum::<f64>() / ses.len() as f64);
    let first = ms.first().and_then(|m| m.predicted);
    let predicted = first.filter(|p| {
        ms.iter()
            .all(|m| m.predicted.map(f64::to_bits) == Some(p.to_bits()))
    });
    MetricStats {
        name,
        unit,
        n,
        mean,
        std_error,
        spread,
        min,
        max,
        mean_run_std_error,
        predicted,
        z: z_of(mean, predicted, std_error),
    }
}

fn z_of(x: Option<f64>, predicted: Option<f64>, se: Option<f64>) -> Option<f64> {
    match (x, predicted, se) {
        (Some(x), Some(p), Some(se)) if se > 0.0 => Some((x - p) / se),
        _ => None,
    }
}

/// A number for CSV: its shortest round-trip form; empty for none.
fn num(x: Option<f64>) -> String {
    x.map(|v| format!("{v}")).unwrap_or_default()
}

/// A number for Markdown: 4 significant digits.
fn sig(x: Option<f64>) -> String {
    x.map(|v| float_label(v, 4))
        .unwrap_or_else(|| "-".to_string())
}

fn cell(x: Option<f64>, se: Option<f64>, predicted: Option<f64>) -> String {
    let mut s = format!("{} ± {}", sig(x), sig(se));
    if let Some(p) = predicted {
        let _ = write!(s, " ({})", sig(Some(p)));
    }
    s
}

/// A swept value as text: a string as it is, anything else as compact JSON.
fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn csv_line(out: &mut String, fields: &[String]) {
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        if f.contains([',', '"', '\n', '\r']) {
            out.push('"');
            out.push_str(&f.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(f);
        }
    }
    out.push('\n');
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn md_row(out: &mut String, cells: &[String]) {
    out.push('|');
    for c in cells {
        out.push(' ');
        out.push_str(c);
        out.push_str(" |");
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: usize, replica: u64, x: f64, predicted: f64) -> RunRow {
        RunRow {
            index,
            id: format!("s/k=1/seed={replica}"),
            point_id: "s/k=1".into(),
            scenario: "s".into(),
            replica: Some(replica),
            seed: 100 + replica,
            values: vec![SweptValue {
                key: "platform.params.k".into(),
                value: serde_json::json!(1.0),
            }],
            spec_hash: "fnv1a64:0".into(),
            error: None,
            designs: vec![DesignRow {
                design: "d".into(),
                metrics: vec![MetricRow {
                    name: "m".into(),
                    unit: "u".into(),
                    simulated: Some(x),
                    std_error: Some(0.5),
                    predicted: Some(predicted),
                }],
            }],
        }
    }

    #[test]
    fn statistics_across_seeds() {
        let rows = vec![
            row(0, 0, 1.0, 2.0),
            row(1, 1, 2.0, 2.0),
            row(2, 2, 3.0, 2.0),
            row(3, 3, 6.0, 2.0),
        ];
        let s = Summary::build("h".into(), 4, None, rows);
        let m = &s.seed_statistics[0].metrics[0];
        assert_eq!(m.n, 4);
        assert_eq!(m.mean, Some(3.0));
        // Sample variance (4 + 1 + 0 + 9) / 3.
        let sd = (14.0f64 / 3.0).sqrt();
        assert_eq!(m.spread, Some(sd));
        assert_eq!(m.std_error, Some(sd / 2.0));
        assert_eq!((m.min, m.max), (Some(1.0), Some(6.0)));
        assert_eq!(m.predicted, Some(2.0));
        assert_eq!(m.z, Some(1.0 / (sd / 2.0)));
        assert_eq!(m.mean_run_std_error, Some(0.5));
        // A prediction that differs between seeds is not shown as the point's.
        let rows = vec![row(0, 0, 1.0, 2.0), row(1, 1, 2.0, 2.5)];
        let s = Summary::build("h".into(), 2, None, rows);
        assert_eq!(s.seed_statistics[0].metrics[0].predicted, None);
    }

    #[test]
    fn shards_merge_into_the_whole_and_csv_quotes() {
        let rows: Vec<RunRow> = (0..5).map(|i| row(i, i as u64, i as f64, 1.0)).collect();
        let whole = Summary::build("h".into(), 5, None, rows.clone());
        let part = |k: usize| {
            let r = rows
                .iter()
                .filter(|r| r.index % 2 == k - 1)
                .cloned()
                .collect();
            (
                format!("shard{k}"),
                Summary::build("h".into(), 5, Some(ShardInfo { index: k, count: 2 }), r),
            )
        };
        let merged = Summary::merge(vec![part(2), part(1)]).unwrap();
        assert_eq!(merged, whole);
        assert_eq!(merged.to_csv(), whole.to_csv());
        let e = Summary::merge(vec![part(1)]).unwrap_err().to_string();
        assert!(e.contains("2 of the batch's 5 runs are in none"), "{e}");
        let mut out = String::new();
        csv_line(&mut out, &["a,b".into(), "say \"x\"".into(), "c".into()]);
        assert_eq!(out, "\"a,b\",\"say \"\"x\"\"\",c\n");
    }
}
