//! `examples/well-3d-soft-string.toml` is the library's sample of the soft-string
//! normal force (issue #6), key for key.

use std::path::Path;
use stickslip::samples;

#[test]
fn soft_string_example_is_the_library_sample() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-3d-soft-string.toml");
    let loaded = stickslip_case::load(&path, &[]).unwrap();
    assert_eq!(loaded.spec, samples::well_3d_soft_string());
}

#[test]
fn well_csv_holds_the_path_and_the_static_loads() {
    let case = stickslip::Case::new(&samples::well_3d_soft_string()).unwrap();
    let profile = case.model.friction_profile();
    let md = [0.0, 600.0, 2000.0, 3000.0];
    let mut bytes = vec![];
    stickslip_case::output::write_well_csv(&mut bytes, &profile.sample(&md)).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(stickslip_case::output::WELL_HEADER));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), md.len());
    let column = |name: &str| {
        let k = stickslip_case::output::WELL_HEADER
            .split(',')
            .position(|h| h == name)
            .unwrap();
        rows.iter().map(|r| r[k]).collect::<Vec<f64>>()
    };
    // The hook load at the top, no tension at the bit.
    let tension = column("tension_n");
    assert!((tension[0] - profile.hook_load_n()).abs() < 0.05);
    assert_eq!(tension[3], 0.0);
    // 2.4 deg/30 m from the kick-off at 600 m.
    assert!((column("dogleg_severity_deg_per_30m")[1] - 2.4).abs() < 1e-3);
    assert!((column("tvd_m")[3] - case.model.well().point_at(3000.0).tvd_m).abs() < 1e-4);
    let f_n = column("normal_force_n_per_m");
    assert!((f_n[2] - profile.normal_force_per_m(2000.0)).abs() < 1e-3);
}
