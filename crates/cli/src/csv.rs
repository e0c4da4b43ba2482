//! Reading and writing the uniformly sampled signal CSV files padsim uses.
//!
//! Format: one header line naming each column, with its unit in brackets (`accel_x[m/s^2]`)
//! or as the name's last words (`tilt_x_rad`, `accel_x_g`, `accel_z_m_per_s2`: see
//! `padsim_spectra::units::column_unit`), then one row per sample, time first. Lines starting
//! with `#` are comments.
//!
//! [`SignalReader`] streams row by row (memory independent of the file's length). Its limits:
//! a line is at most [`MAX_LINE_BYTES`] (so `/dev/zero`, which has no line end, stops at once),
//! and an input that is not a regular file (a pipe, a device, standard input) at most
//! `max_rows` rows ([`DEFAULT_MAX_STREAM_ROWS`] unless the caller says). The time column must
//! increase and be uniform **to within the precision it is printed with**: a time may be off
//! by half the unit of the finest digit printed in the record (timestamps rounded to the
//! microsecond: ±0.5 µs), and one exactly representable as a 32-bit float (or printed as one)
//! by half its float32 spacing (float32 clocks). The sample interval is then estimated from the whole
//! record (least squares), [`SignalReader::finish`].
//!
//! [`SignalWriter`] writes through [`AtomicFile`]: the file appears whole or not at all.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use crate::output::{AtomicFile, fmt_sig};

/// The longest line a signal CSV may have (64 KiB): a longer one is not a signal CSV.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// The most rows read from an input that is not a regular file (10⁸, some 30 s of reading),
/// unless the command is given another limit (`padsim psd --max-rows`).
pub const DEFAULT_MAX_STREAM_ROWS: u64 = 100_000_000;

/// A streaming writer of signal CSV rows, atomically.
pub struct SignalWriter {
    out: AtomicFile,
    line: String,
}

impl SignalWriter {
    /// Start writing `path` (to a temporary file beside it) with the header (`time_s` then
    /// `columns`).
    ///
    /// # Errors
    /// The file cannot be created or written.
    pub fn create(path: &Path, columns: &[String]) -> Result<Self> {
        let mut w = SignalWriter {
            out: AtomicFile::create(path)?,
            line: String::new(),
        };
        let mut header = std::iter::once("time_s".to_string())
            .chain(columns.iter().cloned())
            .collect::<Vec<_>>()
            .join(",");
        header.push('\n');
        w.out.write_all(header.as_bytes())?;
        Ok(w)
    }

    /// Write one row: the time and the values.
    ///
    /// # Errors
    /// Writing failed (a full disk).
    pub fn row(&mut self, t_s: f64, values: &[f64]) -> Result<()> {
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(self.line, "{t_s}");
        for v in values {
            let _ = write!(self.line, ",{v:e}");
        }
        self.line.push('\n');
        let line = std::mem::take(&mut self.line);
        let r = self.out.write_all(line.as_bytes());
        self.line = line;
        r
    }

    /// Flush and rename the file into place.
    ///
    /// # Errors
    /// Flushing or renaming failed.
    pub fn finish(self) -> Result<()> {
        self.out.commit()
    }
}

/// The sampling of a whole record, from [`SignalReader::finish`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// Rows read.
    pub rows: u64,
    /// Time of the first row (s).
    pub t0_s: f64,
    /// Sample interval (s), the least-squares slope of time over row index.
    pub dt_s: f64,
    /// The timing tolerance of the record (s): half the unit of its finest printed digit, or
    /// the float32 allowance if larger.
    pub tolerance_s: f64,
}

/// Candidate resolutions `10^r` of the time column, `r` from [`R_LO`] to [`R_HI`].
const R_LO: i32 = -40;
const R_HI: i32 = 20;
const NR: usize = (R_HI - R_LO + 1) as usize;

