//! [`ScenarioError`]: every way a scenario file can be refused, each on one line naming the
//! file (and, inside the file, the line, column and key path).

use std::fmt;

use thiserror::Error;

/// Where in a scenario file an error is, and what it is: displayed as
/// `FILE:LINE:COL: KEY.PATH: message` (without `KEY.PATH: ` when no key is concerned, e.g. a
/// TOML syntax error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located {
    /// The scenario file, as given.
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column (characters), from 1.
    pub col: usize,
    /// The dotted key path concerned, e.g. `run.step_s` or `procedure[1].params.taus_s`.
    pub key: Option<String>,
    /// What was expected and what was found, on one line.
    pub message: String,
}

impl fmt::Display for Located {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: ", self.file, self.line, self.col)?;
        if let Some(k) = &self.key {
            write!(f, "{k}: ")?;
        }
        f.write_str(&self.message)
    }
}

/// Errors of loading, parsing, checking or dumping a scenario. Each displays on one line and
/// starts with the scenario file's name.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file does not exist.
    #[error("{path}: no such file")]
    NotFound {
        /// The file, as given.
        path: String,
    },
    /// A directory, FIFO, device or socket was given as the scenario.
    #[error("{path}: not a regular file (it is {kind}); give a scenario .toml file")]
    NotAFile {
        /// The file, as given.
        path: String,
        /// What it is instead ("a directory", "a FIFO", ...).
        kind: &'static str,
    },
    /// Larger than [`crate::MAX_SCENARIO_BYTES`]; refused without reading it.
    #[error("{path}: {size} bytes is more than a scenario file may hold ({limit} bytes)")]
    TooLarge {
        /// The file, as given.
        path: String,
        /// Its size, or at least how much was read before giving up.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// NUL bytes or invalid UTF-8: not a text file.
    #[error("{path}: binary data, not a TOML scenario ({reason})")]
    Binary {
        /// The file, as given.
        path: String,
        /// Which byte gave it away, and where.
        reason: String,
    },
    /// The file exists but reading it failed.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// The file, as given.
        path: String,
        /// The system's message.
        message: String,
    },
    /// No table and no key: an empty, blank or comment-only file is refused rather than
    /// silently taken as the default job.
    #[error("{path}: empty scenario: write at least one table, e.g. [run]")]
    Empty {
        /// The file, as given.
        path: String,
    },
    /// A syntax, type, value or check error at a place in the file.
    #[error("{0}")]
    At(Located),
    /// The spec cannot be written as TOML (a value serde's TOML writer does not take, such as a
    /// table path that is not valid UTF-8).
    #[error("cannot write the scenario as TOML: {0}")]
    Dump(String),
}

impl ScenarioError {
    /// The place in the file, for errors that have one.
    pub fn located(&self) -> Option<&Located> {
        match self {
            ScenarioError::At(l) => Some(l),
            _ => None,
        }
    }
}
