//! Borehole friction: the Coulomb inclusion's bound F_c(x) and the viscous rate k_t.
//!
//! The Coulomb friction torque per metre is set-valued (paper eqs. 4-5, MODEL.md §3):
//!
//! * |ω| ≥ ω_c: F = sign(ω) f_rat F_c (sliding);
//! * |ω| < ω_c: F ∈ [−F_c, F_c], the value that holds the element at rest, or ±F_c.
//!
//! The bound comes from a normal-force model, the one seam where friction laws are
//! added: [`NormalForce::Gravity`] is the paper's eq. 6,
//! F_c(x) = μ sin(inc(x)) ρ g A(x) r_o(x).
//! The inclusion itself is resolved in the source step of [`crate::kernel`].

use crate::error::{ModelError, in_range, non_negative, positive};
use crate::spec::{FrictionSpec, NormalForceSpec};
use crate::string::DrillString;
use crate::well::Well;

/// Acceleration of gravity [m/s²] (the value of the paper's reference code).
pub const GRAVITY_M_S2: f64 = 9.81;

/// Normal-force model between string and borehole wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalForce {
    /// Paper eq. 6: F_N = ρ g A sin(inc) per metre; no buoyancy, tension or dogleg.
    Gravity,
}

/// Validated friction parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    /// Normal-force model.
    pub normal_force: NormalForce,
    /// Static friction coefficient μ.
    pub static_coefficient: f64,
    /// Dynamic-to-static ratio f_rat ∈ [0, 1].
    pub dynamic_ratio: f64,
    /// Threshold speed ω_c [rad/s].
    pub threshold_speed_rad_s: f64,
    /// Viscous damping rate k_t [1/s].
    pub viscous_damping_per_s: f64,
}

impl Friction {
    /// Validate the friction part of a case.
    pub fn new(spec: &FrictionSpec) -> Result<Self, ModelError> {
        Ok(Self {
            normal_force: match spec.normal_force {
                NormalForceSpec::Gravity => NormalForce::Gravity,
            },
            static_coefficient: non_negative(
                "friction.static_coefficient",
                spec.static_coefficient,
            )?,
            dynamic_ratio: in_range("friction.dynamic_ratio", spec.dynamic_ratio, 0.0, 1.0)?,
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
}

/// The static Coulomb bound F_c(x) [N m/m] of one string in one well, evaluated at any
/// measured depth: the exact profile, not a grid sample.
#[derive(Debug, Clone)]
pub struct FrictionProfile<'a> {
    string: &'a DrillString,
    well: &'a Well,
    friction: &'a Friction,
}

impl<'a> FrictionProfile<'a> {
    /// The profile of `string` in `well` with `friction`.
    pub fn new(string: &'a DrillString, well: &'a Well, friction: &'a Friction) -> Self {
        Self {
            string,
            well,
            friction,
        }
    }

    /// Normal force per metre F_N(x) [N/m].
    pub fn normal_force_per_m(&self, md_m: f64) -> f64 {
        let s = self.string.section_at(md_m);
        match self.friction.normal_force {
            NormalForce::Gravity => {
                s.mass_per_m() * GRAVITY_M_S2 * self.well.inclination_at(md_m).sin().abs()
            }
        }
    }

    /// Static friction torque per metre F_c(x) = μ r_o F_N [N m/m].
    pub fn static_torque_per_m(&self, md_m: f64) -> f64 {
        let s = self.string.section_at(md_m);
        self.friction.static_coefficient * s.outer_radius_m * self.normal_force_per_m(md_m)
    }

    /// Measured depths where F_c may have a kink or a jump: section boundaries and
    /// survey stations inside the string, sorted, with 0 and L at the ends.
    pub fn breakpoints_m(&self) -> Vec<f64> {
        let length = self.string.length_m();
        let mut b: Vec<f64> = std::iter::once(0.0)
            .chain(self.string.sections().iter().map(|s| s.bottom_md_m()))
            .chain(self.well.breakpoints_m())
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
        integrate_piecewise(&self.breakpoints_m(), a, b, |x| self.static_torque_per_m(x))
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
