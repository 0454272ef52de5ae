//! Composite rigid-body algorithm (CRBA): the joint-space mass matrix M(q), in body frames.
//!
//! ```text
//! I^c_i = I_i                                          for every body
//! for i = n … 1:
//!     F_i = I^c_i S_i;   M_ii = S_iᵀ F_i
//!     for k in subtree(i):  F_k = ^λX_i* F_k;  M_λk = M_kλ = S_λᵀ F_k      (λ = λ(i) ≠ 0)
//!     I^c_λ += ^λX_i* I^c_i ^iX_λ
//! ```
//!
//! Each column F_k = I^c_k S_k is carried from body k towards the base one frame at a time, so
//! that M_jk = S_jᵀ F_k for every ancestor j of k (Featherstone's inner loop). The columns of a
//! subtree move together through the same transform (Pinocchio's blocked variant): independent
//! operations, so the processor overlaps them. Into a root body λ only S_λᵀ F is needed, as
//! (^iX_λ S_λ)ᵀ F. M is written in full (both triangles); entries of joints on different branches
//! are zero.
//!
//! Speed: one backward pass; I^c_λ starts as the first child's contribution plus I_λ instead
//! of a copy. The CRBA works in its own body frames, made with the model (`model/crba_plan.rs`):
//! each canonical frame turned about and shifted along its joint axis so that ^λT_i =
//! T(a, b, 0) · Rx(α) · Rz(θ + q) (· Tz(q) for a prismatic joint), with a leading z screw only
//! towards a second child — Denavit–Hartenberg-like, without the common normal's ill
//! conditioning — so a composite inertia changes frame in four elementary steps
//! (`spatial::CompositeInertia`) and a force column in a few lane-pair operations: the columns
//! are stored as (n_x, f_x), (n_y, f_y), (n_z, f_z) pairs (`spatial::PairForce`), so each
//! rotation turns moment and force together on 128-bit registers, and the loop over a subtree's
//! columns is specialised per joint kind and screw (no branch per column). A leaf body (whose
//! parent is not a root body) takes ^λX_i* I_i ^iX_λ and ^λX_i* I_i S_i from terms prepared with
//! the model, harmonics of q_i for a revolute joint and a quadratic in q_i for a prismatic one
//! (`model/crba_plan.rs`).

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::joint::{elementary_pose, inertia_times_s, s_motion, s_tr_mul};
use crate::model::{JointType, Model};
use crate::spatial::{ElementaryAt, PairForce, X2};
use nalgebra::DMatrix;
use std::ops::Range;

