//! Bad input gives one message that names the file, the line or key, the value and
//! what is allowed; nothing panics.

use std::path::{Path, PathBuf};
use stickslip_case::{CaseError, Override, load, load_str};

fn well_a() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-a.toml");
    std::fs::read_to_string(path).unwrap()
}

/// The error of loading `text` (named `case.toml`) with `overrides`.
fn error_of(text: &str, overrides: &[&str]) -> String {
    let overrides: Vec<Override> = overrides.iter().map(|a| a.parse().unwrap()).collect();
    match load_str(Path::new("case.toml"), text.to_string(), &overrides) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// `well-a.toml` with the first line starting with `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let text = well_a();
    let line = text
        .lines()
        .find(|l| l.starts_with(from))
        .unwrap_or_else(|| panic!("no line starting {from}"));
    text.replacen(line, to, 1)
}

fn line_of(text: &str, start: &str) -> usize {
    text.lines().position(|l| l.starts_with(start)).unwrap() + 1
}

#[test]
fn toml_syntax_error_names_line_and_column() {
    let text = edited("od_m = 0.146529", "od_m = 0.146529 0.2");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "od_m = 0.146529 0.2");
    assert!(
        e.starts_with(&format!("case.toml, line {line}, column ")),
        "{e}"
    );
    assert!(e.contains("not valid TOML"), "{e}");
    assert!(e.contains("od_m = 0.146529 0.2"), "quotes the line: {e}");
}

#[test]
fn unknown_key_is_named_with_what_is_allowed() {
    let text = edited(
        "dynamic_ratio = 0.7",
        "dynamic_ratio = 0.7\nmu_dynamic = 0.3",
    );
    let e = error_of(&text, &[]);
    let line = line_of(&text, "mu_dynamic");
    assert!(e.starts_with(&format!("case.toml, line {line}")), "{e}");
    assert!(
        e.contains("friction.mu_dynamic: unknown key `mu_dynamic`"),
        "{e}"
    );
    assert!(
        e.contains("`static_coefficient`"),
        "lists the allowed keys: {e}"
    );
    let e = error_of(&well_a().replace("title =", "titel ="), &[]);
    assert!(e.contains("unknown key `titel`"), "{e}");
}

#[test]
fn wrong_type_names_key_value_and_type() {
    let text = edited("cells = 1000", "cells = \"many\"");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "cells = \"many\"");
    assert!(e.starts_with(&format!("case.toml, line {line}")), "{e}");
    assert!(e.contains("simulation.cells"), "{e}");
    assert!(e.contains("\"many\""), "{e}");
    assert!(e.contains("expected a whole number"), "{e}");
    let e = error_of(&edited("od_m = 0.146529", "od_m = [1]"), &[]);
    assert!(
        e.contains("string[0].od_m") && e.contains("expected a number"),
        "{e}"
    );
}

#[test]
fn missing_key_is_named() {
    let e = error_of(&edited("title =", ""), &[]);
    assert!(e.contains("missing key `title`"), "{e}");
    let e = error_of(&edited("shear_modulus_pa = 61e9", ""), &[]);
    assert!(
        e.contains("string[0]") && e.contains("missing key `shear_modulus_pa`"),
        "{e}"
    );
}

#[test]
fn nan_is_refused_at_its_line() {
    let text = edited("static_coefficient = 0.5", "static_coefficient = nan");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "static_coefficient = nan");
    assert_eq!(
        e.lines().next().unwrap(),
        format!(
            "case.toml, line {line}: friction.static_coefficient = NaN: must be a finite number"
        )
    );
}

#[test]
fn impossible_string_is_refused_at_its_line() {
    let text = edited("id_m = 0.123024", "id_m = 0.2");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "id_m = 0.2");
    assert!(
        e.starts_with(&format!("case.toml, line {line}: string[0]")),
        "{e}"
    );
    assert!(
        e.contains("id_m = 0.2 must be smaller than od_m = 0.146529"),
        "{e}"
    );
    let e = error_of(&edited("length_m = 230.46", "length_m = 2600.0"), &[]);
    assert!(e.contains("no room"), "{e}");
}

