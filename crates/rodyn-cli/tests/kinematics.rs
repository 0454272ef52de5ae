//! `rodyn kinematics`, `rodyn jacobian`, the frames of `rodyn info` and the kinematics keys of
//! `rodyn bench`, end to end: poses, Jacobians and J̇ against the Pinocchio fixtures of the
//! library (crates/rodyn/tests/fixtures/pinocchio/, made by scripts/make-pinocchio-fixtures.sh),
//! singly and in batches; the other conventions against their definitions from the world-aligned
//! Jacobian and the pose; and bad input (unknown frames, NaN, wrong lengths, failing batches,
//! closed stdout).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
#[path = "support/run.rs"]
mod run;
use run::{floats, json, ok, rodyn, stderr};

/// Expects exit status `code`, no panic, and every needle in the message.
fn fails(args: &[&str], code: i32, needles: &[&str]) -> String {
    let o = rodyn(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "rodyn {args:?}: {err}");
    assert!(!err.contains("panicked"), "rodyn {args:?} panicked: {err}");
    for n in needles {
        assert!(err.contains(n), "rodyn {args:?}: `{n}` not in: {err}");
    }
    err
}

/// A JSON array of rows, flattened row-major.
fn matrix(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().flat_map(floats).collect()
}

fn fixture(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rodyn/tests/fixtures/pinocchio")
        .join(robot)
}

/// A CSV of numbers: header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The values of the columns `names`, in that order, of `row`.
fn pick(header: &[String], row: &[f64], names: &[String]) -> Vec<f64> {
    names
        .iter()
        .map(|n| {
            row[header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("no column {n}"))]
        })
        .collect()
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

/// `{p}1_1 .. {p}{rows}_{cols}`, row-major.
fn grid(p: &str, rows: usize, cols: usize) -> Vec<String> {
    (1..=rows)
        .flat_map(|i| (1..=cols).map(move |j| format!("{p}{i}_{j}")))
        .collect()
}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol * (1.0 + y.abs()), "{what}[{k}]: {x} vs {y}");
    }
}

