//! `rodyn derivatives`: the analytical derivatives of inverse dynamics (∂τ/∂q, ∂τ/∂q̇, from q,
//! q̇, q̈) or of forward dynamics (∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ = ∂q̈/∂τ, from q, q̇, τ), for one state
//! or a CSV of states. Matrices are n × n, entry \[i\]\[j\] = ∂out_i/∂in_j; batch columns are
//! row-major, `{name}{i}_{j}`.

use crate::args::{BatchArgs, ModelArgs, QArg, QdArg, QddArg, StateArgs, TauArg, WrenchArgs};
use crate::compute::{Dynamics, Quantity};
use crate::runner::run_quantity;
use anyhow::{bail, Result};
use rodyn::kinematics::FrameConvention;
use std::io::Write;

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
    if !a.w.wrench.is_empty() && a.w.wrench_convention != FrameConvention::Local {
        bail!(
            "--wrench with derivatives needs --wrench-convention local: the derivatives hold each wrench fixed \
             in its frame, while a world-aligned or world wrench turns with q in the body frames, a dependence \
             they do not include"
        );
    }
    let s = StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), Some(a.tau), Some(a.b));
    run_quantity(w, &a.m, &s, Quantity::Derivatives(dynamics), &a.w)
}

fn flag(d: Dynamics) -> &'static str {
    match d {
        Dynamics::Inverse => "inverse",
        Dynamics::Forward => "forward",
    }
}
