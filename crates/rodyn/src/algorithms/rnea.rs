//! Recursive Newton–Euler algorithm (RNEA): inverse dynamics τ = ID(q, q̇, q̈), in body frames.
//!
//! Forward pass, from the base out (λ = parent, ^iX_λ the motion transform parent → body):
//!
//! ```text
//! v_i = ^iX_λ v_λ + S_i q̇_i                      v_0 = 0
//! a_i = ^iX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i      a_0 = −g   (gravity as a base acceleration)
//! f_i = I_i a_i + v_i ×* I_i v_i − f_ext,i
//! ```
//!
//! Backward pass, from the leaves in:  τ_i = S_iᵀ f_i,  f_λ += ^λX_i* f_i.

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::joint::{add_s_times, cross_s_times, s_tr_mul};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3};

/// Which output vector of [`Data`] the pass writes.
pub(crate) const OUT_TAU: u8 = 0;
pub(crate) const OUT_G: u8 = 1;
pub(crate) const OUT_NLE: u8 = 2;

/// Inverse dynamics: τ = M(q) q̈ + C(q, q̇) q̇ + g(q), written into `data.tau`.
///
/// `q` (rad or m), `qd`, `qdd` have length nv (only debug-checked); τ in N·m or N.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn rnea<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> &'a DVector<f64> {
    debug_assert!(qd.len() == model.nv() && qdd.len() == model.nv());
    rnea_pass::<true, true, OUT_TAU>(model, data, q, qd, qdd, None);
    &data.tau
}

/// Inverse dynamics with external forces: τ = M q̈ + C q̇ + g − Σ_i J_iᵀ f_ext,i (J_i: the
/// body Jacobian of body i), into `data.tau`.
///
/// `fext[i]` (length nv) is the spatial force that the environment applies **on** body i (the
/// body moved by joint i), expressed in body i's frame: moment about the body-frame origin and
/// force, in body-frame axes (Pinocchio's convention for `rnea(model, data, q, v, a, fext)`, its
/// joint frame being rodyn's body frame).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn rnea_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fext: &[Force],
) -> &'a DVector<f64> {
    debug_assert!(qd.len() == model.nv() && qdd.len() == model.nv() && fext.len() == model.nv());
    rnea_pass::<true, true, OUT_TAU>(model, data, q, qd, qdd, Some(fext));
    &data.tau
}

/// The RNEA with the velocity terms (`VEL`) and the accelerations q̈ (`ACC`) switched on or off
/// at compile time; writes `data.tau`, `data.g` or `data.nle` (`OUT`).
#[inline(always)]
pub(crate) fn rnea_pass<const VEL: bool, const ACC: bool, const OUT: u8>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fext: Option<&[Force]>,
) {
    data.check_model(model);
    let n = data.nv;
    debug_assert_eq!(q.len(), n);
    // Slices of the known length n + 1 (slots): lets the compiler drop bounds checks.
    let joints = &model.tree().joints[..=n];
    let Data {
        sin,
        cos,
        x,
        v,
        a,
        f,
        tau,
        g,
        nle,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    let (x, v, a, f) = (&mut x[..=n], &mut v[..=n], &mut a[..=n], &mut f[..=n]);
    let out = match OUT {
        OUT_TAU => tau,
        OUT_G => g,
        _ => nle,
    };
    v[0] = Motion::zero();
    a[0] = Motion::new(Vector3::zeros(), -model.gravity());

    for i in 1..=n {
        let k = i - 1;
        let j = &joints[i];
        let p = j.parent;
        let xi = j.pose_in_parent(q[k], sin[k], cos[k]);
        let mut ai = xi.act_inv_motion(&a[p]);
        if ACC {
            add_s_times(j.kind, &mut ai, qdd[k]);
        }
        let inertia = &j.inertia;
        let mut fi = if VEL {
            let mut vi = xi.act_inv_motion(&v[p]);
            add_s_times(j.kind, &mut vi, qd[k]);
            ai += cross_s_times(j.kind, &vi, qd[k]);
            v[i] = vi;
            inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi))
        } else {
            inertia.mul_motion(&ai)
        };
        if let Some(fext) = fext {
            fi -= j.force_from_model_frame(&fext[k]);
        }
        x[i] = xi;
        a[i] = ai;
        f[i] = fi;
    }

    for i in (1..=n).rev() {
        let j = &joints[i];
        let fi = f[i];
        out[i - 1] = s_tr_mul(j.kind, &fi);
        if j.parent != 0 {
            let fp = x[i].act_force(&fi);
            f[j.parent] += fp;
        }
    }
}
