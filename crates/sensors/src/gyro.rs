//! The single-degree-of-freedom rate-integrating gyroscope (Figure 16, eqs. 12–22) and the Earth
//! rate seen by an instrument case (eqs. 4–7).

use nalgebra::{DMatrix, Matrix3, Vector3};
use padsim_dynamics::blocks::{HeldWhiteNoise, RandomWalkNoise};
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use serde::{Deserialize, Serialize};

use crate::disturbance::{NoisePorts, NoisySensor, SensorNoise, input_column, noise_process};
use crate::error::{Check, SensorError};
use crate::noise::GaussMarkovBank;
use crate::psdfit::{FitError, fit_bank};
use crate::units::{
    DEG_PER_HR_PER_SQRT_HR_RAD_PER_S_PER_SQRT_S, DEG_PER_HR_RAD_PER_S,
    DEG_PER_SQRT_HR_RAD_PER_SQRT_S, EARTH_RATE_RAD_PER_S, G_STANDARD_M_PER_S2,
};

/// How the gyro's torque generator is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GyroLoop {
    /// Float free (rate-integrating): the torque generator receives only the `torque_cmd` input
    /// (for example a platform's drift-compensation loop, the note's Figures 10–11).
    OpenLoop,
    /// Torque-to-balance rate loop (the note's Figure 27): the pickoff drives the torque generator
    /// through an ideal lead (PD) network, `ω_tg = K_p·(θ + n_po) + K_d·θ̇ + torque_cmd`.
    #[default]
    RateLoop,
}

/// Parameters of a [`RateIntegratingGyro`]. Error terms use the customary units named in each
/// field (deg/hr and friends, as in IEEE Std 952 and the note); they are converted once to SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RateIntegratingGyroParams {
    /// Characteristic time τ = (I_FOA + I_W)/C_d (s), eq. 34. Default 0.2 s (the note's
    /// shipboard design of Figure 17).
    pub time_constant_s: f64,
    /// Gain h = H/C_d (float angle per input angle), eq. 35. Default 330 (h/τ = 1650 1/s, the
    /// note's 0.002 deg/hr per arcsec² reference sensitivity).
    pub gain: f64,
    /// Open loop or rate loop. Default rate loop.
    pub loop_mode: GyroLoop,
    /// Rate loop: natural frequency of the captured float (Hz). Default 10 Hz (assumed; the note's
    /// Figure 26 rate measurements are filtered to 0.1–10 Hz).
    pub loop_natural_freq_hz: f64,
    /// Rate loop: damping ratio of the captured float; must be at least the float's own
    /// `1/(2·ωn·τ)`. Default 0.7 (assumed).
    pub loop_damping_ratio: f64,
    /// Scale-factor error (ppm): indicated rate = (1 + sf)·(torque-generator rate).
    pub scale_factor_error_ppm: f64,
    /// Constant bias (deg/hr), any sign.
    pub bias_deg_per_hr: f64,
    /// Angle random walk N (deg/√hr): Allan deviation N/√τ.
    pub arw_deg_per_sqrt_hr: f64,
    /// Bias instability B (deg/hr): flicker floor of the Allan deviation 0.664·B. Default 1e-4
    /// deg/hr (the note's reference instrument, "random drift rate of the order 0.0001 deg/hr").
    pub bias_instability_deg_per_hr: f64,
    /// Shortest averaging time over which the realised Allan floor is within 2 % of 0.664·B
    /// (s); needs a step ≤ 1/10 of it. Default 1 s.
    pub flicker_min_time_s: f64,
    /// Longest averaging time over which the realised floor is within 2 % of 0.664·B (s).
    /// Default 1e4 s. (The realisation uses 3 Gauss–Markov states per decade of
    /// `[min/30, 10·max]`.)
    pub flicker_max_time_s: f64,
    /// Rate random walk K (deg/hr/√hr): Allan deviation K·√(τ/3).
    pub rrw_deg_per_hr_per_sqrt_hr: f64,
    /// Tabulated drift-rate PSD as in the note's Figure 12: `[f_hz, (deg/hr)²/Hz]` points,
    /// one-sided, log-log linear between points; realised as a sum of Gauss–Markov states (see
    /// [`crate::psdfit`] for the method and its accuracy). Empty = none.
    pub drift_psd: Vec<[f64; 2]>,
    /// White pickoff (float-angle readout) noise, IEEE coefficient (rad/√Hz; `N²` two-sided).
    pub pickoff_noise_rad_per_sqrt_hz: f64,
    /// Drift per g of specific force along IA (deg/hr/g). Default 0.1 (the note's balanced
    /// instrument, Section II).
    pub g_sensitivity_ia_deg_per_hr_per_g: f64,
    /// Drift per g of specific force along SRA (deg/hr/g). Default 0.1.
    pub g_sensitivity_sra_deg_per_hr_per_g: f64,
    /// Anisoelastic drift per g² of the product f_IA·f_SRA (deg/hr/g²). Default 0.1 (the note).
    pub anisoelastic_deg_per_hr_per_g2: f64,
}

impl Default for RateIntegratingGyroParams {
    fn default() -> Self {
        RateIntegratingGyroParams {
            time_constant_s: 0.2,
            gain: 330.0,
            loop_mode: GyroLoop::RateLoop,
            loop_natural_freq_hz: 10.0,
            loop_damping_ratio: 0.7,
            scale_factor_error_ppm: 0.0,
            bias_deg_per_hr: 0.0,
            arw_deg_per_sqrt_hr: 0.0,
            bias_instability_deg_per_hr: 1e-4,
            flicker_min_time_s: 1.0,
            flicker_max_time_s: 1e4,
            rrw_deg_per_hr_per_sqrt_hr: 0.0,
            drift_psd: Vec::new(),
            pickoff_noise_rad_per_sqrt_hz: 0.0,
            g_sensitivity_ia_deg_per_hr_per_g: 0.1,
            g_sensitivity_sra_deg_per_hr_per_g: 0.1,
            anisoelastic_deg_per_hr_per_g2: 0.1,
        }
    }
}

impl RateIntegratingGyroParams {
    /// The note's airborne design of Figure 17: τ = 1 ms, h = 1.65 (h/τ = 1650 1/s); other fields
    /// default. (Its rate loop needs `loop_natural_freq_hz` ≥ 1/(2·0.7·τ)/2π = 113.7 Hz for a
    /// damping of 0.7; it uses 200 Hz.)
    pub fn airborne() -> Self {
        RateIntegratingGyroParams {
            time_constant_s: 1e-3,
            gain: 1.65,
            loop_natural_freq_hz: 200.0,
            ..Default::default()
        }
    }

    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SensorError> {
        self.validate_and_fit().map(|_| ())
    }

