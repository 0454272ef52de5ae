//! `rodyn kinematics`: world poses of the model's frames (all of them, or one with `--frame`),
//! singly or over a CSV of states.

use crate::args::{BatchArgs, Block, ModelArgs, QArg, StateArgs};
use crate::batch;
use crate::compute::{FrameQuantity, Quantity};
use crate::load::{find_frame, load, single_state};
use crate::output::{print_frame_pose, print_frame_poses, stdout_result};
use crate::text::clean;
use anyhow::{bail, Result};
use clap::Args;
use rodyn::kinematics::{forward_kinematics, KinematicsData};
use std::io::Write;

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

/// Runs `rodyn kinematics`, writing to `w`.
pub fn run(w: &mut dyn Write, a: KinematicsArgs) -> Result<()> {
    let model = load(&a.m)?;
    let frame = a.frame.as_deref().map(|f| find_frame(&model, f)).transpose()?;
    let s = StateArgs::new(Some(a.q), None, None, None, Some(a.b));
    if let Some(path) = &s.states {
        anyhow::ensure!(s.q.is_none(), "--states cannot be combined with --q");
        let Some(frame) = frame else {
            bail!("--states needs --frame NAME (the batch output has one frame's pose per state)");
        };
        let quantity = Quantity::Frame(FrameQuantity::Pose { frame });
        return batch::run(&model, quantity, None, path, s.output.as_deref());
    }
    let q = single_state(&model, &s, &[Block::Q], &[])?;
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
    stdout_result(match frame {
        Some(f) => print_frame_pose(w, &model, f, &poses[f], a.m.json),
        None => print_frame_poses(w, &model, &poses, a.m.json),
    })
}
