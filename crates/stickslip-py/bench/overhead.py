"""What a Python call adds to a run: the reference case (Well B, 1000 cells, 60 s)
through `stickslip.Case.from_toml(...).simulate()` against the time loop alone (the
run's own `wall_time_s` from the command line's summary.json) and against the whole
`stickslip simulate --no-plots` process. Median of N runs of each, interleaved.

    python crates/stickslip-py/bench/overhead.py [N]      (from the repository root,
                                                         the package installed, the
                                                         CLI built with cargo build --release)
"""

import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import stickslip

ROOT = pathlib.Path(__file__).resolve().parents[3]
CASE = ROOT / "examples" / "well-b-reference.toml"
CLI = ROOT / "target" / "release" / "stickslip"


def main(n: int) -> None:
    python, process, loop = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(n):
            t0 = time.perf_counter()
            case = stickslip.Case.from_toml(CASE)
            run = case.simulate()
            python.append(time.perf_counter() - t0)
            assert len(run.time_s) == 6001

            out = pathlib.Path(tmp) / f"run{i}"
            t0 = time.perf_counter()
            subprocess.run([str(CLI), "simulate", str(CASE), "--out", str(out), "--no-plots",
                            "--quiet"], check=True)
            process.append(time.perf_counter() - t0)
            loop.append(json.loads((out / "summary.json").read_text())["run"]["wall_time_s"])
    med = {k: statistics.median(v) for k, v in
           {"python": python, "process": process, "loop": loop}.items()}
    print(f"median of {n}: time loop {med['loop'] * 1e3:.1f} ms; "
          f"`stickslip simulate --no-plots` process {med['process'] * 1e3:.1f} ms "
          f"({(med['process'] - med['loop']) * 1e3:.1f} ms outside the loop); "
          f"Python load + simulate {med['python'] * 1e3:.1f} ms "
          f"({(med['python'] / med['loop'] - 1) * 100:+.1f} % on the loop, "
          f"{(med['python'] / med['process'] - 1) * 100:+.1f} % on the process)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)
