//! Time simulation of the forward dynamics: [`simulate`] integrates
//! M(q) q̈ + C(q, q̇) q̇ + g(q) = τ − b ∘ q̇ − c ∘ sign(q̇) + τ_limits (q̈ by the ABA) from an
//! initial state, with τ from a [`Controller`], and streams every sample (t, q, q̇, q̈, τ, K, P)
//! to an observer.
//!
//! * Integrators ([`Integrator`]): semi-implicit Euler (velocity form), symplectic Euler in
//!   (q, p = M q̇), and classic RK4 with the fixed step h; Dormand–Prince 5(4) with error control (rtol, atol), free steps, and its
//!   dense output at the sample times k·h. Each scheme is one step function (the module
//!   `integrators`); the stepping loop around them (time, samples, observer, divergence, energy
//!   and limit checks) is written once, and [`simulate`] checks the input and picks the scheme.
//! * Controllers ([`controllers`]): [`Passive`], [`ConstantTorque`], [`TorqueProfile`] (τ(t)
//!   interpolated between samples), [`PdGravity`] (PD with gravity compensation to a set point),
//!   [`ComputedTorque`] tracking a [`Reference`] ([`Trajectory`] through way points, [`Sampled`]
//!   interpolated samples), or your own. The built-in ones by name ([`ControllerKind`]) with
//!   their numbers ([`ControllerSpec`], the default gains [`COMPUTED_TORQUE_KP`],
//!   [`COMPUTED_TORQUE_KD`]): what the CLI's `--control` and the Python `controller=` build.
//! * [`Options`]: joint viscous damping b and Coulomb friction c (per joint; the model's with
//!   [`Options::from_model`]), effort-limit saturation of τ, joint position limits ([`Limits`]:
//!   ignore, stop, or a stiff spring-damper), and keeping one sample in K.
//!
//! One [`Data`] serves the whole run: nothing is allocated per step (the observer aside).
//! No non-finite sample is ever emitted. A run whose state, q̈, τ or energies stop being finite
//! ends with [`SimulationError::Diverged`] naming the time and the joint; one whose energy grows
//! without bound before that ends with [`SimulationError::EnergyGrowth`] (the criterion is
//! there).
//!
//! (The adaptive integrator is rodyn's own: the Rust ODE crates looked at — `ode_solvers`,
//! `russell_ode`, `diffsol` — either store the whole solution, take the right-hand side by
//! `&self` (no mutable workspace), or need BLAS/LAPACK system libraries.)

pub mod controllers;
mod integrators;
pub mod trajectory;

pub use controllers::{
    ComputedTorque, ConstantTorque, Controller, ControllerKind, ControllerSpec, Passive, PdGravity, TorqueProfile,
    COMPUTED_TORQUE_KD, COMPUTED_TORQUE_KP,
};
pub use trajectory::{Profile, Reference, Sampled, Trajectory};

use crate::algorithms::{aba, kinetic_energy, mass_matrix_inverse, potential_energy};
use crate::data::Data;
use crate::model::{JointType, Model};
use integrators::{DormandPrince, Fixed, Rk4, Scheme, SemiImplicitEuler, SymplecticEuler};

/// The time-stepping scheme.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: q̇ₖ₊₁ = q̇ₖ + h q̈(qₖ, q̇ₖ), qₖ₊₁ = qₖ + h q̇ₖ₊₁. One ABA
    /// per step. Symplectic for a constant mass matrix (its energy error then stays bounded); for
    /// a configuration-dependent M(q) this velocity form is not, and the energy error, first
    /// order in h, drifts (on the passive two-link and UR5 at 1 ms: downwards, ~0.4 % of the
    /// largest K per second). Prefer [`SymplecticEuler`](Integrator::SymplecticEuler), RK4 or RK45 where
    /// energy matters.
    SemiImplicitEuler,
    /// Symplectic Euler in the canonical coordinates (q, p = M(q) q̇), implicit in p:
    /// pₖ₊₁ = pₖ + h (∂K/∂q(qₖ, q̇ₖ₊₁') − g(qₖ) + τₖ) with q̇ₖ₊₁' = M(qₖ)⁻¹ pₖ₊₁, then
    /// qₖ₊₁ = qₖ + h q̇ₖ₊₁'; the sample's velocity is q̇ₖ₊₁ = M(qₖ₊₁)⁻¹ pₖ₊₁. τₖ (controller,
    /// friction, limit torques) is taken at (tₖ, qₖ, q̇ₖ). Symplectic for any M(q): on a passive
    /// system the energy error stays bounded, without drift. pₖ₊₁ by fixed-point iteration to
    /// |Δp|∞ ≤ [`SYMPLECTIC_TOLERANCE`] (1 + |p|∞), at most [`SYMPLECTIC_MAX_ITERATIONS`]
    /// ([`SimulationError::NotConverged`] otherwise). Per step: one ABA (the sample's q̈), one
    /// CRBA with its LTDL factorization, one gravity, and per iteration one ∂K/∂q
    /// ([`kinetic_energy_gradient`](crate::algorithms::kinetic_energy_gradient)) and one solve.
    SymplecticEuler,
    /// Classic 4th-order Runge–Kutta. Four ABAs per step.
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with local error ≤ atol + rtol |x| per component (RMS norm),
    /// samples by its dense output. Six ABAs per accepted step, one more per sample.
    Rk45 {
        /// Relative tolerance (> 0).
        rtol: f64,
        /// Absolute tolerance (> 0; rad, m, rad/s, m/s alike).
        atol: f64,
    },
}

