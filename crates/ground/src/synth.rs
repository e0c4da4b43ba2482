//! One channel of ground motion: a multirate pyramid of FIR-shaped white noise.
//!
//! See the crate documentation for the method; this module holds [`ChannelSynth`] and
//! [`SynthOptions`].

use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

use padsim_random::{ChaCha8Rng, StreamSeed};
use padsim_spectra::Psd;
use rand::RngExt;
use rand_distr::StandardNormal;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

use crate::GroundError;

/// Rate ratio between successive levels of the pyramid.
pub const DECIMATION: usize = 4;
/// Order `m` of the B-spline interpolator between levels (`m` boxes of length [`DECIMATION`]):
/// its response is `[sin(πf/r) / (D·sin(πf/(D·r)))]^m`, with zeros of order `m` at every multiple
/// of the slower level's rate `r`.
pub const INTERP_ORDER: usize = 6;
/// Taps of the interpolation kernel, `m·(D − 1) + 1`.
const INTERP_LEN: usize = INTERP_ORDER * (DECIMATION - 1) + 1;
/// Taps of each polyphase branch of the interpolator, `⌈INTERP_LEN / D⌉`.
const TAPS_PER_PHASE: usize = INTERP_LEN.div_ceil(DECIMATION);
/// Kaiser window parameter of the shaping FIRs (sidelobes near −100 dB).
pub const KAISER_BETA: f64 = 10.0;
/// The frequency-sampling design evaluates the target on `DESIGN_OVERSAMPLE × fir_taps` points.
const DESIGN_OVERSAMPLE: usize = 8;
/// The deepest level (which carries the roll-off below `f_min_hz`) uses this many times
/// `fir_taps`; it runs so slowly that the longer filter costs nothing measurable.
const DEEPEST_TAPS_FACTOR: usize = 4;
/// Most levels a pyramid may have (a rate ratio of 8·4^40 ≈ 1e25 to `f_min_hz`).
const MAX_LEVELS: usize = 40;
/// Overlap-save FFT length as a multiple of the FIR design length.
const FFT_FACTOR: usize = 4;

/// Options of a [`ChannelSynth`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthOptions {
    /// Lowest frequency at which the target PSD is synthesised in full (Hz). Below it the
    /// synthesis rolls off smoothly over one octave, to zero at `f_min_hz / 2`; what is left out
    /// is reported by [`ChannelSynth::mean_square_below_f_min`]. Default `1e-6` Hz.
    pub f_min_hz: f64,
    /// Design length of each level's shaping FIR (a power of two, 64 ..= 65536); each level's
    /// filter has `fir_taps + 1` taps (the deepest level `4·fir_taps + 1`). Longer filters
    /// resolve the crossovers better. Default 1024.
    pub fir_taps: usize,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            f_min_hz: 1e-6,
            fir_taps: 1024,
        }
    }
}

/// The fixed part of one level: its rate, shaping FIR and the overlap-save plans.
struct LevelDesign {
    rate_hz: f64,
    /// The shaping FIR (kept for [`SynthDesign::realised_psd`]).
    taps: Vec<f64>,
    /// FFT of the zero-padded FIR, scaled by 1/FFT length.
    filter_spec: Vec<Complex<f64>>,
    fwd: Arc<dyn RealToComplex<f64>>,
    inv: Arc<dyn ComplexToReal<f64>>,
}

impl LevelDesign {
    /// FIR length − 1: the history the overlap-save keeps.
    fn hist_len(&self) -> usize {
        self.taps.len() - 1
    }
    /// Output samples per overlap-save block.
    fn block_len(&self) -> usize {
        self.fwd.len() - self.hist_len()
    }
}

/// The running state of one level: white noise at the level's rate, shaped by its FIR
/// (overlap-save), plus the interpolated output of the next, slower level.
struct Level {
    rng: ChaCha8Rng,
    /// `[history | new noise]`, FFT length.
    noise: Vec<f64>,
    work_in: Vec<f64>,
    work_spec: Vec<Complex<f64>>,
    work_out: Vec<f64>,
    scratch: Vec<Complex<f64>>,
    /// The current block of this level's output `y`.
    out: Vec<f64>,
    /// Read position in `out` (`out.len()` = exhausted).
    pos: usize,
    /// `[TAPS_PER_PHASE − 1 samples of history | out.len()/D new samples]` of the slower level.
    child: Vec<f64>,
}

