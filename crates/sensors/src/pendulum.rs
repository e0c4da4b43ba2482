//! Pendulous sensors built on the note's eq. 37: the gravity-restrained pendulum accelerometer
//! (eqs. 37–38), the actively restrained pendulum with integral restraint (eqs. 39–43), the
//! pendulous electronic level (the "Talyval", ~5 Hz) and the damped pendulum of Figure 13.
//!
//! All four share the same mechanics. With θ₀ the case's tilt from the true vertical, ψ the
//! pendulum's angle from the true vertical and θ = θ₀ − ψ the case's angle from the pendulum (the
//! reading), eq. 37 is
//! ```text
//! I·θ̈ + c_d·θ̇ + mgl·θ = I·θ̈₀ + mgl·θ₀ + ml·a        ωn² = mgl/I,  2βωn = c_d/I
//! ```
//! with `a` the horizontal acceleration along the sensitive axis, signed so that `a = g·θ₀` reads
//! like the tilt θ₀. To avoid an input derivative the blocks integrate `z = θ − θ₀ = −ψ`:
//! `z̈ = −ωn²·z − 2βωn·ż − 2βωn·θ̇₀ + ωn²·a/g`, so the inputs are `tilt` θ₀ (rad), `tilt_rate`
//! θ̇₀ (rad/s, the case's angular rate about the pendulum axis; it must be the derivative of
//! `tilt`) and `accel` a (m/s²). Every block here is linear and returns its exact linear model.
//! None has a noise term: each is a [`NoisySensor`] with no terms, so [`crate::add_noisy`] adds it
//! like any other sensor.

use nalgebra::DMatrix;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use serde::{Deserialize, Serialize};

use crate::disturbance::{NoisySensor, SensorNoise};
use crate::error::{Check, SensorError};
use crate::units::G_STANDARD_M_PER_S2;

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// The mechanics of eq. 37 shared by [`GravityPendulum`], [`PendulousLevel`] and
/// [`DampedPendulum`].
#[derive(Clone, Debug, PartialEq)]
struct PendulumCore {
    natural_freq_hz: f64,
    damping_ratio: f64,
}

impl PendulumCore {
    fn check(&self, sensor: &'static str) -> Result<(), SensorError> {
        let c = Check { sensor };
        c.positive("natural_freq_hz", self.natural_freq_hz)?;
        c.non_negative("damping_ratio", self.damping_ratio)?;
        Ok(())
    }

    /// The state matrix and input matrix rows of eq. 37 in `[z, ż]`.
    fn ab(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let wn = TAU * self.natural_freq_hz;
        let b2 = 2.0 * self.damping_ratio * wn;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -b2]);
        let b = DMatrix::from_row_slice(
            2,
            3,
            &[0.0, 0.0, 0.0, 0.0, -b2, wn * wn / G_STANDARD_M_PER_S2],
        );
        (a, b)
    }

    #[inline]
    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let wn = TAU * self.natural_freq_hz;
        let b2 = 2.0 * self.damping_ratio * wn;
        let (z, zd) = (cx.xc[0], cx.xc[1]);
        dx[0] = zd;
        dx[1] = -wn * wn * z - b2 * zd - b2 * cx.u(1) + wn * wn * cx.u(2) / G_STANDARD_M_PER_S2;
    }
}

fn pendulum_inputs() -> Vec<PortSpec> {
    vec![
        PortSpec::scalar("tilt", "rad"),
        PortSpec::scalar("tilt_rate", "rad/s"),
        PortSpec::scalar("accel", "m/s^2"),
    ]
}

macro_rules! pendulum_params_type {
    ($name:ident, $sensor:literal, $fn_hz:expr, $beta:expr, $doc:literal) => {
        #[doc = $doc]
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            /// Natural frequency `ωn/2π = √(mgl/I)/2π` (Hz).
            pub natural_freq_hz: f64,
            /// Damping ratio β (ratio of damping to critical), ≥ 0.
            pub damping_ratio: f64,
        }

        impl Default for $name {
            fn default() -> Self {
                $name {
                    natural_freq_hz: $fn_hz,
                    damping_ratio: $beta,
                }
            }
        }

        impl $name {
            /// Check every field; the error names the first bad one.
            pub fn validate(&self) -> Result<(), SensorError> {
                self.core().check($sensor)
            }

            fn core(&self) -> PendulumCore {
                PendulumCore {
                    natural_freq_hz: self.natural_freq_hz,
                    damping_ratio: self.damping_ratio,
                }
            }
        }
    };
}

