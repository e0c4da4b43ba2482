//! The library entry point: [`run`] a [`RunSpec`] into a [`RunReport`], the frequency-domain
//! [`predict`]ion of the same diagram, and the checks before a run ([`check_before_run`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use padsim_dynamics::{
    Complex, Integrator, NoiseProcess, Observer, SignalView, SimOptions, frequency_response,
    linearize, poles,
};
use padsim_ground::{Channel, GroundSynth, Site};
use padsim_platforms::{
    GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_BLOCK, GROUND_RATE_INPUT, GroundEntry,
    GroundStream, PlatformDiagram, blocks::catmull_rom_spectrum,
};
use padsim_spectra::{Psd, SignalUnit};

use crate::TestbenchError;
use crate::predict::{
    ChannelInputs, ChannelPsd, ErrorSpectrum, RunSpectra, SpectralGrid, TABLE_I_BAND_EDGES_HZ,
    fold_frequency, sinc2,
};
use crate::procedure::{Estimator, RunGeometry, Signal};
use crate::report::{BandRow, BandTable, Metric, Prediction, RunMetadata, RunReport};
use crate::runlog::{EventLevel, LogTaps, RunLog};
use crate::spec::{RunSpec, bad};

/// Images of the ground stream (multiples of its rate) included in what a run sees.
const IMAGES: usize = 6;

/// Build the spec's diagram (its platform design + the instrument) with its ground and
/// disturbances entering as `entry`.
///
/// # Errors
/// Bad parameters; a diagram that does not build.
pub fn build_diagram(
    spec: &RunSpec,
    entry: GroundEntry,
) -> Result<PlatformDiagram, TestbenchError> {
    let latitude_rad = spec.site.latitude_deg.to_radians();
    let mut pb = spec
        .platform
        .build_only(entry, latitude_rad, spec.only_sources())?;
    spec.instrument.def().add(&mut pb, latitude_rad)?;
    Ok(pb.build()?)
}

/// Offset of exported signal `name` in the stacked vector of `names` (sizes from `size`).
fn offset_of(names: &[&str], size: impl Fn(&str) -> Option<usize>, name: &str) -> Option<usize> {
    let mut off = 0;
    for n in names {
        if *n == name {
            return Some(off);
        }
        off += size(n).unwrap_or(0);
    }
    None
}

/// A source of the run's error: a ground channel or a disturbance.
#[derive(Clone, Debug)]
pub struct Source {
    /// Name: `ground/<channel>` or the disturbance's (`gyro/arw`, …).
    pub name: String,
    /// Whether it is a ground channel.
    pub ground: bool,
}

/// A [`NoiseProcess`] as a `spectra` PSD model in SI (its realised PSD at the run's step).
#[derive(Debug)]
struct ProcessPsd {
    process: Arc<dyn NoiseProcess>,
    step_s: f64,
    name: String,
}

impl Psd for ProcessPsd {
    fn name(&self) -> &str {
        &self.name
    }
    fn unit(&self) -> SignalUnit {
        let u = self.process.unit();
        SignalUnit::new(u, u, 1.0)
    }
    fn value(&self, f_hz: f64) -> f64 {
        self.process.psd(f_hz, self.step_s)
    }
}

/// The frequency-domain view of a spec's diagram: the spectrum of each [`Signal`] the diagram
/// exports, from each source, on a [`SpectralGrid`] — the full spectrum of the site's models,
/// and what a time-domain run sees (the synthesis's target spectrum, `ChannelSynth::target_psd`,
/// folded, through the ground block's Catmull–Rom interpolation, images included). The
/// disturbances are held over each step, so both their spectra are what the step-end samples
/// see: the held sequence's PSD through the diagram's ZOH map, on `[0, 1/(2h)]`
/// (`ErrorSpectrum::held_gains`). The target
/// stands for the synthesis's exact `realised_psd` (within 0.08 dB of it; on the reference site
/// at 100 Hz the two give indicated-error rms 0.04 % apart, a tenth of a day's standard error)
/// at a fraction of the cost.
#[derive(Clone, Debug)]
pub struct DesignPrediction {
    /// The grid.
    pub grid: SpectralGrid,
    /// The sources, ground channels first.
    pub sources: Vec<Source>,
    /// For each [`Signal`] (in [`Signal::ALL`] order) the diagram exports: per source, the full
    /// spectrum at the grid nodes (SI²/Hz).
    pub full: Vec<Option<Vec<Vec<f64>>>>,
    /// The same for the spectrum a run sees.
    pub seen: Vec<Option<Vec<Vec<f64>>>>,
    /// The ground stream's rate (Hz).
    pub ground_rate_hz: f64,
}

impl DesignPrediction {
    /// The spectrum a run sees of `signal`, summed over sources (SI²/Hz at the grid nodes).
    pub fn seen_total(&self, signal: Signal) -> Option<Vec<f64>> {
        self.seen[signal.index()].as_ref().map(|by| sum_sources(by))
    }

    /// The full spectrum of `signal` from the ground channels only (SI²/Hz at the nodes): what
    /// the note's tables describe.
    pub fn ground_full(&self, signal: Signal) -> Option<Vec<f64>> {
        self.full[signal.index()].as_ref().map(|by| {
            let ground: Vec<Vec<f64>> = by
                .iter()
                .zip(&self.sources)
                .filter(|(_, s)| s.ground)
                .map(|(v, _)| v.clone())
                .collect();
            sum_sources(&ground)
        })
    }
}

