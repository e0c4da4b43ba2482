//! The level vial (the MIT platform's tilt transducer, Figures 4–6, eqs. 1–3).

use nalgebra::DMatrix;
use padsim_dynamics::blocks::HeldWhiteNoise;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use serde::{Deserialize, Serialize};

use crate::disturbance::{NoisePorts, NoisySensor, SensorNoise, input_column, noise_process};
use crate::error::{Check, SensorError};
use crate::units::{ARCSEC_RAD, G_STANDARD_M_PER_S2};

/// Parameters of a [`LevelVial`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LevelVialParams {
    /// First-order lag τ₁ of the bubble (s). Default 10 s: the note's "time constant of the
    /// transducer is of the order of 10 seconds" (Section I).
    pub time_constant_s: f64,
    /// Output quantisation step (arcsec); 0 = continuous output. Default 0.
    pub resolution_arcsec: f64,
    /// White reading noise, IEEE random-walk coefficient `N` (arcsec/√Hz: `N²` is the two-sided
    /// PSD, one sample of variance `N²/h` is held per step): the `noise` port's process. Default 0.
    pub noise_arcsec_per_sqrt_hz: f64,
}

impl Default for LevelVialParams {
    fn default() -> Self {
        LevelVialParams {
            time_constant_s: 10.0,
            resolution_arcsec: 0.0,
            noise_arcsec_per_sqrt_hz: 0.0,
        }
    }
}

impl LevelVialParams {
    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SensorError> {
        let c = Check {
            sensor: "LevelVial",
        };
        c.positive("time_constant_s", self.time_constant_s)?;
        c.non_negative("resolution_arcsec", self.resolution_arcsec)?;
        c.non_negative("noise_arcsec_per_sqrt_hz", self.noise_arcsec_per_sqrt_hz)?;
        Ok(())
    }
}

/// Level vial: a first-order lag on the tilt relative to the *apparent* vertical.
///
/// - Inputs: `tilt` (1, rad) — the case's tilt θ₀ from the true vertical about the vial's
///   sensitive axis; `accel` (1, m/s²) — horizontal acceleration along the sensitive axis, signed
///   so that `a = g·θ` reads exactly like a tilt θ (g = 9.80665 m/s²); `noise` (1, rad), only
///   when `noise_arcsec_per_sqrt_hz > 0` — the white reading noise `n`,
///   [`HeldWhiteNoise::from_ieee_coefficient`] of `noise_arcsec_per_sqrt_hz`
///   ([`NoisySensor::noise_terms`]; feed it with [`crate::add_noisy`]).
/// - Output: `indicated_tilt` (1, rad).
/// - Continuous state: the bubble's reading `x` (rad). No discrete state.
/// - Parameters: [`LevelVialParams`].
/// - Equation: `τ₁·ẋ = θ₀ + a/g − x`; output `q(x + n)`, with `q` rounding to the resolution.
///   This is the transducer of the note's Figure 5 (lag `1/(1 + τ₁s)` in the loop of eqs. 1–3).
///   The vial cannot tell a tilt from a horizontal acceleration.
/// - Linear model: exact when the resolution is 0: `ẋ = −x/τ₁ + θ₀/τ₁ + a/(gτ₁)`, `y = x + n`
///   (inputs `[tilt, accel]`, then `noise` when enabled); `None` when quantised.
#[derive(Clone, Debug)]
pub struct LevelVial {
    params: LevelVialParams,
    resolution_rad: f64,
    noise: NoisePorts,
    /// Input port of the reading noise, if enabled.
    noise_port: Option<usize>,
}

impl LevelVial {
    /// Noise term and input port `noise`: white reading noise (rad).
    pub const NOISE: &'static str = "noise";
    /// Number of physical input ports (`tilt`, `accel`), before the noise port.
    const PHYSICAL_INPUTS: usize = 2;

