//! `rodyn bench`: every algorithm timed on the same states, warm and repeated, reported as
//! the median ns per call of thread CPU time (the method of the Pinocchio anchor's bench, so
//! the two can be compared on one states file).

use crate::args::ModelArgs;
use crate::batch::StatesReader;
use crate::clock::Clock;
use crate::load::load;
use crate::output::print_json;
use crate::text::clean;
use anyhow::{bail, Context, Result};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::algorithms as alg;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{Data, Model};
use serde_json::{json, Map, Value};
use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};

/// An algorithm that `rodyn bench` times.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Algorithm {
    /// Inverse dynamics, recursive Newton–Euler
    Rnea,
    /// Mass matrix, composite rigid bodies
    Crba,
    /// Forward dynamics, articulated bodies
    Aba,
    /// Gravity torques g(q)
    Gravity,
    /// Nonlinear effects C(q, q̇) q̇ + g(q)
    Nle,
    /// Coriolis matrix C(q, q̇)
    Coriolis,
    /// Forward dynamics by CRBA and Cholesky
    Cholesky,
    /// Inverse dynamics, the lecture's Lagrange–Euler engine
    #[value(alias = "lagrange_euler")]
    LagrangeEuler,
    /// World poses of all bodies and frames (forward kinematics)
    Kinematics,
    /// The Jacobian of the model's last frame, from q (world-aligned)
    Jacobian,
    /// Inverse mass matrix M(q)⁻¹
    Minv,
    /// Analytical derivatives of inverse dynamics, ∂τ/∂q and ∂τ/∂q̇
    #[value(alias = "rnea_derivatives")]
    RneaDerivatives,
    /// Analytical derivatives of forward dynamics, ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹
    #[value(alias = "aba_derivatives")]
    AbaDerivatives,
    /// Joint-torque regressor Y(q, q̇, q̈) (τ = Y π)
    Regressor,
}

impl Algorithm {
    /// Every algorithm, in the order of the report.
    pub const ALL: [Algorithm; 14] = [
        Algorithm::Rnea,
        Algorithm::Crba,
        Algorithm::Aba,
        Algorithm::Gravity,
        Algorithm::Nle,
        Algorithm::Coriolis,
        Algorithm::Cholesky,
        Algorithm::LagrangeEuler,
        Algorithm::Kinematics,
        Algorithm::Jacobian,
        Algorithm::Minv,
        Algorithm::RneaDerivatives,
        Algorithm::AbaDerivatives,
        Algorithm::Regressor,
    ];

    /// The name in the report and the JSON key.
    pub fn key(self) -> &'static str {
        match self {
            Algorithm::Rnea => "rnea",
            Algorithm::Crba => "crba",
            Algorithm::Aba => "aba",
            Algorithm::Gravity => "gravity",
            Algorithm::Nle => "nle",
            Algorithm::Coriolis => "coriolis",
            Algorithm::Cholesky => "cholesky",
            Algorithm::LagrangeEuler => "lagrange_euler",
            Algorithm::Kinematics => "kinematics",
            Algorithm::Jacobian => "jacobian",
            Algorithm::Minv => "minv",
            Algorithm::RneaDerivatives => "rnea_derivatives",
            Algorithm::AbaDerivatives => "aba_derivatives",
            Algorithm::Regressor => "regressor",
        }
    }
}

/// Limits beyond this (rad or m) count as no limit when sampling states.
const UNLIMITED: f64 = 1e6;

