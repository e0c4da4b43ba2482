//! The corpus of broken scenarios (`tests/scenarios/broken/`), and files that are not
//! scenarios at all, through the real binary: `padsim validate FILE` must fail with exactly one
//! line on stderr that names the file, the line and column, the key path and what is wrong —
//! and never panic or hang.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CORPUS: &str = "tests/scenarios/broken";

/// `(file in the corpus, the error's start after "error: FILE:", fragments it must contain)`.
/// The start is `LINE:COL: KEY.PATH: ` (or the file-level message); the fragments say what was
/// expected and found.
const CASES: &[(&str, &str, &[&str])] = &[
    (
        "misspelt_key.toml",
        "3:1: run.duraton_s: unknown key, expected one of `duration_s`",
        &["; did you mean `duration_s`?"],
    ),
    (
        "misspelt_table.toml",
        "1:2: sit: unknown key, expected one of `run`, `site`",
        &["; did you mean `site`?"],
    ),
    (
        "misspelt_design_param.toml",
        "5:1: platform.params.loop_gain_per_sec: unknown key",
        &["`loop_gain_per_s`", "; did you mean `loop_gain_per_s`?"],
    ),
    (
        "wrong_type.toml",
        "2:10: run.step_s: expected a number, found string \"fast\"",
        &[],
    ),
    (
        "table_as_number.toml",
        "1:7: run: expected a table, found integer `5`",
        &[],
    ),
    (
        "negative_step.toml",
        "2:1: run.step_s: must be finite and > 0 (s), got -0.01",
        &[],
    ),
    (
        "nan_step.toml",
        "2:1: run.step_s: must be finite and > 0 (s), got NaN",
        &[],
    ),
    (
        "infinite_duration.toml",
        "2:1: run.duration_s: must be finite",
        &["got inf"],
    ),
    (
        "latitude_out_of_range.toml",
        "3:1: site.latitude_deg: must be in [-90, 90] (deg), got 91",
        &[],
    ),
    (
        "negative_seed.toml",
        "2:8: run.seed: expected a non-negative integer, found integer `-1`",
        &[],
    ),
    (
        "fractional_seed.toml",
        "2:8: run.seed: expected a non-negative integer, found float `1.5`",
        &[],
    ),
    (
        "huge_number.toml",
        "2:10: run.step_s: expected a number a 64-bit float can hold",
        &["overflows"],
    ),
    (
        "unknown_integrator.toml",
        "2:14: run.integrator: unknown name `rk45`, expected `rk4` or `euler`",
        &["; did you mean `rk4`?"],
    ),
    (
        "unknown_design.toml",
        "2:8: platform.name: unknown name `mit-level-vail`, expected ",
        &["`bare-floor`", "; did you mean `mit-level-vial`?"],
    ),
    (
        "unknown_compare.toml",
        "5:8: compare[0].name: unknown name `bare-flor`",
        &["; did you mean `bare-floor`?"],
    ),
    (
        "unknown_instrument.toml",
        "2:8: instrument.name: unknown name `gyroscope`",
        &["`accelerometer`", "; did you mean `gyro`?"],
    ),
    (
        "unknown_procedure.toml",
        "5:8: procedure[1].name: unknown name `allan-deviaton`",
        &["`block-average`", "; did you mean `allan-deviation`?"],
    ),
    (
        "unknown_psd.toml",
        "2:1: site.channels.accel_x.psd: unknown PSD `weinstock-acel`, expected one of `",
        &["`nlnm`", "; did you mean `weinstock-accel`?"],
    ),
    (
        "unknown_channel.toml",
        "1:16: site.channels.accel_w: unknown key, expected one of `accel_x`",
        &["`azimuth_z`", "; did you mean `accel_"],
    ),
    (
        "missing_table_file.toml",
        "5:1: site.channels.tilt_x.table: PSD table file ",
        &[
            "no-such-tilt.csv not found",
            "relative to the scenario file's directory",
        ],
    ),
    (
        "two_sources.toml",
        "1:1: site.channels.accel_z: needs exactly one of `psd`, `table` or `off = true`",
        &[],
    ),
    (
        "missing_name.toml",
        "1:2: platform: missing key `name` (a named table is `name`, then optional `params`)",
        &[],
    ),
    (
        "unknown_top_level_key.toml",
        "1:1: steps: unknown key, expected one of `run`",
        &["; did you mean `site`?"],
    ),
    (
        "empty.toml",
        " empty scenario: write at least one table, e.g. [run]",
        &[],
    ),
    (
        "comments_only.toml",
        " empty scenario: write at least one table, e.g. [run]",
        &[],
    ),
    (
        "syntax_error.toml",
        "1:5: invalid TOML: unclosed table, expected `]`",
        &[],
    ),
    (
        "duplicate_key.toml",
        "3:1: ",
        &["invalid TOML", "duplicate"],
    ),
    (
        "procedure_as_table.toml",
        "1:1: procedure: expected an array, found table",
        &[],
    ),
    (
        "duration_below_warmup.toml",
        "2:1: run.duration_s: must be finite and exceed warmup_s = 600 s",
        &["got 100"],
    ),
    (
        "log_longer_than_mcap.toml",
        "2:1: run.duration_s: 10000000 s is 115.7 days of log time",
        &["0.9·2^53 ns", "log.time_scale >= 2"],
    ),
    (
        "log_unknown_topic.toml",
        "1:1: log.channels.\"/platform/error_angel\": is not a topic",
        &["/platform/error_angle"],
    ),
    (
        "step_longer_than_ground_interval.toml",
        "2:1: run.step_s: 0.02 s is longer than the ground stream's interval",
        &[],
    ),
    (
        "inaccurate_step.toml",
        "3:1: run.step_s: ",
        &["0.03", "max_pole_error"],
    ),
    (
        "vial_time_constant_negative.toml",
        "4:1: platform.params.vial.time_constant_s: design `mit-level-vial`: invalid parameter `time_constant_s`",
        &["got -1"],
    ),
    (
        "unstable_loop_gain.toml",
        "4:1: platform.params.loop_gain_per_s: design `mit-level-vial`: parameter `loop_gain_per_s` 5 1/s makes the loop unstable",
        &["must be < 0.433333 1/s"],
    ),
    (
        "unstable_pendulum_gain.toml",
        "4:1: platform.params.loop_gain_per_s: design `pendulum-controlled`: parameter `loop_gain_per_s` 8 1/s makes the loop unstable",
        &[
            "poles 0.0415+1.5769i, 0.0415-1.5769i 1/s",
            "must be < 6.299978 1/s",
        ],
    ),
    (
        "transition_above_gyro_bandwidth.toml",
        "4:1: platform.params.transition_freq_hz: design `nortronics-blend`: parameter `transition_freq_hz` 3 Hz is not below the gyro loop's bandwidth",
        &["servo_bandwidth_hz = 2 Hz"],
    ),
    (
        "misspelt_control_gyro_key.toml",
        "4:1: platform.params.gyro.time_constant: unknown key",
        &["`time_constant_s`", "; did you mean `time_constant_s`?"],
    ),
    (
        "gyro_time_constant_negative.toml",
        "4:1: instrument.params.sensor.time_constant_s: invalid parameter `time_constant_s` of RateIntegratingGyro",
        &["got -1"],
    ),
    (
        "negative_filter_time_constant.toml",
        "3:38: procedure[0].params.time_constants_s[1]: must be finite and > 0 (s), got -1",
        &[],
    ),
    (
        "procedure_needs_accelerometer.toml",
        "2:1: procedure[0].name: `accel-threshold` needs an instrument of kind Accelerometer",
        &["`gyro`"],
    ),
    (
        "unknown_source.toml",
        "2:12: run.sources[0]: `ground/accel_q` is not a source of design `mit-level-vial`",
        &["ground/accel_x"],
    ),
    (
        "unknown_site.toml",
        "2:1: site.name: unknown site 'moon'",
        &["reference"],
    ),
    (
        "params_on_procedure_without_params.toml",
        "3:12: procedure[0].params.x: unknown key, this table takes no keys",
        &[],
    ),
    (
        "empty_averaging_times.toml",
        "3:12: procedure[0].params.averaging_times_s: must list at least one value (s)",
        &[],
    ),
    (
        "sweep_unknown_path.toml",
        "4:1: sweep.\"platform.params.loop_gain_per_sec\": platform.params.loop_gain_per_sec: unknown key",
        &[
            "did you mean `loop_gain_per_s`?",
            "(run `sweep_unknown_path/loop_gain_per_sec=0.02`)",
        ],
    ),
    (
        "sweep_wrong_type.toml",
        "2:23: sweep.\"run.step_s\"[1]: run.step_s: expected a number, found string \"fast\"",
        &["(run `sweep_wrong_type/step_s=fast`"],
    ),
    (
        "sweep_unstable_value.toml",
        "4:44: sweep.\"platform.params.loop_gain_per_s\"[1]: platform.params.loop_gain_per_s: design `mit-level-vial`: parameter `loop_gain_per_s` 5 1/s makes the loop unstable",
        &["(run `sweep_unstable_value/loop_gain_per_s=5`, platform.params.loop_gain_per_s = 5.0)"],
    ),
    (
        "sweep_zip_lengths.toml",
        "3:1: sweep.zip.\"run.warmup_s\": zipped lists advance together: `run.warmup_s` has 1 value, `run.step_s` has 2 values",
        &[],
    ),
    (
        "sweep_misspelt_seeds.toml",
        "2:1: sweep.seed: expected the values to sweep",
        &["found integer 8; did you mean `seeds`?"],
    ),
    (
        "sweep_bad_range.toml",
        "2:35: sweep.\"run.step_s\".log_to: must be finite and > 0 (log-spaced), got -0.1",
        &[],
    ),
    (
        "sweep_absent_entry.toml",
        "2:1: sweep.\"procedure[2].params.time_constants_s\": `procedure[2].params.time_constants_s`: `procedure` is not written in the scenario",
        &[],
    ),
    (
        "psd_unit_unsuited_to_channel.toml",
        "1:1: site.channels.tilt_x: ",
        &["'weinstock-accel' is in g", "rad"],
    ),
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `padsim validate FILE` from the repository root, with a time limit; returns
/// (exit code, stdout, stderr).
fn validate(file: &Path) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .arg("validate")
        .arg(file)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start padsim");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for padsim") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("padsim validate {} did not finish in 60 s", file.display());
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut out = String::new();
    let mut err = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (status.code().unwrap_or(-1), out, err)
}

