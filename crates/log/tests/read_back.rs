//! A logged run read back with the `mcap` crate's readers and a CDR decoder written here from
//! the CDR rules (not the writer's code): the schemas carry Foxglove's well-known names and
//! fields, every message's log time equals its publish time and its own stamp and grows
//! monotonically, each channel has the messages its decimation gives (the summary's statistics
//! agree), the CDR decodes to exactly the values the run handed the log, the chunks close at
//! the crash-safe points, the same spec gives the same bytes, the log changes no value of the
//! report, a panic still leaves a valid file and a full disk is an error naming the file.

use std::collections::BTreeMap;
use std::io::{Cursor, Seek, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use padsim_log::{LogError, McapLog, Outcome, RunMeta, json};
use padsim_platforms::Design;
use padsim_testbench::{
    EventLevel, LogKind, LogLayout, RunLog, RunSpec, log_layout, run, run_logged,
};

/// A short run of `design`: 700 s with 600 s of warm-up, logged at 2 Hz (the traces at 1 Hz).
fn spec(design: &str) -> RunSpec {
    let mut s = RunSpec {
        platform: Design::named(design).unwrap(),
        ..Default::default()
    };
    s.run.duration_s = 700.0;
    s.log.rate_hz = 2.0;
    s.log.chunk_s = 50.0;
    s.log.channels.insert(
        "/procedure/gyro-drift-filter/tau_10s".into(),
        padsim_testbench::LogChannelSpec {
            rate_hz: Some(1.0),
            off: false,
        },
    );
    s
}

fn meta() -> RunMeta {
    let mut m = BTreeMap::new();
    m.insert("seed".to_string(), "1".to_string());
    RunMeta {
        records: vec![("padsim".into(), m)],
        attachments: vec![(
            "scenario.toml".into(),
            "application/toml".into(),
            b"[run]\n".to_vec(),
        )],
    }
}

/// What the run handed the log, beside the log itself.
struct Tee<L> {
    inner: L,
    layout: Option<LogLayout>,
    records: Vec<(usize, u64, Vec<f64>)>,
    events: Vec<(u64, String)>,
}

impl<L: RunLog> RunLog for Tee<L> {
    fn begin(&mut self, layout: &LogLayout) {
        self.layout = Some(layout.clone());
        self.inner.begin(layout);
    }
    fn record(&mut self, channel: usize, step: u64, values: &[f64]) {
        self.records.push((channel, step, values.to_vec()));
        self.inner.record(channel, step, values);
    }
    fn event(&mut self, step: u64, level: EventLevel, text: &str) {
        self.events.push((step, text.to_string()));
        self.inner.event(step, level, text);
    }
}

struct Logged {
    bytes: Vec<u8>,
    layout: LogLayout,
    records: Vec<(usize, u64, Vec<f64>)>,
    report: padsim_testbench::RunReport,
}

fn logged(spec: &RunSpec) -> Logged {
    let log = McapLog::new(
        Cursor::new(Vec::new()),
        "test.mcap",
        &spec.log,
        spec.run.step_s,
        &meta(),
    )
    .unwrap();
    let mut tee = Tee {
        inner: log,
        layout: None,
        records: Vec::new(),
        events: Vec::new(),
    };
    let stop = AtomicBool::new(false);
    let report = run_logged(spec, &|_, _| {}, &mut tee, &stop).unwrap();
    assert!(tee.events.iter().any(|(_, t)| t.contains("warm-up ended")));
    let (cursor, summary) = tee.inner.finish(Outcome::Completed(&report)).unwrap();
    assert_eq!(summary.wall_closed_chunks, 0);
    Logged {
        bytes: cursor.into_inner(),
        layout: tee.layout.unwrap(),
        records: tee.records,
        report,
    }
}

/// CDR, little endian: a 4-byte encapsulation header, then each field aligned to its size
/// counted from after the header.
struct CdrReader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> CdrReader<'a> {
    fn new(b: &'a [u8]) -> Self {
        assert_eq!(&b[..4], &[0, 1, 0, 0], "CDR_LE encapsulation");
        CdrReader { b, pos: 4 }
    }
    fn take(&mut self, n: usize) -> &'a [u8] {
        let off = self.pos - 4;
        self.pos += (n - off % n) % n;
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        s
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.take(4).try_into().unwrap())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take(4).try_into().unwrap())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take(8).try_into().unwrap())
    }
    fn done(&self) -> bool {
        self.pos == self.b.len()
    }
}

