//! Readable output of expressions: text, LaTeX and Python (SymPy syntax).
//!
//! An expression is first put into a printable structure ([`Sum`]), then rendered in a style:
//! * terms collected by rates: τ_i = [..] q̈_1 + .. + [..] q̇_c q̇_d + .. + gravity terms;
//! * in each coefficient, the common monomial factor (and sign, and a common rational when every
//!   coefficient is an integer multiple of it) pulled out;
//! * angle sums recognised: k c_A c_B − k s_A s_B → k c_(A+B) and k s_A c_B + k c_A s_B → k s_(A+B),
//!   repeatedly (c1 c2 − s1 s2 → c12, then c12 c3 − s12 s3 → c123);
//! * terms that differ only in their masses grouped: (m1/2 + m2) g a1 c1.
//!
//! Coefficients are exact rationals: an integer, a fraction with a small denominator (1/3), or
//! the exact decimal of a terminating one (9.81); a rational whose decimal does not terminate
//! and whose denominator exceeds 10⁴ (from a URDF's numbers) is printed to 17 significant digits.

use super::expr::{Expr, Mono, Var, VarKind, Q};
use super::params::{Role, Symbols};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::HashMap;

/// An output style.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Plain text: `m2 a1 a2 s2 qd1 qd2`, `c12`, `a1^2`.
    Text,
    /// LaTeX math: `m_{2} a_{1} a_{2} s_{2} \dot{q}_{1} \dot{q}_{2}`.
    Latex,
    /// Python / SymPy: `m2*a1*a2*sin(q2)*qd1*qd2`, `cos(q1 + q2)`, `a1**2`.
    Python,
}

/// A printable atom: a symbol, or the sine or cosine of a sum of angle symbols.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Atom {
    /// A symbol.
    Sym(usize),
    /// sin (`sin` true) or cos of the sum of the angle symbols `set` (sorted).
    Trig {
        /// Sine rather than cosine.
        sin: bool,
        /// The angle symbols summed.
        set: Vec<usize>,
    },
}

/// A factor of a printed term.
#[derive(Clone, Debug, PartialEq)]
pub enum Factor {
    /// An atom to a power.
    Pow(Atom, u32),
    /// A parenthesised sum.
    Group(Sum),
}

/// A printed term: a rational coefficient times factors.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The coefficient.
    pub coef: Q,
    /// The factors, in print order.
    pub factors: Vec<Factor>,
}

/// A printed sum of terms.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sum(pub Vec<Term>);

/// Turns expressions into [`Sum`]s and renders them.
pub struct Printer<'a> {
    symbols: &'a Symbols,
    /// The style rendered.
    pub style: Style,
}

type TrigFactors = Vec<(Atom, u32)>;

impl<'a> Printer<'a> {
    /// A printer over `symbols` in `style`.
    pub fn new(symbols: &'a Symbols, style: Style) -> Self {
        Printer { symbols, style }
    }

    /// Print order of a symbol: masses, gravity, other parameters, prismatic q, then rates.
    fn class(&self, sym: usize) -> (u8, usize) {
        let s = &self.symbols.list[sym];
        let c = match s.role {
            Role::Param { .. } if s.unit == "kg" => 0,
            Role::Param { .. } if s.unit == "m/s^2" => 1,
            Role::Param { .. } => 2,
            Role::Displacement(_) | Role::Angle(_) => 3,
            Role::Rate(_) => 5,
            Role::Accel(_) => 6,
        };
        (c, sym)
    }

    /// Is `f` a parenthesised sum of mass-only terms, such as (m1/2 + m2)?
    fn masses_only(&self, f: &Factor) -> bool {
        let Factor::Group(s) = f else { return false };
        s.0.iter().all(|t| {
            t.factors
                .iter()
                .all(|f| matches!(f, Factor::Pow(Atom::Sym(s), _) if self.class(*s).0 == 0))
        })
    }

    fn is_mass(&self, v: Var) -> bool {
        let s = self.symbols.of(v);
        v.kind() == VarKind::Plain && matches!(s.role, Role::Param { .. }) && s.unit == "kg"
    }

    /// Can angles `a` and `b` be printed as one sum? Joint angles only.
    fn joint_angle(&self, sym: usize) -> bool {
        matches!(self.symbols.list[sym].role, Role::Angle(_))
    }

