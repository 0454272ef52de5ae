//! `rodyn simulate` and `rodyn trajectory` end to end: the CSV layout, agreement with the
//! library, `inverse --states` on a trajectory, computed-torque tracking through files, and
//! bad input (clear message, non-zero exit, no output file).

use std::path::Path;
use std::process::{Command, Output};

fn rodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(args)
        .output()
        .expect("run rodyn")
}

fn ok(args: &[&str]) -> String {
    let o = rodyn(args);
    assert!(
        o.status.success(),
        "rodyn {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn fails(args: &[&str], needles: &[&str]) {
    let o = rodyn(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(1) | Some(2)), "rodyn {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(
            err.contains(n),
            "rodyn {args:?}: error should mention `{n}`, got: {err}"
        );
    }
}

/// (header, rows) of a CSV file.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter().position(|h| h == name).unwrap()
}

#[test]
fn simulate_writes_the_documented_csv_and_conserves_energy() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = out.to_str().unwrap();
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "1",
        "--dt",
        "0.001",
        "--q0",
        "0.3,-0.5",
        "--output",
        o,
    ]);
    let (head, rows) = read_csv(&out);
    let expect = "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2,kinetic,potential";
    assert_eq!(head.join(","), expect);
    assert_eq!(rows.len(), 1001);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(&rows[0][1..5], &[0.3, -0.5, 0.0, 0.0]);
    assert!((rows[1000][0] - 1.0).abs() < 1e-12);
    let e0 = rows[0][9] + rows[0][10];
    let kmax = rows.iter().map(|r| r[9]).fold(0.0, f64::max);
    let drift = rows.iter().map(|r| (r[9] + r[10] - e0).abs()).fold(0.0, f64::max) / kmax.max(e0.abs());
    assert!(kmax > 1.0 && drift < 1e-6, "{kmax} {drift}");
    // q̈ of the first row = `rodyn forward` at the initial state.
    let f = ok(&[
        "forward", "two-link", "--q", "0.3,-0.5", "--qd", "0,0", "--tau", "0,0", "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&f).unwrap();
    let qdd: Vec<f64> = v["qdd"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (rows[0][5] - qdd[0]).abs() < 1e-12 && (rows[0][6] - qdd[1]).abs() < 1e-12,
        "{qdd:?}"
    );
    // --every, rk45, stdout.
    let text = ok(&[
        "simulate",
        "two-link",
        "--duration",
        "0.1",
        "--dt",
        "0.001",
        "--q0",
        "0.3,-0.5",
        "--integrator",
        "rk45",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-10",
        "--every",
        "10",
    ]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 12);
    let r10: Vec<f64> = lines[11].split(',').map(|x| x.parse().unwrap()).collect();
    assert!((r10[0] - 0.1).abs() < 1e-12);
    assert!((r10[1] - rows[100][1]).abs() < 1e-9, "{} {}", r10[1], rows[100][1]);
}

#[test]
fn damping_saturation_and_pd_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = out.to_str().unwrap();
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "2",
        "--dt",
        "0.001",
        "--q0",
        "0.3,-0.5",
        "--damping",
        "0.5,0.5",
        "--integrator",
        "semi-implicit-euler",
        "--output",
        o,
    ]);
    let (head, rows) = read_csv(&out);
    let (k, p) = (col(&head, "kinetic"), col(&head, "potential"));
    let e: Vec<f64> = rows.iter().map(|r| r[k] + r[p]).collect();
    assert!(e.last().unwrap() < &(e[0] - 1.0), "{} {}", e[0], e.last().unwrap());
    // Saturation: the torque column is clamped.
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "0.01",
        "--dt",
        "0.001",
        "--control",
        "constant:100,-100",
        "--saturate",
        "5,7",
        "--output",
        o,
    ]);
    let (head, rows) = read_csv(&out);
    assert!(rows
        .iter()
        .all(|r| r[col(&head, "tau1")] == 5.0 && r[col(&head, "tau2")] == -7.0));
    // PD with gravity compensation settles at the set point.
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "5",
        "--dt",
        "0.001",
        "--control",
        "pd:100,20,0.4,-0.2",
        "--every",
        "100",
        "--output",
        o,
    ]);
    let (_, rows) = read_csv(&out);
    let last = rows.last().unwrap();
    assert!((last[1] - 0.4).abs() < 1e-3 && (last[2] + 0.2).abs() < 1e-3, "{last:?}");
}

