//! The composite rigid-body inertias of the CRBA as ten numbers, and their change of frame
//! through the elementary transforms of [`super::elementary::ElementaryTransform`]: a rotation about the z
//! or the x axis, a translation in the xy plane or along z — each a few multiplications, where a
//! general rotation and translation costs about a hundred.

use super::force::Force;
use super::inertia::SpatialInertia;
use super::motion::Motion;
use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Mul};

/// A rigid-body (or composite) spatial inertia, the same quantity as [`SpatialInertia`] (mass
/// m, first moment h = m c, rotational inertia I about the frame origin), with the symmetric I
/// as its six independent entries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CompositeInertia {
    /// Mass, kg.
    m: f64,
    /// First moment h = m c, kg·m.
    hx: f64,
    hy: f64,
    hz: f64,
    /// Rotational inertia about the origin, kg·m².
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixy: f64,
    ixz: f64,
    iyz: f64,
}

impl From<&SpatialInertia> for CompositeInertia {
    fn from(y: &SpatialInertia) -> CompositeInertia {
        let i = &y.i;
        CompositeInertia {
            m: y.mass,
            hx: y.h.x,
            hy: y.h.y,
            hz: y.h.z,
            ixx: i[(0, 0)],
            iyy: i[(1, 1)],
            izz: i[(2, 2)],
            ixy: i[(0, 1)],
            ixz: i[(0, 2)],
            iyz: i[(1, 2)],
        }
    }
}

/// (c₂, s₂) = (cos 2θ, sin 2θ) from (c, s) = (cos θ, sin θ).
#[inline(always)]
pub(crate) fn double_angle(c: f64, s: f64) -> (f64, f64) {
    ((c - s) * (c + s), 2.0 * c * s)
}

impl CompositeInertia {
    /// The same inertia as a [`SpatialInertia`].
    #[cfg(test)]
    pub(crate) fn to_spatial(self) -> SpatialInertia {
        SpatialInertia {
            mass: self.m,
            h: Vector3::new(self.hx, self.hy, self.hz),
            i: nalgebra::Matrix3::new(
                self.ixx, self.ixy, self.ixz, self.ixy, self.iyy, self.iyz, self.ixz, self.iyz, self.izz,
            ),
        }
    }

    /// I (e_z, 0), the column of the 6×6 inertia along a unit rotation about z:
    /// (I e_z, −h × e_z) = ((I_xz, I_yz, I_zz), (−h_y, h_x, 0)).
    #[inline(always)]
    pub(crate) fn times_rot_z(&self) -> Force {
        Force::new(
            Vector3::new(self.ixz, self.iyz, self.izz),
            Vector3::new(-self.hy, self.hx, 0.0),
        )
    }

    /// I (0, e_z), the column of the 6×6 inertia along a unit translation along z:
    /// (h × e_z, m e_z) = ((h_y, −h_x, 0), (0, 0, m)).
    #[inline(always)]
    pub(crate) fn times_trans_z(&self) -> Force {
        Force::new(Vector3::new(self.hy, -self.hx, 0.0), Vector3::new(0.0, 0.0, self.m))
    }

    /// uᵀ I u = ωᵀ I ω + 2 ω·(h × v) + m v·v for the motion u = (ω, v) (twice the kinetic
    /// energy at velocity u).
    #[inline(always)]
    pub(crate) fn quadratic(&self, u: &Motion) -> f64 {
        let (w, v) = (&u.w, &u.v);
        let iw = Vector3::new(
            self.ixx * w.x + self.ixy * w.y + self.ixz * w.z,
            self.ixy * w.x + self.iyy * w.y + self.iyz * w.z,
            self.ixz * w.x + self.iyz * w.y + self.izz * w.z,
        );
        let h = Vector3::new(self.hx, self.hy, self.hz);
        w.dot(&iw) + 2.0 * w.dot(&h.cross(v)) + self.m * v.norm_squared()
    }

