//! Rig formats: the record and log readers on CSVs with rig mnemonics, units in the
//! header or a units row, date-time indexes, and LAS 2.0 files (published samples of
//! lasio and a hand-written time-indexed start-up, `tests/data/README.md`).

use std::path::{Path, PathBuf};
use stickslip::units::{FOOT_M, FOOT_POUND_NM, POUND_FORCE_N, RPM};
use stickslip_case::log::{self, LogFormat};
use stickslip_case::record::{self, ExplicitUnits, RecordFormat, SpeedUnit, TorqueUnit};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn a_time_indexed_las_log_in_field_units_is_read_in_si_and_null_rows_left_out() {
    let log = log::read(&data("rig-time-seconds.las"), &LogFormat::default()).unwrap();
    // 12 rows, the one with a NULL torque (3.5 s, line 34) left out.
    assert_eq!(log.len(), 11);
    assert_eq!(log.null_lines, vec![34]);
    assert_eq!(
        log.time_s,
        vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 4.5, 5.0, 5.5]
    );
    assert_eq!(log.lines[0], 27);
    assert_eq!(log.time_origin, None);
    assert!(close(log.top_drive_speed_rad_s[5], 60.0 * RPM));
    assert!(close(log.torque_nm[1], 2_500.0));
    assert!(close(log.torque_nm[7], 13_000.0));
    let hook = log.hook_load_n.as_ref().unwrap();
    assert!(close(hook[0], 250.0 * 1000.0 * POUND_FORCE_N));
    let bit = log.bit_depth_m.as_ref().unwrap();
    assert!(close(bit[0], 8202.0 * FOOT_M));
    assert_eq!(log.block_position_m.as_deref().unwrap()[0], 20.0);
    assert_eq!(log.hole_depth_m, None);
}

#[test]
fn a_record_refuses_a_null_sample_with_its_line_and_column() {
    let e = record::read(&data("rig-time-seconds.las"), &RecordFormat::default())
        .unwrap_err()
        .to_string();
    let file = data("rig-time-seconds.las");
    assert!(
        e.starts_with(&format!(
            "{}, line 34, column 16: column TQA: the NULL value -999.25 (~Well NULL, line 9): \
             the row has no value there; cut the record before or after it with --window",
            file.display()
        )),
        "{e}"
    );
}

#[test]
fn a_depth_indexed_las_is_refused_for_what_it_is() {
    let file = data("lasio-sample_2.0.las");
    for e in [
        log::read(&file, &LogFormat::default()).unwrap_err(),
        record::read(&file, &RecordFormat::default()).unwrap_err(),
    ] {
        let e = e.to_string();
        assert!(
            e.starts_with(&format!(
                "{}, line 22: this LAS file is indexed by depth (its first curve, the index, is \
                 DEPT in M); a start-up record or a log for scan must be indexed by time",
                file.display()
            )),
            "{e}"
        );
    }
}

#[test]
fn a_time_indexed_las_without_the_drilling_channels_names_what_it_has() {
    let file = data("lasio-sample_2.0_based.las");
    let e = log::read(&file, &LogFormat::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}, line 19: no column for the top-drive speed: the ~Curve section has ETIM, BFR1, \
             BSG1; recognised: top_drive_speed_rpm, RPMA, SRPM, or the stem, bare or \
             with another unit, `top_drive_speed_rad_s` (any case); name the column with --speed-column \
             NAME",
            file.display()
        )),
        "{e}"
    );
    // A LAS curve's unit has its own field: no advice of brackets or a units row.
    assert!(!e.contains("units row"), "{e}");
    // Its time index is read when the speed and torque are named, and their units
    // (OHMM and PSIG) refused unless given.
    let mut format = LogFormat {
        speed_column: "BFR1".into(),
        torque_column: "BSG1".into(),
        ..LogFormat::default()
    };
    let e = log::read(&file, &format).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!(
            "{}, line 21, column 10: column BFR1: `OHMM` is not a speed unit; use rpm or rad/s \
             (the unit of the top-drive speed); or give it with --speed-unit UNIT",
            file.display()
        )),
        "{e}"
    );
    format.explicit_units = ExplicitUnits {
        speed: Some(SpeedUnit::Rpm),
        torque: Some(TorqueUnit::NewtonMetre),
        ..ExplicitUnits::default()
    };
    let log = log::read(&file, &format).unwrap();
    assert_eq!(log.len(), 6);
    assert_eq!(log.time_s, vec![0.0, 0.3, 0.6, 0.9, 1.2, 1.5]);
    assert!(close(log.top_drive_speed_rad_s[0], 0.2125 * RPM));
}

