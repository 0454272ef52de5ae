//! Plücker transforms stored as (rotation, translation).

use super::force::Force;
use super::motion::Motion;
use nalgebra::{Matrix3, Matrix4, Rotation3, Unit, Vector3};

/// A rigid transform of 3-D space: the pose of a frame B in a frame A, `x_A = rot · x_B + trans`
/// (`rot` a rotation matrix, `trans` in metres). It is rodyn's one rigid-transform type: joint
/// placements, body poses and the Plücker transforms between B and A coordinates of motions and
/// forces. Applying it costs two or three 3×3
/// products; the 6×6 matrix is never formed.
///
/// With E = `rot` and r = `trans`, `act_motion` is Featherstone's ᴬX_B = [[E, 0], [r̃E, E]],
/// `act_force` is ᴬX_B* = [[E, r̃E], [0, E]], and the `act_inv_*` functions are their inverses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// The rotation E: the axes of B in A coordinates (columns).
    pub rot: Matrix3<f64>,
    /// The translation r: the origin of B in A coordinates, m.
    pub trans: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::identity()
    }
}

impl Transform {
    /// The transform with rotation `rot` (must be a rotation matrix) and translation `trans` (m).
    #[inline(always)]
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Transform {
        Transform { rot, trans }
    }

    /// The identity: frames A and B coincide.
    #[inline(always)]
    pub fn identity() -> Transform {
        Transform::new(Matrix3::identity(), Vector3::zeros())
    }

    /// A pure translation by (x, y, z), m.
    pub fn translation(x: f64, y: f64, z: f64) -> Transform {
        Transform::new(Matrix3::identity(), Vector3::new(x, y, z))
    }

    /// A pure rotation by `angle` (rad) about `axis` (normalised here; must be non-zero).
    pub fn rotation(axis: &Vector3<f64>, angle: f64) -> Transform {
        let r = Rotation3::from_axis_angle(&Unit::new_normalize(*axis), angle);
        Transform::new(*r.matrix(), Vector3::zeros())
    }

    /// A pure rotation by `angle` (rad) about the x axis.
    pub fn rot_x(angle: f64) -> Transform {
        Transform::rotation(&Vector3::x(), angle)
    }

    /// A pure rotation by `angle` (rad) about the z axis.
    pub fn rot_z(angle: f64) -> Transform {
        Transform::rotation(&Vector3::z(), angle)
    }

    /// URDF `<origin xyz rpy>`: rotation R = Rz(yaw) Ry(pitch) Rx(roll) (rad), then the
    /// translation `xyz` (m).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Transform::new(*r.matrix(), Vector3::from(xyz))
    }

    /// The 4×4 homogeneous matrix [[rot, trans], [0, 1]].
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }

    /// B coordinates → A coordinates of a motion: (E w, E v + r × E w).
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rot * m.w;
        Motion::new(w, self.rot * m.v + self.trans.cross(&w))
    }

    /// A coordinates → B coordinates of a motion: (Eᵀ w, Eᵀ (v − r × w)).
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion::new(self.rot.tr_mul(&m.w), self.rot.tr_mul(&(m.v - self.trans.cross(&m.w))))
    }

    /// B coordinates → A coordinates of a force: (E n + r × E f, E f).
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let ff = self.rot * f.f;
        Force::new(self.rot * f.n + self.trans.cross(&ff), ff)
    }

    /// A coordinates → B coordinates of a force: (Eᵀ (n − r × f), Eᵀ f).
    #[inline(always)]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force::new(self.rot.tr_mul(&(f.n - self.trans.cross(&f.f))), self.rot.tr_mul(&f.f))
    }

    /// `self ∘ other`: with `self` = ᴬT_B and `other` = ᴮT_C, the pose ᴬT_C.
    #[inline(always)]
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform::new(self.rot * other.rot, self.rot * other.trans + self.trans)
    }

    /// ᴮT_A from ᴬT_B.
    #[inline(always)]
    pub fn inverse(&self) -> Transform {
        let rt = self.rot.transpose();
        Transform::new(rt, -(rt * self.trans))
    }

    /// `self ∘ Rz(angle)` given (cos, sin) of the angle: only the first two columns change.
    #[inline(always)]
    pub(crate) fn then_rot_z(&self, c: f64, s: f64) -> Transform {
        let r = &self.rot;
        let c0 = r.column(0) * c + r.column(1) * s;
        let c1 = r.column(1) * c - r.column(0) * s;
        Transform::new(Matrix3::from_columns(&[c0, c1, r.column(2).into_owned()]), self.trans)
    }

    /// `self ∘ Tz(d)`: a translation by d along the local z axis.
    #[inline(always)]
    pub(crate) fn then_trans_z(&self, d: f64) -> Transform {
        Transform::new(self.rot, self.trans + self.rot.column(2) * d)
    }

    /// A point of B in A coordinates.
    #[inline(always)]
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rot * x + self.trans
    }
}
