//! `rodyn derivatives` end to end: single states (JSON and text) and batches against Pinocchio
//! 4.1's fixtures (`crates/rodyn/tests/fixtures/pinocchio/`, computeRNEADerivatives and
//! computeABADerivatives), M⁻¹ against `rodyn mass-matrix`, and bad input (clear message, non-zero
//! exit, no output file left behind, no panic).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
#[path = "support/run.rs"]
mod run;
use run::{json, ok, rodyn, stderr};

const TOL: f64 = 1e-9;

/// Expects exit 1 (or 2 from the argument parser), no panic, and every needle in the message.
fn fails(args: &[&str], needles: &[&str]) {
    let o = rodyn(args);
    let err = stderr(&o);
    assert!(
        matches!(o.status.code(), Some(1) | Some(2)),
        "rodyn {args:?} should fail; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "rodyn {args:?} panicked: {err}");
    for n in needles {
        assert!(
            err.contains(n),
            "rodyn {args:?}: error should mention `{n}`, got: {err}"
        );
    }
    assert!(o.stdout.is_empty(), "rodyn {args:?} printed a partial result");
}

fn fixtures(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rodyn/tests/fixtures/pinocchio")
        .join(robot)
}

fn urdf(robot: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../rodyn/models/urdf/{robot}.urdf"));
    p.to_str().unwrap().to_string()
}

/// A CSV file: header and rows of raw fields (kept as text: exact values for the flags).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(str::to_string).collect()).collect();
    (header, rows)
}

/// The fields `{prefix}1..{prefix}n` of `row`, comma-joined (a flag value).
fn field_list(header: &[String], row: &[String], prefix: &str, n: usize) -> String {
    (1..=n)
        .map(|i| {
            let c = header.iter().position(|h| *h == format!("{prefix}{i}")).unwrap();
            row[c].clone()
        })
        .collect::<Vec<_>>()
        .join(",")
}

/// The n × n matrix `{prefix}{i}_{j}` of `row`, row-major.
fn matrix(header: &[String], row: &[String], prefix: &str, n: usize) -> Vec<f64> {
    (1..=n)
        .flat_map(|i| (1..=n).map(move |j| (i, j)))
        .map(|(i, j)| {
            let c = header
                .iter()
                .position(|h| *h == format!("{prefix}{i}_{j}"))
                .unwrap_or_else(|| panic!("no column {prefix}{i}_{j}"));
            row[c].parse::<f64>().unwrap()
        })
        .collect()
}

/// JSON n × n rows, flattened row-major.
fn json_matrix(v: &Value, key: &str, n: usize) -> Vec<f64> {
    let rows = v[key].as_array().unwrap_or_else(|| panic!("no key {key} in {v}"));
    assert_eq!(rows.len(), n, "{key}: {n} rows");
    rows.iter()
        .flat_map(|r| {
            let r = r.as_array().unwrap();
            assert_eq!(r.len(), n, "{key}: {n} columns");
            r.iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>()
        })
        .collect()
}

fn close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let e = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
        .fold(0.0, f64::max);
    assert!(e <= tol, "{what}: error {e:.3e}\n got  {got:?}\n want {want:?}");
}

