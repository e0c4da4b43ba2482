//! `padsim plot <KIND> FILE -o OUT`: a scenario's figures as PNG or SVG (the format from OUT's
//! extension), drawn by `padsim-plot` from data extracted here:
//!
//! - `delta-psd`: the PSD of the platform error δ about north and east — the time-domain
//!   estimate of a run (a `LogPsdAccumulator` on δ through a `SignalObserver`, per 1/3-decade
//!   band with its standard error) over the predicted spectrum the run sees (folded to the
//!   step's Nyquist frequency), beside the site's ground tilt spectra.
//! - `bode`: |δx/θ₀| and |δx/(a_y/g)| of the scenario's platform and each `[[compare]]` design,
//!   from the linearised diagram (`padsim_testbench::ground_response`).
//! - `budget`: one metric's noise budget over frequency: each source's seen spectrum through the
//!   metric's weight and the run length, as `f·S(f)` stacked on a linear axis over log
//!   frequency, so that each band's area is its share of the mean square.
//! - `allan`: the Allan deviation of the indicated error: the prediction at many τ (an
//!   `allan-deviation` estimator at each) and the run's `allan-deviation` metrics (one with a
//!   τ per decade is added if the scenario has none), with the IEEE 952 slopes −½, 0, +½.
//! - `table-one`: the predicted Table I bands of the scenario's `gyro-drift-filter` metrics
//!   against the note's printed cells (±35 %, NOTES.md) for the τ the note tabulates.
//!
//! `padsim run FILE -o DIR` writes the δ PSD and budget figures into DIR through
//! [`write_run_plots`] (`--no-plots` skips them).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use padsim_ground::Channel;
use padsim_platforms::frame::{ARCSEC_RAD, STANDARD_GRAVITY_M_S2};
use padsim_plot::{Axis, Color, Figure, Series};
use padsim_spectra::estimate::{LogPsdAccumulator, third_decade_bands};
use padsim_spectra::reference::{TABLE_I_BAND_EDGES_HZ, table_i_column};
use padsim_testbench::predict::{RunSpectra, fold_to_baseband};
use padsim_testbench::procedure::AllanParams;
use padsim_testbench::{Procedure, RunReport, RunSpec, Signal, SignalObserver};

/// Arguments of `padsim plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// What to plot.
    #[arg(value_enum)]
    pub kind: PlotKind,
    /// The scenario file (TOML, see docs/scenarios.md).
    pub file: PathBuf,
    /// The figure to write: a file name ending in .png or .svg (800×500).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// The design to plot (delta-psd, budget, allan, table-one): the scenario's platform (the
    /// default) or one of its [[compare]] designs, by name.
    #[arg(long, value_name = "NAME")]
    pub design: Option<String>,
    /// The metric of a budget plot, e.g. gyro-drift-filter/tau_10s (default: the first).
    #[arg(long, value_name = "NAME")]
    pub metric: Option<String>,
    /// Override run.duration_s (s), e.g. a shorter run behind delta-psd and allan.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
}

/// The kinds of figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlotKind {
    /// PSD of δ per axis: a run's estimate over the prediction, beside the ground's tilt.
    DeltaPsd,
    /// |δ/θ₀| and |δ/(a/g)| of the scenario's designs (linearised).
    Bode,
    /// One metric's noise budget, the sources stacked over frequency (--metric).
    Budget,
    /// Allan deviation of the indicated error: prediction over τ and the run's points.
    Allan,
    /// The note's Table I against the predicted bands of the drift-filter metrics.
    TableOne,
}

/// The `padsim run` options of its figures (flattened into `RunArgs`).
#[derive(Debug, Args)]
pub struct RunPlotArgs {
    /// Do not write the figures that -o writes beside report.json (delta-psd.png, the δ PSD from
    /// a second run of the platform, and budget-<METRIC>.png, one noise budget per metric).
    #[arg(long = "no-plots", action = clap::ArgAction::SetFalse)]
    pub plots: bool,
}

