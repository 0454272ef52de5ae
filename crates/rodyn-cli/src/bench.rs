//! `rodyn bench`: every algorithm timed on the same states, warm and repeated, reported as
//! the median ns per call of thread CPU time (the method of the Pinocchio anchor's bench, so
//! the two can be compared on one states file).

use crate::batch::StatesReader;
use anyhow::{bail, Result};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::algorithms as alg;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{Data, Model};
use serde_json::{json, Map, Value};
use std::hint::black_box;
use std::path::Path;

pub const ALGORITHMS: &[&str] = &[
    "rnea",
    "crba",
    "aba",
    "gravity",
    "nle",
    "coriolis",
    "cholesky",
    "lagrange_euler",
];

/// CPU time of this thread, ns.
fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own; the clock id is a constant.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return std::time::Instant::now().elapsed().as_nanos() as u64;
    }
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Flat states: per state q, qd, qdd, tau (4n values).
fn load_states(model: &Model, path: Option<&Path>) -> Result<Vec<f64>> {
    let n = model.nv();
    match path {
        Some(p) => {
            let all = StatesReader::open(p, &["q", "qd", "qdd", "tau"], n)?.read_all()?;
            if all.is_empty() {
                bail!("{}: no states", p.display());
            }
            Ok(all)
        }
        None => {
            let mut rng = StdRng::seed_from_u64(1);
            let mut all = Vec::with_capacity(1000 * 4 * n);
            for _ in 0..1000 {
                for j in model.joints() {
                    let (lo, hi) = j.limits.unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                    all.push(if hi > lo { rng.gen_range(lo..hi) } else { lo });
                }
                for _ in 0..3 * n {
                    all.push(rng.gen_range(-2.0..2.0));
                }
            }
            Ok(all)
        }
    }
}

/// Median, min and max ns per call over `reps` repetitions of `f` over all states.
fn time<F: FnMut(&[f64], &[f64], &[f64], &[f64])>(
    states: &[f64],
    n: usize,
    reps: usize,
    min_rep_ns: u64,
    mut f: F,
) -> (f64, f64, f64) {
    let count = states.len() / (4 * n);
    let mut pass = || {
        for s in states.chunks_exact(4 * n) {
            f(&s[..n], &s[n..2 * n], &s[2 * n..3 * n], &s[3 * n..]);
        }
    };
    // Warm up and calibrate the number of passes per repetition.
    let t0 = thread_cpu_ns();
    pass();
    let one = (thread_cpu_ns() - t0).max(1);
    let loops = (min_rep_ns / one).max(1);
    let mut per_call: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = thread_cpu_ns();
            for _ in 0..loops {
                pass();
            }
            (thread_cpu_ns() - t) as f64 / (loops as f64 * count as f64)
        })
        .collect();
    per_call.sort_by(|a, b| a.total_cmp(b));
    (per_call[per_call.len() / 2], per_call[0], per_call[per_call.len() - 1])
}

/// What `rodyn bench` measures.
pub struct Options {
    pub reps: usize,
    pub min_rep_ms: u64,
    pub only: Vec<String>,
    /// RNEA calls of the throughput measurement (0: none).
    pub throughput: usize,
    pub json: bool,
}

/// States per second of `calls` RNEA calls spread over a pool of `threads` threads (wall time).
fn throughput(model: &Model, states: &[f64], calls: usize, threads: usize) -> Result<f64> {
    use rayon::prelude::*;
    let n = model.nv();
    let count = states.len() / (4 * n);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let start = std::time::Instant::now();
    let sum: f64 = pool.install(|| {
        (0..calls)
            .into_par_iter()
            .with_min_len(4096)
            .map_init(
                || Data::new(model),
                |d, k| {
                    let s = &states[(k % count) * 4 * n..];
                    alg::rnea(model, d, &s[..n], &s[n..2 * n], &s[2 * n..3 * n])[0]
                },
            )
            .sum()
    });
    black_box(sum);
    Ok(calls as f64 / start.elapsed().as_secs_f64())
}

