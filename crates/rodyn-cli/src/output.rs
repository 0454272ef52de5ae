//! Every printer of the commands, human-readable and JSON: formatting only (everything is
//! computed in `compute.rs`). Every function writes to `w` and returns its I/O error, so that a
//! closed or full stdout ends the program cleanly (see `main`). Names from model files are
//! escaped (`text::clean`) in text output; JSON escapes them itself.
//!
//! Numbers in text: [`num`] in the tables of results (fixed width, 6 decimals), [`short`]
//! everywhere else (shortest round-trip form, with an exponent where large or small).

use crate::compute::{Dynamics, Params, Quantity, Terms};
use crate::text::{clean, clean_line};
use anyhow::Context;
use nalgebra::{DMatrix, DVector, Matrix3};
use rodyn::kinematics::{quaternion_xyzw, roll_pitch_yaw, FrameConvention};
use rodyn::{JointType, Model, Transform};
use serde_json::{json, Map, Value};
use std::io::{self, Write};

/// The result of writing to stdout, naming it in the error.
pub fn stdout_result<T>(r: io::Result<T>) -> anyhow::Result<T> {
    r.context("writing to stdout")
}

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

/// Joint names escaped for text.
fn shown_joint_names(model: &Model) -> Vec<String> {
    model.joints().iter().map(|j| clean(&j.name)).collect()
}

fn rows(m: &DMatrix<f64>) -> Value {
    Value::from(
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    )
}

/// One JSON object, pretty, on its own lines.
pub fn print_json(w: &mut dyn Write, v: &Value) -> io::Result<()> {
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
    let names = shown_joint_names(model);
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
            "frames": frames_json(model),
            "notes": model.notes(),
            "warnings": model.warnings(),
            }),
        );
    }
    writeln!(w, "model    {}", clean(model.name()))?;
    writeln!(w, "dof      {}", model.nv())?;
    writeln!(
        w,
        "gravity  [{}, {}, {}] m/s^2 (base frame)",
        short(g[0]),
        short(g[1]),
        short(g[2])
    )?;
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
    print_frame_list(w, model)?;
    print_joint_dynamics(w, model, &names, nw)?;
    for note in model.notes() {
        writeln!(w, "note: {}", clean_line(note))?;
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

/// A number in text, compactly: its shortest round-trip decimal form (the digits that read
/// back as exactly `x`), with an exponent where it is large (≥ 1e17) or small (< 1e-5):
/// `9.81`, `0.3`, `-1200`, `1e308`, `1.5e-12`; `0` for ±0, `inf`, `-inf`, `NaN`.
pub fn short(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let mut buf = ryu::Buffer::new();
    let s = buf.format(x);
    s.strip_suffix(".0").unwrap_or(s).to_string()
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
        (Quantity::Frame(f), json) => print_values(w, &f.output_header(n), out, json),
        (Quantity::Derivatives(d), _) => print_derivatives(w, model, d, out, json),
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
    v.iter().map(|&x| short(x)).collect::<Vec<_>>().join(", ")
}

/// The frame's parent body as a joint name, "(base)" for the fixed base.
fn parent_name(model: &Model, parent: Option<usize>) -> &str {
    parent.map_or("(base)", |b| model.joints()[b].name.as_str())
}

/// The frames for `rodyn info --json`: name, kind, parent joint (null: the base) and the
/// placement in that body's frame.
fn frames_json(model: &Model) -> Value {
    Value::from(
        model
            .frames()
            .iter()
            .map(|f| {
                json!({
                    "name": f.name,
                    "kind": f.kind.name(),
                    "parent": f.parent.map(|b| model.joints()[b].name.clone()),
                    "position": f.placement.trans.as_slice(),
                    "rpy": roll_pitch_yaw(&f.placement.rot),
                })
            })
            .collect::<Vec<_>>(),
    )
}

/// The frame list of `rodyn info`: name, kind, parent body and placement in it.
fn print_frame_list(w: &mut dyn Write, model: &Model) -> io::Result<()> {
    let frames = model.frames();
    writeln!(w)?;
    let names: Vec<String> = frames.iter().map(|f| clean(&f.name)).collect();
    let parents: Vec<String> = frames.iter().map(|f| clean(parent_name(model, f.parent))).collect();
    let nw = names.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(5);
    let pw = parents.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(6);
    writeln!(
        w,
        "  #  {:<nw$}  {:<5}  {:<pw$}  placement in the parent body: xyz (m), rpy (rad)",
        "frame", "kind", "parent"
    )?;
    for (k, f) in frames.iter().enumerate() {
        let t = &f.placement.trans;
        let r = roll_pitch_yaw(&f.placement.rot);
        writeln!(
            w,
            "  {:>2} {:<nw$}  {:<5}  {:<pw$}  [{}, {}, {}]  [{}, {}, {}]",
            k + 1,
            names[k],
            f.kind.name(),
            parents[k],
            short(t.x),
            short(t.y),
            short(t.z),
            short(r[0]),
            short(r[1]),
            short(r[2])
        )?;
    }
    Ok(())
}

/// Named values, one per line (or one JSON object).
fn print_values(w: &mut dyn Write, names: &[String], values: &[f64], json: bool) -> io::Result<()> {
    if json {
        let map: serde_json::Map<String, Value> = names.iter().cloned().zip(values.iter().map(|&v| json!(v))).collect();
        return print_json(w, &Value::Object(map));
    }
    for (name, v) in names.iter().zip(values) {
        writeln!(w, "  {name:<8} {}", num(*v))?;
    }
    Ok(())
}

/// A pose as JSON: position, rotation rows, quaternion, roll-pitch-yaw.
fn pose_json(pose: &Transform) -> Value {
    let rot: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| pose.rot[(i, j)]).collect()).collect();
    json!({
        "position": pose.trans.as_slice(),
        "rotation": rot,
        "quaternion_xyzw": quaternion_xyzw(&pose.rot),
        "rpy": roll_pitch_yaw(&pose.rot),
    })
}