#[test]
fn survey_going_backwards_is_refused_at_its_row() {
    let text = well_a().replace("[2100.0, 60.0, 0.0]", "[1400.0, 60.0, 0.0]");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "  [1400.0");
    assert!(
        e.starts_with(&format!("case.toml, line {line}: well.survey row 2")),
        "{e}"
    );
    assert!(e.contains("increasing measured depth"), "{e}");
}

#[test]
fn overrides_are_checked_like_the_file() {
    let text = well_a();
    let e = error_of(&text, &["friction.mu=0.3"]);
    assert!(
        e.starts_with("--set friction.mu=0.3: friction.mu: unknown key"),
        "{e}"
    );
    let e = error_of(&text, &["friction.dynamic_ratio=1.5"]);
    assert_eq!(
        e,
        "--set friction.dynamic_ratio=1.5: friction.dynamic_ratio = 1.5: must lie in [0, 1]"
    );
    let e = error_of(&text, &["simulation.cells=lots"]);
    assert!(
        e.contains("simulation.cells") && e.contains("\"lots\""),
        "{e}"
    );
    let e = error_of(&text, &["string[5].od_m=0.1"]);
    assert!(e.contains("string has 2 elements"), "{e}");
    // A later --set wins; an override fixes a bad file value.
    let bad = edited("static_coefficient = 0.5", "static_coefficient = -1.0");
    let overrides: Vec<Override> = ["friction.static_coefficient=0.4"]
        .iter()
        .map(|a| a.parse().unwrap())
        .collect();
    assert!(load_str(Path::new("case.toml"), bad, &overrides).is_ok());
}

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("stickslip-case-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Well A with its survey in `survey.csv` holding `csv`.
fn with_survey_file(dir: &Path, csv: &str) -> Result<stickslip_case::LoadedCase, CaseError> {
    let text = well_a();
    let start = text.find("survey = [").unwrap();
    let end = start + text[start..].find("]\n\n").unwrap() + 1;
    let case = format!(
        "{}survey_file = \"survey.csv\"{}",
        &text[..start],
        &text[end..]
    );
    std::fs::write(dir.join("case.toml"), case).unwrap();
    std::fs::write(dir.join("survey.csv"), csv).unwrap();
    load(&dir.join("case.toml"), &[])
}

#[test]
fn survey_file_is_read_relative_to_the_case() {
    let dir = Scratch::new("survey-ok");
    let loaded = with_survey_file(
        &dir.0,
        "md_m,inc_deg,azi_deg\n0,0,0\n1500,0,0\n2100,60,0\n2500,60,0\n",
    )
    .unwrap();
    assert_eq!(loaded.spec.well, stickslip::samples::well_a().well);
}

/// A survey file in feet gives Well A's stations in metres.
#[test]
fn survey_file_in_feet_is_converted() {
    let dir = Scratch::new("survey-ft");
    let ft = |m: f64| m / 0.3048;
    let csv = format!(
        "MD (ft),Inc (deg),Azi (deg)\n0,0,0\n{},0,0\n{},60,0\n{},60,0\n",
        ft(1500.0),
        ft(2100.0),
        ft(2500.0)
    );
    let loaded = with_survey_file(&dir.0, &csv).unwrap();
    let want = stickslip::samples::well_a().well.survey;
    let got = loaded.spec.well.survey;
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g[0] - w[0]).abs() < 1e-9 && g[1] == w[1] && g[2] == w[2],
            "{g:?} {w:?}"
        );
    }
    // The same numbers read as metres: the kick-off 3.28 times deeper.
    let metres = with_survey_file(&dir.0, &csv.replace("MD (ft)", "MD (m)")).unwrap();
    assert!((metres.spec.well.survey[1][0] - 1500.0 / 0.3048).abs() < 1e-9);
}

