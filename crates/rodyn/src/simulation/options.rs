//! What a run is asked to do: the integrator ([`Integrator`]), the options (friction,
//! saturation, position limits, samples kept: [`Options`], [`Limits`]) and the constants of the
//! schemes and of the energy criterion.

use crate::model::Model;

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
    /// ([`SimulationError::NotConverged`](crate::simulation::SimulationError::NotConverged) otherwise). Per step: one ABA (the sample's q̈), one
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
    /// The run ends with [`SimulationError::LimitReached`](crate::simulation::SimulationError::LimitReached) when a joint passes a limit, naming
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

/// The energy-growth criterion of [`SimulationError::EnergyGrowth`](crate::simulation::SimulationError::EnergyGrowth): the run stops when the total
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
