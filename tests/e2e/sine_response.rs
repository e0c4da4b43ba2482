//! The time-domain response of a design to a sine on one ground channel, against its linear
//! analysis: shared by the designs' end-to-end tests (the method of `mit_response.rs`).
//!
//! The sine is played through `SignalStream::sine` at an integer number of frames per period,
//! and the integrator's step divides the period, so that the ground block's Catmull–Rom
//! interpolation scales the fundamental by its spectrum `k̂(f/rate)` (known exactly) and puts its
//! images on harmonics of `f` (orthogonal to it over whole periods). After the transient has
//! died out, the output is projected on `sin` and `cos` over whole periods (a rectangle rule,
//! exact for sinusoids): the measured complex gain, divided by `k̂`, is the diagram's `H(j2πf)`
//! up to RK4's error, `O((|λ|h)⁴)`.

use padsim_dynamics::{
    Complex, Diagram, Integrator, LinearModel, NoObserver, SignalView, SimOptions,
    frequency_response, linearize,
};
use padsim_platforms::blocks::catmull_rom_spectrum;
use padsim_platforms::frame::{GROUND_CHANNEL_COUNT, TILT_X};
use padsim_platforms::{
    Design, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_BLOCK, GROUND_RATE_INPUT,
    GroundEntry, SignalStream,
};

/// Frames of the ground stream per period of the sine.
pub const FRAMES_PER_PERIOD: f64 = 64.0;

/// A time-domain measurement of one complex gain.
#[derive(Clone, Copy, Debug)]
pub struct Measured {
    /// The measured gain (output amplitude over input amplitude, complex), `k̂` removed.
    pub gain: Complex<f64>,
    /// The step used (s).
    pub step_s: f64,
    /// Steps simulated.
    pub steps: u64,
}

/// How long to run: the transient's settling time, the least measured time, the largest step.
#[derive(Clone, Copy, Debug)]
pub struct Timing {
    /// Simulated before measuring (s).
    pub settle_s: f64,
    /// At least this long measured (whole periods, at least one) (s).
    pub measure_s: f64,
    /// The largest step (s); the step used divides the period.
    pub max_step_s: f64,
}

/// Simulate `design` with `amplitude·sin(2πft)` on ground channel `channel` and return the
/// complex gain of element `element` of exported output `output`.
pub fn measure(
    design: &Design,
    channel: usize,
    amplitude: f64,
    f_hz: f64,
    output: &str,
    element: usize,
    timing: Timing,
) -> Measured {
    let period = 1.0 / f_hz;
    let frame_rate = FRAMES_PER_PERIOD * f_hz;
    // A step that divides the frame interval (so also the period), at most max_step_s.
    let per_frame = (period / FRAMES_PER_PERIOD / timing.max_step_s)
        .ceil()
        .max(1.0);
    let steps_per_period = (FRAMES_PER_PERIOD * per_frame) as u64;
    let h = period / steps_per_period as f64;
    let pd = design
        .build(
            GroundEntry::Stream,
            padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
        )
        .unwrap()
        .build()
        .unwrap();
    let opts = SimOptions {
        step_s: h,
        method: Integrator::Rk4,
        seed: 1,
        t0_s: 0.0,
    };
    let mut sim = pd.simulator(opts).unwrap();
    sim.attach_stream(
        GROUND_BLOCK,
        Box::new(SignalStream::sine(frame_rate, channel, amplitude, f_hz).unwrap()),
    )
    .unwrap();
    let settle = (timing.settle_s / period).ceil() as u64 * steps_per_period;
    sim.run_steps(settle, &mut NoObserver).unwrap();
    let periods = (timing.measure_s / period).ceil().max(1.0) as u64;
    let n = periods * steps_per_period;
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let out = pd.diagram.output_index(output).unwrap();
    let (mut a, mut b) = (0.0, 0.0);
    sim.run_steps(n, &mut |t: f64, _k: u64, v: &SignalView| {
        let y = v.output(out)[element];
        a += y * (w * t).sin();
        b += y * (w * t).cos();
    })
    .unwrap();
    let k = catmull_rom_spectrum(f_hz / frame_rate);
    Measured {
        gain: Complex::new(a, b) * (2.0 / n as f64 / amplitude / k),
        step_s: h,
        steps: settle + n,
    }
}

/// A design's linearised diagram.
pub struct Linear {
    /// The diagram (ground and disturbances as exported inputs).
    pub diagram: Diagram,
    /// Its linear model.
    pub model: LinearModel,
}

impl Linear {
    /// Linearise `design`.
    pub fn of(design: &Design) -> Self {
        let pd = design
            .build(
                GroundEntry::Exported,
                padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )
            .unwrap()
            .build()
            .unwrap();
        let model = linearize(&pd.diagram, &pd.operating_point()).unwrap();
        Linear {
            diagram: pd.diagram,
            model,
        }
    }

    /// `H(j2πf)` from ground channel `channel` (a tilt channel: its attitude input plus s times
    /// its rate input) to element `element` of output `output`.
    pub fn gain(&self, channel: usize, output: &str, element: usize, f_hz: f64) -> Complex<f64> {
        assert!(channel < GROUND_CHANNEL_COUNT);
        let d = &self.diagram;
        let row = d.output_offset(output).unwrap() + element;
        let fr = |name: &str, k: usize| {
            frequency_response(&self.model, d.input_offset(name).unwrap() + k, row, f_hz).unwrap()
        };
        if channel < TILT_X {
            fr(GROUND_ACCEL_INPUT, channel)
        } else {
            let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
            let k = channel - TILT_X;
            fr(GROUND_ATTITUDE_INPUT, k) + s * fr(GROUND_RATE_INPUT, k)
        }
    }
}

/// `n` log-spaced frequencies from `lo` to `hi` (Hz).
pub fn log_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}