fn sum_sources(by: &[Vec<f64>]) -> Vec<f64> {
    let n = by.first().map_or(0, Vec::len);
    let mut t = vec![0.0; n];
    for v in by {
        for (a, b) in t.iter_mut().zip(v) {
            *a += b;
        }
    }
    t
}

/// The spec's diagram linearised as the prediction sees it: its linear model, the error spectrum
/// of every exported [`Signal`] from every source (the six ground channels in
/// `padsim_ground::Channel::ALL` order, then each disturbance), and where each source enters.
#[derive(Clone, Debug)]
pub struct LinearView {
    /// The diagram's linear model (all exported inputs and outputs).
    pub model: padsim_dynamics::LinearModel,
    /// The error spectrum of the exported signals (rows in [`LinearView::signals`] order, one
    /// column per source).
    pub spectrum: ErrorSpectrum,
    /// Per source, its input columns in [`LinearView::model`] (an angular ground channel also
    /// has a rate column: the transfer of the channel is `H_value + s·H_rate`).
    pub columns: Vec<ChannelInputs>,
    /// The sources, ground channels first.
    pub sources: Vec<Source>,
    /// The exported signals, each with its output row in [`LinearView::model`].
    pub signals: Vec<(Signal, usize)>,
    /// The disturbances' noise processes (sources after the ground channels, in order).
    pub processes: Vec<Arc<dyn NoiseProcess>>,
}

impl LinearView {
    /// The transfer `T(j2πf)` from source `source` (SI) to `signal` (SI), as the prediction
    /// weights it; `None` if the diagram does not export `signal`.
    pub fn transfer(&self, signal: Signal, source: usize, f_hz: f64) -> Option<Complex<f64>> {
        let o = self.signals.iter().position(|(s, _)| *s == signal)?;
        Some(self.spectrum.transfer(o, source, f_hz))
    }
}

/// Linearise the spec's diagram with its ground and disturbances as exported inputs
/// ([`LinearView`]), the site's models as the ground channels' spectra.
///
/// # Errors
/// Bad parameters; linearisation failures.
pub fn linear_view(spec: &RunSpec, site: &Site) -> Result<LinearView, TestbenchError> {
    let pd = build_diagram(spec, GroundEntry::Exported)?;
    let lm = linearize(&pd.diagram, &pd.operating_point())?;
    let diagram = &pd.diagram;
    let in_names = diagram.input_names();
    let out_names = diagram.output_names();
    let in_off = |n: &str| offset_of(&in_names, |x| diagram.input_size(x), n);
    let missing = |n: &str| bad(&format!("diagram input `{n}`"), "not exported".into());
    let acc = in_off(GROUND_ACCEL_INPUT).ok_or_else(|| missing(GROUND_ACCEL_INPUT))?;
    let att = in_off(GROUND_ATTITUDE_INPUT).ok_or_else(|| missing(GROUND_ATTITUDE_INPUT))?;
    let rate = in_off(GROUND_RATE_INPUT).ok_or_else(|| missing(GROUND_RATE_INPUT))?;
    let step_s = spec.run.step_s;
    let mut channels = Vec::new();
    let mut sources = Vec::new();
    for ch in Channel::ALL {
        let i = ch.index();
        let cs = site.channel(ch);
        let inputs = if i < 3 {
            ChannelInputs {
                value: acc + i,
                rate: None,
            }
        } else {
            ChannelInputs {
                value: att + i - 3,
                rate: Some(rate + i - 3),
            }
        };
        channels.push((
            inputs,
            ChannelPsd {
                psd: cs.psd.clone(),
                si_per_unit: cs.si_per_unit,
            },
        ));
        sources.push(Source {
            name: ch.stream_name(),
            ground: true,
        });
    }
    for d in &pd.disturbances {
        let col = in_off(&d.name).ok_or_else(|| missing(&d.name))?;
        channels.push((
            ChannelInputs {
                value: col,
                rate: None,
            },
            ChannelPsd::new(Arc::new(ProcessPsd {
                process: d.process.clone(),
                step_s,
                name: d.name.clone(),
            })),
        ));
        sources.push(Source {
            name: d.name.clone(),
            ground: false,
        });
    }
    let mut outputs = Vec::new();
    let mut signals = Vec::new();
    for s in Signal::ALL {
        let (name, el) = s.output();
        if let Some(off) = offset_of(&out_names, |x| diagram.output_size(x), name) {
            outputs.push((s.name().to_string(), off + el));
            signals.push((s, off + el));
        }
    }
    let columns = channels.iter().map(|(c, _)| *c).collect();
    let spectrum = ErrorSpectrum::new(&lm, channels, &outputs);
    Ok(LinearView {
        model: lm,
        spectrum,
        columns,
        sources,
        signals,
        processes: pd.disturbances.iter().map(|d| d.process.clone()).collect(),
    })
}

