//! Hardening through the real binary (`docs/hardening.md`): a corpus of bad invocations of
//! every command — bad numbers, files, outputs, units, signals — each with its expected exit
//! code and a piece of its one-line message; property tests that random argument mixes never
//! panic and never hang; and runs stopped by SIGINT/SIGTERM that leave the previous output
//! untouched, no partial file, a message naming what was not written and a non-zero code.
//!
//! Every case runs under a timeout: one that does not finish in time is a hang and fails.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use proptest::prelude::*;

/// The categories of the issue: a command that does not stop (or would write or read without
/// end), one that exits 0 with wrong numbers or a file padsim cannot read back, a message that
/// does not say what is wrong; and a real-world input refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Would run, write or read without end.
    Hang,
    /// Exit 0 with wrong numbers, `inf`, or an unreadable file.
    WrongSuccess,
    /// A message that does not name the option, file or value, or is not one line.
    UnclearMessage,
    /// A real-world input refused (rounded timestamps, float32 clocks, negative values).
    WrongRefusal,
}

use Category::*;

/// One bad (or borderline) invocation: arguments (run in the fixtures folder), the exit code
/// and a piece of stderr (or, for exit 0, of stdout) it must give.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// What it was before.
    pub category: Category,
    /// The arguments after `padsim`.
    pub args: &'static [&'static str],
    /// The expected exit code.
    pub code: i32,
    /// A piece of the one-line message (stderr), or of stdout/stderr for exit 0.
    pub says: &'static str,
}

const fn case(
    category: Category,
    args: &'static [&'static str],
    code: i32,
    says: &'static str,
) -> Case {
    Case {
        category,
        args,
        code,
        says,
    }
}

