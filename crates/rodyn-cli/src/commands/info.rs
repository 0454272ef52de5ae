//! `rodyn info MODEL`: degrees of freedom, joints, links, frames and joint dynamics.

use crate::args::ModelArgs;
use crate::load::load;
use crate::output::{print_info, stdout_result};
use anyhow::Result;
use clap::Args;
use std::io::Write;

/// The arguments of `rodyn info`.
#[derive(Args)]
pub struct InfoArgs {
    #[command(flatten)]
    m: ModelArgs,
}

/// Runs `rodyn info`, writing to `w`.
pub fn run(w: &mut dyn Write, a: InfoArgs) -> Result<()> {
    let model = load(&a.m)?;
    stdout_result(print_info(w, &model, a.m.json))
}
