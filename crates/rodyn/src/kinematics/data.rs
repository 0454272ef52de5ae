//! The workspace of the kinematics functions.

use crate::data::ModelTag;
use crate::model::Model;
use crate::spatial::{Motion, Transform};
use nalgebra::DMatrix;

/// Preallocated outputs and per-body buffers of [`crate::kinematics`], for one [`Model`].
///
/// Like [`Data`](crate::Data), it belongs to the model it was made from (or a clone of it): every
/// function checks that first and panics otherwise.
#[derive(Clone, Debug)]
pub struct KinematicsData {
    /// The frame Jacobian J(q), 6 × nv, rows (vx, vy, vz, wx, wy, wz): [`frame_jacobian`](super::frame_jacobian),
    /// [`frame_jacobian_dot`](super::frame_jacobian_dot).
    pub jacobian: DMatrix<f64>,
    /// Its time derivative J̇(q, q̇), 6 × nv, same rows (1/s times J's units):
    /// [`frame_jacobian_dot`](super::frame_jacobian_dot).
    pub jacobian_dot: DMatrix<f64>,

    nv: usize,
    model: ModelTag,
    /// sin q_k and cos q_k, per joint ([`forward_kinematics`](super::forward_kinematics)) or per
    /// joint of the path to a frame, in path order (the frame functions).
    pub(crate) sin: Vec<f64>,
    pub(crate) cos: Vec<f64>,
    /// The angles of the joints on the path to a frame, when they are not q's first ones.
    pub(crate) qpath: Vec<f64>,
    /// World poses of the canonical body frames, per slot (slot 0: the base).
    pub(crate) oxc: Vec<Transform>,
    /// World spatial velocities and accelerations (world coordinates), per slot.
    pub(crate) ov: Vec<Motion>,
    pub(crate) oa: Vec<Motion>,
    /// The slots from the base (excluded) to a body, in `path[..path_len]`, outward.
    pub(crate) path: Vec<usize>,
    pub(crate) path_len: usize,
    /// World poses of the model's body frames and of the frames.
    pub(crate) body_poses: Vec<Transform>,
    pub(crate) frame_poses: Vec<Transform>,
}

impl KinematicsData {
    /// The workspace of `model`: allocates every buffer the kinematics functions use.
    pub fn new(model: &Model) -> KinematicsData {
        let n = model.nv();
        let base_frames = model.frames().iter().map(|f| match f.parent {
            None => f.placement,
            Some(_) => Transform::identity(),
        });
        KinematicsData {
            jacobian: DMatrix::zeros(6, n),
            jacobian_dot: DMatrix::zeros(6, n),
            nv: n,
            model: ModelTag::of(model),
            sin: vec![0.0; n],
            cos: vec![0.0; n],
            qpath: vec![0.0; n],
            oxc: vec![Transform::identity(); n + 1],
            ov: vec![Motion::zero(); n + 1],
            oa: vec![Motion::zero(); n + 1],
            path: vec![0; n],
            path_len: 0,
            body_poses: vec![Transform::identity(); n],
            frame_poses: base_frames.collect(),
        }
    }

    /// Number of degrees of freedom of its model.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Is this the workspace of `model` (made from it or from a clone of it)?
    #[inline(always)]
    pub fn is_for(&self, model: &Model) -> bool {
        self.model.matches(model)
    }

    /// The world pose of body `i` (the body frame of joint i, see [`crate::model`]) computed by the
    /// last [`forward_kinematics`](super::forward_kinematics) (identity before any).
    pub fn body_pose(&self, i: usize) -> &Transform {
        &self.body_poses[i]
    }

    /// The world poses of all bodies ([`KinematicsData::body_pose`]).
    pub fn body_poses(&self) -> &[Transform] {
        &self.body_poses
    }

    /// The world pose of frame `f` computed by the last [`forward_kinematics`](super::forward_kinematics),
    /// or by the last of [`frame_jacobian`](super::frame_jacobian), [`frame_jacobian_dot`](super::frame_jacobian_dot),
    /// [`frame_velocity`](super::frame_velocity) and [`frame_acceleration`](super::frame_acceleration)
    /// called on frame `f` (they compute the poses along that frame's path only).
    pub fn frame_pose(&self, f: usize) -> &Transform {
        &self.frame_poses[f]
    }

    /// The world poses of all frames ([`KinematicsData::frame_pose`]), in [`Model::frames`] order.
    pub fn frame_poses(&self) -> &[Transform] {
        &self.frame_poses
    }

    /// Panics unless this is the workspace of `model`.
    #[inline(always)]
    pub(crate) fn check_model(&self, model: &Model) {
        self.model.check(model, "KinematicsData");
    }
}
