//! The well path: survey stations joined by minimum curvature.
//!
//! Between two stations with unit tangents t₁, t₂ and dogleg angle β = ∠(t₁, t₂), the
//! path is a circular arc: at a fraction f of the interval the tangent is
//! t(f) = [sin((1−f)β) t₁ + sin(fβ) t₂] / sin β. For a planar build (constant
//! azimuth) this is inclination linear in measured depth, as the reference code
//! interpolates. Positions follow the minimum-curvature formula
//! Δr = ΔMD/2 · RF(β) · (t₁ + t₂), RF = (2/β) tan(β/2).
//!
//! Coordinates: north, east, true vertical depth (down), all in metres.

use crate::error::{At, ModelError, finite, in_range, non_negative, positive};
use crate::key::Path;

/// A survey station in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Measured depth \[m\].
    pub md_m: f64,
    /// Inclination from vertical \[rad\].
    pub inclination_rad: f64,
    /// Azimuth from north, clockwise \[rad\].
    pub azimuth_rad: f64,
}

/// A point on the well path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Measured depth \[m\].
    pub md_m: f64,
    /// Inclination \[rad\].
    pub inclination_rad: f64,
    /// Azimuth \[rad\], in [0, 2π).
    pub azimuth_rad: f64,
    /// North \[m\].
    pub north_m: f64,
    /// East \[m\].
    pub east_m: f64,
    /// True vertical depth \[m\].
    pub tvd_m: f64,
}

/// A validated well: survey and bit depth.
#[derive(Debug, Clone, PartialEq)]
pub struct Well {
    stations: Vec<Station>,
    /// Positions (north, east, tvd) at the stations.
    positions: Vec<[f64; 3]>,
    /// Unit tangents at the stations, computed once (every depth evaluation reads
    /// the two of its interval).
    tangents: Vec<[f64; 3]>,
    /// Dogleg angle β of each interval \[rad\].
    doglegs: Vec<f64>,
    bit_depth_m: f64,
    mud_density_kg_m3: f64,
}

/// One survey interval seen from a depth inside it.
struct Arc {
    /// Index of the station at the top of the interval.
    interval: usize,
    /// The depth, clamped to the interval \[m\].
    md_m: f64,
    /// Fraction f of the interval above `md_m`.
    fraction: f64,
    /// Interval length ΔMD \[m\].
    length_m: f64,
    /// Dogleg angle β \[rad\].
    beta: f64,
    /// Unit tangents at the top and bottom stations.
    ta: Vec3,
    tb: Vec3,
}

type Vec3 = [f64; 3];

