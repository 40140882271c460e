//! `stickslip merge SHARD... --out DIR`: join the tables of a sharded sweep into one
//! `sweep.csv`, in run order, and draw its plots.

use super::sweep::{Table, fingerprint_file, read_fingerprint, write_plots};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use stickslip_case::CaseError;

/// Join the CSV tables of `stickslip sweep --shard I/N` runs into DIR/sweep.csv.
///
/// Each argument is a shard's table or a folder, whose sweep-shard-*.csv files are
/// taken. The tables must vary the same keys and carry the same fingerprint (the
/// `.fingerprint` file `sweep` writes beside each: the same case, --set, --vary and
/// stickslip version). Rows are written in run order; a run in
/// more than one table is kept once (the first). Missing runs are reported. Then the
/// plots of `stickslip sweep` are drawn.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip merge out/map --out out/map\n  \
    stickslip merge a/sweep-shard-1-of-2.csv b/sweep-shard-2-of-2.csv --out out/map")]
pub struct Args {
    /// Shard tables, or folders holding sweep-shard-*.csv.
    #[arg(value_name = "SHARD", required = true)]
    pub inputs: Vec<PathBuf>,

    /// Folder for the merged sweep.csv and the plots (created if missing).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,

    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,

    /// No report on stdout; errors are still printed.
    #[arg(long, short)]
    pub quiet: bool,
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
    let mut fingerprint: Option<(String, &PathBuf)> = None;
    for file in &files {
        let Some(print) = read_fingerprint(file)? else {
            return Err(CaseError::Record {
                at: Box::new(stickslip_case::Location::file(file)),
                message: format!(
                    "no {} beside it, so it is not known which case, --set and --vary made \
                     its runs: not merged",
                    fingerprint_file(file).display()
                ),
            }
            .into());
        };
        match &fingerprint {
            None => fingerprint = Some((print, file)),
            Some((first, first_file)) if *first != print => {
                return Err(CaseError::Record {
                    at: Box::new(stickslip_case::Location::file(file)),
                    message: format!(
                        "its fingerprint {print} differs from {first} of {}: the shards were \
                         run with another case, --set, --vary or stickslip version (what \
                         changed is not known); not shards of one sweep",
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
                    if m.rows.iter().any(|r| r.0 == row.0) {
                        duplicates += 1;
                    } else {
                        m.rows.push(row);
                    }
                }
            }
        }
    }
    let mut table = merged.unwrap_or_default();
    table.rows.sort_by_key(|r| r.0);
    fs::create_dir_all(&args.out).map_err(|source| CaseError::Output {
        path: args.out.clone(),
        action: "create the output folder".into(),
        source,
    })?;
    let path = args.out.join("sweep.csv");
    if let Some((print, _)) = &fingerprint {
        let print_path = fingerprint_file(&path);
        fs::write(&print_path, format!("{print}\n")).map_err(|source| CaseError::Output {
            path: print_path.clone(),
            action: "write the sweep fingerprint".into(),
            source,
        })?;
    }
    write_whole(&path, &table.to_csv())?;
    let plot = if args.no_plots {
        None
    } else {
        write_plots(&table, &args.out, format!("{} merged tables", files.len()))?
    };
    if !args.quiet {
        let last = table.rows.last().map_or(0, |r| r.0 + 1);
        let missing: Vec<String> = (0..last)
            .filter(|i| table.rows.binary_search_by_key(i, |r| r.0).is_err())
            .map(|i| i.to_string())
            .collect();
        println!(
            "{} runs from {} tables ({duplicates} duplicates dropped); {}",
            table.rows.len(),
            files.len(),
            if missing.is_empty() {
                "no run missing up to the last".to_string()
            } else {
                format!("missing runs: {}", missing.join(", "))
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

/// Write `text` to `path` through a temporary file beside it, so that a reader never
/// sees half a table.
fn write_whole(path: &Path, text: &str) -> Result<(), CaseError> {
    let temp = path.with_extension("csv.partial");
    fs::write(&temp, text)
        .and_then(|()| fs::rename(&temp, path))
        .map_err(|source| CaseError::Output {
            path: path.to_path_buf(),
            action: "write the merged table".into(),
            source,
        })
}
