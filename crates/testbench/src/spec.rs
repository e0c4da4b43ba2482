//! What to run: [`RunSpec`] — the scenario schema. Its tables are `[run]` ([`RunSettings`]),
//! `[site]` ([`SiteSpec`]), `[platform]` (a `padsim_platforms::Design`), `[[compare]]` (more
//! designs on the same ground), `[instrument]` ([`Instrument`]), `[[procedure]]`
//! ([`Procedure`]) and `[log]` ([`LogSpec`], [`LogChannelSpec`]); plain serde structs with documented defaults,
//! unknown keys are errors.

use std::path::PathBuf;
use std::sync::Arc;

use padsim_dynamics::Integrator;
use padsim_ground::{Channel, ChannelSpec, Site};
use padsim_platforms::Design;
use padsim_spectra::{Psd, SignalUnit, TablePsd};
use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::Instrument;
use crate::procedure::Procedure;

/// The integrators a run may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorName {
    /// Classical fourth-order Runge–Kutta (default).
    #[default]
    Rk4,
    /// Forward Euler (first order; for step-convergence studies).
    Euler,
}

impl IntegratorName {
    /// The `dynamics` integrator.
    pub fn integrator(self) -> Integrator {
        match self {
            IntegratorName::Rk4 => Integrator::Rk4,
            IntegratorName::Euler => Integrator::Euler,
        }
    }
}

/// `[run]`: settings of the time-domain run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSettings {
    /// Simulated time, warm-up included (s), > `warmup_s`. Default 86 400 s (one day).
    pub duration_s: f64,
    /// Warm-up discarded before the statistics start (s), ≥ 0, at least 5 time constants of
    /// the slowest procedure filter and of the diagram's slowest mode (`check_before_run`).
    /// Default 600 s (the slowest mode of `mit-level-vial` has a time constant of 24 s, of
    /// `nortronics-blend` 300 s: give that one 1500 s).
    pub warmup_s: f64,
    /// Integrator step (s), > 0 and ≤ the ground stream's interval. Default 0.01 s.
    pub step_s: f64,
    /// Integrator. Default `rk4`.
    pub integrator: IntegratorName,
    /// Run seed (ground realisation and every noise source). Default 1.
    pub seed: u64,
    /// Ground stream sample rate (Hz), > 0. Default 100 Hz (content above 50 Hz is left out and
    /// accounted for in the predictions).
    pub ground_rate_hz: f64,
    /// Accuracy guard: the largest relative error `|ln R(λh) − λh| / |λh|` of any mode's
    /// discrete pole (`R` the integrator's amplification), in (0, 1]. A step above it is refused
    /// before the run with the largest accurate step. Default 0.01 (the gyro's 10-Hz rate loop
    /// allows steps up to ~0.016 s with RK4).
    pub max_pole_error: f64,
    /// Only these sources on (names as a report's `metadata.sources` lists them:
    /// `ground/accel_x`, …, `ground/azimuth_z`, and each disturbance, e.g. `gyro/arw`); the
    /// others are switched off. Default empty: every source on. For a noise budget's runs with
    /// one source on.
    pub sources: Vec<String>,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            duration_s: 86_400.0,
            warmup_s: 600.0,
            step_s: 0.01,
            integrator: IntegratorName::Rk4,
            seed: 1,
            ground_rate_hz: 100.0,
            max_pole_error: 0.01,
            sources: Vec::new(),
        }
    }
}

/// One channel's override in `[site.channels.NAME]`: exactly one of `psd`, `table`, `off`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelOverride {
    /// A built-in PSD model (`padsim list-psds`); its unit must suit the channel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub psd: Option<String>,
    /// A PSD table file (`frequency_hz,value`; the header names the unit), resolved relative to
    /// the scenario file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table: Option<PathBuf>,
    /// The unit of a `table`'s signal (its values are this unit squared per Hz): `g`, `m/s^2`
    /// for the accelerations, `arcsec`, `rad` for the rotations. Default: the channel's SI unit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// The channel switched off (zero motion).
    pub off: bool,
    /// Factor on the PSD, > 0. Default 1.
    pub scale: f64,
}

impl Default for ChannelOverride {
    fn default() -> Self {
        ChannelOverride {
            psd: None,
            table: None,
            unit: None,
            off: false,
            scale: 1.0,
        }
    }
}

