"""Python runs equal the command line's: trend.csv and summary.json of every shipped
example, the analysis, the frequency response; a case travels to another process."""

import json
import pathlib
import pickle
import threading
import time

import numpy as np
import pytest

import stickslip
from conftest import EXAMPLES, run_cli

CASES = sorted(EXAMPLES.glob("*.toml"))

# trend.csv prints speeds with 6 decimals (rpm) and torques with 3 (N m): the Python
# arrays, rounded so, equal it to half a unit in the last place (plus the float error
# of the printed decimal).
HALF_UNIT = {
    "top_drive_speed_rpm": 0.5e-6,
    "motor_torque_nm": 0.5e-3,
    "surface_torque_nm": 0.5e-3,
    "bit_speed_rpm": 0.5e-6,
}


def read_csv(path: pathlib.Path) -> dict:
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


@pytest.fixture(scope="module", params=CASES, ids=lambda p: p.stem)
def example(request, cli, tmp_path_factory):
    """An example run both ways: (case, python run, CLI trend, CLI summary)."""
    path = request.param
    out = tmp_path_factory.mktemp(path.stem) / "out"
    run_cli(cli, "simulate", str(path), "--out", str(out), "--no-plots", "--quiet")
    case = stickslip.Case.from_toml(path)
    summary = json.loads((out / "summary.json").read_text())
    return case, case.simulate(), read_csv(out / "trend.csv"), summary


def test_trend_equals_the_command_lines_trend_csv(example):
    case, run, csv, _ = example
    assert len(run.time_s) == len(csv["time_s"]) > 1000
    np.testing.assert_allclose(run.time_s, csv["time_s"], rtol=0, atol=1e-9)
    for column, half in HALF_UNIT.items():
        ours = run.trend[column]
        err = np.max(np.abs(ours - csv[column]))
        scale = np.max(np.abs(ours))
        assert err <= half * 1.001 + 1e-12 * scale, f"{column}: {err} (half unit {half})"
        assert scale > 0 or column == "bit_speed_rpm", f"{column} is all zero"
    # A coupled run ([hoist]) has the axial columns too, as trend.csv prints them.
    axial = {"bit_axial_speed_m_s": 0.5e-6, "hook_load_n": 0.05, "weight_on_bit_n": 0.05,
             "torque_on_bit_nm": 0.5e-3, "depth_of_cut_m": 0.5e-7, "block_speed_m_s": 0.5e-6}
    assert ("hook_load_n" in csv) == ("hook_load_n" in run.trend)
    for column, half in axial.items():
        if column in csv:
            err = np.max(np.abs(run.trend[column] - csv[column]))
            assert err <= half * 1.001 + 1e-12 * np.max(np.abs(csv[column])), f"{column}: {err}"


def test_metrics_and_analysis_equal_summary_json(example):
    case, run, _, summary = example
    assert run.metrics is not None
    for key in ["period_s", "period_autocorrelation_s", "motor_torque_max_nm",
                "motor_torque_min_nm", "stuck_fraction", "severity", "stick_slip"]:
        assert run.metrics[key] == summary["metrics"][key], key
    analysis = case.analyze()
    for key in ["break_off_torque_nm", "predicted_period_s", "torque_amplitude_nm", "regime"]:
        assert analysis[key] == summary["analysis"][key], key
    # The metrics of the trend, recomputed from its arrays, are the run's (to the
    # rounding of the speeds' rpm -> rad/s round trip).
    for again in (stickslip.metrics(run.trend), stickslip.metrics(run.to_dataframe())):
        for key in ["period_s", "severity", "motor_torque_amplitude_nm", "stuck_fraction"]:
            if run.metrics[key] is None:
                # No stick-slip (examples/drilling.toml): no period, no severity.
                assert again[key] is None, key
            else:
                assert again[key] == pytest.approx(run.metrics[key], rel=1e-12), key


def test_profiles_have_one_row_per_snapshot(example):
    case, run, _, _ = example
    p = run.profiles
    n, cells = p["torque_nm"].shape
    assert n == len(p["time_s"]) >= 1
    assert cells == len(p["md_m"]) == run.stats["cells"] == len(p["break_off_nm"])
    assert np.all(np.diff(p["md_m"]) > 0)
    # The static break-off torque falls from the top to the bit (friction below a
    # depth holds less string).
    assert np.all(np.diff(p["break_off_nm"]) <= 1e-9)


