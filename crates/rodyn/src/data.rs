//! The workspace of the dynamics algorithms.
//!
//! [`Data::new`] allocates every buffer once; afterwards no algorithm allocates. A `Data` holds
//! per-call buffers only — the robot (including the canonical joint frames the algorithms run
//! on, see [`crate::model`]) is read from the [`Model`]. Like Pinocchio's `pinocchio::Data`, a
//! `Data` belongs to the model it was made from: every algorithm checks that it is given that
//! model (or a clone of it) and panics otherwise (`data/tag.rs`, which the kinematics'
//! workspace uses too).

mod tag;

pub(crate) use tag::ModelTag;

use crate::model::Model;
use crate::spatial::{
    ArticulatedInertia, CompositeInertia, CoriolisBlock, Force, Motion, PairForce, SpatialInertia, Transform,
};
use nalgebra::{DMatrix, DVector};

/// Preallocated outputs and per-body buffers of the dynamics algorithms, for one [`Model`].
///
/// Public outputs: each algorithm writes its result into one of these and returns a reference
/// to it. Vectors have length nv, matrices are nv × nv, in model joint order.
#[derive(Clone, Debug)]
pub struct Data {
    /// Joint torques/forces τ (N·m or N): [`rnea`](crate::algorithms::rnea), [`rnea_with_forces`](crate::algorithms::rnea_with_forces).
    pub tau: DVector<f64>,
    /// Joint accelerations q̈ (rad/s² or m/s²): [`aba`](crate::algorithms::aba), [`forward_dynamics_cholesky`](crate::algorithms::forward_dynamics_cholesky).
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
    /// ∂τ/∂q, entry (i, j) = ∂τ_i/∂q_j: [`rnea_derivatives`](crate::algorithms::rnea_derivatives)
    /// (and, at q̈ = FD(q, q̇, τ), [`aba_derivatives`](crate::algorithms::aba_derivatives)).
    pub dtau_dq: DMatrix<f64>,
    /// ∂τ/∂q̇, entry (i, j) = ∂τ_i/∂q̇_j: [`rnea_derivatives`](crate::algorithms::rnea_derivatives).
    pub dtau_dqd: DMatrix<f64>,
    /// ∂q̈/∂q, entry (i, j) = ∂q̈_i/∂q_j: [`aba_derivatives`](crate::algorithms::aba_derivatives).
    pub dqdd_dq: DMatrix<f64>,
    /// ∂q̈/∂q̇, entry (i, j) = ∂q̈_i/∂q̇_j: [`aba_derivatives`](crate::algorithms::aba_derivatives).
    pub dqdd_dqd: DMatrix<f64>,
    /// Joint-torque regressor Y (nv × 10·nv, τ = Y π): [`regressor`](crate::algorithms::regressor),
    /// [`pseudo_inertia_regressor`](crate::algorithms::pseudo_inertia_regressor) (Y_J).
    pub regressor: DMatrix<f64>,

    pub(crate) nv: usize,
    /// The id and name of the model this workspace was made for.
    model: ModelTag,
    /// sin q_k and cos q_k, per joint (0-based).
    pub(crate) sin: Vec<f64>,
    pub(crate) cos: Vec<f64>,
    /// Joint transforms ^λT_i (body i in its parent), per slot (slot 0: the base).
    pub(crate) x: Vec<Transform>,
    /// Body poses in the base frame ⁰T_i, per slot.
    pub(crate) ox: Vec<Transform>,
    /// Body velocities and accelerations (body frame), per slot.
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    /// Body forces (body frame), per slot.
    pub(crate) f: Vec<Force>,
    /// CRBA: the force columns I^c_k S_k of the mass matrix, per slot, in the current frame.
    pub(crate) ic_s: Vec<PairForce>,
    /// CRBA: S_rᵀ I^c_r S_r − S_rᵀ I_r S_r of the root bodies r, per slot.
    pub(crate) m_root: Vec<f64>,
    /// Composite rigid-body inertias I^c, per slot.
    pub(crate) ic: Vec<SpatialInertia>,
    /// CRBA: the composite inertias I^c of the children added so far, per slot.
    pub(crate) ic_crba: Vec<CompositeInertia>,
    /// ABA: articulated inertias I^A and bias forces p^A, per slot.
    pub(crate) ia: Vec<ArticulatedInertia>,
    pub(crate) pa: Vec<Force>,
    /// ABA: U_i = I^A_i S_i, 1/D_i = 1/(S_iᵀ U_i), u_i = τ_i − S_iᵀ p^A_i, c_i = v_i × S_i q̇_i.
    pub(crate) ia_s: Vec<Force>,
    pub(crate) d_inv: Vec<f64>,
    pub(crate) u_bias: Vec<f64>,
    pub(crate) c: Vec<Motion>,
    /// Coriolis matrix: S, Ṡ and the Coriolis/centrifugal operators B, in the base frame.
    pub(crate) os: Vec<Motion>,
    pub(crate) ods: Vec<Motion>,
    pub(crate) ob: Vec<CoriolisBlock>,
    /// LTDL factor of M (Featherstone's tree-sparse factorization), in the lower triangle.
    pub(crate) ldl: DMatrix<f64>,
    /// The derivative algorithms' own per-body buffers (base frame).
    pub(crate) deriv: DerivativeBuffers,
}