#[test]
fn trajectory_feeds_inverse_and_computed_torque() {
    let dir = tempfile::tempdir().unwrap();
    let traj = dir.path().join("traj.csv");
    let t = traj.to_str().unwrap();
    ok(&[
        "trajectory",
        "two-link",
        "--via",
        "0,0;1,-0.5;0.2,0.3",
        "--times",
        "0,1,2.5",
        "--profile",
        "quintic",
        "--rate",
        "100",
        "--output",
        t,
    ]);
    let (head, rows) = read_csv(&traj);
    assert_eq!(head.join(","), "t,q1,q2,qd1,qd2,qdd1,qdd2");
    assert_eq!(rows.len(), 251);
    assert_eq!(rows[100][0..3], [1.0, 1.0, -0.5]);
    assert_eq!(rows[250][0..3], [2.5, 0.2, 0.3]);
    // inverse --states reads it directly: one τ row per sample, equal to the single-state call.
    let taus = ok(&["inverse", "two-link", "--states", t]);
    let lines: Vec<&str> = taus.lines().collect();
    assert_eq!(lines.len(), 252);
    assert_eq!(lines[0], "tau1,tau2");
    let r = &rows[37];
    let single = ok(&[
        "inverse",
        "two-link",
        "--q",
        &format!("{},{}", r[1], r[2]),
        "--qd",
        &format!("{},{}", r[3], r[4]),
        "--qdd",
        &format!("{},{}", r[5], r[6]),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&single).unwrap();
    let tau0: f64 = lines[38].split(',').next().unwrap().parse().unwrap();
    assert!((tau0 - v["tau"][0].as_f64().unwrap()).abs() < 1e-12);
    // Computed torque on the file: the simulated motion is the trajectory.
    let run = dir.path().join("run.csv");
    let o = run.to_str().unwrap();
    let control = format!("computed-torque:{t}");
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "2.5",
        "--dt",
        "0.001",
        "--control",
        &control,
        "--output",
        o,
    ]);
    let (_, sim) = read_csv(&run);
    let mut worst = 0.0f64;
    for r in &rows {
        let k = (r[0] * 1000.0).round() as usize;
        assert!((sim[k][0] - r[0]).abs() < 1e-12);
        worst = worst.max((sim[k][1] - r[1]).abs()).max((sim[k][2] - r[2]).abs());
    }
    assert!(worst < 1e-6, "tracking error {worst}");
    // Other profiles end at the last way point too.
    for p in ["cubic", "trapezoidal"] {
        let text = ok(&[
            "trajectory",
            "two-link",
            "--via",
            "0,0;1,-0.5",
            "--times",
            "0,2",
            "--profile",
            p,
            "--rate",
            "10",
        ]);
        assert_eq!(text.lines().count(), 22);
        let last: Vec<f64> = text
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(last[..5], [2.0, 1.0, -0.5, 0.0, 0.0], "{p}");
    }
}