impl Level {
    fn new(d: &LevelDesign, stream: StreamSeed) -> Level {
        let fft_len = d.fwd.len();
        let block = d.block_len();
        let mut rng = stream.rng();
        let mut noise = vec![0.0; fft_len];
        // The history the first block sees (moved to the front by the first `produce`).
        for x in noise[block..].iter_mut() {
            *x = rng.sample(StandardNormal);
        }
        let scratch_len = d.fwd.get_scratch_len().max(d.inv.get_scratch_len());
        Level {
            rng,
            noise,
            work_in: d.fwd.make_input_vec(),
            work_spec: d.fwd.make_output_vec(),
            work_out: d.inv.make_output_vec(),
            scratch: vec![Complex::new(0.0, 0.0); scratch_len],
            out: vec![0.0; block],
            pos: block,
            child: vec![0.0; TAPS_PER_PHASE - 1 + block / DECIMATION],
        }
    }

    /// Produces the next block of this level's output; `slower` are the levels below it.
    fn produce(
        &mut self,
        d: &LevelDesign,
        slower_d: &[LevelDesign],
        slower: &mut [Level],
        poly: &[[f64; TAPS_PER_PHASE]; DECIMATION],
    ) {
        let b = self.out.len();
        let hist_len = d.hist_len();
        // Overlap-save: keep the last `hist_len` noise samples, append `b` new ones.
        self.noise.copy_within(b.., 0);
        for x in self.noise[hist_len..].iter_mut() {
            *x = self.rng.sample(StandardNormal);
        }
        self.work_in.copy_from_slice(&self.noise);
        let r1 =
            d.fwd
                .process_with_scratch(&mut self.work_in, &mut self.work_spec, &mut self.scratch);
        debug_assert!(r1.is_ok());
        for (s, h) in self.work_spec.iter_mut().zip(d.filter_spec.iter()) {
            *s *= *h;
        }
        let r2 =
            d.inv
                .process_with_scratch(&mut self.work_spec, &mut self.work_out, &mut self.scratch);
        debug_assert!(r2.is_ok());
        self.out.copy_from_slice(&self.work_out[hist_len..]);

        if !slower.is_empty() {
            let nq = b / DECIMATION;
            self.child.copy_within(nq.., 0);
            pull(
                slower_d,
                slower,
                &mut self.child[TAPS_PER_PHASE - 1..],
                poly,
            );
            for (q, frame) in self.out.chunks_exact_mut(DECIMATION).enumerate() {
                let x = &self.child[q..q + TAPS_PER_PHASE];
                for (y, g) in frame.iter_mut().zip(poly.iter()) {
                    let mut acc = 0.0;
                    for t in 0..TAPS_PER_PHASE {
                        acc += x[TAPS_PER_PHASE - 1 - t] * g[t];
                    }
                    *y += acc;
                }
            }
        }
        self.pos = 0;
    }
}

/// Writes the next `out.len()` samples of `levels[0]`'s output (levels[1..] are the slower ones).
fn pull(
    designs: &[LevelDesign],
    levels: &mut [Level],
    out: &mut [f64],
    poly: &[[f64; TAPS_PER_PHASE]; DECIMATION],
) {
    let (Some((me, slower)), Some((d, slower_d))) =
        (levels.split_first_mut(), designs.split_first())
    else {
        return;
    };
    let mut done = 0;
    while done < out.len() {
        if me.pos == me.out.len() {
            me.produce(d, slower_d, slower, poly);
        }
        let n = (me.out.len() - me.pos).min(out.len() - done);
        out[done..done + n].copy_from_slice(&me.out[me.pos..me.pos + n]);
        me.pos += n;
        done += n;
    }
}

