"""The regressor and the inertial parameters from Python: against Pinocchio's fixtures
(regressor.csv, parameters.csv), Y @ π = rnea in both parametrisations and in batches, the
conversions against each other and against the definition J = Σ m r rᵀ, and bad input."""

import numpy as np
import pytest

import rodyn
from conftest import FIXTURES, TOL, read_csv, rel_err


def test_regressor_and_parameters_match_pinocchio(fx):
    n = fx.n
    header, pi_want = read_csv(FIXTURES / fx.robot / "parameters.csv")
    pi = rodyn.parameters(fx.model)
    assert pi.shape == (10 * n,)
    assert rel_err(pi, pi_want[0]) <= TOL
    header, y_want = read_csv(FIXTURES / fx.robot / "regressor.csv")
    k = y_want.shape[0]
    y = rodyn.regressor(fx.model, fx.q[:k], fx.qd[:k], fx.qdd[:k])
    assert y.shape == (k, n, 10 * n)
    assert rel_err(y, y_want.reshape(k, n, 10 * n)) <= TOL
    # One state gives the batch's row.
    assert np.array_equal(rodyn.regressor(fx.model, fx.q[3], fx.qd[3], fx.qdd[3]), y[3])


@pytest.mark.parametrize("params", ["pinocchio", "pseudo-inertia"])
def test_y_times_parameters_is_rnea(fx, params):
    y = rodyn.regressor(fx.model, fx.q, fx.qd, fx.qdd, params=params)
    tau = y @ rodyn.parameters(fx.model, params=params)
    assert rel_err(tau, rodyn.rnea(fx.model, fx.q, fx.qd, fx.qdd)) <= TOL


def test_conversions_round_trip_and_match_the_definition():
    rng = np.random.default_rng(5)
    masses = rng.uniform(0.1, 2.0, 4)
    points = rng.uniform(-0.5, 0.5, (4, 3))
    # J = Σ m r rᵀ of point masses (r homogeneous): the definition.
    r = np.hstack([points, np.ones((4, 1))])
    j_want = np.einsum("k,ki,kj->ij", masses, r, r)
    m = masses.sum()
    com = masses @ points / m
    d = points - com
    inertia = np.einsum("k,kij->ij", masses, np.eye(3) * np.sum(d * d, axis=1)[:, None, None] - np.einsum("ki,kj->kij", d, d))
    pi = rodyn.parameters_from_inertia(m, com, inertia)
    assert rel_err(rodyn.pseudo_inertia(pi), j_want) < 1e-14
    assert rel_err(rodyn.parameters_from_pseudo_inertia(j_want), pi) < 1e-14
    mass, c, i = rodyn.inertia_from_parameters(pi)
    assert mass == pytest.approx(m, rel=1e-15)
    assert rel_err(c, com) < 1e-14 and rel_err(i, inertia) < 1e-14
    e = rodyn.pseudo_inertia_entries(j_want)
    assert list(e[:4]) == [j_want[3, 3], j_want[0, 3], j_want[1, 3], j_want[2, 3]]
    assert rodyn.physical_consistency(pi) == "proper"
    assert rodyn.physical_consistency(rodyn.parameters_from_inertia(1.0, [0.1, 0, 0], np.zeros((3, 3)))) == "degenerate"


def test_with_parameters_builds_the_model_of_new_parameters():
    model = rodyn.load("ur5")
    pi = rodyn.parameters(model)
    heavier = rodyn.with_parameters(model, 2.0 * pi)  # every body twice as heavy: tau doubles
    q, qd, qdd = np.full(6, 0.3), np.full(6, -0.2), np.full(6, 0.5)
    assert rel_err(rodyn.rnea(heavier, q, qd, qdd), 2.0 * rodyn.rnea(model, q, qd, qdd)) < 1e-12
    vj = rodyn.parameters(model, params="pseudo-inertia")
    same = rodyn.with_parameters(model, vj, params="pseudo-inertia")
    assert rel_err(rodyn.parameters(same), pi) < 1e-14


def test_bad_input_is_a_value_error():
    model = rodyn.load("ur5")
    z = np.zeros(6)
    with pytest.raises(ValueError, match="q: expected shape"):
        rodyn.regressor(model, np.zeros(5), z, z)
    with pytest.raises(ValueError, match="not finite"):
        rodyn.regressor(model, z, np.full(6, np.nan), z)
    with pytest.raises(ValueError, match="params"):
        rodyn.regressor(model, z, z, z, params="lecture")
    with pytest.raises(ValueError, match="60 values"):
        rodyn.with_parameters(model, np.zeros(59))
    pi = rodyn.parameters(model)
    pi[10] = -1.0
    with pytest.raises(ValueError, match="`m`"):
        rodyn.with_parameters(model, pi)
    with pytest.raises(ValueError, match="triangle inequality"):
        rodyn.physical_consistency(rodyn.parameters_from_inertia(1.0, [0, 0, 0], np.diag([1.0, 1.0, 2.5])))
    with pytest.raises(ValueError, match="expected shape \\(10,\\)"):
        rodyn.physical_consistency(np.zeros(9))
    with pytest.raises(ValueError, match="expected shape \\(4, 4\\)"):
        rodyn.parameters_from_pseudo_inertia(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="massless"):
        rodyn.inertia_from_parameters([0, 1, 0, 0, 1, 0, 1, 0, 1, 1])