impl Integrator {
    /// The CLI name: `semi-implicit-euler`, `symplectic-euler`, `rk4`, `rk45`.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::SemiImplicitEuler => "semi-implicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::Rk4 => "rk4",
            Integrator::Rk45 { .. } => "rk45",
        }
    }
}

/// What the simulation does at the joints' position limits ([`Joint::limits`](crate::model::Joint::limits)).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Limits {
    /// Position limits play no part.
    #[default]
    Ignore,
    /// The run ends with [`SimulationError::LimitReached`] when a joint passes a limit, naming
    /// the time of the crossing (interpolated within the step), the joint and the limit; every
    /// sample emitted lies within the limits. A start outside the limits is an input error.
    Stop,
    /// A stiff one-sided spring-damper holds each joint at its limits. Beyond a limit, with the
    /// penetration e = q − q_max (or q − q_min) and the joint's effective inertia
    /// m_i = 1 / (M(q)⁻¹)_ii, the joint gets τ_lim = −m_i (ω² e + 2 ω ė), only ever pushing
    /// back: critically damped (ζ = 1) with ω = 1/T, T = max([`LIMIT_TIME_CONSTANT`], 2·step)
    /// (MuJoCo's default soft-constraint shape with a 5 ms time constant; the floor of 2 steps
    /// keeps the fixed-step integrators stable). A joint driven into its limit by a steady
    /// acceleration a settles a·T² beyond it (1.25 mrad at 50 rad/s² with T = 5 ms). Not
    /// included in the samples' τ.
    Clamp,
}

/// The time constant T (s) of the [`Limits::Clamp`] spring-damper (at least 2 steps).
pub const LIMIT_TIME_CONSTANT: f64 = 0.005;

/// The convergence tolerance of [`Integrator::SymplecticEuler`]'s fixed-point iteration for
/// pₖ₊₁: |Δp|∞ ≤ this × (1 + |p|∞) (p in kg·m²/s or kg·m/s).
pub const SYMPLECTIC_TOLERANCE: f64 = 1e-14;

/// The most fixed-point iterations of [`Integrator::SymplecticEuler`] per step.
pub const SYMPLECTIC_MAX_ITERATIONS: usize = 20;

/// The energy-growth criterion of [`SimulationError::EnergyGrowth`]: the run stops when the total
/// energy exceeds the initial energy plus the work put in by more than this many times the run's
/// energy budget.
pub const ENERGY_GROWTH_FACTOR: f64 = 10.0;

/// The smallest energy budget (J) of the energy-growth criterion, for runs that hold still.
pub const ENERGY_FLOOR: f64 = 1e-9;

/// Simulation options. The default: no friction, no saturation, limits ignored, every sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Viscous damping b per joint (N·m·s/rad or N·s/m, ≥ 0); empty for none.
    pub damping: Vec<f64>,
    /// Coulomb friction c per joint (N·m or N, ≥ 0), τ_f = −c sign(q̇) (0 at q̇ = 0; no stiction
    /// model, so a joint at rest chatters within one step's h c / m; the jump makes the adaptive
    /// integrator's steps tiny: prefer a fixed step with it); empty for none.
    pub coulomb: Vec<f64>,
    /// Effort limits e per joint (N·m or N, ≥ 0, may be +∞): τ is clamped to [−e, e]; `None`
    /// for no saturation. The model's: [`Options::model_effort_limits`].
    pub effort_limits: Option<Vec<f64>>,
    /// Joint position limits: ignored, stop the run, or a spring-damper.
    pub limits: Limits,
    /// Keep one sample in `every` (≥ 1): samples k = 0, K, 2K, ...
    pub every: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            damping: Vec::new(),
            coulomb: Vec::new(),
            effort_limits: None,
            limits: Limits::Ignore,
            every: 1,
        }
    }
}

