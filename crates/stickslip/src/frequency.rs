//! The linear frequency response of the string without Coulomb friction (docs/model.md §7,
//! paper section 4 and Fig. 8).
//!
//! Dropping F from paper eqs. 1-3 and taking Laplace transforms in time, one section of
//! length ℓ (wave speed c, impedance ζ = J G / c, damping rate k_t) maps the state at its
//! top, x = 0, to the state at its bottom, x = ℓ:
//!
//! ```text
//! γ² = s (s + k_t) / c²,   ζ(s) = ζ √(1 + k_t/s) = ζ c γ / s
//! τ(ℓ) = τ(0) cosh(γℓ) − ζ(s) ω(0) sinh(γℓ)
//! ω(ℓ) = ω(0) cosh(γℓ) − τ(0) sinh(γℓ) / ζ(s)
//! ```
//!
//! The map has determinant 1, so its inverse carries the bottom state up:
//!
//! ```text
//! τ(0) = cosh(γℓ) τ(ℓ) + P ω(ℓ),   P = ζ(s) sinh(γℓ) = J ρ ℓ (s + k_t) shc(γℓ)
//! ω(0) = Q τ(ℓ) + cosh(γℓ) ω(ℓ),   Q = sinh(γℓ) / ζ(s) = s ℓ shc(γℓ) / (J G)
//! ```
//!
//! with shc(z) = sinh(z)/z. Written with cosh and shc, both even in γ, the coefficients
//! do not depend on the branch of the square root and stay finite at s = 0 (where
//! ζ(s) is infinite): P → k_t J ρ ℓ, Q → 0.
//!
//! Starting at the bit, off bottom, with τ(L) = 0 and ω(L) = 1, and chaining the
//! sections bottom-up gives at the top
//!
//! * the driving-point impedance Z_in(s) = τ(0)/ω(0) \[N m s/rad\]; its peaks are the
//!   modes of the string clamped at the top (ω(0) = 0) and free at the bit, its dips
//!   the free-free modes (τ(0) = 0). Paper Fig. 8 plots 20 log₁₀|Z_in(j2πf)| and its
//!   phase; the first peak is the fundamental frequency, t_fp = 1/f₁ (eq. 35);
//! * the bit-to-top speed ratio ω(L)/ω(0) = 1/ω(0);
//! * with the top drive, I_TD s ω(0) = τ_m − τ(0), and the PI controller
//!   τ_m = C (ω_SP − ω(0)), C = k_p + k_i/s (eqs. 7-10), the closed loop
//!
//! ```text
//! ω(0)/ω_SP = C / (I_TD s + C + Z_in) = (k_p s + k_i) / (I_TD s² + k_p s + k_i + s Z_in).
//! ```
//!
//! With Z-Torque's impedance feedback, τ_m = C (ω_SP − ω(0) − Z BP τ(0)) with the
//! band-pass BP(s) = s t_hp / ((1 + s t_hp)(1 + s t_lp)), the closed loop is
//! C / (I_TD s + C + Z_in + C Z BP Z_in).
//!
//! The reflection coefficient of a torsional wave arriving at the top drive: the top
//! drive and its controller load the string with τ(0) = −Z_td ω(0) for a wave coming
//! up (ω_SP = 0),
//!
//! ```text
//! Z_td(s) = (I_TD s + C) / (1 + C Z BP),   R(f) = |(Z_td − ζ) / (Z_td + ζ)|,  s = j2πf
//! ```
//!
//! with ζ the impedance of the top section: R = 1 reflects the whole wave (a stiff
//! speed controller), R = 0 absorbs it. For the plain PI (Z = 0) Z_td = C̄ =
//! k_p + k_i/s + I_TD s; the soft-speed tuning makes C̄(j2πf_c) = k_p.
//!
//! The controller is taken as continuous: its 100 Hz sampling and the setpoint filter
//! are left out.

