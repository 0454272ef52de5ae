//! The canonical joint frames: the model's tree rewritten so that **every joint moves along or
//! about the z axis** of its own frame, built once by [`Model::new`](super::Model::new) and read
//! by every algorithm.
//!
//! For joint i with unit axis a_i, [`canonical_frame`] picks a rotation Q_i with Q_i e_z = a_i
//! (a signed permutation, exact, for ±x, ±y, ±z axes) and the algorithms work in the *canonical*
//! body frame B'_i = B_i · Q_i. Then
//!
//! * the motion of the joint is Rz(q) or Tz(q), so S_i = (e_z, 0) or (0, e_z): every product
//!   with S is a column or row selection, and the joint transform is
//!   placement'_i · Rz(q_i) (two columns change) — the joint calculation of `model/joint.rs`;
//! * placement'_i = Q_λᵀ · placement_i · Q_i (λ = parent; Q = 1 for the base), and the body
//!   inertia is rotated into B'_i.
//!
//! Joint-space quantities (τ, M, q̈, C, g, energies) do not depend on the choice of body frames,
//! so the outputs are those of the model; only body-frame inputs (external forces) are rotated
//! on the way in.
//!
//! Slots: slot 0 is the fixed base, the joint of model index k is slot k + 1.

use super::joint::{joint_pose, Joint, JointType};
use crate::inertia::Inertia;
use crate::spatial::{Force, SpatialInertia, Transform};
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

impl CanonicalJoint {
    /// ^λT_i(q): the pose of the body in its parent, placement · Rz(q) or placement · Tz(q),
    /// given q and (for a revolute joint) its sine and cosine.
    #[inline(always)]
    pub(crate) fn pose_in_parent(&self, q: f64, sin_q: f64, cos_q: f64) -> Transform {
        joint_pose(self.kind, &self.placement, q, sin_q, cos_q)
    }

    /// A spatial force given in the model's body frame (an external force on the body), in the
    /// canonical body frame: rotated by Qᵀ (same origin).
    #[inline(always)]
    pub(crate) fn force_from_model_frame(&self, f: &Force) -> Force {
        Force::new(self.frame.tr_mul(&f.n), self.frame.tr_mul(&f.f))
    }
}

/// What the O(n) algorithms read from the robot: the canonical joints and the tree's sparsity,
/// per slot (the CRBA reads its own precomputation besides, `CrbaPlan` in `model/crba_plan.rs`).
#[derive(Clone, Debug)]
pub(crate) struct CanonicalTree {
    /// Slot 0 = base (identity, no inertia), slots 1..=nv = joints.
    pub joints: Vec<CanonicalJoint>,
    /// Slot indices into which `subtree_range` points: for a depth-first order (every subtree a
    /// contiguous run of slots, as the URDF and DH loaders produce) simply 0..=nv, so the
    /// layout takes O(n) memory; otherwise each slot's subtree listed in turn (CSR).
    pub subtree: Vec<usize>,
    /// The subtree of slot i (i included, ascending) is `subtree[subtree_range[i].0..subtree_range[i].1]`.
    pub subtree_range: Vec<(usize, usize)>,
    /// The entries of M and C that are zero for every q are those of joints on different branches
    /// (neither an ancestor of the other). For a depth-first order they are the listed runs
    /// `a..b` of consecutive entries of the column-major nv × nv matrix (see [`zero_runs`]) —
    /// none for a serial chain — so clearing them is a few short fills. `None` for other orders:
    /// the whole matrix is cleared.
    pub zero_runs: Option<Vec<(usize, usize)>>,
    /// 1 + the model index of the last revolute joint (0 if none): the joints whose sines and
    /// cosines an algorithm may read are all before it (prismatic joints at the end, a
    /// gripper's fingers, need none).
    pub trig_len: usize,
    /// The ancestors of every slot (see [`Ancestors`]).
    pub ancestors: Ancestors,
}

