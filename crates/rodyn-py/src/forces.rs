//! External forces: inverse and forward dynamics with forces on the bodies
//! (`rnea_with_forces`, `aba_with_forces`), the `fext=` of the derivatives, and
//! `wrench_at_frame`, which turns a wrench at a frame into such an array.
//!
//! `fext` is an array of shape (n, 6) — row i the spatial force that the environment applies on
//! body i (the body moved by joint i) in body i's frame, ``[fx, fy, fz, mx, my, mz]`` (N, then
//! N·m about the body-frame origin; Pinocchio's ``pin.Force`` layout, linear first) — applied to
//! every state, or (N, n, 6), one per state of a batch.

use crate::arrays::{check_states, compute, read, Kind};
use crate::dynamics::read_states;
use crate::errors::value_error;
use crate::model::PyModel;
use nalgebra::{DVector, Vector3};
use pyo3::prelude::*;
use rodyn::kinematics::wrench_at_frame as wrench_to_body;
use rodyn::spatial::Force;
use rodyn::{algorithms as alg, batch, Data, Model};

/// Adds the functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea_with_forces, m)?)?;
    m.add_function(wrap_pyfunction!(aba_with_forces, m)?)?;
    m.add_function(wrap_pyfunction!(wrench_at_frame, m)?)?;
    Ok(())
}

/// The external forces of a call: n per state, the same for every state or one set each.
pub struct ExtForces {
    forces: Vec<Force>,
    n: usize,
    per_state: bool,
}

impl ExtForces {
    /// Reads `fext` for a call on `count` states (`None`: one state) of an n-joint model.
    pub fn read(obj: &Bound<'_, PyAny>, n: usize, count: Option<usize>) -> PyResult<ExtForces> {
        let a = read(obj, "fext", false)?;
        let shape = a.shape().to_vec();
        let per_state = match (shape.as_slice(), count) {
            ([b, 6], _) if *b == n => false,
            ([c, b, 6], Some(count)) if *b == n && *c == count => true,
            _ => {
                let batch = count.map_or(String::new(), |c| format!(" or ({c}, {n}, 6), one per state"));
                return Err(value_error(format!(
                    "fext: expected shape ({n}, 6) (a force [fx, fy, fz, mx, my, mz] per body){batch}, got {shape:?}"
                )));
            }
        };
        let values = a.values();
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            return Err(value_error(format!(
                "fext: entry {k} (body {}, component {}) is {}, not finite",
                (k / 6) % n.max(1),
                ["fx", "fy", "fz", "mx", "my", "mz"][k % 6],
                values[k]
            )));
        }
        let forces = values.chunks_exact(6).map(force_from).collect();
        Ok(ExtForces { forces, n, per_state })
    }

    /// The forces of state k.
    pub fn of(&self, k: usize) -> &[Force] {
        if self.per_state {
            &self.forces[k * self.n..(k + 1) * self.n]
        } else {
            &self.forces
        }
    }
}

/// Inverse dynamics with external forces on the bodies:
/// tau = M(q) qdd + C(q, qd) qd + g(q) − Σ_i J_iᵀ fext_i (J_i: body i's Jacobian in its frame).
///
/// q, qd, qdd: shape (n,) or (N, n); ``fext``: (n, 6), row i ``[fx, fy, fz, mx, my, mz]`` the force
/// (N) and moment (N·m, about the body-frame origin) that the environment applies on body i, in
/// body i's frame, or (N, n, 6) per state (see ``wrench_at_frame`` for a wrench at a frame).
/// Returns tau of q's shape (into ``out`` if given). Same as Pinocchio's
/// ``pin.rnea(model, data, q, v, a, fext)``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, fext, *, out=None))]
pub fn rnea_with_forces<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    fext: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    with_forces(
        model,
        [(q, "q"), (qd, "qd"), (qdd, "qdd")],
        fext,
        out,
        alg::rnea_with_forces,
    )
}

/// Forward dynamics with external forces on the bodies:
/// qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q) + Σ_i J_iᵀ fext_i), the inverse of ``rnea_with_forces``.
///
/// q, qd, tau: shape (n,) or (N, n); ``fext`` as for ``rnea_with_forces``. Returns qdd of q's
/// shape (into ``out`` if given). Same as Pinocchio's ``pin.aba(model, data, q, v, tau, fext)``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, tau, fext, *, out=None))]
pub fn aba_with_forces<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    fext: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    with_forces(
        model,
        [(q, "q"), (qd, "qd"), (tau, "tau")],
        fext,
        out,
        alg::aba_with_forces,
    )
}

