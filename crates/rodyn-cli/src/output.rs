//! Human-readable and JSON output.

use crate::compute::Quantity;
use nalgebra::DMatrix;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{JointType, Model};
use serde_json::{json, Value};

/// A number for a person: fixed-point when of ordinary size, scientific otherwise.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if (1e-4..1e6).contains(&a) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

fn unit(kind: JointType, revolute: &'static str, prismatic: &'static str) -> &'static str {
    match kind {
        JointType::Revolute => revolute,
        JointType::Prismatic => prismatic,
    }
}

fn joint_names(model: &Model) -> Vec<&str> {
    model.joints().iter().map(|j| j.name.as_str()).collect()
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    )
}

fn print_json(v: &Value) {
    println!("{}", serde_json::to_string_pretty(v).expect("JSON of numbers"));
}

/// A joint-space vector, one joint per line with its unit.
fn print_vector(model: &Model, title: &str, v: &[f64], units: (&'static str, &'static str)) {
    println!("{title}");
    let w = model.joints().iter().map(|j| j.name.len()).max().unwrap_or(4).max(5);
    for (j, x) in model.joints().iter().zip(v) {
        println!("  {:<w$}  {:>16} {}", j.name, num(*x), unit(j.kind, units.0, units.1));
    }
}

fn print_matrix(title: &str, m: &DMatrix<f64>) {
    println!("{title}");
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:>14}", num(m[(i, j)]))).collect();
        println!("  {}", row.join(" "));
    }
}

pub fn print_models(json: bool) {
    let models = rodyn::bundled::MODELS;
    if json {
        let list: Vec<Value> = models
            .iter()
            .map(|b| {
                let dof = rodyn::bundled::bundled(b.name).and_then(|m| m.ok()).map(|m| m.nv());
                json!({"name": b.name, "dof": dof, "description": b.description})
            })
            .collect();
        print_json(&json!({ "models": list }));
        return;
    }
    println!("bundled models (use the name wherever a MODEL is asked for):");
    for b in models {
        let dof = rodyn::bundled::bundled(b.name)
            .and_then(|m| m.ok())
            .map(|m| m.nv().to_string())
            .unwrap_or_else(|| "?".into());
        println!("  {:<16} {:>2} DOF  {}", b.name, dof, b.description);
    }
}

pub fn print_info(model: &Model, json: bool) {
    let joints = model.joints();
    let bodies = model.bodies();
    let total: f64 = bodies.iter().map(|b| b.mass).sum();
    let g = model.gravity();
    if json {
        let js: Vec<Value> = joints
            .iter()
            .zip(bodies)
            .map(|(j, b)| {
                json!({
                    "name": j.name,
                    "type": if j.continuous { "continuous" } else { j.kind.name() },
                    "axis": j.axis.as_slice(),
                    "parent": j.parent.map(|p| joints[p].name.clone()),
                    "limits": j.limits.map(|(lo, hi)| vec![lo, hi]),
                    "mimic": j.mimic,
                    "mass": b.mass,
                    "com": b.com.as_slice(),
                })
            })
            .collect();
        print_json(&json!({
            "name": model.name(),
            "dof": model.nv(),
            "gravity": g.as_slice(),
            "total_mass": total,
            "joints": js,
            "notes": model.notes(),
            "warnings": model.warnings(),
        }));
        return;
    }
    println!("model    {}", model.name());
    println!("dof      {}", model.nv());
    println!("gravity  [{}, {}, {}] m/s^2 (base frame)", g[0], g[1], g[2]);
    println!("mass     {} kg in the moving links", num(total));
    println!();
    let w = joints.iter().map(|j| j.name.len()).max().unwrap_or(4).max(5);
    let pw = joints
        .iter()
        .filter_map(|j| j.parent.map(|p| joints[p].name.len()))
        .max()
        .unwrap_or(4)
        .max(6);
    println!(
        "  #  {:<w$}  {:<10}  {:<22}  {:<pw$}  {:<26}  mass (kg)",
        "joint", "type", "axis", "parent", "limits"
    );
    for (i, (j, b)) in joints.iter().zip(bodies).enumerate() {
        let kind = if j.continuous { "continuous" } else { j.kind.name() };
        let axis = format!("[{}, {}, {}]", short(j.axis[0]), short(j.axis[1]), short(j.axis[2]));
        let parent = j.parent.map(|p| joints[p].name.as_str()).unwrap_or("(base)");
        let u = unit(j.kind, "rad", "m");
        let limits = j
            .limits
            .map(|(lo, hi)| format!("[{}, {}] {u}", short(lo), short(hi)))
            .unwrap_or_else(|| "none".into());
        println!(
            "  {:>2} {:<w$}  {:<10}  {:<22}  {:<pw$}  {:<26}  {}",
            i + 1,
            j.name,
            kind,
            axis,
            parent,
            limits,
            num(b.mass)
        );
    }
    for note in model.notes() {
        println!("note: {note}");
    }
}

fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

pub fn print_quantity(model: &Model, q: Quantity, out: &[f64], json: bool) {
    let n = model.nv();
    let names = joint_names(model);
    let matrix = || DMatrix::from_row_slice(n, n, out);
    match q {
        Quantity::Inverse { .. } => {
            if json {
                print_json(&json!({"joints": names, "tau": out}));
            } else {
                print_vector(model, "tau (joint torques / forces)", out, ("N·m", "N"));
            }
        }
        Quantity::Gravity => {
            if json {
                print_json(&json!({"joints": names, "C": out}));
            } else {
                print_vector(model, "C (gravity torques / forces)", out, ("N·m", "N"));
            }
        }
        Quantity::Forward { .. } => {
            if json {
                print_json(&json!({"joints": names, "qdd": out}));
            } else {
                print_vector(model, "qdd (joint accelerations)", out, ("rad/s²", "m/s²"));
            }
        }
        Quantity::MassMatrix { .. } => {
            if json {
                print_json(&json!({"joints": names, "D": rows(&matrix())}));
            } else {
                print_matrix(
                    "D (joint-space mass matrix; kg·m², kg·m or kg by joint types)",
                    &matrix(),
                );
            }
        }
        Quantity::Coriolis => {
            if json {
                print_json(&json!({"joints": names, "coriolis": rows(&matrix())}));
            } else {
                print_matrix(
                    "C(q, qd) (Coriolis matrix; C(q, qd)·qd = Coriolis and centrifugal torques)",
                    &matrix(),
                );
            }
        }
        Quantity::Energy => {
            if json {
                print_json(
                    &json!({"kinetic_energy": out[0], "potential_energy": out[1], "lagrangian": out[0] - out[1]}),
                );
            } else {
                println!("kinetic energy    K = {} J", num(out[0]));
                println!("potential energy  P = {} J", num(out[1]));
                println!("Lagrangian    K - P = {} J", num(out[0] - out[1]));
            }
        }
    }
}

/// The lecture's breakdown from the Lagrange–Euler engine. `input` = q, qd, qdd.
pub fn print_terms(model: &Model, input: &[f64], json: bool) {
    let n = model.nv();
    let (q, qd, qdd) = (&input[..n], &input[n..2 * n], &input[2 * n..]);
    let mut data = LeData::<f64>::new(model);
    let tau = le::inverse_dynamics(&mut data, q, qd, qdd).clone();
    let k = le::kinetic_energy(&data, qd);
    let p = le::potential_energy(&data);
    if json {
        print_json(&json!({
            "joints": joint_names(model),
            "D": rows(&data.d),
            "h": data.h.as_slice(),
            "C": data.c.as_slice(),
            "tau": tau.as_slice(),
            "kinetic_energy": k,
            "potential_energy": p,
        }));
        return;
    }
    println!("Lagrange–Euler terms of {} at", model.name());
    println!("  q   = [{}]", list(q));
    println!("  qd  = [{}]", list(qd));
    println!("  qdd = [{}]", list(qdd));
    println!();
    println!("tau = D(q) qdd + h(q, qd) + C(q)");
    println!();
    print_matrix("D (inertia term, D_ic = Σ_j Tr(U_jc J_j U_jiᵀ))", &data.d);
    println!();
    print_vector(
        model,
        "h (Coriolis and centrifugal term, h_i = Σ_c Σ_d h_icd qd_c qd_d)",
        data.h.as_slice(),
        ("N·m", "N"),
    );
    println!();
    print_vector(
        model,
        "C (gravity term, C_i = Σ_j −m_j g U_ji r̄_j)",
        data.c.as_slice(),
        ("N·m", "N"),
    );
    println!();
    print_vector(model, "tau", tau.as_slice(), ("N·m", "N"));
    println!();
    println!("kinetic energy    K = {} J", num(k));
    println!("potential energy  P = {} J", num(p));
    println!("Lagrangian    L = K - P = {} J", num(k - p));
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
}
