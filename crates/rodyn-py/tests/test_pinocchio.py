"""Every function against Pinocchio 4.1's values (the fixtures of the Rust tests), on the six
fixture robots and their 200 states: batched (all states in one call) and state by state."""

import numpy as np
import pytest

import rodyn
from conftest import TOL, rel_err


def check(got, want, what, fx):
    e = rel_err(got, want)
    assert e <= TOL, f"{fx.robot}: {what}: error {e:.3e}"


def single(f, *states):
    """f on each state separately, stacked."""
    return np.stack([np.asarray(f(*row)) for row in zip(*states)])


def test_rnea(fx):
    want = fx.vectors("rnea.csv", "tau")
    check(rodyn.rnea(fx.model, fx.q, fx.qd, fx.qdd), want, "rnea batch", fx)
    check(single(lambda *s: rodyn.rnea(fx.model, *s), fx.q, fx.qd, fx.qdd), want, "rnea", fx)
    check(rodyn.inverse_dynamics(fx.model, fx.q, fx.qd, fx.qdd), want, "inverse_dynamics", fx)


def test_aba_and_cholesky(fx):
    want = fx.vectors("aba.csv", "qdd")
    check(rodyn.aba(fx.model, fx.q, fx.qd, fx.tau), want, "aba batch", fx)
    check(single(lambda *s: rodyn.aba(fx.model, *s), fx.q, fx.qd, fx.tau), want, "aba", fx)
    check(rodyn.forward_dynamics(fx.model, fx.q, fx.qd, fx.tau), want, "forward_dynamics", fx)
    chol = rodyn.forward_dynamics_cholesky
    check(chol(fx.model, fx.q, fx.qd, fx.tau), want, "forward_dynamics_cholesky batch", fx)
    check(single(lambda *s: chol(fx.model, *s), fx.q, fx.qd, fx.tau), want, "forward_dynamics_cholesky", fx)


def test_crba_and_inverse(fx):
    want = fx.matrices("crba.csv", "m")
    check(rodyn.crba(fx.model, fx.q), want, "crba batch", fx)
    check(single(lambda q: rodyn.crba(fx.model, q), fx.q), want, "crba", fx)
    check(rodyn.mass_matrix(fx.model, fx.q), want, "mass_matrix", fx)
    inv = np.linalg.inv(want)
    check(rodyn.mass_matrix_inverse(fx.model, fx.q), inv, "mass_matrix_inverse batch", fx)
    check(single(lambda q: rodyn.mass_matrix_inverse(fx.model, q), fx.q), inv, "mass_matrix_inverse", fx)


def test_gravity_and_nonlinear_effects(fx):
    g = fx.vectors("gravity.csv", "tau")
    check(rodyn.gravity(fx.model, fx.q), g, "gravity batch", fx)
    check(single(lambda q: rodyn.gravity(fx.model, q), fx.q), g, "gravity", fx)
    # nle = rnea - M qdd, from Pinocchio's rnea and M.
    nle = fx.vectors("rnea.csv", "tau") - np.einsum("kij,kj->ki", fx.matrices("crba.csv", "m"), fx.qdd)
    check(rodyn.nonlinear_effects(fx.model, fx.q, fx.qd), nle, "nonlinear_effects batch", fx)
    check(single(lambda *s: rodyn.nonlinear_effects(fx.model, *s), fx.q, fx.qd), nle, "nonlinear_effects", fx)


def test_coriolis_matrix(fx):
    want = fx.matrices("coriolis.csv", "c")
    check(rodyn.coriolis_matrix(fx.model, fx.q, fx.qd), want, "coriolis_matrix batch", fx)
    check(single(lambda *s: rodyn.coriolis_matrix(fx.model, *s), fx.q, fx.qd), want, "coriolis_matrix", fx)


def test_energies(fx):
    k, p = fx.energies()
    check(rodyn.kinetic_energy(fx.model, fx.q, fx.qd), k, "kinetic_energy batch", fx)
    check(rodyn.potential_energy(fx.model, fx.q), p, "potential_energy batch", fx)
    ks = [rodyn.kinetic_energy(fx.model, q, qd) for q, qd in zip(fx.q, fx.qd)]
    ps = [rodyn.potential_energy(fx.model, q) for q in fx.q]
    assert all(type(x) is float for x in ks + ps)
    check(ks, k, "kinetic_energy", fx)
    check(ps, p, "potential_energy", fx)


@pytest.mark.parametrize("batched", [True, False])
def test_lagrange_euler_terms(fx, batched):
    m = fx.matrices("crba.csv", "m")
    g = fx.vectors("gravity.csv", "tau")
    tau = fx.vectors("rnea.csv", "tau")
    h = tau - np.einsum("kij,kj->ki", m, fx.qdd) - g
    k, p = fx.energies()
    names = ("D", "h", "C", "tau", "K", "P")
    if batched:  # all 200 states in one call
        rows = slice(None)
        t = rodyn.lagrange_euler_terms(fx.model, fx.q, fx.qd, fx.qdd)
        terms = {name: getattr(t, name) for name in names}
    else:  # 20 states one by one
        rows = slice(0, 20)
        ts = [rodyn.lagrange_euler_terms(fx.model, *s) for s in zip(fx.q[rows], fx.qd[rows], fx.qdd[rows])]
        terms = {name: np.stack([getattr(t, name) for t in ts]) for name in names}
    check(terms["D"], m[rows], "L-E D", fx)
    check(terms["C"], g[rows], "L-E C (gravity term)", fx)
    check(terms["h"], h[rows], "L-E h", fx)
    check(terms["tau"], tau[rows], "L-E tau", fx)
    check(terms["K"], k[rows], "L-E K", fx)
    check(terms["P"], p[rows], "L-E P", fx)


def test_lagrange_euler_h_icd(fx):
    """h_i = sum_cd h_icd qd_c qd_d (O(n^4) per state: 30 states, batched and one by one)."""
    m = fx.matrices("crba.csv", "m")
    h = fx.vectors("rnea.csv", "tau") - np.einsum("kij,kj->ki", m, fx.qdd) - fx.vectors("gravity.csv", "tau")
    q, qd = fx.q[:30], fx.qd[:30]
    batch = rodyn.lagrange_euler_terms(fx.model, q, qd, h_icd=True).h_icd
    assert batch.shape == (30, fx.n, fx.n, fx.n)
    check(np.einsum("kicd,kc,kd->ki", batch, qd, qd), h[:30], "L-E h_icd", fx)
    for i in (0, 29):
        np.testing.assert_array_equal(rodyn.lagrange_euler_terms(fx.model, q[i], qd[i], h_icd=True).h_icd, batch[i])


def test_lagrange_euler_terms_without_qdd(fx):
    t = rodyn.lagrange_euler_terms(fx.model, fx.q, fx.qd)
    assert t.h_icd is None
    # qdd omitted = zeros: tau = h + C = nle
    check(t.tau, rodyn.nonlinear_effects(fx.model, fx.q, fx.qd), "L-E tau at qdd = 0", fx)
    one = rodyn.lagrange_euler_terms(fx.model, fx.q[3], fx.qd[3])
    assert one.D.shape == (fx.n, fx.n) and one.h.shape == (fx.n,) and type(one.K) is float
    np.testing.assert_array_equal(one.tau, t.tau[3])
