//! `gyro-accel-servo`: the servo-levelled platform of the note's Figure 29 (Section IV, "Gyroscope
//! Test Station"): the MIT platform's drive and torque motor, controlled by a gyro at middle
//! frequencies and by an accelerometer at low frequency, and fixed to the floor above the
//! active cutoff; no passive stage. One stage on any base.
//!
//! # Block diagram (per leveling axis a ∈ {x: tilt about north, y: tilt about east})
//!
//! ```text
//!   base θ₀ ──►(+) δ = θ₀ − φ ─────────────────────────────┬──────────────────────┐
//!               ▲ −                                         │ platform             │
//!               │                            accelerometer (τa) along the          │
//!               │                            horizontal that reads δ + α/g         │
//!               │                                m = (δ + α/g + ε_a)/(1 + τa s)    │
//!               │                                           │                      │
//!               │                         erection  ω_cmd = −K·L₁(s)·m             │
//!               │                                           │ (+ nominal Earth rate│
//!               │                                           ▼  about IA)           │
//!               │                         gyro (τg, h), IA along the axis ◄────────┘
//!               │                           τg θ̈ + θ̇ = h(δ̇ + ε_g − ω_cmd)   (inertial rate
//!               │                                           │ float angle θ    − its nominal)
//!               │                                      L₂(s)│
//!               └── φ ◄── servo: (I/C) φ̈ + φ̇ = (K_g/h)·G(s)·L₂·θ
//! ```
//!
//! The gyro's reference is erected to the apparent vertical by torquing it at `ω_cmd`: below the
//! transition frequency `K/2π` the accelerometer holds the platform (to the apparent vertical:
//! it cannot tell `a/g` from tilt), above it the gyro holds it in inertial space, and above the
//! servo loop's bandwidth — where the gyro's noise would dominate — the drive leaves the platform
//! on the floor (`δ → θ₀`). `α = σ·a_c` is the base's horizontal acceleration that reads as the
//! axis's tilt (`−a_y` for x, `+a_x` for y; [`LevelingAxis::tilt_accel`]).
//!
//! # Equations (the note prints only the result, below Figure 29)
//! With `S(s) = (K_g/h)·G L₂/(s(1 + (I/C)s))` (K_g = `servo_gain_per_s`), `Q(s) = τg s² + s − hω_SRA` and
//! `M(s) = hK c₁ L₁/(1 + τa s) − hD_SRA` (c₁ the accelerometer's scale factor, `D_SRA` the gyro's
//! g-sensitivity along its spin axis, which feels `−g(δ + α/g)`; `ω_SRA`, `c_OA` the nominal
//! Earth rate along the gyro's spin axis and its pick-up `c_OA·δ` about the output axis, both
//! zero for axis x):
//!
//! ```text
//!  δ/θ₀    = Q / (Q + S·(h s − τg c_OA s + M))
//!  δ/(α/g) = −S·M / (Q + S·(h s − τg c_OA s + M))
//!  loop:  s(1+(I/C)s)·d_G d_L₂ (1+τa s) d_L₁ Q
//!         + (K_g/h) n_G n_L₂ [ ((h − τg c_OA) s − hD_SRA)(1+τa s) d_L₁ + hK c₁ n_L₁ ] = 0
//! ```
//!
//! (`n`, `d`: numerator and denominator of each network). With a tight servo and no Earth-rate
//! terms this is the note's Figure 29 result, `δ = [θ₀ + F·ξ]/(1 + F)` in terms of the servo
//! loop `F = S·h s/Q` and the gyro reference's error
//! `ξ = −[ε_g(1 + τa s) + K L ε_a]/(s(1 + τa s) + K L)`, the note's ε_a being "the disturbance
//! signal caused by horizontal acceleration", α/g here, and ε_g the gyro's drift (the note writes
//! the result with its `F(S)` standing for `1/F`: its δ follows θ₀ where `F(S) → ∞`).
//!
//! For axis y the control gyro's spin axis points south and feels the Earth rate's north
//! component: `−hω_SRA` = 0.018 1/s at 42.4° N makes its float a rate gyro below ~0.003 Hz, so
//! that axis rejects slow ground tilt as `s` rather than `s²` (|δ/θ₀| = 3e-4 against 1e-6 for
//! axis x at 1e-5 Hz). The linearised diagram has it; the closed form above includes it.
//!
//! # Parameters and assumptions
//! The note names the parameters (τa, K, τg; filters L₁, L₂, G) but gives Figure 29 no values
//! and its figure is lost; so, **assumed**: L₁ sits in the erection path, L₂ on the gyro's
//! pickoff signal, G at the torque motor (as in the MIT platform, Figure 5); the drive and
//! torque motor are the MIT platform's (I/C = 3 s; the note proposes Figure 29 as that platform
//! "by the addition of a gyroscope instrument"); the transition frequency is Nortronics' 0.0015
//! cps (Section I); the servo's gain puts the gyro loop's crossover at 0.3 rad/s (0.047 Hz, phase
//! margin 45°). The control gyro is the note's reference instrument (0.1 millideg/hr drift,
//! `sensors`' defaults) run open loop; the accelerometer is `sensors`' force-rebalance model with
//! τa = 1 s (assumed: an output filter well above the transition, slow enough not to set the
//! step). Each control gyro senses the platform's inertial rate about its axis, Earth rate
//! included, and is torqued by the nominal Earth-rate component about its input axis at
//! the site's latitude ([`PlatformBuild::latitude_rad`], as the gyro under test's reference is
//! subtracted).
//!
//! Blocks (`prefix` = `active` in this design): `active/drive` ([`LevelingDrive`]),
//! `active/specific_force` ([`SpecificForce`]), per axis `active/gyro_case_x` ([`CaseAxes`]),
//! `active/gyro_x` (`sensors::RateIntegratingGyro`; its noise terms are the disturbances
//! `active/gyro_x/…`), `active/accel_input_x`, `active/accel_x`
//! (`sensors::ForceRebalanceAccel`, noise `active/accel_x/…`), `active/erection_x`,
//! `active/torque_cmd_x`, optionally `active/gyro_network_x`, and `active/servo_x`
//! ([`LevelingServo`]).

