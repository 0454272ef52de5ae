//! The Lagrange–Euler formulation, in the lecture's notation.
//!
//! For link i with homogeneous transform ⁰T_i (base ← link i) and pseudo-inertia
//! J_i = ∫ ʳr ʳrᵀ dm (see [`crate::Inertia::pseudo_inertia`]):
//!
//! * U_ij = ∂⁰T_i/∂q_j = ⁰T_{j−1} Q_j ʲ⁻¹T_i when joint j moves link i, else 0;
//! * U_ijk = ∂U_ij/∂q_k;
//! * D_ic = Σ_j Tr(U_jc J_j U_jiᵀ)                  (inertia term)
//! * h_icd = Σ_j Tr(U_jcd J_j U_jiᵀ)                (Coriolis and centrifugal term)
//! * C_i = Σ_j −m_j g U_ji r̄_j                      (gravity term)
//! * τ_i = Σ_c D_ic q̈_c + Σ_c Σ_d h_icd q̇_c q̇_d + C_i.
//!
//! "⁰T_{j−1}" is the frame in which joint j moves (its joint frame) and Q_j its constant
//! derivative operator (rotary about the unit axis a: [â 0; 0 0], â the cross-product matrix;
//! linear along a: [0 a; 0 0]); for the lecture's DH joints a = z, so Q_j has Q₀₁ = −1,
//! Q₁₀ = 1 (rotary) or Q₂₃ = 1 (linear). The sums over j run over the links that joint
//! i (and c, d) move: for a chain j ≥ max(i, c, d); for a tree, the links downstream of all of
//! them. A term whose joint does not move the link is zero and is skipped.
//!
//! ## What is computed literally and what is reused
//!
//! The terms are the lecture's, but the products are shared rather than recomputed per term;
//! every reuse below is an identity, so the numbers are the lecture's up to rounding (the tests
//! compare them with the literal forms, the closed-form two-link arm and Pinocchio):
//!
//! * **Poses**, [`kinematics`]: ⁰T_i = ⁰T_{λ(i)} · placement_i · motion_i(q_i) (λ: parent), each
//!   built once from its parent's instead of as the product A_1 ⋯ A_i.
//! * **U_ij**: with Δ_j = ⁰T_{j−1} Q_j (⁰T_{j−1})⁻¹ (the derivative operator of joint j in base
//!   coordinates, one per joint), U_ij = Δ_j ⁰T_i, which equals ⁰T_{j−1} Q_j ʲ⁻¹T_i because
//!   ⁰T_{j−1} ʲ⁻¹T_i = ⁰T_i. The products U_ij J_i are stored once and shared by D and h.
//! * **D**, [`inertia_term`]: the lecture's sum D_ic = Σ_j Tr(U_jc J_j U_jiᵀ) term by term, each
//!   trace evaluated as Σ_kl (U_jc)_kl (U_ji J_j)_kl (J_j symmetric); the lower triangle is
//!   computed and mirrored (D is symmetric).
//! * **h**, [`coriolis_centrifugal_term`]: *not* as Σ_c Σ_d h_icd q̇_c q̇_d. With
//!   U_jcd = Δ_a Δ_b ⁰T_j (a the one of c, d nearer the base, b the other), the velocity-weighted
//!   sum A_j = Σ_c Σ_d U_jcd q̇_c q̇_d (= ⁰T̈_j at q̈ = 0) is B_j ⁰T_j with the recursion
//!   B_j = B_λ + q̇_j (2 Ω_λ + q̇_j Δ_j) Δ_j, Ω_j = Ω_λ + q̇_j Δ_j, and then
//!   h_i = Σ_j Tr(A_j J_j U_jiᵀ): O(n²) traces instead of the O(n⁴) of the triple sum.
//! * **C**, [`gravity_term`]: the lecture's sum C_i = Σ_j −m_j g U_ji r̄_j term by term.
//! * **τ**, [`inverse_dynamics`]: τ_i = Σ_c D_ic q̈_c + h_i + C_i.
//! * **K, P**, [`kinetic_energy`], [`potential_energy`]: the lecture's formulas, with
//!   ⁰Ṫ_i = Σ_a U_ia q̇_a.
//!
//! Both readings of h are there: [`LeData::h_icd`] sums the lecture's h_icd = Σ_j Tr(U_jcd J_j U_jiᵀ)
//! term by term (from the shared products), and the fully literal forms recompute every factor
//! from link transforms, for display and as a check: [`LeData::u_ij_literal`]
//! (U_ij = ⁰T_{j−1} Q_j ʲ⁻¹T_i), [`LeData::u_ijk_literal`] (U_ijk = ⁰T_{a−1} Q_a ᵃ⁻¹T_{b−1} Q_b ᵇ⁻¹T_i)
//! and [`LeData::h_icd_literal`]. The tests check h_i = Σ_cd h_icd q̇_c q̇_d for both, and the
//! literal U's against the shared ones and against finite differences, on random trees.
//!
//! Index order: every n × n buffer is row-major by (link, joint): `u[i * n + j]` is U_ij (link
//! i, joint j), `moves[i * n + j]` whether joint j moves link i.
//!
//! The code is generic over the scalar ([`Real`]): `f64` gives numbers, a symbolic type gives
//! closed-form expressions from the same lines.

