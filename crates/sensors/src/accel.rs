//! The force-rebalance accelerometer with threshold and saturation (Figure 18, eqs. 44–49).

use nalgebra::DMatrix;
use padsim_dynamics::blocks::HeldWhiteNoise;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use serde::{Deserialize, Serialize};

use crate::disturbance::{NoisePorts, NoisySensor, SensorNoise, input_column, noise_process};
use crate::error::{Check, SensorError};
use crate::noise::GaussMarkovBank;
use crate::units::{G_STANDARD_M_PER_S2, MICRO_G_M_PER_S2};

/// Parameters of a [`ForceRebalanceAccel`]. Error terms in µg (1 µg = 9.80665e-6 m/s²).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceRebalanceAccelParams {
    /// Time constant τa of the rebalance loop (s), > 0. Default 1 ms (assumed: the note names τa
    /// in its Section IV loop equation but gives no value).
    pub time_constant_s: f64,
    /// Scale-factor error (ppm): the linear-range gain is `c1 = 1 + sf`.
    pub scale_factor_error_ppm: f64,
    /// Constant bias (µg), any sign.
    pub bias_ug: f64,
    /// Velocity random walk, IEEE coefficient N (µg/√Hz, i.e. µg·√s; Allan deviation N/√τ).
    pub vrw_ug_per_sqrt_hz: f64,
    /// Bias instability B (µg): Allan floor 0.664·B, realised as for the gyro.
    pub bias_instability_ug: f64,
    /// Shortest averaging time of the flat bias-instability floor (s). Default 1 s.
    pub flicker_min_time_s: f64,
    /// Longest averaging time of the flat bias-instability floor (s). Default 1e4 s.
    pub flicker_max_time_s: f64,
    /// Threshold a0 (µg): no output below it (Figure 18's dead zone). Default 0 (the note's test
    /// case is a0 = 1 µg).
    pub threshold_ug: f64,
    /// End of the linear range (g): the input is clipped to ±this. Must exceed the threshold.
    /// Default 10 g (assumed).
    pub full_scale_g: f64,
    /// Sensitivity to angular acceleration about the hinge (output) axis, the pendulum's
    /// `I/(m·l)` (m: m/s² per rad/s²). Default 0.
    pub angular_accel_sensitivity_m: f64,
}

impl Default for ForceRebalanceAccelParams {
    fn default() -> Self {
        ForceRebalanceAccelParams {
            time_constant_s: 1e-3,
            scale_factor_error_ppm: 0.0,
            bias_ug: 0.0,
            vrw_ug_per_sqrt_hz: 0.0,
            bias_instability_ug: 0.0,
            flicker_min_time_s: 1.0,
            flicker_max_time_s: 1e4,
            threshold_ug: 0.0,
            full_scale_g: 10.0,
            angular_accel_sensitivity_m: 0.0,
        }
    }
}

impl ForceRebalanceAccelParams {
    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SensorError> {
        const S: &str = "ForceRebalanceAccel";
        let c = Check { sensor: S };
        c.positive("time_constant_s", self.time_constant_s)?;
        c.finite("scale_factor_error_ppm", self.scale_factor_error_ppm)?;
        if self.scale_factor_error_ppm <= -1e6 {
            return Err(SensorError::invalid(
                S,
                "scale_factor_error_ppm",
                "> -1e6 ppm",
                self.scale_factor_error_ppm,
            ));
        }
        c.finite("bias_ug", self.bias_ug)?;
        c.non_negative("vrw_ug_per_sqrt_hz", self.vrw_ug_per_sqrt_hz)?;
        c.non_negative("bias_instability_ug", self.bias_instability_ug)?;
        c.positive("flicker_min_time_s", self.flicker_min_time_s)?;
        c.positive("flicker_max_time_s", self.flicker_max_time_s)?;
        if self.flicker_max_time_s <= self.flicker_min_time_s {
            return Err(SensorError::invalid(
                S,
                "flicker_max_time_s",
                format!(
                    "greater than flicker_min_time_s = {}",
                    self.flicker_min_time_s
                ),
                self.flicker_max_time_s,
            ));
        }
        c.non_negative("threshold_ug", self.threshold_ug)?;
        c.positive("full_scale_g", self.full_scale_g)?;
        if self.full_scale_g * 1e6 <= self.threshold_ug {
            return Err(SensorError::invalid(
                S,
                "full_scale_g",
                format!(
                    "above the threshold ({} µg = {:e} g)",
                    self.threshold_ug,
                    self.threshold_ug * 1e-6
                ),
                self.full_scale_g,
            ));
        }
        c.finite(
            "angular_accel_sensitivity_m",
            self.angular_accel_sensitivity_m,
        )?;
        Ok(())
    }
}

