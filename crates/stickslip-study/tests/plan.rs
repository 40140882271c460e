//! The sweep plan: product order, shards, fingerprint, resume, and a run's row.

use std::path::Path;
use stickslip_case::Override;
use stickslip_study::{
    CaseSource, EXAMPLE_CASE, Fingerprint, Plan, PlanError, Row, Shard, Status, Table, Vary, run,
};

fn case() -> CaseSource {
    CaseSource::text(Path::new("example.toml"), EXAMPLE_CASE.into())
}

fn set(args: &[&str]) -> Vec<Override> {
    args.iter()
        .map(|a| a.parse().expect("an override"))
        .collect()
}

/// Short, coarse runs: a run takes milliseconds.
const FAST: [&str; 2] = ["simulation.duration_s=4", "simulation.cells=20"];

fn plan(vary: &[&str]) -> Plan {
    let vary = vary
        .iter()
        .map(|v| Vary::parse(v).expect("a --vary"))
        .collect();
    Plan::new(case(), set(&FAST), vary).expect("a plan")
}

#[test]
fn runs_are_the_product_with_the_first_key_slowest() {
    let p = plan(&[
        "friction.dynamic_ratio=0.5:0.7:3",
        "simulation.scheme=upwind,characteristic",
    ]);
    assert_eq!(p.len(), 6);
    let all: Vec<Vec<&str>> = (0..p.len()).map(|i| p.values(i)).collect();
    assert_eq!(
        all,
        [
            ["0.5", "upwind"],
            ["0.5", "characteristic"],
            ["0.6", "upwind"],
            ["0.6", "characteristic"],
            ["0.7", "upwind"],
            ["0.7", "characteristic"],
        ]
    );
    assert_eq!(
        p.header()[..4],
        [
            "run",
            "friction.dynamic_ratio",
            "simulation.scheme",
            "status"
        ]
    );
    assert_eq!(p.header().len(), 1 + 2 + stickslip_study::COLUMNS.len());
    // A run's overrides: the base ones, then the varied keys, named as from --vary.
    let o = p.overrides(3).unwrap();
    assert_eq!(o.len(), 4);
    assert_eq!(o[2].arg, "friction.dynamic_ratio=0.6 (from --vary)");
    assert_eq!(o[3].value, "characteristic");
    assert!(matches!(
        p.overrides(6),
        Err(PlanError::NoSuchRun { run: 6, len: 6 })
    ));
}

