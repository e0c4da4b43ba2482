//! Noise budgets: each source's share of each metric, from the frequency domain.
//!
//! The sources of a run — the six ground channels and every disturbance — are independent, so a
//! metric that is a mean square of a linear function of them (an rms about the run mean, a block
//! average's rms, an Allan variance) is the sum of the sources' mean squares: each source's share
//! is the same estimator's prediction on that source's seen spectrum alone
//! ([`Estimator::predict`] on a [`RunSpectra`] holding one source), and the shares add in
//! quadrature to the prediction of the whole. Per Table I band, a share is the source's part of
//! the run's mean square in that band (`∫_band S_src·w·(1 − sinc²(πfT)) df`, the estimator's
//! weight `w`, the run's length `T`). The time-domain side of a budget is a run with only one source on (`run.sources`).

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::predict::{RunSpectra, TABLE_I_BAND_EDGES_HZ, finite_run_weight};
use crate::procedure::Signal;
use crate::run::{Prepared, prepare};
use crate::spec::RunSpec;

/// One source's share of one metric.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Share {
    /// The source (`ground/tilt_x`, `gyro/arw`, …).
    pub source: String,
    /// Its share of the metric on this run, in the metric's unit (the metric's value were this
    /// source the only one).
    pub value: f64,
    /// Its fraction of the metric's mean square (the fractions of a metric add to 1).
    pub fraction: f64,
    /// Its rms per Table I band on this run (the source's seen spectrum through the estimator's
    /// weight and the finite run's `1 − sinc²(πfT)`; the bands' edges are
    /// `padsim_spectra::reference::TABLE_I_BAND_EDGES_HZ`), in the metric's unit: their squares
    /// add to about `value²`.
    pub bands: Vec<f64>,
}

/// The budget of one metric.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricBudget {
    /// Metric name (as in the run report).
    pub metric: String,
    /// Unit.
    pub unit: String,
    /// The metric's prediction on this run (all sources).
    pub predicted: f64,
    /// The quadrature sum of the shares (equals `predicted` to the grid's rounding).
    pub shares_rss: f64,
    /// Every source with a non-zero share, largest first.
    pub shares: Vec<Share>,
}

/// The noise budget of one run (a scenario's platform).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Design name.
    pub design: String,
    /// Every source of the run.
    pub sources: Vec<String>,
    /// Table I band edges (Hz) of the `bands` columns.
    pub band_edges_hz: Vec<f64>,
    /// One budget per additive metric.
    pub metrics: Vec<MetricBudget>,
}

/// One metric's budget over frequency: per source, the integrand of its share — the source's
/// seen spectrum through the estimator's weight and the finite run's `1 − sinc²(πfT)` — at the
/// prediction grid's nodes, in the metric's unit²/Hz. A source's integral over a Table I band
/// is the square of its [`Share::bands`] value there.
#[derive(Clone, Debug, PartialEq)]
pub struct BudgetSpectra {
    /// Metric name (as in the run report).
    pub metric: String,
    /// The metric's unit (the spectra are in unit²/Hz).
    pub unit: String,
    /// The grid's node frequencies (Hz), increasing.
    pub f_hz: Vec<f64>,
    /// The grid's quadrature weights (Hz): `∫ S df ≈ Σ weight·S`.
    pub weight_hz: Vec<f64>,
    /// `(source, integrand)` for every source of the metric's [`MetricBudget::shares`], in the
    /// same order (largest first).
    pub sources: Vec<(String, Vec<f64>)>,
}

/// The frequency-domain noise budget of `spec`'s platform (no time-domain run).
///
/// # Errors
/// As [`crate::check_before_run`] and [`prepare`].
pub fn budget(spec: &RunSpec) -> Result<Budget, TestbenchError> {
    budget_with_spectra(spec).map(|(b, _)| b)
}

/// [`budget`], with each metric's [`BudgetSpectra`] (in the order of [`Budget::metrics`]).
///
/// # Errors
/// As [`budget`].
pub fn budget_with_spectra(spec: &RunSpec) -> Result<(Budget, Vec<BudgetSpectra>), TestbenchError> {
    let spec = &spec.with_platform(spec.platform.clone());
    crate::check_before_run(spec)?;
    let Prepared {
        estimators,
        pred,
        geometry,
        ..
    } = prepare(spec)?;
    let measured_s = geometry.measured_s();
    let linear = crate::is_linear(spec);
    let grid = &pred.grid;
    let n_src = pred.sources.len();
    let one_source = |src: usize| RunSpectra {
        grid,
        seen: Signal::ALL
            .iter()
            .map(|&sg| pred.seen[sg.index()].as_ref().map(|by| by[src].clone()))
            .collect(),
    };
    let all = RunSpectra {
        grid,
        seen: Signal::ALL.iter().map(|&sg| pred.seen_total(sg)).collect(),
    };
    let singles: Vec<RunSpectra> = (0..n_src).map(one_source).collect();
    let mut metrics = Vec::new();
    let mut spectra = Vec::new();
    for e in &estimators {
        if !e.additive() || !linear {
            continue;
        }
        let (unit, si) = e.unit();
        let Some((total, _)) = e.predict(&all) else {
            continue;
        };
        let mut shares = Vec::new();
        let mut curves = Vec::new();
        let mut rss = 0.0;
        for (src, single) in singles.iter().enumerate() {
            let value = e.predict(single).map_or(0.0, |(v, _)| v);
            if value <= 0.0 {
                continue;
            }
            rss += value * value;
            let integrand: Option<Vec<f64>> = single.seen(e.signal()).map(|sp| {
                sp.weighted(|f| e.weight(f).unwrap_or(0.0) * finite_run_weight(f, measured_s))
            });
            let bands = TABLE_I_BAND_EDGES_HZ
                .windows(2)
                .map(|w| {
                    let ms = integrand
                        .as_ref()
                        .map_or(0.0, |v| grid.integrate(v, w[0], w[1]));
                    ms.max(0.0).sqrt() / si
                })
                .collect();
            curves.push((
                pred.sources[src].name.clone(),
                integrand.map_or_else(
                    || vec![0.0; grid.f_hz.len()],
                    |v| v.iter().map(|x| x / (si * si)).collect(),
                ),
                value,
            ));
            shares.push(Share {
                source: pred.sources[src].name.clone(),
                value: value / si,
                fraction: if total > 0.0 {
                    (value / total).powi(2)
                } else {
                    0.0
                },
                bands,
            });
        }
        shares.sort_by(|a, b| b.value.total_cmp(&a.value));
        curves.sort_by(|a, b| b.2.total_cmp(&a.2));
        spectra.push(BudgetSpectra {
            metric: e.name(),
            unit: unit.clone(),
            f_hz: grid.f_hz.clone(),
            weight_hz: grid.weight.clone(),
            sources: curves.into_iter().map(|(n, v, _)| (n, v)).collect(),
        });
        metrics.push(MetricBudget {
            metric: e.name(),
            unit,
            predicted: total / si,
            shares_rss: rss.sqrt() / si,
            shares,
        });
    }
    Ok((
        Budget {
            design: spec.platform.name().to_string(),
            sources: pred.sources.iter().map(|s| s.name.clone()).collect(),
            band_edges_hz: TABLE_I_BAND_EDGES_HZ.to_vec(),
            metrics,
        },
        spectra,
    ))
}
