#!/usr/bin/env bash
# Build the web page (README, "In the browser"): the model compiled to WebAssembly
# with its wasm-bindgen glue, the static files of web/ and the shipped examples, into
# one folder that any static host can serve:
#
#   scripts/build-web.sh [OUT]        # OUT defaults to target/web
#   python3 -m http.server -d target/web 8000
#
# Needs the wasm32-unknown-unknown target and wasm-bindgen-cli of exactly the version
# of the wasm-bindgen crate in Cargo.lock; both are installed when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/web}

rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown \
  || rustup target add wasm32-unknown-unknown

# The CLI must match the crate exactly: the version locked in Cargo.lock.
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$version" ]; then
  echo "installing wasm-bindgen-cli $version"
  # No default features: those are TLS for the test runner's downloads, not needed
  # to generate the glue (and rustls' ring is slow to compile). A debug build: it
  # compiles in half the CPU time (1m45 against 3m52 here) and writes the same glue,
  # byte for byte, in 0.7 s instead of 0.2 s.
  # --locked first; if the registry lacks a locked dependency, resolve anew.
  flags=(wasm-bindgen-cli --version "$version" --no-default-features --debug --quiet)
  cargo install "${flags[@]}" --locked \
    || { echo "(the locked dependencies are not all in the registry: resolving anew)"; cargo install "${flags[@]}"; }
fi

# No target features: with `-C target-feature=+simd128` the Well A run took the same
# CPU time in V8 (282 ms either way; README, "In the browser"), so the portable
# build is kept, which runs in any browser with WebAssembly.
cargo build --release --target wasm32-unknown-unknown -p stickslip-web --quiet

rm -rf "$out"
mkdir -p "$out/pkg" "$out/examples"
# Where cargo put it: CARGO_TARGET_DIR if set (a target folder of one's own).
wasm-bindgen --target web --no-typescript --out-dir "$out/pkg" \
  "${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/release/stickslip_web.wasm"
cp web/index.html web/style.css web/app.js web/worker.js web/plot.js "$out/"

# The examples and the files they name (survey_file), with an index for the page.
{
  echo "["
  first=1
  for f in examples/well-a.toml $(ls examples/*.toml | grep -v '^examples/well-a.toml$'); do
    base=$(basename "$f")
    cp "$f" "$out/examples/"
    title=$(sed -n 's/^title = "\(.*\)"$/\1/p' "$f" | head -1 | sed 's/\\/\\\\/g; s/"/\\"/g')
    files=""
    for s in $(sed -n 's/^survey_file = "\(.*\)".*$/\1/p' "$f"); do
      cp "examples/$s" "$out/examples/"
      files="$files${files:+, }\"$s\""
    done
    [ $first = 1 ] || echo ","
    first=0
    printf '  {"file": "%s", "title": "%s", "files": [%s]}' "$base" "$title" "$files"
  done
  echo
  echo "]"
} > "$out/examples/index.json"

wasm=$(stat -c %s "$out/pkg/stickslip_web_bg.wasm")
echo "built $out/ (stickslip_web_bg.wasm: $((wasm / 1024)) KiB); serve it with: python3 -m http.server -d $out 8000"
