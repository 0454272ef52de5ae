//! The joint-torque regressor: τ = Y(q, q̇, q̈) π, linear in the inertial parameters π of the
//! bodies (10 per body, in the body frames; see [`crate::parameters`]), like Pinocchio's
//! `computeJointTorqueRegressor`.
//!
//! A body's spatial force is linear in its parameters: f_i = I_i a_i + v_i ×* I_i v_i =
//! Y_b(v_i, a_i) π_i (the 6 × 10 *body regressor*). Joint j carries the forces of its subtree,
//! τ_j = Σ_{i ∈ subtree(j)} S_jᵀ ^jX_i* f_i, so the 10 entries of row j, body i, are
//!
//! ```text
//! Y[j, 10 i .. 10 i + 10] = s_jiᵀ Y_b(v_i, a_i)     for j an ancestor of i (i included), else 0,
//! ```
//!
//! with s_ji = ^iX_j S_j the axis of joint j in body i's frame. Forward pass as in the RNEA
//! (a_0 = −g), keeping the poses ⁰T_i and the axes ⁰S_j in the base frame; then for each body
//! i, s_ji = ^iX_0 ⁰S_j for every ancestor j. With v_i = (ω, v), a_i = (α, a), β = a + ω × v
//! (the acceleration of the body point at the origin, gravity included) and s = (s_ω, s_v),
//! the row is, without forming Y_b (h = m c, u = s_ω × ω, E_p the symmetric basis tensors):
//!
//! ```text
//! ∂/∂m      : s_v · β
//! ∂/∂h      : β × s_ω + s_v × α + ω (ω · s_v) − |ω|² s_v
//! ∂/∂I_p    : s_ωᵀ E_p α + uᵀ E_p ω          (p = xx, xy, yy, xz, yz, zz; I about the origin)
//! ```
//!
//! O(n·depth), like Pinocchio's, at one transform and ~50 flops per (ancestor, body) pair
//! instead of ten force transforms per pair and level. The algorithm runs in the canonical
//! frames (see [`crate::model`]); each body's v_i, a_i and pose are rotated into its model body
//! frame once, so π is that of [`Model::parameters`].
//!
//! The lecture's parametrisation: τ = Y_J vec(J), vec(J) = [J44, J14, J24, J34, J11, J12, J22,
//! J13, J23, J33] per body. Since I_xx = J22 + J33, I_xy = −J12, …, the columns of Y_J are
//! those of Y combined: Y_J\[J11\] = Y\[I_yy\] + Y\[I_zz\], Y_J\[J12\] = −Y\[I_xy\], and so on.

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::joint::{add_s_times, cross_s_times, s_motion};
use crate::model::Model;
use crate::spatial::{Motion, Transform};
use nalgebra::{DMatrix, Vector3};

/// The joint-torque regressor Y(q, q̇, q̈), nv × 10·nv, with τ = Y π for π =
/// [`Model::parameters`] (body i's 10 columns at 10 i; Pinocchio's `computeJointTorqueRegressor`),
/// written into `data.regressor`.
///
/// `q` (rad or m), `qd`, `qdd` have length nv (only debug-checked); Y τ-rows in N·m or N per
/// unit parameter. Gravity is included (τ = M q̈ + C q̇ + g).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn regressor<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> &'a DMatrix<f64> {
    regressor_pass::<false>(model, data, q, qd, qdd);
    &data.regressor
}

/// The regressor in the lecture's parametrisation, Y_J(q, q̇, q̈), nv × 10·nv, with
/// τ = Y_J vec(J): body i's 10 columns at 10 i hold the entries [J44, J14, J24, J34, J11, J12,
/// J22, J13, J23, J33] of its pseudo-inertia J_i = ∫ r rᵀ dm
/// ([`pseudo_inertia_entries`](crate::parameters::pseudo_inertia_entries)). Written into
/// `data.regressor` (replacing Y).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn pseudo_inertia_regressor<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a DMatrix<f64> {
    regressor_pass::<true>(model, data, q, qd, qdd);
    &data.regressor
}

