//! `rodyn derivatives`: the analytical derivatives of inverse dynamics (∂τ/∂q, ∂τ/∂q̇, from q,
//! q̇, q̈) or of forward dynamics (∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ = ∂q̈/∂τ, from q, q̇, τ), for one state
//! or a CSV of states. Matrices are n × n, entry [i][j] = ∂out_i/∂in_j; batch columns are
//! row-major, `{name}{i}_{j}`.

use crate::compute::{Block, Quantity};
use crate::jacobian::Convention;
use crate::text::clean;
use crate::wrench::WrenchArgs;
use crate::{BatchArgs, ModelArgs, QArg, QdArg, QddArg, StateArgs, TauArg};
use anyhow::{bail, Result};
use nalgebra::DMatrix;
use rodyn::algorithms as alg;
use rodyn::spatial::Force;
use rodyn::{Data, Model};
use serde_json::{json, Map, Value};
use std::io::{self, Write};

/// Which dynamics are differentiated.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Dynamics {
    /// Inverse dynamics τ(q, q̇, q̈): ∂τ/∂q, ∂τ/∂q̇ (needs q, qd, qdd)
    Inverse,
    /// Forward dynamics q̈(q, q̇, τ): ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ (needs q, qd, tau)
    Forward,
}

/// One output matrix: JSON key (also the CSV column prefix) and the text title.
struct Output {
    key: &'static str,
    title: &'static str,
}

const INVERSE: [Output; 2] = [
    Output {
        key: "dtau_dq",
        title: "dtau/dq (entry i,j = ∂tau_i/∂q_j; N·m/rad, N/m, N/rad or N·m/m by joint types)",
    },
    Output {
        key: "dtau_dqd",
        title: "dtau/dqd (entry i,j = ∂tau_i/∂qd_j; N·m·s/rad, N·s/m, ... by joint types)",
    },
];

const FORWARD: [Output; 3] = [
    Output {
        key: "dqdd_dq",
        title: "dqdd/dq (entry i,j = ∂qdd_i/∂q_j; 1/s², per joint-type units)",
    },
    Output {
        key: "dqdd_dqd",
        title: "dqdd/dqd (entry i,j = ∂qdd_i/∂qd_j; 1/s, per joint-type units)",
    },
    Output {
        key: "minv",
        title: "M(q)^-1 (= ∂qdd/∂tau; inverse mass matrix)",
    },
];

impl Dynamics {
    fn outputs(self) -> &'static [Output] {
        match self {
            Dynamics::Inverse => &INVERSE,
            Dynamics::Forward => &FORWARD,
        }
    }

    /// The input blocks, in the order [`Dynamics::eval`] reads them.
    pub fn inputs(self) -> &'static [Block] {
        match self {
            Dynamics::Inverse => &[Block::Q, Block::Qd, Block::Qdd],
            Dynamics::Forward => &[Block::Q, Block::Qd, Block::Tau],
        }
    }

    /// Values per state of the result: the matrices one after the other, each row-major.
    pub fn output_len(self, n: usize) -> usize {
        self.outputs().len() * n * n
    }

    /// CSV header of the batch output: `dtau_dq1_1..dtau_dqn_n,dtau_dqd1_1..` (inverse) or
    /// `dqdd_dq1_1..,dqdd_dqd1_1..,minv1_1..` (forward).
    pub fn output_header(self, n: usize) -> Vec<String> {
        self.outputs()
            .iter()
            .flat_map(|o| (1..=n).flat_map(move |i| (1..=n).map(move |j| format!("{}{i}_{j}", o.key))))
            .collect()
    }

    /// The derivatives at one state (`input`: the blocks of [`Dynamics::inputs`]) into `out`.
    /// A result that is not finite is an error naming its first bad entry.
    ///
    /// `fext`: external forces on the bodies (body frames), held fixed in the bodies.
    pub fn eval(
        self,
        model: &Model,
        data: &mut Data,
        input: &[f64],
        fext: Option<&[Force]>,
        out: &mut [f64],
    ) -> Result<(), String> {
        let n = model.nv();
        let block = |k: usize| &input[k * n..(k + 1) * n];
        let nn = n * n;
        match self {
            Dynamics::Inverse => {
                let (dq, dqd) = match fext {
                    None => alg::rnea_derivatives(model, data, block(0), block(1), block(2)),
                    Some(f) => alg::rnea_derivatives_with_forces(model, data, block(0), block(1), block(2), f),
                };
                copy_row_major(dq, &mut out[..nn]);
                copy_row_major(dqd, &mut out[nn..]);
            }
            Dynamics::Forward => {
                let (dq, dqd, minv) = match fext {
                    None => alg::aba_derivatives(model, data, block(0), block(1), block(2)),
                    Some(f) => alg::aba_derivatives_with_forces(model, data, block(0), block(1), block(2), f),
                };
                copy_row_major(dq, &mut out[..nn]);
                copy_row_major(dqd, &mut out[nn..2 * nn]);
                copy_row_major(minv, &mut out[2 * nn..]);
            }
        }
        let Some(k) = out.iter().position(|x| !x.is_finite()) else {
            return Ok(());
        };
        let what = match self {
            Dynamics::Inverse => "the inverse-dynamics derivatives",
            Dynamics::Forward => "the forward-dynamics derivatives",
        };
        let (o, e) = (&self.outputs()[k / nn], k % nn);
        let head = format!("{what}: not finite ({}{}_{} = {})", o.key, e / n + 1, e % n + 1, out[k]);
        if self == Dynamics::Forward && alg::crba(model, data, block(0)).iter().all(|x| x.is_finite()) {
            return Err(format!(
                "{head}; the mass matrix M(q) is singular or too ill-conditioned here (massless links?), \
                 or the state is too large for f64"
            ));
        }
        Err(format!("{head}; the state or the model is too large for f64"))
    }
}

