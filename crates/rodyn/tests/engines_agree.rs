//! The two engines against each other on random trees (proptest): the lecture's
//! Lagrange–Euler formulation and Featherstone's O(n) algorithms must give the same τ, D(q),
//! h + C, C (gravity), q̈ and energies, for any mix of revolute and prismatic joints about any
//! axis, any placements, branching trees and massless links.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use rodyn::algorithms as alg;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{Data, Inertia, Joint, JointType, Model, Transform};

/// A joint axis: one of the six signed coordinate axes (the fast paths) or any direction.
fn axis() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        (0usize..6).prop_map(|k| {
            let mut a = Vector3::zeros();
            a[k % 3] = if k < 3 { 1.0 } else { -1.0 };
            a
        }),
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_filter("non-zero axis", |(x, y, z)| x * x + y * y + z * z > 0.01)
            .prop_map(|(x, y, z)| Vector3::new(x, y, z)),
    ]
}

fn inertia() -> impl Strategy<Value = Inertia> {
    (
        prop_oneof![Just(0.0), 0.1..5.0f64],
        prop::array::uniform3(-0.3..0.3f64),
        prop::array::uniform3(0.001..0.2f64),
        prop::array::uniform3(-3.0..3.0f64),
    )
        .prop_map(|(m, c, p, rpy)| {
            // Principal moments satisfying the triangle inequality, rotated.
            let p = Vector3::new(p[1] + p[2], p[0] + p[2], p[0] + p[1]);
            let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
            let tensor = if m == 0.0 {
                Matrix3::zeros()
            } else {
                r.matrix() * Matrix3::from_diagonal(&p) * r.matrix().transpose() * m
            };
            Inertia::new(m, Vector3::from(c), tensor)
        })
}

prop_compose! {
    fn joint()(prismatic in prop::bool::weighted(0.3), axis in axis(),
               xyz in prop::array::uniform3(-0.5..0.5f64), rpy in prop::array::uniform3(-3.0..3.0f64),
               parent_pick in 0.0..1.0f64) -> (JointType, Vector3<f64>, Transform, f64) {
        let kind = if prismatic { JointType::Prismatic } else { JointType::Revolute };
        (kind, axis, Transform::from_xyz_rpy(xyz, rpy), parent_pick)
    }
}

prop_compose! {
    /// A random tree of 1..=8 bodies; about a third of the bodies branch off an earlier one.
    fn tree()(joints in prop::collection::vec((joint(), inertia(), prop::bool::weighted(0.35)), 1..=8),
              g in prop::array::uniform3(-10.0..10.0f64)) -> Model {
        let mut js = Vec::new();
        let mut bodies = Vec::new();
        for (i, ((kind, axis, placement, pick), body, branch)) in joints.into_iter().enumerate() {
            let parent = match i {
                0 => None,
                _ if branch => {
                    let k = (pick * (i + 1) as f64) as usize; // 0 = base, k = body k − 1
                    if k == 0 { None } else { Some(k - 1) }
                }
                _ => Some(i - 1),
            };
            let name = format!("j{}", i + 1);
            js.push(match kind {
                JointType::Revolute => Joint::revolute(name, parent, placement, axis),
                JointType::Prismatic => Joint::prismatic(name, parent, placement, axis),
            });
            bodies.push(body);
        }
        Model::new("random", js, bodies, Vector3::from(g)).expect("valid random model")
    }
}

/// (q, q̇, q̈).
type State = (Vec<f64>, Vec<f64>, Vec<f64>);

fn state(n: usize) -> impl Strategy<Value = State> {
    (
        prop::collection::vec(-3.0..3.0f64, n),
        prop::collection::vec(-2.0..2.0f64, n),
        prop::collection::vec(-2.0..2.0f64, n),
    )
}

fn model_and_state() -> impl Strategy<Value = (Model, State)> {
    tree().prop_flat_map(|m| {
        let n = m.nv();
        (Just(m), state(n))
    })
}

fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        prop_assert!((x - y).abs() <= tol * scale, "{what}[{k}]: {x} vs {y} (scale {scale})");
    }
    Ok(())
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lagrange_euler_equals_the_recursive_algorithms((model, (q, qd, qdd)) in model_and_state()) {
        let n = model.nv();
        let mut led = LeData::<f64>::new(&model);
        let mut data = Data::new(&model);
        let tau_le = le::inverse_dynamics(&mut led, &q, &qd, &qdd).clone();

        assert_close("tau (L-E vs RNEA)", tau_le.as_slice(), alg::rnea(&model, &mut data, &q, &qd, &qdd).as_slice(), 1e-10)?;
        assert_close("D (L-E vs CRBA)", &row_major(&led.d), &row_major(alg::crba(&model, &mut data, &q)), 1e-10)?;
        let hc: Vec<f64> = (0..n).map(|i| led.h[i] + led.c[i]).collect();
        assert_close("h + C (L-E vs nle)", &hc, alg::nonlinear_effects(&model, &mut data, &q, &qd).as_slice(), 1e-10)?;
        assert_close("C (L-E vs gravity)", led.c.as_slice(), alg::gravity(&model, &mut data, &q).as_slice(), 1e-10)?;
        let ke = le::kinetic_energy(&led, &qd);
        let pe = le::potential_energy(&led);
        assert_close("K", &[ke], &[alg::kinetic_energy(&model, &mut data, &q, &qd)], 1e-10)?;
        assert_close("P", &[pe], &[alg::potential_energy(&model, &mut data, &q)], 1e-10)?;

        // Forward dynamics: ABA against solving the lecture's D q̈ = τ − h − C, where D is
        // invertible (massless tips make it singular).
        let d = led.d.clone();
        if let Some(chol) = d.clone().cholesky() {
            let rhs = DVector::from_iterator(n, (0..n).map(|i| tau_le[i] - hc[i]));
            let qdd_le = chol.solve(&rhs);
            let cond = d.norm() * chol.inverse().norm();
            if cond < 1e8 {
                let tol = 1e-12 * cond;
                assert_close("qdd (ABA vs L-E solve)", alg::aba(&model, &mut data, &q, &qd, tau_le.as_slice()).as_slice(), &qdd, tol.max(1e-10))?;
                assert_close("qdd (L-E solve)", qdd_le.as_slice(), &qdd, tol.max(1e-10))?;
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The lecture's term-by-term h_icd, from the shared products (`h_icd`) and with every U
    /// recomputed from products of link transforms (`h_icd_literal`, `u_ijk_literal`,
    /// `u_ij_literal`), against the engine's h_i, summed by the recursion of
    /// `coriolis_centrifugal_term`: h_i = Σ_cd h_icd q̇_c q̇_d. The literal U_ij against the stored
    /// Δ_j ⁰T_i; U_ijk against its literal form and a central difference of U_ij.
    #[test]
    fn literal_h_icd_sums_to_the_fast_h((model, (q, qd, qdd)) in model_and_state()) {
        let n = model.nv();
        let mut led = LeData::<f64>::new(&model);
        le::inverse_dynamics(&mut led, &q, &qd, &qdd);
        prop_assert_eq!(led.n(), n);
        for i in 0..n {
            for j in 0..n {
                prop_assert_eq!(led.moves(j, i), model.is_ancestor(j, i));
                let (lit, fast) = (led.u_ij_literal(i, j), *led.u_ij(i, j));
                prop_assert!((lit - fast).norm() <= 1e-12 * (1.0 + fast.norm()), "U_{i}{j}");
            }
        }
        for i in 0..n {
            let (mut h, mut h_lit) = (0.0, 0.0);
            for c in 0..n {
                for d in 0..n {
                    let (fast, lit) = (led.h_icd(i, c, d), led.h_icd_literal(i, c, d));
                    prop_assert!((fast - lit).abs() <= 1e-12 * (1.0 + lit.abs()), "h_{i}{c}{d}: {fast} vs literal {lit}");
                    h += fast * qd[c] * qd[d];
                    h_lit += lit * qd[c] * qd[d];
                }
            }
            for (what, v) in [("h_icd", h), ("h_icd_literal", h_lit)] {
                prop_assert!((v - led.h[i]).abs() <= 1e-10 * (1.0 + led.h[i].abs()), "h_{i}: Σ {what} q̇_c q̇_d = {v}, fast h = {}", led.h[i]);
            }
        }
        // U_ijk = ∂U_ij/∂q_k by central differences (step 1e-6: error ~1e-12 · |U'''|).
        let step = 1e-6;
        let mut plus = LeData::<f64>::new(&model);
        let mut minus = LeData::<f64>::new(&model);
        for k in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += step;
            qm[k] -= step;
            le::kinematics(&mut plus, &qp);
            le::kinematics(&mut minus, &qm);
            for i in 0..n {
                for j in 0..n {
                    let fd = (plus.u_ij(i, j) - minus.u_ij(i, j)) / (2.0 * step);
                    let exact = led.u_ijk_literal(i, j, k);
                    prop_assert!((fd - exact).norm() <= 1e-6 * (1.0 + exact.norm()), "U_{i}{j}{k}");
                    let fast = led.u_ijk(i, j, k);
                    prop_assert!((fast - exact).norm() <= 1e-12 * (1.0 + exact.norm()), "U_{i}{j}{k} shared vs literal");
                }
            }
        }
    }
}