/// The kernel of both regressors; `PSEUDO` selects the columns of Y_J.
fn regressor_pass<const PSEUDO: bool>(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n && qdd.len() == n);
    let joints = &model.tree().joints[..=n];
    let Data {
        sin,
        cos,
        ox,
        v,
        a,
        os,
        regressor: y,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    let (ox, v, a, os) = (&mut ox[..=n], &mut v[..=n], &mut a[..=n], &mut os[..=n]);
    ox[0] = Transform::identity();
    v[0] = Motion::zero();
    a[0] = Motion::new(Vector3::zeros(), -model.gravity());

    // Forward pass: v_i, a_i (body frames), ⁰T_i and ⁰S_i.
    for i in 1..=n {
        let k = i - 1;
        let j = &joints[i];
        let p = j.parent;
        let xi = j.pose_in_parent(q[k], sin[k], cos[k]);
        let mut vi = xi.act_inv_motion(&v[p]);
        add_s_times(j.kind, &mut vi, qd[k]);
        let mut ai = xi.act_inv_motion(&a[p]);
        add_s_times(j.kind, &mut ai, qdd[k]);
        ai += cross_s_times(j.kind, &vi, qd[k]);
        let oxi = ox[p].compose(&xi);
        os[i] = oxi.act_motion(&s_motion(j.kind));
        ox[i] = oxi;
        v[i] = vi;
        a[i] = ai;
    }

    // Y[j, body i] = s_jiᵀ Y_b(v_i, a_i) for the ancestors j of i; the other entries are zero.
    // (A slice fill: nalgebra's `DMatrix::fill` goes entry by entry, ~25× slower here.)
    let y = y.as_mut_slice();
    y.fill(0.0);
    for i in 1..=n {
        // Body i's model frame: B_i = B'_i Qᵀ (same origin), and v_i, a_i in its axes.
        let qf = &joints[i].frame;
        let pose = Transform::new(ox[i].rot * qf.transpose(), ox[i].trans);
        let (w, vl) = (qf * v[i].w, qf * v[i].v);
        let (alpha, al) = (qf * a[i].w, qf * a[i].v);
        let beta = al + w.cross(&vl);
        let ww = w.norm_squared();
        let col = 10 * (i - 1) * n;
        let mut jslot = i;
        while jslot != 0 {
            let s = pose.act_inv_motion(&os[jslot]);
            let (sw, sv) = (s.w, s.v);
            let u = sw.cross(&w);
            let dh = beta.cross(&sw) + sv.cross(&alpha) + w * w.dot(&sv) - sv * ww;
            // s_ωᵀ E_p α + uᵀ E_p ω for p = xx, xy, yy, xz, yz, zz.
            let ixx = sw.x * alpha.x + u.x * w.x;
            let ixy = sw.x * alpha.y + sw.y * alpha.x + u.x * w.y + u.y * w.x;
            let iyy = sw.y * alpha.y + u.y * w.y;
            let ixz = sw.x * alpha.z + sw.z * alpha.x + u.x * w.z + u.z * w.x;
            let iyz = sw.y * alpha.z + sw.z * alpha.y + u.y * w.z + u.z * w.y;
            let izz = sw.z * alpha.z + u.z * w.z;
            let row = if PSEUDO {
                // I_xx = J22 + J33, I_xy = −J12, I_yy = J11 + J33, I_xz = −J13, I_yz = −J23, I_zz = J11 + J22.
                [
                    sv.dot(&beta),
                    dh.x,
                    dh.y,
                    dh.z,
                    iyy + izz,
                    -ixy,
                    ixx + izz,
                    -ixz,
                    -iyz,
                    ixx + iyy,
                ]
            } else {
                [sv.dot(&beta), dh.x, dh.y, dh.z, ixx, ixy, iyy, ixz, iyz, izz]
            };
            let at = col + (jslot - 1);
            for (c, value) in row.into_iter().enumerate() {
                y[at + c * n] = value;
            }
            jslot = joints[jslot].parent;
        }
    }
}
