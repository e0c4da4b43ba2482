//! What a run log costs: one simulated hour (after a 10-minute warm-up) of `mit-level-vial`
//! (ground at 100 Hz, RK4 step 0.01 s, prediction included) with logging off, with the default
//! `[log]` (every channel at 1 Hz), and at full rate (every channel at every step), the log
//! written to memory (zstd chunks, as to a file). Throughput in integrator steps per second;
//! report the logged runs as ratios to the run without logging of the same invocation.
//!
//! `cargo bench --bench logging`

use std::io::Cursor;
use std::sync::atomic::AtomicBool;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_log::{McapLog, Outcome, RunMeta};
use padsim_platforms::Design;
use padsim_testbench::{RunSpec, run_logged, run_with_progress};

fn logged(spec: &RunSpec) -> usize {
    let mut log = McapLog::new(
        Cursor::new(Vec::new()),
        "bench.mcap",
        &spec.log,
        spec.run.step_s,
        &RunMeta::default(),
    )
    .unwrap();
    let stop = AtomicBool::new(false);
    let report = run_logged(spec, &|_, _| {}, &mut log, &stop).unwrap();
    let (cursor, _) = log.finish(Outcome::Completed(&report)).unwrap();
    cursor.into_inner().len()
}

fn logging(c: &mut Criterion) {
    let mut g = c.benchmark_group("mit_1h_logging");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(20));
    let mut spec = RunSpec {
        platform: Design::named("mit-level-vial").unwrap(),
        ..Default::default()
    };
    spec.run.duration_s = 4200.0;
    spec.run.warmup_s = 600.0;
    let steps = (spec.run.duration_s / spec.run.step_s).round() as u64;
    g.throughput(Throughput::Elements(steps));
    g.bench_function("off", |b| {
        b.iter(|| run_with_progress(&spec, &|_, _| {}).unwrap())
    });
    g.bench_function("default_1hz", |b| b.iter(|| logged(&spec)));
    let mut full = spec.clone();
    full.log.rate_hz = 1.0 / spec.run.step_s;
    g.bench_function("full_rate", |b| b.iter(|| logged(&full)));
    g.finish();
}

criterion_group!(benches, logging);
criterion_main!(benches);
