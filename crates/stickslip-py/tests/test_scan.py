"""The scan from Python finds the example log's start-ups, fits the friction each was
simulated with, and gives the command line's startups.csv to the digit."""

import pytest

import stickslip
from conftest import EXAMPLES, run_cli

LOG = EXAMPLES / "rig-log.csv"
CASE = EXAMPLES / "well-b-reference.toml"
# The truth of the example log's four start-ups (its header; docs/sweep-and-fit.md).
DEPTHS = [1800.0, 2200.0, 2600.0, 3000.0]
MU = [0.25, 0.30, 0.35, 0.40]
RATIO = [0.70, 0.65, 0.60, 0.55]


@pytest.fixture(scope="module")
def scanned():
    return stickslip.scan(stickslip.Case.from_toml(CASE), LOG, jobs=2)


def test_the_scan_finds_the_start_ups_and_their_friction(scanned):
    assert (scanned.candidates, scanned.accepted, len(scanned.fitted)) == (5, 4, 4)
    assert scanned.log_rows == 8405
    for row, depth, mu, ratio in zip(scanned.fitted, DEPTHS, MU, RATIO):
        assert row["bit_depth_m"] == pytest.approx(depth, abs=0.5)
        # Within 0.7 % on every start-up (2026-12-25); 2 % leaves room, and a wrong
        # depth (the friction of a neighbour) is 15-20 % off.
        assert row["static_coefficient"] == pytest.approx(mu, rel=0.02), row
        assert row["dynamic_ratio"] == pytest.approx(ratio, rel=0.02), row
    drilling = scanned.rows[4]
    assert drilling["status"] == "rejected" and drilling["static_coefficient"] is None
    assert "on-bottom" in drilling["reason"] and "hook-load" in drilling["reason"]
    frame = scanned.to_dataframe()
    assert list(frame["status"]) == ["fitted"] * 4 + ["rejected"]
    assert frame["static_coefficient"].dtype == "float64"
    assert frame["static_coefficient"].isna().tolist() == [False] * 4 + [True]
    assert list(frame["not_pinned"])[0] == "" and frame["startup"].dtype == "int64"


def test_the_scan_equals_the_command_line(scanned, cli, tmp_path):
    out = tmp_path / "scan"
    run_cli(cli, "scan", str(CASE), "--data", str(LOG), "--out", str(out), "--no-plots",
            "--jobs", "2")
    assert scanned.csv == (out / "startups.csv").read_text()


def test_a_log_without_the_depth_column_named_is_an_option_error(tmp_path):
    case = stickslip.Case.from_toml(CASE)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.scan(case, LOG, depth_column="DEPTH_NOT_THERE")
    assert e.value.key == "depth_column" and "DEPTH_NOT_THERE" in str(e.value)
    assert e.value.file == str(LOG)
    with pytest.raises(stickslip.ResourceError) as e:
        stickslip.scan(case, LOG, max_memory=1e5)
    assert "reading this log" in str(e.value) and "max_memory=" in str(e.value)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.scan(case, LOG, refits=-1)
    assert e.value.key == "refits"
