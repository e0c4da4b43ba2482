//! The designs side by side on one ground realisation: every metric of the bench per design,
//! the bare floor first ([`Ranking`]); and per design, which Table I bands it makes better and
//! which worse than the bare floor ([`BandComparison`]), from the per-band predictions of each
//! metric (the ground's share over its whole spectrum through the metric's weight, as the
//! note's Table I).

use padsim_platforms::designs::bare_floor;
use padsim_spectra::reference::TABLE_I_BAND_EDGES_HZ;
use padsim_testbench::Metric;
use serde::{Deserialize, Serialize};

use crate::engine::BenchReport;
use crate::text::{markdown, plain, sig};

/// A band whose ratio to the bare floor's is at most this is "better"; at least its inverse,
/// "worse"; in between, "same". A tenth: the predictions are exact, so this says which changes
/// matter, not which are significant.
pub const BETTER_RATIO: f64 = 0.9;

/// A band is judged for a metric only if it carries at least this share of the metric's mean
/// square on the bare floor or on the design (a band holding a thousandth of the error can
/// change a hundredfold without mattering).
pub const SIGNIFICANT_SHARE: f64 = 0.01;

/// One design's row: its metrics in the ranking's column order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RankRow {
    /// Design name.
    pub design: String,
    /// Per column, the metric (`None` where the design has none).
    pub cells: Vec<Option<Metric>>,
}

/// A band's verdict for one procedure's metrics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Every metric it matters for is at most [`BETTER_RATIO`] of the bare floor's.
    Better,
    /// Every metric it matters for is at least 1/[`BETTER_RATIO`] of the bare floor's.
    Worse,
    /// Within a tenth for every metric it matters for (or better for some, within a tenth for
    /// the others: not all better).
    Same,
    /// Some metrics better, some worse.
    Mixed,
    /// The band carries less than [`SIGNIFICANT_SHARE`] of every metric, here and on the floor.
    Negligible,
}

impl Verdict {
    /// A short label.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Worse => "worse",
            Verdict::Same => "same",
            Verdict::Mixed => "mixed",
            Verdict::Negligible => "—",
        }
    }
}

/// One metric's band rms against the bare floor's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricBands {
    /// Metric name.
    pub metric: String,
    /// Its unit.
    pub unit: String,
    /// The design's band rms, per Table I band.
    pub design_rms: Vec<f64>,
    /// The bare floor's.
    pub bare_rms: Vec<f64>,
}

impl MetricBands {
    /// The design's band rms over the bare floor's (`None` where the floor's is zero).
    pub fn ratio(&self, band: usize) -> Option<f64> {
        let b = self.bare_rms[band];
        (b > 0.0).then(|| self.design_rms[band] / b)
    }
    /// Whether band `band` carries at least [`SIGNIFICANT_SHARE`] of the metric's mean square
    /// on the design or on the bare floor.
    pub fn significant(&self, band: usize) -> bool {
        let share = |v: &[f64]| {
            let total: f64 = v.iter().map(|x| x * x).sum();
            total > 0.0 && v[band] * v[band] >= SIGNIFICANT_SHARE * total
        };
        share(&self.design_rms) || share(&self.bare_rms)
    }
}

/// One procedure's bands for one design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProcedureBands {
    /// The procedure (the metric names' part before `/`).
    pub procedure: String,
    /// Its metrics.
    pub metrics: Vec<MetricBands>,
    /// Per band, the verdict over its metrics.
    pub verdicts: Vec<Verdict>,
}

/// A design's bands against the bare floor's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BandComparison {
    /// Design name.
    pub design: String,
    /// Per procedure.
    pub procedures: Vec<ProcedureBands>,
}

/// The ranking of a bench run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ranking {
    /// The columns: metric names, in the order the bench reports them.
    pub columns: Vec<String>,
    /// Their units.
    pub units: Vec<String>,
    /// The rows, the bare floor first, then the registry's order.
    pub rows: Vec<RankRow>,
    /// Table I band edges (Hz).
    pub band_edges_hz: Vec<f64>,
    /// Every design but the bare floor against the bare floor, band by band.
    pub bands: Vec<BandComparison>,
}

