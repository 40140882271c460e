//! What drives the fitted model: the tracked-speed drive passes the record's speed
//! noise to the string only low-passed, so the error at the true friction is the
//! torque noise's floor, where the prescribed recorded speed puts it an order of
//! magnitude higher.

use stickslip_fit::synthetic::benchmark_scenarios;
use stickslip_fit::{DriveMode, ProblemSettings};

#[test]
fn the_tracked_speed_drive_puts_the_truth_at_the_noise_floor() {
    // Recovery-benchmark record #17 (Well B at 3110 m, 85 rpm; 0.3 rpm and 300 N m of
    // white noise at 100 Hz). Measured, error at the truth: tracked 91 N m (54 with
    // the speed noise left out of the record), prescribed recorded speed 2446 N m.
    let truth_error = |speed_noise: bool, drive: DriveMode| {
        let mut sc = benchmark_scenarios(18).remove(17);
        if !speed_noise {
            sc.speed_noise_rad_s = 0.0;
        }
        let settings = ProblemSettings {
            drive,
            ..ProblemSettings::default()
        };
        let problem = sc.problem(&settings).unwrap();
        problem.evaluate(&sc.truth()).unwrap().objective_nm
    };
    let floor = truth_error(false, DriveMode::TrackedSpeed);
    let tracked = truth_error(true, DriveMode::TrackedSpeed);
    let prescribed = truth_error(true, DriveMode::RecordedSpeed);
    println!(
        "error at the truth: tracked {tracked:.0} N m ({floor:.0} without speed noise), \
         prescribed recorded speed {prescribed:.0} N m"
    );
    assert!(floor < 100.0, "floor {floor}");
    assert!(tracked < 2.5 * floor, "tracked {tracked}, floor {floor}");
    assert!(prescribed > 10.0 * tracked, "prescribed {prescribed}");
}
