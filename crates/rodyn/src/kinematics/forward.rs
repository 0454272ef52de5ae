//! Forward kinematics: the world pose of every body and frame,
//!
//! ```text
//! ⁰T'_i = ⁰T'_λ · ^λT'_i(q_i)       (canonical body frames, slot 0 the base: ⁰T'_0 = 1)
//! ⁰T_i  = ⁰T'_i · Q_iᵀ              (the model's body frame of joint i)
//! ⁰T_f  = ⁰T_b · ᵇT_f               (frame f on body b; a constant on the base)
//! ```
//!
//! and the pass along one body's path from the base that the frame functions share.

use super::data::KinematicsData;
use crate::algorithms::sincos::{joint_sin_cos, sin_cos_all};
use crate::model::joint::s_motion;
use crate::model::{FrameSource, Model};
use crate::spatial::{Motion, Transform};

/// The world poses of all bodies (the model's body frames) and all frames at `q` (rad or m,
/// length nv), into `kd` (read them with [`KinematicsData::body_pose`] and
/// [`KinematicsData::frame_pose`]). Returns the frame poses, in [`Model::frames`] order.
///
/// # Panics
/// If `kd` was not made for `model`; on a `q` shorter than nv.
pub fn forward_kinematics<'a>(model: &Model, kd: &'a mut KinematicsData, q: &[f64]) -> &'a [Transform] {
    kd.check_model(model);
    let n = model.nv();
    debug_assert_eq!(q.len(), n);
    let joints = &model.tree().joints[..=n];
    let table = model.frame_table();
    let KinematicsData {
        sin,
        cos,
        oxc,
        body_poses,
        frame_poses,
        ..
    } = kd;
    joint_sin_cos(model, q, sin, cos);
    let oxc = &mut oxc[..=n];
    oxc[0] = Transform::identity();
    for i in 1..=n {
        let j = &joints[i];
        let local = j.pose_in_parent(q[i - 1], sin[i - 1], cos[i - 1]);
        oxc[i] = oxc[j.parent].compose(&local);
    }
    for ((pose, placement), oxc) in body_poses.iter_mut().zip(&table.bodies).zip(&oxc[1..]) {
        *pose = placement.after(oxc);
    }
    for k in 0..frame_poses.len() {
        let c = &table.canonical[k];
        frame_poses[k] = match c.source {
            FrameSource::Body(b) => body_poses[b],
            FrameSource::Frame(e) => frame_poses[e],
            // Set by KinematicsData::new and never changed.
            FrameSource::Base => continue,
            FrameSource::Placed => c.placement.after(&oxc[c.slot]),
        };
    }
    frame_poses
}

/// The slots from the base to `slot` (both excluded / included), outward, into `kd.path`.
#[inline(always)]
fn find_path(model: &Model, kd: &mut KinematicsData, slot: usize) {
    let joints = &model.tree().joints;
    let mut len = 0;
    let mut s = slot;
    while s != 0 {
        kd.path[len] = s;
        len += 1;
        s = joints[s].parent;
    }
    kd.path[..len].reverse();
    kd.path_len = len;
}

/// The pass along the path to frame `f`'s body: the world poses of the canonical body frames on
/// it (`kd.oxc`), with `VEL` their spatial velocities and with `ACC` their spatial accelerations
/// (world coordinates, no gravity: `kd.ov`, `kd.oa`). Writes and returns the frame's world pose.
#[inline(always)]
pub(crate) fn frame_pass<const VEL: bool, const ACC: bool>(
    model: &Model,
    kd: &mut KinematicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    f: usize,
) -> Transform {
    kd.check_model(model);
    let n = model.nv();
    debug_assert!(q.len() == n && (!VEL || qd.len() == n) && (!ACC || qdd.len() == n));
    let c = model.frame_table().canonical[f];
    find_path(model, kd, c.slot);
    let joints = &model.tree().joints[..=n];
    let KinematicsData {
        sin,
        cos,
        qpath,
        oxc,
        ov,
        oa,
        path,
        path_len,
        frame_poses,
        ..
    } = kd;
    let path = &path[..*path_len];
    // Sines and cosines of the path's joints only, in path order (sin[t] of joint path[t]). Parents
    // come before children, so a path as long as its last slot is 1, 2, …, slot: its angles are
    // q's first ones; otherwise (a branch of a tree) they are gathered.
    let angles = if path.len() == c.slot {
        &q[..c.slot]
    } else {
        for (x, &i) in qpath.iter_mut().zip(path) {
            *x = q[i - 1];
        }
        &qpath[..path.len()]
    };
    sin_cos_all(angles, sin, cos);
    oxc[0] = Transform::identity();
    if VEL {
        ov[0] = Motion::zero();
    }
    if ACC {
        oa[0] = Motion::zero();
    }
    for (t, &i) in path.iter().enumerate() {
        let j = &joints[i];
        let k = i - 1;
        let p = j.parent;
        let local = j.pose_in_parent(q[k], sin[t], cos[t]);
        let pose = oxc[p].compose(&local);
        if VEL {
            let s = pose.act_motion(&s_motion(j.kind));
            let v = ov[p] + s * qd[k];
            if ACC {
                oa[i] = oa[p] + s * qdd[k] + v.cross(&s) * qd[k];
            }
            ov[i] = v;
        }
        oxc[i] = pose;
    }
    let pose = c.placement.after(&oxc[c.slot]);
    frame_poses[f] = pose;
    pose
}
