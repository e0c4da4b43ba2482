//! Drawing a [`Figure`] on a plotters backend (SVG string or RGB buffer).
//!
//! Everything is laid out in plot coordinates (`log10` of the value on a log axis, see
//! [`AxisLayout`]) and clipped here to the plot's rectangle: plotters maps points outside
//! the range to pixels outside the plotting area without clipping them.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{Color as _, FontStyle, RGBColor, register_font};

use crate::axis::AxisLayout;
use crate::typeset::Typeset;
use crate::{Color, FONT_TTF, Figure, Legend, PlotError, Style};

/// The font family the shipped font is registered as.
const FAMILY: &str = "sans-serif";
const TITLE_PX: f64 = 24.0;
const SUBTITLE_PX: f64 = 15.0;
const LABEL_PX: f64 = 15.0;
const DESC_PX: f64 = 17.0;
const LEGEND_PX: f64 = 15.0;

/// Tableau 10.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
const GRAY: RGBColor = RGBColor(140, 140, 140);

fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT_TTF).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// A series laid out in plot coordinates and clipped.
struct Laid {
    label: String,
    style: Style,
    color: RGBColor,
    width: u32,
    /// Line pieces (lines, dashed lines, a stacked band's top edge).
    lines: Vec<Vec<(f64, f64)>>,
    /// Markers.
    marks: Vec<(f64, f64)>,
    /// Error bars `(x, y_lo, y_hi)`.
    bars: Vec<(f64, f64, f64)>,
    /// A stacked band's outline.
    band: Vec<(f64, f64)>,
    layer: i32,
}

/// The figure resolved: axes and series in plot coordinates.
struct Laidout {
    x: AxisLayout,
    y: AxisLayout,
    series: Vec<Laid>,
}

