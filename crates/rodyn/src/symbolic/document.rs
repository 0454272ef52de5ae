//! The documents `rodyn equations` prints (and `rodyn.equations` returns in Python): the
//! derived quantities as text, LaTeX or Python (SymPy) lines, generated Rust or C, or the
//! lecture's derivation step by step ("show your work"). JSON is the command line's own (it
//! builds on [`entries`] and [`header`]).

use super::codegen::{generate, newton_euler_tau_cost, Form, Lang, OpCount};
use super::derive::{derive_within, Equations, HMethod, Wanted};
use super::expr::Expr;
use super::params::ParamMode;
use super::print::{Printer, Style};
use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::Matrix4;
use std::fmt::Write as _;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Readable text, one `NAME = EXPR` line per quantity (s12 = sin(q1 + q2), c1 = cos(q1)).
    Text,
    /// LaTeX, an `aligned` environment, one quantity per line.
    Latex,
    /// Python (SymPy) syntax, one `NAME = EXPR` line per quantity.
    Python,
    /// A self-contained Rust function `tau` (with [`What::All`] also `mass_matrix`, `h`, `gravity`).
    Rust,
    /// A self-contained C function `rodyn_tau` (with [`What::All`] also `rodyn_mass_matrix`,
    /// `rodyn_h`, `rodyn_gravity`).
    C,
}

/// Which quantities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum What {
    /// τ_i.
    Tau,
    /// The inertia term D_ic.
    D,
    /// The Coriolis and centrifugal terms h_icd (and, in Python, the Coriolis matrix).
    H,
    /// The gravity term C_i (the lecture's name; g_i in Python).
    C,
    /// All of them.
    All,
}

/// What to derive and how to print it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Request {
    /// The model's numbers or named parameters.
    pub params: ParamMode,
    /// Output format.
    pub format: Format,
    /// Which quantities.
    pub what: What,
    /// The derivation step by step (text) instead.
    pub steps: bool,
    /// For [`Format::Rust`] and [`Format::C`]: the form the code is generated from.
    pub form: Form,
}

/// A printed document.
#[derive(Clone, Debug)]
pub struct Document {
    /// The document.
    pub text: String,
    /// Notes of the derivation (e.g. the model's numbers used for symbolic parameters).
    pub notes: Vec<String>,
    /// For generated code, one line per function: its operations and those of both forms
    /// (`operations: tau: 265 mul, 192 add, 0 neg, 10 sin/cos (from the Newton–Euler; ...)`).
    pub operations: Vec<String>,
}

/// Is `format` generated code?
pub fn is_code(format: Format) -> bool {
    matches!(format, Format::Rust | Format::C)
}

/// Checks the combination: generated code uses the model's numbers, holds τ or everything, and
/// has no steps; a form other than [`Form::Best`] is for generated code only.
pub fn check(req: &Request) -> Result<()> {
    if is_code(req.format) {
        let bad = |m: &str| Err(Error::input("equations", m.to_string()));
        if req.params != ParamMode::Numeric {
            return bad("generated code (rust, c) uses the model's numbers: use numeric parameters");
        }
        if !matches!(req.what, What::Tau | What::All) {
            return bad("generated code (rust, c) holds τ (what: tau) or τ, M, h and g (what: all)");
        }
        if req.steps {
            return bad("the steps of the derivation are text: they cannot be generated code");
        }
    } else if req.form != Form::Best {
        return Err(Error::input(
            "equations",
            "the form (closed, newton-euler) chooses how generated code (rust, c) is built: use it with rust or c",
        ));
    }
    Ok(())
}

/// The work a derivation of the closed form may take (see [`super::expr::within_budget`]): a few
/// seconds of a release build. The Panda (9 joints) needs between 6·10⁶ and 10⁷, the UR5 and
/// the Puma 560 far less. Beyond it the expanded expressions are too large to print or to make
/// fast code from anyway, and a model whose joint rotations are general (a URDF's rounded π/2,
/// arbitrary axes: the xArm7) would need minutes to hours. The count is of work, not time, so a
/// model is over or within the budget on every machine alike.
pub const CLOSED_FORM_BUDGET: u64 = 12_000_000;