/// The fixed part of a channel synthesis — every level's FIR and FFT plans for one
/// `(psd, rate_hz, options)` — shared (through an [`Arc`]) by any number of [`ChannelSynth`]s
/// on different streams. Designing costs a few milliseconds; starting a synthesiser from a
/// design costs only its buffers and the first block of every level.
///
/// It also answers the analysis questions: [`SynthDesign::realised_psd`] (the exact PSD of the
/// output), [`SynthDesign::expected_mean_square`] and what is left out.
pub struct SynthDesign {
    psd: Arc<dyn Psd>,
    rate_hz: f64,
    opts: SynthOptions,
    levels: Vec<LevelDesign>,
    poly: [[f64; TAPS_PER_PHASE]; DECIMATION],
}

impl fmt::Debug for SynthDesign {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SynthDesign")
            .field("psd", &self.psd.name())
            .field("rate_hz", &self.rate_hz)
            .field("opts", &self.opts)
            .field("levels", &self.levels.len())
            .finish()
    }
}

/// A streaming, seeded synthesiser of one ground-motion channel with a given one-sided PSD.
///
/// **Output**: [`ChannelSynth::fill`] writes the next samples, at `rate_hz`, in the PSD model's
/// unit (`psd.unit().symbol`, e.g. g or arcsec). The realisation is a pure function of
/// `(psd, rate_hz, stream, options)`: it does not depend on how the consumer splits it into
/// blocks, and it is stationary from the first sample on (every filter starts with a full history
/// of noise).
///
/// **State**: one level per factor [`DECIMATION`] of rate, from `rate_hz` down to the level
/// whose band reaches `f_min_hz` (levels = `1 + ⌊log₄(rate_hz / (8·f_min_hz))⌋`, at least 1),
/// each with its own ChaCha8 stream (`stream.child_index(level)`), overlap-save buffers and one
/// block of output.
/// Memory is fixed at construction (about 0.2 MB per level for the default 1024 taps, 0.9 MB for
/// the slowest level) and does not grow with the run. The filters live in a shared
/// [`SynthDesign`].
///
/// **Parameters**: the PSD model, the output rate, the stream, [`SynthOptions`].
///
/// The target is `S(f)` on `[f_min_hz, rate_hz/2]`, rolled off below `f_min_hz`; the exact
/// expected PSD of the realisation is [`ChannelSynth::realised_psd`] (see the crate doc for its
/// documented error against the target).
pub struct ChannelSynth {
    design: Arc<SynthDesign>,
    levels: Vec<Level>,
}

impl fmt::Debug for ChannelSynth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ChannelSynth")
            .field("design", &self.design)
            .finish()
    }
}

/// Smooth step on `[0, 1]` with zero slope and curvature at both ends.
fn smooth_step(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x - (2.0 * PI * x).sin() / (2.0 * PI)
}

/// Power weight of a low-pass crossover: 1 at or below `edge_hz / 2`, 0 at or above `edge_hz`,
/// `cos²(π/2 · s(log₂(2f/edge)))` between, so that both it and `1 −` it have smooth square roots.
pub(crate) fn lowpass_weight(f_hz: f64, edge_hz: f64) -> f64 {
    if f_hz <= 0.5 * edge_hz {
        1.0
    } else if f_hz >= edge_hz {
        0.0
    } else {
        let c = (0.5 * PI * smooth_step((2.0 * f_hz / edge_hz).log2())).cos();
        c * c
    }
}

/// `|H(f)|²` of the B-spline interpolator from a level at `slow_rate_hz` to one `D` times faster.
fn interp_power(f_hz: f64, slow_rate_hz: f64) -> f64 {
    let num = (PI * f_hz / slow_rate_hz).sin();
    let den = DECIMATION as f64 * (PI * f_hz / (DECIMATION as f64 * slow_rate_hz)).sin();
    let ratio = if den.abs() < 1e-300 {
        // f at a multiple of the fast rate: the response is periodic and equals 1 there.
        1.0
    } else {
        num / den
    };
    ratio.powi(2 * INTERP_ORDER as i32)
}

/// Zeroth-order modified Bessel function of the first kind (power series).
fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut k = 1.0;
    while term > 1e-17 * sum {
        term *= q / (k * k);
        sum += term;
        k += 1.0;
    }
    sum
}

