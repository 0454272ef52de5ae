//! The Coriolis matrix C(q, q̇), Christoffel-consistent: C q̇ = nle − g and Ṁ − 2C skew-symmetric
//! (Pinocchio's `computeCoriolisMatrix`; Echeandia & Wensing, "Numerical methods to compute the
//! Coriolis matrix and Christoffel symbols for rigid-body systems", JCND 2021).
//!
//! In the base frame, with J_k the Jacobian of body k and I_k its inertia,
//!
//! ```text
//! M = Σ_k J_kᵀ I_k J_k,     C = Σ_k J_kᵀ (I_k J̇_k + B_k J_k),
//! B_k = ½ (v_k ×* I_k − I_k v_k× + (I_k v_k) ×̄*),     (f ×̄*) m := m ×* f,
//! ```
//!
//! so that Ṁ − 2C = Σ (J̇ᵀ I J − Jᵀ I J̇) − Jᵀ (I v)×̄* J is skew. Column j of J̇_k is
//! Ṡ_j = v_j × S_j. With the composite sums I^c_i and B^c_i of the subtree of i (plain sums in
//! the base frame):
//!
//! ```text
//! C_ji = S_jᵀ (I^c_i Ṡ_i + B^c_i S_i)            for j ancestor of i or j = i
//! C_ij = (I^c_i S_i)ᵀ Ṡ_j + (B^c_iᵀ S_i)ᵀ S_j    for j ancestor of i
//! ```
//!
//! In blocks, B_k = [[B₁₁, 0], [−p̃, 0]] with (l, p) = I_k v_k the momentum (l about the origin)
//! and B₁₁ = ½ (w̃ Ī − Ī w̃ − (h̃ ṽ + ṽ h̃) − l̃) (Ī: rotational inertia about the origin,
//! h: first moment), so a composite B is one 3×3 block and one momentum vector.

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::{JointType, Model};
use crate::spatial::{CoriolisBlock, Motion};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The Coriolis matrix C(q, q̇) (C q̇ = nle − g, Ṁ − 2C skew), into `data.coriolis`. `q` and
/// `qd` have length nv.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn coriolis_matrix<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64]) -> &'a DMatrix<f64> {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n);
    let tree = model.tree();
    let joints = &tree.joints[..=n];
    let Data {
        sin,
        cos,
        ox,
        v,
        ic,
        os,
        ods,
        ob,
        coriolis: cm,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    // Slices of the known length n + 1 (slots): lets the compiler drop bounds checks.
    let (ox, v, ic) = (&mut ox[..=n], &mut v[..=n], &mut ic[..=n]);
    let (os, ods, ob) = (&mut os[..=n], &mut ods[..=n], &mut ob[..=n]);
    tree.clear_branch_zeros(cm);

    // Forward: poses, S, velocities, Ṡ, inertias and B blocks, all in the base frame.
    v[0] = Motion::zero();
    for i in 1..=n {
        let j = &joints[i];
        let p = j.parent;
        let xi = j.pose_in_parent(q[i - 1], sin[i - 1], cos[i - 1]);
        let oxi = ox[p].compose(&xi);
        let axis = oxi.rot.column(2).into_owned();
        let si = match j.kind {
            JointType::Revolute => Motion::new(axis, oxi.trans.cross(&axis)),
            JointType::Prismatic => Motion::new(Vector3::zeros(), axis),
        };
        let vi = v[p] + si * qd[i - 1];
        let yi = j.inertia.transformed(&oxi);
        let mom = yi.mul_motion(&vi);
        let wi = vi.w.cross_matrix();
        let wy = wi * yi.i;
        let hv = yi.h * vi.v.transpose();
        let hvd = yi.h.dot(&vi.v);
        // h̃ṽ + ṽh̃ = v hᵀ + h vᵀ − 2 (h·v) 1
        let b11 = (wy + wy.transpose() - hv - hv.transpose() - mom.n.cross_matrix()) * 0.5
            + Matrix3::from_diagonal_element(hvd);
        ox[i] = oxi;
        os[i] = si;
        ods[i] = vi.cross(&si);
        v[i] = vi;
        ic[i] = yi;
        ob[i] = CoriolisBlock { b11, p: mom.f };
    }

    // Backward: the entries of joint i with its ancestors, then the composite sums.
    for i in (1..=n).rev() {
        let (si, dsi) = (os[i], ods[i]);
        let f1 = ic[i].mul_motion(&dsi) + ob[i].mul_motion(&si);
        let f2 = ic[i].mul_motion(&si);
        let f3 = ob[i].tr_mul_motion(&si);
        cm[(i - 1, i - 1)] = si.dot(&f1);
        let mut j = joints[i].parent;
        while j != 0 {
            cm[(j - 1, i - 1)] = os[j].dot(&f1);
            cm[(i - 1, j - 1)] = ods[j].dot(&f2) + os[j].dot(&f3);
            j = joints[j].parent;
        }
        let p = joints[i].parent;
        if p != 0 {
            let (y, b) = (ic[i], ob[i]);
            ic[p] += y;
            ob[p].b11 += b.b11;
            ob[p].p += b.p;
        }
    }
    cm
}
