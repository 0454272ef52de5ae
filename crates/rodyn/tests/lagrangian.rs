//! The lecture's "another approach": K and P of each link written directly (COM velocity,
//! angular velocity, inertia about the COM), then Lagrange's equation
//! τ = d/dt ∂L/∂q̇ − ∂L/∂q by central finite differences. Independent of the engine's U, J, D,
//! h, C machinery: it uses only the model's forward kinematics.

use nalgebra::Vector3;
use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{JointType, Model};

/// K and P from link velocities (geometric Jacobian built from joint axes in the base frame).
fn energies(model: &Model, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let poses = model.compose_body_poses(q);
    let joints = model.joints();
    // Joint frames (before the joint's own motion) in the base frame.
    let frames: Vec<_> = joints
        .iter()
        .map(|j| match j.parent {
            Some(p) => poses[p].compose(&j.placement),
            None => j.placement,
        })
        .collect();
    let g = model.gravity();
    let (mut k, mut p) = (0.0, 0.0);
    for (i, body) in model.bodies().iter().enumerate() {
        let c = poses[i].apply(&body.com);
        let mut w = Vector3::zeros();
        let mut v = Vector3::zeros();
        for (a, j) in joints.iter().enumerate() {
            if !model.is_ancestor(a, i) {
                continue;
            }
            let s = frames[a].rot * j.axis;
            match j.kind {
                JointType::Revolute => {
                    w += s * qd[a];
                    v += s.cross(&(c - frames[a].trans)) * qd[a];
                }
                JointType::Prismatic => v += s * qd[a],
            }
        }
        let r = poses[i].rot;
        let i_world = r * body.inertia * r.transpose();
        k += 0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&(i_world * w));
        p -= body.mass * g.dot(&c);
    }
    (k, p)
}

fn lagrangian(model: &Model, q: &[f64], qd: &[f64]) -> f64 {
    let (k, p) = energies(model, q, qd);
    k - p
}

/// ∂L/∂q̇_i (exact up to rounding by central differences: K is quadratic in q̇).
fn momentum(model: &Model, q: &[f64], qd: &[f64], i: usize) -> f64 {
    let h = 1e-3;
    let (mut a, mut b) = (qd.to_vec(), qd.to_vec());
    a[i] += h;
    b[i] -= h;
    (lagrangian(model, q, &a) - lagrangian(model, q, &b)) / (2.0 * h)
}

fn lagrange_tau(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = model.nv();
    let dt = 1e-4;
    let at = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let qt = (0..n).map(|k| q[k] + qd[k] * t + 0.5 * qdd[k] * t * t).collect();
        let qdt = (0..n).map(|k| qd[k] + qdd[k] * t).collect();
        (qt, qdt)
    };
    let (qp, qdp) = at(dt);
    let (qm, qdm) = at(-dt);
    (0..n)
        .map(|i| {
            let ddt = (momentum(model, &qp, &qdp, i) - momentum(model, &qm, &qdm, i)) / (2.0 * dt);
            let hq = 1e-5;
            let (mut a, mut b) = (q.to_vec(), q.to_vec());
            a[i] += hq;
            b[i] -= hq;
            let dl = (lagrangian(model, &a, qd) - lagrangian(model, &b, qd)) / (2.0 * hq);
            ddt - dl
        })
        .collect()
}

fn check(name: &str, states: usize) {
    let model = rodyn::bundled::load_model(name).unwrap();
    let n = model.nv();
    let mut data = LeData::<f64>::new(&model);
    let mut rng = StdRng::seed_from_u64(11);
    let mut worst = 0.0f64;
    for _ in 0..states {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.5..1.5)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let tau = le::inverse_dynamics(&mut data, &q, &qd, &qdd).clone();
        let want = lagrange_tau(&model, &q, &qd, &qdd);
        let scale = 1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            let err = (tau[i] - want[i]).abs() / scale;
            worst = worst.max(err);
            assert!(
                err < 1e-6,
                "{name}: tau{} = {} but Lagrange's equation gives {} (q = {q:?})",
                i + 1,
                tau[i],
                want[i]
            );
        }
        // The engine's energies are the same K and P.
        let (k, p) = energies(&model, &q, &qd);
        let ke = le::kinetic_energy(&data, &qd);
        let pe = le::potential_energy(&data);
        assert!((ke - k).abs() <= 1e-12 * (1.0 + k.abs()), "{name}: K {ke} vs {k}");
        assert!((pe - p).abs() <= 1e-12 * (1.0 + p.abs()), "{name}: P {pe} vs {p}");
    }
    eprintln!("{name}: worst relative disagreement with Lagrange's equation {worst:.2e}");
}

#[test]
fn two_link_obeys_lagranges_equation() {
    check("two-link", 30);
}

#[test]
fn scara_obeys_lagranges_equation() {
    check("scara", 30);
}

#[test]
fn urdf_robots_obey_lagranges_equation() {
    for name in ["ur5", "panda", "kinova", "finger-edu", "double-pendulum"] {
        check(name, 8);
    }
}

#[test]
fn textbook_arms_obey_lagranges_equation() {
    for name in ["puma560", "puma560-akb", "stanford"] {
        check(name, 8);
    }
}
