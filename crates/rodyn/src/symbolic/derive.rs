//! The closed-form equations of motion: the generic Lagrange–Euler engine
//! ([`crate::lagrange_euler`]) run on [`Expr`].
//!
//! τ_i = Σ_c D_ic q̈_c + Σ_c Σ_d h_icd q̇_c q̇_d + C_i, with D_ic, h_icd and C_i (the lecture's
//! gravity term) functions of q and the parameters only; the Coriolis matrix is
//! C(q, q̇)_ic = Σ_d h_icd q̇_d (h_icd are the Christoffel symbols of D).

use super::expr::{within_budget, Expr, Q};
use super::params::{setup, ParamMode, Setup, Symbols};
use crate::error::Result;
use crate::lagrange_euler::{self as le, LeData};
use crate::model::{JointType, Model};

/// Which quantities to derive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Wanted {
    /// D_ic.
    pub d: bool,
    /// h_icd.
    pub h: bool,
    /// C_i (gravity).
    pub c: bool,
}

impl Wanted {
    /// Everything (needed for τ).
    pub const ALL: Wanted = Wanted {
        d: true,
        h: true,
        c: true,
    };
}

/// The derived equations of one model.
#[derive(Clone, Debug)]
pub struct Equations {
    /// The model's name.
    pub model: String,
    /// The symbols the expressions use.
    pub symbols: Symbols,
    /// Joint types, in order.
    pub kinds: Vec<JointType>,
    /// D_ic at `d[i][c]` (empty if not derived).
    pub d: Vec<Vec<Expr>>,
    /// h_icd at `h[i][c][d]`, symmetric in c, d (empty if not derived).
    pub h: Vec<Vec<Vec<Expr>>>,
    /// C_i, the lecture's gravity term (empty if not derived).
    pub c: Vec<Expr>,
    /// The engine after the derivation (⁰T_i, U_ij, J_i, ... as expressions), for "show your work".
    pub le: LeData<Expr>,
    /// The model's constants and symbols.
    pub setup: Setup,
    /// Was the closed form derived? `false` for [`Equations::none`] (generated code from the
    /// Newton–Euler form only): `d`, `h`, `c` are then empty and `le` holds no kinematics.
    pub closed_form: bool,
}

impl Equations {
    /// No closed form, only what generated code from the Newton–Euler form needs (the model's
    /// name, joints and symbols), with `notes` for the reader.
    pub fn none(model: &Model, notes: Vec<String>) -> Result<Equations> {
        let mut setup = setup(model, ParamMode::Numeric, None)?;
        setup.notes.extend(notes);
        Ok(Equations {
            model: model.name().to_string(),
            symbols: setup.symbols.clone(),
            kinds: model.joints().iter().map(|j| j.kind).collect(),
            d: vec![],
            h: vec![],
            c: vec![],
            le: LeData::with_parameters(model, setup.params.clone()),
            setup,
            closed_form: false,
        })
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.kinds.len()
    }

    /// τ_i = Σ_c D_ic q̈_c + Σ_cd h_icd q̇_c q̇_d + C_i, expanded (needs everything derived).
    pub fn tau(&self, i: usize) -> Expr {
        let n = self.n();
        let s = &self.symbols;
        let mut t = self.c[i].clone();
        for c in 0..n {
            t += &self.d[i][c] * &s.qdd(c);
            for d in 0..n {
                t += &(&self.h[i][c][d] * &s.qd(c)) * &s.qd(d);
            }
        }
        t
    }

    /// The Coriolis matrix entry C_ic = Σ_d h_icd q̇_d (needs h).
    pub fn coriolis(&self, i: usize, c: usize) -> Expr {
        let mut t = Expr::zero();
        for d in 0..self.n() {
            t += &self.h[i][c][d] * &self.symbols.qd(d);
        }
        t
    }
}

