//! The velocity of a frame: its body's spatial velocity from one pass along the frame's path,
//! v_i = v_λ + S_i q̇_i (world coordinates), then expressed at the frame (see the module docs).

use super::convention::FrameConvention;
use super::data::KinematicsData;
use super::forward::frame_pass;
use crate::model::Model;
use crate::spatial::Motion;

/// The velocity J(q) q̇ of frame `f` in convention `convention`: `w` the angular velocity (rad/s),
/// `v` the velocity (m/s) of the frame origin (world-aligned: world axes; local: frame axes) or,
/// in world coordinates, of the body point passing through the world origin.
///
/// # Panics
/// If `kd` was not made for `model`; if `f` is not a frame of `model`; on inputs shorter than nv.
pub fn frame_velocity(
    model: &Model,
    kd: &mut KinematicsData,
    q: &[f64],
    qd: &[f64],
    f: usize,
    convention: FrameConvention,
) -> Motion {
    let pose = frame_pass::<true, false>(model, kd, q, qd, &[], f);
    let v = kd.ov[model.frame_table().canonical[f].slot];
    let at_origin = || Motion::new(v.w, v.v + v.w.cross(&pose.trans));
    match convention {
        FrameConvention::World => v,
        FrameConvention::WorldAligned => at_origin(),
        FrameConvention::Local => {
            let m = at_origin();
            Motion::new(pose.rot.tr_mul(&m.w), pose.rot.tr_mul(&m.v))
        }
    }
}
