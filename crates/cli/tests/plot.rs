//! `padsim plot` and the figures of `padsim run -o DIR`: every kind of figure is drawn from a
//! shipped scenario (shortened), written as PNG and as SVG; the PNG decodes at 800×500, the SVG
//! is well-formed and carries the title, both axis labels and the legend's entries — the same
//! figure, so the PNG's renderer was given them too.

use std::path::{Path, PathBuf};

use clap::Parser;
use padsim_cli::plot::{self, Scenario};
use padsim_cli::{Cli, dispatch};
use padsim_plot::Figure;
use padsim_testbench::RunSpec;

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

/// A shipped scenario, run for `duration_s` (`None`: as shipped).
fn scenario(name: &str, duration_s: Option<f64>) -> RunSpec {
    let mut spec = padsim_cli::run::load(Some(&scenario_path(name))).unwrap();
    if let Some(d) = duration_s {
        spec.run.duration_s = d;
    }
    spec
}

fn tmp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("padsim-plot-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: PNG signature",
        path.display()
    );
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let info = reader.info();
    (info.width, info.height)
}

/// The trimmed text of every `<text>` element of a well-formed SVG file.
fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{}: not well-formed: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.tag_name().name() == "text")
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// Write `fig` as `<stem>.png` and `<stem>.svg` in `dir` and check both; returns the SVG's texts.
fn check_both(fig: &Figure, dir: &Path, stem: &str) -> Vec<String> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    padsim_plot::write(fig, &png).unwrap();
    padsim_plot::write(fig, &svg).unwrap();
    assert_eq!(png_size(&png), (800, 500));
    let texts = svg_texts(&svg);
    let mut want = vec![fig.title.clone(), fig.x.title(), fig.y.title()];
    want.extend(
        fig.series
            .iter()
            .map(|s| s.label.clone())
            .filter(|l| !l.is_empty()),
    );
    for w in want {
        assert!(texts.contains(&w), "{stem}: no text `{w}` in {texts:?}");
    }
    texts
}

fn smoke() -> Scenario {
    Scenario {
        name: "smoke.toml".into(),
    }
}

#[test]
fn delta_psd_has_the_run_the_prediction_and_the_ground_per_axis() {
    let spec = scenario("smoke.toml", Some(500.0)).runs().remove(0);
    let (fig, report) = plot::delta_psd_figure(&spec, &smoke(), false).unwrap();
    assert_eq!(report.metadata.design, "mit-level-vial");
    let texts = check_both(&fig, &tmp_dir("delta-psd"), "delta-psd");
    assert!(
        texts
            .iter()
            .any(|t| t.contains("δx") && t.contains("predicted"))
    );
    assert!(texts.iter().any(|t| t.contains("δy") && t.contains("run")));
    assert!(texts.iter().any(|t| t.contains("ground tilt")));
    assert_eq!(fig.y.unit, "arcsec²/Hz");
    // The run's estimate is there, band by band.
    let run = fig
        .series
        .iter()
        .find(|s| s.label.contains("δx") && s.label.contains("run"));
    assert!(run.is_some_and(|s| s.points.len() >= 5));
}

#[test]
fn bode_shows_each_design_of_the_scenario() {
    let spec = scenario("smoke.toml", None);
    let fig = plot::bode_figure(&spec, &smoke()).unwrap();
    let texts = check_both(&fig, &tmp_dir("bode"), "bode");
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("mit-level-vial: |δx/θ₀|"))
    );
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("mit-level-vial: |δx/(a/g)|"))
    );
    assert!(texts.iter().any(|t| t.starts_with("bare-floor")));
    // The bare floor's δ is the ground's tilt: a gain of one at every frequency.
    let bare = fig
        .series
        .iter()
        .find(|s| s.label.starts_with("bare-floor"))
        .unwrap();
    assert!(bare.points.iter().all(|p| (p.1 - 1.0).abs() < 1e-9));
}

#[test]
fn budget_stacks_the_sources_of_the_chosen_metric() {
    let spec = scenario("smoke.toml", None).runs().remove(0);
    let figs = plot::budget_figures(&spec, &smoke(), Some("gyro-drift-filter/tau_10s")).unwrap();
    assert_eq!(figs.len(), 1);
    let fig = &figs[0].1;
    let texts = check_both(fig, &tmp_dir("budget"), "budget");
    assert!(
        texts.iter().any(|t| t.starts_with("ground/tilt_y")),
        "{texts:?}"
    );
    let all = plot::budget_figures(&spec, &smoke(), None).unwrap();
    assert!(all.len() >= 2, "one figure per metric with a budget");
    let e = plot::budget_figures(&spec, &smoke(), Some("no/such")).unwrap_err();
    assert!(e.to_string().contains("gyro-drift-filter/tau_10s"), "{e}");
}

