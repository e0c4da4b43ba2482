//! Shared by the design response tests: a design's |δ/input| from a time-domain run (a sine on
//! one ground channel, projected over whole periods after the transient) and from the linear
//! analysis of the same diagram, with the computed bound on what separates them.

use padsim_dynamics::{
    Complex, Integrator, LinearModel, NoObserver, SignalView, SimOptions, frequency_response,
    linearize, poles,
};
use padsim_platforms::blocks::catmull_rom_spectrum;
use padsim_platforms::frame::{ACCEL_Z, NOTE_SITE_LATITUDE_DEG, TILT_X};
use padsim_platforms::{
    ATTITUDE_OUTPUT, Design, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_BLOCK,
    GROUND_RATE_INPUT, GroundEntry, SignalStream,
};

/// Offset of exported input / output `name` in the stacked vectors of the linear model.
fn offset(names: &[&str], size: impl Fn(&str) -> Option<usize>, name: &str) -> usize {
    names
        .iter()
        .take_while(|n| **n != name)
        .map(|n| size(n).unwrap())
        .sum()
}

/// The linearised design (ground as exported inputs, at the note's site latitude).
pub struct Linear {
    model: LinearModel,
    accel: usize,
    attitude: usize,
    rate: usize,
    delta: usize,
    /// The fastest mode's |λ| (1/s), which sets RK4's error.
    pub lambda_max: f64,
}

impl Linear {
    /// Linearise `design`.
    pub fn new(design: &Design) -> Linear {
        let pd = design
            .build(GroundEntry::Exported, NOTE_SITE_LATITUDE_DEG.to_radians())
            .unwrap()
            .build()
            .unwrap();
        let model = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        let d = &pd.diagram;
        let col = |n| offset(&d.input_names(), |x| d.input_size(x), n);
        let lambda_max = poles(&model)
            .unwrap()
            .iter()
            .fold(0.0f64, |m, s| m.max(s.norm()));
        Linear {
            accel: col(GROUND_ACCEL_INPUT),
            attitude: col(GROUND_ATTITUDE_INPUT),
            rate: col(GROUND_RATE_INPUT),
            delta: offset(&d.output_names(), |x| d.output_size(x), ATTITUDE_OUTPUT),
            lambda_max,
            model,
        }
    }

    /// δ on `axis` (0 about north, 1 about east) per unit of ground channel `channel` (in the
    /// `frame` channel order) at `f_hz`; a tilt enters with its rate (`H_attitude + s·H_rate`).
    pub fn response(&self, channel: usize, axis: usize, f_hz: f64) -> Complex<f64> {
        let out = self.delta + axis;
        if channel <= ACCEL_Z {
            frequency_response(&self.model, self.accel + channel, out, f_hz).unwrap()
        } else {
            let k = channel - TILT_X;
            let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
            frequency_response(&self.model, self.attitude + k, out, f_hz).unwrap()
                + s * frequency_response(&self.model, self.rate + k, out, f_hz).unwrap()
        }
    }
}

/// A sine on one ground channel, and how to run it.
pub struct SineRun {
    /// Ground channel (`frame` order).
    pub channel: usize,
    /// Its amplitude (SI).
    pub amplitude: f64,
    /// Which δ to read (0 about north, 1 about east).
    pub axis: usize,
    /// Frequency (Hz).
    pub f_hz: f64,
    /// The step is the one dividing the period nearest this (s).
    pub step_near_s: f64,
    /// Time left for the transient to die out (s; rounded up to whole periods).
    pub settle_s: f64,
    /// Time projected (s; rounded up to whole periods, at least two).
    pub measure_s: f64,
    /// Frame rate of the ground stream playing the sine (Hz).
    pub frame_rate_hz: f64,
}

impl SineRun {
    /// Simulate and return |δ|/amplitude over whole periods (projection on sin and cos, a
    /// rectangle rule over whole periods, exact for sinusoids) and the step used.
    pub fn simulated_gain(&self, design: &Design) -> (f64, f64) {
        let period = 1.0 / self.f_hz;
        let steps_per_period = (period / self.step_near_s).round().max(1.0);
        let h = period / steps_per_period;
        let pd = design
            .build(GroundEntry::Stream, NOTE_SITE_LATITUDE_DEG.to_radians())
            .unwrap()
            .build()
            .unwrap();
        let opts = SimOptions {
            step_s: h,
            method: Integrator::Rk4,
            seed: 0,
            t0_s: 0.0,
        };
        let mut sim = pd.simulator(opts).unwrap();
        let stream =
            SignalStream::sine(self.frame_rate_hz, self.channel, self.amplitude, self.f_hz)
                .unwrap();
        sim.attach_stream(GROUND_BLOCK, Box::new(stream)).unwrap();
        let settle_periods = (self.settle_s / period).ceil();
        sim.run_steps((settle_periods * steps_per_period) as u64, &mut NoObserver)
            .unwrap();
        let periods = (self.measure_s / period).ceil().max(2.0);
        let n = (periods * steps_per_period) as u64;
        let w = 2.0 * std::f64::consts::PI * self.f_hz;
        let out = pd.diagram.output_index(ATTITUDE_OUTPUT).unwrap();
        let axis = self.axis;
        let (mut a, mut b) = (0.0, 0.0);
        sim.run_steps(n, &mut |t: f64, _k: u64, v: &SignalView| {
            let d = v.output(out)[axis];
            a += d * (w * t).sin();
            b += d * (w * t).cos();
        })
        .unwrap();
        let (a, b) = (2.0 * a / n as f64, 2.0 * b / n as f64);
        (a.hypot(b) / self.amplitude, h)
    }

    /// What separates the run from the linear analysis: the Catmull–Rom interpolation of the
    /// sampled sine scales its amplitude by k̂(f/rate), and RK4's global error per unit
    /// amplitude is below (|λ|max·h)⁴ (local (λh)⁵/120).
    pub fn tolerance(&self, lambda_max: f64, h: f64) -> f64 {
        (1.0 - catmull_rom_spectrum(self.f_hz / self.frame_rate_hz)).abs()
            + (lambda_max * h).powi(4)
    }
}
