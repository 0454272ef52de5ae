//! The joint-torque regressor against the RNEA on random kinematic trees (random parents, in
//! and out of depth-first order, placements, axes aligned and oblique, revolute and prismatic
//! joints, random bodies incl. massless ones, random gravity): τ = Y π = Y_J vec(J), the
//! structure of Y (zero where joint j does not carry body i), and the parameter round trip
//! through a rebuilt model.

use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{pseudo_inertia_regressor, regressor, rnea};
use rodyn::parameters::{pseudo_inertia_entries_from_parameters, PARAMETERS_PER_BODY};
use rodyn::{Data, Inertia, Joint, JointType, Model, Transform};

const TOL: f64 = 1e-10;

#[path = "support/random_tree.rs"]
mod random_tree;
use random_tree::random_joint;

/// A body: massless 15 % of the time (Y π = rnea needs no positive definite M), else
/// [`random_tree::random_inertia`].
fn random_body(rng: &mut StdRng) -> Inertia {
    if rng.gen_bool(0.15) {
        return Inertia::zero();
    }
    let mass = rng.gen_range(0.1..5.0);
    random_tree::random_inertia(rng, mass)
}

/// A random tree of `n` joints (parents anywhere before the joint: not always depth-first).
fn random_model(rng: &mut StdRng, n: usize) -> Model {
    let mut joints = Vec::new();
    let mut bodies = Vec::new();
    for i in 0..n {
        joints.push(random_joint(rng, i));
        bodies.push(random_body(rng));
    }
    let gravity = Vector3::new(
        rng.gen_range(-3.0..3.0),
        rng.gen_range(-3.0..3.0),
        rng.gen_range(-12.0..0.0),
    );
    Model::new("random", joints, bodies, gravity).unwrap()
}

fn state(rng: &mut StdRng, n: usize) -> [Vec<f64>; 3] {
    let mut v = || (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect::<Vec<f64>>();
    [v(), v(), v()]
}

fn rel_err(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / (1.0 + b.amax())
}

/// vec(J) of every body, concatenated like [`Model::parameters`].
fn pseudo_inertia_parameters(model: &Model) -> DVector<f64> {
    let pi = model.parameters();
    let v: Vec<f64> = pi
        .chunks_exact(PARAMETERS_PER_BODY)
        .flat_map(|p| pseudo_inertia_entries_from_parameters(p.try_into().unwrap()))
        .collect();
    DVector::from_vec(v)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn y_times_pi_is_rnea_on_random_trees(seed in any::<u64>(), n in 1usize..12) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        let mut data = Data::new(&model);
        let pi = DVector::from_vec(model.parameters());
        prop_assert_eq!(pi.len(), 10 * n);
        let pij = pseudo_inertia_parameters(&model);
        for _ in 0..3 {
            let [q, qd, qdd] = state(&mut rng, n);
            let tau = rnea(&model, &mut data, &q, &qd, &qdd).clone();
            let y = regressor(&model, &mut data, &q, &qd, &qdd).clone();
            prop_assert_eq!(y.shape(), (n, 10 * n));
            let e = rel_err(&(&y * &pi), &tau);
            prop_assert!(e < TOL, "Y π vs rnea: error {:e}\n{}\n{}", e, &y * &pi, tau);
            // Row j, body i is zero unless joint j is on the path from the base to body i.
            for j in 0..n {
                for i in 0..n {
                    if !model.is_ancestor(j, i) {
                        prop_assert!((0..10).all(|c| y[(j, 10 * i + c)] == 0.0), "Y[{}, body {}]", j, i);
                    }
                }
            }
            let yj = pseudo_inertia_regressor(&model, &mut data, &q, &qd, &qdd).clone();
            let e = rel_err(&(&yj * &pij), &tau);
            prop_assert!(e < TOL, "Y_J vec(J) vs rnea: error {:e}", e);
        }
    }

    /// Y does not depend on π: the regressor of a model with other bodies is the same matrix,
    /// and Y π' is that model's rnea (the linearity the regressor stands for).
    #[test]
    fn y_is_the_same_for_other_parameters(seed in any::<u64>(), n in 1usize..9) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        let other_bodies: Vec<f64> = (0..n).flat_map(|_| random_body(&mut rng).parameters()).collect();
        let other = model.with_parameters(&other_bodies).unwrap();
        prop_assert!((DVector::from_vec(other.parameters()) - DVector::from_vec(other_bodies.clone())).amax() < 1e-12);
        let (mut d1, mut d2) = (Data::new(&model), Data::new(&other));
        let [q, qd, qdd] = state(&mut rng, n);
        let y1 = regressor(&model, &mut d1, &q, &qd, &qdd).clone();
        let y2 = regressor(&other, &mut d2, &q, &qd, &qdd).clone();
        prop_assert!((&y1 - &y2).amax() <= 1e-12 * (1.0 + y1.amax()));
        let tau = rnea(&other, &mut d2, &q, &qd, &qdd).clone();
        prop_assert!(rel_err(&(y1 * DVector::from_vec(other_bodies)), &tau) < TOL);
    }
}

