//! Consistency of the Featherstone algorithms with each other and with the definitions, on
//! random kinematic trees (random parents, placements, axes incl. axis-aligned and oblique,
//! revolute and prismatic joints, random inertias incl. massless links) and random states.

use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{
    aba, aba_with_forces, coriolis_matrix, crba, forward_dynamics_cholesky, gravity, kinetic_energy,
    mass_matrix_inverse, nonlinear_effects, potential_energy, rnea, rnea_with_forces,
};
use rodyn::spatial::Force;
use rodyn::{Data, Inertia, Joint, Model, Transform};

const TOL: f64 = 1e-10;
const FD_TOL: f64 = 1e-6;

#[path = "support/random_tree.rs"]
mod random_tree;
use random_tree::{random_inertia, random_model, random_vec, rotation};

fn dv(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// max |a − b| / (1 + max |b|).
fn err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let e = err(a, b);
    prop_assert!(e <= tol, "{what}: error {e:.3e} > {tol:e}\n got  {a:?}\n want {b:?}");
    Ok(())
}

/// M(q) at q + t·dir.
fn mass_at(model: &Model, data: &mut Data, q: &[f64], dir: &[f64], t: f64) -> DMatrix<f64> {
    let qs: Vec<f64> = q.iter().zip(dir).map(|(a, b)| a + t * b).collect();
    crba(model, data, &qs).clone()
}

fn check_model(model: &Model, rng: &mut StdRng) -> Result<(), TestCaseError> {
    let n = model.nv();
    let mut data = Data::new(model);
    for _ in 0..3 {
        let q = random_vec(rng, n, 3.2);
        let qd = random_vec(rng, n, 2.0);
        let qdd = random_vec(rng, n, 2.0);
        let zeros = vec![0.0; n];

        let tau = rnea(model, &mut data, &q, &qd, &qdd).clone();
        let m = crba(model, &mut data, &q).clone();
        let nle = nonlinear_effects(model, &mut data, &q, &qd).clone();
        let g = gravity(model, &mut data, &q).clone();

        // τ = M q̈ + nle;  g = RNEA(q, 0, 0);  nle = RNEA(q, q̇, 0)
        close(
            "rnea = M qdd + nle",
            tau.as_slice(),
            (&m * dv(&qdd) + &nle).as_slice(),
            TOL,
        )?;
        let g0 = rnea(model, &mut data, &q, &zeros, &zeros).clone();
        close("gravity = rnea(q, 0, 0)", g.as_slice(), g0.as_slice(), TOL)?;
        let nle0 = rnea(model, &mut data, &q, &qd, &zeros).clone();
        close("nle = rnea(q, qd, 0)", nle.as_slice(), nle0.as_slice(), TOL)?;

        // Outputs do not depend on what the buffers held before (structural zeros included).
        data.m.fill(f64::NAN);
        data.coriolis.fill(f64::NAN);
        close("crba again", crba(model, &mut data, &q).as_slice(), m.as_slice(), 0.0)?;
        let c1 = coriolis_matrix(model, &mut data, &q, &qd).clone();
        data.coriolis.fill(f64::NAN);
        close(
            "coriolis again",
            coriolis_matrix(model, &mut data, &q, &qd).as_slice(),
            c1.as_slice(),
            0.0,
        )?;

        // M symmetric positive definite; M⁻¹ M = 1.
        close("M symmetric", m.as_slice(), m.transpose().as_slice(), 0.0)?;
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {m}");
        let minv = mass_matrix_inverse(model, &mut data, &q).clone();
        close(
            "Minv M = 1",
            (&minv * &m).as_slice(),
            DMatrix::identity(n, n).as_slice(),
            TOL,
        )?;
        close("Minv symmetric", minv.as_slice(), minv.transpose().as_slice(), TOL)?;

        // Forward dynamics inverts inverse dynamics; the two forward dynamics agree.
        let qdd_aba = aba(model, &mut data, &q, &qd, tau.as_slice()).clone();
        close("aba(rnea(qdd)) = qdd", qdd_aba.as_slice(), &qdd, TOL)?;
        let tau2 = random_vec(rng, n, 5.0);
        let a1 = aba(model, &mut data, &q, &qd, &tau2).clone();
        let a2 = forward_dynamics_cholesky(model, &mut data, &q, &qd, &tau2).clone();
        close("cholesky fd = aba", a2.as_slice(), a1.as_slice(), TOL)?;
        close("M aba(tau) + nle = tau", (&m * &a1 + &nle).as_slice(), &tau2, TOL)?;

        // Coriolis: C q̇ = nle − g; Ṁ − 2C skew; C = Christoffel matrix.
        let c = coriolis_matrix(model, &mut data, &q, &qd).clone();
        close("C qd = nle - g", (&c * dv(&qd)).as_slice(), (&nle - &g).as_slice(), TOL)?;
        let h = 1e-6;
        let mdot = (mass_at(model, &mut data, &q, &qd, h) - mass_at(model, &mut data, &q, &qd, -h)) / (2.0 * h);
        let s = &mdot - &c * 2.0;
        close(
            "Mdot - 2C skew",
            (&s + s.transpose()).as_slice(),
            &vec![0.0; n * n],
            FD_TOL,
        )?;
        let mut dm = Vec::new(); // ∂M/∂q_k
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            dm.push((mass_at(model, &mut data, &q, &e, h) - mass_at(model, &mut data, &q, &e, -h)) / (2.0 * h));
        }
        let mut christoffel = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                christoffel[(i, j)] = (0..n)
                    .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
                    .sum::<f64>();
            }
        }
        close("C = Christoffel", c.as_slice(), christoffel.as_slice(), FD_TOL)?;

        // Energies: T = ½ q̇ᵀ M q̇; ∂P/∂q = g.
        let t = kinetic_energy(model, &mut data, &q, &qd);
        close("kinetic", &[t], &[0.5 * dv(&qd).dot(&(&m * dv(&qd)))], TOL)?;
        let mut dp = vec![0.0; n];
        for k in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            dp[k] = (potential_energy(model, &mut data, &qp) - potential_energy(model, &mut data, &qm)) / (2.0 * h);
        }
        close("dP/dq = g", &dp, g.as_slice(), FD_TOL)?;

        // External forces: τ(f) = τ − Σ_b J_bᵀ f_b, with J_b e_j (body b's velocity, body
        // frame, for q̇ = e_j) from central differences of the model's own forward kinematics
        // (an independent Jacobian, in the model's body frames).
        let fext: Vec<Force> = (0..n)
            .map(|_| Force::from_array([0, 1, 2, 3, 4, 5].map(|_| rng.gen_range(-3.0..3.0))))
            .collect();
        let tau_f = rnea_with_forces(model, &mut data, &q, &qd, &qdd, &fext).clone();
        let t0 = model.compose_body_poses(&q);
        let mut jt_f = vec![0.0; n];
        for (j, jt_f_j) in jt_f.iter_mut().enumerate() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[j] += h;
            qm[j] -= h;
            let (tp, tm) = (model.compose_body_poses(&qp), model.compose_body_poses(&qm));
            for b in 0..n {
                let rt = t0[b].rot.transpose();
                let wx = rt * (tp[b].rot - tm[b].rot) / (2.0 * h); // skew matrix of ω (body frame)
                let w = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
                let v = rt * (tp[b].trans - tm[b].trans) / (2.0 * h);
                *jt_f_j += w.dot(&fext[b].n) + v.dot(&fext[b].f);
            }
        }
        close(
            "rnea_with_forces = rnea - sum J^T f",
            (&tau - &tau_f).as_slice(),
            &jt_f,
            FD_TOL,
        )?;
        // Linear in the forces, and zero forces change nothing.
        let tau_0 = rnea_with_forces(model, &mut data, &q, &qd, &qdd, &vec![Force::zero(); n]).clone();
        close("rnea_with_forces(0) = rnea", tau_0.as_slice(), tau.as_slice(), TOL)?;
        // Forward dynamics with the same forces inverts it, and equals plain forward dynamics
        // with τ + Σ_b J_bᵀ f_b.
        let qdd_f = aba_with_forces(model, &mut data, &q, &qd, tau_f.as_slice(), &fext).clone();
        close(
            "aba_with_forces(rnea_with_forces) = qdd",
            qdd_f.as_slice(),
            &qdd,
            FD_TOL,
        )?;
        let tau_jt: Vec<f64> = tau_f.iter().zip(&jt_f).map(|(t, j)| t + j).collect();
        let qdd_jt = aba(model, &mut data, &q, &qd, &tau_jt).clone();
        close(
            "aba_with_forces = aba(tau + sum J^T f)",
            qdd_f.as_slice(),
            qdd_jt.as_slice(),
            FD_TOL,
        )?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    #[test]
    fn random_trees_are_consistent(seed in any::<u64>(), n in 1usize..=9) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        check_model(&model, &mut rng)?;
    }
}

