"""External forces: rnea_with_forces / aba_with_forces / fext= of the derivatives, and
wrench_at_frame, against the frame Jacobian (tau = rnea - J^T w in each convention), each other
(aba_with_forces inverts rnea_with_forces), batches against single states, and central
differences; every bad input is a ValueError naming the argument."""

import numpy as np
import pytest

import rodyn

CONVENTIONS = ("world-aligned", "local", "world")


@pytest.fixture(scope="module")
def ur5():
    return rodyn.load("ur5")


def states(n, count, seed=3):
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1.5, 1.5, (count, n)) for _ in range(3)]


WRENCH = np.array([3.0, -20.0, 7.5, 0.4, -1.2, 2.0])


@pytest.mark.parametrize("convention", CONVENTIONS)
def test_a_wrench_at_a_frame_is_rnea_minus_j_transpose_w(ur5, convention):
    q, qd, qdd = (x[0] for x in states(6, 1))
    fext = rodyn.wrench_at_frame(ur5, q, "tool0", WRENCH, convention)
    assert fext.shape == (6, 6)
    # Only the frame's body (wrist_3, the last) carries it.
    assert np.all(fext[:5] == 0) and np.any(fext[5] != 0)
    j = rodyn.frame_jacobian(ur5, q, "tool0", convention)
    want = rodyn.rnea(ur5, q, qd, qdd) - j.T @ WRENCH
    np.testing.assert_allclose(rodyn.rnea_with_forces(ur5, q, qd, qdd, fext), want, rtol=1e-12, atol=1e-12)


def test_batches_match_single_states_with_per_state_and_shared_forces(ur5):
    q, qd, qdd = states(6, 20)
    fext = rodyn.wrench_at_frame(ur5, q, "forearm_link", WRENCH)  # (N, n, 6): depends on q
    assert fext.shape == (20, 6, 6)
    shared = np.arange(36.0).reshape(6, 6) / 10
    tau = rodyn.rnea_with_forces(ur5, q, qd, qdd, fext)
    tau_shared = rodyn.rnea_with_forces(ur5, q, qd, qdd, shared)
    for k in range(20):
        np.testing.assert_array_equal(tau[k], rodyn.rnea_with_forces(ur5, q[k], qd[k], qdd[k], fext[k]))
        np.testing.assert_array_equal(tau_shared[k], rodyn.rnea_with_forces(ur5, q[k], qd[k], qdd[k], shared))
        np.testing.assert_array_equal(fext[k], rodyn.wrench_at_frame(ur5, q[k], "forearm_link", WRENCH))
    out = np.empty((20, 6))
    assert rodyn.rnea_with_forces(ur5, q, qd, qdd, fext, out=out) is out
    np.testing.assert_array_equal(out, tau)


