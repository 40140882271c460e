//! The shipped examples read as the library's reference problems.
//! `examples/well-b-reference.toml` is a byte-for-byte copy of the case file of the
//! authors' reference run; it must read as `samples::well_b_reference()`.

use std::path::{Path, PathBuf};
use stickslip::samples;
use stickslip_case::{Override, load};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> PathBuf {
    repo().join("examples").join(name)
}

#[test]
fn well_b_reference_example_is_the_reference_sample() {
    let loaded = load(&example("well-b-reference.toml"), &[]).unwrap();
    assert_eq!(loaded.spec, samples::well_b_reference());
}

#[test]
fn well_a_example_is_the_well_a_sample() {
    let loaded = load(&example("well-a.toml"), &[]).unwrap();
    assert_eq!(loaded.spec, samples::well_a());
}

#[test]
fn stop_restart_is_well_a_with_a_schedule() {
    let loaded = load(&example("stop-restart.toml"), &[]).unwrap();
    let mut expected = samples::well_a();
    let spec = &loaded.spec;
    assert_eq!(spec.well, expected.well);
    assert_eq!(spec.string, expected.string);
    assert_eq!(spec.friction, expected.friction);
    let rows = spec.top_drive.setpoint_schedule.clone().unwrap();
    assert_eq!(rows.first(), Some(&[0.0, 60.0]));
    assert!(rows.iter().any(|r| r[0] >= 30.0 && r[1] == 0.0), "stops");
    assert_eq!(rows.last().map(|r| r[1]), Some(60.0), "restarts");
    expected.top_drive.setpoint_rpm = None;
    expected.top_drive.setpoint_schedule = Some(rows);
    assert_eq!(spec.top_drive, expected.top_drive);
}

#[test]
fn well_3d_reads_its_survey_file() {
    let loaded = load(&example("well-3d.toml"), &[]).unwrap();
    let survey = &loaded.spec.well.survey;
    assert_eq!(survey.len(), 33);
    assert_eq!(survey[0], [0.0, 0.0, 0.0]);
    assert!(
        loaded.spec.well.survey_file.is_none(),
        "resolved into survey"
    );
    assert_eq!(
        loaded.survey_file.as_deref(),
        Some(example("well-3d-survey.csv").as_path())
    );
    let azimuths: Vec<f64> = survey.iter().map(|r| r[2]).collect();
    let turn = azimuths.iter().cloned().fold(0.0, f64::max)
        - azimuths[6..].iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(turn >= 90.0, "the well turns by {turn} deg");
    assert_eq!(loaded.case.model.string().sections().len(), 3);
}

#[test]
fn overrides_change_the_resolved_case() {
    let overrides: Vec<Override> = [
        "friction.dynamic_ratio=0.5",
        "string[1].length_m=200",
        "simulation.scheme=characteristic",
        "simulation.profile_times_s=[1, 2.5]",
        "initial.locked_torque_fraction=0.5",
    ]
    .iter()
    .map(|a| a.parse().unwrap())
    .collect();
    let loaded = load(&example("well-a.toml"), &overrides).unwrap();
    let s = &loaded.spec;
    assert_eq!(s.friction.dynamic_ratio, 0.5);
    assert_eq!(s.string[1].length_m, Some(200.0));
    assert_eq!(
        s.simulation.scheme,
        stickslip::spec::SchemeSpec::Characteristic
    );
    assert_eq!(s.simulation.profile_times_s, vec![1.0, 2.5]);
    assert_eq!(s.initial.locked_torque_fraction, 0.5);
    assert_eq!(loaded.case.model.string().sections()[1].length_m(), 200.0);
}

/// The ```toml blocks of a Markdown file.
fn toml_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in markdown.lines() {
        match &mut current {
            None if line.trim_start().starts_with("```toml") => current = Some(String::new()),
            Some(block) if line.trim_start().starts_with("```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

#[test]
fn cases_in_the_readme_and_the_format_doc_are_valid() {
    for doc in ["README.md", "docs/case-format.md"] {
        let text = std::fs::read_to_string(repo().join(doc)).unwrap();
        let blocks = toml_blocks(&text);
        assert!(!blocks.is_empty(), "{doc} has a case");
        for block in blocks {
            if let Err(e) = stickslip_case::load_str(Path::new(doc), block.clone(), &[]) {
                panic!("{doc}: {e}\n{block}");
            }
        }
    }
}

#[test]
fn bit_on_bottom_example_drills_with_the_stiff_pi() {
    let loaded = load(&example("bit-on-bottom.toml"), &[]).unwrap();
    let m = &loaded.case.model;
    let bit = m.bit().friction().expect("on bottom");
    assert!((bit.static_torque_nm() - 6480.0).abs() < 1e-9);
    assert_eq!(
        m.top_drive().controller(),
        stickslip::top_drive::Controller::Pi
    );
    assert_eq!(m.friction().dynamic_ratio(), 1.0);
}
