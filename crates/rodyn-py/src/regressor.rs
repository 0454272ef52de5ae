//! The joint-torque regressor (one state or a batch), the model's inertial parameters, and the
//! conversions between the parametrisations of one body (see `rodyn::parameters`).

use crate::arrays::{check_states, read};
use crate::errors::{rodyn_err, value_error};
use crate::model::PyModel;
use crate::threads;
use nalgebra::{DMatrix, Matrix3, Matrix4, Vector3};
use numpy::ndarray::IxDyn;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use rodyn::parameters::{self as params, Consistency, PARAMETERS_PER_BODY};
use rodyn::{algorithms as alg, batch, Data, Inertia, Model};

/// The parametrisation named by `params=`.
#[derive(Clone, Copy)]
enum Params {
    Pinocchio,
    PseudoInertia,
}

fn parse_params(s: &str) -> PyResult<Params> {
    match s {
        "pinocchio" => Ok(Params::Pinocchio),
        "pseudo-inertia" | "pseudo_inertia" => Ok(Params::PseudoInertia),
        _ => Err(value_error(format!(
            "params: expected \"pinocchio\" or \"pseudo-inertia\", got {s:?}"
        ))),
    }
}

/// The regressor of one state, row-major, into `out` (n·10n values).
fn eval(p: Params, model: &Model, d: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
    let y: &DMatrix<f64> = match p {
        Params::Pinocchio => alg::regressor(model, d, q, qd, qdd),
        Params::PseudoInertia => alg::pseudo_inertia_regressor(model, d, q, qd, qdd),
    };
    let cols = y.ncols();
    for (i, row) in out.chunks_exact_mut(cols.max(1)).enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = y[(i, k)];
        }
    }
}

/// The joint-torque regressor Y(q, qd, qdd): tau = Y @ parameters(model, params=params).
///
/// q (rad or m), qd, qdd: shape (n,) for one state or (N, n) for N states (computed in parallel,
/// GIL released). Returns shape (n, 10 n) or (N, n, 10 n): row i is joint i, columns 10 b .. 10 b
/// + 10 the parameters of body b. ``params="pinocchio"`` (Pinocchio's
/// ``computeJointTorqueRegressor``: [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], body frame,
/// I about its origin) or ``"pseudo-inertia"`` (the entries [J44, J14, J24, J34, J11, J12, J22,
/// J13, J23, J33] of the lecture's J = ∫ r rᵀ dm).
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, *, params="pinocchio"))]
pub fn regressor<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    params: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let p = parse_params(params)?;
    let m = model.get();
    let n = m.model.nv();
    let (q, qd, qdd) = (read(q, "q", true)?, read(qd, "qd", true)?, read(qdd, "qdd", true)?);
    let count = check_states(n, &[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
    let (q, qd, qdd) = (q.values(), qd.values(), qdd.values());
    let py = model.py();
    let width = 10 * n * n;
    match count {
        None => {
            let fresh = PyArrayDyn::<f64>::zeros(py, IxDyn(&[n, 10 * n]), false);
            // SAFETY: the array was just created; no one else has a reference to it.
            let values = unsafe { fresh.as_slice_mut() }.expect("a new array is contiguous");
            m.with_data(|d| eval(p, &m.model, d, q, qd, qdd, values));
            Ok(fresh.into_any())
        }
        Some(c) => {
            let fresh = PyArrayDyn::<f64>::zeros(py, IxDyn(&[c, n, 10 * n]), false);
            // SAFETY: the array was just created; no one else has a reference to it until it is
            // returned.
            let values = unsafe { fresh.as_slice_mut() }.expect("a new array is contiguous");
            let model = &m.model;
            py.detach(|| {
                threads::install(|| {
                    batch::for_each_state(
                        c,
                        values,
                        width,
                        || Data::new(model),
                        |d, k, row| {
                            let s = k * n..(k + 1) * n;
                            eval(p, model, d, &q[s.clone()], &qd[s.clone()], &qdd[s], row)
                        },
                    )
                })
            })
            .map_err(rodyn_err)?;
            Ok(fresh.into_any())
        }
    }
}

/// The inertial parameters of every body, concatenated in joint order (10 n values, body frames;
/// kg, kg·m, kg·m²): Pinocchio's π (``params="pinocchio"``) or the pseudo-inertia entries
/// (``"pseudo-inertia"``), so that ``regressor(model, q, qd, qdd, params=p) @
/// parameters(model, params=p)`` is ``rnea(model, q, qd, qdd)``.
#[pyfunction]
#[pyo3(signature = (model, *, params="pinocchio"))]
pub fn parameters<'py>(model: &Bound<'py, PyModel>, params: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = parse_params(params)?;
    let pi = model.get().model.parameters();
    let v = match p {
        Params::Pinocchio => pi,
        Params::PseudoInertia => pi
            .chunks_exact(PARAMETERS_PER_BODY)
            .flat_map(|b| params::pseudo_inertia_entries_from_parameters(b.try_into().expect("10 per body")))
            .collect(),
    };
    Ok(PyArray1::from_vec(model.py(), v))
}

