//! Sweeps: a `[sweep]` table expands one scenario file into many runs ([`expand`] →
//! [`Expansion`] of [`ExpandedRun`]s).
//!
//! ```toml
//! [sweep]
//! seeds = 8                                            # Monte-Carlo: 8 seeds per point
//! "platform.params.loop_gain_per_s" = [0.02, 0.04]     # a grid axis: listed values
//! "run.step_s" = { log_from = 0.002, log_to = 0.01, count = 3 }   # log-spaced values
//! [sweep.zip]                                          # lists that advance together
//! "platform.params.vial.time_constant_s" = [5.0, 10.0]
//! "run.warmup_s" = [300.0, 600.0]
//! ```
//!
//! `[sweep]` is a wrapper around the scenario, not part of `RunSpec`: it is taken out of the
//! document, and each parameter point is the rest of the document with the point's values set
//! at their key paths, written back as TOML and loaded by [`crate::parse`] — so every check of
//! a scenario applies to every point, and an error is reported at the sweep key (and value)
//! that caused it. Seeds are the last, fastest axis: [`replica_seed`].
//!
//! The format (keys, ranges, run ids, seeds): `docs/scenarios.md`, "Sweeps".

use std::path::{Path, PathBuf};

use padsim_testbench::RunSpec;
use serde::Serialize;

use crate::doc::Doc;
use crate::locate::{KeyIndex, KeyPath, Segment, line_col};
use crate::{Located, ScenarioError, suggest};

/// The most runs one scenario file may expand into.
pub const MAX_SWEEP_RUNS: u64 = 100_000;

/// Significant digits of a number in a run id (more where two values would read the same).
const LABEL_DIGITS: usize = 6;

/// The longest value text in a run id; longer values are numbered instead (`v3`).
const MAX_LABEL_CHARS: usize = 48;

/// Registries a range `{ every = "…" }` can name, and their names.
fn registry(which: &str) -> Option<&'static [&'static str]> {
    match which {
        "design" => Some(padsim_platforms::Design::NAMES),
        "instrument" => Some(padsim_testbench::Instrument::NAMES),
        "procedure" => Some(padsim_testbench::Procedure::NAMES),
        _ => None,
    }
}

const REGISTRIES: [&str; 3] = ["design", "instrument", "procedure"];
const RANGE_KEYS: [&str; 6] = ["log_from", "log_to", "from", "to", "count", "every"];

/// The seed of Monte-Carlo replica `replica` (0, 1, …, `seeds` − 1) of a parameter point whose
/// scenario seed (`run.seed`) is `scenario_seed`: `StreamSeed::new(scenario_seed,
/// "sweep/seeds").child_index(replica)` of `padsim_random` — a pure function of the two, so a
/// point's replica `k` has the same seed (and the same ground realisation) at every point of
/// the sweep, and adding a point or a file to a batch changes no other run.
///
/// ```
/// let a = padsim_scenario::replica_seed(1, 0);
/// assert_eq!(a, padsim_scenario::replica_seed(1, 0));
/// assert_ne!(a, padsim_scenario::replica_seed(1, 1));
/// assert_ne!(a, padsim_scenario::replica_seed(2, 0));
/// ```
pub fn replica_seed(scenario_seed: u64, replica: u64) -> u64 {
    padsim_random::StreamSeed::new(scenario_seed, "sweep/seeds")
        .child_index(replica)
        .0
}

/// The fingerprint of a resolved run spec: 64-bit FNV-1a ([`padsim_random::fnv1a`]) over its
/// canonical JSON (`serde_json`'s compact form: fields in schema order, floats in their
/// shortest round-trip form), written `fnv1a64:` and 16 hex digits. A batch stores it in each
/// run's report and redoes a run whose spec no longer hashes the same.
pub fn spec_hash<T: Serialize>(spec: &T) -> String {
    let bytes = serde_json::to_vec(spec).unwrap_or_else(|e| e.to_string().into_bytes());
    format!("fnv1a64:{:016x}", padsim_random::fnv1a(&bytes))
}

/// `text` with every character outside `A-Z a-z 0-9 . _ -` replaced by `_`, and never
/// empty, `.`-led or longer than needed: a safe file or folder name.
pub fn safe_component(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with('.') {
        s.insert(0, '_');
    }
    s
}

