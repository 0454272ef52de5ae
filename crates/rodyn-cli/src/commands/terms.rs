//! `rodyn terms`: the lecture's breakdown τ = D q̈ + h + C of one state, with K and P.

use crate::args::{Block, ModelArgs, QArg, QdArg, QddArg, StateArgs};
use crate::compute::Terms;
use crate::load::{load, single_state};
use crate::output::{print_terms, stdout_result};
use anyhow::Result;
use clap::Args;
use std::io::Write;

/// The arguments of `rodyn terms`.
#[derive(Args)]
pub struct TermsArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    #[command(flatten)]
    qdd: QddArg,
}

/// Runs `rodyn terms` (q̈ defaults to 0), writing to `w`.
pub fn run(w: &mut dyn Write, a: TermsArgs) -> Result<()> {
    let s = StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), None, None);
    let model = load(&a.m)?;
    let input = single_state(&model, &s, &[Block::Q, Block::Qd, Block::Qdd], &[Block::Qdd])?;
    let terms = Terms::compute(&model, &input).map_err(anyhow::Error::msg)?;
    stdout_result(print_terms(w, &model, &input, &terms, a.m.json))
}
