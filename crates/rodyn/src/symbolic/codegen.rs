//! Code generation: self-contained Rust or C functions computing τ(q, q̇, q̈) and, on request,
//! M(q) (row-major), h(q, q̇) = C(q, q̇) q̇ and g(q) from the closed-form expressions.
//!
//! Each function is generated from whichever of two forms needs fewer operations ([`Form`]):
//! the closed form — for τ the cheaper of the expanded τ_i and
//! Σ_c D_ic q̈_c + Σ_{c≤d} (2 − δ_cd) h_icd q̇_c q̇_d + C_i with each coefficient computed once —
//! or the customized Newton–Euler recursion of [`super::newton_euler`](mod@super::newton_euler),
//! unrolled on the model's numbers. Each closed-form expression is turned into a multivariate Horner scheme (greedily factoring out the
//! variable present in most terms: p = v·p₁ + p₀, recursively), into one expression graph per
//! function whose nodes are hash-consed — so a subexpression shared by several terms or outputs
//! (common-subexpression elimination) is computed once — and sin q_j, cos q_j are computed once
//! at the top. The model's numbers are used (the generated functions have no parameter inputs).

use super::dag::{Dag, Node};
use super::derive::Equations;
use super::expr::{Expr, Var, VarKind, Q};
use super::params::Role;
use num_traits::ToPrimitive;
use std::collections::HashMap;
use std::fmt::Write as _;

/// The target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// Rust: `pub fn tau(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N]`, ...
    Rust,
    /// C99: `void rodyn_tau(const double *q, const double *qd, const double *qdd, double *tau)`, ...
    C,
}

/// Arithmetic operations of generated code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Multiplications.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// Negations.
    pub neg: usize,
    /// sin and cos calls.
    pub trig: usize,
}

impl OpCount {
    fn plus(self, o: OpCount) -> OpCount {
        OpCount {
            mul: self.mul + o.mul,
            add: self.add + o.add,
            neg: self.neg + o.neg,
            trig: self.trig + o.trig,
        }
    }
}

/// The graph node of a variable of the equations.
fn leaf(dag: &mut Dag, eq: &Equations, v: Var) -> usize {
    let s = eq.symbols.of(v);
    match (s.role, v.kind()) {
        (Role::Angle(j), VarKind::Sin) => dag.sin(j),
        (Role::Angle(j), VarKind::Cos) => dag.cos(j),
        (Role::Angle(j), VarKind::Plain) | (Role::Displacement(j), _) => dag.input(0, j),
        (Role::Rate(j), _) => dag.input(1, j),
        (Role::Accel(j), _) => dag.input(2, j),
        // Numeric parameters only: a named parameter takes its model value.
        (Role::Param { .. }, VarKind::Plain) => dag.constant(s.value),
        (Role::Param { .. }, VarKind::Sin) => dag.constant(s.value.sin()),
        (Role::Param { .. }, VarKind::Cos) => dag.constant(s.value.cos()),
    }
}

/// Horner scheme of a list of (factors, coefficient) terms; `None` for 0.
fn horner(dag: &mut Dag, eq: &Equations, terms: Vec<(Vec<(Var, u32)>, f64)>) -> Option<usize> {
    if terms.is_empty() {
        return None;
    }
    let mut count: HashMap<Var, usize> = HashMap::new();
    for (f, _) in &terms {
        for (v, _) in f {
            *count.entry(*v).or_default() += 1;
        }
    }
    let Some((&v, _)) = count.iter().max_by_key(|(v, c)| (**c, std::cmp::Reverse(**v))) else {
        let sum: f64 = terms.iter().map(|(_, c)| c).sum();
        return Some(dag.constant(sum));
    };
    let (mut with, mut without) = (vec![], vec![]);
    for (mut f, c) in terms {
        match f.iter().position(|(x, _)| *x == v) {
            Some(p) => {
                f[p].1 -= 1;
                if f[p].1 == 0 {
                    f.remove(p);
                }
                with.push((f, c));
            }
            None => without.push((f, c)),
        }
    }
    let x = leaf(dag, eq, v);
    let inner = horner(dag, eq, with).expect("non-empty");
    let prod = dag.mul(x, inner);
    Some(match horner(dag, eq, without) {
        Some(rest) => dag.add(rest, prod),
        None => prod,
    })
}

