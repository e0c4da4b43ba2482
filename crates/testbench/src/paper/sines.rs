//! Section II's sinusoids: the Earth-rate pick-up of a tilt (eq. 7, and its accelerometer
//! counterpart), the rate of an angular vibration (eq. 8), its filtered (eq. 9, corrected) and
//! averaged (eqs. 10–11) errors, the gyro's g-sensitivity examples, and Figures 14, 15 and 19
//! as tables.
//!
//! The instrument is the Table I study's (`scenarios/table-one.toml`: the gyro, input axis
//! east, on the bare floor at latitude 90°). `predicted`: the linearised diagram's response
//! (padsim's prediction path, [`crate::linear_view`]) times the procedure's own weight (the
//! drift test's digital filter, the block average's discrete mean). `simulated`: the same
//! diagram in the time domain on a deterministic ground signal — a sum of sines on one channel,
//! each frequency a whole number of periods of the record, so a projection on sin and cos
//! separates them exactly; what a run sees of a sine is the continuous response times the
//! ground block's Catmull–Rom interpolation of the stream, `k̂(f/rate)` (0.998 at 10 Hz for the
//! 100-Hz stream), which the notes divide out.

use std::f64::consts::PI;

use padsim_dynamics::{Complex, SignalView, SimOptions};
use padsim_platforms::blocks::catmull_rom_spectrum;
use padsim_platforms::frame::{
    ACCEL_Y, ARCSEC_RAD, DEG_PER_HR_RAD_S, GROUND_CHANNEL_COUNT, MICRO_G_M_S2,
    STANDARD_GRAVITY_M_S2, TILT_X, TILT_Y,
};
use padsim_platforms::{GROUND_BLOCK, GroundEntry, SignalStream};
use padsim_spectra::reference::EARTH_RATE_COEFF_DEG_PER_HR_PER_ARCSEC;

use super::{PaperRow, compare, rel, rounds_to};
use crate::TestbenchError;
use crate::instrument::{INDICATED_ERROR_OUTPUT, Instrument};
use crate::procedure::block_average::BlockAverageEstimator;
use crate::procedure::drift_filter::DriftFilterEstimator;
use crate::procedure::{Estimator, RunGeometry, Signal};
use crate::spec::RunSpec;

/// The filter time constants of the tables (Table I's).
const TAUS: [f64; 4] = [10.0, 30.0, 600.0, 1800.0];
/// The frequencies of the multi-sine runs (Hz): each a whole number of periods of
/// [`RECORD_S`].
const MULTISINE_HZ: [f64; 6] = [1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0];
/// Record of a multi-sine run (s).
const RECORD_S: f64 = 10_000.0;
/// Settling before the record (s): 10 time constants of the 30-min filter (its transient is
/// then 5e-5 of its start).
const SETTLE_S: f64 = 18_000.0;
/// The averaging times of Figure 15's table (s): the note's 20-s shortest average, 1 min,
/// 10 min (eqs. 10–11's example), 40 min (the inertial reference drift test), 1 hr.
const AVERAGING_S: [f64; 5] = [20.0, 60.0, 600.0, 2400.0, 3600.0];
/// Figure 15's vibration sits at `f·T` = this (a whole number and a half: the worst case of
/// eqs. 10–11, `1 − cos ωT = 2`), and its period is then a whole number of 0.01-s steps.
const FT_FIG15: f64 = 12.5;

fn bad(param: &str, reason: impl Into<String>) -> TestbenchError {
    TestbenchError::InvalidParameter {
        param: param.to_string(),
        reason: reason.into(),
    }
}

/// The spec's diagram linearised as the prediction sees it, on the spec's site.
fn linear(spec: &RunSpec) -> Result<crate::LinearView, TestbenchError> {
    let site = spec.site()?;
    crate::linear_view(spec, &site)
}

/// The transfer from ground channel `ch` (SI) to the indicated error (SI).
fn indicated(
    view: &crate::LinearView,
    ch: usize,
    f_hz: f64,
) -> Result<Complex<f64>, TestbenchError> {
    view.transfer(Signal::IndicatedError, ch, f_hz)
        .ok_or_else(|| bad("indicated_error", "not exported by the diagram"))
}

