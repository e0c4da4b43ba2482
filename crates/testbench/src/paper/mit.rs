//! The MIT Instrumentation Laboratory's servo-leveled platform (Section I, eqs. 1–3, Figures
//! 4–8): its natural frequency and damping, the largest natural frequency its time constants
//! allow, `|δ/θ₀|`'s peak and unity crossing (NOTES.md: 1.373 at 0.71 cycle/min, 1 at 0.381
//! cycle/min), eq. 3's second-order approximation of them, and Figure 8's excursion.
//!
//! `predicted`: the `mit-level-vial` design (its defaults) linearised — its poles, its
//! frequency response from the ground's tilt about north to δx. `simulated`: the design in the
//! time domain on a 1-arcsec sine (the projection of δx over whole periods after the loop has
//! settled), or on the walker transient of `padsim_platforms::transient`.

use std::f64::consts::PI;

use padsim_dynamics::{
    Integrator, LinearModel, SignalView, SimOptions, frequency_response, linearize, poles,
};
use padsim_platforms::frame::{ARCSEC_RAD, TILT_X};
use padsim_platforms::{
    ATTITUDE_OUTPUT, Design, GROUND_ATTITUDE_INPUT, GROUND_BLOCK, GroundEntry, MitLevelVialParams,
    SignalStream, WalkerTransient,
};

use super::{PaperRow, compare, rounds_to};
use crate::TestbenchError;

/// Frame rate of the ground stream playing the test signals (Hz).
const FRAME_RATE_HZ: f64 = 20.0;

/// Cycles per minute per Hz.
const CPM: f64 = 60.0;

/// The loop of one design linearised: δx from the ground's tilt about north.
struct Loop {
    lm: LinearModel,
    input: usize,
    output: usize,
}

impl Loop {
    fn new(p: &MitLevelVialParams) -> Result<Self, TestbenchError> {
        let pd = Design::MitLevelVial(p.clone())
            .build(
                GroundEntry::Exported,
                padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
            )?
            .build()?;
        let lm = linearize(&pd.diagram, &pd.operating_point())?;
        let d = &pd.diagram;
        let offset = |names: Vec<&str>, size: &dyn Fn(&str) -> Option<usize>, name: &str| {
            names
                .iter()
                .take_while(|n| **n != name)
                .map(|n| size(n).unwrap_or(0))
                .sum::<usize>()
        };
        let input = offset(d.input_names(), &|n| d.input_size(n), GROUND_ATTITUDE_INPUT);
        let output = offset(d.output_names(), &|n| d.output_size(n), ATTITUDE_OUTPUT);
        Ok(Loop { lm, input, output })
    }

    /// `|δx/θ₀x|` at `f_hz`.
    fn gain(&self, f_hz: f64) -> Result<f64, TestbenchError> {
        Ok(frequency_response(&self.lm, self.input, self.output, f_hz)?.norm())
    }

    /// The complex pole pair's natural frequency (rad/s) and damping.
    fn pair(&self) -> Result<(f64, f64), TestbenchError> {
        let pair = poles(&self.lm)?
            .into_iter()
            .filter(|s| s.im > 1e-12)
            .max_by(|a, b| a.im.total_cmp(&b.im))
            .ok_or_else(|| TestbenchError::InvalidParameter {
                param: "platform".into(),
                reason: "the loop has no complex pole pair".into(),
            })?;
        Ok((pair.norm(), -pair.re / pair.norm()))
    }
}

/// The peak of `g` on `[lo, hi]` by golden-section search: `(argmax, max)`.
fn golden_max(
    g: impl Fn(f64) -> Result<f64, TestbenchError>,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64), TestbenchError> {
    let (mut a, mut b) = (lo, hi);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if g(c)? > g(d)? { b = d } else { a = c }
    }
    let x = 0.5 * (a + b);
    Ok((x, g(x)?))
}

/// Where `g` crosses 1 going up on `[lo, hi]`, by bisection.
fn crossing(
    g: impl Fn(f64) -> Result<f64, TestbenchError>,
    lo: f64,
    hi: f64,
) -> Result<f64, TestbenchError> {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m)? < 1.0 { a = m } else { b = m }
    }
    Ok(0.5 * (a + b))
}

