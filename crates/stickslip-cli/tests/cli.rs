//! The `stickslip` binary end to end: every example runs, the outputs are there and
//! in their formats, bad input exits with code 2 and a message naming the file and
//! key, with no output folder left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_stickslip");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> String {
    repo().join("examples").join(name).display().to_string()
}

/// A scratch folder, removed at the end of the test.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("stickslip-cli-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn write(&self, name: &str, text: &str) -> String {
        std::fs::write(self.path(name), text).unwrap();
        self.path(name).display().to_string()
    }
    /// Names in the folder, sorted.
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn stickslip(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Short runs for the tests: a few seconds simulated on a coarse grid.
const SHORT: [&str; 4] = [
    "--set",
    "simulation.duration_s=3",
    "--set",
    "simulation.cells=200",
];

fn simulate(case: &str, out: &Path, extra: &[&str]) -> Output {
    let out = out.display().to_string();
    let mut args = vec!["simulate", case, "--out", &out, "--quiet"];
    args.extend_from_slice(&SHORT);
    args.extend_from_slice(extra);
    stickslip(&args)
}

#[test]
fn well_a_writes_trend_profiles_summary_and_plots() {
    let dir = Scratch::new("well-a");
    let out = dir.path("run");
    let o = simulate(&example("well-a.toml"), &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "--quiet prints nothing");
    for f in [
        "trend.csv",
        "profiles.csv",
        "summary.json",
        "trend.png",
        "profiles.png",
        "trend.svg",
        "profiles.svg",
        "well.csv",
        "well.png",
        "well.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for png in ["trend.png", "profiles.png", "well.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png} is a PNG");
    }
    let trend = std::fs::read_to_string(out.join("trend.csv")).unwrap();
    let mut lines = trend.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,top_drive_speed_rpm,motor_torque_nm,surface_torque_nm,bit_speed_rpm")
    );
    assert_eq!(
        trend.lines().count(),
        1 + 301,
        "3 s every 0.01 s, and t = 0"
    );
    let last: Vec<f64> = trend
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[0], 3.0);
    assert!(
        last[1] > 30.0 && last[1] < 70.0,
        "top drive near 60 rpm: {}",
        last[1]
    );

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["case"]["simulation"]["cells"], 200);
    assert_eq!(summary["overrides"][0], "simulation.duration_s=3");
    assert_eq!(summary["run"]["cells"], 200);
    assert!(summary["run"]["steps"].as_u64().unwrap() > 300);
    assert!(summary["run"]["cell_updates_per_second"].as_f64().unwrap() > 0.0);
    assert!(summary["run"]["dt_s"].as_f64().unwrap() > 0.0);
    let break_off = summary["resolved"]["break_off_torque_nm"].as_f64().unwrap();
    assert!((break_off - 17_064.0).abs() < 5.0, "{break_off}");
    assert_eq!(summary["resolved"]["sections"].as_array().unwrap().len(), 2);

    let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    assert_eq!(
        profiles.lines().next(),
        Some("time_s,md_m,torque_nm,speed_rpm,break_off_torque_nm")
    );
    assert_eq!(
        profiles.lines().count(),
        1 + 6 * 200,
        "six default snapshots"
    );
    assert_eq!(dir.entries(), vec!["run"], "no temporary folder left");
}

#[test]
fn every_example_runs() {
    let dir = Scratch::new("examples");
    let mut names: Vec<String> = std::fs::read_dir(repo().join("examples"))
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            name.strip_suffix(".toml").map(str::to_string)
        })
        .collect();
    names.sort();
    for required in ["well-a", "well-b-reference", "stop-restart", "well-3d"] {
        assert!(
            names.iter().any(|n| n == required),
            "examples/{required}.toml"
        );
    }
    for name in names.iter().filter(|n| *n != "well-a") {
        let out = dir.path(name);
        let o = simulate(
            &example(&format!("{name}.toml")),
            &out,
            &["--no-plots", "--set", "simulation.profile_times_s=[1, 2]"],
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(out.join("trend.csv").is_file());
        assert!(!out.join("trend.png").exists(), "--no-plots");
        let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
        assert!(profiles.lines().count() > 2 * 200, "{name}");
    }
}