/// The joint-space mass matrix M(q) (symmetric, both triangles; kg·m², kg or kg·m by joint
/// kinds), into `data.m`. `q` has length nv.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    data.check_model(model);
    let n = data.nv;
    debug_assert_eq!(q.len(), n);
    let (tree, plan) = (model.tree(), model.crba_plan());
    let joints = &tree.joints[..=n];
    let Data {
        sin,
        cos,
        ic_crba: ic,
        m,
        ic_s: cols,
        m_root,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    // Entries of joints on different branches are zero and written by nobody below.
    tree.clear_branch_zeros(m);
    // Column-major: M_jk (0-based) at k n + j.
    let ms = m.as_mut_slice();

    for i in (1..=n).rev() {
        let ji = &joints[i];
        let p = ji.parent;
        // I^c_i: body i, plus what its children (all after i) added in ic[i]; of a root body
        // only S_iᵀ I^c_i S_i is needed, and its children's part is in m_root[i].
        let leaf = tree.is_leaf(i);
        let yi = if leaf || p == 0 { &plan.composite[i] } else { &ic[i] };
        let fi = inertia_times_s(ji.kind, yi);
        let mii = s_tr_mul(ji.kind, &fi);
        cols[i] = fi.into();
        if p == 0 {
            // (M does not depend on the coordinates of the root joints.)
            ms[(i - 1) * n + i - 1] = if leaf { mii } else { mii + m_root[i] };
            continue;
        }
        ms[(i - 1) * n + i - 1] = mii;
        let jp = &joints[p];
        let first = plan.first_backward[i];
        // Column p of M below the diagonal, rows k ∈ subtree(i), and the same entries of row p.
        let (m_head, m_tail) = ms.split_at_mut(p * n);
        let col_p = &mut m_head[(p - 1) * n..];
        // M_{p−1, k−1} (row p − 1) is at (k − 1) n + p − 1, k − 1 ≥ p: in the tail.
        let row_p = &mut m_tail[p - 1..];
        if let Some(leaf_terms) = &plan.leaf_terms[i] {
            // A leaf whose parent is not a root body: its column and inertia in frame p as
            // functions of q_i, prepared with the model.
            let (y, f) = leaf_terms.at(ji.kind, q[i - 1], sin[i - 1], cos[i - 1]);
            cols[i] = f.into();
            col_p[i - 1] = s_tr_mul(jp.kind, &f);
            row_p[(i - 1 - p) * n] = col_p[i - 1];
            if first {
                ic[p] = plan.composite[p] + y;
            } else {
                ic[p] += y;
            }
            continue;
        }
        let step = &plan.steps[i];
        if jp.parent == 0 {
            // p is a root body: its column is not carried further, so with u = ^iX_p S_p (S_p
            // in frame i), M_pk = S_pᵀ ^pX_i* F_k = uᵀ F_k, and of I^c_p only S_pᵀ I^c_p S_p is
            // needed, which gets S_pᵀ (^pX_i* I^c_i ^iX_p) S_p = uᵀ I^c_i u.
            let u = elementary_pose(ji.kind, step, q[i - 1], sin[i - 1], cos[i - 1]).inv_motion(&s_motion(jp.kind));
            // uᵀ F on the lane pairs (n_x, f_x), (n_y, f_y), (n_z, f_z).
            let (ux, uy, uz) = (X2([u.w.x, u.v.x]), X2([u.w.y, u.v.y]), X2([u.w.z, u.v.z]));
            let dot = |f: &PairForce| (f.x * ux + f.y * uy + f.z * uz).sum();
            match tree.subtree_run(i) {
                Some(run) => {
                    let (col, row) = entries(col_p, row_p, n, p, &run);
                    for ((c, r), f) in col.iter_mut().zip(row).zip(&cols[run]) {
                        (*c, *r) = (dot(f), dot(f));
                    }
                }
                None => {
                    for &k in tree.subtree(i) {
                        col_p[k - 1] = dot(&cols[k]);
                        row_p[(k - 1 - p) * n] = col_p[k - 1];
                    }
                }
            }
            let e = yi.quadratic(&u);
            if first {
                m_root[p] = e;
            } else {
                m_root[p] += e;
            }
        } else {
            let xi = elementary_pose(ji.kind, step, q[i - 1], sin[i - 1], cos[i - 1]);
            match tree.subtree_run(i) {
                Some(run) => {
                    let (col, row) = entries(col_p, row_p, n, p, &run);
                    let cols = &mut cols[run];
                    // One loop per (joint kind, leading screw, parent's kind): no branch inside.
                    let parent_prismatic = jp.kind == JointType::Prismatic;
                    match (xi.is_prismatic(), xi.has_pre(), parent_prismatic) {
                        (false, false, false) => carry::<false, false, false>(&xi, cols, col, row),
                        (false, false, true) => carry::<false, false, true>(&xi, cols, col, row),
                        (false, true, false) => carry::<false, true, false>(&xi, cols, col, row),
                        (false, true, true) => carry::<false, true, true>(&xi, cols, col, row),
                        (true, false, false) => carry::<true, false, false>(&xi, cols, col, row),
                        (true, false, true) => carry::<true, false, true>(&xi, cols, col, row),
                        (true, true, false) => carry::<true, true, false>(&xi, cols, col, row),
                        (true, true, true) => carry::<true, true, true>(&xi, cols, col, row),
                    }
                }
                None => {
                    for &k in tree.subtree(i) {
                        cols[k] = xi.force(&cols[k]);
                        col_p[k - 1] = along(jp.kind, &cols[k]);
                        row_p[(k - 1 - p) * n] = col_p[k - 1];
                    }
                }
            }
            let y = xi.inertia(yi);
            if first {
                ic[p] = plan.composite[p] + y;
            } else {
                ic[p] += y;
            }
        }
    }
    m
}

/// The force columns of a subtree carried one frame towards the base, F_k ← ^λX_i* F_k, and
/// their entries of M with the joint λ, S_λᵀ F_k, into `col` and `row`.
#[inline(always)]
fn carry<'m, const PRISMATIC: bool, const PRE: bool, const PARENT_PRISMATIC: bool>(
    xi: &ElementaryAt,
    cols: &mut [PairForce],
    col: &mut [f64],
    row: impl Iterator<Item = &'m mut f64>,
) {
    for ((c, r), f) in col.iter_mut().zip(row).zip(cols) {
        *f = xi.force_as::<PRISMATIC, PRE>(f);
        // S_λᵀ F: n_z or f_z, the first or second lane of (n_z, f_z).
        let along = f.z.0[PARENT_PRISMATIC as usize];
        (*c, *r) = (along, along);
    }
}

/// S_λᵀ F: n_z (revolute) or f_z (prismatic).
#[inline(always)]
fn along(kind: JointType, f: &PairForce) -> f64 {
    match kind {
        JointType::Revolute => f.z.0[0],
        JointType::Prismatic => f.z.0[1],
    }
}

/// The entries M_{k−1, p−1} (column p − 1, contiguous) and M_{p−1, k−1} (row p − 1, stride n)
/// of the slots k of `run`, given column p − 1 (`col_p`) and row p − 1 from column p on (`row_p`).
#[inline(always)]
fn entries<'m>(
    col_p: &'m mut [f64],
    row_p: &'m mut [f64],
    n: usize,
    p: usize,
    run: &Range<usize>,
) -> (&'m mut [f64], impl Iterator<Item = &'m mut f64>) {
    let col = &mut col_p[run.start - 1..run.end - 1];
    let row = row_p[(run.start - 1 - p) * n..].iter_mut().step_by(n);
    (col, row)
}
