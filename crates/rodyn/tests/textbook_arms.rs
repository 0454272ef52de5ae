//! The textbook arms bundled by name (`puma560`, `puma560-akb`, `stanford`) against an
//! independent reference: Peter Corke's Robotics Toolbox for Python (`rne`, `gravload`,
//! `inertia`; golden values and the command that made them in `fixtures/rtb/`).

use rodyn::algorithms as alg;
use rodyn::bundled::{bundled, load_model, MODELS};
use rodyn::{Data, JointType, Model};
use std::path::Path;

/// One state of a fixture and the toolbox's answers.
struct Golden {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    g: Vec<f64>,
    m: Vec<f64>,
}

fn golden(name: &str) -> Vec<Golden> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/rtb/{name}.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let n = header.iter().filter(|c| c.starts_with("tau")).count();
    assert_eq!(header.len(), 5 * n + n * n, "{name}: header");
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), header.len(), "{name}: row");
            let part = |k: usize| v[k * n..(k + 1) * n].to_vec();
            Golden {
                q: part(0),
                qd: part(1),
                qdd: part(2),
                tau: part(3),
                g: part(4),
                m: v[5 * n..].to_vec(),
            }
        })
        .collect()
}

/// |a − b| ≤ tol · max(1, |b|) for every entry.
fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * y.abs().max(1.0),
            "{what}[{i}]: rodyn {x:e}, Robotics Toolbox {y:e} (difference {:e})",
            (x - y).abs()
        );
    }
}

fn check(name: &str) {
    let model = load_model(name).unwrap();
    let states = golden(name);
    assert!(states.len() >= 8, "{name}: {} states", states.len());
    let mut data = Data::new(&model);
    for (k, s) in states.iter().enumerate() {
        let at = format!("{name} state {k}");
        let tau = alg::rnea(&model, &mut data, &s.q, &s.qd, &s.qdd).as_slice().to_vec();
        close(&format!("{at}: rnea"), &tau, &s.tau, 1e-9);
        let g = alg::gravity(&model, &mut data, &s.q).as_slice().to_vec();
        close(&format!("{at}: gravity"), &g, &s.g, 1e-9);
        // M row-major from the toolbox; rodyn's is symmetric, so either order reads the same.
        let m = alg::crba(&model, &mut data, &s.q).transpose();
        close(&format!("{at}: crba"), m.as_slice(), &s.m, 1e-9);
    }
}

#[test]
fn puma560_matches_the_robotics_toolbox() {
    check("puma560");
}

#[test]
fn puma560_akb_matches_the_robotics_toolbox() {
    check("puma560-akb");
}

#[test]
fn stanford_arm_matches_the_robotics_toolbox() {
    check("stanford");
}

/// The Puma's classic number, by hand: in the zero pose (upper arm horizontal along x0, forearm
/// up) the shoulder holds 37.48 N·m and the elbow 0.249 N·m (Corke, "Robotics, Vision and
/// Control", `gravload(qz)`). Lever arms from the DH table: link 2's COM at a2 − 0.3638 =
/// 0.068 m from the shoulder axis (its y and z offsets are vertical or along the axis); link
/// 3's at a2 + a3 − 0.0203 = a2; the wrist links (0.82 + 0.34 + 0.09 kg, COMs on the vertical
/// wrist axis) at a2 + a3, i.e. a3 beyond the elbow.
#[test]
fn puma560_gravity_in_the_zero_pose_by_hand() {
    let model = load_model("puma560").unwrap();
    let (g, a2, a3) = (9.81, 0.4318, 0.0203);
    let wrist = 0.82 + 0.34 + 0.09;
    let tau2 = g * (17.4 * (a2 - 0.3638) + 4.8 * a2 + wrist * (a2 + a3));
    let tau3 = g * wrist * a3;
    let mut data = Data::new(&model);
    let got = alg::gravity(&model, &mut data, &[0.0; 6]).as_slice().to_vec();
    close("puma560 g(0)", &got, &[0.0, tau2, tau3, 0.0, 0.0, 0.0], 1e-12);
    assert!((tau2 - 37.4837).abs() < 1e-4 && (tau3 - 0.24893).abs() < 1e-5);
}

/// The three arms are bundled by name, with the kinds and limits of their sources.
#[test]
fn textbook_arms_are_bundled_by_name() {
    for (name, kinds, warned) in [
        ("puma560", "RRRRRR", true),
        ("puma560-akb", "RRRRRR", true),
        ("stanford", "RRPRRR", true),
    ] {
        assert!(MODELS.iter().any(|b| b.name == name), "{name} not in MODELS");
        let m: Model = bundled(name).expect("bundled").unwrap();
        assert_eq!(m.name(), name);
        let got: String = m
            .joints()
            .iter()
            .map(|j| match j.kind {
                JointType::Revolute => 'R',
                JointType::Prismatic => 'P',
            })
            .collect();
        assert_eq!(got, kinds, "{name}");
        // Published inertias that break the triangle inequality are loaded with a warning.
        assert_eq!(
            m.warnings().iter().any(|w| w.contains("triangle inequality")),
            warned,
            "{name}: {:?}",
            m.warnings()
        );
        assert!(rodyn::bundled::dh_source(name).is_some(), "{name} is a DH table");
    }
    let stanford = load_model("stanford").unwrap();
    assert_eq!(stanford.joints()[2].limits, Some((0.3048, 1.27)));
    let total: f64 = stanford.bodies().iter().map(|b| b.mass).sum();
    assert!((total - (9.29 + 5.01 + 4.25 + 1.08 + 0.63 + 0.51)).abs() < 1e-12);
}
