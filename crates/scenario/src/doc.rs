//! [`Doc`]: a scenario's TOML document as a plain tree of values that a sweep can edit and
//! write back — every TOML value kept as written (integers up to 2⁶⁴ − 1, `nan` and `inf`,
//! datetimes), which neither `toml::Value` (integers up to 2⁶³ − 1) nor `serde_json::Value`
//! (no `nan`) can hold.

use std::fmt;
use std::str::FromStr;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
use toml::value::Datetime;

use crate::locate::{KeyPath, Segment};

/// The name under which `toml` hands a datetime to a deserialiser (a one-key table).
const DATETIME_FIELD: &str = "$__toml_private_datetime";

/// One TOML value.
#[derive(Clone, Debug, PartialEq)]
pub enum Doc {
    /// `true` or `false`.
    Bool(bool),
    /// An integer from −2⁶³ to 2⁶³ − 1.
    Int(i64),
    /// An integer above 2⁶³ − 1 (a seed).
    UInt(u64),
    /// A float (`nan` and `inf` included).
    Float(f64),
    /// A string.
    Str(String),
    /// An offset or local date-time, date or time.
    Datetime(Datetime),
    /// An array (inline, or an array of tables).
    Array(Vec<Doc>),
    /// A table, its keys in the order the parser handed them over.
    Table(Vec<(String, Doc)>),
}

impl Doc {
    /// The TOML type's name, as the scenario's messages say it ("float", "table", …).
    pub fn kind(&self) -> &'static str {
        match self {
            Doc::Bool(_) => "boolean",
            Doc::Int(_) | Doc::UInt(_) => "integer",
            Doc::Float(_) => "float",
            Doc::Str(_) => "string",
            Doc::Datetime(_) => "datetime",
            Doc::Array(_) => "array",
            Doc::Table(_) => "table",
        }
    }

    /// The value of `key` in a table (`None` for another kind or an absent key).
    pub fn get(&self, key: &str) -> Option<&Doc> {
        match self {
            Doc::Table(entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// Removes `key` from a table and returns its value.
    pub fn remove(&mut self, key: &str) -> Option<Doc> {
        match self {
            Doc::Table(entries) => {
                let i = entries.iter().position(|(k, _)| k == key)?;
                Some(entries.remove(i).1)
            }
            _ => None,
        }
    }

    /// The value as a number, if it is an integer or a float.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Doc::Int(i) => Some(i as f64),
            Doc::UInt(u) => Some(u as f64),
            Doc::Float(x) => Some(x),
            _ => None,
        }
    }

    /// Sets the value at `path` (from this table), creating the tables on the way that are not
    /// written. An array entry must be written already: a sweep changes the entries a scenario
    /// has, it does not invent them.
    ///
    /// # Errors
    /// What stands in the way, naming the path written so far: a value that is not a table
    /// where a key follows, not an array where an index follows, an index past the end.
    pub fn set(&mut self, path: &KeyPath, value: Doc) -> Result<(), String> {
        let mut here = self;
        let mut walked = KeyPath::default();
        for (i, seg) in path.0.iter().enumerate() {
            let last = i + 1 == path.0.len();
            let shown = if walked.is_root() {
                "the document".to_string()
            } else {
                format!("`{walked}`")
            };
            here = match seg {
                Segment::Key(k) => {
                    let Doc::Table(entries) = here else {
                        return Err(format!(
                            "{shown} is {} {}, not a table: it has no key `{k}`",
                            article(here.kind()),
                            here.kind()
                        ));
                    };
                    let at = match entries.iter().position(|(key, _)| key == k) {
                        Some(at) => at,
                        None if matches!(path.0.get(i + 1), Some(Segment::Index(_))) => {
                            return Err(format!(
                                "`{}` is not written in the scenario: a sweep changes the \
                                 entries a scenario writes (write them out)",
                                walked.child(k)
                            ));
                        }
                        None => {
                            entries.push((k.clone(), Doc::Table(Vec::new())));
                            entries.len() - 1
                        }
                    };
                    &mut entries[at].1
                }
                Segment::Index(n) => {
                    let Doc::Array(items) = here else {
                        return Err(format!(
                            "{shown} is {} {}, not an array: it has no entry [{n}]",
                            article(here.kind()),
                            here.kind()
                        ));
                    };
                    let len = items.len();
                    let Some(item) = items.get_mut(*n) else {
                        return Err(format!(
                            "{shown} has {len} entr{} written, no [{n}] (a sweep changes the \
                             entries a scenario writes: write them out)",
                            if len == 1 { "y" } else { "ies" }
                        ));
                    };
                    item
                }
            };
            match seg {
                Segment::Key(k) => walked = walked.child(k),
                Segment::Index(n) => walked.0.push(Segment::Index(*n)),
            }
            if last {
                *here = value;
                return Ok(());
            }
        }
        *here = value;
        Ok(())
    }

    /// A short, stable text for the value in a run id: numbers in at most `significant`
    /// digits, strings as written, arrays joined by `_`; `None` for a table or nested array
    /// (the caller then numbers the value). Unsafe characters are not replaced here.
    pub fn label(&self, significant: usize) -> Option<String> {
        Some(match self {
            Doc::Bool(b) => b.to_string(),
            Doc::Int(i) => i.to_string(),
            Doc::UInt(u) => u.to_string(),
            Doc::Float(x) => float_label(*x, significant),
            Doc::Str(s) => s.clone(),
            Doc::Datetime(d) => d.to_string(),
            Doc::Array(items) => {
                let parts: Option<Vec<String>> = items
                    .iter()
                    .map(|v| match v {
                        Doc::Array(_) | Doc::Table(_) => None,
                        other => other.label(significant),
                    })
                    .collect();
                parts?.join("_")
            }
            Doc::Table(_) => return None,
        })
    }

    /// The value in TOML's inline syntax (`0.04`, `"bare-floor"`, `[10.0, 1800.0]`,
    /// `{ name = "x" }`).
    pub fn to_inline(&self) -> String {
        match self {
            Doc::Bool(b) => b.to_string(),
            Doc::Int(i) => i.to_string(),
            Doc::UInt(u) => u.to_string(),
            Doc::Float(x) => float_toml(*x),
            Doc::Str(s) => format!("{s:?}"),
            Doc::Datetime(d) => d.to_string(),
            Doc::Array(items) => {
                let parts: Vec<String> = items.iter().map(Doc::to_inline).collect();
                format!("[{}]", parts.join(", "))
            }
            Doc::Table(entries) if entries.is_empty() => "{}".to_string(),
            Doc::Table(entries) => {
                let parts: Vec<String> = entries
                    .iter()
                    .map(|(k, v)| {
                        format!(
                            "{} = {}",
                            KeyPath(vec![Segment::Key(k.clone())]),
                            v.to_inline()
                        )
                    })
                    .collect();
                format!("{{ {} }}", parts.join(", "))
            }
        }
    }
}

