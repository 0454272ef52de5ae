//! # rodyn — robot dynamics
//!
//! * [`model`]: the immutable kinematic tree ([`Model`]) of revolute and prismatic joints;
//!   loaded from DH tables ([`dh`]), URDF files ([`urdf`]) or by name ([`bundled`]).
//! * [`inertia`]: link mass properties, shapes, the parallel-axis theorem, pseudo-inertia.
//! * [`lagrange_euler`]: the Lagrange–Euler formulation in the lecture's notation (U, J, D, h, C),
//!   generic over the scalar.

pub mod error;
pub mod inertia;
pub mod model;
pub mod pose;
pub mod scalar;
pub mod urdf;

pub use error::{Error, Result};
pub use inertia::{Axis, Inertia, Shape};
pub use model::{Joint, JointType, Model};
pub use pose::Pose;
pub use scalar::Real;
pub mod lagrange_euler;
pub mod dh;
pub mod bundled;
pub mod algorithms;
pub mod data;
pub mod spatial;
pub use data::Data;
