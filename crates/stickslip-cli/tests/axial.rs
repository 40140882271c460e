//! The axial model through the command line: `[hoist]` switches it on, `trend.csv`
//! and `profiles.csv` gain the axial columns, the string starts hanging as `analyze`
//! says, and picking up while rotating shows the two effects drillers know (rotation
//! lowers the axial drag, axial motion lowers the torque). Bad `[hoist]` values exit
//! with code 2 naming the key.

mod common;

use common::{example, ok, scratch, stickslip};
use std::path::Path;

/// The columns of a CSV file by name.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        Self { header, rows }
    }
    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
    /// Mean of column `name` over the rows with `t_from <= time_s <= t_to`.
    fn mean(&self, name: &str, t_from: f64, t_to: f64) -> f64 {
        let (t, c) = (self.col("time_s"), self.col(name));
        let v: Vec<f64> = self
            .rows
            .iter()
            .filter(|r| r[t] >= t_from && r[t] <= t_to)
            .map(|r| r[c])
            .collect();
        assert!(!v.is_empty());
        v.iter().sum::<f64>() / v.len() as f64
    }
    /// Fraction of the rows in the window with |column| below `below`.
    fn fraction_below(&self, name: &str, below: f64, t_from: f64, t_to: f64) -> f64 {
        let (t, c) = (self.col("time_s"), self.col(name));
        let w: Vec<&Vec<f64>> = self
            .rows
            .iter()
            .filter(|r| r[t] >= t_from && r[t] <= t_to)
            .collect();
        w.iter().filter(|r| r[c].abs() < below).count() as f64 / w.len() as f64
    }
}

/// The pick-up window of examples/pick-up.toml: the block moves up at 0.1 m/s from
/// 6 s to 45 s; from 15 s on the start-up transient is over.
const WINDOW: (f64, f64) = (15.0, 45.0);

/// `simulate CASE --out OUT` without plots, on `cells` cells for `duration` s, with
/// `extra` overrides.
fn simulate(case: &str, out: &Path, cells: usize, duration: f64, extra: &[&str]) {
    let cells = format!("simulation.cells={cells}");
    let duration = format!("simulation.duration_s={duration}");
    let mut args = vec![
        "simulate",
        case,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--no-plots",
        "--set",
        &cells,
        "--set",
        &duration,
    ];
    args.extend_from_slice(extra);
    ok(&args);
}

/// Run examples/pick-up.toml on 300 cells for 45 s with `extra` overrides; the
/// trend and profiles.
fn pick_up(name: &str, extra: &[&str]) -> (Csv, Csv) {
    let dir = scratch("axial", name);
    let out = dir.join("out");
    simulate(&example("pick-up.toml"), &out, 300, 45.0, extra);
    let csvs = (
        Csv::read(&out.join("trend.csv")),
        Csv::read(&out.join("profiles.csv")),
    );
    let _ = std::fs::remove_dir_all(&dir);
    csvs
}

