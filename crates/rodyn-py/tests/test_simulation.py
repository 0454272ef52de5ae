"""rodyn.simulate and rodyn.trajectory: the arrays against independent computations (a NumPy RK4
on rodyn.aba, the energies and accelerations recomputed from the returned states), a Python
callable controller against the built-in one, friction from the model, limits, the torque profile,
computed-torque tracking, and errors (exceptions propagate, wrong shapes are ValueError)."""

import numpy as np
import pytest

import rodyn

Q0_UR5 = np.array([0.2, -1.0, 1.2, -0.4, 0.8, 0.3])

DAMPED_URDF = """<?xml version="1.0"?>
<robot name="damped">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="1 0 0"/><mass value="1"/>
    <inertia ixx="0" iyy="0" izz="0" ixy="0" iyz="0" ixz="0"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1.2" effort="2.5" velocity="4"/><dynamics damping="0.8" friction="0.3"/></joint>
</robot>"""


@pytest.fixture
def damped(tmp_path):
    path = tmp_path / "damped.urdf"
    path.write_text(DAMPED_URDF)
    return rodyn.Model.from_urdf(path)


def numpy_rk4(model, q, qd, tau_of, dt, steps):
    """Classic RK4 on x = (q, qd) with rodyn.aba as the right-hand side, written out in NumPy."""
    n = model.nv

    def f(t, x):
        q, qd = x[:n], x[n:]
        return np.concatenate([qd, rodyn.aba(model, q, qd, tau_of(t, q, qd))])

    x = np.concatenate([q, qd]).astype(float)
    out = [x.copy()]
    for k in range(steps):
        t = k * dt
        k1 = f(t, x)
        k2 = f(t + dt / 2, x + dt / 2 * k1)
        k3 = f(t + dt / 2, x + dt / 2 * k2)
        k4 = f(t + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x.copy())
    return np.array(out)


