//! The `rodyn` binary end to end: results, batch files, and every kind of bad input (clear
//! message naming the file/field/value, non-zero exit, no output file left behind).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(args)
        .output()
        .expect("run rodyn")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs and expects success; returns stdout.
fn ok(args: &[&str]) -> String {
    let o = rodyn(args);
    assert!(o.status.success(), "rodyn {args:?} failed: {}", stderr(&o));
    stdout(&o)
}

/// Runs and expects a clean failure (exit 1, or 2 for a usage error caught by the argument
/// parser; no panic) whose message contains every `needle`.
fn fails(args: &[&str], needles: &[&str]) -> String {
    let o = rodyn(args);
    let err = stderr(&o);
    assert!(
        matches!(o.status.code(), Some(1) | Some(2)),
        "rodyn {args:?} should fail with exit 1 or 2; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "rodyn {args:?} panicked: {err}");
    for n in needles {
        assert!(
            err.contains(n),
            "rodyn {args:?}: error should mention `{n}`, got: {err}"
        );
    }
    err
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("valid JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Files in `dir` other than `keep`.
fn others(dir: &Path, keep: &[&Path]) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !keep.iter().any(|k| k == p))
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The lecture's closed form for the bundled two-link arm (m1 2, m2 1.2, L1 1, L2 0.7, r 0.05).
fn two_link_tau(q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
    let (m1, m2, l1, l2, r, g): (f64, f64, f64, f64, f64, f64) = (2.0, 1.2, 1.0, 0.7, 0.05, 9.81);
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let d11 = (m1 / 3.0 + m2) * l1 * l1 + m2 * l2 * l2 / 3.0 + m2 * l1 * l2 * c2 + (m1 + m2) * r * r / 4.0;
    let d12 = m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0 + m2 * l1 * l2 * c2 / 2.0;
    let d22 = m2 * l2 * l2 / 3.0 + m2 * r * r / 4.0;
    let k = 0.5 * m2 * l1 * l2 * s2;
    [
        d11 * qdd[0] + d12 * qdd[1] - 2.0 * k * qd[0] * qd[1] - k * qd[1] * qd[1]
            + (m1 / 2.0 + m2) * g * l1 * c1
            + 0.5 * m2 * g * l2 * c12,
        d12 * qdd[0] + d22 * qdd[1] + k * qd[0] * qd[0] + 0.5 * m2 * g * l2 * c12,
    ]
}

fn close(a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol * (1.0 + y.abs()), "{a:?} vs {b:?}");
    }
}

// ---------------------------------------------------------------- results

#[test]
fn inverse_matches_the_lecture_and_accepts_negative_values() {
    let (q, qd, qdd) = ([-0.35, 1.2], [0.4, -0.7], [1.1, -0.2]);
    let want = two_link_tau(q, qd, qdd);
    for algo in ["rnea", "lagrange-euler"] {
        let v = json(&[
            "inverse",
            "two-link",
            "--q",
            "-0.35,1.2",
            "--qd",
            "0.4,-0.7",
            "--qdd",
            "1.1,-0.2",
            "--algo",
            algo,
            "--json",
        ]);
        close(&floats(&v["tau"]), &want, 1e-12);
        assert_eq!(v["joints"][0], "shoulder");
    }
    // `--q=-0.35,1.2` spelling too, and text output.
    let text = ok(&[
        "inverse",
        "two-link",
        "--q=-0.35,1.2",
        "--qd=0.4,-0.7",
        "--qdd=1.1,-0.2",
    ]);
    assert!(text.contains("shoulder") && text.contains("N·m"), "{text}");
}

#[test]
fn terms_gives_the_lecture_breakdown() {
    let v = json(&[
        "terms", "two-link", "--q", "0.3,-0.5", "--qd", "1,0.5", "--qdd", "0.1,0.2", "--json",
    ]);
    for key in ["D", "h", "C", "tau", "kinetic_energy", "potential_energy", "joints"] {
        assert!(v.get(key).is_some(), "terms --json lacks `{key}`: {v}");
    }
    close(
        &floats(&v["tau"]),
        &two_link_tau([0.3, -0.5], [1.0, 0.5], [0.1, 0.2]),
        1e-12,
    );
    let d: Vec<Vec<f64>> = v["D"].as_array().unwrap().iter().map(floats).collect();
    assert_eq!(d[0][1], d[1][0]);
    // τ = D q̈ + h + C, from the printed parts.
    let (h, c, tau) = (floats(&v["h"]), floats(&v["C"]), floats(&v["tau"]));
    for i in 0..2 {
        close(&[d[i][0] * 0.1 + d[i][1] * 0.2 + h[i] + c[i]], &[tau[i]], 1e-12);
    }
    let text = ok(&["terms", "two-link", "--q", "0.3,-0.5", "--qd", "1,0.5"]);
    for part in [
        "D (inertia term",
        "h (Coriolis and centrifugal term",
        "C (gravity term",
        "kinetic energy",
        "potential energy",
    ] {
        assert!(text.contains(part), "terms output lacks {part}: {text}");
    }
}

#[test]
fn forward_inverts_inverse_and_both_forward_algorithms_agree() {
    let q = "0.1,-0.4,0.7,-1.2,0.3,0.9";
    let qd = "0.5,-0.1,0.2,0.3,-0.6,0.1";
    let tau = "1.0,-20.0,-5.0,0.3,0.1,-0.05";
    let aba = floats(&json(&["forward", "ur5", "--q", q, "--qd", qd, "--tau", tau, "--json"])["qdd"]);
    let chol = floats(
        &json(&[
            "forward", "ur5", "--q", q, "--qd", qd, "--tau", tau, "--algo", "cholesky", "--json",
        ])["qdd"],
    );
    close(&aba, &chol, 1e-10);
    let qdd: Vec<String> = aba.iter().map(|x| x.to_string()).collect();
    let back = floats(
        &json(&[
            "inverse",
            "ur5",
            "--q",
            q,
            "--qd",
            qd,
            "--qdd",
            &qdd.join(","),
            "--json",
        ])["tau"],
    );
    close(&back, &[1.0, -20.0, -5.0, 0.3, 0.1, -0.05], 1e-9);
}

