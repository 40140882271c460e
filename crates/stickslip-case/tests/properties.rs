//! Property tests of the readers: the case parser, `--set` overrides and the record
//! CSV never panic on any input, and every error says where the problem is (the
//! file and, for a syntax error or a bad record line, the line). Case counts are
//! kept small so that the whole file runs in well under a second
//! (`PROPTEST_CASES=20000` for a longer search); a failure leaves its input in
//! `proptest-regressions/properties.txt`, which is committed and replayed first.

use proptest::prelude::*;
use proptest::sample::Index;
use std::path::Path;
use stickslip_case::record::{RecordFormat, parse as parse_record};
use stickslip_case::{CaseError, Location, Override, load_str};

/// The shipped examples whose survey is inline (no file to find).
const CASES: [(&str, &str); 3] = [
    ("well-a.toml", include_str!("../../../examples/well-a.toml")),
    (
        "well-b-reference.toml",
        include_str!("../../../examples/well-b-reference.toml"),
    ),
    (
        "stop-restart.toml",
        include_str!("../../../examples/stop-restart.toml"),
    ),
];

/// `cases` per property, or `PROPTEST_CASES` from the environment for a longer run.
fn config(cases: u32) -> ProptestConfig {
    let default = ProptestConfig::default();
    match std::env::var_os("PROPTEST_CASES") {
        Some(_) => default,
        None => ProptestConfig { cases, ..default },
    }
}

/// An error of reading `file` (whose text has `lines` lines) says where: a file
/// location naming `file` (a syntax error also with its line, which lies in the
/// text), or the `--set` argument, or the survey file it could not read.
fn assert_located(e: &CaseError, file: &str, lines: usize) {
    let message = e.to_string();
    let check_file = |at: &Location, need_line: bool| match at {
        Location::File { path, line, .. } => {
            assert_eq!(path, Path::new(file), "{message}");
            assert!(!need_line || line.is_some(), "no line: {message}");
            if let Some(l) = line {
                assert!(
                    *l >= 1 && *l <= lines.max(1),
                    "line {l} of {lines}: {message}"
                );
            }
            assert!(message.starts_with(file), "{message}");
        }
        Location::Override { arg } => assert!(message.contains(arg.as_str()), "{message}"),
    };
    match e {
        CaseError::Syntax { at, .. } => check_file(at, true),
        CaseError::Schema { at, .. } | CaseError::Model { at, .. } => check_file(at, false),
        // A mutated `survey_file` names a file that is not there, or one that is
        // not a survey.
        CaseError::Read { path, .. } => assert!(message.starts_with(&path.display().to_string())),
        CaseError::Survey { .. } => assert!(!message.is_empty()),
        CaseError::BadOverride { arg, .. } => assert!(message.contains(arg.as_str())),
        other => panic!("not an error of reading a case: {other}"),
    }
}

/// One edit of a case file's bytes.
#[derive(Debug, Clone)]
enum Edit {
    /// Remove up to 40 bytes from a place.
    Delete(Index, usize),
    /// Insert text at a place.
    Insert(Index, String),
    /// Replace a whole line.
    ReplaceLine(Index, String),
    /// Repeat a line just below itself.
    DuplicateLine(Index),
}

