//! The Lagrange–Euler engine against Pinocchio 4.1's golden fixtures
//! (`tests/fixtures/pinocchio/<robot>/`, made by `scripts/make-pinocchio-fixtures.sh`):
//! τ, D, gravity and both energies to 1e-9 relative (max |a − b| / (1 + |b|)) on every state.

mod common;

use common::{all_robots, columns, fixture_dir, load_robot, matrix_columns, read_csv_matrix, rel_err};
use rodyn::lagrange_euler::{self as le, LeData};

const TOL: f64 = 1e-9;

fn read(robot: &str, file: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    read_csv_matrix(fixture_dir(robot).join(file))
}

#[test]
fn lagrange_euler_matches_pinocchio() {
    let mut report = Vec::new();
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (h, rows) = read(robot, "states.csv");
        let (q, qd, qdd) = (
            columns(&h, &rows, "q", n),
            columns(&h, &rows, "qd", n),
            columns(&h, &rows, "qdd", n),
        );
        let (ht, rt) = read(robot, "rnea.csv");
        let tau = columns(&ht, &rt, "tau", n);
        let (hm, rm) = read(robot, "crba.csv");
        let mass = matrix_columns(&hm, &rm, "m", n);
        let (hg, rg) = read(robot, "gravity.csv");
        let grav = columns(&hg, &rg, "tau", n);
        let (he, re) = read(robot, "energy.csv");
        let (ki, pi) = (
            common::column_index(&he, "kinetic"),
            common::column_index(&he, "potential"),
        );
        assert!(q.len() >= 100, "{robot}: too few fixture states");

        let mut data = LeData::<f64>::new(&model);
        let mut worst = [0.0f64; 5];
        for k in 0..q.len() {
            let t = le::inverse_dynamics(&mut data, &q[k], &qd[k], &qdd[k])
                .as_slice()
                .to_vec();
            let d: Vec<f64> = data.d.transpose().as_slice().to_vec();
            let c = data.c.as_slice().to_vec();
            let kin = le::kinetic_energy(&data, &qd[k]);
            let pot = le::potential_energy(&data);
            let errs = [
                rel_err(&t, &tau[k]),
                rel_err(&d, &mass[k]),
                rel_err(&c, &grav[k]),
                rel_err(&[kin], &[re[k][ki]]),
                rel_err(&[pot], &[re[k][pi]]),
            ];
            for (w, (e, what)) in worst
                .iter_mut()
                .zip(errs.iter().zip(["tau", "D", "C (gravity)", "K", "P"]))
            {
                assert!(*e <= TOL, "{robot}: {what}, state {k}: relative error {e:.3e}");
                *w = w.max(*e);
            }
        }
        report.push(format!(
            "{robot:<28} tau {:.1e}  D {:.1e}  C {:.1e}  K {:.1e}  P {:.1e}",
            worst[0], worst[1], worst[2], worst[3], worst[4]
        ));
    }
    eprintln!(
        "Lagrange–Euler vs Pinocchio 4.1, worst relative error per robot:\n{}",
        report.join("\n")
    );
}
