//! Rigid-body spatial inertia in compact form.

use super::articulated::ArticulatedInertia;
use super::force::Force;
use super::motion::Motion;
use super::transform::Transform;
use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign};

/// The spatial inertia of a rigid body (or of a rigid assembly) in some frame, in compact form:
/// mass m, first moment h = m·c (c: centre of mass) and rotational inertia `i` about the frame
/// origin, `i = I_c + m (|c|² 1 − c cᵀ)`. As a 6×6 matrix it is [[i, h̃], [h̃ᵀ, m 1]].
///
/// Composite inertias (sums) stay exact in this form, zero masses included (no division).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass m, kg.
    pub mass: f64,
    /// First moment h = m c about the frame origin, kg·m.
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin, kg·m² (symmetric).
    pub i: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        SpatialInertia::zero()
    }
}

impl SpatialInertia {
    /// The inertia of nothing (all zero).
    #[inline(always)]
    pub fn zero() -> SpatialInertia {
        SpatialInertia {
            mass: 0.0,
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }

    /// From the mass (kg), the centre of mass c (m) and the rotational inertia about the centre
    /// of mass (kg·m²), all in the same frame: h = m c, i = I_c + m (|c|² 1 − c cᵀ).
    pub fn from_mass_com(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> SpatialInertia {
        SpatialInertia {
            mass,
            h: com * mass,
            i: inertia_com + (Matrix3::identity() * com.norm_squared() - com * com.transpose()) * mass,
        }
    }

    /// `I · m`: the momentum of a body moving with the spatial velocity m,
    /// (i w + h × v, m v − h × w).
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force::new(self.i * m.w + self.h.cross(&m.v), m.v * self.mass - self.h.cross(&m.w))
    }

    /// ½ mᵀ I m: the kinetic energy at the spatial velocity m.
    #[inline(always)]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.mul_motion(m))
    }

    /// The same inertia in the coordinates of frame A, given `x` = ᴬT_B with `self` in frame B
    /// (Featherstone's ᴬX_B* I ᴮX_A):
    /// h' = E h + m r, i' = E i Eᵀ + (m r·r + 2 r·Eh) 1 − (m r rᵀ + r (Eh)ᵀ + (Eh) rᵀ).
    #[inline(always)]
    pub fn transformed(&self, x: &Transform) -> SpatialInertia {
        let e = &x.rot;
        let r = &x.trans;
        let m = self.mass;
        let hr = e * self.h;
        // E i Eᵀ: T = i Eᵀ (full), then the upper triangle of E T (symmetric).
        let t = self.i * e.transpose();
        let rr = |a: usize, b: usize| e[(a, 0)] * t[(0, b)] + e[(a, 1)] * t[(1, b)] + e[(a, 2)] * t[(2, b)];
        // m r rᵀ + r (Eh)ᵀ + (Eh) rᵀ = k rᵀ + r kᵀ with k = ½ m r + Eh.
        let k = r * (0.5 * m) + hr;
        let d = m * r.dot(r) + 2.0 * r.dot(&hr);
        let s = |a: usize, b: usize| k[a] * r[b] + r[a] * k[b];
        let i00 = rr(0, 0) - s(0, 0) + d;
        let i11 = rr(1, 1) - s(1, 1) + d;
        let i22 = rr(2, 2) - s(2, 2) + d;
        let i01 = rr(0, 1) - s(0, 1);
        let i02 = rr(0, 2) - s(0, 2);
        let i12 = rr(1, 2) - s(1, 2);
        SpatialInertia {
            mass: m,
            h: hr + r * m,
            i: Matrix3::new(i00, i01, i02, i01, i11, i12, i02, i12, i22),
        }
    }

    /// The centre of mass c = h / m, m (the origin for a massless body).
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// The dense 6×6 matrix blocks, as an articulated-body inertia.
    #[inline(always)]
    pub(crate) fn to_articulated(self) -> ArticulatedInertia {
        ArticulatedInertia {
            a: self.i,
            b: self.h.cross_matrix(),
            c: Matrix3::from_diagonal_element(self.mass),
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline(always)]
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i: self.i + o.i,
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i += o.i;
    }
}
