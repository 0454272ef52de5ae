//! The Coriolis/centrifugal operator of a body or subtree (used by
//! [`coriolis_matrix`](crate::algorithms::coriolis_matrix)).

use super::force::Force;
use super::motion::Motion;
use nalgebra::{Matrix3, Vector3};

/// The Coriolis/centrifugal 6×6 operator B = [[B₁₁, 0], [−p̃, 0]] of a body or subtree, in the
/// base frame: B (w, v) = (B₁₁ w, w × p). For one body with inertia I moving with velocity v,
/// B = ½ (v ×* I − I v× + (I v) ×̄*), (f ×̄*) m := m ×* f; composite operators are plain sums.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CoriolisBlock {
    /// B₁₁ (angular-angular block).
    pub b11: Matrix3<f64>,
    /// The linear momentum p: the lower-left block is −p̃.
    pub p: Vector3<f64>,
}

impl CoriolisBlock {
    /// B m = (B₁₁ w, −p × w).
    #[inline(always)]
    pub(crate) fn mul_motion(&self, m: &Motion) -> Force {
        Force::new(self.b11 * m.w, m.w.cross(&self.p))
    }

    /// Bᵀ m = (B₁₁ᵀ w + p × v, 0).
    #[inline(always)]
    pub(crate) fn tr_mul_motion(&self, m: &Motion) -> Force {
        Force::new(self.b11.tr_mul(&m.w) + self.p.cross(&m.v), Vector3::zeros())
    }
}