/// The ancestors of every slot, nearest first, in one buffer (each list is the parent followed
/// by the parent's list; O(Σ depth) entries): the loops over ancestors (M⁻¹, the derivatives)
/// read independent indices instead of chasing parents.
#[derive(Clone, Debug)]
pub(crate) struct Ancestors {
    list: Vec<usize>,
    /// The ancestors of slot i are `list[start[i]..start[i + 1]]`.
    start: Vec<usize>,
}

impl Ancestors {
    /// The lists of the slots `joints` (slot 0: the base; parents before children).
    fn new(joints: &[CanonicalJoint]) -> Ancestors {
        let mut list = Vec::new();
        let mut start = vec![0; joints.len() + 1];
        for (i, j) in joints.iter().enumerate().skip(1) {
            let p = j.parent;
            if p != 0 {
                list.push(p);
                list.extend_from_within(start[p]..start[p + 1]);
            }
            start[i + 1] = list.len();
        }
        Ancestors { list, start }
    }

    /// The ancestors of slot i (joints, not the base), nearest first.
    #[inline(always)]
    pub(crate) fn of(&self, i: usize) -> &[usize] {
        &self.list[self.start[i]..self.start[i + 1]]
    }
}

impl CanonicalTree {
    /// The slots of the subtree of slot `i` (i included, ascending).
    #[inline(always)]
    pub(crate) fn subtree(&self, i: usize) -> &[usize] {
        let (start, end) = self.subtree_range[i];
        &self.subtree[start..end]
    }

    /// The subtree of slot `i` as a run of consecutive slots (i included), if the order is
    /// depth-first (every subtree a run); `None` otherwise (then see [`Self::subtree`]).
    #[inline(always)]
    pub(crate) fn subtree_run(&self, i: usize) -> Option<std::ops::Range<usize>> {
        let (start, end) = self.subtree_range[i];
        self.zero_runs.is_some().then_some(start..end)
    }

    /// Has slot `i` no children?
    #[inline(always)]
    pub(crate) fn is_leaf(&self, i: usize) -> bool {
        let (start, end) = self.subtree_range[i];
        end - start == 1
    }

    /// Sets to zero the entries of the nv × nv matrix `m` (M or C) of joints on different branches.
    #[inline]
    pub(crate) fn clear_branch_zeros(&self, m: &mut nalgebra::DMatrix<f64>) {
        match &self.zero_runs {
            Some(runs) => {
                let ms = m.as_mut_slice();
                for &(a, b) in runs {
                    ms[a..b].fill(0.0);
                }
            }
            None => m.fill(0.0),
        }
    }
}

