//! `rodyn.equations`: the closed-form equations of motion as text, the document `rodyn equations`
//! prints (see `rodyn::symbolic::document`).

use crate::errors::{rodyn_err, value_error, warn_findings, ModelWarning};
use pyo3::prelude::*;
use rodyn::symbolic::codegen::Form;
use rodyn::symbolic::document::{self as doc, Format, Request, What};
use rodyn::symbolic::ParamMode;
use std::ffi::CString;
use std::path::PathBuf;

/// The closed-form equations of motion of a model, derived symbolically (Lagrange–Euler), as the
/// text ``rodyn equations MODEL --params PARAMS --format FMT --what WHAT`` prints.
///
/// ``model``: a bundled name or a path to a ``.urdf`` or ``.toml`` (DH) file. ``params``:
/// ``"numeric"`` (the model's numbers as exact rationals) or ``"symbolic"`` (named parameters m1,
/// a1, ..., g of a DH table; a URDF keeps its numbers, with a ``ModelWarning``). ``fmt``:
/// ``"text"``, ``"latex"``, ``"python"`` (SymPy syntax, one ``NAME = EXPR`` line per quantity
/// over q1..qn, qd1..qdn, qdd1..qddn and the parameters), ``"rust"`` or ``"c"`` (generated
/// code, numeric parameters). ``what``: ``"tau"``, ``"D"``, ``"h"``, ``"C"`` or ``"all"``.
/// ``steps``: the lecture's derivation step by step (text). ``form``: for generated code,
/// ``"best"``, ``"closed"`` or ``"newton-euler"``. The GIL is released while deriving.
///
/// Raises ``ValueError`` for an unknown model, a malformed file or an unknown option value
/// (``FileNotFoundError`` for a missing file).
#[pyfunction]
#[pyo3(signature = (model, params = "numeric", fmt = "text", what = "tau", *, steps = false, form = "best"))]
pub fn equations(
    py: Python<'_>,
    model: PathBuf,
    params: &str,
    fmt: &str,
    what: &str,
    steps: bool,
    form: &str,
) -> PyResult<String> {
    let spec = model
        .to_str()
        .ok_or_else(|| value_error(format!("model `{}`: not valid UTF-8", model.display())))?
        .to_string();
    let choice = |name: &str, value: &str, options: &[&str]| {
        value_error(format!(
            "equations: {name} must be one of {}, got {value:?}",
            options.iter().map(|o| format!("{o:?}")).collect::<Vec<_>>().join(", ")
        ))
    };
    let params = match params {
        "numeric" => ParamMode::Numeric,
        "symbolic" => ParamMode::Symbolic,
        _ => return Err(choice("params", params, &["numeric", "symbolic"])),
    };
    let format = match fmt {
        "text" => Format::Text,
        "latex" => Format::Latex,
        "python" => Format::Python,
        "rust" => Format::Rust,
        "c" => Format::C,
        "json" => {
            return Err(value_error(
                "equations: fmt \"json\" is the command line's (`rodyn equations MODEL --format json`); \
                 in Python use fmt=\"python\", one `NAME = EXPR` line per quantity",
            ))
        }
        _ => return Err(choice("fmt", fmt, &["text", "latex", "python", "rust", "c"])),
    };
    let what = match what {
        "tau" => What::Tau,
        "D" => What::D,
        "h" => What::H,
        "C" => What::C,
        "all" => What::All,
        _ => return Err(choice("what", what, &["tau", "D", "h", "C", "all"])),
    };
    let form = match form {
        "best" => Form::Best,
        "closed" => Form::ClosedForm,
        "newton-euler" => Form::NewtonEuler,
        _ => return Err(choice("form", form, &["best", "closed", "newton-euler"])),
    };
    let req = Request {
        params,
        format,
        what,
        steps,
        form,
    };
    doc::check(&req).map_err(rodyn_err)?;
    let model = rodyn::bundled::load_model(&spec).map_err(rodyn_err)?;
    warn_findings(py, &model)?;
    let file_text;
    let dh = match rodyn::bundled::dh_source(&spec) {
        Some(t) => Some(t),
        None if spec.to_ascii_lowercase().ends_with(".toml") => {
            file_text = std::fs::read_to_string(&spec).map_err(|e| {
                rodyn_err(rodyn::Error::Io {
                    path: spec.clone().into(),
                    source: e,
                })
            })?;
            Some(file_text.as_str())
        }
        None => None,
    };
    let document = py.detach(|| doc::document(&model, dh, &req)).map_err(rodyn_err)?;
    let category = py.get_type::<ModelWarning>();
    for note in &document.notes {
        let text = CString::new(format!("{}: {note}", model.name())).unwrap_or_else(|_| c"equations note".into());
        PyErr::warn(py, category.as_any(), &text, 1)?;
    }
    Ok(document.text)
}