fn build(dag: &mut Dag, eq: &Equations, e: &Expr) -> usize {
    let terms: Vec<(Vec<(Var, u32)>, f64)> = e
        .terms()
        .iter()
        .map(|(m, c)| (m.factors().collect(), c.to_f64().unwrap_or(f64::NAN)))
        .collect();
    horner(dag, eq, terms).unwrap_or_else(|| dag.constant(0.0))
}

fn literal(x: f64) -> String {
    let s = format!("{x:?}");
    let s = if s.contains(['.', 'e']) { s } else { format!("{s}.0") };
    if x < 0.0 {
        format!("({s})")
    } else {
        s
    }
}

/// The graph of the closed-form expressions `exprs`, one root each.
fn closed_form_graph(eq: &Equations, exprs: &[Expr]) -> (Dag, Vec<usize>) {
    let mut dag = Dag::default();
    let roots: Vec<usize> = exprs.iter().map(|e| build(&mut dag, eq, e)).collect();
    (dag, roots)
}

/// τ in its structured form: τ_i = Σ_c D_ic q̈_c + Σ_{c≤d} (2 − δ_cd) h_icd q̇_c q̇_d + C_i, each
/// coefficient a Horner scheme, D_ic = D_ci and the q̇_c q̇_d products shared.
// Index loops on purpose: the lecture's subscripts (i, c, d).
#[allow(clippy::needless_range_loop)]
fn structured_tau(eq: &Equations) -> (Dag, Vec<usize>) {
    let n = eq.n();
    let mut dag = Dag::default();
    let mut d = vec![vec![None; n]; n];
    for i in 0..n {
        for c in i..n {
            let e = &eq.d[i][c];
            if !e.is_zero() {
                let k = build(&mut dag, eq, e);
                d[i][c] = Some(k);
                d[c][i] = Some(k);
            }
        }
    }
    let two = Q::from_integer(2.into());
    let mut roots = vec![];
    for i in 0..n {
        let mut acc: Option<usize> = (!eq.c[i].is_zero()).then(|| build(&mut dag, eq, &eq.c[i]));
        let add = |dag: &mut Dag, acc: &mut Option<usize>, x: usize| {
            *acc = Some(match *acc {
                Some(a) => dag.add(a, x),
                None => x,
            });
        };
        for c in 0..n {
            if let Some(k) = d[i][c] {
                let qdd = dag.input(2, c);
                let t = dag.mul(k, qdd);
                add(&mut dag, &mut acc, t);
            }
            for dd in c..n {
                let h = &eq.h[i][c][dd];
                if h.is_zero() {
                    continue;
                }
                let h = if c == dd { h.clone() } else { h.scale(&two) };
                let k = build(&mut dag, eq, &h);
                let (a, b) = (dag.input(1, c), dag.input(1, dd));
                let rates = dag.mul(a, b);
                let t = dag.mul(k, rates);
                add(&mut dag, &mut acc, t);
            }
        }
        roots.push(acc.unwrap_or_else(|| dag.constant(0.0)));
    }
    (dag, roots)
}

