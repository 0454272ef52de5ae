//! The expression type: sparse polynomials with exact rational coefficients in the sines and
//! cosines of angles, plain symbols (parameters, prismatic joint variables, rates).
//!
//! Canonical form: a sum of distinct monomials with non-zero coefficients, sorted. The trig rule
//! s² + c² = 1 is built in: every s_k² is rewritten as 1 − c_k², so no monomial holds a sine to a
//! power above one. With that single rule (a Gröbner basis of the ideal (s_k² + c_k² − 1)) the form
//! is canonical: two expressions are equal as functions exactly when they are equal here, and
//! zero is recognised exactly — the property the Lagrange–Euler sums need to cancel terms.
//!
//! Why this and not a general computer-algebra tree: the equations of motion are polynomials in
//! s_k, c_k, the parameters and the rates, nothing else, so a flat polynomial representation loses
//! nothing, never swells (like terms merge at once) and multiplies in time proportional to the
//! number of term pairs. Expressions are shared (`Arc`), so the many clones of the generic engine
//! cost a reference count. Coefficients are `BigRational`: the model's decimal numbers are exact
//! rationals with denominators 10^k, whose products overflow any fixed-width integer within a few
//! multiplications on a URDF robot.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cell::Cell;
use std::collections::hash_map::Entry;
use std::collections::HashMap;
use std::fmt;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::Arc;

/// An exact rational coefficient.
pub type Q = BigRational;

/// What a [`Var`] stands for, given its symbol `x`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarKind {
    /// The symbol itself, x.
    Plain,
    /// sin x (x an angle).
    Sin,
    /// cos x (x an angle).
    Cos,
}

/// A polynomial variable: a symbol (an index into a [`crate::symbolic::params::Symbols`] table) and
/// whether the variable is the symbol itself or its sine or cosine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(u32);

impl Var {
    /// The symbol `sym` itself.
    pub fn plain(sym: usize) -> Var {
        Var((sym as u32) << 2)
    }
    /// sin of symbol `sym`.
    pub fn sin(sym: usize) -> Var {
        Var(((sym as u32) << 2) | 1)
    }
    /// cos of symbol `sym`.
    pub fn cos(sym: usize) -> Var {
        Var(((sym as u32) << 2) | 2)
    }
    /// The symbol index.
    pub fn symbol(self) -> usize {
        (self.0 >> 2) as usize
    }
    /// Plain, sine or cosine.
    pub fn kind(self) -> VarKind {
        match self.0 & 3 {
            0 => VarKind::Plain,
            1 => VarKind::Sin,
            _ => VarKind::Cos,
        }
    }
}

/// A monomial: variables with positive exponents, packed `var << 8 | exponent`, sorted.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Mono(Box<[u32]>);

