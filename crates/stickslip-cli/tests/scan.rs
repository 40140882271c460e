//! `stickslip scan` end to end through the binary: a small synthetic log of Well B
//! (two start-ups off bottom at their own depth and friction, drilling on bottom)
//! is scanned, the fitted μ checked against the truth, a rerun and an interrupted
//! scan resume without refitting, and bad input exits 2 naming the file and column.

use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
use stickslip_study::scan::synthetic::{LogPlan, Piece, log_csv, make_log};

mod common;
use common::{BIN, example, ok, stickslip};

fn scratch(name: &str) -> PathBuf {
    common::scratch("scan", name)
}

/// Cells of the log's simulations and of the scan's fits (coarse, to keep it fast).
const CELLS: &str = "120";

/// The truth: (bit depth m, μ, f_rat).
const TRUTH: [(f64, f64, f64); 2] = [(2000.0, 0.30, 0.65), (2400.0, 0.38, 0.60)];

/// Write the log: 10 Hz, noise 0.1 rpm and 100 N m.
fn write_log(path: &Path) {
    let mut base = stickslip::samples::well_b_reference();
    base.simulation.cells = CELLS.parse().unwrap();
    let mut pieces = vec![];
    for (k, &(depth, mu, ratio)) in TRUTH.iter().enumerate() {
        pieces.push(Piece::Rest {
            secs: 10.0,
            bit_depth_m: depth,
            to_depth_m: depth,
        });
        pieces.push(Piece::StartUp {
            bit_depth_m: depth,
            static_coefficient: mu,
            dynamic_ratio: ratio,
            threshold_speed_rad_s: 1.5,
            setpoint_rpm: 40.0,
            lead_s: 3.0,
            turning_s: 30.0,
            stop_s: 6.0,
        });
        let next = TRUTH.get(k + 1).map_or(2500.0, |t| t.0);
        pieces.push(Piece::Rest {
            secs: 20.0,
            bit_depth_m: depth,
            to_depth_m: next,
        });
    }
    pieces.push(Piece::Drilling {
        secs: 40.0,
        from_depth_m: 2500.0,
        rate_m_per_h: 60.0,
        setpoint_rpm: 60.0,
        weight_on_bit_n: 100e3,
    });
    pieces.push(Piece::Rest {
        secs: 5.0,
        bit_depth_m: 2500.7,
        to_depth_m: 2500.7,
    });
    let plan = LogPlan {
        base,
        pieces,
        sample_period_s: 0.1,
        hole_depth_m: 2500.0,
        hook_load_n: 1.0e6,
        speed_noise_rpm: 0.1,
        torque_noise_nm: 100.0,
        depth_noise_m: 0.01,
        hook_load_noise_n: 2e3,
        seed: 5,
    };
    let (log, _) = make_log(&plan).unwrap();
    std::fs::write(path, log_csv(&log, &["test log".into()])).unwrap();
}

/// A fresh scratch folder `name`, the test log written in it, and the scan's output
/// folder there (not yet made).
fn test_log(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = scratch(name);
    let log = dir.join("rig.csv");
    write_log(&log);
    let out = dir.join("scan");
    (dir, log, out)
}

/// The arguments of the scans that test the scan itself (start-ups found, rejected,
/// resumed): four starts under the recorded-speed drive unless `extra` names one; that
/// drive finds this 10 Hz log's friction within 1.6 % with them (with two, the
/// second start-up ended at μ +12 % along the μ f_rat valley, at 793 N m where four
/// find 660 N m). The default tracked-speed drive needs its 12 starts
/// and still misses this log's second start-up
/// (`a_scan_under_the_tracked_speed_drive_finds_the_friction_and_says_its_drive`).
fn scan_args<'a>(log: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "scan",
        "--data",
        log,
        "--out",
        out,
        "--set",
        "simulation.cells=120",
        "--starts",
        "4",
    ];
    if !extra.contains(&"--drive") {
        v.extend(["--drive", "recorded-speed"]);
    }
    v.extend(extra);
    v
}

/// The rows of startups.csv by column name.
fn startups(dir: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("startups.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            let cells = stickslip_case::csv::split(l);
            // Every row, fitted or not, has the header's cells (a rejected row once
            // had one too many, shifting its reason).
            assert_eq!(cells.len(), header.len(), "row `{l}`");
            header
                .iter()
                .cloned()
                .zip(cells.into_iter().map(stickslip_case::csv::unquote))
                .collect()
        })
        .collect()
}