use nalgebra::{Complex, DMatrix};
use padsim_dynamics::Block;
use padsim_dynamics::blocks::{Gain, LeadLag, Sum};
use padsim_sensors::{
    ForceRebalanceAccel, ForceRebalanceAccelParams, GyroLoop, RateIntegratingGyro,
    RateIntegratingGyroParams, SensorError,
};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::PlatformError;
use crate::blocks::{CaseAxes, LevelingServo, SpecificForce, drive_ports, specific_force_ports};
use crate::designs::LeadLagParams;
use crate::designs::passive_inertia::format_poles;
use crate::frame::{
    DEG_PER_HR_RAD_S, LevelingAxis, STANDARD_GRAVITY_M_S2, cross, earth_rate_local,
};
use crate::stage::{DesignDef, Motion, PlatformBuild, PortRef};

/// The registry name.
pub const NAME: &str = "gyro-accel-servo";

/// The stage's block-name prefix in this design (and under `active-over-passive`).
pub const PREFIX: &str = "active";

/// Parameters of `gyro-accel-servo` (Figure 29). See the [module docs](self) for the loop and
/// the assumptions behind the defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroAccelServoParams {
    /// The control gyro on each leveling axis (τg is its `time_constant_s`, h its `gain`); must
    /// run open loop. Default: `sensors`' defaults (τg = 0.2 s, h = 330, bias instability 1e-4
    /// deg/hr — the note's reference gyro —, g-sensitivity 0.1 deg/hr/g) in open loop, the
    /// anisoelastic term off (it is second order).
    pub gyro: RateIntegratingGyroParams,
    /// The control accelerometer on each leveling axis (τa is its `time_constant_s`). Default:
    /// `sensors`' defaults (no error terms) with τa = 1 s.
    pub accelerometer: ForceRebalanceAccelParams,
    /// Erection gain K (1/s): the gyro is torqued at `−K·L₁·(indicated tilt)`; the transition
    /// from accelerometer to gyro control is at `K/2π`. Default `2π·0.0015` = 0.009 425 1/s
    /// (Nortronics' 0.0015 cps, Section I).
    pub erection_gain_per_s: f64,
    /// L₁: network in the erection path. Default none.
    pub erection_network: Option<LeadLagParams>,
    /// L₂: network on the gyro's pickoff signal, before the servo. Default none.
    pub gyro_network: Option<LeadLagParams>,
    /// The gyro loop's gain `K_g` (1/s): drive rate per radian of platform error the gyro
    /// sees (the torque-motor gain over the drive's damping, `K₁/C`, times the gyro's gain h).
    /// Default 0.4 1/s: with I/C = 3 s and τg = 0.2 s the loop
    /// `F = K_g/(s(1 + (I/C)s)(1 + τg s))` crosses 1 at 0.3 rad/s with 45° of phase margin.
    pub servo_gain_per_s: f64,
    /// The drive's moment of inertia over damping, I/C (s). Default 3 s (the MIT platform's).
    pub inertia_over_damping_s: f64,
    /// G: network at the torque motor (as in Figure 5). Default none.
    pub servo_network: Option<LeadLagParams>,
}

/// The control gyro's default: `sensors`' defaults, open loop, no anisoelastic term.
pub fn control_gyro() -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        loop_mode: GyroLoop::OpenLoop,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        ..Default::default()
    }
}

impl Default for GyroAccelServoParams {
    fn default() -> Self {
        GyroAccelServoParams {
            gyro: control_gyro(),
            accelerometer: ForceRebalanceAccelParams {
                time_constant_s: 1.0,
                ..Default::default()
            },
            erection_gain_per_s: 2.0 * PI * 0.0015,
            erection_network: None,
            gyro_network: None,
            servo_gain_per_s: 0.4,
            inertia_over_damping_s: 3.0,
            servo_network: None,
        }
    }
}

/// A polynomial in s, ascending powers.
type Poly = Vec<f64>;

fn poly_mul(a: &[f64], b: &[f64]) -> Poly {
    let mut p = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            p[i + j] += x * y;
        }
    }
    p
}

fn poly_add(a: &[f64], b: &[f64]) -> Poly {
    let mut p = vec![0.0; a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        p[i] += x;
    }
    for (i, x) in b.iter().enumerate() {
        p[i] += x;
    }
    p
}

fn poly_scale(a: &[f64], k: f64) -> Poly {
    a.iter().map(|x| x * k).collect()
}

/// The roots of `p` (ascending; trailing zeros dropped), by
/// [`padsim_dynamics::polynomial_roots`] (which takes descending coefficients).
pub(crate) fn poly_roots(p: &[f64]) -> Result<Vec<Complex<f64>>, PlatformError> {
    let mut p = p.to_vec();
    while p.len() > 1 && p[p.len() - 1] == 0.0 {
        p.pop();
    }
    p.reverse();
    padsim_dynamics::polynomial_roots(&p).map_err(PlatformError::Dynamics)
}

/// `(numerator, denominator)` of an optional lead-lag network, ascending.
fn network(n: &Option<LeadLagParams>) -> (Poly, Poly) {
    match n {
        None => (vec![1.0], vec![1.0]),
        Some(n) => (
            vec![1.0, n.lead_time_constant_s],
            vec![1.0, n.lag_time_constant_s],
        ),
    }
}

/// `n(s)/d(s)` of an optional network at `s`.
fn network_at(n: &Option<LeadLagParams>, s: Complex<f64>) -> Complex<f64> {
    match n {
        None => Complex::new(1.0, 0.0),
        Some(n) => (s * n.lead_time_constant_s + 1.0) / (s * n.lag_time_constant_s + 1.0),
    }
}

