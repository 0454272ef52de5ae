//! Frames and kinematics against Pinocchio 4.1 (golden fixtures in tests/fixtures/pinocchio/,
//! made by scripts/make-pinocchio-fixtures.sh): the URDF loader's frames against `frames.csv`
//! (names, order, kinds, parent joints), and for the frames of `frame/*.csv` on the first 40
//! fixture states: the world pose (forward kinematics and the Jacobian's pass), the Jacobian
//! (LOCAL_WORLD_ALIGNED, and the local and world ones derived from it by the frame's pose) and J̇,
//! to 1e-9 relative.

mod common;

use common::*;
use nalgebra::{DMatrix, Matrix3, Vector3};
use rodyn::kinematics::{forward_kinematics, frame_jacobian, frame_jacobian_dot, FrameConvention, KinematicsData};
use rodyn::FrameKind;

const TOL: f64 = 1e-9;

/// The rows of `frames.csv`: (name, parent joint, Pinocchio type).
fn read_frames(robot: &str) -> Vec<(String, String, String)> {
    let path = fixture_dir(robot).join("frames.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|l| !l.is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 3, "{}: {l:?}", path.display());
            (f[0].to_string(), f[1].to_string(), f[2].to_string())
        })
        .collect()
}

#[test]
fn urdf_frames_are_pinocchio_frames() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let pin = read_frames(robot);
        // Pinocchio's first frame is its `universe` (the world): not a URDF link or joint.
        assert_eq!(pin[0].0, "universe");
        let pin = &pin[1..];
        let ours: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
        let theirs: Vec<&str> = pin.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(ours, theirs, "{robot}: frame names and order");
        for (k, (f, (name, parent, kind))) in model.frames().iter().zip(pin).enumerate() {
            let what = format!("{robot}: frame `{name}` ({kind})");
            let our_parent = f.parent.map_or("universe", |b| model.joints()[b].name.as_str());
            assert_eq!(our_parent, parent, "{what}: parent joint");
            let want = match kind.as_str() {
                "JOINT" | "FIXED_JOINT" => FrameKind::Joint,
                // A link is moving when its joint frame (just before it) is a moving joint's.
                "BODY" if k > 0 && pin[k - 1].2 == "JOINT" => FrameKind::Body,
                "BODY" => FrameKind::Fixed,
                other => panic!("{what}: unexpected type {other}"),
            };
            assert_eq!(f.kind, want, "{what}: kind");
            assert_eq!(model.frame_id(name), Some(k), "{what}: frame_id");
        }
    }
}

/// The frames with `frame/` fixtures.
fn fixed_frames(robot: &str) -> Vec<String> {
    let dir = fixture_dir(robot).join("frame");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter_map(|n| n.strip_suffix(".csv").map(str::to_string))
        .collect();
    names.sort();
    assert!(!names.is_empty(), "{robot}: no frame fixtures");
    names
}

/// A 6 × n matrix from n·6 row-major values.
fn six_by(values: &[f64], n: usize) -> DMatrix<f64> {
    DMatrix::from_row_slice(6, n, values)
}