/// The corpus. `docs/hardening.md` counts it per category.
pub const CORPUS: &[Case] = &[
    // ---- hangs: endless inputs, outputs beyond the disk, runs of days ----
    case(Hang, &["psd", "/dev/zero"], 1, "longer than 65536 bytes"),
    case(Hang, &["psd", "/dev/urandom"], 1, "/dev/urandom:1:"),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "/dev/zero",
            "--duration-s",
            "1",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "not a regular file",
    ),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "fifo",
            "--duration-s",
            "1",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "not a regular file",
    ),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "1e9",
            "--rate-hz",
            "1000",
            "-o",
            "o.csv",
        ],
        1,
        "would take about",
    ),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "1",
            "--rate-hz",
            "1e12",
            "-o",
            "o.csv",
            "--allow-large",
        ],
        1,
        "free",
    ),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "2e6",
            "--rate-hz",
            "100",
            "-o",
            "o.csv",
        ],
        1,
        "would take about",
    ),
    case(
        Hang,
        &[
            "synth",
            "--site",
            "reference",
            "--duration-s",
            "1e12",
            "--rate-hz",
            "1000",
            "-o",
            "o.csv",
        ],
        1,
        "would take about",
    ),
    case(
        Hang,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "--f-min-hz",
            "1e-300",
            "-o",
            "o.csv",
        ],
        1,
        "--f-min-hz 1e-300 is too far below --rate-hz 100",
    ),
    case(
        Hang,
        &["run", "short.toml", "--duration-s", "1e9"],
        1,
        "padsim run: would run for about",
    ),
    case(
        Hang,
        &["run", "--duration-s", "1e12", "--allow-large"],
        1,
        "run.duration_s",
    ),
    case(Hang, &["run", "fifo"], 1, "FIFO"),
    case(
        Hang,
        &["analyze", "short.toml", "--simulate", "--duration-s", "1e8"],
        1,
        "padsim analyze: would run for about",
    ),
    case(
        Hang,
        &[
            "plot",
            "delta-psd",
            "short.toml",
            "--duration-s",
            "1e9",
            "-o",
            "x.png",
        ],
        1,
        "padsim plot: would run for about",
    ),
    case(
        Hang,
        &["batch", "short.toml", "--duration-s", "1e9", "-o", "bdir"],
        1,
        "padsim batch: would run for about",
    ),
    case(Hang, &["validate", "fifo"], 1, "FIFO"),
    case(Hang, &["dump", "/dev/zero"], 1, "character device"),
    case(
        Hang,
        &["psd", "long-line.csv"],
        1,
        "longer than 65536 bytes",
    ),
    // ---- wrong successes: exit 0 with wrong numbers, inf, a file padsim cannot read ----
    case(WrongSuccess, &["psd", "big.csv"], 0, "e397"),
    case(WrongSuccess, &["psd", "tiny.csv"], 0, "e-403"),
    case(
        WrongSuccess,
        &[
            "psd",
            "big.csv",
            "--compare",
            "weinstock-accel",
            "--unit",
            "g",
        ],
        0,
        "ratio_db",
    ),
    case(
        WrongSuccess,
        &["psd", "good300.csv", "--compare", "weinstock-accel"],
        1,
        "is an angle (rad) and `weinstock-accel` is an acceleration (g): not compared",
    ),
    case(
        WrongSuccess,
        &[
            "psd",
            "mixed.csv",
            "--compare",
            "weinstock-accel",
            "--column",
            "2",
        ],
        1,
        "not compared",
    ),
    case(
        WrongSuccess,
        &["psd", "mixed.csv", "--compare", "weinstock-accel"],
        0,
        "# column `tilt_x[rad]` is an angle (rad)",
    ),
    case(
        WrongSuccess,
        &["psd", "nounit.csv", "--compare", "weinstock-accel"],
        1,
        "names no unit",
    ),
    case(
        WrongSuccess,
        &[
            "psd",
            "nounit.csv",
            "--compare",
            "weinstock-accel",
            "--signal-unit",
            "ug",
        ],
        0,
        "psd_weinstock-accel",
    ),
    case(
        WrongSuccess,
        &["psd", "good300.csv", "--unit", "g"],
        1,
        "--unit g: column `tilt_x_rad` is an angle (rad), and g is an acceleration",
    ),
    case(
        WrongSuccess,
        &["psd", "good300.csv", "--unit", "arcsec"],
        0,
        "(arcsec)^2/Hz",
    ),
    case(
        WrongSuccess,
        &[
            "psd",
            "accel.csv",
            "--compare",
            "table.csv",
            "--compare-unit",
            "g",
        ],
        0,
        "the model is zero in this band: no ratio",
    ),
    case(
        WrongSuccess,
        &["psd", "accel.csv", "--compare", "table.csv"],
        1,
        "a table's unit is given by --compare-unit",
    ),
    case(
        WrongSuccess,
        &[
            "psd",
            "accel.csv",
            "--compare",
            "weinstock-accel",
            "--compare-unit",
            "g",
        ],
        1,
        "--compare-unit g applies to a --compare table",
    ),
    case(
        WrongSuccess,
        &["psd", "const.csv", "--compare", "weinstock-accel"],
        0,
        "no power in this band: no ratio",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "--unit",
            "rad",
            "-o",
            "o.csv",
        ],
        1,
        "--unit rad: `weinstock-accel` is an acceleration (g), and rad is an angle: no conversion",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "--unit",
            "m/s^2",
            "-o",
            "o.csv",
        ],
        0,
        "m/s^2",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--site",
            "reference",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "--unit",
            "g",
            "-o",
            "o.csv",
        ],
        1,
        "--unit g does not apply to --site",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "spike.csv",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "-o",
            "o.csv",
        ],
        1,
        "cannot be synthesised accurately",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "nhnm",
            "--duration-s",
            "100",
            "--rate-hz",
            "1",
            "-o",
            "o.csv",
        ],
        0,
        "unbounded",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "1000",
            "--rate-hz",
            "1",
            "-o",
            "o.csv",
        ],
        0,
        "warning: `weinstock-accel` holds 100 % of its mean square above the Nyquist frequency",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "-o",
            "/dev/null",
        ],
        1,
        "not a regular file",
    ),
    case(
        WrongSuccess,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "100",
            "-o",
            "adir",
        ],
        1,
        "is a folder",
    ),
    case(
        WrongSuccess,
        &["run", "coarse.toml"],
        1,
        "run.step_s: 0.05 s is too coarse",
    ),
    case(
        WrongSuccess,
        &["psd", "gap.csv"],
        1,
        "gap.csv:52: time 0.17 breaks the uniform sampling",
    ),
    case(
        WrongSuccess,
        &["psd", "backwards.csv"],
        1,
        "does not increase",
    ),
    // ---- unclear messages: every error names the option or key typed, on one line ----
    case(
        UnclearMessage,
        &["run", "--duration-s", "-10"],
        2,
        "'--duration-s <S>': a negative duration",
    ),
    case(
        UnclearMessage,
        &["run", "short.toml", "--duration-s", "1"],
        1,
        "--duration-s 1 (sets run.duration_s): short.toml",
    ),
    case(
        UnclearMessage,
        &["analyze", "short.toml", "--duration-s", "50"],
        1,
        "--duration-s 50 (sets run.duration_s)",
    ),
    case(
        UnclearMessage,
        &["analyze", "--duration-s", "-10"],
        2,
        "a negative duration",
    ),
    case(
        UnclearMessage,
        &[
            "plot",
            "bode",
            "short.toml",
            "-o",
            "x.png",
            "--duration-s",
            "-10",
        ],
        2,
        "a negative duration",
    ),
    case(
        UnclearMessage,
        &["batch", "short.toml", "-o", "bdir", "--duration-s", "-10"],
        2,
        "a negative duration",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "-10",
            "--rate-hz",
            "100",
            "-o",
            "o.csv",
        ],
        2,
        "'--duration-s <DURATION_S>': a negative duration",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "0",
            "-o",
            "o.csv",
        ],
        2,
        "a zero frequency",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "nan",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        2,
        "not a finite number",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "1e400",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        2,
        "not a finite number",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "ten",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        2,
        "expected a number",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "--seed",
            "-1",
            "-o",
            "o.csv",
        ],
        2,
        "'--seed <SEED>': a negative number",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "--seed",
            "1.5",
            "-o",
            "o.csv",
        ],
        2,
        "not a whole number",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate",
            "10",
            "-o",
            "o.csv",
        ],
        2,
        "a similar argument exists: '--rate-hz'",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "-o",
            "o.csv",
        ],
        2,
        "--rate-hz",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "--max-error-db",
            "-1",
            "-o",
            "o.csv",
        ],
        1,
        "--max-error-db -1: expected a positive number of dB",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "0.01",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "gives no sample",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "--f-min-hz",
            "6",
            "-o",
            "o.csv",
        ],
        1,
        "--f-min-hz 6 is not below the Nyquist frequency",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "no-such-model",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "neither a built-in PSD",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "badtable.csv",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "badtable.csv' line 3",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "adir",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "is a folder",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "table.csv",
            "--unit",
            " ",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "-o",
            "o.csv",
        ],
        1,
        "a blank unit",
    ),
    case(
        UnclearMessage,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "10",
            "--rate-hz",
            "10",
            "-o",
            "nodir/o.csv",
        ],
        1,
        "folder nodir does not exist",
    ),
    case(
        UnclearMessage,
        &["psd", "good300.csv", "--column", "-1"],
        2,
        "'--column <COLUMN>': a negative number",
    ),
    case(
        UnclearMessage,
        &["psd", "good300.csv", "--column", "0"],
        1,
        "--column 0: good300.csv has signal columns 1 to 1",
    ),
    case(
        UnclearMessage,
        &["psd", "good300.csv", "--max-rows", "-5"],
        2,
        "a negative number",
    ),
    case(
        UnclearMessage,
        &["psd", "missing.csv"],
        1,
        "cannot open missing.csv",
    ),
    case(UnclearMessage, &["psd", "adir"], 1, "adir: is a folder"),
    case(
        UnclearMessage,
        &["psd", "empty.csv"],
        1,
        "empty.csv: the file is empty",
    ),
    case(
        UnclearMessage,
        &["psd", "header-only.csv"],
        1,
        "no data rows",
    ),
    case(
        UnclearMessage,
        &["psd", "one-row.csv"],
        1,
        "only one data row",
    ),
    case(
        UnclearMessage,
        &["psd", "text.csv"],
        1,
        "text.csv:3: column 2 (x_g) is `abc`, expected a number",
    ),
    case(UnclearMessage, &["psd", "nul.csv"], 1, "NUL byte"),
    case(
        UnclearMessage,
        &["psd", "short.csv"],
        1,
        "too few for any 1/3-decade band",
    ),
    case(
        UnclearMessage,
        &["psd", "good300.csv", "--compare-unit", "g"],
        1,
        "there is no --compare",
    ),
    case(
        UnclearMessage,
        &["list-psds", "extra"],
        2,
        "unexpected argument 'extra'",
    ),
    case(
        UnclearMessage,
        &["nosuchcommand"],
        2,
        "unrecognized subcommand",
    ),
    case(
        UnclearMessage,
        &["batch", "short.toml", "-o", "bdir", "-j", "-2"],
        2,
        "'--jobs <N>': a negative number",
    ),
    case(
        UnclearMessage,
        &["batch", "short.toml", "-o", "bdir", "--shard-count", "-1"],
        2,
        "a negative number",
    ),
    case(
        UnclearMessage,
        &["batch", "short.toml", "-o", "short.csv"],
        1,
        "not a folder",
    ),
    case(
        UnclearMessage,
        &["paper", "--json", "nodir/x.json"],
        1,
        "folder nodir does not exist",
    ),
    case(
        UnclearMessage,
        &["plot", "bode", "short.toml", "-o", "x.txt"],
        1,
        "x.txt",
    ),
    case(UnclearMessage, &["run", "missing.toml"], 1, "missing.toml"),
    case(UnclearMessage, &["merge", "adir", "-o", "mdir"], 1, "adir"),
    case(
        UnclearMessage,
        &["bench", "designs", "--set", "nonsense"],
        1,
        "expected DESIGN:KEY=VALUE",
    ),
    case(
        UnclearMessage,
        &["bench", "designs", "--design", "no-such"],
        1,
        "unknown design `no-such`",
    ),
    case(UnclearMessage, &["validate"], 2, "required"),
    // ---- real-world inputs that were refused ----
    case(WrongRefusal, &["psd", "good300.csv"], 0, "at 300 Hz"),
    case(WrongRefusal, &["psd", "f32clock.csv"], 0, "at 1000 Hz"),
    case(WrongRefusal, &["psd", "shortrepr.csv"], 0, "at 300 Hz"),
    case(
        WrongRefusal,
        &[
            "psd",
            "accel.csv",
            "--compare",
            "table.csv",
            "--compare-unit",
            "g",
            "--unit",
            "ug",
        ],
        0,
        "(ug)^2/Hz",
    ),
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// What a finished (or timed-out) invocation gave.
#[derive(Debug)]
pub struct Outcome {
    /// Exit code (`None`: killed by a signal or timed out).
    pub code: Option<i32>,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
    /// It did not finish within the timeout.
    pub timed_out: bool,
}

