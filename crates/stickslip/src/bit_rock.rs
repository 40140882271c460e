//! Detournay's bit-rock interaction for a PDC bit on bottom (docs/model.md §10): the
//! cutting and wear-flat contact forces, the depth of cut taken from the bit's own
//! trajectory, and the set-valued law at a massless bit.
//!
//! **The law.** With d the depth of cut per revolution (all N blades), the cutting
//! part is proportional to it and the contact part is the wear flats pressed on the
//! rock (Detournay & Defourny 1992; Richard, Germay & Detournay, J. Sound Vib. 2007):
//!
//! ```text
//! W_c = a ζ ε d,    T_c = ½ a² ε d                      (cutting)
//! W_f ∈ [0, W̄_f],   W̄_f = a l σ,   T_f = A_f W_f         (contact on the wear flats)
//! ```
//!
//! with a the bit radius, ε the intrinsic specific energy, ζ the ratio of the cutting
//! forces, σ the contact stress, l the wear-flat length. The contact force is
//! set-valued: W̄_f while the bit advances, anything in [0, W̄_f] while it holds its
//! depth, and 0 while it rises. The contact torque arm is A_f = ½ μ γ a (the E–S
//! diagram's E_f = μ γ S_f, friction coefficient μ and bit geometry γ); the public
//! code of Aarsnes & van de Wouw (J. Sound Vib. 2019) uses μ γ a, twice that, which
//! [`ContactArm::Jsv19`] reproduces.
//!
//! **The depth of cut** is the bit's depth now less the depth of the rock the blade
//! ahead left at this angle, d = N (X_b(t) − S(Θ_b(t) − 2π/N)), at least 0, where the
//! rock surface S(Θ) is the deepest any blade has been at the angle Θ (mod 2π/N):
//! [`DepthOfCut`] keeps it as the bit turns. A bit that was lifted and comes down
//! again finds the rock where it left it (the public code instead remembers the
//! lifted passes as if they had cut).
//!
//! **At the bit** (massless, at the end of the last section): with α_a, α_t the
//! invariants arriving from above and ζ_a, ζ_t the impedances of the lowest section,
//! the bit speeds are v_b = α_a − W_b/ζ_a and ω_b = α_t − T_b/ζ_t (W_b the weight
//! on bit, compression positive; T_b the torque on bit). [`BitRock::boundary`] solves
//! the inclusion exactly, axially first (the contact sets the torque's bound):
//!
//! ```text
//! ζ_a α_a > W_c + W̄_f          advancing:  W_b = W_c + W̄_f,  v_b > 0
//! W_c ≤ ζ_a α_a ≤ W_c + W̄_f    held:       W_b = ζ_a α_a,    v_b = 0, W_f = W_b − W_c
//! ζ_a α_a < W_c                rising:     W_b = W_c,        v_b < 0, W_f = 0
//! ζ_t α_t > T_c + A_f W_f      turning:    T_b = T_c + A_f W_f, ω_b > 0
//! −A_f W_f ≤ ζ_t α_t ≤ T_c + A_f W_f   stuck: T_b = ζ_t α_t, ω_b = 0
//! ζ_t α_t < −A_f W_f           backwards:  T_b = −A_f W_f (no cutting backwards)
//! ```
//!
//! A torsionally stuck bit cannot cut deeper: its depth of cut grows with any axial
//! advance (the blade ahead stays where it is), and the cutting force with it, so the
//! law holds it without a rule of its own.

use crate::error::{ModelError, positive};
use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Which torque arm the wear-flat contact has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactArm {
    /// A_f = ½ μ γ a: Detournay's E–S framework, consistent with T_c = ½ a² ε d.
    #[default]
    Detournay,
    /// A_f = μ γ a: the public code of Aarsnes & van de Wouw (2019), for comparison.
    Jsv19,
}

