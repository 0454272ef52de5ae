//! The symbols of a derivation and the model's constants as expressions.
//!
//! Joint j (0-based) has the symbols `q{j+1}`, `qd{j+1}`, `qdd{j+1}` at indices j, n + j, 2n + j.
//! With [`ParamMode::Numeric`] the model's numbers are exact rationals ([`super::expr::rational_from_f64`]).
//! With [`ParamMode::Symbolic`] on a DH table, every non-zero parameter is named, per link i:
//! `m{i}`, `a{i}`, `d{i}`, `alpha{i}` and `theta{i}` (offsets that are not multiples of π/2, which
//! stay exact), the centre of mass `cx{i}`, `cy{i}`, `cz{i}` and inertia about it `Ixx{i}` ..
//! `Ixz{i}` (classical tensor, as the TOML gives them), or the shape's dimensions `r{i}` (radius),
//! `w{i}`, `ht{i}` (box width and height) and `l{i}` (length; the link's `a{i}` or `d{i}` when it has
//! that value, as in the lecture's arm, where the link length is both), and `g` (or `gx`, `gy`,
//! `gz` when gravity is not along one axis). A parameter that is 0 in the model is taken as 0: it
//! is structure, not a value to vary (as SYMORO exploits the zeros of a model).

use super::expr::{Expr, Var, Q};
use crate::dh::{written_table, WrittenLink};
use crate::error::{Error, Result};
use crate::inertia::Shape;
use crate::lagrange_euler::LeParameters;
use crate::model::{JointType, Model};
use crate::scalar::Real;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use std::f64::consts::FRAC_PI_2;

/// How the model's constants enter the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamMode {
    /// The model's numbers, as exact rationals.
    Numeric,
    /// Named parameters (DH models; a URDF keeps its numbers).
    Symbolic,
}

/// What a symbol stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// q_j of a revolute joint (rad): it appears through sin and cos.
    Angle(usize),
    /// q_j of a prismatic joint (m).
    Displacement(usize),
    /// q̇_j.
    Rate(usize),
    /// q̈_j.
    Accel(usize),
    /// A model parameter; `angle`: it appears through sin and cos (α_i, θ_i offsets).
    Param {
        /// Is the parameter an angle (used through sin and cos)?
        angle: bool,
    },
}

/// One symbol of a derivation.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    /// Name as printed (`q1`, `m2`, `alpha3`, `g`).
    pub name: String,
    /// What it stands for.
    pub role: Role,
    /// A parameter's value in the model (SI), 0 for joint variables.
    pub value: f64,
    /// SI unit of a parameter ("kg", "m", "rad", "kg m^2", "m/s^2"), "" for joint variables.
    pub unit: &'static str,
    /// What the parameter is ("mass of link 1").
    pub description: String,
}

/// The symbol table of a derivation: the joint variables first, then the parameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Symbols {
    /// Every symbol, indexed by [`Var::symbol`].
    pub list: Vec<Symbol>,
    /// Number of joints.
    pub n: usize,
}

