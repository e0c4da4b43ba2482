//! SIGINT and SIGTERM: stop promptly, leave every previous output file untouched, say what was
//! not written, exit non-zero.
//!
//! [`install`] (called once by [`crate::main`]) sets a flag when either signal arrives.
//! Loops that padsim's commands own check it ([`check`], every block of samples) and return
//! [`Interrupted`], which [`crate::main`] reports. Work that cannot look at the flag (a
//! simulation inside `testbench`, a rayon pool of runs) is stopped by a watcher thread after
//! [`GRACE`]: it removes the temporary files of the outputs in progress and exits. A second
//! signal exits at once. Either way the message is one line,
//! `error: interrupted by SIGINT: not written: out.csv (a previous file there is untouched)`,
//! and the exit code is 128 + the signal's number (130 for SIGINT, 143 for SIGTERM).
//!
//! What is "not written" is what the command announced before its work started
//! ([`announce`]: [`crate::output::check_file_writable`], [`crate::output::prepare_dir`],
//! [`crate::output::AtomicFile`] do it) and has not completed ([`completed`]). Every output is
//! written to a temporary file `.NAME.tmp-PID` beside it and renamed when complete, so an
//! interrupted command leaves no partial file under the target's name; the watcher also
//! removes those temporary files, in the announced folders too.
//!
//! SIGPIPE (stdout closed by a reader such as `head`) ends the process quietly, as it does a
//! C tool, instead of failing every later `println!`.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, LazyLock, Mutex};
use std::time::Duration;

/// How long the watcher lets a command stop by itself after a signal before it exits for it.
pub const GRACE: Duration = Duration::from_millis(300);

/// Set by the first SIGINT/SIGTERM; shared (an `Arc`) with work that stops by itself
/// ([`StopGuard::flag`]: a logged run, a batch's runs).
static INTERRUPTED: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(false)));
static DEFERRED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);
static PIPE_DEFAULT: AtomicBool = AtomicBool::new(true);
static PENDING: Mutex<Vec<Pending>> = Mutex::new(Vec::new());
/// Held by whoever reports the interruption and exits: one message, one exit.
static EXITING: Mutex<()> = Mutex::new(());

#[derive(Clone, Debug)]
struct Pending {
    path: PathBuf,
    folder: bool,
}

/// A command stopped by a signal (its loops saw the flag): [`crate::main`] prints
/// [`Interrupted::message`] and exits with [`Interrupted::exit_code`].
#[derive(Debug)]
pub struct Interrupted {
    /// The signal's number.
    pub signal: i32,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interrupted by {}", signal_name(self.signal))
    }
}

impl std::error::Error for Interrupted {}

impl Interrupted {
    /// 128 + the signal's number, as a shell reports a process killed by it.
    pub fn exit_code(&self) -> u8 {
        (128 + self.signal).clamp(1, 255) as u8
    }

    /// The one-line message: the signal and what was not written.
    pub fn message(&self) -> String {
        format!("{self}: {}", not_written())
    }
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// Installs the handlers: SIGINT and SIGTERM set the flag and start the watcher's grace
/// period; SIGPIPE ends the process as its default action does.
///
/// # Errors
/// The handlers cannot be registered.
pub fn install() -> std::io::Result<()> {
    signal_hook::flag::register_conditional_default(signal_hook::consts::SIGPIPE, &PIPE_DEFAULT)?;
    let mut signals = signal_hook::iterator::Signals::new([
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
    ])?;
    std::thread::Builder::new()
        .name("padsim-signals".into())
        .spawn(move || {
            for sig in signals.forever() {
                if INTERRUPTED.load(Ordering::SeqCst) {
                    exit_now(SIGNAL.load(Ordering::SeqCst));
                }
                // The signal first, then the flag: whoever sees the flag can name the signal.
                SIGNAL.store(sig, Ordering::SeqCst);
                INTERRUPTED.store(true, Ordering::SeqCst);
                if !DEFERRED.load(Ordering::SeqCst) {
                    std::thread::spawn(move || {
                        std::thread::sleep(GRACE);
                        exit_now(sig);
                    });
                }
            }
        })?;
    Ok(())
}

/// While `on`, a first signal does not end the process after the grace period: the work in
/// progress stops by itself (a logged run finishes its log cleanly) and its command then calls
/// [`exit_if_requested`]. A second signal still exits at once. Used through [`StopGuard`].
fn defer(on: bool) {
    DEFERRED.store(on, Ordering::SeqCst);
}

/// Work that stops by itself on SIGINT/SIGTERM: while the guard lives the first signal only
/// sets [`StopGuard::flag`] (the grace period's exit is deferred, a second signal still exits
/// at once); the command then calls [`exit_if_requested`] once the work has stopped. Dropping
/// the guard restores the grace period for later signals. The one signal mechanism: the
/// handlers of [`install`] set the flag, nothing else registers any.
#[derive(Debug)]
pub struct StopGuard {
    _private: (),
}

impl StopGuard {
    /// Defer the grace period's exit while the guard lives.
    pub fn begin() -> StopGuard {
        defer(true);
        StopGuard { _private: () }
    }

