//! A `Data` belongs to one model: every algorithm refuses (panics with a message naming both
//! models) a `Data` made for another model, even one with the same number of joints; clones of
//! the model, and the same robot under another gravity, are accepted and give the same numbers.

use rodyn::algorithms as alg;
use rodyn::bundled::load_model;
use rodyn::spatial::Force;
use rodyn::{Data, Model};
use std::panic::{catch_unwind, AssertUnwindSafe};

type Call = fn(&Model, &mut Data, &[f64]);

/// Every public algorithm, called with q = q̇ = q̈ = τ = `x`.
const CALLS: [(&str, Call); 12] = [
    ("rnea", |m, d, x| {
        alg::rnea(m, d, x, x, x);
    }),
    ("rnea_with_forces", |m, d, x| {
        alg::rnea_with_forces(m, d, x, x, x, &vec![Force::zero(); x.len()]);
    }),
    ("aba_with_forces", |m, d, x| {
        alg::aba_with_forces(m, d, x, x, x, &vec![Force::zero(); x.len()]);
    }),
    ("gravity", |m, d, x| {
        alg::gravity(m, d, x);
    }),
    ("nonlinear_effects", |m, d, x| {
        alg::nonlinear_effects(m, d, x, x);
    }),
    ("crba", |m, d, x| {
        alg::crba(m, d, x);
    }),
    ("coriolis_matrix", |m, d, x| {
        alg::coriolis_matrix(m, d, x, x);
    }),
    ("aba", |m, d, x| {
        alg::aba(m, d, x, x, x);
    }),
    ("forward_dynamics_cholesky", |m, d, x| {
        alg::forward_dynamics_cholesky(m, d, x, x, x);
    }),
    ("mass_matrix_inverse", |m, d, x| {
        alg::mass_matrix_inverse(m, d, x);
    }),
    ("kinetic_energy", |m, d, x| {
        alg::kinetic_energy(m, d, x, x);
    }),
    ("potential_energy", |m, d, x| {
        alg::potential_energy(m, d, x);
    }),
];

#[test]
fn a_data_of_another_model_with_the_same_dof_is_refused() {
    let ur5 = load_model("ur5").unwrap();
    let kinova = load_model("kinova").unwrap();
    assert_eq!(ur5.nv(), kinova.nv(), "the test needs two models with the same nv");
    let x = vec![0.3; ur5.nv()];
    let mut data = Data::new(&ur5);
    assert!(data.is_for(&ur5) && !data.is_for(&kinova));
    for (name, call) in CALLS {
        let err = catch_unwind(AssertUnwindSafe(|| call(&kinova, &mut data, &x)))
            .expect_err(&format!("{name} accepted a Data of another model"));
        let msg = err
            .downcast_ref::<String>()
            .cloned()
            .unwrap_or_else(|| panic!("{name}: panic without a message"));
        assert!(
            msg.contains(&format!("model `{}`", ur5.name())) && msg.contains(&format!("model `{}`", kinova.name())),
            "{name}: {msg}"
        );
        // Nothing was computed: the Data still works with its own model.
        call(&ur5, &mut data, &x);
    }
    // Two loads of the same file are two models: a Data is tied to the one it was made from.
    let ur5_again = load_model("ur5").unwrap();
    assert!(!data.is_for(&ur5_again));
}

#[test]
fn clones_and_another_gravity_share_the_data() {
    let panda = load_model("panda").unwrap();
    let x: Vec<f64> = (0..panda.nv()).map(|i| 0.1 * i as f64 - 0.3).collect();
    let mut data = Data::new(&panda);
    let clone = panda.clone();
    assert!(data.is_for(&clone));
    for (_, call) in CALLS {
        call(&clone, &mut data, &x);
    }
    let tau = alg::rnea(&clone, &mut data, &x, &x, &x).clone();
    let mut fresh = Data::new(&panda);
    assert_eq!(alg::rnea(&panda, &mut fresh, &x, &x, &x), &tau);

    // The same robot on the Moon: same Data, the gravity of the model it is given.
    let moon = panda
        .clone()
        .with_gravity(nalgebra::Vector3::new(0.0, 0.0, -1.62))
        .unwrap();
    assert!(data.is_for(&moon));
    let g_moon = alg::gravity(&moon, &mut data, &x).clone();
    let g_earth = alg::gravity(&panda, &mut fresh, &x).clone();
    assert!((g_moon * (9.81 / 1.62) - g_earth).norm() < 1e-9);
}
