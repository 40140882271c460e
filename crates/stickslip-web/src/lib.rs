//! # stickslip-web: the web page's binding to the model
//!
//! A thin layer, compiled to WebAssembly with wasm-bindgen, between the static page in
//! `web/` and the libraries: it reads a case with [`stickslip_case::load_str_with`]
//! and the same `KEY=VALUE` overrides as the command line's `--set` (the page's
//! sliders are overrides such as `friction.static_coefficient=0.4`), runs
//! [`stickslip::run`], and computes [`stickslip::Metrics`] and
//! [`stickslip::Analysis`] as `stickslip simulate` does. It returns plain arrays and
//! JSON; there is no physics here or in the page's JavaScript. A coupled run (a case
//! with `[hoist]`, docs/model.md §9) has its axial trend columns and axial force
//! profiles as well ([`Run::has_axial`]); for torsion alone those getters return
//! empty arrays. Errors are the text the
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
use stickslip::output::{AxialProfile, AxialTrend};
use stickslip::resolved::Resolved;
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
    /// What the case resolves to, as `resolved` of `summary.json` (with `[hoist]` its
    /// axial model, steady drilling included, and the static hook load).
    resolved: &'a Resolved,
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
    resolved: Resolved,
    /// Depths of the break-off torque profile: top, cell centres, bit.
    break_off_md_m: Vec<f64>,
    break_off_nm: Vec<f64>,
    /// The tension of the string hanging off bottom at `break_off_md_m` \[N\].
    hanging_tension_n: Vec<f64>,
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
        let resolved = Resolved::of(case, view.profile_times_s().as_slice());
        let (break_off_md_m, break_off_nm) = view.break_off_profile(&case.model, &analysis);
        let hanging_tension_n = case
            .model
            .friction_profile()
            .sample(&break_off_md_m)
            .tension_n;
        Ok(Run {
            loaded,
            sets,
            view,
            analysis,
            resolved,
            break_off_md_m,
            break_off_nm,
            hanging_tension_n,
        })
    }

    /// Title, case as resolved, what it resolves to, run figures, break-off torque,
    /// the analysis and the metrics (`null` when the trend is too short), as JSON;
    /// `resolved`, the analysis and the metrics as in `summary.json` of `stickslip
    /// simulate`.
    pub fn summary_json(&self) -> String {
        let t = &self.view.output.trend;
        let summary = Summary {
            title: &self.loaded.spec.title,
            case_file: &self.loaded.path.to_string_lossy(),
            overrides: &self.sets,
            case: &self.loaded.spec,
            resolved: &self.resolved,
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

    /// Whether the run is coupled (a case with `[hoist]`): then the axial getters
    /// below give a value for each trend row and each profile cell; for torsion alone
    /// they give empty arrays.
    pub fn has_axial(&self) -> bool {
        self.view.output.axial.is_some()
    }
    /// One axial trend column, empty for torsion alone.
    fn axial_column(&self, column: impl Fn(&AxialTrend) -> &Vec<f64>) -> Vec<f64> {
        (self.view.output.axial.as_ref())
            .map(|(trend, _)| column(trend).clone())
            .unwrap_or_default()
    }
    /// Axial speed of the bit (lowest cell), downward positive \[m/s\].
    pub fn bit_axial_speed_m_s(&self) -> Vec<f64> {
        self.axial_column(|a| &a.bit_axial_speed_m_s)
    }
    /// The speed the block moves at, downward positive \[m/s\]: the hoist's command,
    /// or what holding a hook load takes (`trend.csv`'s `block_speed_m_s`); empty
    /// for torsion alone.
    pub fn block_speed_m_s(&self) -> Vec<f64> {
        self.axial_column(|a| &a.block_speed_m_s)
    }
    /// Hook load F(0) \[N\].
    pub fn hook_load_n(&self) -> Vec<f64> {
        self.axial_column(|a| &a.hook_load_n)
    }
    /// Weight on bit \[N\] (0 off bottom).
    pub fn weight_on_bit_n(&self) -> Vec<f64> {
        self.axial_column(|a| &a.weight_on_bit_n)
    }
    /// Torque on bit \[N m\].
    pub fn torque_on_bit_nm(&self) -> Vec<f64> {
        self.axial_column(|a| &a.torque_on_bit_nm)
    }
    /// Depth of cut per revolution of a bit drilling on bottom \[m\] (0 off bottom).
    pub fn depth_of_cut_m(&self) -> Vec<f64> {
        self.axial_column(|a| &a.depth_of_cut_m)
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
    /// One axial column of profile `i`, empty for torsion alone.
    fn axial_profile(&self, i: usize, column: impl Fn(&AxialProfile) -> &Vec<f64>) -> Vec<f64> {
        (self.view.output.profiles.get(i))
            .and_then(|p| p.axial.as_ref())
            .map(|a| column(a).clone())
            .unwrap_or_default()
    }
    /// Axial force (tension positive) of profile `i` \[N\]; empty for torsion alone.
    pub fn profile_axial_force_n(&self, i: usize) -> Vec<f64> {
        self.axial_profile(i, |a| &a.force_n)
    }
    /// Axial speed (downward positive) of profile `i` \[m/s\]; empty for torsion alone.
    pub fn profile_axial_speed_m_s(&self, i: usize) -> Vec<f64> {
        self.axial_profile(i, |a| &a.speed_m_s)
    }
    /// The tension of the string hanging off bottom in static equilibrium \[N\], at
    /// [`Run::break_off_md_m`] (the state a coupled run starts from off bottom; the
    /// reference of its axial force profiles). Its first value is the static hook
    /// load.
    pub fn hanging_tension_n(&self) -> Vec<f64> {
        self.hanging_tension_n.clone()
    }

    /// Depths of the break-off torque profile: top, cell centres, bit \[m\].
    pub fn break_off_md_m(&self) -> Vec<f64> {
        self.break_off_md_m.clone()
    }
    /// Break-off torque τ̄(x) at [`Run::break_off_md_m`] \[N m\].
    pub fn break_off_nm(&self) -> Vec<f64> {
        self.break_off_nm.clone()
    }

    /// The trend as `trend.csv` of `stickslip simulate`, the axial columns of a
    /// coupled run included.
    pub fn trend_csv(&self) -> String {
        let mut buf = Vec::new();
        match stickslip_case::output::write_trend_csv(
            &mut buf,
            &self.view.output.trend,
            self.view.output.axial.as_ref().map(|(trend, _)| trend),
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

    /// `trend.csv` as `stickslip simulate` writes it: the header, then each row as
    /// the run streams it.
    fn streamed_trend_csv(loaded: &LoadedCase) -> String {
        use stickslip_case::output::{time_decimals, trend_header, write_trend_row};
        let case = &loaded.case;
        let decimals = time_decimals(case.run.output_period_s());
        let mut csv = format!("{}\n", trend_header(case.model.axial().is_some())).into_bytes();
        stickslip::output::run_streaming(
            &case.model,
            &case.numerics,
            &case.run,
            |_| {},
            |row| write_trend_row(&mut csv, row, decimals).unwrap(),
        )
        .unwrap();
        String::from_utf8(csv).unwrap()
    }

    #[test]
    fn a_coupled_run_has_its_axial_columns_and_the_clis_trend_csv() {
        let text = example("pick-up.toml");
        let sets = short(&[]);
        let run = Run::new("examples/pick-up.toml", &text, sets.clone(), vec![], vec![]).unwrap();
        assert!(run.has_axial());
        let rows = run.time_s().len();
        for column in [
            run.bit_axial_speed_m_s(),
            run.hook_load_n(),
            run.weight_on_bit_n(),
            run.torque_on_bit_nm(),
            run.depth_of_cut_m(),
        ] {
            assert_eq!(column.len(), rows);
        }
        // Picked up at 0.1 m/s from 6 s: the bit comes up (in axial stick-slip),
        // off bottom.
        let fastest_up = run.bit_axial_speed_m_s().into_iter().fold(0.0, f64::min);
        assert!(fastest_up < -0.1, "{fastest_up}");
        assert!(run.weight_on_bit_n().iter().all(|&w| w == 0.0));
        // It starts hanging in static equilibrium: the hook load is the static one.
        let summary: serde_json::Value = serde_json::from_str(&run.summary_json()).unwrap();
        let hanging = summary["resolved"]["loads"]["hook_load_n"]
            .as_f64()
            .unwrap();
        assert_eq!(run.hanging_tension_n()[0], hanging);
        assert!((run.hook_load_n()[0] - hanging).abs() < 1e-6 * hanging);
        // The wall's drag on the string going up adds to it.
        assert!(run.hook_load_n().into_iter().fold(0.0, f64::max) > 1.05 * hanging);
        assert!(summary["resolved"]["axial"]["block_speed_m_per_h"].is_array());
        let cells = run.profile_md_m().len();
        assert_eq!(run.hanging_tension_n().len(), cells + 2);
        for i in 0..run.profile_count() {
            assert_eq!(run.profile_axial_force_n(i).len(), cells);
            assert_eq!(run.profile_axial_speed_m_s(i).len(), cells);
        }
        let loaded = load("examples/pick-up.toml", &text, &sets, &[], &[]).unwrap();
        let csv = run.trend_csv();
        assert!(csv.starts_with(&stickslip_case::output::trend_header(true)));
        assert_eq!(csv, streamed_trend_csv(&loaded));
    }

    #[test]
    fn a_torsional_run_has_no_axial_columns() {
        let text = example("well-a.toml");
        let sets = short(&[]);
        let run = Run::new("examples/well-a.toml", &text, sets.clone(), vec![], vec![]).unwrap();
        assert!(!run.has_axial());
        assert!(run.hook_load_n().is_empty() && run.bit_axial_speed_m_s().is_empty());
        assert!(run.profile_axial_force_n(0).is_empty());
        let summary: serde_json::Value = serde_json::from_str(&run.summary_json()).unwrap();
        assert!(summary["resolved"].get("axial").is_none());
        let loaded = load("examples/well-a.toml", &text, &sets, &[], &[]).unwrap();
        assert_eq!(run.trend_csv(), streamed_trend_csv(&loaded));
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
