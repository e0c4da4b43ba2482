//! Frequency-domain predictions: error spectra of a linear diagram driven by the ground's six
//! channels, and what a finite, sampled run of it can show.
//!
//! # The error spectrum
//! A design built with its ground as exported inputs (`platforms::GroundEntry::Exported`) has
//! an exact linear model `H(s)` from the ground bus (acceleration, attitude and attitude rate)
//! to its outputs. The ground channels are independent, so an output `o` has the one-sided PSD
//!
//! ```text
//! S_o(f) = Σ_ch |T_o,ch(j2πf)|² S_ch(f),    T_o,ch(s) = H_o,value(ch)(s) + s·H_o,rate(ch)(s)
//! ```
//!
//! (the rate input of an angular channel carries the derivative of the same signal, hence the
//! `s`) — see [`ErrorSpectrum`].
//!
//! # What a run of length T can show ([`run_variance`])
//! A run reports the variance of its samples about the run mean. For a stationary signal with
//! PSD `S` this estimator has the expectation
//!
//! ```text
//! E[V̂] = ∫ S(f) (1 − sinc²(π f T)) df
//! ```
//!
//! because the run mean removes `∫ S(f) sinc²(πfT) df` (the variance of the mean of a record of
//! length T). Content slower than `1/T` is therefore invisible to one run. The ground synthesis
//! leaves out content above its Nyquist frequency, so the run's band stops there.
//!
//! # Its standard error ([`run_variance_std_error`], [`run_variance_std_error_split`])
//! For a Gaussian signal and `T` long compared with the correlation time of the part of the
//! signal the run sees, `Var[V̂] ≈ (1/T) ∫ S_T(f)² df` with `S_T = S·(1 − sinc²(πfT))`, the
//! spectrum the run sees (derivation: `V̂ = (1/T)∫x²dt` gives
//! `Var = (2/T²)∬R(t−t')² ≈ (2/T)∫R(u)²du = (1/T)∫₀^∞ S(f)² df` by Parseval, one-sided `S`;
//! check: band-limited white noise of level `S₀` over `B` gives `S₀²B/T = 2σ⁴/(2BT)`). The
//! spectra of ground motion are red, so [`crate::run`] uses [`run_variance_std_error_split`],
//! which keeps that form only above `100/T` and is exact (time domain) below. The rms then
//! has the standard error `σ_V / (2 √E[V̂])`. The standard error of the run mean is
//! `√∫ S(f) sinc²(πfT) df` ([`run_mean_std_error`]).

use padsim_spectra::integrate::{GL8_W, GL8_X};
use std::f64::consts::{LN_10, PI};
use std::sync::Arc;

use nalgebra::{Complex, DMatrix};
use padsim_dynamics::LinearModel;
use padsim_spectra::Psd;
use padsim_spectra::integrate::log_integral;

pub use padsim_spectra::reference::TABLE_I_BAND_EDGES_HZ;

/// `sinc²(x) = (sin x / x)²`, with its series near 0.
#[inline]
pub fn sinc2(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 3.0
    } else {
        let s = x.sin() / x;
        s * s
    }
}

/// `1 − sinc²(π f T)`: the share of a component at `f` that the variance about the mean of a
/// record of length `T` retains (series near 0 to avoid cancellation).
#[inline]
pub fn finite_run_weight(f_hz: f64, duration_s: f64) -> f64 {
    let x = PI * f_hz * duration_s;
    if x.abs() < 1e-3 {
        let x2 = x * x;
        x2 / 3.0 - 2.0 * x2 * x2 / 45.0
    } else {
        1.0 - sinc2(x)
    }
}

/// Expected variance about the run mean of a record of length `duration_s` of a signal with
/// PSD `s`, band-limited to `f_max_hz`: `∫₀^{f_max} S(f)(1 − sinc²(πfT)) df`.
pub fn run_variance(s: &dyn Fn(f64) -> f64, duration_s: f64, f_max_hz: f64) -> f64 {
    log_integral(|f| s(f) * finite_run_weight(f, duration_s), 0.0, f_max_hz)
}

/// Standard error of the variance about the run mean (same unit as [`run_variance`]):
/// `√((1/T) ∫₀^{f_max} (S(f)(1 − sinc²(πfT)))² df)`.
pub fn run_variance_std_error(s: &dyn Fn(f64) -> f64, duration_s: f64, f_max_hz: f64) -> f64 {
    let i = log_integral(
        |f| {
            let v = s(f) * finite_run_weight(f, duration_s);
            v * v
        },
        0.0,
        f_max_hz,
    );
    (i / duration_s).sqrt()
}

