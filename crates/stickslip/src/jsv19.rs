//! The compatibility mode of the public axial-torsional code of Aarsnes & van de
//! Wouw (J. Sound Vib. 2019, `ulfjakob/AxialTorsionalDrillString`, folder `Coupled/`),
//! `hoist.compatibility = "jsv19"` (docs/model.md §11): what that code computes where
//! it differs from the physically consistent default of [`crate::coupled`] and
//! [`crate::bit_rock`].
//!
//! * **Damping.** Its velocity equations damp at twice its rates k_a, k_t
//!   (∂v/∂t = … − 2 k_a v), which [`crate::Case::new`] maps onto the model's rates.
//! * **The bit** ([`Jsv19Bit`]) switches on the speeds of the lowest cell rather than
//!   solving the inclusion at the bit: full wear-flat contact while v > 1 mm/s,
//!   otherwise the contact that holds the bit, clipped to [0, W̄_f]; the bit sticks
//!   torsionally while ω < 0.1 rad/s and the torque that would hold it is below the
//!   cutting and contact torque, and a torsionally stuck bit is held axially too,
//!   whatever the force that takes.
//! * **The depth of cut** is a transport equation on θ ∈ (0, 1] for the bit's
//!   advance over the last 1/N revolution,
//!   ∂λ/∂t + (N max(ω_b, 0) / 2π) ∂λ/∂θ = v_b, λ(0, t) = 0, d = N max(λ(1, t), 0),
//!   on P_l = ⌊1 / (Δt ω_max)⌋ upwind cells with ω_max = 5 ω₀, so it remembers passes
//!   made off bottom as cuts. It is unstable above ω_b = 2π / (N Δt P_l) ≈ 7.9 ω₀, as in
//!   the code.
//! * **The state at t = 0** ([`initial_state`]): both speeds at their top values, the
//!   strains linear in the cell index from what the contact forces and half the
//!   damping would give at the top to the contact forces alone at the bit.

use crate::bit_rock::{BitRock, BitState};
use crate::coupled::Axial;
use crate::error::ModelError;
use crate::key::Path;
use crate::model::Model;
use crate::top_drive::{Drive, Setpoint};
use std::f64::consts::TAU;

/// Below this axial speed of the lowest cell [m/s] the wear flats may carry less
/// than the full contact force (the code's 1 mm/s).
pub const AXIAL_THRESHOLD_M_S: f64 = 1e-3;
/// Below this angular speed of the lowest cell [rad/s] the bit may stick (the code's
/// 0.1 rad/s).
pub const TORSIONAL_THRESHOLD_RAD_S: f64 = 0.1;
/// A stick torque deficit above this [N m] also holds the bit axially (the code's
/// 1e-3).
const STICK_TORQUE_NM: f64 = 1e-3;
/// ω_max / ω₀, which sizes the depth-of-cut grid (the code's 5).
const OMEGA_MAX_FACTOR: f64 = 5.0;
/// The code's top strain factor on the full contact force at t = 0.
const INITIAL_TOP_CONTACT_FACTOR: f64 = 1.8;

/// What a run in the compatibility mode takes from the model: the code's top speeds
/// and its bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jsv19Run {
    /// ω₀, the prescribed top angular speed [rad/s], > 0.
    pub omega0_rad_s: f64,
    /// V₀, the prescribed block speed (the nominal rate of penetration) [m/s].
    pub rop_m_s: f64,
    /// The bit-rock law.
    pub law: BitRock,
}

