//! `padsim paper`'s library side (`padsim_testbench::paper`): which weighting of the Figure 22
//! reconstruction gives which Table I, and the rows of the sections quick enough for a test.

use padsim_spectra::reference::TABLE_I;
use padsim_testbench::paper::{
    CONTRADICTORY_CELL, PaperRow, Weighting, coning, dead_zone, mit, table_i_weightings,
};

/// The Table I cell NOTES.md shows contradictory: the 1e-4–1e-3 Hz band at τ = 10 min (its 11.2
/// and the 30-min cell's 3.6 cannot both come from one spectrum through a first-order filter).
const CONTRADICTORY: (usize, f64) = (2, 600.0);

#[test]
fn figure19_asymptotes_give_table_i_to_20_percent_but_the_contradictory_cell() {
    assert_eq!(CONTRADICTORY_CELL, CONTRADICTORY);
    let t = table_i_weightings().unwrap();
    for w in Weighting::ALL {
        for col in &TABLE_I {
            let tau = col.filter_time_constant_s;
            let c = t.column(w, tau).unwrap();
            let ratios: Vec<String> = c.cells.iter().map(|x| format!("{:.2}", x.ratio)).collect();
            println!(
                "{:<60} tau {tau:>6} s: cells {} total {:.2} ({:.3})",
                w.label(),
                ratios.join(" "),
                c.total,
                c.total_ratio
            );
            // Every weighting's totals within ±35 % of 51, 28, 12.7, 6.1.
            assert!(
                (c.total_ratio - 1.0).abs() <= 0.35,
                "{w:?}, tau {tau}: total ratio {}",
                c.total_ratio
            );
            if w == Weighting::Figure19Asymptotes {
                for (i, x) in c.cells.iter().enumerate() {
                    if (i, tau) == CONTRADICTORY {
                        // The contradictory cell is the one the reconstruction cannot follow.
                        assert!((x.ratio - 1.0).abs() > 0.2, "{x:?}");
                    } else {
                        assert!(
                            (x.ratio - 1.0).abs() <= 0.2,
                            "tau {tau}, band {}–{} Hz: ratio {}",
                            x.f_lo_hz,
                            x.f_hi_hz,
                            x.ratio
                        );
                    }
                }
            }
        }
    }
}

/// Every row of a section: values finite, a verdict that is not a mismatch, and a simulated
/// value wherever a prediction and a run were both meant.
fn check(rows: &[PaperRow]) {
    for r in rows {
        println!(
            "{}: paper {:?} predicted {:?} simulated {:?} {} — {}",
            r.id, r.paper, r.predicted, r.simulated, r.unit, r.verdict
        );
        for v in [r.paper, r.predicted, r.simulated].into_iter().flatten() {
            assert!(v.is_finite(), "{}: {v}", r.id);
        }
        assert!(!r.verdict.is_empty() && !r.note.is_empty(), "{}", r.id);
        assert!(!r.verdict.contains("differs"), "{}: {}", r.id, r.verdict);
    }
}

#[test]
fn dead_zone_rows_match_eqs_46_to_49() {
    let rows = dead_zone::rows().unwrap();
    assert_eq!(rows.len(), 4);
    check(&rows);
    assert!(rows[1].verdict.starts_with("misprint in the note"));
}

#[test]
fn coning_rows_match_eqs_22_32_33() {
    let rows = coning::rows().unwrap();
    check(&rows);
    assert!(rows.iter().any(|r| r.id == "fig17/airborne/f-1e3hz"));
}

#[test]
fn mit_rows_match_notes() {
    let rows = mit::rows().unwrap();
    check(&rows);
    let peak = rows.iter().find(|r| r.id == "mit/peak").unwrap();
    assert!((peak.predicted.unwrap() - 1.373).abs() < 1.5e-3);
}