    /// The printable structure of a rate-free expression (a coefficient).
    pub fn coefficient(&self, e: &Expr) -> Sum {
        if e.is_zero() {
            return Sum(vec![]);
        }
        let terms = e.terms();
        // Common monomial and sign.
        let mut g = terms[0].0.clone();
        for (m, _) in &terms[1..] {
            g = g.gcd(m);
        }
        let all_negative = terms.iter().all(|(_, c)| c.is_negative());
        let mut k = if all_negative { -Q::one() } else { Q::one() };
        // A common rational when every coefficient is an integer multiple of it.
        if terms.len() > 1 {
            let num_gcd = terms.iter().fold(BigInt::zero(), |a, (_, c)| a.gcd(c.numer()));
            let den_lcm = terms.iter().fold(BigInt::one(), |a, (_, c)| a.lcm(c.denom()));
            let first = terms[0].1.abs();
            if den_lcm.is_one() || terms.iter().all(|(_, c)| c.abs() == first) {
                k *= Q::new(num_gcd, den_lcm);
            }
        } else {
            k = terms[0].1.clone();
        }
        let inner: Vec<(Mono, Q)> = terms
            .iter()
            .map(|(m, c)| (m.divide(&g).expect("gcd divides"), c / &k))
            .collect();
        let mut sum = self.recognise(inner);
        // Angle sums can leave every term negative: pull the sign out too.
        if sum.0.len() > 1 && sum.0.iter().all(|t| t.coef.is_negative()) {
            for t in &mut sum.0 {
                t.coef = -t.coef.clone();
            }
            k = -k;
        }
        if k.is_one() && g.is_one() {
            return flatten(sum);
        }
        let mut outer = self.mono_factors(&g, vec![]);
        let coef = if sum.0.len() == 1 {
            let t = sum.0.pop().expect("one term");
            outer.extend(t.factors);
            k * t.coef
        } else {
            outer.push(Factor::Group(sum));
            k
        };
        // Pulled-out factors print before a group, except that a group of masses alone leads.
        let (mut lead, rest): (Vec<Factor>, Vec<Factor>) = outer.into_iter().partition(|f| self.masses_only(f));
        lead.extend(rest);
        Sum(vec![Term { coef, factors: lead }])
    }

    /// Factors of a monomial with trig atoms, in print order.
    fn mono_factors(&self, m: &Mono, trig: TrigFactors) -> Vec<Factor> {
        let mut plain: Vec<(usize, u32)> = vec![];
        let mut atoms: TrigFactors = trig;
        for (v, e) in m.factors() {
            match v.kind() {
                VarKind::Plain => plain.push((v.symbol(), e)),
                VarKind::Sin => atoms.push((
                    Atom::Trig {
                        sin: true,
                        set: vec![v.symbol()],
                    },
                    e,
                )),
                VarKind::Cos => atoms.push((
                    Atom::Trig {
                        sin: false,
                        set: vec![v.symbol()],
                    },
                    e,
                )),
            }
        }
        plain.sort_by_key(|&(s, _)| self.class(s));
        let (before, after): (Vec<_>, Vec<_>) = plain.into_iter().partition(|&(s, _)| self.class(s).0 <= 3);
        atoms.sort();
        before
            .into_iter()
            .map(|(s, e)| Factor::Pow(Atom::Sym(s), e))
            .chain(atoms.into_iter().map(|(a, e)| Factor::Pow(a, e)))
            .chain(after.into_iter().map(|(s, e)| Factor::Pow(Atom::Sym(s), e)))
            .collect()
    }