/// Check that `model` with `axial` is a run the public code can make (one uniform
/// pipe in a vertical well, so no wall friction; a constant top speed ω₀ > 0, as
/// prescribed by [`Model::with_prescribed_speed`], with no setpoint filter; a constant
/// block speed; a bit on bottom under `[bit_rock]`; no locked-in torque). Errors name
/// the case key that breaks it.
pub fn requirements(model: &Model, axial: &Axial) -> Result<Jsv19Run, ModelError> {
    let needs = |key: Path, what| Err(ModelError::Jsv19Needs { key, what });
    let Some(law) = axial.bit_rock() else {
        return needs(
            Path::of("bit_rock"),
            "a bit drilling on bottom: add [bit_rock]",
        );
    };
    if axial.bha().is_some() {
        return needs(Path::of("bha"), "a massless bit: remove [bha]");
    }
    if model.string().sections().len() != 1 {
        return needs(
            Path::of("string"),
            "one uniform pipe: give one [[string]] section",
        );
    }
    if let Some(i) = model
        .well()
        .stations()
        .iter()
        .position(|s| s.inclination_rad != 0.0)
    {
        return needs(
            Path::of("well.survey").index(i),
            "a vertical well, without wall friction: inclination 0 at every station",
        );
    }
    let omega0_rad_s = match model.top_drive().drive() {
        Drive::PrescribedSpeed(Setpoint::Constant(w)) if *w > 0.0 => *w,
        Drive::PrescribedSpeed(Setpoint::Constant(_)) => {
            return needs(
                Path::of("top_drive.setpoint_rpm"),
                "a top speed above 0 rpm",
            );
        }
        Drive::TrackedSpeed(_) => {
            return needs(
                Path::of("top_drive.tracked_speed"),
                "a constant prescribed top speed, not a tracked recorded motion",
            );
        }
        _ => {
            return needs(
                Path::of("top_drive.setpoint_schedule"),
                "a constant top speed: give top_drive.setpoint_rpm",
            );
        }
    };
    if model.top_drive().setpoint_filter_s().is_some() {
        return needs(
            Path::of("top_drive.setpoint_filter_s"),
            "the top speed prescribed as given: remove the setpoint filter",
        );
    }
    let rop_m_s = match axial.block_speed() {
        Some(Setpoint::Constant(v)) => *v,
        Some(Setpoint::Schedule(_)) => {
            return needs(
                Path::of("hoist.block_speed_schedule"),
                "a constant block speed: give hoist.block_speed_m_per_h",
            );
        }
        None => {
            return needs(
                Path::of("hoist.hook_load_n"),
                "the block speed prescribed: give hoist.block_speed_m_per_h",
            );
        }
    };
    if model.locked_torque_fraction() != 0.0 {
        return needs(
            Path::of("initial.locked_torque_fraction"),
            "its own state at t = 0: remove initial.locked_torque_fraction",
        );
    }
    Ok(Jsv19Run {
        omega0_rad_s,
        rop_m_s,
        law: *law,
    })
}

/// The JSV19 code's bit: its switching law on the lowest cell's speeds and the
/// depth of cut λ on its own grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Jsv19Bit {
    /// λ_j per cell of θ, j = 1..P_l [m]: the bit's advance over the last j/(P_l)
    /// of a blade spacing.
    lambda: Vec<f64>,
    blades: f64,
}

impl Jsv19Bit {
    /// The depth-of-cut grid for the time step `dt_s` and the top speeds ω₀ =
    /// `omega0_rad_s` > 0 and V₀ = `rop_m_s` of blades `blades`, at the code's start:
    /// λ linear from 0 to the nominal per-blade depth 2π V₀ / (N ω₀).
    pub fn new(blades: u32, dt_s: f64, omega0_rad_s: f64, rop_m_s: f64) -> Self {
        let cells = ((1.0 / (dt_s * OMEGA_MAX_FACTOR * omega0_rad_s)).floor() as usize).max(2);
        let n = f64::from(blades);
        let nominal = TAU * rop_m_s / (omega0_rad_s * n);
        let lambda = (0..cells)
            .map(|j| j as f64 / (cells - 1) as f64 * nominal)
            .collect();
        Self { lambda, blades: n }
    }

    /// Number of cells P_l of the depth-of-cut grid.
    pub fn cells(&self) -> usize {
        self.lambda.len()
    }

    /// The bit speed above which the transport at the time step `dt_s` is unstable
    /// (its Courant number above 1): 2π / (N Δt P_l) [rad/s].
    pub fn stable_below_rad_s(&self, dt_s: f64) -> f64 {
        TAU / (self.blades * dt_s * self.lambda.len() as f64)
    }

    /// The depth of cut per revolution d = N max(λ(1), 0) \[m\].
    pub fn depth_of_cut_m(&self) -> f64 {
        self.blades * self.lambda[self.lambda.len() - 1].max(0.0)
    }

