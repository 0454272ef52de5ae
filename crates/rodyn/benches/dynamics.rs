//! Timings of the Featherstone algorithms on the lecture's two-link arm and the bundled URDF
//! robots (ur5_robot, panda, kinova).
//!
//! ```sh
//! cargo bench -p rodyn --bench dynamics                 # criterion, ns per call
//! cargo bench -p rodyn --bench dynamics -- rnea/ur5     # criterion filter
//! RODYN_BENCH_ANCHOR=1 cargo bench -p rodyn --bench dynamics   # Pinocchio-anchor protocol
//! ```
//!
//! States: `RODYN_BENCH_STATES_DIR=<dir>` reads `<dir>/<robot>.csv` (the columns
//! `q1..qn, qd1..qdn, qdd1..qddn, tau1..taun` of `oracle.sh random-states`, e.g. the very file
//! `../shared/anchors/bench.sh` uses), otherwise 1000 random states drawn here (q in [−π, π],
//! q̇, q̈, τ in [−2, 2]). Each timed call takes the next state in turn.
//!
//! With `RODYN_BENCH_ANCHOR=1` the bench skips criterion and follows `bench_pin.cpp`'s protocol
//! for a like-for-like comparison with Pinocchio: a repetition loops over all states for at
//! least `MIN_REP_MS` (50) ms of **thread CPU time**, `REPS` (10) repetitions, the median ns per
//! call is printed (`RODYN_BENCH_ROBOTS=ur5_robot,panda` to choose the robots).

mod common;

use common::thread_cpu_ns;
use criterion::{criterion_group, Criterion};
use rand::{Rng, SeedableRng};
use rodyn::algorithms::{
    aba, coriolis_matrix, crba, forward_dynamics_cholesky, gravity, kinetic_energy, mass_matrix_inverse,
    nonlinear_effects, rnea,
};
use rodyn::{Data, Model};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// URDF stems of `crates/rodyn/models/urdf/`, or bundled model names (the DH `two-link`).
const ROBOTS: [&str; 4] = ["two-link", "ur5_robot", "panda", "kinova"];

