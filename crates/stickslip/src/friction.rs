//! Borehole friction: the Coulomb inclusion's bound F_c(x) and the viscous rate k_t.
//!
//! The Coulomb friction torque per metre is set-valued (paper eqs. 4-5, docs/model.md §3):
//!
//! * |ω| ≥ ω_c: F = sign(ω) f_rat F_c (sliding);
//! * |ω| < ω_c: F ∈ [−F_c, F_c], the value that holds the element at rest, or ±F_c.
//!
//! F_c = μ r_o F_N, with μ and f_rat by depth interval (cased and open hole) and the
//! normal force per metre F_N from a normal-force model, the one seam where friction
//! laws are added. [`FrictionProfile`] is the one place F_c(x) is defined; the grid,
//! the initial locked-in torque and the analyses all read it.
//!
//! **Gravity** ([`NormalForce::Gravity`], paper eq. 6): F_N = m' g |sin inc|, with the
//! mass per metre m' = ρ A unless the case gives it; no buoyancy, tension or dogleg.
//!
//! **Soft-string** ([`NormalForce::SoftString`], Johancsik, Friesen & Dawson 1984,
//! docs/model.md §3). A string in tension lying on the low or high side of the hole,
//! without bending stiffness, rotating with the bit off bottom (no axial motion, so
//! no axial friction). With x the measured depth (down), t the unit tangent
//! (north, east, down), e_z = (0, 0, 1) and W_b the buoyed weight per metre,
//!
//! ```text
//! W_b = g m' (1 − ρ_mud/ρ)   (= g A (ρ − ρ_mud) for m' = ρ A)
//! σ_e(x) = ∫_x^L W_b cos(inc) dξ = Σ W_b ΔTVD        effective tension, zero at the bit
//! F_N = | σ_e dt/dx + W_b (e_z − cos(inc) t) |         normal force per metre
//! ```
//!
//! Tension is the buoyed weight of the string below hanging over its vertical height,
//! so it is summed exactly from the minimum-curvature TVD of the section ends, no
//! quadrature. The force balance d(σ_e t)/dx + W_b e_z + f_wall = 0 gives the axial
//! part dσ_e/dx = −W_b cos(inc) and the normal part above. dt/dx is the curvature
//! vector of the minimum-curvature arc ([`Well::curvature_at`]), defined also where
//! the hole is vertical and the azimuth is not. Resolved on the high-side direction
//! e_inc = ∂t/∂inc and the right-hand direction e_azi = ∂t/∂azi / sin(inc) (where
//! sin(inc) ≠ 0), dt/dx = inc' e_inc + sin(inc) azi' e_azi and e_z − cos(inc) t =
//! −sin(inc) e_inc, which is docs/model.md §3's form
//!
//! ```text
//! F_N = √( (W_b sin(inc) − σ_e inc')² + (σ_e sin(inc) azi')² )
//! ```
//!
//! In a build (inc' > 0) tension pulls the string to the high side and lowers F_N;
//! in a drop it raises it. Off-bottom hook load (string weight only, no blocks) is
//! σ_e(0).
//!
//! The inclusion itself is resolved in the source step of [`crate::kernel`].

use crate::error::{ModelError, finite, in_range, non_negative, positive};
use crate::key::Path;
use crate::spec::{FrictionSpec, NormalForceSpec};
use crate::string::DrillString;
use crate::well::Well;
use serde::Serialize;

/// Acceleration of gravity [m/s²] (the value of the paper's reference code).
pub const GRAVITY_M_S2: f64 = 9.81;

/// Normal-force model between string and borehole wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalForce {
    /// Paper eq. 6: F_N = m' g sin(inc) per metre; no buoyancy, tension or dogleg.
    Gravity,
    /// Soft-string (Johancsik): buoyed weight, effective tension and curvature.
    SoftString,
}

impl std::fmt::Display for NormalForce {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            NormalForce::Gravity => "gravity (eq. 6)",
            NormalForce::SoftString => "soft-string",
        })
    }
}