#[test]
fn a_logged_run_reads_back_exactly() {
    let spec = spec("mit-level-vial");
    let l = logged(&spec);
    let layout = &l.layout;
    let step_ns = 10_000_000u64;
    // The log changes nothing the run computes.
    assert_eq!(l.report, run(&spec).unwrap());

    let summary = mcap::Summary::read(&l.bytes).unwrap().expect("a summary");
    let stats = summary.stats.as_ref().expect("statistics");
    assert!(!summary.chunk_indexes.is_empty());
    let by_topic: BTreeMap<&str, &Arc<mcap::Channel>> = summary
        .channels
        .values()
        .map(|c| (c.topic.as_str(), c))
        .collect();
    assert_eq!(by_topic.len(), layout.channels.len() + 2);
    for c in &layout.channels {
        let ch = by_topic[c.topic.as_str()];
        let schema = ch.schema.as_ref().unwrap();
        match c.kind {
            LogKind::Signal => {
                assert_eq!(ch.message_encoding, "cdr");
                assert_eq!(schema.encoding, "ros2msg");
                let text = std::str::from_utf8(&schema.data).unwrap();
                assert!(text.contains("builtin_interfaces/Time timestamp\n"));
                assert!(
                    text.contains("\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n")
                );
                for f in &c.fields {
                    assert!(text.contains(&format!("\nfloat64 {} ", f.name)), "{text}");
                }
            }
            LogKind::Transforms => {
                assert_eq!(
                    (ch.message_encoding.as_str(), schema.name.as_str()),
                    ("json", "foxglove.FrameTransform")
                );
                assert_eq!(&schema.data[..], json::FRAME_TRANSFORM_SCHEMA.as_bytes());
            }
            LogKind::Scene => {
                assert_eq!(schema.name, "foxglove.SceneUpdate");
                assert_eq!(&schema.data[..], json::SCENE_UPDATE_SCHEMA.as_bytes());
            }
        }
        assert_eq!(
            schema.encoding == "jsonschema",
            ch.message_encoding == "json"
        );
    }
    assert_eq!(
        by_topic["/events"].schema.as_ref().unwrap().name,
        "foxglove.Log"
    );
    // The plotted channels the layout promises.
    for t in [
        "/ground/attitude",
        "/platform/error_angle",
        "/instrument/indicated_error",
        "/tf",
        "/scene",
    ] {
        assert!(layout.channel(t).is_some(), "{t}");
    }
    assert_eq!(
        layout.channel("/platform/error_angle").unwrap().fields[0].name,
        "x_arcsec"
    );
    assert_eq!(
        layout.channel("/ground/rate").unwrap().fields[1].name,
        "y_deg_per_hr"
    );
    // No block port logged twice (the indicated error is the instrument's, not `/gyro_error/y`).
    assert!(layout.channel("/gyro_error/y").is_none());

    // Every message: log time = publish time = its stamp, monotone; CDR = what the run gave.
    let topic_of: BTreeMap<u16, &str> = summary
        .channels
        .values()
        .map(|c| (c.id, c.topic.as_str()))
        .collect();
    let index_of: BTreeMap<&str, usize> = layout
        .channels
        .iter()
        .enumerate()
        .map(|(i, c)| (c.topic.as_str(), i))
        .collect();
    let mut expected: BTreeMap<usize, Vec<(u64, Vec<f64>)>> = BTreeMap::new();
    for (ch, step, v) in &l.records {
        expected.entry(*ch).or_default().push((*step, v.clone()));
    }
    let mut seen: BTreeMap<usize, usize> = BTreeMap::new();
    let mut counts: BTreeMap<u16, u64> = BTreeMap::new();
    let mut last = 0u64;
    for m in mcap::MessageStream::new(&l.bytes).unwrap() {
        let m = m.unwrap();
        *counts.entry(m.channel.id).or_default() += 1;
        assert_eq!(m.log_time, m.publish_time);
        assert!(m.log_time >= last, "log times go back");
        last = m.log_time;
        let topic = topic_of[&m.channel.id];
        if m.channel.message_encoding == "json" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            let stamp = match topic {
                "/scene" => &v["entities"][0]["timestamp"],
                _ => &v["timestamp"],
            };
            let ns =
                stamp["sec"].as_u64().unwrap() * 1_000_000_000 + stamp["nsec"].as_u64().unwrap();
            assert_eq!(ns, m.log_time, "{topic}");
            continue;
        }
        let ch = index_of[topic];
        let c = &layout.channels[ch];
        let mut r = CdrReader::new(&m.data);
        let ns = r.i32() as u64 * 1_000_000_000 + u64::from(r.u32());
        assert_eq!(ns, m.log_time, "{topic}");
        let k = seen.entry(ch).or_default();
        let (step, values) = &expected[&ch][*k];
        *k += 1;
        assert_eq!(m.log_time, step * step_ns);
        assert_eq!(step % c.decimation, 0);
        for (f, v) in c.fields.iter().zip(values) {
            let x = r.f64();
            assert!(x.is_finite());
            assert_eq!(
                x.to_bits(),
                (v / f.si_per_unit).to_bits(),
                "{topic}.{}",
                f.name
            );
        }
        assert!(r.done());
    }
    // Counts: the summary's statistics, and what the decimation gives.
    assert_eq!(stats.message_count, counts.values().sum::<u64>());
    for (id, n) in &counts {
        assert_eq!(stats.channel_message_counts[id], *n);
    }
    let total = layout.total_steps;
    for (i, c) in layout.channels.iter().enumerate() {
        let n = counts[&by_topic[c.topic.as_str()].id];
        let want = match c.kind {
            LogKind::Signal if c.topic.starts_with("/procedure/") => expected[&i].len() as u64,
            LogKind::Signal => c.messages(total),
            LogKind::Transforms => c.messages(total) * (layout.frames.len() as u64 + 1),
            LogKind::Scene => c.messages(total) + 1,
        };
        assert_eq!(n, want, "{}", c.topic);
        if let LogKind::Signal = c.kind {
            assert_eq!(seen[&i], expected[&i].len(), "{}", c.topic);
        }
    }
    assert_eq!(
        layout.channel("/platform/error_angle").unwrap().decimation,
        50
    );
    assert_eq!(
        layout
            .channel("/procedure/gyro-drift-filter/tau_10s")
            .unwrap()
            .decimation,
        100
    );
    assert_eq!(counts[&by_topic["/platform/error_angle"].id], 70_000 / 50);
    // The report at the end, the metadata and the attachment.
    assert_eq!(counts[&by_topic["/run/report"].id], 1);
    assert_eq!(summary.attachment_indexes.len(), 1);
    assert_eq!(summary.metadata_indexes.len(), 2);
    // Chunks close at the crash-safe points (every 50 s of log time) or by size.
    for ci in &summary.chunk_indexes {
        let a = ci.message_start_time / 50_000_000_000;
        let b = ci.message_end_time / 50_000_000_000;
        assert!(
            a == b || ci.uncompressed_size > padsim_log::CHUNK_BYTES,
            "{ci:?}"
        );
        assert_eq!(ci.compression, "zstd");
    }
}

