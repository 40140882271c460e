"""Sweeps: a case run over a grid of key values (a stability map), as ``stickslip
sweep``, into the rows of its ``sweep.csv``.

    result = stickslip.sweep(case, vary={"friction.dynamic_ratio": np.linspace(0.5, 1, 6),
                                         "top_drive.controller": ["pi", "soft-speed"]})
    result.to_dataframe()
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _stickslip
from .case import DEFAULT_MAX_HOURS, Case, _count, _limits, _pandas, toml_value
from .errors import OptionError

#: ``vary=``: case keys and their values: a list (numbers, words), a numpy array, or
#: one ``"START:STOP:N"`` / ``"V1,V2"`` text as the command line's ``--vary`` takes.
Varied = Mapping[str, Any]


def _value_text(key: str, v: Any) -> str:
    """A varied value as the text of ``--vary``: a word as it is (not quoted), a
    finite number or a boolean as :func:`toml_value` writes it."""
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, str):
        return v
    if isinstance(v, float) and not math.isfinite(v):
        err = OptionError(f"vary {key}: {v!r}: the values must be finite")
        err.key = key
        raise err
    if not isinstance(v, (bool, int, float)):
        err = OptionError(f"vary {key}: {v!r} ({type(v).__name__}): numbers or words")
        err.key = key
        raise err
    return toml_value(v)


def vary_texts(vary: Varied) -> List[Tuple[str, List[str]]]:
    """``vary=`` as the ``(key, value texts)`` pairs of the native plan, in order (the
    first key varies slowest)."""
    if not isinstance(vary, Mapping) or not vary:
        raise OptionError(f"vary: {vary!r}: a dict of case keys and their values")
    out = []
    for key, values in vary.items():
        if isinstance(values, str):
            out.append((key, [values]))
            continue
        if isinstance(values, np.ndarray):
            values = values.tolist()
        if not isinstance(values, Iterable):
            values = [values]
        out.append((key, [_value_text(key, v) for v in values]))
    return out


def plan(case: Case, vary: Varied) -> "_stickslip.NativePlan":
    """The native plan of a sweep of ``case`` (its file, or text, and overrides)."""
    kind, where, text, sets = case._source
    return _stickslip.NativePlan(where, text if kind == "text" else None, sets, vary_texts(vary))


class Sweep:
    """The rows of a sweep, in run order.

    ``header``
        the column names of ``sweep.csv``: ``run``, the varied keys, ``status``, the
        paper's estimates, the observed metrics, ``wall_time_s``, ``error``;
    ``rows``
        one dict per run, numbers as ``float`` (``None`` where ``sweep.csv`` is
        empty), ``stick_slip`` as ``bool``, words as ``str``;
    ``lines``
        the rows as ``sweep.csv`` prints them.
    """

    def __init__(self, header: Sequence[str], rows: Iterable[Tuple[int, str, list]]) -> None:
        self.header: List[str] = list(header)
        rows = sorted(rows, key=lambda r: r[0])
        self.runs: List[int] = [r[0] for r in rows]
        self.lines: List[str] = [r[1] for r in rows]
        self.rows: List[Dict[str, Any]] = [dict(zip(self.header, r[2])) for r in rows]

    def __len__(self) -> int:
        return len(self.rows)

    def csv(self) -> str:
        """The table as ``sweep.csv`` holds it (rows in run order)."""
        return ",".join(self.header) + "\n" + "".join(line + "\n" for line in self.lines)

    def to_dataframe(self):
        """The rows as a pandas DataFrame (needs pandas)."""
        pd = _pandas("Sweep.to_dataframe", "the rows are in Sweep.rows as dicts")
        return pd.DataFrame(self.rows, columns=self.header)

    def __repr__(self) -> str:
        failed = sum(r["status"] != "ok" for r in self.rows)
        return f"<Sweep of {len(self)} runs, {failed} failed>"


def sweep(
    case: Case,
    vary: Varied,
    *,
    runs: Optional[Sequence[int]] = None,
    shard: Optional[Tuple[int, int]] = None,
    jobs: Optional[int] = None,
    max_memory: Optional[float] = None,
    max_hours: float = DEFAULT_MAX_HOURS,
) -> Sweep:
    """Run ``case`` over the Cartesian product of the ``vary`` values (the first key
    varies slowest), ``jobs`` runs at a time (default: the cores), the GIL released.

    Each run is the case with those keys set, simulated, and its trend's metrics over
    the second half with the paper's predictions: one row of ``sweep.csv``. ``runs``
    (indices into the product) or ``shard=(i, n)`` (as ``--shard i/n``) does only some
    of them. The sweep is refused with :class:`~stickslip.errors.ResourceError` when
    its estimate exceeds ``max_memory`` (for the runs at once) or ``max_hours``."""
    p = plan(case, vary)
    if runs is not None and shard is not None:
        raise OptionError("runs= and shard= together: give one")
    if shard is not None:
        todo = p.shard(int(shard[0]), int(shard[1]))
    elif runs is not None:
        todo = [int(i) for i in runs]
    else:
        todo = list(range(len(p)))
    if jobs is not None:
        jobs = _count("jobs", jobs)
    parallel = jobs or os.cpu_count() or 1
    memory, source, time_s = _limits(max_memory, max_hours)
    p.check(todo, parallel, memory, source, time_s)
    return Sweep(p.header(), p.run(todo, jobs))
