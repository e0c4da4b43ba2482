//! Table I: the error in gyroscope testing produced by the reference angular spectrum (the
//! Figure 22 reconstruction of NOTES.md) for the drift test's filter τ = 10 s, 30 s, 10 min,
//! 30 min, per decade band and in total, with the note's worst-case geometry
//! (`scenarios/table-one.toml`: the bare floor at latitude 90°, input axis east, so the whole
//! Earth rate acts on the tilt about north).
//!
//! `predicted`: padsim's linear model of that diagram over the site models' whole spectrum
//! (the gyro's rate loop and the drift test's digital filter included), per band as a run's
//! band tables report it. `simulated` (totals only): a one-day run of the scenario, which shows
//! what a day can show — content slower than the run is invisible to it, so it is compared
//! with its own prediction in the note (z), not with the full-spectrum value.

use padsim_spectra::reference::{TABLE_I, TABLE_I_BAND_EDGES_HZ};

use super::{PaperRow, run_note, scenario};
use crate::TestbenchError;
use crate::spec::RunSpec;

/// The shipped scenario of the Table I study.
const TABLE_ONE_TOML: &str = include_str!("../../../../scenarios/table-one.toml");

/// Measured time of the run behind the `simulated` totals (s): one day after the scenario's
/// warm-up (9000 s, five time constants of the 30-min filter).
pub const MEASURED_S: f64 = 86_400.0;

/// The Table I cell that contradicts another (NOTES.md: "two cells of the 1e-4–1e-3 Hz band
/// contradict each other"): `(band index, τ in s)` = the 1e-4–1e-3 Hz band at τ = 10 min.
///
/// Its 11.2 keeps 0.916 of the band's mean square against the unfiltered 11.7, while the
/// τ = 30 min cell's 3.6 keeps 0.095. For a first-order filter no spectrum allows both: with
/// `u = 1/(1 + (2πf·600)²)` the 30-min filter keeps `u/(9 − 8u)`, convex in `u`, so by Jensen's
/// inequality it keeps at least `0.916/(9 − 8·0.916)` = 0.55 of a band whose 10-min share is
/// 0.916; with the Figure 19 asymptotes the 10-min share is at most 9 times the 30-min share,
/// `9·0.095` = 0.85 < 0.916.
/// The Figure 22 reconstruction follows the 30-min cell (ratios 0.88–1.00 for the three
/// weightings), so the 10-min cell is the one left out (ratio 0.58–0.70).
pub const CONTRADICTORY_CELL: (usize, f64) = (2, 600.0);

/// The Table I study's scenario (`scenarios/table-one.toml`), as shipped.
///
/// # Errors
/// The shipped file does not parse (a bug).
pub fn table_one_spec() -> Result<RunSpec, TestbenchError> {
    scenario("table-one.toml", TABLE_ONE_TOML)
}

/// The drift-filter metric of time constant `tau_s` (`gyro-drift-filter/tau_10s`, …).
pub fn metric_name(tau_s: f64) -> String {
    format!("gyro-drift-filter/tau_{tau_s}s")
}

fn tau_label(tau_s: f64) -> String {
    if tau_s >= 60.0 {
        format!("{} min", tau_s / 60.0)
    } else {
        format!("{tau_s} s")
    }
}

fn band_label(i: usize) -> String {
    let (a, b) = (TABLE_I_BAND_EDGES_HZ[i], TABLE_I_BAND_EDGES_HZ[i + 1]);
    if a == 0.0 {
        format!("0-{b:e}")
    } else {
        format!("{a:e}-{b:e}")
    }
}

/// The Table I rows: 8 bands × 4 τ and the 4 totals.
///
/// # Errors
/// The run fails (a bug).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let mut spec = table_one_spec()?;
    spec.run.duration_s = spec.run.warmup_s + MEASURED_S;
    let report = crate::run(&spec)?;
    let rate_hz = 1.0 / spec.run.step_s;
    let mut rows = Vec::new();
    for col in &TABLE_I {
        let tau = col.filter_time_constant_s;
        let name = metric_name(tau);
        let bands = report.band_table(&name).ok_or_else(|| missing(&name))?;
        let metric = report.metric(&name).ok_or_else(|| missing(&name))?;
        let tau_id = format!("tau-{tau}s");
        for (i, (row, &cell)) in bands.rows.iter().zip(&col.band_millideg_per_hr).enumerate() {
            let ratio = row.rms / cell;
            // The first multiple of the step rate 1/h at or above the band's lower edge, if the
            // band holds it: there the drift test's digital filter responds fully again.
            let first = rate_hz * (row.f_lo_hz / rate_hz).ceil().max(1.0);
            let alias_hz = (first <= row.f_hi_hz).then_some(first);
            let within = (ratio - 1.0).abs() <= 0.35;
            let verdict = if (i, tau) == CONTRADICTORY_CELL {
                format!(
                    "{} ±35 % (Table I): the cell contradicts the 30-min cell of its band (NOTES.md; \
                     no spectrum gives both)",
                    if within { "within" } else { "outside" }
                )
            } else if within {
                "within ±35 % (Table I)".to_string()
            } else if let Some(f) = alias_hz {
                format!(
                    "outside ±35 % (Table I): the digital filter's alias at {f} Hz, which the \
                     note's continuous filter has not"
                )
            } else {
                "outside ±35 % (Table I)".to_string()
            };
            let alias = alias_hz.map_or_else(String::new, |f| {
                format!(
                    "; the run's digital filter responds fully again at the multiple {f} Hz of \
                     its step rate, in the band: that alias (width 1/(2πτ)) is in it"
                )
            });
            rows.push(
                PaperRow::new(
                    format!("table-i/{tau_id}/band-{}", band_label(i)),
                    format!("Table I, {} Hz, tau={}", band_label(i), tau_label(tau)),
                    "millideg/hr",
                )
                .paper(cell)
                .predicted(row.rms)
                .verdict(verdict)
                .note(format!(
                    "ratio {ratio:.3}; the bare floor's linear model at latitude 90 deg, full \
                     spectrum{alias}"
                )),
            );
        }
        let ratio = bands.total_rms / col.total_millideg_per_hr;
        rows.push(
            PaperRow::new(
                format!("table-i/{tau_id}/total"),
                format!("Table I, total, tau={}", tau_label(tau)),
                "millideg/hr",
            )
            .paper(col.total_millideg_per_hr)
            .predicted(bands.total_rms)
            .simulated(metric.simulated)
            .verdict(if (ratio - 1.0).abs() <= 0.35 {
                "within ±35 % (Table I)"
            } else {
                "outside ±35 % (Table I)"
            })
            .note(format!(
                "ratio {ratio:.3} (root-sum-square of the bands, as Table I); a {:.0}-s run: {} \
                 — a run cannot show content slower than itself",
                report.metadata.measured_s,
                run_note(metric.simulated, metric.std_error, metric.predicted)
            )),
        );
    }
    Ok(rows)
}

fn missing(name: &str) -> TestbenchError {
    TestbenchError::InvalidParameter {
        param: format!("metric `{name}`"),
        reason: "missing from the Table I run's report".into(),
    }
}
