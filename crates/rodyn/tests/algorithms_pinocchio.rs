//! The Featherstone algorithms against Pinocchio 4.1's golden fixtures
//! (`tests/fixtures/pinocchio/<robot>/`): τ, M, q̈, g, C and C·q̇, energies, to 1e-9 relative
//! (max |a − b| / (1 + |b|)).

mod common;

use common::{all_robots, columns, fixture_dir, load_robot, matrix_columns, read_csv_matrix, rel_err};
use rodyn::algorithms::{
    aba, coriolis_matrix, crba, forward_dynamics_cholesky, gravity, kinetic_energy, nonlinear_effects,
    potential_energy, rnea,
};
use rodyn::Data;

const TOL: f64 = 1e-9;

struct Fixture {
    n: usize,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn states(robot: &str, n: usize) -> Fixture {
    let (h, rows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
    Fixture {
        n,
        q: columns(&h, &rows, "q", n),
        qd: columns(&h, &rows, "qd", n),
        qdd: columns(&h, &rows, "qdd", n),
        tau: columns(&h, &rows, "tau", n),
    }
}

fn vectors(robot: &str, file: &str, prefix: &str, n: usize) -> Vec<Vec<f64>> {
    let (h, rows) = read_csv_matrix(fixture_dir(robot).join(file));
    columns(&h, &rows, prefix, n)
}

fn matrices(robot: &str, file: &str, prefix: &str, n: usize) -> Vec<Vec<f64>> {
    let (h, rows) = read_csv_matrix(fixture_dir(robot).join(file));
    matrix_columns(&h, &rows, prefix, n)
}

/// Row-major entries of a matrix.
fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

fn check(robot: &str, what: &str, k: usize, got: &[f64], want: &[f64]) {
    let e = rel_err(got, want);
    assert!(
        e <= TOL,
        "{robot}: {what}, state {k}: error {e:.3e}\n got  {got:?}\n want {want:?}"
    );
}

fn for_each_robot(f: impl Fn(&str, &rodyn::Model, &Fixture)) {
    for robot in all_robots() {
        let model = load_robot(robot);
        let fx = states(robot, model.nv());
        assert!(!fx.q.is_empty(), "{robot}: no states");
        assert_eq!(fx.q.len(), fx.tau.len());
        f(robot, &model, &fx);
    }
}

#[test]
fn rnea_matches_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let want = vectors(robot, "rnea.csv", "tau", fx.n);
        let mut data = Data::new(model);
        for (k, want) in want.iter().enumerate() {
            let tau = rnea(model, &mut data, &fx.q[k], &fx.qd[k], &fx.qdd[k]);
            check(robot, "rnea", k, tau.as_slice(), want);
        }
    });
}

#[test]
fn gravity_matches_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let want = vectors(robot, "gravity.csv", "tau", fx.n);
        let mut data = Data::new(model);
        for (k, want) in want.iter().enumerate() {
            let g = gravity(model, &mut data, &fx.q[k]);
            check(robot, "gravity", k, g.as_slice(), want);
        }
    });
}

#[test]
fn crba_matches_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let want = matrices(robot, "crba.csv", "m", fx.n);
        let mut data = Data::new(model);
        for (k, want) in want.iter().enumerate() {
            let m = crba(model, &mut data, &fx.q[k]);
            check(robot, "crba", k, &row_major(m), want);
        }
    });
}

#[test]
fn aba_and_cholesky_match_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let want = vectors(robot, "aba.csv", "qdd", fx.n);
        let mut data = Data::new(model);
        for (k, want) in want.iter().enumerate() {
            let qdd = aba(model, &mut data, &fx.q[k], &fx.qd[k], &fx.tau[k]);
            check(robot, "aba", k, qdd.as_slice(), want);
            let qdd = forward_dynamics_cholesky(model, &mut data, &fx.q[k], &fx.qd[k], &fx.tau[k]);
            check(robot, "forward_dynamics_cholesky", k, qdd.as_slice(), want);
        }
    });
}

#[test]
fn coriolis_matches_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let want = matrices(robot, "coriolis.csv", "c", fx.n);
        let g_want = vectors(robot, "gravity.csv", "tau", fx.n);
        let mut data = Data::new(model);
        for k in 0..fx.q.len() {
            let c = coriolis_matrix(model, &mut data, &fx.q[k], &fx.qd[k]).clone();
            check(robot, "coriolis matrix", k, &row_major(&c), &want[k]);
            // C·q̇ (the unique part) against Pinocchio's C·q̇, and nle − g.
            let cw = nalgebra::DMatrix::from_row_slice(fx.n, fx.n, &want[k]);
            let qd = nalgebra::DVector::from_column_slice(&fx.qd[k]);
            check(robot, "C qd", k, (&c * &qd).as_slice(), (&cw * &qd).as_slice());
            let nle = nonlinear_effects(model, &mut data, &fx.q[k], &fx.qd[k]).clone();
            let g = nalgebra::DVector::from_column_slice(&g_want[k]);
            check(robot, "nle - g", k, (&nle - &g).as_slice(), (&cw * &qd).as_slice());
        }
    });
}

#[test]
fn energies_match_pinocchio() {
    for_each_robot(|robot, model, fx| {
        let (h, rows) = read_csv_matrix(fixture_dir(robot).join("energy.csv"));
        let kin = common::column(&h, &rows, "kinetic");
        let pot = common::column(&h, &rows, "potential");
        let mut data = Data::new(model);
        for k in 0..fx.q.len() {
            let t = kinetic_energy(model, &mut data, &fx.q[k], &fx.qd[k]);
            check(robot, "kinetic energy", k, &[t], &[kin[k]]);
            let p = potential_energy(model, &mut data, &fx.q[k]);
            check(robot, "potential energy", k, &[p], &[pot[k]]);
        }
    });
}
