//! The commands that map states to one dynamics quantity, for one state or a CSV of states:
//! `inverse`, `forward`, `mass-matrix`, `coriolis`, `gravity` and `energy` (one generic
//! command, [`run_quantity`], with each one's flags and algorithm choice).

use crate::args::{BatchArgs, ModelArgs, QArg, QdArg, QddArg, StateArgs, TauArg, WrenchArgs};
use crate::compute::Quantity;
use crate::runner::run_quantity;
use anyhow::Result;
use clap::{Args, ValueEnum};
use std::io::Write;

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum InverseAlgo {
    /// Recursive Newton–Euler, O(n)
    Rnea,
    /// The lecture's Lagrange–Euler formulation
    LagrangeEuler,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum ForwardAlgo {
    /// Articulated-body algorithm, O(n)
    Aba,
    /// Mass matrix (CRBA) and its Cholesky factorisation
    Cholesky,
}

#[derive(Copy, Clone, ValueEnum, PartialEq, Eq, Debug)]
pub enum MassAlgo {
    /// Composite-rigid-body algorithm
    Crba,
    /// The lecture's Lagrange–Euler D_ic = Σ_j Tr(U_jc J_j U_jiᵀ)
    LagrangeEuler,
}

/// The arguments of `rodyn inverse`.
#[derive(Args)]
pub struct InverseArgs {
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
    #[arg(long, value_enum, default_value = "rnea")]
    algo: InverseAlgo,
    #[command(flatten)]
    w: WrenchArgs,
}

/// The arguments of `rodyn forward`.
#[derive(Args)]
pub struct ForwardArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    #[command(flatten)]
    tau: TauArg,
    #[command(flatten)]
    b: BatchArgs,
    #[arg(long, value_enum, default_value = "aba")]
    algo: ForwardAlgo,
    #[command(flatten)]
    w: WrenchArgs,
}

/// The arguments of `rodyn mass-matrix`.
#[derive(Args)]
pub struct MassMatrixArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    b: BatchArgs,
    #[arg(long, value_enum, default_value = "crba")]
    algo: MassAlgo,
}

/// The arguments of `rodyn coriolis` and `rodyn energy` (q and q̇).
#[derive(Args)]
pub struct QQdArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    qd: QdArg,
    #[command(flatten)]
    b: BatchArgs,
}

/// The arguments of `rodyn gravity` (q only).
#[derive(Args)]
pub struct QOnlyArgs {
    #[command(flatten)]
    m: ModelArgs,
    #[command(flatten)]
    q: QArg,
    #[command(flatten)]
    b: BatchArgs,
}

/// Runs `rodyn inverse`.
pub fn inverse(w: &mut dyn Write, a: InverseArgs) -> Result<()> {
    anyhow::ensure!(
        a.w.wrench.is_empty() || a.algo == InverseAlgo::Rnea,
        "--wrench needs --algo rnea (the Lagrange–Euler engine takes no external forces)"
    );
    run_quantity(
        w,
        &a.m,
        &StateArgs::new(Some(a.q), Some(a.qd), Some(a.qdd), None, Some(a.b)),
        Quantity::Inverse {
            lagrange_euler: a.algo == InverseAlgo::LagrangeEuler,
        },
        &a.w,
    )
}

/// Runs `rodyn forward`.
pub fn forward(w: &mut dyn Write, a: ForwardArgs) -> Result<()> {
    anyhow::ensure!(
        a.w.wrench.is_empty() || a.algo == ForwardAlgo::Aba,
        "--wrench needs --algo aba (the Cholesky path takes no external forces)"
    );
    run_quantity(
        w,
        &a.m,
        &StateArgs::new(Some(a.q), Some(a.qd), None, Some(a.tau), Some(a.b)),
        Quantity::Forward {
            cholesky: a.algo == ForwardAlgo::Cholesky,
        },
        &a.w,
    )
}

/// Runs `rodyn mass-matrix`.
pub fn mass_matrix(w: &mut dyn Write, a: MassMatrixArgs) -> Result<()> {
    run_quantity(
        w,
        &a.m,
        &StateArgs::new(Some(a.q), None, None, None, Some(a.b)),
        Quantity::MassMatrix {
            lagrange_euler: a.algo == MassAlgo::LagrangeEuler,
        },
        &WrenchArgs::none(),
    )
}

/// Runs `rodyn coriolis`.
pub fn coriolis(w: &mut dyn Write, a: QQdArgs) -> Result<()> {
    q_qd(w, a, Quantity::Coriolis)
}

/// Runs `rodyn energy`.
pub fn energy(w: &mut dyn Write, a: QQdArgs) -> Result<()> {
    q_qd(w, a, Quantity::Energy)
}

/// A quantity of q and q̇ (coriolis, energy).
fn q_qd(w: &mut dyn Write, a: QQdArgs, quantity: Quantity) -> Result<()> {
    run_quantity(
        w,
        &a.m,
        &StateArgs::new(Some(a.q), Some(a.qd), None, None, Some(a.b)),
        quantity,
        &WrenchArgs::none(),
    )
}

/// Runs `rodyn gravity`.
pub fn gravity(w: &mut dyn Write, a: QOnlyArgs) -> Result<()> {
    run_quantity(
        w,
        &a.m,
        &StateArgs::new(Some(a.q), None, None, None, Some(a.b)),
        Quantity::Gravity,
        &WrenchArgs::none(),
    )
}
