//! Analytical derivatives of inverse and forward dynamics (and M⁻¹) on one state or a batch.
//!
//! Inputs are read and checked like `dynamics.rs` (GIL held); one state runs on the model's
//! cached workspace, a batch with the GIL released on the batch thread pool
//! (`rodyn::batch::for_each_state`, one `Data` per task). The matrices of a state are computed
//! into one packed row-major buffer, then split into one NumPy array each.

use crate::arrays::{check_states, read};
use crate::errors::rodyn_err;
use crate::forces::ExtForces;
use crate::model::PyModel;
use crate::threads;
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rodyn::algorithms as alg;
use rodyn::Data;

/// Registers the functions of this file in the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(aba_derivatives, m)?)?;
    Ok(())
}

/// Copies the n × n matrices `ms` row-major one after the other into `out`.
fn pack(ms: &[&DMatrix<f64>], out: &mut [f64]) {
    for (m, o) in ms.iter().zip(out.chunks_exact_mut(m_len(ms))) {
        let n = m.nrows();
        for i in 0..n {
            for j in 0..n {
                o[i * n + j] = m[(i, j)];
            }
        }
    }
}

fn m_len(ms: &[&DMatrix<f64>]) -> usize {
    ms.first().map(|m| m.nrows() * m.ncols()).unwrap_or(0).max(1)
}

/// Runs `fill(data, k, packed_k)` (`parts` n × n matrices per state) on one state (`count`
/// `None`) or on every state of a batch, and returns the parts as a tuple of arrays of shape
/// (n, n) or (N, n, n).
fn matrices<'py, F>(
    py: Python<'py>,
    m: &PyModel,
    count: Option<usize>,
    parts: usize,
    fill: F,
) -> PyResult<Bound<'py, PyTuple>>
where
    F: Fn(&mut Data, usize, &mut [f64]) + Sync + Send,
{
    let n = m.model.nv();
    let nn = n * n;
    let stride = parts * nn;
    let mut packed = vec![0.0; count.unwrap_or(1) * stride];
    match count {
        None => m.with_data(|d| fill(d, 0, &mut packed)),
        Some(c) => py
            .detach(|| {
                threads::install(|| {
                    rodyn::batch::for_each_state(
                        c,
                        &mut packed,
                        stride,
                        || Data::new(&m.model),
                        |d, k, out| fill(d, k, out),
                    )
                })
            })
            .map_err(rodyn_err)?,
    }
    let mut arrays = Vec::with_capacity(parts);
    for p in 0..parts {
        let a = match count {
            None => PyArray1::from_slice(py, &packed[p * nn..(p + 1) * nn])
                .reshape(vec![n, n])?
                .into_any(),
            Some(c) => {
                let a = PyArrayDyn::<f64>::zeros(py, vec![c, n, n], false);
                {
                    let mut rw = a.readwrite();
                    let values = rw.as_slice_mut().expect("a new array is contiguous");
                    if nn > 0 {
                        for (k, r) in values.chunks_exact_mut(nn).enumerate() {
                            r.copy_from_slice(&packed[k * stride + p * nn..k * stride + (p + 1) * nn]);
                        }
                    }
                }
                a.into_any()
            }
        };
        arrays.push(a);
    }
    PyTuple::new(py, arrays)
}

/// The analytical derivatives of inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q):
/// ``(dtau_dq, dtau_dqd)``, entry [i, j] = ∂tau_i/∂q_j and ∂tau_i/∂qd_j (∂tau/∂qdd is
/// ``crba(model, q)``).
///
/// q (rad or m), qd (rad/s or m/s), qdd (rad/s² or m/s²): shape (n,) for one state or (N, n)
/// for N states (computed in parallel). Returns two arrays of shape (n, n) or (N, n, n); units
/// N·m/rad, N/m, ... and N·m·s/rad, N·s/m, ... by joint types. Same as Pinocchio's
/// ``pin.computeRNEADerivatives(model, data, q, v, a)`` (Carpentier & Mansard, RSS 2018).
/// ``fext``: external forces on the bodies, as for ``rnea_with_forces`` ((n, 6) or (N, n, 6)),
/// held fixed in the body frames (Pinocchio's ``computeRNEADerivatives(..., fext)``).
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, *, fext=None))]
pub fn rnea_derivatives<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let m = model.get();
    let n = m.model.nv();
    let (q, qd, qdd) = (read(q, "q", true)?, read(qd, "qd", true)?, read(qdd, "qdd", true)?);
    let count = check_states(n, &[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
    let fext = fext.map(|f| ExtForces::read(f, n, count)).transpose()?;
    let (q, qd, qdd) = (q.values(), qd.values(), qdd.values());
    matrices(model.py(), m, count, 2, |d, k, out| {
        let s = k * n..(k + 1) * n;
        let (q, qd, qdd) = (&q[s.clone()], &qd[s.clone()], &qdd[s]);
        let (dq, dqd) = match &fext {
            None => alg::rnea_derivatives(&m.model, d, q, qd, qdd),
            Some(f) => alg::rnea_derivatives_with_forces(&m.model, d, q, qd, qdd, f.of(k)),
        };
        pack(&[dq, dqd], out);
    })
}

/// The analytical derivatives of forward dynamics qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q)):
/// ``(dqdd_dq, dqdd_dqd, minv)``, entry [i, j] = ∂qdd_i/∂q_j, ∂qdd_i/∂qd_j, and M(q)⁻¹ =
/// ∂qdd/∂tau.
///
/// q (rad or m), qd (rad/s or m/s), tau (N·m or N): shape (n,) or (N, n). Returns three arrays of
/// shape (n, n) or (N, n, n). Same as Pinocchio's ``pin.computeABADerivatives(model, data, q, v,
/// tau)``; ``fext`` as for ``rnea_derivatives``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, tau, *, fext=None))]
pub fn aba_derivatives<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let m = model.get();
    let n = m.model.nv();
    let (q, qd, tau) = (read(q, "q", true)?, read(qd, "qd", true)?, read(tau, "tau", true)?);
    let count = check_states(n, &[("q", &q), ("qd", &qd), ("tau", &tau)])?;
    let fext = fext.map(|f| ExtForces::read(f, n, count)).transpose()?;
    let (q, qd, tau) = (q.values(), qd.values(), tau.values());
    matrices(model.py(), m, count, 3, |d, k, out| {
        let s = k * n..(k + 1) * n;
        let (q, qd, tau) = (&q[s.clone()], &qd[s.clone()], &tau[s]);
        let (dq, dqd, minv) = match &fext {
            None => alg::aba_derivatives(&m.model, d, q, qd, tau),
            Some(f) => alg::aba_derivatives_with_forces(&m.model, d, q, qd, tau, f.of(k)),
        };
        pack(&[dq, dqd, minv], out);
    })
}
