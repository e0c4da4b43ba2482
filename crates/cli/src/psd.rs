//! `padsim psd`: the PSD of a CSV signal per 1/3-decade band, optionally beside a model.
//!
//! - **Units are checked**: each column's unit comes from its header (`accel_x[m/s^2]`,
//!   `tilt_x_rad`, `accel_x_g`; `--signal-unit` for headers that name none) and a model is
//!   compared only with columns of the same dimension, converted to one unit (`--unit`, or the
//!   column's own); a column of another dimension is refused if asked for by `--column`, and
//!   left out of the comparison (said so) otherwise.
//! - **Finite or refused**: each column is scaled by a power of two from its first block
//!   before the estimate (exact, so nothing is lost) and every value printed is rescaled in
//!   logarithms, so data of 1e200 or 1e-200 give their PSD, not `inf` or `0`; a band where the
//!   model is zero, or the estimate is, says so in words instead of an infinite ratio.
//! - **Real-world timing**: times need only be uniform to their printed precision, the rate
//!   is estimated from the whole record ([`crate::csv::SignalReader`]): the estimator runs at a
//!   normalised rate of 1 and its frequencies are scaled once the record is read.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use padsim_spectra::estimate::{LogPsdAccumulator, third_decade_bands};
use padsim_spectra::units::{KnownUnit, column_unit, parse_unit, unit_of};

use crate::csv::{DEFAULT_MAX_STREAM_ROWS, SignalReader};
use crate::limits::{Estimate, PSD_BYTES_PER_S};
use crate::output::fmt_sig;
use crate::synth::unit_option;

/// Arguments of `padsim psd`.
#[derive(Debug, Args)]
pub struct PsdArgs {
    /// A signal CSV (header `time_s,<column>[unit],...`, uniformly sampled to the precision its
    /// times are printed with), as `padsim synth` writes; a pipe is read up to --max-rows.
    pub file: PathBuf,
    /// Compare with this PSD: a built-in name or a CSV table `frequency_hz,value`.
    #[arg(long)]
    pub compare: Option<String>,
    /// Unit of a --compare table's signal (its values are this unit squared per Hz); a
    /// built-in model has its own unit.
    #[arg(long, value_name = "UNIT")]
    pub compare_unit: Option<String>,
    /// Print the PSD (and the model) in this unit squared per Hz; it must measure what the
    /// columns measure (g, m/s^2, ug; rad, urad, arcsec; ...). Default: each column's own.
    #[arg(long, value_name = "UNIT")]
    pub unit: Option<String>,
    /// The unit of the signal columns whose header names none.
    #[arg(long, value_name = "UNIT")]
    pub signal_unit: Option<String>,
    /// Which signal column to analyse (1 = the first after time); default: all.
    #[arg(long)]
    pub column: Option<usize>,
    /// The most rows read from an input that is not a regular file (a pipe, a device).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_STREAM_ROWS)]
    pub max_rows: u64,
}

/// Samples per block handed to the estimators (and between two looks at SIGINT/SIGTERM).
const BLOCK: usize = 4096;

/// Scaled values beyond `2^MAX_SCALED_LOG2` would overflow when squared and summed.
const MAX_SCALED_LOG2: i32 = 400;

/// The cost of `a`: reading its file (its size, or --max-rows rows of a pipe).
pub fn estimate(a: &PsdArgs) -> Option<Estimate> {
    let meta = std::fs::metadata(&a.file).ok()?;
    let (bytes, basis) = if meta.is_file() {
        (
            meta.len() as f64,
            format!("reading {}", crate::limits::human_bytes(meta.len() as f64)),
        )
    } else {
        (
            a.max_rows as f64 * 30.0,
            format!("up to --max-rows {} rows from a pipe", a.max_rows),
        )
    };
    Some(Estimate {
        outputs: Vec::new(),
        memory_bytes: 64 << 20,
        run_time_s: bytes / PSD_BYTES_PER_S,
        basis,
    })
}

