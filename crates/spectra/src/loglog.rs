//! Piecewise power-law PSD models (straight lines on log-log axes) with exact integrals.
//!
//! On a segment `[f_a, f_b]` the model is `S(f) = S_a·(f/f_a)^s`. Multiplied by a power weight
//! `f^k` it integrates in closed form:
//!
//! `∫_a^b S_a (f/f_a)^s f^k df = S_a·a^(k+1)·expm1(p·ln(b/a))/p`, `p = s + k + 1`,
//!
//! which tends to `S_a·a^(k+1)·ln(b/a)` as `p → 0` (the logarithmic case) and is evaluated
//! without cancellation through `expm1` for any `p`. Below the first point and above the last the
//! model continues as a power law of a given slope (or as zero, see [`Extrapolation`]); an
//! integral reaching `0` or `∞` through a power law that does not converge is `f64::INFINITY`.

use crate::error::SpectraError;
use crate::integrate::log_integral;
use crate::psd::{Psd, SignalUnit};

/// How a [`PiecewiseLogLog`] continues outside its first and last points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Extrapolation {
    /// The PSD is zero outside the points.
    Zero,
    /// The PSD continues as `S_end·(f/f_end)^slope` (slope `0.0`: flat).
    PowerLaw {
        /// Log-log slope (d ln S / d ln f).
        slope: f64,
    },
}

/// One power-law piece `S(f) = value_at_lo·(f/f_lo_hz)^slope` on `[f_lo_hz, f_hi_hz]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerLawSegment {
    /// Lower edge (Hz).
    pub f_lo_hz: f64,
    /// Upper edge (Hz).
    pub f_hi_hz: f64,
    /// `S(f_lo_hz)` in unit²/Hz.
    pub value_at_lo: f64,
    /// Log-log slope.
    pub slope: f64,
}

impl PowerLawSegment {
    /// `S(f)` from this segment's law (also used outside its edges).
    pub fn value(&self, f_hz: f64) -> f64 {
        self.value_at_lo * (f_hz / self.f_lo_hz).powf(self.slope)
    }

    /// `S(f_hi_hz)`.
    pub fn value_at_hi(&self) -> f64 {
        self.value(self.f_hi_hz)
    }
}

/// The log-log slope between two points `(f, value)`: `ln(v₁/v₀)/ln(f₁/f₀)`, or in
/// logarithms where a ratio overflows or underflows (values 400 decades apart).
fn log_slope(p0: (f64, f64), p1: (f64, f64)) -> f64 {
    let direct = (p1.1 / p0.1).ln() / (p1.0 / p0.0).ln();
    if direct.is_finite() {
        direct
    } else {
        (p1.1.ln() - p0.1.ln()) / (p1.0.ln() - p0.0.ln())
    }
}

/// `∫_a^b v0·(f/f0)^s·f^k df` for `0 <= a < b <= ∞` (closed form; `∞` if divergent).
pub fn power_law_integral(v0: f64, f0: f64, s: f64, k: f64, a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() || b <= a || v0 == 0.0 {
        return 0.0;
    }
    let p = s + k + 1.0;
    if a <= 0.0 {
        // ∫_0^b: converges only for p > 0.
        if p <= 0.0 {
            return f64::INFINITY;
        }
        if b.is_infinite() {
            return f64::INFINITY;
        }
        return v0 * (b / f0).powf(s) * b.powf(k + 1.0) / p;
    }
    if b.is_infinite() {
        if p >= 0.0 {
            return f64::INFINITY;
        }
        return v0 * (a / f0).powf(s) * a.powf(k + 1.0) / (-p);
    }
    let l = (b / a).ln();
    let g = if p == 0.0 { l } else { (p * l).exp_m1() / p };
    let direct = v0 * (a / f0).powf(s) * a.powf(k + 1.0) * g;
    if direct.is_finite() {
        return direct;
    }
    // A steep law over many decades: a factor alone overflows or underflows (`0·∞`) where the
    // integral does not. The same integral in logarithms, from the end where the integrand is
    // largest, `S(x)·x^(k+1)·(1 − e^(−|p|l))/|p|`: infinite only if the integral is.
    let (x, factor) = if p > 0.0 {
        (b, -(-p * l).exp_m1() / p)
    } else if p < 0.0 {
        (a, (p * l).exp_m1() / p)
    } else {
        (a, l)
    };
    let ln = v0.abs().ln() + s * (x / f0).ln() + (k + 1.0) * x.ln() + factor.ln();
    v0.signum() * ln.exp()
}