/// Parameters of the bit-rock law as given; [`BitRock::new`] validates them. The
/// default is the public JSV19 code's bit (Aarsnes & van de Wouw 2019, from Richard et
/// al. 2007) with the Detournay contact arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitRockParameters {
    /// Bit radius a \[m\].
    pub radius_m: f64,
    /// Intrinsic specific energy ε \[Pa\].
    pub intrinsic_specific_energy_pa: f64,
    /// Ratio ζ of the vertical to the horizontal cutting force \[-\].
    pub cutting_force_ratio: f64,
    /// Contact stress σ on the wear flats \[Pa\].
    pub contact_stress_pa: f64,
    /// Wear-flat length l \[m\].
    pub wear_flat_length_m: f64,
    /// Bit geometry factor γ \[-\].
    pub geometry_factor: f64,
    /// Friction coefficient μ of the wear-flat contact \[-\].
    pub friction_coefficient: f64,
    /// Number of blades N.
    pub blades: u32,
    /// The contact torque arm.
    pub arm: ContactArm,
}

impl Default for BitRockParameters {
    /// a = 0.108 m, ε = 60 MPa, ζ = 0.6, σ = 60 MPa, l = 11 mm, γ = 1, μ = 0.6, 4
    /// blades.
    fn default() -> Self {
        Self {
            radius_m: 0.108,
            intrinsic_specific_energy_pa: 60e6,
            cutting_force_ratio: 0.6,
            contact_stress_pa: 60e6,
            wear_flat_length_m: 11e-3,
            geometry_factor: 1.0,
            friction_coefficient: 0.6,
            blades: 4,
            arm: ContactArm::Detournay,
        }
    }
}

/// The bit-rock law, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitRock(BitRockParameters);

/// What the bit does in one step: forces and speeds at the bit, and the invariants
/// sent back up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitState {
    /// Axial invariant entering the lowest cell from below.
    pub beta_axial: f64,
    /// Torsional invariant entering the lowest cell from below.
    pub beta_torsion: f64,
    /// Weight on bit W_b, compression positive \[N\].
    pub weight_on_bit_n: f64,
    /// Torque on bit T_b \[N m\].
    pub torque_on_bit_nm: f64,
    /// Axial bit speed v_b, downward positive [m/s].
    pub axial_speed_m_s: f64,
    /// Bit rotation speed ω_b [rad/s].
    pub speed_rad_s: f64,
    /// Wear-flat contact force W_f \[N\], in [0, W̄_f].
    pub contact_force_n: f64,
}

impl BitRock {
    /// The public JSV19 code's bit ([`BitRockParameters::default`]).
    pub fn jsv19_default() -> Self {
        Self(BitRockParameters::default())
    }

    /// A validated law: every value finite and positive, at least one blade; an
    /// error names `bit_rock.<field>`.
    pub fn new(p: BitRockParameters) -> Result<Self, ModelError> {
        if p.blades == 0 {
            return Err(ModelError::NonPositive {
                key: crate::key::Path::of("bit_rock.blades"),
                column: None,
                value: 0.0,
            });
        }
        for (key, value) in [
            ("bit_rock.radius_m", p.radius_m),
            (
                "bit_rock.intrinsic_specific_energy_pa",
                p.intrinsic_specific_energy_pa,
            ),
            ("bit_rock.cutting_force_ratio", p.cutting_force_ratio),
            ("bit_rock.contact_stress_pa", p.contact_stress_pa),
            ("bit_rock.wear_flat_length_m", p.wear_flat_length_m),
            ("bit_rock.geometry_factor", p.geometry_factor),
            ("bit_rock.friction_coefficient", p.friction_coefficient),
        ] {
            positive(key, value)?;
        }
        Ok(Self(p))
    }

    /// The parameters.
    pub fn parameters(&self) -> &BitRockParameters {
        &self.0
    }

    /// The same law with another contact arm.
    pub fn with_arm(self, arm: ContactArm) -> Self {
        Self(BitRockParameters { arm, ..self.0 })
    }

    /// Number of blades N.
    pub fn blades(&self) -> u32 {
        self.0.blades
    }

