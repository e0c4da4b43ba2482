//! padsim-plot: PNG and SVG figures of plain data — spectra, transfer functions, noise budgets,
//! Allan deviations — with [plotters] and a shipped font, kept apart so that the plotting
//! dependencies stay out of padsim's core.
//!
//! Main types and functions:
//! - [`Figure`]: a title (and optional subtitle), two [`Axis`]es (label, unit, [`Scale`]) and a
//!   list of [`Series`] (labelled `(x, y)` points drawn as a [`Style`]: line, dashed line,
//!   markers with optional error bars, or a band stacked on the previous ones).
//! - [`write`]`(&Figure, path)`: renders the figure in the format named by the path's extension
//!   ([`Format::from_path`]: `.png` or `.svg`) and writes it atomically (a temporary file in the
//!   same folder, renamed over the target).
//! - [`render`] / [`render_svg`] / [`render_png`]: the same into memory.
//!
//! The crate knows nothing of padsim's types: callers extract the data. Figures are 800×500 px
//! by default ([`DEFAULT_SIZE`]). An axis with [`Scale::Auto`] is logarithmic when all its
//! values are positive and span at least two decades; on a log axis non-positive points are
//! dropped (a line is broken there) and the axis spans at most [`Axis::max_decades`] below its
//! top value. Text is drawn with DejaVu Sans (`fonts/`, Bitstream Vera licence), registered
//! with plotters' `ab_glyph` backend on first use, so no system font is needed; an SVG names
//! `sans-serif` and carries its text as `<text>` elements.
//!
//! ```
//! use padsim_plot::{Axis, Figure, Format, Series, render};
//!
//! let psd: Vec<(f64, f64)> = (0..60).map(|k| {
//!     let f = 10f64.powf(-4.0 + k as f64 / 10.0);
//!     (f, 1e-3 / f)
//! }).collect();
//! let fig = Figure::new("A 1/f spectrum", Axis::new("frequency", "Hz"), Axis::new("PSD", "arcsec²/Hz"))
//!     .with(Series::line("model", psd));
//! let svg = String::from_utf8(render(&fig, Format::Svg)?).unwrap();
//! assert!(svg.contains("A 1/f spectrum") && svg.contains("frequency (Hz)"));
//! let png = render(&fig, Format::Png)?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), padsim_plot::PlotError>(())
//! ```

mod axis;
mod draw;
mod typeset;

use std::io::Write;
use std::path::Path;

use thiserror::Error;

pub use axis::{AxisLayout, format_linear, format_power_of_ten};

/// The default figure size (px): 800 × 500.
pub const DEFAULT_SIZE: (u32, u32) = (800, 500);

/// The shipped font (DejaVu Sans 2.37, Debian `fonts-dejavu-core`; licence in
/// `fonts/LICENSE-DejaVu.txt`).
pub static FONT_TTF: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Errors of plotting; each names the file or the series concerned.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The output file's extension names no format this crate writes.
    #[error("{path}: unknown plot format (the file name must end in .png or .svg)")]
    UnknownFormat {
        /// The file.
        path: String,
    },
    /// Nothing to draw: no series has a point that fits the axes.
    #[error(
        "figure `{title}`: no data to plot (every series is empty, or has no positive value on a log axis)"
    )]
    NoData {
        /// The figure's title.
        title: String,
    },
    /// A series is malformed.
    #[error("series `{series}`: {reason}")]
    BadSeries {
        /// The series' label.
        series: String,
        /// What is wrong.
        reason: String,
    },
    /// The shipped font was rejected by the renderer (a bug).
    #[error("the shipped font cannot be registered with plotters")]
    Font,
    /// The renderer failed.
    #[error("cannot draw figure `{title}`: {reason}")]
    Draw {
        /// The figure's title.
        title: String,
        /// The renderer's message.
        reason: String,
    },
    /// Encoding the PNG failed.
    #[error("cannot encode PNG: {0}")]
    Png(String),
    /// Writing the file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// How an axis maps its values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scale {
    /// Logarithmic when every value is positive and they span at least two decades, else linear.
    #[default]
    Auto,
    /// Linear.
    Linear,
    /// Logarithmic (base 10); non-positive values are not drawn.
    Log,
}