/// Eq. 3: `|δ/θ₀|` of the second-order loop at `r = ω/ωn`, damping `beta`.
pub fn eq3(r: f64, beta: f64) -> f64 {
    let r2 = r * r;
    (r2 * (4.0 * beta * beta + r2) / ((1.0 - r2).powi(2) + 4.0 * beta * beta * r2)).sqrt()
}

/// The simulated `|δx|/θ₀` for a 1-arcsec sine of `f_hz` on the ground's tilt about north:
/// steps near 0.05 s dividing the period, 600 s to settle (the slowest mode decays as
/// e^(−0.042 t)), at least 1200 s of whole periods projected on sin and cos.
fn simulated_gain(p: &MitLevelVialParams, f_hz: f64) -> Result<f64, TestbenchError> {
    let period = 1.0 / f_hz;
    let per_period = (period / 0.05).round();
    let h = period / per_period;
    let pd = Design::MitLevelVial(p.clone())
        .build(
            GroundEntry::Stream,
            padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
        )?
        .build()?;
    let mut sim = pd.simulator(SimOptions {
        step_s: h,
        method: Integrator::Rk4,
        seed: 0,
        t0_s: 0.0,
    })?;
    sim.attach_stream(
        GROUND_BLOCK,
        Box::new(SignalStream::sine(FRAME_RATE_HZ, TILT_X, ARCSEC_RAD, f_hz)?),
    )?;
    let settle = ((600.0 / period).ceil() * per_period) as u64;
    let n = ((1200.0 / period).ceil().max(2.0) * per_period) as u64;
    let out = pd.diagram.output_index(ATTITUDE_OUTPUT).ok_or_else(|| {
        TestbenchError::InvalidParameter {
            param: ATTITUDE_OUTPUT.into(),
            reason: "not exported".into(),
        }
    })?;
    let w = 2.0 * PI * f_hz;
    let (mut a, mut b, mut k) = (0.0, 0.0, 0u64);
    sim.run_steps(settle + n, &mut |t: f64, _s: u64, v: &SignalView| {
        k += 1;
        if k > settle {
            let d = v.output(out)[0];
            a += d * (w * t).sin();
            b += d * (w * t).cos();
        }
    })?;
    Ok(2.0 * f64::hypot(a, b) / n as f64 / ARCSEC_RAD)
}

/// The peak `|δx|` of the design under the walker transient `w`, over the base's final tilt.
fn excursion(p: &MitLevelVialParams, w: &WalkerTransient) -> Result<f64, TestbenchError> {
    let pd = Design::MitLevelVial(p.clone())
        .build(
            GroundEntry::Stream,
            padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians(),
        )?
        .build()?;
    let mut sim = pd.simulator(SimOptions {
        step_s: 0.05,
        method: Integrator::Rk4,
        seed: 0,
        t0_s: 0.0,
    })?;
    sim.attach_stream(GROUND_BLOCK, Box::new(w.stream(40.0)?))?;
    let out = pd.diagram.output_index(ATTITUDE_OUTPUT).ok_or_else(|| {
        TestbenchError::InvalidParameter {
            param: ATTITUDE_OUTPUT.into(),
            reason: "not exported".into(),
        }
    })?;
    let mut peak = 0.0f64;
    sim.run_steps(12_000, &mut |_t: f64, _s: u64, v: &SignalView| {
        peak = peak.max(v.output(out)[0].abs());
    })?;
    Ok(peak / (w.tilt_arcsec.abs() * ARCSEC_RAD))
}

