//! `rodyn regressor` end to end: Y and π against Pinocchio's fixtures (crates/rodyn/tests/
//! fixtures/pinocchio), Y π and Y_J vec(J) against `rodyn inverse`, batches, and bad input
//! (clear message, non-zero exit, no output file left behind, no panic).

use std::path::{Path, PathBuf};
use std::process::Command;
#[path = "support/run.rs"]
mod run;
use run::{floats, json, ok, rodyn, stderr};

fn fails(args: &[&str], needles: &[&str]) -> String {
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
    err
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn fixture(robot: &str, file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rodyn/tests/fixtures/pinocchio")
        .join(robot)
        .join(file)
}

/// (header, rows) of a CSV of numbers.
fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / (1.0 + scale)
}

fn mat_vec(rows: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    rows.iter().map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum()).collect()
}

const Q: &str = "0.1,-0.4,0.7,-1.2,0.3,0.9";
const QD: &str = "0.5,0.2,-0.3,1.1,-0.8,0.4";
const QDD: &str = "-0.2,0.6,0.9,-0.5,0.3,-1.0";

#[test]
fn json_regressor_times_parameters_is_inverse_dynamics() {
    let tau = floats(&json(&["inverse", "ur5", "--q", Q, "--qd", QD, "--qdd", QDD, "--json"])["tau"]);
    for params in ["pinocchio", "pseudo-inertia"] {
        let v = json(&[
            "regressor",
            "ur5",
            "--q",
            Q,
            "--qd",
            QD,
            "--qdd",
            QDD,
            "--params",
            params,
            "--json",
        ]);
        assert_eq!(v["parametrisation"], params);
        let y: Vec<Vec<f64>> = v["regressor"].as_array().unwrap().iter().map(floats).collect();
        assert_eq!(y.len(), 6);
        assert!(y.iter().all(|r| r.len() == 60));
        let pi = floats(&v["parameters"]);
        assert_eq!(pi.len(), 60);
        let e = rel_err(&mat_vec(&y, &pi), &tau);
        assert!(e < 1e-12, "{params}: Y π vs inverse: {e:e}");
        assert!(rel_err(&floats(&v["tau"]), &tau) < 1e-12);
        assert_eq!(v["parameter_names"].as_array().unwrap().len(), 10);
    }
}

#[test]
fn parameters_and_batch_match_pinocchio() {
    for (robot, name) in [("ur5_robot", "ur5"), ("panda", "panda"), ("kinova", "kinova")] {
        let (_, want_pi) = read_csv(&std::fs::read_to_string(fixture(robot, "parameters.csv")).unwrap());
        let n = want_pi[0].len() / 10;
        let zeros = vec!["0"; n].join(",");
        let v = json(&[
            "regressor",
            name,
            "--q",
            &zeros,
            "--qd",
            &zeros,
            "--qdd",
            &zeros,
            "--json",
        ]);
        let pi = floats(&v["parameters"]);
        assert!(rel_err(&pi, &want_pi[0]) < 1e-9, "{robot}: π");

        let out = ok(&["regressor", name, "--states", s(&fixture(robot, "states.csv"))]);
        let (h, rows) = read_csv(&out);
        let (want_h, want) = read_csv(&std::fs::read_to_string(fixture(robot, "regressor.csv")).unwrap());
        assert_eq!(h, want_h, "{robot}: columns are Pinocchio's oracle's");
        assert_eq!(rows.len(), 200, "{robot}: one row per state");
        for (k, w) in want.iter().enumerate() {
            let e = rel_err(&rows[k], w);
            assert!(e < 1e-9, "{robot}: state {k}: {e:e}");
        }
    }
}