#[test]
fn single_states_match_pinocchio() {
    for (robot, n) in [("ur5_robot", 6), ("panda", 9)] {
        let d = fixtures(robot);
        let (hs, states) = read_csv(&d.join("states.csv"));
        let (hr, rnea) = read_csv(&d.join("rnea_derivatives.csv"));
        let (ha, aba) = read_csv(&d.join("aba_derivatives.csv"));
        let model = urdf(robot);
        for k in [0, 17] {
            let st = &states[k];
            let (q, qd) = (field_list(&hs, st, "q", n), field_list(&hs, st, "qd", n));
            let (qdd, tau) = (field_list(&hs, st, "qdd", n), field_list(&hs, st, "tau", n));
            let qa = format!("--q={q}");
            let qda = format!("--qd={qd}");
            let v = json(&["derivatives", &model, &qa, &qda, &format!("--qdd={qdd}"), "--json"]);
            assert_eq!(v["joints"].as_array().unwrap().len(), n);
            assert!(v.get("minv").is_none(), "inverse dynamics has no minv");
            close(
                "dtau_dq",
                &json_matrix(&v, "dtau_dq", n),
                &matrix(&hr, &rnea[k], "dtau_dq", n),
                TOL,
            );
            close(
                "dtau_dqd",
                &json_matrix(&v, "dtau_dqd", n),
                &matrix(&hr, &rnea[k], "dtau_dv", n),
                TOL,
            );

            let v = json(&["derivatives", &model, &qa, &qda, &format!("--tau={tau}"), "--json"]);
            close(
                "dqdd_dq",
                &json_matrix(&v, "dqdd_dq", n),
                &matrix(&ha, &aba[k], "dqdd_dq", n),
                TOL,
            );
            close(
                "dqdd_dqd",
                &json_matrix(&v, "dqdd_dqd", n),
                &matrix(&ha, &aba[k], "dqdd_dv", n),
                TOL,
            );
            let minv = json_matrix(&v, "minv", n);
            close("minv", &minv, &matrix(&ha, &aba[k], "minv", n), TOL);
            // M⁻¹ M = 1 with M from `rodyn mass-matrix`.
            let m = json_matrix(&json(&["mass-matrix", &model, &qa, "--json"]), "mass_matrix", n);
            let mut prod = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    prod[i * n + j] = (0..n).map(|l| minv[i * n + l] * m[l * n + j]).sum();
                }
            }
            let eye: Vec<f64> = (0..n * n).map(|e| if e / n == e % n { 1.0 } else { 0.0 }).collect();
            close("minv M = 1", &prod, &eye, 1e-10);
        }
    }
}

#[test]
fn text_output_names_the_matrices() {
    let out = ok(&[
        "derivatives",
        "two-link",
        "--q",
        "0.3,-0.5",
        "--qd",
        "1,0.5",
        "--qdd",
        "0.1,0.2",
    ]);
    assert!(out.contains("dtau/dq ") && out.contains("dtau/dqd"), "{out}");
    assert_eq!(out.lines().count(), 1 + 2 * 3, "{out}");
    let out = ok(&[
        "derivatives",
        "two-link",
        "--q",
        "0.3,-0.5",
        "--qd",
        "1,0.5",
        "--tau",
        "0.1,0.2",
    ]);
    assert!(
        out.contains("dqdd/dq ") && out.contains("dqdd/dqd") && out.contains("M(q)^-1"),
        "{out}"
    );
    let v = json(&[
        "derivatives",
        "two-link",
        "--q",
        "0,0",
        "--qd",
        "0,0",
        "--tau",
        "0,0",
        "--json",
    ]);
    assert_eq!(
        json_matrix(&v, "dqdd_dqd", 2),
        vec![0.0; 4],
        "no velocity, no velocity derivative"
    );
}