    /// A vial from validated parameters.
    pub fn new(params: LevelVialParams) -> Result<Self, SensorError> {
        params.validate()?;
        let n = params.noise_arcsec_per_sqrt_hz * ARCSEC_RAD;
        let noise = NoisePorts::new(
            Self::PHYSICAL_INPUTS,
            [SensorNoise {
                term: Self::NOISE,
                process: noise_process(
                    "LevelVial",
                    "noise_arcsec_per_sqrt_hz",
                    params.noise_arcsec_per_sqrt_hz,
                    HeldWhiteNoise::from_ieee_coefficient(n, "rad"),
                )?,
            }],
        );
        Ok(LevelVial {
            resolution_rad: params.resolution_arcsec * ARCSEC_RAD,
            noise_port: noise.port(Self::NOISE),
            noise,
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &LevelVialParams {
        &self.params
    }
}

impl Block for LevelVial {
    fn input_ports(&self) -> Vec<PortSpec> {
        let mut ports = vec![
            PortSpec::scalar("tilt", "rad"),
            PortSpec::scalar("accel", "m/s^2"),
        ];
        ports.extend(self.noise.specs());
        ports
    }

    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("indicated_tilt", "rad")]
    }

    fn continuous_states(&self) -> usize {
        1
    }

    fn direct_feedthrough(&self, input: usize, _output: usize) -> bool {
        Some(input) == self.noise_port
    }

    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let mut v = cx.xc[0];
        if let Some(port) = self.noise_port {
            v += cx.u(port);
        }
        if self.resolution_rad > 0.0 {
            v = (v / self.resolution_rad).round() * self.resolution_rad;
        }
        y.set(0, v);
    }

    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let apparent = cx.u(0) + cx.u(1) / G_STANDARD_M_PER_S2;
        dx[0] = (apparent - cx.xc[0]) / self.params.time_constant_s;
    }

    fn linear_model(&self) -> Option<LinearModel> {
        if self.resolution_rad > 0.0 {
            return None;
        }
        let t = self.params.time_constant_s;
        let ports = self.input_ports();
        let m = input_column(&ports, ports.len());
        let mut b = DMatrix::zeros(1, m);
        b[(0, input_column(&ports, 0))] = 1.0 / t;
        b[(0, input_column(&ports, 1))] = 1.0 / (G_STANDARD_M_PER_S2 * t);
        let mut d = DMatrix::zeros(1, m);
        if let Some(port) = self.noise_port {
            d[(0, input_column(&ports, port))] = 1.0;
        }
        Some(LinearModel {
            a: DMatrix::from_element(1, 1, -1.0 / t),
            b,
            c: DMatrix::from_element(1, 1, 1.0),
            d,
        })
    }
}

impl NoisySensor for LevelVial {
    fn noise_terms(&self) -> Vec<SensorNoise> {
        self.noise.terms()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Harness, rk4_run};