/// The name a scenario file gives its runs' ids: its file stem, made safe.
pub fn scenario_name(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    safe_component(&stem)
}

/// One swept key's value in one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Swept {
    /// The key path set in the scenario (`platform.params.loop_gain_per_s`).
    pub key: String,
    /// The value set there.
    pub value: Doc,
}

/// One run of an expanded scenario.
#[derive(Clone, Debug)]
pub struct ExpandedRun {
    /// Readable, stable id, also a relative folder path (`/`-separated safe components):
    /// `NAME`, `NAME/LABEL=VALUE/…`, `…/seed=K`.
    pub id: String,
    /// The id of its parameter point (the id without `/seed=K`).
    pub point_id: String,
    /// The parameter point's index in the expansion (runs of one point differ by seed only).
    pub point: usize,
    /// The Monte-Carlo replica (`seed=K`), when the sweep has `seeds`.
    pub replica: Option<u64>,
    /// The swept keys' values, in axis order.
    pub values: Vec<Swept>,
    /// The run's checked spec (its `run.seed` derived for a replica).
    pub spec: RunSpec,
}

/// A scenario file expanded into its runs (one run when it has no `[sweep]`).
#[derive(Clone, Debug)]
pub struct Expansion {
    /// The name heading the run ids (the file stem).
    pub name: String,
    /// Where it came from.
    pub source_path: PathBuf,
    /// The swept key paths, in axis order (empty without a `[sweep]`).
    pub keys: Vec<String>,
    /// `seeds` of the sweep (Monte-Carlo replicas per point), if given.
    pub seeds: Option<u64>,
    /// The runs, parameter points in order (the first axis slowest), seeds fastest.
    pub runs: Vec<ExpandedRun>,
    /// Whether the file has a `[sweep]` (without one, its one run is the scenario).
    pub swept: bool,
}

/// Loads a scenario file and expands its `[sweep]` (see the module doc). A file without one
/// gives its one run, id the file stem.
///
/// # Errors
/// As [`crate::load`]; a bad `[sweep]` or a point that fails a check is reported at the sweep
/// key (`FILE:LINE:COL: sweep."KEY"[I]: …`), with the run it made.
pub fn expand(path: impl AsRef<Path>) -> Result<Expansion, ScenarioError> {
    let path = path.as_ref();
    let text = crate::file::read_text_limited(path, crate::MAX_SCENARIO_BYTES)?;
    expand_text(&text, path)
}

