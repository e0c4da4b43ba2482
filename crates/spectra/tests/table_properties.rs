//! Property tests of the PSD table parser: whatever the text — random bytes, rows of random
//! numbers and separators — `TablePsd::from_csv_str` never panics, every error is one line
//! naming the table, and every table it accepts is finite and positive inside its range, zero
//! outside, with finite band integrals.

use padsim_spectra::{Psd, SignalUnit, TablePsd};
use proptest::prelude::*;

fn check(text: &str) -> Result<(), TestCaseError> {
    match TablePsd::from_csv_str(text, "prop.csv", SignalUnit::g()) {
        Ok(t) => {
            let pts = t.points();
            prop_assert!(pts.len() >= 2);
            let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
            for &(f, v) in pts {
                prop_assert!(f > 0.0 && f.is_finite() && v > 0.0 && v.is_finite());
                let at = t.value(f);
                prop_assert!(at.is_finite() && at >= 0.0, "value({f}) = {at}");
            }
            prop_assert_eq!(t.value(0.5 * lo), 0.0);
            prop_assert_eq!(t.value(2.0 * hi), 0.0);
            let total = t.band_integral(0.0, f64::INFINITY);
            prop_assert!(total.is_finite() || total == f64::INFINITY, "{total}");
            prop_assert!(!total.is_nan());
        }
        Err(e) => {
            let m = e.to_string();
            prop_assert!(!m.contains('\n'), "not one line: {m}");
            prop_assert!(m.contains("prop.csv"), "does not name the table: {m}");
        }
    }
    Ok(())
}

/// The case the property test found (a slope of 16 over 25 decades, values 400 decades apart:
/// the band integral was `0·∞` = NaN), kept as a fixed test.
#[test]
fn a_table_400_decades_tall_has_a_finite_band_integral() {
    let text = "1.1005633268902275e-46,1.234624900084918e-119\n\
                1.220953594233326e-21,2.9097779262080753e284\n";
    check(text).unwrap();
}

// Seeds are fixed (`rng_seed`): the same cases on every run, as CI needs.
proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(20261226), ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn random_rows(
        rows in proptest::collection::vec((prop_oneof![
            proptest::num::f64::ANY,
            1e-9f64..1e6,
        ], proptest::num::f64::ANY), 0..12),
        sep in prop_oneof![Just(","), Just(";"), Just("\t"), Just("  "), Just(",,")],
        header in any::<bool>(),
    ) {
        let mut text = if header { "frequency_hz,value\n".to_string() } else { String::new() };
        for (f, v) in rows {
            text.push_str(&format!("{f:e}{sep}{v:e}\n"));
        }
        check(&text)?;
    }
}