fn layout(fig: &Figure) -> Result<Laidout, PlotError> {
    // Running sums of the stacked series, checked to share their x.
    let mut stacked: Vec<Option<(Vec<f64>, Vec<f64>)>> = Vec::with_capacity(fig.series.len());
    let mut acc: Option<(Vec<f64>, Vec<f64>)> = None; // (x, running sum)
    for s in &fig.series {
        if !s.y_bars.is_empty() && s.y_bars.len() != s.points.len() {
            return Err(PlotError::BadSeries {
                series: s.label.clone(),
                reason: format!(
                    "{} error bars for {} points",
                    s.y_bars.len(),
                    s.points.len()
                ),
            });
        }
        if s.style != Style::Stacked {
            stacked.push(None);
            continue;
        }
        let xs: Vec<f64> = s.points.iter().map(|p| p.0).collect();
        let below = match &acc {
            None => vec![0.0; xs.len()],
            Some((ax, sum)) => {
                let same = ax.len() == xs.len()
                    && ax
                        .iter()
                        .zip(&xs)
                        .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()));
                if !same {
                    return Err(PlotError::BadSeries {
                        series: s.label.clone(),
                        reason:
                            "a stacked series must have the same x as the stacked series before it"
                                .into(),
                    });
                }
                sum.clone()
            }
        };
        let above: Vec<f64> = below
            .iter()
            .zip(&s.points)
            .map(|(b, p)| b + if p.1.is_finite() { p.1.max(0.0) } else { 0.0 })
            .collect();
        stacked.push(Some((below, above.clone())));
        acc = Some((xs, above));
    }

    let x_values: Vec<f64> = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .collect();
    let x = AxisLayout::resolve(&fig.x, &x_values, 10).ok_or_else(|| no_data(fig))?;
    let in_x = |v: f64| {
        x.to_plot(v)
            .is_some_and(|p| p >= x.lo - 1e-9 && p <= x.hi + 1e-9)
    };
    let mut y_values = Vec::new();
    for (s, st) in fig.series.iter().zip(&stacked) {
        for (i, p) in s.points.iter().enumerate() {
            if !in_x(p.0) {
                continue;
            }
            match st {
                Some((_, above)) => y_values.push(above[i]),
                None => y_values.push(p.1),
            }
            if let Some(&(lo, hi)) = s.y_bars.get(i) {
                y_values.push(lo);
                y_values.push(hi);
            }
        }
    }
    let y = AxisLayout::resolve(&fig.y, &y_values, 8).ok_or_else(|| no_data(fig))?;
    let rect = Rect {
        x0: x.lo,
        x1: x.hi,
        y0: y.lo,
        y1: y.hi,
    };

    // Colours: explicit palette entries are reserved, the others handed out in order.
    let taken: Vec<usize> = fig
        .series
        .iter()
        .filter_map(|s| match s.color {
            Color::Palette(n) => Some(n % PALETTE.len()),
            _ => None,
        })
        .collect();
    let mut free = (0..PALETTE.len()).filter(|i| !taken.contains(i)).cycle();
    let mut series = Vec::new();
    let mut any = false;
    for (s, st) in fig.series.iter().zip(&stacked) {
        let color = match s.color {
            Color::Palette(n) => PALETTE[n % PALETTE.len()],
            Color::Gray => GRAY,
            Color::Black => BLACK,
            Color::Auto => free.next().map_or(PALETTE[0], |i| PALETTE[i]),
        };
        let mut laid = Laid {
            label: s.label.clone(),
            style: s.style,
            color,
            width: s.width.max(1),
            lines: Vec::new(),
            marks: Vec::new(),
            bars: Vec::new(),
            band: Vec::new(),
            layer: s.layer,
        };
        match (s.style, st) {
            (Style::Stacked, Some((below, above))) => {
                let xs: Vec<Option<f64>> = s.points.iter().map(|p| x.to_plot(p.0)).collect();
                let mut outline = Vec::new();
                let mut top = Vec::new();
                for (i, px) in xs.iter().enumerate() {
                    if let Some(px) = px {
                        outline.push((*px, y.to_plot_clamped(above[i])));
                        top.push(Some((*px, y.to_plot_clamped(above[i]))));
                    }
                }
                for (i, px) in xs.iter().enumerate().rev() {
                    if let Some(px) = px {
                        outline.push((*px, y.to_plot_clamped(below[i])));
                    }
                }
                laid.band = clip_polygon(&outline, &rect);
                laid.lines = clip_polyline(&top, &rect);
            }
            (Style::Markers, _) => {
                for (i, p) in s.points.iter().enumerate() {
                    if let (Some(px), Some(py)) = (x.to_plot(p.0), y.to_plot(p.1))
                        && rect.contains(px, py)
                    {
                        laid.marks.push((px, py));
                    }
                    if let (Some(px), Some(&(lo, hi))) = (x.to_plot(p.0), s.y_bars.get(i))
                        && px >= rect.x0
                        && px <= rect.x1
                    {
                        let a = y.to_plot_clamped(lo).clamp(rect.y0, rect.y1);
                        let b = y.to_plot_clamped(hi).clamp(rect.y0, rect.y1);
                        if b > a {
                            laid.bars.push((px, a, b));
                        }
                    }
                }
            }
            _ => {
                let pts: Vec<Option<(f64, f64)>> = s
                    .points
                    .iter()
                    .map(|p| Some((x.to_plot(p.0)?, y.to_plot(p.1)?)))
                    .collect();
                laid.lines = clip_polyline(&pts, &rect);
            }
        }
        any |= !laid.lines.is_empty() || !laid.marks.is_empty() || laid.band.len() >= 3;
        series.push(laid);
    }
    if !any {
        return Err(no_data(fig));
    }
    Ok(Laidout { x, y, series })
}

fn no_data(fig: &Figure) -> PlotError {
    PlotError::NoData {
        title: fig.title.clone(),
    }
}

