//! # stickslip-web: the web page's binding to the model
//!
//! A thin layer, compiled to WebAssembly with wasm-bindgen, between the static page in
//! `web/` and the libraries: it reads a case with [`stickslip_case::load_str_with`]
//! and the same `KEY=VALUE` overrides as the command line's `--set` (the page's
//! sliders are overrides such as `friction.static_coefficient=0.4`), runs
//! [`stickslip::run`], and computes [`stickslip::Metrics`] and
//! [`stickslip::Analysis`] as `stickslip simulate` does. It returns plain arrays and
//! JSON; there is no physics here or in the page's JavaScript. Errors are the text the
//! command line prints after `error: `, file, line and key included.
//!
//! The functions are ordinary Rust on the host (tested there); on `wasm32` they are
//! exported to JavaScript. Files that a case names (a `well.survey_file`) are given
//! by name and text, as the page holds them in memory.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use serde::Serialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use stickslip::view::{RunView, rpm};
use stickslip::{Analysis, CaseSpec, Metrics, RunStats};
use stickslip_case::{LoadedCase, Override};
use wasm_bindgen::prelude::wasm_bindgen;

/// The files a case may name, by path: the case file's folder joined with the name.
fn file_map(case_name: &str, names: &[String], texts: &[String]) -> HashMap<PathBuf, String> {
    let folder = Path::new(case_name).parent().unwrap_or(Path::new(""));
    names
        .iter()
        .zip(texts)
        .flat_map(|(n, t)| {
            // Found under its own name and in the case file's folder.
            [
                (PathBuf::from(n), t.clone()),
                (
                    folder.join(Path::new(n).file_name().unwrap_or_default()),
                    t.clone(),
                ),
            ]
        })
        .collect()
}

/// Load a case as `stickslip simulate CASE --set ...` would: `name` is the case file's
/// name in messages; `sets` are `KEY=VALUE` overrides; `file_names` / `file_texts`
/// the files it may name. The error is the command line's message.
fn load(
    name: &str,
    text: &str,
    sets: &[String],
    file_names: &[String],
    file_texts: &[String],
) -> Result<LoadedCase, String> {
    let overrides = sets
        .iter()
        .map(|s| s.parse::<Override>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let files = file_map(name, file_names, file_texts);
    let read = |path: &Path| {
        files.get(path).cloned().ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "not given to the page (upload it together with the case)",
            )
        })
    };
    stickslip_case::load_str_with(Path::new(name), text.to_string(), &overrides, &read)
        .map_err(|e| e.to_string())
}

/// Check a case without running it: `None` if it loads, else the error message.
#[wasm_bindgen]
pub fn check(
    name: &str,
    text: &str,
    sets: Vec<String>,
    file_names: Vec<String>,
    file_texts: Vec<String>,
) -> Option<String> {
    load(name, text, &sets, &file_names, &file_texts).err()
}

/// The case as resolved (overrides applied, a survey file read in), as the JSON of
/// [`stickslip::CaseSpec`]; the error is the command line's message. The page reads
/// the sliders' starting values from it.
#[wasm_bindgen]
pub fn resolve(
    name: &str,
    text: &str,
    sets: Vec<String>,
    file_names: Vec<String>,
    file_texts: Vec<String>,
) -> Result<String, String> {
    let loaded = load(name, text, &sets, &file_names, &file_texts)?;
    serde_json::to_string(&loaded.spec).map_err(|e| e.to_string())
}

/// The values the case format allows for the text key `key` (e.g.
/// `simulation.scheme`, or `top_drive.controller` where the loader knows it), read from
/// the loader's own message for a value it does not know; empty if the format has no
/// such key or it takes no fixed set of words. This lets the page offer a control
/// only for keys that exist in the library it was built with.
#[wasm_bindgen]
pub fn choices(name: &str, text: &str, key: &str) -> Vec<String> {
    choices_of(name, text, key).unwrap_or_default()
}

fn choices_of(name: &str, text: &str, key: &str) -> Option<Vec<String>> {
    const PROBE: &str = "zz-not-a-value";
    let sets = [format!("{key}={PROBE}")];
    let message = load(name, text, &sets, &[], &[]).err()?;
    let rest = message.split(&format!("unknown value `{PROBE}`")).nth(1)?;
    let rest = rest.split_once("expected")?.1.lines().next()?;
    let words: Vec<String> = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    (!words.is_empty()).then_some(words)
}

/// Figures of a run for the page, serialised by [`Run::summary_json`].
#[derive(Debug, Serialize)]
struct Summary<'a> {
    title: &'a str,
    case_file: &'a str,
    overrides: &'a [String],
    /// The case as resolved (overrides applied, survey filled in).
    case: &'a CaseSpec,
    run: RunFigures,
    break_off_torque_nm: f64,
    analysis: &'a Analysis,
    metrics: &'a Option<Metrics>,
}

