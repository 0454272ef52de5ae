//! Analytical derivatives of inverse dynamics: ∂τ/∂q and ∂τ/∂q̇ of τ = ID(q, q̇, q̈, f_ext)
//! (∂τ/∂q̈ = M), after Carpentier & Mansard, "Analytical derivatives of rigid body dynamics
//! algorithms", RSS 2018, derived here in the base frame.
//!
//! Everything is in the base frame: S_i the joint axis (a unit twist), v_i, a_i the body's
//! spatial velocity and acceleration (a_0 = −g), I_i its inertia. Turning joint k by dq_k moves
//! its subtree rigidly about S_k (every S_j, v_j, I_j of the subtree is carried along as
//! m ↦ m + S_k × m dq_k) and, relative to that moving subtree, turns the parent's motion the other
//! way. With the per-joint columns
//!
//! ```text
//! Ψ̇_k = v_λ × S_k                     (= ∂v/∂q_k seen from the subtree; also Ṡ_k = v_k × S_k)
//! Ψ̈_k = a_λ × S_k + v_λ × Ψ̇_k        (= ∂a/∂q_k seen from the subtree)
//! ```
//!
//! and the subtree sums (composites; plain sums in the base frame) of the inertias I^c_i, of the
//! Coriolis operators B^c_i (see `coriolis.rs`: B = ½ (v ×* I − I v× + (I v) ×̄*), so that
//! ∂(I a + v ×* I v) = I δa + 2 B δv for δa = δv × v) and of the body forces
//! F_i = Σ (I a + v ×* I v − f_ext), one force per joint k,
//!
//! ```text
//! Φ_k  = S_k ×* F_k + I^c_k Ψ̈_k + 2 B^c_k Ψ̇_k          Φ̇_k = 2 (I^c_k Ψ̇_k + B^c_k S_k)
//! G_k  = I^c_k S_k                                    H_k = 2 B^c_kᵀ S_k
//! ```
//!
//! gives every entry, j ⪯ k meaning "j is k or an ancestor of k" (the others are zero):
//!
//! ```text
//! ∂τ_j/∂q_k = S_jᵀ Φ_k,            ∂τ_k/∂q_j = Ψ̈_jᵀ G_k + Ψ̇_jᵀ H_k          (j ⪯ k)
//! ∂τ_j/∂q̇_k = S_jᵀ Φ̇_k,            ∂τ_k/∂q̇_j = 2 Ψ̇_jᵀ G_k + S_jᵀ H_k        (j ⪯ k)
//! ```
//!
//! (S_jᵀ (S_k ×* F) vanishes for j = k, so both formulas agree on the diagonal; ∂τ/∂q̇ is 2 C(q, q̇)
//! for the Christoffel-consistent C). External forces given in the body frames turn with their
//! body, so they enter only through F in the term S_k ×* F_k. One forward and one backward pass:
//! O(n · depth).

use super::sincos::joint_sin_cos;
use crate::data::{Data, DerivativeBuffers};
use crate::model::{JointType, Model};
use crate::spatial::{CoriolisBlock, Force, Motion, SpatialInertia, Transform};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The partial derivatives of inverse dynamics, ∂τ/∂q and ∂τ/∂q̇ (entry (i, j) = ∂τ_i/∂x_j),
/// into `data.dtau_dq` and `data.dtau_dqd`; also leaves τ itself in `data.tau`. ∂τ/∂q̈ is the mass
/// matrix ([`crba`](fn@super::crba)).
///
/// `q` (rad or m), `qd`, `qdd` have length nv (only debug-checked). Units: N·m/rad, N/m, … for
/// ∂τ/∂q; N·m·s/rad, N·s/m, … for ∂τ/∂q̇.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn rnea_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>) {
    derivatives_pass(model, data, q, qd, qdd, None);
    (&data.dtau_dq, &data.dtau_dqd)
}

