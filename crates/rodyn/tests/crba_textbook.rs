//! A textbook composite rigid-body algorithm (Featherstone, "Rigid Body Dynamics Algorithms",
//! 2008, table 6.2), untuned: plain 6×6 Plücker transforms built here from the model's public
//! joint data (parents, kinds, axes, placements, body inertias), the reference that the tuned
//! `rodyn::algorithms::crba` (canonical frames, elementary transforms, blocked columns, leaf
//! terms) is checked against, on random trees and on every bundled model, to 1e-12 relative.
//! It calls no rodyn algorithm and no rodyn transform.

#[path = "support/random_tree.rs"]
mod random_tree;

use nalgebra::{DMatrix, Matrix3, Matrix6, Rotation3, Unit, Vector3, Vector6};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use random_tree::{random_model, random_vec};
use rodyn::{Data, JointType, Model};

/// The skew matrix r× (r× v = r × v).
fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// ᴮX_A, the motion transform from frame A to frame B, where B has orientation `rot` and origin
/// `p` in A: rot(E) xlt(p) = [E 0; −E p× E] with E = rotᵀ (Featherstone's (2.24)).
fn plucker(rot: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix6<f64> {
    let e = rot.transpose();
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&e);
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-e * skew(p)));
    x
}

/// The spatial inertia of a body of mass m, centre of mass c and rotational inertia I_c about c,
/// at the frame origin: [I_c + m c× c×ᵀ, m c×; m c×ᵀ, m 1] (Featherstone's (2.63)).
fn spatial_inertia(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = skew(c);
    let mut i = Matrix6::zeros();
    i.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(ic + cx * cx.transpose() * m));
    i.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * m));
    i.fixed_view_mut::<3, 3>(3, 0).copy_from(&(cx.transpose() * m));
    i.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Matrix3::identity() * m));
    i
}

/// The joint-space inertia matrix H(q) by the textbook CRBA.
fn crba_textbook(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let n = model.nv();
    let joints = model.joints();
    let mut xup = Vec::with_capacity(n); // ⁱX_λ(i)
    let mut s = Vec::with_capacity(n); // S_i in body frame i
    let mut ic = Vec::with_capacity(n); // I^c_i, starting as I_i
    for (i, (j, b)) in joints.iter().zip(model.bodies()).enumerate() {
        let axis = j.axis.normalize();
        // Body i in the parent frame: the placement, then the joint's motion (about or along the
        // axis, which the motion leaves unchanged, so S_i has the same coordinates in body i).
        let (motion_rot, motion_p, si) = match j.kind {
            JointType::Revolute => (
                *Rotation3::from_axis_angle(&Unit::new_unchecked(axis), q[i]).matrix(),
                Vector3::zeros(),
                Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0),
            ),
            JointType::Prismatic => (
                Matrix3::identity(),
                axis * q[i],
                Vector6::new(0.0, 0.0, 0.0, axis.x, axis.y, axis.z),
            ),
        };
        let p = &j.placement;
        let rot = p.rot * motion_rot;
        let origin = p.trans + p.rot * motion_p;
        xup.push(plucker(&rot, &origin));
        s.push(si);
        ic.push(spatial_inertia(b.mass, &b.com, &b.inertia));
    }
    for i in (0..n).rev() {
        if let Some(l) = joints[i].parent {
            let add = xup[i].transpose() * ic[i] * xup[i];
            ic[l] += add;
        }
    }
    let mut h = DMatrix::zeros(n, n);
    for i in 0..n {
        let mut f = ic[i] * s[i];
        h[(i, i)] = s[i].dot(&f);
        let mut j = i;
        while let Some(l) = joints[j].parent {
            f = xup[j].transpose() * f;
            j = l;
            h[(i, j)] = s[j].dot(&f);
            h[(j, i)] = h[(i, j)];
        }
    }
    h
}

/// Largest |tuned − textbook| over the largest |textbook| entry; entries of joints on different
/// branches must be exactly zero in both.
fn compare(what: &str, model: &Model, q: &[f64]) -> Result<f64, String> {
    let reference = crba_textbook(model, q);
    let mut data = Data::new(model);
    let tuned = rodyn::algorithms::crba(model, &mut data, q);
    let scale = reference.amax().max(f64::MIN_POSITIVE);
    let n = model.nv();
    let mut worst: f64 = 0.0;
    for r in 0..n {
        for c in 0..n {
            let (a, b) = (tuned[(r, c)], reference[(r, c)]);
            let related = model.is_ancestor(r, c) || model.is_ancestor(c, r);
            if !related && (a != 0.0 || b != 0.0) {
                return Err(format!(
                    "{what}: M[{r}][{c}] on different branches: tuned {a:e}, textbook {b:e}"
                ));
            }
            worst = worst.max((a - b).abs() / scale);
        }
    }
    if worst > 1e-12 {
        return Err(format!(
            "{what}: relative difference {worst:e} at q = {q:?}\ntuned {tuned}\ntextbook {reference}"
        ));
    }
    Ok(worst)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn tuned_crba_matches_the_textbook_on_random_trees(seed in any::<u64>(), n in 1usize..=14) {
        let mut rng = StdRng::seed_from_u64(seed);
        let model = random_model(&mut rng, n);
        for _ in 0..4 {
            let q = random_vec(&mut rng, n, 3.5);
            compare(&format!("random tree (seed {seed}, n {n})"), &model, &q).map_err(TestCaseError::fail)?;
        }
    }
}

#[test]
fn tuned_crba_matches_the_textbook_on_every_bundled_model() {
    let mut rng = StdRng::seed_from_u64(61);
    for b in rodyn::bundled::MODELS {
        let model = rodyn::bundled::load_model(b.name).unwrap();
        let n = model.nv();
        let mut worst: f64 = 0.0;
        for k in 0..20 {
            let q = if k == 0 {
                vec![0.0; n]
            } else {
                (0..n).map(|_| rng.gen_range(-3.5..3.5)).collect()
            };
            worst = worst.max(compare(b.name, &model, &q).unwrap());
        }
        println!("{}: worst relative difference {worst:.2e}", b.name);
    }
}

/// The reference itself, on a case solved by hand: a planar 2R arm (unit links along x, point
/// masses m1, m2 at the link ends, axes z): H = [[m1 + m2 (2 + 2 cos q2), m2 (1 + cos q2)],
/// [m2 (1 + cos q2), m2]].
#[test]
fn textbook_crba_of_a_planar_two_link_arm() {
    use rodyn::{Inertia, Joint, Transform};
    let (m1, m2) = (1.5, 0.7);
    let joints = vec![
        Joint::revolute("a", None, Transform::identity(), Vector3::z()),
        Joint::revolute("b", Some(0), Transform::translation(1.0, 0.0, 0.0), Vector3::z()),
    ];
    let bodies = vec![
        Inertia::point(m1, Vector3::new(1.0, 0.0, 0.0)),
        Inertia::point(m2, Vector3::new(1.0, 0.0, 0.0)),
    ];
    let model = Model::new("2R", joints, bodies, Vector3::zeros()).unwrap();
    for q2 in [0.0, 0.4, -2.0, 3.0] {
        let h = crba_textbook(&model, &[0.7, q2]);
        let c = q2.cos();
        let want = [m1 + m2 * (2.0 + 2.0 * c), m2 * (1.0 + c), m2 * (1.0 + c), m2];
        for (got, want) in h.transpose().iter().zip(want) {
            assert!((got - want).abs() < 1e-14, "q2 {q2}: {h} vs {want:?}");
        }
    }
}
