//! Once a `Data` exists, no dynamics algorithm allocates: a counting global allocator (counting
//! per thread, so the test harness's other threads do not interfere) checks every entry point.

use rodyn::algorithms::{
    aba, aba_derivatives, aba_derivatives_with_forces, aba_with_forces, coriolis_matrix, crba,
    forward_dynamics_cholesky, gravity, kinetic_energy, mass_matrix_inverse, nonlinear_effects, potential_energy, rnea,
    rnea_derivatives, rnea_derivatives_with_forces, rnea_with_forces,
};
use rodyn::algorithms::{pseudo_inertia_regressor, regressor};
use rodyn::kinematics::{
    forward_kinematics, frame_acceleration, frame_jacobian, frame_jacobian_dot, frame_velocity, wrench_at_frame,
    FrameConvention, KinematicsData,
};
use rodyn::spatial::Force;
use rodyn::{Data, Inertia, Joint, JointType, Model, Transform};

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

/// A small tree with every joint kind: a 5-joint arm with a two-finger branch.
fn model() -> Model {
    let joint = |i: usize, kind, axis, parent| {
        let placement = Transform::from_xyz_rpy([0.1, 0.02 * i as f64, 0.3], [0.3, -0.2, 0.1 * i as f64]);
        match kind {
            JointType::Revolute => Joint::revolute(format!("j{i}"), parent, placement, axis),
            JointType::Prismatic => Joint::prismatic(format!("j{i}"), parent, placement, axis),
        }
    };
    let (x, y, z) = (nalgebra::Vector3::x(), nalgebra::Vector3::y(), nalgebra::Vector3::z());
    let joints = vec![
        joint(0, JointType::Revolute, z, None),
        joint(1, JointType::Revolute, y, Some(0)),
        joint(2, JointType::Revolute, -x, Some(1)),
        joint(3, JointType::Revolute, nalgebra::Vector3::new(0.3, 0.4, 0.5), Some(2)),
        joint(4, JointType::Prismatic, y, Some(3)),
        joint(5, JointType::Prismatic, -y, Some(3)),
    ];
    let bodies = (0..joints.len())
        .map(|i| {
            Inertia::new(
                1.0 + i as f64,
                nalgebra::Vector3::new(0.05, 0.0, 0.1),
                Inertia::tensor(0.02, 0.03, 0.04, 0.001, 0.002, 0.003),
            )
        })
        .collect();
    Model::new("alloc", joints, bodies, nalgebra::Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

#[test]
fn algorithms_do_not_allocate() {
    let model = model();
    let n = model.nv();
    let mut data = Data::new(&model);
    let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.4).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
    let qdd: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
    let fext = vec![Force::from_array([0.1, 0.2, 0.3, 1.0, 2.0, 3.0]); n];

    let before = allocations();
    let mut sink = 0.0;
    for _ in 0..3 {
        sink += rnea(&model, &mut data, &q, &qd, &qdd)[0];
        sink += rnea_with_forces(&model, &mut data, &q, &qd, &qdd, &fext)[0];
        sink += gravity(&model, &mut data, &q)[0];
        sink += nonlinear_effects(&model, &mut data, &q, &qd)[0];
        sink += crba(&model, &mut data, &q)[(0, 0)];
        sink += coriolis_matrix(&model, &mut data, &q, &qd)[(0, 0)];
        sink += aba(&model, &mut data, &q, &qd, &qdd)[0];
        sink += aba_with_forces(&model, &mut data, &q, &qd, &qdd, &fext)[0];
        sink += forward_dynamics_cholesky(&model, &mut data, &q, &qd, &qdd)[0];
        sink += mass_matrix_inverse(&model, &mut data, &q)[(0, 0)];
        sink += kinetic_energy(&model, &mut data, &q, &qd);
        sink += potential_energy(&model, &mut data, &q);
        sink += rnea_derivatives(&model, &mut data, &q, &qd, &qdd).0[(0, 0)];
        sink += rnea_derivatives_with_forces(&model, &mut data, &q, &qd, &qdd, &fext).1[(0, 0)];
        sink += aba_derivatives(&model, &mut data, &q, &qd, &qdd).0[(0, 0)];
        sink += aba_derivatives_with_forces(&model, &mut data, &q, &qd, &qdd, &fext).2[(0, 0)];
        sink += regressor(&model, &mut data, &q, &qd, &qdd)[(0, 0)];
        sink += pseudo_inertia_regressor(&model, &mut data, &q, &qd, &qdd)[(0, 0)];
    }
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "the algorithms allocated {} times", after - before);

    // The kinematics, on every frame and convention.
    let mut kd = KinematicsData::new(&model);
    let mut fext = fext.clone();
    let before = allocations();
    for f in 0..model.frames().len() {
        sink += forward_kinematics(&model, &mut kd, &q)[f].trans.x;
        for c in FrameConvention::ALL {
            sink += frame_jacobian(&model, &mut kd, &q, f, c)[(0, 0)];
            sink += frame_jacobian_dot(&model, &mut kd, &q, &qd, f, c).1[(0, 0)];
            sink += frame_velocity(&model, &mut kd, &q, &qd, f, c).v.x;
            sink += frame_acceleration(&model, &mut kd, &q, &qd, &qdd, f, c).w.y;
            if let Some((b, w)) = wrench_at_frame(&model, &mut kd, &q, f, &fext[0], c) {
                fext[b] += w;
            }
        }
    }
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "the kinematics allocated {} times", after - before);

    // The counter works: Data::new allocates.
    let before = allocations();
    let data2 = Data::new(&model);
    assert!(allocations() > before);
    drop(data2);
}
