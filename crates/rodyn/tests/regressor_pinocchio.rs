//! The regressor and the dynamic parameters against Pinocchio 4.1's golden fixtures
//! (`tests/fixtures/pinocchio/<robot>/regressor.csv`, `parameters.csv`: `computeJointTorqueRegressor`
//! and `toDynamicParameters`), to 1e-9 relative (max |a − b| / (1 + max |b|)); Y π and Y_J vec(J)
//! against Pinocchio's rnea; and J ⪰ 0 for the body of every bundled model.

mod common;

use common::{all_robots, columns, fixture_dir, load_robot, read_csv_matrix};
use nalgebra::{DMatrix, DVector};
use rodyn::algorithms::{pseudo_inertia_regressor, regressor};
use rodyn::parameters::{consistency, pseudo_inertia_entries_from_parameters, Consistency, PARAMETERS_PER_BODY};
use rodyn::Data;

const TOL: f64 = 1e-9;

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / (1.0 + scale)
}

/// Pinocchio's π (one row, `pi1..pi10n`).
fn pinocchio_parameters(robot: &str, n: usize) -> Vec<f64> {
    let (h, rows) = read_csv_matrix(fixture_dir(robot).join("parameters.csv"));
    assert_eq!(rows.len(), 1, "{robot}: parameters.csv has one row");
    columns(&h, &rows, "pi", PARAMETERS_PER_BODY * n).remove(0)
}

#[test]
fn parameters_match_pinocchio() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let want = pinocchio_parameters(robot, model.nv());
        let got = model.parameters();
        let e = rel_err(&got, &want);
        assert!(e <= TOL, "{robot}: π error {e:.3e}\n got  {got:?}\n want {want:?}");
    }
}

#[test]
fn regressor_matches_pinocchio_and_its_products_are_rnea() {
    for robot in all_robots() {
        let model = load_robot(robot);
        let n = model.nv();
        let (h, rows) = read_csv_matrix(fixture_dir(robot).join("regressor.csv"));
        let names: Vec<String> = (1..=n)
            .flat_map(|i| (1..=10 * n).map(move |k| format!("y{i}_{k}")))
            .collect();
        assert_eq!(h, names, "{robot}: regressor.csv columns");
        let (sh, states) = read_csv_matrix(fixture_dir(robot).join("states.csv"));
        let (q, qd, qdd) = (
            columns(&sh, &states, "q", n),
            columns(&sh, &states, "qd", n),
            columns(&sh, &states, "qdd", n),
        );
        let (th, taus) = read_csv_matrix(fixture_dir(robot).join("rnea.csv"));
        let tau = columns(&th, &taus, "tau", n);
        let pi = DVector::from_vec(model.parameters());
        let pij: DVector<f64> = DVector::from_iterator(
            10 * n,
            model
                .parameters()
                .chunks_exact(10)
                .flat_map(|p| pseudo_inertia_entries_from_parameters(p.try_into().unwrap())),
        );
        assert!(rows.len() >= 20, "{robot}: {} regressor states", rows.len());
        let mut data = Data::new(&model);
        for (k, want) in rows.iter().enumerate() {
            let y = regressor(&model, &mut data, &q[k], &qd[k], &qdd[k]).clone();
            // Row-major, as in the CSV.
            let got: Vec<f64> = y.transpose().as_slice().to_vec();
            let e = rel_err(&got, want);
            assert!(e <= TOL, "{robot}: Y, state {k}: error {e:.3e}");
            let want_y = DMatrix::from_row_slice(n, 10 * n, want);
            let e = rel_err((&want_y * &pi).as_slice(), &tau[k]);
            assert!(
                e <= TOL,
                "{robot}: Pinocchio's Y · rodyn's π vs rnea, state {k}: error {e:.3e}"
            );
            let e = rel_err((&y * &pi).as_slice(), &tau[k]);
            assert!(e <= TOL, "{robot}: Y π vs rnea, state {k}: error {e:.3e}");
            let yj = pseudo_inertia_regressor(&model, &mut data, &q[k], &qd[k], &qdd[k]);
            let e = rel_err((yj * &pij).as_slice(), &tau[k]);
            assert!(e <= TOL, "{robot}: Y_J vec(J) vs rnea, state {k}: error {e:.3e}");
        }
    }
}

/// Every body of every bundled model (and of the synthetic fixtures) is physically consistent:
/// J ⪰ 0, except exactly those the loader warned about: the published inertias of the textbook
/// arms (Puma 560, Stanford) that break the triangle inequality, bundled as published.
#[test]
fn every_bundled_body_is_physically_consistent() {
    let mut models: Vec<(String, rodyn::Model)> = rodyn::bundled::MODELS
        .iter()
        .map(|b| (b.name.to_string(), rodyn::bundled::load_model(b.name).unwrap()))
        .collect();
    models.extend(all_robots().into_iter().map(|r| (r.to_string(), load_robot(r))));
    let (mut proper, mut inconsistent) = (0, 0);
    for (name, model) in &models {
        for (j, b) in model.joints().iter().zip(model.bodies()) {
            let location = format!("{name}: body of joint `{}`", j.name);
            let body = format!("body of joint `{}`: inertia breaks the triangle inequality", j.name);
            let warned = model.warnings().iter().any(|w| w.contains(&body));
            match consistency(&b.parameters(), &location) {
                Ok(_) if warned => panic!("{location}: warned about, yet consistent"),
                Ok(Consistency::Proper) => proper += 1,
                Ok(Consistency::Degenerate) => {}
                Err(_) if warned => inconsistent += 1,
                Err(e) => panic!("{e}"),
            }
        }
    }
    assert!(proper > 20, "only {proper} proper bodies");
    // Puma 560 links 1 and 3 (standard DH), link 1 (AKB), Stanford link 5.
    assert_eq!(inconsistent, 4, "bodies inconsistent as published");
}