impl Options {
    /// The model's joint friction: viscous damping [`Joint::damping`](crate::model::Joint::damping)
    /// and Coulomb friction [`Joint::friction`](crate::model::Joint::friction) of every joint
    /// (left empty when all are zero); the rest as [`Options::default`].
    pub fn from_model(model: &Model) -> Options {
        let damping: Vec<f64> = model.joints().iter().map(|j| j.damping).collect();
        let coulomb: Vec<f64> = model.joints().iter().map(|j| j.friction).collect();
        let some = |v: Vec<f64>| if v.iter().any(|x| *x != 0.0) { v } else { Vec::new() };
        Options {
            damping: some(damping),
            coulomb: some(coulomb),
            ..Options::default()
        }
    }

    /// The model's effort limits ([`Joint::effort`](crate::model::Joint::effort)), +∞ for a joint
    /// without one; `None` when no joint has one.
    pub fn model_effort_limits(model: &Model) -> Option<Vec<f64>> {
        let joints = model.joints();
        joints
            .iter()
            .any(|j| j.effort.is_some())
            .then(|| joints.iter().map(|j| j.effort.unwrap_or(f64::INFINITY)).collect())
    }
}

/// One sample of a run. Units: s, rad or m (per s, per s²), N·m or N, J.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Sample index k (t = k h).
    pub index: u64,
    /// Time t (s).
    pub t: f64,
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities q̇.
    pub qd: &'a [f64],
    /// Joint accelerations q̈ (forward dynamics at this state).
    pub qdd: &'a [f64],
    /// Actuator torques τ from the controller, after saturation (friction not included).
    pub tau: &'a [f64],
    /// Kinetic energy K = ½ q̇ᵀ M q̇ (J).
    pub kinetic: f64,
    /// Potential energy of gravity P (J), see [`potential_energy`].
    pub potential: f64,
}

/// An error an observer returns to stop the run.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Why a simulation stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// Bad input (lengths, non-finite values, step ≤ 0, ...).
    #[error(transparent)]
    Input(#[from] crate::Error),
    /// The run blew up: a quantity of a joint stopped being finite.
    #[error("the simulation diverged at t = {} s: {quantity} of joint {joint} (`{name}`) is {value}", secs(*time))]
    Diverged {
        /// Time (s) of the first non-finite value.
        time: f64,
        /// Joint number, 1-based.
        joint: usize,
        /// Joint name.
        name: String,
        /// What is not finite: `q`, `qd`, `qdd`, `tau`, or an energy.
        quantity: &'static str,
        /// The value.
        value: f64,
    },
    /// The energy grew without bound: K + P − (E₀ + W_in) > [`ENERGY_GROWTH_FACTOR`] · B, where
    /// E₀ is the initial energy, W_in = ∫ Σᵢ max(0, q̇ᵢ (τᵢ + τ_lim,ᵢ)) dt the work put in by the
    /// actuators and the limit springs (damping and friction only take energy out; trapezoidal
    /// rule over the steps), and the budget B = K₀ + ΔP + W_in + [`ENERGY_FLOOR`], with ΔP the
    /// model's bound on the variation of P, 2 Σᵢ mᵢ |g| rᵢ (rᵢ: the farthest body i's centre of
    /// mass can be from the base origin), or, for a model where that is unbounded (a prismatic
    /// joint without limits), the largest |P − P₀| of the samples. A physical run has
    /// K + P ≤ E₀ + W_in, so only a numerical instability (a step too large for the stiffness,
    /// damping or speed) trips it; checked at every emitted sample.
    #[error(
        "the simulation blew up at t = {} s: the total energy K + P exceeds the initial energy plus the work put in \
         by {excess:.6e} J, more than {ENERGY_GROWTH_FACTOR}× the run's energy budget of {budget:.6e} J; the fastest joint \
         is {joint} (`{name}`) at q̇ = {qd:e} (try a smaller step or another integrator)",
        secs(*time)
    )]
    EnergyGrowth {
        /// Time (s) of the sample.
        time: f64,
        /// The fastest joint (largest |q̇|), 1-based.
        joint: usize,
        /// Its name.
        name: String,
        /// Its velocity (rad/s or m/s).
        qd: f64,
        /// K + P − (E₀ + W_in), J.
        excess: f64,
        /// The budget B, J.
        budget: f64,
    },
    /// With [`Limits::Stop`]: a joint passed one of its position limits.
    #[error("the simulation stopped at t = {} s: joint {joint} (`{name}`) reached its {side} limit {limit} {unit}", secs(*time))]
    LimitReached {
        /// Time (s) of the crossing, interpolated within the step.
        time: f64,
        /// Joint number, 1-based.
        joint: usize,
        /// Joint name.
        name: String,
        /// `lower` or `upper`.
        side: &'static str,
        /// The limit (rad or m).
        limit: f64,
        /// `rad` or `m`.
        unit: &'static str,
    },
    /// The adaptive integrator needed a step too small to represent.
    #[error("rk45: the step size fell to {step} s at t = {} s (stiff or singular dynamics; loosen rtol/atol or use a fixed-step integrator)", secs(*time))]
    StepSizeUnderflow {
        /// Time (s).
        time: f64,
        /// The step (s).
        step: f64,
    },
    /// [`Integrator::SymplecticEuler`]'s fixed-point iteration for the momentum did not converge
    /// (the step is too large for the speed of the motion).
    #[error(
        "the symplectic Euler step at t = {} s did not converge: |Δp| = {residual:e} after {iterations} iterations \
         (tolerance {tolerance:e}); use a smaller step",
        secs(*time)
    )]
    NotConverged {
        /// Time (s) at the start of the step.
        time: f64,
        /// Iterations done.
        iterations: usize,
        /// The last change of p, max-norm.
        residual: f64,
        /// The tolerance it had to reach.
        tolerance: f64,
    },
    /// The observer stopped the run.
    #[error("{0}")]
    Observer(ObserverError),
}

