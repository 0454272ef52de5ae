//! Joints: what a joint is ([`JointType`], [`Joint`]) and the joint calculation (spatial_v2's
//! `jcalc`) of the canonical joints the algorithms run on (see `model/canonical.rs`): every
//! canonical joint moves about (revolute) or along (prismatic) the z axis of its frame, so its
//! motion subspace is S = (e_z, 0) or (0, e_z) and every product with S is a column or row
//! selection; the pose of a body in its parent is placement · Rz(q) or placement · Tz(q).
//!
//! A new joint kind is a new [`JointType`] variant and one arm in each function below (and in
//! the canonical form, `model/canonical.rs`); the algorithms call these functions only.

use crate::spatial::{CompositeInertia, ElementaryAt, ElementaryTransform, Force, Motion, Transform};
use nalgebra::Vector3;

/// What a joint does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Rotary: q is an angle (rad), τ a torque (N·m).
    Revolute,
    /// Linear: q is a displacement (m), τ a force (N).
    Prismatic,
}

impl JointType {
    /// "revolute" or "prismatic".
    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Prismatic => "prismatic",
        }
    }
}

/// A one-degree-of-freedom joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name (unique in a model loaded from a file).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointType,
    /// Unit vector, in the joint frame.
    pub axis: Vector3<f64>,
    /// Index of the parent body, `None` for the fixed base.
    pub parent: Option<usize>,
    /// Pose of the joint frame in the parent body frame at q = 0.
    pub placement: Transform,
    /// Position limits (rad or m), when the model gives them.
    pub limits: Option<(f64, f64)>,
    /// A URDF `continuous` joint: a revolute joint without limits (one coordinate, the angle).
    pub continuous: bool,
    /// The joint this one mimics in the URDF; rodyn (like Pinocchio) treats it as independent.
    pub mimic: Option<String>,
    /// Viscous damping b (N·m·s/rad revolute, N·s/m prismatic; finite, ≥ 0; default 0): the
    /// simulation applies τ_b = −b q̇ (URDF `<dynamics damping>`, DH `damping`).
    pub damping: f64,
    /// Coulomb friction c (N·m or N; finite, ≥ 0; default 0): the simulation applies
    /// τ_c = −c sign(q̇) (URDF `<dynamics friction>`, DH `friction`).
    pub friction: f64,
    /// Effort limit e (N·m or N; finite, ≥ 0), when the model gives one (URDF `<limit effort>`,
    /// DH `effort`): the largest |τ| the actuator delivers; the simulation saturates τ at ±e on
    /// request.
    pub effort: Option<f64>,
    /// Velocity limit (rad/s or m/s; finite, ≥ 0), when the model gives one (URDF
    /// `<limit velocity>`); recorded and shown, not enforced.
    pub velocity: Option<f64>,
}

impl Joint {
    /// A revolute joint about `axis` (joint frame; normalised by [`Model::new`](super::Model::new)) mounted at
    /// `placement` on body `parent` (`None`: the base), without limits.
    pub fn revolute(name: impl Into<String>, parent: Option<usize>, placement: Transform, axis: Vector3<f64>) -> Joint {
        Joint::of_kind(JointType::Revolute, name, parent, placement, axis)
    }

    /// A prismatic joint along `axis` (joint frame; normalised by [`Model::new`](super::Model::new)) mounted at
    /// `placement` on body `parent` (`None`: the base), without limits.
    pub fn prismatic(
        name: impl Into<String>,
        parent: Option<usize>,
        placement: Transform,
        axis: Vector3<f64>,
    ) -> Joint {
        Joint::of_kind(JointType::Prismatic, name, parent, placement, axis)
    }

    fn of_kind(
        kind: JointType,
        name: impl Into<String>,
        parent: Option<usize>,
        placement: Transform,
        axis: Vector3<f64>,
    ) -> Joint {
        Joint {
            name: name.into(),
            kind,
            axis,
            parent,
            placement,
            limits: None,
            continuous: false,
            mimic: None,
            damping: 0.0,
            friction: 0.0,
            effort: None,
            velocity: None,
        }
    }

    /// The same joint with viscous damping b (N·m·s/rad or N·s/m) and Coulomb friction c (N·m
    /// or N), both finite and ≥ 0 (checked by [`Model::new`](super::Model::new)).
    pub fn with_dynamics(mut self, damping: f64, friction: f64) -> Joint {
        self.damping = damping;
        self.friction = friction;
        self
    }

    /// The same joint with an effort limit (N·m or N, finite, ≥ 0; checked by [`Model::new`](super::Model::new)).
    pub fn with_effort(mut self, effort: f64) -> Joint {
        self.effort = Some(effort);
        self
    }

    /// The same joint with a velocity limit (rad/s or m/s, finite, ≥ 0; checked by [`Model::new`](super::Model::new)).
    pub fn with_velocity(mut self, velocity: f64) -> Joint {
        self.velocity = Some(velocity);
        self
    }

    /// The same joint with position limits `lower ≤ q ≤ upper` (rad or m).
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Joint {
        self.limits = Some((lower, upper));
        self
    }

    /// The same joint marked as a URDF `continuous` joint: a revolute joint without limits.
    pub fn with_continuous(mut self) -> Joint {
        self.continuous = true;
        self.limits = None;
        self
    }

    /// The same joint recorded as mimicking joint `of` in the URDF (treated as independent).
    pub fn with_mimic(mut self, of: impl Into<String>) -> Joint {
        self.mimic = Some(of.into());
        self
    }