/// A positive value `m·2^(2·log2_scale)` printed with 4 significant digits, in scientific
/// notation, even beyond the range of `f64`.
fn fmt_scaled(m: f64, log2_scale: i32, width: usize) -> String {
    if m == 0.0 {
        return format!("{:>width$}", "0");
    }
    let v = m * 2f64.powi(2 * log2_scale);
    if v.is_finite() && v.is_normal() {
        return format!("{v:>width$.4e}");
    }
    let l = m.log10() + 2.0 * log2_scale as f64 * std::f64::consts::LOG10_2;
    let mut e = l.floor();
    let mut mant = 10f64.powf(l - e);
    if mant >= 9.99995 {
        mant /= 10.0;
        e += 1.0;
    }
    format!("{:>width$}", format!("{mant:.4}e{e}"))
}

/// One analysed column: where it is, its unit, how it is scaled and reported.
struct ColumnPlan {
    index: usize,
    name: String,
    /// Unit of the printed PSD.
    report: Option<KnownUnit>,
    /// Column unit → report unit.
    factor: f64,
    /// Compared with the model (same dimension).
    compare: bool,
    /// Why not, if there is a model.
    not_compared: Option<String>,
    /// `x·2^-log2_scale` is what the estimator sees; set from the first block.
    log2_scale: Option<i32>,
}

