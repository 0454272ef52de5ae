//! Generalized gravity g(q) = RNEA(q, 0, 0): the RNEA without its velocity and acceleration
//! terms (a_i = ^iX_λ a_λ from a_0 = −g, f_i = I_i a_i, τ_i = S_iᵀ f_i).

use super::rnea::{rnea_pass, OUT_G};
use crate::data::Data;
use crate::model::Model;
use nalgebra::DVector;

/// The joint torques that hold the robot still against gravity, g(q) (N·m or N), into
/// `data.g`. `q` has length nv.
///
/// # Panics
/// If `data` was not made for `model` (see [`Data::new`]); on inputs shorter than nv.
pub fn gravity<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    rnea_pass::<false, false, OUT_G>(model, data, q, &[], &[], None);
    &data.g
}