#[test]
fn every_run_is_in_exactly_one_shard() {
    let p = plan(&[
        "friction.dynamic_ratio=0.5:1.0:6",
        "top_drive.setpoint_rpm=40,60,80,100,120,140,160",
    ]);
    assert_eq!(p.len(), 42);
    for n in 1..=9 {
        let mut seen = vec![0; p.len()];
        for i in 1..=n {
            let runs = p.shard(Shard::new(i, n).unwrap());
            assert!(runs.windows(2).all(|w| w[1] - w[0] == n), "interleaved");
            assert!(runs.iter().all(|r| r % n == i - 1));
            for r in runs {
                seen[r] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{n} shards: {seen:?}");
    }
    assert_eq!(p.shard(Shard::new(2, 4).unwrap())[..3], [1, 5, 9]);
    assert!(Shard::new(0, 4).is_err() && Shard::new(5, 4).is_err());
    assert_eq!("3/8".parse::<Shard>(), Ok(Shard { index: 3, count: 8 }));
    assert!("0/8".parse::<Shard>().is_err() && "3-8".parse::<Shard>().is_err());
    assert_eq!(
        Shard::new(3, 8).unwrap().table_name(),
        "sweep-shard-3-of-8.csv"
    );
}

#[test]
fn a_pinned_plan_keeps_its_fingerprint() {
    // The value `stickslip sweep` of the first release wrote for this plan into
    // sweep.fingerprint (same case text, --set and --vary): a change of the scheme
    // would make existing sweep folders refuse to resume.
    let vary = [
        "friction.dynamic_ratio=0.6,1.0",
        "top_drive.setpoint_rpm=40:80:3",
    ];
    let p = plan(&vary);
    assert_eq!(p.fingerprint(), PINNED);
    assert_eq!(
        p.fingerprint_file(),
        Fingerprint {
            print: PINNED.into(),
            runs: Some(6)
        }
    );
    // The base's own value of a varied key reaches no run: the same sweep.
    let mut base = set(&FAST);
    base.extend(set(&["friction.dynamic_ratio=0.3"]));
    let vary_of = |v: &[&str]| v.iter().map(|v| Vary::parse(v).unwrap()).collect();
    let same = Plan::new(case(), base, vary_of(&vary)).unwrap();
    assert_eq!(same.fingerprint(), PINNED);
    // Anything that changes a run changes it.
    for other in [
        Plan::new(
            case(),
            set(&["simulation.duration_s=5", "simulation.cells=20"]),
            vary_of(&vary),
        ),
        Plan::new(
            case(),
            set(&FAST),
            vary_of(&["friction.dynamic_ratio=0.6,0.9", vary[1]]),
        ),
        Plan::new(case(), set(&FAST), vary_of(&[vary[1], vary[0]])),
        Plan::new(
            CaseSource::text(
                Path::new("example.toml"),
                EXAMPLE_CASE.replace("0.5", "0.45"),
            ),
            set(&FAST),
            vary_of(&vary),
        ),
    ] {
        assert_ne!(other.unwrap().fingerprint(), PINNED);
    }
}

/// See `a_pinned_plan_keeps_its_fingerprint`.
const PINNED: &str = "fnv1a64:8e6f421464912040";

#[test]
fn bad_plans_are_refused_with_the_key() {
    let vary = |v: &[&str]| {
        v.iter()
            .map(|v| Vary::parse(v).unwrap())
            .collect::<Vec<_>>()
    };
    let twice = Plan::new(
        case(),
        vec![],
        vary(&[
            "friction.dynamic_ratio=0.5,0.6",
            "friction.dynamic_ratio=0.7",
        ]),
    );
    assert!(
        matches!(twice, Err(PlanError::KeyTwice { .. })),
        "{twice:?}"
    );
    let many = Plan::new(
        case(),
        vec![],
        vary(&[
            "well.bit_depth_m=900:1000:1001",
            "friction.dynamic_ratio=0.1:1:1000",
        ]),
    );
    let Err(e @ PlanError::TooManyRuns { .. }) = many else {
        panic!("{many:?}")
    };
    assert!(e.to_string().contains("1001 × 1000 runs"), "{e}");
    let bad = Plan::new(case(), vec![], vary(&["friction.dynamic_ratio=1.5,0.5"]));
    let Err(PlanError::Case(e)) = bad else {
        panic!("{bad:?}")
    };
    assert!(
        e.to_string()
            .contains("friction.dynamic_ratio=1.5 (from --vary)"),
        "{e}"
    );
    assert!(Plan::new(case(), vec![], vec![]).is_err());
    assert!(Vary::new("a..b", vec!["1".into()]).is_err());
    assert!(Vary::new("a", vec!["1".into(), " 1".into()]).is_err());
    assert!(Vary::parse("a=1:2").is_err() && Vary::parse("a").is_err());
}

#[test]
fn a_run_fills_its_row_and_the_row_reads_back() {
    let p = plan(&[
        "friction.dynamic_ratio=0.6,1.0",
        "top_drive.setpoint_rpm=40,80",
    ]);
    let row = run(&p, 2).unwrap();
    assert_eq!(row.run, 2);
    assert_eq!(row.values[0].text, "1.0");
    assert_eq!(row.values[1].number, Some(40.0));
    assert_eq!(row.status(), Status::Ok);
    let e = row.estimates.as_ref().unwrap();
    let o = row.observed().unwrap();
    // The same figures as the case's own analysis and metrics.
    let loaded = p.load(2).unwrap();
    let analysis = stickslip::Analysis::new(&loaded.case.model);
    assert_eq!(e.break_off_torque_nm, analysis.break_off_torque_nm);
    let trend = stickslip::simulate(&loaded.case).unwrap().trend;
    let m = stickslip::Metrics::new(&trend).unwrap();
    assert_eq!(o.motor_torque_max_nm, m.motor_torque_max_nm);
    assert_eq!(o.bit_speed_max_rpm, m.bit_speed_max_rad_s / stickslip::RPM);
    assert_eq!(o.stick_slip, m.stick_slip);
    // The line: run, values, then the figures at their precision.
    let line = row.csv_line();
    assert!(
        line.starts_with(&format!("2,1.0,40,ok,{:.3},", e.break_off_torque_nm)),
        "{line}"
    );
    assert_eq!(line.split(',').count(), p.header().len());
    assert!(line.ends_with(','), "no error: {line}");
    let back = Row::parse(2, &line).unwrap();
    assert_eq!(back.csv_line(), line);
    let b = back.observed().unwrap();
    assert!((b.motor_torque_max_nm - o.motor_torque_max_nm).abs() <= 5e-4);
    assert!((b.stuck_fraction - o.stuck_fraction).abs() <= 5e-5);
}

#[test]
fn resume_keeps_the_runs_done_and_drops_the_rest() {
    let p = plan(&["friction.dynamic_ratio=0.6,0.8,1.0"]);
    let path = Path::new("out/sweep.csv");
    let rows: Vec<Row> = [0, 2].iter().map(|&i| run(&p, i).unwrap()).collect();
    let header = p.header().join(",");
    let good = format!("{header}\n{}\n{}\n", rows[0].csv_line(), rows[1].csv_line());
    let stored = p.fingerprint_file();
    // No file, or only a header: nothing done.
    assert!(p.resume(path, None, None).unwrap().done.is_empty());
    let fresh = p.resume(path, Some(&format!("{header}\n")), None).unwrap();
    assert!(fresh.done.is_empty() && fresh.rewrite.is_none());
    // A whole table: its runs, the file kept.
    let r = p.resume(path, Some(&good), Some(&stored)).unwrap();
    assert_eq!(r.done, [0, 2]);
    assert!(r.warnings.is_empty() && r.rewrite.is_none());
    // A cut-off last line and a corrupt row are dropped and said.
    let cut = format!("{good}1,0.8,ok,12");
    let corrupt = good.replacen(",ok,", ",done,", 1);
    let r = p.resume(path, Some(&cut), Some(&stored)).unwrap();
    assert_eq!(r.done, [0, 2]);
    assert_eq!(r.rewrite.as_deref(), Some(good.as_str()));
    assert!(r.warnings[0].contains("cut off"), "{:?}", r.warnings);
    let r = p.resume(path, Some(&corrupt), Some(&stored)).unwrap();
    assert_eq!(r.done, [2]);
    assert!(r.warnings[0].contains("out/sweep.csv, line 2: run 0: status `done`"));
    let kept = Table::parse(path, r.rewrite.as_deref().unwrap()).unwrap();
    assert_eq!(kept.rows.len(), 1);
    assert_eq!(kept.rows[0].csv_line(), rows[1].csv_line());
    // A row with another value for its run is another sweep's: done again.
    let foreign = good.replacen("0,0.6,", "0,0.7,", 1);
    let r = p.resume(path, Some(&foreign), Some(&stored)).unwrap();
    assert_eq!(r.done, [2]);
    assert!(r.warnings[0].contains("run 0 has the values 0.7, not this sweep's 0.6"));
    // Another fingerprint, none, or other keys: refused.
    let other = Fingerprint {
        print: "fnv1a64:0000000000000000".into(),
        runs: Some(3),
    };
    let e = p
        .resume(path, Some(&good), Some(&other))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("what changed is not known") && e.contains("new --out"),
        "{e}"
    );
    let e = p.resume(path, Some(&good), None).unwrap_err().to_string();
    assert!(e.contains("no sweep.fingerprint"), "{e}");
    let keys = good.replacen("friction.dynamic_ratio", "friction.static_coefficient", 1);
    let e = p
        .resume(path, Some(&keys), Some(&stored))
        .unwrap_err()
        .to_string();
    assert!(e.contains("it is of another sweep"), "{e}");
}
