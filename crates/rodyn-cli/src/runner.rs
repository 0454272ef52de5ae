//! A command that maps states to one [`Quantity`]: one state from the flags, evaluated and
//! printed, or a CSV of states (`--states`) through the batch engine.

use crate::args::{Block, ModelArgs, StateArgs, WrenchArgs};
use crate::batch;
use crate::compute::{Quantity, Workspace};
use crate::load::{load, single_state};
use crate::loads::Loads;
use crate::output::{print_quantity, stdout_result};
use anyhow::Result;
use std::io::Write;

/// Loads the model of `m`, then evaluates `quantity` at the state of `s` (printed to `w`) or
/// over its `--states` file (written as CSV), with the external wrenches of `wr`.
pub fn run_quantity(
    w: &mut dyn Write,
    m: &ModelArgs,
    s: &StateArgs,
    quantity: Quantity,
    wr: &WrenchArgs,
) -> Result<()> {
    let model = load(m)?;
    let loads = Loads::parse(&model, wr)?;
    let blocks = quantity.inputs();
    if s.states.is_some() {
        let given: Vec<&str> = [
            (Block::Q, &s.q),
            (Block::Qd, &s.qd),
            (Block::Qdd, &s.qdd),
            (Block::Tau, &s.tau),
        ]
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(b, _)| b.flag())
        .collect();
        anyhow::ensure!(
            given.is_empty(),
            "--states cannot be combined with --{}",
            given.join(", --")
        );
    }
    if let Some(path) = &s.states {
        return batch::run(&model, quantity, loads.as_ref(), path, s.output.as_deref());
    }
    let input = single_state(&model, s, blocks, &[])?;
    let mut ws = Workspace::new(&model, quantity, loads.as_ref());
    let mut out = vec![0.0; quantity.output_len(model.nv())];
    quantity
        .eval(&model, &mut ws, &input, &mut out)
        .map_err(anyhow::Error::msg)?;
    stdout_result(print_quantity(w, &model, quantity, &out, m.json))
}
