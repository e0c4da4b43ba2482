//! Full-rate CDR logging on one core: 10 signal channels of one `float64` each, a message on
//! every channel at every step (1 M messages a run), through [`McapLog`] into zstd chunks in
//! memory, as a logged run hands them ([`RunLog::record`]). Throughput in messages per second
//! (the target is ≥ 1.5 M/s; the `mcap` crate alone writes about 1.65 M CDR messages/s here).
//!
//! `cargo bench -p padsim-log --bench cdr_logging`

use std::io::Cursor;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_log::{McapLog, Outcome, RunMeta};
use padsim_testbench::{LogChannel, LogField, LogKind, LogLayout, LogSpec, RunLog};

const STEPS: u64 = 100_000;
const CHANNELS: usize = 10;

fn layout() -> LogLayout {
    LogLayout {
        design: "bench".into(),
        instrument: "none".into(),
        step_s: 0.01,
        warmup_steps: 0,
        total_steps: STEPS,
        exaggeration: 1.0,
        channels: (0..CHANNELS)
            .map(|i| {
                LogChannel::detached(
                    &format!("/bench/signal_{i}"),
                    "a benchmark signal",
                    LogKind::Signal,
                    vec![LogField {
                        name: "value_arcsec".into(),
                        unit: "arcsec".into(),
                        si_per_unit: 4.848_136_811_095_36e-6,
                    }],
                    1,
                    0.01,
                )
            })
            .collect(),
        frames: Vec::new(),
    }
}

fn write_run(layout: &LogLayout, spec: &LogSpec) -> usize {
    let mut log = McapLog::new(Cursor::new(Vec::new()), "bench.mcap", spec, 0.01, &RunMeta::default())
        .unwrap();
    log.begin(layout);
    // A slowly varying signal with noise-like low bits, as a run's are.
    let mut x = 0.123_456_789_f64;
    for step in 1..=STEPS {
        for ch in 0..CHANNELS {
            x = (x * 3.999_999).fract() + 1e-7 * ch as f64;
            log.record(ch, step, &[x * 1e-6]);
        }
    }
    let (c, s) = log.finish(Outcome::Stopped("end of the benchmark")).unwrap();
    assert_eq!(s.messages, STEPS * CHANNELS as u64 + 1);
    c.into_inner().len()
}

fn cdr(c: &mut Criterion) {
    let layout = layout();
    let spec = LogSpec::default();
    let mut g = c.benchmark_group("cdr_10_signals_full_rate");
    g.sample_size(10);
    g.throughput(Throughput::Elements(STEPS * CHANNELS as u64));
    g.bench_function("mcap_log", |b| b.iter(|| write_run(&layout, &spec)));
    g.finish();
}

criterion_group!(benches, cdr);
criterion_main!(benches);
