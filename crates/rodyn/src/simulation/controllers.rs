//! Joint-torque controllers τ = f(t, q, q̇) for [`simulate`](super::simulate).

use super::trajectory::{Reference, Sampled};
use crate::algorithms::{gravity, rnea};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;

/// A controller: the actuator torques τ (N·m revolute, N prismatic) at time t (s) and state
/// (q, q̇). It must be a function of its arguments: the integrators call it at their stage
/// points, and the adaptive one also for steps it rejects.
pub trait Controller {
    /// Writes τ(t, q, q̇) into `tau` (length n).
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]);
}

/// No actuation: τ = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct Passive;

impl Controller for Passive {
    fn torque(&mut self, _t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        tau.fill(0.0);
    }
}

/// Constant torques τ.
#[derive(Clone, Debug)]
pub struct ConstantTorque {
    tau: Vec<f64>,
}

impl ConstantTorque {
    /// τ (one value per joint, finite).
    pub fn new(model: &Model, tau: Vec<f64>) -> Result<ConstantTorque> {
        model.check_vector("constant torque", &tau)?;
        Ok(ConstantTorque { tau })
    }
}

impl Controller for ConstantTorque {
    fn torque(&mut self, _t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        tau.copy_from_slice(&self.tau);
    }
}

/// A torque profile τ(t): samples (t_k, τ_k) with t strictly increasing, τ linear between
/// them, held at τ_0 before the first sample and at the last sample's τ after it.
#[derive(Clone, Debug)]
pub struct TorqueProfile {
    n: usize,
    times: Vec<f64>,
    /// Row k: the n torques at `times[k]` (N·m or N).
    torques: Vec<f64>,
}

impl TorqueProfile {
    /// `times` (s; finite, strictly increasing, at least one) and, row after row, the n torques
    /// of each time (finite).
    pub fn new(model: &Model, times: Vec<f64>, torques: Vec<f64>) -> Result<TorqueProfile> {
        let n = model.nv();
        let what = "torque profile";
        if times.is_empty() {
            return Err(Error::input(what, "needs at least one sample, got none"));
        }
        if torques.len() != n * times.len() {
            return Err(Error::input(
                what,
                format!(
                    "expected {} torques ({n} per sample, {} samples), got {}",
                    n * times.len(),
                    times.len(),
                    torques.len()
                ),
            ));
        }
        if let Some((k, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(Error::input(
                what,
                format!("time of sample {} is not finite: {t}", k + 1),
            ));
        }
        if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
            return Err(Error::input(
                what,
                format!(
                    "times must be strictly increasing: sample {} (t = {} s) is not after sample {} (t = {} s)",
                    k + 1,
                    times[k],
                    k,
                    times[k - 1]
                ),
            ));
        }
        if let Some(j) = torques.iter().position(|x| !x.is_finite()) {
            return Err(Error::input(
                what,
                format!(
                    "sample {}: torque {} is not finite: {}",
                    j / n.max(1) + 1,
                    j % n.max(1) + 1,
                    torques[j]
                ),
            ));
        }
        Ok(TorqueProfile { n, times, torques })
    }
}

impl Controller for TorqueProfile {
    fn torque(&mut self, t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) {
        let (n, last) = (self.n, self.times.len() - 1);
        let row = |k: usize| &self.torques[n * k..n * (k + 1)];
        if t <= self.times[0] || t >= self.times[last] {
            tau.copy_from_slice(row(if t <= self.times[0] { 0 } else { last }));
            return;
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let u = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        let (a, b) = (row(k), row(k + 1));
        for i in 0..n {
            tau[i] = a[i] + u * (b[i] - a[i]);
        }
    }
}

fn check_gains(model: &Model, what: &str, v: &[f64]) -> Result<()> {
    model.check_vector(what, v)?;
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| **x < 0.0) {
        return Err(Error::input(what, format!("value {} must be ≥ 0, got {x}", i + 1)));
    }
    Ok(())
}

/// PD control to a set point with gravity compensation: τ = K_p (q* − q) − K_d q̇ + g(q).
/// Gains per joint (N·m/rad and N·m·s/rad, or N/m and N·s/m).
pub struct PdGravity<'m> {
    model: &'m Model,
    data: Data,
    kp: Vec<f64>,
    kd: Vec<f64>,
    target: Vec<f64>,
}

impl<'m> PdGravity<'m> {
    /// Gains (≥ 0) and the set point q*, one value per joint each.
    pub fn new(model: &'m Model, kp: Vec<f64>, kd: Vec<f64>, target: Vec<f64>) -> Result<PdGravity<'m>> {
        check_gains(model, "pd: kp", &kp)?;
        check_gains(model, "pd: kd", &kd)?;
        model.check_vector("pd: set point", &target)?;
        Ok(PdGravity {
            model,
            data: Data::new(model),
            kp,
            kd,
            target,
        })
    }
}

impl Controller for PdGravity<'_> {
    fn torque(&mut self, _t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        let g = gravity(self.model, &mut self.data, q);
        for i in 0..tau.len() {
            tau[i] = self.kp[i] * (self.target[i] - q[i]) - self.kd[i] * qd[i] + g[i];
        }
    }
}