/// The drift test's digital filter of time constant `tau_s` at the spec's step, as a run uses it.
fn drift_filter(spec: &RunSpec, tau_s: f64, measured_steps: u64) -> DriftFilterEstimator {
    let geometry = RunGeometry {
        step_s: spec.run.step_s,
        warmup_steps: 0,
        measured_steps,
    };
    DriftFilterEstimator::new(tau_s, &geometry, ("1", 1.0))
}

/// Run the spec's diagram (its ground a deterministic `signal`, a stream at one frame per step)
/// for `steps` steps, handing `observe` each step's time and indicated error (SI).
fn run_signal(
    spec: &RunSpec,
    signal: impl Fn(f64, &mut [f64; GROUND_CHANNEL_COUNT]) + Send + 'static,
    steps: u64,
    mut observe: impl FnMut(f64, f64),
) -> Result<(), TestbenchError> {
    let pd = crate::build_diagram(spec, GroundEntry::Stream)?;
    let h = spec.run.step_s;
    let mut sim = pd.simulator(SimOptions {
        step_s: h,
        method: spec.run.integrator.integrator(),
        seed: spec.run.seed,
        t0_s: 0.0,
    })?;
    sim.attach_stream(GROUND_BLOCK, Box::new(SignalStream::new(1.0 / h, signal)))?;
    let out = pd
        .diagram
        .output_index(INDICATED_ERROR_OUTPUT)
        .ok_or_else(|| bad("indicated_error", "not exported by the diagram"))?;
    sim.run_steps(steps, &mut |t: f64, _k: u64, v: &SignalView| {
        observe(t, v.output(out)[0])
    })?;
    Ok(())
}

/// Amplitudes per unit input of the indicated error (`[0]`) and of its drift filters
/// (`[1 + i]` for `taus[i]`) at each of `freqs`, when ground channel `channel` carries
/// `Σ amplitude·sin(2πft)`: projections over `record_s` (whole periods of every frequency) after
/// `settle_s`.
fn multisine(
    spec: &RunSpec,
    channel: usize,
    amplitude: f64,
    freqs: &[f64],
    taus: &[f64],
    settle_s: f64,
    record_s: f64,
) -> Result<Vec<Vec<f64>>, TestbenchError> {
    let h = spec.run.step_s;
    let n_settle = (settle_s / h).round() as u64;
    let n_record = (record_s / h).round() as u64;
    let ws: Vec<f64> = freqs.iter().map(|f| 2.0 * PI * f).collect();
    let signal_ws = ws.clone();
    let mut filters: Vec<DriftFilterEstimator> = taus
        .iter()
        .map(|&tau| drift_filter(spec, tau, n_settle + n_record))
        .collect();
    let n_sig = 1 + taus.len();
    let mut acc = vec![(0.0f64, 0.0f64); n_sig * freqs.len()];
    let mut k = 0u64;
    run_signal(
        spec,
        move |t, fr| fr[channel] = amplitude * signal_ws.iter().map(|w| (w * t).sin()).sum::<f64>(),
        n_settle + n_record,
        |t, x| {
            for f in filters.iter_mut() {
                f.observe(x);
            }
            k += 1;
            if k > n_settle {
                for (j, w) in ws.iter().enumerate() {
                    let (s, c) = (w * t).sin_cos();
                    let a = &mut acc[j];
                    a.0 += x * s;
                    a.1 += x * c;
                    for (i, f) in filters.iter().enumerate() {
                        let a = &mut acc[(1 + i) * freqs.len() + j];
                        let y = f.output();
                        a.0 += y * s;
                        a.1 += y * c;
                    }
                }
            }
        },
    )?;
    let scale = 2.0 / (n_record as f64 * amplitude);
    Ok((0..n_sig)
        .map(|i| {
            (0..freqs.len())
                .map(|j| {
                    let (s, c) = acc[i * freqs.len() + j];
                    scale * s.hypot(c)
                })
                .collect()
        })
        .collect())
}

/// The steady indicated error (SI) after `steps` steps of a constant `value` on `channel`.
fn steady(spec: &RunSpec, channel: usize, value: f64, steps: u64) -> Result<f64, TestbenchError> {
    let mut last = f64::NAN;
    run_signal(
        spec,
        move |_, fr| fr[channel] = value,
        steps,
        |_, x| last = x,
    )?;
    Ok(last)
}

