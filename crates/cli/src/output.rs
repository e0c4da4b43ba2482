//! Output files: every file a command writes goes to a temporary file in the same folder and is
//! renamed over the target when complete ([`AtomicFile`], [`write_atomic`]), so a reader never
//! sees half a file and an interrupted command leaves the previous file untouched. Outputs are
//! checked writable before any long work ([`check_file_writable`], [`prepare_dir`]) and
//! announced to [`crate::interrupt`], which lists the ones not written when a signal stops the
//! command. [`free_space`] is what [`crate::limits`] compares a command's estimated output with.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use crate::interrupt;

/// The folder a file `path` goes into (`.` for a bare name).
pub fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Create `dir` (and its parents) if needed and check a file can be written in it, before any
/// long work starts.
pub fn prepare_dir(dir: &Path) -> Result<PathBuf> {
    if dir.exists() && !dir.is_dir() {
        bail!(
            "{}: not a folder (-o names the output folder)",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create folder {}", dir.display()))?;
    probe_dir(dir)?;
    interrupt::announce(dir, true);
    Ok(dir.to_path_buf())
}

fn probe_dir(dir: &Path) -> Result<()> {
    let probe = dir.join(format!(".padsim-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("cannot write in folder {}", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// A file being written: a temporary file `.NAME.tmp-PID` beside `path`, renamed over `path`
/// by [`AtomicFile::commit`]; dropped without a commit, the temporary file is removed and
/// `path` is left as it was.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Start writing `path` (its folder must exist).
    ///
    /// # Errors
    /// The temporary file cannot be created.
    pub fn create(path: &Path) -> Result<Self> {
        if path.is_dir() {
            bail!("{}: is a folder, expected a file name", path.display());
        }
        interrupt::announce(path, false);
        let tmp = interrupt::temp_path(path);
        let file = File::create(&tmp).with_context(|| {
            format!(
                "cannot write {} (in folder {})",
                path.display(),
                parent_dir(path).display()
            )
        })?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            out: Some(BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// The target's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Append `bytes`.
    ///
    /// # Errors
    /// Writing failed (a full disk, say); the temporary file is removed when `self` drops.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<()> {
        let out = self.out.as_mut().expect("an uncommitted file has a writer");
        out.write_all(bytes)
            .with_context(|| format!("cannot write {} (disk full?)", self.path.display()))
    }

    /// Flush, sync and rename the temporary file over the target.
    ///
    /// # Errors
    /// Flushing, syncing or renaming failed; the target is then untouched.
    pub fn commit(mut self) -> Result<()> {
        let out = self.out.take().expect("an uncommitted file has a writer");
        let what = || format!("cannot write {} (disk full?)", self.path.display());
        let file = out
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(what)?;
        file.sync_all().with_context(what)?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
            .with_context(|| format!("cannot write {}", self.path.display()))?;
        interrupt::completed(&self.path);
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Write `bytes` to `path` atomically: a temporary file beside it, flushed and synced, then
/// renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
}

/// Check, before any long work, that `path` can be written: its folder exists and takes a file.
pub fn check_file_writable(path: &Path) -> Result<()> {
    if path.as_os_str().is_empty() {
        bail!("an empty output file name");
    }
    if path.is_dir() {
        bail!("{}: is a folder, expected a file name", path.display());
    }
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        bail!(
            "{}: is not a regular file (a device or a pipe); padsim writes files atomically, \
             by renaming a finished temporary file over the target",
            path.display()
        );
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        bail!(
            "cannot write {}: folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    probe_dir(dir)?;
    interrupt::announce(path, false);
    Ok(())
}

/// Bytes free for this user on the file system holding `path` (a file or folder that need not
/// exist yet: its nearest existing ancestor is asked), if the system says.
pub fn free_space(path: &Path) -> Option<u64> {
    let mut p = if path.is_dir() {
        path.to_path_buf()
    } else {
        parent_dir(path).to_path_buf()
    };
    loop {
        if p.exists() {
            return fs4::available_space(&p).ok();
        }
        p = parent_dir(&p).to_path_buf();
        if p == Path::new(".") && !p.exists() {
            return None;
        }
    }
}

/// Print `text` on stdout; a reader that has gone (`padsim dump --expand F | head`) is not an
/// error.
///
/// # Errors
/// Writing stdout failed otherwise.
pub fn print_stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::Error::new(e).context("cannot write to stdout"))
        }
        _ => Ok(()),
    }
}

/// `x` with at most `sig` significant digits (trailing zeros dropped): fixed point between
/// 1e-3 and 1e5, scientific notation outside (`1.234e-12`), so huge and tiny values stay
/// readable; never `inf` or `NaN` for a
/// finite `x` (non-finite values print as `inf`/`NaN`, which no caller should hand it).
pub fn fmt_sig(x: f64, sig: usize) -> String {
    let sig = sig.max(1);
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let e = x.abs().log10().floor() as i32;
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (-3..5).contains(&e) {
        trim(format!("{:.*}", (sig as i32 - 1 - e).max(0) as usize, x))
    } else {
        let s = format!("{:.*e}", sig - 1, x);
        match s.split_once('e') {
            Some((m, exp)) => format!("{}e{exp}", trim(m.to_string())),
            None => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(333.333_333_333_37, 6), "333.333");
        assert_eq!(fmt_sig(100.0, 6), "100");
        assert_eq!(fmt_sig(1e-300, 4), "1e-300");
        assert_eq!(fmt_sig(-2.5e17, 3), "-2.5e17");
        assert_eq!(fmt_sig(0.0, 3), "0");
        assert_eq!(fmt_sig(0.01234, 3), "0.0123");
    }

    #[test]
    fn an_uncommitted_file_leaves_the_target_alone() {
        let dir = std::env::temp_dir().join(format!("padsim-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.csv");
        std::fs::write(&target, b"previous").unwrap();
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.write_all(b"half a").unwrap();
        }
        assert_eq!(std::fs::read(&target).unwrap(), b"previous");
        assert!(!interrupt::temp_path(&target).exists());
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"whole").unwrap();
        f.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"whole");
        assert!(free_space(&dir.join("not-yet/deeper/x.csv")).is_some());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