#[derive(Debug, Serialize)]
struct RunFigures {
    simulated_s: f64,
    cells: usize,
    dt_s: f64,
    steps: u64,
    max_courant: f64,
}

impl RunFigures {
    fn of(stats: &RunStats, simulated_s: f64) -> Self {
        Self {
            simulated_s,
            cells: stats.cells,
            dt_s: stats.dt_s,
            steps: stats.steps,
            max_courant: stats.max_courant,
        }
    }
}

/// One run of a case: its trend, profiles, metrics and analysis.
#[wasm_bindgen]
pub struct Run {
    loaded: LoadedCase,
    sets: Vec<String>,
    view: RunView,
    analysis: Analysis,
    /// Depths of the break-off torque profile: top, cell centres, bit.
    break_off_md_m: Vec<f64>,
    break_off_nm: Vec<f64>,
}

#[wasm_bindgen]
impl Run {
    /// Load and run a case (arguments as [`check`]); the error is the command line's
    /// message.
    #[wasm_bindgen(constructor)]
    pub fn new(
        name: &str,
        text: &str,
        sets: Vec<String>,
        file_names: Vec<String>,
        file_texts: Vec<String>,
    ) -> Result<Run, String> {
        let loaded = load(name, text, &sets, &file_names, &file_texts)?;
        let case = &loaded.case;
        let view = RunView::simulate(&case.model, &case.numerics, &case.run, |_| {})
            .map_err(|e| e.to_string())?;
        let analysis = Analysis::new(&case.model);
        let (break_off_md_m, break_off_nm) = view.break_off_profile(&case.model, &analysis);
        Ok(Run {
            loaded,
            sets,
            view,
            analysis,
            break_off_md_m,
            break_off_nm,
        })
    }

