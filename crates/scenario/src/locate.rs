//! Where a key is in the scenario text: an index from dotted key paths to byte spans, built
//! from toml's spanned document ([`toml::de::DeTable`]), and byte offsets turned into
//! `line:column`.

use std::fmt;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A key of a table.
    Key(String),
    /// An index into an array (an array of tables such as `[[procedure]]`, or an inline array).
    Index(usize),
}

/// A key path such as `procedure[1].params.taus_s`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KeyPath(pub Vec<Segment>);

impl KeyPath {
    /// Parses a dotted key path as the checks write it: `run.step_s`, `procedure[1].params`,
    /// or `procedure.1.params` (an all-digit segment is an index). Quoted segments are taken
    /// as written between the quotes.
    pub fn parse(text: &str) -> KeyPath {
        let mut segments = Vec::new();
        let mut rest = text.trim();
        while !rest.is_empty() {
            if let Some(after) = rest.strip_prefix('"') {
                let end = after.find('"').unwrap_or(after.len());
                segments.push(Segment::Key(after[..end].to_string()));
                rest = after.get(end + 1..).unwrap_or("");
            } else if let Some(after) = rest.strip_prefix('[') {
                let end = after.find(']').unwrap_or(after.len());
                let inner = after[..end].trim();
                match inner.parse::<usize>() {
                    Ok(i) => segments.push(Segment::Index(i)),
                    Err(_) => segments.push(Segment::Key(inner.to_string())),
                }
                rest = after.get(end + 1..).unwrap_or("");
            } else if let Some(after) = rest.strip_prefix('.') {
                rest = after;
            } else {
                let end = rest.find(['.', '[']).unwrap_or(rest.len());
                let word = &rest[..end];
                if !word.is_empty() && word.bytes().all(|b| b.is_ascii_digit()) {
                    match word.parse::<usize>() {
                        Ok(i) => segments.push(Segment::Index(i)),
                        Err(_) => segments.push(Segment::Key(word.to_string())),
                    }
                } else {
                    segments.push(Segment::Key(word.to_string()));
                }
                rest = &rest[end..];
            }
        }
        KeyPath(segments)
    }

    /// The path one step up (the root's parent is the root).
    pub fn parent(&self) -> KeyPath {
        let mut v = self.0.clone();
        v.pop();
        KeyPath(v)
    }

    /// True for the document itself.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// This path with one more key.
    pub fn child(&self, key: &str) -> KeyPath {
        let mut v = self.0.clone();
        v.push(Segment::Key(key.to_string()));
        KeyPath(v)
    }
}

fn is_bare(key: &str) -> bool {
    !key.is_empty()
        && key
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) => {
                    if i > 0 {
                        f.write_str(".")?;
                    }
                    if is_bare(k) {
                        f.write_str(k)?;
                    } else {
                        write!(f, "{k:?}")?;
                    }
                }
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A key (or array element) of the document and where it is.
#[derive(Clone, Debug)]
struct Entry {
    path: KeyPath,
    /// The key's span; `None` for an array element.
    key: Option<Range<usize>>,
    /// The value's span. For a table opened by a header (`[run]`, `[[procedure]]`) this is
    /// the header, not the table's body.
    value: Range<usize>,
    /// The value's TOML type ("string", "table", ...).
    kind: &'static str,
}

/// Every key path of a parsed document with its spans.
#[derive(Clone, Debug, Default)]
pub struct KeyIndex {
    entries: Vec<Entry>,
}

impl KeyIndex {
    /// Indexes a document parsed by [`DeTable::parse`].
    pub fn new(doc: &DeTable<'_>) -> KeyIndex {
        let mut entries = Vec::new();
        index_table(doc, &KeyPath::default(), &mut entries);
        KeyIndex { entries }
    }

