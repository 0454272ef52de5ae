//! `--wrench FRAME:fx,fy,fz,mx,my,mz` on `inverse`, `forward` and `derivatives`: against the frame
//! Jacobian of `rodyn jacobian` (τ = rnea − Jᵀ w, in each convention), forward dynamics inverting
//! inverse dynamics under the same wrench (single state and batch), central differences of τ for
//! the derivatives, and the errors.

#[path = "support/run.rs"]
mod run;

use run::{floats, json, ok, rodyn, stderr};
use std::fs;

const Q: &str = "0.1,-0.5,0.7,0.2,0.3,-0.4";
const QD: &str = "0.3,0.2,-0.1,0.4,-0.5,0.6";
const QDD: &str = "1,-0.5,0.25,0.3,-0.2,0.1";

fn tau(args: &[&str]) -> Vec<f64> {
    floats(&json(&[&["inverse", "ur5", "--json"], args].concat())["tau"])
}

fn jacobian(q: &str, frame: &str, convention: &str) -> Vec<Vec<f64>> {
    let v = json(&[
        "jacobian",
        "ur5",
        "--q",
        q,
        "--frame",
        frame,
        "--frame-convention",
        convention,
        "--json",
    ]);
    v["jacobian"].as_array().unwrap().iter().map(floats).collect()
}

fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= tol * (1.0 + w.abs()), "{what}[{k}]: {g} vs {w}");
    }
}

#[test]
fn inverse_dynamics_with_a_wrench_is_rnea_minus_j_transpose_w_in_each_convention() {
    let state = ["--q", Q, "--qd", QD, "--qdd", QDD];
    let free = tau(&state);
    // (fx, fy, fz, mx, my, mz): force first, like the Jacobian's rows (v first).
    let w = [3.0, -20.0, 7.5, 0.4, -1.2, 2.0];
    let wtext = w.map(|x| x.to_string()).join(",");
    for convention in ["world-aligned", "local", "world"] {
        let arg = format!("tool0:{wtext}");
        let loaded = tau(&[&state[..], &["--wrench", &arg, "--wrench-convention", convention]].concat());
        let j = jacobian(Q, "tool0", convention);
        let jt_w: Vec<f64> = (0..6).map(|c| (0..6).map(|r| j[r][c] * w[r]).sum()).collect();
        let want: Vec<f64> = free.iter().zip(&jt_w).map(|(t, x)| t - x).collect();
        assert_close(&format!("tau with a {convention} wrench"), &loaded, &want, 1e-12);
        // It changes τ at all (a check that the wrench is applied).
        assert!(
            loaded.iter().zip(&free).any(|(a, b)| (a - b).abs() > 0.1),
            "{convention}"
        );
    }
}

#[test]
fn wrenches_add_up_and_a_wrench_on_the_base_moves_nothing() {
    let state = ["--q", Q, "--qd", QD, "--qdd", QDD];
    let free = tau(&state);
    let a = tau(&[&state[..], &["--wrench", "tool0:1,2,3,0,0,0"]].concat());
    let b = tau(&[&state[..], &["--wrench", "wrist_1_link:0,0,0,4,-5,6"]].concat());
    let both = tau(&[
        &state[..],
        &["--wrench", "tool0:1,2,3,0,0,0", "--wrench", "wrist_1_link:0,0,0,4,-5,6"],
    ]
    .concat());
    let sum: Vec<f64> = (0..6).map(|k| a[k] + b[k] - free[k]).collect();
    assert_close("two wrenches = the sum of their effects", &both, &sum, 1e-12);
    let base = tau(&[&state[..], &["--wrench", "base_link:10,20,30,1,2,3"]].concat());
    assert_close("a wrench on the fixed base", &base, &free, 0.0);
}

#[test]
fn forward_dynamics_with_a_wrench_inverts_inverse_dynamics_singly_and_in_batch() {
    let wrench = [
        "--wrench",
        "tool0:3,-20,7.5,0.4,-1.2,2",
        "--wrench",
        "forearm_link:0,5,0,0,0,1",
    ];
    let t = tau(&[&["--q", Q, "--qd", QD, "--qdd", QDD][..], &wrench].concat());
    let tau_text = t.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
    let v = json(
        &[
            &["forward", "ur5", "--q", Q, "--qd", QD, "--tau", &tau_text, "--json"][..],
            &wrench,
        ]
        .concat(),
    );
    let qdd: Vec<f64> = QDD.split(',').map(|x| x.parse().unwrap()).collect();
    assert_close("forward(inverse(qdd)) with wrenches", &floats(&v["qdd"]), &qdd, 1e-10);

    // Batch: the same wrenches in every row.
    let dir = tempfile::tempdir().unwrap();
    let states = dir.path().join("states.csv");
    let header: Vec<String> = ["q", "qd", "tau"]
        .iter()
        .flat_map(|p| (1..=6).map(move |i| format!("{p}{i}")))
        .collect();
    let row = format!("{Q},{QD},{tau_text}");
    fs::write(&states, format!("{}\n{row}\n{row}\n", header.join(","))).unwrap();
    let out = ok(&[&["forward", "ur5", "--states", states.to_str().unwrap()][..], &wrench].concat());
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    for r in &rows {
        assert_close("batch forward with wrenches", r, &qdd, 1e-10);
    }
}