// Index loops on purpose: the code keeps the lecture's subscripts (i, j, c, d).
#![allow(clippy::needless_range_loop)]

use crate::model::{JointType, Model};
use crate::scalar::Real;
use nalgebra::{DMatrix, DVector, Matrix4, Vector4};

/// The reusable workspace of the Lagrange–Euler engine: the model's constants converted to the
/// scalar `S`, and every intermediate of one evaluation. Nothing is allocated per call.
#[derive(Clone, Debug)]
pub struct LeData<S: Real = f64> {
    n: usize,
    parent: Vec<Option<usize>>,
    /// `moves[i * n + j]`: joint j is on the path from the base to link i (j = i included).
    moves: Vec<bool>,
    /// Pose of joint frame j in its parent link's frame (q = 0), 4×4.
    placement: Vec<Matrix4<S>>,
    kind: Vec<JointType>,
    axis: Vec<[f64; 3]>,
    /// Q_j, the joint's derivative operator in its own frame.
    q_op: Vec<Matrix4<S>>,
    /// J_i, pseudo-inertia of link i in its frame.
    pub pseudo_inertia: Vec<Matrix4<S>>,
    /// m_i.
    pub mass: Vec<S>,
    /// r̄_i, centre of mass of link i in its frame (homogeneous).
    pub rbar: Vec<Vector4<S>>,
    /// g = (gx, gy, gz, 0), base frame.
    pub g: Vector4<S>,

    /// ⁰T_i.
    pub t: Vec<Matrix4<S>>,
    /// The joint positions of the last [`kinematics`] call (for the literal forms).
    q: Vec<S>,
    /// Δ_j = ⁰T_{j−1} Q_j (⁰T_{j−1})⁻¹.
    pub delta: Vec<Matrix4<S>>,
    /// U_ij at `u[i * n + j]` (zero where joint j does not move link i).
    pub u: Vec<Matrix4<S>>,
    /// U_ij J_i at `uj[i * n + j]`, shared by D and h.
    uj: Vec<Matrix4<S>>,
    /// Σ_c U_ic q̇_c = ⁰Ṫ_i, and Ω_i = Σ_c Δ_c q̇_c (so ⁰Ṫ_i = Ω_i ⁰T_i).
    omega: Vec<Matrix4<S>>,
    /// A_i = Σ_c Σ_d U_icd q̇_c q̇_d (= ⁰T̈_i at q̈ = 0), as B_i with A_i = B_i ⁰T_i.
    b: Vec<Matrix4<S>>,
    /// D (n×n), symmetric.
    pub d: DMatrix<S>,
    /// h_i = Σ_c Σ_d h_icd q̇_c q̇_d.
    pub h: DVector<S>,
    /// C_i (the lecture's gravity term).
    pub c: DVector<S>,
    /// τ.
    pub tau: DVector<S>,
}

