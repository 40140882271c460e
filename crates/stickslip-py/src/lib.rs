//! # stickslip-py: the Python package's native module
//!
//! `stickslip._stickslip`, built by maturin into the `stickslip` Python package
//! (`python/stickslip`). A thin layer between Python and the libraries: a case is
//! read by [`stickslip_case`] with the same `KEY=VALUE` overrides as the command
//! line's `--set`, run by the core's time loop, analysed by [`stickslip::Metrics`]
//! and [`stickslip::Analysis`], swept and fitted by the study and fit crates. Arrays
//! go out as numpy arrays; structured results as the JSON that `summary.json` and
//! `fit.json` hold, which the Python side turns into dicts. There is no physics here.
//!
//! Every run releases the GIL (`Python::detach`), so Python threads (and Dask's
//! threaded workers) run cases side by side. Errors become the Python exceptions of
//! `stickslip.errors`, carrying the file, line and key path of the command line's
//! message.
#![warn(missing_docs)]

mod sweep;

use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use stickslip::frequency::Response;
use stickslip::resources::{Estimate, Limits};
use stickslip::view::{RunView, rpm};
use stickslip::{Analysis, Metrics, RPM, Trend};
use stickslip_case::record::{ExplicitUnits, RecordFormat};
use stickslip_case::{CaseError, LoadedCase, Location, Override};
use stickslip_fit::{
    DriveMode, FitError, Problem, ProblemSettings, SearchSettings, default_parameters,
};

/// Raise the exception class `name` of `stickslip.errors` with `message` and the
/// attributes `attrs`.
pub(crate) fn raise(
    py: Python<'_>,
    name: &str,
    message: String,
    attrs: &[(&str, Option<String>)],
) -> PyErr {
    let class = match py.import("stickslip.errors").and_then(|m| m.getattr(name)) {
        Ok(c) => c,
        Err(e) => return e,
    };
    match class.call1((message,)) {
        Ok(err) => {
            for (k, v) in attrs {
                if let Err(e) = err.setattr(*k, v.clone()) {
                    return e;
                }
            }
            PyErr::from_value(err)
        }
        Err(e) => e,
    }
}

/// The file, line and key of a case error.
fn case_error_parts(e: &CaseError) -> (Option<String>, Option<String>, Option<String>) {
    let place = |at: &Location| match at {
        Location::File { path, line, .. } => (
            Some(path.display().to_string()),
            line.map(|l| l.to_string()),
        ),
        Location::Override { .. } => (None, None),
    };
    match e {
        CaseError::Read { path, .. } | CaseError::Output { path, .. } => {
            (Some(path.display().to_string()), None, None)
        }
        CaseError::Syntax { at, .. }
        | CaseError::Survey { at, .. }
        | CaseError::Record { at, .. } => {
            let (f, l) = place(at);
            (f, l, None)
        }
        CaseError::Schema { at, key, .. } => {
            let (f, l) = place(at);
            (f, l, Some(key.clone()))
        }
        CaseError::BadOverride { arg, .. } => (
            None,
            None,
            arg.split_once('=').map(|(k, _)| k.trim().to_string()),
        ),
        CaseError::Model { at, source } => {
            let (f, l) = place(at);
            (f, l, source.key().map(|k| k.to_string()))
        }
    }
}

/// A [`CaseError`] as `stickslip.errors.CaseError` (or `ResourceError` for a run
/// refused on its estimate).
pub(crate) fn case_error(py: Python<'_>, e: &CaseError) -> PyErr {
    let (file, line, key) = case_error_parts(e);
    let class = match e {
        CaseError::Model {
            source: stickslip::ModelError::TooLarge { .. },
            ..
        } => "ResourceError",
        CaseError::Read { .. } | CaseError::Output { .. } => "StickslipIOError",
        _ => "CaseError",
    };
    raise(
        py,
        class,
        python_words(&e.to_string()),
        &[("file", file), ("line", line), ("key", key)],
    )
}

