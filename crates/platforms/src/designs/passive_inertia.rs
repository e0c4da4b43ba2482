//! `passive-inertia`: a mass and moment of inertia on springs (the note's Figure 2, the Heath
//! pendulum, and the passive high-frequency isolation of Figures 30–31): the platform moves
//! relative to its base, in tilt and in translation; one stage on any base.
//!
//! # The model (per leveling axis)
//!
//! A rigid platform of mass `M` and moment of inertia `I = Mρ²` about its centre of mass (CM),
//! in the vertical plane of one leveling axis. Its small motions are the horizontal
//! displacement `u` of the CM and the tilt `ψ` from the true vertical, with `u` positive in the
//! direction the top of the platform moves when `ψ` is positive: east for the tilt about north
//! (axis x, `ψ = θx`), south for the tilt about east (axis y, `ψ = θy`; see [`crate::frame`]).
//! The base moves by `u_b` (acceleration `a_b`) and tilts by `θ_b`.
//!
//! The suspension acts at one point P, a height `ℓ` above the CM (`suspension_height_m`; the
//! note's platform pendulosity is `K_p = Mℓ`, appendix): a horizontal spring–damper `k`, `c`
//! between P and the base, the platform's weight `Mg` carried at P, and a rotational
//! spring–damper `k_θ`, `c_θ` between platform and base. For a platform hung on a cable of
//! length L from the base, `k = Mg/L` (the cable's pendulum stiffness) and `k_θ = 0`; for
//! springs under the platform, `ℓ < 0` and gravity destabilises (`k_θ` must hold it). With the
//! extension of the horizontal spring `ε = (u − u_b) + ℓ(ψ − θ_b)`:
//!
//! ```text
//!  M ü = −k ε − c ε̇ + F_d                                   (horizontal, at the CM)
//!  I ψ̈ = ℓ(−k ε − c ε̇) − Mgℓ ψ − k_θ(ψ − θ_b) − c_θ(ψ̇ − θ̇_b) + T_d
//! ```
//!
//! `F_d`, `T_d`: disturbance force (at the CM) and torque, e.g. convection currents. Writing
//! `ω_x² = k/M`, `2ζ_xω_x = c/M` (the translation with the rotation held) and
//! `ω_θ² = (k_θ + Mgℓ + kℓ²)/I`, `2ζ_θω_θ = (c_θ + cℓ²)/I` (the rotation about the CM with the
//! translation held — the "uncoupled" frequencies of a vibration-isolation text, e.g. the
//! note's ref. 20) and `D_x = ω_x² + 2ζ_xω_x s`, `D_r = k_θ/I + (c_θ/I) s`, `λ = ℓ/ρ²`,
//! `G = gℓ/ρ²`, the Laplace transforms give
//!
//! ```text
//!  Δ(s)   = (s² + D_x)(s² + λℓD_x + G + D_r) − λℓ D_x²
//!  ψ/θ_b  = [(s² + D_x) D_r + λℓ D_x s²] / Δ
//!  ψ/a_b  = λ D_x / Δ                      (a pendulum: ψ → a_b/g at low frequency)
//!  a/a_b  = D_x (s² + G + D_r) / Δ         (the platform's own acceleration)
//!  ψ/F_d  = −(λ/M) D_x / Δ,   ψ/T_d = (s² + D_x)/(I Δ)
//! ```
//!
//! With `ℓ = 0` the two are uncoupled single-degree-of-freedom stages, and both paths are the
//! classical transmissibility `T = (ω² + 2ζω s)/(s² + 2ζω s + ω²)`,
//! `|T|² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²)`, `r = f/f_n` ([`transmissibility`]): the
//! platform follows its base below `f_n` and is isolated above it (`|T| → 2ζ/r`). With `ℓ ≠ 0`
//! the base's acceleration tilts the platform — a pendulum hangs along the *apparent* vertical,
//! and a horizontal force `F` tilts a freely hung pendulum (`k_θ = 0`) by `F/(Mg)` whatever `ℓ`:
//! the note's "a force of 0.001 of 1 percent of the weight … 2 arc seconds" (Section I).
//!
//! Vertically a spring–damper `ω_z`, `ζ_z` filters the base's acceleration the same way. The
//! azimuth follows the base.
//!
//! # Assumptions (the note gives no equations for Figures 2, 30, 31)
//! - **Rigid body, small motions, linear springs and viscous dampers**; horizontal spring,
//!   damper and weight act at the same point P (so one height `ℓ` describes the coupling).
//! - **Lever arms of the base's rotation are neglected**, as everywhere in padsim
//!   ([`crate::LevelingDrive`]): the base's motion is referred to the height of the CM (its
//!   acceleration there is the ground channel, its rotation turns the suspension about it).
//!   The acceleration this stage reports is that of the CM (an instrument `h` above it would
//!   also see `h ψ̈`).
//! - **Azimuth rigid** (yaw stiffness not modelled: the note's concern is leveling).
//! - **Disturbances** are first-order Gauss–Markov processes; the note gives magnitudes only
//!   (`F/W = 1e-5` tilts a pendulum 2 arcsec; 10 % of the weight of the displaced air, i.e.
//!   `1.5e-5 W` for a 500 lb/ft³ platform, tilts it 3 arcsec), no spectrum. Default off, so a
//!   run shows the design's response to its base; `scenarios/heath-pendulum.toml` switches the
//!   convection force on at the note's level.
//!
//! Blocks (`prefix` = `passive` in this design): `passive/suspension` ([`PassiveSuspension`])
//! and, when enabled, the disturbances `passive/force_north`, `passive/force_east`,
//! `passive/torque_north`, `passive/torque_east` (`PlatformBuild::add_disturbance`).

use nalgebra::{Complex, DMatrix};
use padsim_dynamics::blocks::GaussMarkovNoise;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

use crate::PlatformError;
use crate::frame::{LevelingAxis, STANDARD_GRAVITY_M_S2};
use crate::stage::{DesignDef, Motion, PlatformBuild, PortRef};

/// The registry name.
pub const NAME: &str = "passive-inertia";

/// The stage's block-name prefix in this design (and under `active-over-passive`).
pub const PREFIX: &str = "passive";

/// A spring–damper stage: natural frequency and damping ratio. Default 1 Hz, 0.1 (assumed, see
/// [`PassiveInertiaParams`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpringDamperParams {
    /// Natural frequency (Hz), > 0.
    pub natural_freq_hz: f64,
    /// Damping ratio (ratio of damping to critical), ≥ 0.
    pub damping_ratio: f64,
}

impl Default for SpringDamperParams {
    fn default() -> Self {
        SpringDamperParams {
            natural_freq_hz: 1.0,
            damping_ratio: 0.1,
        }
    }
}

impl SpringDamperParams {
    /// `(ω², 2ζω)` (1/s², 1/s).
    fn stiffness_damping(&self) -> (f64, f64) {
        let w = 2.0 * PI * self.natural_freq_hz;
        (w * w, 2.0 * self.damping_ratio * w)
    }
}

/// The transmissibility `T(j2πf) = (ω² + 2ζω s)/(s² + 2ζω s + ω²)` of a single-degree-of-freedom
/// spring–damper stage (base motion to mass motion), ω = 2π·`natural_freq_hz`:
/// `|T|² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²)`, `r = f/f_n`.
pub fn transmissibility(sd: &SpringDamperParams, f_hz: f64) -> Complex<f64> {
    let s = Complex::new(0.0, 2.0 * PI * f_hz);
    let (k, c) = sd.stiffness_damping();
    (s * c + k) / (s * s + s * c + k)
}

