//! Reading a scenario file safely: the checks that come before any parsing.
//!
//! The file's metadata is read first, so a directory, a FIFO or a device (`/dev/zero`) is
//! refused without being opened, and a file over [`MAX_SCENARIO_BYTES`] without being read.
//! The read itself stops one byte past the limit, so a file that grows meanwhile cannot make
//! it read endlessly. The text must be UTF-8 without NUL bytes.

use std::io::Read;
use std::path::Path;

use crate::ScenarioError;

/// The largest scenario file accepted (1 MiB). A scenario is a page of settings; anything
/// near this size is a wrong file, not a scenario.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let ft = meta.file_type();
    if ft.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Reads a whole text file of at most `limit` bytes, refusing what is not one (see the module
/// doc); errors name the file as given.
pub(crate) fn read_text_limited(path: &Path, limit: u64) -> Result<String, ScenarioError> {
    let name = path.display().to_string();
    let io = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound => ScenarioError::NotFound { path: name.clone() },
        _ => ScenarioError::Io {
            path: name.clone(),
            message: e.to_string(),
        },
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ScenarioError::NotAFile {
            path: name,
            kind: kind_of(&meta),
        });
    }
    if meta.len() > limit {
        return Err(ScenarioError::TooLarge {
            path: name,
            size: meta.len(),
            limit,
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(ScenarioError::TooLarge {
            path: name,
            size: bytes.len() as u64,
            limit,
        });
    }
    text_of(bytes, &name)
}

/// The bytes as text, or [`ScenarioError::Binary`] naming the first NUL or invalid byte.
pub(crate) fn text_of(bytes: Vec<u8>, name: &str) -> Result<String, ScenarioError> {
    let at = |bytes: &[u8], offset: usize| {
        let line = bytes[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
        format!("byte {offset}, line {line}")
    };
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        return Err(ScenarioError::Binary {
            path: name.to_string(),
            reason: format!("a NUL byte at {}", at(&bytes, i)),
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        let i = e.utf8_error().valid_up_to();
        ScenarioError::Binary {
            path: name.to_string(),
            reason: format!("not UTF-8 at {}", at(e.as_bytes(), i)),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("padsim-scenario-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn refuses_what_is_not_a_small_text_file() {
        let dir = tmp("a-dir");
        std::fs::create_dir_all(&dir).unwrap();
        assert!(matches!(
            read_text_limited(&dir, 100),
            Err(ScenarioError::NotAFile {
                kind: "a directory",
                ..
            })
        ));
        assert!(matches!(
            read_text_limited(&tmp("absent.toml"), 100),
            Err(ScenarioError::NotFound { .. })
        ));
        let big = tmp("big.toml");
        std::fs::write(&big, "#".repeat(101)).unwrap();
        assert!(matches!(
            read_text_limited(&big, 100),
            Err(ScenarioError::TooLarge {
                size: 101,
                limit: 100,
                ..
            })
        ));
        let nul = tmp("nul.toml");
        std::fs::write(&nul, b"[run]\n\0").unwrap();
        let e = read_text_limited(&nul, 100).unwrap_err().to_string();
        assert!(
            e.ends_with("binary data, not a TOML scenario (a NUL byte at byte 6, line 2)"),
            "{e}"
        );
        let latin1 = tmp("latin1.toml");
        std::fs::write(&latin1, b"# caf\xe9\n").unwrap();
        let e = read_text_limited(&latin1, 100).unwrap_err().to_string();
        assert!(e.contains("not UTF-8 at byte 5, line 1"), "{e}");
        let ok = tmp("ok.toml");
        std::fs::write(&ok, "[run]\n").unwrap();
        assert_eq!(read_text_limited(&ok, 100).unwrap(), "[run]\n");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_refused_without_reading() {
        let dev = Path::new("/dev/zero");
        if dev.exists() {
            assert!(matches!(
                read_text_limited(dev, 100),
                Err(ScenarioError::NotAFile {
                    kind: "a character device",
                    ..
                })
            ));
        }
    }
}