/// Linearise the spec's diagram (ground and disturbances as exported inputs) and evaluate the
/// spectrum of every exported [`Signal`] from every source, for the site's models and for the
/// synthesis `synth` (whose rate and target spectra define what a run sees), on a grid with
/// `breakpoints` added (the estimators' oscillations).
///
/// # Errors
/// Bad parameters; linearisation failures.
pub fn predict(
    spec: &RunSpec,
    site: &Site,
    synth: &GroundSynth,
    breakpoints: &[f64],
) -> Result<DesignPrediction, TestbenchError> {
    let LinearView {
        spectrum: es,
        sources,
        signals,
        processes,
        ..
    } = linear_view(spec, site)?;
    let present: Vec<Signal> = signals.iter().map(|(s, _)| *s).collect();
    let step_s = spec.run.step_s;
    let zoh = es.zoh(step_s);
    let nyquist_step = 0.5 / step_s;

    let fs = synth.rate_hz();
    let f_seen_max = (IMAGES as f64 + 0.5) * fs;
    let f_hi = f_seen_max.max(1e4).max(1e3 / step_s);
    let mut breaks: Vec<f64> = (-12..=6).map(|k| 10f64.powi(k)).collect();
    breaks.extend((1..=2 * IMAGES + 1).map(|m| 0.5 * fs * m as f64));
    // The held samples' sinc²(πfh) resolved up to 100/h.
    breaks.extend((1..=200).map(|k| 0.5 * k as f64 / step_s));
    breaks.extend_from_slice(breakpoints);
    let grid = SpectralGrid::new(1e-12, f_hi, &breaks);
    let n = grid.f_hz.len();
    let n_src = sources.len();
    let mut full = vec![vec![vec![0.0; n]; n_src]; present.len()];
    let mut seen = vec![vec![vec![0.0; n]; n_src]; present.len()];
    let seq: Vec<(f64, &padsim_ground::ChannelSynth)> = Channel::ALL
        .iter()
        .map(|&ch| (synth.si_per_unit(ch), synth.channel(ch)))
        .collect();
    for (i, &f) in grid.f_hz.iter().enumerate() {
        let g = es.gains(f);
        // Disturbances are held over each step: what the step-end samples see of them is the
        // held sequence through the ZOH map, on the base band (ErrorSpectrum::held_gains).
        let gd =
            (!processes.is_empty() && f <= nyquist_step).then(|| es.held_gains(&zoh, f, step_s));
        let fb = fold_frequency(f, fs);
        let k2 = if f <= f_seen_max {
            catmull_rom_spectrum(f / fs).powi(2)
        } else {
            0.0
        };
        for o in 0..present.len() {
            for (src, (si, cs)) in seq.iter().enumerate() {
                let gain = g[(o, src)];
                if gain == 0.0 {
                    continue;
                }
                full[o][src][i] = gain * es.channel_psd(src, f);
                if k2 > 0.0 {
                    seen[o][src][i] = k2 * gain * cs.target_psd(fb) * si * si;
                }
            }
            if let Some(gd) = &gd {
                for (k, p) in processes.iter().enumerate() {
                    let src = seq.len() + k;
                    let gain = gd[(o, src)];
                    if gain == 0.0 || p.is_zero() {
                        continue;
                    }
                    let v = gain * p.sequence_psd(f, step_s);
                    full[o][src][i] = v;
                    seen[o][src][i] = v;
                }
            }
        }
    }
    let mut full_by = vec![None; Signal::ALL.len()];
    let mut seen_by = vec![None; Signal::ALL.len()];
    for ((s, f), v) in present.iter().zip(full).zip(seen) {
        full_by[s.index()] = Some(f);
        seen_by[s.index()] = Some(v);
    }
    Ok(DesignPrediction {
        grid,
        sources,
        full: full_by,
        seen: seen_by,
        ground_rate_hz: fs,
    })
}

/// The frequency response of `spec`'s diagram (platform + instrument, linearised with its
/// ground and disturbances as exported inputs) from ground channel `channel` (SI: m/s² or rad)
/// to `signal` (SI), at each of `f_hz`: `T(j2πf) = H_value + j2πf·H_rate` for an angular
/// channel, whose rate input carries the derivative of the same signal (as in the prediction).
///
/// # Errors
/// Bad parameters; linearisation failures; a signal the diagram does not export; a negative
/// or non-finite frequency.
pub fn ground_response(
    spec: &RunSpec,
    signal: Signal,
    channel: Channel,
    f_hz: &[f64],
) -> Result<Vec<Complex<f64>>, TestbenchError> {
    let pd = build_diagram(spec, GroundEntry::Exported)?;
    let lm = linearize(&pd.diagram, &pd.operating_point())?;
    let diagram = &pd.diagram;
    let in_names = diagram.input_names();
    let out_names = diagram.output_names();
    let in_off = |n: &str| {
        offset_of(&in_names, |x| diagram.input_size(x), n)
            .ok_or_else(|| bad(&format!("diagram input `{n}`"), "not exported".into()))
    };
    let (out_name, el) = signal.output();
    let row = offset_of(&out_names, |x| diagram.output_size(x), out_name).ok_or_else(|| {
        bad(
            &format!("signal `{}`", signal.name()),
            format!("the diagram exports no `{out_name}`"),
        )
    })? + el;
    let i = channel.index();
    let (value, rate) = if i < 3 {
        (in_off(GROUND_ACCEL_INPUT)? + i, None)
    } else {
        (
            in_off(GROUND_ATTITUDE_INPUT)? + i - 3,
            Some(in_off(GROUND_RATE_INPUT)? + i - 3),
        )
    };
    f_hz.iter()
        .map(|&f| {
            let mut t = frequency_response(&lm, value, row, f)?;
            if let Some(r) = rate {
                t += Complex::new(0.0, 2.0 * std::f64::consts::PI * f)
                    * frequency_response(&lm, r, row, f)?;
            }
            Ok(t)
        })
        .collect()
}

