//! Symmetric 6×6 inertias (articulated-body inertias) in 3×3 blocks.

use super::force::Force;
use super::motion::Motion;
use super::transform::Transform;
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector3};
use std::ops::{AddAssign, Sub};

/// A symmetric 6×6 inertia [[a, b], [bᵀ, c]] (a, c symmetric), mapping a motion (w, v) to the
/// force (a w + b v, bᵀ w + c v). The articulated-body inertias of the ABA have this form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArticulatedInertia {
    /// Angular-angular block (symmetric).
    pub a: Matrix3<f64>,
    /// Angular-linear block.
    pub b: Matrix3<f64>,
    /// Linear-linear block (symmetric).
    pub c: Matrix3<f64>,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        ArticulatedInertia::zero()
    }
}

impl ArticulatedInertia {
    /// The zero inertia.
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
    /// a'' = a' + P b'ᵀ + (P b'ᵀ)ᵀ − P c' P, b'' = b' + P c', c'' = c'
    /// (only the upper triangles of the symmetric blocks are computed).
    // (The ABA now uses the two variants below; this general one is kept for other callers and
    // as their reference in the tests.)
    #[cfg_attr(not(test), allow(dead_code))]
    #[inline(always)]
    pub fn transformed(&self, x: &Transform) -> ArticulatedInertia {
        let e = &x.rot;
        let a = sym_congruence(e, &self.a);
        let c = sym_congruence(e, &self.c);
        let b = e * (self.b * e.transpose());
        Self::shifted(a, b, c, &x.trans)
    }

    /// [`transformed`](Self::transformed) for an inertia with zero row and column 2 (angular z):
    /// the ABA's I^a = I^A − U D⁻¹ Uᵀ after a revolute joint about z (I^a S = 0), so a has zero
    /// row and column 2 and b zero row 2. The rotations then use only the first two columns of E.
    #[inline(always)]
    pub fn transformed_zero_wz(&self, x: &Transform) -> ArticulatedInertia {
        let e = &x.rot;
        let e2 = e.fixed_columns::<2>(0);
        let a = sym_congruence_2(&e2.into_owned(), &self.a.fixed_view::<2, 2>(0, 0).into_owned());
        let c = sym_congruence(e, &self.c);
        // E b Eᵀ with row 2 of b zero: E₂ (b₀₁ Eᵀ), b₀₁ the first two rows.
        let b = e2 * (self.b.fixed_rows::<2>(0) * e.transpose());
        Self::shifted(a, b, c, &x.trans)
    }

    /// [`transformed`](Self::transformed) for an inertia with zero row and column 5 (linear z):
    /// the ABA's I^a after a prismatic joint along z, so c has zero row and column 2 and b zero
    /// column 2.
    #[inline(always)]
    pub fn transformed_zero_vz(&self, x: &Transform) -> ArticulatedInertia {
        let e = &x.rot;
        let e2 = e.fixed_columns::<2>(0).into_owned();
        let a = sym_congruence(e, &self.a);
        let c = sym_congruence_2(&e2, &self.c.fixed_view::<2, 2>(0, 0).into_owned());
        // E b Eᵀ with column 2 of b zero: E (b₀₁ E₂ᵀ), b₀₁ the first two columns.
        let b = e * (self.b.fixed_columns::<2>(0) * e2.transpose());
        Self::shifted(a, b, c, &x.trans)
    }

    /// The translation part of [`transformed`](Self::transformed), given the rotated blocks
    /// a', b', c' and r.
    #[inline(always)]
    fn shifted(a: Matrix3<f64>, b: Matrix3<f64>, c: Matrix3<f64>, r: &Vector3<f64>) -> ArticulatedInertia {
        // W = P c' (column j: r × c'_j), Z = P b'ᵀ (column j: r × row j of b').
        let w = Matrix3::from_columns(&[r.cross(&c.column(0)), r.cross(&c.column(1)), r.cross(&c.column(2))]);
        let z = Matrix3::from_columns(&[
            r.cross(&b.row(0).transpose()),
            r.cross(&b.row(1).transpose()),
            r.cross(&b.row(2).transpose()),
        ]);
        // (W P)_ij = W_i · (column j of P); P's columns are e_j × r... = r̃ e_j.
        let wp = |i: usize, j: usize| match j {
            0 => w[(i, 1)] * r.z - w[(i, 2)] * r.y,
            1 => w[(i, 2)] * r.x - w[(i, 0)] * r.z,
            _ => w[(i, 0)] * r.y - w[(i, 1)] * r.x,
        };
        let aa = |i: usize, j: usize| a[(i, j)] + z[(i, j)] + z[(j, i)] - wp(i, j);
        let (a00, a01, a02, a11, a12, a22) = (aa(0, 0), aa(0, 1), aa(0, 2), aa(1, 1), aa(1, 2), aa(2, 2));
        ArticulatedInertia {
            a: Matrix3::new(a00, a01, a02, a01, a11, a12, a02, a12, a22),
            b: b + w,
            c,
        }
    }
}

/// E₂ s E₂ᵀ (3×3, symmetric) for a 3×2 E₂ and a symmetric 2×2 s: T = s E₂ᵀ, then the upper
/// triangle of E₂ T.
#[inline(always)]
fn sym_congruence_2(e: &Matrix3x2<f64>, s: &Matrix2<f64>) -> Matrix3<f64> {
    let t = s * e.transpose();
    let et = |i: usize, j: usize| e[(i, 0)] * t[(0, j)] + e[(i, 1)] * t[(1, j)];
    let (s00, s01, s02, s11, s12, s22) = (et(0, 0), et(0, 1), et(0, 2), et(1, 1), et(1, 2), et(2, 2));
    Matrix3::new(s00, s01, s02, s01, s11, s12, s02, s12, s22)
}

/// E s Eᵀ for a symmetric s: T = s Eᵀ, then the upper triangle of E T.
#[inline(always)]
pub(crate) fn sym_congruence(e: &Matrix3<f64>, s: &Matrix3<f64>) -> Matrix3<f64> {
    let t = s * e.transpose();
    let et = |i: usize, j: usize| e[(i, 0)] * t[(0, j)] + e[(i, 1)] * t[(1, j)] + e[(i, 2)] * t[(2, j)];
    let (s00, s01, s02, s11, s12, s22) = (et(0, 0), et(0, 1), et(0, 2), et(1, 1), et(1, 2), et(2, 2));
    Matrix3::new(s00, s01, s02, s01, s11, s12, s02, s12, s22)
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
