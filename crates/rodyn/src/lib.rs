//! # rodyn — robot dynamics
//!
//! * [`model`]: the immutable kinematic tree ([`Model`]) of revolute and prismatic joints;
//!   loaded from DH tables ([`dh`]), URDF files ([`urdf`]) or by name ([`bundled`]).
//! * [`inertia`]: link mass properties, shapes, the parallel-axis theorem, pseudo-inertia.
//! * [`lagrange_euler`]: the Lagrange–Euler formulation in the lecture's notation (U, J, D, h, C),
//!   generic over the scalar.
//! * [`algorithms`]: Featherstone's O(n) algorithms (RNEA, CRBA, ABA, ...) on [`spatial`]
//!   algebra, with the reusable workspace [`Data`].

pub mod algorithms;
pub mod bundled;
pub mod data;
pub mod dh;
pub mod error;
pub mod inertia;
pub mod lagrange_euler;
pub mod model;
pub mod pose;
pub mod scalar;
pub mod spatial;
pub mod urdf;

pub use data::Data;
pub use error::{Error, Result};
pub use inertia::{Axis, Inertia, Shape};
pub use model::{Joint, JointType, Model};
pub use pose::Pose;
pub use scalar::Real;