pendulum_params_type!(
    GravityPendulumParams,
    "GravityPendulum",
    10.0,
    0.5,
    "Parameters of a [`GravityPendulum`]. Defaults: 10 Hz (assumed: the note gives no value), \
     β = 0.5 (the damping of the note's eq. 42 example)."
);
pendulum_params_type!(
    PendulousLevelParams,
    "PendulousLevel",
    5.0,
    0.7,
    "Parameters of a [`PendulousLevel`]. Defaults: 5 Hz (the note: \"an electronic pendulous \
     level with a natural frequency near 5 cps\", Section I), β = 0.7 (assumed: the note gives none; \
     a near-critically damped level)."
);
pendulum_params_type!(
    DampedPendulumParams,
    "DampedPendulum",
    1.0,
    0.5,
    "Parameters of a [`DampedPendulum`]. Defaults: 1 Hz and β = 0.5 (assumed: Figure 13 gives no \
     numbers)."
);

macro_rules! pendulum_block {
    ($block:ident, $params:ident, $out:literal, $unit:literal, $scale:expr, $doc:literal) => {
        #[doc = $doc]
        #[derive(Clone, Debug)]
        pub struct $block {
            params: $params,
            core: PendulumCore,
        }

        impl $block {
            /// The block from validated parameters.
            pub fn new(params: $params) -> Result<Self, SensorError> {
                params.validate()?;
                Ok($block {
                    core: params.core(),
                    params,
                })
            }

            /// The parameters.
            pub fn params(&self) -> &$params {
                &self.params
            }

            /// Output scale applied to θ = θ₀ − ψ.
            const SCALE: f64 = $scale;
        }

        impl Block for $block {
            fn input_ports(&self) -> Vec<PortSpec> {
                pendulum_inputs()
            }
            fn output_ports(&self) -> Vec<PortSpec> {
                vec![PortSpec::scalar($out, $unit)]
            }
            fn continuous_states(&self) -> usize {
                2
            }
            fn direct_feedthrough(&self, input: usize, _output: usize) -> bool {
                input == 0
            }
            fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
                y.set(0, Self::SCALE * (cx.xc[0] + cx.u(0)));
            }
            fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
                self.core.derivatives(cx, dx);
            }
            fn linear_model(&self) -> Option<LinearModel> {
                let (a, b) = self.core.ab();
                Some(LinearModel {
                    a,
                    b,
                    c: DMatrix::from_row_slice(1, 2, &[Self::SCALE, 0.0]),
                    d: DMatrix::from_row_slice(1, 3, &[Self::SCALE, 0.0, 0.0]),
                })
            }
        }

        impl NoisySensor for $block {
            fn noise_terms(&self) -> Vec<SensorNoise> {
                Vec::new()
            }
        }
    };
}

pendulum_block!(
    GravityPendulum,
    GravityPendulumParams,
    "indicated_accel",
    "m/s^2",
    G_STANDARD_M_PER_S2,
    "Gravity-restrained pendulum accelerometer (eqs. 37–38): the pendulum's angle θ (rad) read as \
     an acceleration θ·g.\n\n\
     - Inputs: `tilt` θ₀ (rad), `tilt_rate` θ̇₀ (rad/s), `accel` a (m/s²) — see the module docs.\n\
     - Output: `indicated_accel` (m/s²) = g·θ.\n\
     - State: `[z, ż]`, z = θ − θ₀ (rad). Parameters: [`GravityPendulumParams`].\n\
     - Response (eq. 38, as printed): `θ = [θ₀(1 − r²) + a/g] / [(1 − r²) + 2jβr]`, r = ω/ωn: away \
       from ωn it reads a tilt as an acceleration (1 arcsec → 4.85 µg)."
);