impl Mono {
    /// The monomial 1.
    pub fn one() -> Mono {
        Mono(Box::new([]))
    }
    /// A single variable to a power (≥ 1, < 256).
    pub fn var(v: Var, exp: u32) -> Mono {
        assert!((1..256).contains(&exp), "exponent out of range");
        Mono(Box::new([(v.0 << 8) | exp]))
    }
    /// (variable, exponent) pairs in order.
    pub fn factors(&self) -> impl Iterator<Item = (Var, u32)> + '_ {
        self.0.iter().map(|w| (Var(w >> 8), w & 0xff))
    }
    /// Exponent of `v` (0 if absent).
    pub fn exponent(&self, v: Var) -> u32 {
        self.factors().find(|(x, _)| *x == v).map_or(0, |(_, e)| e)
    }
    /// Is this the monomial 1?
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }
    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.factors().map(|(_, e)| e).sum()
    }
    fn from_factors(f: impl IntoIterator<Item = (Var, u32)>) -> Mono {
        let mut w: Vec<u32> = f
            .into_iter()
            .filter(|&(_, e)| e > 0)
            .map(|(v, e)| {
                assert!(e < 256, "exponent overflow in a symbolic monomial");
                (v.0 << 8) | e
            })
            .collect();
        w.sort_unstable();
        Mono(w.into_boxed_slice())
    }
    /// The product, as raw (not yet trig-reduced) factors.
    fn times(&self, other: &Mono) -> Vec<(Var, u32)> {
        let (a, b) = (&self.0, &other.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            let (va, vb) = (a[i] >> 8, b[j] >> 8);
            if va == vb {
                out.push((Var(va), (a[i] & 0xff) + (b[j] & 0xff)));
                i += 1;
                j += 1;
            } else if va < vb {
                out.push((Var(va), a[i] & 0xff));
                i += 1;
            } else {
                out.push((Var(vb), b[j] & 0xff));
                j += 1;
            }
        }
        out.extend(a[i..].iter().map(|w| (Var(w >> 8), w & 0xff)));
        out.extend(b[j..].iter().map(|w| (Var(w >> 8), w & 0xff)));
        out
    }
    /// The product of two monomials (no trig reduction: for printing).
    pub fn times_mono(&self, other: &Mono) -> Mono {
        Mono::from_factors(self.times(other))
    }
    /// Divides by `other` if it divides this monomial.
    pub fn divide(&self, other: &Mono) -> Option<Mono> {
        let mut f: Vec<(Var, u32)> = self.factors().collect();
        for (v, e) in other.factors() {
            let slot = f.iter_mut().find(|(x, _)| *x == v)?;
            if slot.1 < e {
                return None;
            }
            slot.1 -= e;
        }
        Some(Mono::from_factors(f))
    }
    /// The greatest common divisor of two monomials.
    pub fn gcd(&self, other: &Mono) -> Mono {
        Mono::from_factors(
            self.factors()
                .filter_map(|(v, e)| Some((v, e.min(other.exponent(v)))).filter(|&(_, e)| e > 0)),
        )
    }
}

/// Calls `emit(monomial, sign-free integer factor)` for the trig-reduced expansion of a raw
/// product: s^e = s^(e mod 2) (1 − c²)^(e div 2).
fn reduce(raw: Vec<(Var, u32)>, emit: &mut dyn FnMut(Mono, i64)) {
    let Some(pos) = raw.iter().position(|&(v, e)| v.kind() == VarKind::Sin && e >= 2) else {
        emit(Mono::from_factors(raw), 1);
        return;
    };
    let (s, e) = raw[pos];
    let cos = Var::cos(s.symbol());
    let half = e / 2;
    // (1 − c²)^half = Σ_k binom(half, k) (−1)^k c^(2k)
    let mut binom: i64 = 1;
    for k in 0..=half {
        let mut f = raw.clone();
        f[pos].1 = e % 2;
        match f.iter_mut().find(|(v, _)| *v == cos) {
            Some(slot) => slot.1 += 2 * k,
            None => f.push((cos, 2 * k)),
        }
        let sign = if k % 2 == 0 { binom } else { -binom };
        reduce(f, &mut |m, c| emit(m, c * sign));
        binom = binom * (half - k) as i64 / (k + 1) as i64;
    }
}

/// A symbolic expression in canonical form (see the module documentation).
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Expr(Arc<Vec<(Mono, Q)>>);

