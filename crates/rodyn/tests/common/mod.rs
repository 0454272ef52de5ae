//! Test support for the Pinocchio golden fixtures (`tests/fixtures/pinocchio/<robot>/`, made by
//! `scripts/make-pinocchio-fixtures.sh`; see the README.md there).
//!
//! Use from a test file with `mod common;`. Helpers panic with a clear message on a missing
//! file or column: they are for tests only.
#![allow(dead_code)]

use rodyn::Model;
use std::path::{Path, PathBuf};

/// The five bundled robots of the fixtures (file stems of `crates/rodyn/models/urdf/*.urdf`).
pub const ROBOTS: [&str; 5] = [
    "ur5_robot",
    "panda",
    "kinova",
    "finger_edu",
    "double_pendulum_continuous",
];

/// Synthetic test robots, whose URDF is `tests/fixtures/pinocchio/urdf/<robot>.urdf`
/// (`tree_mix`: a branching tree with the URDF features the bundled robots lack).
pub const SYNTHETIC: [&str; 1] = ["tree_mix"];

/// Robots of `crates/rodyn/models/urdf/` that are not bundled in the binary (`dual_panda`: two
/// Panda arms on a revolute torso, 19 DOF, made by `scripts/make-dual-panda.py`).
pub const UNBUNDLED: [&str; 1] = ["dual_panda"];

/// [`ROBOTS`], [`UNBUNDLED`] then [`SYNTHETIC`]: every robot that has fixtures.
pub fn all_robots() -> Vec<&'static str> {
    ROBOTS
        .iter()
        .chain(UNBUNDLED.iter())
        .chain(SYNTHETIC.iter())
        .copied()
        .collect()
}

/// The crate's bundled models (`crates/rodyn/models/`; `models/` at the workspace root links there).
pub fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

/// `crates/rodyn/tests/fixtures/pinocchio/<robot>`.
pub fn fixture_dir(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/pinocchio")
        .join(robot)
}

/// `crates/rodyn/models/urdf/<robot>.urdf`, or `tests/fixtures/pinocchio/urdf/<robot>.urdf` for a synthetic robot.
pub fn urdf_path(robot: &str) -> PathBuf {
    if SYNTHETIC.contains(&robot) {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/pinocchio/urdf")
            .join(format!("{robot}.urdf"))
    } else {
        models_dir().join("urdf").join(format!("{robot}.urdf"))
    }
}

/// Loads the robot's URDF ([`urdf_path`]) with rodyn's URDF loader.
pub fn load_robot(robot: &str) -> Model {
    let path = urdf_path(robot);
    rodyn::urdf::load_urdf_file(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

/// A CSV file with one header line and rows of numbers: (header, rows).
pub fn read_csv_matrix(path: impl AsRef<Path>) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = path.as_ref();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .unwrap_or_else(|e| panic!("opening {}: {e}", path.display()));
    let header: Vec<String> = reader
        .headers()
        .unwrap_or_else(|e| panic!("{}: header: {e}", path.display()))
        .iter()
        .map(|s| s.trim().to_string())
        .collect();
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let record = record.unwrap_or_else(|e| panic!("{}: row {}: {e}", path.display(), i + 1));
        let row: Vec<f64> = record
            .iter()
            .enumerate()
            .map(|(c, v)| {
                v.trim()
                    .parse::<f64>()
                    .unwrap_or_else(|e| panic!("{}: row {}, column `{}`: {v:?}: {e}", path.display(), i + 1, header[c]))
            })
            .collect();
        assert_eq!(
            row.len(),
            header.len(),
            "{}: row {} has the wrong number of values",
            path.display(),
            i + 1
        );
        rows.push(row);
    }
    (header, rows)
}

/// Index of the column named `name`.
pub fn column_index(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column `{name}` in {header:?}"))
}

/// One column by name, over all rows.
pub fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let c = column_index(header, name);
    rows.iter().map(|r| r[c]).collect()
}

