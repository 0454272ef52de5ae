//! The scalar the Lagrange–Euler engine is written over.
//!
//! `f64` gives numbers; any other type with ring operations, `sin` and `cos` (a symbolic
//! expression, a dual number) runs the very same code.

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign};
use num_traits::{One, Zero};
use std::ops::Neg;

/// A field-like scalar: ring operations, constants from `f64`, and the two transcendental
/// functions a joint transform needs.
pub trait Real:
    nalgebra::Scalar + Zero + One + ClosedAddAssign + ClosedSubAssign + ClosedMulAssign + Neg<Output = Self>
{
    /// A constant (a model parameter such as a mass or a length).
    fn from_f64(x: f64) -> Self;
    /// The sine (of a joint angle, rad).
    fn sin(&self) -> Self;
    /// The cosine (of a joint angle, rad).
    fn cos(&self) -> Self;
}

impl Real for f64 {
    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    #[inline]
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
}