#[test]
fn mass_matrix_energy_coriolis_and_gravity() {
    let q = "0.2,-0.3,0.4,0.1";
    let d1 = json(&["mass-matrix", "scara", "--q", q, "--json"]);
    let d2 = json(&["mass-matrix", "scara", "--q", q, "--algo", "lagrange-euler", "--json"]);
    let (a, b): (Vec<f64>, Vec<f64>) = (
        d1["mass_matrix"].as_array().unwrap().iter().flat_map(floats).collect(),
        d2["mass_matrix"].as_array().unwrap().iter().flat_map(floats).collect(),
    );
    close(&a, &b, 1e-12);
    let e = json(&["energy", "scara", "--q", q, "--qd", "1,0,0,0", "--json"]);
    // K = ½ D11 q̇1².
    close(&[e["kinetic_energy"].as_f64().unwrap()], &[0.5 * a[0]], 1e-12);
    assert!(e["potential_energy"].is_f64());
    let c = json(&["coriolis", "scara", "--q", q, "--qd", "1,0.5,0.1,0", "--json"]);
    assert_eq!(c["coriolis"].as_array().unwrap().len(), 4);
    let g = json(&["gravity", "two-link", "--q", "0,0", "--json"]);
    // Arm horizontal: C1 = (m1/2 + m2) g L1 + ½ m2 g L2, C2 = ½ m2 g L2.
    close(
        &floats(&g["gravity"]),
        &[(1.0 + 1.2) * 9.81 + 0.5 * 1.2 * 9.81 * 0.7, 0.5 * 1.2 * 9.81 * 0.7],
        1e-12,
    );
}

#[test]
fn gravity_override() {
    let g = json(&["gravity", "two-link", "--q", "0,0", "--gravity", "0,0,-9.81", "--json"]);
    close(&floats(&g["gravity"]), &[0.0, 0.0], 1e-12);
    let g = json(&["gravity", "two-link", "--q", "0,0", "--gravity=0,-1,0", "--json"]);
    close(&floats(&g["gravity"]), &[2.2 + 0.42, 0.42], 1e-12);
}

/// Defect 4 of issue 15: text output prints numbers compactly, with an exponent where they are
/// large or small, never as the 309 digits of 1e308 (nor a tiny value rounded to 0).
#[test]
fn text_output_prints_huge_and_tiny_numbers_compactly() {
    let text = ok(&["info", "two-link", "--gravity", "1.5e-12,-1200,1e308"]);
    let line = text.lines().find(|l| l.starts_with("gravity")).unwrap();
    assert_eq!(line, "gravity  [1.5e-12, -1200, 1e308] m/s^2 (base frame)");
    let text = ok(&["info", "two-link"]);
    assert!(text.contains("gravity  [0, -9.81, 0] m/s^2"), "{text}");
    // Joint dynamics and limits of a model file, the frame placements.
    let dir = tempfile::tempdir().unwrap();
    let urdf = write(
        dir.path(),
        "extreme.urdf",
        r#"<robot name="x"><link name="a"/><link name="b"><inertial><mass value="1"/>
           <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="c"/>
           <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
           <dynamics damping="1.5e-12" friction="0.3"/>
           <limit lower="-1e308" upper="1e308" effort="1e300" velocity="2.175"/></joint>
           <joint name="tool" type="fixed"><parent link="b"/><child link="c"/>
           <origin xyz="2.5e-9 0.3 1e20" rpy="0 0 1e-7"/></joint></robot>"#,
    );
    let text = ok(&["info", s(&urdf)]);
    for needle in [
        "[-1e308, 1e308] rad",
        "1.5e-12 N·m·s/rad",
        "0.3 N·m",
        "1e300 N·m",
        "2.175 rad/s",
        "[2.5e-9, 0.3, 1e20]  [0, 0, 1e-7]",
    ] {
        assert!(text.contains(needle), "`{needle}` not in:\n{text}");
    }
    assert!(text.lines().all(|l| l.chars().count() < 200), "{text}");
    assert!(!text.contains("00000000000"), "{text}");
    // The JSON keeps the numbers as numbers.
    let v = json(&["info", "two-link", "--gravity", "1.5e-12,-1200,1e308", "--json"]);
    assert_eq!(floats(&v["gravity"]), [1.5e-12, -1200.0, 1e308]);
    // The state that `terms` echoes, and messages.
    let text = ok(&["terms", "two-link", "--q", "1e-7,1e300", "--qd", "0,0"]);
    assert!(text.contains("  q   = [1e-7, 1e300]"), "{text}");
    fails(
        &["simulate", "two-link", "--duration", "1", "--dt", "-1e300"],
        &["--dt", "got -1e300"],
    );
    fails(
        &["trajectory", "two-link", "--via", "0,0;1,1", "--rate", "-1e300"],
        &["--rate", "got -1e300\n"],
    );
}

#[test]
fn models_and_info() {
    let m = ok(&["models"]);
    for name in [
        "two-link",
        "ur5",
        "panda",
        "kinova",
        "finger-edu",
        "double-pendulum",
        "scara",
    ] {
        assert!(m.contains(name), "models lacks {name}");
    }
    let info = json(&["info", "panda", "--json"]);
    assert_eq!(info["dof"], 9);
    assert_eq!(info["joints"][8]["name"], "panda_finger_joint2");
    assert_eq!(info["joints"][8]["mimic"], "panda_finger_joint1");
    let text = ok(&["info", "kinova"]);
    assert!(text.contains("continuous") && text.contains("dof      6"), "{text}");
    let text = ok(&["info", "panda"]);
    assert!(text.contains("independent joint"), "mimic note missing: {text}");
    // Joint dynamics as in panda.urdf: <dynamics damping="0.003"> and <limit effort="87.0" velocity="2.175">.
    assert_eq!(info["joints"][0]["damping"], 0.003);
    assert_eq!(info["joints"][0]["friction"], 0.0);
    assert_eq!(info["joints"][0]["effort"], 87.0);
    assert_eq!(info["joints"][0]["velocity"], 2.175);
    let row = text
        .lines()
        .find(|l| l.contains("panda_joint1 ") && l.contains("N·m·s/rad"))
        .unwrap();
    assert!(
        row.contains("0.003 N·m·s/rad") && row.contains("87 N·m") && row.contains("2.175 rad/s"),
        "{row}"
    );
    let two_link = json(&["info", "two-link", "--json"]);
    assert_eq!(two_link["joints"][0]["effort"], serde_json::Value::Null);
}

// ---------------------------------------------------------------- batches

