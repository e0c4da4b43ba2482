//! padsim-scenario: scenario files — strict TOML loading into the testbench's
//! [`RunSpec`], errors that name the file, line, column and key
//! path, and dumping a spec back with every default written out.
//!
//! Main items:
//! - [`load`]`(path)` and [`parse`]`(text, origin)` → [`Scenario`] (the checked
//!   [`RunSpec`], where it came from and its text), or a [`ScenarioError`]. A scenario that
//!   loads has passed every check there is before a run: the file checks (size, kind, text),
//!   TOML syntax, unknown keys and names (with a "did you mean"), types, PSD names and table
//!   files, `RunSpec::validate` and `padsim_testbench::check_before_run`.
//! - [`dump`]`(&spec)`: the spec as TOML, every default written, tables in schema order;
//!   `dump(parse(dump(x))) == dump(x)`.
//! - [`DEFAULT_SCENARIO`] (`scenarios/default.toml`, the default job) and
//!   [`default_scenario`].
//! - [`ScenarioSpec`]: what a schema type provides (serde both ways and its checks), so the
//!   machinery also serves other schema types ([`load_as`], [`parse_as`]).
//! - [`expand`]`(path)` → [`Expansion`]: a scenario with a `[sweep]` table (grids, zipped
//!   lists, ranges, Monte-Carlo [`replica_seed`]s) as its [`ExpandedRun`]s, each loaded and
//!   checked like a file of its own, with readable ids; [`spec_hash`] fingerprints a run's
//!   spec ([`sweep`] has the format, [`doc::Doc`] the document it edits). [`load`] and
//!   [`parse`] refuse a sweep: it is many runs.
//!
//! Every error is one line, `FILE:LINE:COL: KEY.PATH: what was expected, what was found`:
//!
//! ```
//! use std::path::Path;
//! let e = padsim_scenario::parse("[run]\nstep_s = 0.01\nduraton_s = 10.0\n", Path::new("a.toml"))
//!     .unwrap_err()
//!     .to_string();
//! assert!(e.starts_with("a.toml:3:1: run.duraton_s: unknown key, expected one of "), "{e}");
//! assert!(e.ends_with("; did you mean `duration_s`?"), "{e}");
//!
//! let s = padsim_scenario::default_scenario();
//! let text = padsim_scenario::dump(&s.spec)?;
//! assert_eq!(padsim_scenario::parse(&text, Path::new("dumped.toml"))?.spec, s.spec);
//! # Ok::<(), padsim_scenario::ScenarioError>(())
//! ```
//!
//! The file format, every key, its unit, default and range: `docs/scenarios.md`.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;
use toml::de::DeTable;

pub mod doc;
mod error;
mod file;
mod files;
pub mod locate;
mod message;
pub mod sweep;

pub use error::{Located, ScenarioError};
pub use file::MAX_SCENARIO_BYTES;
pub use files::{MAX_TABLE_BYTES, Reference, ReferenceError};
pub use locate::{KeyIndex, KeyPath, Segment, line_col};
use message::Concern;
pub use message::suggest;
pub use sweep::{
    ExpandedRun, Expansion, MAX_SWEEP_RUNS, Swept, expand, expand_text, replica_seed,
    safe_component, scenario_name, spec_hash,
};

use padsim_ground::Channel;
pub use padsim_testbench::RunSpec;

/// The default job's scenario (`scenarios/default.toml`, embedded): `mit-level-vial` beside
/// `bare-floor` at the reference site, the gyro with its input axis east under the
/// `gyro-drift-filter` test (τ = 10 s) and `platform-error`, one day at a 0.01-s step.
pub const DEFAULT_SCENARIO: &str = include_str!("../../../scenarios/default.toml");

/// The name [`default_scenario`] gives [`DEFAULT_SCENARIO`] in messages.
pub const DEFAULT_SCENARIO_NAME: &str = "<built-in default scenario>";

/// A schema type a scenario file deserialises into: serde both ways, and the checks that
/// serde's types cannot express.
pub trait ScenarioSpec: Serialize + DeserializeOwned {
    /// Every check beyond the types, in order, stopping at the first failure. The message
    /// starts with the dotted key path concerned in backticks (`` `run.step_s` must be … ``),
    /// which is how the error is placed at that key's line.
    fn check(&self) -> Result<(), String>;

    /// Hands each of the spec's references outside its file to `check` (which resolves a
    /// table file in place), stopping at the first failure, returned with the reference's
    /// dotted key path. Default: no references.
    ///
    /// # Errors
    /// The first reference `check` refused, with its key path.
    fn visit_references(
        &mut self,
        check: &mut dyn FnMut(Reference<'_>) -> Result<(), String>,
    ) -> Result<(), ReferenceError> {
        let _ = check;
        Ok(())
    }
}

/// `RunSpec::validate` then [`padsim_testbench::check_before_run`] (which builds each run's
/// diagram: the step's stability and accuracy, the procedures against the step).
impl ScenarioSpec for RunSpec {
    fn check(&self) -> Result<(), String> {
        padsim_testbench::check_before_run(self).map_err(|e| e.to_string())
    }