impl Symbols {
    fn for_joints(kinds: &[JointType]) -> Symbols {
        let n = kinds.len();
        let mut list = Vec::with_capacity(3 * n);
        for (j, k) in kinds.iter().enumerate() {
            let role = match k {
                JointType::Revolute => Role::Angle(j),
                JointType::Prismatic => Role::Displacement(j),
            };
            list.push(Symbol::joint(format!("q{}", j + 1), role));
        }
        for j in 0..n {
            list.push(Symbol::joint(format!("qd{}", j + 1), Role::Rate(j)));
        }
        for j in 0..n {
            list.push(Symbol::joint(format!("qdd{}", j + 1), Role::Accel(j)));
        }
        Symbols { list, n }
    }
    fn param(&mut self, name: String, value: f64, unit: &'static str, description: String, angle: bool) -> Expr {
        self.list.push(Symbol {
            name,
            role: Role::Param { angle },
            value,
            unit,
            description,
        });
        Expr::symbol(self.list.len() - 1)
    }
    /// q_j (0-based j).
    pub fn q(&self, j: usize) -> Expr {
        Expr::symbol(j)
    }
    /// q̇_j.
    pub fn qd(&self, j: usize) -> Expr {
        Expr::symbol(self.n + j)
    }
    /// q̈_j.
    pub fn qdd(&self, j: usize) -> Expr {
        Expr::symbol(2 * self.n + j)
    }
    /// The symbol of a variable.
    pub fn of(&self, v: Var) -> &Symbol {
        &self.list[v.symbol()]
    }
    /// The model parameters (symbols after the joint variables).
    pub fn params(&self) -> &[Symbol] {
        &self.list[3 * self.n..]
    }
    /// Index of the symbol called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|s| s.name == name)
    }
    /// Is `v` a rate variable (q̇ or q̈)?
    pub fn is_rate(&self, v: Var) -> bool {
        matches!(self.of(v).role, Role::Rate(_) | Role::Accel(_))
    }
    /// The value of `v` for numeric evaluation: parameters take their model value, joint
    /// variables `q`, `qd`, `qdd`.
    pub fn value(&self, v: Var, q: &[f64], qd: &[f64], qdd: &[f64]) -> f64 {
        let s = self.of(v);
        let x = match s.role {
            Role::Angle(j) | Role::Displacement(j) => q[j],
            Role::Rate(j) => qd[j],
            Role::Accel(j) => qdd[j],
            Role::Param { .. } => s.value,
        };
        match v.kind() {
            super::expr::VarKind::Plain => x,
            super::expr::VarKind::Sin => x.sin(),
            super::expr::VarKind::Cos => x.cos(),
        }
    }
}

impl Symbol {
    fn joint(name: String, role: Role) -> Symbol {
        Symbol {
            name,
            role,
            value: 0.0,
            unit: "",
            description: String::new(),
        }
    }
}

/// The model's constants as expressions and the symbols they use.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The symbol table.
    pub symbols: Symbols,
    /// The constants for [`crate::lagrange_euler::LeData::with_parameters`].
    pub params: LeParameters<Expr>,
    /// For a standard-DH table: Tx(a_i) Rx(α_i), from body i's frame to DH frame i, so that
    /// ⁰T_i (DH) = ⁰T_i (body) · tail_i. Identity otherwise.
    pub tail: Vec<Matrix4<Expr>>,
    /// Notes for the reader (e.g. "a URDF keeps its numbers").
    pub notes: Vec<String>,
}

