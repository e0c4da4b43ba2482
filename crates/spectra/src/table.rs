//! A user PSD read from a CSV table.
//!
//! Format: one `frequency,value` pair per line (frequency in Hz, value in unit²/Hz; a comma,
//! semicolon, tab or spaces separate the two columns), an optional header line before the first
//! row (any line whose first field is not a number), `#` starting a comment (whole line or end
//! of line), blank lines ignored. At least two rows, frequencies strictly increasing and > 0,
//! values > 0 and finite.
//!
//! Between rows the PSD is interpolated log-log (a power law per interval, integrated exactly).
//! **Outside the table the PSD is zero**: a table says nothing about frequencies it does not
//! cover, and a zero makes that visible in every integral instead of inventing power.
//! (Wrap the points in a [`PiecewiseLogLog`] with power-law [`Extrapolation`] to extend it.)

use std::path::Path;

use crate::error::SpectraError;
use crate::loglog::{Extrapolation, PiecewiseLogLog};
use crate::psd::{Psd, SignalUnit};

/// A PSD interpolated log-log between the rows of a table, zero outside (see the module doc).
///
/// ```
/// use padsim_spectra::{table::TablePsd, Psd, SignalUnit};
/// let t = TablePsd::from_csv_str("f_hz,psd\n1,1e-8\n10,1e-10 # falls as f^-2\n", "inline", SignalUnit::g())?;
/// assert!((t.value(3.0) / (1e-8 / 9.0) - 1.0).abs() < 1e-12);
/// assert_eq!(t.value(20.0), 0.0);
/// # Ok::<(), padsim_spectra::SpectraError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TablePsd {
    model: PiecewiseLogLog,
    points: Vec<(f64, f64)>,
}

fn table_err(origin: &str, line: usize, message: String) -> SpectraError {
    SpectraError::Table {
        origin: origin.to_string(),
        line,
        message,
    }
}

/// The largest PSD table file read (4 MiB, some 100 000 rows): a larger file is refused, as is
/// anything that is not a regular file (a FIFO blocks, `/dev/zero` never ends).
pub const MAX_TABLE_BYTES: u64 = 4 << 20;

impl TablePsd {
    /// Reads a table from a file (at most [`MAX_TABLE_BYTES`]); the file name is the model's name and appears in every error.
    pub fn from_csv_path(path: impl AsRef<Path>, unit: SignalUnit) -> Result<Self, SpectraError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let io = |message: String| SpectraError::Io {
            path: origin.clone(),
            message,
        };
        let meta = std::fs::metadata(path).map_err(|e| io(e.to_string()))?;
        if meta.is_dir() {
            return Err(io("is a folder, expected a PSD table file".into()));
        }
        if !meta.is_file() {
            // A FIFO would block until a writer comes, a device may never end.
            return Err(io(
                "not a regular file (a FIFO, a device or a socket); a PSD table is read from a file"
                    .into(),
            ));
        }
        if meta.len() > MAX_TABLE_BYTES {
            return Err(io(format!(
                "{} bytes, more than a PSD table's limit of {MAX_TABLE_BYTES} bytes",
                meta.len()
            )));
        }
        // Read one byte past the limit and no further: a file that grows meanwhile stops too.
        let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(
            &mut std::io::Read::take(file, MAX_TABLE_BYTES + 1),
            &mut bytes,
        )
        .map_err(|e| io(e.to_string()))?;
        if bytes.len() as u64 > MAX_TABLE_BYTES {
            return Err(io(format!(
                "more than a PSD table's limit of {MAX_TABLE_BYTES} bytes (not a table?)"
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            io(format!(
                "not UTF-8 text (byte {} is invalid): not a PSD table",
                e.utf8_error().valid_up_to()
            ))
        })?;
        Self::from_csv_str(&text, &origin, unit)
    }

    /// Parses a table from text; `origin` (a file name or any label) names the model and appears
    /// in every error.
    pub fn from_csv_str(text: &str, origin: &str, unit: SignalUnit) -> Result<Self, SpectraError> {
        let mut points: Vec<(f64, f64)> = Vec::new();
        let mut first_line = None;
        let mut seen_content = false;
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let fields: Vec<&str> = line
                .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
                .filter(|s| !s.is_empty())
                .collect();
            let is_header =
                !seen_content && fields.first().is_some_and(|f| f.parse::<f64>().is_err());
            seen_content = true;
            if is_header {
                continue;
            }
            if fields.len() != 2 {
                return Err(table_err(
                    origin,
                    line_no,
                    format!(
                        "expected 2 columns 'frequency_hz,value', found {} in '{line}'",
                        fields.len()
                    ),
                ));
            }
            let mut nums = [0.0; 2];
            for (k, (field, what)) in fields.iter().zip(["frequency", "value"]).enumerate() {
                let v: f64 = field.parse().map_err(|_| {
                    table_err(
                        origin,
                        line_no,
                        format!("cannot parse {what} '{field}' as a number"),
                    )
                })?;
                if !v.is_finite() {
                    return Err(table_err(
                        origin,
                        line_no,
                        format!("{what} '{field}' is not finite; expected a finite number"),
                    ));
                }
                nums[k] = v;
            }
            let (f, v) = (nums[0], nums[1]);
            if f <= 0.0 {
                return Err(table_err(
                    origin,
                    line_no,
                    format!("frequency {f} Hz; expected frequency > 0"),
                ));
            }
            if v <= 0.0 {
                return Err(table_err(
                    origin,
                    line_no,
                    format!("value {v}; expected a PSD value > 0 (log-log interpolation)"),
                ));
            }
            if let Some(&(prev, _)) = points.last()
                && f <= prev
            {
                return Err(table_err(
                    origin,
                    line_no,
                    format!(
                        "frequency {f} Hz is not above the previous row's {prev} Hz; frequencies must be strictly increasing"
                    ),
                ));
            }
            first_line.get_or_insert(line_no);
            points.push((f, v));
        }
        match points.len() {
            0 => {
                return Err(table_err(
                    origin,
                    0,
                    "empty table: no 'frequency_hz,value' rows".to_string(),
                ));
            }
            1 => {
                return Err(table_err(
                    origin,
                    first_line.unwrap_or(0),
                    "a single row; expected at least 2 rows to interpolate between".to_string(),
                ));
            }
            _ => {}
        }
        let model = PiecewiseLogLog::with_extrapolation(
            origin,
            unit,
            &points,
            Extrapolation::Zero,
            Extrapolation::Zero,
        )?;
        Ok(Self { model, points })
    }

