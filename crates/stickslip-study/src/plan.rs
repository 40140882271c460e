//! The sweep plan: a case, the overrides of every run, and the varied keys with
//! their values. Run `i` is the `i`-th combination of the Cartesian product, the
//! first key changing slowest; shards are interleaved (`run % N == I - 1`).

use crate::fingerprint::{Fingerprint, Study, not_this_study, print_of};
use crate::range;
use crate::table::{Table, complete_len};
use rayon::prelude::*;
use std::io;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use stickslip::resources::Estimate;
use stickslip_case::{CaseError, KeyPath, LoadedCase, Override};

/// Most runs in one sweep (all shards): a million rows of `sweep.csv`, about 200 MB.
pub const MAX_RUNS: usize = 1_000_000;

/// A key to vary and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key in the notation of `--set` (`friction.dynamic_ratio`,
    /// `string[1].length_m`), as given.
    pub key: String,
    /// Its values, as TOML text (`0.5`, `pi`).
    pub values: Vec<String>,
}

impl Vary {
    /// `key` with `values`: a key path, and at least one value, none empty or given
    /// twice, at most [`range::MAX_VALUES`].
    pub fn new(key: &str, values: Vec<String>) -> Result<Self, String> {
        let key = key.trim();
        KeyPath::parse(key)?;
        let values: Vec<String> = values.iter().map(|v| v.trim().to_string()).collect();
        range::check_values(&values.join(","), &values)?;
        Ok(Self {
            key: key.to_string(),
            values,
        })
    }

    /// `KEY=START:STOP:N` or `KEY=V1,V2,...` (the notation of `--vary`).
    pub fn parse(arg: &str) -> Result<Self, String> {
        let (key, spec) = arg.split_once('=').ok_or(
            "expected KEY=START:STOP:N or KEY=V1,V2,..., e.g. friction.dynamic_ratio=0.5:1.0:6",
        )?;
        let key = key.trim();
        KeyPath::parse(key)?;
        Ok(Self {
            key: key.to_string(),
            values: range::parse_values(spec)?,
        })
    }
}

impl FromStr for Vary {
    type Err = String;
    fn from_str(arg: &str) -> Result<Self, String> {
        Self::parse(arg)
    }
}

/// One of `count` interleaved slices of a sweep's runs, `index` from 1 (`--shard
/// I/N`): the runs with `run % count == index - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1-based.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// Slice `index` of `count`, 1 ≤ `index` ≤ `count`.
    pub fn new(index: usize, count: usize) -> Result<Self, PlanError> {
        if index == 0 || index > count {
            return Err(PlanError::Shard { index, count });
        }
        Ok(Self { index, count })
    }

    /// The table file of this shard, `sweep-shard-I-of-N.csv`.
    pub fn table_name(self) -> String {
        format!("sweep-shard-{}-of-{}.csv", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;
    /// `I/N`.
    fn from_str(arg: &str) -> Result<Self, String> {
        let bad = || format!("`{arg}`: expected I/N with 1 ≤ I ≤ N, e.g. 3/8");
        let (i, n) = arg.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        Self::new(index, count).map_err(|_| bad())
    }
}

/// Why a plan cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The case, an override or a run's value is refused.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// A key is varied twice.
    #[error("the key {key} is varied twice (also as {first}); give all its values in one --vary")]
    KeyTwice {
        /// The key as given the second time.
        key: String,
        /// As given the first time.
        first: String,
    },
    /// The product has more than [`MAX_RUNS`] runs (or none).
    #[error(
        "the product of the values is {} runs; at most {MAX_RUNS} in one sweep: vary fewer \
         values, or split the study into several sweeps",
        counts.iter().map(usize::to_string).collect::<Vec<_>>().join(" × ")
    )]
    TooManyRuns {
        /// The number of values of each key.
        counts: Vec<usize>,
    },
    /// No key is varied.
    #[error("no key is varied: give at least one")]
    NothingVaried,
    /// A shard `index` of `count` that does not exist.
    #[error("shard {index}/{count}: expected I/N with 1 ≤ I ≤ N")]
    Shard {
        /// 1-based index.
        index: usize,
        /// Number of shards.
        count: usize,
    },
    /// A run index past the end of the plan.
    #[error("run {run}: the plan has {len} runs")]
    NoSuchRun {
        /// The index asked for.
        run: usize,
        /// Runs in the plan.
        len: usize,
    },
}

/// The case file of a plan: its path (for messages, and the folder a `survey_file`
/// is read from) and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSource {
    /// The file, as given.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
}

impl CaseSource {
    /// The case in the file `path`.
    pub fn read(path: &Path) -> Result<Self, CaseError> {
        Ok(Self::text(
            path,
            stickslip_case::read_text(path, "the case file")?,
        ))
    }

    /// A case given as text; `path` names it in messages.
    pub fn text(path: &Path, text: String) -> Self {
        Self {
            path: path.to_path_buf(),
            text,
        }
    }
}