/// The constants of `model` in mode `mode`. `dh_toml` is the model's DH table (TOML text), if it
/// has one; symbolic parameters need it.
pub fn setup(model: &Model, mode: ParamMode, dh_toml: Option<&str>) -> Result<Setup> {
    let kinds: Vec<JointType> = model.joints().iter().map(|j| j.kind).collect();
    let n = kinds.len();
    let mut symbols = Symbols::for_joints(&kinds);
    let identity = vec![Matrix4::<Expr>::identity(); n];
    match (mode, dh_toml) {
        (ParamMode::Numeric, _) | (ParamMode::Symbolic, None) => {
            let (params, snapped) = numeric_params(model);
            let mut notes: Vec<String> = snapped.into_iter().collect();
            if mode == ParamMode::Symbolic {
                notes.push("symbolic parameters need a DH table: this model's numbers are used".to_string());
            }
            Ok(Setup {
                symbols,
                params,
                tail: identity,
                notes,
            })
        }
        (ParamMode::Symbolic, Some(text)) => {
            let file = written_table(text, model.name())?;
            if file.links.len() != n {
                return Err(Error::invalid(
                    model.name(),
                    "links",
                    format!("the DH table has {} links but the model {} joints", file.links.len(), n),
                ));
            }
            let standard = file.standard;
            let mut placement = Vec::with_capacity(n);
            let mut tails: Vec<Matrix4<Expr>> = Vec::with_capacity(n);
            let mut pseudo_inertia = Vec::with_capacity(n);
            let mut mass = Vec::with_capacity(n);
            let mut rbar = Vec::with_capacity(n);
            for (i, l) in file.links.iter().enumerate() {
                let k = i + 1;
                let a = length(&mut symbols, format!("a{k}"), l.a, format!("DH a of link {k}"));
                let d = length(&mut symbols, format!("d{k}"), l.d, format!("DH d of link {k}"));
                let (sa, ca) = angle(&mut symbols, format!("alpha{k}"), l.alpha, format!("DH α of link {k}"));
                let (st, ct) = angle(
                    &mut symbols,
                    format!("theta{k}"),
                    l.theta,
                    format!("DH θ offset of joint {k}"),
                );
                let offset = &rot_z(&st, &ct) * &trans(2, &d);
                let tail = &trans(0, &a) * &rot_x(&sa, &ca);
                let m = if l.mass == 0.0 {
                    Expr::zero()
                } else {
                    symbols.param(format!("m{k}"), l.mass, "kg", format!("mass of link {k}"), false)
                };
                let lengths = [(l.a, a.clone()), (l.d, d.clone())];
                let (com, ic) = link_inertia(&mut symbols, l, k, &m, &lengths);
                let j_dh = pseudo(&m, &com, &ic);
                let rbar_dh = Vector4::new(com[0].clone(), com[1].clone(), com[2].clone(), Expr::int(1));
                if standard {
                    let lead = if i == 0 {
                        Matrix4::identity()
                    } else {
                        tails[i - 1].clone()
                    };
                    placement.push(&lead * &offset);
                    pseudo_inertia.push(&tail * &j_dh * tail.transpose());
                    rbar.push(&tail * &rbar_dh);
                    tails.push(tail);
                } else {
                    placement.push(&tail * &offset);
                    pseudo_inertia.push(j_dh);
                    rbar.push(rbar_dh);
                    tails.push(Matrix4::identity());
                }
                mass.push(m);
            }
            let g = gravity(&mut symbols, file.gravity.unwrap_or([0.0, 0.0, -9.81]));
            Ok(Setup {
                symbols,
                params: LeParameters {
                    placement,
                    pseudo_inertia,
                    mass,
                    rbar,
                    g,
                },
                tail: if standard { tails } else { identity },
                notes: vec![],
            })
        }
    }
}

/// Rotation entries this close to 0 or ±1 are taken as exactly that (see `numeric_params`).
pub const SNAP: f64 = 1e-9;

/// `r` with every entry made exactly 0 or ±1, if every entry is within [`SNAP`] of one of
/// them (a rotation by a multiple of π/2 about the axes, written with rounded angles): `None`
/// otherwise, the rotation then being kept as it is. The whole matrix or nothing: a general
/// rotation with one entry close to ±1 (the xArm7's rpy = −1.5708, whose cosine −3.7e-6 is not
/// rounding residue and whose sine is 1 − 6.7e-12) keeps its entries, so it stays a rotation.
pub fn snapped_rotation(r: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let mut out = *r;
    for x in out.iter_mut() {
        *x = [0.0, 1.0, -1.0].into_iter().find(|t| (*x - t).abs() < SNAP)?;
    }
    Some(out)
}

/// The model's numbers as exact rationals, and a note if rotations were snapped.
///
/// The pseudo-inertia is formed exactly from the body's mass, centre of mass and inertia (each
/// read by [`super::expr::rational_from_f64`]) rather than read from [`crate::Inertia::pseudo_inertia`],
/// whose ½ tr(I) − I cancels digits in floating point. Joint-placement rotations whose entries
/// are all within [`SNAP`] of 0 or ±1 are taken as exactly that ([`snapped_rotation`]): URDFs write π/2 as 1.570796325, whose
/// cos = 4.5e-10 would otherwise survive as a spurious term in every product (and make the
/// exact coefficients hundreds of digits long).
fn numeric_params(model: &Model) -> (LeParameters<Expr>, Option<String>) {
    let mut p = LeParameters::<Expr>::from_model(model);
    let mut worst: f64 = 0.0;
    for (k, jt) in model.joints().iter().enumerate() {
        if let Some(exact) = snapped_rotation(&jt.placement.rot) {
            for r in 0..3 {
                for c in 0..3 {
                    let x = jt.placement.rot[(r, c)];
                    if x != exact[(r, c)] {
                        worst = worst.max((x - exact[(r, c)]).abs());
                        p.placement[k][(r, c)] = Expr::from_f64(exact[(r, c)]);
                    }
                }
            }
        }
    }
    for (j, b) in p.pseudo_inertia.iter_mut().zip(model.bodies()) {
        let m = Expr::from_f64(b.mass);
        let com = Vector3::from_fn(|r, _| Expr::from_f64(b.com[r]));
        let ic = Matrix3::from_fn(|r, c| Expr::from_f64(b.inertia[(r, c)]));
        *j = pseudo(&m, &com, &ic);
    }
    let note = (worst > 1e-15).then(|| {
        format!("joint-placement rotation entries within {SNAP:e} of 0 or ±1 were taken as exact (largest change {worst:.1e})")
    });
    (p, note)
}