const STATES: &str = "q1,q2,extra,qd1,qd2,qdd1,qdd2,tau1,tau2\n\
                      0.1,0.2,99,0.3,0.4,0.5,0.6,7,8\n\
                      -0.35,1.2,99,0.4,-0.7,1.1,-0.2,7,8\n\
                      1.5,-2.5,99,-1,2,0,0,7,8\n";

#[test]
fn batch_inverse_to_file_and_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", STATES);
    let out = dir.path().join("out.csv");
    ok(&["inverse", "two-link", "--states", s(&input), "--output", s(&out)]);
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tau1,tau2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let states = [
        ([0.1, 0.2], [0.3, 0.4], [0.5, 0.6]),
        ([-0.35, 1.2], [0.4, -0.7], [1.1, -0.2]),
        ([1.5, -2.5], [-1.0, 2.0], [0.0, 0.0]),
    ];
    assert_eq!(rows.len(), 3);
    for (row, (q, qd, qdd)) in rows.iter().zip(states) {
        close(row, &two_link_tau(q, qd, qdd), 1e-12);
    }
    assert!(
        others(dir.path(), &[&input, &out]).is_empty(),
        "temporary files left behind"
    );
    // Without --output: the same CSV on stdout.
    assert_eq!(ok(&["inverse", "two-link", "--states", s(&input)]), text);
}

#[test]
fn batch_keeps_row_order_over_many_chunks() {
    // More rows than one parallel chunk; each row's τ must land in its own row.
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n");
    for k in 0..40_000 {
        let x = k as f64 * 1e-4;
        csv += &format!("{x},{},0,0,0,0\n", -x);
    }
    let input = write(dir.path(), "in.csv", &csv);
    let out = ok(&["gravity", "two-link", "--states", s(&input)]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 40_001);
    for k in [0usize, 1, 16_383, 16_384, 16_385, 39_999] {
        let x = k as f64 * 1e-4;
        let v: Vec<f64> = lines[k + 1].split(',').map(|t| t.parse().unwrap()).collect();
        let c12 = (x - x).cos();
        let want = [
            (1.0 + 1.2) * 9.81 * x.cos() + 0.5 * 1.2 * 9.81 * 0.7 * c12,
            0.5 * 1.2 * 9.81 * 0.7 * c12,
        ];
        close(&v, &want, 1e-12);
    }
}

#[test]
fn batch_forward_mass_matrix_and_energy_headers() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", STATES);
    let fwd = ok(&["forward", "two-link", "--states", s(&input)]);
    assert!(fwd.starts_with("qdd1,qdd2\n") && fwd.lines().count() == 4, "{fwd}");
    let m = ok(&["mass-matrix", "two-link", "--states", s(&input)]);
    assert!(m.starts_with("m1_1,m1_2,m2_1,m2_2\n"), "{m}");
    let e = ok(&["energy", "two-link", "--states", s(&input)]);
    assert!(e.starts_with("kinetic,potential\n"), "{e}");
    let c = ok(&["coriolis", "two-link", "--states", s(&input)]);
    assert!(c.starts_with("c1_1,c1_2,c2_1,c2_2\n"), "{c}");
}

#[test]
fn bench_json_reports_every_algorithm() {
    let v = json(&["bench", "two-link", "--json", "--reps", "3", "--min-rep-ms", "1"]);
    for a in [
        "rnea",
        "crba",
        "aba",
        "gravity",
        "nle",
        "coriolis",
        "cholesky",
        "lagrange_euler",
    ] {
        let ns = v[a]["median_ns"].as_f64().unwrap_or(-1.0);
        assert!(ns > 0.0, "bench lacks {a}: {v}");
    }
}

// ---------------------------------------------------------------- bad input

#[test]
fn missing_model_file() {
    fails(&["info", "/nonexistent/robot.urdf"], &["/nonexistent/robot.urdf"]);
    fails(&["info", "/nonexistent/robot.toml"], &["/nonexistent/robot.toml"]);
    fails(&["info", "no-such-robot"], &["no-such-robot", "two-link"]);
}

#[test]
fn malformed_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.urdf", "<robot name=\"x\"><link name=\"a\"></robot>");
    fails(&["info", s(&p)], &["bad.urdf"]);
}

#[test]
fn unsupported_joint() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "float.urdf",
        r#"<robot name="x"><link name="a"/><link name="b"/>
           <joint name="free_joint" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#,
    );
    fails(
        &["info", s(&p)],
        &["float.urdf", "unsupported joint type", "free_joint", "floating"],
    );
    let t = write(
        dir.path(),
        "ball.toml",
        "convention = \"standard\"\n[[links]]\njoint = \"spherical\"\na = 1.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\n",
    );
    fails(
        &["info", s(&t)],
        &["ball.toml", "links[0]", "unsupported joint type", "spherical"],
    );
}

fn dh_link(extra: &str) -> String {
    format!("convention = \"standard\"\n[[links]]\njoint = \"revolute\"\na = 1.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\n{extra}\n")
}

#[test]
fn malformed_toml() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.toml", "convention = \"standard\"\n[[links]\njoint = ");
    fails(&["info", s(&p)], &["bad.toml"]);
    let p = write(dir.path(), "typo.toml", &dh_link("mass = 1.0\nmas = 2.0"));
    fails(&["info", s(&p)], &["typo.toml", "mas"]);
    let p = write(
        dir.path(),
        "conv.toml",
        &dh_link("mass = 1.0").replace("standard", "craig"),
    );
    fails(&["info", s(&p)], &["conv.toml", "convention", "craig"]);
    let p = write(
        dir.path(),
        "missing.toml",
        "convention = \"standard\"\n[[links]]\njoint = \"revolute\"\na = 1.0\nmass = 1.0\n",
    );
    fails(&["info", s(&p)], &["missing.toml", "alpha"]);
}

#[test]
fn negative_mass() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "neg.toml", &dh_link("mass = -2.0"));
    fails(&["info", s(&p)], &["neg.toml", "links[0]", "mass", "-2"]);
    let u = write(
        dir.path(),
        "neg.urdf",
        r#"<robot name="x"><link name="a"/><link name="b"><inertial><mass value="-1"/>
           <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
           <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#,
    );
    fails(&["info", s(&u)], &["neg.urdf", "mass", "-1"]);
}

