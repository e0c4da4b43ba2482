//! padsim-log: a run written as MCAP that Foxglove plays back without setup. One job: encode
//! what a logged run ([`padsim_testbench::run_logged`]) hands its [`RunLog`] sink.
//!
//! Main types:
//! - [`McapLog`] — the sink, over any `Write + Seek`: each signal channel of the run's
//!   [`LogLayout`] as CDR with a `ros2msg` schema (a `builtin_interfaces/Time timestamp`, then
//!   one `float64` per field, named with its unit: `/platform/error_angle.x_arcsec`); the frame
//!   transforms as `foxglove.FrameTransform`, the 3D scene as `foxglove.SceneUpdate`, the events
//!   as `foxglove.Log`, the final metrics as `padsim.RunReport` — JSON with their JSON Schemas
//!   inline ([`json`]); metadata records and attachments ([`RunMeta`]); zstd chunks closed at
//!   fixed steps of simulated time (`log.chunk_s`: the crash-safe points), summary, chunk and
//!   message indexes and statistics.
//! - [`McapFile`] — an [`McapLog`] on `NAME.partial` beside the final file, renamed to `NAME`
//!   when finished ([`McapFile::finish`]); a killed run leaves the `.partial` file, readable
//!   by a streaming reader up to its last closed chunk.
//! - [`Outcome`] (how the run ended), [`LogSummary`] (what was written), [`LogError`] (naming
//!   the file), [`estimate_bytes`] (an upper bound of a log's size, before the run).
//!
//! Time: log time = `log.epoch_ns` + round(step · step_s · 1e9 / `log.time_scale`); every
//! message's publish time and own timestamp equal its log time.

pub mod cdr;
pub mod json;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, WriteOptions};
use padsim_testbench::{EventLevel, LogKind, LogLayout, LogSpec, RunLog, RunReport};
use thiserror::Error;

use crate::cdr::CdrWriter;
use crate::json::Cube;

/// The name padsim's events and records go by.
pub const PRODUCER: &str = "padsim";

/// zstd's level: 1, its fastest (simulated signals compress little better at higher levels,
/// and the writing thread is the simulation's).
pub const ZSTD_LEVEL: u32 = 1;

/// Target uncompressed chunk size (bytes): a chunk also closes when it grows past this.
pub const CHUNK_BYTES: u64 = 1 << 20;

/// Errors of a run log; each names the file.
#[derive(Debug, Error)]
pub enum LogError {
    /// Creating, writing, finishing or renaming the file failed.
    #[error("{path}: cannot write the run log: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What failed (the system's message: `No space left on device`, …).
        reason: String,
    },
}

/// An error with its causes, on one line (`mcap`'s I/O error keeps the system's message in
/// its source).
fn describe(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        let t = c.to_string();
        if !s.contains(&t) {
            s.push_str(": ");
            s.push_str(&t);
        }
        cur = c.source();
    }
    s
}

/// Metadata records and attachments of a log.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunMeta {
    /// Metadata records: name → key/value pairs (written in this order).
    pub records: Vec<(String, BTreeMap<String, String>)>,
    /// Attachments: name, media type, bytes.
    pub attachments: Vec<(String, String, Vec<u8>)>,
}

