//! Frames and kinematics: the model's frames, forward kinematics (4 × 4 world poses), frame
//! Jacobians and their time derivatives, on one state or a batch.
//!
//! Inputs are read and checked like `dynamics.rs` ([`read`], [`check_states`], GIL held); a
//! batch runs with the GIL released on rodyn's thread pool, one `KinematicsData` per thread.

use crate::arrays::{check_states, read, Input};
use crate::errors::value_error;
use crate::model::PyModel;
use crate::threads;
use numpy::ndarray::IxDyn;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use rodyn::kinematics::{self as kin, FrameConvention, KinematicsData};
use rodyn::{Model, Transform};

/// Adds the functions of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(frames, m)?)?;
    m.add_function(wrap_pyfunction!(frame_id, m)?)?;
    m.add_function(wrap_pyfunction!(forward_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian_dot, m)?)?;
    m.add_function(wrap_pyfunction!(frame_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(frame_acceleration, m)?)?;
    Ok(())
}

/// A frame given as an index into ``frames(model)`` or as a name.
#[derive(FromPyObject)]
pub enum FrameRef {
    /// An index.
    Index(usize),
    /// A name.
    Name(String),
}

/// The frame index of `frame`, or a `ValueError` naming a few valid frames.
pub fn frame_index(model: &Model, frame: &FrameRef) -> PyResult<usize> {
    let count = model.frames().len();
    match frame {
        FrameRef::Index(k) if *k < count => Ok(*k),
        FrameRef::Index(k) => Err(value_error(format!(
            "frame: index {k} is out of range: {} has {count} frames",
            model.name()
        ))),
        FrameRef::Name(name) => model.frame_id(name).ok_or_else(|| {
            let shown: Vec<String> = model
                .frames()
                .iter()
                .rev()
                .take(8)
                .map(|f| format!("'{}'", f.name))
                .collect();
            value_error(format!(
                "frame: {} has no frame '{name}'; its {count} frames include {} (see rodyn.frames(model))",
                model.name(),
                shown.join(", ")
            ))
        }),
    }
}

/// ``"world-aligned"``, ``"local"`` or ``"world"``.
pub fn convention(name: &str) -> PyResult<FrameConvention> {
    FrameConvention::parse(name).ok_or_else(|| {
        value_error(format!(
            "convention: expected \"world-aligned\", \"local\" or \"world\", got {name:?}"
        ))
    })
}

/// A pose as a 4 × 4 homogeneous matrix, row-major.
fn homogeneous(t: &Transform, out: &mut [f64]) {
    let h = t.to_homogeneous();
    for (k, v) in out.iter_mut().enumerate() {
        *v = h[(k / 4, k % 4)];
    }
}

/// A 6 × n matrix (column-major storage) into `out`, row-major.
fn six_by_n(m: &nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let n = m.ncols();
    for (k, v) in out.iter_mut().enumerate() {
        *v = m[(k / n, k % n)];
    }
}

/// Runs `per_state(kd, k, result)` for every state k (one state: `count` None) into a new array
/// of shape `shape` (a leading N for a batch), `size` values per state; a batch with the GIL
/// released, in parallel.
pub(crate) fn run<'py, F>(
    py: Python<'py>,
    model: &Model,
    count: Option<usize>,
    shape: &[usize],
    per_state: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&mut KinematicsData, usize, &mut [f64]) + Sync,
{
    let size: usize = shape.iter().product();
    let mut full: Vec<usize> = count.into_iter().collect();
    full.extend_from_slice(shape);
    let mut values = vec![0.0; size * count.unwrap_or(1)];
    match count {
        None => per_state(&mut KinematicsData::new(model), 0, &mut values),
        // An empty batch (N = 0) or a model without joints (size 0) has nothing to compute.
        Some(_) if size == 0 => {}
        Some(_) => py.detach(|| {
            threads::install(|| {
                values
                    .par_chunks_mut(size)
                    .enumerate()
                    .for_each_init(|| KinematicsData::new(model), |kd, (k, out)| per_state(kd, k, out))
            })
        }),
    }
    Ok(PyArray1::from_vec(py, values).reshape(IxDyn(&full))?.into_any())
}