/// Run `padsim plot`.
pub fn run(a: PlotArgs) -> Result<()> {
    let mut spec = crate::run::load(Some(&a.file))?;
    if let Some(d) = a.duration_s {
        spec.run.duration_s = d;
    }
    let what = a.file.display().to_string();
    padsim_testbench::check_before_run(&spec).context(what.clone())?;
    padsim_plot::Format::from_path(&a.output)?;
    crate::output::check_file_writable(&a.output)?;
    let scenario = Scenario {
        name: scenario_name(Some(&a.file)),
    };
    let design = || select_design(&spec, a.design.as_deref());
    let fig = match a.kind {
        PlotKind::DeltaPsd => {
            let one = design()?;
            let (fig, _) = delta_psd_figure(&one, &scenario, true)?;
            fig
        }
        PlotKind::Bode => bode_figure(&spec, &scenario)?,
        PlotKind::Budget => budget_figures(&design()?, &scenario, a.metric.as_deref())?
            .into_iter()
            .next()
            .map(|(_, f)| f)
            .ok_or_else(|| anyhow!("{what}: no metric with a noise budget"))?,
        PlotKind::Allan => allan_figure(&design()?, &scenario, true)?,
        PlotKind::TableOne => table_one_figure(&design()?, &scenario)?,
    };
    padsim_plot::write(&fig, &a.output)?;
    eprintln!("figure written to {}", a.output.display());
    Ok(())
}

/// Write the figures of a `padsim run` into `dir`: `delta-psd.png` (the scenario's platform,
/// from a second run of it that records δ — the only extra cost) and one
/// `budget-<metric>.png` per metric with a noise budget. Nothing when `args` says `--no-plots`.
///
/// # Errors
/// The extra run or the prediction fails; a file cannot be written.
pub fn write_run_plots(
    spec: &RunSpec,
    file: Option<&Path>,
    dir: &Path,
    args: &RunPlotArgs,
) -> Result<()> {
    if !args.plots {
        return Ok(());
    }
    let scenario = Scenario {
        name: scenario_name(file),
    };
    let platform = spec.with_platform(spec.platform.clone());
    eprintln!(
        "plotting: running `{}` again to record δ for its PSD (--no-plots skips the figures)...",
        platform.platform.name()
    );
    let (fig, _) = delta_psd_figure(&platform, &scenario, true)?;
    let mut written = vec![dir.join("delta-psd.png")];
    padsim_plot::write(&fig, &written[0])?;
    if padsim_testbench::is_linear(&platform) {
        for (metric, fig) in budget_figures(&platform, &scenario, None)? {
            let path = dir.join(format!("budget-{}.png", file_stem(&metric)));
            padsim_plot::write(&fig, &path)?;
            written.push(path);
        }
    } else {
        eprintln!(
            "plotting: `{}` is not linear: no noise budget to draw",
            platform.platform.name()
        );
    }
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    eprintln!("figures written: {}", names.join(", "));
    Ok(())
}

/// What a figure's subtitle says of its scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The scenario's file name (or "default scenario").
    pub name: String,
}

fn scenario_name(file: Option<&Path>) -> String {
    match file {
        Some(f) => f.file_name().map_or_else(
            || f.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        ),
        None => "default scenario".into(),
    }
}