/// One axis: its label and unit (shown as `label (unit)`), its scale and optionally its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// What the axis shows, e.g. `frequency`.
    pub label: String,
    /// The values' unit, e.g. `Hz` (empty: dimensionless, not shown).
    pub unit: String,
    /// The scale.
    pub scale: Scale,
    /// The range `(lo, hi)` in data units; `None`: from the data.
    pub range: Option<(f64, f64)>,
    /// On a log axis without a given range, the most decades shown below the top value
    /// (default 12): a spectrum falling without bound does not squash the rest.
    pub max_decades: f64,
    /// A linear axis without a given range includes 0 (default `false`).
    pub include_zero: bool,
}

impl Axis {
    /// An axis with [`Scale::Auto`] and its range from the data.
    pub fn new(label: impl Into<String>, unit: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            unit: unit.into(),
            scale: Scale::Auto,
            range: None,
            max_decades: 12.0,
            include_zero: false,
        }
    }
    /// Logarithmic.
    pub fn log(mut self) -> Self {
        self.scale = Scale::Log;
        self
    }
    /// Linear.
    pub fn linear(mut self) -> Self {
        self.scale = Scale::Linear;
        self
    }
    /// A fixed range (data units).
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    /// At most `decades` decades below the top value on a log axis.
    pub fn max_decades(mut self, decades: f64) -> Self {
        self.max_decades = decades;
        self
    }
    /// Include 0 in a linear axis's automatic range.
    pub fn from_zero(mut self) -> Self {
        self.include_zero = true;
        self
    }
    /// The text drawn beside the axis: `label (unit)`, or `label` when dimensionless.
    pub fn title(&self) -> String {
        if self.unit.is_empty() {
            self.label.clone()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points.
    #[default]
    Line,
    /// A dashed line through the points (references, bounds, predictions beside estimates).
    Dashed,
    /// A marker at each point, with error bars if the series has them.
    Markers,
    /// A filled band from the previous stacked series (or the axis floor) up to the running sum
    /// of the stacked series' values; every stacked series must have the same `x`.
    Stacked,
}

/// A series' colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Color {
    /// The next palette colour not explicitly taken (the default).
    #[default]
    Auto,
    /// Palette colour `n` (ten colours, repeating): give two series the same to pair them.
    Palette(usize),
    /// Grey, for references and bounds.
    Gray,
    /// Black, for totals.
    Black,
}

/// A labelled series of `(x, y)` points.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend's text (empty: not in the legend).
    pub label: String,
    /// The points, in data units (non-finite ones are skipped).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
    /// Its colour.
    pub color: Color,
    /// Line width (px, default 2).
    pub width: u32,
    /// Per point, the error bar's `(y_lo, y_hi)` ([`Style::Markers`] only; empty: none).
    pub y_bars: Vec<(f64, f64)>,
    /// Drawing layer (default 0): higher layers are drawn over lower ones, series of one layer
    /// in order; the legend keeps the series' order.
    pub layer: i32,
}

impl Series {
    fn with_style(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            color: Color::Auto,
            width: 2,
            y_bars: Vec::new(),
            layer: 0,
        }
    }
    /// A solid line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::with_style(label, points, Style::Line)
    }
    /// A dashed line.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::with_style(label, points, Style::Dashed)
    }
    /// Markers.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::with_style(label, points, Style::Markers)
    }
    /// A band stacked on the previous stacked series.
    pub fn stacked(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::with_style(label, points, Style::Stacked)
    }
    /// The colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }
    /// The line width (px).
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
    /// The drawing layer (higher: over the others).
    pub fn layer(mut self, layer: i32) -> Self {
        self.layer = layer;
        self
    }
    /// Error bars `(y_lo, y_hi)`, one per point.
    pub fn y_bars(mut self, bars: Vec<(f64, f64)>) -> Self {
        self.y_bars = bars;
        self
    }
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// The inner corner of the plot that the data crowd least (the default).
    #[default]
    Auto,
    /// Upper left corner.
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

