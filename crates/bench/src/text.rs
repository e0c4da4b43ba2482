//! Plain-text and Markdown tables, and numbers in a few significant digits.

/// `x` in `digits` significant digits: fixed notation from 1e-3 to 1e5, scientific outside.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A signed relative change in per cent, `+1.23 %`.
pub fn percent(change: f64, base: f64) -> String {
    if base == 0.0 {
        return if change == 0.0 {
            "0 %".into()
        } else {
            "inf %".into()
        };
    }
    format!("{:+.3} %", 100.0 * change / base.abs())
}

/// A plain-text table: the first column left-aligned, the others right-aligned, two spaces
/// between columns.
pub fn plain(headers: &[String], rows: &[Vec<String>]) -> String {
    let n = headers.len();
    let mut width: Vec<usize> = headers.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut s = String::new();
        for (i, c) in cells.iter().enumerate().take(n) {
            let pad = width[i].saturating_sub(c.chars().count());
            if i > 0 {
                s.push_str("  ");
            }
            if i == 0 {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(headers);
    for r in rows {
        out.push_str(&line(r));
    }
    out
}

/// A Markdown table (the first column left-aligned, the others right-aligned).
pub fn markdown(headers: &[String], rows: &[Vec<String>]) -> String {
    let esc = |c: &str| c.replace('|', "\\|");
    let mut out = format!(
        "| {} |\n",
        headers
            .iter()
            .map(|h| esc(h))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    out.push_str(&format!(
        "|{}|\n",
        (0..headers.len())
            .map(|i| if i == 0 { "---" } else { "---:" })
            .collect::<Vec<_>>()
            .join("|")
    ));
    for r in rows {
        out.push_str(&format!(
            "| {} |\n",
            r.iter().map(|c| esc(c)).collect::<Vec<_>>().join(" | ")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(44.6147, 4), "44.61");
        assert_eq!(sig(0.78881, 3), "0.789");
        assert_eq!(sig(1234.6, 4), "1235");
        assert_eq!(sig(2.5e-5, 3), "2.50e-5");
        assert_eq!(sig(-3.0, 2), "-3.0");
        assert_eq!(sig(0.0, 4), "0");
    }

    #[test]
    fn tables_align() {
        let h = vec!["a".to_string(), "bb".to_string()];
        let rows = vec![vec!["xyz".to_string(), "1".to_string()]];
        assert_eq!(plain(&h, &rows), "a    bb\nxyz   1\n");
        assert_eq!(markdown(&h, &rows), "| a | bb |\n|---|---:|\n| xyz | 1 |\n");
    }
}