/// Figure 18's idealised signal characteristic: clip to `±full_scale`, then a dead zone of half
/// width `a0` with the offset removed (`u − a0·sign(u)` outside it), times `c1`. With
/// `a = b0 + b1·sin ωt` and `b1 = a0` its average is `c1·a0` × 0.31831, 0.10900, 0, 1.0000 for
/// `b0/a0` = 1, 0.5, 0, 2 (eqs. 46–49; eq. 47's printed integrand drops the −a0/2 offset and
/// its 0.866/π is wrong).
#[inline]
pub fn threshold_characteristic(u: f64, a0: f64, full_scale: f64, c1: f64) -> f64 {
    let uc = u.clamp(-full_scale, full_scale);
    if uc.abs() <= a0 {
        0.0
    } else {
        c1 * (uc - a0.copysign(uc))
    }
}

/// Force-rebalance (pendulous, servoed) accelerometer with threshold and saturation.
///
/// - Inputs: `accel` (1, m/s²) — specific force along the input axis; `angular_accel` (1,
///   rad/s²) — angular acceleration about the hinge axis; then one scalar noise port per enabled
///   (non-zero) noise term, in this order ([`NoisySensor::noise_terms`]; feed them with
///   [`crate::add_noisy`]): `vrw` (m/s²) — velocity random walk, white,
///   [`HeldWhiteNoise::from_ieee_coefficient`] of `vrw_ug_per_sqrt_hz`; `bias_instability`
///   (m/s²) — flicker, the Gauss–Markov bank [`GaussMarkovBank::flicker`] of
///   `bias_instability_ug` over `[flicker_min_time_s, flicker_max_time_s]`.
/// - Output: `indicated_accel` (1, m/s²).
/// - State: continuous `x` (the rebalance loop's output, m/s²); no discrete state.
/// - Parameters: [`ForceRebalanceAccelParams`].
/// - Equations: `u = a + (I/ml)·α + bias + vrw + bias_instability`; `s = F(u)` with `F` the
///   threshold characteristic of Figure 18 ([`threshold_characteristic`], eqs. 45–49);
///   `τa·ẋ = s − x`; output `x`. The threshold acts on the mechanical input (friction of the
///   pendulum, as the note explains), before the loop's lag, so the average output over whole
///   periods of a periodic input is the average of `F` (eqs. 46–49) for any τa.
/// - Linear model: `None` (threshold and clipping); see
///   [`ForceRebalanceAccel::small_signal_linear_model`].
#[derive(Clone, Debug)]
pub struct ForceRebalanceAccel {
    params: ForceRebalanceAccelParams,
    c1: f64,
    bias: f64,
    a0: f64,
    full_scale: f64,
    /// The enabled noise terms; every one adds to the input `u`.
    noise: NoisePorts,
}

impl ForceRebalanceAccel {
    /// Noise term and input port `vrw`: velocity random walk (m/s²).
    pub const VRW: &'static str = "vrw";
    /// Noise term and input port `bias_instability`: flicker bias (m/s²).
    pub const BIAS_INSTABILITY: &'static str = "bias_instability";
    /// Number of physical input ports (`accel`, `angular_accel`), before the noise ports.
    const PHYSICAL_INPUTS: usize = 2;