use crate::model::Model;
use crate::string::DrillString;
use crate::top_drive::Controller;
use serde::Serialize;
use std::f64::consts::TAU;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number, just what the transfer matrices need.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// re + j im.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    /// A real number.
    pub const fn real(re: f64) -> Self {
        Self { re, im: 0.0 }
    }
    /// |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// arg z in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
    /// 20 log₁₀ |z| \[dB\].
    pub fn db(self) -> f64 {
        20.0 * self.abs().log10()
    }
    /// arg z in degrees.
    pub fn phase_deg(self) -> f64 {
        self.arg().to_degrees()
    }
    /// Principal square root.
    pub fn sqrt(self) -> Self {
        let r = self.abs();
        if r == 0.0 {
            return Self::default();
        }
        let re = ((r + self.re) / 2.0).sqrt();
        let im = ((r - self.re) / 2.0).sqrt().copysign(self.im);
        Self { re, im }
    }
    /// cosh z.
    pub fn cosh(self) -> Self {
        Self::new(
            self.re.cosh() * self.im.cos(),
            self.re.sinh() * self.im.sin(),
        )
    }
    /// sinh z.
    pub fn sinh(self) -> Self {
        Self::new(
            self.re.sinh() * self.im.cos(),
            self.re.cosh() * self.im.sin(),
        )
    }
    /// sinh(z)/z, 1 at z = 0 (Taylor series near 0).
    pub fn sinhc(self) -> Self {
        if self.abs() < 0.1 {
            let z2 = self * self;
            // 1 + z²/3! + z⁴/5! + z⁶/7! + z⁸/9!, Horner; next term < 3e-18.
            let mut acc = Complex::real(1.0 / 362_880.0);
            for c in [1.0 / 5040.0, 1.0 / 120.0, 1.0 / 6.0, 1.0] {
                acc = acc * z2 + Complex::real(c);
            }
            acc
        } else {
            self.sinh() / self
        }
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}
impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}
impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl Mul<f64> for Complex {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self::new(self.re * k, self.im * k)
    }
}
impl Div for Complex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        // Smith's algorithm: no overflow for large |o|.
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Self::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Self::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}
impl Neg for Complex {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.re, -self.im)
    }
}

/// One section as the transfer chain sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Link {
    length_m: f64,
    wave_speed_m_s: f64,
    /// J ρ \[kg m²/m\].
    inertia_per_m: f64,
    /// J G \[N m²/rad\].
    stiffness: f64,
}

/// The frequency response of one model's string and top drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Sections from the bit up.
    links: Vec<Link>,
    damping_per_s: f64,
    top_drive_inertia_kg_m2: f64,
    kp_nm_s_per_rad: f64,
    ki_nm_per_rad: f64,
    /// Z-Torque's feedback (Z, t_hp, t_lp), if any.
    feedback: Option<(f64, f64, f64)>,
    /// ζ of the top section [N m s/rad].
    top_impedance: f64,
    /// Polar inertia lumped at the bit (`[bha]`) \[kg m²\], 0 without.
    bit_inertia_kg_m2: f64,
}

/// The response at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponsePoint {
    /// Frequency f \[Hz\]; s = j 2π f.
    pub frequency_hz: f64,
    /// Driving-point impedance Z_in = τ(0)/ω(0) \[N m s/rad\].
    pub impedance: Complex,
    /// Bit-to-top speed ratio ω(L)/ω(0).
    pub bit_to_top: Complex,
    /// Closed loop with top drive and PI controller, ω(0)/ω_SP.
    pub closed_loop: Complex,
    /// Reflection coefficient |R| of a wave arriving at the top drive.
    pub reflection: f64,
}

/// A resonance (peak of |Z_in|) or anti-resonance (dip).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extremum {
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// Period 1/f \[s\].
    pub period_s: f64,
    /// 20 log₁₀|Z_in| there \[dB re 1 N m s/rad\].
    pub magnitude_db: f64,
}

/// A frequency sweep with its extrema located.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Points in increasing frequency: the regular grid with the refined extrema
    /// merged in, so a plot shows the true peaks.
    pub points: Vec<ResponsePoint>,
    /// Peaks of |Z_in|: modes clamped at the top, free at the bit.
    pub resonances: Vec<Extremum>,
    /// Dips of |Z_in|: free-free modes.
    pub anti_resonances: Vec<Extremum>,
}

