//! One robot, several descriptions: standard DH, modified (Craig) DH, URDF. Same dynamics.

use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::dh::{build_dh_model, Convention, DhRow};
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{Inertia, JointType, Model, Transform};

fn random_inertia(rng: &mut StdRng) -> Inertia {
    // A random PSD tensor satisfying the triangle inequalities: R diag(p) Rᵀ.
    let p = Vector3::new(
        rng.gen_range(0.01..0.2),
        rng.gen_range(0.01..0.2),
        rng.gen_range(0.01..0.2),
    );
    let r = Rotation3::from_euler_angles(
        rng.gen_range(-3.0..3.0),
        rng.gen_range(-1.5..1.5),
        rng.gen_range(-3.0..3.0),
    );
    let tensor = r.matrix() * Matrix3::from_diagonal(&p) * r.matrix().transpose();
    let com = Vector3::new(
        rng.gen_range(-0.3..0.3),
        rng.gen_range(-0.3..0.3),
        rng.gen_range(-0.3..0.3),
    );
    Inertia::new(rng.gen_range(0.5..5.0), com, tensor)
}

fn random_standard_rows(rng: &mut StdRng, n: usize) -> Vec<DhRow> {
    (0..n)
        .map(|i| DhRow {
            name: format!("j{}", i + 1),
            kind: if rng.gen_bool(0.3) {
                JointType::Prismatic
            } else {
                JointType::Revolute
            },
            a: rng.gen_range(-0.5..0.5),
            alpha: rng.gen_range(-3.0..3.0),
            d: rng.gen_range(-0.5..0.5),
            theta: rng.gen_range(-3.0..3.0),
            inertia: random_inertia(rng),
            limits: None,
        })
        .collect()
}

/// The same robot in Craig's convention: row i takes a_{i−1}, α_{i−1}; link i's frame moves
/// from the distal end (standard frame i) to joint i, F_mod,i = F_std,i · (Tx(a_i) Rx(α_i))⁻¹.
fn to_modified(rows: &[DhRow]) -> Vec<DhRow> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let (a, alpha) = if i == 0 {
                (0.0, 0.0)
            } else {
                (rows[i - 1].a, rows[i - 1].alpha)
            };
            let tail = Transform::translation(r.a, 0.0, 0.0).compose(&Transform::rot_x(r.alpha));
            DhRow {
                a,
                alpha,
                inertia: r.inertia.transformed(&tail),
                ..r.clone()
            }
        })
        .collect()
}

fn assert_same_dynamics(a: &Model, b: &Model, rng: &mut StdRng, what: &str) {
    let n = a.nv();
    assert_eq!(n, b.nv());
    let (mut da, mut db) = (LeData::<f64>::new(a), LeData::<f64>::new(b));
    for _ in 0..50 {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-3.0..3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let ta = le::inverse_dynamics(&mut da, &q, &qd, &qdd).clone();
        let tb = le::inverse_dynamics(&mut db, &q, &qd, &qdd).clone();
        for i in 0..n {
            assert!(
                (ta[i] - tb[i]).abs() < 1e-10 * (1.0 + ta[i].abs()),
                "{what}: tau{} {} vs {}",
                i + 1,
                ta[i],
                tb[i]
            );
            for c in 0..n {
                assert!(
                    (da.d[(i, c)] - db.d[(i, c)]).abs() < 1e-10 * (1.0 + da.d[(i, c)].abs()),
                    "{what}: D"
                );
            }
        }
        let (pa, pb) = (le::potential_energy(&da), le::potential_energy(&db));
        assert!((pa - pb).abs() < 1e-10 * (1.0 + pa.abs()), "{what}: P {pa} vs {pb}");
    }
}

#[test]
fn standard_and_modified_dh_agree() {
    let mut rng = StdRng::seed_from_u64(5);
    let g = Vector3::new(0.3, -1.0, -9.81);
    for n in 1..=7 {
        let rows = random_standard_rows(&mut rng, n);
        let std = build_dh_model("std", Convention::Standard, &rows, g).unwrap();
        let modi = build_dh_model("mod", Convention::Modified, &to_modified(&rows), g).unwrap();
        assert_same_dynamics(&std, &modi, &mut rng, &format!("{n} links"));
    }
}