/// The shipped synthetic start-up as rig software writes it: RPMA and TQA headers,
/// the torque in kN m, a units row, date-times.
#[test]
fn a_rig_csv_with_mnemonics_a_units_row_and_date_times_is_the_si_record() {
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-b-startup-record.csv");
    let si = record::read(&example, &RecordFormat::default()).unwrap();
    let t = &si.trend;
    let mut rig = String::from("DATE,TIME,RPMA,TQA\n,hh:mm:ss.fff,rpm,kN.m\n");
    for i in 0..t.len() {
        let ms = (t.time_s[i] * 1000.0).round() as u64 + 23 * 3_600_000 + 59 * 60_000;
        let day = if ms >= 86_400_000 {
            "2024-03-02"
        } else {
            "2024-03-01"
        };
        let ms = ms % 86_400_000;
        rig.push_str(&format!(
            "{day},{:02}:{:02}:{:02}.{:03},{},{}\n",
            ms / 3_600_000,
            ms / 60_000 % 60,
            ms / 1000 % 60,
            ms % 1000,
            t.top_drive_speed_rad_s[i] / RPM,
            t.motor_torque_nm[i] / 1000.0,
        ));
    }
    let rec = record::parse(Path::new("rig.csv"), rig, &RecordFormat::default()).unwrap();
    assert_eq!(rec.trend.len(), t.len());
    assert_eq!(rec.lines[0], 3, "the units row is not a row");
    for i in 0..t.len() {
        // Across midnight, in milliseconds: exactly the seconds of the SI record, no
        // fraction lost to the 1.7e9 s since 1970.
        assert_eq!(rec.trend.time_s[i], t.time_s[i] - t.time_s[0], "{i}");
        assert!(close(
            rec.trend.top_drive_speed_rad_s[i],
            t.top_drive_speed_rad_s[i]
        ));
        assert!(close(rec.trend.motor_torque_nm[i], t.motor_torque_nm[i]));
    }
}

/// A time index read from ISO date-times of 2024, or from seconds printed with float
/// noise, is the seconds of the SI record exactly: a time a hair off the grid put rows
/// in or out of the fit's averages and windows (the scan of the example log moved μ
/// of one start-up by 3 % from it).
#[test]
fn date_times_and_noisy_seconds_read_to_the_microsecond() {
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-b-startup-record.csv");
    let si = record::read(&example, &RecordFormat::default()).unwrap();
    let t = &si.trend;
    let mut iso = String::from(
        "DATETIME,RPMA,TQA
,rpm,kN.m
",
    );
    let mut noisy = String::from(
        "TIME,RPMA,TQA
s,rpm,kN.m
",
    );
    for i in 0..t.len() {
        let ms = (t.time_s[i] * 1000.0).round() as u64 + 12 * 3_600_000;
        let (rpm, knm) = (
            t.top_drive_speed_rad_s[i] / RPM,
            t.motor_torque_nm[i] / 1000.0,
        );
        iso.push_str(&format!(
            "2024-03-01T{:02}:{:02}:{:02}.{:03}Z,{rpm},{knm}\n",
            ms / 3_600_000,
            ms / 60_000 % 60,
            ms / 1000 % 60,
            ms % 1000
        ));
        // What a spreadsheet's sums write: 1e-11 s off, either way.
        let off = if i % 2 == 0 { 5.8e-12 } else { -2.9e-12 };
        noisy.push_str(&format!("{},{rpm},{knm}\n", t.time_s[i] + off));
    }
    for rig in [iso, noisy] {
        let rec = record::parse(Path::new("rig.csv"), rig, &RecordFormat::default()).unwrap();
        assert_eq!(rec.trend.len(), t.len());
        for i in 0..t.len() {
            assert_eq!(rec.trend.time_s[i], t.time_s[i] - t.time_s[0], "{i}");
        }
    }
}

