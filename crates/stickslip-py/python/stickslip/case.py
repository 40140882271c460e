"""Cases and runs: :class:`Case` reads and validates a case file, :class:`Run` holds
what a simulation produced.

A case is the same TOML file the command line reads (``docs/case-format.md``), and
``set=`` takes the same overrides as ``stickslip simulate --set KEY=VALUE``::

    case = Case.from_toml("examples/well-a.toml", set={"friction.dynamic_ratio": 0.5})
    run = case.simulate()
    run.trend["motor_torque_nm"]          # numpy array, the column of trend.csv
    run.to_dataframe()                     # pandas, when installed
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np

from . import _stickslip
from .errors import OptionError

#: A ``set=`` argument: case key paths and their values.
Overrides = Optional[Mapping[str, Any]]

PathLike = Union[str, "os.PathLike[str]"]

#: Longest estimated computing time of a run by default [h], as the command line.
DEFAULT_MAX_HOURS: float = _stickslip.DEFAULT_MAX_HOURS


class _Raw(str):
    """A value already in TOML text (an earlier ``set=``, kept as given)."""


def toml_value(value: Any) -> str:
    """A Python value as the TOML text of a ``--set`` value: numbers, booleans,
    strings (quoted), lists and dicts (inline tables), numpy scalars and arrays."""
    if isinstance(value, _Raw):
        return str(value)
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise OptionError(
        f"set: {value!r} ({type(value).__name__}): a number, boolean, string, list or dict"
    )


def override_texts(set: Overrides) -> list:
    """``set=`` as the ``KEY=VALUE`` texts of the command line's ``--set``."""
    if set is None:
        return []
    if not isinstance(set, Mapping):
        raise OptionError(f"set: {set!r}: a dict of case keys and values")
    return [f"{k}={toml_value(v)}" for k, v in set.items()]


def _pandas(method: str, instead: str) -> Any:
    """The pandas module, or an ImportError that says what ``method`` needs and
    where the data is without it (``instead``)."""
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{method} needs pandas: pip install pandas (or {instead})") from e
    return pandas


def _option(key: str, value: Any, allowed: str) -> OptionError:
    err = OptionError(f"{key} = {value!r}: {allowed}")
    err.key = key
    return err


