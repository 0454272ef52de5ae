//! Analytical derivatives of forward dynamics q̈ = FD(q, q̇, τ, f_ext) and M⁻¹ (= ∂q̈/∂τ).
//!
//! Forward dynamics inverts inverse dynamics, ID(q, q̇, FD(q, q̇, τ)) = τ; differentiating that
//! identity (Carpentier & Mansard, RSS 2018, §IV) gives, at q̈ = FD(q, q̇, τ),
//!
//! ```text
//! ∂q̈/∂q = −M⁻¹ ∂ID/∂q,     ∂q̈/∂q̇ = −M⁻¹ ∂ID/∂q̇,     ∂q̈/∂τ = M⁻¹.
//! ```
//!
//! Everything comes from one set of base-frame quantities (those of `rnea_derivatives.rs`):
//!
//! ```text
//! pass 1, i = 1 … n:  poses, S_i, v_i, Ψ̇_i, the accelerations a⁰_i at q̈ = 0, Ψ̈⁰_i, I_i, B_i,
//!                     f⁰_i = I_i a⁰_i + v_i ×* I_i v_i − f_ext,i
//! pass 2, i = n … 1:  composites I^c_i, B^c_i, F⁰_i;   b_i = S_iᵀ F⁰_i   (b = C q̇ + g − Σ Jᵀ f_ext)
//!                     G_i = I^c_i S_i;   M_ji = M_ij = S_jᵀ G_i   (j ⪯ i: the CRBA in the base frame)
//! M⁻¹ from M's LTDL factors (cholesky.rs);   q̈ = M⁻¹ (τ − b)
//! pass 3, i = 1 … n:  α_i = α_λ + S_i q̈_i;   Ψ̈_i = Ψ̈⁰_i + α_λ × S_i     (a_i = a⁰_i + α_i)
//! pass 4, i = n … 1:  R_i = Σ_{j ⪰ i} G_j q̈_j;   F_i = F⁰_i + I^c_i α_λ + R_i   (= Σ_{l ⪰ i} f_l)
//!                     the entries of ∂τ/∂q, ∂τ/∂q̇ (rnea_derivatives.rs)
//! ∂q̈/∂q = −M⁻¹ ∂τ/∂q,   ∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇
//! ```
//!
//! (∂τ/∂q and ∂τ/∂q̇ have the sparsity of M, zero between branches, so column k of each product
//! combines only the columns of M⁻¹ of k's ancestors and subtree.)
//!
//! (F_i: with a_l = a⁰_l + α_l and α_l = α_λ(i) + Σ_{i ⪯ j ⪯ l} S_j q̈_j for l ⪰ i,
//! Σ_{l ⪰ i} I_l α_l = I^c_i α_λ(i) + Σ_{j ⪰ i} I^c_j S_j q̈_j.)

use super::cholesky::{inverse_from_mass_matrix, neg_combination};
use super::rnea_derivatives::{entries, forward_pass};
use super::sincos::joint_sin_cos;
use crate::data::{Data, DerivativeBuffers};
use crate::model::{CanonicalTree, Model};
use crate::spatial::{Force, Motion};
use nalgebra::DMatrix;

/// The partial derivatives of forward dynamics ∂q̈/∂q, ∂q̈/∂q̇ (entry (i, j) = ∂q̈_i/∂x_j) and
/// M(q)⁻¹ = ∂q̈/∂τ, into `data.dqdd_dq`, `data.dqdd_dqd` and `data.minv`. Also leaves
/// q̈ = FD(q, q̇, τ) in `data.qdd`, M in `data.m`, and ∂τ/∂q, ∂τ/∂q̇ of inverse dynamics at that
/// q̈ in `data.dtau_dq`, `data.dtau_dqd`.
///
/// `q` (rad or m), `qd`, `tau` (N·m or N) have length nv (only debug-checked). Needs M(q) positive
/// definite, like [`aba`](fn@super::aba).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn aba_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>) {
    aba_derivatives_pass(model, data, q, qd, tau, None);
    (&data.dqdd_dq, &data.dqdd_dqd, &data.minv)
}

/// [`aba_derivatives`] of forward dynamics with external forces, q̈ = M⁻¹ (τ − C q̇ − g + Σ_i J_iᵀ
/// f_ext,i): `fext[i]` (length nv) is the spatial force on body i in body i's frame, the
/// convention of [`rnea_with_forces`](super::rnea_with_forces).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn aba_derivatives_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>) {
    debug_assert_eq!(fext.len(), model.nv());
    aba_derivatives_pass(model, data, q, qd, tau, Some(fext));
    (&data.dqdd_dq, &data.dqdd_dqd, &data.minv)
}

