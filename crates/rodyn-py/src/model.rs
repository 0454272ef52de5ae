//! `rodyn.Model`: an immutable robot model, with a cached workspace for single-state calls.

use crate::errors::{rodyn_err, value_error, warn_findings};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rodyn::Data;
use std::path::PathBuf;
use std::sync::Mutex;

/// A robot model: a fixed-base kinematic tree of revolute and prismatic joints with its link
/// inertias and gravity. Immutable; load it with ``Model.from_urdf(path)``,
/// ``Model.from_dh(path)`` or ``rodyn.load(name_or_path)``.
///
/// Joint-space vectors (q in rad or m, qd in rad/s or m/s, qdd in rad/s² or m/s², tau in N·m or N)
/// have one value per joint, in the order of ``joint_names`` (Pinocchio's order for URDF files).
/// Loader findings (e.g. a non-physical inertia that still loads) are issued as
/// ``rodyn.ModelWarning`` through Python's ``warnings`` module and kept in ``warnings``.
#[pyclass(frozen, name = "Model", module = "rodyn")]
pub struct PyModel {
    /// The model.
    pub model: rodyn::Model,
    /// The workspace of single-state calls (never held across a GIL release).
    data: Mutex<Data>,
}

impl PyModel {
    /// Wraps a model after issuing its warnings.
    pub fn wrap(py: Python<'_>, model: rodyn::Model) -> PyResult<PyModel> {
        warn_findings(py, &model)?;
        Ok(PyModel::new(model))
    }

    fn new(model: rodyn::Model) -> PyModel {
        let data = Mutex::new(Data::new(&model));
        PyModel { model, data }
    }

    /// Runs `f` with the model's workspace (or a fresh one if another thread holds it).
    pub fn with_data<T>(&self, f: impl FnOnce(&mut Data) -> T) -> T {
        match self.data.try_lock() {
            Ok(mut d) => f(&mut d),
            Err(_) => f(&mut Data::new(&self.model)),
        }
    }
}

#[pymethods]
impl PyModel {
    /// Loads a URDF file (revolute, continuous, prismatic and fixed joints; fixed links merged).
    ///
    /// Raises ``FileNotFoundError`` if the file does not exist, ``ValueError`` if it is malformed
    /// or describes something rodyn does not model.
    #[staticmethod]
    fn from_urdf(py: Python<'_>, path: PathBuf) -> PyResult<PyModel> {
        let model = rodyn::urdf::load_urdf_file(&path).map_err(rodyn_err)?;
        PyModel::wrap(py, model)
    }

    /// Loads a DH table (TOML: standard or modified convention, inertias or shapes; see rodyn's
    /// README).
    ///
    /// Raises ``FileNotFoundError`` if the file does not exist, ``ValueError`` if it is malformed
    /// or non-physical (negative mass, ...).
    #[staticmethod]
    fn from_dh(py: Python<'_>, path: PathBuf) -> PyResult<PyModel> {
        let model = rodyn::dh::load_dh_file(&path).map_err(rodyn_err)?;
        PyModel::wrap(py, model)
    }

    /// The same robot under another gravity vector ``g`` (3 values, m/s², base frame).
    fn with_gravity(&self, g: [f64; 3]) -> PyResult<PyModel> {
        let model = self
            .model
            .clone()
            .with_gravity(nalgebra::Vector3::from(g))
            .map_err(rodyn_err)?;
        Ok(PyModel::new(model))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of degrees of freedom n (= number of joints; every joint has one).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Joint names, in the model's joint order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Joint types, ``"revolute"`` or ``"prismatic"``, in joint order.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.model.joints().iter().map(|j| j.kind.name()).collect()
    }

    /// The parent joint index of each joint (``None``: mounted on the base).
    #[getter]
    fn parents(&self) -> Vec<Option<usize>> {
        self.model.joints().iter().map(|j| j.parent).collect()
    }

    /// Joint position limits ``(lower, upper)`` in rad or m, ``None`` where there is none
    /// (e.g. continuous joints).
    #[getter]
    fn limits(&self) -> Vec<Option<(f64, f64)>> {
        self.model.joints().iter().map(|j| j.limits).collect()
    }

    /// Gravity acceleration in the base frame, m/s², shape (3,).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let a = PyArray1::from_slice(py, self.model.gravity().as_slice());
        a.readwrite().make_nonwriteable();
        a
    }

    /// Mass of each joint's body (with the fixed links merged into it), kg, shape (n,).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let m: Vec<f64> = self.model.bodies().iter().map(|b| b.mass).collect();
        PyArray1::from_vec(py, m)
    }

    /// The loader's warnings (also issued as ``rodyn.ModelWarning`` when the model was loaded).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.model.warnings().to_vec()
    }

    /// The loader's remarks (e.g. mimic joints treated as independent).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.model.notes().to_vec()
    }

    fn __repr__(&self) -> String {
        let kinds: Vec<&str> = self.model.joints().iter().map(|j| j.kind.name()).collect();
        let revolute = kinds.iter().filter(|k| **k == "revolute").count();
        format!(
            "<rodyn.Model '{}': nv={} ({} revolute, {} prismatic), gravity={:?} m/s²>",
            self.model.name(),
            self.model.nv(),
            revolute,
            kinds.len() - revolute,
            self.model.gravity().as_slice()
        )
    }
}

/// Loads a model by name (``rodyn.models()``: ``"ur5"``, ``"panda"``, ``"two-link"``, ...) or
/// from a path to a ``.urdf`` or ``.toml`` (DH) file.
///
/// Raises ``ValueError`` for an unknown name or a malformed file, ``FileNotFoundError`` for a
/// missing file.
#[pyfunction]
pub fn load(py: Python<'_>, spec: PathBuf) -> PyResult<PyModel> {
    let spec = spec
        .to_str()
        .ok_or_else(|| value_error(format!("model `{}`: not valid UTF-8", spec.display())))?;
    let model = rodyn::bundled::load_model(spec).map_err(rodyn_err)?;
    PyModel::wrap(py, model)
}

/// The bundled models: ``{name: description}``.
#[pyfunction]
pub fn models(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for b in rodyn::bundled::MODELS {
        d.set_item(b.name, b.description)?;
    }
    Ok(d)
}
