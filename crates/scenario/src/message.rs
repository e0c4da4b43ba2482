//! Serde's error messages in the scenario's words: "expected …, found …", TOML type names
//! instead of Rust ones, and a "did you mean" for a misspelt key or name.

/// The closest of `candidates` to `word`, if it is close enough to be a likely misspelling
/// (Jaro–Winkler similarity ≥ 0.8, or an edit distance of at most a third of the word).
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(f64, &str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let jw = strsim::jaro_winkler(word, c);
        let edits = strsim::damerau_levenshtein(word, c);
        let close = jw >= 0.8 || edits <= (word.chars().count() / 3).max(1);
        if close && best.is_none_or(|(b, _)| jw > b) {
            best = Some((jw, c));
        }
    }
    best.map(|(_, c)| c)
}

/// The names between backticks in serde's "expected" lists: "`a`, `b` or `c`" → a, b, c.
fn backticked(list: &str) -> Vec<&str> {
    list.split('`').skip(1).step_by(2).collect()
}

/// Serde's type words in TOML's terms.
fn toml_words(s: &str) -> String {
    let mut out = s.to_string();
    for (from, to) in [
        ("floating point", "float"),
        ("a sequence", "an array"),
        ("sequence", "array"),
        ("a map", "a table"),
        ("map", "table"),
        ("f64", "a number"),
        ("f32", "a number"),
        ("u64", "a non-negative integer"),
        ("u32", "a non-negative integer"),
        ("usize", "a non-negative integer"),
        ("i64", "an integer"),
        ("a boolean", "true or false"),
    ] {
        out = replace_word(&out, from, to);
    }
    // "struct RunSettings" / "tuple struct X": a table.
    for prefix in ["tuple struct ", "struct ", "enum "] {
        while let Some(i) = find_word(&out, prefix.trim_end()) {
            if !out[i..].starts_with(prefix) {
                break;
            }
            let rest = &out[i + prefix.len()..];
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(rest.len());
            out = format!("{}a table{}", &out[..i], &rest[end..]);
        }
    }
    out
}

fn find_word(s: &str, word: &str) -> Option<usize> {
    let bytes = s.as_bytes();
    let mut from = 0;
    while let Some(i) = s[from..].find(word).map(|i| i + from) {
        let before_ok = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        let j = i + word.len();
        let after_ok = j >= s.len() || !(bytes[j].is_ascii_alphanumeric() || bytes[j] == b'_');
        if before_ok && after_ok {
            return Some(i);
        }
        from = i + word.len();
    }
    None
}

/// Replaces whole-word occurrences outside backticks and quotes.
fn replace_word(s: &str, from: &str, to: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut quoted = false;
    let mut chunk_start = 0;
    let flush = |chunk: &str, quoted: bool, out: &mut String| {
        if quoted {
            out.push_str(chunk);
        } else {
            let mut rest = chunk;
            while let Some(i) = find_word(rest, from) {
                out.push_str(&rest[..i]);
                out.push_str(to);
                rest = &rest[i + from.len()..];
            }
            out.push_str(rest);
        }
    };
    for (i, c) in s.char_indices() {
        if c == '`' || c == '"' {
            flush(&s[chunk_start..i], quoted, &mut out);
            out.push(c);
            chunk_start = i + 1;
            quoted = !quoted;
        }
    }
    flush(&s[chunk_start..], quoted, &mut out);
    out
}

/// What a deserialisation message is about, beyond its text: the error's span is not always
/// the key concerned (an error raised while reading a whole table carries the table's span).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Concern {
    /// An unknown key, named.
    UnknownKey(String),
    /// An unknown name (a variant: the value of a named table's `name`, or of an enum key).
    UnknownName,
    /// A named table's `params` with no `name` before it (in TOML, keys are read in sorted
    /// order, so the `name` is missing).
    NameBeforeParams,
    /// An enum key given another type than a string ("wanted string or table").
    NotAName,
    /// Anything else.
    Other,
}

/// A deserialisation message rewritten for the scenario's reader, and what it concerns.
pub fn rewrite_with_concern(message: &str) -> (String, Concern) {
    let text = rewrite(message);
    let m = message.trim();
    let concern = if let Some(rest) = m.strip_prefix("unknown field `") {
        Concern::UnknownKey(rest.split('`').next().unwrap_or(rest).to_string())
    } else if m.starts_with("unknown variant `") {
        Concern::UnknownName
    } else if m == "`name` must come before `params`" {
        Concern::NameBeforeParams
    } else if m.starts_with("wanted string or table") || m.starts_with("wanted exactly 1 element") {
        Concern::NotAName
    } else {
        Concern::Other
    };
    (text, concern)
}

