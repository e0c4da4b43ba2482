//! Property tests: whatever the input — random bytes, near-miss edits of a good scenario,
//! documents built from the schema's own keys with random values of any type — `parse` never
//! panics, every error is one line that starts with the file's name, and every spec it accepts
//! dumps to a document that parses back to the same spec and the same dump.

use std::path::Path;

use std::path::PathBuf;
use std::sync::OnceLock;

use padsim_platforms::Design;
use padsim_scenario::{RunSpec, ScenarioError, dump, parse};
use padsim_testbench::{Instrument, Procedure};
use proptest::prelude::*;
use toml::{Table, Value};

const ORIGIN: &str = "prop.toml";

/// Cases per property: enough to reach every key with every kind of value over a few runs,
/// and a few seconds in release.
const CASES: u32 = 1024;

/// The checks every outcome must pass; on success the dump round trip.
fn check_outcome(text: &str) -> Result<(), TestCaseError> {
    match parse(text, origin()) {
        Ok(s) => {
            let once = dump(&s.spec).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = parse(&once, origin()).map_err(|e| {
                TestCaseError::fail(format!("the dump does not parse: {e}\n{once}"))
            })?;
            prop_assert_eq!(&back.spec, &s.spec);
            let twice = dump(&back.spec).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(twice, once);
        }
        Err(e) => {
            let line = e.to_string();
            prop_assert!(!line.contains('\n'), "not one line: {line}");
            let file = origin().display().to_string();
            prop_assert!(line.starts_with(&file), "does not name the file: {line}");
            if let ScenarioError::At(at) = &e {
                let lines = text.lines().count().max(1);
                prop_assert!(
                    at.line >= 1 && at.line <= lines + 1,
                    "line {} of {lines}",
                    at.line
                );
                prop_assert!(at.col >= 1);
            }
        }
    }
    Ok(())
}

/// The scenario file the documents are parsed as: in a scratch folder holding `table.csv`,
/// the PSD table the base documents refer to.
fn origin() -> &'static Path {
    static ORIGIN_PATH: OnceLock<PathBuf> = OnceLock::new();
    ORIGIN_PATH.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("padsim-scenario-prop-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("table.csv"),
            "frequency_hz,value\n1e-6,1e-8\n50,1e-12\n",
        )
        .unwrap();
        dir.join(ORIGIN)
    })
}

/// Valid documents holding every key the schema has: one per instrument, with every
/// registered design compared, every procedure that suits the instrument, and channel
/// overrides of each kind (a built-in PSD, a table file, off, a scale). Each parses.
fn base_documents() -> &'static [Table] {
    static DOCS: OnceLock<Vec<Table>> = OnceLock::new();
    DOCS.get_or_init(|| {
        let mut docs = Vec::new();
        for name in Instrument::NAMES {
            let mut spec = RunSpec {
                instrument: Instrument::by_name(name).unwrap(),
                compare: Design::NAMES
                    .iter()
                    .filter_map(|n| Design::by_name(n))
                    .collect(),
                ..RunSpec::default()
            };
            // The procedures that suit the instrument, at the default step or else at a step
            // fine enough for a fast instrument (the accelerometer's 1-ms lag).
            for step_s in [spec.run.step_s, 5e-4] {
                spec.run.step_s = step_s;
                // The warm-up the design's slowest mode needs (procedures' own settling
                // times are checked below, one procedure at a time).
                spec.procedure.clear();
                spec.run.warmup_s = spec
                    .run
                    .warmup_s
                    .max(padsim_testbench::required_warmup_s(&spec).unwrap());
                spec.run.ground_rate_hz = spec.run.ground_rate_hz.max(1.0 / step_s / 5.0);
                spec.procedure = Procedure::NAMES
                    .iter()
                    .filter_map(|n| Procedure::by_name(n))
                    .filter(|p| {
                        let one = RunSpec {
                            procedure: vec![p.clone()],
                            ..spec.clone()
                        };
                        padsim_testbench::check_before_run(&one).is_ok()
                    })
                    .collect();
                if !spec.procedure.is_empty() {
                    break;
                }
            }
            let mut doc: Table = toml::from_str(&dump(&spec).unwrap()).unwrap();
            let channels: Table = toml::from_str(
                "accel_x = { psd = \"weinstock-accel\", scale = 2.0 }\n\
                 accel_y = { table = \"table.csv\", unit = \"m/s^2\" }\n\
                 tilt_x = { off = true }\n",
            )
            .unwrap();
            if let Some(Value::Table(site)) = doc.get_mut("site") {
                site.insert("channels".into(), Value::Table(channels));
            }
            let text = toml::to_string(&doc).unwrap();
            if let Err(e) = parse(&text, origin()) {
                panic!("base document for `{name}` does not parse: {e}\n{text}");
            }
            docs.push(doc);
        }
        docs
    })
}

