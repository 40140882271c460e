//! `stickslip fit` on a record as rig software writes it: RPMA and TQA headers, the
//! torque in kN m, a units row. The shipped SI record converted in the test fits to
//! the same estimates as the SI record itself.

use serde_json::Value;
use std::path::Path;

mod common;
use common::{example, ok, stickslip};

/// A cell of the SI record's torque (N m, as written) in kN m, by moving the decimal
/// point: the text, not a float, so nothing is rounded on the way.
fn kilo(cell: &str) -> String {
    let (sign, digits) = match cell.strip_prefix('-') {
        Some(d) => ("-", d),
        None => ("", cell),
    };
    let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
    let int = format!("{int:0>4}");
    let (head, tail) = int.split_at(int.len() - 3);
    format!("{sign}{head}.{tail}{frac}")
}

fn fit(data: &Path, out: &Path) -> Value {
    ok(&[
        "fit",
        &example("well-b-reference.toml"),
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "simulation.cells=100",
        "--starts",
        "1",
        "--jobs",
        "2",
        "--quiet",
    ]);
    serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap()
}

#[test]
fn a_rig_record_in_kn_m_with_mnemonics_fits_as_the_si_record() {
    let dir = common::scratch("rig-formats", "fit");
    let si = example("well-b-startup-record.csv");
    let text = std::fs::read_to_string(&si).unwrap();
    assert_eq!(kilo("1499.7"), "1.4997");
    assert_eq!(kilo("-76.05"), "-0.07605");
    assert_eq!(kilo("22541"), "22.541");
    let mut rig = String::from("TIME,RPMA,TQA (kN.m),BRPM\ns,rpm,,rpm\n");
    let mut rows = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        rig.push_str(&format!("{},{},{},{}\n", c[0], c[1], kilo(c[2]), c[3]));
        rows += 1;
    }
    assert_eq!(rows, 4501);
    let rig_file = dir.join("rig.csv");
    std::fs::write(&rig_file, rig).unwrap();

    let a = fit(Path::new(&si), &dir.join("si"));
    let b = fit(&rig_file, &dir.join("rig"));
    for key in [
        "static_coefficient",
        "dynamic_ratio",
        "threshold_speed_rad_s",
    ] {
        let (x, y) = (
            a["estimates"][key].as_f64().unwrap(),
            b["estimates"][key].as_f64().unwrap(),
        );
        // 1.4997 kN m × 1000 may differ from 1499.7 N m in the last bit (measured: the
        // estimates came out identical).
        assert!((x - y).abs() <= 1e-9 * x.abs(), "{key}: {x} vs {y}");
    }
    let (ea, eb) = (
        a["error"]["objective_nm"].as_f64().unwrap(),
        b["error"]["objective_nm"].as_f64().unwrap(),
    );
    assert!((ea - eb).abs() <= 1e-9 * ea, "objective {ea} vs {eb}");
    assert_eq!(a["simulations"], b["simulations"]);

    // An unknown --torque-unit is refused by the option itself, exit code 2 (that a
    // given unit wins over the header is tested in stickslip-case, tests/formats.rs).
    let bad = stickslip(&[
        "fit",
        &example("well-b-reference.toml"),
        "--data",
        rig_file.to_str().unwrap(),
        "--out",
        dir.join("bad").to_str().unwrap(),
        "--torque-unit",
        "psi",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("`psi` is not a torque unit; use N.m, daN.m, kN.m, ft-lbf or kft-lbf"),
        "{err}"
    );
}
