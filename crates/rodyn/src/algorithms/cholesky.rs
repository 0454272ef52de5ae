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
//! leaves D on the diagonal of F and L below it (Featherstone writes H for M); here F_ij is
//! stored at (j, i), in the upper triangle, so that row i of L is contiguous, and 1/D_k on the
//! diagonal (one division per joint: a = F_ki · (1/F_kk)). Solving M x = b is
//! then Lᵀ y = b (from the leaves in), z = D⁻¹ y, L x = z (from the base out), each O(Σ depth).
//!
//! M⁻¹ = L⁻¹ D⁻¹ L⁻ᵀ, row by row (i = 1 … n): L M⁻¹ = D⁻¹ L⁻ᵀ is upper triangular with diagonal
//! D⁻¹, so
//!
//! ```text
//! M⁻¹_ic = −Σ_{l ancestor of i} L_il M⁻¹_lc   (c < i),      M⁻¹_ii = 1/D_i − Σ_{l ancestor of i} L_il M⁻¹_li
//! ```
//!
//! where rows l < i are done: row i (for c < i) is a combination of the columns l of M⁻¹ (the
//! symmetric matrix is kept whole), contiguous in memory, O(i · depth) per row.

use super::crba::crba;
use super::nle::nonlinear_effects;
use crate::data::Data;
use crate::model::{Ancestors, CanonicalJoint, Model};
use nalgebra::{DMatrix, DVector};

/// Overwrites the upper triangle of `f` (a copy of M, both triangles, exactly zero between
/// branches as [`crba`] leaves it) with its LTDL factors:
/// 1/D_i at (i, i) and L_ij (j an ancestor of i) at (j, i), so that row i of L is column i of
/// `f` (contiguous). The lower triangle keeps M.
pub(crate) fn ltdl(joints: &[CanonicalJoint], f: &mut DMatrix<f64>) {
    let n = f.nrows();
    ltdl_by(f.as_mut_slice(), n, |i| ParentWalk {
        joints,
        next: joints[i].parent,
    });
}

/// The ancestors of a slot, nearest first, by walking the parents.
struct ParentWalk<'a> {
    joints: &'a [CanonicalJoint],
    next: usize,
}

impl Iterator for ParentWalk<'_> {
    type Item = usize;
    #[inline(always)]
    fn next(&mut self) -> Option<usize> {
        let i = self.next;
        (i != 0).then(|| {
            self.next = self.joints[i].parent;
            i
        })
    }
}

/// The factorization of [`ltdl`] on the column-major n × n slice `f`, with `ancestors(i)` the
/// slots of the ancestors of slot i, nearest first (F_ij of the module documentation at
/// `f[(i − 1) n + j − 1]`, j ⪯ i).
///
/// The update of row i by row k runs over all j ≤ i, a contiguous axpy, not only over j ⪯ i: the
/// other j < i are on other branches than i and k (the ancestors of k below i are those of i), so
/// F_ij = F_kj = 0 there (M is exactly zero between branches, and the factorization never writes
/// those entries).
#[inline(always)]
fn ltdl_by<I: Iterator<Item = usize>>(f: &mut [f64], n: usize, ancestors: impl Fn(usize) -> I) {
    for k in (1..=n).rev() {
        let (before, rest) = f.split_at_mut((k - 1) * n);
        let fk = &mut rest[..n]; // F_kj, j ⪯ k
        let d_inv = 1.0 / fk[k - 1]; // F_kk = D_k is final here
        fk[k - 1] = d_inv;
        for i in ancestors(k) {
            let a = fk[i - 1] * d_inv;
            let fi = &mut before[(i - 1) * n..i * n]; // F_ij, j ⪯ i
            for (x, &y) in fi[..i].iter_mut().zip(&fk[..i]) {
                *x -= a * y;
            }
            fk[i - 1] = a;
        }
    }
}