#[test]
fn the_same_spec_gives_the_same_bytes_and_designs_all_log() {
    let s = spec("active-over-passive");
    let a = logged(&s);
    let b = logged(&s);
    assert!(a.bytes == b.bytes, "the log is not deterministic");
    // Every stage is a frame: ground → passive → platform → instrument.
    let ids: Vec<&str> = a.layout.frames.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(ids, ["ground", "passive", "platform", "instrument"]);
    assert!(a.layout.channel("/passive/attitude").is_some());
    for d in Design::NAMES {
        let l = log_layout(&spec(d)).unwrap();
        let mut topics: Vec<&str> = l.channels.iter().map(|c| c.topic.as_str()).collect();
        let n = topics.len();
        topics.dedup();
        assert_eq!(topics.len(), n, "{d}");
        assert!(
            topics
                .iter()
                .all(|t| t.starts_with('/') && !t.contains('.')),
            "{d}: {topics:?}"
        );
    }
}

#[test]
fn time_epoch_and_scale_apply_to_every_stamp() {
    let mut s = spec("bare-floor");
    s.log.epoch_ns = 1_700_000_000_000_000_000;
    s.log.time_scale = 4.0;
    let l = logged(&s);
    for m in mcap::MessageStream::new(&l.bytes).unwrap() {
        let m = m.unwrap();
        assert!(m.log_time >= s.log.epoch_ns);
        assert!(m.log_time <= s.log.epoch_ns + 175_000_000_000);
        if m.channel.message_encoding == "cdr" {
            let mut r = CdrReader::new(&m.data);
            let ns = r.i32() as u64 * 1_000_000_000 + u64::from(r.u32());
            assert_eq!(ns, m.log_time);
        }
    }
    let end = mcap::Summary::read(&l.bytes)
        .unwrap()
        .unwrap()
        .stats
        .unwrap()
        .message_end_time;
    assert_eq!(end, s.log.epoch_ns + 175_000_000_000);
}

