//! The schema's references outside the file: PSD table files (`site.channels.*.table`),
//! resolved relative to the scenario file's directory and checked, and built-in PSD names
//! (`site.channels.*.psd`), checked against `padsim_spectra::builtin_names` with a "did you
//! mean".

use std::path::{Path, PathBuf};

use padsim_spectra::{SignalUnit, table::TablePsd};

use crate::file::read_text_limited;
use crate::message::suggest;

/// The largest PSD table file read (16 MiB: about a million rows).
pub const MAX_TABLE_BYTES: u64 = 16 << 20;

/// A reference that failed: the key path (`site.channels.tilt_x.table`) and what is wrong.
#[derive(Debug)]
pub(crate) struct Bad {
    pub key: String,
    pub message: String,
}

/// Checks the channel overrides of a serialised spec and rewrites every `table` to its
/// resolved path (`base_dir` joined with the written path, made absolute). Returns whether
/// anything was rewritten.
pub(crate) fn resolve_channels(doc: &mut toml::Table, base_dir: &Path) -> Result<bool, Bad> {
    let Some(channels) = doc
        .get_mut("site")
        .and_then(|s| s.as_table_mut())
        .and_then(|s| s.get_mut("channels"))
        .and_then(|c| c.as_table_mut())
    else {
        return Ok(false);
    };
    let mut changed = false;
    for (channel, entry) in channels.iter_mut() {
        let Some(entry) = entry.as_table_mut() else {
            continue;
        };
        let key = |k: &str| format!("site.channels.{channel}.{k}");
        if let Some(name) = entry.get("psd").and_then(|v| v.as_str()) {
            check_builtin(name).map_err(|message| Bad {
                key: key("psd"),
                message,
            })?;
        }
        if let Some(table) = entry.get_mut("table")
            && let Some(written) = table.as_str()
        {
            let resolved = resolve_table(written, base_dir).map_err(|message| Bad {
                key: key("table"),
                message,
            })?;
            let resolved = resolved.to_string_lossy().into_owned();
            if resolved != written {
                *table = toml::Value::String(resolved);
                changed = true;
            }
        }
    }
    Ok(changed)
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
fn resolve_table(written: &str, base_dir: &Path) -> Result<PathBuf, String> {
    if written.trim().is_empty() {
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