/// A figure: title, axes, series.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The title, drawn above the plot.
    pub title: String,
    /// A smaller line under the title (empty: none), e.g. the scenario and the run's length.
    pub subtitle: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The series, drawn in order (stacked bands first, so lines stay visible over them).
    pub series: Vec<Series>,
    /// Size (px); an SVG has the same user units.
    pub size: (u32, u32),
    /// The legend's position.
    pub legend: Legend,
}

impl Figure {
    /// An empty figure of [`DEFAULT_SIZE`].
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Figure {
            title: title.into(),
            subtitle: String::new(),
            x,
            y,
            series: Vec::new(),
            size: DEFAULT_SIZE,
            legend: Legend::Auto,
        }
    }
    /// Add a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
    /// Add a series (in place).
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }
    /// Set the subtitle.
    pub fn subtitle(mut self, text: impl Into<String>) -> Self {
        self.subtitle = text.into();
        self
    }
    /// Set the size (px).
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }
    /// Set the legend's position.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PNG (8-bit RGB).
    Png,
    /// SVG 1.1.
    Svg,
}

impl Format {
    /// The format named by `path`'s extension (`.png`, `.svg`, any case).
    ///
    /// # Errors
    /// [`PlotError::UnknownFormat`] for any other extension.
    pub fn from_path(path: &Path) -> Result<Format, PlotError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(PlotError::UnknownFormat {
                path: path.display().to_string(),
            }),
        }
    }
}

/// Render `fig` as an SVG document.
///
/// # Errors
/// No data; a malformed series; a renderer failure.
pub fn render_svg(fig: &Figure) -> Result<String, PlotError> {
    draw::svg(fig)
}

/// Render `fig` as a PNG file's bytes.
///
/// # Errors
/// As [`render_svg`]; a PNG encoding failure.
pub fn render_png(fig: &Figure) -> Result<Vec<u8>, PlotError> {
    let (w, h) = fig.size;
    let rgb = draw::bitmap(fig)?;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // A figure is mostly flat colour: the best deflate and per-row filters make it ~5× smaller.
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut wr = enc
            .write_header()
            .map_err(|e| PlotError::Png(e.to_string()))?;
        wr.write_image_data(&rgb)
            .map_err(|e| PlotError::Png(e.to_string()))?;
        wr.finish().map_err(|e| PlotError::Png(e.to_string()))?;
    }
    Ok(out)
}

/// Render `fig` in `format`.
///
/// # Errors
/// As [`render_svg`] and [`render_png`].
pub fn render(fig: &Figure, format: Format) -> Result<Vec<u8>, PlotError> {
    match format {
        Format::Png => render_png(fig),
        Format::Svg => render_svg(fig).map(String::into_bytes),
    }
}

/// Render `fig` in the format of `path`'s extension and write it atomically: to a temporary
/// file in the same folder, flushed and synced, then renamed over `path` (a reader never sees
/// half a file; a failure leaves the previous file untouched).
///
/// # Errors
/// An unknown extension (before any drawing), as [`render`], or the file cannot be written.
pub fn write(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    let format = Format::from_path(path)?;
    let bytes = render(fig, format)?;
    write_atomic(path, &bytes)
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plot".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let io = |p: &Path| {
        let p = p.display().to_string();
        move |source| PlotError::Io { path: p, source }
    };
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
        f.write_all(bytes).map_err(io(&tmp))?;
        f.sync_all().map_err(io(&tmp))?;
        std::fs::rename(&tmp, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests;