/// [`rnea_derivatives`] of inverse dynamics with external forces,
/// τ = M q̈ + C q̇ + g − Σ_i J_iᵀ f_ext,i: `fext[i]` (length nv) is the spatial force on body i in
/// body i's frame, the convention of [`rnea_with_forces`](super::rnea_with_forces). The forces
/// are fixed in the body frames, so they turn with the bodies and change ∂τ/∂q.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn rnea_derivatives_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fext: &[Force],
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>) {
    debug_assert_eq!(fext.len(), model.nv());
    derivatives_pass(model, data, q, qd, qdd, Some(fext));
    (&data.dtau_dq, &data.dtau_dqd)
}

/// The joint axis S of body i in the base frame, from its pose ⁰T_i (canonical joint: z axis).
#[inline(always)]
fn axis_in_base(kind: JointType, ox: &Transform) -> Motion {
    let z = ox.rot.column(2).into_owned();
    match kind {
        JointType::Revolute => Motion::new(z, ox.trans.cross(&z)),
        JointType::Prismatic => Motion::new(Vector3::zeros(), z),
    }
}

/// The Coriolis operator B = ½ (v ×* I − I v× + (I v) ×̄*) of one body (inertia `y`, velocity
/// `v`, momentum `mom` = I v), in blocks; see `coriolis.rs`.
#[inline(always)]
fn coriolis_block(y: &SpatialInertia, v: &Motion, mom: &Force) -> CoriolisBlock {
    let wy = v.w.cross_matrix() * y.i;
    let hv = y.h * v.v.transpose();
    // h̃ṽ + ṽh̃ = v hᵀ + h vᵀ − 2 (h·v) 1
    let b11 = (wy + wy.transpose() - hv - hv.transpose() - mom.n.cross_matrix()) * 0.5
        + Matrix3::from_diagonal_element(y.h.dot(&v.v));
    CoriolisBlock { b11, p: mom.f }
}

/// The two passes of the module documentation; writes `data.dtau_dq`, `data.dtau_dqd`, `data.tau`.
#[inline(always)]
fn derivatives_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64], fext: Option<&[Force]>) {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n && qdd.len() == n);
    let tree = model.tree();
    let joints = &tree.joints[..=n];
    let Data {
        sin,
        cos,
        tau,
        dtau_dq,
        dtau_dqd,
        deriv: b,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    forward_pass(model, b, sin, cos, q, qd, Some(qdd), fext);
    tree.clear_branch_zeros(dtau_dq);
    tree.clear_branch_zeros(dtau_dqd);
    let DerivativeBuffers {
        s,
        dv_dq,
        da_dq,
        ic,
        bc,
        fc,
        ..
    } = b;
    let anc = &tree.ancestors;
    let (s, dv_dq, da_dq) = (&s[..=n], &dv_dq[..=n], &da_dq[..=n]);
    let (ic, bc, fc) = (&mut ic[..=n], &mut bc[..=n], &mut fc[..=n]);

    // Backward: the composites of k are complete when k is reached (children come after parents).
    for k in (1..=n).rev() {
        let f = fc[k];
        tau[k - 1] = s[k].dot(&f);
        entries(anc.of(k), k, s, dv_dq, da_dq, &ic[k], &bc[k], &f, dtau_dq, dtau_dqd);
        let p = joints[k].parent;
        if p != 0 {
            let (y, bk) = (ic[k], bc[k]);
            ic[p] += y;
            bc[p].b11 += bk.b11;
            bc[p].p += bk.p;
            fc[p] += f;
        }
    }
}

