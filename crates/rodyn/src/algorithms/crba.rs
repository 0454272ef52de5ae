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
//! operations, so the processor overlaps them. The last transform into a root body computes
//! only S_λᵀ F. M is written in full (both triangles); entries of joints on different branches
//! are zero.

use super::kinematics::{joint_transform, s_dot, s_dot_act, s_motion};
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

/// The joint-space mass matrix M(q) (symmetric, both triangles), into `data.m`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    let n = data.nv;
    debug_assert_eq!(model.nv(), n, "Data was made for another model");
    debug_assert_eq!(q.len(), n);
    let Data {
        joints,
        sin,
        cos,
        x,
        ic,
        m,
        fcol,
        fsoa,
        subtree_end,
        dfs,
        m_root,
        subtree,
        subtree_start,
        is_chain,
        ..
    } = data;
    sin_cos_all(q, sin, cos);
    if !*is_chain {
        // Entries of joints on different branches are zero and written by nobody below.
        m.as_mut_slice().fill(0.0);
    }

    for i in 1..=n {
        x[i] = joint_transform(&joints[i], q[i - 1], sin[i - 1], cos[i - 1]);
        ic[i] = joints[i].inertia;
        m_root[i] = 0.0;
    }

    for i in (1..=n).rev() {
        let ji = &joints[i];
        let fi = inertia_times_s(ji.kind, &ic[i]);
        fcol[i] = fi;
        if *dfs {
            for (a, v) in fi.n.iter().chain(fi.f.iter()).enumerate() {
                fsoa[a][i] = *v;
            }
        }
        let p = ji.parent;
        if p == 0 {
            m[(i - 1, i - 1)] = s_dot(ji.kind, &fi) + m_root[i];
            continue;
        }
        m[(i - 1, i - 1)] = s_dot(ji.kind, &fi);
        let xi = &x[i];
        let kp = joints[p].kind;
        let sub = &subtree[subtree_start[i]..subtree_start[i + 1]];
        if joints[p].parent == 0 {
            // p is a root body: only M_pk is needed, and of I^c_p only S_pᵀ I^c_p S_p, which
            // gets S_pᵀ (^pX_i* I^c_i ^iX_p) S_p = uᵀ I^c_i u with u = ^iX_p S_p.
            for &k in sub {
                let fk = if *dfs {
                    Force::new(
                        Vector3::new(fsoa[0][k], fsoa[1][k], fsoa[2][k]),
                        Vector3::new(fsoa[3][k], fsoa[4][k], fsoa[5][k]),
                    )
                } else {
                    fcol[k]
                };
                let mpk = s_dot_act(kp, xi, &fk);
                m[(p - 1, k - 1)] = mpk;
                m[(k - 1, p - 1)] = mpk;
            }
            let u = xi.act_inv_motion(&s_motion(kp));
            m_root[p] += u.dot(&ic[i].mul_motion(&u));
        } else if *dfs {
            let end = subtree_end[i];
            let mut k = i;
            while k + 1 < end {
                let f = act_force_lanes::<2>(xi, fsoa, k);
                for l in 0..2 {
                    let mpk = if kp == JointType::Revolute { f[2][l] } else { f[5][l] };
                    m[(p - 1, k + l - 1)] = mpk;
                    m[(k + l - 1, p - 1)] = mpk;
                }
                k += 2;
            }
            if k < end {
                let f = act_force_lanes::<1>(xi, fsoa, k);
                let mpk = if kp == JointType::Revolute { f[2][0] } else { f[5][0] };
                m[(p - 1, k - 1)] = mpk;
                m[(k - 1, p - 1)] = mpk;
            }
        } else {
            for &k in sub {
                let fk = xi.act_force(&fcol[k]);
                fcol[k] = fk;
                let mpk = s_dot(kp, &fk);
                m[(p - 1, k - 1)] = mpk;
                m[(k - 1, p - 1)] = mpk;
            }
            let y = ic[i].transformed(xi);
            ic[p] += y;
        }
    }
    m
}

/// Columns k .. k + L of the SoA force columns, transformed by `x` in place (lane-wise, so that
/// the compiler packs the L lanes); returns them.
#[inline(always)]
fn act_force_lanes<const L: usize>(x: &crate::spatial::Transform, soa: &mut [Vec<f64>; 6], k: usize) -> [[f64; L]; 6] {
    let e = &x.rot;
    let r = &x.trans;
    let mut v = [[0.0; L]; 6];
    for (a, col) in soa.iter().enumerate() {
        v[a].copy_from_slice(&col[k..k + L]);
    }
    let mut o = [[0.0; L]; 6];
    for l in 0..L {
        let (n0, n1, n2, f0, f1, f2) = (v[0][l], v[1][l], v[2][l], v[3][l], v[4][l], v[5][l]);
        let g0 = e[(0, 0)] * f0 + e[(0, 1)] * f1 + e[(0, 2)] * f2;
        let g1 = e[(1, 0)] * f0 + e[(1, 1)] * f1 + e[(1, 2)] * f2;
        let g2 = e[(2, 0)] * f0 + e[(2, 1)] * f1 + e[(2, 2)] * f2;
        o[0][l] = e[(0, 0)] * n0 + e[(0, 1)] * n1 + e[(0, 2)] * n2 + (r.y * g2 - r.z * g1);
        o[1][l] = e[(1, 0)] * n0 + e[(1, 1)] * n1 + e[(1, 2)] * n2 + (r.z * g0 - r.x * g2);
        o[2][l] = e[(2, 0)] * n0 + e[(2, 1)] * n1 + e[(2, 2)] * n2 + (r.x * g1 - r.y * g0);
        o[3][l] = g0;
        o[4][l] = g1;
        o[5][l] = g2;
    }
    for (a, col) in soa.iter_mut().enumerate() {
        col[k..k + L].copy_from_slice(&o[a]);
    }
    o
}
