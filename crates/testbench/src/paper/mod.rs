//! The note's quantitative results, reproduced: one [`PaperRow`] per value the note prints (or
//! that its corrections, `../shared/reference/NOTES.md`, establish), each beside padsim's
//! frequency-domain value and, where a run applies, its time-domain value.
//!
//! Main items:
//! - [`PaperRow`]: `id`, `source`, `paper` (the note's printed value), `predicted` (padsim's
//!   frequency-domain value), `simulated` (padsim's time-domain value, where a run applies),
//!   `unit`, `verdict`, `note`.
//! - [`SECTIONS`]: the rows by topic, each section a function computing its rows (a caller may
//!   run them in parallel; [`rows`] runs them in order): Table I ([`table_one`]), the
//!   accelerometer study of eqs. 71–75 and Section I's averaging example ([`accel`]), the
//!   sinusoid responses of eqs. 7–11 and Figures 14, 15 and 19 ([`sines`]), the gyro's vibration
//!   sensitivity of eqs. 22, 32, 33 and Figure 17 ([`coning`]), the MIT level-vial loop of eqs.
//!   1–3 and Figure 8 ([`mit`]), the dead-zone averages of eqs. 46–49 ([`dead_zone`]).
//! - [`table_i_weightings`]: which weighting of the Figure 22 reconstruction gives which Table I
//!   ([`WeightingTable`]).
//!
//! Every row is computed; none is typed in. A value the model cannot reproduce says so in its
//! verdict and note. Time-domain runs are short (the whole set takes about a minute of one
//! core); each simulated statistic carries its standard error in the row's note.
//!
//! ```no_run
//! let rows = padsim_testbench::paper::rows()?;
//! assert!(rows.iter().any(|r| r.id == "table-i/tau-10s/total"));
//! # Ok::<(), padsim_testbench::TestbenchError>(())
//! ```

pub mod accel;
pub mod coning;
pub mod dead_zone;
pub mod mit;
pub mod sines;
pub mod table_one;
mod weighting;

use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::spec::RunSpec;

pub use table_one::{CONTRADICTORY_CELL, table_one_spec};
pub use weighting::{
    Weighting, WeightingCell, WeightingColumn, WeightingTable, table_i_weightings,
};

/// One reproduced value of the note.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperRow {
    /// Stable identifier, `topic/case/quantity` (e.g. `table-i/tau-10s/total`).
    pub id: String,
    /// Where in the note (e.g. `Table I, total, tau=10 s`).
    pub source: String,
    /// The note's printed value (`None` where the note prints none, e.g. a lost figure's curve).
    pub paper: Option<f64>,
    /// padsim's frequency-domain value (a linearised diagram's response or a spectral integral;
    /// a closed form where padsim has no linear model of the effect, said in `note`).
    pub predicted: Option<f64>,
    /// padsim's time-domain value, where a run applies.
    pub simulated: Option<f64>,
    /// Unit of the three values.
    pub unit: String,
    /// The comparison: `match …`, `within ±35 % (Table I)`, `misprint in the note: …`, ….
    pub verdict: String,
    /// How the values were obtained, and standard errors of simulated statistics.
    pub note: String,
}

impl PaperRow {
    fn new(id: impl Into<String>, source: impl Into<String>, unit: &str) -> Self {
        PaperRow {
            id: id.into(),
            source: source.into(),
            paper: None,
            predicted: None,
            simulated: None,
            unit: unit.to_string(),
            verdict: String::new(),
            note: String::new(),
        }
    }
    fn paper(mut self, v: f64) -> Self {
        self.paper = Some(v);
        self
    }
    fn predicted(mut self, v: f64) -> Self {
        self.predicted = Some(v);
        self
    }
    fn simulated(mut self, v: f64) -> Self {
        self.simulated = Some(v);
        self
    }
    fn simulated_opt(mut self, v: Option<f64>) -> Self {
        self.simulated = v;
        self
    }
    fn verdict(mut self, v: impl Into<String>) -> Self {
        self.verdict = v.into();
        self
    }
    fn note(mut self, v: impl Into<String>) -> Self {
        self.note = v.into();
        self
    }
}

