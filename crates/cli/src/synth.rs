//! `padsim synth`: ground-motion synthesis to CSV.
//!
//! Before any sample: the output's size and the run time are estimated ([`estimate`], refused
//! by [`crate::limits`] beyond the free space or the limits), the output checked writable,
//! `--unit` checked against the model's unit (converted if it is the same dimension, refused
//! if not), and the synthesis's accuracy at the requested rate checked: the realised PSD of the
//! designed filters (`ChannelSynth::realised_psd`, exact) must be within `--max-error-db` of
//! the model in every 1/3-decade band from 2·`--f-min-hz` to 0.45·`--rate-hz`. The CSV is
//! written to a temporary file and renamed when complete; SIGINT/SIGTERM stop it between
//! blocks with the previous file untouched.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use clap::Args;
use padsim_ground::{Channel, ChannelSynth, GroundSynth, Site, SynthOptions};
use padsim_random::StreamSeed;
use padsim_spectra::estimate::third_decade_bands;
use padsim_spectra::units::{KnownUnit, parse_unit, unit_of};
use padsim_spectra::{Psd, SignalUnit};

use crate::csv::SignalWriter;
use crate::limits::{CSV_VALUE_BYTES, Estimate, SYNTH_VALUES_PER_S};
use crate::output::fmt_sig;

/// Arguments of `padsim synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// One channel from this PSD: a built-in name (see `padsim list-psds`) or a CSV table
    /// `frequency_hz,value` (values in unit²/Hz of --unit).
    #[arg(long, conflicts_with = "site", required_unless_present = "site")]
    pub psd: Option<String>,
    /// All six channels (accel x/y/z in m/s², tilt x/y and azimuth z in rad) of a built-in site.
    #[arg(long)]
    pub site: Option<String>,
    /// Unit of the output signal. With a built-in PSD: the model's own unit by default, or any
    /// unit of the same dimension (g → m/s^2, ug; arcsec → rad, urad), converted. With a table
    /// PSD: the table's unit (its values are this unit squared per Hz), default `1`. Refused
    /// with --site (its channels are in SI).
    #[arg(long)]
    pub unit: Option<String>,
    /// Duration of the synthesised record (s).
    #[arg(long)]
    pub duration_s: f64,
    /// Sample rate (Hz).
    #[arg(long)]
    pub rate_hz: f64,
    /// Seed of the realisation.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Lowest frequency synthesised (Hz); content below it is left out.
    #[arg(long, default_value_t = 1e-6)]
    pub f_min_hz: f64,
    /// The largest error of the synthesis (dB, realised against model PSD in any 1/3-decade
    /// band from 2 x --f-min-hz to 0.45 x --rate-hz) accepted before a sample is written.
    #[arg(long, default_value_t = 0.5, value_name = "DB")]
    pub max_error_db: f64,
    /// Output CSV file (written whole or not at all).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// The most rows `padsim synth` writes (1e11: a month at ~40 kHz, terabytes of CSV), whatever
/// `--allow-large` says.
const MAX_ROWS: f64 = 1e11;

/// Rows synthesised per block (and between two looks at SIGINT/SIGTERM).
const BLOCK: usize = 1 << 14;

/// Resolve `--psd`: a built-in model's name, else a CSV table path (values in `unit`²/Hz).
///
/// # Errors
/// Neither a built-in nor a readable table.
pub fn resolve_psd(spec: &str, unit: &SignalUnit) -> Result<Arc<dyn Psd>> {
    if let Some(p) = padsim_spectra::builtin(spec) {
        return Ok(Arc::from(p));
    }
    let path = Path::new(spec);
    if !path.exists() {
        bail!(
            "`{spec}` is neither a built-in PSD ({}) nor an existing table file",
            padsim_spectra::builtin_names().join(", ")
        );
    }
    let table = padsim_spectra::table::TablePsd::from_csv_path(path, unit.clone())?;
    Ok(Arc::new(table))
}

/// A unit option's value (`--unit`), parsed.
///
/// # Errors
/// A blank unit.
pub fn unit_option(option: &str, text: &str) -> Result<KnownUnit> {
    parse_unit(text).with_context(|| {
        format!(
            "{option} `{text}`: a blank unit; expected a unit such as {}",
            padsim_spectra::units::known_unit_symbols().join(", ")
        )
    })
}

/// The rows of `a`'s record.
fn frames(a: &SynthArgs) -> f64 {
    (a.duration_s * a.rate_hz).round()
}

