//! The assembly contract: a design is a stack of stages on the ground. Each stage receives the
//! [`Motion`] of its base and returns the motion of what it carries; the ground is the first
//! stage ([`ground_stage`]). Stages add their blocks to one [`PlatformBuild`], which also
//! collects the run's constants and disturbances, so that a testbench adds its instrument on the
//! top stage's motion and builds one diagram.
//!
//! The same stage functions build the time-domain diagram ([`GroundEntry::Stream`]: the ground
//! is a stream-source block, each disturbance a seeded noise block) and the linear-analysis
//! diagram ([`GroundEntry::Exported`]: the ground and every disturbance are exported inputs), so
//! "simulated" and "predicted" always describe the same diagram.

use padsim_dynamics::blocks::Gain;
use padsim_dynamics::{
    BlockId, Diagram, DiagramBuilder, Disturbance, OperatingPoint, SimOptions, Simulator,
};
use std::sync::Arc;

use crate::PlatformError;
use crate::blocks::{
    GroundInputs, GroundSource, LevelingDrive, SpecificForce, drive_ports, ground_ports,
    specific_force_ports,
};
use crate::frame::STANDARD_GRAVITY_M_S2;

/// Name of the ground block in every design (the stream-source block in
/// [`GroundEntry::Stream`] diagrams: attach the ground stream to it).
pub const GROUND_BLOCK: &str = "ground";
/// Name of the block computing the specific force at the instrument (top stage).
pub const SPECIFIC_FORCE_BLOCK: &str = "specific_force";
/// Name of the pass-through block that hands the [`GRAVITY_INPUT`] constant to every
/// specific-force block of a diagram (an exported input feeds one port only).
pub const GRAVITY_BLOCK: &str = "gravity";
/// Exported input (in [`GroundEntry::Exported`] diagrams): ground acceleration (3, m/s²).
pub const GROUND_ACCEL_INPUT: &str = "ground_accel";
/// Exported input: ground attitude (3, rad).
pub const GROUND_ATTITUDE_INPUT: &str = "ground_attitude";
/// Exported input: ground angular rate (3, rad/s), the derivative of `ground_attitude`.
pub const GROUND_RATE_INPUT: &str = "ground_rate";
/// Exported input: gravity (1, m/s²; set it to g, or leave it at 0 for a perturbation).
pub const GRAVITY_INPUT: &str = "gravity";
/// Exported output of every design: the top stage's attitude relative to the true vertical
/// (3, rad) — the platform error angle δ about north and east, and the azimuth.
pub const ATTITUDE_OUTPUT: &str = "platform_attitude";
/// Exported output of every design: the top stage's angular rate (3, rad/s).
pub const RATE_OUTPUT: &str = "platform_rate";
/// Exported output of every design: the specific force on the top stage, in its frame
/// (3, m/s²).
pub const SPECIFIC_FORCE_OUTPUT: &str = "specific_force";

/// How the ground and every disturbance enter a design's diagram.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroundEntry {
    /// The ground through the stream-source block [`GROUND_BLOCK`] ([`GroundSource`]), each
    /// disturbance through its seeded noise block. For time-domain runs.
    Stream,
    /// The ground as the exported inputs [`GROUND_ACCEL_INPUT`], [`GROUND_ATTITUDE_INPUT`],
    /// [`GROUND_RATE_INPUT`], each disturbance as an exported input of its name, so the diagram
    /// is linear from its sources to its outputs. For frequency-domain analysis.
    Exported,
}

/// A reference to an output port of a block in a [`PlatformBuild`]'s builder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PortRef {
    /// The block.
    pub block: BlockId,
    /// Its output port.
    pub port: &'static str,
}

/// The motion of a body (the ground, or what a stage carries), as three output ports:
///
/// - `attitude` (3, rad): small rotation from the local level frame (x north, y east, z down)
///   into the body's frame, `(θx, θy, ψ)` — tilts about north and east relative to the true
///   vertical, and the azimuth;
/// - `rate` (3, rad/s): its time derivative;
/// - `accel` (3, m/s²): the body's acceleration relative to the Earth, in the local frame
///   (gravity excluded).
///
/// The specific force a sensor on the body feels follows from `attitude` and `accel`
/// ([`SpecificForce`], `crate::frame`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Motion {
    /// Attitude (3, rad).
    pub attitude: PortRef,
    /// Angular rate (3, rad/s).
    pub rate: PortRef,
    /// Acceleration (3, m/s², local frame).
    pub accel: PortRef,
}

