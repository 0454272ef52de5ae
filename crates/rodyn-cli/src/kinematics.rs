//! `rodyn kinematics`: world poses of the model's frames (all of them, or one with `--frame`,
//! singly or over a CSV of states), the frame quantities that `compute.rs` evaluates per state
//! for the batches of `rodyn kinematics` and `rodyn jacobian`, the frame lookup by name and the
//! frame list of `rodyn info`.

use crate::compute::Block;
use crate::output::num;
use crate::text::clean;
use crate::{BatchArgs, ModelArgs, QArg, StateArgs};
use anyhow::{bail, Result};
use clap::Args;
use nalgebra::{DMatrix, Matrix3};
use rodyn::kinematics::{
    forward_kinematics, frame_jacobian, frame_jacobian_dot, quaternion_xyzw, roll_pitch_yaw, FrameConvention,
    KinematicsData,
};
use rodyn::{Model, Transform};
use serde_json::{json, Value};
use std::io::{self, Write};

/// `rodyn kinematics` arguments.
#[derive(Args, Clone)]
pub struct KinematicsArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    /// Only this frame (a name that `rodyn info MODEL` lists); needed with --states
    #[arg(long, value_name = "NAME")]
    frame: Option<String>,
    #[command(flatten)]
    b: BatchArgs,
}

/// A frame quantity computed per state (the `Quantity::Frame` of `compute.rs`).
#[derive(Copy, Clone, Debug)]
pub enum FrameQuantity {
    /// World pose of a frame: x, y, z (m), rotation r1_1..r3_3 (row-major), quaternion
    /// qx, qy, qz, qw, roll, pitch, yaw (rad).
    Pose { frame: usize },
    /// Jacobian j1_1..j6_n (6 × n, row-major, rows vx, vy, vz, wx, wy, wz), with `dot` then
    /// J̇ jd1_1..jd6_n.
    Jacobian {
        frame: usize,
        convention: FrameConvention,
        dot: bool,
    },
}

/// Values of a pose: position, rotation, quaternion, roll-pitch-yaw.
const POSE_LEN: usize = 3 + 9 + 4 + 3;

impl FrameQuantity {
    /// The input blocks, in the order `eval` reads them.
    pub fn inputs(self) -> &'static [Block] {
        match self {
            FrameQuantity::Jacobian { dot: true, .. } => &[Block::Q, Block::Qd],
            _ => &[Block::Q],
        }
    }

    /// Values per state of the result.
    pub fn output_len(self, n: usize) -> usize {
        match self {
            FrameQuantity::Pose { .. } => POSE_LEN,
            FrameQuantity::Jacobian { dot, .. } => 6 * n * if dot { 2 } else { 1 },
        }
    }

    /// CSV header of the batch output.
    pub fn output_header(self, n: usize) -> Vec<String> {
        let six_by = |p: &str| -> Vec<String> {
            (1..=6)
                .flat_map(|i| (1..=n).map(move |j| format!("{p}{i}_{j}")))
                .collect()
        };
        match self {
            FrameQuantity::Pose { .. } => {
                let mut h: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
                h.extend((1..=3).flat_map(|i| (1..=3).map(move |j| format!("r{i}_{j}"))));
                h.extend(["qx", "qy", "qz", "qw", "roll", "pitch", "yaw"].map(String::from));
                h
            }
            FrameQuantity::Jacobian { dot, .. } => {
                let mut h = six_by("j");
                if dot {
                    h.extend(six_by("jd"));
                }
                h
            }
        }
    }

    /// Computes the quantity for one state (`input`: the blocks of [`FrameQuantity::inputs`])
    /// into `out`; a result that is not finite is an error naming its first bad entry.
    pub fn eval(self, model: &Model, kd: &mut KinematicsData, input: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = model.nv();
        let q = &input[..n];
        match self {
            FrameQuantity::Pose { frame } => {
                let pose = forward_kinematics(model, kd, q)[frame];
                pose_values(&pose, out);
            }
            FrameQuantity::Jacobian {
                frame,
                convention,
                dot: false,
            } => copy_rows(frame_jacobian(model, kd, q, frame, convention), out),
            FrameQuantity::Jacobian {
                frame,
                convention,
                dot: true,
            } => {
                let (j, jd) = frame_jacobian_dot(model, kd, q, &input[n..2 * n], frame, convention);
                copy_rows(j, &mut out[..6 * n]);
                copy_rows(jd, &mut out[6 * n..]);
            }
        }
        match out.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => Err(format!(
                "{}: not finite ({} = {}); the state or the model is too large for f64",
                match self {
                    FrameQuantity::Pose { .. } => "the frame pose",
                    FrameQuantity::Jacobian { .. } => "the frame Jacobian",
                },
                self.output_header(n)[k],
                out[k]
            )),
        }
    }
}