fn verdict(metrics: &[MetricBands], band: usize) -> Verdict {
    let mut better = 0;
    let mut worse = 0;
    let mut judged = 0;
    for m in metrics {
        if !m.significant(band) {
            continue;
        }
        judged += 1;
        match m.ratio(band) {
            Some(r) if r <= BETTER_RATIO => better += 1,
            Some(r) if r >= 1.0 / BETTER_RATIO => worse += 1,
            None => worse += 1,
            _ => {}
        }
    }
    match (judged, better, worse) {
        (0, _, _) => Verdict::Negligible,
        (n, b, 0) if b == n => Verdict::Better,
        (n, 0, w) if w == n => Verdict::Worse,
        (_, b, w) if b > 0 && w > 0 => Verdict::Mixed,
        _ => Verdict::Same,
    }
}

impl Ranking {
    /// The ranking of `report` (which must hold the bare floor for the band comparisons; without
    /// it `bands` is empty).
    pub fn of(report: &BenchReport) -> Ranking {
        let mut columns: Vec<String> = Vec::new();
        let mut units = Vec::new();
        for d in &report.designs {
            for m in &d.metrics {
                if !columns.contains(&m.name) {
                    columns.push(m.name.clone());
                    units.push(m.unit.clone());
                }
            }
        }
        let bare = report.design(bare_floor::NAME);
        let order: Vec<_> = bare
            .into_iter()
            .chain(
                report
                    .designs
                    .iter()
                    .filter(|d| d.name() != bare_floor::NAME),
            )
            .collect();
        let rows = order
            .iter()
            .map(|d| RankRow {
                design: d.name().to_string(),
                cells: columns.iter().map(|c| d.metric(c).cloned()).collect(),
            })
            .collect();
        let n_bands = TABLE_I_BAND_EDGES_HZ.len() - 1;
        let mut bands = Vec::new();
        if let Some(bare) = bare {
            for d in order.iter().filter(|d| d.name() != bare_floor::NAME) {
                let mut procedures: Vec<ProcedureBands> = Vec::new();
                for t in &d.bands {
                    let Some(b) = bare.band_table(&t.signal) else {
                        continue;
                    };
                    if t.rows.len() != n_bands || b.rows.len() != n_bands {
                        continue;
                    }
                    let procedure = t.signal.split('/').next().unwrap_or("").to_string();
                    let mb = MetricBands {
                        metric: t.signal.clone(),
                        unit: t.unit.clone(),
                        design_rms: t.rows.iter().map(|r| r.rms).collect(),
                        bare_rms: b.rows.iter().map(|r| r.rms).collect(),
                    };
                    match procedures.iter_mut().find(|p| p.procedure == procedure) {
                        Some(p) => p.metrics.push(mb),
                        None => procedures.push(ProcedureBands {
                            procedure,
                            metrics: vec![mb],
                            verdicts: Vec::new(),
                        }),
                    }
                }
                for p in &mut procedures {
                    p.verdicts = (0..n_bands).map(|i| verdict(&p.metrics, i)).collect();
                }
                bands.push(BandComparison {
                    design: d.name().to_string(),
                    procedures,
                });
            }
        }
        Ranking {
            columns,
            units,
            rows,
            band_edges_hz: TABLE_I_BAND_EDGES_HZ.to_vec(),
            bands,
        }
    }

    /// The band label `lo–hi Hz` of band `i`.
    pub fn band_label(&self, i: usize) -> String {
        let e = |x: f64| {
            if x == 0.0 {
                "0".to_string()
            } else {
                format!("1e{}", x.log10().round() as i32)
            }
        };
        format!(
            "{}–{}",
            e(self.band_edges_hz[i]),
            e(self.band_edges_hz[i + 1])
        )
    }