fn csv_list(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

/// Robot, its bundled name, n, and a frame with fixtures.
const CASES: [(&str, &str, usize, &str); 3] = [
    ("ur5_robot", "ur5", 6, "tool0"),
    ("panda", "panda", 9, "panda_hand"),
    ("kinova", "kinova", 6, "j2s6s200_end_effector"),
];

#[test]
fn single_state_pose_and_jacobian_match_pinocchio() {
    for (robot, model, n, frame) in CASES {
        let (sh, states) = read_csv(&fixture(robot).join("states.csv"));
        let (fh, rows) = read_csv(&fixture(robot).join("frame").join(format!("{frame}.csv")));
        for s in [0, 7] {
            let q = csv_list(&pick(&sh, &states[s], &names("q", n)));
            let qd = csv_list(&pick(&sh, &states[s], &names("qd", n)));
            let what = format!("{model} {frame} state {s}");
            let pose = json(&["kinematics", model, "--q", &q, "--frame", frame, "--json"]);
            let position: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
            close(&what, &floats(&pose["position"]), &pick(&fh, &rows[s], &position), 1e-9);
            close(
                &what,
                &matrix(&pose["rotation"]),
                &pick(&fh, &rows[s], &grid("r", 3, 3)),
                1e-9,
            );
            assert_eq!(pose["frame"], frame);
            let quat = floats(&pose["quaternion_xyzw"]);
            assert!((quat.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12 && quat[3] >= 0.0);

            let j = json(&["jacobian", model, "--q", &q, "--qd", &qd, "--frame", frame, "--json"]);
            assert_eq!(j["convention"], "world-aligned");
            close(
                &what,
                &matrix(&j["jacobian"]),
                &pick(&fh, &rows[s], &grid("j", 6, n)),
                1e-9,
            );
            close(
                &what,
                &matrix(&j["jacobian_dot"]),
                &pick(&fh, &rows[s], &grid("jd", 6, n)),
                1e-9,
            );
            // Without --qd: J only.
            let j2 = json(&["jacobian", model, "--q", &q, "--frame", frame, "--json"]);
            assert!(j2.get("jacobian_dot").is_none() && j2.get("velocity").is_none());
            assert_eq!(j2["jacobian"], j["jacobian"]);
        }
    }
}

#[test]
fn local_and_world_jacobians_follow_from_the_world_aligned_one() {
    let q = "0.3,-0.7,1.1,0.2,-0.4,0.9";
    let pose = json(&["kinematics", "ur5", "--q", q, "--frame", "tool0", "--json"]);
    let (p, r) = (floats(&pose["position"]), matrix(&pose["rotation"]));
    let jac = |c: &str| {
        matrix(
            &json(&[
                "jacobian",
                "ur5",
                "--q",
                q,
                "--frame",
                "tool0",
                "--frame-convention",
                c,
                "--json",
            ])["jacobian"],
        )
    };
    let (wa, local, world) = (jac("world-aligned"), jac("local"), jac("world"));
    let n = 6;
    for k in 0..n {
        let col = |m: &[f64], r0: usize| [m[r0 * n + k], m[(r0 + 1) * n + k], m[(r0 + 2) * n + k]];
        let (lin, ang) = (col(&wa, 0), col(&wa, 3));
        // Local: Rᵀ of each half.
        let rt = |v: [f64; 3]| [0, 1, 2].map(|i| r[i] * v[0] + r[3 + i] * v[1] + r[6 + i] * v[2]);
        close("local linear", &col(&local, 0), &rt(lin), 1e-12);
        close("local angular", &col(&local, 3), &rt(ang), 1e-12);
        // World: the linear part at the world origin, v + p × ω.
        let cross = [
            p[1] * ang[2] - p[2] * ang[1],
            p[2] * ang[0] - p[0] * ang[2],
            p[0] * ang[1] - p[1] * ang[0],
        ];
        close(
            "world linear",
            &col(&world, 0),
            &[0, 1, 2].map(|i| lin[i] + cross[i]),
            1e-12,
        );
        close("world angular", &col(&world, 3), &ang, 0.0);
    }
    // J q̇ is printed as the velocity.
    let v = json(&[
        "jacobian",
        "ur5",
        "--q",
        q,
        "--qd",
        "1,0,0,0,0,0",
        "--frame",
        "tool0",
        "--json",
    ]);
    close(
        "velocity = J e1",
        &floats(&v["velocity"]),
        &[0, 1, 2, 3, 4, 5].map(|i| wa[i * n]),
        1e-15,
    );
}

#[test]
fn batches_match_pinocchio_and_document_their_columns() {
    let dir = tempfile::tempdir().unwrap();
    for (robot, model, n, frame) in CASES {
        let states = fixture(robot).join("states.csv");
        let (fh, rows) = read_csv(&fixture(robot).join("frame").join(format!("{frame}.csv")));
        // The fixture frames hold the first 40 states.
        let text = std::fs::read_to_string(&states).unwrap();
        let first: String = text.lines().take(41).map(|l| format!("{l}\n")).collect();
        let input = dir.path().join(format!("{robot}.csv"));
        std::fs::write(&input, first).unwrap();
        let out = dir.path().join(format!("{robot}-pose.csv"));
        ok(&[
            "kinematics",
            model,
            "--states",
            input.to_str().unwrap(),
            "--frame",
            frame,
            "-o",
            out.to_str().unwrap(),
        ]);
        let (h, got) = read_csv(&out);
        let mut want_header: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
        want_header.extend(grid("r", 3, 3));
        want_header.extend(["qx", "qy", "qz", "qw", "roll", "pitch", "yaw"].map(String::from));
        assert_eq!(h, want_header);
        assert_eq!(got.len(), 40);
        for (s, (g, w)) in got.iter().zip(&rows).enumerate() {
            close(
                &format!("{model} pose {s}"),
                &g[..12],
                &pick(&fh, w, &want_header[..12]),
                1e-9,
            );
        }
        let out = dir.path().join(format!("{robot}-jac.csv"));
        ok(&[
            "jacobian",
            model,
            "--states",
            input.to_str().unwrap(),
            "--frame",
            frame,
            "--dot",
            "-o",
            out.to_str().unwrap(),
        ]);
        let (h, got) = read_csv(&out);
        let mut want_header = grid("j", 6, n);
        want_header.extend(grid("jd", 6, n));
        assert_eq!(h, want_header);
        for (s, (g, w)) in got.iter().zip(&rows).enumerate() {
            close(&format!("{model} jacobian {s}"), g, &pick(&fh, w, &want_header), 1e-9);
        }
        // Without --dot: J only, and the same J.
        let plain = ok(&["jacobian", model, "--states", input.to_str().unwrap(), "--frame", frame]);
        let first_row: Vec<f64> = plain
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(plain.lines().next().unwrap().split(',').count(), 6 * n);
        close("plain J", &first_row, &got[0][..6 * n], 0.0);
    }
}

#[test]
fn all_frames_text_and_json() {
    let q = "0.1,0.2,0.3,0.4,0.5,0.6";
    let v = json(&["kinematics", "ur5", "--q", q, "--json"]);
    let frames = v["frames"].as_array().unwrap();
    let pin = std::fs::read_to_string(fixture("ur5_robot").join("frames.csv")).unwrap();
    // Pinocchio's frames less its `universe`.
    assert_eq!(frames.len(), pin.lines().count() - 2);
    let tool0 = frames.iter().find(|f| f["name"] == "tool0").unwrap();
    let one = json(&["kinematics", "ur5", "--q", q, "--frame", "tool0", "--json"]);
    assert_eq!(tool0["position"], one["position"]);
    assert_eq!(tool0["rotation"], one["rotation"]);
    assert_eq!(
        (tool0["kind"].as_str(), tool0["parent"].as_str()),
        (Some("fixed"), Some("wrist_3_joint"))
    );
    let text = ok(&["kinematics", "ur5", "--q", q]);
    assert!(
        text.lines()
            .any(|l| l.trim_start().starts_with("tool0") && l.contains("fixed")),
        "{text}"
    );
    assert_eq!(text.lines().count(), 2 + frames.len());
    let text = ok(&["kinematics", "ur5", "--q", q, "--frame", "tool0"]);
    assert!(text.contains("position (m)") && text.contains("quaternion") && text.contains("roll pitch yaw"));
    // A frame on the base has a zero Jacobian; a DH model's tool frame exists.
    let j = json(&["jacobian", "ur5", "--q", q, "--frame", "base_link", "--json"]);
    assert!(matrix(&j["jacobian"]).iter().all(|x| *x == 0.0));
    let dh = json(&["kinematics", "two-link", "--q", "0,0", "--json"]);
    let names: Vec<&str> = dh["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    // Two-link at q = 0: the elbow frame (distal end of link 2) at x = 1 + 0.7.
    let elbow = json(&["kinematics", "two-link", "--q", "0,0", "--frame", "elbow", "--json"]);
    close("two-link tip", &floats(&elbow["position"]), &[1.7, 0.0, 0.0], 1e-15);
}

#[test]
fn info_lists_the_frames() {
    let text = ok(&["info", "panda"]);
    for needle in ["frame", "panda_hand", "panda_hand_tcp", "panda_joint7", "fixed", "body"] {
        assert!(text.contains(needle), "`{needle}` not in:\n{text}");
    }
    let v = json(&["info", "panda", "--json"]);
    let frames = v["frames"].as_array().unwrap();
    let hand = frames.iter().find(|f| f["name"] == "panda_hand").unwrap();
    assert_eq!(
        (hand["kind"].as_str(), hand["parent"].as_str()),
        (Some("fixed"), Some("panda_joint7"))
    );
    assert_eq!(floats(&hand["position"]).len(), 3);
}

#[test]
fn bench_has_kinematics_and_jacobian() {
    let v = json(&[
        "bench",
        "ur5",
        "--json",
        "--reps",
        "3",
        "--min-rep-ms",
        "1",
        "--only",
        "kinematics,jacobian",
    ]);
    for key in ["kinematics", "jacobian"] {
        assert!(v[key]["median_ns"].as_f64().unwrap_or(-1.0) > 0.0, "{key}: {v}");
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let q = "0.1,0.2,0.3,0.4,0.5,0.6";
    // Unknown frames: the message lists similar and other names.
    let e = fails(
        &["jacobian", "ur5", "--q", q, "--frame", "TOOL"],
        1,
        &["no frame `TOOL`", "`tool0`", "rodyn info"],
    );
    assert!(e.matches('`').count() >= 8, "{e}");
    fails(
        &["kinematics", "ur5", "--q", q, "--frame", "nope"],
        1,
        &["no frame `nope`", "21 frames"],
    );
    fails(&["kinematics", "ur5", "--q", q, "--frame", ""], 1, &["no frame ``"]);
    // Escaped in the message.
    let e = fails(
        &["kinematics", "ur5", "--q", q, "--frame", "a\u{1b}[31mb"],
        1,
        &["no frame"],
    );
    assert!(!e.contains('\u{1b}'), "{e:?}");
    // Vectors.
    fails(
        &["kinematics", "ur5", "--q", "0.1,0.2"],
        1,
        &["--q", "expected 6 values"],
    );
    fails(
        &["kinematics", "ur5", "--q", "0.1,nan,0,0,0,0"],
        2,
        &["not a finite number"],
    );
    fails(
        &["jacobian", "ur5", "--q", q, "--qd", "1,2", "--frame", "tool0"],
        1,
        &["--qd", "expected 6"],
    );
    fails(&["jacobian", "ur5", "--frame", "tool0"], 1, &["missing --q"]);
    fails(&["jacobian", "ur5", "--q", q], 2, &["--frame"]);
    fails(
        &[
            "jacobian",
            "ur5",
            "--q",
            q,
            "--frame",
            "tool0",
            "--frame-convention",
            "LOCAL",
        ],
        2,
        &["world-aligned"],
    );
    fails(
        &["jacobian", "ur5", "--q", q, "--frame", "tool0", "--dot"],
        2,
        &["--states"],
    );
    // Batches.
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let out = dir.path().join("out.csv");
    fails(
        &[
            "kinematics",
            "ur5",
            "--states",
            input.to_str().unwrap(),
            "--frame",
            "tool0",
        ],
        1,
        &["in.csv", "cannot open"],
    );
    let mut csv = String::from("q1,q2,q3,q4,q5,q6\n");
    for _ in 0..20_000 {
        csv += "0.1,0.2,0.3,0.4,0.5,0.6\n";
    }
    csv += "0.1,0.2,x,0.4,0.5,0.6\n";
    std::fs::write(&input, &csv).unwrap();
    for args in [
        vec!["kinematics", "ur5", "--frame", "tool0"],
        vec!["jacobian", "ur5", "--frame", "tool0"],
    ] {
        let mut a = args.clone();
        a.extend(["--states", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        fails(&a, 1, &["in.csv", "line 20002", "q3", "`x`"]);
        assert!(!out.exists(), "{args:?}: a failed batch left its output");
    }
    fails(
        &[
            "jacobian",
            "ur5",
            "--frame",
            "tool0",
            "--dot",
            "--states",
            input.to_str().unwrap(),
        ],
        1,
        &["missing columns", "qd1"],
    );
    fails(
        &["kinematics", "ur5", "--states", input.to_str().unwrap()],
        1,
        &["--states needs --frame"],
    );
    fails(
        &[
            "kinematics",
            "ur5",
            "--q",
            q,
            "--states",
            input.to_str().unwrap(),
            "--frame",
            "tool0",
        ],
        1,
        &["--states cannot be combined with --q"],
    );
    fails(
        &[
            "jacobian",
            "ur5",
            "--qd",
            q,
            "--states",
            input.to_str().unwrap(),
            "--frame",
            "tool0",
        ],
        1,
        &["--states cannot be combined with --qd"],
    );
}

#[test]
fn non_finite_poses_are_errors() {
    // A prismatic joint at 1e308 along x, then another along x: the frame overflows to inf.
    let dir = tempfile::tempdir().unwrap();
    let toml = "name = \"slides\"\nconvention = \"modified\"\n\
        [[links]]\njoint = \"prismatic\"\na = 0.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\n\
        [[links]]\njoint = \"prismatic\"\na = 0.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\n";
    let path = dir.path().join("slides.toml");
    std::fs::write(&path, toml).unwrap();
    let p = path.to_str().unwrap();
    fails(&["kinematics", p, "--q", "1e308,1e308"], 1, &["not finite", "link2"]);
    fails(
        &["kinematics", p, "--q", "1e308,1e308", "--frame", "link2"],
        1,
        &["not finite"],
    );
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "q1,q2\n0,0\n1e308,1e308\n").unwrap();
    fails(
        &["kinematics", p, "--states", input.to_str().unwrap(), "--frame", "link2"],
        1,
        &["line 3", "not finite", "z = inf"],
    );
    assert!(ok(&["kinematics", p, "--q", "1e300,1e300", "--frame", "link2"]).contains("2.000000e300"));
}

#[test]
fn closed_stdout_ends_quietly_with_141() {
    for args in [
        vec!["kinematics", "panda", "--q", "0,0,0,0,0,0,0,0,0"],
        vec![
            "jacobian",
            "panda",
            "--q",
            "0,0,0,0,0,0,0,0,0",
            "--frame",
            "panda_hand",
            "--json",
        ],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_rodyn"))
            .args(&args)
            .stdout(writer)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
}