/// tr(A Bᵀ) = Σ_kl A_kl B_kl.
#[inline]
fn trace_abt<S: Real>(a: &Matrix4<S>, b: &Matrix4<S>) -> S {
    let mut s = S::zero();
    for (x, y) in a.iter().zip(b.iter()) {
        s += x.clone() * y.clone();
    }
    s
}

/// Σ cᵢ xᵢ, skipping zero coefficients and not multiplying by ±1 (keeps symbolic output clean).
fn combine<S: Real>(terms: &[(f64, &S)]) -> S {
    let mut acc: Option<S> = None;
    for &(c, x) in terms {
        if c == 0.0 {
            continue;
        }
        let term = if c == 1.0 {
            x.clone()
        } else if c == -1.0 {
            -x.clone()
        } else {
            S::from_f64(c) * x.clone()
        };
        acc = Some(match acc {
            None => term,
            Some(a) => a + term,
        });
    }
    acc.unwrap_or_else(S::zero)
}

fn to_s<S: Real>(m: &nalgebra::Matrix4<f64>) -> Matrix4<S> {
    Matrix4::from_fn(|r, c| S::from_f64(m[(r, c)]))
}

/// The homogeneous transform of a joint's motion by q: a rotation about or a translation
/// along the unit axis a. Rotation by Rodrigues: R = cos q 1 + sin q â + (1 − cos q) a aᵀ.
fn joint_motion<S: Real>(kind: JointType, a: &[f64; 3], q: &S) -> Matrix4<S> {
    let mut m = Matrix4::<S>::identity();
    match kind {
        JointType::Revolute => {
            let (s, c) = (q.sin(), q.cos());
            let vers = S::one() - c.clone();
            // â (cross-product matrix) entries.
            let hat = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
            for r in 0..3 {
                for k in 0..3 {
                    let delta = if r == k { 1.0 } else { 0.0 };
                    // cos δ_rk + sin â_rk + (1 − cos) a_r a_k, with exact axis-aligned terms.
                    let outer = a[r] * a[k];
                    m[(r, k)] = if delta == 1.0 && outer == 1.0 {
                        S::one()
                    } else {
                        combine(&[(delta, &c), (hat[r][k], &s), (outer, &vers)])
                    };
                }
            }
        }
        JointType::Prismatic => {
            for r in 0..3 {
                m[(r, 3)] = combine(&[(a[r], q)]);
            }
        }
    }
    m
}

/// Inverse of a rigid homogeneous transform: [Rᵀ, −Rᵀp; 0, 1].
fn rigid_inverse<S: Real>(t: &Matrix4<S>) -> Matrix4<S> {
    let mut inv = Matrix4::<S>::identity();
    for r in 0..3 {
        for c in 0..3 {
            inv[(r, c)] = t[(c, r)].clone();
        }
    }
    for r in 0..3 {
        let mut s = S::zero();
        for k in 0..3 {
            s -= t[(k, r)].clone() * t[(k, 3)].clone();
        }
        inv[(r, 3)] = s;
    }
    inv
}

/// The model's constants as the engine uses them, in the scalar `S`: what [`LeData::new`] converts
/// from the [`Model`], or what a caller gives [`LeData::with_parameters`] instead (e.g. symbolic
/// link transforms and masses). Frames and units as in the [`Model`].
#[derive(Clone, Debug)]
pub struct LeParameters<S: Real> {
    /// Pose of joint frame j in its parent body's frame (q = 0), 4×4 homogeneous.
    pub placement: Vec<Matrix4<S>>,
    /// J_i, pseudo-inertia of body i in its frame, kg·m², kg·m, kg.
    pub pseudo_inertia: Vec<Matrix4<S>>,
    /// m_i, kg.
    pub mass: Vec<S>,
    /// r̄_i, centre of mass of body i in its frame (homogeneous), m.
    pub rbar: Vec<Vector4<S>>,
    /// g = (gx, gy, gz, 0), base frame, m/s².
    pub g: Vector4<S>,
}