fn bad(
    parameter: &'static str,
    value: impl fmt::Display,
    expected: impl Into<String>,
) -> GroundError {
    // A huge or tiny number in scientific notation, not 300 digits.
    let text = value.to_string();
    let value = match text.parse::<f64>() {
        Ok(v) if text.len() > 16 => format!("{v:e}"),
        _ => text,
    };
    GroundError::BadParameter {
        parameter,
        value,
        expected: expected.into(),
    }
}

impl SynthDesign {
    /// Designs every level's FIR for `psd` at `rate_hz` and plans the FFTs.
    ///
    /// Errors: `rate_hz` not finite and > 0; `f_min_hz` not finite, > 0 and below the Nyquist
    /// frequency `rate_hz / 2` (nor so low that more than 40 levels are needed, `rate_hz/f_min_hz`
    /// up to ~1e25); `fir_taps` not a power of two in 64 ..= 65536; the PSD giving a
    /// negative or non-finite value inside the band.
    pub fn new(psd: Arc<dyn Psd>, rate_hz: f64, opts: SynthOptions) -> Result<Self, GroundError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(bad("rate_hz", rate_hz, "a finite sample rate > 0 Hz"));
        }
        if !(opts.f_min_hz.is_finite() && opts.f_min_hz > 0.0 && opts.f_min_hz < 0.5 * rate_hz) {
            return Err(bad(
                "f_min_hz",
                opts.f_min_hz,
                format!(
                    "a finite frequency > 0 and below the Nyquist frequency {} Hz",
                    0.5 * rate_hz
                ),
            ));
        }
        if !(opts.fir_taps.is_power_of_two() && (64..=65536).contains(&opts.fir_taps)) {
            return Err(bad(
                "fir_taps",
                opts.fir_taps,
                "a power of two from 64 to 65536",
            ));
        }
        // Deepest level L: the slowest one whose flat region [0, r/8] still holds f_min.
        let mut deepest = 0usize;
        while rate_hz / (DECIMATION as f64).powi(deepest as i32 + 1) >= 8.0 * opts.f_min_hz {
            deepest += 1;
            if deepest >= MAX_LEVELS {
                return Err(bad(
                    "f_min_hz",
                    opts.f_min_hz,
                    format!(
                        "at least rate_hz·{:.1e} (at most {MAX_LEVELS} levels)",
                        1.0 / (8.0 * (DECIMATION as f64).powi(MAX_LEVELS as i32))
                    ),
                ));
            }
        }
        let rates: Vec<f64> = (0..=deepest)
            .map(|l| rate_hz / (DECIMATION as f64).powi(l as i32))
            .collect();

        let mut planner = RealFftPlanner::<f64>::new();
        let mut levels = Vec::with_capacity(deepest + 1);
        for (l, &r) in rates.iter().enumerate() {
            let n_design = if l == deepest && deepest > 0 {
                opts.fir_taps * DEEPEST_TAPS_FACTOR
            } else {
                opts.fir_taps
            };
            let weight = |f: f64| -> f64 {
                let upper = if l == 0 {
                    1.0
                } else {
                    lowpass_weight(f, 0.25 * r)
                };
                let lower = if l == deepest {
                    0.0
                } else {
                    lowpass_weight(f, 0.25 * rates[l + 1])
                };
                (upper - lower) * (1.0 - lowpass_weight(f, opts.f_min_hz))
            };
            let taps = design_fir(&*psd, r, &rates[..=l], n_design, weight, &mut planner)?;
            levels.push(make_level_design(taps, r, &mut planner));
        }
        Ok(SynthDesign {
            psd,
            rate_hz,
            opts,
            levels,
            poly: polyphase_kernel(),
        })
    }

    /// The PSD model being synthesised.
    pub fn psd(&self) -> &Arc<dyn Psd> {
        &self.psd
    }

    /// Output sample rate (Hz).
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// The options of this design.
    pub fn options(&self) -> SynthOptions {
        self.opts
    }

    /// Number of levels of the pyramid (1 = a single FIR at the output rate).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Sample rate of each level, fastest first (Hz).
    pub fn level_rates_hz(&self) -> Vec<f64> {
        self.levels.iter().map(|l| l.rate_hz).collect()
    }

    /// The fraction of `S(f)` the synthesis aims for: 1 from `f_min_hz` up to Nyquist, a smooth
    /// roll-off to 0 at `f_min_hz / 2`, 0 above Nyquist.
    pub fn target_weight(&self, f_hz: f64) -> f64 {
        if f_hz > 0.5 * self.rate_hz {
            0.0
        } else {
            1.0 - lowpass_weight(f_hz, self.opts.f_min_hz)
        }
    }

    /// The target PSD `S(f) · target_weight(f)` (model unit²/Hz).
    pub fn target_psd(&self, f_hz: f64) -> f64 {
        let w = self.target_weight(f_hz);
        if w == 0.0 {
            0.0
        } else {
            w * self.psd.value(f_hz)
        }
    }

    /// What the synthesis aims to put in (model unit²): `∫ S(f)·target_weight(f) df`, i.e. the
    /// exact integral of the model from `f_min_hz` to Nyquist plus the roll-off octave below
    /// `f_min_hz`.
    pub fn expected_mean_square(&self) -> f64 {
        let f_min = self.opts.f_min_hz;
        let nyq = 0.5 * self.rate_hz;
        let rolloff = |f: f64| 1.0 - lowpass_weight(f, f_min);
        self.psd.band_integral(f_min, nyq)
            + self.psd.weighted_integral(&rolloff, 0.5 * f_min, f_min)
    }

    /// The model's mean square above Nyquist, which a sampled signal cannot hold (model unit²).
    pub fn mean_square_above_nyquist(&self) -> f64 {
        self.psd.band_integral(0.5 * self.rate_hz, f64::INFINITY)
    }

    /// The model's mean square left out below `f_min_hz` (model unit²):
    /// `∫₀^f_min S(f)·(1 − target_weight(f)) df`.
    pub fn mean_square_below_f_min(&self) -> f64 {
        let f_min = self.opts.f_min_hz;
        let rolloff = |f: f64| 1.0 - lowpass_weight(f, f_min);
        self.psd.band_integral(0.0, f_min)
            - self.psd.weighted_integral(&rolloff, 0.5 * f_min, f_min)
    }

    /// The exact one-sided PSD of the synthesised signal at `f_hz` (model unit²/Hz), from the
    /// designed filters: `Σ_ℓ (2/r_ℓ)·|F_ℓ(f)|²·Π_{j≤ℓ}|H_j(f)|²`, where `F_ℓ` is level ℓ's FIR
    /// (rate `r_ℓ`) and `H_j` the interpolator from level `j` to `j − 1`. It includes every
    /// image and every window leakage; comparing it with [`SynthDesign::target_psd`] gives the
    /// synthesis error. Costs `O(levels × taps)` per call (analysis, not streaming).
    pub fn realised_psd(&self, f_hz: f64) -> f64 {
        let mut total = 0.0;
        let mut interp = 1.0;
        for (l, level) in self.levels.iter().enumerate() {
            if l > 0 {
                interp *= interp_power(f_hz, level.rate_hz);
            }
            let f2 = fir_power(&level.taps, f_hz / level.rate_hz);
            total += 2.0 / level.rate_hz * f2 * interp;
        }
        total
    }
}