/// Which extremum of |Z_in| to look for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Peak,
    Dip,
}

impl Kind {
    /// Whether the middle of three neighbouring magnitudes is a peak or a dip.
    fn of(a: f64, b: f64, c: f64) -> Option<Self> {
        if b > a && b >= c {
            Some(Kind::Peak)
        } else if b < a && b <= c {
            Some(Kind::Dip)
        } else {
            None
        }
    }
    /// The quantity to maximise.
    fn score(self, z: Complex) -> f64 {
        match self {
            Kind::Peak => z.abs(),
            Kind::Dip => -z.abs(),
        }
    }
}

impl Response {
    /// The response of `model`'s string (with its k_t) and top drive.
    pub fn new(model: &Model) -> Self {
        let td = &model.top_drive;
        let feedback = match td.controller {
            Controller::ZTorque(z) => Some((z.gain_rad_per_nm_s, z.highpass_s, z.lowpass_s)),
            Controller::Pi | Controller::SoftSpeed { .. } => None,
        };
        Self {
            top_drive_inertia_kg_m2: td.inertia_kg_m2,
            kp_nm_s_per_rad: td.kp_nm_s_per_rad,
            ki_nm_per_rad: td.ki_nm_per_rad,
            feedback,
            bit_inertia_kg_m2: model
                .axial()
                .and_then(|a| a.bha())
                .map_or(0.0, |b| b.inertia_kg_m2()),
            ..Self::of_string(&model.string, model.friction.viscous_damping_per_s())
        }
    }

    /// The response of a string alone with damping rate `damping_per_s`, the top drive
    /// without inertia or controller: enough for [`Response::impedance`] and the
    /// resonances (the controllers' tuning needs them before the top drive exists).
    pub fn of_string(string: &DrillString, damping_per_s: f64) -> Self {
        let links = string
            .sections()
            .iter()
            .rev()
            .map(|s| Link {
                length_m: s.length_m,
                wave_speed_m_s: s.wave_speed_m_s(),
                inertia_per_m: s.inertia_per_m(),
                stiffness: s.torsional_stiffness(),
            })
            .collect();
        Self {
            links,
            damping_per_s,
            top_drive_inertia_kg_m2: 0.0,
            kp_nm_s_per_rad: 0.0,
            ki_nm_per_rad: 0.0,
            feedback: None,
            top_impedance: string.sections()[0].impedance(),
            bit_inertia_kg_m2: 0.0,
        }
    }

    /// Z-Torque's band-pass BP(s) times Z, or 0 without impedance feedback.
    fn feedback_at(&self, s: Complex) -> Complex {
        match self.feedback {
            None => Complex::default(),
            Some((z, t_hp, t_lp)) => {
                let one = Complex::real(1.0);
                s * (z * t_hp) / ((one + s * t_hp) * (one + s * t_lp))
            }
        }
    }

    /// The reflection coefficient |R(f)| = |(Z_td − ζ)/(Z_td + ζ)| of a wave arriving
    /// at the top drive, with Z_td = (I_TD s + C)/(1 + C Z BP) (module docs). 1 at
    /// f = 0, where the integral action clamps the speed.
    pub fn reflection(&self, frequency_hz: f64) -> f64 {
        let s = Complex::new(0.0, TAU * frequency_hz);
        // Z_td = N / D with both multiplied by s: N = I s² + k_p s + k_i,
        // D = s + (k_p s + k_i) Z BP.
        let c = s * self.kp_nm_s_per_rad + Complex::real(self.ki_nm_per_rad);
        let n = s * s * self.top_drive_inertia_kg_m2 + c;
        let d = s + c * self.feedback_at(s);
        let zd = d * self.top_impedance;
        let r = ((n - zd) / (n + zd)).abs();
        if r.is_finite() { r } else { 1.0 }
    }