/// The world pose of frame `f`.
pub fn print_frame_pose(w: &mut dyn Write, model: &Model, f: usize, pose: &Transform, json: bool) -> io::Result<()> {
    let frame = &model.frames()[f];
    if json {
        let mut v = pose_json(pose);
        v["model"] = json!(model.name());
        v["frame"] = json!(frame.name);
        v["kind"] = json!(frame.kind.name());
        v["parent"] = json!(frame.parent.map(|b| model.joints()[b].name.clone()));
        return print_json(w, &v);
    }
    let [x, y, z, qw] = quaternion_xyzw(&pose.rot);
    let rpy = roll_pitch_yaw(&pose.rot);
    writeln!(
        w,
        "frame `{}` ({}, on {}) in the world frame",
        clean(&frame.name),
        frame.kind.name(),
        clean(parent_name(model, frame.parent))
    )?;
    let p = &pose.trans;
    writeln!(w, "  position (m)         [{}, {}, {}]", num(p.x), num(p.y), num(p.z))?;
    write_rotation(w, &pose.rot)?;
    writeln!(
        w,
        "  quaternion (x y z w) [{}, {}, {}, {}]",
        num(x),
        num(y),
        num(z),
        num(qw)
    )?;
    writeln!(
        w,
        "  roll pitch yaw (rad) [{}, {}, {}]  (R = Rz(yaw) Ry(pitch) Rx(roll))",
        num(rpy[0]),
        num(rpy[1]),
        num(rpy[2])
    )
}

fn write_rotation(w: &mut dyn Write, r: &Matrix3<f64>) -> io::Result<()> {
    for i in 0..3 {
        let label = if i == 0 { "  rotation" } else { "" };
        writeln!(
            w,
            "{label:<23}[{:>10}, {:>10}, {:>10}]",
            num(r[(i, 0)]),
            num(r[(i, 1)]),
            num(r[(i, 2)])
        )?;
    }
    Ok(())
}