/// By default ([`derive_for`]), generated code with [`Form::Best`] tries the closed form only
/// within this much work per operation of the Newton–Euler τ ([`newton_euler_tau_cost`]), when
/// that is less than [`CLOSED_FORM_BUDGET`]. Measured per model (release build): the closed forms
/// whose τ or h win (the SCARA's, finger_edu's) need under 600 per operation; the UR5's and the
/// Kinova's (M and g win, τ and h lose) about 700; the Panda's over 6000, and then only its g
/// is cheaper (189 operations instead of 253), for 5 s of derivation. Past this the closed form
/// is not derived and every function comes from the Newton–Euler form (with a note); an explicit
/// budget ([`derive_for_within`]) is taken as given.
pub const BEST_WORK_PER_NEWTON_EULER_OP: u64 = 2_000;

/// Derives what `req` needs: every quantity for τ, code or steps; h as the lecture's traces
/// for the steps, else as the (identical, faster) Christoffel symbols of D. The closed form is
/// derived within [`CLOSED_FORM_BUDGET`] ([`derive_for_within`]), and for generated code with
/// [`Form::Best`] within [`BEST_WORK_PER_NEWTON_EULER_OP`] per operation of the Newton–Euler τ.
pub fn derive_for(model: &Model, dh_toml: Option<&str>, req: &Request) -> Result<Equations> {
    let payback = (is_code(req.format) && req.form == Form::Best).then(|| {
        let ops = newton_euler_tau_cost(model) as u64;
        (ops, ops.saturating_mul(BEST_WORK_PER_NEWTON_EULER_OP))
    });
    match payback.filter(|&(_, w)| w < CLOSED_FORM_BUDGET) {
        Some((ops, work)) => derive_budgeted(model, dh_toml, req, work, Some(ops)),
        None => derive_for_within(model, dh_toml, req, CLOSED_FORM_BUDGET),
    }
}

/// [`derive_for`] with a budget of `work` for the closed form (see [`CLOSED_FORM_BUDGET`]). Generated code
/// from the Newton–Euler form ([`Form::NewtonEuler`]) derives no closed form at all
/// ([`Equations::none`]). Over the budget, generated code with [`Form::Best`] falls back to the
/// Newton–Euler form for every function, with a note saying so; anything else needs the closed
/// form (text, LaTeX, Python, the steps, generated code with [`Form::ClosedForm`]) and is an
/// error naming the budget.
pub fn derive_for_within(model: &Model, dh_toml: Option<&str>, req: &Request, work: u64) -> Result<Equations> {
    derive_budgeted(model, dh_toml, req, work, None)
}

/// [`derive_for_within`]; `payback`: the work is [`BEST_WORK_PER_NEWTON_EULER_OP`] times these
/// operations of the Newton–Euler τ (for the note).
fn derive_budgeted(
    model: &Model,
    dh_toml: Option<&str>,
    req: &Request,
    work: u64,
    payback: Option<u64>,
) -> Result<Equations> {
    check(req)?;
    let code = is_code(req.format);
    if code && req.form == Form::NewtonEuler {
        return Equations::none(model, vec![]);
    }
    let only = |d, h, c| Wanted { d, h, c };
    let wanted = match req.what {
        _ if code || req.steps => Wanted::ALL,
        What::Tau | What::All => Wanted::ALL,
        What::D => only(true, false, false),
        What::H => only(false, true, false),
        What::C => only(false, false, true),
    };
    let method = if req.steps {
        HMethod::Traces
    } else {
        HMethod::Christoffel
    };
    if let Some(eq) = derive_within(model, req.params, dh_toml, wanted, method, work)? {
        return Ok(eq);
    }
    let name = model.name();
    let over = match payback {
        Some(ops) => format!(
            "the closed form (Lagrange–Euler) of {name} needs more work than {work} \
             ({BEST_WORK_PER_NEWTON_EULER_OP} per operation of the Newton–Euler τ's {ops}, beyond which it \
             is rarely the cheaper code; --budget sets the work)"
        ),
        None => format!("the closed form (Lagrange–Euler) of {name} needs more work than its budget ({work})"),
    };
    if code && req.form == Form::Best {
        return Equations::none(
            model,
            vec![format!(
                "{over}: every function is generated from the Newton–Euler form"
            )],
        );
    }
    let hint = if code {
        "generate the code from the Newton–Euler form (form newton-euler, or best to choose)"
    } else {
        "its expressions are too large to print; generated code (rust, c) can use the Newton–Euler form"
    };
    Err(Error::input("equations", format!("{over}: {hint}")))
}