/// The Table I band table of a weighted full spectrum `psd` (reported unit²/Hz at the nodes).
pub fn band_table(grid: &SpectralGrid, signal: &str, unit: &str, psd: &[f64]) -> BandTable {
    let mut rows = Vec::new();
    let mut total = 0.0;
    for w in TABLE_I_BAND_EDGES_HZ.windows(2) {
        let ms = grid.integrate(psd, w[0], w[1]); // from 0: every panel of the first band
        total += ms;
        rows.push(BandRow {
            f_lo_hz: w[0],
            f_hi_hz: w[1],
            rms: ms.sqrt(),
        });
    }
    BandTable {
        signal: signal.to_string(),
        unit: unit.to_string(),
        rows,
        total_rms: total.sqrt(),
    }
}

/// The ground's full spectrum of estimator `e`'s signal through its weight, in the reported
/// unit²/Hz at the grid nodes (`None` where the estimator has no weight or the diagram does not
/// export its signal): what [`RunReport::bands`] and the `ground_full_spectrum` predictions
/// integrate.
fn ground_full_weighted(pred: &DesignPrediction, e: &dyn Estimator) -> Option<Vec<f64>> {
    let full = pred.ground_full(e.signal())?;
    e.weight(0.0)?;
    let si = e.unit().1;
    Some(
        pred.grid
            .f_hz
            .iter()
            .zip(&full)
            .map(|(&f, &v)| v * e.weight(f).unwrap_or(0.0) / (si * si))
            .collect(),
    )
}

/// One metric's ground share over the site models' whole spectrum, weighted by its estimator
/// (the reported unit²/Hz at the nodes of the prediction's grid): [`ground_full_spectra`].
#[derive(Clone, Debug)]
pub struct FullSpectrum {
    /// Metric name (as in a run report).
    pub metric: String,
    /// Reported unit.
    pub unit: String,
    /// The prediction's grid.
    pub grid: SpectralGrid,
    /// The weighted spectrum at the grid's nodes (unit²/Hz).
    pub weighted: Vec<f64>,
}

impl FullSpectrum {
    /// `∫_{f1}^{f2}` of the weighted spectrum (unit²): the metric's mean square from that band,
    /// `f1`, `f2` breakpoints of the grid (the Table I band edges, the ground stream's and the
    /// step's Nyquist frequencies are).
    pub fn mean_square(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        self.grid.integrate(&self.weighted, f1_hz, f2_hz)
    }
    /// The metric over the whole grid (the `ground_full_spectrum` prediction of a run).
    pub fn total_rms(&self) -> f64 {
        self.grid.integrate_all(&self.weighted).max(0.0).sqrt()
    }
    /// The Table I band table (as [`RunReport::bands`]).
    pub fn bands(&self) -> BandTable {
        band_table(&self.grid, &self.metric, &self.unit, &self.weighted)
    }
}

/// Every metric's ground share over the site models' whole spectrum ([`FullSpectrum`]), from the
/// frequency domain alone (no time-domain run): the same values as a run's
/// `…/ground_full_spectrum` predictions and band tables.
///
/// # Errors
/// As [`check_before_run`] and the prediction.
pub fn ground_full_spectra(spec: &RunSpec) -> Result<Vec<FullSpectrum>, TestbenchError> {
    let spec = &spec.with_platform(spec.platform.clone());
    check_before_run(spec)?;
    let Prepared {
        estimators, pred, ..
    } = prepare(spec)?;
    Ok(estimators
        .iter()
        .filter_map(|e| {
            ground_full_weighted(&pred, e.as_ref()).map(|weighted| FullSpectrum {
                metric: e.name(),
                unit: e.unit().0,
                grid: pred.grid.clone(),
                weighted,
            })
        })
        .collect())
}

/// The Table I band tables of `spec`'s platform's metrics from the frequency domain alone: the
/// [`RunReport::bands`] a run of it reports, without the time-domain run.
///
/// # Errors
/// As [`ground_full_spectra`].
pub fn predicted_bands(spec: &RunSpec) -> Result<Vec<BandTable>, TestbenchError> {
    Ok(ground_full_spectra(spec)?
        .iter()
        .map(FullSpectrum::bands)
        .collect())
}

/// Whether the spec's diagram is linear in the sense the prediction needs: the design's and the
/// instrument's blocks linear in their inputs (the gyro's small-angle kinematics are captured to
/// first order). Every noise source is a disturbance the analysis sees, so noise is no obstacle.
pub fn is_linear(spec: &RunSpec) -> bool {
    spec.platform.is_linear() && spec.instrument.def().is_linear()
}

/// `|ln R(z) − z| / |z|`: the relative error of a mode's discrete pole when the integrator's
/// amplification over one step is `R(z)`, `z = λh`.
fn pole_error(method: Integrator, z: Complex<f64>) -> f64 {
    let one = Complex::new(1.0, 0.0);
    let r = match method {
        Integrator::Euler => one + z,
        _ => padsim_dynamics::analysis::rk4_stability_function(z),
    };
    if r.norm() == 0.0 || !r.norm().is_finite() {
        return f64::INFINITY;
    }
    (r.ln() - z).norm() / z.norm()
}