/// [`expand`] on scenario text; `origin` names it in errors and ids, and relative table paths
/// are resolved beside it.
///
/// # Errors
/// As [`expand`], less the file checks.
pub fn expand_text(text: &str, origin: &Path) -> Result<Expansion, ScenarioError> {
    let file = origin.display().to_string();
    let name = scenario_name(origin);
    let index = crate::syntax_index(text, &file)?;
    let sweep_path = KeyPath::parse("sweep");
    if !index.contains(&sweep_path) {
        let s = crate::parse(text, origin)?;
        return Ok(Expansion {
            name: name.clone(),
            source_path: origin.to_path_buf(),
            keys: Vec::new(),
            seeds: None,
            runs: vec![ExpandedRun {
                id: name.clone(),
                point_id: name,
                point: 0,
                replica: None,
                values: Vec::new(),
                spec: s.spec,
            }],
            swept: false,
        });
    }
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
    let at_key = |path: &KeyPath, message: String| {
        at(
            index.offset_of(path).unwrap_or(0),
            Some(path.to_string()),
            message,
        )
    };

    let mut doc: Doc = toml::from_str(text).map_err(|e| crate::locate_de_error(&e, &index, &at))?;
    let sweep = doc.remove("sweep").unwrap_or(Doc::Table(Vec::new()));
    if !matches!(sweep, Doc::Table(_)) {
        return Err(at_key(
            &sweep_path,
            format!("expected a table, found {}", sweep.kind()),
        ));
    }
    if matches!(&doc, Doc::Table(t) if t.is_empty()) {
        // Only a [sweep]: the runs are the default scenario's (an empty file is refused, a
        // file with a sweep is not empty).
        doc = Doc::Table(vec![("run".into(), Doc::Table(Vec::new()))]);
    }

    let plan = Plan::parse(&sweep, &sweep_path, &index, &at_key)?;
    let total_points = plan.points();
    let seeds = plan.seeds.unwrap_or(1);
    if total_points.saturating_mul(seeds) > MAX_SWEEP_RUNS {
        return Err(at_key(
            &sweep_path,
            format!(
                "expands into {} runs ({total_points} points × {seeds} seeds), more than the \
                 {MAX_SWEEP_RUNS} a scenario file may",
                total_points as u128 * seeds as u128
            ),
        ));
    }

    // A document loaded as a scenario file of its own (every check), its error unplaced.
    let load = |d: &Doc| -> Result<RunSpec, Located> {
        let generated = toml::to_string(d).map_err(|e| Located {
            file: file.clone(),
            line: 1,
            col: 1,
            key: None,
            message: format!("cannot write the swept scenario as TOML: {e}"),
        })?;
        match crate::parse(&generated, origin) {
            Ok(s) => Ok(s.spec),
            Err(ScenarioError::At(l)) => Err(l),
            Err(other) => Err(Located {
                file: file.clone(),
                line: 1,
                col: 1,
                key: None,
                message: other.to_string(),
            }),
        }
    };
    // The scenario without its sweep: an error it makes on its own is shown where it is written.
    let base_error = load(&doc).err().map(|l| (l.key, l.message));

    let mut runs = Vec::new();
    for point in 0..total_points as usize {
        let choice = plan.choice(point);
        let point_id = std::iter::once(name.clone())
            .chain(
                plan.keys_of(&choice)
                    .map(|(k, i)| format!("{}={}", k.label, k.value_labels[i])),
            )
            .collect::<Vec<_>>()
            .join("/");
        let mut d = doc.clone();
        let mut values = Vec::new();
        for (k, i) in plan.keys_of(&choice) {
            d.set(&k.target, k.values[i].clone())
                .map_err(|m| at_key(&k.at, format!("`{}`: {m}", k.target)))?;
            values.push(Swept {
                key: k.target.to_string(),
                value: k.values[i].clone(),
            });
        }
        let spec = load(&d).map_err(|l| {
            let chosen: Vec<(&AxisKey, usize)> = plan.keys_of(&choice).collect();
            let own = base_error.as_ref() == Some(&(l.key.clone(), l.message.clone()));
            if own || chosen.is_empty() {
                // The scenario's own error, whatever the sweep sets: where it is written.
                let path = l.key.as_deref().map(KeyPath::parse);
                let offset = path.as_ref().and_then(|p| index.offset_of(p)).unwrap_or(0);
                return at(offset, l.key, l.message);
            }
            let errkey = l.key.as_deref().map(KeyPath::parse);
            let related = |t: &KeyPath| {
                errkey
                    .as_ref()
                    .is_some_and(|e| e.0.starts_with(&t.0) || t.0.starts_with(&e.0))
            };
            let (k, i) = chosen
                .iter()
                .find(|(k, _)| related(&k.target))
                .unwrap_or(&chosen[0]);
            let what = match &l.key {
                Some(key) => format!("{key}: {}", l.message),
                None => l.message.clone(),
            };
            // A key the scenario does not have is the sweep key's fault, whatever its value.
            if l.message.starts_with("unknown key") || l.message.starts_with("missing key") {
                return at_key(&k.at, format!("{what} (run `{point_id}`)"));
            }
            at_key(
                &k.value_at(*i),
                format!(
                    "{what} (run `{point_id}`, {} = {})",
                    k.target,
                    k.values[*i].to_inline()
                ),
            )
        })?;
        match plan.seeds {
            None => runs.push(ExpandedRun {
                id: point_id.clone(),
                point_id,
                point,
                replica: None,
                values,
                spec,
            }),
            Some(n) => {
                for k in 0..n {
                    let mut s = spec.clone();
                    s.run.seed = replica_seed(spec.run.seed, k);
                    runs.push(ExpandedRun {
                        id: format!("{point_id}/seed={k}"),
                        point_id: point_id.clone(),
                        point,
                        replica: Some(k),
                        values: values.clone(),
                        spec: s,
                    });
                }
            }
        }
    }
    Ok(Expansion {
        name,
        source_path: origin.to_path_buf(),
        keys: plan
            .axes
            .iter()
            .flat_map(|a| a.keys.iter().map(|k| k.target.to_string()))
            .collect(),
        seeds: plan.seeds,
        runs,
        swept: true,
    })
}

