//! What a run log records: the [`LogLayout`] of a run (its channels — topics named by stage and
//! port, fields with their units, rates — and its frames), built with the diagram that exports
//! what they read ([`log_diagram`]), and the [`RunLog`] sink that [`crate::run_logged`] feeds
//! after every step. The encoding (MCAP, in `padsim-log`) is the sink's business; this module
//! only says what the run's signals are.
//!
//! Channels, in order: the ground's motion (`/ground/attitude`, `/ground/rate`,
//! `/ground/accel`); each stage's below the top one (`/passive/attitude`, …); the platform's —
//! the top stage — (`/platform/error_angle`: δ about north and east and the azimuth,
//! `/platform/rate`, `/platform/specific_force`); the instrument's (`/instrument/indicated_error`,
//! and `/instrument/input` where it exports one); with `log.block_ports` every other block
//! output port (`/vial_x/indicated_tilt`, `/servo_x/angle`, …); each metric's trace
//! (`/procedure/gyro-drift-filter/tau_10s`); the frame transforms `/tf` and the 3D scene
//! `/scene`. Field names carry their unit: angles in arcsec (`x_arcsec`), rates in deg/hr
//! (`x_deg_per_hr`), accelerations in µg (`x_ug`), a metric in its report unit
//! (`value_millideg_per_hr`); values are handed to the sink in SI with the factor to the unit.

use std::collections::BTreeSet;

use padsim_dynamics::BlockId;
use padsim_platforms::frame::{ARCSEC_RAD, DEG_PER_HR_RAD_S, MICRO_G_M_S2};
use padsim_platforms::{
    ATTITUDE_OUTPUT, GROUND_BLOCK, GroundEntry, Motion, PlatformDiagram, PortRef, RATE_OUTPUT,
    SPECIFIC_FORCE_OUTPUT,
};

use crate::TestbenchError;
use crate::instrument::{INDICATED_ERROR_OUTPUT, INSTRUMENT_INPUT_OUTPUT};
use crate::procedure::{Estimator, RunGeometry};
use crate::spec::{RunSpec, bad};

/// Topic of the frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// Topic of the 3D scene.
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the run's events (start, warm-up end, warnings, end).
pub const EVENTS_TOPIC: &str = "/events";
/// Topic of the run's report (its metrics, once, at the end).
pub const REPORT_TOPIC: &str = "/run/report";
/// The frame the scene is drawn in: z up (the local frame, north-east-down, turned by π about
/// north).
pub const WORLD_FRAME: &str = "world";
/// The local level frame (x north, y east, z down).
pub const LEVEL_FRAME: &str = "level";

/// What a channel carries.
#[derive(Clone, Debug, PartialEq)]
pub enum LogKind {
    /// Signal values, one message per due step.
    Signal,
    /// The attitude (3 angles, rad) of each of [`LogLayout::frames`], in order: one transform
    /// per frame per due step.
    Transforms,
    /// The 3D scene (no values): re-sent at every due step.
    Scene,
}

/// One field of a channel's messages.
#[derive(Clone, Debug, PartialEq)]
pub struct LogField {
    /// Field name with its unit (`x_arcsec`).
    pub name: String,
    /// The unit (`arcsec`).
    pub unit: String,
    /// SI units per unit (the logged value is `si / si_per_unit`).
    pub si_per_unit: f64,
}

/// Where a field's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tap {
    /// Element `element` of exported output `index`.
    Output { index: usize, element: usize },
    /// Estimator `index`'s [`Estimator::trace`].
    Estimator(usize),
}

/// One channel (topic) of a run log.
#[derive(Clone, Debug, PartialEq)]
pub struct LogChannel {
    /// Topic, `/stage/port` (no `.`, which message paths reserve).
    pub topic: String,
    /// What it is, in a sentence.
    pub description: String,
    /// What it carries.
    pub kind: LogKind,
    /// The fields, in order (empty for the scene).
    pub fields: Vec<LogField>,
    /// A message every `decimation` steps (steps `k·decimation`, `k ≥ 1`).
    pub decimation: u64,
    /// The rate realised (Hz): `1 / (decimation·step_s)`.
    pub rate_hz: f64,
    taps: Vec<Tap>,
}