#[test]
fn non_physical_inertia() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "npsd.toml",
        &dh_link("mass = 1.0\ninertia = [1.0, 1.0, -1.0, 0.0, 0.0, 0.0]"),
    );
    fails(
        &["info", s(&p)],
        &["npsd.toml", "links[0]", "inertia", "positive semi-definite"],
    );
    let p = write(
        dir.path(),
        "asym.toml",
        &dh_link("mass = 1.0\ninertia = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"),
    );
    fails(&["info", s(&p)], &["asym.toml", "inertia", "symmetric"]);
    let p = write(dir.path(), "short.toml", &dh_link("mass = 1.0\ninertia = [1.0, 1.0]"));
    fails(&["info", s(&p)], &["short.toml", "inertia"]);
    let p = write(
        dir.path(),
        "shape.toml",
        &dh_link("mass = 1.0\nshape = { kind = \"cylinder\", radius = -0.1, length = 1.0, axis = \"-x\" }"),
    );
    fails(&["info", s(&p)], &["shape.toml", "shape.radius", "-0.1"]);
}

#[test]
fn triangle_inequality_is_a_warning_not_an_error() {
    // Principal moments 1, 1, 3: 1 + 1 < 3 — impossible, but published tables have such values.
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "puma.toml",
        &dh_link("mass = 1.0\ninertia = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]"),
    );
    let o = rodyn(&["info", s(&p)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("warning") && err.contains("triangle inequality"), "{err}");
}

#[test]
fn nan_and_wrong_length_vectors() {
    fails(
        &["inverse", "two-link", "--q", "0.1,NaN", "--qd", "0,0", "--qdd", "0,0"],
        &["--q", "NaN", "not a finite number"],
    );
    fails(
        &["inverse", "two-link", "--q", "0.1,inf", "--qd", "0,0", "--qdd", "0,0"],
        &["--q", "inf", "not a finite number"],
    );
    fails(
        &["inverse", "two-link", "--q", "0.1,abc", "--qd", "0,0", "--qdd", "0,0"],
        &["--q", "abc", "not a number"],
    );
    fails(
        &[
            "inverse",
            "two-link",
            "--q",
            "0.1,0.2,0.3",
            "--qd",
            "0,0",
            "--qdd",
            "0,0",
        ],
        &["--q", "expected 2", "got 3"],
    );
    fails(&["inverse", "two-link", "--q", "0.1,0.2", "--qdd", "0,0"], &["--qd"]);
    fails(
        &[
            "inverse",
            "two-link",
            "--q",
            "0,0",
            "--qd",
            "0,0",
            "--qdd",
            "0,0",
            "--gravity",
            "0,nan,0",
        ],
        &["--gravity", "nan"],
    );
    fails(
        &[
            "inverse",
            "two-link",
            "--q",
            "0,0",
            "--qd",
            "0,0",
            "--qdd",
            "0,0",
            "--gravity",
            "0,1",
        ],
        &["--gravity", "expected 3"],
    );
}

/// A batch that fails on row `bad_line` of a long file must leave no output file (and not
/// touch an existing one).
fn batch_fails_cleanly(csv: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "states.csv", csv);
    let out = dir.path().join("out.csv");
    let mut want: Vec<&str> = vec!["states.csv"];
    want.extend_from_slice(needles);
    fails(
        &["inverse", "two-link", "--states", s(&input), "--output", s(&out)],
        &want,
    );
    assert!(!out.exists(), "a failed batch left {}", out.display());
    assert!(
        others(dir.path(), &[&input]).is_empty(),
        "a failed batch left temporary files"
    );
    // An existing output file is left as it was.
    std::fs::write(&out, "old").unwrap();
    fails(
        &["inverse", "two-link", "--states", s(&input), "--output", s(&out)],
        &want,
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
}

fn long_csv(bad_row: &str) -> String {
    let mut csv = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n");
    for _ in 0..30_000 {
        csv += "0.1,0.2,0.3,0.4,0.5,0.6\n";
    }
    csv += bad_row;
    csv += "\n0.1,0.2,0.3,0.4,0.5,0.6\n";
    csv
}

#[test]
fn csv_with_wrong_number_of_columns() {
    batch_fails_cleanly(&long_csv("0.1,0.2,0.3"), &["line 30002", "3 fields", "6"]);
}

#[test]
fn csv_with_nan() {
    batch_fails_cleanly(
        &long_csv("0.1,NaN,0.3,0.4,0.5,0.6"),
        &["line 30002", "q2", "not finite"],
    );
    batch_fails_cleanly(
        &long_csv("0.1,x,0.3,0.4,0.5,0.6"),
        &["line 30002", "q2", "not a number"],
    );
}

