//! Load a robot and compute its inverse dynamics τ (RNEA), mass matrix M (CRBA) and forward
//! dynamics q̈ (ABA), then check that they agree: ABA applied to τ gives back q̈, and
//! M q̈ + nonlinear effects = τ.
//!
//! ```sh
//! cargo run -p rodyn --example urdf_dynamics                      # the bundled UR5
//! cargo run -p rodyn --example urdf_dynamics -- panda             # another bundled model
//! cargo run -p rodyn --example urdf_dynamics -- path/to/robot.urdf
//! ```

use nalgebra::DVector;
use rodyn::{algorithms as alg, bundled::load_model, Data, JointType, Model};
use std::process::ExitCode;

fn main() -> ExitCode {
    let spec = std::env::args().nth(1).unwrap_or_else(|| "ur5".to_string());
    match run(&spec) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(spec: &str) -> Result<(), String> {
    // A bundled name (`ur5`, `panda`, ...) or a path to a .urdf / .toml file.
    let model = load_model(spec).map_err(|e| e.to_string())?;
    let n = model.nv();
    println!(
        "model `{}`: {n} joints, gravity {:?} m/s^2",
        model.name(),
        model.gravity().as_slice()
    );

    // A state: q, q̇ and q̈ given per joint (rad, rad/s, rad/s² for revolute joints; m, m/s, m/s²
    // for prismatic ones). Prismatic joints get small displacements.
    let scale = |i: usize| match model.joints()[i].kind {
        JointType::Revolute => 1.0,
        JointType::Prismatic => 0.01,
    };
    let q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 + 1.0).sin() * scale(i)).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 * (0.7 * i as f64).cos() * scale(i)).collect();
    let qdd: Vec<f64> = (0..n).map(|i| (0.2 - 0.1 * i as f64) * scale(i)).collect();

    let mut data = Data::new(&model); // reusable workspace: the calls below allocate nothing
    let tau = alg::rnea(&model, &mut data, &q, &qd, &qdd).clone();
    let m = alg::crba(&model, &mut data, &q).clone();
    let nle = alg::nonlinear_effects(&model, &mut data, &q, &qd).clone();
    let qdd_aba = alg::aba(&model, &mut data, &q, &qd, tau.as_slice()).clone();

    println!(
        "\n{:<24} {:>10} {:>12} {:>12} {:>14} {:>14}",
        "joint", "type", "q", "q̇", "q̈", "τ (RNEA)"
    );
    for (i, joint) in model.joints().iter().enumerate() {
        let (pos, vel, acc, eff) = units(&model, i);
        println!(
            "{:<24} {:>10} {:>8.4} {pos:<3} {:>7.4} {vel:<4} {:>8.4} {acc:<5} {:>9.4} {eff:<3}",
            joint.name,
            joint.kind.name(),
            q[i],
            qd[i],
            qdd[i],
            tau[i]
        );
    }

    println!("\nmass matrix M(q) (CRBA; kg·m², kg·m or kg by the types of the two joints):");
    for r in 0..n {
        let row: Vec<String> = (0..n).map(|c| format!("{:>9.5}", m[(r, c)])).collect();
        println!("  {}", row.join(" "));
    }

    let qdd_v = DVector::from_row_slice(&qdd);
    let residual = (&m * &qdd_v + &nle - &tau).norm() / (1.0 + tau.norm());
    let roundtrip = (&qdd_aba - &qdd_v).norm() / (1.0 + qdd_v.norm());
    println!("\nq̈ from ABA(q, q̇, τ):   {:?}", rounded(qdd_aba.as_slice()));
    println!("|ABA(τ) − q̈| / (1 + |q̈|)        = {roundtrip:.1e}");
    println!("|M q̈ + nle − τ| / (1 + |τ|)     = {residual:.1e}");
    if roundtrip.is_nan() || residual.is_nan() || roundtrip > 1e-9 || residual > 1e-9 {
        return Err(format!("model `{}`: the algorithms disagree (see above)", model.name()));
    }
    println!("RNEA, CRBA and ABA agree.");
    Ok(())
}

/// Units of q, q̇, q̈ and τ of joint i.
fn units(model: &Model, i: usize) -> (&'static str, &'static str, &'static str, &'static str) {
    match model.joints()[i].kind {
        JointType::Revolute => ("rad", "rad/s", "rad/s²", "N·m"),
        JointType::Prismatic => ("m", "m/s", "m/s²", "N"),
    }
}

fn rounded(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| (x * 1e6).round() / 1e6 + 0.0).collect()
}
