"""Shared fixtures: the repository, its examples, and the command line binary that
the Python results are compared with (built by scripts/test.sh)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `stickslip` binary: $STICKSLIP_BIN, else target/release/stickslip."""
    path = pathlib.Path(os.environ.get("STICKSLIP_BIN", ROOT / "target" / "release" / "stickslip"))
    if not path.is_file():
        pytest.fail(
            f"{path}: no stickslip binary; build it with `cargo build --release` "
            "(scripts/test.sh does) or set STICKSLIP_BIN"
        )
    return path


def run_cli(cli: pathlib.Path, *args: str) -> subprocess.CompletedProcess:
    """Run the command line; fail the test with its stderr if it fails."""
    done = subprocess.run([str(cli), *args], capture_output=True, text=True, cwd=ROOT)
    if done.returncode != 0:
        pytest.fail(f"stickslip {' '.join(args)} exited {done.returncode}:\n{done.stderr}")
    return done