impl ChannelSynth {
    /// Builds the synthesiser: designs every level's FIR from `psd` ([`SynthDesign::new`], whose
    /// errors it returns) and primes every filter with noise from `stream`.
    pub fn new(
        psd: Arc<dyn Psd>,
        rate_hz: f64,
        stream: StreamSeed,
        opts: SynthOptions,
    ) -> Result<Self, GroundError> {
        Ok(Self::from_design(
            Arc::new(SynthDesign::new(psd, rate_hz, opts)?),
            stream,
        ))
    }

    /// A synthesiser on `stream` from an existing design (cheap: no filter design, no FFT
    /// planning). Level ℓ draws from `stream.child_index(ℓ)`.
    pub fn from_design(design: Arc<SynthDesign>, stream: StreamSeed) -> Self {
        let mut levels: Vec<Level> = design
            .levels
            .iter()
            .enumerate()
            .map(|(l, d)| Level::new(d, stream.child_index(l as u64)))
            .collect();
        // Prime each level's interpolator history with the first samples of the slower level,
        // deepest first (each level's overlap-save history is already full of noise).
        for l in (0..levels.len().saturating_sub(1)).rev() {
            let (upper, lower) = levels.split_at_mut(l + 1);
            let me = &mut upper[l];
            let nq = me.out.len() / DECIMATION;
            pull(
                &design.levels[l + 1..],
                lower,
                &mut me.child[nq..],
                &design.poly,
            );
        }
        ChannelSynth { design, levels }
    }