/// One leveling axis of the suspension. Default: 1-Hz spring–dampers with damping ratio 0.1,
/// ρ = 0.5 m (assumed, see [`PassiveInertiaParams`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PassiveAxisParams {
    /// The horizontal translation with the rotation held: `ω_x = √(k/M)`, `ζ_x = c/(2Mω_x)`
    /// (the note's ω₀ and β₁). For a platform hung on a cable of length L, `√(g/L)/2π`.
    pub translation: SpringDamperParams,
    /// The rotation about the CM with the translation held: `ω_θ² = (k_θ + Mgℓ + kℓ²)/I`,
    /// `2ζ_θω_θ = (c_θ + cℓ²)/I` (the note's ω_θ and β₂); must leave the rotational spring
    /// `k_θ` and damper `c_θ` non-negative.
    pub rotation: SpringDamperParams,
    /// Radius of gyration ρ about the axis through the CM (m), > 0: `I = Mρ²`.
    pub radius_of_gyration_m: f64,
}

impl Default for PassiveAxisParams {
    fn default() -> Self {
        PassiveAxisParams {
            translation: SpringDamperParams::default(),
            rotation: SpringDamperParams::default(),
            radius_of_gyration_m: 0.5,
        }
    }
}

/// A disturbance force on the platform's CM, along north and along east (independent), each a
/// first-order Gauss–Markov process (PSD `4σ²T/(1 + (2πfT)²)`). Default off (rms 0), correlation
/// time 60 s (assumed: the turnover of a room's convection).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceForceParams {
    /// rms of each component as a fraction of the platform's weight `Mg`, ≥ 0; 0 = off.
    pub rms_fraction_of_weight: f64,
    /// Correlation time T (s), > 0.
    pub correlation_time_s: f64,
}

/// A disturbance torque on the platform about north and about east (independent), each a
/// first-order Gauss–Markov process. Default off (rms 0), correlation time 60 s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceTorqueParams {
    /// rms of each component (N·m), ≥ 0; 0 = off.
    pub rms_n_m: f64,
    /// Correlation time T (s), > 0.
    pub correlation_time_s: f64,
}

impl Default for DisturbanceForceParams {
    fn default() -> Self {
        DisturbanceForceParams {
            rms_fraction_of_weight: 0.0,
            correlation_time_s: 60.0,
        }
    }
}

impl Default for DisturbanceTorqueParams {
    fn default() -> Self {
        DisturbanceTorqueParams {
            rms_n_m: 0.0,
            correlation_time_s: 60.0,
        }
    }
}

/// Parameters of `passive-inertia`: a mass and moment of inertia on springs (Figures 2, 30,
/// 31). See the [module docs](self) for the model and its assumptions.
///
/// The defaults (the note gives no passive stage but the Heath pendulum, see
/// [`PassiveInertiaParams::heath_pendulum`]): the note's "typical test turntable load of 2000
/// pounds" (907.2 kg) on springs in the plane of its CM (`ℓ = 0`: translation and tilt
/// uncoupled), with 1-Hz natural frequencies and damping ratio 0.1 on every axis (assumed:
/// typical of pneumatic isolators), ρ = 0.5 m (assumed), disturbances off.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PassiveInertiaParams {
    /// Mass M (kg), > 0. Default 907.2 kg (2000 lb).
    pub mass_kg: f64,
    /// Height ℓ of the suspension point above the CM (m), any sign (negative: supported from
    /// below). Default 0 (uncoupled).
    pub suspension_height_m: f64,
    /// The tilt about north (translation along east).
    pub axis_x: PassiveAxisParams,
    /// The tilt about east (translation along north).
    pub axis_y: PassiveAxisParams,
    /// The vertical spring–damper (base acceleration to platform acceleration along down).
    pub vertical: SpringDamperParams,
    /// Disturbance force at the CM (convection currents). Default off (rms 0; correlation time
    /// 60 s, assumed: the turnover of a room's convection).
    pub disturbance_force: DisturbanceForceParams,
    /// Disturbance torque. Default off (rms 0; correlation time 60 s).
    pub disturbance_torque: DisturbanceTorqueParams,
}

impl Default for PassiveInertiaParams {
    fn default() -> Self {
        PassiveInertiaParams {
            mass_kg: 907.2,
            suspension_height_m: 0.0,
            axis_x: PassiveAxisParams::default(),
            axis_y: PassiveAxisParams::default(),
            vertical: SpringDamperParams::default(),
            disturbance_force: DisturbanceForceParams::default(),
            disturbance_torque: DisturbanceTorqueParams::default(),
        }
    }
}

/// Length of the Heath pendulum (m): 24 ft.
pub const HEATH_PENDULUM_LENGTH_M: f64 = 24.0 * 0.3048;

/// The coefficients of one axis's equations of motion, per unit mass and inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisCoefficients {
    /// `k/M` (1/s²), `c/M` (1/s).
    kx: f64,
    cx: f64,
    /// `k_θ/I` (1/s²), `c_θ/I` (1/s): the spring and damper between platform and base.
    kr: f64,
    cr: f64,
    /// `ℓ` (m), `λ = ℓ/ρ²` (1/m), `G = gℓ/ρ²` (1/s²).
    ell: f64,
    lambda: f64,
    gl: f64,
    /// `M` (kg), `I` (kg m²).
    mass: f64,
    inertia: f64,
}

impl AxisCoefficients {
    /// `Δ(s)` as `[a0, a1, a2, a3, a4]` (ascending powers, `a4 = 1`).
    fn characteristic(&self) -> [f64; 5] {
        let p = self.lambda * self.ell;
        let (kx, cx) = (self.kx, self.cx);
        let c2 = p * cx + self.cr;
        let k2 = p * kx + self.gl + self.kr;
        [
            kx * (self.gl + self.kr),
            cx * k2 + kx * c2 - 2.0 * p * kx * cx,
            kx + k2 + cx * c2 - p * cx * cx,
            cx + c2,
            1.0,
        ]
    }

    /// `(Δ, D_x, D_r)` at `s`.
    fn at(&self, s: Complex<f64>) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
        let dx = s * self.cx + self.kx;
        let dr = s * self.cr + self.kr;
        let p = self.lambda * self.ell;
        let s2 = s * s;
        let delta = (s2 + dx) * (s2 + dx * p + self.gl + dr) - dx * dx * p;
        (delta, dx, dr)
    }

    /// The 4×4 state matrix of `[u − u_b, u̇ − u̇_b, ψ, ψ̇]`.
    fn state_matrix(&self) -> DMatrix<f64> {
        let (kx, cx, l, lam) = (self.kx, self.cx, self.ell, self.lambda);
        DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0,
                1.0,
                0.0,
                0.0,
                -kx,
                -cx,
                -kx * l,
                -cx * l,
                0.0,
                0.0,
                0.0,
                1.0,
                -lam * kx,
                -lam * cx,
                -lam * kx * l - self.gl - self.kr,
                -lam * cx * l - self.cr,
            ],
        )
    }
}

fn bad(design: &'static str, param: String, reason: impl Into<String>) -> PlatformError {
    PlatformError::InvalidParameter {
        design,
        param,
        reason: reason.into(),
    }
}