/// Computed-torque tracking of a reference (q_r, q̇_r, q̈_r)(t) with the model:
/// τ = M(q) (q̈_r + K_d (q̇_r − q̇) + K_p (q_r − q)) + C(q, q̇) q̇ + g(q), by one RNEA.
/// With the exact model the error e = q_r − q obeys ë + K_d ė + K_p e = 0.
pub struct ComputedTorque<'m, R: Reference> {
    model: &'m Model,
    data: Data,
    reference: R,
    kp: Vec<f64>,
    kd: Vec<f64>,
    qr: Vec<f64>,
    qdr: Vec<f64>,
    qddr: Vec<f64>,
}

impl<'m, R: Reference> ComputedTorque<'m, R> {
    /// Gains (≥ 0, one per joint; 1/s² and 1/s) and a reference with the model's joint count.
    pub fn new(model: &'m Model, reference: R, kp: Vec<f64>, kd: Vec<f64>) -> Result<ComputedTorque<'m, R>> {
        check_gains(model, "computed torque: kp", &kp)?;
        check_gains(model, "computed torque: kd", &kd)?;
        let n = model.nv();
        if reference.nv() != n {
            return Err(Error::input(
                "computed torque: reference",
                format!("has {} joints, the model {n}", reference.nv()),
            ));
        }
        Ok(ComputedTorque {
            model,
            data: Data::new(model),
            reference,
            kp,
            kd,
            qr: vec![0.0; n],
            qdr: vec![0.0; n],
            qddr: vec![0.0; n],
        })
    }

    /// The reference tracked.
    pub fn reference(&self) -> &R {
        &self.reference
    }
}

impl<R: Reference> Controller for ComputedTorque<'_, R> {
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        self.reference.eval(t, &mut self.qr, &mut self.qdr, &mut self.qddr);
        for i in 0..q.len() {
            self.qddr[i] += self.kd[i] * (self.qdr[i] - qd[i]) + self.kp[i] * (self.qr[i] - q[i]);
        }
        tau.copy_from_slice(rnea(self.model, &mut self.data, q, qd, &self.qddr).as_slice());
    }
}

/// The default position gain K_p of a computed-torque controller (1/s²): with
/// [`COMPUTED_TORQUE_KD`], a critically damped error, both poles at 10 rad/s.
pub const COMPUTED_TORQUE_KP: f64 = 100.0;

/// The default velocity gain K_d of a computed-torque controller (1/s), see [`COMPUTED_TORQUE_KP`].
pub const COMPUTED_TORQUE_KD: f64 = 20.0;

/// The built-in controllers, by name: what the CLI's `--control NAME:…` and the Python
/// `controller=("NAME", …)` choose from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ControllerKind {
    /// [`Passive`]: `none` (or `passive`).
    Passive,
    /// [`ConstantTorque`]: `constant`.
    Constant,
    /// [`TorqueProfile`]: `torque`.
    Torque,
    /// [`PdGravity`]: `pd`.
    Pd,
    /// [`ComputedTorque`] tracking [`Sampled`] samples: `computed-torque`.
    ComputedTorque,
}

impl ControllerKind {
    /// Every kind, in the order of the usage strings.
    pub const ALL: [ControllerKind; 5] = [
        ControllerKind::Passive,
        ControllerKind::Constant,
        ControllerKind::Torque,
        ControllerKind::Pd,
        ControllerKind::ComputedTorque,
    ];

    /// The kind of a name: `none` or `passive`, `constant`, `torque`, `pd`, `computed-torque`.
    pub fn from_name(name: &str) -> Option<ControllerKind> {
        Some(match name {
            "none" | "passive" => ControllerKind::Passive,
            "constant" => ControllerKind::Constant,
            "torque" => ControllerKind::Torque,
            "pd" => ControllerKind::Pd,
            "computed-torque" => ControllerKind::ComputedTorque,
            _ => return None,
        })
    }