    /// Writes the next `out.len()` samples (in the PSD model's unit). Never allocates.
    pub fn fill(&mut self, out: &mut [f64]) {
        let d = &*self.design;
        pull(&d.levels, &mut self.levels, out, &d.poly);
    }

    /// The next single sample (same stream as [`ChannelSynth::fill`]).
    pub fn next_sample(&mut self) -> f64 {
        let mut x = [0.0];
        self.fill(&mut x);
        x[0]
    }

    /// The design this synthesiser runs (shareable with other streams).
    pub fn design(&self) -> &Arc<SynthDesign> {
        &self.design
    }

    /// The PSD model being synthesised.
    pub fn psd(&self) -> &Arc<dyn Psd> {
        self.design.psd()
    }

    /// Output sample rate (Hz).
    pub fn rate_hz(&self) -> f64 {
        self.design.rate_hz
    }

    /// The options this synthesiser was built with.
    pub fn options(&self) -> SynthOptions {
        self.design.opts
    }

    /// Number of levels of the pyramid (1 = a single FIR at the output rate).
    pub fn level_count(&self) -> usize {
        self.design.level_count()
    }

    /// Sample rate of each level, fastest first (Hz).
    pub fn level_rates_hz(&self) -> Vec<f64> {
        self.design.level_rates_hz()
    }

    /// See [`SynthDesign::target_weight`].
    pub fn target_weight(&self, f_hz: f64) -> f64 {
        self.design.target_weight(f_hz)
    }

    /// See [`SynthDesign::target_psd`].
    pub fn target_psd(&self, f_hz: f64) -> f64 {
        self.design.target_psd(f_hz)
    }

    /// What the synthesis aims to put in (model unit²), see
    /// [`SynthDesign::expected_mean_square`].
    pub fn expected_mean_square(&self) -> f64 {
        self.design.expected_mean_square()
    }

    /// `√expected_mean_square()` (model unit).
    pub fn rms_expected(&self) -> f64 {
        self.expected_mean_square().sqrt()
    }

    /// The model's mean square above Nyquist, left out (model unit²).
    pub fn mean_square_above_nyquist(&self) -> f64 {
        self.design.mean_square_above_nyquist()
    }

    /// The model's mean square below `f_min_hz`, left out (model unit²).
    pub fn mean_square_below_f_min(&self) -> f64 {
        self.design.mean_square_below_f_min()
    }

    /// The exact PSD of the output (model unit²/Hz), see [`SynthDesign::realised_psd`].
    pub fn realised_psd(&self, f_hz: f64) -> f64 {
        self.design.realised_psd(f_hz)
    }
}

/// `|Σ t[n] e^{−i2πνn}|²` at normalised frequency `nu` (cycles per sample).
fn fir_power(taps: &[f64], nu: f64) -> f64 {
    let (s, c) = (2.0 * PI * nu).sin_cos();
    // Horner in z = e^{-iθ} (|z| = 1, stable).
    let (zr, zi) = (c, -s);
    let (mut ar, mut ai) = (0.0, 0.0);
    for &t in taps.iter().rev() {
        let nr = ar * zr - ai * zi + t;
        let ni = ar * zi + ai * zr;
        ar = nr;
        ai = ni;
    }
    ar * ar + ai * ai
}

