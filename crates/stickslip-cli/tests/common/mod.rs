//! Helpers shared by the end-to-end tests of the `stickslip` binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_stickslip");

/// Path of a bundled example case.
pub fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
        .display()
        .to_string()
}

/// Run the binary.
pub fn stickslip(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// Run the binary, assert it succeeded, and return its stdout.
pub fn ok(args: &[&str]) -> String {
    let out = stickslip(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// An empty scratch folder for one test, named after the test crate and `name`
/// (left in the temp dir on failure, for a look).
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stickslip-{group}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A CSV's text with its second column, a top-drive speed in rpm, written in rad/s
/// under the same header: a log in rad/s labelled rpm.
#[allow(dead_code)]
pub fn speed_in_rad_s(text: &str) -> String {
    text.lines()
        .map(|l| {
            let mut cells: Vec<String> = l.split(',').map(String::from).collect();
            if let Some(rpm) = cells.get(1).and_then(|c| c.parse::<f64>().ok()) {
                cells[1] = format!("{}", rpm * std::f64::consts::PI / 30.0);
            }
            cells.join(",") + "\n"
        })
        .collect()
}
