//! Shared by the design response tests: a design's |δ/input| from a time-domain run (a sine on
//! one ground channel, projected over whole periods after the transient) and from the linear
//! analysis of the same diagram, with the computed bound on what separates them.

use nalgebra::{DMatrix, DVector};
use padsim_dynamics::{
    Complex, Integrator, LinearModel, NoObserver, SignalView, SimOptions, frequency_response,
    linearize, poles,
};
use padsim_platforms::blocks::catmull_rom_spectrum;
use padsim_platforms::frame::{ACCEL_Z, TILT_X};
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

/// The linearised design (ground as exported inputs).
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
    /// Linearise `design` at latitude `latitude_deg`.
    pub fn new(design: &Design, latitude_deg: f64) -> Linear {
        let pd = design
            .build(GroundEntry::Exported, latitude_deg.to_radians())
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

    /// The input columns of ground channel `channel`: its value's, and its rate's (tilts).
    fn columns(&self, channel: usize) -> (usize, Option<usize>) {
        if channel <= ACCEL_Z {
            (self.accel + channel, None)
        } else {
            let k = channel - TILT_X;
            (self.attitude + k, Some(self.rate + k))
        }
    }

    /// The state at t = 0 of the steady response to `amplitude·cos(2πf t)` on `channel` (its
    /// rate with it, for a tilt): `Re((jωI − A)⁻¹ b)`, with `b = B_value + jω·B_rate` — so
    /// that a run started there has no transient (the linearisation's state is the
    /// simulator's flat continuous state; the operating point must be an equilibrium).
    pub fn steady_state_start(&self, channel: usize, amplitude: f64, f_hz: f64) -> Vec<f64> {
        let a = &self.model.a;
        let n = a.nrows();
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            Complex::new(-a[(i, j)], if i == j { w } else { 0.0 })
        });
        let (value, rate) = self.columns(channel);
        let b = DVector::<Complex<f64>>::from_fn(n, |i, _| {
            let r = rate.map_or(0.0, |c| self.model.b[(i, c)]);
            Complex::new(self.model.b[(i, value)], w * r) * amplitude
        });
        let x = m.lu().solve(&b).expect("jω is not a pole");
        x.iter().map(|z| z.re).collect()
    }

    /// δ on `axis` (0 about north, 1 about east) per unit of ground channel `channel` (in the
    /// `frame` channel order) at `f_hz`; a tilt enters with its rate (`H_attitude + s·H_rate`).
    pub fn response(&self, channel: usize, axis: usize, f_hz: f64) -> Complex<f64> {
        let out = self.delta + axis;
        let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        let (value, rate) = self.columns(channel);
        let h = frequency_response(&self.model, value, out, f_hz).unwrap();
        match rate {
            Some(r) => h + s * frequency_response(&self.model, r, out, f_hz).unwrap(),
            None => h,
        }
    }
}

/// A sinusoid `amplitude·cos(2πf t)` on one ground channel, and how to run it. (A cosine: the
/// stream's first interpolation interval repeats frame 0 for the missing frame −1, which
/// matches a cosine's to second order in `2πf/rate`, a sine's only to first.)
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
    /// The site's latitude (deg).
    pub latitude_deg: f64,
}

impl SineRun {
    /// Simulate and return |δ|/amplitude over whole periods (projection on sin and cos, a
    /// rectangle rule over whole periods, exact for sinusoids) and the step used. With
    /// `start`, the run starts from that state (e.g. [`Linear::steady_state_start`]).
    pub fn simulated_gain(&self, design: &Design, start: Option<&[f64]>) -> (f64, f64) {
        let period = 1.0 / self.f_hz;
        let steps_per_period = (period / self.step_near_s).round().max(1.0);
        let h = period / steps_per_period;
        let pd = design
            .build(GroundEntry::Stream, self.latitude_deg.to_radians())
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
        if let Some(x) = start {
            sim.set_state(x).unwrap();
        }
        let (channel, amplitude, w) = (
            self.channel,
            self.amplitude,
            2.0 * std::f64::consts::PI * self.f_hz,
        );
        let stream = SignalStream::new(self.frame_rate_hz, move |t, fr| {
            fr[channel] = amplitude * (w * t).cos()
        });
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
