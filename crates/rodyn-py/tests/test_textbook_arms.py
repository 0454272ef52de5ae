"""The textbook arms bundled by name (``puma560``, ``puma560-akb``, ``stanford``): loaded with
``rodyn.load``, listed by ``rodyn.models()``, and their rnea, gravity and crba against the Robotics
Toolbox for Python golden values of crates/rodyn/tests/fixtures/rtb/ (README.md there)."""

import numpy as np
import pytest

import rodyn
from conftest import ROOT

RTB = ROOT / "crates" / "rodyn" / "tests" / "fixtures" / "rtb"
ARMS = {"puma560": "RRRRRR", "puma560-akb": "RRRRRR", "stanford": "RRPRRR"}


@pytest.mark.parametrize("name", sorted(ARMS))
def test_textbook_arm_matches_the_robotics_toolbox(name):
    assert name in rodyn.models()
    m = rodyn.load(name)
    assert m.nv == 6 and m.name == name
    assert "".join("P" if t == "prismatic" else "R" for t in m.joint_types) == ARMS[name]
    data = np.loadtxt(RTB / f"{name}.csv", delimiter=",", skiprows=1)
    n = 6
    q, qd, qdd = data[:, :n], data[:, n : 2 * n], data[:, 2 * n : 3 * n]
    tau, g = data[:, 3 * n : 4 * n], data[:, 4 * n : 5 * n]
    mm = data[:, 5 * n :].reshape(-1, n, n)

    def close(got, want):
        assert np.all(np.abs(got - want) <= 1e-9 * np.maximum(1.0, np.abs(want))), (got, want)

    # The batch calls and one state at a time.
    close(rodyn.rnea(m, q, qd, qdd), tau)
    close(rodyn.gravity(m, q), g)
    close(rodyn.crba(m, q), mm)
    close(rodyn.rnea(m, q[1], qd[1], qdd[1]), tau[1])