/// The B-spline interpolation kernel split into its [`DECIMATION`] polyphase branches:
/// `poly[p][t] = h[p + D·t]`, `h` = `m`-fold box of length `D`, normalised to a sum of `D`.
fn polyphase_kernel() -> [[f64; TAPS_PER_PHASE]; DECIMATION] {
    let mut h = vec![1.0f64];
    for _ in 0..INTERP_ORDER {
        let mut next = vec![0.0; h.len() + DECIMATION - 1];
        for (i, &v) in h.iter().enumerate() {
            for k in 0..DECIMATION {
                next[i + k] += v / DECIMATION as f64;
            }
        }
        h = next;
    }
    debug_assert_eq!(h.len(), INTERP_LEN);
    let mut poly = [[0.0; TAPS_PER_PHASE]; DECIMATION];
    for (k, &v) in h.iter().enumerate() {
        // Sum D: upsampling by zero-stuffing keeps unit gain at DC.
        poly[k % DECIMATION][k / DECIMATION] = v * DECIMATION as f64;
    }
    poly
}

/// Frequency-sampling design of one level's FIR: amplitude `√((r/2)·S(f)·w(f)/G(f))` (zero
/// phase) on `DESIGN_OVERSAMPLE·n` points, inverse FFT, the central `n + 1` taps, Kaiser window.
/// `rates` are this level's rate and all faster ones (fastest first); `G` is the product of the
/// interpolators' `|H|²` from this level up to the output.
fn design_fir(
    psd: &dyn Psd,
    rate_hz: f64,
    rates: &[f64],
    n: usize,
    weight: impl Fn(f64) -> f64,
    planner: &mut RealFftPlanner<f64>,
) -> Result<Vec<f64>, GroundError> {
    let p = DESIGN_OVERSAMPLE * n;
    let inv = planner.plan_fft_inverse(p);
    let mut spec = inv.make_input_vec();
    for (k, s) in spec.iter_mut().enumerate() {
        let f = k as f64 * rate_hz / p as f64;
        let w = weight(f);
        let mut amp = 0.0;
        if w > 0.0 {
            let sv = psd.value(f);
            if !(sv.is_finite() && sv >= 0.0) {
                return Err(GroundError::BadPsdValue {
                    model: psd.name().to_string(),
                    f_hz: f,
                    value: sv,
                });
            }
            let g: f64 = rates[1..].iter().map(|&r| interp_power(f, r)).product();
            amp = (0.5 * rate_hz * sv * w / g).sqrt();
        }
        *s = Complex::new(amp, 0.0);
    }
    let mut impulse = inv.make_output_vec();
    let res = inv.process(&mut spec, &mut impulse);
    debug_assert!(res.is_ok());
    let half = n / 2;
    let i0b = bessel_i0(KAISER_BETA);
    let taps = (0..=n)
        .map(|i| {
            let lag = i as isize - half as isize;
            let idx = lag.rem_euclid(p as isize) as usize;
            let x = lag as f64 / half as f64;
            let win = bessel_i0(KAISER_BETA * (1.0 - x * x).max(0.0).sqrt()) / i0b;
            impulse[idx] / p as f64 * win
        })
        .collect();
    Ok(taps)
}