    /// Title, case as resolved, run figures, break-off torque, the analysis and the
    /// metrics (`null` when the trend is too short), as JSON; the analysis and metrics
    /// as in `summary.json` of `stickslip simulate`.
    pub fn summary_json(&self) -> String {
        let t = &self.view.output.trend;
        let summary = Summary {
            title: &self.loaded.spec.title,
            case_file: &self.loaded.path.to_string_lossy(),
            overrides: &self.sets,
            case: &self.loaded.spec,
            run: RunFigures::of(
                &self.view.output.stats,
                t.time_s.last().copied().unwrap_or(0.0),
            ),
            break_off_torque_nm: self.analysis.break_off_torque_nm,
            analysis: &self.analysis,
            metrics: &self.view.metrics,
        };
        serde_json::to_string(&summary).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// Trend times \[s\].
    pub fn time_s(&self) -> Vec<f64> {
        self.view.output.trend.time_s.clone()
    }
    /// Top-drive speed \[rpm\].
    pub fn top_drive_speed_rpm(&self) -> Vec<f64> {
        rpm(&self.view.output.trend.top_drive_speed_rad_s)
    }
    /// Bit speed \[rpm\].
    pub fn bit_speed_rpm(&self) -> Vec<f64> {
        rpm(&self.view.output.trend.bit_speed_rad_s)
    }
    /// Setpoint at the trend times \[rpm\].
    pub fn setpoint_rpm(&self) -> Vec<f64> {
        self.view.setpoint_rpm.clone()
    }
    /// Motor torque \[N m\].
    pub fn motor_torque_nm(&self) -> Vec<f64> {
        self.view.output.trend.motor_torque_nm.clone()
    }
    /// String torque at the surface \[N m\].
    pub fn surface_torque_nm(&self) -> Vec<f64> {
        self.view.output.trend.surface_torque_nm.clone()
    }

    /// Number of depth profiles.
    pub fn profile_count(&self) -> usize {
        self.view.output.profiles.len()
    }
    /// Time of profile `i` \[s\].
    pub fn profile_time_s(&self, i: usize) -> f64 {
        self.view
            .output
            .profiles
            .get(i)
            .map_or(f64::NAN, |p| p.time_s)
    }
    /// Cell-centre measured depths of the profiles \[m\].
    pub fn profile_md_m(&self) -> Vec<f64> {
        self.view.profile_md_m.clone()
    }
    /// Torque of profile `i` \[N m\].
    pub fn profile_torque_nm(&self, i: usize) -> Vec<f64> {
        self.view
            .output
            .profiles
            .get(i)
            .map(|p| p.torque_nm.clone())
            .unwrap_or_default()
    }
    /// Speed of profile `i` \[rpm\].
    pub fn profile_speed_rpm(&self, i: usize) -> Vec<f64> {
        self.view
            .output
            .profiles
            .get(i)
            .map(|p| rpm(&p.speed_rad_s))
            .unwrap_or_default()
    }
    /// Depths of the break-off torque profile: top, cell centres, bit \[m\].
    pub fn break_off_md_m(&self) -> Vec<f64> {
        self.break_off_md_m.clone()
    }
    /// Break-off torque τ̄(x) at [`Run::break_off_md_m`] \[N m\].
    pub fn break_off_nm(&self) -> Vec<f64> {
        self.break_off_nm.clone()
    }

    /// The trend as `trend.csv` of `stickslip simulate`.
    pub fn trend_csv(&self) -> String {
        let mut buf = Vec::new();
        match stickslip_case::output::write_trend_csv(
            &mut buf,
            &self.view.output.trend,
            self.view.output_period_s,
        ) {
            Ok(()) => String::from_utf8_lossy(&buf).into_owned(),
            Err(e) => format!("error: {e}"),
        }
    }

    /// The case as resolved (the overrides written in, the survey filled in), as a
    /// case file that `stickslip simulate` runs to the same result.
    pub fn case_toml(&self) -> String {
        let mut head = format!(
            "# {}\n# Written by the stickslip web page from {}",
            self.loaded.spec.title,
            self.loaded.path.display()
        );
        for s in &self.sets {
            head += &format!("\n#   --set {s}");
        }
        match toml::to_string(&self.loaded.spec) {
            Ok(body) => format!("{head}\n\n{body}"),
            Err(e) => format!("{head}\n# cannot write the case: {e}\n"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> String {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        std::fs::read_to_string(path).unwrap()
    }

    fn short(sets: &[&str]) -> Vec<String> {
        let mut v = vec![
            "simulation.duration_s=20".to_string(),
            "simulation.cells=200".to_string(),
        ];
        v.extend(sets.iter().map(|s| s.to_string()));
        v
    }

    #[test]
    fn runs_an_example_with_overrides() {
        let text = example("well-a.toml");
        let run = Run::new(
            "examples/well-a.toml",
            &text,
            short(&["friction.static_coefficient=0.4"]),
            vec![],
            vec![],
        )
        .unwrap();
        assert_eq!(run.time_s().len(), 2001);
        assert_eq!(run.profile_count(), stickslip::model::DEFAULT_SNAPSHOTS);
        assert_eq!(run.break_off_md_m().len(), run.break_off_nm().len());
        let summary: serde_json::Value = serde_json::from_str(&run.summary_json()).unwrap();
        assert_eq!(summary["case"]["friction"]["static_coefficient"], 0.4);
        assert!(summary["metrics"]["motor_torque_max_nm"].as_f64().unwrap() > 0.0);
        assert!(run.trend_csv().starts_with("time_s,top_drive_speed_rpm,"));
    }

    #[test]
    fn the_written_case_runs_to_the_same_result() {
        let text = example("well-a.toml");
        let sets = short(&["friction.dynamic_ratio=0.6"]);
        let run = Run::new("examples/well-a.toml", &text, sets, vec![], vec![]).unwrap();
        let again = Run::new("case.toml", &run.case_toml(), vec![], vec![], vec![]).unwrap();
        assert_eq!(run.motor_torque_nm(), again.motor_torque_nm());
    }

    #[test]
    fn errors_are_the_command_line_messages() {
        let text = example("well-a.toml").replace("id_m = 0.123024", "id_m = 0.2");
        let message = check("case.toml", &text, vec![], vec![], vec![]).unwrap();
        assert!(
            message.starts_with("case.toml, line 23: string[0] (drill pipe): id_m = 0.2 must be"),
            "{message}"
        );
        let message = check(
            "case.toml",
            &example("well-a.toml"),
            vec!["friction.static_coefficent=0.4".into()],
            vec![],
            vec![],
        )
        .unwrap();
        assert!(message.contains("unknown key"), "{message}");
    }

    #[test]
    fn a_survey_file_is_given_by_name() {
        let text = example("well-3d.toml");
        let sets = vec!["simulation.cells=200".to_string()];
        let missing = check("examples/well-3d.toml", &text, sets.clone(), vec![], vec![]);
        assert!(missing.unwrap().contains("cannot read the survey file"));
        let csv = example("well-3d-survey.csv");
        let names = vec!["well-3d-survey.csv".to_string()];
        let spec = resolve("examples/well-3d.toml", &text, sets, names, vec![csv]).unwrap();
        let spec: serde_json::Value = serde_json::from_str(&spec).unwrap();
        assert!(spec["well"]["survey"].as_array().unwrap().len() > 3);
        assert!(spec["well"].get("survey_file").is_none());
    }

    #[test]
    fn choices_come_from_the_case_format() {
        let text = example("well-a.toml");
        assert_eq!(
            choices("case.toml", &text, "simulation.scheme"),
            vec!["upwind".to_string(), "characteristic".to_string()]
        );
        assert!(choices("case.toml", &text, "top_drive.no_such_key").is_empty());
        assert!(choices("case.toml", &text, "friction.static_coefficient").is_empty());
    }
}