/// A bound on the variation of the potential energy over all configurations, 2 Σᵢ mᵢ |g| rᵢ (J),
/// rᵢ bounding the distance of body i's centre of mass from the base origin (the lengths of the
/// joint placements on its path, the prismatic travels, |com|); ∞ if a prismatic joint on the
/// path of a massive body has no finite limits.
fn potential_range(model: &Model) -> f64 {
    let g = model.gravity().norm();
    let mut reach = vec![0.0; model.nv()];
    let mut total = 0.0;
    for (i, (j, b)) in model.joints().iter().zip(model.bodies()).enumerate() {
        let travel = match (j.kind, j.limits) {
            (JointType::Revolute, _) => 0.0,
            (JointType::Prismatic, Some((lo, hi))) => lo.abs().max(hi.abs()),
            (JointType::Prismatic, None) => f64::INFINITY,
        };
        reach[i] = j.parent.map_or(0.0, |p| reach[p]) + j.placement.trans.norm() + travel;
        if b.mass > 0.0 && g > 0.0 {
            total += 2.0 * b.mass * g * (reach[i] + b.com.norm());
        }
    }
    total
}

/// A time for a message: rounded to 12 significant digits (k·h shows as 2.4, not 2.4000000000000004).
fn secs(t: f64) -> String {
    format!("{t:.11e}").parse::<f64>().unwrap_or(t).to_string()
}

/// Counts of a finished run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Samples given to the observer.
    pub samples: u64,
    /// Integration steps taken (accepted).
    pub steps: u64,
    /// Steps the adaptive integrator rejected.
    pub rejected: u64,
    /// Forward-dynamics (ABA) evaluations.
    pub evaluations: u64,
}

/// The number of sample intervals N of a run: the samples are at t = k h, k = 0..=N, N h ≤ T
/// (T/h rounded down, a relative 1e-9 short of an integer counting as that integer).
pub fn sample_count(duration: f64, step: f64) -> u64 {
    (duration / step * (1.0 + 1e-9)).floor() as u64
}

fn input(what: &str, message: String) -> SimulationError {
    SimulationError::Input(crate::Error::input(what, message))
}

fn check_nonneg(model: &Model, what: &str, v: &[f64], allow_inf: bool) -> Result<(), SimulationError> {
    if v.len() != model.nv() {
        return Err(input(
            what,
            format!("expected {} values (one per joint), got {}", model.nv(), v.len()),
        ));
    }
    if let Some((i, x)) = v
        .iter()
        .enumerate()
        .find(|(_, x)| x.is_nan() || **x < 0.0 || (!allow_inf && x.is_infinite()))
    {
        let finite = if allow_inf { "" } else { " and finite" };
        return Err(input(what, format!("value {} must be ≥ 0{finite}, got {x}", i + 1)));
    }
    Ok(())
}

/// The right-hand side: controller, saturation, friction, limits, ABA; and the energy monitor.
struct System<'a, C: Controller + ?Sized> {
    model: &'a Model,
    data: Data,
    controller: &'a mut C,
    options: &'a Options,
    /// Position limits per joint (±∞ where none).
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// ω and 2ζω of the [`Limits::Clamp`] spring-damper (1/s), ζ = 1.
    clamp: (f64, f64),
    /// Actuator τ of the last evaluation.
    tau: Vec<f64>,
    /// τ − friction + τ_lim of the last evaluation.
    total: Vec<f64>,
    /// Σᵢ max(0, q̇ᵢ (τᵢ + τ_lim,ᵢ)) of the last evaluation (W).
    power: f64,
    evaluations: u64,
    energy: EnergyMonitor,
}