/// The same start-up as a WITS feed logs it: numeric DATE `yymmdd` and TIME
/// `hhmmss.fff` across midnight; and TIME alone, numeric, with the unit `hhmmss`.
#[test]
fn a_wits_numeric_date_and_time_is_the_si_record() {
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-b-startup-record.csv");
    let si = record::read(&example, &RecordFormat::default()).unwrap();
    let t = &si.trend;
    let mut with_date = String::from("DATE,TIME,RPMA,TQA\n,,rpm,kN.m\n");
    let mut time_only = String::from("TIME,RPMA,TQA\nHHMMSS,rpm,kN.m\n");
    for i in 0..t.len() {
        let ms = (t.time_s[i] * 1000.0).round() as u64 + 23 * 3_600_000 + 59 * 60_000;
        let day = if ms >= 86_400_000 { 240302 } else { 240301 };
        let ms = ms % 86_400_000;
        let clock = format!(
            "{}{:02}{:02}.{:03}",
            ms / 3_600_000,
            ms / 60_000 % 60,
            ms / 1000 % 60,
            ms % 1000
        );
        let (rpm, knm) = (
            t.top_drive_speed_rad_s[i] / RPM,
            t.motor_torque_nm[i] / 1000.0,
        );
        with_date.push_str(&format!("{day},{clock},{rpm},{knm}\n"));
        // Shifted to the morning, so that it does not cross midnight without a date.
        let morning = (ms + 10 * 3_600_000) % 86_400_000;
        time_only.push_str(&format!(
            "{}{:02}{:02}.{:03},{rpm},{knm}\n",
            morning / 3_600_000,
            morning / 60_000 % 60,
            morning / 1000 % 60,
            morning % 1000
        ));
    }
    for rig in [with_date, time_only] {
        let rec = record::parse(Path::new("wits.csv"), rig, &RecordFormat::default()).unwrap();
        assert_eq!(rec.trend.len(), t.len());
        for i in 0..t.len() {
            assert_eq!(rec.trend.time_s[i], t.time_s[i] - t.time_s[0], "{i}");
            assert!(close(rec.trend.motor_torque_nm[i], t.motor_torque_nm[i]));
        }
    }
    // Beside a DATE, a TIME with a unit of time is seconds, not a clock.
    let rows: String = (0..25).map(|i| format!("240301,{i}.5,60,10\n")).collect();
    let rec = record::parse(
        Path::new("wits.csv"),
        format!("DATE,TIME (s),RPMA,TQA\n{rows}"),
        &RecordFormat::default(),
    )
    .unwrap();
    assert_eq!(rec.trend.time_s[3], 3.5);
    // A bad numeric date is named with its column.
    let e = record::parse(
        Path::new("wits.csv"),
        "DATE,TIME,RPMA,TQA\n241301,120000,0,0\n".into(),
        &RecordFormat::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("column DATE: `241301` is not a date; expected YYYY-MM-DD or WITS yymmdd"),
        "{e}"
    );
}