impl<S: Real> LeParameters<S> {
    /// The model's own numbers, converted with [`Real::from_f64`].
    pub fn from_model(model: &Model) -> Self {
        let bodies = model.bodies();
        let g = model.gravity();
        LeParameters {
            placement: model
                .joints()
                .iter()
                .map(|j| to_s(&j.placement.to_homogeneous()))
                .collect(),
            pseudo_inertia: bodies.iter().map(|b| to_s(&b.pseudo_inertia())).collect(),
            mass: bodies.iter().map(|b| S::from_f64(b.mass)).collect(),
            rbar: bodies
                .iter()
                .map(|b| {
                    Vector4::new(
                        S::from_f64(b.com[0]),
                        S::from_f64(b.com[1]),
                        S::from_f64(b.com[2]),
                        S::one(),
                    )
                })
                .collect(),
            g: Vector4::new(S::from_f64(g[0]), S::from_f64(g[1]), S::from_f64(g[2]), S::zero()),
        }
    }
}

impl<S: Real> LeData<S> {
    /// The workspace for `model`: converts the model's constants to `S`.
    pub fn new(model: &Model) -> Self {
        Self::with_parameters(model, LeParameters::from_model(model))
    }

    /// The workspace for `model`'s tree and joints (parents, types, axes) with the constants
    /// `params` instead of the model's numbers. Panics if `params` does not have one entry per joint.
    pub fn with_parameters(model: &Model, params: LeParameters<S>) -> Self {
        let n = model.nv();
        assert!(
            params.placement.len() == n
                && params.pseudo_inertia.len() == n
                && params.mass.len() == n
                && params.rbar.len() == n,
            "LeParameters must have one entry per joint"
        );
        let mut moves = vec![false; n * n];
        for j in 0..n {
            for i in 0..n {
                moves[i * n + j] = model.is_ancestor(j, i);
            }
        }
        let joints = model.joints();
        let q_op = joints
            .iter()
            .map(|jt| {
                let a = jt.axis;
                let mut q = nalgebra::Matrix4::<f64>::zeros();
                match jt.kind {
                    JointType::Revolute => {
                        q[(0, 1)] = -a[2];
                        q[(0, 2)] = a[1];
                        q[(1, 0)] = a[2];
                        q[(1, 2)] = -a[0];
                        q[(2, 0)] = -a[1];
                        q[(2, 1)] = a[0];
                    }
                    JointType::Prismatic => {
                        q[(0, 3)] = a[0];
                        q[(1, 3)] = a[1];
                        q[(2, 3)] = a[2];
                    }
                }
                to_s(&q)
            })
            .collect();
        let z4 = Matrix4::<S>::zeros();
        LeData {
            n,
            parent: joints.iter().map(|j| j.parent).collect(),
            moves,
            placement: params.placement,
            kind: joints.iter().map(|j| j.kind).collect(),
            axis: joints.iter().map(|j| [j.axis[0], j.axis[1], j.axis[2]]).collect(),
            q_op,
            pseudo_inertia: params.pseudo_inertia,
            mass: params.mass,
            rbar: params.rbar,
            g: params.g,
            t: vec![z4.clone(); n],
            q: vec![S::zero(); n],
            delta: vec![z4.clone(); n],
            u: vec![z4.clone(); n * n],
            uj: vec![z4.clone(); n * n],
            omega: vec![z4.clone(); n],
            b: vec![z4; n],
            d: DMatrix::zeros(n, n),
            h: DVector::zeros(n),
            c: DVector::zeros(n),
            tau: DVector::zeros(n),
        }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Does joint j move link i (j on the path from the base to i)?
    #[inline]
    pub fn moves(&self, j: usize, i: usize) -> bool {
        self.moves[i * self.n + j]
    }

    /// U_ij = ∂⁰T_i/∂q_j (after [`kinematics`]).
    pub fn u_ij(&self, i: usize, j: usize) -> &Matrix4<S> {
        &self.u[i * self.n + j]
    }

    /// ʲ⁻¹T_i, for joint j on the path to link i: the pose of link i in joint j's frame, as the
    /// lecture writes it, the product of the link transforms along the path,
    /// motion_j(q_j) · A_{k₁} ⋯ A_i with A_k = placement_k · motion_k(q_k) (after [`kinematics`]).
    fn chain(&self, j: usize, i: usize) -> Matrix4<S> {
        let mut t = Matrix4::<S>::identity();
        let mut k = i;
        while k != j {
            t = &self.placement[k] * self.motion(k) * t;
            k = self.parent[k].expect("chain: joint j must be on the path to link i");
        }
        self.motion(j) * t
    }

    /// The motion of joint k by q_k: a rotation about or a translation along its axis.
    fn motion(&self, k: usize) -> Matrix4<S> {
        joint_motion(self.kind[k], &self.axis[k], &self.q[k])
    }

    /// ⁰T_{k−1}: the frame in which joint k moves (its joint frame), in the base frame.
    fn joint_frame(&self, k: usize) -> Matrix4<S> {
        match self.parent[k] {
            Some(p) => &self.t[p] * &self.placement[k],
            None => self.placement[k].clone(),
        }
    }

    /// U_ij = ⁰T_{j−1} Q_j ʲ⁻¹T_i, recomputed from the link transforms as the lecture writes it
    /// (zero when joint j does not move link i). Equal to the stored [`LeData::u_ij`], which is
    /// computed as Δ_j ⁰T_i (after [`kinematics`]).
    pub fn u_ij_literal(&self, i: usize, j: usize) -> Matrix4<S> {
        if !self.moves(j, i) {
            return Matrix4::zeros();
        }
        self.joint_frame(j) * &self.q_op[j] * self.chain(j, i)
    }

    /// U_ijk = ∂U_ij/∂q_k (after [`kinematics`]), from the stored products: Δ_a Δ_b ⁰T_i with a
    /// the one of j, k nearer the base and b the other. Zero unless both j and k move link i.
    /// Equal to [`LeData::u_ijk_literal`].
    pub fn u_ijk(&self, i: usize, j: usize, k: usize) -> Matrix4<S> {
        if !(self.moves(j, i) && self.moves(k, i)) {
            return Matrix4::zeros();
        }
        let (a, b) = if self.moves(k, j) { (k, j) } else { (j, k) };
        &self.delta[a] * &self.delta[b] * &self.t[i]
    }

    /// U_ijk = ∂U_ij/∂q_k as the lecture writes it: with a the one of j, k nearer the base and
    /// b the other, U_ijk = ⁰T_{a−1} Q_a ᵃ⁻¹T_{b−1} Q_b ᵇ⁻¹T_i (ᵃ⁻¹T_{a−1} = 1 when j = k), every
    /// factor a product of link transforms (after [`kinematics`]). Zero unless both j and k move
    /// link i.
    pub fn u_ijk_literal(&self, i: usize, j: usize, k: usize) -> Matrix4<S> {
        if !(self.moves(j, i) && self.moves(k, i)) {
            return Matrix4::zeros();
        }
        let (a, b) = if self.moves(k, j) { (k, j) } else { (j, k) };
        // ᵃ⁻¹T_{b−1}: from joint frame a to joint frame b.
        let between = if a == b {
            Matrix4::<S>::identity()
        } else {
            let pb = self.parent[b].expect("b has an ancestor a");
            self.chain(a, pb) * &self.placement[b]
        };
        self.joint_frame(a) * &self.q_op[a] * between * &self.q_op[b] * self.chain(b, i)
    }

    /// h_icd = Σ_j Tr(U_jcd J_j U_jiᵀ), the lecture's sum term by term over the links j moved by
    /// joints i, c and d, with U_jcd from [`LeData::u_ijk`] and the stored products U_ji J_j
    /// (after [`kinematics`]). [`coriolis_centrifugal_term`] computes h_i = Σ_c Σ_d h_icd q̇_c q̇_d
    /// without forming the h_icd; [`LeData::h_icd_literal`] recomputes every factor from link
    /// transforms.
    pub fn h_icd(&self, i: usize, c: usize, d: usize) -> S {
        let mut s = S::zero();
        for j in 0..self.n {
            if self.moves(i, j) && self.moves(c, j) && self.moves(d, j) {
                s += trace_abt(&self.u_ijk(j, c, d), &self.uj[j * self.n + i]);
            }
        }
        s
    }

    /// h_icd = Σ_j Tr(U_jcd J_j U_jiᵀ) with every U recomputed as the lecture writes it, from
    /// products of link transforms ([`LeData::u_ijk_literal`], [`LeData::u_ij_literal`]; after
    /// [`kinematics`]). O(n · depth) 4×4 products per entry: a reference for [`LeData::h_icd`].
    pub fn h_icd_literal(&self, i: usize, c: usize, d: usize) -> S {
        let mut s = S::zero();
        for j in 0..self.n {
            if self.moves(i, j) && self.moves(c, j) && self.moves(d, j) {
                let ujcd_jj = self.u_ijk_literal(j, c, d) * &self.pseudo_inertia[j];
                s += trace_abt(&ujcd_jj, &self.u_ij_literal(j, i));
            }
        }
        s
    }
}

/// ⁰T_i, Δ_j, U_ij and U_ij J_i for the joint positions `q`.
pub fn kinematics<S: Real>(data: &mut LeData<S>, q: &[S]) {
    let n = data.n;
    assert_eq!(q.len(), n, "q must have one entry per joint");
    for i in 0..n {
        // ⁰T_{i−1} (the joint frame), then ⁰T_i = ⁰T_{i−1} · motion(q_i).
        let joint_frame = match data.parent[i] {
            Some(p) => &data.t[p] * &data.placement[i],
            None => data.placement[i].clone(),
        };
        data.delta[i] = &joint_frame * &data.q_op[i] * rigid_inverse(&joint_frame);
        data.t[i] = joint_frame * joint_motion(data.kind[i], &data.axis[i], &q[i]);
        data.q[i] = q[i].clone();
    }
    for i in 0..n {
        for j in 0..n {
            let k = i * n + j;
            if data.moves[k] {
                data.u[k] = &data.delta[j] * &data.t[i];
                data.uj[k] = &data.u[k] * &data.pseudo_inertia[i];
            } else {
                data.u[k].fill(S::zero());
                data.uj[k].fill(S::zero());
            }
        }
    }
}

/// D_ic = Σ_j Tr(U_jc J_j U_jiᵀ), filling both halves (D is symmetric). Needs [`kinematics`].
pub fn inertia_term<S: Real>(data: &mut LeData<S>) -> &DMatrix<S> {
    let n = data.n;
    for i in 0..n {
        for c in 0..=i {
            let mut s = S::zero();
            for j in i.max(c)..n {
                if data.moves[j * n + i] && data.moves[j * n + c] {
                    // Tr(U_jc J_j U_jiᵀ) = Tr(U_jc (U_ji J_j)ᵀ), J_j symmetric.
                    s += trace_abt(&data.u[j * n + c], &data.uj[j * n + i]);
                }
            }
            data.d[(i, c)] = s.clone();
            data.d[(c, i)] = s;
        }
    }
    &data.d
}

/// h_i = Σ_c Σ_d h_icd q̇_c q̇_d = Σ_j Tr(A_j J_j U_jiᵀ), with A_j = Σ_c Σ_d U_jcd q̇_c q̇_d.
///
/// A_j is summed once per link instead of once per (i, c, d): with Ω_j = Σ_c Δ_c q̇_c over the
/// joints that move link j, the pairs (c, d) of those joints give
/// Σ_cd q̇_c q̇_d Δ_a Δ_b = B_j with B_j = B_parent + q̇_j (2 Ω_parent + q̇_j Δ_j) Δ_j, and
/// A_j = B_j ⁰T_j. [`LeData::h_icd`] gives the individual h_icd. Needs [`kinematics`].
pub fn coriolis_centrifugal_term<'a, S: Real>(data: &'a mut LeData<S>, qd: &[S]) -> &'a DVector<S> {
    let n = data.n;
    assert_eq!(qd.len(), n, "qd must have one entry per joint");
    for j in 0..n {
        let dq = Matrix4::<S>::from_fn(|r, c| data.delta[j][(r, c)].clone() * qd[j].clone());
        let (omega, b) = match data.parent[j] {
            Some(p) => {
                let two_omega = &data.omega[p] + &data.omega[p];
                (&data.omega[p] + &dq, &data.b[p] + (two_omega + &dq) * &dq)
            }
            None => (dq.clone(), &dq * &dq),
        };
        data.omega[j] = omega;
        data.b[j] = b;
    }
    for i in 0..n {
        let mut s = S::zero();
        for j in i..n {
            if data.moves[j * n + i] {
                let a_j = &data.b[j] * &data.t[j];
                s += trace_abt(&a_j, &data.uj[j * n + i]);
            }
        }
        data.h[i] = s;
    }
    &data.h
}

