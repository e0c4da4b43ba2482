//! Full-rate CDR logging on one core: 10 signal channels of one `float64` each, a message on
//! every channel at every step (1 M messages a run), through [`McapLog`] into zstd chunks in
//! memory, as a logged run hands them ([`RunLog::record`]). Throughput in messages per second
//! (the target is ≥ 1.5 M/s), beside the `mcap` crate alone writing the same messages already
//! encoded (`mcap_crate_alone`, the ceiling; about 1.65 M CDR messages/s here).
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
    let mut log = McapLog::new(
        Cursor::new(Vec::new()),
        "bench.mcap",
        spec,
        0.01,
        &RunMeta::default(),
    )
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
    let (c, s) = log
        .finish(Outcome::Stopped("end of the benchmark"))
        .unwrap();
    assert_eq!(s.messages, STEPS * CHANNELS as u64 + 1);
    c.into_inner().len()
}

/// The `mcap` crate alone on the same messages (already encoded): the ceiling.
fn write_raw() -> usize {
    let mut w = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(Some(padsim_log::CHUNK_BYTES))
        .compression_threads(0)
        .compression_level(padsim_log::ZSTD_LEVEL)
        .create(Cursor::new(Vec::new()))
        .unwrap();
    let ids: Vec<u16> = (0..CHANNELS)
        .map(|i| {
            let s = w
                .add_schema(&format!("s{i}"), "ros2msg", b"float64 value_arcsec")
                .unwrap();
            w.add_channel(s, &format!("/bench/signal_{i}"), "cdr", &Default::default())
                .unwrap()
        })
        .collect();
    let mut x = 0.123_456_789_f64;
    let mut buf = [0u8; 20];
    for step in 1..=STEPS {
        for (ch, &id) in ids.iter().enumerate() {
            x = (x * 3.999_999).fract() + 1e-7 * ch as f64;
            let t = step * 10_000_000;
            buf[..4].copy_from_slice(&[0, 1, 0, 0]);
            buf[4..8].copy_from_slice(&((t / 1_000_000_000) as i32).to_le_bytes());
            buf[8..12].copy_from_slice(&((t % 1_000_000_000) as u32).to_le_bytes());
            buf[12..20].copy_from_slice(&(x * 1e-6 / 4.848_136_811_095_36e-6).to_le_bytes());
            let h = mcap::records::MessageHeader {
                channel_id: id,
                sequence: step as u32,
                log_time: t,
                publish_time: t,
            };
            w.write_to_known_channel(&h, &buf).unwrap();
        }
    }
    w.finish().unwrap();
    w.into_inner().into_inner().len()
}

fn cdr(c: &mut Criterion) {
    let layout = layout();
    let spec = LogSpec::default();
    let mut g = c.benchmark_group("cdr_10_signals_full_rate");
    g.sample_size(10);
    g.throughput(Throughput::Elements(STEPS * CHANNELS as u64));
    g.bench_function("mcap_log", |b| b.iter(|| write_run(&layout, &spec)));
    g.bench_function("mcap_crate_alone", |b| b.iter(write_raw));
    g.finish();
}

criterion_group!(benches, cdr);
criterion_main!(benches);
