//! The URDF loader against Pinocchio 4.1 (golden fixtures in tests/fixtures/pinocchio/, made by
//! scripts/make-pinocchio-fixtures.sh), for the five bundled robots and the synthetic ones:
//! joint order, types, parents, axes and limits against `joints.txt`; merged body inertias and
//! joint placements against `bodies.csv` (Pinocchio's model after parsing); and the potential
//! energy (kinematics, masses, centres of mass) against `energy.csv` on the 200 fixture states.

mod common;

use common::*;
use nalgebra::Vector3;
use rodyn::{JointType, Model};

/// V(q) = Σ −m_i gᵀ c_i, c_i the centre of mass of body i in the base frame.
fn potential_energy(model: &Model, q: &[f64]) -> f64 {
    let g = model.gravity();
    model
        .compose_body_poses(q)
        .iter()
        .zip(model.bodies())
        .map(|(pose, body)| -body.mass * g.dot(&pose.apply(&body.com)))
        .sum()
}

/// The unit axis of an aligned Pinocchio joint model (`...RX`, `...PY`, `...RUBZ`), else None.
fn aligned_axis(pinocchio_type: &str) -> Option<Vector3<f64>> {
    let stem = pinocchio_type.strip_prefix("JointModel")?;
    if !matches!(stem.len(), 2 | 4) || !(stem.starts_with('R') || stem.starts_with('P')) {
        return None;
    }
    match stem.chars().last()? {
        'X' => Some(Vector3::x()),
        'Y' => Some(Vector3::y()),
        'Z' => Some(Vector3::z()),
        _ => None,
    }
}

#[test]
fn joints_match_pinocchio() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let pin = read_joints(robot);
        let ours: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        let theirs: Vec<&str> = pin.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(ours, theirs, "{robot}: joint order");
        for (j, p) in model.joints().iter().zip(&pin) {
            let what = format!("{robot}: joint `{}` ({})", j.name, p.pinocchio_type);
            let parent = j.parent.map(|i| model.joints()[i].name.clone());
            assert_eq!(parent, p.parent, "{what}: parent");
            assert_eq!(j.continuous, p.continuous, "{what}: continuous");
            let kind = if p.pinocchio_type.starts_with("JointModelR") {
                JointType::Revolute
            } else if p.pinocchio_type.starts_with("JointModelP") {
                JointType::Prismatic
            } else {
                panic!("{what}: unexpected Pinocchio type");
            };
            assert_eq!(j.kind, kind, "{what}: type");
            match aligned_axis(&p.pinocchio_type) {
                Some(axis) => assert_eq!(j.axis, axis, "{what}: axis"),
                // Unaligned: an axis other than +x, +y, +z.
                None => assert!(
                    [Vector3::x(), Vector3::y(), Vector3::z()]
                        .iter()
                        .all(|a| (j.axis - a).norm() > 1e-9),
                    "{what}: axis {:?} should not be a coordinate axis",
                    j.axis.as_slice()
                ),
            }
            if j.continuous {
                assert_eq!(j.limits, None, "{what}: limits");
            } else {
                assert_eq!(j.limits, Some((p.lower, p.upper)), "{what}: limits");
            }
        }
    }
}

#[test]
fn special_joints() {
    // finger_edu: the first joint turns about −x.
    let finger = load_robot("finger_edu");
    assert_eq!(finger.joints()[0].axis, Vector3::new(-1.0, 0.0, 0.0));
    // panda: the second finger mimics the first (independent here) and moves along −y;
    // the hand is merged into the body of panda_joint7, the parent of both fingers.
    let panda = load_robot("panda");
    let j = |name: &str| panda.joints().iter().position(|j| j.name == name).unwrap();
    let f2 = &panda.joints()[j("panda_finger_joint2")];
    assert_eq!(f2.mimic.as_deref(), Some("panda_finger_joint1"));
    assert_eq!(f2.axis, Vector3::new(0.0, -1.0, 0.0));
    assert_eq!(f2.parent, Some(j("panda_joint7")));
    assert_eq!(panda.joints()[j("panda_finger_joint1")].parent, Some(j("panda_joint7")));
    assert!(
        panda.notes().iter().any(|n| n.contains("panda_finger_joint2")),
        "{:?}",
        panda.notes()
    );
    let hand_body = panda.bodies()[j("panda_joint7")];
    assert!((hand_body.mass - (0.735522 + 0.73)).abs() < 1e-12, "{}", hand_body.mass);
    // Names are the robot names.
    assert_eq!(panda.name(), "panda");
    assert_eq!(load_robot("ur5_robot").name(), "ur5");
    for robot in all_robots() {
        let m = load_robot(robot);
        assert!(m.warnings().is_empty(), "{robot}: {:?}", m.warnings());
        assert_eq!(m.gravity(), Vector3::new(0.0, 0.0, -9.81));
    }
}

