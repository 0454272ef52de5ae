"""rodyn: robot dynamics for fixed-base manipulators, from Rust, NumPy in and out.

Load a model, then call the algorithms on one state (arrays of shape (n,)) or on a batch of N
states (shape (N, n), computed in parallel on every core with the GIL released)::

    import numpy as np, rodyn
    model = rodyn.load("ur5")                       # or rodyn.Model.from_urdf("robot.urdf")
    q, qd, qdd = np.zeros(6), np.zeros(6), np.ones(6)
    tau = rodyn.rnea(model, q, qd, qdd)             # (6,)
    M = rodyn.crba(model, q)                        # (6, 6)
    taus = rodyn.rnea(model, np.random.rand(1000, 6), np.zeros((1000, 6)), np.zeros((1000, 6)))

Units are SI: q in rad or m, qd in rad/s or m/s, qdd in rad/s² or m/s², tau in N·m or N,
energies in J, gravity in m/s². Any array-like input is accepted (a C-contiguous float64 array is
read without a copy); ``out=`` reuses a result buffer. Bad input raises ``ValueError`` (a missing
model file ``FileNotFoundError``); loader warnings are ``rodyn.ModelWarning``.

Names follow Pinocchio where they mean the same; the aliases ``inverse_dynamics`` (= ``rnea``),
``forward_dynamics`` (= ``aba``) and ``mass_matrix`` (= ``crba``) read like the maths.

Frames (URDF links and joints, DH links and tool): ``frames(model)``, ``frame_id(model, name)``,
``forward_kinematics(model, q[, frame])`` (4 × 4 world poses), ``frame_jacobian(model, q, frame,
convention)`` (6 × n, rows vx, vy, vz, wx, wy, wz) and ``frame_jacobian_dot(model, q, qd, frame,
convention)``, ``frame_velocity(model, q, qd, frame, convention)`` and ``frame_acceleration(model,
q, qd, qdd, frame, convention)`` (classical, [linear, angular]), with ``convention``
``"world-aligned"`` (default), ``"local"`` or ``"world"``.

External forces: ``rnea_with_forces(model, q, qd, qdd, fext)``, ``aba_with_forces(model, q, qd,
tau, fext)`` and ``fext=`` of the derivatives take ``fext`` of shape (n, 6), row i the force and
moment ``[fx, fy, fz, mx, my, mz]`` on body i in its frame (or (N, n, 6) per state);
``wrench_at_frame(model, q, frame, wrench, convention)`` builds it from a wrench at a frame.
"""

from collections import namedtuple as _namedtuple

from . import _rodyn
from ._rodyn import (
    LagrangeEulerTerms,
    Model,
    ModelWarning,
    SimulationError,
    __version__,
    aba,
    aba_derivatives,
    aba_with_forces,
    coriolis_matrix,
    crba,
    equations,
    forward_dynamics_cholesky,
    forward_kinematics,
    frame_id,
    frame_jacobian,
    frame_acceleration,
    frame_jacobian_dot,
    frame_velocity,
    frames,
    get_num_threads,
    gravity,
    kinetic_energy,
    lagrange_euler_terms,
    load,
    mass_matrix_inverse,
    models,
    nonlinear_effects,
    potential_energy,
    rnea,
    rnea_derivatives,
    rnea_with_forces,
    set_num_threads,
    wrench_at_frame,
)
from ._rodyn import (  # the regressor and the inertial parameters
    inertia_from_parameters,
    parameters,
    parameters_from_inertia,
    parameters_from_pseudo_inertia,
    physical_consistency,
    pseudo_inertia,
    pseudo_inertia_entries,
    regressor,
    with_parameters,
)

inverse_dynamics = rnea
forward_dynamics = aba
mass_matrix = crba

#: A run of :func:`simulate`: t (N,) s; q, qd, qdd, tau (N, n); kinetic, potential (N,) J.
SimulationResult = _namedtuple("SimulationResult", "t q qd qdd tau kinetic potential")
#: A sampled trajectory of :func:`trajectory`: t (N,) s; q, qd, qdd (N, n).
TrajectorySamples = _namedtuple("TrajectorySamples", "t q qd qdd")
SimulationResult.__doc__ = (
    "A run of rodyn.simulate: t (N,) in s; q, qd, qdd (N, n) in rad or m (per s, per s²); tau (N, n) in "
    "N·m or N (the controller's, after saturation); kinetic, potential (N,) in J."
)
TrajectorySamples.__doc__ = "A sampled trajectory of rodyn.trajectory: t (N,) in s; q, qd, qdd (N, n)."


def simulate(
    model,
    q0,
    qd0,
    duration,
    dt,
    integrator="rk4",
    controller=None,
    *,
    rtol=1e-8,
    atol=1e-8,
    friction="model",
    damping=None,
    coulomb=None,
    saturate=None,
    limits="ignore",
    every=1,
):
    return SimulationResult(
        *_rodyn.simulate(
            model,
            q0,
            qd0,
            duration,
            dt,
            integrator,
            controller,
            rtol=rtol,
            atol=atol,
            friction=friction,
            damping=damping,
            coulomb=coulomb,
            saturate=saturate,
            limits=limits,
            every=every,
        )
    )


def trajectory(via, times=None, *, profile="quintic", rate):
    return TrajectorySamples(*_rodyn.trajectory(via, times, profile=profile, rate=rate))


simulate.__doc__ = _rodyn.simulate.__doc__.replace(
    "Returns ``(t, q, qd, qdd, tau, kinetic, potential)``", "Returns a ``SimulationResult`` ``(t, q, qd, qdd, tau, kinetic, potential)``"
)
trajectory.__doc__ = _rodyn.trajectory.__doc__.replace(
    "Returns ``(t, q, qd, qdd)``", "Returns a ``TrajectorySamples`` ``(t, q, qd, qdd)``"
)

__all__ = [
    "LagrangeEulerTerms",
    "Model",
    "ModelWarning",
    "SimulationError",
    "SimulationResult",
    "TrajectorySamples",
    "__version__",
    "aba",
    "aba_derivatives",
    "aba_with_forces",
    "coriolis_matrix",
    "crba",
    "equations",
    "forward_dynamics",
    "forward_dynamics_cholesky",
    "forward_kinematics",
    "frame_id",
    "frame_jacobian",
    "frame_acceleration",
    "frame_jacobian_dot",
    "frame_velocity",
    "frames",
    "get_num_threads",
    "gravity",
    "inverse_dynamics",
    "kinetic_energy",
    "lagrange_euler_terms",
    "load",
    "mass_matrix",
    "mass_matrix_inverse",
    "models",
    "nonlinear_effects",
    "potential_energy",
    "rnea",
    "rnea_derivatives",
    "rnea_with_forces",
    "set_num_threads",
    "wrench_at_frame",
    "inertia_from_parameters",
    "parameters",
    "parameters_from_inertia",
    "parameters_from_pseudo_inertia",
    "physical_consistency",
    "pseudo_inertia",
    "pseudo_inertia_entries",
    "regressor",
    "with_parameters",
    "simulate",
    "trajectory",
]