/// The passes of the module documentation.
#[inline(always)]
fn aba_derivatives_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], tau: &[f64], fext: Option<&[Force]>) {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n && tau.len() == n);
    let tree = model.tree();
    let joints = &tree.joints[..=n];
    let Data {
        sin,
        cos,
        m,
        ldl,
        minv,
        qdd,
        dtau_dq,
        dtau_dqd,
        dqdd_dq,
        dqdd_dqd,
        deriv: bufs,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    // Pass 1.
    forward_pass(model, bufs, sin, cos, q, qd, None, fext);
    let DerivativeBuffers {
        s,
        dv_dq,
        da_dq,
        ic,
        bc,
        fc,
        g,
        alpha,
        r,
        rhs,
        ..
    } = bufs;
    let anc = &tree.ancestors;
    let (s, dv_dq, da_dq) = (&s[..=n], &dv_dq[..=n], &mut da_dq[..=n]);
    let (ic, bc, fc) = (&mut ic[..=n], &mut bc[..=n], &mut fc[..=n]);
    let (g, alpha, r, rhs) = (&mut g[..=n], &mut alpha[..=n], &mut r[..=n], &mut rhs[..n]);

    // Pass 2: composites, the bias b into τ − b, and M.
    tree.clear_branch_zeros(m);
    let mm = m.as_mut_slice();
    for k in (1..=n).rev() {
        let c = k - 1;
        let gk = ic[k].mul_motion(&s[k]);
        g[k] = gk;
        rhs[c] = tau[c] - s[k].dot(&fc[k]);
        mm[c * n + c] = s[k].dot(&gk);
        for &j in anc.of(k) {
            let mjk = s[j].dot(&gk);
            mm[c * n + j - 1] = mjk;
            mm[(j - 1) * n + c] = mjk;
        }
        let p = joints[k].parent;
        if p != 0 {
            let (y, b, f) = (ic[k], bc[k], fc[k]);
            ic[p] += y;
            bc[p].b11 += b.b11;
            bc[p].p += b.p;
            fc[p] += f;
        }
        r[k] = Force::zero();
    }

    // M⁻¹ and q̈ = M⁻¹ (τ − b).
    inverse_from_mass_matrix(anc, m, ldl, minv);
    let qdd = qdd.as_mut_slice();
    qdd.fill(0.0);
    for (col, &x) in minv.as_slice().chunks_exact(n).zip(rhs.iter()) {
        for (y, &mc) in qdd.iter_mut().zip(col) {
            *y += mc * x;
        }
    }

    // Pass 3.
    alpha[0] = Motion::zero();
    for i in 1..=n {
        let ap = alpha[joints[i].parent];
        da_dq[i] += ap.cross(&s[i]);
        alpha[i] = ap + s[i] * qdd[i - 1];
    }

    // Pass 4.
    tree.clear_branch_zeros(dtau_dq);
    tree.clear_branch_zeros(dtau_dqd);
    for k in (1..=n).rev() {
        let p = joints[k].parent;
        let rk = r[k] + g[k] * qdd[k - 1];
        let f = fc[k] + ic[k].mul_motion(&alpha[p]) + rk;
        entries(anc.of(k), k, s, dv_dq, da_dq, &ic[k], &bc[k], &f, dtau_dq, dtau_dqd);
        if p != 0 {
            r[p] += rk;
        }
    }

    neg_products(tree, minv, [dtau_dq, dtau_dqd], [dqdd_dq, dqdd_dqd]);
}

/// `out[o] = −M⁻¹ b[o]` for the n × n matrices ∂τ/∂q, ∂τ/∂q̇ (`b`), which have the sparsity of
/// M: column k is zero but in the rows of k's ancestors and of k's subtree (the entries of
/// [`entries`] and their transposes), so column k of the product is the combination of those
/// columns of M⁻¹ only. Both products in one sweep over M⁻¹ (column-major; nothing allocates).
fn neg_products(tree: &CanonicalTree, minv: &DMatrix<f64>, b: [&DMatrix<f64>; 2], out: [&mut DMatrix<f64>; 2]) {
    let n = minv.nrows();
    let x = minv.as_slice();
    let (b0, b1) = (b[0].as_slice(), b[1].as_slice());
    let [o0, o1] = out;
    let (o0, o1) = (o0.as_mut_slice(), o1.as_mut_slice());
    for k in 1..=n {
        let col = (k - 1) * n..k * n;
        neg_combination(
            x,
            n,
            0..n,
            &[tree.ancestors.of(k), tree.subtree(k)],
            [&b0[col.clone()], &b1[col.clone()]],
            [&mut o0[col.clone()], &mut o1[col]],
        );
    }
}