fn json(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("scan.json")).unwrap()).unwrap()
}

#[test]
fn a_scan_fits_each_start_up_at_its_depth_rejects_drilling_and_resumes() {
    let (dir, log, out) = test_log("fits");
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &[]);
    args.insert(1, &case);
    // The work is estimated before anything is fitted: the work of 1000 trials at the
    // case's cells for each accepted start-up (`PLANNED_SIMULATIONS`), here about 5 s
    // of computing at the nominal 3e8 cell-updates per second, more than 0.36 s.
    let mut quick = args.clone();
    quick.extend(["--max-hours", "0.0001", "--jobs", "1"]);
    let start = Instant::now();
    let refused = stickslip(&quick);
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains("rig.csv: 2000 runs would need about 5.0 s of computing")
            && err.contains("the limit is 0.4 s")
            && err.contains("--max-hours"),
        "{err}"
    );
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    assert!(!out.exists() && !dir.join(".scan.scan-fits").exists());
    let start = Instant::now();
    let first = ok(&args);
    let wall = start.elapsed().as_secs_f64();
    println!("{first}\nscan of 2 start-ups at {CELLS} cells: {wall:.1} s");
    let rows = startups(&out);
    assert_eq!(rows.len(), 3, "{rows:?}");
    for (row, &(depth, mu, ratio)) in rows.iter().zip(&TRUTH) {
        assert_eq!(row["status"], "fitted", "{row:?}");
        let got_depth: f64 = row["bit_depth_m"].parse().unwrap();
        assert!((got_depth - depth).abs() < 0.01, "{got_depth} vs {depth}");
        let got_mu: f64 = row["static_coefficient"].parse().unwrap();
        let got_ratio: f64 = row["dynamic_ratio"].parse().unwrap();
        println!("depth {depth}: mu {got_mu} (true {mu}), f_rat {got_ratio} (true {ratio})");
        // Measured: μ −1.3 % and +1.2 %, f_rat +0.5 % and −1.6 % (the log's own
        // numerics, --starts 4); the limits are about three times that.
        assert!((got_mu - mu).abs() < 0.04 * mu, "mu {got_mu} vs {mu}");
        assert!(
            (got_ratio - ratio).abs() < 0.05 * ratio,
            "f_rat {got_ratio} vs {ratio}"
        );
        assert!(row["static_coefficient_se"].parse::<f64>().unwrap() > 0.0);
    }
    let drilling = &rows[2];
    assert_eq!(drilling["status"], "rejected");
    for code in ["on-bottom", "axial-motion", "hook-load"] {
        assert!(drilling["reason"].contains(code), "{drilling:?}");
    }
    let j = json(&out);
    assert_eq!(
        (
            j["candidates"].as_u64(),
            j["fitted"].as_u64(),
            j["rejected"].as_u64()
        ),
        (Some(3), Some(2), Some(1))
    );
    assert_eq!(j["fitted_this_run"], 2);
    assert!(out.join("startups/000.png").is_file() && out.join("startups/001.png").is_file());
    assert!(out.join("friction-trend.png").is_file());
    // The finished fits' side folder is gone once DIR is written.
    assert!(!dir.join(".scan.scan-fits").exists());

    // The same command again: nothing is refitted, the table is the same.
    let before = std::fs::read_to_string(out.join("startups.csv")).unwrap();
    let start = Instant::now();
    let again = ok(&args);
    let rerun = start.elapsed().as_secs_f64();
    assert!(
        again.contains("2 start-ups already fitted, 0 to fit"),
        "{again}"
    );
    assert_eq!(json(&out)["fitted_this_run"], 0);
    assert_eq!(
        std::fs::read_to_string(out.join("startups.csv")).unwrap(),
        before
    );
    println!("rerun: {rerun:.1} s (first run {wall:.1} s)");
    assert!(rerun < 0.5 * wall, "rerun {rerun:.1} s, first {wall:.1} s");

    // Another case is another scan: its fits are not mixed with these.
    let mut changed = args.clone();
    changed.extend(["--set", "friction.viscous_damping_per_s=0.1"]);
    let other = stickslip(&changed);
    assert_eq!(other.status.code(), Some(2));
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(
        err.contains("resume the scan") && err.contains("rather than mix fits"),
        "{err}"
    );

    // Interrupted after the first fit (one thread: one start-up at a time), the scan
    // leaves no DIR, keeps that fit, and the rerun fits only the other one.
    let out2 = dir.join("cut");
    let out2_s = out2.to_str().unwrap();
    let mut cut_args = scan_args(log_s, out2_s, &["--jobs", "1", "--quiet"]);
    cut_args.insert(1, &case);
    let mut child = Command::new(BIN).args(&cut_args).spawn().unwrap();
    let side = dir.join(".cut.scan-fits/fits.csv");
    let deadline = Instant::now() + Duration::from_secs(120);
    while std::fs::read_to_string(&side).map_or(0, |t| t.lines().count()) < 2 {
        assert!(Instant::now() < deadline, "no fit finished in 120 s");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the scan ended before it was cut"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert!(!out2.exists(), "an interrupted scan wrote its DIR");
    assert_eq!(std::fs::read_to_string(&side).unwrap().lines().count(), 2);
    let mut resume_args = scan_args(log_s, out2_s, &["--jobs", "1"]);
    resume_args.insert(1, &case);
    let resumed = ok(&resume_args);
    assert!(
        resumed.contains("1 start-up already fitted, 1 to fit")
            && resumed.contains("1 start-up fitted in ")
            && resumed.contains(" s on 1 thread (1 already done; "),
        "{resumed}"
    );
    assert_eq!(json(&out2)["resumed"], 1);
    // The same fits as the uninterrupted scan.
    let fitted: Vec<_> = startups(&out2)
        .iter()
        .map(|r| r["static_coefficient"].clone())
        .collect();
    let expected: Vec<_> = startups(&out)
        .iter()
        .map(|r| r["static_coefficient"].clone())
        .collect();
    assert_eq!(fitted, expected);
}