/// How the run ended, for [`McapLog::finish`].
#[derive(Clone, Copy, Debug)]
pub enum Outcome<'a> {
    /// It ran to its end: its report goes on `/run/report`.
    Completed(&'a RunReport),
    /// It was stopped (a signal) or failed: the reason goes on `/events` and in the
    /// `padsim.end` metadata record.
    Stopped(&'a str),
}

/// What a finished log holds.
#[derive(Clone, Debug, PartialEq)]
pub struct LogSummary {
    /// Messages written.
    pub messages: u64,
    /// Channels.
    pub channels: usize,
    /// Log time of the last message (ns).
    pub last_log_time_ns: u64,
    /// Chunks closed by the wall-time guard (`log.flush_wall_s`) rather than at their step of
    /// simulated time or size: if not 0, the file's chunk boundaries depend on the machine's
    /// speed (its messages do not).
    pub wall_closed_chunks: u64,
}

/// The time base and chunk policy of a log (from `[log]` and the step).
#[derive(Clone, Copy, Debug)]
struct Clock {
    epoch_ns: u64,
    ns_per_step: f64,
    chunk_ns: u64,
    flush_wall: Duration,
}

/// One channel's writer state.
#[derive(Debug)]
struct Chan {
    /// MCAP channel id.
    id: u16,
    kind: LogKind,
    /// SI per unit of each field.
    si_per_unit: Vec<f64>,
    seq: u32,
}

/// The frames' state for `/tf`: per frame its parent's index among the frames (`None`: the
/// level frame), translation, id, and the rotation it had at the last due step.
#[derive(Debug)]
struct Frames {
    parents: Vec<Option<usize>>,
    ids: Vec<String>,
    parent_ids: Vec<String>,
    translations: Vec<[f64; 3]>,
    abs: Vec<json::Quat>,
    exaggeration: f64,
}

/// A run log over `W`: the [`RunLog`] sink that encodes a logged run as MCAP (crate doc).
///
/// Writing never panics and never stops the run by itself: the first write error is kept
/// (every later record is dropped), the `stop` flag given with [`McapLog::with_stop`] is set
/// so the run ends early, and [`McapLog::finish`] returns the error, naming the file.
pub struct McapLog<W: Write + Seek> {
    w: Option<mcap::Writer<W>>,
    label: String,
    clock: Clock,
    chans: Vec<Chan>,
    events: u16,
    events_seq: u32,
    report: u16,
    frames: Option<Frames>,
    cubes: Vec<Cube>,
    cdr: CdrWriter,
    text: String,
    next_flush_ns: u64,
    last_flush: Instant,
    since_check: u32,
    wall_closed: u64,
    error: Option<LogError>,
    stop: Option<Arc<AtomicBool>>,
    dump: Option<Box<dyn Write + Send>>,
    topics: Vec<String>,
    messages: u64,
    last_t_ns: u64,
    last_step: u64,
    total_steps: u64,
}

impl<W: Write + Seek> std::fmt::Debug for McapLog<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapLog")
            .field("label", &self.label)
            .field("messages", &self.messages)
            .finish_non_exhaustive()
    }
}

/// Records between two looks at the wall clock.
const WALL_CHECK_EVERY: u32 = 256;

impl<W: Write + Seek> McapLog<W> {
    /// Start a log on `w` (`label` names it in errors: the file's path), with `[log]`'s time
    /// and chunk settings for a run of step `step_s`; the metadata records and attachments of
    /// `meta` are written at once.
    ///
    /// # Errors
    /// [`LogError::Write`].
    pub fn new(
        w: W,
        label: &str,
        spec: &LogSpec,
        step_s: f64,
        meta: &RunMeta,
    ) -> Result<McapLog<W>, LogError> {
        let fail = |e: mcap::McapError| LogError::Write {
            path: label.to_string(),
            reason: describe(&e),
        };
        let opts = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .chunk_size(Some(CHUNK_BYTES))
            .compression_threads(0)
            .compression_level(ZSTD_LEVEL)
            .library(format!("padsim {}", env!("CARGO_PKG_VERSION")));
        let mut writer = opts.create(w).map_err(fail)?;
        for (name, map) in &meta.records {
            writer
                .write_metadata(&Metadata {
                    name: name.clone(),
                    metadata: map.clone(),
                })
                .map_err(fail)?;
        }
        for (name, media_type, data) in &meta.attachments {
            writer
                .attach(&Attachment {
                    log_time: spec.epoch_ns,
                    create_time: spec.epoch_ns,
                    name: name.clone(),
                    media_type: media_type.clone(),
                    data: std::borrow::Cow::Borrowed(data),
                })
                .map_err(fail)?;
        }
        let chunk_ns = (spec.chunk_s * 1e9 / spec.time_scale).round().max(1.0) as u64;
        Ok(McapLog {
            w: Some(writer),
            label: label.to_string(),
            clock: Clock {
                epoch_ns: spec.epoch_ns,
                ns_per_step: step_s * 1e9 / spec.time_scale,
                chunk_ns,
                flush_wall: Duration::from_secs_f64(spec.flush_wall_s),
            },
            chans: Vec::new(),
            events: 0,
            events_seq: 0,
            report: 0,
            frames: None,
            cubes: Vec::new(),
            cdr: CdrWriter::new(),
            text: String::new(),
            next_flush_ns: spec.epoch_ns.saturating_add(chunk_ns),
            last_flush: Instant::now(),
            since_check: 0,
            wall_closed: 0,
            error: None,
            stop: None,
            dump: None,
            topics: Vec::new(),
            messages: 0,
            last_t_ns: spec.epoch_ns,
            last_step: 0,
            total_steps: 0,
        })
    }