/// The binary under test: this build's, or `PADSIM_CORPUS_BIN` for
/// [`corpus_against_another_binary`].
fn binary() -> PathBuf {
    std::env::var_os("PADSIM_CORPUS_BIN").map_or_else(
        || PathBuf::from(env!("CARGO_BIN_EXE_padsim")),
        PathBuf::from,
    )
}

/// Run `padsim args` in `dir`, killed after `timeout`.
pub fn padsim(dir: &Path, args: &[&str], timeout: Duration) -> Outcome {
    padsim_with(&binary(), dir, args, timeout)
}

/// [`padsim`] with the binary `bin`.
pub fn padsim_with(bin: &Path, dir: &Path, args: &[&str], timeout: Duration) -> Outcome {
    let mut child = Command::new(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start padsim");
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let (status, timed_out) = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break (Some(st), false);
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            break (child.wait().ok(), true);
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Outcome {
        code: status.and_then(|s| s.code()),
        stdout: t_out.join().unwrap(),
        stderr: t_err.join().unwrap(),
        timed_out,
    }
}

/// A token of `text` that is `inf` or `NaN` (a number printed as non-finite).
fn non_finite_token(text: &str) -> Option<String> {
    text.split(|c: char| c.is_whitespace() || c == ',' || c == ';' || c == '(' || c == ')')
        .map(|t| t.trim_start_matches(['-', '+']))
        .find(|t| {
            t.eq_ignore_ascii_case("inf") || t.eq_ignore_ascii_case("nan") || *t == "infinity"
        })
        .map(str::to_string)
}

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

/// The fixtures every case runs among (made once per test process).
pub fn fixtures() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("padsim-e2e-hardening-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("adir")).unwrap();
        let w = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
        let mut s = 1u64;
        let series = |header: &str,
                      n: usize,
                      rate: f64,
                      fmt_t: &dyn Fn(f64) -> String,
                      v: &mut dyn FnMut(usize) -> String| {
            let mut t = format!("time_s,{header}\n");
            for i in 0..n {
                t.push_str(&format!("{},{}\n", fmt_t(i as f64 / rate), v(i)));
            }
            t
        };
        let micro = |t: f64| format!("{t:.6}");
        let shortest = |t: f64| format!("{t}");
        w(
            "good300.csv",
            &series("tilt_x_rad", 6000, 300.0, &micro, &mut |_| {
                format!("{:e}", 1e-6 * lcg(&mut s))
            }),
        );
        // Rounded to the microsecond, then printed in their shortest form (0.01, 0.003333).
        w(
            "shortrepr.csv",
            &series(
                "tilt_x_rad",
                6000,
                300.0,
                &|t| format!("{}", (t * 1e6).round() / 1e6),
                &mut |i| format!("{}", (i % 7) as f64 * 1e-6),
            ),
        );
        let mut f32c = String::from("time_s,accel_x_g\n");
        for i in 0..20000 {
            let t = i as f32 / 1000.0;
            f32c.push_str(&format!("{},{:e}\n", t as f64, 1e-6 * lcg(&mut s)));
        }
        w("f32clock.csv", &f32c);
        w(
            "big.csv",
            &series("accel_x_g", 4000, 100.0, &shortest, &mut |_| {
                format!("{:e}", 1e200 * lcg(&mut s))
            }),
        );
        w(
            "tiny.csv",
            &series("accel_x_g", 4000, 100.0, &shortest, &mut |_| {
                format!("{:e}", 1e-200 * lcg(&mut s))
            }),
        );
        w(
            "accel.csv",
            &series("accel_x_g", 4000, 100.0, &shortest, &mut |_| {
                format!("{:e}", 1e-5 * lcg(&mut s))
            }),
        );
        w(
            "const.csv",
            &series("accel_x_g", 4000, 100.0, &shortest, &mut |_| "1e-3".into()),
        );
        w(
            "nounit.csv",
            &series("x", 4000, 100.0, &shortest, &mut |_| {
                format!("{:e}", 1e-5 * lcg(&mut s))
            }),
        );
        let mut mixed = String::from("time_s,accel_x[m/s^2],tilt_x[rad]\n");
        for i in 0..4000 {
            mixed.push_str(&format!(
                "{},{:e},{:e}\n",
                i as f64 / 100.0,
                1e-4 * lcg(&mut s),
                1e-6 * lcg(&mut s)
            ));
        }
        w("mixed.csv", &mixed);
        w(
            "gap.csv",
            &series("x", 100, 300.0, &micro, &mut |_| "0".into())
                .lines()
                .enumerate()
                .filter(|(k, _)| *k != 51)
                .map(|(_, l)| format!("{l}\n"))
                .collect::<String>(),
        );
        w("backwards.csv", "time_s,x\n0,1\n0.1,1\n0.05,1\n");
        w("short.csv", "time_s,x\n0,1\n0.1,2\n0.2,3\n");
        w("empty.csv", "");
        w("header-only.csv", "time_s,x\n");
        w("one-row.csv", "time_s,x\n0,1\n");
        w("text.csv", "time_s,x_g\n0,1\n0.1,abc\n");
        std::fs::write(dir.join("nul.csv"), b"time_s,x\n0,\0\n").unwrap();
        w(
            "long-line.csv",
            &format!("time_s,x\n0,{}\n", "1".repeat(70_000)),
        );
        w("table.csv", "frequency_hz,value\n1,1e-8\n10,1e-10\n");
        w("spike.csv", "f,v\n1,1e-8\n1.01,1e2\n1.02,1e-8\n");
        w("badtable.csv", "f,v\n1,1e-8\n2,-1\n");
        let smoke = std::fs::read_to_string(root().join("scenarios/smoke.toml")).unwrap();
        w(
            "short.toml",
            &smoke
                .replace("duration_s = 1200.0", "duration_s = 900.0")
                .replace("warmup_s = 100.0", "warmup_s = 300.0"),
        );
        w(
            "coarse.toml",
            &smoke
                .replace("step_s = 0.01", "step_s = 0.05")
                .replace("ground_rate_hz = 100.0", "ground_rate_hz = 20.0"),
        );
        let fifo = dir.join("fifo");
        let ok = Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "mkfifo");
        dir
    })
}

