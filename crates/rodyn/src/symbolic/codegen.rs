//! Code generation: self-contained Rust or C functions computing τ(q, q̇, q̈) and, on request,
//! M(q) (row-major), h(q, q̇) = C(q, q̇) q̇ and g(q) from the closed-form expressions.
//!
//! τ is generated from whichever of two forms needs fewer operations: the expanded τ_i, or
//! Σ_c D_ic q̈_c + Σ_{c≤d} (2 − δ_cd) h_icd q̇_c q̇_d + C_i with each coefficient computed once.
//! Each expression is turned into a multivariate Horner scheme (greedily factoring out the
//! variable present in most terms: p = v·p₁ + p₀, recursively), into one expression graph per
//! function whose nodes are hash-consed — so a subexpression shared by several terms or outputs
//! (common-subexpression elimination) is computed once — and sin q_j, cos q_j are computed once
//! at the top. The model's numbers are used (the generated functions have no parameter inputs).

use super::derive::Equations;
use super::expr::{Expr, Var, VarKind};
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

/// Generated code and its operation counts, per function and in total.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The source text.
    pub code: String,
    /// (function name, operations) for each function.
    pub functions: Vec<(String, OpCount)>,
}

impl Generated {
    /// Operations of all functions together.
    pub fn total(&self) -> OpCount {
        self.functions.iter().fold(OpCount::default(), |a, (_, o)| a.plus(*o))
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Node {
    Const(u64),
    /// An input array element: 0 q, 1 qd, 2 qdd; index.
    Input(u8, usize),
    Sin(usize),
    Cos(usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Neg(usize),
}

#[derive(Default)]
struct Dag {
    nodes: Vec<Node>,
    index: HashMap<Node, usize>,
}

impl Dag {
    fn intern(&mut self, n: Node) -> usize {
        if let Some(&k) = self.index.get(&n) {
            return k;
        }
        // Commutative operations are stored in one order, so a·b and b·a are one node.
        let n = match n {
            Node::Add(a, b) if a > b => Node::Add(b, a),
            Node::Mul(a, b) if a > b => Node::Mul(b, a),
            n => n,
        };
        if let Some(&k) = self.index.get(&n) {
            return k;
        }
        self.nodes.push(n.clone());
        self.index.insert(n, self.nodes.len() - 1);
        self.nodes.len() - 1
    }
    fn constant(&mut self, x: f64) -> usize {
        self.intern(Node::Const(x.to_bits()))
    }
    fn value(&self, k: usize) -> Option<f64> {
        match self.nodes[k] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }
    fn mul(&mut self, a: usize, b: usize) -> usize {
        match (self.value(a), self.value(b)) {
            (Some(1.0), _) => b,
            (_, Some(1.0)) => a,
            (Some(-1.0), _) => self.intern(Node::Neg(b)),
            (_, Some(-1.0)) => self.intern(Node::Neg(a)),
            _ => self.intern(Node::Mul(a, b)),
        }
    }
    fn add(&mut self, a: usize, b: usize) -> usize {
        match (&self.nodes[a], &self.nodes[b]) {
            (_, Node::Neg(y)) => {
                let y = *y;
                self.intern(Node::Sub(a, y))
            }
            (Node::Neg(x), _) => {
                let x = *x;
                self.intern(Node::Sub(b, x))
            }
            _ => self.intern(Node::Add(a, b)),
        }
    }
}

/// The graph node of a variable of the equations.
fn leaf(dag: &mut Dag, eq: &Equations, v: Var) -> usize {
    let s = eq.symbols.of(v);
    match (s.role, v.kind()) {
        (Role::Angle(j), VarKind::Sin) => dag.intern(Node::Sin(j)),
        (Role::Angle(j), VarKind::Cos) => dag.intern(Node::Cos(j)),
        (Role::Angle(j), VarKind::Plain) | (Role::Displacement(j), _) => dag.intern(Node::Input(0, j)),
        (Role::Rate(j), _) => dag.intern(Node::Input(1, j)),
        (Role::Accel(j), _) => dag.intern(Node::Input(2, j)),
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

/// Emits one function: `inputs` the array parameters used, `outputs` the expressions.
fn function(eq: &Equations, lang: Lang, name: &str, inputs: &[&str], out: &str, exprs: &[Expr]) -> (String, OpCount) {
    let mut dag = Dag::default();
    let roots: Vec<usize> = exprs.iter().map(|e| build(&mut dag, eq, e)).collect();
    emit(eq, lang, name, inputs, out, dag, roots)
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
    let two = super::Q::from_integer(2.into());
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
                let qdd = dag.intern(Node::Input(2, c));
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
                let (a, b) = (dag.intern(Node::Input(1, c)), dag.intern(Node::Input(1, dd)));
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
    eq: &Equations,
    lang: Lang,
    name: &str,
    inputs: &[&str],
    out: &str,
    dag: Dag,
    roots: Vec<usize>,
) -> (String, OpCount) {
    let n = eq.n();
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

/// Generates τ (and with `all`, M row-major, h = C(q, q̇) q̇ and g) for `eq` (everything derived).
pub fn generate(eq: &Equations, lang: Lang, all: bool) -> Generated {
    let n = eq.n();
    let mut code = String::new();
    let mut functions = vec![];
    let header = format!(
        "// Generated by rodyn equations: {} ({n} joints). SI units: q rad or m, τ N·m or N.\n",
        eq.model
    );
    code += &header;
    if lang == Lang::C {
        code += "#include <math.h>\n";
    }
    let tau: Vec<Expr> = (0..n).map(|i| eq.tau(i)).collect();
    // τ from whichever form needs fewer operations: the expanded τ_i, or D, h, C assembled.
    let expanded = function(eq, lang, "tau", &["q", "qd", "qdd"], "tau", &tau);
    let (dag, roots) = structured_tau(eq);
    let structured = emit(eq, lang, "tau", &["q", "qd", "qdd"], "tau", dag, roots);
    let cost = |o: &OpCount| o.mul + o.add + o.neg;
    let (s, ops) = if cost(&structured.1) < cost(&expanded.1) {
        structured
    } else {
        expanded
    };
    code.push('\n');
    code += &s;
    functions.push(("tau".to_string(), ops));
    let mut push = |name: &str, inputs: &[&str], out: &str, exprs: &[Expr]| {
        let (s, ops) = function(eq, lang, name, inputs, out, exprs);
        code.push('\n');
        code += &s;
        functions.push((name.to_string(), ops));
    };
    if all {
        let m: Vec<Expr> = (0..n * n).map(|k| eq.d[k / n][k % n].clone()).collect();
        push("mass_matrix", &["q"], "m", &m);
        let h: Vec<Expr> = (0..n)
            .map(|i| {
                let mut s = Expr::zero();
                for c in 0..n {
                    s += &eq.coriolis(i, c) * &eq.symbols.qd(c);
                }
                s
            })
            .collect();
        push("h", &["q", "qd"], "h", &h);
        push("gravity", &["q"], "g", &eq.c);
    }
    Generated { code, functions }
}