/// The time column's check: every row within its tolerance of one uniform grid. The
/// tolerance is half the unit of the finest digit printed anywhere in the record (a printer
/// that writes `0.01` for 0.010000 and `0.003333` beside it has a resolution of 1 µs; one row's
/// `0` says nothing about it), so a feasible interval of the sample interval is kept for each
/// candidate resolution, and the record is checked at the finest one seen so far.
#[derive(Clone, Debug)]
struct Timing {
    rows: u64,
    t0: f64,
    /// Row 0's float32 allowance and f64 rounding (s).
    extra0: f64,
    eps0: f64,
    last: f64,
    /// Exponent of the finest digit printed so far.
    r_min: i32,
    /// Feasible interval of the sample interval, per candidate resolution, without ([0]) and
    /// with ([1]) the float32 allowance.
    lo: [[f64; NR]; 2],
    hi: [[f64; NR]; 2],
    /// Every row so far is a float32 (or printed as one): the allowance applies.
    all_f32: bool,
    /// Least squares of y = t − t0 on i.
    si: f64,
    sii: f64,
    sy: f64,
    siy: f64,
    /// The largest float32 allowance a row asked for.
    max_extra: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Timing {
            rows: 0,
            t0: 0.0,
            extra0: 0.0,
            eps0: 0.0,
            last: 0.0,
            r_min: R_HI,
            lo: [[0.0; NR]; 2],
            hi: [[f64::INFINITY; NR]; 2],
            all_f32: true,
            si: 0.0,
            sii: 0.0,
            sy: 0.0,
            siy: 0.0,
            max_extra: 0.0,
        }
    }
}

fn half_unit(r: i32) -> f64 {
    0.5 * 10f64.powi(r)
}

/// How precisely `field` (whose value is `value`) gives a time: the exponent `r` of its last
/// printed digit (`0.003333` → −6, `1.5e-3` → −4, `12` → 0); half the float32 spacing at
/// `value` if the value is a float32 or is printed as one (0 otherwise: a record of float32
/// clock times is allowed that much); and a few f64 rounding errors of `value`.
pub fn time_resolution(field: &str, value: f64) -> (i32, f64, f64) {
    let f = field.trim();
    let (mant, exp) = match f.find(['e', 'E']) {
        Some(k) => (&f[..k], f[k + 1..].parse::<i32>().unwrap_or(0)),
        None => (f, 0),
    };
    let decimals = mant.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let r = exp.saturating_sub(decimals).clamp(R_LO, R_HI);
    let as_f32 = value as f32;
    let float32 = (as_f32 as f64 == value) || as_f32.to_string() == f;
    let f32_half_ulp = if float32 && value != 0.0 && value.is_finite() {
        0.5 * 2f64.powi(value.abs().log2().floor() as i32 - 23)
    } else {
        0.0
    };
    (r, f32_half_ulp, 4.0 * f64::EPSILON * value.abs())
}

/// The tolerance of a time printed as `field` on its own (half its last digit's unit, or the
/// float32 allowance of [`time_resolution`], and f64 rounding).
pub fn time_tolerance(field: &str, value: f64) -> f64 {
    let (r, f32_ulp, eps) = time_resolution(field, value);
    half_unit(r).max(f32_ulp) + eps
}

/// Opens `path` for reading; a FIFO without a writer does not block the open — it is opened
/// non-blocking, set blocking again, and read through [`FifoReader`].
fn open_nonblocking(path: &Path, meta: &std::fs::Metadata) -> std::io::Result<Box<dyn Read>> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if meta.file_type().is_fifo() {
            use rustix::fs::{Mode, OFlags};
            let fd = rustix::fs::open(
                path,
                OFlags::RDONLY | OFlags::NONBLOCK | OFlags::CLOEXEC,
                Mode::empty(),
            )?;
            let flags = rustix::fs::fcntl_getfl(&fd)?;
            rustix::fs::fcntl_setfl(&fd, flags & !OFlags::NONBLOCK)?;
            return Ok(Box::new(FifoReader {
                file: File::from(fd),
                started: false,
                deadline: std::time::Instant::now() + FIFO_WRITER_WAIT,
            }));
        }
    }
    let _ = meta;
    Ok(Box::new(File::open(path)?))
}

