//! `stickslip merge SHARD... --out DIR`: join the tables of a sharded sweep into one
//! `sweep.csv`, in run order, and draw its plots.

use super::sweep::{read_fingerprint, write_plots};
use std::fs;
use std::io;
use std::path::PathBuf;
use stickslip_case::CaseError;
use stickslip_case::folder::{WorkFolder, write_atomic};
use stickslip_study::{Fingerprint, Table, complete_len, fingerprint_path};

/// Join the CSV tables of `stickslip sweep --shard I/N` runs into DIR/sweep.csv.
///
/// Each argument is a shard's table or a folder, whose sweep-shard-*.csv files are
/// taken. The tables must vary the same keys and carry the same fingerprint (the
/// `.fingerprint` file `sweep` writes beside each: the same case, --set, --vary and
/// stickslip version). Rows are written in run order; a run in
/// more than one table is kept once (the first). A corrupt row is refused (exit 2,
/// file and line named); missing runs are listed and the merge refused unless
/// --allow-missing is given. Then the plots of `stickslip sweep` are drawn.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip merge out/map --out out/map\n  \
    stickslip merge a/sweep-shard-1-of-2.csv b/sweep-shard-2-of-2.csv --out out/map")]
pub struct Args {
    /// Shard tables, or folders holding sweep-shard-*.csv.
    #[arg(value_name = "SHARD", required = true)]
    pub inputs: Vec<PathBuf>,

    #[command(flatten)]
    pub output: super::OutputArgs,