struct States {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn urdf_path(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/urdf")
        .join(format!("{robot}.urdf"))
}

fn read_states(path: &Path, n: usize) -> States {
    let mut rd = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    let cols = |p: &str| -> Vec<usize> {
        (1..=n)
            .map(|i| {
                let name = format!("{p}{i}");
                header
                    .iter()
                    .position(|h| *h == name)
                    .unwrap_or_else(|| panic!("{}: no {name}", path.display()))
            })
            .collect()
    };
    let (cq, cv, ca, ct) = (cols("q"), cols("qd"), cols("qdd"), cols("tau"));
    let mut s = States {
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
    };
    for rec in rd.records() {
        let r: Vec<f64> = rec.unwrap().iter().map(|x| x.parse().unwrap()).collect();
        s.q.push(cq.iter().map(|&c| r[c]).collect());
        s.qd.push(cv.iter().map(|&c| r[c]).collect());
        s.qdd.push(ca.iter().map(|&c| r[c]).collect());
        s.tau.push(ct.iter().map(|&c| r[c]).collect());
    }
    s
}

fn random_states(n: usize, count: usize) -> States {
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut draw = |lo: f64, hi: f64| -> Vec<Vec<f64>> {
        (0..count)
            .map(|_| (0..n).map(|_| rng.gen_range(lo..hi)).collect())
            .collect()
    };
    let pi = std::f64::consts::PI;
    States {
        q: draw(-pi, pi),
        qd: draw(-2.0, 2.0),
        qdd: draw(-2.0, 2.0),
        tau: draw(-2.0, 2.0),
    }
}

fn load(robot: &str) -> (Model, States) {
    let model = match rodyn::bundled::bundled(robot) {
        Some(m) => m.expect("loading the bundled model"),
        None => rodyn::urdf::load_urdf_file(&urdf_path(robot)).expect("loading the URDF"),
    };
    let states = match std::env::var_os("RODYN_BENCH_STATES_DIR") {
        Some(dir) => read_states(&Path::new(&dir).join(format!("{robot}.csv")), model.nv()),
        None => random_states(model.nv(), 1000),
    };
    (model, states)
}

type Call = fn(&Model, &mut Data, &States, usize);

const ALGOS: [(&str, Call); 10] = [
    ("rnea", |m, d, s, k| {
        black_box(rnea(m, d, &s.q[k], &s.qd[k], &s.qdd[k]));
    }),
    ("crba", |m, d, s, k| {
        black_box(crba(m, d, &s.q[k]));
    }),
    ("aba", |m, d, s, k| {
        black_box(aba(m, d, &s.q[k], &s.qd[k], &s.tau[k]));
    }),
    ("gravity", |m, d, s, k| {
        black_box(gravity(m, d, &s.q[k]));
    }),
    ("nle", |m, d, s, k| {
        black_box(nonlinear_effects(m, d, &s.q[k], &s.qd[k]));
    }),
    ("coriolis", |m, d, s, k| {
        black_box(coriolis_matrix(m, d, &s.q[k], &s.qd[k]));
    }),
    ("fd_cholesky", |m, d, s, k| {
        black_box(forward_dynamics_cholesky(m, d, &s.q[k], &s.qd[k], &s.tau[k]));
    }),
    ("minv", |m, d, s, k| {
        black_box(mass_matrix_inverse(m, d, &s.q[k]));
    }),
    ("kinetic", |m, d, s, k| {
        black_box(kinetic_energy(m, d, &s.q[k], &s.qd[k]));
    }),
    ("fk_potential", |m, d, s, k| {
        black_box(rodyn::algorithms::potential_energy(m, d, &s.q[k]));
    }),
];

fn robots() -> Vec<String> {
    match std::env::var("RODYN_BENCH_ROBOTS") {
        Ok(s) => s.split(',').map(str::to_string).collect(),
        Err(_) => ROBOTS.iter().map(|s| s.to_string()).collect(),
    }
}

fn criterion_benches(c: &mut Criterion) {
    for robot in robots() {
        let (model, states) = load(&robot);
        let mut data = Data::new(&model);
        let count = states.q.len();
        for (name, call) in ALGOS {
            c.bench_function(&format!("{name}/{robot}"), |b| {
                b.iter_custom(|iters| {
                    let t0 = thread_cpu_ns();
                    let mut k = 0;
                    for _ in 0..iters {
                        call(&model, &mut data, &states, k);
                        k += 1;
                        if k == count {
                            k = 0;
                        }
                    }
                    Duration::from_nanos(thread_cpu_ns() - t0)
                })
            });
        }
    }
}

/// `bench_pin.cpp`'s protocol: median over `reps` of ns per call, thread CPU time.
fn anchor() {
    let reps: usize = std::env::var("REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(10);
    let min_rep_ms: f64 = std::env::var("MIN_REP_MS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(50.0);
    let only = std::env::var("RODYN_BENCH_ONLY").ok();
    for robot in robots() {
        let (model, states) = load(&robot);
        let mut data = Data::new(&model);
        let count = states.q.len();
        println!("# rodyn model={robot} nv={} states={count} reps={reps}", model.nv());
        println!("{:<13} {:>10} {:>10} {:>10}", "algo", "median_ns", "min_ns", "max_ns");
        for (name, call) in ALGOS {
            if only.as_deref().is_some_and(|o| !o.split(',').any(|x| x == name)) {
                continue;
            }
            let mut run = |loops: u64| -> f64 {
                let t0 = thread_cpu_ns();
                for _ in 0..loops {
                    for k in 0..count {
                        call(&model, &mut data, &states, k);
                    }
                }
                (thread_cpu_ns() - t0) as f64
            };
            run(1);
            let mut loops = 1u64;
            loop {
                let t = run(loops);
                if t >= min_rep_ms * 1e6 {
                    break;
                }
                loops = (loops * 2).max((loops as f64 * min_rep_ms * 1e6 / t.max(1.0) * 1.1).ceil() as u64);
            }
            let mut ns: Vec<f64> = (0..reps).map(|_| run(loops) / (loops as f64 * count as f64)).collect();
            ns.sort_by(f64::total_cmp);
            let med = if reps % 2 == 1 {
                ns[reps / 2]
            } else {
                0.5 * (ns[reps / 2 - 1] + ns[reps / 2])
            };
            println!("{name:<13} {med:>10.1} {:>10.1} {:>10.1}", ns[0], ns[reps - 1]);
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1));
    targets = criterion_benches
}

fn main() {
    if std::env::var_os("RODYN_BENCH_ANCHOR").is_some() {
        anchor();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