/// The columns `{prefix}1 .. {prefix}n` of every row: one vector of n values per row
/// (e.g. `columns(&h, &rows, "qd", n)` gives qd of each state).
pub fn columns(header: &[String], rows: &[Vec<f64>], prefix: &str, n: usize) -> Vec<Vec<f64>> {
    let idx: Vec<usize> = (1..=n).map(|i| column_index(header, &format!("{prefix}{i}"))).collect();
    rows.iter().map(|r| idx.iter().map(|&c| r[c]).collect()).collect()
}

/// The n×n matrix columns `{prefix}{i}_{j}` (1-based, row-major) of every row: one vector of
/// n² values per row, row-major (e.g. `matrix_columns(&h, &rows, "m", n)` for crba.csv).
pub fn matrix_columns(header: &[String], rows: &[Vec<f64>], prefix: &str, n: usize) -> Vec<Vec<f64>> {
    let idx: Vec<usize> = (1..=n)
        .flat_map(|i| (1..=n).map(move |j| (i, j)))
        .map(|(i, j)| column_index(header, &format!("{prefix}{i}_{j}")))
        .collect();
    rows.iter().map(|r| idx.iter().map(|&c| r[c]).collect()).collect()
}

/// Max-abs relative error max_k |a_k − b_k| / (1 + |b_k|), `b` the reference.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "rel_err: lengths differ");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0, f64::max)
}

/// One row of `bodies.csv`: Pinocchio's body of a joint and the joint's placement.
#[derive(Clone, Debug)]
pub struct PinBody {
    pub joint: String,
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, body-frame axes, row-major.
    pub inertia: [f64; 9],
    /// Joint placement in the parent body frame: translation and row-major rotation.
    pub trans: [f64; 3],
    pub rot: [f64; 9],
}

/// The rows of `<fixture_dir(robot)>/bodies.csv`, in Pinocchio's joint order.
pub fn read_bodies(robot: &str) -> Vec<PinBody> {
    let path = fixture_dir(robot).join("bodies.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("bodies.csv: no header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("bodies.csv: no `{name}`"))
    };
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |name: &str| -> f64 {
                f[col(name)]
                    .parse()
                    .unwrap_or_else(|e| panic!("{}: `{name}` in {l:?}: {e}", path.display()))
            };
            let (ixx, iyy, izz, ixy, iyz, ixz) = (v("ixx"), v("iyy"), v("izz"), v("ixy"), v("iyz"), v("ixz"));
            PinBody {
                joint: f[col("joint")].to_string(),
                mass: v("mass"),
                com: [v("cx"), v("cy"), v("cz")],
                inertia: [ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz],
                trans: [v("px"), v("py"), v("pz")],
                rot: [
                    v("r11"),
                    v("r12"),
                    v("r13"),
                    v("r21"),
                    v("r22"),
                    v("r23"),
                    v("r31"),
                    v("r32"),
                    v("r33"),
                ],
            }
        })
        .collect()
}

/// One joint of `joints.txt` (the output of `oracle.sh joints`).
#[derive(Clone, Debug)]
pub struct PinJoint {
    pub name: String,
    /// Pinocchio's joint model, e.g. `JointModelRZ`, `JointModelRUBX`, `JointModelRevoluteUnaligned`.
    pub pinocchio_type: String,
    /// Name of the parent joint, `None` for "universe" (the fixed base).
    pub parent: Option<String>,
    pub continuous: bool,
    pub lower: f64,
    pub upper: f64,
}

/// The joints of `<fixture_dir(robot)>/joints.txt`, in Pinocchio's order.
pub fn read_joints(robot: &str) -> Vec<PinJoint> {
    let path = fixture_dir(robot).join("joints.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().expect("joints.txt: no header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("joints.txt: no `{name}`"))
    };
    let (name, ty, parent, cont, lo, hi) = (
        col("name"),
        col("pinocchio_type"),
        col("parent"),
        col("continuous"),
        col("lower"),
        col("upper"),
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            PinJoint {
                name: f[name].to_string(),
                pinocchio_type: f[ty].to_string(),
                parent: (f[parent] != "universe").then(|| f[parent].to_string()),
                continuous: f[cont] == "1",
                lower: f[lo].parse().unwrap(),
                upper: f[hi].parse().unwrap(),
            }
        })
        .collect()
}
