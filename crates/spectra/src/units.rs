//! The signal units the built-in models use, and the units padsim knows how to convert:
//! [`parse_unit`] and [`column_unit`] (a CSV header's unit) give a [`KnownUnit`] with its
//! [`Dimension`], so a signal and a model are compared only when they measure the same thing.

use crate::psd::SignalUnit;

/// Standard gravity, m/s² per g.
pub const G_M_PER_S2: f64 = 9.80665;
/// Radians per arcsecond (π / 648 000).
pub const RAD_PER_ARCSEC: f64 = std::f64::consts::PI / 648_000.0;

impl SignalUnit {
    /// A unit from its symbol, its SI symbol and how many SI units one of it is.
    pub fn new(symbol: &str, si_symbol: &str, si_per_unit: f64) -> Self {
        Self {
            symbol: symbol.to_string(),
            si_symbol: si_symbol.to_string(),
            si_per_unit,
        }
    }

    /// Acceleration in standard g (9.80665 m/s²).
    pub fn g() -> Self {
        Self::new("g", "m/s^2", G_M_PER_S2)
    }

    /// Acceleration in SI, m/s².
    pub fn m_per_s2() -> Self {
        Self::new("m/s^2", "m/s^2", 1.0)
    }

    /// Angle in arcseconds (4.848e-6 rad).
    pub fn arcsec() -> Self {
        Self::new("arcsec", "rad", RAD_PER_ARCSEC)
    }

    /// Angle in radians.
    pub fn rad() -> Self {
        Self::new("rad", "rad", 1.0)
    }
}

/// What a unit measures: two units can be converted into one another (and a signal compared
/// with a model) only if they have the same dimension.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// Acceleration (SI: m/s²).
    Acceleration,
    /// Angle (SI: rad).
    Angle,
    /// Angular rate (SI: rad/s).
    AngularRate,
    /// A pure number (`1`).
    Dimensionless,
    /// A unit padsim does not know: it matches only a unit spelt the same way.
    Unknown(String),
}

impl Dimension {
    /// The quantity's name, for messages ("an acceleration").
    pub fn describe(&self) -> String {
        match self {
            Dimension::Acceleration => "an acceleration".into(),
            Dimension::Angle => "an angle".into(),
            Dimension::AngularRate => "an angular rate".into(),
            Dimension::Dimensionless => "a pure number".into(),
            Dimension::Unknown(s) => format!("in unit `{s}` (unknown to padsim)"),
        }
    }
}

/// The units padsim converts: (spellings, SI symbol, SI per unit, dimension). The first
/// spelling is the canonical symbol.
const KNOWN_UNITS: &[(&[&str], &str, f64, DimKind)] = &[
    (
        &["m/s^2", "m/s2", "m/s²", "m_per_s2", "m_per_s^2", "mps2"],
        "m/s^2",
        1.0,
        DimKind::Acc,
    ),
    (
        &["mm/s^2", "mm/s2", "mm_per_s2"],
        "m/s^2",
        1e-3,
        DimKind::Acc,
    ),
    (
        &["um/s^2", "µm/s^2", "um/s2", "um_per_s2"],
        "m/s^2",
        1e-6,
        DimKind::Acc,
    ),
    (
        &["nm/s^2", "nm/s2", "nm_per_s2"],
        "m/s^2",
        1e-9,
        DimKind::Acc,
    ),
    (&["gal", "Gal"], "m/s^2", 1e-2, DimKind::Acc),
    (&["mgal", "mGal"], "m/s^2", 1e-5, DimKind::Acc),
    (&["g"], "m/s^2", G_M_PER_S2, DimKind::Acc),
    (&["mg", "milli_g"], "m/s^2", 1e-3 * G_M_PER_S2, DimKind::Acc),
    (
        &["ug", "µg", "μg", "micro_g", "microg"],
        "m/s^2",
        1e-6 * G_M_PER_S2,
        DimKind::Acc,
    ),
    (&["ng", "nano_g"], "m/s^2", 1e-9 * G_M_PER_S2, DimKind::Acc),
    (&["rad"], "rad", 1.0, DimKind::Angle),
    (&["mrad"], "rad", 1e-3, DimKind::Angle),
    (
        &["urad", "µrad", "μrad", "microrad"],
        "rad",
        1e-6,
        DimKind::Angle,
    ),
    (&["nrad", "nanorad"], "rad", 1e-9, DimKind::Angle),
    (
        &["deg"],
        "rad",
        std::f64::consts::PI / 180.0,
        DimKind::Angle,
    ),
    (&["arcmin"], "rad", RAD_PER_ARCSEC * 60.0, DimKind::Angle),
    (&["arcsec", "asec"], "rad", RAD_PER_ARCSEC, DimKind::Angle),
    (&["rad/s", "rad_per_s"], "rad/s", 1.0, DimKind::Rate),
    (
        &["deg/s", "deg_per_s"],
        "rad/s",
        std::f64::consts::PI / 180.0,
        DimKind::Rate,
    ),
    (
        &["deg/hr", "deg/h", "deg_per_hr", "deg_per_h"],
        "rad/s",
        std::f64::consts::PI / 180.0 / 3600.0,
        DimKind::Rate,
    ),
    (
        &["mdeg/hr", "millideg/hr", "mdeg_per_hr", "millideg_per_hr"],
        "rad/s",
        1e-3 * std::f64::consts::PI / 180.0 / 3600.0,
        DimKind::Rate,
    ),
    (
        &["arcsec/s", "arcsec_per_s"],
        "rad/s",
        RAD_PER_ARCSEC,
        DimKind::Rate,
    ),
    (&["1"], "1", 1.0, DimKind::One),
];

