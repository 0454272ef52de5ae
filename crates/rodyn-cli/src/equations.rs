//! `rodyn equations`: the closed-form equations of motion (D_ic, h_icd, C_i, τ_i) of a model,
//! derived symbolically by the Lagrange–Euler engine, as text, LaTeX, Python (SymPy) or JSON,
//! and with `--steps` the derivation the lecture does by hand.

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use nalgebra::Matrix4;
use rodyn::symbolic::codegen::{generate, Form, Lang};
use rodyn::symbolic::print::{Printer, Style};
use rodyn::symbolic::{derive_with, Equations, Expr, HMethod, ParamMode, Wanted};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::io::Write;

/// `rodyn equations` arguments.
#[derive(Args, Clone)]
pub struct EquationsArgs {
    #[arg(help = crate::MODEL_HELP)]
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

/// Runs `rodyn equations`, writing to `w`.
pub fn run(w: &mut dyn Write, a: &EquationsArgs) -> Result<()> {
    let model = rodyn::bundled::load_model(&a.model)?;
    for warning in model.warnings() {
        crate::warn(warning);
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
    }
    let wanted = match (a.what, a.steps) {
        _ if codegen => Wanted::ALL,
        (_, true) | (What::Tau, _) | (What::All, _) => Wanted::ALL,
        (What::D, _) => Wanted {
            d: true,
            h: false,
            c: false,
        },
        (What::H, _) => Wanted {
            d: false,
            h: true,
            c: false,
        },
        (What::C, _) => Wanted {
            d: false,
            h: false,
            c: true,
        },
    };
    // --steps shows h_icd as the lecture forms it, Σ_j Tr(U_jcd J_j U_jiᵀ); otherwise the
    // (identical, faster) Christoffel symbols of D.
    let method = if a.steps { HMethod::Traces } else { HMethod::Christoffel };
    let eq = derive_with(&model, mode, dh, wanted, method)?;
    for note in &eq.setup.notes {
        let _ = writeln!(std::io::stderr(), "note: {}", crate::text::clean_line(note));
    }
    let out = if a.steps {
        steps(&eq, a.params)
    } else {
        match a.format {
            Format::Text => text(&eq, a.what, Style::Text, a.params),
            Format::Python => text(&eq, a.what, Style::Python, a.params),
            Format::Latex => latex(&eq, a.what, a.params),
            Format::Json => serde_json::to_string_pretty(&to_json(&eq, a.what, a.params))? + "\n",
            Format::Rust | Format::C => {
                let lang = if a.format == Format::Rust { Lang::Rust } else { Lang::C };
                let form = match a.form {
                    CodeForm::Best => Form::Best,
                    CodeForm::Closed => Form::ClosedForm,
                    CodeForm::NewtonEuler => Form::NewtonEuler,
                };
                let g = generate(&eq, &model, lang, a.what == What::All, form);
                let mut report = String::new();
                let count = |o: &rodyn::symbolic::codegen::OpCount| {
                    format!("{} mul, {} add, {} neg, {} sin/cos", o.mul, o.add, o.neg, o.trig)
                };
                for f in &g.functions {
                    let _ = writeln!(
                        report,
                        "operations: {}: {} (from the {}; closed form {}; Newton–Euler {})",
                        f.name,
                        count(&f.ops),
                        f.form.name(),
                        count(&f.closed_form),
                        count(&f.newton_euler)
                    );
                }
                let _ = write!(std::io::stderr(), "{report}");
                let comment: String = report.lines().map(|l| format!("// {l}\n")).collect();
                comment + &g.code
            }
        }
    };
    w.write_all(out.as_bytes()).context("writing to stdout")
}

fn shows(what: What, w: What) -> bool {
    what == w || what == What::All
}

/// One `(name, expression)` per quantity, in the naming of `style`: text uses the lecture's
/// (D1_2, h1_1_2, C1 for gravity), python the field's (D1_2, h1_1_2, C1_2 for the Coriolis
/// matrix, g1 for gravity).
fn entries(eq: &Equations, what: What, python: bool) -> Vec<(String, Expr)> {
    let n = eq.n();
    let mut out = vec![];
    if shows(what, What::D) {
        for i in 0..n {
            for c in i..n {
                out.push((format!("D{}_{}", i + 1, c + 1), eq.d[i][c].clone()));
            }
        }
    }
    if shows(what, What::H) {
        for i in 0..n {
            for c in 0..n {
                for d in c..n {
                    if !eq.h[i][c][d].is_zero() {
                        out.push((format!("h{}_{}_{}", i + 1, c + 1, d + 1), eq.h[i][c][d].clone()));
                    }
                }
            }
        }
        if python {
            for i in 0..n {
                for c in 0..n {
                    let x = eq.coriolis(i, c);
                    if !x.is_zero() {
                        out.push((format!("C{}_{}", i + 1, c + 1), x));
                    }
                }
            }
        }
    }
    if shows(what, What::C) {
        for i in 0..n {
            let name = if python {
                format!("g{}", i + 1)
            } else {
                format!("C{}", i + 1)
            };
            out.push((name, eq.c[i].clone()));
        }
    }
    if shows(what, What::Tau) {
        for i in 0..n {
            out.push((format!("tau{}", i + 1), eq.tau(i)));
        }
    }
    out
}

fn header(eq: &Equations, params: Params, comment: &str, python: bool) -> String {
    let mut s = String::new();
    let kind = match params {
        Params::Numeric => "the model's numbers",
        Params::Symbolic if eq.symbols.params().is_empty() => "the model's numbers (no DH table to name)",
        Params::Symbolic => "named parameters",
    };
    let _ = writeln!(
        s,
        "{comment} {}: closed-form equations of motion (Lagrange–Euler), {kind}",
        eq.model
    );
    let _ = writeln!(
        s,
        "{comment} tau_i = sum_c D_ic qdd_c + sum_c sum_d h_icd qd_c qd_d + {}_i   (SI units: N m or N)",
        if python { "g" } else { "C" }
    );
    if python {
        let _ = writeln!(
            s,
            "{comment} C_ic = sum_d h_icd qd_d is the Coriolis matrix, g_i the gravity torque (the lecture's C_i); h_idc = h_icd"
        );
    } else {
        let _ = writeln!(
            s,
            "{comment} C_i is the gravity term (the lecture's name); s12 = sin(q1 + q2), c1 = cos(q1); h_idc = h_icd"
        );
    }
    for p in eq.symbols.params() {
        let _ = writeln!(s, "{comment} {} = {:?}  {}, {}", p.name, p.value, p.unit, p.description);
    }
    s
}

fn text(eq: &Equations, what: What, style: Style, params: Params) -> String {
    let python = style == Style::Python;
    let mut s = header(eq, params, "#", python);
    let p = Printer::new(&eq.symbols, style);
    for (name, e) in entries(eq, what, python) {
        let _ = writeln!(s, "{name} = {}", p.expr(&e));
    }
    s
}

fn latex(eq: &Equations, what: What, params: Params) -> String {
    let mut s = header(eq, params, "%", false);
    let p = Printer::new(&eq.symbols, Style::Latex);
    let _ = writeln!(s, "\\begin{{aligned}}");
    let list = entries(eq, what, false);
    for (k, (name, e)) in list.iter().enumerate() {
        let end = if k + 1 < list.len() { " \\\\" } else { "" };
        let _ = writeln!(s, "{} &= {}{end}", latex_name(name), p.expr(e));
    }
    let _ = writeln!(s, "\\end{{aligned}}");
    s
}

/// `tau1` → `\tau_{1}`, `D1_2` → `D_{12}`, `h1_1_2` → `h_{112}`, `C1` → `C_{1}`.
fn latex_name(name: &str) -> String {
    let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
    let (base, idx) = name.split_at(split);
    let base = if base == "tau" { "\\tau" } else { base };
    let parts: Vec<&str> = idx.split('_').collect();
    let sep = if parts.iter().any(|p| p.len() > 1) { "," } else { "" };
    format!("{base}_{{{}}}", parts.join(sep))
}

fn to_json(eq: &Equations, what: What, params: Params) -> Value {
    let n = eq.n();
    let p = Printer::new(&eq.symbols, Style::Python);
    let e = |x: &Expr| Value::String(p.expr(x));
    let mut obj = serde_json::Map::new();
    obj.insert("model".into(), json!(eq.model));
    obj.insert(
        "params".into(),
        json!(if params == Params::Symbolic {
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
    if shows(what, What::D) {
        obj.insert(
            "D".into(),
            json!((0..n)
                .map(|i| (0..n).map(|c| e(&eq.d[i][c])).collect::<Vec<_>>())
                .collect::<Vec<_>>()),
        );
    }
    if shows(what, What::H) {
        let h: Vec<Vec<Vec<Value>>> = (0..n)
            .map(|i| (0..n).map(|c| (0..n).map(|d| e(&eq.h[i][c][d])).collect()).collect())
            .collect();
        obj.insert("h".into(), json!(h));
        let cor: Vec<Vec<Value>> = (0..n)
            .map(|i| (0..n).map(|c| e(&eq.coriolis(i, c))).collect())
            .collect();
        obj.insert("coriolis".into(), json!(cor));
    }
    if shows(what, What::C) {
        obj.insert("gravity".into(), json!((0..n).map(|i| e(&eq.c[i])).collect::<Vec<_>>()));
    }
    if shows(what, What::Tau) {
        obj.insert("tau".into(), json!((0..n).map(|i| e(&eq.tau(i))).collect::<Vec<_>>()));
    }
    Value::Object(obj)
}

/// [Rᵀ, −Rᵀp; 0, 1].
fn rigid_inverse(t: &Matrix4<Expr>) -> Matrix4<Expr> {
    let mut inv = Matrix4::<Expr>::identity();
    for r in 0..3 {
        for c in 0..3 {
            inv[(r, c)] = t[(c, r)].clone();
        }
        let mut s = Expr::zero();
        for k in 0..3 {
            s -= t[(k, r)].clone() * t[(k, 3)].clone();
        }
        inv[(r, 3)] = s;
    }
    inv
}

fn matrix(s: &mut String, title: &str, m: &Matrix4<Expr>, p: &Printer) {
    let _ = writeln!(s, "{title} =");
    let cells: Vec<Vec<String>> = (0..4).map(|r| (0..4).map(|c| p.expr(&m[(r, c)])).collect()).collect();
    let widths: Vec<usize> = (0..4)
        .map(|c| (0..4).map(|r| cells[r][c].chars().count()).max().unwrap_or(1))
        .collect();
    for row in &cells {
        let padded: Vec<String> = row.iter().zip(&widths).map(|(x, w)| format!("{x:>w$}")).collect();
        let _ = writeln!(s, "  [ {} ]", padded.join("  "));
    }
}

/// "Show your work": the lecture's derivation, each step simplified.
// Index loops on purpose: the lecture's subscripts (i, j, c, d).
#[allow(clippy::needless_range_loop)]
fn steps(eq: &Equations, params: Params) -> String {
    let n = eq.n();
    let p = Printer::new(&eq.symbols, Style::Text);
    let le = &eq.le;
    let tail = &eq.setup.tail;
    let mut s = header(eq, params, "#", false);
    let _ = writeln!(s, "\n## Link transforms ⁰T_i (base ← link i frame)\n");
    for i in 0..n {
        matrix(&mut s, &format!("0T{}", i + 1), &(&le.t[i] * &tail[i]), &p);
    }
    let _ = writeln!(
        s,
        "\n## Derivative operators Q_j (in joint j's frame) and U_ij = dT_i/dq_j = 0T_(j-1) Q_j (j-1)T_i\n"
    );
    for j in 0..n {
        // Δ_j = ⁰T_{j−1} Q_j (⁰T_{j−1})⁻¹, so Q_j = (⁰T_{j−1})⁻¹ Δ_j ⁰T_{j−1} with ⁰T_{j−1} the
        // joint frame, which the joint's motion about/along its own axis leaves invariant.
        let frame = &le.t[j];
        let q = &(&rigid_inverse(frame) * &le.delta[j]) * frame;
        matrix(&mut s, &format!("Q{}", j + 1), &q, &p);
    }
    for i in 0..n {
        for j in 0..n {
            if le.moves(j, i) {
                matrix(&mut s, &format!("U{}{}", i + 1, j + 1), &(le.u_ij(i, j) * &tail[i]), &p);
            }
        }
    }
    let _ = writeln!(s, "\n## U_ijk = dU_ij/dq_k (non-zero ones, j ≤ k)\n");
    for i in 0..n {
        for j in 0..n {
            for k in j..n {
                let u = le.u_ijk(i, j, k) * &tail[i];
                if u.iter().any(|x| !x.is_zero()) {
                    matrix(&mut s, &format!("U{}{}{}", i + 1, j + 1, k + 1), &u, &p);
                }
            }
        }
    }
    let _ = writeln!(s, "\n## Pseudo-inertias J_i = ∫ r rᵀ dm (link i's frame)\n");
    for i in 0..n {
        let inv = rigid_inverse(&tail[i]);
        let j = &(&inv * &le.pseudo_inertia[i]) * inv.transpose();
        matrix(&mut s, &format!("J{}", i + 1), &j, &p);
    }
    let _ = writeln!(s, "\n## Inertia term D_ic = Σ_j Tr(U_jc J_j U_jiᵀ), j ≥ max(i, c)\n");
    for i in 0..n {
        for c in i..n {
            let _ = writeln!(s, "D{}{} = {}", i + 1, c + 1, p.expr(&eq.d[i][c]));
        }
    }
    let _ = writeln!(
        s,
        "\n## Coriolis and centrifugal term h_icd = Σ_j Tr(U_jcd J_j U_jiᵀ) (non-zero ones)\n"
    );
    for i in 0..n {
        for c in 0..n {
            for d in 0..n {
                if !eq.h[i][c][d].is_zero() {
                    let _ = writeln!(s, "h{}{}{} = {}", i + 1, c + 1, d + 1, p.expr(&eq.h[i][c][d]));
                }
            }
        }
    }
    let _ = writeln!(s, "\n## Gravity term C_i = Σ_j −m_j g U_ji r̄_j\n");
    for i in 0..n {
        let _ = writeln!(s, "C{} = {}", i + 1, p.expr(&eq.c[i]));
    }
    let _ = writeln!(s, "\n## τ_i = Σ_c D_ic q̈_c + Σ_c Σ_d h_icd q̇_c q̇_d + C_i\n");
    for i in 0..n {
        let _ = writeln!(s, "tau{} = {}", i + 1, p.expr(&eq.tau(i)));
    }
    s
}
