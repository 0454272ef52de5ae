//! Spatial motion vectors.

use super::force::Force;
use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial motion vector: angular part `w` and linear part `v` (the velocity of the
/// body-fixed point that coincides with the frame origin), both in the axes of one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part ω (rad/s for a velocity).
    pub w: Vector3<f64>,
    /// Linear part (m/s for a velocity): the velocity of the body point at the frame origin.
    pub v: Vector3<f64>,
}

impl Motion {
    /// The motion with angular part `w` and linear part `v`.
    #[inline(always)]
    pub fn new(w: Vector3<f64>, v: Vector3<f64>) -> Motion {
        Motion { w, v }
    }

    /// The zero motion (rest).
    #[inline(always)]
    pub fn zero() -> Motion {
        Motion::new(Vector3::zeros(), Vector3::zeros())
    }

    /// From the six components (wx, wy, wz, vx, vy, vz).
    pub fn from_array(a: [f64; 6]) -> Motion {
        Motion::new(Vector3::new(a[0], a[1], a[2]), Vector3::new(a[3], a[4], a[5]))
    }

    /// The six components (wx, wy, wz, vx, vy, vz).
    pub fn to_array(&self) -> [f64; 6] {
        [self.w.x, self.w.y, self.w.z, self.v.x, self.v.y, self.v.z]
    }

    /// The motion cross product `self × m` (Featherstone's `crm(self) * m`):
    /// (w × w', w × v' + v × w').
    #[inline(always)]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(self.w.cross(&m.w), self.w.cross(&m.v) + self.v.cross(&m.w))
    }

    /// The force cross product `self ×* f` (Featherstone's `crf(self) * f`):
    /// (w × n + v × f, w × f).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(self.w.cross(&f.n) + self.v.cross(&f.f), self.w.cross(&f.f))
    }

    /// `self × (0, 0, s; 0, 0, 0)`: the cross product with a z-axis revolute motion of rate s.
    #[inline(always)]
    pub(crate) fn cross_rz(&self, s: f64) -> Motion {
        Motion::new(
            Vector3::new(self.w.y * s, -self.w.x * s, 0.0),
            Vector3::new(self.v.y * s, -self.v.x * s, 0.0),
        )
    }

    /// `self × (0, 0, 0; 0, 0, s)`: the cross product with a z-axis prismatic motion of rate s.
    #[inline(always)]
    pub(crate) fn cross_pz(&self, s: f64) -> Motion {
        Motion::new(Vector3::zeros(), Vector3::new(self.w.y * s, -self.w.x * s, 0.0))
    }

    /// The power pairing ⟨self, f⟩ = w·n + v·f.
    #[inline(always)]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline(always)]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.w + o.w, self.v + o.v)
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline(always)]
    fn sub(self, o: Motion) -> Motion {
        Motion::new(self.w - o.w, self.v - o.v)
    }
}

impl AddAssign for Motion {
    #[inline(always)]
    fn add_assign(&mut self, o: Motion) {
        self.w += o.w;
        self.v += o.v;
    }
}

impl SubAssign for Motion {
    #[inline(always)]
    fn sub_assign(&mut self, o: Motion) {
        self.w -= o.w;
        self.v -= o.v;
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline(always)]
    fn neg(self) -> Motion {
        Motion::new(-self.w, -self.v)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline(always)]
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.w * s, self.v * s)
    }
}