/// The constants of one axis's loop.
#[derive(Clone, Copy, Debug)]
struct AxisLoop {
    /// Gyro τg (s) and h.
    tau: f64,
    h: f64,
    /// Nominal Earth rate along the gyro's SRA (rad/s) and the OA pick-up of the axis's own
    /// tilt (rad/s per rad).
    w_sra: f64,
    c_oa: f64,
    /// The gyro's SRA g-sensitivity, rad/s per rad of apparent tilt.
    d_sra: f64,
    /// Accelerometer τa (s) and scale factor c₁.
    tau_a: f64,
    c1: f64,
    /// K, K_g, I/C.
    k: f64,
    ks_h: f64,
    t: f64,
}

/// The gyro's case axes on `axis`: IA along the axis, OA down, SRA = OA × IA (so that
/// IA × SRA = OA, as `sensors::RateIntegratingGyro` requires).
pub fn control_gyro_axes(axis: LevelingAxis) -> [[f64; 3]; 3] {
    let ia = axis.unit();
    let oa = [0.0, 0.0, 1.0];
    [ia, oa, cross(oa, ia)]
}

fn bad(design: &'static str, param: String, reason: impl Into<String>) -> PlatformError {
    PlatformError::InvalidParameter {
        design,
        param,
        reason: reason.into(),
    }
}

fn sensor_error(design: &'static str, path: String, e: SensorError) -> PlatformError {
    bad(design, format!("{path}.{}", e.param()), e.to_string())
}

impl GyroAccelServoParams {
    fn axis_loop(&self, axis: LevelingAxis, latitude_rad: f64) -> AxisLoop {
        let omega = earth_rate_local(latitude_rad);
        let [_, oa, sra] = control_gyro_axes(axis);
        let w_sra = crate::frame::dot(sra, omega);
        // OA pick-up of the attitude: (e_OA × Ω)·θ; its own-axis component.
        let c_oa = cross(oa, omega)[axis.index()];
        AxisLoop {
            tau: self.gyro.time_constant_s,
            h: self.gyro.gain,
            w_sra,
            c_oa,
            d_sra: self.gyro.g_sensitivity_sra_deg_per_hr_per_g * DEG_PER_HR_RAD_S,
            tau_a: self.accelerometer.time_constant_s,
            c1: 1.0 + self.accelerometer.scale_factor_error_ppm * 1e-6,
            k: self.erection_gain_per_s,
            ks_h: self.servo_gain_per_s,
            t: self.inertia_over_damping_s,
        }
    }

    /// `(Q, S, M, A)` of the module docs at `s` for `axis`.
    fn terms(
        &self,
        axis: LevelingAxis,
        latitude_rad: f64,
        s: Complex<f64>,
    ) -> (Complex<f64>, Complex<f64>, Complex<f64>, Complex<f64>) {
        let l = self.axis_loop(axis, latitude_rad);
        let one = Complex::new(1.0, 0.0);
        let q = s * s * l.tau + s - l.h * l.w_sra;
        let g = network_at(&self.servo_network, s) * network_at(&self.gyro_network, s);
        let srv = g * l.ks_h / (s * (one + s * l.t));
        let m = network_at(&self.erection_network, s) * (l.h * l.k * l.c1) / (one + s * l.tau_a)
            - l.h * l.d_sra;
        let a = s * (l.h - l.tau * l.c_oa) + m;
        // S = (K_g/h)·G·L₂/(s(1+Ts)): the drive rate per radian of float angle.
        (q, srv / l.h, m, a)
    }

