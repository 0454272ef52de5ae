//! Kinetic and potential energy.
//!
//! ```text
//! T = ½ Σ_i v_iᵀ I_i v_i   (body velocities of the RNEA's forward pass)   = ½ q̇ᵀ M(q) q̇
//! P = −Σ_i m_i gᵀ c_i      (c_i: centre of mass of body i in the base frame; 0 at the base origin)
//! ```

use super::sincos::joint_sin_cos;
use crate::data::Data;
use crate::model::joint::add_s_times;
use crate::model::Model;
use crate::spatial::Motion;

/// Kinetic energy ½ q̇ᵀ M(q) q̇ (J). Uses `data`'s per-body buffers only.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    data.check_model(model);
    let n = data.nv;
    debug_assert!(q.len() == n && qd.len() == n);
    let joints = &model.tree().joints[..=n];
    let Data { sin, cos, v, .. } = data;
    joint_sin_cos(model, q, sin, cos);
    let v = &mut v[..=n];
    v[0] = Motion::zero();
    let mut t = 0.0;
    for i in 1..=n {
        let j = &joints[i];
        let xi = j.pose_in_parent(q[i - 1], sin[i - 1], cos[i - 1]);
        let mut vi = xi.act_inv_motion(&v[j.parent]);
        add_s_times(j.kind, &mut vi, qd[i - 1]);
        t += j.inertia.kinetic_energy(&vi);
        v[i] = vi;
    }
    t
}

/// Potential energy of gravity −Σ m_i gᵀ c_i (J): zero with every centre of mass at the base
/// origin's height (for g = (0, 0, −9.81): Σ m_i 9.81 z_i).
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    data.check_model(model);
    let n = data.nv;
    debug_assert_eq!(q.len(), n);
    let joints = &model.tree().joints[..=n];
    let Data { sin, cos, ox, .. } = data;
    joint_sin_cos(model, q, sin, cos);
    let ox = &mut ox[..=n];
    let g = model.gravity();
    let mut p = 0.0;
    for i in 1..=n {
        let j = &joints[i];
        let xi = j.pose_in_parent(q[i - 1], sin[i - 1], cos[i - 1]);
        ox[i] = ox[j.parent].compose(&xi);
        // m c in the base frame = R h + m r.
        let y = &j.inertia;
        let mc = ox[i].rot * y.h + ox[i].trans * y.mass;
        p -= g.dot(&mc);
    }
    p
}