#[test]
fn rerun_replaces_the_output_folder() {
    let dir = Scratch::new("rerun");
    let out = dir.path("run");
    let o = simulate(&example("well-a.toml"), &out, &["--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read_to_string(out.join("summary.json")).unwrap();
    // The same command again replaces its own earlier output, whole.
    let o = simulate(
        &example("well-a.toml"),
        &out,
        &["--no-plots", "--set", "friction.dynamic_ratio=0.8"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(
        std::fs::read_to_string(out.join("summary.json")).unwrap(),
        first
    );
    assert!(out.join("trend.csv").exists());
    assert_eq!(dir.entries(), vec!["run"]);
    // A file of the user's in it stops the next run, and stays.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = simulate(&example("well-a.toml"), &out, &["--no-plots"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(dir.entries(), vec!["run"]);
}

#[test]
fn validate_prints_what_the_case_resolves_to() {
    let o = stickslip(&["validate", &example("well-a.toml")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for expected in [
        "valid case",
        "drill pipe",
        "BHA (length-averaged)",
        "2269.5",
        "908",
        "break-off torque (paper eq. 27): 17064 N m",
        "dt = 8.3333e-4 s",
        "Courant 0.9294",
    ] {
        assert!(text.contains(expected), "no {expected:?} in\n{text}");
    }
    let o = stickslip(&["validate", &example("well-a.toml"), "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["grid"]["cells"], 1000);
}

#[test]
fn help_speaks_to_a_drilling_engineer() {
    let o = stickslip(&["--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for expected in ["simulate", "validate", "stick-slip", "case file"] {
        assert!(text.contains(expected), "no {expected:?} in\n{text}");
    }
    let o = stickslip(&["simulate", "--help"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for expected in [
        "--out",
        "--set",
        "--no-plots",
        "--quiet",
        "trend.csv",
        "KEY=VALUE",
    ] {
        assert!(text.contains(expected), "no {expected:?} in\n{text}");
    }
}

/// Run `simulate` on `case` into `dir/out` and check it fails as bad input with a
/// message holding every one of `expected`, leaving nothing in `dir` but the
/// inputs.
fn refused(dir: &Scratch, case: &str, extra: &[&str], expected: &[&str]) {
    let before = dir.entries();
    let o = simulate(case, &dir.path("out"), extra);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "exit code for:\n{message}");
    assert!(message.starts_with("error: "), "{message}");
    assert!(!message.contains("panicked"), "{message}");
    for e in expected {
        assert!(message.contains(e), "no {e:?} in\n{message}");
    }
    assert_eq!(dir.entries(), before, "output left behind");
}

fn well_a_text() -> String {
    std::fs::read_to_string(example("well-a.toml")).unwrap()
}

#[test]
fn bad_case_files_exit_2_with_file_line_and_key() {
    let dir = Scratch::new("bad");
    let text = well_a_text();
    let case = dir.write(
        "syntax.toml",
        &text.replace("od_m = 0.146529", "od_m = 0.146529 x"),
    );
    refused(
        &dir,
        &case,
        &[],
        &["syntax.toml, line 22", "not valid TOML"],
    );
    let case = dir.write(
        "unknown.toml",
        &text.replace("dynamic_ratio = 0.7", "dynamic_ratio = 0.7\nmu = 0.3"),
    );
    refused(
        &dir,
        &case,
        &[],
        &["unknown.toml, line ", "friction.mu: unknown key `mu`"],
    );
    let case = dir.write(
        "type.toml",
        &text.replace("courant = 0.99", "courant = \"high\""),
    );
    refused(
        &dir,
        &case,
        &[],
        &[
            "type.toml, line ",
            "simulation.courant",
            "\"high\"",
            "expected a number",
        ],
    );
    let case = dir.write(
        "nan.toml",
        &text.replace("static_coefficient = 0.5", "static_coefficient = nan"),
    );
    refused(
        &dir,
        &case,
        &[],
        &[
            "nan.toml, line ",
            "friction.static_coefficient = NaN",
            "finite",
        ],
    );
    let case = dir.write("idod.toml", &text.replace("id_m = 0.123024", "id_m = 0.15"));
    refused(
        &dir,
        &case,
        &[],
        &[
            "idod.toml, line ",
            "string[0]",
            "id_m = 0.15 must be smaller than od_m",
        ],
    );
    let case = dir.write(
        "backwards.toml",
        &text.replace("[2100.0, 60.0, 0.0]", "[1400.0, 60.0, 0.0]"),
    );
    refused(
        &dir,
        &case,
        &[],
        &["backwards.toml, line 14", "well.survey row 2", "1400"],
    );
}

#[test]
fn bad_survey_file_exits_2_naming_the_csv() {
    let dir = Scratch::new("bad-survey");
    let text = std::fs::read_to_string(example("well-3d.toml")).unwrap();
    let case = dir.write("case.toml", &text);
    dir.write(
        "well-3d-survey.csv",
        "md_m,inc_deg,azi_deg\n0,0,0\n1000,10\n3200,20,0\n",
    );
    refused(
        &dir,
        &case,
        &[],
        &[
            "well-3d-survey.csv, line 3",
            "expected 3 columns",
            "found 2",
        ],
    );
    std::fs::remove_file(dir.path("well-3d-survey.csv")).unwrap();
    refused(
        &dir,
        &case,
        &[],
        &["well-3d-survey.csv: cannot read the survey file"],
    );
}

#[test]
fn missing_file_bad_set_and_unwritable_output_exit_2() {
    let dir = Scratch::new("bad-io");
    let missing = dir.path("nope.toml").display().to_string();
    refused(
        &dir,
        &missing,
        &[],
        &["nope.toml: cannot read the case file"],
    );
    let a = example("well-a.toml");
    refused(
        &dir,
        &a,
        &["--set", "friction.mu=0.2"],
        &["--set friction.mu=0.2", "unknown key `mu`"],
    );
    refused(
        &dir,
        &a,
        &["--set", "friction.dynamic_ratio"],
        &["expected KEY=VALUE"],
    );
    refused(
        &dir,
        &a,
        &["--set", "friction.dynamic_ratio=2"],
        &["must lie in [0, 1]"],
    );

    dir.write("a-file", "x");
    let before = dir.entries();
    let under_file = dir.path("a-file/run").display().to_string();
    let o = stickslip(&["simulate", &a, "--out", &under_file, "--quiet"]);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(
        message.contains("cannot create the output folder"),
        "{message}"
    );
    assert!(
        message.contains("a-file is a file, not a folder"),
        "{message}"
    );
    assert_eq!(dir.entries(), before);
}

#[test]
fn a_run_that_blows_up_leaves_no_output() {
    let dir = Scratch::new("blow-up");
    // An explicit top drive with a huge gain and a tiny inertia goes unstable.
    refused(
        &dir,
        &example("well-a.toml"),
        &[
            "--set",
            "top_drive.inertia_kg_m2=0.001",
            "--set",
            "top_drive.kp_nm_s_per_rad=1e9",
        ],
        &["non-finite"],
    );
}

/// The soft-string example: well.csv holds the path and the static loads from the
/// top to the bit; summary.json and validate give the hook load (issue #6).
#[test]
fn soft_string_example_writes_the_well_loads() {
    let dir = Scratch::new("soft-string");
    let out = dir.path("run");
    let o = simulate(&example("well-3d-soft-string.toml"), &out, &["--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let well = std::fs::read_to_string(out.join("well.csv")).unwrap();
    let mut lines = well.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "md_m");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 200 + 2, "the top, every cell, the bit");
    let tension = header.iter().position(|h| *h == "tension_n").unwrap();
    let (top, bit) = (&rows[0], &rows[rows.len() - 1]);
    assert_eq!((top[0], bit[0]), (0.0, 3000.0));
    assert!((top[tension] - 834_026.1).abs() < 0.2, "{}", top[tension]);
    assert_eq!(bit[tension], 0.0);

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let loads = &summary["resolved"]["loads"];
    assert_eq!(loads["normal_force"], "soft-string");
    assert!((loads["hook_load_n"].as_f64().unwrap() - 834_026.05).abs() < 0.01);

    let o = stickslip(&["validate", &example("well-3d-soft-string.toml")]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("normal force soft-string"), "{text}");
    assert!(
        text.contains("0.0-1500.0 m: mu = 0.2, f_rat = 0.75"),
        "{text}"
    );
    assert!(text.contains("hook load 834.0 kN"), "{text}");
}
