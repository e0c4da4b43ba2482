//! `padsim paper [--json OUT]`: the note's quantitative results reproduced
//! (`padsim_testbench::paper`): one row per printed value — the note's value, padsim's
//! frequency-domain value, its time-domain value where a run applies, a verdict — and which
//! weighting gives which Table I. Prints Markdown (docs/paper.md holds the output); `--json`
//! writes the rows as an array.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use padsim_spectra::reference::TABLE_I;
use padsim_testbench::paper::{
    CONTRADICTORY_CELL, PaperRow, SECTIONS, Weighting, WeightingTable, table_i_weightings,
};
use rayon::prelude::*;

/// Arguments of `padsim paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Also write the rows as a JSON array of {id, source, paper, predicted, simulated, unit,
    /// verdict, note} to this file.
    #[arg(long, value_name = "OUT")]
    pub json: Option<PathBuf>,
}

/// Run `padsim paper`: the sections in parallel (rayon), then the tables.
pub fn run(a: PaperArgs) -> Result<()> {
    if let Some(p) = &a.json {
        crate::output::check_file_writable(p)?;
    }
    let started = std::time::Instant::now();
    let bar = crate::progress_bar(SECTIONS.len() as u64 + 1, "reproducing the note");
    let mut parts: Vec<Result<Vec<PaperRow>>> = SECTIONS
        .par_iter()
        .map(|s| {
            let t0 = std::time::Instant::now();
            let r = (s.compute)().with_context(|| format!("section `{}`", s.name));
            bar.inc(1);
            bar.suspend(|| eprintln!("{}: {:.1} s", s.name, t0.elapsed().as_secs_f64()));
            r
        })
        .collect();
    let weights = table_i_weightings().context("Table I weightings")?;
    bar.inc(1);
    bar.finish_and_clear();
    let rows: Vec<PaperRow> = parts
        .drain(..)
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .flatten()
        .collect();
    let wall_s = started.elapsed().as_secs_f64();
    print_rows(&rows);
    print_weightings(&weights);
    eprintln!(
        "{} rows in {wall_s:.1} s wall ({} sections in parallel)",
        rows.len(),
        SECTIONS.len()
    );
    if let Some(p) = &a.json {
        let text = serde_json::to_string_pretty(&rows).context("cannot serialise the rows")?;
        crate::output::write_atomic(p, text.as_bytes())?;
        eprintln!("rows written to {}", p.display());
    }
    Ok(())
}

/// A value with four significant digits (fixed point between 1e-3 and 1e5, else exponent).
fn sig4(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        format!("{:.*}", (3 - e).max(0) as usize, x)
    } else {
        format!("{x:.3e}")
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "–".into(), sig4)
}

/// A Markdown table cell: pipes escaped, no newlines.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn print_rows(rows: &[PaperRow]) {
    println!("| id | source | paper | predicted | simulated | unit | verdict | note |");
    println!("|---|---|---|---|---|---|---|---|");
    for r in rows {
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&r.id),
            cell(&r.source),
            opt(r.paper),
            opt(r.predicted),
            opt(r.simulated),
            cell(&r.unit),
            cell(&r.verdict),
            cell(&r.note)
        );
    }
}

fn print_weightings(t: &WeightingTable) {
    println!(
        "\n### Table I by weighting (millideg/hr; ratio to the printed cell in brackets)\n\n\
         Weightings of the Figure 22 reconstruction: {}; {}; {}. Cell marked * is the one \
         NOTES.md shows contradictory (band {}, tau = {} min).",
        Weighting::LinearModel.label(),
        Weighting::Eq76.label(),
        Weighting::Figure19Asymptotes.label(),
        CONTRADICTORY_CELL.0 + 1,
        CONTRADICTORY_CELL.1 / 60.0
    );
    for col in &TABLE_I {
        let tau = col.filter_time_constant_s;
        println!("\n**tau = {tau} s**\n");
        println!("| band (Hz) | Table I | linear model | eq. 76 | Figure 19 asymptotes |");
        println!("|---|---|---|---|---|");
        let cols: Vec<_> = Weighting::ALL
            .iter()
            .filter_map(|&w| t.column(w, tau))
            .collect();
        let Some(first) = cols.first() else { continue };
        for (i, c) in first.cells.iter().enumerate() {
            let mark = if (i, tau) == CONTRADICTORY_CELL {
                "*"
            } else {
                ""
            };
            print!(
                "| {:e}–{:e} | {}{mark} |",
                c.f_lo_hz,
                c.f_hi_hz,
                sig4(c.paper)
            );
            for w in &cols {
                let x = &w.cells[i];
                print!(" {} ({:.2}) |", sig4(x.value), x.ratio);
            }
            println!();
        }
        print!("| total (rss) | {} |", sig4(first.paper_total));
        for w in &cols {
            print!(" {} ({:.2}) |", sig4(w.total), w.total_ratio);
        }
        println!();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits() {
        assert_eq!(sig4(579.83), "579.8");
        assert_eq!(sig4(7.2921e-5), "7.292e-5");
        assert_eq!(sig4(0.0033333), "0.003333");
        assert_eq!(sig4(63_123.0), "63123");
        assert_eq!(sig4(-1.5), "-1.500");
        assert_eq!(sig4(0.0), "0");
        assert_eq!(cell("a|b"), "a\\|b");
    }
}