fn tangent(inc: f64, azi: f64) -> Vec3 {
    [inc.sin() * azi.cos(), inc.sin() * azi.sin(), inc.cos()]
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Dogleg angle between two unit tangents, accurate for small and large angles.
fn dogleg(a: Vec3, b: Vec3) -> f64 {
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    norm(cross).atan2(dot(a, b))
}

/// Ratio factor RF = (2/β) tan(β/2), → 1 as β → 0.
fn ratio_factor(beta: f64) -> f64 {
    if beta < 1e-6 {
        1.0 + beta * beta / 12.0
    } else {
        2.0 / beta * (beta / 2.0).tan()
    }
}

/// Tangent at fraction `f` of the arc from `a` to `b` with dogleg `beta`.
fn slerp(a: Vec3, b: Vec3, beta: f64, f: f64) -> Vec3 {
    if beta < 1e-9 {
        let t = [
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        ];
        let n = norm(t);
        return [t[0] / n, t[1] / n, t[2] / n];
    }
    let s = beta.sin();
    let wa = ((1.0 - f) * beta).sin() / s;
    let wb = (f * beta).sin() / s;
    [
        wa * a[0] + wb * b[0],
        wa * a[1] + wb * b[1],
        wa * a[2] + wb * b[2],
    ]
}

fn angles(t: Vec3) -> (f64, f64) {
    let inc = t[2].clamp(-1.0, 1.0).acos();
    let mut azi = t[1].atan2(t[0]);
    if azi < 0.0 {
        azi += std::f64::consts::TAU;
    }
    (inc, azi)
}

impl Well {
    /// Validate survey rows `[MD m, inclination deg, azimuth deg]` and the bit depth.
    pub fn new(survey_deg: &[[f64; 3]], bit_depth_m: f64) -> Result<Self, ModelError> {
        let bit_depth_m = positive("well.bit_depth_m", bit_depth_m)?;
        if survey_deg.len() < 2 {
            return Err(ModelError::SurveyTooShort {
                key: Path::of("well.survey"),
                count: survey_deg.len(),
            });
        }
        let mut stations = Vec::with_capacity(survey_deg.len());
        for (row, r) in survey_deg.iter().enumerate() {
            let at = |column| At::column(Path::of("well.survey").index(row), column);
            let md = finite(at("measured depth"), r[0])?;
            let inc = in_range(at("inclination"), r[1], 0.0, 180.0)?;
            let azi = finite(at("azimuth"), r[2])?;
            if row == 0 && md != 0.0 {
                return Err(ModelError::SurveyNotFromSurface {
                    key: Path::of("well.survey").index(0),
                    md_m: md,
                });
            }
            if let Some(prev) = stations.last().map(|s: &Station| s.md_m)
                && md <= prev
            {
                return Err(ModelError::SurveyNotIncreasing {
                    key: Path::of("well.survey").index(row),
                    md_m: md,
                    previous_m: prev,
                });
            }
            stations.push(Station {
                md_m: md,
                inclination_rad: inc.to_radians(),
                azimuth_rad: azi.to_radians().rem_euclid(std::f64::consts::TAU),
            });
        }
        let last_md_m = stations.last().map_or(0.0, |s| s.md_m);
        if bit_depth_m > last_md_m * (1.0 + 1e-12) {
            return Err(ModelError::BitBelowSurvey {
                key: Path::of("well.bit_depth_m"),
                bit_depth_m,
                last_md_m,
            });
        }
        let tangents: Vec<[f64; 3]> = stations
            .iter()
            .map(|s| tangent(s.inclination_rad, s.azimuth_rad))
            .collect();
        let doglegs: Vec<f64> = tangents.windows(2).map(|t| dogleg(t[0], t[1])).collect();
        let mut positions = vec![[0.0; 3]];
        for (i, w) in stations.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let (ta, tb) = (tangents[i], tangents[i + 1]);
            let beta = doglegs[i];
            let k = (b.md_m - a.md_m) / 2.0 * ratio_factor(beta);
            let p = positions.last().copied().unwrap_or([0.0; 3]);
            positions.push([
                p[0] + k * (ta[0] + tb[0]),
                p[1] + k * (ta[1] + tb[1]),
                p[2] + k * (ta[2] + tb[2]),
            ]);
        }
        Ok(Self {
            stations,
            positions,
            tangents,
            doglegs,
            bit_depth_m,
            mud_density_kg_m3: 0.0,
        })
    }

    /// Survey stations.
    pub fn stations(&self) -> &[Station] {
        &self.stations
    }
    /// Bit depth \[m\].
    pub fn bit_depth_m(&self) -> f64 {
        self.bit_depth_m
    }

    /// Index of the survey interval holding `md_m` (clamped to the survey).
    fn interval(&self, md_m: f64) -> usize {
        let n = self.stations.len();
        let i = self.stations.partition_point(|s| s.md_m <= md_m);
        i.clamp(1, n - 1) - 1
    }

    /// The arc holding `md_m` (clamped to the survey).
    fn arc_at(&self, md_m: f64) -> Arc {
        let i = self.interval(md_m);
        let (a, b) = (self.stations[i], self.stations[i + 1]);
        let md = md_m.clamp(a.md_m, b.md_m);
        Arc {
            interval: i,
            md_m: md,
            fraction: (md - a.md_m) / (b.md_m - a.md_m),
            length_m: b.md_m - a.md_m,
            beta: self.doglegs[i],
            ta: self.tangents[i],
            tb: self.tangents[i + 1],
        }
    }

    /// The point at measured depth `md_m` (clamped to the survey), by minimum curvature.
    pub fn point_at(&self, md_m: f64) -> PathPoint {
        let arc = self.arc_at(md_m);
        let (ta, beta, f) = (arc.ta, arc.beta, arc.fraction);
        let t = slerp(ta, arc.tb, beta, f);
        let (inclination_rad, azimuth_rad) = if beta < 1e-12 {
            let a = self.stations[arc.interval];
            (a.inclination_rad, a.azimuth_rad)
        } else {
            angles(t)
        };
        let i = arc.interval;
        let md = arc.md_m;
        let k = (md - self.stations[i].md_m) / 2.0 * ratio_factor(f * beta);
        let p = self.positions[i];
        PathPoint {
            md_m: md,
            inclination_rad,
            azimuth_rad,
            north_m: p[0] + k * (ta[0] + t[0]),
            east_m: p[1] + k * (ta[1] + t[1]),
            tvd_m: p[2] + k * (ta[2] + t[2]),
        }
    }

    /// Unit tangent t = (north, east, down) of the path at `md_m`.
    pub fn tangent_at(&self, md_m: f64) -> [f64; 3] {
        let arc = self.arc_at(md_m);
        slerp(arc.ta, arc.tb, arc.beta, arc.fraction)
    }

    /// Curvature vector dt/ds [1/m] at `md_m`, (north, east, down): the derivative of
    /// the unit tangent along the minimum-curvature arc,
    /// dt/ds = β/ΔMD · [cos(fβ) t₂ − cos((1−f)β) t₁] / sin β. Its length is the dogleg
    /// severity, its direction the principal normal; unlike d(inc)/ds and d(azi)/ds it
    /// is defined in a vertical hole too. At a station the arc below applies.
    pub fn curvature_at(&self, md_m: f64) -> [f64; 3] {
        let arc = self.arc_at(md_m);
        let (beta, f) = (arc.beta, arc.fraction);
        if beta < 1e-9 {
            return [0.0; 3];
        }
        let scale = beta / arc.length_m / beta.sin();
        let wa = -((1.0 - f) * beta).cos() * scale;
        let wb = (f * beta).cos() * scale;
        [
            wa * arc.ta[0] + wb * arc.tb[0],
            wa * arc.ta[1] + wb * arc.tb[1],
            wa * arc.ta[2] + wb * arc.tb[2],
        ]
    }

    /// Inclination at `md_m` \[rad\].
    pub fn inclination_at(&self, md_m: f64) -> f64 {
        // As point_at, without the position.
        let arc = self.arc_at(md_m);
        if arc.beta < 1e-12 {
            self.stations[arc.interval].inclination_rad
        } else {
            angles(slerp(arc.ta, arc.tb, arc.beta, arc.fraction)).0
        }
    }

    /// Dogleg severity of the survey interval holding `md_m` [rad/m]: constant along
    /// each minimum-curvature arc.
    pub fn dogleg_severity_at(&self, md_m: f64) -> f64 {
        let arc = self.arc_at(md_m);
        arc.beta / arc.length_m
    }

    /// Dogleg severity at `md_m` in the field unit, degrees per 30 m.
    pub fn dogleg_severity_deg_per_30m_at(&self, md_m: f64) -> f64 {
        self.dogleg_severity_at(md_m).to_degrees() * 30.0
    }

    /// Density of the fluid in the hole ρ_mud [kg/m³] (0 unless set).
    pub fn mud_density_kg_m3(&self) -> f64 {
        self.mud_density_kg_m3
    }

    /// The same well filled with fluid of density `mud_density_kg_m3` (≥ 0).
    pub fn with_mud_density(mut self, mud_density_kg_m3: f64) -> Result<Self, ModelError> {
        self.mud_density_kg_m3 = non_negative("well.mud_density_kg_m3", mud_density_kg_m3)?;
        Ok(self)
    }

    /// Measured depth of the last survey station \[m\]: the end of the well.
    pub fn survey_end_md_m(&self) -> f64 {
        self.stations.last().map_or(0.0, |s| s.md_m)
    }

    /// Measured depths of the stations strictly inside (0, bit depth): the places
    /// where the curvature of the path may jump.
    pub fn breakpoints_m(&self) -> impl Iterator<Item = f64> + '_ {
        self.stations
            .iter()
            .map(|s| s.md_m)
            .filter(move |&md| md > 0.0 && md < self.bit_depth_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_build_is_linear_in_md() {
        let w = Well::new(
            &[
                [0.0, 0.0, 0.0],
                [500.0, 0.0, 0.0],
                [1600.0, 60.0, 0.0],
                [4000.0, 60.0, 0.0],
            ],
            2500.0,
        )
        .unwrap();
        for md in [600.0, 1000.0, 1234.5, 1599.0] {
            let expected = 60.0 * (md - 500.0) / 1100.0;
            assert!((w.inclination_at(md).to_degrees() - expected).abs() < 1e-9);
        }
        // A vertical then straight section: TVD at 500 m is 500 m.
        assert!((w.point_at(500.0).tvd_m - 500.0).abs() < 1e-9);
    }

    #[test]
    fn quarter_circle_positions() {
        // Build 0 -> 90 deg over an arc of length R pi/2: ends at (R, 0, R) from its start.
        let r = 1000.0;
        let arc = r * std::f64::consts::FRAC_PI_2;
        let w = Well::new(&[[0.0, 0.0, 0.0], [arc, 90.0, 0.0]], arc).unwrap();
        let p = w.point_at(arc);
        assert!((p.north_m - r).abs() < 1e-9 && (p.tvd_m - r).abs() < 1e-9);
        let half = w.point_at(arc / 2.0);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((half.north_m - r * (1.0 - s)).abs() < 1e-9);
        assert!((half.tvd_m - r * s).abs() < 1e-9);
        assert!((w.dogleg_severity_at(10.0) - 1.0 / r).abs() < 1e-12);
    }

    #[test]
    fn survey_must_increase() {
        let e = Well::new(
            &[[0.0, 0.0, 0.0], [100.0, 1.0, 0.0], [90.0, 2.0, 0.0]],
            50.0,
        );
        assert!(matches!(
            e,
            Err(ModelError::SurveyNotIncreasing { ref key, .. }) if key == "well.survey[2]"
        ));
    }
}