    /// K_a = a ζ ε: cutting weight per metre of depth of cut [N/m].
    pub fn cutting_weight_per_m(&self) -> f64 {
        self.0.radius_m * self.0.cutting_force_ratio * self.0.intrinsic_specific_energy_pa
    }

    /// K_t = ½ a² ε: cutting torque per metre of depth of cut [N m/m].
    pub fn cutting_torque_per_m(&self) -> f64 {
        0.5 * self.0.radius_m * self.0.radius_m * self.0.intrinsic_specific_energy_pa
    }

    /// W̄_f = a l σ: the full wear-flat contact force \[N\].
    pub fn full_contact_force_n(&self) -> f64 {
        self.0.radius_m * self.0.wear_flat_length_m * self.0.contact_stress_pa
    }

    /// A_f: torque per newton of contact force \[m\] ([`ContactArm`]).
    pub fn contact_arm_m(&self) -> f64 {
        let arm = self.0.friction_coefficient * self.0.geometry_factor * self.0.radius_m;
        match self.0.arm {
            ContactArm::Detournay => 0.5 * arm,
            ContactArm::Jsv19 => arm,
        }
    }

    /// Steady drilling at rate of penetration `rop_m_s` and speed `omega_rad_s` > 0:
    /// the depth of cut per revolution d₀ = 2π V/ω \[m\], and W_b = K_a d₀ + W̄_f \[N\],
    /// T_b = K_t d₀ + A_f W̄_f [N m].
    pub fn steady(&self, rop_m_s: f64, omega_rad_s: f64) -> (f64, f64, f64) {
        let d = TAU * rop_m_s / omega_rad_s;
        let wf = self.full_contact_force_n();
        (
            d,
            self.cutting_weight_per_m() * d + wf,
            self.cutting_torque_per_m() * d + self.contact_arm_m() * wf,
        )
    }

    /// Solve the bit for the invariants `alpha_axial`, `alpha_torsion` arriving from
    /// above, the lowest section's impedances (axial ζ_a [N s/m], torsional ζ_t
    /// [N m s/rad]) and the depth of cut `depth_of_cut_m` per revolution (module docs).
    #[inline]
    pub fn boundary(
        &self,
        alpha_axial: f64,
        alpha_torsion: f64,
        axial_impedance: f64,
        torsion_impedance: f64,
        depth_of_cut_m: f64,
    ) -> BitState {
        let d = depth_of_cut_m.max(0.0);
        let wc = self.cutting_weight_per_m() * d;
        let tc = self.cutting_torque_per_m() * d;
        let full = self.full_contact_force_n();
        let hold_w = axial_impedance * alpha_axial;
        let (w, wf) = if hold_w > wc + full {
            (wc + full, full)
        } else if hold_w >= wc {
            (hold_w, hold_w - wc)
        } else {
            (wc, 0.0)
        };
        let contact_torque = self.contact_arm_m() * wf;
        let hold_t = torsion_impedance * alpha_torsion;
        let t = hold_t.clamp(-contact_torque, tc + contact_torque);
        // Speeds from the torque actually applied; exactly 0 where the bit is held.
        let v = if w == hold_w {
            0.0
        } else {
            alpha_axial - w / axial_impedance
        };
        let omega = if t == hold_t {
            0.0
        } else {
            alpha_torsion - t / torsion_impedance
        };
        BitState {
            beta_axial: 2.0 * v - alpha_axial,
            beta_torsion: 2.0 * omega - alpha_torsion,
            weight_on_bit_n: w,
            torque_on_bit_nm: t,
            axial_speed_m_s: v,
            speed_rad_s: omega,
            contact_force_n: wf,
        }
    }
}