/// One swept key: where it sets a value, where it is written, its values and their labels.
#[derive(Debug)]
struct AxisKey {
    /// The key path it sets in the scenario.
    target: KeyPath,
    /// Where it is written (`sweep."platform.params.k"`, `sweep.zip.…`).
    at: KeyPath,
    /// Whether its values are a written list (so each value has its own place).
    listed: bool,
    values: Vec<Doc>,
    /// The key's name in run ids (the shortest unique tail of its path).
    label: String,
    /// Each value's text in run ids.
    value_labels: Vec<String>,
}

impl AxisKey {
    /// Where value `i` is written: the list element, or the range.
    fn value_at(&self, i: usize) -> KeyPath {
        let mut p = self.at.clone();
        if self.listed {
            p.0.push(Segment::Index(i));
        }
        p
    }
}

/// One axis of the grid: a key, or the zipped keys that advance together.
#[derive(Debug)]
struct Axis {
    keys: Vec<AxisKey>,
    len: usize,
    offset: usize,
}

/// A parsed `[sweep]`.
#[derive(Debug)]
struct Plan {
    axes: Vec<Axis>,
    seeds: Option<u64>,
}

impl Plan {
    fn points(&self) -> u64 {
        self.axes
            .iter()
            .fold(1u64, |n, a| n.saturating_mul(a.len as u64))
    }

    /// Point `p`'s value index on each axis (the first axis slowest).
    fn choice(&self, mut p: usize) -> Vec<usize> {
        let mut c = vec![0; self.axes.len()];
        for (i, a) in self.axes.iter().enumerate().rev() {
            c[i] = p % a.len;
            p /= a.len;
        }
        c
    }

    /// The keys a point sets and each one's value index, in axis order.
    fn keys_of<'a>(
        &'a self,
        choice: &'a [usize],
    ) -> impl Iterator<Item = (&'a AxisKey, usize)> + 'a {
        self.axes
            .iter()
            .zip(choice)
            .flat_map(|(a, &i)| a.keys.iter().map(move |k| (k, i)))
    }

    fn parse(
        sweep: &Doc,
        at: &KeyPath,
        index: &KeyIndex,
        err: &dyn Fn(&KeyPath, String) -> ScenarioError,
    ) -> Result<Plan, ScenarioError> {
        let Doc::Table(entries) = sweep else {
            return Err(err(at, format!("expected a table, found {}", sweep.kind())));
        };
        let mut seeds = None;
        let mut grid: Vec<AxisKey> = Vec::new();
        let mut zip: Option<(KeyPath, Vec<AxisKey>)> = None;
        for (k, v) in entries {
            let here = at.child(k);
            match k.as_str() {
                "seeds" => {
                    let n = match v {
                        Doc::Int(n) if *n >= 1 && (*n as u64) <= MAX_SWEEP_RUNS => *n as u64,
                        Doc::Int(n) => {
                            return Err(err(
                                &here,
                                format!(
                                    "must be in [1, {MAX_SWEEP_RUNS}] (runs per point), got {n}"
                                ),
                            ));
                        }
                        other => {
                            return Err(err(
                                &here,
                                format!(
                                    "expected a positive integer (runs per point), found {}",
                                    other.kind()
                                ),
                            ));
                        }
                    };
                    seeds = Some(n);
                }
                "zip" => {
                    let Doc::Table(_) = v else {
                        return Err(err(
                            &here,
                            format!(
                                "expected a table of lists that advance together, found {}",
                                v.kind()
                            ),
                        ));
                    };
                    let mut keys = Vec::new();
                    collect_keys(v, &here, &KeyPath::default(), &mut keys, err)?;
                    if keys.is_empty() {
                        return Err(err(&here, "lists no key to sweep".into()));
                    }
                    zip = Some((here, keys));
                }
                _ => {
                    let one = Doc::Table(vec![(k.clone(), v.clone())]);
                    collect_keys(&one, at, &KeyPath::default(), &mut grid, err)?;
                }
            }
        }
        let offset_of = |p: &KeyPath| index.offset_of(p).unwrap_or(0);
        let mut axes: Vec<Axis> = grid
            .into_iter()
            .map(|k| Axis {
                len: k.values.len(),
                offset: offset_of(&k.at),
                keys: vec![k],
            })
            .collect();
        if let Some((zip_at, mut keys)) = zip {
            keys.sort_by_key(|k| offset_of(&k.at));
            let len = keys[0].values.len();
            if let Some(k) = keys.iter().find(|k| k.values.len() != len) {
                return Err(err(
                    &k.at,
                    format!(
                        "zipped lists advance together: `{}` has {}, `{}` has {}",
                        k.target,
                        values(k.values.len()),
                        keys[0].target,
                        values(len)
                    ),
                ));
            }
            let offset = offset_of(&zip_at);
            axes.push(Axis { keys, len, offset });
        }
        axes.sort_by_key(|a| a.offset);
        if axes.is_empty() && seeds.is_none() {
            return Err(err(
                at,
                "sweeps nothing: give `seeds = N`, a key path with a list of values, or a `zip` table"
                    .into(),
            ));
        }
        // No key swept twice, nor one inside another.
        let all: Vec<&AxisKey> = axes.iter().flat_map(|a| &a.keys).collect();
        for (i, a) in all.iter().enumerate() {
            for b in &all[..i] {
                if a.target.0.starts_with(&b.target.0) || b.target.0.starts_with(&a.target.0) {
                    return Err(err(
                        &a.at,
                        format!(
                            "`{}` is swept already (by `{}`): a key takes one sweep",
                            a.target, b.at
                        ),
                    ));
                }
            }
        }
        label_keys(&mut axes);
        Ok(Plan { axes, seeds })
    }
}

