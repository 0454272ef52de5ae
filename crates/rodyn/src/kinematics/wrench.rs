//! A wrench applied at a frame, as the external force on the frame's body that
//! [`rnea_with_forces`](crate::algorithms::rnea_with_forces) takes (`fext[b]`: body b's frame).
//! With ᵇT_f the frame's placement in its body, the wrench in the frame's own coordinates
//! (moment about the frame origin, frame axes) w_f maps to ᵇX_f* w_f; a world-aligned wrench is
//! first rotated into the frame's axes (w_f = Rᵀ w), a world one moved from the world origin
//! (w_f = ᶠX_0* w, from the frame's pose).

use super::convention::FrameConvention;
use super::data::KinematicsData;
use super::forward::frame_pass;
use crate::model::Model;
use crate::spatial::Force;

/// The wrench `wrench` applied at frame `f` — `wrench.f` the force (N), `wrench.n` the moment
/// (N·m) about the frame origin (world-aligned: world axes; local: frame axes) or, in world
/// coordinates, about the world origin — as `(b, force)`: the spatial force on body `b` in body b's
/// frame, to add to `fext[b]` of [`rnea_with_forces`](crate::algorithms::rnea_with_forces). Then
/// τ = rnea − J_fᵀ (f, n) (J_f the frame Jacobian in the same convention). `None` for a frame on the
/// fixed base, where a wrench moves no joint. The world-aligned and world conventions need the
/// frame's pose at `q`; the local one does not read `q`.
///
/// # Panics
/// If `kd` was not made for `model`; if `f` is not a frame of `model`; on a `q` shorter than nv.
pub fn wrench_at_frame(
    model: &Model,
    kd: &mut KinematicsData,
    q: &[f64],
    f: usize,
    wrench: &Force,
    convention: FrameConvention,
) -> Option<(usize, Force)> {
    let frame = &model.frames()[f];
    let body = frame.parent?;
    let local = match convention {
        FrameConvention::Local => *wrench,
        FrameConvention::WorldAligned => {
            let r = frame_pass::<false, false>(model, kd, q, &[], &[], f).rot;
            Force::new(r.tr_mul(&wrench.n), r.tr_mul(&wrench.f))
        }
        FrameConvention::World => frame_pass::<false, false>(model, kd, q, &[], &[], f).act_inv_force(wrench),
    };
    Some((body, frame.placement.act_force(&local)))
}