/// Standard error of the variance about the run mean of a record of length `T = duration_s`,
/// for a Gaussian signal whose one-sided spectrum is given at quadrature nodes (`f_hz[i]`,
/// `weight[i]`, `psd[i]`: `∫ g S df ≈ Σ w_i g(f_i) S_i`), without assuming the signal's
/// correlation time short compared with `T`.
///
/// The nodes are split at `f_c = 100/T`. The part above has correlation times below `T/100`
/// and gets the asymptotic `Var = (1/T)∫S²df` ([`run_variance_std_error`]); independent
/// Gaussian parts add their variances up to a cross term of relative order `1/(f_c T)`. The
/// part below is exact, in the time domain: with `R(τ) = ∫S cos(2πfτ)df`, `Q(a) = ∫₀^a R`,
/// `r(t) = (Q(t) + Q(T−t))/T` (the covariance of x(t) with the run mean) and
/// `r̄ = (2/T²)∫₀ᵀQ` (the variance of the run mean), the deviation `x − x̄` has covariance
/// `R(t−s) − r(t) − r(s) + r̄`, and `Var[V̂] = (2/T²)∬(that)² dt ds` reduces to
///
/// ```text
/// Var[V̂] = (2/T²) (A − 2T·B + T²·r̄²),  A = 2∫₀ᵀ(T−τ)R(τ)²dτ,  B = ∫₀ᵀ r(t)²dt
/// ```
///
/// (Simpson's rule on 2000 intervals of `[0, T]`; `Q` and `∫Q` in closed form per node).
pub fn run_variance_std_error_split(
    f_hz: &[f64],
    weight: &[f64],
    psd: &[f64],
    duration_s: f64,
) -> f64 {
    let t = duration_s;
    let f_c = 100.0 / t;
    let mut hi = 0.0;
    let mut lo: Vec<(f64, f64)> = Vec::new(); // (f, w·S)
    for ((&f, &w), &sv) in f_hz.iter().zip(weight).zip(psd) {
        if f >= f_c {
            let v = sv * finite_run_weight(f, t);
            hi += w * v * v;
        } else if sv != 0.0 {
            lo.push((f, w * sv));
        }
    }
    let var_hi = hi / t;
    if lo.is_empty() {
        return var_hi.sqrt();
    }
    const N: usize = 2000;
    let h = t / N as f64;
    let two_pi = 2.0 * PI;
    // The formula is unchanged when a constant is added to R (a random offset does not move
    // the deviations about the run mean), so R(0) is subtracted: R̃(τ) = ∫S(cos 2πfτ − 1)df,
    // Q̃(a) = ∫₀^a R̃, which stay finite and well conditioned for spectra that diverge at f → 0
    // (a random walk's 1/f²).
    let r_at = |tau: f64| {
        lo.iter()
            .map(|&(f, ws)| -2.0 * ws * (PI * f * tau).sin().powi(2))
            .sum::<f64>()
    };
    let q_at = |a: f64| {
        lo.iter()
            .map(|&(f, ws)| {
                // sin(2πfa)/(2πf) − a = −a(1 − sinc(2πfa))
                let x = two_pi * f * a;
                let one_minus_sinc = if x.abs() < 1e-3 {
                    x * x / 6.0 - x.powi(4) / 120.0
                } else {
                    1.0 - x.sin() / x
                };
                -ws * a * one_minus_sinc
            })
            .sum::<f64>()
    };
    // ∫₀ᵀ Q̃ = ∫S((1 − cos 2πfT)/(2πf)² − T²/2)df = −(T²/2)∫S(1 − sinc²(πfT))df
    let int_q: f64 = lo
        .iter()
        .map(|&(f, ws)| -0.5 * t * t * ws * finite_run_weight(f, t))
        .sum();
    let rbar = 2.0 * int_q / (t * t);
    let q: Vec<f64> = (0..=N).map(|k| q_at(k as f64 * h)).collect();
    let simpson = |g: &dyn Fn(usize) -> f64| {
        let mut acc = g(0) + g(N);
        for k in 1..N {
            acc += if k % 2 == 1 { 4.0 } else { 2.0 } * g(k);
        }
        acc * h / 3.0
    };
    let r: Vec<f64> = (0..=N).map(|k| r_at(k as f64 * h)).collect();
    let a = 2.0 * simpson(&|k| (t - k as f64 * h) * r[k] * r[k]);
    let b = simpson(&|k| {
        let rt = (q[k] + q[N - k]) / t;
        rt * rt
    });
    let var_lo = (2.0 / (t * t)) * (a - 2.0 * t * b + t * t * rbar * rbar);
    (var_lo.max(0.0) + var_hi).sqrt()
}

/// The spectra a run sees of each signal its diagram exports (in
/// [`crate::procedure::Signal::ALL`] order), on one grid: what estimators predict from.
#[derive(Clone, Debug)]
pub struct RunSpectra<'a> {
    /// The grid.
    pub grid: &'a SpectralGrid,
    /// Per signal, the seen PSD at the grid nodes (SI²/Hz); `None` if not exported.
    pub seen: Vec<Option<Vec<f64>>>,
}

