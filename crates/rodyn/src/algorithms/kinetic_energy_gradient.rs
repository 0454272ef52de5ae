//! The gradient ∂K/∂q of the kinetic energy K = ½ Σ_i v_i · I_i v_i = ½ q̇ᵀ M(q) q̇ at fixed
//! q̇, O(n).
//!
//! In the base frame, v_i = Σ_{j ⪯ i} S_j q̇_j; for k ⪯ i a change of q_k turns the subtree of k
//! about S_k: ∂v_i/∂q_k = S_k × (v_i − v_k) (the axes S_j, k ≺ j ⪯ i, turn; S_k and those above
//! do not) and ∂I_i/∂q_k = (S_k ×*) I_i − I_i (S_k ×). With the momenta h_i = I_i v_i and
//! ½ v · ∂I v = −h · (S_k × v),
//!
//! ```text
//! ∂K/∂q_k = Σ_{i ⪰ k} [ h_i · (S_k × (v_i − v_k)) − h_i · (S_k × v_i) ] = Ṡ_k · P_k,
//! Ṡ_k = v_k × S_k,   P_k = Σ_{i ⪰ k} h_i  (the momentum of the subtree of k)
//! ```
//!
//! One forward pass for S, v, h, one backward pass summing the subtrees' momenta. (The velocity
//! term alone, Σ h_i · (S_k × (v_i − v_k)), misses the inertias turning with the bodies.)

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::{JointType, Model};
use crate::spatial::Motion;
use nalgebra::Vector3;

/// ∂K/∂q (N·m or N per joint) of K = ½ q̇ᵀ M(q) q̇ at fixed q̇, into `out` (length nv). Uses
/// `data`'s per-body buffers only (nothing allocated).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn kinetic_energy_gradient(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], out: &mut [f64]) {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n && out.len() == n);
    let joints = &model.tree().joints[..=n];
    let Data {
        sin,
        cos,
        ox,
        v,
        ods,
        f,
        ..
    } = data;
    joint_sin_cos(model, q, sin, cos);
    let (ox, v, ods) = (&mut ox[..=n], &mut v[..=n], &mut ods[..=n]);
    // The momenta h_i, then the subtrees' P_i, in `f` (base frame).
    let momentum = &mut f[..=n];
    v[0] = Motion::zero();
    for i in 1..=n {
        let j = &joints[i];
        let p = j.parent;
        let oxi = ox[p].compose(&j.pose_in_parent(q[i - 1], sin[i - 1], cos[i - 1]));
        let axis = oxi.rot.column(2).into_owned();
        let si = match j.kind {
            JointType::Revolute => Motion::new(axis, oxi.trans.cross(&axis)),
            JointType::Prismatic => Motion::new(Vector3::zeros(), axis),
        };
        let vi = v[p] + si * qd[i - 1];
        let hi = j.inertia.transformed(&oxi).mul_motion(&vi);
        ox[i] = oxi;
        ods[i] = vi.cross(&si);
        v[i] = vi;
        momentum[i] = hi;
    }
    for i in (1..=n).rev() {
        out[i - 1] = ods[i].dot(&momentum[i]);
        let p = joints[i].parent;
        if p != 0 {
            let hi = momentum[i];
            momentum[p] += hi;
        }
    }
}