    /// The name (`none` for [`ControllerKind::Passive`]).
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Passive => "none",
            ControllerKind::Constant => "constant",
            ControllerKind::Torque => "torque",
            ControllerKind::Pd => "pd",
            ControllerKind::ComputedTorque => "computed-torque",
        }
    }

    /// The text form's usage, `NAME:PARAMETERS` (the CLI's `--control`): `none`,
    /// `constant:TAU1,..,TAUN`, `torque:PROFILE.csv`, `pd:KP,KD,Q1*,..,QN*`,
    /// `computed-torque:TRAJ.csv`.
    pub fn usage(self) -> &'static str {
        match self {
            ControllerKind::Passive => "none",
            ControllerKind::Constant => "constant:TAU1,..,TAUN",
            ControllerKind::Torque => "torque:PROFILE.csv",
            ControllerKind::Pd => "pd:KP,KD,Q1*,..,QN*",
            ControllerKind::ComputedTorque => "computed-torque:TRAJ.csv",
        }
    }

    /// The usage of every kind in the text form: `none, constant:TAU1,..,TAUN, …, pd:… or
    /// computed-torque:TRAJ.csv`.
    pub fn usages() -> String {
        let all: Vec<&str> = ControllerKind::ALL.iter().map(|k| k.usage()).collect();
        format!("{} or {}", all[..all.len() - 1].join(", "), all[all.len() - 1])
    }

    /// The array parameters of the kind, in order, as the Python bindings take them (`[…]`
    /// around the optional ones): ``, `tau`, `t, tau`, `kp, kd, q_target`,
    /// `t, q, qd, qdd[, kp, kd]`.
    pub fn parameters(self) -> &'static str {
        match self {
            ControllerKind::Passive => "",
            ControllerKind::Constant => "tau",
            ControllerKind::Torque => "t, tau",
            ControllerKind::Pd => "kp, kd, q_target",
            ControllerKind::ComputedTorque => "t, q, qd, qdd[, kp, kd]",
        }
    }

    /// The numbers of parameters the kind takes (see [`ControllerKind::parameters`]).
    pub fn arity(self) -> &'static [usize] {
        match self {
            ControllerKind::Passive => &[0],
            ControllerKind::Constant => &[1],
            ControllerKind::Torque => &[2],
            ControllerKind::Pd => &[3],
            ControllerKind::ComputedTorque => &[4, 6],
        }
    }
}

/// A built-in controller with its numbers, before it is [built](ControllerSpec::build) for a
/// model: the one description the CLI and the Python bindings both fill (each reading its own
/// files or arrays) and build.
#[derive(Clone, Debug)]
pub enum ControllerSpec {
    /// τ = 0.
    Passive,
    /// Constant τ, one value per joint.
    Constant {
        /// τ (N·m or N).
        tau: Vec<f64>,
    },
    /// A [`TorqueProfile`].
    Torque {
        /// Sample times (s).
        times: Vec<f64>,
        /// Row after row, the torques of each sample.
        torques: Vec<f64>,
    },
    /// [`PdGravity`] to a set point.
    Pd {
        /// K_p per joint.
        kp: Vec<f64>,
        /// K_d per joint.
        kd: Vec<f64>,
        /// The set point q*.
        target: Vec<f64>,
    },
    /// [`ComputedTorque`] tracking sampled (t, q, q̇, q̈).
    ComputedTorque {
        /// The reference.
        reference: Sampled,
        /// K_p per joint.
        kp: Vec<f64>,
        /// K_d per joint.
        kd: Vec<f64>,
    },
}

impl ControllerSpec {
    /// The kind.
    pub fn kind(&self) -> ControllerKind {
        match self {
            ControllerSpec::Passive => ControllerKind::Passive,
            ControllerSpec::Constant { .. } => ControllerKind::Constant,
            ControllerSpec::Torque { .. } => ControllerKind::Torque,
            ControllerSpec::Pd { .. } => ControllerKind::Pd,
            ControllerSpec::ComputedTorque { .. } => ControllerKind::ComputedTorque,
        }
    }

    /// PD from the text form's numbers `KP, KD, Q1*, .., QN*` for n joints: the same gains
    /// on every joint. Any other count of numbers is an error naming the usage.
    pub fn pd_from_values(n: usize, values: &[f64]) -> Result<ControllerSpec> {
        if values.len() != n + 2 {
            return Err(Error::input(
                ControllerKind::Pd.usage(),
                format!(
                    "expected {} values (2 gains and {n} set-point values), got {}",
                    n + 2,
                    values.len()
                ),
            ));
        }
        Ok(ControllerSpec::Pd {
            kp: vec![values[0]; n],
            kd: vec![values[1]; n],
            target: values[2..].to_vec(),
        })
    }

    /// Computed torque tracking `reference` with the gains (K_p, K_d) per joint, or by default
    /// [`COMPUTED_TORQUE_KP`] and [`COMPUTED_TORQUE_KD`] on every joint.
    pub fn computed_torque(reference: Sampled, gains: Option<(Vec<f64>, Vec<f64>)>) -> ControllerSpec {
        let n = reference.nv();
        let (kp, kd) = gains.unwrap_or_else(|| (vec![COMPUTED_TORQUE_KP; n], vec![COMPUTED_TORQUE_KD; n]));
        ControllerSpec::ComputedTorque { reference, kp, kd }
    }

    /// The controller for `model`; its checks (lengths, finite values, gains ≥ 0, increasing
    /// times) are those of each controller's constructor.
    pub fn build(self, model: &Model) -> Result<Box<dyn Controller + Send + '_>> {
        Ok(match self {
            ControllerSpec::Passive => Box::new(Passive),
            ControllerSpec::Constant { tau } => Box::new(ConstantTorque::new(model, tau)?),
            ControllerSpec::Torque { times, torques } => Box::new(TorqueProfile::new(model, times, torques)?),
            ControllerSpec::Pd { kp, kd, target } => Box::new(PdGravity::new(model, kp, kd, target)?),
            ControllerSpec::ComputedTorque { reference, kp, kd } => {
                Box::new(ComputedTorque::new(model, reference, kp, kd)?)
            }
        })
    }
}