/// The state of the energy-growth criterion ([`SimulationError::EnergyGrowth`]).
#[derive(Default)]
struct EnergyMonitor {
    /// K₀, P₀ (J), set by the first sample.
    k0: f64,
    p0: f64,
    /// The model's bound on the variation of P ([`potential_range`]), or where that is
    /// unbounded, max |P − P₀| over the samples (J).
    dp: f64,
    /// Whether `dp` is the model's bound (fixed) rather than the samples' largest change.
    bounded: bool,
    /// W_in (J) up to the current time, by the trapezoidal rule over the steps.
    work_in: f64,
}

impl<'a, C: Controller + ?Sized> System<'a, C> {
    /// The right-hand side of a run with the fixed or sample step `step`.
    fn new(model: &'a Model, controller: &'a mut C, options: &'a Options, step: f64) -> Self {
        let n = model.nv();
        let lower: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.limits.map_or(f64::NEG_INFINITY, |l| l.0))
            .collect();
        let upper: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| j.limits.map_or(f64::INFINITY, |l| l.1))
            .collect();
        let omega = 1.0 / LIMIT_TIME_CONSTANT.max(2.0 * step);
        System {
            model,
            data: Data::new(model),
            controller,
            options,
            lower,
            upper,
            clamp: (omega, 2.0 * omega),
            tau: vec![0.0; n],
            total: vec![0.0; n],
            power: 0.0,
            evaluations: 0,
            energy: {
                let range = potential_range(model);
                EnergyMonitor {
                    dp: if range.is_finite() { range } else { 0.0 },
                    bounded: range.is_finite(),
                    ..EnergyMonitor::default()
                }
            },
        }
    }
}