#[test]
fn modified_dh_frames_are_craigs_frames() {
    // Craig: ⁰T_1 = Rx(α0) Tx(a0) Rz(θ1 + q1) Tz(d1); body 1's frame must be exactly that.
    let mut rng = StdRng::seed_from_u64(6);
    let rows = random_standard_rows(&mut rng, 2);
    let model = build_dh_model("m", Convention::Modified, &rows, Vector3::zeros()).unwrap();
    let q = [0.4, -0.2];
    let poses = model.compose_body_poses(&q);
    let r0 = &rows[0];
    let (th, d) = match r0.kind {
        JointType::Revolute => (r0.theta + q[0], r0.d),
        JointType::Prismatic => (r0.theta, r0.d + q[0]),
    };
    let want = Transform::rot_x(r0.alpha)
        .compose(&Transform::translation(r0.a, 0.0, 0.0))
        .compose(&Transform::rot_z(th))
        .compose(&Transform::translation(0.0, 0.0, d));
    assert!((poses[0].rot - want.rot).abs().max() < 1e-14);
    assert!((poses[0].trans - want.trans).abs().max() < 1e-14);
}

/// The lecture's arm as a URDF written the usual URDF way: each link frame at its proximal
/// joint, the link along +x, COM at (L/2, 0, 0). Its DH twin (models/two-link.toml) has frames
/// at the distal ends; the dynamics must be the same.
#[test]
fn urdf_and_dh_descriptions_of_the_two_link_arm_agree() {
    let (m1, m2, l1, l2, r) = (2.0, 1.2, 1.0, 0.7, 0.05);
    let link = |name: &str, m: f64, l: f64| {
        let ixx = m * r * r / 2.0;
        let iyy = m * l * l / 12.0 + m * r * r / 4.0;
        format!(
            r#"<link name="{name}"><inertial><origin xyz="{} 0 0" rpy="0 0 0"/><mass value="{m}"/>
               <inertia ixx="{ixx}" iyy="{iyy}" izz="{iyy}" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
            l / 2.0
        )
    };
    let urdf = format!(
        r#"<robot name="two-link-urdf">
             <link name="base"/>
             {}
             {}
             <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
               <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
             <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
               <origin xyz="{l1} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
           </robot>"#,
        link("upper", m1, l1),
        link("fore", m2, l2)
    );
    let from_urdf = rodyn::urdf::load_urdf_str(&urdf, "inline")
        .unwrap()
        .with_gravity(Vector3::new(0.0, -9.81, 0.0))
        .unwrap();
    let from_dh = rodyn::bundled::load_model("two-link").unwrap();
    let mut rng = StdRng::seed_from_u64(8);
    assert_same_dynamics(&from_dh, &from_urdf, &mut rng, "URDF vs DH");
}

/// A random DH arm written as a URDF (joint origins from the DH transforms, inertials in the
/// link frames with rotated principal axes via rpy) loads to the same dynamics.
#[test]
fn random_dh_arms_written_as_urdf_agree() {
    let mut rng = StdRng::seed_from_u64(9);
    let g = Vector3::new(0.0, 0.0, -9.81);
    for n in 1..=6 {
        let rows = random_standard_rows(&mut rng, n);
        let dh = build_dh_model("dh", Convention::Standard, &rows, g).unwrap();
        let mut xml = String::from("<robot name=\"r\"><link name=\"l0\"/>");
        for (i, j) in dh.joints().iter().enumerate() {
            let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(j.placement.rot).euler_angles();
            let t = j.placement.trans;
            let b = &dh.bodies()[i];
            // Inertial frame: at the COM, axes along the principal axes.
            let eig = b.inertia.symmetric_eigen();
            let mut rot = eig.eigenvectors;
            if rot.determinant() < 0.0 {
                rot.column_mut(0).neg_mut();
            }
            let (r2, p2, y2) = Rotation3::from_matrix_unchecked(rot).euler_angles();
            let kind = if j.kind == JointType::Prismatic {
                "prismatic"
            } else {
                "revolute"
            };
            xml += &format!(
                r#"<link name="l{k}"><inertial><origin xyz="{} {} {}" rpy="{r2} {p2} {y2}"/><mass value="{}"/>
                   <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
                   <joint name="j{k}" type="{kind}"><parent link="l{i}"/><child link="l{k}"/>
                   <origin xyz="{} {} {}" rpy="{roll} {pitch} {yaw}"/><axis xyz="0 0 1"/>
                   <limit lower="-10" upper="10" effort="1" velocity="1"/></joint>"#,
                b.com[0],
                b.com[1],
                b.com[2],
                b.mass,
                eig.eigenvalues[0],
                eig.eigenvalues[1],
                eig.eigenvalues[2],
                t[0],
                t[1],
                t[2],
                k = i + 1,
            );
        }
        xml += "</robot>";
        let urdf = rodyn::urdf::load_urdf_str(&xml, "generated").unwrap();
        assert_same_dynamics(&dh, &urdf, &mut rng, &format!("{n}-link URDF"));
    }
}
