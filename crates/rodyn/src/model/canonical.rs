//! The canonical joint frames: the model's tree rewritten so that **every joint moves along or
//! about the z axis** of its own frame, built once by [`Model::new`](crate::Model::new) and read
//! by every algorithm of [`crate::algorithms`].
//!
//! For joint i with unit axis a_i, [`canonical_frame`] picks a rotation Q_i with Q_i e_z = a_i
//! (a signed permutation, exact, for ±x, ±y, ±z axes) and the algorithms work in the *canonical*
//! body frame B'_i = B_i · Q_i. Then
//!
//! * the motion of the joint is Rz(q) or Tz(q), so S_i = (e_z, 0) or (0, e_z): every product
//!   with S is a column or row selection, and the joint transform is
//!   placement'_i · Rz(q_i) (two columns change);
//! * placement'_i = Q_λᵀ · placement_i · Q_i (λ = parent; Q = 1 for the base), and the body
//!   inertia is rotated into B'_i.
//!
//! Joint-space quantities (τ, M, q̈, C, g, energies) do not depend on the choice of body frames,
//! so the outputs are those of the model; only body-frame inputs (external forces) are rotated
//! on the way in.
//!
//! Slots: slot 0 is the fixed base, the joint of model index k is slot k + 1.

use super::{Joint, JointType};
use crate::inertia::Inertia;
use crate::spatial::{SpatialInertia, Transform};
use nalgebra::{Matrix3, Vector3};

/// A joint in canonical form (see the module documentation).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CanonicalJoint {
    /// Slot of the parent body (0: the base).
    pub parent: usize,
    /// Revolute about z or prismatic along z (of the canonical joint frame).
    pub kind: JointType,
    /// Canonical joint frame in the canonical parent frame, at q = 0.
    pub placement: Transform,
    /// Body inertia in the canonical body frame.
    pub inertia: SpatialInertia,
    /// Q: the canonical body frame's axes in the model's body frame.
    pub frame: Matrix3<f64>,
}

/// Everything the O(n) algorithms read from the robot: the canonical joints and the tree's
/// sparsity, per slot.
#[derive(Clone, Debug)]
pub(crate) struct CanonicalTree {
    /// Slot 0 = base (identity, no inertia), slots 1..=nv = joints.
    pub joints: Vec<CanonicalJoint>,
    /// The subtree of slot i (i included, ascending) is
    /// `subtree[subtree_start[i]..subtree_start[i + 1]]` (CSR layout).
    pub subtree: Vec<usize>,
    /// Start of each slot's subtree in `subtree`; nv + 2 entries.
    pub subtree_start: Vec<usize>,
    /// The entries (r, c) of M and C (0-based joint indices) that are zero for every q: joints
    /// on different branches (neither is an ancestor of the other). Empty for a serial chain.
    pub branch_zeros: Vec<(usize, usize)>,
}

/// A rotation Q with Q e_z = `axis` (unit): exact signed permutations for the coordinate axes.
pub(crate) fn canonical_frame(axis: &Vector3<f64>) -> Matrix3<f64> {
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let cols = if *axis == z {
        [x, y, z]
    } else if *axis == -z {
        [x, -y, -z]
    } else if *axis == x {
        [y, z, x]
    } else if *axis == -x {
        [z, y, -x]
    } else if *axis == y {
        [z, x, y]
    } else if *axis == -y {
        [x, z, -y]
    } else {
        // Any unit vector orthogonal to the axis, then the right-handed third one.
        let helper = if axis.x.abs() <= axis.y.abs() && axis.x.abs() <= axis.z.abs() {
            x
        } else if axis.y.abs() <= axis.z.abs() {
            y
        } else {
            z
        };
        let e1 = helper.cross(axis).normalize();
        let e2 = axis.cross(&e1);
        [e1, e2, *axis]
    };
    Matrix3::from_columns(&cols)
}

impl CanonicalTree {
    /// The canonical form of a checked tree (parents before children, unit axes).
    pub(crate) fn new(joints: &[Joint], bodies: &[Inertia]) -> CanonicalTree {
        let n = joints.len();
        let mut slots = Vec::with_capacity(n + 1);
        slots.push(CanonicalJoint {
            parent: 0,
            kind: JointType::Revolute,
            placement: Transform::identity(),
            inertia: SpatialInertia::zero(),
            frame: Matrix3::identity(),
        });
        for (k, (j, b)) in joints.iter().zip(bodies).enumerate() {
            let parent = j.parent.map_or(0, |p| p + 1);
            debug_assert!(parent <= k);
            let q = canonical_frame(&j.axis);
            let qp = slots[parent].frame;
            let placement = Transform::new(qp.tr_mul(&(j.placement.rot * q)), qp.tr_mul(&j.placement.trans));
            let inertia = SpatialInertia::from_mass_com(b.mass, q.tr_mul(&b.com), q.transpose() * b.inertia * q);
            slots.push(CanonicalJoint {
                parent,
                kind: j.kind,
                placement,
                inertia,
                frame: q,
            });
        }
        let count = n + 1;
        let mut subtree = Vec::new();
        let mut subtree_start = vec![0; count + 1];
        for (i, start) in subtree_start.iter_mut().enumerate().take(count) {
            *start = subtree.len();
            for k in i.max(1)..count {
                // k is in the subtree of i if i is on its path to the base.
                let mut b = k;
                while b > i {
                    b = slots[b].parent;
                }
                if b == i {
                    subtree.push(k);
                }
            }
        }
        subtree_start[count] = subtree.len();
        // Joint k is an ancestor of joint j (or j itself): slot k + 1 is in the subtree of slot j + 1.
        let in_subtree = |k: usize, j: usize| subtree[subtree_start[k + 1]..subtree_start[k + 2]].contains(&(j + 1));
        let branch_zeros = (0..n)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .filter(|&(r, c)| !in_subtree(r, c) && !in_subtree(c, r))
            .collect();
        CanonicalTree {
            joints: slots,
            subtree,
            subtree_start,
            branch_zeros,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_frame_is_a_rotation_taking_z_to_the_axis() {
        let axes = [
            Vector3::x(),
            -Vector3::x(),
            Vector3::y(),
            -Vector3::y(),
            Vector3::z(),
            -Vector3::z(),
            Vector3::new(0.3, -0.4, 0.5).normalize(),
            Vector3::new(-0.9, 0.1, 0.05).normalize(),
        ];
        for a in axes {
            let q = canonical_frame(&a);
            assert!((q * Vector3::z() - a).norm() < 1e-15, "{a:?}");
            assert!((q.transpose() * q - Matrix3::identity()).norm() < 1e-15, "{a:?}");
            assert!((q.determinant() - 1.0).abs() < 1e-15, "{a:?}");
        }
    }
}
