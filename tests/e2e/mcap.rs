//! Run logs through the real binary: a run killed with SIGKILL leaves a `run.mcap.partial`
//! that a streaming reader reads to its last closed chunk (only the chunk being written is
//! lost); SIGTERM ends a run with its log finished cleanly; the same scenario and seed give a
//! byte-identical `run.mcap`, and the same scenario from another path differs only in the
//! metadata field that names the path; a run longer than MCAP's time limit is refused before
//! it starts unless `[log]` sets a coarser time.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn padsim() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_padsim"));
    c.stdin(Stdio::null());
    c
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-e2e-mcap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A day of the MIT platform (no comparison) logged at 10 Hz, a crash-safe point every 5 s.
const LONG: &str = "[run]\nduration_s = 86400.0\n[platform]\nname = \"mit-level-vial\"\n\
                    [log]\nrate_hz = 10.0\nchunk_s = 5.0\n";

/// Start `padsim run` on `scenario` into `out`, and wait until its log has `bytes` bytes.
fn start_until(scenario: &Path, out: &Path, bytes: u64) -> std::process::Child {
    let child = padsim()
        .args([
            "run",
            scenario.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--no-plots",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let partial = out.join("run.mcap.partial");
    let t0 = Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) < bytes {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the log did not grow"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

/// Walk the file's records by their framing (opcode, u64 length) from after the magic: the
/// offset and opcode of the first record that does not fit, if any.
fn truncated_record(bytes: &[u8]) -> Option<(usize, u8, u64)> {
    let mut off = 8;
    while off + 9 <= bytes.len() {
        let op = bytes[off];
        let len = u64::from_le_bytes(bytes[off + 1..off + 9].try_into().unwrap());
        // An open chunk still has its placeholder length (u64::MAX).
        if (off as u64 + 9).saturating_add(len) > bytes.len() as u64 {
            return Some((off, op, len));
        }
        off += 9 + len as usize;
    }
    (off < bytes.len()).then(|| (off, bytes[off], 0))
}

#[test]
fn a_run_killed_with_sigkill_is_readable_to_its_last_closed_chunk() {
    let dir = scratch("sigkill");
    let scenario = dir.join("long.toml");
    std::fs::write(&scenario, LONG).unwrap();
    let out = dir.join("out");
    let mut child = start_until(&scenario, &out, 800_000);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!out.join("run.mcap").exists());
    let bytes = std::fs::read(out.join("run.mcap.partial")).unwrap();
    // No summary: the file was never finished.
    assert!(mcap::Summary::read(&bytes).is_err() || mcap::Summary::read(&bytes).unwrap().is_none());
    // The records: every complete chunk and its message indexes, then one record cut short —
    // the chunk being written (opcode 0x06) or an index after it (0x07).
    let mut chunks = 0;
    let mut indexed = 0u64;
    for r in mcap::read::LinearReader::new_with_options(
        &bytes,
        mcap::read::Options::IgnoreEndMagic.into(),
    )
    .unwrap()
    {
        match r {
            Ok(mcap::records::Record::Chunk { .. }) => chunks += 1,
            Ok(mcap::records::Record::MessageIndex(ix)) => indexed += ix.records.len() as u64,
            Ok(_) => {}
            Err(_) => break,
        }
    }
    assert!(chunks >= 5, "{chunks} chunks before the kill");
    let (off, op, len) = truncated_record(&bytes).expect("a record cut short");
    assert!(op == 0x06 || op == 0x07, "cut in record opcode {op:#x}");
    let lost = bytes.len() - off;
    if op == 0x06 {
        assert!(
            (lost as u64) < 9u64.saturating_add(len),
            "one chunk, cut short"
        );
        // The open chunk, whose length the writer fills in when it closes it.
        assert!(len == u64::MAX || lost < 2 << 20, "{len} {lost}");
    }
    // A streaming reader recovers every message of the closed chunks, in order, no gap.
    let mut times: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut recovered = 0u64;
    for m in
        mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::IgnoreEndMagic.into())
            .unwrap()
    {
        let Ok(m) = m else { break };
        recovered += 1;
        times
            .entry(m.channel.topic.clone())
            .or_default()
            .push(m.log_time);
    }
    if op == 0x06 {
        assert_eq!(recovered, indexed, "every message of the closed chunks");
    } else {
        assert!(recovered >= indexed);
    }
    let delta = &times["/platform/error_angle"];
    assert!(delta.len() > 100);
    for (k, t) in delta.iter().enumerate() {
        assert_eq!(
            *t,
            (k as u64 + 1) * 100_000_000,
            "message {k} of /platform/error_angle"
        );
    }
    // Recovered: at least the first closed chunks (5 s of log time each).
    let last = *delta.last().unwrap();
    assert!(recovered > 0 && last >= 5 * 5_000_000_000);
    eprintln!(
        "killed: {chunks} closed chunks, {recovered} messages recovered to log time {} s; the open \
         chunk's last {lost} bytes lost (record opcode {op:#x})",
        last as f64 * 1e-9
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigterm_ends_a_run_with_its_log_finished() {
    let dir = scratch("sigterm");
    let scenario = dir.join("long.toml");
    std::fs::write(&scenario, LONG).unwrap();
    let out = dir.join("out");
    let child = start_until(&scenario, &out, 200_000);
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("terminated by SIGTERM at t = "), "{err}");
    assert!(err.contains("run.mcap finished cleanly"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.join("report.json").exists());
    let bytes = std::fs::read(out.join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a finished file");
    let end = summary
        .metadata_indexes
        .iter()
        .find(|m| m.name == "padsim.end")
        .map(|ix| mcap::read::metadata(&bytes, ix).unwrap())
        .expect("padsim.end");
    assert!(
        end.metadata["status"].starts_with("stopped: terminated by SIGTERM"),
        "{end:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Topic, log time and bytes of every message; attachments; metadata.
type Content = (
    Vec<(String, u64, Vec<u8>)>,
    Vec<(String, Vec<u8>)>,
    BTreeMap<String, BTreeMap<String, String>>,
);

fn content(path: &Path) -> Content {
    let bytes = std::fs::read(path).unwrap();
    let s = mcap::Summary::read(&bytes).unwrap().unwrap();
    let msgs = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect();
    let att = s
        .attachment_indexes
        .iter()
        .map(|ix| {
            let a = mcap::read::attachment(&bytes, ix).unwrap();
            (a.name.clone(), a.data.into_owned())
        })
        .collect();
    let meta = s
        .metadata_indexes
        .iter()
        .map(|ix| {
            let m = mcap::read::metadata(&bytes, ix).unwrap();
            (m.name, m.metadata)
        })
        .collect();
    (msgs, att, meta)
}

#[test]
fn the_same_scenario_and_seed_give_the_same_log() {
    let dir = scratch("determinism");
    let text = "[run]\nduration_s = 700.0\n[platform]\nname = \"gyro-accel-servo\"\n[log]\nrate_hz = 5.0\n";
    std::fs::create_dir_all(dir.join("elsewhere")).unwrap();
    let a_file = dir.join("s.toml");
    let b_file = dir.join("elsewhere").join("s.toml");
    std::fs::write(&a_file, text).unwrap();
    std::fs::write(&b_file, text).unwrap();
    let run = |file: &Path, out: &str| {
        let o = padsim()
            .current_dir(&dir)
            .args([
                "run",
                file.file_name().unwrap().to_str().unwrap(),
                "-o",
                out,
                "--no-plots",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        dir.join(out).join("run.mcap")
    };
    let a = run(&a_file, "a");
    let b = run(&a_file, "b");
    assert!(
        std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
        "not byte-identical"
    );
    // The same scenario through another path: only `padsim.scenario_file` differs.
    let o = padsim()
        .current_dir(&dir)
        .args(["run", "elsewhere/s.toml", "-o", "c", "--no-plots"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let (ma, aa, mut meta_a) = content(&a);
    let (mc, ac, mut meta_c) = content(&dir.join("c").join("run.mcap"));
    assert!(ma == mc, "messages differ");
    assert_eq!(aa, ac);
    assert_eq!(meta_a["padsim"]["scenario_file"], "s.toml");
    assert_eq!(meta_c["padsim"]["scenario_file"], "elsewhere/s.toml");
    meta_a.get_mut("padsim").unwrap().remove("scenario_file");
    meta_c.get_mut("padsim").unwrap().remove("scenario_file");
    assert_eq!(meta_a, meta_c);
    // The metadata: the resolved scenario with every default, seed, version, revision.
    let resolved = &meta_a["padsim.scenario"]["resolved.toml"];
    assert!(
        resolved.contains("seed = 1")
            && resolved.contains("[log]")
            && resolved.contains("rate_hz = 5.0")
    );
    for k in [
        "seed",
        "padsim_version",
        "git_revision",
        "design",
        "spec_hash",
    ] {
        assert!(meta_a["padsim"].contains_key(k), "{k}");
    }
    assert_eq!(aa[0].1, text.as_bytes());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_past_mcaps_time_limit_is_refused_unless_the_log_time_is_coarser() {
    let dir = scratch("limit");
    let long = dir.join("long.toml");
    std::fs::write(&long, "[run]\nduration_s = 1.0e7\n").unwrap();
    let o = padsim()
        .args([
            "run",
            long.to_str().unwrap(),
            "-o",
            dir.join("o").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("run.duration_s: 10000000 s is 115.7 days of log time"),
        "{err}"
    );
    assert!(!dir.join("o").join("run.mcap.partial").exists());
    std::fs::write(
        &long,
        "[run]\nduration_s = 1.0e7\n[log]\ntime_scale = 2.0\n",
    )
    .unwrap();
    let o = padsim()
        .args(["validate", long.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(&long, "[run]\nduration_s = 1.0e7\n[log]\nenabled = false\n").unwrap();
    let o = padsim()
        .args(["validate", long.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}
