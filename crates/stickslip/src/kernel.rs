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

/// The upwind transport of one field at cell `j` of a ghosted section (module docs),
/// advanced in place: (α_j, β_j, α*, β*), with α* from above and β* from below at
/// Courant number `nu`. The cell above was already overwritten with its new values,
/// so its old α comes from `above`, which the loop carries (the ghost value for the
/// first cell) and which this sets to the old α of cell `j` for the next. The cell
/// below is not yet overwritten, so β comes from the slice.
#[inline(always)]
fn transported_in_place(
    alpha: &[f64],
    beta: &[f64],
    j: usize,
    above: &mut f64,
    nu: f64,
) -> (f64, f64, f64, f64) {
    let a = alpha[j + 1];
    let b = beta[j + 1];
    let out = (a, b, a - nu * (a - *above), b + nu * (beta[j + 2] - b));
    *above = a;
    out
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
    field: Field<'_>,
    static_accel: &[f64],
    dynamic_accel: &[f64],
    p: SectionStep,
) -> SourceWork {
    let n = field.alpha.len() - 2;
    let alpha = &mut field.alpha[..n + 2];
    let beta = &mut field.beta[..n + 2];
    let static_accel = &static_accel[..n];
    let dynamic_accel = &dynamic_accel[..n];
    let SectionStep {
        courant: nu,
        dt_s: dt,
        damping_per_s: kt,
        threshold_rad_s: wc,
    } = p;
    // ω = (α + β)/2 is never formed: its halving is folded into the constants it
    // meets, which scales by a power of two and so changes no bit of the result.
    let half_inv_dt = 0.5 / dt;
    let half_kt = 0.5 * kt;
    let twice_wc = 2.0 * wc;
    let mut work = SourceWork {
        max_friction_excess: f64::NEG_INFINITY,
        ..SourceWork::default()
    };
    let mut above = alpha[0];
    for j in 0..n {
        let (a, b, a_star, b_star) = transported_in_place(alpha, beta, j, &mut above, nu);
        // 2ω and 2ω*.
        let w2 = a + b;
        let w2_star = a_star + b_star;
        let fs = static_accel[j];
        let sliding = dynamic_accel[j].copysign(w2);
        let viscous = half_kt * w2;
        let holding = w2_star * half_inv_dt - viscous;
        // The clamp as compares, not f64::max/min, whose NaN rules cost two more
        // instructions each; with both friction loads made unconditional the loop
        // has no masked loads (10 % faster on an AVX2 machine).
        let holding = if holding > -fs { holding } else { -fs };
        let holding = if holding < fs { holding } else { fs };
        let f = if w2.abs() < twice_wc {
            holding
        } else {
            sliding
        };
        // dt s with s = −k_t ω − F/(Jρ), negated (exactly: rounding is symmetric).
        let minus_dt_s = dt * (viscous + f);
        alpha[j + 1] = a_star - minus_dt_s;
        beta[j + 1] = b_star - minus_dt_s;
        if ENERGY {
            let w = 0.5 * w2;
            let w_star = 0.5 * w2_star;
            let s = -viscous - f;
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

/// Parameters of one section's coupled axial-torsional step (docs/model.md §9),
/// constant along the section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledSectionStep {
    /// The torsional part: ν_t, dt, k_t and the threshold ω_c [rad/s].
    pub torsion: SectionStep,
    /// Axial Courant number ν_a = c_a dt / dx, in (0, 1].
    pub axial_courant: f64,
    /// Axial viscous damping rate k_a [1/s].
    pub axial_damping_per_s: f64,
    /// 1 / r_o [1/m]: turns the axial speed v into the angular speed v / r_o whose
    /// surface speed it equals.
    pub inv_radius_per_m: f64,
    /// κ = A r_o / J [1/m]: an axial friction force per metre f_a, as r_o f_a/(J ρ),
    /// is κ f_a/(ρ A); the disc is drawn in these torsional units.
    pub kappa_per_m: f64,
}

/// Invariants of one field in one section with a ghost value at each end (n + 2),
/// which the coupled kernels advance in place: the n cells between the ghosts get
/// their new values. (In place the four invariants of 1000 cells take 32 kB, which
/// stays in a core's L1 cache; with a second set to write into they did not, and the
/// step took some 30 % longer.)
#[derive(Debug)]
pub struct Field<'a> {
    /// Down-going invariant.
    pub alpha: &'a mut [f64],
    /// Up-going invariant.
    pub beta: &'a mut [f64],
}

/// Work done by the sources of the coupled step in one section over one step: the
/// torsional sums per unit J ρ dx, the axial ones per unit ρ A dx.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoupledSourceWork {
    /// Σ F_t/(Jρ) ω̄ dt: Coulomb dissipation of the torque component.
    pub coulomb_torsion: f64,
    /// Σ f_a/(ρA) v̄ dt: Coulomb dissipation of the axial component.
    pub coulomb_axial: f64,
    /// Σ k_t ω ω̄ dt.
    pub viscous_torsion: f64,
    /// Σ k_a v v̄ dt.
    pub viscous_axial: f64,
    /// Largest |(q_a, q_t)| − F_c/(Jρ) over the cells, in torsional units [rad/s²]
    /// (−∞ for no cells): at most 0 up to rounding, the radius of the disc.
    pub max_friction_excess: f64,
}