impl LogChannel {
    /// A channel that no run feeds (for testing and benchmarking a [`RunLog`] on its own):
    /// `decimation` steps between messages at step `step_s`.
    pub fn detached(
        topic: &str,
        description: &str,
        kind: LogKind,
        fields: Vec<LogField>,
        decimation: u64,
        step_s: f64,
    ) -> LogChannel {
        LogChannel {
            topic: topic.to_string(),
            description: description.to_string(),
            kind,
            fields,
            decimation,
            rate_hz: 1.0 / (decimation as f64 * step_s),
            taps: Vec::new(),
        }
    }

    /// Messages in a run of `total_steps` steps (a trace may skip the steps where it has
    /// nothing to show: this is the most).
    pub fn messages(&self, total_steps: u64) -> u64 {
        total_steps / self.decimation
    }
}

/// One frame of the 3D scene.
#[derive(Clone, Debug, PartialEq)]
pub struct LogFrame {
    /// Frame id (`ground`, `passive`, `platform`).
    pub id: String,
    /// Its parent's id.
    pub parent: String,
    /// The child's origin in its parent, in the parent's axes (m; NED: negative z is up).
    pub translation_m: [f64; 3],
}

/// A run log's layout: its channels, frames and time base.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLayout {
    /// The design (the run's platform).
    pub design: String,
    /// The instrument.
    pub instrument: String,
    /// Integrator step (s).
    pub step_s: f64,
    /// Steps of warm-up.
    pub warmup_steps: u64,
    /// Steps in all.
    pub total_steps: u64,
    /// Factor on the angles of [`LogKind::Transforms`] for the 3D scene (`log.exaggeration`).
    pub exaggeration: f64,
    /// The channels (every one on; `log.channels` "off" ones are left out).
    pub channels: Vec<LogChannel>,
    /// The frames below [`LEVEL_FRAME`], parents first; the instrument's is last.
    pub frames: Vec<LogFrame>,
}

impl LogLayout {
    /// The channel on `topic`.
    pub fn channel(&self, topic: &str) -> Option<&LogChannel> {
        self.channels.iter().find(|c| c.topic == topic)
    }
}

/// The unit a value of SI unit `si` is logged in: `(unit, SI per unit)`.
pub fn display_unit(si: &str) -> (String, f64) {
    match si {
        "rad" => ("arcsec".into(), ARCSEC_RAD),
        "rad/s" => ("deg/hr".into(), DEG_PER_HR_RAD_S),
        "m/s^2" => ("ug".into(), MICRO_G_M_S2),
        "1" | "" => ("si".into(), 1.0),
        other => (other.into(), 1.0),
    }
}

/// A unit as it goes into a field name: `deg/hr` → `deg_per_hr`, `N*m` → `n_m`, `m/s^2` →
/// `m_per_s2`.
pub fn unit_slug(unit: &str) -> String {
    let mut out = String::new();
    for c in unit.chars() {
        match c {
            '/' => out.push_str("_per_"),
            '^' => {}
            '*' | '·' | ' ' | '-' => out.push('_'),
            'µ' | 'μ' => out.push('u'),
            '√' => out.push_str("sqrt_"),
            c if c.is_ascii_alphanumeric() => out.push(c.to_ascii_lowercase()),
            _ => out.push('_'),
        }
    }
    let mut s = out.replace("__", "_");
    while s.ends_with('_') {
        s.pop();
    }
    s
}

fn fields_of(size: usize, si_unit: &str) -> Vec<LogField> {
    let (unit, si_per_unit) = display_unit(si_unit);
    let slug = unit_slug(&unit);
    (0..size)
        .map(|i| {
            let comp = match (size, i) {
                (1, _) => "value".to_string(),
                (3, 0) => "x".into(),
                (3, 1) => "y".into(),
                (3, 2) => "z".into(),
                _ => format!("e{i}"),
            };
            LogField {
                name: format!("{comp}_{slug}"),
                unit: unit.clone(),
                si_per_unit,
            }
        })
        .collect()
}

/// A topic safe in message paths: `.` (which separates a topic from its fields) written `p`.
fn topic_of(path: &str) -> String {
    format!("/{}", path.trim_start_matches('/').replace('.', "p"))
}

