//! `rodyn regressor`: the joint-torque regressor Y(q, q̇, q̈) with τ = Y π (n × 10·n, π the
//! model's inertial parameters, 10 per body), in Pinocchio's parametrisation or the lecture's
//! pseudo-inertia one; one state from flags, or a batch of states.
//!
//! Batch CSV (`--states IN.csv`, columns q1..qn, qd1..qdn, qdd1..qddn found by name): one row per
//! state, the n × 10n matrix row-major, columns `y{i}_{k}` = ∂τ_i/∂π_k (i = 1..n joints, k =
//! 1..10n parameters, body b's at k = 10(b−1)+1..10b), the names of Pinocchio's oracle; with
//! `--params pseudo-inertia` the columns are `yj{i}_{k}` = ∂τ_i/∂vec(J)_k.

use crate::args::{BatchArgs, Block, ModelArgs, QArg, QdArg, QddArg, StateArgs};
use crate::batch::StatesReader;
use crate::compute::Params;
use crate::load::{load, single_state};
use crate::outfile::Sink;
use crate::output::{print_regressor, stdout_result};
use crate::text::clean;
use anyhow::{bail, ensure, Result};
use clap::Args;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use rodyn::{Data, Model};
use std::io::Write;
use std::path::Path;

/// `rodyn regressor` arguments.
#[derive(Args)]
pub struct RegressorArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    #[command(flatten)]
    qdd: QddArg,
    #[command(flatten)]
    b: BatchArgs,
    /// Parametrisation of the inertial parameters
    #[arg(long, value_enum, default_value = "pinocchio")]
    params: Params,
}

/// Runs `rodyn regressor`.
pub fn run(w: &mut dyn Write, a: RegressorArgs) -> Result<()> {
    let model = load(&a.m)?;
    let s = StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), None, Some(a.b));
    if let Some(path) = &s.states {
        let given: Vec<&str> = [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd)]
            .iter()
            .filter(|(_, v)| v.is_some())
            .map(|(f, _)| *f)
            .collect();
        ensure!(
            given.is_empty(),
            "--states cannot be combined with --{}",
            given.join(", --")
        );
        return run_batch(&model, a.params, path, s.output.as_deref());
    }
    let input = single_state(&model, &s, &[Block::Q, Block::Qd, Block::Qdd], &[])?;
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut y = vec![0.0; 10 * n * n];
    a.params
        .eval_into(&model, &mut data, &input, &mut y)
        .map_err(anyhow::Error::msg)?;
    let y = DMatrix::from_row_slice(n, 10 * n, &y);
    let params = a.params.of(&model);
    let tau = &y * DVector::from_column_slice(&params);
    stdout_result(print_regressor(
        w,
        &model,
        a.params,
        &y,
        &params,
        tau.as_slice(),
        a.m.json,
    ))
}

/// States per parallel chunk of the batch.
const CHUNK: usize = 512;

/// The regressor of every state of `input`, as CSV rows, to `output` (stdout by default): a
/// regular file is written whole or not at all.
fn run_batch(model: &Model, params: Params, input: &Path, output: Option<&Path>) -> Result<()> {
    let n = model.nv();
    if n == 0 {
        bail!(
            "{} has no joints: the batch output would have no columns",
            clean(model.name())
        );
    }
    let mut reader = StatesReader::open(input, &["q", "qd", "qdd"], n)?;
    let mut sink = Sink::new(output, input)?;
    match reader
        .read_all()
        .and_then(|states| write_batch(model, params, input, &states, &mut sink))
    {
        Ok(()) => sink.finish(),
        Err(e) => {
            sink.abandon();
            Err(e)
        }
    }
}

fn write_batch(model: &Model, params: Params, input: &Path, states: &[f64], sink: &mut Sink) -> Result<()> {
    let n = model.nv();
    let p = params.prefix();
    let header: Vec<String> = (1..=n)
        .flat_map(|i| (1..=10 * n).map(move |k| format!("{p}{i}_{k}")))
        .collect();
    sink.write_all(format!("{}\n", header.join(",")).as_bytes())?;
    let all: Vec<&[f64]> = states.chunks_exact(3 * n).collect();
    for (c, chunk) in all.chunks(CHUNK).enumerate() {
        let lines: Vec<Result<String, String>> = chunk
            .par_iter()
            .map_init(
                || (Data::new(model), vec![0.0; 10 * n * n]),
                |(data, y), s| {
                    params.eval_into(model, data, s, y)?;
                    let mut line = String::with_capacity(10 * n * n * 20);
                    let mut buf = ryu::Buffer::new();
                    for (k, &x) in y.iter().enumerate() {
                        if k > 0 {
                            line.push(',');
                        }
                        line.push_str(buf.format(x));
                    }
                    line.push('\n');
                    Ok(line)
                },
            )
            .collect();
        for (k, line) in lines.into_iter().enumerate() {
            let line = line.map_err(|e| anyhow::anyhow!("{}: state {}: {e}", input.display(), c * CHUNK + k + 1))?;
            sink.write_all(line.as_bytes())?;
        }
    }
    Ok(())
}