#[test]
fn bodies_and_placements_match_pinocchio() {
    let mut worst = 0.0f64;
    for robot in all_robots() {
        let model = load_robot(robot);
        let pin = read_bodies(robot);
        assert_eq!(pin.len(), model.nv(), "{robot}: number of bodies");
        for ((j, b), p) in model.joints().iter().zip(model.bodies()).zip(&pin) {
            assert_eq!(j.name, p.joint, "{robot}: joint order");
            let what = format!("{robot}: joint `{}`", j.name);
            let inertia: Vec<f64> = b.inertia.transpose().iter().copied().collect(); // row-major
            let rot: Vec<f64> = j.placement.rot.transpose().iter().copied().collect();
            for (field, ours, theirs) in [
                ("mass", vec![b.mass], vec![p.mass]),
                ("com", b.com.as_slice().to_vec(), p.com.to_vec()),
                ("inertia", inertia, p.inertia.to_vec()),
                (
                    "placement.trans",
                    j.placement.trans.as_slice().to_vec(),
                    p.trans.to_vec(),
                ),
                ("placement.rot", rot, p.rot.to_vec()),
            ] {
                let e = rel_err(&ours, &theirs);
                assert!(
                    e <= 1e-12,
                    "{what}: {field}: ours {ours:?}, Pinocchio {theirs:?} (rel. error {e:.3e})"
                );
                worst = worst.max(e);
            }
        }
    }
    println!("bodies and placements: max rel. error {worst:.3e}");
}

#[test]
fn tree_mix_features() {
    let m = load_robot("tree_mix");
    let j = |name: &str| &m.joints()[m.joints().iter().position(|j| j.name == name).unwrap()];
    // No <axis>: the URDF default x. Unnormalised axes are normalised.
    assert_eq!(j("beta").axis, Vector3::x());
    assert!((j("B_slide").axis - Vector3::new(1.0, 1.0, 0.0) / 2f64.sqrt()).norm() < 1e-15);
    assert_eq!(j("delta").axis, Vector3::new(0.0, -1.0, 0.0));
    // A continuous joint's <limit> is ignored; beta's mimic is recorded, with a note.
    assert!(j("alpha").continuous && j("alpha").limits.is_none());
    assert_eq!(j("beta").mimic.as_deref(), Some("alpha"));
    assert!(
        m.notes()
            .iter()
            .any(|n| n.contains("`beta`") && n.contains("multiplier 2")),
        "{:?}",
        m.notes()
    );
    // The massless body of gamma stays massless (nothing is welded to it).
    assert_eq!(
        m.bodies()[m.joints().iter().position(|j| j.name == "gamma").unwrap()].mass,
        0.0
    );
}

#[test]
fn potential_energy_matches_pinocchio() {
    let mut report = Vec::new();
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let dir = fixture_dir(robot);
        let (sh, states) = read_csv_matrix(dir.join("states.csv"));
        let (eh, energy) = read_csv_matrix(dir.join("energy.csv"));
        assert_eq!(states.len(), 200, "{robot}: states");
        assert_eq!(energy.len(), states.len(), "{robot}: energy rows");
        let qs = columns(&sh, &states, "q", n);
        let expected = column(&eh, &energy, "potential");
        let mut worst = 0.0f64;
        for (k, (q, v)) in qs.iter().zip(&expected).enumerate() {
            let ours = potential_energy(&model, q);
            let e = rel_err(&[ours], &[*v]);
            assert!(
                e <= 1e-9,
                "{robot}: state {}: V = {ours}, Pinocchio {v} (rel. error {e:.3e})",
                k + 1
            );
            worst = worst.max(e);
        }
        report.push(format!(
            "{robot}: max rel. error of V over {} states {worst:.3e}",
            qs.len()
        ));
    }
    println!("{}", report.join("\n"));
}
