//! Spatial forces as three lane pairs — (n_x, f_x), (n_y, f_y), (n_z, f_z) — so that a rotation
//! about a coordinate axis turns the moment and the force together, one 128-bit operation per
//! product (SSE2 on x86-64, NEON on aarch64, both baseline): the layout of the CRBA's force
//! columns.

use super::force::Force;
use nalgebra::Vector3;
use std::ops::{Add, Mul, Sub};

/// Two f64 lanes computed alike.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct X2(pub [f64; 2]);

impl X2 {
    /// Both lanes the second lane of `self`.
    #[inline(always)]
    pub(crate) fn hi(self) -> X2 {
        X2([self.0[1], self.0[1]])
    }

    /// Lane 0 + lane 1.
    #[inline(always)]
    pub(crate) fn sum(self) -> f64 {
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
        X2([self.0[0] * s, self.0[1] * s])
    }
}

/// A spatial force (moment n about the frame origin, force f) as the pairs (n_x, f_x),
/// (n_y, f_y), (n_z, f_z).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PairForce {
    pub x: X2,
    pub y: X2,
    pub z: X2,
}

impl From<Force> for PairForce {
    #[inline(always)]
    fn from(f: Force) -> PairForce {
        PairForce {
            x: X2([f.n.x, f.f.x]),
            y: X2([f.n.y, f.f.y]),
            z: X2([f.n.z, f.f.z]),
        }
    }
}

impl From<PairForce> for Force {
    #[inline(always)]
    fn from(p: PairForce) -> Force {
        let ([nx, fx], [ny, fy], [nz, fz]) = (p.x.0, p.y.0, p.z.0);
        Force::new(Vector3::new(nx, ny, nz), Vector3::new(fx, fy, fz))
    }
}
