//! `nortronics-blend`: the gyro + accelerometer platform Northrop Nortronics proposed to NASA
//! (contract NAS 12-74; the note's Figures 10–11, Section I): the platform, hydrostatically
//! supported on a spherical bearing and torqued through two gimbals (modelled as two leveling
//! axes on the drive of Figure 4), is held by a gyro above a transition frequency and by an
//! accelerometer below it.
//!
//! What the note gives, and what this design takes from it:
//! - "At low frequencies, the platform is to be controlled by the accelerometer and at higher
//!   frequencies the gyroscope instrument is to assume control": the accelerometer erects the
//!   gyro (torques it to precess the platform towards its null), the gyro holds the platform.
//! - The transition, 0.0015 cps, is "the smallest accelerometer gain that could be used to
//!   compensate for a low-frequency gyroscope drift of 0.1 millideg/hr and a control error of
//!   0.01 arc second": with proportional erection a drift `d` leaves a tilt `d/K_a`, so
//!   `K_a = 1e-4 (arcsec/s) / 0.01 arcsec = 0.01 1/s`, i.e. 0.0016 Hz — the note's figure
//!   ([`NortronicsBlendParams::transition_freq_hz`], `K_a = 2π·f_t`).
//! - "An integrating loop is used to compensate for the long-term gyro drift rate" (a random
//!   walk at low frequencies): the erection is proportional-plus-integral, so a constant drift
//!   leaves no tilt and a random-walk drift a stationary one.
//! - "The gyroscope used in the analysis has a relatively long time constant (about 0.7 second),
//!   strong lead compensation has been used to extend the bandpass of the servo system to a
//!   calculated 1350 cps": the gyro loop has a lead network; its bandwidth is a parameter
//!   ([`NortronicsBlendParams::servo_bandwidth_hz`], default 2 Hz — see there for the choice
//!   and its cost).
//!
//! Per leveling axis (the loop of Figure 11 as modelled here; `T = I/C`, `h`, `τ` the gyro's
//! gain and time constant, `K` the gyro loop's gain):
//!
//! ```text
//!   gyro float:    τθ̈ + θ̇ = h(ω_IA + d − ω_tg)          ω_IA = δ̇ (+ Earth-rate pick-up)
//!   lead + servo:  (I/C)φ̈ + φ̇ = (K/h)·G(s)·θ,  G = ((1 + s/ω_z)/(1 + s/ω_p))ⁿ,  δ = θ₀ − φ
//!   accelerometer: r = A(s)·g(δ + a/g),  A = 1/(1 + τ_a s)
//!   erection:      ω_tg = e_IA·Ω − K_a (1 + ω_i/s) F(s) r/g,  F = ω_f²/(s + ω_f)²
//! ```
//!
//! so that, with `Q = s(1 + τs)`, `M = s(1 + Ts)`, `G = N_G/D_G`, `F = N_F/D_F`, `A = 1/D_A`,
//!
//! ```text
//!   P(s)      = Q·M·s·D_G·D_F·D_A + K·N_G·(s²·D_F·D_A + K_a·N_F·(s + ω_i))
//!   δ/θ₀      = Q·M·s·D_G·D_F·D_A / P          δ/(a/g) = −K·N_G·K_a·N_F·(s + ω_i) / P
//!   δ/d       = −K·N_G·s·D_F·D_A / P           (d: the control gyro's drift, rad/s)
//! ```
//!
//! ([`NortronicsBlendParams::characteristic_polynomial`],
//! [`NortronicsBlendParams::responses`]). Well below the gyro loop's bandwidth this is the
//! complementary pair `δ/(a/g) ≈ −K_a(s + ω_i)F/(s² + K_a(s + ω_i)F)` (the accelerometer's
//! share, falling as `K_aω_f²/ω³` above ω_f) and `δ/d ≈ −s/(s² + K_a(s + ω_i)F)` (the gyro's:
//! above the transition the platform drifts with the gyro). The diagram adds what the
//! per-axis loop leaves out, to first order: the control gyros' Earth-rate pick-up from the
//! platform's tilts, the cross-coupling of the float angle with the Earth rate along the spin
//! axis (eq. 15), the output-axis rate, and the gyros' g-sensitivity to the platform's specific
//! force (the unit tests check the diagram against a closed form with all of them, to 2e-9).
//! They change the per-axis responses by less than 1 % but in two places: the east gyro's
//! spin axis (south) carries the Earth rate ω_E cos λ, so its float angle adds a drift that
//! leaves a floor |δy/θ₀y| ≈ h·ω_E cos λ/K = 3.4e-4 below ~0.05 Hz, where the loop's own
//! rejection is deeper; and above ~0.5 Hz the gyros' g-sensitivity carries more of a/g into δ
//! than the (filtered) accelerometer does — still 5 to 200 times less than the level vial's.

use padsim_dynamics::Complex;
use padsim_dynamics::blocks::{Gain, LeadLag, Sum, TransferFunction};
use padsim_sensors::{ForceRebalanceAccel, ForceRebalanceAccelParams, GyroLoop};
use padsim_sensors::{RateIntegratingGyro, RateIntegratingGyroParams};
use serde::{Deserialize, Serialize};

use crate::PlatformError;
use crate::blocks::{CaseAxes, LevelingServo, drive_ports};
use crate::frame::{STANDARD_GRAVITY_M_S2, cross, earth_rate_local};
use crate::stage::{DesignDef, Motion, PlatformBuild, PortRef};

/// The registry name.
pub const NAME: &str = "nortronics-blend";

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// The control gyro of each leveling axis, as the note describes the Nortronics one. Every
/// field but the marked ones is `sensors`' default.
///
/// - `time_constant_s` = 0.7 s: the note ("a relatively long time constant (about 0.7
///   second)").
/// - `gain` h = 1155: *assumed* — the note gives none; h/τ = 1650 1/s is the class of the
///   note's vibration-rectification figure (0.002 deg/hr per arcsec², NOTES.md), which the
///   other padsim gyros keep too. (h only scales the float angle: the design divides it out of
///   the loop gain.)
/// - `loop_mode` = open loop: the float is free, its torque generator driven by the platform's
///   erection command (the Earth-rate reference plus the accelerometer loop).
/// - `bias_instability_deg_per_hr` = 1e-4 (0.1 millideg/hr): the note's drift figure for the
///   Nortronics gyro and its 1970 class.
/// - `rrw_deg_per_hr_per_sqrt_hr` = 5e-5: *assumed* — the note says the drift "is known to vary
///   essentially as a random walk at low frequencies" without a coefficient; with K·√(4 h) =
///   0.1 millideg/hr the walk reaches the drift figure over the note's own horizon for it ("at
///   the end of 4 hours").
/// - `g_sensitivity_*` = 0.1 deg/hr/g (the note's balanced instrument, `sensors`' default);
///   `anisoelastic_deg_per_hr_per_g2` = 0: *assumed*, to keep the design linear (its
///   rectified drift from the platform's horizontal specific forces, ~600 µg rms each, is
///   below 1e-7 deg/hr).
pub fn control_gyro() -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        time_constant_s: 0.7,
        gain: 1155.0,
        loop_mode: GyroLoop::OpenLoop,
        bias_instability_deg_per_hr: 1e-4,
        rrw_deg_per_hr_per_sqrt_hr: 5e-5,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        ..Default::default()
    }
}

/// The control accelerometer of each leveling axis. Every field but the marked ones is
/// `sensors`' default.
///
/// - `time_constant_s` = 0.05 s: *assumed* — the note gives none; `sensors`' 1 ms would be a
///   1000-rad/s mode that no affordable step integrates, and any lag far below the erection
///   filter's 27 s is immaterial to a loop that crosses over at 0.0015 Hz.
/// - `bias_instability_ug` = 0.05 µg and `vrw_ug_per_sqrt_hz` = 0.05 µg/√Hz: *assumed* from the
///   note's Nortronics requirement, a control error of 0.01 arcsec (0.048 µg of tilt): below
///   the transition the platform levels to the accelerometer's null, so an accelerometer whose
///   bias wanders by more could not meet it.
pub fn control_accelerometer() -> ForceRebalanceAccelParams {
    ForceRebalanceAccelParams {
        time_constant_s: 0.05,
        bias_instability_ug: 0.05,
        vrw_ug_per_sqrt_hz: 0.05,
        ..Default::default()
    }
}