#[test]
fn allan_has_the_prediction_the_run_and_the_ieee_slopes() {
    // The noisy gyro's scenario, shortened: its Allan deviation at the taus the run can reduce.
    let mut spec = scenario("gyro-noise.toml", Some(3000.0 + 1000.0))
        .runs()
        .remove(0);
    spec.procedure
        .retain(|p| matches!(p, padsim_testbench::Procedure::AllanDeviation(_)));
    for p in &mut spec.procedure {
        if let padsim_testbench::Procedure::AllanDeviation(a) = p {
            a.taus_s.retain(|&t| t <= 10.0);
        }
    }
    let name = Scenario {
        name: "gyro-noise.toml".into(),
    };
    let fig = plot::allan_figure(&spec, &name, false).unwrap();
    let texts = check_both(&fig, &tmp_dir("allan"), "allan");
    for slope in ["slope −½", "slope 0", "slope +½"] {
        assert!(
            texts.iter().any(|t| t.starts_with(slope)),
            "{slope}: {texts:?}"
        );
    }
    let run = fig
        .series
        .iter()
        .find(|s| s.label.starts_with("run"))
        .unwrap();
    assert_eq!(run.points.len(), 3, "the scenario's taus 0.1, 1, 10 s");
    let pred = fig.series.iter().find(|s| s.label == "predicted").unwrap();
    assert!(pred.points.len() >= 20);
}

#[test]
fn table_one_puts_the_predicted_bands_beside_the_notes_cells() {
    let spec = scenario("table-one.toml", None);
    let fig = plot::table_one_figure(&spec, &smoke()).unwrap();
    let texts = check_both(&fig, &tmp_dir("table-one"), "table-one");
    for tau in ["10", "30", "600", "1800"] {
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with(&format!("τ = {tau} s: padsim")))
        );
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with(&format!("τ = {tau} s: note")))
        );
    }
    // Within the note's ±35 % on the totals (NOTES.md: 0.88, 0.94, 0.71, 1.03 × printed).
    for (s, col) in fig
        .series
        .iter()
        .filter(|s| s.label.contains("padsim"))
        .zip(padsim_spectra::reference::TABLE_I)
    {
        let total: f64 = s.label.rsplit(' ').next().unwrap().parse().unwrap();
        let r = total / col.total_millideg_per_hr;
        assert!((0.6..1.35).contains(&r), "{}: ratio {r}", s.label);
    }
}

#[test]
fn plot_command_writes_the_format_of_the_extension() {
    let dir = tmp_dir("command");
    let out = dir.join("bode.svg");
    let file = scenario_path("smoke.toml");
    let cli = Cli::try_parse_from([
        "padsim",
        "plot",
        "bode",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ])
    .unwrap();
    dispatch(cli).unwrap();
    assert!(
        svg_texts(&out)
            .iter()
            .any(|t| t.starts_with("Platform error"))
    );
    let bad = Cli::try_parse_from([
        "padsim",
        "plot",
        "bode",
        file.to_str().unwrap(),
        "-o",
        dir.join("bode.jpg").to_str().unwrap(),
    ])
    .unwrap();
    let e = dispatch(bad).unwrap_err();
    assert!(format!("{e:#}").contains(".png or .svg"), "{e:#}");
}

#[test]
fn run_writes_its_figures_unless_told_not_to() {
    let file = scenario_path("smoke.toml");
    let run = |dir: &Path, extra: &[&str]| {
        let mut args = vec![
            "padsim",
            "run",
            file.to_str().unwrap(),
            "--duration-s",
            "400",
            "-o",
            dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        dispatch(Cli::try_parse_from(args).unwrap()).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let dir = tmp_dir("run");
    let names = run(&dir, &[]);
    assert!(names.contains(&"delta-psd.png".to_string()), "{names:?}");
    assert!(
        names.contains(&"budget-gyro-drift-filter_tau_10s.png".to_string()),
        "{names:?}"
    );
    for n in names.iter().filter(|n| n.ends_with(".png")) {
        assert_eq!(png_size(&dir.join(n)), (800, 500), "{n}");
    }
    let quiet = tmp_dir("run-no-plots");
    assert_eq!(
        run(&quiet, &["--no-plots"]),
        ["report.json", "run-1-bare-floor.mcap", "run.mcap"]
    );
}

#[test]
fn a_nonlinear_design_gets_its_delta_psd_without_a_prediction_and_no_budget() {
    // A quantising vial: the run has no prediction, so neither has the figure.
    let mut spec = scenario("smoke.toml", Some(400.0)).runs().remove(0);
    let padsim_platforms::Design::MitLevelVial(p) = &mut spec.platform else {
        unreachable!("smoke.toml's platform")
    };
    p.vial.resolution_arcsec = 0.1;
    assert!(!padsim_testbench::is_linear(&spec));
    let dir = tmp_dir("nonlinear");
    plot::write_run_plots(&spec, None, &dir, &plot::RunPlotArgs { plots: true }).unwrap();
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["delta-psd.png"]);
    let (fig, _) = plot::delta_psd_figure(&spec, &smoke(), false).unwrap();
    assert!(fig.series.iter().all(|s| !s.label.contains("predicted")));
    assert!(fig.series.iter().any(|s| s.label.contains("run")));
}
