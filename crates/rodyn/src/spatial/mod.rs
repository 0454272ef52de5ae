//! Spatial (6-D) algebra in Featherstone's sense, on stack types, in compact forms.
//!
//! * [`Motion`]: a spatial motion vector (angular part `w`, linear part `v`, the velocity of the
//!   body-fixed point at the frame origin): velocities, accelerations, joint motion subspaces.
//! * [`Force`]: a spatial force vector (moment `n` about the frame origin, force `f`).
//! * [`Transform`]: a Plücker transform stored as a rotation and a translation (the pose of a
//!   child frame in its parent), applied with 3×3 operations — never as a dense 6×6 matrix.
//! * [`SpatialInertia`]: a rigid-body inertia in compact form (mass, first moment m·c, rotational
//!   inertia about the frame origin).
//! * `ArticulatedInertia` (crate-internal): a symmetric 6×6 inertia in 3×3 blocks
//!   (articulated-body inertias of the ABA), and `CoriolisBlock`, the Coriolis/centrifugal
//!   operator of the Coriolis matrix.
//!
//! Conventions (those of Pinocchio and of Featherstone's spatial_v2): a 6-vector is
//! (angular; linear); `X = Transform { rot: R, trans: p }` is the pose of frame B in frame A
//! (`x_A = R x_B + p`); [`Transform::act_motion`] and [`Transform::act_force`] map B
//! coordinates to A coordinates, the `act_inv_*` functions map A coordinates to B coordinates.

mod articulated;
mod composite;
mod coriolis_block;
mod elementary;
mod force;
mod inertia;
mod lanes;
mod motion;
#[cfg(test)]
mod tests;
mod transform;

pub(crate) use articulated::ArticulatedInertia;
pub(crate) use composite::CompositeInertia;
pub(crate) use coriolis_block::CoriolisBlock;
pub(crate) use elementary::{ElementaryAt, ElementaryTransform, ZScrew};
pub use force::Force;
pub use inertia::SpatialInertia;
pub(crate) use lanes::{PairForce, X2};
pub use motion::Motion;
pub use transform::Transform;
