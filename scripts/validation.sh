#!/usr/bin/env bash
# Regenerate docs/validation.md, docs/validation.csv and docs/img/validation.png: the
# paper's estimates (stickslip analyze) against simulations over a sweep of setpoint
# and dynamic ratio for Well A and the reference Well B. About a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet -p stickslip-cli -- validation \
  examples/well-a.toml examples/well-b-reference.toml --out docs "$@"