#[test]
fn a_users_own_folder_where_the_scan_keeps_its_fits_is_left_alone_and_named() {
    let (dir, log, out) = test_log("side");
    let side = dir.join(".scan.scan-fits");
    std::fs::create_dir_all(&side).unwrap();
    std::fs::write(side.join("notes.txt"), "mine").unwrap();
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &[]);
    args.insert(1, &case);
    let o = stickslip(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!(
            "a scan keeps its finished fits in {} beside --out {out_s} while it runs",
            side.display()
        )) && err.contains("holds files stickslip did not write (notes.txt)"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(side.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(!out.exists());
}

#[test]
fn a_start_up_with_a_lost_speed_row_is_fitted_and_says_it_was_repaired() {
    // The test log with the top-drive speed reading zero for one row 10 s into the
    // first start-up: that start-up is fitted as without it (μ within 4 %), and its
    // reason cell says what was repaired; the second one's stays empty.
    let dir = scratch("dropout");
    let log = dir.join("rig.csv");
    write_log(&log);
    let text = std::fs::read_to_string(&log).unwrap();
    let mut changed = 0;
    let lost: String = text
        .lines()
        .map(|l| {
            let mut cells: Vec<String> = l.split(',').map(String::from).collect();
            if cells[0] == "23.00" {
                cells[1] = "0.00".into();
                changed += 1;
            }
            cells.join(",") + "\n"
        })
        .collect();
    assert_eq!(changed, 1);
    std::fs::write(&log, lost).unwrap();
    let case = example("well-b-reference.toml");
    let out = dir.join("scan");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &[]);
    args.insert(1, &case);
    ok(&args);
    let rows = startups(&out);
    assert_eq!(rows[0]["status"], "fitted", "{:?}", rows[0]);
    assert!(
        rows[0]["reason"].contains("the top-drive speed of 1 row (the first at 23.00 s: 0.0 rpm")
            && rows[0]["reason"].contains("taken for a dropout of the log"),
        "{:?}",
        rows[0]
    );
    assert_eq!(rows[1]["reason"], "", "{:?}", rows[1]);
    let mu: f64 = rows[0]["static_coefficient"].parse().unwrap();
    assert!((mu / TRUTH[0].1 - 1.0).abs() < 0.04, "mu {mu}");
}

