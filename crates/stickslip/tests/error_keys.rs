//! Every validation error names its key as data ([`ModelError::key`]): a bad case per
//! error, the key it must name, and the start of its message (the key in words).

use stickslip::spec::{BitSpec, BitStateSpec, ControllerSpec, SoftSpeedSpec};
use stickslip::{Case, CaseSpec, ModelError, samples};

/// `edit` applied to Well A; the error must name `key` and its message start with
/// `message`.
fn check(what: &str, edit: impl FnOnce(&mut CaseSpec), key: &str, message: &str) -> Option<String> {
    let mut spec = samples::well_a();
    edit(&mut spec);
    let error = match Case::new(&spec) {
        Ok(_) => return Some(format!("{what}: accepted")),
        Err(e) => e,
    };
    let named = error.key().map(ToString::to_string);
    let text = error.to_string();
    if named.as_deref() != Some(key) {
        Some(format!("{what}: names {named:?}, not {key}: `{text}`"))
    } else if !text.starts_with(message) {
        Some(format!("{what}: `{text}` does not start with `{message}`"))
    } else {
        None
    }
}

/// A bad case: what it is, how to spoil the reference case, the key and the start of
/// the message it must give.
type BadCase = (
    &'static str,
    Box<dyn FnOnce(&mut CaseSpec)>,
    &'static str,
    &'static str,
);

