//! Human-readable and JSON output: formatting only (everything is computed in `compute.rs`).
//! Every function writes to `w` and returns its I/O error, so that a closed or full stdout
//! ends the program cleanly (see `main`). Names from model files are escaped (`text::clean`)
//! in text output; JSON escapes them itself.

use crate::compute::{Quantity, Terms};
use crate::text::clean;
use nalgebra::DMatrix;
use rodyn::{JointType, Model};
use serde_json::{json, Value};
use std::io::{self, Write};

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

/// Joint names as they are (for JSON).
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

fn print_json(w: &mut dyn Write, v: &Value) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, v)?;
    writeln!(w)
}

/// A joint-space vector, one joint per line with its unit.
fn print_vector(
    w: &mut dyn Write,
    model: &Model,
    title: &str,
    v: &[f64],
    units: (&'static str, &'static str),
) -> io::Result<()> {
    writeln!(w, "{title}")?;
    if v.is_empty() {
        return writeln!(w, "  (no joints)");
    }
    let names: Vec<String> = model.joints().iter().map(|j| clean(&j.name)).collect();
    let width = names.iter().map(|s| s.chars().count()).max().unwrap_or(4).max(5);
    for ((j, name), x) in model.joints().iter().zip(&names).zip(v) {
        writeln!(
            w,
            "  {name:<width$}  {:>16} {}",
            num(*x),
            unit(j.kind, units.0, units.1)
        )?;
    }
    Ok(())
}

fn print_matrix(w: &mut dyn Write, title: &str, m: &DMatrix<f64>) -> io::Result<()> {
    writeln!(w, "{title}")?;
    if m.nrows() == 0 {
        return writeln!(w, "  (0 × 0: no joints)");
    }
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:>14}", num(m[(i, j)]))).collect();
        writeln!(w, "  {}", row.join(" "))?;
    }
    Ok(())
}

pub fn print_models(w: &mut dyn Write, json: bool) -> io::Result<()> {
    let models = rodyn::bundled::MODELS;
    if json {
        let list: Vec<Value> = models
            .iter()
            .map(|b| {
                let dof = rodyn::bundled::bundled(b.name).and_then(|m| m.ok()).map(|m| m.nv());
                json!({"name": b.name, "dof": dof, "description": b.description})
            })
            .collect();
        return print_json(w, &json!({ "models": list }));
    }
    writeln!(w, "bundled models (use the name wherever a MODEL is asked for):")?;
    for b in models {
        let dof = rodyn::bundled::bundled(b.name)
            .and_then(|m| m.ok())
            .map(|m| m.nv().to_string())
            .unwrap_or_else(|| "?".into());
        writeln!(w, "  {:<16} {:>2} DOF  {}", b.name, dof, b.description)?;
    }
    Ok(())
}

