//! Case files in field units: every field-unit key gives the case of its SI twin, a
//! key given in both spellings is refused with both lines, and `--set` takes field
//! units too.

use std::path::Path;
use stickslip_case::field_units::FIELD_KEYS;
use stickslip_case::{Override, load_str};

/// A soft-string case with every field-unit key, in field units.
const FIELD: &str = r#"title = "field units"

[well]
bit_depth_ft = 9000
mud_density_ppg = 10.0
survey = [[0.0, 0.0, 0.0], [600.0, 0.0, 0.0], [1100.0, 40.0, 30.0], [3000.0, 65.0, 90.0]]

[[string]]
name = "drill pipe 5 1/2 in"
od_in = 5.5
id_in = 4.778
outer_radius_in = 3.25
shear_modulus_psi = 11.6e6
density_lb_per_ft3 = 490.0
linear_mass_lb_per_ft = 24.7

[[string]]
name = "collars"
length_ft = 600
od_m = 0.1651
id_m = 0.0714375
area_in2 = 29.0
polar_moment_in4 = 180.0
shear_modulus_pa = 61e9
density_kg_m3 = 7850.0
youngs_modulus_psi = 30e6

[friction]
normal_force = "soft-string"
static_coefficient = 0.3
dynamic_ratio = 0.65
threshold_speed_rad_s = 1.0
viscous_damping_per_s = 0.1

[[friction.interval]]
from_md_ft = 0
to_md_ft = 4921.26
static_coefficient = 0.2

[top_drive]
setpoint_rpm = 60.0
max_torque_ft_lbf = 40000

[bit]
state = "on-bottom"
weight_on_bit_klbf = 20
radius_in = 4.25
static_coefficient = 0.8
dynamic_coefficient = 0.5
decay_speed_rad_s = 100.0

[simulation]
duration_s = 10.0
cells = 200

[hoist]
block_speed_ft_per_h = 100
"#;

/// The same case in SI, each value the field value times its exact factor (ft =
/// 0.3048 m, in = 0.0254 m, lb = 0.453 592 37 kg, lbf = lb × 9.806 65 m/s², US gal =
/// 231 in³), written out to 12-15 significant figures.
const SI: &str = r#"title = "field units"

[well]
bit_depth_m = 2743.2
mud_density_kg_m3 = 1198.26427316897
survey = [[0.0, 0.0, 0.0], [600.0, 0.0, 0.0], [1100.0, 40.0, 30.0], [3000.0, 65.0, 90.0]]

[[string]]
name = "drill pipe 5 1/2 in"
od_m = 0.1397
id_m = 0.1213612
outer_radius_m = 0.08255
shear_modulus_pa = 79979184600.753
density_kg_m3 = 7849.04705324047
linear_mass_kg_per_m = 36.757649406168

[[string]]
name = "collars"
length_m = 182.88
od_m = 0.1651
id_m = 0.0714375
area_m2 = 0.018709640
polar_moment_m4 = 7.4921656608e-5
shear_modulus_pa = 61e9
density_kg_m3 = 7850.0
youngs_modulus_pa = 206842718795.051

[friction]
normal_force = "soft-string"
static_coefficient = 0.3
dynamic_ratio = 0.65
threshold_speed_rad_s = 1.0
viscous_damping_per_s = 0.1

[[friction.interval]]
from_md_m = 0
to_md_m = 1500.000048
static_coefficient = 0.2

[top_drive]
setpoint_rpm = 60.0
max_torque_nm = 54232.717933256

[bit]
state = "on-bottom"
weight_on_bit_n = 88964.43230521
radius_m = 0.10795
static_coefficient = 0.8
dynamic_coefficient = 0.5
decay_speed_rad_s = 100.0

[simulation]
duration_s = 10.0
cells = 200

[hoist]
block_speed_m_per_h = 30.48
"#;

/// Every number of `a` and `b` equal to `rel`, every other value equal.
fn assert_close(a: &toml::Value, b: &toml::Value, rel: f64, at: &str) {
    use toml::Value::{Array, Float, Integer, Table};
    let num = |v: &toml::Value| match v {
        Float(f) => Some(*f),
        Integer(i) => Some(*i as f64),
        _ => None,
    };
    match (a, b) {
        (Table(x), Table(y)) => {
            let keys = |t: &toml::Table| t.keys().cloned().collect::<Vec<_>>();
            let (mut kx, mut ky) = (keys(x), keys(y));
            kx.sort();
            ky.sort();
            assert_eq!(kx, ky, "{at}");
            for k in kx {
                assert_close(&x[&k], &y[&k], rel, &format!("{at}.{k}"));
            }
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                assert_close(p, q, rel, &format!("{at}[{i}]"));
            }
        }
        _ => match (num(a), num(b)) {
            (Some(p), Some(q)) => {
                assert!((p - q).abs() <= rel * q.abs(), "{at}: {p} != {q}")
            }
            _ => assert_eq!(a, b, "{at}"),
        },
    }
}

fn load(text: &str, set: &[&str]) -> Result<stickslip_case::LoadedCase, String> {
    let overrides: Vec<Override> = set.iter().map(|a| a.parse().unwrap()).collect();
    load_str(Path::new("case.toml"), text.into(), &overrides).map_err(|e| e.to_string())
}

