//! `rodyn models`: the bundled models.

use crate::output::{print_models, stdout_result};
use anyhow::Result;
use clap::Args;
use std::io::Write;

/// The arguments of `rodyn models`.
#[derive(Args)]
pub struct ModelsArgs {
    #[arg(long)]
    json: bool,
}

/// Runs `rodyn models`, writing to `w`.
pub fn run(w: &mut dyn Write, a: ModelsArgs) -> Result<()> {
    stdout_result(print_models(w, a.json))
}
