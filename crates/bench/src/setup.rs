//! What the bench runs: its two test setups (the gyro under the drift test and the platform
//! error, the accelerometer under the block average), their run lengths ([`Length`]), the one
//! seed, and each design's part taken from its shipped scenario (`scenarios/<design>.toml`),
//! with `--set` overrides ([`Override`]) applied to that scenario before it is loaded.

use std::path::{Path, PathBuf};

use padsim_platforms::Design;
use padsim_scenario::doc::Doc;
use padsim_scenario::{KeyPath, ScenarioError};
use padsim_testbench::{Instrument, Procedure, RunSettings, RunSpec, SiteSpec};
use serde::{Deserialize, Serialize};

use crate::BenchError;

/// The one seed of every run: every design, under either instrument, sees the same ground
/// realisation (and each control sensor's noise its own stream, `(seed, block name)`).
pub const SEED: u64 = 1;

/// The gyro setup: the gyro under test with its input axis east (its defaults: τ = 0.2 s,
/// h = 330, every error term off, so it reads what the platform adds), the platform error
/// angle and the note's four drift-test filters (Table I's columns).
const GYRO_SETUP: &str = r#"
[instrument]
name = "gyro"
params = { input_axis_azimuth_deg = 90.0, input_axis_elevation_deg = 0.0 }

[[procedure]]
name = "platform-error"

[[procedure]]
name = "gyro-drift-filter"
params = { time_constants_s = [10.0, 30.0, 600.0, 1800.0] }
"#;

/// The short bench's gyro setup: the filters a one-hour run can settle and hold (10 s, 30 s).
const GYRO_SETUP_SHORT: &str = r#"
[instrument]
name = "gyro"
params = { input_axis_azimuth_deg = 90.0, input_axis_elevation_deg = 0.0 }

[[procedure]]
name = "platform-error"

[[procedure]]
name = "gyro-drift-filter"
params = { time_constants_s = [10.0, 30.0] }
"#;

/// The accelerometer setup: an accelerometer with its input axis horizontal, north, so that it
/// reads what a bias test suffers from — the platform's tilt about east times g (the note,
/// Section IV: "the major problem in bias measurement of accelerometers is angular motions
/// relative to gravity") plus the platform's own horizontal acceleration — averaged over
/// blocks of T = 5 s and 50 s (eqs. 72–75). Its error terms are off; its time constant is
/// 0.02 s (an 8-Hz bandwidth), the shortest round value RK4 places within 0.11 % at the
/// designs' 0.01-s step (`sensors`' 1 ms would need a step of 1e-3 s).
const ACCEL_SETUP: &str = r#"
[instrument]
name = "accelerometer"
[instrument.params]
input_axis_azimuth_deg = 0.0
input_axis_elevation_deg = 0.0
[instrument.params.sensor]
time_constant_s = 0.02
scale_factor_error_ppm = 0.0
bias_ug = 0.0
vrw_ug_per_sqrt_hz = 0.0
bias_instability_ug = 0.0
threshold_ug = 0.0

[[procedure]]
name = "block-average"
params = { averaging_times_s = [5.0, 50.0] }
"#;

/// The warm-up of every run but the full bench's gyro run (s): the designs' slowest closed
/// loops settle in it. The slowest are the accelerometer erection loops of `nortronics-blend`
/// and `gyro-accel-servo`: for the blend, `s² + K_a(s + ω_i) = 0` with `K_a = 2π·0.0015` 1/s
/// and `ω_i = K_a/4` is a double root at `−K_a/2` (time constant 212 s), whose transient
/// `(t/212)·e^{−t/212}` is 1e-5 of its start after 3000 s (0.17 after 600 s: the platform
/// starts level on a tilted ground, and a 600-s warm-up leaves δ 7 % above its prediction).
pub const SETTLING_S: f64 = 3_000.0;

/// An instrument and the procedures reducing its run (a fragment of a scenario).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestSetup {
    /// The instrument under test.
    pub instrument: Instrument,
    /// The procedures.
    pub procedure: Vec<Procedure>,
}

/// One of the bench's two runs per design: its setup and length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// What it measures: `gyro` or `accelerometer` (the instrument's name).
    pub label: String,
    /// Simulated time, warm-up included (s).
    pub duration_s: f64,
    /// Warm-up (s).
    pub warmup_s: f64,
    /// The instrument and procedures.
    pub setup: TestSetup,
}