/// Advance the cells of one section by one coupled step: both fields are transported
/// as in [`advance_section`], and the wall friction is the disc inclusion
/// (docs/model.md §9).
///
/// Axial invariants are α_a = v − F'/ζ_a (down) and β_a = v + F'/ζ_a (up), with v the
/// downward speed and F' the tension less the static hanging tension. In torsional
/// units (r_o × force per metre / (J ρ)), with u = v / r_o:
///
/// ```text
/// stuck, √(u² + ω²) < ω_c:  q = (κ (v*/dt − k_a v), ω*/dt − k_t ω)   friction that stops the cell
///                           q ← q                 if |q| ≤ F_c/(Jρ)
///                           q ← F_c/(Jρ) q/|q|    otherwise          (onto the disc)
/// sliding:                  q = f_rat F_c/(Jρ) (u, ω)/√(u² + ω²)     against the motion
/// s_t = −k_t ω − q_t,   s_a = −k_a v − q_a/κ
/// ```
///
/// With v = 0 and F' = 0 in every cell, u = 0 and q_a = 0: the stuck test is
/// |ω| < ω_c and the projection r q_t/|q| is taken as ±r, so the torsional values
/// are those of [`advance_section`] bit for bit and the axial field stays at rest.
/// (Elsewhere the stuck test compares u² + ω² with ω_c², and the projection
/// multiplies by one reciprocal 1/|x|: one square root and one division per cell.)
#[inline]
pub fn advance_section_coupled<const ENERGY: bool>(
    torsion: Field<'_>,
    axial: Field<'_>,
    static_accel: &[f64],
    dynamic_accel: &[f64],
    p: CoupledSectionStep,
) -> CoupledSourceWork {
    let n = torsion.alpha.len() - 2;
    let (at, bt) = (&mut torsion.alpha[..n + 2], &mut torsion.beta[..n + 2]);
    let (aa, ba) = (&mut axial.alpha[..n + 2], &mut axial.beta[..n + 2]);
    let static_accel = &static_accel[..n];
    let dynamic_accel = &dynamic_accel[..n];
    let SectionStep {
        courant: nu,
        dt_s: dt,
        damping_per_s: kt,
        threshold_rad_s: wc,
    } = p.torsion;
    let (nua, ka, inv_r, kappa) = (
        p.axial_courant,
        p.axial_damping_per_s,
        p.inv_radius_per_m,
        p.kappa_per_m,
    );
    let inv_kappa = 1.0 / kappa;
    let inv_dt = 1.0 / dt;
    let mut work = CoupledSourceWork {
        max_friction_excess: f64::NEG_INFINITY,
        ..CoupledSourceWork::default()
    };
    let (mut above_t, mut above_a) = (at[0], aa[0]);
    for j in 0..n {
        let (a, b, a_star, b_star) = transported_in_place(at, bt, j, &mut above_t, nu);
        let w = 0.5 * (a + b);
        let w_star = 0.5 * (a_star + b_star);
        let (pa, pb, pa_star, pb_star) = transported_in_place(aa, ba, j, &mut above_a, nua);
        let v = 0.5 * (pa + pb);
        let v_star = 0.5 * (pa_star + pb_star);
        let u = v * inv_r;
        let fs = static_accel[j];
        // |(u, ω)| < ω_c compared squared, except without axial motion, where |ω| < ω_c
        // is the torsional kernel's test exactly.
        let speed2 = u * u + w * w;
        let stuck = if u == 0.0 {
            w.abs() < wc
        } else {
            speed2 < wc * wc
        };
        // One projection for both branches: the vector x, the disc radius r, and
        // whether x is always scaled to r (sliding) or only when outside (stuck).
        let (xa, xt, r) = if stuck {
            (
                kappa * (v_star * inv_dt - ka * v),
                w_star * inv_dt - kt * w,
                fs,
            )
        } else {
            (u, w, dynamic_accel[j])
        };
        let norm = if stuck { xa * xa + xt * xt } else { speed2 }.sqrt();
        let scale = !stuck || norm > r;
        let inv_norm = 1.0 / norm;
        // r x/|x|, and exactly ±r when the axial component is 0 (the torsional clip).
        let qt = if !scale {
            xt
        } else if xa == 0.0 {
            r.copysign(xt)
        } else {
            r * xt * inv_norm
        };
        let qa = if scale { r * xa * inv_norm } else { xa };
        let st = -kt * w - qt;
        let sa = -ka * v - qa * inv_kappa;
        at[j + 1] = a_star + dt * st;
        bt[j + 1] = b_star + dt * st;
        aa[j + 1] = pa_star + dt * sa;
        ba[j + 1] = pb_star + dt * sa;
        if ENERGY {
            let w_bar = w_star + 0.5 * dt * st;
            let v_bar = v_star + 0.5 * dt * sa;
            work.coulomb_torsion += qt * w_bar * dt;
            work.coulomb_axial += qa * inv_kappa * v_bar * dt;
            work.viscous_torsion += kt * w * w_bar * dt;
            work.viscous_axial += ka * v * v_bar * dt;
            let excess = (qa * qa + qt * qt).sqrt() - fs;
            if excess > work.max_friction_excess {
                work.max_friction_excess = excess;
            }
        }
    }
    work
}

