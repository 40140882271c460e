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
//!   metre of the case's normal-force model (MODEL.md §3).
//!
//! [`OutputDir`] writes into a hidden temporary folder beside the target and renames
//! it into place at the end, so a failed run leaves no half-written folder behind.

use crate::error::CaseError;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use stickslip::friction::LoadProfile;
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
        writeln!(
            w,
            "{:.d$},{:.6},{:.3},{:.3},{:.6}",
            trend.time_s[i],
            trend.top_drive_speed_rad_s[i] / RPM,
            trend.motor_torque_nm[i],
            trend.surface_torque_nm[i],
            trend.bit_speed_rad_s[i] / RPM,
        )?;
    }
    w.flush()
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

/// An output folder that appears whole when [`OutputDir::commit`] is called, and not
/// at all if the writer is dropped before that (an error, a panic).
///
/// Files go into `.NAME.partial-PID` beside the target. On commit an existing
/// target folder is replaced (moved aside, the new one renamed in, the old removed).
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    temp: PathBuf,
    committed: bool,
}

impl OutputDir {
    /// Prepare to write the folder `target`: create its parent folders and the
    /// temporary folder. Fails early, before any work is done, when the place cannot
    /// be written or `target` is an existing file.
    pub fn create(target: &Path) -> Result<Self, CaseError> {
        let fail = |path: &Path, action: &str, source: io::Error| CaseError::Output {
            path: path.to_path_buf(),
            action: action.to_string(),
            source,
        };
        if target.exists() && !target.is_dir() {
            return Err(fail(
                target,
                "write the output folder there",
                io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    "a file of that name exists; give a folder name",
                ),
            ));
        }
        if let Some(file) = target.ancestors().skip(1).find(|a| a.is_file()) {
            return Err(fail(
                target,
                "create the output folder",
                io::Error::new(
                    io::ErrorKind::NotADirectory,
                    format!("{} is a file, not a folder", file.display()),
                ),
            ));
        }
        let name = target
            .file_name()
            .ok_or_else(|| {
                fail(
                    target,
                    "use this as the output folder",
                    io::Error::new(io::ErrorKind::InvalidInput, "it has no folder name"),
                )
            })?
            .to_string_lossy()
            .into_owned();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(|e| fail(target, "create the output folder", e))?;
        let temp = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if temp.exists() {
            fs::remove_dir_all(&temp).map_err(|e| fail(&temp, "clear an old partial folder", e))?;
        }
        fs::create_dir(&temp).map_err(|e| fail(target, "create the output folder", e))?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            committed: false,
        })
    }

    /// The folder the output will have when committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a file named `name` is written now (inside the temporary folder).
    pub fn path_of(&self, name: &str) -> PathBuf {
        self.temp.join(name)
    }

    /// Write the file `name` with `fill`, buffered.
    pub fn write(
        &self,
        name: &str,
        fill: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
    ) -> Result<(), CaseError> {
        let path = self.path_of(name);
        let result = fs::File::create(&path).and_then(|f| {
            let mut w = BufWriter::new(f);
            fill(&mut w)?;
            w.flush()
        });
        result.map_err(|source| CaseError::Output {
            path: self.target.join(name),
            action: format!("write {name}"),
            source,
        })
    }

    /// Move the finished folder into place, replacing an older one.
    pub fn commit(mut self) -> Result<PathBuf, CaseError> {
        let fail = |action: &str, source: io::Error| CaseError::Output {
            path: self.target.clone(),
            action: action.to_string(),
            source,
        };
        let old = self.temp.with_extension("old");
        if self.target.exists() {
            fs::rename(&self.target, &old)
                .map_err(|e| fail("replace the existing output folder", e))?;
        }
        if let Err(e) = fs::rename(&self.temp, &self.target) {
            if old.exists() {
                let _ = fs::rename(&old, &self.target);
            }
            return Err(fail("move the finished output into place", e));
        }
        self.committed = true;
        if old.exists() {
            fs::remove_dir_all(&old).map_err(|e| fail("remove the previous output folder", e))?;
        }
        Ok(self.target.clone())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.temp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("stickslip-case-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn decimals_follow_the_period() {
        assert_eq!(time_decimals(0.01), 2);
        assert_eq!(time_decimals(0.1), 1);
        assert_eq!(time_decimals(1.0), 0);
        assert_eq!(time_decimals(0.005), 3);
    }

    #[test]
    fn folder_appears_whole_or_not_at_all() {
        let base = scratch("outdir");
        let target = base.join("a/b/run");
        {
            let out = OutputDir::create(&target).unwrap();
            out.write("x.txt", |w| writeln!(w, "one")).unwrap();
            // dropped without commit
        }
        assert!(!target.exists());
        assert_eq!(
            fs::read_dir(base.join("a/b")).unwrap().count(),
            0,
            "temp removed"
        );
        let out = OutputDir::create(&target).unwrap();
        out.write("x.txt", |w| writeln!(w, "two")).unwrap();
        out.commit().unwrap();
        assert_eq!(fs::read_to_string(target.join("x.txt")).unwrap(), "two\n");
        // replace
        let out = OutputDir::create(&target).unwrap();
        out.write("y.txt", |w| writeln!(w, "three")).unwrap();
        out.commit().unwrap();
        assert!(!target.join("x.txt").exists());
        assert!(target.join("y.txt").exists());
        assert_eq!(fs::read_dir(base.join("a/b")).unwrap().count(), 1);
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn refuses_a_folder_under_a_file() {
        let base = scratch("underfile");
        fs::write(base.join("file"), "x").unwrap();
        let err = OutputDir::create(&base.join("file/run"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("cannot create the output folder"), "{err}");
        let err = OutputDir::create(&base.join("file"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("a file of that name exists"), "{err}");
        let err = OutputDir::create(&base.join("file/run"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("file is a file, not a folder"), "{err}");
        fs::remove_dir_all(&base).unwrap();
    }
}