def test_overrides_change_the_run_as_the_command_lines_set(cli, tmp_path):
    path = EXAMPLES / "well-a.toml"
    sets = {"friction.dynamic_ratio": 0.8, "top_drive.setpoint_rpm": 80.0,
            "simulation.duration_s": 20.0}
    case = stickslip.Case.from_toml(path, set=sets)
    assert case.overrides == [f"{k}={v!r}" for k, v in sets.items()]
    out = tmp_path / "o"
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    run_cli(cli, "simulate", str(path), "--out", str(out), "--no-plots", "--quiet", *args)
    csv = read_csv(out / "trend.csv")
    run = case.simulate()
    assert run.time_s[-1] == pytest.approx(20.0)
    assert np.max(np.abs(run.trend["motor_torque_nm"] - csv["motor_torque_nm"])) <= 0.5e-3
    assert case.spec["friction"]["dynamic_ratio"] == 0.8
    # with_set stacks: the later value wins.
    again = case.with_set({"friction.dynamic_ratio": 0.6})
    assert again.spec["friction"]["dynamic_ratio"] == 0.6
    assert again.spec["top_drive"]["setpoint_rpm"] == 80.0


def test_a_case_pickles_with_its_overrides():
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml",
                                    set={"simulation.cells": 120, "top_drive.controller": "soft-speed"})
    back = pickle.loads(pickle.dumps(case))
    assert back.spec == case.spec
    assert back.overrides == case.overrides
    text = (EXAMPLES / "well-a.toml").read_text()
    from_text = stickslip.Case.from_text(text, name=str(EXAMPLES / "well-a.toml"))
    assert pickle.loads(pickle.dumps(from_text)).spec == from_text.spec


def test_bode_resonances_match_the_command_line(cli, tmp_path):
    path = EXAMPLES / "well-a.toml"
    out = tmp_path / "bode"
    run_cli(cli, "bode", str(path), "--out", str(out), "--no-plots", "--quiet")
    ours = stickslip.Case.from_toml(path).bode(2.0)
    theirs = json.loads((out / "bode.json").read_text())
    got = [r["frequency_hz"] for r in ours["resonances"]]
    want = [r["frequency_hz"] for r in theirs["resonances"]]
    assert got == want
    # The first resonance of a string clamped at the top, free at the bit, lies near
    # the quarter-wave frequency 1/(4 T) of its travel time T.
    quarter = 1.0 / (4.0 * ours["travel_time_s"])
    assert abs(got[0] / quarter - 1.0) < 0.35
    assert np.all(np.diff(ours["frequency_hz"]) > 0)
    assert np.all((ours["reflection"] >= 0) & (ours["reflection"] <= 1 + 1e-12))


def test_the_gil_is_released_during_a_run():
    """Another Python thread runs at full speed while a case simulates. It counts; its
    rate while the main thread sleeps (the GIL free) is the yardstick. Were the GIL
    held through the run, the counter could move only in the one switch interval
    (5 ms) around the call, a few per cent of a run of a few hundred ms."""
    case = stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml",
                                    set={"simulation.duration_s": 40.0})
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        def rate(during):
            n0, t0 = count[0], time.perf_counter()
            during()
            return (count[0] - n0) / (time.perf_counter() - t0)

        free = rate(lambda: time.sleep(0.3))
        simulating = rate(case.simulate)
    finally:
        stop.set()
        t.join()
    assert simulating > 0.3 * free, (simulating, free)


def test_progress_is_reported_to_the_end():
    case = stickslip.Case.from_toml(EXAMPLES / "well-a.toml", set={"simulation.duration_s": 5.0})
    seen = []
    case.simulate(progress=seen.append)
    assert len(seen) >= 10
    assert seen == sorted(seen) and 0.0 <= seen[0] and seen[-1] == pytest.approx(1.0)


def test_a_callback_that_raises_stops_the_run_and_its_exception_is_raised():
    # It was printed on each of some 200 calls, and the run went on to the end.
    case = stickslip.Case.from_toml(EXAMPLES / "well-a.toml", set={"simulation.duration_s": 5.0})
    seen = []

    def callback(done):
        seen.append(done)
        if len(seen) == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        case.simulate(progress=callback)
    assert len(seen) == 3 and seen[-1] < 0.1


def test_ctrl_c_stops_a_long_run_with_keyboard_interrupt():
    # A run of some 20 s on this machine, interrupted after 0.3 s. Before, the run went
    # on to its end, and the interrupt surfaced as a PanicException of NumPy's.
    import os
    import signal
    import threading
    import time

    case = stickslip.Case.from_toml(EXAMPLES / "well-a.toml", set={
        "simulation.duration_s": 3000.0, "simulation.cells": 4000,
        "simulation.profile_times_s": []})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            case.simulate()
    finally:
        timer.cancel()
    assert time.monotonic() - start < 5.0