/// The forward pass, base frame: poses, axes S, velocities, Ψ̇, accelerations (with q̈, or with
/// q̈ = 0 when `qdd` is `None`), Ψ̈, and each body's inertia, Coriolis operator and force
/// I a + v ×* I v − f_ext, into the buffers `b`. `sin`, `cos` hold those of q.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward_pass(
    model: &Model,
    b: &mut DerivativeBuffers,
    sin: &[f64],
    cos: &[f64],
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    fext: Option<&[Force]>,
) {
    let n = q.len();
    let joints = &model.tree().joints[..=n];
    let DerivativeBuffers {
        ox,
        s,
        v,
        a,
        dv_dq,
        da_dq,
        ic,
        bc,
        fc,
        ..
    } = b;
    // Slices of the known length n + 1 (slots): lets the compiler drop bounds checks.
    let (ox, s, v, a) = (&mut ox[..=n], &mut s[..=n], &mut v[..=n], &mut a[..=n]);
    let (dv_dq, da_dq, ic, bc, fc) = (
        &mut dv_dq[..=n],
        &mut da_dq[..=n],
        &mut ic[..=n],
        &mut bc[..=n],
        &mut fc[..=n],
    );
    v[0] = Motion::zero();
    a[0] = Motion::new(Vector3::zeros(), -model.gravity());
    for i in 1..=n {
        let k = i - 1;
        let j = &joints[i];
        let p = j.parent;
        let oxi = ox[p].compose(&j.pose_in_parent(q[k], sin[k], cos[k]));
        let si = axis_in_base(j.kind, &oxi);
        let (vp, ap) = (v[p], a[p]);
        let dvi = vp.cross(&si); // Ψ̇_i = v_λ × S_i = Ṡ_i
        let dai = ap.cross(&si) + vp.cross(&dvi); // Ψ̈_i
        let vi = vp + si * qd[k];
        let mut ai = ap + dvi * qd[k]; // a_λ + S q̈ + Ṡ q̇
        if let Some(qdd) = qdd {
            ai += si * qdd[k];
        }
        let yi = j.inertia.transformed(&oxi);
        let mom = yi.mul_motion(&vi);
        let mut fi = yi.mul_motion(&ai) + vi.cross_force(&mom);
        if let Some(fext) = fext {
            // Model body frame → canonical body frame (Qᵀ) → base frame.
            fi -= oxi.act_force(&j.force_from_model_frame(&fext[k]));
        }
        bc[i] = coriolis_block(&yi, &vi, &mom);
        ox[i] = oxi;
        s[i] = si;
        v[i] = vi;
        a[i] = ai;
        dv_dq[i] = dvi;
        da_dq[i] = dai;
        ic[i] = yi;
        fc[i] = fi;
    }
}

/// Row and column k of ∂τ/∂q and ∂τ/∂q̇ (the entries of joint k with itself and its ancestors
/// `ancestors`, slots; module documentation), given the subtree composites of k: inertia `yc`,
/// Coriolis operator `b`, force `f`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn entries(
    ancestors: &[usize],
    k: usize,
    s: &[Motion],
    dv_dq: &[Motion],
    da_dq: &[Motion],
    yc: &SpatialInertia,
    b: &CoriolisBlock,
    f: &Force,
    dtau_dq: &mut DMatrix<f64>,
    dtau_dqd: &mut DMatrix<f64>,
) {
    let (sk, dvk, dak) = (s[k], dv_dq[k], da_dq[k]);
    let phi = sk.cross_force(f) + yc.mul_motion(&dak) + b.mul_motion(&dvk) * 2.0; // Φ_k
    let phi_d = (yc.mul_motion(&dvk) + b.mul_motion(&sk)) * 2.0; // Φ̇_k
    let g = yc.mul_motion(&sk); // G_k
    let h = b.tr_mul_motion(&sk) * 2.0; // H_k
    let n = dtau_dq.nrows();
    let c = k - 1;
    // Column-major: (r, c) at [c n + r].
    let (dq, dqd) = (dtau_dq.as_mut_slice(), dtau_dqd.as_mut_slice());
    dq[c * n + c] = sk.dot(&phi);
    dqd[c * n + c] = sk.dot(&phi_d);
    let g2 = g * 2.0;
    for &j in ancestors {
        let r = j - 1;
        let sj = &s[j];
        dq[c * n + r] = sj.dot(&phi);
        dq[r * n + c] = da_dq[j].dot(&g) + dv_dq[j].dot(&h);
        dqd[c * n + r] = sj.dot(&phi_d);
        dqd[r * n + c] = dv_dq[j].dot(&g2) + sj.dot(&h);
    }
}