fn fragment() -> impl Strategy<Value = String> {
    prop_oneof![
        "[ -~]{0,16}",
        "[\\[\\]=\",.#\n 0-9a-z_-]{0,12}",
        Just("-1e400".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-0.0".to_string()),
        Just("1e308".to_string()),
        Just("99999999999999999999".to_string()),
        Just("[[string]]\n".to_string()),
        Just("[well]\n".to_string()),
        Just("= [".to_string()),
        Just("\"".to_string()),
        Just("°".to_string()),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<Index>(), 1..40usize).prop_map(|(i, n)| Edit::Delete(i, n)),
        (any::<Index>(), fragment()).prop_map(|(i, t)| Edit::Insert(i, t)),
        (any::<Index>(), fragment()).prop_map(|(i, t)| Edit::ReplaceLine(i, t)),
        any::<Index>().prop_map(Edit::DuplicateLine),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for e in edits {
        match e {
            Edit::Delete(i, n) => {
                let at = i.index(bytes.len() + 1);
                let end = (at + n).min(bytes.len());
                bytes.drain(at..end);
            }
            Edit::Insert(i, t) => {
                let at = i.index(bytes.len() + 1);
                bytes.splice(at..at, t.bytes());
            }
            Edit::ReplaceLine(i, _) | Edit::DuplicateLine(i) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                if lines.is_empty() {
                    continue;
                }
                let k = i.index(lines.len());
                match e {
                    Edit::ReplaceLine(_, t) => lines[k] = t.clone(),
                    _ => lines.insert(k, lines[k].clone()),
                }
                bytes = (lines.join("\n") + "\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn line_count(text: &str) -> usize {
    text.split('\n').count()
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn case_parser_never_panics_on_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let lines = line_count(&text);
        if let Err(e) = load_str(Path::new("case.toml"), text, &[]) {
            assert_located(&e, "case.toml", lines);
        }
    }

    #[test]
    fn case_parser_never_panics_on_toml_like_text(text in "([a-z_.\\[\\]]{1,12} = [-0-9.e\"a-z\\[\\], ]{0,16}\n){0,12}") {
        let lines = line_count(&text);
        if let Err(e) = load_str(Path::new("case.toml"), text, &[]) {
            assert_located(&e, "case.toml", lines);
        }
    }

    #[test]
    fn mutated_examples_never_panic_and_their_errors_say_where(
        which in 0..CASES.len(),
        edits in proptest::collection::vec(edit(), 1..4),
    ) {
        let (name, text) = CASES[which];
        let text = apply(text, &edits);
        let lines = line_count(&text);
        if let Err(e) = load_str(Path::new(name), text, &[]) {
            assert_located(&e, name, lines);
        }
    }

    #[test]
    fn any_override_argument_never_panics(
        arg in prop_oneof![
            ".{0,40}",
            "[a-z_]{1,10}(\\.[a-z_]{1,16}|\\[[0-9]{1,3}\\]){0,3}=[ -~]{0,20}",
            "(friction|simulation|top_drive|string\\[1\\]|well)\\.[a-z_]{1,24}=[-0-9.e\\[\\], a-z\"]{0,16}",
        ],
    ) {
        match arg.parse::<Override>() {
            Err(e) => {
                match &e {
                    CaseError::BadOverride { arg: a, .. } => prop_assert_eq!(a, &arg),
                    other => panic!("a bad --set is a BadOverride: {other}"),
                }
            }
            Ok(o) => {
                prop_assert_eq!(&o.arg, &arg);
                let (name, text) = CASES[0];
                if let Err(e) = load_str(Path::new(name), text.to_string(), &[o]) {
                    assert_located(&e, name, line_count(text));
                }
            }
        }
    }

    #[test]
    fn a_valid_numeric_override_round_trips(
        ratio in 0.0..=1.0f64,
        mu in 0.0..2.0f64,
        kp in 0.0..1e7f64,
        bha in 1.0..2000.0f64,
        duration in 0.01..1e4f64,
        cells in 2..100_000usize,
    ) {
        // `{:?}` writes the shortest text that reads back as the same f64.
        let args = [
            format!("friction.dynamic_ratio={ratio:?}"),
            format!("friction.static_coefficient={mu:?}"),
            format!("top_drive.kp_nm_s_per_rad={kp:?}"),
            format!("string[1].length_m={bha:?}"),
            format!("simulation.duration_s={duration:?}"),
            format!("simulation.cells={cells}"),
        ];
        let overrides: Vec<Override> = args.iter().map(|a| a.parse().unwrap()).collect();
        let (name, text) = CASES[0];
        let loaded = load_str(Path::new(name), text.to_string(), &overrides).unwrap();
        let s = &loaded.spec;
        prop_assert_eq!(s.friction.dynamic_ratio.to_bits(), ratio.to_bits());
        prop_assert_eq!(s.friction.static_coefficient.to_bits(), mu.to_bits());
        prop_assert_eq!(s.top_drive.kp_nm_s_per_rad.to_bits(), kp.to_bits());
        prop_assert_eq!(s.string[1].length_m.map(f64::to_bits), Some(bha.to_bits()));
        prop_assert_eq!(s.simulation.duration_s.to_bits(), duration.to_bits());
        prop_assert_eq!(s.simulation.cells, cells);
        // And into the validated model.
        let m = &loaded.case.model;
        prop_assert_eq!(m.friction().dynamic_ratio(), ratio);
        prop_assert_eq!(m.top_drive().kp_nm_s_per_rad(), kp);
        prop_assert_eq!(m.string().sections()[1].length_m(), bha);
        prop_assert_eq!(loaded.case.run.duration_s(), duration);
    }
}

/// A record of `rows` good rows at 100 Hz, with its header on line 1.
fn good_record(rows: usize) -> Vec<String> {
    let mut lines = vec!["time_s,top_drive_speed_rpm,torque_nm".to_string()];
    for i in 0..rows {
        lines.push(format!(
            "{:.2},{:.3},{:.1}",
            i as f64 * 0.01,
            40.0 * (1.0 - (-(i as f64) * 0.01).exp()),
            1000.0 + i as f64
        ));
    }
    lines
}

/// An error of reading a record names the file; one about a line names that line,
/// within the text; only an empty record and one of too few rows are the whole file's.
fn assert_record_error_located(e: &CaseError, lines: usize) -> Option<usize> {
    let message = e.to_string();
    let CaseError::Record { at, .. } = e else {
        panic!("not a record error: {message}");
    };
    assert!(message.starts_with("rec.csv"), "{message}");
    match at.as_ref() {
        Location::File { line: Some(l), .. } => {
            assert!(*l >= 1 && *l <= lines, "line {l} of {lines}: {message}");
            Some(*l)
        }
        Location::File { line: None, .. } => {
            assert!(
                message.contains("the file is empty")
                    || message.contains("a record needs at least"),
                "a whole-file error that is neither empty nor short: {message}"
            );
            None
        }
        Location::Override { .. } => panic!("{message}"),
    }
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn record_reader_never_panics_on_any_text(text in prop_oneof![
        ".{0,300}",
        "([-0-9.,e \"#a-z_]{0,30}\n){0,40}",
    ]) {
        let lines = line_count(&text);
        if let Err(e) = parse_record(Path::new("rec.csv"), text, &RecordFormat::default()) {
            assert_record_error_located(&e, lines);
        }
    }

    #[test]
    fn record_reader_never_panics_on_a_csv_of_any_cells(
        cells in proptest::collection::vec(proptest::collection::vec("[-0-9.e ]{0,8}", 3), 0..60),
    ) {
        let mut lines = vec!["time_s,top_drive_speed_rpm,torque_nm".to_string()];
        lines.extend(cells.iter().map(|r| r.join(",")));
        let text = lines.join("\n");
        if let Err(e) = parse_record(Path::new("rec.csv"), text, &RecordFormat::default()) {
            assert_record_error_located(&e, lines.len());
        }
    }

    #[test]
    fn a_bad_cell_is_reported_on_its_line(
        rows in 20..80usize,
        row in any::<Index>(),
        column in 0..3usize,
        bad in prop_oneof!["[a-zA-Z_!?;:]{1,8}", Just(String::new()), Just(" ".to_string()), "[0-9]{1,3},[0-9]{1,3}"],
    ) {
        let mut lines = good_record(rows);
        let k = 1 + row.index(rows); // a data line (0-based in `lines`)
        let mut fields: Vec<String> = lines[k].split(',').map(str::to_string).collect();
        fields[column] = bad.clone();
        lines[k] = fields.join(",");
        let text = lines.join("\n") + "\n";
        let e = parse_record(Path::new("rec.csv"), text, &RecordFormat::default())
            .expect_err("a cell that is not a number is an error");
        let line = assert_record_error_located(&e, lines.len());
        prop_assert_eq!(line, Some(k + 1), "{}", e);
    }
}

proptest! {
    #![proptest_config(config(128))]

    /// A LAS file of any lines after its ~Version line: no panic, and every error
    /// names a line of the file (or is a record too short).
    #[test]
    fn las_reader_never_panics_and_names_the_line(
        body in "([-0-9.:~ACOPVW# a-zA-Z]{0,24}\n){0,30}",
    ) {
        let text = format!("~Version\n VERS. 2.0 :\n{body}");
        let lines = line_count(&text);
        if let Err(e) = parse_record(Path::new("rec.csv"), text, &RecordFormat::default()) {
            assert_record_error_located(&e, lines);
        }
    }
}
