//! The one evaluator: what every command computes from one state (dynamics quantities, frame
//! poses and Jacobians, the derivatives of the dynamics, the lecture's terms), shared by the
//! single-state and batch paths. Every result is checked to be finite here; printing is in
//! `output.rs`, the batch loop in `batch.rs`.

use crate::args::Block;
use crate::loads::Loads;
use nalgebra::{DMatrix, DVector};
use rodyn::algorithms as alg;
use rodyn::batch::copy_row_major;
use rodyn::kinematics::{
    forward_kinematics, frame_jacobian, frame_jacobian_dot, quaternion_xyzw, roll_pitch_yaw, FrameConvention,
    KinematicsData,
};
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::parameters::{pseudo_inertia_entries_from_parameters, PARAMETER_NAMES, PSEUDO_INERTIA_NAMES};
use rodyn::spatial::Force;
use rodyn::{Data, Model, Transform};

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
    /// A frame's pose or Jacobian.
    Frame(FrameQuantity),
    /// The analytical derivatives of inverse or forward dynamics.
    Derivatives(Dynamics),
}

/// Per-thread scratch space of the algorithms a command uses: the O(n) algorithms' [`Data`]
/// always, the Lagrange–Euler engine's O(n²) workspace only when the command runs that engine.
pub struct Workspace {
    data: Data,
    le: Option<LeData<f64>>,
    kin: Option<KinematicsData>,
    /// External wrenches at frames (`--wrench`), for inverse, forward and derivatives.
    loads: Option<Loads>,
}

impl Workspace {
    /// The workspace that `quantity` needs on `model`, with the command's external wrenches.
    pub fn new(model: &Model, quantity: Quantity, loads: Option<&Loads>) -> Self {
        Workspace {
            data: Data::new(model),
            le: quantity.uses_lagrange_euler().then(|| LeData::new(model)),
            kin: matches!(quantity, Quantity::Frame(_)).then(|| KinematicsData::new(model)),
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

/// A frame quantity computed per state ([`Quantity::Frame`]).
#[derive(Copy, Clone, Debug)]
pub enum FrameQuantity {
    /// World pose of a frame: x, y, z (m), rotation r1_1..r3_3 (row-major), quaternion
    /// qx, qy, qz, qw, roll, pitch, yaw (rad).
    Pose { frame: usize },
    /// Jacobian j1_1..j6_n (6 × n, row-major, rows vx, vy, vz, wx, wy, wz), with `dot` then
    /// J̇ jd1_1..jd6_n.
    Jacobian {
        frame: usize,
        convention: FrameConvention,
        dot: bool,
    },
}

/// Values of a pose: position, rotation, quaternion, roll-pitch-yaw.
const POSE_LEN: usize = 3 + 9 + 4 + 3;

impl FrameQuantity {
    /// The input blocks, in the order `eval` reads them.
    pub fn inputs(self) -> &'static [Block] {
        match self {
            FrameQuantity::Jacobian { dot: true, .. } => &[Block::Q, Block::Qd],
            _ => &[Block::Q],
        }
    }

    /// Values per state of the result.
    pub fn output_len(self, n: usize) -> usize {
        match self {
            FrameQuantity::Pose { .. } => POSE_LEN,
            FrameQuantity::Jacobian { dot, .. } => 6 * n * if dot { 2 } else { 1 },
        }
    }

    /// CSV header of the batch output.
    pub fn output_header(self, n: usize) -> Vec<String> {
        let six_by = |p: &str| -> Vec<String> {
            (1..=6)
                .flat_map(|i| (1..=n).map(move |j| format!("{p}{i}_{j}")))
                .collect()
        };
        match self {
            FrameQuantity::Pose { .. } => {
                let mut h: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
                h.extend((1..=3).flat_map(|i| (1..=3).map(move |j| format!("r{i}_{j}"))));
                h.extend(["qx", "qy", "qz", "qw", "roll", "pitch", "yaw"].map(String::from));
                h
            }
            FrameQuantity::Jacobian { dot, .. } => {
                let mut h = six_by("j");
                if dot {
                    h.extend(six_by("jd"));
                }
                h
            }
        }
    }

    /// Computes the quantity for one state (`input`: the blocks of [`FrameQuantity::inputs`])
    /// into `out`; a result that is not finite is an error naming its first bad entry.
    pub fn eval(self, model: &Model, kd: &mut KinematicsData, input: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = model.nv();
        let q = &input[..n];
        match self {
            FrameQuantity::Pose { frame } => {
                let pose = forward_kinematics(model, kd, q)[frame];
                pose_values(&pose, out);
            }
            FrameQuantity::Jacobian {
                frame,
                convention,
                dot: false,
            } => copy_row_major(frame_jacobian(model, kd, q, frame, convention), out),
            FrameQuantity::Jacobian {
                frame,
                convention,
                dot: true,
            } => {
                let (j, jd) = frame_jacobian_dot(model, kd, q, &input[n..2 * n], frame, convention);
                copy_row_major(j, &mut out[..6 * n]);
                copy_row_major(jd, &mut out[6 * n..]);
            }
        }
        match out.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => Err(format!(
                "{}: not finite ({} = {}); the state or the model is too large for f64",
                match self {
                    FrameQuantity::Pose { .. } => "the frame pose",
                    FrameQuantity::Jacobian { .. } => "the frame Jacobian",
                },
                self.output_header(n)[k],
                out[k]
            )),
        }
    }
}

/// A pose as x, y, z, r1_1..r3_3, qx, qy, qz, qw, roll, pitch, yaw.
fn pose_values(pose: &Transform, out: &mut [f64]) {
    out[..3].copy_from_slice(pose.trans.as_slice());
    for (k, v) in out[3..12].iter_mut().enumerate() {
        *v = pose.rot[(k / 3, k % 3)];
    }
    out[12..16].copy_from_slice(&quaternion_xyzw(&pose.rot));
    out[16..19].copy_from_slice(&roll_pitch_yaw(&pose.rot));
}

/// Which dynamics are differentiated.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Dynamics {
    /// Inverse dynamics τ(q, q̇, q̈): ∂τ/∂q, ∂τ/∂q̇ (needs q, qd, qdd)
    Inverse,
    /// Forward dynamics q̈(q, q̇, τ): ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ (needs q, qd, tau)
    Forward,
}