#[test]
fn csv_missing_columns_and_files() {
    batch_fails_cleanly("q1,q2,qd1,qd2\n0,0,0,0\n", &["missing columns", "qdd1", "qdd2"]);
    batch_fails_cleanly("", &["empty"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    fails(
        &[
            "inverse",
            "two-link",
            "--states",
            "/nonexistent/states.csv",
            "--output",
            s(&out),
        ],
        &["/nonexistent/states.csv"],
    );
    assert!(!out.exists());
}

#[test]
fn help_states_units() {
    let h = ok(&["--help"]);
    assert!(h.contains("SI"), "{h}");
    let h = ok(&["inverse", "--help"]);
    for part in ["--q", "--states", "--algo", "rad", "N·m"] {
        assert!(h.contains(part), "inverse --help lacks {part}: {h}");
    }
}

// ---------------------------------------------------------------- one vocabulary

#[test]
fn field_names_outside_terms() {
    // The field's names everywhere but `terms`: M, g, C(q, qd); no lecture D or C keys.
    let m = json(&["mass-matrix", "two-link", "--q", "0.3,0.2", "--json"]);
    assert!(m.get("mass_matrix").is_some() && m.get("D").is_none(), "{m}");
    let g = json(&["gravity", "two-link", "--q", "0.3,0.2", "--json"]);
    assert!(g.get("gravity").is_some() && g.get("C").is_none(), "{g}");
    let c = json(&["coriolis", "two-link", "--q", "0.3,0.2", "--qd", "1,2", "--json"]);
    assert!(c.get("coriolis").is_some(), "{c}");
    let text = ok(&["mass-matrix", "two-link", "--q", "0.3,0.2"]);
    assert!(text.starts_with("M(q) (joint-space mass matrix"), "{text}");
    let text = ok(&["gravity", "two-link", "--q", "0.3,0.2"]);
    assert!(text.starts_with("g(q) (gravity torques"), "{text}");
    let text = ok(&["coriolis", "two-link", "--q", "0.3,0.2", "--qd", "1,2"]);
    assert!(text.starts_with("C(q, qd) (Coriolis matrix"), "{text}");
    for t in [
        ok(&["mass-matrix", "two-link", "--q", "0.3,0.2"]),
        ok(&["gravity", "two-link", "--q", "0.3,0.2"]),
        ok(&["info", "two-link"]),
        ok(&["energy", "two-link", "--q", "0.3,0.2", "--qd", "1,2"]),
    ] {
        assert!(!t.contains("D (") && !t.contains("C (") && !t.contains("D(q)"), "{t}");
    }
    // Batch headers: g1..gn for gravity, m/c for the matrices.
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", STATES);
    assert!(ok(&["gravity", "two-link", "--states", s(&input)]).starts_with("g1,g2\n"));
    // The help of `mass-matrix` and `gravity` names the field first, the lecture in brackets.
    let h = ok(&["--help"]);
    assert!(
        h.contains("mass matrix M(q) (the lecture's D)") && h.contains("g(q) (the lecture's C)"),
        "{h}"
    );
}

// ---------------------------------------------------------------- 0-DOF models

const RIGID: &str = r#"<robot name="rigid"><link name="base"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="base"/><child link="b"/></joint></robot>"#;

#[test]
fn zero_dof_model_gives_empty_answers_or_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let m = write(dir.path(), "rigid.urdf", RIGID);
    let m = s(&m);
    assert_eq!(json(&["info", m, "--json"])["dof"], 0);
    assert!(ok(&["info", m]).contains("(no moving joints)"));
    // Empty vectors, given as `--q ""` or left out.
    for args in [
        vec!["inverse", m, "--q", "", "--qd", "", "--qdd", "", "--json"],
        vec!["inverse", m, "--json"],
    ] {
        let v = json(&args);
        assert_eq!(v["tau"], Value::Array(vec![]), "{v}");
    }
    assert_eq!(json(&["forward", m, "--q", "", "--json"])["qdd"], Value::Array(vec![]));
    assert_eq!(
        json(&["gravity", m, "--q", "", "--json"])["gravity"],
        Value::Array(vec![])
    );
    assert_eq!(
        json(&["mass-matrix", m, "--q", "", "--json"])["mass_matrix"],
        Value::Array(vec![])
    );
    assert_eq!(json(&["coriolis", m, "--json"])["coriolis"], Value::Array(vec![]));
    let en = json(&["energy", m, "--q", "", "--qd", "", "--json"]);
    assert_eq!(
        (en["kinetic_energy"].as_f64(), en["potential_energy"].as_f64()),
        (Some(0.0), Some(0.0))
    );
    let t = json(&["terms", m, "--q", "", "--json"]);
    assert_eq!(t["D"], Value::Array(vec![]));
    assert!(ok(&["inverse", m]).contains("(no joints)"));
    assert!(ok(&["terms", m]).contains("(0 × 0: no joints)"));
    // A value where none is expected is still an error.
    fails(&["gravity", m, "--q", "0.1"], &["--q", "expected 0", "got 1"]);
    fails(&["bench", m], &["rigid", "no joints", "nothing to time"]);
    // Batches: energies are rows of zeros; a batch with no output columns is an error.
    let input = write(dir.path(), "in.csv", "t\n1\n2\n");
    assert_eq!(
        ok(&["energy", m, "--states", s(&input)]),
        "kinetic,potential\n0.0,0.0\n0.0,0.0\n"
    );
    let out = dir.path().join("out.csv");
    fails(
        &["inverse", m, "--states", s(&input), "--output", s(&out)],
        &["rigid", "no joints", "no columns"],
    );
    assert!(!out.exists());
}

// ---------------------------------------------------------------- bench

#[test]
fn bench_samples_infinite_and_huge_limits() {
    let dir = tempfile::tempdir().unwrap();
    let toml = write(
        dir.path(),
        "huge.toml",
        &dh_link("mass = 1.0\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\nqlim = [-1e308, 1e308]"),
    );
    let v = json(&[
        "bench",
        s(&toml),
        "--json",
        "--reps",
        "1",
        "--min-rep-ms",
        "0",
        "--only",
        "rnea",
    ]);
    assert!(v["rnea"]["median_ns"].as_f64().unwrap() > 0.0, "{v}");
    for (name, lower, upper) in [("low", "-inf", "1"), ("high", "-1", "inf"), ("both", "-1e308", "1e308")] {
        let urdf = write(
            dir.path(),
            &format!("{name}.urdf"),
            &format!(
                r#"<robot name="x"><link name="a"/><link name="b"><inertial><mass value="1"/>
                   <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
                   <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
                   <limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/></joint></robot>"#
            ),
        );
        let o = rodyn(&[
            "bench",
            s(&urdf),
            "--json",
            "--reps",
            "1",
            "--min-rep-ms",
            "0",
            "--only",
            "aba",
        ]);
        let err = stderr(&o);
        assert!(!err.contains("panicked"), "{name}: {err}");
        // A loader may refuse an infinite limit (with a message naming it); it must not panic.
        if o.status.success() {
            let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
            assert!(v["aba"]["median_ns"].as_f64().unwrap() > 0.0, "{v}");
        } else {
            assert!(
                err.contains("limit") || err.contains("lower") || err.contains("upper"),
                "{err}"
            );
        }
    }
}

#[test]
fn bench_options_are_validated() {
    fails(&["bench", "two-link", "--reps", "0"], &["--reps", "0", "1..=1000000"]);
    fails(
        &["bench", "two-link", "--min-rep-ms", "18446744073709551615"],
        &["--min-rep-ms", "0..=600000"],
    );
    fails(
        &["bench", "two-link", "--only", "rnea,fft"],
        &["--only", "fft", "lagrange-euler"],
    );
    fails(&["bench", "two-link", "--throughput=-1"], &["--throughput"]);
    // The algorithm names, and the JSON's key for each, with the old spelling accepted.
    let v = json(&[
        "bench",
        "two-link",
        "--json",
        "--reps",
        "1",
        "--min-rep-ms",
        "0",
        "--only",
        "lagrange_euler,crba",
    ]);
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert!(
        v["lagrange_euler"]["median_ns"].is_f64() && v["crba"]["median_ns"].is_f64(),
        "{v}"
    );
    assert!(v.get("rnea").is_none(), "{keys:?}");
    assert!(matches!(v["clock"].as_str(), Some("thread_cpu") | Some("wall")), "{v}");
    let text = ok(&[
        "bench",
        "two-link",
        "--reps",
        "1",
        "--min-rep-ms",
        "0",
        "--only",
        "rnea",
    ]);
    assert!(
        text.contains("1 repetitions") && text.contains("thread CPU time"),
        "{text}"
    );
}

// ---------------------------------------------------------------- closed or full stdout

/// Every non-batch command (and a batch to stdout), quick settings.
fn every_command() -> Vec<Vec<&'static str>> {
    let q = "0.1,-0.4,0.7,-1.2,0.3,0.9";
    vec![
        vec!["models"],
        vec!["models", "--json"],
        vec!["info", "panda"],
        vec!["info", "panda", "--json"],
        vec!["inverse", "ur5", "--q", q, "--qd", q, "--qdd", q],
        vec!["forward", "ur5", "--q", q, "--qd", q, "--tau", q, "--json"],
        vec!["terms", "ur5", "--q", q, "--qd", q],
        vec!["mass-matrix", "ur5", "--q", q],
        vec!["coriolis", "ur5", "--q", q, "--qd", q],
        vec!["gravity", "ur5", "--q", q, "--json"],
        vec!["energy", "ur5", "--q", q, "--qd", q],
        vec![
            "bench",
            "two-link",
            "--reps",
            "1",
            "--min-rep-ms",
            "0",
            "--only",
            "rnea",
        ],
        vec![
            "bench",
            "two-link",
            "--reps",
            "1",
            "--min-rep-ms",
            "0",
            "--only",
            "rnea",
            "--json",
        ],
    ]
}