#[test]
fn units_in_the_header_and_the_units_row_and_the_users_unit_wins() {
    let rows: String = (0..25).map(|i| format!("{}.0,60,10,100\n", i)).collect();
    let read = |header: &str, format: &RecordFormat| {
        record::parse(Path::new("r.csv"), format!("{header}{rows}"), format).map(|r| r.trend)
    };
    let d = RecordFormat::default();
    let tr = read("TIME (s),SRPM (rad/s),STOR [kft.lbf],x\n", &d).unwrap();
    assert_eq!(tr.top_drive_speed_rad_s[0], 60.0);
    assert!(close(tr.motor_torque_nm[0], 10.0 * 1000.0 * FOOT_POUND_NM));
    let tr = read("TIME,RPMA,TQA,x\ns,RPM,ft-lbf,psi\n", &d).unwrap();
    assert!(close(tr.top_drive_speed_rad_s[0], 60.0 * RPM));
    assert!(close(tr.motor_torque_nm[0], 10.0 * FOOT_POUND_NM));
    // An SI name's unit may be said again, not contradicted.
    let tr = read(
        "time_s,top_drive_speed_rpm,torque_nm,x\ns,RPM,N m,psi\n",
        &d,
    )
    .unwrap();
    assert!(close(tr.motor_torque_nm[0], 10.0));
    let e = read(
        "time_s,top_drive_speed_rpm,torque_nm,x\ns,RPM,ft-lbf,psi\n",
        &d,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with(
            "r.csv, line 2, column 7: column torque_nm: its name `torque_nm` says N.m and its \
             unit `ft-lbf` another: which is meant is not clear; give one (or give it with \
             --torque-unit UNIT)"
        ),
        "{e}"
    );
    let e = read("TIME,top_drive_speed_rpm (rad/s),TQA,x\n", &d)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("r.csv, line 1, column 6: column top_drive_speed_rpm (rad/s): its name"),
        "{e}"
    );
    // The header's unit and the units row's may agree, not disagree; the user's wins
    // over both.
    let tr = read("TIME,RPMA,TQA (kN.m),x\ns,rpm,kN m,\n", &d).unwrap();
    assert_eq!(tr.motor_torque_nm[0], 10_000.0);
    let e = read("TIME,RPMA,TQA (kN.m),x\ns,rpm,N.m,\n", &d)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "r.csv, line 2, column 7: column TQA (kN.m): the header gives the unit `kN.m` and \
             the units row `N.m`: which is meant is not clear"
        ),
        "{e}"
    );
    let given = RecordFormat {
        explicit_units: ExplicitUnits {
            torque: Some(TorqueUnit::FootPound),
            ..ExplicitUnits::default()
        },
        ..RecordFormat::default()
    };
    let tr = read("TIME,RPMA,TQA (kN.m),x\n", &given).unwrap();
    assert!(close(tr.motor_torque_nm[0], 10.0 * FOOT_POUND_NM));
    // The fallback unit, where the file names none.
    let fallback = RecordFormat {
        torque_unit: TorqueUnit::KiloNewtonMetre,
        ..RecordFormat::default()
    };
    let tr = read("TIME,RPMA,TQA,x\n", &fallback).unwrap();
    assert_eq!(tr.motor_torque_nm[0], 10_000.0);
    let tr = read("TIME,RPMA,TQA (N.m),x\n", &fallback).unwrap();
    assert_eq!(tr.motor_torque_nm[0], 10.0);
    // A unit that is not one names the file, line, column and what is allowed.
    let e = read("TIME,RPMA,TQA (psi),x\n", &d).unwrap_err().to_string();
    assert!(
        e.starts_with(
            "r.csv, line 1, column 11: column TQA (psi): `psi` is not a torque unit; use N.m, \
             daN.m, kN.m, ft-lbf or kft-lbf (the unit of the torque); or give it with --torque-unit UNIT"
        ),
        "{e}"
    );
    let e = read("TIME,RPMA,TQA,x\ns,rpm,kN,\n", &d)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("r.csv, line 2, column 7: column TQA: `kN` is not a torque unit"),
        "{e}"
    );
    let e = read("TIME,RPMA,TQA,x\nmm,rpm,kN.m,\n", &d)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("r.csv, line 2, column 1: column TIME: `mm` is not a time unit"),
        "{e}"
    );
}

#[test]
fn a_log_with_every_mnemonic_and_field_units() {
    let text = "TIME,SRPM,STOR (ft-lbf),DBTM (ft),DMEA [ft],BPOS (ft),HKLD (kN)\n\
                2024-03-01T10:00:00Z,0,100,1000,1001,30,500\n\
                2024-03-01T10:00:00.5Z,30,200,1000,1001,30,500\n\
                2024-03-01T11:00:01+01:00,60,300,1000,1001,30,500\n";
    let log = log::parse(Path::new("l.csv"), text.into(), &LogFormat::default()).unwrap();
    assert_eq!(log.time_s, vec![0.0, 0.5, 1.0]);
    assert_eq!(log.time_origin.as_deref(), Some("2024-03-01T10:00:00Z"));
    assert!(close(log.torque_nm[2], 300.0 * FOOT_POUND_NM));
    assert!(close(log.bit_depth_m.unwrap()[0], 1000.0 * FOOT_M));
    assert!(close(log.hole_depth_m.unwrap()[0], 1001.0 * FOOT_M));
    assert!(close(log.block_position_m.unwrap()[0], 30.0 * FOOT_M));
    assert_eq!(log.hook_load_n.unwrap()[0], 500_000.0);
    // A time that is neither seconds nor a date-time, and a date-time in a column of
    // seconds.
    let bad = "time_s,RPMA,TQA\n0,1,2\n0.5,1,2\n2024-03-01 10:00:00,1,2\n";
    let e = log::parse(Path::new("l.csv"), bad.into(), &LogFormat::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "l.csv, line 4, column 1: column time_s: `2024-03-01 10:00:00` is not a time; \
             expected a number of seconds or a date-time"
        ),
        "{e}"
    );
}