    /// The table's rows `(f_hz, value)`.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The model as a [`PiecewiseLogLog`] (zero extrapolation).
    pub fn as_piecewise(&self) -> &PiecewiseLogLog {
        &self.model
    }
}

impl Psd for TablePsd {
    fn name(&self) -> &str {
        self.model.name()
    }
    fn unit(&self) -> SignalUnit {
        self.model.unit()
    }
    fn value(&self, f_hz: f64) -> f64 {
        self.model.value(f_hz)
    }
    fn band_integral(&self, f1_hz: f64, f2_hz: f64) -> f64 {
        self.model.band_integral(f1_hz, f2_hz)
    }
    fn weighted_integral(&self, w: &dyn Fn(f64) -> f64, f1_hz: f64, f2_hz: f64) -> f64 {
        self.model.weighted_integral(w, f1_hz, f2_hz)
    }
    fn power_weighted_integral(&self, k: f64, f1_hz: f64, f2_hz: f64) -> f64 {
        self.model.power_weighted_integral(k, f1_hz, f2_hz)
    }
    fn breakpoints_hz(&self) -> Vec<f64> {
        self.model.breakpoints_hz()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TablePsd, SpectraError> {
        TablePsd::from_csv_str(text, "site.csv", SignalUnit::g())
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn parses_header_comments_and_separators() {
        let t = parse(
            "# my site\nfrequency_hz,psd_g2_per_hz\n\n0.1, 1e-10\n1\t1e-10 # flat\n10;1e-12\n",
        )
        .unwrap();
        assert_eq!(t.points(), &[(0.1, 1e-10), (1.0, 1e-10), (10.0, 1e-12)]);
        assert_eq!(t.name(), "site.csv");
        assert_eq!(t.value(0.05), 0.0);
        assert_eq!(t.value(11.0), 0.0);
        assert!((t.value(3.16227766) / 1e-11 - 1.0).abs() < 1e-8);
        // exact integral: 0.9e-10 flat + ∫_1^10 1e-10 f^-2 = 1e-10·0.9
        assert!((t.band_integral(0.0, f64::INFINITY) / 1.8e-10 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = err("");
        assert!(e.contains("'site.csv'") && e.contains("empty table"), "{e}");
        let e = err("# only comments\n\n");
        assert!(e.contains("empty table"), "{e}");
        let e = err("f,v\n1,1e-8\n");
        assert!(e.contains("line 2") && e.contains("single row"), "{e}");
        let e = err("1,1e-8\n2,abc\n");
        assert!(
            e.contains("line 2") && e.contains("cannot parse value 'abc'"),
            "{e}"
        );
        let e = err("1,1e-8\n2,1e-8\n2,1e-9\n");
        assert!(
            e.contains("line 3") && e.contains("strictly increasing"),
            "{e}"
        );
        let e = err("1,1e-8\n0.5,1e-8\n");
        assert!(
            e.contains("line 2") && e.contains("strictly increasing"),
            "{e}"
        );
        let e = err("1,1e-8\n2,-1e-8\n");
        assert!(e.contains("line 2") && e.contains("> 0"), "{e}");
        let e = err("1,1e-8\n2,0\n");
        assert!(e.contains("line 2") && e.contains("> 0"), "{e}");
        let e = err("1,1e-8\n2,inf\n");
        assert!(e.contains("line 2") && e.contains("not finite"), "{e}");
        let e = err("1,1e-8\nNaN,1\n");
        assert!(e.contains("line 2") && e.contains("not finite"), "{e}");
        let e = err("0,1e-8\n1,1\n");
        assert!(e.contains("line 1") && e.contains("frequency > 0"), "{e}");
        let e = err("1,1e-8,3\n");
        assert!(e.contains("line 1") && e.contains("2 columns"), "{e}");
        // a header is allowed only before the first row
        let e = err("1,1e-8\nf,v\n2,1\n");
        assert!(
            e.contains("line 2") && e.contains("cannot parse frequency 'f'"),
            "{e}"
        );
        for msg in [err(""), err("1,1e-8\n2,abc\n")] {
            assert!(!msg.contains('\n'), "one-line message: {msg}");
        }
    }

    #[test]
    fn reads_a_file_and_reports_a_missing_one() {
        let dir = std::env::temp_dir().join(format!("padsim-spectra-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        std::fs::write(&path, "f_hz,psd\n1,2\n4,0.5\n").unwrap();
        let t = TablePsd::from_csv_path(&path, SignalUnit::arcsec()).unwrap();
        assert!((t.value(2.0) - 1.0).abs() < 1e-12);
        assert_eq!(t.unit(), SignalUnit::arcsec());
        let missing = dir.join("none.csv");
        let e = TablePsd::from_csv_path(&missing, SignalUnit::g())
            .unwrap_err()
            .to_string();
        assert!(e.contains("none.csv") && e.contains("cannot read"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
