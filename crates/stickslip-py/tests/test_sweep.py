"""Sweeps from Python, locally and on a Dask LocalCluster of two workers, give the
rows of `stickslip sweep` on the same grid (but for the wall time)."""

import csv
import io

import numpy as np
import pytest

import stickslip
import stickslip.dask
from conftest import EXAMPLES, run_cli

CASE = EXAMPLES / "well-a.toml"
BASE = {"simulation.cells": 100, "simulation.duration_s": 24.0}
VARY = {"friction.dynamic_ratio": [0.5, 0.7, 0.9],
        "top_drive.controller": ["pi", "soft-speed"]}


def without_wall_time(header, lines):
    """The rows keyed by run, the wall-time column (the only one that differs
    between two runs of the same case) dropped."""
    drop = header.index("wall_time_s")
    rows = {}
    for cells in csv.reader(io.StringIO("\n".join(lines))):
        rows[int(cells[0])] = cells[:drop] + cells[drop + 1:]
    return rows


@pytest.fixture(scope="module")
def cli_table(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "out"
    sets = [a for k, v in BASE.items() for a in ("--set", f"{k}={v}")]
    varies = [a for k, v in VARY.items() for a in ("--vary", f"{k}={','.join(map(str, v))}")]
    run_cli(cli, "sweep", str(CASE), "--out", str(out), "--no-plots", "--quiet", *sets, *varies)
    text = (out / "sweep.csv").read_text().splitlines()
    fingerprint = (out / "sweep.fingerprint").read_text()
    return text[0].split(","), text[1:], fingerprint


def test_the_python_sweep_equals_the_command_lines(cli_table):
    header, lines, fingerprint = cli_table
    case = stickslip.Case.from_toml(CASE, set=BASE)
    result = stickslip.sweep(case, vary=VARY, jobs=2)
    assert result.header == header
    assert len(result) == 6 and result.runs == list(range(6))
    assert without_wall_time(header, result.lines) == without_wall_time(header, lines)
    # Typed rows: the first key varies slowest; numbers are floats, flags bools.
    r = result.rows
    assert [x["friction.dynamic_ratio"] for x in r] == [0.5, 0.5, 0.7, 0.7, 0.9, 0.9]
    assert [x["top_drive.controller"] for x in r] == ["pi", "soft-speed"] * 3
    assert all(isinstance(x["stick_slip"], bool) for x in r if x["status"] == "ok")
    assert all(isinstance(x["break_off_torque_nm"], float) for x in r)
    # The same sweep's fingerprint: a CLI sweep folder resumes with this plan's rows.
    assert stickslip.sweep_plan(case, VARY).fingerprint() in fingerprint
    frame = result.to_dataframe()
    assert list(frame.columns) == header and len(frame) == 6


def test_shards_cover_every_run_once():
    case = stickslip.Case.from_toml(CASE, set=BASE)
    plan = stickslip.sweep_plan(case, VARY)
    seen = sorted(i for k in (1, 2, 3, 4) for i in plan.shard(k, 4))
    assert seen == list(range(len(plan)))
    part = stickslip.sweep(case, vary=VARY, shard=(2, 4))
    assert part.runs == plan.shard(2, 4) == [1, 5]


def test_the_dask_sweep_equals_the_command_lines(cli_table):
    distributed = pytest.importorskip("dask.distributed")
    header, lines, _ = cli_table
    case = stickslip.Case.from_toml(CASE, set=BASE)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.nthreads()) == 2
        result = stickslip.dask.sweep(client, case, VARY, runs_per_task=2)
        # Each task ran on a worker process, not here.
        workers = set(client.run(lambda: __import__("os").getpid()).values())
        assert len(workers) == 2
    assert result.header == header
    assert without_wall_time(header, result.lines) == without_wall_time(header, lines)


def test_ranges_as_the_command_line_writes_them():
    case = stickslip.Case.from_toml(CASE, set=BASE)
    a = stickslip.sweep_plan(case, {"top_drive.setpoint_rpm": "40:80:3"})
    b = stickslip.sweep_plan(case, {"top_drive.setpoint_rpm": np.array([40, 60, 80])})
    assert [a.values(i) for i in range(3)] == [["40"], ["60"], ["80"]]
    assert [b.values(i) for i in range(3)] == [["40"], ["60"], ["80"]]
    assert a.fingerprint() == b.fingerprint()


def test_bad_sweeps_are_refused_with_the_key():
    case = stickslip.Case.from_toml(CASE, set=BASE)
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.sweep(case, vary={"friction.dynamic_ratio": [0.5, 1.5]})
    assert e.value.key == "friction.dynamic_ratio"
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.sweep(case, vary={"friction.no_such_key": [1, 2]})
    assert "no_such_key" in str(e.value)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.sweep(case, vary={"friction.dynamic_ratio": [0.5, float("nan")]})
    assert e.value.key == "friction.dynamic_ratio"
    with pytest.raises(stickslip.OptionError):
        stickslip.sweep(case, vary={})
    with pytest.raises(stickslip.OptionError):
        stickslip.sweep(case, vary={"top_drive.setpoint_rpm": "1:100:1001",
                                    "friction.dynamic_ratio": "0.1:1:1000"})
    with pytest.raises(stickslip.ResourceError):
        stickslip.sweep(case, vary={"friction.dynamic_ratio": [0.5, 0.6]}, max_hours=1e-9)
