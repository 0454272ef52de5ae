//! NumPy in and out: reading inputs (borrowed when already C-contiguous float64, converted
//! otherwise), checking their shapes and values while the GIL is held, validating `out=`, and
//! running a computation either on one state (GIL held, the model's cached workspace) or on a
//! batch (GIL released, rayon).

use crate::errors::{rodyn_err, value_error};
use crate::model::PyModel;
use crate::threads;
use numpy::ndarray::{Dimension, IxDyn};
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyFloat;
use rodyn::Data;

/// `numpy.require`, looked up once.
static REQUIRE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// An input array's values, C-contiguous float64, and its shape.
pub enum Input<'a, 'py> {
    /// A single state's array read in place without the numpy crate's borrow tracking (see
    /// [`read`]).
    Direct { values: &'a [f64], shape: &'a [usize] },
    /// Borrowed through the numpy crate's borrow tracking (batches, `out=` given, conversions).
    Tracked(PyReadonlyArrayDyn<'py, f64>),
}

impl Input<'_, '_> {
    /// The shape.
    pub fn shape(&self) -> &[usize] {
        match self {
            Input::Direct { shape, .. } => shape,
            Input::Tracked(a) => a.shape(),
        }
    }
    /// The values, row-major.
    pub fn values(&self) -> &[f64] {
        match self {
            Input::Direct { values, .. } => values,
            // `read` only keeps arrays whose values are one aligned slice.
            Input::Tracked(a) => a.as_slice().expect("read() keeps only contiguous aligned arrays"),
        }
    }
}

/// Reads `obj` as a C-contiguous float64 array: the array itself (no copy) when it already is
/// one (and aligned), else `numpy.require(obj, float64, "CA")` (lists, other dtypes, strided,
/// F-order).
///
/// `direct`: a one-dimensional array (one state, which the caller computes with the GIL held
/// from start to end, writing only into a new array or an `out=` checked not to overlap it) is
/// read without the numpy crate's borrow tracking, which costs more than the dynamics of a
/// small robot; any other input is borrowed through it.
pub fn read<'a, 'py>(obj: &'a Bound<'py, PyAny>, name: &str, direct: bool) -> PyResult<Input<'a, 'py>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        if a.is_c_contiguous() {
            if direct && a.ndim() == 1 {
                // SAFETY: no Python code can modify the array while the GIL is held, which the
                // caller holds until it is done with the values (`direct`); native code that
                // writes into a NumPy array without the GIL breaks the same contract for every
                // extension that reads arrays, and rodyn-py never does (it writes only into
                // arrays it creates, or into `out=` through a tracked borrow).
                if let Ok(values) = unsafe { a.as_slice() } {
                    return Ok(Input::Direct {
                        values,
                        shape: a.shape(),
                    });
                }
            } else {
                let r = a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")))?;
                if r.as_slice().is_ok() {
                    return Ok(Input::Tracked(r));
                }
            }
        }
    }
    let py = obj.py();
    let f = REQUIRE.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("numpy")?.getattr("require")?.unbind())
    })?;
    let converted = f
        .bind(py)
        .call1((obj, numpy::dtype::<f64>(py), "CA"))
        .map_err(|e| value_error(format!("{name}: cannot be read as an array of numbers: {e}")))?;
    let a = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| value_error(format!("{name}: cannot be read as an array of float64")))?;
    let r = a.try_readonly().map_err(|e| value_error(format!("{name}: {e}")))?;
    match r.as_slice() {
        Ok(_) => Ok(Input::Tracked(r)),
        Err(_) => Err(value_error(format!("{name}: cannot be read as a contiguous array"))),
    }
}