impl Expr {
    /// 0.
    pub fn zero() -> Expr {
        Expr::default()
    }
    /// An exact rational constant.
    pub fn constant(q: Q) -> Expr {
        if q.is_zero() {
            Expr::zero()
        } else {
            Expr(Arc::new(vec![(Mono::one(), q)]))
        }
    }
    /// An integer constant.
    pub fn int(k: i64) -> Expr {
        Expr::constant(Q::from_integer(BigInt::from(k)))
    }
    /// A variable.
    pub fn var(v: Var) -> Expr {
        Expr(Arc::new(vec![(Mono::var(v, 1), Q::one())]))
    }
    /// The symbol `sym` itself.
    pub fn symbol(sym: usize) -> Expr {
        Expr::var(Var::plain(sym))
    }
    /// Builds the canonical form from arbitrary (monomial, coefficient) pairs (merged, zeros dropped).
    pub fn from_terms(terms: impl IntoIterator<Item = (Mono, Q)>) -> Expr {
        let mut acc: HashMap<Mono, Q> = HashMap::new();
        for (m, c) in terms {
            *acc.entry(m).or_insert_with(Q::zero) += c;
        }
        let mut v: Vec<(Mono, Q)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        v.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        Expr(Arc::new(v))
    }
    /// The terms, sorted by monomial.
    pub fn terms(&self) -> &[(Mono, Q)] {
        &self.0
    }
    /// Number of terms (0 for the expression 0, see [`Expr::is_zero`]).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.0.len()
    }
    /// What work on this expression is counted in (see [`within_budget`]): its number of terms,
    /// the factors of their monomials, and the 64-bit words of their coefficients (numerator
    /// and denominator, at least 1 per term), summed.
    fn size(&self) -> (u64, u64, u64) {
        self.0.iter().fold((0, 0, 0), |(t, f, w), (m, c)| {
            (
                t + 1,
                f + m.0.len() as u64,
                w + (c.numer().bits() + c.denom().bits()) / 64 + 1,
            )
        })
    }
    /// Is this 0?
    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }
    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Q> {
        match self.0.as_slice() {
            [] => Some(Q::zero()),
            [(m, c)] if m.is_one() => Some(c.clone()),
            _ => None,
        }
    }
    /// The single variable this expression is, if it is exactly one variable.
    pub fn as_var(&self) -> Option<Var> {
        match self.0.as_slice() {
            [(m, c)] if c.is_one() && m.0.len() == 1 && m.0[0] & 0xff == 1 => Some(Var(m.0[0] >> 8)),
            _ => None,
        }
    }
    /// This expression times an exact rational.
    pub fn scale(&self, k: &Q) -> Expr {
        if k.is_zero() {
            return Expr::zero();
        }
        Expr(Arc::new(self.0.iter().map(|(m, c)| (m.clone(), c * k)).collect()))
    }
    /// Does any monomial contain `v`?
    pub fn contains(&self, v: Var) -> bool {
        self.0.iter().any(|(m, _)| m.exponent(v) > 0)
    }
    /// Evaluates with `value(v)` for each variable (a numeric check against another engine).
    pub fn eval(&self, value: &impl Fn(Var) -> f64) -> f64 {
        self.0
            .iter()
            .map(|(m, c)| {
                m.factors()
                    .fold(c.to_f64().unwrap_or(f64::NAN), |p, (v, e)| p * value(v).powi(e as i32))
            })
            .sum()
    }
    /// Rebuilds the expression with each variable replaced by `value(v)` (substitution).
    pub fn substitute(&self, value: &impl Fn(Var) -> Expr) -> Expr {
        let mut acc = Expr::zero();
        for (m, c) in self.0.iter() {
            let mut t = Expr::constant(c.clone());
            for (v, e) in m.factors() {
                let x = value(v);
                for _ in 0..e {
                    t = &t * &x;
                }
            }
            acc += t;
        }
        acc
    }
    /// ∂/∂x of the expression, x the symbol `sym` (d sin x = cos x dx, d cos x = −sin x dx).
    pub fn diff(&self, sym: usize) -> Expr {
        let (t, f, w) = self.size();
        if !spend(t + f + w) {
            return Expr::zero();
        }
        let (p, sv, cv) = (Var::plain(sym), Var::sin(sym), Var::cos(sym));
        let mut acc: HashMap<Mono, Q> = HashMap::new();
        for (m, c) in self.0.iter() {
            let f: Vec<(Var, u32)> = m.factors().collect();
            for (k, &(v, e)) in f.iter().enumerate() {
                if v != p && v != sv && v != cv {
                    continue;
                }
                let mut raw = f.clone();
                raw[k].1 -= 1;
                let mut coef = c * Q::from_integer(BigInt::from(e));
                let other = if v == sv {
                    Some(cv)
                } else if v == cv {
                    Some(sv)
                } else {
                    None
                };
                if v == cv {
                    coef = -coef;
                }
                if let Some(o) = other {
                    match raw.iter_mut().find(|(x, _)| *x == o) {
                        Some(slot) => slot.1 += 1,
                        None => raw.push((o, 1)),
                    }
                    raw.sort_unstable();
                }
                reduce(raw, &mut |mono, k| {
                    *acc.entry(mono).or_insert_with(Q::zero) += &coef * Q::from_integer(BigInt::from(k));
                });
            }
        }
        let mut v: Vec<(Mono, Q)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        v.sort_unstable_by(|x, y| x.0.cmp(&y.0));
        Expr(Arc::new(v))
    }
    /// The coefficient expression of each distinct power product of the variables `select`
    /// picks: self = Σ_k key_k · coefficient_k, keys sorted.
    pub fn collect_by(&self, select: impl Fn(Var) -> bool) -> Vec<(Mono, Expr)> {
        let mut groups: HashMap<Mono, Vec<(Mono, Q)>> = HashMap::new();
        for (m, c) in self.0.iter() {
            let key = Mono::from_factors(m.factors().filter(|&(v, _)| select(v)));
            let rest = Mono::from_factors(m.factors().filter(|&(v, _)| !select(v)));
            groups.entry(key).or_default().push((rest, c.clone()));
        }
        let mut out: Vec<(Mono, Expr)> = groups.into_iter().map(|(k, t)| (k, Expr::from_terms(t))).collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }
}