pub fn run(model: &Model, states: Option<&Path>, opts: &Options) -> Result<()> {
    let Options {
        reps,
        min_rep_ms,
        ref only,
        json,
        ..
    } = *opts;
    for o in only {
        if !ALGORITHMS.contains(&o.as_str()) {
            bail!("--only: unknown algorithm `{o}` (known: {})", ALGORITHMS.join(", "));
        }
    }
    let n = model.nv();
    let states = load_states(model, states)?;
    let count = states.len() / (4 * n);
    let mut data = Data::new(model);
    let mut led = LeData::<f64>::new(model);
    let min_rep_ns = min_rep_ms * 1_000_000;
    let mut results = Map::new();
    if !json {
        println!(
            "{}: {n} DOF, {count} states, {reps} repetitions, median ns per call (thread CPU time)",
            model.name()
        );
    }
    for &name in ALGORITHMS {
        if !only.is_empty() && !only.iter().any(|o| o == name) {
            continue;
        }
        let d = &mut data;
        let (median, min, max) = match name {
            "rnea" => time(&states, n, reps, min_rep_ns, |q, qd, qdd, _| {
                black_box(alg::rnea(model, d, q, qd, qdd));
            }),
            "crba" => time(&states, n, reps, min_rep_ns, |q, _, _, _| {
                black_box(alg::crba(model, d, q));
            }),
            "aba" => time(&states, n, reps, min_rep_ns, |q, qd, _, tau| {
                black_box(alg::aba(model, d, q, qd, tau));
            }),
            "gravity" => time(&states, n, reps, min_rep_ns, |q, _, _, _| {
                black_box(alg::gravity(model, d, q));
            }),
            "nle" => time(&states, n, reps, min_rep_ns, |q, qd, _, _| {
                black_box(alg::nonlinear_effects(model, d, q, qd));
            }),
            "coriolis" => time(&states, n, reps, min_rep_ns, |q, qd, _, _| {
                black_box(alg::coriolis_matrix(model, d, q, qd));
            }),
            "cholesky" => time(&states, n, reps, min_rep_ns, |q, qd, _, tau| {
                black_box(alg::forward_dynamics_cholesky(model, d, q, qd, tau));
            }),
            _ => time(&states, n, reps, min_rep_ns, |q, qd, qdd, _| {
                black_box(le::inverse_dynamics(&mut led, q, qd, qdd));
            }),
        };
        if !json {
            println!("  {name:<15} {median:>10.1} ns   (min {min:.1}, max {max:.1})");
        }
        results.insert(
            name.to_string(),
            json!({"median_ns": median, "min_ns": min, "max_ns": max}),
        );
    }
    if opts.throughput > 0 {
        let cores = std::thread::available_parallelism().map(|c| c.get()).unwrap_or(1);
        let mut by_threads = Map::new();
        let one = throughput(model, &states, opts.throughput, 1)?;
        by_threads.insert("1".into(), Value::from(one));
        if !json {
            println!("throughput, {} RNEA calls in memory (wall time):", opts.throughput);
            println!("  1 thread   {one:>14.0} states/s");
        }
        if cores > 1 {
            let all = throughput(model, &states, opts.throughput, cores)?;
            by_threads.insert(cores.to_string(), Value::from(all));
            if !json {
                println!("  {cores} threads  {all:>14.0} states/s   (speed-up {:.2})", all / one);
            }
        }
        results.insert(
            "throughput".into(),
            json!({"algorithm": "rnea", "calls": opts.throughput, "states_per_s": by_threads}),
        );
    }
    if json {
        results.insert("model".into(), Value::from(model.name()));
        results.insert("dof".into(), Value::from(n));
        results.insert("states".into(), Value::from(count));
        println!("{}", serde_json::to_string_pretty(&Value::Object(results))?);
    }
    Ok(())
}
