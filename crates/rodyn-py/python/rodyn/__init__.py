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
"""

from ._rodyn import (
    LagrangeEulerTerms,
    Model,
    ModelWarning,
    __version__,
    aba,
    coriolis_matrix,
    crba,
    equations,
    forward_dynamics_cholesky,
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
    set_num_threads,
)

inverse_dynamics = rnea
forward_dynamics = aba
mass_matrix = crba

__all__ = [
    "LagrangeEulerTerms",
    "Model",
    "ModelWarning",
    "__version__",
    "aba",
    "coriolis_matrix",
    "crba",
    "equations",
    "forward_dynamics",
    "forward_dynamics_cholesky",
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
    "set_num_threads",
]