/// The interval random positions of a joint are drawn from: its limits where they are
/// finite and of ordinary size (|x| ≤ 1e6), a window of 2π from the one usable side, ±π
/// with none.
pub fn sample_window(limits: Option<(f64, f64)>) -> (f64, f64) {
    use std::f64::consts::PI;
    let usable = |x: f64| x.is_finite() && x.abs() <= UNLIMITED;
    let (lo, hi) = limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    match (usable(lo), usable(hi)) {
        (true, true) if hi >= lo => (lo, hi),
        (true, false) => (lo, lo + 2.0 * PI),
        (false, true) => (hi - 2.0 * PI, hi),
        _ => (-PI, PI),
    }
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
            let windows: Vec<(f64, f64)> = model.joints().iter().map(|j| sample_window(j.limits)).collect();
            let mut all = Vec::with_capacity(1000 * 4 * n);
            for _ in 0..1000 {
                for &(lo, hi) in &windows {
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

/// Median, min and max ns per call over `reps` (≥ 1) repetitions of `f` over all states.
fn time<F: FnMut(&[f64], &[f64], &[f64], &[f64])>(
    clock: &Clock,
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
    let t0 = clock.now_ns();
    pass();
    let one = clock.now_ns().saturating_sub(t0).max(1);
    let loops = (min_rep_ns / one).max(1);
    let mut per_call: Vec<f64> = (0..reps)
        .map(|_| {
            let t = clock.now_ns();
            for _ in 0..loops {
                pass();
            }
            clock.now_ns().saturating_sub(t) as f64 / (loops as f64 * count as f64)
        })
        .collect();
    per_call.sort_by(|a, b| a.total_cmp(b));
    (per_call[per_call.len() / 2], per_call[0], per_call[per_call.len() - 1])
}

/// What `rodyn bench` measures.
struct Options {
    /// Repetitions (≥ 1); the median is reported.
    pub reps: usize,
    /// Minimum time of one repetition, ms.
    pub min_rep_ms: u64,
    /// Only these algorithms (all when empty).
    pub only: Vec<Algorithm>,
    /// RNEA calls of the throughput measurement (0: none).
    pub throughput: usize,
    /// One JSON object instead of text.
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

/// The context of an error writing the report.
const OUT: &str = "writing to stdout";

/// The arguments of `rodyn bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    #[command(flatten)]
    m: ModelArgs,
    /// States CSV (q, qd, qdd, tau columns); default: 1000 random states
    #[arg(long, value_name = "IN.csv")]
    states: Option<PathBuf>,
    /// Repetitions, 1 to 1000000 (the median is reported)
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    reps: u32,
    /// Minimum CPU time of one repetition, ms, 0 to 600000 (10 minutes)
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(0..=600_000))]
    min_rep_ms: u64,
    /// Only these algorithms (comma-separated)
    #[arg(long, value_enum, value_delimiter = ',')]
    only: Vec<Algorithm>,
    /// Also measure batch throughput: this many RNEA calls (cycling over the states), in
    /// memory, on 1 thread and on every core (rayon); states per second of wall time;
    /// 0 (none) to 10^12
    #[arg(long, value_name = "CALLS", default_value_t = 0,
          value_parser = clap::value_parser!(u64).range(0..=1_000_000_000_000))]
    throughput: u64,
}

/// Runs `rodyn bench`, writing the report to `w`.
pub fn run(w: &mut dyn Write, a: BenchArgs) -> Result<()> {
    let model = load(&a.m)?;
    let opts = Options {
        reps: a.reps as usize,
        min_rep_ms: a.min_rep_ms,
        only: a.only,
        throughput: usize::try_from(a.throughput).context("--throughput: too large for this machine")?,
        json: a.m.json,
    };
    bench(w, &model, a.states.as_deref(), &opts).with_context(|| format!("bench {}", a.m.model))
}

