//! What each command computes from one state: shared by the single-state and batch paths.

use rodyn::algorithms as alg;
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::{Data, Model};

/// A block of n joint values in an input state.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Block {
    Q,
    Qd,
    Qdd,
    Tau,
}

impl Block {
    /// The command-line flag, which is also the CSV column prefix.
    pub fn flag(self) -> &'static str {
        match self {
            Block::Q => "q",
            Block::Qd => "qd",
            Block::Qdd => "qdd",
            Block::Tau => "tau",
        }
    }
}

/// A quantity computed per state.
#[derive(Copy, Clone, Debug)]
pub enum Quantity {
    Inverse { lagrange_euler: bool },
    Forward { cholesky: bool },
    MassMatrix { lagrange_euler: bool },
    Coriolis,
    Gravity,
    Energy,
}

/// Per-thread scratch space of every algorithm.
pub struct Workspace {
    pub data: Data,
    pub le: LeData<f64>,
}

impl Workspace {
    pub fn new(model: &Model) -> Self {
        Workspace {
            data: Data::new(model),
            le: LeData::new(model),
        }
    }
}

impl Quantity {
    pub fn inputs(self) -> &'static [Block] {
        match self {
            Quantity::Inverse { .. } => &[Block::Q, Block::Qd, Block::Qdd],
            Quantity::Forward { .. } => &[Block::Q, Block::Qd, Block::Tau],
            Quantity::MassMatrix { .. } | Quantity::Gravity => &[Block::Q],
            Quantity::Coriolis | Quantity::Energy => &[Block::Q, Block::Qd],
        }
    }

    pub fn output_len(self, n: usize) -> usize {
        match self {
            Quantity::Inverse { .. } | Quantity::Forward { .. } | Quantity::Gravity => n,
            Quantity::MassMatrix { .. } | Quantity::Coriolis => n * n,
            Quantity::Energy => 2,
        }
    }

    /// CSV header of the batch output.
    pub fn output_header(self, n: usize) -> Vec<String> {
        let vector = |p: &str| (1..=n).map(|i| format!("{p}{i}")).collect();
        let matrix = |p: &str| {
            (1..=n)
                .flat_map(|i| (1..=n).map(move |j| (i, j)))
                .map(|(i, j)| format!("{p}{i}_{j}"))
                .collect()
        };
        match self {
            Quantity::Inverse { .. } | Quantity::Gravity => vector("tau"),
            Quantity::Forward { .. } => vector("qdd"),
            Quantity::MassMatrix { .. } => matrix("m"),
            Quantity::Coriolis => matrix("c"),
            Quantity::Energy => vec!["kinetic".into(), "potential".into()],
        }
    }

    /// Computes the quantity for one state (`input`: the blocks of [`Quantity::inputs`] one
    /// after the other) into `out`. Matrices are row-major.
    pub fn eval(self, model: &Model, ws: &mut Workspace, input: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = model.nv();
        let block = |k: usize| &input[k * n..(k + 1) * n];
        match self {
            Quantity::Inverse { lagrange_euler: false } => {
                out.copy_from_slice(alg::rnea(model, &mut ws.data, block(0), block(1), block(2)).as_slice())
            }
            Quantity::Inverse { lagrange_euler: true } => {
                out.copy_from_slice(le::inverse_dynamics(&mut ws.le, block(0), block(1), block(2)).as_slice())
            }
            Quantity::Forward { cholesky } => {
                let qdd = if cholesky {
                    alg::forward_dynamics_cholesky(model, &mut ws.data, block(0), block(1), block(2))
                } else {
                    alg::aba(model, &mut ws.data, block(0), block(1), block(2))
                };
                if qdd.iter().any(|x| !x.is_finite()) {
                    return Err("forward dynamics failed: the mass matrix is singular here (massless links?)".into());
                }
                out.copy_from_slice(qdd.as_slice());
            }
            Quantity::MassMatrix { lagrange_euler } => {
                let m = if lagrange_euler {
                    le::mass_matrix(&mut ws.le, block(0))
                } else {
                    alg::crba(model, &mut ws.data, block(0))
                };
                copy_row_major(m, out);
            }
            Quantity::Coriolis => copy_row_major(alg::coriolis_matrix(model, &mut ws.data, block(0), block(1)), out),
            Quantity::Gravity => out.copy_from_slice(alg::gravity(model, &mut ws.data, block(0)).as_slice()),
            Quantity::Energy => {
                out[0] = alg::kinetic_energy(model, &mut ws.data, block(0), block(1));
                out[1] = alg::potential_energy(model, &mut ws.data, block(0));
            }
        }
        Ok(())
    }
}

fn copy_row_major(m: &nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = m[(i, j)];
        }
    }
}