    /// The motion of the joint, as a pose of the moved frame in the joint frame.
    pub fn motion(&self, q: f64) -> Transform {
        match self.kind {
            JointType::Revolute => Transform::rotation(&self.axis, q),
            JointType::Prismatic => Transform::new(nalgebra::Matrix3::identity(), self.axis * q),
        }
    }
}

// The joint calculation of the canonical joints: products with S and the joint transform.

/// ^λT_i(q): the pose of a canonical body in its parent, `placement` · Rz(q) (revolute) or
/// `placement` · Tz(q) (prismatic), given q and (for a revolute joint) its sine and cosine.
#[inline(always)]
pub(crate) fn joint_pose(kind: JointType, placement: &Transform, q: f64, sin_q: f64, cos_q: f64) -> Transform {
    match kind {
        JointType::Revolute => placement.then_rot_z(cos_q, sin_q),
        JointType::Prismatic => placement.then_trans_z(q),
    }
}

/// ^λT_i(q) in elementary factors: `x` followed by Rz(q) (revolute) or Tz(q) (prismatic).
#[inline(always)]
pub(crate) fn elementary_pose(
    kind: JointType,
    x: &ElementaryTransform,
    q: f64,
    sin_q: f64,
    cos_q: f64,
) -> ElementaryAt<'_> {
    match kind {
        JointType::Revolute => x.then_rot_z(cos_q, sin_q),
        JointType::Prismatic => x.then_trans_z(q),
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

/// `I S`: the column of a (composite) inertia along the joint.
#[inline(always)]
pub(crate) fn inertia_times_s(kind: JointType, y: &CompositeInertia) -> Force {
    match kind {
        JointType::Revolute => y.times_rot_z(),
        JointType::Prismatic => y.times_trans_z(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::SpatialInertia;
    use nalgebra::Matrix3;

    #[test]
    fn joint_constructors_set_every_field() {
        let p = Transform::translation(0.1, 0.2, 0.3);
        let j = Joint::revolute("a", Some(2), p, Vector3::y()).with_limits(-1.0, 2.0);
        assert_eq!(
            j,
            Joint {
                name: "a".into(),
                kind: JointType::Revolute,
                axis: Vector3::y(),
                parent: Some(2),
                placement: p,
                limits: Some((-1.0, 2.0)),
                continuous: false,
                mimic: None,
                damping: 0.0,
                friction: 0.0,
                effort: None,
                velocity: None,
            }
        );
        let d = j.clone().with_dynamics(0.5, 1.5).with_effort(20.0).with_velocity(3.0);
        assert_eq!(
            (d.damping, d.friction, d.effort, d.velocity),
            (0.5, 1.5, Some(20.0), Some(3.0))
        );
        let c = j.clone().with_continuous().with_mimic("b");
        assert!(c.continuous && c.limits.is_none());
        assert_eq!(c.mimic.as_deref(), Some("b"));
        let s = Joint::prismatic("s", None, p, Vector3::x());
        assert_eq!((s.kind, s.limits, s.continuous), (JointType::Prismatic, None, false));
    }

    #[test]
    fn joint_calculation_matches_the_dense_definitions() {
        let placement = Transform::from_xyz_rpy([0.1, -0.3, 0.25], [0.3, 1.2, -0.7]);
        let y = SpatialInertia::from_mass_com(
            1.7,
            Vector3::new(0.05, -0.12, 0.21),
            Matrix3::new(0.21, 0.013, -0.02, 0.013, 0.17, 0.031, -0.02, 0.031, 0.09),
        );
        let m = Motion::new(Vector3::new(0.3, -0.8, 0.5), Vector3::new(-1.1, 0.4, 0.9));
        let f = Force::new(Vector3::new(0.7, 0.2, -1.3), Vector3::new(2.0, -0.6, 0.4));
        for kind in [JointType::Revolute, JointType::Prismatic] {
            // S from the model-frame joint about (along) z: d/dq of its motion at q = 0.
            let joint = Joint::of_kind(kind, "j", None, Transform::identity(), Vector3::z());
            let s = s_motion(kind);
            let h = 1e-7;
            let (plus, minus) = (joint.motion(h), joint.motion(-h));
            let v = (plus.trans - minus.trans) / (2.0 * h);
            let w = (plus.rot - minus.rot) / (2.0 * h);
            assert!((v - s.v).norm() < 1e-9 && (Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]) - s.w).norm() < 1e-9);
            for q in [0.0, 0.37, -2.9] {
                let want = placement.compose(&joint.motion(q));
                let got = joint_pose(kind, &placement, q, q.sin(), q.cos());
                assert!((got.rot - want.rot).norm() < 1e-15 && (got.trans - want.trans).norm() < 1e-15);
                let (pre, rest) = ElementaryTransform::decompose(&placement);
                let got = elementary_pose(kind, &rest.with_pre(pre), q, q.sin(), q.cos()).to_transform();
                assert!((got.rot - want.rot).norm() < 1e-14 && (got.trans - want.trans).norm() < 1e-14);
            }
            let mut added = m;
            add_s_times(kind, &mut added, 0.4);
            assert_eq!(added, m + s * 0.4);
            let crossed = cross_s_times(kind, &m, 0.4);
            let want = m.cross(&(s * 0.4));
            assert!((crossed.w - want.w).norm() < 1e-15 && (crossed.v - want.v).norm() < 1e-15);
            assert_eq!(s_tr_mul(kind, &f), s.dot(&f));
            let (got, want) = (inertia_times_s(kind, &CompositeInertia::from(&y)), y.mul_motion(&s));
            assert!((got.n - want.n).norm() < 1e-15 && (got.f - want.f).norm() < 1e-15);
        }
    }
}