/// The world poses of every frame.
pub fn print_frame_poses(w: &mut dyn Write, model: &Model, poses: &[Transform], json: bool) -> io::Result<()> {
    let frames = model.frames();
    if json {
        let list: Vec<Value> = frames
            .iter()
            .zip(poses)
            .map(|(f, p)| {
                let mut v = pose_json(p);
                v["name"] = json!(f.name);
                v["kind"] = json!(f.kind.name());
                v["parent"] = json!(f.parent.map(|b| model.joints()[b].name.clone()));
                v
            })
            .collect();
        return print_json(w, &json!({"model": model.name(), "frames": list}));
    }
    writeln!(w, "world poses of the frames of {}", clean(model.name()))?;
    if frames.is_empty() {
        return writeln!(w, "  (no frames)");
    }
    let names: Vec<String> = frames.iter().map(|f| clean(&f.name)).collect();
    let nw = names.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(5);
    writeln!(
        w,
        "  {:<nw$}  {:<5}  {:>12} {:>12} {:>12}  {:>10} {:>10} {:>10}",
        "frame", "kind", "x (m)", "y (m)", "z (m)", "roll", "pitch", "yaw (rad)"
    )?;
    for ((f, p), name) in frames.iter().zip(poses).zip(&names) {
        let r = roll_pitch_yaw(&p.rot);
        writeln!(
            w,
            "  {name:<nw$}  {:<5}  {:>12} {:>12} {:>12}  {:>10} {:>10} {:>10}",
            f.kind.name(),
            num(p.trans.x),
            num(p.trans.y),
            num(p.trans.z),
            num(r[0]),
            num(r[1]),
            num(r[2])
        )?;
    }
    Ok(())
}

/// The result of one state: the matrices as JSON rows (keys of [`Dynamics::output_header`]'s
/// prefixes, with `joints`) or as text tables.
fn print_derivatives(w: &mut dyn Write, model: &Model, d: Dynamics, out: &[f64], json: bool) -> io::Result<()> {
    let n = model.nv();
    let nn = n * n;
    let matrix = |k: usize| DMatrix::from_row_slice(n, n, &out[k * nn..(k + 1) * nn]);
    if json {
        let mut obj = Map::new();
        obj.insert("joints".into(), json!(joint_names(model)));
        for (k, o) in d.outputs().iter().enumerate() {
            obj.insert(o.key.into(), rows(&matrix(k)));
        }
        return print_json(w, &Value::Object(obj));
    }
    let names = shown_joint_names(model);
    writeln!(w, "joints (rows and columns in this order): {}", names.join(", "))?;
    for (k, o) in d.outputs().iter().enumerate() {
        print_matrix(w, o.title, &matrix(k))?;
    }
    Ok(())
}

/// Row labels of a Jacobian.
const ROWS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// The Jacobian `j` of `frame` (and with `qd` its derivative `jd` and the frame velocity J q̇).
#[allow(clippy::too_many_arguments)]
pub fn print_jacobian(
    w: &mut dyn Write,
    model: &Model,
    frame: usize,
    convention: FrameConvention,
    j: &DMatrix<f64>,
    jd: Option<&DMatrix<f64>>,
    qd: Option<&DVector<f64>>,
    json: bool,
) -> io::Result<()> {
    let name = &model.frames()[frame].name;
    let velocity = qd.map(|qd| j * qd);
    if json {
        let mut v = json!({
            "model": model.name(),
            "frame": name,
            "convention": convention.name(),
            "rows": ROWS,
            "joints": joint_names(model),
            "jacobian": rows(j),
        });
        if let (Some(jd), Some(vel)) = (jd, &velocity) {
            v["jacobian_dot"] = json!(rows(jd));
            v["velocity"] = json!(vel.as_slice());
        }
        return print_json(w, &v);
    }
    writeln!(
        w,
        "J(q) of frame `{}`, {} (rows: linear velocity m/s, then angular velocity rad/s, per unit joint rate)",
        clean(name),
        describe(convention)
    )?;
    print_jacobian_matrix(w, model, j)?;
    if let (Some(jd), Some(vel)) = (jd, &velocity) {
        writeln!(w, "dJ/dt(q, qd) (same rows, per second)")?;
        print_jacobian_matrix(w, model, jd)?;
        writeln!(w, "frame velocity J qd")?;
        for (label, x) in ROWS.iter().zip(vel.iter()) {
            let unit = if label.starts_with('v') { "m/s" } else { "rad/s" };
            writeln!(w, "  {label}  {:>16} {unit}", num(*x))?;
        }
    }
    Ok(())
}

fn describe(c: FrameConvention) -> &'static str {
    match c {
        FrameConvention::WorldAligned => "world-aligned (at the frame origin, world axes)",
        FrameConvention::Local => "local (at the frame origin, frame axes)",
        FrameConvention::World => "world (spatial: at the world origin, world axes)",
    }
}

