#!/usr/bin/env bash
# Every test of stickslip, Rust and Python: the README's test command.
#
#   1. cargo test --workspace --release          (the libraries, the command line)
#   2. the Python package installed from this clone into a virtual environment
#      (target/py-venv, made if missing) with pip, as a user installs it, and its
#      pytest suite (crates/stickslip-py/tests), which compares it with the command
#      line's files and runs a Dask LocalCluster.
#
# Needs: cargo, python3 (3.9 or later) with venv; pip fetches maturin, numpy, pandas,
# dask[distributed], matplotlib and pytest from PyPI on the first run.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust: cargo test --workspace --release"
cargo test --workspace --release

echo "== Python: the package into target/py-venv"
venv=target/py-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "./crates/stickslip-py[test]"
# The suite compares with the command line's own files.
cargo build --release --quiet -p stickslip-cli
echo "== Python: pytest"
# Run from outside the source tree, so that `import stickslip` is the installed
# package, not the sources.
(cd crates/stickslip-py/tests && STICKSLIP_BIN="$PWD/../../../target/release/stickslip" \
  "../../../$venv/bin/python" -m pytest -q -p no:cacheprovider .)