    /// The flag the work looks at: set by the first SIGINT/SIGTERM.
    pub fn flag(&self) -> Arc<AtomicBool> {
        INTERRUPTED.clone()
    }

    /// Why the flag is set: `interrupted by SIGINT`, `terminated by SIGTERM`.
    pub fn reason(&self) -> String {
        match SIGNAL.load(Ordering::SeqCst) {
            signal_hook::consts::SIGINT => "interrupted by SIGINT".into(),
            signal_hook::consts::SIGTERM => "terminated by SIGTERM".into(),
            0 => "stopped".into(),
            n => format!("stopped by signal {n}"),
        }
    }
}

impl Drop for StopGuard {
    fn drop(&mut self) {
        defer(false);
    }
}

/// After deferred work: if a signal arrived, report it (what was not written) and exit with
/// 128 + the signal, as the grace period would have.
pub fn exit_if_requested() {
    if requested() {
        exit_now(SIGNAL.load(Ordering::SeqCst));
    }
}

/// Whether a signal has arrived.
pub fn requested() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// `Err(Interrupted)` once a signal has arrived: call it in every loop that takes long.
///
/// # Errors
/// [`Interrupted`] after SIGINT or SIGTERM.
pub fn check() -> Result<(), Interrupted> {
    if requested() {
        Err(Interrupted {
            signal: SIGNAL.load(Ordering::SeqCst),
        })
    } else {
        Ok(())
    }
}

/// Announces an output the command will write (a file, or a folder it writes into when
/// `folder`), before the work starts: if interrupted, it is listed as not written.
pub fn announce(path: &Path, folder: bool) {
    if let Ok(mut p) = PENDING.lock()
        && !p.iter().any(|x| x.path == path)
    {
        p.push(Pending {
            path: path.to_path_buf(),
            folder,
        });
    }
}

/// The output `path` is complete (renamed into place): no longer "not written".
pub fn completed(path: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.retain(|x| x.folder || x.path != path);
    }
}

/// The temporary file beside `path` that [`crate::output::AtomicFile`] (and `padsim-plot`)
/// writes before renaming it over `path`.
pub fn temp_path(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    dir.join(format!(".{name}.tmp-{}", std::process::id()))
}

/// "not written: a.csv (…)" for the announced outputs not completed.
fn not_written() -> String {
    let pending = PENDING.lock().map(|p| p.clone()).unwrap_or_default();
    let files: Vec<String> = pending
        .iter()
        .filter(|p| !p.folder)
        .map(|p| p.path.display().to_string())
        .collect();
    let folders: Vec<String> = pending
        .iter()
        .filter(|p| p.folder)
        .map(|p| p.path.display().to_string())
        .collect();
    let mut parts = Vec::new();
    if !files.is_empty() {
        parts.push(format!(
            "not written: {} (a previous file there is untouched)",
            files.join(", ")
        ));
    }
    if !folders.is_empty() {
        parts.push(format!(
            "in {}: only the files complete before the signal were written (each whole; \
             the rest not)",
            folders.join(", ")
        ));
    }
    if parts.is_empty() {
        "no file was being written (what was printed is incomplete)".into()
    } else {
        parts.join("; ")
    }
}

/// Removes this process's temporary files of the announced outputs (beside each file, and in
/// each announced folder and its immediate subfolders).
fn remove_temporaries() {
    let pending = PENDING.lock().map(|p| p.clone()).unwrap_or_default();
    let suffix = format!(".tmp-{}", std::process::id());
    let sweep = |dir: &Path| {
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') && name.ends_with(&suffix) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    };
    for p in &pending {
        if p.folder {
            sweep(&p.path);
            if let Ok(entries) = std::fs::read_dir(&p.path) {
                for e in entries.flatten() {
                    if e.file_type().is_ok_and(|t| t.is_dir()) {
                        sweep(&e.path());
                    }
                }
            }
        } else {
            let _ = std::fs::remove_file(temp_path(&p.path));
        }
    }
}

/// Reports the interruption (once, whoever comes first), removes the temporary files and
/// exits with 128 + `sig`.
pub fn exit_now(sig: i32) -> ! {
    let _guard = EXITING.lock();
    remove_temporaries();
    let i = Interrupted { signal: sig };
    eprintln!("error: {}", i.message());
    std::process::exit(i.exit_code() as i32)
}