    /// Set `stop` if a write fails (so that the run ends early).
    pub fn with_stop(mut self, stop: Arc<AtomicBool>) -> Self {
        self.stop = Some(stop);
        self
    }

    /// Also write every signal message's values, as logged, to `dump`: one JSON line
    /// `{"topic":…,"log_time":…,"values":[…]}` per message (for `tools/check-mcap`, which
    /// compares them with what Foxglove's decoders read from the file).
    pub fn with_value_dump(mut self, dump: Box<dyn Write + Send>) -> Self {
        self.dump = Some(dump);
        self
    }

    /// The first write error, if any.
    pub fn error(&self) -> Option<&LogError> {
        self.error.as_ref()
    }

    /// Log time of step `step` (ns).
    #[inline]
    pub fn log_time_ns(&self, step: u64) -> u64 {
        self.clock.epoch_ns + (step as f64 * self.clock.ns_per_step).round() as u64
    }

    fn fail(&mut self, reason: String) {
        if self.error.is_none() {
            self.error = Some(LogError::Write {
                path: self.label.clone(),
                reason,
            });
            if let Some(s) = &self.stop {
                s.store(true, Ordering::Relaxed);
            }
        }
        // No more writes: the writer is dropped (its own attempt to finish the file may fail
        // too; the error above is what is reported).
        self.w = None;
    }

    /// Close the current chunk if `t_ns` reaches the next crash-safe point, or the chunk has
    /// been open for `flush_wall_s` of wall time.
    #[inline]
    fn before_write(&mut self, t_ns: u64) {
        let mut close = false;
        if t_ns >= self.next_flush_ns {
            close = true;
            let k = (t_ns - self.next_flush_ns) / self.clock.chunk_ns + 1;
            self.next_flush_ns += k * self.clock.chunk_ns;
        } else {
            self.since_check += 1;
            if self.since_check >= WALL_CHECK_EVERY {
                self.since_check = 0;
                if self.last_flush.elapsed() >= self.clock.flush_wall {
                    close = true;
                    self.wall_closed += 1;
                }
            }
        }
        if close {
            self.since_check = 0;
            self.last_flush = Instant::now();
            if let Some(w) = self.w.as_mut()
                && let Err(e) = w.flush()
            {
                self.fail(describe(&e));
            }
        }
    }

    fn write(&mut self, id: u16, seq: u32, t_ns: u64, data: &[u8]) {
        let Some(w) = self.w.as_mut() else { return };
        let header = MessageHeader {
            channel_id: id,
            sequence: seq,
            log_time: t_ns,
            publish_time: t_ns,
        };
        if let Err(e) = w.write_to_known_channel(&header, data) {
            self.fail(describe(&e));
            return;
        }
        self.messages += 1;
        self.last_t_ns = t_ns;
    }

    fn add_channel(
        &mut self,
        schema: (&str, &str, &[u8]),
        topic: &str,
        encoding: &str,
        meta: BTreeMap<String, String>,
    ) -> u16 {
        let Some(w) = self.w.as_mut() else { return 0 };
        let r = w
            .add_schema(schema.0, schema.1, schema.2)
            .and_then(|sid| w.add_channel(sid, topic, encoding, &meta));
        match r {
            Ok(id) => id,
            Err(e) => {
                self.fail(describe(&e));
                0
            }
        }
    }

    fn send_event(&mut self, step: u64, level: u8, text: &str) {
        let t = self.log_time_ns(step);
        self.before_write(t);
        let mut s = std::mem::take(&mut self.text);
        json::log(&mut s, t, level, PRODUCER, text);
        let seq = self.events_seq;
        self.events_seq += 1;
        self.write(self.events, seq, t, s.as_bytes());
        self.text = s;
    }

