//! The numerical kernel: pure functions of the Riemann invariants.
//!
//! Invariants (docs/model.md §2): α = ω + τ/ζ travels down at +c, β = ω − τ/ζ travels up,
//! both with the source s = −k_t ω − F/(J ρ). One step of the paper's scheme
//! (docs/model.md §5, paper eqs. 20-24) on cell j, Courant number ν = c dt/dx:
//!
//! ```text
//! α* = α_j − ν (α_j − α_{j−1})              upwind from above
//! β* = β_j + ν (β_{j+1} − β_j)              upwind from below
//! ω  = (α_j + β_j)/2,  ω* = (α* + β*)/2
//! F̃/(Jρ) = ω*/dt − k_t ω                     friction that would stop the cell now
//! F/(Jρ) = clip(F̃/(Jρ), ±F_c/(Jρ))           if |ω| < ω_c   (stuck: the inclusion)
//!        = sign(ω) f_rat F_c/(Jρ)            otherwise       (sliding)
//! α_j ← α* + dt s,  β_j ← β* + dt s,  s = −k_t ω − F/(Jρ)
//! ```
//!
//! At ν = 1 the transport is exact (α_j ← α_{j−1}), which is the `characteristic`
//! scheme: the same kernel on a grid with dx = c dt. The set-valued friction lives
//! only here, in the source step; boundaries and interfaces are the small pure
//! functions below.

/// Parameters of one section's step, constant along the section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionStep {
    /// Courant number ν = c dt / dx, in (0, 1].
    pub courant: f64,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Viscous damping rate k_t [1/s].
    pub damping_per_s: f64,
    /// Threshold speed ω_c [rad/s].
    pub threshold_rad_s: f64,
}

/// Work done by the sources in one section over one step, per unit J ρ dx:
/// multiply by J ρ dx to get joules. Both are ≥ 0 for a dissipative step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SourceWork {
    /// Σ F/(Jρ) ω̄ dt: Coulomb dissipation.
    pub coulomb: f64,
    /// Σ k_t ω ω̄ dt: viscous dissipation.
    pub viscous: f64,
    /// Largest |F| − F_c over the cells, per unit J ρ [rad/s²] (−∞ for no cells): at
    /// most 0, the bound of the inclusion (docs/model.md §3), and exactly 0 where
    /// friction holds a cell at the bound.
    pub max_friction_excess: f64,
}

/// Advance the cells of one section by one step.
///
/// `alpha`, `beta` hold the section's cells with one ghost value at each end
/// (length n + 2: `alpha[0]` is the value entering from above, `beta[n+1]` the value
/// entering from below); the new cell values go to `alpha_out`, `beta_out`
/// (length n). `static_accel`, `dynamic_accel` are F_c/(Jρ) and f_rat F_c/(Jρ) per
/// cell. With `ENERGY` the source work is summed (ω̄ is the mean speed over the
/// source step, which makes the sum the exact change of the discrete energy) and the
/// largest |F| − F_c is kept; without it the loop is the bare kernel. Both compute the
/// same cell values, bit for bit.
#[inline]
pub fn advance_section<const ENERGY: bool>(
    alpha: &[f64],
    beta: &[f64],
    alpha_out: &mut [f64],
    beta_out: &mut [f64],
    static_accel: &[f64],
    dynamic_accel: &[f64],
    p: SectionStep,
) -> SourceWork {
    let n = alpha_out.len();
    let alpha = &alpha[..n + 2];
    let beta = &beta[..n + 2];
    let beta_out = &mut beta_out[..n];
    let static_accel = &static_accel[..n];
    let dynamic_accel = &dynamic_accel[..n];
    let SectionStep {
        courant: nu,
        dt_s: dt,
        damping_per_s: kt,
        threshold_rad_s: wc,
    } = p;
    let inv_dt = 1.0 / dt;
    let mut work = SourceWork {
        max_friction_excess: f64::NEG_INFINITY,
        ..SourceWork::default()
    };
    for j in 0..n {
        let a = alpha[j + 1];
        let b = beta[j + 1];
        let a_star = a - nu * (a - alpha[j]);
        let b_star = b + nu * (beta[j + 2] - b);
        let w = 0.5 * (a + b);
        let w_star = 0.5 * (a_star + b_star);
        let fs = static_accel[j];
        let f = if w.abs() < wc {
            (w_star * inv_dt - kt * w).max(-fs).min(fs)
        } else {
            dynamic_accel[j].copysign(w)
        };
        let s = -kt * w - f;
        alpha_out[j] = a_star + dt * s;
        beta_out[j] = b_star + dt * s;
        if ENERGY {
            let w_bar = w_star + 0.5 * dt * s;
            work.coulomb += f * w_bar * dt;
            work.viscous += kt * w * w_bar * dt;
            // A compare and a branch that is almost never taken: cheaper than
            // f64::max, whose NaN rule sits on the loop-carried path.
            let excess = f.abs() - fs;
            if excess > work.max_friction_excess {
                work.max_friction_excess = excess;
            }
        }
    }
    work
}

/// Top boundary, ω(0) = ω_TD: the invariant entering the string, α(0) = 2 ω_TD − β(0).
#[inline]
pub fn top_inflow(omega_td: f64, beta_top: f64) -> f64 {
    2.0 * omega_td - beta_top
}

/// Bit boundary with bit torque τ_b: β(L) = α(L) − 2 τ_b / ζ (off bottom τ_b = 0).
#[inline]
pub fn bit_inflow(alpha_bottom: f64, bit_torque_nm: f64, impedance: f64) -> f64 {
    alpha_bottom - 2.0 * bit_torque_nm / impedance
}