/// The command line's option names in a message (`--max-memory`, `--time-column`) as
/// the Python keyword arguments (`max_memory=`, `time_column=`); `--set` stays, as the
/// place an override came from.
fn python_words(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(i) = rest.find("--") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let end = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        let name = &after[..end];
        if name.is_empty() || name == "set" || name.starts_with('-') {
            out.push_str("--");
            rest = after;
        } else {
            out.push_str(&name.replace('-', "_"));
            out.push('=');
            rest = &after[end..];
        }
    }
    out.push_str(rest);
    out
}

/// The limits a Python call gave (the Python side works out the defaults).
pub(crate) fn limits_of(max_memory_bytes: f64, memory_source: String, max_time_s: f64) -> Limits {
    Limits {
        max_memory_bytes,
        memory_source,
        max_time_s,
    }
}

/// Overrides from `KEY=VALUE` texts (the Python side formats the values as TOML).
pub(crate) fn overrides(py: Python<'_>, sets: &[String]) -> PyResult<Vec<Override>> {
    sets.iter()
        .map(|s| s.parse::<Override>().map_err(|e| case_error(py, &e)))
        .collect()
}

/// A case read and validated: the native side of `stickslip.Case`.
#[pyclass(module = "stickslip._stickslip", frozen, name = "NativeCase")]
pub struct NativeCase {
    loaded: LoadedCase,
    sets: Vec<String>,
}

/// Rows of a depth profile (one per snapshot) as a 2-D array.
fn rows_2d<'py>(py: Python<'py>, rows: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, 0], false));
    }
    PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Set each `(name, column)` of `columns` in `d` as a numpy array.
fn set_arrays<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    columns: impl IntoIterator<Item = (&'static str, Vec<f64>)>,
) -> PyResult<()> {
    for (name, column) in columns {
        d.set_item(name, column.into_pyarray(py))?;
    }
    Ok(())
}

/// The trend's columns, named and in the units of `trend.csv`, with the axial ones of
/// a coupled run.
fn trend_dict<'py>(
    py: Python<'py>,
    t: &Trend,
    axial: Option<&stickslip::output::AxialTrend>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    set_arrays(py, &d, stickslip::view::trend_columns(t))?;
    if let Some(a) = axial {
        set_arrays(py, &d, stickslip::view::axial_columns(a))?;
    }
    Ok(d)
}