/// Runs one case; `Err` says how it misbehaved.
pub fn check_case(c: &Case) -> Result<(), String> {
    check_case_with(c, binary())
}

/// [`check_case`] with the binary `bin`.
pub fn check_case_with(c: &Case, bin: impl AsRef<Path>) -> Result<(), String> {
    let o = padsim_with(bin.as_ref(), fixtures(), c.args, Duration::from_secs(30));
    let show = || {
        format!(
            "padsim {}: code {:?}\nstdout: {}\nstderr: {}",
            c.args.join(" "),
            o.code,
            o.stdout.chars().take(600).collect::<String>(),
            o.stderr
        )
    };
    if o.timed_out {
        return Err(format!("hangs: {}", show()));
    }
    if o.stderr.contains("panicked") {
        return Err(format!("panics: {}", show()));
    }
    if o.code != Some(c.code) {
        return Err(format!("expected code {}: {}", c.code, show()));
    }
    if c.code == 0 {
        if !(o.stdout.contains(c.says) || o.stderr.contains(c.says)) {
            return Err(format!("does not say `{}`: {}", c.says, show()));
        }
        if let Some(t) = non_finite_token(&o.stdout).or_else(|| non_finite_token(&o.stderr)) {
            return Err(format!("prints `{t}`: {}", show()));
        }
    } else {
        let lines: Vec<&str> = o
            .stderr
            .lines()
            .filter(|l| !l.starts_with("warning:"))
            .collect();
        if lines.len() != 1 || !lines[0].starts_with("error: ") {
            return Err(format!("not a one-line error: {}", show()));
        }
        if !lines[0].contains(c.says) {
            return Err(format!("does not say `{}`: {}", c.says, show()));
        }
    }
    Ok(())
}

