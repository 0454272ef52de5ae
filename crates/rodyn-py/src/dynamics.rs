//! The O(n) algorithms (RNEA, ABA, CRBA, ...) on one state or a batch.
//!
//! Each function reads its inputs with [`read`], checks them with
//! [`check_states`] (GIL held), then runs the single-state algorithm on the model's
//! workspace or the `rodyn::batch` function with the GIL released.

use crate::arrays::{check_states, compute, read, Kind};
use crate::model::PyModel;
use nalgebra::DMatrix;
use pyo3::prelude::*;
use rodyn::{algorithms as alg, batch};

/// Copies a matrix row-major.
fn row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.ncols();
    for (i, r) in out.chunks_exact_mut(n).enumerate() {
        for (j, x) in r.iter_mut().enumerate() {
            *x = m[(i, j)];
        }
    }
}

/// Inverse dynamics by the recursive Newton–Euler algorithm:
/// tau = M(q) qdd + C(q, qd) qd + g(q).
///
/// q (rad or m), qd (rad/s or m/s), qdd (rad/s² or m/s²): shape (n,) for one state or (N, n) for
/// N states (computed in parallel). Returns tau (N·m or N) of the same shape, into ``out`` if
/// given (a writeable C-contiguous float64 array of that shape sharing no memory with the
/// inputs, which is returned). Same as Pinocchio's ``pin.rnea(model, data, q, v, a)``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, *, out=None))]
pub fn rnea<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd, qdd) = (read(q, "q", true)?, read(qd, "qd", true)?, read(qdd, "qdd", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
    let (q, qd, qdd) = (q.values(), qd.values(), qdd.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[q, qd, qdd],
        out,
        |d, r| r.copy_from_slice(alg::rnea(&m.model, d, q, qd, qdd).as_slice()),
        |r| batch::rnea(&m.model, q, qd, qdd, r),
    )
}

/// Forward dynamics by the articulated-body algorithm:
/// qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q)).
///
/// q (rad or m), qd (rad/s or m/s), tau (N·m or N): shape (n,) or (N, n). Returns qdd (rad/s² or
/// m/s²) of the same shape (into ``out`` if given). Same as Pinocchio's ``pin.aba``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, tau, *, out=None))]
pub fn aba<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd, tau) = (read(q, "q", true)?, read(qd, "qd", true)?, read(tau, "tau", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd), ("tau", &tau)])?;
    let (q, qd, tau) = (q.values(), qd.values(), tau.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[q, qd, tau],
        out,
        |d, r| r.copy_from_slice(alg::aba(&m.model, d, q, qd, tau).as_slice()),
        |r| batch::aba(&m.model, q, qd, tau, r),
    )
}

/// Forward dynamics by the mass matrix's tree-sparse LTDL (Cholesky) factorization:
/// qdd = M(q)⁻¹ (tau − nle(q, qd)), the same result as ``aba``.
///
/// q, qd, tau: shape (n,) or (N, n). Returns qdd of the same shape (into ``out`` if given).
#[pyfunction]
#[pyo3(signature = (model, q, qd, tau, *, out=None))]
pub fn forward_dynamics_cholesky<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd, tau) = (read(q, "q", true)?, read(qd, "qd", true)?, read(tau, "tau", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd), ("tau", &tau)])?;
    let (q, qd, tau) = (q.values(), qd.values(), tau.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[q, qd, tau],
        out,
        |d, r| r.copy_from_slice(alg::forward_dynamics_cholesky(&m.model, d, q, qd, tau).as_slice()),
        |r| batch::forward_dynamics_cholesky(&m.model, q, qd, tau, r),
    )
}

/// The joint-space mass (inertia) matrix M(q) by the composite-rigid-body algorithm, full and
/// symmetric (kg·m², kg·m or kg by joint types).
///
/// q: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given). Same as
/// Pinocchio's ``pin.crba`` after symmetrizing.
#[pyfunction]
#[pyo3(signature = (model, q, *, out=None))]
pub fn crba<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let q = read(q, "q", true)?;
    let count = check_states(m.model.nv(), &[("q", &q)])?;
    let q = q.values();
    compute(
        model.py(),
        m,
        count,
        Kind::Matrix,
        &[q],
        out,
        // M is symmetric with both triangles filled: its column-major storage is row-major.
        |d, r| r.copy_from_slice(alg::crba(&m.model, d, q).as_slice()),
        |r| batch::crba(&m.model, q, r),
    )
}

