//! Axis layout: scale choice, range, tick positions and labels.
//!
//! A log axis is drawn as a linear axis of `log10(value)`, with ticks chosen here (whole decades,
//! thinned to fit; 1-2-5 within a short span), so the labels are exact powers of ten.

use crate::{Axis, Scale};

/// Decades the data must span for [`Scale::Auto`] to choose a log axis.
const AUTO_LOG_DECADES: f64 = 2.0;
/// Relative padding of a range taken from the data.
const PAD: f64 = 0.04;

/// An axis resolved against its data: whether it is logarithmic, its range in plot coordinates
/// (`log10` of the value on a log axis) and its ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisLayout {
    /// Logarithmic.
    pub log: bool,
    /// Lower end (plot coordinates).
    pub lo: f64,
    /// Upper end (plot coordinates).
    pub hi: f64,
    /// Labelled ticks (plot coordinates).
    pub bold: Vec<f64>,
    /// Unlabelled grid lines (plot coordinates).
    pub light: Vec<f64>,
    /// Labels of a log axis as powers of ten (`10⁻⁵`) rather than decimals.
    superscript: bool,
    /// Decimals of a linear axis's labels.
    decimals: usize,
    /// Labels of a linear axis as `m×10ⁿ` (very large or small values).
    scientific: bool,
}

impl AxisLayout {
    /// Resolve `axis` for `values` (data units; non-finite ones ignored) with at most
    /// `max_labels` labelled ticks. `None` when no value fits (none, or none positive on a log
    /// axis).
    pub fn resolve(axis: &Axis, values: &[f64], max_labels: usize) -> Option<AxisLayout> {
        let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let log = match axis.scale {
            Scale::Log => true,
            Scale::Linear => false,
            Scale::Auto => {
                let (lo, hi) = min_max(&finite)?;
                lo > 0.0 && (hi / lo).log10() >= AUTO_LOG_DECADES
            }
        };
        let max_labels = max_labels.max(2);
        if log {
            let positive: Vec<f64> = finite.iter().copied().filter(|&v| v > 0.0).collect();
            let (lo, hi) = match axis.range {
                Some((a, b)) if a > 0.0 && b > a => (a.log10(), b.log10()),
                _ => {
                    let (a, b) = min_max(&positive)?;
                    let (mut lo, hi) = (a.log10(), b.log10());
                    lo = lo.max(hi - axis.max_decades.max(0.5));
                    pad_log(lo, hi)
                }
            };
            Some(Self::log_ticks(lo, hi, max_labels))
        } else {
            let (lo, hi) = match axis.range {
                Some((a, b)) if b > a => (a, b),
                _ => {
                    let (mut a, mut b) = min_max(&finite)?;
                    if axis.include_zero {
                        a = a.min(0.0);
                        b = b.max(0.0);
                    }
                    pad_linear(a, b, axis.include_zero)
                }
            };
            Some(Self::linear_ticks(lo, hi, max_labels))
        }
    }

    fn log_ticks(lo: f64, hi: f64, max_labels: usize) -> AxisLayout {
        let e0 = (lo - 1e-9).ceil() as i32;
        let e1 = (hi + 1e-9).floor() as i32;
        let n = (e1 - e0 + 1).max(0) as usize;
        let mut bold = Vec::new();
        let mut light = Vec::new();
        let mut superscript = e0 < -3 || e1 > 4;
        if n >= 3 {
            let step = n.div_ceil(max_labels).max(1) as i32;
            // Anchor the labelled decades on multiples of the step (10⁰ labelled if shown).
            let first = e0 + (step - e0.rem_euclid(step)) % step;
            for e in e0..=e1 {
                if (e - first).rem_euclid(step) == 0 {
                    bold.push(e as f64);
                } else {
                    light.push(e as f64);
                }
            }
            if step == 1 && n <= 10 {
                for e in (e0 - 1)..=e1 {
                    for m in 2..=9 {
                        let v = e as f64 + (m as f64).log10();
                        if v > lo && v < hi {
                            light.push(v);
                        }
                    }
                }
            }
        } else {
            // A short span: 1-2-5 (or every digit) per decade, labelled as decimals.
            superscript = false;
            for mantissas in [
                &[1.0, 2.0, 5.0][..],
                &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
            ] {
                bold.clear();
                for e in (e0 - 1)..=(e1 + 1) {
                    for &m in mantissas {
                        let v = e as f64 + f64::log10(m);
                        if v >= lo - 1e-9 && v <= hi + 1e-9 {
                            bold.push(v);
                        }
                    }
                }
                if bold.len() >= 3 {
                    break;
                }
            }
        }
        AxisLayout {
            log: true,
            lo,
            hi,
            bold,
            light,
            superscript,
            decimals: 0,
            scientific: false,
        }
    }

