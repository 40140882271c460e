//! Unit conversions, for the edges only: inside, everything is SI (rad/s, N m, N,
//! m). Case files carry the unit in the key name (`setpoint_rpm`); records and
//! reports in rpm and kN m convert here.

/// rad/s in one revolution per minute: ω [rad/s] = n [rpm] × `RPM`.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;

/// Units in one kilo-unit: N in a kN, N m in a kN m.
pub const KILO: f64 = 1e3;

/// N m in one foot-pound-force.
pub const FOOT_POUND_NM: f64 = 1.355_817_948_331_400_4;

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
    }
}
