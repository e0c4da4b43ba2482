//! Rules that every command's arguments follow, applied to the whole clap command tree by
//! [`harden`] (so a command added later follows them without a line of its own):
//!
//! - a negative number is a value (`--duration-s -10` is a negative duration, not an unknown
//!   option `-1`);
//! - every floating-point option must be a finite number, and one whose name ends in `-s` or
//!   `-hz` (units in names: a duration, a frequency) a positive one; the message names the
//!   option as typed, the value and what was expected;
//! - every unsigned integer option says it wants a whole number `>= 0`;
//! - a clap error is printed on one line ([`one_line_clap_error`]), with clap's tip if it has
//!   one (`a similar argument exists: '--rate-hz'`).

use std::any::TypeId;

use clap::builder::{TypedValueParser, ValueParser};

/// What a floating-point option's name says it holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FloatKind {
    Duration,
    Frequency,
    Any,
}

fn float_kind(long: &str) -> FloatKind {
    if long.ends_with("-s") {
        FloatKind::Duration
    } else if long.ends_with("-hz") {
        FloatKind::Frequency
    } else {
        FloatKind::Any
    }
}

/// Parse a float option's text: finite, and positive for a duration or a frequency.
///
/// # Errors
/// The message clap prints after `invalid value 'TEXT' for 'OPTION'`.
fn parse_float(text: &str, kind: FloatKind) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| "expected a number (e.g. 600, 0.01 or 1e-3)".to_string())?;
    if !v.is_finite() {
        return Err(format!(
            "not a finite number ({v}); expected a finite number"
        ));
    }
    let (what, unit) = match kind {
        FloatKind::Duration => ("duration", "seconds"),
        FloatKind::Frequency => ("frequency", "Hz"),
        FloatKind::Any => return Ok(v),
    };
    if v < 0.0 {
        return Err(format!(
            "a negative {what}; expected a positive number of {unit}"
        ));
    }
    if v == 0.0 {
        return Err(format!(
            "a zero {what}; expected a positive number of {unit}"
        ));
    }
    Ok(v)
}

fn parse_unsigned<T: std::str::FromStr>(text: &str) -> Result<T, String> {
    let t = text.trim();
    t.parse::<T>().map_err(|_| {
        if t.starts_with('-') && t[1..].parse::<f64>().is_ok() {
            "a negative number; expected a whole number >= 0".to_string()
        } else if t.parse::<f64>().is_ok() {
            "not a whole number (or too large); expected a whole number >= 0".to_string()
        } else {
            "expected a whole number >= 0".to_string()
        }
    })
}

fn harden_arg(a: clap::Arg) -> clap::Arg {
    if !a.get_action().takes_values() {
        return a;
    }
    let a = a.allow_negative_numbers(true);
    let id = a.get_value_parser().type_id();
    let long = a.get_long().unwrap_or_default().to_string();
    if id == TypeId::of::<f64>() {
        let kind = float_kind(&long);
        a.value_parser(ValueParser::new(
            clap::builder::StringValueParser::new().try_map(move |s: String| parse_float(&s, kind)),
        ))
    } else if id == TypeId::of::<u64>() {
        a.value_parser(ValueParser::new(
            clap::builder::StringValueParser::new().try_map(|s: String| parse_unsigned::<u64>(&s)),
        ))
    } else if id == TypeId::of::<usize>() {
        a.value_parser(ValueParser::new(
            clap::builder::StringValueParser::new()
                .try_map(|s: String| parse_unsigned::<usize>(&s)),
        ))
    } else {
        a
    }
}

/// `cmd` and every subcommand with the rules of the module doc.
pub fn harden(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(harden_arg)
        .mut_subcommands(|sub| harden(sub).allow_negative_numbers(true))
}

/// A clap error on one line: its first line, and the tip if it gives one; help and version
/// requests are returned as `None` (printed as clap prints them).
pub fn one_line_clap_error(e: &clap::Error) -> Option<String> {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        return None;
    }
    let text = e.render().to_string();
    let mut parts: Vec<String> = Vec::new();
    for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line.starts_with("Usage:") || line.starts_with("For more information") {
            break;
        }
        parts.push(line.to_string());
    }
    let mut s = parts.join("; ");
    if !s.starts_with("error:") {
        s = format!("error: {s}");
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_by_name() {
        assert_eq!(parse_float("-10", FloatKind::Any), Ok(-10.0));
        let e = parse_float("-10", FloatKind::Duration).unwrap_err();
        assert!(e.starts_with("a negative duration"), "{e}");
        assert!(
            parse_float("0", FloatKind::Frequency)
                .unwrap_err()
                .contains("zero frequency")
        );
        assert!(
            parse_float("nan", FloatKind::Any)
                .unwrap_err()
                .contains("not a finite")
        );
        assert!(
            parse_float("1e400", FloatKind::Duration)
                .unwrap_err()
                .contains("not a finite")
        );
        assert!(
            parse_float("ten", FloatKind::Any)
                .unwrap_err()
                .contains("expected a number")
        );
        assert_eq!(parse_float("1e-3", FloatKind::Duration), Ok(1e-3));
        assert!(
            parse_unsigned::<u64>("-1")
                .unwrap_err()
                .contains("negative")
        );
        assert!(
            parse_unsigned::<u64>("1.5")
                .unwrap_err()
                .contains("not a whole")
        );
    }
}
