//! Rendering tests: both formats decode, at the figure's size, with the title, the axis labels
//! and the legend in them.

use super::*;

/// Decode a PNG: (width, height, RGB bytes).
pub(crate) fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = dec.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Every `<text>` element's content of a well-formed SVG document.
pub(crate) fn svg_texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.tag_name().name() == "text")
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

fn spectrum_figure() -> Figure {
    let f: Vec<f64> = (0..=70)
        .map(|k| 10f64.powf(-5.0 + k as f64 / 10.0))
        .collect();
    let model: Vec<(f64, f64)> = f.iter().map(|&f| (f, 1e-2 / (f * f) + 1e-3)).collect();
    let est: Vec<(f64, f64)> = f
        .iter()
        .step_by(5)
        .map(|&f| (f, 1.2e-2 / (f * f) + 1e-3))
        .collect();
    let bars = est.iter().map(|p| (0.7 * p.1, 1.4 * p.1)).collect();
    Figure::new(
        "Spectrum test",
        Axis::new("frequency", "Hz"),
        Axis::new("PSD of δ", "arcsec²/Hz"),
    )
    .subtitle("a subtitle")
    .with(Series::line("model", model.clone()).color(Color::Palette(0)))
    .with(
        Series::markers("estimate", est)
            .y_bars(bars)
            .color(Color::Palette(0)),
    )
    .with(
        Series::dashed(
            "reference",
            model.iter().map(|p| (p.0, 3.0 * p.1)).collect(),
        )
        .color(Color::Gray),
    )
}

#[test]
fn svg_is_well_formed_and_carries_title_axes_and_legend() {
    let svg = render_svg(&spectrum_figure()).unwrap();
    let texts = svg_texts(&svg);
    for want in [
        "Spectrum test",
        "a subtitle",
        "frequency (Hz)",
        "PSD of δ (arcsec²/Hz)",
        "model",
        "estimate",
        "reference",
        "10⁻⁵",
    ] {
        assert!(
            texts.iter().any(|t| t == want),
            "no text `{want}` in {texts:?}"
        );
    }
    assert!(svg.contains(r#"width="800""#) && svg.contains(r#"height="500""#));
}

#[test]
fn png_decodes_at_the_figure_size_and_is_not_blank() {
    let fig = spectrum_figure();
    let (w, h, rgb) = decode_png(&render_png(&fig).unwrap());
    assert_eq!((w, h), DEFAULT_SIZE);
    let dark = rgb.chunks(3).filter(|p| p.iter().all(|&c| c < 100)).count();
    assert!(
        dark > 2000,
        "only {dark} dark pixels: text and axes missing?"
    );
    // Text is rendered: the title row (top 30 px) holds dark pixels.
    let title_dark = rgb[..(w * 30 * 3) as usize]
        .chunks(3)
        .filter(|p| p.iter().all(|&c| c < 100))
        .count();
    assert!(
        title_dark > 50,
        "title not drawn ({title_dark} dark pixels)"
    );
    let small = fig.clone().size(400, 300);
    let (w2, h2, _) = decode_png(&render_png(&small).unwrap());
    assert_eq!((w2, h2), (400, 300));
}

#[test]
fn stacked_bands_need_a_common_x_and_render_on_a_linear_axis() {
    let x: Vec<f64> = (0..50)
        .map(|k| 10f64.powf(-3.0 + k as f64 / 10.0))
        .collect();
    let a: Vec<(f64, f64)> = x
        .iter()
        .map(|&f| (f, (-(f.log10() + 1.0).powi(2)).exp()))
        .collect();
    let b: Vec<(f64, f64)> = x
        .iter()
        .map(|&f| (f, 0.5 * (-(f.log10() - 0.5).powi(2)).exp()))
        .collect();
    let fig = Figure::new(
        "Budget test",
        Axis::new("frequency", "Hz"),
        Axis::new("f·S", "unit²").linear().from_zero(),
    )
    .with(Series::stacked("a", a.clone()))
    .with(Series::stacked("b", b))
    .with(Series::line("total", a.clone()).color(Color::Black));
    let texts = svg_texts(&render_svg(&fig).unwrap());
    assert!(texts.iter().any(|t| t == "a") && texts.iter().any(|t| t == "b"));
    assert_eq!(decode_png(&render_png(&fig).unwrap()).0, 800);
    let bad = fig.with(Series::stacked("c", vec![(1.0, 1.0)]));
    assert!(matches!(render_svg(&bad), Err(PlotError::BadSeries { .. })));
}

#[test]
fn nothing_to_draw_is_an_error_naming_the_figure() {
    let fig = Figure::new("Empty", Axis::new("x", "").log(), Axis::new("y", ""))
        .with(Series::line("neg", vec![(-1.0, 1.0), (-2.0, 2.0)]));
    let e = render_png(&fig).unwrap_err();
    assert!(e.to_string().contains("Empty"), "{e}");
}

#[test]
fn write_picks_the_format_from_the_extension_and_leaves_no_temporary_file() {
    let dir = std::env::temp_dir().join(format!("padsim-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fig = spectrum_figure();
    write(&fig, &dir.join("a.png")).unwrap();
    write(&fig, &dir.join("a.SVG")).unwrap();
    assert!(matches!(
        write(&fig, &dir.join("a.jpg")),
        Err(PlotError::UnknownFormat { .. })
    ));
    let (w, h, _) = decode_png(&std::fs::read(dir.join("a.png")).unwrap());
    assert_eq!((w, h), (800, 500));
    svg_texts(&std::fs::read_to_string(dir.join("a.SVG")).unwrap());
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