#[test]
fn bad_input_is_refused_without_an_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = out.to_str().unwrap();
    let sim = |extra: &[&str], needles: &[&str]| {
        let mut args = vec![
            "simulate",
            "two-link",
            "--duration",
            "1",
            "--dt",
            "0.001",
            "--output",
            o,
        ];
        args.extend(extra);
        fails(&args, needles);
        assert!(!out.exists(), "{extra:?} left an output file");
    };
    fails(
        &["simulate", "two-link", "--duration", "1", "--dt", "0", "--output", o],
        &["--dt", "> 0"],
    );
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "1",
            "--dt",
            "-1e-3",
            "--output",
            o,
        ],
        &["--dt"],
    );
    fails(
        &["simulate", "two-link", "--duration", "1", "--dt", "NaN", "--output", o],
        &["--dt"],
    );
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "NaN",
            "--dt",
            "0.001",
            "--output",
            o,
        ],
        &["--duration"],
    );
    assert!(!out.exists());
    sim(&["--q0", "0.1"], &["--q0", "expected 2 values"]);
    sim(&["--qd0", "1,2,3"], &["--qd0", "expected 2 values"]);
    sim(&["--q0", "nan,0"], &["--q0", "not a finite number"]);
    sim(&["--damping", "0.1"], &["--damping", "expected 2 values"]);
    sim(&["--damping", "0.1,-1"], &["damping", "≥ 0"]);
    sim(&["--coulomb", "1,2,3"], &["--coulomb", "expected 2"]);
    sim(&["--saturate", "1"], &["--saturate", "expected 2"]);
    sim(&["--every", "0"], &["--every"]);
    sim(&["--integrator", "rk45", "--rtol", "0"], &["--rtol"]);
    sim(&["--control", "constant:1"], &["constant torque", "expected 2 values"]);
    sim(&["--control", "pd:1,2,3"], &["--control pd", "expected 4 values"]);
    sim(&["--control", "pd:-1,2,0,0"], &["kp", "≥ 0"]);
    sim(&["--control", "magic"], &["--control `magic`"]);
    sim(
        &["--control", "computed-torque:/nonexistent/traj.csv"],
        &["/nonexistent/traj.csv"],
    );
    let bad = |name: &str, text: &str, needles: &[&str]| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let control = format!("computed-torque:{}", p.display());
        sim(&["--control", &control], needles);
    };
    bad(
        "nocol.csv",
        "t,q1,q2,qd1,qd2\n0,0,0,0,0\n1,0,0,0,0\n",
        &["missing column(s) qdd1, qdd2"],
    );
    bad("not.csv", "q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0\n", &["no `t` column"]);
    bad(
        "extra.csv",
        "t,q1,q2,q3,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0,0\n",
        &["`q3`", "2 joints"],
    );
    bad("dup.csv", "t,q1,q1,q2,qd1,qd2,qdd1,qdd2\n", &["`q1` appears twice"]);
    bad(
        "time.csv",
        "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n",
        &["line 4", "t = 0.5", "times must increase"],
    );
    bad(
        "nan.csv",
        "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n1,NaN,0,0,0,0,0\n",
        &["line 3", "`q1`", "not finite"],
    );
    bad(
        "text.csv",
        "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,x,0,0\n",
        &["line 2", "`qd2`", "`x` is not a number"],
    );
    bad(
        "one.csv",
        "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n",
        &["at least two samples"],
    );
    // A run that blows up: error naming time and joint, no file.
    sim(
        &["--control", "constant:1e308,1e308"],
        &["diverged at t = 0 s", "joint"],
    );
    // Trajectory input.
    let traj = |extra: &[&str], needles: &[&str]| {
        let mut args = vec!["trajectory", "two-link", "--output", o];
        args.extend(extra);
        fails(&args, needles);
        assert!(!out.exists(), "{extra:?} left an output file");
    };
    traj(&["--via", "0,0;1,1", "--times", "0,1", "--rate", "0"], &["--rate"]);
    traj(&["--via", "0,0;1,1", "--times", "0,1", "--rate", "NaN"], &["--rate"]);
    traj(
        &["--via", "0,0;1,1", "--times", "1,1", "--rate", "10"],
        &["--times", "strictly increasing"],
    );
    traj(
        &["--via", "0,0;1,1", "--times", "1,0.5", "--rate", "10"],
        &["strictly increasing"],
    );
    traj(
        &["--via", "0,0;1,1;2,2", "--times", "0,1", "--rate", "10"],
        &["expected 3 times"],
    );
    traj(
        &["--via", "0,0;1", "--times", "0,1", "--rate", "10"],
        &["via point 2", "expected 2 values"],
    );
    traj(&["--via", "0,0", "--rate", "10"], &["at least two way points"]);
    traj(
        &["--via", "0,0;a,1", "--rate", "10"],
        &["way point 2", "`a` is not a number"],
    );
}

/// A URDF pendulum whose joint carries `<dynamics>` and `<limit effort velocity>`.
const DAMPED_URDF: &str = r#"<?xml version="1.0"?>
<robot name="damped">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="1 0 0"/><mass value="1"/>
    <inertia ixx="0" iyy="0" izz="0" ixy="0" iyz="0" ixz="0"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1.2" effort="2.5" velocity="4"/><dynamics damping="0.8" friction="0.3"/></joint>