/// C_i = Σ_j −m_j g U_ji r̄_j. Needs [`kinematics`].
pub fn gravity_term<S: Real>(data: &mut LeData<S>) -> &DVector<S> {
    let n = data.n;
    for i in 0..n {
        let mut s = S::zero();
        for j in i..n {
            if data.moves[j * n + i] {
                let v = &data.u[j * n + i] * &data.rbar[j];
                s -= data.mass[j].clone() * data.g.dot(&v);
            }
        }
        data.c[i] = s;
    }
    &data.c
}

/// All three terms and τ_i = Σ_c D_ic q̈_c + h_i + C_i.
pub fn inverse_dynamics<'a, S: Real>(data: &'a mut LeData<S>, q: &[S], qd: &[S], qdd: &[S]) -> &'a DVector<S> {
    assert_eq!(qdd.len(), data.n, "qdd must have one entry per joint");
    kinematics(data, q);
    inertia_term(data);
    coriolis_centrifugal_term(data, qd);
    gravity_term(data);
    for i in 0..data.n {
        let mut s = data.h[i].clone() + data.c[i].clone();
        for c in 0..data.n {
            s += data.d[(i, c)].clone() * qdd[c].clone();
        }
        data.tau[i] = s;
    }
    &data.tau
}

/// The mass matrix D(q) alone.
pub fn mass_matrix<'a, S: Real>(data: &'a mut LeData<S>, q: &[S]) -> &'a DMatrix<S> {
    kinematics(data, q);
    inertia_term(data)
}

/// K = Σ_i ½ Tr(⁰Ṫ_i J_i ⁰Ṫ_iᵀ), ⁰Ṫ_i = Σ_a U_ia q̇_a (= ½ Σ_i Σ_a Σ_b Tr(U_ia J_i U_ibᵀ) q̇_a q̇_b).
/// Needs [`kinematics`].
pub fn kinetic_energy<S: Real>(data: &LeData<S>, qd: &[S]) -> S {
    let n = data.n;
    let mut k = S::zero();
    for i in 0..n {
        let mut tdot = Matrix4::<S>::zeros();
        for a in 0..=i {
            if data.moves[i * n + a] {
                tdot += &data.u[i * n + a] * qd[a].clone();
            }
        }
        k += trace_abt(&(&tdot * &data.pseudo_inertia[i]), &tdot);
    }
    k * S::from_f64(0.5)
}

/// P = Σ_i −m_i g ⁰T_i r̄_i (zero at the base origin). Needs [`kinematics`].
pub fn potential_energy<S: Real>(data: &LeData<S>) -> S {
    let mut p = S::zero();
    for i in 0..data.n {
        let r0 = &data.t[i] * &data.rbar[i];
        p -= data.mass[i].clone() * data.g.dot(&r0);
    }
    p
}