/// Friction coefficients over the measured-depth interval [from, to).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionInterval {
    /// Top \[m\].
    pub from_md_m: f64,
    /// Bottom \[m\].
    pub to_md_m: f64,
    /// Static friction coefficient μ.
    pub static_coefficient: f64,
    /// Dynamic-to-static ratio f_rat ∈ [0, 1].
    pub dynamic_ratio: f64,
}

/// Validated friction parameters. The fields are private: a `Friction` is made by
/// [`Friction::new`] from a case, or changed by [`Friction::with_coefficients`], both
/// of which validate, so it never holds a value the case file would refuse.
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    normal_force: NormalForce,
    static_coefficient: f64,
    dynamic_ratio: f64,
    intervals: Vec<FrictionInterval>,
    threshold_speed_rad_s: f64,
    viscous_damping_per_s: f64,
}

impl Friction {
    /// Validate the friction part of a case; intervals must lie in `well`.
    pub fn new(spec: &FrictionSpec, well: &Well) -> Result<Self, ModelError> {
        let static_coefficient =
            non_negative("friction.static_coefficient", spec.static_coefficient)?;
        let dynamic_ratio = in_range("friction.dynamic_ratio", spec.dynamic_ratio, 0.0, 1.0)?;
        let end = well.survey_end_md_m();
        let mut intervals = Vec::with_capacity(spec.interval.len());
        for (i, iv) in spec.interval.iter().enumerate() {
            let interval = Path::of("friction.interval").index(i);
            let key = |k: &'static str| interval.clone().key(k);
            let from_md_m = finite(key("from_md_m"), iv.from_md_m)?;
            let to_md_m = finite(key("to_md_m"), iv.to_md_m)?;
            if from_md_m >= to_md_m {
                return Err(ModelError::EmptyInterval {
                    key: interval,
                    from_md_m,
                    to_md_m,
                });
            }
            if from_md_m < 0.0 || to_md_m > end * (1.0 + 1e-12) {
                return Err(ModelError::IntervalOutsideWell {
                    key: interval,
                    from_md_m,
                    to_md_m,
                    survey_end_md_m: end,
                });
            }
            intervals.push((
                i,
                FrictionInterval {
                    from_md_m,
                    to_md_m,
                    static_coefficient: non_negative(
                        key("static_coefficient"),
                        iv.static_coefficient,
                    )?,
                    dynamic_ratio: match iv.dynamic_ratio {
                        Some(r) => in_range(key("dynamic_ratio"), r, 0.0, 1.0)?,
                        None => dynamic_ratio,
                    },
                },
            ));
        }
        intervals.sort_by(|a, b| a.1.from_md_m.total_cmp(&b.1.from_md_m));
        for w in intervals.windows(2) {
            let ((ia, a), (ib, b)) = (w[0], w[1]);
            if b.from_md_m < a.to_md_m {
                return Err(ModelError::IntervalsOverlap {
                    key: Path::of("friction.interval").index(ia.max(ib)),
                    other: Path::of("friction.interval").index(ia.min(ib)),
                    overlap_from_m: b.from_md_m,
                    overlap_to_m: a.to_md_m.min(b.to_md_m),
                });
            }
        }
        Ok(Self {
            normal_force: match spec.normal_force {
                NormalForceSpec::Gravity => NormalForce::Gravity,
                NormalForceSpec::SoftString => NormalForce::SoftString,
            },
            static_coefficient,
            dynamic_ratio,
            intervals: intervals.into_iter().map(|(_, iv)| iv).collect(),
            threshold_speed_rad_s: positive(
                "friction.threshold_speed_rad_s",
                spec.threshold_speed_rad_s,
            )?,
            viscous_damping_per_s: non_negative(
                "friction.viscous_damping_per_s",
                spec.viscous_damping_per_s,
            )?,
        })
    }