pendulum_block!(
    PendulousLevel,
    PendulousLevelParams,
    "indicated_tilt",
    "rad",
    1.0,
    "Pendulous electronic level (the note's \"Talyval\", ~5 Hz): eq. 37 read as a tilt.\n\n\
     - Inputs: `tilt` θ₀ (rad), `tilt_rate` θ̇₀ (rad/s), `accel` a (m/s²) — see the module docs.\n\
     - Output: `indicated_tilt` (rad) = θ = θ₀ − ψ; at low frequency θ₀ + a/g.\n\
     - State: `[z, ż]`. Parameters: [`PendulousLevelParams`]. Response: eq. 38."
);

pendulum_block!(
    DampedPendulum,
    DampedPendulumParams,
    "pendulum_angle",
    "rad",
    -1.0,
    "Damped pendulum sensor of the pendulum-controlled platform (Figure 13): the angle of the \
     pendulum relative to its case.\n\n\
     - Inputs: `tilt` θ₀ (rad), `tilt_rate` θ̇₀ (rad/s), `accel` a (m/s²) — see the module docs.\n\
     - Output: `pendulum_angle` (rad) = ψ − θ₀ = −θ: at very low frequency −(θ₀ + a/g) (held to the \
       apparent vertical), at high frequency −θ₀ (inertia keeps it still, the output is the case's \
       rotation), and near ωn it is insensitive to rotation (the θ₀ term of eq. 38 vanishes at \
       r = 1) and very sensitive to acceleration (gain 1/(2β)).\n\
     - State: `[z, ż]`. Parameters: [`DampedPendulumParams`]. Response: −(eq. 38)."
);

/// Parameters of a [`RestrainedPendulum`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RestrainedPendulumParams {
    /// Natural frequency `ωn/2π = √(mgl/I)/2π` (Hz). Default 10 Hz (assumed).
    pub natural_freq_hz: f64,
    /// Damping ratio β. Default 0.5 (the note's eq. 42 example).
    pub damping_ratio: f64,
    /// Integral restraint gain relative to ωn, `K/(mgl·ωn)` (dimensionless). Default 0.5 (the
    /// note's example `K/mgl = 0.5·ωn`). Stable exactly when it is below `2β`.
    pub integral_gain_ratio: f64,
}

impl Default for RestrainedPendulumParams {
    fn default() -> Self {
        RestrainedPendulumParams {
            natural_freq_hz: 10.0,
            damping_ratio: 0.5,
            integral_gain_ratio: 0.5,
        }
    }
}

impl RestrainedPendulumParams {
    /// Check every field (including stability); the error names the first bad one.
    pub fn validate(&self) -> Result<(), SensorError> {
        const S: &str = "RestrainedPendulum";
        let c = Check { sensor: S };
        c.positive("natural_freq_hz", self.natural_freq_hz)?;
        c.non_negative("damping_ratio", self.damping_ratio)?;
        c.non_negative("integral_gain_ratio", self.integral_gain_ratio)?;
        if !self.is_stable() {
            return Err(SensorError::invalid(
                S,
                "integral_gain_ratio",
                format!(
                    "below 2·damping_ratio = {} (K/mgl < 2βωn: Routh on s³ + 2βωn s² + ωn² s + (K/mgl)ωn²)",
                    2.0 * self.damping_ratio
                ),
                self.integral_gain_ratio,
            ));
        }
        Ok(())
    }

    /// Routh–Hurwitz: the characteristic polynomial `s³ + 2βωn s² + ωn² s + (K/mgl)·ωn²` is
    /// stable iff all coefficients are positive and `2βωn·ωn² > (K/mgl)·ωn²`, i.e.
    /// `0 < K/mgl < 2βωn` (the note's stability condition under eq. 41).
    pub fn is_stable(&self) -> bool {
        self.integral_gain_ratio > 0.0 && self.integral_gain_ratio < 2.0 * self.damping_ratio
    }

    /// `K/mgl` (1/s).
    pub fn restraint_per_s(&self) -> f64 {
        self.integral_gain_ratio * TAU * self.natural_freq_hz
    }

