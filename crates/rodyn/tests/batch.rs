//! `rodyn::batch` (feature `parallel`) against the single-state algorithms, state by state and bit
//! for bit, on the Pinocchio fixture robots (and their 200 states each, tiled to more states than
//! one rayon task takes so the batch really splits), plus the Pinocchio values themselves and the
//! length checks.

mod common;

use common::{all_robots, columns, fixture_dir, load_robot, read_csv_matrix, rel_err};
use rodyn::algorithms as alg;
use rodyn::{batch, Data, Model};

/// Row-major (N, n) inputs: the fixture states repeated `tiles` times, each copy perturbed so no
/// two states are equal (a batch that mixed up the order would be caught).
struct States {
    count: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

fn states(robot: &str, n: usize, tiles: usize) -> States {
    let (h, rows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
    let flat = |prefix: &str| -> Vec<f64> {
        let base = columns(&h, &rows, prefix, n);
        (0..tiles)
            .flat_map(|t| base.iter().flatten().map(move |x| x + 1e-3 * t as f64))
            .collect()
    };
    States {
        count: rows.len() * tiles,
        q: flat("q"),
        qd: flat("qd"),
        qdd: flat("qdd"),
        tau: flat("tau"),
    }
}

fn row(v: &[f64], k: usize, w: usize) -> &[f64] {
    &v[k * w..(k + 1) * w]
}

fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// Asserts that the batched output equals `single(k)` exactly, for every state k.
fn assert_same(robot: &str, what: &str, out: &[f64], width: usize, single: impl Fn(usize) -> Vec<f64>) {
    assert_eq!(out.len() % width, 0);
    for k in 0..out.len() / width {
        let want = single(k);
        assert_eq!(row(out, k, width), &want[..], "{robot}: {what}, state {k}");
    }
}

fn each_robot(tiles: usize, f: impl Fn(&str, &Model, &States)) {
    for robot in all_robots() {
        let model = load_robot(robot);
        let s = states(robot, model.nv(), tiles);
        f(robot, &model, &s);
    }
}

#[test]
fn batch_equals_single_state_calls() {
    each_robot(2, |robot, model, s| {
        let n = model.nv();
        let (q, qd, qdd, tau) = (&s.q, &s.qd, &s.qdd, &s.tau);
        let mut out = vec![f64::NAN; s.count * n];

        batch::rnea(model, q, qd, qdd, &mut out).unwrap();
        assert_same(robot, "rnea", &out, n, |k| {
            alg::rnea(
                model,
                &mut Data::new(model),
                row(q, k, n),
                row(qd, k, n),
                row(qdd, k, n),
            )
            .as_slice()
            .to_vec()
        });
        batch::aba(model, q, qd, tau, &mut out).unwrap();
        assert_same(robot, "aba", &out, n, |k| {
            alg::aba(
                model,
                &mut Data::new(model),
                row(q, k, n),
                row(qd, k, n),
                row(tau, k, n),
            )
            .as_slice()
            .to_vec()
        });
        batch::forward_dynamics_cholesky(model, q, qd, tau, &mut out).unwrap();
        assert_same(robot, "forward_dynamics_cholesky", &out, n, |k| {
            let mut d = Data::new(model);
            let r = alg::forward_dynamics_cholesky(model, &mut d, row(q, k, n), row(qd, k, n), row(tau, k, n));
            r.as_slice().to_vec()
        });
        batch::gravity(model, q, &mut out).unwrap();
        assert_same(robot, "gravity", &out, n, |k| {
            alg::gravity(model, &mut Data::new(model), row(q, k, n))
                .as_slice()
                .to_vec()
        });
        batch::nonlinear_effects(model, q, qd, &mut out).unwrap();
        assert_same(robot, "nonlinear_effects", &out, n, |k| {
            alg::nonlinear_effects(model, &mut Data::new(model), row(q, k, n), row(qd, k, n))
                .as_slice()
                .to_vec()
        });

        let mut mat = vec![f64::NAN; s.count * n * n];
        batch::crba(model, q, &mut mat).unwrap();
        assert_same(robot, "crba", &mat, n * n, |k| {
            row_major(alg::crba(model, &mut Data::new(model), row(q, k, n)))
        });
        batch::mass_matrix_inverse(model, q, &mut mat).unwrap();
        assert_same(robot, "mass_matrix_inverse", &mat, n * n, |k| {
            row_major(alg::mass_matrix_inverse(model, &mut Data::new(model), row(q, k, n)))
        });
        batch::coriolis_matrix(model, q, qd, &mut mat).unwrap();
        assert_same(robot, "coriolis_matrix", &mat, n * n, |k| {
            row_major(alg::coriolis_matrix(
                model,
                &mut Data::new(model),
                row(q, k, n),
                row(qd, k, n),
            ))
        });

        let mut e = vec![f64::NAN; s.count];
        batch::kinetic_energy(model, q, qd, &mut e).unwrap();
        assert_same(robot, "kinetic_energy", &e, 1, |k| {
            vec![alg::kinetic_energy(
                model,
                &mut Data::new(model),
                row(q, k, n),
                row(qd, k, n),
            )]
        });
        batch::potential_energy(model, q, &mut e).unwrap();
        assert_same(robot, "potential_energy", &e, 1, |k| {
            vec![alg::potential_energy(model, &mut Data::new(model), row(q, k, n))]
        });
    });
}

#[test]
fn batch_matches_pinocchio() {
    each_robot(1, |robot, model, s| {
        let n = model.nv();
        let want = |file: &str, prefix: &str| -> Vec<f64> {
            let (h, rows) = read_csv_matrix(fixture_dir(robot).join(file));
            columns(&h, &rows, prefix, n).concat()
        };
        let mut out = vec![0.0; s.count * n];
        batch::rnea(model, &s.q, &s.qd, &s.qdd, &mut out).unwrap();
        let e = rel_err(&out, &want("rnea.csv", "tau"));
        assert!(e < 1e-9, "{robot}: batch rnea vs Pinocchio: {e:.3e}");
        batch::aba(model, &s.q, &s.qd, &s.tau, &mut out).unwrap();
        let e = rel_err(&out, &want("aba.csv", "qdd"));
        assert!(e < 1e-9, "{robot}: batch aba vs Pinocchio: {e:.3e}");
        batch::gravity(model, &s.q, &mut out).unwrap();
        let e = rel_err(&out, &want("gravity.csv", "tau"));
        assert!(e < 1e-9, "{robot}: batch gravity vs Pinocchio: {e:.3e}");
    });
}

#[test]
fn batch_checks_lengths() {
    let model = load_robot("ur5_robot");
    let n = model.nv();
    let good = vec![0.0; 4 * n];
    let mut out = vec![0.0; 4 * n];

    let e = batch::rnea(
        &model,
        &good[..4 * n - 1],
        &good[..4 * n - 1],
        &good[..4 * n - 1],
        &mut out,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("q: 23 values is not a whole number of states of 6"),
        "{e}"
    );
    let e = batch::rnea(&model, &good, &good[..3 * n], &good, &mut out).unwrap_err();
    assert!(
        e.to_string().contains("qd: has 18 values, but `q` has 24 (4 states)"),
        "{e}"
    );
    let e = batch::aba(&model, &good, &good, &good[..n], &mut out).unwrap_err();
    assert!(e.to_string().starts_with("tau: "), "{e}");
    let e = batch::rnea(&model, &good, &good, &good, &mut out[..3 * n]).unwrap_err();
    assert!(
        e.to_string().contains("output: expected 4 × 6 = 24 values, got 18"),
        "{e}"
    );
    let e = batch::crba(&model, &good, &mut out).unwrap_err();
    assert!(e.to_string().contains("expected 4 × 36 = 144 values, got 24"), "{e}");
    let e = batch::kinetic_energy(&model, &good, &good, &mut out).unwrap_err();
    assert!(e.to_string().contains("expected 4 × 1 = 4 values, got 24"), "{e}");
    // An empty batch is fine and writes nothing.
    batch::rnea(&model, &[], &[], &[], &mut []).unwrap();
}

#[test]
fn batch_runs_on_a_chosen_thread_pool() {
    let model = load_robot("panda");
    let n = model.nv();
    let s = states("panda", n, 4);
    let mut one = vec![0.0; s.count * n];
    let mut two = vec![0.0; s.count * n];
    let pool = |t| rayon::ThreadPoolBuilder::new().num_threads(t).build().unwrap();
    pool(1)
        .install(|| batch::aba(&model, &s.q, &s.qd, &s.tau, &mut one))
        .unwrap();
    pool(2)
        .install(|| batch::aba(&model, &s.q, &s.qd, &s.tau, &mut two))
        .unwrap();
    assert_eq!(one, two);
    assert!(one.iter().all(|x| x.is_finite()));
}

#[test]
fn batch_of_a_model_without_joints() {
    // A rigid robot (one fixed joint): no joint values, energies of zero, empty results.
    let rigid = rodyn::urdf::load_urdf_str(
        r#"<robot name="rigid"><link name="base"/>
          <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <joint name="weld" type="fixed"><parent link="base"/><child link="b"/></joint></robot>"#,
        "rigid.urdf",
    )
    .unwrap();
    assert_eq!(rigid.nv(), 0);
    let mut e = vec![f64::NAN; 3];
    batch::kinetic_energy(&rigid, &[], &[], &mut e).unwrap();
    assert_eq!(e, [0.0; 3]);
    let mut e = vec![f64::NAN; 3];
    batch::potential_energy(&rigid, &[], &mut e).unwrap();
    assert!(e.iter().all(|p| p.is_finite()), "{e:?}");
    batch::rnea(&rigid, &[], &[], &[], &mut []).unwrap();
    batch::crba(&rigid, &[], &mut []).unwrap();
    let err = batch::gravity(&rigid, &[0.1], &mut []).unwrap_err();
    assert!(
        err.to_string().contains("q: has 1 values, but the model has no joints"),
        "{err}"
    );
}