#[pymethods]
impl NativeCase {
    /// Read the case file at `path` with the `KEY=VALUE` overrides `sets`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf, sets: Vec<String>) -> PyResult<Self> {
        let ov = overrides(py, &sets)?;
        let loaded = stickslip_case::load(&path, &ov).map_err(|e| case_error(py, &e))?;
        Ok(Self { loaded, sets })
    }

    /// Read a case from its TOML text; `name` names it in messages, and a survey file
    /// it names is looked for beside `name`.
    #[staticmethod]
    fn load_text(py: Python<'_>, name: &str, text: String, sets: Vec<String>) -> PyResult<Self> {
        let ov = overrides(py, &sets)?;
        let loaded =
            stickslip_case::load_str(Path::new(name), text, &ov).map_err(|e| case_error(py, &e))?;
        Ok(Self { loaded, sets })
    }

    /// The case's title.
    #[getter]
    fn title(&self) -> String {
        self.loaded.spec.title.clone()
    }

    /// The case file's path.
    #[getter]
    fn path(&self) -> String {
        self.loaded.path.display().to_string()
    }

    /// The overrides applied, as `KEY=VALUE` texts.
    #[getter]
    fn sets(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The case as resolved (overrides applied, a survey file read in), as JSON.
    fn spec_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.loaded.spec).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The estimate of one run: `(cells, steps, memory_bytes, time_s)`.
    fn estimate(&self) -> (usize, f64, f64, f64) {
        let c = &self.loaded.case;
        let settings = c.run.with_default_snapshots();
        let e = Estimate::of(&c.model, &c.numerics, &settings);
        (e.cells, e.steps, e.memory_bytes, e.time_s)
    }

    /// Run the case, the GIL released. Refused with `ResourceError` (before anything
    /// is allocated) when its estimate exceeds `max_memory_bytes` or `max_time_s`.
    /// Returns a dict: `trend` (the columns of `trend.csv` as arrays), `overview`
    /// (a thinned whole-run trend for a run longer than the trend buffers, else
    /// `None`), `profiles` (`time_s`, `md_m`, `torque_nm`, `speed_rpm`, one row per
    /// snapshot), `setpoint_rpm` at the trend times, `stats`, `metrics_json` (`None`
    /// when the trend is too short for metrics), `break_off_nm` (at `md_m`).
    #[pyo3(signature = (max_memory_bytes, memory_source, max_time_s, progress=None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        max_memory_bytes: f64,
        memory_source: String,
        max_time_s: f64,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.loaded.case;
        let settings = c.run.with_default_snapshots();
        let limits = limits_of(max_memory_bytes, memory_source, max_time_s);
        Estimate::of(&c.model, &c.numerics, &settings)
            .check(1, 1, &limits)
            .map_err(|source| {
                case_error(
                    py,
                    &CaseError::Model {
                        at: Box::new(Location::file(&self.loaded.path)),
                        source,
                    },
                )
            })?;
        // Python is called at the progress reports (about 200 a run, the GIL held only
        // then): the callback with the fraction done, and a check for Ctrl-C. An
        // exception of either stops the run there and is raised, as Python raises a
        // callback's; a Ctrl-C seen only after the run came back as a NumPy
        // `PanicException` at the first array of the result.
        let progress = progress.map(Bound::unbind);
        let raised: std::sync::OnceLock<PyErr> = std::sync::OnceLock::new();
        let report = |done: f64| {
            if raised.get().is_some() {
                return;
            }
            let outcome = Python::attach(|py| {
                py.check_signals()?;
                match &progress {
                    Some(cb) => cb.call1(py, (done,)).map(drop),
                    None => Ok(()),
                }
            });
            if let Err(e) = outcome {
                let _ = raised.set(e);
            }
        };
        let result = py.detach(|| {
            stickslip::output::run_observed(
                &c.model,
                &c.numerics,
                &settings,
                stickslip::output::MAX_TREND_ROWS,
                |_| {},
                |_| {},
                &mut (
                    stickslip::observe::Progress::new(report),
                    stickslip::observe::StopWhen(|_, _| raised.get().is_some()),
                ),
            )
        });
        if let Some(e) = raised.into_inner() {
            return Err(e);
        }
        let view = result.map(|output| RunView::new(&c.model, &settings, output));
        let view = view.map_err(|source| {
            case_error(
                py,
                &CaseError::Model {
                    at: Box::new(Location::file(&self.loaded.path)),
                    source,
                },
            )
        })?;
        let out = &view.output;

        let d = PyDict::new(py);
        let axial = out.axial.as_ref();
        d.set_item("trend", trend_dict(py, &out.trend, axial.map(|a| &a.0))?)?;
        match &out.overview {
            Some(o) => d.set_item(
                "overview",
                trend_dict(py, o, axial.and_then(|a| a.1.as_ref()))?,
            )?,
            None => d.set_item("overview", py.None())?,
        }
        d.set_item("setpoint_rpm", view.setpoint_rpm.clone().into_pyarray(py))?;
        let p = PyDict::new(py);
        set_arrays(
            py,
            &p,
            [
                ("time_s", view.profile_times_s()),
                ("md_m", view.profile_md_m.clone()),
            ],
        )?;
        p.set_item("torque_nm", rows_2d(py, view.profile_torques_nm())?)?;
        p.set_item("speed_rpm", rows_2d(py, view.profile_speeds_rpm())?)?;
        p.set_item("break_off_nm", view.break_off_nm.clone().into_pyarray(py))?;
        d.set_item("profiles", p)?;
        let s = PyDict::new(py);
        s.set_item("cells", out.stats.cells)?;
        s.set_item("dt_s", out.stats.dt_s)?;
        s.set_item("substeps", out.stats.substeps)?;
        s.set_item("steps", out.stats.steps)?;
        s.set_item("max_courant", out.stats.max_courant)?;
        s.set_item("trend_rows", out.trend_rows)?;
        s.set_item("output_period_s", view.output_period_s)?;
        d.set_item("stats", s)?;
        match &view.metrics {
            Some(m) => d.set_item(
                "metrics_json",
                serde_json::to_string(&m).map_err(|e| PyValueError::new_err(e.to_string()))?,
            )?,
            None => d.set_item("metrics_json", py.None())?,
        }
        Ok(d)
    }

    /// The paper's analysis of the limit cycle (break-off torque, predicted period and
    /// amplitude, regime, warnings), as the JSON of `summary.json`'s `analysis`.
    fn analyze_json(&self) -> PyResult<String> {
        let a = Analysis::new(&self.loaded.case.model);
        serde_json::to_string(&a).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The frequency response up to `max_frequency_hz` (`points` frequencies, or the
    /// default that resolves every peak): a dict of arrays (frequency, driving-point
    /// impedance, bit-to-top and closed-loop gains and phases, reflection) and the
    /// resonances and anti-resonances as JSON.
    #[pyo3(signature = (max_frequency_hz, points=None))]
    fn bode<'py>(
        &self,
        py: Python<'py>,
        max_frequency_hz: f64,
        points: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(max_frequency_hz.is_finite() && max_frequency_hz > 0.0) {
            return Err(raise(
                py,
                "OptionError",
                format!("max_frequency_hz = {max_frequency_hz}: a frequency above 0 Hz"),
                &[("key", Some("max_frequency_hz".into()))],
            ));
        }
        let response = Response::new(&self.loaded.case.model);
        let n = points.map_or_else(|| response.default_points(max_frequency_hz), |p| p as f64);
        if !(3.0..=1e6).contains(&n) {
            return Err(raise(
                py,
                "OptionError",
                format!(
                    "{n:.0} frequencies: from 3 to 1000000 (give a lower max_frequency_hz, or points)"
                ),
                &[("key", Some("points".into()))],
            ));
        }
        let sweep = py.detach(|| response.sweep(max_frequency_hz, points));
        let d = PyDict::new(py);
        let col = |f: fn(&stickslip::frequency::ResponsePoint) -> f64| {
            sweep.points.iter().map(f).collect::<Vec<f64>>()
        };
        set_arrays(
            py,
            &d,
            [
                ("frequency_hz", col(|p| p.frequency_hz)),
                ("impedance_db", col(|p| p.impedance.db())),
                ("impedance_phase_deg", col(|p| p.impedance.phase_deg())),
                ("bit_to_top_db", col(|p| p.bit_to_top.db())),
                ("bit_to_top_phase_deg", col(|p| p.bit_to_top.phase_deg())),
                ("closed_loop_db", col(|p| p.closed_loop.db())),
                ("closed_loop_phase_deg", col(|p| p.closed_loop.phase_deg())),
                ("reflection", col(|p| p.reflection)),
            ],
        )?;
        let extrema = |e: &[stickslip::frequency::Extremum]| {
            serde_json::to_string(e).map_err(|e| PyValueError::new_err(e.to_string()))
        };
        d.set_item("resonances_json", extrema(&sweep.resonances)?)?;
        d.set_item("anti_resonances_json", extrema(&sweep.anti_resonances)?)?;
        d.set_item("travel_time_s", response.travel_time_s())?;
        Ok(d)
    }
}