    /// `site.channels.NAME.psd` and `site.channels.NAME.table` of every overridden channel.
    fn visit_references(
        &mut self,
        check: &mut dyn FnMut(Reference<'_>) -> Result<(), String>,
    ) -> Result<(), ReferenceError> {
        for ch in Channel::ALL {
            let Some(o) = self.site.channels.get_mut(ch).as_mut() else {
                continue;
            };
            let failed = |key: &str| {
                let key = format!("site.channels.{}.{key}", ch.name());
                move |message| ReferenceError { key, message }
            };
            if let Some(name) = o.psd.as_deref() {
                check(Reference::BuiltinPsd(name)).map_err(failed("psd"))?;
            }
            if let Some(table) = o.table.as_mut() {
                check(Reference::TableFile(table)).map_err(failed("table"))?;
            }
        }
        Ok(())
    }
}

/// A checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario<T = RunSpec> {
    /// The spec, every table-file path resolved (absolute).
    pub spec: T,
    /// The file it came from (`None` for [`default_scenario`]); relative table paths were
    /// resolved against its directory.
    pub source_path: Option<PathBuf>,
    /// The scenario's text as read.
    pub text: String,
}

/// Loads and checks a scenario file (see the crate doc for the checks).
///
/// # Errors
/// A [`ScenarioError`] whose message starts with the file's name: no such file, not a regular
/// file, larger than [`MAX_SCENARIO_BYTES`], binary, empty, or a located error.
pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
    let path = path.as_ref();
    let text = file::read_text_limited(path, MAX_SCENARIO_BYTES)?;
    parse(&text, path)
}

/// [`load`] for any schema type.
///
/// # Errors
/// As [`load`].
pub fn load_as<T: ScenarioSpec>(path: impl AsRef<Path>) -> Result<Scenario<T>, ScenarioError> {
    let path = path.as_ref();
    let text = file::read_text_limited(path, MAX_SCENARIO_BYTES)?;
    parse_as(&text, path)
}

/// Parses and checks scenario text; `origin` names it in errors and is the file relative
/// table paths are resolved against. A scenario with a `[sweep]` is many runs, refused here
/// with an error at `sweep` ([`expand`] takes it).
///
/// # Errors
/// As [`load`], less the file checks.
pub fn parse(text: &str, origin: &Path) -> Result<Scenario, ScenarioError> {
    parse_as(text, origin).map_err(|e| match e {
        // A sweep is not one run: say what it is rather than "unknown key".
        ScenarioError::At(l) if l.key.as_deref() == Some("sweep") => ScenarioError::At(Located {
            message: "this scenario has a [sweep]: it expands into several runs (`padsim batch` \
                      runs them, `padsim dump --expand` lists them)"
                .to_string(),
            ..l
        }),
        other => other,
    })
}

/// The built-in default scenario ([`DEFAULT_SCENARIO`]), checked.
pub fn default_scenario() -> Scenario {
    let mut s = parse(DEFAULT_SCENARIO, Path::new(DEFAULT_SCENARIO_NAME))
        .unwrap_or_else(|e| panic!("the embedded default scenario is tested to load: {e}"));
    s.source_path = None;
    s
}

/// [`parse`] for any schema type.
///
/// # Errors
/// As [`parse`].
pub fn parse_as<T: ScenarioSpec>(text: &str, origin: &Path) -> Result<Scenario<T>, ScenarioError> {
    let file = origin.display().to_string();
    let at = |offset: usize, key: Option<String>, message: String| {
        let (line, col) = line_col(text, offset);
        ScenarioError::At(Located {
            file: file.clone(),
            line,
            col,
            key,
            message,
        })
    };

    // 1. TOML syntax, with every key's span kept for the messages below.
    let index = syntax_index(text, &file)?;

    // 2. The schema: unknown keys and names, types.
    let spec: T = toml::from_str(text).map_err(|e| locate_de_error(&e, &index, &at))?;

    // 3. References outside the file: PSD names and table files.
    let base_dir = origin.parent().unwrap_or(Path::new(""));
    let mut spec = spec;
    spec.visit_references(&mut |r| files::resolve(r, base_dir))
        .map_err(|bad| {
            let path = KeyPath::parse(&bad.key);
            let offset = index.offset_of(&path).unwrap_or(0);
            at(offset, Some(bad.key), bad.message)
        })?;

    // 4. The schema's own checks (ranges, consistency, the run's numerics).
    spec.check().map_err(|m| {
        let CheckMessage {
            path,
            parameter,
            rest,
        } = split_key_path(&m);
        let path = path.map(|p| check_path(&index, p, parameter.as_deref()));
        let offset = path.as_ref().and_then(|p| index.offset_of(p)).unwrap_or(0);
        at(offset, path.map(|p| p.to_string()), one_line(&rest))
    })?;

    Ok(Scenario {
        spec,
        source_path: Some(origin.to_path_buf()),
        text: text.to_string(),
    })
}