</robot>"#;

#[test]
fn the_models_friction_effort_and_limits_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("damped.urdf");
    std::fs::write(&urdf, DAMPED_URDF).unwrap();
    let u = urdf.to_str().unwrap();
    let out = dir.path().join("run.csv");
    let o = out.to_str().unwrap();
    let info = ok(&["info", u]);
    assert!(
        info.contains("0.8 N·m·s/rad") && info.contains("0.3 N·m") && info.contains("2.5 N·m"),
        "{info}"
    );
    // The first row's q̈ is `forward` with τ − b q̇ − c sign(q̇) (model friction by default),
    // with τ = 0 − 0.8·2 − 0.3 = −1.9; `--friction none` ignores it; `--damping` replaces it.
    let first_qdd = |extra: &[&str]| -> f64 {
        let mut args = vec![
            "simulate",
            u,
            "--duration",
            "0",
            "--dt",
            "0.001",
            "--q0",
            "0.2",
            "--qd0",
            "2",
            "-o",
            o,
        ];
        args.extend(extra);
        ok(&args);
        read_csv(&out).1[0][3]
    };
    let forward = |tau: &str| -> f64 {
        let f = ok(&["forward", u, "--q", "0.2", "--qd", "2", "--tau", tau, "--json"]);
        let v: serde_json::Value = serde_json::from_str(&f).unwrap();
        v["qdd"][0].as_f64().unwrap()
    };
    assert!((first_qdd(&[]) - forward("-1.9")).abs() < 1e-12);
    assert!((first_qdd(&["--friction", "none"]) - forward("0")).abs() < 1e-12);
    assert!((first_qdd(&["--damping", "0.1"]) - forward("-0.5")).abs() < 1e-12);
    assert!((first_qdd(&["--friction", "none", "--coulomb", "1"]) - forward("-1")).abs() < 1e-12);
    // --saturate alone: the model's effort limit 2.5 N·m.
    ok(&[
        "simulate",
        u,
        "--duration",
        "0.01",
        "--dt",
        "0.001",
        "--control",
        "constant:10",
        "--saturate",
        "-o",
        o,
    ]);
    let (head, rows) = read_csv(&out);
    assert!(rows.iter().all(|r| r[col(&head, "tau1")] == 2.5));
    // --limits stop: the pendulum falls (gravity −z, the arm along x about y) towards +1.2 rad.
    let o2 = dir.path().join("stopped.csv");
    let args = [
        "simulate",
        u,
        "--duration",
        "3",
        "--dt",
        "0.001",
        "--limits",
        "stop",
        "--friction",
        "none",
        "-o",
    ];
    let mut with_out = args.to_vec();
    with_out.push(o2.to_str().unwrap());
    fails(
        &with_out,
        &["stopped at t = 0.", "joint 1 (`swing`) reached its upper limit 1.2 rad"],
    );
    assert!(!o2.exists());
    // --limits clamp: it comes to rest just beyond the limit.
    ok(&[
        "simulate",
        u,
        "--duration",
        "5",
        "--dt",
        "0.001",
        "--limits",
        "clamp",
        "-o",
        o,
    ]);
    let (_, rows) = read_csv(&out);
    let last = rows.last().unwrap();
    assert!(last[1] > 1.2 && last[1] < 1.21 && last[2].abs() < 1e-6, "{last:?}");
    // Ignored limits: it swings through.
    ok(&[
        "simulate",
        u,
        "--duration",
        "3",
        "--dt",
        "0.001",
        "--friction",
        "none",
        "-o",
        o,
    ]);
    assert!(read_csv(&out).1.iter().any(|r| r[1] > 1.3));
    fails(
        &["simulate", "two-link", "--duration", "1", "--dt", "0.001", "--saturate"],
        &["--saturate", "gives no effort limits", "E1,..,E2"],
    );
    fails(
        &["simulate", u, "--duration", "1", "--dt", "0.001", "--limits", "bounce"],
        &["bounce"],
    );
    fails(
        &["simulate", u, "--duration", "1", "--dt", "0.001", "--damping", "-1"],
        &["--damping", "≥ 0", "-1"],
    );
    fails(
        &["simulate", u, "--duration", "1", "--dt", "0.001", "--saturate", "1,2"],
        &["--saturate", "expected 1"],
    );
    fails(
        &[
            "simulate",
            u,
            "--duration",
            "1",
            "--dt",
            "0.001",
            "--q0",
            "1.5",
            "--limits",
            "stop",
        ],
        &["q0", "outside", "swing"],
    );
}

