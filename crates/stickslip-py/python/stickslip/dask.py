"""Sweeps on a Dask cluster (``dask.distributed``).

    from dask.distributed import Client
    import stickslip, stickslip.dask
    client = Client("tcp://scheduler:8786")          # or Client(LocalCluster(...))
    result = stickslip.dask.sweep(client, case, vary={"friction.dynamic_ratio": [0.5, 0.7]})

The runs are split into tasks of ``runs_per_task`` runs; each task rebuilds the case
and the plan on its worker (the case file must be readable there: a shared file
system) and returns its rows, which are gathered into the same :class:`Sweep` as
:func:`stickslip.sweep` makes. Every worker needs the package installed.
"""

from __future__ import annotations

import math
from typing import Any, List, Optional, Sequence, Tuple

from .case import DEFAULT_MAX_HOURS, Case, _limits
from .errors import OptionError
from .sweep import Sweep, Varied, plan


def _run_task(case: Case, vary: Varied, runs: Sequence[int]) -> List[Tuple[int, str, list]]:
    """One task on a worker: its runs, one at a time (Dask runs the tasks in parallel)."""
    return plan(case, vary).run(list(runs), 1)


def sweep(
    client: Any,
    case: Case,
    vary: Varied,
    *,
    runs: Optional[Sequence[int]] = None,
    runs_per_task: Optional[int] = None,
    max_memory: Optional[float] = None,
    max_hours: float = DEFAULT_MAX_HOURS,
) -> Sweep:
    """Run the sweep of ``case`` over ``vary`` (as :func:`stickslip.sweep`) on the
    workers of the Dask ``client``. ``runs_per_task`` defaults to about four tasks per
    worker thread. The whole sweep is checked against ``max_memory`` (per worker
    machine: the runs at once on its threads) and ``max_hours`` before any task is
    sent."""
    p = plan(case, vary)
    todo = list(range(len(p))) if runs is None else [int(i) for i in runs]
    threads = sum(client.nthreads().values()) or 1
    memory, source, time_s = _limits(max_memory, max_hours)
    p.check(todo, threads, memory, source, time_s)
    if runs_per_task is None:
        runs_per_task = max(1, math.ceil(len(todo) / (4 * threads)))
    if runs_per_task < 1:
        err = OptionError(f"runs_per_task = {runs_per_task}: at least 1")
        err.key = "runs_per_task"
        raise err
    chunks = [todo[i:i + runs_per_task] for i in range(0, len(todo), runs_per_task)]
    futures = client.map(_run_task, [case] * len(chunks), [vary] * len(chunks), chunks,
                         pure=False)
    rows = [row for part in client.gather(futures) for row in part]
    return Sweep(p.header(), rows)
