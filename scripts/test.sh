#!/usr/bin/env bash
# The README's test command: the Rust tests and the Python package's tests, on a fresh machine
# (Rust toolchain, python3 >= 3.9 with venv/pip, crates.io and PyPI reachable).
#
#   1. a venv .venv-test/ (gitignored) with the pinned tools of scripts/requirements-test.txt
#      (maturin, pytest, numpy);
#   2. cargo test --workspace --locked;
#   3. the extension built into that venv (`maturin develop`, debug profile: the tests do not
#      need the optimized build, and it compiles in a fraction of the time);
#   4. pytest crates/rodyn-py/tests.
#
# Both suites always run; the exit status is non-zero if either fails (pytest's "no tests
# collected", exit 5, counts as a failure). PYTHON=python3.12 picks another interpreter.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV="$ROOT/.venv-test"
PYTHON="${PYTHON:-python3}"

fail() { echo "scripts/test.sh: $*" >&2; exit 2; }

echo "== python venv ($VENV)"
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV" || fail "cannot create a venv with $PYTHON (install python3-venv?)"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r scripts/requirements-test.txt \
    || fail "pip could not install scripts/requirements-test.txt"

echo "== Rust tests (cargo test --workspace)"
cargo test --workspace --locked
rust=$?

echo "== Python package (maturin develop, debug) and its tests (pytest)"
(
    cd crates/rodyn-py \
        && VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" "$VENV/bin/maturin" develop --locked --quiet
) || fail "building the Python package failed"
"$VENV/bin/python" -m pytest -q -p no:cacheprovider crates/rodyn-py/tests
python=$?
if [ "$python" -eq 5 ]; then
    echo "scripts/test.sh: pytest collected no tests" >&2
fi

echo "== result: Rust tests $([ $rust -eq 0 ] && echo passed || echo FAILED)," \
    "Python tests $([ $python -eq 0 ] && echo passed || echo FAILED)"
[ "$rust" -eq 0 ] && [ "$python" -eq 0 ]