impl RunSpectra<'_> {
    /// The seen spectrum of `signal`, if the diagram exports it.
    pub fn seen(&self, signal: crate::procedure::Signal) -> Option<SeenSpectrum<'_>> {
        self.seen[signal.index()].as_ref().map(|psd| SeenSpectrum {
            f_hz: &self.grid.f_hz,
            weight: &self.grid.weight,
            psd,
        })
    }
}

/// The variance `∫₀^∞ psd(f) df` of a noise process realised at step `step_s` (infinite for a
/// random walk).
pub fn process_variance(process: &dyn padsim_dynamics::NoiseProcess, step_s: f64) -> f64 {
    let mut breaks: Vec<f64> = (-9..=8).map(|k| 10f64.powi(k)).collect();
    breaks.extend((1..=200).map(|k| 0.5 * k as f64 / step_s));
    let grid = SpectralGrid::new(1e-9, 1e4 / step_s, &breaks);
    grid.f_hz
        .iter()
        .zip(&grid.weight)
        .map(|(&f, &w)| w * process.psd(f, step_s))
        .sum()
}

/// The spectrum a run sees of one signal, at the nodes of a [`SpectralGrid`] (one-sided, SI²/Hz):
/// what the estimators weight.
#[derive(Clone, Copy, Debug)]
pub struct SeenSpectrum<'a> {
    /// Node frequencies (Hz).
    pub f_hz: &'a [f64],
    /// Quadrature weights.
    pub weight: &'a [f64],
    /// The PSD at the nodes (SI²/Hz).
    pub psd: &'a [f64],
}

impl SeenSpectrum<'_> {
    /// `∫ S(f) g(f) df`.
    pub fn integrate(&self, g: impl Fn(f64) -> f64) -> f64 {
        self.f_hz
            .iter()
            .zip(self.weight)
            .zip(self.psd)
            .map(|((&f, &w), &s)| if s == 0.0 { 0.0 } else { w * s * g(f) })
            .sum()
    }

    /// `S(f)·g(f)` at the nodes.
    pub fn weighted(&self, g: impl Fn(f64) -> f64) -> Vec<f64> {
        self.f_hz
            .iter()
            .zip(self.psd)
            .map(|(&f, &s)| if s == 0.0 { 0.0 } else { s * g(f) })
            .collect()
    }

    /// What a run of `measured_s` seconds, sampled every `interval_s`, shows of the rms about
    /// its mean of the signal weighted by `g`: `(√E[V̂], its standard error)` with
    /// `E[V̂] = ∫ S g (1 − sinc²(πfT)) df` and the standard error from the spectrum folded to
    /// the sampling's Nyquist frequency ([`fold_to_baseband`], [`run_variance_std_error_split`]).
    pub fn rms_about_mean(
        &self,
        g: impl Fn(f64) -> f64,
        measured_s: f64,
        interval_s: f64,
    ) -> (f64, f64) {
        let v = self.weighted(g);
        let var: f64 = self
            .f_hz
            .iter()
            .zip(self.weight)
            .zip(&v)
            .map(|((&f, &w), &x)| w * x * finite_run_weight(f, measured_s))
            .sum();
        let (ff, ww, pp) = fold_to_baseband(self.f_hz, self.weight, &v, interval_s);
        let var_se = run_variance_std_error_split(&ff, &ww, &pp, measured_s);
        let rms = var.max(0.0).sqrt();
        (rms, if rms > 0.0 { var_se / (2.0 * rms) } else { 0.0 })
    }
}