/// A design, as its parameter struct: validation, its stages' blocks and whether its diagram is
/// linear. Implemented by every design's parameter type (one file each under
/// `crate::designs`); registered once in [`crate::Design`].
pub trait DesignDef: std::fmt::Debug + Send + Sync {
    /// Check every parameter, naming the first bad one (dotted path under `platform.params`),
    /// and the loop's stability where the design closes a loop.
    fn validate(&self) -> Result<(), PlatformError>;
    /// Add the design's stages on top of `base` (the ground's motion), returning the top stage's
    /// motion. Called with validated parameters.
    fn build(&self, pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError>;
    /// Whether the design's diagram is linear in its sources (no quantiser, dead zone or other
    /// nonlinearity beyond what the linearisation captures exactly to first order).
    fn is_linear(&self) -> bool {
        true
    }
}

/// A design's diagram under construction: the builder, the top stage's motion, the constants
/// and the disturbances. Add the instrument's blocks to `builder` on [`PlatformBuild::top`],
/// then [`PlatformBuild::build`].
///
/// Constants (gravity, an instrument's nominal Earth rate) enter as exported inputs, recorded
/// with their values ([`PlatformBuild::feed_constant`]): the diagram stays linear in its
/// inputs, a constant costs nothing per step, and [`PlatformDiagram::simulator`] and
/// [`PlatformDiagram::operating_point`] set them.
#[derive(Debug)]
pub struct PlatformBuild {
    /// The builder holding the design's blocks.
    pub builder: DiagramBuilder,
    /// Design name (kebab-case).
    pub design: &'static str,
    /// How the ground and the disturbances enter.
    pub entry: GroundEntry,
    /// The site's geodetic latitude (rad, north positive): where the Earth's rate points, for
    /// the stages whose control gyros sense it (and for the instrument).
    pub latitude_rad: f64,
    /// The motion of the top stage (what the instrument rides on).
    pub top: Motion,
    /// Constant exported inputs and their values.
    pub constants: Vec<(String, Vec<f64>)>,
    /// Every disturbance of the diagram (sensor noise terms, disturbance forces), in the order
    /// added. The ground's channels are not listed: they enter through the ground block.
    pub disturbances: Vec<Disturbance>,
    /// If set, only the disturbances named here are active; the others are added with a zero
    /// process (their ports stay driven, their share is zero) — for a noise budget's runs with
    /// one source on.
    pub only: Option<Vec<String>>,
    /// The [`GRAVITY_BLOCK`], once a specific force needs it.
    gravity: Option<BlockId>,
    /// The top stage's specific force, once asked for, and the motion it was made for.
    specific_force: Option<(Motion, PortRef)>,
    /// The stages added so far, each named with the motion of what it carries, bottom up
    /// ([`PlatformBuild::stage`]); the ground is not listed (its motion is
    /// [`PlatformBuild::ground`]). The last is the top stage. For run logs (a frame per stage).
    pub stages: Vec<(String, Motion)>,
    /// The ground's motion.
    pub ground: Motion,
    /// The outputs exported through [`PlatformBuild::export_output`]: name, block, port.
    pub exports: Vec<(String, BlockId, String)>,
}

impl PlatformBuild {
    /// A new build holding only the ground stage (see [`ground_stage`]) of a site at latitude
    /// `latitude_rad`; `top` is the ground.
    pub fn on_ground(design: &'static str, entry: GroundEntry, latitude_rad: f64) -> Self {
        let mut builder = DiagramBuilder::new();
        let top = ground_stage(&mut builder, entry);
        PlatformBuild {
            builder,
            design,
            entry,
            latitude_rad,
            top,
            constants: Vec::new(),
            disturbances: Vec::new(),
            only: None,
            gravity: None,
            stages: Vec::new(),
            ground: top,
            exports: Vec::new(),
            specific_force: None,
        }
    }

    /// Add a [`LevelingDrive`] named `name` carried by a base of motion `base` (its base
    /// attitude, rate and acceleration ports connected): the two-axis drive every leveling
    /// stage sits on. Its drive inputs are the stage's to connect.
    pub fn leveling_drive(&mut self, name: impl Into<String>, base: Motion) -> BlockId {
        let drive = self.builder.add(name, LevelingDrive);
        let b = &mut self.builder;
        b.connect(
            base.attitude.block,
            base.attitude.port,
            drive,
            drive_ports::BASE_ATTITUDE,
        );
        b.connect(
            base.rate.block,
            base.rate.port,
            drive,
            drive_ports::BASE_RATE,
        );
        b.connect(
            base.accel.block,
            base.accel.port,
            drive,
            drive_ports::BASE_ACCEL,
        );
        drive
    }