#[test]
fn with_parameters_round_trips_and_rejects_bad_input() {
    let mut rng = StdRng::seed_from_u64(3);
    let model = random_model(&mut rng, 5);
    let pi = model.parameters();
    let same = model.with_parameters(&pi).unwrap();
    for (a, b) in model.bodies().iter().zip(same.bodies()) {
        assert!((a.com - b.com).norm() < 1e-14 && (a.inertia - b.inertia).amax() < 1e-14 && a.mass == b.mass);
    }
    assert_eq!(same.joints(), model.joints());
    assert_eq!(same.gravity(), model.gravity());
    // A new model: a Data of the old one does not serve it.
    assert!(!Data::new(&model).is_for(&same));

    let e = model.with_parameters(&pi[..49]).unwrap_err().to_string();
    assert!(e.contains("parameters") && e.contains("50") && e.contains("49"), "{e}");
    let mut bad = pi.clone();
    bad[20] = -2.0; // m of body 2
    let e = model.with_parameters(&bad).unwrap_err().to_string();
    assert!(e.contains("joint `j2`") && e.contains("`m`"), "{e}");
    let mut bad = pi.clone();
    bad[37] = f64::NAN; // I_xz of body 3
    let e = model.with_parameters(&bad).unwrap_err().to_string();
    assert!(e.contains("joint `j3`") && e.contains("`ixz`"), "{e}");
    // I_c not positive semi-definite: Model::new's check.
    let mut bad = pi;
    bad[9] -= 100.0; // I_zz of body 0
    let e = model.with_parameters(&bad).unwrap_err().to_string();
    assert!(e.contains("joint `j0`") && e.contains("positive semi-definite"), "{e}");
}

#[test]
fn a_model_without_joints_has_an_empty_regressor() {
    let model = Model::new("empty", vec![], vec![], Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let mut data = Data::new(&model);
    assert_eq!(regressor(&model, &mut data, &[], &[], &[]).shape(), (0, 0));
    assert!(model.parameters().is_empty());
    assert!(model.with_parameters(&[]).is_ok());
}

/// One prismatic joint along z carrying a body of mass m under gravity −g z: τ = m (q̈ + g),
/// so Y = [q̈ + g, 0, …] whatever the rest of π.
#[test]
fn a_sliding_mass_by_hand() {
    let joints = vec![Joint::prismatic("slide", None, Transform::identity(), Vector3::z())];
    let body = Inertia::new(
        2.0,
        Vector3::new(0.1, 0.2, 0.3),
        Inertia::tensor(0.1, 0.2, 0.3, 0.0, 0.0, 0.0),
    );
    let model = Model::new("slide", joints, vec![body], Vector3::new(0.0, 0.0, -9.81)).unwrap();
    assert_eq!(model.joints()[0].kind, JointType::Prismatic);
    let mut data = Data::new(&model);
    let y = regressor(&model, &mut data, &[0.4], &[1.5], &[0.7]);
    let want = [0.7 + 9.81, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert!((0..10).all(|c| (y[(0, c)] - want[c]).abs() < 1e-14), "{y}");
}

/// π → J → vec(J) → π and π → Inertia → π on random bodies, and J(π) is ∫ r rᵀ dm of the
/// body (inertia.rs's construction).
#[test]
fn conversions_round_trip_on_random_bodies() {
    use rodyn::parameters::*;
    let mut rng = StdRng::seed_from_u64(11);
    for _ in 0..200 {
        let b = random_body(&mut rng);
        let pi = b.parameters();
        let j = pseudo_inertia_from_parameters(&pi);
        assert!((j - b.pseudo_inertia()).amax() < 1e-14);
        let e = pseudo_inertia_entries(&j);
        assert_eq!(pseudo_inertia_from_entries(&e), j);
        let back = parameters_from_pseudo_inertia(&j);
        assert!(pi.iter().zip(&back).all(|(x, y)| (x - y).abs() < 1e-14));
        let body = Inertia::from_pseudo_inertia(&j, "b").unwrap();
        assert!(body.mass == b.mass && (body.com - b.com).norm() < 1e-13 && (body.inertia - b.inertia).amax() < 1e-13);
        assert!(consistency(&pi, "b").is_ok());
    }
}

/// A body whose principal moments about the COM break the triangle inequality (I3 > I1 + I2)
/// has a positive semi-definite I_c — Model::new loads it with a warning — but J is not ⪰ 0.
#[test]
fn consistency_rejects_a_triangle_inequality_violation() {
    use rodyn::parameters::consistency;
    let odd = Inertia::new(
        1.2,
        Vector3::new(0.0, 0.1, 0.0),
        Inertia::tensor(0.1, 0.1, 0.25, 0.0, 0.0, 0.0),
    );
    let joints = vec![Joint::revolute("elbow", None, Transform::identity(), Vector3::z())];
    let model = Model::new("odd", joints, vec![odd], Vector3::zeros()).unwrap();
    assert!(model.warnings()[0].contains("triangle inequality"));
    let e = consistency(
        &model.parameters()[..10].try_into().unwrap(),
        "odd: body of joint `elbow`",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("odd: body of joint `elbow`") && e.contains("triangle inequality"),
        "{e}"
    );
}