/// `analyze --json`'s off-bottom hook load of the pick-up case \[N\].
fn analyzed_hook_load_n() -> f64 {
    let text = ok(&["analyze", &example("pick-up.toml"), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["loads"]["hook_load_n"].as_f64().unwrap()
}

#[test]
fn the_string_starts_hanging_with_analyzes_hook_load_and_the_files_have_the_axial_columns() {
    let (trend, profiles) = pick_up("hanging", &[]);
    let hook = analyzed_hook_load_n();
    for c in [
        "bit_axial_speed_m_s",
        "hook_load_n",
        "weight_on_bit_n",
        "torque_on_bit_nm",
        "depth_of_cut_m",
    ] {
        trend.col(c);
    }
    // At rest for the first 5 s (the block holds): the hook load of the static
    // equilibrium, to the 0.1 N trend.csv prints, and no axial motion.
    let (h, v) = (trend.col("hook_load_n"), trend.col("bit_axial_speed_m_s"));
    assert!(
        (trend.rows[0][h] - hook).abs() <= 0.06,
        "{} vs {hook}",
        trend.rows[0][h]
    );
    assert!(
        (trend.rows[400][h] - hook).abs() <= 0.06,
        "at 4 s: {}",
        trend.rows[400][h]
    );
    assert_eq!(trend.rows[400][v], 0.0);
    // Picking up: the bit comes up at the block speed on average (−0.1 m/s, the
    // string stretched but not growing), and the hook carries more than the weight.
    let vb = trend.mean("bit_axial_speed_m_s", WINDOW.0, WINDOW.1);
    assert!((vb + 0.1).abs() < 0.01, "mean bit axial speed {vb} m/s");
    assert!(trend.mean("hook_load_n", WINDOW.0, WINDOW.1) > hook + 10e3);
    // Off bottom: no weight or torque on bit.
    assert!(
        trend
            .rows
            .iter()
            .all(|r| r[trend.col("weight_on_bit_n")] == 0.0)
    );
    // Profiles: the tension at the top cell is near the hook load, and it falls to
    // near 0 at the bit (the string hangs, bit off bottom).
    let (t, md, f) = (
        profiles.col("time_s"),
        profiles.col("md_m"),
        profiles.col("axial_force_n"),
    );
    profiles.col("axial_speed_m_s");
    let first_time = profiles.rows[0][t];
    let first: Vec<&Vec<f64>> = profiles
        .rows
        .iter()
        .filter(|r| r[t] == first_time)
        .collect();
    assert_eq!(first.len(), 300);
    let (top, bottom) = (first[0], first[299]);
    assert!(top[md] < 5.0 && bottom[md] > 2495.0);
    assert!(
        top[f] > 0.9 * hook && top[f] < 1.3 * hook,
        "top {} hook {hook}",
        top[f]
    );
    assert!(bottom[f].abs() < 0.05 * hook, "bit {}", bottom[f]);
}

#[test]
fn rotation_lowers_the_axial_drag_and_axial_motion_lowers_the_torque() {
    let hook = analyzed_hook_load_n();
    let (rotating, _) = pick_up("rotating", &[]);
    let (still, _) = pick_up("still", &["--set", "top_drive.setpoint_rpm=0"]);
    let (held, _) = pick_up(
        "held",
        &["--set", "hoist.block_speed_schedule=[[0.0, 0.0]]"],
    );
    let (a, b) = WINDOW;
    // The drag of the pick-up: the hook load above the hanging weight. Without
    // rotation the whole friction acts along the string (about 150 kN on Well A at
    // μ = 0.5, f_rat = 0.7); rotating at 60 rpm most of it turns with the surface
    // speed r_o ω (about 40 kN).
    let drag_rotating = rotating.mean("hook_load_n", a, b) - hook;
    let drag_still = still.mean("hook_load_n", a, b) - hook;
    assert!(drag_rotating > 0.0 && drag_still > 0.0);
    assert!(
        drag_rotating < 0.5 * drag_still,
        "drag rotating {drag_rotating} N, not rotating {drag_still} N"
    );
    // The same friction turned along the string leaves less to resist rotation:
    // the mean surface torque while picking up is below that of the block held, on
    // the same grid, and the bit sticks less (an element sliding axially cannot
    // stick in rotation).
    let torque_moving = rotating.mean("surface_torque_nm", a, b);
    let torque_held = held.mean("surface_torque_nm", a, b);
    assert!(
        torque_moving < 0.99 * torque_held,
        "torque picking up {torque_moving} N m, held {torque_held} N m"
    );
    let stuck_moving = rotating.fraction_below("bit_speed_rpm", 1.0, a, b);
    let stuck_held = held.fraction_below("bit_speed_rpm", 1.0, a, b);
    assert!(
        stuck_moving < 0.75 * stuck_held,
        "stuck {stuck_moving} picking up, {stuck_held} held"
    );
    // The block held is the torsion on the coupled grid: the hook load does not move.
    let h = held.col("hook_load_n");
    assert!(held.rows.iter().all(|r| (r[h] - hook).abs() <= 0.06));
}

#[test]
fn a_case_without_hoist_has_the_torsional_columns_only() {
    let dir = scratch("axial", "torsion");
    let out = dir.join("out");
    simulate(&example("well-a.toml"), &out, 100, 1.0, &[]);
    let trend = std::fs::read_to_string(out.join("trend.csv")).unwrap();
    assert_eq!(
        trend.lines().next().unwrap(),
        "time_s,top_drive_speed_rpm,motor_torque_nm,surface_torque_nm,bit_speed_rpm"
    );
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    assert_eq!(
        profiles.lines().next().unwrap(),
        "time_s,md_m,torque_nm,speed_rpm,break_off_torque_nm"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `simulate` of the pick-up case with `extra` overrides (or a case text) exits with
/// code 2 and a message holding every one of `expected`, writing nothing.
fn refused(name: &str, case_text: Option<String>, extra: &[&str], expected: &[&str]) {
    let dir = scratch("axial-bad", name);
    let case = match case_text {
        Some(text) => {
            let p = dir.join("case.toml");
            std::fs::write(&p, text).unwrap();
            p.display().to_string()
        }
        None => example("pick-up.toml"),
    };
    let out = dir.join("out");
    let mut args = vec![
        "simulate",
        case.as_str(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = stickslip(&args);
    let message = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{name}: exit code for\n{message}");
    assert!(!message.contains("panicked"), "{message}");
    for e in expected {
        assert!(message.contains(e), "{name}: no {e:?} in\n{message}");
    }
    assert!(!out.exists(), "{name}: output left behind");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_hoist_values_exit_2_naming_the_key() {
    let text = std::fs::read_to_string(example("pick-up.toml")).unwrap();
    refused(
        "backwards",
        None,
        &[
            "--set",
            "hoist.block_speed_schedule=[[0.0, 0.0], [5.0, 1.0], [4.0, 2.0]]",
        ],
        &["hoist.block_speed_schedule", "row 2", "times must increase"],
    );
    refused(
        "negative-time",
        None,
        &["--set", "hoist.block_speed_schedule=[[-1.0, 0.0]]"],
        &["hoist.block_speed_schedule row 0", "time", "0 or more"],
    );
    refused(
        "both",
        None,
        &["--set", "hoist.block_speed_m_per_h=-360"],
        &["hoist", "not both"],
    );
    refused(
        "damping",
        None,
        &["--set", "hoist.axial_damping_per_s=-0.1"],
        &["hoist.axial_damping_per_s = -0.1", "0 or more"],
    );
    refused(
        "modulus",
        None,
        &["--set", "string[1].youngs_modulus_pa=0"],
        &["string[1].youngs_modulus_pa = 0", "greater than 0"],
    );
    refused(
        "unknown",
        Some(text.replace("\n[hoist]\n", "\n[hoist]\nblock_sped_m_per_h = 3\n")),
        &[],
        &[
            "case.toml, line ",
            "hoist.block_sped_m_per_h",
            "unknown key",
        ],
    );
    refused(
        "characteristic",
        None,
        &["--set", "simulation.scheme=\"characteristic\""],
        &["simulation.scheme", "upwind"],
    );
    // Picked up at 100 m/s, the 2500 m string is out of the hole after 25 s: it ran on
    // with wall friction on, and exit 0.
    refused(
        "out-of-hole",
        None,
        &[
            "--set",
            "hoist.block_speed_schedule=[[0.0, 0.0], [1.0, -360000.0]]",
            "--set",
            "simulation.duration_s=40",
            "--set",
            "simulation.cells=50",
            "--set",
            "simulation.profile_times_s=[]",
        ],
        &[
            "the hoist pulled the string 2500",
            "more than the bit's depth of 2500 m: the bit would leave the hole",
        ],
    );
    let well_a = std::fs::read_to_string(example("well-a.toml")).unwrap();
    refused(
        "no-hoist",
        Some(well_a.replace(
            "density_kg_m3 = 7850.0\n",
            "density_kg_m3 = 7850.0\nyoungs_modulus_pa = 2.1e11\n",
        )),
        &[],
        &["string[0].youngs_modulus_pa", "[hoist]"],
    );
}

/// The trend.csv of the case texts `si` and `field` written to `dir`, each run on 100
/// cells for 2 s.
fn si_and_field_trends(dir: &Path, si: String, field: String) -> Vec<String> {
    let mut trends = Vec::new();
    for (name, case) in [("si", si), ("field", field)] {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, case).unwrap();
        let out = dir.join(name);
        simulate(p.to_str().unwrap(), &out, 100, 2.0, &[]);
        trends.push(std::fs::read_to_string(out.join("trend.csv")).unwrap());
    }
    trends
}

#[test]
fn field_units_give_the_block_speed_in_feet_per_hour() {
    // −1181.1 ft/h is −360 m/h: the same run as the SI key to the digit.
    let text = std::fs::read_to_string(example("pick-up.toml")).unwrap();
    let start = text.find("block_speed_schedule").unwrap();
    let end = start + text[start..].find("\n]\n").unwrap() + 2;
    let si = text.replace(&text[start..end], "block_speed_m_per_h = -360.0");
    let field = text.replace(
        &text[start..end],
        &format!("block_speed_ft_per_h = {}", -360.0 / 0.3048),
    );
    let dir = scratch("axial", "field");
    let trends = si_and_field_trends(&dir, si, field);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(trends[0], trends[1]);
    // And the block moved: the hook load changed from the first row.
    let hook: Vec<&str> = trends[0]
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap())
        .collect();
    assert_ne!(hook[0], hook[hook.len() - 1]);
}

#[test]
fn validate_and_the_summary_describe_the_coupled_grid() {
    let text = ok(&["validate", &example("pick-up.toml")]);
    assert!(
        text.contains("Hoist (axial model on): block speed, downward positive, piecewise linear [0 s, 0], [5 s, 0], [6 s, -360]"),
        "{text}"
    );
    assert!(text.contains("axial wave speed 5135.1 m/s"), "{text}");
    // The summary's resolved grid is the grid the run used (both Courant numbers
    // within 0.99, the axial one the largest).
    let dir = scratch("axial", "summary");
    let out = dir.join("out");
    simulate(&example("pick-up.toml"), &out, 300, 1.0, &[]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let grid = &summary["resolved"]["grid"];
    assert_eq!(grid["dt_s"], summary["run"]["dt_s"]);
    let axial = summary["resolved"]["axial"]["sections"][0]["courant"]
        .as_f64()
        .unwrap();
    let torsional = summary["resolved"]["sections"][0]["courant"]
        .as_f64()
        .unwrap();
    assert!(torsional < 0.6 && axial > torsional && axial <= 0.99);
    assert_eq!(
        grid["max_courant"].as_f64().unwrap(),
        axial.max(
            summary["resolved"]["axial"]["sections"][1]["courant"]
                .as_f64()
                .unwrap()
        )
    );
}

/// examples/drilling.toml: the bit drills on bottom under Detournay's law and settles
/// where it drills at the block's speed, the closed form of docs/model.md §10:
/// d₀ = 2π V/ω, W = K_a d₀ + W̄_f, T = K_t d₀ + A_f W̄_f; the hook carries the hanging
/// weight less the weight on bit and the axial damping k_a ρ A V L.
#[test]
fn drilling_on_bottom_settles_to_the_closed_form_of_detournays_law() {
    let dir = scratch("axial", "drilling");
    let out = dir.join("out");
    simulate(&example("drilling.toml"), &out, 200, 60.0, &[]);
    let trend = Csv::read(&out.join("trend.csv"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let last = trend.rows.last().unwrap();
    let (v, omega) = (30.0 / 3600.0, std::f64::consts::TAU);
    let d0 = std::f64::consts::TAU * v / omega;
    let (a, eps, zeta, sigma, l, mu, gamma) = (0.108, 60e6, 0.6, 60e6, 0.011, 0.6, 1.0);
    let wf = a * l * sigma;
    let w0 = a * zeta * eps * d0 + wf;
    let t0 = 0.5 * a * a * eps * d0 + 0.5 * mu * gamma * a * wf;
    // The closed form summary.json (and validate) state is the one written out here.
    let steady = &summary["resolved"]["axial"]["bit_rock"]["steady"];
    for (key, want) in [
        ("depth_of_cut_m", d0),
        ("weight_on_bit_n", w0),
        ("torque_on_bit_nm", t0),
    ] {
        let got = steady[key].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-12 * want,
            "{key}: {got} against {want}"
        );
    }
    let rel = |name: &str, want: f64| (last[trend.col(name)] - want).abs() / want;
    // Achieved on 200 cells after 60 s: 8.8e-5 (the printed 0.1 µm is 1.2e-5 of it),
    // 2.9e-5, 5.2e-5; then 4.8e-3, 7.8e-4 and 1.2e-4.
    assert!(
        rel("depth_of_cut_m", d0) < 5e-4,
        "{}",
        rel("depth_of_cut_m", d0)
    );
    assert!(
        rel("weight_on_bit_n", w0) < 2e-4,
        "{}",
        rel("weight_on_bit_n", w0)
    );
    assert!(
        rel("torque_on_bit_nm", t0) < 2e-4,
        "{}",
        rel("torque_on_bit_nm", t0)
    );
    // The bit advances at the block's speed and turns at the top drive's.
    assert!(rel("bit_axial_speed_m_s", v) < 0.02);
    assert!(rel("bit_speed_rpm", 60.0) < 4e-3);
    // At t = 0 the bit just touches the bottom: no weight on it.
    assert_eq!(trend.rows[0][trend.col("weight_on_bit_n")], 0.0);
    let hanging = trend.rows[0][trend.col("hook_load_n")];
    let (od, id) = (0.127_f64, 0.108_f64);
    let rho_a = 7850.0 * std::f64::consts::FRAC_PI_4 * (od * od - id * id);
    let hook = hanging - w0 - 10.0 * rho_a * v * 1000.0;
    assert!(
        rel("hook_load_n", hook) < 1e-3,
        "{}",
        rel("hook_load_n", hook)
    );
}

#[test]
fn a_bit_rock_law_needs_the_hoist_and_the_bit_off_bottom() {
    let drilling = std::fs::read_to_string(example("drilling.toml")).unwrap();
    let start = drilling.find("\n[hoist]\n").unwrap();
    let end = drilling.find("\n[bit_rock]").unwrap();
    refused(
        "bit-rock-no-hoist",
        Some(format!("{}{}", &drilling[..start], &drilling[end..])),
        &[],
        &["bit_rock", "add a [hoist] table"],
    );
    refused(
        "two-bit-laws",
        Some(drilling.replace(
            "\n[hoist]\n",
            "\n[bit]\nstate = \"on-bottom\"\nweight_on_bit_n = 1e5\nradius_m = 0.1\n\
             static_coefficient = 0.5\ndynamic_coefficient = 0.4\ndecay_speed_rad_s = 10.0\n\n[hoist]\n",
        )),
        &[],
        &["bit_rock", "two", "off-bottom"],
    );
    refused(
        "no-blades",
        Some(drilling.replace("blades = 4", "blades = 0")),
        &[],
        &["bit_rock.blades"],
    );
    refused(
        "bad-arm",
        Some(drilling.replace("contact_arm = \"detournay\"", "contact_arm = \"half\"")),
        &[],
        &["bit_rock.contact_arm", "detournay", "jsv19"],
    );
}

/// examples/drilling-wob.toml: the block holds 150 kN after slacking off from the
/// hanging weight, and the bit settles where the force balance and Detournay's law
/// meet (docs/model.md §9.1): F_s(0) = F_hook + W + k_a M V, W = K_a 2π V/ω + W̄_f.
/// `validate` and summary.json describe the hook load held and that steady state;
/// `hook_load_klbf` gives the same run in field units.
#[test]
fn drilling_at_a_constant_hook_load_settles_at_the_weight_slacked_off() {
    let text = ok(&["validate", &example("drilling-wob.toml")]);
    assert!(
        text.contains(
            "Hoist (axial model on): the block holds the hook load piecewise linear [0 s, \
             270000], [10 s, 150000] N (static off-bottom hook load 270054 N); its speed follows"
        ),
        "{text}"
    );
    let dir = scratch("axial", "wob");
    let out = dir.join("out");
    simulate(&example("drilling-wob.toml"), &out, 200, 40.0, &[]);
    let trend = Csv::read(&out.join("trend.csv"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let axial = &summary["resolved"]["axial"];
    assert_eq!(
        axial["hook_load_n"],
        serde_json::json!([[0.0, 270e3], [10.0, 150e3]])
    );
    assert!(axial.get("block_speed_m_per_h").is_none(), "{axial}");
    // The closed form, written out.
    let hanging = trend.rows[0][trend.col("hook_load_n")];
    let (od, id) = (0.127_f64, 0.108_f64);
    let mass = 7850.0 * std::f64::consts::FRAC_PI_4 * (od * od - id * id) * 1000.0;
    let (a, eps, zeta, sigma, l) = (0.108, 60e6, 0.6, 60e6, 0.011);
    let (k_a, w_f) = (a * zeta * eps, a * l * sigma);
    let slack = hanging - 150e3;
    let v = (slack - w_f) / (k_a + 10.0 * mass); // ω = 2π: 2π K_a/ω = K_a
    let w0 = slack - 10.0 * mass * v;
    let steady = &axial["bit_rock"]["steady"];
    let got = |key: &str| steady[key].as_f64().unwrap();
    assert!(
        (got("rop_m_per_h") / (v * 3600.0) - 1.0).abs() < 1e-6,
        "{steady}"
    );
    assert!((got("weight_on_bit_n") / w0 - 1.0).abs() < 1e-6, "{steady}");
    // While the slack-off is still below the wear flats' W̄_f (to 5.9 s) the bit
    // stands on the rock and the block comes down only by the string's shortening:
    // the tension falls by 12 kN/s all along it, so at 12 kN/s × L/(E A).
    let area = std::f64::consts::FRAC_PI_4 * (od * od - id * id);
    let shortening = 12e3 * 1000.0 / (207e9 * area);
    let block = trend.mean("block_speed_m_s", 2.0, 5.0);
    // The run: the hook load follows what the block holds, and weight on bit and bit
    // speed settle at the closed form over the last 10 s.
    let (t, h) = (trend.col("time_s"), trend.col("hook_load_n"));
    let hook_error = (trend.rows.iter())
        .filter(|r| r[t] > 10.5)
        .fold(0.0f64, |m, r| m.max((r[h] - 150e3).abs()));
    let wob = trend.mean("weight_on_bit_n", 30.0, 40.0);
    let speed = trend.mean("bit_axial_speed_m_s", 30.0, 40.0);
    println!(
        "block speed over 2-5 s {block:.7} m/s (shortening {shortening:.7}, {:+.2e}); hook \
         load within {hook_error:.1} N of 150 kN; over 30-40 s: weight on bit {wob:.1} N \
         ({w0:.1}, {:+.2e}), bit axial speed {speed:.5} m/s ({v:.5}, {:+.2e})",
        block / shortening - 1.0,
        wob / w0 - 1.0,
        speed / v - 1.0
    );
    // Achieved: −2.6e-6 (the printed 1e-6 m/s is 3e-5 of it).
    assert!((block / shortening - 1.0).abs() < 1.5e-5);
    // Achieved on 200 cells: 9.9 N (the first cell, half a cell down); +1.1e-4 and
    // −4.1e-3 (the lowest cell's speed, graded by the damping under upwind).
    assert!(hook_error < 30.0);
    assert!((wob / w0 - 1.0).abs() < 5e-4);
    assert!((speed / v - 1.0).abs() < 1.5e-2);
    // hook_load_klbf, the same run to the digit.
    let case = std::fs::read_to_string(example("drilling-wob.toml")).unwrap();
    let klbf = 4.448_221_615_260_5;
    let si = case.replace(
        "hook_load_schedule = [[0.0, 270e3], [10.0, 150e3]]",
        &format!("hook_load_n = {}", 150.0 * klbf * 1e3),
    );
    let field = si.replace(
        &format!("hook_load_n = {}", 150.0 * klbf * 1e3),
        "hook_load_klbf = 150",
    );
    let trends = si_and_field_trends(&dir, si, field);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(trends[0], trends[1]);
}

#[test]
fn bad_hook_loads_exit_2_naming_the_key() {
    let wob = std::fs::read_to_string(example("drilling-wob.toml")).unwrap();
    let schedule = "hook_load_schedule = [[0.0, 270e3], [10.0, 150e3]]";
    let with = |line: &str| Some(wob.replace(schedule, line));
    refused(
        "negative",
        with("hook_load_n = -1.0"),
        &[],
        &["hoist.hook_load_n = -1", "0 or more"],
    );
    refused(
        "nan",
        with("hook_load_n = nan"),
        &[],
        &["hoist.hook_load_n", "NaN", "finite"],
    );
    refused(
        "negative-row",
        with("hook_load_schedule = [[0.0, 1e5], [1.0, -5.0]]"),
        &[],
        &["hoist.hook_load_schedule row 1", "N", "-5", "0 or more"],
    );
    refused(
        "backwards",
        with("hook_load_schedule = [[0.0, 1e5], [1.0, 1e5], [0.5, 2e5]]"),
        &[],
        &["hoist.hook_load_schedule", "row 2", "times must increase"],
    );
    refused(
        "empty",
        with("hook_load_schedule = []"),
        &[],
        &["hoist.hook_load_schedule", "at least one row [time s, N]"],
    );
    refused(
        "none",
        with(""),
        &[],
        &[
            "hoist",
            "no top boundary",
            "block_speed_m_per_h",
            "hook_load_n",
        ],
    );
    refused(
        "speed-and-load",
        None,
        &["--set", "hoist.hook_load_n=9e5"],
        &["hoist", "not both", "block_speed_schedule and hook_load_n"],
    );
    refused(
        "field-negative",
        with("hook_load_klbf = -10"),
        &[],
        &["hoist.hook_load_n = -44482", "0 or more"],
    );
}

/// `[bha]` lumps a mass and inertia at the bit: `analyze` and `validate` carry its
/// buoyed weight in the hook load (M g (1 − ρ_mud/ρ), a vertical hole), and a run
/// starts hanging at that hook load. It needs `[hoist]`, the bit's own law off
/// bottom, values 0 or more, and is refused by the JSV19 mode, with exit 2 naming
/// the key.
#[test]
fn a_lumped_bha_adds_its_weight_to_the_hook_load_and_is_refused_where_it_cannot_be() {
    let drilling = std::fs::read_to_string(example("drilling.toml")).unwrap();
    let with_bha = format!("{drilling}\n[bha]\nmass_kg = 15000.0\ninertia_kg_m2 = 60.0\n");
    let dir = scratch("axial", "bha");
    let case = dir.join("case.toml");
    std::fs::write(&case, &with_bha).unwrap();
    let hook = |path: &str| -> f64 {
        let v: serde_json::Value = serde_json::from_str(&ok(&["analyze", path, "--json"])).unwrap();
        v["loads"]["hook_load_n"].as_f64().unwrap()
    };
    // The example has no mud: the BHA weighs M g in the hole.
    let added = hook(case.to_str().unwrap()) - hook(&example("drilling.toml"));
    assert!((added - 15000.0 * 9.81).abs() < 1e-6, "{added}");
    let text = ok(&["validate", case.to_str().unwrap()]);
    assert!(
        text.contains("BHA lumped at the bit: M = 15000 kg, I = 60 kg m^2; the string carries its buoyed weight, 147.2 kN"),
        "{text}"
    );
    let out = dir.join("out");
    simulate(case.to_str().unwrap(), &out, 100, 2.0, &[]);
    let trend = Csv::read(&out.join("trend.csv"));
    let h = trend.col("hook_load_n");
    assert!((trend.rows[0][h] - hook(case.to_str().unwrap())).abs() <= 0.06);
    let _ = std::fs::remove_dir_all(&dir);
    // Without [hoist] (and so without [bit_rock]).
    let start = drilling.find("\n[hoist]\n").unwrap();
    let end = drilling.find("\n[simulation]").unwrap();
    let torsional = format!("{}{}", &drilling[..start], &drilling[end..]);
    refused(
        "bha-no-hoist",
        Some(format!(
            "{torsional}\n[bha]\nmass_kg = 1.0\ninertia_kg_m2 = 1.0\n"
        )),
        &[],
        &["bha", "add a [hoist] table"],
    );
    refused(
        "bha-negative",
        Some(with_bha.replace("mass_kg = 15000.0", "mass_kg = -1.0")),
        &[],
        &["bha.mass_kg", "0 or more"],
    );
    let jsv19 = std::fs::read_to_string(example("jsv19-coupled.toml")).unwrap();
    refused(
        "bha-jsv19",
        Some(format!(
            "{jsv19}\n[bha]\nmass_kg = 1.0\ninertia_kg_m2 = 1.0\n"
        )),
        &[],
        &["bha", "jsv19", "massless bit"],
    );
}