fn article(kind: &str) -> &'static str {
    if kind.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A float as TOML writes it (`1.0`, `0.04`, `1e-7`, `nan`, `inf`).
fn float_toml(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        let s = format!("{x:?}");
        if s.contains(['.', 'e', 'E']) {
            s
        } else {
            format!("{s}.0")
        }
    }
}

/// `x` rounded to `significant` digits, written plainly between 1e-4 and 1e15 and with an
/// exponent outside (`0.0355656`, `1e-7`, `2.5e20`).
pub fn float_label(x: f64, significant: usize) -> String {
    if !x.is_finite() {
        return float_toml(x);
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = significant.clamp(1, 17);
    let rounded: f64 = format!("{:.*e}", digits - 1, x).parse().unwrap_or(x);
    let a = rounded.abs();
    if (1e-4..1e15).contains(&a) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

impl Serialize for Doc {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Doc::Bool(b) => s.serialize_bool(*b),
            Doc::Int(i) => s.serialize_i64(*i),
            Doc::UInt(u) => s.serialize_u64(*u),
            Doc::Float(x) => s.serialize_f64(*x),
            Doc::Str(v) => s.serialize_str(v),
            Doc::Datetime(d) => d.serialize(s),
            Doc::Array(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for v in items {
                    seq.serialize_element(v)?;
                }
                seq.end()
            }
            Doc::Table(entries) => {
                let mut map = s.serialize_map(Some(entries.len()))?;
                for (k, v) in entries {
                    map.serialize_entry(k, v)?;
                }
                map.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for Doc {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Doc, D::Error> {
        d.deserialize_any(DocVisitor)
    }
}

struct DocVisitor;

impl<'de> Visitor<'de> for DocVisitor {
    type Value = Doc;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Doc, E> {
        Ok(Doc::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Doc, E> {
        Ok(Doc::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Doc, E> {
        Ok(i64::try_from(v).map_or(Doc::UInt(v), Doc::Int))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Doc, E> {
        Ok(Doc::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Doc, E> {
        Ok(Doc::Str(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Doc, E> {
        Ok(Doc::Str(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Doc, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element()? {
            items.push(v);
        }
        Ok(Doc::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Doc, A::Error> {
        let mut entries: Vec<(String, Doc)> = Vec::new();
        while let Some(k) = map.next_key::<String>()? {
            let v: Doc = map.next_value()?;
            entries.push((k, v));
        }
        if let [(k, Doc::Str(text))] = entries.as_slice()
            && k == DATETIME_FIELD
        {
            return Datetime::from_str(text)
                .map(Doc::Datetime)
                .map_err(de::Error::custom);
        }
        Ok(Doc::Table(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_toml_value_survives_a_round_trip() {
        let text = "[run]\nseed = 18446744073709551615\nstep_s = nan\nx = -inf\n\
                    when = 1979-05-27T07:32:00Z\nn = -3\n[[procedure]]\nname = \"a\"\n\
                    params = { t = [1.0, 2] }\n";
        let doc: Doc = toml::from_str(text).unwrap();
        let run = doc.get("run").unwrap();
        assert_eq!(run.get("seed"), Some(&Doc::UInt(u64::MAX)));
        assert!(matches!(run.get("step_s"), Some(Doc::Float(x)) if x.is_nan()));
        assert!(matches!(run.get("when"), Some(Doc::Datetime(_))));
        let back = toml::to_string(&doc).unwrap();
        let again: Doc = toml::from_str(&back).unwrap();
        assert_eq!(toml::to_string(&again).unwrap(), back, "writing is stable");
        assert_eq!(
            again.get("run").unwrap().get("seed"),
            Some(&Doc::UInt(u64::MAX))
        );
        assert_eq!(again.get("run").unwrap().get("n"), Some(&Doc::Int(-3)));
    }

    #[test]
    fn set_creates_tables_but_not_array_entries() {
        let mut doc: Doc =
            toml::from_str("[run]\nstep_s = 0.01\n[[procedure]]\nname = \"a\"\n").unwrap();
        doc.set(&KeyPath::parse("platform.params.k"), Doc::Float(2.0))
            .unwrap();
        assert_eq!(
            doc.get("platform")
                .and_then(|p| p.get("params"))
                .and_then(|p| p.get("k")),
            Some(&Doc::Float(2.0))
        );
        doc.set(&KeyPath::parse("procedure[0].name"), Doc::Str("b".into()))
            .unwrap();
        let e = doc
            .set(&KeyPath::parse("procedure[1].name"), Doc::Int(1))
            .unwrap_err();
        assert!(
            e.starts_with("`procedure` has 1 entry written, no [1]"),
            "{e}"
        );
        let e = doc
            .set(&KeyPath::parse("run.step_s.x"), Doc::Int(1))
            .unwrap_err();
        assert_eq!(e, "`run.step_s` is a float, not a table: it has no key `x`");
        let e = doc
            .set(&KeyPath::parse("compare[0].name"), Doc::Int(1))
            .unwrap_err();
        assert!(
            e.starts_with("`compare` is not written in the scenario"),
            "{e}"
        );
        let e = doc.set(&KeyPath::parse("run[0]"), Doc::Int(1)).unwrap_err();
        assert_eq!(e, "`run` is a table, not an array: it has no entry [0]");
    }

    #[test]
    fn labels_are_short_and_stable() {
        assert_eq!(float_label(0.035565588200778, 6), "0.0355656");
        assert_eq!(float_label(0.04, 6), "0.04");
        assert_eq!(float_label(1e-7, 6), "1e-7");
        assert_eq!(float_label(2.5e20, 6), "2.5e20");
        assert_eq!(float_label(-3.0, 6), "-3");
        assert_eq!(float_label(0.0, 6), "0");
        assert_eq!(
            Doc::Array(vec![Doc::Float(10.0), Doc::Float(1800.0)])
                .label(6)
                .as_deref(),
            Some("10_1800")
        );
        assert_eq!(Doc::Table(vec![]).label(6), None);
        assert_eq!(Doc::Float(1.0).to_inline(), "1.0");
        assert_eq!(
            Doc::Table(vec![("name".into(), Doc::Str("x".into()))]).to_inline(),
            "{ name = \"x\" }"
        );
    }
}