/// A sweep: the runs of the Cartesian product of the varied keys' values.
///
/// Made by [`Plan::new`], which checks the keys, counts the runs and loads run 0
/// (for the [fingerprint](Plan::fingerprint)); every other run's case is checked by
/// [`Plan::estimates`] or when it is [run](crate::run).
#[derive(Debug, Clone)]
pub struct Plan {
    case: CaseSource,
    base: Vec<Override>,
    vary: Vec<Vary>,
    len: usize,
    fingerprint: String,
}

impl Plan {
    /// The plan of `case` with `base` applied to every run (`--set`, in order) and
    /// the keys of `vary` varied (the first slowest).
    pub fn new(case: CaseSource, base: Vec<Override>, vary: Vec<Vary>) -> Result<Self, PlanError> {
        if vary.is_empty() {
            return Err(PlanError::NothingVaried);
        }
        for (i, v) in vary.iter().enumerate() {
            let key = KeyPath::parse(&v.key).map_err(|reason| CaseError::BadOverride {
                arg: v.key.clone(),
                reason,
            })?;
            if let Some(w) = vary[..i]
                .iter()
                .find(|w| KeyPath::parse(&w.key).is_ok_and(|k| k == key))
            {
                return Err(PlanError::KeyTwice {
                    key: v.key.clone(),
                    first: w.key.clone(),
                });
            }
        }
        let len = vary
            .iter()
            .try_fold(1usize, |n, v| n.checked_mul(v.values.len()))
            .filter(|&n| (1..=MAX_RUNS).contains(&n))
            .ok_or_else(|| PlanError::TooManyRuns {
                counts: vary.iter().map(|v| v.values.len()).collect(),
            })?;
        let mut plan = Self {
            case,
            base,
            vary,
            len,
            fingerprint: String::new(),
        };
        plan.fingerprint = plan.compute_fingerprint()?;
        Ok(plan)
    }

    /// Runs in the plan (all shards).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never: a plan has at least one run.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The case file.
    pub fn case(&self) -> &CaseSource {
        &self.case
    }

    /// The varied keys and their values.
    pub fn vary(&self) -> &[Vary] {
        &self.vary
    }

    /// The varied keys, in order.
    pub fn keys(&self) -> Vec<String> {
        self.vary.iter().map(|v| v.key.clone()).collect()
    }

    /// The column names of the plan's table: `run`, the varied keys, then
    /// [`COLUMNS`](crate::COLUMNS).
    pub fn header(&self) -> Vec<String> {
        Table::columns(&self.keys())
    }

    /// The values of run `run` (first key slowest), as TOML text.
    ///
    /// # Panics
    /// If `run` ≥ [`len`](Plan::len).
    pub fn values(&self, run: usize) -> Vec<&str> {
        assert!(run < self.len, "run {run} of a plan of {} runs", self.len);
        let mut i = run;
        let mut out = vec![""; self.vary.len()];
        for (k, v) in self.vary.iter().enumerate().rev() {
            out[k] = &v.values[i % v.values.len()];
            i /= v.values.len();
        }
        out
    }

    /// The overrides of run `run`: the base overrides, then the varied keys' values
    /// (each named `KEY=VALUE (from --vary)` in messages).
    pub fn overrides(&self, run: usize) -> Result<Vec<Override>, PlanError> {
        self.check_run(run)?;
        let mut out = self.base.clone();
        for (v, value) in self.vary.iter().zip(self.values(run)) {
            let mut o = Override::from_str(&format!("{}={value}", v.key))?;
            o.arg = format!("{} (from --vary)", o.arg);
            out.push(o);
        }
        Ok(out)
    }

    /// The case of run `run`, loaded and validated.
    pub fn load(&self, run: usize) -> Result<LoadedCase, PlanError> {
        let overrides = self.overrides(run)?;
        Ok(stickslip_case::load_str(
            &self.case.path,
            self.case.text.clone(),
            &overrides,
        )?)
    }

    fn check_run(&self, run: usize) -> Result<(), PlanError> {
        if run < self.len {
            Ok(())
        } else {
            Err(PlanError::NoSuchRun { run, len: self.len })
        }
    }

    /// The runs of `shard`, in order.
    pub fn shard(&self, shard: Shard) -> Vec<usize> {
        (shard.index - 1..self.len).step_by(shard.count).collect()
    }

    /// The cost of each of `runs` (memory, cell updates), loading and validating each
    /// run's case: a bad value fails here, before anything is simulated. In parallel
    /// on the current rayon pool (inside `pool.install`, the caller's).
    pub fn estimates(&self, runs: &[usize]) -> Result<Vec<Estimate>, PlanError> {
        runs.par_iter()
            .map(|&i| {
                let c = self.load(i)?.case;
                Ok(Estimate::of(&c.model, &c.numerics, &c.run))
            })
            .collect()
    }