/// [`advance_section_coupled`] for a section without wall friction (F_c = 0 in every
/// cell: a vertical hole under the gravity normal force, or μ = 0): both fields'
/// transport and viscous damping, no disc. The same cell values as the general kernel
/// with `static_accel` and `dynamic_accel` all 0 (up to the sign of a zero), without
/// its square root and division per cell.
#[inline]
pub fn advance_section_coupled_frictionless<const ENERGY: bool>(
    torsion: Field<'_>,
    axial: Field<'_>,
    p: CoupledSectionStep,
) -> CoupledSourceWork {
    let n = torsion.alpha.len() - 2;
    let (at, bt) = (&mut torsion.alpha[..n + 2], &mut torsion.beta[..n + 2]);
    let (aa, ba) = (&mut axial.alpha[..n + 2], &mut axial.beta[..n + 2]);
    let SectionStep {
        courant: nu,
        dt_s: dt,
        damping_per_s: kt,
        ..
    } = p.torsion;
    let (nua, ka) = (p.axial_courant, p.axial_damping_per_s);
    let mut work = CoupledSourceWork {
        max_friction_excess: f64::NEG_INFINITY,
        ..CoupledSourceWork::default()
    };
    let (mut above_t, mut above_a) = (at[0], aa[0]);
    for j in 0..n {
        let (a, b, a_star, b_star) = transported_in_place(at, bt, j, &mut above_t, nu);
        let w = 0.5 * (a + b);
        let (pa, pb, pa_star, pb_star) = transported_in_place(aa, ba, j, &mut above_a, nua);
        let v = 0.5 * (pa + pb);
        let st = -kt * w;
        let sa = -ka * v;
        at[j + 1] = a_star + dt * st;
        bt[j + 1] = b_star + dt * st;
        aa[j + 1] = pa_star + dt * sa;
        ba[j + 1] = pb_star + dt * sa;
        if ENERGY {
            let w_bar = 0.5 * (a_star + b_star) + 0.5 * dt * st;
            let v_bar = 0.5 * (pa_star + pb_star) + 0.5 * dt * sa;
            work.viscous_torsion += kt * w * w_bar * dt;
            work.viscous_axial += ka * v * v_bar * dt;
            // No friction: |q| − F_c = 0 − 0.
            work.max_friction_excess = 0.0;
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

    /// One step of `advance_section` on copies of `alpha`, `beta` (ghosted): the new
    /// cell values and the work.
    fn one_step(
        alpha: &[f64],
        beta: &[f64],
        fs: &[f64],
        fd: &[f64],
        p: SectionStep,
    ) -> (Vec<f64>, Vec<f64>, SourceWork) {
        let (mut a, mut b) = (alpha.to_vec(), beta.to_vec());
        let work = advance_section::<true>(
            Field {
                alpha: &mut a,
                beta: &mut b,
            },
            fs,
            fd,
            p,
        );
        let n = a.len() - 1;
        (a[1..n].to_vec(), b[1..n].to_vec(), work)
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
        let (a, b, strong) = one_step(&alpha, &beta, &[100.0], &[50.0], p);
        assert!((a[0] + b[0]).abs() < 1e-15, "held at rest: {a:?} {b:?}");
        // Holding the cell removes the kinetic energy the transport gave it,
        // ½ ω*² per unit J ρ dx, with ω* = (α_{j-1} + β_{j+1}) / 2.
        let w_star: f64 = 0.5 * (0.02 - 0.01);
        assert!((strong.coulomb - 0.5 * w_star * w_star).abs() < 1e-15);
        assert!(strong.max_friction_excess < 0.0);
        // A weak bound cannot hold it: friction saturates at F_c, the cell moves.
        let (a, b, weak) = one_step(&alpha, &beta, &[1.0], &[0.5], p);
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
        let (a, b, w) = one_step(&alpha, &beta, &[1e4], &[1e3], p);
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
            let (a, b, work) = one_step(&alpha, &beta, &[400.0], &[100.0], p);
            let expected = w0 - 1e-3 * (2.0 * w0 + 100.0 * w0.signum());
            assert!(((a[0] + b[0]) / 2.0 - expected).abs() < 1e-14, "ω0 {w0}");
            assert!(work.coulomb > 0.0 && work.viscous > 0.0);
            assert_eq!(work.max_friction_excess, -300.0);
        }
    }

    fn coupled_step(wc: f64) -> CoupledSectionStep {
        CoupledSectionStep {
            torsion: SectionStep {
                courant: 0.5,
                dt_s: 1e-3,
                damping_per_s: 0.3,
                threshold_rad_s: wc,
            },
            axial_courant: 0.9,
            axial_damping_per_s: 0.2,
            inv_radius_per_m: 1.0 / 0.07,
            kappa_per_m: 250.0,
        }
    }

    /// One cell of the coupled kernel: (ω, τ/ζ_t) and (v, F'/ζ_a) from ghosts equal to
    /// the cell, so transport leaves it; returns (ω, v) after the step and the work.
    fn coupled_cell(
        w: f64,
        v: f64,
        fs: f64,
        fd: f64,
        p: CoupledSectionStep,
    ) -> (f64, f64, CoupledSourceWork) {
        let (mut at, mut bt) = ([w; 3], [w; 3]);
        let (mut aa, mut ba) = ([v; 3], [v; 3]);
        let work = advance_section_coupled::<true>(
            Field {
                alpha: &mut at,
                beta: &mut bt,
            },
            Field {
                alpha: &mut aa,
                beta: &mut ba,
            },
            &[fs],
            &[fd],
            p,
        );
        ((at[1] + bt[1]) / 2.0, (aa[1] + ba[1]) / 2.0, work)
    }

    /// Copies of four ghosted arrays, to advance in place.
    fn fields(arrays: [&[f64]; 4]) -> [Vec<f64>; 4] {
        arrays.map(<[f64]>::to_vec)
    }

    #[test]
    fn frictionless_coupled_kernel_is_the_general_one_without_friction() {
        // Both fields moving, stuck and sliding speeds alike: with F_c = 0 the general
        // kernel's disc has radius 0, and the fast kernel gives its values and work.
        let p = coupled_step(1.0);
        let alpha_t = [0.5, 0.4, -0.2, 3.0, 2.9, -1.1, 0.01, 0.0, 0.3];
        let beta_t = [0.0, 0.2, 0.1, 2.5, 3.3, -0.9, 0.02, 0.0, -0.4];
        let alpha_a = [0.01, -0.02, 0.0, 0.3, -0.1, 0.05, 0.0, 1e-3, 0.2];
        let beta_a = [0.0, 0.03, -0.01, 0.2, 0.1, -0.05, 0.0, 2e-3, 0.1];
        let zero = [0.0; 7];
        let [mut g0, mut g1, mut g2, mut g3] = fields([&alpha_t, &beta_t, &alpha_a, &beta_a]);
        let general = advance_section_coupled::<true>(
            Field {
                alpha: &mut g0,
                beta: &mut g1,
            },
            Field {
                alpha: &mut g2,
                beta: &mut g3,
            },
            &zero,
            &zero,
            p,
        );
        let [mut f0, mut f1, mut f2, mut f3] = fields([&alpha_t, &beta_t, &alpha_a, &beta_a]);
        let fast = advance_section_coupled_frictionless::<true>(
            Field {
                alpha: &mut f0,
                beta: &mut f1,
            },
            Field {
                alpha: &mut f2,
                beta: &mut f3,
            },
            p,
        );
        // Arrays compare as their cells: −0 equals +0.
        assert_eq!([g0, g1, g2, g3], [f0, f1, f2, f3]);
        assert_eq!(general.coulomb_torsion, 0.0);
        assert_eq!(general.coulomb_axial, 0.0);
        assert_eq!(fast.viscous_torsion, general.viscous_torsion);
        assert_eq!(fast.viscous_axial, general.viscous_axial);
        assert_eq!(fast.max_friction_excess, general.max_friction_excess);
        assert!(general.viscous_torsion > 0.0 && general.viscous_axial > 0.0);
    }

    #[test]
    fn coupled_kernel_without_axial_motion_is_the_torsional_kernel_bit_for_bit() {
        // Cells stuck and sliding, friction holding and saturated, with the axial
        // field at rest: the same torsional values as advance_section, exactly.
        let p = coupled_step(1.0);
        let alpha = [0.5, 0.4, -0.2, 3.0, 2.9, -1.1, 0.01, 0.0];
        let beta = [0.0, 0.2, 0.1, 2.5, 3.3, -0.9, 0.02, 0.0];
        let fs = [1e4, 0.5, 300.0, 40.0, 1e3, 0.0];
        let fd = [1e3, 0.3, 200.0, 30.0, 700.0, 0.0];
        let (a1, b1, plain) = one_step(&alpha, &beta, &fs, &fd, p.torsion);
        let zero = [0.0; 8];
        let [mut at, mut bt, mut aa, mut ba] = fields([&alpha, &beta, &zero, &zero]);
        let coupled = advance_section_coupled::<true>(
            Field {
                alpha: &mut at,
                beta: &mut bt,
            },
            Field {
                alpha: &mut aa,
                beta: &mut ba,
            },
            &fs,
            &fd,
            p,
        );
        assert_eq!((&a1[..], &b1[..]), (&at[1..7], &bt[1..7]));
        assert_eq!((aa, ba), (zero.to_vec(), zero.to_vec()));
        assert_eq!(plain.coulomb, coupled.coulomb_torsion);
        assert_eq!(plain.viscous, coupled.viscous_torsion);
        assert_eq!(coupled.coulomb_axial, 0.0);
    }

    #[test]
    fn a_stuck_cell_that_the_disc_cannot_hold_gets_the_full_static_friction_against_the_push() {
        // Below the threshold, the friction that would stop the cell is projected onto
        // the disc: its magnitude is F_c (torsional units) and it points along the
        // stopping force, so both components keep their ratio.
        let p = coupled_step(10.0);
        let (w, v) = (0.2, 0.01);
        let fs = 50.0;
        let (w1, v1, work) = coupled_cell(w, v, fs, 0.5 * fs, p);
        let dt = p.torsion.dt_s;
        let qt = w / dt - p.torsion.damping_per_s * w;
        let qa = p.kappa_per_m * (v / dt - p.axial_damping_per_s * v);
        let norm = (qt * qt + qa * qa).sqrt();
        assert!(norm > fs);
        let (ft, fa) = (fs * qt / norm, fs * qa / norm);
        let w_expected = w - dt * (p.torsion.damping_per_s * w + ft);
        let v_expected = v - dt * (p.axial_damping_per_s * v + fa / p.kappa_per_m);
        assert!((w1 - w_expected).abs() < 1e-15 && (v1 - v_expected).abs() < 1e-16);
        assert!(w1 > 0.0 && v1 > 0.0 && work.max_friction_excess.abs() < 1e-12);
        // A strong disc holds it: both speeds exactly 0.
        let (w2, v2, work) = coupled_cell(w, v, 1e6, 0.5e6, p);
        assert_eq!((w2, v2), (0.0, 0.0));
        assert!(work.max_friction_excess < 0.0);
    }

    #[test]
    fn sliding_friction_on_the_disc_opposes_the_sliding_velocity() {
        // Above the threshold: friction f_rat F_c along (v/r_o, ω), so the axial drag
        // falls with rotation by |v|/|(v, r_o ω)| and the torque by r_o ω/|(v, r_o ω)|.
        let p = coupled_step(0.1);
        let (w, v) = (3.0, -0.3);
        let fd = 100.0;
        let (w1, v1, work) = coupled_cell(w, v, 2.0 * fd, fd, p);
        let u = v * p.inv_radius_per_m;
        let speed = (u * u + w * w).sqrt();
        let dt = p.torsion.dt_s;
        let w_expected = w - dt * (p.torsion.damping_per_s * w + fd * w / speed);
        let v_expected = v - dt * (p.axial_damping_per_s * v + fd * u / speed / p.kappa_per_m);
        assert!((w1 - w_expected).abs() < 1e-14 && (v1 - v_expected).abs() < 1e-16);
        assert!(work.coulomb_torsion > 0.0 && work.coulomb_axial > 0.0);
        assert!((work.max_friction_excess + fd).abs() < 1e-12);
    }
}
