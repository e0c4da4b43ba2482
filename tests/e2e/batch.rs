//! `padsim batch` and `padsim merge` through the real binary: results (reports, run logs)
//! byte-identical for any `-j`; shards merged equal the whole batch; a run that fails at run time is reported and the
//! others go on; a killed batch resumes without redoing its finished runs; the shipped Slurm
//! script and Kubernetes manifests run as written; and the Monte-Carlo means of
//! `scenarios/sweep-mit-gain.toml` agree with their predictions at every gain.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The binary, with no shard variables of the calling environment.
fn padsim() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_padsim"));
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(v);
    }
    c.stdin(Stdio::null());
    c
}

fn run(c: &mut Command) -> Output {
    let out = c.output().expect("start padsim");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    out
}

/// A fresh, empty scratch folder.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-e2e-batch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Two tiny scenarios: a loop-gain sweep with 2 seeds (4 runs), and a gyro-bias sweep of 3 runs
/// whose middle run passes every check but overflows the open-loop gyro's float angle at
/// t ≈ 73 s (a non-finite state: a failure at run time).
fn write_scenarios(dir: &Path) {
    let common = "[run]\nduration_s = 330.0\nwarmup_s = 200.0\n";
    std::fs::write(
        dir.join("gain.toml"),
        format!(
            "{common}[platform]\nname = \"mit-level-vial\"\n[[procedure]]\nname = \"gyro-drift-filter\"\n\
             params = {{ time_constants_s = [10.0] }}\n[[procedure]]\nname = \"platform-error\"\n\
             [sweep]\nseeds = 2\n\"platform.params.loop_gain_per_s\" = [0.03, 0.06]\n"
        ),
    )
    .unwrap();
    std::fs::write(
        dir.join("overflow.toml"),
        format!(
            "{common}[platform]\nname = \"bare-floor\"\n[instrument]\nname = \"gyro\"\n\
             [instrument.params.sensor]\nloop_mode = \"open-loop\"\ngain = 3000.0\n\
             [[procedure]]\nname = \"gyro-drift-filter\"\nparams = {{ time_constants_s = [10.0] }}\n\
             [sweep]\n\"instrument.params.sensor.bias_deg_per_hr\" = [0.0, 1.7e308, 1.0]\n"
        ),
    )
    .unwrap();
}

/// Every file under `dir` (relative path → bytes).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

fn batch(inputs: &[&Path], out: &Path, extra: &[&str]) -> Output {
    let mut c = padsim();
    c.arg("batch").args(inputs).arg("-o").arg(out).args(extra);
    run(&mut c)
}

const FAILED_ID: &str = "overflow/bias_deg_per_hr=1.7e308";

