//! `active-over-passive`: the note's Figure 31 — the gyro-and-accelerometer servo of Figure 29
//! ([`crate::designs::gyro_accel_servo`]) mounted on a passive inertia stage
//! ([`crate::designs::passive_inertia`]): two stages on the ground.
//!
//! ```text
//!  ground ──► passive/suspension ──► active/drive (+ gyros, accelerometers, servos) ──► top
//!             (springs: ω_x, ζ_x, ω_θ, ζ_θ, ℓ)      (Figure 29 on the passive stage's motion)
//! ```
//!
//! The servo's drive sits on the passive stage, so its base tilt and acceleration are the
//! passive stage's (filtered by the suspension), and above the active cutoff the platform
//! follows the passive stage instead of the floor — "a choice between passive isolation and
//! acceptance of the ambient environment" (Section IV). As the passive stage stiffens
//! (ω_θ, ω_x → ∞, with `ℓ = 0`) its motion is its base's and the design is Figure 29 exactly:
//! "if the natural frequency ω_θ is infinite, the passive isolation disappears and Figures 29
//! and 31 become equivalent".
//!
//! Blocks: those of both stages, `passive/…` then `active/…`; their disturbances keep their
//! names (`passive/force_north`, `active/gyro_x/bias_instability`, …), so a run with the same
//! seed draws the same sensor noise as `gyro-accel-servo`.

use serde::{Deserialize, Serialize};

use crate::PlatformError;
use crate::designs::gyro_accel_servo::{self, GyroAccelServoParams};
use crate::designs::passive_inertia::{self, PassiveInertiaParams};
use crate::stage::{DesignDef, Motion, PlatformBuild};

/// The registry name.
pub const NAME: &str = "active-over-passive";

/// Parameters of `active-over-passive`: the passive stage and the active stage on it, each
/// with its own design's parameters and defaults (the passive stage's 1-Hz natural frequencies
/// lie above the active stage's 0.05-Hz gyro-loop cutoff, so each works in its own band).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActiveOverPassiveParams {
    /// The passive stage (`passive-inertia`'s parameters), on the ground.
    pub passive: PassiveInertiaParams,
    /// The active stage (`gyro-accel-servo`'s parameters), on the passive stage.
    pub active: GyroAccelServoParams,
}