fn print_jacobian_matrix(w: &mut dyn Write, model: &Model, m: &DMatrix<f64>) -> io::Result<()> {
    if m.ncols() == 0 {
        return writeln!(w, "  (6 × 0: no joints)");
    }
    let names = shown_joint_names(model);
    let width = names.iter().map(|s| s.chars().count()).max().unwrap_or(0).clamp(12, 24);
    let head: Vec<String> = names
        .iter()
        .map(|s| {
            let s: String = s.chars().take(width).collect();
            format!("{s:>width$}")
        })
        .collect();
    writeln!(w, "      {}", head.join(" "))?;
    for (i, label) in ROWS.iter().enumerate() {
        let row: Vec<String> = (0..m.ncols()).map(|c| format!("{:>width$}", num(m[(i, c)]))).collect();
        writeln!(w, "  {label}  {}", row.join(" "))?;
    }
    Ok(())
}

/// The regressor `y` of one state, the model's parameters `pi` and τ = Y π: one JSON object, or
/// per body its parameters, then its 10 columns of Y (one row per joint), then τ.
pub fn print_regressor(
    w: &mut dyn Write,
    model: &Model,
    params: Params,
    y: &DMatrix<f64>,
    pi: &[f64],
    tau: &[f64],
    json: bool,
) -> io::Result<()> {
    if json {
        let v = json!({
            "model": model.name(),
            "parametrisation": params.key(),
            "parameter_names": params.names(),
            "bodies": joint_names(model),
            "regressor": rows(y),
            "parameters": pi,
            "tau": tau,
        });
        return print_json(w, &v);
    }
    let n = model.nv();
    writeln!(
        w,
        "regressor Y ({n} × {}), τ = Y π, parameters: {} (body frames; kg, kg·m, kg·m²)",
        10 * n,
        params.key()
    )?;
    if n == 0 {
        return writeln!(w, "  (no joints)");
    }
    let names = shown_joint_names(model);
    let width = names.iter().map(|s| s.chars().count()).max().unwrap_or(4).max(5);
    for (b, body) in names.iter().enumerate() {
        writeln!(w, "body {} (moved by joint `{body}`)", b + 1)?;
        let head: Vec<String> = params.names().iter().map(|p| format!("{p:>14}")).collect();
        writeln!(w, "  {:<width$}  {}", "", head.join(" "))?;
        let values: Vec<String> = pi[10 * b..10 * b + 10]
            .iter()
            .map(|x| format!("{:>14}", num(*x)))
            .collect();
        writeln!(w, "  {:<width$}  {}", "π", values.join(" "))?;
        for (i, joint) in names.iter().enumerate() {
            let row: Vec<String> = (0..10).map(|c| format!("{:>14}", num(y[(i, 10 * b + c)]))).collect();
            writeln!(w, "  {joint:<width$}  {}", row.join(" "))?;
        }
    }
    writeln!(w, "τ = Y π (N·m or N)")?;
    for (name, t) in names.iter().zip(tau) {
        writeln!(w, "  {name:<width$}  {:>16}", num(*t))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::short;
    use proptest::prelude::*;

    #[test]
    fn short_examples() {
        for (x, want) in [
            (9.81, "9.81"),
            (0.3, "0.3"),
            (-1200.0, "-1200"),
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (1.5e-12, "1.5e-12"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (0.1 + 0.2, "0.30000000000000004"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(short(x), want, "{x:e}");
        }
    }

    proptest! {
        /// Exactly the value, in the fewest digits: the significant digits are those of the
        /// standard library's shortest round-trip `{:e}` form, and never more than 25 characters.
        #[test]
        fn short_round_trips_in_the_fewest_digits(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            prop_assume!(x.is_finite() && x != 0.0);
            let s = short(x);
            prop_assert_eq!(s.parse::<f64>().unwrap(), x, "{}", s);
            prop_assert!(s.len() <= 25, "{}", s);
            let digits = |t: &str| -> String {
                let mantissa = t.split('e').next().unwrap();
                let d: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
                d.trim_start_matches('0').trim_end_matches('0').to_string()
            };
            prop_assert_eq!(digits(&s), digits(&format!("{x:e}")), "{}", s);
        }
    }
}