/// A metric name as part of a file name: `gyro-drift-filter/tau_10s` → `gyro-drift-filter_tau_10s`.
fn file_stem(metric: &str) -> String {
    metric
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One run of the scenario: its platform, or the `[[compare]]` design named `name`.
pub fn select_design(spec: &RunSpec, name: Option<&str>) -> Result<RunSpec> {
    let runs = spec.runs();
    match name {
        None => Ok(runs.into_iter().next().expect("a scenario has a platform")),
        Some(n) => {
            let names: Vec<&str> = runs.iter().map(|r| r.platform.name()).collect();
            let list = names.join(", ");
            runs.iter()
                .find(|r| r.platform.name() == n)
                .cloned()
                .ok_or_else(|| anyhow!("--design {n}: the scenario's designs are {list}"))
        }
    }
}

/// `run: 86400 s (600 s warm-up), step 0.01 s, seed 1, site reference`.
fn run_line(spec: &RunSpec) -> String {
    let s = &spec.run;
    format!(
        "{} s ({} s warm-up), step {} s, seed {}, site `{}` at {}°",
        s.duration_s, s.warmup_s, s.step_s, s.seed, spec.site.name, spec.site.latitude_deg
    )
}

fn measured_s(spec: &RunSpec) -> f64 {
    let s = &spec.run;
    let n_total = (s.duration_s / s.step_s).round();
    let n_warm = (s.warmup_s / s.step_s).round();
    (n_total - n_warm) * s.step_s
}

/// The weighted mean of `v` over the nodes `(f, w)` falling in each of `per_decade` log bins
/// per decade from `lo_hz` to `hi_hz` (bins with no node left out): `(bin centre, mean)`. A
/// spectrum on quadrature nodes keeps its band integrals.
pub fn log_binned(
    f_hz: &[f64],
    w: &[f64],
    v: &[f64],
    lo_hz: f64,
    hi_hz: f64,
    per_decade: f64,
) -> Vec<(f64, f64)> {
    let n_bins = ((hi_hz / lo_hz).log10() * per_decade).ceil().max(1.0) as usize;
    let mut sum = vec![0.0; n_bins];
    let mut weight = vec![0.0; n_bins];
    for ((&f, &wi), &vi) in f_hz.iter().zip(w).zip(v) {
        if f < lo_hz || f > hi_hz || !vi.is_finite() {
            continue;
        }
        let k = (((f / lo_hz).log10() * per_decade) as usize).min(n_bins - 1);
        sum[k] += wi * vi;
        weight[k] += wi;
    }
    (0..n_bins)
        .filter(|&k| weight[k] > 0.0)
        .map(|k| {
            let centre = lo_hz * 10f64.powf((k as f64 + 0.5) / per_decade);
            (centre.min(hi_hz), sum[k] / weight[k])
        })
        .collect()
}

/// Records δx and δy of a run through two streaming log-frequency PSD estimators: hand it to
/// `padsim_testbench::run_observed`, then to [`delta_psd_figure_from`] (a run that is made
/// anyway, as `padsim run`'s, can draw its δ PSD so without a second run).
pub struct DeltaRecorder {
    accs: Vec<LogPsdAccumulator>,
    bufs: Vec<Vec<f64>>,
}

const TAP_BLOCK: usize = 4096;

impl DeltaRecorder {
    /// A recorder for a run of `spec` (its step's rate, down to the inverse of its measured time).
    ///
    /// # Errors
    /// A step or a duration the estimator cannot take.
    pub fn for_run(spec: &RunSpec) -> Result<Self> {
        let fs_hz = 1.0 / spec.run.step_s;
        let f_min_hz = (1.0 / measured_s(spec)).min(0.1 * fs_hz);
        let accs = (0..2)
            .map(|_| LogPsdAccumulator::new(fs_hz, f_min_hz))
            .collect::<Result<Vec<_>, _>>()
            .context("cannot set up the PSD estimator of δ")?;
        Ok(DeltaRecorder {
            accs,
            bufs: (0..2).map(|_| Vec::with_capacity(TAP_BLOCK)).collect(),
        })
    }
    fn flush(&mut self) {
        for (acc, b) in self.accs.iter_mut().zip(self.bufs.iter_mut()) {
            acc.push(b);
            b.clear();
        }
    }
}

impl SignalObserver for DeltaRecorder {
    fn signals(&self) -> Vec<Signal> {
        vec![Signal::DeltaX, Signal::DeltaY]
    }
    fn observe(&mut self, _t_s: f64, values: &[f64]) {
        for (b, &v) in self.bufs.iter_mut().zip(values) {
            b.push(v);
        }
        if self.bufs[0].len() == TAP_BLOCK {
            self.flush();
        }
    }
}

/// Run `spec` (one design) with a progress bar, `extra` observing.
fn run_with_bar(
    spec: &RunSpec,
    extra: Option<&mut dyn SignalObserver>,
    show: bool,
) -> Result<RunReport> {
    let total = (spec.run.duration_s / spec.run.step_s).round() as u64;
    let bar = crate::progress_bar(total, &format!("simulating {}", spec.platform.name()));
    if !show {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let progress = |done: u64, _total: u64| bar.set_position(done);
    let report = match extra {
        Some(x) => padsim_testbench::run_observed(spec, &progress, x),
        None => padsim_testbench::run_with_progress(spec, &progress),
    }
    .with_context(|| format!("design `{}`", spec.platform.name()))?;
    bar.finish_and_clear();
    Ok(report)
}

/// The δ PSD figure of one design (`spec` with no `[[compare]]`): a run records δ
/// ([`DeltaRecorder`]); beside its estimate the predicted seen spectrum and the site's tilt
/// models ([`delta_psd_figure_from`]). Also returns the run's report.
///
/// # Errors
/// The run or the prediction fails; the run is too short for any 1/3-decade band.
pub fn delta_psd_figure(
    spec: &RunSpec,
    scenario: &Scenario,
    show_progress: bool,
) -> Result<(Figure, RunReport)> {
    let mut rec = DeltaRecorder::for_run(spec)?;
    let report = run_with_bar(spec, Some(&mut rec), show_progress)?;
    Ok((delta_psd_figure_from(spec, scenario, rec)?, report))
}

/// The δ PSD figure of a run of `spec` that `recorded` observed: its estimate per 1/3-decade
/// band (10/duration to 0.4 × the step's rate, ±1 standard error) over the predicted spectrum
/// the run sees (folded to the step's Nyquist frequency, as the samples are), beside the site's
/// tilt models.
///
/// # Errors
/// The prediction fails; the run is too short for any 1/3-decade band.
pub fn delta_psd_figure_from(
    spec: &RunSpec,
    scenario: &Scenario,
    mut recorded: DeltaRecorder,
) -> Result<Figure> {
    let step = spec.run.step_s;
    let fs = 1.0 / step;
    let t = measured_s(spec);
    let prepared = padsim_testbench::prepare(spec).context("prediction")?;
    // A nonlinear diagram's run has no prediction (as in its report): the run and the ground only.
    let linear = padsim_testbench::is_linear(spec);
    recorded.flush();
    let tap = recorded;
    let (f_lo, f_hi) = (10.0 / t, 0.4 * fs);
    let bands = third_decade_bands(f_lo, f_hi);
    if bands.is_empty() {
        bail!(
            "a run of {t} s measured at step {step} s is too short for a PSD between 10/duration and 0.4 x rate"
        );
    }
    let (lo, hi) = (bands[0].0, bands[bands.len() - 1].1);
    let to_arcsec2 = 1.0 / (ARCSEC_RAD * ARCSEC_RAD);
    let design = spec.platform.name();
    let mut fig = Figure::new(
        format!("Platform error δ: PSD, run against prediction — {design}"),
        Axis::new("frequency", "Hz"),
        Axis::new("PSD of δ", "arcsec²/Hz"),
    )
    .subtitle(format!(
        "{}: {}{}",
        scenario.name,
        run_line(spec),
        if linear {
            ""
        } else {
            "; nonlinear: no prediction"
        }
    ));
    let pred = &prepared.pred;
    for (k, (signal, axis)) in [
        (Signal::DeltaX, "δx (about north)"),
        (Signal::DeltaY, "δy (about east)"),
    ]
    .into_iter()
    .enumerate()
    {
        let spectrum = tap.accs[k].spectrum();
        let mut pts = Vec::new();
        let mut bars = Vec::new();
        for &(f1, f2) in &bands {
            let b = spectrum.band(f1, f2);
            if b.covered_hz < 0.999 * (f2 - f1) || b.mean_square <= 0.0 {
                continue;
            }
            let est = b.mean_square / b.covered_hz * to_arcsec2;
            let r = 1.0 + b.relative_std_error();
            pts.push(((f1 * f2).sqrt(), est));
            bars.push((est / r, est * r));
        }
        if let Some(seen) = pred.seen_total(signal).filter(|_| linear) {
            let (ff, ww, pp) = fold_to_baseband(&pred.grid.f_hz, &pred.grid.weight, &seen, step);
            let line: Vec<(f64, f64)> = log_binned(&ff, &ww, &pp, lo, hi, 20.0)
                .into_iter()
                .map(|(f, v)| (f, v * to_arcsec2))
                .collect();
            // δy thinner over δx: where their spectra coincide both stay visible
            fig.push(
                Series::line(format!("{axis}: predicted"), line)
                    .color(Color::Palette(k))
                    .width(4 - 2 * k as u32)
                    .layer(k as i32),
            );
        }
        fig.push(
            Series::markers(format!("{axis}: run, 1/3-decade bands ±1 s.e."), pts)
                .y_bars(bars)
                .color(Color::Palette(k)),
        );
    }
    let site = &prepared.site;
    let n = 200;
    let model = |ch: Channel| -> Vec<(f64, f64)> {
        let c = site.channel(ch);
        (0..=n)
            .map(|i| {
                let f = lo * (hi / lo).powf(i as f64 / n as f64);
                (
                    f,
                    c.psd.value(f) * c.si_per_unit * c.si_per_unit * to_arcsec2,
                )
            })
            .collect()
    };
    let (gx, gy) = (model(Channel::TiltX), model(Channel::TiltY));
    if gx == gy {
        fig.push(
            Series::dashed(
                format!("ground tilt, site `{}` (each axis)", site.name()),
                gx,
            )
            .color(Color::Gray),
        );
    } else {
        fig.push(Series::dashed("ground tilt about north", gx).color(Color::Gray));
        fig.push(
            Series::dashed("ground tilt about east", gy)
                .color(Color::Gray)
                .width(1),
        );
    }
    Ok(fig)
}

/// |δx/θx| and |δx/(a_y/g)| of every design of the scenario (the platform, then each
/// `[[compare]]`), from the linearised diagram, 1e-5 Hz to the ground stream's Nyquist frequency.
///
/// # Errors
/// A design that does not linearise.
pub fn bode_figure(spec: &RunSpec, scenario: &Scenario) -> Result<Figure> {
    let (lo, hi) = (1e-5, 0.5 * spec.run.ground_rate_hz);
    let n = ((hi / lo).log10() * 40.0).ceil() as usize;
    let f: Vec<f64> = (0..=n)
        .map(|i| lo * (hi / lo).powf(i as f64 / n as f64))
        .collect();
    let mut fig = Figure::new(
        "Platform error per unit ground tilt and acceleration (linearised)",
        Axis::new("frequency", "Hz"),
        Axis::new("gain |δx/θ₀|, |δx/(a/g)|", ""),
    )
    .subtitle(format!(
        "{}: δx about north, from the tilt θ₀ about north and the acceleration a along east",
        scenario.name
    ));
    for (k, one) in spec.runs().iter().enumerate() {
        let name = one.platform.name();
        let tilt = padsim_testbench::ground_response(one, Signal::DeltaX, Channel::TiltX, &f)
            .with_context(|| format!("design `{name}`"))?;
        let accel = padsim_testbench::ground_response(one, Signal::DeltaX, Channel::AccelY, &f)
            .with_context(|| format!("design `{name}`"))?;
        let g = STANDARD_GRAVITY_M_S2;
        let accel_pts: Vec<(f64, f64)> = f
            .iter()
            .zip(&accel)
            .map(|(&f, t)| (f, t.norm() * g))
            .collect();
        let accel_zero = accel_pts.iter().all(|p| p.1 < 1e-12);
        let tilt_label = if accel_zero {
            format!("{name}: |δx/θ₀| (|δx/(a/g)| = 0)")
        } else {
            format!("{name}: |δx/θ₀|")
        };
        fig.push(
            Series::line(
                tilt_label,
                f.iter().zip(&tilt).map(|(&f, t)| (f, t.norm())).collect(),
            )
            .color(Color::Palette(k))
            .layer(-(k as i32)),
        );
        if !accel_zero {
            fig.push(
                Series::dashed(format!("{name}: |δx/(a/g)|"), accel_pts)
                    .color(Color::Palette(k))
                    .layer(-(k as i32)),
            );
        }
    }
    Ok(fig)
}

/// Sources whose share of a metric's mean square is below this are drawn as one band.
const MINOR_SOURCE_FRACTION: f64 = 1e-3;

/// The noise-budget figures of one design: `(metric, figure)` for `metric` or, without one,
/// every metric with a budget (the first is the default of `padsim plot budget`).
///
/// # Errors
/// A nonlinear design (no budget); an unknown metric (the known ones are listed).
pub fn budget_figures(
    spec: &RunSpec,
    scenario: &Scenario,
    metric: Option<&str>,
) -> Result<Vec<(String, Figure)>> {
    let (budget, spectra) = padsim_testbench::budget_with_spectra(spec)
        .with_context(|| format!("design `{}`", spec.platform.name()))?;
    if budget.metrics.is_empty() {
        bail!(
            "design `{}` has no noise budget (a nonlinear diagram, or no metric that splits by source)",
            budget.design
        );
    }
    if let Some(m) = metric
        && !budget.metrics.iter().any(|b| b.metric == m)
    {
        let known: Vec<&str> = budget.metrics.iter().map(|b| b.metric.as_str()).collect();
        bail!(
            "--metric {m}: the budget's metrics are {}",
            known.join(", ")
        );
    }
    let t = measured_s(spec);
    let mut out = Vec::new();
    for (mb, sp) in budget.metrics.iter().zip(&spectra) {
        if metric.is_some_and(|m| m != mb.metric) {
            continue;
        }
        let total: Vec<f64> = (0..sp.f_hz.len())
            .map(|i| sp.sources.iter().map(|(_, v)| v[i]).sum())
            .collect();
        let (lo, hi) = mass_range(&sp.f_hz, &sp.weight_hz, &total);
        let per_decade = 30.0;
        let mut fig = Figure::new(
            format!("Noise budget of {} — {}", mb.metric, budget.design),
            Axis::new("frequency", "Hz").log().range(lo, hi),
            Axis::new("f·S(f), area ∝ mean square", format!("({})²", mb.unit))
                .linear()
                .from_zero(),
        )
        .subtitle(format!(
            "{}: predicted {:.4} {} over {t} s measured; seen spectra × the metric's weight",
            scenario.name, mb.predicted, mb.unit
        ));
        let mut minor: Option<Vec<f64>> = None;
        let mut n_minor = 0;
        // Largest share at the bottom; the legend lists the bands top first.
        for (share, (_, v)) in mb.shares.iter().zip(&sp.sources) {
            if share.fraction < MINOR_SOURCE_FRACTION {
                n_minor += 1;
                let m = minor.get_or_insert_with(|| vec![0.0; v.len()]);
                for (a, b) in m.iter_mut().zip(v) {
                    *a += b;
                }
                continue;
            }
            let pts = f_times(&log_binned(&sp.f_hz, &sp.weight_hz, v, lo, hi, per_decade));
            fig.push(Series::stacked(
                format!(
                    "{}: {:.3} {} ({:.1} %)",
                    share.source,
                    share.value,
                    mb.unit,
                    100.0 * share.fraction
                ),
                pts,
            ));
        }
        if let Some(m) = minor {
            let pts = f_times(&log_binned(&sp.f_hz, &sp.weight_hz, &m, lo, hi, per_decade));
            fig.push(
                Series::stacked(format!("{n_minor} more source(s), each < 0.1 %"), pts)
                    .color(Color::Gray),
            );
        }
        out.push((mb.metric.clone(), fig));
    }
    Ok(out)
}

fn f_times(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    pts.iter().map(|&(f, v)| (f, f * v)).collect()
}

/// The frequencies holding the middle 99.9 % of `∫ v df` (nodes `f`, weights `w`), widened by a
/// factor 3 each way.
fn mass_range(f: &[f64], w: &[f64], v: &[f64]) -> (f64, f64) {
    let total: f64 = w.iter().zip(v).map(|(a, b)| a * b.max(0.0)).sum();
    if total.is_nan() || total <= 0.0 {
        return (1e-5, 100.0);
    }
    let mut acc = 0.0;
    let (mut lo, mut hi) = (f[0], f[f.len() - 1]);
    let mut lo_set = false;
    for i in 0..f.len() {
        acc += w[i] * v[i].max(0.0);
        if !lo_set && acc >= 5e-4 * total {
            lo = f[i];
            lo_set = true;
        }
        if acc >= (1.0 - 5e-4) * total {
            hi = f[i];
            break;
        }
    }
    (lo / 3.0, hi * 3.0)
}

const ALLAN_PREFIX: &str = "allan-deviation/tau_";

/// The longest τ of an Allan figure, in steps (the predicted curve's estimators then hold about
/// 80 MB of running sums).
const MAX_CURVE_TAU_STEPS: f64 = 1e6;

/// The Allan deviation figure of one design: the predicted curve at ten τ per decade (from the
/// step to a twentieth of the measured time, at most 1e6 steps) and the run's `allan-deviation`
/// points (± their standard error), with the IEEE 952 slopes.
///
/// # Errors
/// The run or the prediction fails.
pub fn allan_figure(spec: &RunSpec, scenario: &Scenario, show_progress: bool) -> Result<Figure> {
    let step = spec.run.step_s;
    let t = measured_s(spec);
    // τ up to a twentieth of the record (as the procedure allows), and at most
    // MAX_CURVE_TAU_STEPS steps: each estimator holds 2τ/h running sums, ~80·m bytes in all.
    let tau_max = (t / 20.0).min(MAX_CURVE_TAU_STEPS * step);
    let mut ms: Vec<u64> = Vec::new();
    let (k0, k1) = (
        (10.0 * step.log10()).ceil() as i64,
        (10.0 * tau_max.log10()).floor() as i64,
    );
    for k in k0..=k1 {
        let m = (10f64.powf(k as f64 / 10.0) / step).round().max(1.0) as u64;
        if ms.last() != Some(&m) {
            ms.push(m);
        }
    }
    if ms.is_empty() {
        bail!("a run of {t} s is too short for an Allan deviation (τ up to a twentieth of it)");
    }
    let curve_taus: Vec<f64> = ms.iter().map(|&m| m as f64 * step).collect();
    let mut curve_spec = spec.clone();
    curve_spec.procedure = vec![Procedure::AllanDeviation(AllanParams {
        taus_s: curve_taus.clone(),
    })];
    let mut run_spec = spec.clone();
    let has_allan = spec
        .procedure
        .iter()
        .any(|p| matches!(p, Procedure::AllanDeviation(_)));
    if !has_allan {
        let taus: Vec<f64> = (-3..=7)
            .map(|k| 10f64.powi(k))
            .filter(|&tau| tau >= step && tau <= tau_max)
            .map(|tau| (tau / step).round() * step)
            .collect();
        eprintln!(
            "the scenario has no allan-deviation procedure: the run adds one at tau = {taus:?} s"
        );
        run_spec
            .procedure
            .push(Procedure::AllanDeviation(AllanParams { taus_s: taus }));
    }
    padsim_testbench::check_before_run(&curve_spec).context("the predicted Allan curve")?;
    let linear = padsim_testbench::is_linear(spec);
    let (report, curve) = rayon::join(
        || run_with_bar(&run_spec, None, show_progress),
        || -> Result<Vec<(f64, f64)>> {
            if !linear {
                return Ok(Vec::new());
            }
            let p = padsim_testbench::prepare(&curve_spec).context("prediction")?;
            let spectra = RunSpectra {
                grid: &p.pred.grid,
                seen: Signal::ALL.iter().map(|&s| p.pred.seen_total(s)).collect(),
            };
            Ok(p.estimators
                .iter()
                .zip(&curve_taus)
                .filter_map(|(e, &tau)| {
                    let (v, _) = e.predict(&spectra)?;
                    Some((tau, v / e.unit().1))
                })
                .collect())
        },
    );
    let (report, curve) = (report?, curve?);
    let mut points = Vec::new();
    let mut bars = Vec::new();
    let mut unit = String::new();
    for m in &report.metrics {
        let Some(tau) = m
            .name
            .strip_prefix(ALLAN_PREFIX)
            .and_then(|s| s.strip_suffix('s'))
            .and_then(|s| s.parse::<f64>().ok())
        else {
            continue;
        };
        unit.clone_from(&m.unit);
        points.push((tau, m.simulated));
        bars.push((m.simulated - m.std_error, m.simulated + m.std_error));
    }
    if unit.is_empty() {
        unit = spec.instrument.def().report_unit().0.to_string();
    }
    let values: Vec<f64> = curve
        .iter()
        .chain(&points)
        .map(|p| p.1)
        .filter(|v| *v > 0.0)
        .collect();
    let vmin = values.iter().copied().fold(f64::INFINITY, f64::min);
    let vmax = values.iter().copied().fold(0.0, f64::max);
    let tlo = points.iter().map(|p| p.0).fold(curve_taus[0], f64::min);
    let thi = points.iter().map(|p| p.0).fold(tau_max, f64::max);
    let mut y = Axis::new("Allan deviation σ(τ)", unit.clone()).log();
    if vmax > 0.0 {
        y = y.range(vmin / 3.0, vmax * 3.0);
    }
    let mut fig = Figure::new(
        format!(
            "Allan deviation of the indicated error — {}",
            spec.platform.name()
        ),
        Axis::new("averaging time τ", "s")
            .log()
            .range(tlo / 1.5, thi * 1.5),
        y,
    )
    .subtitle(format!("{}: {}", scenario.name, run_line(spec)));
    if !curve.is_empty() {
        for ((slope, label), color) in [
            (-0.5, "slope −½ (angle random walk), touching from below"),
            (0.0, "slope 0 (bias instability), at the minimum"),
            (0.5, "slope +½ (rate random walk), touching from below"),
        ]
        .into_iter()
        .zip([2, 4, 5])
        {
            let c = envelope_below(&curve, slope);
            let line = [tlo / 1.5, thi * 1.5]
                .iter()
                .map(|&tau| (tau, c * tau.powf(slope)))
                .collect();
            fig.push(
                Series::dashed(label, line)
                    .color(Color::Palette(color))
                    .width(1),
            );
        }
        fig.push(Series::line("predicted", curve).color(Color::Palette(0)));
    }
    if !points.is_empty() {
        fig.push(
            Series::markers("run (time domain), ±1 s.e.", points)
                .y_bars(bars)
                .color(Color::Palette(3)),
        );
    }
    Ok(fig)
}

/// The largest `c` with `c·τ^slope ≤ σ(τ)` along `curve`: the reference line of that slope
/// touching the curve from below (IEEE 952's bound: for slope −½, `N ≤ min σ(τ)·√τ`).
fn envelope_below(curve: &[(f64, f64)], slope: f64) -> f64 {
    curve
        .iter()
        .filter(|p| p.1 > 0.0)
        .map(|&(tau, sigma)| sigma / tau.powf(slope))
        .fold(f64::INFINITY, f64::min)
}

/// The Table I figure of one design: per `gyro-drift-filter` metric, the predicted rms per
/// decade band (the ground's full spectrum through the filter's weight) as steps, and for the
/// τ the note tabulates its printed cells (±35 %) as markers.
///
/// # Errors
/// No drift-filter metric; the prediction fails.
pub fn table_one_figure(spec: &RunSpec, scenario: &Scenario) -> Result<Figure> {
    let tables = padsim_testbench::predicted_bands(spec)
        .with_context(|| format!("design `{}`", spec.platform.name()))?;
    let drift: Vec<_> = tables
        .iter()
        .filter_map(|t| {
            let tau = t
                .signal
                .strip_prefix("gyro-drift-filter/tau_")?
                .strip_suffix('s')?
                .parse::<f64>()
                .ok()?;
            Some((tau, t))
        })
        .collect();
    if drift.is_empty() {
        bail!(
            "table-one needs a gyro-drift-filter procedure (the scenario's metrics: {})",
            tables
                .iter()
                .map(|t| t.signal.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    // The first band starts at 0 Hz: drawn from a decade below its upper edge.
    let edge = |i: usize| {
        if i == 0 {
            TABLE_I_BAND_EDGES_HZ[1] / 10.0
        } else {
            TABLE_I_BAND_EDGES_HZ[i]
        }
    };
    let unit = drift[0].1.unit.clone();
    let mut fig = Figure::new(
        "Table I: gyro drift-test error per band, padsim vs the note",
        Axis::new("frequency band", "Hz").log(),
        Axis::new("error per band (rms)", unit.clone()).log(),
    )
    .subtitle(format!(
        "{}: {} at {}°, site {}; first band: all below 10⁻⁵ Hz; note's cells ±35 %",
        scenario.name,
        spec.platform.name(),
        spec.site.latitude_deg,
        spec.site.name
    ));
    for (k, (tau, table)) in drift.iter().enumerate() {
        let mut steps = Vec::new();
        for (i, row) in table.rows.iter().enumerate() {
            steps.push((edge(i), row.rms));
            steps.push((edge(i + 1), row.rms));
        }
        fig.push(
            Series::line(
                format!("τ = {tau} s: padsim, total {:.1}", table.total_rms),
                steps,
            )
            .color(Color::Palette(k)),
        );
        if let Some(col) = table_i_column(*tau).filter(|_| unit == "millideg/hr") {
            let pts: Vec<(f64, f64)> = col
                .band_millideg_per_hr
                .iter()
                .enumerate()
                .map(|(i, &v)| ((edge(i) * edge(i + 1)).sqrt(), v))
                .collect();
            let bars = pts.iter().map(|p| (0.65 * p.1, 1.35 * p.1)).collect();
            fig.push(
                Series::markers(
                    format!("τ = {tau} s: note, total {}", col.total_millideg_per_hr),
                    pts,
                )
                .y_bars(bars)
                .color(Color::Palette(k)),
            );
        }
    }
    Ok(fig)
}
