//! A batch over many random states with one reusable [`Data`]: inverse dynamics (RNEA) of every
//! state, then forward dynamics (ABA) of the torques found, reporting states per second and the
//! worst round-trip error |ABA(RNEA(q̈)) − q̈|. After `Data::new`, no call allocates.
//!
//! ```sh
//! cargo run --release -p rodyn --example batch                    # UR5, 10 000 states
//! cargo run --release -p rodyn --example batch -- panda 1000000
//! ```
//! (Without `--release` it works too, some 20–50 times slower.)

use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::{algorithms as alg, bundled::load_model, Data};
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let spec = args.next().unwrap_or_else(|| "ur5".to_string());
    let count: usize = match args.next() {
        Some(a) => a.parse().map_err(|e| format!("number of states `{a}`: {e}"))?,
        None => 10_000,
    };
    if count == 0 {
        return Err("the number of states must be at least 1".to_string());
    }
    let model = load_model(&spec).map_err(|e| e.to_string())?;
    let n = model.nv();

    // The states, one row of n values each, drawn inside the joint limits (or ±π / ±0.1 m).
    let mut rng = StdRng::seed_from_u64(1);
    let ranges: Vec<(f64, f64)> = model
        .joints()
        .iter()
        .map(|j| match (j.limits, j.kind) {
            (Some((lo, hi)), _) if lo.is_finite() && hi.is_finite() && lo < hi => (lo, hi),
            (_, rodyn::JointType::Revolute) => (-std::f64::consts::PI, std::f64::consts::PI),
            (_, rodyn::JointType::Prismatic) => (-0.1, 0.1),
        })
        .collect();
    let mut draw = |scale: f64, limited: bool| -> Vec<f64> {
        (0..count * n)
            .map(|k| {
                let (lo, hi) = if limited { ranges[k % n] } else { (-scale, scale) };
                rng.gen_range(lo..hi)
            })
            .collect()
    };
    let q = draw(0.0, true);
    let qd = draw(1.0, false);
    let qdd = draw(1.0, false);
    let mut tau = vec![0.0; count * n];

    let mut data = Data::new(&model); // one workspace for the whole batch
    let start = Instant::now();
    for s in 0..count {
        let r = s * n..(s + 1) * n;
        let t = alg::rnea(&model, &mut data, &q[r.clone()], &qd[r.clone()], &qdd[r.clone()]);
        tau[r].copy_from_slice(t.as_slice());
    }
    let rnea_time = start.elapsed();

    let start = Instant::now();
    let mut worst = 0.0f64;
    for s in 0..count {
        let r = s * n..(s + 1) * n;
        let a = alg::aba(&model, &mut data, &q[r.clone()], &qd[r.clone()], &tau[r.clone()]);
        for (x, want) in a.iter().zip(&qdd[r]) {
            let e = (x - want).abs() / (1.0 + want.abs());
            if e.is_nan() || e > worst {
                worst = e; // a NaN stays, and fails the check below
            }
        }
    }
    let aba_time = start.elapsed();

    let rate = |d: std::time::Duration| count as f64 / d.as_secs_f64();
    println!("model `{}` ({n} joints), {count} random states, one Data", model.name());
    println!(
        "RNEA τ(q, q̇, q̈):  {:>10.0} states/s ({:.0} ns per state)",
        rate(rnea_time),
        rnea_time.as_nanos() as f64 / count as f64
    );
    println!(
        "ABA  q̈(q, q̇, τ):  {:>10.0} states/s ({:.0} ns per state)",
        rate(aba_time),
        aba_time.as_nanos() as f64 / count as f64
    );
    println!("worst |ABA(RNEA(q̈)) − q̈| / (1 + |q̈|) over the batch: {worst:.1e}");
    if worst.is_nan() || worst > 1e-8 {
        return Err("forward dynamics does not invert inverse dynamics on this batch".to_string());
    }
    Ok(())
}
