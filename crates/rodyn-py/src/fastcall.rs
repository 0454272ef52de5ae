//! Vectorcall ("fastcall") entry points for the per-call hot functions (`rnea`, `aba`, `crba`).
//!
//! The wheel is abi3 for CPython ≥ 3.9, whose stable ABI has no `METH_FASTCALL` (added to it in
//! 3.10), so pyo3 builds every function as `METH_VARARGS | METH_KEYWORDS`: each call packs its
//! arguments into a new tuple that pyo3 then unpacks, ≈ 20–30 ns of a ≈ 350 ns call. On CPython
//! ≥ 3.10 (checked at import, where `METH_FASTCALL | METH_KEYWORDS` is part of the stable ABI)
//! the module replaces these functions by the ones below, which read the arguments from the
//! caller's array in place and then run the very same Rust function as the pyo3 one (same
//! checks, same errors). On 3.9 the pyo3 functions stay.
//!
//! Argument rules are pyo3's for the signature `(model, a, b, ..., *, out=None)`: the leading
//! arguments positionally or by name, `out` by name only, `TypeError` for anything else. A panic
//! becomes a `pyo3_runtime.PanicException` (never unwinds into Python).

use crate::dynamics::{run, Aba, Algorithm, Crba, Rnea};
use crate::model::PyModel;
use pyo3::exceptions::PyTypeError;
use pyo3::ffi;
use pyo3::panic::PanicException;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `METH_FASTCALL` (CPython's value since 3.7, stable ABI since 3.10).
const METH_FASTCALL: std::os::raw::c_int = 0x0080;
/// The flag a vectorcall caller may set in `nargsf` (not a count).
const ARGUMENTS_OFFSET: usize = 1 << (usize::BITS - 1);

/// The Rust function behind a fast entry point: the model, the leading arguments (in signature
/// order), and `out`.
pub type Body =
    for<'py> fn(&Bound<'py, PyModel>, &[Bound<'py, PyAny>], Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>>;

/// The C signature of a `METH_FASTCALL | METH_KEYWORDS` function.
pub type Fast = unsafe extern "C" fn(
    *mut ffi::PyObject,
    *const *mut ffi::PyObject,
    ffi::Py_ssize_t,
    *mut ffi::PyObject,
) -> *mut ffi::PyObject;

/// Reads the vectorcall arguments against `names` (the model first, then the arrays; at most 4
/// arrays) and `out`, then runs `body`.
///
/// # Safety
///
/// `args`, `nargsf` and `kwnames` are a vectorcall's (CPython guarantees `args` holds
/// `nargs + len(kwnames)` valid references), and the GIL is held.
unsafe fn parse_and_run<'py>(
    py: Python<'py>,
    name: &str,
    names: &[&str],
    body: Body,
    args: *const *mut ffi::PyObject,
    nargsf: ffi::Py_ssize_t,
    kwnames: *mut ffi::PyObject,
) -> PyResult<Bound<'py, PyAny>> {
    let nargs = (nargsf as usize) & !ARGUMENTS_OFFSET;
    let arg = |i: usize| -> Bound<'py, PyAny> {
        // SAFETY: i < nargs + len(kwnames): a valid borrowed reference of the caller.
        unsafe { Bound::from_borrowed_ptr(py, *args.add(i)) }
    };
    if nargs > names.len() {
        return Err(PyTypeError::new_err(format!(
            "{name}() takes {} positional arguments but {nargs} were given",
            names.len()
        )));
    }
    let mut slots: [Option<Bound<'py, PyAny>>; 5] = [None, None, None, None, None];
    for (i, slot) in slots.iter_mut().enumerate().take(nargs) {
        *slot = Some(arg(i));
    }
    let mut out = None;
    if !kwnames.is_null() {
        // SAFETY: CPython passes a tuple of str (or NULL).
        let kw = unsafe { Bound::from_borrowed_ptr(py, kwnames) };
        let kw = kw.cast::<PyTuple>()?;
        for (k, key) in kw.iter().enumerate() {
            let key: String = key.cast::<PyString>()?.extract()?;
            let value = arg(nargs + k);
            if key == "out" {
                out = Some(value);
                continue;
            }
            match names.iter().position(|n| *n == key) {
                Some(i) if slots[i].is_some() => {
                    return Err(PyTypeError::new_err(format!(
                        "{name}() got multiple values for argument '{key}'"
                    )))
                }
                Some(i) => slots[i] = Some(value),
                None => {
                    return Err(PyTypeError::new_err(format!(
                        "{name}() got an unexpected keyword argument '{key}'"
                    )))
                }
            }
        }
    }
    let missing: Vec<String> = (0..names.len())
        .filter(|&i| slots[i].is_none())
        .map(|i| format!("'{}'", names[i]))
        .collect();
    if let Some((last, first)) = missing.split_last() {
        // pyo3's (and Python's) wording.
        let list = match first {
            [] => last.clone(),
            _ => format!("{} and {last}", first.join(", ")),
        };
        let s = if missing.len() == 1 { "" } else { "s" };
        return Err(PyTypeError::new_err(format!(
            "{name}() missing {} required positional argument{s}: {list}",
            missing.len()
        )));
    }
    let model = slots[0].take().expect("checked above");
    let model = model
        .cast::<PyModel>()
        .map_err(|e| PyTypeError::new_err(format!("argument 'model': {e}")))?;
    let mut rest: [Option<Bound<'py, PyAny>>; 4] = [None, None, None, None];
    for (r, s) in rest.iter_mut().zip(slots[1..names.len()].iter_mut()) {
        *r = s.take();
    }
    let rest = rest.map(|r| r.unwrap_or_else(|| py.None().into_bound(py)));
    let out = out.filter(|o| !o.is_none());
    body(model, &rest[..names.len() - 1], out.as_ref())
}

/// A fast entry point's shared work: parse, run, turn an error or a panic into a raised Python
/// exception (NULL return).
///
/// # Safety
///
/// Called by CPython as a `METH_FASTCALL | METH_KEYWORDS` function (GIL held, valid arguments).
pub unsafe fn entry(
    name: &str,
    names: &[&str],
    body: Body,
    args: *const *mut ffi::PyObject,
    nargsf: ffi::Py_ssize_t,
    kwnames: *mut ffi::PyObject,
) -> *mut ffi::PyObject {
    // SAFETY: CPython calls a builtin function with the GIL held.
    let py = unsafe { Python::assume_attached() };
    // SAFETY: forwarded from the caller's contract.
    let result = catch_unwind(AssertUnwindSafe(|| unsafe {
        parse_and_run(py, name, names, body, args, nargsf, kwnames)
    }));
    let err = match result {
        Ok(Ok(v)) => return v.into_ptr(),
        Ok(Err(e)) => e,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "panic in rodyn".to_string());
            PanicException::new_err(msg)
        }
    };
    err.restore(py);
    std::ptr::null_mut()
}

