"""stickslip: torsional stick-slip of drill strings, from Python.

The distributed model of Aarsnes & Shor (J. Petroleum Sci. Eng. 163, 2018): the
torsional wave equation of a drill string lying on the borehole wall, Coulomb friction
along its length, a PI, soft-speed or Z-Torque top drive, and the bit off or on
bottom; the same Rust libraries as the ``stickslip`` command.

* :class:`Case` reads a case file (``Case.from_toml(path, set={...})``);
  :meth:`Case.simulate` runs it into a :class:`Run` of numpy arrays,
  :meth:`Case.analyze` gives the paper's predictions, :meth:`Case.bode` the
  frequency response.
* :func:`sweep` runs a grid of key values (a stability map) into the rows of the
  command line's ``sweep.csv``; :func:`stickslip.dask.sweep` runs it on a Dask
  cluster.
* :func:`fit` estimates the friction from a recorded start-up; :func:`scan` finds
  every start-up in a rig log of hours and fits each at its bit depth.
* Errors are the exceptions of :mod:`stickslip.errors`, carrying the file, line and
  key.

The guide is docs/python.md in the repository.
"""

from . import errors
from ._stickslip import version as _version
from .case import Case, Run, metrics
from .fit import FitResult, fit
from .scan import ScanResult, scan
from .sweep import Sweep, sweep
from .sweep import plan as sweep_plan
from .errors import (
    CaseError,
    FitError,
    OptionError,
    ResourceError,
    StickslipError,
    StickslipIOError,
)

__version__ = _version()

__all__ = [
    "Case",
    "Run",
    "metrics",
    "fit",
    "scan",
    "ScanResult",
    "sweep",
    "Sweep",
    "sweep_plan",
    "FitResult",
    "errors",
    "StickslipError",
    "CaseError",
    "OptionError",
    "ResourceError",
    "FitError",
    "StickslipIOError",
]