/// The sliding mean over `t_avg_s` of the indicated error for a sine of `amplitude` (rad) at
/// `f_hz` on `channel`, over every start time of `periods` whole periods: `(rms, max |·|)`.
fn sliding_mean(
    spec: &RunSpec,
    channel: usize,
    amplitude: f64,
    f_hz: f64,
    t_avg_s: f64,
    periods: u64,
) -> Result<(f64, f64), TestbenchError> {
    let h = spec.run.step_s;
    let m = (t_avg_s / h).round() as usize;
    let per_period = (1.0 / (f_hz * h)).round() as u64;
    let settle = (10.0 / h).round() as u64; // the gyro's rate loop settles in ~1 s
    let start = settle + m as u64;
    let n = start + periods * per_period;
    // Running sums C_k of the samples, C_k at slot k mod (m + 1): the mean of the last m
    // samples is (C_k − C_{k−m})/m, C_{k−m} at slot (k + 1) mod (m + 1) (overwritten next step).
    let len = m as u64 + 1;
    let mut ring = vec![0.0f64; m + 1];
    let (mut sum, mut k) = (0.0f64, 0u64);
    let (mut sq, mut max, mut count) = (0.0f64, 0.0f64, 0u64);
    let w = 2.0 * PI * f_hz;
    run_signal(
        spec,
        move |t, fr| fr[channel] = amplitude * (w * t).sin(),
        n,
        |_, x| {
            k += 1;
            sum += x;
            ring[(k % len) as usize] = sum;
            if k > start {
                let mean = (sum - ring[((k + 1) % len) as usize]) / m as f64;
                sq += mean * mean;
                max = max.max(mean.abs());
                count += 1;
            }
        },
    )?;
    Ok(((sq / count as f64).sqrt(), max))
}

/// `|T|` in deg/hr per arcsec (1 arcsec/s = 1 deg/hr: the SI ratio rad/s per rad is the same
/// number).
fn deg_hr_per_arcsec(t: Complex<f64>) -> f64 {
    t.norm() * ARCSEC_RAD / DEG_PER_HR_RAD_S
}