/// Asserts a failed validation with one line on stderr, `error: FILE:` then `start`, and
/// every fragment; returns the line.
fn assert_fails(file: &Path, start: &str, fragments: &[&str]) -> String {
    let (code, out, err) = validate(file);
    let shown = file.display().to_string();
    assert!(
        code != 0 && code != 101,
        "{shown}: exit code {code} (want a failure, not a panic); stderr: {err}"
    );
    assert!(!err.contains("panicked"), "{shown}: {err}");
    assert!(
        out.is_empty(),
        "{shown}: nothing on stdout for a failure, got {out}"
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "{shown}: want exactly one line on stderr: {err}"
    );
    let line = lines[0];
    let want = format!("error: {shown}:{start}");
    assert!(
        line.starts_with(&want),
        "{shown}:\n want start {want}\n got        {line}"
    );
    for f in fragments {
        assert!(line.contains(f), "{shown}: want `{f}` in: {line}");
    }
    line.to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-e2e-scenarios-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn every_broken_scenario_fails_with_one_located_line() {
    let mut listed: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    listed.sort_unstable();
    let mut on_disk: Vec<String> = std::fs::read_dir(root().join(CORPUS))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    on_disk.sort_unstable();
    assert_eq!(
        listed, on_disk,
        "every corpus file has an expected error, and no more"
    );
    for (file, start, fragments) in CASES {
        assert_fails(&Path::new(CORPUS).join(file), start, fragments);
    }
}

#[test]
fn files_that_are_not_scenarios_are_refused_by_name() {
    let binary = scratch("garbage.toml");
    let mut bytes: Vec<u8> = (0u32..512)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    bytes[7] = 0;
    std::fs::write(&binary, &bytes).unwrap();
    assert_fails(
        &binary,
        " binary data, not a TOML scenario (a NUL byte at byte ",
        &[],
    );

    let latin1 = scratch("latin1.toml");
    std::fs::write(&latin1, b"[site]\nname = \"caf\xe9\"\n").unwrap();
    assert_fails(
        &latin1,
        " binary data, not a TOML scenario (not UTF-8 at byte 18, line 2)",
        &[],
    );

    // 10 MB, refused from its size without being read.
    let big = scratch("ten-megabytes.toml");
    let line = "# padding padding padding padding padding padding padding padding padding\n";
    let mut text = String::from("[run]\n");
    while text.len() < 10_000_000 {
        text.push_str(line);
    }
    std::fs::write(&big, &text).unwrap();
    assert_fails(
        &big,
        &format!(
            " {} bytes is more than a scenario file may hold (1048576 bytes)",
            text.len()
        ),
        &[],
    );

    let dir = scratch("a-directory.toml");
    std::fs::create_dir_all(&dir).unwrap();
    assert_fails(&dir, " not a regular file (it is a directory)", &[]);

    assert_fails(&scratch("absent.toml"), " no such file", &[]);
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_never_hangs_validate() {
    let fifo = scratch("pipe.toml");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .map(|s| s.success());
    if made.unwrap_or(false) {
        assert_fails(&fifo, " not a regular file (it is a FIFO)", &[]);
    }
    let zero = Path::new("/dev/zero");
    if zero.exists() {
        assert_fails(zero, " not a regular file (it is a character device)", &[]);
    }
}

#[test]
fn good_and_bad_files_in_one_call_are_each_reported() {
    let good = scratch("good.toml");
    std::fs::write(&good, "[run]\nseed = 7\n").unwrap();
    let bad = root().join(CORPUS).join("negative_step.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .arg("validate")
        .arg(&good)
        .arg(&bad)
        .arg(&good)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    let ok = format!("{}: ok", good.display());
    assert_eq!(
        stdout.lines().collect::<Vec<_>>(),
        [ok.as_str(), ok.as_str()]
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("negative_step.toml:2:1: run.step_s:"),
        "{stderr}"
    );

    let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .args(["validate"])
        .arg(&good)
        .output()
        .unwrap();
    assert!(out.status.success());
}

#[test]
fn every_shipped_scenario_validates_and_dumps() {
    let dir = root().join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for f in &files {
        let out = Command::new(env!("CARGO_BIN_EXE_padsim"))
            .arg("validate")
            .arg(f)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            f.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        // A sweep is many runs: its first run, as `dump --expand` lists it, is a scenario.
        let listed = String::from_utf8(out.stdout).unwrap();
        let mut dump = Command::new(env!("CARGO_BIN_EXE_padsim"));
        dump.arg("dump");
        if listed.trim_end().ends_with(" runs)") {
            let expanded = Command::new(env!("CARGO_BIN_EXE_padsim"))
                .args(["dump", "--expand"])
                .arg(f)
                .output()
                .unwrap();
            assert!(expanded.status.success());
            let table = String::from_utf8(expanded.stdout).unwrap();
            let first = table
                .lines()
                .nth(1)
                .expect("a run")
                .split_whitespace()
                .nth(1)
                .unwrap();
            dump.args(["--run", first]);
            let whole = Command::new(env!("CARGO_BIN_EXE_padsim"))
                .arg("dump")
                .arg(f)
                .output()
                .unwrap();
            assert!(!whole.status.success(), "a sweep dumps one run at a time");
        }
        let dumped = dump.arg(f).output().unwrap();
        assert!(
            dumped.status.success(),
            "{}",
            String::from_utf8_lossy(&dumped.stderr)
        );
        // The dump is itself a scenario, and dumps to itself.
        let again = scratch("dumped.toml");
        std::fs::write(&again, &dumped.stdout).unwrap();
        let twice = Command::new(env!("CARGO_BIN_EXE_padsim"))
            .arg("dump")
            .arg(&again)
            .output()
            .unwrap();
        assert!(
            twice.status.success(),
            "{}",
            String::from_utf8_lossy(&twice.stderr)
        );
        assert_eq!(
            String::from_utf8_lossy(&twice.stdout),
            String::from_utf8_lossy(&dumped.stdout),
            "{}",
            f.display()
        );
    }
}
