//! The block library. Every block documents its ports (name, size, unit), state, parameters
//! and equation. Port names: single-input blocks read `u`, single-output blocks write `y`;
//! [`Sum`] reads `u0`, `u1`, ….
//!
//! - Linear (exact [`LinearModel`](crate::LinearModel)): [`StateSpace`], [`TransferFunction`],
//!   [`Gain`], [`Sum`], [`Integrator`], [`FirstOrderLag`], [`LeadLag`], [`SecondOrder`],
//!   [`FilteredDerivative`].
//! - Nonlinear: [`DeadZone`], [`Saturation`], [`Quantizer`], [`FrictionInertia`].
//! - Noise processes with exact PSDs ([`NoiseProcess`]; a named one is a [`Disturbance`]):
//!   [`HeldWhiteNoise`], [`RandomWalkNoise`], [`GaussMarkovNoise`].
//! - Sources: [`Constant`], [`Step`], [`Sine`], [`Chirp`], [`Pulse`], [`WhiteNoise`], and
//!   [`StreamSource`] for external sample streams.

mod linear;
mod noise;
mod nonlinear;
mod sources;

pub use crate::stream::StreamSource;
pub use linear::{
    FilteredDerivative, FirstOrderLag, Gain, Integrator, LeadLag, SecondOrder, StateSpace, Sum,
    TransferFunction,
};
pub use noise::{Disturbance, GaussMarkovNoise, HeldWhiteNoise, NoiseProcess, RandomWalkNoise};
pub use nonlinear::{DeadZone, FrictionInertia, FrictionParams, Quantizer, Saturation};
pub use sources::{Chirp, ChirpLaw, Constant, Pulse, PulseShape, Sine, Step, WhiteNoise};