/// The bench's length: its run lengths and procedures, and the section of the baseline file
/// it is compared with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Length {
    /// The whole bench (a few minutes): the gyro run 12 h (9000 s of warm-up, five time
    /// constants of the 30-min filter; 34 200 s measured, 19 of them), the accelerometer run
    /// 13 800 s ([`SETTLING_S`] of warm-up; 216 blocks of 50 s).
    Full,
    /// The shortened bench CI runs (well under a minute): [`SETTLING_S`] of warm-up in both
    /// runs, then 1000 s of the gyro (33 time constants of its slowest filter: the drift test
    /// at τ = 10 s and 30 s only — the 10-min and 30-min filters need 4.5 h and 7.5 h of run)
    /// and 3300 s of the accelerometer (66 blocks of 50 s; the block average's minimum is 64).
    Short,
}

impl Length {
    /// The baseline section's name (`full`, `short`).
    pub fn section(self) -> &'static str {
        match self {
            Length::Full => "full",
            Length::Short => "short",
        }
    }

    /// The two runs of each design, gyro first.
    pub fn runs(self) -> Vec<RunRecord> {
        let setup = |text: &str| -> TestSetup {
            toml::from_str(text).unwrap_or_else(|e| panic!("the bench's own setup: {e}"))
        };
        match self {
            Length::Full => vec![
                RunRecord {
                    label: "gyro".into(),
                    duration_s: 43_200.0,
                    warmup_s: 9_000.0,
                    setup: setup(GYRO_SETUP),
                },
                RunRecord {
                    label: "accelerometer".into(),
                    duration_s: 13_800.0,
                    warmup_s: SETTLING_S,
                    setup: setup(ACCEL_SETUP),
                },
            ],
            Length::Short => vec![
                RunRecord {
                    label: "gyro".into(),
                    duration_s: 4_000.0,
                    warmup_s: SETTLING_S,
                    setup: setup(GYRO_SETUP_SHORT),
                },
                RunRecord {
                    label: "accelerometer".into(),
                    duration_s: 6_300.0,
                    warmup_s: SETTLING_S,
                    setup: setup(ACCEL_SETUP),
                },
            ],
        }
    }
}

/// A `--set DESIGN:KEY=VALUE`: the value of a scenario key in one design's shipped scenario,
/// set before the scenario is loaded (so every check of a scenario applies to it).
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The design whose scenario is changed.
    pub design: String,
    /// The dotted key path, e.g. `platform.params.loop_gain_per_s`.
    pub key: String,
    /// The value, as TOML (`0.05`, `"rk4"`, `{ natural_freq_hz = 2.0 }`).
    pub value: String,
    /// The argument as given (for messages).
    pub arg: String,
}

/// The keys of a design's scenario the bench takes: the design and its numerics. Everything
/// else (site, instrument, procedures, duration, seed) is the bench's own.
const TAKEN_RUN_KEYS: [&str; 4] = [
    "run.step_s",
    "run.integrator",
    "run.ground_rate_hz",
    "run.max_pole_error",
];

impl Override {
    /// Parses `DESIGN:KEY=VALUE`.
    ///
    /// # Errors
    /// [`BenchError::Override`], naming the argument and what was expected: a missing `:` or
    /// `=`, an unknown design (listing the registered ones), a key the bench does not take
    /// from a scenario, a value that is not TOML.
    pub fn parse(arg: &str) -> Result<Override, BenchError> {
        let bad = |reason: String| BenchError::Override {
            arg: arg.to_string(),
            reason,
        };
        let (design, rest) = arg.split_once(':').ok_or_else(|| {
            bad("expected DESIGN:KEY=VALUE, e.g. mit-level-vial:platform.params.loop_gain_per_s=0.05 (no `:`)".into())
        })?;
        let (key, value) = rest
            .split_once('=')
            .ok_or_else(|| bad("expected DESIGN:KEY=VALUE (no `=` after the key)".into()))?;
        let (design, key, value) = (design.trim(), key.trim(), value.trim());
        Design::named(design).map_err(|e| bad(e.to_string()))?;
        if !(key.starts_with("platform.") || TAKEN_RUN_KEYS.contains(&key)) {
            return Err(bad(format!(
                "the bench takes only the design (`platform.…`) and its numerics ({}) from a \
                 design's scenario, not `{key}`",
                TAKEN_RUN_KEYS.map(|k| format!("`{k}`")).join(", ")
            )));
        }
        if key == "platform.name" {
            return Err(bad(
                "`platform.name` is the design itself: name another design instead".into(),
            ));
        }
        parse_value(value).map_err(bad)?;
        Ok(Override {
            design: design.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            arg: arg.to_string(),
        })
    }
}