#[test]
fn frame_poses_jacobians_and_their_derivatives_match_pinocchio() {
    let mut checked = 0;
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (sh, srows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
        let (qs, qds) = (columns(&sh, &srows, "q", n), columns(&sh, &srows, "qd", n));
        let mut kd = KinematicsData::new(&model);
        for name in fixed_frames(robot) {
            let f = model
                .frame_id(&name)
                .unwrap_or_else(|| panic!("{robot}: no frame `{name}`"));
            let (h, rows) = read_csv_matrix(fixture_dir(robot).join("frame").join(format!("{name}.csv")));
            let pos = |r: &Vec<f64>| ["x", "y", "z"].map(|c| r[column_index(&h, c)]);
            let rot_names: Vec<String> = (1..=3)
                .flat_map(|i| (1..=3).map(move |j| format!("r{i}_{j}")))
                .collect();
            let jac = matrix_like(&h, &rows, "j", n);
            let jac_dot = matrix_like(&h, &rows, "jd", n);
            for (s, row) in rows.iter().enumerate() {
                let what = format!("{robot}: frame `{name}`, state {}", s + 1);
                let (q, qd) = (&qs[s], &qds[s]);
                let p = pos(row);
                let r: Vec<f64> = rot_names.iter().map(|c| row[column_index(&h, c)]).collect();
                let rot = Matrix3::from_row_slice(&r);

                let pose = forward_kinematics(&model, &mut kd, q)[f];
                assert!(
                    rel_err(pose.trans.as_slice(), &p) < TOL,
                    "{what}: position {:?} vs {p:?}",
                    pose.trans
                );
                assert!(rel_err(pose.rot.as_slice(), rot.as_slice()) < TOL, "{what}: rotation");

                let want_j = six_by(&jac[s], n);
                let j = frame_jacobian(&model, &mut kd, q, f, FrameConvention::WorldAligned).clone();
                assert!(
                    rel_err(j.as_slice(), want_j.as_slice()) < TOL,
                    "{what}: J\n{j}\nvs\n{want_j}"
                );
                assert!(rel_err(kd.frame_pose(f).trans.as_slice(), &p) < TOL, "{what}: J's pose");

                // Local: (Rᵀ v, Rᵀ ω); world: (v + p × ω, ω) — from Pinocchio's J and pose.
                let mut want_local = want_j.clone();
                let mut want_world = want_j.clone();
                let pv = Vector3::from(p);
                for k in 0..n {
                    let (lin, ang) = (want_j.fixed_view::<3, 1>(0, k), want_j.fixed_view::<3, 1>(3, k));
                    let (lin, ang) = (Vector3::from(lin), Vector3::from(ang));
                    want_local
                        .fixed_view_mut::<3, 1>(0, k)
                        .copy_from(&(rot.transpose() * lin));
                    want_local
                        .fixed_view_mut::<3, 1>(3, k)
                        .copy_from(&(rot.transpose() * ang));
                    want_world
                        .fixed_view_mut::<3, 1>(0, k)
                        .copy_from(&(lin + pv.cross(&ang)));
                }
                let jl = frame_jacobian(&model, &mut kd, q, f, FrameConvention::Local).clone();
                assert!(rel_err(jl.as_slice(), want_local.as_slice()) < TOL, "{what}: local J");
                let jw = frame_jacobian(&model, &mut kd, q, f, FrameConvention::World).clone();
                assert!(rel_err(jw.as_slice(), want_world.as_slice()) < TOL, "{what}: world J");

                let want_jd = six_by(&jac_dot[s], n);
                let (j2, jd) = frame_jacobian_dot(&model, &mut kd, q, qd, f, FrameConvention::WorldAligned);
                assert!(
                    rel_err(j2.as_slice(), want_j.as_slice()) < TOL,
                    "{what}: J of jacobian_dot"
                );
                assert!(
                    rel_err(jd.as_slice(), want_jd.as_slice()) < TOL,
                    "{what}: Jdot\n{jd}\nvs\n{want_jd}"
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked == 20 * 40,
        "{checked} frame states checked (20 frames of 7 robots × 40 states)"
    );
}

/// The 6 × n matrix columns `{prefix}{i}_{j}` (i = 1..6, j = 1..n) of every row, row-major.
fn matrix_like(header: &[String], rows: &[Vec<f64>], prefix: &str, n: usize) -> Vec<Vec<f64>> {
    let idx: Vec<usize> = (1..=6)
        .flat_map(|i| (1..=n).map(move |j| (i, j)))
        .map(|(i, j)| column_index(header, &format!("{prefix}{i}_{j}")))
        .collect();
    rows.iter().map(|r| idx.iter().map(|&c| r[c]).collect()).collect()
}
