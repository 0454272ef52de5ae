//! What each command computes from one state: shared by the single-state and batch paths.
//! Every result is checked to be finite here; printing is in `output.rs`.

use crate::wrench::Loads;
use nalgebra::{DMatrix, DVector};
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
    /// Every block, in the order of a full state.
    pub const ALL: [Block; 4] = [Block::Q, Block::Qd, Block::Qdd, Block::Tau];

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
    Inverse {
        lagrange_euler: bool,
    },
    Forward {
        cholesky: bool,
    },
    MassMatrix {
        lagrange_euler: bool,
    },
    Coriolis,
    Gravity,
    Energy,
    /// A frame's pose or Jacobian (`kinematics.rs`).
    Frame(crate::kinematics::FrameQuantity),
    /// The analytical derivatives of inverse or forward dynamics (`derivatives.rs`).
    Derivatives(crate::derivatives::Dynamics),
}

/// Per-thread scratch space of the algorithms a command uses: the O(n) algorithms' [`Data`]
/// always, the Lagrange–Euler engine's O(n²) workspace only when the command runs that engine.
pub struct Workspace {
    data: Data,
    le: Option<LeData<f64>>,
    kin: Option<rodyn::kinematics::KinematicsData>,
    /// External wrenches at frames (`--wrench`), for inverse, forward and derivatives.
    loads: Option<Loads>,
}

impl Workspace {
    /// The workspace that `quantity` needs on `model`, with the command's external wrenches.
    pub fn new(model: &Model, quantity: Quantity, loads: Option<&Loads>) -> Self {
        Workspace {
            data: Data::new(model),
            le: quantity.uses_lagrange_euler().then(|| LeData::new(model)),
            kin: matches!(quantity, Quantity::Frame(_)).then(|| rodyn::kinematics::KinematicsData::new(model)),
            loads: loads.cloned(),
        }
    }

    fn le(&mut self) -> &mut LeData<f64> {
        self.le
            .as_mut()
            .expect("a Lagrange–Euler workspace for a Lagrange–Euler quantity")
    }
}

/// `Err` naming the first non-finite entry of `values` (`name` + 1-based index).
fn finite(what: &str, name: impl Fn(usize) -> String, values: &[f64]) -> Result<(), String> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(format!(
            "{what}: not finite ({} = {}); the state or the model is too large for f64",
            name(k),
            values[k]
        )),
    }
}

fn finite_vector(what: &str, prefix: &str, v: &[f64]) -> Result<(), String> {
    finite(what, |k| format!("{prefix}{}", k + 1), v)
}

fn finite_matrix(what: &str, prefix: &str, n: usize, row_major: &[f64]) -> Result<(), String> {
    finite(what, |k| format!("{prefix}{}_{}", k / n + 1, k % n + 1), row_major)
}