fn check_positive(
    design: &'static str,
    param: String,
    v: f64,
    unit: &str,
) -> Result<(), PlatformError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(
            design,
            param,
            format!("must be finite and > 0 ({unit}), got {v}"),
        ))
    }
}

fn check_non_negative(
    design: &'static str,
    param: String,
    v: f64,
    unit: &str,
) -> Result<(), PlatformError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(
            design,
            param,
            format!("must be finite and >= 0 ({unit}), got {v}"),
        ))
    }
}

/// `"a + bi, …"` of the poles with `Re ≥ 0`.
pub(crate) fn format_poles(poles: &[Complex<f64>]) -> String {
    poles
        .iter()
        .map(|p| format!("{:.4e}{:+.4e}i", p.re, p.im))
        .collect::<Vec<_>>()
        .join(", ")
}

impl PassiveInertiaParams {
    /// The Heath pendulum (Section I, Figure 2; ref. 6): a 200 000-lb platform hung as a 24-ft
    /// spring-supported pendulum, "natural frequencies of about 0.2 cps". Assumed (ref. 6 is not
    /// available): hung on its cable, `ω_x = √(g/L)` = 0.184 Hz with L = 24 ft, the cable
    /// attached ℓ = 0.14 m above the CM, ρ = 0.95 m (a 10 × 10 × 4 ft block of 400 ft³: the
    /// note's 500 lb/ft³), rocking and vertical frequencies 0.2 Hz (the springs add 2 % to the
    /// rocking stiffness of gravity and cable), damping ratio 0.05 (the note: "difficult to
    /// prevent undesirable oscillations at low frequencies"); disturbances off.
    pub fn heath_pendulum() -> Self {
        let translation = SpringDamperParams {
            natural_freq_hz: (STANDARD_GRAVITY_M_S2 / HEATH_PENDULUM_LENGTH_M).sqrt() / (2.0 * PI),
            damping_ratio: 0.05,
        };
        let rotation = SpringDamperParams {
            natural_freq_hz: 0.2,
            damping_ratio: 0.05,
        };
        let axis = PassiveAxisParams {
            translation,
            rotation: rotation.clone(),
            radius_of_gyration_m: 0.95,
        };
        PassiveInertiaParams {
            mass_kg: 200_000.0 * 0.453_592_37,
            suspension_height_m: 0.14,
            axis_x: axis.clone(),
            axis_y: axis,
            vertical: rotation,
            ..Default::default()
        }
    }

    /// The axis's parameters.
    pub fn axis(&self, axis: LevelingAxis) -> &PassiveAxisParams {
        match axis {
            LevelingAxis::X => &self.axis_x,
            LevelingAxis::Y => &self.axis_y,
        }
    }

    fn coefficients(&self, axis: LevelingAxis) -> AxisCoefficients {
        let a = self.axis(axis);
        let (kx, cx) = a.translation.stiffness_damping();
        let (kt, ct) = a.rotation.stiffness_damping();
        let rho2 = a.radius_of_gyration_m * a.radius_of_gyration_m;
        let ell = self.suspension_height_m;
        let lambda = ell / rho2;
        let gl = STANDARD_GRAVITY_M_S2 * ell / rho2;
        AxisCoefficients {
            kx,
            cx,
            kr: kt - gl - kx * ell * lambda,
            cr: ct - cx * ell * lambda,
            ell,
            lambda,
            gl,
            mass: self.mass_kg,
            inertia: self.mass_kg * rho2,
        }
    }

    /// Check every field (errors name the parameter as `{path}field`, e.g. `path = "passive."`
    /// under `active-over-passive`), that the rotational spring and damper between platform
    /// and base are not negative, and each axis's stability (Routh–Hurwitz on `Δ(s)`, the
    /// offending poles in the message).
    pub fn validate_at(&self, design: &'static str, path: &str) -> Result<(), PlatformError> {
        let key = |k: &str| format!("{path}{k}");
        check_positive(design, key("mass_kg"), self.mass_kg, "kg")?;
        if !self.suspension_height_m.is_finite() {
            return Err(bad(
                design,
                key("suspension_height_m"),
                format!("must be finite (m), got {}", self.suspension_height_m),
            ));
        }
        let sd = |name: &str, p: &SpringDamperParams| -> Result<(), PlatformError> {
            check_positive(
                design,
                key(&format!("{name}.natural_freq_hz")),
                p.natural_freq_hz,
                "Hz",
            )?;
            check_non_negative(
                design,
                key(&format!("{name}.damping_ratio")),
                p.damping_ratio,
                "1",
            )
        };
        for axis in LevelingAxis::BOTH {
            let a = self.axis(axis);
            let n = format!("axis_{}", axis.name());
            sd(&format!("{n}.translation"), &a.translation)?;
            sd(&format!("{n}.rotation"), &a.rotation)?;
            check_positive(
                design,
                key(&format!("{n}.radius_of_gyration_m")),
                a.radius_of_gyration_m,
                "m",
            )?;
            let c = self.coefficients(axis);
            if c.kr < -1e-12 * (c.kr.abs() + c.gl.abs() + c.kx * c.ell * c.lambda) {
                let min = ((c.gl + c.kx * c.ell * c.lambda).sqrt()) / (2.0 * PI);
                return Err(bad(
                    design,
                    key(&format!("{n}.rotation.natural_freq_hz")),
                    format!(
                        "{} Hz is below the rocking frequency gravity and the horizontal spring \
                         give alone, √((gℓ + ω_x²ℓ²)/ρ²)/2π = {min:.6} Hz (the rotational spring \
                         would be negative)",
                        a.rotation.natural_freq_hz
                    ),
                ));
            }
            if c.cr < -1e-12 * (c.cr.abs() + c.cx * c.ell * c.lambda) {
                let w = 2.0 * PI * a.rotation.natural_freq_hz;
                let min = c.cx * c.ell * c.lambda / (2.0 * w);
                return Err(bad(
                    design,
                    key(&format!("{n}.rotation.damping_ratio")),
                    format!(
                        "{} is below what the horizontal damper gives alone at the suspension \
                         height, ζ_xω_xℓ²/(ω_θρ²) = {min:.6} (the rotational damper would be \
                         negative)",
                        a.rotation.damping_ratio
                    ),
                ));
            }
            if !routh_hurwitz_quartic(c.characteristic()) {
                let lm = LinearModel {
                    a: c.state_matrix(),
                    b: DMatrix::zeros(4, 0),
                    c: DMatrix::zeros(0, 4),
                    d: DMatrix::zeros(0, 0),
                };
                let poles = padsim_dynamics::poles(&lm).map_err(PlatformError::Dynamics)?;
                let bad_poles: Vec<_> = poles
                    .into_iter()
                    .filter(|p| p.re >= -1e-9 * p.norm())
                    .collect();
                return Err(bad(
                    design,
                    key(&n),
                    format!(
                        "is not stable (every mode must be damped): the poles {} have Re ≥ 0 \
                         (a suspension below the CM, suspension_height_m < 0, needs a stiff \
                         enough rotation; a zero damping ratio leaves a mode undamped)",
                        format_poles(&bad_poles)
                    ),
                ));
            }
        }
        sd("vertical", &self.vertical)?;
        if self.vertical.damping_ratio == 0.0 {
            return Err(bad(
                design,
                key("vertical.damping_ratio"),
                "must be > 0 (an undamped vertical mode is not stable)",
            ));
        }
        check_non_negative(
            design,
            key("disturbance_force.rms_fraction_of_weight"),
            self.disturbance_force.rms_fraction_of_weight,
            "1",
        )?;
        check_positive(
            design,
            key("disturbance_force.correlation_time_s"),
            self.disturbance_force.correlation_time_s,
            "s",
        )?;
        check_non_negative(
            design,
            key("disturbance_torque.rms_n_m"),
            self.disturbance_torque.rms_n_m,
            "N m",
        )?;
        check_positive(
            design,
            key("disturbance_torque.correlation_time_s"),
            self.disturbance_torque.correlation_time_s,
            "s",
        )?;
        Ok(())
    }

