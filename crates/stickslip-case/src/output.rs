//! Result files: their formats, and an output folder written whole or not at all.
//!
//! * `trend.csv`: one row per output period, header [`TREND_HEADER`]; speeds in rpm,
//!   torques in N m.
//! * `profiles.csv`: one row per cell per snapshot, header [`PROFILES_HEADER`]: the
//!   snapshot time, cell-centre measured depth, torque and speed there, and the
//!   break-off torque τ̄(x) = ∫ₓᴸ F_c dξ (paper eq. 26) at that depth.
//! * `well.csv`: the well path and the static loads along the string, bit off bottom,
//!   one row per depth, header [`WELL_HEADER`]: position (north, east, TVD),
//!   inclination and azimuth in degrees, dogleg severity in deg/30 m, effective
//!   tension, normal force per metre and the static and dynamic friction torque per
//!   metre of the case's normal-force model (docs/model.md §3).
//!
//! [`OutputDir`] (from [`crate::folder`]) writes the folder whole or not at all and
//! never replaces anything stickslip did not write.

use std::io::{self, Write};
use stickslip::friction::LoadProfile;
use stickslip::output::TrendRow;
use stickslip::{Profile, RPM, Trend};

/// Header of `trend.csv`.
pub const TREND_HEADER: &str =
    "time_s,top_drive_speed_rpm,motor_torque_nm,surface_torque_nm,bit_speed_rpm";

/// Header of `profiles.csv`.
pub const PROFILES_HEADER: &str = "time_s,md_m,torque_nm,speed_rpm,break_off_torque_nm";

/// Header of `well.csv`.
pub const WELL_HEADER: &str = "md_m,north_m,east_m,tvd_m,inclination_deg,azimuth_deg,\
dogleg_severity_deg_per_30m,tension_n,normal_force_n_per_m,static_friction_nm_per_m,\
dynamic_friction_nm_per_m";

/// Decimals that print every multiple of `period_s` exactly (at most 9).
pub fn time_decimals(period_s: f64) -> usize {
    (0..9)
        .find(|&d| {
            let scaled = period_s * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(9)
}

/// Write `trend` as CSV; times printed with the decimals of `output_period_s`.
pub fn write_trend_csv(mut w: impl Write, trend: &Trend, output_period_s: f64) -> io::Result<()> {
    let d = time_decimals(output_period_s);
    writeln!(w, "{TREND_HEADER}")?;
    for i in 0..trend.len() {
        write_trend_row(
            &mut w,
            &TrendRow {
                time_s: trend.time_s[i],
                top_drive_speed_rad_s: trend.top_drive_speed_rad_s[i],
                motor_torque_nm: trend.motor_torque_nm[i],
                surface_torque_nm: trend.surface_torque_nm[i],
                bit_speed_rad_s: trend.bit_speed_rad_s[i],
            },
            d,
        )?;
    }
    w.flush()
}

/// Write one row of `trend.csv` (after [`TREND_HEADER`]) with `decimals` for the time
/// (see [`time_decimals`]); for streaming a long run's rows as they come.
pub fn write_trend_row(mut w: impl Write, r: &TrendRow, decimals: usize) -> io::Result<()> {
    writeln!(
        w,
        "{:.decimals$},{:.6},{:.3},{:.3},{:.6}",
        r.time_s,
        r.top_drive_speed_rad_s / RPM,
        r.motor_torque_nm,
        r.surface_torque_nm,
        r.bit_speed_rad_s / RPM,
    )
}

/// Write `profiles` as CSV. `break_off_nm[j]` is the break-off torque at the depth
/// of cell j (the same cells in every profile).
pub fn write_profiles_csv(
    mut w: impl Write,
    profiles: &[Profile],
    break_off_nm: &[f64],
) -> io::Result<()> {
    writeln!(w, "{PROFILES_HEADER}")?;
    for p in profiles {
        for j in 0..p.md_m.len() {
            writeln!(
                w,
                "{:.6},{:.3},{:.3},{:.6},{:.3}",
                p.time_s,
                p.md_m[j],
                p.torque_nm[j],
                p.speed_rad_s[j] / RPM,
                break_off_nm.get(j).copied().unwrap_or(f64::NAN),
            )?;
        }
    }
    w.flush()
}

/// Write the static loads `loads` as `well.csv`.
pub fn write_well_csv(mut w: impl Write, loads: &LoadProfile) -> io::Result<()> {
    writeln!(w, "{WELL_HEADER}")?;
    for j in 0..loads.len() {
        writeln!(
            w,
            "{:.3},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.1},{:.3},{:.4},{:.4}",
            loads.md_m[j],
            loads.north_m[j],
            loads.east_m[j],
            loads.tvd_m[j],
            loads.inclination_deg[j],
            loads.azimuth_deg[j],
            loads.dogleg_severity_deg_per_30m[j],
            loads.tension_n[j],
            loads.normal_force_n_per_m[j],
            loads.static_torque_nm_per_m[j],
            loads.dynamic_torque_nm_per_m[j],
        )?;
    }
    w.flush()
}

pub use crate::folder::OutputDir;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_follow_the_period() {
        assert_eq!(time_decimals(0.01), 2);
        assert_eq!(time_decimals(0.1), 1);
        assert_eq!(time_decimals(1.0), 0);
        assert_eq!(time_decimals(0.005), 3);
    }
}
