"""Friction along the well from a rig log of hours (``stickslip scan``).

    result = stickslip.scan(case, "rig-log.csv")
    result.rows             # one dict per start-up found, as startups.csv
    result.fitted           # the fitted ones
    result.to_dataframe()   # a pandas DataFrame, a row per start-up (needs pandas)
"""

from __future__ import annotations

import csv
import io
import json
import os
import warnings
from typing import Any, Dict, List, Optional, Union

from . import _stickslip
from .case import DEFAULT_MAX_HOURS, Case, _count, _limits, _pandas

#: The columns of ``startups.csv`` that are text; every other one is a number (or
#: ``None`` where the file has an empty cell).
TEXT_COLUMNS = ("status", "at_bound", "not_pinned", "reason")


def _cell(name: str, text: str) -> Any:
    if name in TEXT_COLUMNS:
        return text
    if text == "":
        return None
    return int(text) if name in ("startup", "simulations") else float(text)


class ScanResult:
    """What a scan found: :func:`scan` returns one (it is not made by hand).

    ``rows``
        one dict per rotational start-up from rest found in the log, in log order,
        with the columns of the command line's ``startups.csv``: ``startup``,
        ``status`` (``fitted``, ``failed`` or ``rejected``), ``rise_time_s``,
        ``start_time_s``, ``end_time_s``, ``setpoint_rpm``, ``bit_depth_m``, the
        estimates (``static_coefficient``, ``dynamic_ratio``,
        ``threshold_speed_rad_s``) each with ``_se``, ``_spread`` and
        ``_refit_uncertainty``, ``at_bound`` and ``not_pinned`` (the parameters'
        names, ``;``-separated), ``rms_error_nm``, ``compared_until_s``,
        ``simulations`` and ``reason`` (why one was rejected or failed); numbers are
        ``None`` where the file's cell is empty;
    ``fitted``
        the rows whose status is ``fitted``;
    ``log_rows``, ``candidates``, ``accepted``
        the log's rows, the start-ups found and those accepted for a fit;
    ``csv``
        the text of ``startups.csv``.
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.csv: str = raw["startups_csv"]
        reader = csv.reader(io.StringIO(self.csv))
        header = next(reader)
        self.rows: List[Dict[str, Any]] = [
            {name: _cell(name, cell) for name, cell in zip(header, line)} for line in reader
        ]
        self.fitted: List[Dict[str, Any]] = [r for r in self.rows if r["status"] == "fitted"]
        self.log_rows: int = raw["log_rows"]
        self.candidates: int = raw["candidates"]
        self.accepted: int = raw["accepted"]

    def to_dataframe(self) -> Any:
        """Every row, rejected and failed ones too, as a pandas DataFrame with the
        columns of ``startups.csv`` and a plain index (needs pandas). The number
        columns are float64 with NaN where a cell is empty (``simulations`` of a
        rejected start-up, for one), ``startup`` is int64, and the text columns hold
        ``""`` where empty."""
        pd = _pandas("ScanResult.to_dataframe", "the rows are in ScanResult.rows as dicts")
        frame = pd.read_csv(io.StringIO(self.csv), dtype={c: str for c in TEXT_COLUMNS})
        for column in TEXT_COLUMNS:
            frame[column] = frame[column].fillna("")
        return frame

    def __repr__(self) -> str:
        return (
            f"<ScanResult {self.candidates} start-ups found, {self.accepted} accepted, "
            f"{len(self.fitted)} fitted>"
        )


def scan(
    case: Case,
    log: Union[str, "os.PathLike[str]"],
    *,
    depth_column: Optional[str] = None,
    drive: str = "tracked-speed",
    starts: Optional[int] = None,
    jobs: Optional[int] = None,
    refits: int = 0,
    max_memory: Optional[float] = None,
    max_hours: float = DEFAULT_MAX_HOURS,
) -> ScanResult:
    """Find every rotational start-up from rest with the bit off bottom in the rig
    log at ``log``, and fit the friction of ``case`` to each at its bit depth, as
    ``stickslip scan`` does (without writing files). Returns a :class:`ScanResult`:
    a row per start-up found, with the columns of ``startups.csv``.

    The log is a CSV under stickslip's names or the rig mnemonics (TIME, RPMA/SRPM,
    TQA/STOR, DBTM, DMEA, BPOS, HKLA, with their units in the header or a units row),
    or a time-indexed LAS 2.0 file. Its bit depth is the column ``depth_column``
    (default ``bit_depth_m`` and its mnemonics); without one, every start-up is
    fitted at the case's bit depth, with a warning. Start-ups with the bit on bottom,
    the string moving axially or the hook load swinging are rejected with the
    reason.

    The fits run on ``jobs`` threads (default: the cores), the GIL released, with
    ``drive``, ``starts`` and ``refits`` as :func:`fit`'s. ``max_memory`` [bytes] and
    ``max_hours`` bound the log's reading and the fits' planned work: beyond them the
    scan is refused with :class:`~stickslip.errors.ResourceError` before it starts.
    """
    memory, source, time_s = _limits(max_memory, max_hours)
    raw = json.loads(
        _stickslip.scan(
            case._native, os.fspath(log), depth_column, drive,
            None if starts is None else int(starts),
            None if jobs is None else _count("jobs", jobs), int(refits),
            memory, source, time_s,
        )
    )
    if raw.get("warning"):
        warnings.warn(raw["warning"])
    return ScanResult(raw)