    /// Check every field, naming it under `platform.params` ([`Self::validate_at`]).
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.validate_at(NAME, "")
    }

    /// The characteristic polynomial `Δ(s)` of `axis`, ascending powers `[a0, …, a4]`.
    pub fn characteristic_polynomial(&self, axis: LevelingAxis) -> [f64; 5] {
        self.coefficients(axis).characteristic()
    }

    /// `δ/θ₀` of `axis` at `f_hz`: the platform's tilt over the base's tilt about the same axis,
    /// `[(s² + D_x) D_r + λℓ D_x s²]/Δ` (the [module docs](self)).
    pub fn delta_over_theta(&self, axis: LevelingAxis, f_hz: f64) -> Complex<f64> {
        let c = self.coefficients(axis);
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let (delta, dx, dr) = c.at(s);
        ((s * s + dx) * dr + dx * s * s * (c.lambda * c.ell)) / delta
    }

    /// `δ/(a/g)` of `axis` at `f_hz`: the platform's tilt over the base's acceleration (in g)
    /// along the horizontal that reads as that tilt (east for `X`, north for `Y`,
    /// [`LevelingAxis::tilt_accel`]): `−σ·g·λD_x/Δ`.
    pub fn delta_over_accel_g(&self, axis: LevelingAxis, f_hz: f64) -> Complex<f64> {
        let c = self.coefficients(axis);
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let (delta, dx, _) = c.at(s);
        let (_, sigma) = axis.tilt_accel();
        dx * (-sigma * STANDARD_GRAVITY_M_S2 * c.lambda) / delta
    }

    /// The horizontal acceleration transmissibility of `axis`'s translation at `f_hz` (the
    /// platform's acceleration over the base's, along east for `X`, north for `Y`):
    /// `D_x (s² + G + D_r)/Δ`; [`transmissibility`] of `translation` when `ℓ = 0`.
    pub fn accel_over_accel(&self, axis: LevelingAxis, f_hz: f64) -> Complex<f64> {
        let c = self.coefficients(axis);
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let (delta, dx, dr) = c.at(s);
        dx * (s * s + dr + c.gl) / delta
    }

    /// The tilt of `axis` over a disturbance force `F` on the CM (in units of the weight `Mg`)
    /// along the horizontal that reads as that tilt, at `f_hz`: `σ·g·λD_x/Δ`. At `f = 0` with no
    /// rotational spring (`k_θ = 0`) it is `σ`: a hung pendulum tilts by `F/(Mg)` whatever ℓ.
    pub fn delta_over_force_weight(&self, axis: LevelingAxis, f_hz: f64) -> Complex<f64> {
        // ψ/(F_u/M) = −λD_x/Δ; F_u = −σF_c; F_c = w·Mg → ψ/w = σ g λ D_x/Δ.
        -self.delta_over_accel_g(axis, f_hz)
    }
}

/// Routh–Hurwitz for `a4 s⁴ + a3 s³ + a2 s² + a1 s + a0` (ascending `[a0, …, a4]`, `a4 > 0`):
/// every coefficient positive, `a3a2 > a4a1` and `a3a2a1 > a4a1² + a3²a0`, each by a relative
/// margin of 1e-12 so that a marginal (undamped) mode is refused despite rounding.
fn routh_hurwitz_quartic(a: [f64; 5]) -> bool {
    let [a0, a1, a2, a3, a4] = a;
    let m = 1e-12;
    a.iter().all(|&c| c > 0.0)
        && a3 * a2 - a4 * a1 > m * a3 * a2
        && a3 * a2 * a1 - (a4 * a1 * a1 + a3 * a3 * a0) > m * a3 * a2 * a1
}

/// Port names of [`PassiveSuspension`].
pub mod suspension_ports {
    /// Input: the base's attitude (3, rad).
    pub const BASE_ATTITUDE: &str = "base_attitude";
    /// Input: the base's angular rate (3, rad/s).
    pub const BASE_RATE: &str = "base_rate";
    /// Input: the base's acceleration (3, m/s², local frame).
    pub const BASE_ACCEL: &str = "base_accel";
    /// Input (when the force disturbance is on): force on the CM along north (1, N).
    pub const FORCE_NORTH: &str = "force_north";
    /// Input (when on): force on the CM along east (1, N).
    pub const FORCE_EAST: &str = "force_east";
    /// Input (when the torque disturbance is on): torque about north (1, N m).
    pub const TORQUE_NORTH: &str = "torque_north";
    /// Input (when on): torque about east (1, N m).
    pub const TORQUE_EAST: &str = "torque_east";
    /// Output: the platform's attitude (3, rad).
    pub const ATTITUDE: &str = "attitude";
    /// Output: the platform's angular rate (3, rad/s).
    pub const RATE: &str = "rate";
    /// Output: the platform's acceleration (3, m/s², local frame).
    pub const ACCEL: &str = "accel";
}

/// A platform on a passive suspension over a base: the equations of the
/// [module docs](self) on both leveling axes, a vertical spring–damper, the azimuth following
/// the base.
///
/// - Inputs: `base_attitude` (3, rad), `base_rate` (3, rad/s), `base_accel` (3, m/s²); then,
///   when the disturbances are on, `force_north`, `force_east` (N, at the CM) and
///   `torque_north`, `torque_east` (N m).
/// - Outputs: `attitude` (3, rad) `(ψ_x, ψ_y, ψ_base)`, `rate` (3, rad/s), `accel` (3, m/s²,
///   the CM's; local frame).
/// - State (10): per axis `x`, `y` the CM's horizontal displacement relative to the base along
///   the axis's direction of `u` (east for `x`, south for `y`), its rate, the tilt ψ and its
///   rate; then the vertical displacement relative to the base and its rate.
/// - Parameters: the per-unit-mass coefficients of [`PassiveInertiaParams`] (k/M, c/M, k_θ/I,
///   c_θ/I, ℓ, ρ, M).
/// - Equations: the module docs' (Figures 2, 30–31; the note prints none).
/// - Linear model: exact; the block evaluates that very model (its non-zero entries).
#[derive(Clone, Debug)]
pub struct PassiveSuspension {
    model: LinearModel,
    ports: Vec<PortSpec>,
    /// First column of each input port in the stacked input vector.
    col: Vec<usize>,
    /// The non-zero entries of `[C D]` and `[A B]`, evaluated in a step (the matrices are
    /// mostly zeros).
    out_terms: Vec<Term>,
    deriv_terms: Vec<Term>,
}

/// One non-zero entry of a block's linear model: `row += coef · source`.
#[derive(Clone, Copy, Debug)]
struct Term {
    row: usize,
    source: Source,
    coef: f64,
}

/// What a [`Term`] multiplies: a continuous state, or an element of an input port.
#[derive(Clone, Copy, Debug)]
enum Source {
    State(usize),
    Input { port: usize, element: usize },
}