/// A frame function's common part: `frame` and `convention` resolved, the K state arrays read and
/// checked (`inputs`: array and argument name), then `per_state(model, kd, f, c, state, out)` for every
/// state through [`run`], `state[i]` being input i's n values of that state.
fn frame_states<'py, const K: usize, F>(
    model: &Bound<'py, PyModel>,
    frame: &FrameRef,
    convention: &str,
    inputs: [(&Bound<'py, PyAny>, &str); K],
    shape: &[usize],
    per_state: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut KinematicsData, usize, FrameConvention, [&[f64]; K], &mut [f64]) + Sync,
{
    let m = &model.get().model;
    let c = self::convention(convention)?;
    let f = frame_index(m, frame)?;
    let read_in = inputs
        .iter()
        .map(|(a, name)| read(a, name, true))
        .collect::<PyResult<Vec<_>>>()?;
    let named: Vec<(&str, &Input)> = inputs.iter().map(|(_, name)| *name).zip(&read_in).collect();
    let count = check_states(m.nv(), &named)?;
    let values: Vec<&[f64]> = read_in.iter().map(|a| a.values()).collect();
    let n = m.nv();
    run(model.py(), m, count, shape, |kd, k, out| {
        per_state(
            m,
            kd,
            f,
            c,
            std::array::from_fn(|i| &values[i][k * n..(k + 1) * n]),
            out,
        )
    })
}

/// The model's frames (URDF links and joints, DH links and ``tool``; Pinocchio's frames for a
/// URDF file, less its ``universe``), in order: a list of dicts with ``name``, ``kind``
/// (``"body"``, ``"joint"``, ``"fixed"`` or ``"tool"``), ``parent`` (the index of the joint whose
/// body carries the frame, ``None`` for the fixed base) and ``placement`` (the 4 × 4 pose in that
/// body's frame, m).
#[pyfunction]
pub fn frames<'py>(py: Python<'py>, model: &Bound<'py, PyModel>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let m = &model.get().model;
    m.frames()
        .iter()
        .map(|f| {
            let d = PyDict::new(py);
            d.set_item("name", &f.name)?;
            d.set_item("kind", f.kind.name())?;
            d.set_item("parent", f.parent)?;
            let mut h = vec![0.0; 16];
            homogeneous(&f.placement, &mut h);
            d.set_item("placement", PyArray1::from_vec(py, h).reshape([4, 4])?)?;
            Ok(d)
        })
        .collect()
}

/// The index of the frame called ``name`` in ``frames(model)``; ``ValueError`` (listing some
/// frames) if there is none.
#[pyfunction]
pub fn frame_id(model: &Bound<'_, PyModel>, name: String) -> PyResult<usize> {
    frame_index(&model.get().model, &FrameRef::Name(name))
}

/// World poses of the frames as 4 × 4 homogeneous matrices [[R, p], [0, 1]] (p in m).
///
/// q: shape (n,) for one state or (N, n) for N states. Without ``frame``: every frame, shape
/// (F, 4, 4) or (N, F, 4, 4) in ``frames(model)`` order; with ``frame`` (an index or a name): that
/// frame's, shape (4, 4) or (N, 4, 4). Pinocchio: ``forwardKinematics`` +
/// ``updateFramePlacements`` (``data.oMf``).
#[pyfunction]
#[pyo3(signature = (model, q, frame=None))]
pub fn forward_kinematics<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: Option<FrameRef>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = &model.get().model;
    let q = read(q, "q", true)?;
    let count = check_states(m.nv(), &[("q", &q)])?;
    let (q, n) = (q.values(), m.nv());
    match frame {
        Some(f) => {
            let f = frame_index(m, &f)?;
            run(model.py(), m, count, &[4, 4], |kd, k, out| {
                let pose = kin::forward_kinematics(m, kd, &q[k * n..(k + 1) * n])[f];
                homogeneous(&pose, out);
            })
        }
        None => {
            let nf = m.frames().len();
            run(model.py(), m, count, &[nf, 4, 4], |kd, k, out| {
                let poses = kin::forward_kinematics(m, kd, &q[k * n..(k + 1) * n]);
                for (pose, o) in poses.iter().zip(out.chunks_exact_mut(16)) {
                    homogeneous(pose, o);
                }
            })
        }
    }
}