    /// The linear model of eq. 39 for these parameters, whether or not they are stable (for
    /// pole analysis): states `[z, ż, q = ∫θ dt]`, inputs `[tilt, tilt_rate, accel]`, outputs
    /// `[indicated_accel (m/s²), pendulum_angle θ (rad)]`.
    pub fn linear_model(&self) -> LinearModel {
        let wn = TAU * self.natural_freq_hz;
        let b2 = 2.0 * self.damping_ratio * wn;
        let kr = self.restraint_per_s();
        let g = G_STANDARD_M_PER_S2;
        LinearModel {
            a: DMatrix::from_row_slice(
                3,
                3,
                &[0.0, 1.0, 0.0, -wn * wn, -b2, -kr * wn * wn, 1.0, 0.0, 0.0],
            ),
            b: DMatrix::from_row_slice(
                3,
                3,
                &[0.0, 0.0, 0.0, 0.0, -b2, wn * wn / g, 1.0, 0.0, 0.0],
            ),
            c: DMatrix::from_row_slice(2, 3, &[0.0, 0.0, g * kr, 1.0, 0.0, 0.0]),
            d: DMatrix::from_row_slice(2, 3, &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
        }
    }
}

/// Actively restrained pendulum with integral restraint (eqs. 39–43).
///
/// - Inputs: `tilt` θ₀ (rad), `tilt_rate` θ̇₀ (rad/s), `accel` a (m/s²) — see the module docs.
/// - Outputs: `indicated_accel` (m/s²) = g·(K/mgl)·∫θ dt (eq. 41); `pendulum_angle` θ (rad).
/// - State: `[z, ż, q]`, z = θ − θ₀, q = ∫θ dt. Parameters: [`RestrainedPendulumParams`].
/// - Equation (eq. 39): `Iθ̈ + c_dθ̇ + mglθ + K∫θ dt = Iθ̈₀ + mglθ₀ + mla`; indicated
///   acceleration (eq. 41) `A = [(1 − r²)θ₀ + a/g] / (1 + (jω·mgl/K)[(1 − r²) + 2jβr])`. The
///   printed eq. 43 lost its fraction; for `K/mgl = 0.5ωn`, `β = 0.5` the magnitude per unit a/g
///   is `1/√((1 − 2r²)² + 4r²(1 − r²)²)` = 1.1094, 1.0000, 0.0720 at r = 0.5, 1, 2 (NOTES.md
///   prints the first term as `(1 − r²)²`, which does not give those values; the values are right).
///   Stable exactly when `K/mgl < 2βωn`; the constructor rejects other values.
#[derive(Clone, Debug)]
pub struct RestrainedPendulum {
    params: RestrainedPendulumParams,
    model: LinearModel,
}

impl RestrainedPendulum {
    /// The block from validated (and stable) parameters.
    pub fn new(params: RestrainedPendulumParams) -> Result<Self, SensorError> {
        params.validate()?;
        Ok(RestrainedPendulum {
            model: params.linear_model(),
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &RestrainedPendulumParams {
        &self.params
    }
}

impl Block for RestrainedPendulum {
    fn input_ports(&self) -> Vec<PortSpec> {
        pendulum_inputs()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::scalar("indicated_accel", "m/s^2"),
            PortSpec::scalar("pendulum_angle", "rad"),
        ]
    }
    fn continuous_states(&self) -> usize {
        3
    }
    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        input == 0 && output == 1
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let kr = self.params.restraint_per_s();
        y.set(0, G_STANDARD_M_PER_S2 * kr * cx.xc[2]);
        y.set(1, cx.xc[0] + cx.u(0));
    }
    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let wn = TAU * self.params.natural_freq_hz;
        let b2 = 2.0 * self.params.damping_ratio * wn;
        let kr = self.params.restraint_per_s();
        let (z, zd, q) = (cx.xc[0], cx.xc[1], cx.xc[2]);
        dx[0] = zd;
        dx[1] = -wn * wn * z - b2 * zd - kr * wn * wn * q - b2 * cx.u(1)
            + wn * wn * cx.u(2) / G_STANDARD_M_PER_S2;
        dx[2] = z + cx.u(0);
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(self.model.clone())
    }
}

impl NoisySensor for RestrainedPendulum {
    fn noise_terms(&self) -> Vec<SensorNoise> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Harness, freq_resp};
    use nalgebra::Complex;