/// The keys to sweep in `table` (written at `at`, setting paths under `prefix`): a list or a
/// range is a key's values; another table goes on the key path (`platform.params.k = [...]`
/// written with dotted keys or sub-tables).
fn collect_keys(
    table: &Doc,
    at: &KeyPath,
    prefix: &KeyPath,
    out: &mut Vec<AxisKey>,
    err: &dyn Fn(&KeyPath, String) -> ScenarioError,
) -> Result<(), ScenarioError> {
    let Doc::Table(entries) = table else {
        return Ok(());
    };
    for (k, v) in entries {
        let here = at.child(k);
        let mut target = prefix.clone();
        target.0.extend(KeyPath::parse(k).0);
        match v {
            Doc::Array(items) => {
                if items.is_empty() {
                    return Err(err(
                        &here,
                        "expected at least one value, found an empty list".into(),
                    ));
                }
                out.push(AxisKey {
                    target,
                    at: here,
                    listed: true,
                    values: items.clone(),
                    label: String::new(),
                    value_labels: Vec::new(),
                });
            }
            Doc::Table(t) if t.iter().any(|(key, _)| RANGE_KEYS.contains(&key.as_str())) => {
                let values = range_values(v, &here, err)?;
                out.push(AxisKey {
                    target,
                    at: here,
                    listed: false,
                    values,
                    label: String::new(),
                    value_labels: Vec::new(),
                });
            }
            Doc::Table(_) => collect_keys(v, &here, &target, out, err)?,
            other => {
                let mut m = format!(
                    "expected the values to sweep: a list `[a, b, …]` or a range \
                     (`{{ log_from, log_to, count }}`, `{{ from, to, count }}`, `{{ every = \"design\" }}`), \
                     found {} {}",
                    other.kind(),
                    other.to_inline()
                );
                if prefix.is_root()
                    && at.0.len() == 1
                    && let Some(s) = suggest(k, ["seeds", "zip"])
                {
                    m.push_str(&format!("; did you mean `{s}`?"));
                }
                return Err(err(&here, m));
            }
        }
    }
    Ok(())
}