    // The elementary changes of frame: with `self` in frame B and ᴬT_B the named transform, the
    // inertia in frame A (Featherstone's ᴬX_B* I ᴮX_A). For a rotation E: h' = E h, I' = E I Eᵀ;
    // for a translation r: h' = h + m r, I' = I + (m r·r + 2 r·h) 1 − (k rᵀ + r kᵀ),
    // k = ½ m r + h.

    /// ᴬT_B = Rz(θ), given (c, s) = (cos θ, sin θ) and (c₂, s₂) of 2θ: (h_x, h_y) and
    /// (I_xz, I_yz) turn by θ, the xy block's deviatoric part ((I_xx − I_yy)/2, I_xy) by 2θ.
    #[inline(always)]
    pub(crate) fn rotated_z(&self, c: f64, s: f64, c2: f64, s2: f64) -> CompositeInertia {
        let mean = 0.5 * (self.ixx + self.iyy);
        let dev = 0.5 * (self.ixx - self.iyy);
        let dev_r = c2 * dev - s2 * self.ixy;
        CompositeInertia {
            m: self.m,
            hx: c * self.hx - s * self.hy,
            hy: s * self.hx + c * self.hy,
            hz: self.hz,
            ixx: mean + dev_r,
            iyy: mean - dev_r,
            izz: self.izz,
            ixy: s2 * dev + c2 * self.ixy,
            ixz: c * self.ixz - s * self.iyz,
            iyz: s * self.ixz + c * self.iyz,
        }
    }

    /// ᴬT_B = Rx(α), given (c, s) of α and (c₂, s₂) of 2α: as [`Self::rotated_z`] with the axes
    /// (y, z, x) for (x, y, z).
    #[inline(always)]
    pub(crate) fn rotated_x(&self, c: f64, s: f64, c2: f64, s2: f64) -> CompositeInertia {
        let mean = 0.5 * (self.iyy + self.izz);
        let dev = 0.5 * (self.iyy - self.izz);
        let dev_r = c2 * dev - s2 * self.iyz;
        CompositeInertia {
            m: self.m,
            hx: self.hx,
            hy: c * self.hy - s * self.hz,
            hz: s * self.hy + c * self.hz,
            ixx: self.ixx,
            iyy: mean + dev_r,
            izz: mean - dev_r,
            ixy: c * self.ixy - s * self.ixz,
            ixz: s * self.ixy + c * self.ixz,
            iyz: s2 * dev + c2 * self.iyz,
        }
    }

    /// ᴬT_B = a translation by (a, b, 0).
    #[inline(always)]
    pub(crate) fn translated_xy(&self, a: f64, b: f64) -> CompositeInertia {
        // k = ½ m r + h; the diagonal gains m r·r + 2 r·h = 2 r·k, less 2 k_x a on xx and
        // 2 k_y b on yy.
        let (kx, ky) = (0.5 * self.m * a + self.hx, 0.5 * self.m * b + self.hy);
        let (ka, kb) = (2.0 * kx * a, 2.0 * ky * b);
        let d = ka + kb;
        CompositeInertia {
            m: self.m,
            hx: self.hx + self.m * a,
            hy: self.hy + self.m * b,
            hz: self.hz,
            ixx: self.ixx + kb,
            iyy: self.iyy + ka,
            izz: self.izz + d,
            ixy: self.ixy - (kx * b + ky * a),
            ixz: self.ixz - self.hz * a,
            iyz: self.iyz - self.hz * b,
        }
    }

    /// ᴬT_B = a translation by d along z.
    #[inline(always)]
    pub(crate) fn translated_z(&self, d: f64) -> CompositeInertia {
        let e = d * (self.m * d + 2.0 * self.hz);
        CompositeInertia {
            m: self.m,
            hx: self.hx,
            hy: self.hy,
            hz: self.hz + self.m * d,
            ixx: self.ixx + e,
            iyy: self.iyy + e,
            izz: self.izz,
            ixy: self.ixy,
            ixz: self.ixz - self.hx * d,
            iyz: self.iyz - self.hy * d,
        }
    }
}