/// An exported output logged as a channel: output, topic, description, and its unit and SI
/// per unit when the output's own unit is not the one to show.
type ExportedChannel<'a> = (&'a str, &'a str, &'a str, Option<(String, f64)>);

/// A channel under construction: topic, description, kind, fields, taps and its rate's default.
struct Pending {
    topic: String,
    description: String,
    kind: LogKind,
    fields: Vec<LogField>,
    taps: Vec<Tap>,
    scene: bool,
}

/// The spec's diagram built for a logged run — its design and instrument with every port the
/// log reads exported — and the log's layout. The extra exports change no value the run
/// computes (the report is bit-identical to an unlogged run's).
///
/// # Errors
/// Bad parameters; a diagram that does not build; a `log.channels` topic the run does not
/// have (naming the key and the topics it has).
pub fn log_diagram(spec: &RunSpec) -> Result<(PlatformDiagram, LogLayout), TestbenchError> {
    let probe = crate::run::build_diagram(spec, GroundEntry::Stream)?.diagram;
    let latitude_rad = spec.site.latitude_deg.to_radians();
    let mut pb =
        spec.platform
            .build_only(GroundEntry::Stream, latitude_rad, spec.only_sources())?;
    spec.instrument.def().add(&mut pb, latitude_rad)?;
    let mut used: BTreeSet<(usize, String)> = BTreeSet::new();
    let mut pending: Vec<Pending> = Vec::new();
    let mut exports: Vec<(String, BlockId, String)> = Vec::new();
    let port_spec = |r: PortRef| -> Option<(usize, String)> {
        let name = probe.block_names()[r.block.index()];
        probe
            .block(name)?
            .output_ports()
            .into_iter()
            .find(|p| p.name == r.port)
            .map(|p| (p.size, p.unit))
    };
    let motion_channels = |stage: &str, what: &str, m: Motion| {
        [
            (
                "attitude",
                m.attitude,
                format!(
                    "{what}: attitude from the local level (tilt about north, about east, azimuth)"
                ),
            ),
            ("rate", m.rate, format!("{what}: angular rate")),
            (
                "accel",
                m.accel,
                format!(
                    "{what}: acceleration relative to the Earth, local frame (gravity excluded)"
                ),
            ),
        ]
        .map(|(port, r, d)| (format!("/{stage}/{port}"), r, d))
    };
    let ground = pb.ground;
    let mut groups: Vec<(String, PortRef, String)> =
        motion_channels("ground", "the ground", ground).into();
    let n_stages = pb.stages.len();
    for (name, m) in pb.stages.iter().take(n_stages.saturating_sub(1)) {
        groups.extend(motion_channels(name, &format!("stage `{name}`"), *m));
    }
    for (topic, r, description) in groups {
        let Some((size, unit)) = port_spec(r) else {
            continue;
        };
        used.insert((r.block.index(), r.port.to_string()));
        pending.push(Pending {
            topic: topic.clone(),
            description,
            kind: LogKind::Signal,
            fields: fields_of(size, &unit),
            taps: Vec::new(),
            scene: false,
        });
        exports.push((topic, r.block, r.port.to_string()));
    }
    // The top stage's standard outputs and the instrument's, already exported.
    let top = pb.top;
    used.insert((top.attitude.block.index(), top.attitude.port.to_string()));
    used.insert((top.rate.block.index(), top.rate.port.to_string()));
    let (ind_unit, ind_si) = spec.instrument.def().report_unit();
    let exported: [ExportedChannel; 5] = [
        (
            ATTITUDE_OUTPUT,
            "/platform/error_angle",
            "the platform error angle δ: the top stage's tilt from the true vertical about north (x) and east (y), and its azimuth (z)",
            None,
        ),
        (
            RATE_OUTPUT,
            "/platform/rate",
            "the top stage's angular rate",
            None,
        ),
        (
            SPECIFIC_FORCE_OUTPUT,
            "/platform/specific_force",
            "the specific force on the top stage, in its frame (gravity included: z ≈ −1 g)",
            None,
        ),
        (
            INDICATED_ERROR_OUTPUT,
            "/instrument/indicated_error",
            "the instrument's indicated error (its reading minus the true input)",
            Some((ind_unit.to_string(), ind_si)),
        ),
        (
            INSTRUMENT_INPUT_OUTPUT,
            "/instrument/input",
            "the accelerometer's input before the instrument",
            None,
        ),
    ];
    // Block ports exported as the diagram's outputs are not logged twice.
    for (_, id, port) in &pb.exports {
        used.insert((id.index(), port.clone()));
    }
    let mut output_channels: Vec<(&str, Pending)> = Vec::new();
    for (output, topic, description, unit) in exported {
        let Some(size) = probe.output_size(output) else {
            continue;
        };
        let fields = match unit {
            Some((u, si)) => {
                let slug = unit_slug(&u);
                (0..size)
                    .map(|i| LogField {
                        name: if size == 1 {
                            format!("value_{slug}")
                        } else {
                            format!("e{i}_{slug}")
                        },
                        unit: u.clone(),
                        si_per_unit: si,
                    })
                    .collect()
            }
            None => fields_of(size, probe.output_unit(output).unwrap_or("1")),
        };
        output_channels.push((
            output,
            Pending {
                topic: topic.to_string(),
                description: description.to_string(),
                kind: LogKind::Signal,
                fields,
                taps: Vec::new(),
                scene: false,
            },
        ));
    }
    // Every other block output port.
    let mut block_channels = Vec::new();
    if spec.log.block_ports {
        for (bi, name) in probe.block_names().iter().enumerate() {
            if *name == GROUND_BLOCK {
                continue;
            }
            let Some(block) = probe.block(name) else {
                continue;
            };
            for p in block.output_ports() {
                if used.contains(&(bi, p.name.clone())) {
                    continue;
                }
                let topic = topic_of(&format!("{name}/{}", p.name));
                if spec.log.channels.get(&topic).is_some_and(|o| o.off) {
                    continue;
                }
                let id: BlockId = probe.block_id(name).expect("listed");
                block_channels.push((
                    Pending {
                        topic: topic.clone(),
                        description: format!("block `{name}`, output `{}` ({})", p.name, p.unit),
                        kind: LogKind::Signal,
                        fields: fields_of(p.size, &p.unit),
                        taps: Vec::new(),
                        scene: false,
                    },
                    (id, p.name.clone()),
                ));
            }
        }
    }
    for (ch, (id, port)) in &block_channels {
        exports.push((ch.topic.clone(), *id, port.clone()));
    }
    for (topic, id, port) in &exports {
        pb.builder.export_output(topic, *id, port);
    }
    // Frames: the ground, each stage, the instrument.
    let mut frames = vec![LogFrame {
        id: "ground".into(),
        parent: LEVEL_FRAME.into(),
        translation_m: [0.0; 3],
    }];
    let mut frame_ports = vec![ground.attitude];
    for (i, (name, m)) in pb.stages.iter().enumerate() {
        let id = if i + 1 == n_stages {
            "platform".to_string()
        } else {
            name.clone()
        };
        let parent = frames.last().expect("ground").id.clone();
        frames.push(LogFrame {
            id,
            parent,
            translation_m: [0.0, 0.0, -0.25],
        });
        frame_ports.push(m.attitude);
    }
    if n_stages == 0 {
        frames.push(LogFrame {
            id: "platform".into(),
            parent: "ground".into(),
            translation_m: [0.0; 3],
        });
        frame_ports.push(ground.attitude);
    }
    let pd = pb.build()?;
    let d = &pd.diagram;
    let out_tap = |name: &str, size: usize| -> Vec<Tap> {
        let index = d.output_index(name).expect("exported");
        (0..size)
            .map(|element| Tap::Output { index, element })
            .collect()
    };
    let mut all: Vec<Pending> = Vec::new();
    for mut p in pending {
        p.taps = out_tap(&p.topic, p.fields.len());
        all.push(p);
    }
    for (output, mut p) in output_channels {
        p.taps = out_tap(output, p.fields.len());
        all.push(p);
    }
    for (mut p, _) in block_channels {
        p.taps = out_tap(&p.topic, p.fields.len());
        all.push(p);
    }
    // The metrics' traces.
    let geometry = geometry_of(spec);
    let estimators: Vec<Box<dyn Estimator>> = spec
        .procedure
        .iter()
        .flat_map(|p| p.def().estimators(&geometry, &spec.instrument))
        .collect();
    for (i, e) in estimators.iter().enumerate() {
        let (unit, si) = e.unit();
        all.push(Pending {
            topic: topic_of(&format!("procedure/{}", e.name())),
            description: format!("metric `{}`: {}", e.name(), e.trace_what()),
            kind: LogKind::Signal,
            fields: vec![LogField {
                name: format!("value_{}", unit_slug(&unit)),
                unit,
                si_per_unit: si,
            }],
            taps: vec![Tap::Estimator(i)],
            scene: false,
        });
    }
    // Frames and scene: the instrument rides on the platform.
    frames.push(LogFrame {
        id: "instrument".into(),
        parent: "platform".into(),
        translation_m: [0.0, 0.0, -0.1],
    });
    let mut tf_fields = Vec::new();
    let mut tf_taps = Vec::new();
    for (f, r) in frames.iter().zip(&frame_ports) {
        let exported_as = if *r == top.attitude {
            Some(ATTITUDE_OUTPUT.to_string())
        } else {
            exports
                .iter()
                .find(|(_, id, port)| *id == r.block && port == r.port)
                .map(|(topic, _, _)| topic.clone())
        };
        let index = exported_as
            .and_then(|n| d.output_index(&n))
            .ok_or_else(|| bad("log", format!("frame `{}` has no exported attitude", f.id)))?;
        for (element, axis) in ["x", "y", "z"].iter().enumerate() {
            tf_fields.push(LogField {
                name: format!("{}_{axis}_rad", f.id),
                unit: "rad".into(),
                si_per_unit: 1.0,
            });
            tf_taps.push(Tap::Output { index, element });
        }
    }
    all.push(Pending {
        topic: TF_TOPIC.into(),
        description: "frame transforms: level → ground → each stage → platform → instrument, angles × log.exaggeration".into(),
        kind: LogKind::Transforms,
        fields: tf_fields,
        taps: tf_taps,
        scene: false,
    });
    all.push(Pending {
        topic: SCENE_TOPIC.into(),
        description:
            "the 3D scene: the ground, each stage's plate and the instrument, each in its frame"
                .into(),
        kind: LogKind::Scene,
        fields: Vec::new(),
        taps: Vec::new(),
        scene: true,
    });
    // Rates and overrides.
    let step_s = spec.run.step_s;
    let mut channels = Vec::new();
    let mut seen = BTreeSet::new();
    for p in all {
        if !seen.insert(p.topic.clone()) {
            return Err(bad(
                "log",
                format!(
                    "two channels of design `{}` on topic `{}`",
                    spec.platform.name(),
                    p.topic
                ),
            ));
        }
        let over = spec.log.channels.get(&p.topic);
        if over.is_some_and(|o| o.off) {
            continue;
        }
        let rate = over.and_then(|o| o.rate_hz).unwrap_or(if p.scene {
            spec.log.scene_rate_hz
        } else {
            spec.log.rate_hz
        });
        let decimation = ((1.0 / (rate * step_s)).round() as u64).max(1);
        channels.push(LogChannel {
            topic: p.topic,
            description: p.description,
            kind: p.kind,
            fields: p.fields,
            decimation,
            rate_hz: 1.0 / (decimation as f64 * step_s),
            taps: p.taps,
        });
    }
    Ok((
        pd,
        LogLayout {
            design: spec.platform.name().to_string(),
            instrument: spec.instrument.name().to_string(),
            step_s,
            warmup_steps: geometry.warmup_steps,
            total_steps: geometry.warmup_steps + geometry.measured_steps,
            exaggeration: spec.log.exaggeration,
            channels,
            frames,
        },
    ))
}