/// The plot's rectangle in plot coordinates.
#[derive(Clone, Copy, Debug)]
struct Rect {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Rect {
    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// Split a polyline at its missing points and clip each piece to `r` (Liang–Barsky per
/// segment); pieces of fewer than two points are dropped.
fn clip_polyline(points: &[Option<(f64, f64)>], r: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for w in points.windows(2) {
        let (Some(a), Some(b)) = (w[0], w[1]) else {
            flush(&mut cur, &mut out);
            continue;
        };
        match clip_segment(a, b, r) {
            Some((p, q)) => {
                if cur.last() != Some(&p) {
                    flush(&mut cur, &mut out);
                    cur.push(p);
                }
                cur.push(q);
                if q != b {
                    flush(&mut cur, &mut out);
                }
            }
            None => flush(&mut cur, &mut out),
        }
    }
    flush(&mut cur, &mut out);
    out
}

fn clip_segment(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// Sutherland–Hodgman clipping of a polygon to `r`.
fn clip_polygon(poly: &[(f64, f64)], r: &Rect) -> Vec<(f64, f64)> {
    type Inside = fn(&Rect, (f64, f64)) -> bool;
    type Cross = fn(&Rect, (f64, f64), (f64, f64)) -> (f64, f64);
    let edges: [(Inside, Cross); 4] = [
        (
            |r, p| p.0 >= r.x0,
            |r, a, b| {
                let t = (r.x0 - a.0) / (b.0 - a.0);
                (r.x0, a.1 + t * (b.1 - a.1))
            },
        ),
        (
            |r, p| p.0 <= r.x1,
            |r, a, b| {
                let t = (r.x1 - a.0) / (b.0 - a.0);
                (r.x1, a.1 + t * (b.1 - a.1))
            },
        ),
        (
            |r, p| p.1 >= r.y0,
            |r, a, b| {
                let t = (r.y0 - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), r.y0)
            },
        ),
        (
            |r, p| p.1 <= r.y1,
            |r, a, b| {
                let t = (r.y1 - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), r.y1)
            },
        ),
    ];
    let mut out = poly.to_vec();
    for (inside, cross) in edges {
        if out.is_empty() {
            break;
        }
        let input = std::mem::take(&mut out);
        let mut prev = *input.last().expect("non-empty");
        for &cur in &input {
            match (inside(r, cur), inside(r, prev)) {
                (true, true) => out.push(cur),
                (true, false) => {
                    out.push(cross(r, prev, cur));
                    out.push(cur);
                }
                (false, true) => out.push(cross(r, prev, cur)),
                (false, false) => {}
            }
            prev = cur;
        }
    }
    out
}

/// Where the legend goes when [`Legend::Auto`]: the corner whose legend-sized box holds the
/// fewest drawn points (ties: upper right, upper left, lower right, lower left).
fn auto_legend(fig: &Figure, l: &Laidout) -> SeriesLabelPosition {
    let labelled: Vec<&Laid> = l.series.iter().filter(|s| !s.label.is_empty()).collect();
    let (w, h) = fig.size;
    let plot_w = (w as f64 - 110.0).max(100.0);
    let plot_h = (h as f64 - 120.0).max(100.0);
    let chars = labelled
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let box_w = ((40.0 + 7.2 * chars as f64) / plot_w).min(1.0);
    let box_h = ((10.0 + 19.0 * labelled.len() as f64) / plot_h).min(1.0);
    let norm = |p: (f64, f64)| {
        (
            (p.0 - l.x.lo) / (l.x.hi - l.x.lo),
            (p.1 - l.y.lo) / (l.y.hi - l.y.lo),
        )
    };
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for s in &l.series {
        for line in &s.lines {
            // sample every segment so long straight segments count too
            for w in line.windows(2) {
                for k in 0..8 {
                    let t = k as f64 / 8.0;
                    pts.push(norm((
                        w[0].0 + t * (w[1].0 - w[0].0),
                        w[0].1 + t * (w[1].1 - w[0].1),
                    )));
                }
            }
        }
        pts.extend(s.marks.iter().map(|&p| norm(p)));
        // a filled band occupies everything below its top edge
        if s.style == Style::Stacked {
            for line in &s.lines {
                for &(x, y) in line {
                    let (nx, ny) = norm((x, y));
                    for k in 0..8 {
                        pts.push((nx, ny * k as f64 / 8.0));
                    }
                }
            }
        }
    }
    let count = |x0: f64, y0: f64| {
        pts.iter()
            .filter(|p| p.0 >= x0 && p.0 <= x0 + box_w && p.1 >= y0 && p.1 <= y0 + box_h)
            .count()
    };
    let candidates = [
        (SeriesLabelPosition::UpperRight, 1.0 - box_w, 1.0 - box_h),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - box_h),
        (SeriesLabelPosition::LowerRight, 1.0 - box_w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (pos, x0, y0) in candidates {
        let c = count(x0, y0);
        if c < best.1 {
            best = (pos, c);
        }
    }
    best.0
}

/// A linear coordinate with the ticks of an [`AxisLayout`] (bold: labelled; light: grid only).
struct Ticked {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ticked {
    fn new(l: &AxisLayout) -> Self {
        Ticked {
            inner: (l.lo..l.hi).into(),
            bold: l.bold.clone(),
            light: l.light.clone(),
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Ticked, Ticked>>;

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    l: &Laidout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let mut area = root.titled(&fig.title, (FAMILY, TITLE_PX).into_font().color(&BLACK))?;
    if !fig.subtitle.is_empty() {
        area = area.titled(
            &fig.subtitle,
            (FAMILY, SUBTITLE_PX)
                .into_font()
                .color(&RGBColor(80, 80, 80)),
        )?;
    }
    let x_axis = Ticked::new(&l.x);
    let y_axis = Ticked::new(&l.y);
    let y_label_width =
        l.y.bold
            .iter()
            .map(|&p| l.y.label(p).chars().count())
            .max()
            .unwrap_or(3);
    let mut chart: Chart<DB> = ChartBuilder::on(&area)
        .margin_top(6)
        .margin_left(10)
        .margin_right(24)
        .margin_bottom(8)
        .x_label_area_size(44)
        .y_label_area_size((40.0 + 9.0 * y_label_width as f64) as u32)
        .build_cartesian_2d(x_axis, y_axis)?;
    let fx = |v: &f64| l.x.label(*v);
    let fy = |v: &f64| l.y.label(*v);
    chart
        .configure_mesh()
        .x_desc(fig.x.title())
        .y_desc(fig.y.title())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FAMILY, LABEL_PX).into_font().color(&BLACK))
        .axis_desc_style((FAMILY, DESC_PX).into_font().color(&BLACK))
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.06))
        .axis_style(BLACK.mix(0.8))
        .draw()?;

    // Bands first, so that lines and markers stay visible over them.
    for s in l.series.iter().filter(|s| s.style == Style::Stacked) {
        if s.band.len() >= 3 {
            chart.draw_series(std::iter::once(Polygon::new(
                s.band.clone(),
                s.color.mix(0.45).filled(),
            )))?;
        }
        for line in &s.lines {
            chart.draw_series(std::iter::once(PathElement::new(
                line.clone(),
                s.color.stroke_width(1),
            )))?;
        }
    }
    let mut on_top: Vec<&Laid> = l
        .series
        .iter()
        .filter(|s| s.style != Style::Stacked)
        .collect();
    on_top.sort_by_key(|s| s.layer); // stable: a layer's series in order
    for s in on_top {
        let stroke = s.color.stroke_width(s.width);
        for line in &s.lines {
            if s.style == Style::Dashed {
                chart.draw_series(DashedLineSeries::new(line.clone(), 9, 5, stroke))?;
            } else {
                chart.draw_series(std::iter::once(PathElement::new(line.clone(), stroke)))?;
            }
        }
        for &(x, lo, hi) in &s.bars {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, lo), (x, hi)],
                s.color.stroke_width(1),
            )))?;
        }
        chart.draw_series(
            s.marks
                .iter()
                .map(|&p| Circle::new(p, 3 + s.width / 2, s.color.filled())),
        )?;
    }

    // The legend: series in order, stacked bands top first (as they are stacked).
    let position = match fig.legend {
        Legend::Hidden => None,
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::Auto => Some(auto_legend(fig, l)),
    };
    let Some(position) = position else {
        return Ok(());
    };
    let mut order: Vec<&Laid> = Vec::new();
    let stacked: Vec<&Laid> = l
        .series
        .iter()
        .filter(|s| s.style == Style::Stacked)
        .rev()
        .collect();
    let mut stacked_done = false;
    for s in &l.series {
        if s.style == Style::Stacked {
            if !stacked_done {
                order.extend(stacked.iter().copied());
                stacked_done = true;
            }
        } else {
            order.push(s);
        }
    }
    let mut labelled = 0;
    for s in order.into_iter().filter(|s| !s.label.is_empty()) {
        labelled += 1;
        let (color, width, style) = (s.color, s.width, s.style);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                // One element type for every style; the parts a style does not use are clear.
                let hide = TRANSPARENT.stroke_width(0);
                let line = color.stroke_width(width);
                let (first, second) = match style {
                    Style::Line => ((22, line), hide),
                    Style::Dashed => ((8, line), line),
                    _ => ((22, hide), hide),
                };
                let mark = if style == Style::Markers {
                    color.filled()
                } else {
                    hide
                };
                let band = if style == Style::Stacked {
                    color.mix(0.45).filled()
                } else {
                    hide
                };
                EmptyElement::at((x, y))
                    + Rectangle::new([(0, -6), (22, 6)], band)
                    + PathElement::new(vec![(0, 0), (first.0, 0)], first.1)
                    + PathElement::new(vec![(14, 0), (22, 0)], second)
                    + Circle::new((11, 0), 3 + width / 2, mark)
            });
    }
    if labelled > 0 {
        chart
            .configure_series_labels()
            .position(position)
            .margin(8)
            .legend_area_size(28)
            .label_font((FAMILY, LEGEND_PX).into_font().color(&BLACK))
            .background_style(WHITE.mix(0.88))
            .border_style(BLACK.mix(0.3))
            .draw()?;
    }
    Ok(())
}