/// Derives and prints the equations of `model` (`dh_toml`: its DH table, for named parameters).
pub fn document(model: &Model, dh_toml: Option<&str>, req: &Request) -> Result<Document> {
    let eq = derive_for(model, dh_toml, req)?;
    Ok(render(&eq, model, req))
}

/// Prints derived equations (`eq` from [`derive_for`] with the same `req`) of `model`.
pub fn render(eq: &Equations, model: &Model, req: &Request) -> Document {
    let mut operations = vec![];
    let text = if req.steps {
        steps(eq, req.params)
    } else {
        match req.format {
            Format::Text => text(eq, req.what, Style::Text, req.params),
            Format::Python => text(eq, req.what, Style::Python, req.params),
            Format::Latex => latex(eq, req.what, req.params),
            Format::Rust | Format::C => {
                let lang = if req.format == Format::Rust {
                    Lang::Rust
                } else {
                    Lang::C
                };
                let g = generate(eq, model, lang, req.what == What::All, req.form);
                let count = |o: &OpCount| format!("{} mul, {} add, {} neg, {} sin/cos", o.mul, o.add, o.neg, o.trig);
                for f in &g.functions {
                    operations.push(format!(
                        "operations: {}: {} (from the {}; closed form {}; Newton–Euler {})",
                        f.name,
                        count(&f.ops),
                        f.form.name(),
                        f.closed_form.as_ref().map_or_else(|| "not derived".to_string(), count),
                        count(&f.newton_euler)
                    ));
                }
                let comment: String = operations.iter().map(|l| format!("// {l}\n")).collect();
                comment + &g.code
            }
        }
    };
    Document {
        text,
        notes: eq.setup.notes.clone(),
        operations,
    }
}

/// Does `what` include `w`?
pub fn shows(what: What, w: What) -> bool {
    what == w || what == What::All
}

/// One `(name, expression)` per quantity, in the naming of `style`: text uses the lecture's
/// (D1_2, h1_1_2, C1 for gravity), python the field's (D1_2, h1_1_2, C1_2 for the Coriolis
/// matrix, g1 for gravity).
pub fn entries(eq: &Equations, what: What, python: bool) -> Vec<(String, Expr)> {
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

/// The header every format starts with: the model, the form of τ and, with named parameters,
/// each parameter with its value in the model (`comment` starts each line).
pub fn header(eq: &Equations, params: ParamMode, comment: &str, python: bool) -> String {
    let mut s = String::new();
    let kind = match params {
        ParamMode::Numeric => "the model's numbers",
        ParamMode::Symbolic if eq.symbols.params().is_empty() => "the model's numbers (no DH table to name)",
        ParamMode::Symbolic => "named parameters",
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

fn text(eq: &Equations, what: What, style: Style, params: ParamMode) -> String {
    let python = style == Style::Python;
    let mut s = header(eq, params, "#", python);
    let p = Printer::new(&eq.symbols, style);
    for (name, e) in entries(eq, what, python) {
        let _ = writeln!(s, "{name} = {}", p.expr(&e));
    }
    s
}

fn latex(eq: &Equations, what: What, params: ParamMode) -> String {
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
fn steps(eq: &Equations, params: ParamMode) -> String {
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