/// The checks a run needs beyond [`RunSpec::validate`], on the diagram itself: the step must be
/// stable for every mode and accurate for the fastest (`run.max_pole_error`, with the largest
/// accurate step in the message), the warm-up must last [`WARMUP_TIME_CONSTANTS`] time
/// constants of the diagram's slowest mode, and every procedure must suit the step.
///
/// # Errors
/// The first failed check, naming its key.
pub fn check_before_run(spec: &RunSpec) -> Result<(), TestbenchError> {
    spec.validate()?;
    for r in spec.runs() {
        check_one(&r)?;
    }
    crate::runlog::check_log_channels(spec)?;
    Ok(())
}

fn check_one(spec: &RunSpec) -> Result<(), TestbenchError> {
    let s = &spec.run;
    let method = s.integrator.integrator();
    let pd = build_diagram(spec, GroundEntry::Exported)?;
    if !s.sources.is_empty() {
        let known: Vec<String> = Channel::ALL
            .iter()
            .map(|c| c.stream_name())
            .chain(pd.disturbances.iter().map(|d| d.name.clone()))
            .collect();
        for (i, name) in s.sources.iter().enumerate() {
            if !known.contains(name) {
                return Err(bad(
                    &format!("run.sources[{i}]"),
                    format!(
                        "`{name}` is not a source of design `{}` (its sources: {})",
                        spec.platform.name(),
                        known.join(", ")
                    ),
                ));
            }
        }
    }
    let lm = linearize(&pd.diagram, &pd.operating_point())?;
    let modes = poles(&lm)?;
    let h = s.step_s;
    let worst = |h: f64| {
        modes
            .iter()
            .filter(|l| l.norm() > 1e-12)
            .map(|&l| (pole_error(method, l * h), l))
            .fold((0.0f64, Complex::new(0.0, 0.0)), |a, b| {
                if b.0 > a.0 || b.0.is_nan() { b } else { a }
            })
    };
    let (err, lambda) = worst(h);
    if err > s.max_pole_error || err.is_nan() {
        // The largest accurate step, by bisection (the error grows with h).
        let (mut lo, mut hi) = (0.0, h);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if worst(mid).0 <= s.max_pole_error {
                lo = mid
            } else {
                hi = mid
            }
        }
        let f_hz = lambda.norm() / (2.0 * std::f64::consts::PI);
        let zeta = -lambda.re / lambda.norm();
        return Err(bad(
            "run.step_s",
            format!(
                "{h} s is too coarse for design `{}`: its fastest mode ({f_hz:.3} Hz, damping {zeta:.2}) \
                 gets a pole error of {:.2} % with {} (run.max_pole_error allows {:.2} %); the \
                 largest accurate step is {lo:.3e} s",
                spec.platform.name(),
                100.0 * err,
                method.name(),
                100.0 * s.max_pole_error
            ),
        ));
    }
    if let Some(slowest) = slowest_mode(&modes) {
        let tau_s = -1.0 / slowest.re;
        let need_s = WARMUP_TIME_CONSTANTS * tau_s;
        // The eigenvalues' rounding depends on the diagram's other blocks (a procedure's
        // exported signals): what `required_warmup_s` gave passes.
        if s.warmup_s < need_s * (1.0 - 1e-9) {
            return Err(bad(
                "run.warmup_s",
                format!(
                    "{} s is shorter than {WARMUP_TIME_CONSTANTS} time constants of the slowest \
                     mode of design `{}` with its instrument ({:.4e} Hz, damping {:.2}, time \
                     constant {tau_s:.4} s): the statistics would measure the start-up \
                     transient; set at least {need_s:.0} s",
                    s.warmup_s,
                    spec.platform.name(),
                    slowest.norm() / (2.0 * std::f64::consts::PI),
                    -slowest.re / slowest.norm(),
                ),
            ));
        }
    }
    Ok(())
}

/// Time constants of the diagram's slowest mode a run's warm-up must last
/// ([`check_before_run`]).
pub const WARMUP_TIME_CONSTANTS: f64 = 5.0;

/// The slowest decaying mode (smallest `−Re λ > 0`; modes at the origin, `|λ| ≤ 1e-12`, are
/// not transients). The run starts at rest, not in the stationary state: the warm-up must
/// outlast this mode of the diagram (design, sensors and instrument), or the statistics
/// measure the start-up transient (a mode decays by e⁻⁵ in five time constants, its share of a
/// mean square by e⁻¹⁰).
fn slowest_mode(modes: &[Complex<f64>]) -> Option<Complex<f64>> {
    modes
        .iter()
        .copied()
        .filter(|l| l.norm() > 1e-12 && l.re < 0.0)
        .min_by(|a, b| (-a.re).total_cmp(&-b.re))
}

/// The shortest warm-up [`check_before_run`] accepts for `spec` (s): [`WARMUP_TIME_CONSTANTS`]
/// time constants of the slowest mode of each run's diagram (the spec's platform and its
/// `[[compare]]` designs, with the instrument), and every procedure's settling time.
///
/// # Errors
/// Bad parameters, a diagram that cannot be built or linearised.
pub fn required_warmup_s(spec: &RunSpec) -> Result<f64, TestbenchError> {
    let mut need = spec
        .procedure
        .iter()
        .map(|p| p.def().settling_time_s())
        .fold(0.0, f64::max);
    for r in spec.runs() {
        let pd = build_diagram(&r, GroundEntry::Exported)?;
        let lm = linearize(&pd.diagram, &pd.operating_point())?;
        if let Some(l) = slowest_mode(&poles(&lm)?) {
            need = need.max(-WARMUP_TIME_CONSTANTS / l.re);
        }
    }
    Ok(need)
}