/// Per-channel overrides of `[site.channels]`, in `padsim_ground::Channel::ALL` order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelOverrides {
    /// Acceleration along north.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_x: Option<ChannelOverride>,
    /// Acceleration along east.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_y: Option<ChannelOverride>,
    /// Acceleration along down.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_z: Option<ChannelOverride>,
    /// Tilt about north.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_x: Option<ChannelOverride>,
    /// Tilt about east.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_y: Option<ChannelOverride>,
    /// Azimuth (about down).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub azimuth_z: Option<ChannelOverride>,
}

impl ChannelOverrides {
    fn get(&self, ch: Channel) -> Option<&ChannelOverride> {
        match ch {
            Channel::AccelX => self.accel_x.as_ref(),
            Channel::AccelY => self.accel_y.as_ref(),
            Channel::AccelZ => self.accel_z.as_ref(),
            Channel::TiltX => self.tilt_x.as_ref(),
            Channel::TiltY => self.tilt_y.as_ref(),
            Channel::AzimuthZ => self.azimuth_z.as_ref(),
        }
    }

    /// Mutable access to channel `ch`'s override slot (used to resolve table paths).
    pub fn get_mut(&mut self, ch: Channel) -> &mut Option<ChannelOverride> {
        match ch {
            Channel::AccelX => &mut self.accel_x,
            Channel::AccelY => &mut self.accel_y,
            Channel::AccelZ => &mut self.accel_z,
            Channel::TiltX => &mut self.tilt_x,
            Channel::TiltY => &mut self.tilt_y,
            Channel::AzimuthZ => &mut self.azimuth_z,
        }
    }
}

/// `[site]`: the test site — a built-in ground-motion model, per-channel overrides, latitude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SiteSpec {
    /// Built-in site name (`padsim_ground::Site::builtin`). Default `"reference"`, the note's
    /// test station (Section III: eq. 71 on the three accelerations, the Figure 22
    /// reconstruction on both tilts and the azimuth).
    pub name: String,
    /// Geodetic latitude (deg, north positive), in [−90, 90]. Default 42.4 (Cambridge, Mass.:
    /// `padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG`).
    pub latitude_deg: f64,
    /// Per-channel overrides (default none).
    pub channels: ChannelOverrides,
}

impl Default for SiteSpec {
    fn default() -> Self {
        SiteSpec {
            name: "reference".to_string(),
            latitude_deg: padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG,
            channels: ChannelOverrides::default(),
        }
    }
}

/// A PSD that is zero everywhere (a channel switched off), in the unit of the channel it
/// replaces.
#[derive(Debug)]
struct ZeroPsd(padsim_spectra::SignalUnit);

impl Psd for ZeroPsd {
    fn value(&self, _f_hz: f64) -> f64 {
        0.0
    }
    fn unit(&self) -> padsim_spectra::SignalUnit {
        self.0.clone()
    }
    fn name(&self) -> &str {
        "off"
    }
}

/// A PSD times a factor.
#[derive(Debug)]
struct ScaledPsd(Arc<dyn Psd>, f64, String);

impl Psd for ScaledPsd {
    fn value(&self, f_hz: f64) -> f64 {
        self.1 * self.0.value(f_hz)
    }
    fn unit(&self) -> padsim_spectra::SignalUnit {
        self.0.unit()
    }
    fn name(&self) -> &str {
        &self.2
    }
}

/// The unit of a table for channel `ch`: `unit` by symbol, or the channel's SI unit.
fn table_unit(ch: Channel, unit: Option<&str>) -> Result<SignalUnit, String> {
    let translation = ch.is_translation();
    let u = match unit {
        None if translation => SignalUnit::m_per_s2(),
        None => SignalUnit::rad(),
        Some("g") if translation => SignalUnit::g(),
        Some("m/s^2") if translation => SignalUnit::m_per_s2(),
        Some("arcsec") if !translation => SignalUnit::arcsec(),
        Some("rad") if !translation => SignalUnit::rad(),
        Some(other) => {
            return Err(format!(
                "`{other}` is not a unit of channel {} (expected {})",
                ch.name(),
                if translation {
                    "`g` or `m/s^2`"
                } else {
                    "`arcsec` or `rad`"
                }
            ));
        }
    };
    Ok(u)
}