/// A spectrum on quadrature nodes folded into `[0, 1/(2Δ)]`, for a signal sampled every
/// `interval_s = Δ`; returns the base-band nodes `(f, w, P)`. (The statistics of a sampled record
/// depend on the folded spectrum only.)
///
/// Density-preserving: each node above the Nyquist frequency stands for its cell (the nodes'
/// midpoints partition the axis) carrying its mass `w·S`; the cell is folded piecewise (between consecutive
/// multiples of the Nyquist frequency the fold is monotonic) and its density added to the
/// base-band nodes it covers, in proportion to the overlap with their own cells; whole periods
/// of the sampling rate in a wide cell cover the base band twice each, uniformly. So a flat
/// alias stays flat and `∫P²` is kept (putting a cell's mass on one node would inflate it).
pub fn fold_to_baseband(
    f_hz: &[f64],
    weight: &[f64],
    psd: &[f64],
    interval_s: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let rate = 1.0 / interval_s;
    let nyq = 0.5 * rate;
    let base: Vec<usize> = (0..f_hz.len()).filter(|&i| f_hz[i] <= nyq).collect();
    let ff: Vec<f64> = base.iter().map(|&i| f_hz[i]).collect();
    let ww: Vec<f64> = base.iter().map(|&i| weight[i]).collect();
    let mut pp: Vec<f64> = base.iter().map(|&i| psd[i]).collect();
    if ff.is_empty() {
        return (ff, ww, pp);
    }
    // Cells: the quadrature weights laid end to end from the grid's lower end (a panel's
    // weights add up to its width), so every cell's width is its node's weight and a density is
    // carried as it is. (Cells from the nodes' midpoints would not match the Gauss–Legendre
    // weights near the panels' ends, where the aliases of the low base band come from.)
    let m = f_hz.len();
    let mut cell = Vec::with_capacity(m + 1);
    let mut acc = f_hz[0] - 0.5 * weight[0];
    cell.push(acc.max(0.0));
    for &w in weight {
        acc += w;
        cell.push(acc);
    }
    let n = ff.len();
    let mut edges: Vec<f64> = base.iter().map(|&i| cell[i]).collect();
    edges[0] = 0.0;
    edges.push(nyq);
    let mut uniform = 0.0;
    let add = |a: f64, b: f64, density: f64, pp: &mut Vec<f64>| {
        // [a, b] inside [0, nyq]: add density × overlap/cell width to each cell it covers.
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let start = edges.partition_point(|&e| e <= a).saturating_sub(1);
        for j in start..n {
            let (lo, hi) = (edges[j], edges[j + 1]);
            if lo >= b {
                break;
            }
            let ov = hi.min(b) - lo.max(a);
            if ov > 0.0 && hi > lo {
                pp[j] += density * ov / (hi - lo);
            }
        }
    };
    for i in 0..m {
        if f_hz[i] <= nyq || psd[i] == 0.0 {
            continue;
        }
        let (lo, hi) = (cell[i].max(nyq), cell[i + 1]);
        if hi <= lo {
            continue;
        }
        let density = weight[i] * psd[i] / (hi - lo);
        let mut lo = lo;
        let periods = ((hi - lo) / rate).floor();
        if periods >= 1.0 {
            uniform += 2.0 * periods * density;
            lo += periods * rate;
        }
        // The rest, under one period: at most three monotonic pieces, between consecutive
        // multiples of the Nyquist frequency.
        let mut k = (lo / nyq).floor();
        while lo < hi {
            let end = ((k + 1.0) * nyq).min(hi);
            if end > lo {
                // fold each end inside its own half period (an end on a multiple of nyq folds to
                // 0 or nyq by the half period's parity, not by rounding)
                let fold = |x: f64| {
                    let r = x - k * nyq;
                    if (k as i64) % 2 == 0 { r } else { nyq - r }
                };
                add(fold(lo), fold(end), density, &mut pp);
            }
            lo = end;
            k += 1.0;
        }
    }
    for p in &mut pp {
        *p += uniform;
    }
    (ff, ww, pp)
}

/// Standard error of the mean of a record of length `duration_s`: `√∫₀^{f_max} S sinc²(πfT) df`.
pub fn run_mean_std_error(s: &dyn Fn(f64) -> f64, duration_s: f64, f_max_hz: f64) -> f64 {
    log_integral(|f| s(f) * sinc2(PI * f * duration_s), 0.0, f_max_hz).sqrt()
}

/// A ground channel's spectrum in SI: `S_SI(f) = psd.value(f) · si_per_unit²`.
#[derive(Clone, Debug)]
pub struct ChannelPsd {
    /// The model (in its own unit).
    pub psd: Arc<dyn Psd>,
    /// SI units per model unit (`psd.unit().si_per_unit`).
    pub si_per_unit: f64,
}

impl ChannelPsd {
    /// Wrap a model, taking the SI scale from its unit.
    pub fn new(psd: Arc<dyn Psd>) -> Self {
        let si_per_unit = psd.unit().si_per_unit;
        ChannelPsd { psd, si_per_unit }
    }
    /// `S(f)` in SI units²/Hz.
    #[inline]
    pub fn value_si(&self, f_hz: f64) -> f64 {
        self.psd.value(f_hz) * self.si_per_unit * self.si_per_unit
    }
}

/// Where a ground channel enters a linear model: the input column carrying its value, and
/// (for an angular channel) the column carrying its time derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChannelInputs {
    /// Column of the channel's value.
    pub value: usize,
    /// Column of the channel's derivative, if the diagram reads it.
    pub rate: Option<usize>,
}

/// The error spectra of a linear model's outputs driven by independent ground channels.
///
/// Holds the model reduced to the columns of the ground inputs and the rows of the outputs of
/// interest; [`ErrorSpectrum::psd`] evaluates `S_o(f) = Σ |T_o,ch|² S_ch` (module doc).
#[derive(Debug, Clone)]
pub struct ErrorSpectrum {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    channels: Vec<(ChannelInputs, ChannelPsd)>,
    outputs: Vec<String>,
}