/// A topic's rows and the function computing them.
#[derive(Clone, Copy, Debug)]
pub struct Section {
    /// Short name.
    pub name: &'static str,
    /// Computes the section's rows.
    pub compute: fn() -> Result<Vec<PaperRow>, TestbenchError>,
}

/// Every section, in the order [`rows`] reports them.
pub const SECTIONS: [Section; 6] = [
    Section {
        name: "Table I",
        compute: table_one::rows,
    },
    Section {
        name: "accelerometer (eqs. 44, 62, 71-75)",
        compute: accel::rows,
    },
    Section {
        name: "sinusoids (eqs. 7-11, Figures 14, 15, 19)",
        compute: sines::rows,
    },
    Section {
        name: "gyro vibration sensitivity (eqs. 22, 32, 33, Figure 17)",
        compute: coning::rows,
    },
    Section {
        name: "MIT level-vial loop (eqs. 1-3, Figure 8)",
        compute: mit::rows,
    },
    Section {
        name: "dead zone (eqs. 46-49)",
        compute: dead_zone::rows,
    },
];

/// Every row, section by section (sequentially; `padsim paper` runs the sections in parallel).
///
/// # Errors
/// A run or an analysis that fails (a bug: every spec here is fixed).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let mut all = Vec::new();
    for s in &SECTIONS {
        all.extend((s.compute)()?);
    }
    Ok(all)
}

/// A shipped scenario (`scenarios/NAME`, its text), parsed.
fn scenario(file: &str, text: &str) -> Result<RunSpec, TestbenchError> {
    toml::from_str(text).map_err(|e| TestbenchError::InvalidParameter {
        param: format!("scenarios/{file}"),
        reason: e.to_string(),
    })
}

/// `a/b − 1`.
fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// A relative tolerance as a percentage, e.g. `0.1 %`.
fn pct(tol: f64) -> String {
    let p = 100.0 * tol;
    if p >= 1.0 {
        format!("{p:.0} %")
    } else {
        format!("{p} %")
    }
}

/// `match WHAT within TOL` if `|value/reference − 1| ≤ tol`, else `differs from WHAT by ±x %`.
fn compare(value: f64, reference: f64, tol: f64, what: &str) -> String {
    let r = rel(value, reference);
    if r.abs() <= tol {
        format!("match {what} within {}", pct(tol))
    } else {
        format!("differs from {what} by {:+.2} %", 100.0 * r)
    }
}

/// Whether `value` rounds to `printed` at `printed`'s `digits` significant digits.
fn rounds_to(value: f64, printed: f64, digits: i32) -> bool {
    let scale = 10f64.powi(digits - 1 - printed.abs().log10().floor() as i32);
    (value * scale).round() == (printed * scale).round()
}

/// `simulated ± se (predicted for this run: p, z = …)`.
fn run_note(sim: f64, se: f64, run_predicted: Option<f64>) -> String {
    match run_predicted {
        Some(p) if se > 0.0 => format!(
            "simulated {sim:.4} ± {se:.4} (1σ); this run's own prediction {p:.4} (z = {:+.2})",
            (sim - p) / se
        ),
        _ => format!("simulated {sim:.4} ± {se:.4} (1σ)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_and_comparisons() {
        assert!(rounds_to(7.292e-5, 7.3e-5, 2));
        assert!(rounds_to(579.8, 580.0, 2));
        assert!(!rounds_to(0.003333, 0.0032, 2));
        assert!(rounds_to(0.3472, 0.35, 2));
        assert_eq!(compare(1.0005, 1.0, 1e-3, "x"), "match x within 0.1 %");
        assert_eq!(compare(1.02, 1.0, 1e-3, "x"), "differs from x by +2.00 %");
    }
}