/// The serde form of [`NortronicsBlendParams::gyro`]: `sensors::RateIntegratingGyroParams`'s
/// keys, with the *design's* defaults ([`control_gyro`]) for the keys a partial
/// `[platform.params.gyro]` table leaves out (a remote definition: the compiler checks it
/// lists every field of the sensors' struct).
#[derive(Serialize, Deserialize)]
#[serde(
    remote = "RateIntegratingGyroParams",
    deny_unknown_fields,
    default = "control_gyro"
)]
struct ControlGyroSerde {
    time_constant_s: f64,
    gain: f64,
    loop_mode: GyroLoop,
    loop_natural_freq_hz: f64,
    loop_damping_ratio: f64,
    scale_factor_error_ppm: f64,
    bias_deg_per_hr: f64,
    arw_deg_per_sqrt_hr: f64,
    bias_instability_deg_per_hr: f64,
    flicker_min_time_s: f64,
    flicker_max_time_s: f64,
    rrw_deg_per_hr_per_sqrt_hr: f64,
    drift_psd: Vec<[f64; 2]>,
    pickoff_noise_rad_per_sqrt_hz: f64,
    g_sensitivity_ia_deg_per_hr_per_g: f64,
    g_sensitivity_sra_deg_per_hr_per_g: f64,
    anisoelastic_deg_per_hr_per_g2: f64,
}

/// The serde form of [`NortronicsBlendParams::accelerometer`]:
/// `sensors::ForceRebalanceAccelParams`'s keys with the design's defaults
/// ([`control_accelerometer`]) for the keys a partial table leaves out.
#[derive(Serialize, Deserialize)]
#[serde(
    remote = "ForceRebalanceAccelParams",
    deny_unknown_fields,
    default = "control_accelerometer"
)]
struct ControlAccelSerde {
    time_constant_s: f64,
    scale_factor_error_ppm: f64,
    bias_ug: f64,
    vrw_ug_per_sqrt_hz: f64,
    bias_instability_ug: f64,
    flicker_min_time_s: f64,
    flicker_max_time_s: f64,
    threshold_ug: f64,
    full_scale_g: f64,
    angular_accel_sensitivity_m: f64,
}

/// Parameters of `nortronics-blend` (Figures 10–11).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NortronicsBlendParams {
    /// The control gyro of each leveling axis (`[platform.params.gyro]`): input axis along the
    /// leveling axis (north for the tilt about north, east for the tilt about east), output
    /// axis down, spin axis horizontal. Default [`control_gyro`] (τ = 0.7 s, 0.1 millideg/hr
    /// drift class, open loop); keys left out of a partial table take those defaults, not
    /// `sensors`' (`[platform.params.gyro]` has `sensors`' keys).
    #[serde(with = "ControlGyroSerde")]
    pub gyro: RateIntegratingGyroParams,
    /// The control accelerometer of each leveling axis (`[platform.params.accelerometer]`):
    /// input axis horizontal, perpendicular to the leveling axis, so that it reads `g·(δ +
    /// a/g)` (west for the tilt about north, north for the tilt about east). Default
    /// [`control_accelerometer`], likewise for a partial table.
    #[serde(with = "ControlAccelSerde")]
    pub accelerometer: ForceRebalanceAccelParams,
    /// Transition frequency `f_t = K_a/2π` (Hz) between accelerometer and gyro control: the
    /// proportional erection gain `K_a` (rad/s of commanded platform rate per rad of
    /// accelerometer tilt). Default 0.0015 Hz (the note). Must be below `servo_bandwidth_hz`.
    pub transition_freq_hz: f64,
    /// Corner of the integrating loop for the gyro's drift, relative to the transition,
    /// `ω_i/(2πf_t)`: the erection is `K_a(1 + ω_i/s)`. Default 0.25 — *assumed* (the note
    /// gives the loop, not its corner): `s² + K_a s + K_aω_i` is then critically damped.
    pub drift_integral_corner_ratio: f64,
    /// Corner of the accelerometer's erection filter relative to the transition,
    /// `ω_f/(2πf_t)`: `F(s) = ω_f²/(s + ω_f)²` (two equal lags, each `1/ω_f` = 27 s with the
    /// defaults). Default 4 — *assumed* (the note gives no filter): without one the
    /// accelerometer's share of δ falls only as `K_a/ω` above the transition and would keep
    /// the 3–25-Hz translational band (470 µg rms) in δ — above ~0.06 Hz it would even exceed
    /// the level-vial loop's, which falls as ω⁻³. With it the share falls as ω⁻³ too: 0.27 of
    /// the level vial's at 3 f_t, 1/34 or less from 10 f_t up (tested); the erection loop's
    /// slow poles keep a damping of 0.7.
    pub accel_filter_corner_ratio: f64,
    /// The gyro loop's bandwidth: the frequency at which its open-loop gain
    /// `K·G(s)/(s(1 + τs)(1 + Ts))` is one (Hz); the loop gain `K` follows from it and the lead
    /// network, which is centred on it. Default 2 Hz — *a choice*: the note quotes 1350 cps as
    /// *calculated*. Reproducing it needs the lead's poles near 4 kHz, hence steps of ~4e-5 s
    /// (RK4 within `run.max_pole_error` = 1 %): a day is then 2e9 steps. 2 Hz keeps every mode
    /// of the design below 70 rad/s, inside what the default 0.01-s step (which the gyro under
    /// test's 10-Hz rate loop already sets) integrates within 0.2 %. The cost: above the
    /// bandwidth the drive holds the platform to the ground (|δ/θ₀| → 1, with a peak of 1.455
    /// near 5 Hz), so the ground's angular motion between 2 Hz and 1350 Hz is not isolated.
    /// On the reference site, through a 10-s drift test with Table I's weighting, the ground
    /// leaves 25 millideg/hr rms on this platform (23 from the 1–10 Hz band, 9 from 10–100 Hz,
    /// 4 from 0.1–1 Hz: the bare floor's 1–100 Hz rows) against 0.006 millideg/hr with the
    /// 1350-Hz loop and 48 on the bare floor (the unit test prints the band table of all
    /// three). Any value works; the run refuses a step too coarse for it.
    pub servo_bandwidth_hz: f64,
    /// Number of lead stages in G(s), 1 to 4. Default 3 — *assumed* ("strong lead
    /// compensation"; the network is not given): three stages of ratio 8 give the gyro loop a
    /// phase margin of 71° at its bandwidth and a gain margin of 3.2 (10 dB).
    pub lead_stages: u32,
    /// Pole-to-zero ratio `ω_p/ω_z` of each lead stage, > 1; the stages' zeros sit at
    /// `2πf_bw/√ratio`, their poles at `2πf_bw·√ratio` (maximum phase lead at the bandwidth).
    /// Default 8 — *assumed* (see `lead_stages`).
    pub lead_ratio: f64,
    /// Effective moment of inertia over damping of the platform on its gimbal torquers, I/C
    /// (s). Default 3 s — *assumed*: the note gives none for the spherical bearing, so the
    /// MIT drive's figure (Figure 5) is kept, which also makes the comparison with
    /// `mit-level-vial` one of sensors, not of drives.
    pub inertia_over_damping_s: f64,
}

impl Default for NortronicsBlendParams {
    fn default() -> Self {
        NortronicsBlendParams {
            gyro: control_gyro(),
            accelerometer: control_accelerometer(),
            transition_freq_hz: 0.0015,
            drift_integral_corner_ratio: 0.25,
            accel_filter_corner_ratio: 4.0,
            servo_bandwidth_hz: 2.0,
            lead_stages: 3,
            lead_ratio: 8.0,
            inertia_over_damping_s: 3.0,
        }
    }
}

fn bad(param: &str, reason: impl Into<String>) -> PlatformError {
    PlatformError::InvalidParameter {
        design: NAME,
        param: param.to_string(),
        reason: reason.into(),
    }
}

fn sensor_error(e: padsim_sensors::SensorError) -> PlatformError {
    PlatformError::Sensor {
        design: NAME,
        error: e,
    }
}

/// `a + bi` with 4 significant digits, for messages.
fn fmt_pole(s: Complex<f64>) -> String {
    if s.im.abs() < 1e-12 * s.norm().max(1e-300) {
        format!("{:.4e}", s.re)
    } else {
        format!("{:.4e}{:+.4e}i", s.re, s.im)
    }
}