    fn validate_and_fit(&self) -> Result<GaussMarkovBank, SensorError> {
        const S: &str = "RateIntegratingGyro";
        let c = Check { sensor: S };
        c.positive("time_constant_s", self.time_constant_s)?;
        c.positive("gain", self.gain)?;
        if self.loop_mode == GyroLoop::RateLoop {
            c.positive("loop_natural_freq_hz", self.loop_natural_freq_hz)?;
            c.non_negative("loop_damping_ratio", self.loop_damping_ratio)?;
            let wn = 2.0 * std::f64::consts::PI * self.loop_natural_freq_hz;
            let min = 1.0 / (2.0 * wn * self.time_constant_s);
            if self.loop_damping_ratio < min {
                return Err(SensorError::invalid(
                    S,
                    "loop_damping_ratio",
                    format!(
                        "at least the float's own damping 1/(2·ωn·τ) = {min:.4} (raise loop_natural_freq_hz or the ratio)"
                    ),
                    self.loop_damping_ratio,
                ));
            }
        }
        c.finite("scale_factor_error_ppm", self.scale_factor_error_ppm)?;
        if self.scale_factor_error_ppm <= -1e6 {
            return Err(SensorError::invalid(
                S,
                "scale_factor_error_ppm",
                "> -1e6 ppm",
                self.scale_factor_error_ppm,
            ));
        }
        c.finite("bias_deg_per_hr", self.bias_deg_per_hr)?;
        c.non_negative("arw_deg_per_sqrt_hr", self.arw_deg_per_sqrt_hr)?;
        c.non_negative(
            "bias_instability_deg_per_hr",
            self.bias_instability_deg_per_hr,
        )?;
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
        c.non_negative(
            "rrw_deg_per_hr_per_sqrt_hr",
            self.rrw_deg_per_hr_per_sqrt_hr,
        )?;
        c.non_negative(
            "pickoff_noise_rad_per_sqrt_hz",
            self.pickoff_noise_rad_per_sqrt_hz,
        )?;
        c.finite(
            "g_sensitivity_ia_deg_per_hr_per_g",
            self.g_sensitivity_ia_deg_per_hr_per_g,
        )?;
        c.finite(
            "g_sensitivity_sra_deg_per_hr_per_g",
            self.g_sensitivity_sra_deg_per_hr_per_g,
        )?;
        c.finite(
            "anisoelastic_deg_per_hr_per_g2",
            self.anisoelastic_deg_per_hr_per_g2,
        )?;
        if self.drift_psd.is_empty() {
            return Ok(GaussMarkovBank::default());
        }
        match fit_bank(&self.drift_psd) {
            Ok(mut bank) => {
                for s in &mut bank.sigmas {
                    *s *= DEG_PER_HR_RAD_PER_S;
                }
                Ok(bank)
            }
            Err(FitError::Shape(what)) => {
                Err(SensorError::invalid(S, "drift_psd", what, "the table"))
            }
            Err(FitError::Miss { f_hz, rel_error }) => Err(SensorError::invalid(
                S,
                "drift_psd",
                format!(
                    "a table a sum of first-order Gauss–Markov states can follow within {:.0} % (non-increasing, no steeper than f^-2)",
                    crate::psdfit::MAX_FIT_ERROR * 100.0
                ),
                format!("a miss of {:.0} % at {f_hz:.3e} Hz", rel_error * 100.0),
            )),
        }
    }
}

/// Single-degree-of-freedom rate-integrating gyroscope (floated, Figure 16).
///
/// **Axes.** Vectors are in case axes, ordered `[IA, OA, SRA]` (input, output, spin reference),
/// with the sign convention of eq. 15: a float rotation θ about OA turns the float's input axis
/// towards +SRA (`IA × SRA = OA`), so the rate about the float's input axis is
/// `ω_IA·cos θ + ω_SRA·sin θ` (≈ `ω_IA + θ·ω_SRA`, eq. 15).
///
/// **Ports.** Inputs: `case_rate` (3, rad/s) — the case's inertial angular velocity (Earth rate
/// resolved in case axes, see [`earth_rate_in_case`], plus the platform's rate); `specific_force`
/// (3, m/s²); `torque_cmd` (1, rad/s) — rate commanded to the torque generator from outside;
/// then one scalar noise port per enabled (non-zero) noise term, in this order
/// ([`NoisySensor::noise_terms`]; feed them with [`crate::add_noisy`]):
/// - `arw` (rad/s): angle random walk, white, [`HeldWhiteNoise::from_ieee_coefficient`] of
///   `arw_deg_per_sqrt_hr`;
/// - `bias_instability` (rad/s): flicker, the Gauss–Markov bank
///   [`GaussMarkovBank::flicker`] of `bias_instability_deg_per_hr` over
///   `[flicker_min_time_s, flicker_max_time_s]` ([`RateIntegratingGyro::flicker_bank`]);
/// - `rrw` (rad/s): rate random walk, [`RandomWalkNoise`] of `rrw_deg_per_hr_per_sqrt_hr`;
/// - `drift_psd` (rad/s): the Gauss–Markov bank fitted to the `drift_psd` table
///   ([`RateIntegratingGyro::drift_table_bank`]);
/// - `pickoff` (rad): white pickoff noise, [`HeldWhiteNoise::from_ieee_coefficient`] of
///   `pickoff_noise_rad_per_sqrt_hz`.
///
/// Outputs: `float_angle` (1, rad) — pickoff θ + `pickoff`; `indicated_rate` (1, rad/s) —
/// `(1 + sf)·ω_tg`, the rate equivalent of the torque-generator command (in the rate loop it is
/// the gyro's rate reading; in open loop it echoes `torque_cmd`); `sensed_rate` (1, rad/s) — the
/// rate about the float's input axis plus the drift terms (what a perfect loop would read).
///
/// **State.** Continuous: θ = A_(C-F)OA (float angle relative to the case, rad) and
/// p = Ȧ_(I-F)OA (the float's inertial rate about OA, rad/s). No discrete state: the noise
/// lives in the source blocks feeding the noise ports.
///
/// **Parameters.** [`RateIntegratingGyroParams`].
///
/// **Equations.** The performance equation of Figure 16,
/// `C_d·Ȧ_(C-F)OA + (I_FOA + I_W)·Ä_(I-F)OA = H·(ω_IA,float + drift − ω_tg)`, with
/// `A_(I-F) = A_(I-C) + A_(C-F)`, divided by `C_d` and written without input derivatives:
/// ```text
/// θ̇ = p − ω_OA
/// ṗ = [h·(ω_IA cos θ + ω_SRA sin θ + d − ω_tg) − θ̇] / τ
/// d = bias + arw + bias_instability + rrw + drift_psd
///     + D_IA·f_IA/g + D_SRA·f_SRA/g + D_IS·f_IA·f_SRA/g²
/// ```
/// The coning (kinematic rectification) of eqs. 12–22 is not a formula here: it comes from the
/// case's body rates (which contain eq. 13's A_OA·Ȧ_SRA) and from θ turning the input axis (eq.
/// 15). Printed eqs. 16 and 20 have sign slips in their sin coefficients (correct: `b + eτω`,
/// `c + fτω`); eq. 22 and its maximum eq. 32 are right; eq. 33's constant is 1.212e-6, not 1.23e-6.
///
/// **Rate loop.** `ω_tg = K_p·(θ + n_po) + K_d·θ̇ + torque_cmd` with `K_p = τωn²/h` and
/// `K_d = (2ζωnτ − 1)/h`, so that the captured float obeys `τθ̈ + (1 + hK_d)θ̇ + hK_pθ = …`
/// with natural frequency ωn and damping ζ; in steady state `indicated_rate = (1+sf)·(ω_IA + d)`.
/// The derivative term acts on the true θ̇ (ideal lead network), the pickoff noise `n_po` (the
/// `pickoff` port) on the proportional path only.
///
/// **Linear model.** [`Block::linear_model`] is `None` (the float kinematics are not linear);
/// [`RateIntegratingGyro::small_angle_linear_model`] gives the first-order model, noise ports
/// included.
#[derive(Clone, Debug)]
pub struct RateIntegratingGyro {
    params: RateIntegratingGyroParams,
    kp: f64,
    kd: f64,
    sf: f64,
    bias: f64,
    g_ia: f64,
    g_sra: f64,
    g_is: f64,
    flicker: GaussMarkovBank,
    table: GaussMarkovBank,
    noise: NoisePorts,
    /// Input ports of the enabled terms that add to the drift `d`.
    drift_ports: Vec<usize>,
    /// Input port of the pickoff noise, if enabled.
    pickoff_port: Option<usize>,
}