impl ErrorSpectrum {
    /// `lm`: the diagram's linear model; `channels`: each ground channel's input columns and
    /// spectrum; `outputs`: `(name, row)` of the outputs of interest.
    ///
    /// # Panics
    /// Never for consistent inputs; column or row indices out of range are a caller bug and
    /// are checked with `assert!` (the caller takes them from the same diagram).
    pub fn new(
        lm: &LinearModel,
        channels: Vec<(ChannelInputs, ChannelPsd)>,
        outputs: &[(String, usize)],
    ) -> Self {
        let m = lm.b.ncols();
        let p = lm.c.nrows();
        let mut cols = Vec::new();
        for (ci, _) in &channels {
            assert!(
                ci.value < m && ci.rate.is_none_or(|r| r < m),
                "input column out of range"
            );
            cols.push(ci.value);
            if let Some(r) = ci.rate {
                cols.push(r);
            }
        }
        cols.sort_unstable();
        cols.dedup();
        let col_of = |c: usize| cols.iter().position(|&x| x == c).expect("column kept");
        let b = DMatrix::from_fn(lm.b.nrows(), cols.len(), |i, j| lm.b[(i, cols[j])]);
        let rows: Vec<usize> = outputs.iter().map(|(_, r)| *r).collect();
        assert!(rows.iter().all(|&r| r < p), "output row out of range");
        let c = DMatrix::from_fn(rows.len(), lm.c.ncols(), |i, j| lm.c[(rows[i], j)]);
        let d = DMatrix::from_fn(rows.len(), cols.len(), |i, j| lm.d[(rows[i], cols[j])]);
        let channels = channels
            .into_iter()
            .map(|(ci, psd)| {
                (
                    ChannelInputs {
                        value: col_of(ci.value),
                        rate: ci.rate.map(col_of),
                    },
                    psd,
                )
            })
            .collect();
        ErrorSpectrum {
            a: lm.a.clone(),
            b,
            c,
            d,
            channels,
            outputs: outputs.iter().map(|(n, _)| n.clone()).collect(),
        }
    }

    /// Names of the outputs, in row order.
    pub fn output_names(&self) -> &[String] {
        &self.outputs
    }

    /// The reduced frequency response `H(j2πf)` (outputs × reduced ground columns).
    fn response(&self, f_hz: f64) -> DMatrix<Complex<f64>> {
        let n = self.a.nrows();
        let jw = Complex::new(0.0, 2.0 * PI * f_hz);
        let dc = self.d.map(|v| Complex::new(v, 0.0));
        if n == 0 {
            return dc;
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            let a = Complex::new(-self.a[(i, j)], 0.0);
            if i == j { a + jw } else { a }
        });
        let bc = self.b.map(|v| Complex::new(v, 0.0));
        let x = match m.lu().solve(&bc) {
            Some(x) => x,
            // jωI − A singular: a pole on the imaginary axis exactly at f (measure zero for
            // the integrals); report an infinite response.
            None => {
                return DMatrix::from_element(
                    dc.nrows(),
                    dc.ncols(),
                    Complex::new(f64::INFINITY, 0.0),
                );
            }
        };
        self.c.map(|v| Complex::new(v, 0.0)) * x + dc
    }

    /// The transfer `T_o,ch(j2πf)` from ground channel `channel` (in SI) to output `output`.
    pub fn transfer(&self, output: usize, channel: usize, f_hz: f64) -> Complex<f64> {
        let h = self.response(f_hz);
        self.channel_transfer(&h, output, channel, f_hz)
    }

    fn channel_transfer(
        &self,
        h: &DMatrix<Complex<f64>>,
        o: usize,
        ch: usize,
        f_hz: f64,
    ) -> Complex<f64> {
        let (ci, _) = &self.channels[ch];
        let mut t = h[(o, ci.value)];
        if let Some(r) = ci.rate {
            t += Complex::new(0.0, 2.0 * PI * f_hz) * h[(o, r)];
        }
        t
    }

    /// The one-sided PSD of output `output` at `f_hz` (SI units²/Hz), summed over channels.
    pub fn psd(&self, output: usize, f_hz: f64) -> f64 {
        let h = self.response(f_hz);
        (0..self.channels.len())
            .map(|ch| {
                self.channel_transfer(&h, output, ch, f_hz).norm_sqr()
                    * self.channels[ch].1.value_si(f_hz)
            })
            .sum()
    }

    /// `|T_o,ch(j2πf)|²` for every output (rows) and channel (columns).
    pub fn gains(&self, f_hz: f64) -> DMatrix<f64> {
        let h = self.response(f_hz);
        DMatrix::from_fn(self.outputs.len(), self.channels.len(), |o, ch| {
            self.channel_transfer(&h, o, ch, f_hz).norm_sqr()
        })
    }

    /// The ZOH map `(Φ, Γ)` of the model's state over a step `h` (for [`ErrorSpectrum::held_gains`]).
    pub fn zoh(&self, step_s: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        padsim_dynamics::zoh_discretize(&self.a, &self.b, step_s)
    }

    /// Power gains from a channel's input, held over each step `h`, to every output sampled at
    /// step ends: `|C(zI − Φ)⁻¹Γ + z⁻¹D|²` at `z = e^{j2πfh}` (`zoh` from
    /// [`ErrorSpectrum::zoh`]). A held input is cyclostationary, and what the step-end samples see
    /// of it is this discrete transfer applied to the held sequence's spectrum — not the
    /// continuous `|H|²` applied to the held signal's phase-averaged PSD (the two differ where a
    /// direct path and the loop's response to it cancel, as the gyro's pickoff does). Only the
    /// channels' value columns are used (held inputs have no rate column).
    pub fn held_gains(
        &self,
        zoh: &(DMatrix<f64>, DMatrix<f64>),
        f_hz: f64,
        step_s: f64,
    ) -> DMatrix<f64> {
        let (phi, gamma) = zoh;
        let n = phi.nrows();
        let w = 2.0 * PI * f_hz * step_s;
        let z = Complex::new(w.cos(), w.sin());
        let zinv = z.conj();
        let dz = self.d.map(|v| Complex::new(v, 0.0) * zinv);
        let h = if n == 0 {
            dz
        } else {
            let m = DMatrix::from_fn(n, n, |i, j| {
                let a = Complex::new(-phi[(i, j)], 0.0);
                if i == j { a + z } else { a }
            });
            let gc = gamma.map(|v| Complex::new(v, 0.0));
            match m.lu().solve(&gc) {
                Some(x) => self.c.map(|v| Complex::new(v, 0.0)) * x + dz,
                None => {
                    DMatrix::from_element(dz.nrows(), dz.ncols(), Complex::new(f64::INFINITY, 0.0))
                }
            }
        };
        DMatrix::from_fn(self.outputs.len(), self.channels.len(), |o, ch| {
            h[(o, self.channels[ch].0.value)].norm_sqr()
        })
    }

    /// The spectrum of channel `channel` (SI units²/Hz).
    pub fn channel_psd(&self, channel: usize, f_hz: f64) -> f64 {
        self.channels[channel].1.value_si(f_hz)
    }
}