    /// The bit under `law` for the invariants (α, β) of the lowest cell, axial
    /// (`axial`) and torsional (`torsion`), and that section's impedances: the code's
    /// switching law (module docs).
    #[inline]
    pub fn boundary(
        &self,
        law: &BitRock,
        axial: (f64, f64),
        torsion: (f64, f64),
        axial_impedance: f64,
        torsion_impedance: f64,
    ) -> BitState {
        let v = 0.5 * (axial.0 + axial.1);
        let omega = 0.5 * (torsion.0 + torsion.1);
        let d = self.depth_of_cut_m();
        let wc = law.cutting_weight_per_m() * d;
        let tc = law.cutting_torque_per_m() * d;
        let full = law.full_contact_force_n();
        let hold_w = axial_impedance * axial.0;
        let hold_t = torsion_impedance * torsion.0;
        let contact = if v > AXIAL_THRESHOLD_M_S {
            1.0
        } else {
            ((hold_w - wc) / full).clamp(0.0, 1.0)
        };
        let wf = full * contact;
        let tf = law.contact_arm_m() * wf;
        let stick = if omega < TORSIONAL_THRESHOLD_RAD_S {
            (hold_t - tc - tf).min(0.0)
        } else {
            0.0
        };
        let hold = if stick.abs() > STICK_TORQUE_NM {
            hold_w - wc - wf
        } else {
            0.0
        };
        let t = tc + tf + stick;
        let w = wc + wf + hold;
        let (vb, wb) = (
            axial.0 - w / axial_impedance,
            torsion.0 - t / torsion_impedance,
        );
        BitState {
            beta_axial: 2.0 * vb - axial.0,
            beta_torsion: 2.0 * wb - torsion.0,
            weight_on_bit_n: w,
            torque_on_bit_nm: t,
            axial_speed_m_s: vb,
            speed_rad_s: wb,
            contact_force_n: wf,
        }
    }

    /// Advance λ one step `dt_s` with the lowest cell's speeds of the step's start,
    /// `axial_m_s` and `omega_rad_s` (upwind, λ(0) = 0).
    #[inline]
    pub fn advance(&mut self, dt_s: f64, axial_m_s: f64, omega_rad_s: f64) {
        let nu = dt_s * self.lambda.len() as f64 * omega_rad_s.max(0.0) * self.blades / TAU;
        let rise = dt_s * axial_m_s;
        // From the last cell up, so that each cell sees its upstream neighbour's old
        // value.
        for j in (0..self.lambda.len()).rev() {
            let upstream = if j == 0 { 0.0 } else { self.lambda[j - 1] };
            self.lambda[j] += rise - nu * (self.lambda[j] - upstream);
        }
    }
}

