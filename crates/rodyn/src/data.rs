//! The workspace of the dynamics algorithms ([`crate::algorithms`]).
//!
//! [`Data::new`] allocates every buffer once; afterwards no algorithm allocates. A `Data` belongs
//! to the [`Model`] it was made from (like Pinocchio's `pinocchio::Data`): pass that model and
//! that data together.
//!
//! ## Canonical joint frames
//!
//! `Data::new` also precomputes, from the model, a description of the tree in which **every
//! joint moves along or about the z axis** of its own frame. For joint i with unit axis a_i it
//! picks a rotation Q_i with Q_i e_z = a_i (a signed permutation, exact, for ±x, ±y, ±z axes) and
//! works in the *canonical* body frame B'_i = B_i · Q_i. Then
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

use crate::model::{JointType, Model};
use crate::spatial::{ArticulatedInertia, Force, Motion, SpatialInertia, Transform};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A joint in canonical form (see the module documentation), with slot 0 as the fixed base:
/// the joint of model index k is slot k + 1.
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

/// Preallocated outputs and per-body buffers of the dynamics algorithms.
///
/// Public outputs: each algorithm writes its result into one of these and returns a reference
/// to it. Vectors have length nv, matrices are nv × nv.
#[derive(Clone, Debug)]
pub struct Data {
    /// Joint torques/forces: [`rnea`](crate::algorithms::rnea), [`rnea_with_forces`](crate::algorithms::rnea_with_forces).
    pub tau: DVector<f64>,
    /// Joint accelerations: [`aba`](crate::algorithms::aba), [`forward_dynamics_cholesky`](crate::algorithms::forward_dynamics_cholesky).
    pub qdd: DVector<f64>,
    /// Joint-space mass matrix M(q), both triangles: [`crba`](crate::algorithms::crba).
    pub m: DMatrix<f64>,
    /// Generalized gravity g(q): [`gravity`](crate::algorithms::gravity).
    pub g: DVector<f64>,
    /// Nonlinear effects C(q, q̇) q̇ + g(q): [`nonlinear_effects`](crate::algorithms::nonlinear_effects).
    pub nle: DVector<f64>,
    /// Coriolis matrix C(q, q̇): [`coriolis_matrix`](crate::algorithms::coriolis_matrix).
    pub coriolis: DMatrix<f64>,
    /// M(q)⁻¹: [`mass_matrix_inverse`](crate::algorithms::mass_matrix_inverse).
    pub minv: DMatrix<f64>,

    pub(crate) nv: usize,
    /// The entries (r, c) of M and C that are zero for every q: joints on different branches
    /// (neither is an ancestor of the other). Empty for a serial chain.
    pub(crate) branch_zeros: Vec<(usize, usize)>,
    /// Slot 0 = base (unused), slots 1..=nv = joints.
    pub(crate) joints: Vec<CanonicalJoint>,
    /// The subtree of slot i (i included, ascending) is
    /// `subtree[subtree_start[i]..subtree_start[i + 1]]` (CSR layout).
    pub(crate) subtree: Vec<usize>,
    pub(crate) subtree_start: Vec<usize>,
    /// sin q_k and cos q_k, per joint (0-based).
    pub(crate) sin: Vec<f64>,
    pub(crate) cos: Vec<f64>,
    /// Joint transforms ^λT_i (body i in its parent), per slot.
    pub(crate) x: Vec<Transform>,
    /// Body poses in the base frame ⁰T_i, per slot.
    pub(crate) ox: Vec<Transform>,
    /// Body velocities and accelerations (body frame), per slot.
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    /// Body forces (body frame), per slot.
    pub(crate) f: Vec<Force>,
    /// CRBA: the force columns I^c_k S_k of the mass matrix, per slot, in the current frame.
    pub(crate) fcol: Vec<Force>,
    /// CRBA: S_rᵀ I^c_r S_r − S_rᵀ I_r S_r of the root bodies r, per slot.
    pub(crate) m_root: Vec<f64>,
    /// Composite rigid-body inertias, per slot.
    pub(crate) ic: Vec<SpatialInertia>,
    /// ABA: articulated inertias, bias forces, U = I^A S, 1/D, u = τ − Sᵀ p^A, c = v × S q̇.
    pub(crate) ia: Vec<ArticulatedInertia>,
    pub(crate) pa: Vec<Force>,
    pub(crate) u_col: Vec<Force>,
    pub(crate) d_inv: Vec<f64>,
    pub(crate) u: Vec<f64>,
    pub(crate) c: Vec<Motion>,
    /// Coriolis matrix: world-frame S, Ṡ, the Coriolis/centrifugal 6×6 blocks B.
    pub(crate) os: Vec<Motion>,
    pub(crate) ods: Vec<Motion>,
    pub(crate) ob: Vec<crate::algorithms::coriolis::CoriolisBlock>,
    /// LTDL factor of M (Featherstone's tree-sparse factorization), in the lower triangle.
    pub(crate) ldl: DMatrix<f64>,
}