/// The limit-cycle metrics of a trend given in the units of `trend.csv` (time \[s\],
/// speeds \[rpm\], torques \[N m\]), as the JSON of `summary.json`'s `metrics`.
#[pyfunction]
fn metrics_json(
    py: Python<'_>,
    time_s: Vec<f64>,
    top_drive_speed_rpm: Vec<f64>,
    motor_torque_nm: Vec<f64>,
    surface_torque_nm: Vec<f64>,
    bit_speed_rpm: Vec<f64>,
) -> PyResult<String> {
    let n = time_s.len();
    for (name, len) in [
        ("top_drive_speed_rpm", top_drive_speed_rpm.len()),
        ("motor_torque_nm", motor_torque_nm.len()),
        ("surface_torque_nm", surface_torque_nm.len()),
        ("bit_speed_rpm", bit_speed_rpm.len()),
    ] {
        if len != n {
            return Err(raise(
                py,
                "OptionError",
                format!(
                    "{name}: {len} values, but time_s has {n}; the columns must have equal length"
                ),
                &[("key", Some(name.into()))],
            ));
        }
    }
    // As a record file is read: every value a finite number, the times increasing.
    let bad = |name: &str, message: String| {
        raise(
            py,
            "OptionError",
            format!("{name}: {message}"),
            &[("key", Some(name.into()))],
        )
    };
    for (name, values) in [
        ("time_s", &time_s),
        ("top_drive_speed_rpm", &top_drive_speed_rpm),
        ("motor_torque_nm", &motor_torque_nm),
        ("surface_torque_nm", &surface_torque_nm),
        ("bit_speed_rpm", &bit_speed_rpm),
    ] {
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(bad(
                name,
                format!(
                    "row {i} is {}: every value must be a finite number",
                    values[i]
                ),
            ));
        }
    }
    if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(bad(
            "time_s",
            format!(
                "row {} at {} s is not after row {i} at {} s: times must increase",
                i + 1,
                time_s[i + 1],
                time_s[i]
            ),
        ));
    }
    let trend = Trend {
        time_s,
        top_drive_speed_rad_s: top_drive_speed_rpm.iter().map(|v| v * RPM).collect(),
        motor_torque_nm,
        surface_torque_nm,
        bit_speed_rad_s: bit_speed_rpm.iter().map(|v| v * RPM).collect(),
    };
    let m = Metrics::new(&trend).map_err(|e| {
        raise(
            py,
            "OptionError",
            format!("trend: {e}"),
            &[("key", Some("trend".into()))],
        )
    })?;
    serde_json::to_string(&m).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Read a recorded start-up CSV (`stickslip fit --data`): the columns named, in