impl<C: Controller + ?Sized> System<'_, C> {
    /// ẋ = (q̇, q̈) at (t, x); τ of the evaluation in `self.tau`. A non-finite τ or q̈ is
    /// [`SimulationError::Diverged`] at t.
    fn deriv(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimulationError> {
        let n = self.tau.len();
        let (q, qd) = x.split_at(n);
        self.controller.torque(t, q, qd, &mut self.tau);
        if let Some(e) = &self.options.effort_limits {
            for (ti, ei) in self.tau.iter_mut().zip(e) {
                *ti = ti.clamp(-ei, *ei);
            }
        }
        self.evaluations += 1;
        if let Some(i) = self.tau.iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "tau", self.tau[i]));
        }
        self.total.copy_from_slice(&self.tau);
        if self.options.limits == Limits::Clamp {
            self.add_limit_torques(q, qd);
        }
        self.power = (0..n).map(|i| (qd[i] * self.total[i]).max(0.0)).sum();
        for (i, b) in self.options.damping.iter().enumerate() {
            self.total[i] -= b * qd[i];
        }
        for (i, c) in self.options.coulomb.iter().enumerate() {
            if qd[i] != 0.0 {
                self.total[i] -= c * qd[i].signum();
            }
        }
        let qdd = aba(self.model, &mut self.data, q, qd, &self.total);
        dx[..n].copy_from_slice(qd);
        dx[n..].copy_from_slice(qdd.as_slice());
        match dx[n..].iter().position(|v| !v.is_finite()) {
            Some(i) => Err(self.diverged(t, i, "qdd", dx[n + i])),
            None => Ok(()),
        }
    }

    /// Adds the [`Limits::Clamp`] spring-damper torques to `self.total`: for each joint beyond
    /// a limit, τ_lim = −m_i (ω² e + 2ω ė), m_i = 1/(M⁻¹)_ii, pushing back only.
    fn add_limit_torques(&mut self, q: &[f64], qd: &[f64]) {
        let outside = |i: usize| q[i] > self.upper[i] || q[i] < self.lower[i];
        if !(0..q.len()).any(outside) {
            return;
        }
        let (omega, two_zeta_omega) = self.clamp;
        let minv = mass_matrix_inverse(self.model, &mut self.data, q);
        for i in 0..q.len() {
            let (push, e) = if q[i] > self.upper[i] {
                (-1.0, q[i] - self.upper[i])
            } else if q[i] < self.lower[i] {
                (1.0, q[i] - self.lower[i])
            } else {
                continue;
            };
            let tau = -(omega * omega * e + two_zeta_omega * qd[i]) / minv[(i, i)];
            // Only ever pushing back into the range: no pull at a joint leaving the limit.
            self.total[i] += if push * tau > 0.0 { tau } else { 0.0 };
        }
    }

    /// With [`Limits::Stop`]: the first joint of x = (q, q̇) outside its limits, with the side
    /// and the limit.
    fn beyond_limit(&self, x: &[f64]) -> Option<(usize, &'static str, f64)> {
        (0..self.tau.len()).find_map(|i| {
            if x[i] > self.upper[i] {
                Some((i, "upper", self.upper[i]))
            } else if x[i] < self.lower[i] {
                Some((i, "lower", self.lower[i]))
            } else {
                None
            }
        })
    }

    /// The [`SimulationError::LimitReached`] of joint i at the crossing time found by bisection
    /// of q_i(t) on [t0, t1] (q_i(t0) within the limit, q_i(t1) beyond), q_i from `at`.
    fn limit_reached(
        &self,
        (i, side, limit): (usize, &'static str, f64),
        (t0, t1): (f64, f64),
        at: impl Fn(f64) -> f64,
    ) -> SimulationError {
        let beyond = |q: f64| if side == "upper" { q > limit } else { q < limit };
        let (mut a, mut b) = (t0, t1);
        if !beyond(at(a)) {
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if beyond(at(m)) {
                    b = m;
                } else {
                    a = m;
                }
            }
        }
        let j = &self.model.joints()[i];
        SimulationError::LimitReached {
            time: b,
            joint: i + 1,
            name: j.name.clone(),
            side,
            limit,
            unit: match j.kind {
                JointType::Revolute => "rad",
                JointType::Prismatic => "m",
            },
        }
    }

    fn diverged(&self, time: f64, joint: usize, quantity: &'static str, value: f64) -> SimulationError {
        SimulationError::Diverged {
            time,
            joint: joint + 1,
            name: self.model.joints()[joint].name.clone(),
            quantity,
            value,
        }
    }

    /// The first non-finite entry of x = (q, q̇).
    fn check_state(&self, time: f64, x: &[f64]) -> Result<(), SimulationError> {
        let n = self.tau.len();
        match x.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) if i < n => Err(self.diverged(time, i, "q", x[i])),
            Some(i) => Err(self.diverged(time, i - n, "qd", x[i])),
        }
    }

    /// Checks the state, its q̈ and τ, computes the energies and emits the sample.
    fn emit<O>(&mut self, index: u64, t: f64, x: &[f64], dx: &[f64], observer: &mut O) -> Result<(), SimulationError>
    where
        O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
    {
        let n = self.tau.len();
        self.check_state(t, x)?;
        if let Some(i) = self.tau.iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "tau", self.tau[i]));
        }
        if let Some(i) = dx[n..].iter().position(|v| !v.is_finite()) {
            return Err(self.diverged(t, i, "qdd", dx[n + i]));
        }
        let (q, qd) = x.split_at(n);
        let kinetic = kinetic_energy(self.model, &mut self.data, q, qd);
        let potential = potential_energy(self.model, &mut self.data, q);
        let fastest = || (0..n).max_by(|&a, &b| qd[a].abs().total_cmp(&qd[b].abs())).unwrap_or(0);
        if !kinetic.is_finite() {
            return Err(self.diverged(t, fastest(), "kinetic energy (its fastest joint)", kinetic));
        }
        if !potential.is_finite() {
            let far = (0..n).max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs())).unwrap_or(0);
            return Err(self.diverged(t, far, "potential energy (its largest |q|)", potential));
        }
        // The energy-growth criterion.
        let m = &mut self.energy;
        if index == 0 {
            (m.k0, m.p0) = (kinetic, potential);
        }
        if !m.bounded {
            m.dp = m.dp.max((potential - m.p0).abs());
        }
        let excess = (kinetic + potential) - (m.k0 + m.p0 + m.work_in);
        let budget = m.k0 + m.dp + m.work_in + ENERGY_FLOOR;
        if excess > ENERGY_GROWTH_FACTOR * budget {
            let i = fastest();
            return Err(SimulationError::EnergyGrowth {
                time: t,
                joint: i + 1,
                name: self.model.joints()[i].name.clone(),
                qd: qd[i],
                excess,
                budget,
            });
        }
        let sample = Sample {
            index,
            t,
            q,
            qd,
            qdd: &dx[n..],
            tau: &self.tau,
            kinetic,
            potential,
        };
        observer(&sample).map_err(SimulationError::Observer)
    }
}

