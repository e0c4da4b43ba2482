//! `padsim dump FILE`: a scenario as it will run, every default written out;
//! `padsim dump --expand FILE`: the runs a `[sweep]` expands into; `padsim dump --run ID FILE`:
//! one of them as a scenario of its own.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

/// Arguments of `padsim dump`.
#[derive(Debug, Args)]
pub struct DumpArgs {
    /// The scenario file (TOML).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// List the runs the scenario expands into (its `[sweep]`): index, run id, seed and each
    /// swept key's value, one run per line.
    #[arg(long, conflicts_with = "run")]
    pub expand: bool,
    /// Print expanded run ID (as `--expand` lists it) as a scenario of its own, every default
    /// written out (`padsim run` runs it alone).
    #[arg(long, value_name = "ID")]
    pub run: Option<String>,
}

/// Loads and checks the scenario (`padsim_scenario::load`) and prints it as TOML with every
/// key written, defaults included and table paths resolved (`padsim_scenario::dump`): the
/// file that reproduces the run whatever the defaults become. A scenario with a `[sweep]` is
/// many runs: `--expand` lists them, `--run ID` prints one.
///
/// # Errors
/// The scenario's one-line error; an unknown run id; a sweep dumped without `--expand` or
/// `--run`.
pub fn run(args: DumpArgs) -> Result<()> {
    let e = padsim_scenario::expand(&args.file)?;
    if args.expand {
        crate::output::print_stdout(&expansion_table(&e))?;
        return Ok(());
    }
    if let Some(id) = &args.run {
        let Some(r) = e.runs.iter().find(|r| &r.id == id) else {
            let mut m = format!(
                "{}: no run `{id}` (it expands into {} runs: `padsim dump --expand` lists them)",
                args.file.display(),
                e.runs.len()
            );
            if let Some(s) = padsim_scenario::suggest(id, e.runs.iter().map(|r| r.id.as_str())) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            bail!(m);
        };
        crate::output::print_stdout(&padsim_scenario::dump(&r.spec)?)?;
        return Ok(());
    }
    if e.swept {
        bail!(
            "{}: has a [sweep] ({} runs): `padsim dump --expand` lists them, `padsim dump --run ID` \
             prints one",
            args.file.display(),
            e.runs.len()
        );
    }
    crate::output::print_stdout(&padsim_scenario::dump(&e.runs[0].spec)?)?;
    Ok(())
}

/// The runs of an expansion as aligned columns: `index`, `id`, `seed`, then each swept key
/// (values in TOML's inline syntax).
pub fn expansion_table(e: &padsim_scenario::Expansion) -> String {
    let mut rows: Vec<Vec<String>> = vec![
        ["index", "id", "seed"]
            .iter()
            .map(|s| s.to_string())
            .chain(e.keys.iter().cloned())
            .collect(),
    ];
    for (i, r) in e.runs.iter().enumerate() {
        let mut row = vec![i.to_string(), r.id.clone(), r.spec.run.seed.to_string()];
        row.extend(e.keys.iter().map(|k| {
            r.values
                .iter()
                .find(|v| &v.key == k)
                .map(|v| v.value.to_inline())
                .unwrap_or_default()
        }));
        rows.push(row);
    }
    let cols = rows[0].len();
    let widths: Vec<usize> = (0..cols)
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for r in &rows {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(c, (v, w))| {
                if c + 1 == cols {
                    v.clone()
                } else {
                    format!("{v:<w$}")
                }
            })
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    out
}
