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
