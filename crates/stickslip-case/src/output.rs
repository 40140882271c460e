//! Result files: their formats, and an output folder written whole or not at all.
//!
//! * `trend.csv`: one row per output period, header [`TREND_HEADER`]; speeds in rpm,
//!   torques in N m. With the axial model on (`[hoist]`) the columns of
//!   [`AXIAL_TREND_COLUMNS`] follow: bit axial speed in m/s, hook load, weight and
//!   torque on bit.
//! * `profiles.csv`: one row per cell per snapshot, header [`PROFILES_HEADER`]: the
//!   snapshot time, cell-centre measured depth, torque and speed there, and the
//!   break-off torque τ̄(x) = ∫ₓᴸ F_c dξ (paper eq. 26) at that depth; with the axial
//!   model on, [`AXIAL_PROFILE_COLUMNS`] follow (tension in N, axial speed in m/s).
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
use stickslip::output::{AxialTrend, TrendRow};
use stickslip::{Profile, RPM, Trend};

/// Header of `trend.csv`.
pub const TREND_HEADER: &str =
    "time_s,top_drive_speed_rpm,motor_torque_nm,surface_torque_nm,bit_speed_rpm";

/// The columns `trend.csv` gains with the axial model on, after [`TREND_HEADER`].
pub const AXIAL_TREND_COLUMNS: &str = "bit_axial_speed_m_s,hook_load_n,weight_on_bit_n,torque_on_bit_nm,depth_of_cut_m,block_speed_m_s";

/// The header of `trend.csv`: [`TREND_HEADER`], then [`AXIAL_TREND_COLUMNS`] when
/// `axial`.
pub fn trend_header(axial: bool) -> String {
    if axial {
        format!("{TREND_HEADER},{AXIAL_TREND_COLUMNS}")
    } else {
        TREND_HEADER.to_string()
    }
}

/// Header of `profiles.csv`.
pub const PROFILES_HEADER: &str = "time_s,md_m,torque_nm,speed_rpm,break_off_torque_nm";

/// The columns `profiles.csv` gains with the axial model on.
pub const AXIAL_PROFILE_COLUMNS: &str = "axial_force_n,axial_speed_m_s";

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

/// Write `trend` as CSV, with the axial columns of `axial` (a coupled run's, a row
/// for each of `trend`'s) when given: the file `stickslip simulate` streams, header
/// [`trend_header`] and rows [`write_trend_row`]; times printed with the decimals of
/// `output_period_s`.
pub fn write_trend_csv(
    mut w: impl Write,
    trend: &Trend,
    axial: Option<&AxialTrend>,
    output_period_s: f64,
) -> io::Result<()> {
    let d = time_decimals(output_period_s);
    writeln!(w, "{}", trend_header(axial.is_some()))?;
    for i in 0..trend.len() {
        write_trend_row(
            &mut w,
            &TrendRow {
                time_s: trend.time_s[i],
                top_drive_speed_rad_s: trend.top_drive_speed_rad_s[i],
                motor_torque_nm: trend.motor_torque_nm[i],
                surface_torque_nm: trend.surface_torque_nm[i],
                bit_speed_rad_s: trend.bit_speed_rad_s[i],
                axial: axial.map(|a| a.row(i)),
            },
            d,
        )?;
    }
    w.flush()
}

/// `value` with `decimals` digits after the point, exactly as `format!("{value:.decimals$}")`
/// prints it, several times faster: the result files print hundreds of thousands of
/// numbers, and the standard library's exact decimal rounding (Grisu with a bignum
/// fallback) was the largest cost of a `simulate` outside the time loop.
///
/// The number is scaled by 10^decimals (exact in `f64` for decimals ≤ 22) and rounded
/// to an integer, which gives the standard library's digits whenever the scaled value
/// is not within a few rounding errors of a tie (…5 exactly); then, and for huge,
/// non-finite or very precise values, it falls back to `format!`. The sign is printed
/// as the standard library does: for every negative value and −0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed(pub f64, pub usize);

impl std::fmt::Display for Fixed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const POW10: [f64; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
        const POW10_U64: [u64; 10] = [
            1,
            10,
            100,
            1_000,
            10_000,
            100_000,
            1_000_000,
            10_000_000,
            100_000_000,
            1_000_000_000,
        ];
        let Fixed(v, d) = *self;
        if d < POW10.len() && v.is_finite() {
            let scaled = v.abs() * POW10[d];
            // Below 2^52 the integers and the halves are exact; the product's error
            // is at most half an ulp of it, so a margin of 4 ulps decides the rounding.
            if scaled < 4.0e15 {
                let r = scaled.round();
                let from_tie = 0.5 - (scaled - r).abs();
                if from_tie > 4.0 * f64::EPSILON * scaled.max(1.0) {
                    let n = r as u64;
                    let mut buf = [0u8; 40];
                    let mut i = buf.len();
                    let mut push = |i: &mut usize, b: u8| {
                        *i -= 1;
                        buf[*i] = b;
                    };
                    let (mut int, mut frac) = (n / POW10_U64[d], n % POW10_U64[d]);
                    for _ in 0..d {
                        push(&mut i, b'0' + (frac % 10) as u8);
                        frac /= 10;
                    }
                    if d > 0 {
                        push(&mut i, b'.');
                    }
                    loop {
                        push(&mut i, b'0' + (int % 10) as u8);
                        int /= 10;
                        if int == 0 {
                            break;
                        }
                    }
                    if v.is_sign_negative() {
                        push(&mut i, b'-');
                    }
                    // Only ASCII digits, '.' and '-' were written.
                    return f
                        .write_str(std::str::from_utf8(&buf[i..]).map_err(|_| std::fmt::Error)?);
                }
            }
        }
        write!(f, "{v:.d$}")
    }
}

