//! The JSV19 compatibility mode against the public code itself: `examples/jsv19-coupled.toml`
//! is the default run of Aarsnes & van de Wouw's `Coupled/MAIN.m` (2000 m, 30 rpm,
//! 30 m/h, 1000 cells, 25 s), and `tests/data/jsv19-default-octave.csv` that run
//! under GNU Octave 7.3 (every fifth output, 15 ms apart; the README says how
//! it was made). Cases the code cannot run are refused naming the key.

mod common;

use common::{example, ok, scratch, stickslip};

/// Rows of a CSV file with a header, as numbers.
fn rows(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// RMS of `a − b` over RMS of `b`.
fn relative_rms(a: &[f64], b: &[f64]) -> f64 {
    let err: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let norm: f64 = b.iter().map(|y| y * y).sum();
    (err / norm).sqrt()
}

/// First time after 0.1 s that a series rises above `level`.
fn first_above(t: &[f64], x: &[f64], level: f64) -> f64 {
    let i = t.iter().zip(x).position(|(&t, &v)| t > 0.1 && v > level);
    t[i.unwrap()]
}

#[test]
fn the_default_run_reproduces_the_public_code_under_octave() {
    let dir = scratch("jsv19", "default");
    let out = dir.join("out");
    ok(&[
        "simulate",
        &example("jsv19-coupled.toml"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
    ]);
    let (header, trend) = rows(&std::fs::read_to_string(out.join("trend.csv")).unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (_, reference) = rows(include_str!("data/jsv19-default-octave.csv"));
    // The trend has every output (3 ms); the reference every fifth.
    assert_eq!(trend.len(), 8334);
    assert_eq!(reference.len(), 1667);
    let ours: Vec<&Vec<f64>> = trend.iter().step_by(5).collect();
    let time: Vec<f64> = reference.iter().map(|r| r[0]).collect();
    for (o, r) in ours.iter().zip(&reference) {
        assert!((o[col("time_s")] - r[0]).abs() < 1e-9);
    }
    let series = |name: &str, scale: f64| -> Vec<f64> {
        ours.iter().map(|r| r[col(name)] * scale).collect()
    };
    let reference_of = |j: usize| -> Vec<f64> { reference.iter().map(|r| r[j]).collect() };
    let omega = series("bit_speed_rpm", std::f64::consts::PI / 30.0);
    let v = series("bit_axial_speed_m_s", 1.0);
    let d = series("depth_of_cut_m", 1.0);
    // The issue asks for 2 % RMS on the bit speeds; the limits sit at about five
    // times what is achieved (in the comments). The rest is the order of the
    // damping in the up-going invariant (the code damps β with the new α) and the
    // digits trend.csv prints (1e-6 m/s, 1e-6 rpm).
    let e_omega = relative_rms(&omega, &reference_of(2));
    let e_v = relative_rms(&v, &reference_of(1));
    // The code reports d of the last sub-step and 0 at t = 0.
    let e_d = relative_rms(&d[1..], &reference_of(3)[1..]);
    assert!(e_omega < 1.5e-3, "bit speed: relative RMS {e_omega:e}"); // 3.1e-4
    assert!(e_v < 1e-2, "bit axial speed: relative RMS {e_v:e}"); // 1.9e-3
    assert!(e_d < 5e-4, "depth of cut: relative RMS {e_d:e}"); // 1.0e-4
    // The bit sticks at once (the speed starts at the top's) and slips at the same time as the code's (to a sample).
    let slip = first_above(&time, &omega, 1.0);
    let slip_ref = first_above(&time, &reference_of(2), 1.0);
    assert!(slip > 2.0, "slips at {slip} s");
    assert!(
        (slip - slip_ref).abs() <= 0.015,
        "slips at {slip} s, the code at {slip_ref} s"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `validate` on the example with `overrides` (`key=value`, `key=value`...) exits
/// with 2 and names `key`.
fn refused(overrides: &[&str], key: &str) {
    let mut args = vec!["validate"];
    let example = example("jsv19-coupled.toml");
    args.push(&example);
    for o in overrides {
        args.extend(["--set", o]);
    }
    let out = stickslip(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{overrides:?}: {err}");
    assert!(
        err.contains(key) && err.contains("jsv19"),
        "{overrides:?}: {err}"
    );
}

/// `text` without the table `header` (up to the next table).
fn without_table(text: &str, header: &str) -> String {
    let (head, rest) = text.split_once(header).unwrap();
    let next = rest.find("\n[").unwrap();
    format!("{head}{}", &rest[next + 1..])
}

#[test]
fn cases_the_code_cannot_run_are_refused_naming_the_key() {
    refused(
        &["well.survey=[[0.0,0.0,0.0],[1000.0,10.0,0.0],[2000.0,10.0,0.0]]"],
        "well.survey[1]",
    );
    refused(&["top_drive.setpoint_rpm=0.0"], "top_drive.setpoint_rpm");
    refused(
        &["top_drive.setpoint_filter_s=1.0"],
        "top_drive.setpoint_filter_s",
    );
    refused(
        &["initial.locked_torque_fraction=0.5"],
        "initial.locked_torque_fraction",
    );
    // Edits the command line cannot make: a table less, a key swapped.
    let text = std::fs::read_to_string(example("jsv19-coupled.toml")).unwrap();
    let dir = scratch("jsv19", "refused");
    for (edited, key) in [
        (without_table(&text, "[bit_rock]"), "bit_rock"),
        (
            text.replace(
                "setpoint_rpm = 30.0",
                "setpoint_schedule = [[0.0, 0.0], [5.0, 30.0]]",
            ),
            "top_drive.setpoint_schedule",
        ),
        (
            text.replace(
                "block_speed_m_per_h = 30.0",
                "block_speed_schedule = [[0.0, 0.0], [5.0, 30.0]]",
            ),
            "hoist.block_speed_schedule",
        ),
        (
            text.replace("[[string]]", "[[string]]\nlength_m = 1000.0")
                + "\n[[string]]\nod_m = 0.127\nid_m = 0.108\nshear_modulus_pa = 77e9\ndensity_kg_m3 = 8000.0\n",
            "string",
        ),
    ] {
        let case = dir.join("case.toml");
        std::fs::write(&case, &edited).unwrap();
        let out = stickslip(&["validate", case.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{key}: {err}");
        assert!(err.contains(key) && err.contains("jsv19"), "{key}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    // The example itself is accepted.
    ok(&["validate", &example("jsv19-coupled.toml")]);
}