#[test]
fn full_stdout_is_an_error_on_stderr() {
    for args in every_command() {
        let o = Command::new(env!("CARGO_BIN_EXE_rodyn"))
            .args(&args)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains("writing to stdout") && err.contains("No space left"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn closed_pipe_ends_quietly_with_141() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n");
    for _ in 0..50_000 {
        csv += "0.1,0.2,0.3,0.4,0.5,0.6\n";
    }
    let input = write(dir.path(), "in.csv", &csv);
    let mut all = every_command();
    all.push(vec!["inverse", "two-link", "--states", s(&input)]);
    for args in all {
        // The reading end is closed before rodyn starts: its first write fails with EPIPE.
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
    // And a reader that goes after the first line of a long output (`| head -1`).
    let mut child = Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(["inverse", "two-link", "--states", s(&input)])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(child.stdout.take().unwrap()), &mut first).unwrap();
    assert_eq!(first, "tau1,tau2\n");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(141), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
}

// ---------------------------------------------------------------- non-finite results

#[test]
fn non_finite_results_are_errors_naming_the_quantity() {
    let z = "0,0";
    fails(
        &["inverse", "two-link", "--q", z, "--qd", "1e200,0", "--qdd", z],
        &["tau", "not finite", "tau1", "too large"],
    );
    fails(
        &[
            "inverse",
            "two-link",
            "--q",
            z,
            "--qd",
            "1e200,0",
            "--qdd",
            z,
            "--algo",
            "lagrange-euler",
        ],
        &["tau", "not finite"],
    );
    let err = fails(
        &["forward", "two-link", "--q", z, "--qd", "1e200,0", "--tau", z],
        &["qdd", "not finite", "nonlinear effects"],
    );
    assert!(!err.contains("singular"), "{err}");
    fails(
        &[
            "forward", "two-link", "--q", z, "--qd", "1e200,0", "--tau", z, "--algo", "cholesky",
        ],
        &["qdd", "not finite"],
    );
    fails(
        &["gravity", "two-link", "--q", z, "--gravity", "0,1e308,0"],
        &["gravity torques g(q)", "not finite", "g1"],
    );
    fails(
        &["energy", "two-link", "--q", z, "--qd", "1e200,0"],
        &["energy", "not finite", "kinetic"],
    );
    fails(
        &["coriolis", "two-link", "--q", "0,1", "--qd", "1e308,1e308"],
        &["Coriolis matrix", "not finite", "c1_"],
    );
    fails(&["terms", "two-link", "--q", z, "--qd", "1e200,0"], &["not finite"]);
    // A model that is too large: a = 1e200 m.
    let dir = tempfile::tempdir().unwrap();
    let big = write(
        dir.path(),
        "big.toml",
        &dh_link("mass = 1.0\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]").replace("a = 1.0", "a = 1e200"),
    );
    fails(
        &["mass-matrix", s(&big), "--q", "0"],
        &["mass matrix M(q)", "not finite", "m1_1"],
    );
    // A really singular mass matrix is still reported as such.
    let massless = write(dir.path(), "massless.toml", &dh_link("mass = 0.0"));
    fails(
        &["forward", s(&massless), "--q", "0", "--qd", "0", "--tau", "1"],
        &["qdd", "singular"],
    );
    // Batches name the row.
    batch_fails_cleanly(
        &long_csv("0.1,0.2,1e200,0.4,0.5,0.6"),
        &["line 30002", "tau", "not finite"],
    );
}

// ---------------------------------------------------------------- output files

#[cfg(unix)]
fn mode(p: &Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
}

#[cfg(unix)]
#[test]
fn output_keeps_links_modes_and_special_files() {
    use std::os::unix::fs::{symlink, FileTypeExt, PermissionsExt};
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", STATES);
    let want = ok(&["inverse", "two-link", "--states", s(&input)]);
    // An existing file keeps its permissions.
    let out = write(dir.path(), "out.csv", "old");
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
    ok(&["inverse", "two-link", "--states", s(&input), "--output", s(&out)]);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), want);
    assert_eq!(mode(&out), 0o640);
    // A new file gets 0666 less the umask, like any created file.
    let new = dir.path().join("new.csv");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "umask 027 && exec {} inverse two-link --states {} --output {}",
            env!("CARGO_BIN_EXE_rodyn"),
            s(&input),
            s(&new)
        ))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(mode(&new), 0o640);
    // A symbolic link (relative, through a second link) stays a link; its target is written.
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let target = write(&sub, "target.csv", "old");
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o604)).unwrap();
    symlink("sub/target.csv", dir.path().join("link1.csv")).unwrap();
    let link = dir.path().join("link2.csv");
    symlink("link1.csv", &link).unwrap();
    ok(&["inverse", "two-link", "--states", s(&input), "--output", s(&link)]);
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), want);
    assert_eq!(mode(&target), 0o604);
    // A dangling link: its target is created.
    let dangling = dir.path().join("dangling.csv");
    symlink("sub/created.csv", &dangling).unwrap();
    ok(&["inverse", "two-link", "--states", s(&input), "--output", s(&dangling)]);
    assert_eq!(std::fs::read_to_string(sub.join("created.csv")).unwrap(), want);
    assert!(std::fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
    // A FIFO is written, not replaced.
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    ok(&["inverse", "two-link", "--states", s(&input), "--output", s(&fifo)]);
    assert_eq!(reader.join().unwrap(), want);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // A character device is written, not replaced (as root this replaced /dev/null before).
    ok(&["inverse", "two-link", "--states", s(&input), "--output", "/dev/null"]);
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    // A directory is refused.
    fails(
        &["inverse", "two-link", "--states", s(&input), "--output", s(&sub)],
        &["is a directory"],
    );
    let leftovers: Vec<PathBuf> = others(dir.path(), &[])
        .into_iter()
        .chain(others(&sub, &[]))
        .filter(|p| p.to_string_lossy().contains(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[cfg(unix)]
#[test]
fn output_equal_to_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", STATES);
    std::os::unix::fs::symlink("in.csv", dir.path().join("alias.csv")).unwrap();
    std::fs::hard_link(&input, dir.path().join("hard.csv")).unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let dotted = format!("{}/../in.csv", s(&sub));
    for out in [
        s(&input).to_string(),
        dotted,
        s(&dir.path().join("alias.csv")).to_string(),
        s(&dir.path().join("hard.csv")).to_string(),
    ] {
        fails(
            &["inverse", "two-link", "--states", s(&input), "--output", &out],
            &["--output", "is the states file", "in.csv"],
        );
        assert_eq!(std::fs::read_to_string(&input).unwrap(), STATES, "{out}");
    }
}

/// Sends `signal` to a batch once its temporary file exists; the file must be removed and the
/// exit status 128 + the signal number.
#[cfg(unix)]
#[test]
fn signals_remove_the_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    // Long enough (seconds in a debug build) to be caught running.
    let mut csv = String::from("q1,q2,q3,q4,q5,q6,q7,q8,q9\n");
    for k in 0..300_000 {
        csv += &format!("{},0.2,0.3,-0.4,0.5,0.6,0.7,0.01,0.02\n", k as f64 * 1e-6);
    }
    let input = write(dir.path(), "in.csv", &csv);
    let out = dir.path().join("out.csv");
    for (signal, number) in [("TERM", 15), ("INT", 2), ("HUP", 1)] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_rodyn"))
            .args([
                "mass-matrix",
                "panda",
                "--algo",
                "lagrange-euler",
                "--states",
                s(&input),
                "--output",
                s(&out),
            ])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let partial = |d: &Path| {
            others(d, &[&input])
                .into_iter()
                .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(".rodyn-"))
        };
        let start = std::time::Instant::now();
        let tmp = loop {
            if let Some(p) = partial(dir.path()) {
                break p;
            }
            assert!(
                child.try_wait().unwrap().is_none(),
                "the batch ended before its temporary file was seen"
            );
            assert!(start.elapsed().as_secs() < 60, "no temporary file appeared");
            std::thread::sleep(std::time::Duration::from_millis(2));
        };
        assert!(tmp.to_string_lossy().ends_with(".partial"), "{tmp:?}");
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(128 + number), "SIG{signal}: {}", stderr(&o));
        assert!(partial(dir.path()).is_none(), "SIG{signal} left {tmp:?}");
        assert!(!out.exists(), "SIG{signal} left an output file");
    }
}