    /// `δ/θ₀` of `axis` at `f_hz` at a site of latitude `latitude_rad` (the module docs'
    /// closed form; exact for the diagram when the other axis does not feed this one — at the
    /// equator with no IA g-sensitivity — and within the Earth-rate cross-couplings, ~1e-5,
    /// otherwise).
    pub fn delta_over_theta(
        &self,
        axis: LevelingAxis,
        latitude_rad: f64,
        f_hz: f64,
    ) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let (q, srv, _, a) = self.terms(axis, latitude_rad, s);
        q / (q + srv * a)
    }

    /// `δ/(a/g)` of `axis` at `f_hz`: over the base's acceleration (in g) along the horizontal
    /// that reads as the axis's tilt (east for x, north for y): `σ·(−S M)/(Q + S A)`.
    pub fn delta_over_accel_g(
        &self,
        axis: LevelingAxis,
        latitude_rad: f64,
        f_hz: f64,
    ) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let (q, srv, m, a) = self.terms(axis, latitude_rad, s);
        let (_, sigma) = axis.tilt_accel();
        -srv * m * sigma / (q + srv * a)
    }

    /// The gyro (servo) loop `F(j2πf) = K_g·G·L₂/(s(1 + (I/C)s)(1 + τg s))` (Earth-rate
    /// terms left out).
    pub fn gyro_loop(&self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let one = Complex::new(1.0, 0.0);
        network_at(&self.servo_network, s)
            * network_at(&self.gyro_network, s)
            * self.servo_gain_per_s
            / (s * (one + s * self.inertia_over_damping_s) * (one + s * self.gyro.time_constant_s))
    }

    /// The gyro loop's bandwidth (Hz): the highest frequency where `|F| = 1`, on a log grid
    /// from 1e-9 to 1e4 Hz refined by bisection.
    pub fn gyro_loop_bandwidth_hz(&self) -> f64 {
        let n = 2600;
        let f = |k: usize| 10f64.powf(-9.0 + 13.0 * k as f64 / n as f64);
        let Some(k) = (0..=n).rev().find(|&k| self.gyro_loop(f(k)).norm() >= 1.0) else {
            return 0.0;
        };
        if k == n {
            return f(n);
        }
        let (mut lo, mut hi) = (f(k).ln(), f(k + 1).ln());
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if self.gyro_loop(mid.exp()).norm() >= 1.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        (0.5 * (lo + hi)).exp()
    }

    /// The transition frequency `K/2π` (Hz).
    pub fn transition_freq_hz(&self) -> f64 {
        self.erection_gain_per_s / (2.0 * PI)
    }

    /// The characteristic polynomial of `axis`'s loop at latitude `latitude_rad` (ascending;
    /// the module docs' "loop").
    pub fn characteristic_polynomial(&self, axis: LevelingAxis, latitude_rad: f64) -> Vec<f64> {
        let l = self.axis_loop(axis, latitude_rad);
        let (ng, dg) = network(&self.servo_network);
        let (n2, d2) = network(&self.gyro_network);
        let (n1, d1) = network(&self.erection_network);
        let lag_a = [1.0, l.tau_a];
        let q = [-l.h * l.w_sra, 1.0, l.tau];
        let mut lhs = poly_mul(&[0.0, 1.0], &[1.0, l.t]);
        for p in [&dg, &d2, &d1] {
            lhs = poly_mul(&lhs, p);
        }
        lhs = poly_mul(&poly_mul(&lhs, &lag_a), &q);
        let inner = poly_add(
            &poly_mul(
                &poly_mul(&[-l.h * l.d_sra, l.h - l.tau * l.c_oa], &lag_a),
                &d1,
            ),
            &poly_scale(&n1, l.h * l.k * l.c1),
        );
        let rhs = poly_scale(&poly_mul(&poly_mul(&ng, &n2), &inner), l.ks_h / l.h);
        poly_add(&lhs, &rhs)
    }

    /// The poles of `axis`'s loop at latitude `latitude_rad` (the roots of its characteristic
    /// polynomial).
    pub fn loop_poles(
        &self,
        axis: LevelingAxis,
        latitude_rad: f64,
    ) -> Result<Vec<Complex<f64>>, PlatformError> {
        poly_roots(&self.characteristic_polynomial(axis, latitude_rad))
    }

    /// Check every field (errors name the parameter as `{path}field`), that the transition
    /// frequency is below the gyro loop's bandwidth, and each axis's loop for stability (its
    /// unstable poles in the message).
    pub fn validate_at(&self, design: &'static str, path: &str) -> Result<(), PlatformError> {
        let key = |k: &str| format!("{path}{k}");
        self.gyro
            .validate()
            .map_err(|e| sensor_error(design, key("gyro"), e))?;
        if self.gyro.loop_mode != GyroLoop::OpenLoop {
            return Err(bad(
                design,
                key("gyro.loop_mode"),
                "must be \"open-loop\": the control gyro's float angle is the servo's error \
                 signal and its torquer takes the erection command",
            ));
        }
        self.accelerometer
            .validate()
            .map_err(|e| sensor_error(design, key("accelerometer"), e))?;
        if self.accelerometer.angular_accel_sensitivity_m != 0.0 {
            return Err(bad(
                design,
                key("accelerometer.angular_accel_sensitivity_m"),
                format!(
                    "must be 0 here (the stage provides no angular acceleration), got {}",
                    self.accelerometer.angular_accel_sensitivity_m
                ),
            ));
        }
        for (name, v, unit) in [
            ("erection_gain_per_s", self.erection_gain_per_s, "1/s"),
            ("servo_gain_per_s", self.servo_gain_per_s, "1/s"),
            ("inertia_over_damping_s", self.inertia_over_damping_s, "s"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    design,
                    key(name),
                    format!("must be finite and > 0 ({unit}), got {v}"),
                ));
            }
        }
        for (name, n) in [
            ("erection_network", &self.erection_network),
            ("gyro_network", &self.gyro_network),
            ("servo_network", &self.servo_network),
        ] {
            if let Some(n) = n {
                if !(n.lead_time_constant_s.is_finite() && n.lead_time_constant_s >= 0.0) {
                    return Err(bad(
                        design,
                        key(&format!("{name}.lead_time_constant_s")),
                        format!(
                            "must be finite and >= 0 (s), got {}",
                            n.lead_time_constant_s
                        ),
                    ));
                }
                if !(n.lag_time_constant_s.is_finite() && n.lag_time_constant_s > 0.0) {
                    return Err(bad(
                        design,
                        key(&format!("{name}.lag_time_constant_s")),
                        format!("must be finite and > 0 (s), got {}", n.lag_time_constant_s),
                    ));
                }
            }
        }
        let (ft, fc) = (self.transition_freq_hz(), self.gyro_loop_bandwidth_hz());
        if ft >= fc {
            return Err(bad(
                design,
                key("erection_gain_per_s"),
                format!(
                    "{} 1/s puts the transition frequency K/2π = {ft:.4e} Hz at or above the \
                     gyro loop's bandwidth {fc:.4e} Hz (|K_g·G·L₂/(s(1+(I/C)s)(1+τg s))| = 1): \
                     the gyro would never hold the platform",
                    self.erection_gain_per_s
                ),
            ));
        }
        // The Earth-rate couplings shift the poles by ~1e-5 of their size: stable at the
        // equator and at either pole means stable at any site, and the build checks the
        // site's own latitude again.
        for latitude_deg in [0.0, 90.0, -90.0] {
            self.check_stable(design, path, f64::to_radians(latitude_deg))?;
        }
        Ok(())
    }

    /// Each axis's loop at latitude `latitude_rad` is stable, or the error names
    /// `{path}servo_gain_per_s` with the unstable poles.
    pub fn check_stable(
        &self,
        design: &'static str,
        path: &str,
        latitude_rad: f64,
    ) -> Result<(), PlatformError> {
        for axis in LevelingAxis::BOTH {
            let poles = self.loop_poles(axis, latitude_rad)?;
            let unstable: Vec<_> = poles.into_iter().filter(|p| p.re >= 0.0).collect();
            if !unstable.is_empty() {
                return Err(bad(
                    design,
                    format!("{path}servo_gain_per_s"),
                    format!(
                        "{} 1/s makes axis {}'s loop unstable at latitude {:.4}° (with \
                         erection_gain_per_s = {} 1/s, inertia_over_damping_s = {} s, gyro \
                         τg = {} s, accelerometer τa = {} s and the networks): poles {} have \
                         Re ≥ 0",
                        self.servo_gain_per_s,
                        axis.name(),
                        latitude_rad.to_degrees(),
                        self.erection_gain_per_s,
                        self.inertia_over_damping_s,
                        self.gyro.time_constant_s,
                        self.accelerometer.time_constant_s,
                        format_poles(&unstable)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Check every field, naming it under `platform.params` ([`Self::validate_at`]).
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.validate_at(NAME, "")
    }
}

fn network_block(gain: f64, n: &Option<LeadLagParams>) -> Result<Box<dyn Block>, PlatformError> {
    Ok(match n {
        None => Box::new(Gain::new(gain)?),
        Some(n) => Box::new(LeadLag::new(
            gain,
            n.lead_time_constant_s,
            n.lag_time_constant_s,
        )?),
    })
}

/// The Figure 29 stage of `p` on a base of motion `base`, its blocks named `{prefix}/…`, its
/// parameters already validated (sensor errors and the loop's stability at the site's latitude
/// are reported for `design`, the parameters named under `path`). Usable on any base
/// (`gyro-accel-servo` puts it on the ground, `active-over-passive` on a passive stage).
pub fn build_stage(
    p: &GyroAccelServoParams,
    design: &'static str,
    path: &str,
    prefix: &str,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    p.check_stable(design, path, pb.latitude_rad)?;
    build_stage_unchecked(p, design, prefix, pb, base)
}

/// [`build_stage`] without the stability check at the site's latitude (tests build unstable
/// loops to compare the check with the diagram's eigenvalues).
fn build_stage_unchecked(
    p: &GyroAccelServoParams,
    design: &'static str,
    prefix: &str,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    use drive_ports as dp;
    use specific_force_ports as sf;
    let g = STANDARD_GRAVITY_M_S2;
    let drive = pb.leveling_drive(format!("{prefix}/drive"), base);
    let force = pb
        .builder
        .add(format!("{prefix}/specific_force"), SpecificForce);
    let b = &mut pb.builder;
    b.connect(drive, dp::ATTITUDE, force, sf::ATTITUDE);
    b.connect(drive, dp::ACCEL, force, sf::ACCEL);
    pb.feed_constant(&format!("{prefix}/gravity"), vec![g], force, sf::GRAVITY);
    let omega = earth_rate_local(pb.latitude_rad);
    for axis in LevelingAxis::BOTH {
        let a = axis.name();
        let (angle_in, rate_in) = match axis {
            LevelingAxis::X => (dp::DRIVE_ANGLE_X, dp::DRIVE_RATE_X),
            LevelingAxis::Y => (dp::DRIVE_ANGLE_Y, dp::DRIVE_RATE_Y),
        };
        // The control gyro: IA along the axis, its inertial rate from the platform's motion.
        let case = CaseAxes::new(control_gyro_axes(axis), omega);
        let nominal = case.nominal_rate();
        let c = pb.builder.add(format!("{prefix}/gyro_case_{a}"), case);
        let gyro = RateIntegratingGyro::new(p.gyro.clone())
            .map_err(|e| sensor_error(design, "gyro".into(), e))?;
        let gy = pb.add_sensor(&format!("{prefix}/gyro_{a}"), gyro);
        // The accelerometer along the horizontal that reads the axis's tilt as σ·f/g.
        let (ch, sigma) = axis.tilt_accel();
        let mut pick = DMatrix::zeros(1, 3);
        pick[(0, ch)] = 1.0;
        let sel = pb
            .builder
            .add(format!("{prefix}/accel_input_{a}"), Gain::matrix(pick)?);
        let acc = ForceRebalanceAccel::new(p.accelerometer.clone())
            .map_err(|e| sensor_error(design, "accelerometer".into(), e))?;
        let ac = pb.add_sensor(&format!("{prefix}/accel_{a}"), acc);
        // Erection ω_cmd = −K·L₁·σ·a_ind/g, plus the nominal Earth rate about IA.
        let er = pb.builder.add_boxed(
            format!("{prefix}/erection_{a}"),
            network_block(-sigma * p.erection_gain_per_s / g, &p.erection_network)?,
        );
        let tq = pb
            .builder
            .add(format!("{prefix}/torque_cmd_{a}"), Sum::new(&[1.0, 1.0])?);
        let servo = pb.builder.add(
            format!("{prefix}/servo_{a}"),
            LevelingServo::new(
                p.servo_gain_per_s / p.gyro.gain,
                p.inertia_over_damping_s,
                p.servo_network
                    .as_ref()
                    .map(|n| (n.lead_time_constant_s, n.lag_time_constant_s)),
            ),
        );
        let pickoff = match &p.gyro_network {
            None => PortRef {
                block: gy,
                port: "float_angle",
            },
            Some(_) => {
                let l2 = pb.builder.add_boxed(
                    format!("{prefix}/gyro_network_{a}"),
                    network_block(1.0, &p.gyro_network)?,
                );
                pb.builder.connect(gy, "float_angle", l2, "u");
                PortRef {
                    block: l2,
                    port: "y",
                }
            }
        };
        let b = &mut pb.builder;
        b.connect(drive, dp::ATTITUDE, c, "attitude");
        b.connect(drive, dp::RATE, c, "rate");
        b.connect(force, sf::FORCE, c, "specific_force");
        b.connect(c, "case_rate", gy, "case_rate");
        b.connect(c, "case_force", gy, "specific_force");
        b.connect(force, sf::FORCE, sel, "u");
        b.connect(sel, "y", ac, "accel");
        b.connect(ac, "indicated_accel", er, "u");
        b.connect(er, "y", tq, "u0");
        b.connect(tq, "y", gy, "torque_cmd");
        b.connect(pickoff.block, pickoff.port, servo, "indicated_tilt");
        b.connect(servo, "angle", drive, angle_in);
        b.connect(servo, "rate", drive, rate_in);
        pb.feed_constant(
            &format!("{prefix}/earth_rate_{a}"),
            nominal.to_vec(),
            c,
            "earth_rate_nominal",
        );
        pb.feed_constant(
            &format!("{prefix}/earth_rate_compensation_{a}"),
            vec![nominal[0]],
            tq,
            "u1",
        );
        pb.feed_constant(
            &format!("{prefix}/angular_accel_{a}"),
            vec![0.0],
            ac,
            "angular_accel",
        );
    }
    let at = |port| PortRef { block: drive, port };
    let motion = Motion {
        attitude: at(dp::ATTITUDE),
        rate: at(dp::RATE),
        accel: at(dp::ACCEL),
    };
    Ok(pb.stage(prefix, motion))
}

impl GyroAccelServoParams {
    /// Whether the stage is linear: no accelerometer threshold, no anisoelastic gyro term.
    pub fn stage_is_linear(&self) -> bool {
        self.accelerometer.threshold_ug == 0.0 && self.gyro.anisoelastic_deg_per_hr_per_g2 == 0.0
    }
}

impl DesignDef for GyroAccelServoParams {
    fn validate(&self) -> Result<(), PlatformError> {
        GyroAccelServoParams::validate(self)
    }
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        build_stage(self, NAME, "", PREFIX, pb, base)
    }
    fn is_linear(&self) -> bool {
        self.stage_is_linear()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Design;
    use crate::stage::{
        ATTITUDE_OUTPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT, GroundEntry,
    };
    use padsim_dynamics::{Diagram, LinearModel, frequency_response, linearize, poles};

    /// The reference site's latitude (rad).
    fn reference() -> f64 {
        crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians()
    }

    fn linearised(p: &GyroAccelServoParams, latitude_rad: f64) -> (Diagram, LinearModel) {
        let pd = Design::GyroAccelServo(p.clone())
            .build(GroundEntry::Exported, latitude_rad)
            .unwrap()
            .build()
            .unwrap();
        let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        (pd.diagram, lm)
    }

    fn h(d: &Diagram, lm: &LinearModel, input: &str, i: usize, o: usize, f: f64) -> Complex<f64> {
        let col = d.input_offset(input).unwrap() + i;
        let row = d.output_offset(ATTITUDE_OUTPUT).unwrap() + o;
        frequency_response(lm, col, row, f).unwrap()
    }

    /// δ over a ground tilt: the attitude input plus s times the rate input.
    fn from_tilt(d: &Diagram, lm: &LinearModel, axis: LevelingAxis, f: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let i = axis.index();
        h(d, lm, GROUND_ATTITUDE_INPUT, i, i, f) + s * h(d, lm, GROUND_RATE_INPUT, i, i, f)
    }

    fn from_accel_g(d: &Diagram, lm: &LinearModel, axis: LevelingAxis, f: f64) -> Complex<f64> {
        let (ch, _) = axis.tilt_accel();
        h(d, lm, GROUND_ACCEL_INPUT, ch, axis.index(), f) * STANDARD_GRAVITY_M_S2
    }

    /// At the equator, with no IA g-sensitivity, neither axis feeds the other's loop.
    fn decoupled() -> GyroAccelServoParams {
        let mut p = GyroAccelServoParams::default();
        p.gyro.g_sensitivity_ia_deg_per_hr_per_g = 0.0;
        p
    }

    const FREQS: [f64; 11] = [
        1e-5, 1e-4, 5e-4, 1.5e-3, 5e-3, 0.02, 0.048, 0.1, 0.3, 1.0, 5.0,
    ];

    fn rel(a: Complex<f64>, b: Complex<f64>) -> f64 {
        (a - b).norm() / b.norm()
    }

    #[test]
    fn closed_forms_equal_the_linearised_diagram_where_the_axes_decouple() {
        // At the equator with no IA g-sensitivity neither axis feeds the other's loop, so the
        // per-axis closed forms are exact; with all three networks too.
        let mut with_networks = decoupled();
        with_networks.erection_network = Some(LeadLagParams {
            lead_time_constant_s: 20.0,
            lag_time_constant_s: 200.0,
        });
        with_networks.gyro_network = Some(LeadLagParams {
            lead_time_constant_s: 0.0,
            lag_time_constant_s: 0.05,
        });
        with_networks.servo_network = Some(LeadLagParams {
            lead_time_constant_s: 4.0,
            lag_time_constant_s: 1.0,
        });
        for p in [decoupled(), with_networks] {
            p.validate().unwrap();
            let (d, lm) = linearised(&p, 0.0);
            for axis in LevelingAxis::BOTH {
                for f in FREQS {
                    let (a, b) = (
                        from_tilt(&d, &lm, axis, f),
                        p.delta_over_theta(axis, 0.0, f),
                    );
                    assert!(rel(a, b) < 1e-9, "{axis:?} {f} Hz δ/θ₀: {a} vs {b}");
                    let (a, b) = (
                        from_accel_g(&d, &lm, axis, f),
                        p.delta_over_accel_g(axis, 0.0, f),
                    );
                    assert!(rel(a, b) < 1e-9, "{axis:?} {f} Hz δ/(a/g): {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn at_the_reference_latitude_the_earth_rate_cross_couplings_stay_below_1e_4() {
        // The control gyros pick up the other axis's tilt through the Earth rate (ω_E/K ~ 1e-2,
        // twice) and through their IA g-sensitivity.
        let p = GyroAccelServoParams::default();
        let lat = reference();
        let (d, lm) = linearised(&p, lat);
        let mut worst: f64 = 0.0;
        for axis in LevelingAxis::BOTH {
            for f in FREQS {
                worst = worst.max(rel(
                    from_tilt(&d, &lm, axis, f),
                    p.delta_over_theta(axis, lat, f),
                ));
                worst = worst.max(rel(
                    from_accel_g(&d, &lm, axis, f),
                    p.delta_over_accel_g(axis, lat, f),
                ));
            }
        }
        assert!(worst < 1e-4, "{worst:.2e}");
    }

    #[test]
    fn accelerometer_below_the_transition_gyro_above_floor_above_the_cutoff() {
        let p = GyroAccelServoParams::default();
        let lat = reference();
        for axis in LevelingAxis::BOTH {
            let (_, sigma) = axis.tilt_accel();
            // Low frequency: the platform holds the apparent vertical (δ = −α/g = −σ·a/g) and
            // rejects the ground's tilt.
            let a = p.delta_over_accel_g(axis, lat, 1e-6);
            assert!(
                (a - Complex::new(-sigma, 0.0)).norm() < 1e-3,
                "{axis:?}: {a}"
            );
            assert!(p.delta_over_theta(axis, lat, 1e-4).norm() < 5e-3);
            // Between the transition (1.5e-3 Hz) and the cutoff (0.047 Hz) the gyro holds it:
            // tilt rejected, acceleration filtered.
            assert!(p.delta_over_theta(axis, lat, 5e-3).norm() < 0.1);
            assert!(p.delta_over_accel_g(axis, lat, 0.02).norm() < 0.1);
            // Above the cutoff the platform is on the floor.
            assert!((p.delta_over_theta(axis, lat, 5.0) - 1.0).norm() < 1e-3);
            assert!(p.delta_over_accel_g(axis, lat, 5.0).norm() < 1e-6);
        }
        // The gyro loop crosses 1 at 0.3 rad/s with 45° of phase margin; transition 0.0015 Hz.
        let fc = p.gyro_loop_bandwidth_hz();
        assert!((2.0 * PI * fc - 0.2978).abs() < 1e-3, "{fc}");
        assert!((p.gyro_loop(fc).norm() - 1.0).abs() < 1e-9);
        let margin = 180.0 + p.gyro_loop(fc).arg().to_degrees();
        assert!((margin - 45.0).abs() < 1.0, "{margin}");
        assert!((p.transition_freq_hz() - 0.0015).abs() < 1e-12);
    }

    #[test]
    fn poles_of_the_diagram_are_the_roots_of_the_loop_polynomials() {
        let p = decoupled();
        let (_, lm) = linearised(&p, 0.0);
        let pl = poles(&lm).unwrap();
        // Per axis: the drive (2), the gyro's float (2), the accelerometer (1).
        assert_eq!(pl.len(), 10, "{pl:?}");
        let eval = |a: &[f64], s: Complex<f64>| {
            a.iter()
                .rev()
                .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
        };
        // Residual relative to the polynomial's terms at |s|.
        let size = |a: &[f64], s: Complex<f64>| {
            a.iter()
                .enumerate()
                .map(|(k, c)| c.abs() * s.norm().powi(k as i32))
                .sum::<f64>()
        };
        let (px, py) = (
            p.characteristic_polynomial(LevelingAxis::X, 0.0),
            p.characteristic_polynomial(LevelingAxis::Y, 0.0),
        );
        for s in &pl {
            let r =
                (eval(&px, *s).norm() / size(&px, *s)).min(eval(&py, *s).norm() / size(&py, *s));
            assert!(r < 1e-9, "pole {s}: residual {r:.2e}");
            assert!(s.re < 0.0);
        }
        // And the loop poles of each axis are among the diagram's.
        for axis in LevelingAxis::BOTH {
            for r in p.loop_poles(axis, 0.0).unwrap() {
                let near = pl
                    .iter()
                    .map(|s| (s - r).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    near < 1e-6 * r.norm().max(1e-3),
                    "{axis:?} root {r}: {near}"
                );
            }
        }
    }

    /// The stage built without validation (the sensors still check theirs).
    fn linearised_unchecked(p: &GyroAccelServoParams) -> LinearModel {
        let mut pb = PlatformBuild::on_ground(NAME, GroundEntry::Exported, 0.0);
        let base = pb.top;
        pb.top = build_stage_unchecked(p, NAME, PREFIX, &mut pb, base).unwrap();
        pb.export_top();
        let pd = pb.build().unwrap();
        linearize(&pd.diagram, &pd.operating_point()).unwrap()
    }

    #[test]
    fn stability_check_agrees_with_the_eigenvalues_of_the_diagram() {
        let mut seen = (0, 0);
        for ks_h in [0.05, 0.4, 2.0, 4.0, 5.0, 6.0, 10.0] {
            for t in [0.5, 3.0] {
                let p = GyroAccelServoParams {
                    servo_gain_per_s: ks_h,
                    inertia_over_damping_s: t,
                    ..decoupled()
                };
                let max_re = poles(&linearised_unchecked(&p))
                    .unwrap()
                    .iter()
                    .fold(f64::NEG_INFINITY, |m, s| m.max(s.re));
                let stable = LevelingAxis::BOTH
                    .iter()
                    .all(|&a| p.loop_poles(a, 0.0).unwrap().iter().all(|s| s.re < 0.0));
                assert_eq!(stable, max_re < 0.0, "K_g {ks_h}, I/C {t}: max Re {max_re}");
                if stable {
                    seen.0 += 1
                } else {
                    seen.1 += 1
                }
                if !stable {
                    let e = p.validate().unwrap_err().to_string();
                    assert!(
                        e.contains("`servo_gain_per_s`")
                            && e.contains("unstable")
                            && e.contains("Re ≥ 0"),
                        "{e}"
                    );
                }
            }
        }
        assert!(seen.0 > 0 && seen.1 > 0, "{seen:?}");
    }

    #[test]
    fn bad_parameters_are_refused_naming_the_key() {
        type Edit = fn(&mut GyroAccelServoParams);
        let cases: Vec<(Edit, &str)> = vec![
            (|p| p.gyro.time_constant_s = -0.2, "gyro.time_constant_s"),
            (|p| p.gyro.loop_mode = GyroLoop::RateLoop, "gyro.loop_mode"),
            (
                |p| p.accelerometer.time_constant_s = 0.0,
                "accelerometer.time_constant_s",
            ),
            (
                |p| p.accelerometer.angular_accel_sensitivity_m = 0.1,
                "accelerometer.angular_accel_sensitivity_m",
            ),
            (|p| p.erection_gain_per_s = -0.01, "erection_gain_per_s"),
            (|p| p.servo_gain_per_s = 0.0, "servo_gain_per_s"),
            (
                |p| p.inertia_over_damping_s = f64::NAN,
                "inertia_over_damping_s",
            ),
            (
                |p| {
                    p.servo_network = Some(LeadLagParams {
                        lead_time_constant_s: 1.0,
                        lag_time_constant_s: 0.0,
                    })
                },
                "servo_network.lag_time_constant_s",
            ),
            (
                |p| {
                    p.erection_network = Some(LeadLagParams {
                        lead_time_constant_s: -1.0,
                        lag_time_constant_s: 1.0,
                    })
                },
                "erection_network.lead_time_constant_s",
            ),
            // The transition (K/2π = 0.16 Hz) above the gyro loop's bandwidth (0.047 Hz).
            (|p| p.erection_gain_per_s = 1.0, "erection_gain_per_s"),
            // Beyond the cubic's Routh limit (T + τg)/(Tτg) = 5.33 1/s.
            (|p| p.servo_gain_per_s = 6.0, "servo_gain_per_s"),
        ];
        for (edit, key) in cases {
            let mut p = GyroAccelServoParams::default();
            edit(&mut p);
            let e = p.validate().unwrap_err().to_string();
            assert!(
                e.contains(&format!("parameter `{key}`")) && e.contains(NAME),
                "{key}: {e}"
            );
        }
        let p = GyroAccelServoParams {
            erection_gain_per_s: 1.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("transition frequency") && e.contains("bandwidth"),
            "{e}"
        );
        let p = GyroAccelServoParams {
            servo_gain_per_s: 6.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("poles") && e.contains("Re ≥ 0"), "{e}");
        let e = p
            .validate_at("active-over-passive", "active.")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`active.servo_gain_per_s`"), "{e}");
    }

    #[test]
    fn sensor_noise_terms_are_named_disturbances() {
        let pb = Design::GyroAccelServo(GyroAccelServoParams::default())
            .build(GroundEntry::Stream, reference())
            .unwrap();
        let names: Vec<&str> = pb.disturbances.iter().map(|d| d.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "active/gyro_x/bias_instability",
                "active/gyro_y/bias_instability"
            ]
        );
        let mut p = GyroAccelServoParams::default();
        p.accelerometer.vrw_ug_per_sqrt_hz = 1.0;
        p.gyro.arw_deg_per_sqrt_hr = 1e-4;
        let pb = Design::GyroAccelServo(p)
            .build(GroundEntry::Exported, reference())
            .unwrap();
        let names: Vec<&str> = pb.disturbances.iter().map(|d| d.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "active/gyro_x/arw",
                "active/gyro_x/bias_instability",
                "active/accel_x/vrw",
                "active/gyro_y/arw",
                "active/gyro_y/bias_instability",
                "active/accel_y/vrw"
            ]
        );
        assert!(Design::GyroAccelServo(GyroAccelServoParams::default()).is_linear());
        let mut p = GyroAccelServoParams::default();
        p.accelerometer.threshold_ug = 1.0;
        assert!(!Design::GyroAccelServo(p).is_linear());
    }

    #[test]
    fn a_still_ground_leaves_the_platform_level_earth_rate_compensated() {
        // The control gyros feel the Earth's rate; torqued by its nominal component they hold
        // the platform level on a still ground (what remains is the float's start-up transient,
        // τg·ω_OA/h ≈ 3e-8 rad, decaying with the slowest loop pole).
        use crate::{GROUND_BLOCK, SignalStream};
        use padsim_dynamics::{Integrator, NoObserver, SimOptions};
        let mut p = GyroAccelServoParams::default();
        p.gyro.bias_instability_deg_per_hr = 0.0;
        let pd = Design::GyroAccelServo(p)
            .build(GroundEntry::Stream, reference())
            .unwrap()
            .build()
            .unwrap();
        let mut sim = pd
            .simulator(SimOptions {
                step_s: 0.05,
                method: Integrator::Rk4,
                seed: 1,
                t0_s: 0.0,
            })
            .unwrap();
        sim.attach_stream(GROUND_BLOCK, Box::new(SignalStream::new(20.0, |_, _| {})))
            .unwrap();
        sim.run_steps(40_000, &mut NoObserver).unwrap(); // 2000 s
        let d = sim.output(ATTITUDE_OUTPUT);
        assert!(d[0].abs() < 1e-11 && d[1].abs() < 1e-11, "{d:?}");
    }

    #[test]
    fn params_are_strict_serde_with_defaults() {
        let d: Design = toml::from_str(
            "name = \"gyro-accel-servo\"\n[params]\nservo_gain_per_s = 0.3\n[params.gyro]\ntime_constant_s = 0.7\nloop_mode = \"open-loop\"\n[params.erection_network]\nlead_time_constant_s = 0.0\nlag_time_constant_s = 100.0\n",
        )
        .unwrap();
        match &d {
            Design::GyroAccelServo(p) => {
                assert_eq!(p.gyro.time_constant_s, 0.7);
                assert_eq!(p.gyro.gain, 330.0);
                assert_eq!(p.inertia_over_damping_s, 3.0);
                assert_eq!(
                    p.erection_network.as_ref().unwrap().lag_time_constant_s,
                    100.0
                );
                p.validate().unwrap();
            }
            _ => unreachable!(),
        }
        let e =
            toml::from_str::<Design>("name = \"gyro-accel-servo\"\n[params]\nservo_gain = 1.0\n")
                .unwrap_err()
                .to_string();
        assert!(e.contains("servo_gain"), "{e}");
        // A gyro table must name its loop mode: its own default is the rate loop.
        let d: Design =
            toml::from_str("name = \"gyro-accel-servo\"\n[params.gyro]\ngain = 300.0\n").unwrap();
        assert!(
            d.validate()
                .unwrap_err()
                .to_string()
                .contains("gyro.loop_mode")
        );
        let j = serde_json::to_string(&Design::GyroAccelServo(GyroAccelServoParams::default()))
            .unwrap();
        assert_eq!(
            serde_json::from_str::<Design>(&j).unwrap(),
            Design::GyroAccelServo(GyroAccelServoParams::default())
        );
    }
}
