//! Joint transforms (Featherstone's `jcalc`) and motion subspaces of the canonical joints.

use crate::data::CanonicalJoint;
use crate::model::JointType;
use crate::spatial::{Force, Motion, Transform};
use nalgebra::Vector3;

/// ^λT_i(q): the pose of body i in its parent, placement · Rz(q) or placement · Tz(q), given
/// q and (for a revolute joint) its sine and cosine.
#[inline(always)]
pub(crate) fn joint_transform(j: &CanonicalJoint, q: f64, sin_q: f64, cos_q: f64) -> Transform {
    match j.kind {
        JointType::Revolute => j.placement.then_rot_z(cos_q, sin_q),
        JointType::Prismatic => j.placement.then_trans_z(q),
    }
}

/// `m + S s`: adds the joint motion of rate s (S = (e_z, 0) or (0, e_z)).
#[inline(always)]
pub(crate) fn add_s(kind: JointType, m: &mut Motion, s: f64) {
    match kind {
        JointType::Revolute => m.w.z += s,
        JointType::Prismatic => m.v.z += s,
    }
}

/// `m × (S s)`.
#[inline(always)]
pub(crate) fn cross_s(kind: JointType, m: &Motion, s: f64) -> Motion {
    match kind {
        JointType::Revolute => m.cross_rz(s),
        JointType::Prismatic => m.cross_pz(s),
    }
}

/// `Sᵀ f`: the component of a force along the joint.
#[inline(always)]
pub(crate) fn s_dot(kind: JointType, f: &Force) -> f64 {
    match kind {
        JointType::Revolute => f.n.z,
        JointType::Prismatic => f.f.z,
    }
}

/// S as a motion vector.
#[inline(always)]
pub(crate) fn s_motion(kind: JointType) -> Motion {
    match kind {
        JointType::Revolute => Motion::new(Vector3::z(), Vector3::zeros()),
        JointType::Prismatic => Motion::new(Vector3::zeros(), Vector3::z()),
    }
}