/// Merges two sorted term lists, adding coefficients (`negate_b`: subtract instead).
fn merge(a: &[(Mono, Q)], b: &[(Mono, Q)], negate_b: bool) -> Vec<(Mono, Q)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    let nb = |c: &Q| if negate_b { -c } else { c.clone() };
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i].clone());
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push((b[j].0.clone(), nb(&b[j].1)));
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                let (x, y) = (&a[i].1, &b[j].1);
                // Equal denominators (the common case: the model's decimals) need one gcd, not two.
                let c = if x.denom() == y.denom() {
                    let n = if negate_b {
                        x.numer() - y.numer()
                    } else {
                        x.numer() + y.numer()
                    };
                    Q::new(n, x.denom().clone())
                } else if negate_b {
                    x - y
                } else {
                    x + y
                };
                if !c.is_zero() {
                    out.push((a[i].0.clone(), c));
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend(a[i..].iter().cloned());
    out.extend(b[j..].iter().map(|(m, c)| (m.clone(), nb(c))));
    out
}

thread_local! {
    /// The work this thread may still do in [`within_budget`] (`None`: no budget), and whether
    /// some was refused.
    static BUDGET: Cell<(Option<u64>, bool)> = const { Cell::new((None, false)) };
}

/// Runs `f` with at most `work` units of work on expressions: `Some` of its result if they
/// sufficed, `None` if not. In every product of expressions this thread forms, one term of a
/// factor times one term of the other counts 1, plus the factors of both monomials, plus the
/// product of their coefficients' sizes in 64-bit words (numerator and denominator, at least 1
/// each): what the product costs (allocating and hashing the monomial, multiplying big
/// integers). A derivative counts as much per term of the expression. Past the budget every product is 0 at
/// once, so `f` runs to its end quickly and its result, meaningless, is dropped. This is what
/// keeps the closed form from running unbounded: on a model whose joint rotations are general
/// (a URDF's rounded π/2, arbitrary axes) the expanded expressions grow exponentially with the
/// number of joints. The count is of work, not time: the same model gives the same answer on
/// every machine. Nested budgets: the inner one is the one counted, the outer one is restored.
pub fn within_budget<T>(work: u64, f: impl FnOnce() -> T) -> Option<T> {
    struct Restore((Option<u64>, bool));
    impl Drop for Restore {
        fn drop(&mut self) {
            BUDGET.with(|b| b.set(self.0));
        }
    }
    let _restore = Restore(BUDGET.with(|b| b.replace((Some(work), false))));
    let out = f();
    let (_, over) = BUDGET.with(|b| b.get());
    (!over).then_some(out)
}