/// `rnea_with_forces` or `aba_with_forces`: (model, data, q, qd, qdd or tau, fext) → tau or qdd.
type WithForces = for<'d> fn(&Model, &'d mut Data, &[f64], &[f64], &[f64], &[Force]) -> &'d DVector<f64>;

/// The algorithm with external forces `algo(model, data, q, qd, x, fext)` (x = qdd or tau) on
/// one state or a batch, read and checked by [`read_states`] and dispatched like `dynamics.rs`.
fn with_forces<'py>(
    model: &Bound<'py, PyModel>,
    inputs: [(&Bound<'py, PyAny>, &str); 3],
    fext: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
    algo: WithForces,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let n = m.model.nv();
    let ([a, b, c], count) = read_states(n, inputs.map(|i| i.0), inputs.map(|i| i.1))?;
    let f = ExtForces::read(fext, n, count)?;
    let (a, b, c) = (a.values(), b.values(), c.values());
    let model_ref = &m.model;
    compute(
        model.py(),
        m,
        count,
        Kind::Vector,
        &[a, b, c],
        out,
        |d, r| r.copy_from_slice(algo(model_ref, d, a, b, c, f.of(0)).as_slice()),
        |r| {
            batch::for_each_state(
                count.unwrap_or(1),
                r,
                n,
                || Data::new(model_ref),
                |d, k, row| {
                    let s = k * n..(k + 1) * n;
                    row.copy_from_slice(algo(model_ref, d, &a[s.clone()], &b[s.clone()], &c[s], f.of(k)).as_slice());
                },
            )
        },
    )
}

/// A wrench applied at a frame as the ``fext`` array of ``rnea_with_forces``, ``aba_with_forces``
/// and the derivatives: shape (n, 6) for one state q (n,), (N, n, 6) for q (N, n); every row zero
/// but that of the frame's body (all zero for a frame on the fixed base). Sum several for several
/// wrenches.
///
/// ``wrench`` = ``[fx, fy, fz, mx, my, mz]``: the force (N) and moment (N·m) that the environment
/// applies at the frame, in ``convention`` — ``"world-aligned"`` (world axes, moment about the
/// frame origin), ``"local"`` (the frame's axes) or ``"world"`` (world axes, moment about the
/// world origin). Then ``rnea_with_forces(model, q, qd, qdd, fext)`` = ``rnea(...) − Jᵀ wrench``
/// with J = ``frame_jacobian(model, q, frame, convention)``. The derivatives hold ``fext`` fixed
/// in the bodies, which is a local wrench's behaviour.
#[pyfunction]
#[pyo3(signature = (model, q, frame, wrench, convention="world-aligned"))]
pub fn wrench_at_frame<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: crate::kinematics::FrameRef,
    wrench: &Bound<'py, PyAny>,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let py = model.py();
    let m = model.get();
    let model = &m.model;
    let n = model.nv();
    let q = read(q, "q", true)?;
    let count = check_states(n, &[("q", &q)])?;
    let f = crate::kinematics::frame_index(model, &frame)?;
    let conv = crate::kinematics::convention(convention)?;
    let w = read(wrench, "wrench", true)?;
    let (values, shape) = (w.values(), w.shape());
    if shape != [6] {
        return Err(value_error(format!(
            "wrench: expected shape (6,) ([fx, fy, fz, mx, my, mz]), got {shape:?}"
        )));
    }
    if let Some(k) = values.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!(
            "wrench: {} = {} is not finite",
            ["fx", "fy", "fz", "mx", "my", "mz"][k],
            values[k]
        )));
    }
    let wrench = force_from(values);
    let q = q.values();
    crate::kinematics::run(py, model, count, &[n, 6], |kd, k, out| {
        out.fill(0.0);
        if let Some((b, force)) = wrench_to_body(model, kd, &q[k * n..(k + 1) * n], f, &wrench, conv) {
            out[6 * b..6 * b + 6].copy_from_slice(&linear_first(&force));
        }
    })
}

/// ``[fx, fy, fz, mx, my, mz]`` (Pinocchio's layout, linear first) as a force.
fn force_from(w: &[f64]) -> Force {
    Force::new(Vector3::new(w[3], w[4], w[5]), Vector3::new(w[0], w[1], w[2]))
}

/// A force as ``[fx, fy, fz, mx, my, mz]``.
fn linear_first(f: &Force) -> [f64; 6] {
    [f.f.x, f.f.y, f.f.z, f.n.x, f.n.y, f.n.z]
}
