"""Type stubs of the native module (src/lib.rs); the Python API is in case.py."""

from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

class NativeCase:
    """A case read and validated (the native side of stickslip.Case)."""

    @staticmethod
    def load(path: str, sets: List[str]) -> "NativeCase": ...
    @staticmethod
    def load_text(name: str, text: str, sets: List[str]) -> "NativeCase": ...
    @property
    def title(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def sets(self) -> List[str]: ...
    def spec_json(self) -> str: ...
    def estimate(self) -> Tuple[int, float, float, float]: ...
    def simulate(
        self,
        max_memory_bytes: float,
        memory_source: str,
        max_time_s: float,
        progress: Optional[Callable[[float], Any]] = None,
    ) -> Dict[str, Any]: ...
    def analyze_json(self) -> str: ...
    def bode(self, max_frequency_hz: float, points: Optional[int] = None) -> Dict[str, Any]: ...

def metrics_json(
    time_s: List[float],
    top_drive_speed_rpm: List[float],
    motor_torque_nm: List[float],
    surface_torque_nm: List[float],
    bit_speed_rpm: List[float],
) -> str: ...
def machine_memory_bytes() -> Optional[float]: ...
def limits(max_memory: Optional[float], max_hours: float) -> Tuple[float, str, float]: ...

DEFAULT_MAX_HOURS: float
def version() -> str: ...
def read_record(
    path: str,
    time_column: str,
    speed_column: str,
    speed_unit: Optional[str],
    torque_column: str,
    torque_unit: Optional[str],
    bit_speed_column: Optional[str] = None,
    window_s: Optional[Tuple[float, float]] = None,
) -> Tuple[List[float], List[float], List[float], Optional[List[float]]]: ...
def fit(
    case: NativeCase,
    time_s: List[float],
    speed_rpm: List[float],
    torque_nm: List[float],
    bit_speed_rpm: Optional[List[float]],
    drive: str,
    fit_locked_torque: bool,
    bounds: Optional[Dict[str, Tuple[float, float]]],
    starts: Optional[int],
    smoothing_s: float,
    jobs: Optional[int],
    tracking_bandwidth_rad_s: float,
    refits: int,
    max_memory_bytes: float,
    memory_source: str,
    max_time_s: float,
) -> str: ...

def scan(
    case: NativeCase,
    path: str,
    depth_column: Optional[str],
    drive: str,
    starts: Optional[int],
    jobs: Optional[int],
    refits: int,
    max_memory_bytes: float,
    memory_source: str,
    max_time_s: float,
) -> str: ...

class NativePlan:
    """A sweep's plan (the native side of stickslip.sweep)."""

    def __init__(
        self, path: str, text: Optional[str], sets: List[str], vary: List[Tuple[str, List[str]]]
    ) -> None: ...
    def __len__(self) -> int: ...
    def header(self) -> List[str]: ...
    def fingerprint(self) -> str: ...
    def values(self, index: int) -> List[str]: ...
    def shard(self, index: int, count: int) -> List[int]: ...
    def check(
        self,
        runs: List[int],
        parallel: int,
        max_memory_bytes: float,
        memory_source: str,
        max_time_s: float,
    ) -> None: ...
    def run(self, runs: List[int], jobs: Optional[int] = None) -> List[Tuple[int, str, List[Any]]]: ...