/// The inverse mass matrix M(q)⁻¹ (symmetric), from the LTDL factorization of M.
///
/// q: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given). Pinocchio:
/// ``pin.computeMinverse``.
#[pyfunction]
#[pyo3(signature = (model, q, *, out=None))]
pub fn mass_matrix_inverse<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let q = read(q, "q", true)?;
    let count = check_states(m.model.nv(), &[("q", &q)])?;
    let q = q.values();
    compute(
        model.py(),
        m,
        count,
        Kind::Matrix,
        &[q],
        out,
        |d, r| row_major(alg::mass_matrix_inverse(&m.model, d, q), r),
        |r| batch::mass_matrix_inverse(&m.model, q, r),
    )
}

/// The Coriolis matrix C(q, qd), Christoffel-consistent: C qd = nle − g and Ṁ − 2C is
/// skew-symmetric (Pinocchio's ``pin.computeCoriolisMatrix``).
///
/// q, qd: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given);
/// C @ qd is the Coriolis and centrifugal torque (N·m or N).
#[pyfunction]
#[pyo3(signature = (model, q, qd, *, out=None))]
pub fn coriolis_matrix<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd) = (read(q, "q", true)?, read(qd, "qd", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd)])?;
    let (q, qd) = (q.values(), qd.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Matrix,
        &[q, qd],
        out,
        |d, r| row_major(alg::coriolis_matrix(&m.model, d, q, qd), r),
        |r| batch::coriolis_matrix(&m.model, q, qd, r),
    )
}

/// The gravity torques g(q) (N·m or N): the torques that hold the robot still at q
/// (the lecture's C vector; Pinocchio's ``pin.computeGeneralizedGravity``).
///
/// q: shape (n,) or (N, n). Returns the same shape (into ``out`` if given).
#[pyfunction]
#[pyo3(signature = (model, q, *, out=None))]
pub fn gravity<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let q = read(q, "q", true)?;
    let count = check_states(m.model.nv(), &[("q", &q)])?;
    let q = q.values();
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[q],
        out,
        |d, r| r.copy_from_slice(alg::gravity(&m.model, d, q).as_slice()),
        |r| batch::gravity(&m.model, q, r),
    )
}

/// The nonlinear effects C(q, qd) qd + g(q) (N·m or N): inverse dynamics at qdd = 0
/// (Pinocchio's ``pin.nonLinearEffects``).
///
/// q, qd: shape (n,) or (N, n). Returns the same shape (into ``out`` if given).
#[pyfunction]
#[pyo3(signature = (model, q, qd, *, out=None))]
pub fn nonlinear_effects<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd) = (read(q, "q", true)?, read(qd, "qd", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd)])?;
    let (q, qd) = (q.values(), qd.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[q, qd],
        out,
        |d, r| r.copy_from_slice(alg::nonlinear_effects(&m.model, d, q, qd).as_slice()),
        |r| batch::nonlinear_effects(&m.model, q, qd, r),
    )
}

/// The kinetic energy K = ½ qdᵀ M(q) qd, J.
///
/// q, qd: shape (n,) or (N, n). Returns a float for one state, shape (N,) for a batch (into
/// ``out`` if given: shape () or (N,)).
#[pyfunction]
#[pyo3(signature = (model, q, qd, *, out=None))]
pub fn kinetic_energy<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (q, qd) = (read(q, "q", true)?, read(qd, "qd", true)?);
    let count = check_states(m.model.nv(), &[("q", &q), ("qd", &qd)])?;
    let (q, qd) = (q.values(), qd.values());
    compute(
        model.py(),
        m,
        count,
        Kind::Scalar,
        &[q, qd],
        out,
        |d, r| r[0] = alg::kinetic_energy(&m.model, d, q, qd),
        |r| batch::kinetic_energy(&m.model, q, qd, r),
    )
}

/// The potential energy P = −Σ mᵢ gᵀ cᵢ (J, zero with every centre of mass at the base origin).
///
/// q: shape (n,) or (N, n). Returns a float for one state, shape (N,) for a batch (into ``out``
/// if given: shape () or (N,)).
#[pyfunction]
#[pyo3(signature = (model, q, *, out=None))]
pub fn potential_energy<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let q = read(q, "q", true)?;
    let count = check_states(m.model.nv(), &[("q", &q)])?;
    let q = q.values();
    compute(
        model.py(),
        m,
        count,
        Kind::Scalar,
        &[q],
        out,
        |d, r| r[0] = alg::potential_energy(&m.model, d, q),
        |r| batch::potential_energy(&m.model, q, r),
    )
}