fn draw_error<E: std::error::Error + Send + Sync>(
    fig: &Figure,
) -> impl Fn(DrawingAreaErrorKind<E>) -> PlotError + '_ {
    move |e| PlotError::Draw {
        title: fig.title.clone(),
        reason: e.to_string(),
    }
}

/// The figure as an SVG document.
pub(crate) fn svg(fig: &Figure) -> Result<String, PlotError> {
    ensure_font()?;
    let l = layout(fig)?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, fig.size).into_drawing_area();
        draw_on(&root, fig, &l).map_err(draw_error(fig))?;
        root.present().map_err(draw_error(fig))?;
    }
    Ok(out)
}

/// The figure as an RGB buffer (`width × height × 3` bytes, rows top to bottom).
pub(crate) fn bitmap(fig: &Figure) -> Result<Vec<u8>, PlotError> {
    ensure_font()?;
    let l = layout(fig)?;
    let (w, h) = fig.size;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let font = ab_glyph::FontRef::try_from_slice(FONT_TTF).map_err(|_| PlotError::Font)?;
        let backend = Typeset::new(BitMapBackend::with_buffer(&mut buf, fig.size), font);
        let root = backend.into_drawing_area();
        draw_on(&root, fig, &l).map_err(draw_error(fig))?;
        root.present().map_err(draw_error(fig))?;
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polylines_are_split_at_gaps_and_clipped() {
        let r = Rect {
            x0: 0.0,
            x1: 1.0,
            y0: 0.0,
            y1: 1.0,
        };
        let pts = vec![
            Some((-1.0, 0.5)),
            Some((0.5, 0.5)),
            None,
            Some((0.2, 0.2)),
            Some((0.4, 0.4)),
            Some((0.6, 2.0)),
            Some((0.8, 0.5)),
        ];
        let pieces = clip_polyline(&pts, &r);
        assert_eq!(pieces.len(), 3, "{pieces:?}");
        assert_eq!(pieces[0], vec![(0.0, 0.5), (0.5, 0.5)]);
        assert_eq!(pieces[1][0], (0.2, 0.2));
        assert!((pieces[1].last().unwrap().1 - 1.0).abs() < 1e-12);
        assert!((pieces[2][0].1 - 1.0).abs() < 1e-12 && pieces[2][1] == (0.8, 0.5));
    }

    #[test]
    fn polygons_are_clipped_to_the_rectangle() {
        let r = Rect {
            x0: 0.0,
            x1: 1.0,
            y0: 0.0,
            y1: 1.0,
        };
        let sq = clip_polygon(&[(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)], &r);
        assert_eq!(sq.len(), 4);
        assert!(sq.iter().all(|&(x, y)| r.contains(x, y)));
        assert!(clip_polygon(&[(2.0, 2.0), (3.0, 2.0), (3.0, 3.0)], &r).is_empty());
    }
}
