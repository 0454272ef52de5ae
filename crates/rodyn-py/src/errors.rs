//! rodyn's errors as Python exceptions, and the loaders' warnings through `warnings`.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use std::ffi::CString;

pyo3::create_exception!(
    rodyn,
    ModelWarning,
    PyUserWarning,
    "A non-fatal finding of a model loader (e.g. an inertia that breaks the triangle inequality)."
);

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// rodyn's error as the matching Python exception, with rodyn's message: `FileNotFoundError` for
/// a missing file, `OSError` for another unreadable one, `ValueError` for everything else
/// (malformed or invalid model files, wrong lengths, unsupported joints).
pub fn rodyn_err(e: rodyn::Error) -> PyErr {
    let message = e.to_string();
    match &e {
        rodyn::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        rodyn::Error::Io { .. } => PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// Issues every warning of a freshly loaded model as a [`ModelWarning`] (an exception if the
/// warning filters turn warnings into errors).
pub fn warn_findings(py: Python<'_>, model: &rodyn::Model) -> PyResult<()> {
    let category = py.get_type::<ModelWarning>();
    for w in model.warnings() {
        let text = CString::new(format!("{}: {w}", model.name())).unwrap_or_else(|_| c"model warning".into());
        PyErr::warn(py, category.as_any(), &text, 1)?;
    }
    Ok(())
}