impl Add for CompositeInertia {
    type Output = CompositeInertia;
    #[inline(always)]
    fn add(self, o: CompositeInertia) -> CompositeInertia {
        CompositeInertia {
            m: self.m + o.m,
            hx: self.hx + o.hx,
            hy: self.hy + o.hy,
            hz: self.hz + o.hz,
            ixx: self.ixx + o.ixx,
            iyy: self.iyy + o.iyy,
            izz: self.izz + o.izz,
            ixy: self.ixy + o.ixy,
            ixz: self.ixz + o.ixz,
            iyz: self.iyz + o.iyz,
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
            m: self.m * s,
            hx: self.hx * s,
            hy: self.hy * s,
            hz: self.hz * s,
            ixx: self.ixx * s,
            iyy: self.iyy * s,
            izz: self.izz * s,
            ixy: self.ixy * s,
            ixz: self.ixz * s,
            iyz: self.iyz * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Transform;
    use nalgebra::Matrix3;

    /// A body with every entry of (m, h, I) distinct and non-zero.
    fn body() -> SpatialInertia {
        let inertia_com = Matrix3::new(0.31, 0.02, -0.03, 0.02, 0.27, 0.05, -0.03, 0.05, 0.19);
        SpatialInertia::from_mass_com(2.3, Vector3::new(0.11, -0.07, 0.23), inertia_com)
    }

    fn assert_close(got: &CompositeInertia, want: &SpatialInertia, what: &str) {
        let got = got.to_spatial();
        assert!((got.mass - want.mass).abs() < 1e-15, "{what}");
        assert!((got.h - want.h).norm() < 1e-15, "{what}: {:?} vs {:?}", got.h, want.h);
        assert!((got.i - want.i).norm() < 1e-14, "{what}: {:?} vs {:?}", got.i, want.i);
    }

    #[test]
    fn elementary_changes_of_frame_match_the_general_transform() {
        let y = body();
        let c = CompositeInertia::from(&y);
        assert_eq!(c.to_spatial(), y);
        for angle in [0.0, 0.6, -2.3, std::f64::consts::FRAC_PI_2] {
            let (co, si) = (angle.cos(), angle.sin());
            let (c2, s2) = double_angle(co, si);
            assert_close(
                &c.rotated_z(co, si, c2, s2),
                &y.transformed(&Transform::rot_z(angle)),
                "Rz",
            );
            assert_close(
                &c.rotated_x(co, si, c2, s2),
                &y.transformed(&Transform::rot_x(angle)),
                "Rx",
            );
        }
        assert_close(
            &c.translated_xy(0.3, -0.45),
            &y.transformed(&Transform::translation(0.3, -0.45, 0.0)),
            "Txy",
        );
        assert_close(
            &c.translated_z(-0.7),
            &y.transformed(&Transform::translation(0.0, 0.0, -0.7)),
            "Tz",
        );
        let (rz, tz) = (
            Motion::new(Vector3::z(), Vector3::zeros()),
            Motion::new(Vector3::zeros(), Vector3::z()),
        );
        for (got, s) in [(c.times_rot_z(), rz), (c.times_trans_z(), tz)] {
            let want = y.mul_motion(&s);
            assert!(
                (got.n - want.n).norm() < 1e-15 && (got.f - want.f).norm() < 1e-15,
                "{s:?}"
            );
        }
        let u = Motion::new(Vector3::new(0.3, -0.8, 0.5), Vector3::new(-1.1, 0.4, 0.9));
        assert!((c.quadratic(&u) - u.dot(&y.mul_motion(&u))).abs() < 1e-14);
        let sum = (c + c.translated_z(0.2) * 2.0).to_spatial();
        let shifted = y.transformed(&Transform::translation(0.0, 0.0, 0.2));
        assert!((sum.i - (y.i + shifted.i * 2.0)).norm() < 1e-14 && (sum.mass - 3.0 * y.mass).abs() < 1e-15);
        assert_eq!(CompositeInertia::default().to_spatial(), SpatialInertia::zero());
    }
}