/// The cost of `a`: the CSV's size (its time column's width sampled over the record) and the
/// time to write it.
pub fn estimate(a: &SynthArgs) -> Option<Estimate> {
    let rows = frames(a);
    if !(rows.is_finite() && rows >= 1.0) {
        return None;
    }
    let columns = if a.site.is_some() {
        Channel::ALL.len() as u64
    } else {
        1
    };
    let dt = 1.0 / a.rate_hz;
    let time_bytes = (0..64u64)
        .map(|i| format!("{}", ((rows - 1.0) * i as f64 / 63.0).floor() * dt).len() as f64)
        .sum::<f64>()
        / 64.0;
    let row_bytes = time_bytes + 1.0 + (columns * CSV_VALUE_BYTES) as f64;
    let bytes = rows * row_bytes;
    Some(Estimate {
        outputs: vec![(a.output.clone(), bytes.min(u64::MAX as f64) as u64)],
        memory_bytes: columns * (16 << 20),
        run_time_s: rows * (1 + columns) as f64 / SYNTH_VALUES_PER_S,
        basis: format!("{} rows of about {row_bytes:.0} bytes", fmt_sig(rows, 3)),
    })
}

/// The worst error of `synth`'s realised PSD against its target (dB), band power against band
/// power, over the 1/3-decade bands from 2·f_min to 0.45·rate that hold at least 1e-6 of the
/// strongest band's power (the target's band integrals exact, the realised PSD's integrated in
/// log f on 33 points per band: it is smooth on the filters' resolution); with the band.
/// `None` if no band.
pub fn synthesis_error_db(synth: &ChannelSynth) -> Option<(f64, f64, f64)> {
    let opts = synth.options();
    let psd = synth.psd();
    let bands = third_decade_bands(2.0 * opts.f_min_hz, 0.45 * synth.rate_hz());
    let target: Vec<f64> = bands
        .iter()
        .map(|&(f1, f2)| psd.band_integral(f1, f2))
        .collect();
    let peak = target
        .iter()
        .cloned()
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);
    let mut worst: Option<(f64, f64, f64)> = None;
    for (&(f1, f2), &t) in bands.iter().zip(&target) {
        if !(t.is_finite() && t > 0.0 && t >= 1e-6 * peak) {
            continue;
        }
        const N: usize = 33;
        let h = (f2 / f1).ln() / (N - 1) as f64;
        let mut real = 0.0;
        for k in 0..N {
            let f = f1 * (k as f64 * h).exp();
            let w = if k == 0 || k == N - 1 { 0.5 } else { 1.0 };
            real += w * h * f * synth.realised_psd(f);
        }
        let db = 10.0 * (real / t).log10();
        let db = if db.is_finite() { db } else { f64::INFINITY };
        if worst.is_none_or(|w| db.abs() > w.0.abs()) {
            worst = Some((db, f1, f2));
        }
    }
    worst
}

/// The mean square of the synthesised signal, `∫ realised_psd` from f_min/4 to Nyquist (log
/// trapezoid, 60 points per decade).
fn realised_mean_square(synth: &ChannelSynth) -> f64 {
    let (f1, f2) = (0.25 * synth.options().f_min_hz, 0.5 * synth.rate_hz());
    let n = ((f2 / f1).log10() * 60.0).ceil().max(2.0) as usize;
    let h = (f2 / f1).ln() / n as f64;
    (0..=n)
        .map(|k| {
            let f = f1 * (k as f64 * h).exp();
            let w = if k == 0 || k == n { 0.5 } else { 1.0 };
            w * h * f * synth.realised_psd(f)
        })
        .sum()
}

fn check_accuracy(synth: &ChannelSynth, what: &str, a: &SynthArgs) -> Result<()> {
    if let Some((db, f1, f2)) = synthesis_error_db(synth)
        && (db.is_nan() || db.abs() > a.max_error_db)
    {
        bail!(
            "{what} at --rate-hz {} cannot be synthesised accurately: the realised PSD is {} dB \
             off the model in the band {}-{} Hz (--max-error-db allows {}); raise --rate-hz or \
             --f-min-hz, or smooth the model",
            fmt_sig(a.rate_hz, 6),
            if db.is_finite() {
                format!("{db:+.2}")
            } else {
                "far".into()
            },
            fmt_sig(f1, 3),
            fmt_sig(f2, 3),
            a.max_error_db
        );
    }
    let above = synth.mean_square_above_nyquist();
    let inside = synth.expected_mean_square();
    let realised = realised_mean_square(synth);
    if inside > 0.0 && inside.is_finite() && (realised / inside - 1.0).abs() > 0.1 {
        eprintln!(
            "warning: {what}'s record will hold {:.0} % of the model's mean square between \
             --f-min-hz and Nyquist: the synthesis follows the model up to 0.45 x --rate-hz, \
             and the model has much of its power above that (raise --rate-hz)",
            100.0 * realised / inside
        );
    }
    if !above.is_finite() {
        eprintln!(
            "warning: {what} has an unbounded mean square above the Nyquist frequency {} Hz \
             (its integral diverges there), which the record leaves out",
            fmt_sig(0.5 * a.rate_hz, 4)
        );
    } else if above > 0.1 * (above + inside) {
        eprintln!(
            "warning: {what} holds {:.0} % of its mean square above the Nyquist frequency {} Hz, \
             which the record leaves out (raise --rate-hz to include it)",
            100.0 * above / (above + inside),
            fmt_sig(0.5 * a.rate_hz, 4)
        );
    }
    Ok(())
}

