//! A customized Newton–Euler code generator in the style of SYMORO (Khalil & Kleinfinger, 1987):
//! the recursive Newton–Euler algorithm unrolled on the model's numbers into the code generator's
//! hash-consed expression graph, whose construction folds constants and drops every multiplication
//! by 0 or ±1, so only the operations the model's zeros and ones leave are emitted; the
//! hash-consing shares repeated subexpressions and only the nodes an output needs are written out.
//!
//! It runs on the canonical joint frames ([`crate::model`]'s `CanonicalTree`: every joint moves
//! about or along its own z axis), since joint-space quantities do not depend on the body frames.
//! With λ the parent of link i, E_i, r_i the rotation and origin of the joint frame in λ's frame
//! at q = 0 (constants), R_i = Rz(q_i) (revolute) or 1 (prismatic), z = (0, 0, 1):
//!
//! ```text
//! forward, from the base (ω_0 = ω̇_0 = 0, v̇_0 = −g: gravity as a base acceleration):
//!   w_i  = R_iᵀ E_iᵀ ω_λ
//!   ω_i  = w_i + q̇_i z                               (revolute; ω_i = w_i prismatic)
//!   ω̇_i  = R_iᵀ E_iᵀ ω̇_λ + q̈_i z + w_i × q̇_i z        (revolute; no q̇, q̈ terms prismatic)
//!   U_λ  = [ω̇_λ]× + [ω_λ]× [ω_λ]×
//!   v̇_i  = R_iᵀ E_iᵀ (v̇_λ + U_λ p_i),   p_i = r_i (+ E_i z q_i prismatic)
//!          (+ 2 ω_i × q̇_i z + q̈_i z prismatic)
//!   F_i  = m_i v̇_i + U_i MS_i,   N_i = J_i ω̇_i + ω_i × (J_i ω_i) + MS_i × v̇_i
//! backward, from the leaves (MS = m c the first moment, J the inertia about the frame origin):
//!   f_i = F_i + Σ_children k E_k R_k f_k
//!   n_i = N_i + Σ_children k (E_k R_k n_k + p_k × E_k R_k f_k)
//!   τ_i = n_i · z (revolute) or f_i · z (prismatic)
//! ```
//!
//! The same routine gives τ (everything on), h = C(q, q̇) q̇ (q̈ = 0, no gravity), g (q̇ = q̈ = 0)
//! and column k of M (q̇ = 0, q̈ = e_k, no gravity).

use super::dag::Dag;
use super::params::snapped_rotation;
use crate::model::{JointType, Model};

type V = [usize; 3];

/// What the Newton–Euler pass is run with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Accel {
    /// q̈ from the input array.
    Input,
    /// q̈ = e_k (a column of M).
    Unit(usize),
    /// q̈ = 0.
    Zero,
}

/// A model number as the closed form reads it: magnitudes below 1e-15 are rounding residue
/// (see [`super::expr::rational_from_f64`]) and read as 0.
fn number(x: f64) -> f64 {
    if x.abs() < 1e-15 {
        0.0
    } else {
        x
    }
}

fn cross(g: &mut Dag, a: V, b: V) -> V {
    let mut out = [0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = g.mul(a[i], b[j]);
        let q = g.mul(a[j], b[i]);
        *o = g.sub(p, q);
    }
    out
}