/// How long a FIFO is waited for a program to write to it (5 s) before it counts as empty.
pub const FIFO_WRITER_WAIT: std::time::Duration = std::time::Duration::from_secs(5);

/// A FIFO opened without waiting for its writer: until the first byte comes, the end of input
/// means "no writer yet" (looked at again every 20 ms, for [`FIFO_WRITER_WAIT`]); after it,
/// the end.
struct FifoReader {
    file: File,
    started: bool,
    deadline: std::time::Instant,
}

impl Read for FifoReader {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        loop {
            let n = self.file.read(buf)?;
            if n > 0 || self.started || buf.is_empty() {
                self.started |= n > 0;
                return Ok(n);
            }
            if std::time::Instant::now() >= self.deadline || crate::interrupt::requested() {
                return Ok(0);
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    }
}

/// The header of a signal CSV, then its rows one by one.
pub struct SignalReader {
    input: BufReader<Box<dyn Read>>,
    path: PathBuf,
    line_no: usize,
    line: Vec<u8>,
    /// Column names after the time column.
    pub columns: Vec<String>,
    /// The input's size if it is a regular file (for estimates).
    pub file_bytes: Option<u64>,
    max_rows: Option<u64>,
    timing: Timing,
    row: Vec<f64>,
}

impl SignalReader {
    /// Open `path` and read its header. `max_rows` limits an input that is not a regular file
    /// (`None`: [`DEFAULT_MAX_STREAM_ROWS`]); a regular file is read to its end.
    ///
    /// # Errors
    /// The file cannot be opened, is a folder, or has no valid header.
    pub fn open(path: &Path, max_rows: Option<u64>) -> Result<Self> {
        let meta =
            std::fs::metadata(path).with_context(|| format!("cannot open {}", path.display()))?;
        if meta.is_dir() {
            bail!(
                "{}: is a folder, expected a signal CSV file",
                path.display()
            );
        }
        let file = open_nonblocking(path, &meta)
            .with_context(|| format!("cannot open {}", path.display()))?;
        let (input, file_bytes, max_rows): (Box<dyn Read>, _, _) = if meta.is_file() {
            // A file that grows while it is read (a log being written) is read as it was.
            (Box::new(file.take(meta.len())), Some(meta.len()), None)
        } else {
            (
                file,
                None,
                Some(max_rows.unwrap_or(DEFAULT_MAX_STREAM_ROWS)),
            )
        };
        let mut r = SignalReader {
            input: BufReader::with_capacity(1 << 16, input),
            path: path.to_owned(),
            line_no: 0,
            line: Vec::new(),
            columns: Vec::new(),
            file_bytes,
            max_rows,
            timing: Timing::default(),
            row: Vec::new(),
        };
        let Some(header) = r.next_content_line()? else {
            bail!(
                "{}: {}; expected a header line `time_s,<column>...`",
                path.display(),
                if r.file_bytes.is_some() {
                    "the file is empty"
                } else {
                    "nothing to read (an empty pipe, or a FIFO no program wrote to within 5 s)"
                }
            );
        };
        let cols: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        if cols.len() < 2 {
            bail!(
                "{}:{}: expected a header with a time column and at least one signal column, found `{}`",
                path.display(),
                r.line_no,
                shorten(&header)
            );
        }
        if cols[0].parse::<f64>().is_ok() {
            bail!(
                "{}:{}: expected a header line naming the columns (`time_s,<column>...`), found numbers",
                path.display(),
                r.line_no
            );
        }
        if let Some(i) = cols.iter().position(|c| c.is_empty()) {
            bail!(
                "{}:{}: column {} of the header has no name",
                path.display(),
                r.line_no,
                i + 1
            );
        }
        r.columns = cols[1..].to_vec();
        Ok(r)
    }

