//! Symmetric 6×6 inertias (articulated-body inertias) in 3×3 blocks.

use super::{Force, Motion, Transform};
use nalgebra::Matrix3;
use std::ops::{AddAssign, Sub};

/// A symmetric 6×6 inertia [[a, b], [bᵀ, c]] (a, c symmetric), mapping a motion (w, v) to the
/// force (a w + b v, bᵀ w + c v). The articulated-body inertias of the ABA have this form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia {
    pub a: Matrix3<f64>,
    pub b: Matrix3<f64>,
    pub c: Matrix3<f64>,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        ArticulatedInertia::zero()
    }
}

impl ArticulatedInertia {
    #[inline(always)]
    pub fn zero() -> ArticulatedInertia {
        ArticulatedInertia {
            a: Matrix3::zeros(),
            b: Matrix3::zeros(),
            c: Matrix3::zeros(),
        }
    }

    /// `I · m` = (a w + b v, bᵀ w + c v).
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force::new(self.a * m.w + self.b * m.v, self.b.tr_mul(&m.w) + self.c * m.v)
    }

    /// `self − u uᵀ · s` for the force u = (n, f): the rank-one update of the ABA.
    #[inline(always)]
    pub fn sub_rank_one(&self, u: &Force, s: f64) -> ArticulatedInertia {
        let ns = u.n * s;
        let fs = u.f * s;
        ArticulatedInertia {
            a: self.a - ns * u.n.transpose(),
            b: self.b - ns * u.f.transpose(),
            c: self.c - fs * u.f.transpose(),
        }
    }

    /// The same inertia in frame A coordinates, given `x` = ᴬT_B with `self` in frame B
    /// (ᴬX_B* I ᴮX_A). With primes for the rotated blocks (E · Eᵀ) and P = r̃:
    /// a'' = a' + P b'ᵀ − b' P − P c' P, b'' = b' + P c', c'' = c'.
    #[inline(always)]
    pub fn transformed(&self, x: &Transform) -> ArticulatedInertia {
        let e = &x.rot;
        let et = e.transpose();
        let a = e * self.a * et;
        let b = e * self.b * et;
        let c = e * self.c * et;
        let p = x.trans.cross_matrix();
        let pc = p * c;
        let pbt = p * b.transpose();
        ArticulatedInertia {
            a: a + pbt + pbt.transpose() - pc * p,
            b: b + pc,
            c,
        }
    }
}

impl AddAssign for ArticulatedInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

impl Sub for ArticulatedInertia {
    type Output = ArticulatedInertia;
    #[inline(always)]
    fn sub(self, o: ArticulatedInertia) -> ArticulatedInertia {
        ArticulatedInertia {
            a: self.a - o.a,
            b: self.b - o.b,
            c: self.c - o.c,
        }
    }
}