#[test]
fn batches_match_pinocchio_row_by_row() {
    let dir = tempfile::tempdir().unwrap();
    for robot in ["kinova", "tree_mix"] {
        let d = fixtures(robot);
        let model = if robot == "tree_mix" {
            d.join("../urdf/tree_mix.urdf").to_str().unwrap().to_string()
        } else {
            urdf(robot)
        };
        // The derivative fixtures hold the first rows of states.csv.
        let rows = read_csv(&d.join("rnea_derivatives.csv")).1.len();
        let text = std::fs::read_to_string(d.join("states.csv")).unwrap();
        let head: Vec<&str> = text.lines().take(rows + 1).collect();
        let states = dir.path().join(format!("{robot}-states.csv"));
        std::fs::write(&states, head.join("\n") + "\n").unwrap();
        let n = read_csv(&d.join("rnea.csv")).0.len();
        for (dynamics, file, names) in [
            (
                "inverse",
                "rnea_derivatives.csv",
                [("dtau_dq", "dtau_dq"), ("dtau_dqd", "dtau_dv"), ("", "")],
            ),
            (
                "forward",
                "aba_derivatives.csv",
                [("dqdd_dq", "dqdd_dq"), ("dqdd_dqd", "dqdd_dv"), ("minv", "minv")],
            ),
        ] {
            let out = dir.path().join(format!("{robot}-{dynamics}.csv"));
            let args = [
                "derivatives",
                &model,
                "--states",
                states.to_str().unwrap(),
                "--dynamics",
                dynamics,
            ];
            ok(&[&args[..], &["--output", out.to_str().unwrap()]].concat());
            let (hg, got) = read_csv(&out);
            let (hw, want) = read_csv(&d.join(file));
            assert_eq!(got.len(), want.len(), "{robot} {dynamics}: one row per state");
            let blocks: Vec<_> = names.iter().filter(|(a, _)| !a.is_empty()).collect();
            assert_eq!(hg.len(), blocks.len() * n * n, "{robot} {dynamics}: columns {hg:?}");
            assert_eq!(hg[0], format!("{}1_1", blocks[0].0));
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                for (ours, theirs) in &blocks {
                    close(
                        &format!("{robot} {dynamics} row {k} {ours}"),
                        &matrix(&hg, g, ours, n),
                        &matrix(&hw, w, theirs, n),
                        TOL,
                    );
                }
            }
            // stdout gives the same bytes as the file.
            assert_eq!(ok(&args), std::fs::read_to_string(&out).unwrap());
        }
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let m = "two-link";
    let base = ["derivatives", m, "--q", "0.1,0.2", "--qd", "0.3,0.4"];
    let with = |extra: &[&str]| -> Vec<String> { base.iter().chain(extra).map(|s| s.to_string()).collect() };
    let run = |args: Vec<String>, needles: &[&str]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        fails(&a, needles);
    };
    run(with(&["--qdd", "1,2", "--tau", "1,2"]), &["--qdd", "--tau", "not both"]);
    run(with(&[]), &["missing --qdd", "--tau"]);
    run(
        with(&["--qdd", "1,2", "--dynamics", "forward"]),
        &["--dynamics forward", "--qdd"],
    );
    run(with(&["--qdd", "1,2,3"]), &["--qdd", "3", "2"]);
    run(with(&["--tau", "1,NaN"]), &["--tau", "NaN"]);
    run(with(&["--tau", "1,x"]), &["--tau", "`x` is not a number"]);
    run(
        with(&["--qdd", "1,2", "--dynamics", "sideways"]),
        &["--dynamics", "sideways"],
    );
    fails(&["derivatives", m, "--q", "0.1,0.2", "--qdd", "1,2"], &["missing --qd"]);
    // Finite inputs whose result overflows f64: the entry is named.
    fails(
        &[
            "derivatives",
            m,
            "--q",
            "0.1,0.2",
            "--qd",
            "1e200,1e200",
            "--qdd",
            "0,0",
        ],
        &["inverse-dynamics derivatives", "not finite", "dtau_dq"],
    );
    fails(
        &[
            "derivatives",
            m,
            "--q",
            "0.1,0.2",
            "--qd",
            "1e200,1e200",
            "--tau",
            "0,0",
        ],
        &["forward-dynamics derivatives", "not finite"],
    );
}

#[test]
fn bad_batches_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = write("good.csv", "q1,q2,qd1,qd2,qdd1,qdd2\n0.1,0.2,0.3,0.4,0.5,0.6\n");
    let out = dir.path().join("out.csv");
    let (g, o) = (good.to_str().unwrap(), out.to_str().unwrap());
    fails(
        &["derivatives", "two-link", "--states", g],
        &["--states needs --dynamics"],
    );
    fails(
        &[
            "derivatives",
            "two-link",
            "--states",
            g,
            "--dynamics",
            "forward",
            "--output",
            o,
        ],
        &["good.csv", "missing columns", "tau1", "tau2"],
    );
    assert!(!out.exists());
    fails(
        &[
            "derivatives",
            "two-link",
            "--states",
            g,
            "--dynamics",
            "inverse",
            "--qdd",
            "1,2",
        ],
        &["--states cannot be combined with --qdd"],
    );
    let mut long = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n");
    for _ in 0..20_000 {
        long += "0.1,0.2,0.3,0.4,0.5,0.6\n";
    }
    long += "0.1,0.2,NaN,0.4,0.5,0.6\n";
    let bad = write("bad.csv", &long);
    let b = bad.to_str().unwrap();
    fails(
        &[
            "derivatives",
            "two-link",
            "--states",
            b,
            "--dynamics",
            "inverse",
            "--output",
            o,
        ],
        &["bad.csv", "line 20002", "qd1", "not finite"],
    );
    assert!(!out.exists(), "a failed batch left its output");
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "temporary files left: {left:?}");
}

#[test]
fn closed_stdout_ends_with_141() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args([
            "derivatives",
            "panda",
            "--q",
            "0,0,0,-1,0,1,0,0.01,0.01",
            "--qd",
            "0,0,0,0,0,0,0,0,0",
        ])
        .args(["--tau", "0,0,0,0,0,0,0,0,0"])
        .stdout(writer)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(141), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
}