/// Interface between a section above (impedance ζ_a) and below (ζ_b), with
/// Z̄ = ζ_b/ζ_a: from α arriving from above and β arriving from below, the outgoing
/// `(α into the lower section, β into the upper section)`, so that ω and τ are
/// continuous (docs/model.md §2).
#[inline]
pub fn interface(alpha_above: f64, beta_below: f64, z_ratio: f64) -> (f64, f64) {
    let inv = 1.0 / (1.0 + z_ratio);
    (
        (2.0 * alpha_above - (1.0 - z_ratio) * beta_below) * inv,
        ((1.0 - z_ratio) * alpha_above + 2.0 * z_ratio * beta_below) * inv,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interface_keeps_speed_and_torque_continuous() {
        let (za, zb) = (3.0, 7.5);
        let (alpha_a, beta_b) = (1.3, -0.4);
        let (alpha_b, beta_a) = interface(alpha_a, beta_b, zb / za);
        let (wa, ta) = ((alpha_a + beta_a) / 2.0, za * (alpha_a - beta_a) / 2.0);
        let (wb, tb) = ((alpha_b + beta_b) / 2.0, zb * (alpha_b - beta_b) / 2.0);
        assert!((wa - wb).abs() < 1e-12 && (ta - tb).abs() < 1e-12);
    }

    #[test]
    fn stuck_cell_stays_at_rest_and_friction_respects_its_bound() {
        // A cell at rest between two torques that friction can hold.
        let p = SectionStep {
            courant: 1.0,
            dt_s: 1e-3,
            damping_per_s: 0.1,
            threshold_rad_s: 1.0,
        };
        let (alpha, beta) = ([0.02, 0.0, 0.0], [0.0, 0.0, -0.01]);
        let (mut a, mut b) = ([0.0], [0.0]);
        let strong = advance_section::<true>(&alpha, &beta, &mut a, &mut b, &[100.0], &[50.0], p);
        assert!((a[0] + b[0]).abs() < 1e-15, "held at rest: {a:?} {b:?}");
        // Holding the cell removes the kinetic energy the transport gave it,
        // ½ ω*² per unit J ρ dx, with ω* = (α_{j-1} + β_{j+1}) / 2.
        let w_star: f64 = 0.5 * (0.02 - 0.01);
        assert!((strong.coulomb - 0.5 * w_star * w_star).abs() < 1e-15);
        assert!(strong.max_friction_excess < 0.0);
        // A weak bound cannot hold it: friction saturates at F_c, the cell moves.
        let weak = advance_section::<true>(&alpha, &beta, &mut a, &mut b, &[1.0], &[0.5], p);
        assert!((a[0] + b[0]) / 2.0 > 0.0);
        assert!(weak.coulomb > 0.0);
        assert_eq!(weak.max_friction_excess, 0.0);
    }

    #[test]
    fn creeping_cell_below_the_threshold_is_stopped_in_one_step() {
        // |ω| < ω_c and a bound that can hold it: friction takes the value that brings
        // the cell exactly to rest, against transport and viscous damping alike
        // (F̃ = J ρ (ω*/dt − k_t ω), docs/model.md §5), so ω = 0 after the step.
        let p = SectionStep {
            courant: 0.6,
            dt_s: 1e-3,
            damping_per_s: 5.0,
            threshold_rad_s: 1.0,
        };
        // Cell at ω = 0.3, τ/ζ = 0.1, neighbours with other values.
        let (alpha, beta) = ([0.5, 0.4, -0.2], [0.0, 0.2, 0.1]);
        let (mut a, mut b) = ([0.0], [0.0]);
        let w = advance_section::<true>(&alpha, &beta, &mut a, &mut b, &[1e4], &[1e3], p);
        assert!((a[0] + b[0]).abs() < 1e-15, "at rest: {a:?} {b:?}");
        // The torque is what transport made it: τ/ζ = (α* − β*)/2.
        let a_star = 0.4 - 0.6 * (0.4 - 0.5);
        let b_star = 0.2 + 0.6 * (0.1 - 0.2);
        assert!((0.5 * (a[0] - b[0]) - 0.5 * (a_star - b_star)).abs() < 1e-15);
        assert!(w.max_friction_excess < 0.0 && w.max_friction_excess > -1e4);
    }

    #[test]
    fn sliding_friction_opposes_the_motion_at_the_dynamic_level() {
        // |ω| ≥ ω_c: F = sign(ω) f_rat F_c; the speed falls by dt (k_t ω + F/(Jρ)).
        let p = SectionStep {
            courant: 1.0,
            dt_s: 1e-3,
            damping_per_s: 2.0,
            threshold_rad_s: 0.5,
        };
        for w0 in [3.0, -3.0] {
            let (alpha, beta) = ([w0, w0, w0], [w0, w0, w0]);
            let (mut a, mut b) = ([0.0], [0.0]);
            let work =
                advance_section::<true>(&alpha, &beta, &mut a, &mut b, &[400.0], &[100.0], p);
            let expected = w0 - 1e-3 * (2.0 * w0 + 100.0 * w0.signum());
            assert!(((a[0] + b[0]) / 2.0 - expected).abs() < 1e-14, "ω0 {w0}");
            assert!(work.coulomb > 0.0 && work.viscous > 0.0);
            assert_eq!(work.max_friction_excess, -300.0);
        }
    }
}
