//! The lecture's Lagrange–Euler engine: D, h, C, tau, K, P (and h_icd on request).

use crate::arrays::{check_states, read};
use crate::errors::rodyn_err;
use crate::model::PyModel;
use crate::threads;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use rodyn::lagrange_euler::{self as le, LeData};

/// The Lagrange–Euler terms of one state (arrays as documented) or of N states (each with a
/// leading axis N): ``tau = D @ qdd + h + C``.
///
/// Attributes: ``D`` the inertia term D(q) (n, n); ``h`` the Coriolis and centrifugal term
/// h(q, qd) (n,), N·m or N; ``C`` the gravity term C(q) (n,); ``tau`` (n,); ``K`` and ``P`` the
/// kinetic and potential energies, J (floats, or (N,)); ``h_icd`` the coefficients with
/// h_i = Σ_c Σ_d h_icd qd_c qd_d, shape (n, n, n), or ``None`` unless asked for.
#[pyclass(frozen, name = "LagrangeEulerTerms", module = "rodyn")]
pub struct Terms {
    #[pyo3(get, name = "D")]
    d: Py<PyAny>,
    #[pyo3(get)]
    h: Py<PyAny>,
    #[pyo3(get, name = "C")]
    c: Py<PyAny>,
    #[pyo3(get)]
    tau: Py<PyAny>,
    #[pyo3(get, name = "K")]
    k: Py<PyAny>,
    #[pyo3(get, name = "P")]
    p: Py<PyAny>,
    #[pyo3(get)]
    h_icd: Option<Py<PyAny>>,
}

#[pymethods]
impl Terms {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let shape = self.d.bind(py).getattr("shape")?.repr()?;
        Ok(format!(
            "<rodyn.LagrangeEulerTerms D{shape}, h, C, tau, K, P{}>",
            if self.h_icd.is_some() { ", h_icd" } else { "" }
        ))
    }
}

/// Values per state in the packed layout [D (row-major), h, C, tau, K, P, h_icd?].
fn width(n: usize, with_h_icd: bool) -> usize {
    n * n + 3 * n + 2 + if with_h_icd { n * n * n } else { 0 }
}

/// One state's terms into `out` (packed layout of [`width`]).
fn fill(led: &mut LeData<f64>, q: &[f64], qd: &[f64], qdd: &[f64], with_h_icd: bool, out: &mut [f64]) {
    let n = q.len();
    le::inverse_dynamics(led, q, qd, qdd);
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = led.d[(i, j)];
        }
    }
    let (h, rest) = out[n * n..].split_at_mut(n);
    let (c, rest) = rest.split_at_mut(n);
    let (tau, rest) = rest.split_at_mut(n);
    h.copy_from_slice(led.h.as_slice());
    c.copy_from_slice(led.c.as_slice());
    tau.copy_from_slice(led.tau.as_slice());
    rest[0] = le::kinetic_energy(led, qd);
    rest[1] = le::potential_energy(led);
    if with_h_icd {
        for (k, x) in rest[2..].iter_mut().enumerate() {
            *x = led.h_icd(k / (n * n), (k / n) % n, k % n);
        }
    }
}

/// Part `[offset, offset + tail.product())` of every state of a packed buffer, as an array of
/// shape `tail` (one state) or `(N, *tail)`; a float for a scalar part of one state.
fn part<'py>(
    py: Python<'py>,
    packed: &[f64],
    count: Option<usize>,
    stride: usize,
    offset: usize,
    tail: &[usize],
) -> PyResult<Py<PyAny>> {
    let w: usize = tail.iter().product();
    let Some(count) = count else {
        if tail.is_empty() {
            return Ok(PyFloat::new(py, packed[offset]).into_any().unbind());
        }
        return Ok(PyArray1::from_slice(py, &packed[offset..offset + w])
            .reshape(tail.to_vec())?
            .into_any()
            .unbind());
    };
    let shape: Vec<usize> = std::iter::once(count).chain(tail.iter().copied()).collect();
    let a = PyArrayDyn::<f64>::zeros(py, shape, false);
    {
        let mut rw = a.readwrite();
        let values = rw.as_slice_mut().expect("a new array is contiguous");
        for (k, r) in values.chunks_exact_mut(w.max(1)).enumerate().take(count) {
            r.copy_from_slice(&packed[k * stride + offset..k * stride + offset + w]);
        }
    }
    Ok(a.into_any().unbind())
}

/// The lecture's Lagrange–Euler formulation, term by term: ``tau = D(q) qdd + h(q, qd) + C(q)``
/// with D_ic = Σ_j Tr(U_jc J_j U_jiᵀ), h_i = Σ_c Σ_d h_icd qd_c qd_d, C_i = Σ_j −m_j g U_ji r̄_j,
/// and the energies K and P.
///
/// q (rad or m), qd (rad/s or m/s), qdd (rad/s² or m/s², zeros if omitted): shape (n,) or (N, n).
/// ``h_icd=True`` adds the (n, n, n) coefficients h_icd. Returns a ``LagrangeEulerTerms``. The
/// engine costs O(n³) per state (O(n⁴) with h_icd): use ``rnea``/``crba`` for speed.
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd=None, *, h_icd=false))]
pub fn lagrange_euler_terms<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: Option<&Bound<'py, PyAny>>,
    h_icd: bool,
) -> PyResult<Terms> {
    let py = model.py();
    let m = &model.get().model;
    let n = m.nv();
    let (q, qd) = (read(q, "q", false)?, read(qd, "qd", false)?);
    let qdd = qdd.map(|a| read(a, "qdd", false)).transpose()?;
    let mut inputs = vec![("q", &q), ("qd", &qd)];
    if let Some(a) = &qdd {
        inputs.push(("qdd", a));
    }
    let count = check_states(n, &inputs)?;
    let (q, qd) = (q.values(), qd.values());
    let zeros = vec![0.0; n];
    let qdd: &[f64] = qdd.as_ref().map(|a| a.values()).unwrap_or(&zeros);
    let stride = width(n, h_icd);
    let mut packed = vec![0.0; count.unwrap_or(1) * stride];
    match count {
        None => fill(&mut LeData::new(m), q, qd, qdd, h_icd, &mut packed),
        Some(c) => {
            let qdd_k = |k: usize| if qdd.len() == n { qdd } else { &qdd[k * n..(k + 1) * n] };
            py.detach(|| {
                threads::install(|| {
                    rodyn::batch::for_each_state(
                        c,
                        &mut packed,
                        stride,
                        || LeData::new(m),
                        |led, k, out| {
                            let s = k * n..(k + 1) * n;
                            fill(led, &q[s.clone()], &qd[s], qdd_k(k), h_icd, out)
                        },
                    )
                })
            })
            .map_err(rodyn_err)?;
        }
    }
    let nn = n * n;
    Ok(Terms {
        d: part(py, &packed, count, stride, 0, &[n, n])?,
        h: part(py, &packed, count, stride, nn, &[n])?,
        c: part(py, &packed, count, stride, nn + n, &[n])?,
        tau: part(py, &packed, count, stride, nn + 2 * n, &[n])?,
        k: part(py, &packed, count, stride, nn + 3 * n, &[])?,
        p: part(py, &packed, count, stride, nn + 3 * n + 1, &[])?,
        h_icd: if h_icd {
            Some(part(py, &packed, count, stride, nn + 3 * n + 2, &[n, n, n])?)
        } else {
            None
        },
    })
}