/// An n × n zero matrix from a zeroed allocation: its pages are mapped on first use, so a
/// workspace of a long chain costs memory for M, C, M⁻¹ only once an algorithm writes them.
fn zero_matrix(n: usize) -> DMatrix<f64> {
    DMatrix::from_vec(n, n, vec![0.0; n * n])
}

impl Data {
    /// The workspace of `model`: allocates every buffer the algorithms use.
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        let slots = n + 1;
        Data {
            tau: DVector::zeros(n),
            qdd: DVector::zeros(n),
            m: zero_matrix(n),
            g: DVector::zeros(n),
            nle: DVector::zeros(n),
            coriolis: zero_matrix(n),
            minv: zero_matrix(n),
            dtau_dq: zero_matrix(n),
            dtau_dqd: zero_matrix(n),
            dqdd_dq: zero_matrix(n),
            dqdd_dqd: zero_matrix(n),
            regressor: DMatrix::from_vec(n, 10 * n, vec![0.0; 10 * n * n]),
            nv: n,
            model: ModelTag::of(model),
            ic_s: vec![PairForce::default(); slots],
            m_root: vec![0.0; slots],
            sin: vec![0.0; n],
            cos: vec![0.0; n],
            x: vec![Transform::identity(); slots],
            ox: vec![Transform::identity(); slots],
            v: vec![Motion::zero(); slots],
            a: vec![Motion::zero(); slots],
            f: vec![Force::zero(); slots],
            ic: vec![SpatialInertia::zero(); slots],
            ic_crba: vec![CompositeInertia::default(); slots],
            ia: vec![ArticulatedInertia::zero(); slots],
            pa: vec![Force::zero(); slots],
            ia_s: vec![Force::zero(); slots],
            d_inv: vec![0.0; slots],
            u_bias: vec![0.0; slots],
            c: vec![Motion::zero(); slots],
            os: vec![Motion::zero(); slots],
            ods: vec![Motion::zero(); slots],
            ob: vec![CoriolisBlock::default(); slots],
            ldl: zero_matrix(n),
            deriv: DerivativeBuffers::new(n),
        }
    }

    /// Number of degrees of freedom of the model this workspace was made for.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Is this the workspace of `model` (made by [`Data::new`] from it or from a clone of it)?
    #[inline(always)]
    pub fn is_for(&self, model: &Model) -> bool {
        self.model.matches(model)
    }

    /// Panics unless this is the workspace of `model`: the check at the top of every algorithm.
    #[inline(always)]
    pub(crate) fn check_model(&self, model: &Model) {
        self.model.check(model, "Data");
    }
}

/// Per-body buffers of the derivative algorithms, all in the base frame, per slot (slot 0: the
/// base). Kept apart from the other algorithms' buffers.
#[derive(Clone, Debug)]
pub(crate) struct DerivativeBuffers {
    /// Body poses ⁰T_i.
    pub(crate) ox: Vec<Transform>,
    /// Joint axes S_i.
    pub(crate) s: Vec<Motion>,
    /// Velocities v_i and accelerations a_i (a_0 = −g).
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    /// Ψ̇_i = v_λ × S_i and Ψ̈_i = a_λ × S_i + v_λ × Ψ̇_i.
    pub(crate) dv_dq: Vec<Motion>,
    pub(crate) da_dq: Vec<Motion>,
    /// Body, then composite, inertias, Coriolis operators and forces.
    pub(crate) ic: Vec<SpatialInertia>,
    pub(crate) bc: Vec<CoriolisBlock>,
    pub(crate) fc: Vec<Force>,
    /// ABA derivatives: G_i = I^c_i S_i, the accelerations α_i = Σ_{j ⪯ i} S_j q̈_j and the
    /// subtree sums R_i = Σ_{j ⪰ i} G_j q̈_j.
    pub(crate) g: Vec<Force>,
    pub(crate) alpha: Vec<Motion>,
    pub(crate) r: Vec<Force>,
    /// ABA derivatives: τ − C q̇ − g + Σ Jᵀ f_ext, length nv.
    pub(crate) rhs: Vec<f64>,
}

impl DerivativeBuffers {
    /// The buffers of a model with `n` joints.
    fn new(n: usize) -> DerivativeBuffers {
        let slots = n + 1;
        DerivativeBuffers {
            ox: vec![Transform::identity(); slots],
            s: vec![Motion::zero(); slots],
            v: vec![Motion::zero(); slots],
            a: vec![Motion::zero(); slots],
            dv_dq: vec![Motion::zero(); slots],
            da_dq: vec![Motion::zero(); slots],
            ic: vec![SpatialInertia::zero(); slots],
            bc: vec![CoriolisBlock::default(); slots],
            fc: vec![Force::zero(); slots],
            g: vec![Force::zero(); slots],
            alpha: vec![Motion::zero(); slots],
            r: vec![Force::zero(); slots],
            rhs: vec![0.0; n],
        }
    }
}