/// Takes `work` from the budget, if there is one: false (and every later call false) when it
/// does not hold it.
fn spend(work: u64) -> bool {
    BUDGET.with(|b| match b.get() {
        (None, _) => true,
        (Some(_), true) => false,
        (Some(left), false) => match left.checked_sub(work) {
            Some(rest) => {
                b.set((Some(rest), false));
                true
            }
            None => {
                b.set((Some(0), true));
                false
            }
        },
    })
}

fn mul(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero() || b.is_zero() {
        return Expr::zero();
    }
    // Σ over term pairs of (1 + factors of both + coefficient words multiplied).
    let ((ta, fa, wa), (tb, fb, wb)) = (a.size(), b.size());
    if !spend(ta * tb + fa * tb + fb * ta + wa * wb) {
        return Expr::zero();
    }
    if let Some(k) = a.as_constant() {
        return b.scale(&k);
    }
    if let Some(k) = b.as_constant() {
        return a.scale(&k);
    }
    // The products are summed as unreduced fractions (numerator, denominator), reduced once per
    // resulting term: a reduction costs a big-integer gcd, and there are far more products than
    // terms (the gcds were 70 % of the Panda's derivation time).
    let mut acc: HashMap<Mono, (BigInt, BigInt)> = HashMap::with_capacity(a.len() * b.len());
    for (ma, ca) in a.0.iter() {
        for (mb, cb) in b.0.iter() {
            let num = ca.numer() * cb.numer();
            let den = ca.denom() * cb.denom();
            reduce(ma.times(mb), &mut |m, k| {
                let n = if k == 1 { num.clone() } else { &num * BigInt::from(k) };
                match acc.entry(m) {
                    Entry::Vacant(v) => {
                        v.insert((n, den.clone()));
                    }
                    Entry::Occupied(mut o) => {
                        let (an, ad) = o.get_mut();
                        if *ad == den {
                            *an += n;
                        } else {
                            *an = &*an * &den + n * &*ad;
                            *ad = &*ad * &den;
                        }
                    }
                }
            });
        }
    }
    let mut v: Vec<(Mono, Q)> = acc
        .into_iter()
        .filter(|(_, (n, _))| !n.is_zero())
        .map(|(m, (n, d))| (m, Q::new(n, d)))
        .collect();
    v.sort_unstable_by(|x, y| x.0.cmp(&y.0));
    Expr(Arc::new(v))
}