/// their units (`rpm` or `rad/s`; `N.m`, `kN.m` or `ft-lbf`), optionally cut to the
/// record-time window `(from, to)`. Returns `(time_s, top_drive_speed_rpm, torque_nm,
/// bit_speed_rpm or None)`.
#[pyfunction]
#[pyo3(signature = (path, time_column, speed_column, speed_unit, torque_column, torque_unit, bit_speed_column=None, window_s=None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn read_record(
    py: Python<'_>,
    path: PathBuf,
    time_column: String,
    speed_column: String,
    speed_unit: Option<&str>,
    torque_column: String,
    torque_unit: Option<&str>,
    bit_speed_column: Option<String>,
    window_s: Option<(f64, f64)>,
) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>, Option<Vec<f64>>)> {
    let option = |key: &str, e: String| {
        raise(
            py,
            "OptionError",
            format!("{key}: {e}"),
            &[("key", Some(key.into()))],
        )
    };
    // A unit given wins over the file's, as the command line's options do.
    let format = RecordFormat {
        time_column,
        speed_column,
        torque_column,
        explicit_units: ExplicitUnits {
            speed: speed_unit
                .map(str::parse)
                .transpose()
                .map_err(|e| option("speed_unit", e))?,
            torque: torque_unit
                .map(str::parse)
                .transpose()
                .map_err(|e| option("torque_unit", e))?,
            ..ExplicitUnits::default()
        },
        bit_speed_required: bit_speed_column.is_some(),
        bit_speed_column: bit_speed_column
            .unwrap_or_else(|| RecordFormat::default().bit_speed_column),
        window_s,
        ..RecordFormat::default()
    };
    let rec = stickslip_case::record::read(&path, &format).map_err(|e| case_error(py, &e))?;
    let t = rec.trend;
    Ok((
        t.time_s,
        rpm(&t.top_drive_speed_rad_s),
        t.motor_torque_nm,
        rec.has_bit_speed.then(|| rpm(&t.bit_speed_rad_s)),
    ))
}

/// A [`FitError`] as `stickslip.errors.FitError`, the setting it names as `key`.
fn fit_error(py: Python<'_>, e: &FitError) -> PyErr {
    let key = match e {
        FitError::BadSetting { name, .. } => Some(name.to_string()),
        FitError::Model(m) => m.key().map(|k| k.to_string()),
        _ => None,
    };
    raise(
        py,
        "FitError",
        python_words(&e.to_string()),
        &[("key", key)],
    )
}

/// `stickslip.errors.OptionError` for the argument `key`.
fn option_error(py: Python<'_>, key: &str, e: String) -> PyErr {
    raise(
        py,
        "OptionError",
        format!("{key}: {e}"),
        &[("key", Some(key.into()))],
    )
}