/// Checks `text`'s TOML syntax (the first error located, with the key or table it is in) and
/// that it holds at least one key; returns every key path's spans.
pub(crate) fn syntax_index(text: &str, file: &str) -> Result<KeyIndex, ScenarioError> {
    let at = |offset: usize, key: Option<String>, message: String| {
        let (line, col) = line_col(text, offset);
        ScenarioError::At(Located {
            file: file.to_string(),
            line,
            col,
            key,
            message,
        })
    };
    let (doc, syntax_errors) = DeTable::parse_recoverable(text);
    let index = KeyIndex::new(doc.get_ref());
    if let Some(e) = syntax_errors.first() {
        let span = e.span().unwrap_or(0..0);
        // The key the parser had reached, else the table it was in (plus the key at the error,
        // e.g. a duplicate key).
        // (After a syntax error the parser's recovery may give keys odd spans: a key is only
        // trusted when it is written before the error on the same line.)
        let same_line = |p: &KeyPath| {
            index.offset_of(p).is_some_and(|o| {
                o <= span.start && line_col(text, o).0 == line_col(text, span.start).0
            })
        };
        let key = index
            .path_at(&span)
            .filter(|p| same_line(p))
            .cloned()
            .or_else(|| {
                let table = index
                    .table_before(span.start, text)
                    .cloned()
                    .unwrap_or_default();
                let word = text.get(span.clone()).unwrap_or("");
                let path = match KeyPath::parse(word).0.as_slice() {
                    [Segment::Key(k)] if !k.is_empty() && is_key_path(k) => table.child(k),
                    _ => table,
                };
                (!path.is_root()).then_some(path)
            });
        let key = key.map(|p| p.to_string());
        let message = format!("invalid TOML: {}", one_line(e.message()));
        return Err(at(span.start, key, message));
    }
    if index.is_empty() {
        return Err(ScenarioError::Empty {
            path: file.to_string(),
        });
    }
    Ok(index)
}

/// A deserialisation error placed at the key it is about (see [`parse_as`], stage 2).
pub(crate) fn locate_de_error(
    e: &toml::de::Error,
    index: &KeyIndex,
    at: &dyn Fn(usize, Option<String>, String) -> ScenarioError,
) -> ScenarioError {
    let span = e.span().unwrap_or(0..0);
    let mut path = index.path_at(&span).cloned().unwrap_or_default();
    let mut offset = span.start;
    let (mut message, concern) = message::rewrite_with_concern(e.message());
    // Errors raised while reading a whole table carry the table's span: point at the key.
    // (An unknown key is shown at the key, an unknown name at the name.)
    let mut refine = |to: KeyPath, path: &mut KeyPath, at_value: bool| {
        let found = if at_value {
            index.value_offset_of(&to)
        } else {
            index.offset_of(&to).filter(|_| index.contains(&to))
        };
        if let Some(o) = found {
            offset = o;
            *path = to;
        }
    };
    match concern {
        Concern::UnknownKey(k) if path.0.last() != Some(&Segment::Key(k.clone())) => {
            refine(path.child(&k), &mut path, false)
        }
        Concern::UnknownName => refine(path.child("name"), &mut path, true),
        Concern::NameBeforeParams if !index.contains(&path.child("name")) => {
            message =
                "missing key `name` (a named table is `name`, then optional `params`)".to_string();
        }
        Concern::NotAName => {
            let found = index.kind_of(&path).unwrap_or("another type");
            message = format!("expected a name (a string), found {found}");
        }
        _ => {}
    }
    let key = (!path.is_root()).then(|| path.to_string());
    at(offset, key, message)
}

/// A check's message split: its key path, a parameter it names inside that path, and the
/// rest of the message.
#[derive(Debug, PartialEq)]
struct CheckMessage {
    path: Option<KeyPath>,
    parameter: Option<String>,
    rest: String,
}

