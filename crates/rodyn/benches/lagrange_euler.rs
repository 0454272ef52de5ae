//! Criterion timings of the Lagrange–Euler engine, `lagrange_euler::inverse_dynamics`, per call,
//! on bundled models: two-link (2 DOF), ur5 (6), kinova (6) and panda (9, a tree).
//!
//! ```sh
//! cargo bench -p rodyn --bench lagrange_euler               # all models
//! cargo bench -p rodyn --bench lagrange_euler -- /panda     # criterion filter
//! ```
//!
//! Each model is timed over 1000 fixed random states (seed 1; q uniform within the joint limits,
//! else in [−π, π]; q̇, q̈ in [−2, 2]), each timed call taking the next state in turn. RNEA
//! (`algorithms::rnea`, same τ) is timed right after L–E on the same states, so the two ids of a
//! model (`lagrange_euler/lagrange_euler/<model>`, `lagrange_euler/rnea/<model>`) form a ratio measured in one run. Times are
//! thread CPU time (time the thread is descheduled by other load is not counted), as in the
//! `dynamics` bench and the Pinocchio anchor.

mod common;

use common::thread_cpu_ns;
use criterion::{BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rodyn::lagrange_euler::{inverse_dynamics, LeData};
use rodyn::{Data, Model};
use std::hint::black_box;
use std::time::Duration;

const MODELS: [&str; 4] = ["two-link", "ur5", "kinova", "panda"];
const STATES: usize = 1000;

/// `STATES` states, each q, q̇, q̈ (3n values), flat.
fn random_states(model: &Model) -> Vec<f64> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let pi = std::f64::consts::PI;
    let mut s = Vec::with_capacity(STATES * 3 * model.nv());
    for _ in 0..STATES {
        for j in model.joints() {
            let (lo, hi) = j.limits.filter(|(lo, hi)| hi > lo).unwrap_or((-pi, pi));
            s.push(rng.gen_range(lo..hi));
        }
        for _ in 0..2 * model.nv() {
            s.push(rng.gen_range(-2.0..2.0));
        }
    }
    s
}

/// Times `call(state)` over the states in turn, `iters` calls, thread CPU time.
fn timed(states: &[f64], n: usize, iters: u64, mut call: impl FnMut(&[f64], &[f64], &[f64])) -> Duration {
    let mut rows = states.chunks_exact(3 * n).cycle();
    let t0 = thread_cpu_ns();
    for _ in 0..iters {
        let s = rows.next().expect("at least one state");
        call(&s[..n], &s[n..2 * n], &s[2 * n..]);
    }
    Duration::from_nanos(thread_cpu_ns() - t0)
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("lagrange_euler");
    for name in MODELS {
        let model = rodyn::bundled::load_model(name).expect("bundled model");
        let n = model.nv();
        let states = random_states(&model);
        let mut le = LeData::<f64>::new(&model);
        let mut data = Data::new(&model);
        group.bench_function(BenchmarkId::new("lagrange_euler", name), |b| {
            b.iter_custom(|iters| {
                timed(&states, n, iters, |q, qd, qdd| {
                    black_box(inverse_dynamics(&mut le, q, qd, qdd));
                })
            })
        });
        group.bench_function(BenchmarkId::new("rnea", name), |b| {
            b.iter_custom(|iters| {
                timed(&states, n, iters, |q, qd, qdd| {
                    black_box(rodyn::algorithms::rnea(&model, &mut data, q, qd, qdd));
                })
            })
        });
    }
    group.finish();
}

fn main() {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(50)
        .configure_from_args();
    benches(&mut c);
    c.final_summary();
}