#[test]
fn a_case_in_field_units_is_its_si_twin() {
    let field = load(FIELD, &[]).unwrap();
    let si = load(SI, &[]).unwrap();
    let (f, s) = (
        toml::Value::try_from(&field.spec).unwrap(),
        toml::Value::try_from(&si.spec).unwrap(),
    );
    // The SI values above carry 12-15 significant figures.
    assert_close(&f, &s, 1e-12, "case");
    // The exact ones are equal to the last bit or two.
    assert_close(
        &f["well"]["bit_depth_m"],
        &s["well"]["bit_depth_m"],
        1e-15,
        "bit depth",
    );
    assert_close(
        &f["string"][0]["od_m"],
        &s["string"][0]["od_m"],
        1e-15,
        "od",
    );
    // 600 ft is 182.88 m exactly, not the binary product's 182.88000000000002.
    assert_eq!(field.spec.string[1].length_m, Some(182.88));
    // Every field-unit key is in the case above, so each one is checked.
    for k in FIELD_KEYS {
        assert!(
            FIELD.contains(&format!("\n{} = ", k.key))
                || ["weight_on_bit_lbf", "hook_load_klbf"].contains(&k.key),
            "{} is not in the test case",
            k.key
        );
    }
    let lbf = FIELD.replace("weight_on_bit_klbf = 20", "weight_on_bit_lbf = 20000");
    assert_eq!(
        load(&lbf, &[]).unwrap().spec.bit.weight_on_bit_n,
        field.spec.bit.weight_on_bit_n
    );
    // The hook load the block holds, in place of its speed: 200 klbf.
    let hook = |from: &str, to: &str| {
        let text = FIELD.replace("block_speed_ft_per_h = 100", from);
        let si = SI.replace("block_speed_m_per_h = 30.48", to);
        let (f, s) = (load(&text, &[]).unwrap(), load(&si, &[]).unwrap());
        (f.spec.hoist.unwrap(), s.spec.hoist.unwrap())
    };
    let (f, s) = hook("hook_load_klbf = 200", "hook_load_n = 889644.3230521");
    assert!((f.hook_load_n.unwrap() / s.hook_load_n.unwrap() - 1.0).abs() < 1e-15);
    assert_eq!(f.block_speed_m_per_h, None);
}

#[test]
fn both_spellings_name_both_lines_and_keys() {
    let text = FIELD.replace("id_in = 4.778\n", "id_in = 4.778\nid_m = 0.12\n");
    let e = load(&text, &[]).unwrap_err();
    assert_eq!(
        e,
        "case.toml, line 12: string[0].id_m: `id_in` (line 11) and `id_m` (line 12) both give \
         string[0].id_m; keep one\n  12 | id_m = 0.12"
    );
    let text = FIELD.replace(
        "weight_on_bit_klbf = 20\n",
        "weight_on_bit_klbf = 20\nweight_on_bit_lbf = 20000\n",
    );
    let e = load(&text, &[]).unwrap_err();
    assert!(
        e.starts_with(
            "case.toml, line 47: bit.weight_on_bit_lbf: `weight_on_bit_klbf` (line 46) and \
             `weight_on_bit_lbf` (line 47) both give bit.weight_on_bit_n; keep one"
        ),
        "{e}"
    );
}

#[test]
fn a_bad_field_unit_value_names_its_line_and_key() {
    let e = load(&FIELD.replace("od_in = 5.5", "od_in = \"big\""), &[]).unwrap_err();
    assert!(
        e.starts_with(
            "case.toml, line 10, column 9: string[0].od_in: invalid type: string, expected a \
             number (in in)"
        ),
        "{e}"
    );
    let e = load(&FIELD.replace("length_ft = 600", "length_ft = nan"), &[]).unwrap_err();
    assert!(
        e.starts_with(
            "case.toml, line 19, column 13: string[1].length_ft: NaN is not a finite number (in ft)"
        ),
        "{e}"
    );
    // What the model refuses is reported at the line the user wrote, in SI.
    let e = load(&FIELD.replace("id_in = 4.778", "id_in = 6"), &[]).unwrap_err();
    assert!(
        e.starts_with("case.toml, line 11: string[0] (drill pipe 5 1/2 in): id_m = 0.152")
            && e.contains("must be smaller than od_m = 0.1397"),
        "{e}"
    );
}

#[test]
fn set_takes_field_unit_keys() {
    let c = load(
        FIELD,
        &["string[1].length_ft=700", "well.mud_density_ppg=12"],
    )
    .unwrap();
    // To 15 significant digits: 213.36 m exactly, the density within 1e-15.
    assert_eq!(c.spec.string[1].length_m, Some(213.36));
    let density = c.spec.well.mud_density_kg_m3.unwrap();
    assert!((density / (12.0 * stickslip::units::PPG_KG_M3) - 1.0).abs() < 1e-15);
    // Over an SI key of the file, too.
    let c = load(SI, &["string[1].length_ft=700"]).unwrap();
    assert_eq!(c.spec.string[1].length_m, Some(213.36));
    let e = load(FIELD, &["string[1].length_ft=long"]).unwrap_err();
    assert_eq!(
        e,
        "--set string[1].length_ft=long: string[1].length_ft: expected a number (in ft)"
    );
    // A model error from a field-unit `--set` names that `--set`.
    let e = load(FIELD, &["string[0].id_in=6"]).unwrap_err();
    assert!(
        e.starts_with("--set string[0].id_in=6: string[0] (drill pipe"),
        "{e}"
    );
}
