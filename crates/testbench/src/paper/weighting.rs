//! Which weighting of the Figure 22 reconstruction gives which Table I: padsim's linear model,
//! the note's eq. 76 and the straight-line asymptotes of Figure 19 (NOTES.md), each cell beside
//! the printed one.

use std::f64::consts::PI;

use padsim_spectra::Psd;
use padsim_spectra::reference::{
    EARTH_RATE_COEFF_DEG_PER_HR_PER_ARCSEC, TABLE_I, TABLE_I_BAND_EDGES_HZ,
    gyro_filter_error_mean_square, weinstock_angular,
};
use serde::{Deserialize, Serialize};

use super::table_one::{metric_name, table_one_spec};
use crate::TestbenchError;

/// A weighting of the angular spectrum into the gyro test's error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Weighting {
    /// padsim's linear model of the bare floor at latitude 90° (the full Earth rate on the tilt
    /// about north, the rate of the tilt about east, the azimuth through the output axis), the
    /// gyro's rate loop and the drift test's digital filter, over the whole spectrum: close to
    /// `(c² + (2πf)²)/(1 + (2πfτ)²)`.
    LinearModel,
    /// Eq. 76 as printed in its numerator, `(c + 2πf)²/(1 + (2πfτ)²)` (the denominator's
    /// misprint `(1 + 2πfτ)²` corrected, NOTES.md).
    Eq76,
    /// The straight-line asymptotes of Figure 19, `max(c, 2πf)²·min(1, (2πfτ)⁻²)` (NOTES.md).
    Figure19Asymptotes,
}

impl Weighting {
    /// All three, in the order of the table.
    pub const ALL: [Weighting; 3] = [
        Weighting::LinearModel,
        Weighting::Eq76,
        Weighting::Figure19Asymptotes,
    ];

    /// A short label.
    pub fn label(self) -> &'static str {
        match self {
            Weighting::LinearModel => "padsim linear model",
            Weighting::Eq76 => "eq. 76: (c + 2πf)²/(1 + (2πfτ)²)",
            Weighting::Figure19Asymptotes => "Figure 19 asymptotes: max(c, 2πf)²·min(1, (2πfτ)⁻²)",
        }
    }
}

/// One cell: a band of one column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightingCell {
    /// Band edges (Hz).
    pub f_lo_hz: f64,
    /// Upper band edge (Hz).
    pub f_hi_hz: f64,
    /// The printed cell (millideg/hr).
    pub paper: f64,
    /// The weighting's value (millideg/hr rms).
    pub value: f64,
    /// `value / paper`.
    pub ratio: f64,
}

/// One weighting's column for one τ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightingColumn {
    /// The weighting.
    pub weighting: Weighting,
    /// The filter time constant (s).
    pub tau_s: f64,
    /// The bands, in Table I order.
    pub cells: Vec<WeightingCell>,
    /// Root-sum-square of the cells (millideg/hr).
    pub total: f64,
    /// The printed total.
    pub paper_total: f64,
    /// `total / paper_total`.
    pub total_ratio: f64,
}

/// The three weightings × the four τ of Table I.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightingTable {
    /// Columns, weighting by weighting, τ by τ.
    pub columns: Vec<WeightingColumn>,
}

impl WeightingTable {
    /// The column of `weighting` at `tau_s`.
    pub fn column(&self, weighting: Weighting, tau_s: f64) -> Option<&WeightingColumn> {
        self.columns
            .iter()
            .find(|c| c.weighting == weighting && c.tau_s == tau_s)
    }
}

/// Table I from the Figure 22 reconstruction under each [`Weighting`], each cell with its ratio
/// to the printed one. The linear model is padsim's prediction of `scenarios/table-one.toml`
/// (frequency domain only); eq. 76 is integrated numerically (Gauss–Legendre split at the
/// spectrum's breakpoints and at `f = c/2π`, `1/(2πτ)`); the asymptotes exactly
/// (`padsim_spectra::reference::gyro_filter_error_mean_square`).
///
/// # Errors
/// The prediction fails (a bug).
pub fn table_i_weightings() -> Result<WeightingTable, TestbenchError> {
    let spec = table_one_spec()?;
    let full = crate::ground_full_spectra(&spec)?;
    let angular = weinstock_angular();
    let c = EARTH_RATE_COEFF_DEG_PER_HR_PER_ARCSEC;
    let mut columns = Vec::new();
    for w in Weighting::ALL {
        for col in &TABLE_I {
            let tau = col.filter_time_constant_s;
            let linear = match w {
                Weighting::LinearModel => {
                    let name = metric_name(tau);
                    Some(
                        full.iter()
                            .find(|s| s.metric == name)
                            .ok_or_else(|| TestbenchError::InvalidParameter {
                                param: format!("metric `{name}`"),
                                reason: "missing from the Table I prediction".into(),
                            })?
                            .bands(),
                    )
                }
                _ => None,
            };
            let mut cells = Vec::new();
            let mut ms_total = 0.0;
            for (i, &paper) in col.band_millideg_per_hr.iter().enumerate() {
                let (f1, f2) = (TABLE_I_BAND_EDGES_HZ[i], TABLE_I_BAND_EDGES_HZ[i + 1]);
                let ms = match w {
                    Weighting::LinearModel => {
                        let r = linear.as_ref().expect("set above").rows[i].rms * 1e-3;
                        r * r
                    }
                    Weighting::Eq76 => eq76_mean_square(&angular, c, tau, f1, f2),
                    Weighting::Figure19Asymptotes => {
                        gyro_filter_error_mean_square(&angular, tau, f1, f2).map_err(|e| {
                            TestbenchError::InvalidParameter {
                                param: "tau".into(),
                                reason: e.to_string(),
                            }
                        })?
                    }
                };
                ms_total += ms;
                let value = ms.sqrt() * 1e3;
                cells.push(WeightingCell {
                    f_lo_hz: f1,
                    f_hi_hz: f2,
                    paper,
                    value,
                    ratio: value / paper,
                });
            }
            let total = ms_total.sqrt() * 1e3;
            columns.push(WeightingColumn {
                weighting: w,
                tau_s: tau,
                cells,
                total,
                paper_total: col.total_millideg_per_hr,
                total_ratio: total / col.total_millideg_per_hr,
            });
        }
    }
    Ok(WeightingTable { columns })
}

/// `∫_{f1}^{f2} Φ(f)·(c + 2πf)²/(1 + (2πfτ)²) df` in (deg/hr)², `Φ` in arcsec²/Hz; the band
/// split at the weight's corners so each panel is smooth.
fn eq76_mean_square(angular: &dyn Psd, c: f64, tau: f64, f1: f64, f2: f64) -> f64 {
    let weight = |f: f64| {
        let w = 2.0 * PI * f;
        (c + w).powi(2) / (1.0 + (w * tau).powi(2))
    };
    let mut edges = vec![f1, f2];
    edges.extend(
        [c / (2.0 * PI), 1.0 / (2.0 * PI * tau)]
            .into_iter()
            .filter(|&x| x > f1 && x < f2),
    );
    edges.sort_by(f64::total_cmp);
    edges
        .windows(2)
        .map(|e| angular.weighted_integral(&weight, e[0], e[1]))
        .sum()
}
