//! The CRBA's plan: what the composite rigid-body algorithm ([`crba`](crate::algorithms::crba))
//! reads from the robot beyond the canonical tree — its own body frames, the body inertias in
//! them, the terms of the leaf bodies and the order of its backward pass.
//!
//! **Why with the model** (speed): all of it depends on the robot alone, and building it — a
//! decomposition of every joint transform into elementary factors, the harmonics of the leaf
//! terms — is work a CRBA call would otherwise redo every time. Made once by
//! [`Model::new`](super::Model::new), it is shared by every workspace and thread, and a CRBA
//! call only reads it. No other algorithm reads it.

use super::canonical::{CanonicalJoint, CanonicalTree};
use super::joint::{elementary_pose, s_motion, JointType};
use crate::spatial::{CompositeInertia, ElementaryTransform, Force, SpatialInertia, Transform, ZScrew};
use nalgebra::{Matrix3, Vector3};

/// The CRBA's precomputed part (see the module documentation), per slot (slot 0: the base).
#[derive(Clone, Debug)]
pub(crate) struct CrbaPlan {
    /// ^λT_i at q = 0 between the CRBA's body frames, as elementary factors. The CRBA's frame of
    /// body i is its canonical frame turned about and shifted along its z axis (so S_i is
    /// unchanged) such that the transform to the child with the largest subtree has no leading z
    /// screw: T(a, b, 0) · Rx(α) · Rz(θ) — a Denavit–Hartenberg-like chain.
    pub steps: Vec<ElementaryTransform>,
    /// The body inertia in the CRBA's frame of the body.
    pub composite: Vec<CompositeInertia>,
    /// For a leaf body whose parent is not a root body, its inertia and its CRBA column in the
    /// parent's frame as functions of the joint coordinate (see [`LeafTerms`]).
    pub leaf_terms: Vec<Option<LeafTerms>>,
    /// Is the slot the last child of its parent in slot order, the first of its siblings the
    /// backward pass (n … 1) reaches? (The pass sets the parent's sums there, then adds.)
    pub first_backward: Vec<bool>,
}

impl CrbaPlan {
    /// The plan of the canonical tree `tree`.
    pub(crate) fn new(tree: &CanonicalTree) -> CrbaPlan {
        let slots = &tree.joints;
        let count = slots.len();
        let size: Vec<usize> = (0..count).map(|i| tree.subtree(i).len()).collect();
        // Slots visited backwards: the first child of each parent met is its last child.
        let mut seen = vec![false; count];
        let mut first_backward = vec![false; count];
        for k in (1..count).rev() {
            let p = slots[k].parent;
            first_backward[k] = !seen[p];
            seen[p] = true;
        }
        let (steps, inertia) = crba_frames(slots, &size);
        // A leaf whose parent is not a root body (root bodies' children take another path).
        let leaf_terms = (0..count)
            .map(|k| {
                let leaf = k > 0 && size[k] == 1 && slots[k].parent != 0 && slots[slots[k].parent].parent != 0;
                leaf.then(|| {
                    LeafTerms::new(&CanonicalJoint {
                        placement: elementary_pose(slots[k].kind, &steps[k], 0.0, 0.0, 1.0).to_transform(),
                        inertia: inertia[k],
                        ..slots[k]
                    })
                })
            })
            .collect();
        CrbaPlan {
            composite: inertia.iter().map(CompositeInertia::from).collect(),
            steps,
            leaf_terms,
            first_backward,
        }
    }
}

/// A leaf body's inertia ^λX_i* I_i ^iX_λ and column ^λX_i* I_i S_i in its parent's frame λ,
/// which depend on q_i only through ^λX_i = placement · Rz(q_i) or placement · Tz(q_i):
/// revolute, with (c, s) = (cos q, sin q) and (c₂, s₂) = (cos 2q, sin 2q),
/// `y[0] + c y[1] + s y[2] + c₂ y[3] + s₂ y[4]` and `f[0] + c f[1] + s f[2]`; prismatic
/// `y[0] + q y[1] + q² y[2]` and `f[0] + q f[1]` (the other terms zero). Exact: the transform
/// is linear in the inertia and the force, and Rz(q) acts on them through these harmonics.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LeafTerms {
    pub y: [CompositeInertia; 5],
    pub f: [Force; 3],
}