    /// The bands of `design`'s `procedure` with verdict `v`.
    pub fn bands_with(&self, design: &str, procedure: &str, v: Verdict) -> Vec<usize> {
        self.bands
            .iter()
            .find(|b| b.design == design)
            .and_then(|b| b.procedures.iter().find(|p| p.procedure == procedure))
            .map(|p| {
                p.verdicts
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| **x == v)
                    .map(|(i, _)| i)
                    .collect()
            })
            .unwrap_or_default()
    }

    fn header(&self) -> Vec<String> {
        std::iter::once("design".to_string())
            .chain(
                self.columns
                    .iter()
                    .zip(&self.units)
                    .map(|(c, u)| format!("{c} ({u})")),
            )
            .collect()
    }

    fn cell(m: &Option<Metric>) -> String {
        match m {
            None => "—".into(),
            Some(m) => {
                let p = m
                    .predicted
                    .map_or(String::new(), |p| format!(" ({})", sig(p, 3)));
                format!("{} ± {}{p}", sig(m.simulated, 3), sig(m.std_error, 2))
            }
        }
    }

    fn metric_rows(&self) -> Vec<Vec<String>> {
        self.rows
            .iter()
            .map(|r| {
                std::iter::once(r.design.clone())
                    .chain(r.cells.iter().map(Ranking::cell))
                    .collect()
            })
            .collect()
    }

    fn band_rows(&self, b: &BandComparison) -> (Vec<String>, Vec<Vec<String>>) {
        let n = self.band_edges_hz.len() - 1;
        let header = std::iter::once("metric (ratio to bare floor)".to_string())
            .chain((0..n).map(|i| self.band_label(i)))
            .collect();
        let mut rows = Vec::new();
        for p in &b.procedures {
            for m in &p.metrics {
                rows.push(
                    std::iter::once(m.metric.clone())
                        .chain((0..n).map(|i| match m.ratio(i) {
                            Some(r) if m.significant(i) => sig(r, 2),
                            Some(r) => format!("({})", sig(r, 2)),
                            None => "—".into(),
                        }))
                        .collect(),
                );
            }
            rows.push(
                std::iter::once(format!("{} verdict", p.procedure))
                    .chain(p.verdicts.iter().map(|v| v.label().to_string()))
                    .collect(),
            );
        }
        (header, rows)
    }

    /// One line per design and procedure: the bands it makes better, and worse.
    pub fn summary_lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        for b in &self.bands {
            for p in &b.procedures {
                let list = |v| {
                    let l: Vec<String> = self
                        .bands_with(&b.design, &p.procedure, v)
                        .into_iter()
                        .map(|i| self.band_label(i))
                        .collect();
                    if l.is_empty() {
                        "none".to_string()
                    } else {
                        format!("{} Hz", l.join(", "))
                    }
                };
                out.push(format!(
                    "{} / {}: better in {}; worse in {}",
                    b.design,
                    p.procedure,
                    list(Verdict::Better),
                    list(Verdict::Worse)
                ));
            }
        }
        out
    }

    /// The ranking as plain text: the metrics table, then each design's bands and the summary.
    pub fn to_text(&self) -> String {
        let mut out = String::from(
            "metrics per design, the same ground realisation (simulated ± std_error (predicted)):\n",
        );
        out.push_str(&plain(&self.header(), &self.metric_rows()));
        for b in &self.bands {
            let (h, rows) = self.band_rows(b);
            out.push_str(&format!(
                "\n{}: Table I bands against the bare floor (ground share over its whole \
                 spectrum; in parentheses: a band under {} % of the metric):\n",
                b.design,
                100.0 * SIGNIFICANT_SHARE
            ));
            out.push_str(&plain(&h, &rows));
        }
        out.push_str("\nbands each design makes better / worse than the bare floor:\n");
        for l in self.summary_lines() {
            out.push_str(&format!("  {l}\n"));
        }
        out
    }

    /// The ranking as Markdown (the same tables).
    pub fn to_markdown(&self) -> String {
        let mut out = String::from(
            "Metrics per design, the same ground realisation: simulated ± std_error \
             (predicted).\n\n",
        );
        out.push_str(&markdown(&self.header(), &self.metric_rows()));
        for b in &self.bands {
            let (h, rows) = self.band_rows(b);
            out.push_str(&format!(
                "\n`{}`: Table I bands against the bare floor (ratio of the band's rms; in \
                 parentheses a band under {} % of the metric's mean square on both).\n\n",
                b.design,
                100.0 * SIGNIFICANT_SHARE
            ));
            out.push_str(&markdown(&h, &rows));
        }
        out.push_str("\nBands each design makes better / worse than the bare floor:\n\n");
        for l in self.summary_lines() {
            out.push_str(&format!("- {l}\n"));
        }
        out
    }
}
