"""rodyn vs MuJoCo: passive UR5, 10 s at 1 kHz, RK4 and semi-implicit Euler (see compare-mujoco.sh)."""

import argparse
import subprocess
import time
import xml.etree.ElementTree as ET

import mujoco
import mujoco.rollout
import numpy as np

Q0 = [0.2, -1.0, 1.2, -0.4, 0.8, 0.3]
DT, DURATION = 1e-3, 10.0
NSTEP = round(DURATION / DT)


def load_mujoco(urdf: str) -> mujoco.MjModel:
    tree = ET.parse(urdf)
    robot = tree.getroot()
    for link in robot.iter("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    m = mujoco.MjModel.from_xml_string(ET.tostring(robot, encoding="unicode"))
    assert m.nq == 6 and m.nv == 6, (m.nq, m.nv)
    m.opt.timestep = DT
    # No contacts, and no joint-limit constraints (rodyn's passive run does not enforce limits).
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    m.dof_damping[:] = 0.0
    m.dof_armature[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    return m


def mujoco_time(m: mujoco.MjModel, integrator) -> tuple[float, np.ndarray]:
    m.opt.integrator = integrator
    d = mujoco.MjData(m)
    d.qpos[:] = Q0
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state0, spec)
    t = time.perf_counter()
    state, _ = mujoco.rollout.rollout(m, d, state0, nstep=NSTEP)
    elapsed = time.perf_counter() - t
    return elapsed, state[0]


def rodyn_run(rodyn: str, integrator: str, duration: float, every: int) -> tuple[float, str]:
    args = [rodyn, "simulate", "ur5", "--duration", str(duration), "--dt", str(DT),
            "--q0", ",".join(map(str, Q0)), "--integrator", integrator, "--every", str(every)]
    t = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return time.perf_counter() - t, out


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--rodyn", required=True)
    p.add_argument("--urdf", required=True)
    p.add_argument("--rounds", type=int, default=5)
    a = p.parse_args()
    m = load_mujoco(a.urdf)
    cases = [("rk4", mujoco.mjtIntegrator.mjINT_RK4), ("semi-implicit-euler", mujoco.mjtIntegrator.mjINT_EULER)]
    best = {name: [float("inf"), float("inf")] for name, _ in cases}
    final = {}
    for _ in range(a.rounds):
        for name, integ in cases:
            tm, state = mujoco_time(m, integ)
            # rodyn: the whole run minus a zero-length run (process start and model load).
            full, out = rodyn_run(a.rodyn, name, DURATION, NSTEP)
            base, _ = rodyn_run(a.rodyn, name, 0.0, NSTEP)
            best[name][0] = min(best[name][0], tm)
            best[name][1] = min(best[name][1], full - base)
            # Agreement after 1 s (the passive arm is chaotic: later, rounding differences grow).
            _, out1 = rodyn_run(a.rodyn, name, 1.0, 1000)
            last = [float(x) for x in out1.strip().splitlines()[-1].split(",")]
            assert abs(state[999][0] - 1.0) < 1e-9 and last[0] == 1.0, (state[999][0], last[0])
            final[name] = (np.array(last[1:7]), state[999][1:7])
    print(f"MuJoCo {mujoco.__version__}; UR5 passive, {DURATION} s at {1 / DT:.0f} Hz ({NSTEP} steps), "
          f"best of {a.rounds} interleaved rounds")
    print(f"{'integrator':<22}{'rodyn ms':>10}{'MuJoCo ms':>11}{'ratio':>8}{'max |q_rodyn - q_mujoco| at 1 s':>35}")
    for name, _ in cases:
        r, mj = best[name][1] * 1e3, best[name][0] * 1e3
        dq = np.max(np.abs(final[name][0] - final[name][1]))
        print(f"{name:<22}{r:>10.2f}{mj:>11.2f}{r / mj:>8.2f}{dq:>35.3e}")


if __name__ == "__main__":
    main()