/// Run `padsim psd`.
pub fn run(a: PsdArgs) -> Result<()> {
    if a.max_rows == 0 {
        bail!("--max-rows 0: expected at least 2 rows");
    }
    let mut reader = SignalReader::open(&a.file, Some(a.max_rows))?;
    let file = a.file.display().to_string();
    let ncol = reader.columns.len();
    let selected: Vec<usize> = match a.column {
        Some(c) if (1..=ncol).contains(&c) => vec![c - 1],
        Some(c) => bail!("--column {c}: {file} has signal columns 1 to {ncol}"),
        None => (0..ncol).collect(),
    };
    let model = match &a.compare {
        None => {
            if let Some(u) = &a.compare_unit {
                bail!("--compare-unit {u} applies to a --compare table, and there is no --compare");
            }
            None
        }
        Some(spec) => {
            let builtin = padsim_spectra::builtin(spec).is_some();
            if builtin && let Some(u) = &a.compare_unit {
                bail!(
                    "--compare-unit {u} applies to a --compare table; built-in `{spec}` is in {}",
                    padsim_spectra::builtin(spec)
                        .map(|p| p.unit().symbol)
                        .unwrap_or_default()
                );
            }
            let table_unit = match &a.compare_unit {
                Some(u) => unit_option("--compare-unit", u)?,
                None => parse_unit("1").expect("`1` is a unit"),
            };
            Some(crate::synth::resolve_psd(spec, &table_unit.unit).context("--compare")?)
        }
    };
    let model_unit = model.as_ref().map(|m| unit_of(&m.unit()));
    let report_unit = a
        .unit
        .as_deref()
        .map(|u| unit_option("--unit", u))
        .transpose()?;
    let signal_unit = a
        .signal_unit
        .as_deref()
        .map(|u| unit_option("--signal-unit", u))
        .transpose()?;
    let mut plans = Vec::new();
    for &c in &selected {
        let name = reader.columns[c].clone();
        let unit = match (column_unit(&name), &signal_unit) {
            (Some(h), Some(s)) if h.factor_to(s) != Some(1.0) => bail!(
                "--signal-unit {}: column `{name}` of {file} says it is in {}",
                s.unit.symbol,
                h.unit.symbol
            ),
            (Some(h), _) => Some(h),
            (None, s) => s.clone(),
        };
        let (report, factor) = match (&unit, &report_unit) {
            (Some(u), Some(r)) => match u.factor_to(r) {
                Some(f) => (Some(r.clone()), f),
                None => bail!(
                    "--unit {}: column `{name}` is {} ({}), and {} is {}: no conversion",
                    r.unit.symbol,
                    u.dimension.describe(),
                    u.unit.symbol,
                    r.unit.symbol,
                    r.dimension.describe()
                ),
            },
            (None, Some(r)) => bail!(
                "--unit {}: column `{name}` of {file} names no unit to convert from (write it \
                 `{name}[unit]` or `{name}_rad`, `{name}_g`, ..., or give --signal-unit)",
                r.unit.symbol
            ),
            (u, None) => (u.clone(), 1.0),
        };
        let (compare, not_compared) = match (&model, &model_unit, &report) {
            (None, ..) => (false, None),
            (Some(m), Some(mu), Some(r)) => match mu.factor_to(r) {
                Some(_) => (true, None),
                None => (
                    false,
                    Some(format!(
                        "column `{name}` is {} ({}) and `{}` is {} ({}): not compared{}",
                        r.dimension.describe(),
                        r.unit.symbol,
                        m.name(),
                        mu.dimension.describe(),
                        mu.unit.symbol,
                        if a.compare_unit.is_none()
                            && a.compare
                                .as_deref()
                                .is_some_and(|c| padsim_spectra::builtin(c).is_none())
                        {
                            " (a table's unit is given by --compare-unit)"
                        } else {
                            ""
                        }
                    )),
                ),
            },
            (Some(m), _, _) => (
                false,
                Some(format!(
                    "column `{name}` names no unit (write it `{name}[unit]` or `{name}_rad`, \
                     `{name}_g`, ..., or give --signal-unit), so it cannot be compared with \
                     `{}` ({})",
                    m.name(),
                    m.unit().symbol
                )),
            ),
        };
        if let (Some(why), Some(_)) = (&not_compared, a.column) {
            bail!(
                "--compare {}: {why}",
                a.compare.as_deref().unwrap_or_default()
            );
        }
        plans.push(ColumnPlan {
            index: c,
            name,
            report,
            factor,
            compare,
            not_compared,
            log2_scale: None,
        });
    }
    if model.is_some() && !plans.iter().any(|p| p.compare) {
        let why: Vec<String> = plans
            .iter()
            .filter_map(|p| p.not_compared.clone())
            .collect();
        bail!(
            "--compare {}: no column of {file} can be compared: {}",
            a.compare.as_deref().unwrap_or_default(),
            why.join("; ")
        );
    }
    // Normalised rate 1: frequencies are scaled once the whole record has given the rate.
    let mut accs = plans
        .iter()
        .map(|_| LogPsdAccumulator::new(1.0, 1e-10))
        .collect::<Result<Vec<_>, _>>()
        .context("cannot set up the PSD estimator")?;
    let mut bufs = vec![Vec::with_capacity(BLOCK); plans.len()];
    let flush = |plans: &mut [ColumnPlan],
                 bufs: &mut [Vec<f64>],
                 accs: &mut [LogPsdAccumulator],
                 line: u64|
     -> Result<()> {
        for ((p, b), acc) in plans.iter_mut().zip(bufs.iter_mut()).zip(accs.iter_mut()) {
            let k = *p.log2_scale.get_or_insert_with(|| {
                let max = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if max > 0.0 {
                    max.log2().ceil() as i32
                } else {
                    0
                }
            });
            let s = 2f64.powi(-k);
            for v in b.iter_mut() {
                *v *= s;
                if v.abs() > 2f64.powi(MAX_SCALED_LOG2) {
                    bail!(
                        "{file}: column `{}` grows from about 2^{k} in its first {BLOCK} samples \
                         past 2^{} by row {line}: too wide a range of values for one estimate",
                        p.name,
                        k + MAX_SCALED_LOG2
                    );
                }
            }
            acc.push(b);
            b.clear();
        }
        Ok(())
    };
    while let Some(row) = reader.next_row()? {
        for (b, p) in bufs.iter_mut().zip(&plans) {
            b.push(row[p.index]);
        }
        if bufs[0].len() == BLOCK {
            crate::interrupt::check()?;
            flush(&mut plans, &mut bufs, &mut accs, reader.rows())?;
        }
    }
    flush(&mut plans, &mut bufs, &mut accs, reader.rows())?;
    let sampling = reader.finish()?;
    let fs_hz = 1.0 / sampling.dt_s;
    let frames = sampling.rows;
    let duration_s = frames as f64 * sampling.dt_s;
    let bands = third_decade_bands(10.0 / duration_s, 0.4 * fs_hz);
    if bands.is_empty() {
        bail!(
            "{file}: {frames} samples at {} Hz are too few for any 1/3-decade band between \
             10/duration and 0.4 x rate (at least ~50 samples)",
            fmt_sig(fs_hz, 6)
        );
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {file}: {frames} samples at {} Hz ({} s; rate from the whole record, times printed \
         to ±{} s); bands from 10/duration to 0.4 x rate",
        fmt_sig(fs_hz, 9),
        fmt_sig(duration_s, 9),
        fmt_sig(sampling.tolerance_s, 2)
    );
    for (p, acc) in plans.iter().zip(&accs) {
        let spectrum = acc.spectrum();
        let k = p.log2_scale.unwrap_or(0);
        let unit = p
            .report
            .as_ref()
            .map_or("unit".to_string(), |u| u.unit.symbol.clone());
        let _ = writeln!(out, "\n## column {} (PSD in ({unit})^2/Hz)", p.name);
        if let Some(why) = &p.not_compared {
            let _ = writeln!(out, "# {why}");
        }
        let compared = if p.compare { model.as_ref() } else { None };
        // Model unit → report unit.
        let model_factor = match (compared, &model_unit, &p.report) {
            (Some(_), Some(mu), Some(r)) => mu.factor_to(r).unwrap_or(1.0),
            _ => 1.0,
        };
        match compared {
            Some(m) => {
                let _ = writeln!(
                    out,
                    "{:>11} {:>11} {:>13} {:>13} {:>9} {:>8}",
                    "f_lo_hz",
                    "f_hi_hz",
                    "psd_est",
                    format!("psd_{}", m.name()),
                    "ratio_db",
                    "se_db"
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "{:>11} {:>11} {:>13} {:>8}",
                    "f_lo_hz", "f_hi_hz", "psd_est", "se_db"
                );
            }
        }
        // The estimate in report units is est_scaled·factor²·2^(2k), printed by fmt_scaled.
        for &(f1, f2) in &bands {
            let b = spectrum.band(f1 / fs_hz, f2 / fs_hz);
            if b.covered_hz < 0.999 * (f2 - f1) / fs_hz {
                continue;
            }
            let est = b.mean_square / (b.covered_hz * fs_hz) * p.factor * p.factor;
            let se_db = if b.dof > 0.0 {
                format!("{:.2}", 10.0 * (1.0 + b.relative_std_error()).log10())
            } else {
                "-".into()
            };
            let est_text = fmt_scaled(est, k, 13);
            match compared {
                Some(m) => {
                    let mdl = model_factor * model_factor * m.band_integral(f1, f2) / (f2 - f1);
                    let (mdl_text, ratio, note) = if !(mdl > 0.0 && mdl.is_finite()) {
                        (
                            format!("{:>13}", if mdl == 0.0 { "0" } else { "-" }),
                            "-".to_string(),
                            "  the model is zero in this band: no ratio",
                        )
                    } else if est <= 0.0 {
                        (
                            format!("{mdl:>13.4e}"),
                            "-".to_string(),
                            "  no power in this band: no ratio",
                        )
                    } else {
                        let db = 10.0 * est.log10() + 20.0 * k as f64 * std::f64::consts::LOG10_2
                            - 10.0 * mdl.log10();
                        (format!("{mdl:>13.4e}"), format!("{db:.2}"), "")
                    };
                    let _ = writeln!(
                        out,
                        "{f1:>11.4e} {f2:>11.4e} {est_text} {mdl_text} {ratio:>9} {se_db:>8}{note}",
                    );
                }
                None => {
                    let _ = writeln!(out, "{f1:>11.4e} {f2:>11.4e} {est_text} {se_db:>8}");
                }
            }
        }
    }
    crate::output::print_stdout(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_values_print_beyond_f64() {
        assert_eq!(fmt_scaled(1.0, 0, 0), "1.0000e0");
        assert_eq!(fmt_scaled(1.0, 600, 0), "1.7218e361");
        assert_eq!(fmt_scaled(1.0, -600, 0), "5.8077e-362");
        assert_eq!(fmt_scaled(0.0, 5, 3), "  0");
    }
}