def _positive(key: str, value: Any, allowed: str) -> float:
    """``value`` as a finite number above 0, else :class:`OptionError` naming ``key``
    (a string or None was a TypeError or a ValueError of Python's)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise _option(key, value, allowed) from None
    if isinstance(value, bool) or not (number > 0 and math.isfinite(number)):
        raise _option(key, value, allowed)
    return number


def _count(key: str, value: Any, least: int = 1) -> int:
    """``value`` as a whole number of at least ``least``, else :class:`OptionError`
    naming ``key`` (a negative one was an OverflowError of the binding's)."""
    allowed = f"a whole number of at least {least}"
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise _option(key, value, allowed)
    if value < least:
        raise _option(key, value, allowed)
    return int(value)


def _limits(max_memory: Optional[float], max_hours: float) -> tuple:
    """(memory bytes, where that limit comes from, seconds) of ``max_memory`` and
    ``max_hours``, the defaults the command line has (``stickslip::resources::Limits``)."""
    memory = None
    if max_memory is not None:
        memory = _positive("max_memory", max_memory, "a number of bytes above 0")
    hours = _positive("max_hours", max_hours, "a number of hours above 0")
    return _stickslip.limits(memory, hours)


class Case:
    """A validated case: a well, a string, friction, a top drive, a bit and the
    simulation settings. Build it with :meth:`from_toml` or :meth:`from_text`; it does
    not change (use :meth:`with_set` for a variant)."""

    def __init__(self, native: "_stickslip.NativeCase", source: tuple) -> None:
        self._native = native
        # (kind, where, text, sets) to rebuild it: in another process, with more sets.
        self._source = source

    @classmethod
    def from_toml(cls, path: PathLike, set: Overrides = None) -> "Case":
        """Read the case file at ``path``; ``set`` overrides keys of it, e.g.
        ``{"friction.dynamic_ratio": 0.5, "top_drive.controller": "soft-speed"}``.
        Raises :class:`~stickslip.errors.CaseError` naming the file, line and key."""
        sets = override_texts(set)
        path = os.fspath(path)
        return cls(_stickslip.NativeCase.load(path, sets), ("file", path, None, sets))

    @classmethod
    def from_text(cls, text: str, name: str = "case.toml", set: Overrides = None) -> "Case":
        """A case from its TOML text; ``name`` names it in messages (a survey file it
        names is read from beside ``name``)."""
        sets = override_texts(set)
        return cls(
            _stickslip.NativeCase.load_text(name, text, sets), ("text", name, text, sets)
        )

    def with_set(self, set: Overrides) -> "Case":
        """This case with more overrides (later ones win)."""
        kind, where, text, sets = self._source
        more = sets + override_texts(set)
        if kind == "file":
            return Case(_stickslip.NativeCase.load(where, more), (kind, where, None, more))
        return Case(_stickslip.NativeCase.load_text(where, text, more), (kind, where, text, more))

    def __reduce__(self):
        # Rebuilt from the file (or text) and the overrides, so that a case can be sent
        # to another process (multiprocessing, Dask): the file must be readable there.
        kind, where, text, sets = self._source
        if kind == "file":
            return (Case.from_toml, (where, _as_dict(sets)))
        return (Case.from_text, (text, where, _as_dict(sets)))

    @property
    def title(self) -> str:
        """The case's title."""
        return self._native.title

    @property
    def path(self) -> str:
        """The case file (or the name given to :meth:`from_text`)."""
        return self._native.path

    @property
    def overrides(self) -> list:
        """The overrides applied, as the command line's ``KEY=VALUE`` texts."""
        return list(self._native.sets)

    @property
    def spec(self) -> Dict[str, Any]:
        """The case as resolved (overrides applied, a survey file read in), as nested
        dicts in the case file's keys."""
        return json.loads(self._native.spec_json())

    def estimate(self) -> Dict[str, float]:
        """What a run of this case is estimated to need, before it runs: ``cells``,
        ``steps``, ``memory_bytes``, ``time_s`` (at 3e8 cell-updates per second)."""
        cells, steps, memory, time_s = self._native.estimate()
        return {"cells": cells, "steps": steps, "memory_bytes": memory, "time_s": time_s}

    def simulate(
        self,
        *,
        max_memory: Optional[float] = None,
        max_hours: float = DEFAULT_MAX_HOURS,
        progress: Optional[Callable[[float], None]] = None,
    ) -> "Run":
        """Run the case (the GIL released, so threads run cases side by side).

        ``max_memory`` [bytes, default half of this machine's memory] and
        ``max_hours`` [default 24] bound the run: a case whose estimate exceeds them
        is refused with :class:`~stickslip.errors.ResourceError` before anything is
        allocated. ``progress`` is called about 200 times a run with the fraction
        done. An exception it raises, and Ctrl-C (``KeyboardInterrupt``, looked for as
        often), stop the run there and are raised."""
        memory, source, time_s = _limits(max_memory, max_hours)
        out = self._native.simulate(memory, source, time_s, progress)
        return Run(self, out)

    def analyze(self) -> Dict[str, Any]:
        """The paper's analysis of the limit cycle without running: break-off torque
        (eq. 33), predicted period (eq. 35) and amplitude (eq. 39), regime, warnings;
        the ``analysis`` of ``stickslip simulate``'s summary.json."""
        return json.loads(self._native.analyze_json())

    def bode(self, max_frequency_hz: float = 2.0, points: Optional[int] = None) -> Dict[str, Any]:
        """The frequency response of the string and top drive up to
        ``max_frequency_hz`` (as ``stickslip bode``): arrays ``frequency_hz``,
        ``impedance_db``, ``impedance_phase_deg``, ``bit_to_top_db``,
        ``bit_to_top_phase_deg``, ``closed_loop_db``, ``closed_loop_phase_deg``,
        ``reflection``; lists ``resonances`` and ``anti_resonances`` (dicts of
        ``frequency_hz``, ``period_s``, ``magnitude_db``); ``travel_time_s``."""
        points = None if points is None else _count("points", points)
        out = dict(self._native.bode(float(max_frequency_hz), points))
        out["resonances"] = json.loads(out.pop("resonances_json"))
        out["anti_resonances"] = json.loads(out.pop("anti_resonances_json"))
        return out

    def __repr__(self) -> str:
        sets = f", set={_as_dict(self.overrides)!r}" if self.overrides else ""
        return f"Case.from_toml({self.path!r}{sets})  # {self.title}"


def _as_dict(sets: list) -> dict:
    """``KEY=VALUE`` texts back to a ``set=`` dict of TOML texts (kept as given)."""
    return {k: _Raw(v) for k, v in (s.split("=", 1) for s in sets)}


class Run:
    """What a simulation produced.

    ``trend``
        dict of numpy arrays, the columns of ``trend.csv``: ``time_s``,
        ``top_drive_speed_rpm``, ``motor_torque_nm``, ``surface_torque_nm``,
        ``bit_speed_rpm``, and with the axial model on (``[hoist]``)
        ``bit_axial_speed_m_s``, ``hook_load_n``, ``weight_on_bit_n``,
        ``torque_on_bit_nm``, ``depth_of_cut_m``, ``block_speed_m_s``;
    ``setpoint_rpm``
        the top drive's setpoint at the trend times;
    ``overview``
        for a run longer than the trend buffers (2**20 rows), a thinned whole-run
        trend for plots; else ``None``;
    ``profiles``
        depth profiles at the snapshot times: ``time_s`` (n), ``md_m`` (cells),
        ``torque_nm`` and ``speed_rpm`` (n × cells), ``break_off_nm`` (cells);
    ``stats``
        cells, time step, steps, largest Courant number, trend rows;
    ``metrics``
        the limit cycle measured over the trend's second half (period, torque
        extremes, stuck fraction, severity; ``None`` when the trend is too short), as
        in summary.json.
    """

    def __init__(self, case: Case, out: Mapping[str, Any]) -> None:
        self.case = case
        self.trend: Dict[str, np.ndarray] = dict(out["trend"])
        self.overview: Optional[Dict[str, np.ndarray]] = (
            None if out["overview"] is None else dict(out["overview"])
        )
        self.setpoint_rpm: np.ndarray = out["setpoint_rpm"]
        self.profiles: Dict[str, np.ndarray] = dict(out["profiles"])
        self.stats: Dict[str, Any] = dict(out["stats"])
        m = out["metrics_json"]
        self.metrics: Optional[Dict[str, Any]] = None if m is None else json.loads(m)

    @property
    def time_s(self) -> np.ndarray:
        """Trend times [s]."""
        return self.trend["time_s"]

    def to_dataframe(self):
        """The trend as a pandas DataFrame indexed by ``time_s`` (needs pandas)."""
        pd = _pandas("Run.to_dataframe", "the trend is in Run.trend as numpy arrays")
        frame = pd.DataFrame(self.trend)
        frame["setpoint_rpm"] = self.setpoint_rpm
        return frame.set_index("time_s")

    def __repr__(self) -> str:
        n = len(self.time_s)
        end = self.time_s[-1] if n else 0.0
        return f"<Run of {self.case.title!r}: {n} trend rows to {end:.2f} s>"


def metrics(trend: Mapping[str, Any]) -> Dict[str, Any]:
    """The limit-cycle metrics (as :attr:`Run.metrics`) of any trend given in the
    columns and units of ``trend.csv``: a dict of arrays, or a pandas DataFrame (with
    ``time_s`` as a column or as its index)."""
    if hasattr(trend, "reset_index") and "time_s" not in getattr(trend, "columns", []):
        trend = trend.reset_index()
    cols = ["time_s", "top_drive_speed_rpm", "motor_torque_nm", "surface_torque_nm",
            "bit_speed_rpm"]
    missing = [c for c in cols if c not in trend]
    if missing:
        err = OptionError(f"trend: missing the columns {', '.join(missing)} (need {', '.join(cols)})")
        err.key = missing[0]
        raise err
    arrays = [np.asarray(trend[c], dtype=float).tolist() for c in cols]
    return json.loads(_stickslip.metrics_json(*arrays))