fn length(symbols: &mut Symbols, name: String, value: f64, description: String) -> Expr {
    if value == 0.0 {
        Expr::zero()
    } else {
        symbols.param(name, value, "m", description, false)
    }
}

/// (sin, cos) of a constant angle: exact for multiples of π/2, else a named angle.
fn angle(symbols: &mut Symbols, name: String, value: f64, description: String) -> (Expr, Expr) {
    let k = (value / FRAC_PI_2).round();
    if (value - k * FRAC_PI_2).abs() < 1e-12 {
        let (s, c) = match (k as i64).rem_euclid(4) {
            0 => (0, 1),
            1 => (1, 0),
            2 => (0, -1),
            _ => (-1, 0),
        };
        (Expr::int(s), Expr::int(c))
    } else {
        let x = symbols.param(name, value, "rad", description, true);
        (x.sin(), x.cos())
    }
}

fn rot_z(s: &Expr, c: &Expr) -> Matrix4<Expr> {
    let mut m = Matrix4::identity();
    m[(0, 0)] = c.clone();
    m[(0, 1)] = -s.clone();
    m[(1, 0)] = s.clone();
    m[(1, 1)] = c.clone();
    m
}

fn rot_x(s: &Expr, c: &Expr) -> Matrix4<Expr> {
    let mut m = Matrix4::identity();
    m[(1, 1)] = c.clone();
    m[(1, 2)] = -s.clone();
    m[(2, 1)] = s.clone();
    m[(2, 2)] = c.clone();
    m
}

fn trans(axis: usize, x: &Expr) -> Matrix4<Expr> {
    let mut m = Matrix4::identity();
    m[(axis, 3)] = x.clone();
    m
}

/// J = [[Σ, m c], [m cᵀ, m]], Σ = ½ tr(I_o) 1 − I_o, I_o = I_c + m (|c|² 1 − c cᵀ).
fn pseudo(m: &Expr, com: &Vector3<Expr>, ic: &Matrix3<Expr>) -> Matrix4<Expr> {
    let c2 = com.dot(com);
    let io = Matrix3::from_fn(|r, k| {
        let delta = if r == k { c2.clone() } else { Expr::zero() };
        &ic[(r, k)] + &(m * &(&delta - &(&com[r] * &com[k])))
    });
    let half_tr = (&(&io[(0, 0)] + &io[(1, 1)]) + &io[(2, 2)]).scale(&Q::new(1.into(), 2.into()));
    let mut j = Matrix4::zeros();
    for r in 0..3 {
        for k in 0..3 {
            j[(r, k)] = if r == k {
                &half_tr - &io[(r, k)]
            } else {
                -io[(r, k)].clone()
            };
        }
        j[(r, 3)] = m * &com[r];
        j[(3, r)] = m * &com[r];
    }
    j[(3, 3)] = m.clone();
    j
}