/// A mean square for a message: its value, or "unbounded" where the model's integral diverges.
fn mean_square_text(x: f64) -> String {
    if x.is_finite() {
        fmt_sig(x, 4)
    } else {
        "unbounded (the model's integral diverges)".into()
    }
}

/// Run `padsim synth`.
pub fn run(a: SynthArgs) -> Result<()> {
    for (name, v) in [
        ("duration-s", a.duration_s),
        ("rate-hz", a.rate_hz),
        ("f-min-hz", a.f_min_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("--{name} {v}: expected a positive finite number");
        }
    }
    if !(a.max_error_db.is_finite() && a.max_error_db > 0.0) {
        bail!(
            "--max-error-db {}: expected a positive number of dB",
            a.max_error_db
        );
    }
    if a.f_min_hz >= 0.5 * a.rate_hz {
        bail!(
            "--f-min-hz {} is not below the Nyquist frequency of --rate-hz {} ({} Hz)",
            fmt_sig(a.f_min_hz, 6),
            fmt_sig(a.rate_hz, 6),
            fmt_sig(0.5 * a.rate_hz, 6)
        );
    }
    // The synthesis's pyramid divides the rate by 4 per level, at most 40 levels.
    let f_min_lowest = a.rate_hz / (8.0 * 4f64.powi(40));
    if a.f_min_hz <= f_min_lowest {
        bail!(
            "--f-min-hz {} is too far below --rate-hz {}: at least {} Hz (the synthesis spans \
             at most 40 factors of 4 below the rate)",
            fmt_sig(a.f_min_hz, 6),
            fmt_sig(a.rate_hz, 6),
            fmt_sig(f_min_lowest, 3)
        );
    }
    let frames_f = frames(&a);
    if frames_f > MAX_ROWS {
        bail!(
            "--duration-s {} at --rate-hz {} would write {} rows; at most {MAX_ROWS:e} are allowed",
            fmt_sig(a.duration_s, 6),
            fmt_sig(a.rate_hz, 6),
            fmt_sig(frames_f, 4)
        );
    }
    if frames_f < 1.0 {
        bail!(
            "--duration-s {} at --rate-hz {} gives no sample (the record needs at least one \
             sample interval, {} s)",
            fmt_sig(a.duration_s, 6),
            fmt_sig(a.rate_hz, 6),
            fmt_sig(1.0 / a.rate_hz, 6)
        );
    }
    let frames = frames_f as u64;
    crate::output::check_file_writable(&a.output)?;
    let opts = SynthOptions {
        f_min_hz: a.f_min_hz,
        ..SynthOptions::default()
    };
    if let Some(spec) = &a.psd {
        one_channel(&a, spec, frames, opts)
    } else {
        if let Some(u) = &a.unit {
            bail!(
                "--unit {u} does not apply to --site: its channels are in m/s^2 (acceleration) \
                 and rad (tilt, azimuth), as their headers say"
            );
        }
        site_channels(&a, frames, opts)
    }
}

