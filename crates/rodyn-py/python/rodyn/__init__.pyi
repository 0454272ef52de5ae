"""Type stubs of rodyn (the native module rodyn._rodyn, re-exported by rodyn/__init__.py)."""

import os
from typing import Callable, Literal, NamedTuple, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
__all__: list[str]

#: Anything NumPy reads as an array of numbers: ndarray (any dtype, any strides), list, tuple.
ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, os.PathLike[str]]

class ModelWarning(UserWarning):
    """A non-fatal finding of a model loader (e.g. an inertia that breaks the triangle inequality)."""

class Model:
    """A robot model: a fixed-base kinematic tree of revolute and prismatic joints with its link
    inertias and gravity. Immutable; load with ``Model.from_urdf``, ``Model.from_dh`` or
    ``rodyn.load``. Joint-space vectors have one value per joint, in ``joint_names`` order."""

    @staticmethod
    def from_urdf(path: PathLike) -> Model:
        """Loads a URDF file. FileNotFoundError if missing, ValueError if malformed/unsupported."""
    @staticmethod
    def from_dh(path: PathLike) -> Model:
        """Loads a DH table (TOML). FileNotFoundError if missing, ValueError if malformed/invalid."""
    def with_gravity(self, g: tuple[float, float, float] | list[float]) -> Model:
        """The same robot under another gravity vector (m/s², base frame)."""
    @property
    def name(self) -> str:
        """The model's name."""
    @property
    def nv(self) -> int:
        """Number of degrees of freedom n (one per joint)."""
    @property
    def joint_names(self) -> list[str]:
        """Joint names, in joint order."""
    @property
    def joint_types(self) -> list[str]:
        """``"revolute"`` or ``"prismatic"`` per joint."""
    @property
    def parents(self) -> list[Optional[int]]:
        """Parent joint index of each joint (None: on the base)."""
    @property
    def limits(self) -> list[Optional[tuple[float, float]]]:
        """Position limits (lower, upper) in rad or m, None where there is none."""
    @property
    def gravity(self) -> FloatArray:
        """Gravity in the base frame, m/s², shape (3,), read-only."""
    @property
    def masses(self) -> FloatArray:
        """Mass of each joint's body (fixed links merged), kg, shape (n,)."""
    @property
    def warnings(self) -> list[str]:
        """The loader's warnings (also issued as ModelWarning)."""
    @property
    def notes(self) -> list[str]:
        """The loader's remarks."""

class LagrangeEulerTerms:
    """The lecture's terms, ``tau = D @ qdd + h + C``; one state, or N states (leading axis N)."""

    @property
    def D(self) -> FloatArray:
        """Inertia term D(q), (n, n) or (N, n, n)."""
    @property
    def h(self) -> FloatArray:
        """Coriolis and centrifugal term h(q, qd), (n,) or (N, n), N·m or N."""
    @property
    def C(self) -> FloatArray:
        """Gravity term C(q), (n,) or (N, n), N·m or N."""
    @property
    def tau(self) -> FloatArray:
        """Joint torques/forces, (n,) or (N, n), N·m or N."""
    @property
    def K(self) -> Union[float, FloatArray]:
        """Kinetic energy, J: a float or (N,)."""
    @property
    def P(self) -> Union[float, FloatArray]:
        """Potential energy, J: a float or (N,)."""
    @property
    def h_icd(self) -> Optional[FloatArray]:
        """h_icd with h_i = Σ_cd h_icd qd_c qd_d, (n, n, n) or (N, n, n, n); None unless asked for."""

def load(spec: PathLike) -> Model:
    """A bundled model by name (see ``models()``) or a .urdf / .toml file."""

def models() -> dict[str, str]:
    """The bundled models, {name: description}."""

def set_num_threads(threads: Optional[int] = None) -> None:
    """Threads for batched calls; None: the default (every core or RAYON_NUM_THREADS)."""

def get_num_threads() -> int:
    """Threads batched calls use."""

# Every function takes one state (arrays of shape (n,)) or a batch (shape (N, n)) and returns the
# matching shape; ``out`` is a writeable C-contiguous float64 array of the result's shape sharing no
# memory with the inputs, filled and returned.

