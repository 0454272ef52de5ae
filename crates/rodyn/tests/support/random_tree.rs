//! Random kinematic trees for the property tests (`algorithms_consistency`, `derivatives_consistency`,
//! `regressor`, and the joints of `kinematics`): random parents, placements, axis-aligned and oblique axes,
//! revolute and prismatic joints, random inertias incl. massless links where M stays positive definite.
//! Included with `#[path = "support/random_tree.rs"] mod random_tree;`.
#![allow(dead_code)]

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::Rng;
use rodyn::{Inertia, Joint, Model, Transform};

pub fn unit(rng: &mut StdRng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        if v.norm() > 0.1 && v.norm() <= 1.0 {
            return v.normalize();
        }
    }
}

pub fn rotation(rng: &mut StdRng) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_normalize(unit(rng)), rng.gen_range(-3.2..3.2)).matrix()
}

/// A physically valid inertia: a few point masses and a small solid core, about the com.
pub fn random_inertia(rng: &mut StdRng, mass: f64) -> Inertia {
    let com = Vector3::new(
        rng.gen_range(-0.3..0.3),
        rng.gen_range(-0.3..0.3),
        rng.gen_range(-0.3..0.3),
    );
    let mut i = Matrix3::identity() * (0.01 * mass);
    for _ in 0..3 {
        let r = Vector3::new(
            rng.gen_range(-0.2..0.2),
            rng.gen_range(-0.2..0.2),
            rng.gen_range(-0.2..0.2),
        );
        i += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * (mass / 3.0);
    }
    if mass == 0.0 {
        return Inertia::zero();
    }
    Inertia::new(mass, com, i)
}

/// A joint placement: identity rotation 30 % of the time, else a random one; translation in ±0.5 m.
pub fn random_placement(rng: &mut StdRng) -> Transform {
    let rot = if rng.gen_bool(0.3) {
        Matrix3::identity()
    } else {
        rotation(rng)
    };
    let trans = Vector3::new(
        rng.gen_range(-0.5..0.5),
        rng.gen_range(-0.5..0.5),
        rng.gen_range(-0.5..0.5),
    );
    Transform::new(rot, trans)
}

/// Joint `i` of a random tree: a root 20 % of the time, else a child of any earlier joint (so the
/// order is not always depth-first); axis ±x, ±y, ±z or oblique (not normalised); revolute 75 %
/// of the time, else prismatic.
pub fn random_joint(rng: &mut StdRng, i: usize) -> Joint {
    let parent = if i == 0 || rng.gen_bool(0.2) {
        None
    } else {
        Some(rng.gen_range(0..i))
    };
    let axis = match rng.gen_range(0..8) {
        0 => Vector3::x(),
        1 => -Vector3::x(),
        2 => Vector3::y(),
        3 => -Vector3::y(),
        4 | 5 => Vector3::z(),
        6 => -Vector3::z(),
        _ => unit(rng) * rng.gen_range(0.5..2.0), // oblique, not normalised
    };
    let placement = random_placement(rng);
    if rng.gen_bool(0.75) {
        Joint::revolute(format!("j{i}"), parent, placement, axis)
    } else {
        Joint::prismatic(format!("j{i}"), parent, placement, axis)
    }
}

/// A random tree of `n` joints ([`random_joint`]). Leaves always carry mass, so M is positive definite.
pub fn random_model(rng: &mut StdRng, n: usize) -> Model {
    let mut joints = Vec::new();
    let mut bodies = Vec::new();
    for i in 0..n {
        joints.push(random_joint(rng, i));
        let mass = if rng.gen_bool(0.2) {
            0.0
        } else {
            rng.gen_range(0.1..5.0)
        };
        bodies.push(random_inertia(rng, mass));
    }
    // Massless links only where M stays positive definite: not a leaf, not below another
    // massless link, and no child joint with an axis parallel to its own (a massless link
    // between two parallel prismatic or coaxial revolute joints makes them redundant).
    for i in 0..n {
        let axis = joints[i].axis.normalize();
        let mut children = joints.iter().filter(|j| j.parent == Some(i)).peekable();
        let leaf = children.peek().is_none();
        let parallel_child = children.any(|c| (c.placement.rot * c.axis.normalize()).cross(&axis).norm() < 0.2);
        let parent_massless = joints[i].parent.is_some_and(|p| bodies[p].mass == 0.0);
        if bodies[i].mass == 0.0 && (leaf || parallel_child || parent_massless) {
            let mass = rng.gen_range(0.1..5.0);
            bodies[i] = random_inertia(rng, mass);
        }
    }
    let gravity = if rng.gen_bool(0.5) {
        Vector3::new(0.0, 0.0, -9.81)
    } else {
        unit(rng) * rng.gen_range(0.0..12.0)
    };
    Model::new("random", joints, bodies, gravity).expect("valid random model")
}

pub fn random_vec(rng: &mut StdRng, n: usize, r: f64) -> Vec<f64> {
    (0..n).map(|_| rng.gen_range(-r..r)).collect()
}
