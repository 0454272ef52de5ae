#!/usr/bin/env bash
# rodyn's Python package against Pinocchio's Python bindings (bench/compare-pinocchio-python.py).
#
#   bench/compare-pinocchio-python.sh [--no-build] [ARGS of compare-pinocchio-python.py]
#
# Builds the release wheel (maturin build --release, from .venv-test/ which scripts/test.sh
# makes), unpacks it into target/bench-python/ (no install anywhere), and runs the comparison with
# the Python of the Pinocchio venv of ../shared/anchors (~/.cache/rodyn-anchors/venv, made by
# ../shared/anchors/setup.sh --venv-only). --no-build reuses the last wheel.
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
fi
WHEEL=$(ls "$WHEELS"/rodyn-*.whl | head -1)
rm -rf "$SITE"
"$PIN_PY" -m pip install --quiet --disable-pip-version-check --no-deps --target "$SITE" "$WHEEL"
PYTHONPATH="$SITE" exec "$PIN_PY" bench/compare-pinocchio-python.py "$@"
