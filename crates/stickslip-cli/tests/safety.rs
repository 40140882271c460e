//! The user's files and machine are safe (issue #9): no command deletes what it did
//! not write, an interrupted run leaves nothing behind, a run that would exhaust the
//! machine is refused in seconds with the figures, sweep and merge lose no run, and
//! every bad option exits with code 2 naming it.

mod common;

use common::{BIN, example, ok, scratch, stickslip};
use std::fs;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Assert `o` is a refusal: exit 2 and every one of `words` in the message.
fn refused(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for w in words {
        assert!(e.contains(w), "no {w:?} in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
}

/// Names in a folder, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

const SHORT: [&str; 4] = [
    "--set",
    "simulation.duration_s=4",
    "--set",
    "simulation.cells=100",
];

#[test]
fn an_output_folder_holding_an_input_or_the_users_files_is_refused() {
    let dir = scratch("safety", "inputs");
    let case = dir.join("case.toml");
    fs::copy(example("well-a.toml"), &case).unwrap();
    fs::write(dir.join("notes.txt"), "mine").unwrap();
    let c = case.to_str().unwrap();
    // --out is the folder of the case file.
    let o = stickslip(&["simulate", c, "--out", dir.to_str().unwrap(), "--no-plots"]);
    refused(&o, &["holds the input"]);
    // --out is a folder of the user's with other files.
    let theirs = dir.join("theirs");
    fs::create_dir(&theirs).unwrap();
    fs::write(theirs.join("report.docx"), "x").unwrap();
    let o = stickslip(&["bode", c, "--out", theirs.to_str().unwrap()]);
    refused(&o, &["report.docx", "did not write"]);
    // The fit's record inside --out.
    let record = dir.join("rig.csv");
    fs::copy(example("well-b-startup-record.csv"), &record).unwrap();
    let o = stickslip(&[
        "fit",
        &example("well-b-reference.toml"),
        "--data",
        record.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    refused(&o, &["holds the input", "rig.csv"]);
    // The working folder, as an absolute path and as ../NAME from inside it.
    let o = Command::new(BIN)
        .current_dir(&dir)
        .args(["simulate", c, "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    refused(&o, &["working folder"]);
    let up = format!("../{}", dir.file_name().unwrap().to_string_lossy());
    let o = Command::new(BIN)
        .current_dir(&dir)
        .args(["simulate", c, "--out", &up])
        .output()
        .unwrap();
    refused(&o, &["working folder"]);
    // A symbolic link.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&theirs, dir.join("link")).unwrap();
        let o = stickslip(&["simulate", c, "--out", dir.join("link").to_str().unwrap()]);
        refused(&o, &["symbolic link"]);
        assert!(dir.join("link").is_symlink());
    }
    // Another command's output is not replaced either.
    let sim = dir.join("sim");
    let mut args = vec!["simulate", c, "--out", sim.to_str().unwrap(), "--no-plots"];
    args.extend(SHORT);
    ok(&args);
    let o = stickslip(&["bode", c, "--out", sim.to_str().unwrap()]);
    refused(&o, &["output of `stickslip simulate`"]);
    // Everything is where it was.
    assert_eq!(fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
    assert_eq!(
        fs::read(&case).unwrap(),
        fs::read(example("well-a.toml")).unwrap()
    );
    assert_eq!(
        fs::read(&record).unwrap(),
        fs::read(example("well-b-startup-record.csv")).unwrap()
    );
    assert_eq!(fs::read_to_string(theirs.join("report.docx")).unwrap(), "x");
    assert!(sim.join("trend.csv").exists());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn runs_that_would_exhaust_the_machine_are_refused_in_seconds() {
    let a = example("well-a.toml");
    let start = Instant::now();
    let o = stickslip(&["validate", &a, "--set", "simulation.cells=1000000000"]);
    // A billion cells exceed both limits, and the refusal names both.
    refused(
        &o,
        &[
            "memory",
            "1000000000 cells",
            "of computing",
            "--max-memory and --max-hours",
        ],
    );
    let o = stickslip(&["validate", &a, "--set", "simulation.cells=10000000"]);
    refused(&o, &["days", "--max-hours"]);
    let dir = scratch("safety", "resources");
    let out = dir.join("run");
    // A fit is refused for the trials it would run: the record's 45 s (4501 rows at
    // the controller's 0.01 s), not the case's own 60 s (6001).
    let o = stickslip(&[
        "fit",
        &example("well-b-reference.toml"),
        "--data",
        &example("well-b-startup-record.csv"),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "simulation.cells=100000000",
    ]);
    refused(
        &o,
        &[
            "memory",
            "100000000 cells",
            "4501 trend rows",
            "--max-memory",
        ],
    );
    let o = stickslip(&[
        "simulate",
        &a,
        "--out",
        out.to_str().unwrap(),
        "--set",
        "simulation.duration_s=1e7",
        "--max-hours",
        "1",
    ]);
    refused(&o, &["computing", "the limit is 1.0 h"]);
    let o = stickslip(&[
        "simulate",
        &a,
        "--out",
        out.to_str().unwrap(),
        "--max-memory",
        "100k",
    ]);
    refused(&o, &["memory", "100 kB (--max-memory)"]);
    let o = stickslip(&[
        "sweep",
        &a,
        "--vary",
        "friction.dynamic_ratio=0.5:1:100000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["N must be a whole number from 1 to 10000"]);
    let o = stickslip(&[
        "sweep",
        &a,
        "--vary",
        "friction.dynamic_ratio=0.5:1:5000",
        "--vary",
        "top_drive.setpoint_rpm=10:100:5000",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["5000 × 5000 runs", "at most 1000000"]);
    let o = stickslip(&[
        "bode",
        &a,
        "--out",
        out.to_str().unwrap(),
        "--points",
        "1e9",
    ]);
    refused(&o, &["--points"]);
    let o = stickslip(&[
        "bode",
        &a,
        "--out",
        out.to_str().unwrap(),
        "--max-frequency-hz",
        "1e7",
    ]);
    refused(&o, &["--max-frequency-hz", "frequencies"]);
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(entries(&dir), Vec::<String>::new(), "nothing written");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn degenerate_options_get_a_clear_error() {
    let a = example("well-a.toml");
    let dir = scratch("safety", "degenerate");
    let out = dir.join("run");
    let o = out.to_str().unwrap();
    let cases: [(Vec<&str>, &[&str]); 9] = [
        (
            vec![
                "simulate",
                &a,
                "--out",
                o,
                "--set",
                "simulation.output_period_s=100",
            ],
            &["simulation.output_period_s", "must not be longer"],
        ),
        (
            vec![
                "simulate",
                &a,
                "--out",
                o,
                "--set",
                "simulation.duration_s=1e-9",
            ],
            &["simulation.duration_s", "at least one controller period"],
        ),
        (vec!["bode", &a, "--out", o, "--points", "0"], &["--points"]),
        (
            vec!["bode", &a, "--out", o, "--max-frequency-hz", "-1"],
            &["--max-frequency-hz"],
        ),
        (
            vec![
                "sweep",
                &a,
                "--out",
                o,
                "--vary",
                "friction.dynamic_ratio=0.5,0.6",
                "--vary",
                "friction.dynamic_ratio=0.7",
            ],
            &["varied twice"],
        ),
        (
            vec![
                "sweep",
                &a,
                "--out",
                o,
                "--vary",
                "friction.dynamic_ratio=0.7:0.7:3",
            ],
            &["START = STOP"],
        ),
        (
            vec![
                "sweep",
                &a,
                "--out",
                o,
                "--vary",
                "friction.dynamic_ratio=0.5:1:3",
                "--jobs",
                "0",
            ],
            &["--jobs"],
        ),
        (
            vec!["validation", &a, "--out", o, "--rpm", "0"],
            &["--rpm", "greater than 0"],
        ),
        (
            vec![
                "fit",
                &a,
                "--data",
                "missing.csv",
                "--out",
                o,
                "--mu-bounds",
                "-1:1",
            ],
            &["missing.csv"],
        ),
    ];
    for (args, words) in cases {
        let r = stickslip(&args);
        refused(&r, words);
        assert!(!stderr(&r).contains("'-- -1'"), "{}", stderr(&r));
    }
    assert_eq!(entries(&dir), Vec::<String>::new(), "nothing written");
    fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_nothing_and_leftovers_are_cleared() {
    let dir = scratch("safety", "signal");
    let out = dir.join("run");
    // A dead process's partial folder (no pid is this large on Linux).
    let stale = dir.join(".run.partial-999999999");
    fs::create_dir(&stale).unwrap();
    fs::write(stale.join("trend.csv"), "half").unwrap();
    let mut child = Command::new(BIN)
        .args([
            "simulate",
            &example("well-a.toml"),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--set",
            "simulation.duration_s=3000",
        ])
        .spawn()
        .unwrap();
    // Wait until it is writing (its partial folder exists), then stop it.
    let partial = dir.join(format!(".run.partial-{}", child.id()));
    let start = Instant::now();
    while !partial.exists() && start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(partial.exists(), "the run started writing");
    assert!(!stale.exists(), "the dead process's leftover was removed");
    std::thread::sleep(Duration::from_millis(200));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert_eq!(entries(&dir), Vec::<String>::new(), "nothing left behind");
    fs::remove_dir_all(&dir).unwrap();
}

/// Stopped with its output piped to a reader that is gone (`stickslip sweep … | tail`
/// with both stopped by the same signal), a run still stops at once, with 130 and
/// nothing left behind: its message to the closed stderr used to panic the signal
/// handler before the exit (exit 101 for `simulate`; a sweep ran on, deaf to every
/// later signal).
#[cfg(unix)]
#[test]
fn an_interrupted_run_whose_output_pipe_is_closed_still_stops() {
    let dir = scratch("safety", "signal-pipe");
    let out = dir.join("run");
    let mut child = Command::new(BIN)
        .args([
            "simulate",
            &example("well-a.toml"),
            "--out",
            out.to_str().unwrap(),
            "--set",
            "simulation.duration_s=3000",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let partial = dir.join(format!(".run.partial-{}", child.id()));
    let start = Instant::now();
    while !partial.exists() && start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(partial.exists(), "the run started writing");
    drop(child.stdout.take());
    drop(child.stderr.take());
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if start.elapsed() > Duration::from_secs(10) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    assert_eq!(
        status.and_then(|s| s.code()),
        Some(130),
        "stopped by the signal"
    );
    assert_eq!(entries(&dir), Vec::<String>::new(), "nothing left behind");
    fs::remove_dir_all(&dir).unwrap();
}

/// A 4-run sweep of Well A (short runs), in shards of 2 when `shard` is given.
fn sweep(out: &Path, shard: Option<&str>) -> Output {
    let mut args = vec![
        "sweep".to_string(),
        example("well-a.toml"),
        "--vary".into(),
        "friction.dynamic_ratio=0.6,0.7,0.8,0.9".into(),
        "--out".into(),
        out.display().to_string(),
        "--no-plots".into(),
        "--quiet".into(),
    ];
    args.extend(SHORT.iter().map(|s| s.to_string()));
    if let Some(s) = shard {
        args.extend(["--shard".to_string(), s.to_string()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    stickslip(&args)
}

#[test]
fn sweep_and_merge_lose_no_run() {
    let dir = scratch("safety", "merge");
    let a = dir.join("a");
    let b = dir.join("b");
    assert!(sweep(&a, Some("1/2")).status.success());
    assert!(sweep(&b, Some("2/2")).status.success());
    let shard_a = a.join("sweep-shard-1-of-2.csv");
    let shard_b = b.join("sweep-shard-2-of-2.csv");
    let merge_into = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "merge",
            shard_a.to_str().unwrap(),
            shard_b.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ];
        args.extend(extra);
        stickslip(&args)
    };
    let merged = dir.join("m");
    let o = merge_into(&merged, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines = |p: &Path| {
        fs::read_to_string(p.join("sweep.csv"))
            .unwrap()
            .lines()
            .count()
    };
    assert_eq!(lines(&merged), 5);
    let fresh = dir.join("m2");
    let merge = |extra: &[&str]| merge_into(&fresh, extra);
    // One shard alone: every run of the other is listed as missing; refused.
    let o = stickslip(&[
        "merge",
        shard_a.to_str().unwrap(),
        "--out",
        dir.join("m1").to_str().unwrap(),
    ]);
    refused(&o, &["2 of the sweep's 4 runs", "missing: 1, 3"]);
    // The last row cut off: that run is missing, not silently lost. Rows are written
    // as runs finish, so the last row is run 1 or run 3.
    let text = fs::read_to_string(&shard_b).unwrap();
    let last = text.trim_end().rfind('\n').unwrap() + 1;
    let last_run = text[last..].split(',').next().unwrap().to_string();
    assert!(last_run == "1" || last_run == "3", "{text}");
    let cut = &text[..last + 20];
    fs::write(&shard_b, cut).unwrap();
    let o = merge(&[]);
    refused(
        &o,
        &["3 of the sweep's 4 runs", &format!("missing: {last_run}")],
    );
    let o = merge(&["--allow-missing"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 of 4 runs missing"), "{}", stderr(&o));
    // Merged again into the complete table: that run is kept, not lost.
    let o = merge_into(&merged, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(lines(&merged), 5);
    // A table of another sweep in --out is refused, not replaced.
    let other = dir.join("other");
    let mut args = vec![
        "sweep".to_string(),
        example("well-a.toml"),
        "--vary".into(),
        "friction.dynamic_ratio=0.5,0.6".into(),
        "--out".into(),
        other.display().to_string(),
        "--no-plots".into(),
        "--quiet".into(),
    ];
    args.extend(SHORT.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    assert!(stickslip(&args).status.success());
    let before = fs::read_to_string(other.join("sweep.csv")).unwrap();
    let o = merge_into(&other, &["--allow-missing"]);
    refused(&o, &["another sweep"]);
    assert_eq!(fs::read_to_string(other.join("sweep.csv")).unwrap(), before);
    // A corrupted middle row is refused by merge, and run again on resume.
    let text = fs::read_to_string(&shard_a).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cells: Vec<&str> = lines[1].split(',').collect();
    cells[3] = "1.2.3";
    let bad = cells.join(",");
    let corrupt = format!("{}\n{bad}\n{}\n", lines[0], lines[2]);
    fs::write(&shard_a, &corrupt).unwrap();
    let o = merge(&["--allow-missing"]);
    refused(&o, &["line 2", "`1.2.3` is not a number"]);
    let o = sweep(&a, Some("1/2"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the run is done again"),
        "{}",
        stderr(&o)
    );
    let fixed = fs::read_to_string(&shard_a).unwrap();
    assert_eq!(fixed.lines().count(), 3, "{fixed}");
    assert!(!fixed.contains("1.2.3"));
    fs::remove_dir_all(&dir).unwrap();
}
