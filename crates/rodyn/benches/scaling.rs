//! How the cost per call grows with the number of joints: serial chains of n = 2, 4, 8, 16, 32
//! and 64 random links, timing the Lagrange–Euler engine (`lagrange_euler::inverse_dynamics`)
//! against the recursive algorithms `rnea`, `crba` and `aba`.
//!
//! ```sh
//! cargo bench -p rodyn --bench scaling                         # ~1 min
//! cargo run --release -p scaling-plot                          # table, exponents, bench/results/scaling.png
//! cargo bench -p rodyn --bench scaling -- 'scaling/rnea/'      # criterion filter
//! ```
//!
//! Criterion writes `target/criterion/scaling/<algorithm>/<n>/new/estimates.json`, which
//! `bench/scaling-plot` reads. For each n the four algorithms are timed one after the other,
//! so the algorithms of one n are measured close together in time (the machine is shared and
//! noisy). Times are thread CPU time per call (time descheduled by other load is not counted).
//!
//! The chains: link i hangs on link i − 1; a quarter of the joints are prismatic, the rest
//! revolute; each joint axis is a random unit vector (so no axis-aligned shortcut applies), each
//! joint frame sits at a random rotation and a 0.1–0.3 m offset in its parent's frame; masses are
//! 0.5–3 kg with the centre of mass up to 0.1 m off the frame origin and a rotated inertia tensor
//! that satisfies the triangle inequality. The model is drawn from a fixed seed per n (the chain
//! of n = 8 is not a prefix of that of n = 16), and 256 fixed random states per n are cycled
//! through (revolute q in [−π, π], prismatic q in [−0.5, 0.5] m, q̇, q̈, τ in [−2, 2]).
//!
//! `RODYN_SCALING_NS=2,4,8` chooses other n; `RODYN_SCALING_LE_MAX=32` stops timing L–E above
//! that n (default: all n; L–E here is O(n³), ~0.2 ms per call at n = 64).

mod common;

use common::thread_cpu_ns;
use criterion::{BenchmarkId, Criterion};
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{aba, crba, rnea};
use rodyn::lagrange_euler::{inverse_dynamics, LeData};
use rodyn::{Data, Inertia, Joint, JointType, Model, Transform};
use std::hint::black_box;
use std::time::Duration;

const NS: [usize; 6] = [2, 4, 8, 16, 32, 64];
const STATES: usize = 256;
const ALGORITHMS: [&str; 4] = ["lagrange_euler", "rnea", "crba", "aba"];

fn unit_vector(rng: &mut StdRng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        let norm = v.norm();
        if (0.1..=1.0).contains(&norm) {
            return v / norm;
        }
    }
}

fn rotation(rng: &mut StdRng) -> Matrix3<f64> {
    let pi = std::f64::consts::PI;
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(unit_vector(rng)), rng.gen_range(-pi..pi)).matrix()
}

/// A serial chain of `n` random links (see the module docs).
fn random_chain(n: usize) -> Model {
    let mut rng = StdRng::seed_from_u64(1000 + n as u64);
    let mut joints = Vec::with_capacity(n);
    let mut bodies = Vec::with_capacity(n);
    for i in 0..n {
        let prismatic = rng.gen_bool(0.25);
        let offset = unit_vector(&mut rng) * rng.gen_range(0.1..0.3);
        let axis = unit_vector(&mut rng);
        let placement = Transform::new(rotation(&mut rng), offset);
        let (name, parent) = (format!("j{}", i + 1), i.checked_sub(1));
        joints.push(if prismatic {
            Joint::prismatic(name, parent, placement, axis)
        } else {
            Joint::revolute(name, parent, placement, axis)
        });
        // Principal moments a, b, c with |a − b| ≤ c ≤ a + b (a physical body).
        let a: f64 = rng.gen_range(0.01..0.05);
        let b: f64 = rng.gen_range(0.01..0.05);
        let c = rng.gen_range((a - b).abs().max(0.005)..a + b);
        let r = rotation(&mut rng);
        let tensor = r * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * r.transpose();
        let com = Vector3::new(
            rng.gen_range(-0.1..0.1),
            rng.gen_range(-0.1..0.1),
            rng.gen_range(-0.1..0.1),
        );
        bodies.push(Inertia::new(rng.gen_range(0.5..3.0), com, tensor));
    }
    Model::new(format!("chain{n}"), joints, bodies, Vector3::new(0.0, 0.0, -9.81)).expect("a valid random chain")
}