/// Every path (a list of keys and indices) of a document, tables and leaves alike.
fn paths(v: &Value, at: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                at.push(PathStep::Key(k.clone()));
                out.push(at.clone());
                paths(x, at, out);
                at.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(PathStep::Index(i));
                out.push(at.clone());
                paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn get_mut<'a>(v: &'a mut Value, path: &[PathStep]) -> Option<&'a mut Value> {
    let mut v = v;
    for step in path {
        v = match (step, v) {
            (PathStep::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (PathStep::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

/// What to do to a document.
#[derive(Clone, Debug)]
enum Mutation {
    /// Set the value at path number `n` (modulo the number of paths).
    Set(usize, Value),
    /// Remove the key (or array element) at path number `n`.
    Remove(usize),
    /// Rename the key at path number `n`.
    Rename(usize, String),
    /// Add a key to the table at (or holding) path number `n`.
    Add(usize, String, Value),
}

fn apply(doc: &mut Value, m: &Mutation) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    if all.is_empty() {
        return;
    }
    let pick = |n: usize| all[n % all.len()].clone();
    match m {
        Mutation::Set(n, value) => {
            if let Some(slot) = get_mut(doc, &pick(*n)) {
                *slot = value.clone();
            }
        }
        Mutation::Remove(n) | Mutation::Rename(n, _) => {
            let path = pick(*n);
            let (last, parent) = path.split_last().unwrap();
            let Some(parent) = get_mut(doc, parent) else {
                return;
            };
            match (last, parent) {
                (PathStep::Key(k), Value::Table(t)) => {
                    if let Some(v) = t.remove(k)
                        && let Mutation::Rename(_, new) = m
                    {
                        t.insert(new.clone(), v);
                    }
                }
                (PathStep::Index(i), Value::Array(a)) if *i < a.len() => {
                    a.remove(*i);
                }
                _ => {}
            }
        }
        Mutation::Add(n, key, value) => {
            let path = pick(*n);
            if let Some(Value::Table(t)) = get_mut(doc, &path) {
                t.insert(key.clone(), value.clone());
            } else if let Some(Value::Table(t)) = get_mut(doc, &path[..path.len() - 1]) {
                t.insert(key.clone(), value.clone());
            }
        }
    }
}

/// Names the schema knows (so a random string often hits a valid or near-valid one).
fn names() -> Vec<String> {
    let mut v: Vec<String> = Design::NAMES
        .iter()
        .chain(Procedure::NAMES)
        .chain(Instrument::NAMES)
        .chain(padsim_spectra::builtin_names())
        .map(|s| s.to_string())
        .collect();
    v.extend(["rk4", "euler", "reference", "", "table.csv"].map(String::from));
    v
}

fn scalar() -> impl Strategy<Value = Value> {
    let names = names();
    prop_oneof![
        prop_oneof![
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(0.0),
            Just(-0.0),
            Just(f64::MAX),
            Just(-f64::MAX),
            Just(f64::MIN_POSITIVE),
            Just(5e-324),
            Just(1e-300),
            Just(1e300),
            -1e3..1e6f64,
            any::<f64>(),
        ]
        .prop_map(Value::Float),
        prop_oneof![
            Just(i64::MAX),
            Just(i64::MIN),
            Just(0i64),
            -5..200i64,
            any::<i64>()
        ]
        .prop_map(Value::Integer),
        any::<bool>().prop_map(Value::Boolean),
        proptest::sample::select(names).prop_map(Value::String),
        "\\PC{0,16}".prop_map(Value::String),
    ]
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => scalar(),
        1 => proptest::collection::vec(scalar(), 0..4).prop_map(Value::Array),
        1 => proptest::collection::btree_map("[a-z_]{1,8}", scalar(), 0..3)
            .prop_map(|m| Value::Table(m.into_iter().collect())),
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        "[a-z_]{1,12}",
        proptest::sample::select(vec![
            "name",
            "params",
            "step_s",
            "seed",
            "psd",
            "table",
            "off",
            "scale",
            "enabled",
            "duration_s",
            "taus_s",
        ])
        .prop_map(String::from),
        "\\PC{1,8}",
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), value()).prop_map(|(n, v)| Mutation::Set(n, v)),
        2 => any::<usize>().prop_map(Mutation::Remove),
        1 => (any::<usize>(), key()).prop_map(|(n, k)| Mutation::Rename(n, k)),
        1 => (any::<usize>(), key(), value()).prop_map(|(n, k, v)| Mutation::Add(n, k, v)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(20261226), ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check_outcome(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn random_text_after_a_header_never_panics(tail in "\\PC{0,200}") {
        check_outcome(&format!("[run]\n{tail}"))?;
        check_outcome(&format!("[[procedure]]\nname = {tail}"))?;
    }

    #[test]
    fn edits_of_a_good_scenario_never_panic(
        cut in any::<usize>(),
        len in 0usize..40,
        insert in "\\PC{0,6}",
    ) {
        let good = dump(&RunSpec::default()).unwrap();
        let mut at = cut % (good.len() + 1);
        while !good.is_char_boundary(at) {
            at -= 1;
        }
        let mut end = (at + len).min(good.len());
        while !good.is_char_boundary(end) {
            end -= 1;
        }
        let edited = format!("{}{}{}", &good[..at], insert, &good[end..]);
        check_outcome(&edited)?;
    }

    #[test]
    fn schema_documents_with_random_values_never_panic(
        which in any::<usize>(),
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let docs = base_documents();
        let mut doc = Value::Table(docs[which % docs.len()].clone());
        for m in &mutations {
            apply(&mut doc, m);
        }
        // toml cannot write every shape (e.g. a table inside a mixed array); those documents
        // cannot be written by anyone either.
        if let Ok(text) = toml::to_string(&doc) {
            check_outcome(&text)?;
        }
    }

    #[test]
    fn random_valid_specs_round_trip(
        seed in 0..i64::MAX as u64,
        step_s in 1e-4..0.01f64,
        duration_s in 1e3..1e6f64,
        latitude_deg in -90.0..90.0f64,
        azimuth_deg in -720.0..720.0f64,
    ) {
        let text = format!(
            "[run]\nseed = {seed}\nstep_s = {step_s:?}\nduration_s = {duration_s:?}\n\
             [site]\nlatitude_deg = {latitude_deg:?}\n\
             [instrument]\nname = \"gyro\"\n[instrument.params]\ninput_axis_azimuth_deg = {azimuth_deg:?}\n"
        );
        let s = parse(&text, origin())
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(s.spec.run.seed, seed);
        check_outcome(&text)?;
    }
}
