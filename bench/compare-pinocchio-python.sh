#!/usr/bin/env bash
# rodyn's Python package against Pinocchio's Python bindings (bench/compare-pinocchio-python.py).
#
#   bench/compare-pinocchio-python.sh [--no-build] [ARGS of compare-pinocchio-python.py]
#
# Builds the release wheel (maturin build --release, from .venv-test/ which scripts/test.sh
# makes), unpacks it into target/bench-python/ (no install anywhere), and runs the comparison with
# the Python of the Pinocchio venv of ../shared/anchors (~/.cache/rodyn-anchors/venv, made by
# ../shared/anchors/setup.sh --venv-only). It also builds the release `rodyn` binary, whose
# in-memory RNEA throughput (`rodyn bench ur5 --only rnea --throughput 1000000`) the script
# measures alternating with the batch rounds. --no-build reuses the last wheel and binary.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PIN_PY="${RODYN_ANCHORS:-$HOME/.cache/rodyn-anchors}/venv/bin/python"
[ -x "$PIN_PY" ] || { echo "no Pinocchio venv at $PIN_PY: run ../shared/anchors/setup.sh --venv-only" >&2; exit 2; }
WHEELS="$ROOT/target/bench-python/wheels"
SITE="$ROOT/target/bench-python/site"
if [ "${1:-}" = "--no-build" ]; then
    shift
else
    [ -x .venv-test/bin/maturin ] || { echo "no .venv-test/bin/maturin: run scripts/test.sh once" >&2; exit 2; }
    rm -rf "$WHEELS"
    (cd crates/rodyn-py && "$ROOT/.venv-test/bin/maturin" build --release --locked -o "$WHEELS")
    cargo build --release --locked -p rodyn-cli
fi
WHEEL=$(ls "$WHEELS"/rodyn-*.whl | head -1)
rm -rf "$SITE"
"$PIN_PY" -m pip install --quiet --disable-pip-version-check --no-deps --target "$SITE" "$WHEEL"
CLI=()
if [ -x target/release/rodyn ]; then CLI=(--rodyn-cli target/release/rodyn); fi
PYTHONPATH="$SITE" exec "$PIN_PY" bench/compare-pinocchio-python.py "${CLI[@]}" "$@"