fn copy_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = m[(i, j)];
        }
    }
}

/// The arguments of `rodyn derivatives`.
#[derive(clap::Args)]
pub struct DerivativesArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    #[command(flatten)]
    qdd: QddArg,
    #[command(flatten)]
    tau: TauArg,
    #[command(flatten)]
    b: BatchArgs,
    /// Which dynamics to differentiate; with --states it is required, otherwise --qdd means
    /// inverse and --tau forward
    #[arg(long, value_enum)]
    dynamics: Option<Dynamics>,
    #[command(flatten)]
    w: WrenchArgs,
}

/// Runs `rodyn derivatives`: one state (from the flags) or a batch (`--states`).
pub fn run(w: &mut dyn Write, a: DerivativesArgs) -> Result<()> {
    let given = match (&a.qdd.qdd, &a.tau.tau) {
        (Some(_), Some(_)) => bail!("give --qdd (inverse dynamics) or --tau (forward dynamics), not both"),
        (Some(_), None) => Some(Dynamics::Inverse),
        (None, Some(_)) => Some(Dynamics::Forward),
        (None, None) => None,
    };
    let dynamics = match (a.dynamics, given, &a.b.states) {
        (Some(d), Some(g), _) if d != g => bail!(
            "--dynamics {} does not match --{} (which differentiates {} dynamics)",
            flag(d),
            if g == Dynamics::Inverse { "qdd" } else { "tau" },
            flag(g)
        ),
        (Some(d), _, _) | (None, Some(d), None) => d,
        (None, _, Some(_)) => {
            bail!("--states needs --dynamics inverse (columns q, qd, qdd) or --dynamics forward (columns q, qd, tau)")
        }
        (None, None, None) => {
            bail!("missing --qdd (derivatives of inverse dynamics) or --tau (derivatives of forward dynamics)")
        }
    };
    if !a.w.wrench.is_empty() && a.w.wrench_convention != Convention::Local {
        bail!(
            "--wrench with derivatives needs --wrench-convention local: the derivatives hold each wrench fixed \
             in its frame, while a world-aligned or world wrench turns with q in the body frames, a dependence \
             they do not include"
        );
    }
    let s = StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), Some(a.tau), Some(a.b));
    crate::run_quantity(w, &a.m, &s, Quantity::Derivatives(dynamics), &a.w)
}

fn flag(d: Dynamics) -> &'static str {
    match d {
        Dynamics::Inverse => "inverse",
        Dynamics::Forward => "forward",
    }
}

/// The result of one state: the matrices as JSON rows (keys of [`Dynamics::output_header`]'s
/// prefixes, with `joints`) or as text tables.
pub fn print(w: &mut dyn Write, model: &Model, d: Dynamics, out: &[f64], json: bool) -> io::Result<()> {
    let n = model.nv();
    let nn = n * n;
    let matrix = |k: usize| DMatrix::from_row_slice(n, n, &out[k * nn..(k + 1) * nn]);
    if json {
        let mut obj = Map::new();
        let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        obj.insert("joints".into(), json!(names));
        for (k, o) in d.outputs().iter().enumerate() {
            let m = matrix(k);
            let rows: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| m[(i, j)]).collect()).collect();
            obj.insert(o.key.into(), json!(rows));
        }
        serde_json::to_writer_pretty(&mut *w, &Value::Object(obj))?;
        return writeln!(w);
    }
    let names: Vec<String> = model.joints().iter().map(|j| clean(&j.name)).collect();
    writeln!(w, "joints (rows and columns in this order): {}", names.join(", "))?;
    for (k, o) in d.outputs().iter().enumerate() {
        writeln!(w, "{}", o.title)?;
        let m = matrix(k);
        if n == 0 {
            writeln!(w, "  (0 × 0: no joints)")?;
        }
        for i in 0..n {
            let row: Vec<String> = (0..n)
                .map(|j| format!("{:>14}", crate::output::num(m[(i, j)])))
                .collect();
            writeln!(w, "  {}", row.join(" "))?;
        }
    }
    Ok(())
}