// ---------------------------------------------------------------- CSV

#[test]
fn csv_duplicate_and_foreign_joint_columns() {
    batch_fails_cleanly(
        "q1,q2,qd1,qd2,qdd1,qdd2,q1\n0,0,0,0,0,0,1\n",
        &["columns 1 and 7", "both named `q1`"],
    );
    // A 3-joint states file for the 2-joint arm: q3.. name joints it does not have.
    batch_fails_cleanly(
        "q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau3\n0,0,0,0,0,0,0,0,0,0\n",
        &["q3, qd3, qdd3, tau3", "2-joint model does not have", "1..2"],
    );
    batch_fails_cleanly(
        "q0,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n",
        &["column q0", "does not have"],
    );
    // Other extra columns stay fine (`extra`, `qx`, `tau_max`, `q1b`).
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "in.csv",
        "time,q1,q2,qx,tau_max,q1b,qd1,qd2,qdd1,qdd2\n0,0.1,0.2,9,9,9,0,0,0,0\n",
    );
    let out = ok(&["inverse", "two-link", "--states", s(&input)]);
    let row: Vec<f64> = out
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    close(&row, &two_link_tau([0.1, 0.2], [0.0; 2], [0.0; 2]), 1e-12);
}

#[test]
fn csv_invalid_utf8_names_row_column_and_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("states.csv");
    std::fs::write(&input, b"q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0\n0,1\xff5,0,0,0,0\n").unwrap();
    let out = dir.path().join("out.csv");
    fails(
        &["inverse", "two-link", "--states", s(&input), "--output", s(&out)],
        &["states.csv", "line 3", "column `q2`", "`1\u{fffd}5`", "not valid UTF-8"],
    );
    assert!(!out.exists());
}

#[test]
fn csv_line_length_is_capped() {
    // A 2 MiB line: an error naming it, before the reader's buffers grow with it.
    let mut csv = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0\n0,0,0,0,0,");
    csv.push_str(&"1".repeat(2 << 20));
    csv.push('\n');
    batch_fails_cleanly(&csv, &["line 3 is longer than 1 MiB"]);
    // A long header too.
    let header = format!("q1,q2,qd1,qd2,qdd1,qdd2,{}\n", "x".repeat(2 << 20));
    batch_fails_cleanly(&header, &["line 1 is longer than 1 MiB"]);
    // A line of just under 1 MiB is fine (an extra column holding a long note).
    let dir = tempfile::tempdir().unwrap();
    let row = format!("0.1,0.2,0,0,0,0,{}\n", "y".repeat((1 << 20) - 20));
    let input = write(
        dir.path(),
        "in.csv",
        &format!("q1,q2,qd1,qd2,qdd1,qdd2,note\n{row}{row}"),
    );
    assert_eq!(ok(&["inverse", "two-link", "--states", s(&input)]).lines().count(), 3);
}

// ---------------------------------------------------------------- messages

