"""Shared helpers: the Pinocchio 4.1 fixtures of crates/rodyn/tests/fixtures/pinocchio/ (see the
README.md there for the CSV conventions) and the URDF files they were made from."""

from pathlib import Path

import numpy as np
import pytest

import rodyn

ROOT = Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "crates" / "rodyn" / "tests" / "fixtures" / "pinocchio"
#: robot -> URDF path (the five bundled robots and the synthetic tree).
ROBOTS = {
    "ur5_robot": ROOT / "models" / "urdf" / "ur5_robot.urdf",
    "panda": ROOT / "models" / "urdf" / "panda.urdf",
    "kinova": ROOT / "models" / "urdf" / "kinova.urdf",
    "finger_edu": ROOT / "models" / "urdf" / "finger_edu.urdf",
    "double_pendulum_continuous": ROOT / "models" / "urdf" / "double_pendulum_continuous.urdf",
    "tree_mix": FIXTURES / "urdf" / "tree_mix.urdf",
}
#: Agreement required with Pinocchio: max |a - b| / (1 + |b|), as in the Rust tests.
TOL = 1e-9


def read_csv(path):
    """(header, values) of a fixture CSV: one header line, rows of numbers, %.17g."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    assert values.shape[1] == len(header), path
    return header, values


def columns(path, prefix, n):
    """The columns prefix1..prefixn of a fixture CSV, shape (rows, n)."""
    header, values = read_csv(path)
    return values[:, [header.index(f"{prefix}{i}") for i in range(1, n + 1)]]


def matrices(path, prefix, n):
    """The row-major matrix columns prefix{i}_{j} of a fixture CSV, shape (rows, n, n)."""
    header, values = read_csv(path)
    idx = [header.index(f"{prefix}{i}_{j}") for i in range(1, n + 1) for j in range(1, n + 1)]
    return values[:, idx].reshape(-1, n, n)


def rel_err(a, b):
    """max |a - b| / (1 + |b|), b the reference."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.max(np.abs(a - b) / (1.0 + np.abs(b)))) if a.size else 0.0


class Fixture:
    """A robot's model (loaded by rodyn.Model.from_urdf) and its Pinocchio reference values."""

    def __init__(self, robot):
        self.robot = robot
        self.dir = FIXTURES / robot
        self.model = rodyn.Model.from_urdf(ROBOTS[robot])
        n = self.n = self.model.nv
        states = self.dir / "states.csv"
        self.q, self.qd, self.qdd, self.tau = (columns(states, p, n) for p in ("q", "qd", "qdd", "tau"))

    def vectors(self, file, prefix):
        return columns(self.dir / file, prefix, self.n)

    def matrices(self, file, prefix):
        return matrices(self.dir / file, prefix, self.n)

    def energies(self):
        header, values = read_csv(self.dir / "energy.csv")
        return values[:, header.index("kinetic")], values[:, header.index("potential")]


_cache = {}


@pytest.fixture(params=list(ROBOTS), scope="session")
def fx(request):
    """Every fixture robot in turn."""
    if request.param not in _cache:
        _cache[request.param] = Fixture(request.param)
    return _cache[request.param]


@pytest.fixture(scope="session")
def ur5():
    return rodyn.load("ur5")