/// The rows of Section II's sinusoids and Figures 14, 15 and 19.
///
/// # Errors
/// A run or the linearisation fails (a bug).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let spec = super::table_one_spec()?;
    let view = linear(&spec)?;
    let h = spec.run.step_s;
    let rate = 1.0 / h;
    let mut rows = Vec::new();
    let c_note = EARTH_RATE_COEFF_DEG_PER_HR_PER_ARCSEC;

    // Eq. 7: the Earth-rate pick-up of a tilt at the pole (worst case).
    let per_arcsec = deg_hr_per_arcsec(indicated(&view, TILT_X, 0.0)?);
    let sim = steady(&spec, TILT_X, ARCSEC_RAD, 2000)?.abs() / DEG_PER_HR_RAD_S;
    let eq7_note = "predicted: the linearised diagram's response to tilt about north at f = 0; \
                    simulated: a constant 1-arcsec tilt, 20 s (the rate loop settled); padsim \
                    uses the sidereal 15.041 deg/hr, the note 15";
    rows.push(
        PaperRow::new(
            "eq7/earth-rate-pickup",
            "eq. 7, E_max per arcsec of misalignment",
            "deg/hr per arcsec",
        )
        .paper(7.3e-5)
        .predicted(per_arcsec)
        .simulated(sim)
        .verdict(sig_verdict(per_arcsec, 7.3e-5, 2))
        .note(eq7_note),
    );
    rows.push(
        PaperRow::new(
            "eq7/drift-0.2arcsec",
            "eq. 7, a 0.2-arcsec platform drift",
            "deg/hr",
        )
        .paper(1.5e-5)
        .predicted(0.2 * per_arcsec)
        .simulated(0.2 * sim)
        .verdict(sig_verdict(0.2 * per_arcsec, 1.5e-5, 2))
        .note("0.2 × the row above (the diagram is linear)"),
    );
    // Its accelerometer counterpart: an input axis north, horizontal, tilted about east.
    let mut acc = super::accel::accelerometer_spec()?;
    if let Instrument::Accelerometer(a) = &mut acc.instrument {
        a.input_axis_azimuth_deg = 0.0;
        a.input_axis_elevation_deg = 0.0;
    }
    let acc_view = linear(&acc)?;
    let ug = acc_view
        .transfer(Signal::IndicatedError, TILT_Y, 0.0)
        .ok_or_else(|| bad("indicated_error", "not exported"))?
        .norm()
        * ARCSEC_RAD
        / MICRO_G_M_S2;
    let ug_sim = steady(&acc, TILT_Y, ARCSEC_RAD, 200)?.abs() / MICRO_G_M_S2;
    for (id, src, amount, printed) in [
        (
            "eq38/tilt-1arcsec-accel",
            "Section II, 1 arcsec read as acceleration (text: 5 micro-g)",
            1.0,
            5.0,
        ),
        (
            "eq7/accel-0.2arcsec",
            "Section II, 0.2-arcsec accelerometer misalignment (text: 1 micro-g)",
            0.2,
            1.0,
        ),
    ] {
        rows.push(
            PaperRow::new(id, src, "ug")
                .paper(printed)
                .predicted(amount * ug)
                .simulated(amount * ug_sim)
                .verdict(sig_verdict(amount * ug, printed, 1))
                .note(
                    "an accelerometer with its input axis north, horizontal, on the bare floor, \
                     tilted about east: g·(1 arcsec) = 4.848 µg (NOTES.md: the note rounds to 5); \
                     simulated: a constant tilt, 0.1 s",
                ),
        );
    }

    // The multi-sine runs: tilt about east (the rate about the input axis, eq. 8) and tilt about
    // north (the Earth-rate pick-up), raw and through the four drift filters.
    let amp = ARCSEC_RAD;
    let rate_runs = multisine(&spec, TILT_Y, amp, &MULTISINE_HZ, &TAUS, SETTLE_S, RECORD_S)?;
    let earth_runs = multisine(&spec, TILT_X, amp, &MULTISINE_HZ, &TAUS, SETTLE_S, RECORD_S)?;
    let sim_at = |runs: &[Vec<f64>], i: usize, f: f64| {
        MULTISINE_HZ
            .iter()
            .position(|&x| x == f)
            .map(|j| runs[i][j] * ARCSEC_RAD / DEG_PER_HR_RAD_S)
    };
    let seen = |f: f64| catmull_rom_spectrum(f / rate);
    let sim_note = |pred: f64, sim: Option<f64>, f: f64| match sim {
        Some(s) => format!(
            "; simulated/(predicted·k̂) = {:.6} (k̂ = {:.6}: the 100-Hz stream's interpolation)",
            s / (pred * seen(f)),
            seen(f)
        ),
        None => String::new(),
    };

    // Eq. 8: a 1-arcsec vibration at 0.1 cps about the input axis.
    let f = 0.1;
    let pred = deg_hr_per_arcsec(indicated(&view, TILT_Y, f)?);
    let sim = sim_at(&rate_runs, 0, f);
    rows.push(
        PaperRow::new(
            "eq8/rate-1arcsec-0.1hz",
            "eq. 8, 1 arcsec at 0.1 cps about the input axis",
            "deg/hr",
        )
        .paper(0.628)
        .predicted(pred)
        .simulated_opt(sim)
        .verdict(format!(
            "{} (eq. 8 as printed lost the amplitude a, NOTES.md; {})",
            sig_verdict(pred, 0.628, 3),
            compare(pred, 2.0 * PI * f, 1e-3, "a·2πf")
        ))
        .note(format!(
            "the indicated error's amplitude, tilt about east (the input axis){}",
            sim_note(pred, sim, f)
        )),
    );

    // Eq. 9: 0.001 arcsec above 0.1 cps through a 10-s filter: "about 0.0001 deg/hr".
    let w10 = drift_filter(&spec, 10.0, 1).power_response(f).sqrt();
    let pred = 1e-3 * pred * w10;
    let sim9 = sim_at(&rate_runs, 1, f).map(|s| 1e-3 * s);
    let closed = 1e-3 * 2.0 * PI * f / (1.0 + (2.0 * PI * f * 10.0).powi(2)).sqrt();
    let printed_form = (1e-3 * 2.0 * PI * f / (1.0 + (2.0 * PI * f * 10.0).powi(2))).sqrt();
    rows.push(
        PaperRow::new(
            "eq9/0.001arcsec-0.1hz-tau-10s",
            "eq. 9 / Section II, 0.001 arcsec above 0.1 cps, 10-s filter (text: about 0.0001 deg/hr)",
            "deg/hr",
        )
        .paper(1e-4)
        .predicted(pred)
        .simulated_opt(sim9)
        .verdict(format!(
            "misprint in the note (eq. 9's √ over the whole fraction would give {printed_form:.2e}): \
             corrected value matched ({}; the text's 'about 0.0001' agrees)",
            compare(pred, closed, 1e-3, "|A|·2πf/√(1 + (2πfτ)²)")
        ))
        .note(format!(
            "the 10-s digital filter's output amplitude{}",
            sim_note(pred / 1e-3, sim9.map(|s| s / 1e-3), f)
        )),
    );

    // Figure 14: the filtered error of a 1-arcsec vibration about the input axis.
    for (i, &tau) in TAUS.iter().enumerate() {
        for &f in &MULTISINE_HZ {
            let t = deg_hr_per_arcsec(indicated(&view, TILT_Y, f)?);
            let pred = t * drift_filter(&spec, tau, 1).power_response(f).sqrt();
            let closed = 2.0 * PI * f / (1.0 + (2.0 * PI * f * tau).powi(2)).sqrt();
            let sim = sim_at(&rate_runs, 1 + i, f);
            let mut verdict = compare(pred, closed, 2e-3, "eq. 9 (corrected)");
            if rel(pred, closed).abs() > 2e-3 {
                verdict.push_str(&format!(
                    ": the gyro's 10-Hz rate loop passes {:.4}× the rate at {f} Hz, which eq. 9 \
                     leaves out",
                    t / (2.0 * PI * f)
                ));
            }
            rows.push(
                PaperRow::new(
                    format!("fig14/tau-{tau}s/f-{f:e}hz"),
                    format!("Figure 14, tau = {tau} s, f = {f:e} cps"),
                    "deg/hr per arcsec",
                )
                .predicted(pred)
                .simulated_opt(sim)
                .verdict(verdict)
                .note(format!(
                    "figure lost in the text: no printed value; eq. 9 (corrected): {closed:.4e}{}",
                    sim_note(pred, sim, f)
                )),
            );
        }
    }

    // Figure 19: the worst 1-arcsec (vector) vibration, Earth rate and rate together, through
    // the 10-s filter (the note's 20-s averaging, eq. 52) and the 30-min filter (1-hr averaging,
    // eq. 54). A vibration (x, y) = (ε1 cos ωt, ε2 sin ωt) with ε1² + ε2² = 1 can add the two
    // paths in phase: the worst is √(|T_x|² + |T_y|²).
    let fig19_hz = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0];
    for (tau, i_run, avg) in [(10.0, 1, "20-s"), (1800.0, 4, "1-hr")] {
        for &f in &fig19_hz {
            let tx = deg_hr_per_arcsec(indicated(&view, TILT_X, f)?);
            let ty = deg_hr_per_arcsec(indicated(&view, TILT_Y, f)?);
            let wf = drift_filter(&spec, tau, 1).power_response(f).sqrt();
            let pred = tx.hypot(ty) * wf;
            let sim = sim_at(&earth_runs, i_run, f)
                .zip(sim_at(&rate_runs, i_run, f))
                .map(|(a, b)| a.hypot(b));
            let w = 2.0 * PI * f;
            let asymptote = c_note.max(w) * (1.0f64).min(1.0 / (w * tau));
            // The values eqs. 50-51 print for the 20-s averaging (the 10-s filter).
            let printed = if tau != 10.0 {
                None
            } else if f == 1e-6 {
                Some((7.3e-5, "eq. 50's 7.3e-5"))
            } else if f == 1e-4 {
                Some((2.0 * PI * 1e-4, "eq. 51's 2π·1e-4"))
            } else if f == 1.0 {
                Some((0.1, "eq. 50's 0.1"))
            } else {
                None
            };
            let mut row = PaperRow::new(
                format!("fig19/tau-{tau}s/f-{f:e}hz"),
                format!("Figure 19, {avg} averaging (filter tau = {tau} s), f = {f:e} cps"),
                "deg/hr per arcsec",
            )
            .predicted(pred)
            .simulated_opt(sim);
            let asym = format!(
                "Figure 19's asymptote max(c, 2πf)·min(1, 1/(2πfτ)) × {:.3}",
                pred / asymptote
            );
            row = match printed {
                Some((p, what)) => row.paper(p).verdict(if rounds_to(pred, p, 2) {
                    format!("match {what} to its 2 significant digits ({asym})")
                } else {
                    format!("differs from {what} ({asym})")
                }),
                None => row.verdict(asym),
            };
            rows.push(row.note(format!(
                "Earth-rate path {tx:.4e}, rate path {ty:.4e} deg/hr per arcsec before the filter{}",
                match sim {
                    Some(s) => format!("; simulated/predicted = {:.6}", s / pred),
                    None => String::new(),
                }
            )));
        }
    }
    // The tolerable motions for 1e-5 deg/hr (20-s averaging): 0.14 arcsec below 1 cycle/day
    // (the plateau, 1e-6 Hz) and 0.0001 arcsec above 1 cycle/min (1 Hz).
    for (f, printed, digits, id, src) in [
        (
            1e-6,
            0.14,
            2,
            "section-ii/tolerable-below-1-cycle-per-day",
            "Section II, tolerable motion for 1e-5 deg/hr below 1 cycle/day",
        ),
        (
            1.0,
            1e-4,
            1,
            "section-ii/tolerable-above-1-cycle-per-min",
            "Section II, tolerable motion for 1e-5 deg/hr above 1 cycle/min",
        ),
    ] {
        let tx = deg_hr_per_arcsec(indicated(&view, TILT_X, f)?);
        let ty = deg_hr_per_arcsec(indicated(&view, TILT_Y, f)?);
        let e = tx.hypot(ty) * drift_filter(&spec, 10.0, 1).power_response(f).sqrt();
        rows.push(
            PaperRow::new(id, src, "arcsec")
                .paper(printed)
                .predicted(1e-5 / e)
                .verdict(sig_verdict(1e-5 / e, printed, digits))
                .note(format!(
                    "1e-5 deg/hr over the worst-vector error per arcsec at {f:e} Hz, 10-s filter"
                )),
        );
    }

    // Eqs. 10-11 and Figure 15: the block average of the rate of a 1-arcsec vibration about the
    // input axis, at f·T = 12.5 (its worst frequency), over every start time.
    for &t_avg in &AVERAGING_S {
        let f = FT_FIG15 / t_avg;
        let geometry = RunGeometry {
            step_s: h,
            warmup_steps: 0,
            measured_steps: 1,
        };
        let w = BlockAverageEstimator::new(t_avg, &geometry, ("1", 1.0))
            .weight(f)
            .ok_or_else(|| bad("block-average", "no weight"))?;
        let a = deg_hr_per_arcsec(indicated(&view, TILT_Y, f)?);
        let (rms, max) = (a * (w / 2.0).sqrt(), a * w.sqrt());
        let (sim_rms, sim_max) = sliding_mean(&spec, TILT_Y, ARCSEC_RAD, f, t_avg, 4)?;
        let (sim_rms, sim_max) = (sim_rms / DEG_PER_HR_RAD_S, sim_max / DEG_PER_HR_RAD_S);
        let eq10 = 2.0 / t_avg;
        let eq11 = (1.0 - (2.0 * PI * f * t_avg).cos()).sqrt() / t_avg;
        for (kind, pred, sim, closed, eq, form, printed) in [
            ("max", max, sim_max, eq10, "eq. 10", "2a/T", 0.0032),
            (
                "rms",
                rms,
                sim_rms,
                eq11,
                "eq. 11",
                "a√(1 − cos ωT)/T",
                0.0023,
            ),
        ] {
            let mut fit = compare(pred, closed, 1e-3, &format!("{eq}, {form}"));
            if rel(pred, closed).abs() > 1e-3 {
                fit.push_str(&format!(
                    ": the gyro's rate loop passes {:.4}× the rate at {f:.3} Hz, which {eq} leaves out",
                    a / (2.0 * PI * f)
                ));
            }
            let id = if t_avg == 600.0 {
                format!("{}/T-600s", eq.replace(". ", "").replace(' ', ""))
            } else {
                format!("fig15/T-{t_avg}s/{kind}")
            };
            let mut row = PaperRow::new(
                id,
                if t_avg == 600.0 {
                    format!("{eq} ({kind}, text: {printed} deg/hr), 1 arcsec, T = 10 min")
                } else {
                    format!("Figure 15, {kind}, 1 arcsec, T = {t_avg} s")
                },
                "deg/hr",
            )
            .predicted(pred)
            .simulated(sim);
            row = if t_avg == 600.0 {
                row.paper(printed).verdict(if rounds_to(pred, printed, 2) {
                    format!("match to the note's 2 significant digits ({fit})")
                } else {
                    format!(
                        "within {:.0} % of the note's {printed}, its last digit off ({eq} gives \
                         {closed:.3e}; not listed in NOTES.md); {fit}",
                        (100.0 * rel(pred, printed).abs()).ceil()
                    )
                })
            } else {
                row.verdict(format!("figure lost in the text: no printed value; {fit}"))
            };
            rows.push(row.note(format!(
                "vibration at f = {f:.5} Hz (f·T = 12.5, the worst: 1 − cos ωT = 2); simulated: \
                 the mean over T from every start time of 4 periods; simulated/predicted = {:.6}",
                sim / pred
            )));
        }
    }

    // The gyro's g-sensitivity (Section II, Section III): 0.1 deg/hr/g along the input axis.
    let mut g_spec = spec.clone();
    if let Instrument::Gyro(g) = &mut g_spec.instrument {
        g.sensor.g_sensitivity_ia_deg_per_hr_per_g = 0.1;
    }
    let g_view = linear(&g_spec)?;
    let f = 1.0;
    let per_g = indicated(&g_view, ACCEL_Y, f)?.norm() * STANDARD_GRAVITY_M_S2 / DEG_PER_HR_RAD_S
        * drift_filter(&g_spec, 10.0, 1).power_response(f).sqrt();
    let amp_g = 0.01;
    let sim_g = multisine(
        &g_spec,
        ACCEL_Y,
        amp_g * STANDARD_GRAVITY_M_S2,
        &[f],
        &[10.0],
        100.0,
        10.0,
    )?[1][0]
        * STANDARD_GRAVITY_M_S2
        / DEG_PER_HR_RAD_S;
    rows.push(
        PaperRow::new(
            "section-ii/gyro-0.01g-1hz-tau-10s",
            "Section II, 0.01 g at 1 cps, 0.1 deg/hr/g, 10-s filter (text: 0.00002 deg/hr)",
            "deg/hr",
        )
        .paper(2e-5)
        .predicted(amp_g * per_g)
        .simulated(amp_g * sim_g)
        .verdict(sig_verdict(amp_g * per_g, 2e-5, 1))
        .note("the gyro with 0.1 deg/hr/g along its input axis (east), a 0.01-g east acceleration at 1 Hz, the 10-s filter's output amplitude"),
    );
    let needed = 1e-4 / per_g * 1e6;
    rows.push(
        PaperRow::new(
            "section-iii/gyro-accel-for-0.1-millideg-hr",
            "Section III, acceleration at 1 cps for 0.1 millideg/hr (0.1 deg/hr/g, 10-s filter)",
            "ug",
        )
        .paper(5000.0)
        .predicted(needed)
        .simulated(1e-4 / sim_g * 1e6)
        .verdict(if rel(needed, 63_000.0).abs() < 0.02 {
            "misprint in the note: corrected value matched (NOTES.md: about 63,000 µg)".to_string()
        } else {
            format!("differs from NOTES.md's 63,000 ({needed:.0})")
        })
        .note(format!(
            "1e-4 deg/hr over the row above's error per g; the note's own reasoning \
             (0.1 deg/hr/g through 1/√(1 + (2πfτ)²)) gives {:.0} µg; padsim's gyro rate loop \
             passes {:.4}× the rate at 1 Hz",
            1e-4 / 0.1 * (1.0 + (2.0 * PI * 10.0f64).powi(2)).sqrt() * 1e6,
            indicated(&view, TILT_Y, 1.0)?.norm() / (2.0 * PI)
        )),
    );
    Ok(rows)
}

/// `match to the note's N significant digits` or how far off.
fn sig_verdict(value: f64, printed: f64, digits: i32) -> String {
    if rounds_to(value, printed, digits) {
        format!(
            "match to the note's {digits} significant digit{}",
            if digits == 1 { "" } else { "s" }
        )
    } else {
        format!(
            "differs from the note's {printed} by {:+.1} %",
            100.0 * rel(value, printed)
        )
    }
}
