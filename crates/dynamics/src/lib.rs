//! padsim-dynamics: blocks, diagrams, fixed-step integrators and linear analysis.
//!
//! Main types and how they fit:
//! - [`Block`] (in [`block`]): a block holds parameters only and declares its ports
//!   ([`PortSpec`]) and states; it is evaluated through a read-only [`Ctx`] and writes
//!   [`Outputs`]; a linear block returns its exact [`LinearModel`]. The library of blocks is in
//!   [`blocks`] (linear, nonlinear, sources) plus [`StreamSource`] for externally produced
//!   sample streams ([`SampleStream`], interpolated by [`interpolate`]).
//! - [`DiagramBuilder`] → [`Diagram`]: named blocks, connections, exported inputs/outputs;
//!   `build()` checks names, connections, sizes and algebraic loops once.
//! - [`Simulator`] ([`SimOptions`], [`SimConfig`]): fixed-step RK4 (default), forward Euler, or
//!   exact ZOH ([`Integrator`]; the matrices are [`zoh_discretize`] and [`rk4_matrices`]) over
//!   the flat state; an [`Observer`] sees every step through a [`SignalView`] ([`Recorder`]
//!   records chosen outputs every k-th step, in memory, for tests and short runs;
//!   [`NoObserver`] nothing).
//! - [`analysis`]: [`linearize`] / [`linearize_simulator`] about an [`OperatingPoint`],
//!   [`poles`], [`is_stable`], [`polynomial_roots`], [`frequency_response`],
//!   [`mean_square_through`] and [`rms_through`] (PSD integrals through |H|²),
//!   [`white_noise_variance`] (the Lyapunov cross-check).
//! - [`DynamicsError`]: one enum for every error, naming the block, port, parameter, option or
//!   computation concerned.
//!
//! ```
//! use padsim_dynamics::{DiagramBuilder, Integrator, NoObserver, SimOptions, Simulator, blocks};
//!
//! // A first-order lag (τ = 2 s) driven by a unit input.
//! let mut b = DiagramBuilder::new();
//! let lag = b.add("lag", blocks::FirstOrderLag::new(2.0, 1.0).unwrap());
//! b.export_input("u", lag, "u");
//! b.export_output("y", lag, "y");
//! let diagram = b.build().unwrap();
//!
//! let opts = SimOptions { step_s: 0.01, method: Integrator::Rk4, seed: 1, t0_s: 0.0 };
//! let mut sim = Simulator::new(&diagram, opts).unwrap();
//! sim.set_input("u", &[1.0]).unwrap();
//! sim.run_steps(200, &mut NoObserver).unwrap(); // 2 s
//! let y = sim.output("y")[0];
//! assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
//! ```

pub mod analysis;
pub mod block;
pub mod blocks;
mod diagram;
mod error;
mod fast;
mod kernel;
mod sim;
mod stream;

pub use analysis::{
    OperatingPoint, frequency_response, is_stable, linearize, linearize_simulator,
    mean_square_through, poles, polynomial_roots, rms_through, white_noise_variance,
};
pub use block::{Block, Ctx, LinearModel, Outputs, PortSpec, SampleStream, StreamWindow};
pub use blocks::{Disturbance, NoiseProcess};
pub use diagram::{BlockId, Diagram, DiagramBuilder};
pub use error::DynamicsError;
pub use fast::{rk4_matrices, zoh_discretize};
pub use nalgebra::Complex;
pub use sim::{
    Integrator, NoObserver, Observer, Recorder, SignalView, SimConfig, SimOptions, Simulator,
};
pub use stream::{Interpolation, StreamSource, interpolate};