impl DesignDef for ActiveOverPassiveParams {
    /// Both stages' checks, naming `passive.…` and `active.…`.
    fn validate(&self) -> Result<(), PlatformError> {
        self.passive.validate_at(NAME, "passive.")?;
        self.active.validate_at(NAME, "active.")
    }
    /// The passive stage on `base`, then the active stage on its motion.
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        let passive =
            passive_inertia::build_stage(&self.passive, passive_inertia::PREFIX, pb, base)?;
        gyro_accel_servo::build_stage(
            &self.active,
            NAME,
            "active.",
            gyro_accel_servo::PREFIX,
            pb,
            passive,
        )
    }
    fn is_linear(&self) -> bool {
        self.active.stage_is_linear()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Design;
    use crate::designs::passive_inertia::{SpringDamperParams, transmissibility};
    use crate::frame::{LevelingAxis, STANDARD_GRAVITY_M_S2};
    use crate::stage::{
        ATTITUDE_OUTPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT, GroundEntry,
    };
    use nalgebra::Complex;
    use padsim_dynamics::{frequency_response, linearize};
    use std::f64::consts::PI;

    /// `(δ/θ₀, δ/(a/g))` of `axis` at each of `freqs` from the linearised diagram of `design`.
    fn responses(
        design: &Design,
        axis: LevelingAxis,
        freqs: &[f64],
    ) -> Vec<(Complex<f64>, Complex<f64>)> {
        let pd = design
            .build(
                GroundEntry::Exported,
                crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )
            .unwrap()
            .build()
            .unwrap();
        let lm = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        let d = &pd.diagram;
        let i = axis.index();
        let (ch, _) = axis.tilt_accel();
        let row = d.output_offset(ATTITUDE_OUTPUT).unwrap() + i;
        let col = |name: &str, k: usize| d.input_offset(name).unwrap() + k;
        freqs
            .iter()
            .map(|&f| {
                let s = Complex::new(0.0, 2.0 * PI * f);
                let fr = |c| frequency_response(&lm, c, row, f).unwrap();
                (
                    fr(col(GROUND_ATTITUDE_INPUT, i)) + s * fr(col(GROUND_RATE_INPUT, i)),
                    fr(col(GROUND_ACCEL_INPUT, ch)) * STANDARD_GRAVITY_M_S2,
                )
            })
            .collect()
    }

    /// A passive stage of natural frequency `f_hz` on every axis, damping 0.7, ℓ = 0.
    fn stiff(f_hz: f64) -> PassiveInertiaParams {
        let sd = SpringDamperParams {
            natural_freq_hz: f_hz,
            damping_ratio: 0.7,
        };
        let mut p = PassiveInertiaParams {
            vertical: sd.clone(),
            ..Default::default()
        };
        for a in [&mut p.axis_x, &mut p.axis_y] {
            a.translation = sd.clone();
            a.rotation = sd.clone();
        }
        p
    }

    const FREQS: [f64; 10] = [1e-5, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.05, 0.1, 0.3, 1.0];

    #[test]
    fn with_a_very_stiff_passive_stage_it_is_figure_29() {
        let active = GyroAccelServoParams::default();
        let fig29 = Design::GyroAccelServo(active.clone());
        let mut worst = [0.0f64; 2];
        for f_stiff in [100.0, 1000.0] {
            let fig31 = Design::ActiveOverPassive(ActiveOverPassiveParams {
                passive: stiff(f_stiff),
                active: active.clone(),
            });
            fig31.validate().unwrap();
            let mut w: f64 = 0.0;
            for axis in LevelingAxis::BOTH {
                let a = responses(&fig29, axis, &FREQS);
                let b = responses(&fig31, axis, &FREQS);
                for ((a0, a1), (b0, b1)) in a.iter().zip(&b) {
                    w = w
                        .max((a0 - b0).norm() / a0.norm())
                        .max((a1 - b1).norm() / a1.norm());
                }
            }
            worst[usize::from(f_stiff > 500.0)] = w;
        }
        println!(
            "stiff passive stage at 100 Hz, 1000 Hz: worst relative difference {:.2e}, {:.2e}",
            worst[0], worst[1]
        );
        // Within 0.1 %, and converging as 1/ω_θ² (the transmissibility's 1 − T ≈ −(f/f_n)²·…).
        assert!(worst[0] < 1e-3 && worst[1] < 1e-5, "{worst:?}");
        assert!(worst[0] / worst[1] > 50.0, "{worst:?}");
    }

    #[test]
    fn above_the_active_cutoff_the_platform_follows_the_passive_stage() {
        // On the floor, Figure 29's platform follows the ground above its 0.05-Hz cutoff;
        // Figure 31's follows its passive stage, isolated above the springs' 1 Hz.
        let p = ActiveOverPassiveParams::default();
        let d = Design::ActiveOverPassive(p.clone());
        let freqs = [3.0, 10.0];
        for axis in LevelingAxis::BOTH {
            for (r, &f) in responses(&d, axis, &freqs).iter().zip(&freqs) {
                let t = transmissibility(&p.passive.axis(axis).rotation, f);
                assert!(
                    (r.0 - t).norm() < 2e-3 * t.norm(),
                    "{axis:?} {f} Hz: {} vs {t}",
                    r.0
                );
            }
        }
    }

    #[test]
    fn the_two_stages_check_their_parameters_under_their_own_keys() {
        let mut p = ActiveOverPassiveParams::default();
        p.validate().unwrap();
        p.passive.axis_y.translation.natural_freq_hz = -1.0;
        let e = Design::ActiveOverPassive(p.clone())
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`passive.axis_y.translation.natural_freq_hz`") && e.contains(NAME),
            "{e}"
        );
        let mut p = ActiveOverPassiveParams::default();
        p.active.servo_gain_per_s = 6.0;
        let e = Design::ActiveOverPassive(p.clone())
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`active.servo_gain_per_s`") && e.contains("Re ≥ 0"),
            "{e}"
        );
        let mut p = ActiveOverPassiveParams::default();
        p.active.gyro.gain = -1.0;
        let e = Design::ActiveOverPassive(p)
            .validate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("`active.gyro.gain`"), "{e}");
        // Strict serde, both tables optional.
        let d: Design = toml::from_str("name = \"active-over-passive\"\n[params.passive]\nsuspension_height_m = 0.05\n[params.active]\nservo_gain_per_s = 0.3\n").unwrap();
        match d {
            Design::ActiveOverPassive(p) => {
                assert_eq!(p.passive.suspension_height_m, 0.05);
                assert_eq!(p.active.servo_gain_per_s, 0.3);
            }
            _ => unreachable!(),
        }
        assert!(
            toml::from_str::<Design>("name = \"active-over-passive\"\n[params]\nactiv = {}\n")
                .is_err()
        );
        // Block names are prefixed by stage; disturbances keep the active stage's names.
        let pb = Design::ActiveOverPassive(ActiveOverPassiveParams::default())
            .build(
                GroundEntry::Stream,
                crate::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )
            .unwrap();
        let names = pb.builder.block_names();
        assert!(
            names.contains(&"passive/suspension") && names.contains(&"active/drive"),
            "{names:?}"
        );
        let dist: Vec<&str> = pb.disturbances.iter().map(|d| d.name.as_str()).collect();
        assert_eq!(
            dist,
            [
                "active/gyro_x/bias_instability",
                "active/gyro_y/bias_instability"
            ]
        );
    }
}