#[test]
fn derivatives_with_a_local_wrench_match_central_differences() {
    let wrench = ["--wrench", "tool0:3,-20,7.5,0.4,-1.2,2", "--wrench-convention", "local"];
    let v = json(
        &[
            &["derivatives", "ur5", "--q", Q, "--qd", QD, "--qdd", QDD, "--json"][..],
            &wrench,
        ]
        .concat(),
    );
    let dtau_dq: Vec<Vec<f64>> = v["dtau_dq"].as_array().unwrap().iter().map(floats).collect();
    let q: Vec<f64> = Q.split(',').map(|x| x.parse().unwrap()).collect();
    let h = 1e-6;
    let mut changed = false;
    for j in 0..6 {
        let at = |d: f64| {
            let mut qj = q.clone();
            qj[j] += d;
            let qt = qj.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
            tau(&[&["--q", &qt, "--qd", QD, "--qdd", QDD][..], &wrench].concat())
        };
        let (p, m) = (at(h), at(-h));
        let col: Vec<f64> = (0..6).map(|i| (p[i] - m[i]) / (2.0 * h)).collect();
        let got: Vec<f64> = (0..6).map(|i| dtau_dq[i][j]).collect();
        assert_close(&format!("dtau/dq column {j}"), &got, &col, 1e-6);
        changed |= got.iter().any(|x| x.abs() > 1e-3);
    }
    assert!(changed);
    // Forward dynamics: ∂q̈/∂q against central differences of `forward --wrench`.
    let tau_text = QDD; // any torques
    let v_fd = json(
        &[
            &["derivatives", "ur5", "--q", Q, "--qd", QD, "--tau", tau_text, "--json"][..],
            &wrench,
        ]
        .concat(),
    );
    let dqdd_dq: Vec<Vec<f64>> = v_fd["dqdd_dq"].as_array().unwrap().iter().map(floats).collect();
    for j in 0..6 {
        let at = |d: f64| {
            let mut qj = q.clone();
            qj[j] += d;
            let qt = qj.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
            let args = [
                &["forward", "ur5", "--q", &qt, "--qd", QD, "--tau", tau_text, "--json"][..],
                &wrench,
            ]
            .concat();
            floats(&json(&args)["qdd"])
        };
        let (p, m) = (at(h), at(-h));
        let col: Vec<f64> = (0..6).map(|i| (p[i] - m[i]) / (2.0 * h)).collect();
        let got: Vec<f64> = (0..6).map(|i| dqdd_dq[i][j]).collect();
        assert_close(&format!("dqdd/dq column {j}"), &got, &col, 1e-5);
    }
    // The wrench changes the derivatives (compared with none).
    let free = json(&["derivatives", "ur5", "--q", Q, "--qd", QD, "--qdd", QDD, "--json"]);
    assert_ne!(free["dtau_dq"], v["dtau_dq"]);
}

/// Fails with a non-zero exit, nothing on stdout, and an error containing `needle`.
fn fails(args: &[&str], needle: &str) {
    let o = rodyn(args);
    assert!(!o.status.success(), "rodyn {args:?} should fail");
    assert!(o.stdout.is_empty(), "rodyn {args:?} wrote to stdout");
    let e = stderr(&o);
    assert!(e.contains(needle), "rodyn {args:?}: {e:?} lacks {needle:?}");
}

#[test]
fn bad_wrenches_are_refused_with_the_flag_and_value() {
    let state = ["inverse", "ur5", "--q", Q, "--qd", QD, "--qdd", QDD];
    fn with<'a>(state: &[&'a str], w: &'a str) -> Vec<&'a str> {
        [state, &["--wrench", w]].concat()
    }
    fails(&with(&state, "nope:1,2,3,4,5,6"), "has no frame `nope`");
    fails(&with(&state, "tool0:1,2,3"), "expected six numbers");
    fails(&with(&state, "tool0"), "FRAME:fx,fy,fz,mx,my,mz");
    fails(&with(&state, "tool0:1,2,x,4,5,6"), "fz = `x` is not a number");
    fails(&with(&state, "tool0:1,2,3,NaN,5,6"), "mx = NaN is not finite");
    fails(&with(&state, "tool0:1,2,3,4,5,inf"), "mz = inf is not finite");
    fails(
        &[&with(&state, "tool0:1,2,3,4,5,6")[..], &["--algo", "lagrange-euler"]].concat(),
        "--wrench needs --algo rnea",
    );
    fails(
        &[
            "forward",
            "ur5",
            "--q",
            Q,
            "--qd",
            QD,
            "--tau",
            QDD,
            "--algo",
            "cholesky",
            "--wrench",
            "tool0:1,2,3,4,5,6",
        ],
        "--wrench needs --algo aba",
    );
    fails(
        &[
            "derivatives",
            "ur5",
            "--q",
            Q,
            "--qd",
            QD,
            "--qdd",
            QDD,
            "--wrench",
            "tool0:1,2,3,4,5,6",
        ],
        "needs --wrench-convention local",
    );
    fails(
        &[
            &with(&state, "tool0:1,2,3,4,5,6")[..],
            &["--wrench-convention", "sideways"],
        ]
        .concat(),
        "sideways",
    );
}