/// Product of two polynomials (descending powers).
fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// Sum of two polynomials (descending powers, aligned at the constant term).
fn poly_add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let pad = |p: &[f64]| {
        let mut v = vec![0.0; n - p.len()];
        v.extend_from_slice(p);
        v
    };
    pad(a).iter().zip(pad(b)).map(|(x, y)| x + y).collect()
}

fn poly_scale(a: &[f64], k: f64) -> Vec<f64> {
    a.iter().map(|c| c * k).collect()
}

fn poly_eval(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

/// The polynomial pieces of one axis's loop (descending powers of s).
struct LoopPolys {
    /// `Q·M·s = s³(1 + τs)(1 + Ts)`.
    qms: Vec<f64>,
    /// `s(1 + τs)(1 + Ts)`, the gyro loop's plant denominator.
    plant: Vec<f64>,
    n_g: Vec<f64>,
    d_g: Vec<f64>,
    n_f: Vec<f64>,
    d_f: Vec<f64>,
    d_a: Vec<f64>,
    /// `s + ω_i`.
    pi: Vec<f64>,
    k: f64,
    k_a: f64,
}

impl NortronicsBlendParams {
    /// `K_a = 2π·f_t` (1/s).
    pub fn erection_gain_per_s(&self) -> f64 {
        TAU * self.transition_freq_hz
    }

    /// The lead stage's zero and pole `(ω_z, ω_p)` (rad/s).
    fn lead_corners(&self) -> (f64, f64) {
        let wc = TAU * self.servo_bandwidth_hz;
        let r = self.lead_ratio.sqrt();
        (wc / r, wc * r)
    }

    /// The gyro loop's gain `K` (1/s): `|K·G(jω_c)/(jω_c(1 + jω_cτ)(1 + jω_cT))| = 1` at the
    /// bandwidth ω_c, with `|G(jω_c)| = ratio^(n/2)` (each stage centred on ω_c).
    pub fn gyro_loop_gain_per_s(&self) -> f64 {
        let wc = TAU * self.servo_bandwidth_hz;
        let (tau, t) = (self.gyro.time_constant_s, self.inertia_over_damping_s);
        wc * (1.0 + (wc * tau).powi(2)).sqrt() * (1.0 + (wc * t).powi(2)).sqrt()
            / self.lead_ratio.powf(0.5 * self.lead_stages as f64)
    }

    fn polys(&self) -> LoopPolys {
        let (tau, t) = (self.gyro.time_constant_s, self.inertia_over_damping_s);
        let (wz, wp) = self.lead_corners();
        let k_a = self.erection_gain_per_s();
        let wi = self.drift_integral_corner_ratio * k_a;
        let wf = self.accel_filter_corner_ratio * k_a;
        let (mut n_g, mut d_g) = (vec![1.0], vec![1.0]);
        for _ in 0..self.lead_stages {
            n_g = poly_mul(&n_g, &[1.0 / wz, 1.0]);
            d_g = poly_mul(&d_g, &[1.0 / wp, 1.0]);
        }
        let plant = poly_mul(&poly_mul(&[1.0, 0.0], &[tau, 1.0]), &[t, 1.0]);
        LoopPolys {
            qms: poly_mul(&plant, &[1.0, 0.0, 0.0]),
            plant,
            n_g,
            d_g,
            n_f: vec![wf * wf],
            d_f: vec![1.0, 2.0 * wf, wf * wf],
            d_a: vec![self.accelerometer.time_constant_s, 1.0],
            pi: vec![1.0, wi],
            k: self.gyro_loop_gain_per_s(),
            k_a,
        }
    }

    /// The characteristic polynomial of one axis's loop (descending powers of s), degree
    /// `8 + lead_stages`: `P = Q·M·s·D_G·D_F·D_A + K·N_G·(s²·D_F·D_A + K_a·N_F·(s + ω_i))`
    /// (module docs). The diagram's poles are these (each twice) to the first-order couplings
    /// the per-axis loop leaves out.
    pub fn characteristic_polynomial(&self) -> Vec<f64> {
        let p = self.polys();
        let fa = poly_mul(&p.d_f, &p.d_a);
        let left = poly_mul(&poly_mul(&p.qms, &p.d_g), &fa);
        let inner = poly_add(
            &poly_mul(&[1.0, 0.0, 0.0], &fa),
            &poly_scale(&poly_mul(&p.n_f, &p.pi), p.k_a),
        );
        poly_add(&left, &poly_scale(&poly_mul(&p.n_g, &inner), p.k))
    }

    /// The gyro loop alone (no erection): `s(1 + τs)(1 + Ts)·D_G + K·N_G`.
    pub fn gyro_loop_polynomial(&self) -> Vec<f64> {
        let p = self.polys();
        poly_add(&poly_mul(&p.plant, &p.d_g), &poly_scale(&p.n_g, p.k))
    }

    /// The per-axis loop's responses at `s = j2πf` (module docs): `(δ/θ₀, δ/(a/g), δ/d)`,
    /// with `a` the acceleration the axis's accelerometer reads as tilt (about north: `−a_y`;
    /// about east: `+a_x`) and `d` the control gyro's drift (rad/s).
    pub fn responses(&self, f_hz: f64) -> (Complex<f64>, Complex<f64>, Complex<f64>) {
        let s = Complex::new(0.0, TAU * f_hz);
        let p = self.polys();
        let e = |q: &[f64]| poly_eval(q, s);
        let den = e(&self.characteristic_polynomial());
        let fa = e(&p.d_f) * e(&p.d_a);
        (
            e(&p.qms) * e(&p.d_g) * fa / den,
            -(e(&p.n_g) * e(&p.n_f) * e(&p.pi)) * (p.k * p.k_a) / den,
            -(e(&p.n_g) * s * fa) * p.k / den,
        )
    }

    /// Check every field (naming the first bad one); refuse a transition at or above the gyro
    /// loop's bandwidth, and an unstable gyro loop or blend with its right-half-plane poles
    /// named.
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.gyro.validate().map_err(sensor_error)?;
        if self.gyro.loop_mode != GyroLoop::OpenLoop {
            return Err(bad(
                "gyro.loop_mode",
                "must be \"open-loop\": the platform's erection command drives the control \
                 gyro's torque generator (a rate loop would null the float the servo reads)",
            ));
        }
        self.accelerometer.validate().map_err(sensor_error)?;
        let positive = |name: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(
                    name,
                    format!("must be finite and > 0 ({unit}), got {v}"),
                ))
            }
        };
        positive("transition_freq_hz", self.transition_freq_hz, "Hz")?;
        positive(
            "drift_integral_corner_ratio",
            self.drift_integral_corner_ratio,
            "1",
        )?;
        positive(
            "accel_filter_corner_ratio",
            self.accel_filter_corner_ratio,
            "1",
        )?;
        positive("servo_bandwidth_hz", self.servo_bandwidth_hz, "Hz")?;
        positive("inertia_over_damping_s", self.inertia_over_damping_s, "s")?;
        if !(1..=4).contains(&self.lead_stages) {
            return Err(bad(
                "lead_stages",
                format!("must be 1 to 4, got {}", self.lead_stages),
            ));
        }
        if !(self.lead_ratio.is_finite() && self.lead_ratio > 1.0) {
            return Err(bad(
                "lead_ratio",
                format!("must be finite and > 1 (a lead), got {}", self.lead_ratio),
            ));
        }
        if self.transition_freq_hz >= self.servo_bandwidth_hz {
            return Err(bad(
                "transition_freq_hz",
                format!(
                    "{} Hz is not below the gyro loop's bandwidth servo_bandwidth_hz = {} Hz: the \
                     gyro cannot take over from the accelerometer above the transition",
                    self.transition_freq_hz, self.servo_bandwidth_hz
                ),
            ));
        }
        let unstable = |poly: &[f64], param: &str, what: &str| -> Result<(), PlatformError> {
            let roots = padsim_dynamics::polynomial_roots(poly)
                .map_err(|e| bad(param, format!("no closed-loop poles: {e}")))?;
            let offending: Vec<String> = roots
                .iter()
                .filter(|s| s.re >= 0.0)
                .map(|&s| fmt_pole(s))
                .collect();
            if offending.is_empty() {
                Ok(())
            } else {
                Err(bad(
                    param,
                    format!(
                        "makes the {what} unstable: closed-loop poles {} 1/s on or right of \
                         the imaginary axis",
                        offending.join(", ")
                    ),
                ))
            }
        };
        unstable(
            &self.gyro_loop_polynomial(),
            "servo_bandwidth_hz",
            &format!(
                "gyro loop ({} Hz with {} lead stage(s) of ratio {}, gyro.time_constant_s = {} \
                 s, inertia_over_damping_s = {} s)",
                self.servo_bandwidth_hz,
                self.lead_stages,
                self.lead_ratio,
                self.gyro.time_constant_s,
                self.inertia_over_damping_s
            ),
        )?;
        unstable(
            &self.characteristic_polynomial(),
            "transition_freq_hz",
            &format!(
                "blend (transition {} Hz, drift_integral_corner_ratio = {}, \
                 accel_filter_corner_ratio = {}, accelerometer.time_constant_s = {} s, over a \
                 {}-Hz gyro loop)",
                self.transition_freq_hz,
                self.drift_integral_corner_ratio,
                self.accel_filter_corner_ratio,
                self.accelerometer.time_constant_s,
                self.servo_bandwidth_hz
            ),
        )
    }
}

