//! Composite rigid-body algorithm (CRBA): the joint-space mass matrix M(q), in body frames.
//!
//! ```text
//! I^c_i = I_i                                          for every body
//! for i = n … 1:
//!     F = I^c_i S_i;   M_ii = S_iᵀ F
//!     j = i;  while λ(j) ≠ 0:  F = ^λX_j* F;  j = λ(j);  M_ij = M_ji = S_jᵀ F
//!                 (on the last step, into a root body, only S_jᵀ F is computed)
//!     I^c_λ(i) += ^λX_i* I^c_i ^iX_λ
//! ```
//!
//! M is written in full (both triangles); entries of joints on different branches are zero.

use super::kinematics::{joint_transform, s_dot, s_dot_act};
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
        x,
        ic,
        m,
        is_chain,
        ..
    } = data;
    if !*is_chain {
        // Entries of joints on different branches are zero and written by nobody below.
        m.as_mut_slice().fill(0.0);
    }

    for i in 1..=n {
        x[i] = joint_transform(&joints[i], q[i - 1]);
        ic[i] = joints[i].inertia;
    }

    for i in (1..=n).rev() {
        let ji = &joints[i];
        let mut fc = inertia_times_s(ji.kind, &ic[i]);
        m[(i - 1, i - 1)] = s_dot(ji.kind, &fc);
        // Up the path to the base; the last step needs one component of the force only.
        let mut j = i;
        loop {
            let p = joints[j].parent;
            if p == 0 {
                break;
            }
            let mij = if joints[p].parent == 0 {
                s_dot_act(joints[p].kind, &x[j], &fc)
            } else {
                fc = x[j].act_force(&fc);
                s_dot(joints[p].kind, &fc)
            };
            m[(i - 1, p - 1)] = mij;
            m[(p - 1, i - 1)] = mij;
            j = p;
        }
        if ji.parent != 0 {
            let y = ic[i].transformed(&x[i]);
            ic[ji.parent] += y;
        }
    }
    m
}