/// The rock surface under the bit and the depth of cut it leaves (module docs).
///
/// The bit's angle Θ_b and depth X_b are recorded at each new angle (an angle the bit
/// has not reached before: a bit turned back and forward again cuts nothing new),
/// with the rock surface S there: the deeper of the bit's depth and the surface the
/// blade ahead left, S(Θ) = max(X_b, S(Θ − 2π/N)). The depth of cut looks up
/// S(Θ_b − 2π/N), interpolated linearly in the angle. Only the last blade spacing
/// (and one point before it) is kept.
#[derive(Debug, Clone)]
pub struct DepthOfCut {
    blades: u32,
    /// (Θ, S) at increasing angles, back to at least one blade spacing before the
    /// latest.
    surface: VecDeque<(f64, f64)>,
    /// Depth of cut per revolution that the bottom had before the first record [m]:
    /// the surface before Θ₀ is X₀ − d₀/N … at the blade spacing back.
    initial_depth_of_cut_m: f64,
    start: (f64, f64),
}

impl DepthOfCut {
    /// A bottom under a bit at angle `angle_rad` and depth `depth_m` that was being
    /// drilled steadily at `depth_of_cut_m` per revolution (0 for a flat bottom just
    /// touched).
    pub fn new(blades: u32, angle_rad: f64, depth_m: f64, depth_of_cut_m: f64) -> Self {
        let mut surface = VecDeque::new();
        surface.push_back((angle_rad, depth_m));
        Self {
            blades: blades.max(1),
            surface,
            initial_depth_of_cut_m: depth_of_cut_m.max(0.0),
            start: (angle_rad, depth_m),
        }
    }

    /// The angle between blades, 2π/N \[rad\].
    pub fn spacing_rad(&self) -> f64 {
        TAU / self.blades as f64
    }

    /// The rock surface at angle `angle_rad` (interpolated; before the first record,
    /// the steady bottom of [`DepthOfCut::new`]) \[m\].
    pub fn surface_at(&self, angle_rad: f64) -> f64 {
        let (a0, x0) = self.start;
        if angle_rad <= a0 {
            // The steady bottom: per blade spacing back, d₀/N shallower.
            return x0 - self.initial_depth_of_cut_m * (a0 - angle_rad) / TAU;
        }
        let s = &self.surface;
        // The first record at or beyond the angle.
        let i = s.partition_point(|&(a, _)| a < angle_rad);
        if i == 0 {
            return s[0].1;
        }
        if i == s.len() {
            return s[s.len() - 1].1;
        }
        let (a1, s1) = s[i - 1];
        let (a2, s2) = s[i];
        if a2 > a1 {
            s1 + (s2 - s1) * (angle_rad - a1) / (a2 - a1)
        } else {
            s2
        }
    }

    /// Depth of cut per revolution for a bit at `angle_rad`, `depth_m`: N times the
    /// depth below the surface the blade ahead left, at least 0 \[m\].
    pub fn depth_of_cut_m(&self, angle_rad: f64, depth_m: f64) -> f64 {
        let ahead = self.surface_at(angle_rad - self.spacing_rad());
        (self.blades as f64 * (depth_m - ahead)).max(0.0)
    }