#[test]
fn every_case_of_the_corpus_behaves() {
    // The FIFO cases never open the FIFO (it is refused from its metadata).
    let failures: Vec<String> = std::thread::scope(|s| {
        let chunks: Vec<_> = CORPUS.chunks(CORPUS.len().div_ceil(4)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                s.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|c| check_case(c).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases misbehave:\n{}",
        failures.len(),
        CORPUS.len(),
        failures.join("\n\n")
    );
}

/// The corpus's table for `docs/hardening.md`: per category, the cases and how many behave
/// with `PADSIM_CORPUS_BIN` (another build, e.g. before this work) and with this build.
/// `PADSIM_CORPUS_BIN=/path/to/old/padsim cargo test --release --test e2e corpus_against -- --ignored --nocapture`
#[test]
#[ignore = "compares with another binary, given by PADSIM_CORPUS_BIN"]
fn corpus_against_another_binary() {
    let Some(other) = std::env::var_os("PADSIM_CORPUS_BIN") else {
        return;
    };
    let other_ok: Vec<bool> = CORPUS.iter().map(|c| check_case(c).is_ok()).collect();
    let this = env!("CARGO_BIN_EXE_padsim");
    let now_ok: Vec<bool> = CORPUS
        .iter()
        .map(|c| check_case_with(c, this).is_ok())
        .collect();
    eprintln!(
        "| category | cases | behave with {} | behave now |",
        Path::new(&other).display()
    );
    eprintln!("|---|---|---|---|");
    for cat in [Hang, WrongSuccess, UnclearMessage, WrongRefusal] {
        let idx: Vec<usize> = (0..CORPUS.len())
            .filter(|&i| CORPUS[i].category == cat)
            .collect();
        let before = idx.iter().filter(|&&i| other_ok[i]).count();
        let now = idx.iter().filter(|&&i| now_ok[i]).count();
        eprintln!("| {cat:?} | {} | {before} | {now} |", idx.len());
    }
    for (c, ok) in CORPUS.iter().zip(&other_ok) {
        if !ok {
            eprintln!("before: padsim {}", c.args.join(" "));
        }
    }
}

#[test]
fn the_corpus_covers_every_category_and_command() {
    for cat in [Hang, WrongSuccess, UnclearMessage, WrongRefusal] {
        let n = CORPUS.iter().filter(|c| c.category == cat).count();
        eprintln!("{cat:?}: {n} cases");
        assert!(n > 0, "{cat:?}");
    }
    let mut commands: Vec<String> = padsim_cli::Cli::hardened()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    commands.retain(|c| !CORPUS.iter().any(|k| k.args[0] == c.as_str()));
    // `list` takes one word; `help` is clap's.
    commands.retain(|c| c != "list" && c != "help");
    assert!(commands.is_empty(), "commands without a case: {commands:?}");
}

#[test]
fn a_synthesised_record_reads_back_at_its_rate() {
    let dir = fixtures();
    let o = padsim(
        dir,
        &[
            "synth",
            "--psd",
            "weinstock-accel",
            "--duration-s",
            "60",
            "--rate-hz",
            "300",
            "--unit",
            "ug",
            "-o",
            "rt.csv",
        ],
        Duration::from_secs(30),
    );
    assert_eq!(o.code, Some(0), "{o:?}");
    let o = padsim(
        dir,
        &[
            "psd",
            "rt.csv",
            "--compare",
            "weinstock-accel",
            "--unit",
            "m/s^2",
        ],
        Duration::from_secs(30),
    );
    assert_eq!(o.code, Some(0), "{o:?}");
    assert!(o.stdout.contains("18000 samples at 300 Hz"), "{}", o.stdout);
    assert!(non_finite_token(&o.stdout).is_none(), "{}", o.stdout);
}

#[test]
fn an_endless_pipe_stops_at_the_row_limit() {
    let dir = fixtures().join("endless");
    let _ = std::fs::create_dir_all(&dir);
    let fifo = dir.join("feed");
    let _ = std::fs::remove_file(&fifo);
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let writer_path = fifo.clone();
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&writer_path) else {
            return;
        };
        let _ = f.write_all(b"time_s,x_g\n");
        for i in 0u64.. {
            if f.write_all(format!("{},{}\n", i as f64 / 100.0, i % 3).as_bytes())
                .is_err()
            {
                return;
            }
        }
    });
    let o = padsim(
        &dir,
        &["psd", "feed", "--max-rows", "5000"],
        Duration::from_secs(30),
    );
    writer.join().unwrap();
    assert_eq!(o.code, Some(1), "{o:?}");
    assert!(
        o.stderr
            .contains("more than 5000 rows from a pipe or device"),
        "{}",
        o.stderr
    );
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "'{}' list-psds | head -c 1 >/dev/null",
            env!("CARGO_BIN_EXE_padsim")
        ))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