impl LeafTerms {
    /// The terms of a leaf body with canonical joint `j`.
    fn new(j: &CanonicalJoint) -> LeafTerms {
        let body = &j.inertia;
        let s = s_motion(j.kind);
        let column = body.mul_motion(&s);
        let place = &j.placement;
        match j.kind {
            JointType::Revolute => {
                // Rz(q) applied to the body's (m, h, I) and to the column: the parts that stay,
                // turn with q and turn with 2q (h, n, f: (x, y) by q; I: (I_xz, I_yz) by q,
                // ((I_xx − I_yy)/2, I_xy) by 2q).
                let (h, i) = (body.h, body.i);
                let a = 0.5 * (i[(0, 0)] + i[(1, 1)]);
                let d = 0.5 * (i[(0, 0)] - i[(1, 1)]);
                let part = |mass: f64, h: Vector3<f64>, i: Matrix3<f64>| SpatialInertia { mass, h, i };
                let sym = |xx: f64, yy: f64, zz: f64, xy: f64, xz: f64, yz: f64| {
                    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
                };
                let y = [
                    part(
                        body.mass,
                        Vector3::new(0.0, 0.0, h.z),
                        sym(a, a, i[(2, 2)], 0.0, 0.0, 0.0),
                    ),
                    part(
                        0.0,
                        Vector3::new(h.x, h.y, 0.0),
                        sym(0.0, 0.0, 0.0, 0.0, i[(0, 2)], i[(1, 2)]),
                    ),
                    part(
                        0.0,
                        Vector3::new(-h.y, h.x, 0.0),
                        sym(0.0, 0.0, 0.0, 0.0, -i[(1, 2)], i[(0, 2)]),
                    ),
                    part(0.0, Vector3::zeros(), sym(d, -d, 0.0, i[(0, 1)], 0.0, 0.0)),
                    part(0.0, Vector3::zeros(), sym(-i[(0, 1)], i[(0, 1)], 0.0, d, 0.0, 0.0)),
                ];
                let z = |v: Vector3<f64>| Vector3::new(0.0, 0.0, v.z);
                let xy = |v: Vector3<f64>| Vector3::new(v.x, v.y, 0.0);
                let turned = |v: Vector3<f64>| Vector3::new(-v.y, v.x, 0.0);
                let (n, f) = (column.n, column.f);
                let f = [
                    Force::new(z(n), z(f)),
                    Force::new(xy(n), xy(f)),
                    Force::new(turned(n), turned(f)),
                ];
                LeafTerms {
                    y: y.map(|y| CompositeInertia::from(&y.transformed(place))),
                    f: f.map(|f| place.act_force(&f)),
                }
            }
            JointType::Prismatic => {
                // Quadratic in q: from the values at q = 0, 1, −1.
                let at = |q: f64| CompositeInertia::from(&body.transformed(&place.then_trans_z(q)));
                let (y0, y1, ym) = (at(0.0), at(1.0), at(-1.0));
                let odd = (y1 + ym * -1.0) * 0.5;
                let even = (y1 + ym) * 0.5 + y0 * -1.0;
                let fat = |q: f64| place.then_trans_z(q).act_force(&column);
                let zero = CompositeInertia::default();
                LeafTerms {
                    y: [y0, odd, even, zero, zero],
                    f: [fat(0.0), fat(1.0) - fat(0.0), Force::zero()],
                }
            }
        }
    }

