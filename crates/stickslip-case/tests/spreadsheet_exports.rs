//! What spreadsheets and hand edits do to a record: a byte-order mark, semicolons,
//! two columns of one name, a value beyond any measurement. Each is read as meant or
//! refused with its line and what to do.

use stickslip_case::record::{self, RecordFormat};

/// `text` written to a fresh file named `name` and read as a record.
fn read(name: &str, text: &str) -> Result<record::Record, String> {
    let dir = std::env::temp_dir().join(format!("stickslip-exports-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let out = record::read(&path, &RecordFormat::default()).map_err(|e| e.to_string());
    std::fs::remove_file(&path).unwrap();
    out
}

/// A record of 30 rows at 10 Hz, the torque cell(s) of row `k` from `torque(k)`.
fn rows(header: &str, separator: &str, torque: impl Fn(usize) -> String) -> String {
    let mut text = format!("{header}\n");
    for k in 0..30 {
        let cells = [format!("{:.1}", 0.1 * k as f64), "40.0".into(), torque(k)];
        text.push_str(&cells.join(separator));
        text.push('\n');
    }
    text
}

const HEADER: &str = "time_s,top_drive_speed_rpm,torque_nm";

#[test]
fn a_byte_order_mark_is_no_part_of_the_header() {
    let plain = read("plain.csv", &rows(HEADER, ",", |k| format!("{}", 100 * k))).unwrap();
    let marked = format!("\u{feff}{}", rows(HEADER, ",", |k| format!("{}", 100 * k)));
    let with_mark = read("marked.csv", &marked).unwrap();
    assert_eq!(with_mark.trend.time_s, plain.trend.time_s);
    assert_eq!(with_mark.trend.motor_torque_nm, plain.trend.motor_torque_nm);
    // With Windows line ends too, as Excel writes them.
    let crlf = marked.replace('\n', "\r\n");
    let with_crlf = read("crlf.csv", &crlf).unwrap();
    assert_eq!(with_crlf.trend.motor_torque_nm, plain.trend.motor_torque_nm);
}

#[test]
fn a_semicolon_separated_file_is_told_to_use_commas() {
    let text = rows(&HEADER.replace(',', ";"), ";", |k| format!("{},5", k));
    let e = read("semi.csv", &text).unwrap_err();
    assert!(e.contains("semi.csv, line 1"), "{e}");
    assert!(
        e.contains("columns are separated by commas, and this header has semicolons"),
        "{e}"
    );
}

#[test]
fn numbers_with_a_decimal_comma_are_told_to_use_a_point() {
    // Quoted, so that the commas inside do not separate: taken for a units row
    // before, "`40,0` is not a speed unit".
    let text = rows(HEADER, ",", |k| format!("\"{},5\"", k)).replace("40.0", "\"40,0\"");
    let e = read("comma.csv", &text).unwrap_err();
    assert!(e.contains("comma.csv, line 2, column 5"), "{e}");
    assert!(
        e.contains("`40,0` is not a number: write its decimal comma as a point"),
        "{e}"
    );
    // In the time column too.
    let text = text.replacen("\n0.0,", "\n\"0,0\",", 1);
    let e = read("comma-time.csv", &text).unwrap_err();
    assert!(e.contains("comma-time.csv, line 2, column 1"), "{e}");
    assert!(
        e.contains("`0,0` is not a time: write its decimal comma as a point"),
        "{e}"
    );
}

#[test]
fn two_columns_of_one_name_are_refused() {
    let text = rows("time_s,top_drive_speed_rpm,torque_nm,torque_nm", ",", |k| {
        format!("{},{}", 100 * k, 200 * k)
    });
    let e = read("twice.csv", &text).unwrap_err();
    assert!(e.contains("twice.csv, line 1"), "{e}");
    assert!(
        e.contains("columns 3 and 4 are both named `torque_nm`"),
        "{e}"
    );
    // One name with a unit and one without is the same name.
    let text = rows(
        "time_s,torque_nm,top_drive_speed_rpm,torque_nm (kN.m)",
        ",",
        |k| format!("{},{}", 100 * k, 200 * k),
    );
    let e = read("twice-units.csv", &text).unwrap_err();
    assert!(
        e.contains("columns 2 and 4 are both named `torque_nm`"),
        "{e}"
    );
}

#[test]
fn a_value_beyond_any_measurement_is_refused_at_its_cell() {
    let text = rows(HEADER, ",", |k| {
        if k == 17 {
            "1e300".into()
        } else {
            format!("{}", 100 * k)
        }
    });
    let e = read("huge.csv", &text).unwrap_err();
    // Row 17 is line 19 (after the header); the torque is the third cell.
    assert!(e.contains("huge.csv, line 19, column 10"), "{e}");
    assert!(e.contains("`1e300` is beyond any measurement"), "{e}");
    // A large torque that a rig could log is read.
    let text = rows(HEADER, ",", |k| {
        if k == 17 { "9.9e5".into() } else { "0".into() }
    });
    assert_eq!(
        read("large.csv", &text).unwrap().trend.motor_torque_nm[17],
        9.9e5
    );
}

#[test]
fn a_name_that_ends_in_its_unit_is_read_in_that_unit() {
    // As the case file's keys do (`length_ft`): the SI name's stem, another unit.
    let si = read("si.csv", &rows(HEADER, ",", |k| format!("{}", 1000 * k))).unwrap();
    let text = rows("time_ms,top_drive_speed_rad_s,torque_knm", ",", |k| {
        format!("{k}")
    })
    .lines()
    .enumerate()
    .map(|(i, l)| match i {
        0 => l.to_string(),
        // 100 ms apart; 40 rad/s is 382 rpm, here 40 rpm is wanted.
        _ => {
            let c: Vec<&str> = l.split(',').collect();
            let ms = (c[0].parse::<f64>().unwrap() * 1000.0).round();
            format!("{ms},{},{}", 40.0 * std::f64::consts::PI / 30.0, c[2])
        }
    })
    .collect::<Vec<_>>()
    .join("\n");
    let suffixed = read("suffixed.csv", &text).unwrap();
    for (a, b) in suffixed.trend.time_s.iter().zip(&si.trend.time_s) {
        assert!((a - b).abs() < 1e-12, "{a} s against {b} s");
    }
    for (a, b) in suffixed
        .trend
        .motor_torque_nm
        .iter()
        .zip(&si.trend.motor_torque_nm)
    {
        assert!((a - b).abs() < 1e-9, "{a} N m against {b} N m");
    }
    let rpm = suffixed.trend.top_drive_speed_rad_s[0] * 30.0 / std::f64::consts::PI;
    assert!((rpm - 40.0).abs() < 1e-12, "{rpm} rpm");
    // A unit beside it that says otherwise is refused, naming both.
    let e = read(
        "both.csv",
        &text.replacen("torque_knm", "torque_knm (N.m)", 1),
    )
    .unwrap_err();
    assert!(
        e.contains("its name `torque_knm` says kN.m and its unit `N.m` another"),
        "{e}"
    );
}

#[test]
fn a_units_row_of_too_few_or_too_many_cells_is_refused_as_a_data_row_is() {
    let body = rows(HEADER, ",", |k| format!("{k}"));
    let (header, data) = body.split_once('\n').unwrap();
    for units in ["s,rpm", "s,rpm,kN.m,m"] {
        let e = read("units.csv", &format!("{header}\n{units}\n{data}")).unwrap_err();
        let n = units.split(',').count();
        assert!(
            e.contains(&format!(
                "units.csv, line 2: a units row of {n} cells, but the header names 3 columns"
            )),
            "{e}"
        );
    }
    // One cell a column, some empty, is read.
    assert!(read("units.csv", &format!("{header}\ns,,N.m\n{data}")).is_ok());
}

#[test]
fn a_device_a_pipe_a_folder_or_a_huge_file_is_refused_unread() {
    // /dev/zero was read until memory ran out; a pipe, for ever.
    let dir = std::env::temp_dir().join(format!("stickslip-unread-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let huge = dir.join("huge.csv");
    // Sparse: 5 GB long, no disk taken.
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(5 << 30)
        .unwrap();
    let cases = [
        (
            std::path::PathBuf::from("/dev/zero"),
            "it is not a regular file",
        ),
        (dir.clone(), "it is a folder"),
        (
            huge.clone(),
            "it holds 5.4 GB, more than the 4.3 GB a text input may have",
        ),
    ];
    for (path, why) in cases {
        if !path.exists() {
            continue;
        }
        let e = record::read(&path, &RecordFormat::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cannot read the record file") && e.contains(why),
            "{e}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