/// The sensors of one leveling axis, in platform coordinates: the control gyro's case axes
/// `[IA, OA, SRA]` and the control accelerometer's input axis.
///
/// The gyro's input axis is the leveling axis `u` (north for the tilt about north θx, east
/// for θy), so that it senses the platform's inertial rate about it — `δ̇` plus the Earth
/// rate's component, `u·Ω` nominally and `(u × Ω)·δ` from the tilts (the pick-up of
/// `CaseAxes`); its output axis is down and its spin axis `OA × IA` (east, resp. south), as
/// `sensors::RateIntegratingGyro` requires `IA × SRA = OA`. The accelerometer's input axis is
/// `u × down` (west, resp. north): the specific force along it is `g·δ − a_y` (resp.
/// `g·δ + a_x`), i.e. `g·(tilt + a/g)` with the sign of the level vial.
fn axis_sensors(u: [f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
    let down = [0.0, 0.0, 1.0];
    ([u, down, cross(down, u)], cross(u, down))
}

/// `nortronics-blend` (Figures 10–11), both leveling axes, on a base of motion `base`.
///
/// Per axis `a ∈ {x (tilt about north), y (tilt about east)}`:
///
/// ```text
///  base θa ─►(+) δa = θa − φa ──────────────┬─────────────────────────────┐
///             ▲ −                  platform motion (attitude, rate, specific force)
///             │                             ▼                             ▼
///             │        control_gyro_a_case (CaseAxes, IA = u_a)   accel_axis_a (u_a × down)
///             │                             ▼                             ▼
///             │       control_gyro_a (open loop): float angle θ   control_accel_a (lag τ_a)
///             │                             ▼ θ                           ▼ r = g(δ + a/g)
///             │              lead_a_1 … lead_a_n: G(s)             erection_a:
///             │                             ▼                     −K_a ω_f²(s + ω_i)/(g s (s + ω_f)²)
///             └──── φa ◄── servo_a: (I/C)φ̈ + φ̇ = (K/h)·Gθ          ▼ ω_e
///                           control_gyro_a.torque_cmd ◄── torque_cmd_a: ω_e + u_a·Ω (reference)
/// ```
///
/// Blocks: `drive` ([`LevelingDrive`]), `platform_specific_force` (with the shared `gravity`
/// block), and per axis `control_gyro_a_case` ([`CaseAxes`]), `control_gyro_a`
/// (`sensors::RateIntegratingGyro`, noise terms as disturbances `control_gyro_a/…`),
/// `lead_a_1`…`lead_a_n` (`dynamics::blocks::LeadLag`), `servo_a` ([`LevelingServo`]),
/// `accel_axis_a` (a 1×3 gain), `control_accel_a` (`sensors::ForceRebalanceAccel`, noise terms
/// `control_accel_a/…`), `erection_a` (a transfer function), `torque_cmd_a` (a sum). Constants:
/// `control_gyro_a/earth_rate_nominal` (the Earth rate in the gyro's case axes at the nominal
/// orientation, the site's latitude [`PlatformBuild::latitude_rad`]),
/// `control_gyro_a/reference_rate` (its input-axis component, which the torque command adds so
/// the loop holds the platform to the Earth, not to inertial space — as the gyro under test's
/// reference does) and `control_accel_a/angular_accel` (0). The azimuth follows the base.
pub fn build_stage(
    p: &NortronicsBlendParams,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    let omega = earth_rate_local(pb.latitude_rad);
    build_stage_with_earth_rate(p, pb, base, omega)
}

/// [`build_stage`] with the Earth's rate `omega` (local frame, rad/s) given (tests build it
/// without one, to compare with the per-axis loop exactly).
fn build_stage_with_earth_rate(
    p: &NortronicsBlendParams,
    pb: &mut PlatformBuild,
    base: Motion,
    omega: [f64; 3],
) -> Result<Motion, PlatformError> {
    let drive = pb.leveling_drive("drive", base);
    let at = |port| PortRef { block: drive, port };
    let platform = Motion {
        attitude: at(drive_ports::ATTITUDE),
        rate: at(drive_ports::RATE),
        accel: at(drive_ports::ACCEL),
    };
    let force = pb.specific_force_of("platform_specific_force", platform);
    let k_servo = p.gyro_loop_gain_per_s() / p.gyro.gain;
    let (wz, wp) = p.lead_corners();
    let k_a = p.erection_gain_per_s();
    let (wi, wf) = (
        p.drift_integral_corner_ratio * k_a,
        p.accel_filter_corner_ratio * k_a,
    );
    let to_dynamics = |what: &str, e: padsim_dynamics::DynamicsError| {
        bad(what, format!("gives no realisable block: {e}"))
    };
    for (axis, u, angle_in, rate_in) in [
        (
            "x",
            [1.0, 0.0, 0.0],
            drive_ports::DRIVE_ANGLE_X,
            drive_ports::DRIVE_RATE_X,
        ),
        (
            "y",
            [0.0, 1.0, 0.0],
            drive_ports::DRIVE_ANGLE_Y,
            drive_ports::DRIVE_RATE_Y,
        ),
    ] {
        let (gyro_axes, accel_axis) = axis_sensors(u);
        let case = CaseAxes::new(gyro_axes, omega);
        let nominal = case.nominal_rate();
        let gyro_name = format!("control_gyro_{axis}");
        let accel_name = format!("control_accel_{axis}");
        let gyro = RateIntegratingGyro::new(p.gyro.clone()).map_err(sensor_error)?;
        let accel = ForceRebalanceAccel::new(p.accelerometer.clone()).map_err(sensor_error)?;
        let c = pb.builder.add(format!("{gyro_name}_case"), case);
        let g = pb.add_sensor(&gyro_name, gyro);
        let acc = pb.add_sensor(&accel_name, accel);
        let b = &mut pb.builder;
        let proj = b.add(
            format!("accel_axis_{axis}"),
            Gain::matrix(nalgebra::DMatrix::from_row_slice(1, 3, &accel_axis))
                .map_err(|e| to_dynamics("accelerometer axis", e))?,
        );
        let erection = b.add(
            format!("erection_{axis}"),
            TransferFunction::from_zpk(
                &[Complex::new(-wi, 0.0)],
                &[
                    Complex::new(0.0, 0.0),
                    Complex::new(-wf, 0.0),
                    Complex::new(-wf, 0.0),
                ],
                -k_a * wf * wf / STANDARD_GRAVITY_M_S2,
            )
            .map_err(|e| to_dynamics("transition_freq_hz", e))?,
        );
        let torque = b.add(
            format!("torque_cmd_{axis}"),
            Sum::signs("++").map_err(|e| to_dynamics("torque command", e))?,
        );
        let servo = b.add(
            format!("servo_{axis}"),
            LevelingServo::new(k_servo, p.inertia_over_damping_s, None),
        );
        // Platform motion → gyro case; specific force → gyro (g-sensitivity) and accelerometer.
        b.connect(
            platform.attitude.block,
            platform.attitude.port,
            c,
            "attitude",
        );
        b.connect(platform.rate.block, platform.rate.port, c, "rate");
        b.connect(force.block, force.port, c, "specific_force");
        b.connect(c, "case_rate", g, "case_rate");
        b.connect(c, "case_force", g, "specific_force");
        b.connect(force.block, force.port, proj, "u");
        b.connect(proj, "y", acc, "accel");
        // Erection: accelerometer → filter and PI → torque command (+ the Earth-rate reference).
        b.connect(acc, "indicated_accel", erection, "u");
        b.connect(erection, "y", torque, "u0");
        b.connect(torque, "y", g, "torque_cmd");
        // Gyro loop: float angle → lead stages → servo → drive.
        let mut signal = (g, "float_angle");
        for stage in 1..=p.lead_stages {
            let lead = b.add(
                format!("lead_{axis}_{stage}"),
                LeadLag::new(1.0, 1.0 / wz, 1.0 / wp)
                    .map_err(|e| to_dynamics("servo_bandwidth_hz", e))?,
            );
            b.connect(signal.0, signal.1, lead, "u");
            signal = (lead, "y");
        }
        b.connect(signal.0, signal.1, servo, "indicated_tilt");
        b.connect(servo, "angle", drive, angle_in);
        b.connect(servo, "rate", drive, rate_in);
        pb.feed_constant(
            &format!("{gyro_name}/earth_rate_nominal"),
            nominal.to_vec(),
            c,
            "earth_rate_nominal",
        );
        pb.feed_constant(
            &format!("{gyro_name}/reference_rate"),
            vec![nominal[0]],
            torque,
            "u1",
        );
        pb.feed_constant(
            &format!("{accel_name}/angular_accel"),
            vec![0.0],
            acc,
            "angular_accel",
        );
    }
    Ok(pb.stage("blend", platform))
}

impl DesignDef for NortronicsBlendParams {
    fn validate(&self) -> Result<(), PlatformError> {
        NortronicsBlendParams::validate(self)
    }
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        build_stage(self, pb, base)
    }
    /// Linear to first order unless the accelerometer has a threshold or the gyro an
    /// anisoelastic (g²) term (the accelerometer's clipping at full scale is never reached).
    fn is_linear(&self) -> bool {
        self.accelerometer.threshold_ug == 0.0 && self.gyro.anisoelastic_deg_per_hr_per_g2 == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::designs::MitLevelVialParams;
    use crate::frame::{ARCSEC_RAD, DEG_PER_HR_RAD_S, NOTE_SITE_LATITUDE_DEG, TILT_X, dot};
    use crate::stage::{
        ATTITUDE_OUTPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_BLOCK,
        GROUND_RATE_INPUT, GroundEntry,
    };
    use crate::{Design, SignalStream};
    use padsim_dynamics::{
        Diagram, Integrator, LinearModel, SimOptions, frequency_response, linearize, poles,
    };
    use padsim_spectra::Psd;
    use padsim_spectra::integrate::log_integral;
    use padsim_spectra::reference::{
        TABLE_I_BAND_EDGES_HZ, gyro_filter_error_weight, weinstock_accel, weinstock_angular,
    };

    const G: f64 = STANDARD_GRAVITY_M_S2;

    /// The design's diagram, unchecked, at the note's site or with the Earth's rate `omega`,
    /// linearised.
    fn linear_model(p: &NortronicsBlendParams, omega: Option<[f64; 3]>) -> (LinearModel, Diagram) {
        let lat = NOTE_SITE_LATITUDE_DEG.to_radians();
        let mut pb = PlatformBuild::on_ground(NAME, GroundEntry::Exported, lat);
        let base = pb.top;
        pb.top = match omega {
            Some(w) => build_stage_with_earth_rate(p, &mut pb, base, w).unwrap(),
            None => build_stage(p, &mut pb, base).unwrap(),
        };
        pb.export_top();
        let pd = pb.build().unwrap();
        let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        (lm, pd.diagram)
    }

    /// Columns and rows of the linear model: (accel, attitude, rate) inputs, δ output.
    fn ports(d: &Diagram) -> (usize, usize, usize, usize) {
        let col = |n| d.input_offset(n).unwrap();
        (
            col(GROUND_ACCEL_INPUT),
            col(GROUND_ATTITUDE_INPUT),
            col(GROUND_RATE_INPUT),
            d.output_offset(ATTITUDE_OUTPUT).unwrap(),
        )
    }

    /// `ours` and `reference` are the same multiset, to `tol` relative.
    fn same_roots(ours: &[Complex<f64>], reference: &[Complex<f64>], tol: f64) -> bool {
        let near = |set: &[Complex<f64>], r: &Complex<f64>| {
            set.iter()
                .filter(|z| (*z - r).norm() <= tol * r.norm().max(1e-6))
                .count()
        };
        ours.len() == reference.len()
            && reference
                .iter()
                .all(|r| near(ours, r) == near(reference, r))
    }

    /// Quiet sensors (no noise, no g-sensitivity): the per-axis loop exactly, once the Earth's
    /// rate is off too.
    fn quiet() -> NortronicsBlendParams {
        let mut p = NortronicsBlendParams::default();
        p.gyro.bias_instability_deg_per_hr = 0.0;
        p.gyro.rrw_deg_per_hr_per_sqrt_hr = 0.0;
        p.gyro.g_sensitivity_ia_deg_per_hr_per_g = 0.0;
        p.gyro.g_sensitivity_sra_deg_per_hr_per_g = 0.0;
        p.accelerometer.bias_instability_ug = 0.0;
        p.accelerometer.vrw_ug_per_sqrt_hz = 0.0;
        p
    }

    const FREQS: [f64; 12] = [
        1e-4, 5e-4, 0.0015, 0.003, 0.01, 0.05, 0.2, 1.0, 2.0, 4.0, 10.0, 100.0,
    ];

    #[test]
    fn per_axis_loop_is_the_diagram_without_earth_rate_and_g_sensitivity() {
        // Default noise terms on, so that δ/d comes out of the gyro's drift port.
        let mut p = NortronicsBlendParams::default();
        p.gyro.g_sensitivity_ia_deg_per_hr_per_g = 0.0;
        p.gyro.g_sensitivity_sra_deg_per_hr_per_g = 0.0;
        let (lm, d) = linear_model(&p, Some([0.0; 3]));
        // Poles: each axis's 8 + n roots of P, twice.
        let roots = padsim_dynamics::polynomial_roots(&p.characteristic_polynomial()).unwrap();
        assert_eq!(roots.len(), 8 + p.lead_stages as usize);
        let twice: Vec<Complex<f64>> = roots.iter().flat_map(|&r| [r, r]).collect();
        let dp = poles(&lm).unwrap();
        assert!(same_roots(&dp, &twice, 1e-7), "{dp:?} vs {roots:?}");
        let (acc, att, rate, row) = ports(&d);
        let drift = |axis| {
            d.input_offset(&format!("control_gyro_{axis}/bias_instability"))
                .unwrap()
        };
        let noise = |axis| {
            d.input_offset(&format!("control_accel_{axis}/vrw"))
                .unwrap()
        };
        // The gyro block has no exact linear model: central differences leave ~1e-11 in its
        // coefficients, which the loop's cancellation at 1e-4 Hz (|δ/θ₀| ≈ 6e-8) raises to
        // ~1e-9 of the response.
        let mut worst: f64 = 0.0;
        let mut check = |got: Complex<f64>, want: Complex<f64>, what: &str, f: f64| {
            let rel = (got - want).norm() / want.norm();
            worst = worst.max(rel);
            assert!(rel < 1e-8, "f {f}, {what}: {got} vs {want}");
        };
        for &f in &FREQS {
            let s = Complex::new(0.0, TAU * f);
            let (dt, da, dd) = p.responses(f);
            let h = |i: usize, o: usize| frequency_response(&lm, i, o, f).unwrap();
            for (axis, name) in [(0, "x"), (1, "y")] {
                let ht = h(att + axis, row + axis) + s * h(rate + axis, row + axis);
                check(ht, dt, "δ/θ₀", f);
                check(h(drift(name), row + axis), dd, "δ/d", f);
                // The accelerometer's noise reads as g·(a/g).
                check(h(noise(name), row + axis) * G, da, "δ/(noise/g)", f);
            }
            // The accelerations each axis reads as tilt: −a_y about north, +a_x about east.
            check(-h(acc + 1, row) * G, da, "δx/(a_y/g)", f);
            check(h(acc, row + 1) * G, da, "δy/(a_x/g)", f);
        }
        println!(
            "nortronics-blend per-axis loop vs diagram: worst relative difference {worst:.2e}"
        );
    }

    /// The full diagram's δ per unit of ground channel, solved in closed form with every
    /// first-order coupling the per-axis loop leaves out: per axis, the gyro float
    /// `θ(τs² + s − hω_SRA) = h(ω_IA' + d − ω_e) − τsω_OA'` with the case rates of `CaseAxes`
    /// (`ω_i' = (e_i × Ω)·Δ + s·e_i·Δ`, `Δ = (δx, δy, ψ)`), the drift `d` from the
    /// g-sensitivity to the platform's specific force `(a_x + gδy, a_y − gδx, a_z)`, and the
    /// accelerometer and erection on the same force; then `δ = θ₀ − (K/h)Gθ/(s(1 + Ts))` for
    /// both axes at once (2×2). Returns `[δx, δy]` per unit of `channel` (frame order).
    fn coupled_response(
        p: &NortronicsBlendParams,
        lat: f64,
        channel: usize,
        f: f64,
    ) -> [Complex<f64>; 2] {
        let s = Complex::new(0.0, TAU * f);
        let one = Complex::new(1.0, 0.0);
        let c3 = |v: [f64; 3]| v.map(|x| Complex::new(x, 0.0));
        let omega = earth_rate_local(lat);
        let q = p.polys();
        let e = |poly: &[f64]| poly_eval(poly, s);
        let (h, tau, t) = (
            p.gyro.gain,
            p.gyro.time_constant_s,
            p.inertia_over_damping_s,
        );
        let g_ia = p.gyro.g_sensitivity_ia_deg_per_hr_per_g * DEG_PER_HR_RAD_S / G;
        let g_sra = p.gyro.g_sensitivity_sra_deg_per_hr_per_g * DEG_PER_HR_RAD_S / G;
        let lead = e(&q.n_g) / e(&q.d_g);
        let accel = one / e(&q.d_a);
        let erect = -(e(&q.n_f) * e(&q.pi)) * (q.k_a / G) / (e(&q.d_f) * s);
        // Over Δ = (δx, δy, ψ): the specific force's tilt part f' = (gδy, −gδx, 0) projected on
        // e is (−g e_y, g e_x, 0)·Δ.
        let force_on = |v: [f64; 3]| c3([-G * v[1], G * v[0], 0.0]);
        // (α over Δ, β over a) of φ_a = α·Δ + β·a.
        let mut alpha = [[Complex::new(0.0, 0.0); 3]; 2];
        let mut beta = [[Complex::new(0.0, 0.0); 3]; 2];
        for (axis, u) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]].into_iter().enumerate() {
            let ([ia, oa, sra], v) = axis_sensors(u);
            let w_sra = dot(sra, omega);
            let (k_ia, k_oa) = (c3(cross(ia, omega)), c3(cross(oa, omega)));
            let (fia, fsra, fv) = (force_on(ia), force_on(sra), force_on(v));
            let qeff = s * s * tau + s - h * w_sra;
            let servo = lead * (q.k / h) / (s * (one + s * t));
            for j in 0..3 {
                let num = (k_ia[j] + s * ia[j] + fia[j] * g_ia + fsra[j] * g_sra
                    - erect * accel * fv[j])
                    * h
                    - (k_oa[j] + s * oa[j]) * s * tau;
                alpha[axis][j] = servo * num / qeff;
                let num_a = (one * (ia[j] * g_ia + sra[j] * g_sra) - erect * accel * v[j]) * h;
                beta[axis][j] = servo * num_a / qeff;
            }
        }
        // (I + α₂) δ = θ₀ − α·ψ − β·a.
        let m = nalgebra::Matrix2::new(
            one + alpha[0][0],
            alpha[0][1],
            alpha[1][0],
            one + alpha[1][1],
        );
        let rhs = if channel >= TILT_X {
            let k = channel - TILT_X;
            let mut r = nalgebra::Vector2::new(-alpha[0][2], -alpha[1][2]);
            if k < 2 {
                r = nalgebra::Vector2::zeros();
                r[k] = one;
            } else {
                r *= Complex::new(1.0, 0.0);
            }
            r
        } else {
            nalgebra::Vector2::new(-beta[0][channel], -beta[1][channel])
        };
        let x = m.lu().solve(&rhs).unwrap();
        [x[0], x[1]]
    }

    #[test]
    fn full_diagram_is_the_coupled_closed_form_and_the_couplings_are_small() {
        let p = NortronicsBlendParams::default();
        let lat = NOTE_SITE_LATITUDE_DEG.to_radians();
        let (lm, d) = linear_model(&p, None);
        let (acc, att, rate, row) = ports(&d);
        let (mut worst_fit, mut worst_tilt, mut worst_accel): (f64, f64, f64) = (0.0, 0.0, 0.0);
        // From 5e-4 Hz: at 1e-4 Hz the loop's cancellation (see the per-axis test) raises the
        // linearisation's rounding to a few 1e-8 of the cross-axis terms.
        for &f in &FREQS[1..] {
            let s = Complex::new(0.0, TAU * f);
            let (dt, da, _) = p.responses(f);
            for channel in 0..6 {
                let want = coupled_response(&p, lat, channel, f);
                // Relative to the larger of the two axes' responses to this channel.
                let scale = want[0].norm().max(want[1].norm());
                for (axis, w) in want.iter().enumerate() {
                    let got = if channel < TILT_X {
                        frequency_response(&lm, acc + channel, row + axis, f).unwrap()
                    } else {
                        let k = channel - TILT_X;
                        frequency_response(&lm, att + k, row + axis, f).unwrap()
                            + s * frequency_response(&lm, rate + k, row + axis, f).unwrap()
                    };
                    if scale == 0.0 {
                        // The vertical acceleration: no horizontal sensor feels it.
                        assert_eq!(got.norm(), 0.0, "f {f}, channel {channel}");
                        continue;
                    }
                    let rel = (got - w).norm() / scale;
                    worst_fit = worst_fit.max(rel);
                    assert!(
                        rel < 1e-8,
                        "f {f}, channel {channel}, axis {axis}: {got} vs {w}"
                    );
                }
            }
            // What the per-axis loop leaves out, relative to its own response: for the tilts
            // the Earth-rate couplings; for the accelerations also the control gyros'
            // g-sensitivity, which above ~0.5 Hz carries more of a/g into δ than the
            // accelerometer does (its path is filtered away; the gyro's is not).
            let (tx, ty) = (
                coupled_response(&p, lat, TILT_X, f)[0],
                coupled_response(&p, lat, TILT_X + 1, f)[1],
            );
            // One coupling matters where the loop rejects the tilt deeply: the east gyro's spin
            // axis (south) carries the Earth rate ω_E cos λ, and its float angle, which follows
            // the platform's angle (θ ≈ hδ/(1 + τs) above the erection's band), turns the input
            // axis into it (eq. 15): a drift ω_E cos λ·θ, which the loop returns through δ/d —
            // relative to δy/θ₀y, `c = h·ω_E cos λ·|δ/d|/|1 + τs|` (3.8 % at 0.2 Hz, 0.25 % at
            // 1 Hz), and below 0.01 Hz, where the erection is too slow to null it, a floor
            // |δy/θ₀y| ≈ h·ω_E cos λ/K = 3.4e-4. The north gyro's spin axis (east) carries no
            // Earth rate.
            let hw = p.gyro.gain * crate::frame::EARTH_RATE_RAD_S * lat.cos();
            let floor = hw / p.gyro_loop_gain_per_s();
            let c = hw * p.responses(f).2.norm()
                / (1.0 + (TAU * f * p.gyro.time_constant_s).powi(2)).sqrt();
            assert!((tx - dt).norm() < 0.01 * dt.norm(), "f {f}: {tx} vs {dt}");
            if c < 0.5 {
                let rel = (ty - dt).norm() / dt.norm();
                assert!(
                    rel < 1.3 * c + 1e-3,
                    "f {f}: {ty} vs {dt}: {rel} vs c = {c}"
                );
            }
            worst_tilt = worst_tilt.max((tx - dt).norm() / dt.norm());
            if (0.003..=0.01).contains(&f) {
                let r = ty.norm() / floor;
                assert!(
                    (0.5..2.0).contains(&r),
                    "f {f}: |δy/θ₀y| {} vs {floor}",
                    ty.norm()
                );
            }
            if f <= 0.1 {
                for (full, own) in [
                    (coupled_response(&p, lat, 1, f)[0] * G, -da),
                    (coupled_response(&p, lat, 0, f)[1] * G, da),
                ] {
                    worst_accel = worst_accel.max((full - own).norm() / own.norm());
                }
            }
        }
        println!(
            "nortronics-blend: coupled closed form vs diagram {worst_fit:.2e}; left out of the \
             per-axis loop: {worst_tilt:.2e} of δx/θ₀x, {worst_accel:.2e} of δ/(a/g) up to \
             0.1 Hz"
        );
        assert!(worst_accel < 0.01, "{worst_accel}");
        // The poles move by as little.
        let roots = padsim_dynamics::polynomial_roots(&p.characteristic_polynomial()).unwrap();
        let twice: Vec<Complex<f64>> = roots.iter().flat_map(|&r| [r, r]).collect();
        assert!(same_roots(&poles(&lm).unwrap(), &twice, 0.01));
    }

    #[test]
    fn a_still_platform_stays_level_because_the_reference_removes_the_earth_rate() {
        // Quiet sensors, still ground: the north gyro senses ω_E cos λ = 11.1 deg/hr, which
        // its torque command cancels; without that reference the erection would have to
        // hold it, tilting the platform by up to ω_E cos λ / K_a ≈ 1190 arcsec.
        let design = Design::NortronicsBlend(quiet());
        let pd = design
            .build(GroundEntry::Stream, NOTE_SITE_LATITUDE_DEG.to_radians())
            .unwrap()
            .build()
            .unwrap();
        let opts = SimOptions {
            step_s: 0.01,
            method: Integrator::Rk4,
            seed: 0,
            t0_s: 0.0,
        };
        let out = pd.diagram.output_index(ATTITUDE_OUTPUT).unwrap();
        let max_tilt = |with_reference: bool| {
            let mut sim = pd.simulator(opts).unwrap();
            sim.attach_stream(GROUND_BLOCK, Box::new(SignalStream::new(10.0, |_, _| {})))
                .unwrap();
            if !with_reference {
                sim.set_input("control_gyro_x/reference_rate", &[0.0])
                    .unwrap();
            }
            let mut worst: f64 = 0.0;
            sim.run_steps(
                60_000,
                &mut |_t: f64, _k: u64, v: &padsim_dynamics::SignalView| {
                    let a = v.output(out);
                    worst = worst.max(a[0].abs()).max(a[1].abs());
                },
            )
            .unwrap();
            worst / ARCSEC_RAD
        };
        let level = max_tilt(true);
        // The one transient left: the float's inertial rate about its output axis (down) starts
        // at zero instead of the Earth's vertical rate, a float offset of τ·ω_E sin λ that the
        // loop returns as a few milliarcsec.
        assert!(level < 0.01, "{level} arcsec");
        let unreferenced = max_tilt(false);
        assert!(unreferenced > 100.0, "{unreferenced} arcsec");
        println!(
            "still platform, 600 s: max |δ| {level:.2e} arcsec with the Earth-rate reference, \
             {unreferenced:.0} arcsec without"
        );
    }

    #[test]
    fn above_the_transition_the_blend_sees_far_less_acceleration_than_the_level_vial() {
        // The physics the ranking relies on: δ/(a/g) of the blend against the level-vial
        // loop's (mit-level-vial's defaults, −K/(s(1 + τ₁s)(1 + Ts) + K)) — the accelerometer's
        // path (the per-axis loop), and the whole diagram, where the control gyros'
        // g-sensitivity (0.1 deg/hr/g) adds a path of its own: a/g read as a drift, which the
        // platform integrates.
        let p = NortronicsBlendParams::default();
        let mit = MitLevelVialParams::default();
        let vial = |f: f64| {
            let s = Complex::new(0.0, TAU * f);
            let one = Complex::new(1.0, 0.0);
            let open =
                s * (one + s * mit.vial.time_constant_s) * (one + s * mit.inertia_over_damping_s);
            (-mit.loop_gain_per_s / (open + mit.loop_gain_per_s)).norm()
        };
        let (lm, d) = linear_model(&p, None);
        let (acc, _, _, row) = ports(&d);
        let diagram = |f: f64| {
            let x = frequency_response(&lm, acc + 1, row, f).unwrap().norm();
            let y = frequency_response(&lm, acc, row + 1, f).unwrap().norm();
            G * x.max(y)
        };
        let ft = p.transition_freq_hz;
        println!(
            "{:>10} {:>12} {:>12} {:>12} {:>8} {:>8}",
            "f (Hz)", "accel path", "diagram", "level vial", "ratio", "diagram"
        );
        let (mut worst3, mut worst10, mut worst_diagram): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for k in 0..=50 {
            let f = 3.0 * ft * 10f64.powf(k as f64 / 10.0); // 3 f_t to 450 Hz
            let (b, full, v) = (p.responses(f).1.norm(), diagram(f), vial(f));
            if k % 5 == 0 {
                println!(
                    "{f:>10.3e} {b:>12.3e} {full:>12.3e} {v:>12.3e} {:>8.4} {:>8.4}",
                    b / v,
                    full / v
                );
            }
            worst3 = worst3.max(b / v);
            worst_diagram = worst_diagram.max(full / v);
            if f >= 10.0 * ft {
                worst10 = worst10.max(b / v);
            }
        }
        println!(
            "worst ratio, accelerometer path: {worst3:.3} from 3 f_t, {worst10:.4} from 10 f_t; \
             whole diagram from 3 f_t: {worst_diagram:.3}"
        );
        assert!(worst3 < 0.3, "{worst3}");
        assert!(worst10 < 1.0 / 25.0, "{worst10}");
        // The gyros' g-sensitivity takes over above ~0.5 Hz; it narrows the margin to about 5
        // (near 5-10 Hz) but leaves the whole design below the level vial everywhere above.
        assert!(worst_diagram < 0.3, "{worst_diagram}");
        // Below the transition both follow the apparent vertical.
        assert!((p.responses(1e-5).1 + 1.0).norm() < 1e-2);
    }

    #[test]
    fn the_transition_is_the_notes_drift_over_control_error() {
        // 0.1 millideg/hr of drift against 0.01 arcsec of control error: K_a = 0.01 1/s.
        let k = 1e-4 * DEG_PER_HR_RAD_S / (0.01 * ARCSEC_RAD);
        assert!((k / TAU - 0.0016).abs() < 0.0001);
        let p = NortronicsBlendParams::default();
        assert!((p.erection_gain_per_s() / k - 0.94).abs() < 0.01);
        // A constant drift leaves no tilt (the integrating loop): δ/d → 0 at DC, and at the
        // transition the drift's share is about d/K_a.
        assert!(p.responses(1e-9).2.norm() < 1e-3);
        let at = p.responses(p.transition_freq_hz).2.norm() * p.erection_gain_per_s();
        assert!((0.5..2.0).contains(&at), "{at}");
    }

    #[test]
    fn gyro_loop_margins_and_the_cost_of_the_bandwidth() {
        let p = NortronicsBlendParams::default();
        // Crossover at the bandwidth, phase margin 71°.
        let wc = TAU * p.servo_bandwidth_hz;
        let s = Complex::new(0.0, wc);
        let q = p.polys();
        let open = |s: Complex<f64>| {
            poly_eval(&q.n_g, s) * p.gyro_loop_gain_per_s()
                / (poly_eval(&q.d_g, s) * poly_eval(&q.plant, s))
        };
        assert!((open(s).norm() - 1.0).abs() < 1e-12);
        let pm = 180.0 + open(s).arg().to_degrees();
        assert!((pm - 71.2).abs() < 0.1, "phase margin {pm}");
        // Peak |δ/θ₀| above the bandwidth (the drive holds the platform to the ground there).
        let (mut peak, mut at) = (0.0, 0.0);
        for k in 0..4000 {
            let f = 0.1 * 10f64.powf(k as f64 / 1000.0);
            let m = p.responses(f).0.norm();
            if m > peak {
                (peak, at) = (m, f);
            }
        }
        assert!(
            (peak - 1.455).abs() < 0.005 && (at - 5.0).abs() < 0.5,
            "{peak} at {at}"
        );
        // The fastest mode: what the step must resolve.
        let fastest = padsim_dynamics::polynomial_roots(&p.characteristic_polynomial())
            .unwrap()
            .iter()
            .fold(0.0f64, |m, r| m.max(r.norm()));
        assert!((fastest - 69.2).abs() < 0.1, "{fastest}");
        let note = NortronicsBlendParams {
            servo_bandwidth_hz: 1350.0,
            ..p.clone()
        };
        note.validate().unwrap();
        let fastest_1350 = padsim_dynamics::polynomial_roots(&note.characteristic_polynomial())
            .unwrap()
            .iter()
            .fold(0.0f64, |m, r| m.max(r.norm()));
        // What each costs on the reference site: the ground's angular and translational
        // motion through δ/θ₀ and δ/(a/g), as the 10-s drift test of an east gyro weighs it
        // (Table I's weighting, full Earth rate on the tilt), per Table I band.
        let angular = weinstock_angular(); // arcsec²/Hz
        let accel = weinstock_accel(); // g²/Hz
        let bands = |d: &NortronicsBlendParams, tau: f64| -> Vec<f64> {
            TABLE_I_BAND_EDGES_HZ
                .windows(2)
                .map(|w| {
                    log_integral(
                        |f| {
                            let (dt, da, _) = d.responses(f);
                            let tilt = dt.norm_sqr() * angular.value(f)
                                + da.norm_sqr() * accel.value(f) / (ARCSEC_RAD * ARCSEC_RAD);
                            tilt * gyro_filter_error_weight(f, tau)
                        },
                        w[0],
                        w[1],
                    )
                    .sqrt()
                        * 1e3 // millideg/hr
                })
                .collect()
        };
        let floor: Vec<f64> = TABLE_I_BAND_EDGES_HZ
            .windows(2)
            .map(|w| {
                log_integral(
                    |f| angular.value(f) * gyro_filter_error_weight(f, 10.0),
                    w[0],
                    w[1],
                )
                .sqrt()
                    * 1e3
            })
            .collect();
        let (ours, theirs) = (bands(&p, 10.0), bands(&note, 10.0));
        let rss = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        println!(
            "10-s drift test (millideg/hr rms) on the reference site, ground motion only; fastest \
             mode {fastest:.1} rad/s (2 Hz) vs {fastest_1350:.3e} rad/s (1350 Hz):"
        );
        println!(
            "{:>8} {:>8} {:>12} {:>12} {:>12}",
            "f_lo", "f_hi", "bare floor", "2 Hz", "1350 Hz"
        );
        for (i, w) in TABLE_I_BAND_EDGES_HZ.windows(2).enumerate() {
            println!(
                "{:>8.0e} {:>8.0e} {:>12.3} {:>12.3} {:>12.3}",
                w[0], w[1], floor[i], ours[i], theirs[i]
            );
        }
        println!(
            "{:>17} {:>12.3} {:>12.3} {:>12.3}",
            "total (rss)",
            rss(&floor),
            rss(&ours),
            rss(&theirs)
        );
        // The 2-Hz loop leaves the 1–100 Hz rows as the bare floor has them (≈ 20 and 8
        // millideg/hr: Table I's 20.8 and 8.1); the 1350-Hz loop removes them.
        assert!(
            ours[6] > 0.8 * floor[6] && ours[7] > 0.9 * floor[7],
            "{ours:?}"
        );
        assert!(
            theirs[6] < 0.01 * floor[6] && theirs[7] < 0.01 * floor[7],
            "{theirs:?}"
        );
        let cost = (rss(&ours).powi(2) - rss(&theirs).powi(2)).sqrt();
        assert!((15.0..30.0).contains(&cost), "{cost}");
        // The 1350-Hz loop's fastest mode needs a step ~1e-5 s (RK4, 1 % pole error).
        assert!(fastest_1350 > 2e4, "{fastest_1350}");
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let err = |p: NortronicsBlendParams| p.validate().unwrap_err().to_string();
        // The transition must lie below the gyro loop's bandwidth.
        let e = err(NortronicsBlendParams {
            transition_freq_hz: 3.0,
            ..Default::default()
        });
        assert!(
            e.contains("transition_freq_hz") && e.contains("servo_bandwidth_hz"),
            "{e}"
        );
        for (name, p) in [
            (
                "transition_freq_hz",
                NortronicsBlendParams {
                    transition_freq_hz: -0.0015,
                    ..Default::default()
                },
            ),
            (
                "servo_bandwidth_hz",
                NortronicsBlendParams {
                    servo_bandwidth_hz: f64::NAN,
                    ..Default::default()
                },
            ),
            (
                "drift_integral_corner_ratio",
                NortronicsBlendParams {
                    drift_integral_corner_ratio: 0.0,
                    ..Default::default()
                },
            ),
            (
                "accel_filter_corner_ratio",
                NortronicsBlendParams {
                    accel_filter_corner_ratio: -4.0,
                    ..Default::default()
                },
            ),
            (
                "inertia_over_damping_s",
                NortronicsBlendParams {
                    inertia_over_damping_s: 0.0,
                    ..Default::default()
                },
            ),
            (
                "lead_stages",
                NortronicsBlendParams {
                    lead_stages: 0,
                    ..Default::default()
                },
            ),
            (
                "lead_stages",
                NortronicsBlendParams {
                    lead_stages: 5,
                    ..Default::default()
                },
            ),
            (
                "lead_ratio",
                NortronicsBlendParams {
                    lead_ratio: 0.5,
                    ..Default::default()
                },
            ),
        ] {
            let e = err(p);
            assert!(e.contains(name) && e.contains(NAME), "{name}: {e}");
        }
        // The sensors' own checks, and a rate loop where the design needs a free float.
        let mut p = NortronicsBlendParams::default();
        p.gyro.time_constant_s = -0.7;
        assert!(err(p).contains("time_constant_s"));
        let mut p = NortronicsBlendParams::default();
        p.accelerometer.vrw_ug_per_sqrt_hz = -1.0;
        assert!(err(p).contains("vrw_ug_per_sqrt_hz"));
        let mut p = NortronicsBlendParams::default();
        p.gyro.loop_mode = GyroLoop::RateLoop;
        assert!(err(p).contains("gyro.loop_mode"));
        // Too little lead: one stage of ratio 2 leaves the gyro loop (phase −270° + 19° at the
        // bandwidth) unstable, and the poles are named.
        let e = err(NortronicsBlendParams {
            lead_stages: 1,
            lead_ratio: 2.0,
            ..Default::default()
        });
        assert!(
            e.contains("servo_bandwidth_hz") && e.contains("gyro loop") && e.contains("i 1/s"),
            "{e}"
        );
        // An erection filter at the transition itself: the blend's slow loop goes unstable.
        let e = err(NortronicsBlendParams {
            accel_filter_corner_ratio: 0.5,
            ..Default::default()
        });
        assert!(
            e.contains("transition_freq_hz") && e.contains("blend") && e.contains("1/s"),
            "{e}"
        );
        // Strict serde through the registry.
        let e = serde_json::from_str::<Design>(
            r#"{"name":"nortronics-blend","params":{"transition_hz":0.001}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("transition_hz"), "{e}");
        let e = serde_json::from_str::<Design>(
            r#"{"name":"nortronics-blend","params":{"gyro":{"tau_s":0.7}}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("tau_s"), "{e}");
        let full = Design::NortronicsBlend(NortronicsBlendParams::default());
        let back: Design = serde_json::from_str(&serde_json::to_string(&full).unwrap()).unwrap();
        assert_eq!(back, full);
        let back: Design = toml::from_str(&toml::to_string(&full).unwrap()).unwrap();
        assert_eq!(back, full);
        let d: Design = toml::from_str(
            "name = \"nortronics-blend\"\n[params]\nservo_bandwidth_hz = 1.0\n[params.gyro]\ngain = 500.0\n",
        )
        .unwrap();
        match &d {
            Design::NortronicsBlend(p) => {
                assert_eq!(p.servo_bandwidth_hz, 1.0);
                assert_eq!(p.gyro.gain, 500.0);
                // A partial table keeps the design's defaults for the keys it leaves out.
                let mut want = control_gyro();
                want.gain = 500.0;
                assert_eq!(p.gyro, want);
                assert_eq!(p.accelerometer, control_accelerometer());
            }
            other => panic!("{other:?}"),
        }
    }
}