/// A TOML value written alone (`0.05`, `[1.0, 2.0]`, `{ a = 1 }`) as a [`Doc`].
fn parse_value(value: &str) -> Result<Doc, String> {
    let mut doc: Doc = toml::from_str(&format!("value = {value}")).map_err(|e| {
        format!(
            "`{value}` is not a TOML value ({})",
            one_line(&e.to_string())
        )
    })?;
    doc.remove("value")
        .ok_or_else(|| format!("`{value}` is not a TOML value"))
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// What the bench takes from a design's shipped scenario: the design with its parameters and
/// the run's numerics (step, integrator, ground rate, accuracy guard).
#[derive(Clone, Debug, PartialEq)]
pub struct DesignSetup {
    /// The scenario file it came from.
    pub scenario: PathBuf,
    /// The design and its parameters.
    pub design: Design,
    /// The run settings (only the numerics are used).
    pub run: RunSettings,
}

/// The shipped scenario of design `name` (`dir/<name>.toml`), loaded and checked with
/// `overrides` (those for this design) applied first.
///
/// # Errors
/// The scenario's own error (file, line, key); an override's, naming the `--set` argument; a
/// scenario whose `[platform]` is another design.
pub fn design_setup(
    dir: &Path,
    name: &str,
    overrides: &[Override],
) -> Result<DesignSetup, BenchError> {
    let path = dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => BenchError::MissingScenario {
            design: name.to_string(),
            path: path.clone(),
        },
        _ => BenchError::Scenario(ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }),
    })?;
    let mine: Vec<&Override> = overrides.iter().filter(|o| o.design == name).collect();
    let spec = if mine.is_empty() {
        padsim_scenario::parse(&text, &path)
            .map_err(BenchError::Scenario)?
            .spec
    } else {
        // The shipped scenario must load as it is (its errors at its own lines) before it is
        // changed.
        padsim_scenario::parse(&text, &path).map_err(BenchError::Scenario)?;
        let args = mine
            .iter()
            .map(|o| o.arg.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        let failed = |reason: String| BenchError::Override {
            arg: args.clone(),
            reason,
        };
        let mut doc: Doc = toml::from_str(&text).map_err(|e| failed(one_line(&e.to_string())))?;
        for o in &mine {
            let value = parse_value(&o.value).map_err(&failed)?;
            doc.set(&KeyPath::parse(&o.key), value).map_err(&failed)?;
        }
        let changed = toml::to_string(&doc)
            .map_err(|e| failed(format!("cannot write the changed scenario: {e}")))?;
        padsim_scenario::parse(&changed, &path)
            .map_err(|e| {
                let reason = match &e {
                    ScenarioError::At(l) => match &l.key {
                        Some(k) => format!("{k}: {}", l.message),
                        None => l.message.clone(),
                    },
                    other => other.to_string(),
                };
                failed(format!("{} with it: {reason}", path.display()))
            })?
            .spec
    };
    if spec.platform.name() != name {
        return Err(BenchError::WrongDesign {
            path,
            design: name.to_string(),
            found: spec.platform.name().to_string(),
        });
    }
    Ok(DesignSetup {
        scenario: path,
        design: spec.platform,
        run: spec.run,
    })
}

/// The run spec of `design` under `run`: the design and its numerics from its scenario, the
/// bench's site (the reference site at 42.4° N), length, seed and setup.
pub fn run_spec(design: &DesignSetup, run: &RunRecord) -> RunSpec {
    RunSpec {
        run: RunSettings {
            duration_s: run.duration_s,
            warmup_s: run.warmup_s,
            seed: SEED,
            sources: Vec::new(),
            ..design.run.clone()
        },
        site: SiteSpec::default(),
        platform: design.design.clone(),
        compare: Vec::new(),
        instrument: run.setup.instrument.clone(),
        procedure: run.setup.procedure.clone(),
        ..RunSpec::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_setups_parse_and_check_at_the_designs_step() {
        for length in [Length::Full, Length::Short] {
            for r in length.runs() {
                let d = DesignSetup {
                    scenario: PathBuf::from("x.toml"),
                    design: Design::default(),
                    run: RunSettings::default(),
                };
                let spec = run_spec(&d, &r);
                padsim_testbench::check_before_run(&spec)
                    .unwrap_or_else(|e| panic!("{length:?} {}: {e}", r.label));
            }
        }
    }

    #[test]
    fn overrides_name_what_is_wrong() {
        let ok = Override::parse("mit-level-vial:platform.params.loop_gain_per_s=0.05").unwrap();
        assert_eq!(ok.key, "platform.params.loop_gain_per_s");
        assert_eq!(ok.value, "0.05");
        for (arg, want) in [
            ("mit-level-vial", "no `:`"),
            ("mit-level-vial:platform.params.x", "no `=`"),
            ("no-such:platform.params.x=1", "unknown"),
            ("mit-level-vial:run.duration_s=1", "not `run.duration_s`"),
            (
                "mit-level-vial:platform.name=\"bare-floor\"",
                "the design itself",
            ),
            (
                "mit-level-vial:platform.params.loop_gain_per_s=0.0.1",
                "not a TOML value",
            ),
        ] {
            let e = Override::parse(arg).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--set {arg}: ")), "{e}");
            assert!(e.contains(want), "{arg}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }
}