impl Quantity {
    /// The input blocks, in the order `eval` reads them.
    pub fn inputs(self) -> &'static [Block] {
        match self {
            Quantity::Inverse { .. } => &[Block::Q, Block::Qd, Block::Qdd],
            Quantity::Forward { .. } => &[Block::Q, Block::Qd, Block::Tau],
            Quantity::MassMatrix { .. } | Quantity::Gravity => &[Block::Q],
            Quantity::Coriolis | Quantity::Energy => &[Block::Q, Block::Qd],
            Quantity::Frame(f) => f.inputs(),
            Quantity::Derivatives(d) => d.inputs(),
        }
    }

    fn uses_lagrange_euler(self) -> bool {
        matches!(
            self,
            Quantity::Inverse { lagrange_euler: true } | Quantity::MassMatrix { lagrange_euler: true }
        )
    }

    /// Values per state of the result.
    pub fn output_len(self, n: usize) -> usize {
        match self {
            Quantity::Inverse { .. } | Quantity::Forward { .. } | Quantity::Gravity => n,
            Quantity::MassMatrix { .. } | Quantity::Coriolis => n * n,
            Quantity::Energy => 2,
            Quantity::Frame(f) => f.output_len(n),
            Quantity::Derivatives(d) => d.output_len(n),
        }
    }

    /// CSV column prefix of the result (also the prefix of the entry named in errors).
    fn prefix(self) -> &'static str {
        match self {
            Quantity::Inverse { .. } => "tau",
            Quantity::Forward { .. } => "qdd",
            Quantity::MassMatrix { .. } => "m",
            Quantity::Coriolis => "c",
            Quantity::Gravity => "g",
            Quantity::Energy | Quantity::Frame(_) | Quantity::Derivatives(_) => "",
        }
    }

    /// CSV header of the batch output.
    pub fn output_header(self, n: usize) -> Vec<String> {
        let p = self.prefix();
        match self {
            Quantity::Inverse { .. } | Quantity::Forward { .. } | Quantity::Gravity => {
                (1..=n).map(|i| format!("{p}{i}")).collect()
            }
            Quantity::MassMatrix { .. } | Quantity::Coriolis => (1..=n)
                .flat_map(|i| (1..=n).map(move |j| format!("{p}{i}_{j}")))
                .collect(),
            Quantity::Energy => vec!["kinetic".into(), "potential".into()],
            Quantity::Frame(f) => f.output_header(n),
            Quantity::Derivatives(d) => d.output_header(n),
        }
    }

    /// Computes the quantity for one state (`input`: the blocks of [`Quantity::inputs`] one
    /// after the other) into `out`. Matrices are row-major. A result that is not finite is an
    /// error naming the quantity and its first bad entry.
    pub fn eval(self, model: &Model, ws: &mut Workspace, input: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = model.nv();
        let block = |k: usize| &input[k * n..(k + 1) * n];
        let p = self.prefix();
        match self {
            Quantity::Inverse { lagrange_euler } => {
                let tau = match (lagrange_euler, &mut ws.loads) {
                    (true, _) => le::inverse_dynamics(ws.le(), block(0), block(1), block(2)),
                    (false, None) => alg::rnea(model, &mut ws.data, block(0), block(1), block(2)),
                    (false, Some(loads)) => {
                        let fext = loads.body_forces(model, block(0));
                        alg::rnea_with_forces(model, &mut ws.data, block(0), block(1), block(2), fext)
                    }
                };
                out.copy_from_slice(tau.as_slice());
                finite_vector("tau (inverse dynamics)", p, out)
            }
            Quantity::Forward { cholesky } => {
                let qdd = match (cholesky, &mut ws.loads) {
                    (true, _) => alg::forward_dynamics_cholesky(model, &mut ws.data, block(0), block(1), block(2)),
                    (false, None) => alg::aba(model, &mut ws.data, block(0), block(1), block(2)),
                    (false, Some(loads)) => {
                        let fext = loads.body_forces(model, block(0));
                        alg::aba_with_forces(model, &mut ws.data, block(0), block(1), block(2), fext)
                    }
                };
                out.copy_from_slice(qdd.as_slice());
                if out.iter().all(|x| x.is_finite()) {
                    return Ok(());
                }
                Err(forward_failure(model, &mut ws.data, input, out))
            }
            Quantity::MassMatrix { lagrange_euler } => {
                if lagrange_euler {
                    copy_row_major(le::mass_matrix(ws.le(), block(0)), out);
                } else {
                    copy_row_major(alg::crba(model, &mut ws.data, block(0)), out);
                }
                finite_matrix("the mass matrix M(q)", p, n, out)
            }
            Quantity::Coriolis => {
                copy_row_major(alg::coriolis_matrix(model, &mut ws.data, block(0), block(1)), out);
                finite_matrix("the Coriolis matrix C(q, qd)", p, n, out)
            }
            Quantity::Gravity => {
                out.copy_from_slice(alg::gravity(model, &mut ws.data, block(0)).as_slice());
                finite_vector("the gravity torques g(q)", p, out)
            }
            Quantity::Energy => {
                out[0] = alg::kinetic_energy(model, &mut ws.data, block(0), block(1));
                out[1] = alg::potential_energy(model, &mut ws.data, block(0));
                finite("the energy", |k| ["kinetic", "potential"][k].to_string(), out)
            }
            Quantity::Frame(f) => {
                let kd = ws.kin.as_mut().expect("a kinematics workspace for a frame quantity");
                f.eval(model, kd, input, out)
            }
            Quantity::Derivatives(d) => {
                let fext = ws.loads.as_mut().map(|l| l.body_forces(model, block(0)));
                d.eval(model, &mut ws.data, input, fext, out)
            }
        }
    }
}

