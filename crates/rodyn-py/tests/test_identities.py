"""Identities between the functions, and batches against single-state calls (bit for bit, in
order), on random states of every fixture robot."""

import numpy as np
import pytest

import rodyn
from conftest import rel_err

N = 300  # more states than one rayon task takes, so batches really split across threads


@pytest.fixture
def states(fx):
    rng = np.random.default_rng(11)
    n = fx.n
    return tuple(rng.uniform(-2, 2, (N, n)) for _ in range(4))


def test_rnea_of_aba_is_tau(fx, states):
    q, qd, _, tau = states
    qdd = rodyn.aba(fx.model, q, qd, tau)
    assert rel_err(rodyn.rnea(fx.model, q, qd, qdd), tau) < 1e-9
    qdd = rodyn.forward_dynamics_cholesky(fx.model, q, qd, tau)
    assert rel_err(rodyn.rnea(fx.model, q, qd, qdd), tau) < 1e-9


def test_mass_matrix_times_qdd_plus_nle_is_tau(fx, states):
    q, qd, qdd, _ = states
    tau = rodyn.rnea(fx.model, q, qd, qdd)
    m = rodyn.crba(fx.model, q)
    nle = rodyn.nonlinear_effects(fx.model, q, qd)
    assert rel_err(np.einsum("kij,kj->ki", m, qdd) + nle, tau) < 1e-9
    # and the parts of nle: C qd + g
    c = rodyn.coriolis_matrix(fx.model, q, qd)
    g = rodyn.gravity(fx.model, q)
    assert rel_err(np.einsum("kij,kj->ki", c, qd) + g, nle) < 1e-9
    # M symmetric, M^-1 M = I, K = qd.M.qd / 2
    np.testing.assert_allclose(m, np.swapaxes(m, 1, 2), rtol=0, atol=1e-12)
    eye = np.broadcast_to(np.eye(fx.n), m.shape)
    assert rel_err(rodyn.mass_matrix_inverse(fx.model, q) @ m, eye) < 1e-8
    k = 0.5 * np.einsum("ki,kij,kj->k", qd, m, qd)
    assert rel_err(rodyn.kinetic_energy(fx.model, q, qd), k) < 1e-9


def test_engines_agree(fx, states):
    q, qd, qdd, _ = states
    t = rodyn.lagrange_euler_terms(fx.model, q, qd, qdd)
    assert rel_err(t.tau, rodyn.rnea(fx.model, q, qd, qdd)) < 1e-9
    assert rel_err(t.D, rodyn.crba(fx.model, q)) < 1e-9
    assert rel_err(t.P, rodyn.potential_energy(fx.model, q)) < 1e-9
    # tau = D qdd + h + C, as the lecture writes it
    assert rel_err(np.einsum("kij,kj->ki", t.D, qdd) + t.h + t.C, t.tau) < 1e-12


def test_batch_equals_single_calls(fx, states):
    q, qd, qdd, tau = states
    m = fx.model
    cases = [
        (rodyn.rnea, (q, qd, qdd)),
        (rodyn.aba, (q, qd, tau)),
        (rodyn.forward_dynamics_cholesky, (q, qd, tau)),
        (rodyn.crba, (q,)),
        (rodyn.mass_matrix_inverse, (q,)),
        (rodyn.coriolis_matrix, (q, qd)),
        (rodyn.gravity, (q,)),
        (rodyn.nonlinear_effects, (q, qd)),
        (rodyn.kinetic_energy, (q, qd)),
        (rodyn.potential_energy, (q,)),
    ]
    for f, args in cases:
        batch = f(m, *args)
        assert batch.shape[0] == N
        one_by_one = np.stack([np.asarray(f(m, *row)) for row in zip(*args)])
        np.testing.assert_array_equal(batch, one_by_one, err_msg=f"{fx.robot}: {f.__name__}")
    t = rodyn.lagrange_euler_terms(m, q[:40], qd[:40], qdd[:40], h_icd=True)
    for k in (0, 17, 39):
        one = rodyn.lagrange_euler_terms(m, q[k], qd[k], qdd[k], h_icd=True)
        for name in ("D", "h", "C", "tau", "K", "P", "h_icd"):
            np.testing.assert_array_equal(getattr(t, name)[k], getattr(one, name), err_msg=name)


def test_thread_counts_give_the_same_batch(ur5):
    rng = np.random.default_rng(5)
    q, qd, tau = (rng.normal(size=(2000, 6)) for _ in range(3))
    default = rodyn.get_num_threads()
    try:
        rodyn.set_num_threads(1)
        assert rodyn.get_num_threads() == 1
        one = rodyn.aba(ur5, q, qd, tau)
        rodyn.set_num_threads(2)
        assert rodyn.get_num_threads() == 2
        two = rodyn.aba(ur5, q, qd, tau)
    finally:
        rodyn.set_num_threads(None)
    assert rodyn.get_num_threads() == default
    np.testing.assert_array_equal(one, two)


def test_empty_batch(ur5):
    z = np.zeros((0, 6))
    assert rodyn.rnea(ur5, z, z, z).shape == (0, 6)
    assert rodyn.crba(ur5, z).shape == (0, 6, 6)
    assert rodyn.kinetic_energy(ur5, z, z).shape == (0,)
    assert rodyn.lagrange_euler_terms(ur5, z, z).D.shape == (0, 6, 6)


def test_gravity_scales_with_the_model_gravity(ur5):
    q = np.linspace(-1, 1, 6)
    stronger = ur5.with_gravity([0.0, 0.0, -2 * 9.81])
    np.testing.assert_allclose(stronger.gravity, [0, 0, -19.62])
    np.testing.assert_allclose(rodyn.gravity(stronger, q), 2 * rodyn.gravity(ur5, q), rtol=1e-12, atol=1e-12)
    zero_g = ur5.with_gravity([0, 0, 0])
    np.testing.assert_allclose(rodyn.gravity(zero_g, q), 0, atol=1e-15)


RIGID = """<robot name="rigid"><link name="base"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="base"/><child link="b"/></joint></robot>"""


def test_model_without_joints(tmp_path):
    p = tmp_path / "rigid.urdf"
    p.write_text(RIGID)
    m = rodyn.Model.from_urdf(p)
    assert m.nv == 0 and m.joint_names == [] and m.masses.shape == (0,)
    e, b = np.zeros(0), np.zeros((4, 0))
    assert rodyn.rnea(m, e, e, e).shape == (0,)
    assert rodyn.rnea(m, b, b, b).shape == (4, 0)
    assert rodyn.crba(m, e).shape == (0, 0) and rodyn.crba(m, b).shape == (4, 0, 0)
    assert rodyn.kinetic_energy(m, e, e) == 0.0
    np.testing.assert_array_equal(rodyn.kinetic_energy(m, b, b), np.zeros(4))
    assert rodyn.potential_energy(m, b).shape == (4,)
    t = rodyn.lagrange_euler_terms(m, b, b)
    assert t.D.shape == (4, 0, 0) and t.K.shape == (4,)
    with pytest.raises(ValueError, match=r"q: expected shape \(0,\)"):
        rodyn.gravity(m, [0.1])
