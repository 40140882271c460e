//! The linear frequency response (docs/model.md §7): closed forms for a uniform string,
//! the paper's Fig. 8 for the synthetic Well A.

use std::f64::consts::TAU;
use stickslip::frequency::Complex;
use stickslip::{Case, Response, samples};

fn response(spec: &stickslip::spec::CaseSpec) -> (stickslip::Model, Response) {
    let m = Case::new(spec).unwrap().model;
    let r = Response::new(&m);
    (m, r)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn uniform_string_resonances_at_odd_quarter_waves() {
    let length = 2000.0;
    let (m, r) = response(&samples::uniform(length, 30.0, 0.0));
    let c = m.string().sections()[0].wave_speed_m_s();
    let f1 = r.first_resonance_hz().unwrap();
    assert!(
        rel(f1, c / (4.0 * length)) < 1e-8,
        "{f1} vs {}",
        c / (4.0 * length)
    );
    // Peaks at (2n − 1) c/(4L) (clamped-free), dips at n c/(2L) (free-free).
    let sweep = r.sweep(3.0, None);
    assert!(sweep.resonances.len() >= 4);
    for (n, e) in sweep.resonances.iter().enumerate() {
        let f = (2 * n + 1) as f64 * c / (4.0 * length);
        assert!(
            rel(e.frequency_hz, f) < 1e-7,
            "peak {n}: {} vs {f}",
            e.frequency_hz
        );
    }
    for (n, e) in sweep.anti_resonances.iter().enumerate() {
        let f = (n + 1) as f64 * c / (2.0 * length);
        assert!(
            rel(e.frequency_hz, f) < 1e-7,
            "dip {n}: {} vs {f}",
            e.frequency_hz
        );
    }
}

/// Z_in = ζ(s) tanh(γ L) for one damped section, and the same when the section is
/// split in two identical halves.
#[test]
fn damped_uniform_impedance_matches_closed_form_and_split() {
    let (length, kt) = (1800.0, 0.2);
    let mut spec = samples::uniform(length, 45.0, 0.0);
    spec.friction.viscous_damping_per_s = kt;
    let (m, r) = response(&spec);
    let mut split = spec.clone();
    split.string[0].length_m = Some(length / 2.0);
    split.string.push(split.string[0].clone());
    split.string[1].length_m = None;
    let (_, r2) = response(&split);
    let s0 = &m.string().sections()[0];
    let (c, zeta) = (s0.wave_speed_m_s(), s0.impedance());
    for f in [0.0, 0.013, 0.37, 0.5, 1.234, 1.9] {
        let z = r.impedance(f);
        let z2 = r2.impedance(f);
        let expected = if f == 0.0 {
            // The limit s → 0: k_t J ρ L.
            Complex::real(kt * s0.inertia_per_m() * length)
        } else {
            let s = Complex::new(0.0, TAU * f);
            let gamma = (s * (s + Complex::real(kt))).sqrt() * (1.0 / c);
            let zeta_s = gamma * (zeta * c) / s;
            let gl = gamma * length;
            let tanh = gl.sinh() / gl.cosh();
            zeta_s * tanh
        };
        assert!(
            (z - expected).abs() < 1e-10 * expected.abs(),
            "{f} Hz: {z:?} vs {expected:?}"
        );
        assert!((z - z2).abs() < 1e-10 * z.abs());
    }
}

#[test]
fn static_limits_of_speed_ratio_and_closed_loop() {
    let (_, r) = response(&samples::well_a());
    let p = r.at(0.0);
    assert!((p.bit_to_top - Complex::real(1.0)).abs() < 1e-12);
    assert!((p.closed_loop - Complex::real(1.0)).abs() < 1e-12);
    // At the anti-resonances the top is a node of torque: |Z_in| small, and at the
    // resonances the bit swings far more than the top.
    let sweep = r.sweep(2.0, None);
    let first = sweep.resonances[0].frequency_hz;
    assert!(r.at(first).bit_to_top.abs() > 10.0);
}

/// Paper Fig. 8: Well A as the reference code builds it (common wave speed,
/// equivalent BHA, k_t = 0.1 1/s): first resonance 0.22 Hz, t_fp = 4.5 s.
/// Measured: 0.2207 Hz, 4.531 s.
#[test]
fn well_a_matches_paper_fig_8() {
    let (m, r) = response(&samples::well_a());
    assert_eq!(m.friction().viscous_damping_per_s(), 0.1);
    let f1 = r.first_resonance_hz().unwrap();
    let sweep = r.sweep(2.0, None);
    let peaks: Vec<f64> = sweep.resonances.iter().map(|e| e.frequency_hz).collect();
    let dips: Vec<f64> = sweep
        .anti_resonances
        .iter()
        .map(|e| e.frequency_hz)
        .collect();
    println!(
        "Well A: f1 {f1:.4} Hz, t_fp {:.3} s; peaks {peaks:.4?} Hz; dips {dips:.4?} Hz; {} points",
        1.0 / f1,
        sweep.points.len()
    );
    assert!((f1 - 0.22).abs() < 0.005);
    assert!((1.0 / f1 - 4.5).abs() < 0.05);
    // One concept in one place: the sweep's first peak is the scan's.
    assert!(rel(peaks[0], f1) < 1e-8);
    // Fig. 8 shows four peaks and three dips between 0 and 2 Hz, alternating.
    assert_eq!((peaks.len(), dips.len()), (4, 3));
    for (i, d) in dips.iter().enumerate() {
        assert!(peaks[i] < *d && *d < peaks[i + 1]);
    }
    // Magnitudes within Fig. 8's axis (20 to 100 dB), phase within ±90° (a passive
    // driving-point impedance has a non-negative real part).
    for p in &sweep.points[1..] {
        assert!((20.0..100.0).contains(&p.impedance.db()));
        assert!(p.impedance.phase_deg().abs() <= 90.0 + 1e-9);
    }
}