impl<'a> Add<&'a Expr> for &'a Expr {
    type Output = Expr;
    fn add(self, rhs: &Expr) -> Expr {
        if self.is_zero() {
            return rhs.clone();
        }
        if rhs.is_zero() {
            return self.clone();
        }
        Expr(Arc::new(merge(&self.0, &rhs.0, false)))
    }
}
impl<'a> Sub<&'a Expr> for &'a Expr {
    type Output = Expr;
    fn sub(self, rhs: &Expr) -> Expr {
        if rhs.is_zero() {
            return self.clone();
        }
        Expr(Arc::new(merge(&self.0, &rhs.0, true)))
    }
}
impl<'a> Mul<&'a Expr> for &'a Expr {
    type Output = Expr;
    fn mul(self, rhs: &Expr) -> Expr {
        mul(self, rhs)
    }
}
impl Add for Expr {
    type Output = Expr;
    fn add(self, rhs: Expr) -> Expr {
        &self + &rhs
    }
}
impl Sub for Expr {
    type Output = Expr;
    fn sub(self, rhs: Expr) -> Expr {
        &self - &rhs
    }
}
impl Mul for Expr {
    type Output = Expr;
    fn mul(self, rhs: Expr) -> Expr {
        mul(&self, &rhs)
    }
}
impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr(Arc::new(self.0.iter().map(|(m, c)| (m.clone(), -c)).collect()))
    }
}
impl AddAssign for Expr {
    fn add_assign(&mut self, rhs: Expr) {
        *self = &*self + &rhs;
    }
}
impl SubAssign for Expr {
    fn sub_assign(&mut self, rhs: Expr) {
        *self = &*self - &rhs;
    }
}
impl MulAssign for Expr {
    fn mul_assign(&mut self, rhs: Expr) {
        *self = mul(self, &rhs);
    }
}
impl Zero for Expr {
    fn zero() -> Expr {
        Expr::zero()
    }
    fn is_zero(&self) -> bool {
        self.0.is_empty()
    }
}
impl One for Expr {
    fn one() -> Expr {
        Expr::int(1)
    }
}

impl fmt::Debug for Expr {
    /// A raw form with variable ids (`x3`, `sin x3`, `cos x3`); the printers in
    /// [`crate::symbolic::print`] give the readable one.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        for (k, (m, c)) in self.0.iter().enumerate() {
            if k > 0 {
                write!(f, " + ")?;
            }
            write!(f, "{c}")?;
            for (v, e) in m.factors() {
                let x = v.symbol();
                match v.kind() {
                    VarKind::Plain => write!(f, "·x{x}")?,
                    VarKind::Sin => write!(f, "·sin(x{x})")?,
                    VarKind::Cos => write!(f, "·cos(x{x})")?,
                }
                if e > 1 {
                    write!(f, "^{e}")?;
                }
            }
        }
        Ok(())
    }
}

/// sin and cos of a sum of angle symbols with coefficients ±1, by the addition formulas.
fn sin_cos(x: &Expr) -> (Expr, Expr) {
    if let Some(k) = x.as_constant() {
        assert!(
            k.is_zero(),
            "sin/cos of a non-zero constant has no exact rational value"
        );
        return (Expr::zero(), Expr::int(1));
    }
    let (first, rest) = x.0.split_first().expect("non-constant");
    let single = Expr(Arc::new(vec![(first.0.clone(), Q::one())]));
    let v = single
        .as_var()
        .filter(|v| v.kind() == VarKind::Plain && (first.1.is_one() || (-&first.1).is_one()))
        .unwrap_or_else(|| panic!("sin/cos only of sums of angle symbols with coefficients ±1, got {x:?}"));
    let sign = if first.1.is_negative() { -1 } else { 1 };
    let (s1, c1) = (
        Expr::var(Var::sin(v.symbol())).scale(&Q::from_integer(sign.into())),
        Expr::var(Var::cos(v.symbol())),
    );
    if rest.is_empty() {
        return (s1, c1);
    }
    let (s2, c2) = sin_cos(&Expr(Arc::new(rest.to_vec())));
    (&(&s1 * &c2) + &(&c1 * &s2), &(&c1 * &c2) - &(&s1 * &s2))
}