#[test]
fn batch_is_byte_identical_for_any_jobs_shards_merge_into_it_and_a_failed_run_stops_nothing() {
    let dir = scratch("jobs");
    write_scenarios(&dir);
    let one = dir.join("j1");
    let two = dir.join("j2");
    let a = batch(&[&dir], &one, &["-j", "1", "--quiet"]);
    let b = batch(&[&dir], &two, &["-j", "2"]);
    // The failed run: reported once, the exit code says so, every other run has its report.
    for out in [&a, &b] {
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            err.matches(&format!(
                "error: run `{FAILED_ID}`: design `bare-floor`: non-finite state in block `gyro`"
            ))
            .count(),
            1,
            "{err}"
        );
    }
    let s = summary(&one);
    assert_eq!(s["runs_total"], 7);
    assert_eq!((s["ok"].as_u64(), s["failed"].as_u64()), (Some(6), Some(1)));
    let failed: Vec<&serde_json::Value> = s["runs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| !r["error"].is_null())
        .collect();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["id"], FAILED_ID);
    assert!(
        std::fs::read_to_string(one.join("summary.md"))
            .unwrap()
            .contains(&format!(
                "- `{FAILED_ID}`: design `bare-floor`: non-finite state"
            ))
    );
    assert!(!one.join(FAILED_ID).join("report.json").exists());
    assert!(one.join("overflow/bias_deg_per_hr=1/report.json").exists());
    assert!(
        one.join("gain/loop_gain_per_s=0.06/seed=1/report.json")
            .exists()
    );

    // -j 1 and -j 2: the same bytes, summaries, reports and run logs alike (the failed run's
    // log too: it ends with its failure).
    let (f1, f2) = (files(&one), files(&two));
    assert_eq!(f1.len(), 6 + 3 + 7);
    assert!(one.join(FAILED_ID).join("run.mcap").exists());
    assert_eq!(f1.keys().collect::<Vec<_>>(), f2.keys().collect::<Vec<_>>());
    for (name, bytes) in &f1 {
        assert!(bytes == &f2[name], "{name} differs between -j 1 and -j 2");
    }
    let csv = String::from_utf8(f1["summary.csv"].clone()).unwrap();
    println!(
        "summary.csv: {} lines, {} bytes, identical for -j 1 and -j 2",
        csv.lines().count(),
        csv.len()
    );

    // Shards 1/3, 2/3, 3/3, merged: the unsharded batch, byte for byte.
    let mut shards = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("shard{k}"));
        let o = batch(
            &[&dir],
            &d,
            &["--shard", &format!("{k}/3"), "--quiet", "-j", "1"],
        );
        let s = summary(&d);
        assert_eq!(s["shard"]["index"], k);
        assert_eq!(s["listed"].as_u64(), Some(if k == 1 { 3 } else { 2 }));
        // The failed run (index 5) is in shard 3.
        assert_eq!(
            o.status.code(),
            Some(if k == 3 { 1 } else { 0 }),
            "shard {k}"
        );
        shards.push(d);
    }
    let merged = dir.join("merged");
    let mut c = padsim();
    c.arg("merge").args(&shards).arg("-o").arg(&merged);
    let m = run(&mut c);
    assert_eq!(
        m.status.code(),
        Some(1),
        "the merged batch has a failed run"
    );
    let fm = files(&merged);
    assert_eq!(fm.keys().collect::<Vec<_>>(), f1.keys().collect::<Vec<_>>());
    for (name, bytes) in &f1 {
        assert!(
            bytes == &fm[name],
            "{name} differs between the merge and the batch"
        );
    }
    // Shards of another batch are refused; so is a merge with a shard missing.
    let mut c = padsim();
    c.arg("merge")
        .arg(&shards[0])
        .arg(&shards[1])
        .arg("-o")
        .arg(dir.join("partial"));
    let p = run(&mut c);
    assert_eq!(p.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&p.stderr)
            .contains("2 of the batch's 7 runs are in none of the summaries given"),
        "{}",
        String::from_utf8_lossy(&p.stderr)
    );
}