    const G: f64 = G_STANDARD_M_PER_S2;

    /// Response of output `out` to the tilt θ₀ (tilt and tilt_rate = jω·tilt together).
    fn tilt_response(lm: &LinearModel, out: usize, w: f64) -> Complex<f64> {
        freq_resp(lm, 0, out, w) + Complex::new(0.0, w) * freq_resp(lm, 1, out, w)
    }

    #[test]
    fn gravity_pendulum_frequency_response_is_eq38() {
        let p = GravityPendulumParams::default();
        let blk = GravityPendulum::new(p.clone()).unwrap();
        let lm = blk.linear_model().unwrap();
        let wn = TAU * p.natural_freq_hz;
        for &r in &[0.01, 0.3, 0.5, 0.9, 1.0, 1.2, 2.0, 10.0] {
            let w = r * wn;
            let den = Complex::new(1.0 - r * r, 2.0 * p.damping_ratio * r);
            // Indicated acceleration (m/s²) per rad of tilt, and per m/s² of acceleration.
            let want_tilt = G * (1.0 - r * r) / den;
            let want_acc = 1.0 / den;
            let got_tilt = tilt_response(&lm, 0, w);
            let got_acc = freq_resp(&lm, 2, 0, w);
            assert!(
                (got_tilt - want_tilt).norm() <= 1e-3 * want_tilt.norm().max(1e-9 * G),
                "r {r}"
            );
            assert!(
                (got_acc - want_acc).norm() <= 1e-3 * want_acc.norm(),
                "r {r}"
            );
            // Eq. 38's magnitude for in-phase θ₀ and a/g.
            let (th0, a) = (1e-5, 2e-5 * G);
            let got = (got_tilt * th0 + got_acc * a).norm() / G;
            let want = (th0 * (1.0 - r * r) + a / G).abs()
                / ((1.0 - r * r).powi(2) + 4.0 * p.damping_ratio.powi(2) * r * r).sqrt();
            assert!((got / want - 1.0).abs() < 1e-3, "r {r}: {got} vs {want}");
        }
    }

    #[test]
    fn restrained_pendulum_matches_corrected_eq43() {
        let p = RestrainedPendulumParams::default(); // K/mgl = 0.5 ωn, β = 0.5
        let blk = RestrainedPendulum::new(p.clone()).unwrap();
        let lm = blk.linear_model().unwrap();
        let wn = TAU * p.natural_freq_hz;
        for (r, printed) in [(0.5, 1.1094), (1.0, 1.0000), (2.0, 0.0720)] {
            let w = r * wn;
            let got = freq_resp(&lm, 2, 0, w).norm(); // (m/s²)/(m/s²) = A_ind per a/g
            let exact =
                1.0 / ((1.0 - 2.0 * r * r).powi(2) + 4.0 * r * r * (1.0 - r * r).powi(2)).sqrt();
            assert!((got / exact - 1.0).abs() < 1e-9, "r {r}: {got} vs {exact}");
            assert!(
                (got / printed - 1.0).abs() < 1e-3,
                "r {r}: {got} vs printed {printed}"
            );
            // Eq. 41 for the tilt input: the numerator (1 − r²)θ₀.
            let gt = tilt_response(&lm, 0, w).norm() / G;
            assert!(
                (gt - (1.0 - r * r).abs() * exact).abs() < 1e-9,
                "r {r}: {gt}"
            );
        }
    }

