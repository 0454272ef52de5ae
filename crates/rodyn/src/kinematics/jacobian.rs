//! The Jacobian of a frame, J(q) (6 × n, rows vx, vy, vz, wx, wy, wz), from one pass along the
//! frame's path. Column k of a joint on that path, with z_k the joint axis and o_k a point on it
//! (world), p and R the frame's origin and rotation:
//!
//! ```text
//!                  revolute              prismatic
//! world-aligned    (z_k × (p − o_k), z_k)  (z_k, 0)
//! local            Rᵀ · world-aligned      (both halves)
//! world            (o_k × z_k, z_k)        (z_k, 0)
//! ```
//!
//! and zero for the joints off the path.

use super::convention::FrameConvention;
use super::data::KinematicsData;
use super::forward::frame_pass;
use crate::model::{JointType, Model};
use crate::spatial::Transform;
use nalgebra::{DMatrix, Vector3};

/// The Jacobian J(q) of frame `f` in convention `convention`, into `kd.jacobian` (6 × nv, rows
/// linear then angular: m/s and rad/s per unit q̇). Also updates the poses along the frame's path
/// ([`KinematicsData::frame_pose`] of `f`).
///
/// # Panics
/// If `kd` was not made for `model`; if `f` is not a frame of `model`; on a `q` shorter than nv.
pub fn frame_jacobian<'a>(
    model: &Model,
    kd: &'a mut KinematicsData,
    q: &[f64],
    f: usize,
    convention: FrameConvention,
) -> &'a DMatrix<f64> {
    let pose = frame_pass::<false, false>(model, kd, q, &[], &[], f);
    let joints = &model.tree().joints;
    let KinematicsData {
        jacobian,
        oxc,
        path,
        path_len,
        ..
    } = kd;
    // The storage is column-major, 6 values per column (a plain `fill` on the matrix iterates
    // element by element; the slice is one memset).
    let columns = jacobian.as_mut_slice();
    columns.fill(0.0);
    for &i in &path[..*path_len] {
        let (lin, ang) = column(joints[i].kind, &oxc[i], &pose, convention);
        write_column(columns, i - 1, &lin, &ang);
    }
    jacobian
}

/// Column `c` of a 6 × n column-major matrix := (lin, ang).
#[inline(always)]
pub(crate) fn write_column(columns: &mut [f64], c: usize, lin: &Vector3<f64>, ang: &Vector3<f64>) {
    let col = &mut columns[6 * c..6 * c + 6];
    col[..3].copy_from_slice(lin.as_slice());
    col[3..].copy_from_slice(ang.as_slice());
}

/// The (linear, angular) column of a joint of kind `kind` whose canonical body frame is at
/// `joint` (world; the axis is its z axis) for the frame at `frame` (world), in `convention`.
#[inline(always)]
pub(crate) fn column(
    kind: JointType,
    joint: &Transform,
    frame: &Transform,
    convention: FrameConvention,
) -> (Vector3<f64>, Vector3<f64>) {
    let z: Vector3<f64> = joint.rot.column(2).into_owned();
    let (lin, ang) = match kind {
        JointType::Revolute => match convention {
            FrameConvention::World => (joint.trans.cross(&z), z),
            _ => (z.cross(&(frame.trans - joint.trans)), z),
        },
        JointType::Prismatic => (z, Vector3::zeros()),
    };
    match convention {
        FrameConvention::Local => (frame.rot.tr_mul(&lin), frame.rot.tr_mul(&ang)),
        _ => (lin, ang),
    }
}
