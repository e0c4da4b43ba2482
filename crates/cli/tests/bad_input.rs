//! Bad input to the commands gives a one-line error naming the problem, never a panic.

use std::path::PathBuf;

use padsim_cli::{Cli, dispatch, one_line};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-cli-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs `padsim <args>` through the library and returns the one-line error it must give.
fn error_of(args: &[&str]) -> String {
    let cli = match Cli::try_parse_args(std::iter::once("padsim").chain(args.iter().copied())) {
        Ok(cli) => cli,
        // A bad value of an option is refused by the parser, on one line.
        Err(e) => return padsim_cli::args::one_line_clap_error(&e).expect("an error"),
    };
    let err = dispatch(cli).expect_err("the command should fail");
    let line = one_line(&err);
    assert!(!line.contains('\n'), "error is not one line: {line}");
    line
}

fn synth_args<'a>(psd: &'a str, duration: &'a str, rate: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "synth",
        "--psd",
        psd,
        "--duration-s",
        duration,
        "--rate-hz",
        rate,
        "-o",
        out,
    ]
}

#[test]
fn unknown_psd_name_lists_the_builtins() {
    let out = tmp("a.csv");
    let e = error_of(&synth_args(
        "no-such-model",
        "10",
        "100",
        out.to_str().unwrap(),
    ));
    assert!(
        e.contains("no-such-model") && e.contains("weinstock-accel"),
        "{e}"
    );
}

#[test]
fn bad_tables_are_named_with_file_and_line() {
    let out = tmp("b.csv");
    let cases: [(&str, &str, &str); 4] = [
        ("empty.csv", "", "empty"),
        (
            "nonmono.csv",
            "frequency_hz,value\n1,1e-3\n0.5,1e-3\n",
            "line 3",
        ),
        ("negative.csv", "1,1e-3\n2,-1e-3\n", "line 2"),
        ("text.csv", "1,1e-3\n2,abc\n", "line 2"),
    ];
    for (name, text, expect) in cases {
        let path = tmp(name);
        std::fs::write(&path, text).unwrap();
        let e = error_of(&synth_args(
            path.to_str().unwrap(),
            "10",
            "100",
            out.to_str().unwrap(),
        ));
        assert!(e.contains(name), "{name}: {e}");
        assert!(
            e.to_lowercase().contains(expect),
            "{name}: expected `{expect}` in: {e}"
        );
    }
    let missing = tmp("missing-table.csv");
    let e = error_of(&synth_args(
        missing.to_str().unwrap(),
        "10",
        "100",
        out.to_str().unwrap(),
    ));
    assert!(e.contains("missing-table.csv"), "{e}");
}

#[test]
fn bad_duration_and_rate_are_refused() {
    let out = tmp("c.csv");
    for (d, r, key) in [
        ("0", "100", "duration-s"),
        ("-5", "100", "duration-s"),
        ("NaN", "100", "duration-s"),
        ("inf", "100", "duration-s"),
        ("10", "0", "rate-hz"),
        ("10", "-1", "rate-hz"),
        ("10", "NaN", "rate-hz"),
        ("1e30", "100", "rows"),
    ] {
        let e = error_of(&synth_args("weinstock-accel", d, r, out.to_str().unwrap()));
        assert!(e.contains(key), "duration {d}, rate {r}: {e}");
    }
}

#[test]
fn unwritable_output_is_named() {
    let e = error_of(&synth_args(
        "weinstock-accel",
        "1",
        "100",
        "/nonexistent-dir/x/out.csv",
    ));
    assert!(e.contains("/nonexistent-dir/x/out.csv"), "{e}");
}

#[test]
fn unknown_site_is_named() {
    let out = tmp("d.csv");
    let e = error_of(&[
        "synth",
        "--site",
        "atlantis",
        "--duration-s",
        "1",
        "--rate-hz",
        "10",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(e.contains("atlantis"), "{e}");
}

#[test]
fn synth_then_psd_round_trip_and_bad_signal_files() {
    let out = tmp("round.csv");
    let cli = Cli::try_parse_args([
        "padsim",
        "synth",
        "--site",
        "reference",
        "--duration-s",
        "20",
        "--rate-hz",
        "50",
        "--seed",
        "3",
        "-o",
        out.to_str().unwrap(),
    ])
    .unwrap();
    dispatch(cli).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,accel_x[m/s^2],accel_y[m/s^2],accel_z[m/s^2],tilt_x[rad],tilt_y[rad],azimuth_z[rad]"
    );
    assert_eq!(lines.count(), 1000);
    let cli = Cli::try_parse_args([
        "padsim",
        "psd",
        out.to_str().unwrap(),
        "--compare",
        "weinstock-accel",
        "--column",
        "1",
    ])
    .unwrap();
    dispatch(cli).unwrap();

    let bad = tmp("irregular.csv");
    std::fs::write(&bad, "time_s,x[1]\n0,1\n0.1,2\n0.25,3\n").unwrap();
    let e = error_of(&["psd", bad.to_str().unwrap()]);
    assert!(e.contains("irregular.csv:4"), "{e}");
    let e = error_of(&["psd", tmp("nope.csv").to_str().unwrap()]);
    assert!(e.contains("nope.csv"), "{e}");
}

#[test]
fn a_cause_is_printed_once() {
    // The ground synthesis refuses a stream whose Nyquist frequency is below its f_min: the
    // one-line error names the parameter once, not once per level of the error chain.
    let f = tmp("slow-ground.toml");
    std::fs::write(
        &f,
        "[run]\nduration_s = 700.0\nwarmup_s = 100.0\nground_rate_hz = 1e-7\n\n[platform]\nname = \"bare-floor\"\n",
    )
    .unwrap();
    let e = error_of(&["run", f.to_str().unwrap()]);
    assert_eq!(e.matches("f_min_hz").count(), 1, "{e}");
}
