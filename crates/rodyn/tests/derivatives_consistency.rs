//! The analytical derivatives of inverse and forward dynamics (`rnea_derivatives`,
//! `aba_derivatives`, with and without external forces) against central differences of `rnea`
//! and `aba`, and M⁻¹ against M, on random kinematic trees (the generator of
//! `algorithms_consistency.rs`: random parents, placements, axis-aligned and oblique axes,
//! revolute and prismatic joints, massless links) and random states.

use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{
    aba, aba_derivatives, aba_derivatives_with_forces, coriolis_matrix, crba, rnea, rnea_derivatives,
    rnea_derivatives_with_forces, rnea_with_forces,
};
use rodyn::spatial::Force;
use rodyn::{Data, Joint, Model, Transform};

/// Analytical against analytical (the same quantity two ways), relative to 1 + max |reference|.
const TOL: f64 = 1e-10;
/// Analytical against 4th-order central differences with step H.
const FD_TOL: f64 = 1e-6;
const H: f64 = 1e-3;

#[path = "support/random_tree.rs"]
mod random_tree;
use random_tree::{random_inertia, random_model, random_vec};

/// max |a − b| / (1 + max |b|).
fn err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

fn close(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> Result<(), TestCaseError> {
    let e = err(a.as_slice(), b.as_slice());
    prop_assert!(e <= tol, "{what}: error {e:.3e} > {tol:e}\n got  {a}\n want {b}");
    Ok(())
}

/// The Jacobian of `f` at `x` by 4th-order central differences: column j = ∂f/∂x_j.
fn jacobian_fd(x: &[f64], mut f: impl FnMut(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let n = x.len();
    let m = f(x).len();
    let mut jac = DMatrix::zeros(m, n);
    let mut xs = x.to_vec();
    for j in 0..n {
        let mut at = |t: f64| {
            xs[j] = x[j] + t;
            let y = f(&xs);
            xs[j] = x[j];
            y
        };
        let (p1, m1, p2, m2) = (at(H), at(-H), at(2.0 * H), at(-2.0 * H));
        for i in 0..m {
            jac[(i, j)] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * H);
        }
    }
    jac
}

fn random_forces(rng: &mut StdRng, n: usize) -> Vec<Force> {
    (0..n)
        .map(|_| Force::from_array([0, 1, 2, 3, 4, 5].map(|_| rng.gen_range(-3.0..3.0))))
        .collect()
}

fn check_model(model: &Model, rng: &mut StdRng) -> Result<(), TestCaseError> {
    let n = model.nv();
    let mut data = Data::new(model);
    let mut fd_data = Data::new(model);
    for with_forces in [false, true] {
        let q = random_vec(rng, n, 3.2);
        let qd = random_vec(rng, n, 2.0);
        let qdd = random_vec(rng, n, 2.0);
        let tau = random_vec(rng, n, 2.0);
        let fext = if with_forces {
            random_forces(rng, n)
        } else {
            vec![Force::zero(); n]
        };
        let id = |d: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]| -> Vec<f64> {
            rnea_with_forces(model, d, q, qd, qdd, &fext).as_slice().to_vec()
        };

        // Inverse dynamics: ∂τ/∂q and ∂τ/∂q̇ against central differences of the RNEA.
        // Stale buffers must not matter: fill them with NaN first (structural zeros included).
        data.dtau_dq.fill(f64::NAN);
        data.dtau_dqd.fill(f64::NAN);
        let (dq, dqd) = if with_forces {
            rnea_derivatives_with_forces(model, &mut data, &q, &qd, &qdd, &fext)
        } else {
            rnea_derivatives(model, &mut data, &q, &qd, &qdd)
        };
        let (dq, dqd) = (dq.clone(), dqd.clone());
        let tau_id = id(&mut fd_data, &q, &qd, &qdd);
        prop_assert!(err(data.tau.as_slice(), &tau_id) <= TOL, "tau of rnea_derivatives");
        let fd_q = jacobian_fd(&q, |x| id(&mut fd_data, x, &qd, &qdd));
        let fd_qd = jacobian_fd(&qd, |x| id(&mut fd_data, &q, x, &qdd));
        close("dtau/dq vs central differences", &dq, &fd_q, FD_TOL)?;
        close("dtau/dqd vs central differences", &dqd, &fd_qd, FD_TOL)?;
        // The sparsity the products of aba_derivatives skip: no entries between branches.
        for (what, fd_m) in [("dtau/dq", &fd_q), ("dtau/dqd", &fd_qd)] {
            let scale = 1.0 + fd_m.amax();
            for r in 0..n {
                for c in 0..n {
                    if !model.is_ancestor(r, c) && !model.is_ancestor(c, r) {
                        prop_assert!(
                            fd_m[(r, c)].abs() <= FD_TOL * scale && dq[(r, c)] == 0.0 && dqd[(r, c)] == 0.0,
                            "{what}: ({r}, {c}) of joints on different branches: differences {:e}",
                            fd_m[(r, c)]
                        );
                    }
                }
            }
        }
        // ∂τ/∂q̇ = 2 C(q, q̇) for the Christoffel-consistent C (external forces do not depend on q̇).
        let c = coriolis_matrix(model, &mut fd_data, &q, &qd).clone();
        close("dtau/dqd = 2 C", &dqd, &(c * 2.0), TOL)?;
        // Without velocities and accelerations, only gravity (and the forces) remain.
        let zeros = vec![0.0; n];
        let (_, dqd0) = rnea_derivatives(model, &mut data, &q, &zeros, &qdd);
        close("dtau/dqd at qd = 0", dqd0, &DMatrix::zeros(n, n), 0.0)?;

        // Forward dynamics: ∂q̈/∂q, ∂q̈/∂q̇ against central differences of the ABA (which has no
        // force argument: the forces enter as τ + Σ Jᵀ f_ext = τ − (ID(f_ext) − ID(0))).
        let fd = |d: &mut Data, q: &[f64], qd: &[f64]| -> Vec<f64> {
            let with = rnea_with_forces(model, d, q, qd, &zeros, &fext).clone();
            let without = rnea(model, d, q, qd, &zeros).clone();
            let t: Vec<f64> = (0..n).map(|i| tau[i] - (with[i] - without[i])).collect();
            aba(model, d, q, qd, &t).as_slice().to_vec()
        };
        data.dqdd_dq.fill(f64::NAN);
        data.dqdd_dqd.fill(f64::NAN);
        data.minv.fill(f64::NAN);
        let (aq, aqd, minv) = if with_forces {
            aba_derivatives_with_forces(model, &mut data, &q, &qd, &tau, &fext)
        } else {
            aba_derivatives(model, &mut data, &q, &qd, &tau)
        };
        let (aq, aqd, minv) = (aq.clone(), aqd.clone(), minv.clone());
        let qdd_fd = fd(&mut fd_data, &q, &qd);
        prop_assert!(err(data.qdd.as_slice(), &qdd_fd) <= TOL, "qdd of aba_derivatives");
        let fd_q = jacobian_fd(&q, |x| fd(&mut fd_data, x, &qd));
        let fd_qd = jacobian_fd(&qd, |x| fd(&mut fd_data, &q, x));
        close("dqdd/dq vs central differences", &aq, &fd_q, FD_TOL)?;
        close("dqdd/dqd vs central differences", &aqd, &fd_qd, FD_TOL)?;
        // ∂q̈/∂τ = M⁻¹: against differences of the ABA in τ, and M⁻¹ M = 1.
        let fd_tau = jacobian_fd(&tau, |t| aba(model, &mut fd_data, &q, &qd, t).as_slice().to_vec());
        close("minv vs central differences in tau", &minv, &fd_tau, FD_TOL)?;
        let m = crba(model, &mut fd_data, &q).clone();
        close("minv M = 1", &(&minv * &m), &DMatrix::identity(n, n), TOL)?;
        close("M left by aba_derivatives = crba", &data.m, &m, TOL)?;
        // The identity the ABA derivatives rest on: M ∂q̈/∂x = −∂τ/∂x at q̈ = FD(q, q̇, τ).
        let (dq, dqd) = if with_forces {
            rnea_derivatives_with_forces(model, &mut fd_data, &q, &qd, &qdd_fd, &fext)
        } else {
            rnea_derivatives(model, &mut fd_data, &q, &qd, &qdd_fd)
        };
        close("M dqdd/dq = -dtau/dq", &(&m * &aq), &(-dq), TOL)?;
        close("M dqdd/dqd = -dtau/dqd", &(&m * &aqd), &(-dqd), TOL)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn derivatives_of_random_trees(seed in any::<u64>(), n in 1usize..=9) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        check_model(&model, &mut rng)?;
    }
}

/// A chain of 12 joints (deeper than the random trees) and a single joint.
#[test]
fn chains_have_correct_derivatives() {
    let mut rng = StdRng::seed_from_u64(11);
    for n in [1, 12] {
        let joints = (0..n)
            .map(|i| {
                let placement = Transform::from_xyz_rpy([0.1, 0.0, 0.3], [0.4, -0.3, 0.2 * i as f64]);
                let parent = if i == 0 { None } else { Some(i - 1) };
                if i % 4 == 3 {
                    Joint::prismatic(format!("j{i}"), parent, placement, Vector3::x())
                } else {
                    Joint::revolute(format!("j{i}"), parent, placement, Vector3::new(0.2, 0.5, 1.0))
                }
            })
            .collect();
        let bodies = (0..n).map(|_| random_inertia(&mut rng, 1.5)).collect();
        let model = Model::new("chain", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        check_model(&model, &mut rng).unwrap();
    }
}