    /// The fingerprint of the plan's definition (see [`crate::fingerprint`]): the
    /// same for every shard.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// What is stored beside a new table of this plan.
    pub fn fingerprint_file(&self) -> Fingerprint {
        Fingerprint {
            print: self.fingerprint.clone(),
            runs: Some(self.len),
        }
    }

    /// The case is taken with the varied keys at their first values (run 0): the
    /// base's own values of those keys reach no run, and this case is valid whenever
    /// the sweep is.
    fn compute_fingerprint(&self) -> Result<String, PlanError> {
        let loaded = self.load(0)?;
        let spec = serde_json::to_value(&loaded.spec).map_err(|e| CaseError::Output {
            path: self.case.path.clone(),
            action: "fingerprint the case".into(),
            source: io::Error::other(e),
        })?;
        let definition = serde_json::json!({
            "case": spec,
            "vary": self.vary
                .iter()
                .map(|v| serde_json::json!({ "key": v.key, "values": v.values }))
                .collect::<Vec<_>>(),
            "version": env!("CARGO_PKG_VERSION"),
        });
        Ok(print_of(&definition))
    }

    /// The runs already done in an existing table of this plan: `table` is the text
    /// of the file at `path` (`None`: no file), `stored` the fingerprint beside it.
    /// An error if the table is of another sweep, or has rows and no fingerprint or
    /// another one; otherwise the runs done, the warnings about rows that are run
    /// again, and the text to write back when such rows (or a cut-off last line) are
    /// to be dropped from the file.
    pub fn resume(
        &self,
        path: &Path,
        table: Option<&str>,
        stored: Option<&Fingerprint>,
    ) -> Result<Resume, CaseError> {
        let Some(text) = table else {
            return Ok(Resume::default());
        };
        let keys = self.keys();
        let mut table = Table::parse(path, text)?;
        let output_error = |action: &str, why: String| CaseError::Output {
            path: path.to_path_buf(),
            action: format!("{action} the sweep table"),
            source: io::Error::new(io::ErrorKind::InvalidData, why),
        };
        if table.keys != keys && !text.trim().is_empty() {
            return Err(output_error(
                "resume",
                format!(
                    "its varied keys are {}, this sweep's {}; it is of another sweep: use \
                     another --out, or remove the file",
                    table.keys.join(", "),
                    keys.join(", ")
                ),
            ));
        }
        // A table with finished runs is resumed only by the sweep that made it: checked
        // before any row is dropped, so that another sweep's runs are never rewritten.
        if !table.rows.is_empty() {
            let stored = stored.map(|f| f.print.as_str());
            if stored != Some(self.fingerprint.as_str()) {
                return Err(self.other_sweep(path, stored));
            }
        }
        let mut done = Vec::with_capacity(table.rows.len());
        let mut warnings = Vec::new();
        let mut foreign = Vec::new();
        table.rows.retain(|row| {
            let have: Vec<&str> = row.values.iter().map(|v| v.text.as_str()).collect();
            let ok = row.run < self.len && have == self.values(row.run);
            if ok {
                done.push(row.run);
            } else {
                foreign.push(format!(
                    "run {} has the values {}, not this sweep's{}",
                    row.run,
                    have.join(", "),
                    if row.run < self.len {
                        format!(" {}", self.values(row.run).join(", "))
                    } else {
                        format!(" (it has {} runs)", self.len)
                    }
                ));
            }
            ok
        });
        for d in &table.defects {
            let what = match d.run {
                Some(r) if done.contains(&r) => "the first copy is kept",
                _ => "the run is done again",
            };
            warnings.push(format!(
                "{}, line {}: {}{}; {what}",
                path.display(),
                d.line,
                d.run.map_or(String::new(), |r| format!("run {r}: ")),
                d.why
            ));
        }
        for f in &foreign {
            warnings.push(format!("{}: {f}; the run is done again", path.display()));
        }
        let cut = complete_len(text) < text.len();
        if cut {
            warnings.push(format!(
                "{}: its last line is cut off (a run stopped while it was written); that \
                 run is done again",
                path.display()
            ));
        }
        // Keep the finished runs only: a cut-off last line or a corrupt row is run again.
        let rewrite =
            (cut || !table.defects.is_empty() || !foreign.is_empty()).then(|| table.to_csv());
        done.sort_unstable();
        Ok(Resume {
            done,
            warnings,
            rewrite,
        })
    }

    /// The error for a table whose fingerprint is `stored` (or none), not this plan's.
    fn other_sweep(&self, path: &Path, stored: Option<&str>) -> CaseError {
        not_this_study(path, stored, &self.fingerprint, &Study::SWEEP)
    }
}

/// What [`Plan::resume`] found in an existing table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Resume {
    /// The runs done, in order.
    pub done: Vec<usize>,
    /// Rows that are not kept and why, one line each (for the terminal).
    pub warnings: Vec<String>,
    /// The table's text without those rows, to write back; `None` when the file
    /// is to be kept as it is.
    pub rewrite: Option<String>,
}