/// The same robot with the bodies of the parameters ``pi`` (10 n values in the order of
/// ``parameters(model, params=params)``). Raises ``ValueError`` naming the body and the
/// parameter for a wrong length, a non-finite value, a negative mass, a first moment without
/// mass or an inertia about the centre of mass that is not positive semi-definite (parameters
/// that break the triangle inequality load with a ``rodyn.ModelWarning``; test them with
/// ``physical_consistency``).
#[pyfunction]
#[pyo3(signature = (model, pi, *, params="pinocchio"))]
pub fn with_parameters(
    py: Python<'_>,
    model: &Bound<'_, PyModel>,
    pi: &Bound<'_, PyAny>,
    params: &str,
) -> PyResult<PyModel> {
    let p = parse_params(params)?;
    let v = vector(pi, "pi", None)?;
    let pi: Vec<f64> = match p {
        Params::Pinocchio => v,
        Params::PseudoInertia => v
            .chunks(PARAMETERS_PER_BODY)
            .flat_map(|b| match <&[f64; 10]>::try_from(b) {
                Ok(e) => params::parameters_from_pseudo_inertia_entries(e).to_vec(),
                Err(_) => b.to_vec(), // a short tail: with_parameters reports the length
            })
            .collect(),
    };
    let model = model.get().model.with_parameters(&pi).map_err(rodyn_err)?;
    PyModel::wrap(py, model)
}

/// The values of a 1-D array-like (of `len` values if given).
fn vector(obj: &Bound<'_, PyAny>, name: &str, len: Option<usize>) -> PyResult<Vec<f64>> {
    let a = read(obj, name, false)?;
    let ok = match (a.shape(), len) {
        ([m], Some(l)) => *m == l,
        ([_], None) => true,
        _ => false,
    };
    if !ok {
        let want = len.map_or("(k,)".to_string(), |l| format!("({l},)"));
        return Err(value_error(format!(
            "{name}: expected shape {want}, got {:?}",
            a.shape()
        )));
    }
    Ok(a.values().to_vec())
}

fn ten(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 10]> {
    let v = vector(obj, name, Some(10))?;
    Ok(v.try_into().expect("checked length"))
}

/// A (k, k) array-like, row-major.
fn square(obj: &Bound<'_, PyAny>, name: &str, k: usize) -> PyResult<Vec<f64>> {
    let a = read(obj, name, false)?;
    if a.shape() != [k, k] {
        return Err(value_error(format!(
            "{name}: expected shape ({k}, {k}), got {:?}",
            a.shape()
        )));
    }
    Ok(a.values().to_vec())
}

/// π = [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] (Pinocchio's order; I about the frame
/// origin) of a body of ``mass`` (kg), centre of mass ``com`` (3 values, m) and ``inertia`` about
/// the centre of mass ((3, 3), kg·m², classical signs as in URDF). Not validated.
#[pyfunction]
pub fn parameters_from_inertia<'py>(
    py: Python<'py>,
    mass: f64,
    com: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let c = vector(com, "com", Some(3))?;
    let i = square(inertia, "inertia", 3)?;
    let body = Inertia::new(mass, Vector3::from_column_slice(&c), Matrix3::from_row_slice(&i));
    Ok(PyArray1::from_slice(py, &body.parameters()))
}

/// (mass, com, inertia) of π: kg, (3,) m, (3, 3) kg·m² about the centre of mass. Raises
/// ``ValueError`` for a non-finite value, a negative mass or a first moment without mass.
#[pyfunction]
pub fn inertia_from_parameters<'py>(
    py: Python<'py>,
    pi: &Bound<'py, PyAny>,
) -> PyResult<(f64, Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>)> {
    let body = Inertia::from_parameters(&ten(pi, "pi")?, "pi").map_err(rodyn_err)?;
    let i = body.inertia.transpose(); // column-major storage of the transpose: row-major
    let inertia = PyArray1::from_slice(py, i.as_slice()).reshape([3, 3])?.into_any();
    Ok((body.mass, PyArray1::from_slice(py, body.com.as_slice()), inertia))
}

/// The lecture's pseudo-inertia J = ∫ r rᵀ dm ((4, 4), symmetric) of π (any π; no check).
#[pyfunction]
pub fn pseudo_inertia<'py>(py: Python<'py>, pi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let j = params::pseudo_inertia_from_parameters(&ten(pi, "pi")?);
    Ok(PyArray1::from_slice(py, j.transpose().as_slice())
        .reshape([4, 4])?
        .into_any())
}

/// π of a pseudo-inertia J ((4, 4); its upper triangle is read).
#[pyfunction]
pub fn parameters_from_pseudo_inertia<'py>(
    py: Python<'py>,
    j: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let j = Matrix4::from_row_slice(&square(j, "J", 4)?);
    Ok(PyArray1::from_slice(py, &params::parameters_from_pseudo_inertia(&j)))
}

/// The 10 entries [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of a pseudo-inertia J
/// ((4, 4); upper triangle read): the per-body parameters of ``params="pseudo-inertia"``.
#[pyfunction]
pub fn pseudo_inertia_entries<'py>(py: Python<'py>, j: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let j = Matrix4::from_row_slice(&square(j, "J", 4)?);
    Ok(PyArray1::from_slice(py, &params::pseudo_inertia_entries(&j)))
}

/// Physical consistency of π (Wensing et al. 2017: J ⪰ 0): ``"proper"`` (J ≻ 0, a body with
/// volume) or ``"degenerate"`` (J ⪰ 0 and singular: a point mass, rod, plate or massless body).
/// Raises ``ValueError`` with J's eigenvalues and the reason (negative mass, triangle inequality,
/// ...) when J is not positive semi-definite.
#[pyfunction]
pub fn physical_consistency(pi: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    match params::consistency(&ten(pi, "pi")?, "pi").map_err(rodyn_err)? {
        Consistency::Proper => Ok("proper"),
        Consistency::Degenerate => Ok("degenerate"),
    }
}

/// Adds this file's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(regressor, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(with_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_from_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_from_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(pseudo_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(parameters_from_pseudo_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(pseudo_inertia_entries, m)?)?;
    m.add_function(wrap_pyfunction!(physical_consistency, m)?)?;
    Ok(())
}
