//! padsim-platforms: the isolation designs, each a diagram of `dynamics` and `sensors` blocks,
//! and the wiring of ground streams into them.
//!
//! Main types:
//! - [`Design`] ([`designs`]): the one registry of designs — each a kebab-case name, a strict
//!   serde parameter struct implementing [`DesignDef`] (validation, stages, linearity) in its
//!   own file, and a one-line description; `mit-level-vial` ([`MitLevelVialParams`], the note's
//!   Figures 4–6 and eqs. 1–3), `nortronics-blend` ([`NortronicsBlendParams`], Figures 10–11:
//!   gyro above a 0.0015-Hz transition, accelerometer below it), `pendulum-controlled`
//!   ([`PendulumControlledParams`], Figure 13) and `bare-floor` ([`BareFloorParams`]). Each is
//!   built at the site's latitude ([`PlatformBuild::latitude_rad`]). The [`registry!`] macro
//!   makes such a registry from a list of rows (testbench uses it for instruments and
//!   procedures).
//! - [`stage`]: the assembly contract. A design is a stack of stages on the ground; each stage
//!   takes its base's [`Motion`] (attitude, rate, acceleration ports) and returns the motion of
//!   what it carries. [`PlatformBuild`] holds the diagram builder, the top stage's motion, the
//!   run's constants and its disturbances (named noise sources: a seeded block in time-domain
//!   diagrams, an exported input in linear-analysis ones — [`GroundEntry`]);
//!   [`PlatformBuild::build`] gives a [`PlatformDiagram`] (with `simulator()` and
//!   `operating_point()`).
//! - Blocks ([`blocks`]): [`GroundSource`] / [`GroundInputs`] (the ground, with its angular
//!   rate), [`SpecificForce`] (what a sensor on a body feels), [`LevelingDrive`] (a platform on
//!   a two-axis drive over its base), [`LevelingServo`] (torque motor, network G(s) and drive of
//!   one leveling axis), [`CaseAxes`] (a platform's motion in a gyro's case axes, Earth rate
//!   included: the gyro under test's and the control gyros'); the sensors are
//!   `padsim_sensors` blocks (`LevelVial`, `DampedPendulum`, `RateIntegratingGyro`,
//!   `ForceRebalanceAccel`).
//! - [`GroundStream`] (over `padsim_ground::GroundSynth`) and [`SignalStream`] (deterministic
//!   test signals, [`WalkerTransient`]) are the `SampleStream`s attached to the ground block.
//! - [`frame`]: the axis, sign and unit conventions (x north, y east, z down) and the
//!   small-angle kinematics of an instrument on a platform.
//!
//! ```
//! use padsim_platforms::{Design, GroundEntry, SignalStream, GROUND_BLOCK, ATTITUDE_OUTPUT, frame};
//! use padsim_dynamics::{SimOptions, NoObserver};
//!
//! // The MIT platform, its ground tilted by a 1-arcsec sine about north at 1 cycle/min.
//! let latitude = frame::NOTE_SITE_LATITUDE_DEG.to_radians();
//! let pb = Design::named("mit-level-vial")?.build(GroundEntry::Stream, latitude)?;
//! let platform = pb.build()?;
//! let mut sim = platform.simulator(SimOptions { step_s: 0.1, ..Default::default() })?;
//! let stream = SignalStream::sine(10.0, frame::TILT_X, frame::ARCSEC_RAD, 1.0 / 60.0)?;
//! sim.attach_stream(GROUND_BLOCK, Box::new(stream))?;
//! sim.run_steps(600, &mut NoObserver)?;
//! let delta_x = sim.output(ATTITUDE_OUTPUT)[0]; // platform vs true vertical (rad)
//! assert!(delta_x.abs() < 2.0 * frame::ARCSEC_RAD);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod blocks;
pub mod designs;
pub mod frame;
mod ground;
pub mod registry;
pub mod stage;
mod stream;
pub mod transient;

pub use blocks::{
    CaseAxes, GroundInputs, GroundSource, LevelingDrive, LevelingServo, SpecificForce,
};
pub use designs::{
    ActiveOverPassiveParams, BareFloorParams, Design, GyroAccelServoParams, LeadLagParams,
    MitLevelVialParams, NortronicsBlendParams, PassiveInertiaParams, PendulumControlledParams,
};
pub use ground::GroundStream;
pub use stage::{
    ATTITUDE_OUTPUT, DesignDef, GRAVITY_INPUT, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT,
    GROUND_BLOCK, GROUND_RATE_INPUT, GroundEntry, Motion, PlatformBuild, PlatformDiagram, PortRef,
    RATE_OUTPUT, SPECIFIC_FORCE_OUTPUT, ground_stage,
};
pub use stream::SignalStream;
pub use transient::WalkerTransient;

use thiserror::Error;

/// Errors of the platforms crate; each names the design and parameter concerned.
///
/// A message includes its cause's message, so the cause is not also offered as
/// `Error::source` (a chain printer such as `anyhow`'s `{:#}` would repeat it).
#[derive(Debug, Error)]
pub enum PlatformError {
    /// A design parameter is out of its domain.
    #[error("design `{design}`: parameter `{param}` {reason}")]
    InvalidParameter {
        /// Design name.
        design: &'static str,
        /// Parameter (dotted path within the design's params).
        param: String,
        /// What was expected and what was given.
        reason: String,
    },
    /// A sensor of the design rejected its parameters.
    #[error("design `{design}`: {error}")]
    Sensor {
        /// Design name.
        design: &'static str,
        /// The sensor's error.
        error: padsim_sensors::SensorError,
    },
    /// No design of that name.
    #[error("unknown design `{name}` (known: {known})")]
    UnknownDesign {
        /// The name asked for.
        name: String,
        /// The known names.
        known: String,
    },
    /// The diagram did not build, or its simulator could not be set up.
    #[error(transparent)]
    Dynamics(#[from] padsim_dynamics::DynamicsError),
    /// The ground synthesis could not be set up.
    #[error("ground stream: {0}")]
    Ground(padsim_ground::GroundError),
    /// A parameter of a ground signal is out of its domain.
    #[error("{signal}: parameter `{param}` {reason}")]
    InvalidSignal {
        /// Signal name, e.g. `"walker transient"`.
        signal: &'static str,
        /// Parameter.
        param: &'static str,
        /// What was expected and what was given.
        reason: String,
    },
}

impl From<padsim_ground::GroundError> for PlatformError {
    fn from(e: padsim_ground::GroundError) -> Self {
        PlatformError::Ground(e)
    }
}