    /// Normal-force model.
    pub fn normal_force(&self) -> NormalForce {
        self.normal_force
    }
    /// Static friction coefficient μ outside every interval.
    pub fn static_coefficient(&self) -> f64 {
        self.static_coefficient
    }
    /// Dynamic-to-static ratio f_rat ∈ [0, 1] outside every interval.
    pub fn dynamic_ratio(&self) -> f64 {
        self.dynamic_ratio
    }
    /// Coefficients by depth interval, sorted by depth, not overlapping.
    pub fn intervals(&self) -> &[FrictionInterval] {
        &self.intervals
    }
    /// Threshold speed ω_c [rad/s].
    pub fn threshold_speed_rad_s(&self) -> f64 {
        self.threshold_speed_rad_s
    }
    /// Viscous damping rate k_t [1/s].
    pub fn viscous_damping_per_s(&self) -> f64 {
        self.viscous_damping_per_s
    }

    /// These parameters with the viscous damping rate `per_s` (already validated as
    /// 0 or more: the JSV19 compatibility mode doubles the case's rate).
    pub(crate) fn with_viscous_damping_per_s(&self, per_s: f64) -> Self {
        Self {
            viscous_damping_per_s: per_s,
            ..self.clone()
        }
    }

    /// These parameters with another normal-force model (for comparing the models on
    /// one string; a case checks that the soft-string model has its mud density).
    pub fn with_normal_force(&self, normal_force: NormalForce) -> Self {
        Self {
            normal_force,
            ..self.clone()
        }
    }

    /// These parameters with the top-level static coefficient μ, dynamic ratio f_rat
    /// and threshold speed ω_c replaced, validated as [`Friction::new`] does (errors
    /// name `friction.static_coefficient`, `friction.dynamic_ratio`,
    /// `friction.threshold_speed_rad_s`).
    pub fn with_coefficients(
        &self,
        static_coefficient: f64,
        dynamic_ratio: f64,
        threshold_speed_rad_s: f64,
    ) -> Result<Self, ModelError> {
        Ok(Self {
            static_coefficient: non_negative("friction.static_coefficient", static_coefficient)?,
            dynamic_ratio: in_range("friction.dynamic_ratio", dynamic_ratio, 0.0, 1.0)?,
            threshold_speed_rad_s: positive(
                "friction.threshold_speed_rad_s",
                threshold_speed_rad_s,
            )?,
            ..self.clone()
        })
    }

    /// Static coefficient μ and dynamic ratio f_rat at measured depth `md_m`: those
    /// of the interval holding it (the lower one at a shared edge), else the top-level
    /// ones.
    pub fn coefficients_at(&self, md_m: f64) -> (f64, f64) {
        self.intervals
            .iter()
            .find(|iv| iv.from_md_m <= md_m && md_m < iv.to_md_m)
            .map_or((self.static_coefficient, self.dynamic_ratio), |iv| {
                (iv.static_coefficient, iv.dynamic_ratio)
            })
    }
}

/// The static loads sampled along the string, one column per quantity (for tables,
/// CSV files, JSON and plots).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct LoadProfile {
    /// Measured depth \[m\].
    pub md_m: Vec<f64>,
    /// North \[m\].
    pub north_m: Vec<f64>,
    /// East \[m\].
    pub east_m: Vec<f64>,
    /// True vertical depth \[m\].
    pub tvd_m: Vec<f64>,
    /// Inclination \[deg\].
    pub inclination_deg: Vec<f64>,
    /// Azimuth \[deg\].
    pub azimuth_deg: Vec<f64>,
    /// Dogleg severity \[deg/30 m\] (of the survey interval below a station).
    pub dogleg_severity_deg_per_30m: Vec<f64>,
    /// Effective tension σ_e \[N\] (positive in tension).
    pub tension_n: Vec<f64>,
    /// Normal force per metre F_N of the case's normal-force model \[N/m\].
    pub normal_force_n_per_m: Vec<f64>,
    /// Static friction torque per metre F_c \[N m/m\].
    pub static_torque_nm_per_m: Vec<f64>,
    /// Dynamic friction torque per metre f_rat F_c \[N m/m\].
    pub dynamic_torque_nm_per_m: Vec<f64>,
}

impl LoadProfile {
    /// Number of depths.
    pub fn len(&self) -> usize {
        self.md_m.len()
    }
    /// True when there are no depths.
    pub fn is_empty(&self) -> bool {
        self.md_m.is_empty()
    }
}

