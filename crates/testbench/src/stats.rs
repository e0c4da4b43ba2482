//! Streaming statistics: constant memory whatever the run length; and the normal distribution
//! the tests of those statistics need ([`erfc`], [`normal_two_sided_quantile`]).

/// Running mean, variance (about the running mean) and extremes of a scalar signal, updated one
/// sample at a time with Welford's algorithm (numerically stable; no storage growing with the
/// run).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunningMoments {
    count: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl RunningMoments {
    /// No samples yet.
    pub fn new() -> Self {
        RunningMoments {
            count: 0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Add one sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let d = x - self.mean;
        self.mean += d / self.count as f64;
        self.m2 += d * (x - self.mean);
        if x < self.min {
            self.min = x;
        }
        if x > self.max {
            self.max = x;
        }
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }
    /// Sample mean (0 with no samples).
    pub fn mean(&self) -> f64 {
        self.mean
    }
    /// Variance about the sample mean, `Σ(x − x̄)²/n` (the time average of the squared
    /// deviation, which is what the frequency-domain prediction of a finite run describes).
    pub fn variance(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.m2 / self.count as f64
        }
    }
    /// Square root of [`RunningMoments::variance`].
    pub fn std_dev(&self) -> f64 {
        self.variance().sqrt()
    }
    /// Mean square `Σx²/n`.
    pub fn mean_square(&self) -> f64 {
        self.variance() + self.mean * self.mean
    }
    /// Smallest sample (+∞ with no samples).
    pub fn min(&self) -> f64 {
        self.min
    }
    /// Largest sample (−∞ with no samples).
    pub fn max(&self) -> f64 {
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_two_pass_formulas() {
        let xs: Vec<f64> = (0..1000)
            .map(|i| ((i as f64) * 0.37).sin() * 3.0 + 1e3)
            .collect();
        let mut m = RunningMoments::new();
        for &x in &xs {
            m.push(x);
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        assert!((m.mean() - mean).abs() < 1e-10);
        assert!((m.variance() - var).abs() < 1e-9 * var);
        assert_eq!(m.count(), 1000);
        assert!(m.max() <= 1003.0 && m.min() >= 997.0);
    }

    #[test]
    fn batch_means_error_of_white_noise_matches_theory() {
        // Unit white noise: Var of the sample variance of N samples is 2/N.
        use padsim_random::{StreamSeed, normal_at};
        let n = 160_000u64;
        let mut bm = BatchedMoments::new(n);
        for k in 0..n {
            bm.push(normal_at(StreamSeed::new(3, "white"), k));
        }
        let se = bm.std_error_of_variance();
        let want = (2.0 / n as f64).sqrt();
        // The batch estimate of a standard deviation from BATCHES − 1 degrees of freedom has
        // the relative spread 1/√(2(BATCHES − 1)) (18 % for 16 batches); accept 3σ.
        let tol = 3.0 / (2.0 * (BATCHES - 1) as f64).sqrt();
        assert!(
            (se / want - 1.0).abs() < tol,
            "{se} vs {want} (tolerance {tol})"
        );
        // The mean of N unit samples has standard error 1/√N.
        let se_m = bm.std_error_of_mean();
        let want_m = (1.0 / n as f64).sqrt();
        assert!((se_m / want_m - 1.0).abs() < tol, "{se_m} vs {want_m}");
    }
}

/// Number of batches [`BatchedMoments`] splits a record into.
pub const BATCHES: usize = 16;

/// [`RunningMoments`] of one signal over a whole record and over [`BATCHES`] consecutive
/// batches of it, for batch-means standard errors. Fixed size: pushing never allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchedMoments {
    total: RunningMoments,
    batches: [RunningMoments; BATCHES],
    per_batch: u64,
}

impl BatchedMoments {
    /// For a record of `samples` samples (which sets the batch length; samples beyond it go to
    /// the last batch).
    pub fn new(samples: u64) -> Self {
        BatchedMoments {
            total: RunningMoments::new(),
            batches: [RunningMoments::new(); BATCHES],
            per_batch: (samples / BATCHES as u64).max(1),
        }
    }

    /// Add one sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        let b = ((self.total.count() / self.per_batch) as usize).min(BATCHES - 1);
        self.total.push(x);
        self.batches[b].push(x);
    }

    /// The moments of the whole record.
    pub fn total(&self) -> &RunningMoments {
        &self.total
    }

    /// Batch-means standard error of the variance: the spread of the batch variances over
    /// `√BATCHES`. It cannot see content slower than a batch (each batch variance is about its
    /// own mean), so it is a lower bound for red spectra; runs use it only where no spectrum is
    /// predicted. NaN with fewer than two batches of two samples.
    pub fn std_error_of_variance(&self) -> f64 {
        let mut m = RunningMoments::new();
        for b in &self.batches {
            if b.count() > 1 {
                m.push(b.variance());
            }
        }
        spread_of_mean(&m)
    }

    /// Batch-means standard error of the standard deviation, `σ_V / (2·std)`.
    pub fn std_error_of_std_dev(&self) -> f64 {
        let sd = self.total.std_dev();
        if sd > 0.0 {
            self.std_error_of_variance() / (2.0 * sd)
        } else {
            0.0
        }
    }

    /// Batch-means standard error of the mean.
    pub fn std_error_of_mean(&self) -> f64 {
        let mut m = RunningMoments::new();
        for b in &self.batches {
            if b.count() > 0 {
                m.push(b.mean());
            }
        }
        spread_of_mean(&m)
    }
}

/// The standard error of the mean of the values pushed into `m` (sample variance with n − 1).
fn spread_of_mean(m: &RunningMoments) -> f64 {
    let n = m.count() as f64;
    if n < 2.0 {
        f64::NAN
    } else {
        (m.variance() * n / (n - 1.0) / n).sqrt()
    }
}

/// The complementary error function (W. J. Cody's rational approximations via the
/// Numerical Recipes `erfcc` form; relative error < 1.2e-7 everywhere).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// The `k` with `P(|Z| > k) = p` for a standard normal `Z` (`erfc(k/√2) = p`), `p` in (0, 1):
/// 1.960 for 0.05, 3.891 for 1e-4. By bisection on [`erfc`] (its 1.2e-7 relative error moves
/// `k` by less than 1e-7).
pub fn normal_two_sided_quantile(p: f64) -> f64 {
    assert!(p > 0.0 && p < 1.0, "a probability in (0, 1), got {p}");
    let (mut lo, mut hi) = (0.0f64, 40.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if erfc(mid / std::f64::consts::SQRT_2) > p {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod normal_tests {
    use super::*;

    #[test]
    fn erfc_matches_known_values() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122),
            (1.0, 0.157_299_207),
            (2.0, 0.004_677_735),
            (-1.0, 1.842_700_793),
        ] {
            assert!(
                (erfc(x) - want).abs() < 2e-7 * want.max(1e-3),
                "{x}: {}",
                erfc(x)
            );
        }
    }

    #[test]
    fn two_sided_quantiles_match_the_tables() {
        // Φ⁻¹(1 − p/2) from the standard tables (Abramowitz & Stegun 26.2).
        for (p, want) in [
            (0.05, 1.959_964),
            (0.01, 2.575_829),
            (1e-4, 3.890_592),
            (1e-6, 4.891_638),
        ] {
            let k = normal_two_sided_quantile(p);
            assert!((k - want).abs() < 2e-6 * want, "{p}: {k} vs {want}");
        }
    }
}