/// The checks of [`simulate`]'s input, in order.
#[allow(clippy::too_many_arguments)]
fn check_input(
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    integrator: Integrator,
    duration: f64,
    step: f64,
    options: &Options,
) -> Result<(), SimulationError> {
    let n = model.nv();
    model.check_vector("q0", q0)?;
    model.check_vector("qd0", qd0)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(input("step", format!("must be finite and > 0 s, got {step}")));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(input("duration", format!("must be finite and ≥ 0 s, got {duration}")));
    }
    let steps = duration / step;
    if steps > 1e12 {
        return Err(input(
            "duration",
            format!("{duration} s at a step of {step} s is {steps:e} samples (at most 1e12)"),
        ));
    }
    if !options.damping.is_empty() {
        check_nonneg(model, "damping", &options.damping, false)?;
    }
    if !options.coulomb.is_empty() {
        check_nonneg(model, "coulomb", &options.coulomb, false)?;
    }
    if let Some(e) = &options.effort_limits {
        check_nonneg(model, "effort limits", e, true)?;
    }
    if options.every == 0 {
        return Err(input("every", "must be ≥ 1, got 0".into()));
    }
    if options.limits == Limits::Stop {
        let outside = |i: usize| {
            let (lo, hi) = model.joints()[i].limits?;
            (!(lo..=hi).contains(&q0[i])).then_some((lo, hi))
        };
        if let Some((i, (lo, hi))) = (0..n).find_map(|i| outside(i).map(|l| (i, l))) {
            return Err(input(
                "q0",
                format!(
                    "value {} ({}, joint `{}`) is outside the joint's limits [{lo}, {hi}] (limits: stop)",
                    i + 1,
                    q0[i],
                    model.joints()[i].name,
                ),
            ));
        }
    }
    if let Integrator::Rk45 { rtol, atol } = integrator {
        for (what, v) in [("rtol", rtol), ("atol", atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(input(what, format!("must be finite and > 0, got {v}")));
            }
        }
    }
    Ok(())
}

/// Simulates `model` from (q0, q̇0) at t = 0 for `duration` (s) with τ from `controller`.
///
/// `step` (s) is the integration step of the fixed-step integrators and the sample interval of
/// all: samples at t = k·step, k = 0..=N ([`sample_count`]), of which the observer gets every
/// `options.every`-th, in order. The observer may stop the run by returning an error.
///
/// Errors: bad input ([`SimulationError::Input`]: lengths, non-finite or negative values,
/// step ≤ 0, duration < 0, tolerances ≤ 0), divergence, step underflow, the observer's error.
#[allow(clippy::too_many_arguments)]
pub fn simulate<C, O>(
    model: &Model,
    q0: &[f64],
    qd0: &[f64],
    controller: &mut C,
    integrator: Integrator,
    duration: f64,
    step: f64,
    options: &Options,
    observer: O,
) -> Result<Summary, SimulationError>
where
    C: Controller + ?Sized,
    O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
{
    check_input(model, q0, qd0, integrator, duration, step, options)?;
    let n = model.nv();
    let count = sample_count(duration, step);
    let mut sys = System::new(model, controller, options, step);
    let mut x: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let mut summary = Summary::default();
    let r = &mut summary;
    match integrator {
        Integrator::SemiImplicitEuler => run(
            &mut sys,
            Fixed::new(step, SemiImplicitEuler),
            &mut x,
            step,
            count,
            observer,
            r,
        ),
        Integrator::SymplecticEuler => {
            let scheme = Fixed::new(step, SymplecticEuler::new(&mut sys, &x));
            run(&mut sys, scheme, &mut x, step, count, observer, r)
        }
        Integrator::Rk4 => run(
            &mut sys,
            Fixed::new(step, Rk4::new(2 * n)),
            &mut x,
            step,
            count,
            observer,
            r,
        ),
        Integrator::Rk45 { rtol, atol } => {
            let scheme = DormandPrince::new(2 * n, rtol, atol, step);
            run(&mut sys, scheme, &mut x, step, count, observer, r)
        }
    }?;
    summary.evaluations = sys.evaluations;
    Ok(summary)
}