/// Arguments for random mixes: each command's options with values good, bad and absurd.
fn arg_mix() -> impl Strategy<Value = Vec<String>> {
    let number = prop_oneof![
        Just("-10".to_string()),
        Just("0".to_string()),
        Just("1e-9".to_string()),
        Just("1".to_string()),
        Just("50".to_string()),
        Just("1e12".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("abc".to_string()),
        Just("".to_string()),
        (-1e3f64..1e3).prop_map(|v| format!("{v}")),
    ];
    let file = prop_oneof![
        Just("good300.csv"),
        Just("big.csv"),
        Just("mixed.csv"),
        Just("table.csv"),
        Just("short.toml"),
        Just("coarse.toml"),
        Just("adir"),
        Just("missing.csv"),
        Just("/dev/zero"),
        Just("nul.csv"),
        Just("weinstock-accel"),
        Just("nlnm"),
    ]
    .prop_map(str::to_string);
    let option = prop_oneof![
        number
            .clone()
            .prop_map(|v| vec!["--duration-s".to_string(), v]),
        number
            .clone()
            .prop_map(|v| vec!["--rate-hz".to_string(), v]),
        number
            .clone()
            .prop_map(|v| vec!["--f-min-hz".to_string(), v]),
        number.clone().prop_map(|v| vec!["--seed".to_string(), v]),
        number.clone().prop_map(|v| vec!["--column".to_string(), v]),
        number
            .clone()
            .prop_map(|v| vec!["--max-rows".to_string(), v]),
        number
            .clone()
            .prop_map(|v| vec!["--max-error-db".to_string(), v]),
        number.prop_map(|v| vec!["-j".to_string(), v]),
        file.clone().prop_map(|v| vec!["--psd".to_string(), v]),
        file.clone().prop_map(|v| vec!["--compare".to_string(), v]),
        prop_oneof![
            Just("g"),
            Just("rad"),
            Just("ug"),
            Just(""),
            Just("furlong")
        ]
        .prop_map(|u| vec!["--unit".to_string(), u.to_string()]),
        Just(vec!["--site".to_string(), "reference".to_string()]),
        Just(vec!["-o".to_string(), "mix-out.csv".to_string()]),
        Just(vec!["-o".to_string(), "mix-dir".to_string()]),
        Just(vec!["--allow-large".to_string()]),
        Just(vec!["--no-plots".to_string()]),
        file.prop_map(|f| vec![f]),
    ];
    let command = prop_oneof![
        Just("synth"),
        Just("psd"),
        Just("list-psds"),
        Just("run"),
        Just("analyze"),
        Just("validate"),
        Just("dump"),
        Just("plot"),
        Just("batch"),
    ];
    (command, proptest::collection::vec(option, 0..6)).prop_map(|(c, opts)| {
        let mut v = vec![c.to_string()];
        if c == "plot" {
            v.push("bode".into());
        }
        // A scenario of 900 s (a random --duration-s is at most 1000 s): without a file, `run`
        // would run the default scenario's simulated day, which is long, not a hang.
        if matches!(c, "run" | "analyze" | "plot") {
            v.push("short.toml".into());
        }
        v.extend(opts.into_iter().flatten());
        v
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(20261226), ..ProptestConfig::default() })]

    /// Whatever the mix: no panic, no hang (60 s), an exit code of 0, 1 or 2, and a failure
    /// on one line.
    #[test]
    fn random_argument_mixes_never_panic_or_hang(args in arg_mix()) {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = padsim(fixtures(), &refs, Duration::from_secs(60));
        prop_assert!(!o.timed_out, "hangs: padsim {}", args.join(" "));
        prop_assert!(!o.stderr.contains("panicked"), "panics: padsim {}: {}", args.join(" "), o.stderr);
        prop_assert!(matches!(o.code, Some(0..=2)), "code {:?}: padsim {}: {}", o.code, args.join(" "), o.stderr);
        if o.code != Some(0) {
            let errors: Vec<&str> = o.stderr.lines().filter(|l| l.starts_with("error:")).collect();
            prop_assert!(!errors.is_empty(), "no error line: padsim {}: {}", args.join(" "), o.stderr);
        }
    }
}

