"""Errors become typed exceptions carrying the file, line and key of the command
line's message; nothing is run for a refused case."""

import pytest

import stickslip
from stickslip import errors
from conftest import EXAMPLES

WELL_A = EXAMPLES / "well-a.toml"


def write(tmp_path, text, name="case.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_value_out_of_range_in_the_file_names_file_line_and_key(tmp_path):
    text = WELL_A.read_text()
    assert "dynamic_ratio = " in text
    lines = text.splitlines()
    i = next(n for n, l in enumerate(lines) if l.strip().startswith("dynamic_ratio"))
    lines[i] = "dynamic_ratio = 1.7"
    path = write(tmp_path, "\n".join(lines) + "\n")
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(path)
    err = e.value
    assert isinstance(err, ValueError) and isinstance(err, stickslip.StickslipError)
    assert err.file == str(path)
    assert err.line == str(i + 1)
    assert err.key == "friction.dynamic_ratio"
    assert "1.7" in str(err) and "[0, 1]" in str(err)


def test_an_unknown_key_is_named_with_its_line(tmp_path):
    text = WELL_A.read_text().replace("[friction]", "[friction]\nstatic_coeficient = 0.3", 1)
    path = write(tmp_path, text)
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(path)
    assert e.value.key is not None and "static_coeficient" in e.value.key
    assert e.value.line is not None
    assert "unknown key" in str(e.value)


def test_a_bad_override_names_the_key():
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(WELL_A, set={"friction.dynamic_ratio": float("nan")})
    assert e.value.key == "friction.dynamic_ratio"
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(WELL_A, set={"friction.no_such_key": 1})
    assert "no_such_key" in str(e.value)
    with pytest.raises(stickslip.OptionError):
        stickslip.Case.from_toml(WELL_A, set={"friction.dynamic_ratio": object()})
    with pytest.raises(stickslip.OptionError):
        stickslip.Case.from_toml(WELL_A, set=["friction.dynamic_ratio=0.5"])


def test_an_impossible_string_is_a_case_error(tmp_path):
    # An inner diameter larger than the outer one.
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(WELL_A, set={"string[0].id_m": 0.5})
    assert e.value.key is not None and e.value.key.startswith("string[0]")


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(stickslip.StickslipIOError) as e:
        stickslip.Case.from_toml(tmp_path / "nope.toml")
    assert isinstance(e.value, OSError)
    assert e.value.file == str(tmp_path / "nope.toml")


def test_not_toml_is_a_case_error_with_its_line(tmp_path):
    path = write(tmp_path, 'title = "x"\n[well\n')
    with pytest.raises(stickslip.CaseError) as e:
        stickslip.Case.from_toml(path)
    assert e.value.line == "2"


def test_an_absurd_run_is_refused_before_it_starts():
    case = stickslip.Case.from_toml(
        WELL_A, set={"simulation.cells": 200_000, "simulation.duration_s": 100_000.0}
    )
    with pytest.raises(stickslip.ResourceError) as e:
        case.simulate()
    msg = str(e.value)
    assert "max_hours=" in msg and "--max-hours" not in msg
    assert isinstance(e.value, MemoryError)
    with pytest.raises(stickslip.ResourceError) as e:
        stickslip.Case.from_toml(WELL_A).simulate(max_memory=1e4)
    assert "max_memory=" in str(e.value)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.Case.from_toml(WELL_A).simulate(max_hours=-1)
    assert e.value.key == "max_hours"


def test_an_absurd_fit_is_refused_before_it_starts():
    # The fit's own trials are checked: the record's 45 s (4501 rows at the
    # controller's 0.01 s), as many at once as threads, before a simulation runs.
    case = stickslip.Case.from_toml(
        EXAMPLES / "well-b-reference.toml", set={"simulation.cells": 30_000_000}
    )
    record = EXAMPLES / "well-b-startup-record.csv"
    with pytest.raises(stickslip.ResourceError) as e:
        stickslip.fit(case, record, jobs=2)
    msg = str(e.value)
    # 30 million cells exceed both limits, and the refusal names both.
    assert "1000 runs, 2 at a time" in msg and "4501 trend rows" in msg, msg
    assert "of memory" in msg and "of computing" in msg, msg
    assert "max_memory= and max_hours=" in msg and "--max-memory" not in msg
    assert e.value.file is not None and e.value.file.endswith("well-b-reference.toml")
    with pytest.raises(stickslip.ResourceError) as e:
        stickslip.fit(stickslip.Case.from_toml(EXAMPLES / "well-b-reference.toml"), record,
                      max_hours=1e-4)
    assert "max_hours=" in str(e.value)


def test_options_out_of_range():
    case = stickslip.Case.from_toml(WELL_A)
    with pytest.raises(stickslip.OptionError) as e:
        case.bode(-1.0)
    assert e.value.key == "max_frequency_hz"
    with pytest.raises(stickslip.OptionError):
        case.bode(2.0, points=2)
    with pytest.raises(stickslip.OptionError) as e:
        stickslip.metrics({"time_s": [0.0, 1.0]})
    assert e.value.key == "top_drive_speed_rpm"
    # A trend of NaN gave metrics ("no stick-slip"); one whose time goes back was told
    # its window held 0 rows.
    n = 100
    good = {c: [0.0] * n for c in ("top_drive_speed_rpm", "motor_torque_nm",
                                   "surface_torque_nm", "bit_speed_rpm")}
    good["time_s"] = [0.01 * k for k in range(n)]
    for column, values, said in [
        ("motor_torque_nm", [float("nan")] * n, "row 0 is NaN: every value must be a finite"),
        ("time_s", [0.0] * n, "row 1 at 0 s is not after row 0 at 0 s: times must increase"),
        ("time_s", [1e308 * k for k in range(n)], "row 2 is inf"),
    ]:
        with pytest.raises(stickslip.OptionError) as e:
            stickslip.metrics({**good, column: values})
        assert e.value.key == column and said in str(e.value), str(e.value)


def test_numbers_of_the_wrong_kind_are_option_errors_naming_the_key():
    # They were an OverflowError (-1 into an unsigned), a TypeError or a ValueError.
    case = stickslip.Case.from_toml(WELL_A)
    for call, key in [
        (lambda: case.bode(2.0, -1), "points"),
        (lambda: case.bode(2.0, 10.5), "points"),
        (lambda: case.simulate(max_hours=None), "max_hours"),
        (lambda: case.simulate(max_memory="4G"), "max_memory"),
        (lambda: case.simulate(max_hours=True), "max_hours"),
        (lambda: stickslip.sweep(case, vary={"friction.dynamic_ratio": [0.6]}, jobs=-1),
         "jobs"),
    ]:
        with pytest.raises(stickslip.OptionError) as e:
            call()
        assert e.value.key == key, (key, str(e.value))
    # The points asked for, and the resonances and anti-resonances found between.
    assert len(case.bode(2.0, 20)["frequency_hz"]) >= 20


def test_every_exception_is_exported():
    for name in errors.__all__:
        assert getattr(stickslip, name) is getattr(errors, name)