/// The stepping loop of every scheme: samples at t = k·step, k = 0..=count (the observer gets
/// those with k a multiple of `options.every`), at the steps' ends (fixed-step schemes, which
/// evaluate ẋ there for the next step) or by the dense output (adaptive ones); the work put in
/// by the trapezoidal rule over the steps; every state checked for divergence and, with
/// [`Limits::Stop`], for a limit crossed (before it is emitted).
fn run<C, S, O>(
    sys: &mut System<'_, C>,
    mut scheme: S,
    x: &mut [f64],
    step: f64,
    count: u64,
    mut observer: O,
    summary: &mut Summary,
) -> Result<(), SimulationError>
where
    C: Controller + ?Sized,
    S: Scheme,
    O: FnMut(&Sample<'_>) -> Result<(), ObserverError>,
{
    let len = x.len();
    let every = sys.options.every as u64;
    let stop = sys.options.limits == Limits::Stop;
    let (mut dx, mut prev) = (vec![0.0; len], vec![0.0; len]);
    // The state and ẋ of a sample inside a step (dense schemes).
    let (mut xs, mut dxs) = if S::DENSE {
        (vec![0.0; len], vec![0.0; len])
    } else {
        (Vec::new(), Vec::new())
    };
    let t_end = count as f64 * step;
    sys.deriv(0.0, x, &mut dx)?;
    let mut power = sys.power;
    sys.emit(0, 0.0, x, &dx, &mut observer)?;
    summary.samples += 1;
    if count == 0 {
        return Ok(());
    }
    scheme.start(sys, x, &dx, t_end)?;
    let (mut t, mut next, mut index) = (0.0, every, 0); // next: the next sample index to emit
    while t < t_end {
        if stop && !S::DENSE {
            prev.copy_from_slice(x); // the state at t, for a limit crossing
        }
        let (h, t_new) = scheme.step(sys, t, t_end, x, &dx, &mut summary.rejected)?;
        summary.steps += 1;
        if S::DENSE {
            // The samples inside the step count the work of the whole step (an upper bound).
            sys.energy.work_in += 0.5 * h * (power + sys.power);
            power = sys.power;
            while next <= count {
                let ts = next as f64 * step;
                if ts > t_new {
                    break;
                }
                scheme.state_at(t, h, ts, x, &mut xs);
                sys.check_state(ts, &xs)?;
                if let Some(hit) = stop.then(|| sys.beyond_limit(&xs)).flatten() {
                    return Err(scheme.crossing(sys, hit, t, ts, h, &prev, &xs));
                }
                sys.deriv(ts, &xs, &mut dxs)?;
                sys.emit(next, ts, &xs, &dxs, &mut observer)?;
                summary.samples += 1;
                next += every;
            }
        }
        sys.check_state(t_new, x)?;
        if let Some(hit) = stop.then(|| sys.beyond_limit(x)).flatten() {
            return Err(scheme.crossing(sys, hit, t, t_new, h, &prev, x));
        }
        if !S::DENSE {
            // The step ends on sample `index`: ẋ there, for the sample and the next step.
            index += 1;
            sys.deriv(t_new, x, &mut dx)?;
            sys.energy.work_in += 0.5 * h * (power + sys.power);
            power = sys.power;
            if index == next {
                sys.emit(index, t_new, x, &dx, &mut observer)?;
                summary.samples += 1;
                next += every;
            }
        }
        t = t_new;
    }
    Ok(())
}

#[cfg(all(test, feature = "bundled"))]
mod tests {
    use super::*;
    use crate::inertia::Inertia;
    use crate::model::Joint;
    use crate::spatial::Transform;
    use nalgebra::Vector3;

    /// The bound holds over random configurations, is tight for the planar two-link arm (straight
    /// up against straight down), and is infinite with an unlimited prismatic joint.
    #[test]
    fn potential_range_bounds_the_potential_energy() {
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for name in ["two-link", "ur5", "panda", "scara"] {
            let model = crate::bundled::load_model(name).unwrap();
            let range = potential_range(&model);
            let mut data = Data::new(&model);
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            for _ in 0..2000 {
                let q: Vec<f64> = model
                    .joints()
                    .iter()
                    .map(|j| {
                        let (a, b) = j.limits.unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                        a + (b - a) * uniform()
                    })
                    .collect();
                let p = potential_energy(&model, &mut data, &q);
                (lo, hi) = (lo.min(p), hi.max(p));
            }
            assert!(range.is_finite() && hi - lo <= range, "{name}: {} > {range}", hi - lo);
            if name == "two-link" {
                let (up, down) = ([std::f64::consts::FRAC_PI_2, 0.0], [-std::f64::consts::FRAC_PI_2, 0.0]);
                let span = potential_energy(&model, &mut data, &up) - potential_energy(&model, &mut data, &down);
                assert!((span - range).abs() < 1e-12 * range, "{span} {range}");
            }
        }
        let slide = Joint::prismatic("s", None, Transform::identity(), Vector3::z());
        let body = Inertia::new(1.0, Vector3::zeros(), nalgebra::Matrix3::zeros());
        let free = Model::new("slide", vec![slide.clone()], vec![body], Vector3::new(0.0, 0.0, -9.81)).unwrap();
        assert_eq!(potential_range(&free), f64::INFINITY);
        let limited = Model::new(
            "slide",
            vec![slide.with_limits(-0.5, 2.0)],
            vec![body],
            Vector3::new(0.0, 0.0, -9.81),
        );
        assert!((potential_range(&limited.unwrap()) - 2.0 * 9.81 * 2.0).abs() < 1e-12);
    }
}