/// Quadrature nodes in `log f`: 8-point Gauss–Legendre on panels of at most 1/20 decade whose
/// edges include every given breakpoint, so an integral between two breakpoints is a plain sum
/// over the nodes between them (exact for smooth integrands to ~1e-12, as
/// `padsim_spectra::integrate::log_integral`). Evaluating an expensive spectrum once per node
/// serves every band and weighting.
#[derive(Clone, Debug)]
pub struct SpectralGrid {
    /// Node frequencies (Hz), increasing.
    pub f_hz: Vec<f64>,
    /// Node weights (Hz): `∫ g df ≈ Σ w_i g(f_i)`.
    pub weight: Vec<f64>,
    /// `(lo, hi)` of each node's panel (Hz).
    panel: Vec<(f64, f64)>,
}

impl SpectralGrid {
    /// Nodes from `f_lo_hz` to `f_hi_hz` (`0 < lo < hi`), with panel edges at `breakpoints`
    /// (those inside the range).
    pub fn new(f_lo_hz: f64, f_hi_hz: f64, breakpoints: &[f64]) -> Self {
        let mut edges: Vec<f64> = breakpoints
            .iter()
            .copied()
            .filter(|&b| b > f_lo_hz && b < f_hi_hz)
            .collect();
        edges.push(f_lo_hz);
        edges.push(f_hi_hz);
        edges.sort_by(|a, b| a.partial_cmp(b).expect("finite breakpoints"));
        edges.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
        let (mut f_hz, mut weight, mut panel) = (Vec::new(), Vec::new(), Vec::new());
        for w in edges.windows(2) {
            let (a, b) = (w[0].ln(), w[1].ln());
            let n = (((b - a) / (LN_10 / 20.0)).ceil() as usize).max(1);
            let h = (b - a) / n as f64;
            for p in 0..n {
                let mid = a + (p as f64 + 0.5) * h;
                for (x, wt) in GL8_X.iter().zip(GL8_W.iter()) {
                    let f = (mid + 0.5 * h * x).exp();
                    f_hz.push(f);
                    weight.push(0.5 * h * wt * f);
                    panel.push((w[0], w[1]));
                }
            }
        }
        SpectralGrid {
            f_hz,
            weight,
            panel,
        }
    }