/// The search options of `fit` and `scan` checked: the drive, and the refits as a
/// count.
fn search_options(
    py: Python<'_>,
    drive: &str,
    starts: Option<usize>,
    jobs: Option<usize>,
    refits: i64,
) -> PyResult<(DriveMode, usize)> {
    let Some(drive) = DriveMode::parse(drive) else {
        return Err(option_error(
            py,
            "drive",
            format!("`{drive}`: use {}", DriveMode::names()),
        ));
    };
    if starts == Some(0) {
        return Err(option_error(
            py,
            "starts",
            "0: at least 1 local search".into(),
        ));
    }
    if jobs == Some(0) {
        return Err(option_error(py, "jobs", "0: at least 1 thread".into()));
    }
    let Some(refits) = usize::try_from(refits).ok().filter(|&n| n <= 64) else {
        return Err(option_error(
            py,
            "refits",
            format!("{refits}: from 0 to 64, at most 64"),
        ));
    };
    Ok((drive, refits))
}

/// A refusal of the work estimated for `case` as `stickslip.errors.ResourceError`.
fn resource_error(py: Python<'_>, case: &NativeCase, source: stickslip::ModelError) -> PyErr {
    case_error(
        py,
        &CaseError::Model {
            at: Box::new(Location::file(&case.loaded.path)),
            source,
        },
    )
}

/// Fit the friction of `case` to a recorded start-up (time \[s\], top-drive speed
/// \[rpm\], torque \[N m\], optionally bit speed \[rpm\]), as `stickslip fit`:
/// `drive` is `tracked-speed` (with `tracking_bandwidth_rad_s`), `recorded-speed` or
/// `controller`; `bounds` maps parameter names
/// (`static_coefficient`, `dynamic_ratio`, `threshold_speed_rad_s`) to `(lower,
/// upper)`; `jobs` threads (default: the cores); `refits` refits with the record's
/// noise added again (`stickslip_fit::refits`), 0 for none. Refused with
/// `ResourceError` before it starts when the work planned
/// ([`stickslip_fit::search::planned_fit_simulations`], `jobs` at a time) exceeds `max_memory_bytes` or `max_time_s`. The GIL is released.
/// Returns the JSON of the result (`estimates`, `best`, `correlation`, ...), the
/// windows compared, the parameters' case keys and the refits (or null).
#[pyfunction]
#[pyo3(signature = (case, time_s, speed_rpm, torque_nm, bit_speed_rpm, drive, fit_locked_torque, bounds, starts, smoothing_s, jobs, tracking_bandwidth_rad_s, refits, max_memory_bytes, memory_source, max_time_s))]
#[allow(clippy::too_many_arguments)]
fn fit(
    py: Python<'_>,
    case: &NativeCase,
    time_s: Vec<f64>,
    speed_rpm: Vec<f64>,
    torque_nm: Vec<f64>,
    bit_speed_rpm: Option<Vec<f64>>,
    drive: &str,
    fit_locked_torque: bool,
    bounds: Option<HashMap<String, (f64, f64)>>,
    starts: Option<usize>,
    smoothing_s: f64,
    jobs: Option<usize>,
    tracking_bandwidth_rad_s: f64,
    refits: i64,
    max_memory_bytes: f64,
    memory_source: String,
    max_time_s: f64,
) -> PyResult<String> {
    let option = |key: &str, e: String| option_error(py, key, e);
    let (drive, refits) = search_options(py, drive, starts, jobs, refits)?;
    let mut parameters = default_parameters(fit_locked_torque);
    for (name, (lo, hi)) in bounds.unwrap_or_default() {
        let Some(b) = parameters.iter_mut().find(|b| b.parameter.name() == name) else {
            let names: Vec<&str> = parameters.iter().map(|b| b.parameter.name()).collect();
            return Err(option(
                "bounds",
                format!(
                    "`{name}`: not a fitted parameter; one of {}",
                    names.join(", ")
                ),
            ));
        };
        *b = b.with_bounds(lo, hi);
    }
    let n = time_s.len();
    let record = Trend {
        top_drive_speed_rad_s: speed_rpm.iter().map(|v| v * RPM).collect(),
        motor_torque_nm: torque_nm,
        surface_torque_nm: Vec::new(),
        bit_speed_rad_s: bit_speed_rpm
            .map_or_else(Vec::new, |b| b.iter().map(|v| v * RPM).collect()),
        time_s,
    };
    for (column, len) in [
        ("speed_rpm", record.top_drive_speed_rad_s.len()),
        ("torque_nm", record.motor_torque_nm.len()),
    ] {
        if len != n {
            return Err(option(column, format!("{len} values, but time_s has {n}")));
        }
    }
    let settings = ProblemSettings {
        drive,
        smoothing_s,
        tracking_bandwidth_rad_s,
        ..ProblemSettings::default()
    };
    let problem = Problem::new(&case.loaded.spec, &record, &parameters, &settings)
        .map_err(|e| fit_error(py, &e))?;
    let search = SearchSettings::for_drive_with_starts(drive, starts);
    let (pool, threads) =
        stickslip_study::thread_pool(jobs).map_err(|e| PyValueError::new_err(e.to_string()))?;
    // The work planned, checked as the command line's `fit` does.
    let runs = stickslip_fit::search::planned_fit_simulations(&search, parameters.len(), refits);
    problem
        .trial_estimate()
        .map_err(|e| fit_error(py, &e))?
        .check(
            runs,
            threads,
            &limits_of(max_memory_bytes, memory_source, max_time_s),
        )
        .map_err(|source| resource_error(py, case, source))?;
    let (result, refitted) = py
        .detach(|| {
            pool.install(|| {
                let result = stickslip_fit::fit(&problem, &search, &|_| {})?;
                // A refit that fails leaves the fit as it is: its error is returned.
                let refitted = match refits {
                    0 => None,
                    n => Some(stickslip_fit::refits(
                        &problem,
                        &result,
                        &search,
                        n,
                        &|_| {},
                    )),
                };
                Ok((result, refitted))
            })
        })
        .map_err(|e| fit_error(py, &e))?;
    let keys: HashMap<&str, &str> = parameters
        .iter()
        .map(|b| (b.parameter.name(), b.parameter.case_key()))
        .collect();
    // The windows as the fit compared them (cut where the model stops predicting
    // the record, if it does before their end).
    let compared = result.compared_problem(&problem);
    let mut result = serde_json::json!(result);
    result["drive"] = serde_json::json!(settings.drive);
    let json = serde_json::json!({
        "result": result,
        "windows": compared.windows(),
        "case_keys": keys,
        "refits": refitted.as_ref().and_then(|r| r.as_ref().ok()),
        "refits_error": refitted.as_ref().and_then(|r| r.as_ref().err()).map(|e| e.to_string()),
    });
    Ok(json.to_string())
}

