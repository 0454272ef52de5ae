//! Articulated-body algorithm (ABA): forward dynamics q̈ = FD(q, q̇, τ), in body frames.
//!
//! ```text
//! pass 1, i = 1 … n:  v_i = ^iX_λ v_λ + S_i q̇_i;   c_i = v_i × S_i q̇_i
//!                     I^A_i = I_i;   p^A_i = v_i ×* I_i v_i
//! pass 2, i = n … 1:  U_i = I^A_i S_i;   D_i = S_iᵀ U_i;   u_i = τ_i − S_iᵀ p^A_i
//!                     I^a = I^A_i − U_i D_i⁻¹ U_iᵀ;   p^a = p^A_i + I^a c_i + U_i D_i⁻¹ u_i
//!                     I^A_λ += ^λX_i* I^a ^iX_λ;      p^A_λ += ^λX_i* p^a
//! pass 3, i = 1 … n:  a' = ^iX_λ a_λ + c_i   (a_0 = −g)
//!                     q̈_i = D_i⁻¹ (u_i − U_iᵀ a');   a_i = a' + S_i q̈_i
//! ```

use super::kinematics::{add_s, cross_s, joint_transform, s_dot};
use super::sincos::sin_cos_all;
use crate::data::Data;
use crate::model::{JointType, Model};
use crate::spatial::{ArticulatedInertia, Force, Motion};
use nalgebra::{DVector, Vector3};

/// `I^A S` for the canonical joint kinds: a column of the articulated inertia.
#[inline(always)]
fn articulated_times_s(kind: JointType, y: &ArticulatedInertia) -> Force {
    match kind {
        // (a e_z, bᵀ e_z)
        JointType::Revolute => Force::new(y.a.column(2).into_owned(), y.b.row(2).transpose()),
        // (b e_z, c e_z)
        JointType::Prismatic => Force::new(y.b.column(2).into_owned(), y.c.column(2).into_owned()),
    }
}

/// Forward dynamics: the accelerations q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)), into `data.qdd`.
///
/// `q`, `qd`, `tau` have length nv (only debug-checked). Needs every joint to carry some
/// inertia (D_i > 0), like M(q) positive definite.
pub fn aba<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], tau: &[f64]) -> &'a DVector<f64> {
    let n = data.nv;
    debug_assert_eq!(model.nv(), n, "Data was made for another model");
    debug_assert!(q.len() == n && qd.len() == n && tau.len() == n);
    let Data {
        joints,
        sin,
        cos,
        x,
        v,
        a,
        c,
        ia,
        pa,
        u_col,
        d_inv,
        u,
        qdd,
        ..
    } = data;
    sin_cos_all(q, sin, cos);

    v[0] = Motion::zero();
    for i in 1..=n {
        let k = i - 1;
        let j = &joints[i];
        let xi = joint_transform(j, q[k], sin[k], cos[k]);
        let mut vi = xi.act_inv_motion(&v[j.parent]);
        add_s(j.kind, &mut vi, qd[k]);
        c[i] = cross_s(j.kind, &vi, qd[k]);
        ia[i] = j.inertia.to_articulated();
        pa[i] = vi.cross_force(&j.inertia.mul_motion(&vi));
        x[i] = xi;
        v[i] = vi;
    }

    for i in (1..=n).rev() {
        let j = &joints[i];
        let ui = articulated_times_s(j.kind, &ia[i]);
        let di = 1.0 / s_dot(j.kind, &ui);
        let uu = tau[i - 1] - s_dot(j.kind, &pa[i]);
        u_col[i] = ui;
        d_inv[i] = di;
        u[i] = uu;
        if j.parent != 0 {
            let iai = ia[i].sub_rank_one(&ui, di);
            let pai = pa[i] + iai.mul_motion(&c[i]) + ui * (di * uu);
            let xi = &x[i];
            ia[j.parent] += iai.transformed(xi);
            pa[j.parent] += xi.act_force(&pai);
        }
    }

    a[0] = Motion::new(Vector3::zeros(), -model.gravity());
    for i in 1..=n {
        let j = &joints[i];
        let mut ai = x[i].act_inv_motion(&a[j.parent]) + c[i];
        let qddi = d_inv[i] * (u[i] - ai.dot(&u_col[i]));
        add_s(j.kind, &mut ai, qddi);
        qdd[i - 1] = qddi;
        a[i] = ai;
    }
    qdd
}