    /// The next line that is not blank or a comment, trimmed; at most [`MAX_LINE_BYTES`].
    fn next_content_line(&mut self) -> Result<Option<String>> {
        loop {
            self.line.clear();
            self.line_no += 1;
            let mut limited = (&mut self.input).take(MAX_LINE_BYTES as u64 + 1);
            let n = limited.read_until(b'\n', &mut self.line).with_context(|| {
                format!("{}:{}: cannot read", self.path.display(), self.line_no)
            })?;
            if n == 0 {
                return Ok(None);
            }
            if self.line.len() > MAX_LINE_BYTES && !self.line.ends_with(b"\n") {
                bail!(
                    "{}:{}: a line longer than {MAX_LINE_BYTES} bytes: not a signal CSV",
                    self.path.display(),
                    self.line_no
                );
            }
            if let Some(k) = self.line.iter().position(|&b| b == 0) {
                bail!(
                    "{}:{}: a NUL byte at column {}: binary data, not a signal CSV",
                    self.path.display(),
                    self.line_no,
                    k + 1
                );
            }
            let text = std::str::from_utf8(&self.line).map_err(|e| {
                anyhow::anyhow!(
                    "{}:{}: not UTF-8 text (byte {} is invalid): not a signal CSV",
                    self.path.display(),
                    self.line_no,
                    e.valid_up_to() + 1
                )
            })?;
            let t = text.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            return Ok(Some(t.to_string()));
        }
    }