/// Solves M x = b in place (`x` holds b on entry) given the LTDL factors in `f` (see [`ltdl`]).
pub(crate) fn ltdl_solve(joints: &[CanonicalJoint], f: &DMatrix<f64>, x: &mut [f64]) {
    let n = f.nrows();
    let f = f.as_slice();
    // Lᵀ y = b.
    for i in (1..=n).rev() {
        let li = &f[(i - 1) * n..i * n];
        let xi = x[i - 1];
        for j in (ParentWalk {
            joints,
            next: joints[i].parent,
        }) {
            x[j - 1] -= li[j - 1] * xi;
        }
    }
    // z = D⁻¹ y.
    for (i, xi) in x.iter_mut().enumerate().take(n) {
        *xi *= f[i * n + i];
    }
    // L x = z.
    for i in 1..=n {
        let li = &f[(i - 1) * n..i * n];
        let mut s = x[i - 1];
        for j in (ParentWalk {
            joints,
            next: joints[i].parent,
        }) {
            s -= li[j - 1] * x[j - 1];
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
    ldl.as_mut_slice().copy_from_slice(m.as_slice());
    ltdl(joints, ldl);
    for (k, x) in qdd.iter_mut().enumerate() {
        *x = tau[k] - nle[k];
    }
    ltdl_solve(joints, ldl, qdd.as_mut_slice());
    qdd
}

/// The inverse mass matrix M(q)⁻¹ (symmetric), into `data.minv` (also leaves M in `data.m`).
///
/// From [`crba`] and the LTDL factors, row by row (module documentation): O(n · Σ depth) in
/// all, one division per joint.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn mass_matrix_inverse<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    crba(model, data, q);
    let Data { m, ldl, minv, .. } = data;
    inverse_from_mass_matrix(&model.tree().ancestors, m, ldl, minv);
    minv
}

/// M⁻¹ into `minv` from M (`m`, both triangles, exactly zero between branches as [`crba`] leaves
/// it), by the row recursion of the module documentation; `ldl` is scratch (left holding L and D⁻¹ in its upper triangle, see
/// [`ltdl`]).
pub(crate) fn inverse_from_mass_matrix(
    anc: &Ancestors,
    m: &DMatrix<f64>,
    ldl: &mut DMatrix<f64>,
    minv: &mut DMatrix<f64>,
) {
    let n = m.nrows();
    let f = ldl.as_mut_slice();
    f.copy_from_slice(m.as_slice());
    // Column-major slices: entry (r, c) at [c n + r]. Column i of `f`: D⁻¹_i on the diagonal
    // and L_il at row l for every ancestor l of i, the weights of row i's recursion.
    ltdl_by(f, n, |i| anc.of(i).iter().copied());
    let x = minv.as_mut_slice();
    for i in 0..n {
        let (done, rest) = x.split_at_mut(i * n);
        let (col, w) = (&mut rest[..n], &f[i * n..(i + 1) * n]);
        let ancestors = anc.of(i + 1);
        // M⁻¹_ri = −Σ_l L_il M⁻¹_rl for r < i: columns l < i of M⁻¹ are complete (both triangles).
        neg_combination(done, n, 0..i, &[ancestors], [w], [col]);
        let mut d = w[i];
        for &l in ancestors {
            d -= w[l - 1] * col[l - 1];
        }
        col[i] = d;
        // Row i from column i (symmetry).
        for c in 0..i {
            done[c * n + i] = col[c];
        }
    }
}

/// The tree-sparse linear combinations of columns behind M⁻¹ and −M⁻¹ ∂τ/∂x: for each of the
/// K outputs, `out[o][r] = −Σ_{s in lists} weights[o][s − 1] · src[(s − 1) n + r]` for the rows r
/// in `rows` (slots s, 1-based, of the lists index the columns s − 1 of the column-major `src`,
/// n rows each). Rows go in blocks of 8 with the K × 8 accumulators in registers (each column of
/// `src` is loaded once for all K outputs); more than two last rows in one block of 8 or 4 ending
/// at `rows.end`, which may overlap rows already done (they are computed again, identically).
#[inline(always)]
pub(crate) fn neg_combination<const K: usize>(
    src: &[f64],
    n: usize,
    rows: std::ops::Range<usize>,
    lists: &[&[usize]],
    weights: [&[f64]; K],
    out: [&mut [f64]; K],
) {
    let mut out = out;
    let (start, end) = (rows.start, rows.end);
    let mut r = start;
    while r + 8 <= end {
        block::<8, K>(src, n, r, lists, &weights, &mut out);
        r += 8;
    }
    let (rem, len) = (end - r, end - start);
    if rem > 4 && len >= 8 {
        block::<8, K>(src, n, end - 8, lists, &weights, &mut out);
    } else if rem > 4 {
        block::<4, K>(src, n, r, lists, &weights, &mut out);
        block::<4, K>(src, n, end - 4, lists, &weights, &mut out);
    } else if rem > 2 && len >= 4 {
        block::<4, K>(src, n, end - 4, lists, &weights, &mut out);
    } else {
        if rem >= 2 {
            block::<2, K>(src, n, r, lists, &weights, &mut out);
            r += 2;
        }
        if r < end {
            block::<1, K>(src, n, r, lists, &weights, &mut out);
        }
    }
}

/// Rows r0 .. r0 + W of [`neg_combination`].
#[inline(always)]
fn block<const W: usize, const K: usize>(
    src: &[f64],
    n: usize,
    r0: usize,
    lists: &[&[usize]],
    weights: &[&[f64]; K],
    out: &mut [&mut [f64]; K],
) {
    let mut acc = [[0.0f64; W]; K];
    for list in lists {
        for &s in *list {
            let c = s - 1;
            let col: &[f64; W] = src[c * n + r0..c * n + r0 + W].try_into().unwrap();
            for (a, w) in acc.iter_mut().zip(weights) {
                let wc = w[c];
                for (y, &x) in a.iter_mut().zip(col) {
                    *y -= wc * x;
                }
            }
        }
    }
    for (o, a) in out.iter_mut().zip(&acc) {
        o[r0..r0 + W].copy_from_slice(a);
    }
}
