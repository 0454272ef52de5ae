//! The kinematics of `rodyn::kinematics` against the definitions, on random kinematic trees with
//! random frames (random parents incl. the base, placements, axes incl. oblique ones, revolute
//! and prismatic joints) and random states:
//!
//! * forward kinematics against `Model::compose_body_poses` (plain composition of the model's
//!   placements and joint motions, no canonical frames) and the frame placements;
//! * J in the three conventions against central differences of forward kinematics;
//! * J q̇ = frame velocity; J̇ against central differences of J along q̇;
//! * J̇ q̇ + J q̈ = classical acceleration (world-aligned), and the classical acceleration against
//!   second differences of the frame origin along q(t) = q + t q̇ + t²/2 q̈;
//! * a wrench at a frame: rnea with it = rnea − Jᵀ w, in the three conventions.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{rnea, rnea_with_forces};
use rodyn::kinematics::{
    forward_kinematics, frame_acceleration, frame_jacobian, frame_jacobian_dot, frame_velocity, quaternion_xyzw,
    roll_pitch_yaw, wrench_at_frame, FrameConvention, KinematicsData,
};
use rodyn::spatial::{Force, Motion};
use rodyn::{Data, Frame, FrameKind, Inertia, Joint, JointType, Model, Transform};

#[path = "support/random_tree.rs"]
mod random_tree;
use random_tree::{random_joint, random_placement, random_vec, unit};

/// A random tree of `n` joints with a few random frames (some on the base, some at a body
/// origin, one sharing another's placement).
fn random_model(rng: &mut StdRng, n: usize) -> Model {
    let mut joints = Vec::new();
    for i in 0..n {
        joints.push(random_joint(rng, i));
    }
    let bodies = (0..n)
        .map(|_| Inertia::new(rng.gen_range(0.1..3.0), unit(rng) * 0.1, Matrix3::identity() * 0.05))
        .collect();
    let model = Model::new("random", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let mut frames: Vec<Frame> = Vec::new();
    for k in 0..rng.gen_range(1..6) {
        let parent = if rng.gen_bool(0.15) {
            None
        } else {
            Some(rng.gen_range(0..n))
        };
        let placement = match rng.gen_range(0..4) {
            0 => Transform::identity(),
            1 if !frames.is_empty() => frames[frames.len() - 1].placement,
            _ => random_placement(rng),
        };
        frames.push(Frame::new(format!("f{k}"), FrameKind::Fixed, parent, placement));
    }
    // Every body has a frame at its origin too.
    for b in 0..n {
        frames.push(Frame::new(
            format!("body{b}"),
            FrameKind::Body,
            Some(b),
            Transform::identity(),
        ));
    }
    model.with_frames(frames).unwrap()
}

fn axpy(q: &[f64], t: f64, d: &[f64]) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + t * b).collect()
}

/// max |a − b| / (1 + max |b|).
fn err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let e = err(a, b);
    prop_assert!(e <= tol, "{what}: error {e:.3e} > {tol:e}\n got  {a:?}\n want {b:?}");
    Ok(())
}

/// (linear, angular) of a motion as a 6-vector, linear first (the Jacobian's rows).
fn lin_ang(m: &Motion) -> Vector6<f64> {
    Vector6::new(m.v.x, m.v.y, m.v.z, m.w.x, m.w.y, m.w.z)
}

/// The world pose of frame `f` by plain composition of the model's placements.
fn frame_pose_reference(model: &Model, q: &[f64], f: usize) -> Transform {
    let frame = &model.frames()[f];
    match frame.parent {
        Some(b) => model.compose_body_poses(q)[b].compose(&frame.placement),
        None => frame.placement,
    }
}

/// ω from a rotation's central difference: the axial vector of Ṙ Rᵀ.
fn angular(r_plus: &Matrix3<f64>, r_minus: &Matrix3<f64>, r: &Matrix3<f64>, h: f64) -> Vector3<f64> {
    let w = (r_plus - r_minus) / (2.0 * h) * r.transpose();
    Vector3::new(w[(2, 1)] - w[(1, 2)], w[(0, 2)] - w[(2, 0)], w[(1, 0)] - w[(0, 1)]) / 2.0
}