/// Figures of the static loads of a string in its well, bit off bottom, for tables
/// and summaries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoadFigures {
    /// Normal-force model.
    pub normal_force: NormalForce,
    /// Density of the fluid in the hole [kg/m³].
    pub mud_density_kg_m3: f64,
    /// Weight of the string in air Σ g m' L \[N\].
    pub weight_in_air_n: f64,
    /// Off-bottom hook load σ_e(0) \[N\]: buoyed string weight carried at the surface
    /// (without the travelling block).
    pub hook_load_n: f64,
    /// Largest normal force per metre along the string [N/m].
    pub max_normal_force_n_per_m: f64,
    /// Where it is [m MD].
    pub max_normal_force_md_m: f64,
    /// Largest dogleg severity along the string [deg/30 m].
    pub max_dogleg_severity_deg_per_30m: f64,
    /// Top of the survey interval where it is [m MD].
    pub max_dogleg_severity_md_m: f64,
    /// Off-bottom rotating friction torque ∫₀ᴸ f_rat F_c dx [N m]: the surface torque
    /// of steady rotation less the viscous torque.
    pub rotating_friction_torque_nm: f64,
}

/// The static loads of one string in one well: tension, normal force and the Coulomb
/// bound F_c(x) [N m/m], evaluated at any measured depth (the exact profile, not a
/// grid sample).
#[derive(Debug, Clone)]
pub struct FrictionProfile<'a> {
    string: &'a DrillString,
    well: &'a Well,
    friction: &'a Friction,
    /// Effective tension at the bottom of each section \[N\].
    tension_below_n: Vec<f64>,
    /// TVD of the bottom of each section \[m\].
    bottom_tvd_m: Vec<f64>,
    /// [`FrictionProfile::breakpoints_m`], computed once.
    breakpoints_m: Vec<f64>,
    /// Mass hanging below the bit end of the string \[kg\] (a lumped BHA; 0 without).
    lumped_mass_kg: f64,
}

impl<'a> FrictionProfile<'a> {
    /// The profile of `string` in `well` with `friction`.
    pub fn new(string: &'a DrillString, well: &'a Well, friction: &'a Friction) -> Self {
        let mud = well.mud_density_kg_m3();
        let sections = string.sections();
        let bottom_tvd_m: Vec<f64> = sections
            .iter()
            .map(|s| well.point_at(s.bottom_md_m()).tvd_m)
            .collect();
        let mut tension_below_n = vec![0.0; sections.len()];
        for k in (0..sections.len().saturating_sub(1)).rev() {
            let below = &sections[k + 1];
            tension_below_n[k] = tension_below_n[k + 1]
                + below.buoyed_weight_per_m(mud) * (bottom_tvd_m[k + 1] - bottom_tvd_m[k]);
        }
        let mut profile = Self {
            string,
            well,
            friction,
            tension_below_n,
            bottom_tvd_m,
            breakpoints_m: Vec::new(),
            lumped_mass_kg: 0.0,
        };
        profile.breakpoints_m = profile.find_breakpoints_m();
        profile
    }

    /// This profile with a mass `mass_kg` (≥ 0) hanging from the bit end: a lumped
    /// BHA, steel of the lowest section's density, buoyed in the well's mud. The
    /// string's bottom then carries its buoyed weight's component along the string,
    /// M g (1 − ρ_mud/ρ) cos(inc) at the bit, and every tension above that more.
    pub fn with_lumped_mass(mut self, mass_kg: f64) -> Self {
        let weight =
            self.lumped_weight_along_n(mass_kg) - self.lumped_weight_along_n(self.lumped_mass_kg);
        for t in &mut self.tension_below_n {
            *t += weight;
        }
        self.lumped_mass_kg = mass_kg;
        self
    }

    /// The buoyed weight of a mass `mass_kg` at the bit along the string \[N\].
    fn lumped_weight_along_n(&self, mass_kg: f64) -> f64 {
        let sections = self.string.sections();
        let steel = sections[sections.len() - 1].density_kg_m3;
        let bit = self.string.length_m();
        mass_kg
            * GRAVITY_M_S2
            * (1.0 - self.well.mud_density_kg_m3() / steel)
            * self.well.inclination_at(bit).cos()
    }