impl RateIntegratingGyro {
    /// Noise term and input port `arw`: angle random walk (rad/s).
    pub const ARW: &'static str = "arw";
    /// Noise term and input port `bias_instability`: flicker drift (rad/s).
    pub const BIAS_INSTABILITY: &'static str = "bias_instability";
    /// Noise term and input port `rrw`: rate random walk (rad/s).
    pub const RRW: &'static str = "rrw";
    /// Noise term and input port `drift_psd`: the tabulated drift PSD (rad/s).
    pub const DRIFT_PSD: &'static str = "drift_psd";
    /// Noise term and input port `pickoff`: pickoff noise (rad).
    pub const PICKOFF: &'static str = "pickoff";
    /// Number of physical input ports (`case_rate`, `specific_force`, `torque_cmd`), before the
    /// noise ports.
    const PHYSICAL_INPUTS: usize = 3;

    /// A gyro from validated parameters (fits the drift table, if any).
    pub fn new(params: RateIntegratingGyroParams) -> Result<Self, SensorError> {
        const S: &str = "RateIntegratingGyro";
        let table = params.validate_and_fit()?;
        let (tau, h) = (params.time_constant_s, params.gain);
        let (kp, kd) = match params.loop_mode {
            GyroLoop::OpenLoop => (0.0, 0.0),
            GyroLoop::RateLoop => {
                let wn = 2.0 * std::f64::consts::PI * params.loop_natural_freq_hz;
                (
                    tau * wn * wn / h,
                    (2.0 * params.loop_damping_ratio * wn * tau - 1.0) / h,
                )
            }
        };
        let flicker = GaussMarkovBank::flicker(
            params.bias_instability_deg_per_hr * DEG_PER_HR_RAD_PER_S,
            params.flicker_min_time_s,
            params.flicker_max_time_s,
        );
        let arw = params.arw_deg_per_sqrt_hr * DEG_PER_SQRT_HR_RAD_PER_SQRT_S;
        let rrw = params.rrw_deg_per_hr_per_sqrt_hr * DEG_PER_HR_PER_SQRT_HR_RAD_PER_S_PER_SQRT_S;
        let pickoff = params.pickoff_noise_rad_per_sqrt_hz;
        let term = |term, process| SensorNoise { term, process };
        let noise = NoisePorts::new(
            Self::PHYSICAL_INPUTS,
            [
                term(
                    Self::ARW,
                    noise_process(
                        S,
                        "arw_deg_per_sqrt_hr",
                        params.arw_deg_per_sqrt_hr,
                        HeldWhiteNoise::from_ieee_coefficient(arw, "rad/s"),
                    )?,
                ),
                term(
                    Self::BIAS_INSTABILITY,
                    noise_process(
                        S,
                        "bias_instability_deg_per_hr",
                        params.bias_instability_deg_per_hr,
                        flicker.noise("rad/s"),
                    )?,
                ),
                term(
                    Self::RRW,
                    noise_process(
                        S,
                        "rrw_deg_per_hr_per_sqrt_hr",
                        params.rrw_deg_per_hr_per_sqrt_hr,
                        RandomWalkNoise::new(rrw, "rad/s"),
                    )?,
                ),
                term(
                    Self::DRIFT_PSD,
                    noise_process(S, "drift_psd", "the fitted table", table.noise("rad/s"))?,
                ),
                term(
                    Self::PICKOFF,
                    noise_process(
                        S,
                        "pickoff_noise_rad_per_sqrt_hz",
                        pickoff,
                        HeldWhiteNoise::from_ieee_coefficient(pickoff, "rad"),
                    )?,
                ),
            ],
        );
        let drift_ports = [
            Self::ARW,
            Self::BIAS_INSTABILITY,
            Self::RRW,
            Self::DRIFT_PSD,
        ]
        .into_iter()
        .filter_map(|t| noise.port(t))
        .collect();
        let pickoff_port = noise.port(Self::PICKOFF);
        let g = G_STANDARD_M_PER_S2;
        Ok(RateIntegratingGyro {
            kp,
            kd,
            sf: params.scale_factor_error_ppm * 1e-6,
            bias: params.bias_deg_per_hr * DEG_PER_HR_RAD_PER_S,
            g_ia: params.g_sensitivity_ia_deg_per_hr_per_g * DEG_PER_HR_RAD_PER_S / g,
            g_sra: params.g_sensitivity_sra_deg_per_hr_per_g * DEG_PER_HR_RAD_PER_S / g,
            g_is: params.anisoelastic_deg_per_hr_per_g2 * DEG_PER_HR_RAD_PER_S / (g * g),
            flicker,
            table,
            noise,
            drift_ports,
            pickoff_port,
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &RateIntegratingGyroParams {
        &self.params
    }

    /// Rate-loop gains `(K_p [1/s], K_d [1])`; `(0, 0)` in open loop.
    pub fn loop_gains(&self) -> (f64, f64) {
        (self.kp, self.kd)
    }

    /// The Gauss–Markov bank of the `bias_instability` term (rad/s).
    pub fn flicker_bank(&self) -> &GaussMarkovBank {
        &self.flicker
    }

    /// The Gauss–Markov bank of the `drift_psd` term, fitted to the table (rad/s).
    pub fn drift_table_bank(&self) -> &GaussMarkovBank {
        &self.table
    }

    /// Drift (rad/s): the bias, the noise ports that add to it and the g-sensitivities.
    #[inline]
    fn drift(&self, cx: &Ctx, f: &[f64]) -> f64 {
        let mut d = self.bias + self.g_ia * f[0] + self.g_sra * f[2] + self.g_is * f[0] * f[2];
        for &port in &self.drift_ports {
            d += cx.u(port);
        }
        d
    }

    /// The pickoff reading θ + n_po.
    #[inline]
    fn pickoff(&self, cx: &Ctx, theta: f64) -> f64 {
        match self.pickoff_port {
            Some(port) => theta + cx.u(port),
            None => theta,
        }
    }

    /// Small-angle linear model about zero rates, zero specific force and θ = 0: states
    /// `[θ, p]`, inputs the block's input ports stacked in order — `[case_rate (3),
    /// specific_force (3), torque_cmd]` then the enabled noise ports (`arw`,
    /// `bias_instability`, `rrw`, `drift_psd`, `pickoff`, each present only when enabled) —
    /// outputs `[float_angle, indicated_rate, sensed_rate]`. Drops the second-order coning terms,
    /// the anisoelastic term and the constant bias; the noise ports enter exactly (linearly).
    pub fn small_angle_linear_model(&self) -> LinearModel {
        let (tau, h) = (self.params.time_constant_s, self.params.gain);
        let (kp, kd, s1) = (self.kp, self.kd, 1.0 + self.sf);
        let ports = self.input_ports();
        let m = input_column(&ports, ports.len());
        let (w, f, cmd) = (
            input_column(&ports, 0),
            input_column(&ports, 1),
            input_column(&ports, 2),
        );
        let (ia, oa, sra) = (0, 1, 2);
        // States and outputs.
        let (theta, p) = (0, 1);
        let (float_angle, indicated, sensed) = (0, 1, 2);
        // θ̇ = p − ω_OA; ω_tg = kp (θ + n_po) + kd (p − ω_OA) + cmd
        let mut a = DMatrix::zeros(2, 2);
        let mut b = DMatrix::zeros(2, m);
        a[(theta, p)] = 1.0;
        b[(theta, w + oa)] = -1.0;
        // τ ṗ = h(ω_IA + g_ia f_IA + g_sra f_SRA + n_drift − ω_tg) − (p − ω_OA)
        a[(p, theta)] = -h * kp / tau;
        a[(p, p)] = (-h * kd - 1.0) / tau;
        b[(p, w + ia)] = h / tau;
        b[(p, w + oa)] = (h * kd + 1.0) / tau;
        b[(p, f + ia)] = h * self.g_ia / tau;
        b[(p, f + sra)] = h * self.g_sra / tau;
        b[(p, cmd)] = -h / tau;
        let mut c = DMatrix::zeros(3, 2);
        let mut d = DMatrix::zeros(3, m);
        c[(float_angle, theta)] = 1.0;
        c[(indicated, theta)] = s1 * kp;
        c[(indicated, p)] = s1 * kd;
        d[(indicated, w + oa)] = -s1 * kd;
        d[(indicated, cmd)] = s1;
        d[(sensed, w + ia)] = 1.0;
        d[(sensed, f + ia)] = self.g_ia;
        d[(sensed, f + sra)] = self.g_sra;
        for &port in &self.drift_ports {
            let n = input_column(&ports, port);
            b[(p, n)] = h / tau;
            d[(sensed, n)] = 1.0;
        }
        if let Some(port) = self.pickoff_port {
            let n = input_column(&ports, port);
            b[(p, n)] = -h * kp / tau;
            d[(float_angle, n)] = 1.0;
            d[(indicated, n)] = s1 * kp;
        }
        LinearModel { a, b, c, d }
    }
}

impl Block for RateIntegratingGyro {
    fn input_ports(&self) -> Vec<PortSpec> {
        let mut ports = vec![
            PortSpec::new("case_rate", 3, "rad/s"),
            PortSpec::new("specific_force", 3, "m/s^2"),
            PortSpec::scalar("torque_cmd", "rad/s"),
        ];
        ports.extend(self.noise.specs());
        ports
    }

    fn output_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::scalar("float_angle", "rad"),
            PortSpec::scalar("indicated_rate", "rad/s"),
            PortSpec::scalar("sensed_rate", "rad/s"),
        ]
    }

    fn continuous_states(&self) -> usize {
        2
    }

    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        let pickoff = Some(input) == self.pickoff_port;
        match (output, input) {
            // float_angle = θ + n_po
            (0, _) => pickoff,
            // indicated_rate = (1 + sf)·(kp·(θ + n_po) + kd·(p − ω_OA) + cmd)
            (1, 0) => self.kd != 0.0,
            (1, 2) => true,
            (1, _) => pickoff && self.kp != 0.0,
            // sensed_rate = ω_IA cos θ + ω_SRA sin θ + d(f, drift ports)
            (_, 0 | 1) => true,
            (_, 2) => false,
            (_, _) => self.drift_ports.contains(&input),
        }
    }

    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let w = cx.input(0);
        let f = cx.input(1);
        let cmd = cx.u(2);
        let (theta, p) = (cx.xc[0], cx.xc[1]);
        let theta_dot = p - w[1];
        let po = self.pickoff(cx, theta);
        let w_tg = self.kp * po + self.kd * theta_dot + cmd;
        let (s, c) = small_angle_sin_cos(theta);
        y.set(0, po);
        y.set(1, (1.0 + self.sf) * w_tg);
        y.set(2, w[0] * c + w[2] * s + self.drift(cx, f));
    }

    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let w = cx.input(0);
        let f = cx.input(1);
        let cmd = cx.u(2);
        let (theta, p) = (cx.xc[0], cx.xc[1]);
        let theta_dot = p - w[1];
        let po = self.pickoff(cx, theta);
        let w_tg = self.kp * po + self.kd * theta_dot + cmd;
        let (s, c) = small_angle_sin_cos(theta);
        let sensed = w[0] * c + w[2] * s + self.drift(cx, f);
        dx[0] = theta_dot;
        dx[1] = (self.params.gain * (sensed - w_tg) - theta_dot) / self.params.time_constant_s;
    }
}