/// How h_icd is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HMethod {
    /// As the Christoffel symbols of D: h_icd = ½ (∂D_ic/∂q_d + ∂D_id/∂q_c − ∂D_cd/∂q_i), exact
    /// differentiation of the closed-form D (fast: no U_ijk products).
    Christoffel,
    /// As the lecture writes it, Σ_j Tr(U_jcd J_j U_jiᵀ) ([`LeData::h_icd`]); the same
    /// expressions (the canonical form makes that an exact test), at n⁴ matrix products.
    Traces,
}

/// Derives D, h and C of `model` (those `wanted`), h as Christoffel symbols of D. `dh_toml` is the
/// model's DH table, needed for [`ParamMode::Symbolic`] (else the model's numbers are used, with
/// a note).
pub fn derive(model: &Model, mode: ParamMode, dh_toml: Option<&str>, wanted: Wanted) -> Result<Equations> {
    derive_with(model, mode, dh_toml, wanted, HMethod::Christoffel)
}

/// [`derive`](fn@derive) with the choice of how h_icd is formed.
pub fn derive_with(
    model: &Model,
    mode: ParamMode,
    dh_toml: Option<&str>,
    wanted: Wanted,
    method: HMethod,
) -> Result<Equations> {
    let setup = setup(model, mode, dh_toml)?;
    let n = model.nv();
    let mut data = LeData::with_parameters(model, setup.params.clone());
    let q: Vec<Expr> = (0..n).map(|j| setup.symbols.q(j)).collect();
    le::kinematics(&mut data, &q);
    let need_d = wanted.d || (wanted.h && method == HMethod::Christoffel);
    let d: Vec<Vec<Expr>> = if need_d {
        let m = le::inertia_term(&mut data);
        (0..n).map(|i| (0..n).map(|c| m[(i, c)].clone()).collect()).collect()
    } else {
        vec![]
    };
    let h = if wanted.h {
        let mut h = vec![vec![vec![Expr::zero(); n]; n]; n];
        // ∂D_ab/∂q_k, computed once.
        let dd_dq: Vec<Vec<Vec<Expr>>> = if method == HMethod::Christoffel {
            (0..n)
                .map(|a| (0..n).map(|b| (0..n).map(|k| d[a][b].diff(k)).collect()).collect())
                .collect()
        } else {
            vec![]
        };
        let half = Q::new(1.into(), 2.into());
        for i in 0..n {
            for c in 0..n {
                for dd in c..n {
                    let x = match method {
                        HMethod::Traces => data.h_icd(i, c, dd),
                        HMethod::Christoffel => {
                            (&(&dd_dq[i][c][dd] + &dd_dq[i][dd][c]) - &dd_dq[c][dd][i]).scale(&half)
                        }
                    };
                    h[i][dd][c] = x.clone();
                    h[i][c][dd] = x;
                }
            }
        }
        h
    } else {
        vec![]
    };
    let c = if wanted.c {
        le::gravity_term(&mut data).iter().cloned().collect()
    } else {
        vec![]
    };
    Ok(Equations {
        model: model.name().to_string(),
        symbols: setup.symbols.clone(),
        kinds: model.joints().iter().map(|j| j.kind).collect(),
        d: if wanted.d { d } else { vec![] },
        h,
        c,
        le: data,
        setup,
        closed_form: true,
    })
}

/// [`derive_with`] within a budget of `work` units of work (see [`within_budget`]):
/// `Ok(None)` when the closed form needs more — it is then abandoned after about that much work
/// instead of running on for minutes or hours (a model with general joint rotations: a URDF's
/// rounded π/2, arbitrary axes).
pub fn derive_within(
    model: &Model,
    mode: ParamMode,
    dh_toml: Option<&str>,
    wanted: Wanted,
    method: HMethod,
    work: u64,
) -> Result<Option<Equations>> {
    within_budget(work, || derive_with(model, mode, dh_toml, wanted, method)).transpose()
}
