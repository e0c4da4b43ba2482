//! `pendulum-controlled`: the platform of the note's Figure 13 (Section I, text after Figure
//! 12) — a simple damped pendulum, hanging from the platform, as the tilt sensor of each
//! leveling axis, driving the torque motor and drive of Figure 4 with no compensation.
//!
//! The pendulum tells rotation from translation by frequency: far below its natural frequency
//! gravity holds it to the *apparent* vertical (it reads the tilt plus a/g, like the level
//! vial, but with no 10-s lag); far above, inertia keeps it still, so it reads the case's
//! (the platform's) rotation and ignores acceleration; near its natural frequency it is
//! insensitive to rotation and very sensitive to acceleration (gain 1/(2β)). The root locus of
//! Figure 13 (no compensation) is that of
//!
//! ```text
//!   P(s) = s(1 + Ts)(s² + 2βωn s + ωn²) + K(s² + ωn²)
//! ```
//!
//! (`T = I/C`; open-loop poles 0, −1/T and the pendulum's −βωn ± jωn√(1−β²); zeros ±jωn,
//! where the pendulum stops seeing rotation). The pair from 0 and −1/T breaks away near
//! s = −1/(2T), rises, and bends right towards the zeros ±jωn, crossing into the right
//! half-plane at K_max (Routh–Hurwitz, [`PendulumControlledParams::max_stable_gain_per_s`]);
//! the pendulum's own pair hardly moves. The default gain is read off that locus:
//! [`PendulumControlledParams::loop_gain_per_s`].

use padsim_dynamics::Complex;
use padsim_dynamics::blocks::Gain;
use padsim_sensors::{DampedPendulum, DampedPendulumParams};
use serde::{Deserialize, Serialize};

use crate::PlatformError;
use crate::blocks::{LevelingServo, drive_ports};
use crate::stage::{DesignDef, Motion, PlatformBuild, PortRef};

/// The registry name.
pub const NAME: &str = "pendulum-controlled";

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// Parameters of `pendulum-controlled` (Figure 13): a damped pendulum on each leveling axis
/// drives the torque motor and drive of Figure 4, with no compensation network.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PendulumControlledParams {
    /// The damped pendulum of each leveling axis (`sensors::DampedPendulum`). Default 1 Hz,
    /// β = 0.5 — *assumed* (the sensors' default): Figure 13 gives no numbers. At 1 Hz the
    /// pendulum (25 cm long) is fast against the loop, so in the loop's band it reads tilt +
    /// a/g without lag, and its acceleration-sensitive band sits where the reference
    /// spectrum (eq. 71) is already at 1e-9 g²/Hz.
    pub pendulum: DampedPendulumParams,
    /// Loop gain `K = K₁/C` (1/s): torque-motor gain over the drive's damping, with the
    /// pendulum pickoff's unit scale factor. Default 0.175 1/s, chosen from the root locus:
    /// the gain at which the slow closed-loop pair (the one that breaks away from 0 and −1/T)
    /// has damping ratio 0.67, the damping the note calls "adequate" for the MIT loop
    /// (Figure 6: 0.6 cycle/min, β ≈ 0.67, which `mit-level-vial`'s default reproduces). With
    /// the defaults that pair sits at ωn ≈ 0.241 rad/s (2.3 cycle/min, 3.8 × the MIT
    /// loop's: the vial's 10-s lag is gone), and K is 1/36 of the stability limit
    /// K_max = 6.30 1/s; higher gains trade that damping for bandwidth (ζ = 0.24 at K = 1,
    /// 0.05 at K = 4) until the pair crosses the imaginary axis at 1.41 rad/s.
    pub loop_gain_per_s: f64,
    /// Effective moment of inertia over damping of the drive, I/C (s). Default 3 s: the
    /// note's assumption for the drive of Figure 4, which Figure 13 reuses.
    pub inertia_over_damping_s: f64,
}