#[test]
fn every_validation_error_names_its_key() {
    let cases: Vec<BadCase> = vec![
        (
            "id above od",
            Box::new(|s| s.string[1].id_m = Some(0.3)),
            "string[1].id_m",
            "string[1] (BHA (length-averaged)): id_m = 0.3 must be smaller than od_m",
        ),
        (
            "negative id",
            Box::new(|s| s.string[0].id_m = Some(-0.1)),
            "string[0].id_m",
            "string[0].id_m = -0.1: must be 0 or more",
        ),
        (
            "no id",
            Box::new(|s| s.string[0].id_m = None),
            "string[0].id_m",
            "string[0] (drill pipe): no id_m",
        ),
        (
            "od not finite",
            Box::new(|s| s.string[0].od_m = f64::NAN),
            "string[0].od_m",
            "string[0].od_m = NaN: must be a finite number",
        ),
        (
            "no sections",
            Box::new(|s| s.string.clear()),
            "string",
            "string: at least one section is needed",
        ),
        (
            "two open lengths",
            Box::new(|s| s.string[1].length_m = None),
            "string[1].length_m",
            "string[1] (BHA (length-averaged)): only one section may omit length_m",
        ),
        (
            "zero length",
            Box::new(|s| s.string[1].length_m = Some(0.0)),
            "string[1].length_m",
            "string[1].length_m = 0: must be greater than 0",
        ),
        (
            "string longer than the hole",
            Box::new(|s| s.string[1].length_m = Some(3000.0)),
            "string",
            "string: the sections with a length add up to 3000 m",
        ),
        (
            "lengths that do not add up",
            Box::new(|s| {
                s.string[0].length_m = Some(100.0);
            }),
            "string",
            "string: the section lengths add up to",
        ),
        (
            "friction ratio above 1",
            Box::new(|s| s.friction.dynamic_ratio = 1.5),
            "friction.dynamic_ratio",
            "friction.dynamic_ratio = 1.5: must lie in [0, 1]",
        ),
        (
            "negative damping",
            Box::new(|s| s.friction.viscous_damping_per_s = -1.0),
            "friction.viscous_damping_per_s",
            "friction.viscous_damping_per_s = -1: must be 0 or more",
        ),
        (
            "threshold speed 0",
            Box::new(|s| s.friction.threshold_speed_rad_s = 0.0),
            "friction.threshold_speed_rad_s",
            "friction.threshold_speed_rad_s = 0: must be greater than 0",
        ),
        (
            "survey inclination",
            Box::new(|s| s.well.survey[3][1] = 190.0),
            "well.survey[3]",
            "well.survey row 3, inclination = 190: must lie in [0, 180]",
        ),
        (
            "survey depth not finite",
            Box::new(|s| s.well.survey[2][0] = f64::INFINITY),
            "well.survey[2]",
            "well.survey row 2, measured depth = inf: must be a finite number",
        ),
        (
            "survey backwards",
            Box::new(|s| s.well.survey[2][0] = 10.0),
            "well.survey[2]",
            "well.survey row 2: measured depth 10 m is not greater than the row before",
        ),
        (
            "survey not from surface",
            Box::new(|s| s.well.survey[0][0] = 5.0),
            "well.survey[0]",
            "well.survey row 0: the first station must be at measured depth 0 m",
        ),
        (
            "survey of one station",
            Box::new(|s| s.well.survey.truncate(1)),
            "well.survey",
            "well.survey: at least 2 stations are needed, got 1",
        ),
        (
            "no survey at all",
            Box::new(|s| s.well.survey.clear()),
            "well.survey",
            "well.survey: no survey: give `survey` (rows [MD m, inclination deg, azimuth deg]",
        ),
        (
            "bit below the survey",
            Box::new(|s| s.well.bit_depth_m = 9000.0),
            "well.bit_depth_m",
            "well.bit_depth_m = 9000 m is deeper than the last survey station",
        ),
        (
            "courant above 1",
            Box::new(|s| s.simulation.courant = 1.5),
            "simulation.courant",
            "simulation.courant = 1.5: must lie in (0, 1]",
        ),
        (
            "one cell for two sections",
            Box::new(|s| s.simulation.cells = 1),
            "simulation.cells",
            "simulation.cells = 1: must be at least 2",
        ),
        (
            "output period not a multiple",
            Box::new(|s| s.simulation.output_period_s = 0.015),
            "simulation.output_period_s",
            "simulation.output_period_s = 0.015 s: must be a whole multiple",
        ),
        (
            "output period longer than the run",
            Box::new(|s| s.simulation.output_period_s = 100.0),
            "simulation.output_period_s",
            "simulation.output_period_s = 100 s: must not be longer",
        ),
        (
            "run shorter than a sample",
            Box::new(|s| s.simulation.duration_s = 0.001),
            "simulation.duration_s",
            "simulation.duration_s = 0.001 s: must be at least one controller period",
        ),
        (
            "snapshot after the run",
            Box::new(|s| s.simulation.profile_times_s = vec![1.0, 100.0]),
            "simulation.profile_times_s[1]",
            "simulation.profile_times_s[1] = 100 s: must lie in [0, 60]",
        ),
        (
            "locked torque above 1",
            Box::new(|s| s.initial.locked_torque_fraction = 2.0),
            "initial.locked_torque_fraction",
            "initial.locked_torque_fraction = 2: must lie in [-1, 1]",
        ),
        (
            "schedule backwards",
            Box::new(|s| {
                s.top_drive.setpoint_rpm = None;
                s.top_drive.setpoint_schedule = Some(vec![[0.0, 0.0], [5.0, 60.0], [4.0, 60.0]]);
            }),
            "top_drive.setpoint_schedule",
            "top_drive.setpoint_schedule: row 2: time 4 s is not after the row before",
        ),
        (
            "schedule time negative",
            Box::new(|s| {
                s.top_drive.setpoint_rpm = None;
                s.top_drive.setpoint_schedule = Some(vec![[0.0, 0.0], [-5.0, 60.0]]);
            }),
            "top_drive.setpoint_schedule[1]",
            "top_drive.setpoint_schedule row 1, time = -5: must be 0 or more",
        ),
        (
            "no setpoint",
            Box::new(|s| s.top_drive.setpoint_rpm = None),
            "top_drive",
            "top_drive: no setpoint",
        ),
        (
            "inertia 0",
            Box::new(|s| s.top_drive.inertia_kg_m2 = 0.0),
            "top_drive.inertia_kg_m2",
            "top_drive.inertia_kg_m2 = 0: must be greater than 0",
        ),
        (
            "soft-speed table with the PI",
            Box::new(|s| s.top_drive.soft_speed = Some(SoftSpeedSpec::default())),
            "top_drive.soft_speed",
            "top_drive.soft_speed is given but top_drive.controller = \"pi\"",
        ),
        (
            "soft-speed gain negative",
            Box::new(|s| {
                s.top_drive.controller = ControllerSpec::SoftSpeed;
                s.top_drive.soft_speed = Some(SoftSpeedSpec {
                    kp_nm_s_per_rad: Some(-1.0),
                    ..SoftSpeedSpec::default()
                });
            }),
            "top_drive.soft_speed.kp_nm_s_per_rad",
            "top_drive.soft_speed.kp_nm_s_per_rad = -1: must be 0 or more",
        ),
        (
            "bit key off bottom",
            Box::new(|s| s.bit.radius_m = Some(0.1)),
            "bit.radius_m",
            "bit.radius_m is given but bit.state is \"off-bottom\"",
        ),
        (
            "bit on bottom without its weight",
            Box::new(|s| {
                s.bit = BitSpec {
                    state: BitStateSpec::OnBottom,
                    ..BitSpec::default()
                }
            }),
            "bit.weight_on_bit_n",
            "bit.weight_on_bit_n is required with bit.state = \"on-bottom\"",
        ),
        (
            "bit weakening too fast",
            Box::new(|s| {
                s.bit = BitSpec {
                    state: BitStateSpec::OnBottom,
                    weight_on_bit_n: Some(100e3),
                    radius_m: Some(0.108),
                    static_coefficient: Some(0.6),
                    dynamic_coefficient: Some(0.4),
                    decay_speed_rad_s: Some(1e-3),
                }
            }),
            "bit.decay_speed_rad_s",
            "bit.decay_speed_rad_s = 0.001 rad/s: the bit friction would weaken",
        ),
        (
            "mud denser than steel",
            Box::new(|s| s.well.mud_density_kg_m3 = Some(9000.0)),
            "well.mud_density_kg_m3",
            "well.mud_density_kg_m3 = 9000 must be smaller than string[0].density_kg_m3",
        ),
    ];
    let n = cases.len();
    let failures: Vec<String> = cases
        .into_iter()
        .filter_map(|(what, edit, key, message)| check(what, edit, key, message))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(n >= 30, "{n} cases");
}

