//! A command's model and single state: loading the model (bundled name or file, `--gravity`,
//! its warnings on stderr), the state vectors from the flags checked against it, and a frame
//! looked up by name.

use crate::args::{Block, ModelArgs, StateArgs};
use crate::text::{clean, clean_line};
use anyhow::{bail, Result};
use rodyn::Model;
use std::io::{self, Write};

/// The model of `m`, with its `--gravity`; its warnings go to stderr.
pub fn load(m: &ModelArgs) -> Result<Model> {
    let mut model = rodyn::bundled::load_model(&m.model)?;
    if let Some(g) = m.gravity {
        model = model.with_gravity(g.into())?;
    }
    for w in model.warnings() {
        warn(w);
    }
    Ok(model)
}

/// A warning on stderr (escaped; a failing stderr is not an error).
pub fn warn(w: &str) {
    let _ = writeln!(io::stderr(), "warning: {}", clean_line(w));
}

/// The single state the command needs, each vector checked against the model: the `blocks`
/// one after the other; a block missing from the flags is zero if it is in `defaults_zero` (or
/// the model has no joints), an error otherwise.
pub fn single_state(model: &Model, s: &StateArgs, blocks: &[Block], defaults_zero: &[Block]) -> Result<Vec<f64>> {
    let mut flat = Vec::with_capacity(blocks.len() * model.nv());
    for b in blocks {
        let v = match b {
            Block::Q => &s.q,
            Block::Qd => &s.qd,
            Block::Qdd => &s.qdd,
            Block::Tau => &s.tau,
        };
        let v = match v {
            Some(v) => v.0.clone(),
            None if defaults_zero.contains(b) || model.nv() == 0 => vec![0.0; model.nv()],
            None => bail!(
                "missing --{} (or --states IN.csv): {} values for {}",
                b.flag(),
                model.nv(),
                model.name()
            ),
        };
        model.check_vector(&format!("--{}", b.flag()), &v)?;
        flat.extend(v);
    }
    Ok(flat)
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