/// The run's sampling (as [`crate::prepare`] sets it).
pub(crate) fn geometry_of(spec: &RunSpec) -> RunGeometry {
    let s = &spec.run;
    let n_total = (s.duration_s / s.step_s).round() as u64;
    let n_warm = (s.warmup_s / s.step_s).round() as u64;
    RunGeometry {
        step_s: s.step_s,
        warmup_steps: n_warm,
        measured_steps: n_total - n_warm,
    }
}

/// The layout of `spec`'s run log ([`log_diagram`] without keeping the diagram).
///
/// # Errors
/// As [`log_diagram`].
pub fn log_layout(spec: &RunSpec) -> Result<LogLayout, TestbenchError> {
    Ok(log_diagram(spec)?.1)
}

/// Check the topics of `log.channels` against the runs of `spec` (its platform and each
/// `[[compare]]` design): each must be a topic of one of them.
///
/// # Errors
/// The first unknown topic, naming its key, with the topics the runs have.
pub fn check_log_channels(spec: &RunSpec) -> Result<(), TestbenchError> {
    if !spec.log.enabled || spec.log.channels.is_empty() {
        return Ok(());
    }
    let mut known = BTreeSet::new();
    for r in spec.runs() {
        let mut all = r.clone();
        all.log.channels.clear();
        for c in log_layout(&all)?.channels {
            known.insert(c.topic);
        }
    }
    for topic in spec.log.channels.keys() {
        if !known.contains(topic) {
            let list: Vec<&str> = known.iter().map(String::as_str).collect();
            return Err(bad(
                &format!("log.channels.\"{topic}\""),
                format!(
                    "is not a topic of this scenario's runs (topics: {})",
                    list.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The level of a [`RunLog::event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventLevel {
    /// Information (start, warm-up end, end).
    Info,
    /// Something the reader should know (a run stopped early, no prediction).
    Warning,
    /// A failure.
    Error,
}

/// The sink of a logged run ([`crate::run_logged`]): told the layout before the first step,
/// then fed each channel's values (SI) at its due steps and the run's events. It only
/// observes: it cannot change the run.
pub trait RunLog {
    /// Called once, before the first step.
    fn begin(&mut self, layout: &LogLayout);
    /// Channel `channel`'s values (SI, in [`LogChannel::fields`] order) at the end of step
    /// `step` (time `step·step_s`).
    fn record(&mut self, channel: usize, step: u64, values: &[f64]);
    /// An event at the end of step `step` (0: the start).
    fn event(&mut self, step: u64, level: EventLevel, text: &str);
}

/// Feeds a [`RunLog`] from each step's exported outputs and the estimators' traces.
pub(crate) struct LogTaps {
    /// Per channel: next due step, decimation, taps.
    due: Vec<(u64, u64, Vec<Tap>)>,
    next: u64,
    values: Vec<f64>,
}

impl LogTaps {
    pub(crate) fn new(layout: &LogLayout) -> LogTaps {
        let due: Vec<(u64, u64, Vec<Tap>)> = layout
            .channels
            .iter()
            .map(|c| (c.decimation, c.decimation, c.taps.clone()))
            .collect();
        let next = due.iter().map(|d| d.0).min().unwrap_or(u64::MAX);
        let width = layout
            .channels
            .iter()
            .map(|c| c.fields.len())
            .max()
            .unwrap_or(0);
        LogTaps {
            due,
            next,
            values: vec![0.0; width],
        }
    }

    /// After step `step`: record every channel due.
    #[inline]
    pub(crate) fn observe(
        &mut self,
        step: u64,
        outputs: &padsim_dynamics::SignalView,
        estimators: &[Box<dyn Estimator>],
        log: &mut dyn RunLog,
    ) {
        if step < self.next {
            return;
        }
        let mut next = u64::MAX;
        for (ch, (due, dec, taps)) in self.due.iter_mut().enumerate() {
            if *due == step {
                let mut ok = true;
                for (v, t) in self.values.iter_mut().zip(taps.iter()) {
                    *v = match *t {
                        Tap::Output { index, element } => outputs.output(index)[element],
                        Tap::Estimator(i) => match estimators[i].trace() {
                            Some(x) => x,
                            None => {
                                ok = false;
                                0.0
                            }
                        },
                    };
                }
                if ok {
                    log.record(ch, step, &self.values[..taps.len()]);
                }
                *due += *dec;
            }
            next = next.min(*due);
        }
        self.next = next;
    }
}