    /// Record a stage named `name` carrying a body of motion `motion` (in
    /// [`PlatformBuild::stages`]) and return the motion: a stage builder ends with
    /// `Ok(pb.stage(name, motion))`.
    pub fn stage(&mut self, name: &str, motion: Motion) -> Motion {
        self.stages.push((name.to_string(), motion));
        motion
    }

    /// Feed the constant vector `values` into `to.in_port`, as the exported input `name`
    /// recorded in [`PlatformBuild::constants`].
    pub fn feed_constant(&mut self, name: &str, values: Vec<f64>, to: BlockId, in_port: &str) {
        self.builder.export_input(name, to, in_port);
        self.constants.push((name.to_string(), values));
    }

    /// Add a disturbance named `name` feeding `to.in_port`: in [`GroundEntry::Stream`] diagrams
    /// the process's source block (named `name`, so its stream comes from (run seed, name)),
    /// in [`GroundEntry::Exported`] diagrams an exported input `name`. Zero processes are
    /// added too (their port must be driven); the analysis gives them no weight. A disturbance
    /// left out of [`PlatformBuild::only`] gets a zero process.
    pub fn add_disturbance(
        &mut self,
        name: &str,
        process: Arc<dyn padsim_dynamics::NoiseProcess>,
        to: BlockId,
        in_port: &str,
    ) {
        let process = match &self.only {
            Some(only) if !only.iter().any(|n| n == name) => Arc::new(
                padsim_dynamics::blocks::HeldWhiteNoise::new(0.0, process.unit())
                    .expect("a zero level is valid"),
            ),
            _ => process,
        };
        match self.entry {
            GroundEntry::Stream => {
                let src = self.builder.add_boxed(name, process.to_block());
                self.builder.connect(src, "y", to, in_port);
            }
            GroundEntry::Exported => {
                self.builder.export_input(name, to, in_port);
            }
        }
        self.disturbances.push(Disturbance {
            name: name.to_string(),
            process,
        });
    }

    /// Add a sensor block `name` and one disturbance `name/term` per enabled noise term,
    /// feeding the sensor's port `term` ([`padsim_sensors::NoisySensor`]). Returns the sensor's
    /// block id.
    pub fn add_sensor<S: padsim_sensors::NoisySensor + 'static>(
        &mut self,
        name: &str,
        sensor: S,
    ) -> BlockId {
        let terms = sensor.noise_terms();
        let id = self.builder.add(name, sensor);
        for t in terms {
            self.add_disturbance(&format!("{name}/{}", t.term), t.process, id, t.term);
        }
        id
    }

    /// The specific force on `body`, in its frame (3, m/s²): a new [`SpecificForce`] block
    /// `name` on `body`'s attitude and acceleration, gravity from the [`GRAVITY_BLOCK`] (fed
    /// by the constant [`GRAVITY_INPUT`] = g, both added on first use). For the sensors a
    /// stage carries (its control accelerometers, its gyros' g-sensitivity); the instrument's
    /// is [`PlatformBuild::top_specific_force`].
    pub fn specific_force_of(&mut self, name: &str, body: Motion) -> PortRef {
        let gravity = match self.gravity {
            Some(g) => g,
            None => {
                let g = self.builder.add(
                    GRAVITY_BLOCK,
                    Gain::new(1.0).expect("a unit gain is finite"),
                );
                self.feed_constant(GRAVITY_INPUT, vec![STANDARD_GRAVITY_M_S2], g, "u");
                self.gravity = Some(g);
                g
            }
        };
        let f = self.builder.add(name, SpecificForce);
        self.builder.connect(
            body.attitude.block,
            body.attitude.port,
            f,
            specific_force_ports::ATTITUDE,
        );
        self.builder.connect(
            body.accel.block,
            body.accel.port,
            f,
            specific_force_ports::ACCEL,
        );
        self.builder
            .connect(gravity, "y", f, specific_force_ports::GRAVITY);
        PortRef {
            block: f,
            port: specific_force_ports::FORCE,
        }
    }

    /// The specific force on the top stage, in its frame (3, m/s²): the block
    /// [`SPECIFIC_FORCE_BLOCK`] ([`PlatformBuild::specific_force_of`] on [`PlatformBuild::top`]),
    /// added on first use.
    ///
    /// # Panics
    /// If called again after `top` changed: a stage that needs the specific force on what it
    /// carries uses [`PlatformBuild::specific_force_of`]; this one is for the instrument and
    /// [`PlatformBuild::export_top`], after the last stage.
    pub fn top_specific_force(&mut self) -> PortRef {
        if let Some((body, p)) = self.specific_force {
            assert_eq!(
                body, self.top,
                "top_specific_force called before the top stage was set"
            );
            return p;
        }
        let top = self.top;
        let p = self.specific_force_of(SPECIFIC_FORCE_BLOCK, top);
        self.specific_force = Some((top, p));
        p
    }

