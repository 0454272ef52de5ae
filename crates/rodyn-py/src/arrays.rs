//! NumPy in and out: reading inputs (borrowed when already C-contiguous float64, converted
//! otherwise), checking their shapes and values while the GIL is held, validating `out=`, and
//! running a computation either on one state (GIL held, the model's cached workspace) or on a
//! batch (GIL released, rayon).

use crate::errors::{rodyn_err, value_error};
use crate::model::PyModel;
use crate::threads;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyFloat;
use rodyn::Data;

/// `numpy.ascontiguousarray`, looked up once.
static ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// Reads `obj` as a C-contiguous float64 array: the array itself (no copy) when it already is
/// one, else `numpy.ascontiguousarray(obj, float64)` (lists, other dtypes, strided, F-order).
pub fn read<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        if a.is_c_contiguous() {
            return a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")));
        }
    }
    let py = obj.py();
    let f = ASCONTIGUOUS.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("numpy")?.getattr("ascontiguousarray")?.unbind())
    })?;
    let converted = f
        .bind(py)
        .call1((obj, numpy::dtype::<f64>(py)))
        .map_err(|e| value_error(format!("{name}: cannot be read as an array of numbers: {e}")))?;
    let a = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| value_error(format!("{name}: cannot be read as an array of float64")))?;
    a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")))
}

/// `(a, b)` as Python prints a shape.
pub fn fmt_shape(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Checks that the inputs are one state (all of shape (n,)) or a batch (all of shape (N, n)) of
/// finite values; returns `None` for one state, `Some(N)` for a batch.
pub fn check_states(n: usize, inputs: &[(&str, &PyReadonlyArrayDyn<'_, f64>)]) -> PyResult<Option<usize>> {
    let (first, a0) = inputs[0];
    let shape = a0.shape();
    let count = match *shape {
        [m] if m == n => None,
        [count, m] if m == n => Some(count),
        _ => {
            return Err(value_error(format!(
                "{first}: expected shape ({n},) for one state or (N, {n}) for N states (one value per joint), got {}",
                fmt_shape(shape)
            )))
        }
    };
    for (name, a) in &inputs[1..] {
        if a.shape() != shape {
            return Err(value_error(format!(
                "{name}: shape {} does not match {first}'s {}",
                fmt_shape(a.shape()),
                fmt_shape(shape)
            )));
        }
    }
    for (name, a) in inputs {
        let values = slice(a);
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            let at = match count {
                None => format!("{i}"),
                Some(_) => format!("{}, {}", i / n, i % n),
            };
            return Err(value_error(format!("{name}[{at}] is not finite: {}", values[i])));
        }
    }
    Ok(count)
}

/// The values of a C-contiguous array read by [`read`].
pub fn slice<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>) -> &'a [f64] {
    // `read` only returns C-contiguous arrays, whose values are one slice.
    a.as_slice().expect("read() returns C-contiguous arrays")
}

/// What a function returns per state.
#[derive(Clone, Copy)]
pub enum Kind {
    /// A vector of n values.
    Vector,
    /// An n×n matrix, row-major.
    Matrix,
    /// One number (a Python float for one state).
    Scalar,
}

impl Kind {
    fn shape(self, count: Option<usize>, n: usize) -> Vec<usize> {
        let mut s: Vec<usize> = count.into_iter().collect();
        match self {
            Kind::Vector => s.push(n),
            Kind::Matrix => s.extend([n, n]),
            Kind::Scalar => {}
        }
        s
    }
}

/// A description of a Python object for error messages: its dtype if it is an array.
fn describe(obj: &Bound<'_, PyAny>) -> String {
    match obj.cast::<numpy::PyUntypedArray>() {
        Ok(a) => format!("an array of dtype {}", a.dtype()),
        Err(_) => match obj.get_type().name() {
            Ok(t) => format!("a `{t}`"),
            Err(_) => "another type".to_string(),
        },
    }
}

/// `out=`: a writeable C-contiguous float64 array of exactly `shape`, not overlapping an input.
pub fn writable<'py>(out: &Bound<'py, PyAny>, shape: &[usize]) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    let a = out.cast::<PyArrayDyn<f64>>().map_err(|_| {
        value_error(format!(
            "out: must be a numpy array of dtype float64 and shape {}, got {}",
            fmt_shape(shape),
            describe(out)
        ))
    })?;
    if a.shape() != shape {
        return Err(value_error(format!(
            "out: expected shape {}, got {}",
            fmt_shape(shape),
            fmt_shape(a.shape())
        )));
    }
    if !a.is_c_contiguous() {
        return Err(value_error("out: must be C-contiguous"));
    }
    a.try_readwrite().map_err(|e| {
        value_error(format!(
            "out: cannot be written ({e}): it must be writeable and share no memory with an input"
        ))
    })
}

/// Runs a computation on the checked inputs: `single(data, result)` for one state (GIL held,
/// the model's workspace), `batch(results)` for N states (GIL released, on rodyn's thread pool).
/// The result goes into `out` when given (and `out` is returned), else into a new array.
pub fn compute<'py, S, B>(
    py: Python<'py>,
    model: &PyModel,
    count: Option<usize>,
    kind: Kind,
    out: Option<&Bound<'py, PyAny>>,
    single: S,
    batch: B,
) -> PyResult<Bound<'py, PyAny>>
where
    S: FnOnce(&mut Data, &mut [f64]),
    B: FnOnce(&mut [f64]) -> rodyn::Result<()> + Send,
{
    let n = model.model.nv();
    let shape = kind.shape(count, n);
    let (result, mut buffer) = match out {
        Some(o) => (o.clone(), writable(o, &shape)?),
        None if count.is_none() && matches!(kind, Kind::Scalar) => {
            let mut x = [0.0];
            model.with_data(|d| single(d, &mut x));
            return Ok(PyFloat::new(py, x[0]).into_any());
        }
        None => {
            let a = PyArrayDyn::<f64>::zeros(py, shape, false);
            let w = a.readwrite();
            (a.into_any(), w)
        }
    };
    let values = buffer.as_slice_mut().expect("C-contiguous output");
    match count {
        None => model.with_data(|d| single(d, values)),
        Some(_) => py.detach(|| threads::install(|| batch(values))).map_err(rodyn_err)?,
    }
    drop(buffer);
    Ok(result)
}