impl Data {
    /// The workspace of `model`: allocates every buffer the algorithms use.
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        let mut joints = Vec::with_capacity(n + 1);
        let base = CanonicalJoint {
            parent: 0,
            kind: JointType::Revolute,
            placement: Transform::identity(),
            inertia: SpatialInertia::zero(),
            frame: Matrix3::identity(),
        };
        joints.push(base);
        for (k, (j, b)) in model.joints().iter().zip(model.bodies()).enumerate() {
            let parent = j.parent.map_or(0, |p| p + 1);
            debug_assert!(parent <= k);
            let q = canonical_frame(&j.axis);
            let qp = joints[parent].frame;
            let placement = Transform::new(qp.tr_mul(&(j.placement.rot * q)), qp.tr_mul(&j.placement.trans));
            let body = crate::inertia::Inertia::new(b.mass, q.tr_mul(&b.com), q.transpose() * b.inertia * q);
            joints.push(CanonicalJoint {
                parent,
                kind: j.kind,
                placement,
                inertia: SpatialInertia::from_inertia(&body),
                frame: q,
            });
        }
        let slots = n + 1;
        let mut subtree = Vec::new();
        let mut subtree_start = vec![0; slots + 1];
        for (i, start) in subtree_start.iter_mut().enumerate().take(slots) {
            *start = subtree.len();
            for k in i.max(1)..slots {
                // k is in the subtree of i if i is on its path to the base.
                let mut b = k;
                while b > i {
                    b = joints[b].parent;
                }
                if b == i {
                    subtree.push(k);
                }
            }
        }
        subtree_start[slots] = subtree.len();
        Data {
            tau: DVector::zeros(n),
            qdd: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
            nle: DVector::zeros(n),
            coriolis: DMatrix::zeros(n, n),
            minv: DMatrix::zeros(n, n),
            nv: n,
            branch_zeros: (0..n)
                .flat_map(|r| (0..n).map(move |c| (r, c)))
                .filter(|&(r, c)| !model.is_ancestor(r, c) && !model.is_ancestor(c, r))
                .collect(),
            joints,
            subtree,
            subtree_start,
            fcol: vec![Force::zero(); slots],
            m_root: vec![0.0; slots],
            sin: vec![0.0; n],
            cos: vec![0.0; n],
            x: vec![Transform::identity(); slots],
            ox: vec![Transform::identity(); slots],
            v: vec![Motion::zero(); slots],
            a: vec![Motion::zero(); slots],
            f: vec![Force::zero(); slots],
            ic: vec![SpatialInertia::zero(); slots],
            ia: vec![ArticulatedInertia::zero(); slots],
            pa: vec![Force::zero(); slots],
            u_col: vec![Force::zero(); slots],
            d_inv: vec![0.0; slots],
            u: vec![0.0; slots],
            c: vec![Motion::zero(); slots],
            os: vec![Motion::zero(); slots],
            ods: vec![Motion::zero(); slots],
            ob: vec![Default::default(); slots],
            ldl: DMatrix::zeros(n, n),
        }
    }

    /// Number of degrees of freedom of the model this workspace was made for.
    pub fn nv(&self) -> usize {
        self.nv
    }
}