    /// Export the standard outputs of the top stage ([`ATTITUDE_OUTPUT`], [`RATE_OUTPUT`],
    /// [`SPECIFIC_FORCE_OUTPUT`]).
    pub fn export_top(&mut self) {
        let top = self.top;
        let f = self.top_specific_force();
        self.export_output(ATTITUDE_OUTPUT, top.attitude.block, top.attitude.port);
        self.export_output(RATE_OUTPUT, top.rate.block, top.rate.port);
        self.export_output(SPECIFIC_FORCE_OUTPUT, f.block, f.port);
    }

    /// Export output port `port` of `block` as the diagram output `name`, recorded in
    /// [`PlatformBuild::exports`].
    pub fn export_output(&mut self, name: &str, block: BlockId, port: &str) {
        self.builder.export_output(name, block, port);
        self.exports
            .push((name.to_string(), block, port.to_string()));
    }

    /// Check and freeze the diagram.
    ///
    /// # Errors
    /// The diagram's checks (`DiagramBuilder::build`), naming the block and port.
    pub fn build(self) -> Result<PlatformDiagram, PlatformError> {
        Ok(PlatformDiagram {
            diagram: self.builder.build()?,
            design: self.design,
            entry: self.entry,
            constants: self.constants,
            disturbances: self.disturbances,
        })
    }
}

/// The ground stage: the ground block, entering as `entry`; its motion.
///
/// In [`GroundEntry::Stream`] diagrams the block is a [`GroundSource`] named [`GROUND_BLOCK`]
/// (attach the six-channel stream to it); in [`GroundEntry::Exported`] diagrams a
/// [`GroundInputs`] fed by the exported inputs [`GROUND_ACCEL_INPUT`],
/// [`GROUND_ATTITUDE_INPUT`] and [`GROUND_RATE_INPUT`].
pub fn ground_stage(b: &mut DiagramBuilder, entry: GroundEntry) -> Motion {
    let g = match entry {
        GroundEntry::Stream => b.add(GROUND_BLOCK, GroundSource),
        GroundEntry::Exported => {
            let g = b.add(GROUND_BLOCK, GroundInputs);
            b.export_input(GROUND_ACCEL_INPUT, g, ground_ports::ACCEL);
            b.export_input(GROUND_ATTITUDE_INPUT, g, ground_ports::ATTITUDE);
            b.export_input(GROUND_RATE_INPUT, g, ground_ports::RATE);
            g
        }
    };
    let at = |port| PortRef { block: g, port };
    Motion {
        attitude: at(ground_ports::ATTITUDE),
        rate: at(ground_ports::RATE),
        accel: at(ground_ports::ACCEL),
    }
}

/// A built design (with whatever instrument was added), its constants and disturbances.
#[derive(Clone, Debug)]
pub struct PlatformDiagram {
    /// The diagram.
    pub diagram: Diagram,
    /// Design name.
    pub design: &'static str,
    /// How the ground and the disturbances enter.
    pub entry: GroundEntry,
    /// Constant exported inputs and their values.
    pub constants: Vec<(String, Vec<f64>)>,
    /// The disturbances (in [`GroundEntry::Exported`] diagrams, each an exported input of its
    /// name).
    pub disturbances: Vec<Disturbance>,
}

impl PlatformDiagram {
    /// A simulator of the diagram with the constants set. For [`GroundEntry::Stream`] diagrams,
    /// attach the ground stream to [`GROUND_BLOCK`] before running.
    ///
    /// # Errors
    /// The simulator's option checks (e.g. a step outside the integrator's stability region).
    pub fn simulator(&self, opts: SimOptions) -> Result<Simulator, PlatformError> {
        let mut sim = Simulator::new(&self.diagram, opts)?;
        for (name, v) in &self.constants {
            sim.set_input(name, v)?;
        }
        Ok(sim)
    }

    /// The operating point of the linear analysis: the constants at their values, the ground,
    /// the disturbances and the state at zero.
    pub fn operating_point(&self) -> OperatingPoint {
        OperatingPoint {
            t_s: 0.0,
            state: None,
            inputs: self.constants.clone(),
        }
    }
}