/// The MIT loop's rows.
///
/// # Errors
/// A run or the linearisation fails (a bug).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let p = MitLevelVialParams::default();
    let lp = Loop::new(&p)?;
    let (wn, beta) = lp.pair()?;
    let mut rows = Vec::new();
    let defaults = "the mit-level-vial defaults: vial τ₁ = 10 s, I/C = 3 s, K = 0.04135 1/s";
    rows.push(
        PaperRow::new(
            "mit/natural-frequency",
            "Section I, natural frequency for adequate damping (text: about 0.6 cycle/min)",
            "cycle/min",
        )
        .paper(0.6)
        .predicted(wn / (2.0 * PI) * CPM)
        .verdict(if rounds_to(wn / (2.0 * PI) * CPM, 0.6, 1) {
            "match to the note's 1 significant digit"
        } else {
            "differs from the note's 0.6"
        })
        .note(format!(
            "the complex pole pair of the linearised loop ({defaults}): ωn = {wn:.5} rad/s"
        )),
    );
    rows.push(
        PaperRow::new(
            "mit/damping",
            "Section I / Figure 6, damping of the pair",
            "1",
        )
        .predicted(beta)
        .verdict(if rounds_to(beta, 0.67, 2) {
            "no printed value; match NOTES.md's 0.67"
        } else {
            "no printed value; differs from NOTES.md's 0.67"
        })
        .note("the same pole pair"),
    );
    // The largest natural frequency: the loop at its stability limit K → (τ₁ + T)/(τ₁T).
    let (t1, t) = (p.vial.time_constant_s, p.inertia_over_damping_s);
    let limit = MitLevelVialParams {
        loop_gain_per_s: (t1 + t) / (t1 * t) * (1.0 - 1e-9),
        ..p.clone()
    };
    let (w_max, _) = Loop::new(&limit)?.pair()?;
    rows.push(
        PaperRow::new(
            "mit/max-natural-frequency",
            "Section I, maximum possible natural frequency (text: 0.18 rad/s, about 0.03 cps, 1.8 cycle/min)",
            "rad/s",
        )
        .paper(0.18)
        .predicted(w_max)
        .verdict(if rounds_to(w_max, 0.18, 2) {
            format!(
                "match to the note's 2 significant digits ({:.2} cycle/min: the note's 1.8 rounds \
                 0.029 cps up to 0.03)",
                w_max / (2.0 * PI) * CPM
            )
        } else {
            "differs from the note's 0.18".to_string()
        })
        .note("the pole pair on the imaginary axis at the Routh–Hurwitz limit of the gain (1/√(τ₁·I/C) = 0.1826, NOTES.md)"),
    );

    // |δ/θ₀|: peak and unity crossing of the full (cubic) loop.
    let gain = |f: f64| lp.gain(f);
    let (f_peak, peak) = golden_max(gain, 0.3 / CPM, 2.0 / CPM)?;
    let f_one = crossing(gain, 0.05 / CPM, f_peak)?;
    let sim_peak = simulated_gain(&p, f_peak)?;
    let sim_one = simulated_gain(&p, f_one)?;
    rows.push(
        PaperRow::new(
            "mit/peak",
            "eqs. 1-3 with the vial lag (the full cubic loop), peak |delta/theta0|",
            "1",
        )
        .predicted(peak)
        .simulated(sim_peak)
        .verdict(format!(
            "no printed value; {}; simulated {}",
            compare(peak, 1.373, 1e-3, "NOTES.md's 1.373"),
            compare(sim_peak, peak, 2e-3, "the prediction")
        ))
        .note(format!(
            "{defaults}; golden-section search of the linearised loop's |δx/θ₀x|; simulated: a \
             1-arcsec sine at the peak (20-Hz stream, ~0.05-s steps, 600 s settling, ≥ 1200 s of \
             whole periods)"
        )),
    );
    rows.push(
        PaperRow::new(
            "mit/peak-frequency",
            "eqs. 1-3, frequency of the peak",
            "cycle/min",
        )
        .predicted(f_peak * CPM)
        .verdict(if rounds_to(f_peak * CPM, 0.71, 2) {
            "no printed value; match NOTES.md's 0.71"
        } else {
            "no printed value; differs from NOTES.md's 0.71"
        })
        .note("the argmax of the row above"),
    );
    rows.push(
        PaperRow::new(
            "mit/crossing-frequency",
            "eqs. 1-3, |delta/theta0| = 1 (the platform starts to amplify)",
            "cycle/min",
        )
        .predicted(f_one * CPM)
        .verdict(if rounds_to(f_one * CPM, 0.381, 3) {
            "no printed value; match NOTES.md's 0.381"
        } else {
            "no printed value; differs from NOTES.md's 0.381"
        })
        .note("bisection of the linearised loop's |δx/θ₀x| = 1 below the peak"),
    );
    rows.push(
        PaperRow::new(
            "mit/gain-at-crossing",
            "eqs. 1-3, |delta/theta0| at the crossing frequency",
            "1",
        )
        .predicted(gain(f_one)?)
        .simulated(sim_one)
        .verdict(format!(
            "no printed value; simulated {}",
            compare(sim_one, 1.0, 2e-3, "1")
        ))
        .note("simulated: a 1-arcsec sine at the crossing frequency"),
    );

    // Eq. 3: the second-order approximation (the real root ωa → ∞) with the pair's ωn and β.
    let r_peak = golden_max(|r| Ok(eq3(r, beta)), 0.2, 5.0)?;
    rows.push(
        PaperRow::new(
            "eq3/crossing-frequency",
            "eq. 3 (second order), |delta/theta0| = 1",
            "cycle/min",
        )
        .predicted(wn / (2.0 * PI) / 2f64.sqrt() * CPM)
        .verdict(format!(
            "no printed value; eq. 3 crosses 1 at ωn/√2 for every β (NOTES.md); the full loop at \
             {:.3} cycle/min",
            f_one * CPM
        ))
        .note(format!(
            "eq. 3 with the pair's ωn = {wn:.5} rad/s, β = {beta:.3}"
        )),
    );
    rows.push(
        PaperRow::new(
            "eq3/peak",
            "eq. 3 (second order), peak |delta/theta0| at the pair's damping",
            "1",
        )
        .predicted(r_peak.1)
        .verdict(format!(
            "no printed value; the full loop peaks at {peak:.3} (its vial lag adds phase)"
        ))
        .note(format!("at ω = {:.3}·ωn, β = {beta:.3}", r_peak.0)),
    );
    for (b, notes) in [(0.2, 2.734), (0.5, 1.468)] {
        let (_, pk) = golden_max(|r| Ok(eq3(r, b)), 0.2, 5.0)?;
        rows.push(
            PaperRow::new(
                format!("eq3/peak-beta-{b}"),
                format!("eq. 3, peak |delta/theta0| at beta = {b}"),
                "1",
            )
            .predicted(pk)
            .verdict(format!(
                "no printed value; {}",
                compare(pk, notes, 5e-4, &format!("NOTES.md's {notes}"))
            ))
            .note("golden-section search of eq. 3"),
        );
    }

    // Figure 8: the platform moved 2.5 times its base when a man approached.
    let step = excursion(
        &p,
        &WalkerTransient {
            accel_ug: 0.0,
            duration_s: 0.1,
            ..Default::default()
        },
    )?;
    let walker = excursion(&p, &WalkerTransient::default())?;
    rows.push(
        PaperRow::new(
            "fig8/tilt-step",
            "Figure 8, platform excursion over base motion, a tilt step",
            "1",
        )
        .paper(2.5)
        .simulated(step)
        .verdict(format!(
            "not reproduced by a tilt step: {step:.3}× (NOTES.md: at most 1.06× with this loop)"
        ))
        .note(
            "a 1-arcsec raised-cosine tilt step over 0.1 s about north; the peak |δx| over 600 s",
        ),
    );
    rows.push(
        PaperRow::new(
            "fig8/walker",
            "Figure 8, platform excursion over base motion, a walker's arrival",
            "1",
        )
        .paper(2.5)
        .simulated(walker)
        .verdict(format!(
            "not reproduced with the default walker ({walker:.2}×); the mechanism NOTES.md names — \
             the vial reads the walker's push as tilt — moves the platform more than its base, and \
             a longer or stronger push comes closer (50 µg over 8 s: 1.9×, tests/e2e/walker.rs)"
        ))
        .note("padsim_platforms::WalkerTransient defaults: 40 µg over 6 s against a 1-arcsec tilt"),
    );
    Ok(rows)
}
