//! A spec's references outside its file ([`Reference`]): PSD table files
//! (`site.channels.*.table`), resolved relative to the scenario file's directory and checked
//! (a regular, readable file of at most [`MAX_TABLE_BYTES`] that parses as a PSD table), and
//! built-in PSD names (`site.channels.*.psd`), checked against
//! `padsim_spectra::builtin_names` with a "did you mean".

use std::path::{Path, PathBuf};

use padsim_spectra::{SignalUnit, table::TablePsd};

use crate::file::read_text_limited;
use crate::message::suggest;

/// The largest PSD table file read (16 MiB: about a million rows).
pub const MAX_TABLE_BYTES: u64 = 16 << 20;

/// A reference of a spec to something outside its file, found by
/// [`ScenarioSpec::visit_references`](crate::ScenarioSpec::visit_references).
#[derive(Debug)]
pub enum Reference<'a> {
    /// A PSD table file: checked, then rewritten to its resolved, absolute path.
    TableFile(&'a mut PathBuf),
    /// A built-in PSD name (`padsim_spectra::builtin_names`).
    BuiltinPsd(&'a str),
}

/// A reference that failed: the key path (`site.channels.tilt_x.table`) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReferenceError {
    /// Dotted key path of the reference.
    pub key: String,
    /// What is wrong with what it refers to.
    pub message: String,
}

/// Checks one reference; a table file is resolved against `base_dir` in place.
pub(crate) fn resolve(r: Reference<'_>, base_dir: &Path) -> Result<(), String> {
    match r {
        Reference::BuiltinPsd(name) => check_builtin(name),
        Reference::TableFile(path) => {
            *path = resolve_table(path, base_dir)?;
            Ok(())
        }
    }
}

fn check_builtin(name: &str) -> Result<(), String> {
    let names = padsim_spectra::builtin_names();
    if names.contains(&name) {
        return Ok(());
    }
    let list = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let mut m = format!("unknown PSD `{name}`, expected one of {list} (see `padsim list-psds`)");
    if let Some(s) = suggest(name, names.iter().copied()) {
        m.push_str(&format!("; did you mean `{s}`?"));
    }
    Err(m)
}

/// The table file `written` (relative paths are relative to `base_dir`), absolute, after
/// checking it is a readable PSD table.
fn resolve_table(written: &Path, base_dir: &Path) -> Result<PathBuf, String> {
    if written.as_os_str().is_empty() {
        return Err("expected the path of a PSD table file, found an empty string".to_string());
    }
    let joined = base_dir.join(written);
    let shown = joined.display();
    let text = read_text_limited(&joined, MAX_TABLE_BYTES).map_err(|e| match e {
        crate::ScenarioError::NotFound { .. } => format!(
            "PSD table file {shown} not found (a relative path is relative to the scenario \
             file's directory)"
        ),
        other => format!("PSD table {other}"),
    })?;
    TablePsd::from_csv_str(&text, &shown.to_string(), SignalUnit::g())
        .map_err(|e| e.to_string())?;
    std::fs::canonicalize(&joined).map_err(|e| format!("PSD table file {shown}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_names_are_checked_with_a_suggestion() {
        assert!(check_builtin("weinstock-accel").is_ok());
        let e = check_builtin("weinstok-accel").unwrap_err();
        assert!(
            e.starts_with("unknown PSD `weinstok-accel`, expected one of `"),
            "{e}"
        );
        assert!(e.ends_with("did you mean `weinstock-accel`?"), "{e}");
    }
}
