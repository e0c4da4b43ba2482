//! The accelerometer study of Section III (eqs. 71–75) on `scenarios/accelerometer-bias.toml`
//! (an accelerometer with its input axis up on the bare floor of the reference site, averaged
//! over blocks of T = 5 s and 50 s), eq. 62's bound, and Section I's averaging example.

use std::f64::consts::PI;

use padsim_spectra::reference::{
    angular_upper_bound, averaging_error_mean_square, weinstock_accel,
};
use padsim_spectra::{PiecewiseLogLog, Psd, SignalUnit};

use super::{PaperRow, compare, rounds_to, run_note, scenario};
use crate::TestbenchError;
use crate::procedure::{BlockAverageParams, Procedure, ThresholdParams};
use crate::spec::RunSpec;

/// The shipped scenario of the accelerometer bias test.
const ACCEL_TOML: &str = include_str!("../../../../scenarios/accelerometer-bias.toml");

/// Measured time of the accelerometer run (s): 128 blocks of the longer average (50 s).
pub const MEASURED_S: f64 = 6400.0;

/// The accelerometer bias test's scenario (`scenarios/accelerometer-bias.toml`), as shipped.
///
/// # Errors
/// The shipped file does not parse (a bug).
pub fn accelerometer_spec() -> Result<RunSpec, TestbenchError> {
    scenario("accelerometer-bias.toml", ACCEL_TOML)
}