fn one_channel(a: &SynthArgs, spec: &str, frames: u64, opts: SynthOptions) -> Result<()> {
    let builtin = padsim_spectra::builtin(spec).is_some();
    let table_unit = match (&a.unit, builtin) {
        (Some(u), false) => unit_option("--unit", u)?,
        _ => parse_unit("1").expect("`1` is a unit"),
    };
    let psd = resolve_psd(spec, &table_unit.unit).context("--psd")?;
    let model_unit = unit_of(&psd.unit());
    // A built-in's samples are converted to --unit; a table's are in its own unit.
    let (out_unit, factor) = match (&a.unit, builtin) {
        (Some(u), true) => {
            let want = unit_option("--unit", u)?;
            let f = model_unit.factor_to(&want).with_context(|| {
                format!(
                    "--unit {u}: `{}` is {} ({}), and {u} is {}: no conversion",
                    psd.name(),
                    model_unit.dimension.describe(),
                    model_unit.unit.symbol,
                    want.dimension.describe()
                )
            })?;
            (want.unit.symbol.clone(), f)
        }
        _ => (psd.unit().symbol, 1.0),
    };
    let mut synth = ChannelSynth::new(
        psd.clone(),
        a.rate_hz,
        StreamSeed::new(a.seed, "synth"),
        opts,
    )
    .with_context(|| format!("cannot synthesise PSD `{spec}`"))?;
    check_accuracy(&synth, &format!("`{}`", psd.name()), a)?;
    let dt = 1.0 / a.rate_hz;
    let progress = crate::progress_bar(frames, "synthesising");
    let mut w = SignalWriter::create(&a.output, &[format!("{}[{out_unit}]", psd.name())])?;
    let mut buf = vec![0.0; BLOCK];
    let (mut sum_sq, mut k) = (0.0f64, 0u64);
    while k < frames {
        crate::interrupt::check()?;
        let n = BLOCK.min((frames - k) as usize);
        synth.fill(&mut buf[..n]);
        for &v in &buf[..n] {
            let v = v * factor;
            w.row(k as f64 * dt, &[v])?;
            sum_sq += v * v;
            k += 1;
        }
        progress.inc(n as u64);
    }
    crate::interrupt::check()?;
    w.finish()?;
    progress.finish_and_clear();
    let inside = synth.expected_mean_square();
    let slow = psd.band_integral(a.f_min_hz, (1.0 / a.duration_s).max(a.f_min_hz));
    let slow_note = if inside > 0.0 && slow.is_finite() && slow > 0.01 * inside {
        format!(
            "; {:.0} % of the model's mean square lies below 1/duration = {} Hz, which a record \
             this short shows only in part",
            100.0 * slow / inside,
            fmt_sig(1.0 / a.duration_s, 3)
        )
    } else {
        String::new()
    };
    eprintln!(
        "synthesised {frames} samples of `{}` at {} Hz to {}: rms {} {out_unit} (model between {} Hz and Nyquist: {} {out_unit}); mean square above Nyquist left out: {} ({out_unit})^2{slow_note}",
        psd.name(),
        fmt_sig(a.rate_hz, 6),
        a.output.display(),
        fmt_sig((sum_sq / frames as f64).sqrt(), 5),
        fmt_sig(a.f_min_hz, 2),
        fmt_sig(synth.expected_mean_square().sqrt() * factor, 5),
        mean_square_text(synth.mean_square_above_nyquist() * factor * factor),
    );
    Ok(())
}

fn site_channels(a: &SynthArgs, frames: u64, opts: SynthOptions) -> Result<()> {
    let name = a.site.as_deref().unwrap_or_default();
    let site = Site::builtin(name).context("--site")?;
    let mut synth = GroundSynth::with_options(&site, a.rate_hz, a.seed, opts)
        .with_context(|| format!("cannot synthesise site `{name}`"))?;
    for &c in &Channel::ALL {
        check_accuracy(
            synth.channel(c),
            &format!("site `{name}` channel {}", c.name()),
            a,
        )?;
    }
    let dt = 1.0 / a.rate_hz;
    let progress = crate::progress_bar(frames, "synthesising");
    let columns: Vec<String> = Channel::ALL
        .iter()
        .map(|c| format!("{}[{}]", c.name(), c.si_unit()))
        .collect();
    let mut w = SignalWriter::create(&a.output, &columns)?;
    let nch = Channel::ALL.len();
    let mut buf = vec![0.0; BLOCK * nch];
    let mut sum_sq = [0.0f64; 6];
    let mut k = 0u64;
    while k < frames {
        crate::interrupt::check()?;
        let n = BLOCK.min((frames - k) as usize);
        synth.fill(&mut buf[..n * nch]);
        for frame in buf[..n * nch].chunks_exact(nch) {
            w.row(k as f64 * dt, frame)?;
            for (s, v) in sum_sq.iter_mut().zip(frame) {
                *s += v * v;
            }
            k += 1;
        }
        progress.inc(n as u64);
    }
    crate::interrupt::check()?;
    w.finish()?;
    progress.finish_and_clear();
    let summary: Vec<String> = Channel::ALL
        .iter()
        .zip(sum_sq.iter())
        .map(|(&c, s)| {
            let left_out =
                synth.channel(c).mean_square_above_nyquist() * synth.si_per_unit(c).powi(2);
            format!(
                "{} rms {} {} (expected {}; mean square above Nyquist left out {} ({})^2)",
                c.name(),
                fmt_sig((s / frames as f64).sqrt(), 4),
                c.si_unit(),
                fmt_sig(synth.rms_expected_si(c), 4),
                mean_square_text(left_out),
                c.si_unit()
            )
        })
        .collect();
    eprintln!(
        "synthesised {frames} frames of site `{name}` at {} Hz to {}: {}",
        fmt_sig(a.rate_hz, 6),
        a.output.display(),
        summary.join("; ")
    );
    Ok(())
}
