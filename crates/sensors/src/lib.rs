//! padsim-sensors: error models of the control sensors and of the instruments under test, each a
//! [`padsim_dynamics::Block`].
//!
//! The note's central point is that a platform is only as good as its control sensors, and a
//! test only as good as the instrument's own error model. Every sensor here is a block whose
//! parameters are a plain struct (`Clone + Debug + Default + serde`, `deny_unknown_fields`, with
//! defaults from the note, Weinstock 1966) checked by `validate()`; a block is built from validated
//! parameters with `Block::new(params) -> Result<Self, SensorError>`.
//!
//! Main types (each `Xxx` block with its `XxxParams`):
//! - [`RateIntegratingGyro`] ([`RateIntegratingGyroParams`], [`GyroLoop`]): single-degree-of-freedom
//!   floated rate-integrating gyro (Figure 16, eqs. 12–22), open loop or in a torque-to-balance rate
//!   loop (Figure 27), with bias, angle random walk, bias instability, rate random walk, a tabulated
//!   drift PSD (Figure 12), pickoff noise, g and g² sensitivity and scale-factor error (IEEE Std 952
//!   terms). Coning / kinematic rectification comes out of the kinematics (eqs. 13, 15), not from a
//!   formula. [`earth_rate_in_case`] resolves Earth rate in case axes (eqs. 4–7).
//! - [`LevelVial`]: first-order lag τ₁ on tilt + a/g (the MIT platform's transducer), with
//!   resolution and noise.
//! - Pendulums on eq. 37 ([`pendulum`]): [`GravityPendulum`] (accelerometer, eq. 38),
//!   [`RestrainedPendulum`] (integral restraint, eqs. 39–43 with the corrected eq. 43),
//!   [`PendulousLevel`] (the ~5 Hz "Talyval"), [`DampedPendulum`] (Figure 13).
//! - [`ForceRebalanceAccel`]: lag τa, bias, velocity random walk, bias instability, scale factor,
//!   threshold and saturation ([`threshold_characteristic`], Figure 18, eqs. 45–49) and
//!   sensitivity to angular acceleration.
//! - [`SensorError`]: every rejected parameter, by name; [`GaussMarkovBank`]: the design (times
//!   and sigmas) of bias instability and of tabulated PSDs, realised as a
//!   `padsim_dynamics::blocks::GaussMarkovNoise`.
//!
//! **Noise is a disturbance** ([`disturbance`]). No sensor block holds noise state: every noise
//! term (ARW, bias instability, RRW, drift table, pickoff, VRW, vial noise) is a separate noise
//! source with an exact PSD feeding an input port of the sensor named after the term. Every
//! sensor is a [`NoisySensor`]: [`NoisySensor::noise_terms`] lists its enabled terms as
//! [`SensorNoise`] (`term` = port name, `process` = a `padsim_dynamics::NoiseProcess`), in port
//! order; a disabled (zero) term has no port, so a quiet sensor has only its physical ports and no
//! discrete state. In the time domain [`add_noisy`] adds the sensor and one source block per term,
//! named `"{sensor}/{term}"` (so each term has its own stream, from (run seed, that name)), and
//! returns the terms as `padsim_dynamics::Disturbance`s; for the linear analysis, export each
//! term's port as the input `"{sensor}/{term}"` and weight it by the process's PSD.
//!
//! Units: SI inside; each parameter names its unit (`time_constant_s`, `arw_deg_per_sqrt_hr`,
//! `resolution_arcsec`); conversions are in [`units`]. Noise conventions (one for the crate) are in
//! [`noise`]: PSDs are one-sided; every white-noise coefficient is the IEEE random-walk coefficient
//! `N` (two-sided PSD `N²`, Allan deviation `N/√τ`), realised as
//! `HeldWhiteNoise::from_ieee_coefficient(N)`: one sample held per step with variance `N²/h`.
//!
//! ```
//! use padsim_dynamics::{DiagramBuilder, Integrator, NoObserver, SimOptions, Simulator};
//! use padsim_sensors::units::{ARCSEC_RAD, G_STANDARD_M_PER_S2};
//! use padsim_sensors::{
//!     LevelVial, LevelVialParams, RateIntegratingGyro, RateIntegratingGyroParams, add_noisy,
//! };
//!
//! // Parameters come from scenario files (strict: unknown keys are errors), defaults fill in.
//! let params: LevelVialParams = toml::from_str("resolution_arcsec = 0.0").unwrap();
//! assert_eq!(params.time_constant_s, 10.0);
//! let mut b = DiagramBuilder::new();
//! let vial = b.add("vial", LevelVial::new(params).unwrap());
//! b.export_input("tilt", vial, "tilt");
//! b.export_input("accel", vial, "accel");
//! b.export_output("reading", vial, "indicated_tilt");
//! let diagram = b.build().unwrap();
//!
//! // A horizontal acceleration g·θ reads exactly like a tilt θ, through the lag τ₁ = 10 s.
//! let opts = SimOptions { step_s: 0.01, method: Integrator::Rk4, seed: 1, t0_s: 0.0 };
//! let mut sim = Simulator::new(&diagram, opts).unwrap();
//! sim.set_input("tilt", &[0.0]).unwrap();
//! sim.set_input("accel", &[G_STANDARD_M_PER_S2 * 2.0 * ARCSEC_RAD]).unwrap();
//! sim.run_steps(1000, &mut NoObserver).unwrap(); // 10 s = τ₁
//! let reading = sim.output("reading")[0] / ARCSEC_RAD;
//! assert!((reading - 2.0 * (1.0 - (-1.0f64).exp())).abs() < 1e-9);
//!
//! // A noisy gyro: each noise term is a source block feeding the port of the same name.
//! let noisy = RateIntegratingGyroParams { arw_deg_per_sqrt_hr: 1e-3, ..Default::default() };
//! let mut b = DiagramBuilder::new();
//! let (gyro, noise) = add_noisy(&mut b, "gyro", RateIntegratingGyro::new(noisy).unwrap());
//! let names: Vec<&str> = noise.iter().map(|d| d.name.as_str()).collect();
//! assert_eq!(names, ["gyro/arw", "gyro/bias_instability"]); // the default B is 1e-4 deg/hr
//! for port in ["case_rate", "specific_force", "torque_cmd"] {
//!     b.export_input(port, gyro, port);
//! }
//! b.export_output("rate", gyro, "indicated_rate");
//! let diagram = b.build().unwrap();
//! let opts = SimOptions { step_s: 1e-3, ..opts };
//! Simulator::new(&diagram, opts).unwrap().run_steps(100, &mut NoObserver).unwrap();
//!
//! // Bad input is an error naming the parameter, never a panic.
//! let bad = RateIntegratingGyroParams { time_constant_s: -1.0, ..Default::default() };
//! let err = RateIntegratingGyro::new(bad).unwrap_err();
//! assert!(err.to_string().contains("time_constant_s"));
//! ```

pub mod accel;
pub mod disturbance;
pub mod error;
pub mod gyro;
pub mod noise;
pub mod pendulum;
pub mod psdfit;
#[cfg(test)]
mod testutil;
pub mod units;
pub mod vial;

pub use accel::{ForceRebalanceAccel, ForceRebalanceAccelParams, threshold_characteristic};
pub use disturbance::{NoisySensor, SensorNoise, add_noisy};
pub use error::SensorError;
pub use gyro::{GyroLoop, RateIntegratingGyro, RateIntegratingGyroParams, earth_rate_in_case};
pub use noise::GaussMarkovBank;
pub use pendulum::{
    DampedPendulum, DampedPendulumParams, GravityPendulum, GravityPendulumParams, PendulousLevel,
    PendulousLevelParams, RestrainedPendulum, RestrainedPendulumParams,
};
pub use vial::{LevelVial, LevelVialParams};