def rnea(model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """Inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q) (RNEA). (n,) or (N, n), N·m or N."""

def aba(model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """Forward dynamics qdd = M⁻¹ (tau − C qd − g) (ABA). (n,) or (N, n), rad/s² or m/s²."""

def forward_dynamics_cholesky(
    model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, out: Optional[FloatArray] = None
) -> FloatArray:
    """Forward dynamics by the LTDL factorization of M. (n,) or (N, n)."""

def crba(model: Model, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """Mass matrix M(q) (CRBA), full symmetric. (n, n) or (N, n, n)."""

def mass_matrix_inverse(model: Model, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """M(q)⁻¹. (n, n) or (N, n, n)."""

def rnea_with_forces(
    model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, fext: ArrayLike, *, out: Optional[FloatArray] = None
) -> FloatArray:
    """Inverse dynamics with external forces fext (n, 6) or (N, n, 6), row i [fx, fy, fz, mx, my, mz] on body i
    in its frame: tau = rnea − Σ J_iᵀ fext_i. (n,) or (N, n)."""

def aba_with_forces(
    model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, fext: ArrayLike, *, out: Optional[FloatArray] = None
) -> FloatArray:
    """Forward dynamics with external forces (as rnea_with_forces), its inverse. (n,) or (N, n)."""

def wrench_at_frame(
    model: Model, q: ArrayLike, frame: FrameRef, wrench: ArrayLike, convention: Convention = "world-aligned"
) -> FloatArray:
    """A wrench [fx, fy, fz, mx, my, mz] at a frame as the fext array (n, 6) or (N, n, 6) of rnea_with_forces."""

def rnea_derivatives(
    model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, fext: Optional[ArrayLike] = None
) -> Tuple[FloatArray, FloatArray]:
    """Analytical (dtau_dq, dtau_dqd) of inverse dynamics, [i, j] = ∂tau_i/∂x_j. (n, n) or (N, n, n) each."""

def aba_derivatives(
    model: Model, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, fext: Optional[ArrayLike] = None
) -> Tuple[FloatArray, FloatArray, FloatArray]:
    """Analytical (dqdd_dq, dqdd_dqd, minv) of forward dynamics, [i, j] = ∂qdd_i/∂x_j; minv = M(q)⁻¹ = ∂qdd/∂tau.
    (n, n) or (N, n, n) each."""

def coriolis_matrix(model: Model, q: ArrayLike, qd: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """Coriolis matrix C(q, qd), Christoffel-consistent. (n, n) or (N, n, n)."""

def gravity(model: Model, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """Gravity torques g(q). (n,) or (N, n), N·m or N."""

def nonlinear_effects(model: Model, q: ArrayLike, qd: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
    """C(q, qd) qd + g(q). (n,) or (N, n), N·m or N."""

@overload
def kinetic_energy(model: Model, q: ArrayLike, qd: ArrayLike, *, out: None = None) -> Union[float, FloatArray]: ...
@overload
def kinetic_energy(model: Model, q: ArrayLike, qd: ArrayLike, *, out: FloatArray) -> FloatArray: ...
def kinetic_energy(model: Model, q: ArrayLike, qd: ArrayLike, *, out: Optional[FloatArray] = None) -> Union[float, FloatArray]:
    """½ qdᵀ M qd, J: a float for one state, (N,) for a batch."""

@overload
def potential_energy(model: Model, q: ArrayLike, *, out: None = None) -> Union[float, FloatArray]: ...
@overload
def potential_energy(model: Model, q: ArrayLike, *, out: FloatArray) -> FloatArray: ...
def potential_energy(model: Model, q: ArrayLike, *, out: Optional[FloatArray] = None) -> Union[float, FloatArray]:
    """−Σ mᵢ gᵀ cᵢ, J: a float for one state, (N,) for a batch."""

def lagrange_euler_terms(
    model: Model, q: ArrayLike, qd: ArrayLike, qdd: Optional[ArrayLike] = None, *, h_icd: bool = False
) -> LagrangeEulerTerms:
    """The lecture's Lagrange–Euler terms D, h, C, tau, K, P (and h_icd on request)."""

# ---- frames and kinematics

#: A frame: its index in ``frames(model)`` or its name.
FrameRef = Union[int, str]
#: ``"world-aligned"`` (Pinocchio's LOCAL_WORLD_ALIGNED), ``"local"`` (LOCAL) or ``"world"`` (WORLD).
Convention = str

def frames(model: Model) -> list[dict]:
    """The model's frames, in order: dicts with ``name``, ``kind`` ("body", "joint", "fixed",
    "tool"), ``parent`` (joint index carrying the frame, None: the base) and ``placement`` (4 × 4
    pose in that body's frame, m)."""

def frame_id(model: Model, name: str) -> int:
    """The index of the frame called ``name``; ValueError (listing some frames) if none."""

def forward_kinematics(model: Model, q: ArrayLike, frame: Optional[FrameRef] = None) -> FloatArray:
    """World poses as 4 × 4 homogeneous matrices: every frame, (F, 4, 4) or (N, F, 4, 4); or one
    frame, (4, 4) or (N, 4, 4)."""

def frame_jacobian(model: Model, q: ArrayLike, frame: FrameRef, convention: Convention = "world-aligned") -> FloatArray:
    """J(q) of a frame, (6, n) or (N, 6, n), rows vx, vy, vz, wx, wy, wz."""

def frame_jacobian_dot(
    model: Model, q: ArrayLike, qd: ArrayLike, frame: FrameRef, convention: Convention = "world-aligned"
) -> FloatArray:
    """dJ/dt(q, qd) of a frame, (6, n) or (N, 6, n); world-aligned, dJ/dt @ qd + J @ qdd is the
    classical acceleration of the frame origin."""

def frame_velocity(
    model: Model, q: ArrayLike, qd: ArrayLike, frame: FrameRef, convention: Convention = "world-aligned"
) -> FloatArray:
    """Frame velocity J @ qd, [vx, vy, vz, wx, wy, wz]. (6,) or (N, 6)."""

def frame_acceleration(
    model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, frame: FrameRef, convention: Convention = "world-aligned"
) -> FloatArray:
    """Classical frame acceleration (gravity not included), [ax, ay, az, alpha_x, alpha_y, alpha_z]. (6,) or (N, 6)."""
class SimulationError(RuntimeError):
    """A run that stopped before its end: diverged or blew up (energy growth), a position limit
    reached with limits="stop", or the adaptive step underflowed; the message names time and joint."""

class SimulationResult(NamedTuple):
    """A run of simulate: t (N,) s; q, qd, qdd, tau (N, n); kinetic, potential (N,) J."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau: FloatArray
    kinetic: FloatArray
    potential: FloatArray

class TrajectorySamples(NamedTuple):
    """A sampled trajectory of trajectory: t (N,) s; q, qd, qdd (N, n)."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray

#: None / "passive", ("constant", tau), ("torque", t, tau), ("pd", kp, kd, q_target),
#: ("computed-torque", t, q, qd, qdd[, kp, kd]), or a callable controller(t, q, qd) -> tau.
ControllerSpec = Union[None, str, tuple, Callable[[float, FloatArray, FloatArray], ArrayLike]]

def simulate(
    model: Model,
    q0: ArrayLike,
    qd0: Optional[ArrayLike],
    duration: float,
    dt: float,
    integrator: str = "rk4",
    controller: ControllerSpec = None,
    *,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    friction: str = "model",
    damping: Optional[ArrayLike] = None,
    coulomb: Optional[ArrayLike] = None,
    saturate: Union[None, bool, ArrayLike] = None,
    limits: str = "ignore",
    every: int = 1,
) -> SimulationResult:
    """Forward-dynamics run from (q0, qd0) for duration s, sampled every dt s (integrator
    "semi-implicit-euler", "rk4" or "rk45"). friction "model"/"none", damping/coulomb (n,) override;
    saturate True (model's effort limits) or (n,); limits "ignore"/"stop"/"clamp". Raises
    SimulationError when the run diverges, blows up or (limits="stop") reaches a limit."""

def trajectory(
    via: ArrayLike, times: Optional[ArrayLike] = None, *, profile: str = "quintic", rate: float
) -> TrajectorySamples:
    """Way points via (K, n) reached at times (K,) (default 0, 1, ...), profile "cubic", "quintic" or
    "trapezoidal", sampled at rate Hz (the last time always a sample)."""
def equations(
    model: PathLike,
    params: Literal["numeric", "symbolic"] = "numeric",
    fmt: Literal["text", "latex", "python", "rust", "c"] = "text",
    what: Literal["tau", "D", "h", "C", "all"] = "tau",
    *,
    steps: bool = False,
    form: Literal["best", "closed", "newton-euler"] = "best",
) -> str:
    """The closed-form equations of motion as ``rodyn equations`` prints them (same text)."""

inverse_dynamics = rnea
forward_dynamics = aba
mass_matrix = crba

# The joint-torque regressor and the inertial parameters (rodyn::parameters). Per body, params
# "pinocchio": [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] (body frame, I about its
# origin); "pseudo-inertia": [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of J = ∫ r rᵀ dm.

def regressor(model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, params: str = "pinocchio") -> FloatArray:
    """Y(q, qd, qdd) with tau = Y @ parameters(model, params=params). (n, 10n) or (N, n, 10n)."""

def parameters(model: Model, *, params: str = "pinocchio") -> FloatArray:
    """The inertial parameters of every body, concatenated in joint order, (10n,)."""

def with_parameters(model: Model, pi: ArrayLike, *, params: str = "pinocchio") -> Model:
    """The same robot with the bodies of ``pi`` (10n values). ValueError naming body and parameter."""

def parameters_from_inertia(mass: float, com: ArrayLike, inertia: ArrayLike) -> FloatArray:
    """π (10,) of mass (kg), com (3,) m and inertia (3, 3) kg·m² about the com."""

def inertia_from_parameters(pi: ArrayLike) -> tuple[float, FloatArray, FloatArray]:
    """(mass, com (3,), inertia (3, 3) about the com) of π. ValueError if no body has it."""

def pseudo_inertia(pi: ArrayLike) -> FloatArray:
    """The pseudo-inertia J = ∫ r rᵀ dm, (4, 4), of π."""

def parameters_from_pseudo_inertia(J: ArrayLike) -> FloatArray:
    """π (10,) of a pseudo-inertia J (4, 4)."""

def pseudo_inertia_entries(J: ArrayLike) -> FloatArray:
    """[J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of J (4, 4)."""

def physical_consistency(pi: ArrayLike) -> str:
    """"proper" (J ≻ 0) or "degenerate" (J ⪰ 0, singular); ValueError when J is not ⪰ 0."""