impl Default for PendulumControlledParams {
    fn default() -> Self {
        PendulumControlledParams {
            pendulum: DampedPendulumParams::default(),
            loop_gain_per_s: 0.175,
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

/// `a + bi` with 4 significant digits, for messages.
fn fmt_pole(s: Complex<f64>) -> String {
    if s.im.abs() < 1e-12 * s.norm().max(1e-300) {
        format!("{:.4}", s.re)
    } else {
        format!("{:.4}{:+.4}i", s.re, s.im)
    }
}

impl PendulumControlledParams {
    /// Pendulum natural frequency ωn (rad/s).
    fn wn(&self) -> f64 {
        TAU * self.pendulum.natural_freq_hz
    }

    /// Coefficients (descending powers of s) of the characteristic polynomial of one axis,
    /// `P(s) = s(1 + Ts)(s² + 2βωn s + ωn²) + K(s² + ωn²)`:
    /// `[T, 1 + 2βωnT, 2βωn + ωn²T + K, ωn², Kωn²]`.
    pub fn characteristic_polynomial(&self) -> [f64; 5] {
        let (t, k, wn, b) = (
            self.inertia_over_damping_s,
            self.loop_gain_per_s,
            self.wn(),
            self.pendulum.damping_ratio,
        );
        [
            t,
            1.0 + 2.0 * b * wn * t,
            2.0 * b * wn + wn * wn * t + k,
            wn * wn,
            k * wn * wn,
        ]
    }

    /// Routh–Hurwitz on [`PendulumControlledParams::characteristic_polynomial`]
    /// `a4 s⁴ + a3 s³ + a2 s² + a1 s + a0`: stable iff every `a_i > 0`, `a3a2 > a4a1` and
    /// `(a3a2 − a4a1)a1 > a3²a0`. For β > 0 that is `K < K_max`
    /// ([`PendulumControlledParams::max_stable_gain_per_s`]); with β = 0 the pendulum's
    /// undamped poles ±jωn stay in the closed loop (they cancel the zeros) and no gain is
    /// stable.
    pub fn loop_is_stable(&self) -> bool {
        let [a4, a3, a2, a1, a0] = self.characteristic_polynomial();
        [a4, a3, a2, a1, a0].iter().all(|&a| a > 0.0)
            && a3 * a2 > a4 * a1
            && (a3 * a2 - a4 * a1) * a1 > a3 * a3 * a0
    }

    /// The largest stable loop gain (1/s), from the Routh condition:
    /// `K_max = (1 + 2βωnT + ωn²T²) / (T(1 + 2βωnT))` (→ ωn/(2β) for ωnT ≫ 1). At `K_max` the
    /// slow pair crosses the imaginary axis at `ω² = ωn²/(1 + 2βωnT)`. Meaningful for β > 0.
    pub fn max_stable_gain_per_s(&self) -> f64 {
        let (t, wn, b) = (
            self.inertia_over_damping_s,
            self.wn(),
            self.pendulum.damping_ratio,
        );
        let q = 1.0 + 2.0 * b * wn * t;
        (q + wn * wn * t * t) / (t * q)
    }

    /// The closed-loop poles of one axis (1/s): the roots of
    /// [`PendulumControlledParams::characteristic_polynomial`] (each axis has the same four).
    ///
    /// # Errors
    /// Non-finite parameters (the root finder's error, as a `loop_gain_per_s` error).
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex<f64>>, PlatformError> {
        padsim_dynamics::polynomial_roots(&self.characteristic_polynomial())
            .map_err(|e| bad("loop_gain_per_s", format!("no closed-loop poles: {e}")))
    }

    /// Check every field (naming the first bad one) and the loop's stability (Routh–Hurwitz,
    /// [`PendulumControlledParams::loop_is_stable`]); an unstable loop is refused with its
    /// right-half-plane poles named.
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.pendulum
            .validate()
            .map_err(|e| PlatformError::Sensor {
                design: NAME,
                error: e,
            })?;
        let k = self.loop_gain_per_s;
        if !(k.is_finite() && k > 0.0) {
            return Err(bad(
                "loop_gain_per_s",
                format!("must be finite and > 0 (1/s), got {k}"),
            ));
        }
        let t = self.inertia_over_damping_s;
        if !(t.is_finite() && t > 0.0) {
            return Err(bad(
                "inertia_over_damping_s",
                format!("must be finite and > 0 (s), got {t}"),
            ));
        }
        if !self.loop_is_stable() {
            let poles = self.closed_loop_poles()?;
            let offending: Vec<String> = poles
                .iter()
                .filter(|s| s.re >= -1e-9 * s.norm())
                .map(|&s| fmt_pole(s))
                .collect();
            let (fn_hz, beta) = (self.pendulum.natural_freq_hz, self.pendulum.damping_ratio);
            let limit = if beta > 0.0 {
                format!(
                    "; with pendulum.natural_freq_hz = {fn_hz} Hz, pendulum.damping_ratio = \
                     {beta} and inertia_over_damping_s = {t} s it must be < {:.6} 1/s",
                    self.max_stable_gain_per_s()
                )
            } else {
                "; with pendulum.damping_ratio = 0 no gain is stable (the pendulum's undamped \
                 poles ±jωn stay in the closed loop)"
                    .to_string()
            };
            return Err(bad(
                "loop_gain_per_s",
                format!(
                    "{k} 1/s makes the loop unstable: closed-loop poles {} 1/s on or right of the \
                     imaginary axis{limit}",
                    offending.join(", ")
                ),
            ));
        }
        Ok(())
    }

    /// The pendulum's response at `s`: `(N/D, ωn²/D)` with `N = s² + ωn²`,
    /// `D = s² + 2βωn s + ωn²` — the case's angle from the pendulum θ per platform tilt δ
    /// and per a/g (eq. 37).
    fn pendulum_response(&self, s: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
        let wn = self.wn();
        let w2 = Complex::new(wn * wn, 0.0);
        let d = s * s + s * (2.0 * self.pendulum.damping_ratio * wn) + w2;
        ((s * s + w2) / d, w2 / d)
    }

    /// The closed-loop responses of one axis at `s = j2πf`: `(δ/θ₀, δ/(a/g))`, with `a` the
    /// acceleration the axis's pendulum reads as tilt (about north: `−a_y`; about east:
    /// `+a_x`). From `φ = K·θ/(s(1 + Ts))`, `θ = (N·δ + ωn²·a/g)/D`, `δ = θ₀ − φ`:
    /// `δ/θ₀ = s(1 + Ts)D/P`, `δ/(a/g) = −Kωn²/P`.
    pub fn responses(&self, f_hz: f64) -> (Complex<f64>, Complex<f64>) {
        let s = Complex::new(0.0, TAU * f_hz);
        let one = Complex::new(1.0, 0.0);
        let (n, a) = self.pendulum_response(s);
        let drive = s * (one + s * self.inertia_over_damping_s);
        let k = self.loop_gain_per_s;
        let den = drive + n * k;
        (drive / den, -(a * k) / den)
    }
}

/// `pendulum-controlled` (Figure 13), both leveling axes, on a base of motion `base`.
///
/// Per axis `a ∈ {x (tilt about north), y (tilt about east)}`:
///
/// ```text
///  base θa ──►(+) δa = θa − φa ──► pendulum_a (hangs from the platform: case tilt δa, its
///              ▲ −                  rate δ̇a, acceleration a_a = −a_y resp. +a_x):
///              │                    θ̈ + 2βωn θ̇ + ωn² θ = δ̈a + ωn² δa + ωn² a_a/g
///              │                                         │ pendulum_angle = −θ
///              │                                 pickoff_a: θ = −pendulum_angle
///              └──── φa ◄── servo_a: (I/C) φ̈ + φ̇ = K·θ ◄─┘
/// ```
///
/// Blocks: `drive` ([`LevelingDrive`]), `pendulum_x`, `pendulum_y` (`sensors::DampedPendulum`,
/// added with [`PlatformBuild::add_sensor`]; it has no noise terms), `pickoff_x`,
/// `pickoff_y` (gain −1), `servo_x`, `servo_y` ([`LevelingServo`], no network). The azimuth
/// follows the base. Loop: [`PendulumControlledParams::characteristic_polynomial`];
/// responses: [`PendulumControlledParams::responses`].
pub fn build_stage(
    p: &PendulumControlledParams,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    let drive = pb.leveling_drive("drive", base);
    for (axis, tilt, tilt_rate, acc, angle_in, rate_in) in [
        (
            "x",
            drive_ports::TILT_X,
            drive_ports::TILT_RATE_X,
            drive_ports::VIAL_ACCEL_X,
            drive_ports::DRIVE_ANGLE_X,
            drive_ports::DRIVE_RATE_X,
        ),
        (
            "y",
            drive_ports::TILT_Y,
            drive_ports::TILT_RATE_Y,
            drive_ports::VIAL_ACCEL_Y,
            drive_ports::DRIVE_ANGLE_Y,
            drive_ports::DRIVE_RATE_Y,
        ),
    ] {
        let pendulum =
            DampedPendulum::new(p.pendulum.clone()).map_err(|e| PlatformError::Sensor {
                design: NAME,
                error: e,
            })?;
        let pend = pb.add_sensor(&format!("pendulum_{axis}"), pendulum);
        let b = &mut pb.builder;
        let pickoff = b.add(
            format!("pickoff_{axis}"),
            Gain::new(-1.0).expect("a finite gain"),
        );
        let servo = b.add(
            format!("servo_{axis}"),
            LevelingServo::new(p.loop_gain_per_s, p.inertia_over_damping_s, None),
        );
        b.connect(drive, tilt, pend, "tilt");
        b.connect(drive, tilt_rate, pend, "tilt_rate");
        b.connect(drive, acc, pend, "accel");
        b.connect(pend, "pendulum_angle", pickoff, "u");
        b.connect(pickoff, "y", servo, "indicated_tilt");
        b.connect(servo, "angle", drive, angle_in);
        b.connect(servo, "rate", drive, rate_in);
    }
    let at = |port| PortRef { block: drive, port };
    let motion = Motion {
        attitude: at(drive_ports::ATTITUDE),
        rate: at(drive_ports::RATE),
        accel: at(drive_ports::ACCEL),
    };
    Ok(pb.stage("pendulum", motion))
}

impl DesignDef for PendulumControlledParams {
    fn validate(&self) -> Result<(), PlatformError> {
        PendulumControlledParams::validate(self)
    }
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        build_stage(self, pb, base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Design;
    use crate::frame::{NOTE_SITE_LATITUDE_DEG, STANDARD_GRAVITY_M_S2};
    use crate::stage::{
        ATTITUDE_OUTPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT, GroundEntry,
    };
    use padsim_dynamics::{LinearModel, frequency_response, linearize, poles};

    /// The diagram built without [`PendulumControlledParams::validate`] (unstable gains too),
    /// linearised.
    fn linear_model(p: &PendulumControlledParams) -> (LinearModel, padsim_dynamics::Diagram) {
        let mut pb = PlatformBuild::on_ground(
            NAME,
            GroundEntry::Exported,
            NOTE_SITE_LATITUDE_DEG.to_radians(),
        );
        let base = pb.top;
        pb.top = build_stage(p, &mut pb, base).unwrap();
        pb.export_top();
        let pd = pb.build().unwrap();
        let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        (lm, pd.diagram)
    }

    fn offset(names: &[&str], size: impl Fn(&str) -> Option<usize>, name: &str) -> usize {
        names
            .iter()
            .take_while(|n| **n != name)
            .map(|n| size(n).unwrap())
            .sum()
    }

    /// Durand–Kerner iteration on a monic-normalised polynomial: an independent root finder
    /// (no eigenvalues) for the locus table.
    fn durand_kerner(p: &[f64]) -> Vec<Complex<f64>> {
        let n = p.len() - 1;
        let a: Vec<f64> = p.iter().map(|c| c / p[0]).collect();
        let eval = |z: Complex<f64>| a.iter().fold(Complex::new(0.0, 0.0), |acc, &c| acc * z + c);
        let scale = a[1..]
            .iter()
            .enumerate()
            .map(|(k, c)| c.abs().powf(1.0 / (k + 1) as f64))
            .fold(0.0f64, f64::max);
        let mut z: Vec<Complex<f64>> = (0..n)
            .map(|k| Complex::from_polar(scale, 0.4 + TAU * k as f64 / n as f64))
            .collect();
        for _ in 0..2000 {
            for i in 0..n {
                let mut den = Complex::new(1.0, 0.0);
                for j in 0..n {
                    if j != i {
                        den *= z[i] - z[j];
                    }
                }
                let step = eval(z[i]) / den;
                z[i] -= step;
            }
        }
        z
    }

    /// `ours` and `reference` are the same multiset, to `tol` relative.
    fn same_roots(ours: &[Complex<f64>], reference: &[Complex<f64>], tol: f64) -> bool {
        ours.len() == reference.len()
            && reference.iter().all(|r| {
                let c = ours
                    .iter()
                    .filter(|z| (*z - r).norm() <= tol * r.norm().max(1e-3));
                c.count()
                    == reference
                        .iter()
                        .filter(|z| (*z - r).norm() <= tol * r.norm().max(1e-3))
                        .count()
            })
    }

    /// The complex pair of the slow loop (the poles nearest the origin with Im > 0).
    fn slow_pair(poles: &[Complex<f64>]) -> Option<Complex<f64>> {
        let wn = TAU * DampedPendulumParams::default().natural_freq_hz;
        poles
            .iter()
            .filter(|s| s.im > 1e-9 && s.norm() < 0.9 * wn)
            .copied()
            .min_by(|a, b| a.norm().total_cmp(&b.norm()))
    }

    #[test]
    fn root_locus_table_matches_the_characteristic_polynomial() {
        // Figure 13 (bottom): the closed-loop poles against the loop gain, no compensation.
        // Each row: the poles of the linearised diagram (both axes) against the roots of the
        // characteristic polynomial by Durand–Kerner (no eigenvalues), and P(s) ≈ 0 at each.
        let base = PendulumControlledParams::default();
        let k_max = base.max_stable_gain_per_s();
        let mut gains: Vec<f64> = (0..=16)
            .map(|i| 1e-3 * 10f64.powf(i as f64 / 4.0))
            .collect();
        gains.extend([
            base.loop_gain_per_s,
            1.0 / (4.0 * base.inertia_over_damping_s),
            k_max,
        ]);
        gains.push(1.5 * k_max);
        gains.sort_by(f64::total_cmp);
        println!(
            "pendulum-controlled root locus (pendulum {} Hz, β = {}, I/C = {} s; K_max = {k_max:.4} 1/s)",
            base.pendulum.natural_freq_hz, base.pendulum.damping_ratio, base.inertia_over_damping_s
        );
        println!(
            "{:>8}  {:>34}  {:>34}  {:>6}  {:>7}  stable",
            "K (1/s)", "slow poles (1/s)", "pendulum poles (1/s)", "ζ slow", "ωn slow"
        );
        for &k in &gains {
            let p = PendulumControlledParams {
                loop_gain_per_s: k,
                ..base.clone()
            };
            let poly = p.characteristic_polynomial();
            let reference = durand_kerner(&poly);
            let mut ours = p.closed_loop_poles().unwrap();
            assert!(
                same_roots(&ours, &reference, 1e-7),
                "K {k}: {ours:?} vs {reference:?}"
            );
            // The diagram: each axis contributes the same four poles.
            let (lm, _) = linear_model(&p);
            let dp = poles(&lm).unwrap();
            let twice: Vec<Complex<f64>> = reference.iter().flat_map(|&r| [r, r]).collect();
            assert!(
                same_roots(&dp, &twice, 1e-7),
                "K {k}: diagram {dp:?} vs {reference:?}"
            );
            for s in &dp {
                let v = poly
                    .iter()
                    .fold(Complex::new(0.0, 0.0), |acc, &c| acc * *s + c);
                let scale = poly
                    .iter()
                    .enumerate()
                    .map(|(i, c)| c.abs() * s.norm().powi(4 - i as i32))
                    .sum::<f64>();
                assert!(v.norm() < 1e-9 * scale, "K {k}: pole {s} residual {v}");
            }
            ours.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
            let (slow, pend) = ours.split_at(2);
            let fmt2 = |v: &[Complex<f64>]| {
                v.iter()
                    .map(|&s| fmt_pole(s))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let (zeta, wn) = slow_pair(&ours)
                .map(|s| (-s.re / s.norm(), s.norm()))
                .unwrap_or((1.0, slow[0].norm().max(slow[1].norm())));
            let at_limit = (k - k_max).abs() <= 1e-6 * k_max;
            println!(
                "{k:>8.4}  {:>34}  {:>34}  {zeta:>6.3}  {wn:>7.4}  {}",
                fmt2(slow),
                fmt2(pend),
                match (at_limit, p.loop_is_stable()) {
                    (true, _) => "limit",
                    (false, true) => "yes",
                    (false, false) => "no",
                }
            );
            // Routh agrees with the roots.
            let max_re = ours.iter().fold(f64::NEG_INFINITY, |m, s| m.max(s.re));
            if !at_limit {
                assert_eq!(p.loop_is_stable(), max_re < 0.0, "K {k}: max Re {max_re}");
            } else {
                // At K_max the slow pair sits on the axis at ω² = ωn²/(1 + 2βωnT).
                let wn_p = TAU * p.pendulum.natural_freq_hz;
                let q = 1.0 + 2.0 * p.pendulum.damping_ratio * wn_p * p.inertia_over_damping_s;
                let s = slow_pair(&ours).unwrap();
                assert!(s.re.abs() < 1e-6, "{s}");
                assert!((s.im - wn_p / q.sqrt()).abs() < 1e-6, "{s}");
            }
        }
    }

    #[test]
    fn default_gain_is_the_locus_point_of_the_mit_damping() {
        let p = PendulumControlledParams::default();
        let s = slow_pair(&p.closed_loop_poles().unwrap()).unwrap();
        let (zeta, wn) = (-s.re / s.norm(), s.norm());
        assert!((zeta - 0.67).abs() < 0.002, "ζ {zeta}");
        assert!((wn - 0.2415).abs() < 0.001, "ωn {wn}");
        // The MIT default's damping (NOTES.md: β ≈ 0.67 at K = 0.04135 1/s), for comparison.
        assert!((p.max_stable_gain_per_s() - 6.30).abs() < 0.005);
        assert!(p.loop_gain_per_s < p.max_stable_gain_per_s() / 30.0);
    }

    #[test]
    fn diagram_responses_are_the_closed_forms_on_both_axes() {
        let p = PendulumControlledParams::default();
        let (lm, d) = linear_model(&p);
        let col = |n| offset(&d.input_names(), |x| d.input_size(x), n);
        let (acc, att, rate) = (
            col(GROUND_ACCEL_INPUT),
            col(GROUND_ATTITUDE_INPUT),
            col(GROUND_RATE_INPUT),
        );
        let row = offset(&d.output_names(), |x| d.output_size(x), ATTITUDE_OUTPUT);
        let g = STANDARD_GRAVITY_M_S2;
        for &f in &[1e-4, 1e-3, 0.01, 0.038, 0.1, 0.5, 1.0, 2.0, 10.0] {
            let s = Complex::new(0.0, TAU * f);
            let (dt, da) = p.responses(f);
            for axis in 0..2 {
                // The ground's tilt enters with its rate: T = H_attitude + s·H_rate.
                let h = frequency_response(&lm, att + axis, row + axis, f).unwrap()
                    + s * frequency_response(&lm, rate + axis, row + axis, f).unwrap();
                assert!(
                    (h - dt).norm() < 1e-9 * dt.norm().max(1e-6),
                    "f {f}: {h} vs {dt}"
                );
            }
            // δx per a_y/g is −δ/(a/g) (the pendulum reads −a_y), δy per a_x/g is +δ/(a/g).
            let hx = frequency_response(&lm, acc + 1, row, f).unwrap() * g;
            let hy = frequency_response(&lm, acc, row + 1, f).unwrap() * g;
            assert!((hx + da).norm() < 1e-9 * da.norm(), "f {f}: {hx} vs −{da}");
            assert!((hy - da).norm() < 1e-9 * da.norm(), "f {f}: {hy} vs {da}");
            // Azimuth follows the ground.
            let hz = frequency_response(&lm, att + 2, row + 2, f).unwrap();
            assert!((hz - 1.0).norm() < 1e-12);
        }
        // The note's physics: at low frequency the platform holds the apparent vertical
        // (δ/θ₀ ≈ s/K, δ/(a/g) → −1); above the loop it follows the ground (δ/θ₀ → 1) and the
        // acceleration is rejected.
        let (dt, da) = p.responses(1e-5);
        assert!((dt.norm() - TAU * 1e-5 / p.loop_gain_per_s).abs() < 1e-3 * dt.norm());
        assert!((da + 1.0).norm() < 1e-3);
        let (dt, da) = p.responses(30.0);
        assert!((dt.norm() - 1.0).abs() < 1e-3 && da.norm() < 1e-6);
    }

    #[test]
    fn bad_parameters_name_the_key_and_unstable_gains_their_poles() {
        let mut p = PendulumControlledParams {
            loop_gain_per_s: 8.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("loop_gain_per_s") && e.contains("unstable") && e.contains("6.2999"),
            "{e}"
        );
        // The offending pair: 0.0415 ± 1.5769i at K = 8 (the locus table).
        assert!(
            e.contains("0.0415+1.5769i") && e.contains("0.0415-1.5769i"),
            "{e}"
        );
        p.loop_gain_per_s = -1.0;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("loop_gain_per_s")
        );
        p.loop_gain_per_s = f64::NAN;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("loop_gain_per_s")
        );
        let p = PendulumControlledParams {
            inertia_over_damping_s: 0.0,
            ..Default::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("inertia_over_damping_s")
        );
        let mut p = PendulumControlledParams::default();
        p.pendulum.natural_freq_hz = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("natural_freq_hz") && e.contains(NAME), "{e}");
        p.pendulum.natural_freq_hz = 1.0;
        p.pendulum.damping_ratio = -0.1;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("damping_ratio")
        );
        // An undamped pendulum: its poles ±jωn stay in the closed loop at every gain.
        p.pendulum.damping_ratio = 0.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("damping_ratio = 0") && e.contains("6.2832i"),
            "{e}"
        );
        // Through the registry: strict serde, the dotted path.
        let e = serde_json::from_str::<Design>(
            r#"{"name":"pendulum-controlled","params":{"pendulum":{"frequency_hz":1}}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("frequency_hz"), "{e}");
        let d: Design = toml::from_str(
            "name = \"pendulum-controlled\"\n[params]\nloop_gain_per_s = 0.5\n[params.pendulum]\nnatural_freq_hz = 2.0\n",
        )
        .unwrap();
        match &d {
            Design::PendulumControlled(p) => {
                assert_eq!(p.loop_gain_per_s, 0.5);
                assert_eq!(p.pendulum.natural_freq_hz, 2.0);
                assert_eq!(p.pendulum.damping_ratio, 0.5);
            }
            other => panic!("{other:?}"),
        }
        assert!(d.validate().is_ok());
    }
}