#[test]
fn survey_file_errors_name_file_line_and_column() {
    let dir = Scratch::new("survey-bad");
    let e = with_survey_file(&dir.0, "md,inc,azi\n0,0,0\n1500,0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("survey.csv, line 3: expected 3 columns"), "{e}");
    let e = with_survey_file(&dir.0, "0,0,0\n1500,x,0\n2500,60,0\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("survey.csv, line 2, column 6: column 2 (inclination (deg)): `x`"),
        "{e}"
    );
    let e = with_survey_file(&dir.0, "0,0,0\n1500,0,0\n1400,60,0\n2500,60,0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("survey.csv, line 3: well.survey row 2"), "{e}");
    std::fs::remove_file(dir.0.join("survey.csv")).unwrap();
    let e = load(&dir.0.join("case.toml"), &[]).unwrap_err().to_string();
    assert!(e.contains("survey.csv: cannot read the survey file"), "{e}");
}

#[test]
fn missing_case_file_is_named() {
    let e = load(Path::new("no/such/case.toml"), &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("no/such/case.toml: cannot read the case file"),
        "{e}"
    );
}

#[test]
fn controller_and_bit_errors_name_their_key_and_line() {
    let text = edited(
        "setpoint_filter_s = 1.0",
        "setpoint_filter_s = 1.0\ncontroller = \"stiff\"",
    );
    let e = error_of(&text, &[]);
    let line = line_of(&text, "controller =");
    assert!(e.starts_with(&format!("case.toml, line {line}")), "{e}");
    assert!(
        e.contains("expected one of `pi`, `soft-speed`, `z-torque`"),
        "{e}"
    );
    let text = edited(
        "setpoint_filter_s = 1.0",
        "setpoint_filter_s = 1.0\ncontroller = \"z-torque\"\n[top_drive.z_torque]\nlowpass_s = -1.0",
    );
    let e = error_of(&text, &[]);
    assert!(
        e.contains("top_drive.z_torque.lowpass_s = -1: must be 0 or more"),
        "{e}"
    );
    let e = error_of(
        &well_a(),
        &["bit.state=on-bottom", "bit.weight_on_bit_n=1e5"],
    );
    assert!(
        e.contains("bit.radius_m is required with bit.state = \"on-bottom\""),
        "{e}"
    );
}

#[test]
fn a_row_of_one_value_too_many_is_refused_as_one_too_few_is() {
    // The extra value was dropped: [1500, 0, 0, 1] read as [1500, 0, 0].
    for (row, n) in [("  [1500.0, 0.0, 0.0, 1],", 4), ("  [1500.0, 0.0],", 2)] {
        let text = edited("  [1500.0, 0.0, 0.0],", row);
        let e = error_of(&text, &[]);
        let line = line_of(&text, row);
        assert!(
            e.starts_with(&format!(
                "case.toml, line {line}, column 3: well.survey[1]: invalid length {n}, \
                 expected an array of 3 numbers"
            )),
            "{e}"
        );
    }
    let text = edited(
        "setpoint_rpm = 60.0",
        "setpoint_schedule = [[0.0, 0.0, 1.0], [5.0, 60.0]]",
    );
    let e = error_of(&text, &[]);
    assert!(
        e.contains("top_drive.setpoint_schedule[0]: invalid length 3, expected an array of 2"),
        "{e}"
    );
}

#[test]
fn a_whole_number_may_be_written_as_a_float_and_a_fraction_is_refused() {
    // `cells = 1000.0` (or a Python np.linspace value) was "expected a whole number".
    for written in ["cells = 1000.0", "cells = 1e3"] {
        let text = edited("cells = ", written);
        let loaded = load_str(Path::new("case.toml"), text, &[]).unwrap();
        assert_eq!(loaded.spec.simulation.cells, 1000, "{written}");
    }
    let text = edited("cells = ", "cells = 1000.5");
    let e = error_of(&text, &[]);
    let line = line_of(&text, "cells = 1000.5");
    assert!(
        e.starts_with(&format!("case.toml, line {line}"))
            && e.contains(
                "simulation.cells: invalid value: floating point `1000.5`, expected a whole number"
            ),
        "{e}"
    );
}
