//! A rotation as a unit quaternion or as URDF roll-pitch-yaw angles.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

/// The unit quaternion (x, y, z, w) of rotation matrix `rot`, with w ≥ 0.
pub fn quaternion_xyzw(rot: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rot));
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.i, s * q.j, s * q.k, s * q.w]
}

/// The roll, pitch, yaw angles (rad) of rotation matrix `rot` in the URDF convention
/// R = Rz(yaw) Ry(pitch) Rx(roll), pitch in [−π/2, π/2] (the inverse of
/// [`Transform::from_xyz_rpy`](crate::Transform::from_xyz_rpy)'s rotation).
pub fn roll_pitch_yaw(rot: &Matrix3<f64>) -> [f64; 3] {
    let (r, p, y) = Rotation3::from_matrix_unchecked(*rot).euler_angles();
    [r, p, y]
}
