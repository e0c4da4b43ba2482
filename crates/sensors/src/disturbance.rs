//! Sensor noise as disturbances: every noise term of a sensor is an input port of the block, fed
//! by a separate noise source whose exact PSD is known.
//!
//! A sensor block holds no noise state. For each *enabled* (non-zero) noise term it declares one
//! extra input port, after its physical inputs, named exactly after the term and in the SI unit of
//! what the term adds; [`NoisySensor::noise_terms`] lists those ports, in port order, each with
//! its [`NoiseProcess`]. A disabled term has no port, so a quiet sensor has exactly its physical
//! ports and no discrete state.
//!
//! The same term serves both domains:
//! - time domain: [`add_noisy`] adds the sensor under `name` and, for each term, the process's
//!   source block under `"{name}/{term}"` connected to the port `term`. A source's stream derives
//!   from (run seed, its block name), so each term has its own stream and adding a block changes
//!   nobody else's noise.
//! - linear analysis: export the port `term` as the diagram input `"{name}/{term}"` and weight it
//!   by [`NoiseProcess::psd`] (one-sided, unit²/Hz, the held samples included).

use std::sync::Arc;

use padsim_dynamics::{Block, BlockId, DiagramBuilder, Disturbance, NoiseProcess, PortSpec};

/// One noise term of a sensor: the input port it feeds (also the term's name) and its process
/// (SI, in the port's unit).
#[derive(Clone, Debug)]
pub struct SensorNoise {
    /// The term's name, which is also the name of the sensor's input port it feeds.
    pub term: &'static str,
    /// The noise process (its output is in the port's unit).
    pub process: Arc<dyn NoiseProcess>,
}

/// A sensor block whose noise terms are input ports (see the [module docs](self)).
pub trait NoisySensor: Block {
    /// The enabled noise terms, one per noise input port, in port order (empty for a quiet
    /// sensor).
    fn noise_terms(&self) -> Vec<SensorNoise>;
}

/// Add `sensor` to `b` under `name` and, for each of its noise terms, the term's source block
/// (`process.to_block()`) under `"{name}/{term}"`, connected to the input port `term`. Returns
/// the sensor's id and the [`Disturbance`]s, named `"{name}/{term}"`, in port order. The
/// sensor's other inputs are left to the caller.
pub fn add_noisy<S: NoisySensor + 'static>(
    b: &mut DiagramBuilder,
    name: &str,
    sensor: S,
) -> (BlockId, Vec<Disturbance>) {
    let terms = sensor.noise_terms();
    let id = b.add(name, sensor);
    let disturbances = terms
        .into_iter()
        .map(|t| {
            let source_name = format!("{name}/{}", t.term);
            let source = b.add_boxed(source_name.clone(), t.process.to_block());
            b.connect(source, "y", id, t.term);
            Disturbance {
                name: source_name,
                process: t.process,
            }
        })
        .collect();
    (id, disturbances)
}

/// The enabled noise terms of a sensor block and their input ports, numbered after the block's
/// physical inputs.
#[derive(Clone, Debug)]
pub(crate) struct NoisePorts {
    first_port: usize,
    terms: Vec<SensorNoise>,
}

impl NoisePorts {
    /// Keeps the non-zero terms of `candidates`, in order, as ports `first_port`, `first_port + 1`…
    pub fn new(first_port: usize, candidates: impl IntoIterator<Item = SensorNoise>) -> Self {
        NoisePorts {
            first_port,
            terms: candidates
                .into_iter()
                .filter(|t| !t.process.is_zero())
                .collect(),
        }
    }

    /// The input port of `term`, if it is enabled.
    pub fn port(&self, term: &str) -> Option<usize> {
        self.terms
            .iter()
            .position(|t| t.term == term)
            .map(|i| self.first_port + i)
    }

    /// The noise input ports, in order.
    pub fn ports(&self) -> std::ops::Range<usize> {
        self.first_port..self.first_port + self.terms.len()
    }

    /// The noise ports' specs (name = term, unit = the process's unit), in port order.
    pub fn specs(&self) -> impl Iterator<Item = PortSpec> + '_ {
        self.terms
            .iter()
            .map(|t| PortSpec::scalar(t.term, t.process.unit()))
    }

    /// The enabled terms, in port order.
    pub fn terms(&self) -> Vec<SensorNoise> {
        self.terms.clone()
    }
}

/// Column of input port `port` in a block's stacked inputs (the `u` of its linear model, ports
/// in declaration order); `port == ports.len()` gives the total width.
pub(crate) fn input_column(ports: &[PortSpec], port: usize) -> usize {
    ports[..port].iter().map(|p| p.size).sum()
}

/// Builds a sensor's noise process from already validated parameters; an error (a coefficient
/// that overflows once converted to SI) is reported against the parameter `param`.
pub(crate) fn noise_process<P: NoiseProcess + 'static>(
    sensor: &'static str,
    param: &str,
    value: impl std::fmt::Display,
    process: Result<P, padsim_dynamics::DynamicsError>,
) -> Result<Arc<dyn NoiseProcess>, crate::SensorError> {
    match process {
        Ok(p) => Ok(Arc::new(p)),
        Err(e) => Err(crate::SensorError::invalid(
            sensor,
            param,
            format!("a value whose noise process can be built ({e})"),
            value,
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use padsim_dynamics::blocks::{HeldWhiteNoise, RandomWalkNoise};

    fn term(term: &'static str, level: f64) -> SensorNoise {
        SensorNoise {
            term,
            process: Arc::new(HeldWhiteNoise::new(level, "rad").unwrap()),
        }
    }

    #[test]
    fn zero_terms_get_no_port_and_the_others_are_numbered_in_order() {
        let rw = SensorNoise {
            term: "c",
            process: Arc::new(RandomWalkNoise::new(2.0, "rad/s").unwrap()),
        };
        let p = NoisePorts::new(3, [term("a", 1.0), term("b", 0.0), rw]);
        assert_eq!(
            (p.port("a"), p.port("b"), p.port("c")),
            (Some(3), None, Some(4))
        );
        assert_eq!(p.ports(), 3..5);
        let specs: Vec<_> = p.specs().collect();
        assert_eq!(
            specs,
            vec![PortSpec::scalar("a", "rad"), PortSpec::scalar("c", "rad/s")]
        );
        let names: Vec<_> = p.terms().iter().map(|t| t.term).collect();
        assert_eq!(names, ["a", "c"]);
        let ports = [PortSpec::new("v", 3, "1"), PortSpec::scalar("a", "rad")];
        assert_eq!((input_column(&ports, 1), input_column(&ports, 2)), (3, 4));
    }

    #[test]
    fn an_overflowing_coefficient_names_the_parameter() {
        let e = noise_process(
            "LevelVial",
            "noise_arcsec_per_sqrt_hz",
            1e300,
            HeldWhiteNoise::from_ieee_coefficient(1e300, "rad"),
        )
        .unwrap_err();
        assert_eq!(e.param(), "noise_arcsec_per_sqrt_hz");
        assert!(e.to_string().contains("LevelVial"), "{e}");
    }
}
