//! Articulated-body algorithm (ABA): forward dynamics q̈ = FD(q, q̇, τ), in body frames.
//!
//! ```text
//! pass 1, i = 1 … n:  v_i = ^iX_λ v_λ + S_i q̇_i;   c_i = v_i × S_i q̇_i
//!                     I^A_i = I_i;   p^A_i = v_i ×* I_i v_i
//! pass 2, i = n … 1:  U_i = I^A_i S_i;   D_i = S_iᵀ U_i;   u_i = τ_i − S_iᵀ p^A_i
//!                     I^a = I^A_i − U_i D_i⁻¹ U_iᵀ;   p^a = p^A_i + I^a c_i + U_i D_i⁻¹ u_i
//!                     I^A_λ += ^λX_i* I^a ^iX_λ;      p^A_λ += ^λX_i* p^a
//!                     (I^a S_i = 0: its row and column along S_i are zero and skipped)
//! pass 3, i = 1 … n:  a' = ^iX_λ a_λ + c_i   (a_0 = −g)
//!                     q̈_i = D_i⁻¹ (u_i − U_iᵀ a');   a_i = a' + S_i q̈_i
//! ```

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::joint::{add_s_times, cross_s_times, s_tr_mul};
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
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn aba<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], tau: &[f64]) -> &'a DVector<f64> {
    aba_pass(model, data, q, qd, tau, None);
    &data.qdd
}

/// Forward dynamics with external forces: q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q) + Σ_i J_iᵀ f_ext,i)
/// (J_i: the body Jacobian of body i), into `data.qdd`; the inverse of
/// [`rnea_with_forces`](super::rnea_with_forces) with the same `fext`.
///
/// `fext[i]` (length nv) is the spatial force that the environment applies **on** body i, in
/// body i's frame (moment about the body-frame origin, N·m, and force, N), the convention of
/// [`rnea_with_forces`](super::rnea_with_forces); it enters pass 1 as p^A_i = v_i ×* I_i v_i − f_ext,i.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn aba_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> &'a DVector<f64> {
    debug_assert_eq!(fext.len(), model.nv());
    aba_pass(model, data, q, qd, tau, Some(fext));
    &data.qdd
}

/// The three passes of the module documentation.
#[inline(always)]
fn aba_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], tau: &[f64], fext: Option<&[Force]>) {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n && tau.len() == n);
    let joints = &model.tree().joints[..=n];
    let Data {
        sin,
        cos,
        x,
        v,
        a,
        c,
        ia,
        pa,
        ia_s,
        d_inv,
        u_bias,
        qdd,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    // Slices of the known length n + 1 (slots): lets the compiler drop bounds checks.
    let (x, v, a, c, ia, pa) = (
        &mut x[..=n],
        &mut v[..=n],
        &mut a[..=n],
        &mut c[..=n],
        &mut ia[..=n],
        &mut pa[..=n],
    );
    let (ia_s, d_inv, u_bias) = (&mut ia_s[..=n], &mut d_inv[..=n], &mut u_bias[..=n]);

    v[0] = Motion::zero();
    for i in 1..=n {
        let k = i - 1;
        let j = &joints[i];
        let xi = j.pose_in_parent(q[k], sin[k], cos[k]);
        let mut vi = xi.act_inv_motion(&v[j.parent]);
        add_s_times(j.kind, &mut vi, qd[k]);
        c[i] = cross_s_times(j.kind, &vi, qd[k]);
        ia[i] = j.inertia.to_articulated();
        pa[i] = vi.cross_force(&j.inertia.mul_motion(&vi));
        if let Some(fext) = fext {
            pa[i] -= j.force_from_model_frame(&fext[k]);
        }
        x[i] = xi;
        v[i] = vi;
    }

    for i in (1..=n).rev() {
        let j = &joints[i];
        let u_i = articulated_times_s(j.kind, &ia[i]); // U_i = I^A_i S_i
        let d_inv_i = 1.0 / s_tr_mul(j.kind, &u_i); // 1 / D_i, D_i = S_iᵀ U_i
        let u_bias_i = tau[i - 1] - s_tr_mul(j.kind, &pa[i]); // u_i = τ_i − S_iᵀ p^A_i
        ia_s[i] = u_i;
        d_inv[i] = d_inv_i;
        u_bias[i] = u_bias_i;
        if j.parent != 0 {
            let iai = ia[i].sub_rank_one(&u_i, d_inv_i);
            let pai = pa[i] + iai.mul_motion(&c[i]) + u_i * (d_inv_i * u_bias_i);
            let xi = &x[i];
            // I^a S = 0 (row and column along S are zero): the transform skips them.
            ia[j.parent] += match j.kind {
                JointType::Revolute => iai.transformed_zero_wz(xi),
                JointType::Prismatic => iai.transformed_zero_vz(xi),
            };
            pa[j.parent] += xi.act_force(&pai);
        }
    }

    a[0] = Motion::new(Vector3::zeros(), -model.gravity());
    for i in 1..=n {
        let j = &joints[i];
        let mut ai = x[i].act_inv_motion(&a[j.parent]) + c[i];
        let qddi = d_inv[i] * (u_bias[i] - ai.dot(&ia_s[i]));
        add_s_times(j.kind, &mut ai, qddi);
        qdd[i - 1] = qddi;
        a[i] = ai;
    }
}