impl SiteSpec {
    /// The site: the built-in one with the overrides applied.
    ///
    /// # Errors
    /// Unknown site or PSD name, a table that does not load, an override with not exactly one
    /// of `psd`/`table`/`off`, a bad `scale`, a unit that does not suit the channel — each
    /// naming the key (`site.channels.tilt_x.psd`, …).
    pub fn site(&self) -> Result<Site, TestbenchError> {
        let mut site = Site::builtin(&self.name).map_err(|e| bad("site.name", e.to_string()))?;
        for ch in Channel::ALL {
            let Some(o) = self.channels.get(ch) else {
                continue;
            };
            let key = format!("site.channels.{}", ch.name());
            let chosen =
                usize::from(o.psd.is_some()) + usize::from(o.table.is_some()) + usize::from(o.off);
            if chosen != 1 {
                return Err(bad(
                    &key,
                    format!("needs exactly one of `psd`, `table` or `off = true`, got {chosen}"),
                ));
            }
            if !(o.scale.is_finite() && o.scale > 0.0) {
                return Err(bad(
                    &format!("{key}.scale"),
                    format!("must be finite and > 0, got {}", o.scale),
                ));
            }
            let psd: Arc<dyn Psd> = if o.off {
                Arc::new(ZeroPsd(site.channel(ch).psd.unit()))
            } else if let Some(name) = &o.psd {
                let p = padsim_spectra::builtin(name).ok_or_else(|| {
                    bad(
                        &format!("{key}.psd"),
                        format!(
                            "unknown PSD `{name}` (known: {})",
                            padsim_spectra::builtin_names().join(", ")
                        ),
                    )
                })?;
                Arc::from(p)
            } else {
                let path = o.table.as_ref().expect("one of the three");
                let unit = table_unit(ch, o.unit.as_deref())
                    .map_err(|reason| bad(&format!("{key}.unit"), reason))?;
                let t = TablePsd::from_csv_path(path, unit)
                    .map_err(|e| bad(&format!("{key}.table"), e.to_string()))?;
                Arc::new(t)
            };
            let psd: Arc<dyn Psd> = if o.scale == 1.0 {
                psd
            } else {
                let name = format!("{} x {}", o.scale, psd.name());
                Arc::new(ScaledPsd(psd, o.scale, name))
            };
            site = site
                .with_channel(ch, ChannelSpec::new(psd))
                .map_err(|e| bad(&key, e.to_string()))?;
        }
        Ok(site)
    }
}

/// `[log.channels."TOPIC"]`: one channel's override of `[log]`'s defaults.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogChannelSpec {
    /// Message rate (Hz), > 0: every `round(1/(rate_hz·step_s))`-th step, at least every step.
    /// Default: the channel kind's default (`[log]`'s `rate_hz`, `scene_rate_hz`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// The channel left out of the log.
    pub off: bool,
}