/// Splits a check's message: "`run.step_s` must be …" → (`run.step_s`, "must be …"). Also takes
/// unquoted dotted paths before a colon ("instrument.gyro: `tau_s` must be …" →
/// `instrument.gyro.tau_s`), as sensors' errors are wrapped, and notes a wrapped "parameter `p`"
/// after the path (a design's or sensor's own error), to be found inside the path.
fn split_key_path(message: &str) -> CheckMessage {
    let mut path = KeyPath::default();
    let mut rest = message.trim_start();
    while let Some((head, tail)) = rest.split_once(": ")
        && head.contains('.')
        && is_key_path(head)
    {
        path.0.extend(KeyPath::parse(head).0);
        rest = tail.trim_start();
    }
    if let Some(after) = rest.strip_prefix('`')
        && let Some(end) = after.find('`')
        && is_key_path(&after[..end])
    {
        path.0.extend(KeyPath::parse(&after[..end]).0);
        rest = after[end + 1..].trim_start_matches(':').trim_start();
    }
    if path.is_root() {
        return CheckMessage {
            path: None,
            parameter: None,
            rest: message.to_string(),
        };
    }
    let parameter = rest.find("parameter `").and_then(|i| {
        let name = &rest[i + 11..];
        let end = name.find('`')?;
        is_key_path(&name[..end]).then(|| name[..end].to_string())
    });
    CheckMessage {
        path: Some(path),
        parameter,
        rest: rest.to_string(),
    }
}

/// Where a check's message belongs: its path, or the parameter it names inside the path when
/// that is written (directly under it, or in exactly one sub-table, e.g. a design's
/// `vial.time_constant_s`).
fn check_path(index: &KeyIndex, path: KeyPath, parameter: Option<&str>) -> KeyPath {
    let Some(p) = parameter else {
        return path;
    };
    let direct = path.child(p);
    if index.contains(&direct) {
        return direct;
    }
    let name = Segment::Key(p.to_string());
    let found = {
        let mut inside = index
            .paths_under(&path)
            .filter(|q| q.0.last() == Some(&name));
        match (inside.next(), inside.next()) {
            (Some(q), None) => Some(q.clone()),
            _ => None,
        }
    };
    found.unwrap_or(path)
}

fn is_key_path(s: &str) -> bool {
    // Bare segments, and quoted ones (`log.channels."/platform/error_angle"`).
    let mut quoted = false;
    !s.is_empty()
        && s.chars().all(|c| {
            if c == '"' {
                quoted = !quoted;
                true
            } else {
                quoted || c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '[' | ']')
            }
        })
        && !quoted
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The spec as a TOML document: every field written (defaults included), tables in the
/// schema's order, deterministic; parsing it gives the same spec back.
///
/// # Errors
/// [`ScenarioError::Dump`] if the spec has a value the TOML writer does not take (a table path
/// that is not valid UTF-8).
pub fn dump<T: Serialize>(spec: &T) -> Result<String, ScenarioError> {
    toml::to_string(spec).map_err(|e| ScenarioError::Dump(one_line(&e.to_string())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_are_split_off_check_messages() {
        let split = |m: &str| {
            let c = split_key_path(m);
            (c.path.map(|p| p.to_string()), c.parameter, c.rest)
        };
        assert_eq!(
            split("`run.step_s` must be finite and > 0 (s), got -1"),
            (
                Some("run.step_s".into()),
                None,
                "must be finite and > 0 (s), got -1".into()
            )
        );
        assert_eq!(
            split("instrument.params.sensor: `tau_s` must be > 0"),
            (
                Some("instrument.params.sensor.tau_s".into()),
                None,
                "must be > 0".into()
            )
        );
        // Only the first backticked word is a path.
        assert_eq!(
            split("`procedure[0].name` `accel-threshold` needs an accelerometer"),
            (
                Some("procedure[0].name".into()),
                None,
                "`accel-threshold` needs an accelerometer".into()
            )
        );
        assert_eq!(
            split("`platform.params` design `x`: parameter `loop_gain_per_s` must be > 0"),
            (
                Some("platform.params".into()),
                Some("loop_gain_per_s".into()),
                "design `x`: parameter `loop_gain_per_s` must be > 0".into()
            )
        );
        assert_eq!(
            split("site: no such site `x`"),
            (None, None, "site: no such site `x`".into())
        );
    }

    #[test]
    fn a_named_parameter_is_found_inside_its_path() {
        let text = "[platform]\nname = \"mit-level-vial\"\n[platform.params]\n\
                    loop_gain_per_s = 1.0\n[platform.params.vial]\ntime_constant_s = -1.0\n";
        let index = KeyIndex::new(DeTable::parse(text).unwrap().get_ref());
        let at =
            |p: Option<&str>| check_path(&index, KeyPath::parse("platform.params"), p).to_string();
        assert_eq!(
            at(Some("loop_gain_per_s")),
            "platform.params.loop_gain_per_s"
        );
        assert_eq!(
            at(Some("time_constant_s")),
            "platform.params.vial.time_constant_s"
        );
        assert_eq!(at(Some("absent")), "platform.params");
        assert_eq!(at(None), "platform.params");
    }
}