    fn send_transforms(&mut self, ch: usize, t: u64, values: &[f64]) {
        let Some(fr) = self.frames.as_mut() else {
            return;
        };
        let n = fr.ids.len();
        for i in 0..n {
            fr.abs[i] = if 3 * i + 2 < values.len() {
                let k = fr.exaggeration;
                json::quat_of([
                    k * values[3 * i],
                    k * values[3 * i + 1],
                    k * values[3 * i + 2],
                ])
            } else {
                // The instrument: fixed to its parent.
                match fr.parents[i] {
                    Some(p) => fr.abs[p],
                    None => [0.0, 0.0, 0.0, 1.0],
                }
            };
        }
        let mut msgs: Vec<String> = Vec::with_capacity(n + 1);
        let mut s = String::new();
        json::frame_transform(
            &mut s,
            t,
            padsim_testbench::runlog::WORLD_FRAME,
            padsim_testbench::runlog::LEVEL_FRAME,
            [0.0; 3],
            [1.0, 0.0, 0.0, 0.0],
        );
        msgs.push(s);
        for i in 0..n {
            let parent = match fr.parents[i] {
                Some(p) => fr.abs[p],
                None => [0.0, 0.0, 0.0, 1.0],
            };
            let mut s = String::new();
            json::frame_transform(
                &mut s,
                t,
                &fr.parent_ids[i],
                &fr.ids[i],
                fr.translations[i],
                json::relative(parent, fr.abs[i]),
            );
            msgs.push(s);
        }
        for m in msgs {
            let (id, seq) = {
                let c = &mut self.chans[ch];
                c.seq += 1;
                (c.id, c.seq - 1)
            };
            self.write(id, seq, t, m.as_bytes());
        }
    }

    /// End the log: the report on `/run/report` (or the reason it stopped on `/events`), a
    /// `padsim.end` metadata record, the summary; returns the writer and what was written.
    ///
    /// # Errors
    /// The first write error of the run, or one finishing the file.
    pub fn finish(mut self, outcome: Outcome) -> Result<(W, LogSummary), LogError> {
        let step = match outcome {
            Outcome::Completed(_) => self.last_step.max(self.total_steps),
            Outcome::Stopped(_) => self.last_step,
        };
        let t = self.log_time_ns(step);
        let status = match outcome {
            Outcome::Completed(report) => {
                let mut s = String::new();
                s.push_str("{\"timestamp\":");
                json::time(&mut s, t);
                s.push_str(",\"design\":");
                json::string(&mut s, &report.metadata.design);
                s.push_str(",\"metrics\":[");
                for (i, m) in report.metrics.iter().enumerate() {
                    if i > 0 {
                        s.push(',');
                    }
                    s.push_str("{\"name\":");
                    json::string(&mut s, &m.name);
                    s.push_str(",\"unit\":");
                    json::string(&mut s, &m.unit);
                    s.push_str(",\"simulated\":");
                    json::num(&mut s, m.simulated);
                    s.push_str(",\"std_error\":");
                    json::num(&mut s, m.std_error);
                    s.push_str(",\"predicted\":");
                    json::num(&mut s, m.predicted.unwrap_or(f64::NAN));
                    s.push('}');
                }
                s.push_str("]}");
                self.before_write(t);
                self.write(self.report, 0, t, s.as_bytes());
                let text = format!(
                    "run ended at {} s: {} metric(s) on /run/report",
                    step as f64 * self.clock.ns_per_step * 1e-9,
                    report.metrics.len()
                );
                self.send_event(step, json::level::INFO, &text);
                "completed".to_string()
            }
            Outcome::Stopped(reason) => {
                self.send_event(
                    step,
                    json::level::WARNING,
                    &format!("run stopped: {reason}"),
                );
                format!("stopped: {reason}")
            }
        };
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let label = self.label.clone();
        let fail = |e: mcap::McapError| LogError::Write {
            path: label.clone(),
            reason: describe(&e),
        };
        let mut w = self.w.take().expect("no error: the writer is there");
        let mut end = BTreeMap::new();
        end.insert("status".to_string(), status);
        end.insert("last_step".to_string(), step.to_string());
        end.insert("last_log_time_ns".to_string(), self.last_t_ns.to_string());
        w.write_metadata(&Metadata {
            name: "padsim.end".into(),
            metadata: end,
        })
        .map_err(fail)?;
        w.finish().map_err(fail)?;
        if let Some(d) = self.dump.as_mut() {
            d.flush().map_err(|e| LogError::Write {
                path: format!("{label} (value dump)"),
                reason: e.to_string(),
            })?;
        }
        let inner = w.into_inner();
        Ok((
            inner,
            LogSummary {
                messages: self.messages,
                channels: self.chans.len() + 2,
                last_log_time_ns: self.last_t_ns,
                wall_closed_chunks: self.wall_closed,
            },
        ))
    }
}