/// Run `spec`'s platform (its `[[compare]]` designs are other runs: [`RunSpec::runs`]): the
/// time-domain simulation of design + instrument on the site's synthesised ground, reduced by
/// every procedure, beside the frequency-domain prediction of the same diagram. Deterministic:
/// the same spec gives bit-identical metrics.
///
/// Each metric carries `simulated`, `std_error` and `predicted` (the same estimator's expected
/// value on the same run, wherever the diagram is linear, [`is_linear`]; `std_error` then comes
/// from the predicted spectrum, otherwise from batch means of the run itself). Predictions:
/// each metric's full-spectrum value over the site's ground models (an infinitely long run on a
/// continuous ground), what a run of this length cannot show, and what lies above the ground
/// stream's Nyquist frequency. Bands: the Table I bands of each metric's full ground spectrum.
///
/// # Errors
/// Bad parameters (naming the key), an unknown site, an unstable or inaccurate step, a
/// non-finite state.
pub fn run(spec: &RunSpec) -> Result<RunReport, TestbenchError> {
    run_with_progress(spec, &|_, _| {})
}

/// Steps between two calls of a [`run_with_progress`] callback.
pub const PROGRESS_INTERVAL_STEPS: u64 = 1 << 16;

/// What a run and its prediction share: the site, its synthesis, the run's sampling, one
/// estimator per metric and the frequency-domain prediction (for the spec's platform).
pub struct Prepared {
    /// The site (overrides and `run.sources` applied).
    pub site: Site,
    /// Its synthesis at the run's ground rate and seed.
    pub synth: GroundSynth,
    /// The run's sampling.
    pub geometry: RunGeometry,
    /// One estimator per metric of every procedure, in order.
    pub estimators: Vec<Box<dyn Estimator>>,
    /// The prediction of the same diagram, on a grid resolving the estimators' weights.
    pub pred: DesignPrediction,
}

/// Set up `spec`'s platform for a run or an analysis (no check: see [`check_before_run`]).
///
/// # Errors
/// Bad parameters, an unknown site, linearisation failures.
pub fn prepare(spec: &RunSpec) -> Result<Prepared, TestbenchError> {
    let site = spec.site()?;
    let s = &spec.run;
    let synth = GroundSynth::new(&site, s.ground_rate_hz, s.seed)?;
    let geometry = crate::runlog::geometry_of(spec);
    let estimators: Vec<Box<dyn Estimator>> = spec
        .procedure
        .iter()
        .flat_map(|p| p.def().estimators(&geometry, &spec.instrument))
        .collect();
    let breakpoints: Vec<f64> = estimators.iter().flat_map(|e| e.breakpoints_hz()).collect();
    let pred = predict(spec, &site, &synth, &breakpoints)?;
    Ok(Prepared {
        site,
        synth,
        geometry,
        estimators,
        pred,
    })
}

/// Feeds every estimator its signal's sample after each step.
struct EstimatorObserver {
    /// Per estimator: (exported output index, element).
    taps: Vec<(usize, usize)>,
    estimators: Vec<Box<dyn Estimator>>,
}

impl Observer for EstimatorObserver {
    #[inline]
    fn observe(&mut self, _t_s: f64, _step: u64, outputs: &SignalView) {
        for ((idx, el), e) in self.taps.iter().zip(self.estimators.iter_mut()) {
            e.observe(outputs.output(*idx)[*el]);
        }
    }
}

/// Sees chosen [`Signal`]s of a run after every measured step (the warm-up's steps are not
/// shown), read-only: a hook for recorders beside the procedures' estimators (a PSD estimate of
/// δ for a plot, say), given to [`run_observed`].
pub trait SignalObserver {
    /// The signals wanted, in the order [`SignalObserver::observe`] receives them; each must be
    /// exported by the run's diagram ([`Signal::IndicatedError`] and [`Signal::DeltaX`]/
    /// [`Signal::DeltaY`] always are).
    fn signals(&self) -> Vec<Signal>;
    /// The values (SI) of the signals at time `t_s`, the end of a measured step.
    fn observe(&mut self, t_s: f64, values: &[f64]);
}

/// No extra signals.
struct NoSignals;

impl SignalObserver for NoSignals {
    fn signals(&self) -> Vec<Signal> {
        Vec::new()
    }
    fn observe(&mut self, _t_s: f64, _values: &[f64]) {}
}

/// [`EstimatorObserver`] plus a [`SignalObserver`] fed after the warm-up.
struct TappedObserver<'a> {
    inner: EstimatorObserver,
    extra: &'a mut dyn SignalObserver,
    /// (exported output index, element) of each of `extra`'s signals.
    taps: Vec<(usize, usize)>,
    values: Vec<f64>,
    warmup_steps: u64,
}

impl Observer for TappedObserver<'_> {
    #[inline]
    fn observe(&mut self, t_s: f64, step: u64, outputs: &SignalView) {
        self.inner.observe(t_s, step, outputs);
        if step > self.warmup_steps {
            for (v, (idx, el)) in self.values.iter_mut().zip(&self.taps) {
                *v = outputs.output(*idx)[*el];
            }
            self.extra.observe(t_s, &self.values);
        }
    }
}