/// `(a, b)` as Python prints a shape.
pub fn fmt_shape(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Checks that the inputs are one state (all of shape (n,)) or a batch (all of shape (N, n)) of
/// finite values; returns `None` for one state, `Some(N)` for a batch.
pub fn check_states(n: usize, inputs: &[(&str, &Input<'_, '_>)]) -> PyResult<Option<usize>> {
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
        let values = a.values();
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
    /// The result's shape: (n,), (n, n) or () for one state, with a leading N for a batch
    /// (no heap allocation: an `IxDyn` of up to 4 axes is stored inline).
    fn shape(self, count: Option<usize>, n: usize) -> IxDyn {
        match (self, count) {
            (Kind::Vector, None) => IxDyn(&[n]),
            (Kind::Vector, Some(c)) => IxDyn(&[c, n]),
            (Kind::Matrix, None) => IxDyn(&[n, n]),
            (Kind::Matrix, Some(c)) => IxDyn(&[c, n, n]),
            (Kind::Scalar, None) => IxDyn(&[]),
            (Kind::Scalar, Some(c)) => IxDyn(&[c]),
        }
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

/// `out=` for one state: the same checks as [`writable`], plus the writeable flag and no
/// overlap with any input, then its values in place without the numpy crate's borrow tracking
/// (one state is computed with the GIL held throughout, see [`read`]).
///
/// # Safety
///
/// The caller holds the GIL for as long as it uses the slice, and no other reference to the
/// array's memory is used meanwhile (the inputs are checked to be disjoint from it).
#[allow(clippy::mut_from_ref)] // the slice is NumPy's memory, not the Bound's (like numpy's as_slice_mut)
unsafe fn writable_direct<'a>(
    out: &'a Bound<'_, PyAny>,
    shape: &[usize],
    inputs: &[&[f64]],
) -> PyResult<&'a mut [f64]> {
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
    // SAFETY: reads the flags of a live array object.
    let flags = unsafe { (*numpy::npyffi::_PyArray_GET_ITEM_DATA(a.as_array_ptr())).flags };
    if flags & numpy::npyffi::flags::NPY_ARRAY_WRITEABLE == 0 {
        return Err(value_error(
            "out: cannot be written (the array is not writeable): it must be writeable and share no memory with an input",
        ));
    }
    // The byte range of `out`, against each input's.
    let start = a.data() as usize;
    let end = start + a.len() * std::mem::size_of::<f64>();
    for v in inputs {
        let (s, e) = (v.as_ptr() as usize, v.as_ptr() as usize + std::mem::size_of_val(*v));
        if s < end && start < e {
            return Err(value_error(
                "out: cannot be written (it overlaps an input): it must be writeable and share no memory with an input",
            ));
        }
    }
    // SAFETY: `out` is writeable, C-contiguous and disjoint from every input; the caller holds
    // the GIL until it is done with it, so no Python code touches it meanwhile (the same
    // contract as the inputs in `read`).
    unsafe { a.as_slice_mut() }.map_err(|_| value_error("out: must be aligned"))
}

/// Runs a computation on the checked inputs: `single(data, result)` for one state (GIL held,
/// the model's workspace), `batch(results)` for N states (GIL released, on rodyn's thread pool).
/// The result goes into `out` when given (and `out` is returned), else into a new array.
/// `inputs` are the input values (`out` must not overlap them).
#[allow(clippy::too_many_arguments)]
pub fn compute<'py, S, B>(
    py: Python<'py>,
    model: &PyModel,
    count: Option<usize>,
    kind: Kind,
    inputs: &[&[f64]],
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
    match (out, count) {
        (Some(o), None) => {
            // SAFETY: the GIL is held until `single` returns; `values` is not used after.
            let values = unsafe { writable_direct(o, shape.slice(), inputs) }?;
            model.with_data(|d| single(d, values));
            Ok(o.clone())
        }
        (Some(o), Some(_)) => {
            // GIL released: the output is borrowed through the numpy crate's tracking, which
            // also refuses an overlap with the (tracked) inputs.
            let mut tracked = writable(o, shape.slice())?;
            let values = tracked.as_slice_mut().expect("writable() checks C-contiguity");
            py.detach(|| threads::install(|| batch(values))).map_err(rodyn_err)?;
            Ok(o.clone())
        }
        (None, None) if matches!(kind, Kind::Scalar) => {
            let mut x = [0.0];
            model.with_data(|d| single(d, &mut x));
            Ok(PyFloat::new(py, x[0]).into_any())
        }
        (None, None) => {
            // SAFETY: `single` writes every value (the result of one state) before the array is
            // returned; a panic in between would drop it unread.
            let fresh = unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
            // SAFETY: the array was just created; no one else has a reference to it.
            let values = unsafe { fresh.as_slice_mut() }.expect("a new array is contiguous");
            model.with_data(|d| single(d, values));
            Ok(fresh.into_any())
        }
        (None, Some(_)) => {
            let fresh = PyArrayDyn::<f64>::zeros(py, shape, false);
            // SAFETY: the array was just created; no one else has a reference to it until it
            // is returned.
            let values = unsafe { fresh.as_slice_mut() }.expect("a new array is contiguous");
            py.detach(|| threads::install(|| batch(values))).map_err(rodyn_err)?;
            Ok(fresh.into_any())
        }
    }
}
