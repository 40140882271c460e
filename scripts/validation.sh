#!/usr/bin/env bash
# Regenerate docs/validation.md, docs/validation.csv and docs/img/validation.png: the
# paper's estimates (stickslip analyze) against simulations over a sweep of setpoint
# and dynamic ratio for Well A and the reference Well B. About a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
# stickslip writes only into a folder of its own output, so the page is made in
# target/validation and its three files are copied into docs/.
cargo run --release --quiet -p stickslip-cli -- validation \
  examples/well-a.toml examples/well-b-reference.toml --out target/validation "$@"
mkdir -p docs/img
cp target/validation/validation.md target/validation/validation.csv docs/
cp target/validation/img/validation.png target/validation/img/validation.svg docs/img/