/// Start `args`, wait until its temporary output `tmp` exists (or it ends), send `signal`.
fn interrupt_while_writing(dir: &Path, args: &[&str], tmp_prefix: &str, signal: &str) -> Outcome {
    let mut child = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let writing = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with(tmp_prefix));
        if writing
            || start.elapsed() > Duration::from_secs(20)
            || child.try_wait().unwrap().is_some()
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    Outcome {
        code: status.code(),
        stdout: String::new(),
        stderr: err,
        timed_out: start.elapsed() > Duration::from_secs(25),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(20261227), ..ProptestConfig::default() })]

    /// SIGINT or SIGTERM during a long synth: exit 128 + signal within the grace period, the
    /// previous file untouched, no temporary file left, and the message names the file.
    #[test]
    fn an_interrupted_synth_leaves_the_previous_file(term in any::<bool>(), site in any::<bool>()) {
        let dir = fixtures().join(format!("interrupt-{term}-{site}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("prev.csv"), "previous\n").unwrap();
        let source: &[&str] = if site { &["--site", "reference"] } else { &["--psd", "weinstock-accel"] };
        let mut args = vec!["synth"];
        args.extend_from_slice(source);
        args.extend_from_slice(&["--duration-s", if site { "1e4" } else { "1e5" }, "--rate-hz", "1000", "-o", "prev.csv"]);
        let signal = if term { "TERM" } else { "INT" };
        let started = Instant::now();
        let o = interrupt_while_writing(&dir, &args, ".prev.csv.tmp-", signal);
        prop_assert!(started.elapsed() < Duration::from_secs(20), "did not stop promptly");
        prop_assert_eq!(o.code, Some(if term { 143 } else { 130 }), "{}", o.stderr);
        prop_assert!(o.stderr.contains(&format!("interrupted by SIG{signal}: not written: prev.csv")), "{}", o.stderr);
        prop_assert_eq!(std::fs::read_to_string(dir.join("prev.csv")).unwrap(), "previous\n");
        let left: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n != "prev.csv").collect();
        prop_assert!(left.is_empty(), "left behind: {:?}", left);
    }
}

#[test]
fn an_interrupted_run_keeps_its_previous_report() {
    let dir = fixtures().join("interrupt-run");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("out/report.json"), "{}\n").unwrap();
    std::fs::copy(fixtures().join("short.toml"), dir.join("s.toml")).unwrap();
    // A day simulated: the signal comes during the run, inside testbench.
    let mut child = Command::new(env!("CARGO_BIN_EXE_padsim"))
        .args(["run", "s.toml", "--duration-s", "86400", "-o", "out"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The signal comes once the run has started (its first line), inside testbench.
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut err = String::new();
    std::io::BufRead::read_line(&mut stderr, &mut err).unwrap();
    assert!(err.starts_with("running"), "{err}");
    std::thread::sleep(Duration::from_millis(300));
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    stderr.read_to_string(&mut err).unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(143), "{err}");
    assert!(
        err.contains("interrupted by SIGTERM: in out: only the files complete"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("out/report.json")).unwrap(),
        "{}\n"
    );
    // The report and, beside it, the run logs the stopped run finished cleanly (a log is a
    // readable prefix by its own rule); no temporary file.
    let left: Vec<_> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".mcap"))
        .collect();
    assert_eq!(left, ["report.json"], "{left:?}");
}
