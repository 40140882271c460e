"""Friction from a recorded start-up (``stickslip fit``; the paper's section 5.2).

    result = stickslip.fit(case, "rig.csv", torque_column="TQ", torque_unit="kN.m")
    result.estimates        # {"static_coefficient": 0.31, "dynamic_ratio": 0.64, ...}
    fitted = result.case    # the case with the estimates set
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _stickslip
from .case import DEFAULT_MAX_HOURS, Case, _count, _limits
from .errors import OptionError

#: The columns of an in-memory record (a dict of arrays or a DataFrame).
RECORD_COLUMNS = ("time_s", "top_drive_speed_rpm", "torque_nm")


class FitResult:
    """What a fit found.

    ``estimates``
        the fitted parameters by name (``static_coefficient``, ``dynamic_ratio``,
        ``threshold_speed_rad_s``, and ``locked_torque_fraction`` when fitted);
    ``set``
        the same as case keys, for :meth:`Case.with_set`;
    ``case``
        the case with the estimates set;
    ``result``
        everything else, as in ``fit.json``: per estimate its local standard error,
        spread over the starts, bounds and whether it is at a bound; the error at the
        estimates (``best``, its ``objective_nm`` the paper's RMS torque error); the correlation; the simulations run;
        the ``drive``; ``noise_floor_nm`` (the error the record's torque noise alone
        leaves) and ``misfit`` (the error is more than 10 times it: the fit does not
        reproduce the record, and no estimate is ``pinned``); ``compared_until_s``
        (where the windows were cut because the model stops predicting the record, or
        ``None``);
    ``windows``
        the record windows compared (first cycle and a half, subsequent cycles; cut at
        ``compared_until_s`` when the fit cut them);
    ``uncertainty``
        with ``refits=N``: by name, the root mean square of the N refits' departures
        from the estimates, each refit on the record with fresh white noise of its own
        level added (the local standard errors understate the uncertainty several
        times); ``None`` without refits. ``refits`` holds them all (``values``, the
        ``noise`` added, ``simulations``), or ``None``.
    """

    def __init__(self, case: Case, raw: Mapping[str, Any]) -> None:
        self.result: Dict[str, Any] = dict(raw["result"])
        self.windows: Dict[str, Any] = dict(raw["windows"])
        keys = raw["case_keys"]
        self.estimates: Dict[str, float] = {
            e["parameter"]: e["value"] for e in self.result["estimates"]
        }
        self.set: Dict[str, float] = {keys[k]: v for k, v in self.estimates.items()}
        self.case: Case = case.with_set(self.set)
        self.refits: Optional[Dict[str, Any]] = raw.get("refits")
        if raw.get("refits_error"):
            warnings.warn(f"the refits failed, the fit has none: {raw['refits_error']}")
        self.uncertainty: Optional[Dict[str, float]] = None
        if self.refits is not None:
            names = [e["parameter"] for e in self.result["estimates"]]
            self.uncertainty = dict(zip(names, self.refits["uncertainty"]))

    def __repr__(self) -> str:
        text = ", ".join(f"{k}={v:.4g}" for k, v in self.estimates.items())
        return f"<FitResult {text}; error {self.result['best']['objective_nm']:.4g} N m>"


def _record_arrays(record: Any, read: Dict[str, Any]) -> Tuple[list, list, list, Optional[list]]:
    if isinstance(record, (str, os.PathLike)):
        return _stickslip.read_record(os.fspath(record), **read)
    if hasattr(record, "reset_index") and "time_s" not in getattr(record, "columns", []):
        record = record.reset_index()
    if not hasattr(record, "__getitem__"):
        raise OptionError(
            f"record: {type(record).__name__}: a CSV path, or a dict or DataFrame with "
            f"the columns {', '.join(RECORD_COLUMNS)} (rpm, N m) and optionally bit_speed_rpm"
        )
    missing = [c for c in RECORD_COLUMNS if c not in record]
    if missing:
        err = OptionError(
            f"record: missing the columns {', '.join(missing)} (an in-memory record has "
            f"{', '.join(RECORD_COLUMNS)} in s, rpm and N m; other units: give the CSV path "
            "with speed_unit= / torque_unit=)"
        )
        err.key = missing[0]
        raise err
    cols = [np.asarray(record[c], dtype=float).tolist() for c in RECORD_COLUMNS]
    bit = record["bit_speed_rpm"] if "bit_speed_rpm" in record else None
    return cols[0], cols[1], cols[2], None if bit is None else np.asarray(bit, float).tolist()


def fit(
    case: Case,
    record: Union[str, "os.PathLike[str]", Mapping[str, Any], Any],
    *,
    time_column: str = "time_s",
    speed_column: str = "top_drive_speed_rpm",
    speed_unit: Optional[str] = None,
    torque_column: str = "torque_nm",
    torque_unit: Optional[str] = None,
    bit_speed_column: Optional[str] = None,
    window_s: Optional[Tuple[float, float]] = None,
    drive: str = "tracked-speed",
    fit_locked_torque: bool = False,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    starts: Optional[int] = None,
    smoothing_s: float = 0.2,
    jobs: Optional[int] = None,
    tracking_bandwidth_rad_s: float = 3.0,
    refits: int = 0,
    max_memory: Optional[float] = None,
    max_hours: float = DEFAULT_MAX_HOURS,
) -> FitResult:
    """Estimate the static friction coefficient, the dynamic ratio and the threshold
    speed (and with ``fit_locked_torque`` the locked-in torque) of ``case`` from a
    recorded start-up, bit off bottom, from rest: a coarse grid, then Nelder-Mead from
    its best ``starts`` points (default 12, 8 with ``drive="recorded-speed"`` or ``"controller"``), the simulations on ``jobs`` threads (default: the
    cores), the GIL released.

    ``record`` is a CSV path (columns and units as ``stickslip fit``'s options:
    ``speed_unit`` ``rpm`` or ``rad/s``, ``torque_unit`` ``N.m``, ``kN.m`` or
    ``ft-lbf``, which win over a unit the file gives; without them the file's own,
    else rpm and N m; ``window_s`` cuts it to a record-time window), or a dict / DataFrame
    with ``time_s``, ``top_drive_speed_rpm``, ``torque_nm`` (and optionally
    ``bit_speed_rpm``). ``drive="tracked-speed"`` (the default) drives the model with
    the recorded torque held on the recorded speed by a feedback of
    ``tracking_bandwidth_rad_s`` (the speed's noise reaches the string only
    low-passed), ``"recorded-speed"`` with the recorded speed prescribed,
    ``"controller"`` with the case's controller. ``bounds`` narrows the search,
    e.g. ``{"static_coefficient": (0.2, 0.5)}``. ``refits=N`` (at most 64) refits N
    times with the record's noise added again and gives the scatter as
    ``uncertainty`` (8 give it to about a quarter). ``max_memory`` [bytes, default
    half of this machine's memory] and ``max_hours`` [default 24] bound the fit's
    planned work (``jobs`` trials at a time): a fit whose estimate exceeds them is
    refused with :class:`~stickslip.errors.ResourceError` before it starts.
    """
    memory, source, time_s = _limits(max_memory, max_hours)
    read = dict(
        time_column=time_column,
        speed_column=speed_column,
        speed_unit=speed_unit,
        torque_column=torque_column,
        torque_unit=torque_unit,
        bit_speed_column=bit_speed_column,
        window_s=None if window_s is None else (float(window_s[0]), float(window_s[1])),
    )
    t, speed, torque, bit = _record_arrays(record, read)
    raw = _stickslip.fit(
        case._native, t, speed, torque, bit, drive, fit_locked_torque,
        None if bounds is None else {k: (float(a), float(b)) for k, (a, b) in bounds.items()},
        None if starts is None else int(starts), float(smoothing_s),
        None if jobs is None else _count("jobs", jobs),
        float(tracking_bandwidth_rad_s), int(refits), memory, source, time_s,
    )
    return FitResult(case, json.loads(raw))