fn make_level_design(
    taps: Vec<f64>,
    rate_hz: f64,
    planner: &mut RealFftPlanner<f64>,
) -> LevelDesign {
    let fft_len = FFT_FACTOR * (taps.len() - 1);
    let fwd = planner.plan_fft_forward(fft_len);
    let inv = planner.plan_fft_inverse(fft_len);
    let mut padded = fwd.make_input_vec();
    padded[..taps.len()].copy_from_slice(&taps);
    let mut filter_spec = fwd.make_output_vec();
    let res = fwd.process(&mut padded, &mut filter_spec);
    debug_assert!(res.is_ok());
    let scale = 1.0 / fft_len as f64;
    for c in filter_spec.iter_mut() {
        *c *= scale;
    }
    LevelDesign {
        rate_hz,
        taps,
        filter_spec,
        fwd,
        inv,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Flat;
    impl Psd for Flat {
        fn name(&self) -> &str {
            "flat"
        }
        fn unit(&self) -> padsim_spectra::SignalUnit {
            padsim_spectra::SignalUnit::new("u", "u", 1.0)
        }
        fn value(&self, f_hz: f64) -> f64 {
            1e-3 * (1.0 + f_hz)
        }
    }

    #[test]
    fn overlap_save_equals_direct_convolution_across_blocks() {
        // One level (f_min > rate/32): the output is the FIR applied to the level's noise
        // stream, history first. Compare 5 blocks (seams included) with a direct convolution.
        let opts = SynthOptions {
            f_min_hz: 0.05,
            fir_taps: 64,
        };
        let stream = StreamSeed::new(3, "ols");
        let mut s = ChannelSynth::new(Arc::new(Flat), 1.0, stream, opts).expect("valid");
        assert_eq!(s.level_count(), 1);
        let taps = s.design.levels[0].taps.clone();
        let block = s.design.levels[0].block_len();
        let n = 5 * block + 17;
        let mut y = vec![0.0; n];
        s.fill(&mut y);
        let mut rng = stream.child_index(0).rng();
        let noise: Vec<f64> = (0..n + taps.len() - 1)
            .map(|_| rng.sample(StandardNormal))
            .collect();
        let h = taps.len() - 1;
        for (i, &yi) in y.iter().enumerate() {
            let direct: f64 = taps
                .iter()
                .enumerate()
                .map(|(k, t)| t * noise[h + i - k])
                .sum();
            assert!(
                (yi - direct).abs() < 1e-12 * (1.0 + direct.abs()),
                "sample {i}: {yi} vs {direct}"
            );
        }
    }

    #[test]
    fn level_count_follows_the_documented_formula() {
        // 14 levels at 1 kHz for 1e-6 Hz (crate doc); one level when f_min > rate/32.
        for (rate, f_min) in [
            (1000.0, 1e-6),
            (1.0, 0.05),
            (1.0, 0.3),
            (100.0, 1e-3),
            (10.0, 0.01),
        ] {
            let opts = SynthOptions {
                f_min_hz: f_min,
                fir_taps: 64,
            };
            let d = SynthDesign::new(Arc::new(Flat), rate, opts).expect("valid");
            let formula = 1 + (rate / (8.0 * f_min)).log(4.0).floor().max(0.0) as usize;
            assert_eq!(d.level_count(), formula, "rate {rate}, f_min {f_min}");
        }
        let d = SynthDesign::new(Arc::new(Flat), 1000.0, SynthOptions::default()).expect("valid");
        assert_eq!(d.level_count(), 14);
    }

    #[test]
    fn crossover_weights_are_complementary_and_smooth() {
        // w_ℓ = C_ℓ − C_{ℓ+1} sum to 1 exactly, and both C and 1 − C have smooth square roots.
        for i in 0..=1000 {
            let f = 0.001 * (1.0 + i as f64 * 0.3);
            let c = lowpass_weight(f, 0.2);
            assert!((0.0..=1.0).contains(&c));
        }
        // √C and √(1 − C) start and end with zero slope (cubic contact): no kink for the FIR.
        let at = |x: f64| lowpass_weight(0.1 * 2f64.powf(x), 0.2);
        assert!((1.0 - at(1e-3)).sqrt() < 1e-7);
        assert!(at(1.0 - 1e-3).sqrt() < 1e-7);
        assert_eq!(lowpass_weight(0.1, 0.2), 1.0);
        assert_eq!(lowpass_weight(0.2, 0.2), 0.0);
        assert!((lowpass_weight(0.1 * 2f64.sqrt(), 0.2) - 0.5).abs() < 1e-12);
        // The interpolator: unit gain at DC, zeros at multiples of the slow rate.
        assert!((interp_power(1e-9, 1.0) - 1.0).abs() < 1e-12);
        for k in 1..4 {
            assert!(interp_power(k as f64, 1.0) < 1e-25);
        }
        let poly = polyphase_kernel();
        let total: f64 = poly.iter().flatten().sum();
        assert!((total - DECIMATION as f64).abs() < 1e-12);
    }
}
