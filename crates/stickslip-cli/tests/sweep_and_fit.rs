//! `sweep`, `merge` and `fit` end to end through the binary: the paper's Fig. 10 as a
//! sweep, resuming and sharding, a fit of a small synthetic record, and bad input.

use serde_json::Value;
use std::path::{Path, PathBuf};

mod common;
use common::{example, ok, stickslip};

fn scratch(name: &str) -> PathBuf {
    common::scratch("sweep", name)
}

/// Rows of a sweep table as (run, cells by column name).
fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// Fig. 10 of the paper: stick-slip for f_rat up to 0.9, none at 1.0. Only the part
/// that is robust across grids and schemes is asserted: stick-slip at 0.7, 0.8 and
/// 0.9, steady rotation at 1.0. At 0.5 and 0.6 (up to about 0.7) steady rotation and
/// the stick-slip limit cycle coexist, and which one the start-up falls into depends
/// on the grid: stick-slip at 300 cells, steady rotation at 1000. So those ratios are
/// not run here (the paper's figure shows one of the two attractors).
#[test]
fn sweep_reproduces_fig_10_stick_slip_at_0_7_to_0_9_none_at_1_0() {
    let dir = scratch("fig10");
    let out = dir.join("fig10");
    ok(&[
        "sweep",
        &example("well-a.toml"),
        "--vary",
        "friction.dynamic_ratio=0.7:1.0:4",
        "--set",
        "simulation.cells=300",
        "--set",
        "simulation.duration_s=80",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let mut table = rows(&out.join("sweep.csv"));
    table.sort_by_key(|r| r["run"].parse::<usize>().unwrap());
    let got: Vec<(String, String)> = table
        .iter()
        .map(|r| (r["friction.dynamic_ratio"].clone(), r["stick_slip"].clone()))
        .collect();
    println!("Well A, mu 0.5, 60 rpm, 300 cells, 80 s: {got:?}");
    for r in &table {
        let ratio: f64 = r["friction.dynamic_ratio"].parse().unwrap();
        assert_eq!(r["status"], "ok");
        assert_eq!(
            r["stick_slip"] == "true",
            ratio < 0.95,
            "f_rat {ratio}: {r:?}"
        );
    }
    assert_eq!(table.len(), 4);
    assert!(out.join("sweep.png").is_file() && out.join("sweep.svg").is_file());
}

#[test]
fn an_interrupted_sweep_resumes_and_shards_merge_into_the_same_table() {
    let dir = scratch("resume");
    let base = [
        "sweep",
        &example("well-b-reference.toml"),
        "--vary",
        "top_drive.setpoint_rpm=30:60:2",
        "--vary",
        "friction.dynamic_ratio=0.6,0.8",
        "--set",
        "simulation.cells=100",
        "--set",
        "simulation.duration_s=10",
        "--quiet",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
    };
    let full = dir.join("full");
    let args = with(&["--out", full.to_str().unwrap()]);
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let table = full.join("sweep.csv");
    let whole = std::fs::read_to_string(&table).unwrap();
    assert_eq!(whole.lines().count(), 5);

    // Cut the table after two runs and half a third, as a killed run leaves it.
    let lines: Vec<&str> = whole.lines().collect();
    let cut = format!(
        "{}\n{}\n{}\n{}",
        lines[0],
        lines[1],
        lines[2],
        &lines[3][..10]
    );
    std::fs::write(&table, cut).unwrap();
    let report = ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(report.is_empty(), "quiet: {report}");
    let resumed = std::fs::read_to_string(&table).unwrap();
    let sorted = |t: &str| {
        let mut v: Vec<String> = t
            .lines()
            .map(|l| l.split(',').take(13).collect::<Vec<_>>().join(","))
            .collect();
        v.sort();
        v
    };
    assert_eq!(sorted(&resumed), sorted(&whole));

    // The same sweep in two shards, merged.
    let shards = dir.join("shards");
    for s in ["1/2", "2/2"] {
        let args = with(&["--shard", s, "--out", shards.to_str().unwrap()]);
        ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    }
    assert!(shards.join("sweep-shard-1-of-2.csv").is_file());
    ok(&[
        "merge",
        shards.to_str().unwrap(),
        "--out",
        shards.to_str().unwrap(),
        "--quiet",
    ]);
    let merged = std::fs::read_to_string(shards.join("sweep.csv")).unwrap();
    assert_eq!(sorted(&merged), sorted(&whole));

    // Another sweep into the same folder is refused.
    let out = stickslip(&[
        "sweep",
        &example("well-b-reference.toml"),
        "--vary",
        "friction.dynamic_ratio=0.6,0.8",
        "--out",
        full.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("it is of another sweep"));
}

/// Resuming after the case, --set or --vary changed is refused (exit 2) rather than
/// mixing stale rows in; so is a table without its fingerprint, and a merge of shards
/// of different sweeps.
#[test]
fn a_changed_sweep_is_not_resumed_and_mismatched_shards_are_not_merged() {
    let dir = scratch("fingerprint");
    let sweep = |duration: &str, extra: &[&str]| -> std::process::Output {
        let set = format!("simulation.duration_s={duration}");
        let mut args = vec![
            "sweep",
            &example("well-b-reference.toml"),
            "--vary",
            "friction.dynamic_ratio=0.6,0.8",
            "--set",
            "simulation.cells=60",
            "--set",
            set.as_str(),
            "--no-plots",
            "--quiet",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        args.extend(extra.iter().map(|s| s.to_string()));
        stickslip(&args.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let out = dir.join("run");
    let out_arg = out.to_str().unwrap();
    let first = sweep("4", &["--out", out_arg]);
    assert!(first.status.success(), "{first:?}");
    let print = std::fs::read_to_string(out.join("sweep.fingerprint")).unwrap();
    assert!(print.starts_with("fnv1a64:"), "{print}");
    // The same sweep resumes (nothing to do) and keeps its fingerprint.
    assert!(sweep("4", &["--out", out_arg]).status.success());
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.fingerprint")).unwrap(),
        print
    );

    // Another --set on the same varied keys and values: refused, the table untouched.
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let changed = sweep("5", &["--out", out_arg]);
    assert_eq!(changed.status.code(), Some(2), "{changed:?}");
    let err = String::from_utf8_lossy(&changed.stderr);
    assert!(
        err.contains(out_arg)
            && err.contains("what changed is not known")
            && err.contains("new --out"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        table
    );

    // A table with runs and no fingerprint: refused too.
    std::fs::remove_file(out.join("sweep.fingerprint")).unwrap();
    let bare = sweep("4", &["--out", out_arg]);
    assert_eq!(bare.status.code(), Some(2), "{bare:?}");
    assert!(String::from_utf8_lossy(&bare.stderr).contains("no sweep.fingerprint"));
    // A table with a header and no run is started afresh.
    std::fs::write(
        out.join("sweep.csv"),
        table.lines().next().unwrap().to_string() + "\n",
    )
    .unwrap();
    assert!(sweep("5", &["--out", out_arg]).status.success());
    assert_eq!(rows(&out.join("sweep.csv")).len(), 2);

    // Shards of two different sweeps in one folder: not merged.
    let shards = dir.join("shards");
    let shards_arg = shards.to_str().unwrap();
    assert!(
        sweep("4", &["--shard", "1/2", "--out", shards_arg])
            .status
            .success()
    );
    assert!(
        sweep("5", &["--shard", "2/2", "--out", shards_arg])
            .status
            .success()
    );
    assert!(shards.join("sweep-shard-2-of-2.fingerprint").is_file());
    let merge = stickslip(&["merge", shards_arg, "--out", shards_arg, "--quiet"]);
    assert_eq!(merge.status.code(), Some(2), "{merge:?}");
    let err = String::from_utf8_lossy(&merge.stderr);
    assert!(
        err.contains("sweep-shard-2-of-2.csv") && err.contains("not shards of one sweep"),
        "{err}"
    );
    assert!(!shards.join("sweep.csv").exists());
    // Redone with the first sweep's settings, the shards merge, fingerprint and all.
    std::fs::remove_file(shards.join("sweep-shard-2-of-2.csv")).unwrap();
    assert!(
        sweep("4", &["--shard", "2/2", "--out", shards_arg])
            .status
            .success()
    );
    ok(&[
        "merge",
        shards_arg,
        "--out",
        shards_arg,
        "--quiet",
        "--no-plots",
    ]);
    assert_eq!(
        std::fs::read_to_string(shards.join("sweep.fingerprint")).unwrap(),
        print
    );
}

/// `validation` with an output folder it cannot create fails at once, as bad input.
#[test]
fn validation_refuses_an_output_folder_it_cannot_create_before_running() {
    let dir = scratch("validation-out");
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let bad = file.join("out");
    let start = std::time::Instant::now();
    let out = stickslip(&[
        "validation",
        &example("well-a.toml"),
        "--out",
        bad.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(bad.to_str().unwrap()) && err.contains("cannot create the output folder"),
        "{err}"
    );
    // Before any simulation: the default grid takes far longer than this.
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
}

/// A 30 s synthetic record of Well B at 150 cells, written as a rig CSV.
fn write_record(path: &Path) {
    let mut spec = stickslip::samples::well_b_reference();
    spec.simulation.cells = 150;
    spec.simulation.duration_s = 30.0;
    spec.friction.static_coefficient = 0.35;
    let rec =
        stickslip_fit::synthetic::noisy_record(&spec, 100.0, 0.05 * stickslip::RPM, 3).unwrap();
    let mut csv = String::from("Time,TD speed,Torque\n");
    for i in 0..rec.len() {
        csv.push_str(&format!(
            "{:.2},{:.4},{:.2}\n",
            rec.time_s[i],
            rec.top_drive_speed_rad_s[i],
            rec.motor_torque_nm[i] / 1e3
        ));
    }
    std::fs::write(path, csv).unwrap();
}

#[test]
fn fit_writes_estimates_and_plots_and_names_bad_records() {
    let dir = scratch("fit");
    let case = example("well-b-reference.toml");
    let bad_out = dir.join("bad");
    let bad_out = bad_out.to_str().unwrap();
    let record = dir.join("rig.csv");
    write_record(&record);
    let out = dir.join("fit");
    let mapped = [
        "--time-column",
        "Time",
        "--speed-column",
        "TD speed",
        "--speed-unit",
        "rad/s",
        "--torque-column",
        "Torque",
        "--torque-unit",
        "kN.m",
    ];
    let mut args = vec![
        "fit",
        &case,
        "--set",
        "simulation.cells=150",
        "--data",
        record.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--starts",
        "2",
        "--quiet",
    ];
    args.extend(mapped);
    ok(&args);
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    for key in [
        "static_coefficient",
        "dynamic_ratio",
        "threshold_speed_rad_s",
    ] {
        assert!(json["estimates"][key].is_f64(), "{key}: {json}");
    }
    let mu = json["estimates"]["static_coefficient"].as_f64().unwrap();
    // Achieved: 0.3500 under the default tracked-speed drive (the record holds 10 N m
    // steps of torque and 1e-4 rad/s of speed); a fit that misses the narrow valley
    // ends 20 % off.
    assert!((mu - 0.35).abs() < 0.005, "mu {mu}");
    assert_eq!(json["drive"], "tracked-speed");
    assert!(json["simulations"].as_u64().unwrap() > 10);
    assert!(json["wall_time_s"].as_f64().unwrap() > 0.0);
    assert!(out.join("fit.png").is_file());

    // A missing column, named with the file and the line.
    let bad = stickslip(&[
        "fit",
        &case,
        "--data",
        record.to_str().unwrap(),
        "--out",
        bad_out,
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    // `Time` is a time mnemonic; `TD speed` is no speed's.
    assert!(
        err.contains(
            "rig.csv, line 1: no column for the top-drive speed: the header has Time, TD speed, \
             Torque; recognised: top_drive_speed_rpm, RPMA, SRPM"
        ) && err.contains("--speed-column NAME"),
        "{err}"
    );
    assert!(!dir.join("bad").exists());

    // Time that goes back.
    let text = std::fs::read_to_string(&record).unwrap();
    let backwards = text.replacen("\n0.05,", "\n0.01,", 1);
    let file = dir.join("back.csv");
    std::fs::write(&file, backwards).unwrap();
    let mut args = vec![
        "fit",
        &case,
        "--data",
        file.to_str().unwrap(),
        "--out",
        bad_out,
    ];
    args.extend(mapped);
    let bad = stickslip(&args);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("back.csv, line 7, column 1: column Time: time 0.01 s is not after 0.04 s"),
        "{err}"
    );
}

/// The controllers as a varied key of words: the bit-on-bottom example stick-slips
/// under the stiff PI at 60 rpm, and with soft-speed the bit never stops at 140 rpm;
/// sweep.png is the map with a row per controller.
#[test]
fn sweep_varies_the_controller_and_maps_it() {
    let dir = scratch("controllers");
    let out = dir.join("controllers");
    ok(&[
        "sweep",
        &example("bit-on-bottom.toml"),
        "--vary",
        "top_drive.controller=pi,soft-speed",
        "--vary",
        "top_drive.setpoint_rpm=60,140",
        "--set",
        "simulation.cells=500",
        "--set",
        "simulation.duration_s=60",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let mut table = rows(&out.join("sweep.csv"));
    table.sort_by_key(|r| r["run"].parse::<usize>().unwrap());
    let got: Vec<(&str, &str, &str, &str)> = table
        .iter()
        .map(|r| {
            (
                r["top_drive.controller"].as_str(),
                r["top_drive.setpoint_rpm"].as_str(),
                r["stick_slip"].as_str(),
                r["stuck_fraction"].as_str(),
            )
        })
        .collect();
    println!("{got:?}");
    assert_eq!(got[0].0, "pi");
    assert_eq!(got[0].2, "true");
    assert_eq!(got[3].0, "soft-speed");
    assert_eq!(got[3].3.parse::<f64>().unwrap(), 0.0);
    assert!(out.join("sweep.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The library's run gives the CLI's line of sweep.csv for every run (the wall time
/// aside, which is the clock's): the CLI writes what `stickslip_study::run` computes,
/// and the Python package, which calls it, gets the same rows.
#[test]
fn the_library_run_is_the_cli_row() {
    let dir = scratch("library-row");
    let out = dir.join("out");
    let case = example("well-a.toml");
    let set = ["simulation.cells=60", "simulation.duration_s=20"];
    let vary = [
        "friction.dynamic_ratio=0.7,1.0",
        "top_drive.controller=pi,soft-speed",
    ];
    let mut args = vec![
        "sweep",
        case.as_str(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--quiet",
    ];
    for s in &set {
        args.extend(["--set", s]);
    }
    for v in &vary {
        args.extend(["--vary", v]);
    }
    ok(&args);
    let plan = stickslip_study::Plan::new(
        stickslip_study::CaseSource::read(Path::new(&case)).unwrap(),
        set.iter().map(|s| s.parse().unwrap()).collect(),
        vary.iter().map(|v| v.parse().unwrap()).collect(),
    )
    .unwrap();
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), plan.header().join(","));
    let mut runs = vec![];
    let mut in_stick_slip = 0;
    for line in lines {
        let cli = stickslip_study::Row::parse(2, line).unwrap();
        assert_eq!(cli.csv_line(), line, "a line reads back as written");
        let mut lib = stickslip_study::run(&plan, cli.run).unwrap();
        assert!(lib.wall_time_s.is_some_and(|w| w > 0.0));
        lib.wall_time_s = cli.wall_time_s;
        assert_eq!(lib.csv_line(), line);
        in_stick_slip += usize::from(cli.observed().is_some_and(|o| o.stick_slip));
        runs.push(cli.run);
    }
    runs.sort_unstable();
    assert_eq!(runs, [0, 1, 2, 3]);
    // Both outcomes are compared: f_rat 0.7 sticks under the stiff PI, 1.0 does not.
    assert!(
        (1..4).contains(&in_stick_slip),
        "{in_stick_slip} of 4 in stick-slip"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