    /// Angle-sum recognition and mass grouping of (monomial, coefficient) terms.
    fn recognise(&self, terms: Vec<(Mono, Q)>) -> Sum {
        // (non-trig monomial, trig factors, coefficient)
        let mut ts: Vec<Option<(Mono, TrigFactors, Q)>> = terms
            .into_iter()
            .map(|(m, c)| {
                let mut trig: TrigFactors = vec![];
                let rest = Mono::from_terms_filtered(&m, |v| v.kind() == VarKind::Plain);
                for (v, e) in m.factors() {
                    if v.kind() != VarKind::Plain {
                        trig.push((
                            Atom::Trig {
                                sin: v.kind() == VarKind::Sin,
                                set: vec![v.symbol()],
                            },
                            e,
                        ));
                    }
                }
                trig.sort();
                Some((rest, trig, c))
            })
            .collect();
        loop {
            let mut index: HashMap<(Mono, TrigFactors), usize> = HashMap::new();
            for (k, t) in ts.iter().enumerate() {
                if let Some((m, tr, _)) = t {
                    index.insert((m.clone(), tr.clone()), k);
                }
            }
            let mut changed = false;
            for k in 0..ts.len() {
                let Some((m, tr, c)) = ts[k].clone() else { continue };
                'pairs: for x in 0..tr.len() {
                    for y in 0..tr.len() {
                        if x == y {
                            continue;
                        }
                        let (Atom::Trig { sin: sx, set: a }, Atom::Trig { sin: sy, set: b }) = (&tr[x].0, &tr[y].0)
                        else {
                            continue;
                        };
                        // c_A c_B (x < y) pairs with s_A s_B; s_A c_B pairs with c_A s_B.
                        let cos_pair = !*sx && !*sy && x < y;
                        let sin_pair = *sx && !*sy;
                        if !(cos_pair || sin_pair) || a.iter().any(|s| b.contains(s)) {
                            continue;
                        }
                        if !a.iter().chain(b.iter()).all(|&s| self.joint_angle(s)) {
                            continue;
                        }
                        let without = remove_two(&tr, x, y);
                        let partner_atoms = if cos_pair {
                            [(true, a.clone()), (true, b.clone())]
                        } else {
                            [(false, a.clone()), (true, b.clone())]
                        };
                        let mut partner = without.clone();
                        for (sin, set) in partner_atoms {
                            add_atom(&mut partner, Atom::Trig { sin, set }, 1);
                        }
                        let want = if cos_pair { -c.clone() } else { c.clone() };
                        let Some(&p) = index.get(&(m.clone(), partner.clone())) else {
                            continue;
                        };
                        if p == k || ts[p].as_ref().map(|t| &t.2) != Some(&want) {
                            continue;
                        }
                        let mut set: Vec<usize> = a.iter().chain(b.iter()).copied().collect();
                        set.sort();
                        let mut merged = without;
                        add_atom(&mut merged, Atom::Trig { sin: sin_pair, set }, 1);
                        index.remove(&(m.clone(), tr.clone()));
                        index.remove(&(m.clone(), partner));
                        ts[p] = None;
                        match index.get(&(m.clone(), merged.clone())) {
                            // Merges with an existing like term.
                            Some(&q) => {
                                let t = ts[q].as_mut().expect("indexed term");
                                t.2 += c.clone();
                                if t.2.is_zero() {
                                    ts[q] = None;
                                    index.remove(&(m.clone(), merged));
                                }
                                ts[k] = None;
                            }
                            None => {
                                index.insert((m.clone(), merged.clone()), k);
                                ts[k] = Some((m.clone(), merged, c.clone()));
                            }
                        }
                        changed = true;
                        break 'pairs;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        // Mass grouping: terms equal up to their mass factors share one group.
        type Group = (Mono, TrigFactors, Vec<(Mono, Q)>);
        let mut groups: Vec<Group> = vec![];
        for (m, tr, c) in ts.into_iter().flatten() {
            let masses = Mono::from_terms_filtered(&m, |v| self.is_mass(v));
            let rest = Mono::from_terms_filtered(&m, |v| !self.is_mass(v));
            match groups.iter_mut().find(|g| g.0 == rest && g.1 == tr) {
                Some(g) => g.2.push((masses, c)),
                None => groups.push((rest, tr, vec![(masses, c)])),
            }
        }
        groups.sort_by(|a, b| (a.1.len(), &a.1, &a.0).cmp(&(b.1.len(), &b.1, &b.0)));
        let mut out = vec![];
        for (rest, tr, masses) in groups {
            if masses.len() == 1 {
                let (ms, c) = masses.into_iter().next().expect("one");
                let full = ms.times_mono(&rest);
                out.push(Term {
                    coef: c,
                    factors: self.mono_factors(&full, tr),
                });
            } else {
                // (−m4 − m5) x prints as −(m4 + m5) x.
                let sign = if masses.iter().all(|(_, c)| c.is_negative()) {
                    -Q::one()
                } else {
                    Q::one()
                };
                let inner = Sum(masses
                    .into_iter()
                    .map(|(ms, c)| Term {
                        coef: c * &sign,
                        factors: self.mono_factors(&ms, vec![]),
                    })
                    .collect());
                let mut factors = vec![Factor::Group(inner)];
                factors.extend(self.mono_factors(&rest, tr));
                out.push(Term { coef: sign, factors });
            }
        }
        Sum(out)
    }

    /// The printable structure of an expression with rates: collected by the rate monomials
    /// (q̈ terms, then q̇ q̇ terms, then the rest).
    pub fn collected(&self, e: &Expr) -> Sum {
        let symbols = self.symbols;
        let groups = e.collect_by(|v| symbols.is_rate(v));
        let order = |m: &Mono| {
            let accel = m.factors().any(|(v, _)| matches!(symbols.of(v).role, Role::Accel(_)));
            let rate = m.factors().any(|(v, _)| matches!(symbols.of(v).role, Role::Rate(_)));
            (
                if accel {
                    0
                } else if rate {
                    1
                } else {
                    2
                },
                m.clone(),
            )
        };
        let mut groups = groups;
        groups.sort_by_key(|(m, _)| order(m));
        let mut out = vec![];
        for (key, coef) in groups {
            let mut s = self.coefficient(&coef);
            let rate_factors = self.mono_factors(&key, vec![]);
            if key.is_one() {
                out.append(&mut s.0);
            } else if s.0.len() == 1 {
                let mut t = s.0.pop().expect("one");
                t.factors.extend(rate_factors);
                out.push(t);
            } else {
                let mut factors = vec![Factor::Group(s)];
                factors.extend(rate_factors);
                out.push(Term {
                    coef: Q::one(),
                    factors,
                });
            }
        }
        Sum(out)
    }

    /// Renders an expression with rates, collected (see [`Printer::collected`]).
    pub fn expr(&self, e: &Expr) -> String {
        self.sum(&self.collected(e))
    }

    /// Renders a sum.
    pub fn sum(&self, s: &Sum) -> String {
        if s.0.is_empty() {
            return "0".to_string();
        }
        let mut out = String::new();
        for (k, t) in s.0.iter().enumerate() {
            let neg = t.coef.is_negative();
            let body = self.term_body(&t.coef.abs(), &t.factors);
            match (k, neg) {
                (0, false) => out.push_str(&body),
                (0, true) => {
                    out.push('-');
                    out.push_str(&body)
                }
                (_, false) => {
                    out.push_str(" + ");
                    out.push_str(&body)
                }
                (_, true) => {
                    out.push_str(" - ");
                    out.push_str(&body)
                }
            }
        }
        out
    }

    fn term_body(&self, coef: &Q, factors: &[Factor]) -> String {
        let parts: Vec<String> = factors.iter().map(|f| self.factor(f)).collect();
        let sep = match self.style {
            Style::Python => "*",
            _ => " ",
        };
        if parts.is_empty() {
            return self.number(coef);
        }
        let body = parts.join(sep);
        if coef.is_one() {
            return body;
        }
        format!("{}{sep}{body}", self.number(coef))
    }

    fn factor(&self, f: &Factor) -> String {
        match f {
            Factor::Group(s) => match self.style {
                Style::Latex => format!("\\left({}\\right)", self.sum(s)),
                _ => format!("({})", self.sum(s)),
            },
            Factor::Pow(a, e) => {
                let base = self.atom(a);
                match (e, self.style) {
                    (1, _) => base,
                    (e, Style::Text) => format!("{base}^{e}"),
                    (e, Style::Python) => format!("{base}**{e}"),
                    (e, Style::Latex) => match a {
                        Atom::Trig { .. } => format!("\\left({base}\\right)^{{{e}}}"),
                        Atom::Sym(_) => format!("{base}^{{{e}}}"),
                    },
                }
            }
        }
    }

    /// The name of an atom in this style.
    pub fn atom(&self, a: &Atom) -> String {
        match a {
            Atom::Sym(s) => self.symbol(*s),
            Atom::Trig { sin, set } => {
                let joints: Option<Vec<usize>> = set
                    .iter()
                    .map(|&s| match self.symbols.list[s].role {
                        Role::Angle(j) => Some(j + 1),
                        _ => None,
                    })
                    .collect();
                let f = if *sin { "sin" } else { "cos" };
                match (self.style, joints) {
                    (Style::Text, Some(j)) | (Style::Latex, Some(j)) => {
                        let sep = if j.iter().any(|&x| x >= 10) { "_" } else { "" };
                        let idx: Vec<String> = j.iter().map(|x| x.to_string()).collect();
                        let letter = if *sin { "s" } else { "c" };
                        if self.style == Style::Text {
                            format!("{letter}{}", idx.join(sep))
                        } else {
                            format!("{letter}_{{{}}}", idx.join(if sep.is_empty() { "" } else { "," }))
                        }
                    }
                    (Style::Latex, None) => {
                        let names: Vec<String> = set.iter().map(|&s| self.symbol(s)).collect();
                        format!("\\{f}{{{}}}", names.join(" + "))
                    }
                    _ => {
                        let names: Vec<String> = set.iter().map(|&s| self.symbol(s)).collect();
                        format!("{f}({})", names.join(" + "))
                    }
                }
            }
        }
    }

    /// A symbol's name in this style.
    pub fn symbol(&self, s: usize) -> String {
        let sym = &self.symbols.list[s];
        if self.style != Style::Latex {
            return sym.name.clone();
        }
        match sym.role {
            Role::Angle(j) | Role::Displacement(j) => format!("q_{{{}}}", j + 1),
            Role::Rate(j) => format!("\\dot{{q}}_{{{}}}", j + 1),
            Role::Accel(j) => format!("\\ddot{{q}}_{{{}}}", j + 1),
            Role::Param { .. } => latex_param(&sym.name),
        }
    }

    /// A rational number in this style.
    pub fn number(&self, q: &Q) -> String {
        let s = format_rational(q);
        match self.style {
            Style::Latex if s.contains('/') => format!("\\frac{{{}}}{{{}}}", q.numer(), q.denom()),
            _ => s,
        }
    }
}

/// `alpha2` → `\alpha_{2}`, `Ixx1` → `I_{xx,1}`, `m1` → `m_{1}`, `g` → `g`.
fn latex_param(name: &str) -> String {
    let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
    let (base, idx) = name.split_at(split);
    let base = match base {
        "alpha" => "\\alpha".to_string(),
        "theta" => "\\theta".to_string(),
        b if b.starts_with('I') && b.len() > 1 => return format!("I_{{{},{}}}", &b[1..], idx),
        b if b.len() > 1 && b.starts_with('c') => return format!("c_{{{},{}}}", &b[1..], idx),
        b if b.len() > 1 && b.starts_with('g') => return format!("g_{{{}}}", &b[1..]),
        "ht" => "h".to_string(),
        b => b.to_string(),
    };
    if idx.is_empty() {
        base
    } else {
        format!("{base}_{{{idx}}}")
    }
}

/// A rational as text: integer, small fraction (`1/3`), exact terminating decimal (`9.81`), or
/// 17 significant digits.
pub fn format_rational(q: &Q) -> String {
    if q.denom().is_one() {
        return q.numer().to_string();
    }
    let mut d = q.denom().clone();
    let (two, five) = (BigInt::from(2), BigInt::from(5));
    let (mut a, mut b) = (0u32, 0u32);
    while (&d % &two).is_zero() {
        d /= &two;
        a += 1;
    }
    while (&d % &five).is_zero() {
        d /= &five;
        b += 1;
    }
    let small = q.denom().to_u64().is_some_and(|x| x <= 16);
    if d.is_one() && !(small && b == 0) {
        // Terminating decimal: numer · 10^k / denom is an integer for k = max(a, b).
        let k = a.max(b);
        let scaled: BigInt = q.numer() * num_traits::pow(BigInt::from(10), k as usize) / q.denom();
        let neg = scaled.is_negative();
        let digits = scaled.abs().to_string();
        let k = k as usize;
        let padded = if digits.len() <= k {
            format!("{}{digits}", "0".repeat(k + 1 - digits.len()))
        } else {
            digits
        };
        let (int, frac) = padded.split_at(padded.len() - k);
        return format!("{}{int}.{frac}", if neg { "-" } else { "" });
    }
    if q.denom().to_u64().is_some_and(|x| x <= 10_000) {
        return format!("{}/{}", q.numer(), q.denom());
    }
    format!("{:e}", q.to_f64().unwrap_or(f64::NAN))
}

/// A sum that is one parenthesised group with coefficient 1 is that group.
fn flatten(mut s: Sum) -> Sum {
    if s.0.len() == 1 && s.0[0].coef.is_one() && s.0[0].factors.len() == 1 {
        if let Factor::Group(inner) = &s.0[0].factors[0] {
            return inner.clone();
        }
    }
    if s.0.len() == 1 && s.0[0].factors.is_empty() {
        return s;
    }
    s.0.shrink_to_fit();
    s
}

fn remove_two(tr: &TrigFactors, x: usize, y: usize) -> TrigFactors {
    let mut out = tr.clone();
    for idx in [x.max(y), x.min(y)] {
        if out[idx].1 > 1 {
            out[idx].1 -= 1;
        } else {
            out.remove(idx);
        }
    }
    out
}

fn add_atom(tr: &mut TrigFactors, a: Atom, e: u32) {
    match tr.iter_mut().find(|(b, _)| *b == a) {
        Some(slot) => slot.1 += e,
        None => {
            tr.push((a, e));
            tr.sort();
        }
    }
}

impl Mono {
    /// The factors of `m` whose variables `keep` selects.
    pub fn from_terms_filtered(m: &Mono, keep: impl Fn(Var) -> bool) -> Mono {
        let mut out = Mono::one();
        for (v, e) in m.factors() {
            if keep(v) {
                out = out.times_mono(&Mono::var(v, e));
            }
        }
        out
    }
}