    /// The frequency of least reflection in (0, `max_frequency_hz`] and |R| there:
    /// a scan at `points` frequencies refined by golden-section search.
    pub fn least_reflection(&self, max_frequency_hz: f64, points: usize) -> (f64, f64) {
        let n = points.max(3);
        let grid: Vec<f64> = (1..=n)
            .map(|i| max_frequency_hz * i as f64 / n as f64)
            .collect();
        let (mut best, mut r_best) = (grid[0], self.reflection(grid[0]));
        let mut k_best = 0;
        for (k, &f) in grid.iter().enumerate() {
            let r = self.reflection(f);
            if r < r_best {
                (best, r_best, k_best) = (f, r, k);
            }
        }
        let lo = if k_best == 0 { 0.0 } else { grid[k_best - 1] };
        let hi = grid[(k_best + 1).min(n - 1)];
        let (mut a, mut b) = (lo, hi);
        const INV_PHI: f64 = 0.618_033_988_749_894_8;
        while b - a > 1e-10 * b.max(1e-3) {
            let x1 = b - INV_PHI * (b - a);
            let x2 = a + INV_PHI * (b - a);
            if self.reflection(x1) < self.reflection(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        let f = 0.5 * (a + b);
        let r = self.reflection(f);
        if r < r_best { (f, r) } else { (best, r_best) }
    }

    /// One-way travel time of a torsional wave from top to bit, Σ ℓ/c \[s\].
    pub fn travel_time_s(&self) -> f64 {
        self.links
            .iter()
            .map(|l| l.length_m / l.wave_speed_m_s)
            .sum()
    }

    /// The quarter-wave frequency 1/(4 Σ ℓ/c) \[Hz\]: the first resonance of a string of
    /// one impedance; a scale for the sweeps.
    pub fn quarter_wave_hz(&self) -> f64 {
        0.25 / self.travel_time_s()
    }

    /// (τ(0), ω(0)) at the top for ω(L) = 1 and τ(L) = 0, or τ(L) = I s with an
    /// inertia I lumped at the bit (the torque that turns it), at Laplace variable `s`.
    fn top_state(&self, s: Complex) -> (Complex, Complex) {
        let kt = self.damping_per_s;
        let mut tau = s * self.bit_inertia_kg_m2;
        let mut omega = Complex::real(1.0);
        for l in &self.links {
            let gamma = (s * (s + Complex::real(kt))).sqrt() * (1.0 / l.wave_speed_m_s);
            let gl = gamma * l.length_m;
            let ch = gl.cosh();
            let shc = gl.sinhc();
            let p = (s + Complex::real(kt)) * shc * (l.inertia_per_m * l.length_m);
            let q = s * shc * (l.length_m / l.stiffness);
            (tau, omega) = (ch * tau + p * omega, q * tau + ch * omega);
        }
        (tau, omega)
    }

    /// Driving-point impedance Z_in(j 2π f) = τ(0)/ω(0) \[N m s/rad\].
    pub fn impedance(&self, frequency_hz: f64) -> Complex {
        let (tau, omega) = self.top_state(Complex::new(0.0, TAU * frequency_hz));
        tau / omega
    }

    /// Everything at one frequency.
    pub fn at(&self, frequency_hz: f64) -> ResponsePoint {
        let s = Complex::new(0.0, TAU * frequency_hz);
        let (tau, omega) = self.top_state(s);
        let z = tau / omega;
        let num = s * self.kp_nm_s_per_rad + Complex::real(self.ki_nm_per_rad);
        let mut den = s * s * self.top_drive_inertia_kg_m2 + num + s * z;
        if self.feedback.is_some() {
            den = den + num * self.feedback_at(s) * z;
        }
        ResponsePoint {
            frequency_hz,
            impedance: z,
            bit_to_top: Complex::real(1.0) / omega,
            closed_loop: num / den,
            reflection: self.reflection(frequency_hz),
        }
    }

    /// A grid step \[Hz\] fine enough to resolve every peak: a tenth of the half-power
    /// width k_t/(2π) of a mode with decay rate k_t/2, and at most 1/200 of the
    /// quarter-wave frequency.
    pub fn resolving_step_hz(&self) -> f64 {
        let scale = self.quarter_wave_hz() / 200.0;
        let width = self.damping_per_s / TAU;
        if width > 0.0 {
            (width / 10.0).min(scale)
        } else {
            scale
        }
    }

    /// Points of a sweep to `max_frequency_hz` at the step that resolves every peak
    /// (what [`Response::sweep`] takes without `points`), as a number: it may be too
    /// many to allocate, which callers check first.
    pub fn default_points(&self, max_frequency_hz: f64) -> f64 {
        (max_frequency_hz / self.resolving_step_hz()).ceil() + 1.0
    }

    /// Sweep 0..`max_frequency_hz` on `points` evenly spaced frequencies (at least 3;
    /// `None`: a step of [`Response::resolving_step_hz`]), locating every interior
    /// peak and dip of |Z_in| and refining it by golden-section search.
    pub fn sweep(&self, max_frequency_hz: f64, points: Option<usize>) -> Sweep {
        let n = points
            .unwrap_or_else(|| self.default_points(max_frequency_hz) as usize)
            .max(3);
        let grid: Vec<f64> = (0..n)
            .map(|i| max_frequency_hz * i as f64 / (n - 1) as f64)
            .collect();
        let mut points: Vec<ResponsePoint> = grid.iter().map(|&f| self.at(f)).collect();
        let mut resonances = vec![];
        let mut anti_resonances = vec![];
        for i in 1..n - 1 {
            let [a, b, c] = [-1, 0, 1].map(|d| points[(i as isize + d) as usize].impedance.abs());
            let Some(kind) = Kind::of(a, b, c) else {
                continue;
            };
            let e = self.refine(kind, grid[i - 1], grid[i + 1]);
            match kind {
                Kind::Peak => resonances.push(e),
                Kind::Dip => anti_resonances.push(e),
            }
        }
        points.extend(
            resonances
                .iter()
                .chain(&anti_resonances)
                .map(|e| self.at(e.frequency_hz)),
        );
        points.sort_by(|p, q| p.frequency_hz.total_cmp(&q.frequency_hz));
        Sweep {
            points,
            resonances,
            anti_resonances,
        }
    }

    /// The first resonance of the string clamped at the top and free at the bit: the
    /// lowest peak of |Z_in| \[Hz\], found by scanning up from 0 at
    /// [`Response::resolving_step_hz`] and refining. `None` if there is none below
    /// 100 quarter-wave frequencies (a string damped past its first mode).
    pub fn first_resonance_hz(&self) -> Option<f64> {
        let step = self.resolving_step_hz();
        let limit = 100.0 * self.quarter_wave_hz();
        let mut f = [0.0, step, 2.0 * step];
        let mut z = f.map(|f| self.impedance(f).abs());
        while f[1] < limit {
            if Kind::of(z[0], z[1], z[2]) == Some(Kind::Peak) {
                return Some(self.refine(Kind::Peak, f[0], f[2]).frequency_hz);
            }
            f = [f[1], f[2], f[2] + step];
            z = [z[1], z[2], self.impedance(f[2]).abs()];
        }
        None
    }

    /// Golden-section search for the extremum of |Z_in| bracketed by \[a, b\].
    fn refine(&self, kind: Kind, mut a: f64, mut b: f64) -> Extremum {
        const INV_PHI: f64 = 0.618_033_988_749_894_8;
        let score = |f: f64| kind.score(self.impedance(f));
        let mut x1 = b - INV_PHI * (b - a);
        let mut x2 = a + INV_PHI * (b - a);
        let (mut s1, mut s2) = (score(x1), score(x2));
        while b - a > 1e-10 * b.max(1e-3) {
            if s1 > s2 {
                (b, x2, s2) = (x2, x1, s1);
                x1 = b - INV_PHI * (b - a);
                s1 = score(x1);
            } else {
                (a, x1, s1) = (x1, x2, s2);
                x2 = a + INV_PHI * (b - a);
                s2 = score(x2);
            }
        }
        let f = 0.5 * (a + b);
        Extremum {
            frequency_hz: f,
            period_s: 1.0 / f,
            magnitude_db: self.impedance(f).db(),
        }
    }
}