impl<W: Write + Seek> RunLog for McapLog<W> {
    fn begin(&mut self, layout: &LogLayout) {
        self.total_steps = layout.total_steps;
        // The scene: a slab per frame below the instrument, the instrument a small box.
        let n_frames = layout.frames.len();
        for (i, f) in layout.frames.iter().enumerate() {
            let last = i + 1 == n_frames;
            let cube = if last {
                Cube {
                    frame_id: f.id.clone(),
                    id: f.id.clone(),
                    size_m: [0.15, 0.1, 0.1],
                    centre_m: [0.0, 0.0, -0.05],
                    color: [0.9, 0.6, 0.1, 1.0],
                }
            } else if i == 0 {
                Cube {
                    frame_id: f.id.clone(),
                    id: f.id.clone(),
                    size_m: [2.0, 2.0, 0.1],
                    centre_m: [0.0, 0.0, 0.05],
                    color: [0.45, 0.45, 0.45, 1.0],
                }
            } else {
                Cube {
                    frame_id: f.id.clone(),
                    id: f.id.clone(),
                    size_m: [1.0, 1.0, 0.05],
                    centre_m: [0.0, 0.0, 0.025],
                    color: [0.2, 0.4, 0.8, 1.0],
                }
            };
            self.cubes.push(cube);
        }
        let ids: Vec<String> = layout.frames.iter().map(|f| f.id.clone()).collect();
        self.frames = Some(Frames {
            parents: layout
                .frames
                .iter()
                .map(|f| ids.iter().position(|i| *i == f.parent))
                .collect(),
            parent_ids: layout.frames.iter().map(|f| f.parent.clone()).collect(),
            ids,
            translations: layout.frames.iter().map(|f| f.translation_m).collect(),
            abs: vec![[0.0, 0.0, 0.0, 1.0]; n_frames],
            exaggeration: layout.exaggeration,
        });
        for c in &layout.channels {
            let mut meta = BTreeMap::new();
            meta.insert("description".to_string(), c.description.clone());
            meta.insert("rate_hz".to_string(), format!("{:?}", c.rate_hz));
            meta.insert("decimation_steps".to_string(), c.decimation.to_string());
            let id = match c.kind {
                LogKind::Signal => {
                    let units: Vec<String> = c
                        .fields
                        .iter()
                        .map(|f| format!("{}={}", f.name, f.unit))
                        .collect();
                    meta.insert("units".to_string(), units.join(","));
                    let schema = cdr::ros2msg_schema(&c.description, &c.fields);
                    let name = cdr::type_name(&c.topic);
                    self.add_channel((&name, "ros2msg", schema.as_bytes()), &c.topic, "cdr", meta)
                }
                LogKind::Transforms => {
                    meta.insert(
                        "exaggeration".to_string(),
                        format!("{:?}", layout.exaggeration),
                    );
                    self.add_channel(
                        (
                            "foxglove.FrameTransform",
                            "jsonschema",
                            json::FRAME_TRANSFORM_SCHEMA.as_bytes(),
                        ),
                        &c.topic,
                        "json",
                        meta,
                    )
                }
                LogKind::Scene => self.add_channel(
                    (
                        "foxglove.SceneUpdate",
                        "jsonschema",
                        json::SCENE_UPDATE_SCHEMA.as_bytes(),
                    ),
                    &c.topic,
                    "json",
                    meta,
                ),
            };
            self.chans.push(Chan {
                id,
                kind: c.kind.clone(),
                si_per_unit: c.fields.iter().map(|f| f.si_per_unit).collect(),
                seq: 0,
            });
            self.topics.push(c.topic.clone());
        }
        let mut meta = BTreeMap::new();
        meta.insert("description".to_string(), "the run's events".to_string());
        self.events = self.add_channel(
            ("foxglove.Log", "jsonschema", json::LOG_SCHEMA.as_bytes()),
            padsim_testbench::runlog::EVENTS_TOPIC,
            "json",
            meta,
        );
        let mut meta = BTreeMap::new();
        meta.insert(
            "description".to_string(),
            "the run's metrics, once, at its end".to_string(),
        );
        self.report = self.add_channel(
            (
                "padsim.RunReport",
                "jsonschema",
                json::REPORT_SCHEMA.as_bytes(),
            ),
            padsim_testbench::runlog::REPORT_TOPIC,
            "json",
            meta,
        );
        // The scene at the start, so that it is there before the first due step.
        if let Some(ch) = layout
            .channels
            .iter()
            .position(|c| c.kind == LogKind::Scene)
        {
            self.record(ch, 0, &[]);
        }
    }

