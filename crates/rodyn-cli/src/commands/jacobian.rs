//! `rodyn jacobian`: the Jacobian J(q) of one frame (6 × n, rows vx, vy, vz, wx, wy, wz) in one of
//! three conventions, with `--qd` also J̇(q, q̇) and the frame velocity J q̇; singly or over a CSV of
//! states.

use crate::args::{frame_convention, BatchArgs, Block, ModelArgs, QArg, QdArg, StateArgs};
use crate::batch;
use crate::compute::{FrameQuantity, Quantity};
use crate::load::{find_frame, load, single_state};
use crate::output::{print_jacobian, stdout_result};
use anyhow::Result;
use clap::Args;
use nalgebra::{DMatrix, DVector};
use rodyn::kinematics::{FrameConvention, KinematicsData};
use std::io::Write;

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
    #[arg(long, default_value = "world-aligned", value_parser = frame_convention())]
    frame_convention: FrameConvention,
    /// With --states: also J̇ (jd1_1..jd6_n), from the qd columns (one state: given by --qd)
    #[arg(long, requires = "states")]
    dot: bool,
    #[command(flatten)]
    b: BatchArgs,
}

/// Runs `rodyn jacobian`, writing to `w`.
pub fn run(w: &mut dyn Write, a: JacobianArgs) -> Result<()> {
    let model = load(&a.m)?;
    let frame = find_frame(&model, &a.frame)?;
    let convention = a.frame_convention;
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
        return batch::run(&model, quantity, None, path, s.output.as_deref());
    }
    let dot = s.qd.is_some();
    let blocks: &[Block] = if dot { &[Block::Q, Block::Qd] } else { &[Block::Q] };
    let input = single_state(&model, &s, blocks, &[])?;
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
    stdout_result(print_jacobian(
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