/// The steps of a run in chunks of [`PROGRESS_INTERVAL_STEPS`], `progress` called after each;
/// `stop` is looked at between chunks.
fn drive(
    sim: &mut padsim_dynamics::Simulator,
    n_total: u64,
    obs: &mut impl Observer,
    progress: &(dyn Fn(u64, u64) + Sync),
    stop: Option<&AtomicBool>,
) -> Result<(), TestbenchError> {
    let mut done = 0u64;
    while done < n_total {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(TestbenchError::Interrupted {
                step: done,
                t_s: sim.time_s(),
            });
        }
        let chunk = PROGRESS_INTERVAL_STEPS.min(n_total - done);
        sim.run_steps(chunk, obs)?;
        done += chunk;
        progress(done, n_total);
    }
    Ok(())
}

/// [`run`], calling `progress(steps_done, steps_total)` every [`PROGRESS_INTERVAL_STEPS`] steps
/// and at the end (for progress bars). The callback only observes: the report is bit-identical
/// to [`run`]'s, since running the steps in chunks is the same as running them at once.
///
/// # Errors
/// As [`run`].
pub fn run_with_progress(
    spec: &RunSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<RunReport, TestbenchError> {
    run_observed(spec, progress, &mut NoSignals)
}

/// [`run_with_progress`], also feeding `extra` the signals it asks for after every measured
/// step. `extra` only observes: the report is bit-identical to [`run`]'s.
///
/// # Errors
/// As [`run`]; a signal of `extra` that the diagram does not export.
pub fn run_observed(
    spec: &RunSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
    extra: &mut dyn SignalObserver,
) -> Result<RunReport, TestbenchError> {
    run_inner(spec, progress, extra, None, None)
}

/// [`run_with_progress`] that ends with [`TestbenchError::Interrupted`] once `stop` is set
/// (looked at every [`PROGRESS_INTERVAL_STEPS`] steps): a run a signal handler can stop.
///
/// # Errors
/// As [`run`]; [`TestbenchError::Interrupted`].
pub fn run_stoppable(
    spec: &RunSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
    stop: &AtomicBool,
) -> Result<RunReport, TestbenchError> {
    run_inner(spec, progress, &mut NoSignals, None, Some(stop))
}

/// [`run_with_progress`] with a run log: the diagram built with every port the log reads
/// exported ([`crate::log_diagram`]), `log` told the layout ([`RunLog::begin`]), then fed
/// each channel at its due steps — warm-up included — and the events (the start, the warm-up's
/// end, a design without prediction). The log only observes: the report is bit-identical to
/// [`run`]'s. `stop` (a signal handler's flag, or the log's own on a write failure) is looked at
/// every [`PROGRESS_INTERVAL_STEPS`] steps: once set, the run ends with
/// [`TestbenchError::Interrupted`].
///
/// # Errors
/// As [`run`]; [`TestbenchError::Interrupted`].
pub fn run_logged(
    spec: &RunSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
    log: &mut dyn RunLog,
    stop: &AtomicBool,
) -> Result<RunReport, TestbenchError> {
    run_inner(spec, progress, &mut NoSignals, Some(log), Some(stop))
}

/// [`EstimatorObserver`] plus a run log.
struct LoggedObserver<'a> {
    inner: EstimatorObserver,
    taps: LogTaps,
    log: &'a mut dyn RunLog,
    warmup_steps: u64,
}

impl Observer for LoggedObserver<'_> {
    #[inline]
    fn observe(&mut self, t_s: f64, step: u64, outputs: &SignalView) {
        self.inner.observe(t_s, step, outputs);
        self.taps
            .observe(step, outputs, &self.inner.estimators, &mut *self.log);
        if step == self.warmup_steps {
            self.log.event(
                step,
                EventLevel::Info,
                &format!("warm-up ended at {t_s} s: the statistics start"),
            );
        }
    }
}

