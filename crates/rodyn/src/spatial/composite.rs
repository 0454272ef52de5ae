//! The composite rigid-body inertias of the CRBA, laid out in lane pairs so that its
//! per-body transform runs on 128-bit registers (SSE2 on x86-64, NEON on aarch64, both
//! baseline) and every load and store is one aligned pair.

use super::{Force, SpatialInertia, Transform};
use crate::model::JointType;
use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign, Mul, Sub};

/// Two f64 lanes computed alike.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct X2(pub [f64; 2]);

impl X2 {
    /// Both lanes `v`.
    #[inline(always)]
    fn splat(v: f64) -> X2 {
        X2([v, v])
    }

    /// Lane 0 + lane 1.
    #[inline(always)]
    fn sum(self) -> f64 {
        self.0[0] + self.0[1]
    }
}

impl Add for X2 {
    type Output = X2;
    #[inline(always)]
    fn add(self, o: X2) -> X2 {
        X2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

impl Sub for X2 {
    type Output = X2;
    #[inline(always)]
    fn sub(self, o: X2) -> X2 {
        X2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}

impl Mul for X2 {
    type Output = X2;
    #[inline(always)]
    fn mul(self, o: X2) -> X2 {
        X2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
}

impl Mul<f64> for X2 {
    type Output = X2;
    #[inline(always)]
    fn mul(self, s: f64) -> X2 {
        self * X2::splat(s)
    }
}

/// A rigid-body (or composite) spatial inertia, the same quantity as [`SpatialInertia`] (mass
/// m, first moment h = m c, rotational inertia I about the frame origin), stored as lane pairs:
/// I by its x and y columns' x, y rows, its z row's x, y entries and I_zz.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CompositeInertia {
    /// (m, h_z): kg, kg·m.
    m_hz: X2,
    /// (h_x, h_y), kg·m.
    h_xy: X2,
    /// (I_xx, I_yx), kg·m².
    i_c0: X2,
    /// (I_xy, I_yy), kg·m².
    i_c1: X2,
    /// (I_zx, I_zy) = (I_xz, I_yz), kg·m².
    i_z: X2,
    /// (I_zz, 0), kg·m².
    i_zz: X2,
}

impl From<&SpatialInertia> for CompositeInertia {
    fn from(y: &SpatialInertia) -> CompositeInertia {
        let i = &y.i;
        CompositeInertia {
            m_hz: X2([y.mass, y.h.z]),
            h_xy: X2([y.h.x, y.h.y]),
            i_c0: X2([i[(0, 0)], i[(1, 0)]]),
            i_c1: X2([i[(0, 1)], i[(1, 1)]]),
            i_z: X2([i[(2, 0)], i[(2, 1)]]),
            i_zz: X2([i[(2, 2)], 0.0]),
        }
    }
}

impl CompositeInertia {
    /// The same inertia as a [`SpatialInertia`].
    #[inline(always)]
    pub(crate) fn to_spatial(self) -> SpatialInertia {
        let (c0, c1, z) = (self.i_c0.0, self.i_c1.0, self.i_z.0);
        SpatialInertia {
            mass: self.m_hz.0[0],
            h: Vector3::new(self.h_xy.0[0], self.h_xy.0[1], self.m_hz.0[1]),
            i: Matrix3::new(c0[0], c1[0], z[0], c0[1], c1[1], z[1], z[0], z[1], self.i_zz.0[0]),
        }
    }

    /// `I S` for the canonical joint kinds (the column of the 6×6 inertia along the joint):
    /// revolute (I e_z, −h × e_z) = ((I_xz, I_yz, I_zz), (−h_y, h_x, 0)), prismatic
    /// (h × e_z, m e_z) = ((h_y, −h_x, 0), (0, 0, m)).
    #[inline(always)]
    pub(crate) fn times_s(&self, kind: JointType) -> Force {
        let [hx, hy] = self.h_xy.0;
        match kind {
            JointType::Revolute => Force::new(
                Vector3::new(self.i_z.0[0], self.i_z.0[1], self.i_zz.0[0]),
                Vector3::new(-hy, hx, 0.0),
            ),
            JointType::Prismatic => Force::new(Vector3::new(hy, -hx, 0.0), Vector3::new(0.0, 0.0, self.m_hz.0[0])),
        }
    }

    /// The same inertia in the coordinates of frame A, given `x` = ᴬT_B with `self` in frame B
    /// (Featherstone's ᴬX_B* I ᴮX_A), as [`SpatialInertia::transformed`]:
    /// h' = E h + m r, I' = E I Eᵀ + (m r·r + 2 r·Eh) 1 − (k rᵀ + r kᵀ), k = ½ m r + E h.
    #[inline(always)]
    pub(crate) fn transformed(&self, x: &Transform) -> CompositeInertia {
        let e = &x.rot;
        // E's columns: their x, y rows as pairs, their z entries.
        let c = [0, 1, 2].map(|j| X2([e[(0, j)], e[(1, j)]]));
        let cz = [e[(2, 0)], e[(2, 1)], e[(2, 2)]];
        let r_xy = X2([x.trans.x, x.trans.y]);
        let rz = x.trans.z;
        let [m, hz] = self.m_hz.0;
        let [hx, hy] = self.h_xy.0;
        let ([ixx, iyx], [ixy, iyy], [izx, izy], izz) = (self.i_c0.0, self.i_c1.0, self.i_z.0, self.i_zz.0[0]);
        // E h.
        let hr_xy = c[0] * hx + c[1] * hy + c[2] * hz;
        let hr_z = cz[0] * hx + cz[1] * hy + cz[2] * hz;
        // W = E I, column j = E (I's column j): x, y rows; then the z rows of columns 0, 1 as
        // a pair, and of column 2.
        let w = |a: f64, b: f64, d: f64| c[0] * a + c[1] * b + c[2] * d;
        let (w0, w1, w2) = (w(ixx, iyx, izx), w(ixy, iyy, izy), w(izx, izy, izz));
        let w01z = X2([ixx, ixy]) * cz[0] + X2([iyx, iyy]) * cz[1] + self.i_z * cz[2];
        let w2z = cz[0] * izx + cz[1] * izy + cz[2] * izz;
        // E I Eᵀ = W Eᵀ, column b = Σ_j W_j E_bj: columns 0 and 1 (x, y rows), the z row's
        // first two entries, and the zz entry.
        let q0 = w0 * c[0].0[0] + w1 * c[1].0[0] + w2 * c[2].0[0];
        let q1 = w0 * c[0].0[1] + w1 * c[1].0[1] + w2 * c[2].0[1];
        let [w0z, w1z] = w01z.0;
        let q_z = c[0] * w0z + c[1] * w1z + c[2] * w2z;
        let q_zz = (w01z * X2([cz[0], cz[1]])).sum() + w2z * cz[2];
        // m r rᵀ + r (Eh)ᵀ + (Eh) rᵀ = k rᵀ + r kᵀ with k = ½ m r + Eh.
        let hm = 0.5 * m;
        let k_xy = r_xy * hm + hr_xy;
        let k_z = rz * hm + hr_z;
        let d = (r_xy * (r_xy * m + hr_xy * 2.0)).sum() + rz * (rz * m + 2.0 * hr_z);
        let [rx, ry] = r_xy.0;
        let [kx, ky] = k_xy.0;
        let s0 = k_xy * rx + r_xy * kx;
        let s1 = k_xy * ry + r_xy * ky;
        let s_z = r_xy * k_z + k_xy * rz;
        CompositeInertia {
            m_hz: X2([m, hr_z + rz * m]),
            h_xy: hr_xy + r_xy * m,
            i_c0: q0 - s0 + X2([d, 0.0]),
            i_c1: q1 - s1 + X2([0.0, d]),
            i_z: q_z - s_z,
            i_zz: X2([q_zz - 2.0 * (k_z * rz) + d, 0.0]),
        }
    }
}

impl Add for CompositeInertia {
    type Output = CompositeInertia;
    #[inline(always)]
    fn add(self, o: CompositeInertia) -> CompositeInertia {
        CompositeInertia {
            m_hz: self.m_hz + o.m_hz,
            h_xy: self.h_xy + o.h_xy,
            i_c0: self.i_c0 + o.i_c0,
            i_c1: self.i_c1 + o.i_c1,
            i_z: self.i_z + o.i_z,
            i_zz: self.i_zz + o.i_zz,
        }
    }
}

impl AddAssign for CompositeInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: CompositeInertia) {
        *self = *self + o;
    }
}

impl Mul<f64> for CompositeInertia {
    type Output = CompositeInertia;
    #[inline(always)]
    fn mul(self, s: f64) -> CompositeInertia {
        CompositeInertia {
            m_hz: self.m_hz * s,
            h_xy: self.h_xy * s,
            i_c0: self.i_c0 * s,
            i_c1: self.i_c1 * s,
            i_z: self.i_z * s,
            i_zz: self.i_zz * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body with every entry of (m, h, I) distinct and non-zero.
    fn body() -> SpatialInertia {
        let inertia_com = Matrix3::new(0.31, 0.02, -0.03, 0.02, 0.27, 0.05, -0.03, 0.05, 0.19);
        SpatialInertia::from_mass_com(2.3, Vector3::new(0.11, -0.07, 0.23), inertia_com)
    }

    #[test]
    fn round_trips_and_matches_the_spatial_inertia_operations() {
        let y = body();
        let c = CompositeInertia::from(&y);
        assert_eq!(c.to_spatial(), y);
        let x = Transform::from_xyz_rpy([0.3, -0.2, 0.45], [0.4, -1.1, 2.0]).then_rot_z(0.6f64.cos(), 0.6f64.sin());
        let want = y.transformed(&x);
        let got = c.transformed(&x).to_spatial();
        assert!((got.mass - want.mass).abs() < 1e-15);
        assert!((got.h - want.h).norm() < 1e-15, "{:?} vs {:?}", got.h, want.h);
        assert!((got.i - want.i).norm() < 1e-14, "{:?} vs {:?}", got.i, want.i);
        for kind in [JointType::Revolute, JointType::Prismatic] {
            let s = crate::algorithms::jcalc::s_motion(kind);
            let want = y.mul_motion(&s);
            let got = c.times_s(kind);
            assert!(
                (got.n - want.n).norm() < 1e-15 && (got.f - want.f).norm() < 1e-15,
                "{kind:?}"
            );
        }
        let sum = (c + c.transformed(&x)).to_spatial();
        let want = y + y.transformed(&x);
        assert!((sum.i - want.i).norm() < 1e-14 && (sum.h - want.h).norm() < 1e-15 && sum.mass == want.mass);
        assert_eq!(CompositeInertia::default().to_spatial(), SpatialInertia::zero());
    }
}