/// A serial chain of all-z revolute joints (the simplest canonical frames) and a long chain.
#[test]
fn chains_are_consistent() {
    let mut rng = StdRng::seed_from_u64(42);
    for n in [1usize, 2, 6, 12] {
        let joints = (0..n)
            .map(|i| {
                let placement = Transform::new(rotation(&mut rng), Vector3::new(0.1, 0.2, 0.3));
                Joint::revolute(format!("j{i}"), i.checked_sub(1), placement, Vector3::z())
            })
            .collect();
        let bodies = (0..n).map(|_| random_inertia(&mut rng, 1.5)).collect();
        let model = Model::new("chain", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        check_model(&model, &mut rng).unwrap();
    }
}

/// The potential energy is −Σ m gᵀ c with c the world centre of mass: a single body.
#[test]
fn potential_energy_of_one_body() {
    let joints = vec![Joint::prismatic(
        "j",
        None,
        Transform::translation(0.0, 0.0, 2.0),
        Vector3::x(),
    )];
    let bodies = vec![Inertia::point(3.0, Vector3::new(0.0, 0.0, 0.5))];
    let model = Model::new("one", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let mut data = Data::new(&model);
    let p = potential_energy(&model, &mut data, &[0.7]);
    assert!((p - 3.0 * 9.81 * 2.5).abs() < 1e-12, "{p}");
    let t = kinetic_energy(&model, &mut data, &[0.7], &[2.0]);
    assert!((t - 0.5 * 3.0 * 4.0).abs() < 1e-12, "{t}");
}