    fn linear_ticks(lo: f64, hi: f64, max_labels: usize) -> AxisLayout {
        let span = hi - lo;
        let raw = span / (max_labels as f64 - 1.0).max(1.0);
        let mag = 10f64.powf(raw.log10().floor());
        let ticks = |s: f64| ((hi / s + 1e-9).floor() - (lo / s - 1e-9).ceil() + 1.0) as usize;
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|&s| ticks(s) <= max_labels)
            .unwrap_or(10.0 * mag);
        let k0 = (lo / step - 1e-9).ceil() as i64;
        let k1 = (hi / step + 1e-9).floor() as i64;
        let bold: Vec<f64> = (k0..=k1).map(|k| k as f64 * step).collect();
        let light: Vec<f64> = (k0 - 1..=k1)
            .map(|k| (k as f64 + 0.5) * step)
            .filter(|&v| v > lo && v < hi)
            .collect();
        let big = lo.abs().max(hi.abs());
        let scientific = !(1e-3..1e5).contains(&big);
        let decimals = if scientific {
            0
        } else {
            (-(step.log10() - 1e-9).floor()).max(0.0) as usize + usize::from(step / mag == 2.5)
        };
        AxisLayout {
            log: false,
            lo,
            hi,
            bold,
            light,
            superscript: false,
            decimals,
            scientific,
        }
    }

    /// A data value in plot coordinates (`None`: not finite, or not positive on a log axis).
    pub fn to_plot(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            None
        } else if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }

    /// Like [`AxisLayout::to_plot`], but a non-positive value on a log axis goes to the axis
    /// floor (the base of a stacked band).
    pub fn to_plot_clamped(&self, v: f64) -> f64 {
        self.to_plot(v).unwrap_or(self.lo).max(self.lo - 1.0)
    }

    /// The label of a tick at `p` (plot coordinates).
    pub fn label(&self, p: f64) -> String {
        if self.log {
            let e = p.round();
            if (p - e).abs() < 1e-6 {
                if self.superscript {
                    format_power_of_ten(e as i32)
                } else {
                    format_linear(10f64.powi(e as i32), (-e).max(0.0) as usize)
                }
            } else {
                let v = 10f64.powf(p);
                let digits = (-(v.log10().floor())).max(0.0) as usize;
                format_linear(v, digits)
            }
        } else if self.scientific {
            format_scientific(p)
        } else {
            format_linear(p, self.decimals)
        }
    }
}