impl NoisySensor for RateIntegratingGyro {
    fn noise_terms(&self) -> Vec<SensorNoise> {
        self.noise.terms()
    }
}

/// Earth's rotation rate resolved in case axes (eqs. 4–7).
///
/// `case_from_local` holds, row by row, the case's IA, OA and SRA unit vectors in the local-level
/// frame (north, east, down) at geodetic latitude `latitude_rad`; the result is `[ω_IA, ω_OA,
/// ω_SRA]` (rad/s) with Ω = 7.292115e-5 rad/s (15.041 deg/hr): `Ω_NED = Ω·(cos φ, 0, −sin φ)`.
/// An input axis at angle θ to the polar axis senses `Ω·cos θ` (eq. 4); a misalignment ε changes
/// that by `Ω·ε·sin θ` (eqs. 5–7).
pub fn earth_rate_in_case(latitude_rad: f64, case_from_local: &Matrix3<f64>) -> Vector3<f64> {
    let (s, c) = latitude_rad.sin_cos();
    case_from_local * Vector3::new(EARTH_RATE_RAD_PER_S * c, 0.0, -EARTH_RATE_RAD_PER_S * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Harness;
    use crate::units::ARCSEC_RAD;
    use std::f64::consts::PI;

    fn quiet(loop_mode: GyroLoop) -> RateIntegratingGyroParams {
        RateIntegratingGyroParams {
            loop_mode,
            bias_instability_deg_per_hr: 0.0,
            g_sensitivity_ia_deg_per_hr_per_g: 0.0,
            g_sensitivity_sra_deg_per_hr_per_g: 0.0,
            anisoelastic_deg_per_hr_per_g2: 0.0,
            ..Default::default()
        }
    }

    /// Case body rates `[IA, OA, SRA]` for small rotation-vector angles `(A_IA, A_SRA, A_OA)`
    /// (right-handed frame IA, SRA, OA) and their derivatives: `ω = J_r(φ)·φ̇`, exact.
    fn body_rates(phi: [f64; 3], phi_dot: [f64; 3]) -> [f64; 3] {
        let p = Vector3::from(phi);
        let pd = Vector3::from(phi_dot);
        let th = p.norm();
        let w = if th < 1e-300 {
            pd
        } else {
            let k = p.cross_matrix();
            let j = Matrix3::identity() - (1.0 - th.cos()) / (th * th) * k
                + (th - th.sin()) / (th * th * th) * k * k;
            j * pd
        };
        [w[0], w[2], w[1]]
    }

    /// Eq. 22 (correct as printed).
    fn eq22(v: [f64; 6], tau: f64, h: f64, w: f64) -> f64 {
        let [a, b, c, d, e, f] = v;
        let den = 2.0 * (1.0 + tau * tau * w * w);
        (a * (e + f * h) - d * (b + c * h)) * w / den
            - tau * (a * (b + c * h) + d * (e + f * h)) * w * w / den
    }

    /// Mean of `sensed_rate` over `avg_periods` whole periods after `settle_s`, with the case
    /// driven by eq. 21 (coefficients a..f), step = period/1000.
    fn simulated_mean_rate(
        gyro: &RateIntegratingGyro,
        v: [f64; 6],
        f_hz: f64,
        settle_s: f64,
        avg_periods: u64,
    ) -> f64 {
        let [a, b, c, d, e, f] = v;
        let w = 2.0 * PI * f_hz;
        let per_period = 1000u64;
        let h = 1.0 / (f_hz * per_period as f64);
        let settle = (settle_s * f_hz).ceil() as u64 * per_period;
        let n = settle + avg_periods * per_period;
        let hn = Harness::new(gyro, h, 1);
        let (mut sum, mut count) = (0.0, 0u64);
        let mut k = 0u64;
        hn.run(
            n,
            |t, u| {
                let (s, co) = (w * t).sin_cos();
                let phi = [c * s + f * co, a * s + d * co, b * s + e * co];
                let phid = [
                    w * (c * co - f * s),
                    w * (a * co - d * s),
                    w * (b * co - e * s),
                ];
                let r = body_rates(phi, phid);
                u[..3].copy_from_slice(&r);
                u[3..].fill(0.0);
            },
            |_, y| {
                k += 1;
                if k > settle {
                    sum += y[2];
                    count += 1;
                }
            },
        );
        sum / count as f64
    }

    #[test]
    fn coning_general_vibration_matches_eq22() {
        let gyro = RateIntegratingGyro::new(quiet(GyroLoop::OpenLoop)).unwrap();
        // Eq. 22 is second order in the amplitudes. The free float also integrates the rectified
        // rate itself (θ ramps at h·ω*), which adds a third-order term of relative size ~h·ε to
        // a whole-period average; ε = 1e-7 rad keeps it at ~3e-5, well inside 0.1 %.
        let eps = 1e-7;
        let v = [
            0.9 * eps,
            -0.4 * eps,
            0.3 * eps,
            0.5 * eps,
            0.8 * eps,
            -0.2 * eps,
        ];
        for &f_hz in &[0.5, 2.0] {
            let want = eq22(v, 0.2, 330.0, 2.0 * PI * f_hz);
            let got = simulated_mean_rate(&gyro, v, f_hz, 6.0, 20);
            eprintln!("coning f = {f_hz} Hz: simulated/eq. 22 = {:.6}", got / want);
            assert!(
                (got / want - 1.0).abs() < 1e-3,
                "f {f_hz}: simulated {got:e}, eq. 22 {want:e}"
            );
        }
    }

    /// The orientation of the vibration that maximises eq. 22 for a given ε²: a = 0, d = ε/√2,
    /// c = h·b, f = h·e, (b, e) ∝ −(1, τω)/√(1+h²). Derivation: with P = b + ch, Q = e + fh, eq. 22
    /// is `ω/(2(1+τ²ω²))·[a(Q − τωP) − d(P + τωQ)]`; for a given `b² + c²` the largest |P| is
    /// `√(1+h²)·√(b² + c²)` at (b, c) ∝ (1, h) (likewise Q), the bracket is at most
    /// `√(a² + d²)·√(1+τ²ω²)·√(P² + Q²)`, and the product of the two norms is largest when
    /// `a² + d² = b² + c² + e² + f² = ε²/2`, which gives eq. 32.
    fn worst_case(eps: f64, tau: f64, h: f64, w: f64) -> [f64; 6] {
        let rho = eps / 2f64.sqrt();
        let n = (1.0 + tau * tau * w * w).sqrt();
        let (r1, r2) = (rho / n, rho * tau * w / n);
        let g = (1.0 + h * h).sqrt();
        let (b, e) = (-r1 / g, -r2 / g);
        [0.0, b, h * b, eps / 2f64.sqrt(), e, h * e]
    }

    fn eq32(eps: f64, tau: f64, h: f64, w: f64) -> f64 {
        eps * eps * (1.0 + h * h).sqrt() * w / (4.0 * (1.0 + tau * tau * w * w).sqrt())
    }

    #[test]
    fn coning_worst_orientation_matches_eq32() {
        let gyro = RateIntegratingGyro::new(quiet(GyroLoop::OpenLoop)).unwrap();
        // Eq. 22 is second order in the amplitudes. The free float also integrates the rectified
        // rate itself (θ ramps at h·ω*), which adds a third-order term of relative size ~h·ε to
        // a whole-period average; ε = 1e-7 rad keeps it at ~3e-5, well inside 0.1 %.
        let eps = 1e-7;
        let f_hz = 1.0;
        let w = 2.0 * PI * f_hz;
        let v = worst_case(eps, 0.2, 330.0, w);
        let sq: f64 = v.iter().map(|x| x * x).sum();
        assert!((sq / (eps * eps) - 1.0).abs() < 1e-12);
        assert!((eq22(v, 0.2, 330.0, w) / eq32(eps, 0.2, 330.0, w) - 1.0).abs() < 1e-12);
        let got = simulated_mean_rate(&gyro, v, f_hz, 6.0, 20);
        let want = eq32(eps, 0.2, 330.0, w);
        eprintln!("worst orientation: simulated/eq. 32 = {:.6}", got / want);
        assert!(
            (got / want - 1.0).abs() < 1e-3,
            "simulated {got:e}, eq. 32 {want:e}"
        );
    }

    #[test]
    fn high_frequency_coning_sensitivity_is_0002_deg_per_hr_per_arcsec2() {
        let gyro = RateIntegratingGyro::new(quiet(GyroLoop::OpenLoop)).unwrap();
        let eps_arcsec = 0.02; // h·ε ≈ 3e-5: see coning_general_vibration_matches_eq22
        let eps = eps_arcsec * ARCSEC_RAD;
        let f_hz = 20.0;
        let w = 2.0 * PI * f_hz;
        let v = worst_case(eps, 0.2, 330.0, w);
        let got = simulated_mean_rate(&gyro, v, f_hz, 5.0, 20)
            / DEG_PER_HR_RAD_PER_S
            / (eps_arcsec * eps_arcsec);
        // Eq. 33 with the corrected constant 1/(4·206265) = 1.212e-6.
        let eq33 = 1.0 / (4.0 * 206_264.806) * w * (1.0 + 330f64.powi(2)).sqrt()
            / (1.0 + (0.2 * w).powi(2)).sqrt();
        eprintln!("20 Hz sensitivity: {got:.6} deg/hr/arcsec² (corrected eq. 33: {eq33:.6})");
        assert!(
            (got / eq33 - 1.0).abs() < 1e-3,
            "simulated {got}, eq. 33 {eq33}"
        );
        assert!(
            (got / 0.002 - 1.0).abs() < 0.01,
            "sensitivity {got} deg/hr/arcsec²"
        );
    }

    #[test]
    fn rate_loop_reads_sensed_rate_plus_errors_in_steady_state() {
        let g = G_STANDARD_M_PER_S2;
        let p = RateIntegratingGyroParams {
            bias_deg_per_hr: 0.01,
            scale_factor_error_ppm: 100.0,
            bias_instability_deg_per_hr: 0.0,
            g_sensitivity_ia_deg_per_hr_per_g: 0.2,
            g_sensitivity_sra_deg_per_hr_per_g: -0.05,
            anisoelastic_deg_per_hr_per_g2: 0.3,
            ..Default::default()
        };
        let gyro = RateIntegratingGyro::new(p).unwrap();
        let rate = 10.0 * DEG_PER_HR_RAD_PER_S;
        let f = [0.3 * g, 0.1 * g, 0.8 * g];
        let hn = Harness::new(&gyro, 1e-3, 2);
        let mut last = vec![];
        hn.run(
            5000,
            |_, u| {
                u.copy_from_slice(&[rate, 0.0, 0.0, f[0], f[1], f[2], 0.0]);
            },
            |_, y| last = y.to_vec(),
        );
        let drift_dph = 0.01 + 0.2 * 0.3 - 0.05 * 0.8 + 0.3 * 0.3 * 0.8;
        let want = (1.0 + 100e-6) * (rate + drift_dph * DEG_PER_HR_RAD_PER_S);
        assert!(
            (last[1] / want - 1.0).abs() < 1e-9,
            "indicated {} vs {want}",
            last[1]
        );
        let sensed = rate + drift_dph * DEG_PER_HR_RAD_PER_S;
        assert!((last[2] / sensed - 1.0).abs() < 1e-9);
    }

    #[test]
    fn rate_loop_poles_have_the_requested_frequency_and_damping() {
        let gyro = RateIntegratingGyro::new(RateIntegratingGyroParams::default()).unwrap();
        let lm = gyro.small_angle_linear_model();
        let ev = lm.a.complex_eigenvalues();
        let wn = 2.0 * PI * 10.0;
        for z in ev.iter() {
            assert!((z.norm() / wn - 1.0).abs() < 1e-12, "{z}");
            assert!((-z.re / z.norm() - 0.7).abs() < 1e-12, "{z}");
        }
    }

    /// Every noise term enabled (the drift table with a Figure-12-like shape).
    fn all_noise(loop_mode: GyroLoop) -> RateIntegratingGyroParams {
        RateIntegratingGyroParams {
            loop_mode,
            arw_deg_per_sqrt_hr: 1e-3,
            bias_instability_deg_per_hr: 1e-3,
            rrw_deg_per_hr_per_sqrt_hr: 1e-3,
            drift_psd: vec![[0.01, 1e-2], [0.1, 1e-4], [1.0, 1e-5]],
            pickoff_noise_rad_per_sqrt_hz: 1e-7,
            ..Default::default()
        }
    }

    #[test]
    fn small_angle_linear_model_is_the_jacobian_of_the_block() {
        for loop_mode in [GyroLoop::RateLoop, GyroLoop::OpenLoop] {
            let p = RateIntegratingGyroParams {
                scale_factor_error_ppm: 300.0,
                anisoelastic_deg_per_hr_per_g2: 0.0,
                ..all_noise(loop_mode)
            };
            let gyro = RateIntegratingGyro::new(p).unwrap();
            let lm = gyro.small_angle_linear_model();
            // The block's Jacobian at rest, by the dynamics crate's central-difference
            // linearisation (the gyro declares no exact linear model), with every input port —
            // the noise ports too, as the linear analysis sees them — exported in port order.
            let ports = gyro.input_ports();
            let mut b = padsim_dynamics::DiagramBuilder::new();
            let g = b.add("gyro", gyro);
            for port in &ports {
                b.export_input(&port.name, g, &port.name);
            }
            for port in ["float_angle", "indicated_rate", "sensed_rate"] {
                b.export_output(port, g, port);
            }
            let diagram = b.build().unwrap();
            let op = padsim_dynamics::OperatingPoint {
                t_s: 0.0,
                state: None,
                inputs: Vec::new(),
            };
            let num = padsim_dynamics::linearize(&diagram, &op).unwrap();
            assert_eq!(
                lm.b.ncols(),
                7 + 5,
                "{loop_mode:?}: one column per noise term"
            );
            let close =
                |name: &str, x: &nalgebra::DMatrix<f64>, y: &nalgebra::DMatrix<f64>, floor: f64| {
                    assert_eq!(x.shape(), y.shape(), "{name} shape");
                    for (i, j) in (0..x.nrows()).flat_map(|i| (0..x.ncols()).map(move |j| (i, j))) {
                        let (a, e) = (x[(i, j)], y[(i, j)]);
                        assert!(
                            (a - e).abs() <= 1e-6 * e.abs().max(floor),
                            "{loop_mode:?} {name}[{i},{j}]: {a} vs {e}"
                        );
                    }
                };
            close("A", &num.a, &lm.a, 1.0);
            close("C", &num.c, &lm.c, 1.0);
            close("B", &num.b, &lm.b, 1e-6);
            close("D", &num.d, &lm.d, 1e-6);
            // Every input a port's output reads directly is declared as feedthrough (else the
            // diagram's evaluation order would be wrong).
            let gyro = diagram.block("gyro").unwrap();
            for (k, port) in ports.iter().enumerate() {
                let c0 = input_column(&ports, k);
                for out in 0..3 {
                    let reads = (c0..c0 + port.size).any(|j| lm.d[(out, j)] != 0.0);
                    assert!(
                        !reads || gyro.direct_feedthrough(k, out),
                        "{loop_mode:?}: output {out} reads `{}` directly",
                        port.name
                    );
                }
            }
        }
    }

    #[test]
    fn noise_ports_are_the_enabled_terms_in_order_with_their_units() {
        let gyro = RateIntegratingGyro::new(all_noise(GyroLoop::RateLoop)).unwrap();
        let terms = gyro.noise_terms();
        let names: Vec<&str> = terms.iter().map(|t| t.term).collect();
        assert_eq!(
            names,
            ["arw", "bias_instability", "rrw", "drift_psd", "pickoff"]
        );
        let ports = gyro.input_ports();
        assert_eq!(ports.len(), 3 + terms.len());
        for (port, t) in ports[3..].iter().zip(&terms) {
            assert_eq!(*port, PortSpec::scalar(t.term, t.process.unit()));
        }
        let units: Vec<&str> = terms.iter().map(|t| t.process.unit()).collect();
        assert_eq!(units, ["rad/s", "rad/s", "rad/s", "rad/s", "rad"]);
        assert_eq!(gyro.discrete_states(), 0);
        // The IEEE coefficients become one-sided levels 2N² (SI); the banks are the designs.
        let h = 1e-3;
        let n_arw = 1e-3 * DEG_PER_SQRT_HR_RAD_PER_SQRT_S;
        assert!((terms[0].process.psd(0.0, h) / (2.0 * n_arw * n_arw) - 1.0).abs() < 1e-15);
        assert!((terms[4].process.psd(0.0, h) / (2.0 * 1e-14) - 1.0).abs() < 1e-15);
        let k = 1e-3 * DEG_PER_HR_PER_SQRT_HR_RAD_PER_S_PER_SQRT_S;
        let f = 0.3;
        let rrw = k * k / (2.0 * PI * PI * f * f);
        assert!((terms[2].process.psd(f, h) / rrw - 1.0).abs() < 1e-15);
        for (t, bank) in [
            (&terms[1], gyro.flicker_bank()),
            (&terms[3], gyro.drift_table_bank()),
        ] {
            // The held realisation's PSD tends to the bank's continuous PSD well below 1/h.
            for f in [1e-3, 1e-2, 0.1] {
                let r = t.process.psd(f, h) / bank.psd_one_sided(f);
                assert!((r - 1.0).abs() < 1e-3, "{}: f {f}: {r}", t.term);
            }
        }
        // Only the enabled terms have ports.
        let one = RateIntegratingGyro::new(RateIntegratingGyroParams {
            rrw_deg_per_hr_per_sqrt_hr: 1e-3,
            ..quiet(GyroLoop::RateLoop)
        })
        .unwrap();
        let names: Vec<String> = one.input_ports().into_iter().map(|p| p.name).collect();
        assert_eq!(names, ["case_rate", "specific_force", "torque_cmd", "rrw"]);
    }

    #[test]
    fn a_quiet_gyro_has_its_old_ports_and_no_discrete_state() {
        for loop_mode in [GyroLoop::RateLoop, GyroLoop::OpenLoop] {
            let gyro = RateIntegratingGyro::new(quiet(loop_mode)).unwrap();
            assert_eq!(
                gyro.input_ports(),
                vec![
                    PortSpec::new("case_rate", 3, "rad/s"),
                    PortSpec::new("specific_force", 3, "m/s^2"),
                    PortSpec::scalar("torque_cmd", "rad/s"),
                ]
            );
            assert_eq!(gyro.output_ports().len(), 3);
            assert_eq!(gyro.discrete_states(), 0);
            assert!(gyro.noise_terms().is_empty());
            let lm = gyro.small_angle_linear_model();
            assert_eq!((lm.b.ncols(), lm.d.ncols()), (7, 7));
        }
    }

    #[test]
    fn invalid_parameters_are_named() {
        let cases: Vec<(RateIntegratingGyroParams, &str)> = vec![
            (
                RateIntegratingGyroParams {
                    time_constant_s: -0.1,
                    ..Default::default()
                },
                "time_constant_s",
            ),
            (
                RateIntegratingGyroParams {
                    gain: 0.0,
                    ..Default::default()
                },
                "gain",
            ),
            (
                RateIntegratingGyroParams {
                    arw_deg_per_sqrt_hr: -1.0,
                    ..Default::default()
                },
                "arw_deg_per_sqrt_hr",
            ),
            (
                RateIntegratingGyroParams {
                    bias_instability_deg_per_hr: -1.0,
                    ..Default::default()
                },
                "bias_instability_deg_per_hr",
            ),
            (
                RateIntegratingGyroParams {
                    rrw_deg_per_hr_per_sqrt_hr: f64::NAN,
                    ..Default::default()
                },
                "rrw_deg_per_hr_per_sqrt_hr",
            ),
            (
                RateIntegratingGyroParams {
                    flicker_max_time_s: 0.5,
                    ..Default::default()
                },
                "flicker_max_time_s",
            ),
            (
                RateIntegratingGyroParams {
                    loop_damping_ratio: 0.01,
                    ..Default::default()
                },
                "loop_damping_ratio",
            ),
            (
                RateIntegratingGyroParams {
                    pickoff_noise_rad_per_sqrt_hz: -1e-9,
                    ..Default::default()
                },
                "pickoff_noise_rad_per_sqrt_hz",
            ),
            (
                RateIntegratingGyroParams {
                    drift_psd: vec![[1.0, 1.0], [0.5, 2.0]],
                    ..Default::default()
                },
                "drift_psd",
            ),
            (
                RateIntegratingGyroParams {
                    drift_psd: vec![[0.1, 1.0], [1.0, 100.0]],
                    ..Default::default()
                },
                "drift_psd",
            ),
        ];
        for (p, name) in cases {
            let e = RateIntegratingGyro::new(p).unwrap_err();
            assert_eq!(e.param(), name, "{e}");
            assert!(e.to_string().contains(name), "{e}");
        }
        RateIntegratingGyroParams::default().validate().unwrap();
        RateIntegratingGyroParams::airborne().validate().unwrap();
        let e = RateIntegratingGyro::new(RateIntegratingGyroParams {
            loop_natural_freq_hz: 10.0,
            ..RateIntegratingGyroParams::airborne()
        })
        .unwrap_err();
        assert_eq!(e.param(), "loop_damping_ratio");
        // The airborne loop's lowest natural frequency for ζ = 0.7 is 1/(2·0.7·τ)/2π = 113.68 Hz.
        for (f_hz, ok) in [(113.6, false), (113.7, true)] {
            let p = RateIntegratingGyroParams {
                loop_natural_freq_hz: f_hz,
                ..RateIntegratingGyroParams::airborne()
            };
            assert_eq!(p.validate().is_ok(), ok, "{f_hz} Hz");
        }
        assert!(serde_json::from_str::<RateIntegratingGyroParams>(r#"{"bias": 1}"#).is_err());
        let p: RateIntegratingGyroParams =
            serde_json::from_str(r#"{"loop_mode": "open-loop"}"#).unwrap();
        assert_eq!(p.loop_mode, GyroLoop::OpenLoop);
    }

    #[test]
    fn earth_rate_projects_onto_the_case_axes() {
        let lat = 42.36f64.to_radians();
        // IA north, OA east, SRA down.
        let m = Matrix3::identity();
        let w = earth_rate_in_case(lat, &m);
        assert!((w[0] - EARTH_RATE_RAD_PER_S * lat.cos()).abs() < 1e-18);
        assert!(w[1].abs() < 1e-18);
        assert!((w[2] + EARTH_RATE_RAD_PER_S * lat.sin()).abs() < 1e-18);
        // IA along the polar axis (north tilted up by the latitude) senses the full rate (eq. 4).
        let ia = Vector3::new(lat.cos(), 0.0, -lat.sin());
        let m = Matrix3::from_rows(&[
            ia.transpose(),
            Vector3::y().transpose(),
            ia.cross(&Vector3::y()).transpose(),
        ]);
        let w = earth_rate_in_case(lat, &m);
        assert!((w[0] / EARTH_RATE_RAD_PER_S - 1.0).abs() < 1e-14);
        assert!((EARTH_RATE_RAD_PER_S / DEG_PER_HR_RAD_PER_S - 15.041).abs() < 1e-3);
        // Eqs. 5–7: IA perpendicular to the polar axis (east), misaligned by ε = 1 arcsec towards
        // the pole, senses Ω·sin ε = 7.29e-5 deg/hr (the note's 7.3e-5 per arcsec, with 15.041).
        let pole = Vector3::new(lat.cos(), 0.0, -lat.sin());
        let e = ARCSEC_RAD;
        let ia = Vector3::y() * e.cos() + pole * e.sin();
        let m = Matrix3::from_rows(&[
            ia.transpose(),
            pole.transpose(),
            ia.cross(&pole).transpose(),
        ]);
        let err_dph = earth_rate_in_case(lat, &m)[0] / DEG_PER_HR_RAD_PER_S;
        assert!((err_dph - 7.292e-5).abs() < 1e-8, "{err_dph}");
    }
}

/// `(sin θ, cos θ)`, by Taylor series for the float angles a captured gyro sees (|θ| ≤ 1e-3 rad:
/// the first omitted terms are θ⁶/5040 ≤ 2e-22 relative for sin and θ⁸/40320 ≤ 3e-29 for cos,
/// far below rounding) and by libm otherwise. The float
/// angle enters every stage of every step, and libm's `sin_cos` was ~8 % of a platform run.
#[inline]
fn small_angle_sin_cos(theta: f64) -> (f64, f64) {
    if theta.abs() <= 1e-3 {
        let t2 = theta * theta;
        let s = theta * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0));
        let c = 1.0 - t2 / 2.0 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0));
        (s, c)
    } else {
        theta.sin_cos()
    }
}

#[cfg(test)]
mod small_angle_tests {
    #[test]
    fn small_angle_sin_cos_matches_libm() {
        for k in -1000..=1000 {
            let th = k as f64 * 1.0e-6 + 3.0e-10;
            let (s, c) = super::small_angle_sin_cos(th);
            let (s0, c0) = th.sin_cos();
            assert!(
                (s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs(),
                "sin {th}: {s} vs {s0}"
            );
            assert!(
                (c - c0).abs() <= 2.0 * f64::EPSILON,
                "cos {th}: {c} vs {c0}"
            );
        }
        assert_eq!(super::small_angle_sin_cos(0.5), 0.5f64.sin_cos());
    }
}
