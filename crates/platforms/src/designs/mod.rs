//! The designs, one file each, and their one registry ([`Design`]).
//!
//! A design is a parameter struct implementing [`DesignDef`] (validation, its stages on the
//! ground, linearity); adding one is a new file here plus one row in the `registry!` below —
//! serde, the name list, `--help` text and validation all come from that row.

pub mod active_over_passive;
pub mod bare_floor;
pub mod gyro_accel_servo;
pub mod mit_level_vial;
pub mod nortronics_blend;
pub mod passive_inertia;
pub mod pendulum_controlled;

use crate::PlatformError;
use crate::stage::{DesignDef, GroundEntry, PlatformBuild};

pub use active_over_passive::ActiveOverPassiveParams;
pub use bare_floor::BareFloorParams;
pub use gyro_accel_servo::GyroAccelServoParams;
pub use mit_level_vial::{LeadLagParams, MitLevelVialParams};
pub use nortronics_blend::NortronicsBlendParams;
pub use passive_inertia::PassiveInertiaParams;
pub use pendulum_controlled::PendulumControlledParams;

crate::registry! {
    /// A platform design, named in kebab-case, with its parameters. Serialised as
    /// `{name = "mit-level-vial", params = {...}}` (TOML: `name` and a `[platform.params]`
    /// table; unknown keys are errors). The default is the first row.
    pub enum Design: DesignDef, "platform design" {
        "mit-level-vial" => MitLevelVial(MitLevelVialParams), "level vial → (network) → torque motor → platform on each leveling axis (the note's Figures 4–6, eqs. 1–3)";
        "bare-floor" => BareFloor(BareFloorParams), "the instrument bolted to the ground (no platform)";
        "nortronics-blend" => NortronicsBlend(NortronicsBlendParams), "gyro above a 0.0015-Hz transition, accelerometer below it with an integrating loop for the gyro's drift, lead-compensated gyro loop, on each leveling axis (the note's Figures 10–11)";
        "pendulum-controlled" => PendulumControlled(PendulumControlledParams), "a damped pendulum hanging from the platform → torque motor → platform on each leveling axis, no compensation (the note's Figure 13)";
        "passive-inertia" => PassiveInertia(PassiveInertiaParams), "a mass and moment of inertia on springs: tilt and translation filtered, pendulum coupling (the note's Figures 2, 30; the Heath pendulum)";
        "gyro-accel-servo" => GyroAccelServo(GyroAccelServoParams), "accelerometer at low frequency, gyro above, the floor above the servo's cutoff, on the MIT drive (the note's Figure 29)";
        "active-over-passive" => ActiveOverPassive(ActiveOverPassiveParams), "the Figure 29 servo on a passive inertia stage (the note's Figure 31)";
    }
}

impl Design {
    /// The design `name` with default parameters.
    ///
    /// # Errors
    /// [`PlatformError::UnknownDesign`], listing the known names.
    pub fn named(name: &str) -> Result<Design, PlatformError> {
        Design::by_name(name).ok_or_else(|| PlatformError::UnknownDesign {
            name: name.to_string(),
            known: Design::NAMES.join(", "),
        })
    }

    /// Validate the parameters.
    pub fn validate(&self) -> Result<(), PlatformError> {
        self.def().validate()
    }

    /// Whether the design's diagram is linear in its sources ([`DesignDef::is_linear`]).
    pub fn is_linear(&self) -> bool {
        self.def().is_linear()
    }

    /// Validate and build the design's diagram (without an instrument) for a site at latitude
    /// `latitude_rad` (rad, in [−π/2, π/2]): the ground stage, the design's stages on it, and
    /// the top stage's standard outputs exported ([`PlatformBuild::export_top`]); the ground
    /// and the disturbances enter as `entry`.
    ///
    /// # Errors
    /// A bad parameter or latitude, naming it; a sensor's rejection of its parameters.
    pub fn build(
        &self,
        entry: GroundEntry,
        latitude_rad: f64,
    ) -> Result<PlatformBuild, PlatformError> {
        self.build_only(entry, latitude_rad, None)
    }

    /// [`Design::build`] with only the disturbances named in `only` active
    /// ([`PlatformBuild::only`]; `None`: all).
    ///
    /// # Errors
    /// As [`Design::build`].
    pub fn build_only(
        &self,
        entry: GroundEntry,
        latitude_rad: f64,
        only: Option<&[String]>,
    ) -> Result<PlatformBuild, PlatformError> {
        self.validate()?;
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !(latitude_rad.is_finite() && (-half_pi..=half_pi).contains(&latitude_rad)) {
            return Err(PlatformError::InvalidParameter {
                design: self.name(),
                param: "latitude_rad".into(),
                reason: format!("must be in [-π/2, π/2] (rad), got {latitude_rad}"),
            });
        }
        let mut pb = PlatformBuild::on_ground(self.name(), entry, latitude_rad);
        pb.only = only.map(<[String]>::to_vec);
        let base = pb.top;
        pb.top = self.def().build(&mut pb, base)?;
        pb.export_top();
        Ok(pb)
    }
}