/// A PSD that is a straight line on log-log axes between points, with power-law (or zero)
/// extrapolation below the first and above the last point, and exact band integrals and exact
/// power-weighted integrals `∫ S·f^k` (see the module doc for the closed form).
///
/// Built from `(f_hz, value)` points with [`PiecewiseLogLog::new`], or from contiguous power-law
/// segments that need not join continuously with [`PiecewiseLogLog::from_segments`] (Peterson's
/// models are given that way).
///
/// ```
/// use padsim_spectra::{PiecewiseLogLog, Psd, SignalUnit};
/// // white 1e-8 g²/Hz from 1 to 10 Hz, falling as f^-2 above, flat below
/// let psd = PiecewiseLogLog::new("demo", SignalUnit::g(), &[(1.0, 1e-8), (10.0, 1e-8)], 0.0, -2.0)?;
/// assert_eq!(psd.value(100.0), 1e-10);
/// // ∫_0^∞ = 1e-8·1 + 1e-8·9 + 1e-8·10 = 2e-7 g²
/// assert!((psd.band_integral(0.0, f64::INFINITY) - 2e-7).abs() < 1e-21);
/// # Ok::<(), padsim_spectra::SpectraError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLogLog {
    name: String,
    unit: SignalUnit,
    /// Interior segments, contiguous and increasing; may be empty (a single point).
    segments: Vec<PowerLawSegment>,
    first: (f64, f64),
    last: (f64, f64),
    below: Extrapolation,
    above: Extrapolation,
}

fn check_slope(model: &str, index: usize, e: Extrapolation) -> Result<(), SpectraError> {
    if let Extrapolation::PowerLaw { slope } = e
        && !slope.is_finite()
    {
        return Err(SpectraError::NonFinite {
            model: model.to_string(),
            index,
            what: "slope",
            value: slope,
        });
    }
    Ok(())
}

impl PiecewiseLogLog {
    /// A model through `points` (`f_hz` strictly increasing and > 0, values > 0, all finite, at
    /// least one point), continuing as `S ∝ f^slope_below` below the first point and
    /// `S ∝ f^slope_above` above the last.
    pub fn new(
        name: &str,
        unit: SignalUnit,
        points: &[(f64, f64)],
        slope_below: f64,
        slope_above: f64,
    ) -> Result<Self, SpectraError> {
        Self::with_extrapolation(
            name,
            unit,
            points,
            Extrapolation::PowerLaw { slope: slope_below },
            Extrapolation::PowerLaw { slope: slope_above },
        )
    }

    /// As [`PiecewiseLogLog::new`] with any [`Extrapolation`] on each side.
    pub fn with_extrapolation(
        name: &str,
        unit: SignalUnit,
        points: &[(f64, f64)],
        below: Extrapolation,
        above: Extrapolation,
    ) -> Result<Self, SpectraError> {
        let model = name.to_string();
        if points.is_empty() {
            return Err(SpectraError::NoPoints { model });
        }
        for (i, &(f, v)) in points.iter().enumerate() {
            if !f.is_finite() {
                return Err(SpectraError::NonFinite {
                    model,
                    index: i,
                    what: "frequency",
                    value: f,
                });
            }
            if !v.is_finite() {
                return Err(SpectraError::NonFinite {
                    model,
                    index: i,
                    what: "value",
                    value: v,
                });
            }
            if f <= 0.0 {
                return Err(SpectraError::NonPositiveFrequency {
                    model,
                    index: i,
                    f_hz: f,
                });
            }
            if v <= 0.0 {
                return Err(SpectraError::NonPositiveValue {
                    model,
                    index: i,
                    value: v,
                });
            }
            if i > 0 && f <= points[i - 1].0 {
                return Err(SpectraError::NonIncreasingFrequency {
                    model,
                    index: i,
                    f_hz: f,
                    prev_hz: points[i - 1].0,
                });
            }
        }
        check_slope(name, 0, below)?;
        check_slope(name, points.len() - 1, above)?;
        let segments = points
            .windows(2)
            .map(|w| PowerLawSegment {
                f_lo_hz: w[0].0,
                f_hi_hz: w[1].0,
                value_at_lo: w[0].1,
                slope: log_slope(w[0], w[1]),
            })
            .collect();
        Ok(Self {
            name: model,
            unit,
            segments,
            first: points[0],
            last: points[points.len() - 1],
            below,
            above,
        })
    }