/// Times the algorithms of `opts` on `model` and writes the report to `w` (stdout).
fn bench(w: &mut dyn Write, model: &Model, states: Option<&Path>, opts: &Options) -> Result<()> {
    let Options {
        reps,
        min_rep_ms,
        ref only,
        json,
        ..
    } = *opts;
    let n = model.nv();
    if n == 0 {
        bail!(
            "{} has no joints (0 degrees of freedom): there is nothing to time",
            clean(model.name())
        );
    }
    let states = load_states(model, states)?;
    let count = states.len() / (4 * n);
    let clock = Clock::detect();
    let min_rep_ns = min_rep_ms.saturating_mul(1_000_000);
    let mut results = Map::new();
    if !json {
        writeln!(
            w,
            "{}: {n} DOF, {count} states, {reps} repetitions, median ns per call ({})",
            clean(model.name()),
            clock.describe()
        )
        .context(OUT)?;
    }
    let mut data = Data::new(model);
    let needs_le = only.is_empty() || only.contains(&Algorithm::LagrangeEuler);
    let mut led = needs_le.then(|| LeData::<f64>::new(model));
    let mut kd = rodyn::kinematics::KinematicsData::new(model);
    // The frame of `jacobian`: the model's last (UR5 `tool0`).
    let last_frame = model.frames().len().checked_sub(1);
    for algo in Algorithm::ALL {
        if !only.is_empty() && !only.contains(&algo) {
            continue;
        }
        let d = &mut data;
        // A macro, not a closure over `time`: each algorithm keeps its own inlined call.
        macro_rules! t {
            ($f:expr) => {
                time(&clock, &states, n, reps, min_rep_ns, $f)
            };
        }
        let (median, min, max) = match algo {
            Algorithm::Rnea => t!(|q, qd, qdd, _| {
                black_box(alg::rnea(model, d, q, qd, qdd));
            }),
            Algorithm::Crba => t!(|q, _, _, _| {
                black_box(alg::crba(model, d, q));
            }),
            Algorithm::Aba => t!(|q, qd, _, tau| {
                black_box(alg::aba(model, d, q, qd, tau));
            }),
            Algorithm::Gravity => t!(|q, _, _, _| {
                black_box(alg::gravity(model, d, q));
            }),
            Algorithm::Nle => t!(|q, qd, _, _| {
                black_box(alg::nonlinear_effects(model, d, q, qd));
            }),
            Algorithm::Coriolis => t!(|q, qd, _, _| {
                black_box(alg::coriolis_matrix(model, d, q, qd));
            }),
            Algorithm::Cholesky => t!(|q, qd, _, tau| {
                black_box(alg::forward_dynamics_cholesky(model, d, q, qd, tau));
            }),
            Algorithm::Regressor => t!(|q, qd, qdd, _| {
                black_box(alg::regressor(model, d, q, qd, qdd));
            }),
            Algorithm::LagrangeEuler => {
                let led = led.as_mut().expect("built when Lagrange–Euler is timed");
                t!(|q, qd, qdd, _| {
                    black_box(le::inverse_dynamics(led, q, qd, qdd));
                })
            }
            Algorithm::Kinematics => t!(|q, _, _, _| {
                black_box(rodyn::kinematics::forward_kinematics(model, &mut kd, q));
            }),
            Algorithm::Jacobian => {
                let Some(f) = last_frame else { continue };
                let wa = rodyn::kinematics::FrameConvention::WorldAligned;
                t!(|q, _, _, _| {
                    black_box(rodyn::kinematics::frame_jacobian(model, &mut kd, q, f, wa));
                })
            }
            Algorithm::Minv => t!(|q, _, _, _| {
                black_box(alg::mass_matrix_inverse(model, d, q));
            }),
            Algorithm::RneaDerivatives => t!(|q, qd, qdd, _| {
                black_box(alg::rnea_derivatives(model, d, q, qd, qdd));
            }),
            Algorithm::AbaDerivatives => t!(|q, qd, _, tau| {
                black_box(alg::aba_derivatives(model, d, q, qd, tau));
            }),
        };
        let name = algo.key();
        if !json {
            writeln!(w, "  {name:<15} {median:>10.1} ns   (min {min:.1}, max {max:.1})").context(OUT)?;
            w.flush().context(OUT)?;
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
            writeln!(w, "throughput, {} RNEA calls in memory (wall time):", opts.throughput).context(OUT)?;
            writeln!(w, "  1 thread   {one:>14.0} states/s").context(OUT)?;
        }
        if cores > 1 {
            let all = throughput(model, &states, opts.throughput, cores)?;
            by_threads.insert(cores.to_string(), Value::from(all));
            if !json {
                writeln!(
                    w,
                    "  {cores} threads  {all:>14.0} states/s   (speed-up {:.2})",
                    all / one
                )
                .context(OUT)?;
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
        results.insert("clock".into(), Value::from(clock.key()));
        print_json(w, &Value::Object(results)).context(OUT)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::sample_window;
    use std::f64::consts::PI;

    #[test]
    fn sample_windows_are_finite_and_inside_the_limits() {
        assert_eq!(sample_window(Some((-1.0, 2.0))), (-1.0, 2.0));
        assert_eq!(sample_window(None), (-PI, PI));
        assert_eq!(sample_window(Some((f64::NEG_INFINITY, 0.5))), (0.5 - 2.0 * PI, 0.5));
        assert_eq!(sample_window(Some((0.1, f64::INFINITY))), (0.1, 0.1 + 2.0 * PI));
        assert_eq!(sample_window(Some((-1e308, 1e308))), (-PI, PI));
        assert_eq!(sample_window(Some((f64::MIN, f64::MAX))), (-PI, PI));
        assert_eq!(sample_window(Some((0.0, 0.0))), (0.0, 0.0));
    }
}
