//! `mit-level-vial`: the MIT Instrumentation Laboratory's servo-leveled platform (Section I,
//! Figures 4–6, eqs. 1–3): a level vial on each leveling axis drives a torque motor through an
//! optional network; one stage on the ground.

use padsim_sensors::{LevelVial, LevelVialParams};
use serde::{Deserialize, Serialize};

use crate::PlatformError;
use crate::blocks::{LevelingServo, drive_ports};
use crate::stage::{DesignDef, Motion, PlatformBuild, PortRef};

/// The registry name.
pub const NAME: &str = "mit-level-vial";

/// A lead-lag network `G(s) = (1 + τ_lead s)/(1 + τ_lag s)` (the note's optional G(s) of
/// Figure 5, unused in the built system).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeadLagParams {
    /// Lead time constant (s), ≥ 0.
    pub lead_time_constant_s: f64,
    /// Lag time constant (s), > 0.
    pub lag_time_constant_s: f64,
}

/// Parameters of `mit-level-vial`, the MIT Instrumentation Laboratory's servo-leveled platform
/// (Section I, Figures 4–6, eqs. 1–3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MitLevelVialParams {
    /// The level vial on each leveling axis (default: τ₁ = 10 s, no noise, no quantisation).
    pub vial: LevelVialParams,
    /// Loop gain `K = K₁/C` (1/s): torque-motor gain over the drive's damping, with the vial's
    /// unit scale factor. Default 0.041 35 1/s: with τ₁ = 10 s and I/C = 3 s the loop
    /// `s(1+τ₁s)(1+(I/C)s) + K = 0` then has its complex pair at ωn ≈ 0.0628 rad/s (0.6
    /// cycle/min, the note's "actual natural frequency … for adequate damping") with β ≈ 0.67.
    /// Stable for `K < (τ₁ + I/C)/(τ₁·I/C)` (Routh–Hurwitz; 0.433 1/s with the defaults).
    pub loop_gain_per_s: f64,
    /// Effective moment of inertia over damping, I/C (s). Default 3 s (the note's assumption).
    pub inertia_over_damping_s: f64,
    /// Optional network G(s); default none (the built system does not use one).
    pub network: Option<LeadLagParams>,
}

