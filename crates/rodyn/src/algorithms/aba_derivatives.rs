//! Analytical derivatives of forward dynamics q̈ = FD(q, q̇, τ, f_ext) and M⁻¹ (= ∂q̈/∂τ).
//!
//! Forward dynamics inverts inverse dynamics, ID(q, q̇, FD(q, q̇, τ)) = τ; differentiating that
//! identity (Carpentier & Mansard, RSS 2018, §IV) gives, at q̈ = FD(q, q̇, τ),
//!
//! ```text
//! ∂q̈/∂q = −M⁻¹ ∂ID/∂q,     ∂q̈/∂q̇ = −M⁻¹ ∂ID/∂q̇,     ∂q̈/∂τ = M⁻¹.
//! ```
//!
//! Steps: M⁻¹ from the mass matrix's tree-sparse LTDL factors ([`mass_matrix_inverse`]);
//! q̈ = M⁻¹ (τ − b) with b = C q̇ + g − Σ Jᵀ f_ext from one RNEA pass without accelerations; the
//! derivatives of ID at (q, q̇, q̈) ([`rnea_derivatives`](super::rnea_derivatives)); two n × n
//! products.

use super::cholesky::mass_matrix_inverse;
use super::rnea::{rnea_pass, OUT_NLE};
use super::rnea_derivatives::derivatives_pass;
use crate::data::Data;
use crate::model::Model;
use crate::spatial::Force;
use nalgebra::DMatrix;

/// The partial derivatives of forward dynamics ∂q̈/∂q, ∂q̈/∂q̇ (entry (i, j) = ∂q̈_i/∂x_j) and
/// M(q)⁻¹ = ∂q̈/∂τ, into `data.dqdd_dq`, `data.dqdd_dqd` and `data.minv`. Also leaves
/// q̈ = FD(q, q̇, τ) in `data.qdd`, M in `data.m`, and ∂τ/∂q, ∂τ/∂q̇ of inverse dynamics at that
/// q̈ in `data.dtau_dq`, `data.dtau_dqd`.
///
/// `q` (rad or m), `qd`, `tau` (N·m or N) have length nv (only debug-checked). Needs M(q) positive
/// definite, like [`aba`](super::aba).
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

fn aba_derivatives_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], tau: &[f64], fext: Option<&[Force]>) {
    let n = model.nv();
    debug_assert!(q.len() == n && qd.len() == n && tau.len() == n);
    mass_matrix_inverse(model, data, q);
    // b = C q̇ + g − Σ Jᵀ f_ext into data.nle; then q̈ = M⁻¹ (τ − b).
    rnea_pass::<true, false, OUT_NLE>(model, data, q, qd, qd, fext);
    // The buffer leaves `data` while `data` is borrowed below (moving a Vec does not allocate).
    let mut qdd = std::mem::take(&mut data.deriv.rhs);
    {
        let Data {
            minv, nle, qdd: out, ..
        } = &mut *data;
        for (r, &t) in qdd.iter_mut().zip(tau) {
            *r = t;
        }
        for (r, &b) in qdd.iter_mut().zip(nle.iter()) {
            *r -= b;
        }
        out.gemv(1.0, minv, &nalgebra::DVectorView::from_slice(&qdd, n), 0.0);
        qdd.copy_from_slice(out.as_slice());
    }
    derivatives_pass(model, data, q, qd, &qdd, fext);
    data.deriv.rhs = qdd;
    let Data {
        minv,
        dtau_dq,
        dtau_dqd,
        dqdd_dq,
        dqdd_dqd,
        ..
    } = data;
    neg_product(minv, dtau_dq, dqdd_dq);
    neg_product(minv, dtau_dqd, dqdd_dqd);
}

/// `out = −a b` for n × n matrices, column by column (column-major axpys; unlike nalgebra's
/// `gemm`, which packs into heap buffers for dynamic sizes, nothing allocates).
fn neg_product(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    if n == 0 {
        return;
    }
    let (a, b) = (a.as_slice(), b.as_slice());
    for (oc, bc) in out.as_mut_slice().chunks_exact_mut(n).zip(b.chunks_exact(n)) {
        oc.fill(0.0);
        for (ac, &bk) in a.chunks_exact(n).zip(bc) {
            for (o, &x) in oc.iter_mut().zip(ac) {
                *o -= x * bk;
            }
        }
    }
}