    /// The accelerometer from validated parameters.
    pub fn new(params: ForceRebalanceAccelParams) -> Result<Self, SensorError> {
        const S: &str = "ForceRebalanceAccel";
        params.validate()?;
        let vrw = params.vrw_ug_per_sqrt_hz * MICRO_G_M_PER_S2;
        let flicker = GaussMarkovBank::flicker(
            params.bias_instability_ug * MICRO_G_M_PER_S2,
            params.flicker_min_time_s,
            params.flicker_max_time_s,
        );
        let noise = NoisePorts::new(
            Self::PHYSICAL_INPUTS,
            [
                SensorNoise {
                    term: Self::VRW,
                    process: noise_process(
                        S,
                        "vrw_ug_per_sqrt_hz",
                        params.vrw_ug_per_sqrt_hz,
                        HeldWhiteNoise::from_ieee_coefficient(vrw, "m/s^2"),
                    )?,
                },
                SensorNoise {
                    term: Self::BIAS_INSTABILITY,
                    process: noise_process(
                        S,
                        "bias_instability_ug",
                        params.bias_instability_ug,
                        flicker.noise("m/s^2"),
                    )?,
                },
            ],
        );
        Ok(ForceRebalanceAccel {
            c1: 1.0 + params.scale_factor_error_ppm * 1e-6,
            bias: params.bias_ug * MICRO_G_M_PER_S2,
            a0: params.threshold_ug * MICRO_G_M_PER_S2,
            full_scale: params.full_scale_g * G_STANDARD_M_PER_S2,
            noise,
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ForceRebalanceAccelParams {
        &self.params
    }

    /// Linear model inside the linear range with zero threshold and bias: state `[x]`, inputs
    /// the block's input ports in order — `[accel, angular_accel]` then the enabled noise ports
    /// (`vrw`, `bias_instability`, each present only when enabled) — output
    /// `[indicated_accel]`: `ẋ = (c1·(a + (I/ml)·α + vrw + bias_instability) − x)/τa`.
    pub fn small_signal_linear_model(&self) -> LinearModel {
        let t = self.params.time_constant_s;
        let k = self.params.angular_accel_sensitivity_m;
        let ports = self.input_ports();
        let mut b = DMatrix::zeros(1, input_column(&ports, ports.len()));
        b[(0, input_column(&ports, 0))] = self.c1 / t;
        b[(0, input_column(&ports, 1))] = self.c1 * k / t;
        for port in self.noise.ports() {
            b[(0, input_column(&ports, port))] = self.c1 / t;
        }
        LinearModel {
            a: DMatrix::from_element(1, 1, -1.0 / t),
            d: DMatrix::zeros(1, b.ncols()),
            b,
            c: DMatrix::from_element(1, 1, 1.0),
        }
    }
}

impl Block for ForceRebalanceAccel {
    fn input_ports(&self) -> Vec<PortSpec> {
        let mut ports = vec![
            PortSpec::scalar("accel", "m/s^2"),
            PortSpec::scalar("angular_accel", "rad/s^2"),
        ];
        ports.extend(self.noise.specs());
        ports
    }

    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("indicated_accel", "m/s^2")]
    }

    fn continuous_states(&self) -> usize {
        1
    }

    fn direct_feedthrough(&self, _input: usize, _output: usize) -> bool {
        false
    }

    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.set(0, cx.xc[0]);
    }

    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let mut u = cx.u(0) + self.params.angular_accel_sensitivity_m * cx.u(1) + self.bias;
        for port in self.noise.ports() {
            u += cx.u(port);
        }
        let s = threshold_characteristic(u, self.a0, self.full_scale, self.c1);
        dx[0] = (s - cx.xc[0]) / self.params.time_constant_s;
    }
}