    #[inline]
    fn record(&mut self, channel: usize, step: u64, values: &[f64]) {
        if self.w.is_none() {
            return;
        }
        let t = self.log_time_ns(step);
        self.last_step = self.last_step.max(step);
        self.before_write(t);
        match self.chans[channel].kind {
            LogKind::Signal => {
                self.cdr.begin();
                self.cdr.time(t);
                let c = &mut self.chans[channel];
                for (v, k) in values.iter().zip(&c.si_per_unit) {
                    self.cdr.f64(v / k);
                }
                let (id, seq) = (c.id, c.seq);
                c.seq += 1;
                if self.dump.is_some() {
                    let mut line = String::new();
                    line.push_str("{\"topic\":");
                    json::string(&mut line, &self.topics[channel]);
                    line.push_str(&format!(",\"log_time\":{t},\"values\":["));
                    for (i, (v, k)) in values
                        .iter()
                        .zip(&self.chans[channel].si_per_unit)
                        .enumerate()
                    {
                        if i > 0 {
                            line.push(',');
                        }
                        json::num(&mut line, v / k);
                    }
                    line.push_str("]}\n");
                    let r = self.dump.as_mut().map(|d| d.write_all(line.as_bytes()));
                    if let Some(Err(e)) = r {
                        self.fail(format!("value dump: {e}"));
                        return;
                    }
                }
                let Some(w) = self.w.as_mut() else { return };
                let header = MessageHeader {
                    channel_id: id,
                    sequence: seq,
                    log_time: t,
                    publish_time: t,
                };
                if let Err(e) = w.write_to_known_channel(&header, self.cdr.bytes()) {
                    self.fail(describe(&e));
                    return;
                }
                self.messages += 1;
                self.last_t_ns = t;
            }
            LogKind::Transforms => self.send_transforms(channel, t, values),
            LogKind::Scene => {
                let mut s = std::mem::take(&mut self.text);
                json::scene_update(&mut s, t, &self.cubes);
                let c = &mut self.chans[channel];
                let (id, seq) = (c.id, c.seq);
                c.seq += 1;
                self.write(id, seq, t, s.as_bytes());
                self.text = s;
            }
        }
    }

    fn event(&mut self, step: u64, level: EventLevel, text: &str) {
        if self.w.is_none() {
            return;
        }
        self.last_step = self.last_step.max(step);
        let level = match level {
            EventLevel::Info => json::level::INFO,
            EventLevel::Warning => json::level::WARNING,
            EventLevel::Error => json::level::ERROR,
        };
        self.send_event(step, level, text);
    }
}

/// An [`McapLog`] on a file: written as `PATH.partial`, renamed to `PATH` when finished.
pub struct McapFile {
    log: McapLog<BufWriter<File>>,
    partial: PathBuf,
    path: PathBuf,
}

impl std::fmt::Debug for McapFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapFile")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

/// `PATH.partial`, where a log is written until it is finished.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}

impl McapFile {
    /// Create `PATH.partial` and start the log in it ([`McapLog::new`]).
    ///
    /// # Errors
    /// [`LogError::Write`], naming the file.
    pub fn create(
        path: &Path,
        spec: &LogSpec,
        step_s: f64,
        meta: &RunMeta,
    ) -> Result<McapFile, LogError> {
        let partial = partial_path(path);
        let label = partial.display().to_string();
        let f = File::create(&partial).map_err(|e| LogError::Write {
            path: label.clone(),
            reason: e.to_string(),
        })?;
        let log = McapLog::new(
            BufWriter::with_capacity(1 << 16, f),
            &label,
            spec,
            step_s,
            meta,
        )?;
        Ok(McapFile {
            log,
            partial,
            path: path.to_path_buf(),
        })
    }

    /// The log, to hand [`padsim_testbench::run_logged`] (or to configure).
    pub fn log(&mut self) -> &mut McapLog<BufWriter<File>> {
        &mut self.log
    }