/// `[log]`: the MCAP run log (`run.mcap` beside `report.json`, for Foxglove; docs/logging.md).
/// Every channel is a topic named by stage and port (`/platform/error_angle`); its rate is
/// `rate_hz` unless `[log.channels."TOPIC"]` says otherwise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogSpec {
    /// Whether `padsim run -o DIR` (and `padsim batch`) write the log. Default true.
    pub enabled: bool,
    /// Default message rate of the signal channels and of the frame transforms `/tf` (Hz), > 0.
    /// Default 1 Hz: a day's run is 86 400 points a channel, which Foxglove's plots draw
    /// smoothly (the platform's modes are below 0.1 Hz; raise a channel's rate to see faster
    /// content). A rate is realised as every `round(1/(rate_hz·step_s))`-th step (at least
    /// every step); each channel's metadata gives the rate realised.
    pub rate_hz: f64,
    /// Rate of the 3D scene `/scene` (the plate and the instrument, re-sent so that a seek
    /// finds it) (Hz), > 0. Default 1/60 Hz.
    pub scene_rate_hz: f64,
    /// Also log every block output port of the diagram (sensor outputs, controller signals:
    /// `/vial_x/indicated_tilt`, `/active/torque_cmd_x/y`, …), beside the ground, each stage, the
    /// platform, the instrument and the procedures. Each exported port is one more output the
    /// simulator computes at every step. Default true.
    pub block_ports: bool,
    /// Factor on every angle in the 3D scene's frame transforms, > 0 (arcseconds are invisible
    /// at scale 1). Default 3600: 1 arcsec shows as 1 degree (the reference site's floor tilts
    /// by some arcseconds over minutes, a leveled platform stays within an arcsecond or two).
    /// The plotted channels are not scaled.
    pub exaggeration: f64,
    /// Log time of the run's start (ns): log time = `epoch_ns` + simulated time / `time_scale`.
    /// Default 0 (log time is simulated time).
    pub epoch_ns: u64,
    /// Simulated seconds per second of log time, ≥ 1. Default 1. MCAP readers take at most
    /// 0.9·2⁵³ ns (≈ 94 days) of log time: a longer run is refused unless a coarser time
    /// (`time_scale` > 1) brings it under; the plots' time axis is then simulated time divided
    /// by `time_scale`.
    pub time_scale: f64,
    /// Simulated time between two crash-safe points (s), > 0: the current chunk is closed
    /// (flushed to the file) at least this often, so a killed run loses at most that much. The
    /// chunk boundaries depend on simulated time only (the file's bytes do not depend on the
    /// machine's speed); should a chunk stay open for more than `flush_wall_s` of wall time,
    /// it is closed then as well. Default 60 s.
    pub chunk_s: f64,
    /// Longest wall time a chunk may stay open (s), > 0. Default 5 s.
    pub flush_wall_s: f64,
    /// Per-channel overrides, keyed by topic (`[log.channels."/platform/error_angle"]`). Default
    /// none.
    pub channels: std::collections::BTreeMap<String, LogChannelSpec>,
}

impl Default for LogSpec {
    fn default() -> Self {
        LogSpec {
            enabled: true,
            rate_hz: 1.0,
            scene_rate_hz: 1.0 / 60.0,
            block_ports: true,
            exaggeration: 3600.0,
            epoch_ns: 0,
            time_scale: 1.0,
            chunk_s: 60.0,
            flush_wall_s: 5.0,
            channels: std::collections::BTreeMap::new(),
        }
    }
}

/// The longest span of log time MCAP readers accept (ns): 0.9·2⁵³.
pub const MCAP_MAX_SPAN_NS: f64 = 0.9 * 9_007_199_254_740_992.0;