/// Offsets of the attitude, rate and acceleration in the stacked inputs (base) and outputs.
const OFF_ATT: usize = 0;
const OFF_RATE: usize = 3;
const OFF_ACC: usize = 6;

impl PassiveSuspension {
    /// The suspension of validated parameters `p`, with the force disturbance ports if
    /// `force_ports` and the torque ports if `torque_ports`.
    pub fn new(p: &PassiveInertiaParams, force_ports: bool, torque_ports: bool) -> Self {
        use suspension_ports::*;
        let mut ports = vec![
            PortSpec::new(BASE_ATTITUDE, 3, "rad"),
            PortSpec::new(BASE_RATE, 3, "rad/s"),
            PortSpec::new(BASE_ACCEL, 3, "m/s^2"),
        ];
        if force_ports {
            ports.push(PortSpec::scalar(FORCE_NORTH, "N"));
            ports.push(PortSpec::scalar(FORCE_EAST, "N"));
        }
        if torque_ports {
            ports.push(PortSpec::scalar(TORQUE_NORTH, "N*m"));
            ports.push(PortSpec::scalar(TORQUE_EAST, "N*m"));
        }
        let mut col = Vec::with_capacity(ports.len());
        let mut m = 0;
        for port in &ports {
            col.push(m);
            m += port.size;
        }
        // Force columns (north, east) and torque columns (about north, about east).
        let force = force_ports.then_some(9);
        let torque = torque_ports.then_some(9 + 2 * usize::from(force_ports));
        let n = 10;
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, m);
        let mut c = DMatrix::zeros(9, n);
        let mut d = DMatrix::zeros(9, m);
        for axis in LevelingAxis::BOTH {
            let k = p.coefficients(axis);
            let o = 4 * axis.index();
            let i = axis.index();
            let (ch, sigma) = axis.tilt_accel();
            a.view_mut((o, o), (4, 4)).copy_from(&k.state_matrix());
            // ë = f_s + F_u/M − a_u, a_u = −σ a_c; f_s has the base tilt terms.
            b[(o + 1, OFF_ATT + i)] = k.kx * k.ell;
            b[(o + 1, OFF_RATE + i)] = k.cx * k.ell;
            b[(o + 1, OFF_ACC + ch)] = sigma;
            // ψ̈ = λ f_s − Gψ − k_r(ψ − θ_b) − c_r(ψ̇ − θ̇_b) + T/I
            b[(o + 3, OFF_ATT + i)] = k.lambda * k.kx * k.ell + k.kr;
            b[(o + 3, OFF_RATE + i)] = k.lambda * k.cx * k.ell + k.cr;
            if let Some(f) = force {
                // F_u = −σ F_c
                b[(o + 1, f + ch)] = -sigma / k.mass;
            }
            if let Some(t) = torque {
                b[(o + 3, t + i)] = 1.0 / k.inertia;
            }
            // Outputs: ψ, ψ̇, and a_c = −σ a_u with a_u = f_s + F_u/M.
            c[(OFF_ATT + i, o + 2)] = 1.0;
            c[(OFF_RATE + i, o + 3)] = 1.0;
            let fs = [-k.kx, -k.cx, -k.kx * k.ell, -k.cx * k.ell];
            for (j, v) in fs.iter().enumerate() {
                c[(OFF_ACC + ch, o + j)] = -sigma * v;
            }
            d[(OFF_ACC + ch, OFF_ATT + i)] = -sigma * k.kx * k.ell;
            d[(OFF_ACC + ch, OFF_RATE + i)] = -sigma * k.cx * k.ell;
            if let Some(f) = force {
                d[(OFF_ACC + ch, f + ch)] = 1.0 / k.mass;
            }
        }
        // Vertical: ë_z = −k_z e_z − c_z ė_z − a_bz, a_z = −k_z e_z − c_z ė_z.
        let (kz, cz) = p.vertical.stiffness_damping();
        a[(8, 9)] = 1.0;
        a[(9, 8)] = -kz;
        a[(9, 9)] = -cz;
        b[(9, OFF_ACC + 2)] = -1.0;
        c[(OFF_ACC + 2, 8)] = -kz;
        c[(OFF_ACC + 2, 9)] = -cz;
        // The azimuth follows the base.
        d[(OFF_ATT + 2, OFF_ATT + 2)] = 1.0;
        d[(OFF_RATE + 2, OFF_RATE + 2)] = 1.0;
        let terms = |x: &DMatrix<f64>, u: &DMatrix<f64>| {
            let mut t = Vec::new();
            for row in 0..x.nrows() {
                for j in 0..x.ncols() {
                    if x[(row, j)] != 0.0 {
                        t.push(Term {
                            row,
                            source: Source::State(j),
                            coef: x[(row, j)],
                        });
                    }
                }
                for (port, (spec, &c0)) in ports.iter().zip(&col).enumerate() {
                    for element in 0..spec.size {
                        let v = u[(row, c0 + element)];
                        if v != 0.0 {
                            t.push(Term {
                                row,
                                source: Source::Input { port, element },
                                coef: v,
                            });
                        }
                    }
                }
            }
            t
        };
        let out_terms = terms(&c, &d);
        let deriv_terms = terms(&a, &b);
        PassiveSuspension {
            model: LinearModel { a, b, c, d },
            ports,
            col,
            out_terms,
            deriv_terms,
        }
    }

    /// `v = Σ terms` over the state `xc` and the inputs of `cx`.
    #[inline]
    fn eval(terms: &[Term], cx: &Ctx, v: &mut [f64]) {
        v.fill(0.0);
        for t in terms {
            let x = match t.source {
                Source::State(j) => cx.xc[j],
                Source::Input { port, element } => cx.input(port)[element],
            };
            v[t.row] += t.coef * x;
        }
    }
}

impl Block for PassiveSuspension {
    fn input_ports(&self) -> Vec<PortSpec> {
        self.ports.clone()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        use suspension_ports::*;
        vec![
            PortSpec::new(ATTITUDE, 3, "rad"),
            PortSpec::new(RATE, 3, "rad/s"),
            PortSpec::new(ACCEL, 3, "m/s^2"),
        ]
    }
    fn continuous_states(&self) -> usize {
        10
    }
    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        let (c0, c1) = (self.col[input], self.col[input] + self.ports[input].size);
        let (r0, r1) = (3 * output, 3 * output + 3);
        (r0..r1).any(|r| (c0..c1).any(|c| self.model.d[(r, c)] != 0.0))
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        Self::eval(&self.out_terms, cx, y.data);
    }
    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        Self::eval(&self.deriv_terms, cx, dx);
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(self.model.clone())
    }
}

