//! `rodyn regressor`: the joint-torque regressor Y(q, q̇, q̈) with τ = Y π (n × 10·n, π the
//! model's inertial parameters, 10 per body), in Pinocchio's parametrisation or the lecture's
//! pseudo-inertia one; one state from flags, or a batch of states.
//!
//! Batch CSV (`--states IN.csv`, columns q1..qn, qd1..qdn, qdd1..qddn found by name): one row per
//! state, the n × 10n matrix row-major, columns `y{i}_{k}` = ∂τ_i/∂π_k (i = 1..n joints, k =
//! 1..10n parameters, body b's at k = 10(b−1)+1..10b), the names of Pinocchio's oracle; with
//! `--params pseudo-inertia` the columns are `yj{i}_{k}` = ∂τ_i/∂vec(J)_k.

use crate::batch::StatesReader;
use crate::compute::Block;
use crate::outfile::Sink;
use crate::output::num;
use crate::text::clean;
use anyhow::{bail, ensure, Result};
use clap::{Args, ValueEnum};
use nalgebra::DMatrix;
use rayon::prelude::*;
use rodyn::algorithms as alg;
use rodyn::parameters::{pseudo_inertia_entries_from_parameters, PARAMETER_NAMES, PSEUDO_INERTIA_NAMES};
use rodyn::{Data, Model};
use serde_json::json;
use std::io::Write;
use std::path::Path;

/// The parametrisation of the bodies' inertial parameters.
#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum Params {
    /// π = [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] per body, c and I in the body frame,
    /// I about its origin (Pinocchio's order)
    Pinocchio,
    /// The 10 entries [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of the lecture's
    /// pseudo-inertia J = ∫ r rᵀ dm per body (body frame)
    PseudoInertia,
}

impl Params {
    fn key(self) -> &'static str {
        match self {
            Params::Pinocchio => "pinocchio",
            Params::PseudoInertia => "pseudo-inertia",
        }
    }

    fn names(self) -> [&'static str; 10] {
        match self {
            Params::Pinocchio => PARAMETER_NAMES,
            Params::PseudoInertia => PSEUDO_INERTIA_NAMES,
        }
    }

    /// The batch CSV column prefix.
    fn prefix(self) -> &'static str {
        match self {
            Params::Pinocchio => "y",
            Params::PseudoInertia => "yj",
        }
    }

    /// The model's parameters in this parametrisation (10·n values).
    fn of(self, model: &Model) -> Vec<f64> {
        let pi = model.parameters();
        match self {
            Params::Pinocchio => pi,
            Params::PseudoInertia => pi
                .chunks_exact(10)
                .flat_map(|p| pseudo_inertia_entries_from_parameters(p.try_into().expect("10 per body")))
                .collect(),
        }
    }

    /// The regressor of one state into `data.regressor`.
    fn eval<'a>(self, model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> &'a DMatrix<f64> {
        match self {
            Params::Pinocchio => alg::regressor(model, data, q, qd, qdd),
            Params::PseudoInertia => alg::pseudo_inertia_regressor(model, data, q, qd, qdd),
        }
    }
}

/// `rodyn regressor` arguments.
#[derive(Args)]
pub struct RegressorArgs {
    #[command(flatten)]
    m: crate::ModelArgs,
    #[command(flatten)]
    q: crate::QArg,
    #[command(flatten)]
    qd: crate::QdArg,
    #[command(flatten)]
    qdd: crate::QddArg,
    #[command(flatten)]
    b: crate::BatchArgs,
    /// Parametrisation of the inertial parameters
    #[arg(long, value_enum, default_value = "pinocchio")]
    params: Params,
}

/// `Err` naming the first non-finite entry of the row-major n × 10n regressor.
fn check_finite(prefix: &str, n: usize, row_major: impl Iterator<Item = f64>) -> Result<(), String> {
    for (k, x) in row_major.enumerate() {
        if !x.is_finite() {
            return Err(format!(
                "regressor: not finite ({prefix}{}_{} = {x}); the state or the model is too large for f64",
                k / (10 * n) + 1,
                k % (10 * n) + 1
            ));
        }
    }
    Ok(())
}

