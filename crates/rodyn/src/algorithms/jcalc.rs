//! The joint calculation (spatial_v2's `jcalc`) of the canonical joints (see
//! [`crate::model`]): the pose of a body in its parent at q, and the products with the motion
//! subspace S = (e_z, 0) (revolute) or (0, e_z) (prismatic), each a column or row selection.

use crate::model::{CanonicalJoint, JointType};
use crate::spatial::{Force, Motion, Transform};
use nalgebra::Vector3;

/// ^λT_i(q): the pose of body i in its parent, placement · Rz(q) or placement · Tz(q), given
/// q and (for a revolute joint) its sine and cosine.
#[inline(always)]
pub(crate) fn pose_in_parent(j: &CanonicalJoint, q: f64, sin_q: f64, cos_q: f64) -> Transform {
    match j.kind {
        JointType::Revolute => j.placement.then_rot_z(cos_q, sin_q),
        JointType::Prismatic => j.placement.then_trans_z(q),
    }
}

/// `m += S s`: adds the joint motion of rate s.
#[inline(always)]
pub(crate) fn add_s_times(kind: JointType, m: &mut Motion, s: f64) {
    match kind {
        JointType::Revolute => m.w.z += s,
        JointType::Prismatic => m.v.z += s,
    }
}

/// `m × (S s)`: the spatial cross product with the joint motion of rate s.
#[inline(always)]
pub(crate) fn cross_s_times(kind: JointType, m: &Motion, s: f64) -> Motion {
    match kind {
        JointType::Revolute => m.cross_rz(s),
        JointType::Prismatic => m.cross_pz(s),
    }
}

/// `Sᵀ f`: the component of a force along the joint (a torque or a force).
#[inline(always)]
pub(crate) fn s_tr_mul(kind: JointType, f: &Force) -> f64 {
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