fn add(g: &mut Dag, a: V, b: V) -> V {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

fn sum3(g: &mut Dag, a: usize, b: usize, c: usize) -> usize {
    let s = g.add(a, b);
    g.add(s, c)
}

/// m v for a constant matrix `m` (`transpose`: mᵀ v).
fn mat_vec(g: &mut Dag, m: &[[f64; 3]; 3], v: V, transpose: bool) -> V {
    let mut out = [0; 3];
    for (r, o) in out.iter_mut().enumerate() {
        let mut t = [0; 3];
        for (k, x) in t.iter_mut().enumerate() {
            let e = if transpose { m[k][r] } else { m[r][k] };
            let c = g.constant(e);
            *x = g.mul(c, v[k]);
        }
        *o = sum3(g, t[0], t[1], t[2]);
    }
    out
}

fn constant_vec(g: &mut Dag, v: [f64; 3]) -> V {
    [g.constant(v[0]), g.constant(v[1]), g.constant(v[2])]
}

/// Rz(q_j) v (`transpose`: Rz(q_j)ᵀ v).
fn rot_z(g: &mut Dag, j: usize, v: V, transpose: bool) -> V {
    let (s, c) = (g.sin(j), g.cos(j));
    let (cx, sy, sx, cy) = (g.mul(c, v[0]), g.mul(s, v[1]), g.mul(s, v[0]), g.mul(c, v[1]));
    if transpose {
        [g.add(cx, sy), g.sub(cy, sx), v[2]]
    } else {
        [g.sub(cx, sy), g.add(sx, cy), v[2]]
    }
}

/// U = \[ω̇\]× + \[ω\]×\[ω\]× times `p`.
fn u_times(g: &mut Dag, w: V, wd: V, p: V) -> V {
    let wp = cross(g, w, p);
    let wwp = cross(g, w, wp);
    let wdp = cross(g, wd, p);
    add(g, wdp, wwp)
}

/// The joint-space output of one Newton–Euler pass on `model`: τ_i for every joint, with the
/// rates q̇ from the input array if `rates`, the accelerations `accel`, and gravity if `gravity`.
pub(super) fn newton_euler(g: &mut Dag, model: &Model, rates: bool, accel: Accel, gravity: bool) -> Vec<usize> {
    let tree = model.tree();
    let n = model.nv();
    let zero = g.constant(0.0);
    let z3 = [zero; 3];
    // Per link: rotation E, origin r (constants), inertia (m, MS, J), ω, ω̇, v̇, p.
    let mut rot = vec![[[0.0; 3]; 3]; n];
    let mut origin = vec![[0.0; 3]; n];
    let mut w = vec![z3; n];
    let mut wd = vec![z3; n];
    let mut vd = vec![z3; n];
    let mut p = vec![z3; n];
    let g0 = model.gravity();
    let base_vd = if gravity {
        constant_vec(g, [-number(g0.x), -number(g0.y), -number(g0.z)])
    } else {
        z3
    };
    for i in 0..n {
        let j = &tree.joints[i + 1];
        let e = snapped_rotation(&j.placement.rot).unwrap_or(j.placement.rot);
        for (r, row) in rot[i].iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = e[(r, c)];
            }
            origin[i][r] = number(j.placement.trans[r]);
        }
        let (w_l, wd_l, vd_l) = match j.parent {
            0 => (z3, z3, base_vd),
            s => (w[s - 1], wd[s - 1], vd[s - 1]),
        };
        let qd = if rates { g.input(1, i) } else { zero };
        let qdd = match accel {
            Accel::Input => g.input(2, i),
            Accel::Unit(k) => g.constant(if k == i { 1.0 } else { 0.0 }),
            Accel::Zero => zero,
        };
        let mut pi = constant_vec(g, origin[i]);
        if j.kind == JointType::Prismatic {
            let q = g.input(0, i);
            let one = g.constant(1.0);
            let axis = mat_vec(g, &rot[i], [zero, zero, one], false);
            let moved = [g.mul(axis[0], q), g.mul(axis[1], q), g.mul(axis[2], q)];
            pi = add(g, pi, moved);
        }
        p[i] = pi;
        let accel_origin = {
            let u = u_times(g, w_l, wd_l, pi);
            add(g, vd_l, u)
        };
        let w_e = mat_vec(g, &rot[i], w_l, true);
        let wd_e = mat_vec(g, &rot[i], wd_l, true);
        let vd_e = mat_vec(g, &rot[i], accel_origin, true);
        match j.kind {
            JointType::Revolute => {
                let wi = rot_z(g, i, w_e, true);
                w[i] = [wi[0], wi[1], g.add(wi[2], qd)];
                let wdi = rot_z(g, i, wd_e, true);
                // w_i × q̇ z = (w_y q̇, −w_x q̇, 0)
                let (a, b) = (g.mul(wi[1], qd), g.mul(wi[0], qd));
                wd[i] = [g.add(wdi[0], a), g.sub(wdi[1], b), g.add(wdi[2], qdd)];
                vd[i] = rot_z(g, i, vd_e, true);
            }
            JointType::Prismatic => {
                w[i] = w_e;
                wd[i] = wd_e;
                // 2 ω × q̇ z = (2 ω_y q̇, −2 ω_x q̇, 0)
                let two_qd = g.add(qd, qd);
                let (a, b) = (g.mul(w_e[1], two_qd), g.mul(w_e[0], two_qd));
                vd[i] = [g.add(vd_e[0], a), g.sub(vd_e[1], b), g.add(vd_e[2], qdd)];
            }
        }
    }
    // Link forces and moments, then the backward pass.
    let mut f = vec![z3; n];
    let mut m = vec![z3; n];
    for i in 0..n {
        let inertia = &tree.joints[i + 1].inertia;
        let mass = g.constant(number(inertia.mass));
        let ms = constant_vec(g, [number(inertia.h.x), number(inertia.h.y), number(inertia.h.z)]);
        let mut jm = [[0.0; 3]; 3];
        for (r, row) in jm.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = number(inertia.i[(r, c)]);
            }
        }
        let mv = [g.mul(mass, vd[i][0]), g.mul(mass, vd[i][1]), g.mul(mass, vd[i][2])];
        let ums = u_times(g, w[i], wd[i], ms);
        f[i] = add(g, mv, ums);
        let jwd = mat_vec(g, &jm, wd[i], false);
        let jw = mat_vec(g, &jm, w[i], false);
        let gyro = cross(g, w[i], jw);
        let msv = cross(g, ms, vd[i]);
        let t = add(g, jwd, gyro);
        m[i] = add(g, t, msv);
    }
    let mut tau = vec![zero; n];
    for i in (0..n).rev() {
        let j = &tree.joints[i + 1];
        tau[i] = match j.kind {
            JointType::Revolute => m[i][2],
            JointType::Prismatic => f[i][2],
        };
        if j.parent == 0 {
            continue;
        }
        let (fi, mi) = match j.kind {
            JointType::Revolute => (rot_z(g, i, f[i], false), rot_z(g, i, m[i], false)),
            JointType::Prismatic => (f[i], m[i]),
        };
        let fl = mat_vec(g, &rot[i], fi, false);
        let ml = mat_vec(g, &rot[i], mi, false);
        let arm = cross(g, p[i], fl);
        let l = j.parent - 1;
        f[l] = add(g, f[l], fl);
        let t = add(g, m[l], ml);
        m[l] = add(g, t, arm);
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms as alg;

    /// The models the generator is checked on beyond the bundled ones: the xArm7 (general joint
    /// rotations: rpy = −1.5708, a rounded π/2), Baxter (a 19-DOF tree with prismatic fingers),
    /// the dual Panda (19 DOF, two arms) and a random 30-DOF tree with arbitrary rpy and axes.
    pub(crate) fn large_models() -> Vec<Model> {
        [
            ("xarm7.urdf", include_str!("../../tests/fixtures/robots/xarm7.urdf")),
            ("baxter.urdf", include_str!("../../tests/fixtures/robots/baxter.urdf")),
            (
                "random30.urdf",
                include_str!("../../tests/fixtures/robots/random30.urdf"),
            ),
            (
                "dual_panda.urdf",
                include_str!("../../../../models/urdf/dual_panda.urdf"),
            ),
        ]
        .iter()
        .map(|(name, text)| crate::urdf::load_urdf_str(text, name).unwrap())
        .collect()
    }

    /// The unrolled recursion, evaluated node by node (the graph's interpreter), against the
    /// numeric RNEA, CRBA, nonlinear effects and gravity on every bundled model (the Panda and a
    /// prismatic joint, SCARA's, included) and on [`large_models`], to 1e-12 relative — of the
    /// model with rotations within [`super::super::params::SNAP`] of 0 or ±1 made exact
    /// ([`snapped_rotation`]), as the generator reads it.
    #[test]
    fn unrolled_recursion_matches_the_numeric_engines() {
        let mut x: u64 = 0x9e3779b97f4a7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let bundled = crate::bundled::MODELS
            .iter()
            .map(|b| crate::bundled::load_model(b.name).unwrap());
        let models: Vec<Model> = bundled.chain(large_models()).collect();
        assert_eq!(
            models.iter().rev().take(4).map(|m| m.nv()).collect::<Vec<_>>(),
            [19, 30, 19, 7],
            "dual Panda, random tree, Baxter, xArm7"
        );
        for model in &models {
            let mut joints = model.joints().to_vec();
            for j in &mut joints {
                if let Some(exact) = snapped_rotation(&j.placement.rot) {
                    j.placement.rot = exact;
                }
            }
            let snapped = Model::new(model.name(), joints, model.bodies().to_vec(), model.gravity()).unwrap();
            let n = model.nv();
            let mut g = Dag::default();
            let tau = newton_euler(&mut g, model, true, Accel::Input, true);
            let h = newton_euler(&mut g, model, true, Accel::Zero, false);
            let grav = newton_euler(&mut g, model, false, Accel::Zero, true);
            let cols: Vec<Vec<usize>> = (0..n)
                .map(|k| newton_euler(&mut g, model, false, Accel::Unit(k), false))
                .collect();
            let mut data = crate::Data::new(&snapped);
            for _ in 0..5 {
                let q: Vec<f64> = (0..n).map(|_| next()).collect();
                let qd: Vec<f64> = (0..n).map(|_| next()).collect();
                let qdd: Vec<f64> = (0..n).map(|_| next()).collect();
                let values = g.eval_all([&q, &qd, &qdd]);
                let ev = |k: usize| values[k];
                let t = alg::rnea(&snapped, &mut data, &q, &qd, &qdd).clone();
                let m = alg::crba(&snapped, &mut data, &q).clone();
                let nle = alg::nonlinear_effects(&snapped, &mut data, &q, &qd).clone();
                let gr = alg::gravity(&snapped, &mut data, &q).clone();
                let scale = t.amax().max(m.amax()).max(nle.amax()).max(1.0);
                for i in 0..n {
                    let check = |what: &str, a: f64, b: f64| {
                        assert!((a - b).abs() < 1e-12 * scale, "{}: {what}{i}: {a} vs {b}", model.name());
                    };
                    check("tau", ev(tau[i]), t[i]);
                    check("h", ev(h[i]), nle[i] - gr[i]);
                    check("g", ev(grav[i]), gr[i]);
                    for (c, col) in cols.iter().enumerate() {
                        check(&format!("M col {c} row "), ev(col[i]), m[(i, c)]);
                    }
                }
            }
        }
    }

    /// Operations (nodes other than inputs, constants, sin, cos) that `roots` need.
    fn operations(g: &Dag, roots: &[usize]) -> usize {
        use super::super::dag::Node;
        let mut seen = vec![false; g.nodes.len()];
        let mut stack = roots.to_vec();
        let mut count = 0;
        while let Some(k) = stack.pop() {
            if std::mem::replace(&mut seen[k], true) {
                continue;
            }
            match g.nodes[k] {
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => {
                    count += 1;
                    stack.extend([a, b]);
                }
                Node::Neg(a) => {
                    count += 1;
                    stack.push(a);
                }
                _ => {}
            }
        }
        count
    }

    /// The size of τ grows linearly with the number of bodies: on serial chains of general
    /// joints (every joint rotation and axis arbitrary, every inertia full) of 10, 20 and 40
    /// revolute joints, every body past the first ten costs the same number of operations (within
    /// 2 %), the first ten no more, and that number is bounded.
    #[test]
    fn tau_grows_linearly_with_the_number_of_bodies() {
        use crate::spatial::Transform;
        use crate::{Inertia, Joint};
        use nalgebra::{Matrix3, Vector3};
        let chain = |n: usize| {
            let joints: Vec<Joint> = (0..n)
                .map(|i| {
                    let x = i as f64;
                    let placement = Transform::from_xyz_rpy([0.1, 0.02 * x, 0.3], [0.3 + 0.1 * x, -0.7, 1.1]);
                    let axis = Vector3::new(0.2, -0.5, 0.8 + 0.01 * x).normalize();
                    Joint::revolute(format!("j{i}"), i.checked_sub(1), placement, axis)
                })
                .collect();
            let tensor = Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.25, 0.03, 0.02, 0.03, 0.2);
            let bodies = vec![Inertia::new(1.5, Vector3::new(0.05, -0.02, 0.1), tensor); n];
            Model::new("chain", joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap()
        };
        let ops = |n: usize| {
            let mut g = Dag::default();
            let tau = newton_euler(&mut g, &chain(n), true, Accel::Input, true);
            operations(&g, &tau)
        };
        let (a, b, c) = (ops(10), ops(20), ops(40));
        // Per body: links 11..20, then 21..40.
        let (per10, per20) = ((b - a) as f64 / 10.0, (c - b) as f64 / 20.0);
        assert!(
            (per10 - per20).abs() <= 0.02 * per20,
            "10, 20, 40 bodies: {a}, {b}, {c} operations (per body {per10}, {per20})"
        );
        assert!(
            a as f64 <= 10.0 * per20 * 1.02,
            "the first ten bodies cost no more: {a}, {b}, {c}"
        );
        assert!(per20 <= 300.0, "at most 300 operations per body: {a}, {b}, {c}");
    }
}