    /// Write the merged table even when runs of the sweep are missing (they are
    /// listed); without it an incomplete merge is refused.
    #[arg(long)]
    pub allow_missing: bool,

    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

/// The tables named by `inputs`: files as given, folders' sweep-shard-*.csv sorted.
fn table_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, CaseError> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let read = fs::read_dir(input).map_err(|source| CaseError::Read {
                path: input.clone(),
                what: "the shard folder",
                source,
            })?;
            let mut found: Vec<PathBuf> = read
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("sweep-shard-") && n.ends_with(".csv"))
                })
                .collect();
            if found.is_empty() {
                return Err(CaseError::Read {
                    path: input.clone(),
                    what: "the shard folder",
                    source: io::Error::new(
                        io::ErrorKind::NotFound,
                        "it holds no sweep-shard-*.csv",
                    ),
                });
            }
            found.sort();
            files.extend(found);
        } else {
            files.push(input.clone());
        }
    }
    Ok(files)
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let files = table_files(&args.inputs)?;
    let mut merged: Option<Table> = None;
    let mut duplicates = 0;
    let mut fingerprint: Option<(Fingerprint, &PathBuf)> = None;
    for file in &files {
        let Some(print) = read_fingerprint(file)? else {
            return Err(CaseError::Record {
                at: Box::new(stickslip_case::Location::file(file)),
                message: format!(
                    "no {} beside it, so it is not known which case, --set and --vary made \
                     its runs: not merged",
                    fingerprint_path(file).display()
                ),
            }
            .into());
        };
        match &fingerprint {
            None => fingerprint = Some((print, file)),
            Some((first, first_file)) if first.print != print.print => {
                return Err(CaseError::Record {
                    at: Box::new(stickslip_case::Location::file(file)),
                    message: format!(
                        "its fingerprint {} differs from {} of {}: the shards were \
                         run with another case, --set, --vary or stickslip version (what \
                         changed is not known); not shards of one sweep",
                        print.print,
                        first.print,
                        first_file.display()
                    ),
                }
                .into());
            }
            Some(_) => {}
        }
        let text = fs::read_to_string(file).map_err(|source| CaseError::Read {
            path: file.clone(),
            what: "the shard table",
            source,
        })?;
        let table = Table::parse(file, &text)?;
        if let Some(d) = table.defects.first() {
            // A corrupt row is never taken as done, nor silently left out.
            return Err(CaseError::Record {
                at: Box::new(stickslip_case::Location::file_line(file.clone(), d.line)),
                message: format!(
                    "{}{}; not a finished run ({} such rows in this table): rerun the \
                     shard's `stickslip sweep` command, which does such runs again",
                    d.run.map_or(String::new(), |r| format!("run {r}: ")),
                    d.why,
                    table.defects.len()
                ),
            }
            .into());
        }
        if complete_len(&text) < text.len() {
            eprintln!(
                "warning: {}: its last line is cut off (a run stopped while it was \
                 written); that run counts as missing",
                file.display()
            );
        }
        match &mut merged {
            None => merged = Some(table),
            Some(m) => {
                if m.keys != table.keys {
                    return Err(CaseError::Record {
                        at: Box::new(stickslip_case::Location::file(file)),
                        message: format!(
                            "varies {}, the tables before it {}: not shards of one sweep",
                            table.keys.join(", "),
                            m.keys.join(", ")
                        ),
                    }
                    .into());
                }
                for row in table.rows {
                    if m.rows.iter().any(|r| r.run == row.run) {
                        duplicates += 1;
                    } else {
                        m.rows.push(row);
                    }
                }
            }
        }
    }
    let mut table = merged.unwrap_or_default();
    // A sweep.csv already in --out (not given as an input) is kept: its runs join the
    // merge when it is of the same sweep, and a table of another sweep is refused,
    // never replaced.
    let existing = args.output.out.join("sweep.csv");
    if existing.is_file() && !files.iter().any(|f| same_file(f, &existing)) {
        let theirs = read_fingerprint(&existing)?.map(|f| f.print);
        let ours = fingerprint.as_ref().map(|(f, _)| f.print.clone());
        let text = fs::read_to_string(&existing).map_err(|source| CaseError::Read {
            path: existing.clone(),
            what: "the sweep table in --out",
            source,
        })?;
        let old = Table::parse(&existing, &text)?;
        if !old.rows.is_empty() || !old.defects.is_empty() {
            if theirs != ours || old.keys != table.keys {
                return Err(CaseError::Record {
                    at: Box::new(stickslip_case::Location::file(&existing)),
                    message: "--out already holds the table of another sweep (another \
                              fingerprint or other varied keys); it is not replaced: give \
                              another --out"
                        .into(),
                }
                .into());
            }
            if let Some(d) = old.defects.first() {
                return Err(CaseError::Record {
                    at: Box::new(stickslip_case::Location::file_line(
                        existing.clone(),
                        d.line,
                    )),
                    message: format!("{}; not a finished run: not merged over", d.why),
                }
                .into());
            }
            for row in old.rows {
                if !table.rows.iter().any(|r| r.run == row.run) {
                    table.rows.push(row);
                }
            }
        }
    }
    table.rows.sort_by_key(|r| r.run);
    let total = fingerprint.as_ref().and_then(|(f, _)| f.runs);
    let Some(total) = total else {
        return Err(CaseError::Record {
            at: Box::new(stickslip_case::Location::file(
                fingerprint.map_or_else(|| files[0].clone(), |(_, f)| fingerprint_path(f)),
            )),
            message: "it does not say how many runs the sweep has (written by an older \
                      stickslip), so missing runs cannot be told: rerun the shards"
                .into(),
        }
        .into());
    };
    let missing: Vec<usize> = (0..total)
        .filter(|i| table.rows.binary_search_by_key(i, |r| r.run).is_err())
        .collect();
    if !missing.is_empty() && !args.allow_missing {
        return Err(CaseError::Record {
            at: Box::new(stickslip_case::Location::file(&files[0])),
            message: format!(
                "the tables hold {} of the sweep's {total} runs; missing: {}. Run the \
                 shards that hold them (again: `stickslip sweep ... --shard I/N` resumes), \
                 or merge anyway with --allow-missing",
                table.rows.len(),
                runs_text(&missing)
            ),
        }
        .into());
    }
    let folder = WorkFolder::open(&args.output.out, "sweep", &[])?;
    let path = folder.claim("sweep.csv")?;
    if let Some((print, _)) = &fingerprint {
        let print_path = fingerprint_path(&path);
        let name = print_path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        folder.write(&name, print.text().as_bytes())?;
    }
    write_atomic(&path, table.to_csv().as_bytes())?;
    let plot = if args.no_plots {
        None
    } else {
        write_plots(&table, &folder, format!("{} merged tables", files.len()))?
    };
    if !missing.is_empty() {
        eprintln!(
            "warning: {} of {total} runs missing (--allow-missing): {}",
            missing.len(),
            runs_text(&missing)
        );
    }
    if !args.output.quiet {
        println!(
            "{} of {total} runs from {} tables ({duplicates} duplicates dropped); {}",
            table.rows.len(),
            files.len(),
            if missing.is_empty() {
                "no run missing".to_string()
            } else {
                format!("{} missing", missing.len())
            }
        );
        println!(
            "wrote {}{}",
            path.display(),
            plot.map_or(String::new(), |p| format!(", {}", p.display()))
        );
    }
    Ok(())
}

/// Do `a` and `b` name the same file?
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Run numbers as ranges: `0-3, 7, 9-10`.
fn runs_text(runs: &[usize]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        let mut j = i;
        while j + 1 < runs.len() && runs[j + 1] == runs[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            runs[i].to_string()
        } else {
            format!("{}-{}", runs[i], runs[j])
        });
        i = j + 1;
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    #[test]
    fn runs_read_as_ranges() {
        assert_eq!(super::runs_text(&[0, 1, 2, 3, 7, 9, 10]), "0-3, 7, 9-10");
        assert_eq!(super::runs_text(&[5]), "5");
    }
}