def test_arrays_match_an_independent_rk4_and_the_energies():
    model = rodyn.load("ur5")
    run = rodyn.simulate(model, Q0_UR5, np.zeros(6), 0.2, 1e-3)
    t, q, qd, qdd, tau, kinetic, potential = run  # a tuple too
    assert t.shape == (201,) and q.shape == (201, 6) and kinetic.shape == (201,)
    np.testing.assert_allclose(t, np.arange(201) * 1e-3, atol=1e-15)
    ref = numpy_rk4(model, Q0_UR5, np.zeros(6), lambda t, q, qd: np.zeros(6), 1e-3, 200)
    np.testing.assert_allclose(q, ref[:, :6], atol=1e-12)
    np.testing.assert_allclose(qd, ref[:, 6:], atol=1e-11)
    np.testing.assert_array_equal(tau, 0.0)
    np.testing.assert_allclose(qdd, rodyn.aba(model, q, qd, tau), atol=1e-10)
    np.testing.assert_allclose(run.kinetic, rodyn.kinetic_energy(model, q, qd), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(run.potential, rodyn.potential_energy(model, q), rtol=1e-13, atol=1e-13)
    assert run.kinetic.max() > 1.0
    energy = run.kinetic + run.potential
    assert np.abs(energy - energy[0]).max() < 1e-6 * run.kinetic.max()
    # every= keeps one sample in K; rk45 agrees with rk4 at the kept samples.
    sparse = rodyn.simulate(model, Q0_UR5, None, 0.2, 1e-3, "rk45", rtol=1e-11, atol=1e-11, every=10)
    assert sparse.t.shape == (21,)
    np.testing.assert_allclose(sparse.q, q[::10], atol=1e-8)


def test_a_python_callable_controller_equals_the_builtin_pd():
    model = rodyn.load("ur5")
    target = np.array([0.5, -0.8, 1.0, 0.2, -0.3, 0.6])
    calls = []

    def pd(t, q, qd):
        calls.append(t)
        return 200.0 * (target - q) - 30.0 * qd + rodyn.gravity(model, q)

    mine = rodyn.simulate(model, np.zeros(6), np.zeros(6), 0.5, 1e-3, "rk4", pd)
    builtin = rodyn.simulate(model, np.zeros(6), np.zeros(6), 0.5, 1e-3, "rk4", ("pd", 200.0, 30.0, target))
    np.testing.assert_allclose(mine.q, builtin.q, atol=1e-12)
    np.testing.assert_allclose(mine.tau, builtin.tau, atol=1e-9)
    assert len(calls) == 4 * 500 + 1  # four stages per step, and the last sample
    assert np.abs(mine.q[-1] - target).max() < np.abs(target).max()


def test_errors_in_the_callable_propagate():
    model = rodyn.load("two-link")

    class Boom(Exception):
        pass

    def raises(t, q, qd):
        if t > 0.05:
            raise Boom(f"at {t}")
        return np.zeros(2)

    with pytest.raises(Boom, match="at 0.05"):
        rodyn.simulate(model, [0.3, -0.5], [0, 0], 1.0, 1e-3, "rk4", raises)
    with pytest.raises(ValueError, match=r"must return 2 torques \(shape \(2,\)\), got shape \(3,\)"):
        rodyn.simulate(model, [0.3, -0.5], [0, 0], 1.0, 1e-3, "rk4", lambda t, q, qd: np.zeros(3))
    with pytest.raises(ValueError, match="controller result"):
        rodyn.simulate(model, [0.3, -0.5], [0, 0], 1.0, 1e-3, "rk4", lambda t, q, qd: "no")
    # A NaN torque is a divergence naming the time and the joint.
    with pytest.raises(rodyn.SimulationError, match=r"t = 0 s: tau of joint 2 \(`elbow`\) is NaN"):
        rodyn.simulate(model, [0.3, -0.5], [0, 0], 1.0, 1e-3, "rk4", lambda t, q, qd: np.array([0.0, np.nan]))


def test_friction_effort_and_limits_of_the_model(damped):
    # The first qdd is aba with tau - b qd - c sign(qd): model friction by default.
    first = lambda **kw: rodyn.simulate(damped, [0.2], [2.0], 0.0, 1e-3, **kw).qdd[0, 0]
    aba = lambda tau: rodyn.aba(damped, [0.2], [2.0], [tau])[0]
    assert first() == pytest.approx(aba(-0.8 * 2 - 0.3), abs=1e-12)
    assert first(friction="none") == pytest.approx(aba(0.0), abs=1e-12)
    assert first(damping=[0.1]) == pytest.approx(aba(-0.2 - 0.3), abs=1e-12)
    assert first(friction="none", coulomb=[1.0]) == pytest.approx(aba(-1.0), abs=1e-12)
    run = rodyn.simulate(damped, [0.0], [0.0], 0.01, 1e-3, controller=("constant", [10.0]), saturate=True)
    np.testing.assert_array_equal(run.tau, 2.5)
    run = rodyn.simulate(damped, [0.0], [0.0], 0.01, 1e-3, controller=("constant", [10.0]), saturate=[4.0])
    np.testing.assert_array_equal(run.tau, 4.0)
    with pytest.raises(rodyn.SimulationError, match=r"joint 1 \(`swing`\) reached its upper limit 1.2 rad"):
        rodyn.simulate(damped, [0.0], [0.0], 3.0, 1e-3, friction="none", limits="stop")
    clamped = rodyn.simulate(damped, [0.0], [0.0], 5.0, 1e-3, limits="clamp")
    assert 1.2 < clamped.q[-1, 0] < 1.21 and abs(clamped.qd[-1, 0]) < 1e-6
    with pytest.raises(ValueError, match="gives no effort limits"):
        rodyn.simulate(rodyn.load("two-link"), [0, 0], [0, 0], 1.0, 1e-3, saturate=True)


def test_torque_profile_and_trajectory_with_computed_torque():
    model = rodyn.load("two-link")
    run = rodyn.simulate(model, [0.3, -0.5], None, 0.5, 0.01, controller=("torque", [0.1, 0.3], [[0, 1], [2, -1]]))
    u = np.clip((run.t - 0.1) / 0.2, 0, 1)
    np.testing.assert_allclose(run.tau, np.stack([2 * u, 1 - 2 * u], axis=1), atol=1e-12)
    via = [[0.0, 0.0], [0.8, -0.6], [-0.3, 0.4]]
    traj = rodyn.trajectory(via, [0.0, 1.0, 2.2], profile="quintic", rate=100)
    assert traj.t[0] == 0.0 and traj.t[-1] == 2.2 and traj.q.shape == (len(traj.t), 2)
    np.testing.assert_allclose(traj.q[100], via[1], atol=1e-15)
    # qd and qdd are the derivatives of q (central differences inside the segments).
    h = traj.t[1] - traj.t[0]
    np.testing.assert_allclose((traj.q[2:] - traj.q[:-2]) / (2 * h), traj.qd[1:-1], atol=2e-3)
    # The torques of the motion (inverse dynamics) drive the arm along it; computed torque tracks it.
    tau = rodyn.rnea(model, traj.q, traj.qd, traj.qdd)
    assert np.abs(tau).max() > 1.0
    ct = rodyn.simulate(
        model, traj.q[0], traj.qd[0], 2.5, 1e-3, controller=("computed-torque", traj.t, traj.q, traj.qd, traj.qdd)
    )
    ref = rodyn.trajectory(via, [0.0, 1.0, 2.2], rate=1000)
    assert np.abs(ct.q[: len(ref.t)] - ref.q).max() < 1e-6
    # The CLI's rate default profile and times default 0, 1, ...
    assert rodyn.trajectory(via, rate=2).t.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]