    #[test]
    fn defaults_validate_and_bad_values_name_the_parameter() {
        LevelVialParams::default().validate().unwrap();
        let e = LevelVial::new(LevelVialParams {
            time_constant_s: -1.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.param(), "time_constant_s");
        assert!(e.to_string().contains("time_constant_s"), "{e}");
        let e = LevelVialParams {
            resolution_arcsec: f64::NAN,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.param(), "resolution_arcsec");
        let e = LevelVialParams {
            noise_arcsec_per_sqrt_hz: -0.1,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.param(), "noise_arcsec_per_sqrt_hz");
    }

    #[test]
    fn unknown_keys_are_rejected_and_defaults_fill_in() {
        let p: LevelVialParams = serde_json::from_str(r#"{"resolution_arcsec": 0.5}"#).unwrap();
        assert_eq!(p.time_constant_s, 10.0);
        assert!(serde_json::from_str::<LevelVialParams>(r#"{"time_constant": 3}"#).is_err());
    }

    #[test]
    fn tilt_step_and_equivalent_accel_step_are_indistinguishable_and_lag_is_tau() {
        let vial = LevelVial::new(LevelVialParams::default()).unwrap();
        let tilt = 10.0 * ARCSEC_RAD;
        let h = 0.01;
        let n = 3000; // 30 s
        let by_tilt = rk4_run(&vial, &[tilt, 0.0], h, n, 0);
        let by_accel = rk4_run(&vial, &[0.0, G_STANDARD_M_PER_S2 * tilt], h, n, 0);
        for (k, (a, b)) in by_tilt.iter().zip(&by_accel).enumerate() {
            assert!((a - b).abs() <= 1e-15 * tilt, "step {k}: {a} vs {b}");
            let t = (k + 1) as f64 * h;
            let exact = tilt * (1.0 - (-t / 10.0).exp());
            assert!((a - exact).abs() < 1e-9 * tilt, "t {t}: {a} vs {exact}");
        }
        // 63.2 % at t = τ₁ = 10 s (step 1000).
        let at_tau = by_tilt[999] / tilt;
        assert!((at_tau - (1.0 - (-1.0f64).exp())).abs() < 1e-9, "{at_tau}");
    }

    #[test]
    fn resolution_quantises_and_noise_is_a_port_with_the_held_level() {
        let p = LevelVialParams {
            resolution_arcsec: 1.0,
            ..Default::default()
        };
        let vial = LevelVial::new(p).unwrap();
        assert!(vial.linear_model().is_none());
        let h = Harness::new(&vial, 0.1, 3);
        let y = h.outputs_with(&[2.4 * ARCSEC_RAD], &[], &[0.0, 0.0]);
        assert!((y[0] - 2.0 * ARCSEC_RAD).abs() < 1e-18);
        // Noise: a `noise` port whose held sample has variance N²/h (one-sided level 2N²),
        // added to the reading before quantisation.
        let p = LevelVialParams {
            noise_arcsec_per_sqrt_hz: 2.0,
            resolution_arcsec: 1.0,
            ..Default::default()
        };
        let vial = LevelVial::new(p).unwrap();
        let terms = vial.noise_terms();
        assert_eq!(terms.len(), 1);
        assert_eq!(terms[0].term, "noise");
        assert_eq!(vial.input_ports()[2], PortSpec::scalar("noise", "rad"));
        assert_eq!(vial.discrete_states(), 0);
        let n = 2.0 * ARCSEC_RAD;
        assert!((terms[0].process.psd(0.0, 0.04) / (2.0 * n * n) - 1.0).abs() < 1e-15);
        let hv = Harness::new(&vial, 0.04, 0);
        let y = hv.outputs_with(&[2.4 * ARCSEC_RAD], &[], &[0.0, 0.0, 0.7 * ARCSEC_RAD]);
        assert!((y[0] - 3.0 * ARCSEC_RAD).abs() < 1e-18);
        assert!(vial.direct_feedthrough(2, 0) && !vial.direct_feedthrough(0, 0));
    }

    #[test]
    fn a_quiet_vial_has_its_old_ports_no_discrete_state_and_an_exact_model() {
        let vial = LevelVial::new(LevelVialParams::default()).unwrap();
        assert_eq!(
            vial.input_ports(),
            vec![
                PortSpec::scalar("tilt", "rad"),
                PortSpec::scalar("accel", "m/s^2"),
            ]
        );
        assert_eq!(vial.discrete_states(), 0);
        assert!(vial.noise_terms().is_empty());
        assert_eq!(vial.linear_model().unwrap().b.ncols(), 2);
    }

    #[test]
    fn a_noisy_vial_keeps_an_exact_linear_model_with_the_noise_column() {
        let vial = LevelVial::new(LevelVialParams {
            noise_arcsec_per_sqrt_hz: 0.5,
            ..Default::default()
        })
        .unwrap();
        let lm = vial.linear_model().unwrap();
        let t = 10.0;
        assert_eq!(
            lm.b.as_slice(),
            &[1.0 / t, 1.0 / (G_STANDARD_M_PER_S2 * t), 0.0]
        );
        assert_eq!(lm.d.as_slice(), &[0.0, 0.0, 1.0]);
    }
}