/// A deserialisation message rewritten for the scenario's reader (see the module doc).
pub fn rewrite(message: &str) -> String {
    let message = message.replace('\n', " ");
    let message = message.trim();
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let (name, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let expected = tail.trim_start_matches(',').trim();
        let options = backticked(expected);
        let mut out = if options.is_empty() {
            "unknown key, this table takes no keys".to_string()
        } else {
            format!("unknown key, {expected}")
        };
        if let Some(s) = suggest(name, options.iter().copied()) {
            out.push_str(&format!("; did you mean `{s}`?"));
        }
        return out;
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        let (name, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let expected = tail.trim_start_matches(',').trim();
        let options = backticked(expected);
        let mut out = format!("unknown name `{name}`, {expected}");
        if let Some(s) = suggest(name, options.iter().copied()) {
            out.push_str(&format!("; did you mean `{s}`?"));
        }
        return out;
    }
    if message == "floating-point number overflowed" {
        return "expected a number a 64-bit float can hold (|x| < 1.8e308), found one that overflows"
            .to_string();
    }
    if let Some(rest) = message.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        return format!("missing key `{name}`");
    }
    for prefix in ["invalid type: ", "invalid value: ", "invalid length "] {
        if let Some(rest) = message.strip_prefix(prefix)
            && let Some((found, expected)) = rest.rsplit_once(", expected ")
        {
            if expected.starts_with("unit variant ") {
                return format!("this name takes no params, found {}", toml_words(found));
            }
            return format!(
                "expected {}, found {}",
                toml_words(expected),
                toml_words(found)
            );
        }
    }
    toml_words(message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_keys_get_the_list_and_a_suggestion() {
        let m = rewrite(
            "unknown field `duraton_s`, expected one of `duration_s`, `warmup_s`, `step_s`",
        );
        assert_eq!(
            m,
            "unknown key, expected one of `duration_s`, `warmup_s`, `step_s`; did you mean `duration_s`?"
        );
        let m = rewrite("unknown field `zzz`, expected `step_s` or `seed`");
        assert_eq!(m, "unknown key, expected `step_s` or `seed`");
        assert_eq!(
            rewrite("unknown field `a`, there are no fields"),
            "unknown key, this table takes no keys"
        );
    }

    #[test]
    fn unknown_names_get_a_suggestion() {
        let m =
            rewrite("unknown variant `mit-level-vail`, expected `mit-level-vial` or `bare-floor`");
        assert!(
            m.starts_with("unknown name `mit-level-vail`, expected"),
            "{m}"
        );
        assert!(m.ends_with("did you mean `mit-level-vial`?"), "{m}");
    }

    #[test]
    fn types_read_as_expected_then_found_in_toml_words() {
        assert_eq!(
            rewrite("invalid type: string \"x\", expected f64"),
            "expected a number, found string \"x\""
        );
        assert_eq!(
            rewrite("invalid type: integer `3`, expected struct RunSettings"),
            "expected a table, found integer `3`"
        );
        assert_eq!(
            rewrite("invalid type: floating point `1.5`, expected a sequence"),
            "expected an array, found float `1.5`"
        );
        assert_eq!(
            rewrite("invalid value: integer `-1`, expected u64"),
            "expected a non-negative integer, found integer `-1`"
        );
        assert_eq!(rewrite("missing field `name`"), "missing key `name`");
        assert_eq!(
            rewrite("invalid type: map, expected unit variant Procedure::PlatformError"),
            "this name takes no params, found table"
        );
        // Quoted text is left alone.
        assert_eq!(
            rewrite("invalid type: string \"map f64\", expected a map"),
            "expected a table, found string \"map f64\""
        );
    }

    #[test]
    fn concerns_are_recognised() {
        assert_eq!(
            rewrite_with_concern("unknown field `x`, expected `name` or `params`").1,
            Concern::UnknownKey("x".into())
        );
        assert_eq!(
            rewrite_with_concern("unknown variant `a`, expected `b`").1,
            Concern::UnknownName
        );
        assert_eq!(
            rewrite_with_concern("`name` must come before `params`").1,
            Concern::NameBeforeParams
        );
        assert_eq!(
            rewrite_with_concern("wanted string or table").1,
            Concern::NotAName
        );
        assert_eq!(
            rewrite_with_concern("missing field `name`").1,
            Concern::Other
        );
    }

    #[test]
    fn suggestions_need_a_close_match() {
        assert_eq!(suggest("seeed", ["seed", "step_s"]), Some("seed"));
        assert_eq!(suggest("qqqq", ["seed", "step_s"]), None);
        assert_eq!(suggest("seed", ["seed"]), None);
    }
}
