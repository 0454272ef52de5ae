//! The analytical derivatives against Pinocchio 4.1's golden fixtures
//! (`tests/fixtures/pinocchio/<robot>/rnea_derivatives.csv`, `aba_derivatives.csv`, from
//! `computeRNEADerivatives` and `computeABADerivatives`): ∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹
//! on every fixture robot (the bundled ones, dual_panda and tree_mix) on the first 50 of their
//! states, to 1e-9 relative (max |a − b| / (1 + |b|)); and, with random external forces on every
//! body (`fext.csv`), rnea, aba and both derivatives on UR5, Panda and dual_panda.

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

/// The fext.csv robots (Pinocchio's forces need nq = nv: no continuous joints).
const FEXT_ROBOTS: [&str; 3] = ["ur5_robot", "panda", "dual_panda"];

/// RNEA and ABA with external forces and both derivatives with them, against Pinocchio's
/// `rnea`, `aba`, `computeRNEADerivatives` and `computeABADerivatives` with `fext` (random forces
/// on every body in its joint frame, which is rodyn's body frame; `fext.csv`).
#[test]
fn external_forces_match_pinocchio() {
    use rodyn::algorithms::{
        aba_derivatives_with_forces, aba_with_forces, rnea_derivatives_with_forces, rnea_with_forces,
    };
    use rodyn::spatial::Force;
    for robot in FEXT_ROBOTS {
        let model = load_robot(robot);
        let n = model.nv();
        let (h, rows) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
        let (q, qd, qdd, tau) = (
            columns(&h, &rows, "q", n),
            columns(&h, &rows, "qd", n),
            columns(&h, &rows, "qdd", n),
            columns(&h, &rows, "tau", n),
        );
        let (hf, frows) = read_csv_matrix(fixture_dir(robot).join("fext.csv"));
        assert!(frows.len() >= 10, "{robot}: {} rows", frows.len());
        let at = |name: &str| {
            hf.iter()
                .position(|c| c == name)
                .unwrap_or_else(|| panic!("{robot}: no {name}"))
        };
        let want_tau = columns(&hf, &frows, "tau", n);
        let want_qdd = columns(&hf, &frows, "qdd", n);
        let want = ["dtau_dq", "dtau_dv", "dqdd_dq", "dqdd_dv"].map(|p| matrix_columns(&hf, &frows, p, n));
        let mut data = Data::new(&model);
        for (k, row) in frows.iter().enumerate() {
            let fext: Vec<Force> = (1..=n)
                .map(|b| {
                    let c = |x: &str| row[at(&format!("f{b}_{x}"))];
                    Force::from_array([c("mx"), c("my"), c("mz"), c("fx"), c("fy"), c("fz")])
                })
                .collect();
            assert!(fext.iter().any(|f| f.f.norm() > 1.0), "{robot}: forces are present");
            let got = rnea_with_forces(&model, &mut data, &q[k], &qd[k], &qdd[k], &fext);
            let e = rel_err(got.as_slice(), &want_tau[k]);
            assert!(e <= TOL, "{robot}: rnea with fext, state {k}: error {e:.3e}");
            let got = aba_with_forces(&model, &mut data, &q[k], &qd[k], &tau[k], &fext);
            let e = rel_err(got.as_slice(), &want_qdd[k]);
            assert!(e <= TOL, "{robot}: aba with fext, state {k}: error {e:.3e}");
            let (dq, dqd) = rnea_derivatives_with_forces(&model, &mut data, &q[k], &qd[k], &qdd[k], &fext);
            check(robot, "dtau/dq with fext", k, dq, &want[0][k]);
            check(robot, "dtau/dqd with fext", k, dqd, &want[1][k]);
            let (aq, aqd, _) = aba_derivatives_with_forces(&model, &mut data, &q[k], &qd[k], &tau[k], &fext);
            check(robot, "dqdd/dq with fext", k, aq, &want[2][k]);
            check(robot, "dqdd/dqd with fext", k, aqd, &want[3][k]);
        }
    }
}