/// Emits a function computing the graph nodes `roots`.
fn emit(
    n: usize,
    lang: Lang,
    name: &str,
    inputs: &[&str],
    out: &str,
    dag: Dag,
    roots: Vec<usize>,
) -> (String, OpCount) {
    // Nodes reachable from the outputs.
    let mut used = vec![false; dag.nodes.len()];
    let mut stack = roots.clone();
    while let Some(k) = stack.pop() {
        if used[k] {
            continue;
        }
        used[k] = true;
        match dag.nodes[k] {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => stack.extend([a, b]),
            Node::Neg(a) => stack.push(a),
            _ => {}
        }
    }
    let names = ["q", "qd", "qdd"];
    let mut ops = OpCount::default();
    let mut body = String::new();
    let mut var: Vec<String> = vec![String::new(); dag.nodes.len()];
    let decl = match lang {
        Lang::Rust => "let",
        Lang::C => "const double",
    };
    for k in 0..dag.nodes.len() {
        if !used[k] {
            continue;
        }
        let (expr, named) = match &dag.nodes[k] {
            Node::Const(b) => (literal(f64::from_bits(*b)), false),
            Node::Input(a, j) => (format!("{}[{j}]", names[*a as usize]), false),
            Node::Sin(j) => {
                ops.trig += 1;
                var[k] = format!("s{}", j + 1);
                let call = match lang {
                    Lang::Rust => format!("q[{j}].sin()"),
                    Lang::C => format!("sin(q[{j}])"),
                };
                let _ = writeln!(body, "    {decl} {} = {call};", var[k]);
                continue;
            }
            Node::Cos(j) => {
                ops.trig += 1;
                var[k] = format!("c{}", j + 1);
                let call = match lang {
                    Lang::Rust => format!("q[{j}].cos()"),
                    Lang::C => format!("cos(q[{j}])"),
                };
                let _ = writeln!(body, "    {decl} {} = {call};", var[k]);
                continue;
            }
            Node::Add(a, b) => {
                ops.add += 1;
                (format!("{} + {}", var[*a], var[*b]), true)
            }
            Node::Sub(a, b) => {
                ops.add += 1;
                (format!("{} - {}", var[*a], var[*b]), true)
            }
            Node::Mul(a, b) => {
                ops.mul += 1;
                (format!("{} * {}", var[*a], var[*b]), true)
            }
            Node::Neg(a) => {
                ops.neg += 1;
                (format!("-{}", var[*a]), true)
            }
        };
        if named {
            var[k] = format!("x{k}");
            let _ = writeln!(body, "    {decl} x{k} = {expr};");
        } else {
            var[k] = expr;
        }
    }
    let m = roots.len();
    let mut s = String::new();
    match lang {
        Lang::Rust => {
            let args: Vec<String> = inputs.iter().map(|a| format!("{a}: &[f64; {n}]")).collect();
            let _ = writeln!(
                s,
                "#[allow(unused_variables, clippy::all)]\npub fn {name}({}) -> [f64; {m}] {{",
                args.join(", ")
            );
            s += &body;
            let outs: Vec<&str> = roots.iter().map(|&r| var[r].as_str()).collect();
            let _ = writeln!(s, "    [{}]\n}}", outs.join(", "));
        }
        Lang::C => {
            let args: Vec<String> = inputs.iter().map(|a| format!("const double *{a}")).collect();
            let _ = writeln!(s, "void rodyn_{name}({}, double *{out}) {{", args.join(", "));
            s += &body;
            for (i, &r) in roots.iter().enumerate() {
                let _ = writeln!(s, "    {out}[{i}] = {};", var[r]);
            }
            let _ = writeln!(s, "}}");
        }
    }
    (s, ops)
}

/// Which form generated code is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// Per function, whichever of the two below needs fewer operations (mul + add + neg).
    Best,
    /// The closed-form expressions (for τ the cheaper of the expanded τ_i and the assembly of
    /// D, h, C), as Horner schemes.
    ClosedForm,
    /// The customized Newton–Euler recursion on the model's numbers
    /// ([`super::newton_euler`](mod@super::newton_euler)).
    NewtonEuler,
}

impl Form {
    /// "best", "closed form" or "Newton–Euler".
    pub fn name(self) -> &'static str {
        match self {
            Form::Best => "best",
            Form::ClosedForm => "closed form",
            Form::NewtonEuler => "Newton–Euler",
        }
    }
}

/// One generated function: the form it was built from, its operations, and those of both forms.
#[derive(Clone, Debug)]
pub struct Function {
    /// `tau`, `mass_matrix`, `h` or `gravity`.
    pub name: String,
    /// The form used ([`Form::ClosedForm`] or [`Form::NewtonEuler`]).
    pub form: Form,
    /// Operations of the emitted function.
    pub ops: OpCount,
    /// Operations from the closed form (`None`: not derived, see [`Equations::closed_form`]).
    pub closed_form: Option<OpCount>,
    /// Operations from the customized Newton–Euler recursion.
    pub newton_euler: OpCount,
}

/// Generated code and its operation counts, per function.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The source text.
    pub code: String,
    /// The functions, in order.
    pub functions: Vec<Function>,
}

impl Generated {
    /// Operations of all functions together.
    pub fn total(&self) -> OpCount {
        self.functions.iter().fold(OpCount::default(), |a, f| a.plus(f.ops))
    }
}

fn cost(o: &OpCount) -> usize {
    o.mul + o.add + o.neg
}

/// The operations (mul + add + neg) of τ generated from the Newton–Euler form, the cost any
/// closed form must beat to be chosen by [`Form::Best`]. Linear in the number of bodies.
pub fn newton_euler_tau_cost(model: &crate::Model) -> usize {
    use super::newton_euler::{newton_euler, Accel};
    let mut dag = Dag::default();
    let roots = newton_euler(&mut dag, model, true, Accel::Input, true);
    cost(&emit(model.nv(), Lang::C, "tau", &["q", "qd", "qdd"], "tau", dag, roots).1)
}