#[test]
fn a_killed_batch_resumes_without_redoing_finished_runs() {
    let dir = scratch("kill");
    // Six equal runs of about half a second each, one at a time.
    std::fs::write(
        dir.join("seeds.toml"),
        "[run]\nduration_s = 3000.0\nwarmup_s = 120.0\n[platform]\nname = \"mit-level-vial\"\n\
         [[procedure]]\nname = \"platform-error\"\n[sweep]\nseeds = 6\n",
    )
    .unwrap();
    let out = dir.join("out");
    let reports = || -> Vec<PathBuf> {
        (0..6)
            .map(|k| out.join(format!("seeds/seed={k}/report.json")))
            .filter(|p| p.exists())
            .collect()
    };
    let mut child = padsim()
        .arg("batch")
        .arg(dir.join("seeds.toml"))
        .args(["-o"])
        .arg(&out)
        .args(["-j", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while reports().is_empty() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before it could be killed"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no report after 60 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = reports();
    assert!(
        !finished.is_empty() && finished.len() < 6,
        "killed after {} of 6 runs",
        finished.len()
    );
    assert!(
        !out.join("summary.json").exists(),
        "killed before the summaries"
    );
    let stamps: Vec<(PathBuf, SystemTime, Vec<u8>)> = finished
        .iter()
        .map(|p| {
            (
                p.clone(),
                std::fs::metadata(p).unwrap().modified().unwrap(),
                std::fs::read(p).unwrap(),
            )
        })
        .collect();
    // Every report there is complete (written atomically).
    for (p, _, bytes) in &stamps {
        serde_json::from_slice::<serde_json::Value>(bytes)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    std::thread::sleep(Duration::from_millis(20));
    let again = batch(&[&dir.join("seeds.toml")], &out, &["-j", "1"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let err = String::from_utf8_lossy(&again.stderr);
    let want = format!(
        "{} to run on 1 thread(s), {} done already",
        6 - stamps.len(),
        stamps.len()
    );
    assert!(err.contains(&want), "want `{want}` in: {err}");
    for (p, modified, bytes) in &stamps {
        assert_eq!(
            std::fs::metadata(p).unwrap().modified().unwrap(),
            *modified,
            "{} was written again",
            p.display()
        );
        assert_eq!(&std::fs::read(p).unwrap(), bytes);
    }
    assert_eq!(reports().len(), 6);
    let s = summary(&out);
    assert_eq!((s["listed"].as_u64(), s["ok"].as_u64()), (Some(6), Some(6)));
    assert_eq!(s["seed_statistics"][0]["metrics"][0]["n"], 6);
    println!(
        "killed after {} of 6 runs; the re-run ran the other {}",
        stamps.len(),
        6 - stamps.len()
    );
}

/// Runs `padsim batch` unsharded into `dir/whole`, for comparing the cluster scripts' merges.
#[test]
fn sigterm_stops_a_batch_of_unlogged_runs_at_once() {
    // Two runs of ~10⁸ steps each without a run log: they stop on the signal's flag within a
    // progress chunk, and the batch exits 128 + 15 without a summary of the partial batch.
    let dir = scratch("sigterm");
    std::fs::write(
        dir.join("long.toml"),
        "[run]\nduration_s = 1000000.0\nwarmup_s = 120.0\n[log]\nenabled = false\n\
         [platform]\nname = \"mit-level-vial\"\n[[procedure]]\nname = \"platform-error\"\n\
         [sweep]\nseeds = 2\n",
    )
    .unwrap();
    let out = dir.join("out");
    let child = padsim()
        .arg("batch")
        .arg(dir.join("long.toml"))
        .args(["-o"])
        .arg(&out)
        .args(["-j", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let pid = child.id().to_string();
    let sent = Instant::now();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let o = child.wait_with_output().unwrap();
    let waited = sent.elapsed();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{err}");
    assert!(
        err.contains("terminated by SIGTERM") || err.contains("interrupted by SIGTERM"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        !out.join("summary.json").exists(),
        "no summary of a partial batch"
    );
    // A run left alone would take minutes; stopping takes one progress chunk.
    assert!(waited < Duration::from_secs(30), "stopped after {waited:?}");
    eprintln!("SIGTERM: the batch stopped {waited:?} after the signal");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn whole_batch(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let whole = dir.join("whole");
    let o = batch(&[dir], &whole, &["--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    files(&whole)
}

fn assert_same_folder(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, what: &str) {
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{what}"
    );
    for (name, bytes) in a {
        assert!(
            bytes == &b[name],
            "{what}: {name} differs from the unsharded batch"
        );
    }
}

#[test]
fn the_slurm_array_script_runs_its_shards_and_its_merge() {
    let dir = scratch("slurm");
    let scen = dir.join("scenarios");
    std::fs::create_dir_all(&scen).unwrap();
    write_scenarios(&scen);
    let whole = whole_batch(&scen);
    let script = root().join("tools/slurm/padsim-array.sbatch");
    let out = dir.join("out");
    // `sbatch --array=0-2 padsim-array.sbatch DIR`, by hand: each task with Slurm's variables.
    for task in 0..3 {
        let o = run(Command::new("bash")
            .arg(&script)
            .arg(&scen)
            .env("PADSIM", env!("CARGO_BIN_EXE_padsim"))
            .env("PADSIM_OUT", &out)
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SLURM_ARRAY_TASK_MIN", "0")
            .env("SLURM_ARRAY_TASK_MAX", "2")
            .env("SLURM_CPUS_PER_TASK", "1")
            .env_remove("JOB_COMPLETION_INDEX"));
        // The failed run (index 5) is task 2's.
        assert_eq!(
            o.status.code(),
            Some(if task == 2 { 1 } else { 0 }),
            "task {task}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            summary(&out.join(format!("shard-{task}")))["shard"]["index"],
            task + 1
        );
    }
    // The merge job: the same script without an array.
    let o = run(Command::new("bash")
        .arg(&script)
        .env("PADSIM", env!("CARGO_BIN_EXE_padsim"))
        .env("PADSIM_OUT", &out)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT"));
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_same_folder(&whole, &files(&out.join("all")), "slurm merge");
}

/// The strings of a YAML flow sequence written as a JSON array (`args: ["a", "b"]`).
fn yaml_list(text: &str, key: &str) -> Vec<String> {
    let line = text
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix(&format!("{key}:")))
        .unwrap_or_else(|| panic!("no `{key}:` line"));
    serde_json::from_str(line.trim()).unwrap()
}

fn yaml_number(text: &str, key: &str) -> usize {
    text.lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix(&format!("{key}:")))
        .unwrap_or_else(|| panic!("no `{key}:` line"))
        .trim()
        .parse()
        .unwrap()
}

#[test]
fn the_kubernetes_indexed_job_runs_its_shards_and_its_merge() {
    let dir = scratch("k8s");
    let scen = dir.join("scenarios");
    std::fs::create_dir_all(&scen).unwrap();
    write_scenarios(&scen);
    let whole = whole_batch(&scen);
    let job = std::fs::read_to_string(root().join("tools/k8s/padsim-indexed-job.yaml")).unwrap();
    let command = yaml_list(&job, "command");
    assert_eq!(command, ["padsim"]);
    let args = yaml_list(&job, "args");
    let completions = yaml_number(&job, "completions");
    let at = args.iter().position(|a| a == "--shard-count").unwrap();
    assert_eq!(
        args[at + 1].parse::<usize>().unwrap(),
        completions,
        "--shard-count = completions"
    );
    let out = dir.join("out");
    let local = |a: &str, index: usize| -> String {
        if a.ends_with(".toml") {
            scen.display().to_string()
        } else if let Some(rest) = a.strip_prefix("/out") {
            format!(
                "{}{}",
                out.display(),
                rest.replace("$(JOB_COMPLETION_INDEX)", &index.to_string())
            )
        } else {
            a.to_string()
        }
    };
    for index in 0..completions {
        let mut c = padsim();
        c.args(args.iter().map(|a| local(a, index)))
            .env("JOB_COMPLETION_INDEX", index.to_string());
        let o = run(&mut c);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let merge = std::fs::read_to_string(root().join("tools/k8s/padsim-merge-job.yaml")).unwrap();
    let merge = yaml_list(&merge, "command");
    assert_eq!(&merge[..2], ["sh", "-c"]);
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_padsim")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = run(Command::new("sh")
        .arg("-c")
        .arg(merge[2].replace("/out", &out.display().to_string()))
        .env("PATH", path));
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_same_folder(&whole, &files(&out.join("all")), "kubernetes merge");
}

#[test]
fn sweeps_are_listed_by_dump_and_refused_by_run() {
    let dir = scratch("dump");
    write_scenarios(&dir);
    let o = run(padsim()
        .arg("dump")
        .arg("--expand")
        .arg(dir.join("gain.toml")));
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5, "{text}");
    assert!(lines[0].starts_with("index  id  "), "{text}");
    assert!(
        lines[0].ends_with("platform.params.loop_gain_per_s"),
        "{text}"
    );
    assert!(
        lines[4].starts_with("3      gain/loop_gain_per_s=0.06/seed=1  "),
        "{text}"
    );
    let seed = padsim_scenario::replica_seed(1, 1).to_string();
    assert!(
        lines[4].contains(&seed) && lines[4].ends_with("0.06"),
        "{text}"
    );
    // One run dumped is a scenario of its own.
    let o = run(padsim()
        .arg("dump")
        .args(["--run", "gain/loop_gain_per_s=0.06/seed=1"])
        .arg(dir.join("gain.toml")));
    assert!(o.status.success());
    let one = padsim_scenario::parse(
        std::str::from_utf8(&o.stdout).unwrap(),
        &dir.join("one.toml"),
    )
    .unwrap();
    assert_eq!(one.spec.run.seed, padsim_scenario::replica_seed(1, 1));
    let o = run(padsim().arg("run").arg(dir.join("gain.toml")));
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("gain.toml:") && err.contains(": sweep: this scenario has a [sweep]"),
        "{err}"
    );
}

/// The two-sided Student-t quantile: the `t` with `P(|T| ≤ t) = 1 − alpha` for `dof` degrees
/// of freedom, by bisection on the CDF (the density integrated with Simpson's rule).
fn student_t_two_sided(alpha: f64, dof: f64) -> f64 {
    let ln_gamma = |x: f64| -> f64 {
        // Lanczos (g = 7, n = 9).
        const C: [f64; 9] = [
            0.999_999_999_999_809_9,
            676.520_368_121_885_1,
            -1_259.139_216_722_402_8,
            771.323_428_777_653_1,
            -176.615_029_162_140_6,
            12.507_343_278_686_905,
            -0.138_571_095_265_720_12,
            9.984_369_578_019_572e-6,
            1.505_632_735_149_311_6e-7,
        ];
        let x = x - 1.0;
        let mut a = C[0];
        let t = x + 7.5;
        for (i, c) in C.iter().enumerate().skip(1) {
            a += c / (x + i as f64);
        }
        0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
    };
    let norm = (ln_gamma((dof + 1.0) / 2.0) - ln_gamma(dof / 2.0)).exp()
        / (dof * std::f64::consts::PI).sqrt();
    let pdf = |x: f64| norm * (1.0 + x * x / dof).powf(-(dof + 1.0) / 2.0);
    // P(|T| ≤ t) = 2 ∫₀ᵗ pdf.
    let inside = |t: f64| {
        let n = 4000;
        let h = t / n as f64;
        let mut s = pdf(0.0) + pdf(t);
        for i in 1..n {
            s += pdf(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        2.0 * s * h / 3.0
    };
    let (mut lo, mut hi) = (0.0, 100.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if inside(mid) < 1.0 - alpha {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn student_t_quantiles_match_the_tables() {
    assert!((student_t_two_sided(0.05, 7.0) - 2.365).abs() < 1e-3);
    assert!((student_t_two_sided(0.01, 7.0) - 3.499).abs() < 1e-3);
    assert!((student_t_two_sided(0.05, 1e6) - 1.960).abs() < 1e-3);
}

#[test]
fn mit_gain_sweep_means_over_seeds_agree_with_their_predictions() {
    let dir = scratch("mit-gain");
    let out = dir.join("out");
    // Shortened to 20 minutes (10 of them measured) per run: 40 runs. (Shorter runs bring
    // out the rms estimator's own bias: the mean of a run's rms over seeds sits below the
    // square root of the expected mean square, the prediction, by about ε²/2 of it, ε the runs'
    // relative standard error.)
    let o = batch(
        &[&root().join("scenarios/sweep-mit-gain.toml")],
        &out,
        &["--duration-s", "1200", "--quiet", "-j", "2"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&out);
    assert_eq!(s["runs_total"], 40);
    let points = s["seed_statistics"].as_array().unwrap();
    assert_eq!(points.len(), 5, "five gains");
    let comparisons: usize = points
        .iter()
        .map(|p| p["metrics"].as_array().unwrap().len())
        .sum();
    // Each point's mean over n seeds against its prediction, in units of the standard error of
    // the mean (sample std / √n, n − 1 degrees of freedom): the two-sided Student-t bound for a
    // 1 % chance, shared (Bonferroni) over all the comparisons, that any one exceeds it.
    let n = 8.0;
    let alpha = 0.01 / comparisons as f64;
    let k = student_t_two_sided(alpha, n - 1.0);
    println!(
        "{comparisons} comparisons, {n} seeds each: tolerance {k:.2} standard errors of the mean"
    );
    for p in points {
        assert_eq!(p["runs"], 8);
        assert_eq!(p["failed"], 0);
        for m in p["metrics"].as_array().unwrap() {
            assert_eq!(m["n"], 8);
            let mean = m["mean"].as_f64().unwrap();
            let se = m["std_error"].as_f64().unwrap();
            // Not null: the prediction is the same for every seed of the point.
            let predicted = m["predicted"].as_f64().expect("one prediction per point");
            let z = (mean - predicted) / se;
            println!(
                "{} {}: mean {mean:.4} ± {se:.4} over 8 seeds, predicted {predicted:.4}, z {z:+.2} (spread {:.4}, runs' std_error {:.4})",
                p["point_id"].as_str().unwrap(),
                m["name"].as_str().unwrap(),
                m["spread"].as_f64().unwrap(),
                m["mean_run_std_error"].as_f64().unwrap()
            );
            assert!(z.abs() <= k, "{}: {m}", p["point_id"]);
        }
    }
}