#[test]
fn pseudo_inertia_batch_and_text_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "q1,q2,qd1,qd2,qdd1,qdd2,tau1\n0.1,0.2,0.3,0.4,0.5,0.6,9\n1,2,3,4,5,6,9\n",
    )
    .unwrap();
    let out = dir.path().join("y.csv");
    ok(&[
        "regressor",
        "two-link",
        "--states",
        s(&input),
        "--params",
        "pseudo-inertia",
        "-o",
        s(&out),
    ]);
    let (h, rows) = read_csv(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(h.len(), 40);
    assert_eq!((h[0].as_str(), h[39].as_str()), ("yj1_1", "yj2_20"));
    let single = json(&[
        "regressor",
        "two-link",
        "--q",
        "1,2",
        "--qd",
        "3,4",
        "--qdd",
        "5,6",
        "--params",
        "pseudo-inertia",
        "--json",
    ]);
    let y: Vec<f64> = single["regressor"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    assert!(rel_err(&rows[1], &y) < 1e-15, "batch row = single state");
    let tau = floats(
        &json(&[
            "inverse", "two-link", "--q", "1,2", "--qd", "3,4", "--qdd", "5,6", "--json",
        ])["tau"],
    );
    let yrows: Vec<Vec<f64>> = single["regressor"].as_array().unwrap().iter().map(floats).collect();
    assert!(rel_err(&mat_vec(&yrows, &floats(&single["parameters"])), &tau) < 1e-12);

    let text = ok(&["regressor", "two-link", "--q", "1,2", "--qd", "3,4", "--qdd", "5,6"]);
    assert!(
        text.contains("regressor Y (2 × 20)") && text.contains("body 2") && text.contains("τ = Y π"),
        "{text}"
    );
    let text = ok(&[
        "regressor",
        "two-link",
        "--q",
        "1,2",
        "--qd",
        "3,4",
        "--qdd",
        "5,6",
        "--params",
        "pseudo-inertia",
    ]);
    assert!(text.contains("J44") && text.contains("pseudo-inertia"), "{text}");
}

#[test]
fn bad_input_is_a_clear_error_and_leaves_no_file() {
    fails(
        &["regressor", "ur5", "--q", "0,0", "--qd", QD, "--qdd", QDD],
        &["--q", "expected 6", "got 2"],
    );
    fails(&["regressor", "ur5", "--q", Q, "--qdd", QDD], &["missing --qd"]);
    fails(
        &["regressor", "ur5", "--q", "nan,0,0,0,0,0", "--qd", QD, "--qdd", QDD],
        &["not a finite number"],
    );
    fails(
        &["regressor", "ur5", "--q", "a,0,0,0,0,0", "--qd", QD, "--qdd", QDD],
        &["`a` is not a number"],
    );
    fails(
        &["regressor", "no-such-robot", "--q", Q, "--qd", QD, "--qdd", QDD],
        &["no-such-robot"],
    );
    fails(
        &[
            "regressor",
            "ur5",
            "--q",
            Q,
            "--qd",
            QD,
            "--qdd",
            QDD,
            "--params",
            "lecture",
        ],
        &["--params"],
    );
    // Results too large for f64.
    fails(
        &["regressor", "two-link", "--q", "0,0", "--qd", "1e200,0", "--qdd", "0,0"],
        &["regressor", "not finite", "too large"],
    );

    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let out = dir.path().join("out.csv");
    fails(
        &["regressor", "two-link", "--states", s(&input), "-o", s(&out)],
        &["in.csv", "cannot open"],
    );
    std::fs::write(&input, "q1,q2,qd1,qd2\n0,0,0,0\n").unwrap();
    fails(
        &["regressor", "two-link", "--states", s(&input), "-o", s(&out)],
        &["in.csv", "missing columns qdd1, qdd2"],
    );
    std::fs::write(&input, "q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0\n0,0,1e200,0,0,0\n").unwrap();
    fails(
        &["regressor", "two-link", "--states", s(&input), "-o", s(&out)],
        &["in.csv", "state 2", "not finite"],
    );
    std::fs::write(&input, "q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0\n0,x,0,0,0,0\n").unwrap();
    fails(
        &["regressor", "two-link", "--states", s(&input), "-o", s(&out)],
        &["in.csv", "line 3", "`x` is not a number"],
    );
    assert!(!out.exists(), "no partial output file");
    fails(
        &["regressor", "two-link", "--states", s(&input), "-o", s(&input)],
        &["is the states file"],
    );
    fails(
        &["regressor", "two-link", "--states", s(&input), "--q", "0,0"],
        &["--states cannot be combined with --q"],
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "only in.csv remains");
}

#[test]
fn closed_stdout_ends_quietly_with_141() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("q1,q2,qd1,qd2,qdd1,qdd2\n");
    for _ in 0..5000 {
        csv += "0.1,0.2,0.3,0.4,0.5,0.6\n";
    }
    let input = dir.path().join("in.csv");
    std::fs::write(&input, csv).unwrap();
    for args in [
        vec!["regressor", "two-link", "--q", "1,2", "--qd", "3,4", "--qdd", "5,6"],
        vec!["regressor", "two-link", "--states", s(&input)],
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

#[test]
fn bench_times_the_regressor() {
    let v = json(&[
        "bench",
        "ur5",
        "--reps",
        "1",
        "--min-rep-ms",
        "0",
        "--only",
        "regressor",
        "--json",
    ]);
    assert!(v["regressor"]["median_ns"].as_f64().unwrap() > 0.0, "{v}");
}