/// `STATES` states of q, q̇, q̈, τ (4n values each), flat.
fn random_states(model: &Model) -> Vec<f64> {
    let n = model.nv();
    let mut rng = StdRng::seed_from_u64(1);
    let pi = std::f64::consts::PI;
    let mut s = Vec::with_capacity(STATES * 4 * n);
    for _ in 0..STATES {
        for j in model.joints() {
            s.push(match j.kind {
                JointType::Revolute => rng.gen_range(-pi..pi),
                JointType::Prismatic => rng.gen_range(-0.5..0.5),
            });
        }
        for _ in 0..3 * n {
            s.push(rng.gen_range(-2.0..2.0));
        }
    }
    s
}

/// Times `iters` calls of `call(q, qd, qdd, tau)` over the states in turn, thread CPU time.
fn timed(states: &[f64], n: usize, iters: u64, mut call: impl FnMut(&[f64], &[f64], &[f64], &[f64])) -> Duration {
    let mut rows = states.chunks_exact(4 * n).cycle();
    let t0 = thread_cpu_ns();
    for _ in 0..iters {
        let s = rows.next().expect("at least one state");
        call(&s[..n], &s[n..2 * n], &s[2 * n..3 * n], &s[3 * n..]);
    }
    Duration::from_nanos(thread_cpu_ns() - t0)
}

fn env_ns() -> Vec<usize> {
    match std::env::var("RODYN_SCALING_NS") {
        Ok(s) => s
            .split(',')
            .map(|t| {
                t.trim()
                    .parse()
                    .expect("RODYN_SCALING_NS: comma-separated positive integers")
            })
            .filter(|&n| n > 0)
            .collect(),
        Err(_) => NS.to_vec(),
    }
}

fn benches(c: &mut Criterion) {
    let le_max: usize = std::env::var("RODYN_SCALING_LE_MAX")
        .ok()
        .map(|s| s.trim().parse().expect("RODYN_SCALING_LE_MAX: a positive integer"))
        .unwrap_or(usize::MAX);
    let mut group = c.benchmark_group("scaling");
    for n in env_ns() {
        let model = random_chain(n);
        let states = random_states(&model);
        let mut data = Data::new(&model);
        let mut le = LeData::<f64>::new(&model);
        for algo in ALGORITHMS {
            if algo == "lagrange_euler" && n > le_max {
                continue;
            }
            group.bench_with_input(BenchmarkId::new(algo, n), &n, |b, &n| {
                b.iter_custom(|iters| match algo {
                    "lagrange_euler" => timed(&states, n, iters, |q, qd, qdd, _| {
                        black_box(inverse_dynamics(&mut le, q, qd, qdd));
                    }),
                    "rnea" => timed(&states, n, iters, |q, qd, qdd, _| {
                        black_box(rnea(&model, &mut data, q, qd, qdd));
                    }),
                    "crba" => timed(&states, n, iters, |q, _, _, _| {
                        black_box(crba(&model, &mut data, q));
                    }),
                    _ => timed(&states, n, iters, |q, qd, _, tau| {
                        black_box(aba(&model, &mut data, q, qd, tau));
                    }),
                })
            });
        }
    }
    group.finish();
}

fn main() {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(800))
        .sample_size(20)
        .configure_from_args();
    benches(&mut c);
    c.final_summary();
}
