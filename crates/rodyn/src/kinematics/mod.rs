//! Kinematics of bodies and frames: forward kinematics, frame Jacobians and their time
//! derivatives, frame velocities and accelerations, and wrenches at frames as the external
//! forces of [`rnea_with_forces`](crate::algorithms::rnea_with_forces). Free functions, one file
//! each, writing into a reusable [`KinematicsData`] (nothing allocates once it exists).
//!
//! | function | computes |
//! |---|---|
//! | [`forward_kinematics`] | world poses of every body and every frame ([`KinematicsData::body_pose`], [`KinematicsData::frame_pose`]) |
//! | [`frame_jacobian`] | J(q), 6 × n, of one frame (`kd.jacobian`) |
//! | [`frame_jacobian_dot`] | J(q) and J̇(q, q̇) of one frame (`kd.jacobian`, `kd.jacobian_dot`) |
//! | [`frame_velocity`] | the frame's velocity J q̇ |
//! | [`frame_acceleration`] | the frame's classical acceleration J̇ q̇ + J q̈ (world-aligned) |
//! | [`wrench_at_frame`] | a wrench at a frame as a body force of `fext` |
//! | [`quaternion_xyzw`], [`roll_pitch_yaw`] | a rotation as a unit quaternion or URDF roll-pitch-yaw |
//!
//! **Conventions** ([`FrameConvention`], Pinocchio's `ReferenceFrame`): the six rows of a
//! Jacobian, and the components of a velocity or wrench, are **linear first**: (vx, vy, vz, wx, wy,
//! wz) for Jacobians as in Pinocchio; [`Motion`](crate::spatial::Motion) values keep rodyn's
//! (angular `w`, linear `v`) fields. With p the frame origin and R its rotation in the world:
//!
//! * [`FrameConvention::WorldAligned`] (`LOCAL_WORLD_ALIGNED`): the velocity of the frame origin
//!   ṗ and the angular velocity ω, both in world axes;
//! * [`FrameConvention::Local`] (`LOCAL`): the same in the frame's own axes, (Rᵀ ṗ, Rᵀ ω);
//! * [`FrameConvention::World`] (`WORLD`): the spatial velocity in world coordinates, (ṗ − ω × p,
//!   ω): the velocity of the body point passing through the world origin.
//!
//! Inputs are slices of length nv in model joint order (rad or m and their derivatives), checked by
//! `debug_assert!` only, as in [`crate::algorithms`]: validate untrusted input with
//! [`Model::check_vector`](crate::Model::check_vector). A frame is its index in
//! [`Model::frames`](crate::Model::frames) (see [`Model::frame_id`](crate::Model::frame_id)); an
//! index out of range panics.
//!
//! The recursions run on the canonical joint frames of the model (see [`crate::model`]); the
//! poses returned are those of the model's body frames and of the frames.

mod acceleration;
mod convention;
mod data;
mod forward;
mod jacobian;
mod jacobian_dot;
mod pose;
mod velocity;
mod wrench;

pub use acceleration::frame_acceleration;
pub use convention::FrameConvention;
pub use data::KinematicsData;
pub use forward::forward_kinematics;
pub use jacobian::frame_jacobian;
pub use jacobian_dot::frame_jacobian_dot;
pub use pose::{quaternion_xyzw, roll_pitch_yaw};
pub use velocity::frame_velocity;
pub use wrench::wrench_at_frame;