    /// Record the bit at `angle_rad`, `depth_m` (after a step).
    pub fn record(&mut self, angle_rad: f64, depth_m: f64) {
        let &(last_angle, _) = self.surface.back().expect("never empty");
        if angle_rad <= last_angle {
            // Not a new angle: the bit turned back or stood; the rock there is cut.
            return;
        }
        let s = depth_m.max(self.surface_at(angle_rad - self.spacing_rad()));
        self.surface.push_back((angle_rad, s));
        let keep_from = angle_rad - self.spacing_rad();
        while self.surface.len() > 2 && self.surface[1].0 <= keep_from {
            self.surface.pop_front();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The public code's default run: 30 rpm, 30 m/h (Aarsnes & van de Wouw 2019,
    /// their steady state W_b0 = 136.08 kN and T_b0 = 10.451 kN m with their contact
    /// arm).
    #[test]
    fn steady_drilling_matches_the_closed_form_and_the_published_defaults() {
        let law = BitRock::jsv19_default().with_arm(ContactArm::Jsv19);
        let (d, w, t) = law.steady(30.0 / 3600.0, std::f64::consts::PI);
        assert!((d - 16.6667e-3).abs() < 1e-7, "d0 = {d}");
        assert!((w - 136.08e3).abs() < 5.0, "W_b0 = {w}");
        assert!((t - 10.451e3).abs() < 1.0, "T_b0 = {t}");
        // Detournay's arm halves the contact torque: T_f = 0.5 * 0.6 * 0.108 * 71 280 N.
        let (_, w2, t2) = BitRock::jsv19_default().steady(30.0 / 3600.0, std::f64::consts::PI);
        assert_eq!(w2, w);
        assert!((t - t2 - 0.5 * 0.6 * 0.108 * 71_280.0).abs() < 1e-6);
    }

    /// A bit turned at a constant speed and advanced at a constant rate: after one
    /// blade spacing the depth of cut is 2π V/ω, whatever the bottom was, and the bit
    /// solved with the invariants of that motion gives back the steady forces.
    #[test]
    fn steady_motion_gives_the_steady_depth_of_cut_and_forces() {
        let law = BitRock::jsv19_default();
        let (v, w) = (30.0 / 3600.0, std::f64::consts::PI);
        let dt = 3.75e-4;
        let mut doc = DepthOfCut::new(4, 0.0, 0.0, 0.0);
        let (mut angle, mut depth) = (0.0, 0.0);
        let mut d = 0.0;
        for _ in 0..4000 {
            angle += w * dt;
            depth += v * dt;
            d = doc.depth_of_cut_m(angle, depth);
            doc.record(angle, depth);
        }
        let (d0, w0, t0) = law.steady(v, w);
        assert!((d - d0).abs() < 1e-9 * d0, "d {d} against {d0}");
        // The invariants of a bit moving at (v, ω) under (W_b0, T_b0).
        let (za, zt) = (44.4e3, 80.0);
        let s = law.boundary(v + w0 / za, w + t0 / zt, za, zt, d0);
        assert!((s.weight_on_bit_n - w0).abs() < 1e-6 * w0);
        assert!((s.torque_on_bit_nm - t0).abs() < 1e-6 * t0);
        assert!((s.axial_speed_m_s - v).abs() < 1e-9);
        assert!((s.speed_rad_s - w).abs() < 1e-9);
        assert!((s.contact_force_n - law.full_contact_force_n()).abs() < 1e-9);
    }

    /// Started on a steadily drilled bottom, the depth of cut is d₀ at once; a bit that
    /// stops turning and keeps advancing cuts deeper by N times its advance; a bit
    /// lifted above the rock cuts nothing, and lowered again finds the rock where it
    /// was.
    #[test]
    fn the_rock_surface_remembers_the_deepest_pass() {
        let d0 = 0.0167;
        let mut doc = DepthOfCut::new(4, 0.0, 10.0, d0);
        assert!((doc.depth_of_cut_m(0.0, 10.0) - d0).abs() < 1e-12);
        // Stuck: no rotation, 1 mm down.
        assert!((doc.depth_of_cut_m(0.0, 10.001) - (d0 + 4.0 * 0.001)).abs() < 1e-12);
        // Turn a quarter revolution at constant depth: the bottom is flat now.
        let n = 1000;
        for k in 1..=n {
            let a = 0.25 * TAU * k as f64 / n as f64;
            doc.record(a, 10.0);
        }
        let a = 0.25 * TAU;
        assert!(doc.depth_of_cut_m(a, 10.0) < 1e-12);
        // Lift 5 mm and turn another quarter: nothing cut, the rock stays at 10 m.
        for k in 1..=n {
            doc.record(a + 0.25 * TAU * k as f64 / n as f64, 9.995);
        }
        let a = 0.5 * TAU;
        assert_eq!(doc.depth_of_cut_m(a, 9.995), 0.0);
        assert!((doc.surface_at(a - 0.25 * TAU + 0.1) - 10.0).abs() < 1e-12);
        // Back down 2 mm below the rock: the cut is 4 × 2 mm.
        assert!((doc.depth_of_cut_m(a, 10.002) - 0.008).abs() < 1e-9);
        // Turned back, nothing is recorded; the surface ahead is unchanged.
        doc.record(a - 1.0, 12.0);
        assert!((doc.depth_of_cut_m(a, 10.002) - 0.008).abs() < 1e-9);
    }

    /// Every branch of the inclusion: the bit's forces lie in their sets and the
    /// speeds obey the complementarity (advancing only under full contact, rising only
    /// without contact, turning only at the full torque), the forces are continuous in
    /// the arriving invariants, and the rock never does work on the bit.
    #[test]
    fn the_bit_boundary_solves_the_inclusion() {
        let law = BitRock::jsv19_default();
        let (za, zt) = (44.4e3, 80.0);
        let d = 0.01;
        let (wc, tc) = (
            law.cutting_weight_per_m() * d,
            law.cutting_torque_per_m() * d,
        );
        let full = law.full_contact_force_n();
        let mut last: Option<BitState> = None;
        for i in 0..=2000 {
            let hold_w = -0.5 * (wc + full) + 3.0 * (wc + full) * i as f64 / 2000.0;
            for j in 0..=40 {
                let hold_t = -2000.0 + 14000.0 * j as f64 / 40.0;
                let s = law.boundary(hold_w / za, hold_t / zt, za, zt, d);
                // Bit speeds and the invariants sent back are consistent.
                assert!((s.axial_speed_m_s - (hold_w - s.weight_on_bit_n) / za).abs() < 1e-12);
                assert!((s.speed_rad_s - (hold_t - s.torque_on_bit_nm) / zt).abs() < 1e-9);
                assert!((0.0..=full).contains(&s.contact_force_n));
                assert!((s.weight_on_bit_n - wc - s.contact_force_n).abs() < 1e-6);
                if s.axial_speed_m_s > 0.0 {
                    assert_eq!(s.contact_force_n, full);
                }
                if s.axial_speed_m_s < 0.0 {
                    assert_eq!(s.contact_force_n, 0.0);
                }
                let tf = law.contact_arm_m() * s.contact_force_n;
                assert!(s.torque_on_bit_nm <= tc + tf + 1e-9 && s.torque_on_bit_nm >= -tf - 1e-9);
                if s.speed_rad_s > 0.0 {
                    assert!((s.torque_on_bit_nm - tc - tf).abs() < 1e-9);
                }
                if s.speed_rad_s < 0.0 {
                    assert!((s.torque_on_bit_nm + tf).abs() < 1e-9);
                }
                // Dissipative: the rock takes power W v + T ω ≥ 0 from the bit, up to
                // the cutting force's work on a rising bit (its depth of cut is given).
                let power =
                    s.weight_on_bit_n * s.axial_speed_m_s + s.torque_on_bit_nm * s.speed_rad_s;
                assert!(
                    power >= wc * s.axial_speed_m_s.min(0.0) - 1e-9,
                    "power {power}"
                );
                if j == 20 {
                    if let Some(p) = last {
                        assert!(
                            (s.weight_on_bit_n - p.weight_on_bit_n).abs()
                                <= 3.0 * (wc + full) / 2000.0 + 1e-9
                        );
                    }
                    last = Some(s);
                }
            }
        }
    }

    /// A bad value is refused with its key.
    #[test]
    fn bad_parameters_name_their_key() {
        let key = |p: BitRockParameters| match BitRock::new(p) {
            Err(ModelError::NonPositive { key, .. }) => key.to_string(),
            other => panic!("{other:?}"),
        };
        let p = BitRockParameters::default();
        assert_eq!(key(BitRockParameters { blades: 0, ..p }), "bit_rock.blades");
        assert_eq!(
            key(BitRockParameters {
                wear_flat_length_m: -1e-3,
                ..p
            }),
            "bit_rock.wear_flat_length_m"
        );
        assert!(
            BitRock::new(BitRockParameters {
                radius_m: f64::NAN,
                ..p
            })
            .is_err()
        );
        assert_eq!(BitRock::new(p).unwrap(), BitRock::jsv19_default());
    }
}
