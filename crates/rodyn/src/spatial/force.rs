//! Spatial force vectors.

use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector: moment `n` about the frame origin and force `f`, both in the axes of
/// one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin, N·m.
    pub n: Vector3<f64>,
    /// Force, N.
    pub f: Vector3<f64>,
}

impl Force {
    /// The force with moment `n` (about the frame origin) and force `f`.
    #[inline(always)]
    pub fn new(n: Vector3<f64>, f: Vector3<f64>) -> Force {
        Force { n, f }
    }

    /// The zero force.
    #[inline(always)]
    pub fn zero() -> Force {
        Force::new(Vector3::zeros(), Vector3::zeros())
    }

    /// A pure force `f` applied at the point `r` (moment r × f about the origin).
    pub fn at_point(f: Vector3<f64>, r: &Vector3<f64>) -> Force {
        Force::new(r.cross(&f), f)
    }

    /// From the six components (nx, ny, nz, fx, fy, fz).
    pub fn from_array(a: [f64; 6]) -> Force {
        Force::new(Vector3::new(a[0], a[1], a[2]), Vector3::new(a[3], a[4], a[5]))
    }

    /// The six components (nx, ny, nz, fx, fy, fz).
    pub fn to_array(&self) -> [f64; 6] {
        [self.n.x, self.n.y, self.n.z, self.f.x, self.f.y, self.f.z]
    }
}

impl Add for Force {
    type Output = Force;
    #[inline(always)]
    fn add(self, o: Force) -> Force {
        Force::new(self.n + o.n, self.f + o.f)
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline(always)]
    fn sub(self, o: Force) -> Force {
        Force::new(self.n - o.n, self.f - o.f)
    }
}

impl AddAssign for Force {
    #[inline(always)]
    fn add_assign(&mut self, o: Force) {
        self.n += o.n;
        self.f += o.f;
    }
}

impl SubAssign for Force {
    #[inline(always)]
    fn sub_assign(&mut self, o: Force) {
        self.n -= o.n;
        self.f -= o.f;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline(always)]
    fn neg(self) -> Force {
        Force::new(-self.n, -self.f)
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline(always)]
    fn mul(self, s: f64) -> Force {
        Force::new(self.n * s, self.f * s)
    }
}
