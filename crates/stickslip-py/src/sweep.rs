//! Sweeps: a [`Plan`] of the study crate, its runs done on the workspace's worker
//! pool with the GIL released, each row handed back typed and as its `sweep.csv` line.

use crate::{case_error, limits_of, raise};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::Path;
use stickslip::resources::Estimate;
use stickslip_study::{CaseSource, Cell, Plan, PlanError, Row, Shard, Vary};

/// A [`PlanError`] as a Python exception: a case error as `CaseError`, the rest
/// (a key varied twice, too many runs, a bad shard) as `OptionError` on `vary`.
pub(crate) fn plan_error(py: Python<'_>, e: &PlanError) -> PyErr {
    match e {
        PlanError::Case(c) => case_error(py, c),
        other => raise(
            py,
            "OptionError",
            other.to_string(),
            &[("key", Some("vary".into()))],
        ),
    }
}

/// A sweep's plan: the native side of `stickslip.sweep`.
#[pyclass(module = "stickslip._stickslip", frozen, name = "NativePlan")]
pub struct NativePlan {
    plan: Plan,
}

/// A row as `(run, csv_line, cells)`, the cells typed: `int` run, a varied value as
/// a number or its text, numbers as `float` or `None`, flags as `bool` or `None`,
/// texts as `str` or `None`.
fn row_tuple<'py>(py: Python<'py>, row: &Row) -> PyResult<(usize, String, Bound<'py, PyList>)> {
    let cells = PyList::empty(py);
    for cell in row.cells() {
        match cell {
            Cell::Run(i) => cells.append(i)?,
            Cell::Value(v) => match v.number {
                Some(x) => cells.append(x)?,
                None => cells.append(&v.text)?,
            },
            Cell::Number(x) => cells.append(x)?,
            Cell::Flag(b) => cells.append(b)?,
            Cell::Text(t) => cells.append(t)?,
        }
    }
    Ok((row.run, row.csv_line(), cells))
}

#[pymethods]
impl NativePlan {
    /// The plan of the case file `path` (or of `text`, named `path`) with the
    /// overrides `sets` and the varied keys `vary`: `(key, values)` pairs, the values
    /// a list of TOML texts or one `START:STOP:N` / `V1,V2,...` text as `--vary` takes.
    #[new]
    #[pyo3(signature = (path, text, sets, vary))]
    fn new(
        py: Python<'_>,
        path: String,
        text: Option<String>,
        sets: Vec<String>,
        vary: Vec<(String, Vec<String>)>,
    ) -> PyResult<Self> {
        let source = match text {
            Some(t) => CaseSource::text(Path::new(&path), t),
            None => CaseSource::read(Path::new(&path)).map_err(|e| case_error(py, &e))?,
        };
        let base = crate::overrides(py, &sets)?;
        let vary = vary
            .into_iter()
            .map(|(key, values)| {
                let v = match values.as_slice() {
                    [spec] if spec.contains(':') => Vary::parse(&format!("{key}={spec}")),
                    _ => Vary::new(&key, values),
                };
                v.map_err(|e| {
                    raise(
                        py,
                        "OptionError",
                        format!("vary {key}: {e}"),
                        &[("key", Some(key.clone()))],
                    )
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let plan = py
            .detach(|| Plan::new(source, base, vary))
            .map_err(|e| plan_error(py, &e))?;
        Ok(Self { plan })
    }

    fn __len__(&self) -> usize {
        self.plan.len()
    }

    /// The table's column names: `run`, the varied keys, the metrics.
    fn header(&self) -> Vec<String> {
        self.plan.header()
    }

    /// The fingerprint of the sweep's definition (as `sweep.fingerprint`).
    fn fingerprint(&self) -> String {
        self.plan.fingerprint().to_string()
    }

    /// The values of run `index`, as texts.
    fn values(&self, py: Python<'_>, index: usize) -> PyResult<Vec<String>> {
        if index >= self.plan.len() {
            return Err(plan_error(
                py,
                &PlanError::NoSuchRun {
                    run: index,
                    len: self.plan.len(),
                },
            ));
        }
        Ok(self
            .plan
            .values(index)
            .into_iter()
            .map(str::to_string)
            .collect())
    }

    /// The runs of shard `index` of `count` (1-based, interleaved as `--shard I/N`).
    fn shard(&self, py: Python<'_>, index: usize, count: usize) -> PyResult<Vec<usize>> {
        let shard = Shard::new(index, count).map_err(|e| plan_error(py, &e))?;
        Ok(self.plan.shard(shard))
    }

    /// Refuse (`ResourceError`) `runs` done `parallel` at a time whose estimate
    /// exceeds the limits; every run's case is loaded and checked (`CaseError`).
    fn check(
        &self,
        py: Python<'_>,
        runs: Vec<usize>,
        parallel: usize,
        max_memory_bytes: f64,
        memory_source: String,
        max_time_s: f64,
    ) -> PyResult<()> {
        let estimates = py
            .detach(|| self.plan.estimates(&runs))
            .map_err(|e| plan_error(py, &e))?;
        let limits = limits_of(max_memory_bytes, memory_source, max_time_s);
        if let Some(total) = Estimate::combine(&estimates) {
            total
                .check(runs.len(), parallel, &limits)
                .map_err(|source| {
                    case_error(
                        py,
                        &stickslip_case::CaseError::Model {
                            at: Box::new(stickslip_case::Location::file(&self.plan.case().path)),
                            source,
                        },
                    )
                })?;
        }
        Ok(())
    }

    /// Do the runs `runs` on `jobs` threads (default: the cores), the GIL released;
    /// rows as `(run, csv_line, cells)` in the order of `runs`. A run that fails is a
    /// row with status `failed`, as in `sweep.csv`.
    #[pyo3(signature = (runs, jobs=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        runs: Vec<usize>,
        jobs: Option<usize>,
    ) -> PyResult<Vec<(usize, String, Bound<'py, PyList>)>> {
        if let Some(&bad) = runs.iter().find(|&&i| i >= self.plan.len()) {
            return Err(plan_error(
                py,
                &PlanError::NoSuchRun {
                    run: bad,
                    len: self.plan.len(),
                },
            ));
        }
        let (pool, _) = stickslip_study::thread_pool(jobs).map_err(|e| {
            raise(
                py,
                "OptionError",
                e.to_string(),
                &[("key", Some("jobs".into()))],
            )
        })?;
        let rows = std::sync::Mutex::new(Vec::with_capacity(runs.len()));
        py.detach(|| {
            stickslip_study::run_parallel(&self.plan, &pool, &runs, |row| {
                rows.lock().map(|mut r| r.push(row)).map_err(|_| ())
            })
        })
        .map_err(|()| raise(py, "StickslipError", "a sweep worker panicked".into(), &[]))?;
        let mut rows = rows.into_inner().unwrap_or_default();
        let order: std::collections::HashMap<usize, usize> =
            runs.iter().enumerate().map(|(k, &i)| (i, k)).collect();
        rows.sort_by_key(|r| order.get(&r.run).copied().unwrap_or(usize::MAX));
        rows.iter().map(|r| row_tuple(py, r)).collect()
    }
}
