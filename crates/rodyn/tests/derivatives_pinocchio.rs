//! The analytical derivatives against Pinocchio 4.1's golden fixtures
//! (`tests/fixtures/pinocchio/<robot>/rnea_derivatives.csv`, `aba_derivatives.csv`, from
//! `computeRNEADerivatives` and `computeABADerivatives`): ∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹
//! on every fixture robot (the bundled ones, dual_panda and tree_mix) on the first 50 of their
//! states, to 1e-9 relative (max |a − b| / (1 + |b|)).

mod common;

use common::{all_robots, columns, fixture_dir, load_robot, matrix_columns, read_csv_matrix, rel_err};
use rodyn::algorithms::{aba_derivatives, mass_matrix_inverse, rnea_derivatives};
use rodyn::Data;

const TOL: f64 = 1e-9;

/// Row-major entries of a matrix.
fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

fn check(robot: &str, what: &str, k: usize, got: &nalgebra::DMatrix<f64>, want: &[f64]) {
    let got = row_major(got);
    let e = rel_err(&got, want);
    assert!(
        e <= TOL,
        "{robot}: {what}, state {k}: error {e:.3e}\n got  {got:?}\n want {want:?}"
    );
}

#[test]
fn rnea_derivatives_match_pinocchio() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (h, rows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
        let (q, qd, qdd) = (
            columns(&h, &rows, "q", n),
            columns(&h, &rows, "qd", n),
            columns(&h, &rows, "qdd", n),
        );
        let (hd, drows) = read_csv_matrix(fixture_dir(robot).join("rnea_derivatives.csv"));
        let want_q = matrix_columns(&hd, &drows, "dtau_dq", n);
        let want_v = matrix_columns(&hd, &drows, "dtau_dv", n);
        assert!(
            want_q.len() >= 20 && want_q.len() <= q.len(),
            "{robot}: rows {}",
            want_q.len()
        );
        let mut data = Data::new(&model);
        for k in 0..want_q.len() {
            let (dq, dqd) = rnea_derivatives(&model, &mut data, &q[k], &qd[k], &qdd[k]);
            check(robot, "dtau/dq", k, dq, &want_q[k]);
            check(robot, "dtau/dqd", k, dqd, &want_v[k]);
        }
    }
}

#[test]
fn aba_derivatives_match_pinocchio() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (h, rows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
        let (q, qd, tau) = (
            columns(&h, &rows, "q", n),
            columns(&h, &rows, "qd", n),
            columns(&h, &rows, "tau", n),
        );
        let (hd, drows) = read_csv_matrix(fixture_dir(robot).join("aba_derivatives.csv"));
        let want_q = matrix_columns(&hd, &drows, "dqdd_dq", n);
        let want_v = matrix_columns(&hd, &drows, "dqdd_dv", n);
        let want_minv = matrix_columns(&hd, &drows, "minv", n);
        assert!(
            want_q.len() >= 20 && want_q.len() <= q.len(),
            "{robot}: rows {}",
            want_q.len()
        );
        let mut data = Data::new(&model);
        for k in 0..want_q.len() {
            let (aq, aqd, minv) = aba_derivatives(&model, &mut data, &q[k], &qd[k], &tau[k]);
            check(robot, "dqdd/dq", k, aq, &want_q[k]);
            check(robot, "dqdd/dqd", k, aqd, &want_v[k]);
            check(robot, "minv (aba_derivatives)", k, minv, &want_minv[k]);
            check(
                robot,
                "minv (mass_matrix_inverse)",
                k,
                mass_matrix_inverse(&model, &mut data, &q[k]),
                &want_minv[k],
            );
        }
    }
}

/// The sparsity `aba_derivatives` relies on (its products −M⁻¹ ∂τ/∂x skip them): Pinocchio's
/// ∂τ/∂q and ∂τ/∂q̇ vanish for every pair of joints on different branches (neither an ancestor of
/// the other), on every fixture state; the branched robots have such pairs.
#[test]
fn derivatives_vanish_between_branches_in_pinocchio() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (hd, drows) = read_csv_matrix(fixture_dir(robot).join("rnea_derivatives.csv"));
        let mut pairs = 0;
        for want in [
            matrix_columns(&hd, &drows, "dtau_dq", n),
            matrix_columns(&hd, &drows, "dtau_dv", n),
        ] {
            for (k, m) in want.iter().enumerate() {
                let scale = 1.0 + m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for r in 0..n {
                    for c in 0..n {
                        if model.is_ancestor(r, c) || model.is_ancestor(c, r) {
                            continue;
                        }
                        pairs += 1;
                        let x = m[r * n + c];
                        assert!(
                            x.abs() <= 1e-12 * scale,
                            "{robot}: state {k}: entry ({r}, {c}) = {x:e} of joints on different branches"
                        );
                    }
                }
            }
        }
        if ["panda", "dual_panda", "tree_mix"].contains(&robot) {
            assert!(pairs > 0, "{robot}: no joints on different branches");
        }
    }
}