    /// [`McapLog::with_stop`].
    pub fn with_stop(mut self, stop: Arc<AtomicBool>) -> Self {
        self.log = self.log.with_stop(stop);
        self
    }

    /// [`McapLog::with_value_dump`].
    pub fn with_value_dump(mut self, dump: Box<dyn Write + Send>) -> Self {
        self.log = self.log.with_value_dump(dump);
        self
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Finish the log ([`McapLog::finish`]), sync the file and rename it to its final path.
    ///
    /// # Errors
    /// [`LogError::Write`], naming the file (the `.partial` file is left as it is).
    pub fn finish(self, outcome: Outcome) -> Result<LogSummary, LogError> {
        let McapFile { log, partial, path } = self;
        let label = partial.display().to_string();
        let fail = |e: std::io::Error| LogError::Write {
            path: label.clone(),
            reason: e.to_string(),
        };
        let (bw, summary) = log.finish(outcome)?;
        let f = bw.into_inner().map_err(|e| fail(e.into_error()))?;
        f.sync_all().map_err(fail)?;
        drop(f);
        std::fs::rename(&partial, &path).map_err(|e| LogError::Write {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Ok(summary)
    }
}

/// An upper bound of the size of `layout`'s log (bytes) with `[log]` settings `spec` and
/// `meta`, before the run: every message uncompressed with its record, index entry and chunk
/// overhead (zstd only shrinks it), plus the metadata, attachments, schemas and summary.
pub fn estimate_bytes(layout: &LogLayout, spec: &LogSpec, meta: &RunMeta) -> u64 {
    // Record: opcode 1 + length 8 + header 22; message index entry 16.
    const PER_MESSAGE: u64 = 1 + 8 + 22 + 16;
    let steps = layout.total_steps;
    let wide = -1.234_567_890_123_456_7e-300_f64;
    let mut total: u64 = 0;
    let mut schemas: u64 = 0;
    let n_frames = layout.frames.len() as u64;
    for c in &layout.channels {
        let n = c.messages(steps) + 1;
        let per = match c.kind {
            LogKind::Signal => {
                schemas += 512 + 64 * c.fields.len() as u64 + c.description.len() as u64;
                PER_MESSAGE + 4 + 8 + 8 * c.fields.len() as u64
            }
            LogKind::Transforms => {
                schemas += json::FRAME_TRANSFORM_SCHEMA.len() as u64;
                let mut s = String::new();
                let name = "x".repeat(32);
                json::frame_transform(&mut s, u64::MAX / 2, &name, &name, [wide; 3], [wide; 4]);
                (n_frames + 1) * (s.len() as u64 + PER_MESSAGE)
            }
            LogKind::Scene => {
                schemas += json::SCENE_UPDATE_SCHEMA.len() as u64;
                let name = "x".repeat(32);
                let cube = Cube {
                    frame_id: name.clone(),
                    id: name,
                    size_m: [wide; 3],
                    centre_m: [wide; 3],
                    color: [wide; 4],
                };
                let mut s = String::new();
                json::scene_update(&mut s, u64::MAX / 2, &vec![cube; layout.frames.len()]);
                PER_MESSAGE + s.len() as u64
            }
        };
        total = total.saturating_add(n.saturating_mul(per));
    }
    // Events and the report (a few kB), each chunk's header, message indexes and index entry.
    total += 64 * 1024;
    let duration_s = steps as f64 * layout.step_s;
    let chunks = total / CHUNK_BYTES + (duration_s / spec.chunk_s).ceil() as u64 + 2;
    let per_chunk = 128 + 48 * (layout.channels.len() as u64 + 2);
    let meta_bytes: u64 = meta
        .records
        .iter()
        .map(|(n, m)| {
            64 + n.len() as u64
                + m.iter()
                    .map(|(k, v)| 8 + (k.len() + v.len()) as u64)
                    .sum::<u64>()
        })
        .sum::<u64>()
        + meta
            .attachments
            .iter()
            .map(|(n, t, d)| 128 + (n.len() + t.len() + d.len()) as u64)
            .sum::<u64>();
    total
        .saturating_add(chunks.saturating_mul(per_chunk))
        .saturating_add(2 * schemas + 2 * meta_bytes)
        .saturating_add((json::LOG_SCHEMA.len() + json::REPORT_SCHEMA.len()) as u64 * 2)
}