pub fn print_info(w: &mut dyn Write, model: &Model, json: bool) -> io::Result<()> {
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
                    "damping": j.damping,
                    "friction": j.friction,
                    "effort": j.effort,
                    "velocity": j.velocity,
                    "mass": b.mass,
                    "com": b.com.as_slice(),
                })
            })
            .collect();
        return print_json(
            w,
            &json!({
            "name": model.name(),
            "dof": model.nv(),
            "gravity": g.as_slice(),
            "total_mass": total,
            "joints": js,
            "frames": crate::kinematics::frames_json(model),
            "notes": model.notes(),
            "warnings": model.warnings(),
            }),
        );
    }
    writeln!(w, "model    {}", clean(model.name()))?;
    writeln!(w, "dof      {}", model.nv())?;
    writeln!(w, "gravity  [{}, {}, {}] m/s^2 (base frame)", g[0], g[1], g[2])?;
    writeln!(w, "mass     {} kg in the moving links", num(total))?;
    writeln!(w)?;
    let names: Vec<String> = joints.iter().map(|j| clean(&j.name)).collect();
    let nw = names.iter().map(|s| s.chars().count()).max().unwrap_or(4).max(5);
    let pw = joints
        .iter()
        .filter_map(|j| j.parent.map(|p| names[p].chars().count()))
        .max()
        .unwrap_or(4)
        .max(6);
    writeln!(
        w,
        "  #  {:<nw$}  {:<10}  {:<22}  {:<pw$}  {:<26}  mass (kg)",
        "joint", "type", "axis", "parent", "limits"
    )?;
    if joints.is_empty() {
        writeln!(w, "  (no moving joints)")?;
    }
    for (i, (j, b)) in joints.iter().zip(bodies).enumerate() {
        let kind = if j.continuous { "continuous" } else { j.kind.name() };
        let axis = format!("[{}, {}, {}]", short(j.axis[0]), short(j.axis[1]), short(j.axis[2]));
        let parent = j.parent.map(|p| names[p].as_str()).unwrap_or("(base)");
        let u = unit(j.kind, "rad", "m");
        let limits = j
            .limits
            .map(|(lo, hi)| format!("[{}, {}] {u}", short(lo), short(hi)))
            .unwrap_or_else(|| "none".into());
        writeln!(
            w,
            "  {:>2} {:<nw$}  {:<10}  {:<22}  {:<pw$}  {:<26}  {}",
            i + 1,
            names[i],
            kind,
            axis,
            parent,
            limits,
            num(b.mass)
        )?;
    }
    crate::kinematics::print_frame_list(w, model)?;
    print_joint_dynamics(w, model, &names, nw)?;
    for note in model.notes() {
        writeln!(w, "note: {}", crate::text::clean_line(note))?;
    }
    Ok(())
}