/// The row-major entries of a matrix.
fn row_major(y: &DMatrix<f64>) -> impl Iterator<Item = f64> + '_ {
    (0..y.nrows()).flat_map(move |i| (0..y.ncols()).map(move |k| y[(i, k)]))
}

/// Runs `rodyn regressor`.
pub fn run(w: &mut dyn Write, a: RegressorArgs) -> Result<()> {
    let model = crate::load(&a.m)?;
    let s = crate::StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), None, Some(a.b));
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
    let input = crate::single_state(&model, &s, &[Block::Q, Block::Qd, Block::Qdd], &[])?;
    let n = model.nv();
    let (q, qd, qdd) = (&input[..n], &input[n..2 * n], &input[2 * n..]);
    let mut data = Data::new(&model);
    let y = a.params.eval(&model, &mut data, q, qd, qdd).clone();
    check_finite(a.params.prefix(), n, row_major(&y)).map_err(anyhow::Error::msg)?;
    let params = a.params.of(&model);
    let tau = &y * nalgebra::DVector::from_column_slice(&params);
    let out = if a.m.json {
        print_json(w, &model, a.params, &y, &params, tau.as_slice())
    } else {
        print_text(w, &model, a.params, &y, &params, tau.as_slice())
    };
    crate::stdout_result(out)
}

fn print_json(
    w: &mut dyn Write,
    model: &Model,
    params: Params,
    y: &DMatrix<f64>,
    pi: &[f64],
    tau: &[f64],
) -> std::io::Result<()> {
    let rows: Vec<Vec<f64>> = (0..y.nrows()).map(|i| y.row(i).iter().copied().collect()).collect();
    let v = json!({
        "model": model.name(),
        "parametrisation": params.key(),
        "parameter_names": params.names(),
        "bodies": model.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        "regressor": rows,
        "parameters": pi,
        "tau": tau,
    });
    serde_json::to_writer_pretty(&mut *w, &v)?;
    writeln!(w)
}

/// Per body: its parameters, then its 10 columns of Y (one row per joint), then τ = Y π.
fn print_text(
    w: &mut dyn Write,
    model: &Model,
    params: Params,
    y: &DMatrix<f64>,
    pi: &[f64],
    tau: &[f64],
) -> std::io::Result<()> {
    let n = model.nv();
    writeln!(
        w,
        "regressor Y ({n} × {}), τ = Y π, parameters: {} (body frames; kg, kg·m, kg·m²)",
        10 * n,
        params.key()
    )?;
    if n == 0 {
        return writeln!(w, "  (no joints)");
    }
    let names: Vec<String> = model.joints().iter().map(|j| clean(&j.name)).collect();
    let width = names.iter().map(|s| s.chars().count()).max().unwrap_or(4).max(5);
    for (b, body) in names.iter().enumerate() {
        writeln!(w, "body {} (moved by joint `{body}`)", b + 1)?;
        let head: Vec<String> = params.names().iter().map(|p| format!("{p:>14}")).collect();
        writeln!(w, "  {:<width$}  {}", "", head.join(" "))?;
        let values: Vec<String> = pi[10 * b..10 * b + 10]
            .iter()
            .map(|x| format!("{:>14}", num(*x)))
            .collect();
        writeln!(w, "  {:<width$}  {}", "π", values.join(" "))?;
        for (i, joint) in names.iter().enumerate() {
            let row: Vec<String> = (0..10).map(|c| format!("{:>14}", num(y[(i, 10 * b + c)]))).collect();
            writeln!(w, "  {joint:<width$}  {}", row.join(" "))?;
        }
    }
    writeln!(w, "τ = Y π (N·m or N)")?;
    for (name, t) in names.iter().zip(tau) {
        writeln!(w, "  {name:<width$}  {:>16}", num(*t))?;
    }
    Ok(())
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
                || Data::new(model),
                |data, s| {
                    let y = params.eval(model, data, &s[..n], &s[n..2 * n], &s[2 * n..]);
                    check_finite(p, n, row_major(y))?;
                    let mut line = String::with_capacity(10 * n * n * 20);
                    let mut buf = ryu::Buffer::new();
                    for (k, x) in row_major(y).enumerate() {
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