    /// True when the document holds no key at all (an empty or comment-only file).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The key path whose key or value is the smallest span containing `span` (the key a
    /// deserialisation error at `span` is about), or `None` if no key contains it or the span
    /// is empty (the document's own).
    pub fn path_at(&self, span: &Range<usize>) -> Option<&KeyPath> {
        if span.is_empty() {
            // toml gives the document itself an empty span (e.g. a missing top-level key).
            return None;
        }
        let contains = |r: &Range<usize>| r.start <= span.start && span.end <= r.end;
        self.entries
            .iter()
            .filter_map(|e| {
                let best = [e.key.as_ref(), Some(&e.value)]
                    .into_iter()
                    .flatten()
                    .filter(|r| contains(r))
                    .map(|r| r.len())
                    .min()?;
                Some((best, e.path.0.len(), &e.path))
            })
            .min_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|(_, _, p)| p)
    }

    /// Every written path strictly under `path`.
    pub fn paths_under<'a>(&'a self, path: &'a KeyPath) -> impl Iterator<Item = &'a KeyPath> + 'a {
        self.entries
            .iter()
            .map(|e| &e.path)
            .filter(move |p| p.0.len() > path.0.len() && p.0.starts_with(&path.0))
    }

    /// Whether `path` itself is written in the document.
    pub fn contains(&self, path: &KeyPath) -> bool {
        self.entries.iter().any(|e| e.path == *path)
    }

    /// The TOML type of the value written at `path` ("string", "integer", "float", "boolean",
    /// "datetime", "array", "table"), if it is written.
    pub fn kind_of(&self, path: &KeyPath) -> Option<&'static str> {
        self.entries
            .iter()
            .find(|e| e.path == *path)
            .map(|e| e.kind)
    }

    /// The table whose header (or inline opening) is the last before `offset`: the table a
    /// syntax error at `offset` is most likely in.
    pub fn table_before(&self, offset: usize, text: &str) -> Option<&KeyPath> {
        let opened_by = |e: &Entry| text.as_bytes().get(e.value.start).copied();
        self.entries
            .iter()
            .filter(|e| e.kind == "table" && e.value.start <= offset)
            .filter(|e| e.key.as_ref().is_none_or(|k| k.start <= offset))
            .filter(|e| match opened_by(e) {
                Some(b'[') => true,
                Some(b'{') => offset < e.value.end,
                // A table made by a dotted key (`a.b = 1`) has no body to be in.
                _ => false,
            })
            .max_by_key(|e| (e.value.start, e.path.0.len()))
            .map(|e| &e.path)
    }

    /// Where the value at `path` starts, if it is written (for a table opened by a header, the
    /// header).
    pub fn value_offset_of(&self, path: &KeyPath) -> Option<usize> {
        self.entries
            .iter()
            .find(|e| e.path == *path)
            .map(|e| e.value.start)
    }

    /// Where `path` is written: its key's start (its value's for an array element). A path
    /// absent from the document falls back to its nearest written ancestor; `None` when not
    /// even its top-level table is written.
    pub fn offset_of(&self, path: &KeyPath) -> Option<usize> {
        let mut p = path.clone();
        loop {
            if p.is_root() {
                return None;
            }
            if let Some(e) = self.entries.iter().find(|e| e.path == p) {
                return Some(match (&e.key, &e.value) {
                    // A table opened by a header: point at the header, not at the last key
                    // segment inside it.
                    (Some(k), v) if v.start < k.start && v.end >= k.end => v.start,
                    (Some(k), _) => k.start,
                    (None, v) => v.start,
                });
            }
            p = p.parent();
        }
    }
}

fn index_table(table: &DeTable<'_>, at: &KeyPath, out: &mut Vec<Entry>) {
    for (key, value) in table.iter() {
        let path = at.child(key.get_ref());
        out.push(Entry {
            path: path.clone(),
            key: Some(key.span()),
            value: value.span(),
            kind: value.get_ref().type_str(),
        });
        index_value(value.get_ref(), &path, out);
    }
}

fn index_value(value: &DeValue<'_>, at: &KeyPath, out: &mut Vec<Entry>) {
    match value {
        DeValue::Table(t) => index_table(t, at, out),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let mut path = at.clone();
                path.0.push(Segment::Index(i));
                out.push(Entry {
                    path: path.clone(),
                    key: None,
                    value: item.span(),
                    kind: item.get_ref().type_str(),
                });
                index_value(item.get_ref(), &path, out);
            }
        }
        _ => {}
    }
}

