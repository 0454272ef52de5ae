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

use super::jcalc::{pose_in_parent, s_motion, s_tr_mul};
use super::sincos::sin_cos_all;
use crate::data::Data;
use crate::model::{JointType, Model};
use crate::spatial::{Force, SpatialInertia};
use nalgebra::{DMatrix, Vector3};

/// `I S` for the canonical joint kinds: a column of the 6×6 inertia.
#[inline(always)]
pub(crate) fn inertia_times_s(kind: JointType, y: &SpatialInertia) -> Force {
    match kind {
        // (i e_z + h × 0, m·0 − h × e_z)
        JointType::Revolute => Force::new(y.i.column(2).into_owned(), Vector3::new(-y.h.y, y.h.x, 0.0)),
        // (h × e_z, m e_z)
        JointType::Prismatic => Force::new(Vector3::new(y.h.y, -y.h.x, 0.0), Vector3::new(0.0, 0.0, y.mass)),
    }
}

/// The joint-space mass matrix M(q) (symmetric, both triangles; kg·m², kg or kg·m by joint
/// kinds), into `data.m`. `q` has length nv.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    data.check_model(model);
    let n = data.nv;
    debug_assert_eq!(q.len(), n);
    let tree = model.tree();
    let joints = &tree.joints[..=n];
    let Data {
        sin,
        cos,
        x,
        ic,
        m,
        ic_s,
        m_root,
        ..
    } = data;
    sin_cos_all(q, sin, cos);
    // Entries of joints on different branches are zero and written by nobody below.
    tree.clear_branch_zeros(m);

    for i in 1..=n {
        if joints[i].parent != 0 {
            // (M does not depend on the coordinates of the root joints.)
            x[i] = pose_in_parent(&joints[i], q[i - 1], sin[i - 1], cos[i - 1]);
        }
        ic[i] = joints[i].inertia;
        m_root[i] = 0.0;
    }

    for i in (1..=n).rev() {
        let ji = &joints[i];
        let fi = inertia_times_s(ji.kind, &ic[i]);
        ic_s[i] = fi;
        let p = ji.parent;
        if p == 0 {
            m[(i - 1, i - 1)] = s_tr_mul(ji.kind, &fi) + m_root[i];
            continue;
        }
        m[(i - 1, i - 1)] = s_tr_mul(ji.kind, &fi);
        let xi = &x[i];
        let kp = joints[p].kind;
        let sub = tree.subtree(i);
        if joints[p].parent == 0 {
            // p is a root body: its column is not carried further, so with u = ^iX_p S_p (S_p
            // in frame i), M_pk = S_pᵀ ^pX_i* F_k = uᵀ F_k, and of I^c_p only S_pᵀ I^c_p S_p is
            // needed, which gets S_pᵀ (^pX_i* I^c_i ^iX_p) S_p = uᵀ I^c_i u.
            let u = xi.act_inv_motion(&s_motion(kp));
            for &k in sub {
                let mpk = u.dot(&ic_s[k]);
                m[(p - 1, k - 1)] = mpk;
                m[(k - 1, p - 1)] = mpk;
            }
            m_root[p] += u.dot(&ic[i].mul_motion(&u));
        } else {
            for &k in sub {
                let fk = xi.act_force(&ic_s[k]);
                ic_s[k] = fk;
                let mpk = s_tr_mul(kp, &fk);
                m[(p - 1, k - 1)] = mpk;
                m[(k - 1, p - 1)] = mpk;
            }
            let y = ic[i].transformed(xi);
            ic[p] += y;
        }
    }
    m
}