/// Scan a rig log for rotational start-ups from rest with the bit off bottom and fit
/// each at its bit depth, as `stickslip scan` without its files: the log at `path`
/// (CSV or LAS 2.0, the rig mnemonics and units recognised as there), its bit depth
/// in `depth_column` (default `bit_depth_m` and its mnemonics), the start-ups found
/// with the command line's default detection, fitted on `jobs` threads with the
/// search of `drive` (`starts` local searches) and `refits` refits each. Refused
/// with `ResourceError` before it starts when reading the log or the fits' planned
/// work exceed the limits. The GIL is released. Returns JSON: `startups_csv` (the
/// text of `startups.csv`), `log_rows`, `candidates`, `accepted`, `warning` (a log
/// without bit depth: every start-up fitted at the case's) or null.
#[pyfunction]
#[pyo3(signature = (case, path, depth_column, drive, starts, jobs, refits, max_memory_bytes, memory_source, max_time_s))]
#[allow(clippy::too_many_arguments)]
fn scan(
    py: Python<'_>,
    case: &NativeCase,
    path: PathBuf,
    depth_column: Option<String>,
    drive: &str,
    starts: Option<usize>,
    jobs: Option<usize>,
    refits: i64,
    max_memory_bytes: f64,
    memory_source: String,
    max_time_s: f64,
) -> PyResult<String> {
    use stickslip_case::log::{self, LogFormat};
    use stickslip_study::scan::{PARAMETERS, Scan, ScanError, ScanSettings};
    let (drive, refits) = search_options(py, drive, starts, jobs, refits)?;
    let limits = limits_of(max_memory_bytes, memory_source, max_time_s);
    log::check_size(
        &path,
        &limits,
        "scan a part of the log at a time, or raise the limit with max_memory=",
    )
    .map_err(|e| case_error(py, &e))?;
    let depth = depth_column
        .clone()
        .unwrap_or_else(|| LogFormat::default().bit_depth_column);
    let format = LogFormat {
        bit_depth_column: depth.clone(),
        ..LogFormat::default()
    };
    let rig_log = log::read(&path, &format).map_err(|e| case_error(py, &e))?;
    let warning = match (&rig_log.bit_depth_m, &depth_column) {
        (Some(_), _) => None,
        (None, Some(_)) => {
            return Err(raise(
                py,
                "OptionError",
                format!(
                    "depth_column: `{depth}`: {} has no such column",
                    path.display()
                ),
                &[
                    ("key", Some("depth_column".into())),
                    ("file", Some(path.display().to_string())),
                ],
            ));
        }
        (None, None) => Some(format!(
            "{} has no bit depth column (looked for {}): every start-up is fitted at the case's \
             bit depth, {} m (name the bit depth column with depth_column=)",
            path.display(),
            stickslip_case::columns::Channel::BitDepth.recognised(),
            case.loaded.spec.well.bit_depth_m
        )),
    };
    let search = SearchSettings::for_drive_with_starts(drive, starts);
    let per_startup =
        stickslip_fit::search::planned_fit_simulations(&search, PARAMETERS.len(), refits);
    let settings = ScanSettings {
        depth_column: depth,
        problem: ProblemSettings {
            drive,
            ..ProblemSettings::default()
        },
        search,
        refits,
        ..ScanSettings::default()
    };
    let scan = Scan::new(&case.loaded.path, &case.loaded.spec, &rig_log, settings).map_err(
        |e| match e {
            ScanError::Setting(s) => option_error(py, "detection", s),
            other => raise(py, "FitError", other.to_string(), &[]),
        },
    )?;
    let (pool, threads) =
        stickslip_study::thread_pool(jobs).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let accepted = scan.accepted();
    let estimates = pool.install(|| scan.estimates(&accepted));
    if let Some(worst) = Estimate::combine(&estimates) {
        worst
            .check(estimates.len() * per_startup, threads, &limits)
            .map_err(|source| resource_error(py, case, source))?;
    }
    let rows = std::sync::Mutex::new(Vec::new());
    py.detach(|| {
        scan.fit_parallel(&pool, &accepted, |row| {
            rows.lock().unwrap_or_else(|e| e.into_inner()).push(row);
            Ok::<(), ()>(())
        })
    })
    .map_err(|()| PyValueError::new_err("the scan's fits stopped"))?;
    let mut rows = rows.into_inner().unwrap_or_else(|e| e.into_inner());
    rows.sort_by_key(|r| r.startup);
    let json = serde_json::json!({
        "startups_csv": scan.startups_csv(&rows),
        "log_rows": rig_log.len(),
        "candidates": scan.candidates().len(),
        "accepted": accepted.len(),
        "warning": warning,
    });
    Ok(json.to_string())
}

/// Total memory of this machine \[bytes\], if known (from /proc/meminfo).
#[pyfunction]
fn machine_memory_bytes() -> Option<f64> {
    stickslip_case::machine_memory_bytes()
}

/// The limits of a run as the command line sets them
/// ([`stickslip::resources::Limits::new`]): (memory bytes, where that limit comes
/// from, seconds); `max_memory` None for half of this machine's memory.
#[pyfunction]
#[pyo3(signature = (max_memory, max_hours))]
fn limits(max_memory: Option<f64>, max_hours: f64) -> (f64, String, f64) {
    let l = stickslip::resources::Limits::new(
        max_memory,
        "max_memory=",
        stickslip_case::machine_memory_bytes,
        max_hours,
    );
    (l.max_memory_bytes, l.memory_source, l.max_time_s)
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The native module.
#[pymodule]
fn _stickslip(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeCase>()?;
    m.add_class::<sweep::NativePlan>()?;
    m.add_function(wrap_pyfunction!(metrics_json, m)?)?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(scan, m)?)?;
    m.add_function(wrap_pyfunction!(machine_memory_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add("DEFAULT_MAX_HOURS", stickslip::resources::DEFAULT_MAX_HOURS)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