#[derive(Clone, Copy)]
enum DimKind {
    Acc,
    Angle,
    Rate,
    One,
}

/// A unit with its dimension: what [`parse_unit`] and [`column_unit`] return.
#[derive(Clone, Debug, PartialEq)]
pub struct KnownUnit {
    /// The unit (canonical symbol, SI symbol, SI per unit).
    pub unit: SignalUnit,
    /// What it measures.
    pub dimension: Dimension,
}

impl KnownUnit {
    /// The factor `x` such that a value in `self` times `x` is the value in `to`, if the two
    /// have the same dimension (an unknown unit converts only to itself, factor 1).
    pub fn factor_to(&self, to: &KnownUnit) -> Option<f64> {
        match (&self.dimension, &to.dimension) {
            (Dimension::Unknown(a), Dimension::Unknown(b)) => (a == b).then_some(1.0),
            (a, b) if a == b => Some(self.unit.si_per_unit / to.unit.si_per_unit),
            _ => None,
        }
    }
}

/// A unit from its symbol (`g`, `m/s^2`, `m_per_s2`, `ug`, `rad`, `urad`, `arcsec`, `deg`,
/// `rad/s`, `deg/hr`, `1`, …); a symbol padsim does not know gets [`Dimension::Unknown`], so it
/// compares equal only to itself. An empty or blank symbol is `None`.
pub fn parse_unit(symbol: &str) -> Option<KnownUnit> {
    let s = symbol.trim();
    if s.is_empty() {
        return None;
    }
    Some(known_unit(s).unwrap_or_else(|| KnownUnit {
        unit: SignalUnit::new(s, s, 1.0),
        dimension: Dimension::Unknown(s.to_string()),
    }))
}

fn known_unit(s: &str) -> Option<KnownUnit> {
    KNOWN_UNITS
        .iter()
        .find(|(names, ..)| names.contains(&s))
        .map(|(names, si, per, kind)| KnownUnit {
            unit: SignalUnit::new(names[0], si, *per),
            dimension: match kind {
                DimKind::Acc => Dimension::Acceleration,
                DimKind::Angle => Dimension::Angle,
                DimKind::Rate => Dimension::AngularRate,
                DimKind::One => Dimension::Dimensionless,
            },
        })
}

/// The units [`parse_unit`] converts, by canonical symbol (for messages).
pub fn known_unit_symbols() -> Vec<&'static str> {
    KNOWN_UNITS.iter().map(|(names, ..)| names[0]).collect()
}

/// The unit a CSV column header names: `name[unit]` (any unit), or a known unit as the
/// header's last `_`-separated words (`tilt_x_rad`, `accel_x_g`, `accel_z_m_per_s2`,
/// `rate_deg_per_hr`); `None` if it names none.
pub fn column_unit(header: &str) -> Option<KnownUnit> {
    let h = header.trim();
    if let Some(open) = h.rfind('[')
        && let Some(inner) = h[open + 1..].strip_suffix(']')
    {
        return parse_unit(inner);
    }
    let words: Vec<&str> = h.split('_').collect();
    // The longest known suffix of one to three words, with a name before it.
    for k in (1..=3.min(words.len().saturating_sub(1))).rev() {
        let suffix = words[words.len() - k..].join("_");
        if let Some(u) = known_unit(&suffix)
            && u.dimension != Dimension::Dimensionless
        {
            return Some(u);
        }
    }
    None
}

/// The dimension of a model's unit ([`SignalUnit::symbol`] parsed as by [`parse_unit`]).
pub fn unit_of(unit: &SignalUnit) -> KnownUnit {
    parse_unit(&unit.symbol).unwrap_or_else(|| KnownUnit {
        unit: unit.clone(),
        dimension: Dimension::Unknown(unit.symbol.clone()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_headers_name_their_units() {
        let u = |h: &str| column_unit(h).map(|k| k.unit.symbol);
        assert_eq!(u("tilt_x_rad").as_deref(), Some("rad"));
        assert_eq!(u("accel_x_g").as_deref(), Some("g"));
        assert_eq!(u("accel_z_m_per_s2").as_deref(), Some("m/s^2"));
        assert_eq!(u("rate_deg_per_hr").as_deref(), Some("deg/hr"));
        assert_eq!(u("accel_x[m/s^2]").as_deref(), Some("m/s^2"));
        assert_eq!(u("weinstock-accel[g]").as_deref(), Some("g"));
        assert_eq!(u("x[furlong]").as_deref(), Some("furlong"));
        assert_eq!(u("signal"), None);
        assert_eq!(u("g"), None, "a bare unit is a name, not a suffix");
        assert_eq!(u("channel_1"), None);
    }

    #[test]
    fn conversions_need_one_dimension() {
        let g = parse_unit("g").unwrap();
        let si = parse_unit("m/s2").unwrap();
        let ug = parse_unit("µg").unwrap();
        let rad = parse_unit("rad").unwrap();
        let arcsec = parse_unit("arcsec").unwrap();
        assert_eq!(g.factor_to(&si), Some(G_M_PER_S2));
        assert!((g.factor_to(&ug).unwrap() / 1e6 - 1.0).abs() < 1e-15);
        assert_eq!(g.factor_to(&rad), None);
        assert!((rad.factor_to(&arcsec).unwrap() - 206_264.806_247_096_36).abs() < 1e-6);
        let f = parse_unit("furlong").unwrap();
        assert_eq!(f.factor_to(&parse_unit("furlong").unwrap()), Some(1.0));
        assert_eq!(f.factor_to(&g), None);
        assert_eq!(parse_unit("  "), None);
        for s in known_unit_symbols() {
            assert_eq!(parse_unit(s).unwrap().unit.symbol, s);
        }
    }
}