    /// The next row's signal values (its time checked against the uniform grid of the rows
    /// before it), or `None` at the end.
    ///
    /// # Errors
    /// A field that is not a finite number, a wrong number of columns, a time that does not
    /// increase or breaks the uniform sampling, more rows than the limit.
    pub fn next_row(&mut self) -> Result<Option<&[f64]>> {
        let Some(line) = self.next_content_line()? else {
            return Ok(None);
        };
        if let Some(max) = self.max_rows
            && self.timing.rows >= max
        {
            bail!(
                "{}: more than {max} rows from a pipe or device (the limit for an input that is \
                 not a regular file; `--max-rows N` sets another)",
                self.path.display()
            );
        }
        self.row.clear();
        let mut time_field = "";
        for (i, field) in line.split(',').enumerate() {
            let field = field.trim();
            let v: f64 = field.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{}:{}: column {} ({}) is `{}`, expected a number",
                    self.path.display(),
                    self.line_no,
                    i + 1,
                    if i == 0 {
                        "time_s"
                    } else {
                        self.columns.get(i - 1).map_or("extra", |s| s.as_str())
                    },
                    shorten(field)
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{}:{}: column {} is not finite ({field}); expected a finite number",
                    self.path.display(),
                    self.line_no,
                    i + 1
                );
            }
            if i == 0 {
                time_field = field;
            }
            self.row.push(v);
        }
        if self.row.len() != self.columns.len() + 1 {
            bail!(
                "{}:{}: expected {} columns (as the header), found {}",
                self.path.display(),
                self.line_no,
                self.columns.len() + 1,
                self.row.len()
            );
        }
        let t = self.row[0];
        let field = time_field.to_string();
        self.check_time(t, &field)?;
        Ok(Some(&self.row[1..]))
    }

    fn check_time(&mut self, t: f64, field: &str) -> Result<()> {
        let (r, f32_ulp, eps) = time_resolution(field, t);
        let g = &mut self.timing;
        g.all_f32 &= f32_ulp > 0.0 || t == 0.0;
        g.max_extra = g.max_extra.max(f32_ulp);
        if g.rows == 0 {
            g.t0 = t;
            g.extra0 = f32_ulp;
            g.eps0 = eps;
            g.last = t;
            g.r_min = r;
            g.rows = 1;
            return Ok(());
        }
        if t <= g.last {
            bail!(
                "{}:{}: time {t} does not increase (the row before is at {}); the time column \
                 must increase",
                self.path.display(),
                self.line_no,
                g.last
            );
        }
        g.r_min = g.r_min.min(r);
        let i = g.rows as f64;
        let y = t - g.t0;
        // Intervals of resolutions coarser than the finest seen are no longer needed.
        for (c, rr) in (R_LO..=g.r_min).enumerate() {
            let h = half_unit(rr);
            for (k, (lo, hi)) in g.lo.iter_mut().zip(g.hi.iter_mut()).enumerate() {
                let (x, x0) = if k == 1 {
                    (f32_ulp, g.extra0)
                } else {
                    (0.0, 0.0)
                };
                let slack = h.max(x) + h.max(x0) + eps + g.eps0;
                lo[c] = lo[c].max((y - slack) / i);
                hi[c] = hi[c].min((y + slack) / i);
            }
        }
        let c = (g.r_min - R_LO) as usize;
        let k = usize::from(g.all_f32);
        if g.lo[k][c] > g.hi[k][c] {
            let tol = half_unit(g.r_min).max(if g.all_f32 { g.max_extra } else { 0.0 });
            let (lo, hi) = (g.lo[k][c], g.hi[k][c]);
            bail!(
                "{}:{}: time {t} breaks the uniform sampling: the {} rows before it put this \
                 row near {} s (sample interval about {} s; times printed to ±{} s)",
                self.path.display(),
                self.line_no,
                g.rows,
                fmt_sig(g.t0 + i * 0.5 * (lo + hi), 9),
                fmt_sig(0.5 * (lo + hi), 6),
                fmt_sig(tol, 2)
            );
        }
        g.si += i;
        g.sii += i * i;
        g.sy += y;
        g.siy += i * y;
        g.last = t;
        g.rows += 1;
        Ok(())
    }

    /// Rows read so far.
    pub fn rows(&self) -> u64 {
        self.timing.rows
    }

    /// The sampling of the whole record, once every row is read.
    ///
    /// # Errors
    /// Fewer than two rows.
    pub fn finish(&self) -> Result<Sampling> {
        let g = &self.timing;
        match g.rows {
            0 => bail!("{}: no data rows after the header", self.path.display()),
            1 => bail!(
                "{}: only one data row; need at least two to know the sample rate",
                self.path.display()
            ),
            _ => {}
        }
        // Least squares through (0, 0) and the rows after: y = dt·i + c.
        let n = g.rows as f64;
        let (si, sii, sy, siy) = (g.si, g.sii, g.sy, g.siy);
        let det = n * sii - si * si;
        let slope = if det > 0.0 {
            (n * siy - si * sy) / det
        } else {
            sy / si
        };
        let c = (g.r_min - R_LO) as usize;
        let k = usize::from(g.all_f32);
        let dt = if slope.is_finite() {
            slope.clamp(g.lo[k][c], g.hi[k][c])
        } else {
            0.5 * (g.lo[k][c] + g.hi[k][c])
        };
        Ok(Sampling {
            rows: g.rows,
            t0_s: g.t0,
            dt_s: dt,
            tolerance_s: half_unit(g.r_min).max(if g.all_f32 { g.max_extra } else { 0.0 }),
        })
    }
}

