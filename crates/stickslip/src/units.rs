//! Unit conversions, for the edges only: inside, everything is SI (rad/s, N m, N,
//! m). Case files carry the unit in the key name (`setpoint_rpm`); records and
//! reports in rpm and kN m, and field units (ft, in, lbf, ppg) of records, logs and
//! case files, convert here. Each factor is given with its exact definition.

/// rad/s in one revolution per minute: ω [rad/s] = n [rpm] × `RPM`.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;

/// Units in one kilo-unit: N in a kN, N m in a kN m.
pub const KILO: f64 = 1e3;

/// Standard gravity g_n \[m/s²\] (CGPM 1901, exact): the weight of a pound or a
/// tonne in force units.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// m in one foot (international foot, 1959: exactly 0.3048 m).
pub const FOOT_M: f64 = 0.3048;

/// m in one inch (exactly 0.0254 m, a twelfth of a foot).
pub const INCH_M: f64 = 0.0254;

/// kg in one pound (avoirdupois, 1959: exactly 0.453 592 37 kg).
pub const POUND_KG: f64 = 0.453_592_37;

/// N in one pound-force: the weight of a pound under standard gravity,
/// 0.453 592 37 × 9.806 65 = 4.448 221 615 260 5 N (exact).
pub const POUND_FORCE_N: f64 = POUND_KG * STANDARD_GRAVITY;

/// N in one tonne-force (metric ton-force): the weight of 1000 kg under standard
/// gravity, 9806.65 N (exact).
pub const TONNE_FORCE_N: f64 = 1000.0 * STANDARD_GRAVITY;

/// N in one decanewton (10 N), the hook-load unit of many European rigs.
pub const DECANEWTON_N: f64 = 10.0;

/// N m in one foot-pound-force: 0.3048 m × 4.448 221 615 260 5 N
/// = 1.355 817 948 331 400 4 N m (exact).
pub const FOOT_POUND_NM: f64 = 1.355_817_948_331_400_4;

/// m³ in one US liquid gallon: 231 cubic inches, exactly 3.785 411 784 × 10⁻³ m³.
pub const US_GALLON_M3: f64 = 231.0 * INCH_M * INCH_M * INCH_M;

/// kg/m³ in one pound per US gallon (ppg, the oilfield unit of mud density):
/// 0.453 592 37 kg / 3.785 411 784 × 10⁻³ m³ = 119.826 427 316 … kg/m³.
pub const PPG_KG_M3: f64 = POUND_KG / US_GALLON_M3;

/// kg/m³ in one pound per cubic foot (pcf): 0.453 592 37 kg / 0.3048³ m³
/// = 16.018 463 373 960 … kg/m³.
pub const POUND_PER_CUBIC_FOOT_KG_M3: f64 = POUND_KG / (FOOT_M * FOOT_M * FOOT_M);

/// kg/m in one pound per foot (lb/ft, the oilfield unit of a string's weight per
/// length): 0.453 592 37 kg / 0.3048 m = 1.488 163 943 569 … kg/m.
pub const POUND_PER_FOOT_KG_M: f64 = POUND_KG / FOOT_M;

/// Pa in one pound-force per square inch (psi): 4.448 221 615 260 5 N / 0.0254² m²
/// = 6894.757 293 168 … Pa.
pub const PSI_PA: f64 = POUND_FORCE_N / (INCH_M * INCH_M);

/// A speed in rad/s as rpm.
pub fn rpm(rad_s: f64) -> f64 {
    rad_s / RPM
}

/// A speed in rpm as rad/s.
pub fn rad_s(rpm: f64) -> f64 {
    rpm * RPM
}

/// A force or torque in kilo-units (N → kN, N m → kN m).
pub fn kilo(si: f64) -> f64 {
    si / KILO
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions() {
        // 60 rpm is one revolution a second.
        assert!((rad_s(60.0) - std::f64::consts::TAU).abs() < 1e-15);
        assert!((rpm(std::f64::consts::PI) - 30.0).abs() < 1e-13);
        assert_eq!(kilo(16_500.0), 16.5);
        // 1 ft = 0.3048 m, 1 lbf = 0.45359237 kg × 9.80665 m/s².
        assert!((FOOT_POUND_NM - 0.3048 * 0.453_592_37 * 9.806_65).abs() < 1e-15);
        assert!((FOOT_POUND_NM - FOOT_M * POUND_FORCE_N).abs() < 1e-15);
        assert!((INCH_M * 12.0 - FOOT_M).abs() < 1e-16);
        // The published figures of the derived factors (NIST SP 811, appendix B.8).
        assert!((POUND_FORCE_N - 4.448_221_615_260_5).abs() < 1e-15);
        assert!((US_GALLON_M3 - 3.785_411_784e-3).abs() < 1e-18);
        assert!((PPG_KG_M3 - 119.826_427_3).abs() < 1e-7);
        assert!((POUND_PER_CUBIC_FOOT_KG_M3 - 16.018_463_37).abs() < 1e-8);
        assert!((POUND_PER_FOOT_KG_M - 1.488_163_944).abs() < 1e-9);
        assert!((PSI_PA - 6_894.757_293).abs() < 1e-6);
        assert_eq!(TONNE_FORCE_N, 9_806.65);
    }
}
