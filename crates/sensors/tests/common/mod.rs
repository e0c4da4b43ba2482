//! Helpers shared by the sensors' integration tests: one sensor in a diagram with its noise
//! terms fed by their sources ([`padsim_sensors::add_noisy`]), and a recorder.

// Each test binary uses a subset of these helpers.
#![allow(dead_code)]

use padsim_dynamics::{Diagram, DiagramBuilder, Integrator, SignalView, SimOptions, Simulator};
use padsim_sensors::{NoisySensor, add_noisy};

/// Simulation options with `t0 = 0`.
pub fn opts(step_s: f64, method: Integrator, seed: u64) -> SimOptions {
    SimOptions {
        step_s,
        method,
        seed,
        t0_s: 0.0,
    }
}

/// A diagram of `sensor` added under `name` with [`add_noisy`] (each noise term fed by its
/// source block `"{name}/{term}"`), its physical inputs exported under their port names (zero
/// until set) and its output port `out` exported as `y`.
pub fn single<S: NoisySensor + 'static>(name: &str, sensor: S, out: &str) -> Diagram {
    let terms: Vec<&str> = sensor.noise_terms().iter().map(|t| t.term).collect();
    let ports = sensor.input_ports();
    let mut b = DiagramBuilder::new();
    let (id, _) = add_noisy(&mut b, name, sensor);
    for p in ports.iter().filter(|p| !terms.contains(&p.name.as_str())) {
        b.export_input(&p.name, id, &p.name);
    }
    b.export_output("y", id, out);
    b.build().unwrap()
}

/// `n` steps of `d` with `opts`, recording the exported output `name` after each.
pub fn record(d: &Diagram, name: &str, opts: SimOptions, n: u64) -> Vec<f64> {
    let mut sim = Simulator::new(d, opts).unwrap();
    let mut out = Vec::with_capacity(n as usize);
    let mut obs = |_t: f64, _k: u64, v: &SignalView| out.push(v.get(name).unwrap()[0]);
    sim.run_steps(n, &mut obs).unwrap();
    out
}