    /// A model from contiguous power-law segments (`segments[i].f_hi_hz ==
    /// segments[i+1].f_lo_hz`), which need not join continuously. Extrapolation below starts
    /// from the first segment's lower-edge value and above from the last segment's upper-edge
    /// value.
    pub fn from_segments(
        name: &str,
        unit: SignalUnit,
        segments: &[PowerLawSegment],
        below: Extrapolation,
        above: Extrapolation,
    ) -> Result<Self, SpectraError> {
        let model = name.to_string();
        if segments.is_empty() {
            return Err(SpectraError::NoPoints { model });
        }
        for (i, s) in segments.iter().enumerate() {
            for (what, value) in [
                ("frequency", s.f_lo_hz),
                ("frequency", s.f_hi_hz),
                ("value", s.value_at_lo),
                ("slope", s.slope),
            ] {
                if !value.is_finite() {
                    return Err(SpectraError::NonFinite {
                        model,
                        index: i,
                        what,
                        value,
                    });
                }
            }
            if s.f_lo_hz <= 0.0 {
                return Err(SpectraError::NonPositiveFrequency {
                    model,
                    index: i,
                    f_hz: s.f_lo_hz,
                });
            }
            if s.f_hi_hz <= s.f_lo_hz {
                return Err(SpectraError::NonIncreasingFrequency {
                    model,
                    index: i,
                    f_hz: s.f_hi_hz,
                    prev_hz: s.f_lo_hz,
                });
            }
            if s.value_at_lo <= 0.0 {
                return Err(SpectraError::NonPositiveValue {
                    model,
                    index: i,
                    value: s.value_at_lo,
                });
            }
            if i > 0 && s.f_lo_hz != segments[i - 1].f_hi_hz {
                return Err(SpectraError::NonContiguousSegments {
                    model,
                    index: i,
                    prev_index: i - 1,
                    f_lo_hz: s.f_lo_hz,
                    prev_hi_hz: segments[i - 1].f_hi_hz,
                });
            }
        }
        check_slope(name, 0, below)?;
        check_slope(name, segments.len() - 1, above)?;
        let first = (segments[0].f_lo_hz, segments[0].value_at_lo);
        let l = segments[segments.len() - 1];
        Ok(Self {
            name: model,
            unit,
            segments: segments.to_vec(),
            first,
            last: (l.f_hi_hz, l.value_at_hi()),
            below,
            above,
        })
    }

    /// The same model under another name.
    pub fn renamed(mut self, name: &str) -> Self {
        self.name = name.to_string();
        self
    }

    /// The interior segments (empty for a single-point model).
    pub fn segments(&self) -> &[PowerLawSegment] {
        &self.segments
    }

    /// The extrapolation below the first point.
    pub fn below(&self) -> Extrapolation {
        self.below
    }

    /// The extrapolation above the last point.
    pub fn above(&self) -> Extrapolation {
        self.above
    }

    /// The first and last points `(f_hz, value)`.
    pub fn span(&self) -> ((f64, f64), (f64, f64)) {
        (self.first, self.last)
    }

    /// `factor·f^power·S(f)` as a new piecewise model (exact: a power law times a power law).
    /// Errors unless `factor` is finite and > 0 and `power` is finite.
    pub fn times_power(
        &self,
        name: &str,
        unit: SignalUnit,
        factor: f64,
        power: f64,
    ) -> Result<Self, SpectraError> {
        let bad = |parameter: &'static str, value: f64, expected: &'static str| {
            SpectraError::BadParameter {
                estimator: "PiecewiseLogLog::times_power",
                parameter,
                value: value.to_string(),
                expected,
            }
        };
        if !(factor.is_finite() && factor > 0.0) {
            return Err(bad("factor", factor, "a finite factor > 0"));
        }
        if !power.is_finite() {
            return Err(bad("power", power, "a finite exponent"));
        }
        let scale = |f: f64, v: f64| v * factor * f.powf(power);
        let bump = |e: Extrapolation| match e {
            Extrapolation::Zero => Extrapolation::Zero,
            Extrapolation::PowerLaw { slope } => Extrapolation::PowerLaw {
                slope: slope + power,
            },
        };
        Ok(Self {
            name: name.to_string(),
            unit,
            segments: self
                .segments
                .iter()
                .map(|s| PowerLawSegment {
                    f_lo_hz: s.f_lo_hz,
                    f_hi_hz: s.f_hi_hz,
                    value_at_lo: scale(s.f_lo_hz, s.value_at_lo),
                    slope: s.slope + power,
                })
                .collect(),
            first: (self.first.0, scale(self.first.0, self.first.1)),
            last: (self.last.0, scale(self.last.0, self.last.1)),
            below: bump(self.below),
            above: bump(self.above),
        })
    }

