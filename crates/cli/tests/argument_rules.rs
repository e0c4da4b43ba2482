//! The argument rules hold for every option of every command, read from the command tree
//! itself (so a command added later is checked without a line here): a negative number is a
//! value, a duration (`…-s`) or frequency (`…-hz`) must be positive, an integer whole and
//! `>= 0`, and each error is one line naming the option.

use std::any::TypeId;

use padsim_cli::Cli;
use padsim_cli::args::one_line_clap_error;

/// Every (command path, long option, value type) of the tree that takes a number.
fn numeric_options() -> Vec<(Vec<String>, String, &'static str)> {
    fn walk(
        cmd: &clap::Command,
        path: &mut Vec<String>,
        out: &mut Vec<(Vec<String>, String, &'static str)>,
    ) {
        for a in cmd.get_arguments() {
            let Some(long) = a.get_long() else { continue };
            if !a.get_action().takes_values() {
                continue;
            }
            let kind = if long.ends_with("-s") || long.ends_with("-hz") {
                "positive"
            } else {
                "any"
            };
            if a.get_value_parser().type_id() == TypeId::of::<f64>() {
                out.push((path.clone(), long.to_string(), kind));
            } else if a.get_value_parser().type_id() == TypeId::of::<u64>()
                || a.get_value_parser().type_id() == TypeId::of::<usize>()
            {
                out.push((path.clone(), long.to_string(), "unsigned"));
            }
        }
        for sub in cmd.get_subcommands() {
            path.push(sub.get_name().to_string());
            walk(sub, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    walk(&Cli::hardened(), &mut Vec::new(), &mut out);
    out
}

fn error_of(argv: &[String]) -> Option<String> {
    let e = Cli::try_parse_args(argv.iter().cloned()).err()?;
    one_line_clap_error(&e)
}

#[test]
fn every_numeric_option_refuses_nonsense_by_name() {
    let opts = numeric_options();
    assert!(opts.len() >= 10, "{opts:?}");
    for (path, long, kind) in &opts {
        let argv = |v: &str| -> Vec<String> {
            let mut a = vec!["padsim".to_string()];
            a.extend(path.iter().cloned());
            a.push(format!("--{long}"));
            a.push(v.to_string());
            a
        };
        let named = format!("'--{long} ");
        let cases: &[(&str, &str)] = match *kind {
            "positive" => &[
                ("-10", "a negative"),
                ("0", "a zero"),
                ("nan", "not a finite"),
                ("x", "expected a number"),
            ],
            "unsigned" => &[
                ("-1", "a negative number"),
                ("1.5", "not a whole number"),
                ("x", "expected a whole number"),
            ],
            _ => &[
                ("nan", "not a finite"),
                ("inf", "not a finite"),
                ("x", "expected a number"),
            ],
        };
        for (v, says) in cases {
            let e =
                error_of(&argv(v)).unwrap_or_else(|| panic!("{path:?} --{long} {v} was accepted"));
            assert!(!e.contains('\n'), "{e}");
            assert!(
                e.contains(&named) && e.contains(says),
                "{path:?} --{long} {v}: {e}"
            );
        }
        if *kind == "any" {
            // A negative value is a value, not an option.
            if let Some(e) = error_of(&argv("-10")) {
                assert!(
                    !e.contains("unexpected argument"),
                    "{path:?} --{long} -10: {e}"
                );
            }
        }
    }
}