/// Rows: eq. 71's mean square, rms and 3–25 Hz band; eq. 73's averaging errors (T = 5 s, 50 s);
/// eq. 62's bound at 3 Hz; Section I's 10-s average of 100 µg at 1 and 50 cps.
///
/// # Errors
/// The run fails (a bug).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let mut spec = accelerometer_spec()?;
    spec.run.duration_s = spec.run.warmup_s + MEASURED_S;
    // The scenario's block averages, and the threshold test's rms of the instrument's input
    // (the vertical acceleration the instrument sees, before its 1-ms lag).
    spec.procedure = vec![
        Procedure::BlockAverage(BlockAverageParams {
            averaging_times_s: vec![5.0, 50.0],
        }),
        Procedure::AccelThreshold(ThresholdParams {}),
    ];
    let report = crate::run(&spec)?;
    let metric = |name: &str| {
        report
            .metric(name)
            .ok_or_else(|| TestbenchError::InvalidParameter {
                param: format!("metric `{name}`"),
                reason: "missing from the accelerometer run's report".into(),
            })
    };
    let full = |name: &str| {
        report
            .prediction(&format!("{name}/ground_full_spectrum"))
            .map(|p| p.value)
    };
    let measured = report.metadata.measured_s;
    let a = weinstock_accel();
    let mut rows = Vec::new();

    // Eq. 71: the mean square and rms of the reference translational spectrum.
    let ms = a.band_integral(0.0, f64::INFINITY);
    let input = metric("accel-threshold/input_rms")?;
    rows.push(
        PaperRow::new("eq71/mean-square", "eq. 71, total", "1e-8 g^2")
            .paper(34.0)
            .predicted(ms * 1e8)
            .simulated(input.simulated.powi(2) * 1e-4)
            .verdict(if rounds_to(ms * 1e8, 34.0, 2) {
                "match to the note's 2 significant digits (its terms sum to 33.85, exactly 33.62)"
            } else {
                "differs from the note's 34"
            })
            .note(format!(
                "predicted: the eq. 71 model's exact integral; simulated: the square of the \
                 instrument input's rms over a {measured:.0}-s run ({})",
                run_note(input.simulated, input.std_error, input.predicted)
            )),
    );
    rows.push(
        PaperRow::new("eq71/rms", "eq. 71, rms (text: about 580 micro-g)", "ug")
            .paper(580.0)
            .predicted(ms.sqrt() * 1e6)
            .simulated(input.simulated)
            .verdict(if rounds_to(ms.sqrt() * 1e6, 580.0, 2) {
                "match to the note's 2 significant digits"
            } else {
                "differs from the note's 580"
            })
            .note(format!(
                "simulated: the rms about the run mean of the vertical acceleration (ground stream \
                 to 200 Hz); {}",
                run_note(input.simulated, input.std_error, input.predicted)
            )),
    );
    let band = a.band_integral(3.0, 25.0).sqrt() * 1e6;
    rows.push(
        PaperRow::new(
            "eq71/rms-3-25hz",
            "Section III, 3-25 cps (text: approximately 470 micro-g)",
            "ug",
        )
        .paper(470.0)
        .predicted(band)
        .verdict(if rounds_to(band, 470.0, 2) {
            "match to the note's 2 significant digits"
        } else {
            "differs from the note's 470"
        })
        .note("the eq. 71 model's exact band integral"),
    );

    // Eq. 73 (corrected, exact) against the note's eq. 74-75 approximations.
    for (t, printed) in [(5.0, 3.5), (50.0, 0.35)] {
        let exact = averaging_error_mean_square(&a, t)
            .map_err(|e| TestbenchError::InvalidParameter {
                param: "averaging_time_s".into(),
                reason: e.to_string(),
            })?
            .sqrt()
            * 1e6;
        let name = format!("block-average/T_{t}s");
        let m = metric(&name)?;
        let instrument = full(&name);
        rows.push(
            PaperRow::new(
                format!("eq73/T-{t}s"),
                format!("eqs. 73-75, average over T = {t} s"),
                "ug",
            )
            .paper(printed)
            .predicted(exact)
            .simulated(m.simulated)
            .verdict(if rounds_to(exact, printed, 2) {
                "match to the note's 2 significant digits (eq. 74 misprinted, NOTES.md; eq. 75 \
                 approximates, the exact eq. 73 is given)"
                    .to_string()
            } else {
                format!("differs from the note's {printed}")
            })
            .note(format!(
                "predicted: exact eq. 73 of the eq. 71 model (an ideal instrument, continuous \
                 average); through padsim's accelerometer (1-ms lag, samples every 0.5 ms) over \
                 the whole spectrum: {}; a {measured:.0}-s run: {}",
                instrument.map_or("-".into(), |v| format!("{v:.4}")),
                run_note(m.simulated, m.std_error, m.predicted)
            )),
        );
    }

    // Eq. 62: the upper bound of eq. 59 at 3 Hz for the flat 1e-8 g²/Hz the note uses.
    let flat = PiecewiseLogLog::new("flat-1e-8", SignalUnit::g(), &[(1.0, 1e-8)], 0.0, 0.0)
        .map_err(|e| TestbenchError::InvalidParameter {
            param: "eq. 62 spectrum".into(),
            reason: e.to_string(),
        })?;
    let bound = angular_upper_bound(&flat).value(3.0);
    rows.push(
        PaperRow::new(
            "eq62/upper-bound-3hz",
            "eq. 62, angular bound at 3 cps",
            "arcsec^2/Hz",
        )
        .paper(2.06)
        .predicted(bound)
        .verdict(format!(
            "misprint in the note: corrected value matched ({})",
            compare(bound, 20.07, 1e-3, "NOTES.md's 20.07")
        ))
        .note("eq. 59, 1e12·Φaa/(6.15·f⁴) with Φaa = 1e-8 g²/Hz: 1e4/(6.15·81)"),
    );

    // Section I: a 100-µg acceleration averaged for 10 s, at 1 and 50 cps: the largest error
    // of a block mean (eq. 44a, |A|/(πfT), the block not a whole number of periods).
    for (f, printed, corrected, digits, tag) in [
        (1.0, 32.0, 3.18, 3, "1cps"),
        (50.0, 0.64, 0.064, 2, "50cps"),
    ] {
        let v = 100.0 / (PI * f * 10.0);
        rows.push(
            PaperRow::new(
                format!("section-i/average-100ug-{tag}"),
                format!("Section I, 100 micro-g at {f} cps averaged 10 s"),
                "ug",
            )
            .paper(printed)
            .predicted(v)
            .verdict(if rounds_to(v, corrected, digits) {
                format!(
                    "misprint in the note (a factor 10): corrected value matched (NOTES.md: {corrected})"
                )
            } else {
                format!("differs from NOTES.md's {corrected}")
            })
            .note(
                "eq. 44a, |A|/(πfT), a closed form: the largest mean of a sinusoid over a block \
                 that is not a whole number of its periods (the envelope of the block average's \
                 weight sin²(πfT)/(πfT)²)",
            ),
        );
    }
    Ok(rows)
}
