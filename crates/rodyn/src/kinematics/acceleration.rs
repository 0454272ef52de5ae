//! The classical acceleration of a frame. One pass along the frame's path gives its body's spatial
//! acceleration (world coordinates, gravity not included),
//! a_i = a_λ + S_i q̈_i + v_i × S_i q̇_i, and then the acceleration of the frame origin p is
//! p̈ = a.v + a.w × p + ω × ṗ, with ṗ = v.v + ω × p (ω = v.w).

use super::convention::FrameConvention;
use super::data::KinematicsData;
use super::forward::frame_pass;
use crate::model::Model;
use crate::spatial::Motion;

/// The classical acceleration of frame `f` at (q, q̇, q̈): `w` the angular acceleration ω̇ (rad/s²),
/// `v` the acceleration p̈ of the frame origin (m/s²; world-aligned: world axes; local: frame axes),
/// or, in world coordinates, the acceleration of the body point passing through the world origin.
/// Gravity is not included. World-aligned, it equals J̇ q̇ + J q̈ ([`frame_jacobian_dot`](super::frame_jacobian_dot)).
///
/// # Panics
/// If `kd` was not made for `model`; if `f` is not a frame of `model`; on inputs shorter than nv.
pub fn frame_acceleration(
    model: &Model,
    kd: &mut KinematicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f: usize,
    convention: FrameConvention,
) -> Motion {
    let pose = frame_pass::<true, true>(model, kd, q, qd, qdd, f);
    let slot = model.frame_table().canonical[f].slot;
    let (v, a) = (kd.ov[slot], kd.oa[slot]);
    let p = match convention {
        FrameConvention::World => nalgebra::Vector3::zeros(),
        _ => pose.trans,
    };
    let pd = v.v + v.w.cross(&p);
    let classical = Motion::new(a.w, a.v + a.w.cross(&p) + v.w.cross(&pd));
    match convention {
        FrameConvention::Local => Motion::new(pose.rot.tr_mul(&classical.w), pose.rot.tr_mul(&classical.v)),
        _ => classical,
    }
}
