"""Type stubs of rodyn (the native module rodyn._rodyn, re-exported by rodyn/__init__.py)."""

import os
from typing import Literal, Optional, Union, overload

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