/// The values of a range table written at `at`.
fn range_values(
    range: &Doc,
    at: &KeyPath,
    err: &dyn Fn(&KeyPath, String) -> ScenarioError,
) -> Result<Vec<Doc>, ScenarioError> {
    let Doc::Table(entries) = range else {
        return Ok(Vec::new());
    };
    let has = |k: &str| entries.iter().any(|(key, _)| key == k);
    let allowed: &[&str] = if has("every") {
        &["every"]
    } else if has("log_from") || has("log_to") {
        &["log_from", "log_to", "count"]
    } else {
        &["from", "to", "count"]
    };
    for (k, _) in entries {
        if !allowed.contains(&k.as_str()) {
            let list = allowed
                .iter()
                .map(|a| format!("`{a}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let mut m = format!("unknown key in a range, expected {list}");
            if let Some(s) = suggest(k, RANGE_KEYS) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            return Err(err(&at.child(k), m));
        }
    }
    if let Some(which) = range.get("every") {
        let names = match which {
            Doc::Str(w) => registry(w),
            _ => None,
        };
        return match names {
            Some(names) => Ok(names.iter().map(|n| Doc::Str((*n).to_string())).collect()),
            None => {
                let mut m = format!(
                    "expected one of `design`, `instrument`, `procedure` (every name of that \
                     registry), found {}",
                    which.to_inline()
                );
                if let Doc::Str(w) = which
                    && let Some(s) = suggest(w, REGISTRIES)
                {
                    m.push_str(&format!("; did you mean `{s}`?"));
                }
                Err(err(&at.child("every"), m))
            }
        };
    }
    let log = allowed[0] == "log_from";
    let number = |key: &str| -> Result<f64, ScenarioError> {
        let here = at.child(key);
        match range.get(key) {
            None => Err(err(at, format!("missing key `{key}`"))),
            Some(v) => match v.as_f64() {
                Some(x) if x.is_finite() && (!log || x > 0.0) => Ok(x),
                Some(x) => Err(err(
                    &here,
                    format!(
                        "must be finite{}, got {x}",
                        if log { " and > 0 (log-spaced)" } else { "" }
                    ),
                )),
                None => Err(err(&here, format!("expected a number, found {}", v.kind()))),
            },
        }
    };
    let (from, to) = if log {
        (number("log_from")?, number("log_to")?)
    } else {
        (number("from")?, number("to")?)
    };
    let count = match range.get("count") {
        None => return Err(err(at, "missing key `count`".into())),
        Some(Doc::Int(n)) if *n >= 2 && (*n as u64) <= MAX_SWEEP_RUNS => *n as usize,
        Some(Doc::Int(n)) => {
            return Err(err(
                &at.child("count"),
                format!(
                    "must be in [2, {MAX_SWEEP_RUNS}] (values from `from` to `to` included), got {n} \
                     (list a single value as `[x]`)"
                ),
            ));
        }
        Some(other) => {
            return Err(err(
                &at.child("count"),
                format!("expected an integer, found {}", other.kind()),
            ));
        }
    };
    let last = (count - 1) as f64;
    Ok((0..count)
        .map(|i| {
            let x = if i == 0 {
                from
            } else if i == count - 1 {
                to
            } else if log {
                from * (to / from).powf(i as f64 / last)
            } else {
                from + (to - from) * (i as f64 / last)
            };
            Doc::Float(x)
        })
        .collect())
}

fn values(n: usize) -> String {
    format!("{n} value{}", if n == 1 { "" } else { "s" })
}

/// Each key's label (the shortest tail of its path that no other swept key ends with; a
/// `name` key keeps its table: `platform.name`) and its values' labels (unique per key).
fn label_keys(axes: &mut [Axis]) {
    let paths: Vec<Vec<String>> = axes
        .iter()
        .flat_map(|a| &a.keys)
        .map(|k| {
            k.target
                .0
                .iter()
                .map(|s| match s {
                    Segment::Key(k) => k.clone(),
                    Segment::Index(i) => i.to_string(),
                })
                .collect()
        })
        .collect();
    let tail = |p: &[String], n: usize| p[p.len().saturating_sub(n)..].join(".");
    let mut labels = Vec::new();
    for p in &paths {
        let mut n = if p.last().is_some_and(|s| s == "name") {
            2
        } else {
            1
        };
        while n < p.len()
            && paths
                .iter()
                .filter(|q| q.len() >= n && tail(q, n) == tail(p, n))
                .count()
                > 1
        {
            n += 1;
        }
        labels.push(safe_component(&tail(p, n.min(p.len()))));
    }
    let mut labels = labels.into_iter();
    for k in axes.iter_mut().flat_map(|a| a.keys.iter_mut()) {
        k.label = labels.next().unwrap_or_default();
        k.value_labels = value_labels(&k.values);
    }
}

fn value_labels(values: &[Doc]) -> Vec<String> {
    let numbered = || {
        (0..values.len())
            .map(|i| format!("v{i}"))
            .collect::<Vec<_>>()
    };
    for digits in [LABEL_DIGITS, 17] {
        let labels: Option<Vec<String>> = values
            .iter()
            .map(|v| {
                v.label(digits)
                    .map(|s| safe_component(&s))
                    .filter(|s| s.chars().count() <= MAX_LABEL_CHARS)
            })
            .collect();
        let Some(labels) = labels else {
            return numbered();
        };
        let mut sorted = labels.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() == labels.len() {
            return labels;
        }
    }
    numbered()
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[run]\nduration_s = 2200.0\nwarmup_s = 1500.0\n\
                        [platform]\nname = \"mit-level-vial\"\n[[procedure]]\nname = \"gyro-drift-filter\"\n\
                        params = { time_constants_s = [10.0] }\n";

    fn expand_str(extra: &str) -> Result<Expansion, String> {
        expand_text(&format!("{BASE}{extra}"), Path::new("t/sw.toml")).map_err(|e| e.to_string())
    }

    #[test]
    fn a_grid_a_zip_and_seeds_expand_in_order_with_readable_ids() {
        let e = expand_str(
            "[sweep]\nseeds = 2\n\"platform.params.loop_gain_per_s\" = [0.02, 0.04]\n\
             [sweep.zip]\n\"run.warmup_s\" = [1500.0, 1600.0]\n\"platform.params.vial.time_constant_s\" = [10.0, 5.0]\n",
        )
        .unwrap();
        let ids: Vec<&str> = e.runs.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids.len(), 8);
        assert_eq!(
            ids[0],
            "sw/loop_gain_per_s=0.02/warmup_s=1500/time_constant_s=10/seed=0"
        );
        assert_eq!(
            ids[7],
            "sw/loop_gain_per_s=0.04/warmup_s=1600/time_constant_s=5/seed=1"
        );
        assert_eq!(e.keys.len(), 3);
        let r = &e.runs[3];
        assert_eq!(r.spec.run.warmup_s, 1600.0);
        assert_eq!(r.point, 1);
        assert_eq!(r.replica, Some(1));
        // Replica k has the same seed at every point.
        assert_eq!(e.runs[0].spec.run.seed, e.runs[2].spec.run.seed);
        assert_ne!(e.runs[0].spec.run.seed, e.runs[1].spec.run.seed);
        assert_eq!(e.runs[1].spec.run.seed, replica_seed(1, 1));
    }

    #[test]
    fn ranges_and_registries() {
        let e = expand_str(
            "[sweep]\n\"platform.params.loop_gain_per_s\" = { log_from = 0.01, log_to = 0.1, count = 3 }\n",
        )
        .unwrap();
        let gains: Vec<f64> = e
            .runs
            .iter()
            .map(|r| r.values[0].value.as_f64().unwrap())
            .collect();
        assert_eq!(gains[0], 0.01);
        assert!((gains[1] - 0.01 * 10f64.sqrt()).abs() < 1e-15);
        assert_eq!(gains[2], 0.1);
        assert_eq!(e.runs[1].id, "sw/loop_gain_per_s=0.0316228");
        let e = expand_str("[sweep]\n\"platform.name\" = { every = \"design\" }\n").unwrap();
        assert_eq!(e.runs.len(), padsim_platforms::Design::NAMES.len());
        assert_eq!(
            e.runs[0].id,
            format!("sw/platform.name={}", padsim_platforms::Design::NAMES[0])
        );
        // Dotted keys written unquoted are the same path.
        let e = expand_str("[sweep]\nplatform.params.loop_gain_per_s = [0.02]\n").unwrap();
        assert_eq!(e.keys, ["platform.params.loop_gain_per_s"]);
    }

    #[test]
    fn errors_are_at_the_sweep_key() {
        let e = expand_str("[sweep]\n\"platform.params.loop_gian_per_s\" = [0.02, 0.04]\n")
            .unwrap_err();
        assert!(
            e.starts_with("t/sw.toml:10:1: sweep.\"platform.params.loop_gian_per_s\": platform.params.loop_gian_per_s: unknown key"),
            "{e}"
        );
        assert!(
            e.ends_with("did you mean `loop_gain_per_s`? (run `sw/loop_gian_per_s=0.02`)"),
            "{e}"
        );
        let e = expand_str("[sweep]\n\"run.step_s\" = [0.01, \"fast\"]\n").unwrap_err();
        assert!(
            e.starts_with("t/sw.toml:10:23: sweep.\"run.step_s\"[1]: run.step_s: expected a number, found string"),
            "{e}"
        );
        let e =
            expand_str("[sweep]\n\"platform.params.loop_gain_per_s\" = [0.02, 5.0]\n").unwrap_err();
        assert!(
            e.starts_with("t/sw.toml:10:44: sweep.\"platform.params.loop_gain_per_s\"[1]: "),
            "{e}"
        );
        assert!(e.contains("makes the loop unstable"), "{e}");
        assert!(e.contains("(run `sw/loop_gain_per_s=5`"), "{e}");
        let e = expand_str("[sweep]\n\"procedure[3].name\" = [\"platform-error\"]\n").unwrap_err();
        assert!(e.contains("`procedure` has 1 entry written, no [3]"), "{e}");
        let e = expand_str("[sweep]\nseed = 4\n").unwrap_err();
        assert!(
            e.starts_with("t/sw.toml:10:1: sweep.seed: expected the values to sweep"),
            "{e}"
        );
        assert!(e.ends_with("did you mean `seeds`?"), "{e}");
        let e =
            expand_str("[sweep]\n\"run.step_s\" = { log_from = 0.01, log_too = 0.1, count = 3 }\n")
                .unwrap_err();
        assert!(
            e.contains("sweep.\"run.step_s\".log_too: unknown key in a range"),
            "{e}"
        );
        let e =
            expand_str("[sweep.zip]\n\"run.step_s\" = [0.01, 0.005]\n\"run.warmup_s\" = [100.0]\n")
                .unwrap_err();
        assert!(e.contains("zipped lists advance together"), "{e}");
        let e = expand_str("[sweep]\nseeds = 0\n").unwrap_err();
        assert!(e.contains("sweep.seeds: must be in [1, "), "{e}");
        // The scenario's own error stays where it is written.
        let e = expand_text(
            "[run]\nstep_s = -1.0\n[sweep]\nseeds = 2\n",
            Path::new("t/own.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("t/own.toml:2:1: run.step_s: must be finite and > 0"),
            "{e}"
        );
    }

    #[test]
    fn without_a_sweep_one_run_named_after_the_file() {
        let e = expand_text(BASE, Path::new("dir/plain.toml")).unwrap();
        assert_eq!(e.runs.len(), 1);
        assert_eq!(e.runs[0].id, "plain");
        assert!(!e.swept);
    }

    #[test]
    fn labels_keep_keys_apart() {
        let e = expand_str(
            "[sweep]\n\"platform.name\" = [\"mit-level-vial\"]\n\"instrument.name\" = [\"gyro\"]\n",
        )
        .unwrap();
        assert_eq!(
            e.runs[0].id,
            "sw/platform.name=mit-level-vial/instrument.name=gyro"
        );
        assert_eq!(safe_component("a b/c"), "a_b_c");
        assert_eq!(safe_component(".."), "_..");
        assert_eq!(safe_component(""), "_");
        assert_eq!(
            value_labels(&[Doc::Float(1.0000001), Doc::Float(1.0000002)]),
            ["1.0000001", "1.0000002"]
        );
        assert_eq!(value_labels(&[Doc::Int(1), Doc::Int(1)]), ["v0", "v1"]);
    }

    #[test]
    fn spec_hashes_are_stable_and_tell_specs_apart() {
        let a = RunSpec::default();
        let mut b = a.clone();
        b.run.seed = 2;
        assert_eq!(spec_hash(&a), spec_hash(&a.clone()));
        assert_ne!(spec_hash(&a), spec_hash(&b));
        assert!(spec_hash(&a).starts_with("fnv1a64:") && spec_hash(&a).len() == 24);
    }
}