/// The passive stage of `p` on a base of motion `base`, its blocks named `{prefix}/…`, its
/// parameters already validated; the disturbances named `{prefix}/force_north`, … when on.
/// Usable on any base (the `passive-inertia` and `active-over-passive` designs call it).
pub fn build_stage(
    p: &PassiveInertiaParams,
    prefix: &str,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    use suspension_ports::*;
    let weight = p.mass_kg * STANDARD_GRAVITY_M_S2;
    let force_rms = p.disturbance_force.rms_fraction_of_weight * weight;
    let torque_rms = p.disturbance_torque.rms_n_m;
    let process = |rms: f64, t: f64, unit: &str| {
        GaussMarkovNoise::new(vec![t], vec![rms], unit).map_err(PlatformError::Dynamics)
    };
    let force_ports = force_rms > 0.0;
    let torque_ports = torque_rms > 0.0;
    let s = pb.builder.add(
        format!("{prefix}/suspension"),
        PassiveSuspension::new(p, force_ports, torque_ports),
    );
    let b = &mut pb.builder;
    b.connect(base.attitude.block, base.attitude.port, s, BASE_ATTITUDE);
    b.connect(base.rate.block, base.rate.port, s, BASE_RATE);
    b.connect(base.accel.block, base.accel.port, s, BASE_ACCEL);
    if force_ports {
        let t = p.disturbance_force.correlation_time_s;
        for port in [FORCE_NORTH, FORCE_EAST] {
            let proc = Arc::new(process(force_rms, t, "N")?);
            pb.add_disturbance(&format!("{prefix}/{port}"), proc, s, port);
        }
    }
    if torque_ports {
        let t = p.disturbance_torque.correlation_time_s;
        for port in [TORQUE_NORTH, TORQUE_EAST] {
            let proc = Arc::new(process(torque_rms, t, "N*m")?);
            pb.add_disturbance(&format!("{prefix}/{port}"), proc, s, port);
        }
    }
    let at = |port| PortRef { block: s, port };
    let motion = Motion {
        attitude: at(ATTITUDE),
        rate: at(RATE),
        accel: at(ACCEL),
    };
    Ok(pb.stage(prefix, motion))
}

