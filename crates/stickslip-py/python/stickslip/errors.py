"""The exceptions of stickslip.

Every error the libraries report becomes one of these, with the message the command
line prints after ``error:`` (file, line, key, the value and what is allowed) and the
parts of that message as attributes, so that a notebook can react to them:

``file``
    the file the problem is in (a case file, a survey or record CSV), or ``None``;
``line``
    the line in that file (1-based, as text), or ``None``;
``key``
    the case key path (``"friction.dynamic_ratio"``, ``"string[1].id_m"``), or the
    name of the Python argument, or ``None``.
"""

from __future__ import annotations

from typing import Optional


class StickslipError(Exception):
    """Base class of every stickslip error."""

    file: Optional[str] = None
    line: Optional[str] = None
    key: Optional[str] = None

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


class CaseError(StickslipError, ValueError):
    """A case that cannot be used: not TOML, an unknown or missing key, a value out of
    range, an impossible string or well, a bad override or survey file."""


class OptionError(StickslipError, ValueError):
    """A Python argument out of range (a sweep's values, a frequency, a record's
    columns); ``key`` names the argument."""


class ResourceError(StickslipError, MemoryError):
    """A run (or sweep) refused before it starts because its estimate exceeds the
    memory or time limit; the message gives the figures and how to go on."""


class FitError(StickslipError, ValueError):
    """A record that cannot be fitted (too short, no start-up, bad windows)."""


class StickslipIOError(StickslipError, OSError):
    """A file that cannot be read or written."""


__all__ = [
    "StickslipError",
    "CaseError",
    "OptionError",
    "ResourceError",
    "FitError",
    "StickslipIOError",
]