    /// Effective tension σ_e(x) = ∫_x^L W_b cos(inc) dξ \[N\] of the string hanging with
    /// the bit off bottom (0 at the bit, or the lumped mass's weight along it
    /// ([`Self::with_lumped_mass`]); buoyed with the well's mud density).
    pub fn tension_n(&self, md_m: f64) -> f64 {
        let md = md_m.clamp(0.0, self.string.length_m());
        let k = self.string.section_index_at(md);
        let w_b = self.string.sections()[k].buoyed_weight_per_m(self.well.mud_density_kg_m3());
        self.tension_below_n[k] + w_b * (self.bottom_tvd_m[k] - self.well.point_at(md).tvd_m)
    }

    /// Off-bottom hook load σ_e(0) \[N\]: the buoyed weight of the string carried at
    /// the surface (without the travelling block).
    pub fn hook_load_n(&self) -> f64 {
        self.tension_n(0.0)
    }

    /// Normal force per metre F_N(x) [N/m].
    pub fn normal_force_per_m(&self, md_m: f64) -> f64 {
        let s = self.string.section_at(md_m);
        match self.friction.normal_force {
            NormalForce::Gravity => {
                s.mass_per_m() * GRAVITY_M_S2 * self.well.inclination_at(md_m).sin().abs()
            }
            NormalForce::SoftString => {
                let w_b = s.buoyed_weight_per_m(self.well.mud_density_kg_m3());
                let sigma = self.tension_n(md_m);
                let t = self.well.tangent_at(md_m);
                let k = self.well.curvature_at(md_m);
                // σ_e dt/dx + W_b (e_z − t_z t)
                let f = [
                    sigma * k[0] - w_b * t[2] * t[0],
                    sigma * k[1] - w_b * t[2] * t[1],
                    sigma * k[2] + w_b * (1.0 - t[2] * t[2]),
                ];
                (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
            }
        }
    }

    /// Static friction torque per metre F_c(x) = μ(x) r_o F_N [N m/m].
    pub fn static_torque_per_m(&self, md_m: f64) -> f64 {
        let s = self.string.section_at(md_m);
        let (mu, _) = self.friction.coefficients_at(md_m);
        mu * s.outer_radius_m * self.normal_force_per_m(md_m)
    }

    /// Dynamic friction torque per metre f_rat(x) F_c(x) [N m/m].
    pub fn dynamic_torque_per_m(&self, md_m: f64) -> f64 {
        self.friction.coefficients_at(md_m).1 * self.static_torque_per_m(md_m)
    }

    /// All static loads at the depths `md_m`.
    pub fn sample(&self, md_m: &[f64]) -> LoadProfile {
        let mut p = LoadProfile::default();
        for &md in md_m {
            let point = self.well.point_at(md);
            let (mu, f_rat) = self.friction.coefficients_at(md);
            // F_N once, F_c from it as static_torque_per_m computes it.
            let f_n = self.normal_force_per_m(md);
            let f_c = mu * self.string.section_at(md).outer_radius_m * f_n;
            p.md_m.push(md);
            p.north_m.push(point.north_m);
            p.east_m.push(point.east_m);
            p.tvd_m.push(point.tvd_m);
            p.inclination_deg.push(point.inclination_rad.to_degrees());
            p.azimuth_deg.push(point.azimuth_rad.to_degrees());
            p.dogleg_severity_deg_per_30m
                .push(self.well.dogleg_severity_deg_per_30m_at(md));
            p.tension_n.push(self.tension_n(md));
            p.normal_force_n_per_m.push(f_n);
            p.static_torque_nm_per_m.push(f_c);
            p.dynamic_torque_nm_per_m.push(f_rat * f_c);
        }
        p
    }

    /// The figures of these loads. The largest normal force is searched at 1 m
    /// spacing (or finer) between breakpoints, on each side of every breakpoint.
    pub fn figures(&self) -> LoadFigures {
        let length = self.string.length_m();
        let mut max_fn = (0.0, 0.0);
        for w in self.breakpoints_m.windows(2) {
            let pieces = (w[1] - w[0]).ceil().max(1.0) as usize;
            let inside = 1e-9 * length.max(1.0);
            for j in 0..=pieces {
                let x = w[0] + (w[1] - w[0]) * j as f64 / pieces as f64;
                let f = self.normal_force_per_m(x.clamp(w[0] + inside, w[1] - inside));
                if f > max_fn.0 {
                    max_fn = (f, x);
                }
            }
        }
        let mut max_dls = (0.0, 0.0);
        for s in self.well.stations().iter().filter(|s| s.md_m < length) {
            let dls = self.well.dogleg_severity_deg_per_30m_at(s.md_m);
            if dls > max_dls.0 {
                max_dls = (dls, s.md_m);
            }
        }
        LoadFigures {
            normal_force: self.friction.normal_force,
            mud_density_kg_m3: self.well.mud_density_kg_m3(),
            weight_in_air_n: self
                .string
                .sections()
                .iter()
                .map(|s| GRAVITY_M_S2 * s.mass_per_m() * s.length_m)
                .sum::<f64>()
                + GRAVITY_M_S2 * self.lumped_mass_kg,
            hook_load_n: self.hook_load_n(),
            max_normal_force_n_per_m: max_fn.0,
            max_normal_force_md_m: max_fn.1,
            max_dogleg_severity_deg_per_30m: max_dls.0,
            max_dogleg_severity_md_m: max_dls.1,
            rotating_friction_torque_nm: self.dynamic_integral(0.0, length),
        }
    }

    /// Measured depths where F_c may have a kink or a jump: section boundaries,
    /// survey stations and friction-interval edges inside the string, sorted, with 0
    /// and L at the ends.
    pub fn breakpoints_m(&self) -> Vec<f64> {
        self.breakpoints_m.clone()
    }

    fn find_breakpoints_m(&self) -> Vec<f64> {
        let length = self.string.length_m();
        let mut b: Vec<f64> = std::iter::once(0.0)
            .chain(self.string.sections().iter().map(|s| s.bottom_md_m()))
            .chain(self.well.breakpoints_m())
            .chain(
                self.friction
                    .intervals
                    .iter()
                    .flat_map(|iv| [iv.from_md_m, iv.to_md_m]),
            )
            .filter(|&x| x <= length)
            .collect();
        b.push(length);
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        b
    }

    /// ∫_a^b F_c dx by 4-point Gauss-Legendre on panels of at most 10 m between
    /// breakpoints (F_c is smooth on each): exact to rounding for these profiles.
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        integrate_piecewise(&self.breakpoints_m, a, b, |x| self.static_torque_per_m(x))
    }