    /// Calls `visit(v0, f0, slope, a, b)` for every power-law piece overlapping `[f1, f2]`,
    /// clipped to it (`a` may be 0, `b` may be ∞).
    fn for_pieces(&self, f1: f64, f2: f64, mut visit: impl FnMut(f64, f64, f64, f64, f64)) {
        let f1 = f1.max(0.0);
        if f1.is_nan() || f2.is_nan() || f2 <= f1 {
            return;
        }
        if let Extrapolation::PowerLaw { slope } = self.below
            && f1 < self.first.0
        {
            visit(self.first.1, self.first.0, slope, f1, f2.min(self.first.0));
        }
        for s in &self.segments {
            let a = f1.max(s.f_lo_hz);
            let b = f2.min(s.f_hi_hz);
            if b > a {
                visit(s.value_at_lo, s.f_lo_hz, s.slope, a, b);
            }
        }
        if let Extrapolation::PowerLaw { slope } = self.above
            && f2 > self.last.0
        {
            visit(self.last.1, self.last.0, slope, f1.max(self.last.0), f2);
        }
    }
}

impl Psd for PiecewiseLogLog {
    fn name(&self) -> &str {
        &self.name
    }

    fn unit(&self) -> SignalUnit {
        self.unit.clone()
    }

    fn value(&self, f_hz: f64) -> f64 {
        if f_hz.is_nan() {
            return f64::NAN;
        }
        if f_hz < self.first.0 {
            return match self.below {
                Extrapolation::Zero => 0.0,
                Extrapolation::PowerLaw { slope } => {
                    self.first.1 * (f_hz.max(0.0) / self.first.0).powf(slope)
                }
            };
        }
        if f_hz > self.last.0 {
            return match self.above {
                Extrapolation::Zero => 0.0,
                Extrapolation::PowerLaw { slope } => self.last.1 * (f_hz / self.last.0).powf(slope),
            };
        }
        if self.segments.is_empty() {
            return self.first.1;
        }
        if f_hz == self.last.0 {
            return self.last.1;
        }
        // The segment with the smallest f_hi >= f: at an interior edge the left-hand segment's
        // law (Peterson's `P_i <= P < P_i+1` convention, in frequency); where the model is
        // continuous there, the point's own value is returned exactly.
        let i = self
            .segments
            .partition_point(|s| s.f_hi_hz < f_hz)
            .min(self.segments.len() - 1);
        let seg = &self.segments[i];
        if f_hz == seg.f_hi_hz
            && let Some(next) = self.segments.get(i + 1)
        {
            let left = seg.value_at_hi();
            if (next.value_at_lo / left - 1.0).abs() < 1e-9 {
                return next.value_at_lo;
            }
            return left;
        }
        self.segments[i].value(f_hz)
    }

    fn band_integral(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        self.power_weighted_integral(0.0, f1_hz, f2_hz)
    }

    fn power_weighted_integral(&self, k: f64, f1_hz: f64, f2_hz: f64) -> f64 {
        let mut sum = 0.0;
        self.for_pieces(f1_hz, f2_hz, |v0, f0, s, a, b| {
            sum += power_law_integral(v0, f0, s, k, a, b);
        });
        sum
    }

    /// Numerical (8-point Gauss–Legendre per 1/20 decade, see [`crate::integrate`]) but split at
    /// every breakpoint, so each panel sees a smooth integrand.
    fn weighted_integral(&self, w: &dyn Fn(f64) -> f64, f1_hz: f64, f2_hz: f64) -> f64 {
        let mut sum = 0.0;
        self.for_pieces(f1_hz, f2_hz, |v0, f0, s, a, b| {
            sum += log_integral(|f| v0 * (f / f0).powf(s) * w(f), a, b);
        });
        sum
    }

