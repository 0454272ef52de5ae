"""rnea_derivatives and aba_derivatives against Pinocchio 4.1's computeRNEADerivatives and
computeABADerivatives (the fixtures of the Rust tests), batched and state by state, against
central differences of rnea/aba, and their identities (M dqdd/dx = -dtau/dx, minv M = 1)."""

import numpy as np
import pytest

import rodyn
from conftest import TOL, rel_err


def check(got, want, what, fx):
    e = rel_err(got, want)
    assert e <= TOL, f"{fx.robot}: {what}: error {e:.3e}"


def test_rnea_derivatives_match_pinocchio(fx):
    want_q = fx.matrices("rnea_derivatives.csv", "dtau_dq")
    want_v = fx.matrices("rnea_derivatives.csv", "dtau_dv")
    s = len(want_q)  # the fixtures hold the first states
    dq, dqd = rodyn.rnea_derivatives(fx.model, fx.q[:s], fx.qd[:s], fx.qdd[:s])
    assert dq.shape == dqd.shape == (s, fx.n, fx.n)
    check(dq, want_q, "dtau_dq batch", fx)
    check(dqd, want_v, "dtau_dqd batch", fx)
    for k in (0, 7, s - 1):
        dq, dqd = rodyn.rnea_derivatives(fx.model, fx.q[k], fx.qd[k], fx.qdd[k])
        assert dq.shape == (fx.n, fx.n)
        check(dq, want_q[k], "dtau_dq", fx)
        check(dqd, want_v[k], "dtau_dqd", fx)


def test_aba_derivatives_match_pinocchio(fx):
    file = "aba_derivatives.csv"
    want = [fx.matrices(file, p) for p in ("dqdd_dq", "dqdd_dv", "minv")]
    names = ("dqdd_dq", "dqdd_dqd", "minv")
    s = len(want[0])
    q, qd, tau = fx.q[:s], fx.qd[:s], fx.tau[:s]
    got = rodyn.aba_derivatives(fx.model, q, qd, tau)
    assert len(got) == 3
    for g, w, what in zip(got, want, names):
        check(g, w, what + " batch", fx)
    for k in (0, 11):
        for g, w, what in zip(rodyn.aba_derivatives(fx.model, fx.q[k], fx.qd[k], fx.tau[k]), want, names):
            check(g, w[k], what, fx)
    # minv is also rodyn.mass_matrix_inverse, and inverts M
    check(got[2], rodyn.mass_matrix_inverse(fx.model, q), "minv vs mass_matrix_inverse", fx)
    eye = np.broadcast_to(np.eye(fx.n), got[2].shape)
    assert rel_err(got[2] @ rodyn.crba(fx.model, q), eye) < 1e-8


def central(f, x, h=1e-6):
    """Jacobian of f at x by central differences, column j = df/dx_j."""
    cols = []
    for j in range(len(x)):
        e = np.zeros_like(x)
        e[j] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=1)


def test_against_central_differences():
    model = rodyn.load("panda")
    rng = np.random.default_rng(5)
    n = model.nv
    for _ in range(3):
        q, qd, qdd, tau = (rng.uniform(-1.5, 1.5, n) for _ in range(4))
        dq, dqd = rodyn.rnea_derivatives(model, q, qd, qdd)
        assert rel_err(dq, central(lambda x: rodyn.rnea(model, x, qd, qdd), q)) < 1e-6
        assert rel_err(dqd, central(lambda x: rodyn.rnea(model, q, x, qdd), qd)) < 1e-6
        aq, aqd, minv = rodyn.aba_derivatives(model, q, qd, tau)
        # tighter: the mass matrix of the fingers is small, so qdd is large; relative differences
        scale = 1 + np.abs(aq).max()
        assert np.abs(aq - central(lambda x: rodyn.aba(model, x, qd, tau), q)).max() / scale < 1e-5
        assert np.abs(aqd - central(lambda x: rodyn.aba(model, q, x, tau), qd)).max() / scale < 1e-5
        m = rodyn.crba(model, q)
        qdd_fd = rodyn.aba(model, q, qd, tau)
        dq, dqd = rodyn.rnea_derivatives(model, q, qd, qdd_fd)
        assert rel_err(m @ aq, -dq) < 1e-9
        assert rel_err(m @ aqd, -dqd) < 1e-9


def test_batch_equals_single_calls_and_threads():
    model = rodyn.load("ur5")
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-2, 2, (300, 6)) for _ in range(3))
    batch = rodyn.rnea_derivatives(model, q, qd, qdd)
    rodyn.set_num_threads(1)
    try:
        one = rodyn.rnea_derivatives(model, q, qd, qdd)
    finally:
        rodyn.set_num_threads(None)
    for b, o in zip(batch, one):
        np.testing.assert_array_equal(b, o)
    for k in (0, 150, 299):
        for b, s in zip(batch, rodyn.rnea_derivatives(model, q[k], qd[k], qdd[k])):
            np.testing.assert_array_equal(b[k], s)
    # lists work like arrays
    dq, _ = rodyn.rnea_derivatives(model, list(q[0]), list(qd[0]), list(qdd[0]))
    np.testing.assert_array_equal(dq, batch[0][0])


@pytest.mark.parametrize(
    "args, needle",
    [
        ((np.zeros(5), np.zeros(6), np.zeros(6)), "q: expected shape (6,)"),
        ((np.zeros(6), np.zeros((2, 6)), np.zeros(6)), "qd: shape (2, 6) does not match"),
        ((np.zeros(6), np.zeros(6), np.array([0, 0, np.nan, 0, 0, 0])), "[2] is not finite"),
        ((np.zeros((3, 6)), np.zeros((3, 6)), np.full((3, 6), np.inf)), "[0, 0] is not finite"),
        (("abc", np.zeros(6), np.zeros(6)), "q: cannot be read"),
    ],
)
def test_bad_input_raises_value_error(ur5, args, needle):
    for f in (rodyn.rnea_derivatives, rodyn.aba_derivatives):
        with pytest.raises(ValueError) as e:
            f(ur5, *args)
        assert needle in str(e.value)