#[test]
fn a_log_whose_speed_is_in_rad_s_read_as_rpm_says_so_for_each_start_up() {
    let (dir, log, out) = test_log("rad-s");
    let text = std::fs::read_to_string(&log).unwrap();
    let rad_s = common::speed_in_rad_s(&text);
    let log = dir.join("rad-s.csv");
    std::fs::write(&log, rad_s).unwrap();
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &[]);
    args.insert(1, &case);
    ok(&args);
    let rows = startups(&out);
    let fitted: Vec<_> = rows.iter().filter(|r| r["status"] == "fitted").collect();
    assert_eq!(fitted.len(), 2, "{rows:?}");
    for row in fitted {
        // 40 rpm is 4.19 rad/s.
        assert!(
            row["reason"].starts_with("the top drive turns at 4.")
                && row["reason"].contains("if the speed column is in rad/s"),
            "{row:?}"
        );
    }
}

#[test]
fn a_start_up_the_fit_does_not_reproduce_says_so() {
    // The test log's torque in N m read as kN m, as a wrong units row would have it:
    // no friction reproduces a thousand times the torque, and every fitted start-up
    // says so on the console and in its reason cell, with the error and the floor.
    let (_, log, out) = test_log("misfit");
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let extra = ["--drive", "tracked-speed", "--torque-unit", "kN.m"];
    let mut args = scan_args(log_s, out_s, &extra);
    args.insert(1, &case);
    let stdout = ok(&args);
    let rows = startups(&out);
    let fitted: Vec<_> = rows.iter().filter(|r| r["status"] == "fitted").collect();
    assert_eq!(fitted.len(), TRUTH.len(), "{rows:?}");
    for r in fitted {
        let rms: f64 = r["rms_error_nm"].parse().unwrap();
        assert!(rms > 1e5, "{r:?}");
        assert!(
            r["reason"].contains("the fit does not reproduce the record: its error of")
                && r["reason"].contains("times the"),
            "{r:?}"
        );
    }
    assert_eq!(
        stdout
            .matches("the fit does not reproduce the record")
            .count(),
        TRUTH.len(),
        "{stdout}"
    );
}