/// One output matrix: JSON key (also the CSV column prefix) and the text title.
pub struct Output {
    /// JSON key and CSV column prefix.
    pub key: &'static str,
    /// Title of the matrix in text output.
    pub title: &'static str,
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
    /// The output matrices, in the order of the result.
    pub fn outputs(self) -> &'static [Output] {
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

/// The parametrisation of the bodies' inertial parameters of the regressor Y(q, q̇, q̈), τ = Y π.
#[derive(Copy, Clone, clap::ValueEnum, PartialEq, Eq, Debug)]
pub enum Params {
    /// π = [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] per body, c and I in the body frame,
    /// I about its origin (Pinocchio's order)
    Pinocchio,
    /// The 10 entries [J44, J14, J24, J34, J11, J12, J22, J13, J23, J33] of the lecture's
    /// pseudo-inertia J = ∫ r rᵀ dm per body (body frame)
    PseudoInertia,
}

impl Params {
    /// The name of `--params` and of the JSON output.
    pub fn key(self) -> &'static str {
        match self {
            Params::Pinocchio => "pinocchio",
            Params::PseudoInertia => "pseudo-inertia",
        }
    }

    /// The names of a body's 10 parameters.
    pub fn names(self) -> [&'static str; 10] {
        match self {
            Params::Pinocchio => PARAMETER_NAMES,
            Params::PseudoInertia => PSEUDO_INERTIA_NAMES,
        }
    }

    /// The batch CSV column prefix.
    pub fn prefix(self) -> &'static str {
        match self {
            Params::Pinocchio => "y",
            Params::PseudoInertia => "yj",
        }
    }

    /// The model's parameters in this parametrisation (10·n values).
    pub fn of(self, model: &Model) -> Vec<f64> {
        let pi = model.parameters();
        match self {
            Params::Pinocchio => pi,
            Params::PseudoInertia => pi
                .chunks_exact(10)
                .flat_map(|p| pseudo_inertia_entries_from_parameters(p.try_into().expect("10 per body")))
                .collect(),
        }
    }

    /// The regressor Y (n × 10n) of one state into `data.regressor`.
    pub fn eval<'a>(self, model: &Model, data: &'a mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) -> &'a DMatrix<f64> {
        match self {
            Params::Pinocchio => alg::regressor(model, data, q, qd, qdd),
            Params::PseudoInertia => alg::pseudo_inertia_regressor(model, data, q, qd, qdd),
        }
    }

    /// The regressor of one state (`input` = q, q̇, q̈) into `out`, row-major (n · 10n values);
    /// a result that is not finite is an error naming its first bad entry.
    pub fn eval_into(self, model: &Model, data: &mut Data, input: &[f64], out: &mut [f64]) -> Result<(), String> {
        let n = model.nv();
        let (q, qd, qdd) = (&input[..n], &input[n..2 * n], &input[2 * n..]);
        copy_row_major(self.eval(model, data, q, qd, qdd), out);
        match out.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => Err(format!(
                "regressor: not finite ({}{}_{} = {}); the state or the model is too large for f64",
                self.prefix(),
                k / (10 * n) + 1,
                k % (10 * n) + 1,
                out[k]
            )),
        }
    }
}
