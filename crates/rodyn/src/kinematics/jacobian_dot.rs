//! The time derivative of a frame Jacobian, J̇(q, q̇), with J(q) itself. In world (spatial)
//! coordinates column k is S_k = ⁰X_k S (the joint's motion axis), fixed in body k, so
//!
//! ```text
//! J̇_world,k = v_k × S_k                                  (v_k: body k's spatial velocity)
//! world-aligned: J_k = (S_k.v + S_k.w × p, S_k.w)          (the motion at the frame origin p)
//!               J̇_k = (Ṡ_k.v + Ṡ_k.w × p + S_k.w × ṗ, Ṡ_k.w)   (ṗ: the frame origin's velocity)
//! local:         J_k = Rᵀ J_k,wa,  J̇_k = Rᵀ (J̇_k,wa − ω × J_k,wa)   (each half; ω: the frame's)
//! ```

use super::convention::FrameConvention;
use super::data::KinematicsData;
use super::forward::frame_pass;
use super::jacobian::{column, write_column};
use crate::model::joint::s_motion;
use crate::model::Model;
use crate::spatial::Motion;
use nalgebra::DMatrix;

/// The Jacobian J(q) of frame `f` and its time derivative J̇(q, q̇) in convention `convention`,
/// into `kd.jacobian` and `kd.jacobian_dot` (6 × nv each, rows linear then angular). Then
/// J q̇ is the frame velocity ([`frame_velocity`](super::frame_velocity)) and J̇ q̇ + J q̈ its time
/// derivative in the same coordinates: in world-aligned coordinates the classical acceleration
/// ([`frame_acceleration`](super::frame_acceleration)), in world coordinates the spatial one.
///
/// # Panics
/// If `kd` was not made for `model`; if `f` is not a frame of `model`; on inputs shorter than nv.
pub fn frame_jacobian_dot<'a>(
    model: &Model,
    kd: &'a mut KinematicsData,
    q: &[f64],
    qd: &[f64],
    f: usize,
    convention: FrameConvention,
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>) {
    let pose = frame_pass::<true, false>(model, kd, q, qd, &[], f);
    let slot = model.frame_table().canonical[f].slot;
    let joints = &model.tree().joints;
    let KinematicsData {
        jacobian,
        jacobian_dot,
        oxc,
        ov,
        path,
        path_len,
        ..
    } = kd;
    let (columns, columns_dot) = (jacobian.as_mut_slice(), jacobian_dot.as_mut_slice());
    columns.fill(0.0);
    columns_dot.fill(0.0);
    let (p, r) = (pose.trans, pose.rot);
    let vf = ov[slot];
    // The frame origin's velocity, world axes.
    let pd = vf.v + vf.w.cross(&p);
    for &i in &path[..*path_len] {
        let kind = joints[i].kind;
        let s = oxc[i].act_motion(&s_motion(kind));
        let sd = ov[i].cross(&s);
        // J as `frame_jacobian` computes it (the same numbers), then J̇.
        let (lin, ang) = column(kind, &oxc[i], &pose, convention);
        let jd = match convention {
            FrameConvention::World => sd,
            _ => {
                let jd = Motion::new(sd.w, sd.v + sd.w.cross(&p) + s.w.cross(&pd));
                match convention {
                    FrameConvention::Local => {
                        // The world-aligned column, ω × it, then Rᵀ.
                        let (wl, wa) = column(kind, &oxc[i], &pose, FrameConvention::WorldAligned);
                        Motion::new(r.tr_mul(&(jd.w - vf.w.cross(&wa))), r.tr_mul(&(jd.v - vf.w.cross(&wl))))
                    }
                    _ => jd,
                }
            }
        };
        write_column(columns, i - 1, &lin, &ang);
        write_column(columns_dot, i - 1, &jd.v, &jd.w);
    }
    (jacobian, jacobian_dot)
}
