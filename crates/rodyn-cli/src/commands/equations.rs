//! `rodyn equations`: the closed-form equations of motion (D_ic, h_icd, C_i, τ_i) of a model,
//! derived symbolically by the Lagrange–Euler engine, as text, LaTeX, Python (SymPy) or JSON,
//! and with `--steps` the derivation the lecture does by hand.

use crate::args::MODEL_HELP;
use crate::load::warn;
use crate::text::clean_line;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use rodyn::symbolic::codegen::Form;
use rodyn::symbolic::document::{self as doc, shows, Request, What as W};
use rodyn::symbolic::print::{Printer, Style};
use rodyn::symbolic::{Equations, Expr, ParamMode};
use serde_json::{json, Value};
use std::io::Write;

/// `rodyn equations` arguments.
#[derive(Args, Clone)]
pub struct EquationsArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// numeric: the model's numbers as exact rationals; symbolic: named parameters (DH models;
    /// a URDF keeps its numbers)
    #[arg(long, value_enum, default_value = "numeric")]
    params: Params,
    /// Output format
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Which quantities: τ, the inertia term D, the Coriolis/centrifugal h_icd (and the Coriolis
    /// matrix), the gravity term C (the lecture's name; g in python/json), or all of them
    #[arg(long, value_enum, default_value = "tau")]
    what: What,
    /// Show the derivation: ⁰T_i, Q_j, U_ij, U_ijk, J_i, then D_ic, h_icd, C_i (text)
    #[arg(long)]
    steps: bool,
    /// Generated code (--format rust|c): each function from the closed form, from the customized
    /// Newton–Euler recursion on the model's numbers, or from whichever needs fewer operations
    #[arg(long, value_enum, default_value = "best")]
    form: CodeForm,
    /// The work the closed form may take (a term times a term counts 1 + the factors of both
    /// monomials + the product of their coefficients' sizes in 64-bit words). Over it, generated
    /// code with --form best comes from the Newton–Euler form (with a note); anything else that
    /// needs the closed form fails. Default: 12000000, and for generated code with --form best
    /// no more than 2000 per operation of the Newton–Euler τ (beyond which the closed form is
    /// rarely the cheaper code)
    #[arg(long, value_name = "WORK")]
    budget: Option<u64>,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum CodeForm {
    Best,
    Closed,
    #[value(name = "newton-euler")]
    NewtonEuler,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum Params {
    Numeric,
    Symbolic,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum Format {
    Text,
    Latex,
    Python,
    Json,
    /// A self-contained Rust function `tau` (with --what all also `mass_matrix`, `h`, `gravity`)
    Rust,
    /// A self-contained C function `rodyn_tau` (with --what all also `rodyn_mass_matrix`, `rodyn_h`, `rodyn_gravity`)
    C,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
enum What {
    Tau,
    #[value(name = "D")]
    D,
    #[value(name = "h")]
    H,
    #[value(name = "C")]
    C,
    All,
}

impl From<What> for W {
    fn from(w: What) -> W {
        match w {
            What::Tau => W::Tau,
            What::D => W::D,
            What::H => W::H,
            What::C => W::C,
            What::All => W::All,
        }
    }
}

/// Runs `rodyn equations`, writing to `w`.
pub fn run(w: &mut dyn Write, a: &EquationsArgs) -> Result<()> {
    let model = rodyn::bundled::load_model(&a.model)?;
    for warning in model.warnings() {
        warn(warning);
    }
    let mode = match a.params {
        Params::Numeric => ParamMode::Numeric,
        Params::Symbolic => ParamMode::Symbolic,
    };
    let file_text;
    let dh = match rodyn::bundled::dh_source(&a.model) {
        Some(t) => Some(t),
        None if a.model.ends_with(".toml") => {
            file_text = std::fs::read_to_string(&a.model).with_context(|| format!("reading {}", a.model))?;
            Some(file_text.as_str())
        }
        None => None,
    };
    let codegen = matches!(a.format, Format::Rust | Format::C);
    if codegen {
        anyhow::ensure!(
            a.params == Params::Numeric,
            "--format {}: generated code uses the model's numbers; use --params numeric",
            if a.format == Format::Rust { "rust" } else { "c" }
        );
        anyhow::ensure!(
            matches!(a.what, What::Tau | What::All),
            "--format rust|c generates τ (--what tau) or τ, M, h and g (--what all)"
        );
        anyhow::ensure!(
            !a.steps,
            "--steps prints the derivation as text; it cannot be combined with --format rust|c"
        );
    } else {
        anyhow::ensure!(
            a.form == CodeForm::Best,
            "--form chooses how generated code is built: use it with --format rust|c"
        );
    }
    let req = Request {
        params: mode,
        format: match a.format {
            Format::Text | Format::Json => doc::Format::Text,
            Format::Latex => doc::Format::Latex,
            Format::Python => doc::Format::Python,
            Format::Rust => doc::Format::Rust,
            Format::C => doc::Format::C,
        },
        what: a.what.into(),
        steps: a.steps,
        form: match a.form {
            CodeForm::Best => Form::Best,
            CodeForm::Closed => Form::ClosedForm,
            CodeForm::NewtonEuler => Form::NewtonEuler,
        },
    };
    let eq = match a.budget {
        Some(work) => doc::derive_for_within(&model, dh, &req, work)?,
        None => doc::derive_for(&model, dh, &req)?,
    };
    for note in &eq.setup.notes {
        let _ = writeln!(std::io::stderr(), "note: {}", clean_line(note));
    }
    let out = if a.format == Format::Json && !a.steps {
        serde_json::to_string_pretty(&to_json(&eq, a.what.into(), mode))? + "\n"
    } else {
        let d = doc::render(&eq, &model, &req);
        for line in &d.operations {
            let _ = writeln!(std::io::stderr(), "{line}");
        }
        d.text
    };
    w.write_all(out.as_bytes()).context("writing to stdout")
}

fn to_json(eq: &Equations, what: W, params: ParamMode) -> Value {
    let n = eq.n();
    let p = Printer::new(&eq.symbols, Style::Python);
    let e = |x: &Expr| Value::String(p.expr(x));
    let mut obj = serde_json::Map::new();
    obj.insert("model".into(), json!(eq.model));
    obj.insert(
        "params".into(),
        json!(if params == ParamMode::Symbolic {
            "symbolic"
        } else {
            "numeric"
        }),
    );
    obj.insert(
        "syntax".into(),
        json!("python (SymPy): q1..qn, qd1..qdn, qdd1..qddn and the parameters"),
    );
    obj.insert(
        "parameters".into(),
        Value::Array(
            eq.symbols
                .params()
                .iter()
                .map(|s| json!({"name": s.name, "value": s.value, "unit": s.unit, "description": s.description}))
                .collect(),
        ),
    );
    if shows(what, W::D) {
        obj.insert(
            "D".into(),
            json!((0..n)
                .map(|i| (0..n).map(|c| e(&eq.d[i][c])).collect::<Vec<_>>())
                .collect::<Vec<_>>()),
        );
    }
    if shows(what, W::H) {
        let h: Vec<Vec<Vec<Value>>> = (0..n)
            .map(|i| (0..n).map(|c| (0..n).map(|d| e(&eq.h[i][c][d])).collect()).collect())
            .collect();
        obj.insert("h".into(), json!(h));
        let cor: Vec<Vec<Value>> = (0..n)
            .map(|i| (0..n).map(|c| e(&eq.coriolis(i, c))).collect())
            .collect();
        obj.insert("coriolis".into(), json!(cor));
    }
    if shows(what, W::C) {
        obj.insert("gravity".into(), json!((0..n).map(|i| e(&eq.c[i])).collect::<Vec<_>>()));
    }
    if shows(what, W::Tau) {
        obj.insert("tau".into(), json!((0..n).map(|i| e(&eq.tau(i))).collect::<Vec<_>>()));
    }
    Value::Object(obj)
}