    /// The leaf's inertia and column in its parent's frame at (q, sin q, cos q).
    #[inline(always)]
    pub(crate) fn at(&self, kind: JointType, q: f64, sin_q: f64, cos_q: f64) -> (CompositeInertia, Force) {
        let (y, f) = (&self.y, &self.f);
        match kind {
            JointType::Revolute => {
                let c2 = (cos_q - sin_q) * (cos_q + sin_q);
                let s2 = 2.0 * sin_q * cos_q;
                (
                    y[0] + y[1] * cos_q + y[2] * sin_q + y[3] * c2 + y[4] * s2,
                    f[0] + f[1] * cos_q + f[2] * sin_q,
                )
            }
            JointType::Prismatic => (y[0] + y[1] * q + y[2] * (q * q), f[0] + f[1] * q),
        }
    }
}

/// The CRBA's body frames (see [`CrbaPlan::steps`]): per slot, the transform from the
/// parent's frame as elementary factors and the body inertia in the body's frame.
fn crba_frames(slots: &[CanonicalJoint], size: &[usize]) -> (Vec<ElementaryTransform>, Vec<SpatialInertia>) {
    let count = slots.len();
    let mut children = vec![Vec::new(); count];
    for k in 1..count {
        children[slots[k].parent].push(k);
    }
    // The frame of body k is its canonical frame · offset[k].
    let mut offset = vec![ZScrew::IDENTITY; count];
    let mut steps = vec![ElementaryTransform::decompose(&Transform::identity()).1; count];
    // Children come after their parents: a backward sweep meets a body after all its children.
    for p in (0..count).rev() {
        let Some(&main) = children[p].iter().max_by_key(|&&k| (size[k], std::cmp::Reverse(k))) else {
            continue;
        };
        let (pre, rest) = ElementaryTransform::decompose(&slots[main].placement.compose(&offset[main].to_transform()));
        // The base's frame stays the model's.
        if p == 0 {
            steps[main] = rest.with_pre(pre);
        } else {
            offset[p] = pre;
            steps[main] = rest;
        }
        let from_p = offset[p].to_transform().inverse();
        for &k in children[p].iter().filter(|&&k| k != main) {
            let x = from_p.compose(&slots[k].placement).compose(&offset[k].to_transform());
            let (pre, rest) = ElementaryTransform::decompose(&x);
            steps[k] = rest.with_pre(pre);
        }
    }
    let inertia = slots
        .iter()
        .zip(&offset)
        .map(|(j, o)| j.inertia.transformed(&o.to_transform().inverse()))
        .collect();
    (steps, inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_terms_are_the_transformed_inertia_and_column() {
        let inertia = SpatialInertia::from_mass_com(
            1.7,
            Vector3::new(0.05, -0.12, 0.21),
            Matrix3::new(0.21, 0.013, -0.02, 0.013, 0.17, 0.031, -0.02, 0.031, 0.09),
        );
        let placement = Transform::from_xyz_rpy([0.1, -0.3, 0.25], [0.3, 1.2, -0.7]);
        for kind in [JointType::Revolute, JointType::Prismatic] {
            let j = CanonicalJoint {
                parent: 1,
                kind,
                placement,
                inertia,
                frame: Matrix3::identity(),
            };
            let terms = LeafTerms::new(&j);
            for q in [0.0, 0.37, -2.9, 1.0, 3.1] {
                let x = j.pose_in_parent(q, q.sin(), q.cos());
                let (y, f) = terms.at(kind, q, q.sin(), q.cos());
                let (y, want) = (y.to_spatial(), inertia.transformed(&x));
                let close = |a: f64, b: f64| (a - b).abs() < 1e-14;
                assert!(
                    close(y.mass, want.mass) && (y.h - want.h).norm() < 1e-14,
                    "{kind:?} {q}"
                );
                assert!((y.i - want.i).norm() < 1e-14, "{kind:?} {q}: {:?} vs {:?}", y.i, want.i);
                let want = x.act_force(&inertia.mul_motion(&s_motion(kind)));
                assert!(
                    (f.n - want.n).norm() < 1e-14 && (f.f - want.f).norm() < 1e-14,
                    "{kind:?} {q}"
                );
            }
        }
    }
}
