//! Rigid transforms of 3-D space (rotation + translation), on stack types.

use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};

/// A rigid transform `x_parent = rot * x_child + trans`: the pose of a child frame in its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub rot: Matrix3<f64>,
    pub trans: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    pub fn identity() -> Self {
        Pose {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Pose { rot, trans }
    }
    pub fn translation(x: f64, y: f64, z: f64) -> Self {
        Pose::new(Matrix3::identity(), Vector3::new(x, y, z))
    }
    /// Rotation by `angle` (rad) about the unit vector `axis`.
    pub fn rotation(axis: &Vector3<f64>, angle: f64) -> Self {
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(*axis), angle);
        Pose::new(*r.matrix(), Vector3::zeros())
    }
    pub fn rot_x(angle: f64) -> Self {
        Self::rotation(&Vector3::x(), angle)
    }
    pub fn rot_z(angle: f64) -> Self {
        Self::rotation(&Vector3::z(), angle)
    }
    /// URDF `<origin xyz rpy>`: R = Rz(yaw) Ry(pitch) Rx(roll), then the translation.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Pose::new(*r.matrix(), Vector3::from(xyz))
    }
    /// `self ∘ other`: the pose of `other`'s child frame in `self`'s parent frame.
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose::new(self.rot * other.rot, self.rot * other.trans + self.trans)
    }
    pub fn inverse(&self) -> Pose {
        let rt = self.rot.transpose();
        Pose::new(rt, -(rt * self.trans))
    }
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rot * x + self.trans
    }
    /// The 4×4 homogeneous matrix.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }
}