fn run_inner(
    spec: &RunSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
    extra: &mut dyn SignalObserver,
    log: Option<&mut dyn RunLog>,
    stop: Option<&AtomicBool>,
) -> Result<RunReport, TestbenchError> {
    let spec = &spec.with_platform(spec.platform.clone());
    check_before_run(spec)?;
    let Prepared {
        site,
        synth,
        geometry,
        estimators,
        pred,
    } = prepare(spec)?;
    let s = &spec.run;
    let (platform, layout) = match log {
        Some(_) => {
            let (pd, layout) = crate::runlog::log_diagram(spec)?;
            (pd, Some(layout))
        }
        None => (build_diagram(spec, GroundEntry::Stream)?, None),
    };
    let diagram = &platform.diagram;
    let n_total = geometry.warmup_steps + geometry.measured_steps;
    let n_warm = geometry.warmup_steps;
    let mut taps = Vec::with_capacity(estimators.len());
    for e in &estimators {
        let (name, el) = e.signal().output();
        let idx = diagram.output_index(name).ok_or_else(|| {
            bad(
                &format!("metric `{}`", e.name()),
                format!("the diagram exports no `{name}` (the instrument does not provide it)"),
            )
        })?;
        taps.push((idx, el));
    }
    let opts = SimOptions {
        step_s: s.step_s,
        method: s.integrator.integrator(),
        seed: s.seed,
        t0_s: 0.0,
    };
    let mut sim = platform.simulator(opts)?;
    sim.attach_stream(GROUND_BLOCK, Box::new(GroundStream::from_synth(synth)))?;
    let mut extra_taps = Vec::new();
    for sg in extra.signals() {
        let (name, el) = sg.output();
        let idx = diagram.output_index(name).ok_or_else(|| {
            bad(
                &format!("observed signal `{}`", sg.name()),
                format!("the diagram exports no `{name}`"),
            )
        })?;
        extra_taps.push((idx, el));
    }
    let mut obs = EstimatorObserver { taps, estimators };
    if let (Some(log), Some(layout)) = (log, layout.as_ref()) {
        log.begin(layout);
        log.event(
            0,
            EventLevel::Info,
            &format!(
                "run started: design `{}` with instrument `{}` on site `{}`, seed {}, {} s at step {} s \
                 ({} s of warm-up)",
                spec.platform.name(),
                spec.instrument.name(),
                site.name(),
                s.seed,
                n_total as f64 * s.step_s,
                s.step_s,
                n_warm as f64 * s.step_s
            ),
        );
        if !spec.platform.is_linear() || !is_linear(spec) {
            log.event(
                0,
                EventLevel::Warning,
                "the diagram is not linear: metrics that need a linear diagram have no prediction",
            );
        }
        let mut logged = LoggedObserver {
            inner: obs,
            taps: LogTaps::new(layout),
            log,
            warmup_steps: n_warm,
        };
        drive(&mut sim, n_total, &mut logged, progress, stop)?;
        obs = logged.inner;
    } else if extra_taps.is_empty() {
        drive(&mut sim, n_total, &mut obs, progress, stop)?;
    } else {
        let mut tapped = TappedObserver {
            inner: obs,
            extra,
            values: vec![0.0; extra_taps.len()],
            taps: extra_taps,
            warmup_steps: n_warm,
        };
        drive(&mut sim, n_total, &mut tapped, progress, stop)?;
        obs = tapped.inner;
    }
    let measured_s = geometry.measured_s();

    let linear = is_linear(spec);
    let nyquist = 0.5 * s.ground_rate_hz;
    let f_top = pred.grid.upper_hz();
    let grid = &pred.grid;
    let spectra = RunSpectra {
        grid,
        seen: Signal::ALL.iter().map(|&sg| pred.seen_total(sg)).collect(),
    };
    let mut metrics = Vec::new();
    let mut predictions = Vec::new();
    let mut bands = Vec::new();
    for e in &obs.estimators {
        let (unit, si) = e.unit();
        let (sim_v, sim_se) = e.simulated();
        let predicted = if spec.platform.is_linear() && (linear || !e.needs_linear()) {
            e.predict(&spectra)
        } else {
            None
        };
        let (predicted, std_error) = match predicted {
            Some((p, se)) => (
                Some(p / si),
                if se.is_finite() { se / si } else { sim_se / si },
            ),
            None => (None, sim_se / si),
        };
        let name = e.name();
        metrics.push(Metric {
            name: name.clone(),
            unit: unit.clone(),
            simulated: sim_v / si,
            std_error,
            predicted,
        });
        if let Some(weighted) = ground_full_weighted(&pred, e.as_ref()) {
            predictions.push(Prediction {
                name: format!("{name}/ground_full_spectrum"),
                unit: unit.clone(),
                value: grid.integrate_all(&weighted).sqrt(),
                description: format!(
                    "the ground's share over the site models' whole spectrum (0 to {f_top:.3e} Hz), \
                     as an infinitely long run on a continuous ground would show"
                ),
            });
            let slower: Vec<f64> = grid
                .f_hz
                .iter()
                .zip(&weighted)
                .map(|(&f, &v)| v * sinc2(std::f64::consts::PI * f * measured_s))
                .collect();
            predictions.push(Prediction {
                name: format!("{name}/slower_than_run"),
                unit: unit.clone(),
                value: grid.integrate_all(&slower).sqrt(),
                description: format!(
                    "the ground's share a {measured_s} s run cannot show (∫S·w·sinc²(πfT)df: it moves the run mean)"
                ),
            });
            predictions.push(Prediction {
                name: format!("{name}/above_nyquist"),
                unit: unit.clone(),
                value: grid.integrate(&weighted, nyquist, f_top).max(0.0).sqrt(),
                description: format!(
                    "the ground's share above the ground stream's Nyquist frequency {nyquist} Hz"
                ),
            });
            bands.push(band_table(grid, &name, &unit, &weighted));
        }
    }
    let spec_json = serde_json::to_value(spec).map_err(|e| TestbenchError::InvalidParameter {
        param: "spec".into(),
        reason: format!("cannot be serialised: {e}"),
    })?;
    Ok(RunReport {
        metrics,
        predictions,
        bands,
        metadata: RunMetadata {
            padsim_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: crate::report::git_revision().map(str::to_string),
            design: spec.platform.name().to_string(),
            site: site.name().to_string(),
            seed: s.seed,
            duration_s: n_total as f64 * s.step_s,
            warmup_s: n_warm as f64 * s.step_s,
            measured_s,
            step_s: s.step_s,
            ground_rate_hz: s.ground_rate_hz,
            integrator: s.integrator.integrator().name().to_string(),
            steps: n_total,
            samples: geometry.measured_steps,
            linear,
            sources: pred.sources.iter().map(|x| x.name.clone()).collect(),
            spec: spec_json,
        },
    })
}