    #[test]
    fn restrained_pendulum_is_unstable_exactly_when_k_over_mgl_reaches_2_beta_wn() {
        for beta in [0.2, 0.5, 0.9] {
            let at = |ratio: f64| RestrainedPendulumParams {
                damping_ratio: beta,
                integral_gain_ratio: ratio,
                ..Default::default()
            };
            let max_re = |ratio: f64| {
                let lm = at(ratio).linear_model();
                lm.a.complex_eigenvalues()
                    .iter()
                    .map(|z| z.re)
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let wn = TAU * 10.0;
            let edge = 2.0 * beta;
            assert!(max_re(edge * (1.0 - 1e-6)) < 0.0);
            assert!(
                max_re(edge).abs() < 1e-9 * wn,
                "marginal at the boundary: {}",
                max_re(edge)
            );
            assert!(max_re(edge * (1.0 + 1e-6)) > 0.0);
            assert!(at(edge * (1.0 - 1e-6)).is_stable() && !at(edge).is_stable());
            assert!(at(edge * (1.0 - 1e-6)).validate().is_ok());
            let e = RestrainedPendulum::new(at(edge)).unwrap_err();
            assert_eq!(e.param(), "integral_gain_ratio", "{e}");
        }
    }

    #[test]
    fn damped_pendulum_follows_the_apparent_vertical_then_the_case() {
        let p = DampedPendulumParams::default();
        let blk = DampedPendulum::new(p.clone()).unwrap();
        let lm = blk.linear_model().unwrap();
        let wn = TAU * p.natural_freq_hz;
        // Very low frequency: −(θ₀ + a/g); high frequency: −θ₀ and no acceleration sensitivity.
        // (The leading corrections are 2βr and 2β/r.)
        assert!((tilt_response(&lm, 0, 1e-6 * wn) + 1.0).norm() < 2e-6);
        assert!((freq_resp(&lm, 2, 0, 1e-6 * wn) * G + 1.0).norm() < 2e-6);
        assert!((tilt_response(&lm, 0, 1e6 * wn) + 1.0).norm() < 2e-6);
        assert!(freq_resp(&lm, 2, 0, 1e6 * wn).norm() * G < 1e-11);
        // At ωn: insensitive to rotation, gain 1/(2β) to acceleration.
        assert!(tilt_response(&lm, 0, wn).norm() < 1e-12);
        assert!((freq_resp(&lm, 2, 0, wn).norm() * G - 1.0 / (2.0 * p.damping_ratio)).abs() < 1e-9);
    }

    #[test]
    fn pendulous_level_defaults_and_time_domain_point_match_eq38() {
        let p = PendulousLevelParams::default();
        assert_eq!((p.natural_freq_hz, p.damping_ratio), (5.0, 0.7));
        let blk = PendulousLevel::new(p.clone()).unwrap();
        // Drive the tilt at r = 0.5 and fit the steady-state amplitude over whole periods.
        let wn = TAU * p.natural_freq_hz;
        let w = 0.5 * wn;
        let amp = 1e-5;
        let per = 2000u64;
        let h = TAU / w / per as f64;
        let hn = Harness::new(&blk, h, 0);
        let (mut ss, mut sc, mut n, mut k) = (0.0, 0.0, 0u64, 0u64);
        let settle = 40 * per; // 40 periods ≫ 1/(βωn)
        hn.run(
            settle + 10 * per,
            |t, u| {
                u[0] = amp * (w * t).sin();
                u[1] = amp * w * (w * t).cos();
                u[2] = 0.0;
            },
            |t, y| {
                k += 1;
                if k > settle {
                    ss += y[0] * (w * t).sin();
                    sc += y[0] * (w * t).cos();
                    n += 1;
                }
            },
        );
        let got = 2.0 * (ss * ss + sc * sc).sqrt() / n as f64 / amp;
        let r: f64 = 0.5;
        let want = (1.0 - r * r) / ((1.0 - r * r).powi(2) + 4.0 * 0.49 * r * r).sqrt();
        assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
    }

    #[test]
    fn invalid_pendulum_parameters_are_named() {
        let e = GravityPendulum::new(GravityPendulumParams {
            natural_freq_hz: 0.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.param(), "natural_freq_hz");
        let e = PendulousLevel::new(PendulousLevelParams {
            damping_ratio: -0.1,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.param(), "damping_ratio");
        assert!(e.to_string().contains("PendulousLevel"), "{e}");
        let e = RestrainedPendulum::new(RestrainedPendulumParams {
            integral_gain_ratio: -1.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.param(), "integral_gain_ratio");
        assert!(
            serde_json::from_str::<DampedPendulumParams>(r#"{"natural_frequency_hz": 1}"#).is_err()
        );
    }
}
