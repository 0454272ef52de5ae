#!/usr/bin/env bash
# Speed of a passive UR5 simulation, 10 s at 1 kHz, RK4 and semi-implicit Euler: rodyn (release
# CLI) against MuJoCo (PyPI `mujoco`, timed in `mujoco.rollout.rollout`, no Python loop), the UR5
# URDF with its <visual>/<collision> elements stripped, contacts and joint limits disabled. Interleaved rounds,
# best of each. Makes its own venv (default ~/.cache/rodyn-mujoco-venv; RODYN_MUJOCO_VENV to move it).
#
#   bench/compare-mujoco.sh [--rounds N]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
venv=${RODYN_MUJOCO_VENV:-$HOME/.cache/rodyn-mujoco-venv}
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import mujoco" 2>/dev/null; then
    "$venv/bin/pip" install --quiet "mujoco==4.0.0"
fi
cargo build --release --quiet -p rodyn-cli --manifest-path "$root/Cargo.toml"
exec "$venv/bin/python" "$here/compare-mujoco.py" \
    --rodyn "$root/target/release/rodyn" --urdf "$root/models/urdf/ur5_robot.urdf" "$@"