def test_forward_dynamics_with_forces_inverts_inverse_dynamics(ur5):
    q, qd, qdd = states(6, 10)
    fext = rodyn.wrench_at_frame(ur5, q, "tool0", WRENCH, "local")
    tau = rodyn.rnea_with_forces(ur5, q, qd, qdd, fext)
    np.testing.assert_allclose(rodyn.aba_with_forces(ur5, q, qd, tau, fext), qdd, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(rodyn.aba_with_forces(ur5, q[0], qd[0], tau[0], fext[0]), qdd[0], rtol=1e-9, atol=1e-9)
    # Zero forces change nothing.
    zero = np.zeros((6, 6))
    np.testing.assert_array_equal(rodyn.aba_with_forces(ur5, q, qd, tau, zero), rodyn.aba(ur5, q, qd, tau))


def test_derivatives_with_forces_match_central_differences(ur5):
    q, qd, qdd = (x[0] for x in states(6, 1, seed=8))
    fext = rodyn.wrench_at_frame(ur5, q, "tool0", WRENCH, "local")  # fixed in the bodies
    dq, dqd = rodyn.rnea_derivatives(ur5, q, qd, qdd, fext=fext)
    tau = rodyn.rnea_with_forces(ur5, q, qd, qdd, fext)
    fq, fqd, fqdd = rodyn.aba_derivatives(ur5, q, qd, tau, fext=fext)
    h = 1e-6
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        col = (rodyn.rnea_with_forces(ur5, q + e, qd, qdd, fext) - rodyn.rnea_with_forces(ur5, q - e, qd, qdd, fext)) / (2 * h)
        np.testing.assert_allclose(dq[:, j], col, rtol=1e-6, atol=1e-6)
        col = (rodyn.rnea_with_forces(ur5, q, qd + e, qdd, fext) - rodyn.rnea_with_forces(ur5, q, qd - e, qdd, fext)) / (2 * h)
        np.testing.assert_allclose(dqd[:, j], col, rtol=1e-6, atol=1e-6)
        col = (rodyn.aba_with_forces(ur5, q + e, qd, tau, fext) - rodyn.aba_with_forces(ur5, q - e, qd, tau, fext)) / (2 * h)
        np.testing.assert_allclose(fq[:, j], col, rtol=1e-5, atol=1e-5)
    # The forces matter, and a batch with per-state forces matches the single states.
    assert not np.allclose(dq, rodyn.rnea_derivatives(ur5, q, qd, qdd)[0])
    qs, qds, qdds = states(6, 5, seed=9)
    fs = rodyn.wrench_at_frame(ur5, qs, "tool0", WRENCH, "local")
    bq, bqd = rodyn.rnea_derivatives(ur5, qs, qds, qdds, fext=fs)
    for k in range(5):
        sq, sqd = rodyn.rnea_derivatives(ur5, qs[k], qds[k], qdds[k], fext=fs[k])
        np.testing.assert_array_equal(bq[k], sq)
        np.testing.assert_array_equal(bqd[k], sqd)


def test_a_wrench_on_the_fixed_base_is_zero(ur5):
    fext = rodyn.wrench_at_frame(ur5, np.zeros(6), "base_link", WRENCH)
    np.testing.assert_array_equal(fext, np.zeros((6, 6)))


def test_bad_forces_are_value_errors_naming_the_argument(ur5):
    q = np.zeros(6)
    with pytest.raises(ValueError, match=r"fext: expected shape \(6, 6\)"):
        rodyn.rnea_with_forces(ur5, q, q, q, np.zeros((5, 6)))
    with pytest.raises(ValueError, match=r"fext: expected shape"):
        rodyn.rnea_with_forces(ur5, np.zeros((3, 6)), np.zeros((3, 6)), np.zeros((3, 6)), np.zeros((4, 6, 6)))
    bad = np.zeros((6, 6))
    bad[2, 4] = np.nan
    with pytest.raises(ValueError, match=r"fext: entry 16 \(body 2, component my\) is NaN, not finite"):
        rodyn.aba_with_forces(ur5, q, q, q, bad)
    with pytest.raises(ValueError, match="fext"):
        rodyn.rnea_derivatives(ur5, q, q, q, fext=np.zeros(6))
    with pytest.raises(ValueError, match=r"wrench: expected shape \(6,\)"):
        rodyn.wrench_at_frame(ur5, q, "tool0", np.zeros(3))
    with pytest.raises(ValueError, match="wrench: mz = inf is not finite"):
        rodyn.wrench_at_frame(ur5, q, "tool0", [0, 0, 0, 0, 0, np.inf])
    with pytest.raises(ValueError, match="has no frame 'nope'"):
        rodyn.wrench_at_frame(ur5, q, "nope", WRENCH)
    with pytest.raises(ValueError, match="convention"):
        rodyn.wrench_at_frame(ur5, q, "tool0", WRENCH, "sideways")


@pytest.mark.parametrize("robot", ["ur5_robot", "panda"])
def test_forces_match_pinocchio(robot):
    """Against Pinocchio's rnea/aba/computeRNEADerivatives/computeABADerivatives with fext
    (fixtures/pinocchio/ROBOT/fext.csv: random forces on every body, its joint frame)."""
    from conftest import FIXTURES, ROBOTS, columns, matrices, read_csv, rel_err

    model = rodyn.Model.from_urdf(ROBOTS[robot])
    n = model.nv
    path = FIXTURES / robot / "fext.csv"
    header, values = read_csv(path)
    count = len(values)
    fext = values[:, [header.index(f"f{b}_{c}") for b in range(1, n + 1) for c in ("fx", "fy", "fz", "mx", "my", "mz")]]
    fext = fext.reshape(count, n, 6)
    states = FIXTURES / robot / "states.csv"
    q, qd, qdd, tau = (columns(states, p, n)[:count] for p in ("q", "qd", "qdd", "tau"))
    assert rel_err(rodyn.rnea_with_forces(model, q, qd, qdd, fext), columns(path, "tau", n)) <= 1e-9
    assert rel_err(rodyn.aba_with_forces(model, q, qd, tau, fext), columns(path, "qdd", n)) <= 1e-9
    dq, dv = rodyn.rnea_derivatives(model, q, qd, qdd, fext=fext)
    assert rel_err(dq, matrices(path, "dtau_dq", n)) <= 1e-9
    assert rel_err(dv, matrices(path, "dtau_dv", n)) <= 1e-9
    aq, av, _ = rodyn.aba_derivatives(model, q, qd, tau, fext=fext)
    assert rel_err(aq, matrices(path, "dqdd_dq", n)) <= 1e-9
    assert rel_err(av, matrices(path, "dqdd_dv", n)) <= 1e-9