/// Why forward dynamics gave a non-finite q̈ at `input` = (q, q̇, τ): overflow of the bias
/// torques or of the mass matrix, or a singular mass matrix.
fn forward_failure(model: &Model, data: &mut Data, input: &[f64], qdd: &[f64]) -> String {
    let n = model.nv();
    let (q, qd) = (&input[..n], &input[n..2 * n]);
    let k = qdd.iter().position(|x| !x.is_finite()).unwrap_or(0);
    let head = format!("qdd (forward dynamics): not finite (qdd{} = {})", k + 1, qdd[k]);
    if let Err(e) = finite_vector(
        "the nonlinear effects C(q, qd) qd + g(q)",
        "nle",
        alg::nonlinear_effects(model, data, q, qd).as_slice(),
    ) {
        return format!("{head}; {e}");
    }
    if alg::crba(model, data, q).iter().any(|x| !x.is_finite()) {
        return format!("{head}; the mass matrix M(q) is not finite: the state or the model is too large for f64");
    }
    format!(
        "{head}; the mass matrix M(q) is singular or too ill-conditioned here (massless links?), or tau is too large"
    )
}

fn copy_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = m[(i, j)];
        }
    }
}

/// The lecture's breakdown τ = D q̈ + h + C of one state, from the Lagrange–Euler engine.
pub struct Terms {
    /// The lecture's inertia term D(q) (the mass matrix).
    pub d: DMatrix<f64>,
    /// The lecture's Coriolis and centrifugal term h(q, q̇).
    pub h: DVector<f64>,
    /// The lecture's gravity term C(q).
    pub c: DVector<f64>,
    /// τ = D q̈ + h + C.
    pub tau: DVector<f64>,
    /// Kinetic energy K, J.
    pub kinetic: f64,
    /// Potential energy P, J.
    pub potential: f64,
}

impl Terms {
    /// The terms at `input` = (q, q̇, q̈); every one must be finite.
    pub fn compute(model: &Model, input: &[f64]) -> Result<Terms, String> {
        let n = model.nv();
        let (q, qd, qdd) = (&input[..n], &input[n..2 * n], &input[2 * n..]);
        let mut data = LeData::<f64>::new(model);
        let tau = le::inverse_dynamics(&mut data, q, qd, qdd).clone();
        let kinetic = le::kinetic_energy(&data, qd);
        let potential = le::potential_energy(&data);
        let d = data.d.clone();
        let mut row_major = vec![0.0; n * n];
        copy_row_major(&d, &mut row_major);
        finite_matrix("D (inertia term)", "D", n, &row_major)?;
        finite_vector("h (Coriolis and centrifugal term)", "h", data.h.as_slice())?;
        finite_vector("C (gravity term)", "C", data.c.as_slice())?;
        finite_vector("tau", "tau", tau.as_slice())?;
        finite("the energy", |k| ["K", "P"][k].to_string(), &[kinetic, potential])?;
        Ok(Terms {
            d,
            h: data.h.clone(),
            c: data.c.clone(),
            tau,
            kinetic,
            potential,
        })
    }
}
