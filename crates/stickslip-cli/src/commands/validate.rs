//! `stickslip validate CASE`: check a case and print what it resolves to.

use super::CaseArgs;
use stickslip::resolved::Resolved;
use stickslip::top_drive::{Drive, Setpoint};
use stickslip::{Case, Scheme, units};

/// Check a case file and print what it resolves to, without running it.
///
/// Prints the well, the string sections with their lengths and properties, the
/// friction and top drive, the grid (cells per section, time step, Courant numbers)
/// and the break-off torque: the surface torque needed to free the whole string from
/// rest with the bit off bottom (paper eq. 27). Exit code 0 when the case is valid,
/// 2 with a message naming the file, line and key when it is not.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    stickslip validate examples/well-a.toml\n  \
    stickslip validate examples/well-a.toml --set simulation.cells=4000")]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,

    /// Print the resolved case as JSON (the `resolved` part of summary.json).
    #[arg(long)]
    pub json: bool,
}

/// Run the command.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.case.load()?;
    let case = &loaded.case;
    let resolved = Resolved::of(case, case.run.profile_times_s());
    if args.json {
        println!("{}", serde_json::to_string_pretty(&resolved)?);
    } else {
        print!(
            "{}",
            report(case, &resolved, &loaded.path.display().to_string())
        );
    }
    for w in stickslip::analysis::unusual(&case.model) {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// The text report.
fn report(case: &Case, r: &Resolved, file: &str) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let m = &case.model;
    let _ = writeln!(s, "{file}: valid case");
    let _ = writeln!(s, "  {}", case.title);
    let _ = writeln!(s);
    let w = &r.well;
    let _ = writeln!(
        s,
        "Well: bit at {:.1} m MD ({:.1} m TVD), {} survey stations, up to {:.1} deg inclination",
        w.bit_depth_m, w.bit_tvd_m, w.stations, w.max_inclination_deg
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "String, top to bit:\n  {:<3} {:<28} {:>17} {:>8} {:>8} {:>11} {:>10} {:>7} {:>6} {:>6} {:>7} {:>7}",
        "#",
        "name",
        "MD top-bottom (m)",
        "length",
        "OD (mm)",
        "J (m^4)",
        "A (m^2)",
        "ro (mm)",
        "G GPa",
        "kg/m3",
        "c (m/s)",
        "cells"
    );
    for (i, x) in r.sections.iter().enumerate() {
        let name: String = x.name.chars().take(28).collect();
        let _ = writeln!(
            s,
            "  {:<3} {:<28} {:>8.1}-{:>8.1} {:>8.1} {:>8.1} {:>11.4e} {:>10.4e} {:>7.1} {:>6.1} {:>6.0} {:>7.0} {:>7}",
            i,
            name,
            x.top_md_m,
            x.bottom_md_m,
            x.length_m,
            x.od_m * 1e3,
            x.polar_moment_m4,
            x.area_m2,
            x.outer_radius_m * 1e3,
            x.shear_modulus_pa / 1e9,
            x.density_kg_m3,
            x.wave_speed_m_s,
            x.cells
        );
    }
    let _ = writeln!(
        s,
        "  string length {:.1} m; torsional wave travel time top to bit {:.3} s",
        r.string_length_m, r.travel_time_s
    );
    let _ = writeln!(s);
    let f = m.friction();
    let _ = writeln!(
        s,
        "Friction: normal force {}, mu = {}, f_rat = {}, omega_c = {} rad/s, k_t = {} 1/s",
        f.normal_force(),
        num(f.static_coefficient()),
        num(f.dynamic_ratio()),
        num(f.threshold_speed_rad_s()),
        num(f.viscous_damping_per_s())
    );
    for iv in f.intervals() {
        let _ = writeln!(
            s,
            "  {:.1}-{:.1} m: mu = {}, f_rat = {}",
            iv.from_md_m,
            iv.to_md_m,
            num(iv.static_coefficient),
            num(iv.dynamic_ratio)
        );
    }
    let _ = writeln!(
        s,
        "  break-off torque (paper eq. 27{}): {:.0} N m = {:.2} kN m",
        if r.bit.is_some() {
            ", with the bit's mu_s W r"
        } else {
            ""
        },
        r.break_off_torque_nm,
        units::kilo(r.break_off_torque_nm)
    );
    let l = &r.loads;
    let _ = writeln!(
        s,
        "  off bottom: hook load {:.1} kN (mud {} kg/m^3; string {:.1} kN in air), rotating \
         friction torque {:.2} kN m\n  normal force up to {:.0} N/m at {:.0} m; dogleg \
         severity up to {:.2} deg/30 m from {:.0} m",
        units::kilo(l.hook_load_n),
        num(l.mud_density_kg_m3),
        units::kilo(l.weight_in_air_n),
        units::kilo(l.rotating_friction_torque_nm),
        l.max_normal_force_n_per_m,
        l.max_normal_force_md_m,
        l.max_dogleg_severity_deg_per_30m,
        l.max_dogleg_severity_md_m
    );
    let _ = writeln!(s);
    let td = m.top_drive();
    let setpoint = match td.setpoint() {
        Setpoint::Constant(w) => format!("{:.1} rpm", units::rpm(*w)),
        Setpoint::Schedule(rows) => format!(
            "schedule of {} rows: {}",
            rows.len(),
            rows.iter()
                .map(|(t, w)| format!("{t} s: {:.1} rpm", units::rpm(*w)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let c = &r.controller;
    if let Drive::PrescribedSpeed(_) = td.drive() {
        let _ = writeln!(
            s,
            "Top drive: speed prescribed at the setpoint, {setpoint} (hoist.compatibility; no \
             top-drive inertia or controller), sample period {} s",
            num(td.controller_period_s()),
        );
    } else {
        let _ = writeln!(
            s,
            "Top drive: I = {} kg m^2, controller {}: kp = {} N m s/rad, ki = {} N m/rad, period {} s\n  setpoint {setpoint}{}{}",
            num(td.inertia_kg_m2()),
            c.name,
            num(td.kp_nm_s_per_rad()),
            num(td.ki_nm_per_rad()),
            num(td.controller_period_s()),
            td.setpoint_filter_s()
                .map_or(String::new(), |t| format!(", filtered with {t} s")),
            td.max_torque_nm()
                .map_or(String::new(), |t| format!(", torque limit {t} N m")),
        );
    }
    let zeta = c.top_impedance_nm_s_per_rad;
    let f1 = c
        .first_resonance_hz
        .map_or("none found".to_string(), |f| format!("{f:.4} Hz"));
    let tuning = match c.name {
        "soft-speed" => format!(
            "  tuned: kp = {:.2} zeta, ki = (2 pi {} Hz)^2 I = {:.4} (2 pi f_c)^2 I (published: 4 zeta, \
             f_c = first resonance)\n",
            td.kp_nm_s_per_rad() / zeta,
            c.absorb_frequency_hz.map_or(String::new(), num),
            c.first_resonance_hz.map_or(f64::NAN, |f| td.ki_nm_per_rad()
                / ((std::f64::consts::TAU * f).powi(2) * td.inertia_kg_m2())),
        ),
        "z-torque" => format!(
            "  tuned: kp = {:.2} zeta, ki = {:.3} I per s^2 (published: 100 zeta, 5 I); impedance \
             feedback Z = {} rad/s per N m = {:.3}/zeta, band-pass t_hp = {} s, t_lp = {} s\n",
            td.kp_nm_s_per_rad() / zeta,
            td.ki_nm_per_rad() / td.inertia_kg_m2(),
            c.feedback_rad_per_nm_s
                .map_or(String::new(), |z| format!("{z:.4e}")),
            c.feedback_rad_per_nm_s.map_or(f64::NAN, |z| z * zeta),
            c.highpass_s.map_or(String::new(), num),
            c.lowpass_s.map_or(String::new(), num),
        ),
        _ => String::new(),
    };
    let _ = writeln!(
        s,
        "{tuning}  top section zeta = {} N m s/rad, first torsional resonance f_c {f1}; reflection \
         at f_c |R| = {}",
        num(zeta),
        c.reflection_at_first_resonance
            .map_or("-".to_string(), |r| format!("{r:.3}")),
    );
    if let Some(b) = &r.bit {
        let f = m.bit().friction().expect("on bottom");
        let _ = writeln!(
            s,
            "Bit on bottom: W = {} N, r = {} m, mu_s = {}, mu_d = {}, omega_v = {} rad/s\n  holds up \
             to mu_s W r = {:.0} N m at rest, slides at down to mu_d W r = {:.0} N m; weakening \
             slope {:.0} N m s/rad (below the lowest section's zeta = {:.0})",
            num(f.weight_on_bit_n),
            num(f.radius_m),
            num(f.static_coefficient),
            num(f.dynamic_coefficient),
            num(f.decay_speed_rad_s),
            b.static_torque_nm,
            b.dynamic_torque_nm,
            b.weakening_slope_nm_s_per_rad,
            b.bottom_impedance_nm_s_per_rad
        );
    }
    if let Some(a) = &r.axial {
        let setpoint = |rows: &[[f64; 2]], unit: &str| match rows {
            [[_, v]] => format!("{} {unit}", num(*v)),
            rows => {
                let rows: Vec<String> = rows
                    .iter()
                    .map(|[t, v]| format!("[{} s, {}]", num(*t), num(*v)))
                    .collect();
                format!("piecewise linear {} {unit}", rows.join(", "))
            }
        };
        let top = match &a.hook_load_n {
            Some(f) => format!(
                "the block holds the hook load {} (static off-bottom hook load {} N); its \
                 speed follows",
                setpoint(f, "N"),
                num(r.loads.hook_load_n)
            ),
            None => format!(
                "block speed, downward positive, {}",
                setpoint(a.block_speed_m_per_h.as_deref().unwrap_or_default(), "m/h")
            ),
        };
        let _ = writeln!(
            s,
            "\nHoist (axial model on): {top}; axial damping {} 1/s",
            num(a.damping_per_s)
        );
        if let Some(b) = &a.bha {
            let _ = writeln!(
                s,
                "  BHA lumped at the bit: M = {} kg, I = {} kg m^2; the string carries its \
                 buoyed weight, {:.1} kN along the string at the bit",
                num(b.mass_kg),
                num(b.inertia_kg_m2),
                b.weight_along_string_n / 1e3
            );
        }
        if let Some(j) = &a.jsv19 {
            let _ = writeln!(
                s,
                "  compatibility \"jsv19\": the public code's equations (docs/model.md §11): the \
                 speeds damped at twice its k_a, k_t (the rates shown), its bit switching on the \
                 lowest cell's speeds ({} m/s, {} rad/s), the depth of cut transported on {} \
                 cells (unstable above {:.1} rad/s = {:.0} rpm), its state at t = 0",
                num(j.axial_threshold_m_s),
                num(j.torsional_threshold_rad_s),
                j.depth_of_cut_cells,
                j.stable_below_rad_s,
                units::rpm(j.stable_below_rad_s),
            );
        }
        for (i, x) in a.sections.iter().enumerate() {
            let _ = writeln!(
                s,
                "  section {i}: E = {} Pa, axial wave speed {:.1} m/s, impedance {:.4e} N s/m",
                num(x.youngs_modulus_pa),
                x.wave_speed_m_s,
                x.impedance_n_s_per_m
            );
        }
        if let Some(b) = &a.bit_rock {
            let _ = writeln!(
                s,
                "Bit drilling on bottom (Detournay): cutting {:.4e} N/m and {:.4e} N m/m of depth \
                 of cut, full wear-flat contact {:.1} kN at an arm of {:.4} m, {} blades",
                b.cutting_weight_n_per_m,
                b.cutting_torque_nm_per_m,
                b.full_contact_force_n / 1e3,
                b.contact_arm_m,
                b.blades
            );
            if let Some(d) = &b.steady {
                let _ = writeln!(
                    s,
                    "  steady at {} m/h and {} rpm: depth of cut {:.3} mm per revolution, \
                     weight on bit {:.2} kN, torque on bit {:.3} kN m",
                    num(d.rop_m_per_h),
                    num(d.rpm),
                    d.depth_of_cut_m * 1e3,
                    d.weight_on_bit_n / 1e3,
                    d.torque_on_bit_nm / 1e3
                );
                if a.hook_load_n.is_some() {
                    let _ = writeln!(
                        s,
                        "  (the hook load held at the end of the run: the block speed of the \
                         force balance on the whole string, without wall friction)"
                    );
                }
            }
        }
    }
    let _ = writeln!(s);
    let g = &r.grid;
    let scheme = match case.numerics.scheme {
        Scheme::Upwind { courant } => {
            format!(
                "first-order upwind scheme (Courant number at most {})",
                num(courant)
            )
        }
        Scheme::Characteristic => "characteristic scheme (Courant number 1)".to_string(),
    };
    let _ = writeln!(
        s,
        "Grid: {}, {} cells, dt = {:.4e} s ({} steps per controller sample), largest Courant number {:.4}",
        scheme, g.cells, g.dt_s, g.steps_per_controller_sample, g.max_courant
    );
    for (i, x) in r.sections.iter().enumerate() {
        let _ = write!(
            s,
            "  section {i}: {} cells of {:.3} m, Courant {:.4}",
            x.cells, x.dx_m, x.courant
        );
        match r.axial.as_ref().map(|a| &a.sections[i]) {
            Some(a) => {
                let _ = writeln!(s, " (torsional), {:.4} (axial)", a.courant);
            }
            None => {
                let _ = writeln!(s);
            }
        }
    }
    let _ = writeln!(
        s,
        "Run: {} s simulated, trend every {} s, {} steps, {:.3e} cell updates",
        case.run.duration_s(),
        case.run.output_period_s(),
        g.steps,
        g.cell_updates
    );
    if !r.profile_times_s.is_empty() {
        let _ = writeln!(
            s,
            "  profiles at {} s",
            r.profile_times_s
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    s
}

/// `v` with up to six significant digits and no trailing zeros.
fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_read_short() {
        assert_eq!(num(0.08333333333333333), "0.0833333");
        assert_eq!(num(38000.0), "38000");
        assert_eq!(num(0.01), "0.01");
        assert_eq!(num(61e9), "61000000000");
        assert_eq!(num(0.0), "0");
    }
}