/// The body of algorithm `A`'s fast entry point: [`run`] on the parsed arguments.
fn body<'py, A: Algorithm<K>, const K: usize>(
    m: &Bound<'py, PyModel>,
    a: &[Bound<'py, PyAny>],
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    run::<A, K>(m, std::array::from_fn(|i| &a[i]), out)
}

/// The vectorcall entry of algorithm `A` (signature `(model, A::INPUTS..., *, out=None)`).
///
/// # Safety
///
/// Called by CPython only (see [`entry`]).
unsafe extern "C" fn fast<A: Algorithm<K>, const K: usize>(
    _module: *mut ffi::PyObject,
    args: *const *mut ffi::PyObject,
    nargsf: ffi::Py_ssize_t,
    kwnames: *mut ffi::PyObject,
) -> *mut ffi::PyObject {
    const { assert!(K <= 4, "parse_and_run takes at most 4 arrays") };
    let mut names = ["model"; 5];
    names[1..=K].copy_from_slice(&A::INPUTS);
    // SAFETY: forwarded (CPython's call).
    unsafe { entry(A::NAME, &names[..=K], body::<A, K>, args, nargsf, kwnames) }
}

/// On CPython ≥ 3.10, replaces the module's `rnea`, `aba` and `crba` (already added by pyo3)
/// by their vectorcall entries, with the same name, docstring and text signature.
pub fn install(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    if py.version_info() < (3, 10) {
        return Ok(());
    }
    let entries: [(&str, Fast); 3] = [
        (Rnea::NAME, fast::<Rnea, 3>),
        (Aba::NAME, fast::<Aba, 3>),
        (Crba::NAME, fast::<Crba, 1>),
    ];
    let module_name = m.name()?;
    for (name, fast) in entries {
        let old = m.getattr(name)?;
        let doc: String = old.getattr("__doc__")?.extract()?;
        let sig: String = old.getattr("__text_signature__")?.extract()?;
        let c = |s: String| CString::new(s).map_err(|e| PyTypeError::new_err(format!("{name}: {e}")));
        // The definitions live as long as the process (CPython keeps pointers to them).
        let ml_name = Box::leak(c(name.to_string())?.into_boxed_c_str());
        let ml_doc = Box::leak(c(format!("{name}{sig}\n--\n\n{doc}"))?.into_boxed_c_str());
        let def = Box::leak(Box::new(ffi::PyMethodDef {
            ml_name: ml_name.as_ptr(),
            // SAFETY: CPython calls `ml_meth` by the signature `ml_flags` names (FASTCALL |
            // KEYWORDS: `Fast`); the union's field type is only how the pointer is stored.
            ml_meth: ffi::PyMethodDefPointer {
                PyCFunction: unsafe { std::mem::transmute::<Fast, ffi::PyCFunction>(fast) },
            },
            ml_flags: METH_FASTCALL | ffi::METH_KEYWORDS,
            ml_doc: ml_doc.as_ptr(),
        }));
        // SAFETY: `def` is 'static; the module and its name are live objects.
        let f =
            unsafe { Bound::from_owned_ptr_or_err(py, ffi::PyCFunction_NewEx(def, m.as_ptr(), module_name.as_ptr())) }?;
        m.setattr(name, f)?;
    }
    Ok(())
}
