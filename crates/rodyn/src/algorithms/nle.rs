//! Nonlinear effects C(q, q̇) q̇ + g(q) = RNEA(q, q̇, 0).

use super::rnea::{rnea_pass, OUT_NLE};
use crate::data::Data;
use crate::model::Model;
use nalgebra::DVector;

/// Coriolis, centrifugal and gravity torques C(q, q̇) q̇ + g(q) (N·m or N), into `data.nle`.
/// `q` and `qd` have length nv.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn nonlinear_effects<'a>(model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64]) -> &'a DVector<f64> {
    debug_assert_eq!(qd.len(), model.nv());
    rnea_pass::<true, false, OUT_NLE>(model, data, q, qd, &[], None);
    &data.nle
}