/// Line and column (both from 1; the column counts characters) of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let mut col = before[line_start..].chars().count() + 1;
    if line == 1 && before.starts_with('\u{feff}') {
        // A byte-order mark is not a column.
        col -= 1;
    }
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn index(text: &str) -> KeyIndex {
        KeyIndex::new(DeTable::parse(text).unwrap().get_ref())
    }

    #[test]
    fn key_paths_parse_both_index_spellings_and_print_one() {
        let a = KeyPath::parse("procedure[1].params.taus_s");
        let b = KeyPath::parse("procedure.1.params.taus_s");
        assert_eq!(a, b);
        assert_eq!(a.to_string(), "procedure[1].params.taus_s");
        assert_eq!(
            KeyPath::parse("site.\"odd key\".x").to_string(),
            "site.\"odd key\".x"
        );
        assert!(KeyPath::parse("").is_root());
    }

    #[test]
    fn offsets_point_at_keys_headers_and_fall_back_to_the_table() {
        let text = "# c\n[run]\nstep_s = 0.1\n\n[[procedure]]\nname = \"a\"\n[[procedure]]\nname = \"b\"\nparams = { x = [1, 2] }\n";
        let ix = index(text);
        let at = |p: &str| ix.offset_of(&KeyPath::parse(p)).map(|o| line_col(text, o));
        assert_eq!(at("run.step_s"), Some((3, 1)));
        assert_eq!(at("run"), Some((2, 1)));
        assert_eq!(at("run.seed"), Some((2, 1)), "absent key: its table");
        assert_eq!(at("procedure[1].name"), Some((8, 1)));
        assert_eq!(at("procedure[1]"), Some((7, 1)));
        assert_eq!(at("procedure[1].params.x[1]"), Some((9, 20)));
        assert_eq!(at("site.latitude_deg"), None);
        assert!(ix.contains(&KeyPath::parse("procedure[1].params.x")));
        assert!(!ix.contains(&KeyPath::parse("procedure[0].params")));
        assert_eq!(
            ix.kind_of(&KeyPath::parse("procedure[1].params")),
            Some("table")
        );
        assert_eq!(ix.kind_of(&KeyPath::parse("run.step_s")), Some("float"));
        let table = |off: usize| ix.table_before(off, text).map(|p| p.to_string());
        assert_eq!(table(0), None);
        assert_eq!(table(text.find("step_s").unwrap()).as_deref(), Some("run"));
        assert_eq!(table(text.len()).as_deref(), Some("procedure[1]"));
        assert_eq!(
            table(text.find("x =").unwrap()).as_deref(),
            Some("procedure[1].params")
        );
        let v = ix
            .value_offset_of(&KeyPath::parse("procedure[0].name"))
            .unwrap();
        assert_eq!(line_col(text, v), (6, 8));
    }

    #[test]
    fn error_spans_map_to_the_innermost_key() {
        let text = "[run]\nstep_s = \"x\"\n[site.channels.accel_x]\npsd = 3\n";
        let ix = index(text);
        let value = text.find("\"x\"").unwrap();
        assert_eq!(
            ix.path_at(&(value..value + 3)).unwrap().to_string(),
            "run.step_s"
        );
        let psd = text.find("psd").unwrap();
        assert_eq!(
            ix.path_at(&(psd..psd + 3)).unwrap().to_string(),
            "site.channels.accel_x.psd"
        );
        assert!(
            ix.path_at(&(0..0)).is_none(),
            "an empty span is the document's"
        );
    }

    #[test]
    fn columns_count_characters() {
        assert_eq!(line_col("ab\nδδx", 3 + 4), (2, 3));
        assert_eq!(line_col("", 10), (1, 1));
        assert_eq!(line_col("\u{feff}[run]", 3), (1, 1));
    }
}