/// The joints' damping, Coulomb friction, effort and velocity limits (what `simulate` uses).
fn print_joint_dynamics(w: &mut dyn Write, model: &Model, names: &[String], nw: usize) -> io::Result<()> {
    if model.nv() == 0 {
        return Ok(());
    }
    writeln!(w)?;
    writeln!(
        w,
        "  #  {:<nw$}  {:<16}  {:<12}  {:<12}  velocity limit",
        "joint", "damping", "friction", "effort limit"
    )?;
    for (i, j) in model.joints().iter().enumerate() {
        let force = unit(j.kind, "N·m", "N");
        let limit = |v: Option<f64>, u: &str| v.map_or_else(|| "none".to_string(), |v| format!("{} {u}", short(v)));
        writeln!(
            w,
            "  {:>2} {:<nw$}  {:<16}  {:<12}  {:<12}  {}",
            i + 1,
            names[i],
            format!("{} {}", short(j.damping), unit(j.kind, "N·m·s/rad", "N·s/m")),
            format!("{} {force}", short(j.friction)),
            limit(j.effort, force),
            limit(j.velocity, unit(j.kind, "rad/s", "m/s")),
        )?;
    }
    Ok(())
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

/// The result of a single-state command. Text labels use the field's names (M, C(q, q̇), g);
/// the lecture's D, h, C appear only in `rodyn terms` ([`print_terms`]).
pub fn print_quantity(w: &mut dyn Write, model: &Model, q: Quantity, out: &[f64], json: bool) -> io::Result<()> {
    let n = model.nv();
    let names = joint_names(model);
    let matrix = || DMatrix::from_row_slice(n, n, out);
    let torques = ("N·m", "N");
    match (q, json) {
        (Quantity::Inverse { .. }, true) => print_json(w, &json!({"joints": names, "tau": out})),
        (Quantity::Inverse { .. }, false) => print_vector(w, model, "tau (joint torques / forces)", out, torques),
        (Quantity::Gravity, true) => print_json(w, &json!({"joints": names, "gravity": out})),
        (Quantity::Gravity, false) => print_vector(w, model, "g(q) (gravity torques / forces)", out, torques),
        (Quantity::Forward { .. }, true) => print_json(w, &json!({"joints": names, "qdd": out})),
        (Quantity::Forward { .. }, false) => {
            print_vector(w, model, "qdd (joint accelerations)", out, ("rad/s²", "m/s²"))
        }
        (Quantity::MassMatrix { .. }, true) => print_json(w, &json!({"joints": names, "mass_matrix": rows(&matrix())})),
        (Quantity::MassMatrix { .. }, false) => print_matrix(
            w,
            "M(q) (joint-space mass matrix; kg·m², kg·m or kg by joint types)",
            &matrix(),
        ),
        (Quantity::Coriolis, true) => print_json(w, &json!({"joints": names, "coriolis": rows(&matrix())})),
        (Quantity::Coriolis, false) => print_matrix(
            w,
            "C(q, qd) (Coriolis matrix; C(q, qd)·qd = Coriolis and centrifugal torques)",
            &matrix(),
        ),
        (Quantity::Energy, true) => print_json(
            w,
            &json!({"kinetic_energy": out[0], "potential_energy": out[1], "lagrangian": out[0] - out[1]}),
        ),
        (Quantity::Energy, false) => {
            writeln!(w, "kinetic energy    K = {} J", num(out[0]))?;
            writeln!(w, "potential energy  P = {} J", num(out[1]))?;
            writeln!(w, "Lagrangian    K - P = {} J", num(out[0] - out[1]))
        }
        // `rodyn kinematics` and `rodyn jacobian` print their own; this is the batch's columns.
        (Quantity::Frame(f), json) => crate::kinematics::print_values(w, &f.output_header(n), out, json),
        (Quantity::Derivatives(d), _) => crate::derivatives::print(w, model, d, out, json),
    }
}

/// The lecture's breakdown, computed by [`Terms::compute`]. `input` = q, qd, qdd.
pub fn print_terms(w: &mut dyn Write, model: &Model, input: &[f64], t: &Terms, json: bool) -> io::Result<()> {
    let n = model.nv();
    let (q, qd, qdd) = (&input[..n], &input[n..2 * n], &input[2 * n..]);
    if json {
        return print_json(
            w,
            &json!({
                "joints": joint_names(model),
                "D": rows(&t.d),
                "h": t.h.as_slice(),
                "C": t.c.as_slice(),
                "tau": t.tau.as_slice(),
                "kinetic_energy": t.kinetic,
                "potential_energy": t.potential,
            }),
        );
    }
    let torques = ("N·m", "N");
    writeln!(w, "Lagrange–Euler terms of {} at", clean(model.name()))?;
    writeln!(w, "  q   = [{}]", list(q))?;
    writeln!(w, "  qd  = [{}]", list(qd))?;
    writeln!(w, "  qdd = [{}]", list(qdd))?;
    writeln!(w)?;
    writeln!(w, "tau = D(q) qdd + h(q, qd) + C(q)")?;
    writeln!(w)?;
    print_matrix(w, "D (inertia term, D_ic = Σ_j Tr(U_jc J_j U_jiᵀ))", &t.d)?;
    writeln!(w)?;
    print_vector(
        w,
        model,
        "h (Coriolis and centrifugal term, h_i = Σ_c Σ_d h_icd qd_c qd_d)",
        t.h.as_slice(),
        torques,
    )?;
    writeln!(w)?;
    print_vector(
        w,
        model,
        "C (gravity term, C_i = Σ_j −m_j g U_ji r̄_j)",
        t.c.as_slice(),
        torques,
    )?;
    writeln!(w)?;
    print_vector(w, model, "tau", t.tau.as_slice(), torques)?;
    writeln!(w)?;
    writeln!(w, "kinetic energy    K = {} J", num(t.kinetic))?;
    writeln!(w, "potential energy  P = {} J", num(t.potential))?;
    writeln!(w, "Lagrangian    L = K - P = {} J", num(t.kinetic - t.potential))
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
}