/// The exact rational a model's `f64` number stands for: a simple fraction close enough (see the
/// body), else the shortest decimal that round-trips.
/// Magnitudes below 1e-15 are rounding residue (cos(π/2) = 6.1e-17) and read as 0.
pub fn rational_from_f64(x: f64) -> Q {
    assert!(x.is_finite(), "a symbolic constant must be finite, got {x}");
    if x.abs() < 1e-15 {
        return Q::zero();
    }
    // Two readings: a fraction with denominator ≤ 10⁶ within 4 ulp (an exact input such as
    // 0.089159 or 1/3), then one with denominator ≤ 10⁴ within 1e-11 relative (a simple value
    // such as 1/800 reached through floating-point cancellation).
    for (max_den, rel) in [(1e6, 4.0 * f64::EPSILON), (1e4, 1e-11)] {
        if let Some(q) = simple_fraction(x, max_den, rel) {
            return q;
        }
    }
    // Shortest round-trip decimal, e.g. "8.9159e-2".
    let s = format!("{x:e}");
    let (mant, exp) = s.split_once('e').expect("exponent form");
    let exp: i32 = exp.parse().expect("exponent");
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let frac_digits = mant.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let num: BigInt = digits.parse().expect("digits");
    let num = if x < 0.0 { -num } else { num };
    let shift = exp - frac_digits;
    let ten = BigInt::from(10);
    if shift >= 0 {
        Q::from_integer(num * num_traits::pow(ten, shift as usize))
    } else {
        Q::new(num, num_traits::pow(ten, (-shift) as usize))
    }
}

/// The continued-fraction convergent p/q of x with q ≤ `max_den` within `rel` relative, if any.
fn simple_fraction(x: f64, max_den: f64, rel: f64) -> Option<Q> {
    let ax = x.abs();
    let tol = rel * ax;
    let (mut p0, mut q0, mut p1, mut q1) = (0.0f64, 1.0f64, 1.0f64, 0.0f64);
    let mut r = ax;
    for _ in 0..40 {
        let a = r.floor();
        let (p2, q2) = (a * p1 + p0, a * q1 + q0);
        if q2 > max_den || p2 > 1e15 {
            return None;
        }
        if (p2 / q2 - ax).abs() <= tol {
            let q = Q::new(BigInt::from(p2 as i64), BigInt::from(q2 as i64));
            return Some(if x < 0.0 { -q } else { q });
        }
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        let frac = r - a;
        if frac <= 0.0 {
            return None;
        }
        r = 1.0 / frac;
    }
    None
}

impl crate::scalar::Real for Expr {
    fn from_f64(x: f64) -> Self {
        Expr::constant(rational_from_f64(x))
    }
    /// sin of a sum of angle symbols (±1 coefficients); panics on anything else, which the
    /// Lagrange–Euler engine never asks for.
    fn sin(&self) -> Self {
        sin_cos(self).0
    }
    /// cos, as `sin` above.
    fn cos(&self) -> Self {
        sin_cos(self).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Real;

    #[test]
    fn trig_identity_is_canonical() {
        let q = Expr::symbol(0);
        let (s, c) = (q.sin(), q.cos());
        assert_eq!(&(&s * &s) + &(&c * &c), Expr::int(1));
        let q2 = Expr::symbol(1);
        let sum = &q + &q2;
        let c12 = sum.cos();
        let (s2, c2) = (q2.sin(), q2.cos());
        assert_eq!(c12, &(&c * &c2) - &(&s * &s2));
        // s^4 = (1 - c^2)^2
        let s4 = &(&s * &s) * &(&s * &s);
        let one_m_c2 = &Expr::int(1) - &(&c * &c);
        assert_eq!(s4, &one_m_c2 * &one_m_c2);
    }

    #[test]
    fn rationals_from_floats() {
        assert_eq!(rational_from_f64(1.0 / 3.0), Q::new(1.into(), 3.into()));
        assert_eq!(rational_from_f64(0.1 + 0.2), Q::new(3.into(), 10.into()));
        assert_eq!(rational_from_f64(9.81), Q::new(981.into(), 100.into()));
        assert_eq!(rational_from_f64(-0.089159), Q::new((-89159).into(), 1000000.into()));
        assert_eq!(rational_from_f64(std::f64::consts::FRAC_PI_2.cos()), Q::zero());
        let x = 0.010267495893;
        assert!((rational_from_f64(x).to_f64().unwrap() - x).abs() < 1e-18);
        let y = 1.2345678901234e-7;
        assert_eq!(rational_from_f64(y).to_f64().unwrap(), y);
    }
}