/// Generates τ (and with `all`, M row-major, h = C(q, q̇) q̇ and g) for `eq` of `model`, each
/// function from `form` (with [`Form::Best`], the cheaper one). The closed form is used only if
/// `eq` holds it ([`Equations::closed_form`]: everything derived); without it every function is
/// generated from the Newton–Euler form, whose size grows linearly with the number of bodies
/// (τ, h, g; M, n columns, at most quadratically).
pub fn generate(eq: &Equations, model: &crate::Model, lang: Lang, all: bool, form: Form) -> Generated {
    use super::newton_euler::{newton_euler, Accel};
    let n = eq.n();
    let mut code = format!(
        "// Generated by rodyn equations: {} ({n} joints). SI units: q rad or m, τ N·m or N.\n",
        eq.model
    );
    if lang == Lang::C {
        code += "#include <math.h>\n";
    }
    let closed_form = eq.closed_form;
    let mut functions = vec![];
    let mut push =
        |name: &str, inputs: &[&str], out: &str, closed: &dyn Fn() -> Vec<(Dag, Vec<usize>)>, ne: (Dag, Vec<usize>)| {
            let closed = closed_form.then(|| {
                closed()
                    .into_iter()
                    .map(|(dag, roots)| emit(n, lang, name, inputs, out, dag, roots))
                    .min_by_key(|(_, o)| cost(o))
                    .expect("a closed form")
            });
            let ne = emit(n, lang, name, inputs, out, ne.0, ne.1);
            let use_ne = match (&closed, form) {
                (None, _) | (_, Form::NewtonEuler) => true,
                (Some(c), Form::Best) => cost(&ne.1) < cost(&c.1),
                (Some(_), Form::ClosedForm) => false,
            };
            let closed_ops = closed.as_ref().map(|c| c.1);
            let (chosen, (text, ops)) = match closed {
                Some(c) if !use_ne => (Form::ClosedForm, c),
                _ => (Form::NewtonEuler, (ne.0, ne.1)),
            };
            code.push('\n');
            code += &text;
            functions.push(Function {
                name: name.to_string(),
                form: chosen,
                ops,
                closed_form: closed_ops,
                newton_euler: ne.1,
            });
        };
    let ne = |rates: bool, accel: Accel, gravity: bool| {
        let mut dag = Dag::default();
        let roots = newton_euler(&mut dag, model, rates, accel, gravity);
        (dag, roots)
    };
    push(
        "tau",
        &["q", "qd", "qdd"],
        "tau",
        &|| {
            let tau: Vec<Expr> = (0..n).map(|i| eq.tau(i)).collect();
            vec![closed_form_graph(eq, &tau), structured_tau(eq)]
        },
        ne(true, Accel::Input, true),
    );
    if all {
        // M by columns: column k is the Newton–Euler pass with q̈ = e_k; entry (i, c) is read
        // from column max(i, c) (the rows of a column above its index need only the ancestors).
        let mut dag = Dag::default();
        let cols: Vec<Vec<usize>> = (0..n)
            .map(|k| newton_euler(&mut dag, model, false, Accel::Unit(k), false))
            .collect();
        let roots: Vec<usize> = (0..n * n)
            .map(|k| (k / n, k % n))
            .map(|(i, c)| cols[i.max(c)][i.min(c)])
            .collect();
        push(
            "mass_matrix",
            &["q"],
            "m",
            &|| {
                let m: Vec<Expr> = (0..n * n).map(|k| eq.d[k / n][k % n].clone()).collect();
                vec![closed_form_graph(eq, &m)]
            },
            (dag, roots),
        );
        push(
            "h",
            &["q", "qd"],
            "h",
            &|| {
                let h: Vec<Expr> = (0..n)
                    .map(|i| {
                        let mut s = Expr::zero();
                        for c in 0..n {
                            s += &eq.coriolis(i, c) * &eq.symbols.qd(c);
                        }
                        s
                    })
                    .collect();
                vec![closed_form_graph(eq, &h)]
            },
            ne(true, Accel::Zero, false),
        );
        push(
            "gravity",
            &["q"],
            "g",
            &|| vec![closed_form_graph(eq, &eq.c)],
            ne(false, Accel::Zero, true),
        );
    }
    Generated { code, functions }
}
