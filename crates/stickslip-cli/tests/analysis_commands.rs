//! `analyze`, `bode`, `validation` and the analysis in `simulate`'s summary, end to
//! end through the binary.

use serde_json::Value;
use std::path::{Path, PathBuf};

mod common;
use common::{example, ok};

fn scratch(name: &str) -> PathBuf {
    common::scratch("analysis", name)
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn analyze_prints_the_figures_as_json_and_as_a_table() {
    let text = ok(&["analyze", &example("well-a.toml"), "--json"]);
    let v: Value = serde_json::from_str(&text).unwrap();
    for key in [
        "break_off_torque_nm",
        "break_off_twist_rad",
        "break_off_twist_turns",
        "min_torque_nm",
        "torque_amplitude_nm",
        "buildup_time_s",
        "fundamental_period_s",
        "predicted_period_s",
        "regime",
        "break_off_profile",
    ] {
        assert!(v.get(key).is_some(), "no {key} in {text}");
    }
    assert!((v["fundamental_period_s"].as_f64().unwrap() - 4.53).abs() < 0.01);
    assert_eq!(v["regime"], "inertia-dominated");

    let table = ok(&[
        "analyze",
        &example("well-b-reference.toml"),
        "--set",
        "friction.dynamic_ratio=0.4",
    ]);
    assert!(table.contains("break-off torque"), "{table}");
    assert!(table.contains("20.54 kN m"), "{table}");
    assert!(
        table.contains("warning: dynamic ratio 0.400 is below 0.5"),
        "{table}"
    );
}

#[test]
fn bode_writes_fig_8_for_well_a() {
    let dir = scratch("bode");
    let text = ok(&[
        "bode",
        &example("well-a.toml"),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(text.contains("fundamental period t_fp"), "{text}");
    let csv = std::fs::read_to_string(dir.join("bode.csv")).unwrap();
    assert!(csv.starts_with("frequency_hz,magnitude_db,phase_deg,"));
    assert!(csv.lines().count() > 1000);
    let v = json(&dir.join("bode.json"));
    let f1 = v["resonances"][0]["frequency_hz"].as_f64().unwrap();
    assert!((f1 - 0.22).abs() < 0.005, "{f1}");
    assert_eq!(v["resonances"].as_array().unwrap().len(), 4);
    assert_eq!(v["anti_resonances"].as_array().unwrap().len(), 3);
    assert!(dir.join("bode.png").is_file());
    assert!(csv.lines().next().unwrap().ends_with(",reflection"));
    assert_eq!(v["controller"], "pi");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bode_gives_the_soft_speed_reflection_minimum_at_the_first_resonance() {
    let dir = scratch("bode-soft-speed");
    ok(&[
        "bode",
        &example("well-a.toml"),
        "--set",
        "top_drive.controller=soft-speed",
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ]);
    let v = json(&dir.join("bode.json"));
    let f1 = v["fundamental_frequency_hz"].as_f64().unwrap();
    let least = &v["least_reflection"];
    let (f, r) = (
        least["frequency_hz"].as_f64().unwrap(),
        least["reflection"].as_f64().unwrap(),
    );
    // k_p = 4 zeta: (4 - 1) / (4 + 1).
    assert!(
        (f / f1 - 1.0).abs() < 1e-4 && (r - 0.6).abs() < 1e-6,
        "{f} {r}"
    );
    let csv = std::fs::read_to_string(dir.join("bode.csv")).unwrap();
    let last: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(last.len(), 8);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_summary_holds_analysis_and_metrics() {
    let dir = scratch("simulate");
    let text = ok(&[
        "simulate",
        &example("well-b-reference.toml"),
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(
        text.contains("limit cycle over 30.0-60.0 s: stick-slip"),
        "{text}"
    );
    let v = json(&dir.join("summary.json"));
    assert!((v["analysis"]["break_off_torque_nm"].as_f64().unwrap() - 20.54e3).abs() < 10.0);
    assert_eq!(v["metrics"]["stick_slip"], true);
    assert!((v["metrics"]["period_s"].as_f64().unwrap() - 10.0).abs() < 0.1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validation_writes_the_page() {
    let dir = scratch("validation");
    ok(&[
        "validation",
        &example("well-a.toml"),
        "--out",
        dir.to_str().unwrap(),
        "--rpm",
        "20",
        "--dynamic-ratio",
        "0.7,1.0",
        "--quiet",
    ]);
    let page = std::fs::read_to_string(dir.join("validation.md")).unwrap();
    assert!(page.contains("## Findings"), "{page}");
    assert!(page.contains("| 20 | 0.70 | stick-dominated |"), "{page}");
    let csv = std::fs::read_to_string(dir.join("validation.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(dir.join("img/validation.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `analyze` adds the static loads of the soft-string model (issue #6): figures and a
/// table at the breakpoints; in JSON the figures and the profile on the depths of the
/// break-off profile.
#[test]
fn analyze_reports_the_static_loads() {
    let text = ok(&["analyze", &example("well-3d-soft-string.toml")]);
    assert!(
        text.contains("soft-string normal force, mud 1200"),
        "{text}"
    );
    assert!(text.contains("834.0 kN"), "{text}");
    assert!(text.contains("largest dogleg severity"), "{text}");
    let text = ok(&["analyze", &example("well-3d-soft-string.toml"), "--json"]);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert!((v["loads"]["hook_load_n"].as_f64().unwrap() - 834_026.05).abs() < 0.01);
    assert_eq!(v["loads"]["max_normal_force_md_m"], 2800.0);
    let depths = v["break_off_profile"]["md_m"].as_array().unwrap();
    let tension = v["load_profile"]["tension_n"].as_array().unwrap();
    assert_eq!(v["load_profile"]["md_m"].as_array().unwrap(), depths);
    assert_eq!(tension.len(), depths.len());
    assert_eq!(tension.last().unwrap().as_f64(), Some(0.0));
    // The break-off torque is still the first key: the analysis is unchanged.
    assert!(v["break_off_torque_nm"].as_f64().unwrap() > 19_000.0);
}