impl NoisySensor for ForceRebalanceAccel {
    fn noise_terms(&self) -> Vec<SensorNoise> {
        self.noise.terms()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Harness;
    use std::f64::consts::PI;

    /// Average indicated acceleration over whole periods of `a = b0 + b1·sin ωt`.
    fn mean_output(acc: &ForceRebalanceAccel, b0: f64, b1: f64) -> f64 {
        let f_hz = 1.0;
        let per = 4000u64;
        let h = 1.0 / (f_hz * per as f64);
        let w = 2.0 * PI * f_hz;
        let hn = Harness::new(acc, h, 0);
        let settle = per; // one period ≫ τa = 1 ms
        let (mut sum, mut n, mut k) = (0.0, 0u64, 0u64);
        hn.run(
            settle + 10 * per,
            |t, u| {
                u[0] = b0 + b1 * (w * t).sin();
                u[1] = 0.0;
            },
            |_, y| {
                k += 1;
                if k > settle {
                    sum += y[0];
                    n += 1;
                }
            },
        );
        sum / n as f64
    }

    #[test]
    #[allow(clippy::approx_constant)] // 0.31831 is the note's printed value, compared on purpose
    fn dead_zone_averages_match_eqs_46_to_49() {
        let p = ForceRebalanceAccelParams {
            threshold_ug: 1.0,
            scale_factor_error_ppm: 2000.0,
            ..Default::default()
        };
        let acc = ForceRebalanceAccel::new(p).unwrap();
        let a0 = MICRO_G_M_PER_S2;
        let c1 = 1.002;
        let closed_05 = (3f64.sqrt() - PI / 3.0) / (2.0 * PI);
        for (ratio, printed, exact) in [
            (1.0, 0.31831, 1.0 / PI),
            (0.5, 0.10900, closed_05),
            (0.0, 0.0, 0.0),
            (2.0, 1.0, 1.0),
        ] {
            let got = mean_output(&acc, ratio * a0, a0) / (c1 * a0);
            assert!(
                (got - printed).abs() < 1e-4,
                "b0/a0 = {ratio}: {got} vs {printed}"
            );
            assert!(
                (got - exact).abs() < 1e-5,
                "b0/a0 = {ratio}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn lag_saturation_and_rotational_sensitivity() {
        let p = ForceRebalanceAccelParams {
            time_constant_s: 0.01,
            full_scale_g: 2.0,
            angular_accel_sensitivity_m: 0.002,
            ..Default::default()
        };
        let acc = ForceRebalanceAccel::new(p).unwrap();
        let g = G_STANDARD_M_PER_S2;
        let hn = Harness::new(&acc, 1e-4, 0);
        let mut out = vec![];
        hn.run(
            100,
            |_, u| u.copy_from_slice(&[0.5 * g, 0.0]),
            |_, y| out.push(y[0]),
        );
        // 63.2 % at t = τa (step 100).
        assert!((out[99] / (0.5 * g) - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
        let mut last = 0.0;
        hn.run(
            4000,
            |_, u| u.copy_from_slice(&[5.0 * g, 0.0]),
            |_, y| last = y[0],
        );
        assert!(
            (last / (2.0 * g) - 1.0).abs() < 1e-9,
            "clipped at full scale: {last}"
        );
        hn.run(
            4000,
            |_, u| u.copy_from_slice(&[0.0, 3.0]),
            |_, y| last = y[0],
        );
        assert!(
            (last - 0.006).abs() < 1e-12,
            "rotational sensitivity: {last}"
        );
        let lm = acc.small_signal_linear_model();
        assert_eq!(lm.b[(0, 1)], 0.002 / 0.01);
    }

    #[test]
    fn noise_ports_add_to_the_input_with_their_levels_and_bias_adds() {
        let p = ForceRebalanceAccelParams {
            vrw_ug_per_sqrt_hz: 5.0,
            bias_instability_ug: 2.0,
            bias_ug: 3.0,
            scale_factor_error_ppm: 1000.0,
            ..Default::default()
        };
        let acc = ForceRebalanceAccel::new(p).unwrap();
        let terms = acc.noise_terms();
        let names: Vec<&str> = terms.iter().map(|t| t.term).collect();
        assert_eq!(names, ["vrw", "bias_instability"]);
        let ports = acc.input_ports();
        for (port, t) in ports[2..].iter().zip(&terms) {
            assert_eq!(*port, PortSpec::scalar(t.term, "m/s^2"));
            assert_eq!(t.process.unit(), "m/s^2");
        }
        assert_eq!(acc.discrete_states(), 0);
        // The held VRW sample has variance N²/h: one-sided level 2N² = 2h·(N²/h).
        let n = 5.0 * MICRO_G_M_PER_S2;
        let h = 0.01;
        assert!((terms[0].process.psd(0.0, h) / (2.0 * n * n) - 1.0).abs() < 1e-15);
        // The flicker realisation follows B²/(πf) inside its band (to the bank's 2 %).
        let b = 2.0 * MICRO_G_M_PER_S2;
        let f = 1e-2;
        let r = terms[1].process.psd(f, h) / (b * b / (PI * f));
        assert!((r - 1.0).abs() < 0.02, "{r}");
        // Each noise port adds to the input like an acceleration, after the bias.
        let hn = Harness::new(&acc, h, 0);
        let tau = acc.params().time_constant_s;
        let c1 = 1.001;
        let bias = 3.0 * MICRO_G_M_PER_S2;
        let dx = hn.derivatives_at(0.0, &[0.0], &[], &[0.0, 0.0, 0.0, 0.0]);
        assert!((dx[0] * tau / (c1 * bias) - 1.0).abs() < 1e-12);
        for (port, v) in [(2, 7e-5), (3, -4e-5)] {
            let mut u = [0.0; 4];
            u[port] = v;
            let dx = hn.derivatives_at(0.0, &[0.0], &[], &u);
            assert!(
                (dx[0] * tau / (c1 * (bias + v)) - 1.0).abs() < 1e-12,
                "port {port}"
            );
        }
        // The small-signal model has one column per noise port, entering like `accel`.
        let lm = acc.small_signal_linear_model();
        assert_eq!(lm.b.ncols(), 4);
        assert_eq!(lm.b[(0, 2)], lm.b[(0, 0)]);
        assert_eq!(lm.b[(0, 3)], lm.b[(0, 0)]);
    }

    #[test]
    fn a_quiet_accelerometer_has_its_old_ports_and_no_discrete_state() {
        let acc = ForceRebalanceAccel::new(ForceRebalanceAccelParams {
            bias_ug: 1.0,
            threshold_ug: 1.0,
            ..Default::default()
        })
        .unwrap();
        assert_eq!(
            acc.input_ports(),
            vec![
                PortSpec::scalar("accel", "m/s^2"),
                PortSpec::scalar("angular_accel", "rad/s^2"),
            ]
        );
        assert_eq!(acc.discrete_states(), 0);
        assert!(acc.noise_terms().is_empty());
        assert_eq!(acc.small_signal_linear_model().b.ncols(), 2);
    }

    #[test]
    fn invalid_accelerometer_parameters_are_named() {
        let cases = [
            (
                ForceRebalanceAccelParams {
                    time_constant_s: 0.0,
                    ..Default::default()
                },
                "time_constant_s",
            ),
            (
                ForceRebalanceAccelParams {
                    threshold_ug: -1.0,
                    ..Default::default()
                },
                "threshold_ug",
            ),
            (
                ForceRebalanceAccelParams {
                    threshold_ug: 2e6,
                    full_scale_g: 1.0,
                    ..Default::default()
                },
                "full_scale_g",
            ),
            (
                ForceRebalanceAccelParams {
                    vrw_ug_per_sqrt_hz: -1.0,
                    ..Default::default()
                },
                "vrw_ug_per_sqrt_hz",
            ),
            (
                ForceRebalanceAccelParams {
                    bias_instability_ug: f64::INFINITY,
                    ..Default::default()
                },
                "bias_instability_ug",
            ),
        ];
        for (p, name) in cases {
            let e = ForceRebalanceAccel::new(p).unwrap_err();
            assert_eq!(e.param(), name, "{e}");
            assert!(e.to_string().contains(name));
        }
        assert!(serde_json::from_str::<ForceRebalanceAccelParams>(r#"{"threshold": 1}"#).is_err());
    }
}