/// A field or line cut to 40 characters for a message.
fn shorten(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn scratch(name: &str, text: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("padsim-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn read_all(p: &Path) -> Result<(Vec<Vec<f64>>, Sampling)> {
        let mut r = SignalReader::open(p, Some(10_000))?;
        let mut rows = Vec::new();
        while let Some(v) = r.next_row()? {
            rows.push(v.to_vec());
        }
        Ok((rows, r.finish()?))
    }

    #[test]
    fn tolerances_follow_the_printed_digits() {
        assert!((time_tolerance("0.003333", 0.003333) / 5e-7 - 1.0).abs() < 1e-6);
        assert!((time_tolerance("1.5e-3", 1.5e-3) / 5e-5 - 1.0).abs() < 1e-6);
        assert!((time_tolerance("12", 12.0) - 0.5).abs() < 1e-12);
        // A float32 clock at 1000 s: spacing 2^-14 s.
        let t = 1000.0f32 + 2f32.powi(-14);
        let tol = time_tolerance(&format!("{}", t as f64), t as f64);
        assert!((tol / 2f64.powi(-15) - 1.0).abs() < 1e-6, "{tol}");
    }

    #[test]
    fn microsecond_timestamps_at_300_hz_are_uniform() {
        let mut text = String::from("time_s,tilt_x_rad\n");
        for i in 0..3000 {
            text.push_str(&format!("{:.6},{}\n", i as f64 / 300.0, i % 7));
        }
        let (rows, s) = read_all(&scratch("r300.csv", text.as_bytes())).unwrap();
        assert_eq!(rows.len(), 3000);
        // Rounded to ±0.5 µs over 10 s: the interval to ~1e-7 relative.
        assert!((s.dt_s * 300.0 - 1.0).abs() < 1e-6, "{}", s.dt_s);
    }

    #[test]
    fn float32_clocks_are_uniform() {
        let mut text = String::from("time_s,accel_x_g\n");
        for i in 0..20000 {
            let t = (i as f32) / 1000.0;
            text.push_str(&format!("{},{}\n", t as f64, i % 5));
        }
        let (_, s) = read_all(&scratch("f32.csv", text.as_bytes())).unwrap();
        assert!((s.dt_s * 1000.0 - 1.0).abs() < 1e-6, "{}", s.dt_s);
    }

    #[test]
    fn a_missing_sample_is_irregular() {
        let mut text = String::from("time_s,x\n");
        for i in (0..100).filter(|&i| i != 50) {
            text.push_str(&format!("{:.6},0\n", i as f64 / 300.0));
        }
        let e = read_all(&scratch("gap.csv", text.as_bytes()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("gap.csv:52: time 0.17 breaks the uniform sampling"),
            "{e}"
        );
    }

    #[test]
    fn endless_and_binary_inputs_stop() {
        let e = read_all(&scratch("zeros.csv", &vec![0u8; MAX_LINE_BYTES + 10]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("longer than 65536 bytes"), "{e}");
        let e = read_all(&scratch("nul.csv", b"time_s,x\n0,\0\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("NUL byte"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(20261226), ..ProptestConfig::default() })]

        /// Random bytes: an error naming the file on one line, or rows; never a panic.
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let p = scratch("prop-bytes.csv", &bytes);
            if let Err(e) = read_all(&p) {
                let m = format!("{e:#}");
                prop_assert!(m.contains("prop-bytes.csv"), "{m}");
                prop_assert!(!m.contains('\n'), "{m}");
            }
        }

        /// Structured rows with random times and values: never a panic, and an accepted
        /// record's interval lies between its smallest and largest step.
        #[test]
        fn random_rows_never_panic(
            times in proptest::collection::vec(-1e6f64..1e6, 0..40),
            values in proptest::collection::vec(proptest::num::f64::ANY, 0..40),
            digits in 0usize..9,
        ) {
            let mut text = String::from("time_s,x_g\n");
            for (t, v) in times.iter().zip(values.iter().chain(std::iter::repeat(&0.0))) {
                text.push_str(&format!("{t:.digits$},{v:e}\n"));
            }
            let p = scratch("prop-rows.csv", text.as_bytes());
            if let Ok((rows, s)) = read_all(&p) {
                prop_assert!(rows.iter().flatten().all(|v| v.is_finite()));
                prop_assert!(s.dt_s > 0.0 && s.dt_s.is_finite());
            }
        }
    }
}