/// A pose as x, y, z, r1_1..r3_3, qx, qy, qz, qw, roll, pitch, yaw.
fn pose_values(pose: &Transform, out: &mut [f64]) {
    out[..3].copy_from_slice(pose.trans.as_slice());
    for (k, v) in out[3..12].iter_mut().enumerate() {
        *v = pose.rot[(k / 3, k % 3)];
    }
    out[12..16].copy_from_slice(&quaternion_xyzw(&pose.rot));
    out[16..19].copy_from_slice(&roll_pitch_yaw(&pose.rot));
}

/// A matrix into `out`, row-major.
pub fn copy_rows(m: &DMatrix<f64>, out: &mut [f64]) {
    let c = m.ncols();
    for i in 0..m.nrows() {
        for j in 0..c {
            out[i * c + j] = m[(i, j)];
        }
    }
}

/// The index of the frame called `name`, or an error listing a few of the model's frames (those
/// whose name contains `name`, ignoring case, first).
pub fn find_frame(model: &Model, name: &str) -> Result<usize> {
    if let Some(f) = model.frame_id(name) {
        return Ok(f);
    }
    let frames = model.frames();
    if frames.is_empty() {
        bail!(
            "{} has no frames (no joints), so there is no frame `{}`",
            clean(model.name()),
            clean(name)
        );
    }
    let needle = name.to_lowercase();
    let mut shown: Vec<&str> = frames
        .iter()
        .map(|f| f.name.as_str())
        .filter(|f| !needle.is_empty() && f.to_lowercase().contains(&needle))
        .take(8)
        .collect();
    for f in frames.iter().rev() {
        if shown.len() >= 8 {
            break;
        }
        if !shown.contains(&f.name.as_str()) {
            shown.push(&f.name);
        }
    }
    let listed: Vec<String> = shown.iter().map(|s| format!("`{}`", clean(s))).collect();
    bail!(
        "{} has no frame `{}`; its {} frames include {} (`rodyn info {}` lists them all)",
        clean(model.name()),
        clean(name),
        frames.len(),
        listed.join(", "),
        clean(model.name())
    )
}

/// The frame's parent body as a joint name, "(base)" for the fixed base.
fn parent_name(model: &Model, parent: Option<usize>) -> &str {
    parent.map_or("(base)", |b| model.joints()[b].name.as_str())
}

/// The frames for `rodyn info --json`: name, kind, parent joint (null: the base) and the
/// placement in that body's frame.
pub fn frames_json(model: &Model) -> Value {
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
pub fn print_frame_list(w: &mut dyn Write, model: &Model) -> io::Result<()> {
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
pub fn print_values(w: &mut dyn Write, names: &[String], values: &[f64], json: bool) -> io::Result<()> {
    if json {
        let map: serde_json::Map<String, Value> = names.iter().cloned().zip(values.iter().map(|&v| json!(v))).collect();
        return print_json(w, &Value::Object(map));
    }
    for (name, v) in names.iter().zip(values) {
        writeln!(w, "  {name:<8} {}", num(*v))?;
    }
    Ok(())
}

/// One JSON object, pretty, on its own lines.
pub fn print_json(w: &mut dyn Write, v: &Value) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, v)?;
    writeln!(w)
}

/// A number in 4 decimals, trailing zeros cut.
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Runs `rodyn kinematics`, writing to `w`.
pub fn run(w: &mut dyn Write, a: KinematicsArgs) -> Result<()> {
    let model = crate::load(&a.m)?;
    let frame = a.frame.as_deref().map(|f| find_frame(&model, f)).transpose()?;
    let s = StateArgs::new(Some(a.q), None, None, None, Some(a.b));
    if let Some(path) = &s.states {
        anyhow::ensure!(s.q.is_none(), "--states cannot be combined with --q");
        let Some(frame) = frame else {
            bail!("--states needs --frame NAME (the batch output has one frame's pose per state)");
        };
        let quantity = crate::compute::Quantity::Frame(FrameQuantity::Pose { frame });
        return crate::batch::run(&model, quantity, None, path, s.output.as_deref());
    }
    let q = crate::single_state(&model, &s, &[Block::Q], &[])?;
    let mut kd = KinematicsData::new(&model);
    let poses = forward_kinematics(&model, &mut kd, &q).to_vec();
    if let Some((k, p)) = poses
        .iter()
        .enumerate()
        .find(|(_, p)| p.trans.iter().chain(p.rot.iter()).any(|x| !x.is_finite()))
    {
        bail!(
            "the pose of frame `{}` is not finite ({:?}); the state or the model is too large for f64",
            clean(&model.frames()[k].name),
            p.trans.as_slice()
        );
    }
    crate::stdout_result(match frame {
        Some(f) => print_pose(w, &model, f, &poses[f], a.m.json),
        None => print_all(w, &model, &poses, a.m.json),
    })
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

fn print_pose(w: &mut dyn Write, model: &Model, f: usize, pose: &Transform, json: bool) -> io::Result<()> {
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

fn print_all(w: &mut dyn Write, model: &Model, poses: &[Transform], json: bool) -> io::Result<()> {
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