    /// `∫_{f1}^{f2} g df` from the node values `values` (`f1`, `f2` breakpoints of the grid or
    /// its ends; panels partly outside are left out).
    pub fn integrate(&self, values: &[f64], f1_hz: f64, f2_hz: f64) -> f64 {
        let (lo, hi) = (f1_hz * (1.0 - 1e-12), f2_hz * (1.0 + 1e-12));
        values
            .iter()
            .zip(self.weight.iter())
            .zip(self.panel.iter())
            .filter(|(_, (a, b))| *a >= lo && *b <= hi)
            .map(|((v, w), _)| v * w)
            .sum()
    }

    /// The grid's upper end (Hz): the upper edge of its last panel (above its last node).
    pub fn upper_hz(&self) -> f64 {
        self.panel.last().map_or(0.0, |p| p.1)
    }

    /// `∫ g df` over the whole grid.
    pub fn integrate_all(&self, values: &[f64]) -> f64 {
        values
            .iter()
            .zip(self.weight.iter())
            .map(|(v, w)| v * w)
            .sum()
    }
}

/// Fold `f_hz` into the base band `[0, rate/2]` of a sequence sampled at `rate_hz`.
#[inline]
pub fn fold_frequency(f_hz: f64, rate_hz: f64) -> f64 {
    let r = f_hz.rem_euclid(rate_hz);
    if r > 0.5 * rate_hz { rate_hz - r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_keeps_a_flat_alias_flat_and_the_power() {
        // White S₀ to 1e4 Hz sampled every 10 ms: the folded density is S₀·(1e4/50) on
        // [0, 50] Hz, flat, and the power is kept.
        let breaks: Vec<f64> = (1..200).map(|k| 50.0 * k as f64).collect();
        let g = SpectralGrid::new(1e-6, 1e4, &breaks);
        let s = vec![2.0; g.f_hz.len()];
        let (f, w, p) = fold_to_baseband(&g.f_hz, &g.weight, &s, 0.01);
        let total: f64 = g.weight.iter().zip(&s).map(|(w, s)| w * s).sum();
        let folded: f64 = w.iter().zip(&p).map(|(w, p)| w * p).sum();
        assert!((folded / total - 1.0).abs() < 1e-3, "{folded} vs {total}");
        let want = 2.0 * 1e4 / 50.0;
        for (fi, pi) in f.iter().zip(&p) {
            if *fi > 1e-3 && *fi < 49.0 {
                assert!((pi / want - 1.0).abs() < 0.02, "f {fi}: {pi} vs {want}");
            }
        }
        // ∫P² is that of the flat density (the nearest-node form inflated it).
        let p2: f64 = w.iter().zip(&p).map(|(w, p)| w * p * p).sum();
        assert!((p2 / (want * want * 50.0) - 1.0).abs() < 0.02, "{p2}");
    }

    #[test]
    fn run_variance_of_white_noise_is_band_power_minus_mean() {
        // White S0 over [0, B]: E[V] = S0 B − S0 ∫ sinc² = S0 (B − 1/(2T)) for BT ≫ 1.
        let (s0, b, t) = (2.0, 10.0, 1000.0);
        let s = |_f: f64| s0;
        let v = run_variance(&s, t, b);
        let want = s0 * (b - 1.0 / (2.0 * t));
        assert!((v - want).abs() < 1e-3 * want, "{v} vs {want}");
        // std error: S0² B / T
        let se = run_variance_std_error(&s, t, b);
        let want_se = (s0 * s0 * b / t).sqrt();
        assert!((se - want_se).abs() < 2e-3 * want_se, "{se} vs {want_se}");
        // mean: ∫ S0 sinc²(πfT) df = S0/(2T)
        let sm = run_mean_std_error(&s, t, b);
        assert!((sm * sm - s0 / (2.0 * t)).abs() < 1e-3 * s0 / (2.0 * t));
    }

    #[test]
    fn split_std_error_matches_asymptotic_form_for_fast_signals() {
        // Band-limited white noise 0.5–10 Hz over 1000 s: both forms agree.
        let g = SpectralGrid::new(0.5, 10.0, &[]);
        let s = vec![2.0; g.f_hz.len()];
        let exact = run_variance_std_error_split(&g.f_hz, &g.weight, &s, 1000.0);
        let asym = (4.0 * 9.5 / 1000.0f64).sqrt();
        assert!((exact / asym - 1.0).abs() < 1e-3, "{exact} vs {asym}");
    }

    #[test]
    fn split_std_error_is_exact_for_a_slow_random_phase_line() {
        // A narrow line at f0 with f0·T = 0.7 (a component slower than the run): x = a cos ωt
        // + b sin ωt, a, b ~ N(0, σ²). V̂ = [a b] G [a b]ᵀ with G from time-domain quadrature,
        // Var = 2σ⁴ tr(G²) — an independent reference.
        let (t, f0, sigma2) = (1000.0, 0.7e-3, 3.0);
        let w = 2.0 * PI * f0;
        let n = 200_000;
        let dt = t / n as f64;
        let (mut cc, mut ss, mut cs, mut c1, mut s1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..n {
            let tt = (k as f64 + 0.5) * dt;
            let (c, sn) = ((w * tt).cos(), (w * tt).sin());
            cc += c * c * dt / t;
            ss += sn * sn * dt / t;
            cs += c * sn * dt / t;
            c1 += c * dt / t;
            s1 += sn * dt / t;
        }
        let g = [[cc - c1 * c1, cs - c1 * s1], [cs - c1 * s1, ss - s1 * s1]];
        let tr_g2 = g[0][0] * g[0][0] + 2.0 * g[0][1] * g[1][0] + g[1][1] * g[1][1];
        let want = (2.0 * sigma2 * sigma2 * tr_g2).sqrt();
        // One node carrying the line's whole variance.
        let got = run_variance_std_error_split(&[f0], &[1.0], &[sigma2], t);
        assert!((got / want - 1.0).abs() < 1e-6, "{got} vs {want}");
    }

    #[test]
    fn grid_integrates_power_laws_between_breakpoints() {
        let g = SpectralGrid::new(1e-6, 1e3, &[1e-3, 3.3, 50.0]);
        let v: Vec<f64> = g.f_hz.iter().map(|f| f.powf(-1.7)).collect();
        let exact = |a: f64, b: f64| (b.powf(-0.7) - a.powf(-0.7)) / -0.7;
        for (a, b) in [(1e-6, 1e3), (1e-3, 3.3), (3.3, 50.0)] {
            let got = g.integrate(&v, a, b);
            assert!(
                (got - exact(a, b)).abs() < 1e-11 * exact(a, b),
                "[{a}, {b}]: {got}"
            );
        }
        // The whole grid, from a breakpoint to its upper end (the last panel included).
        let got = g.integrate(&v, 50.0, g.upper_hz());
        assert!(
            (got - exact(50.0, 1e3)).abs() < 1e-11 * exact(50.0, 1e3),
            "{got}"
        );
        assert_eq!(g.upper_hz(), 1e3);
        assert_eq!(fold_frequency(70.0, 100.0), 30.0);
        assert_eq!(fold_frequency(130.0, 100.0), 30.0);
        assert_eq!(fold_frequency(20.0, 100.0), 20.0);
    }

    #[test]
    fn finite_run_weight_series_joins_the_direct_form() {
        let t = 100.0;
        for &f in &[1e-7, 3.17e-6, 3.19e-6, 1e-5, 1e-3] {
            let direct = 1.0 - sinc2(PI * f * t);
            let w = finite_run_weight(f, t);
            assert!(
                (w - direct).abs() <= 1e-9 * w.max(1e-12) + 1e-15,
                "f {f}: {w} vs {direct}"
            );
        }
    }

    #[test]
    fn first_order_lowpass_spectrum_matches_closed_form() {
        // y = x / (1 + τ s), x white S0: S_y = S0 / (1 + (2πfτ)²), ∫ = S0/(4τ).
        let tau = 10.0;
        let lm = LinearModel {
            a: DMatrix::from_element(1, 1, -1.0 / tau),
            b: DMatrix::from_element(1, 1, 1.0 / tau),
            c: DMatrix::from_element(1, 1, 1.0),
            d: DMatrix::zeros(1, 1),
        };
        #[derive(Debug)]
        struct White;
        impl Psd for White {
            fn name(&self) -> &str {
                "white"
            }
            fn unit(&self) -> padsim_spectra::SignalUnit {
                padsim_spectra::SignalUnit {
                    symbol: "u".into(),
                    si_symbol: "u".into(),
                    si_per_unit: 1.0,
                }
            }
            fn value(&self, _f: f64) -> f64 {
                3.0
            }
        }
        let es = ErrorSpectrum::new(
            &lm,
            vec![(
                ChannelInputs {
                    value: 0,
                    rate: None,
                },
                ChannelPsd::new(Arc::new(White)),
            )],
            &[("y".to_string(), 0)],
        );
        let s = |f: f64| es.psd(0, f);
        let ms = log_integral(s, 0.0, f64::INFINITY);
        assert!(
            (ms - 3.0 / (4.0 * tau)).abs() < 1e-6 * 3.0 / (4.0 * tau),
            "{ms}"
        );
        // With the rate column equal to the value column: T = (1 + j2πf)/(1 + j2πfτ).
        let es2 = ErrorSpectrum::new(
            &lm,
            vec![(
                ChannelInputs {
                    value: 0,
                    rate: Some(0),
                },
                ChannelPsd::new(Arc::new(White)),
            )],
            &[("y".to_string(), 0)],
        );
        let f = 0.05;
        let w = 2.0 * PI * f;
        let want = (1.0 + w * w) / (1.0 + (w * tau).powi(2));
        assert!((es2.transfer(0, 0, f).norm_sqr() - want).abs() < 1e-12);
    }
}
