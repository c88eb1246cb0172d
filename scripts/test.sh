#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run calls this script): the Rust workspace's tests,
# the library's examples, then the Python package built from python/ into a fresh virtualenv and its pytest suite.
# Needs the Rust toolchain, python3 (3.9 or newer, with venv and pip) and the package registries.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

cargo test --release
# The library's examples, each run as a user runs it (cargo test only builds them).
for example in run_one sweep_speeds analyze_csv; do
  cargo run --release --quiet -p motordyn --example "$example" >/dev/null
done

# The package's build (maturin, fetched by pip) shares the target folder of the cargo build above,
# so it compiles only the native module and pyo3 again, not the library.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m venv "$tmp/venv"
py="$tmp/venv/bin/python"
# The wheel is built once, installed here, and installed again by the test that imports it in a
# clean virtualenv of its own.
"$py" -m pip wheel --quiet --no-deps --wheel-dir "$tmp/wheels" ./python
wheel=$(ls "$tmp"/wheels/motordyn-*.whl)
"$py" -m pip install --quiet "$wheel" pytest numpy
# The optional dependencies too, so that to_pandas() and plot() are tested (without them those
# tests skip, and the ImportError that names them is tested either way).
"$py" -m pip install --quiet pandas matplotlib
export MOTORDYN_CLI="$CARGO_TARGET_DIR/release/motordyn" MOTORDYN_WHEEL="$wheel"
# From the temporary folder, so that the installed package is imported, not the source tree.
cd "$tmp"
MPLBACKEND=Agg "$tmp/venv/bin/pytest" "$root/python/tests" -p no:cacheprovider