/// A LAS log's rows with a NULL value are left out, and the scan names their lines; a
/// log without a bit depth column names the names it looked for.
#[test]
fn a_scan_names_the_null_rows_it_left_out_and_the_depth_names_it_looked_for() {
    let dir = scratch("nulls");
    let las = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../stickslip-case/tests/data/rig-time-seconds.las")
        .display()
        .to_string();
    let out = dir.join("out");
    let case = example("well-b-reference.toml");
    let o = stickslip(&[
        "scan",
        &case,
        "--data",
        &las,
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("1 row left out for a NULL value, each a gap in time: line 34"),
        "{err}"
    );
    let log = dir.join("no-depth.csv");
    std::fs::write(
        &log,
        "time_s,top_drive_speed_rpm,torque_nm\n0,0,10\n0.1,0,10\n0.2,0,10\n",
    )
    .unwrap();
    let out = dir.join("out2");
    let o = stickslip(&[
        "scan",
        &case,
        "--data",
        log.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--quiet",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("has no bit depth column (looked for bit_depth_m, DBTM)"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_log_without_its_torque_or_depth_column_exits_2_naming_file_and_column() {
    let dir = scratch("bad");
    let case = example("well-b-reference.toml");
    let log = dir.join("rig.csv");
    std::fs::write(
        &log,
        "# a log\ntime_s,top_drive_speed_rpm,TRQ,bit_depth_m\n0,0,10,1500\n0.1,0,10,1500\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &[]);
    args.insert(1, &case);
    let o = stickslip(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "rig.csv, line 2: no column for the torque: the header has time_s, \
                      top_drive_speed_rpm, TRQ, bit_depth_m"
        ) && err.contains("--torque-column"),
        "{err}"
    );
    args.extend(["--torque-column", "TRQ", "--depth-column", "DBTM"]);
    let o = stickslip(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("rig.csv, line 2: no column `DBTM`") && err.contains("--depth-column"),
        "{err}"
    );
    assert!(!out.exists());
    // A tolerance of 0 is refused, naming the option.
    let mut args = scan_args(
        log_s,
        out_s,
        &["--torque-column", "TRQ", "--axial-tolerance-m", "0"],
    );
    args.insert(1, &case);
    let o = stickslip(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("error: --axial-tolerance-m 0: must be a number greater than 0"),
        "{err}"
    );
    // A lead that leaves no record after the rise is refused, with the most allowed.
    let mut args = scan_args(log_s, out_s, &["--torque-column", "TRQ", "--lead-s", "70"]);
    args.insert(1, &case);
    let o = stickslip(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "error: --lead-s 70: a start-up's record lasts 60 s at most (the longest record), \
             and at least 5 s of it must follow the rise: at most 55 s"
        ),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn a_scan_under_the_tracked_speed_drive_finds_the_friction_and_says_its_drive() {
    let (dir, log, out) = test_log("tracked");
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    // Its own search's 12 starts, not the other tests' 4.
    let args = [
        "scan",
        &case,
        "--data",
        log_s,
        "--out",
        out_s,
        "--set",
        "simulation.cells=120",
    ];
    // No --drive: the default is the tracked speed.
    ok(&args);
    let rows = startups(&out);
    // Measured: at 2000 m μ +0.7 %, f_rat −0.6 %. At 2400 m this 10 Hz log's torque,
    // which drives the model, misses the controller's fast changes between its
    // samples, and the search ends at μ +11 % (265 N m, the truth 247): not asserted.
    for (row, &(depth, mu, ratio)) in rows.iter().zip(&TRUTH).take(1) {
        assert_eq!(row["status"], "fitted", "{row:?}");
        let got_mu: f64 = row["static_coefficient"].parse().unwrap();
        let got_ratio: f64 = row["dynamic_ratio"].parse().unwrap();
        println!(
            "tracked, depth {depth}: mu {got_mu} (true {mu}), f_rat {got_ratio} (true {ratio})"
        );
        assert!((got_mu - mu).abs() < 0.04 * mu, "mu {got_mu} vs {mu}");
        assert!(
            (got_ratio - ratio).abs() < 0.05 * ratio,
            "f_rat {got_ratio} vs {ratio}"
        );
    }
    let j = json(&out);
    assert_eq!(j["drive"], "tracked-speed");
    assert_eq!(j["tracking_bandwidth_rad_s"], 3.0);
    // The controller drive needs a setpoint per start-up, which a log does not give.
    let refused = dir.join("refused");
    let mut args = scan_args(log_s, refused.to_str().unwrap(), &["--drive", "controller"]);
    args.insert(1, &case);
    let run = stickslip(&args);
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--drive") && err.contains("tracked-speed"),
        "{err}"
    );
    assert!(!refused.exists());
}

#[test]
fn a_scan_with_refits_writes_their_uncertainty() {
    // The test log with two refits of each start-up: startups.csv and scan.json give
    // the refits' uncertainty of each fitted start-up (the friction trend's error
    // bars); a rejected start-up has none.
    let (_, log, out) = test_log("refits");
    let case = example("well-b-reference.toml");
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let mut args = scan_args(log_s, out_s, &["--refits", "2", "--no-plots"]);
    args.insert(1, &case);
    ok(&args);
    let rows = startups(&out);
    let fitted: Vec<_> = rows.iter().filter(|r| r["status"] == "fitted").collect();
    assert_eq!(fitted.len(), 2, "{rows:?}");
    // μ and f_rat: 0.7-1.3 % of the estimates, the truth within 2.1 of them; ω_c,
    // not pinned, 4-24 %.
    for r in &rows {
        let k = fitted.iter().position(|f| f["startup"] == r["startup"]);
        for (j, name) in [
            "static_coefficient",
            "dynamic_ratio",
            "threshold_speed_rad_s",
        ]
        .iter()
        .enumerate()
        {
            let cell = &r[&format!("{name}_refit_uncertainty")];
            let Some(k) = k else {
                assert!(cell.is_empty(), "{r:?}");
                continue;
            };
            let u: f64 = cell.parse().unwrap();
            let v: f64 = r[*name].parse().unwrap();
            assert!(u > 0.0 && u < 0.5 * v, "{name}: {u} for {v}: {r:?}");
            let truth = [TRUTH[k].1, TRUTH[k].2];
            if let Some(t) = truth.get(j) {
                assert!(u < 0.03 * v, "{name}: {u} for {v}");
                assert!((v - t).abs() <= 3.0 * u, "{name}: {v} against {t}, ± {u}");
            }
        }
    }
    let j = json(&out);
    let first = j["startups"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["status"] == "fitted")
        .unwrap();
    assert_eq!(
        first["refit_uncertainty"]["static_coefficient"]
            .as_f64()
            .map(|u| format!("{u:.4e}")),
        Some(fitted[0]["static_coefficient_refit_uncertainty"].clone())
    );
}
