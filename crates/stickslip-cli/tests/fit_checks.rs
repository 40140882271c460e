//! `fit` refuses records it cannot fit to (a window that starts with the top drive
//! turning, one too short to hold the break-off and a cycle), always writes
//! `at_bound`, warns about estimates on a bound, names its drive (and the
//! tracked-speed drive's bandwidth) as fit.json does, repairs and reports a row
//! whose speed the log lost, and writes the refits' uncertainty with `--refits`.

use serde_json::Value;
use std::path::PathBuf;

mod common;
use common::{example, ok, stickslip};

fn scratch(name: &str) -> PathBuf {
    common::scratch("fit-checks", name)
}

/// The bundled Well B case and its start-up record.
fn bundled() -> (String, String) {
    (
        example("well-b-reference.toml"),
        example("well-b-startup-record.csv"),
    )
}

/// `fit` of the bundled Well B record with `extra` arguments, at 100 cells.
fn fit_args<'a>(record: &'a str, case: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "fit",
        case,
        "--set",
        "simulation.cells=100",
        "--data",
        record,
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    args
}

/// The first 30 s of the record at one point of a map (the truth): nothing searched.
const ONE_POINT: [&str; 9] = [
    "--window",
    "0:30",
    "--grid",
    "--grid-mu",
    "0.35:0.35:1",
    "--grid-ratio",
    "0.6:0.6:1",
    "--grid-thresholds",
    "1.2",
];

/// A bad window stops with exit code 2 and a message holding every one of `wanted`,
/// and writes no output folder.
fn rejected(window: &str, wanted: &[&str]) {
    let dir = scratch(&window.replace(':', "-"));
    let (case, record) = bundled();
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let run = stickslip(&fit_args(&record, &case, out_s, &["--window", window]));
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "--window {window}: {err}");
    for w in wanted {
        assert!(err.contains(w), "--window {window}: no `{w}` in {err}");
    }
    assert!(!out.exists());
}