    fn breakpoints_hz(&self) -> Vec<f64> {
        let mut v: Vec<f64> = std::iter::once(self.first.0)
            .chain(self.segments.iter().map(|s| s.f_hi_hz))
            .collect();
        v.dedup();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steep_law_over_many_decades_integrates_to_its_finite_value() {
        // 1.1e-46 → 1.2e-21 Hz, 1.2e-119 → 2.9e284: a slope of 16.1 over 25 decades (found by
        // the table property test: the closed form was 0·∞ = NaN).
        let (a, b, va, vb): (f64, f64, f64, f64) = (
            1.1005633268902275e-46,
            1.220953594233326e-21,
            1.234624900084918e-119,
            2.9097779262080753e284,
        );
        let s = (vb.ln() - va.ln()) / (b.ln() - a.ln());
        let got = power_law_integral(va, a, s, 0.0, a, b);
        // ∫ = (b·S(b) − a·S(a))/(s + 1), the a-term negligible.
        let want = b * vb / (s + 1.0);
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
        // Seen from the other end, and with f^k weights.
        let got_b = power_law_integral(vb, b, s, 0.0, a, b);
        assert!((got_b / want - 1.0).abs() < 1e-12, "{got_b} vs {want}");
        let w2 = power_law_integral(va, a, s, 2.0, a, b);
        let want2 = b.powi(3) * vb / (s + 3.0);
        assert!((w2 / want2 - 1.0).abs() < 1e-12, "{w2} vs {want2}");
    }

    fn demo() -> PiecewiseLogLog {
        PiecewiseLogLog::new(
            "demo",
            SignalUnit::g(),
            &[
                (0.01, 1e-15),
                (0.1, 1e-11),
                (10f64.sqrt(), 1e-8),
                (25.0, 1e-8),
            ],
            0.0,
            -3.33,
        )
        .unwrap()
    }

    #[test]
    fn values_interpolate_log_log_and_extrapolate() {
        let p = demo();
        assert_eq!(p.value(1e-6), 1e-15);
        assert!((p.value(0.0316227766) / 1e-13 - 1.0).abs() < 1e-9);
        assert!((p.value(1.0) / 1e-9 - 1.0).abs() < 1e-12);
        assert!((p.value(250.0) / (1e-8 * 10f64.powf(-3.33)) - 1.0).abs() < 1e-12);
        assert_eq!(p.value(0.1), 1e-11);
    }

    #[test]
    fn exact_integrals_match_numerical_quadrature() {
        let p = demo();
        for &k in &[-4.0, -2.0, -1.0, 0.0, 1.0, 2.0] {
            for &(a, b) in &[(1e-4, 0.05), (0.02, 3.0), (0.5, 1000.0), (0.1, 0.1000001)] {
                let exact = p.power_weighted_integral(k, a, b);
                // independent check: Gauss–Legendre quadrature split at the breakpoints
                let num = p.weighted_integral(&|f| f.powf(k), a, b);
                assert!(
                    ((exact - num) / exact).abs() < 1e-9,
                    "k {k} [{a},{b}]: {exact} vs {num}"
                );
            }
        }
    }

    #[test]
    fn log_case_and_divergences() {
        // S = 1/f from 1 to 10 (slope -1), k = 0: ln 10.
        let p = PiecewiseLogLog::new(
            "inv",
            SignalUnit::g(),
            &[(1.0, 1.0), (10.0, 0.1)],
            0.0,
            -2.0,
        )
        .unwrap();
        assert!((p.band_integral(1.0, 10.0) - 10f64.ln()).abs() < 1e-14);
        // flat below: ∫_0^1 1 df = 1; above 10: 0.1·10/1 = 1
        assert!((p.band_integral(0.0, f64::INFINITY) - (2.0 + 10f64.ln())).abs() < 1e-13);
        // weight f^-2 diverges at 0 with a flat floor
        assert_eq!(p.power_weighted_integral(-2.0, 0.0, 1.0), f64::INFINITY);
        // weight f^1 diverges at infinity with slope -2
        assert_eq!(
            p.power_weighted_integral(1.0, 10.0, f64::INFINITY),
            f64::INFINITY
        );
        // and f^0.5 converges: 0.1·10^2.5·... check numerically
        let exact = p.power_weighted_integral(0.5, 10.0, f64::INFINITY);
        let want = 0.1 * 10f64.powf(1.5) / 0.5;
        assert!((exact / want - 1.0).abs() < 1e-13);
    }

    #[test]
    fn single_point_model() {
        let p = PiecewiseLogLog::new("one", SignalUnit::g(), &[(1.0, 2.0)], 0.0, -2.0).unwrap();
        assert_eq!(p.value(0.5), 2.0);
        assert_eq!(p.value(2.0), 0.5);
        assert!((p.band_integral(0.0, f64::INFINITY) - 4.0).abs() < 1e-14);
    }

    #[test]
    fn zero_extrapolation() {
        let p = PiecewiseLogLog::with_extrapolation(
            "t",
            SignalUnit::g(),
            &[(1.0, 1.0), (2.0, 1.0)],
            Extrapolation::Zero,
            Extrapolation::Zero,
        )
        .unwrap();
        assert_eq!(p.value(0.5), 0.0);
        assert_eq!(p.value(3.0), 0.0);
        assert!((p.band_integral(0.0, f64::INFINITY) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn times_power_is_exact() {
        let p = demo();
        let q = p.times_power("q", SignalUnit::g(), 3.0, -4.0).unwrap();
        for &f in &[1e-3, 0.05, 1.0, 20.0, 300.0] {
            assert!((q.value(f) / (3.0 * f.powi(-4) * p.value(f)) - 1.0).abs() < 1e-12);
        }
        let a = q.band_integral(1.0, 100.0);
        let b = 3.0 * p.power_weighted_integral(-4.0, 1.0, 100.0);
        assert!((a / b - 1.0).abs() < 1e-13);
        for (factor, power, param) in [
            (0.0, 1.0, "factor"),
            (f64::NAN, 1.0, "factor"),
            (1.0, f64::INFINITY, "power"),
        ] {
            let e = p
                .times_power("q", SignalUnit::g(), factor, power)
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("'{param}'")), "{e}");
        }
    }

    #[test]
    fn validation_errors_name_the_point() {
        let u = SignalUnit::g;
        let e = PiecewiseLogLog::new("m", u(), &[], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NoPoints { .. }));
        let e = PiecewiseLogLog::new("m", u(), &[(1.0, 1.0), (1.0, 2.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(
            e,
            SpectraError::NonIncreasingFrequency { index: 1, .. }
        ));
        assert!(e.to_string().contains("strictly increasing"), "{e}");
        let e = PiecewiseLogLog::new("m", u(), &[(1.0, 1.0), (2.0, 0.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NonPositiveValue { index: 1, .. }));
        let e = PiecewiseLogLog::new("m", u(), &[(1.0, -1.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NonPositiveValue { index: 0, .. }));
        let e = PiecewiseLogLog::new("m", u(), &[(0.0, 1.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NonPositiveFrequency { .. }));
        let e = PiecewiseLogLog::new("m", u(), &[(f64::NAN, 1.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(
            e,
            SpectraError::NonFinite {
                what: "frequency",
                ..
            }
        ));
        let e = PiecewiseLogLog::new("m", u(), &[(1.0, f64::INFINITY)], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NonFinite { what: "value", .. }));
        let e = PiecewiseLogLog::new("m", u(), &[(1.0, 1.0)], f64::NAN, 0.0).unwrap_err();
        assert!(matches!(e, SpectraError::NonFinite { what: "slope", .. }));
        assert!(e.to_string().contains("'m'"));
        // segments with a gap or an overlap
        let seg = |lo: f64, hi: f64| PowerLawSegment {
            f_lo_hz: lo,
            f_hi_hz: hi,
            value_at_lo: 1.0,
            slope: 0.0,
        };
        let z = Extrapolation::Zero;
        for segs in [
            [seg(1.0, 2.0), seg(3.0, 4.0)],
            [seg(1.0, 3.0), seg(2.0, 4.0)],
        ] {
            let e = PiecewiseLogLog::from_segments("s", u(), &segs, z, z).unwrap_err();
            assert!(
                matches!(e, SpectraError::NonContiguousSegments { index: 1, .. }),
                "{e}"
            );
            assert!(e.to_string().contains("contiguous"), "{e}");
        }
        let e = PiecewiseLogLog::from_segments("s", u(), &[seg(2.0, 1.0)], z, z).unwrap_err();
        assert!(matches!(
            e,
            SpectraError::NonIncreasingFrequency { index: 0, .. }
        ));
        assert!(
            PiecewiseLogLog::from_segments("s", u(), &[seg(1.0, 2.0), seg(2.0, 3.0)], z, z).is_ok()
        );
    }
}
