"""The fit from Python finds the friction a record was simulated with, and equals the
command line's fit.json on the same record."""

import json

import numpy as np
import pytest

import stickslip
from conftest import EXAMPLES, run_cli

BASE = {"simulation.cells": 150, "simulation.duration_s": 30.0}
TRUTH = {"friction.static_coefficient": 0.35, "friction.dynamic_ratio": 0.6,
         "friction.threshold_speed_rad_s": 1.5}


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    """A start-up simulated with known friction, as the CSV a rig would give (torque
    in kN m, as a rig log often has it)."""
    truth = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set={**BASE, **TRUTH})
    t = truth.simulate().trend
    path = tmp_path_factory.mktemp("rec") / "rig.csv"
    rows = np.column_stack([t["time_s"], t["top_drive_speed_rpm"], t["motor_torque_nm"] / 1e3])
    np.savetxt(path, rows, delimiter=",", header="Time,RPM,TQ", comments="", fmt="%.6f")
    return t, path


def test_the_fit_finds_the_friction_the_record_was_made_with(record):
    trend, _ = record
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    rec = {"time_s": trend["time_s"], "top_drive_speed_rpm": trend["top_drive_speed_rpm"],
           "torque_nm": trend["motor_torque_nm"]}
    result = stickslip.fit(case, rec, drive="recorded-speed", starts=3)
    assert result.result["drive"] == "recorded-speed"
    e = result.estimates
    assert e["static_coefficient"] == pytest.approx(0.35, abs=0.005)
    assert e["dynamic_ratio"] == pytest.approx(0.6, abs=0.01)
    assert e["threshold_speed_rad_s"] == pytest.approx(1.5, abs=0.05)
    assert result.case.spec["friction"]["static_coefficient"] == e["static_coefficient"]
    assert set(result.set) == {"friction.static_coefficient", "friction.dynamic_ratio",
                               "friction.threshold_speed_rad_s"}


def test_the_default_tracked_speed_drive_replays_the_record_at_the_truth(record):
    # The record is a controller run without noise: driven by its own torque and held
    # on its speed (the default drive), the model replays it exactly at the truth.
    trend, _ = record
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    rec = {"time_s": trend["time_s"], "top_drive_speed_rpm": trend["top_drive_speed_rpm"],
           "torque_nm": trend["motor_torque_nm"]}
    result = stickslip.fit(case, rec, starts=3)
    e = result.estimates
    assert result.result["drive"] == "tracked-speed"
    assert e["static_coefficient"] == pytest.approx(0.35, abs=0.005)
    assert e["dynamic_ratio"] == pytest.approx(0.6, abs=0.01)
    with pytest.raises(stickslip.OptionError) as err:
        stickslip.fit(case, rec, drive="tracked")
    assert err.value.key == "drive" and "tracked-speed" in str(err.value)
    with pytest.raises(stickslip.FitError) as err:
        stickslip.fit(case, rec, drive="tracked-speed", tracking_bandwidth_rad_s=0.0)
    assert err.value.key == "tracking_bandwidth_rad_s" and "greater than 0" in str(err.value)


def test_the_fit_equals_the_command_lines(cli, record, tmp_path):
    _, path = record
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    ours = stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                         torque_column="TQ", torque_unit="kN.m", starts=3, jobs=2, refits=2)
    out = tmp_path / "fit"
    sets = [a for k, v in BASE.items() for a in ("--set", f"{k}={v}")]
    run_cli(cli, "fit", str(EXAMPLES / "well-b-reference.toml"), "--data", str(path),
            "--time-column", "Time", "--speed-column", "RPM", "--torque-column", "TQ",
            "--torque-unit", "kN.m", "--starts", "3", "--jobs", "2", "--refits", "2",
            "--out", str(out),
            "--quiet", *sets)
    theirs = json.loads((out / "fit.json").read_text())
    for name, value in ours.estimates.items():
        assert value == pytest.approx(theirs["estimates"][name], rel=1e-9), name
    assert ours.result["best"]["objective_nm"] == pytest.approx(
        theirs["error"]["objective_nm"], rel=1e-9)
    # The refits' uncertainty, the same on both sides.
    assert theirs["refits"]["count"] == 2 and len(ours.refits["values"]) == 2
    for name, u in ours.uncertainty.items():
        assert u > 0
        assert u == pytest.approx(theirs["refits"]["uncertainty"][name], rel=1e-9), name


def test_a_bad_record_names_the_column(record, tmp_path):
    _, path = record
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="Torque")
    assert e.value.file == str(path) and e.value.line == "1"
    assert "Torque" in str(e.value) and "torque_column=" in str(e.value)
    assert "--torque-column" not in str(e.value)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="TQ", torque_unit="kg")
    assert e.value.key == "torque_unit"
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, {"time_s": [0.0, 1.0]})
    assert e.value.key == "top_drive_speed_rpm"
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="TQ", bounds={"mu": (0.1, 0.5)})
    assert e.value.key == "bounds"
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="TQ", refits=65)
    assert e.value.key == "refits" and "at most 64" in str(e.value)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="TQ", refits=-1)
    assert e.value.key == "refits" and "from 0 to 64" in str(e.value)
    with pytest.raises(stickslip.FitError):
        # Ten seconds, stopping before the break-off: nothing to fit.
        stickslip.fit(case, path, time_column="Time", speed_column="RPM",
                      torque_column="TQ", window_s=(0.0, 3.0))


def test_a_nan_in_an_in_memory_record_is_named_by_its_column_and_row():
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    n = 200
    rec = {"time_s": [0.01 * k for k in range(n)], "top_drive_speed_rpm": [0.0] * n,
           "torque_nm": [0.0] * n}
    rec["torque_nm"][100] = float("nan")
    with pytest.raises(stickslip.FitError) as e:
        stickslip.fit(case, rec)
    assert "row 100" in str(e.value) and "its torque_nm is NaN" in str(e.value), str(e.value)


def test_a_unit_given_wins_over_the_files_as_on_the_command_line(tmp_path):
    # The header says N m; the rig's torque is in kN m. torque_unit= was ignored where
    # the file named a unit, and the fit ran on torques a thousand times too small.
    from stickslip import _stickslip

    path = tmp_path / "labelled.csv"
    path.write_text("time_s,top_drive_speed_rpm,torque_nm\n"
                    + "".join(f"{0.1 * k:.1f},40,{k}\n" for k in range(30)))
    columns = ("time_s", "top_drive_speed_rpm")
    _, _, as_labelled, _ = _stickslip.read_record(str(path), *columns, None, "torque_nm", None)
    _, speed, given, _ = _stickslip.read_record(str(path), *columns, "rad/s", "torque_nm", "kN.m")
    assert as_labelled[5] == 5.0 and given[5] == 5000.0
    assert speed[0] == pytest.approx(40 * 30 / np.pi)
    # fit() passes them on.
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml", set=BASE)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.fit(case, path, torque_unit="psi")
    assert e.value.key == "torque_unit"