#[test]
fn the_search_options_are_refused_in_the_users_words_before_any_work() {
    let (case, record) = bundled();
    let out = scratch("options").join("out");
    let out_s = out.to_str().unwrap();
    for (option, value, message) in [
        (
            "--starts",
            "0",
            "--starts 0: a fit needs at least 1 local search",
        ),
        (
            "--coarse-cells",
            "9",
            "--coarse-cells 9: the coarse model needs at least 10 cells",
        ),
        (
            "--period-s",
            "0",
            "--period-s 0: must be a number of seconds greater than 0",
        ),
        // A NaN threshold mapped the error at NaN and wrote the map; a threshold of
        // -1 was told of search bounds the user never gave.
        (
            "--grid-thresholds",
            "0.5,nan",
            "--grid-thresholds value NaN: the threshold_speed_rad_s must be greater than 0",
        ),
        (
            "--grid-thresholds",
            "1,-1",
            "--grid-thresholds value -1: the threshold_speed_rad_s must be greater than 0",
        ),
        (
            "--grid-ratio",
            "0.5:1.5:3",
            "--grid-ratio value 1.5: the dynamic_ratio must lie in [0, 1]",
        ),
    ] {
        let o = stickslip(&fit_args(&record, &case, out_s, &[option, value]));
        assert_eq!(o.status.code(), Some(2), "{option} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("error: {message}")), "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn a_window_that_starts_with_the_top_drive_turning_is_refused() {
    rejected(
        "40:41",
        &[
            "well-b-startup-record.csv",
            "--window 40:41",
            "the top drive turning at",
            "rpm",
            "the model starts from rest",
            "--window FROM:TO",
        ],
    );
}

#[test]
fn a_speed_in_rad_s_read_as_rpm_is_warned_of_first() {
    let (case, record) = bundled();
    let dir = scratch("rad-s");
    let text = std::fs::read_to_string(&record).unwrap();
    let rad_s = common::speed_in_rad_s(&text);
    let data = dir.join("rad-s.csv");
    std::fs::write(&data, rad_s).unwrap();
    let out = dir.join("out");
    let o = stickslip(&fit_args(
        data.to_str().unwrap(),
        &case,
        out.to_str().unwrap(),
        &["--starts", "2"],
    ));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    // 40 rpm is 4.19 rad/s; the 99th percentile of the noisy speed, 4.3.
    assert!(
        err.starts_with("warning: the top drive turns at 4.3 rpm at most")
            && err.contains("`--speed-unit rad/s`"),
        "{err}"
    );
    // The record in rpm is not warned of.
    let ok = stickslip(&fit_args(
        &record,
        &case,
        dir.join("rpm").to_str().unwrap(),
        &["--starts", "2"],
    ));
    assert!(!String::from_utf8_lossy(&ok.stderr).contains("the top drive turns at"));
}

#[test]
fn a_window_beyond_the_record_names_the_records_own_span() {
    rejected(
        "100:200",
        &[
            "0 rows in the window 100 to 200 s",
            "the record's rows run from 0 to 45 s",
        ],
    );
}

#[test]
fn a_window_too_short_for_the_break_off_and_a_cycle_is_refused() {
    rejected(
        "0:3",
        &[
            "well-b-startup-record.csv",
            "--window 0:3",
            "is 3.00 s long",
            "at least 5 s",
        ],
    );
    // Long enough, from rest, but cut before the break-off peak.
    rejected(
        "0:9",
        &[
            "--window 0:9",
            "no torque peak followed by a drop",
            "--window FROM:TO",
        ],
    );
}

#[test]
fn at_bound_is_always_written_and_an_estimate_on_a_bound_is_warned_about() {
    let dir = scratch("at-bound");
    let (case, record) = bundled();

    // One point of a map: nothing is searched, nothing is at a bound.
    let grid = dir.join("grid");
    let stdout = ok(&fit_args(
        &record,
        &case,
        grid.to_str().unwrap(),
        &ONE_POINT,
    ));
    assert!(stdout.contains("tracked-speed drive"), "{stdout}");
    assert!(!stdout.contains("TrackedSpeed"), "{stdout}");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(grid.join("fit.json")).unwrap()).unwrap();
    assert_eq!(json["at_bound"], Value::Array(vec![]), "{json}");
    assert_eq!(json["drive"], "tracked-speed");

    // μ held below the record's 0.35: the estimate ends on the upper bound.
    let out = dir.join("search");
    let run = stickslip(&fit_args(
        &record,
        &case,
        out.to_str().unwrap(),
        &[
            "--window",
            "0:30",
            "--mu-bounds",
            "0.1:0.3",
            "--starts",
            "2",
            "--quiet",
        ],
    ));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    assert!(
        err.contains("warning: static_coefficient") && err.contains("--mu-bounds"),
        "{err}"
    );
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    let at_bound = json["at_bound"].as_array().expect("at_bound is a list");
    assert!(
        at_bound.contains(&Value::from("static_coefficient")),
        "{json}"
    );
    assert!(json["local_standard_errors"].is_object(), "{json}");
    assert!(json.get("standard_errors").is_none(), "{json}");
}

#[test]
fn the_tracked_speed_drive_is_named_with_its_bandwidth_and_a_bad_bandwidth_is_refused() {
    let dir = scratch("tracked");
    let (case, record) = bundled();
    let mut point = ONE_POINT.to_vec();
    point.extend(["--drive", "tracked-speed"]);
    let out = dir.join("point");
    let mut extra = point.clone();
    extra.extend(["--tracking-bandwidth-rad-s", "2"]);
    let stdout = ok(&fit_args(&record, &case, out.to_str().unwrap(), &extra));
    assert!(stdout.contains("tracked-speed drive"), "{stdout}");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    assert_eq!(json["drive"], "tracked-speed");
    assert_eq!(json["tracking_bandwidth_rad_s"], 2.0);

    let bad = dir.join("bad");
    let mut extra = point;
    extra.extend(["--tracking-bandwidth-rad-s", "-1"]);
    let run = stickslip(&fit_args(&record, &case, bad.to_str().unwrap(), &extra));
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--tracking-bandwidth-rad-s") && err.contains("greater than 0"),
        "{err}"
    );
    assert!(!bad.exists());
}

#[test]
fn a_row_whose_speed_the_log_lost_is_repaired_and_said() {
    // The bundled record with its speed reading zero for one row at 20 s: the fit
    // warns, names the row in fit.json, and the error at the truth (a map of one
    // point) is the record's own (unrepaired: 338.0 N m for 334.9 at 100 cells).
    let dir = scratch("dropout");
    let (case, record) = bundled();
    let text = std::fs::read_to_string(&record).unwrap();
    let dropped: String = text
        .lines()
        .map(|l| match l.split_once(',') {
            Some(("20.00", rest)) => {
                let (_, tail) = rest.split_once(',').unwrap();
                format!("20.00,0.000,{tail}\n")
            }
            _ => format!("{l}\n"),
        })
        .collect();
    assert_ne!(dropped, text);
    let lost = dir.join("dropout.csv");
    std::fs::write(&lost, dropped).unwrap();
    let error_at_truth = |data: &str, out: &str| {
        let run = stickslip(&fit_args(data, &case, out, &ONE_POINT));
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let json: Value = serde_json::from_str(
            &std::fs::read_to_string(PathBuf::from(out).join("fit.json")).unwrap(),
        )
        .unwrap();
        (json, String::from_utf8_lossy(&run.stderr).to_string())
    };
    let (out_a, out_b) = (dir.join("clean"), dir.join("lost"));
    let (clean, clean_err) = error_at_truth(&record, out_a.to_str().unwrap());
    let (repaired, err) = error_at_truth(lost.to_str().unwrap(), out_b.to_str().unwrap());
    assert!(clean.get("speed_dropouts").is_none(), "{clean}");
    assert!(!clean_err.contains("dropout"), "{clean_err}");
    assert!(
        err.contains("the top-drive speed of 1 row (the first at 20.00 s: 0.0 rpm")
            && err.contains("taken for a dropout of the log"),
        "{err}"
    );
    assert_eq!(repaired["speed_dropouts"][0]["time_s"], 20.0, "{repaired}");
    let e = |j: &Value| j["error"]["objective_nm"].as_f64().unwrap();
    println!(
        "error at the truth {:.1} N m, with the row lost and repaired {:.1}",
        e(&clean),
        e(&repaired)
    );
    assert!((e(&repaired) / e(&clean) - 1.0).abs() < 0.002);
}

#[test]
fn refits_measure_the_uncertainty_and_are_refused_with_a_map_or_too_many() {
    // The bundled record at 100 cells with two refits: fit.json holds both and the
    // root mean square of their departures; the console gives it per parameter.
    let dir = scratch("refits");
    let (case, record) = bundled();
    let out = dir.join("two");
    let stdout = ok(&fit_args(
        &record,
        &case,
        out.to_str().unwrap(),
        &["--refits", "2"],
    ));
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    let refits = &json["refits"];
    assert_eq!(refits["count"], 2, "{json}");
    let values = refits["values"].as_array().unwrap();
    assert_eq!(values.len(), 2);
    for (j, name) in [
        "static_coefficient",
        "dynamic_ratio",
        "threshold_speed_rad_s",
    ]
    .iter()
    .enumerate()
    {
        let estimate = json["estimates"][name].as_f64().unwrap();
        let rms = (values
            .iter()
            .map(|v| (v[j].as_f64().unwrap() - estimate).powi(2))
            .sum::<f64>()
            / 2.0)
            .sqrt();
        let u = refits["uncertainty"][name].as_f64().unwrap();
        assert!(
            u > 0.0 && (u / rms - 1.0).abs() < 1e-9,
            "{name}: {u} against {rms}"
        );
        assert!(
            stdout.contains(&format!("{name} = {estimate:.4} ± {u:.2e} (from 2 refits")),
            "{stdout}"
        );
    }
    // A fit that does not reproduce the record says its refits measure the noise
    // alone (at 100 cells the bundled record, made at 1000, is such a misfit).
    assert_eq!(json["misfit"], true, "{json}");
    assert!(
        stdout.contains("the refits' scatter is the noise's alone"),
        "{stdout}"
    );
    // The record's own noise, added again: the bundled record has about 130 N m.
    let noise = refits["torque_noise_nm"].as_f64().unwrap();
    assert!((100.0..160.0).contains(&noise), "{noise}");
    // Without --refits, none.
    let plain = dir.join("none");
    ok(&fit_args(
        &record,
        &case,
        plain.to_str().unwrap(),
        &ONE_POINT,
    ));
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(plain.join("fit.json")).unwrap()).unwrap();
    assert!(json.get("refits").is_none());

    for (extra, wanted) in [
        (vec!["--refits", "2", "--grid"], "--grid"),
        (vec!["--refits", "65"], "0..=64"),
    ] {
        let bad = dir.join("bad");
        let run = stickslip(&fit_args(&record, &case, bad.to_str().unwrap(), &extra));
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains("--refits") && err.contains(wanted),
            "{extra:?}: {err}"
        );
        assert!(!bad.exists());
    }
}