impl Default for MitLevelVialParams {
    fn default() -> Self {
        MitLevelVialParams {
            vial: LevelVialParams::default(),
            loop_gain_per_s: 0.04135,
            inertia_over_damping_s: 3.0,
            network: None,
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

impl MitLevelVialParams {
    /// Check every field (naming the first bad one), and the loop's stability (Routh–Hurwitz):
    /// without a network on `τ₁T s³ + (τ₁+T) s² + s + K`, with one on the quartic
    /// `s(1+τ₁s)(1+Ts)(1+τ_lag s) + K(1+τ_lead s)` ([`MitLevelVialParams::network_loop_is_stable`]).
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.vial.validate().map_err(|e| PlatformError::Sensor {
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
        match &self.network {
            None => {
                let t1 = self.vial.time_constant_s;
                let k_max = (t1 + t) / (t1 * t);
                if k >= k_max {
                    return Err(bad(
                        "loop_gain_per_s",
                        format!(
                            "{k} 1/s makes the loop unstable: with vial.time_constant_s = {t1} s and \
                             inertia_over_damping_s = {t} s it must be < {k_max:.6} 1/s"
                        ),
                    ));
                }
            }
            Some(n) => {
                if !(n.lead_time_constant_s.is_finite() && n.lead_time_constant_s >= 0.0) {
                    return Err(bad(
                        "network.lead_time_constant_s",
                        format!(
                            "must be finite and >= 0 (s), got {}",
                            n.lead_time_constant_s
                        ),
                    ));
                }
                if !(n.lag_time_constant_s.is_finite() && n.lag_time_constant_s > 0.0) {
                    return Err(bad(
                        "network.lag_time_constant_s",
                        format!("must be finite and > 0 (s), got {}", n.lag_time_constant_s),
                    ));
                }
                if !self.network_loop_is_stable(n) {
                    return Err(bad(
                        "loop_gain_per_s",
                        format!(
                            "{k} 1/s makes the loop unstable with network (lead {} s, lag {} s), \
                             vial.time_constant_s = {} s and inertia_over_damping_s = {t} s",
                            n.lead_time_constant_s,
                            n.lag_time_constant_s,
                            self.vial.time_constant_s
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Routh–Hurwitz on the loop with the network,
    /// `a4 s⁴ + a3 s³ + a2 s² + a1 s + a0 = s(1+τ₁s)(1+Ts)(1+τ_lag s) + K(1+τ_lead s)`:
    /// `a4 = τ₁Tτ_lag`, `a3 = τ₁T + τ₁τ_lag + Tτ_lag`, `a2 = τ₁ + T + τ_lag`, `a1 = 1 + Kτ_lead`,
    /// `a0 = K`; stable iff every `a_i > 0`, `a3a2 > a4a1` and `a3a2a1 > a4a1² + a3²a0`.
    pub fn network_loop_is_stable(&self, n: &LeadLagParams) -> bool {
        let (t1, t, k) = (
            self.vial.time_constant_s,
            self.inertia_over_damping_s,
            self.loop_gain_per_s,
        );
        let (lead, lag) = (n.lead_time_constant_s, n.lag_time_constant_s);
        let a4 = t1 * t * lag;
        let a3 = t1 * t + t1 * lag + t * lag;
        let a2 = t1 + t + lag;
        let a1 = 1.0 + k * lead;
        let a0 = k;
        [a4, a3, a2, a1, a0].iter().all(|&a| a > 0.0)
            && a3 * a2 > a4 * a1
            && a3 * a2 * a1 > a4 * a1 * a1 + a3 * a3 * a0
    }

    /// The closed-loop error response `δ/θ₀(s)` of one axis at `s = j2πf`, from the loop of
    /// Figure 5: `s(1+τ₁s)(1+Ts) / (s(1+τ₁s)(1+Ts) + K·G(s))` (the exact form behind eqs. 1–3:
    /// eq. 3 is its second-order approximation with the real root ωa → ∞). Returns
    /// `(re, im)`.
    pub fn delta_over_theta(&self, f_hz: f64) -> (f64, f64) {
        use nalgebra::Complex;
        let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        let one = Complex::new(1.0, 0.0);
        let open =
            s * (one + s * self.vial.time_constant_s) * (one + s * self.inertia_over_damping_s);
        let g = match &self.network {
            None => one,
            Some(n) => (one + s * n.lead_time_constant_s) / (one + s * n.lag_time_constant_s),
        };
        let h = open / (open + g * self.loop_gain_per_s);
        (h.re, h.im)
    }
}

/// `mit-level-vial` (Figures 4–6, eqs. 1–3), both leveling axes, on a base of motion `base`.
///
/// Per axis `a ∈ {x (tilt about north), y (tilt about east)}`:
///
/// ```text
///  base θa ──►(+) δa = θa − φa ──► vial_a: τ₁ v̇ = δa + a_a/g − v
///              ▲ −                                   │ v
///              └──── φa ◄── servo_a: (I/C) φ̈ + φ̇ = K·G(s)·v
/// ```
///
/// with `a_x = −a_y(base)` and `a_y = +a_x(base)` the accelerations a vial along the east
/// (resp. north) axis cannot tell from tilt (see [`crate::frame`]). The azimuth follows the
/// base. Blocks: `drive` ([`LevelingDrive`]), `vial_x`, `vial_y` (`sensors::LevelVial`, with
/// their noise terms as disturbances `vial_x/noise`, …), `servo_x`, `servo_y`
/// ([`LevelingServo`]: torque motor, network and drive). Loop: `s(1+τ₁s)(1+(I/C)s) + K·G(s) = 0`;
/// `δ/θ₀ = s(1+τ₁s)(1+(I/C)s)/(s(1+τ₁s)(1+(I/C)s) + K·G)` ([`MitLevelVialParams::delta_over_theta`]).
pub fn build_stage(
    p: &MitLevelVialParams,
    pb: &mut PlatformBuild,
    base: Motion,
) -> Result<Motion, PlatformError> {
    let drive = pb.leveling_drive("drive", base);
    let lead_lag = p
        .network
        .as_ref()
        .map(|n| (n.lead_time_constant_s, n.lag_time_constant_s));
    for (axis, tilt, acc, angle_in, rate_in) in [
        (
            "x",
            drive_ports::TILT_X,
            drive_ports::VIAL_ACCEL_X,
            drive_ports::DRIVE_ANGLE_X,
            drive_ports::DRIVE_RATE_X,
        ),
        (
            "y",
            drive_ports::TILT_Y,
            drive_ports::VIAL_ACCEL_Y,
            drive_ports::DRIVE_ANGLE_Y,
            drive_ports::DRIVE_RATE_Y,
        ),
    ] {
        let vial = LevelVial::new(p.vial.clone()).map_err(|e| PlatformError::Sensor {
            design: NAME,
            error: e,
        })?;
        let v = pb.add_sensor(&format!("vial_{axis}"), vial);
        let b = &mut pb.builder;
        let d = b.add(
            format!("servo_{axis}"),
            LevelingServo::new(p.loop_gain_per_s, p.inertia_over_damping_s, lead_lag),
        );
        b.connect(drive, tilt, v, "tilt");
        b.connect(drive, acc, v, "accel");
        b.connect(v, "indicated_tilt", d, "indicated_tilt");
        b.connect(d, "angle", drive, angle_in);
        b.connect(d, "rate", drive, rate_in);
    }
    let at = |port| PortRef { block: drive, port };
    let motion = Motion {
        attitude: at(drive_ports::ATTITUDE),
        rate: at(drive_ports::RATE),
        accel: at(drive_ports::ACCEL),
    };
    Ok(pb.stage("mit", motion))
}

impl DesignDef for MitLevelVialParams {
    fn validate(&self) -> Result<(), PlatformError> {
        MitLevelVialParams::validate(self)
    }
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        build_stage(self, pb, base)
    }
    fn is_linear(&self) -> bool {
        self.vial.resolution_arcsec == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{NOTE_SITE_LATITUDE_DEG, STANDARD_GRAVITY_M_S2};
    use crate::stage::{ATTITUDE_OUTPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT, GroundEntry};
    use crate::{Design, GROUND_ACCEL_INPUT};
    use padsim_dynamics::{frequency_response, linearize, poles};

    fn mit_level_vial(
        p: &MitLevelVialParams,
        entry: GroundEntry,
    ) -> Result<PlatformBuild, PlatformError> {
        Design::MitLevelVial(p.clone()).build(entry, NOTE_SITE_LATITUDE_DEG.to_radians())
    }

    /// The design built without [`MitLevelVialParams::validate`] (the sensors still check theirs).
    fn mit_level_vial_unchecked(
        p: &MitLevelVialParams,
        entry: GroundEntry,
    ) -> Result<PlatformBuild, PlatformError> {
        let mut pb = PlatformBuild::on_ground(NAME, entry, NOTE_SITE_LATITUDE_DEG.to_radians());
        let base = pb.top;
        pb.top = build_stage(p, &mut pb, base)?;
        pb.export_top();
        Ok(pb)
    }

    fn cpm(f_hz: f64) -> f64 {
        f_hz * 60.0
    }

    fn mag(p: &MitLevelVialParams, f: f64) -> f64 {
        let (re, im) = p.delta_over_theta(f);
        re.hypot(im)
    }

    /// Peak and unity crossing of |δ/θ₀| by golden-section / bisection on the closed form.
    fn peak_and_crossing(p: &MitLevelVialParams) -> (f64, f64, f64) {
        let (mut a, mut b) = (0.3 / 60.0, 2.0 / 60.0);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if mag(p, c) > mag(p, d) { b = d } else { a = c }
        }
        let f_peak = 0.5 * (a + b);
        let (mut lo, mut hi) = (0.05 / 60.0, f_peak);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if mag(p, m) < 1.0 { lo = m } else { hi = m }
        }
        (f_peak, mag(p, f_peak), 0.5 * (lo + hi))
    }

    #[test]
    fn default_loop_matches_notes_figures() {
        // NOTES.md: K = 0.04135 1/s → ωn ≈ 0.0628 rad/s, β ≈ 0.67, peak 1.373 at 0.71 cycle/min,
        // |δ/θ₀| = 1 at 0.381 cycle/min.
        let p = MitLevelVialParams::default();
        let (f_peak, peak, f_one) = peak_and_crossing(&p);
        assert!((peak - 1.373).abs() < 0.0015, "peak {peak}");
        assert!(
            (cpm(f_peak) - 0.71).abs() < 0.006,
            "peak at {} cycle/min",
            cpm(f_peak)
        );
        assert!(
            (cpm(f_one) - 0.381).abs() < 0.0015,
            "crossing at {} cycle/min",
            cpm(f_one)
        );
    }

    #[test]
    fn diagram_is_the_cubic_loop_on_both_axes() {
        let p = MitLevelVialParams::default();
        let pb = mit_level_vial(&p, GroundEntry::Exported).unwrap();
        let pd = pb.build().unwrap();
        let d = &pd.diagram;
        let lm = linearize(d, &pd.operating_point()).unwrap();
        // Poles: per axis the roots of τ₁T s³ + (τ₁+T) s² + s + K (each twice).
        let mut pl = poles(&lm).unwrap();
        pl.sort_by(|a, b| {
            a.re.partial_cmp(&b.re)
                .unwrap()
                .then(a.im.partial_cmp(&b.im).unwrap())
        });
        assert_eq!(pl.len(), 6, "{pl:?}"); // 2 axes × (vial + 2 drive states)
        let (t1, t, k) = (10.0, 3.0, 0.04135);
        for s in &pl {
            let v = *s * *s * *s * (t1 * t) + *s * *s * (t1 + t) + *s + k;
            assert!(v.norm() < 1e-9, "pole {s} residual {v}");
        }
        let complex: Vec<_> = pl.iter().filter(|s| s.im > 1e-9).collect();
        assert_eq!(complex.len(), 2);
        let wn = complex[0].norm();
        let beta = -complex[0].re / wn;
        assert!((wn - 0.0628).abs() < 0.0006, "ωn {wn}");
        assert!((beta - 0.67).abs() < 0.01, "β {beta}");
        // δx/θ₀x of the linearised diagram equals the closed form; the attitude rows/columns:
        let names = d.input_names();
        let att_col = names
            .iter()
            .take_while(|n| **n != GROUND_ATTITUDE_INPUT)
            .map(|n| d.input_size(n).unwrap())
            .sum::<usize>();
        let rate_col = names
            .iter()
            .take_while(|n| **n != GROUND_RATE_INPUT)
            .map(|n| d.input_size(n).unwrap())
            .sum::<usize>();
        let out_row = d
            .output_names()
            .iter()
            .take_while(|n| **n != ATTITUDE_OUTPUT)
            .map(|n| d.output_size(n).unwrap())
            .sum::<usize>();
        for &f in &[1e-4, 1e-3, 0.01, 0.0118, 0.03, 0.1, 1.0] {
            for axis in 0..2 {
                let h_att = frequency_response(&lm, att_col + axis, out_row + axis, f).unwrap();
                let h_rate = frequency_response(&lm, rate_col + axis, out_row + axis, f).unwrap();
                // the rate input enters only the rate outputs
                assert!(h_rate.norm() < 1e-12);
                let (re, im) = p.delta_over_theta(f);
                assert!(
                    (h_att.re - re).abs() < 1e-9 && (h_att.im - im).abs() < 1e-9,
                    "f {f}: {h_att} vs {re}+{im}i"
                );
            }
            // Azimuth follows the ground exactly.
            let h = frequency_response(&lm, att_col + 2, out_row + 2, f).unwrap();
            assert!((h.re - 1.0).abs() < 1e-12 && h.im.abs() < 1e-12);
        }
    }

    #[test]
    fn acceleration_enters_as_apparent_tilt() {
        // δx responds to a_y exactly as to θ₀x = −a_y/g through the loop: δ = −φ, φ/(a_app) = K/(loop).
        let p = MitLevelVialParams::default();
        let pb = mit_level_vial(&p, GroundEntry::Exported).unwrap();
        let pd = pb.build().unwrap();
        let d = &pd.diagram;
        let lm = linearize(d, &pd.operating_point()).unwrap();
        let acc_col = 0; // ground_accel is the first exported input
        assert_eq!(d.input_names()[0], GROUND_ACCEL_INPUT);
        let out_row = d
            .output_names()
            .iter()
            .take_while(|n| **n != ATTITUDE_OUTPUT)
            .map(|n| d.output_size(n).unwrap())
            .sum::<usize>();
        for &f in &[1e-3, 0.01, 0.1] {
            let (re, im) = p.delta_over_theta(f);
            let phi_over_theta = nalgebra::Complex::new(1.0 - re, -im);
            // a_y = g → apparent tilt about north −1 rad → δx = +φ/θ (sign: δ = −φ, φ = −(φ/θ))
            let hx =
                frequency_response(&lm, acc_col + 1, out_row, f).unwrap() * STANDARD_GRAVITY_M_S2;
            assert!(
                (hx - phi_over_theta).norm() < 1e-9,
                "{hx} vs {phi_over_theta}"
            );
            let hy =
                frequency_response(&lm, acc_col, out_row + 1, f).unwrap() * STANDARD_GRAVITY_M_S2;
            assert!(
                (hy + phi_over_theta).norm() < 1e-9,
                "{hy} vs −{phi_over_theta}"
            );
        }
    }

    #[test]
    fn network_stability_check_agrees_with_the_poles_of_the_diagram() {
        // Independent reference: the eigenvalues of the linearised diagram with the network.
        let mut checked = (0, 0);
        for &k in &[0.01, 0.04135, 0.1, 0.2, 0.4, 0.8] {
            for &(lead, lag) in &[(0.0, 1.0), (20.0, 2.0), (5.0, 30.0), (1.0, 100.0)] {
                let p = MitLevelVialParams {
                    loop_gain_per_s: k,
                    network: Some(LeadLagParams {
                        lead_time_constant_s: lead,
                        lag_time_constant_s: lag,
                    }),
                    ..Default::default()
                };
                let n = p.network.clone().unwrap();
                let routh = p.network_loop_is_stable(&n);
                // Built without the stability check, to see the unstable loops too.
                let pd = mit_level_vial_unchecked(&p, GroundEntry::Exported)
                    .unwrap()
                    .build()
                    .unwrap();
                let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
                let max_re = poles(&lm)
                    .unwrap()
                    .iter()
                    .fold(f64::NEG_INFINITY, |m, s| m.max(s.re));
                assert_eq!(
                    routh,
                    max_re < 0.0,
                    "K {k}, lead {lead}, lag {lag}: max Re {max_re}"
                );
                assert_eq!(p.validate().is_ok(), routh);
                if routh {
                    checked.0 += 1
                } else {
                    checked.1 += 1
                }
            }
        }
        assert!(checked.0 > 0 && checked.1 > 0, "{checked:?}");
    }

    #[test]
    fn bad_parameters_name_the_key() {
        let mut p = MitLevelVialParams {
            loop_gain_per_s: 0.5,
            ..Default::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("loop_gain_per_s") && e.contains("unstable"),
            "{e}"
        );
        p.loop_gain_per_s = f64::NAN;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("loop_gain_per_s")
        );
        let p = MitLevelVialParams {
            inertia_over_damping_s: 0.0,
            ..Default::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("inertia_over_damping_s")
        );
        let mut p = MitLevelVialParams::default();
        p.vial.time_constant_s = -1.0;
        assert!(
            Design::MitLevelVial(p)
                .build(GroundEntry::Stream, NOTE_SITE_LATITUDE_DEG.to_radians())
                .unwrap_err()
                .to_string()
                .contains("time_constant_s")
        );
        assert!(
            Design::named("nope")
                .unwrap_err()
                .to_string()
                .contains("mit-level-vial")
        );
    }

    #[test]
    fn design_serde_is_strict_and_round_trips() {
        let d = Design::default();
        let j = serde_json::to_string(&d).unwrap();
        assert!(j.contains("\"name\":\"mit-level-vial\""), "{j}");
        let back: Design = serde_json::from_str(&j).unwrap();
        assert_eq!(back, d);
        let e = serde_json::from_str::<Design>(
            r#"{"name":"mit-level-vial","params":{"loop_gain":0.1}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("loop_gain"), "{e}");
        let e = serde_json::from_str::<Design>(r#"{"name":"bare-floor","params":{},"extra":1}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("extra"), "{e}");
        let e = serde_json::from_str::<Design>(r#"{"name":"bare-flor"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bare-flor") && e.contains("bare-floor"), "{e}");
        // params may be left out (defaults), but not put before the name
        let d: Design = serde_json::from_str(r#"{"name":"mit-level-vial"}"#).unwrap();
        assert_eq!(d, Design::default());
        let d: Design =
            toml::from_str("name = \"mit-level-vial\"\n[params]\nloop_gain_per_s = 0.05\n")
                .unwrap();
        assert_eq!(d.name(), "mit-level-vial");
        let d: Design = serde_json::from_str(r#"{"name":"bare-floor","params":{}}"#).unwrap();
        assert_eq!(d.name(), "bare-floor");
        let d: Design =
            serde_json::from_str(r#"{"name":"mit-level-vial","params":{"loop_gain_per_s":0.03}}"#)
                .unwrap();
        match d {
            Design::MitLevelVial(p) => {
                assert_eq!(p.loop_gain_per_s, 0.03);
                assert_eq!(p.inertia_over_damping_s, 3.0);
            }
            _ => unreachable!(),
        }
    }
}
