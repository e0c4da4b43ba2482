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
        gyro_accel_servo::build_stage(&self.active, NAME, gyro_accel_servo::PREFIX, pb, passive)
    }
    fn is_linear(&self) -> bool {
        self.active.stage_is_linear()
    }
}