/// The code's state at t = 0 per cell, top to bit (`cells` of them on a uniform
/// pipe of length `length_m`): ((v, F'), (ω, τ)) with the speeds V₀ = `rop_m_s` and
/// ω₀ = `omega0_rad_s` everywhere, and the compression −F' and the torque linear in
/// the cell index, from 1.8 W̄_f + L k_a ρ A V₀ at the top to W̄_f at the bit, and
/// from A_f W̄_f + L k_t ρ J ω₀ to A_f W̄_f (the code's k are half the model's damping
/// rates `axial_damping_per_s`, `torsional_damping_per_s`; `mass_per_m` = ρ A,
/// `inertia_per_m` = ρ J).
#[allow(clippy::too_many_arguments)]
pub fn initial_state(
    law: &BitRock,
    cells: usize,
    length_m: f64,
    rop_m_s: f64,
    omega0_rad_s: f64,
    (mass_per_m, axial_damping_per_s): (f64, f64),
    (inertia_per_m, torsional_damping_per_s): (f64, f64),
) -> Vec<((f64, f64), (f64, f64))> {
    let full = law.full_contact_force_n();
    let contact_torque = law.contact_arm_m() * full;
    let w_top = INITIAL_TOP_CONTACT_FACTOR * full
        + length_m * 0.5 * axial_damping_per_s * mass_per_m * rop_m_s;
    let t_top =
        contact_torque + length_m * 0.5 * torsional_damping_per_s * inertia_per_m * omega0_rad_s;
    let span = (cells.max(2) - 1) as f64;
    (0..cells)
        .map(|j| {
            let s = j as f64 / span;
            let compression = w_top + (full - w_top) * s;
            let torque = t_top + (contact_torque - t_top) * s;
            ((rop_m_s, -compression), (omega0_rad_s, torque))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_and_start_are_the_codes() {
        // The code's default: Δt = 0.375 ms, ω₀ = π: P_l = ⌊1/(0.375e-3 · 5π)⌋ = 169,
        // λ from 0 to 2π V₀/(N ω₀) = 4.1667 mm.
        let bit = Jsv19Bit::new(4, 0.003 / 8.0, std::f64::consts::PI, 30.0 / 3600.0);
        assert_eq!(bit.cells(), 169);
        assert!((bit.depth_of_cut_m() - 4.0 * 30.0 / 3600.0 * 2.0 / 4.0).abs() < 1e-15);
    }

    #[test]
    fn steady_transport_keeps_the_nominal_depth() {
        // At ω₀ and V₀ the linear λ is the transport's steady state away from the
        // inflow: upwind differences of a linear profile are exact.
        let (dt, w, v) = (0.003 / 8.0, std::f64::consts::PI, 30.0 / 3600.0);
        let mut bit = Jsv19Bit::new(4, dt, w, v);
        let d0 = bit.depth_of_cut_m();
        for _ in 0..10_000 {
            bit.advance(dt, v, w);
        }
        // The grid's spacing is 1/P_l, the start's 1/(P_l − 1): the steady slope is
        // V₀ 2π/(N ω₀) per unit θ on either.
        let rel = (bit.depth_of_cut_m() - d0).abs() / d0;
        assert!(rel < 1e-12, "relative change {rel:e}");
        // Stopped (ω = 0), λ collects the advance everywhere.
        bit.advance(dt, v, 0.0);
        assert!((bit.depth_of_cut_m() - d0 - 4.0 * v * dt).abs() < 1e-15);
    }

    #[test]
    fn the_switching_law_takes_each_branch() {
        let law = BitRock::jsv19_default().with_arm(crate::bit_rock::ContactArm::Jsv19);
        let bit = Jsv19Bit::new(4, 0.003 / 8.0, std::f64::consts::PI, 30.0 / 3600.0);
        let (za, zt) = (
            3.5068e-3 * (200e9f64 * 8000.0).sqrt(),
            1.2183e-5 * (77e9f64 * 8000.0).sqrt(),
        );
        let d = bit.depth_of_cut_m();
        let (wc, tc) = (
            law.cutting_weight_per_m() * d,
            law.cutting_torque_per_m() * d,
        );
        let full = law.full_contact_force_n();
        let arm = law.contact_arm_m();
        // Drilling: v and ω above the thresholds: full contact, the bit's forces.
        let s = bit.boundary(&law, (0.05, -0.03), (3.0, 3.0), za, zt);
        assert!((s.weight_on_bit_n - wc - full).abs() < 1e-9);
        assert!((s.torque_on_bit_nm - tc - arm * full).abs() < 1e-9);
        assert!((s.axial_speed_m_s - (0.05 - s.weight_on_bit_n / za)).abs() < 1e-15);
        // Slow axially, held: the contact takes what holds the bit (v_b = 0).
        let hold = wc + 0.4 * full;
        let s = bit.boundary(&law, (hold / za, -hold / za), (3.0, 3.0), za, zt);
        assert!((s.contact_force_n - 0.4 * full).abs() < 1e-6);
        assert!(s.axial_speed_m_s.abs() < 1e-15);
        // Stuck: ω < 0.1 and the holding torque below the bound: T_b = ζ_t α_t, and the
        // bit held axially with W_b = ζ_a α_a, here even in tension.
        let (ta, wa) = (0.5 * tc / zt, -1.0e4 / za);
        let s = bit.boundary(&law, (wa, -wa), (ta, -ta), za, zt);
        assert!((s.torque_on_bit_nm - 0.5 * tc).abs() < 1e-9);
        assert!(s.speed_rad_s.abs() < 1e-12);
        assert!(
            (s.weight_on_bit_n + 1.0e4).abs() < 1e-6,
            "{}",
            s.weight_on_bit_n
        );
        assert!(s.axial_speed_m_s.abs() < 1e-12);
        // The same low torque at ω = 0.5 rad/s, above the threshold: not stuck, the
        // bit turns against the cutting and contact torque.
        let s = bit.boundary(&law, (0.05, -0.03), (0.5, 0.5), za, zt);
        assert!((s.torque_on_bit_nm - tc - arm * full).abs() < 1e-9);
        assert!(s.speed_rad_s < 0.5);
    }
}