def test_energy_growth_is_a_simulation_error():
    model = rodyn.load("two-link")
    with pytest.raises(rodyn.SimulationError, match="blew up at t = .* fastest joint is"):
        rodyn.simulate(model, [0.3, -0.5], [0, 0], 100.0, 0.02, "semi-implicit-euler")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"q0": [0.0]}, r"q0: expected shape \(2,\), got \(1,\)"),
        ({"q0": [0.0, np.nan]}, "q0: value 1 .* not finite"),
        ({"integrator": "euler"}, "integrator: unknown `euler`"),
        ({"controller": "pd"}, "controller: unknown name `pd`"),
        ({"controller": ("pd", 1.0)}, r"controller \(\"pd\", ...\): expected 3 parameters, got 1"),
        ({"controller": ("constant", [1.0])}, r"controller constant: tau: expected shape \(2,\)"),
        ({"controller": ("torque", [0.0, 0.0], [[0, 0], [0, 0]])}, "strictly increasing"),
        ({"controller": 3}, "controller: expected None"),
        ({"dt": 0.0}, "dt: must be finite and > 0"),
        ({"duration": -1.0}, "duration"),
        ({"friction": "some"}, "friction: unknown"),
        ({"limits": "bounce"}, "limits: unknown"),
        ({"damping": [-1.0, 0.0]}, "damping: value 1 must be ≥ 0"),
        ({"every": 0}, "every"),
        ({"duration": 1e6, "dt": 1e-6}, "would return"),
    ],
)
def test_bad_input_is_a_value_error(kwargs, message):
    model = rodyn.load("two-link")
    args = {"q0": [0.3, -0.5], "qd0": [0.0, 0.0], "duration": 1.0, "dt": 1e-3}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        rodyn.simulate(model, **args)


def test_trajectory_bad_input():
    with pytest.raises(ValueError, match="at least two way points"):
        rodyn.trajectory([[0.0]], rate=10)
    with pytest.raises(ValueError, match=r"times: expected shape \(2,\)"):
        rodyn.trajectory([[0.0], [1.0]], [0.0], rate=10)
    with pytest.raises(ValueError, match="strictly increasing"):
        rodyn.trajectory([[0.0], [1.0]], [1.0, 1.0], rate=10)
    with pytest.raises(ValueError, match="rate"):
        rodyn.trajectory([[0.0], [1.0]], rate=0.0)
    with pytest.raises(ValueError, match="profile: unknown"):
        rodyn.trajectory([[0.0], [1.0]], rate=1.0, profile="spline")


def numpy_symplectic_euler(model, q, qd, dt, steps):
    """Symplectic Euler in (q, p = M q̇), implicit in p, written out in NumPy: M and g from
    rodyn.crba and rodyn.gravity, ∂K/∂q by central differences of rodyn.kinetic_energy."""
    n = model.nv

    def dk_dq(q, qd, eps=1e-6):
        e = np.eye(n) * eps
        return np.array([(rodyn.kinetic_energy(model, q + e[k], qd) - rodyn.kinetic_energy(model, q - e[k], qd))
                         / (2 * eps) for k in range(n)])

    q, qd = np.array(q, float), np.array(qd, float)
    p = rodyn.crba(model, q) @ qd
    out = [np.concatenate([q, qd])]
    for _ in range(steps):
        m, g = rodyn.crba(model, q), rodyn.gravity(model, q)
        v = qd.copy()
        for _ in range(30):
            p_next = p + dt * (dk_dq(q, v) - g)
            v = np.linalg.solve(m, p_next)
        q = q + dt * v
        p = p_next
        qd = np.linalg.solve(rodyn.crba(model, q), p)
        out.append(np.concatenate([q, qd]))
    return np.array(out)


def test_symplectic_euler_against_numpy():
    model = rodyn.load("two-link")
    run = rodyn.simulate(model, [0.3, -0.5], [0.2, -0.1], 0.2, 1e-3, "symplectic-euler")
    ref = numpy_symplectic_euler(model, [0.3, -0.5], [0.2, -0.1], 1e-3, 200)
    t, q, qd = run[0], run[1], run[2]
    assert len(t) == 201 and q[0].tolist() == [0.3, -0.5] and qd[0].tolist() == [0.2, -0.1]
    assert np.abs(np.hstack([q, qd]) - ref).max() < 1e-7