/// The Jacobian J(q) of ``frame`` (an index or a name), shape (6, n) or (N, 6, n): rows vx, vy,
/// vz, wx, wy, wz (linear first, as Pinocchio), so that J @ qd is the frame velocity in
/// ``convention``: ``"world-aligned"`` (the frame origin's velocity and the angular velocity in
/// world axes; Pinocchio's LOCAL_WORLD_ALIGNED), ``"local"`` (the same in the frame's axes; LOCAL)
/// or ``"world"`` (spatial, at the world origin; WORLD). Pinocchio: ``computeFrameJacobian``.
#[pyfunction]
#[pyo3(signature = (model, q, frame, convention="world-aligned"))]
pub fn frame_jacobian<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: FrameRef,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let n = model.get().model.nv();
    frame_states(
        model,
        &frame,
        convention,
        [(q, "q")],
        &[6, n],
        |m, kd, f, c, [q], out| six_by_n(kin::frame_jacobian(m, kd, q, f, c), out),
    )
}

/// The time derivative dJ/dt(q, qd) of ``frame``'s Jacobian in ``convention`` (see
/// ``frame_jacobian``), shape (6, n) or (N, 6, n): then dJ/dt @ qd + J @ qdd is the frame's
/// acceleration in those coordinates — world-aligned, the classical acceleration of the frame
/// origin (gravity not included). Pinocchio: ``getFrameJacobianTimeVariation``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, frame, convention="world-aligned"))]
pub fn frame_jacobian_dot<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    frame: FrameRef,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let n = model.get().model.nv();
    frame_states(
        model,
        &frame,
        convention,
        [(q, "q"), (qd, "qd")],
        &[6, n],
        |m, kd, f, c, [q, qd], out| six_by_n(kin::frame_jacobian_dot(m, kd, q, qd, f, c).1, out),
    )
}

/// A motion as ``[vx, vy, vz, wx, wy, wz]`` (linear first, like the Jacobian's rows).
pub(crate) fn linear_first(m: &rodyn::spatial::Motion, out: &mut [f64]) {
    out.copy_from_slice(&[m.v.x, m.v.y, m.v.z, m.w.x, m.w.y, m.w.z]);
}

/// The velocity of ``frame`` in ``convention`` (see ``frame_jacobian``): ``[vx, vy, vz, wx, wy,
/// wz]`` = J(q) @ qd, the frame origin's velocity (m/s; world-aligned: world axes, local: frame
/// axes; world: of the body point at the world origin) and the angular velocity (rad/s); shape (6,)
/// or (N, 6). Pinocchio: ``getFrameVelocity``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, frame, convention="world-aligned"))]
pub fn frame_velocity<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    frame: FrameRef,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    frame_states(
        model,
        &frame,
        convention,
        [(q, "q"), (qd, "qd")],
        &[6],
        |m, kd, f, c, [q, qd], out| linear_first(&kin::frame_velocity(m, kd, q, qd, f, c), out),
    )
}

/// The classical acceleration of ``frame`` at (q, qd, qdd) in ``convention``: ``[ax, ay, az,
/// alpha_x, alpha_y, alpha_z]``, the second time derivative of the frame origin (m/s²; world-aligned:
/// world axes, local: frame axes; world: of the body point at the world origin) and the angular
/// acceleration (rad/s²); gravity not included; shape (6,) or (N, 6). World-aligned it equals
/// dJ/dt @ qd + J @ qdd. Pinocchio: ``getFrameClassicalAcceleration``.
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, frame, convention="world-aligned"))]
pub fn frame_acceleration<'py>(
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    frame: FrameRef,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let inputs = [(q, "q"), (qd, "qd"), (qdd, "qdd")];
    frame_states(
        model,
        &frame,
        convention,
        inputs,
        &[6],
        |m, kd, f, c, [q, qd, qdd], out| linear_first(&kin::frame_acceleration(m, kd, q, qd, qdd, f, c), out),
    )
}
