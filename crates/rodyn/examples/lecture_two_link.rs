//! The lecture's two-link planar arm, term by term: the Lagrange–Euler engine's D (inertia),
//! h (Coriolis and centrifugal, with the individual h_icd) and C (gravity) terms and τ, next to
//! the lecture's closed form for the same arm (NPTEL Robotics, week 5; errata of
//! `shared/lecture/README.md` applied).
//!
//! ```sh
//! cargo run -p rodyn --example lecture_two_link
//! cargo run -p rodyn --example lecture_two_link -- 0.3 -0.5 1 0.5 0.1 0.2   # q1 q2 q̇1 q̇2 q̈1 q̈2
//! ```

use rodyn::bundled::load_model;
use rodyn::lagrange_euler::{self as le, LeData};
use std::process::ExitCode;

/// The arm of `models/two-link.toml`: masses (kg), lengths (m), cylinder radius (m), g (m/s²).
const M1: f64 = 2.0;
const M2: f64 = 1.2;
const L1: f64 = 1.0;
const L2: f64 = 0.7;
const R: f64 = 0.05;
const G: f64 = 9.81;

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
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>().map_err(|e| format!("argument `{a}`: {e}")))
        .collect::<Result<_, _>>()?;
    let s = match args.len() {
        0 => [0.3, -0.5, 1.0, 0.5, 0.1, 0.2],
        6 => [args[0], args[1], args[2], args[3], args[4], args[5]],
        k => return Err(format!("expected 6 numbers (q1 q2 q̇1 q̇2 q̈1 q̈2), got {k}")),
    };
    let (q, qd, qdd) = ([s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);

    let model = load_model("two-link").map_err(|e| e.to_string())?;
    let masses: Vec<f64> = model.bodies().iter().map(|b| b.mass).collect();
    if masses != [M1, M2] {
        return Err(format!(
            "models/two-link.toml has masses {masses:?} kg, this example assumes [{M1}, {M2}]"
        ));
    }

    let mut led = LeData::<f64>::new(&model);
    let tau = le::inverse_dynamics(&mut led, &q, &qd, &qdd).clone();
    let closed = ClosedForm::new(q, qd, qdd);

    println!("two-link arm: m = ({M1}, {M2}) kg, l = ({L1}, {L2}) m, cylinders of radius {R} m, g = {G} m/s²");
    println!("state: q = {q:?} rad, q̇ = {qd:?} rad/s, q̈ = {qdd:?} rad/s²\n");
    println!(
        "{:<10} {:>16} {:>16} {:>10}",
        "term", "Lagrange–Euler", "closed form", "|diff|"
    );
    let mut worst = 0.0f64;
    let mut row = |name: String, engine: f64, formula: f64| {
        let diff = (engine - formula).abs();
        let rel = diff / (1.0 + formula.abs());
        if rel.is_nan() || rel > worst {
            worst = rel; // a NaN stays, and fails the check below
        }
        println!("{name:<10} {engine:>16.10} {formula:>16.10} {diff:>10.1e}");
    };
    for i in 0..2 {
        for c in 0..2 {
            row(format!("D{}{}", i + 1, c + 1), led.d[(i, c)], closed.d[i][c]);
        }
    }
    for i in 0..2 {
        for c in 0..2 {
            for d in 0..2 {
                row(
                    format!("h{}{}{}", i + 1, c + 1, d + 1),
                    led.h_icd(i, c, d),
                    closed.h[i][c][d],
                );
            }
        }
    }
    for i in 0..2 {
        row(format!("h{}", i + 1), led.h[i], closed.h_vec[i]);
    }
    for i in 0..2 {
        row(format!("C{}", i + 1), led.c[i], closed.c[i]);
    }
    for i in 0..2 {
        row(format!("τ{}", i + 1), tau[i], closed.tau[i]);
    }
    println!("\nunits: D in kg·m², h_icd in kg·m², h and C and τ in N·m");
    println!("worst relative difference: {worst:.1e}");
    if worst.is_nan() || worst > 1e-12 {
        return Err("the engine and the closed form disagree".to_string());
    }
    Ok(())
}

/// The lecture's closed form of the two-link arm (Case 2: cylindrical links of radius R).
struct ClosedForm {
    d: [[f64; 2]; 2],
    /// h[i][c][d] = h_icd.
    h: [[[f64; 2]; 2]; 2],
    /// h_i = Σ_c Σ_d h_icd q̇_c q̇_d.
    h_vec: [f64; 2],
    c: [f64; 2],
    tau: [f64; 2],
}

impl ClosedForm {
    fn new(q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> ClosedForm {
        let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
        let d11 = (M1 / 3.0 + M2) * L1 * L1 + M2 * L2 * L2 / 3.0 + M2 * L1 * L2 * c2 + (M1 + M2) * R * R / 4.0;
        let d12 = M2 * L2 * L2 / 3.0 + M2 * R * R / 4.0 + M2 * L1 * L2 * c2 / 2.0;
        let d22 = M2 * L2 * L2 / 3.0 + M2 * R * R / 4.0;
        let k = 0.5 * M2 * L1 * L2 * s2;
        let mut h = [[[0.0; 2]; 2]; 2];
        h[0][0][1] = -k; // h112
        h[0][1][0] = -k; // h121
        h[0][1][1] = -k; // h122
        h[1][0][0] = k; // h211
        let h_vec = [-2.0 * k * qd[0] * qd[1] - k * qd[1] * qd[1], k * qd[0] * qd[0]];
        let c = [
            (M1 / 2.0 + M2) * G * L1 * c1 + 0.5 * M2 * G * L2 * c12,
            0.5 * M2 * G * L2 * c12,
        ];
        let d = [[d11, d12], [d12, d22]];
        let tau = [
            d11 * qdd[0] + d12 * qdd[1] + h_vec[0] + c[0],
            d12 * qdd[0] + d22 * qdd[1] + h_vec[1] + c[1],
        ];
        ClosedForm { d, h, h_vec, c, tau }
    }
}