/// The entries between branches of a depth-first order, given per row r (0-based, only rows that
/// have any) as `(r, c0)`: the columns `c0..n` of row r and their transposes, as runs of the
/// column-major n × n slice — column r from row c0 (contiguous), then each column c's rows r < c
/// with c0(r) ≤ c, grouped into runs of consecutive rows.
fn zero_runs(rows: &[(usize, usize)], n: usize) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = rows.iter().map(|&(r, c0)| (r * n + c0, (r + 1) * n)).collect();
    if rows.is_empty() {
        return runs;
    }
    for c in 0..n {
        let mut open: Option<(usize, usize)> = None;
        for &(r, c0) in rows.iter().take_while(|&&(r, _)| r < c) {
            let at = c * n + r;
            match open {
                Some((a, b)) if b == at && c0 <= c => open = Some((a, b + 1)),
                _ => {
                    if let Some(run) = open.take() {
                        runs.push(run);
                    }
                    if c0 <= c {
                        open = Some((at, at + 1));
                    }
                }
            }
        }
        runs.extend(open);
    }
    runs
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
        // Subtree sizes, children before parents (parents come first in the order).
        let mut size = vec![1usize; count];
        for k in (1..count).rev() {
            size[slots[k].parent] += size[k];
        }
        // Depth-first (pre-order) iff each slot's parent is on the path from the base to the
        // slot before it: walk that path as a stack.
        let depth_first = {
            let mut path = vec![0usize];
            (1..count).all(|k| {
                while path.last().is_some_and(|&top| top != slots[k].parent) {
                    path.pop();
                }
                path.push(k);
                path.len() > 1
            })
        };
        let (subtree, subtree_range, zero_runs) = if depth_first {
            let ranges = (0..count).map(|i| (i, i + size[i])).collect();
            // Row r (slot r + 1): the joints after its subtree are on other branches.
            let rows: Vec<(usize, usize)> = (1..count)
                .map(|i| (i - 1, i + size[i] - 1))
                .filter(|&(_, c0)| c0 < n)
                .collect();
            ((0..count).collect(), ranges, Some(zero_runs(&rows, n)))
        } else {
            let mut subtree = Vec::new();
            let mut ranges = Vec::with_capacity(count);
            for i in 0..count {
                let start = subtree.len();
                for k in i..count {
                    // k is in the subtree of i if i is on its path to the base.
                    let mut b = k;
                    while b > i {
                        b = slots[b].parent;
                    }
                    if b == i {
                        subtree.push(k);
                    }
                }
                ranges.push((start, subtree.len()));
            }
            (subtree, ranges, None)
        };
        let trig_len = slots[1..]
            .iter()
            .rposition(|j| j.kind == JointType::Revolute)
            .map_or(0, |k| k + 1);
        CanonicalTree {
            trig_len,
            ancestors: Ancestors::new(&slots),
            joints: slots,
            subtree,
            subtree_range,
            zero_runs,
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

    /// A tree with the given parents (joint indices), unit bodies and z axes.
    fn tree_of(parents: &[Option<usize>]) -> CanonicalTree {
        let joints: Vec<Joint> = parents
            .iter()
            .enumerate()
            .map(|(k, &p)| Joint::revolute(format!("j{k}"), p, Transform::identity(), Vector3::z()))
            .collect();
        let bodies = vec![Inertia::point(1.0, Vector3::x()); parents.len()];
        CanonicalTree::new(&joints, &bodies)
    }

    #[test]
    fn subtrees_and_branch_zeros_match_the_parent_walk_in_any_order() {
        // Depth-first (a chain, a branched tree) and not depth-first ([None, None, Some(0)]: the
        // subtree of joint 0 is {0, 2}, not a contiguous run).
        let cases: [(&[Option<usize>], bool); 5] = [
            (&[None, Some(0), Some(1), Some(2)], true),
            (&[None, Some(0), Some(1), Some(0), Some(3), None], true),
            (&[None, None, Some(0)], false),
            (&[None, Some(0), Some(0), Some(1), Some(2), Some(1)], false), // subtree of 1: {1, 3, 5}
            (&[], true),
        ];
        for (parents, depth_first) in cases {
            let n = parents.len();
            let tree = tree_of(parents);
            // Is joint k on the path from the base to joint j (k = j included)?
            let ancestor = |k: usize, j: usize| {
                let mut b = Some(j);
                while let Some(i) = b {
                    if i == k {
                        return true;
                    }
                    b = parents[i];
                }
                false
            };
            for i in 0..n {
                let expected: Vec<usize> = (0..n).filter(|&j| ancestor(i, j)).map(|j| j + 1).collect();
                assert_eq!(tree.subtree(i + 1), &expected[..], "{parents:?}: subtree of joint {i}");
            }
            let mut m = nalgebra::DMatrix::from_element(n, n, 1.0);
            tree.clear_branch_zeros(&mut m);
            for r in 0..n {
                for c in 0..n {
                    let related = ancestor(r, c) || ancestor(c, r);
                    // The whole matrix is cleared when the order is not depth-first.
                    assert_eq!(
                        m[(r, c)] == 1.0,
                        related && depth_first,
                        "{parents:?}: entry ({r}, {c})"
                    );
                }
            }
            assert_eq!(tree.zero_runs.is_some(), depth_first, "{parents:?}");
        }
    }
}