fn min_max(v: &[f64]) -> Option<(f64, f64)> {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// A log range from data (`log10` values): each end rounded out to a whole decade when that
/// adds at most [`SNAP_DECADES`], else padded by a few percent of the span; a point is widened
/// to a decade.
fn pad_log(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span < 1e-9 {
        return (lo - 0.5, hi + 0.5);
    }
    let down = (lo + 1e-9).floor();
    let up = (hi - 1e-9).ceil();
    (
        if lo - down <= SNAP_DECADES {
            down
        } else {
            lo - PAD * span
        },
        if up - hi <= SNAP_DECADES {
            up
        } else {
            hi + PAD * span
        },
    )
}

/// How far (decades) the end of a log range is moved out to meet a whole decade.
const SNAP_DECADES: f64 = 0.35;

fn pad_linear(lo: f64, hi: f64, from_zero: bool) -> (f64, f64) {
    let span = hi - lo;
    if span <= 0.0 {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    let lo2 = if from_zero && lo == 0.0 {
        0.0
    } else {
        lo - PAD * span
    };
    let hi2 = if from_zero && hi == 0.0 {
        0.0
    } else {
        hi + PAD * span
    };
    (lo2, hi2)
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10ⁿ` with a superscript exponent (`10⁻⁵`, `10⁰`, `10¹²`).
pub fn format_power_of_ten(e: i32) -> String {
    let mut s = String::from("10");
    if e < 0 {
        s.push('⁻');
    }
    for d in e.unsigned_abs().to_string().chars() {
        s.push(SUPERSCRIPT[d.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// `v` with `decimals` decimals, trailing zeros after the point removed (`0.50` → `0.5`),
/// and no `-0`.
pub fn format_linear(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" { "0".to_string() } else { s }
}

/// `m×10ⁿ` with up to three significant digits (`0` for zero).
fn format_scientific(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    let m = v / 10f64.powi(e);
    let ms = format_linear(m, 2);
    if ms == "1" {
        format_power_of_ten(e)
    } else if ms == "-1" {
        format!("-{}", format_power_of_ten(e))
    } else {
        format!("{ms}×{}", format_power_of_ten(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_scale_is_log_over_two_decades_of_positive_values() {
        let a = Axis::new("f", "Hz");
        assert!(AxisLayout::resolve(&a, &[1e-5, 50.0], 10).unwrap().log);
        assert!(!AxisLayout::resolve(&a, &[1.0, 50.0], 10).unwrap().log);
        assert!(!AxisLayout::resolve(&a, &[-1.0, 500.0], 10).unwrap().log);
        assert!(AxisLayout::resolve(&a, &[], 10).is_none());
        assert!(AxisLayout::resolve(&a.clone().log(), &[-1.0, 0.0], 10).is_none());
    }

    #[test]
    fn log_ticks_are_whole_decades_thinned_to_fit() {
        let a = Axis::new("f", "Hz").log();
        let l = AxisLayout::resolve(&a, &[1.2e-5, 50.0], 10).unwrap();
        assert_eq!((l.lo, l.hi), (-5.0, 2.0));
        assert_eq!(l.bold, vec![-5.0, -4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0]);
        assert_eq!(l.label(-5.0), "10⁻⁵");
        assert_eq!(l.label(0.0), "10⁰");
        let wide = AxisLayout::resolve(&a.clone().max_decades(30.0), &[1e-20, 1.0], 6).unwrap();
        assert!(
            wide.bold.len() <= 6 && wide.bold.contains(&0.0),
            "{:?}",
            wide.bold
        );
        // capped at max_decades below the top
        let capped = AxisLayout::resolve(&a, &[1e-30, 1.0], 8).unwrap();
        assert_eq!(capped.lo, -12.0);
        // a narrow span gets decimal 1-2-5 labels
        let narrow = AxisLayout::resolve(&a, &[0.3, 2.0], 8).unwrap();
        let labels: Vec<String> = narrow.bold.iter().map(|&p| narrow.label(p)).collect();
        assert_eq!(labels, vec!["0.5", "1", "2"]);
        let plain = AxisLayout::resolve(&a, &[0.01, 100.0], 8).unwrap();
        assert_eq!(plain.label(-2.0), "0.01");
        assert_eq!(plain.label(2.0), "100");
    }

    #[test]
    fn linear_ticks_are_round_numbers() {
        let a = Axis::new("x", "").linear().from_zero();
        let l = AxisLayout::resolve(&a, &[0.0, 7.3], 8).unwrap();
        assert_eq!(l.lo, 0.0);
        assert_eq!(l.bold, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(l.label(3.0), "3");
        let s = AxisLayout::resolve(&Axis::new("x", ""), &[0.0, 0.00042], 6).unwrap();
        assert_eq!(s.label(0.0002), "2×10⁻⁴");
        assert_eq!(format_linear(-0.0, 2), "0");
        assert_eq!(format_linear(2.50, 2), "2.5");
    }
}