impl DesignDef for PassiveInertiaParams {
    fn validate(&self) -> Result<(), PlatformError> {
        PassiveInertiaParams::validate(self)
    }
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        build_stage(self, PREFIX, pb, base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{ACCEL_X, ACCEL_Y, ARCSEC_RAD};
    use crate::stage::{
        ATTITUDE_OUTPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT,
    };
    use crate::{Design, GroundEntry};
    use padsim_dynamics::{Diagram, frequency_response, linearize, poles};

    /// Exported output of the stage's own acceleration (tests only).
    const STAGE_ACCEL: &str = "stage_accel";

    /// The design's linearised diagram, with the stage's acceleration exported too.
    fn linearised(p: &PassiveInertiaParams) -> (Diagram, LinearModel) {
        let mut pb = PlatformBuild::on_ground(
            NAME,
            GroundEntry::Exported,
            crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
        );
        let base = pb.top;
        pb.top = build_stage(p, PREFIX, &mut pb, base).unwrap();
        let top = pb.top;
        pb.builder
            .export_output(STAGE_ACCEL, top.accel.block, top.accel.port);
        pb.export_top();
        let pd = pb.build().unwrap();
        let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        (pd.diagram, lm)
    }

    /// `H(j2πf)` from element `i` of input `input` to element `o` of output `output`.
    fn h(
        d: &Diagram,
        lm: &LinearModel,
        input: &str,
        i: usize,
        output: &str,
        o: usize,
        f: f64,
    ) -> Complex<f64> {
        let col = d.input_offset(input).unwrap() + i;
        let row = d.output_offset(output).unwrap() + o;
        frequency_response(lm, col, row, f).unwrap()
    }

    /// A ground tilt channel's transfer function: the attitude input plus s times the rate
    /// input (the ground's rate is the derivative of its attitude).
    fn from_tilt(
        d: &Diagram,
        lm: &LinearModel,
        i: usize,
        output: &str,
        o: usize,
        f: f64,
    ) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f);
        h(d, lm, GROUND_ATTITUDE_INPUT, i, output, o, f)
            + s * h(d, lm, GROUND_RATE_INPUT, i, output, o, f)
    }

    const FREQS: [f64; 9] = [1e-3, 0.01, 0.1, 0.18, 0.5, 1.0, 1.7, 5.0, 30.0];

    fn close(a: Complex<f64>, b: Complex<f64>, tol: f64, what: &str) {
        assert!(
            (a - b).norm() <= tol * b.norm().max(1e-300),
            "{what}: {a} vs {b} (rel {:.2e})",
            (a - b).norm() / b.norm()
        );
    }

    #[test]
    fn decoupled_axes_are_the_single_degree_of_freedom_transmissibility() {
        // ℓ = 0: δ/θ₀ and a/a_b are T = (ω² + 2ζωs)/(s² + 2ζωs + ω²) exactly, and
        // |T|² = (1 + (2ζr)²)/((1 − r²)² + (2ζr)²); no acceleration reaches the tilt.
        let mut p = PassiveInertiaParams::default();
        p.axis_y.rotation = SpringDamperParams {
            natural_freq_hz: 0.7,
            damping_ratio: 0.3,
        };
        p.axis_y.translation.natural_freq_hz = 2.0;
        p.validate().unwrap();
        let (d, lm) = linearised(&p);
        for axis in LevelingAxis::BOTH {
            let a = p.axis(axis);
            let (ch, _) = axis.tilt_accel();
            for f in FREQS {
                for sd in [&a.rotation, &a.translation] {
                    let t = transmissibility(sd, f);
                    let (r, z) = (f / sd.natural_freq_hz, sd.damping_ratio);
                    let mag2 = (1.0 + (2.0 * z * r).powi(2))
                        / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2));
                    assert!(
                        (t.norm_sqr() / mag2 - 1.0).abs() < 1e-12,
                        "f {f}: |T|² {mag2}"
                    );
                }
                let i = axis.index();
                close(
                    p.delta_over_theta(axis, f),
                    transmissibility(&a.rotation, f),
                    1e-12,
                    "δ/θ₀ closed",
                );
                close(
                    p.accel_over_accel(axis, f),
                    transmissibility(&a.translation, f),
                    1e-12,
                    "a/a_b closed",
                );
                close(
                    from_tilt(&d, &lm, i, ATTITUDE_OUTPUT, i, f),
                    p.delta_over_theta(axis, f),
                    1e-9,
                    "δ/θ₀ diagram",
                );
                close(
                    h(&d, &lm, GROUND_ACCEL_INPUT, ch, STAGE_ACCEL, ch, f),
                    p.accel_over_accel(axis, f),
                    1e-9,
                    "a/a_b diagram",
                );
                assert_eq!(p.delta_over_accel_g(axis, f).norm(), 0.0);
                assert!(h(&d, &lm, GROUND_ACCEL_INPUT, ch, ATTITUDE_OUTPUT, i, f).norm() < 1e-15);
            }
        }
        // Vertical and azimuth.
        for f in FREQS {
            close(
                h(&d, &lm, GROUND_ACCEL_INPUT, 2, STAGE_ACCEL, 2, f),
                transmissibility(&p.vertical, f),
                1e-9,
                "vertical",
            );
            close(
                from_tilt(&d, &lm, 2, ATTITUDE_OUTPUT, 2, f),
                Complex::new(1.0, 0.0),
                1e-12,
                "azimuth",
            );
        }
    }

    #[test]
    fn pendulum_coupling_matches_the_closed_forms_of_the_two_degree_of_freedom_model() {
        let p = PassiveInertiaParams::heath_pendulum();
        p.validate().unwrap();
        let (d, lm) = linearised(&p);
        for axis in LevelingAxis::BOTH {
            let i = axis.index();
            let (ch, _) = axis.tilt_accel();
            for f in FREQS {
                close(
                    from_tilt(&d, &lm, i, ATTITUDE_OUTPUT, i, f),
                    p.delta_over_theta(axis, f),
                    1e-9,
                    "δ/θ₀",
                );
                let g = STANDARD_GRAVITY_M_S2;
                close(
                    h(&d, &lm, GROUND_ACCEL_INPUT, ch, ATTITUDE_OUTPUT, i, f) * g,
                    p.delta_over_accel_g(axis, f),
                    1e-9,
                    "δ/(a/g)",
                );
                close(
                    h(&d, &lm, GROUND_ACCEL_INPUT, ch, STAGE_ACCEL, ch, f),
                    p.accel_over_accel(axis, f),
                    1e-9,
                    "a/a_b",
                );
            }
            // A pendulum hangs along the apparent vertical: δ → a/g·(gℓ/(gℓ + k_θ/M)) at low
            // frequency, and the base tilt leaks through the rotational spring only.
            let c = p.coefficients(axis);
            let (_, sigma) = axis.tilt_accel();
            let lo = p.delta_over_accel_g(axis, 0.0);
            close(
                lo,
                Complex::new(-sigma * c.gl / (c.gl + c.kr), 0.0),
                1e-9,
                "static δ/(a/g)",
            );
            close(
                h(&d, &lm, GROUND_ACCEL_INPUT, ch, ATTITUDE_OUTPUT, i, 0.0) * STANDARD_GRAVITY_M_S2,
                lo,
                1e-9,
                "static δ/(a/g) diagram",
            );
            let lo = p.delta_over_theta(axis, 0.0);
            close(
                lo,
                Complex::new(c.kr / (c.gl + c.kr), 0.0),
                1e-9,
                "static δ/θ₀",
            );
            // Above both modes the platform is isolated in tilt and translation.
            assert!(p.delta_over_theta(axis, 10.0).norm() < 5e-3);
            assert!(p.accel_over_accel(axis, 10.0).norm() < 5e-3);
        }
    }

    #[test]
    fn the_heath_pendulum_has_its_natural_frequencies_near_0_2_hz() {
        let p = PassiveInertiaParams::heath_pendulum();
        // √(g/L)/2π for 24 ft.
        assert!((p.axis_x.translation.natural_freq_hz - 0.18427).abs() < 1e-5);
        let (_, lm) = linearised(&p);
        let mut f: Vec<f64> = poles(&lm)
            .unwrap()
            .iter()
            .filter(|s| s.im > 0.0)
            .map(|s| s.norm() / (2.0 * PI))
            .collect();
        f.sort_by(f64::total_cmp);
        // Two coupled sway–rock modes per axis and the vertical mode, all near 0.2 Hz.
        println!("Heath pendulum modes (Hz): {f:.4?}");
        assert_eq!(f.len(), 5, "{f:?}");
        for x in &f {
            assert!((0.1..0.3).contains(x), "{f:?}");
        }
    }

    #[test]
    fn poles_of_the_diagram_are_the_roots_of_the_characteristic_polynomials() {
        for p in [
            PassiveInertiaParams::default(),
            PassiveInertiaParams::heath_pendulum(),
            {
                let mut p = PassiveInertiaParams::heath_pendulum();
                p.suspension_height_m = -0.3;
                p.axis_y.rotation.natural_freq_hz = 0.9;
                p.axis_x.rotation.natural_freq_hz = 1.3;
                p
            },
        ] {
            p.validate().unwrap();
            let (_, lm) = linearised(&p);
            let pl = poles(&lm).unwrap();
            assert_eq!(pl.len(), 10);
            let (kz, cz) = p.vertical.stiffness_damping();
            let eval = |a: &[f64], s: Complex<f64>| {
                a.iter()
                    .rev()
                    .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
            };
            for s in &pl {
                let scale = s.norm().max(1.0).powi(4);
                let rx = eval(&p.characteristic_polynomial(LevelingAxis::X), *s).norm();
                let ry = eval(&p.characteristic_polynomial(LevelingAxis::Y), *s).norm();
                let rz = (s * s + s * cz + kz).norm();
                assert!(
                    rx.min(ry).min(rz * scale / s.norm().max(1.0).powi(2)) < 1e-9 * scale,
                    "pole {s}: {rx} {ry} {rz}"
                );
                assert!(s.re < 0.0);
            }
        }
    }

    #[test]
    fn routh_hurwitz_agrees_with_the_eigenvalues_of_the_diagram() {
        // Independent reference: the eigenvalues of the linearised diagram, over suspension
        // heights both sides of the CM and rotations both sides of the tipping limit.
        let mut seen = (0, 0);
        for ell in [-0.4, -0.2, -0.05, 0.0, 0.1, 0.3] {
            for f_rot in [0.1, 0.3, 0.6, 1.0, 2.0, 4.0] {
                let mut p = PassiveInertiaParams {
                    suspension_height_m: ell,
                    ..Default::default()
                };
                p.axis_x.rotation.natural_freq_hz = f_rot;
                p.axis_x.rotation.damping_ratio = 0.3;
                let c = p.coefficients(LevelingAxis::X);
                if c.kr < 0.0 || c.cr < 0.0 {
                    continue; // refused before the stability check (tested below)
                }
                let (_, lm) = linearised(&p);
                let max_re = poles(&lm)
                    .unwrap()
                    .iter()
                    .fold(f64::NEG_INFINITY, |m, s| m.max(s.re));
                let routh = routh_hurwitz_quartic(c.characteristic());
                assert_eq!(routh, max_re < 0.0, "ℓ {ell}, f_θ {f_rot}: max Re {max_re}");
                assert_eq!(p.validate().is_ok(), routh, "ℓ {ell}, f_θ {f_rot}");
                if routh { seen.0 += 1 } else { seen.1 += 1 }
            }
        }
        assert!(seen.0 > 0 && seen.1 > 0, "{seen:?}");
    }

    #[test]
    fn a_force_of_1e_5_of_the_weight_tilts_a_hung_pendulum_2_arcsec() {
        // Section I: "a force of 0.001 of 1 percent of the weight of the pendulum is sufficient
        // to produce an angular motion of 2 arc seconds". A hung pendulum (no rotational
        // spring: ω_θ² = (gℓ + ω_x²ℓ²)/ρ²) tilts by F/W whatever its geometry.
        for ell in [0.14, 1.0, HEATH_PENDULUM_LENGTH_M] {
            let mut p = PassiveInertiaParams::heath_pendulum();
            p.suspension_height_m = ell;
            for axis in [&mut p.axis_x, &mut p.axis_y] {
                let (kx, _) = axis.translation.stiffness_damping();
                let rho2 = axis.radius_of_gyration_m.powi(2);
                let w = ((STANDARD_GRAVITY_M_S2 * ell + kx * ell * ell) / rho2).sqrt();
                axis.rotation.natural_freq_hz = w / (2.0 * PI);
                // at least what the horizontal damper gives at the suspension point
                let (_, cx) = axis.translation.stiffness_damping();
                axis.rotation.damping_ratio = cx * ell * ell / (2.0 * w * rho2) + 0.1;
            }
            p.disturbance_force.rms_fraction_of_weight = 1e-5;
            p.validate().unwrap();
            for axis in LevelingAxis::BOTH {
                let (_, sigma) = axis.tilt_accel();
                let tilt = p.delta_over_force_weight(axis, 0.0) * 1e-5;
                close(
                    tilt,
                    Complex::new(sigma * 1e-5, 0.0),
                    1e-6,
                    "static tilt per F/W",
                );
                let arcsec = tilt.norm() / ARCSEC_RAD;
                assert!((arcsec - 2.063).abs() < 1e-3, "{arcsec} arcsec");
            }
            // The same through the diagram's disturbance input, at a low frequency.
            let (d, lm) = linearised(&p);
            let w = p.mass_kg * STANDARD_GRAVITY_M_S2;
            let f = 0.0;
            let hx = h(&d, &lm, "passive/force_east", 0, ATTITUDE_OUTPUT, 0, f) * w;
            let hy = h(&d, &lm, "passive/force_north", 0, ATTITUDE_OUTPUT, 1, f) * w;
            close(
                hx,
                p.delta_over_force_weight(LevelingAxis::X, f),
                1e-9,
                "force east → δx",
            );
            close(
                hy,
                p.delta_over_force_weight(LevelingAxis::Y, f),
                1e-9,
                "force north → δy",
            );
            // A zero-stiffness isolator would accelerate at F/M: 1.5e-5 W → 15 µg.
            let a = h(
                &d,
                &lm,
                "passive/force_east",
                0,
                STAGE_ACCEL,
                ACCEL_Y,
                100.0,
            ) * 1.5e-5
                * w;
            assert!(
                (a.norm() / STANDARD_GRAVITY_M_S2 / 1.5e-5 - 1.0).abs() < 1e-3,
                "{a}"
            );
        }
    }

    #[test]
    fn disturbances_are_named_processes_added_only_when_on() {
        let mut p = PassiveInertiaParams::default();
        let pb = Design::PassiveInertia(p.clone())
            .build(
                GroundEntry::Stream,
                crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )
            .unwrap();
        assert!(pb.disturbances.is_empty());
        p.disturbance_force.rms_fraction_of_weight = 1.5e-5;
        p.disturbance_torque.rms_n_m = 2.0;
        let pb = Design::PassiveInertia(p.clone())
            .build(
                GroundEntry::Exported,
                crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )
            .unwrap();
        let names: Vec<&str> = pb.disturbances.iter().map(|d| d.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "passive/force_north",
                "passive/force_east",
                "passive/torque_north",
                "passive/torque_east"
            ]
        );
        // Gauss–Markov: PSD 4σ²T/(1 + (2πfT)²) as h → 0.
        let sigma = 1.5e-5 * p.mass_kg * STANDARD_GRAVITY_M_S2;
        let lor = 4.0 * sigma * sigma * 60.0;
        assert!((pb.disturbances[0].process.psd(0.0, 1e-4) / lor - 1.0).abs() < 1e-3);
        // The torque enters as T/I on the tilt: at low frequency δ = T/(k_θ) with ℓ = 0.
        let (d, lm) = linearised(&p);
        let inertia = p.mass_kg * p.axis_x.radius_of_gyration_m.powi(2);
        let (kt, _) = p.axis_x.rotation.stiffness_damping();
        let ht = h(&d, &lm, "passive/torque_north", 0, ATTITUDE_OUTPUT, 0, 0.0);
        close(ht, Complex::new(1.0 / (inertia * kt), 0.0), 1e-9, "torque");
        let _ = ACCEL_X;
    }

    #[test]
    fn bad_parameters_are_refused_naming_the_key() {
        type Edit = fn(&mut PassiveInertiaParams);
        let cases: Vec<(Edit, &str)> = vec![
            (|p| p.mass_kg = 0.0, "mass_kg"),
            (
                |p| p.axis_x.translation.natural_freq_hz = -1.0,
                "axis_x.translation.natural_freq_hz",
            ),
            (
                |p| p.axis_y.rotation.natural_freq_hz = -0.2,
                "axis_y.rotation.natural_freq_hz",
            ),
            (
                |p| p.axis_x.rotation.damping_ratio = -0.1,
                "axis_x.rotation.damping_ratio",
            ),
            (
                |p| p.axis_y.translation.damping_ratio = f64::NAN,
                "axis_y.translation.damping_ratio",
            ),
            (
                |p| p.axis_y.radius_of_gyration_m = 0.0,
                "axis_y.radius_of_gyration_m",
            ),
            (
                |p| p.suspension_height_m = f64::INFINITY,
                "suspension_height_m",
            ),
            (|p| p.vertical.damping_ratio = 0.0, "vertical.damping_ratio"),
            (
                |p| p.disturbance_force.rms_fraction_of_weight = -1e-5,
                "disturbance_force.rms_fraction_of_weight",
            ),
            (
                |p| p.disturbance_torque.correlation_time_s = 0.0,
                "disturbance_torque.correlation_time_s",
            ),
            // Hung 0.5 m below its suspension point: gravity alone rocks it at 1.58 Hz.
            (
                |p| p.suspension_height_m = 0.5,
                "axis_x.rotation.natural_freq_hz",
            ),
        ];
        for (edit, key) in cases {
            let mut p = PassiveInertiaParams::default();
            edit(&mut p);
            let e = p.validate().unwrap_err().to_string();
            assert!(
                e.contains(&format!("parameter `{key}`")) && e.contains(NAME),
                "{key}: {e}"
            );
        }
        // Supported 1 m below its CM with a soft rotation: it tips over (a0 < 0), and the
        // message lists the unstable pole.
        let mut p = PassiveInertiaParams {
            suspension_height_m: -0.1,
            ..Default::default()
        };
        p.axis_x.rotation.natural_freq_hz = 0.15;
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("`axis_x`") && e.contains("not stable") && e.contains("poles"),
            "{e}"
        );
        assert!(e.contains("+0.0000e0i"), "{e}");
        // Undamped: poles on the imaginary axis.
        let mut p = PassiveInertiaParams::default();
        p.axis_y.rotation.damping_ratio = 0.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("`axis_y`") && e.contains("poles"), "{e}");
        // Under active-over-passive the path is prefixed.
        let p = PassiveInertiaParams {
            mass_kg: -1.0,
            ..Default::default()
        };
        let e = p
            .validate_at("active-over-passive", "passive.")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`passive.mass_kg`"), "{e}");
    }

    #[test]
    fn params_are_strict_serde_with_defaults() {
        let d: Design = toml::from_str(
            "name = \"passive-inertia\"\n[params]\nsuspension_height_m = 0.1\n[params.axis_x.rotation]\nnatural_freq_hz = 2.0\ndamping_ratio = 0.2\n",
        )
        .unwrap();
        match &d {
            Design::PassiveInertia(p) => {
                assert_eq!(p.axis_x.rotation.natural_freq_hz, 2.0);
                assert_eq!(p.axis_y, PassiveInertiaParams::default().axis_y);
                assert_eq!(p.mass_kg, 907.2);
            }
            _ => unreachable!(),
        }
        let e = toml::from_str::<Design>("name = \"passive-inertia\"\n[params]\nmass = 1.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("mass"), "{e}");
        // A partial table keeps the other fields' defaults.
        let d: Design = toml::from_str(
            "name = \"passive-inertia\"\n[params.vertical]\nnatural_freq_hz = 2.0\n",
        )
        .unwrap();
        match d {
            Design::PassiveInertia(p) => assert_eq!(p.vertical.damping_ratio, 0.1),
            _ => unreachable!(),
        }
        let j = serde_json::to_string(&Design::PassiveInertia(
            PassiveInertiaParams::heath_pendulum(),
        ))
        .unwrap();
        let back: Design = serde_json::from_str(&j).unwrap();
        assert_eq!(
            back,
            Design::PassiveInertia(PassiveInertiaParams::heath_pendulum())
        );
        let _ = ACCEL_Y;
    }
}
