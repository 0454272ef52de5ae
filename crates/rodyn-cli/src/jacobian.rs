//! `rodyn jacobian`: the Jacobian J(q) of one frame (6 × n, rows vx, vy, vz, wx, wy, wz) in one of
//! three conventions, with `--qd` also J̇(q, q̇) and the frame velocity J q̇; singly or over a CSV of
//! states.

use crate::compute::{Block, Quantity};
use crate::kinematics::{find_frame, print_json, FrameQuantity};
use crate::output::num;
use crate::text::clean;
use crate::{BatchArgs, ModelArgs, QArg, QdArg, StateArgs};
use anyhow::Result;
use clap::{Args, ValueEnum};
use nalgebra::{DMatrix, DVector};
use rodyn::kinematics::{FrameConvention, KinematicsData};
use rodyn::Model;
use serde_json::json;
use std::io::{self, Write};

/// `--frame-convention` values.
#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum Convention {
    /// At the frame origin, world axes (Pinocchio's LOCAL_WORLD_ALIGNED)
    WorldAligned,
    /// At the frame origin, the frame's own axes (LOCAL)
    Local,
    /// Spatial: at the world origin, world axes (WORLD)
    World,
}

impl From<Convention> for FrameConvention {
    fn from(c: Convention) -> FrameConvention {
        match c {
            Convention::WorldAligned => FrameConvention::WorldAligned,
            Convention::Local => FrameConvention::Local,
            Convention::World => FrameConvention::World,
        }
    }
}

/// `rodyn jacobian` arguments.
#[derive(Args, Clone)]
pub struct JacobianArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    /// The frame (a name that `rodyn info MODEL` lists)
    #[arg(long, value_name = "NAME")]
    frame: String,
    /// Coordinates of the rows: velocity of the frame origin and angular velocity in world axes,
    /// the same in the frame's axes, or the spatial velocity at the world origin
    #[arg(long, value_enum, default_value = "world-aligned")]
    frame_convention: Convention,
    /// With --states: also J̇ (jd1_1..jd6_n), from the qd columns (one state: given by --qd)
    #[arg(long, requires = "states")]
    dot: bool,
    #[command(flatten)]
    b: BatchArgs,
}

/// Row labels of a Jacobian.
const ROWS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// Runs `rodyn jacobian`, writing to `w`.
pub fn run(w: &mut dyn Write, a: JacobianArgs) -> Result<()> {
    let model = crate::load(&a.m)?;
    let frame = find_frame(&model, &a.frame)?;
    let convention = FrameConvention::from(a.frame_convention);
    let s = StateArgs::new(Some(a.q), Some(a.qd), None, None, Some(a.b));
    if let Some(path) = &s.states {
        let given: Vec<&str> = [("q", s.q.is_some()), ("qd", s.qd.is_some())]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(f, _)| *f)
            .collect();
        anyhow::ensure!(
            given.is_empty(),
            "--states cannot be combined with --{}",
            given.join(", --")
        );
        let quantity = Quantity::Frame(FrameQuantity::Jacobian {
            frame,
            convention,
            dot: a.dot,
        });
        return crate::batch::run(&model, quantity, None, path, s.output.as_deref());
    }
    let dot = s.qd.is_some();
    let blocks: &[Block] = if dot { &[Block::Q, Block::Qd] } else { &[Block::Q] };
    let input = crate::single_state(&model, &s, blocks, &[])?;
    let quantity = FrameQuantity::Jacobian { frame, convention, dot };
    let n = model.nv();
    let mut out = vec![0.0; quantity.output_len(n)];
    let mut kd = KinematicsData::new(&model);
    quantity
        .eval(&model, &mut kd, &input, &mut out)
        .map_err(anyhow::Error::msg)?;
    let j = DMatrix::from_row_slice(6, n, &out[..6 * n]);
    let jd = dot.then(|| DMatrix::from_row_slice(6, n, &out[6 * n..]));
    let qd = dot.then(|| DVector::from_column_slice(&input[n..]));
    crate::stdout_result(print(
        w,
        &model,
        frame,
        convention,
        &j,
        jd.as_ref(),
        qd.as_ref(),
        a.m.json,
    ))
}

/// Rows of a matrix as JSON arrays.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn print(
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
            "joints": model.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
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
    print_matrix(w, model, j)?;
    if let (Some(jd), Some(vel)) = (jd, &velocity) {
        writeln!(w, "dJ/dt(q, qd) (same rows, per second)")?;
        print_matrix(w, model, jd)?;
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

fn print_matrix(w: &mut dyn Write, model: &Model, m: &DMatrix<f64>) -> io::Result<()> {
    if m.ncols() == 0 {
        return writeln!(w, "  (6 × 0: no joints)");
    }
    let names: Vec<String> = model.joints().iter().map(|j| clean(&j.name)).collect();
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