impl LogSpec {
    /// Static checks of `[log]` for a run of `duration_s` (the topics of `log.channels` are
    /// checked against the diagram in [`crate::check_before_run`]).
    ///
    /// # Errors
    /// The first bad value, naming its key; a run whose log time would exceed
    /// [`MCAP_MAX_SPAN_NS`].
    pub fn validate(&self, duration_s: f64) -> Result<(), TestbenchError> {
        let positive = |key: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(
                    key,
                    format!("must be finite and > 0 ({unit}), got {v}"),
                ))
            }
        };
        positive("log.rate_hz", self.rate_hz, "Hz")?;
        positive("log.scene_rate_hz", self.scene_rate_hz, "Hz")?;
        positive("log.exaggeration", self.exaggeration, "a factor")?;
        positive("log.chunk_s", self.chunk_s, "s")?;
        positive("log.flush_wall_s", self.flush_wall_s, "s")?;
        if !(self.time_scale.is_finite() && self.time_scale >= 1.0) {
            return Err(bad(
                "log.time_scale",
                format!(
                    "must be finite and >= 1 (simulated s per log s), got {}",
                    self.time_scale
                ),
            ));
        }
        for (topic, c) in &self.channels {
            if let Some(r) = c.rate_hz {
                positive(&format!("log.channels.\"{topic}\".rate_hz"), r, "Hz")?;
            }
        }
        if self.enabled {
            let span_ns = duration_s * 1e9 / self.time_scale;
            if span_ns > MCAP_MAX_SPAN_NS {
                let need = (duration_s * 1e9 / MCAP_MAX_SPAN_NS).ceil();
                return Err(bad(
                    "run.duration_s",
                    format!(
                        "{duration_s} s is {:.1} days of log time at log.time_scale = {}; MCAP \
                         readers take at most 0.9·2^53 ns ({:.1} days): set log.time_scale >= \
                         {need} (a coarser log time) or log.enabled = false",
                        span_ns / 86_400e9,
                        self.time_scale,
                        MCAP_MAX_SPAN_NS / 86_400e9
                    ),
                ));
            }
            // Message stamps are `builtin_interfaces/Time`: int32 seconds.
            let end_ns = self.epoch_ns as f64 + span_ns;
            if end_ns >= f64::from(i32::MAX) * 1e9 {
                return Err(bad(
                    "log.epoch_ns",
                    format!(
                        "{} ns plus the run's {:.0} s of log time passes 2^31 s, the largest \
                         message stamp (int32 seconds)",
                        self.epoch_ns,
                        span_ns * 1e-9
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Everything [`crate::run`] needs: one scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSpec {
    /// `[run]`: run settings.
    pub run: RunSettings,
    /// `[site]`: the site.
    pub site: SiteSpec,
    /// `[platform]`: the platform design (default `mit-level-vial` with the note's values).
    pub platform: Design,
    /// `[[compare]]`: more designs run beside `platform` on the same ground realisation, with the
    /// same instrument and procedures (default none).
    pub compare: Vec<Design>,
    /// `[instrument]`: the instrument under test (default: the gyro, input axis east).
    pub instrument: Instrument,
    /// `[[procedure]]`: the test procedures, all reduced from the same run (default: the gyro
    /// drift filter τ = 10 s and the platform error angle).
    pub procedure: Vec<Procedure>,
    /// `[log]`: run logs.
    pub log: LogSpec,
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec {
            run: RunSettings::default(),
            site: SiteSpec::default(),
            platform: Design::default(),
            compare: Vec::new(),
            instrument: Instrument::default(),
            procedure: Procedure::default_list(),
            log: LogSpec::default(),
        }
    }
}

pub(crate) fn bad(param: &str, reason: String) -> TestbenchError {
    TestbenchError::InvalidParameter {
        param: param.to_string(),
        reason,
    }
}

impl RunSpec {
    /// The site with its overrides, and every ground channel left out of `run.sources` (when
    /// that is not empty) switched off.
    ///
    /// # Errors
    /// As [`SiteSpec::site`].
    pub fn site(&self) -> Result<Site, TestbenchError> {
        let mut site = self.site.site()?;
        if !self.run.sources.is_empty() {
            for ch in Channel::ALL {
                if !self.run.sources.contains(&ch.stream_name()) {
                    let zero: Arc<dyn Psd> = Arc::new(ZeroPsd(site.channel(ch).psd.unit()));
                    site = site
                        .with_channel(ch, ChannelSpec::new(zero))
                        .map_err(|e| bad("run.sources", e.to_string()))?;
                }
            }
        }
        Ok(site)
    }

    /// The disturbances `run.sources` keeps on (`None`: all).
    pub fn only_sources(&self) -> Option<&[String]> {
        (!self.run.sources.is_empty()).then_some(self.run.sources.as_slice())
    }

    /// The same spec with `design` as its platform and no comparisons (one run of a scenario).
    pub fn with_platform(&self, design: Design) -> RunSpec {
        RunSpec {
            platform: design,
            compare: Vec::new(),
            ..self.clone()
        }
    }

    /// The shortest `run.duration_s` the spec accepts with its warm-up and procedures: the
    /// warm-up plus the longest record a procedure needs (and two samples per statistics
    /// batch). For shortened runs of a scenario (CI).
    pub fn min_duration_s(&self) -> f64 {
        let steps = (2 * crate::stats::BATCHES + 2) as f64 * self.run.step_s;
        let need = self
            .procedure
            .iter()
            .map(|p| p.def().min_measured_s())
            .fold(steps, f64::max);
        self.run.warmup_s + need
    }

    /// The runs of the scenario: the platform, then each `[[compare]]` design.
    pub fn runs(&self) -> Vec<RunSpec> {
        std::iter::once(self.platform.clone())
            .chain(self.compare.iter().cloned())
            .map(|d| self.with_platform(d))
            .collect()
    }

    /// Static checks of every field (naming the first bad one, as a dotted key path). The
    /// checks that need the diagram (step accuracy, slowest mode) are in
    /// [`crate::check_before_run`].
    pub fn validate(&self) -> Result<(), TestbenchError> {
        self.platform
            .validate()
            .map_err(|e| bad("platform.params", e.to_string()))?;
        for (i, d) in self.compare.iter().enumerate() {
            d.validate()
                .map_err(|e| bad(&format!("compare[{i}].params"), e.to_string()))?;
        }
        let lat = self.site.latitude_deg;
        if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
            return Err(bad(
                "site.latitude_deg",
                format!("must be in [-90, 90] (deg), got {lat}"),
            ));
        }
        self.site.site()?;
        let s = &self.run;
        if !(s.step_s.is_finite() && s.step_s > 0.0) {
            return Err(bad(
                "run.step_s",
                format!("must be finite and > 0 (s), got {}", s.step_s),
            ));
        }
        if !(s.ground_rate_hz.is_finite() && s.ground_rate_hz > 0.0) {
            return Err(bad(
                "run.ground_rate_hz",
                format!("must be finite and > 0 (Hz), got {}", s.ground_rate_hz),
            ));
        }
        if s.step_s > 1.0 / s.ground_rate_hz * (1.0 + 1e-9) {
            return Err(bad(
                "run.step_s",
                format!(
                    "{} s is longer than the ground stream's interval 1/ground_rate_hz = {} s: the \
                     integrator would skip ground samples (raise run.ground_rate_hz or shorten the step)",
                    s.step_s,
                    1.0 / s.ground_rate_hz
                ),
            ));
        }
        if !(s.warmup_s.is_finite() && s.warmup_s >= 0.0) {
            return Err(bad(
                "run.warmup_s",
                format!("must be finite and >= 0 (s), got {}", s.warmup_s),
            ));
        }
        if !(s.max_pole_error.is_finite() && s.max_pole_error > 0.0 && s.max_pole_error <= 1.0) {
            return Err(bad(
                "run.max_pole_error",
                format!("must be in (0, 1], got {}", s.max_pole_error),
            ));
        }
        // Two samples per statistics batch at least, so that every batch has a variance.
        let min_steps = 2 * crate::stats::BATCHES + 1;
        if !(s.duration_s.is_finite() && s.duration_s > s.warmup_s + min_steps as f64 * s.step_s) {
            return Err(bad(
                "run.duration_s",
                format!(
                    "must be finite and exceed warmup_s = {} s by at least {min_steps} steps (two \
                     per statistics batch), got {}",
                    s.warmup_s, s.duration_s
                ),
            ));
        }
        if s.duration_s / s.step_s > 1e11 {
            return Err(bad(
                "run.duration_s",
                format!(
                    "{} s at step {} s is more than 1e11 steps",
                    s.duration_s, s.step_s
                ),
            ));
        }
        self.instrument.def().validate()?;
        if self.procedure.is_empty() {
            return Err(bad(
                "procedure",
                "needs at least one [[procedure]] (e.g. name = \"platform-error\")".into(),
            ));
        }
        for (i, p) in self.procedure.iter().enumerate() {
            p.def()
                .validate(&self.instrument, self.run.step_s)
                .map_err(|e| prefix_error(&format!("procedure[{i}]"), e))?;
        }
        let measured_s = s.duration_s - s.warmup_s;
        for (i, p) in self.procedure.iter().enumerate() {
            let key = format!("procedure[{i}]");
            let settle = p.def().settling_time_s();
            if s.warmup_s < settle {
                return Err(bad(
                    "run.warmup_s",
                    format!(
                        "{} s is shorter than {key} (`{}`) needs to settle: at least {settle} s",
                        s.warmup_s,
                        p.name()
                    ),
                ));
            }
            let need = p.def().min_measured_s();
            if measured_s < need {
                return Err(bad(
                    "run.duration_s",
                    format!(
                        "{} s measures {measured_s} s after the warm-up; {key} (`{}`) needs at \
                         least {need} s",
                        s.duration_s,
                        p.name()
                    ),
                ));
            }
        }
        self.log.validate(s.duration_s)?;
        Ok(())
    }
}

/// `e` with its key path prefixed by `prefix` (`procedure[2]` + `params.taus_s`).
pub(crate) fn prefix_error(prefix: &str, e: TestbenchError) -> TestbenchError {
    match e {
        TestbenchError::InvalidParameter { param, reason } => TestbenchError::InvalidParameter {
            param: format!("{prefix}.{param}"),
            reason,
        },
        other => other,
    }
}