    /// ∫_a^b f_rat F_c dx, the sliding friction torque of [a, b], as [`Self::integral`].
    pub fn dynamic_integral(&self, a: f64, b: f64) -> f64 {
        integrate_piecewise(&self.breakpoints_m, a, b, |x| self.dynamic_torque_per_m(x))
    }
}

/// ∫_a^b f over panels of ≤ 10 m that never straddle a breakpoint, 4-point Gauss.
pub fn integrate_piecewise(breaks: &[f64], a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const NODES: [f64; 4] = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    const WEIGHTS: [f64; 4] = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    if b <= a {
        return 0.0;
    }
    let mut edges: Vec<f64> = std::iter::once(a)
        .chain(breaks.iter().copied().filter(|&x| x > a && x < b))
        .chain(std::iter::once(b))
        .collect();
    edges.dedup();
    let mut total = 0.0;
    for w in edges.windows(2) {
        let panels = ((w[1] - w[0]) / 10.0).ceil().max(1.0) as usize;
        let h = (w[1] - w[0]) / panels as f64;
        for p in 0..panels {
            let mid = w[0] + (p as f64 + 0.5) * h;
            total += NODES
                .iter()
                .zip(WEIGHTS)
                .map(|(n, wt)| wt * f(mid + 0.5 * h * n))
                .sum::<f64>()
                * 0.5
                * h;
        }
    }
    total
}