/// Write one row of `trend.csv` (after [`TREND_HEADER`]) with `decimals` for the time
/// (see [`time_decimals`]), and the axial columns of a row that has them; for
/// streaming a long run's rows as they come.
pub fn write_trend_row(mut w: impl Write, r: &TrendRow, decimals: usize) -> io::Result<()> {
    write!(
        w,
        "{},{},{},{},{}",
        Fixed(r.time_s, decimals),
        Fixed(r.top_drive_speed_rad_s / RPM, 6),
        Fixed(r.motor_torque_nm, 3),
        Fixed(r.surface_torque_nm, 3),
        Fixed(r.bit_speed_rad_s / RPM, 6),
    )?;
    if let Some(a) = &r.axial {
        write!(
            w,
            ",{},{},{},{},{},{}",
            Fixed(a.bit_axial_speed_m_s, 6),
            Fixed(a.hook_load_n, 1),
            Fixed(a.weight_on_bit_n, 1),
            Fixed(a.torque_on_bit_nm, 3),
            Fixed(a.depth_of_cut_m, 7),
            Fixed(a.block_speed_m_s, 6),
        )?;
    }
    writeln!(w)
}

/// Write the header of `profiles.csv`, with the axial columns when `axial`.
pub fn write_profiles_header(mut w: impl Write, axial: bool) -> io::Result<()> {
    if axial {
        writeln!(w, "{PROFILES_HEADER},{AXIAL_PROFILE_COLUMNS}")
    } else {
        writeln!(w, "{PROFILES_HEADER}")
    }
}

/// Write the rows of one profile `p` of `profiles.csv`. `break_off_nm[j]` is the
/// break-off torque at the depth of cell j (the same cells in every profile).
pub fn write_profile(mut w: impl Write, p: &Profile, break_off_nm: &[f64]) -> io::Result<()> {
    for j in 0..p.md_m.len() {
        write!(
            w,
            "{},{},{},{},{}",
            Fixed(p.time_s, 6),
            Fixed(p.md_m[j], 3),
            Fixed(p.torque_nm[j], 3),
            Fixed(p.speed_rad_s[j] / RPM, 6),
            Fixed(break_off_nm.get(j).copied().unwrap_or(f64::NAN), 3),
        )?;
        if let Some(a) = &p.axial {
            write!(
                w,
                ",{},{}",
                Fixed(a.force_n[j], 1),
                Fixed(a.speed_m_s[j], 6)
            )?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// Write the static loads `loads` as `well.csv`.
pub fn write_well_csv(mut w: impl Write, loads: &LoadProfile) -> io::Result<()> {
    writeln!(w, "{WELL_HEADER}")?;
    for j in 0..loads.len() {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            Fixed(loads.md_m[j], 3),
            Fixed(loads.north_m[j], 4),
            Fixed(loads.east_m[j], 4),
            Fixed(loads.tvd_m[j], 4),
            Fixed(loads.inclination_deg[j], 4),
            Fixed(loads.azimuth_deg[j], 4),
            Fixed(loads.dogleg_severity_deg_per_30m[j], 4),
            Fixed(loads.tension_n[j], 1),
            Fixed(loads.normal_force_n_per_m[j], 3),
            Fixed(loads.static_torque_nm_per_m[j], 4),
            Fixed(loads.dynamic_torque_nm_per_m[j], 4),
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

    fn std_fixed(v: f64, d: usize) -> String {
        format!("{v:.d$}")
    }

    #[test]
    fn fixed_prints_as_the_standard_library_at_ties_signs_and_edges() {
        let cases = [
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            -2.5,
            0.125,
            0.375,
            1.0005,
            1.0015,
            2.675,
            0.045,
            -0.0004,
            -0.0005,
            1e-7,
            -1e-7,
            999.9995,
            999.9994999,
            123456.7895,
            4.0e15,
            3.9e15,
            1e16,
            1e300,
            -1e300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            60.0,
            59.99999949999,
            12_345.678_5,
        ];
        for v in cases {
            for d in 0..12 {
                assert_eq!(
                    Fixed(v, d).to_string(),
                    std_fixed(v, d),
                    "{v:e} with {d} decimals"
                );
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn fixed_prints_as_the_standard_library(
            mantissa in -1.0e6f64..1.0e6,
            exponent in -8i32..9,
            d in 0usize..10,
        ) {
            let v = mantissa * 10f64.powi(exponent);
            proptest::prop_assert_eq!(Fixed(v, d).to_string(), std_fixed(v, d));
        }

        #[test]
        fn fixed_prints_every_bit_pattern_as_the_standard_library(bits in proptest::num::u64::ANY, d in 0usize..10) {
            let v = f64::from_bits(bits);
            proptest::prop_assert_eq!(Fixed(v, d).to_string(), std_fixed(v, d));
        }
    }
}