#[test]
fn torque_profile_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("profile.csv");
    let p = profile.to_str().unwrap();
    let out = dir.path().join("run.csv");
    let o = out.to_str().unwrap();
    std::fs::write(&profile, "t,tau1,tau2\n0.1,0,1\n0.3,2,-1\n").unwrap();
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "0.5",
        "--dt",
        "0.01",
        "--control",
        &format!("torque:{p}"),
        "-o",
        o,
    ]);
    let (head, rows) = read_csv(&out);
    let (t1, t2) = (col(&head, "tau1"), col(&head, "tau2"));
    for r in &rows {
        let t = r[0];
        let u = ((t - 0.1) / 0.2).clamp(0.0, 1.0);
        assert!(
            (r[t1] - 2.0 * u).abs() < 1e-12 && (r[t2] - (1.0 - 2.0 * u)).abs() < 1e-12,
            "{r:?}"
        );
    }
    // The profile file is not an output.
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "0.5",
            "--dt",
            "0.01",
            "--control",
            &format!("torque:{p}"),
            "-o",
            p,
        ],
        &[],
    );
    assert_eq!(
        std::fs::read_to_string(&profile).unwrap(),
        "t,tau1,tau2\n0.1,0,1\n0.3,2,-1\n"
    );
    for (text, needles) in [
        ("t,tau1\n0,1\n", &["header must be `t,tau1,tau2`", "got `t,tau1`"][..]),
        ("t,tau2,tau1\n0,1,2\n", &["header must be", "got `t,tau2,tau1`"]),
        ("t,tau1,tau2,tau3\n0,1,2,3\n", &["header must be"]),
        (
            "t,tau1,tau2\n0,1,2\n0,3,4\n",
            &["line 3", "not after", "times must increase"],
        ),
        (
            "t,tau1,tau2\n0,1,2\n0.5,nan,4\n",
            &["line 3", "`tau1`", "NaN is not finite"],
        ),
        ("t,tau1,tau2\n0,1,x\n", &["line 2", "`tau2`", "`x` is not a number"]),
        ("t,tau1,tau2\n0,1\n", &["line 2"]),
        ("t,tau1,tau2\n", &["no samples"]),
    ] {
        std::fs::write(&profile, text).unwrap();
        fails(
            &[
                "simulate",
                "two-link",
                "--duration",
                "0.5",
                "--dt",
                "0.01",
                "--control",
                &format!("torque:{p}"),
                "-o",
                o,
            ],
            needles,
        );
    }
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "0.5",
            "--dt",
            "0.01",
            "--control",
            "torque:",
        ],
        &["torque:PROFILE.csv"],
    );
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "0.5",
            "--dt",
            "0.01",
            "--control",
            "torque:/nonexistent/p.csv",
        ],
        &["/nonexistent/p.csv"],
    );
}

#[test]
fn a_blow_up_stops_with_the_time_and_joint_and_no_nan_row() {
    // Semi-implicit Euler at 20 ms is unstable on the two-link arm: its energy grows tenfold
    // before anything overflows. To stdout: the rows written before the error are all finite.
    let o = rodyn(&[
        "simulate",
        "two-link",
        "--duration",
        "100",
        "--dt",
        "0.02",
        "--q0",
        "0.3,-0.5",
        "--integrator",
        "semi-implicit-euler",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("blew up at t = ") && err.contains("fastest joint is"),
        "{err}"
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.lines().count() > 100);
    assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"));
    // RK4 at the same step is fine.
    let o = rodyn(&[
        "simulate",
        "two-link",
        "--duration",
        "100",
        "--dt",
        "0.02",
        "--q0",
        "0.3,-0.5",
    ]);
    assert!(o.status.success());
}
