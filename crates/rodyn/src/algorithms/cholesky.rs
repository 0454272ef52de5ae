//! Forward dynamics and M⁻¹ by Featherstone's tree-sparse LTDL factorization M = Lᵀ D L
//! (L unit lower-triangular with the sparsity of the tree: L_ij ≠ 0 only for j an ancestor of
//! i; no fill-in because parents come before children). RBDA §6.5:
//!
//! ```text
//! F = M
//! for k = n … 1:
//!     i = λ(k)
//!     while i ≠ 0:
//!         a = F_ki / F_kk
//!         j = i;  while j ≠ 0:  F_ij −= a F_kj;  j = λ(j)
//!         F_ki = a;  i = λ(i)
//! ```
//!
//! leaves D on the diagonal of F and L below it (Featherstone writes H for M). Solving M x = b is then Lᵀ y = b (from the
//! leaves in), z = D⁻¹ y, L x = z (from the base out), each O(Σ depth).

use super::crba::crba;
use super::nle::nonlinear_effects;
use crate::data::Data;
use crate::model::{CanonicalJoint, Model};
use nalgebra::{DMatrix, DVector};

/// Overwrites the lower triangle of `f` (a copy of M) with its LTDL factors.
fn ltdl(joints: &[CanonicalJoint], f: &mut DMatrix<f64>) {
    let n = f.nrows();
    for k in (1..=n).rev() {
        let fkk = f[(k - 1, k - 1)];
        let mut i = joints[k].parent;
        while i != 0 {
            let a = f[(k - 1, i - 1)] / fkk;
            let mut j = i;
            while j != 0 {
                f[(i - 1, j - 1)] -= a * f[(k - 1, j - 1)];
                j = joints[j].parent;
            }
            f[(k - 1, i - 1)] = a;
            i = joints[i].parent;
        }
    }
}

/// Solves M x = b in place (`x` holds b on entry) given the LTDL factors in `f`.
fn ltdl_solve(joints: &[CanonicalJoint], f: &DMatrix<f64>, x: &mut [f64]) {
    let n = f.nrows();
    // Lᵀ y = b.
    for i in (1..=n).rev() {
        let xi = x[i - 1];
        let mut j = joints[i].parent;
        while j != 0 {
            x[j - 1] -= f[(i - 1, j - 1)] * xi;
            j = joints[j].parent;
        }
    }
    // D z = y.
    for i in 0..n {
        x[i] /= f[(i, i)];
    }
    // L x = z.
    for i in 1..=n {
        let mut j = joints[i].parent;
        let mut s = x[i - 1];
        while j != 0 {
            s -= f[(i - 1, j - 1)] * x[j - 1];
            j = joints[j].parent;
        }
        x[i - 1] = s;
    }
}

/// Forward dynamics q̈ = M⁻¹ (τ − nle) from [`crba`], [`nonlinear_effects`] and the LTDL
/// factorization, into `data.qdd` (also leaves M in `data.m` and nle in `data.nle`).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn forward_dynamics_cholesky<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> &'a DVector<f64> {
    debug_assert_eq!(tau.len(), model.nv());
    crba(model, data, q);
    nonlinear_effects(model, data, q, qd);
    let joints = &model.tree().joints;
    let Data { m, nle, ldl, qdd, .. } = data;
    ldl.copy_from(m);
    ltdl(joints, ldl);
    for (k, x) in qdd.iter_mut().enumerate() {
        *x = tau[k] - nle[k];
    }
    ltdl_solve(joints, ldl, qdd.as_mut_slice());
    qdd
}

/// The inverse mass matrix M(q)⁻¹ (symmetric), into `data.minv` (also leaves M in `data.m`).
///
/// From the LTDL factors, column by column (c = 1 … n) with x = M⁻¹ e_c: Lᵀ y = e_c gives
/// y_c = 1 and y_i = 0 for i > c, so with z = D⁻¹ y the forward substitution L x = z reads
/// x_c = 1/D_c − Σ_{l ancestor of c} L_cl x_l and x_i = −Σ_{l ancestor of i} L_il x_l (i > c),
/// where the x_l with l < c are entries M⁻¹_cl of the columns already done (symmetry). O(n·depth)
/// per column, one division per joint.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn mass_matrix_inverse<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    crba(model, data, q);
    let Data {
        m, ldl, minv, deriv, ..
    } = data;
    inverse_from_mass_matrix(&model.tree().joints, &mut deriv.anc, m, ldl, minv);
    minv
}

/// The ancestors of every slot, nearest first, in one buffer: built per call in O(Σ depth)
/// copies (each list is the parent followed by the parent's list), so that the loops over
/// ancestors read independent indices instead of chasing parents.
#[derive(Clone, Debug)]
pub(crate) struct Ancestors {
    list: Vec<usize>,
    /// The ancestors of slot i are `list[start[i]..start[i + 1]]`.
    start: Vec<usize>,
}

impl Ancestors {
    /// Room for a tree of `n` joints (at most n (n − 1) / 2 entries).
    pub(crate) fn new(n: usize) -> Ancestors {
        Ancestors {
            list: Vec::with_capacity(n * n.saturating_sub(1) / 2),
            start: vec![0; n + 2],
        }
    }

    /// Fills the lists of `joints` (slot 0: the base; no allocation).
    pub(crate) fn build(&mut self, joints: &[CanonicalJoint]) {
        let n = joints.len() - 1;
        self.list.clear();
        self.start[0] = 0;
        self.start[1] = 0;
        for (i, j) in joints.iter().enumerate().take(n + 1).skip(1) {
            let p = j.parent;
            if p != 0 {
                self.list.push(p);
                self.list.extend_from_within(self.start[p]..self.start[p + 1]);
            }
            self.start[i + 1] = self.list.len();
        }
    }

    /// The ancestors of slot i (joints, not the base), nearest first.
    #[inline(always)]
    pub(crate) fn of(&self, i: usize) -> &[usize] {
        &self.list[self.start[i]..self.start[i + 1]]
    }
}

/// M⁻¹ into `minv` from M (`m`, both triangles), by the column recursion of
/// [`mass_matrix_inverse`]; `ldl` is scratch (left holding L and D⁻¹).
pub(crate) fn inverse_from_mass_matrix(
    joints: &[CanonicalJoint],
    anc: &mut Ancestors,
    m: &DMatrix<f64>,
    ldl: &mut DMatrix<f64>,
    minv: &mut DMatrix<f64>,
) {
    let n = m.nrows();
    anc.build(&joints[..=n]);
    ldl.copy_from(m);
    ltdl(joints, ldl);
    // Column-major slices: entry (r, c) at [c n + r]; L_il (l < i) at [l n + i].
    let f = ldl.as_mut_slice();
    for i in 0..n {
        f[i * n + i] = 1.0 / f[i * n + i]; // D⁻¹ on the diagonal (L's is 1)
    }
    let x = minv.as_mut_slice();
    for c in 0..n {
        for i in c..n {
            let mut s = if i == c { f[c * n + c] } else { 0.0 };
            // Farthest ancestor first: the x_l computed last (the nearest) enters last.
            for &l in anc.of(i + 1).iter().rev() {
                s -= f[(l - 1) * n + i] * x[c * n + l - 1];
            }
            x[c * n + i] = s;
            x[i * n + c] = s;
        }
    }
}