/// The velocity of frame `f` along the path q + t·qd at t = 0 by central differences of the pose,
/// in `convention`, as (linear; angular).
fn velocity_fd(model: &Model, q: &[f64], qd: &[f64], f: usize, convention: FrameConvention) -> Vector6<f64> {
    let h = 1e-6;
    let pose = frame_pose_reference(model, q, f);
    let plus = frame_pose_reference(model, &axpy(q, h, qd), f);
    let minus = frame_pose_reference(model, &axpy(q, -h, qd), f);
    let w = angular(&plus.rot, &minus.rot, &pose.rot, h);
    let pd = (plus.trans - minus.trans) / (2.0 * h);
    let (lin, ang) = match convention {
        FrameConvention::WorldAligned => (pd, w),
        FrameConvention::Local => (pose.rot.transpose() * pd, pose.rot.transpose() * w),
        // The body point at the world origin: ṗ + ω × (0 − p).
        FrameConvention::World => (pd - w.cross(&pose.trans), w),
    };
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

fn check_model(model: &Model, rng: &mut StdRng) -> Result<(), TestCaseError> {
    let n = model.nv();
    let mut kd = KinematicsData::new(model);
    let mut data = Data::new(model);
    let nf = model.frames().len();
    for _ in 0..2 {
        let q = random_vec(rng, n, 3.2);
        let qd = random_vec(rng, n, 2.0);
        let qdd = random_vec(rng, n, 2.0);

        // Forward kinematics against plain composition.
        let reference = model.compose_body_poses(&q);
        let poses = forward_kinematics(model, &mut kd, &q).to_vec();
        for (b, want) in reference.iter().enumerate() {
            let got = kd.body_pose(b);
            close(
                &format!("body {b} rotation"),
                got.rot.as_slice(),
                want.rot.as_slice(),
                1e-12,
            )?;
            close(
                &format!("body {b} position"),
                got.trans.as_slice(),
                want.trans.as_slice(),
                1e-12,
            )?;
        }
        for (f, pose) in poses.iter().enumerate() {
            let want = frame_pose_reference(model, &q, f);
            close(
                &format!("frame {f} rotation"),
                pose.rot.as_slice(),
                want.rot.as_slice(),
                1e-12,
            )?;
            close(
                &format!("frame {f} position"),
                pose.trans.as_slice(),
                want.trans.as_slice(),
                1e-12,
            )?;
        }

        for f in 0..nf {
            let what = |s: &str, c: FrameConvention| format!("frame {f} ({}): {s}", c.name());
            let pose = frame_pose_reference(model, &q, f);
            let mut jac = Vec::new();
            for c in FrameConvention::ALL {
                let j = frame_jacobian(model, &mut kd, &q, f, c).clone();
                prop_assert_eq!(j.shape(), (6, n));
                close(
                    &what("pose after jacobian", c),
                    kd.frame_pose(f).trans.as_slice(),
                    pose.trans.as_slice(),
                    1e-12,
                )?;
                // Column k against the differences of forward kinematics along e_k.
                for k in 0..n {
                    let mut e = vec![0.0; n];
                    e[k] = 1.0;
                    let fd = velocity_fd(model, &q, &e, f, c);
                    close(
                        &what(&format!("J column {k}"), c),
                        j.column(k).as_slice(),
                        fd.as_slice(),
                        1e-7,
                    )?;
                }
                // J q̇ = the frame velocity.
                let v = frame_velocity(model, &mut kd, &q, &qd, f, c);
                let jqd = &j * DVector::from_column_slice(&qd);
                close(
                    &what("J qd = velocity", c),
                    lin_ang(&v).as_slice(),
                    jqd.as_slice(),
                    1e-11,
                )?;
                // J̇ against the differences of J along q̇, and J from the same call.
                let (j2, jd) = frame_jacobian_dot(model, &mut kd, &q, &qd, f, c);
                let (j2, jd) = (j2.clone(), jd.clone());
                close(&what("J of jacobian_dot", c), j2.as_slice(), j.as_slice(), 0.0)?;
                let h = 1e-6;
                let jp = frame_jacobian(model, &mut kd, &axpy(&q, h, &qd), f, c).clone();
                let jm = frame_jacobian(model, &mut kd, &axpy(&q, -h, &qd), f, c).clone();
                let jd_fd = (jp - jm) / (2.0 * h);
                close(&what("Jdot", c), jd.as_slice(), jd_fd.as_slice(), 1e-7)?;
                jac.push((c, j, jd));
            }

            // Classical acceleration: J̇ q̇ + J q̈ world-aligned; Rᵀ of it local; second
            // differences of the body point's path in each convention.
            let (qdv, qddv) = (DVector::from_column_slice(&qd), DVector::from_column_slice(&qdd));
            let (_, j, jd) = &jac[0];
            let wa = frame_acceleration(model, &mut kd, &q, &qd, &qdd, f, FrameConvention::WorldAligned);
            close(
                &format!("frame {f}: Jdot qd + J qdd = classical acceleration"),
                lin_ang(&wa).as_slice(),
                (jd * &qdv + j * &qddv).as_slice(),
                1e-11,
            )?;
            let local = frame_acceleration(model, &mut kd, &q, &qd, &qdd, f, FrameConvention::Local);
            let rt = pose.rot.transpose();
            let want = Motion::new(rt * wa.w, rt * wa.v);
            close(
                &format!("frame {f}: local acceleration"),
                lin_ang(&local).as_slice(),
                lin_ang(&want).as_slice(),
                1e-12,
            )?;
            // The body points at the frame origin and at the world origin along q(t).
            let h = 1e-4;
            let at = |t: f64| -> Vec<f64> { (0..n).map(|k| q[k] + t * qd[k] + 0.5 * t * t * qdd[k]).collect() };
            let (pp, pm) = (
                frame_pose_reference(model, &at(h), f),
                frame_pose_reference(model, &at(-h), f),
            );
            let point_acc = |x: Vector3<f64>| {
                let local = pose.inverse().apply(&x);
                (pp.apply(&local) - 2.0 * x + pm.apply(&local)) / (h * h)
            };
            close(
                &format!("frame {f}: p̈"),
                wa.v.as_slice(),
                point_acc(pose.trans).as_slice(),
                1e-5,
            )?;
            let world = frame_acceleration(model, &mut kd, &q, &qd, &qdd, f, FrameConvention::World);
            close(
                &format!("frame {f}: world-origin acceleration"),
                world.v.as_slice(),
                point_acc(Vector3::zeros()).as_slice(),
                1e-5,
            )?;
            prop_assert!((world.w - wa.w).norm() < 1e-12);
            // ω̇ by differences of ω along the path (q̇(t) = q̇ + t q̈).
            let wp = frame_velocity(
                model,
                &mut kd,
                &at(h),
                &axpy(&qd, h, &qdd),
                f,
                FrameConvention::WorldAligned,
            )
            .w;
            let wm = frame_velocity(
                model,
                &mut kd,
                &at(-h),
                &axpy(&qd, -h, &qdd),
                f,
                FrameConvention::WorldAligned,
            )
            .w;
            close(
                &format!("frame {f}: ω̇"),
                wa.w.as_slice(),
                ((wp - wm) / (2.0 * h)).as_slice(),
                1e-6,
            )?;

            // A wrench at the frame: rnea with it = rnea − Jᵀ (f, n).
            let tau = rnea(model, &mut data, &q, &qd, &qdd).clone();
            for (c, j, _) in &jac {
                let w = Force::new(unit(rng) * 2.0, unit(rng) * 5.0);
                let mut fext = vec![Force::zero(); n];
                match wrench_at_frame(model, &mut kd, &q, f, &w, *c) {
                    Some((b, force)) => fext[b] += force,
                    None => prop_assert!(model.frames()[f].parent.is_none()),
                }
                let with = rnea_with_forces(model, &mut data, &q, &qd, &qdd, &fext).clone();
                let wv = Vector6::new(w.f.x, w.f.y, w.f.z, w.n.x, w.n.y, w.n.z);
                let want = &tau - j.transpose() * DVector::from_column_slice(wv.as_slice());
                close(
                    &format!("frame {f} ({}): wrench", c.name()),
                    with.as_slice(),
                    want.as_slice(),
                    1e-10,
                )?;
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn kinematics_match_the_definitions(seed in any::<u64>(), n in 1usize..8) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        check_model(&model, &mut rng)?;
    }
}

/// A two-link planar arm (links 1 m, revolute about z), with a tool frame at the tip: the
/// lecture's closed forms p = (c1 + c12, s1 + s12), J = [[−s1 − s12, −s12], [c1 + c12, c12]].
#[test]
fn planar_two_link_closed_form() {
    let joints = vec![
        Joint::revolute("j1", None, Transform::identity(), Vector3::z()),
        Joint::revolute("j2", Some(0), Transform::translation(1.0, 0.0, 0.0), Vector3::z()),
    ];
    let model = Model::new(
        "planar",
        joints,
        vec![Inertia::point(1.0, Vector3::x()); 2],
        Vector3::zeros(),
    )
    .unwrap()
    .with_frames(vec![Frame::new(
        "tip",
        FrameKind::Tool,
        Some(1),
        Transform::translation(1.0, 0.0, 0.0),
    )])
    .unwrap();
    let mut kd = KinematicsData::new(&model);
    let (q1, q2) = (0.3_f64, -1.1_f64);
    let q = [q1, q2];
    let tip = forward_kinematics(&model, &mut kd, &q)[0];
    let (c1, s1, c12, s12) = (q1.cos(), q1.sin(), (q1 + q2).cos(), (q1 + q2).sin());
    assert!((tip.trans - Vector3::new(c1 + c12, s1 + s12, 0.0)).norm() < 1e-15);
    assert!((roll_pitch_yaw(&tip.rot)[2] - (q1 + q2)).abs() < 1e-15);
    let qt = quaternion_xyzw(&tip.rot);
    let half = (q1 + q2) / 2.0;
    // w ≥ 0 is chosen: (0, 0, sin, cos) of the half angle, up to the overall sign.
    let sign = if half.cos() < 0.0 { -1.0 } else { 1.0 };
    let want = [0.0, 0.0, sign * half.sin(), sign * half.cos()];
    assert!(qt.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15), "{qt:?}");
    let f = model.frame_id("tip").unwrap();
    let j = frame_jacobian(&model, &mut kd, &q, f, FrameConvention::WorldAligned);
    #[rustfmt::skip]
    let want = DMatrix::from_row_slice(6, 2, &[
        -s1 - s12, -s12,
        c1 + c12, c12,
        0.0, 0.0,
        0.0, 0.0,
        0.0, 0.0,
        1.0, 1.0,
    ]);
    assert!((j - want).amax() < 1e-15, "{j}");
}

#[test]
fn quaternion_and_rpy_invert_the_urdf_rotation() {
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..200 {
        let rpy = [
            rng.gen_range(-3.1..3.1),
            rng.gen_range(-1.5..1.5),
            rng.gen_range(-3.1..3.1),
        ];
        let t = Transform::from_xyz_rpy([0.0; 3], rpy);
        let back = roll_pitch_yaw(&t.rot);
        assert!(
            rpy.iter().zip(back).all(|(a, b)| (a - b).abs() < 1e-12),
            "{rpy:?} {back:?}"
        );
        let [x, y, z, w] = quaternion_xyzw(&t.rot);
        assert!(w >= 0.0 && ((x * x + y * y + z * z + w * w) - 1.0).abs() < 1e-14);
        let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        assert!((r.to_rotation_matrix().matrix() - t.rot).amax() < 1e-14);
    }
}

#[test]
fn a_workspace_serves_one_model_only() {
    let mut rng = StdRng::seed_from_u64(1);
    let (a, b) = (random_model(&mut rng, 3), random_model(&mut rng, 3));
    let mut kd = KinematicsData::new(&a);
    assert!(kd.is_for(&a) && kd.is_for(&a.clone()) && !kd.is_for(&b));
    let e = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        forward_kinematics(&b, &mut kd, &[0.0; 3]);
    }))
    .unwrap_err();
    let message = e.downcast_ref::<String>().unwrap();
    assert!(message.contains("KinematicsData made for model `random`"), "{message}");
}

#[test]
fn frame_conventions_parse_their_names() {
    for c in FrameConvention::ALL {
        assert_eq!(FrameConvention::parse(c.name()), Some(c));
    }
    assert_eq!(FrameConvention::parse("LOCAL"), None);
    assert_eq!(FrameConvention::default(), FrameConvention::WorldAligned);
    assert_eq!(JointType::Revolute.name(), "revolute");
}