/// Centre of mass and inertia about it (classical tensor) of a link, as expressions.
fn link_inertia(
    symbols: &mut Symbols,
    l: &WrittenLink,
    k: usize,
    m: &Expr,
    lengths: &[(f64, Expr)],
) -> (Vector3<Expr>, Matrix3<Expr>) {
    if let Some(shape) = &l.shape {
        let (kind, len_value, axis) = match *shape {
            Shape::Cylinder { length, axis, .. } => ("cylinder", length, axis),
            Shape::Box { length, axis, .. } => ("box", length, axis),
            Shape::Rod { length, axis } => ("rod", length, axis),
        };
        let len = match lengths
            .iter()
            .find(|(v, _)| *v != 0.0 && (*v - len_value).abs() < 1e-12)
        {
            Some((_, e)) => e.clone(),
            None => symbols.param(
                format!("l{k}"),
                len_value,
                "m",
                format!("length of link {k}'s {kind}"),
                false,
            ),
        };
        let twelfth = Q::new(1.into(), 12.into());
        let quarter = Q::new(1.into(), 4.into());
        let (ax, sign) = axis.index_sign();
        let others: [usize; 2] = match ax {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        };
        // Second moments ∫ u² dm about the COM along each axis, as in `Shape::inertia`.
        let mut second: [Expr; 3] = Default::default();
        second[ax] = (m * &(&len * &len)).scale(&twelfth);
        match *shape {
            Shape::Cylinder { radius, .. } => {
                let r = symbols.param(
                    format!("r{k}"),
                    radius,
                    "m",
                    format!("radius of link {k}'s cylinder"),
                    false,
                );
                let mr2 = (m * &(&r * &r)).scale(&quarter);
                second[others[0]] = mr2.clone();
                second[others[1]] = mr2;
            }
            Shape::Box { width, height, .. } => {
                let w = symbols.param(format!("w{k}"), width, "m", format!("width of link {k}'s box"), false);
                let h = symbols.param(
                    format!("ht{k}"),
                    height,
                    "m",
                    format!("height of link {k}'s box"),
                    false,
                );
                second[others[0]] = (m * &(&w * &w)).scale(&twelfth);
                second[others[1]] = (m * &(&h * &h)).scale(&twelfth);
            }
            Shape::Rod { .. } => {}
        }
        let mut com = Vector3::<Expr>::zeros();
        com[ax] = len.scale(&Q::new((sign as i64).into(), 2.into()));
        let ic = Matrix3::from_fn(|r, c| {
            if r == c {
                let [o1, o2] = match r {
                    0 => [1, 2],
                    1 => [0, 2],
                    _ => [0, 1],
                };
                &second[o1] + &second[o2]
            } else {
                Expr::zero()
            }
        });
        return (com, ic);
    }
    let com_v = l.com.unwrap_or([0.0; 3]);
    let mut com = Vector3::<Expr>::zeros();
    for (c, axis) in ["x", "y", "z"].iter().enumerate() {
        if com_v[c] != 0.0 {
            com[c] = symbols.param(
                format!("c{axis}{k}"),
                com_v[c],
                "m",
                format!("centre of mass of link {k}, {axis}"),
                false,
            );
        }
    }
    let tensor = l.inertia.unwrap_or_else(Matrix3::zeros);
    let names = [["Ixx", "Ixy", "Ixz"], ["Ixy", "Iyy", "Iyz"], ["Ixz", "Iyz", "Izz"]];
    let mut ic = Matrix3::<Expr>::zeros();
    for r in 0..3 {
        for c in r..3 {
            if tensor[(r, c)] != 0.0 {
                let name = names[r][c];
                let e = symbols.param(
                    format!("{name}{k}"),
                    tensor[(r, c)],
                    "kg m^2",
                    format!("inertia tensor of link {k} about its centre of mass, {}", &name[1..]),
                    false,
                );
                ic[(r, c)] = e.clone();
                ic[(c, r)] = e;
            }
        }
    }
    (com, ic)
}

fn gravity(symbols: &mut Symbols, g: [f64; 3]) -> Vector4<Expr> {
    let nonzero: Vec<usize> = (0..3).filter(|&k| g[k] != 0.0).collect();
    let mut out = Vector4::<Expr>::zeros();
    if let [k] = nonzero[..] {
        let axis = ["x", "y", "z"][k];
        let sign = if g[k] < 0.0 { "−" } else { "+" };
        let e = symbols.param(
            "g".to_string(),
            g[k].abs(),
            "m/s^2",
            format!("gravitational acceleration, along {sign}{axis} of the base"),
            false,
        );
        out[k] = if g[k] < 0.0 { -e } else { e };
    } else {
        for k in nonzero {
            let axis = ["x", "y", "z"][k];
            out[k] = symbols.param(
                format!("g{axis}"),
                g[k],
                "m/s^2",
                format!("gravity, {axis} component"),
                false,
            );
        }
    }
    out
}