/// The errors of a run, not of a key, name none.
#[test]
fn run_errors_name_no_key() {
    let e = ModelError::NonFiniteState {
        time_s: 1.0,
        depth_m: 2.0,
    };
    assert_eq!(e.key(), None);
}

/// The validated ways to change a model refuse what the case file would refuse,
/// naming the same keys, and change only what they are given.
#[test]
fn validated_changes_refuse_bad_values_with_their_keys() {
    use stickslip::top_drive::{Drive, Setpoint, Tracking};
    let case = Case::new(&samples::well_a()).unwrap();
    let friction = case.model.friction().clone();
    let changed = friction.with_coefficients(0.4, 0.6, 2.0).unwrap();
    assert_eq!(
        (
            changed.static_coefficient(),
            changed.dynamic_ratio(),
            changed.threshold_speed_rad_s()
        ),
        (0.4, 0.6, 2.0)
    );
    assert_eq!(
        changed.viscous_damping_per_s(),
        friction.viscous_damping_per_s()
    );
    let key = |e: ModelError| e.key().map(ToString::to_string);
    let bad = [
        (
            friction.with_coefficients(-0.1, 0.6, 1.0),
            "friction.static_coefficient",
        ),
        (
            friction.with_coefficients(0.3, 1.2, 1.0),
            "friction.dynamic_ratio",
        ),
        (
            friction.with_coefficients(0.3, 0.6, 0.0),
            "friction.threshold_speed_rad_s",
        ),
    ];
    for (result, expected) in bad {
        assert_eq!(key(result.unwrap_err()).as_deref(), Some(expected));
    }
    let top = case.model.top_drive();
    let rows = vec![(0.0, 0.0), (1.0, 2.0), (1.0, 3.0)];
    let e = top
        .with_prescribed_speed(Setpoint::Schedule(rows))
        .unwrap_err();
    assert_eq!(key(e).as_deref(), Some("top_drive.prescribed_speed"));
    let rows = vec![(0.0, 0.0), (1.0, f64::NAN)];
    let e = top
        .with_prescribed_speed(Setpoint::Schedule(rows))
        .unwrap_err();
    assert_eq!(key(e).as_deref(), Some("top_drive.prescribed_speed[1]"));
    let ok = top.with_prescribed_speed(Setpoint::Constant(1.0)).unwrap();
    assert_eq!(*ok.drive(), Drive::PrescribedSpeed(Setpoint::Constant(1.0)));
    let tracking = |torque: Vec<(f64, f64)>, bandwidth_rad_s: f64| Tracking {
        speed: Setpoint::Constant(1.0),
        torque: Setpoint::Schedule(torque),
        bandwidth_rad_s,
    };
    let good = vec![(0.0, 0.0), (1.0, 2.0)];
    for (t, expected) in [
        (
            tracking(vec![(0.0, 0.0), (1.0, f64::INFINITY)], 3.0),
            "top_drive.tracked_torque[1]",
        ),
        (
            tracking(good.clone(), 0.0),
            "top_drive.tracking_bandwidth_rad_s",
        ),
        (
            Tracking {
                speed: Setpoint::Schedule(vec![(0.0, 0.0), (1.0, f64::NAN)]),
                ..tracking(good.clone(), 3.0)
            },
            "top_drive.tracked_speed[1]",
        ),
    ] {
        let e = top.with_tracked_speed(t).unwrap_err();
        assert_eq!(key(e).as_deref(), Some(expected));
    }
    let ok = top.with_tracked_speed(tracking(good.clone(), 3.0)).unwrap();
    assert_eq!(*ok.drive(), Drive::TrackedSpeed(tracking(good, 3.0)));
}