#[test]
fn names_from_files_are_escaped_and_cut() {
    let dir = tempfile::tempdir().unwrap();
    let evil = "a\\n  2 forged\\u001b[31m\\u202e";
    let long = "n".repeat(500);
    let p = write(
        dir.path(),
        "evil.toml",
        &format!(
            "name = \"robot\\u001b]0;title\\u0007\"\nconvention = \"standard\"\n\
             [[links]]\njoint = \"revolute\"\na = 1.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\nname = \"{evil}\"\n\
             [[links]]\njoint = \"revolute\"\na = 1.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = 1.0\nname = \"{long}\"\n"
        ),
    );
    for text in [
        ok(&["info", s(&p)]),
        ok(&["gravity", s(&p), "--q", "0,0"]),
        ok(&["terms", s(&p), "--q", "0,0", "--qd", "0,0"]),
    ] {
        assert!(
            !text.contains('\u{1b}') && !text.contains('\u{7}') && !text.contains('\u{202e}'),
            "{text:?}"
        );
        assert!(!text.contains("\n  2 forged"), "{text}");
        assert!(text.contains("a\\n  2 forged\\u{1b}[31m\\u{202e}"), "{text}");
        assert!(
            text.contains(&format!("{}…(500 bytes)", "n".repeat(80))) && !text.contains(&long),
            "{text}"
        );
    }
    assert!(ok(&["info", s(&p)]).contains("robot\\u{1b}]0;title\\u{7}"));
    // JSON keeps the names exactly (escaped by JSON itself).
    let v = json(&["info", s(&p), "--json"]);
    assert_eq!(v["joints"][0]["name"], "a\n  2 forged\u{1b}[31m\u{202e}");
    assert_eq!(v["joints"][1]["name"], long.as_str());
    // Warnings about a named part are one line, escaped.
    let w = write(
        dir.path(),
        "warn.toml",
        &dh_link("mass = 1.0\ninertia = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]\nname = \"x\\nwarning: forged\\u001b[2J\""),
    );
    let o = rodyn(&["info", s(&w)]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("x\\nwarning: forged\\u{1b}[2J") && !err.contains('\u{1b}'),
        "{err:?}"
    );
    // Errors echo CSV text escaped too.
    let csv = write(dir.path(), "bad.csv", "q1,q2\n0,\u{1b}[2J\n");
    let err = fails(&["gravity", s(&p), "--states", s(&csv)], &["column `q2`", "\\u{1b}[2J"]);
    assert!(!err.contains('\u{1b}'), "{err:?}");
}

// ---------------------------------------------------------------- complexity

/// Links of the long chain of [`rnea_on_a_long_chain_builds_only_what_it_uses`]: the CLI builds
/// no O(n²) Lagrange–Euler workspace for RNEA, and `Model::new` lays out the tree in O(n).
const LONG_CHAIN: usize = 10_000;

/// A planar chain of `n` revolute links (DH, α = 0), each `a` m long with mass `m` kg at its
/// middle, under gravity −9.81 y.
fn planar_chain(n: usize, a: f64, m: f64) -> String {
    let mut t = String::from("name = \"chain\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n");
    for _ in 0..n {
        t += &format!(
            "[[links]]\njoint = \"revolute\"\na = {a}\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = {m}\n\
             com = [{}, 0.0, 0.0]\ninertia = [1e-9, 1e-9, 1e-9, 0.0, 0.0, 0.0]\n",
            -a / 2.0
        );
    }
    t
}

#[test]
fn rnea_on_a_long_chain_builds_only_what_it_uses() {
    // At rest and stretched along x, joint k holds the links beyond it:
    // τ_k = g m Σ_{i ≥ k} (x_i − x_k), with the middle of link i at x_i = (i − ½) a.
    const N: usize = LONG_CHAIN;
    let (a, m, g) = (1e-3, 1e-3, 9.81);
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "chain.toml", &planar_chain(N, a, m));
    let zeros = vec!["0"; N].join(",");
    let v = json(&[
        "inverse",
        s(&p),
        "--q",
        &zeros,
        "--qd",
        &zeros,
        "--qdd",
        &zeros,
        "--json",
    ]);
    let tau = floats(&v["tau"]);
    assert_eq!(tau.len(), N);
    for k in [1usize, 2, N / 2, N] {
        let want: f64 = (k..=N).map(|i| g * m * ((i as f64 - 0.5) - (k as f64 - 1.0)) * a).sum();
        close(&[tau[k - 1]], &[want], 1e-9);
    }
}

// ---------------------------------------------------------------- fuzzing end to end

proptest::proptest! {
    // 48 runs of the binary by default; PROPTEST_CASES sets a longer campaign.
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
    ))]

    /// Mutated states files through the whole binary: exit 0 with one output row per input
    /// row, or exit 1 with a message and no output file; never a panic.
    #[test]
    fn mutated_batches_succeed_or_fail_cleanly(
        edits in proptest::collection::vec(
            (0usize..400, proptest::sample::select(vec![",", "\n", "\"", "x", "1e308", "-", "", "\u{ff}", "q3"]), 0usize..3),
            0..6,
        ),
        command in proptest::sample::select(vec!["inverse", "forward", "mass-matrix", "coriolis", "gravity", "energy"]),
    ) {
        let mut text = String::from(STATES).into_bytes();
        for (at, token, deletes) in edits {
            let k = at % (text.len() + 1);
            let end = (k + deletes).min(text.len());
            text.splice(k..end, token.bytes());
        }
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, &text).unwrap();
        let out = dir.path().join("out.csv");
        let o = rodyn(&[command, "two-link", "--states", s(&input), "--output", s(&out)]);
        let err = stderr(&o);
        proptest::prop_assert!(!err.contains("panicked"), "{}", err);
        match o.status.code() {
            Some(0) => {
                // One output row per input record (csv counts records; a quoted field may span lines).
                let rows = std::fs::read_to_string(&out).unwrap().lines().count();
                let records = csv::Reader::from_reader(&text[..]).byte_records().count();
                proptest::prop_assert_eq!(rows, records + 1);
            }
            Some(1) => {
                proptest::prop_assert!(err.starts_with("error: "), "{}", err);
                proptest::prop_assert!(!out.exists());
            }
            code => proptest::prop_assert!(false, "exit {:?}: {}", code, err),
        }
        let left: Vec<PathBuf> = others(dir.path(), &[&input, &out]);
        proptest::prop_assert!(left.is_empty(), "{:?}", left);
    }
}