/// A writer that fails with "no space left" after `room` bytes.
#[derive(Debug)]
struct Full {
    inner: Cursor<Vec<u8>>,
    room: usize,
}

impl Write for Full {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.inner.get_ref().len() + buf.len() > self.room {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Seek for Full {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(pos)
    }
}

#[test]
fn a_full_disk_stops_the_run_and_names_the_file() {
    let s = spec("bare-floor");
    let w = Full {
        inner: Cursor::new(Vec::new()),
        room: 200_000,
    };
    let stop = Arc::new(AtomicBool::new(false));
    let mut log = McapLog::new(w, "out/run.mcap.partial", &s.log, s.run.step_s, &meta())
        .unwrap()
        .with_stop(stop.clone());
    let r = run_logged(&s, &|_, _| {}, &mut log, &stop);
    assert!(stop.load(Ordering::Relaxed), "the stop flag is set");
    assert!(
        matches!(r, Err(padsim_testbench::TestbenchError::Interrupted { .. })),
        "{r:?}"
    );
    let e = log.finish(Outcome::Stopped("full")).unwrap_err();
    let LogError::Write { path, reason } = &e;
    assert_eq!(path, "out/run.mcap.partial");
    assert!(reason.contains("No space left"), "{e}");
}

#[test]
fn a_panic_still_leaves_a_valid_file() {
    let dir = std::env::temp_dir().join(format!("padsim-log-panic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let s = spec("bare-floor");
    let layout = log_layout(&s).unwrap();
    let partial = padsim_log::partial_path(&path);
    let r = std::panic::catch_unwind(|| {
        let mut f = padsim_log::McapFile::create(&path, &s.log, s.run.step_s, &meta()).unwrap();
        f.log().begin(&layout);
        let ch = layout
            .channels
            .iter()
            .position(|c| c.topic == "/platform/error_angle")
            .unwrap();
        for k in 1..=1000u64 {
            f.log().record(ch, k * 50, &[1e-6, 2e-6, 3e-6]);
        }
        panic!("a failure in the middle of a run");
    });
    assert!(r.is_err());
    let bytes = std::fs::read(&partial).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("the summary was written on unwind");
    assert_eq!(summary.stats.unwrap().message_count, 1000 + 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_size_estimate_bounds_the_file() {
    let s = spec("gyro-accel-servo");
    let l = logged(&s);
    let est = padsim_log::estimate_bytes(&l.layout, &s.log, &meta());
    assert!(est >= l.bytes.len() as u64, "{est} < {}", l.bytes.len());
    // Uncompressed, within a small factor of the real size.
    assert!(
        est < 20 * l.bytes.len() as u64,
        "{est} vs {}",
        l.bytes.len()
    );
}
